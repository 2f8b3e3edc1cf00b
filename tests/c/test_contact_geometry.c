/*
 * test_contact_geometry.c -- rigid wheelset contact geometry (core/contact/contact_geometry.c).
 *  1. analytic: conical wheels (slope gamma) on circular rail heads (R = 300 mm, the
 *     shipped circ_r300.prr), closed form linearised in y: the rail contact point sits
 *     where the rail slope equals the cone slope in the track frame,
 *     y_r = -R sin(atan(gamma) + phi) (left: - phi), contact angle atan(gamma) +- phi; the
 *     wheel contact moves by y + (R + r0) phi along the cone, so dr = 2 gamma (y + (R + r0)
 *     phi); vertical contact on both sides (rail contact heights differing by
 *     -2 R gamma phi) gives the roll phi = dr / (2 (e + R gamma)) (e = half the lateral
 *     distance of the contact points), hence the equivalent conicity
 *     lambda = gamma / (1 - gamma (R + r0) / (e + R gamma))  (secant and harmonic);
 *  2. S1002 on UIC60 1:40 (the Manchester contact benchmark profiles, gauge 1435 mm,
 *     flange back 1360 mm, r0 = 460 mm, case as set up in CONTACT's example
 *     mbench_a22_right.inp: y = 0 : 0.5 : 10 mm with yaw 2.4 mrad per mm): the contact
 *     jumps to the flange between y = 6.0 and 6.5 mm, and the wheelset roll angle agrees
 *     in magnitude with the benchmark's prescribed roll (values below) to a few percent;
 *  3. derailment and bad input are errors with a message.
 */
#include <math.h>
#include <stdio.h>

#include "bl_test.h"
#include "bl_test_profile.h"
#include "contact_geometry.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static bl_profile *load(bl_ctx *ctx, const char *name) { return bl_test_profile(ctx, name, NULL); }

static void test_cone_on_circle(bl_ctx *ctx)
{
    const double gam = 0.025, R = 0.3;
    double yy[2] = {-0.07, 0.07}, zz[2] = {-0.07 * gam, 0.07 * gam};
    bl_profile *w = NULL, *r = load(ctx, "circ_r300.prr");
    bl_profile_from_points(ctx, 2, yy, zz, 0, BL_PROFILE_WHEEL, "cone", &w);
    ASSERT_TRUE(w == NULL);                      /* needs >= 3 points */
    double y3[3] = {-0.07, 0, 0.07}, z3[3] = {-0.07 * gam, 0, 0.07 * gam};
    ASSERT_EQ_INT(bl_profile_from_points(ctx, 3, y3, z3, 0, BL_PROFILE_WHEEL, "cone", &w), 0);
    if (!w || !r) return;
    bl_geom_params p;
    bl_geom_params_default(&p);
    p.wheel = w;
    p.rail = r;
    /* place the taping line above the rail's gauge point (14 mm deep on the circle) */
    double ygp = -sqrt(R * R - (R - 0.014) * (R - 0.014));
    p.fb_pos = -(0.5 * p.gauge - ygp - 0.5 * p.flange_back);
    bl_geometry *g = NULL;
    ASSERT_EQ_INT(bl_geometry_new(ctx, &p, &g), 0);
    if (!g) return;
    double yr0 = -R * gam / sqrt(1 + gam * gam);
    double e = 0.5 * p.gauge - ygp + yr0;
    double ee = e + R * gam;      /* the rail heights differ by -2 R gamma phi */
    double lam_exact = gam / (1 - gam * (R + p.r0) / ee);
    const double shifts[] = {0.0, 0.002, 0.005, -0.004};
    for (int i = 0; i < 4; i++) {
        bl_geom_row row;
        double y = shifts[i];
        ASSERT_EQ_INT(bl_geometry_eval(g, y, 0.0, &row), 0);
        double phi = lam_exact * y / ee;
        ASSERT_ABS(row.roll, phi, 1e-3 * fabs(phi) + 1e-9);
        ASSERT_ABS(row.right.y_rail, -R * sin(atan(gam) + phi), 1e-6);
        ASSERT_ABS(row.left.y_rail, -R * sin(atan(gam) - phi), 1e-6);
        ASSERT_ABS(row.right.angle, atan(gam) + phi, 1e-5);
        ASSERT_ABS(row.dr, 2 * lam_exact * y, 1e-3 * 2 * lam_exact * 0.005);
        if (y != 0) ASSERT_NEAR(row.conicity, lam_exact, 1e-3);
        ASSERT_NEAR(row.right.r, p.r0 - gam * row.right.y_wheel, 1e-12);
    }
    double lam;
    ASSERT_EQ_INT(bl_geometry_conicity(g, 0.004, 16, &lam), 0);
    ASSERT_NEAR(lam, lam_exact, 1e-3);
    printf("cone on circle: conicity %.6f, closed form %.6f (cone slope %.3f)\n", lam,
           lam_exact, gam);
    bl_geometry_free(&g);
    bl_profile_free(&w);
    bl_profile_free(&r);
}

