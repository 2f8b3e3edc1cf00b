/*
 * modal_work.c -- the machinery under the modal solver (modal_internal.h): factorization of
 * K - sigma M with CHOLMOD, block operator applications (one cholmod_solve2 call for many
 * right-hand sides), small dense symmetric eigen-problems (LAPACKE_dsyevr), reproducible
 * random blocks, and the dense path for small models.
 */
#include "modal_internal.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "membudget.h"
#include "progress.h"
#include "sn_solve.h"
#include "sym_spmm.h"

void bl_modal_work_init(bl_modal_work *w, bl_ctx *ctx, cholmod_common *cc, int n, double sigma,
                        bl_modal_stats *stats)
{
    memset(w, 0, sizeof *w);
    w->ctx = ctx;
    w->cc = cc;
    w->n = n;
    w->sigma = sigma;
    w->rng = 0x9E3779B97F4A7C15ULL;
    w->range_n = -1;
    w->stats = stats;
}

void bl_modal_work_sturm_join(bl_modal_work *w)
{
    if (!w->sturm_async) return;
    double t_run = 0;
    /* the iteration ran on one BLAS thread beside the count; from here the count's own BLAS
     * calls (its fronts' dgemm, most of its work near the end) may take every core while this
     * thread waits (OpenBLAS's thread count is global; a call in progress keeps its own) */
    openblas_set_num_threads(w->stats->threads);
    w->sturm_status = bl_sturm_async_join(w->ctx, &w->sturm_async, &w->sturm_s, &w->sturm_cnt,
                                          &t_run);
    w->sturm_have = 1;
    w->stats->t_sturm_beside += t_run;
    w->stats->nsturm++;
}

void bl_modal_work_free(bl_modal_work *w)
{
    bl_modal_work_sturm_join(w);   /* error paths: a count still running */
    if (w->L) cholmod_free_factor(&w->L, w->cc);
    bl_ldl_free(&w->F);
    if (w->Mp) cholmod_free_sparse(&w->Mp, w->cc);
    if (w->X) cholmod_free_dense(&w->X, w->cc);
    if (w->Y) cholmod_free_dense(&w->Y, w->cc);
    if (w->E) cholmod_free_dense(&w->E, w->cc);
    bl_free(w->ctx, w->Z);
    bl_free(w->ctx, w->snw);
    bl_free(w->ctx, w->spw);
    w->snw = w->spw = NULL;
    w->Z = NULL;
    w->zcols = 0;
}

int bl_modal_work_set_mass(bl_modal_work *w, cholmod_sparse *M)
{
    if (w->Mp && w->M == w->Mp) return BL_OK;   /* already pruned (enrichment after a solve) */
    w->M = M;
    if (!M || M->xtype != CHOLMOD_REAL || M->dtype != CHOLMOD_DOUBLE || M->itype != CHOLMOD_INT)
        return BL_OK;
    const int *Ap = M->p, *Ai = M->i, *Anz = M->nz;
    const double *Ax = M->x;
    size_t nc = M->ncol, kept = 0, all = 0;
    for (size_t j = 0; j < nc; j++) {
        int p0 = Ap[j], p1 = M->packed ? Ap[j + 1] : Ap[j] + Anz[j];
        all += (size_t)(p1 - p0);
        for (int p = p0; p < p1; p++) kept += Ax[p] != 0.0;
    }
    if (4 * (all - kept) < all) return BL_OK;   /* few zeros: the copy would not pay */
    cholmod_sparse *P = cholmod_allocate_sparse(M->nrow, nc, kept > 0 ? kept : 1, M->sorted, 1,
                                                M->stype, CHOLMOD_REAL, w->cc);
    if (!P)
        return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: copying M without its zeros (%zu "
                            "entries) failed: %s", kept, bl_cholmod_why(w->cc));
    int *Pp = P->p, *Pi = P->i, q = 0;
    double *Px = P->x;
    for (size_t j = 0; j < nc; j++) {
        int p0 = Ap[j], p1 = M->packed ? Ap[j + 1] : Ap[j] + Anz[j];
        Pp[j] = q;
        for (int p = p0; p < p1; p++)
            if (Ax[p] != 0.0) {
                Pi[q] = Ai[p];
                Px[q++] = Ax[p];
            }
    }
    Pp[nc] = q;
    w->Mp = P;
    w->M = P;
    return BL_OK;
}

