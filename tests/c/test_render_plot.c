/*
 * test_render_plot.c -- line plots: values land at the pixels the axes mapping predicts
 * (a straight line y = 2x + 1 and a sine, sampled at known data points), the axes frame
 * and tick marks are drawn, the legend appears only in its corner (image with and without
 * the legend differ only there), an inset shows the zoom range and outlines it on the main
 * axes, CSV export round-trips (shared-x wide form and long form, the y unit kept in the
 * column names), bad input is reported.  Degenerate data (constant, single point, zero
 * range, huge and tiny ranges, large offsets, the dashed zig-zag of issue 13 that hung)
 * with every series and plot option must finish (a watchdog timer sets the interrupt flag,
 * which turns a hang into a reported failure), and a plot interrupted half way (Ctrl-C:
 * the context's interrupt flag set from a signal handler) returns BL_EINTR promptly.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include "bl_test.h"
#include "plot.h"

static int near_colour(unsigned a, unsigned b, int tol)
{
    for (int s = 0; s < 24; s += 8)
        if (abs((int)((a >> s) & 255) - (int)((b >> s) & 255)) > tol) return 0;
    return 1;
}

/* Is there a pixel of colour c within r pixels of (x, y)? */
static int colour_around(const bl_image *img, double x, double y, unsigned c, int r, int tol)
{
    for (int dy = -r; dy <= r; dy++)
        for (int dx = -r; dx <= r; dx++)
            if (near_colour(bl_image_get(img, (int)x + dx, (int)y + dy), c, tol)) return 1;
    return 0;
}

/* Is there a dark grey pixel (all channels below lim, nearly equal) within r of (x, y)? */
static int dark_around(const bl_image *img, double x, double y, int r, int lim)
{
    for (int dy = -r; dy <= r; dy++)
        for (int dx = -r; dx <= r; dx++) {
            unsigned c = bl_image_get(img, (int)x + dx, (int)y + dy);
            int R = (c >> 16) & 255, G = (c >> 8) & 255, B = c & 255;
            if (R < lim && G < lim && B < lim && abs(R - G) < 12 && abs(G - B) < 12) return 1;
        }
    return 0;
}

static void map(const bl_plot_axes *a, double x, double y, double *px, double *py)
{
    *px = a->left + (x - a->x0) / (a->x1 - a->x0) * (a->right - a->left);
    *py = a->bottom - (y - a->y0) / (a->y1 - a->y0) * (a->bottom - a->top);
}


/* ---- watchdog: SIGALRM sets the context's interrupt flag (what Ctrl-C does) ---------- */

static bl_ctx *volatile g_alarm_ctx;

static void on_alarm(int sig)
{
    (void)sig;
    if (g_alarm_ctx) bl_ctx_interrupt(g_alarm_ctx);
}

static void arm(bl_ctx *ctx, double seconds)
{
    g_alarm_ctx = ctx;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_alarm;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGALRM, &sa, NULL);
    struct itimerval it;
    memset(&it, 0, sizeof it);
    it.it_value.tv_sec = (time_t)seconds;
    it.it_value.tv_usec = (suseconds_t)((seconds - (double)(time_t)seconds) * 1e6);
    setitimer(ITIMER_REAL, &it, NULL);
}

static void disarm(void)
{
    struct itimerval it;
    memset(&it, 0, sizeof it);
    setitimer(ITIMER_REAL, &it, NULL);
    g_alarm_ctx = NULL;
}

