/*
 * test_sn_solve.c -- the supernodal block solve of core/fe/sn_solve.c against CHOLMOD's own
 * (cholmod_solve2 on the same factor) and against the residual ||A X - B|| (cholmod_sdmult),
 * for every column count the kernels split differently (1 .. 40: chunks of 8 and 16, padded
 * chunks), in place and not; a chain whose supernodes are single columns (only
 * the partial-block paths); the environment switch BL_AVX512=0; and a modal solve that
 * gives the same modes with either solve.
 */
#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "bl_test.h"
#include "ctx.h"
#include "modal.h"
#include "sn_solve.h"
#include "test_slab_model.h"

static double urand(unsigned long long *r)
{
    *r ^= *r << 13, *r ^= *r >> 7, *r ^= *r << 17;
    return (double)(*r >> 11) / 9007199254740992.0 - 0.5;
}

/* max |Y - X| / max |X| with X from cholmod_solve2, and max_j ||A y_j - b_j|| / ||b_j|| */
static void check_solve(cholmod_sparse *A, cholmod_factor *L, cholmod_common *cc, int k,
                        int inplace, const char *what)
{
    size_t n = A->nrow;
    cholmod_dense *B = cholmod_allocate_dense(n, (size_t)k, n, CHOLMOD_REAL, cc);
    unsigned long long r = 88172645463325252ULL + (unsigned)k;
    double *b = B->x;
    for (size_t i = 0; i < n * (size_t)k; i++) b[i] = urand(&r);
    cholmod_dense *X = cholmod_solve(CHOLMOD_A, L, B, cc);
    double *Y = malloc(sizeof(double) * n * (size_t)k);
    double *W = malloc(sizeof(double) * bl_sn_solve_work(n));
    if (inplace) memcpy(Y, b, sizeof(double) * n * (size_t)k);
    ASSERT_EQ_INT(bl_sn_solve(L, inplace ? Y : b, Y, k, W), 0);
    double e = 0, m = 0;
    const double *x = X->x;
    for (size_t i = 0; i < n * (size_t)k; i++) e = fmax(e, fabs(x[i] - Y[i])), m = fmax(m, fabs(x[i]));
    /* residual: R = A Y - B */
    cholmod_dense yd = *B, *R = cholmod_copy_dense(B, cc);
    yd.x = Y;
    double one[2] = {1, 0}, mone[2] = {-1, 0};
    cholmod_sdmult(A, 0, one, mone, &yd, R, cc);
    double res = 0;
    for (int j = 0; j < k; j++) {
        double rn = 0, bn = 0;
        for (size_t i = 0; i < n; i++) {
            double ri = ((double *)R->x)[i + j * n], bi = b[i + j * n];
            rn += ri * ri, bn += bi * bi;
        }
        res = fmax(res, sqrt(rn / bn));
    }
    printf("%-10s k=%2d %s: |Y - X_cholmod| / |X| = %.2e, residual %.2e\n", what, k,
           inplace ? "in place" : "        ", e / m, res);
    ASSERT_TRUE(e / m <= 1e-12);
    ASSERT_TRUE(res <= 1e-10);
    free(Y);
    free(W);
    cholmod_free_dense(&R, cc);
    cholmod_free_dense(&X, cc);
    cholmod_free_dense(&B, cc);
}

