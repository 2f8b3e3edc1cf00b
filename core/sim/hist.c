/*
 * hist.c -- named, unit-tagged history columns of a coupled run and their CSV writer
 * (hist.h).  Rows grow geometrically (amortized O(1) per sample).
 */
#include "hist.h"

#include <stdio.h>
#include <string.h>

#include "atomic.h"

int bl_hist_new(bl_ctx *ctx, bl_hist **out)
{
    *out = bl_calloc(ctx, 1, sizeof **out);
    if (!*out) return BL_ENOMEM;
    (*out)->ctx = ctx;
    return 0;
}

void bl_hist_free(bl_hist **ph)
{
    if (!ph || !*ph) return;
    bl_hist *h = *ph;
    for (int c = 0; c < h->ncol; c++) bl_free(h->ctx, h->col[c]);
    bl_free(h->ctx, h->col);
    bl_free(h->ctx, h->name);
    bl_free(h->ctx, h->unit);
    bl_free(h->ctx, h);
    *ph = NULL;
}

int bl_hist_find(const bl_hist *h, const char *name)
{
    for (int c = 0; c < h->ncol; c++)
        if (!strcmp(h->name[c], name)) return c;
    return -1;
}

int bl_hist_column(bl_hist *h, const char *name, const char *unit)
{
    if (strlen(name) >= sizeof h->name[0])
        return bl_ctx_error(h->ctx, BL_EINVAL, "history: column name '%s' too long", name);
    if (bl_hist_find(h, name) >= 0)
        return bl_ctx_error(h->ctx, BL_EINVAL, "history: column '%s' defined twice", name);
    if (h->ncol == h->capcol) {
        int nc = h->capcol ? 2 * h->capcol : 32;
        char (*nm)[96] = bl_realloc(h->ctx, h->name, (size_t)nc * sizeof *nm);
        if (!nm) return BL_ENOMEM;
        h->name = nm;
        char (*un)[16] = bl_realloc(h->ctx, h->unit, (size_t)nc * sizeof *un);
        if (!un) return BL_ENOMEM;
        h->unit = un;
        double **cl = bl_realloc(h->ctx, h->col, (size_t)nc * sizeof *cl);
        if (!cl) return BL_ENOMEM;
        h->col = cl;
        h->capcol = nc;
    }
    int c = h->ncol;
    h->col[c] = bl_calloc(h->ctx, (size_t)h->caprow + 1, sizeof(double));
    if (!h->col[c]) return BL_ENOMEM;
    snprintf(h->name[c], sizeof h->name[c], "%s", name);
    snprintf(h->unit[c], sizeof h->unit[c], "%s", unit ? unit : "");
    h->ncol++;
    return c;
}

int bl_hist_row(bl_hist *h)
{
    if (h->nrow == h->caprow) {
        int nr = h->caprow ? 2 * h->caprow : 256;
        for (int c = 0; c < h->ncol; c++) {
            double *p = bl_realloc(h->ctx, h->col[c], ((size_t)nr + 1) * sizeof(double));
            if (!p) return BL_ENOMEM;
            h->col[c] = p;
        }
        h->caprow = nr;
    }
    for (int c = 0; c < h->ncol; c++) h->col[c][h->nrow] = 0;
    return h->nrow++;
}

void bl_hist_set(bl_hist *h, int c, double v)
{
    if (c >= 0 && c < h->ncol && h->nrow > 0) h->col[c][h->nrow - 1] = v;
}

int bl_hist_write_csv(const bl_hist *h, const char *path)
{
    bl_out *o = bl_out_open(h->ctx, path);
    if (!o) return h->ctx->status ? h->ctx->status : BL_EIO;
    FILE *f = bl_out_file(o);
    for (int c = 0; c < h->ncol; c++)
        fprintf(f, "%s%s%s%s%s", c ? "," : "", h->name[c], h->unit[c][0] ? " [" : "", h->unit[c],
                h->unit[c][0] ? "]" : "");
    fputc('\n', f);
    for (int r = 0; r < h->nrow; r++) {
        for (int c = 0; c < h->ncol; c++) fprintf(f, "%s%.10g", c ? "," : "", h->col[c][r]);
        fputc('\n', f);
    }
    return bl_out_close(o, !ferror(f));
}
