/*
 * font.c -- the embedded stroke font: text with no system fonts (see image.h).
 *
 * The glyphs were designed for ballast (MIT, like the rest of its code) on a grid where the
 * baseline is y = 0, the capitals are 20 units high, the lower case x-height is 14 and the
 * descenders reach -6.  Each glyph is an advance width and a list of strokes separated by
 * ';'.  A stroke is either a polyline "x y x y ..." or an elliptic arc
 * "a cx cy rx ry deg0 deg1" (counter-clockwise when deg1 > deg0).  Strokes are drawn as
 * anti-aliased round-capped lines (image.c) whose width scales with the size, which gives a
 * clean, plotter-like sans serif at any size and rotation.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

typedef struct glyph {
    unsigned cp;       /* code point */
    double adv;        /* advance in font units */
    const char *s;     /* strokes */
} glyph;

static const glyph ascii[95] = {
    {' ', 8, ""},
    {'!', 6, "3 20 3 6;3 0 3 0"},
    {'"', 8, "2 20 2 14;6 20 6 14"},
    {'#', 14, "4 0 6 20;8 0 10 20;1 7 13 7;1 13 13 13"},
    {'$', 14, "a 7 15 5.5 5 20 270;a 7 5 6 5 90 -160;7 22 7 -2"},
    {'%', 17, "a 3.5 16 3 4 0 360;a 11.5 4 3 4 0 360;13 20 2 0"},
    {'&', 16, "14 0 4 12 2.5 15 3 18.5 5 20 7 19.5 8 17 6.5 13.5 1.5 8 1 4 3 0.5 6.5 0 10 2 "
              "12.5 7"},
    {'\'', 4, "2 20 2 14"},
    {'(', 8, "a 9 10 7 13 125 235"},
    {')', 8, "a -1 10 7 13 55 -55"},
    {'*', 12, "6 20 6 10;2 18 10 12;2 12 10 18"},
    {'+', 14, "7 3 7 15;1 9 13 9"},
    {',', 6, "3 1 3 0 1 -4"},
    {'-', 12, "2 9 10 9"},
    {'.', 6, "3 0 3 0"},
    {'/', 10, "1 -2 9 22"},
    {'0', 14, "a 6.5 10 5.5 10 0 360"},
    {'1', 14, "3 16 7.5 20 7.5 0;3 0 12 0"},
    {'2', 14, "a 6.5 14.5 5.5 5.5 160 -35;11 11.3 1 0 12 0"},
    {'3', 14, "a 6.5 15.2 5 4.8 150 -90;a 6.5 5.2 5.7 5.2 90 -150"},
    {'4', 14, "9.5 0 9.5 20 0.5 6 12.5 6"},
    {'5', 14, "11.5 20 2.5 20 2 10.2;a 6.5 6.5 5.5 6.5 145 -150"},
    {'6', 14, "a 6.5 6.5 5.5 6.5 0 360;a 13 7 12 13 180 105"},
    {'7', 14, "1 20 12 20 4.5 0"},
    {'8', 14, "a 6.5 15.2 4.8 4.8 0 360;a 6.5 5.2 5.6 5.2 0 360"},
    {'9', 14, "a 6.5 13.5 5.5 6.5 0 360;a 0 13 12 13 0 -75"},
    {':', 6, "3 12 3 12;3 0 3 0"},
    {';', 6, "3 12 3 12;3 1 3 0 1 -4"},
    {'<', 14, "12 16 2 9 12 2"},
    {'=', 14, "2 12 12 12;2 6 12 6"},
    {'>', 14, "2 16 12 9 2 2"},
    {'?', 12, "a 6 15 5 5 160 -60;8.5 10.7 6 8 6 6;6 0 6 0"},
    {'@', 19, "a 9 10 3 4 0 360;12 14 12 7 14 6 16 8;a 9 10 7 10 5 325"},
    {'A', 15, "0.5 0 7 20 13.5 0;2.9 7 11.1 7"},
    {'B', 15, "1.5 0 1.5 20 7.5 20;1.5 10.5 7.5 10.5;1.5 0 8 0;a 7.5 15.25 4.5 4.75 90 -90;"
              "a 8 5.25 5 5.25 90 -90"},
    {'C', 15, "a 7.5 10 6.5 10 40 320"},
    {'D', 15, "1.5 0 1.5 20 5.5 20;1.5 0 5.5 0;a 5.5 10 7 10 90 -90"},
    {'E', 14, "12 20 1.5 20 1.5 0 12 0;1.5 10.5 9.5 10.5"},
    {'F', 13, "11.5 20 1.5 20 1.5 0;1.5 10.5 9 10.5"},
    {'G', 16, "a 7.5 10 6.5 10 40 340;13.6 6.6 13.6 10 8.5 10"},
    {'H', 16, "1.5 0 1.5 20;13.5 0 13.5 20;1.5 10.5 13.5 10.5"},
    {'I', 6, "3 0 3 20"},
    {'J', 12, "9 20 9 5;a 5 5 4 5 0 -180"},
    {'K', 15, "1.5 0 1.5 20;13 20 1.5 7;5.5 11 13.5 0"},
    {'L', 13, "1.5 20 1.5 0 12 0"},
    {'M', 19, "1.5 0 1.5 20 9 2 16.5 20 16.5 0"},
    {'N', 16, "1.5 0 1.5 20 13.5 0 13.5 20"},
    {'O', 17, "a 8 10 7 10 0 360"},
    {'P', 15, "1.5 0 1.5 20 7.5 20;1.5 9.5 7.5 9.5;a 7.5 14.75 5 5.25 90 -90"},
    {'Q', 17, "a 8 10 7 10 0 360;9 5 15 -1"},
    {'R', 15, "1.5 0 1.5 20 7.5 20;1.5 9.5 7.5 9.5;a 7.5 14.75 5 5.25 90 -90;7.5 9.5 13.5 0"},
    {'S', 14, "a 6.5 15 5.5 5 20 270;a 6.5 5 6 5 90 -160"},
    {'T', 14, "0 20 14 20;7 20 7 0"},
    {'U', 16, "1.5 20 1.5 6;13.5 20 13.5 6;a 7.5 6 6 6 180 360"},
    {'V', 15, "0.5 20 7 0 13.5 20"},
    {'W', 20, "0.5 20 5 0 10 17 15 0 19.5 20"},
    {'X', 14, "1 20 13 0;13 20 1 0"},
    {'Y', 14, "0 20 7 10 14 20;7 10 7 0"},
    {'Z', 14, "1 20 13 20 1 0 13 0"},
    {'[', 8, "6 22 2.5 22 2.5 -2 6 -2"},
    {'\\', 10, "1 22 9 -2"},
    {']', 8, "2 22 5.5 22 5.5 -2 2 -2"},
    {'^', 12, "2 14 6 20 10 14"},
    {'_', 12, "0 -3 12 -3"},
    {'`', 6, "2 20 4 16"},
    {'a', 13, "a 5.5 7 5 7 0 360;10.5 14 10.5 0"},
    {'b', 13, "1.5 21 1.5 0;a 6.5 7 5 7 0 360"},
    {'c', 12, "a 6 7 5.5 7 45 315"},
    {'d', 13, "11 21 11 0;a 6 7 5 7 0 360"},
    {'e', 12, "1 7 11 7;a 6 7 5 7 0 310"},
    {'f', 8, "a 7 17.5 3 3.5 40 180;4 17.5 4 0;1 14 7.5 14"},
    {'g', 13, "a 5.5 7 5 7 0 360;10.5 14 10.5 -1;a 5.5 -1 5 5 0 -150"},
    {'h', 13, "1.5 21 1.5 0;a 6.5 9 5 5 180 0;11.5 9 11.5 0"},
    {'i', 5, "2.5 14 2.5 0;2.5 19 2.5 19"},
    {'j', 6, "3.5 19 3.5 19;3.5 14 3.5 -2;a 0.5 -2 3 4 0 -110"},
    {'k', 12, "1.5 21 1.5 0;10 14 1.5 4.5;4.5 7.5 11 0"},
    {'l', 5, "2.5 21 2.5 0"},
    {'m', 21, "1.5 14 1.5 0;a 6 9.5 4.5 4.5 180 0;10.5 9.5 10.5 0;a 15 9.5 4.5 4.5 180 0;"
              "19.5 9.5 19.5 0"},
    {'n', 14, "1.5 14 1.5 0;a 6.5 9 5 5 180 0;11.5 9 11.5 0"},
    {'o', 13, "a 6.5 7 5.5 7 0 360"},
    {'p', 13, "1.5 14 1.5 -6;a 6.5 7 5 7 0 360"},
    {'q', 13, "11 14 11 -6;a 6 7 5 7 0 360"},
    {'r', 10, "1.5 14 1.5 0;a 7 8 5.5 6 180 80"},
    {'s', 11, "a 5.5 10.5 4 3.5 10 270;a 5.5 3.5 4.5 3.5 90 -170"},
    {'t', 9, "4 19 4 3;a 7 3 3 3 180 300;1 14 8 14"},
    {'u', 14, "1.5 14 1.5 5;a 6.5 5 5 5 180 360;11.5 14 11.5 0"},
    {'v', 12, "0.5 14 6 0 11.5 14"},
    {'w', 18, "0.5 14 4.5 0 8.5 12 12.5 0 16.5 14"},
    {'x', 12, "1 14 11 0;11 14 1 0"},
    {'y', 12, "0.5 14 6 0;11.5 14 5 -4 2.5 -6 1 -6"},
    {'z', 12, "1 14 11 14 1 0 11 0"},
    {'{', 9, "7 22 5 21 4 19 4 12 2 10 4 8 4 1 5 -1 7 -2"},
    {'|', 6, "3 22 3 -4"},
    {'}', 9, "2 22 4 21 5 19 5 12 7 10 5 8 5 1 4 -1 2 -2"},
    {'~', 14, "1 9 3 11 5 11 9 8 11 8 13 10"},
};

