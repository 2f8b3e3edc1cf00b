/*
 * modes_rows.c -- the FE-side adapter (modes_rows.h): rows of Phi at chosen nodes with all
 * their DOF, omega, zeta and positions, in one pass.  Replaces the binding's per-node,
 * per-mode Lua calls (modes:shape scanned every row of the basis for each call:
 * O(nodes x modes x ndof)) and mbs's bl_ffr_data_from_modes (translations only).
 *
 * Pass 1 inverts the row map of a restricted basis (equation -> row) and lists, for every
 * selected node and DOF, the row of the basis that holds it; pass 2 gathers, column by column
 * (the basis is column-major), those rows into the row-major result.
 */
#include "modes_rows.h"

#include <inttypes.h>
#include <math.h>
#include <string.h>

#include "modal.h"

void bl_modes_rows_free(bl_ctx *ctx, bl_modes_rows **pr)
{
    if (!pr || !*pr) return;
    bl_modes_rows *r = *pr;
    bl_free(ctx, r->node);
    bl_free(ctx, r->ndof);
    bl_free(ctx, r->x);
    bl_free(ctx, r->phi);
    bl_free(ctx, r->omega);
    bl_free(ctx, r->zeta);
    bl_free(ctx, r->mass);
    bl_free(ctx, r);
    *pr = NULL;
}

static int alloc_rows(bl_ctx *ctx, int nn, int nc, bl_modes_rows **out)
{
    bl_modes_rows *r = bl_calloc(ctx, 1, sizeof *r);
    if (!r) return BL_ENOMEM;
    r->nnodes = nn, r->ncols = nc;
    r->node = bl_calloc(ctx, (size_t)nn + 1, sizeof(int));
    r->ndof = bl_calloc(ctx, (size_t)nn + 1, 1);
    r->x = bl_calloc(ctx, 3 * (size_t)nn + 1, sizeof(double));
    r->phi = bl_calloc(ctx, 6 * (size_t)nn * nc + 1, sizeof(double));
    r->omega = bl_calloc(ctx, (size_t)nc, sizeof(double));
    r->zeta = bl_calloc(ctx, (size_t)nc, sizeof(double));
    if (!r->node || !r->ndof || !r->x || !r->phi || !r->omega || !r->zeta) {
        bl_modes_rows_free(ctx, &r);
        return BL_ENOMEM;
    }
    *out = r;
    return 0;
}

