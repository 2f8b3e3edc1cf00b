/*
 * modal_internal.h -- shared machinery of the modal solver (modal.c, modal_work.c,
 * modal_post.c, sturm.c): the factorization of K - sigma M, operator applications on dense
 * blocks, small dense eigen-problems, the dense path for small models and enrichment.
 * Not a public API: only the modal module includes it.
 */
#ifndef BL_MODAL_INTERNAL_H
#define BL_MODAL_INTERNAL_H

#include <stdint.h>
#include <stdio.h>
#include <cholmod.h>

#include "modal.h"

typedef struct bl_modal_work {
    bl_ctx *ctx;
    cholmod_common *cc;      /* borrowed */
    cholmod_sparse *K, *M;   /* borrowed (M: or Mp) */
    cholmod_sparse *Mp;      /* owned: M without its explicit zeros, or NULL (set_mass) */
    cholmod_factor *L;       /* owned: supernodal LL^T of K - sigma M */
    struct bl_ldl *F;        /* owned: or (band solve) MUMPS LDL^T of K - sigma M */
    int n;
    double sigma;
    double *Z;               /* n x zcols scratch (M X, Gram products) */
    int zcols;
    cholmod_dense *X, *Y, *E; /* cholmod_solve2 workspaces (owned) */
    double *snw;             /* scratch of the block solves by bl_sn_solve (fe/sn_solve.h;
                                owned, bl_sn_solve_work(n) doubles) */
    double *spw;             /* scratch of the products by bl_sym_spmm (fe/sym_spmm.h; owned) */
    uint64_t rng;            /* xorshift64* state: reproducible start blocks */
    double range_s;          /* range mode: (2 pi fmax)^2 and the number of eigenvalues */
    int range_n;             /*   below it by inertia (-1: not a range solve) */
    int est_cols;            /* dense n-vectors the solve will hold (memory estimate) */
    bl_modal_stats *stats;   /* borrowed, accumulates timings */
    int sturm_want;          /* count solve with the Sturm check beside the iteration: the
                                count to place its shift after (0: after the iteration) */
    struct bl_sturm_async *sturm_async;   /* that check while it runs (sturm_async.c) */
    int sturm_have;          /* 1: it ended, with status sturm_status and sturm_cnt */
    int sturm_status, sturm_cnt;          /*   eigenvalues below sturm_s */
    double sturm_s;
} bl_modal_work;

/* Initialize / release (the factor, workspaces, scratch). */
void bl_modal_work_init(bl_modal_work *w, bl_ctx *ctx, cholmod_common *cc, int n, double sigma,
                        bl_modal_stats *stats);
void bl_modal_work_free(bl_modal_work *w);
/* w->M = M for the products M X, or an owned copy of M without its stored zeros when they
 * are at least a quarter of its entries (the assembly gives M the pattern of K: a solid's
 * consistent mass couples only like DOF of two nodes, so 2/3 of a hex8 mesh's M entries are
 * zeros).  Products are then bit-for-bit the same and cost a third.  BL_ENOMEM. */
int bl_modal_work_set_mass(bl_modal_work *w, cholmod_sparse *M);
/* Ensure the scratch Z holds k columns. */
int bl_modal_work_block(bl_modal_work *w, int k);
/* Factor K - sigma M (supernodal LL^T, progress stage).  BL_ESINGULAR with the pivot and
 * DOF when it is not (numerically) positive definite. */
int bl_modal_work_factor(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M, FILE *pout);

/* BL_ENOMEM with the figures and what to change when nnz(L) = lnz plus est_cols dense
 * n-vectors exceed the memory limit (modal_work.c). */
int bl_modal_memory_check(bl_modal_work *w, double lnz);
/* New sparse K - s M (stype of K); NULL on failure (cc->status tells). Caller frees. */
cholmod_sparse *bl_modal_shifted(cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                                 double s);
/* Y = A X for k columns (n x k, column-major, leading dimension n). */
int bl_modal_mmul(bl_modal_work *w, cholmod_sparse *A, const double *X, double *Y, int k);
/* Y = (K - sigma M)^{-1} M X (k columns; Y may not alias X). */
int bl_modal_opinv(bl_modal_work *w, const double *X, double *Y, int k);
/* Y = (K - sigma M)^{-1} B (k columns). */
int bl_modal_solve_rhs(bl_modal_work *w, const double *B, double *Y, int k);
/* G = W^T M W (k x k, symmetrized), using Z. */
int bl_modal_gram(bl_modal_work *w, const double *W, int k, double *G);
/* Eigen-decomposition of a symmetric k x k matrix (destroyed): ascending s, vectors U. */
int bl_modal_symeig(double *G, int k, double *s, double *U);
/* Same, descending order (largest first). */
int bl_modal_symeig_desc(double *G, int k, double *s, double *U);
/* Fill n x k with uniform(-0.5, 0.5) numbers from w->rng. */
void bl_modal_random(bl_modal_work *w, double *X, int n, int k);
/* An eigenvalue with an integer tag (its column, or a flag), and the ascending order of
 * such pairs by lambda for qsort. */
typedef struct bl_modal_lam_idx {
    double lam;
    int idx;
} bl_modal_lam_idx;
int bl_modal_cmp_lam(const void *a, const void *b);
/* From nlock locked Ritz pairs (theta, columns of V): lambda = sigma + 1/theta ascending and
 * copies of the vectors.  *lam, *X allocated with bl_malloc (caller frees); order (nlock,
 * may be NULL) gets the V column of each sorted pair. */
