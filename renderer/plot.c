/*
 * plot.c -- line plots (see plot.h).
 *
 * Layout: the tick labels are formatted first so the left margin fits the widest one; the
 * axis ranges are the data ranges (x tight, y padded by 4 %) unless given, with ticks at
 * Heckbert's nice numbers (overlay.c).  Series are clipped to the axes rectangle with the
 * Liang-Barsky algorithm (Y.-D. Liang and B. A. Barsky, "A new concept and method for line
 * clipping", ACM TOG 3 (1984) 1-22) and drawn as anti-aliased polylines.  An inset is a
 * second axes box inside the first showing a zoom range, and the zoomed region is outlined
 * (dashed) on the main axes.  The default colour cycle is the Tableau 10 palette
 * (matplotlib's "tab10").
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic.h"
#include "plot.h"
#include "render.h"

static const unsigned palette[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                     0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};

/* the light halves of Tableau 20 (matplotlib "tab20"), for categories 11..20 */
static const unsigned palette_light[10] = {0xaec7e8, 0xffbb78, 0x98df8a, 0xff9896, 0xc5b0d5,
                                           0xc49c94, 0xf7b6d2, 0xc7c7c7, 0xdbdb8d, 0x9edae5};

unsigned bl_plot_palette(int i)
{
    int k = ((i % 20) + 20) % 20;
    return k < 10 ? palette[k] : palette_light[k - 10];
}

void bl_plot_opts_default(bl_plot_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width = 1200;
    o->height = 750;
    o->grid = 1;
    o->legend = BL_LEGEND_UR;
}

static int check_plot(bl_ctx *ctx, const bl_plot_opts *o, const bl_series *s, int ns)
{
    if (o->width < 64 || o->height < 64 || o->width > 8192 || o->height > 8192)
        return bl_ctx_error(ctx, BL_EINVAL, "plot: image size %d x %d: width and height must be "
                            "in 64..8192 pixels", o->width, o->height);
    if (ns < 1) return bl_ctx_error(ctx, BL_EINVAL, "plot: no series given");
    for (int i = 0; i < ns; i++) {
        if (s[i].n < 1 || !s[i].x || !s[i].y)
            return bl_ctx_error(ctx, BL_EINVAL, "plot: series %d ('%s') has no points", i + 1,
                                s[i].label ? s[i].label : "");
        int finite = 0;
        for (int k = 0; k < s[i].n; k++) finite += isfinite(s[i].x[k]) && isfinite(s[i].y[k]);
        if (!finite)
            return bl_ctx_error(ctx, BL_EINVAL, "plot: series %d ('%s') has no finite point",
                                i + 1, s[i].label ? s[i].label : "");
    }
    const double *r[2] = {o->has_xrange ? o->xrange : NULL, o->has_yrange ? o->yrange : NULL};
    for (int k = 0; k < 2; k++)
        if (r[k] && !(isfinite(r[k][0]) && isfinite(r[k][1]) && r[k][1] > r[k][0]))
            return bl_ctx_error(ctx, BL_EINVAL, "plot: %crange {%g, %g} must have min < max",
                                "xy"[k], r[k][0], r[k][1]);
    if (o->ninsets < 0 || o->ninsets > BL_PLOT_MAX_INSETS)
        return bl_ctx_error(ctx, BL_EINVAL, "plot: at most %d insets", BL_PLOT_MAX_INSETS);
    for (int i = 0; i < o->ninsets; i++) {
        const bl_inset *in = &o->inset[i];
        if (!(in->xrange[1] > in->xrange[0]) ||
            (in->has_yrange && !(in->yrange[1] > in->yrange[0])))
            return bl_ctx_error(ctx, BL_EINVAL, "plot: inset %d: ranges must have min < max", i + 1);
        if (!(in->pos[2] > 0 && in->pos[3] > 0 && in->pos[0] >= 0 && in->pos[1] >= 0 &&
              in->pos[0] + in->pos[2] <= 1.0001 && in->pos[1] + in->pos[3] <= 1.0001))
            return bl_ctx_error(ctx, BL_EINVAL, "plot: inset %d: position {x, y, w, h} must lie "
                                "within 0..1 of the axes", i + 1);
    }
    return BL_OK;
}

