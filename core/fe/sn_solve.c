/*
 * sn_solve.c -- block solves with a CHOLMOD supernodal LL^T factor (sn_solve.h).
 *
 * A = P^T L L^T P (CHOLMOD: L L^T = P A P^T, (P b)_k = b_{Perm[k]}), so X = A^{-1} B is
 *   Z = P B;  L Z' = Z (forward);  L^T Z'' = Z' (backward);  X = P^T Z''.
 * Supernode s holds columns k1 .. k1+nscol-1 of L as one dense column-major block of nsrow
 * rows (leading dimension nsrow): its first nscol rows are the lower triangle of the diagonal
 * block (rows k1 ..), the others the rows Ls[nscol .. nsrow-1] below it.
 *
 * Forward, supernode by supernode in order, in blocks of R rows i .. i+R-1 of the supernode:
 *   acc_r = sum_{k < min(i, nscol)} L(i+r, k) z_{k1+k}            (the kernel rows_kernel)
 *   rows on the diagonal block: z_{k1+i+r} = (z_{k1+i+r} - acc_r - sum_{i <= k < i+r} L z) / L_rr
 *   rows below it:              z_{Ls[i+r]} -= acc_r + sum_{i <= k < nscol} L(i+r, k) z_{k1+k}
 * Backward, supernodes in reverse, column blocks j .. j+R-1 from the last one:
 *   acc_c = sum_{i >= j+R} L(i, j+c) z_{Ls[i]}                      (the kernel cols_kernel)
 *   z_{k1+j+c} = (z_{k1+j+c} - acc_c - sum_{j+c < q < j+R} L(j+q, j+c) z_{k1+j+q}) / L(j+c, j+c),
 *   c from R-1 down to 0 (triangular substitution by rows and by columns: Golub & Van Loan,
 *   Matrix Computations, 4th ed., §3.1; the supernodal block form is that of CHOLMOD's
 *   cholmod_super_lsolve / cholmod_super_ltsolve, which hand the two parts to dtrsm / dgemm).
 * Each z is a row of 8 W doubles (W = 1 or 2 AVX-512 registers), so an update of one row by
 * one entry of L is W fused multiply-adds; a block keeps R W = 16 accumulators in registers
 * and reads each entry of L once per pass.  Partial blocks (at most one per supernode and
 * pass) take a plain loop.  Measured in docs/theory/modal.md §3.
 */
#include "sn_solve.h"

#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)
#define BL_SN_X86 1
#include <immintrin.h>
#define T512 __attribute__((target("avx512f")))
#endif

int bl_avx512_ok(void)
{
#ifdef BL_SN_X86
    const char *e = getenv("BL_AVX512");
    if (e && !strcmp(e, "0")) return 0;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
#else
    return 0;
#endif
}

int bl_sn_solve_ok(const cholmod_factor *L)
{
    return L && L->is_super && L->is_ll && L->xtype == CHOLMOD_REAL &&
           L->dtype == CHOLMOD_DOUBLE && L->itype == CHOLMOD_INT && L->x && L->s &&
           bl_avx512_ok();
}

#define TILE 64

void bl_rows_gather(const double *B, size_t n, int nb, const int *P, double *Z, int S)
{
    for (size_t r0 = 0; r0 < n; r0 += TILE) {
        size_t r1 = n - r0 < TILE ? n : r0 + TILE;
        for (int q = 0; q < nb; q++) {
            const double *b = B + (size_t)q * n;
            if (P)
                for (size_t r = r0; r < r1; r++) Z[r * S + q] = b[P[r]];
            else
                for (size_t r = r0; r < r1; r++) Z[r * S + q] = b[r];
        }
        for (int q = nb; q < S; q++)
            for (size_t r = r0; r < r1; r++) Z[r * S + q] = 0;
    }
}

void bl_rows_scatter(const double *Z, int S, size_t n, int nb, const int *P, double *Y)
{
    for (size_t r0 = 0; r0 < n; r0 += TILE) {
        size_t r1 = n - r0 < TILE ? n : r0 + TILE;
        for (int q = 0; q < nb; q++) {
            double *y = Y + (size_t)q * n;
            if (P)
                for (size_t r = r0; r < r1; r++) y[P[r]] = Z[r * S + q];
            else
                for (size_t r = r0; r < r1; r++) y[r] = Z[r * S + q];
        }
    }
}

size_t bl_sn_solve_work(size_t n)
{
    return n * 16;
}

#ifdef BL_SN_X86

/* acc[W r + w] = sum_{k < kn} L(r, k) z_k (r < R = 16 / W): Lp points at the block's first
 * row in column 0, ld = nsrow, Zs the supernode's rows of Z (8 W doubles each). */
