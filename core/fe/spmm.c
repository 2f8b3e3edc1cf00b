/*
 * spmm.c -- Y = A X for a symmetric sparse A stored as one triangle (see spmm.h).
 */
#include "spmm.h"

#include <cblas.h>
#include <pthread.h>
#include <string.h>

#define SPMM_MAXT 64

size_t bl_spmm_work_size(int n, int k) { return 2 * (size_t)n * (size_t)k; }

/* The BLAS's thread count (OPENBLAS_NUM_THREADS, else every core): one knob for both. */
int bl_spmm_threads(void)
{
    int t = openblas_get_num_threads();
    return t < 1 ? 1 : t > SPMM_MAXT ? SPMM_MAXT : t;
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

typedef struct spmm_job {
    const cholmod_sparse *A;
    const double *X;
    double *Y, *work;
    int k, c0, c1;
} spmm_job;

static void *spmm_run(void *arg)
{
    spmm_job *j = arg;
    size_t n = j->A->nrow;
    spmm_panel(j->A, j->X, j->Y, j->c0, j->c1 - j->c0, j->work + (size_t)j->c0 * n,
               j->work + n * (size_t)j->k + (size_t)j->c0 * n);
    return NULL;
}

/* Fork-join with plain POSIX threads, created per call (tens of microseconds against
 * milliseconds of work): no idle threads left spinning beside the BLAS's own, which an OpenMP
 * runtime's active wait does and which halved the speed of the block solves in between. */
void bl_spmm_sym(const cholmod_sparse *A, const double *X, double *Y, int k, double *work)
{
    int nt = bl_spmm_threads();
    if (nt > k) nt = k;
    if ((double)A->nzmax * k < 5e4) nt = 1;   /* too small to pay for a thread */
    if (nt < 1) nt = 1;
    spmm_job job[SPMM_MAXT];
    pthread_t th[SPMM_MAXT];
    int started[SPMM_MAXT] = {0};
    for (int t = 0; t < nt; t++) {
        job[t] = (spmm_job){A, X, Y, work, k, (int)((long)k * t / nt),
                            (int)((long)k * (t + 1) / nt)};
        if (t > 0) started[t] = pthread_create(&th[t], NULL, spmm_run, &job[t]) == 0;
    }
    spmm_run(&job[0]);
    for (int t = 1; t < nt; t++) {
        if (started[t]) pthread_join(th[t], NULL);
        else spmm_run(&job[t]);   /* no thread (resources): this one does the panel */
    }
}
