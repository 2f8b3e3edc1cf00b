/*
 * modal.h -- sparse generalized symmetric eigensolver K phi = lambda M phi (lambda = omega^2)
 * for the lowest modes of an FE model, with its completeness (Sturm) check, modal damping
 * projection and static-correction enrichment.
 *
 * Method (docs/theory/modal.md): spectral transformation (Ericsson & Ruhe 1980) with a
 * CHOLMOD supernodal Cholesky factorization of K - sigma M (sigma below the lowest eigenvalue,
 * 0 by default), block Lanczos in the M-inner product with full re-orthogonalization (two
 * passes of block classical Gram-Schmidt, dgemm) and thick restart (Krylov-Schur form,
 * Stewart 2001; Wu & Simon 2000), locking of converged Ritz pairs, block solves with many
 * right-hand sides per cholmod_solve2, projected problems by LAPACKE_dsyevr.  Small problems
 * (ndof <= BL_MODAL_DENSE_MAX) are solved densely with the same shift (LAPACK dpotrf +
 * dsyevr).  Completeness: the inertia of an LDL^T factorization of K - s M (sturm.c).
 *
 * K and M are CHOLMOD symmetric sparse matrices (stype != 0, real double, same size, same
 * DOF numbering), borrowed.  cc is the caller's started cholmod_common; its settings
 * (supernodal, final_ll) are restored on return.
 */
#ifndef BL_MODAL_H
#define BL_MODAL_H

#include <stdio.h>
#include <cholmod.h>

#include "ctx.h"
#include "model.h"
#include "modes.h"

#define BL_MODAL_DENSE_MAX 1200

typedef struct bl_modal_opts {
    int count;            /* lowest eigenpairs wanted (> 0); 0 = all in [fmin, fmax] */
    double fmin, fmax;    /* frequency range [Hz] used when count == 0 (fmax > fmin >= 0) */
    int shift_set;        /* 1: use `shift`, else sigma = 0 (K must be positive definite) */
    double shift;         /* sigma [rad^2/s^2]; negative for free (unconstrained) models */
    int block;            /* Lanczos block size, 0 = auto (4..16 from count) */
    int ncv;              /* max basis columns, 0 = auto (about 2 count + 4 blocks) */
    int maxrestart;       /* max thick restarts, 0 = auto (200) */
    double tol;           /* Ritz residual ||Op x - theta x||_M <= tol theta_1, default 1e-13 */
    double resid_tol;     /* true relative residual every returned pair must meet (default
                             1e-9): the purification trigger, or the locking test (purify 0) */
    int purify;           /* 1 (default): locking only needs resid <= 1e-6; the locked pairs'
                             true residuals and M-orthogonality are then measured, and one Op
                             application + Rayleigh-Ritz (bl_modal_purify) follows only when
                             they miss resid_tol or 1e-12; 2: always purify; 0: never (locking
                             needs resid <= resid_tol) */
    int sturm;            /* 1 (default): Sturm completeness check (an error if it fails) */
    int sturm_beside;     /* count solves: its LDL^T in a helper thread beside the last
                             Lanczos cycles (shift placed from the Ritz values) -- 0 (default)
                             when OpenBLAS has >= 2 threads, 1 always, -1 never */
    int band;             /* count = 0 with fmin > 0: the shift inside [fmin, fmax] (MUMPS
                             LDL^T, modal.c modal_band) -- 0 (default) when fmin >= fmax /
                             sqrt 2, 1 always, -1 never (shift below the spectrum) */
    const int *enrich;    /* DOF indices of unit static-correction loads (NULL = none) */
    int nenrich;
    uint64_t fingerprint; /* stored in the result (the caller's model hash) */
    FILE *progress_out;   /* NULL = stderr */
    /* modal-truncation check (modal_truncation.h) with the solve's own factorization, run
     * when trunc_nf > 0 and sigma = 0: trunc_F holds trunc_nf load patterns (ndof x nf,
     * column-major), trunc_out receives 3 values per pattern (ratio, static, modal
     * compliance); with sigma != 0 trunc_out is set to NAN. */
    const double *trunc_F;
    int trunc_nf;
    double *trunc_out;
} bl_modal_opts;

/* Timings and counts of the latest solve (also mirrored in ctx stats "modal.*"). */
typedef struct bl_modal_stats {
    double t_factor, t_solve, t_orth, t_rr, t_sturm, t_resid, t_total;  /* [s] */
    double t_mmul;        /* sparse products with M and K inside the iteration [s] */
    int nsolve_cols;      /* right-hand sides solved */
    int nmmul_cols;       /* columns multiplied by M or K (sparse products) */
    int threads;          /* OpenBLAS threads (factorization, solves, dense products) */
    int nsturm;           /* inertia factorizations (LDL^T of K - s M) made */
    double t_sturm_beside; /* [s] of Sturm factorization run in a thread beside the
                              iteration (t_sturm is the time the solve waited for it) */
    int block;            /* Lanczos block size (0: dense path) */
    int nrestart;         /* thick restarts */
    int purified;         /* 1 if the purification step ran */
    int band;             /* 1: a band solve, the shift inside [fmin, fmax] */
    int nreorth;          /* blocks that needed a second Gram-Schmidt pass */
    double nnz_L;         /* nonzeros of the Cholesky factor */
    double sturm_min_pivot; /* min |d_j| / max |d_j| of the Sturm LDL^T */
} bl_modal_stats;