int bl_modal_work_block(bl_modal_work *w, int k)
{
    if (k <= w->zcols) return BL_OK;
    double *z = bl_realloc(w->ctx, w->Z, sizeof(double) * (size_t)w->n * k);
    if (!z) return BL_ENOMEM;
    w->Z = z;
    w->zcols = k;
    return BL_OK;
}

cholmod_sparse *bl_modal_shifted(cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                                 double s)
{
    cholmod_sparse *Mc = M;
    if (M->stype != K->stype) {
        Mc = cholmod_copy(M, K->stype, 1, cc);
        if (!Mc) return NULL;
    }
    double a[2] = {1.0, 0.0}, b[2] = {-s, 0.0};
    cholmod_sparse *A = cholmod_add(K, Mc, a, b, 1, 1, cc);
    if (Mc != M) cholmod_free_sparse(&Mc, cc);
    /* a failed allocation inside cholmod_add (its final shrinking reallocation) can leave a
     * matrix with status OUT_OF_MEMORY: never use it (failure injection found the solve
     * then running on to "no convergence") */
    if (A && cc->status < CHOLMOD_OK) cholmod_free_sparse(&A, cc);
    return A;
}

/* Message for a factorization that met a non-positive pivot. */
static int factor_singular(bl_modal_work *w, size_t minor, double rcond)
{
    size_t n = w->L->n;
    long dof = -1;
    if (minor < n && w->L->Perm) dof = ((int *)w->L->Perm)[minor];
    if (minor < n)
        return bl_ctx_error(w->ctx, BL_ESINGULAR, "modal: K - sigma M (sigma = %g) is not "
                            "positive definite (pivot %zu of %zu, DOF %ld): the model is "
                            "unconstrained or has a mechanism, or sigma is not below the lowest "
                            "eigenvalue; add boundary conditions or pass a negative shift "
                            "(e.g. shift = -1) to compute rigid-body modes", w->sigma,
                            minor + 1, n, dof);
    return bl_ctx_error(w->ctx, BL_ESINGULAR, "modal: K - sigma M (sigma = %g) is numerically "
                        "singular (reciprocal condition estimate %.3g): the model is "
                        "unconstrained or has a mechanism; add boundary conditions or pass a "
                        "negative shift (e.g. shift = -1) to compute rigid-body modes",
                        w->sigma, rcond);
}

int bl_modal_work_factor(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M, FILE *pout)
{
    bl_progress pr;
    cholmod_common *cc = w->cc;
    double t0 = bl_time_now();
    cholmod_sparse *A = bl_modal_shifted(cc, K, M, w->sigma);
    if (!A)
        return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: forming K - sigma M failed: %s",
                            bl_cholmod_why(cc));
    int sn = cc->supernodal, fll = cc->final_ll, quick = cc->quick_return_if_not_posdef;
    int prt = cc->print;
    cc->print = 0;   /* our message replaces CHOLMOD's "not positive definite" warning */
    cc->supernodal = CHOLMOD_SUPERNODAL;
    cc->final_ll = 1;
    cc->quick_return_if_not_posdef = 1;
    bl_progress_begin(&pr, w->ctx, pout, "modal: factorize K - sigma M", 0, "");
    w->L = cholmod_analyze(A, cc);
    double ta = bl_time_now();
    int mst = w->L && cc->status >= CHOLMOD_OK ? bl_modal_memory_check(w, cc->lnz) : BL_OK;
    if (w->L && !mst) cholmod_factorize(A, w->L, cc);
    if (getenv("BL_MODAL_TRACE"))
        fprintf(stderr, "CHOLMOD analyze %.2f s (ordering %d, %d methods tried) factorize %.2f s\n",
                ta - t0, w->L ? w->L->ordering : -1, cc->nmethods, bl_time_now() - ta);
    bl_progress_end(&pr);
    cc->supernodal = sn;
    cc->final_ll = fll;
    cc->quick_return_if_not_posdef = quick;
    cc->print = prt;
    cholmod_free_sparse(&A, cc);
    w->stats->t_factor += bl_time_now() - t0;
    if (mst) return mst;
    if (!w->L || cc->status < CHOLMOD_OK)
        return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: factorization of K - sigma M failed: "
                            "%s", bl_cholmod_why(cc));
    w->stats->nnz_L = cc->lnz;
    if (w->L->minor < w->L->n) return factor_singular(w, w->L->minor, 0);
    double rc = cholmod_rcond(w->L, cc);
    if (!(rc > 1e-15)) return factor_singular(w, w->L->n, rc);
    return bl_ctx_check_interrupt(w->ctx, "the factorization of K - sigma M");
}

