/*
 * ctx.c -- the core context (see ctx.h): messages, statistics, interrupt, counted memory.
 *
 * Counted allocations carry a 16-byte header holding their size, so bl_free and
 * bl_realloc can keep alloc_current exact without a global table.
 */
#include <limits.h>
#include "ctx.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <pthread.h>
#include <unistd.h>
#include <time.h>

#define BL_HDR 16 /* keeps 16-byte alignment of the user block */

bl_ctx *bl_ctx_new(void)
{
    bl_ctx *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->progress_tty = -1;
    /* failure injection from outside (tests of whole scripts): see ctx.h */
    const char *f = getenv("BALLAST_FAIL_ALLOC");
    if (f && *f) {
        long n = strtol(f, NULL, 10);
        if (n > 0) bl_ctx_fail_alloc_after(c, n);
    }
    return c;
}

/* The context armed by bl_ctx_fail_alloc_after (tests only): the one allocator hooks of
 * libraries without a per-call context (CHOLMOD) count against.  The only global of core. */
static bl_ctx *fault_ctx;

void bl_ctx_fail_alloc_after(bl_ctx *ctx, long n)
{
    if (!ctx) return;
    ctx->fault_countdown = n > 0 ? n : 0;
    ctx->fault_hits = ctx->fault_lib_hits = 0;
    if (n > 0) fault_ctx = ctx;
    else if (fault_ctx == ctx) fault_ctx = NULL;
}

bl_ctx *bl_ctx_fault_context(void) { return fault_ctx; }

int bl_ctx_fault_tick(bl_ctx *ctx, int lib)
{
    if (!ctx || ctx->fault_countdown <= 0) return 0;
    if (--ctx->fault_countdown > 0) return 0;
    ctx->fault_hits++;
    if (lib) ctx->fault_lib_hits++;
    return 1;
}

void bl_ctx_free(bl_ctx **ctx)
{
    if (!ctx || !*ctx) return;
    if (fault_ctx == *ctx) fault_ctx = NULL;
    free(*ctx);
    *ctx = NULL;
}

int bl_ctx_error(bl_ctx *ctx, int status, const char *fmt, ...)
{
    if (!ctx) return status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->msg, sizeof ctx->msg, fmt, ap);
    va_end(ap);
    ctx->status = status;
    return status;
}

int bl_ctx_verror_at(bl_ctx *ctx, int status, const char *file, int line, const char *fmt,
                     va_list ap)
{
    char msg[BL_MSG_MAX];
    vsnprintf(msg, sizeof msg, fmt, ap);
    return bl_ctx_error(ctx, status, "%s:%d: %s", file ? file : "?", line, msg);
}

int bl_ctx_error_at(bl_ctx *ctx, int status, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int st = bl_ctx_verror_at(ctx, status, file, line, fmt, ap);
    va_end(ap);
    return st;
}

