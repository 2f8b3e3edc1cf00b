/*
 * image.c -- RGB images and anti-aliased 2D drawing (see image.h).
 *
 * Lines are rendered as capsules: a pixel's coverage is clamp(w/2 + 1/2 - d, 0, 1) where d
 * is the distance from the pixel centre to the segment, the usual distance-based
 * approximation of the exact area coverage of a box filter (error < 0.1 for w >= 1).  A
 * polyline accumulates max() coverage in a float mask over its bounding box and composites
 * once, so overlapping segment ends at joints do not double-blend.  Polygons use 4x4
 * supersampling with the even-odd rule.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

int bl_image_new(bl_ctx *ctx, int w, int h, unsigned rgb, bl_image **out)
{
    *out = NULL;
    if (w < 1 || h < 1 || w > 16384 || h > 16384)
        return bl_ctx_error(ctx, BL_EINVAL, "image size %d x %d: width and height must be in "
                            "1..16384 pixels", w, h);
    bl_image *img = bl_calloc(ctx, 1, sizeof *img);
    if (!img) return BL_ENOMEM;
    img->px = bl_malloc(ctx, (size_t)3 * (size_t)w * (size_t)h);
    if (!img->px) {
        bl_free(ctx, img);
        return BL_ENOMEM;
    }
    img->w = w;
    img->h = h;
    img->ctx = ctx;
    unsigned char c[3] = {(unsigned char)(rgb >> 16), (unsigned char)(rgb >> 8),
                          (unsigned char)rgb};
    size_t n = (size_t)w * (size_t)h;
    for (size_t i = 0; i < n; i++) memcpy(img->px + 3 * i, c, 3);
    *out = img;
    return BL_OK;
}

void bl_image_free(bl_image **img)
{
    if (!img || !*img) return;
    bl_ctx *ctx = (*img)->ctx;
    bl_free(ctx, (*img)->px);
    bl_free(ctx, *img);
    *img = NULL;
}

int bl_draw_interrupted(const bl_ctx *ctx)
{
    return ctx && ctx->interrupt;
}

unsigned bl_image_get(const bl_image *img, int x, int y)
{
    if (x < 0 || y < 0 || x >= img->w || y >= img->h) return 0;
    const unsigned char *p = img->px + 3 * ((size_t)y * (size_t)img->w + (size_t)x);
    return ((unsigned)p[0] << 16) | ((unsigned)p[1] << 8) | p[2];
}

static void blend(bl_image *img, int x, int y, unsigned rgb, double a)
{
    if (a <= 0) return;
    if (a > 1) a = 1;
    unsigned char *p = img->px + 3 * ((size_t)y * (size_t)img->w + (size_t)x);
    double c[3] = {(rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255};
    for (int k = 0; k < 3; k++) p[k] = (unsigned char)lround(p[k] + a * (c[k] - p[k]));
}

void bl_draw_rect(bl_image *img, int x0, int y0, int x1, int y1, unsigned rgb)
{
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > img->w) x1 = img->w;
    if (y1 > img->h) y1 = img->h;
    unsigned char c[3] = {(unsigned char)(rgb >> 16), (unsigned char)(rgb >> 8),
                          (unsigned char)rgb};
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            memcpy(img->px + 3 * ((size_t)y * (size_t)img->w + (size_t)x), c, 3);
}

/* Coverage mask over a clipped bounding box. */
typedef struct mask {
    int x0, y0, w, h;
    float *m;
    const bl_ctx *ctx;   /* polled for Ctrl-C */
} mask;

/* Rasterize one capsule (segment with radius r) into the mask with max(). Rows are scanned
 * only where the capsule can be: around the segment's x at that row. */
static void mask_segment(mask *mk, double ax, double ay, double bx, double by, double r)
{
    double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    double len = sqrt(len2);
    int ylo = (int)floor(fmin(ay, by) - r - 1), yhi = (int)ceil(fmax(ay, by) + r + 1);
    int xlo_all = (int)floor(fmin(ax, bx) - r - 1), xhi_all = (int)ceil(fmax(ax, bx) + r + 1);
    if (ylo < mk->y0) ylo = mk->y0;
    if (yhi > mk->y0 + mk->h) yhi = mk->y0 + mk->h;
    if (xlo_all < mk->x0) xlo_all = mk->x0;
    if (xhi_all > mk->x0 + mk->w) xhi_all = mk->x0 + mk->w;
    for (int y = ylo; y < yhi; y++) {
        if ((y & 63) == 63 && bl_draw_interrupted(mk->ctx)) return;
        double py = y + 0.5;
        int xlo = xlo_all, xhi = xhi_all;
        if (fabs(dy) > 1e-9 && len > 0) {
            double xc = ax + (py - ay) / dy * dx, half = (r + 1.5) * len / fabs(dy);
            if (xc - half > xlo) xlo = (int)floor(xc - half);
            if (xc + half < xhi) xhi = (int)ceil(xc + half);
        }
        for (int x = xlo; x < xhi; x++) {
            double px = x + 0.5, t = 0;
            if (len2 > 0) {
                t = ((px - ax) * dx + (py - ay) * dy) / len2;
                t = t < 0 ? 0 : t > 1 ? 1 : t;
            }
            double ex = px - (ax + t * dx), ey = py - (ay + t * dy);
            double c = r + 0.5 - sqrt(ex * ex + ey * ey);
            if (c <= 0) continue;
            if (c > 1) c = 1;
            float *m = &mk->m[(size_t)(y - mk->y0) * (size_t)mk->w + (size_t)(x - mk->x0)];
            if (c > *m) *m = (float)c;
        }
    }
}

