/*
 * test_modal_errors.c -- bad input to the modal solver gets a clear error and leaks nothing:
 * count <= 0, count > DOF, a bad range, non-symmetric or mismatched matrices, an
 * unconstrained (singular K) model without a shift on both the sparse and the dense path,
 * more modes than finite eigenvalues (massless DOFs), a bad enrichment DOF, and Ctrl-C
 * (interrupt flag) stopping cleanly with BL_EINTR.
 */
#include <math.h>
#include <stdio.h>

#include "bl_test.h"
#include "modal.h"
#include "test_modal_mats.h"

static cholmod_common cc;
static bl_ctx *ctx;

static int run(cholmod_sparse *K, cholmod_sparse *M, bl_modal_opts *o)
{
    bl_modes *m = NULL;
    int st = bl_modal_solve(ctx, &cc, K, M, o, &m, NULL);
    ASSERT_TRUE(st == 0 || m == NULL);
    bl_modes_free(&m);
    return st;
}

static void test_counts(cholmod_sparse *K, cholmod_sparse *M, int n)
{
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 0;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "count must be > 0");
    o.count = -3;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "got -3");
    o.count = n + 1;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "exceeds the number of DOF");
    o.count = 0;
    o.fmin = 5;
    o.fmax = 2;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bad frequency range");
    bl_modal_opts_default(&o);   /* band = 1: a range with fmin > 0, no enrich, no shift */
    o.band = 1;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "band = 1 needs a range solve");
    o.count = 0;
    o.fmin = 1;
    o.fmax = 2;
    o.shift_set = 1;
    o.shift = -1;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "nor a shift");
    bl_modal_opts_default(&o);
    int bad = n;
    o.enrich = &bad;
    o.nenrich = 1;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "enrichment DOF");
    bl_modal_opts_default(&o);
    ASSERT_EQ_INT(run(K, NULL, &o), BL_EINVAL);
}

static void test_matrices(void)
{
    trip a, b, c, d;
    rod1d(50, 0, 0, &a, &b);
    rod1d(60, 0, 0, &c, &d);
    cholmod_sparse *K = trip_to_sparse(&a, &cc), *M2 = trip_to_sparse(&d, &cc);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    ASSERT_EQ_INT(run(K, M2, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "equal size");
    cholmod_sparse *U = cholmod_copy(K, 0, 1, &cc);   /* unsymmetric storage */
    ASSERT_EQ_INT(run(U, U, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "symmetric");
    cholmod_free_sparse(&U, &cc);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M2, &cc);
    trip_free(&a);
    trip_free(&b);
    trip_free(&c);
    trip_free(&d);
}

/* Free-free bar: K singular.  Without a shift: an actionable error. */
static void test_unconstrained(int N)
{
    trip a, b;
    rod1d(N, 0, 1, &a, &b);
    cholmod_sparse *K = trip_to_sparse(&a, &cc), *M = trip_to_sparse(&b, &cc);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 5;
    ASSERT_EQ_INT(run(K, M, &o), BL_ESINGULAR);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "unconstrained");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "negative shift");
    o.shift_set = 1;
    o.shift = -1;
    ASSERT_EQ_INT(run(K, M, &o), 0);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&a);
    trip_free(&b);
}

/* Lumped bar with every other node massless: only N/2 finite eigenvalues. */
static void test_massless(void)
{
    int N = 100;
    trip a, b;
    rod1d(N, 1, 0, &a, &b);
    for (int p = 0; p < b.nz; p++)
        if (b.i[p] % 2) b.x[p] = 0;
    cholmod_sparse *K = trip_to_sparse(&a, &cc), *M = trip_to_sparse(&b, &cc);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 60;
    ASSERT_EQ_INT(run(K, M, &o), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "finite eigenvalues");
    o.count = 10;
    ASSERT_EQ_INT(run(K, M, &o), 0);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&a);
    trip_free(&b);
}

static void test_interrupt(void)
{
    trip a, b;
    rod1d(3000, 0, 0, &a, &b);
    cholmod_sparse *K = trip_to_sparse(&a, &cc), *M = trip_to_sparse(&b, &cc);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 20;
    size_t before = ctx->alloc_current;
    bl_ctx_interrupt(ctx);
    ASSERT_EQ_INT(run(K, M, &o), BL_EINTR);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "interrupt");
    ASSERT_EQ_INT(ctx->alloc_current, before);
    ASSERT_EQ_INT(run(K, M, &o), 0);   /* the flag was consumed: the next run works */
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&a);
    trip_free(&b);
}

int main(void)
{
    ctx = bl_ctx_new();
    ctx->quiet = 1;
    cholmod_start(&cc);
    trip a, b;
    rod1d(200, 0, 0, &a, &b);
    cholmod_sparse *K = trip_to_sparse(&a, &cc), *M = trip_to_sparse(&b, &cc);
    test_counts(K, M, 200);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&a);
    trip_free(&b);
    test_matrices();
    test_unconstrained(2000);
    test_unconstrained(200);
    test_massless();
    test_interrupt();
    cholmod_finish(&cc);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
