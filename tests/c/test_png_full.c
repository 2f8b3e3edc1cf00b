/*
 * test_png_full.c -- a PNG write that runs out of room (the file-size limit RLIMIT_FSIZE,
 * which fails write(2) with EFBIG exactly as a full disk fails it with ENOSPC) must say why
 * ("File too large", not only libpng's "Write Error"), leave no temporary file and keep the
 * previous file as it was (core/atomic.c: temp + rename).
 */
#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include "bl_test.h"
#include "image.h"

static int count_tmp(const char *dir, const char *stem)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) n += strncmp(e->d_name, stem, strlen(stem)) == 0 &&
                                               strstr(e->d_name, ".tmp") != NULL;
    if (d) closedir(d);
    return n;
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_image *small = NULL, *big = NULL;
    ASSERT_EQ_INT(bl_image_new(ctx, 8, 8, 0x336699, &small), 0);
    ASSERT_EQ_INT(bl_image_new(ctx, 600, 400, 0, &big), 0);
    for (int i = 0; big && i < big->w * big->h * 3; i++)   /* noise: does not compress */
        big->px[i] = (unsigned char)((i * 2654435761u) >> 13);
    const char *path = BL_TEST_TMP "/png_full.png";
    ASSERT_EQ_INT(bl_png_write(ctx, small, path), 0);
    struct stat s0;
    ASSERT_EQ_INT(stat(path, &s0), 0);

    signal(SIGXFSZ, SIG_IGN);   /* the write then fails with EFBIG instead of a signal */
    struct rlimit old, lim;
    getrlimit(RLIMIT_FSIZE, &old);
    lim = old;
    lim.rlim_cur = 20000;       /* bytes: the noisy 600 x 400 PNG needs ~700 kB */
    ASSERT_EQ_INT(setrlimit(RLIMIT_FSIZE, &lim), 0);
    int st = bl_png_write(ctx, big, path);
    setrlimit(RLIMIT_FSIZE, &old);
    ASSERT_EQ_INT(st, BL_EIO);
    printf("message: %s\n", bl_ctx_message(ctx));
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "png_full.png");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "File too large");
    struct stat s1;
    ASSERT_EQ_INT(stat(path, &s1), 0);
    ASSERT_TRUE(s1.st_size == s0.st_size);          /* the previous file is kept */
    ASSERT_EQ_INT(count_tmp(BL_TEST_TMP, "png_full.png"), 0);   /* no temporary left */
    bl_image_free(&small);
    bl_image_free(&big);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