/* Memory a solve will take, checked once the factor's size is known (after the symbolic
 * analysis, before the numeric factorization): the factor (nnz(L) values + about a quarter
 * more for its supernodal indices) plus w->est_cols dense columns of n (the Lanczos basis,
 * its scratch blocks and the returned pairs: set by the caller).  The limit is the memory
 * budget (membudget.h) when the user set one, else all the available memory (a solve cannot
 * stream: half of it, the default budget for results, would refuse solves that fit). */
int bl_modal_memory_check(bl_modal_work *w, double lnz)
{
    const char *src = NULL;
    double budget = bl_mem_budget(&src), need = 1.25 * 8 * lnz + 8.0 * w->n * w->est_cols;
    int dflt = src && !strncmp(src, "half", 4);
    if (dflt) budget *= 2;
    if (need <= budget) return BL_OK;
    char a[32], b[32], c[32];
    bl_mem_format(need, a, sizeof a);
    bl_mem_format(1.25 * 8 * lnz, b, sizeof b);
    bl_mem_format(budget, c, sizeof c);
    return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: the solve needs about %s (factor %s + %d "
                        "vectors of %d DOF) but %s %s: ask fewer modes (count, or a narrower "
                        "range), use a coarser mesh, or raise the limit (ballast.options{ "
                        "memory = } or BALLAST_MEMORY)", a, b, w->est_cols, w->n,
                        dflt ? "the machine has" : "the memory budget is", c);
}

static void dwrap(cholmod_dense *d, double *x, size_t nrow, size_t ncol)
{
    memset(d, 0, sizeof *d);
    d->nrow = nrow;
    d->ncol = ncol;
    d->nzmax = nrow * ncol;
    d->d = nrow;
    d->x = x;
    d->xtype = CHOLMOD_REAL;
    d->dtype = CHOLMOD_DOUBLE;
}

/* Y = A X by cholmod_sdmult */
static int mmul_cholmod(bl_modal_work *w, cholmod_sparse *A, const double *X, double *Y, int k)
{
    cholmod_dense xd, yd;
    double one[2] = {1, 0}, zero[2] = {0, 0};
    dwrap(&xd, (double *)X, (size_t)w->n, (size_t)k);
    dwrap(&yd, Y, (size_t)w->n, (size_t)k);
    if (!cholmod_sdmult(A, 0, one, zero, &xd, &yd, w->cc))
        return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: sparse product failed: %s",
                            bl_cholmod_why(w->cc));
    return BL_OK;
}

