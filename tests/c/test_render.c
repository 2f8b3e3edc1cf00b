/*
 * test_render.c -- the OSMesa renderer, headless: exterior-face extraction (closed form face
 * counts, outward orientation), framing of a known camera (mesh occupies the region the
 * fit rule predicts, computed by hand here), colour bar extremes (viridis end colours of
 * the published table: #440154 and #fde725), colours that follow the field (flat shading:
 * pixel colour = colour map of the field at that point), deformed vs undeformed images
 * (they differ only where the displacement is), a reference PNG compared with a tolerance
 * (a regression guard: actual and diff PNGs written to the test directory on failure;
 * BALLAST_UPDATE_REFS=1 rewrites the reference), bad input (wrong field length, zero size,
 * unwritable path: clear errors, no file left behind).
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bl_test.h"
#include "colormap.h"
#include "render.h"

typedef struct mesh {
    int nn, nh;
    double *x;
    int *hex;
} mesh;

/* Block [0,L]x[0,W]x[0,H] of nx*ny*nz hexes, C3D8 order. */
static mesh block(int nx, int ny, int nz, double L, double W, double H)
{
    mesh m;
    m.nn = (nx + 1) * (ny + 1) * (nz + 1);
    m.nh = nx * ny * nz;
    m.x = malloc(sizeof(double) * 3 * (size_t)m.nn);
    m.hex = malloc(sizeof(int) * 8 * (size_t)m.nh);
#define ID(i, j, k) ((i) + (nx + 1) * ((j) + (ny + 1) * (k)))
    for (int k = 0; k <= nz; k++)
        for (int j = 0; j <= ny; j++)
            for (int i = 0; i <= nx; i++) {
                double *p = m.x + 3 * ID(i, j, k);
                p[0] = L * i / nx, p[1] = W * j / ny, p[2] = H * k / nz;
            }
    int e = 0;
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                int *h = m.hex + 8 * e++;
                h[0] = ID(i, j, k), h[1] = ID(i + 1, j, k), h[2] = ID(i + 1, j + 1, k);
                h[3] = ID(i, j + 1, k), h[4] = ID(i, j, k + 1), h[5] = ID(i + 1, j, k + 1);
                h[6] = ID(i + 1, j + 1, k + 1), h[7] = ID(i, j + 1, k + 1);
            }
#undef ID
    return m;
}

static void mesh_free(mesh *m)
{
    free(m->x);
    free(m->hex);
}

static int colour_near(unsigned a, unsigned b, int tol)
{
    for (int s = 0; s < 24; s += 8)
        if (abs((int)((a >> s) & 255) - (int)((b >> s) & 255)) > tol) return 0;
    return 1;
}

/* Bounding box of the pixels that differ from the background colour. */
static int content_box(const bl_image *img, unsigned bg, int x1max, int b[4])
{
    b[0] = b[1] = 1 << 30;
    b[2] = b[3] = -1;
    int n = 0;
    for (int y = 0; y < img->h; y++)
        for (int x = 0; x < x1max; x++)
            if (!colour_near(bl_image_get(img, x, y), bg, 8)) {
                if (x < b[0]) b[0] = x;
                if (y < b[1]) b[1] = y;
                if (x > b[2]) b[2] = x;
                if (y > b[3]) b[3] = y;
                n++;
            }
    return n;
}