int bl_ctx_wrap(bl_ctx *ctx, const char *fmt, ...)
{
    if (!ctx) return BL_OK;
    char prefix[BL_MSG_MAX / 2], old[BL_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    memcpy(old, ctx->msg, sizeof old);
    size_t lp = strlen(prefix);
    memcpy(ctx->msg, prefix, lp + 1);
    size_t room = sizeof ctx->msg - 1 - lp; /* prefix is shorter than msg: vsnprintf bound */
    size_t lo = strnlen(old, room);
    memcpy(ctx->msg + lp, old, lo);
    ctx->msg[lp + lo] = '\0';
    return ctx->status;
}

const char *bl_ctx_message(const bl_ctx *ctx) { return ctx ? ctx->msg : ""; }

void bl_ctx_clear(bl_ctx *ctx)
{
    if (!ctx) return;
    ctx->status = 0;
    ctx->msg[0] = '\0';
    ctx->interrupt = 0;
}

const char *bl_status_name(int status)
{
    switch (status) {
    case BL_OK: return "BL_OK";
    case BL_ENOMEM: return "BL_ENOMEM";
    case BL_EINVAL: return "BL_EINVAL";
    case BL_EIO: return "BL_EIO";
    case BL_EPARSE: return "BL_EPARSE";
    case BL_ESINGULAR: return "BL_ESINGULAR";
    case BL_EINTR: return "BL_EINTR";
    case BL_EDIVERGE: return "BL_EDIVERGE";
    case BL_ESTATE: return "BL_ESTATE";
    case BL_EUNSUP: return "BL_EUNSUP";
    case BL_WNOCONV: return "BL_WNOCONV";
    default: return "BL_UNKNOWN";
    }
}

void bl_ctx_interrupt(bl_ctx *ctx)
{
    if (ctx) ctx->interrupt = 1;
}

int bl_ctx_check_interrupt(bl_ctx *ctx, const char *what)
{
    if (!ctx || !ctx->interrupt) return BL_OK;
    ctx->interrupt = 0;
    return bl_ctx_error(ctx, BL_EINTR, "interrupted by user during %s", what ? what : "computation");
}

void bl_ctx_stat_set(bl_ctx *ctx, const char *name, double value)
{
    if (!ctx) return;
    for (int i = 0; i < ctx->nstats; i++)
        if (strcmp(ctx->stat_name[i], name) == 0) {
            ctx->stat_value[i] = value;
            return;
        }
    if (ctx->nstats >= BL_STAT_MAX) return; /* full: oldest stay, documented limit */
    snprintf(ctx->stat_name[ctx->nstats], sizeof ctx->stat_name[0], "%s", name);
    ctx->stat_value[ctx->nstats++] = value;
}

int bl_ctx_stat_get(const bl_ctx *ctx, const char *name, double *value)
{
    if (!ctx) return -1;
    for (int i = 0; i < ctx->nstats; i++)
        if (strcmp(ctx->stat_name[i], name) == 0) {
            if (value) *value = ctx->stat_value[i];
            return 0;
        }
    return -1;
}

static void account(bl_ctx *ctx, size_t add, size_t sub)
{
    if (!ctx) return;
    ctx->alloc_current = ctx->alloc_current + add - sub;
    if (ctx->alloc_current > ctx->alloc_peak) ctx->alloc_peak = ctx->alloc_current;
    if (add) ctx->alloc_count++;
}

#ifdef MADV_POPULATE_WRITE
/* The helper of bl_mem_advise_huge: populate [a, a + n) in chunks from its start; it stops at
 * the first failure (the block was freed: ENOMEM, nothing else happens).  The range travels
 * in the argument itself, a 2 MB-aligned address with the length in 2 MB pages in its low 21
 * bits (so nothing is allocated for a thread that may outlive the caller's interest). */
static void *prefault_run(void *arg)
{
    const uintptr_t page = (uintptr_t)2 << 20;
    uintptr_t a = (uintptr_t)arg & ~(page - 1);
    size_t n = ((uintptr_t)arg & (page - 1)) * page, chunk = (size_t)32 << 20;
    for (size_t o = 0; o < n; o += chunk)
        if (madvise((void *)(a + o), n - o < chunk ? n - o : chunk, MADV_POPULATE_WRITE)) break;
    return NULL;
}
#endif

void bl_mem_advise_huge(void *p, size_t size)
{
#ifdef MADV_HUGEPAGE
    const uintptr_t page = (uintptr_t)2 << 20;
    if (!p || size < BL_HUGE_MIN) return;
    uintptr_t a = ((uintptr_t)p + page - 1) & ~(page - 1), e = ((uintptr_t)p + size) & ~(page - 1);
    if (e > a) (void)madvise((void *)a, e - a, MADV_HUGEPAGE);   /* advice: failure is harmless */
#ifdef MADV_POPULATE_WRITE
    size_t np = (e - a) / page;   /* (at most 2^21 - 1 pages: 4 TB) */
    if (size < BL_PREFAULT_MIN || e <= a || np >= page || sysconf(_SC_NPROCESSORS_ONLN) < 2)
        return;
    pthread_attr_t at;
    pthread_t t;
    if (pthread_attr_init(&at)) return;
    pthread_attr_setdetachstate(&at, PTHREAD_CREATE_DETACHED);
    pthread_attr_setstacksize(&at, (size_t)64 << 10);
    /* no thread: the pages come on first touch, as without the helper */
    (void)pthread_create(&t, &at, prefault_run, (void *)(a | np));
    pthread_attr_destroy(&at);
#endif
#else
    (void)p, (void)size;
#endif
}

void *bl_malloc(bl_ctx *ctx, size_t size)
{
    if (size > (size_t)-1 - BL_HDR) {
        bl_ctx_error(ctx, BL_ENOMEM, "allocation of %zu bytes is too large", size);
        return NULL;
    }
    if (bl_ctx_fault_tick(ctx, 0)) {
        bl_ctx_error(ctx, BL_ENOMEM, "out of memory allocating %zu bytes (injected failure)",
                     size);
        return NULL;
    }
    unsigned char *p = malloc(size + BL_HDR);
    if (!p) {
        bl_ctx_error(ctx, BL_ENOMEM, "out of memory allocating %zu bytes", size);
        return NULL;
    }
    memcpy(p, &size, sizeof size);
    account(ctx, size, 0);
    bl_mem_advise_huge(p, size + BL_HDR);
    return p + BL_HDR;
}

void *bl_calloc(bl_ctx *ctx, size_t n, size_t size)
{
    if (size && n > ((size_t)-1 - BL_HDR) / size) {
        bl_ctx_error(ctx, BL_ENOMEM, "allocation of %zu x %zu bytes overflows", n, size);
        return NULL;
    }
    void *p = bl_malloc(ctx, n * size);
    if (p) memset(p, 0, n * size);
    return p;
}

void *bl_realloc(bl_ctx *ctx, void *ptr, size_t size)
{
    if (!ptr) return bl_malloc(ctx, size);
    unsigned char *base = (unsigned char *)ptr - BL_HDR;
    size_t old;
    memcpy(&old, base, sizeof old);
    if (size > (size_t)-1 - BL_HDR) {
        bl_ctx_error(ctx, BL_ENOMEM, "allocation of %zu bytes is too large", size);
        return NULL;
    }
    if (bl_ctx_fault_tick(ctx, 0)) {
        bl_ctx_error(ctx, BL_ENOMEM, "out of memory growing a block to %zu bytes (injected "
                     "failure)", size);
        return NULL;
    }
    unsigned char *p = realloc(base, size + BL_HDR);
    if (!p) {
        bl_ctx_error(ctx, BL_ENOMEM, "out of memory growing a block to %zu bytes", size);
        return NULL;
    }
    memcpy(p, &size, sizeof size);
    account(ctx, size, old); /* counted as one more allocation event */
    bl_mem_advise_huge(p, size + BL_HDR);
    return p + BL_HDR;
}

int bl_grow(bl_ctx *ctx, void **arr, int *cap, int need, size_t sz, const char *what)
{
    if (need <= *cap) return BL_OK;
    if (need < 0 || sz == 0 || (size_t)need > (size_t)-1 / sz)
        return bl_ctx_error(ctx, BL_ENOMEM, "%s: %d entries are too many", what ? what : "array",
                            need);
    size_t nc = *cap > 0 ? (size_t)*cap : 16;
    while (nc < (size_t)need) nc *= 2;
    if (nc > INT_MAX) nc = INT_MAX;
    if (nc > (size_t)-1 / sz) nc = (size_t)need;
    void *p = bl_realloc(ctx, *arr, nc * sz);
    if (!p) return BL_ENOMEM;
    *arr = p;
    *cap = (int)nc;
    return BL_OK;
}

void bl_free(bl_ctx *ctx, void *ptr)
{
    if (!ptr) return;
    unsigned char *base = (unsigned char *)ptr - BL_HDR;
    size_t old;
    memcpy(&old, base, sizeof old);
    account(ctx, 0, old);
    free(base);
}

double bl_time_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
