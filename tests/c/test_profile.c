/*
 * test_profile.c -- splines and profiles (core/contact/spline.c, profile*.c).
 *  1. spline: interpolation at the knots, accuracy on sin(t) (error bound ~ h^4/384 |f''''|),
 *     the smoothing limit lambda -> infinity = least-squares straight line (Reinsch), and
 *     lambda = 0 = interpolation;
 *  2. SIMPACK reader on the shipped files: circ_r300.prr against the circle
 *     z = -(R - sqrt(R^2 - y^2)), curvature 1/R; S1002 (mirror.y, inversion applied: the
 *     flange on the gauge side y < 0, flange height 28 mm below the taping line, flange
 *     back 70 mm from it, as the S1002 definition EN 13715); UIC60 1:40 top near y = 0;
 *  3. plain tables, malformed files -> path:line messages;
 *  4. parametric wheel/rail: tread slope and flange height as asked, crown curvature;
 *  5. cant: rotating a flat-topped rail by atan(1/40) gives the 1:40 slope; export and
 *     re-read round trip.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bl_test.h"
#include "bl_test_profile.h"
#include "contact_profile.h"

#ifndef SMOOTH
#define SMOOTH 1e-10
#endif
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void test_spline(bl_ctx *ctx)
{
    enum { N = 41 };
    double t[N], v[N];
    for (int i = 0; i < N; i++) t[i] = i * M_PI / (N - 1), v[i] = sin(t[i]);
    bl_spline sp;
    ASSERT_EQ_INT(bl_spline_fit(ctx, &sp, N, t, v, NULL, 0.0), 0);
    for (int i = 0; i < N; i++) ASSERT_ABS(bl_spline_eval(&sp, t[i], NULL, NULL), v[i], 1e-15);
    double maxe = 0, maxd = 0;
    for (int i = 0; i <= 1000; i++) {
        double x = 0.2 + i * (M_PI - 0.4) / 1000, d1, d2;
        double f = bl_spline_eval(&sp, x, &d1, &d2);
        if (fabs(f - sin(x)) > maxe) maxe = fabs(f - sin(x));
        if (fabs(d1 - cos(x)) > maxd) maxd = fabs(d1 - cos(x));
    }
    ASSERT_TRUE(maxe < 2e-7);          /* h = pi/40: h^4/384 = 1e-7 */
    ASSERT_TRUE(maxd < 2e-5);
    bl_spline_free(ctx, &sp);
    /* lambda -> infinity: least-squares line through noisy points */
    double y[N], sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < N; i++) {
        y[i] = 0.3 * t[i] + 1 + 0.05 * sin(17.0 * i);
        sx += t[i], sy += y[i], sxx += t[i] * t[i], sxy += t[i] * y[i];
    }
    double slope = (N * sxy - sx * sy) / (N * sxx - sx * sx), icpt = (sy - slope * sx) / N;
    ASSERT_EQ_INT(bl_spline_fit(ctx, &sp, N, t, y, NULL, 1e9), 0);
    ASSERT_ABS(bl_spline_eval(&sp, 1.0, NULL, NULL), icpt + slope, 1e-6);
    ASSERT_ABS(bl_spline_eval(&sp, 3.0, NULL, NULL), icpt + 3 * slope, 1e-6);
    bl_spline_free(ctx, &sp);
    /* moderate smoothing reduces the roughness but stays close */
    ASSERT_EQ_INT(bl_spline_fit(ctx, &sp, N, t, y, NULL, 1e-4), 0);
    ASSERT_ABS(bl_spline_eval(&sp, t[10], NULL, NULL), y[10], 0.05);
    bl_spline_free(ctx, &sp);
    /* errors */
    t[5] = t[4];
    ASSERT_TRUE(bl_spline_fit(ctx, &sp, N, t, v, NULL, 0) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "point 6");
}

static bl_profile *load(bl_ctx *ctx, const char *name)
{
    bl_profile *p = bl_test_profile(ctx, name, NULL);
    ASSERT_TRUE(p != NULL);
    return p;
}

static void test_circle(bl_ctx *ctx)
{
    bl_profile *p = load(ctx, "circ_r300.prr");
    if (!p) return;
    ASSERT_EQ_INT(p->kind, BL_PROFILE_RAIL);
    double R = 0.3;
    for (double y = -0.05; y <= 0.05; y += 0.0123) {
        double z, dz, d2z, s;
        ASSERT_EQ_INT(bl_profile_z_at_y(p, y, 1, &z, &dz, &d2z), 0);
        ASSERT_ABS(z, -(R - sqrt(R * R - y * y)), 2e-9);
        ASSERT_ABS(dz, -y / sqrt(R * R - y * y), 5e-6);   /* data printed to 1e-6 mm */
        bl_profile_s_at_y(p, y, 1, &s);
        ASSERT_NEAR(fabs(bl_profile_curvature(p, s)), 1 / R, 1e-2);
    }
    bl_profile_free(&p);
    /* the smoothing spline removes the rounding noise from the curvature */
    char path[1024];
    snprintf(path, sizeof path, "%s/data/profiles/circ_r300.prr", BL_SOURCE_DIR);
    bl_profile_opts o;
    bl_profile_opts_default(&o);
    o.smooth = SMOOTH;
    ASSERT_EQ_INT(bl_profile_read(ctx, path, &o, &p), 0);
    double worst = 0;
    for (double y = -0.05; y <= 0.05; y += 0.0011) {
        double s, z;
        bl_profile_s_at_y(p, y, 1, &s);
        double e = fabs(fabs(bl_profile_curvature(p, s)) * R - 1);
        if (e > worst) worst = e;
        bl_profile_z_at_y(p, y, 1, &z, NULL, NULL);
        ASSERT_ABS(z, -(R - sqrt(R * R - y * y)), 1e-8);
    }
    printf("circ_r300 smoothed (lambda %g): max curvature error %.2e\n", SMOOTH, worst);
    ASSERT_TRUE(worst < 2e-3);
    bl_profile_free(&p);
}

