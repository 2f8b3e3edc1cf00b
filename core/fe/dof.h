/*
 * dof.h -- DOF numbering.  A node touched by a beam carries 6 DOF (ux uy uz rx ry rz),
 * a node touched only by solids, springs or masses 3 (ux uy uz), an untouched node none.
 * Constrained DOFs are eliminated: free DOFs get equation numbers 0..neq-1 in node order
 * (node-major, so a node's DOFs are contiguous); constrained DOFs get separate numbers
 * 0..nc-1 for the reactions.  The fill-reducing ordering is left to CHOLMOD.
 * With m->beam_solid == BL_BEAMSOLID_FIX the rotations of nodes shared by beams and hexes
 * are constrained to 0 here (the seed's choice); the default coupling is in assembly.c.
 * With m->incompatible_dofs == BL_INCOMPAT_GLOBAL every incompatible-mode hex gets 9
 * internal equations (its bubble amplitudes, mode-major as bl_hex8_matrices_uncondensed)
 * numbered after all node equations, element by element: equations nnode_eq..neq-1 belong
 * to no node (eq_node -1, eq_dof BL_DOF_INTERNAL).  Per-node fields ignore them.
 */
#ifndef BL_DOF_H
#define BL_DOF_H

#include "model.h"

typedef struct bl_dofmap {
    int nnodes;
    unsigned char *ndof;   /* per node: 0, 3 or 6 */
    int *eq;               /* 6 per node: equation >= 0 (free), -1 constrained, -2 absent */
    int *ceq;              /* 6 per node: constrained index >= 0, else -1 */
    int neq, nc;           /* number of free and of constrained DOFs */
    int *eq_node;          /* neq: node of each equation */
    unsigned char *eq_dof; /* neq: DOF (0..5) of each equation */
    int *c_node;           /* nc: node of each constrained DOF */
    unsigned char *c_dof;  /* nc: its DOF */
    double *c_val;         /* nc: prescribed value [m or rad] */
    int nignored;          /* constraints on DOFs a node does not carry (ignored) */
    unsigned char *mixed;  /* per node: 1 if touched by a beam and a hex */
    int nmixed;            /* number of such nodes */
    int nnode_eq;          /* equations 0..nnode_eq-1 belong to nodes (== neq unless bubbles) */
    int nel;               /* elements of the model when numbered */
    int *el_bub;           /* per element: first of its 9 internal equations, or -1 */
    int nbub;              /* elements with internal equations */
} bl_dofmap;

/* eq_dof of an internal (incompatible-mode) equation; eq_node is -1 for it. */
#define BL_DOF_INTERNAL 255

/* Element owning internal equation j (j >= d->nnode_eq), -1 if none. */
int bl_dof_internal_element(const bl_dofmap *d, int j);

/* Number the DOFs of m.  *out is owned by the caller (bl_dof_free). */
int bl_dof_number(bl_ctx *ctx, const bl_model *m, bl_dofmap **out);
void bl_dof_free(bl_ctx *ctx, bl_dofmap **d);
/* Number of free DOFs (equations) the solvers will see for m, i.e. bl_dof_number's neq
 * (beam/solid rotations fixed by beam_solid, incompatible-mode internals included), or a
 * status < 0 (message in ctx). */
int bl_dof_count(bl_ctx *ctx, const bl_model *m);

/* Global free-DOF vector (neq) -> per-node 6-vector field (6*nnodes) including the
 * prescribed values at constrained DOFs; absent DOFs are 0. */
void bl_dof_expand(const bl_dofmap *d, const double *ufree, double *u6);

#endif