static void test_faces(bl_ctx *ctx)
{
    /* closed form: a block of nx*ny*nz hexes has 2(nx ny + ny nz + nz nx) exterior faces */
    int dims[3][3] = {{1, 1, 1}, {2, 1, 1}, {7, 3, 5}};
    for (int c = 0; c < 3; c++) {
        int nx = dims[c][0], ny = dims[c][1], nz = dims[c][2];
        mesh m = block(nx, ny, nz, nx, ny, nz);
        bl_scene *s;
        ASSERT_EQ_INT(bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s), 0);
        ASSERT_EQ_INT(bl_scene_nfaces(s), 2 * (nx * ny + ny * nz + nz * nx));
        /* outward: (face normal) . (face centre - block centre) > 0 for every face */
        int outward = 0;
        for (int f = 0; f < bl_scene_nfaces(s); f++) {
            int q[4];
            bl_scene_face(s, f, q, NULL);
            double a[3], b[3], cc[3] = {0, 0, 0}, n[3];
            for (int k = 0; k < 3; k++) {
                a[k] = m.x[3 * q[2] + k] - m.x[3 * q[0] + k];
                b[k] = m.x[3 * q[3] + k] - m.x[3 * q[1] + k];
                for (int i = 0; i < 4; i++) cc[k] += 0.25 * m.x[3 * q[i] + k];
            }
            n[0] = a[1] * b[2] - a[2] * b[1];
            n[1] = a[2] * b[0] - a[0] * b[2];
            n[2] = a[0] * b[1] - a[1] * b[0];
            double d = n[0] * (cc[0] - 0.5 * nx) + n[1] * (cc[1] - 0.5 * ny) + n[2] * (cc[2] - 0.5 * nz);
            outward += d > 0;
        }
        ASSERT_EQ_INT(outward, bl_scene_nfaces(s));
        bl_scene_free(&s);
        mesh_free(&m);
    }
    /* bad connectivity is an error naming the hex */
    mesh m = block(1, 1, 1, 1, 1, 1);
    m.hex[5] = 99;
    bl_scene *s = NULL;
    ASSERT_EQ_INT(bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "hex 0 node 6 is 99");
    ASSERT_TRUE(s == NULL);
    mesh_free(&m);
    bl_ctx_clear(ctx);
}

static void test_framing(bl_ctx *ctx, bl_renderer *r)
{
    /* Top view, orthographic, of a 2 x 1 (x 0.5 high) block in a 200 x 100 image, no field
     * (no colour bar), no title.  Fit rule (camera.c): half height = max(0.5, 1/2) * 1.06
     * = 0.53 m over 50 px, so the block spans x = 100 +- 1.0/0.53*50 = 100 +- 94.34 px and
     * y = 50 +- 0.5/0.53*50 = 50 +- 47.17 px. */
    mesh m = block(4, 2, 1, 2.0, 1.0, 0.5);
    bl_scene *s;
    bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s);
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 200, o.height = 100;
    o.camera.preset = BL_CAM_TOP;
    bl_image *img = NULL;
    bl_view v;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, &v, NULL), 0);
    if (img) {
        int b[4];
        ASSERT_TRUE(content_box(img, 0xffffff, img->w, b) > 1000);
        ASSERT_ABS(b[0], 100 - 94.34, 1.5);
        ASSERT_ABS(b[2] + 1, 100 + 94.34, 1.5);
        ASSERT_ABS(b[1], 50 - 47.17, 1.5);
        ASSERT_ABS(b[3] + 1, 50 + 47.17, 1.5);
        /* x runs to the right and y up in the top view: project (2, 1, 0.5) */
        double px, py;
        bl_view_project(&v, (double[3]){2, 1, 0.5}, &px, &py);
        ASSERT_ABS(px, 194.34, 0.01);
        ASSERT_ABS(py, 2.83, 0.01);
    }
    bl_image_free(&img);
    /* side view, perspective: the block is centred and fits with a margin */
    o.camera.preset = BL_CAM_SIDE;
    o.camera.perspective = 1;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, &v, NULL), 0);
    if (img) {
        int b[4];
        content_box(img, 0xffffff, img->w, b);
        ASSERT_ABS(0.5 * (b[0] + b[2] + 1), 100, 2.0);
        ASSERT_TRUE(b[0] >= 2 && b[2] <= 197 && b[0] < 20);
    }
    bl_image_free(&img);
    bl_scene_free(&s);
    mesh_free(&m);
}

