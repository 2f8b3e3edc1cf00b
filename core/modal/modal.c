/*
 * modal.c -- lowest eigenpairs of K phi = lambda M phi by shift-invert block Lanczos with
 * full M-re-orthogonalization and thick restart (see modal.h, docs/theory/modal.md).
 *
 * Spectral transformation (Ericsson & Ruhe, Math. Comp. 35, 1980): with A = K - sigma M
 * factored once (CHOLMOD supernodal LL^T), Op = A^{-1} M is self-adjoint in the M-inner
 * product and has eigenvalues theta = 1/(lambda - sigma); the lowest lambda above sigma are
 * the largest theta, which Krylov methods find first.  The basis V (n x m, V^T M V = I) obeys
 * the Krylov-Schur relation (Stewart, SIAM J. Matrix Anal. Appl. 23, 2001)
 *     Op V = V T + V_r Bc,        T = V^T M Op V symmetric,  V_r^T M V = 0, V_r^T M V_r = I,
 * expanded one block of b vectors at a time (one cholmod_solve2 on b right-hand sides), and
 * restarted thick (keep Ritz vectors, T becomes diagonal, Bc = Bc Y; Wu & Simon, SIAM J.
 * Matrix Anal. Appl. 22, 2000).  Converged Ritz pairs (||Bc y|| <= tol |theta|) are locked:
 * their coupling is dropped and they leave the projected problem, but new vectors keep being
 * orthogonalized against them.  Orthogonalization is block classical Gram-Schmidt done twice
 * (BCGS2, dgemm) followed by a rank-revealing Gram-eigen step and Cholesky QR.
 */
#include "modal.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "modal_internal.h"
#include "progress.h"

void bl_modal_opts_default(bl_modal_opts *o)
{
    memset(o, 0, sizeof *o);
    o->count = 10;
    o->tol = 1e-13;
    o->resid_tol = 1e-9;
    o->purify = 1;
    o->sturm = 1;
}

/* ---------------------------------------------------------------- Lanczos state ---- */

typedef struct lz {
    bl_modal_work *w;
    int n, b, mmax;
    double *V;      /* n x (mmax + b): basis, then the residual block */
    double *T;      /* mmax x mmax projected operator */
    double *Bc;     /* b x mmax coupling to the residual block */
    double *Hc;     /* (mmax + b) x b Gram-Schmidt coefficients (accumulated) */
    double *Ht;     /* (mmax + b) x b one pass */
    double *th;     /* mmax: theta of the locked and kept columns */
    double *tmp;    /* row-chunk buffer for the restart rotation */
    int nlock, ncur;
    int last_nconv; /* pairs locked by the latest restart */
    double th1;     /* largest theta seen (the M-norm of Op) */
    double rtol;    /* true residual tolerance for locking */
    double *KX;     /* n x b: K times candidate vectors; scratch in lz_normalize */
    double *MVr;    /* n x b: M times the residual block */
    double *lres;   /* mmax: true residual of each V column when it was tested for locking */
    double *lG;     /* mmax x mmax: V^T M V entries (row <= column) of the tested columns */
    int accept_op;  /* stagnation: lock on the operator test alone (purification follows) */
    int band;       /* 1: band run (modal_band), the shift inside [band_lo, band_hi); Ritz
                       pairs are ordered by |theta| (both sides) */
    int band_n;     /*   the eigenvalues in the band (by inertia) */
    double band_lo, band_hi;
} lz;

static void lz_free(lz *z)
{
    bl_ctx *c = z->w->ctx;
    bl_free(c, z->V);
    bl_free(c, z->T);
    bl_free(c, z->Bc);
    bl_free(c, z->Hc);
    bl_free(c, z->Ht);
    bl_free(c, z->th);
    bl_free(c, z->tmp);
    bl_free(c, z->KX);
    bl_free(c, z->MVr);
    bl_free(c, z->lres);
    bl_free(c, z->lG);
}

#define LZ_CHUNK 512
#define LZ_REORTH_ETA 0.1   /* second Gram-Schmidt pass below this norm ratio */

static int lz_alloc(lz *z)
{
    bl_ctx *c = z->w->ctx;
    size_t n = (size_t)z->n, m = (size_t)z->mmax, b = (size_t)z->b;
    z->V = bl_malloc(c, n * (m + b) * sizeof(double));
    z->T = bl_calloc(c, m * m, sizeof(double));
    z->Bc = bl_calloc(c, b * m, sizeof(double));
    z->Hc = bl_calloc(c, (m + b) * b, sizeof(double));
    z->Ht = bl_calloc(c, (m + b) * b, sizeof(double));
    z->th = bl_calloc(c, m, sizeof(double));
    z->tmp = bl_malloc(c, (size_t)LZ_CHUNK * (m + b) * sizeof(double));
    z->KX = bl_malloc(c, n * b * sizeof(double));
    z->MVr = bl_malloc(c, n * b * sizeof(double));
    z->lres = bl_calloc(c, m, sizeof(double));
    z->lG = bl_calloc(c, m * m, sizeof(double));
    if (!z->lres || !z->lG || !z->KX || !z->MVr || !z->V || !z->T || !z->Bc || !z->Hc ||
        !z->Ht || !z->th || !z->tmp)
        return BL_ENOMEM;
    return BL_OK;
}

/* One Gram-Schmidt pass of W (n x k) against V[:, 0:c0] in the M-inner product:
 * W -= V (V^T M W), coefficients added to Hc.  sq (may be NULL) gets W_j^T M W_j before. */
static int lz_orth_pass(lz *z, double *W, int c0, int k, double *sq)
{
    bl_modal_work *w = z->w;
    int n = z->n, st = bl_modal_mmul(w, w->M, W, w->Z, k);
    if (st) return st;
    double t0 = bl_time_now();
    if (sq)
        for (int j = 0; j < k; j++)
            sq[j] = cblas_ddot(n, W + (size_t)j * n, 1, w->Z + (size_t)j * n, 1);
    if (c0 > 0) {
        int ld = z->mmax + z->b;
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, c0, k, n, 1.0, z->V, n, w->Z, n,
                    0.0, z->Ht, ld);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, k, c0, -1.0, z->V, n, z->Ht,
                    ld, 1.0, W, n);
        for (int j = 0; j < k; j++)
            for (int i = 0; i < c0; i++) z->Hc[i + (size_t)j * ld] += z->Ht[i + (size_t)j * ld];
    }
    w->stats->t_orth += bl_time_now() - t0;
    return BL_OK;
}

/* G = W^T Z for Z = M W (k x k, symmetrized). */
static void lz_gram(lz *z, const double *W, const double *Z, int k, double *G)
{
    int n = z->n;
    double t0 = bl_time_now();
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, k, k, n, 1.0, W, n, Z, n, 0.0, G, k);
    for (int j = 0; j < k; j++)
        for (int i = 0; i < j; i++)
            G[i + j * k] = G[j + i * k] = 0.5 * (G[i + j * k] + G[j + i * k]);
    z->w->stats->t_orth += bl_time_now() - t0;
}

/* M-orthonormalize the block W = V[:, c0 : c0+k] against V[:, 0:c0] (already done) and
 * itself: W_in = W_out R (R k x k, column-major, general).  Rank deficient directions
 * (Gram eigenvalue <= 1e-20 of the largest squared input norm) are replaced by random
 * vectors orthogonal to everything with zero rows in R (an invariant subspace was found).
 * On return z->MVr = M W_out, carried through the linear maps (one sparse product here),
 * so the next expansion needs no product before its solve. */
