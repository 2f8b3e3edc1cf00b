/*
 * test_hertz.c -- Hertz elliptic contact (core/contact/hertz.c) against independent references:
 *  1. complete elliptic integrals against Abramowitz & Stegun / scipy.special values;
 *  2. sphere on plane, sphere on sphere and equal crossed cylinders against the closed
 *     forms a = (3NR/4E*)^(1/3), delta = a^2/R, p0 = 3N/(2 pi a^2), K_H = 4/3 E* sqrt(R)
 *     (Johnson 1985, eqs. 4.22-4.23);
 *  3. over A/B = 1 ... 0.001: b/a, a, delta, K_H against an independent implementation
 *     (scipy.special.ellipk/ellipe + scipy.optimize.brentq on Johnson eq. 4.39, values
 *     pasted below);
 *  4. physics check independent of the eccentricity equation: the Boussinesq surface
 *     displacement of the computed pressure p0 sqrt(1 - x^2/a^2 - y^2/b^2), integrated
 *     numerically, equals delta - A x^2 - B y^2 inside the ellipse;
 *  5. bad input.
 */
#include <math.h>
#include <stdlib.h>

#include "bl_test.h"
#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Gauss-Legendre nodes/weights on [0, 1] (Newton on P_n). */
static void gauss01(int n, double *x, double *w)
{
    for (int i = 0; i < n; i++) {
        double z = cos(M_PI * (i + 0.75) / (n + 0.5)), pp = 1;
        for (int it = 0; it < 100; it++) {
            double p1 = 1, p2 = 0;
            for (int j = 1; j <= n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = n * (z * p1 - p2) / (z * z - 1);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-15) break;
        }
        x[i] = 0.5 * (1 - z);
        w[i] = 1.0 / ((1 - z * z) * pp * pp);
    }
}

/* Surface displacement sum u1+u2 at (px, py) of the Hertz pressure:
 * (1/(pi E*)) int p / r dA, in polar coordinates about the point. */
static double boussinesq(const bl_hertz *h, double px, double py)
{
    enum { NT = 256, NR = 24 };
    double gx[NR], gw[NR], sum = 0;
    gauss01(NR, gx, gw);
    double a = h->a, b = h->b;
    for (int k = 0; k < NT; k++) {
        double th = 2 * M_PI * k / NT, c = cos(th), s = sin(th);
        double qa = c * c / (a * a) + s * s / (b * b);
        double qb = 2 * (px * c / (a * a) + py * s / (b * b));
        double qc = px * px / (a * a) + py * py / (b * b) - 1;
        double rmax = (-qb + sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
        double line = 0;
        for (int i = 0; i < NR; i++) {   /* rho = rmax (1 - t^2): smooth integrand */
            double t = gx[i], rho = rmax * (1 - t * t);
            double x = px + rho * c, y = py + rho * s;
            double r = 1 - x * x / (a * a) - y * y / (b * b);
            line += gw[i] * h->p0 * sqrt(r > 0 ? r : 0) * 2 * rmax * t;
        }
        sum += line * 2 * M_PI / NT;
    }
    return sum / (M_PI * h->Estar);
}

static void test_elliptic(void)
{
    double K, E;
    ASSERT_EQ_INT(bl_elliptic_ke(0.0, &K, &E), 0);
    ASSERT_NEAR(K, M_PI / 2, 1e-15);
    ASSERT_NEAR(E, M_PI / 2, 1e-15);
    bl_elliptic_ke(0.5, &K, &E);
    ASSERT_NEAR(K, 1.8540746773013719, 1e-14);
    ASSERT_NEAR(E, 1.3506438810476755, 1e-14);
    bl_elliptic_ke(0.9, &K, &E);
    ASSERT_NEAR(K, 2.5780921133481733, 1e-14);
    ASSERT_NEAR(E, 1.1047747327040733, 1e-14);
    bl_elliptic_ke(0.999, &K, &E);
    ASSERT_NEAR(K, 4.841132560550296, 1e-13);
    ASSERT_NEAR(E, 1.0021707908344453, 1e-13);
    bl_elliptic_ke(1e-3, &K, &E);                 /* series branch */
    ASSERT_NEAR(K, 1.5711892469233444, 1e-15);
    ASSERT_NEAR(E, 1.5704035540514234, 1e-15);
    ASSERT_TRUE(bl_elliptic_ke(1.0, &K, &E) == BL_EINVAL);
    ASSERT_TRUE(bl_elliptic_ke(-0.1, &K, &E) == BL_EINVAL);
}

static void check_sphere(double R, double Estar, double N, const bl_hertz *h)
{
    double a = cbrt(3 * N * R / (4 * Estar));
    ASSERT_NEAR(h->a, a, 1e-12);
    ASSERT_NEAR(h->b, a, 1e-12);
    ASSERT_NEAR(h->delta, a * a / R, 1e-12);
    ASSERT_NEAR(h->p0, 3 * N / (2 * M_PI * a * a), 1e-12);
    ASSERT_NEAR(h->K, 4.0 / 3.0 * Estar * sqrt(R), 1e-12);
    ASSERT_NEAR(h->K * pow(h->delta, 1.5), N, 1e-12);
}

static void test_closed_forms(bl_ctx *ctx)
{
    double Es = bl_hertz_estar(210e9, 0.3, 210e9, 0.3), A, B;
    ASSERT_NEAR(Es, 210e9 / (2 * (1 - 0.09)), 1e-15);
    bl_hertz h;
    /* sphere R = 0.46 m on a plane */
    bl_hertz_curvatures(0.46, 0.46, INFINITY, INFINITY, &A, &B);
    ASSERT_EQ_INT(bl_hertz_solve(ctx, A, B, Es, 1e5, &h), 0);
    check_sphere(0.46, Es, 1e5, &h);
    /* two spheres R1 = 0.46, R2 = 0.3: effective R = R1 R2 / (R1 + R2) */
    bl_hertz_curvatures(0.46, 0.46, 0.3, 0.3, &A, &B);
    bl_hertz_solve(ctx, A, B, Es, 7e4, &h);
    check_sphere(0.46 * 0.3 / 0.76, Es, 7e4, &h);
    /* equal crossed cylinders R = 0.3 at right angles = sphere of radius R */
    bl_hertz_curvatures(0.3, INFINITY, INFINITY, 0.3, &A, &B);
    bl_hertz_solve(ctx, A, B, Es, 5e4, &h);
    check_sphere(0.3, Es, 5e4, &h);
    /* from_delta inverts solve */
    bl_hertz h2;
    bl_hertz_from_delta(ctx, A, B, Es, h.delta, &h2);
    ASSERT_NEAR(h2.a, h.a, 1e-12);
}

/* {A/B, b/a, a, delta, K_H} for A = 1/m, E* = 210e9/(2(1-0.3^2)), N = 1e5, from scipy. */
static const double ref[][5] = {
    {1, 1, 0.0068753443353707071, 9.4540719459828057e-05, 108785658644.08429},
    {0.7, 0.78848335160056937, 0.007283104393984878, 0.00010015436694670396, 99768895573.323608},
    {0.5, 0.63059570142809973, 0.0076627921377791057, 0.00010541722385567472, 92391631794.298187},
    {0.2, 0.34599908663735618, 0.008642457981348833, 0.00011940102913727085, 76645717638.920761},
    {0.1, 0.22224951924622141, 0.0093109187531481251, 0.00012951518705737745, 67845173012.813255},
    {0.05, 0.14432761519028428, 0.0099123786116064004, 0.00013918929172509825, 60896349990.896271},
    {0.02, 0.082842170517519007, 0.010614794595567034, 0.00015133691616357766, 53713404504.365005},
    {0.01, 0.054984018057118729, 0.011087327026870868, 0.00016009318091711371, 49367456178.908112},
    {0.001, 0.014733513154946793, 0.012397356870199924, 0.00018705789839187055, 39087322667.581818},
};

static void test_ratio_range(bl_ctx *ctx)
{
    double Es = 210e9 / (2 * (1 - 0.09));
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        bl_hertz h;
        ASSERT_EQ_INT(bl_hertz_solve(ctx, 1.0, 1.0 / ref[i][0], Es, 1e5, &h), 0);
        ASSERT_NEAR(h.b / h.a, ref[i][1], 1e-10);
        ASSERT_NEAR(h.a, ref[i][2], 1e-10);
        ASSERT_NEAR(h.delta, ref[i][3], 1e-10);
        ASSERT_NEAR(h.K, ref[i][4], 1e-10);
        /* swapped curvatures: the ellipse turns by 90 degrees */
        bl_hertz hs;
        bl_hertz_solve(ctx, 1.0 / ref[i][0], 1.0, Es, 1e5, &hs);
        ASSERT_NEAR(hs.b, h.a, 1e-12);
        ASSERT_NEAR(hs.a, h.b, 1e-12);
        ASSERT_NEAR(hs.K, h.K, 1e-12);
    }
}

