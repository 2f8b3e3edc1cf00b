/*
 * test_progress.c -- progress reporter output in line mode and bar mode (written to a
 * temporary file instead of stderr), quiet mode, ETA formatting and interrupt polling.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bl_test.h"
#include "progress.h"

static char *slurp(FILE *f)
{
    fflush(f);
    long n = ftell(f);
    rewind(f);
    char *s = calloc((size_t)n + 1, 1);
    if (fread(s, 1, (size_t)n, f) != (size_t)n) s[0] = '\0';
    return s;
}

static void test_line_mode(void)
{
    bl_ctx *c = bl_ctx_new();
    c->progress_tty = 0;
    FILE *f = tmpfile();
    bl_progress p;
    bl_progress_begin(&p, c, f, "factorization", 100, "cols");
    for (int i = 1; i <= 100; i++) ASSERT_EQ_INT(bl_progress_update(&p, i), BL_OK);
    bl_progress_end(&p);
    char *s = slurp(f);
    ASSERT_STR_CONTAINS(s, "factorization: started (100 cols)\n");
    ASSERT_STR_CONTAINS(s, "factorization: done in ");
    ASSERT_TRUE(strchr(s, '\r') == NULL); /* no redraws in logs */
    free(s);
    fclose(f);
    bl_ctx_free(&c);
}

static void test_bar_mode(void)
{
    bl_ctx *c = bl_ctx_new();
    c->progress_tty = 1;
    FILE *f = tmpfile();
    bl_progress p;
    bl_progress_begin(&p, c, f, "eigen solve", 10, "it");
    bl_progress_update(&p, 5);
    usleep(120000); /* past the 0.1 s redraw limit */
    bl_progress_update(&p, 5);
    bl_progress_end(&p);
    char *s = slurp(f);
    ASSERT_STR_CONTAINS(s, "\reigen solve");
    ASSERT_STR_CONTAINS(s, "[###############...............]  50%");
    ASSERT_STR_CONTAINS(s, "ETA ");
    ASSERT_STR_CONTAINS(s, "[##############################] 100%");
    free(s);
    fclose(f);
    /* a label longer than the 24-column pad is printed whole (issue 13: "modal: Sturm
     * count (MUMP") */
    f = tmpfile();
    bl_progress_begin(&p, c, f, "modal: Sturm count (MUMPS)", 4, "solves");
    bl_progress_update(&p, 1);
    bl_progress_end(&p);
    s = slurp(f);
    ASSERT_STR_CONTAINS(s, "\rmodal: Sturm count (MUMPS) [");
    free(s);
    fclose(f);
    bl_ctx_free(&c);
}

static void test_quiet_and_interrupt(void)
{
    bl_ctx *c = bl_ctx_new();
    c->quiet = 1;
    FILE *f = tmpfile();
    bl_progress p;
    bl_progress_begin(&p, c, f, "time integration", 1000, "steps");
    ASSERT_EQ_INT(bl_progress_update(&p, 1), BL_OK);
    bl_ctx_interrupt(c);
    ASSERT_EQ_INT(bl_progress_update(&p, 2), BL_EINTR);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "interrupted by user during time integration");
    bl_progress_end(&p);
    fflush(f);
    ASSERT_EQ_INT(ftell(f), 0); /* quiet: nothing written */
    fclose(f);
    bl_ctx_free(&c);
}

static void test_time_format(void)
{
    char b[16];
    bl_progress_format_time(0, b, sizeof b);
    ASSERT_TRUE(strcmp(b, "0:00") == 0);
    bl_progress_format_time(75.4, b, sizeof b);
    ASSERT_TRUE(strcmp(b, "1:15") == 0);
    bl_progress_format_time(3725, b, sizeof b);
    ASSERT_TRUE(strcmp(b, "1:02:05") == 0);
    bl_progress_format_time(-1, b, sizeof b);
    ASSERT_TRUE(strcmp(b, "--:--") == 0);
}

int main(void)
{
    test_line_mode();
    test_bar_mode();
    test_quiet_and_interrupt();
    test_time_format();
    return BL_TEST_END();
}