/* Field = x on a block seen from the top with flat colours: pixel = colour map(x). */
static void test_colours(bl_ctx *ctx, bl_renderer *r)
{
    mesh m = block(8, 2, 1, 4.0, 1.0, 0.2);
    double *f = malloc(sizeof(double) * (size_t)m.nn);
    for (int n = 0; n < m.nn; n++) f[n] = 10 + 5 * m.x[3 * n];  /* 10 .. 30 */
    bl_scene *s;
    bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s);
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 400, o.height = 200;
    o.camera.preset = BL_CAM_TOP;
    o.field = f, o.field_n = m.nn, o.field_label = "x", o.units = "m";
    o.lighting = 0, o.edges = 0;
    bl_image *img = NULL;
    bl_view v;
    double range[2];
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, &v, range), 0);
    ASSERT_NEAR(range[0], 10, 1e-12);
    ASSERT_NEAR(range[1], 30, 1e-12);
    if (img) {
        int good = 0;
        for (int i = 1; i <= 9; i++) {
            double X = 4.0 * i / 10, px, py;
            bl_view_project(&v, (double[3]){X, 0.5, 0.2}, &px, &py);
            unsigned want = bl_colormap_rgb(bl_colormap_find("viridis"), X / 4.0);
            unsigned got = bl_image_get(img, (int)px, (int)py);
            if (colour_near(got, want, 6)) good++;
            else fprintf(stderr, "x = %g: pixel %06x, viridis %06x\n", X, got, want);
        }
        ASSERT_EQ_INT(good, 9);
        /* colour bar: the published viridis ends #fde725 (top) and #440154 (bottom) are
         * both present right of the mesh, yellow above purple */
        int yy = -1, yp = -1;
        for (int y = 0; y < img->h; y++)
            for (int x = v.vx + v.vw; x < img->w; x++) {
                unsigned c = bl_image_get(img, x, y);
                if (yy < 0 && colour_near(c, 0xfde725, 3)) yy = y;
                if (colour_near(c, 0x440154, 3)) yp = y;
            }
        ASSERT_TRUE(yy >= 0 && yp >= 0 && yy < yp);
        ASSERT_TRUE(yp - yy > img->h / 2);
    }
    bl_image_free(&img);
    /* lit: still hot where high -- the right end is brighter/yellower than the left */
    o.lighting = 1;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, &v, NULL), 0);
    if (img) {
        double pl, pr, py;
        bl_view_project(&v, (double[3]){0.3, 0.5, 0.2}, &pl, &py);
        bl_view_project(&v, (double[3]){3.7, 0.5, 0.2}, &pr, &py);
        unsigned cl = bl_image_get(img, (int)pl, (int)py), cr = bl_image_get(img, (int)pr, (int)py);
        ASSERT_TRUE(((cr >> 16) & 255) > ((cl >> 16) & 255) + 100);
        ASSERT_TRUE(((cr >> 8) & 255) > ((cl >> 8) & 255) + 100);
    }
    bl_image_free(&img);
    free(f);
    bl_scene_free(&s);
    mesh_free(&m);
}

