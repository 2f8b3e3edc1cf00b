/*
 * hist.h -- the history of a coupled run: named columns of samples with units, one row per
 * recorded time.  Column names are dotted paths ("t", "probes.mid.uz", "loads.1.force",
 * "wheelsets.1.contact.right.N"); numeric segments are 1-based (they are what the user sees:
 * the Lua binding turns "loads.1.x" into h.loads[1].x, the CSV header shows the name).
 * Written to CSV with the unit of each column in its header, atomically (temporary file +
 * rename, atomic.h), so a failed write leaves an earlier file intact.
 */
#ifndef BL_HIST_H
#define BL_HIST_H

#include "ctx.h"

typedef struct bl_hist {
    bl_ctx *ctx;
    int ncol, capcol;
    char (*name)[96];        /* [ncol] */
    char (*unit)[16];        /* [ncol] */
    double **col;            /* [ncol][caprow] */
    int nrow, caprow;        /* rows recorded, allocated */
} bl_hist;

/* Create an empty history.  *out owned by the caller (bl_hist_free). */
int bl_hist_new(bl_ctx *ctx, bl_hist **out);
void bl_hist_free(bl_hist **h);
/* Add a column (before the first row, or later: earlier rows are 0); returns its index or a
 * status < 0.  Names must be unique (BL_EINVAL naming the column otherwise). */
int bl_hist_column(bl_hist *h, const char *name, const char *unit);
/* Index of a column by name, or -1. */
int bl_hist_find(const bl_hist *h, const char *name);
/* Start a new row (all columns 0); returns its index or BL_ENOMEM. */
int bl_hist_row(bl_hist *h);
/* Set column c of the current (last) row. */
void bl_hist_set(bl_hist *h, int c, double v);
/* Write all columns to path as CSV: header "name [unit]", one line per row, %.10g. */
int bl_hist_write_csv(const bl_hist *h, const char *path);

#endif