/* Data range of all series (y restricted to points with x in [xa, xb] when xa < xb). */
static void data_range(const bl_series *s, int ns, double xa, double xb, double r[4])
{
    r[0] = r[2] = 1e300;
    r[1] = r[3] = -1e300;
    for (int i = 0; i < ns; i++)
        for (int k = 0; k < s[i].n; k++) {
            double x = s[i].x[k], y = s[i].y[k];
            if (!isfinite(x) || !isfinite(y)) continue;
            if (xa < xb && (x < xa || x > xb)) continue;
            r[0] = fmin(r[0], x), r[1] = fmax(r[1], x);
            r[2] = fmin(r[2], y), r[3] = fmax(r[3], y);
        }
    if (r[0] > r[1]) r[0] = 0, r[1] = 1;
    if (r[2] > r[3]) r[2] = 0, r[3] = 1;
}

/* Pad [a, b] by pad times its length; a constant range gets +-10 % of its value (+-1 at 0).
 * The result stays finite: data near +-DBL_MAX, or spanning more than DBL_MAX, is not
 * padded beyond the largest double (to_px works on halves, so x1 - x0 may overflow). */
static void widen(double *a, double *b, double pad)
{
    double len = 0.5 * *b - 0.5 * *a; /* half the length: finite for any finite a, b */
    double d = len <= 0.5e-300 + 0.5e-12 * fmax(fabs(*a), fabs(*b))
                   ? (*a != 0 ? 0.1 * fabs(*a) : 1)
                   : 2 * pad * len;
    double lo = *a - d, hi = *b + d;
    *a = isfinite(lo) ? lo : -DBL_MAX;
    *b = isfinite(hi) ? hi : DBL_MAX;
    if (!(*b > *a)) *a = nextafter(*a, -DBL_MAX), *b = nextafter(*b, DBL_MAX);
}

static void to_px(const bl_plot_axes *ax, double x, double y, double *px, double *py)
{
    /* halves: (x1 - x0) may exceed DBL_MAX for data spanning the whole double range */
    double fx = (0.5 * x - 0.5 * ax->x0) / (0.5 * ax->x1 - 0.5 * ax->x0);
    double fy = (0.5 * y - 0.5 * ax->y0) / (0.5 * ax->y1 - 0.5 * ax->y0);
    *px = ax->left + fx * (ax->right - ax->left);
    *py = ax->bottom - fy * (ax->bottom - ax->top);
}

/* Liang-Barsky: clip segment (a -> b) to the rectangle; 0 if outside. */
static int clip(const bl_plot_axes *ax, double *ax0, double *ay0, double *ax1, double *ay1)
{
    double t0 = 0, t1 = 1, dx = *ax1 - *ax0, dy = *ay1 - *ay0;
    double p[4] = {-dx, dx, -dy, dy};
    double q[4] = {*ax0 - ax->left, ax->right - *ax0, *ay0 - ax->top, ax->bottom - *ay0};
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0) return 0;
            continue;
        }
        double t = q[i] / p[i];
        if (p[i] < 0) t0 = fmax(t0, t);
        else t1 = fmin(t1, t);
        if (t0 > t1) return 0;
    }
    double x0 = *ax0, y0 = *ay0;
    *ax0 = x0 + t0 * dx, *ay0 = y0 + t0 * dy;
    *ax1 = x0 + t1 * dx, *ay1 = y0 + t1 * dy;
    return 1;
}