T512 static inline __attribute__((always_inline)) void
rows_kernel(const double *Lp, int ld, const double *Zs, int kn, const int W, __m512d *acc)
{
    const int R = 16 / W;
    _Pragma("GCC unroll 16") for (int q = 0; q < 16; q++) acc[q] = _mm512_setzero_pd();
    for (int k = 0; k < kn; k++) {
        const double *l = Lp + (size_t)k * ld;
        const double *z = Zs + (size_t)k * 8 * W;
        __m512d za = _mm512_loadu_pd(z), zb = W == 2 ? _mm512_loadu_pd(z + 8) : za;
        _Pragma("GCC unroll 16") for (int r = 0; r < R; r++) {
            __m512d b = _mm512_set1_pd(l[r]);
            acc[W * r] = _mm512_fmadd_pd(b, za, acc[W * r]);
            if (W == 2) acc[W * r + 1] = _mm512_fmadd_pd(b, zb, acc[W * r + 1]);
        }
    }
}

/* acc[W c + w] = sum_{i0 <= i < nsrow} L(i, c) z_{Ls[i]} (c < R): Lc points at the block's
 * first column (row 0), Z the whole row-major right-hand side. */
T512 static inline __attribute__((always_inline)) void
cols_kernel(const double *Lc, int ld, const int *Ls, const double *Z, int i0, int nsrow,
            const int W, __m512d *acc)
{
    const int R = 16 / W;
    _Pragma("GCC unroll 16") for (int q = 0; q < 16; q++) acc[q] = _mm512_setzero_pd();
    for (int i = i0; i < nsrow; i++) {
        const double *z = Z + (size_t)Ls[i] * 8 * W;
        __m512d za = _mm512_loadu_pd(z), zb = W == 2 ? _mm512_loadu_pd(z + 8) : za;
        _Pragma("GCC unroll 16") for (int c = 0; c < R; c++) {
            __m512d b = _mm512_set1_pd(Lc[i + (size_t)c * ld]);
            acc[W * c] = _mm512_fmadd_pd(b, za, acc[W * c]);
            if (W == 2) acc[W * c + 1] = _mm512_fmadd_pd(b, zb, acc[W * c + 1]);
        }
    }
}

/* z -= a (a row of 8 W doubles); z = (z - a) * d */
T512 static inline __attribute__((always_inline)) void row_sub(double *z, const __m512d *a,
                                                                const int W)
{
    _mm512_storeu_pd(z, _mm512_sub_pd(_mm512_loadu_pd(z), a[0]));
    if (W == 2) _mm512_storeu_pd(z + 8, _mm512_sub_pd(_mm512_loadu_pd(z + 8), a[1]));
}

/* a += l z */
T512 static inline __attribute__((always_inline)) void row_fma(__m512d *a, double l,
                                                                const double *z, const int W)
{
    __m512d b = _mm512_set1_pd(l);
    a[0] = _mm512_fmadd_pd(b, _mm512_loadu_pd(z), a[0]);
    if (W == 2) a[1] = _mm512_fmadd_pd(b, _mm512_loadu_pd(z + 8), a[1]);
}

/* the partial blocks: the kernels' sums with a plain loop over nr < R rows / columns */
T512 static inline __attribute__((always_inline)) void
rows_partial(const double *Lp, int ld, const double *Zs, int kn, int nr, const int W,
             __m512d *acc)
{
    _Pragma("GCC unroll 16") for (int q = 0; q < 16; q++) acc[q] = _mm512_setzero_pd();
    for (int k = 0; k < kn; k++)
        for (int r = 0; r < nr; r++) row_fma(acc + W * r, Lp[r + (size_t)k * ld],
                                             Zs + (size_t)k * 8 * W, W);
}

T512 static inline __attribute__((always_inline)) void
cols_partial(const double *Lc, int ld, const int *Ls, const double *Z, int i0, int nsrow,
             int nc, const int W, __m512d *acc)
{
    _Pragma("GCC unroll 16") for (int q = 0; q < 16; q++) acc[q] = _mm512_setzero_pd();
    for (int i = i0; i < nsrow; i++)
        for (int c = 0; c < nc; c++) row_fma(acc + W * c, Lc[i + (size_t)c * ld],
                                             Z + (size_t)Ls[i] * 8 * W, W);
}