int bl_modes_rows_extract(bl_ctx *ctx, const bl_modes *modes, const bl_dofmap *dm,
                          const double *xyz, const int *nodes, int nn, int ncols,
                          bl_modes_rows **out)
{
    *out = NULL;
    if (modes->ncols < 1) return bl_ctx_error(ctx, BL_EINVAL, "modal rows: the basis has no modes");
    if (ncols > modes->ncols)
        return bl_ctx_error(ctx, BL_EINVAL, "modal rows: %d columns asked, the basis has %d "
                            "(%d modes + %d static corrections)", ncols, modes->ncols,
                            modes->nmodes, modes->nenrich);
    if (ncols <= 0) ncols = modes->ncols;
    if (!modes->rows && modes->ndof != dm->neq)
        return bl_ctx_error(ctx, BL_EINVAL, "modal rows: the basis has %d rows but the model has "
                            "%d free DOF (modes of another model?)", modes->ndof, dm->neq);
    if (nn < 0) return bl_ctx_error(ctx, BL_EINVAL, "modal rows: negative node count");
    for (int i = 0; i < nn; i++)
        if (nodes[i] < 0 || nodes[i] >= dm->nnodes)
            return bl_ctx_error(ctx, BL_EINVAL, "modal rows: node index %d out of range (the "
                                "model has %d nodes)", nodes[i], dm->nnodes);
    bl_modes_rows *r = NULL;
    int st = alloc_rows(ctx, nn, ncols, &r);
    if (st) return st;
    int *row_of = bl_malloc(ctx, ((size_t)dm->neq + 1) * sizeof(int)); /* equation -> row */
    int *sel = bl_malloc(ctx, (6 * (size_t)nn + 1) * sizeof(int));      /* basis row -> */
    int *dst = bl_malloc(ctx, (6 * (size_t)nn + 1) * sizeof(int));      /* result row  */
    if (!row_of || !sel || !dst) {
        bl_free(ctx, row_of), bl_free(ctx, sel), bl_free(ctx, dst);
        bl_modes_rows_free(ctx, &r);
        return BL_ENOMEM;
    }
    /* pass 1: equation -> row of the basis (identity unless restricted), then the rows of
     * the selected nodes' DOF */
    for (int e = 0; e < dm->neq; e++) row_of[e] = modes->rows ? -1 : e;
    if (modes->rows)
        for (int row = 0; row < modes->ndof; row++)
            if (modes->rows[row] >= 0 && modes->rows[row] < dm->neq) row_of[modes->rows[row]] = row;
    r->nmodes = ncols < modes->nmodes ? ncols : modes->nmodes;
    r->nenrich = ncols - r->nmodes;
    int nsel = 0;
    for (int i = 0; i < nn; i++) {
        int nd = nodes[i];
        r->node[i] = nd;
        memcpy(r->x + 3 * i, xyz + 3 * (size_t)nd, 3 * sizeof(double));
        int nd6 = 0;
        for (int d = 0; d < 6; d++) {
            int e = dm->eq[6 * (size_t)nd + d];
            if (e != -2) nd6 = d < 3 ? 3 : 6;        /* -2: the node does not carry d */
            int row = e >= 0 && e < dm->neq ? row_of[e] : -1;
            if (row < 0) continue;                   /* constrained, absent, not restricted */
            sel[nsel] = row;
            dst[nsel++] = 6 * i + d;
        }
        r->ndof[i] = dm->ndof ? dm->ndof[nd] : (unsigned char)nd6;
    }
    /* pass 2: gather column by column (the basis is column-major) */
    for (int k = 0; k < ncols; k++) {
        const double *col = modes->phi + (size_t)k * modes->ndof;
        for (int j = 0; j < nsel; j++) r->phi[(size_t)dst[j] * ncols + k] = col[sel[j]];
        double l = modes->lambda[k];
        r->omega[k] = l > 0 ? sqrt(l) : 0;
        r->zeta[k] = modes->zeta ? modes->zeta[k] : 0;
    }
    bl_free(ctx, row_of), bl_free(ctx, sel), bl_free(ctx, dst);
    *out = r;
    return 0;
}

/* lumped nodal masses: each element's mass (bl_model_element_mass) shared equally by its
 * nodes, then picked for the selected nodes */
static int lumped_masses(bl_ctx *ctx, const bl_model *m, bl_modes_rows *r)
{
    double *all = bl_calloc(ctx, (size_t)m->nnodes + 1, sizeof(double));
    r->mass = bl_calloc(ctx, (size_t)r->nnodes + 1, sizeof(double));
    if (!all || !r->mass) {
        bl_free(ctx, all);
        return BL_ENOMEM;
    }
    for (int e = 0; e < m->nel; e++) {
        const bl_element *el = &m->el[e];
        double me = bl_model_element_mass(m, e);
        for (int i = 0; i < el->nn && me > 0; i++) all[el->n[i]] += me / el->nn;
    }
    for (int i = 0; i < r->nnodes; i++) r->mass[i] = all[r->node[i]];
    bl_free(ctx, all);
    return 0;
}

int bl_modes_rows_from_model(bl_ctx *ctx, const bl_modes *modes, const bl_model *model,
                             const int *nodes, int nn, int ncols, bl_modes_rows **out)
{
    *out = NULL;
    if (modes->fingerprint) {
        uint64_t fp = bl_modal_fingerprint(model);
        if (fp != modes->fingerprint)
            return bl_ctx_error(ctx, BL_ESTATE, "modes of another model: the basis was computed "
                                "for model fingerprint %016" PRIx64 ", this model is %016" PRIx64
                                " (recompute or reload the modes for this model)",
                                modes->fingerprint, fp);
    }
    bl_dofmap *dm = NULL;
    int st = bl_dof_number(ctx, model, &dm);
    if (!st) st = bl_modes_rows_extract(ctx, modes, dm, model->x, nodes, nn, ncols, out);
    bl_dof_free(ctx, &dm);
    if (!st) st = lumped_masses(ctx, model, *out);
    if (st) bl_modes_rows_free(ctx, out);
    return st;
}