int bl_modal_mmul(bl_modal_work *w, cholmod_sparse *A, const double *X, double *Y, int k)
{
    /* fe/sym_spmm.c on the calling thread (AVX-512: A read once per 16 columns, half the
     * time of cholmod_sdmult), else cholmod_sdmult.  A threaded row-major kernel without
     * AVX-512 (one thread per column panel) measured slower than cholmod_sdmult on the
     * 2-core build machine -- products 1.79 s vs 1.01 s at 37 908 DOF -- and was removed
     * (docs/theory/modal.md §3) */
    double t0 = bl_time_now();
    int st;
    if (bl_sym_spmm_ok(A)) {
        if (!w->spw &&
            !(w->spw = bl_malloc(w->ctx, sizeof(double) * bl_sym_spmm_work((size_t)w->n))))
            return BL_ENOMEM;
        st = bl_sym_spmm(A, X, Y, k, w->spw) ? mmul_cholmod(w, A, X, Y, k) : BL_OK;
    } else st = mmul_cholmod(w, A, X, Y, k);
    if (st) return st;
    w->stats->t_mmul += bl_time_now() - t0;
    w->stats->nmmul_cols += k;
    return BL_OK;
}

/* Y = A^{-1} B by cholmod_solve2 with the factor w->L */
static int solve_cholmod(bl_modal_work *w, const double *B, double *Y, int k)
{
    cholmod_dense bd;
    dwrap(&bd, (double *)B, (size_t)w->n, (size_t)k);
    /* the workspaces are allocated here, checked: CHOLMOD 3.0 crashes when cholmod_solve2
     * itself fails to allocate Y (found by failure injection, tests/c/test_fault_inject.c) */
    size_t n = (size_t)w->n, ne = (size_t)k * (w->L->maxesize > 0 ? w->L->maxesize : 1);
    cholmod_dense **ws[3] = {&w->X, &w->Y, &w->E};
    size_t nr[3] = {n, n, ne}, nc[3] = {(size_t)k, (size_t)k, 1};
    for (int i = 0; i < 3; i++)
        if (!*ws[i] || (*ws[i])->nrow != nr[i] || (*ws[i])->ncol != nc[i]) {
            if (*ws[i]) cholmod_free_dense(ws[i], w->cc);
            *ws[i] = cholmod_allocate_dense(nr[i], nc[i], nr[i], CHOLMOD_REAL, w->cc);
            if (!*ws[i])
                return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: block solve workspace (%zu x "
                                    "%zu): %s", nr[i], nc[i], bl_cholmod_why(w->cc));
        }
    if (!cholmod_solve2(CHOLMOD_A, w->L, &bd, NULL, &w->X, NULL, &w->Y, &w->E, w->cc))
        return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: block solve failed: %s",
                            bl_cholmod_why(w->cc));
    memcpy(Y, w->X->x, sizeof(double) * (size_t)w->n * k);
    return BL_OK;
}

int bl_modal_solve_rhs(bl_modal_work *w, const double *B, double *Y, int k)
{
    double t0 = bl_time_now();   /* (the M product before it is timed in t_mmul) */
    int st;
    if (w->F) {   /* band solve: MUMPS LDL^T, in place */
        if (Y != B) memmove(Y, B, sizeof(double) * (size_t)w->n * k);
        st = bl_ldl_solve(w->F, Y, k);
    } else if (bl_sn_solve_ok(w->L)) {   /* fe/sn_solve.c: 1.9x cholmod_solve2 on 16 RHS */
        if (!w->snw &&
            !(w->snw = bl_malloc(w->ctx, sizeof(double) * bl_sn_solve_work((size_t)w->n))))
            return BL_ENOMEM;
        st = bl_sn_solve(w->L, B, Y, k, w->snw) ? solve_cholmod(w, B, Y, k) : BL_OK;
    } else st = solve_cholmod(w, B, Y, k);
    w->stats->t_solve += bl_time_now() - t0;
    w->stats->nsolve_cols += k;
    return st;
}

int bl_modal_opinv(bl_modal_work *w, const double *X, double *Y, int k)
{
    int st = bl_modal_work_block(w, k);
    if (!st) st = bl_modal_mmul(w, w->M, X, w->Z, k);
    if (!st) st = bl_modal_solve_rhs(w, w->Z, Y, k);
    return st;
}