static int lz_normalize(lz *z, double *W, int c0, int k, const double *sq, double *R)
{
    bl_modal_work *w = z->w;
    double s[64], U[64 * 64], G[64 * 64], R2[64 * 64], smax = 0;
    double *ZW = z->MVr, *WU = z->KX, *ZU = w->Z;
    int n = z->n, ngood = 0, st;
    for (int j = 0; j < k; j++) smax = fmax(smax, sq[j]);
    if ((st = bl_modal_mmul(w, w->M, W, ZW, k)) != 0) return st;
    lz_gram(z, W, ZW, k, G);
    if (bl_modal_symeig(G, k, s, U) != 0)
        return bl_ctx_error(w->ctx, BL_EDIVERGE, "modal: eigen-decomposition of a %dx%d Gram "
                            "matrix failed", k, k);
    double t0 = bl_time_now();
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, k, k, 1.0, W, n, U, k, 0.0, WU, n);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, k, k, 1.0, ZW, n, U, k, 0.0, ZU, n);
    memset(R, 0, sizeof(double) * (size_t)k * k);
    for (int i = k - 1; i >= 0; i--) {   /* descending: well-determined directions first */
        if (!(s[i] > 1e-20 * smax) || smax <= 0) continue;
        double r = sqrt(s[i]);
        for (int l = 0; l < n; l++) {
            W[l + (size_t)ngood * n] = WU[l + (size_t)i * n] / r;
            ZW[l + (size_t)ngood * n] = ZU[l + (size_t)i * n] / r;
        }
        for (int j = 0; j < k; j++) R[ngood + (size_t)j * k] = r * U[j + (size_t)i * k];
        ngood++;
    }
    w->stats->t_orth += bl_time_now() - t0;
    if (ngood < k) {
        double *Wr = W + (size_t)ngood * n;
        bl_modal_random(w, Wr, n, k - ngood);
        for (int pass = 0; pass < 2; pass++) {
            memset(z->Hc, 0, sizeof(double) * (size_t)(z->mmax + z->b) * z->b);
            if ((st = lz_orth_pass(z, Wr, c0 + ngood, k - ngood, NULL)) != 0) return st;
        }
        if ((st = bl_modal_mmul(w, w->M, W, ZW, k)) != 0) return st;
    }
    /* second pass: Cholesky QR, G ~ I now; M W follows by the same triangular solve */
    lz_gram(z, W, ZW, k, G);
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', k, G, k) != 0)
        return bl_ctx_error(w->ctx, BL_EDIVERGE, "modal: Cholesky QR of a Lanczos block failed "
                            "(loss of orthogonality)");
    for (int j = 0; j < k; j++)
        for (int i = 0; i < k; i++) R2[i + j * k] = i <= j ? G[i + j * k] : 0.0;
    cblas_dtrsm(CblasColMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, n, k, 1.0,
                R2, k, W, n);
    cblas_dtrsm(CblasColMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, n, k, 1.0,
                R2, k, ZW, n);
    cblas_dtrmm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, k, k, 1.0,
                R2, k, R, k);
    return BL_OK;
}

/* Expand the basis by one block: the residual block V[:, c:c+b] becomes a basis block. */
static int lz_expand(lz *z)
{
    int n = z->n, b = z->b, c = z->ncur, m = z->mmax, ld = z->mmax + z->b, st;
    double *Vc = z->V + (size_t)c * n, *W = Vc + (size_t)b * n, sq[64], R[64 * 64];
    (void)Vc;   /* W = A^{-1} M Vc with M Vc = z->MVr kept from the last normalization */
    if ((st = bl_modal_solve_rhs(z->w, z->MVr, W, b)) != 0) return st;
    memset(z->Hc, 0, sizeof(double) * (size_t)ld * b);
    if ((st = lz_orth_pass(z, W, c + b, b, sq)) != 0) return st;
    /* second pass only where the first one cancelled much: ||W_1||_M^2 = ||W_0||_M^2 -
     * ||H_1||^2 (V M-orthonormal), and a pass leaves components ~eps/ratio^2 along V
     * (Giraud, Langou, Rozloznik & van den Eshof, Numer. Math. 101, 2005); below
     * LZ_REORTH_ETA a second pass is made */
    int again = 0;
    for (int j = 0; j < b && !again; j++) {
        double h = 0;
        for (int i = 0; i < c + b; i++) h += z->Hc[i + (size_t)j * ld] * z->Hc[i + (size_t)j * ld];
        again = !(sq[j] - h >= LZ_REORTH_ETA * LZ_REORTH_ETA * sq[j]);
    }
    double *Hsave = z->tmp;   /* the diagonal block of the first(+second) pass */
    if (again && (st = lz_orth_pass(z, W, c + b, b, NULL)) != 0) return st;
    z->w->stats->nreorth += again;
    for (int j = 0; j < b; j++)
        for (int i = 0; i < b; i++) Hsave[i + j * b] = z->Hc[c + i + (size_t)j * ld];
    if ((st = lz_normalize(z, W, c + b, b, sq, R)) != 0) return st;
    for (int j = 0; j < b; j++)
        for (int i = 0; i < b; i++)
            z->T[(c + i) + (size_t)(c + j) * m] = 0.5 * (Hsave[i + j * b] + Hsave[j + i * b]);
    for (int i = 0; i < c; i++)
        for (int j = 0; j < b; j++) {
            z->T[i + (size_t)(c + j) * m] = z->Bc[j + (size_t)i * b];
            z->T[(c + j) + (size_t)i * m] = z->Bc[j + (size_t)i * b];
        }
    memset(z->Bc, 0, sizeof(double) * (size_t)b * c);
    for (int j = 0; j < b; j++)
        for (int i = 0; i < b; i++) z->Bc[i + (size_t)(c + j) * b] = R[i + j * b];
    z->ncur = c + b;
    return BL_OK;
}

/* V[:, nlock:nlock+kk] = V[:, nlock:nlock+na] Y[:, 0:kk], in row chunks (no n x kk copy). */
static void lz_rotate(lz *z, const double *Y, int na, int kk)
{
    int n = z->n;
    double *base = z->V + (size_t)z->nlock * n;
    for (int r0 = 0; r0 < n; r0 += LZ_CHUNK) {
        int rr = n - r0 < LZ_CHUNK ? n - r0 : LZ_CHUNK;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, rr, kk, na, 1.0, base + r0, n, Y,
                    na, 0.0, z->tmp, rr);
        for (int j = 0; j < kk; j++)
            memcpy(base + r0 + (size_t)j * n, z->tmp + (size_t)j * rr, sizeof(double) * rr);
    }
}

/* Of the *nconv leading rotated Ritz vectors V[:, nlock + i] (operator test passed), keep
 * as converged only the leading ones whose true residual ||K x - lambda M x|| /
 * ||(K - sigma M) x|| is <= resid_tol: the operator residual bounds it only up to the
 * K-norm of the residual block, which can be large for stiff, fine meshes.  The residuals
 * and the M-inner products with all earlier columns (V^T M x) are kept in lres / lG: locked
 * columns never change, so these are the result's quality figures (no second pass). */
static int lz_true_check(lz *z, const double *td, int *nconv)
{
    bl_modal_work *w = z->w;
    int n = z->n, ok = 0, st = 0, m = z->mmax;
    for (int j0 = 0; j0 < *nconv && ok == j0; j0 += z->b) {
        int k = *nconv - j0 < z->b ? *nconv - j0 : z->b, c0 = z->nlock + j0;
        const double *X = z->V + (size_t)c0 * n;
        if ((st = bl_modal_mmul(w, w->K, X, z->KX, k)) || (st = bl_modal_mmul(w, w->M, X, w->Z, k)))
            return st;
        double t0 = bl_time_now(), sg = z->band ? 0.0 : w->sigma;   /* scale: as in
                                                  bl_modal_residuals_from (modal_post.c) */
        for (int j = 0; j < k; j++) {
            double lam = w->sigma + 1.0 / td[j0 + j], nr = 0, na = 0;
            const double *kx = z->KX + (size_t)j * n, *mx = w->Z + (size_t)j * n;
            for (int i = 0; i < n; i++) {
                double r = kx[i] - lam * mx[i], a = kx[i] - sg * mx[i];
                nr += r * r;
                na += a * a;
            }
            z->lres[c0 + j] = na > 0 ? sqrt(nr / na) : sqrt(nr);
            if (ok == j0 + j && (z->accept_op || nr <= z->rtol * z->rtol * na)) ok++;
        }
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, c0 + k, k, n, 1.0, z->V, n, w->Z, n,
                    0.0, z->lG + (size_t)c0 * m, m);
        w->stats->t_resid += bl_time_now() - t0;
    }
    *nconv = ok;
    return BL_OK;
}