static void draw_series(bl_image *img, const bl_plot_axes *ax, const bl_series *s, int ns,
                        double lscale)
{
    for (int i = 0; i < ns; i++) {
        unsigned col = s[i].has_color ? s[i].color : bl_plot_palette(i);
        double w = fmax(1.0, (s[i].width > 0 ? s[i].width : 2.0) * lscale);
        double *xy = malloc(sizeof(double) * 6 * ((size_t)s[i].n + 1));
        if (!xy) continue;
        int m = 0;
        double lx = NAN, ly = NAN;  /* last pixel point emitted */
        for (int k = 0; k + 1 < s[i].n || (s[i].n == 1 && k == 0); k++) {
            if ((k & 65535) == 65535 && bl_draw_interrupted(img->ctx)) break;
            double x0, y0, x1, y1;
            int kb = s[i].n == 1 ? 0 : k + 1;
            if (!isfinite(s[i].x[k]) || !isfinite(s[i].y[k]) || !isfinite(s[i].x[kb]) ||
                !isfinite(s[i].y[kb]))
                continue;
            to_px(ax, s[i].x[k], s[i].y[k], &x0, &y0);
            to_px(ax, s[i].x[kb], s[i].y[kb], &x1, &y1);
            if (!clip(ax, &x0, &y0, &x1, &y1)) continue;
            if (!(x0 == lx && y0 == ly)) {
                if (m) xy[2 * m] = NAN, xy[2 * m + 1] = NAN, m++;
                xy[2 * m] = x0, xy[2 * m + 1] = y0, m++;
            }
            xy[2 * m] = x1, xy[2 * m + 1] = y1, m++;
            lx = x1, ly = y1;
            if (s[i].n == 1) break;
        }
        if (m) bl_draw_polyline(img, xy, m, w, col, 1.0, s[i].dashed ? 4 * w : 0);
        if (s[i].markers)
            for (int k = 0; k < s[i].n && !bl_draw_interrupted(img->ctx); k++) {
                double px, py;
                if (!isfinite(s[i].x[k]) || !isfinite(s[i].y[k])) continue;
                to_px(ax, s[i].x[k], s[i].y[k], &px, &py);
                if (px >= ax->left && px <= ax->right && py >= ax->top && py <= ax->bottom)
                    bl_draw_polyline(img, (double[2]){px, py}, 1, 2.5 * w, col, 1.0, 0);
            }
        free(xy);
    }
}

/* Frame, grid, ticks and tick labels of one axes box; ts = text size. */
static void draw_axes(bl_image *img, const bl_plot_axes *ax, double ts, int grid)
{
    unsigned ink = 0x202020, gridc = 0xdedede;
    double xt[32], yt[32], xs, ys;
    int target_x = (int)fmax(3, fmin(10, (ax->right - ax->left) / (5.5 * ts)));
    int target_y = (int)fmax(3, fmin(10, (ax->bottom - ax->top) / (2.8 * ts)));
    int nx = bl_nice_ticks(ax->x0, ax->x1, target_x, xt, 32, &xs);
    int ny = bl_nice_ticks(ax->y0, ax->y1, target_y, yt, 32, &ys);
    double lw = fmax(1, 0.07 * ts), tl = 0.4 * ts;
    char lab[64];
    for (int i = 0; i < nx; i++) {
        double px, py;
        to_px(ax, xt[i], ax->y0, &px, &py);
        if (grid) bl_draw_line(img, px, ax->top, px, ax->bottom, 1.0, gridc);
        bl_draw_line(img, px, ax->bottom, px, ax->bottom + tl, lw, ink);
        bl_tick_format(xt[i], xs, lab, sizeof lab);
        bl_draw_text(img, lab, px, ax->bottom + tl + 1.0 * ts, 0.9 * ts, 1, 0, 0, ink);
    }
    for (int i = 0; i < ny; i++) {
        double px, py;
        to_px(ax, ax->x0, yt[i], &px, &py);
        if (grid) bl_draw_line(img, ax->left, py, ax->right, py, 1.0, gridc);
        bl_draw_line(img, ax->left - tl, py, ax->left, py, lw, ink);
        bl_tick_format(yt[i], ys, lab, sizeof lab);
        bl_draw_text(img, lab, ax->left - tl - 0.3 * ts, py, 0.9 * ts, 2, 1, 0, ink);
    }
    double box[10] = {ax->left, ax->top, ax->right, ax->top, ax->right, ax->bottom,
                      ax->left, ax->bottom, ax->left, ax->top};
    bl_draw_polyline(img, box, 5, lw, ink, 1.0, 0);
}

