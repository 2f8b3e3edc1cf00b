/*
 * test_hex8.c -- the 8-node hexahedron (core/fe/hex8.c), every variant:
 *  - patch test on a randomly distorted 3x3x3 mesh assembled densely here: boundary nodes
 *    get a linear displacement field, interior nodes are solved for; the linear field and
 *    the constant stress D eps must be reproduced exactly (C3D8, TBW incompatible modes);
 *    the CalculiX C3D8I formulation passes it on a parallelepiped (affine) mesh and, as
 *    Wilson's 1973 element, not on the distorted one (characterized, not hidden);
 *  - 6 zero eigenvalues of K (rigid-body modes, LAPACKE dsyev), 7th clearly positive;
 *  - mass = rho V with V of a frustum h/3 (a^2 + ab + b^2) (exact for a trilinear hex);
 *  - slender cantilever: C3D8I close to the Timoshenko beam solution, C3D8 locks;
 *  - Gauss-point extrapolation exact for trilinear fields; inverted/degenerate errors.
 */
#include <lapacke.h>
#include <stdlib.h>

#include "bl_test.h"
#include "element.h"

typedef struct {
    int nx, ny, nz, nn, ne;
    double *x;    /* 3 nn */
    int *en;      /* 8 ne */
} mesh_t;

static int nid(const mesh_t *m, int i, int j, int k)
{
    return i + (m->nx + 1) * (j + (m->ny + 1) * k);
}

static mesh_t grid(int nx, int ny, int nz, double lx, double ly, double lz)
{
    mesh_t m = {nx, ny, nz, (nx + 1) * (ny + 1) * (nz + 1), nx * ny * nz, NULL, NULL};
    m.x = malloc(sizeof(double) * 3 * m.nn);
    m.en = malloc(sizeof(int) * 8 * m.ne);
    for (int k = 0; k <= nz; k++)
        for (int j = 0; j <= ny; j++)
            for (int i = 0; i <= nx; i++) {
                int n = nid(&m, i, j, k);
                m.x[3 * n] = lx * i / nx;
                m.x[3 * n + 1] = ly * j / ny;
                m.x[3 * n + 2] = lz * k / nz;
            }
    int e = 0;
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++, e++) {
                int *c = m.en + 8 * e;
                c[0] = nid(&m, i, j, k);
                c[1] = nid(&m, i + 1, j, k);
                c[2] = nid(&m, i + 1, j + 1, k);
                c[3] = nid(&m, i, j + 1, k);
                c[4] = nid(&m, i, j, k + 1);
                c[5] = nid(&m, i + 1, j, k + 1);
                c[6] = nid(&m, i + 1, j + 1, k + 1);
                c[7] = nid(&m, i, j + 1, k + 1);
            }
    return m;
}

static void elem_x(const mesh_t *m, int e, double X[24])
{
    for (int a = 0; a < 8; a++)
        for (int c = 0; c < 3; c++) X[3 * a + c] = m->x[3 * m->en[8 * e + a] + c];
}

/* Dense K of the mesh (3 nn square). */
static double *assemble(const mesh_t *m, const bl_material *mat, int variant)
{
    int N = 3 * m->nn;
    double *K = calloc((size_t)N * N, sizeof(double)), X[24], Ke[576];
    bl_ctx *ctx = bl_ctx_new();
    for (int e = 0; e < m->ne; e++) {
        elem_x(m, e, X);
        int st = bl_hex8_matrices(ctx, X, mat, variant, Ke, NULL);
        if (st) printf("element %d: %s\n", e + 1, bl_ctx_message(ctx));
        ASSERT_EQ_INT(st, BL_OK);
        for (int a = 0; a < 24; a++)
            for (int b = 0; b < 24; b++)
                K[(3 * m->en[8 * e + a / 3] + a % 3) * N + 3 * m->en[8 * e + b / 3] + b % 3] +=
                    Ke[a * 24 + b];
    }
    bl_ctx_free(&ctx);
    return K;
}

