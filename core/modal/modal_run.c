/*
 * modal_run.c -- the modal workflow of a model (modal_run.h): assembly of K and M, the
 * static-correction equations, the modal-truncation load patterns (modal_truncation.h,
 * docs/theory/modal.md "Modal truncation check"), the solve (modal.c), the modal damping
 * (modes.h §5: uniform, per mode, Rayleigh, or the materials' assembled C projected on the
 * basis) and the equation map.  Moved here from the Lua binding (issue 12: workflows in
 * core, bindings translate); behaviour and messages unchanged.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "dof.h"
#include "modal_run.h"
#include "modal_slepc.h"

/* Free equation numbers of the selected node DOFs (constrained/absent ones skipped). */
static int *enrich_eqs(bl_ctx *ctx, const bl_assembly *a, const int *nodes, int nn,
                       unsigned dmask, int *ne)
{
    int *eq = bl_malloc(ctx, sizeof(int) * (size_t)(6 * nn + 1)), nd = 0;
    for (int i = 0; eq && i < nn; i++)
        for (int d = 0; d < 6; d++)
            if ((dmask >> d) & 1) {
                int e = a->dof->eq[6 * nodes[i] + d];
                if (e >= 0) eq[nd++] = e;
            }
    *ne = nd;
    return eq;
}

/* Does the model carry loads (nodal or gravity)? */
static int model_has_loads(const bl_model *m)
{
    if (m->gravity[0] != 0 || m->gravity[1] != 0 || m->gravity[2] != 0) return 1;
    for (size_t i = 0; i < 6 * (size_t)m->nnodes; i++)
        if (m->load[i] != 0) return 1;
    return 0;
}

/* Load patterns: the assembled loads (if any) and unit vertical (uz) loads at up to
 * BL_MODAL_TRUNCATION_RAIL nodes of the node set "rail" (the track builders' flexible
 * rails), evenly along the set.  *F (neq x nf) owned by the caller. */
static int trunc_patterns(bl_ctx *ctx, bl_assembly *a, const bl_model *m,
                          bl_modal_truncation_report *t, double **F)
{
    int n = a->dof->neq, st = 0, is = bl_model_find_set(m, "rail", 0), nr = 0, *rn = NULL;
    *F = NULL;
    t->has_loads = model_has_loads(m);
    if (t->has_loads && (st = bl_assembly_build(a, BL_ASM_F)) != 0) return st;
    if (is >= 0) {
        const bl_set *rs = &m->set[is];
        int want = rs->n < BL_MODAL_TRUNCATION_RAIL ? rs->n : BL_MODAL_TRUNCATION_RAIL;
        if (!(rn = bl_malloc(ctx, sizeof(int) * (size_t)(want > 0 ? want : 1)))) return BL_ENOMEM;
        for (int k = 0; k < want; k++) {
            int node = rs->items[want > 1 ? (int)((long)k * (rs->n - 1) / (want - 1)) : 0];
            if (a->dof->eq[6 * node + 2] >= 0) rn[nr++] = node;
        }
    }
    t->nf = t->has_loads + nr;
    if (t->nf == 0) {
        bl_free(ctx, rn);
        return BL_OK;
    }
    t->node = bl_malloc(ctx, sizeof(int) * (size_t)t->nf);
    t->out = bl_malloc(ctx, sizeof(double) * 3 * (size_t)t->nf);
    *F = bl_calloc(ctx, (size_t)n * t->nf, sizeof(double));
    if (!t->node || !t->out || !*F) {
        bl_free(ctx, rn);
        return BL_ENOMEM;
    }
    for (int k = 0; k < 3 * t->nf; k++) t->out[k] = NAN;   /* "not computed" until the solve */
    if (t->has_loads) {
        t->node[0] = -1;
        memcpy(*F, a->f, sizeof(double) * (size_t)n);
    }
    for (int k = 0; k < nr; k++) {
        int j = t->has_loads + k;
        t->node[j] = rn[k];
        (*F)[(size_t)j * n + a->dof->eq[6 * rn[k] + 2]] = 1.0;
    }
    for (int i = 0; i < 3 * t->nf; i++) t->out[i] = NAN;
    bl_free(ctx, rn);
    return BL_OK;
}

/* worst / rail figures and the warning for a captured share below the threshold */
static void trunc_summarize(bl_modal_truncation_report *t, const bl_modes *m)
{
    t->worst = t->wrail = -1;
    t->nrail = 0;
    t->mean = 0;
    t->warning[0] = 0;
    for (int k = 0; k < t->nf; k++) {
        double r = t->out[3 * k];
        if (isnan(r)) {   /* shifted solve: no static flexibility to compare with */
            t->worst = -1;
            return;
        }
        if (t->worst < 0 || r < t->out[3 * t->worst]) t->worst = k;
        if (t->node[k] >= 0) {
            t->nrail++, t->mean += r;
            if (t->wrail < 0 || r < t->out[3 * t->wrail]) t->wrail = k;
        }
    }
    if (t->nrail) t->mean /= t->nrail;
    int w = t->worst;
    if (w < 0 || !(t->out[3 * w] < BL_MODAL_TRUNCATION_WARN)) return;
    char where[96];
    int loads = t->node[w] < 0;
    if (loads) snprintf(where, sizeof where, "under the model's loads");
    else snprintf(where, sizeof where, "at rail node %d (uz)", t->node[w] + 1);
    snprintf(t->warning, sizeof t->warning,
             "Model:modal: warning: the %d modes%s (up to %.4g Hz) capture only "
             "%.1f %% of the static flexibility %s, so dynamic displacements there come out "
             "too small; add static corrections at the %s nodes, e.g. model:modal{ count = "
             "%d, enrich = { nodes = %s } }, or compute more modes (figures in "
             "modes.truncation; check = false skips the check)",
             m->nmodes, m->nenrich ? " and static corrections" : "",
             m->nmodes ? m->freq[m->nmodes - 1] : 0.0, 100 * t->out[3 * w], where,
             loads ? "loaded" : "rail", m->nmodes,
             loads ? "<the loaded nodes>, dofs = { <the loaded directions> }"
                   : "model:select{ set = \"rail\" }");
}

