/*
 * test_sym_spmm.c -- the symmetric sparse block product of core/fe/sym_spmm.c against
 * cholmod_sdmult on the assembled K and M of a slab with a beam (every column count the
 * kernels split differently), against an explicit dense product on a small
 * matrix with entries below the diagonal that must be ignored, the bit-for-bit equality of
 * the products with M and with M without its stored zeros, and the refusals (unsymmetric
 * storage, BL_AVX512=0).
 */
#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "bl_test.h"
#include "ctx.h"
#include "sn_solve.h"
#include "sym_spmm.h"
#include "test_slab_model.h"

static double urand(unsigned long long *r)
{
    *r ^= *r << 13, *r ^= *r >> 7, *r ^= *r << 17;
    return (double)(*r >> 11) / 9007199254740992.0 - 0.5;
}

/* max |Y - Y_sdmult| / max |Y_sdmult| */
static double check_product(cholmod_sparse *A, cholmod_common *cc, int k, const char *what)
{
    size_t n = A->nrow;
    double *X = malloc(sizeof(double) * n * (size_t)k), *Y = malloc(sizeof(double) * n * (size_t)k);
    double *W = malloc(sizeof(double) * bl_sym_spmm_work(n));
    unsigned long long r = 0x9E3779B97F4A7C15ULL + (unsigned)k;
    for (size_t i = 0; i < n * (size_t)k; i++) X[i] = urand(&r);
    cholmod_dense xd = {0}, *R = cholmod_zeros(n, (size_t)k, CHOLMOD_REAL, cc);
    xd.nrow = n, xd.ncol = (size_t)k, xd.nzmax = n * (size_t)k, xd.d = n, xd.x = X;
    xd.xtype = CHOLMOD_REAL, xd.dtype = CHOLMOD_DOUBLE;
    double one[2] = {1, 0}, zero[2] = {0, 0};
    cholmod_sdmult(A, 0, one, zero, &xd, R, cc);
    ASSERT_EQ_INT(bl_sym_spmm(A, X, Y, k, W), 0);
    double e = 0, m = 0;
    const double *y = R->x;
    for (size_t i = 0; i < n * (size_t)k; i++) e = fmax(e, fabs(y[i] - Y[i])), m = fmax(m, fabs(y[i]));
    printf("%-4s k=%2d: |Y - Y_sdmult| / |Y| = %.2e\n", what, k, e / m);
    free(X), free(Y), free(W);
    cholmod_free_dense(&R, cc);
    return e / m;
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_model *m = NULL;
    bl_assembly *a = test_slab_assembled(ctx, 16, 8, 6, 20, &m);
    ASSERT_TRUE(a != NULL);
    if (!a) return BL_TEST_END();
    cholmod_common *cc = &a->cc;
    __builtin_cpu_init();
    int avx = __builtin_cpu_supports("avx512f") != 0;
    ASSERT_EQ_INT(bl_sym_spmm_ok(a->K), avx);
    if (!avx) {
        double x = 1, y = 0, w[64];
        ASSERT_EQ_INT(bl_sym_spmm(a->K, &x, &y, 1, w), -1);   /* refused: fallback */
    } else {
        const int ks[] = {1, 3, 8, 9, 15, 16, 17, 24, 32, 33};
        for (size_t i = 0; i < sizeof ks / sizeof *ks; i++) {
            ASSERT_TRUE(check_product(a->K, cc, ks[i], "K") <= 1e-14);
            ASSERT_TRUE(check_product(a->M, cc, ks[i], "M") <= 1e-14);
        }

        /* a 3 x 3 upper-stored matrix with an entry below the diagonal (ignored):
         * A = [2 1 0; 1 3 4; 0 4 5], x = (1, 2, 3) -> A x = (4, 19, 23) */
        int Ap[4] = {0, 1, 4, 6}, Ai[6] = {0, 0, 1, 2, 1, 2};
        double Ax[6] = {2, 1, 3, 99, 4, 5}, x[3] = {1, 2, 3}, y[3] = {0, 0, 0};
        cholmod_sparse S = {0};
        S.nrow = S.ncol = 3, S.nzmax = 6, S.p = Ap, S.i = Ai, S.x = Ax, S.stype = 1;
        S.itype = CHOLMOD_INT, S.xtype = CHOLMOD_REAL, S.dtype = CHOLMOD_DOUBLE, S.packed = 1;
        S.sorted = 1;
        double w[2 * 3 * 16];
        ASSERT_EQ_INT(bl_sym_spmm(&S, x, y, 1, w), 0);
        ASSERT_ABS(y[0], 4, 0);
        ASSERT_ABS(y[1], 19, 0);
        ASSERT_ABS(y[2], 23, 0);
        S.stype = 0;
        ASSERT_EQ_INT(bl_sym_spmm_ok(&S), 0);   /* unsymmetric storage: not taken */
        ASSERT_EQ_INT(bl_sym_spmm(&S, x, y, 1, w), -1);

        /* M and M without its stored zeros: the same bits */
        cholmod_sparse *Mp = cholmod_copy_sparse(a->M, cc);
        cholmod_drop(0.0, Mp, cc);
        printf("M: %d stored entries, %d nonzero\n", (int)cholmod_nnz(a->M, cc),
               (int)cholmod_nnz(Mp, cc));
        ASSERT_TRUE(cholmod_nnz(Mp, cc) < cholmod_nnz(a->M, cc));
        size_t n = a->M->nrow;
        int k = 16;
        double *X = malloc(sizeof(double) * n * k), *Y1 = malloc(sizeof(double) * n * k);
        double *Y2 = malloc(sizeof(double) * n * k);
        double *W = malloc(sizeof(double) * bl_sym_spmm_work(n));
        unsigned long long r = 7;
        for (size_t i = 0; i < n * (size_t)k; i++) X[i] = urand(&r);
        ASSERT_EQ_INT(bl_sym_spmm(a->M, X, Y1, k, W), 0);
        ASSERT_EQ_INT(bl_sym_spmm(Mp, X, Y2, k, W), 0);
        size_t diff = 0;
        for (size_t i = 0; i < n * (size_t)k; i++) diff += Y1[i] != Y2[i];
        ASSERT_EQ_INT(diff, 0);
        free(X), free(Y1), free(Y2), free(W);
        cholmod_free_sparse(&Mp, cc);

        setenv("BL_AVX512", "0", 1);
        ASSERT_EQ_INT(bl_sym_spmm_ok(a->K), 0);
        unsetenv("BL_AVX512");
    }
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
