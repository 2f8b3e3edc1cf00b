/*
 * dof.c -- DOF numbering with constraint elimination (dof.h).
 */
#include <string.h>

#include "dof.h"

void bl_dof_free(bl_ctx *ctx, bl_dofmap **pd)
{
    if (!pd || !*pd) return;
    bl_dofmap *d = *pd;
    bl_free(ctx, d->ndof);
    bl_free(ctx, d->eq);
    bl_free(ctx, d->ceq);
    bl_free(ctx, d->eq_node);
    bl_free(ctx, d->eq_dof);
    bl_free(ctx, d->c_node);
    bl_free(ctx, d->c_dof);
    bl_free(ctx, d->c_val);
    bl_free(ctx, d->mixed);
    bl_free(ctx, d->el_bub);
    bl_free(ctx, d);
    *pd = NULL;
}

/* Count free and constrained DOFs and fill eq/ceq. */
static void number(const bl_model *m, bl_dofmap *d)
{
    int neq = 0, nc = 0, nign = 0;
    for (int i = 0; i < m->nnodes; i++) {
        for (int k = 0; k < 6; k++) {
            int *e = d->eq + 6 * i + k, *c = d->ceq + 6 * i + k;
            *c = -1;
            int present = k < d->ndof[i];
            int fixed = (m->fixed[i] >> k) & 1;
            if (k >= 3 && d->mixed[i] && m->beam_solid == BL_BEAMSOLID_FIX) fixed = 1;
            if (!present) {
                *e = -2;
                nign += fixed && d->ndof[i] > 0;
            } else if (fixed) {
                *e = -1;
                *c = nc++;
            } else {
                *e = neq++;
            }
        }
    }
    d->neq = neq;
    d->nc = nc;
    d->nignored = nign;
}

/* 9 internal equations per incompatible-mode hex when the model keeps them global
 * (model.h BL_INCOMPAT_GLOBAL), after the node equations, in element order. */
static int number_internal(bl_ctx *ctx, const bl_model *m, bl_dofmap *d)
{
    d->nel = m->nel;
    d->el_bub = bl_malloc(ctx, (size_t)(m->nel + 1) * sizeof(int));
    if (!d->el_bub) return BL_ENOMEM;
    for (int e = 0; e < m->nel; e++) {
        const bl_element *el = &m->el[e];
        int bub = m->incompatible_dofs == BL_INCOMPAT_GLOBAL && el->type == BL_EL_HEX8 &&
                  el->variant != BL_HEX_FULL;
        d->el_bub[e] = bub ? d->neq : -1;
        if (bub) {
            d->neq += 9;
            d->nbub++;
        }
    }
    return BL_OK;
}

int bl_dof_internal_element(const bl_dofmap *d, int j)
{
    if (j < d->nnode_eq || j >= d->neq || !d->el_bub) return -1;
    for (int e = 0; e < d->nel; e++) /* linear: used for messages only */
        if (d->el_bub[e] >= 0 && j >= d->el_bub[e] && j < d->el_bub[e] + 9) return e;
    return -1;
}

int bl_dof_number(bl_ctx *ctx, const bl_model *m, bl_dofmap **out)
{
    *out = NULL;
    bl_dofmap *d = bl_calloc(ctx, 1, sizeof *d);
    if (!d) return BL_ENOMEM;
    size_t nn = (size_t)(m->nnodes ? m->nnodes : 1);
    d->nnodes = m->nnodes;
    d->ndof = bl_malloc(ctx, nn);
    d->eq = bl_malloc(ctx, 6 * nn * sizeof(int));
    d->ceq = bl_malloc(ctx, 6 * nn * sizeof(int));
    if (!d->ndof || !d->eq || !d->ceq) goto nomem;
    bl_model_node_dofs(m, d->ndof);
    d->mixed = bl_calloc(ctx, nn, 1);
    if (!d->mixed) goto nomem;
    for (int e = 0; e < m->nel; e++)
        if (m->el[e].type == BL_EL_HEX8)
            for (int j = 0; j < 8; j++) d->mixed[m->el[e].n[j]] = 1;
    for (int i = 0; i < m->nnodes; i++) {
        d->mixed[i] = d->mixed[i] && d->ndof[i] == 6;
        d->nmixed += d->mixed[i];
    }
    number(m, d);
    d->nnode_eq = d->neq;
    if (number_internal(ctx, m, d)) goto nomem;
    d->eq_node = bl_malloc(ctx, (size_t)(d->neq + 1) * sizeof(int));
    d->eq_dof = bl_malloc(ctx, (size_t)(d->neq + 1));
    d->c_node = bl_malloc(ctx, (size_t)(d->nc + 1) * sizeof(int));
    d->c_dof = bl_malloc(ctx, (size_t)(d->nc + 1));
    d->c_val = bl_malloc(ctx, (size_t)(d->nc + 1) * sizeof(double));
    if (!d->eq_node || !d->eq_dof || !d->c_node || !d->c_dof || !d->c_val) goto nomem;
    for (int i = 0; i < m->nnodes; i++)
        for (int k = 0; k < 6; k++) {
            int e = d->eq[6 * i + k], c = d->ceq[6 * i + k];
            if (e >= 0) {
                d->eq_node[e] = i;
                d->eq_dof[e] = (unsigned char)k;
            } else if (c >= 0) {
                d->c_node[c] = i;
                d->c_dof[c] = (unsigned char)k;
                d->c_val[c] = ((m->fixed[i] >> k) & 1) ? m->fixval[6 * i + k] : 0.0;
            }
        }
    for (int j = d->nnode_eq; j < d->neq; j++) {
        d->eq_node[j] = -1;
        d->eq_dof[j] = BL_DOF_INTERNAL;
    }
    *out = d;
    return BL_OK;
nomem:
    bl_dof_free(ctx, &d);
    return BL_ENOMEM;
}

void bl_dof_expand(const bl_dofmap *d, const double *ufree, double *u6)
{
    for (int i = 0; i < d->nnodes; i++)
        for (int k = 0; k < 6; k++) {
            int e = d->eq[6 * i + k], c = d->ceq[6 * i + k];
            u6[6 * i + k] = e >= 0 ? (ufree ? ufree[e] : 0.0) : c >= 0 ? d->c_val[c] : 0.0;
        }
}

int bl_dof_count(bl_ctx *ctx, const bl_model *m)
{
    bl_dofmap *d = NULL;
    int st = bl_dof_number(ctx, m, &d);
    if (st < 0) return st;
    int n = d->neq;
    bl_dof_free(ctx, &d);
    return n;
}
