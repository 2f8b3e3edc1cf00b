/*
 * test_beam.c -- the Timoshenko beam (core/fe/beam.c) against closed forms:
 *  - cantilever tip deflection P L^3/(3EI) + P L/(kGA) (exact for one or many elements,
 *    Przemieniecki 1968 §5.6), tip rotation P L^2/(2EI), axial P L/(EA), torsion T L/(GJ);
 *    Euler-Bernoulli (k = 0) P L^3/(3EI); a skewed beam with an orientation vector;
 *  - simply supported beam, central load: P L^3/(48EI) + P L/(4kGA) at midspan;
 *  - mass: rigid translation gives rho A L, rigid rotations give the exact moments of
 *    inertia rho A L^3/3 + rho I L and rho (Iyy+Izz) L;
 *  - first bending frequency of a thick simply supported beam vs the Timoshenko closed
 *    form (shear + rotary inertia), and of a slender cantilever vs Euler-Bernoulli.
 */
#include <lapacke.h>
#include <stdlib.h>

#include "bl_test.h"
#include "element.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
    int n;          /* nodes */
    double *K, *M;  /* 6n x 6n dense */
} sys_t;

/* Assemble nel equal beam elements from a to b (n = nel + 1 nodes). */
static sys_t line(const double a[3], const double b[3], int nel, const bl_material *mat,
                  const bl_section *sec)
{
    sys_t s;
    s.n = nel + 1;
    int N = 6 * s.n;
    s.K = calloc((size_t)N * N, sizeof(double));
    s.M = calloc((size_t)N * N, sizeof(double));
    bl_ctx *ctx = bl_ctx_new();
    for (int e = 0; e < nel; e++) {
        double x1[3], x2[3], Ke[144], Me[144];
        for (int i = 0; i < 3; i++) {
            x1[i] = a[i] + (b[i] - a[i]) * e / nel;
            x2[i] = a[i] + (b[i] - a[i]) * (e + 1) / nel;
        }
        int st = bl_beam_matrices(ctx, x1, x2, mat, sec, Ke, Me);
        ASSERT_EQ_INT(st, BL_OK);
        for (int i = 0; i < 12; i++)
            for (int j = 0; j < 12; j++) {
                int r0 = 6 * e + i, c0 = 6 * e + j;
                s.K[r0 * N + c0] += Ke[i * 12 + j];
                s.M[r0 * N + c0] += Me[i * 12 + j];
            }
    }
    bl_ctx_free(&ctx);
    return s;
}

/* Solve K u = f with the DOF flagged in fixed[] removed; u full length. */
static void solve(const sys_t *s, const int *fixed, const double *f, double *u)
{
    int N = 6 * s->n, nf = 0;
    int *map = malloc(sizeof(int) * N);
    for (int i = 0; i < N; i++) map[i] = fixed[i] ? -1 : nf++;
    double *A = calloc((size_t)nf * nf, sizeof(double)), *r = calloc(nf, sizeof(double));
    for (int i = 0; i < N; i++) {
        if (map[i] < 0) continue;
        r[map[i]] = f[i];
        for (int j = 0; j < N; j++)
            if (map[j] >= 0) A[map[i] * nf + map[j]] = s->K[i * N + j];
    }
    int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', nf, 1, A, nf, r, 1);
    ASSERT_EQ_INT(info, 0);
    for (int i = 0; i < N; i++) u[i] = map[i] < 0 ? 0.0 : r[map[i]];
    free(map);
    free(A);
    free(r);
}

/* Lowest generalized eigenvalue of (K, M) with fixed DOF removed. */
static double lowest_omega2(const sys_t *s, const int *fixed)
{
    int N = 6 * s->n, nf = 0;
    int *map = malloc(sizeof(int) * N);
    for (int i = 0; i < N; i++) map[i] = fixed[i] ? -1 : nf++;
    double *A = calloc((size_t)nf * nf, sizeof(double)), *B = calloc((size_t)nf * nf, 8);
    double *w = calloc(nf, sizeof(double));
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++)
            if (map[i] >= 0 && map[j] >= 0) {
                A[map[i] * nf + map[j]] = s->K[i * N + j];
                B[map[i] * nf + map[j]] = s->M[i * N + j];
            }
    int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', nf, A, nf, B, nf, w);
    ASSERT_EQ_INT(info, 0);
    double w0 = w[0];
    free(map);
    free(A);
    free(B);
    free(w);
    return w0;
}

static void sys_free(sys_t *s)
{
    free(s->K);
    free(s->M);
}

static const bl_material STEEL = {"steel", 210e9, 0.3, 7700, 0, 0};

