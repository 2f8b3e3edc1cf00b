/*
 * test_ctx.c -- the core context: messages, wrap, status names, interrupt, statistics and
 * allocation accounting (exact byte counts: the accounting is the thing under test).
 */
#include <stdint.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

#include "bl_test.h"
#include "ctx.h"

static void test_messages(void)
{
    bl_ctx *c = bl_ctx_new();
    ASSERT_TRUE(c != NULL);
    ASSERT_EQ_INT(c->status, BL_OK);
    ASSERT_TRUE(strcmp(bl_ctx_message(c), "") == 0);
    int st = bl_ctx_error(c, BL_EINVAL, "element %d: Jacobian %.3g <= 0", 42, -1.5);
    ASSERT_EQ_INT(st, BL_EINVAL);
    ASSERT_EQ_INT(c->status, BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "element 42: Jacobian -1.5 <= 0");
    bl_ctx_wrap(c, "model.inp:%d: ", 17);
    ASSERT_TRUE(strcmp(bl_ctx_message(c), "model.inp:17: element 42: Jacobian -1.5 <= 0") == 0);
    /* very long messages are truncated, never overflow */
    char big[4000];
    memset(big, 'x', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    bl_ctx_error(c, BL_EIO, "%s", big);
    ASSERT_EQ_INT(strlen(bl_ctx_message(c)), BL_MSG_MAX - 1);
    bl_ctx_wrap(c, "prefix: ");
    ASSERT_EQ_INT(strlen(bl_ctx_message(c)), BL_MSG_MAX - 1);
    ASSERT_TRUE(strncmp(bl_ctx_message(c), "prefix: xxx", 11) == 0);
    ASSERT_TRUE(strcmp(bl_status_name(BL_ESINGULAR), "BL_ESINGULAR") == 0);
    ASSERT_TRUE(strcmp(bl_status_name(BL_WNOCONV), "BL_WNOCONV") == 0);
    /* located errors: the "file:LINE: message" form the parsers use */
    ASSERT_EQ_INT(bl_ctx_error_at(c, BL_EPARSE, "track.inp", 12, "expected %d numbers", 3),
                  BL_EPARSE);
    ASSERT_TRUE(strcmp(bl_ctx_message(c), "track.inp:12: expected 3 numbers") == 0);
    bl_ctx_clear(c);
    ASSERT_EQ_INT(c->status, BL_OK);
    ASSERT_TRUE(bl_ctx_message(c)[0] == '\0');
    /* NULL context: errors are still returned */
    ASSERT_EQ_INT(bl_ctx_error(NULL, BL_EIO, "x"), BL_EIO);
    bl_ctx_free(&c);
    ASSERT_TRUE(c == NULL);
    bl_ctx_free(&c); /* NULL is fine */
    bl_ctx_free(NULL);
}

static void test_interrupt_and_stats(void)
{
    bl_ctx *c = bl_ctx_new();
    ASSERT_EQ_INT(bl_ctx_check_interrupt(c, "eigen solve"), BL_OK);
    bl_ctx_interrupt(c);
    ASSERT_EQ_INT(bl_ctx_check_interrupt(c, "eigen solve"), BL_EINTR);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "interrupted by user during eigen solve");
    ASSERT_EQ_INT(bl_ctx_check_interrupt(c, "eigen solve"), BL_OK); /* consumed */
    double v = 0;
    ASSERT_EQ_INT(bl_ctx_stat_get(c, "factor_s", &v), -1);
    bl_ctx_stat_set(c, "factor_s", 1.25);
    bl_ctx_stat_set(c, "solves", 10);
    bl_ctx_stat_set(c, "factor_s", 2.5);
    ASSERT_EQ_INT(bl_ctx_stat_get(c, "factor_s", &v), 0);
    ASSERT_NEAR(v, 2.5, 0);
    ASSERT_EQ_INT(c->nstats, 2);
    bl_ctx_free(&c);
}

static void test_alloc(void)
{
    bl_ctx *c = bl_ctx_new();
    double *a = bl_malloc(c, 100 * sizeof(double));
    ASSERT_TRUE(a != NULL);
    ASSERT_TRUE(((uintptr_t)a & 15u) == 0); /* 16-byte aligned for SIMD */
    ASSERT_EQ_INT(c->alloc_current, 800);
    int *b = bl_calloc(c, 50, sizeof(int));
    ASSERT_EQ_INT(c->alloc_current, 1000);
    int allzero = 1;
    for (int i = 0; i < 50; i++) allzero &= b[i] == 0;
    ASSERT_TRUE(allzero);
    a = bl_realloc(c, a, 200 * sizeof(double));
    ASSERT_EQ_INT(c->alloc_current, 1800);
    ASSERT_EQ_INT(c->alloc_peak, 1800);
    bl_free(c, a);
    ASSERT_EQ_INT(c->alloc_current, 200);
    bl_free(c, b);
    bl_free(c, NULL);
    ASSERT_EQ_INT(c->alloc_current, 0);
    ASSERT_EQ_INT(c->alloc_peak, 1800);
    ASSERT_EQ_INT(c->alloc_count, 3);
    /* impossible sizes fail with a message, not a crash */
    void *huge = bl_calloc(c, (size_t)1 << 62, 64);
    ASSERT_TRUE(huge == NULL);
    ASSERT_EQ_INT(c->status, BL_ENOMEM);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "overflows");
    bl_ctx_free(&c);
}