/* Solve K u = f with prescribed u on fixed[] DOF (u holds the prescribed values). */
static void solve_prescribed(const double *K, int N, const int *fixed, const double *f,
                             double *u)
{
    int nf = 0, *map = malloc(sizeof(int) * N);
    for (int i = 0; i < N; i++) map[i] = fixed[i] ? -1 : nf++;
    double *A = calloc((size_t)nf * nf, sizeof(double)), *r = calloc(nf, sizeof(double));
    for (int i = 0; i < N; i++) {
        if (map[i] < 0) continue;
        r[map[i]] = f ? f[i] : 0.0;
        for (int j = 0; j < N; j++) {
            if (map[j] >= 0) A[map[i] * nf + map[j]] = K[i * N + j];
            else r[map[i]] -= K[i * N + j] * u[j];
        }
    }
    int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', nf, 1, A, nf, r, 1);
    ASSERT_EQ_INT(info, 0);
    for (int i = 0; i < N; i++)
        if (map[i] >= 0) u[i] = r[map[i]];
    free(map);
    free(A);
    free(r);
}

static const bl_material MAT = {"m", 30e9, 0.25, 2500, 0, 0};
static const double G0[3] = {1e-3, -2e-3, 0.5e-3};
static const double GRAD[3][3] = {{1e-3, 2e-4, -3e-4}, {-1e-4, -5e-4, 4e-4},
                                  {2.5e-4, 1e-4, 7e-4}};

static void linear_field(const double x[3], double u[3])
{
    for (int i = 0; i < 3; i++) u[i] = G0[i] + GRAD[i][0] * x[0] + GRAD[i][1] * x[1] +
                                       GRAD[i][2] * x[2];
}

/* Patch test; returns the max relative error in the interior displacements and Gauss
 * stresses. */
static double patch(const mesh_t *m, int variant)
{
    int N = 3 * m->nn, *fixed = calloc(N, sizeof(int));
    double *u = calloc(N, sizeof(double)), err = 0;
    for (int k = 0; k <= m->nz; k++)
        for (int j = 0; j <= m->ny; j++)
            for (int i = 0; i <= m->nx; i++) {
                int n = nid(m, i, j, k);
                int bnd = i == 0 || j == 0 || k == 0 || i == m->nx || j == m->ny || k == m->nz;
                if (bnd) {
                    linear_field(m->x + 3 * n, u + 3 * n);
                    fixed[3 * n] = fixed[3 * n + 1] = fixed[3 * n + 2] = 1;
                }
            }
    double *K = assemble(m, &MAT, variant);
    solve_prescribed(K, N, fixed, NULL, u);
    double umax = 0;
    for (int n = 0; n < m->nn; n++) {
        double ue[3];
        linear_field(m->x + 3 * n, ue);
        for (int c = 0; c < 3; c++) {
            err = fmax(err, fabs(u[3 * n + c] - ue[c]));
            umax = fmax(umax, fabs(ue[c]));
        }
    }
    err /= umax;
    /* exact stress */
    double eps[6] = {GRAD[0][0], GRAD[1][1], GRAD[2][2], GRAD[0][1] + GRAD[1][0],
                     GRAD[1][2] + GRAD[2][1], GRAD[2][0] + GRAD[0][2]};
    double lam = MAT.E * MAT.nu / ((1 + MAT.nu) * (1 - 2 * MAT.nu)), mu = MAT.E / 2.5;
    double tr = eps[0] + eps[1] + eps[2], sx[6], smax = 0, serr = 0;
    for (int i = 0; i < 6; i++) sx[i] = i < 3 ? lam * tr + 2 * mu * eps[i] : mu * eps[i];
    for (int i = 0; i < 6; i++) smax = fmax(smax, fabs(sx[i]));
    bl_ctx *ctx = bl_ctx_new();
    for (int e = 0; e < m->ne; e++) {
        double X[24], ue[24], sg[48];
        elem_x(m, e, X);
        for (int a = 0; a < 8; a++)
            for (int c = 0; c < 3; c++) ue[3 * a + c] = u[3 * m->en[8 * e + a] + c];
        ASSERT_EQ_INT(bl_hex8_stress(ctx, X, &MAT, variant, ue, NULL, sg, NULL), BL_OK);
        for (int g = 0; g < 8; g++)
            for (int i = 0; i < 6; i++) serr = fmax(serr, fabs(sg[6 * g + i] - sx[i]) / smax);
    }
    bl_ctx_free(&ctx);
    free(K);
    free(fixed);
    free(u);
    return fmax(err, serr);
}

