/*
 * sym_spmm.h -- Y = A X for a symmetric sparse A stored by its upper triangle (CHOLMOD
 * stype > 0, the assembly's K and M) and a block X of 8 or 16 columns at a time, with
 * AVX-512 kernels on row-major copies of the block: A is read once per block of 16 columns
 * (cholmod_sdmult reads it once per 4) and every entry a_ij (i < j) updates both rows i and
 * j with two registers each.  docs/theory/modal.md §3 "Sparse products".
 */
#ifndef BL_SYM_SPMM_H
#define BL_SYM_SPMM_H

#include <cholmod.h>

/* 1 when bl_sym_spmm can take A: square, real double, int indices, packed, stype > 0, and
 * bl_avx512_ok() (sn_solve.h). */
int bl_sym_spmm_ok(const cholmod_sparse *A);

/* Doubles of scratch bl_sym_spmm needs: 2 n x 16. */
size_t bl_sym_spmm_work(size_t n);

/* Y = A X for k columns (n x k, column-major, leading dimension n; Y must not overlap X), on
 * the calling thread.  The sums run in the same order for A and for A with some stored zeros
 * removed, so both give the same bits.  work: bl_sym_spmm_work(n).  Returns 0, or -1 (A not
 * taken: nothing written, the caller falls back). */
int bl_sym_spmm(const cholmod_sparse *A, const double *X, double *Y, int k, double *work);

#endif
