/*
 * image.h -- RGB images and the 2D drawing layer shared by the 3D renderer overlays
 * (colour bar, title, annotations) and the line plots: anti-aliased thick polylines, filled
 * rectangles and polygons, text in the embedded stroke font (font.c), PNG in/out (png.c).
 *
 * Pixels are 8-bit RGB, row 0 at the top, x to the right; coordinates are in pixels with
 * pixel (i, j) covering [i, i+1) x [j, j+1), so its centre is (i+0.5, j+0.5).  Colours
 * are packed 0xRRGGBB.  All drawing clips to the image; nothing here can fail except
 * allocation and file I/O, which return a status and record the message in the context.
 */
#ifndef BL_IMAGE_H
#define BL_IMAGE_H

#include <stddef.h>

#include "ctx.h"

typedef struct bl_image {
    int w, h;            /* size in pixels */
    unsigned char *px;   /* 3*w*h bytes, owned; allocated with bl_malloc on ctx */
    bl_ctx *ctx;         /* borrowed, for bl_free */
} bl_image;

/* Allocate a w x h image filled with colour rgb (0xRRGGBB).  w, h must be in 1..16384
 * (BL_EINVAL otherwise, message names the size).  Free with bl_image_free. */
int bl_image_new(bl_ctx *ctx, int w, int h, unsigned rgb, bl_image **out);
void bl_image_free(bl_image **img);
/* 1 when the context's interrupt flag (Ctrl-C) is set, without consuming it.  The drawing
 * routines below poll it in their long loops and return early, leaving the image partly
 * drawn; the caller (bl_plot_render, bl_render_frame) then reports BL_EINTR. */
int bl_draw_interrupted(const bl_ctx *ctx);
/* Read pixel (x, y) as 0xRRGGBB (0 when outside). */
unsigned bl_image_get(const bl_image *img, int x, int y);

/* Fill the axis-aligned rectangle [x0, x1) x [y0, y1) (integer pixels, clipped). */
void bl_draw_rect(bl_image *img, int x0, int y0, int x1, int y1, unsigned rgb);
/* Anti-aliased polyline of n points (xy interleaved, pixel units), width w pixels, round
 * joins and caps; alpha in [0,1].  Coverage of the whole polyline is accumulated with max()
 * before compositing, so joints are not darkened.  dash > 0: dash length in pixels (gaps
 * equal), 0 solid. */
void bl_draw_polyline(bl_image *img, const double *xy, int n, double w, unsigned rgb,
                      double alpha, double dash);
/* One anti-aliased segment (convenience for bl_draw_polyline with two points). */
void bl_draw_line(bl_image *img, double x0, double y0, double x1, double y1, double w,
                  unsigned rgb);
/* Anti-aliased filled polygon (even-odd rule, 4x4 samples per pixel). */
void bl_draw_polygon(bl_image *img, const double *xy, int n, unsigned rgb, double alpha);

/* Text in the embedded stroke font (font.c).  size = em height in pixels (cap height is
 * 0.7 size).  (x, y) is the anchor; halign 0 left, 1 centre, 2 right; valign 0 baseline,
 * 1 middle of the capitals, 2 top of the capitals.  angle_deg 0 or 90 (reads bottom to
 * top).  UTF-8 input: ASCII plus ° µ ² ³ · × ± Δ Φ α ε λ ν ρ σ τ φ ω; other code points
 * draw as '?'.
 * Returns the advance width in pixels. */
double bl_draw_text(bl_image *img, const char *s, double x, double y, double size, int halign,
                    int valign, double angle_deg, unsigned rgb);
/* Width in pixels of s at this size (no drawing). */
double bl_text_width(const char *s, double size);

/* Write img as an 8-bit RGB PNG.  The file is written to "<path>.tmp-<pid>" and renamed to
 * path when complete; on any error the temporary is removed and nothing is left behind
 * (an existing file at path is untouched).  BL_EIO with the path and the cause. */
int bl_png_write(bl_ctx *ctx, const bl_image *img, const char *path);
/* Read a PNG (any bit depth / colour type, converted to 8-bit RGB, alpha composited on
 * white).  BL_EIO / BL_EPARSE naming the path. */
int bl_png_read(bl_ctx *ctx, const char *path, bl_image **out);

/* Compare two images of equal size: returns the fraction of pixels whose largest channel
 * difference exceeds tol (0..255), and fills *maxdiff.  When diff_out is not NULL and the
 * sizes match it receives a new image: differing pixels red on a faded copy of a. Returns
 * -1 when the sizes differ. */
double bl_image_compare(const bl_image *a, const bl_image *b, int tol, int *maxdiff,
                        bl_image **diff_out);

#endif