/* S (na x na, na = ncur - nlock) = the active (unlocked) block of the projected T. */
static void lz_active_T(const lz *z, double *S)
{
    int na = z->ncur - z->nlock, m = z->mmax;
    for (int j = 0; j < na; j++)
        memcpy(S + (size_t)j * na, z->T + z->nlock + (size_t)(z->nlock + j) * m,
               sizeof(double) * (size_t)na);
}

/* The Sturm check beside the iteration (sturm_async.c): at a restart where the Ritz values
 * at ascending positions count and count + 1 are accurate far below their gap, its LDL^T
 * starts in a helper thread at their midpoint, with the iteration's ordering.  Accurate: a
 * Ritz value theta with operator residual r = ||Bc y|| lies within r^2 / d of an eigenvalue
 * of Op, d its distance to the rest of the spectrum (the Kato-Temple bound; Parlett, The
 * Symmetric Eigenvalue Problem, 1998, §11.7), d estimated by the neighbouring Ritz values;
 * both bounds must be <= 2 % of the gap between the two.  Every lower position must have
 * r <= 1e-3 theta_1 (an eigenvalue of Op within that of it: no position is a spurious
 * value).  Locked pairs count with r = 0.  The iteration goes on with one BLAS thread until
 * the count ends; the count becomes a proof only if the shift lies inside the final gap
 * (modal_finish) -- the placement is a guess, a wrong one costs the serial check.
 * (It replaced r <= 1e-6 theta_1 at every position, a threshold with no scale.  Measured:
 * both start at restart 2 on the main job and at 183 708 DOF / 300 modes; at restart 1 the
 * bounds were 1.0 and 14 gaps there, so no earlier start is possible.) */
static int lz_sturm_place(const lz *z, const double *td, const double *BY, int na, int c,
                          double *s)
{
    bl_modal_work *w = z->w;
    int tot = z->nlock + na, k = 0;
    if (c <= 0 || tot < c + 1) return 0;
    bl_modal_lam_idx *e = bl_malloc(w->ctx, sizeof *e * (size_t)tot);   /* idx: -1 locked */
    if (!e) return -1;
    for (int j = 0; j < z->nlock; j++) e[k++] = (bl_modal_lam_idx){w->sigma + 1.0 / z->th[j], -1};
    for (int i = 0; i < na; i++)
        if (td[i] > 0) e[k++] = (bl_modal_lam_idx){w->sigma + 1.0 / td[i], i};   /* else no
                                                       eigenvalue above sigma (yet) */
    qsort(e, (size_t)k, sizeof *e, bl_modal_cmp_lam);
    int ok = k > c;
    double r[2] = {0, 0}, th[2];
    for (int j = 0; ok && j <= c; j++) {
        double rj = e[j].idx < 0 ? 0 : cblas_dnrm2(z->b, BY + (size_t)e[j].idx * z->b, 1);
        ok = rj <= 1e-3 * z->th1;
        if (j >= c - 1) r[j - (c - 1)] = rj;
    }
    if (ok) {   /* theta of positions count - 1, count (0-based) and their outer neighbours */
        double lo = c >= 2 ? 1.0 / (e[c - 2].lam - w->sigma) : INFINITY;
        double hi = c + 1 < k ? 1.0 / (e[c + 1].lam - w->sigma) : 0.0;
        th[0] = 1.0 / (e[c - 1].lam - w->sigma);
        th[1] = 1.0 / (e[c].lam - w->sigma);
        double g = th[0] - th[1], d0 = fmin(lo - th[0], g), d1 = fmin(g, th[1] - hi);
        ok = e[c].lam - e[c - 1].lam > 1e-6 * fabs(e[c].lam) && g > 0 && d0 > 0 && d1 > 0 &&
             r[0] * r[0] / d0 <= 0.02 * g && r[1] * r[1] / d1 <= 0.02 * g;
        if (ok) *s = 0.5 * (e[c - 1].lam + e[c].lam);
        if (getenv("BL_MODAL_TRACE"))
            fprintf(stderr, "Sturm placement: Kato-Temple bounds %.3g, %.3g of the gap\n",
                    r[0] * r[0] / d0 / g, r[1] * r[1] / d1 / g);
    }
    bl_free(w->ctx, e);
    return ok;
}

static int lz_sturm_launch(lz *z, const double *td, const double *BY, int na)
{
    bl_modal_work *w = z->w;
    double s = 0;
    int ok = lz_sturm_place(z, td, BY, na, w->sturm_want, &s), st = BL_OK;
    if (ok < 0) return BL_ENOMEM;
    if (!ok) return BL_OK;
    const int *perm = w->L && w->L->Perm && (int)w->L->n == w->n ? w->L->Perm : NULL;
    st = bl_sturm_async_start(w->ctx, w->K, w->M, s, perm, &w->sturm_async);
    if (!st && w->sturm_async) {
        openblas_set_num_threads(1);   /* the other core(s) factor */
        if (getenv("BL_MODAL_TRACE"))
            fprintf(stderr, "Sturm LDL^T started beside the iteration at s = %.10g "
                    "(restart %d, %d solves)\n", s, w->stats->nrestart, w->stats->nsolve_cols);
    }
    w->sturm_want = 0;   /* one attempt: started, or (no thread here) after the iteration */
    return st;
}

/* Band run: (td, Y) from descending theta to descending |theta| (the eigenvalues nearest
 * the shift on both sides first); stable, so with theta > 0 nothing moves. */
static int lz_order_abs(bl_ctx *c, double *td, double *Y, int na)
{
    int neg = 0;
    while (neg < na && td[na - 1 - neg] < 0) neg++;   /* descending: negatives at the end */
    if (neg == 0) return BL_OK;
    int pos = na - neg, i = 0, j = na - 1, k = 0;   /* merge td[0..pos) and td[na-1..pos] */
    double *t2 = bl_malloc(c, sizeof(double) * (size_t)na);
    double *Y2 = t2 ? bl_malloc(c, sizeof(double) * (size_t)na * na) : NULL;
    if (!Y2) {
        bl_free(c, t2);
        return BL_ENOMEM;
    }
    while (k < na) {
        int takep = i < pos && (j < pos || td[i] >= -td[j]);
        int src = takep ? i++ : j--;
        t2[k] = td[src];
        memcpy(Y2 + (size_t)k * na, Y + (size_t)src * na, sizeof(double) * (size_t)na);
        k++;
    }
    memcpy(td, t2, sizeof(double) * (size_t)na);
    memcpy(Y, Y2, sizeof(double) * (size_t)na * na);
    bl_free(c, t2);
    bl_free(c, Y2);
    return BL_OK;
}

/* Band run: locked pairs plus the nconv leading new ones with lambda in [band_lo, band_hi). */
static int lz_band_held(const lz *z, const double *td, int nconv)
{
    int held = 0;
    for (int j = 0; j < z->nlock + nconv; j++) {
        double lam = z->w->sigma + 1.0 / (j < z->nlock ? z->th[j] : td[j - z->nlock]);
        held += lam >= z->band_lo && lam < z->band_hi;
    }
    return held;
}