/* A bump displacement on the right half only: images differ only there. */
static void test_deformed(bl_ctx *ctx, bl_renderer *r)
{
    mesh m = block(20, 2, 2, 10.0, 1.0, 1.0);
    double *u = calloc(3 * (size_t)m.nn, sizeof(double));
    for (int n = 0; n < m.nn; n++) {
        double X = m.x[3 * n];
        if (X > 6) u[3 * n + 2] = -0.5 * sin(M_PI * (X - 6) / 4);
    }
    bl_scene *s;
    bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s);
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 400, o.height = 160;
    o.camera.preset = BL_CAM_SIDE;
    o.camera.has_box = 1;  /* same framing for both images */
    o.show_scale = 0;      /* and no caption band naming the magnification in one only */
    double bx[6] = {0, 0, -0.6, 10, 1, 1};
    memcpy(o.camera.box, bx, sizeof bx);
    bl_image *a = NULL, *b = NULL;
    bl_view v;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &a, &v, NULL), 0);
    o.disp = u, o.scale = 1;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &b, NULL, NULL), 0);
    if (a && b) {
        double x6, py;
        bl_view_project(&v, (double[3]){6, 0, 0}, &x6, &py);
        int left = 0, right = 0;
        for (int y = 0; y < a->h; y++)
            for (int x = 0; x < a->w; x++)
                if (!colour_near(bl_image_get(a, x, y), bl_image_get(b, x, y), 10)) {
                    if (x < x6 - 2) left++;
                    else right++;
                }
        ASSERT_EQ_INT(left, 0);
        ASSERT_TRUE(right > 500);
        /* the ghost (undeformed outline) adds grey lines only where the solid has moved */
        bl_image *g = NULL;
        o.ghost = 1;
        ASSERT_EQ_INT(bl_render_frame(r, s, &o, &g, NULL, NULL), 0);
        int gl = 0, gr = 0;
        for (int y = 0; g && y < g->h; y++)
            for (int x = 0; x < g->w; x++)
                if (!colour_near(bl_image_get(g, x, y), bl_image_get(b, x, y), 10)) {
                    if (x < x6 - 2) gl++;
                    else gr++;
                }
        ASSERT_EQ_INT(gl, 0);
        ASSERT_TRUE(gr > 50);
        bl_image_free(&g);
    }
    bl_image_free(&a);
    bl_image_free(&b);
    free(u);
    bl_scene_free(&s);
    mesh_free(&m);
}

static void test_reference(bl_ctx *ctx, bl_renderer *r)
{
    mesh m = block(6, 2, 2, 3.0, 1.0, 1.0);
    double *f = malloc(sizeof(double) * (size_t)m.nn), *u = calloc(3 * (size_t)m.nn, sizeof(double));
    for (int n = 0; n < m.nn; n++) {
        f[n] = m.x[3 * n + 2] * m.x[3 * n];
        u[3 * n + 2] = -0.05 * m.x[3 * n] * m.x[3 * n];
    }
    bl_scene *s;
    bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s);
    int beam[4] = {0, 1, 1, 2};
    bl_scene_add_lines(s, BL_LINE_BEAM, 2, beam, NULL, NULL);
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 240, o.height = 150;
    o.disp = u, o.scale = 2;
    o.field = f, o.field_n = m.nn, o.field_label = "f", o.units = "kPa";
    o.title = "reference";
    bl_image *img = NULL;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, NULL, NULL), 0);
    const char *ref = BL_SOURCE_DIR "/tests/data/render/block_iso.png";
    const char *upd = getenv("BALLAST_UPDATE_REFS");
    if (img && upd && *upd == '1') bl_png_write(ctx, img, ref);
    bl_image *want = NULL;
    ASSERT_EQ_INT(bl_png_read(ctx, ref, &want), 0);
    if (img && want) {
        int maxd;
        bl_image *diff = NULL;
        double frac = bl_image_compare(img, want, 40, &maxd, &diff);
        /* tolerance: Mesa/llvmpipe versions may move edges by a pixel */
        ASSERT_TRUE(frac >= 0 && frac < 0.02);
        if (!(frac >= 0 && frac < 0.02)) {
            if (frac < 0)
                fprintf(stderr, "reference mismatch: size %d x %d, reference %d x %d\n", img->w,
                        img->h, want->w, want->h);
            else
                fprintf(stderr, "reference mismatch: %.3f %% of pixels differ (max %d)\n",
                        100 * frac, maxd);
            bl_png_write(ctx, img, BL_TEST_TMP "/block_iso_actual.png");
            if (diff) bl_png_write(ctx, diff, BL_TEST_TMP "/block_iso_diff.png");
        }
        bl_image_free(&diff);
    }
    bl_image_free(&want);
    bl_image_free(&img);
    free(f);
    free(u);
    bl_scene_free(&s);
    mesh_free(&m);
}

