/*
 * atomic.h -- atomic output shared by every writer in core/ and renderer/ (.vtu, .pvd, .inp,
 * .modes, profiles, PNG, plot CSV): the data go to "<path>.tmp-<pid>" beside the target and
 * are renamed onto it only when complete, so a failed or interrupted write leaves an earlier
 * file of that name intact and no temporary behind.  An existing target that is not a
 * regular file (a device, a FIFO, a directory) is never replaced.
 */
#ifndef BL_ATOMIC_H
#define BL_ATOMIC_H

#include <stdio.h>

#include "ctx.h"

typedef struct bl_out bl_out;

/* Start an atomic write of `path`.  Returns NULL with the reason in ctx (BL_EIO: "cannot
 * write '<path>': <strerror>", or that the target is not a regular file) on failure. */
bl_out *bl_out_open(bl_ctx *ctx, const char *path);
/* The stdio stream to write to (binary mode). */
FILE *bl_out_file(bl_out *o);
/* The target path. */
const char *bl_out_path(const bl_out *o);
/* Finish: with ok != 0 flush, check for write errors and rename into place; with ok == 0
 * (or after a write error) remove the temporary.  Returns BL_OK, or BL_EIO with a message
 * naming the target and the reason (e.g. "No space left on device").  Frees o. */
int bl_out_close(bl_out *o, int ok);

#endif