/* Thick restart with locking.  Returns status; *done set when nev pairs are locked. */
static int lz_restart(lz *z, int nev, int keep_total, double tol, int *done)
{
    bl_modal_work *w = z->w;
    int na = z->ncur - z->nlock, b = z->b, m = z->mmax, n = z->n, nconv = 0;
    double t0 = bl_time_now();
    double *S = bl_malloc(w->ctx, sizeof(double) * ((size_t)na * na * 2 + (size_t)b * na + na));
    if (!S) return BL_ENOMEM;
    double *Y = S + (size_t)na * na, *BY = Y + (size_t)na * na, *td = BY + (size_t)b * na;
    lz_active_T(z, S);
    if (bl_modal_symeig_desc(S, na, td, Y) != 0) {
        bl_free(w->ctx, S);
        return bl_ctx_error(w->ctx, BL_EDIVERGE, "modal: dsyevr failed on the %dx%d projected "
                            "problem", na, na);
    }
    if (z->band && lz_order_abs(w->ctx, td, Y, na) != BL_OK) {
        bl_free(w->ctx, S);
        return BL_ENOMEM;
    }
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, b, na, na, 1.0,
                z->Bc + (size_t)z->nlock * b, b, Y, na, 0.0, BY, b);
    /* converged: ||Op x - theta x||_M = ||Bc y|| <= tol * theta_1 (theta_1 = ||Op||_M, the
     * largest theta): a relative-to-theta_i test would stall at roundoff for small theta_i */
    double th1 = fmax(z->nlock > 0 ? fabs(z->th[0]) : 0.0, na > 0 ? fabs(td[0]) : 0.0);
    if (th1 > z->th1) z->th1 = th1;
    while (nconv < na && cblas_dnrm2(b, BY + (size_t)nconv * b, 1) <= tol * z->th1) nconv++;
    int st = lz_sturm_launch(z, td, BY, na);
    if (st) {
        bl_free(w->ctx, S);
        return st;
    }
    int kk = keep_total - z->nlock;
    if (kk > m - b - z->nlock) kk = m - b - z->nlock;
    if (kk > na) kk = na;
    if (kk < nconv) kk = nconv;
    lz_rotate(z, Y, na, kk);
    st = lz_true_check(z, td, &nconv);
    if (st) {
        bl_free(w->ctx, S);
        return st;
    }
    *done = z->band ? lz_band_held(z, td, nconv) >= z->band_n : z->nlock + nconv >= nev;
    if (!*done && z->nlock + kk + b > m) {
        bl_free(w->ctx, S);
        return bl_ctx_error(w->ctx, BL_EINVAL, "modal: basis of %d columns too small for %d "
                            "modes (increase ncv)", m, nev);
    }
    memmove(z->V + (size_t)(z->nlock + kk) * n, z->V + (size_t)z->ncur * n,
            sizeof(double) * (size_t)b * n);
    for (int j = 0; j < z->nlock + kk; j++) memset(z->T + (size_t)j * m, 0, sizeof(double) * m);
    for (int i = 0; i < kk; i++) {
        z->th[z->nlock + i] = td[i];
        for (int r = 0; r < b; r++)
            z->Bc[r + (size_t)(z->nlock + i) * b] = i < nconv ? 0.0 : BY[r + (size_t)i * b];
    }
    for (int j = 0; j < z->nlock + kk; j++) z->T[j + (size_t)j * m] = z->th[j];
    for (int j = 0; j < z->nlock; j++) memset(z->Bc + (size_t)j * b, 0, sizeof(double) * b);
    z->ncur = z->nlock + kk;
    z->nlock += nconv;
    z->last_nconv = nconv;
    if (getenv("BL_MODAL_TRACE"))
        fprintf(stderr, "restart %d: na %d nconv %d nlock %d keep %d solves %d\n",
                w->stats->nrestart, na, nconv, z->nlock, kk, w->stats->nsolve_cols);
    bl_free(w->ctx, S);
    w->stats->t_rr += bl_time_now() - t0;
    w->stats->nrestart++;
    return BL_OK;
}

/* Would a thick restart now lock the remaining nev - nlock pairs?  Only the largest `need`
 * eigenpairs of the active projected operator are computed (dsyevr, index range) and the
 * locking test ||Bc y|| <= tol theta_1 of lz_restart applied to them.  Lets the last cycle
 * end as soon as it has done its work instead of filling the whole basis. */
static int lz_peek(lz *z, int nev, double tol, int *ready, int *nok)
{
    bl_modal_work *w = z->w;
    int na = z->ncur - z->nlock, need = nev - z->nlock, b = z->b, nf = 0;
    *ready = need <= 0;
    *nok = 0;
    if (need <= 0 || need > na || z->band) return BL_OK;   /* band: counts decide */
    double t0 = bl_time_now();
    size_t sz = (size_t)na * na + (size_t)na * need + (size_t)b * need + na;
    double *S = bl_malloc(w->ctx, sizeof(double) * sz);
    lapack_int *sup = bl_malloc(w->ctx, sizeof(lapack_int) * 2 * (size_t)need);
    if (!S || !sup) {
        bl_free(w->ctx, S);
        bl_free(w->ctx, sup);
        return BL_ENOMEM;
    }
    double *Y = S + (size_t)na * na, *BY = Y + (size_t)na * need, *ev = BY + (size_t)b * need;
    lz_active_T(z, S);
    lapack_int mf = 0;
    int info = LAPACKE_dsyevr(LAPACK_COL_MAJOR, 'V', 'I', 'U', na, S, na, 0, 0, na - need + 1,
                              na, 0.0, &mf, ev, Y, na, sup);
    nf = (int)mf;
    if (info == 0 && nf == need) {
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, b, need, na, 1.0,
                    z->Bc + (size_t)z->nlock * b, b, Y, na, 0.0, BY, b);
        double th1 = fmax(z->th1, fmax(z->nlock > 0 ? z->th[0] : 0.0, fabs(ev[need - 1])));
        int ok = 0;   /* ascending: the largest theta is the last column */
        while (ok < need && cblas_dnrm2(b, BY + (size_t)(need - 1 - ok) * b, 1) <= tol * th1) ok++;
        *ready = ok == need;
        *nok = ok;
    }
    bl_free(w->ctx, S);
    bl_free(w->ctx, sup);
    w->stats->t_rr += bl_time_now() - t0;
    return BL_OK;
}

/* Random start block pushed through Op once (so it lies in the range of Op: no components
 * along infinite eigenvalues of massless DOFs), then M-orthonormalized. */
static int lz_start(lz *z)
{
    int n = z->n, b = z->b, st;
    double sq[64], R[64 * 64];
    double *tmpb = z->V + (size_t)b * n;
    bl_modal_random(z->w, tmpb, n, b);
    if ((st = bl_modal_opinv(z->w, tmpb, z->V, b)) != 0) return st;
    memset(z->Hc, 0, sizeof(double) * (size_t)(z->mmax + b) * b);
    if ((st = lz_orth_pass(z, z->V, 0, b, sq)) != 0) return st;
    return lz_normalize(z, z->V, 0, b, sq, R);
}

/* Choose block size and basis size from nev and n. */
static void lz_sizes(const bl_modal_opts *o, int nev, int n, int *b, int *mmax)
{
    int bb = o->block > 0 ? o->block : (nev >= 128 ? 16 : nev >= 32 ? 8 : 4);
    if (bb > 64) bb = 64;
    int m = o->ncv > 0 ? o->ncv : nev + (nev > 4 * bb ? nev : 4 * bb);
    if (m < nev + 2 * bb) m = nev + 2 * bb;
    m = (m + bb - 1) / bb * bb;
    if (m + bb > n) m = (n - bb) / bb * bb;
    *b = bb;
    *mmax = m;
}

/* Run block Lanczos until nev pairs are locked (theta descending in z->th[0:nlock]).
 * start = 0 continues an earlier run (more pairs wanted). */
