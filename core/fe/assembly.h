/*
 * assembly.h -- sparse assembly of the global stiffness K, mass M, Rayleigh damping C and
 * load vector f of a bl_model over its free DOFs (constraints eliminated, dof.h).
 *
 * Phases as in CHOLMOD: bl_assembly_new numbers the DOFs and builds the sparsity pattern
 * once (symbolic: node graph -> DOF columns); bl_assembly_build fills values (numeric) and
 * may be called again (e.g. after changing material properties or loads of the same model
 * topology).  K, M, C share one pattern: upper triangle, stype = 1, sorted, packed,
 * CHOLMOD_REAL double, int indices.  Damping (docs/theory/assembly.md):
 *   C = sum over elements (alpha_m M_e + beta_m K_e)  +  sum over springs c_s (.)
 * with alpha_m, beta_m the Rayleigh coefficients of the element's material.
 * Load: f = nodal loads + consistent gravity (M_e g for every element with mass, m g for
 * point masses) - K_fc u_c (prescribed non-zero displacements moved to the right-hand side).
 */
#ifndef BL_ASSEMBLY_H
#define BL_ASSEMBLY_H

#include <stdint.h>
#include <cholmod.h>

#include "dof.h"
#include "model.h"

enum { BL_ASM_K = 1, BL_ASM_M = 2, BL_ASM_C = 4, BL_ASM_F = 8, BL_ASM_ALL = 15 };

typedef struct bl_assembly {
    bl_ctx *ctx;
    const bl_model *model;   /* borrowed; must not change topology while in use */
    uint64_t revision;       /* model revision at the last build */
    bl_dofmap *dof;          /* owned */
    cholmod_common cc;       /* owned, started; other solvers may use it (modal.h) */
    cholmod_sparse *K, *M, *C;  /* neq x neq upper (stype 1), NULL until built */
    double *f;               /* neq: right-hand side (see above) */
    double *fc;              /* nc: external load (nodal + gravity) at constrained DOFs */
    int ncouple;             /* beam-solid rotation couplings (model.h BL_BEAMSOLID_CURL) */
    int *couple;             /* 2 per coupling: node, adjacent hex element */
    int64_t nnz;             /* entries of the upper pattern */
    int *colp, *rowi;        /* pattern (neq + 1, nnz), owned */
    double t_symbolic, t_numeric;  /* [s] */
} bl_assembly;

/* Number the DOFs and build the pattern.  *out owned by the caller (bl_assembly_free).
 * Errors: BL_EINVAL when the model has no free DOF or an element references bad data. */
int bl_assembly_new(bl_ctx *ctx, const bl_model *m, bl_assembly **out);
void bl_assembly_free(bl_assembly **a);

/* Numeric assembly of the parts in `what` (BL_ASM_K | _M | _C | _F).  Allocates the
 * matrices on first use.  F needs K when prescribed displacements are non-zero (computed
 * internally from the element matrices either way). Errors: moments on nodes without
 * rotational DOF, element failures (with the element id), BL_EINTR. */
int bl_assembly_build(bl_assembly *a, unsigned what);

/* Element DOF map: for element el, nd local DOFs (node DOF only: a hex whose internal DOF
 * are global, model.h BL_INCOMPAT_GLOBAL, is still reported with its 24 node DOF and the
 * condensed matrices below, which give the same nodal forces for a static solution;
 * beam 12, hex 24, spring 3 or 6, mass 3) and for each its code: >= 0 free equation, <= -1 constrained DOF number -(code+1).
 * node6[i] = 6*node + dof (index into per-node 6-vectors).  Arrays of 24. */
int bl_assembly_element_dofs(const bl_assembly *a, int el, int *code, int *node6);

/* Element matrices in the local DOF order of bl_assembly_element_dofs (nd x nd row-major,
 * any may be NULL): stiffness, mass, damping (Rayleigh of its material, or spring c). */
int bl_assembly_element_matrices(const bl_assembly *a, int el, double *K, double *M,
                                 double *C, int *nd);

/* The element as the global matrices receive it: bl_assembly_element_matrices, except that
 * a hex with global internal DOF (model.h BL_INCOMPAT_GLOBAL) gives its 33 x 33 uncondensed
 * matrices, the 9 internal DOF coded as their global equations (arrays of 33; 1089 values).
 * Used by bl_assembly_build and by the distributed assembly (modal_slepc.c). */
int bl_assembly_element_full(const bl_assembly *a, int el, int *code, int *node6, double *K,
                             double *M, double *C, int *nd);

/* Stiffness of beam-solid coupling k (0 <= k < ncouple): the penalty
 * 1/2 kappa |theta - 1/2 curl u|^2, kappa = E V of the hex, curl at the hex centre;
 * 27 local DOF (rx ry rz of the node, then ux uy uz of the 8 hex nodes) with codes as in
 * bl_assembly_element_dofs.  K is 27x27 row-major. */
int bl_assembly_coupling_matrix(const bl_assembly *a, int k, int *code, int *node6, double *K);

/* Route CHOLMOD's allocations through the context's failure injection (cholmod_hooks.c;
 * forwards to malloc/free unless a test armed a context).  Idempotent; bl_assembly_new
 * calls it before cholmod_start. */
void bl_cholmod_hooks(void);
/* cholmod_solve(sys, L, B) without the library's crash when its workspace allocation fails
 * (cholmod_hooks.c): NULL with cc->status set on failure. */
cholmod_dense *bl_cholmod_solve(int sys, cholmod_factor *L, cholmod_dense *B,
                                cholmod_common *cc);
/* cc->status in words for a message ("out of memory", "not positive definite", ...). */
const char *bl_cholmod_why(const cholmod_common *cc);

/* Numerical faults (assembly_check.c), used by bl_assembly_build: 1 if the n entries of E
 * sum to a finite value; the BL_EINVAL message for element el whose `what` ("stiffness",
 * "mass", "damping") matrix is not finite, naming the element, its part and the non-finite
 * material/section/spring/mass value or node coordinate; non-finite nodal loads, gravity or
 * prescribed values (BL_EINVAL naming the node and DOF). */
int bl_assembly_finite(const double *E, int n);
int bl_assembly_nonfinite_element(const bl_assembly *a, int el, const char *what);
int bl_assembly_check_loads(const bl_assembly *a);

/* y = A x for a symmetric upper-stored matrix of this assembly (x, y of length neq). */
void bl_assembly_symv(const cholmod_sparse *A, const double *x, double *y);

#endif