/* Widest y tick label at this size (for the left margin). */
static double ylabel_width(double y0, double y1, int target, double ts)
{
    double yt[32], ys, w = 0;
    int ny = bl_nice_ticks(y0, y1, target, yt, 32, &ys);
    char lab[64];
    for (int i = 0; i < ny; i++) {
        bl_tick_format(yt[i], ys, lab, sizeof lab);
        w = fmax(w, bl_text_width(lab, 0.9 * ts));
    }
    return w;
}

static void draw_legend(bl_image *img, const bl_plot_axes *ax, const bl_series *s, int ns,
                        int where, double ts, double lscale)
{
    int n = 0;
    double wmax = 0;
    for (int i = 0; i < ns; i++)
        if (s[i].label && *s[i].label) n++, wmax = fmax(wmax, bl_text_width(s[i].label, 0.9 * ts));
    if (!n || where == BL_LEGEND_NONE) return;
    double lh = 1.35 * ts, bw = wmax + 3.6 * ts, bh = n * lh + 0.6 * ts, pad = 0.6 * ts;
    double x = where == BL_LEGEND_UL || where == BL_LEGEND_LL ? ax->left + pad : ax->right - pad - bw;
    double y = where == BL_LEGEND_UR || where == BL_LEGEND_UL ? ax->top + pad : ax->bottom - pad - bh;
    double rect[8] = {x, y, x + bw, y, x + bw, y + bh, x, y + bh};
    bl_draw_polygon(img, rect, 4, 0xffffff, 0.92);
    double frame[10] = {x, y, x + bw, y, x + bw, y + bh, x, y + bh, x, y};
    bl_draw_polyline(img, frame, 5, 1.0, 0xb0b0b0, 1.0, 0);
    int k = 0;
    for (int i = 0; i < ns; i++) {
        if (!s[i].label || !*s[i].label) continue;
        double cy = y + 0.3 * ts + (k + 0.5) * lh;
        unsigned col = s[i].has_color ? s[i].color : bl_plot_palette(i);
        double w = fmax(1.0, (s[i].width > 0 ? s[i].width : 2.0) * lscale);
        double seg[4] = {x + 0.5 * ts, cy, x + 2.6 * ts, cy};
        bl_draw_polyline(img, seg, 2, w, col, 1.0, s[i].dashed ? 4 * w : 0);
        bl_draw_text(img, s[i].label, x + 3.0 * ts, cy, 0.9 * ts, 0, 1, 0, 0x202020);
        k++;
    }
}

/* Put the frame on pixel centres so that 1-pixel lines are crisp. */
static void snap(bl_plot_axes *ax)
{
    ax->left = floor(ax->left) + 0.5;
    ax->top = floor(ax->top) + 0.5;
    ax->right = floor(ax->right) + 0.5;
    ax->bottom = floor(ax->bottom) + 0.5;
}

static void draw_inset(bl_image *img, const bl_plot_axes *main, const bl_inset *in,
                       const bl_series *s, int ns, double ts, double lscale, int grid)
{
    double W = main->right - main->left, H = main->bottom - main->top;
    bl_plot_axes ax;
    ax.left = main->left + in->pos[0] * W;
    ax.top = main->top + in->pos[1] * H;
    ax.right = ax.left + in->pos[2] * W;
    ax.bottom = ax.top + in->pos[3] * H;
    snap(&ax);
    double r[4];
    data_range(s, ns, in->xrange[0], in->xrange[1], r);
    ax.x0 = in->xrange[0], ax.x1 = in->xrange[1];
    if (in->has_yrange) ax.y0 = in->yrange[0], ax.y1 = in->yrange[1];
    else ax.y0 = r[2], ax.y1 = r[3], widen(&ax.y0, &ax.y1, 0.06);
    /* outline the zoomed region on the main axes */
    double zx0, zy0, zx1, zy1;
    to_px(main, ax.x0, ax.y0, &zx0, &zy0);
    to_px(main, ax.x1, ax.y1, &zx1, &zy1);
    double z[10] = {zx0, zy0, zx1, zy0, zx1, zy1, zx0, zy1, zx0, zy0};
    bl_draw_polyline(img, z, 5, 1.0, 0x606060, 1.0, 5);
    /* white backing for the inset and its labels, kept inside the main axes frame */
    double bl = fmax(main->left + 1.5, ax.left - 3.6 * ts), br = fmin(main->right - 1.5, ax.right + 0.6 * ts);
    double bt = fmax(main->top + 1.5, ax.top - 0.4 * ts), bb = fmin(main->bottom - 1.5, ax.bottom + 1.8 * ts);
    double bgr[8] = {bl, bt, br, bt, br, bb, bl, bb};
    bl_draw_polygon(img, bgr, 4, 0xffffff, 1.0);
    draw_axes(img, &ax, 0.75 * ts, grid);
    draw_series(img, &ax, s, ns, lscale);
}