static int lz_run(lz *z, const bl_modal_opts *o, int nev, int start)
{
    bl_progress pr;
    int st, done = 0, maxr = o->maxrestart > 0 ? o->maxrestart : 200, stall = 0;
    int keep_total = nev + (z->mmax - nev - z->b) / 2;
    double tol = o->tol > 0 ? o->tol : 1e-13;
    if (start && (st = lz_start(z)) != 0) return st;
    bl_progress_begin(&pr, z->w->ctx, o->progress_out, "modal: block Lanczos", nev, "modes");
    for (int r = 0; !done; r++) {
        if (r > maxr) {
            bl_progress_end(&pr);
            return bl_ctx_error(z->w->ctx, BL_WNOCONV, "modal: only %d of %d modes converged "
                                "after %d restarts (tol %g)", z->nlock, nev, maxr, tol);
        }
        /* expand until the basis is full; once half the cycle is done or the pairs still
         * missing are few compared with what the last restart locked (pro rata of the cycle
         * done), check whether a restart would already finish (lz_peek).  A peek costs
         * O(na^3) whatever n, a block O(n): peek every `gap` blocks, gap >= 2 and at least
         * the number of blocks one peek costs (measured: on 61 731 DOF the peeks cost 1 s and
         * saved nothing, at 183 708 DOF they end the last cycle early) */
        int c0 = z->ncur, ready = 0, nb = 0, gap = 2;
        while (!ready && z->ncur + z->b <= z->mmax) {
            double tb = bl_time_now();
            if ((st = lz_expand(z)) != 0 || (st = bl_progress_update(&pr, z->nlock)) != 0) {
                bl_progress_end(&pr);
                return st;
            }
            tb = bl_time_now() - tb;
            /* a count beside the iteration that has ended gives its core back (the
             * iteration ran on one BLAS thread beside it) */
            if (z->w->sturm_async && bl_sturm_async_done(z->w->sturm_async))
                bl_modal_work_sturm_join(z->w);
            double f = (double)(z->ncur - c0) / (z->mmax - c0);
            if (++nb % gap == 0 && (f >= 0.5 || nev - z->nlock <= f * z->last_nconv)) {
                double tp = bl_time_now();
                int nok = 0;
                if ((st = lz_peek(z, nev, tol, &ready, &nok)) != 0) {
                    bl_progress_end(&pr);
                    return st;
                }
                tp = bl_time_now() - tp;
                gap = tb > 0 && tp / tb > 2 ? (int)ceil(tp / tb) : 2;
                /* and no sooner than a block per b pairs still short: pairs pass the test
                 * a few per block (main job, 300 modes: 10 peeks of the first cycle, 0.6 s,
                 * while 180 pairs were missing) */
                int shortb = (nev - z->nlock - nok) / z->b;
                if (shortb > gap) gap = shortb;
                nb = 0;
            }
        }
        int before = z->nlock;
        if ((st = lz_restart(z, nev, keep_total, tol, &done)) != 0) {
            bl_progress_end(&pr);
            return st;
        }
        /* stagnation: pairs pass the operator test (||Bc y|| at rounding level) but fail the
         * true residual, restart after restart -- a K whose stiff directions amplify the
         * vectors' rounding content (an Euler-Bernoulli beam of 240 elements: ||Kx - lambda
         * Mx|| / ||Kx|| ~ 1e-5 with ||Bc y|| ~ 1e-22 theta_1).  More Krylov steps cannot
         * help; purification (one Op application) does.  So after three restarts that lock
         * nothing, with purification on, lock on the operator test alone: the purification
         * then runs (the kept residuals exceed resid_tol) and the final residuals are
         * measured on the purified pairs. */
        stall = z->nlock > before ? 0 : stall + 1;
        if (stall >= 3 && o->purify && !z->accept_op) {
            z->accept_op = 1;
            if (getenv("BL_MODAL_TRACE")) fprintf(stderr, "stagnation: locking on the operator test\n");
        }
    }
    bl_progress_update(&pr, z->nlock);
    bl_progress_end(&pr);
    return BL_OK;
}

static int cmp_dbl_asc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* Number of pairs to return from nfound ascending lambdas: count, extended over a cluster of
 * equal eigenvalues (1e-8 relative) at the boundary.  -1 if the cluster reaches the end of
 * what was computed and more may exist (complete = 0). */
static int modal_nret(const double *lam, int nfound, int count, int complete)
{
    int r = count;
    while (r < nfound && fabs(lam[r] - lam[r - 1]) <= 1e-8 * fmax(fabs(lam[r]), 1e-300)) r++;
    if (r < nfound || complete) return r;
    return -1;
}

/* Would the locked pairs end inside a cluster of equal eigenvalues after `count`? */
static int lz_cluster_open(lz *z, int count)
{
    double *l = bl_malloc(z->w->ctx, sizeof(double) * (size_t)(z->nlock > 0 ? z->nlock : 1));
    if (!l) return -1;
    for (int j = 0; j < z->nlock; j++) l[j] = z->w->sigma + 1.0 / z->th[j];
    qsort(l, (size_t)z->nlock, sizeof(double), cmp_dbl_asc);
    int open = z->nlock < z->n && modal_nret(l, z->nlock, count, 0) < 0;
    bl_free(z->w->ctx, l);
    return open;
}

/* Quality figures measured on the way (by the locking test, lz_true_check) and reused for
 * the result: per-pair residuals and X^T M X - I of the nfound sorted pairs; res NULL = not
 * available (dense path, or the pairs were purified afterwards). */
typedef struct modal_q {
    double *res, *D;
    int nc;
} modal_q;

static void modal_q_free(bl_ctx *ctx, modal_q *q)
{
    bl_free(ctx, q->res);
    bl_free(ctx, q->D);
    memset(q, 0, sizeof *q);
}

/* The quality figures of the sorted locked pairs from what lz_true_check measured (order:
 * V column of each sorted pair). */
static int modal_q_from_lz(bl_modal_work *w, const lz *z, const int *order, int nf, modal_q *q)
{
    q->res = bl_malloc(w->ctx, sizeof(double) * (size_t)nf);
    q->D = bl_malloc(w->ctx, sizeof(double) * (size_t)nf * nf);
    q->nc = nf;
    if (!q->res || !q->D) return BL_ENOMEM;
    for (int j = 0; j < nf; j++) {
        q->res[j] = z->lres[order[j]];
        for (int i = 0; i < nf; i++) {
            int a = order[i] < order[j] ? order[i] : order[j];   /* lG holds row <= column */
            int b = order[i] < order[j] ? order[j] : order[i];
            q->D[i + (size_t)j * nf] = z->lG[a + (size_t)b * z->mmax] - (i == j ? 1.0 : 0.0);
        }
    }
    return BL_OK;
}

/* Purification when needed (o->purify 1) or always (2): when the locked pairs' true
 * residuals (*q, from the locking test) meet resid_tol and their M-orthogonality 1e-12, the
 * Op application (nf more solves) is skipped and *q is kept for the result. */
static int modal_purify_if_needed(bl_modal_work *w, const bl_modal_opts *o, int nf, double *lam,
                                  double *X, modal_q *q)
{
    double rtol = o->resid_tol > 0 ? o->resid_tol : 1e-9, oerr = 0, rmax = 0;
    for (int j = 0; j < nf; j++) {
        rmax = fmax(rmax, q->res[j]);
        for (int i = 0; i < nf; i++) oerr = fmax(oerr, fabs(q->D[i + (size_t)j * nf]));
    }
    if (getenv("BL_MODAL_TRACE")) {
        fprintf(stderr, "pre-purify rmax %.3e orth %.3e\n", rmax, oerr);
        for (int j = 0; j < nf; j++)
            if (q->res[j] > 0.3 * rtol)
                fprintf(stderr, "  pair %d lam %.6e resid %.3e\n", j, lam[j], q->res[j]);
    }
    if (o->purify == 0 || (o->purify == 1 && rmax <= rtol && oerr <= 1e-12)) return BL_OK;
    modal_q_free(w->ctx, q);
    w->stats->purified = 1;
    return bl_modal_purify(w, X, nf, lam);
}

/* Iterative path: fills *lam (ascending, nfound) and *X (n x nfound). */
static int modal_lanczos(bl_modal_work *w, const bl_modal_opts *o, int count, int nev,
                         const lz *band, int *nfound, double **lam, double **X, modal_q *q)
{
    lz z;
    memset(&z, 0, sizeof z);
    z.w = w;
    z.n = w->n;
    if (band) {   /* band run: nev sizes the basis, the counts end it */
        z.band = 1;
        z.band_n = band->band_n;
        z.band_lo = band->band_lo;
        z.band_hi = band->band_hi;
    }
    z.rtol = o->purify ? 1e-6 : o->resid_tol > 0 ? o->resid_tol : 1e-9;
    lz_sizes(o, nev + 8, w->n, &z.b, &z.mmax);
    if (z.mmax < nev + z.b)
        return bl_ctx_error(w->ctx, BL_EINVAL, "modal: %d modes need a basis larger than the %d "
                            "DOF allow; use fewer modes", nev, w->n);
    w->stats->block = z.b;
    int st = lz_alloc(&z), open = 0;
    if (!st && (st = bl_modal_work_block(w, z.b)) == 0) st = lz_run(&z, o, nev, 1);
    for (int ext = 0; !st && !band && (open = lz_cluster_open(&z, count)) > 0 && ext < 8; ext++) {
        nev = z.nlock + 4;   /* the count-th eigenvalue's cluster is not closed yet */
        if (nev + z.b > z.mmax) break;
        st = lz_run(&z, o, nev, 0);
    }
    if (!st && open < 0) st = BL_ENOMEM;
    int *order = st ? NULL : bl_malloc(w->ctx, sizeof(int) * (size_t)(z.nlock > 0 ? z.nlock : 1));
    if (!st && !order) st = BL_ENOMEM;
    /* a Sturm count still running beside ends before the sorted copies of the pairs are
     * made: its MUMPS workspace and those copies never coexist (183 708 DOF / 300 modes:
     * peak 4.23 GB when the count ended 0.4 s after the iteration, 3.80 GB otherwise) */
    double tw = bl_time_now();
    bl_modal_work_sturm_join(w);
    w->stats->t_sturm += bl_time_now() - tw;
    if (!st) st = bl_modal_sort_ritz(w, z.V, z.th, z.nlock, nfound, lam, X, order);
    if (!st) st = modal_q_from_lz(w, &z, order, *nfound, q);
    bl_free(w->ctx, order);
    lz_free(&z);
    if (!st) st = modal_purify_if_needed(w, o, *nfound, *lam, *X, q);
    return st;
}