/* rail-like section from the seed (SPEC §3) */
static bl_section rail(void)
{
    bl_section s = {"rail", 64.5e-4, 2010e-8, 326e-8, 1e-6, 0.34, 0.34, {0, 0, 0}};
    return s;
}

static void test_cantilever(int nel)
{
    const double a[3] = {0, 0, 0}, b[3] = {2.0, 0, 0}, L = 2.0, P = 1e4, T = 500;
    bl_section sec = rail();
    sys_t s = line(a, b, nel, &STEEL, &sec);
    int N = 6 * s.n, *fixed = calloc(N, sizeof(int));
    double *f = calloc(N, sizeof(double)), *u = calloc(N, sizeof(double));
    for (int i = 0; i < 6; i++) fixed[i] = 1;
    int t = 6 * (s.n - 1);
    f[t + 0] = P;   /* axial */
    f[t + 1] = P;   /* lateral (local y = global y) */
    f[t + 2] = -P;  /* vertical (local z = global z) */
    f[t + 3] = T;   /* torsion */
    solve(&s, fixed, f, u);
    double E = STEEL.E, G = E / (2 * 1.3), A = sec.A;
    ASSERT_NEAR(u[t + 0], P * L / (E * A), 1e-10);
    ASSERT_NEAR(u[t + 1], P * L * L * L / (3 * E * sec.Izz) + P * L / (sec.ky * G * A), 1e-9);
    ASSERT_NEAR(u[t + 2], -(P * L * L * L / (3 * E * sec.Iyy) + P * L / (sec.kz * G * A)),
                1e-9);
    ASSERT_NEAR(u[t + 3], T * L / (G * sec.J), 1e-10);
    /* tip rotations: rz = dv/dx > 0, ry = -dw/dx: with w < 0 growing, ry = +P L^2/(2EIyy) */
    ASSERT_NEAR(u[t + 5], P * L * L / (2 * E * sec.Izz), 1e-9);
    ASSERT_NEAR(u[t + 4], P * L * L / (2 * E * sec.Iyy), 1e-9);
    printf("cantilever %d el: w_tip = %.9e (EB part %.9e, shear part %.9e)\n", nel, u[t + 2],
           -P * L * L * L / (3 * E * sec.Iyy), -P * L / (sec.kz * G * A));
    free(fixed);
    free(f);
    free(u);
    sys_free(&s);
}