/* kB of transparent huge pages backing the mapping that holds p (/proc/self/smaps), -1 if
 * the mapping was not found */
static long huge_kb_at(const void *p)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (!f) return -1;
    char line[512];
    int in = 0;
    long kb = -1;
    while (fgets(line, sizeof line, f)) {
        unsigned long lo, hi;
        if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2 && strchr(line, '-') < strchr(line, ' '))
            in = (uintptr_t)p >= lo && (uintptr_t)p < hi;
        else if (in && sscanf(line, "AnonHugePages: %ld kB", &kb) == 1)
            break;
    }
    fclose(f);
    return kb;
}

/* bl_malloc asks for huge pages on large blocks (ctx.h bl_mem_advise_huge): where the kernel
 * offers them on request (THP "madvise" or "always", as on Debian 12), a touched 64 MB
 * block is backed by them; a small block is left alone.  Under AddressSanitizer the blocks
 * come from its own allocator and only the contents are checked. */
static void test_huge_pages(void)
{
    bl_ctx *c = bl_ctx_new();
    size_t n = (size_t)64 << 20;
    unsigned char *big = bl_malloc(c, n);
    ASSERT_TRUE(big != NULL);
    if (!big) return;
    memset(big, 7, n);
    ASSERT_TRUE(big[0] == 7 && big[n - 1] == 7);
    char mode[128] = "";
    FILE *f = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    if (f) {
        if (!fgets(mode, sizeof mode, f)) mode[0] = 0;
        fclose(f);
    }
    int offered = strstr(mode, "[madvise]") || strstr(mode, "[always]");
#if defined(__SANITIZE_ADDRESS__)
    offered = 0;
#endif
    long kb = huge_kb_at(big + n / 2);
    printf("THP mode: %s64 MB block: %ld kB in huge pages\n", mode, kb);
    if (offered) ASSERT_TRUE(kb >= 32 * 1024);   /* at least half of the block */
    bl_free(c, big);
    ASSERT_EQ_INT(c->alloc_current, 0);
    bl_ctx_free(&c);
}

/* A block of BL_PREFAULT_MIN bytes or more is populated by a helper thread (ctx.h): its pages
 * become resident without being touched here, and bytes written while the helper runs are
 * kept (populating changes no data).  Under AddressSanitizer only the contents are checked. */
static void test_prefault(void)
{
    bl_ctx *c = bl_ctx_new();
    size_t n = (size_t)128 << 20, pg = (size_t)sysconf(_SC_PAGESIZE);
    unsigned char *big = bl_malloc(c, n);
    ASSERT_TRUE(big != NULL);
    if (!big) return;
    /* markers in the first quarter only (a touched byte maps its whole 2 MB huge page) */
    for (size_t o = 0; o < n / 4; o += (size_t)1 << 20) big[o] = (unsigned char)(o >> 20 | 1);
    /* the pages of the middle 64 MB, which this test does not touch */
    unsigned char *lo = big + n / 4, *vec = malloc(n / 2 / pg + 1);
    uintptr_t a = ((uintptr_t)lo + pg - 1) & ~(uintptr_t)(pg - 1);
    size_t len = n / 2 - pg, res = 0, tot = len / pg;
    double t0 = bl_time_now();
    while (bl_time_now() - t0 < 20) {
        res = 0;
        if (mincore((void *)a, len, vec) == 0)
            for (size_t i = 0; i < tot; i++) res += vec[i] & 1;
        if (res == tot) break;
        struct timespec d = {0, 20000000};
        nanosleep(&d, NULL);
    }
    int sched = sysconf(_SC_NPROCESSORS_ONLN) >= 2;
#if defined(__SANITIZE_ADDRESS__)
    sched = 0;
#endif
    printf("prefault: %zu of %zu pages resident after %.2f s (%s)\n", res, tot,
           bl_time_now() - t0, sched ? "checked" : "not checked here");
    if (sched) ASSERT_EQ_INT(res, tot);
    size_t bad = 0;
    for (size_t o = 0; o < n / 4; o += (size_t)1 << 20) bad += big[o] != (unsigned char)(o >> 20 | 1);
    ASSERT_EQ_INT(bad, 0);
    free(vec);
    bl_free(c, big);
    bl_ctx_free(&c);
}

int main(void)
{
    test_messages();
    test_interrupt_and_stats();
    test_alloc();
    test_huge_pages();
    test_prefault();
    return BL_TEST_END();
}
