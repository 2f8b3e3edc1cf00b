/*
 * modes_rows.h -- the one FE-side adapter from a modal basis to the dynamics ("nodal
 * elimination", SPEC.md §2.2): the rows of Phi at chosen model nodes with all their DOF,
 * omega, zeta and the node positions, extracted in one pass into a plain struct that owns
 * its arrays.  The dynamics layers (mbs, contact, sim) read this struct and never see the
 * FE model, the DOF map or the full basis (DESIGN.md: "the dynamics code sees Phi rows,
 * omega, zeta -- never K or M").
 *
 * Layout: row-major, 6 rows per selected node (ux uy uz rx ry rz, in that order), one column
 * per mode: phi[(6*i + d) * ncols + k].  A solid-only node (3 DOF) has zero rotation rows; a
 * constrained DOF, a DOF the node does not carry, or a row missing from a restricted basis
 * gives a zero row.  Columns: the first nmodes are eigenmodes (ascending omega), the trailing
 * nenrich are static-correction (enrichment) vectors, M-orthonormal and K-orthogonal to the
 * modes (modes.h), so the modal equations stay uncoupled for every column.
 */
#ifndef BL_MODES_ROWS_H
#define BL_MODES_ROWS_H

#include "ctx.h"
#include "dof.h"
#include "model.h"
#include "modes.h"

typedef struct bl_modes_rows {
    int nnodes;            /* selected nodes (duplicates allowed, order kept) */
    int ncols;             /* columns taken */
    int nmodes, nenrich;   /* of the ncols: eigenmodes, then static corrections */
    int *node;             /* [nnodes] model node index (0-based) */
    unsigned char *ndof;   /* [nnodes] DOF the node carries: 6 (beam), 3 (solid), 0 */
    double *x;             /* [3*nnodes] undeformed coordinates [m] */
    double *phi;           /* [6*nnodes*ncols] row-major, see above */
    double *omega;         /* [ncols] circular frequency sqrt(max(lambda, 0)) [rad/s] */
    double *zeta;          /* [ncols] modal damping ratio [-] */
    double *mass;          /* [nnodes] lumped mass at each node [kg] (each element's mass
                              shared equally by its nodes, point masses at theirs), for the mass
                              points of an FFR body; NULL from bl_modes_rows_extract */
} bl_modes_rows;

/* Extract the rows of `modes` for the model nodes nodes[0..nn-1] (0-based), their coordinates
 * from xyz (3 per model node, bl_model.x) and the DOF numbering dm (the rows of modes are the
 * equations of dm, or mapped to them by modes->rows for a restricted basis).  ncols <= 0 takes
 * every column (eigenmodes and static corrections), otherwise the first ncols.  One pass over
 * the rows of the basis plus one gather per column: O(ndof + 6 nn ncols).  *out owned by the
 * caller (bl_modes_rows_free).  Errors (BL_EINVAL): a node out of range, a basis whose rows do
 * not match dm, ncols larger than the basis, an empty basis. */
int bl_modes_rows_extract(bl_ctx *ctx, const bl_modes *modes, const bl_dofmap *dm,
                          const double *xyz, const int *nodes, int nn, int ncols,
                          bl_modes_rows **out);

/* The same from the model itself: numbers its DOF (bl_dof_number) and first checks that the
 * basis was computed for this model (modes->fingerprint against bl_modal_fingerprint, when the
 * basis carries one): BL_ESTATE "modes of another model (fingerprint A, this model B)".  Also
 * fills `mass` (one pass over the elements). */
int bl_modes_rows_from_model(bl_ctx *ctx, const bl_modes *modes, const bl_model *model,
                             const int *nodes, int nn, int ncols, bl_modes_rows **out);

/* Free (NULL allowed) and set *r to NULL. */
void bl_modes_rows_free(bl_ctx *ctx, bl_modes_rows **r);

#endif