int bl_modal_gram(bl_modal_work *w, const double *W, int k, double *G)
{
    int st = bl_modal_mmul(w, w->M, W, w->Z, k);
    if (st) return st;
    double t0 = bl_time_now();
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, k, k, w->n, 1.0, W, w->n, w->Z, w->n,
                0.0, G, k);
    for (int j = 0; j < k; j++)
        for (int i = 0; i < j; i++) {
            double a = 0.5 * (G[i + j * k] + G[j + i * k]);
            G[i + j * k] = G[j + i * k] = a;
        }
    w->stats->t_orth += bl_time_now() - t0;
    return BL_OK;
}

int bl_modal_symeig(double *G, int k, double *s, double *U)
{
    if (k == 0) return 0;
    int nf = 0;
    lapack_int *isup = malloc(sizeof(lapack_int) * 2 * (size_t)k);
    if (!isup) return -1;
    int info = LAPACKE_dsyevr(LAPACK_COL_MAJOR, 'V', 'A', 'U', k, G, k, 0, 0, 0, 0, 0.0, &nf, s,
                              U, k, isup);
    free(isup);
    return info != 0 || nf != k ? -1 : 0;
}

int bl_modal_symeig_desc(double *G, int k, double *s, double *U)
{
    if (bl_modal_symeig(G, k, s, U) != 0) return -1;
    for (int i = 0; i < k / 2; i++) {
        int j = k - 1 - i;
        double t = s[i];
        s[i] = s[j];
        s[j] = t;
        for (int r = 0; r < k; r++) {
            t = U[r + (size_t)i * k];
            U[r + (size_t)i * k] = U[r + (size_t)j * k];
            U[r + (size_t)j * k] = t;
        }
    }
    return 0;
}

void bl_modal_random(bl_modal_work *w, double *X, int n, int k)
{
    uint64_t x = w->rng;
    for (size_t i = 0; i < (size_t)n * k; i++) {
        x ^= x >> 12;   /* xorshift64* (Vigna, ACM TOMS 42, 2016) */
        x ^= x << 25;
        x ^= x >> 27;
        X[i] = (double)((x * 0x2545F4914F6CDD1DULL) >> 11) * 0x1.0p-53 - 0.5;
    }
    w->rng = x;
}

int bl_modal_cmp_lam(const void *a, const void *b)
{
    double x = ((const bl_modal_lam_idx *)a)->lam, y = ((const bl_modal_lam_idx *)b)->lam;
    return x < y ? -1 : x > y ? 1 : 0;
}

int bl_modal_sort_ritz(bl_modal_work *w, const double *V, const double *th, int nlock,
                       int *nfound, double **lam, double **X, int *order)
{
    bl_modal_lam_idx *li = bl_malloc(w->ctx, sizeof *li * (size_t)(nlock > 0 ? nlock : 1));
    *lam = bl_malloc(w->ctx, sizeof(double) * (size_t)(nlock > 0 ? nlock : 1));
    *X = bl_malloc(w->ctx, sizeof(double) * (size_t)w->n * (nlock > 0 ? nlock : 1));
    if (!li || !*lam || !*X) {
        bl_free(w->ctx, li);
        bl_free(w->ctx, *lam);
        bl_free(w->ctx, *X);
        *lam = *X = NULL;
        return BL_ENOMEM;
    }
    for (int j = 0; j < nlock; j++) {
        li[j].lam = w->sigma + 1.0 / th[j];   /* lambda = sigma + 1/theta */
        li[j].idx = j;
    }
    qsort(li, (size_t)nlock, sizeof *li, bl_modal_cmp_lam);
    for (int j = 0; j < nlock; j++) {
        (*lam)[j] = li[j].lam;
        if (order) order[j] = li[j].idx;
        memcpy(*X + (size_t)j * w->n, V + (size_t)li[j].idx * w->n, sizeof(double) * w->n);
    }
    *nfound = nlock;
    bl_free(w->ctx, li);
    return BL_OK;
}