static void layout_axes(const bl_plot_opts *o, const bl_series *s, int ns, double ts,
                        bl_plot_axes *ax)
{
    double r[4];
    data_range(s, ns, 0, 0, r);
    ax->x0 = r[0], ax->x1 = r[1], ax->y0 = r[2], ax->y1 = r[3];
    if (o->has_xrange) ax->x0 = o->xrange[0], ax->x1 = o->xrange[1];
    else widen(&ax->x0, &ax->x1, 0);
    if (o->has_yrange) ax->y0 = o->yrange[0], ax->y1 = o->yrange[1];
    else {
        if (o->has_xrange) data_range(s, ns, ax->x0, ax->x1, r);
        ax->y0 = r[2], ax->y1 = r[3];
        widen(&ax->y0, &ax->y1, 0.04);
    }
    ax->top = o->title ? 2.4 * ts : 1.0 * ts;
    ax->bottom = o->height - (o->xlabel ? 3.4 * ts : 2.2 * ts);
    int ty = (int)fmax(3, fmin(10, (ax->bottom - ax->top) / (2.8 * ts)));
    ax->left = (o->ylabel ? 2.0 * ts : 0.6 * ts) + ylabel_width(ax->y0, ax->y1, ty, ts) + 0.9 * ts;
    ax->right = o->width - 1.2 * ts;
    snap(ax);
}

int bl_plot_render(bl_ctx *ctx, const bl_plot_opts *o, const bl_series *s, int ns,
                   bl_image **out, bl_plot_axes *axes)
{
    *out = NULL;
    int st = check_plot(ctx, o, s, ns);
    if (st) return st;
    bl_image *img;
    st = bl_image_new(ctx, o->width, o->height, 0xffffff, &img);
    if (st) return st;
    double ts = fmin(fmax(o->height / 32.0, 10.0), 40.0), lscale = o->height / 1000.0 * 1.5;
    bl_plot_axes ax;
    layout_axes(o, s, ns, ts, &ax);
    draw_axes(img, &ax, ts, o->grid);
    draw_series(img, &ax, s, ns, lscale);
    for (int i = 0; i < o->ninsets && !bl_draw_interrupted(ctx); i++)
        draw_inset(img, &ax, &o->inset[i], s, ns, ts, lscale, o->grid);
    draw_legend(img, &ax, s, ns, o->legend, ts, lscale);
    if (bl_draw_interrupted(ctx)) {
        /* Ctrl-C: the drawing loops returned early (image.h); nothing is handed back */
        bl_image_free(&img);
        return bl_ctx_check_interrupt(ctx, "plot");
    }
    unsigned ink = 0x202020;
    if (o->title) bl_draw_text(img, o->title, 0.5 * (ax.left + ax.right), 1.55 * ts, 1.2 * ts, 1, 0, 0, ink);
    if (o->xlabel)
        bl_draw_text(img, o->xlabel, 0.5 * (ax.left + ax.right), o->height - 0.8 * ts, ts, 1, 0, 0, ink);
    if (o->ylabel)
        bl_draw_text(img, o->ylabel, 1.25 * ts, 0.5 * (ax.top + ax.bottom), ts, 1, 0, 90, ink);
    if (axes) *axes = ax;
    *out = img;
    return BL_OK;
}