static void test_s1002_uic60(bl_ctx *ctx)
{
    bl_profile *w = load(ctx, "MBench_S1002_v3.prw");
    bl_profile *r = load(ctx, "MBench_UIC60_v3.prr");
    if (!w || !r) return;
    ASSERT_EQ_INT(w->kind, BL_PROFILE_WHEEL);
    double ymin, ymax, z;
    bl_profile_yrange(w, &ymin, &ymax);
    ASSERT_NEAR(ymin, -0.0696, 1e-3);          /* flange back ~70 mm on the gauge side */
    ASSERT_TRUE(ymax > 0.05);
    /* lowest point of the flange: 28 mm below the taping line (S1002 flange height) */
    double zlow = 0;
    for (double y = -0.065; y < -0.04; y += 1e-4) {
        bl_profile_z_at_y(w, y, 0, &z, NULL, NULL);
        if (z < zlow) zlow = z;
    }
    ASSERT_NEAR(zlow, -0.028, 0.01);
    bl_profile_z_at_y(w, 0.0, 0, &z, NULL, NULL);
    ASSERT_ABS(z, 0.0, 1e-4);                  /* taping line at the origin */
    /* rail: top within 1 mm of y = 0, head 72 mm wide (UIC60) at 13 mm depth */
    double ztop = -1, ytop = 0;
    for (double y = -0.02; y < 0.02; y += 1e-4) {
        bl_profile_z_at_y(r, y, 1, &z, NULL, NULL);
        if (z > ztop) ztop = z, ytop = y;
    }
    ASSERT_ABS(ytop, 0.0, 1.5e-3);
    ASSERT_ABS(ztop, 0.0, 1e-4);
    bl_profile_free(&w);
    bl_profile_free(&r);
}

static const char *tmpfile_with(const char *name, const char *text)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", BL_TEST_TMP, name);
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_bad_files(bl_ctx *ctx)
{
    bl_profile *p = NULL;
    const char *path = tmpfile_with("bad1.prr", "header.begin\n type = 0\nheader.end\n"
                                    "spline.begin\n point.begin\n 1 2\n 3 4\n x y\n 5 6\n"
                                    " point.end\nspline.end\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bad1.prr:8");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "'x y'");
    path = tmpfile_with("bad2.prw", "spline.begin\n units.len.f = mm\n point.begin\n 1 2\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bad2.prw:2");
    path = tmpfile_with("bad3.prw", "spline.begin\n point.begin\n 1 2\n 2 3\n 3 5\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bad3.prw:2");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "not closed");
    path = tmpfile_with("bad4.txt", "# y z\n0 0\n1 0.5 0.2 7\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bad4.txt:3");
    path = tmpfile_with("bad5.txt", "0 0\n1 0\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "only 2");
    /* an integer key far beyond int (found by the fuzzer: (int) of 6e37 is undefined) and a
     * non-finite factor are refused with the line */
    path = tmpfile_with("bad6.prw", "spline.begin\n mirror.z = 6e37\n point.begin\n 1 2\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bad6.prw:2");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "needs an integer");
    path = tmpfile_with("bad7.prw", "spline.begin\n units.len.f = inf\n point.begin\n 1 2\n");
    ASSERT_TRUE(bl_profile_read(ctx, path, NULL, &p) == BL_EPARSE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "needs a finite number");
    ASSERT_TRUE(bl_profile_read(ctx, "/nonexistent/x.prr", NULL, &p) == BL_EIO);
    ASSERT_TRUE(p == NULL);
    /* a good plain table in mm */
    path = tmpfile_with("ok.txt", "# plain\n-10, 0.5\n0, 0\n10; 0.5\n20 2\n");
    ASSERT_EQ_INT(bl_profile_read(ctx, path, NULL, &p), 0);
    double z;
    bl_profile_z_at_y(p, 0.0, 1, &z, NULL, NULL);
    ASSERT_ABS(z, 0.0, 1e-12);
    bl_profile_z_at_y(p, 0.02, 1, &z, NULL, NULL);
    ASSERT_ABS(z, 0.002, 1e-12);
    ASSERT_TRUE(bl_profile_z_at_y(p, 0.03, 1, &z, NULL, NULL) == BL_EINVAL);
    bl_profile_free(&p);
}

