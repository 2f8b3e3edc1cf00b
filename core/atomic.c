/*
 * atomic.c -- atomic output (atomic.h): write to "<path>.tmp-<pid>", rename(2) onto the
 * target when complete (POSIX rename replaces the target atomically on one file system).
 */
#include "atomic.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct bl_out {
    bl_ctx *ctx;
    FILE *f;
    char *path, *tmp;
};

static void out_free(bl_out *o)
{
    bl_ctx *ctx = o->ctx;
    bl_free(ctx, o->path);
    bl_free(ctx, o->tmp);
    bl_free(ctx, o);
}

bl_out *bl_out_open(bl_ctx *ctx, const char *path)
{
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        bl_ctx_error(ctx, BL_EIO, "cannot write '%s': it exists and is not a regular file "
                     "(a directory, device or FIFO is never replaced)", path);
        return NULL;
    }
    size_t n = strlen(path);
    bl_out *o = bl_calloc(ctx, 1, sizeof *o);
    if (!o) return NULL;
    o->ctx = ctx;
    o->path = bl_malloc(ctx, n + 1);
    o->tmp = bl_malloc(ctx, n + 32);
    if (!o->path || !o->tmp) {
        out_free(o);
        return NULL;
    }
    memcpy(o->path, path, n + 1);
    snprintf(o->tmp, n + 32, "%s.tmp-%ld", path, (long)getpid());
    o->f = fopen(o->tmp, "wb");
    if (!o->f) {
        bl_ctx_error(ctx, BL_EIO, "cannot write '%s': %s", path, strerror(errno));
        out_free(o);
        return NULL;
    }
    return o;
}

FILE *bl_out_file(bl_out *o) { return o->f; }

const char *bl_out_path(const bl_out *o) { return o->path; }

int bl_out_close(bl_out *o, int ok)
{
    bl_ctx *ctx = o->ctx;
    int st = BL_OK;
    errno = 0;
    int bad = ferror(o->f) || fflush(o->f) != 0;
    int err = errno;
    if (fclose(o->f) != 0 || bad) {
        if (!err) err = errno;
        if (ok)
            st = bl_ctx_error(ctx, BL_EIO, "error writing '%s': %s", o->path,
                              err ? strerror(err) : "write error (disk full?)");
        ok = 0;
    }
    if (ok && rename(o->tmp, o->path) != 0) {
        st = bl_ctx_error(ctx, BL_EIO, "cannot replace '%s': %s", o->path, strerror(errno));
        ok = 0;
    }
    if (!ok) remove(o->tmp);
    out_free(o);
    return st;
}