/* Parts as categories: flat colours are the Tableau-10 palette entries, the legend shows a
 * swatch per part; the follow camera centres the wheel position. */
static void test_categories(bl_ctx *ctx, bl_renderer *r)
{
    mesh m = block(2, 1, 1, 2.0, 1.0, 1.0);
    double cell[2] = {1, 2};
    const char *names[2] = {"ballast", "slab"};
    bl_scene *s;
    bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s);
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 300, o.height = 150;
    o.camera.preset = BL_CAM_TOP;
    o.field = cell, o.field_n = 2, o.field_loc = BL_LOC_CELL, o.ncat = 2, o.cat_names = names;
    o.lighting = 0, o.edges = 0, o.field_label = "part";
    bl_image *img = NULL;
    bl_view v;
    double range[2];
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, &v, range), 0);
    ASSERT_NEAR(range[1], 2, 0);
    if (img) {
        double px, py;
        bl_view_project(&v, (double[3]){0.5, 0.5, 1}, &px, &py);
        ASSERT_TRUE(colour_near(bl_image_get(img, (int)px, (int)py), 0x1f77b4, 3));
        bl_view_project(&v, (double[3]){1.5, 0.5, 1}, &px, &py);
        ASSERT_TRUE(colour_near(bl_image_get(img, (int)px, (int)py), 0xff7f0e, 3));
        int sw0 = 0, sw1 = 0;
        for (int y = 0; y < img->h; y++)
            for (int x = v.vx + v.vw; x < img->w; x++) {
                sw0 += colour_near(bl_image_get(img, x, y), 0x1f77b4, 3);
                sw1 += colour_near(bl_image_get(img, x, y), 0xff7f0e, 3);
            }
        ASSERT_TRUE(sw0 > 20 && sw1 > 20);
    }
    bl_image_free(&img);
    o.camera.preset = BL_CAM_FOLLOW;
    o.camera.follow_x = 1.5;
    o.camera.follow_span = 1.0;
    ASSERT_EQ_INT(bl_render_frame(r, s, &o, &img, &v, NULL), 0);
    double px, py;
    /* framed box: x 1..2, y 0..1 (within span), z 0.5..1 (top span/2) */
    bl_view_project(&v, (double[3]){1.5, 0.5, 0.75}, &px, &py);
    ASSERT_ABS(px, v.vx + 0.5 * v.vw, 0.01);
    ASSERT_ABS(py, v.vy + 0.5 * v.vh, 0.01);
    bl_image_free(&img);
    bl_scene_free(&s);
    mesh_free(&m);
}

static int count_tmp_files(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    if (!d) return -1;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp-")) n++;
    closedir(d);
    return n;
}