static void test_boussinesq(bl_ctx *ctx)
{
    double Es = 210e9 / (2 * (1 - 0.09));
    const double ratios[] = {1.0, 0.4, 0.1, 0.03};
    for (int k = 0; k < 4; k++) {
        double A = 0.8, B = A / ratios[k];
        bl_hertz h;
        bl_hertz_solve(ctx, A, B, Es, 9e4, &h);
        double pts[][2] = {{0, 0}, {0.5, 0}, {0, 0.6}, {0.3, -0.4}, {-0.7, 0.2}};
        for (int p = 0; p < 5; p++) {
            double x = pts[p][0] * h.a, y = pts[p][1] * h.b;
            double u = boussinesq(&h, x, y);
            ASSERT_NEAR(u, h.delta - A * x * x - B * y * y, 2e-6);
        }
    }
}

static void test_bad_input(bl_ctx *ctx)
{
    bl_hertz h;
    ASSERT_TRUE(bl_hertz_solve(ctx, -1.0, 1.0, 1e11, 1e4, &h) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "curvature A");
    ASSERT_TRUE(bl_hertz_solve(ctx, 1.0, 0.0, 1e11, 1e4, &h) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "curvature B");
    ASSERT_TRUE(bl_hertz_solve(ctx, 1.0, 1.0, NAN, 1e4, &h) == BL_EINVAL);
    ASSERT_TRUE(bl_hertz_solve(ctx, 1.0, 1.0, 1e11, -5, &h) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "normal force");
    ASSERT_TRUE(bl_hertz_from_delta(ctx, 1.0, 1.0, 1e11, -1e-5, &h) == BL_EINVAL);
    /* zero load: zero ellipse but a valid stiffness */
    ASSERT_EQ_INT(bl_hertz_solve(ctx, 1.0, 2.0, 1e11, 0.0, &h), 0);
    ASSERT_TRUE(h.a == 0 && h.b == 0 && h.delta == 0 && h.K > 0);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    test_elliptic();
    test_closed_forms(ctx);
    test_ratio_range(ctx);
    test_boussinesq(ctx);
    test_bad_input(ctx);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
