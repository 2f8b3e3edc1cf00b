/*
 * recovery.c -- hex strain/stress recovery and nodal averaging (recovery.h).
 * Gauss values from bl_hex8_stress (sigma = D B u at the 2x2x2 points; incompatible modes
 * recovered from u), nodal values by the trilinear extrapolation of the Gauss values
 * (Cook et al., "Concepts and Applications of FEA", 4th ed., §6.14) averaged with equal
 * weights over the elements of the node.
 */
#include <string.h>

#include "element.h"
#include "element_kind.h"
#include "recovery.h"

void bl_recovery_free(bl_ctx *ctx, bl_recovery **pr)
{
    if (!pr || !*pr) return;
    bl_recovery *r = *pr;
    bl_free(ctx, r->hex);
    bl_free(ctx, r->sig_gp);
    bl_free(ctx, r->eps_gp);
    bl_free(ctx, r->sig_node);
    bl_free(ctx, r->eps_node);
    bl_free(ctx, r->vm_node);
    bl_free(ctx, r->count);
    bl_free(ctx, r);
    *pr = NULL;
}

static int alloc_rec(bl_ctx *ctx, bl_recovery *r)
{
    size_t nh = (size_t)(r->nhex ? r->nhex : 1), nn = (size_t)(r->nnodes ? r->nnodes : 1);
    r->hex = bl_malloc(ctx, nh * sizeof(int));
    r->sig_gp = bl_malloc(ctx, nh * 6 * BL_EL_MAX_GAUSS * sizeof(double));
    r->eps_gp = bl_malloc(ctx, nh * 6 * BL_EL_MAX_GAUSS * sizeof(double));
    r->sig_node = bl_calloc(ctx, nn * 6, sizeof(double));
    r->eps_node = bl_calloc(ctx, nn * 6, sizeof(double));
    r->vm_node = bl_calloc(ctx, nn, sizeof(double));
    r->count = bl_calloc(ctx, nn, sizeof(int));
    return r->hex && r->sig_gp && r->eps_gp && r->sig_node && r->eps_node && r->vm_node &&
                   r->count
               ? BL_OK
               : BL_ENOMEM;
}

/* Gauss values of hex k (element e), extrapolated and accumulated at its nodes. */
/* Stresses of solid element e (its descriptor's stress function) into slot k. */
static int one_solid(bl_ctx *ctx, const bl_model *m, const double *u6, int e, bl_recovery *r,
                     int k)
{
    const bl_element *el = &m->el[e];
    const bl_element_kind *kind = &bl_element_kinds[el->type];
    double X[3 * BL_EL_MAX_NODES], u[3 * BL_EL_MAX_NODES];
    double ns[6 * BL_EL_MAX_NODES], ne[6 * BL_EL_MAX_NODES];
    for (int a = 0; a < el->nn; a++)
        for (int d = 0; d < 3; d++) {
            X[3 * a + d] = m->x[3 * el->n[a] + d];
            u[3 * a + d] = u6[6 * el->n[a] + d];
        }
    double *sg = r->sig_gp + 6 * BL_EL_MAX_GAUSS * (size_t)k,
           *eg = r->eps_gp + 6 * BL_EL_MAX_GAUSS * (size_t)k;
    int st = kind->stress(ctx, m, el, X, u, eg, sg, ne, ns);
    if (st) return bl_ctx_wrap(ctx, "recovery, element %d: ", el->id);
    for (int a = 0; a < el->nn; a++) {
        int n = el->n[a];
        for (int c = 0; c < 6; c++) {
            r->sig_node[6 * n + c] += ns[6 * a + c];
            r->eps_node[6 * n + c] += ne[6 * a + c];
        }
        r->count[n]++;
    }
    return BL_OK;
}

/* elements whose descriptor has stress points (the solids) */
static int has_stress(const bl_element *e)
{
    const bl_element_kind *k = bl_element_kind_of(e->type);
    return k && k->ngauss > 0;
}

int bl_recovery_stress(bl_ctx *ctx, const bl_model *m, const double *u6, int part,
                       bl_recovery **out)
{
    *out = NULL;
    bl_recovery *r = bl_calloc(ctx, 1, sizeof *r);
    if (!r) return BL_ENOMEM;
    r->nnodes = m->nnodes;
    for (int e = 0; e < m->nel; e++)
        r->nhex += has_stress(&m->el[e]) && (part < 0 || m->el[e].part == part);
    int st = alloc_rec(ctx, r);
    for (int e = 0, k = 0; e < m->nel && !st; e++) {
        if (!has_stress(&m->el[e]) || (part >= 0 && m->el[e].part != part)) continue;
        if ((k & 1023) == 1023 && bl_ctx_check_interrupt(ctx, "stress recovery")) st = BL_EINTR;
        r->hex[k] = e;
        if (!st) st = one_solid(ctx, m, u6, e, r, k);
        k++;
    }
    if (st) {
        bl_recovery_free(ctx, &r);
        return st;
    }
    for (int n = 0; n < m->nnodes; n++) {
        if (!r->count[n]) continue;
        for (int c = 0; c < 6; c++) {
            r->sig_node[6 * n + c] /= r->count[n];
            r->eps_node[6 * n + c] /= r->count[n];
        }
        r->vm_node[n] = bl_von_mises(r->sig_node + 6 * n);
    }
    *out = r;
    return BL_OK;
}
