/*
 * test_fastsim.c -- creep forces (core/contact/creep.c, core/contact/fastsim.c).
 *  1. linear theory = Kalker's formulas with the tabulated coefficients;
 *  2. FASTSIM -> linear theory for small creepages (xi, eta, spin force, Mz of eta): with
 *     the three flexibilities the simplified theory reproduces C11, C22, C23 exactly, so the
 *     remaining difference is the y-quadrature error 1/(4 ny^2);
 *  3. FASTSIM saturates at mu N for large creepage, in the direction opposing it;
 *  4. a creep curve Fx/(mu N) vs xi for a circular contact (pure creepage, parabolic bound)
 *     against the closed-form strip solution of Kalker's simplified theory (adhesion
 *     zone from the leading edge, slip zone behind; each strip integrated analytically,
 *     then over y by a 20001-point Simpson rule), and against the Johnson-Vermeulen
 *     (1964) cubic to within 1.2 % (the known agreement of the simplified theory with JV);
 *  5. JV / Shen-Hedrick-Elkins saturation values, odd symmetry, bad input.
 */
#include <math.h>

#include "bl_test.h"
#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static bl_creep_input base(void)
{
    bl_creep_input in;
    bl_creep_defaults(&in);
    in.a = 6e-3;
    in.b = 5e-3;
    in.N = 8e4;
    in.mu = 0.3;
    in.G = 8.2e10;
    in.nu = 0.28;
    return in;
}

static void test_linear(bl_ctx *ctx)
{
    bl_creep_input in = base();
    in.xi = 1e-4;
    in.eta = -2e-4;
    in.phi = 0.05;
    bl_creep_output o;
    bl_kalker k;
    bl_kalker_coeffs(ctx, in.a / in.b, in.nu, &k);
    ASSERT_EQ_INT(bl_creep_forces(ctx, BL_CREEP_LINEAR, &in, &o), 0);
    double c = sqrt(in.a * in.b), G = in.G;
    ASSERT_NEAR(o.Fx, -G * c * c * k.C11 * in.xi, 1e-14);
    ASSERT_NEAR(o.Fy, -G * c * c * k.C22 * in.eta - G * c * c * c * k.C23 * in.phi, 1e-14);
    ASSERT_NEAR(o.Mz, G * c * c * c * k.C23 * in.eta - G * c * c * c * c * k.C33 * in.phi,
                1e-14);
}

static void test_fastsim_small(bl_ctx *ctx)
{
    bl_creep_input in = base();
    in.nx = in.ny = 100;
    bl_creep_output f, l;
    double tol = 1.0 / (in.ny * in.ny);   /* y-midpoint quadrature error ~ 1/(2 ny^2) */
    /* longitudinal */
    in.xi = 1e-7;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
    bl_creep_forces(ctx, BL_CREEP_LINEAR, &in, &l);
    ASSERT_NEAR(f.Fx, l.Fx, tol);
    ASSERT_ABS(f.Fy, 0.0, 1e-9 * fabs(l.Fx));
    ASSERT_NEAR(f.adhesion, 1.0, 1e-12);
    /* lateral: Fy and the spin moment of eta (C23 term) */
    in.xi = 0;
    in.eta = 1e-7;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
    bl_creep_forces(ctx, BL_CREEP_LINEAR, &in, &l);
    ASSERT_NEAR(f.Fy, l.Fy, tol);
    /* the Mz of eta in the simplified theory uses L2 (C22) not C23: ratio known exactly:
     * Mz = pi a^3 b eta/(4 L2) = (3 pi/32) G a^2 b C22 eta */
    ASSERT_NEAR(f.Mz, 3 * M_PI / 32 * in.G * in.a * in.a * in.b *
                      (l.Fy / (-in.G * in.a * in.b * in.eta)) * in.eta, 3 * tol);
    /* spin: lateral force of phi (C23) */
    in.eta = 0;
    in.phi = 1e-5;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
    bl_creep_forces(ctx, BL_CREEP_LINEAR, &in, &l);
    ASSERT_NEAR(f.Fy, l.Fy, 3 * tol);
    ASSERT_TRUE(f.Mz < 0);    /* spin moment opposes the spin */
}

static void test_fastsim_saturation(bl_ctx *ctx)
{
    bl_creep_input in = base();
    bl_creep_output f;
    in.nx = in.ny = 50;
    in.xi = 0.05;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
    ASSERT_NEAR(f.Fx, -in.mu * in.N, 1e-3);
    ASSERT_TRUE(f.adhesion < 0.02);
    in.xi = 0.03;
    in.eta = -0.04;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
    ASSERT_NEAR(hypot(f.Fx, f.Fy), in.mu * in.N, 2e-3);
    /* FASTSIM's full-slip direction is that of (C11 xi, C22 eta) (L1 != L2) */
    bl_kalker k;
    bl_kalker_coeffs(ctx, in.a / in.b, in.nu, &k);
    ASSERT_NEAR(atan2(f.Fy, f.Fx), atan2(0.04 * k.C22, -0.03 * k.C11), 2e-3);
    /* elliptic bound saturates at the same mu N */
    in.parabolic = 0;
    in.eta = 0;
    in.xi = -0.05;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
    ASSERT_NEAR(f.Fx, in.mu * in.N, 3e-3);
}