T512 static inline __attribute__((always_inline)) void forward(const cholmod_factor *L,
                                                                double *Z, const int W)
{
    const int R = 16 / W, S = 8 * W;
    const int *super = L->super, *pi = L->pi, *px = L->px, *Ls0 = L->s;
    const double *Lx0 = L->x;
    for (size_t s = 0; s < L->nsuper; s++) {
        int k1 = super[s], nscol = super[s + 1] - k1, nsrow = pi[s + 1] - pi[s];
        const int *Ls = Ls0 + pi[s];
        const double *Lx = Lx0 + px[s];
        double *Zs = Z + (size_t)k1 * S;
        for (int i = 0; i < nsrow; i += R) {
            int nr = nsrow - i < R ? nsrow - i : R, kn = i < nscol ? i : nscol;
            __m512d acc[16];
            if (nr == R) rows_kernel(Lx + i, nsrow, Zs, kn, W, acc);
            else rows_partial(Lx + i, nsrow, Zs, kn, nr, W, acc);
            int nd = i < nscol ? (nscol - i < nr ? nscol - i : nr) : 0;
            for (int r = 0; r < nd; r++) {   /* rows of the diagonal block, in order */
                for (int k = i; k < i + r; k++)
                    row_fma(acc + W * r, Lx[i + r + (size_t)k * nsrow], Zs + (size_t)k * S, W);
                double *z = Zs + (size_t)(i + r) * S;
                __m512d d = _mm512_set1_pd(1.0 / Lx[i + r + (size_t)(i + r) * nsrow]);
                row_sub(z, acc + W * r, W);
                _mm512_storeu_pd(z, _mm512_mul_pd(_mm512_loadu_pd(z), d));
                if (W == 2) _mm512_storeu_pd(z + 8, _mm512_mul_pd(_mm512_loadu_pd(z + 8), d));
            }
            for (int r = nd; r < nr; r++) {   /* rows below it */
                for (int k = kn; k < nscol; k++)
                    row_fma(acc + W * r, Lx[i + r + (size_t)k * nsrow], Zs + (size_t)k * S, W);
                row_sub(Z + (size_t)Ls[i + r] * S, acc + W * r, W);
            }
        }
    }
}

T512 static inline __attribute__((always_inline)) void backward(const cholmod_factor *L,
                                                                 double *Z, const int W)
{
    const int R = 16 / W, S = 8 * W;
    const int *super = L->super, *pi = L->pi, *px = L->px, *Ls0 = L->s;
    const double *Lx0 = L->x;
    for (size_t s = L->nsuper; s-- > 0;) {
        int k1 = super[s], nscol = super[s + 1] - k1, nsrow = pi[s + 1] - pi[s];
        const int *Ls = Ls0 + pi[s];
        const double *Lx = Lx0 + px[s];
        double *Zs = Z + (size_t)k1 * S;
        for (int j = (nscol - 1) / R * R; j >= 0; j -= R) {
            int nc = nscol - j < R ? nscol - j : R;
            const double *Lc = Lx + (size_t)j * nsrow;
            __m512d acc[16];
            if (nc == R) cols_kernel(Lc, nsrow, Ls, Z, j + nc, nsrow, W, acc);
            else cols_partial(Lc, nsrow, Ls, Z, j + nc, nsrow, nc, W, acc);
            for (int c = nc - 1; c >= 0; c--) {
                const double *lc = Lc + (size_t)c * nsrow;
                for (int q = c + 1; q < nc; q++)
                    row_fma(acc + W * c, lc[j + q], Zs + (size_t)(j + q) * S, W);
                double *z = Zs + (size_t)(j + c) * S;
                __m512d d = _mm512_set1_pd(1.0 / lc[j + c]);
                row_sub(z, acc + W * c, W);
                _mm512_storeu_pd(z, _mm512_mul_pd(_mm512_loadu_pd(z), d));
                if (W == 2) _mm512_storeu_pd(z + 8, _mm512_mul_pd(_mm512_loadu_pd(z + 8), d));
            }
        }
    }
}

T512 static void solve8(const cholmod_factor *L, double *Z)
{
    forward(L, Z, 1);
    backward(L, Z, 1);
}

T512 static void solve16(const cholmod_factor *L, double *Z)
{
    forward(L, Z, 2);
    backward(L, Z, 2);
}

/* columns in chunks of 16 (the last one of 8 when it holds at most 8), padded with zero
 * columns */
int bl_sn_solve(const cholmod_factor *L, const double *B, double *Y, int k, double *work)
{
    if (!bl_sn_solve_ok(L)) return -1;
    size_t n = L->n;
    const int *P = L->Perm;
    for (int c = 0; c < k;) {
        int m = k - c, S = m <= 8 ? 8 : 16, nb = m < S ? m : S;
        bl_rows_gather(B + (size_t)c * n, n, nb, P, work, S);
        if (S == 8) solve8(L, work);
        else solve16(L, work);
        bl_rows_scatter(work, S, n, nb, P, Y + (size_t)c * n);
        c += nb;
    }
    return 0;
}

#else

int bl_sn_solve(const cholmod_factor *L, const double *B, double *Y, int k, double *work)
{
    (void)L, (void)B, (void)Y, (void)k, (void)work;
    return -1;
}

#endif
