/*
 * static.h -- linear static analysis K u = f with CHOLMOD (supernodal LL'), reactions at
 * the constrained DOFs, and the under-constraint diagnosis run before any solve:
 *   - zero rows: free DOFs that no element stiffens (a node held only by masses, a
 *     solid-only DOF ...), reported by node and DOF;
 *   - rigid-body modes: when the Cholesky factorization fails (or is numerically singular)
 *     the near-null space of K is found by subspace iteration with the supernodal factor of
 *     K + sigma I (sigma = 1e-10 max K_jj, block 8 doubled while full): the Ritz values
 *     below 1e-12 max K_jj are counted (exact by Cauchy interlacing once the block holds
 *     the null space), and the DOF with the largest amplitude in those Ritz vectors names
 *     the node: "6 rigid-body modes; free DOFs near node 123 at (x, y, z) (uz)".
 *     Cost: about two factorizations plus 6 block solves.
 * Never returns NaN: a non-finite result is an error.
 */
#ifndef BL_STATIC_H
#define BL_STATIC_H

#include "assembly.h"

typedef struct bl_static_result {
    int nnodes;
    double *u;        /* 6*nnodes displacements/rotations [m, rad] (absent DOF 0) */
    double *r;        /* 6*nnodes reactions at constrained DOF [N, N m] (0 elsewhere) */
    int neq;          /* free DOF */
    double residual;  /* ||K u - f|| / ||f|| */
    double t_assemble, t_factor, t_solve;  /* [s] */
} bl_static_result;

/* Diagnose under-constraint of an assembled K (BL_ASM_K built).  On success, if L is not
 * NULL, *L receives the supernodal Cholesky factor of K (owned by the caller, free with
 * cholmod_free_factor(L, &a->cc)).  Errors: BL_ESINGULAR with the message above; *nrigid
 * (may be NULL) gets the rigid-body mode count (0 when none). */
int bl_static_check(bl_assembly *a, cholmod_factor **L, int *nrigid);

/* Count eigenvalues of K below sigma (negative pivots of a simplicial LDL' of K - sigma I,
 * Sylvester's law of inertia; slow for large 3D models, kept as a cross-check); *col
 * (may be NULL) receives the original column index of the first negative pivot, or -1. */
int bl_static_count_below(bl_assembly *a, double sigma, int *count, int *col);

/* Reactions r6 (6*nnodes) = K_c. u - f_c at the constrained DOF, from the element
 * matrices and the full displacement field u6 (needs BL_ASM_F built for f_c). */
int bl_static_reactions(bl_assembly *a, const double *u6, double *r6);

/* Assemble, check, factor and solve the model.  *out owned by the caller
 * (bl_static_result_free). */
int bl_static_solve(bl_ctx *ctx, const bl_model *m, bl_static_result **out);
void bl_static_result_free(bl_ctx *ctx, bl_static_result **r);

#endif