static const glyph extra[] = {
    {0x00B0, 8, "a 4 17 2.5 2.5 0 360"},                           /* degree */
    {0x00B1, 14, "7 5 7 17;1 11 13 11;1 1 13 1"},                  /* plus-minus */
    {0x00B2, 9, "a 4.5 17.5 3 3 160 -35;7 15.8 1.5 11 7.5 11"},    /* superscript 2 */
    {0x00B3, 9, "a 4.5 18.2 2.8 2.3 150 -90;a 4.5 13.3 3.2 2.6 90 -150"}, /* superscript 3 */
    {0x00B5, 14, "1.5 14 1.5 -6;a 6.5 5 5 5 180 360;11.5 14 11.5 0"}, /* micro */
    {0x00B7, 6, "3 9 3 9"},                                        /* middle dot */
    {0x00D7, 14, "3 4 11 12;3 12 11 4"},                           /* multiplication */
    {0x0394, 15, "0.5 0 7 20 13.5 0 0.5 0"},                       /* Delta */
    {0x03B5, 11, "a 6 10.5 4.5 3.5 60 270;a 6 3.5 5 3.5 90 300"},  /* epsilon */
    {0x03C3, 14, "a 6 7 5 7 0 360;6 14 13 14"},                    /* sigma */
    {0x03A6, 17, "a 8 10 6.5 6 0 360;8 20 8 0"},                   /* Phi */
    {0x03B1, 13, "a 5.5 7 4.5 7 0 360;10 14 10 3 12 0"},           /* alpha */
    {0x03BB, 12, "1 0 6 14;2 21 3.5 21 11 0"},                     /* lambda */
    {0x03BD, 12, "0.5 14 5.5 0 10 10 10.5 14"},                    /* nu */
    {0x03C1, 13, "a 6.5 7 5 7 0 360;1.5 7 1.5 -6"},                /* rho */
    {0x03C4, 12, "0.5 14 11 14;5.5 14 5.5 0"},                     /* tau */
    {0x03C6, 14, "a 6.5 7 5.5 6.5 0 360;6.5 16 6.5 -6"},           /* phi */
    {0x03C9, 15, "a 4 5 3 5 180 360;a 10 5 3 5 180 360;1 5 1.5 11 3 14;13 5 12.5 11 11 14"},
                                                                   /* omega */
};