/* ------------------------------------------------------------------ driver ---- */

static int modal_check_input(bl_ctx *ctx, cholmod_sparse *K, cholmod_sparse *M,
                             const bl_modal_opts *o)
{
    if (!K || !M)
        return bl_ctx_error(ctx, BL_EINVAL, "modal: K or M is NULL");
    if (K->nrow != K->ncol || M->nrow != M->ncol || K->nrow != M->nrow || K->nrow == 0)
        return bl_ctx_error(ctx, BL_EINVAL, "modal: K (%zux%zu) and M (%zux%zu) must be square, "
                            "non-empty and of equal size", K->nrow, K->ncol, M->nrow, M->ncol);
    if (K->stype == 0 || M->stype == 0 || K->xtype != CHOLMOD_REAL || M->xtype != CHOLMOD_REAL)
        return bl_ctx_error(ctx, BL_EINVAL, "modal: K and M must be real symmetric CHOLMOD "
                            "matrices (stype != 0)");
    if (K->itype != CHOLMOD_INT || M->itype != CHOLMOD_INT || K->dtype != CHOLMOD_DOUBLE ||
        M->dtype != CHOLMOD_DOUBLE)
        return bl_ctx_error(ctx, BL_EINVAL, "modal: K and M must use int indices and double "
                            "values (the cholmod_* API, not cholmod_l_*)");
    long n = (long)K->nrow;
    if (o->count < 0 || (o->count == 0 && !(o->fmax > 0)))
        return bl_ctx_error(ctx, BL_EINVAL, "modal: count must be > 0 (got %d), or 0 with a "
                            "frequency range fmax > 0", o->count);
    if (o->count > n)
        return bl_ctx_error(ctx, BL_EINVAL, "modal: count = %d exceeds the number of DOF (%ld)",
                            o->count, n);
    if (o->count == 0 && (o->fmin < 0 || o->fmin >= o->fmax || !isfinite(o->fmax)))
        return bl_ctx_error(ctx, BL_EINVAL, "modal: bad frequency range [%g, %g] Hz", o->fmin,
                            o->fmax);
    if (o->band > 0 && (o->count != 0 || !(o->fmin > 0) || o->nenrich > 0 || o->shift_set))
        return bl_ctx_error(ctx, BL_EINVAL, "modal: band = 1 needs a range solve with fmin > 0 "
                            "and neither static corrections (enrich) nor a shift (it places "
                            "its own shift inside the range)");
    if (o->band > 0 && !bl_sturm_have_mumps())
        return bl_ctx_error(ctx, BL_EUNSUP, "modal: band = 1 needs MUMPS (the LDL^T of the "
                            "indefinite K - sigma M); ballast was built without it");
    if (o->shift_set && !isfinite(o->shift))
        return bl_ctx_error(ctx, BL_EINVAL, "modal: shift must be finite");
    if (o->block < 0 || o->block > 64 || o->ncv < 0 || o->tol < 0)
        return bl_ctx_error(ctx, BL_EINVAL, "modal: block must be in [0,64], ncv >= 0, "
                            "tol >= 0");
    for (int i = 0; i < o->nenrich; i++)
        if (!o->enrich || o->enrich[i] < 0 || o->enrich[i] >= n)
            return bl_ctx_error(ctx, BL_EINVAL, "modal: enrichment DOF %d (entry %d) out of "
                                "range [0,%ld)", o->enrich ? o->enrich[i] : -1, i + 1, n);
    return BL_OK;
}

static int modal_compute(bl_modal_work *w, const bl_modal_opts *o, int count, int *nfound,
                         double **lam, double **X, int *nret, modal_q *q)
{
    int st, dense = w->n <= BL_MODAL_DENSE_MAX;
    if (dense) st = bl_modal_dense(w, count, nfound, lam, X);
    else st = modal_lanczos(w, o, count, count < w->n ? count + 1 : count, NULL, nfound, lam, X,
                            q);
    if (st) return st;
    if (*nfound < count)
        return bl_ctx_error(w->ctx, BL_EINVAL, "modal: only %d finite eigenvalues exist (M is "
                            "singular on the other DOF), %d requested", *nfound, count);
    *nret = modal_nret(*lam, *nfound, count, dense || *nfound == w->n);
    if (*nret < 0)
        return bl_ctx_error(w->ctx, BL_WNOCONV, "modal: a cluster of equal eigenvalues at mode "
                            "%d did not end within the %d computed modes", count, *nfound);
    return BL_OK;
}

/* Pack the first nret (from index first) of the sorted pairs into a modes object. */
static int modal_pack(bl_modal_work *w, const bl_modal_opts *o, const double *lam,
                      const double *X, int first, int nret, const modal_q *q, bl_modes **out)
{
    int st = bl_modes_new(w->ctx, w->n, nret - first, 0, out);
    if (st) return st;
    bl_modes *m = *out;
    for (int j = first; j < nret; j++) {
        m->lambda[j - first] = lam[j];
        memcpy(m->phi + (size_t)(j - first) * w->n, X + (size_t)j * w->n,
               sizeof(double) * w->n);
    }
    if (q->res) {   /* figures measured before (no purification needed): the returned subset */
        double e = 0;
        for (int j = first; j < nret; j++) {
            m->resid[j - first] = q->res[j];
            for (int i = first; i < nret; i++) e = fmax(e, fabs(q->D[i + (size_t)j * q->nc]));
        }
        m->orth_err = e;
    }
    bl_modes_update_freq(m);
    m->shift = w->sigma;
    m->fingerprint = o->fingerprint;
    return BL_OK;
}

/* Sturm check of the first nret pairs (range mode: including those below fmin) and the
 * range filter; builds *out. */
static int modal_finish(bl_modal_work *w, const bl_modal_opts *o, cholmod_sparse *K,
                        cholmod_sparse *M, const double *lam, const double *X, int nfound,
                        int nret, const modal_q *q, bl_modes **out)
{
    int st = modal_pack(w, o, lam, X, 0, nret, q, out);
    if (st) return st;
    if (o->sturm && nret > 0 && w->range_n >= 0) {
        /* range mode: the inertia at s = (2 pi fmax)^2 that gave the count already proves
         * completeness when exactly that many computed pairs lie below s (each pair is a
         * converged eigenpair, M-orthogonal to the others) -- no second factorization */
        int held = 0;
        for (int j = 0; j < nfound; j++) held += lam[j] < w->range_s;
        st = bl_modal_sturm_verdict(w->ctx, *out, w->range_s, w->range_n, held);
        if (st) {
            bl_modes_free(out);
            return st;
        }
    } else if (o->sturm && nret > 0) {
        double t0 = bl_time_now();
        int proved = 0;
        /* the count made beside the iteration (joined in modal_lanczos before the pairs were
         * sorted) proves completeness when its shift lies inside the final gap (lam
         * ascending: lam[nret - 1] is the last returned, lam[nret] the next computed);
         * otherwise, or when it failed, the serial check at mid-gap decides */
        if (w->sturm_have && w->sturm_status == BL_OK && nret < nfound &&
            bl_modal_sturm_shift_ok(lam[nret - 1], lam[nret], w->sturm_s) &&
            w->sturm_cnt == nret) {
            st = bl_modal_sturm_verdict(w->ctx, *out, w->sturm_s, w->sturm_cnt, nret);
            proved = 1;
        }
        if (!proved) {
            const int *perm = w->L && w->L->Perm && w->L->n == K->nrow ? w->L->Perm : NULL;
            st = bl_modal_check_complete_perm(w->ctx, w->cc, K, M, *out,
                                              nret < nfound ? lam[nret] : -1, perm);
            w->stats->nsturm++;
        }
        w->stats->t_sturm += bl_time_now() - t0;
        if (st) {
            bl_modes_free(out);
            return st;
        }
    }
    if (o->count == 0 && o->fmin > 0) {
        double lmin = pow(2 * M_PI * o->fmin, 2);
        int first = 0;
        while (first < nret && lam[first] < lmin) first++;
        bl_modes *r = NULL;
        if ((st = modal_pack(w, o, lam, X, first, nret, q, &r)) != 0) {
            bl_modes_free(out);
            return st;
        }
        r->sturm_count = (*out)->sturm_count;
        r->sturm_shift = (*out)->sturm_shift;
        bl_modes_free(out);
        *out = r;
    }
    return BL_OK;
}