/* Closed-form strip solution of the simplified theory, pure creepage, parabolic bound.
 * Strip half-length ay, adhesion traction k(ay - x), bound (mu p'/a^2)(ay^2 - x^2) with
 * mu p' = mu 2N/(pi a b); slip behind x_s = lam - ay, lam = k a^2/(mu p'). */
static double strip_force(double ay, double k, double a, double mup)
{
    double lam = k * a * a / mup;
    if (lam >= 2 * ay) return mup / (a * a) * 4.0 * ay * ay * ay / 3.0;
    double xs = lam - ay;
    return k * (ay - xs) * (ay - xs) / 2 +
           mup / (a * a) * (ay * ay * (xs + ay) - (xs * xs * xs + ay * ay * ay) / 3);
}

static double simplified_theory_fx(const bl_creep_input *in, double C11)
{
    double a = in->a, b = in->b, L1 = 8 * a / (3 * in->G * C11);
    double k = fabs(in->xi) / L1, mup = in->mu * 2 * in->N / (M_PI * a * b);
    int n = 20000;
    double h = 2 * b / n, s = 0;
    for (int i = 0; i <= n; i++) {
        double y = -b + i * h, r = 1 - y * y / (b * b);
        double ay = a * sqrt(r > 0 ? r : 0);
        double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        s += w * strip_force(ay, k, a, mup);
    }
    return s * h / 3;
}

static void test_creep_curve(bl_ctx *ctx)
{
    bl_creep_input in = base();
    in.a = in.b = 5e-3;        /* circular contact */
    in.nx = in.ny = 200;
    bl_kalker k;
    bl_kalker_coeffs(ctx, 1.0, in.nu, &k);
    double muN = in.mu * in.N, xsat = muN / (in.G * in.a * in.b * k.C11);
    const double u[] = {0.1, 0.3, 0.6, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0};
    double maxdev = 0;
    for (int i = 0; i < 9; i++) {
        in.xi = u[i] * xsat;   /* u = linear force / (mu N) */
        bl_creep_output f;
        bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &f);
        double ref = simplified_theory_fx(&in, k.C11);
        ASSERT_NEAR(-f.Fx, ref, 3e-4);
        double jv = u[i] < 3 ? u[i] - u[i] * u[i] / 3 + u[i] * u[i] * u[i] / 27 : 1.0;
        double dev = fabs(-f.Fx / muN - jv);
        if (dev > maxdev) maxdev = dev;
        bl_creep_output j;
        bl_creep_forces(ctx, BL_CREEP_JV, &in, &j);
        ASSERT_NEAR(-j.Fx / muN, jv, 1e-12);
    }
    ASSERT_TRUE(maxdev < 0.012);
    printf("FASTSIM vs Johnson-Vermeulen, circular contact: max |dF|/(mu N) = %.4f\n", maxdev);
}

static void test_saturation_laws(bl_ctx *ctx)
{
    bl_creep_input in = base();
    bl_creep_output o, l;
    in.xi = 2e-4;
    in.eta = 1e-4;
    in.phi = 0.8;
    bl_creep_forces(ctx, BL_CREEP_LINEAR, &in, &l);
    bl_creep_forces(ctx, BL_CREEP_SHE, &in, &o);
    double u = hypot(l.Fx, l.Fy) / (in.mu * in.N);
    double s = (u < 3 ? u - u * u / 3 + u * u * u / 27 : 1) / u;
    ASSERT_NEAR(o.Fx, s * l.Fx, 1e-12);
    ASSERT_NEAR(o.Fy, s * l.Fy, 1e-12);
    ASSERT_NEAR(o.Mz, s * l.Mz, 1e-12);
    /* large creepage: exactly mu N */
    in.xi = 0.5;
    bl_creep_forces(ctx, BL_CREEP_SHE, &in, &o);
    ASSERT_NEAR(hypot(o.Fx, o.Fy), in.mu * in.N, 1e-12);
    /* odd symmetry of FASTSIM in (xi, eta, phi) */
    in.xi = 3e-4;
    in.eta = -2e-4;
    in.phi = 0.3;
    bl_creep_output p, m;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &p);
    in.xi = -in.xi;
    in.eta = -in.eta;
    in.phi = -in.phi;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &m);
    ASSERT_NEAR(p.Fx, -m.Fx, 1e-12);
    ASSERT_NEAR(p.Fy, -m.Fy, 1e-12);
    ASSERT_NEAR(p.Mz, -m.Mz, 1e-12);
}

static void test_bad(bl_ctx *ctx)
{
    bl_creep_input in = base();
    bl_creep_output o;
    in.a = 0;
    ASSERT_TRUE(bl_creep_forces(ctx, BL_CREEP_LINEAR, &in, &o) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "a must be > 0");
    in = base();
    in.xi = NAN;
    ASSERT_TRUE(bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &o) == BL_EINVAL);
    in = base();
    in.nx = 0;
    ASSERT_TRUE(bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &o) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "grid");
    in = base();
    in.N = 0;
    in.xi = 0.01;
    ASSERT_EQ_INT(bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &o), 0);
    ASSERT_TRUE(o.Fx == 0 && o.Fy == 0 && o.Mz == 0);
    ASSERT_EQ_INT(bl_creep_method("fastsim"), BL_CREEP_FASTSIM);
    ASSERT_EQ_INT(bl_creep_method("kalker"), -1);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    test_linear(ctx);
    test_fastsim_small(ctx);
    test_fastsim_saturation(ctx);
    test_creep_curve(ctx);
    test_saturation_laws(ctx);
    test_bad(ctx);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
