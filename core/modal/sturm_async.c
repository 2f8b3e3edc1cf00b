/*
 * sturm_async.c -- the Sturm inertia count of a count solve made in a helper thread beside
 * the Lanczos iteration (modal.c, docs/theory/modal.md §5).
 *
 * The LDL^T of K - s M needs only s, and s (between the count-th and the next eigenvalue)
 * is known from the Ritz values a restart or two before the iteration ends.  On two or more
 * cores the factorization then runs while the iteration finishes, instead of after it.
 * Whether the count proves anything is decided at the end, on the converged pairs
 * (bl_modal_sturm_shift_ok): the placement is only a guess, never part of the proof.
 *
 * The thread has its own quiet context and cholmod_common.  It only reads K, M and the
 * ordering, as the iteration's sparse products do.  MUMPS's parallel library in an MPI build
 * makes MPI calls (on MPI_COMM_SELF) from the thread: started only when MPI gives
 * MPI_THREAD_SERIALIZED (the main thread makes no MPI call during a serial solve).
 */
#include "modal_internal.h"

#include <omp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "par.h"

struct bl_sturm_async {
    pthread_t th;
    bl_ctx *ctx;              /* the thread's own, quiet */
    cholmod_common cc;        /* the thread's own */
    cholmod_sparse *K, *M;    /* borrowed, read only */
    const int *perm;          /* borrowed (the iteration's factor ordering) or NULL */
    double s, t_run;
    int count, status;
    atomic_int done;          /* set by the thread as its last act */
};

static void *sturm_thread(void *arg)
{
    bl_sturm_async *a = arg;
    /* one OpenMP thread for MUMPS here (this thread's own setting): the iteration keeps a
     * core, and OMP_NUM_THREADS = cores would oversubscribe (1.06 s against 0.86 s at
     * 37 908 DOF, measured) */
    omp_set_num_threads(1);
    double t0 = bl_time_now();
    a->status = bl_sturm_count_perm(a->ctx, &a->cc, a->K, a->M, a->s, BL_STURM_AUTO, a->perm,
                                    &a->count, NULL);
    a->t_run = bl_time_now() - t0;
    atomic_store(&a->done, 1);
    return NULL;
}

int bl_sturm_async_done(const bl_sturm_async *a)
{
    return a && atomic_load(&a->done);
}

int bl_sturm_async_start(bl_ctx *ctx, cholmod_sparse *K, cholmod_sparse *M, double s,
                         const int *perm, bl_sturm_async **out)
{
    *out = NULL;
    /* failure injection counts allocations of one context in order: not across threads */
    if (bl_ctx_fault_context() || getenv("BALLAST_FAIL_ALLOC")) return BL_OK;
    if (bl_par_available()) {   /* MPI up in the main thread, with threads allowed */
        if (bl_par_init(NULL) != BL_OK || !bl_par_threads_ok()) return BL_OK;
    }
    bl_sturm_async *a = bl_calloc(ctx, 1, sizeof *a);
    if (!a) return BL_ENOMEM;
    a->ctx = bl_ctx_new();
    if (!a->ctx) {
        bl_free(ctx, a);
        return bl_ctx_error(ctx, BL_ENOMEM, "modal: out of memory starting the Sturm check");
    }
    a->ctx->quiet = 1;
    cholmod_start(&a->cc);
    a->K = K;
    a->M = M;
    a->perm = perm;
    a->s = s;
    a->status = BL_ESTATE;
    atomic_init(&a->done, 0);
    if (pthread_create(&a->th, NULL, sturm_thread, a) != 0) {   /* no thread: serial later */
        cholmod_finish(&a->cc);
        bl_ctx_free(&a->ctx);
        bl_free(ctx, a);
        return BL_OK;
    }
    *out = a;
    return BL_OK;
}

int bl_sturm_async_join(bl_ctx *ctx, bl_sturm_async **pa, double *s, int *count, double *t_run)
{
    bl_sturm_async *a = *pa;
    if (!a) return BL_ESTATE;
    pthread_join(a->th, NULL);
    int st = a->status;
    if (s) *s = a->s;
    if (count) *count = a->count;
    if (t_run) *t_run = a->t_run;
    if (st && getenv("BL_MODAL_TRACE"))
        fprintf(stderr, "Sturm beside the iteration failed: %s\n", bl_ctx_message(a->ctx));
    cholmod_finish(&a->cc);
    bl_ctx_free(&a->ctx);
    bl_free(ctx, a);
    *pa = NULL;
    return st;
}

int bl_modal_sturm_shift_ok(double last, double next, double s)
{
    /* s within the middle 80 % of the gap: an eigenvalue within rounding of s (the one case
     * where the inertia could miscount) would have to be a pair the iteration missed, and
     * then no placement proves completeness anyway */
    return next > last && s >= last + 0.1 * (next - last) && s <= next - 0.1 * (next - last);
}