static void test_patch(void)
{
    mesh_t m = grid(3, 3, 3, 1.0, 1.2, 0.9);
    /* affine (parallelepiped) mesh */
    for (int n = 0; n < m.nn; n++) {
        double *p = m.x + 3 * n, q[3] = {p[0] + 0.3 * p[1] - 0.1 * p[2],
                                         0.2 * p[0] + p[1] + 0.25 * p[2], -0.15 * p[0] + p[2]};
        p[0] = q[0], p[1] = q[1], p[2] = q[2];
    }
    double e0 = patch(&m, BL_HEX_FULL), e1 = patch(&m, BL_HEX_INCOMPATIBLE);
    double e2 = patch(&m, BL_HEX_INCOMPATIBLE_TBW);
    printf("patch, affine mesh: C3D8 %.2e, C3D8I %.2e, TBW %.2e\n", e0, e1, e2);
    ASSERT_ABS(e0, 0, 1e-9);
    ASSERT_ABS(e1, 0, 1e-9);
    ASSERT_ABS(e2, 0, 1e-9);
    /* random distortion of every node by up to 15 % of the cell size */
    srand(12345);
    for (int n = 0; n < m.nn; n++)
        for (int c = 0; c < 3; c++) m.x[3 * n + c] += 0.3 * 0.15 * (2.0 * rand() / RAND_MAX - 1);
    e0 = patch(&m, BL_HEX_FULL);
    e1 = patch(&m, BL_HEX_INCOMPATIBLE);
    e2 = patch(&m, BL_HEX_INCOMPATIBLE_TBW);
    printf("patch, distorted mesh: C3D8 %.2e, C3D8I (CalculiX form) %.2e, TBW %.2e\n", e0,
           e1, e2);
    ASSERT_ABS(e0, 0, 1e-9);
    ASSERT_ABS(e2, 0, 1e-9);
    /* Wilson's 1973 modes with J0^-1 (CalculiX C3D8I) do not pass on distorted hexes */
    ASSERT_TRUE(e1 > 1e-6 && e1 < 0.2);
    free(m.x);
    free(m.en);
}

static const double DIST[24] = {0, 0, 0,   1.1, 0.1, -0.05, 1.2, 0.9, 0.1, -0.1, 1.0, 0,
                                0.05, -0.1, 0.8, 1.0, 0, 1.1, 1.3, 1.2, 0.9, 0.1, 0.9, 1.0};

static void test_rigid_modes(void)
{
    bl_ctx *ctx = bl_ctx_new();
    for (int v = 0; v < 3; v++) {
        double K[576], w[24];
        ASSERT_EQ_INT(bl_hex8_matrices(ctx, DIST, &MAT, v, K, NULL), BL_OK);
        double asym = 0;
        for (int i = 0; i < 24; i++)
            for (int j = 0; j < 24; j++) asym = fmax(asym, fabs(K[i * 24 + j] - K[j * 24 + i]));
        ASSERT_ABS(asym, 0, 1e-12 * K[0]);
        ASSERT_EQ_INT(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 24, K, 24, w), 0);
        int nz = 0;
        for (int i = 0; i < 24; i++) nz += fabs(w[i]) < 1e-10 * w[23];
        ASSERT_EQ_INT(nz, 6);
        ASSERT_TRUE(w[6] > 1e-3 * w[23]);
        ASSERT_TRUE(w[0] > -1e-10 * w[23]);
        printf("variant %d: eigenvalues |w0..w5| <= %.2e, w6/w23 = %.3e\n", v,
               fmax(fabs(w[0]), fabs(w[5])), w[6] / w[23]);
    }
    bl_ctx_free(&ctx);
}

