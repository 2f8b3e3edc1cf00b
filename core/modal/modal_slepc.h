/*
 * modal_slepc.h -- the distributed modal backend (docs/mpi.md, docs/theory/modal.md §8):
 * K and M assembled straight into distributed PETSc matrices (each rank computes the
 * elements whose lowest free equation it owns), SLEPc's Krylov-Schur with shift-and-invert
 * on a MUMPS parallel LDL^T factorization of K - sigma M, the completeness check by the
 * inertia of a second MUMPS LDL^T of K - s M, and the result gathered on every rank into the
 * same bl_modes the serial solver returns (so .modes files, coupled runs and recovery do not
 * change).  Collective over MPI_COMM_WORLD: every rank calls with the same model and options.
 * Available when ballast is built with PETSc/SLEPc (bl_par_available); otherwise BL_EUNSUP.
 */
#ifndef BL_MODAL_SLEPC_H
#define BL_MODAL_SLEPC_H

#include "assembly.h"
#include "modal.h"

/* Lowest o->count eigenpairs of the assembly's model (symbolic phase of a: DOF numbering
 * and pattern; its numeric K, M are not used).  Options used: count (> 0; a cluster of equal
 * eigenvalues at the end is returned whole), shift_set/shift (sigma, 0 by default: K
 * positive definite), tol (SLEPc's relative residual, default 1e-13 -> 1e-12 here), ncv,
 * sturm, fingerprint, progress_out.  Refused (BL_EUNSUP, named): range solves (count 0),
 * enrichment, truncation patterns.  On success *out (owned by the caller) holds the modes on
 * every rank with their residuals, M-orthogonality and Sturm count; stats (may be NULL)
 * holds the phase times (t_factor = symbolic + numeric factorization, t_solve = the
 * Krylov-Schur iteration, t_sturm), nsolve_cols (applications of the inverse), nsturm, nnz_L
 * (MUMPS's factor entries) and threads = the number of ranks.  Errors: BL_ESINGULAR (the
 * factorization of K - sigma M failed: unconstrained model?), BL_WNOCONV (fewer than count
 * converged), BL_ESTATE (Sturm: modes missed; PETSc failure, with PETSc's message), BL_EINTR
 * (Ctrl-C on any rank). */
int bl_modal_slepc_solve(bl_ctx *ctx, const bl_assembly *a, const bl_modal_opts *o,
                         bl_modes **out, bl_modal_stats *stats);

/* Completeness of m (whose rows are a's equations): the number of eigenvalues below
 * s = lambda_last + (next - lambda_last) / 2 (or 1e-3 relative above the last when next is
 * not above it) from the inertia of a MUMPS LDL^T of the distributed K - s M, compared with
 * m->nmodes as bl_modal_check_complete does (same messages; sturm_count/shift stored).
 * Collective. */
int bl_modal_slepc_check(bl_ctx *ctx, const bl_assembly *a, bl_modes *m, double next);

#endif
