/*
 * test_spring_section.c -- springs (core/fe/spring.c) and section helpers (core/fe/section.c):
 *  - spring matrices: energy k/2 (n.(u2-u1))^2 for x/y/z and axial, rigid translation
 *    free, node-ground, damping matrix, bad input;
 *  - an Euler-Bernoulli beam on closely spaced discrete springs vs the Winkler closed form
 *    for an infinite beam under a point load, w0 = P beta / (2 k), beta = (k/(4EI))^(1/4)
 *    (Hetenyi, "Beams on Elastic Foundation", 1946, §2.2);
 *  - section properties vs an independent numerical integration over a fine grid, and
 *    the rectangle torsion constant vs Timoshenko & Goodier's table (§109: k1 = 0.141,
 *    0.229, 0.263, 0.312 for a/b = 1, 2, 3, 10).
 */
#include <lapacke.h>
#include <stdlib.h>

#include "bl_test.h"
#include "element.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void test_spring(void)
{
    bl_ctx *ctx = bl_ctx_new();
    const double x1[3] = {0, 0, 0}, x2[3] = {1, 2, 2};
    double K[36], C[36];
    for (int dir = 0; dir < 4; dir++) {
        ASSERT_EQ_INT(bl_spring_matrices(ctx, x1, x2, dir, 1e6, 3e3, K, C), BL_OK);
        double n[3] = {0, 0, 0};
        if (dir < 3) n[dir] = 1;
        else n[0] = 1.0 / 3, n[1] = n[2] = 2.0 / 3;
        /* random-ish displacement: energy check */
        const double u[6] = {0.1, -0.2, 0.3, 0.05, 0.4, -0.1};
        double e = 0, d = 0;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) e += u[i] * K[i * 6 + j] * u[j];
        for (int i = 0; i < 3; i++) d += n[i] * (u[3 + i] - u[i]);
        ASSERT_NEAR(e, 1e6 * d * d, 1e-13);
        ASSERT_NEAR(C[(3 + dir % 3) * 6 + 3 + dir % 3], 3e3 * n[dir % 3] * n[dir % 3], 1e-13);
        /* rigid translation: no force */
        for (int i = 0; i < 6; i++) {
            double f = 0;
            for (int c = 0; c < 3; c++) f += K[i * 6 + c] + K[i * 6 + 3 + c];
            ASSERT_ABS(f, 0, 1e-9);
        }
    }
    double Kg[9];
    ASSERT_EQ_INT(bl_spring_matrices(ctx, x1, NULL, BL_DIR_Y, 5e5, 0, Kg, NULL), BL_OK);
    ASSERT_NEAR(Kg[4], 5e5, 1e-15);
    ASSERT_ABS(Kg[0] + Kg[8] + Kg[1], 0, 0);
    ASSERT_EQ_INT(bl_spring_matrices(ctx, x1, NULL, BL_DIR_AXIAL, 1, 0, Kg, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "axial");
    ASSERT_EQ_INT(bl_spring_matrices(ctx, x1, x1, BL_DIR_AXIAL, 1, 0, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "coincident");
    ASSERT_EQ_INT(bl_spring_matrices(ctx, x1, x2, BL_DIR_X, -1, 0, K, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "k = -1");
    ASSERT_EQ_INT(bl_spring_matrices(ctx, x1, x2, 9, 1, 0, K, NULL), BL_EINVAL);
    double Mp[9];
    bl_point_mass_matrix(168.0, Mp);
    ASSERT_NEAR(Mp[0] + Mp[4] + Mp[8], 3 * 168.0, 1e-15);
    bl_ctx_free(&ctx);
}

/* Rail on discrete springs: 24 m, 240 Euler-Bernoulli elements, a spring per node. */
static void test_winkler(void)
{
    const int nel = 240, nn = nel + 1;
    const double L = 24.0, h = L / nel, P = 1e5, kf = 26.5e7 / 0.65;  /* N/m^2 */
    bl_material steel = {"rail", 210e9, 0.3, 7700, 0, 0};
    bl_section rail = {"rail", 64.5e-4, 2010e-8, 326e-8, 1e-6, 0, 0, {0, 0, 0}};
    /* only the vertical-plane DOF (w, ry) per node: 2 nn unknowns */
    int N = 2 * nn;
    double *A = calloc((size_t)N * N, sizeof(double)), *f = calloc(N, sizeof(double));
    bl_ctx *ctx = bl_ctx_new();
    for (int e = 0; e < nel; e++) {
        double x1[3] = {e * h, 0, 0}, x2[3] = {(e + 1) * h, 0, 0}, K[144];
        ASSERT_EQ_INT(bl_beam_matrices(ctx, x1, x2, &steel, &rail, K, NULL), BL_OK);
        const int loc[4] = {2, 4, 8, 10}, glo[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) A[glo[i] * N + glo[j]] += K[loc[i] * 12 + loc[j]];
    }
    for (int n = 0; n < nn; n++) {
        double xn[3] = {n * h, 0, 0}, Kg[9];
        double w = (n == 0 || n == nel) ? 0.5 : 1.0;       /* tributary length */
        ASSERT_EQ_INT(bl_spring_matrices(ctx, xn, NULL, BL_DIR_Z, kf * h * w, 0, Kg, NULL),
                      BL_OK);
        A[2 * n * N + 2 * n] += Kg[8];
    }
    f[2 * (nel / 2)] = -P;
    ASSERT_EQ_INT(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', N, 1, A, N, f, 1), 0);
    double beta = pow(kf / (4 * steel.E * rail.Iyy), 0.25), w0 = P * beta / (2 * kf);
    printf("Winkler: FE w0 = %.6e, closed form %.6e (beta L = %.1f)\n", -f[2 * (nel / 2)], w0,
           beta * L);
    ASSERT_NEAR(-f[2 * (nel / 2)], w0, 2e-3);
    /* the deflection changes sign at x = 3 pi / (4 beta) from the load (lift-off region) */
    int i1 = nel / 2 + (int)(3 * M_PI / (4 * beta) / h) + 3;
    ASSERT_TRUE(f[2 * i1] > 0);
    bl_ctx_free(&ctx);
    free(A);
    free(f);
}

/* Independent check: integrate over an n x n grid of the bounding box the indicator of
 * the region inside(y, z). */
typedef int (*inside_fn)(double y, double z, const double *p);

static void grid_props(inside_fn in, const double *p, double ylo, double yhi, double zlo,
                       double zhi, double out[3])
{
    const int n = 3000;
    double dy = (yhi - ylo) / n, dz = (zhi - zlo) / n, A = 0, Sz = 0, Sy = 0, Iy = 0, Iz = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double y = ylo + (i + 0.5) * dy, z = zlo + (j + 0.5) * dz;
            if (!in(y, z, p)) continue;
            A += 1, Sz += z, Sy += y, Iy += z * z, Iz += y * y;
        }
    double da = dy * dz, zc = Sz / A, yc = Sy / A;
    out[0] = A * da;
    out[1] = (Iy - A * zc * zc) * da;
    out[2] = (Iz - A * yc * yc) * da;
}

static int in_trap(double y, double z, const double *p)
{
    double w = p[0] + (p[1] - p[0]) * z / p[2];   /* width at height z */
    return z >= 0 && z <= p[2] && fabs(y) <= w / 2;
}

static int in_ibeam(double y, double z, const double *p)
{
    /* w1 w2 w3 t1 t2 t3, bottom at z = 0 */
    if (z < 0 || z > p[2]) return 0;
    if (z <= p[3]) return fabs(y) <= p[0] / 2;
    if (z >= p[2] - p[4]) return fabs(y) <= p[1] / 2;
    return fabs(y) <= p[5] / 2;
}

static void test_sections(void)
{
    bl_section s;
    double g[3];
    /* torsion of rectangles, Timoshenko & Goodier §109 table (k1) */
    const double ratio[4] = {1, 2, 3, 10}, k1[4] = {0.141, 0.229, 0.263, 0.312};
    for (int i = 0; i < 4; i++) {
        bl_section_rectangle(0.1, 0.1 * ratio[i], &s);
        double a = 0.1 * ratio[i], b = 0.1;
        ASSERT_NEAR(s.J / (a * b * b * b), k1[i], 4e-3);
        ASSERT_NEAR(s.Iyy, b * a * a * a / 12, 1e-14);
        ASSERT_NEAR(s.Izz, a * b * b * b / 12, 1e-14);
    }
    /* the seed's sleeper trapezoid (SECTYPE QUAD, Appendix A): 0.27 / 0.18 / 0.22 m */
    const double tp[3] = {0.27, 0.18, 0.22};
    bl_section_trapezoid(tp[0], tp[1], tp[2], &s);
    grid_props(in_trap, tp, -0.14, 0.14, 0, 0.22, g);
    printf("trapezoid: A %.6e (grid %.6e) Iyy %.6e (%.6e) Izz %.6e (%.6e) J %.6e\n", s.A, g[0],
           s.Iyy, g[1], s.Izz, g[2], s.J);
    ASSERT_NEAR(s.A, g[0], 2e-3);
    ASSERT_NEAR(s.Iyy, g[1], 3e-3);
    ASSERT_NEAR(s.Izz, g[2], 3e-3);
    ASSERT_NEAR(s.A, 0.0495, 1e-12);
    /* the seed's rail (SECTYPE I, Appendix A) */
    const double ip[6] = {0.1524, 0.07, 0.19, 0.0165, 0.045, 0.0175};
    bl_section_ibeam(ip[0], ip[1], ip[2], ip[3], ip[4], ip[5], &s);
    grid_props(in_ibeam, ip, -0.08, 0.08, 0, 0.19, g);
    printf("rail I: A %.6e (grid %.6e) Iyy %.6e (%.6e) Izz %.6e (%.6e) J %.6e ky %.3f kz %.3f\n",
           s.A, g[0], s.Iyy, g[1], s.Izz, g[2], s.J, s.ky, s.kz);
    ASSERT_NEAR(s.A, g[0], 3e-3);
    ASSERT_NEAR(s.Iyy, g[1], 3e-3);
    ASSERT_NEAR(s.Izz, g[2], 3e-3);
    ASSERT_TRUE(s.ky > 0 && s.ky < 1 && s.kz > 0 && s.kz < 1);
    /* symmetric I = ibeam with equal flanges; thin-walled J = sum b t^3 / 3 */
    bl_section si;
    bl_section_isection(0.3, 0.15, 0.01, 0.007, &si);
    double Iyy = 0.15 * 0.3 * 0.3 * 0.3 / 12 - (0.15 - 0.007) * 0.28 * 0.28 * 0.28 / 12;
    ASSERT_NEAR(si.Iyy, Iyy, 1e-12);
    ASSERT_NEAR(si.J, (2 * 0.15 * 1e-6 + 0.28 * 0.007 * 0.007 * 0.007) / 3, 1e-12);
    bl_ctx *ctx = bl_ctx_new();
    ASSERT_EQ_INT(bl_section_check(ctx, &si), BL_OK);
    si.J = 0;
    ASSERT_EQ_INT(bl_section_check(ctx, &si), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "J = 0");
    bl_ctx_free(&ctx);
}

int main(void)
{
    test_spring();
    test_winkler();
    test_sections();
    return BL_TEST_END();
}