/* Defaults: count 10, no range, sigma 0, auto block/ncv/maxrestart, tol 1e-13, resid_tol 1e-9, sturm on. */
void bl_modal_opts_default(bl_modal_opts *o);

/* Solve.  On success *out (owned by the caller) holds nmodes = count eigenpairs (more if
 * the count-th eigenvalue belongs to a cluster of equal eigenvalues, which is returned whole),
 * plus nenrich enrichment columns, with residuals, orth_err and the Sturm count filled.
 * stats may be NULL.  Errors: BL_EINVAL (bad sizes/options, named), BL_ESINGULAR (K - sigma M
 * not positive definite: "unconstrained model ... pass a negative shift"), BL_EINTR (Ctrl-C,
 * everything freed), BL_WNOCONV is returned as an error (*out NULL) when the iteration did
 * not converge, BL_ESTATE when the Sturm check finds missed eigenvalues. */
int bl_modal_solve(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                   const bl_modal_opts *o, bl_modes **out, bl_modal_stats *stats);

/* Inertia: *count = number of eigenvalues of K phi = lambda M phi below s, i.e. the number of
 * negative pivots of an LDL^T factorization of K - s M (Sylvester's law of inertia; CHOLMOD
 * simplicial LDL^T with a fill-reducing ordering, see sturm.c for why no pivoting is needed
 * away from eigenvalues).  min_pivot (may be NULL) gets min|d_j|/max|d_j|.  BL_ESINGULAR if
 * s is (numerically) an eigenvalue. */
int bl_sturm_count(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                   double s, int *count, double *min_pivot);

/* The same with a chosen factorization: BL_STURM_AUTO (MUMPS if built with it, else
 * CHOLMOD), BL_STURM_CHOLMOD (simplicial LDL^T, no pivoting; min_pivot reported),
 * BL_STURM_MUMPS (multifrontal LDL^T with 2x2 pivoting; min_pivot NAN; BL_EUNSUP when not
 * built in).  bl_sturm_have_mumps() tells whether MUMPS is available. */
enum { BL_STURM_AUTO = 0, BL_STURM_CHOLMOD = 1, BL_STURM_MUMPS = 2 };
int bl_sturm_count_ex(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                      double s, int method, int *count, double *min_pivot);
int bl_sturm_have_mumps(void);

/* Completeness check of a modes object against K, M: count eigenvalues below
 * s = lambda_last + half the gap to the next known Ritz value (or 1e-3 relative if none is
 * given: next <= lambda_last) and compare with m->nmodes.  Stores sturm_count/sturm_shift in
 * m.  Returns BL_OK, or BL_ESTATE with "Sturm check: N eigenvalues below s=..., modes holds M:
 * mode(s) missed". */
int bl_modal_check_complete(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                            cholmod_sparse *M, bl_modes *m, double next);

/* True relative residuals ||K phi - lambda M phi|| / ||(K - sigma M) phi|| (sigma =
 * m->shift; = ||K phi|| for the default sigma = 0, and still meaningful for rigid-body
 * modes, where K phi ~ 0, when sigma < 0) of every column and the
 * orthogonality error max|Phi^T M Phi - I|, stored into m. */
int bl_modal_residuals(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                       bl_modes *m);

/* Full modal damping Cm = Phi^T C Phi (C symmetric sparse, e.g. the assembled non-
 * proportional damping), stored in m->cfull (bl_modes_damping_full). */
int bl_modal_damping_project(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *C, bl_modes *m);

/* Static-correction enrichment of an existing eigen-basis: for unit loads on the DOFs
 * dofs[0..n), u_j = (K - sigma M)^{-1} e_j, M-orthogonalized against the modes and among
 * themselves (two CGS passes, rank-revealing: vectors dependent to 1e-10 are dropped), then
 * Rayleigh-Ritz on them (their K-coupling to exact modes vanishes).  Replaces *m by a new
 * object with the enrichment columns appended (old enrichment discarded).  sigma as in the
 * solve (0 needs K positive definite). */
int bl_modal_enrich(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                    double sigma, const int *dofs, int n, bl_modes **m);

/* 64-bit FNV-1a fingerprint of everything in the model that changes K or M or the DOF
 * numbering (node coordinates, constraints, elements, materials, sections), stored in the
 * modes so a modes file for a changed model is refused (bl_modes_load). */
uint64_t bl_modal_fingerprint(const bl_model *m);

#endif
