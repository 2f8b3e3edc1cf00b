/*
 * cholmod_hooks.c -- CHOLMOD's allocator routed through the failure injection of the core
 * context (ctx.h bl_ctx_fail_alloc_after).
 *
 * SuiteSparse 5 (Debian 12) gives CHOLMOD one process-wide allocator, the function pointers
 * of SuiteSparse_config, and no per-call context.  bl_cholmod_hooks() installs thin wrappers
 * of malloc/calloc/realloc/free: with no context armed (every normal run) they only forward;
 * with one armed (a test) each allocation counts against its countdown, so "the n-th
 * allocation fails" covers the factorizations and sparse matrices too.  The wrappers add no
 * header, so blocks allocated before installation are freed correctly afterwards.
 */
#include <stdlib.h>
#include <cholmod.h>

#include "assembly.h"

/* large blocks (the factor's values, above all) get huge pages: ctx.h bl_mem_advise_huge */
static void *hook_malloc(size_t n)
{
    bl_ctx *c = bl_ctx_fault_context();
    void *p = c && bl_ctx_fault_tick(c, 1) ? NULL : malloc(n);
    bl_mem_advise_huge(p, n);
    return p;
}

static void *hook_calloc(size_t n, size_t sz)
{
    bl_ctx *c = bl_ctx_fault_context();
    void *p = c && bl_ctx_fault_tick(c, 1) ? NULL : calloc(n, sz);
    bl_mem_advise_huge(p, n * sz);   /* (calloc checked n * sz for overflow) */
    return p;
}

static void *hook_realloc(void *p, size_t n)
{
    bl_ctx *c = bl_ctx_fault_context();
    void *q = c && bl_ctx_fault_tick(c, 1) ? NULL : realloc(p, n);
    bl_mem_advise_huge(q, n);
    return q;
}

void bl_cholmod_hooks(void)
{
    SuiteSparse_config.malloc_func = hook_malloc;
    SuiteSparse_config.calloc_func = hook_calloc;
    SuiteSparse_config.realloc_func = hook_realloc;
    SuiteSparse_config.free_func = free;
}

/* CHOLMOD 3.0 (SuiteSparse 5.12) cholmod_solve2 on a supernodal factor crashes inside the
 * library when the allocation of its workspace Y fails (found by test_fault_inject).  Its
 * workspaces are allocated here first, with the sizes cholmod_solve2 asks for (Y: n x nrhs,
 * E: nrhs maxesize x 1; cholmod_ensure_dense then reuses them), so a failure is reported
 * before the library is entered. */
cholmod_dense *bl_cholmod_solve(int sys, cholmod_factor *L, cholmod_dense *B,
                                cholmod_common *cc)
{
    size_t n = L->n, nrhs = B->ncol, ne = nrhs * (L->maxesize > 0 ? L->maxesize : 1);
    cholmod_dense *X = NULL, *Y = NULL, *E = NULL;
    Y = cholmod_allocate_dense(n, nrhs, n, CHOLMOD_REAL, cc);
    if (Y) E = cholmod_allocate_dense(ne, 1, ne, CHOLMOD_REAL, cc);
    int ok = Y && E && cholmod_solve2(sys, L, B, NULL, &X, NULL, &Y, &E, cc);
    cholmod_free_dense(&Y, cc);
    cholmod_free_dense(&E, cc);
    if (!ok) cholmod_free_dense(&X, cc);
    return X;
}

const char *bl_cholmod_why(const cholmod_common *cc)
{
    switch (cc->status) {
    case CHOLMOD_OK: return "no error";
    case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
    case CHOLMOD_TOO_LARGE: return "out of memory (integer overflow of a size)";
    case CHOLMOD_NOT_POSDEF: return "not positive definite";
    case CHOLMOD_INVALID: return "invalid input";
    case CHOLMOD_NOT_INSTALLED: return "a CHOLMOD module is not installed";
    case CHOLMOD_GPU_PROBLEM: return "GPU problem";
    case CHOLMOD_DSMALL: return "a diagonal entry is tiny";
    default: return "CHOLMOD error";
    }
}
