/*
 * select.c -- node and element selections (select.h).  All selections are linear scans
 * (O(n) per query, fine for 10^6 nodes); set algebra merges sorted arrays in O(na + nb).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "select.h"

static int alloc_out(bl_ctx *c, int cap, int **out)
{
    *out = bl_malloc(c, (size_t)(cap > 0 ? cap : 1) * sizeof(int));
    return *out ? BL_OK : BL_ENOMEM;
}

int bl_select_box(const bl_model *m, const double lo[3], const double hi[3], double tol,
                  int **out, int *n)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(lo[k]) || !isfinite(hi[k]) || lo[k] > hi[k])
            return bl_ctx_error(m->ctx, BL_EINVAL, "select box: bad bounds on axis %d "
                                "(%g > %g or not finite)", k + 1, lo[k], hi[k]);
    if (alloc_out(m->ctx, m->nnodes, out)) return BL_ENOMEM;
    int c = 0;
    for (int i = 0; i < m->nnodes; i++) {
        const double *x = m->x + 3 * i;
        int in = 1;
        for (int k = 0; k < 3 && in; k++) in = x[k] >= lo[k] - tol && x[k] <= hi[k] + tol;
        if (in) (*out)[c++] = i;
    }
    *n = c;
    return BL_OK;
}

int bl_select_plane(const bl_model *m, const double p[3], const double nrm[3], double tol,
                    int **out, int *n)
{
    double L = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (!(L > 0) || !isfinite(L))
        return bl_ctx_error(m->ctx, BL_EINVAL, "select plane: normal must be a non-zero vector");
    if (!(tol >= 0)) return bl_ctx_error(m->ctx, BL_EINVAL, "select plane: tol must be >= 0");
    if (alloc_out(m->ctx, m->nnodes, out)) return BL_ENOMEM;
    int c = 0;
    for (int i = 0; i < m->nnodes; i++) {
        const double *x = m->x + 3 * i;
        double d = ((x[0] - p[0]) * nrm[0] + (x[1] - p[1]) * nrm[1] + (x[2] - p[2]) * nrm[2]) / L;
        if (fabs(d) <= tol) (*out)[c++] = i;
    }
    *n = c;
    return BL_OK;
}

int bl_select_near(const bl_model *m, const double x[3], const int *among, int namong,
                   double *dist)
{
    int best = -1, cnt = among ? namong : m->nnodes;
    double bd = INFINITY;
    for (int k = 0; k < cnt; k++) {
        int i = among ? among[k] : k;
        const double *y = m->x + 3 * i;
        double d = (y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) +
                   (y[2] - x[2]) * (y[2] - x[2]);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    if (dist) *dist = best >= 0 ? sqrt(bd) : INFINITY;
    return best;
}

int bl_select_elements(const bl_model *m, int part, int type, int **out, int *n)
{
    if (alloc_out(m->ctx, m->nel, out)) return BL_ENOMEM;
    int c = 0;
    for (int i = 0; i < m->nel; i++)
        if ((part < 0 || m->el[i].part == part) && (type < 0 || m->el[i].type == type))
            (*out)[c++] = i;
    *n = c;
    return BL_OK;
}

int bl_select_nodes_of(const bl_model *m, const int *el, int ne, int **out, int *n)
{
    unsigned char *mark = bl_calloc(m->ctx, (size_t)(m->nnodes ? m->nnodes : 1), 1);
    if (!mark) return BL_ENOMEM;
    for (int k = 0; k < ne; k++) {
        const bl_element *e = &m->el[el[k]];
        for (int j = 0; j < e->nn; j++) mark[e->n[j]] = 1;
    }
    int c = 0;
    for (int i = 0; i < m->nnodes; i++) c += mark[i];
    if (alloc_out(m->ctx, c, out)) {
        bl_free(m->ctx, mark);
        return BL_ENOMEM;
    }
    c = 0;
    for (int i = 0; i < m->nnodes; i++)
        if (mark[i]) (*out)[c++] = i;
    *n = c;
    bl_free(m->ctx, mark);
    return BL_OK;
}

int bl_select_elements_within(const bl_model *m, const int *nodes, int nn, int **out, int *n)
{
    unsigned char *mark = bl_calloc(m->ctx, (size_t)(m->nnodes ? m->nnodes : 1), 1);
    if (!mark) return BL_ENOMEM;
    for (int k = 0; k < nn; k++) mark[nodes[k]] = 1;
    if (alloc_out(m->ctx, m->nel, out)) {
        bl_free(m->ctx, mark);
        return BL_ENOMEM;
    }
    int c = 0;
    for (int i = 0; i < m->nel; i++) {
        int all = 1;
        for (int j = 0; j < m->el[i].nn && all; j++) all = mark[m->el[i].n[j]];
        if (all) (*out)[c++] = i;
    }
    *n = c;
    bl_free(m->ctx, mark);
    return BL_OK;
}

int bl_select_combine(bl_ctx *ctx, const int *a, int na, const int *b, int nb, int op,
                      int **out, int *n)
{
    if (op < BL_SEL_UNION || op > BL_SEL_DIFFERENCE)
        return bl_ctx_error(ctx, BL_EINVAL, "selection: unknown set operation %d", op);
    if (alloc_out(ctx, na + nb, out)) return BL_ENOMEM;
    int i = 0, j = 0, c = 0;
    int *o = *out;
    while (i < na || j < nb) {
        if (j >= nb || (i < na && a[i] < b[j])) {
            if (op != BL_SEL_INTERSECTION) o[c++] = a[i];
            i++;
        } else if (i >= na || b[j] < a[i]) {
            if (op == BL_SEL_UNION) o[c++] = b[j];
            j++;
        } else {
            if (op != BL_SEL_DIFFERENCE) o[c++] = a[i];
            i++;
            j++;
        }
    }
    *n = c;
    return BL_OK;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

int bl_select_sort_unique(int *a, int n)
{
    qsort(a, (size_t)n, sizeof(int), cmp_int);
    int u = 0;
    for (int i = 0; i < n; i++)
        if (u == 0 || a[u - 1] != a[i]) a[u++] = a[i];
    return u;
}