/* Full dense copy of a CHOLMOD symmetric matrix (only its stored triangle is read). */
static void to_dense(const cholmod_sparse *A, double *D, int n)
{
    const int *Ap = A->p, *Ai = A->i, *Anz = A->nz;
    const double *Ax = A->x;
    memset(D, 0, sizeof(double) * (size_t)n * n);
    for (int j = 0; j < n; j++) {
        int p1 = Ap[j], p2 = A->packed ? Ap[j + 1] : Ap[j] + Anz[j];
        for (int p = p1; p < p2; p++) {
            int i = Ai[p];
            if ((A->stype > 0 && i > j) || (A->stype < 0 && i < j)) continue;
            D[i + (size_t)j * n] = Ax[p];
            D[j + (size_t)i * n] = Ax[p];
        }
    }
}

/* C = L^{-1} M L^{-T} after A = L L^T; eigenpairs of C are theta = 1/(lambda - sigma). */
static int dense_pairs(bl_modal_work *w, double *A, double *B, double *th, double *Y)
{
    int n = w->n;
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', n, A, n) != 0)
        return bl_ctx_error(w->ctx, BL_ESINGULAR, "modal: K - sigma M (sigma = %g) is not "
                            "positive definite (dense Cholesky); add boundary conditions or "
                            "pass a negative shift", w->sigma);
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasNonUnit, n, n, 1.0, A,
                n, B, n);
    cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, n, n, 1.0, A,
                n, B, n);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < j; i++) {
            double a = 0.5 * (B[i + (size_t)j * n] + B[j + (size_t)i * n]);
            B[i + (size_t)j * n] = B[j + (size_t)i * n] = a;
        }
    if (bl_modal_symeig_desc(B, n, th, Y) != 0)
        return bl_ctx_error(w->ctx, BL_EDIVERGE, "modal: dense dsyevr failed (n = %d)", n);
    /* back-transform x = L^{-T} y (all columns; only the finite ones are used) */
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasLower, CblasTrans, CblasNonUnit, n, n, 1.0, A, n,
                Y, n);
    return BL_OK;
}

int bl_modal_dense(bl_modal_work *w, int want, int *nfound, double **lam, double **X)
{
    int n = w->n, st;
    (void)want;
    size_t nn = (size_t)n * n;
    double *A = bl_malloc(w->ctx, sizeof(double) * nn), *B = bl_malloc(w->ctx, sizeof(double) * nn);
    double *Y = bl_malloc(w->ctx, sizeof(double) * nn), *th = bl_malloc(w->ctx, sizeof(double) * n);
    *lam = *X = NULL;
    if (!A || !B || !Y || !th) {
        st = BL_ENOMEM;
        goto done;
    }
    double t0 = bl_time_now();
    to_dense(w->K, A, n);
    to_dense(w->M, B, n);
    for (size_t i = 0; i < nn; i++) A[i] -= w->sigma * B[i];
    if ((st = dense_pairs(w, A, B, th, Y)) != 0) goto done;
    int nf = 0;
    while (nf < n && th[nf] > 1e-12 * th[0]) nf++;   /* theta ~ 0: infinite lambda (no mass) */
    *lam = bl_malloc(w->ctx, sizeof(double) * (nf > 0 ? nf : 1));
    *X = bl_malloc(w->ctx, sizeof(double) * (size_t)n * (nf > 0 ? nf : 1));
    if (!*lam || !*X) {
        st = BL_ENOMEM;
        goto done;
    }
    for (int j = 0; j < nf; j++) {
        double sc = 1.0 / sqrt(th[j]);   /* x^T M x = y^T C y = theta */
        (*lam)[j] = w->sigma + 1.0 / th[j];
        for (int i = 0; i < n; i++) (*X)[i + (size_t)j * n] = Y[i + (size_t)j * n] * sc;
    }
    *nfound = nf;
    w->stats->t_rr += bl_time_now() - t0;
done:
    if (st) {
        bl_free(w->ctx, *lam);
        bl_free(w->ctx, *X);
        *lam = *X = NULL;
    }
    bl_free(w->ctx, A);
    bl_free(w->ctx, B);
    bl_free(w->ctx, Y);
    bl_free(w->ctx, th);
    return st;
}

