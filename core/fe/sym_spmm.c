/*
 * sym_spmm.c -- Y = A X with A symmetric, stored by its upper triangle (sym_spmm.h).
 *
 * Column j of the stored triangle holds a_ij for i <= j (entries below the diagonal, if any,
 * are ignored, as cholmod_sdmult does for stype > 0).  With x_j, y_j the rows of the block:
 *   y_i += a_ij x_j  (i < j),   y_j += sum_{i <= j} a_ij x_i,
 * the second sum kept in registers for the whole column.  Rows are 8 W doubles (W = 1 or 2
 * AVX-512 registers): the block is copied into row-major rows first and back after.
 * An exactly zero a_ij changes no bit of y (y + 0 x = y for finite x), so dropping stored
 * zeros leaves the result unchanged (modal_work.c bl_modal_work_set_mass relies on it).
 */
#include "sym_spmm.h"

#include <stdlib.h>
#include <string.h>

#include "sn_solve.h"

int bl_sym_spmm_ok(const cholmod_sparse *A)
{
    return A && A->nrow == A->ncol && A->stype > 0 && A->xtype == CHOLMOD_REAL &&
           A->dtype == CHOLMOD_DOUBLE && A->itype == CHOLMOD_INT && A->packed && A->x &&
           bl_avx512_ok();
}

size_t bl_sym_spmm_work(size_t n)
{
    return 2 * n * 16;
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define T512 __attribute__((target("avx512f")))

T512 static inline __attribute__((always_inline)) void
spmm_rows(const cholmod_sparse *A, const double *Xr, double *Yr, const int W)
{
    const int S = 8 * W, *Ap = A->p, *Ai = A->i;
    const double *Ax = A->x;
    size_t n = A->ncol;
    memset(Yr, 0, sizeof(double) * n * (size_t)S);
    for (size_t j = 0; j < n; j++) {
        const double *xj = Xr + j * S;
        __m512d xa = _mm512_loadu_pd(xj), xb = W == 2 ? _mm512_loadu_pd(xj + 8) : xa;
        __m512d aa = _mm512_setzero_pd(), ab = aa;
        for (int p = Ap[j]; p < Ap[j + 1]; p++) {
            size_t i = (size_t)Ai[p];
            if (i > j) continue;
            __m512d a = _mm512_set1_pd(Ax[p]);
            const double *xi = Xr + i * S;
            aa = _mm512_fmadd_pd(a, _mm512_loadu_pd(xi), aa);
            if (W == 2) ab = _mm512_fmadd_pd(a, _mm512_loadu_pd(xi + 8), ab);
            if (i == j) continue;
            double *yi = Yr + i * S;
            _mm512_storeu_pd(yi, _mm512_fmadd_pd(a, xa, _mm512_loadu_pd(yi)));
            if (W == 2) _mm512_storeu_pd(yi + 8, _mm512_fmadd_pd(a, xb, _mm512_loadu_pd(yi + 8)));
        }
        double *yj = Yr + j * S;
        _mm512_storeu_pd(yj, _mm512_add_pd(_mm512_loadu_pd(yj), aa));
        if (W == 2) _mm512_storeu_pd(yj + 8, _mm512_add_pd(_mm512_loadu_pd(yj + 8), ab));
    }
}

T512 static void spmm8(const cholmod_sparse *A, const double *Xr, double *Yr)
{
    spmm_rows(A, Xr, Yr, 1);
}

T512 static void spmm16(const cholmod_sparse *A, const double *Xr, double *Yr)
{
    spmm_rows(A, Xr, Yr, 2);
}

/* columns in chunks of 16 (of 8 when at most 8 are left), padded with zeros */
int bl_sym_spmm(const cholmod_sparse *A, const double *X, double *Y, int k, double *work)
{
    if (!bl_sym_spmm_ok(A)) return -1;
    size_t n = A->ncol;
    double *Xr = work, *Yr = work + n * 16;
    for (int c = 0; c < k;) {
        int m = k - c, S = m <= 8 ? 8 : 16, nb = m < S ? m : S;
        bl_rows_gather(X + (size_t)c * n, n, nb, NULL, Xr, S);
        if (S == 8) spmm8(A, Xr, Yr);
        else spmm16(A, Xr, Yr);
        bl_rows_scatter(Yr, S, n, nb, NULL, Y + (size_t)c * n);
        c += nb;
    }
    return 0;
}

#else

int bl_sym_spmm(const cholmod_sparse *A, const double *X, double *Y, int k, double *work)
{
    (void)A, (void)X, (void)Y, (void)k, (void)work;
    return -1;
}

#endif
