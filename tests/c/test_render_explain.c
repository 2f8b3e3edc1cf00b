/*
 * test_render_explain.c -- renders that explain themselves (issue 13), checked at the
 * screenshot level:
 *   - default framing: the flexible part (the solid and what stands on it), not the rigid
 *     rail ends 20 m beyond it: bl_scene_bbox_flexible against the box computed by hand,
 *     and in the picture the solid spans most of the viewport width (with frame_all it is
 *     a thin strip, as the issue measured);
 *   - part outlines: the number of outline edges of a block is the closed-form count of
 *     its crease edges (+ the ring where two parts meet on the surface);
 *   - the caption "deformation x300" and the colour-bar caption "z [m]": the pixels in
 *     their rectangles equal the same text drawn by bl_draw_text on the background at the
 *     reported position (the font renders that string there, nothing else does);
 *   - the axes triad shows the three axis colours, the scale bar has the nice length
 *     whose pixel length the orthographic scale predicts;
 *   - Ctrl-C: with the interrupt flag set, scene building, outline extraction and a frame
 *     return BL_EINTR and hand back nothing.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_test.h"
#include "colormap.h"
#include "render.h"

/* Block [0,L]x[0,W]x[0,H] of nx*ny*nz hexes (C3D8 order) plus `extra` free node slots. */
static double *block(int nx, int ny, int nz, double L, double W, double H, int extra, int **hex,
                     int *nn, int *nh)
{
    *nn = (nx + 1) * (ny + 1) * (nz + 1);
    *nh = nx * ny * nz;
    double *x = malloc(sizeof(double) * 3 * (size_t)(*nn + extra));
    *hex = malloc(sizeof(int) * 8 * (size_t)*nh);
#define ID(i, j, k) ((i) + (nx + 1) * ((j) + (ny + 1) * (k)))
    for (int k = 0; k <= nz; k++)
        for (int j = 0; j <= ny; j++)
            for (int i = 0; i <= nx; i++) {
                double *p = x + 3 * ID(i, j, k);
                p[0] = L * i / nx, p[1] = W * j / ny, p[2] = H * k / nz;
            }
    int e = 0;
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                int *h = *hex + 8 * e++;
                h[0] = ID(i, j, k), h[1] = ID(i + 1, j, k), h[2] = ID(i + 1, j + 1, k);
                h[3] = ID(i, j + 1, k), h[4] = ID(i, j, k + 1), h[5] = ID(i + 1, j, k + 1);
                h[6] = ID(i + 1, j + 1, k + 1), h[7] = ID(i, j + 1, k + 1);
            }
#undef ID
    return x;
}

static int near_rgb(unsigned a, unsigned b, int tol)
{
    for (int s = 0; s < 24; s += 8)
        if (abs((int)((a >> s) & 255) - (int)((b >> s) & 255)) > tol) return 0;
    return 1;
}

/* The pixels of img inside box equal `text` drawn at `at` on a background-filled copy:
 * returns the number of differing pixels and, in *inked, how many pixels the text inks. */
static int text_matches(bl_ctx *ctx, const bl_image *img, const int box[4], const char *text,
                        const double at[4], unsigned ink, unsigned bg, int *inked)
{
    bl_image *ref = NULL;
    *inked = 0;
    if (bl_image_new(ctx, img->w, img->h, bg, &ref)) return -1;
    bl_draw_text(ref, text, at[0], at[1], at[2], (int)at[3], 0, 0, ink);
    int bad = 0;
    for (int y = box[1]; y < box[3]; y++)
        for (int x = box[0]; x < box[2]; x++) {
            unsigned want = bl_image_get(ref, x, y);
            *inked += want != bg;
            bad += bl_image_get(img, x, y) != want;
        }
    bl_image_free(&ref);
    return bad;
}

/* A 2 x 1 x 0.5 block on [0, 2] (two parts split at x = 1) with a rail on top at
 * z = 0.6 from x = -20 to 22: rigid ends [-20, 0] and [2, 22], flexible [0, 2]. */
static bl_scene *track_like(bl_ctx *ctx, double **xout, int *nnout)
{
    int nn, nh, *hex;
    double *x = block(4, 2, 1, 2.0, 1.0, 0.5, 4, &hex, &nn, &nh);
    double rail[4][3] = {{-20, 0.5, 0.6}, {0, 0.5, 0.6}, {2, 0.5, 0.6}, {22, 0.5, 0.6}};
    memcpy(x + 3 * nn, rail, sizeof rail);
    int part[8];
    for (int e = 0; e < nh; e++) part[e] = (e % 4) < 2 ? 0 : 1; /* columns i = 0, 1 -> part 0 */
    bl_scene *s = NULL;
    ASSERT_EQ_INT(bl_scene_new(ctx, nn + 4, x, nh, hex, NULL, part, 0, &s), 0);
    int beams[6] = {nn, nn + 1, nn + 1, nn + 2, nn + 2, nn + 3}, bpart[3] = {2, 3, 2};
    if (s) ASSERT_EQ_INT(bl_scene_add_lines(s, BL_LINE_BEAM, 3, beams, NULL, bpart), 0);
    free(hex);
    *xout = x;
    *nnout = nn + 4;
    return s;
}

