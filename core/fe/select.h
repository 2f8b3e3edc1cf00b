/*
 * select.h -- selections of nodes and elements: by box, by plane (with a tolerance), the
 * nearest node to a point, by part, and the set algebra (union, intersection, difference)
 * on sorted index arrays.  Results are sorted, unique, 0-based indices in a bl_malloc'd
 * array that the caller frees with bl_free(m->ctx, ...) (non-NULL even when empty).
 * Named sets are stored with bl_model_set_put (model.h).
 */
#ifndef BL_SELECT_H
#define BL_SELECT_H

#include "model.h"

enum { BL_SEL_UNION = 0, BL_SEL_INTERSECTION = 1, BL_SEL_DIFFERENCE = 2 };

/* Nodes with lo[k] - tol <= x[k] <= hi[k] + tol for k = 0..2. */
int bl_select_box(const bl_model *m, const double lo[3], const double hi[3], double tol,
                  int **out, int *n);
/* Nodes within tol [m] of the plane through p with normal nrm (any length > 0). */
int bl_select_plane(const bl_model *m, const double p[3], const double nrm[3], double tol,
                    int **out, int *n);
/* Index of the node nearest to x among `among` (NULL: all nodes); -1 if none.  If dist is
 * not NULL it receives the distance [m]. */
int bl_select_near(const bl_model *m, const double x[3], const int *among, int namong,
                   double *dist);
/* Elements of a part (part >= 0), or of a type (type >= 0), both filters optional (-1). */
int bl_select_elements(const bl_model *m, int part, int type, int **out, int *n);
/* Nodes of the elements el[ne]. */
int bl_select_nodes_of(const bl_model *m, const int *el, int ne, int **out, int *n);
/* Elements whose nodes all lie in the sorted node set nodes[nn]. */
int bl_select_elements_within(const bl_model *m, const int *nodes, int nn, int **out, int *n);
/* Set algebra on sorted unique arrays: op = BL_SEL_UNION / _INTERSECTION / _DIFFERENCE. */
int bl_select_combine(bl_ctx *ctx, const int *a, int na, const int *b, int nb, int op,
                      int **out, int *n);
/* Sort and unique an array in place; returns the new length. */
int bl_select_sort_unique(int *a, int n);

#endif