/* Clip segment a -> b to the rectangle [x0, x1] x [y0, y1] (Liang-Barsky, as plot.c):
 * the parameter range [*t0, *t1] of the part inside; 0 if none. */
static int clip_param(double ax, double ay, double bx, double by, double x0, double y0,
                      double x1, double y1, double *t0, double *t1)
{
    double dx = bx - ax, dy = by - ay;
    double p[4] = {-dx, dx, -dy, dy}, q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
    *t0 = 0, *t1 = 1;
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0) return 0;
            continue;
        }
        double t = q[i] / p[i];
        if (p[i] < 0) *t0 = fmax(*t0, t);
        else *t1 = fmin(*t1, t);
        if (*t0 > *t1) return 0;
    }
    return 1;
}

/* Split a polyline into dashes of length dash (pixels, gaps equal) and rasterize the
 * pieces that fall in the mask.  The pattern runs on the arc length from the first point
 * (kept modulo the period 2 dash): "on" for the first dash of each period.  A segment is
 * first clipped to the mask, and its visible part (at most the mask's diagonal) walks the
 * periods with an integer counter, so the loop always ends and a long segment off screen
 * costs nothing.  (The old loop advanced an accumulated phase and stalled when the rest of
 * a dash fell below the spacing of doubles near the arc length: the hang of dashed plots.)
 * Stops early when the image's context is interrupted. */
static void mask_polyline(mask *mk, const double *xy, int n, double r, double dash,
                          const bl_ctx *ctx)
{
    double phase = 0, period = 2 * dash; /* arc length at the segment start, mod period */
    double bx0 = mk->x0 - r - 1, by0 = mk->y0 - r - 1;
    double bx1 = mk->x0 + mk->w + r + 1, by1 = mk->y0 + mk->h + r + 1;
    for (int i = 0; i + 1 < n; i++) {
        if (bl_draw_interrupted(ctx)) return;
        double ax = xy[2 * i], ay = xy[2 * i + 1], bx = xy[2 * i + 2], by = xy[2 * i + 3];
        if (!(isfinite(ax) && isfinite(ay) && isfinite(bx) && isfinite(by))) continue;
        double L = hypot(bx - ax, by - ay), t0, t1;
        if (!isfinite(L)) continue;
        int in = clip_param(ax, ay, bx, by, bx0, by0, bx1, by1, &t0, &t1);
        double dx = bx - ax, dy = by - ay;
        if (in && (dash <= 0 || L == 0)) {
            mask_segment(mk, ax + dx * t0, ay + dy * t0, ax + dx * t1, ay + dy * t1, r);
        } else if (in) {
            double p = fmod(phase + t0 * L, period), V = (t1 - t0) * L;
            /* dash k covers [k period - p, k period - p + dash] of the visible part */
            for (int k = 0; k * period - p < V && k < 1000000; k++) {
                double q0 = fmax(0, k * period - p), q1 = fmin(V, k * period - p + dash);
                if (q1 <= q0) continue;
                double u0 = t0 + q0 / L, u1 = t0 + q1 / L;
                mask_segment(mk, ax + dx * u0, ay + dy * u0, ax + dx * u1, ay + dy * u1, r);
            }
        }
        if (dash > 0) phase = fmod(phase + L, period);
    }
}

