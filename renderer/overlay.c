/*
 * overlay.c -- tick values, tick labels and the colour bar, shared by the 3D frames and
 * the line plots.
 *
 * Ticks follow Heckbert's "nice numbers" (P. S. Heckbert, "Nice numbers for graph labels",
 * Graphics Gems, Academic Press 1990, pp. 61-63): the range is rounded to a nice number,
 * the step to 1, 2 or 5 x 10^k, and the ticks are the multiples of the step inside it.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "colormap.h"
#include "plot.h"
#include "render.h"

/* Heckbert's nicenum: a 1, 2, 5 x 10^k number near x (rounded or not smaller). */
static double nicenum(double x, int round_it)
{
    double e = floor(log10(x)), f = x / pow(10, e), nf;
    if (round_it) nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    else nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
    return nf * pow(10, e);
}

int bl_nice_ticks(double lo, double hi, int target, double *ticks, int max, double *step)
{
    if (step) *step = 0;
    if (!(isfinite(lo) && isfinite(hi) && isfinite(hi - lo)) || hi <= lo || max < 1) return 0;
    if (target < 2) target = 2;
    double range = nicenum(hi - lo, 0), d = nicenum(range / (target - 1), 1);
    double eps = 1e-9 * (hi - lo);
    int n = 0;
    for (double k = ceil((lo - eps) / d); k * d <= hi + eps && n < max; k++) {
        double v = k * d;
        if (fabs(v) < 1e-12 * d) v = 0; /* no "-0" */
        ticks[n++] = v;
    }
    if (step) *step = d;
    return n;
}

void bl_tick_format(double v, double step, char *buf, int n)
{
    double a = fmax(fabs(v), step);
    if (v == 0) {
        snprintf(buf, (size_t)n, "0");
        return;
    }
    if (step >= 0.99e-5 && a < 1e6) {
        int dec = (int)fmax(0, -floor(log10(step) + 1e-9));
        snprintf(buf, (size_t)n, "%.*f", dec, v);
    } else {
        int dec = (int)fmax(0, floor(log10(a) + 1e-9) - floor(log10(step) + 1e-9));
        if (dec > 6) dec = 6;
        snprintf(buf, (size_t)n, "%.*e", dec, v);
        /* 1.5e-03 -> 1.5e-3 : shorter labels */
        char *e = strchr(buf, 'e');
        if (e) {
            char *d = e + 2;
            while (*d == '0' && d[1]) memmove(d, d + 1, strlen(d));
            if (e[1] == '+') memmove(e + 1, e + 2, strlen(e + 1));
        }
    }
}

void bl_draw_colorbar(bl_image *img, int x, int y, int w, int h, int map, double vmin,
                      double vmax, const char *caption, double ts)
{
    int bx = x + (int)(0.6 * ts), bw = (int)fmax(6, 1.1 * ts);
    int top = y + (int)(2.0 * ts), bot = y + h - (int)(0.6 * ts);
    if (bot - top < 8) return;
    for (int row = top; row < bot; row++) {
        double t = (double)(bot - 1 - row) / (double)(bot - 1 - top);
        bl_draw_rect(img, bx, row, bx + bw, row + 1, bl_colormap_rgb(map, t));
    }
    unsigned ink = 0x202020;
    bl_draw_rect(img, bx - 1, top - 1, bx + bw + 1, top, ink);
    bl_draw_rect(img, bx - 1, bot, bx + bw + 1, bot + 1, ink);
    bl_draw_rect(img, bx - 1, top, bx, bot, ink);
    bl_draw_rect(img, bx + bw, top, bx + bw + 1, bot, ink);
    double ticks[32], step;
    int nt = bl_nice_ticks(vmin, vmax, (int)fmax(3, fmin(8, (bot - top) / (2.5 * ts))), ticks,
                           32, &step);
    for (int i = 0; i < nt; i++) {
        double py = (bot - 0.5) - (ticks[i] - vmin) / (vmax - vmin) * (bot - 1 - top);
        bl_draw_line(img, bx + bw, py, bx + bw + 0.35 * ts, py, fmax(1, 0.08 * ts), ink);
        char lab[64];
        bl_tick_format(ticks[i], step, lab, sizeof lab);
        bl_draw_text(img, lab, bx + bw + 0.55 * ts, py, 0.85 * ts, 0, 1, 0, ink);
    }
    if (caption && *caption) {
        double at[4];
        bl_colorbar_caption_at(x, y, w, caption, ts, 0, at);
        bl_draw_text(img, caption, at[0], at[1], at[2], (int)at[3], 0, 0, ink);
    }
}

void bl_colorbar_caption_at(int x, int y, int w, const char *caption, double ts, int legend,
                            double at[4])
{
    double bx = x + (int)(0.6 * ts), cw = bl_text_width(caption, 0.9 * ts);
    at[1] = y + 1.2 * ts;
    at[2] = 0.9 * ts;
    if (legend) {
        at[0] = x + 0.6 * ts, at[3] = 0;
    } else if (bx + cw > x + w - 2) {
        /* too wide for the column: right-aligned so it runs on to the left */
        at[0] = x + w - 2, at[3] = 2;
    } else {
        at[0] = bx, at[3] = 0;
    }
}

void bl_draw_category_legend(bl_image *img, int x, int y, int w, int h, int ncat,
                             const char *const *names, const char *caption, double ts)
{
    unsigned ink = 0x202020;
    double lh = 1.4 * ts, sw = 1.1 * ts;
    if (caption && *caption) {
        double at[4];
        bl_colorbar_caption_at(x, y, w, caption, ts, 1, at);
        bl_draw_text(img, caption, at[0], at[1], at[2], (int)at[3], 0, 0, ink);
    }
    for (int k = 0; k < ncat; k++) {
        double top = y + 2.0 * ts + k * lh;
        if (top + lh > y + h) break;
        int x0 = x + (int)(0.6 * ts), y0 = (int)top;
        bl_draw_rect(img, x0, y0, x0 + (int)sw, y0 + (int)sw, bl_plot_palette(k));
        char lab[96];
        if (names && names[k]) snprintf(lab, sizeof lab, "%s", names[k]);
        else snprintf(lab, sizeof lab, "%d", k + 1);
        /* shorten names that do not fit */
        while (strlen(lab) > 1 && x0 + sw + 0.5 * ts + bl_text_width(lab, 0.85 * ts) > x + w - 2)
            lab[strlen(lab) - 1] = 0;
        bl_draw_text(img, lab, x0 + sw + 0.5 * ts, top + 0.5 * sw, 0.85 * ts, 0, 1, 0, ink);
    }
}
