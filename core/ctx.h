/*
 * ctx.h -- the ballast core context: status codes, error messages with their cause,
 * options, statistics, the interrupt flag and allocation accounting.
 *
 * Every core routine that can fail takes a bl_ctx* and returns a status (0 ok, negative
 * error, positive warning).  On error it records a human-readable message naming where and
 * what (file:line, element id, field) with bl_ctx_error(); the caller (usually a Lua
 * binding) frees its temporaries and reports bl_ctx_message().  Core never exits, aborts
 * or longjmps, and keeps no global state: two contexts can live in one process.
 */
#ifndef BL_CTX_H
#define BL_CTX_H

#include <signal.h>
#include <stdarg.h>
#include <stddef.h>

/* Status codes.  Errors are negative, warnings positive. */
enum {
    BL_OK = 0,
    BL_ENOMEM = -1,     /* allocation failed */
    BL_EINVAL = -2,     /* bad argument or parameter */
    BL_EIO = -3,        /* file could not be read or written */
    BL_EPARSE = -4,     /* malformed input file */
    BL_ESINGULAR = -5,  /* singular or under-constrained system */
    BL_EINTR = -6,      /* interrupted by the user (Ctrl-C) */
    BL_EDIVERGE = -7,   /* a time integration or iteration diverged */
    BL_ESTATE = -8,     /* object used in the wrong state */
    BL_EUNSUP = -9,     /* unsupported feature or format */
    BL_WNOCONV = 1      /* warning: iteration did not converge to tolerance */
};

#define BL_MSG_MAX 1024
#define BL_STAT_MAX 32

typedef struct bl_ctx bl_ctx;

struct bl_ctx {
    int status;                 /* last status recorded with bl_ctx_error */
    char msg[BL_MSG_MAX];       /* message of the last error/warning */
    volatile sig_atomic_t interrupt;  /* set asynchronously (signal handler), polled by loops */
    /* options */
    int quiet;                  /* 1: no progress output */
    int progress_tty;           /* -1 auto-detect, 0 force line mode, 1 force bar mode */
    int verbose;
    /* allocation accounting (bytes) */
    size_t alloc_current, alloc_peak, alloc_count;
    /* failure injection (tests only, bl_ctx_fail_alloc_after): allocations left before the
     * one that fails (0: disarmed), and how many failures were injected since arming */
    long fault_countdown, fault_hits, fault_lib_hits;  /* lib: of those, CHOLMOD's */
    /* named statistics: the last values of timings, counts, residuals of the latest run */
    int nstats;
    char stat_name[BL_STAT_MAX][32];
    double stat_value[BL_STAT_MAX];
};

/* Allocate a context with default options (progress auto, not quiet).  Owned by the
 * caller; free with bl_ctx_free.  Returns NULL only when out of memory. */
bl_ctx *bl_ctx_new(void);
/* Free a context (NULL allowed) and set *ctx to NULL. */
void bl_ctx_free(bl_ctx **ctx);

/* Record an error or warning: printf-style message.  Returns `status` so that callers can
 * write `return bl_ctx_error(ctx, BL_EINVAL, "...")`.  ctx may be NULL (message dropped). */