void bl_draw_polyline(bl_image *img, const double *xy, int n, double w, unsigned rgb,
                      double alpha, double dash)
{
    if (n < 1 || !(w > 0) || !isfinite(w)) return;
    /* a dash shorter than half a pixel cannot be seen: draw solid */
    if (!(dash >= 0.5) || !isfinite(dash)) dash = 0;
    double r = 0.5 * w, xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (int i = 0; i < n; i++) {
        if (!isfinite(xy[2 * i]) || !isfinite(xy[2 * i + 1])) continue;
        xmin = fmin(xmin, xy[2 * i]);
        xmax = fmax(xmax, xy[2 * i]);
        ymin = fmin(ymin, xy[2 * i + 1]);
        ymax = fmax(ymax, xy[2 * i + 1]);
    }
    if (!(xmin <= xmax && ymin <= ymax)) return;
    /* clamp on both sides before converting to int (coordinates may be far off screen) */
    mask mk;
    mk.x0 = (int)floor(fmin(fmax(0, xmin - r - 2), img->w));
    mk.y0 = (int)floor(fmin(fmax(0, ymin - r - 2), img->h));
    int x1 = (int)ceil(fmax(fmin(img->w, xmax + r + 2), 0));
    int y1 = (int)ceil(fmax(fmin(img->h, ymax + r + 2), 0));
    if (x1 <= mk.x0 || y1 <= mk.y0) return;
    mk.w = x1 - mk.x0;
    mk.h = y1 - mk.y0;
    mk.ctx = img->ctx;
    mk.m = calloc((size_t)mk.w * (size_t)mk.h, sizeof *mk.m);
    if (!mk.m) return; /* drawing is best effort; out of memory leaves the image as is */
    if (n == 1) mask_segment(&mk, xy[0], xy[1], xy[0], xy[1], r);
    else mask_polyline(&mk, xy, n, r, dash, img->ctx);
    for (int y = 0; y < mk.h && !bl_draw_interrupted(img->ctx); y++)
        for (int x = 0; x < mk.w; x++) {
            float c = mk.m[(size_t)y * (size_t)mk.w + (size_t)x];
            if (c > 0) blend(img, mk.x0 + x, mk.y0 + y, rgb, alpha * c);
        }
    free(mk.m);
}

void bl_draw_line(bl_image *img, double x0, double y0, double x1, double y1, double w,
                  unsigned rgb)
{
    double xy[4] = {x0, y0, x1, y1};
    bl_draw_polyline(img, xy, 2, w, rgb, 1.0, 0);
}

static int inside(const double *xy, int n, double px, double py)
{
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        double xi = xy[2 * i], yi = xy[2 * i + 1], xj = xy[2 * j], yj = xy[2 * j + 1];
        if ((yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi) in = !in;
    }
    return in;
}

void bl_draw_polygon(bl_image *img, const double *xy, int n, unsigned rgb, double alpha)
{
    if (n < 3) return;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (int i = 0; i < n; i++) {
        xmin = fmin(xmin, xy[2 * i]);
        xmax = fmax(xmax, xy[2 * i]);
        ymin = fmin(ymin, xy[2 * i + 1]);
        ymax = fmax(ymax, xy[2 * i + 1]);
    }
    if (!(xmin <= xmax && ymin <= ymax)) return; /* NaN coordinates */
    int x0 = (int)fmin(fmax(0, floor(xmin)), img->w), x1 = (int)fmax(fmin(img->w, ceil(xmax)), 0);
    int y0 = (int)fmin(fmax(0, floor(ymin)), img->h), y1 = (int)fmax(fmin(img->h, ceil(ymax)), 0);
    for (int y = y0; y < y1 && !bl_draw_interrupted(img->ctx); y++)
        for (int x = x0; x < x1; x++) {
            int cnt = 0;
            for (int sy = 0; sy < 4; sy++)
                for (int sx = 0; sx < 4; sx++)
                    cnt += inside(xy, n, x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
            if (cnt) blend(img, x, y, rgb, alpha * cnt / 16.0);
        }
}

double bl_image_compare(const bl_image *a, const bl_image *b, int tol, int *maxdiff,
                        bl_image **diff_out)
{
    if (diff_out) *diff_out = NULL;
    if (maxdiff) *maxdiff = 0;
    if (a->w != b->w || a->h != b->h) return -1;
    bl_image *d = NULL;
    if (diff_out && bl_image_new(a->ctx, a->w, a->h, 0xffffff, &d) != BL_OK) d = NULL;
    size_t n = (size_t)a->w * (size_t)a->h, bad = 0;
    int md = 0;
    for (size_t i = 0; i < n; i++) {
        int m = 0;
        for (int k = 0; k < 3; k++) {
            int dd = abs((int)a->px[3 * i + k] - (int)b->px[3 * i + k]);
            if (dd > m) m = dd;
        }
        if (m > md) md = m;
        if (m > tol) bad++;
        if (d) {
            for (int k = 0; k < 3; k++) d->px[3 * i + k] = (unsigned char)(191 + a->px[3 * i + k] / 4);
            if (m > tol) {
                d->px[3 * i] = 255;
                d->px[3 * i + 1] = d->px[3 * i + 2] = 0;
            }
        }
    }
    if (maxdiff) *maxdiff = md;
    if (diff_out) *diff_out = d;
    return (double)bad / (double)n;
}