#define TRACK 1.5 /* extra letter spacing, font units */

static const glyph *find_glyph(unsigned cp)
{
    if (cp >= 32 && cp < 127) return &ascii[cp - 32];
    for (size_t i = 0; i < sizeof extra / sizeof extra[0]; i++)
        if (extra[i].cp == cp) return &extra[i];
    return &ascii['?' - 32];
}

/* Decode one UTF-8 code point; advances *s.  Invalid bytes decode as '?'. */
static unsigned utf8_next(const char **s)
{
    const unsigned char *p = (const unsigned char *)*s;
    unsigned c = p[0];
    int n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
    if (n < 0) {
        (*s)++;
        return '?';
    }
    unsigned cp = n == 0 ? c : c & (0x3F >> n);
    for (int i = 1; i <= n; i++) {
        if ((p[i] & 0xC0) != 0x80) {
            *s += i;
            return '?';
        }
        cp = (cp << 6) | (p[i] & 0x3F);
    }
    *s += n + 1;
    return cp;
}

/* Growable point list with NaN separators between strokes. */
typedef struct pts {
    double *xy;
    int n, cap;
} pts;

static void pts_add(pts *p, double x, double y)
{
    if (p->n == p->cap) {
        int cap = p->cap ? 2 * p->cap : 256;
        double *q = realloc(p->xy, 2 * (size_t)cap * sizeof *q);
        if (!q) return;
        p->xy = q;
        p->cap = cap;
    }
    p->xy[2 * p->n] = x;
    p->xy[2 * p->n + 1] = y;
    p->n++;
}