static void test_mass_volume(void)
{
    /* frustum: square a x a at z = 0, b x b at z = h, centred */
    const double a = 2.0, b = 1.2, h = 0.7;
    double X[24], M[576], V;
    for (int n = 0; n < 8; n++) {
        double s = n < 4 ? a : b, sx = (n == 1 || n == 2 || n == 5 || n == 6) ? 1 : -1;
        double sy = (n == 2 || n == 3 || n == 6 || n == 7) ? 1 : -1;
        X[3 * n] = sx * s / 2;
        X[3 * n + 1] = sy * s / 2;
        X[3 * n + 2] = n < 4 ? 0 : h;
    }
    bl_ctx *ctx = bl_ctx_new();
    ASSERT_EQ_INT(bl_hex8_volume(ctx, X, &V), BL_OK);
    double Vx = h / 3 * (a * a + a * b + b * b);
    ASSERT_NEAR(V, Vx, 1e-13);
    for (int v = 0; v < 3; v++) {
        ASSERT_EQ_INT(bl_hex8_matrices(ctx, X, &MAT, v, NULL, M), BL_OK);
        for (int c = 0; c < 3; c++) {
            double s = 0;
            for (int i = c; i < 24; i += 3)
                for (int j = c; j < 24; j += 3) s += M[i * 24 + j];
            ASSERT_NEAR(s, MAT.rho * Vx, 1e-13);
        }
        /* translations do not couple between directions */
        ASSERT_ABS(M[0 * 24 + 1], 0, 0);
    }
    /* second moment on a box c1 x c2 x c3 centred at the origin (det J constant, so the
     * 2x2x2 rule is exact): u_x = x gives int rho x^2 dV = rho c1^3 c2 c3 / 12 */
    const double c1 = 1.5, c2 = 0.8, c3 = 0.6;
    double ux[24] = {0}, s2 = 0;
    for (int n = 0; n < 8; n++) {
        X[3 * n] = DIST[0] + c1 * ((n == 1 || n == 2 || n == 5 || n == 6) ? 0.5 : -0.5);
        X[3 * n + 1] = c2 * ((n == 2 || n == 3 || n == 6 || n == 7) ? 0.5 : -0.5);
        X[3 * n + 2] = c3 * (n < 4 ? -0.5 : 0.5);
        ux[3 * n] = X[3 * n];
    }
    ASSERT_EQ_INT(bl_hex8_matrices(ctx, X, &MAT, BL_HEX_INCOMPATIBLE, NULL, M), BL_OK);
    for (int i = 0; i < 24; i++)
        for (int j = 0; j < 24; j++) s2 += ux[i] * M[i * 24 + j] * ux[j];
    ASSERT_NEAR(s2, MAT.rho * c1 * c1 * c1 * c2 * c3 / 12, 1e-13);
    bl_ctx_free(&ctx);
}

/* Slender cantilever 10 x 1 x 1 m, 10 x 1 x 2 elements, end shear P, nu = 0:
 * beam theory w = P L^3/(3EI) + P L/(k G A), k = 5/6. */
static void test_bending(void)
{
    const double L = 10, b = 1, h = 1, P = 1e5;
    bl_material mat = {"m", 30e9, 0.0, 2500, 0, 0};
    mesh_t m = grid(10, 1, 2, L, b, h);
    int N = 3 * m.nn, *fixed = calloc(N, sizeof(int));
    double *f = calloc(N, sizeof(double)), w[2];
    for (int v = 0; v < 2; v++) {
        double *u = calloc(N, sizeof(double));
        for (int k = 0; k <= m.nz; k++)
            for (int j = 0; j <= m.ny; j++) {
                int n0 = nid(&m, 0, j, k), n1 = nid(&m, m.nx, j, k);
                fixed[3 * n0] = fixed[3 * n0 + 1] = fixed[3 * n0 + 2] = 1;
                /* consistent end-shear: corner nodes 1/8, mid-height nodes 1/4 */
                f[3 * n1 + 2] = -P * (k == 1 ? 0.25 : 0.125);
            }
        double *K = assemble(&m, &mat, v);
        solve_prescribed(K, N, fixed, f, u);
        double s = 0;
        for (int k = 0; k <= m.nz; k++)
            for (int j = 0; j <= m.ny; j++) s += u[3 * nid(&m, m.nx, j, k) + 2];
        w[v] = s / ((m.nz + 1) * (m.ny + 1));
        free(K);
        free(u);
    }
    double Iy = b * h * h * h / 12, G = mat.E / 2;
    double wb = -(P * L * L * L / (3 * mat.E * Iy) + P * L / (5.0 / 6 * G * b * h));
    printf("cantilever L/h = 10: beam %.6e, C3D8 %.6e (%.1f %%), C3D8I %.6e (%.1f %%)\n", wb,
           w[0], 100 * w[0] / wb, w[1], 100 * w[1] / wb);
    ASSERT_NEAR(w[1], wb, 0.03);
    ASSERT_TRUE(fabs(w[0] / wb - 1) > 5 * fabs(w[1] / wb - 1));
    free(fixed);
    free(f);
    free(m.x);
    free(m.en);
}

