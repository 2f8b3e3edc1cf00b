/*
 * mesher.h -- structured meshing on a bl_model: hexahedral blocks from 8 corner points
 * with graded cell counts, beams along polylines, springs and point masses, and the
 * automatic merging of coincident nodes (spatial hash, O(1) expected per node).
 *
 * Every node the mesher creates goes through bl_mesh_node(), which returns an existing
 * node within m->merge_tol (of any origin: mesher, import, bl_model_add_node) instead of
 * adding a duplicate, so a block built against another one shares its face nodes.
 */
#ifndef BL_MESHER_H
#define BL_MESHER_H

#include "model.h"

typedef struct bl_nodehash bl_nodehash;

/* Free the model's spatial hash (called by bl_model_free). */
void bl_nodehash_free(bl_ctx *ctx, bl_nodehash **h);

/* Index of a node within tol [m] of x, or -1 (ENOMEM also gives -1 with a message). */
int bl_mesh_find_node(bl_model *m, const double x[3], double tol);
/* Index of the node within m->merge_tol of x; adds a new node if there is none
 * (always, when m->merge_tol < 0: merging disabled, e.g. for a rail on coincident
 * sleeper nodes joined by springs).  Returns the index or a negative status. */
int bl_mesh_node(bl_model *m, const double x[3]);

/* A hexahedral block.  corner: the 8 corners in C3D8 order (1-2-3-4 the bottom face
 * counter-clockwise seen from the top, 5-8 above them); faces may be sloped or warped
 * (trilinear map).  n[0] cells along 1->2, n[1] along 1->4, n[2] along 1->5.  ratio[d]:
 * size of the last cell over the first along d (geometric grading; 0 or 1 = uniform). */
typedef struct bl_block_opts {
    double corner[8][3];
    int n[3];
    double ratio[3];
    int mat, part;
    int variant;          /* BL_HEX_FULL / BL_HEX_INCOMPATIBLE, or -1 = the part's default */
} bl_block_opts;

/* Mesh a block.  On success the new elements are [*first_el, m->nel) and, if nodes is not
 * NULL, *nodes receives the block's node indices (sorted, bl_malloc'd, caller frees with
 * bl_free) and *nn their count.  Errors name the bad field (n, ratio) or the inverted hex. */
int bl_mesh_block(bl_model *m, const bl_block_opts *o, int *first_el, int **nodes, int *nn);

/* Beam elements along the polyline pts[npts][3], each segment divided into nseg equal
 * elements; mat/sec/part indices.  Outputs as for bl_mesh_block (nodes in path order). */
int bl_mesh_beam(bl_model *m, const double *pts, int npts, int nseg, int mat, int sec,
                 int part, int *first_el, int **nodes, int *nn);

/* A spring-damper between nodes a and b (b < 0: to ground), direction BL_DIR_*, stiffness
 * k [N/m], damping c [N s/m].  Returns the element index or a negative status. */
int bl_mesh_spring(bl_model *m, int a, int b, int dir, double k, double c, int part);
/* A point mass [kg] at node a.  Returns the element index or a negative status. */
int bl_mesh_mass(bl_model *m, int a, double mass, int part);

/* Merge all nodes within tol [m] of an earlier node (e.g. duplicate interface nodes of an
 * imported mesh): elements and node sets are renumbered, constraints OR-ed (values of the
 * first node that fixed a DOF), loads summed, the first node's id kept.  Fails without
 * changing the model if an element would lose a node (tol too large).  *nmerged (may be
 * NULL) gets the number of nodes removed. */
int bl_mesh_merge_nodes(bl_model *m, double tol, int *nmerged);

/* Grading: fill t[0..n] with 0 = t0 < t1 < ... < tn = 1, cell sizes in geometric
 * progression with (last cell)/(first cell) = ratio (ratio <= 0 treated as 1). */
void bl_mesh_grading(int n, double ratio, double *t);

#endif
