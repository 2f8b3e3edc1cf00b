/*
 * sn_solve.h -- block solves A X = B with a CHOLMOD supernodal LL^T factor, right-hand sides
 * in rows of 8 or 16 (AVX-512 kernels).  cholmod_solve2 hands each supernode to BLAS (dtrsm,
 * dgemm), which packs the supernode's block of L before every call: with 16 right-hand sides
 * the packing costs about as much as the arithmetic.  Here the right-hand sides are gathered
 * into row-major rows (16 doubles, two cache lines per row of the factor), and each entry of
 * L is read once per pass straight from the factor into a register-blocked kernel.
 * docs/theory/modal.md §3 "Block solves".
 */
#ifndef BL_SN_SOLVE_H
#define BL_SN_SOLVE_H

#include <cholmod.h>

/* 1 when the CPU has AVX-512F (and the OS saves its registers) and BL_AVX512 is not "0" in
 * the environment: the diagnostic switch back to CHOLMOD's solves and products (this file and
 * sym_spmm.h). */
int bl_avx512_ok(void);

/* 1 when bl_sn_solve can take L: a real double supernodal LL^T factor with int indices, and
 * bl_avx512_ok(). */
int bl_sn_solve_ok(const cholmod_factor *L);

/* Doubles of scratch bl_sn_solve needs: n x 16. */
size_t bl_sn_solve_work(size_t n);

/* Y = A^{-1} B for k right-hand sides (n x k, column-major, leading dimension n; Y may be B),
 * A = P^T L L^T P, on the calling thread.  work: bl_sn_solve_work(n) doubles.  Returns 0, or
 * -1 when L is not taken (bl_sn_solve_ok; nothing written then: the caller falls back).
 * (Two threads, 8 columns each, were measured 1.3x faster alone but slower inside the modal
 * solver, where OpenBLAS's idle threads spin on the second core: docs/theory/modal.md §3.) */
int bl_sn_solve(const cholmod_factor *L, const double *B, double *Y, int k, double *work);

/* Row-major copies of a block for these kernels (also sym_spmm.c): Z (n rows of S doubles)
 * = rows P[0..n) of the n x nb column-major B, padded with S - nb zero columns (P NULL: the
 * identity); and the way back, Y[P[k], q] = Z[k, q] for q < nb.  Copied in tiles of rows, so
 * the column reads and the row writes both stay within a few pages. */
void bl_rows_gather(const double *B, size_t n, int nb, const int *P, double *Z, int S);
void bl_rows_scatter(const double *Z, int S, size_t n, int nb, const int *P, double *Y);

#endif