int bl_plot_png(bl_ctx *ctx, const bl_plot_opts *o, const bl_series *s, int ns, const char *path)
{
    bl_image *img;
    int st = bl_plot_render(ctx, o, s, ns, &img, NULL);
    if (st) return st;
    st = bl_png_write(ctx, img, path);
    bl_image_free(&img);
    return st;
}

static int shared_x(const bl_series *s, int ns)
{
    for (int i = 1; i < ns; i++) {
        if (s[i].n != s[0].n) return 0;
        for (int k = 0; k < s[0].n; k++)
            if (s[i].x[k] != s[0].x[k]) return 0;
    }
    return 1;
}

/* CSV field: quoted when it contains a comma, quote or newline. */
static void csv_name(FILE *f, const char *s, const char *def)
{
    if (!s || !*s) s = def;
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* The unit at the end of an axis label, "[mm]" of "rail displacement [mm]", or NULL. */
static const char *label_unit(const char *label, size_t *len)
{
    if (!label) return NULL;
    size_t n = strlen(label);
    while (n && label[n - 1] == ' ') n--;
    if (n < 3 || label[n - 1] != ']') return NULL;
    const char *open = NULL;
    for (size_t i = n - 1; i-- > 0;)
        if (label[i] == '[') {
            open = label + i;
            break;
        }
    if (!open) return NULL;
    *len = (size_t)(label + n - open);
    return open;
}

/* Column name of series i: its label with the y unit appended ("300 modes [mm]") unless it
 * already names one; an unlabelled series is called by the y label (or "series<i>"). */
static void series_column(const bl_series *s, int i, const char *ylabel, char *buf, size_t n)
{
    size_t ul = 0;
    const char *unit = label_unit(ylabel, &ul);
    if (s->label && *s->label) {
        if (unit && !strchr(s->label, '['))
            snprintf(buf, n, "%s %.*s", s->label, (int)ul, unit);
        else
            snprintf(buf, n, "%s", s->label);
    } else if (ylabel && *ylabel) {
        snprintf(buf, n, "%s", ylabel);
    } else {
        snprintf(buf, n, "series%d", i + 1);
    }
}

int bl_plot_csv(bl_ctx *ctx, const bl_series *s, int ns, const char *xlabel,
                const char *ylabel, const char *path)
{
    if (ns < 1) return bl_ctx_error(ctx, BL_EINVAL, "plot csv: no series given");
    bl_out *o = bl_out_open(ctx, path);   /* atomic: temp + rename (core/atomic.h) */
    if (!o) return BL_EIO;
    FILE *f = bl_out_file(o);
    char col[512];
    int intr = 0;
    if (shared_x(s, ns)) {
        csv_name(f, xlabel, "x");
        for (int i = 0; i < ns; i++) {
            series_column(&s[i], i, ylabel, col, sizeof col);
            fputc(',', f);
            csv_name(f, col, "y");
        }
        fputc('\n', f);
        for (int k = 0; k < s[0].n && !intr; k++) {
            fprintf(f, "%.10g", s[0].x[k]);
            for (int i = 0; i < ns; i++) fprintf(f, ",%.10g", s[i].y[k]);
            fputc('\n', f);
            if ((k & 65535) == 65535) intr = bl_draw_interrupted(ctx);
        }
    } else {
        fputs("series,", f);
        csv_name(f, xlabel, "x");
        fputc(',', f);
        csv_name(f, ylabel, "y");
        fputc('\n', f);
        for (int i = 0; i < ns && !intr; i++) {
            char def[32];
            snprintf(def, sizeof def, "series%d", i + 1);
            for (int k = 0; k < s[i].n && !intr; k++) {
                csv_name(f, s[i].label, def);
                fprintf(f, ",%.10g,%.10g\n", s[i].x[k], s[i].y[k]);
                if ((k & 65535) == 65535) intr = bl_draw_interrupted(ctx);
            }
        }
    }
    if (intr) {
        bl_out_close(o, 0);
        return bl_ctx_check_interrupt(ctx, "plot csv");
    }
    return bl_out_close(o, 1);
}