static int damping_apply(const bl_modal_run_opts *o, bl_assembly *a, bl_modes *m)
{
    int st = 0;
    switch (o->damping) {
    case BL_MODAL_DAMP_UNIFORM: return bl_modes_damping_uniform(m, o->zeta);
    case BL_MODAL_DAMP_PERMODE: return bl_modes_damping_permode(m, o->z, o->nz);
    case BL_MODAL_DAMP_RAYLEIGH: return bl_modes_damping_rayleigh(m, o->alpha, o->beta);
    case BL_MODAL_DAMP_MATERIALS:
    case BL_MODAL_DAMP_FULL:
        st = bl_assembly_build(a, BL_ASM_C);
        if (!st) st = bl_modal_damping_project(a->ctx, &a->cc, a->C, m);
        if (!st && o->damping == BL_MODAL_DAMP_MATERIALS) {   /* proportional: diagonal only */
            bl_free(a->ctx, m->cfull);
            m->cfull = NULL;
        }
        return st;
    default: return BL_OK;
    }
}

/* the equation -> (node, DOF) map of the numbering the rows refer to */
static int copy_map(bl_ctx *ctx, const bl_dofmap *d, bl_modal_run_result *r)
{
    r->eq_node = bl_malloc(ctx, sizeof(int) * (size_t)(d->neq > 0 ? d->neq : 1));
    r->eq_dof = bl_malloc(ctx, (size_t)(d->neq > 0 ? d->neq : 1));
    if (!r->eq_node || !r->eq_dof) return BL_ENOMEM;
    memcpy(r->eq_node, d->eq_node, sizeof(int) * (size_t)d->neq);
    memcpy(r->eq_dof, d->eq_dof, (size_t)d->neq);
    r->nnodes = d->nnodes;
    r->neq = d->neq;
    return BL_OK;
}

int bl_modal_run(bl_ctx *ctx, const bl_model *m, const bl_modal_run_opts *o,
                 bl_modal_run_result *r)
{
    memset(r, 0, sizeof *r);
    r->trunc.worst = r->trunc.wrail = -1;
    bl_modal_opts so = o->solve;
    bl_assembly *a = NULL;
    double *F = NULL;
    int *eq = NULL;
    int slepc = o->backend == BL_MODAL_BACKEND_SLEPC;
    int st = bl_assembly_new(ctx, m, &a);
    if (!st && !slepc) st = bl_assembly_build(a, BL_ASM_K | BL_ASM_M);
    if (!st && o->enrich_nodes) {
        eq = enrich_eqs(ctx, a, o->enrich_nodes, o->enrich_nn, o->enrich_dofs, &so.nenrich);
        if (!eq) st = BL_ENOMEM;
        else if (so.nenrich == 0) st = bl_ctx_error(ctx, BL_EINVAL, "enrich selects no free DOF");
    }
    if (!st && o->check && (st = trunc_patterns(ctx, a, m, &r->trunc, &F)) == 0 &&
        r->trunc.nf > 0) {
        so.trunc_F = F, so.trunc_nf = r->trunc.nf, so.trunc_out = r->trunc.out;
    }
    so.enrich = eq;
    so.fingerprint = bl_modal_fingerprint(m);
    if (!st && slepc) st = bl_modal_slepc_solve(ctx, a, &so, &r->modes, &r->stats);
    else if (!st) st = bl_modal_solve(ctx, &a->cc, a->K, a->M, &so, &r->modes, &r->stats);
    if (!st) st = damping_apply(o, a, r->modes);
    if (!st) st = copy_map(ctx, a->dof, r);
    if (!st && r->trunc.nf > 0) trunc_summarize(&r->trunc, r->modes);
    bl_free(ctx, eq);
    bl_free(ctx, F);
    bl_assembly_free(&a);
    if (st) bl_modal_run_result_free(ctx, r, 1);
    return st;
}

void bl_modal_run_result_free(bl_ctx *ctx, bl_modal_run_result *r, int free_modes)
{
    if (free_modes) bl_modes_free(&r->modes);
    bl_free(ctx, r->eq_node);
    bl_free(ctx, r->eq_dof);
    bl_free(ctx, r->trunc.node);
    bl_free(ctx, r->trunc.out);
    r->eq_node = NULL, r->eq_dof = NULL, r->trunc.node = NULL, r->trunc.out = NULL;
    r->trunc.nf = 0;
}