static cholmod_factor *factor_ll(cholmod_sparse *A, cholmod_common *cc)
{
    cc->supernodal = CHOLMOD_SUPERNODAL;
    cc->final_ll = 1;
    cholmod_factor *L = cholmod_analyze(A, cc);
    cholmod_factorize(A, L, cc);
    ASSERT_TRUE(L && L->is_super && L->is_ll && L->minor == L->n);
    return L;
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_model *m = NULL;
    bl_assembly *a = test_slab_assembled(ctx, 16, 8, 6, 20, &m);
    ASSERT_TRUE(a != NULL);
    if (!a) return BL_TEST_END();
    cholmod_common *cc = &a->cc;
    cholmod_factor *L = factor_ll(a->K, cc);

    /* the kernels need AVX-512F; without it the solver keeps cholmod_solve2 */
    __builtin_cpu_init();
    int avx = __builtin_cpu_supports("avx512f") != 0;
    ASSERT_EQ_INT(bl_sn_solve_ok(L), avx);
    printf("slab K: n = %zu, %zu supernodes, AVX-512F %s\n", L->n, L->nsuper, avx ? "yes" : "no");
    if (avx) {
        size_t big = 0;
        const int *super = L->super;
        for (size_t s = 0; s < L->nsuper; s++)
            if ((size_t)(super[s + 1] - super[s]) > big) big = (size_t)(super[s + 1] - super[s]);
        ASSERT_TRUE(big >= 64);   /* full blocks of both kernels are exercised */
        const int ks[] = {1, 2, 3, 7, 8, 9, 13, 16, 17, 21, 24, 32, 40};
        for (size_t i = 0; i < sizeof ks / sizeof *ks; i++) check_solve(a->K, L, cc, ks[i], 0, "slab");
        check_solve(a->K, L, cc, 16, 1, "slab");
        check_solve(a->K, L, cc, 5, 1, "slab");

        /* a chain (tridiagonal 2.5, -1): supernodes of one column, partial blocks only */
        int nc = 700;
        cholmod_triplet *T = cholmod_allocate_triplet(nc, nc, 2 * nc, 1, CHOLMOD_REAL, cc);
        for (int i = 0; i < nc; i++) {
            int t = (int)T->nnz;
            ((int *)T->i)[t] = i, ((int *)T->j)[t] = i, ((double *)T->x)[t] = 2.5, T->nnz++;
            if (i + 1 < nc) {
                t = (int)T->nnz;
                ((int *)T->i)[t] = i, ((int *)T->j)[t] = i + 1, ((double *)T->x)[t] = -1;
                T->nnz++;
            }
        }
        cholmod_sparse *C = cholmod_triplet_to_sparse(T, 0, cc);
        size_t nrelax[3], zrelax_n = 3;
        double zrelax[3];
        memcpy(nrelax, cc->nrelax, sizeof nrelax);
        memcpy(zrelax, cc->zrelax, sizeof zrelax);
        for (size_t q = 0; q < zrelax_n; q++) cc->nrelax[q] = 0, cc->zrelax[q] = 0;
        cholmod_factor *LC = factor_ll(C, cc);   /* no relaxed amalgamation */
        memcpy(cc->nrelax, nrelax, sizeof nrelax);
        memcpy(cc->zrelax, zrelax, sizeof zrelax);
        ASSERT_TRUE(LC->nsuper >= (size_t)nc / 2);
        ASSERT_EQ_INT(bl_sn_solve_ok(LC), 1);
        printf("chain: n = %d, %zu supernodes\n", nc, LC->nsuper);
        for (int k = 1; k <= 16; k += 15) check_solve(C, LC, cc, k, 0, "chain");
        cholmod_free_factor(&LC, cc);
        cholmod_free_sparse(&C, cc);
        cholmod_free_triplet(&T, cc);

        /* the switch back to CHOLMOD's solve */
        setenv("BL_AVX512", "0", 1);
        ASSERT_EQ_INT(bl_sn_solve_ok(L), 0);
        unsetenv("BL_AVX512");
        ASSERT_EQ_INT(bl_sn_solve_ok(L), 1);

        /* a modal solve of the slab (40 modes, block 8) with either solve: the same modes */
        bl_modes *md[2] = {NULL, NULL};
        bl_modal_stats st[2];
        for (int v = 0; v < 2; v++) {
            if (!v) setenv("BL_AVX512", "0", 1);
            bl_modal_opts o;
            bl_modal_opts_default(&o);
            o.count = 40;
            ASSERT_EQ_INT(bl_modal_solve(ctx, cc, a->K, a->M, &o, &md[v], &st[v]), BL_OK);
            unsetenv("BL_AVX512");
        }
        if (md[0] && md[1]) {
            ASSERT_EQ_INT(md[0]->nmodes, 40);
            ASSERT_EQ_INT(md[1]->nmodes, 40);
            double dl = 0;
            for (int j = 0; j < 40; j++)
                dl = fmax(dl, fabs(md[0]->lambda[j] - md[1]->lambda[j]) / md[0]->lambda[j]);
            printf("modal 40 modes: CHOLMOD solves %d RHS, sn solves %d RHS, max |dlambda|/lambda "
                   "%.2e, sturm %d / %d\n", st[0].nsolve_cols, st[1].nsolve_cols, dl,
                   md[0]->sturm_count, md[1]->sturm_count);
            ASSERT_TRUE(dl <= 1e-10);
            ASSERT_EQ_INT(md[1]->sturm_count, md[0]->sturm_count);
            double r1 = 0;
            for (int j = 0; j < 40; j++) r1 = fmax(r1, md[1]->resid[j]);
            ASSERT_TRUE(r1 <= 1e-9);
        }
        bl_modes_free(&md[0]);
        bl_modes_free(&md[1]);
    } else {
        double y = 0, w[16], b = 1;
        ASSERT_EQ_INT(bl_sn_solve(L, &b, &y, 1, w), -1);   /* refused: fallback */
    }
    cholmod_free_factor(&L, cc);
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