/* Transform of font units to pixels: origin (ox, oy), scale k, rotation (c, s). */
typedef struct xf {
    double ox, oy, k, c, s;
} xf;

static void xf_add(pts *p, const xf *t, double u, double v)
{
    /* font y is up, image y is down */
    double x = u * t->k, y = -v * t->k;
    pts_add(p, t->ox + t->c * x + t->s * y, t->oy - t->s * x + t->c * y);
}

/* Append the strokes of one glyph at pen position pen (font units) to p. */
static void glyph_strokes(pts *p, const glyph *g, const xf *t, double pen)
{
    const char *s = g->s;
    while (*s) {
        while (*s == ' ' || *s == ';') s++;
        if (!*s) break;
        if (*s == 'a') {
            char *e;
            double v[6];
            s++;
            for (int i = 0; i < 6; i++) {
                v[i] = strtod(s, &e);
                s = e;
            }
            int nseg = (int)ceil(fabs(v[5] - v[4]) / 10.0);
            if (nseg < 2) nseg = 2;
            for (int i = 0; i <= nseg; i++) {
                double a = (v[4] + (v[5] - v[4]) * i / nseg) * M_PI / 180.0;
                xf_add(p, t, pen + v[0] + v[2] * cos(a), v[1] + v[3] * sin(a));
            }
        } else {
            while (*s && *s != ';') {
                char *e;
                double u = strtod(s, &e);
                if (e == s) break;
                double v = strtod(e, &e);
                s = e;
                xf_add(p, t, pen + u, v);
                while (*s == ' ') s++;
            }
        }
        pts_add(p, NAN, NAN);
    }
}

static double units_width(const char *s)
{
    double w = 0;
    while (*s) w += find_glyph(utf8_next(&s))->adv + TRACK;
    return w;
}

double bl_text_width(const char *s, double size)
{
    return s ? units_width(s) * size * 0.035 : 0;
}

double bl_draw_text(bl_image *img, const char *s, double x, double y, double size, int halign,
                    int valign, double angle_deg, unsigned rgb)
{
    if (!s || !*s || size <= 0) return 0;
    xf t;
    t.k = size * 0.035; /* 20 units of capital height = 0.7 em */
    double a = angle_deg * M_PI / 180.0;
    t.c = cos(a);
    t.s = sin(a);
    double w = units_width(s);
    double du = halign == 1 ? -0.5 * w : halign == 2 ? -w : 0;
    double dv = valign == 1 ? -10 : valign == 2 ? -20 : 0;
    /* shift the origin by (du, dv) font units along the rotated axes (see xf_add) */
    t.ox = x + t.c * du * t.k - t.s * dv * t.k;
    t.oy = y - t.s * du * t.k - t.c * dv * t.k;
    pts p = {NULL, 0, 0};
    double pen = 0;
    while (*s) {
        const glyph *g = find_glyph(utf8_next(&s));
        glyph_strokes(&p, g, &t, pen);
        pen += g->adv + TRACK;
    }
    double lw = size * 0.085;
    if (lw < 1.0) lw = 1.0;
    if (p.n) bl_draw_polyline(img, p.xy, p.n, lw, rgb, 1.0, 0);
    free(p.xy);
    return w * t.k;
}