/* Range mode: the number of eigenvalues below (2 pi fmax)^2 by inertia. */
/* *count = the eigenvalues below s by one inertia factorization, timed in the stats. */
static int modal_inertia(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M, double s,
                         int *count)
{
    double t0 = bl_time_now();
    int st = bl_sturm_count(w->ctx, w->cc, K, M, s, count, NULL);
    w->stats->t_sturm += bl_time_now() - t0;
    w->stats->nsturm++;
    return st;
}

static int modal_range_count(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M,
                             const bl_modal_opts *o, int *count)
{
    double s = pow(2 * M_PI * o->fmax, 2);
    int st = modal_inertia(w, K, M, s, count);
    if (!st) {
        w->range_s = s;
        w->range_n = *count;
    }
    return st;
}

/* Band solve (count = 0 with fmin > 0): the eigenvalues in [lambda_a, lambda_b) with the
 * shift inside the band instead of below the spectrum -- spectrum slicing with one slice
 * (Ericsson & Ruhe 1980 §4; Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15, 1994, the
 * shifted block Lanczos of ANSYS and NASTRAN).  With sigma at the band's middle, Op =
 * (K - sigma M)^{-1} M has theta = 1/(lambda - sigma) and the band is exactly the
 * eigenvalues with |theta| >= 2 / (lambda_b - lambda_a): the run orders Ritz pairs by |theta|
 * and converges the band first, where from sigma = 0 every eigenvalue below the band would
 * be computed and thrown away.  K - sigma M is indefinite: its LDL^T is MUMPS's
 * (mumps_ldl.c), factors kept for the block solves.  Completeness without an extra check:
 * nu(lambda_b) (the range count, made already) - nu(lambda_a) (one inertia factorization)
 * eigenvalues lie in the band; the run stops when that many converged, M-orthonormal pairs
 * lie in it -- a proof, the same one the range solve uses -- and the inertia of the shift's
 * own factorization splits it: nu(sigma) - nu(lambda_a) of them below sigma.
 * When: opts.band = 1, or auto (0) when lambda_a >= lambda_b / 2 (fmin >= fmax / sqrt 2:
 * then at least a third of the eigenvalues below fmax of a 3D solid, nu ~ f^3, lie below the
 * band), MUMPS is there, no static corrections (they need sigma = 0) and no user shift. */
static int modal_band_wanted(const bl_modal_work *w, const bl_modal_opts *o)
{
    if (o->count != 0 || !(o->fmin > 0) || o->band < 0 || o->nenrich > 0 || o->shift_set ||
        w->n <= BL_MODAL_DENSE_MAX || !bl_sturm_have_mumps())
        return 0;
    return o->band > 0 || o->fmin >= o->fmax / sqrt(2.0);
}

static int modal_band_empty(bl_modal_work *w, const bl_modal_opts *o, double la, double lb,
                            int nb, bl_modes **out)
{
    int st = bl_modes_new(w->ctx, w->n, 0, 0, out);
    if (!st) {
        (*out)->shift = 0.5 * (la + lb);
        (*out)->sturm_count = nb;
        (*out)->sturm_shift = lb;
        (*out)->fingerprint = o->fingerprint;
    }
    return st;
}

static int modal_band(bl_modal_work *w, cholmod_sparse *K, const bl_modal_opts *o, modal_q *q,
                      bl_modes **out)
{
    double la = pow(2 * M_PI * o->fmin, 2), lb = w->range_s;
    int nb = w->range_n, nsig = 0, nfound = 0, st;
    w->sigma = 0.5 * (la + lb);
    w->stats->band = 1;
    double tf = bl_time_now();
    cholmod_sparse *A = bl_modal_shifted(w->cc, K, w->M, w->sigma);
    if (!A)
        return bl_ctx_error(w->ctx, BL_ENOMEM, "modal: forming K - sigma M failed: %s",
                            bl_cholmod_why(w->cc));
    bl_progress pr;
    bl_progress_begin(&pr, w->ctx, o->progress_out, "modal: factorize K - sigma M (LDL^T, shift "
                      "in the band)", 0, "");
    st = bl_ldl_factor(w->ctx, A, w->sigma, NULL, 1, &w->F, &nsig);
    bl_progress_end(&pr);
    cholmod_free_sparse(&A, w->cc);
    w->stats->t_factor += bl_time_now() - tf;
    if (st) return st;
    if (nsig > nb)
        return bl_ctx_error(w->ctx, BL_ESTATE, "modal: inertia counts disagree: %d eigenvalues "
                            "below the shift %.6g Hz but %d below %.6g Hz", nsig,
                            sqrt(w->sigma) / (2 * M_PI), nb, o->fmax);
    if ((st = bl_ctx_check_interrupt(w->ctx, "the factorization of K - sigma M")) != 0) return st;
    /* nu(lambda_a), now: not beside the run -- two MUMPS instances must never run at once
     * (its Fortran modules keep global state; two factorizations in two threads crashed in
     * DMUMPS_LOAD_INIT), and the run's block solves are MUMPS solves */
    int na = 0;
    if ((st = modal_inertia(w, K, w->M, la, &na)) != 0) return st;
    if (nsig < na)   /* (nsig <= nb was checked) */
        return bl_ctx_error(w->ctx, BL_ESTATE, "modal: inertia counts disagree: %d below "
                            "%.6g Hz, %d below the shift, %d below %.6g Hz", na, o->fmin, nsig,
                            nb, o->fmax);
    if (nb == na) return modal_band_empty(w, o, la, lb, nb, out);
    lz band = {0};
    band.band_n = nb - na;
    band.band_lo = la;
    band.band_hi = lb;
    int N = band.band_n, nev = N + (N / 4 > 4 ? N / 4 : 4);   /* the basis: pairs just
                                                           outside the band converge too */
    if (nev > w->n - 1) nev = w->n - 1;
    {   /* the memory limit, as for a count solve: the factor is made, the basis not yet */
        int b = 0, mmax = 0;
        lz_sizes(o, nev + 8, w->n, &b, &mmax);
        w->est_cols = mmax + 9 * b + 2 * (nev + 1);
        if ((st = bl_modal_memory_check(w, bl_ldl_nnz(w->F))) != 0) return st;
    }
    double *lam = NULL, *X = NULL;
    st = modal_lanczos(w, o, N, nev, &band, &nfound, &lam, &X, q);
    int first = 0, end = 0, below = 0;
    if (!st) {
        while (first < nfound && lam[first] < la) first++;
        end = first;
        while (end < nfound && lam[end] < lb) below += lam[end++] < w->sigma;
        if (end - first != N || below != nsig - na)
            st = bl_ctx_error(w->ctx, BL_ESTATE, "Sturm check: %d eigenvalues lie in [%.6g, "
                              "%.6g) Hz (%d below the shift, by inertia) but the band run holds "
                              "%d (%d below it)", N, o->fmin, o->fmax, nsig - na, end - first,
                              below);
    }
    /* the figures are measured afresh on the returned pairs (modal_solve_body): the locking
     * test measured X^T M X over one triangle in basis order, and here (|theta| order) that
     * is not the result's upper triangle -- equal up to rounding, but not the same figure */
    modal_q_free(w->ctx, q);
    if (!st) st = modal_pack(w, o, lam, X, first, end, q, out);
    if (!st) {
        (*out)->sturm_count = nb;   /* nb eigenvalues below lambda_b: na + the band's N */
        (*out)->sturm_shift = lb;
    }
    bl_free(w->ctx, lam);
    bl_free(w->ctx, X);
    return st;
}