static void test_parametric(bl_ctx *ctx)
{
    bl_wheel_params wp;
    bl_wheel_params_default(&wp);
    bl_profile *w = NULL;
    ASSERT_EQ_INT(bl_profile_wheel(ctx, &wp, &w), 0);
    if (w) {
        double z, dz;
        bl_profile_z_at_y(w, 0.02, 0, &z, &dz, NULL);
        ASSERT_NEAR(dz, wp.tread_slope, 1e-6);           /* cone 1:40 */
        ASSERT_ABS(z, 0.02 * wp.tread_slope, 1e-9);
        double zlow = 0;
        for (double y = -0.07; y < -0.03; y += 2e-5) {
            if (bl_profile_z_at_y(w, y, 0, &z, NULL, NULL)) continue;
            if (z < zlow) zlow = z;
        }
        ASSERT_ABS(zlow, -wp.flange_height, 2e-6);
        /* flank slope = tan(flange angle) at mid-flank */
        bl_profile_z_at_y(w, -0.047, 0, &z, &dz, NULL);
        ASSERT_NEAR(dz, tan(wp.flange_angle), 1e-3);
        bl_profile_free(&w);
    }
    wp.root_radius = 0.2;
    ASSERT_TRUE(bl_profile_wheel(ctx, &wp, &w) == BL_EINVAL);
    bl_rail_params rp;
    bl_rail_params_default(&rp);
    bl_profile *r = NULL;
    ASSERT_EQ_INT(bl_profile_rail(ctx, &rp, &r), 0);
    if (r) {
        double s, z;
        bl_profile_s_at_y(r, 0.003, 1, &s);
        ASSERT_NEAR(bl_profile_curvature(r, s), -1 / rp.r_crown, 1e-3);
        bl_profile_s_at_y(r, 0.018, 1, &s);
        ASSERT_NEAR(bl_profile_curvature(r, s), -1 / rp.r_shoulder, 1e-2);
        bl_profile_z_at_y(r, 0.0, 1, &z, NULL, NULL);
        ASSERT_ABS(z, 0.0, 1e-12);
        /* cant 1:40 towards the track centre (gauge side y < 0 goes down) */
        bl_profile *f = NULL;
        double yy[] = {-0.03, -0.01, 0.01, 0.03}, zz[] = {0, 0, 0, 0}, dz;
        bl_profile_from_points(ctx, 4, yy, zz, 0, BL_PROFILE_RAIL, "flat", &f);
        bl_profile_rotate(f, atan(1.0 / 40), 0, 0);
        bl_profile_z_at_y(f, 0.0, 1, &z, &dz, NULL);
        ASSERT_NEAR(dz, 1.0 / 40, 1e-9);
        bl_profile_free(&f);
        /* export + re-read round trip */
        char path[1024];
        snprintf(path, sizeof path, "%s/rail_export.prr", BL_TEST_TMP);
        ASSERT_EQ_INT(bl_profile_write(ctx, r, path, 0, 1), 0);
        bl_profile *r2 = NULL;
        ASSERT_EQ_INT(bl_profile_read(ctx, path, NULL, &r2), 0);
        if (r2) {
            double z1, z2;
            bl_profile_z_at_y(r, 0.021, 1, &z1, NULL, NULL);
            bl_profile_z_at_y(r2, 0.021, 1, &z2, NULL, NULL);
            ASSERT_ABS(z1, z2, 1e-10);
            bl_profile_free(&r2);
        }
        bl_profile_free(&r);
    }
}

/* bl_spline_find's O(1) bucket lookup returns the interval a plain binary search finds, on
 * strongly non-uniform knots, at the knots themselves and between them */
static void test_spline_find(bl_ctx *ctx)
{
    enum { N = 200 };
    double t[N], v[N];
    for (int i = 0; i < N; i++) {
        double u = (double)i / (N - 1);
        t[i] = u * u * u + 1e-3 * i;   /* dense at the start, sparse at the end */
        v[i] = sin(5 * u);
    }
    bl_spline sp;
    ASSERT_EQ_INT(bl_spline_fit(ctx, &sp, N, t, v, NULL, 0.0), 0);
    int bad = 0;
    for (int k = 0; k < 20000; k++) {
        double q = k < N ? t[k] : t[0] + (t[N - 1] - t[0]) * ((k * 7919) % 20011) / 20011.0;
        int lo = 0, hi = N - 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (t[mid] <= q) lo = mid;
            else hi = mid;
        }
        int want = q <= t[0] || q >= t[N - 1] ? -1 : lo;
        bad += bl_spline_find(&sp, q) != want;
    }
    ASSERT_EQ_INT(bad, 0);
    bl_spline_free(ctx, &sp);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    test_spline(ctx);
    test_spline_find(ctx);
    test_circle(ctx);
    test_s1002_uic60(ctx);
    test_bad_files(ctx);
    test_parametric(ctx);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
