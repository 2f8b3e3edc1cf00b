/*
 * test_spmm.c -- the threaded symmetric sparse block product (core/fe/spmm.c) against
 * CHOLMOD's cholmod_sdmult (an independent implementation) on random symmetric matrices
 * stored as the upper and as the lower triangle, with entries of the other triangle present
 * (both must ignore them), for block widths 1..17 and one to four threads.
 */
#include <cblas.h>
#include <math.h>
#include <stdlib.h>

#include "bl_test.h"
#include "spmm.h"

static unsigned long long rs = 0x2545F4914F6CDD1DULL;
static double urand(void)
{
    rs ^= rs << 13, rs ^= rs >> 7, rs ^= rs << 17;
    return (double)(rs >> 11) / 9007199254740992.0 - 0.5;
}

/* Random n x n sparse matrix with ~nnzc entries per column, both triangles, given stype. */
static cholmod_sparse *random_sym(int n, int nnzc, int stype, cholmod_common *cc)
{
    cholmod_triplet *T = cholmod_allocate_triplet(n, n, (size_t)n * (nnzc + 1), 0, CHOLMOD_REAL, cc);
    int *Ti = T->i, *Tj = T->j, k = 0;
    double *Tx = T->x;
    for (int j = 0; j < n; j++) {
        Ti[k] = Tj[k] = j, Tx[k++] = 4 + urand();
        for (int q = 0; q < nnzc; q++) {
            int i = (int)((urand() + 0.5) * n) % n;
            Ti[k] = i, Tj[k] = j, Tx[k++] = urand();
        }
    }
    T->nnz = k;
    cholmod_sparse *A = cholmod_triplet_to_sparse(T, k, cc);
    cholmod_free_triplet(&T, cc);
    A->stype = stype;   /* the other triangle's entries stay stored and must be ignored */
    return A;
}

int main(void)
{
    cholmod_common cc;
    cholmod_start(&cc);
    int n = 5000, widths[] = {1, 2, 3, 8, 16, 17};
    double worst = 0;
    for (int s = 0; s < 2; s++) {
        cholmod_sparse *A = random_sym(n, 12, s ? -1 : 1, &cc);
        for (size_t w = 0; w < sizeof widths / sizeof widths[0]; w++) {
            int k = widths[w];
            double *X = malloc(sizeof(double) * (size_t)n * k);
            double *Y = malloc(sizeof(double) * (size_t)n * k);
            double *work = malloc(sizeof(double) * bl_spmm_work_size(n, k));
            cholmod_dense *Xd = cholmod_allocate_dense(n, k, n, CHOLMOD_REAL, &cc);
            cholmod_dense *Yd = cholmod_allocate_dense(n, k, n, CHOLMOD_REAL, &cc);
            for (size_t i = 0; i < (size_t)n * k; i++) X[i] = ((double *)Xd->x)[i] = urand();
            double one[2] = {1, 0}, zero[2] = {0, 0};
            cholmod_sdmult(A, 0, one, zero, Xd, Yd, &cc);
            for (int t = 1; t <= 4; t++) {
                openblas_set_num_threads(t);
                ASSERT_EQ_INT(bl_spmm_threads(), t);
                bl_spmm_sym(A, X, Y, k, work);
                double e = 0, ymax = 0;
                for (size_t i = 0; i < (size_t)n * k; i++) {
                    e = fmax(e, fabs(Y[i] - ((double *)Yd->x)[i]));
                    ymax = fmax(ymax, fabs(((double *)Yd->x)[i]));
                }
                ASSERT_TRUE(ymax > 1);
                ASSERT_TRUE(e <= 1e-14 * ymax);
                worst = fmax(worst, e / ymax);
            }
            free(X), free(Y), free(work);
            cholmod_free_dense(&Xd, &cc);
            cholmod_free_dense(&Yd, &cc);
        }
        cholmod_free_sparse(&A, &cc);
    }
    printf("spmm vs cholmod_sdmult: worst relative difference %.2e\n", worst);
    cholmod_finish(&cc);
    return BL_TEST_END();
}
