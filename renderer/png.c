/*
 * png.c -- PNG output and input through libpng's simplified API (png_image, libpng >= 1.6),
 * which reports errors in the struct instead of longjmp-ing, so nothing here jumps.
 *
 * Writing goes through core/atomic.h ("<path>.tmp-<pid>" renamed over path only when
 * complete), so a failed or interrupted write never leaves a partial PNG (DESIGN.md
 * "Nothing lost").
 */
#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic.h"
#include "image.h"

int bl_png_write(bl_ctx *ctx, const bl_image *img, const char *path)
{
    if (!path || !*path) return bl_ctx_error(ctx, BL_EINVAL, "PNG output: empty file name");
    bl_out *o = bl_out_open(ctx, path);
    if (!o) return BL_EIO;
    FILE *f = bl_out_file(o);
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    pi.width = (png_uint_32)img->w;
    pi.height = (png_uint_32)img->h;
    pi.format = PNG_FORMAT_RGB;
#ifdef PNG_IMAGE_FLAG_FAST
    /* faster filtering/compression: a little larger files, several times faster to write */
    pi.flags |= PNG_IMAGE_FLAG_FAST;
#endif
    errno = 0;
    int ok = png_image_write_to_stdio(&pi, f, 0, img->px, 3 * img->w, NULL);
    int err = errno;
    char why[320];
    /* libpng says only "Write Error" when fwrite fails: give the system's reason (a full
     * disk: "No space left on device") with it */
    if (!ok && err && ferror(f))
        snprintf(why, sizeof why, "%s (libpng: %s)", strerror(err), pi.message);
    else snprintf(why, sizeof why, "%s", ok ? "" : pi.message);
    png_image_free(&pi);
    if (!ok) {
        bl_out_close(o, 0);
        return bl_ctx_error(ctx, BL_EIO, "cannot write '%s': %s", path, why);
    }
    return bl_out_close(o, 1);   /* flush/close errors name the reason (e.g. disk full) */
}

int bl_png_read(bl_ctx *ctx, const char *path, bl_image **out)
{
    *out = NULL;
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path)) {
        int st = strstr(pi.message, "open") || strstr(pi.message, "No such") ? BL_EIO : BL_EPARSE;
        bl_ctx_error(ctx, st, "cannot read PNG '%s': %s", path, pi.message);
        png_image_free(&pi);
        return st;
    }
    pi.format = PNG_FORMAT_RGB;
    bl_image *img = NULL;
    int st = bl_image_new(ctx, (int)pi.width, (int)pi.height, 0xffffff, &img);
    if (st != BL_OK) {
        png_image_free(&pi);
        return st;
    }
    png_color bg = {255, 255, 255};
    if (!png_image_finish_read(&pi, &bg, img->px, 3 * img->w, NULL)) {
        bl_ctx_error(ctx, BL_EPARSE, "cannot read PNG '%s': %s", path, pi.message);
        png_image_free(&pi);
        bl_image_free(&img);
        return BL_EPARSE;
    }
    png_image_free(&pi);
    *out = img;
    return BL_OK;
}
