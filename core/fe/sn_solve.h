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

/* 1 when bl_sn_solve can take L: a real double supernodal LL^T factor with int indices, on a
 * CPU with AVX-512F (and the OS saving its registers), and BL_SN_SOLVE is not "0" in the
 * environment (the diagnostic switch back to cholmod_solve2). */
int bl_sn_solve_ok(const cholmod_factor *L);

/* Doubles of scratch bl_sn_solve needs: n x 16 per thread. */
size_t bl_sn_solve_work(size_t n, int nthreads);

/* Y = A^{-1} B for k right-hand sides (n x k, column-major, leading dimension n; Y may be B),
 * A = P^T L L^T P.  The columns are split over nthreads threads (1 or 2; each thread reads the
 * whole factor).  work: bl_sn_solve_work(n, nthreads) doubles.  Returns 0, or -1 when a
 * thread could not be started (nothing written then: the caller falls back). */
int bl_sn_solve(const cholmod_factor *L, const double *B, double *Y, int k, int nthreads,
                double *work);

#endif