static void test_framing_outlines(bl_ctx *ctx)
{
    double *x;
    int nn;
    bl_scene *s = track_like(ctx, &x, &nn);
    if (!s) return;
    double all[6], flex[6];
    ASSERT_EQ_INT(bl_scene_bbox(s, NULL, 1, -1, all), 0);
    ASSERT_EQ_INT(bl_scene_bbox_flexible(s, NULL, 1, flex), 0);
    ASSERT_NEAR(all[0], -20, 1e-15);
    ASSERT_NEAR(all[3], 22, 1e-15);
    /* solid x 0..2, y 0..1, z 0..0.5, grown by the rail nodes at x = 0 and 2 (z 0.6) */
    double want[6] = {0, 0, 0, 2, 1, 0.6};
    for (int k = 0; k < 6; k++) ASSERT_ABS(flex[k], want[k], 1e-12);
    /* outlines: a 4 x 2 x 1 block has 4 (4 + 2 + 1) = 28 crease edge segments; the part
     * boundary at x = 1 adds its ring on the surface: 1 + 1 (y faces) + 2 + 2 (z faces) */
    ASSERT_EQ_INT(bl_scene_noutlines(s), 28 + 6);
    bl_scene_free(&s);
    free(x);
    int nh, *hex;
    x = block(4, 2, 1, 2.0, 1.0, 0.5, 0, &hex, &nn, &nh);
    ASSERT_EQ_INT(bl_scene_new(ctx, nn, x, nh, hex, NULL, NULL, 0, &s), 0);
    if (s) ASSERT_EQ_INT(bl_scene_noutlines(s), 28);
    bl_scene_free(&s);
    free(hex);
    free(x);
    bl_ctx_clear(ctx);
}

/* Horizontal pixel extent of the solid's lower half: pixels of viridis(t) for t < 0.4 (the
 * field is z: the rail on top, at the upper end of the range, does not count). */
static int solid_width(const bl_image *img, const int vp[4])
{
    int x0 = 1 << 30, x1 = -1;
    for (int y = vp[1]; y < vp[3]; y++)
        for (int x = vp[0]; x < vp[2]; x++) {
            unsigned c = bl_image_get(img, x, y);
            for (int k = 0; k <= 8; k++)
                if (near_rgb(c, bl_colormap_rgb(bl_colormap_find("viridis"), 0.05 * k), 30)) {
                    if (x < x0) x0 = x;
                    if (x > x1) x1 = x;
                    break;
                }
        }
    return x1 >= x0 ? x1 - x0 : 0;
}