static void modal_stats_publish(bl_ctx *ctx, const bl_modal_stats *s)
{
    bl_ctx_stat_set(ctx, "modal.t_factor", s->t_factor);
    bl_ctx_stat_set(ctx, "modal.t_solve", s->t_solve);
    bl_ctx_stat_set(ctx, "modal.t_orth", s->t_orth);
    bl_ctx_stat_set(ctx, "modal.t_rr", s->t_rr);
    bl_ctx_stat_set(ctx, "modal.t_sturm", s->t_sturm);
    bl_ctx_stat_set(ctx, "modal.t_total", s->t_total);
    bl_ctx_stat_set(ctx, "modal.nsolve_cols", s->nsolve_cols);
    bl_ctx_stat_set(ctx, "modal.nrestart", s->nrestart);
    bl_ctx_stat_set(ctx, "modal.t_mmul", s->t_mmul);
    bl_ctx_stat_set(ctx, "modal.t_resid", s->t_resid);
    bl_ctx_stat_set(ctx, "modal.nmmul_cols", s->nmmul_cols);
    bl_ctx_stat_set(ctx, "modal.nsturm", s->nsturm);
    bl_ctx_stat_set(ctx, "modal.threads", s->threads);
    bl_ctx_stat_set(ctx, "modal.t_sturm_beside", s->t_sturm_beside);
}

/* One line that says where the time went (unless ctx is quiet): every phase of
 * bl_modal_stats, so a user sees it without asking for modes.stats. */
static void modal_stats_line(bl_ctx *ctx, FILE *out, const bl_modes *m, const bl_modal_stats *s)
{
    if (ctx->quiet) return;
    char beside[64] = "", band[80] = "";
    if (s->t_sturm_beside > 0)
        snprintf(beside, sizeof beside, ", %.2f s of it beside the iteration", s->t_sturm_beside);
    if (s->band)
        snprintf(band, sizeof band, "; shift inside the band at %.6g Hz (MUMPS LDL^T)",
                 m->shift > 0 ? sqrt(m->shift) / (2 * M_PI) : 0.0);
    fprintf(out ? out : stderr, "modal: %d modes in %.2f s (%d threads): factor %.2f s, %d "
            "right-hand sides %.2f s (%.2f per mode), products %.2f s, orthogonalization "
            "%.2f s, Rayleigh-Ritz %.2f s, residuals %.2f s, Sturm %.2f s (%d LDL^T%s)%s\n",
            m->nmodes, s->t_total, s->threads, s->t_factor, s->nsolve_cols, s->t_solve,
            m->nmodes > 0 ? (double)s->nsolve_cols / m->nmodes : 0.0, s->t_mmul, s->t_orth,
            s->t_rr, s->t_resid, s->t_sturm, s->nsturm, beside, band);
}

static int modal_truncation_hook(bl_modal_work *w, const bl_modal_opts *o, bl_modes *m)
{
    if (!o->trunc_F || !o->trunc_out)
        return bl_ctx_error(w->ctx, BL_EINVAL, "modal: trunc_nf > 0 needs trunc_F and trunc_out");
    if (w->sigma != 0) {
        for (int i = 0; i < 3 * o->trunc_nf; i++) o->trunc_out[i] = NAN;
        return BL_OK;
    }
    return bl_modal_truncation_work(w, m, o->trunc_F, o->trunc_nf, o->trunc_out);
}

static int modal_solve_body(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M,
                            const bl_modal_opts *o, bl_modes **out)
{
    double *lam = NULL, *X = NULL;
    int nfound = 0, nret = 0, count = o->count, st = 0, have_q;
    modal_q q = {0};
    if (count == 0) {
        if ((st = modal_range_count(w, K, M, o, &count)) != 0) return st;
        if (count == 0) {
            if ((st = bl_modes_new(w->ctx, w->n, 0, 0, out)) == 0) {
                (*out)->shift = w->sigma;
                (*out)->fingerprint = o->fingerprint;
            }
            return st;
        }
    }
    if (modal_band_wanted(w, o)) {   /* its own factorization, counts and proof */
        st = modal_band(w, K, o, &q, out);
    } else {
        if (w->n <= BL_MODAL_DENSE_MAX) w->est_cols = 3 * w->n;
        else {   /* the Lanczos basis and its blocks, the sorted pairs and the modes' copy */
            int b = 0, mmax = 0;
            lz_sizes(o, count + 9, w->n, &b, &mmax);
            w->est_cols = mmax + 9 * b + 2 * (count + 1) + o->nenrich;
        }
        if ((st = bl_modal_work_factor(w, K, M, o->progress_out)) != 0) return st;
        /* the Sturm LDL^T beside the iteration: count solves on the Lanczos path, with a
         * second core (or asked for) */
        if (o->sturm && w->range_n < 0 && w->n > BL_MODAL_DENSE_MAX && count < w->n &&
            (o->sturm_beside > 0 || (o->sturm_beside == 0 && w->stats->threads >= 2)))
            w->sturm_want = count;
        if ((st = modal_compute(w, o, count, &nfound, &lam, &X, &nret, &q)) == 0)
            st = modal_finish(w, o, K, M, lam, X, nfound, nret, &q, out);
    }
    have_q = q.res != NULL;   /* the modes' figures are measured: only enrichment's left */
    /* *out holds copies of the pairs: release them before the enrichment's n x k blocks
     * (the peak memory of a large enriched solve) */
    modal_q_free(w->ctx, &q);
    bl_free(w->ctx, lam);
    bl_free(w->ctx, X);
    if (!st && o->nenrich > 0) st = bl_modal_enrich_work(w, K, M, o->enrich, o->nenrich, out);
    if (!st && o->trunc_nf > 0)   /* truncation check with this factorization (sigma = 0;
                                      a band's sigma inside it: the outputs become NAN) */
        st = modal_truncation_hook(w, o, *out);
    if (!st && (!have_q || o->nenrich > 0)) {
        double t0 = bl_time_now();
        st = bl_modal_residuals_from(w->ctx, w->cc, K, M, *out, have_q ? (*out)->nmodes : 0);
        w->stats->t_resid += bl_time_now() - t0;
    }
    if (st) bl_modes_free(out);
    return st;
}

int bl_modal_solve(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                   const bl_modal_opts *o, bl_modes **out, bl_modal_stats *stats)
{
    bl_modal_stats local;
    bl_modal_work w;
    *out = NULL;
    int st = modal_check_input(ctx, K, M, o);
    if (st) return st;
    if (!stats) stats = &local;
    memset(stats, 0, sizeof *stats);
    stats->threads = openblas_get_num_threads();
    double t0 = bl_time_now();
    bl_modal_work_init(&w, ctx, cc, (int)K->nrow, o->shift_set ? o->shift : 0.0, stats);
    w.K = K;
    st = bl_modal_work_set_mass(&w, M);
    if (st) return st;
    /* CHOLMOD's Common workspace (Flag/Head/Iwork) can be left inconsistent by a failed or
     * "recovered" allocation inside an earlier call on the same cholmod_common; a solve
     * then never converged (failure injection, tests/c/test_fault_inject.c).  Start each
     * solve with it dropped: it is reallocated on demand, O(n), negligible here. */
    cholmod_free_work(cc);
    st = modal_solve_body(&w, K, M, o, out);
    bl_modal_work_free(&w);
    if (st) cholmod_free_work(cc);
    stats->t_total = bl_time_now() - t0;
    bl_ctx_stat_get(ctx, "modal.sturm_min_pivot", &stats->sturm_min_pivot);
    modal_stats_publish(ctx, stats);
    if (!st) modal_stats_line(ctx, o->progress_out, *out, stats);
    return st;
}