/* Manchester benchmark roll angles as given in CONTACT's mbench_a22_right.inp
 * (ROLL column, rad; CONTACT's sign convention is opposite): {y [mm], |roll|}. */
static const double bench_roll[][2] = {
    {1.0, 5.049e-5}, {2.0, 1.1280e-4}, {4.0, 2.5570e-4}, {5.0, 3.5540e-4},
    {6.0, 6.2720e-4}, {6.5, 4.3760e-3}, {8.0, 8.6060e-3}, {10.0, 1.126431e-2},
};

static void test_s1002_uic60(bl_ctx *ctx)
{
    bl_profile *w = load(ctx, "MBench_S1002_v3.prw"), *r = load(ctx, "MBench_UIC60_v3.prr");
    if (!w || !r) return;
    bl_geom_params p;
    bl_geom_params_default(&p);
    p.wheel = w;
    p.rail = r;                      /* the MBench rail is canted 1:40 within the profile */
    bl_geometry *g = NULL;
    ASSERT_EQ_INT(bl_geometry_new(ctx, &p, &g), 0);
    if (!g) return;
    bl_geom_row a, b;
    ASSERT_EQ_INT(bl_geometry_eval(g, 0.0060, 0.0144, &a), 0);
    ASSERT_EQ_INT(bl_geometry_eval(g, 0.0065, 0.0156, &b), 0);
    ASSERT_TRUE(a.right.angle < 30 * M_PI / 180);      /* still root/tread at 6.0 mm */
    ASSERT_TRUE(b.right.angle > 60 * M_PI / 180);      /* flange at 6.5 mm */
    printf("flange jump: y = 6.0 mm angle %.1f deg -> 6.5 mm angle %.1f deg\n",
           a.right.angle * 180 / M_PI, b.right.angle * 180 / M_PI);
    for (size_t i = 0; i < sizeof bench_roll / sizeof bench_roll[0]; i++) {
        double y = bench_roll[i][0] * 1e-3, yaw = bench_roll[i][0] * 2.4e-3;
        bl_geom_row row;
        ASSERT_EQ_INT(bl_geometry_eval(g, y, yaw, &row), 0);
        double tol = y < 1.5e-3 ? 0.1 : 0.05;
        ASSERT_NEAR(row.roll, bench_roll[i][1], tol);
        ASSERT_TRUE(row.dr > 0);
    }
    /* symmetry: y -> -y swaps the sides */
    bl_geom_row m;
    bl_geometry_eval(g, -0.003, 0.0, &m);
    bl_geometry_eval(g, 0.003, 0.0, &a);
    ASSERT_NEAR(m.left.y_rail, a.right.y_rail, 1e-5);
    ASSERT_NEAR(m.dr, -a.dr, 1e-5);
    /* far beyond flange contact: derailment is reported, not a crash */
    ASSERT_TRUE(bl_geometry_eval(g, 0.05, 0.0, &m) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "derailment");
    ASSERT_TRUE(bl_geometry_eval(g, NAN, 0.0, &m) == BL_EINVAL);
    bl_geometry_free(&g);
    /* bad input */
    p.fb_pos = 0.5;
    ASSERT_TRUE(bl_geometry_new(ctx, &p, &g) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "do not overlap");
    bl_geom_params_default(&p);
    p.wheel = r;
    p.rail = w;
    ASSERT_TRUE(bl_geometry_new(ctx, &p, &g) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "swapped");
    p.wheel = w;
    p.rail = r;
    p.gauge = 1.0;
    ASSERT_TRUE(bl_geometry_new(ctx, &p, &g) == BL_EINVAL);
    bl_profile_free(&w);
    bl_profile_free(&r);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    test_cone_on_circle(ctx);
    test_s1002_uic60(ctx);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
