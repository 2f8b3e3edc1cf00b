/*
 * ffr_rows.c -- an FFR body's attachment data from the modal rows of the FE-side adapter
 * (modes_rows.h): node positions, the three translation rows of each node, omega and zeta.
 * It lives in core/sim/ because only this layer sees both the modal basis and mbs.h.
 */
#include <string.h>

#include "sim.h"

int bl_sim_ffr_data(bl_ctx *ctx, const bl_modes_rows *r, bl_ffr_data *out)
{
    memset(out, 0, sizeof *out);
    int n = r->ncols, nn = r->nnodes;
    double *om = bl_malloc(ctx, (size_t)n * sizeof(double));
    double *ze = bl_malloc(ctx, (size_t)n * sizeof(double));
    double *nx = bl_malloc(ctx, 3 * (size_t)nn * sizeof(double) + 1);
    double *ph = bl_malloc(ctx, 3 * (size_t)nn * n * sizeof(double) + 1);
    if (!om || !ze || !nx || !ph) {
        bl_free(ctx, om), bl_free(ctx, ze), bl_free(ctx, nx), bl_free(ctx, ph);
        return BL_ENOMEM;
    }
    memcpy(om, r->omega, (size_t)n * sizeof(double));
    memcpy(ze, r->zeta, (size_t)n * sizeof(double));
    memcpy(nx, r->x, 3 * (size_t)nn * sizeof(double));
    for (int i = 0; i < nn; i++)   /* rows ux uy uz of node i: 3 of its 6 */
        memcpy(ph + 3 * (size_t)i * n, r->phi + 6 * (size_t)i * n, 3 * (size_t)n * sizeof(double));
    out->nmodes = n;
    out->omega = om, out->zeta = ze;
    out->nnodes = nn, out->nx = nx, out->nphi = ph;
    return 0;
}