/* Y = Op X for nf columns in place, in chunks of at most 64 right-hand sides. */
static int purify_apply(bl_modal_work *w, double *X, int nf, double *buf)
{
    int n = w->n, st = 0;
    for (int j0 = 0; !st && j0 < nf; j0 += 64) {
        int k = nf - j0 < 64 ? nf - j0 : 64;
        double *Xj = X + (size_t)j0 * n;
        if ((st = bl_modal_opinv(w, Xj, buf, k)) == 0)
            memcpy(Xj, buf, sizeof(double) * (size_t)n * k);
    }
    return st;
}

/* Kr = Y^T K Y and Mr = Y^T M Y (nf x nf), K Y formed chunk-wise. */
static int purify_project(bl_modal_work *w, const double *Y, int nf, double *buf, double *Kr,
                          double *Mr)
{
    int n = w->n, st = 0;
    for (int j0 = 0; !st && j0 < nf; j0 += 64) {
        int k = nf - j0 < 64 ? nf - j0 : 64;
        const double *Yj = Y + (size_t)j0 * n;
        double t0;
        if ((st = bl_modal_mmul(w, w->M, Yj, buf, k)) != 0) break;
        t0 = bl_time_now();
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nf, k, n, 1.0, Y, n, buf, n, 0.0,
                    Mr + (size_t)j0 * nf, nf);
        w->stats->t_rr += bl_time_now() - t0;
        if ((st = bl_modal_mmul(w, w->K, Yj, buf, k)) != 0) break;
        t0 = bl_time_now();
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nf, k, n, 1.0, Y, n, buf, n, 0.0,
                    Kr + (size_t)j0 * nf, nf);
        w->stats->t_rr += bl_time_now() - t0;
    }
    return st;
}

int bl_modal_purify(bl_modal_work *w, double *X, int nf, double *lam)
{
    int n = w->n, st;
    if (nf <= 0) return BL_OK;
    size_t nf2 = (size_t)nf * nf;
    double *buf = bl_malloc(w->ctx, sizeof(double) * (size_t)n * 64);
    double *Kr = bl_malloc(w->ctx, sizeof(double) * nf2);
    double *Mr = bl_malloc(w->ctx, sizeof(double) * nf2);
    double *tmp = bl_malloc(w->ctx, sizeof(double) * (size_t)512 * nf);
    if (!buf || !Kr || !Mr || !tmp) {
        st = BL_ENOMEM;
        goto out;
    }
    if ((st = bl_modal_work_block(w, 64)) != 0 || (st = purify_apply(w, X, nf, buf)) != 0 ||
        (st = purify_project(w, X, nf, buf, Kr, Mr)) != 0)
        goto out;
    double t0 = bl_time_now();
    if (LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', nf, Kr, nf, Mr, nf, lam) != 0) {
        st = bl_ctx_error(w->ctx, BL_EDIVERGE, "modal: Rayleigh-Ritz (dsygvd) of the purified "
                          "basis failed (lost M-orthogonality?)");
        goto out;
    }
    for (int r0 = 0; r0 < n; r0 += 512) {   /* X = Y Z in row chunks */
        int rr = n - r0 < 512 ? n - r0 : 512;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, rr, nf, nf, 1.0, X + r0, n, Kr, nf,
                    0.0, tmp, rr);
        for (int j = 0; j < nf; j++)
            memcpy(X + r0 + (size_t)j * n, tmp + (size_t)j * rr, sizeof(double) * rr);
    }
    w->stats->t_rr += bl_time_now() - t0;
out:
    bl_free(w->ctx, buf);
    bl_free(w->ctx, Kr);
    bl_free(w->ctx, Mr);
    bl_free(w->ctx, tmp);
    return st;
}