int bl_ctx_error(bl_ctx *ctx, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Record an error located in an input file: "file:LINE: message" (the form every parser
 * reports, so editors can jump to it).  The va_list form is for parsers' own variadic
 * wrappers.  Both return `status`. */
int bl_ctx_error_at(bl_ctx *ctx, int status, const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
int bl_ctx_verror_at(bl_ctx *ctx, int status, const char *file, int line, const char *fmt,
                     va_list ap);
/* Prefix the current message with more context ("while reading x.inp: " + old message). */
int bl_ctx_wrap(bl_ctx *ctx, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* The message of the last error ("" if none).  Owned by the context. */
const char *bl_ctx_message(const bl_ctx *ctx);
/* Clear status, message and interrupt flag. */
void bl_ctx_clear(bl_ctx *ctx);
/* Name of a status code ("BL_EINVAL"). */
const char *bl_status_name(int status);

/* Interrupt: bl_ctx_interrupt is async-signal-safe.  bl_ctx_check_interrupt returns
 * BL_EINTR (and records "interrupted by user during <what>") when the flag is set, else 0;
 * the flag is consumed. */
void bl_ctx_interrupt(bl_ctx *ctx);
int bl_ctx_check_interrupt(bl_ctx *ctx, const char *what);

/* Statistics: set (or overwrite) a named value; get returns 0 and stores it, or -1. */
void bl_ctx_stat_set(bl_ctx *ctx, const char *name, double value);
int bl_ctx_stat_get(const bl_ctx *ctx, const char *name, double *value);

/* Counted allocation.  Memory from bl_malloc/bl_calloc/bl_realloc must be released with
 * bl_free on the same context.  They record an error (BL_ENOMEM, with the size) and return
 * NULL on failure.  bl_free accepts NULL. */
void *bl_malloc(bl_ctx *ctx, size_t size);
void *bl_calloc(bl_ctx *ctx, size_t n, size_t size);
void *bl_realloc(bl_ctx *ctx, void *p, size_t size);
void bl_free(bl_ctx *ctx, void *p);
/* Ask the kernel for transparent huge pages (2 MB) on the whole 2 MB pages inside the block
 * [p, p + size) when it is at least BL_HUGE_MIN bytes; no effect elsewhere.  First touch of
 * a 4 kB page costs ~15 us on the paravirtualized build machines (512 MB: 2.0 s against
 * 0.2 s with huge pages, measured), and Debian's default THP mode is "madvise", so large
 * arrays ask for them: bl_malloc/bl_realloc do, and so do CHOLMOD's hooks (cholmod_hooks.c).
 * The host behind these VMs backs guest memory lazily, so even a huge page costs ~1.6 ms per
 * MB when first touched (measured; 1.0 ms per MB when two threads touch).  A block of
 * BL_PREFAULT_MIN bytes or more (a factor's values, a Lanczos basis) is therefore also
 * populated by a detached helper thread (madvise MADV_POPULATE_WRITE, in 32 MB chunks from
 * its start) on machines with two cores or more: the faults are taken on the other core while
 * the caller starts filling the block from its start.  Populating changes no data (it maps
 * zero pages where none are mapped yet and leaves mapped ones alone), so it may run while
 * the block is written; it stops when the block is freed. */
#define BL_HUGE_MIN ((size_t)8 << 20)
#define BL_PREFAULT_MIN ((size_t)64 << 20)
void bl_mem_advise_huge(void *p, size_t size);
/* Grow the array *arr of entries of sz bytes, capacity *cap, to hold at least `need`
 * entries: the capacity doubles (from 16); new entries are NOT initialized (zeroing the
 * spare capacity would touch its pages: +2 % peak memory in bench_assembly).  Refuses with
 * BL_ENOMEM and a message naming `what` a negative need or one beyond INT_MAX entries or
 * SIZE_MAX bytes (counts read from files or given by users cannot overflow here). */
int bl_grow(bl_ctx *ctx, void **arr, int *cap, int need, size_t sz, const char *what);

/* Failure injection, for tests (SQLite's "malloc failure" testing): the n-th counted
 * allocation from now (n >= 1: bl_malloc, bl_calloc, bl_realloc, bl_grow, and CHOLMOD's own
 * allocations, see below) fails as if the system were out of memory: NULL and BL_ENOMEM with
 * the message "out of memory allocating .. bytes (injected failure)"; the allocations after
 * it succeed again (one shot), so an error that is not propagated shows up as a run that
 * "succeeds" with ctx->fault_hits > 0 (CHOLMOD recovers from some failures itself, e.g. by
 * trying another ordering: fault_lib_hits).  n = 0 disarms.  Arming clears the counts.
 * CHOLMOD (SuiteSparse 5: one process-wide SuiteSparse_config allocator, no per-call
 * context) is routed through the same countdown while a context is armed: the most recently
 * armed context is the process's fault context (bl_ctx_fault_context) and
 * bl_ctx_fault_tick() is what the allocator hooks of core/fe (bl_cholmod_hooks, assembly.h)
 * call.  Not thread-safe; never armed outside tests. */
void bl_ctx_fail_alloc_after(bl_ctx *ctx, long n);
/* The environment variable BALLAST_FAIL_ALLOC=n arms every new context (bl_ctx_new) the same
 * way, so a whole `ballast` script can be run with its n-th allocation failing
 * (tests/py/test_fault_inject_lua.py); unset in normal use. */
/* The armed context (NULL when none). */
bl_ctx *bl_ctx_fault_context(void);
/* One allocation attempt on ctx (lib = 1: by a library's allocator hook): returns 1 (and
 * counts the hit) when it must fail. */
int bl_ctx_fault_tick(bl_ctx *ctx, int lib);

/* Wall-clock seconds (monotonic) for timings. */
double bl_time_now(void);

#endif