static void test_extrapolate_errors(void)
{
    /* trilinear f = 1 + 2 xi - eta + 0.5 zeta + 0.3 xi eta zeta at the Gauss points */
    const double a = 1 / sqrt(3.0);
    double g[16], out[16];
    for (int q = 0; q < 8; q++) {
        double xi = (q & 1) ? a : -a, et = (q & 2) ? a : -a, ze = (q & 4) ? a : -a;
        g[2 * q] = 1 + 2 * xi - et + 0.5 * ze + 0.3 * xi * et * ze;
        g[2 * q + 1] = -g[2 * q];
    }
    bl_hex8_extrapolate(g, 2, out);
    const double nx[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                             {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    for (int n = 0; n < 8; n++) {
        double f = 1 + 2 * nx[n][0] - nx[n][1] + 0.5 * nx[n][2] + 0.3 * nx[n][0] * nx[n][1] *
                                                                       nx[n][2];
        ASSERT_NEAR(out[2 * n], f, 1e-13);
        ASSERT_NEAR(out[2 * n + 1], -f, 1e-13);
    }
    /* inverted: mirror the node order (swap bottom and top faces) */
    double X[24], K[576], V;
    for (int n = 0; n < 8; n++)
        for (int c = 0; c < 3; c++) X[3 * n + c] = DIST[3 * ((n + 4) % 8) + c];
    bl_ctx *ctx = bl_ctx_new();
    ASSERT_EQ_INT(bl_hex8_matrices(ctx, X, &MAT, BL_HEX_FULL, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "inverted");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "Jacobian determinant -");
    printf("inverted: %s\n", bl_ctx_message(ctx));
    /* degenerate: top face collapsed onto the bottom face */
    for (int n = 0; n < 8; n++)
        for (int c = 0; c < 3; c++) X[3 * n + c] = DIST[3 * (n % 4) + c];
    ASSERT_EQ_INT(bl_hex8_volume(ctx, X, &V), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "degenerate");
    printf("degenerate: %s\n", bl_ctx_message(ctx));
    bl_material bad = MAT;
    bad.nu = 0.5;
    ASSERT_EQ_INT(bl_hex8_matrices(ctx, DIST, &bad, BL_HEX_FULL, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "nu = 0.5");
    ASSERT_EQ_INT(bl_hex8_matrices(ctx, DIST, &MAT, 7, K, NULL), BL_EINVAL);
    X[4] = NAN;
    ASSERT_EQ_INT(bl_hex8_volume(ctx, X, &V), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "not finite");
    /* von Mises of uniaxial and pure shear */
    const double s1[6] = {100, 0, 0, 0, 0, 0}, s2[6] = {0, 0, 0, 0, 50, 0};
    ASSERT_NEAR(bl_von_mises(s1), 100, 1e-14);
    ASSERT_NEAR(bl_von_mises(s2), 50 * sqrt(3.0), 1e-14);
    bl_ctx_free(&ctx);
}

int main(void)
{
    test_patch();
    test_rigid_modes();
    test_mass_volume();
    test_bending();
    test_extrapolate_errors();
    return BL_TEST_END();
}