int bl_modal_sort_ritz(bl_modal_work *w, const double *V, const double *th, int nlock,
                       int *nfound, double **lam, double **X, int *order);
/* Purification (Nour-Omid, Parlett, Ericsson & Jensen, BIT 27, 1987): X <- Op X, then
 * Rayleigh-Ritz of K, M on span(X) (dsygvd), in place; lam (nf) gets the Ritz values
 * ascending.  Damps the rounding-level high-frequency content of the Lanczos vectors that
 * K amplifies in the true residual. */
int bl_modal_purify(bl_modal_work *w, double *X, int nf, double *lam);
/* bl_sturm_count_ex / bl_modal_check_complete with a fill-reducing order of K's pattern
 * (perm: CHOLMOD's L->Perm of the shift-invert factor, or NULL) reused by MUMPS. */
int bl_sturm_count_perm(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                        double s, int method, const int *perm, int *count, double *min_pivot);
int bl_modal_check_complete_perm(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                                 cholmod_sparse *M, bl_modes *m, double next, const int *perm);
/* The completeness check with any inertia: the Sturm shift s = lambda_last + half the gap
 * to next (1e-3 relative above the last when next is not above it), nudged up to twice by
 * 1e-6 relative when count reports BL_ESINGULAR (s on an eigenvalue), then the verdict.
 * count(data, s, &cnt) gives the number of eigenvalues below s (sturm.c: the serial LDL^T;
 * modal_slepc.c: MUMPS's distributed one). */
typedef int (*bl_modal_inertia_fn)(void *data, double s, int *cnt);
int bl_modal_check_complete_with(bl_ctx *ctx, bl_modes *m, double next,
                                 bl_modal_inertia_fn count, void *data);
/* The Sturm inertia count at s in a helper thread (sturm_async.c) with its own context and
 * cholmod_common, K, M and perm read only.  *out NULL (and BL_OK) when no thread can be
 * used here (failure injection armed, MPI without MPI_THREAD_SERIALIZED, thread creation
 * failed): the caller counts after the iteration instead.  join waits, gives the count,
 * the shift and the thread's run time, frees, and returns the count's status. */
typedef struct bl_sturm_async bl_sturm_async;
int bl_sturm_async_start(bl_ctx *ctx, cholmod_sparse *K, cholmod_sparse *M, double s,
                         const int *perm, bl_sturm_async **out);
int bl_sturm_async_join(bl_ctx *ctx, bl_sturm_async **a, double *s, int *count, double *t_run);
/* The MUMPS LDL^T (symmetric indefinite, pivoted) of a symmetric CHOLMOD matrix A = K - s M
 * (mumps_ldl.c): *neg = its negative pivots (the eigenvalues below s); keep = 1 keeps the
 * factors in *out for bl_ldl_solve (in place, k dense columns of n), keep = 0 frees them
 * (*out NULL).  perm (may be NULL) is a fill-reducing order to use.  BL_EUNSUP without
 * MUMPS, BL_ENOMEM, BL_ESINGULAR (s an eigenvalue) with MUMPS's INFOG figures. */
typedef struct bl_ldl bl_ldl;
int bl_ldl_factor(bl_ctx *ctx, const cholmod_sparse *A, double s, const int *perm, int keep,
                  bl_ldl **out, int *neg);
int bl_ldl_solve(bl_ldl *f, double *Y, int k);
double bl_ldl_nnz(const bl_ldl *f);   /* entries in the kept factors (MUMPS INFOG(29)) */
void bl_ldl_free(bl_ldl **f);
/* 1 once the thread has finished (join then does not wait); 0 while it runs or for NULL. */
int bl_sturm_async_done(const bl_sturm_async *a);
/* 1 if a shift s placed early proves completeness of pairs ending at `last` with the next
 * computed eigenvalue `next`: s lies in the middle 80 % of (last, next). */
int bl_modal_sturm_shift_ok(double last, double next, double s);
/* Wait for a Sturm count running beside the iteration (no-op when none runs), record its
 * outcome in w (sturm_have, sturm_status, sturm_s, sturm_cnt) and restore the BLAS threads
 * it took (modal_work.c). */
void bl_modal_work_sturm_join(bl_modal_work *w);
/* The Sturm verdict: cnt eigenvalues lie below s by inertia and the modes hold `held` pairs
 * below s; records sturm_count/sturm_shift in m, BL_ESTATE naming the missed or spurious
 * number when they differ. */
int bl_modal_sturm_verdict(bl_ctx *ctx, bl_modes *m, double s, int cnt, int held);
/* bl_modal_residuals for the columns from `first` on (their residuals, and their inner
 * products with every column in orth_err, combined with the orth_err the first columns
 * already carry). */
int bl_modal_residuals_from(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                            cholmod_sparse *M, bl_modes *m, int first);
/* Dense path (n <= BL_MODAL_DENSE_MAX): every finite eigenpair (ascending). */
int bl_modal_dense(bl_modal_work *w, int want, int *nfound, double **lam, double **X);
/* Enrichment with the work's factorization (see bl_modal_enrich). */
int bl_modal_enrich_work(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M,
                         const int *dofs, int nd, bl_modes **m);

/* The modal-truncation check with the work's factorization of K (sigma must be 0); see
 * bl_modal_truncation (modal_truncation.h). */
int bl_modal_truncation_work(bl_modal_work *w, const bl_modes *m, const double *F, int nf,
                             double *out);

#endif