static void test_overlays(bl_ctx *ctx, bl_renderer *r)
{
    double *x;
    int nn;
    bl_scene *s = track_like(ctx, &x, &nn);
    if (!s) return;
    double *u = calloc(3 * (size_t)nn, sizeof *u), *f = malloc(sizeof *f * (size_t)nn);
    for (int n = 0; n < nn; n++) {
        u[3 * n + 2] = -1e-4 * sin(M_PI * fmin(fmax(x[3 * n] / 2, 0), 1)); /* 0.1 mm sag */
        f[n] = x[3 * n + 2];
    }
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 640, o.height = 400;
    o.camera.preset = BL_CAM_SIDE;
    o.disp = u, o.scale = 300;
    o.field = f, o.field_n = nn, o.field_label = "z", o.units = "m";
    o.triad = o.scalebar = o.outlines = 1;
    bl_image *img = NULL;
    bl_view v;
    bl_render_info info;
    ASSERT_EQ_INT(bl_render_frame_info(r, s, &o, &img, &v, &info), 0);
    if (!img) goto done;
    bl_png_write(ctx, img, BL_TEST_TMP "/render_explain.png");
    /* caption naming the magnification, drawn exactly where reported */
    ASSERT_STR_CONTAINS(info.caption, "deformation \xc3\x97" "300");
    int inked = 0, bad = text_matches(ctx, img, info.caption_box, info.caption, info.caption_at,
                                      0x101010, 0xffffff, &inked);
    ASSERT_EQ_INT(bad, 0);
    ASSERT_TRUE(inked > 100);
    /* colour-bar caption with the unit */
    ASSERT_STR_CONTAINS(info.bar_caption, "z [m]");
    double *at = info.bar_caption_at;
    int cbox[4] = {(int)at[0] - 2, (int)(at[1] - at[2]), (int)(at[0] + bl_text_width("z [m]", at[2]) + 3),
                   (int)(at[1] + 0.35 * at[2])};
    bad = text_matches(ctx, img, cbox, info.bar_caption, at, 0x202020, 0xffffff, &inked);
    ASSERT_EQ_INT(bad, 0);
    ASSERT_TRUE(inked > 20);
    /* triad: the side view (from -y) sees x to the right (red) and z up (blue); y points
     * away from the viewer and shrinks to a dot with its green label */
    int red = 0, green = 0, blue = 0;
    for (int yy = info.triad_box[1]; yy < info.triad_box[3]; yy++)
        for (int xx = info.triad_box[0]; xx < info.triad_box[2]; xx++) {
            unsigned c = bl_image_get(img, xx, yy);
            red += near_rgb(c, 0xd62728, 30), green += near_rgb(c, 0x2ca02c, 30);
            blue += near_rgb(c, 0x1f77b4, 30);
        }
    ASSERT_TRUE(red > 15 && blue > 15 && green >= 2);
    if (!(red > 15 && blue > 15 && green >= 2))
        fprintf(stderr, "triad box %d %d %d %d: red %d green %d blue %d\n", info.triad_box[0],
                info.triad_box[1], info.triad_box[2], info.triad_box[3], red, green, blue);
    /* scale bar: 1, 2 or 5 x 10^k metres, its pixel length = length * vw / (2 hw) */
    double m = info.scalebar_m, e = pow(10, floor(log10(m))), mant = m / e;
    ASSERT_TRUE(fabs(mant - 1) < 1e-9 || fabs(mant - 2) < 1e-9 || fabs(mant - 5) < 1e-9);
    double px = m * v.vw / (2 * v.hw);
    ASSERT_ABS(info.scalebar_box[2] - info.scalebar_box[0], px + 2, 2);
    /* framing: the flexible 2 m fill the viewport's width (fit: 2 / 2.12 of it) */
    int w = solid_width(img, info.viewport), vw = info.viewport[2] - info.viewport[0];
    ASSERT_TRUE(w > 0.85 * vw);
    ASSERT_ABS(info.frame[0], 0, 1e-9);
    ASSERT_ABS(info.frame[3], 2, 1e-9);
    bl_image_free(&img);
    /* everything framed: the 42 m rail makes the solid a strip (the complaint) */
    o.camera.frame_all = 1;
    ASSERT_EQ_INT(bl_render_frame_info(r, s, &o, &img, &v, &info), 0);
    if (img) {
        w = solid_width(img, info.viewport);
        ASSERT_TRUE(w < 0.2 * vw);
    }
    bl_image_free(&img);
    /* no magnification named without a displacement; an explicit caption wins */
    o.disp = NULL;
    char cap[64];
    bl_render_caption(&o, cap, sizeof cap);
    ASSERT_EQ_INT((int)strlen(cap), 0);
    o.caption = "mode 3";
    bl_render_caption(&o, cap, sizeof cap);
    ASSERT_STR_CONTAINS(cap, "mode 3");
done:
    free(u);
    free(f);
    free(x);
    bl_scene_free(&s);
    bl_ctx_clear(ctx);
}

/* Ctrl-C: the interrupt flag set before each step stops it with BL_EINTR, nothing kept. */
static void test_interrupt(bl_ctx *ctx, bl_renderer *r)
{
    int nn, nh, *hex;
    double *x = block(40, 40, 12, 4.0, 4.0, 1.2, 0, &hex, &nn, &nh); /* 19 200 hexes */
    bl_scene *s = NULL;
    bl_ctx_interrupt(ctx);
    ASSERT_EQ_INT(bl_scene_new(ctx, nn, x, nh, hex, NULL, NULL, 0, &s), BL_EINTR);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "interrupted by user during rendering");
    ASSERT_TRUE(s == NULL);
    bl_ctx_clear(ctx);
    ASSERT_EQ_INT(bl_scene_new(ctx, nn, x, nh, hex, NULL, NULL, 0, &s), 0);
    if (s) {
        bl_ctx_interrupt(ctx);
        ASSERT_EQ_INT(bl_scene_build_outlines(s), BL_EINTR); /* 2 (1600 + 2 x 480) > 4096 faces */
        bl_ctx_clear(ctx);
        bl_render_opts o;
        bl_render_opts_default(&o);
        o.width = 200, o.height = 120;
        bl_image *img = NULL;
        bl_ctx_interrupt(ctx);
        ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, NULL, NULL), BL_EINTR);
        ASSERT_TRUE(img == NULL);
        ASSERT_TRUE(ctx->interrupt == 0);
        bl_ctx_clear(ctx);
        ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, NULL, NULL), 0);
        bl_image_free(&img);
    }
    bl_scene_free(&s);
    free(hex);
    free(x);
    bl_ctx_clear(ctx);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_renderer *r = NULL;
    ASSERT_EQ_INT(bl_renderer_new(ctx, &r), 0);
    test_framing_outlines(ctx);
    if (r) {
        test_overlays(ctx, r);
        test_interrupt(ctx, r);
    }
    bl_renderer_free(&r);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