/* Every option on degenerate data finishes (within the watchdog's 20 s) and draws. */
static void degenerate_plots(bl_ctx *ctx)
{
    static const double zx[4] = {0, 1, 2, 3}, zy[4] = {0, 10, -10, 0};  /* issue 13 */
    static const double cx[4] = {0, 1, 2, 3}, cy[4] = {5, 5, 5, 5};      /* constant */
    static const double px[1] = {2}, py[1] = {3};                        /* single point */
    static const double ox[3] = {0, 0, 0}, oy[3] = {0, 0, 0};            /* zero range */
    static const double hx[3] = {-1e300, 0, 1e300}, hy[3] = {1e300, -1e300, 1e300};
    static const double fx[3] = {-1.7e308, 0, 1.7e308}, fy[3] = {1.7e308, -1.7e308, 0};
    static const double tx[3] = {0, 1e-300, 2e-300}, ty[3] = {0, -1e-300, 1e-300};
    static const double gx[3] = {1e17, 1e17 + 16, 1e17 + 32}, gy[3] = {1, 2, 1};
    static const double nx[5] = {0, 1, NAN, 3, 4}, ny[5] = {1, NAN, 2, 3, INFINITY};
    struct { const char *name; int n; const double *x, *y; } data[] = {
        {"zigzag", 4, zx, zy}, {"constant", 4, cx, cy}, {"single", 1, px, py},
        {"zero", 3, ox, oy}, {"huge", 3, hx, hy}, {"full range", 3, fx, fy},
        {"tiny", 3, tx, ty}, {"offset", 3, gx, gy}, {"nan breaks", 5, nx, ny}};
    int nd = (int)(sizeof data / sizeof data[0]), done = 0, drawn = 0;
    arm(ctx, 20);
    for (int d = 0; d < nd; d++)
        for (int variant = 0; variant < 8; variant++) {
            bl_series s = {data[d].name, data[d].n, data[d].x, data[d].y, 0, 0, 0, 0, 0};
            s.dashed = variant & 1;
            s.markers = (variant >> 1) & 1;
            s.width = variant & 4 ? 12 : 0;
            bl_plot_opts o;
            bl_plot_opts_default(&o);
            o.width = 400, o.height = 260;
            o.title = "degenerate", o.xlabel = "x [m]", o.ylabel = "y [m]";
            o.legend = 1 + variant % 4;
            o.grid = variant < 4;
            if (variant >= 6) { /* an inset and given ranges around the data */
                o.ninsets = 1;
                o.inset[0] = (bl_inset){{-1, 4}, 0, {0, 0}, {0.5, 0.1, 0.4, 0.4}};
                o.has_yrange = 1, o.yrange[0] = -20, o.yrange[1] = 20;
            }
            bl_image *img = NULL;
            int st = bl_plot_render(ctx, &o, &s, 1, &img, NULL);
            if (st != BL_OK)
                fprintf(stderr, "degenerate plot '%s' variant %d: %s (%s)\n", data[d].name,
                        variant, bl_status_name(st), bl_ctx_message(ctx));
            done += st == BL_OK;
            if (img) {
                int ink = 0; /* non-white pixels: at least the frame and the labels */
                for (int y = 0; y < img->h; y += 2)
                    for (int x = 0; x < img->w; x += 2) ink += bl_image_get(img, x, y) != 0xffffff;
                drawn += ink > 200;
            }
            bl_image_free(&img);
        }
    /* empty: an error naming the series, at once */
    bl_series empty = {"empty", 0, zx, zy, 0, 0, 0, 0, 0};
    bl_plot_opts eo;
    bl_plot_opts_default(&eo);
    bl_image *eimg = NULL;
    ASSERT_EQ_INT(bl_plot_render(ctx, &eo, &empty, 1, &eimg, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "series 1 ('empty') has no points");
    ASSERT_TRUE(eimg == NULL);
    disarm();
    ASSERT_EQ_INT(done, 8 * nd);
    ASSERT_EQ_INT(drawn, 8 * nd);
    bl_ctx_clear(ctx);
}

/* A heavy plot (a wide dashed zig-zag of 400 000 points, 200 segments per pixel column,
 * each across the whole height of the 2000 x 1400 image: minutes of drawing) interrupted
 * after 0.2 s returns BL_EINTR within a second and hands back no image; the CSV writer
 * stops likewise and leaves no file. */
static void interrupted_plot(bl_ctx *ctx)
{
    enum { NP = 400000 };
    double *x = malloc(NP * sizeof *x), *y = malloc(NP * sizeof *y);
    if (!x || !y) {
        free(x), free(y);
        ASSERT_TRUE(0);
        return;
    }
    for (int i = 0; i < NP; i++) x[i] = i * (2000.0 / NP), y[i] = i % 2 ? 1 : -1;
    bl_series s = {"heavy", NP, x, y, 0, 0, 30, 1, 1};
    bl_plot_opts o;
    bl_plot_opts_default(&o);
    o.width = 2000, o.height = 1400;
    bl_image *img = NULL;
    double t0 = bl_time_now();
    arm(ctx, 0.2);
    int st = bl_plot_render(ctx, &o, &s, 1, &img, NULL);
    double dt = bl_time_now() - t0;
    disarm();
    ASSERT_EQ_INT(st, BL_EINTR);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "interrupted by user during plot");
    ASSERT_TRUE(img == NULL);
    ASSERT_TRUE(dt < 1.2);
    fprintf(stderr, "interrupted plot: returned %.3f s after the start (interrupt at 0.2 s)\n", dt);
    ASSERT_TRUE(ctx->interrupt == 0); /* the flag is consumed */
    bl_ctx_clear(ctx);
    /* interrupt already pending when the CSV writer starts: no file */
    const char *csv = BL_TEST_TMP "/plot_interrupted.csv";
    remove(csv);
    bl_ctx_interrupt(ctx);
    ASSERT_EQ_INT(bl_plot_csv(ctx, &s, 1, "x", "y", csv), BL_EINTR);
    ASSERT_TRUE(access(csv, F_OK) != 0);
    bl_ctx_clear(ctx);
    free(x);
    free(y);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    enum { N = 201 };
    static double x[N], y1[N], y2[N];
    for (int i = 0; i < N; i++) {
        x[i] = i * 0.05;             /* 0 .. 10 s */
        y1[i] = 2 * x[i] + 1;        /* 1 .. 21 */
        y2[i] = 10 + 8 * sin(x[i]);  /* 2 .. 18 */
    }
    bl_series s[2];
    memset(s, 0, sizeof s);
    s[0] = (bl_series){"line", N, x, y1, 1, 0xd62728, 2, 0, 0};
    s[1] = (bl_series){"sine", N, x, y2, 0, 0, 2, 0, 0};
    bl_plot_opts o;
    bl_plot_opts_default(&o);
    o.width = 800, o.height = 500;
    o.xlabel = "time [s]", o.ylabel = "force [kN]", o.title = "known series";
    o.has_xrange = 1, o.xrange[0] = 0, o.xrange[1] = 10;
    o.has_yrange = 1, o.yrange[0] = 0, o.yrange[1] = 25;
    bl_image *img = NULL, *nolegend = NULL;
    bl_plot_axes ax;
    ASSERT_EQ_INT(bl_plot_render(ctx, &o, s, 2, &img, &ax), 0);
    ASSERT_NEAR(ax.x0, 0, 1e-15);
    ASSERT_NEAR(ax.x1, 10, 1e-15);
    ASSERT_NEAR(ax.y1, 25, 1e-15);
    if (img) {
        /* series at the predicted pixels (line colour given, sine the palette's 2nd) */
        int hits1 = 0, hits2 = 0;
        for (int k = 1; k < 10; k++) {
            double px, py;
            map(&ax, k, 2 * k + 1, &px, &py);
            hits1 += colour_around(img, px, py, 0xd62728, 1, 40);
            map(&ax, k, 10 + 8 * sin(k), &px, &py);
            hits2 += colour_around(img, px, py, bl_plot_palette(1), 1, 40);
        }
        ASSERT_EQ_INT(hits1, 9);
        ASSERT_TRUE(hits2 >= 8); /* one sample may sit under the legend or the other line */
        /* and not where the series is not: (5, 2) is background or grid */
        double px, py;
        map(&ax, 5.3, 2.2, &px, &py);
        ASSERT_TRUE(!colour_around(img, px, py, 0xd62728, 2, 60));
        /* axes frame: dark pixels along the left and bottom edges */
        int dark = 0;
        for (int t = 1; t < 20; t++) {
            double fx = ax.left + t * (ax.right - ax.left) / 20, fy = ax.top + t * (ax.bottom - ax.top) / 20;
            int db = dark_around(img, fx, ax.bottom, 1, 90), dl = dark_around(img, ax.left, fy, 1, 90);
            dark += db + dl;
        }
        ASSERT_TRUE(dark >= 37); /* the sine starts on the left edge at y = 10 and covers one sample */
        /* a tick mark below the axis at x = 2 (nice ticks 0, 2, 4 ...) */
        map(&ax, 2, 0, &px, &py);
        ASSERT_TRUE(colour_around(img, px, ax.bottom + 0.2 * (o.height / 32.0), 0x202020, 1, 40));
    }
    /* the legend: differences between with/without only in the upper-right quarter */
    o.legend = BL_LEGEND_NONE;
    ASSERT_EQ_INT(bl_plot_render(ctx, &o, s, 2, &nolegend, NULL), 0);
    if (img && nolegend) {
        int inside = 0, outside = 0;
        double mx = 0.5 * (ax.left + ax.right), my = 0.5 * (ax.top + ax.bottom);
        for (int yy = 0; yy < img->h; yy++)
            for (int xx = 0; xx < img->w; xx++)
                if (bl_image_get(img, xx, yy) != bl_image_get(nolegend, xx, yy)) {
                    if (xx > mx && yy < my) inside++;
                    else outside++;
                }
        ASSERT_TRUE(inside > 200);
        ASSERT_EQ_INT(outside, 0);
        /* the legend swatch of the first series is red */
        int red = 0;
        for (int yy = (int)ax.top; yy < my; yy++)
            for (int xx = (int)mx; xx < ax.right; xx++)
                red += bl_image_get(img, xx, yy) != bl_image_get(nolegend, xx, yy) &&
                       near_colour(bl_image_get(img, xx, yy), 0xd62728, 30);
        ASSERT_TRUE(red > 20);
    }
    bl_image_free(&img);
    bl_image_free(&nolegend);
    /* inset zooming on x in [4, 5]: the zoom outline is drawn on the main axes */
    o.legend = BL_LEGEND_UR;
    o.ninsets = 1;
    o.inset[0] = (bl_inset){{4, 5}, 0, {0, 0}, {0.08, 0.05, 0.35, 0.35}};
    ASSERT_EQ_INT(bl_plot_render(ctx, &o, s, 2, &img, &ax), 0);
    if (img) {
        double zx, zy, ix, iy;
        /* left edge of the (dashed) outline: grey pixels along x = 4 between the data's
         * y range in [4, 5] (9 .. 11 for the line, widened) */
        int grey = 0;
        for (double yv = 9.2; yv < 10.8; yv += 0.05) {
            map(&ax, 4, yv, &zx, &zy);
            grey += dark_around(img, zx, zy, 1, 200);
        }
        ASSERT_TRUE(grey > 8);
        /* inset box: its frame at 8 % / 5 % of the axes from the top left */
        ix = ax.left + 0.08 * (ax.right - ax.left);
        iy = ax.top + 0.05 * (ax.bottom - ax.top);
        ASSERT_TRUE(colour_around(img, ix, iy + 20, 0x202020, 1, 40));
        bl_png_write(ctx, img, BL_TEST_TMP "/plot_inset.png");
    }
    bl_image_free(&img);

    /* reference PNG (a regression guard of the whole plot: layout, font, ticks, legend);
     * BALLAST_UPDATE_REFS=1 rewrites it, a mismatch writes actual and diff images */
    {
        bl_plot_opts r;
        bl_plot_opts_default(&r);
        r.width = 320, r.height = 200, r.xlabel = "time [s]", r.ylabel = "u_z [mm]";
        r.title = "reference";
        bl_image *got = NULL, *want = NULL, *diff = NULL;
        ASSERT_EQ_INT(bl_plot_render(ctx, &r, s, 2, &got, NULL), 0);
        const char *ref = BL_SOURCE_DIR "/tests/data/render/plot_ref.png";
        const char *upd = getenv("BALLAST_UPDATE_REFS");
        if (got && upd && *upd == '1') bl_png_write(ctx, got, ref);
        ASSERT_EQ_INT(bl_png_read(ctx, ref, &want), 0);
        if (got && want) {
            int maxd;
            double frac = bl_image_compare(got, want, 40, &maxd, &diff);
            ASSERT_TRUE(frac >= 0 && frac < 0.01);
            if (!(frac >= 0 && frac < 0.01)) {
                fprintf(stderr, "plot reference mismatch: %.3f %% of pixels (max %d)\n", 100 * frac, maxd);
                bl_png_write(ctx, got, BL_TEST_TMP "/plot_ref_actual.png");
                if (diff) bl_png_write(ctx, diff, BL_TEST_TMP "/plot_ref_diff.png");
            }
        }
        bl_image_free(&got);
        bl_image_free(&want);
        bl_image_free(&diff);
    }

    /* CSV: wide form (shared x), then long form */
    const char *csv = BL_TEST_TMP "/plot.csv";
    ASSERT_EQ_INT(bl_plot_csv(ctx, s, 2, "time [s]", "force [kN]", csv), 0);
    FILE *f = fopen(csv, "r");
    char line[256] = "";
    if (f) {
        /* the y unit of the axis label goes with every series column */
        ASSERT_TRUE(fgets(line, sizeof line, f) != NULL);
        ASSERT_STR_CONTAINS(line, "time [s],line [kN],sine [kN]\n");
        for (int k = 0; k <= 100; k++) ASSERT_TRUE(fgets(line, sizeof line, f) != NULL);
        double a, b, c;
        ASSERT_EQ_INT(sscanf(line, "%lf,%lf,%lf", &a, &b, &c), 3);
        ASSERT_NEAR(a, 5.0, 1e-12);
        ASSERT_NEAR(b, 11.0, 1e-9);
        ASSERT_NEAR(c, 10 + 8 * sin(5.0), 1e-9);
        fclose(f);
    }
    /* a label naming its own unit keeps it; an unlabelled series is headed by the y label */
    s[0].label = "line [N]";
    s[1].label = NULL;
    ASSERT_EQ_INT(bl_plot_csv(ctx, s, 2, "t [s]", "force [kN]", csv), 0);
    f = fopen(csv, "r");
    if (f) {
        ASSERT_TRUE(fgets(line, sizeof line, f) != NULL);
        ASSERT_STR_CONTAINS(line, "t [s],line [N],force [kN]\n");
        fclose(f);
    }
    s[0].label = "line";
    s[1].label = "sine";
    s[1].n = 50;
    ASSERT_EQ_INT(bl_plot_csv(ctx, s, 2, NULL, "uz [mm]", csv), 0);
    f = fopen(csv, "r");
    if (f) {
        int rows = 0;
        ASSERT_TRUE(fgets(line, sizeof line, f) != NULL);
        ASSERT_STR_CONTAINS(line, "series,x,uz [mm]");
        while (fgets(line, sizeof line, f)) rows++;
        ASSERT_EQ_INT(rows, N + 50);
        fclose(f);
    }
    degenerate_plots(ctx);
    interrupted_plot(ctx);
    /* bad input */
    double nan1[1] = {NAN};
    bl_series bad = {"empty", 1, nan1, nan1, 0, 0, 0, 0, 0};
    ASSERT_EQ_INT(bl_plot_render(ctx, &o, &bad, 1, &img, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "series 1 ('empty') has no finite point");
    o.width = 0;
    ASSERT_EQ_INT(bl_plot_render(ctx, &o, s, 2, &img, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "image size 0 x 500");
    o.width = 400;
    o.yrange[1] = -1;
    ASSERT_EQ_INT(bl_plot_png(ctx, &o, s, 2, BL_TEST_TMP "/plot_bad.png"), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "yrange {0, -1} must have min < max");
    ASSERT_TRUE(access(BL_TEST_TMP "/plot_bad.png", F_OK) != 0);
    ASSERT_EQ_INT(bl_plot_csv(ctx, s, 2, NULL, NULL, "/nonexistent-dir/p.csv"), BL_EIO);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "cannot write '/nonexistent-dir/p.csv'");
    bl_ctx_clear(ctx);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
