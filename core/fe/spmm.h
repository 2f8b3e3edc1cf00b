/*
 * spmm.h -- sparse symmetric matrix times a dense block, multi-threaded (POSIX threads).
 *
 * Y = A X for A symmetric, stored as one triangle in CHOLMOD compressed-column form
 * (stype != 0: upper or lower), and X, Y dense n x k column-major.  The k columns are split
 * among the threads (each thread owns whole output columns, so there is no write race); each
 * thread copies its columns of X into a row-major n x kc panel, so every stored entry a_ij
 * updates two contiguous kc-vectors (y_i += a_ij x_j and y_j += a_ij x_i): one pass over the
 * matrix per thread, vectorized over the columns.  Used by the modal solver for its M and K
 * products (docs/theory/modal.md §3.4), where cholmod_sdmult is single-threaded.
 */
#ifndef BL_SPMM_H
#define BL_SPMM_H

#include <stddef.h>
#include <cholmod.h>

/* Doubles of workspace bl_spmm_sym needs for n x k (2 n k). */
size_t bl_spmm_work_size(int n, int k);
/* Y = A X (Y must not alias X).  work: bl_spmm_work_size(n, k) doubles.  A must be square
 * n x n, real, int indices, stype != 0 (the caller checks). */
void bl_spmm_sym(const cholmod_sparse *A, const double *X, double *Y, int k, double *work);
/* Threads the kernel uses: the BLAS's (openblas_get_num_threads: OPENBLAS_NUM_THREADS, else
 * every core), so one setting governs all the solver's threads. */
int bl_spmm_threads(void);

#endif
