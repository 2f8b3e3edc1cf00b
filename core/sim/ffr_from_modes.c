/*
 * ffr_from_modes.c -- glue between the FE side (modes.h, dof.h) and the dynamics side
 * (mbs.h): fills the attachment-node part of a bl_ffr_data from a modal basis.  It lives in
 * core/sim/ because it is the only layer that sees both worlds (docs/architecture.md).
 */
#include <math.h>
#include <string.h>

#include "dof.h"
#include "mbs.h"
#include "modes.h"

int bl_ffr_data_from_modes(bl_ctx *ctx, const bl_modes *modes, const bl_dofmap *dm,
                           const double *xyz, const int *nodes, int nn, int nmodes,
                           bl_ffr_data *out)
{
    memset(out, 0, sizeof *out);
    /* all columns by default: eigenmodes and the static-correction (enrichment) vectors,
     * which are M-orthonormal and K-orthogonal too (modes.h), so the equations stay uncoupled */
    if (nmodes <= 0 || nmodes > modes->ncols) nmodes = modes->ncols;
    if (nmodes < 1) return bl_ctx_error(ctx, BL_EINVAL, "FFR from modes: the basis has no modes");
    if (!modes->rows && modes->ndof != dm->neq)
        return bl_ctx_error(ctx, BL_EINVAL, "FFR from modes: %d rows but the DOF map has %d "
                            "equations (restricted modes need their rows map)", modes->ndof,
                            dm->neq);
    int *row_of = bl_malloc(ctx, (size_t)(dm->neq + 1) * sizeof(int));
    double *om = bl_malloc(ctx, (size_t)nmodes * sizeof(double));
    double *ze = bl_malloc(ctx, (size_t)nmodes * sizeof(double));
    double *nx = bl_malloc(ctx, 3 * (size_t)nn * sizeof(double) + 1);
    double *ph = bl_calloc(ctx, 3 * (size_t)nn * nmodes + 1, sizeof(double));
    if (!row_of || !om || !ze || !nx || !ph) {
        bl_free(ctx, row_of), bl_free(ctx, om), bl_free(ctx, ze), bl_free(ctx, nx), bl_free(ctx, ph);
        return BL_ENOMEM;
    }
    for (int e = 0; e < dm->neq; e++) row_of[e] = modes->rows ? -1 : e;
    if (modes->rows)
        for (int r = 0; r < modes->ndof; r++)
            if (modes->rows[r] >= 0 && modes->rows[r] < dm->neq) row_of[modes->rows[r]] = r;
    int st = 0;
    for (int i = 0; i < nn && !st; i++) {
        int nd = nodes[i];
        if (nd < 0 || nd >= dm->nnodes) {
            st = bl_ctx_error(ctx, BL_EINVAL, "FFR from modes: node index %d out of range "
                              "(model has %d nodes)", nd, dm->nnodes);
            break;
        }
        for (int a = 0; a < 3; a++) {
            nx[3 * i + a] = xyz[3 * (size_t)nd + a];
            int e = dm->eq[6 * (size_t)nd + a], r = e >= 0 ? row_of[e] : -1;
            if (r < 0) continue; /* constrained, absent or not in the restricted basis */
            for (int k = 0; k < nmodes; k++)
                ph[(size_t)(3 * i + a) * nmodes + k] = modes->phi[(size_t)k * modes->ndof + r];
        }
    }
    for (int k = 0; k < nmodes && !st; k++) {
        double l = modes->lambda[k];
        om[k] = l > 0 ? sqrt(l) : 0;
        ze[k] = modes->zeta ? modes->zeta[k] : 0;
    }
    bl_free(ctx, row_of);
    if (st) {
        bl_free(ctx, om), bl_free(ctx, ze), bl_free(ctx, nx), bl_free(ctx, ph);
        return st;
    }
    out->nmodes = nmodes;
    out->omega = om, out->zeta = ze;
    out->nnodes = nn, out->nx = nx, out->nphi = ph;
    return 0;
}
