/*
 * spmm.c -- Y = A X for a symmetric sparse A stored as one triangle (see spmm.h).
 */
#include "spmm.h"

#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

size_t bl_spmm_work_size(int n, int k) { return 2 * (size_t)n * (size_t)k; }

int bl_spmm_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

/* One thread's panel: columns [c0, c0 + kc) of X -> Y via row-major xt, yt (n x kc). */
static void spmm_panel(const cholmod_sparse *A, const double *X, double *Y, int c0, int kc,
                       double *xt, double *yt)
{
    const int *Ap = A->p, *Ai = A->i;
    const double *Ax = A->x;
    size_t n = A->nrow;
    int up = A->stype > 0;   /* entries of the other triangle are ignored, as CHOLMOD does */
    for (int c = 0; c < kc; c++) {
        const double *xc = X + (size_t)(c0 + c) * n;
        for (size_t r = 0; r < n; r++) xt[r * kc + c] = xc[r];
    }
    memset(yt, 0, sizeof(double) * n * (size_t)kc);
    for (size_t j = 0; j < n; j++) {
        const double *xj = xt + j * kc;
        double *yj = yt + j * kc;
        for (int p = Ap[j]; p < Ap[j + 1]; p++) {
            size_t i = (size_t)Ai[p];
            if (up ? i > j : i < j) continue;
            double a = Ax[p];
            double *yi = yt + i * kc;
            const double *xi = xt + i * kc;
            if (i == j) {
                for (int c = 0; c < kc; c++) yj[c] += a * xj[c];
            } else {
                for (int c = 0; c < kc; c++) {
                    yi[c] += a * xj[c];
                    yj[c] += a * xi[c];
                }
            }
        }
    }
    for (int c = 0; c < kc; c++) {
        double *yc = Y + (size_t)(c0 + c) * n;
        for (size_t r = 0; r < n; r++) yc[r] = yt[r * kc + c];
    }
}

void bl_spmm_sym(const cholmod_sparse *A, const double *X, double *Y, int k, double *work)
{
    size_t n = A->nrow;
    int nt = bl_spmm_threads();
    if (nt > k) nt = k;
    if (nt < 1) nt = 1;
#ifdef _OPENMP
#pragma omp parallel for num_threads(nt) schedule(static, 1) if (nt > 1)
#endif
    for (int t = 0; t < nt; t++) {
        int c0 = (int)((long)k * t / nt), c1 = (int)((long)k * (t + 1) / nt);
        /* panel t's buffers start at column c0 of the 2 n k workspace halves */
        spmm_panel(A, X, Y, c0, c1 - c0, work + (size_t)c0 * n, work + n * (size_t)k +
                   (size_t)c0 * n);
    }
}