static void test_errors(bl_ctx *ctx, bl_renderer *r)
{
    mesh m = block(2, 1, 1, 2, 1, 1);
    bl_scene *s;
    bl_scene_new(ctx, m.nn, m.x, m.nh, m.hex, NULL, NULL, 0, &s);
    double f[5] = {1, 2, 3, 4, 5};
    bl_render_opts o;
    bl_render_opts_default(&o);
    o.width = 64, o.height = 64;
    o.field = f, o.field_n = 5;
    const char *out = BL_TEST_TMP "/c_render_bad.png";
    remove(out);
    ASSERT_EQ_INT(bl_render_png(r, s, &o, out), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "the field has 5 values; expected 12 (one per node)");
    ASSERT_TRUE(access(out, F_OK) != 0);
    o.field = NULL;
    o.width = 0;
    ASSERT_EQ_INT(bl_render_png(r, s, &o, out), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "image size 0 x 64");
    ASSERT_TRUE(access(out, F_OK) != 0);
    o.width = 64;
    double nanf[12];
    for (int i = 0; i < 12; i++) nanf[i] = i == 3 ? NAN : i;
    o.field = nanf, o.field_n = 12;
    ASSERT_EQ_INT(bl_render_png(r, s, &o, out), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "field value 4 is nan");
    o.field = NULL;
    ASSERT_EQ_INT(bl_render_png(r, s, &o, "/nonexistent-dir/x.png"), BL_EIO);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "cannot write '/nonexistent-dir/x.png'");
    /* the target is a directory: the temporary is written, the rename fails, and the
     * temporary is removed */
    const char *dir = BL_TEST_TMP "/c_render_dir"; /* own directory: tests run in parallel */
    mkdir(dir, 0755);
    char target[512];
    snprintf(target, sizeof target, "%s/target.png", dir);
    mkdir(target, 0755);
    ASSERT_EQ_INT(bl_render_png(r, s, &o, target), BL_EIO);
    ASSERT_EQ_INT(count_tmp_files(dir), 0);
    /* a free camera with eye == target */
    o.camera.preset = BL_CAM_FREE;
    ASSERT_EQ_INT(bl_render_png(r, s, &o, out), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "eye and target coincide");
    ASSERT_TRUE(access(out, F_OK) != 0);
    bl_ctx_clear(ctx);
    bl_scene_free(&s);
    mesh_free(&m);
}

static void test_ticks_png(bl_ctx *ctx)
{
    /* Heckbert: [0, 1] with ~6 ticks -> step 0.2; [-0.0153, 0] -> nicenum(0.0153) = 0.02,
     * step nicenum(0.004, round) = 0.005 -> -0.015 -0.01 -0.005 0 */
    double t[32], step;
    ASSERT_EQ_INT(bl_nice_ticks(0, 1, 6, t, 32, &step), 6);
    ASSERT_NEAR(step, 0.2, 1e-12);
    ASSERT_NEAR(t[5], 1.0, 1e-12);
    ASSERT_EQ_INT(bl_nice_ticks(-0.0153, 0, 6, t, 32, &step), 4);
    ASSERT_NEAR(step, 0.005, 1e-12);
    ASSERT_NEAR(t[0], -0.015, 1e-12);
    char buf[32];
    bl_tick_format(-0.015, 0.005, buf, sizeof buf);
    ASSERT_STR_CONTAINS(buf, "-0.015");
    bl_tick_format(2.5e-7, 5e-8, buf, sizeof buf);
    ASSERT_STR_CONTAINS(buf, "2.5e-7");
    /* PNG round trip is lossless */
    bl_image *a, *b = NULL;
    bl_image_new(ctx, 37, 21, 0x123456, &a);
    bl_draw_text(a, "Ballast 1.5 m/s\xc2\xb2", 2, 15, 12, 0, 0, 0, 0xffffff);
    ASSERT_TRUE(bl_text_width("Ballast", 12) > 30);
    ASSERT_EQ_INT(bl_png_write(ctx, a, BL_TEST_TMP "/roundtrip.png"), 0);
    ASSERT_EQ_INT(bl_png_read(ctx, BL_TEST_TMP "/roundtrip.png", &b), 0);
    int maxd = -1;
    if (b) ASSERT_NEAR(bl_image_compare(a, b, 0, &maxd, NULL) + 1, 1, 0);
    ASSERT_EQ_INT(maxd, 0);
    bl_image_free(&a);
    bl_image_free(&b);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_renderer *r = NULL;
    ASSERT_EQ_INT(bl_renderer_new(ctx, &r), 0);
    test_faces(ctx);
    test_ticks_png(ctx);
    if (r) {
        test_framing(ctx, r);
        test_colours(ctx, r);
        test_deformed(ctx, r);
        test_reference(ctx, r);
        test_categories(ctx, r);
        test_errors(ctx, r);
    }
    bl_renderer_free(&r);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