/* Euler-Bernoulli limit (k = 0) and a skewed beam with an explicit orientation vector. */
static void test_skew_euler(void)
{
    const double a[3] = {1, 2, 3}, d[3] = {0.6, 0.8, 0.0}, L = 3.0, P = 2e3;
    double b[3];
    for (int i = 0; i < 3; i++) b[i] = a[i] + L * d[i];
    bl_section sec = rail();
    sec.ky = sec.kz = 0;                  /* Euler-Bernoulli */
    sec.orient[2] = 1.0;                  /* local y = global z */
    sys_t s = line(a, b, 5, &STEEL, &sec);
    int N = 6 * s.n, *fixed = calloc(N, sizeof(int));
    double *f = calloc(N, sizeof(double)), *u = calloc(N, sizeof(double));
    for (int i = 0; i < 6; i++) fixed[i] = 1;
    int t = 6 * (s.n - 1);
    f[t + 2] = P;   /* global z = local y: bending with Izz */
    /* horizontal perpendicular (-0.8, 0.6, 0) = local z x? local z = x cross y */
    f[t + 0] = -0.8 * P;
    f[t + 1] = 0.6 * P;
    solve(&s, fixed, f, u);
    double E = STEEL.E;
    ASSERT_NEAR(u[t + 2], P * L * L * L / (3 * E * sec.Izz), 1e-9);
    double uh = -0.8 * u[t + 0] + 0.6 * u[t + 1];
    ASSERT_NEAR(uh, P * L * L * L / (3 * E * sec.Iyy), 1e-9);
    double ua = 0.6 * u[t + 0] + 0.8 * u[t + 1];
    ASSERT_ABS(ua, 0.0, 1e-12);
    double R[9];
    bl_ctx *ctx = bl_ctx_new();
    ASSERT_EQ_INT(bl_beam_frame(ctx, a, b, sec.orient, R), BL_OK);
    ASSERT_NEAR(R[5], 1.0, 1e-14);  /* local y = global z */
    /* automatic frame of a horizontal beam: local z = global z */
    const double zero[3] = {0, 0, 0};
    ASSERT_EQ_INT(bl_beam_frame(ctx, a, b, zero, R), BL_OK);
    ASSERT_NEAR(R[8], 1.0, 1e-14);
    /* vertical beam: local y = global Y */
    const double top[3] = {1, 2, 5};
    ASSERT_EQ_INT(bl_beam_frame(ctx, a, top, zero, R), BL_OK);
    ASSERT_NEAR(R[4], 1.0, 1e-14);
    /* errors */
    double K[144];
    ASSERT_EQ_INT(bl_beam_matrices(ctx, a, a, &STEEL, &sec, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "zero");
    const double par[3] = {0.6, 0.8, 0};
    ASSERT_EQ_INT(bl_beam_frame(ctx, a, b, par, R), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "parallel");
    bl_section bad = rail();
    bad.Iyy = 0;
    ASSERT_EQ_INT(bl_beam_matrices(ctx, a, b, &STEEL, &bad, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "Iyy = 0");
    bl_material badm = STEEL;
    badm.E = -1;
    ASSERT_EQ_INT(bl_beam_matrices(ctx, a, b, &badm, &sec, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "E = -1");
    bl_ctx_free(&ctx);
    free(fixed);
    free(f);
    free(u);
    sys_free(&s);
}

static void test_simply_supported(void)
{
    const double a[3] = {0, 0, 0}, b[3] = {0, 1.2, 0}, L = 1.2, P = 5e4;  /* along y */
    bl_section sec;
    bl_section_rectangle(0.1, 0.3, &sec);          /* deep: shear matters */
    sec.orient[0] = sec.orient[1] = sec.orient[2] = 0;
    sys_t s = line(a, b, 8, &STEEL, &sec);
    int N = 6 * s.n, *fixed = calloc(N, sizeof(int));
    double *f = calloc(N, sizeof(double)), *u = calloc(N, sizeof(double));
    /* pin at node 0 (ux uy uz, torsion ry about the beam axis y), roller at the end */
    fixed[0] = fixed[1] = fixed[2] = fixed[4] = 1;
    int e = 6 * (s.n - 1);
    fixed[e + 0] = fixed[e + 2] = 1;
    int m = 6 * (s.n / 2);
    f[m + 2] = -P;
    solve(&s, fixed, f, u);
    double E = STEEL.E, G = E / 2.6;
    double expect = P * L * L * L / (48 * E * sec.Iyy) + P * L / (4 * sec.kz * G * sec.A);
    ASSERT_NEAR(-u[m + 2], expect, 1e-9);
    printf("simply supported: w_mid = %.9e, closed form %.9e (shear share %.1f %%)\n",
           -u[m + 2], expect, 100 * P * L / (4 * sec.kz * G * sec.A) / expect);
    free(fixed);
    free(f);
    free(u);
    sys_free(&s);
}

static double quad(const double *M, const double *v, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) s += v[i] * M[i * n + j] * v[j];
    return s;
}

static void test_mass(void)
{
    const double x1[3] = {0.5, -0.2, 0.1}, d[3] = {2.0 / 3, 2.0 / 3, 1.0 / 3}, L = 1.5;
    double x2[3], K[144], M[144], R[9], v[12];
    for (int i = 0; i < 3; i++) x2[i] = x1[i] + L * d[i];
    bl_section sec = rail();
    bl_ctx *ctx = bl_ctx_new();
    ASSERT_EQ_INT(bl_beam_matrices(ctx, x1, x2, &STEEL, &sec, K, M), BL_OK);
    ASSERT_EQ_INT(bl_beam_frame(ctx, x1, x2, sec.orient, R), BL_OK);
    double rho = STEEL.rho, A = sec.A;
    /* rigid translation in x, y, z: total mass; and zero strain energy */
    for (int c = 0; c < 3; c++) {
        for (int i = 0; i < 12; i++) v[i] = 0;
        v[c] = v[6 + c] = 1;
        ASSERT_NEAR(quad(M, v, 12), rho * A * L, 1e-12);
        ASSERT_ABS(quad(K, v, 12), 0.0, 1e-6);
    }
    /* rigid rotation theta = 1 about an axis a through node 1: translation of node 2 =
     * a x (x2 - x1), rotations = a.  Inertia = rho A L^3/3 |a x e1|^2 + rho L a^T Ir a
     * with the local inertia tensor Ir = diag(Iyy+Izz, Iyy, Izz)... via the local axes. */
    for (int ax = 0; ax < 3; ax++) {
        const double *e = R + 3 * ax;           /* local axis ax (global components) */
        for (int i = 0; i < 12; i++) v[i] = 0;
        for (int i = 0; i < 3; i++) v[3 + i] = v[9 + i] = e[i];
        double r[3] = {x2[0] - x1[0], x2[1] - x1[1], x2[2] - x1[2]};
        v[6] = e[1] * r[2] - e[2] * r[1];
        v[7] = e[2] * r[0] - e[0] * r[2];
        v[8] = e[0] * r[1] - e[1] * r[0];
        double Iloc[3] = {sec.Iyy + sec.Izz, sec.Iyy, sec.Izz};
        double expect = rho * Iloc[ax] * L + (ax ? rho * A * L * L * L / 3 : 0.0);
        ASSERT_NEAR(quad(M, v, 12), expect, 1e-12);
        ASSERT_ABS(quad(K, v, 12), 0.0, 1e-4 * K[0]);
    }
    /* symmetry */
    double asym = 0;
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) asym = fmax(asym, fabs(M[i * 12 + j] - M[j * 12 + i]));
    ASSERT_ABS(asym, 0.0, 1e-15 * rho * A * L);
    bl_ctx_free(&ctx);
}

/* First flexural frequency of a thick simply supported beam (L/h = 4) vs the exact
 * Timoshenko solution: (kGA a^2 - rhoA w^2)(EI a^2 + kGA - rhoI w^2) = (kGA a)^2 with
 * a = pi/L (Timoshenko 1921; e.g. Han, Benaroya, Wei, JSV 225 (1999) eq. for SS-SS). */
static void test_frequency(void)
{
    const double L = 1.2, a[3] = {0, 0, 0}, b[3] = {L, 0, 0};
    bl_section sec;
    bl_section_rectangle(0.1, 0.3, &sec);
    sec.orient[0] = sec.orient[1] = sec.orient[2] = 0;
    sys_t s = line(a, b, 40, &STEEL, &sec);
    int N = 6 * s.n, *fixed = calloc(N, sizeof(int));
    /* keep only the x-z bending DOF (w, ry) free; w = 0 at both ends */
    for (int n = 0; n < s.n; n++)
        for (int d = 0; d < 6; d++) fixed[6 * n + d] = !(d == 2 || d == 4);
    fixed[2] = fixed[6 * (s.n - 1) + 2] = 1;
    double w2 = lowest_omega2(&s, fixed);
    double E = STEEL.E, G = E / 2.6, rho = STEEL.rho, al = M_PI / L;
    double kGA = sec.kz * G * sec.A, EI = E * sec.Iyy, rA = rho * sec.A, rI = rho * sec.Iyy;
    /* quadratic c2 x^2 + c1 x + c0 = 0 in x = w^2 */
    double c2 = rA * rI, c1 = -(rA * (EI * al * al + kGA) + rI * kGA * al * al);
    double c0 = kGA * al * al * (EI * al * al + kGA) - kGA * kGA * al * al;
    double x = (-c1 - sqrt(c1 * c1 - 4 * c2 * c0)) / (2 * c2);
    double eb = al * al * sqrt(EI / rA);
    printf("SS Timoshenko f1: FE %.6f Hz, exact %.6f Hz, Euler-Bernoulli %.6f Hz\n",
           sqrt(w2) / (2 * M_PI), sqrt(x) / (2 * M_PI), eb / (2 * M_PI));
    ASSERT_NEAR(sqrt(w2), sqrt(x), 2e-4);
    ASSERT_TRUE(sqrt(x) < 0.95 * eb);  /* the check is sensitive to shear + rotary inertia */
    free(fixed);
    sys_free(&s);

    /* slender cantilever (rail, L = 6 m): Euler-Bernoulli beta1 L = 1.875104 */
    const double L2 = 6.0, b2[3] = {L2, 0, 0};
    bl_section r = rail();
    sys_t c = line(a, b2, 30, &STEEL, &r);
    N = 6 * c.n;
    fixed = calloc(N, sizeof(int));
    for (int n = 0; n < c.n; n++)
        for (int d = 0; d < 6; d++) fixed[6 * n + d] = n == 0 || !(d == 2 || d == 4);
    w2 = lowest_omega2(&c, fixed);
    double bl = 1.8751040687, f_eb = bl * bl / (L2 * L2) * sqrt(E * r.Iyy / (rho * r.A));
    printf("cantilever f1: FE %.6f Hz, Euler-Bernoulli %.6f Hz\n", sqrt(w2) / (2 * M_PI),
           f_eb / (2 * M_PI));
    ASSERT_NEAR(sqrt(w2), f_eb, 2e-3);
    free(fixed);
    sys_free(&c);
}

int main(void)
{
    test_cantilever(1);
    test_cantilever(7);
    test_skew_euler();
    test_simply_supported();
    test_mass();
    test_frequency();
    return BL_TEST_END();
}
