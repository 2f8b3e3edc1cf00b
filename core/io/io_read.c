/*
 * io_read.c -- what every reader shares: reading a whole text file into memory, and the
 * import dispatcher by file extension (one row per format).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "io.h"

int bl_io_read_text(bl_ctx *ctx, const char *path, char **out)
{
    FILE *f = fopen(path, "rb");
    if (!f) return bl_ctx_error(ctx, BL_EIO, "cannot open '%s': %s", path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    char *b = bl_malloc(ctx, cap);
    if (!b) {
        fclose(f);
        return BL_ENOMEM;
    }
    size_t r;
    while ((r = fread(b + n, 1, cap - n - 1, f)) > 0) {
        n += r;
        if (n + 1 >= cap) {
            char *nb = bl_realloc(ctx, b, cap * 2);
            if (!nb) {
                bl_free(ctx, b);
                fclose(f);
                return BL_ENOMEM;
            }
            b = nb;
            cap *= 2;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        bl_free(ctx, b);
        return bl_ctx_error(ctx, BL_EIO, "error reading '%s'", path);
    }
    b[n] = 0;
    *out = b;
    return BL_OK;
}

static int read_msh(bl_model *m, const char *path) { return bl_io_read_msh(m, path, BL_HEX_FULL); }

/* The formats bl_io_read knows: a new reader is one file plus one row here. */
static const struct {
    const char *ext;
    int (*read)(bl_model *m, const char *path);
} readers[] = {
    {".inp", bl_io_read_inp},
    {".msh", read_msh},
};

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && !strcasecmp(path + n - e, ext);
}

int bl_io_read(bl_model *m, const char *path)
{
    for (size_t i = 0; i < sizeof readers / sizeof readers[0]; i++)
        if (has_ext(path, readers[i].ext)) return readers[i].read(m, path);
    return bl_ctx_error(m->ctx, BL_EUNSUP, "import '%s': unknown file type (expected .inp or "
                        ".msh)", path);
}
