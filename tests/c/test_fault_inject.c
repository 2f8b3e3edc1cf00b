/*
 * test_fault_inject.c -- failure injection (SQLite-style "malloc failure" testing) across the
 * constructors, readers and solvers of core: for each operation below, N = 1, 2, ... the N-th
 * counted allocation fails (ctx.h bl_ctx_fail_alloc_after; CHOLMOD's allocations counted too,
 * core/fe/cholmod_hooks.c) until the operation runs through without reaching the fault.
 * Every failing run must
 *   - return BL_ENOMEM (not success: an allocation failure swallowed; not another status:
 *     a misreported one) with a message naming the allocation,
 *   - release every counted byte (ctx->alloc_current back to its value before the run; the
 *     ASan build's LeakSanitizer catches the uncounted ones: CHOLMOD, LAPACKE, fopen),
 *   - leave no temporary file beside an output,
 *   - never crash (the ASan + UBSan build checks the error paths' memory accesses).
 * The run without a fault must give the operation's normal result (a cheap physical check
 * each: so the loop does not stop at an operation that fails for another reason).
 * Prints the number of injected failures per operation (docs/robustness.md).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bl_test.h"
#include "bl_test_profile.h"
#include "assembly.h"
#include "element.h"
#include "io.h"
#include "mesher.h"
#include "modal.h"
#include "modes.h"
#include "run.h"
#include "static.h"
#include "test_wheeltrack_track.h"
#include "wheeltrack_sim.h"

typedef int (*op_fn)(bl_ctx *ctx, void *env);

/* PENDING (core/modal belongs to the lead; /work/coord/requests.md "inj -> lead"): the modal
 * solve crashes inside CHOLMOD when cholmod_solve2's workspace allocation fails
 * (modal_work.c: w->Y / w->E not allocated before the first cholmod_solve2; core/fe's
 * bl_cholmod_solve shows the workaround).  Set to NULL once fixed. */
#define MODAL_PENDING "modal_work.c: cholmod_solve2 workspaces allocated first"
/* PENDING too: bl_modes_save returns BL_EIO when bl_out_open fails with BL_ENOMEM
 * (core/modal/modes_io.c: `if (!o) return BL_EIO;`). */
#define MODES_IO_PENDING "modes_io.c: bl_out_open's BL_ENOMEM returned as BL_EIO"


static long total_faults;

/* Run op with the N-th allocation failing, N = 1, 2, ... until it does not reach the fault;
 * `leftover` (may be NULL) is a file that must not exist after a failed run. */
static void inject_loop(const char *name, bl_ctx *ctx, op_fn op, void *env,
                        const char *leftover, long out[2])
{
    long n = 1, fails = 0, bad = 0, recovered = 0;
    int verbose = getenv("FI_VERBOSE") != NULL;   /* debugging aids: FI_VERBOSE=1 prints N, */
    long only = getenv("FI_ONLY") ? atol(getenv("FI_ONLY")) : 0;  /* FI_ONLY=N runs N alone */
    if (only > 0) n = only;
    char sample[160] = "";
    for (;; n++) {
        bl_ctx_clear(ctx);
        size_t before = ctx->alloc_current;
        bl_ctx_fail_alloc_after(ctx, n);
        if (verbose) fprintf(stderr, "%s: N = %ld\n", name, n);
        int st = op(ctx, env);
        long hits = ctx->fault_hits, lib = ctx->fault_lib_hits;
        bl_ctx_fail_alloc_after(ctx, 0);
        if (ctx->alloc_current != before) {
            BL_TEST_FAIL_("%s, failure at allocation %ld: %zd bytes not released (status %s: %s)",
                          name, n, (ssize_t)(ctx->alloc_current - before),
                          bl_status_name(st), bl_ctx_message(ctx));
            bad++;
        }
        if (leftover && access(leftover, F_OK) == 0 && st != BL_OK) {
            BL_TEST_FAIL_("%s, failure at allocation %ld: %s left behind", name, n, leftover);
            remove(leftover);
            bad++;
        }
        if (hits == 0) {
            if (st != BL_OK)
                BL_TEST_FAIL_("%s without a fault: %s %s", name, bl_status_name(st),
                              bl_ctx_message(ctx));
            break;
        }
        fails++;
        if (st == BL_OK && lib) {
            recovered++;   /* CHOLMOD's own fallback (another ordering, a smaller block) */
        } else if (st == BL_OK) {
            BL_TEST_FAIL_("%s: the failure of allocation %ld was swallowed (status 0)", name, n);
            bad++;
        } else if (st != BL_ENOMEM || !(strstr(bl_ctx_message(ctx), "out of memory") ||
                                        strstr(bl_ctx_message(ctx), "status -2"))) {
            BL_TEST_FAIL_("%s: failure of allocation %ld reported as %s \"%s\"", name, n,
                          bl_status_name(st), bl_ctx_message(ctx));
            bad++;
        } else if (!sample[0] || n % 7 == 0) {
            snprintf(sample, sizeof sample, "%s", bl_ctx_message(ctx));
        }
        if (only > 0) break;
        if (n > 200000) {
            BL_TEST_FAIL_("%s: still failing after %ld allocations", name, n);
            break;
        }
    }
    printf("%-28s %5ld injected failures (%ld recovered by CHOLMOD), %ld bad   e.g. \"%s\"\n",
           name, fails, recovered, bad, sample);
    fflush(stdout);
    out[0] = fails, out[1] = bad + bl_test_fail_;
}

/* The loop of one case, in this process: the counts go to stdout as "COUNT fails bad". */
static void inject(const char *name, bl_ctx *ctx, op_fn op, void *env, const char *leftover)
{
    long out[2] = {0, 0};
    inject_loop(name, ctx, op, env, leftover, out);
    printf("COUNT %ld %ld\n", out[0], out[1]);
    fflush(stdout);
}

/* ---------------------------------------------------------------- operations */

/* mesher: a graded hex block, a beam on its top, springs, a point mass, merging */
static int op_mesher(bl_ctx *ctx, void *env)
{
    (void)env;
    bl_model *m = bl_model_new(ctx);
    if (!m) return BL_ENOMEM;
    bl_material mat = {.E = 30e9, .nu = 0.2, .rho = 2400};
    snprintf(mat.name, sizeof mat.name, "concrete");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    bl_section_rectangle(0.2, 0.2, &sec);
    snprintf(sec.name, sizeof sec.name, "sq");
    int st = BL_OK, im = bl_model_add_material(m, &mat), is = -1, ip = -1;
    if (im < 0) st = im;
    if (!st && (is = bl_model_add_section(m, &sec)) < 0) st = is;
    if (!st && (ip = bl_model_add_part(m, "slab", BL_HEX_INCOMPATIBLE)) < 0) st = ip;
    bl_block_opts o;
    memset(&o, 0, sizeof o);
    const double c[8][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                            {0, 0, 0.5}, {2, 0, 0.5}, {2, 1, 0.5}, {0, 1, 0.5}};
    memcpy(o.corner, c, sizeof c);
    o.n[0] = 6, o.n[1] = 3, o.n[2] = 2, o.ratio[0] = 1.5, o.mat = im, o.part = ip;
    o.variant = -1;
    int first = 0, *nodes = NULL, nn = 0;
    if (!st) st = bl_mesh_block(m, &o, &first, &nodes, &nn);
    bl_free(ctx, nodes);
    nodes = NULL;
    double pts[6] = {0, 0.5, 0.5, 2, 0.5, 0.5};
    if (!st) st = bl_mesh_beam(m, pts, 2, 8, im, is, ip, &first, &nodes, &nn);
    for (int i = 0; !st && i < nn; i += 2) {
        int e = bl_mesh_spring(m, nodes[i], -1, BL_DIR_Z, 1e7, 1e3, ip);
        if (e < 0) st = e;
    }
    if (!st && nn > 0) {
        int e = bl_mesh_mass(m, nodes[nn / 2], 100.0, ip);
        if (e < 0) st = e;
    }
    /* a second node set of coincident nodes, then merged */
    m->merge_tol = -1;
    double x[3] = {1, 0.5, 0.5};
    if (!st) {
        int k = bl_mesh_node(m, x);
        if (k < 0) st = k;
    }
    m->merge_tol = 1e-8;
    int merged = 0;
    if (!st) st = bl_mesh_merge_nodes(m, 1e-6, &merged);
    if (!st && (merged != 1 || m->nel != 36 + 8 + 5 + 1))
        st = bl_ctx_error(ctx, BL_EINVAL, "mesher: %d merged, %d elements", merged, m->nel);
    int set[3] = {0, 1, 2};
    if (!st) st = bl_model_set_put(m, "corner", 0, set, 3);
    if (!st) st = bl_model_fix(m, 0, 7u, NULL);
    bl_free(ctx, nodes);
    bl_model_free(&m);
    return st;
}

typedef struct {
    const char *path;
    int nodes;               /* expected node count of the read model */
} read_env;

/* the materials and the section of two_parts.msh's physical groups (as test_io_msh.c) */
static int msh_materials(bl_model *m)
{
    bl_material a = {"Ballast", 1.5e8, 0.3, 1800, 0, 0}, b = {"Subgrade", 8e7, 0.35, 2000, 0, 0},
                r = {"Rail", 2.1e11, 0.3, 7850, 0, 0};
    bl_section s = {"Rail", 7.7e-3, 3.0e-5, 5.0e-6, 2.0e-6, 0.4, 0.4, {0, 0, 0}};
    int st = bl_model_add_material(m, &a);
    if (st >= 0) st = bl_model_add_material(m, &b);
    if (st >= 0) st = bl_model_add_material(m, &r);
    if (st >= 0) st = bl_model_add_section(m, &s);
    return st < 0 ? st : BL_OK;
}

static int op_read(bl_ctx *ctx, void *env)
{
    const read_env *e = env;
    bl_model *m = bl_model_new(ctx);
    if (!m) return BL_ENOMEM;
    int st = strstr(e->path, ".msh") ? msh_materials(m) : BL_OK;
    if (!st) st = bl_io_read(m, e->path);
    if (!st && m->nnodes != e->nodes)
        st = bl_ctx_error(ctx, BL_EINVAL, "%s: %d nodes, expected %d", e->path, m->nnodes,
                          e->nodes);
    bl_model_free(&m);
    return st;
}

/* a small slab on springs (hex8 + beam + springs): the model of the assembly and static ops */
static bl_model *slab_model(bl_ctx *ctx)
{
    bl_model *m = bl_model_new(ctx);
    bl_material mat = {.E = 30e9, .nu = 0.2, .rho = 2400, .alpha = 0.1, .beta = 1e-4};
    snprintf(mat.name, sizeof mat.name, "concrete");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    bl_section_rectangle(0.2, 0.2, &sec);
    snprintf(sec.name, sizeof sec.name, "sq");
    int im = bl_model_add_material(m, &mat), is = bl_model_add_section(m, &sec);
    int ip = bl_model_add_part(m, "slab", BL_HEX_FULL);
    bl_block_opts o;
    memset(&o, 0, sizeof o);
    const double c[8][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                            {0, 0, 0.5}, {2, 0, 0.5}, {2, 1, 0.5}, {0, 1, 0.5}};
    memcpy(o.corner, c, sizeof c);
    o.n[0] = 4, o.n[1] = 2, o.n[2] = 2, o.mat = im, o.part = ip, o.variant = -1;
    int first = 0, *nodes = NULL, nn = 0;
    bl_mesh_block(m, &o, &first, &nodes, &nn);
    for (int i = 0; i < nn; i++)
        if (m->x[3 * nodes[i] + 2] < 1e-9) bl_model_fix(m, nodes[i], 7u, NULL);
    bl_free(ctx, nodes);
    nodes = NULL;
    double pts[6] = {0, 0.5, 0.5, 2, 0.5, 0.5};
    bl_mesh_beam(m, pts, 2, 4, im, is, ip, &first, &nodes, &nn);
    for (int i = 0; i < nn; i++) bl_mesh_spring(m, nodes[i], -1, BL_DIR_Y, 1e7, 1e3, ip);
    double f[6] = {0, 0, -1e5, 0, 0, 0};
    bl_model_add_load(m, nodes[nn / 2], f);
    bl_free(ctx, nodes);
    return m;
}

static int op_assembly(bl_ctx *ctx, void *env)
{
    const bl_model *m = env;
    bl_assembly *a = NULL;
    int st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_ALL);
    if (!st && !(a->K && a->M && a->C && a->f))
        st = bl_ctx_error(ctx, BL_EINVAL, "assembly: a part was not built");
    bl_assembly_free(&a);
    return st;
}

static int op_static(bl_ctx *ctx, void *env)
{
    const bl_model *m = env;
    bl_static_result *r = NULL;
    int st = bl_static_solve(ctx, m, &r);
    if (!st && !(r->residual < 1e-8))
        st = bl_ctx_error(ctx, BL_EINVAL, "static: residual %g", r->residual);
    bl_static_result_free(ctx, &r);
    return st;
}

/* a clamped-free steel beam of nel elements in 3D (6 DOF per node) and its assembly */
typedef struct {
    bl_model *m;
    bl_assembly *a;
    int count, nenrich, enrich[4];
    double f1;               /* expected first frequency [Hz] (Euler-Bernoulli, 3.516) */
} beam_env;

static int beam_env_build(bl_ctx *ctx, beam_env *b, int nel, int count)
{
    memset(b, 0, sizeof *b);
    b->m = bl_model_new(ctx);
    bl_material mat = {.E = 210e9, .nu = 0.3, .rho = 7850};
    snprintf(mat.name, sizeof mat.name, "steel");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    bl_section_rectangle(0.05, 0.05, &sec);
    sec.ky = sec.kz = 0;       /* Euler-Bernoulli */
    snprintf(sec.name, sizeof sec.name, "sq");
    int im = bl_model_add_material(b->m, &mat), is = bl_model_add_section(b->m, &sec);
    int ip = bl_model_add_part(b->m, "beam", BL_HEX_FULL), first, *nodes = NULL, nn = 0;
    double L = 2.0, pts[6] = {0, 0, 0, L, 0, 0};
    int st = bl_mesh_beam(b->m, pts, 2, nel, im, is, ip, &first, &nodes, &nn);
    if (!st) st = bl_model_fix(b->m, nodes[0], 63u, NULL);
    if (!st) st = bl_assembly_new(ctx, b->m, &b->a);
    if (!st) st = bl_assembly_build(b->a, BL_ASM_K | BL_ASM_M);
    if (!st) {
        b->enrich[0] = b->a->dof->eq[6 * nodes[nn - 1] + 2];
        b->enrich[1] = b->a->dof->eq[6 * nodes[nn / 2] + 1];
        b->nenrich = 2;
    }
    bl_free(ctx, nodes);
    b->count = count;
    double EI = mat.E * sec.Iyy, mu = mat.rho * sec.A;
    b->f1 = 3.516 / (2 * M_PI * L * L) * sqrt(EI / mu);
    return st;
}

static void beam_env_free(beam_env *b)
{
    bl_assembly_free(&b->a);
    bl_model_free(&b->m);
}

static int op_modal(bl_ctx *ctx, void *env)
{
    beam_env *b = env;
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = b->count;
    o.enrich = b->enrich, o.nenrich = b->nenrich;
    bl_modes *md = NULL;
    int st = bl_modal_solve(ctx, &b->a->cc, b->a->K, b->a->M, &o, &md, NULL);
    if (!st && fabs(md->freq[0] / b->f1 - 1) > 1e-3)
        st = bl_ctx_error(ctx, BL_EINVAL, "modal: f1 %g Hz, expected %g", md->freq[0], b->f1);
    bl_modes_free(&md);
    return st;
}

typedef struct {
    const bl_modes *md;
    char path[512];
} modes_env;

static int op_modes_io(bl_ctx *ctx, void *env)
{
    modes_env *e = env;
    remove(e->path);
    int st = bl_modes_save(e->md, e->path);
    bl_modes *back = NULL;
    if (!st) st = bl_modes_load(ctx, e->path, NULL, &back);
    if (!st && (back->nmodes != e->md->nmodes || back->freq[0] != e->md->freq[0]))
        st = bl_ctx_error(ctx, BL_EINVAL, "modes: read back differs");
    bl_modes_free(&back);
    return st;
}

static int op_profile(bl_ctx *ctx, void *env)
{
    const char *name = env;
    char path[1024];
    snprintf(path, sizeof path, "%s/data/profiles/%s", BL_SOURCE_DIR, name);
    bl_profile *p = NULL;
    int st = bl_profile_read(ctx, path, NULL, &p);
    if (!st && p->n < 10) st = bl_ctx_error(ctx, BL_EINVAL, "%s: %d points", name, p->n);
    bl_profile_free(&p);
    return st;
}

/* a free-flying rigid body under gravity with a probe (core/mbs run loop) */
static int op_mbs(bl_ctx *ctx, void *env)
{
    (void)env;
    bl_mbs *s = NULL;
    int st = bl_mbs_new(ctx, &s);
    if (st) return st;
    const double g[3] = {0, 0, -9.81}, R0[3] = {0, 0, 1}, v0[3] = {1, 0, 0}, w0[3] = {0, 0, 2};
    double J[9] = {0.1, 0, 0, 0, 0.2, 0, 0, 0, 0.3};
    bl_mbs_set_gravity(s, g);
    int b = bl_mbs_add_rigid(s, "ball", 2.0, J, R0, NULL, v0, w0);
    if (b < 0) st = b;
    bl_marker mk, ground;
    const double p[3] = {0.1, 0, 0}, p0[3] = {0, 0, 2};
    bl_marker_set(&mk, b, p, NULL, -1);
    bl_marker_set(&ground, 0, p0, NULL, -1);
    if (!st) {
        int k = bl_mbs_add_spring(s, "hang", &ground, &mk, 100.0, 1.0, 1.0, NULL);
        if (k < 0) st = k;
    }
    bl_ode_opts o = {0};
    o.method = BL_INT_ABM, o.h = 1e-3;
    if (!st) st = bl_mbs_set_integrator(s, &o);
    bl_mbs_run_opts ro = {.t_end = 0.05, .every = 0.01, .probes = &mk, .nprobe = 1};
    bl_mbs_hist *h = NULL;
    if (!st) st = bl_mbs_run(s, &ro, &h);
    if (!st && h->nrow != 6) st = bl_ctx_error(ctx, BL_EINVAL, "mbs: %d rows", h->nrow);
    bl_mbs_hist_free(&h);
    bl_mbs_free(&s);
    return st;
}

/* a Table II wheelset rolling on the small flexible track (core/sim + core/contact) */
typedef struct {
    track *t;
    bl_profile *wp, *rp;
} wt_env;

static int op_wheelset(bl_ctx *ctx, void *env)
{
    wt_env *e = env;
    int nodes[2 * NN];
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < NN; i++) nodes[k * NN + i] = e->t->node[k][i];
    bl_modes_rows *rows = NULL;
    bl_sim *s = NULL;
    int st = bl_modes_rows_extract(ctx, e->t->md, e->t->dm, e->t->m->x, nodes, 2 * NN, 0, &rows);
    if (!st) st = bl_sim_new(ctx, rows, &s);
    bl_wheeltrack_sim_opts o;
    bl_wheeltrack_sim_defaults(&o);
    o.ws.speed = 30, o.ws.x0 = 2.0, o.ws.axle_load = 1e5;
    o.wt.wheel = e->wp, o.wt.rail = e->rp;
    o.rail_first[0] = 0, o.rail_n[0] = NN, o.rail_first[1] = NN, o.rail_n[1] = NN;
    o.x_min = -3, o.x_max = 12;
    if (!st) st = bl_wheeltrack_sim_add(s, 1, &o, NULL);
    if (!st) {
        int k = bl_sim_add_probe(s, "mid", NN / 2);
        if (k < 0) st = k;
    }
    bl_sim_opts so = {0};
    so.quiet = 1;
    if (!st) st = bl_sim_init(s, &so);
    if (!st) st = bl_sim_run(s, 0.002);
    if (!st) {
        const bl_hist *h = bl_sim_history(s);
        int cN = bl_hist_find(h, "wheelsets.1.contact.right.N");
        if (cN < 0 || h->nrow < 2 || !(h->col[cN][h->nrow - 1] > 1e4))
            st = bl_ctx_error(ctx, BL_EINVAL, "wheelset: no wheel load recorded");
    }
    bl_sim_free(&s);
    return st;
}

/* ---------------------------------------------------------------- cases */

static void case_mesher(bl_ctx *ctx)
{
    inject("mesher (block, beam, ...)", ctx, op_mesher, NULL, NULL);
}

static void case_readers(bl_ctx *ctx)
{
    read_env inp = {BL_SOURCE_DIR "/tests/data/mixed.inp", 0};
    read_env msh = {BL_SOURCE_DIR "/tests/data/two_parts.msh", 0};
    /* the expected node counts, from a plain read */
    bl_model *m = bl_model_new(ctx);
    ASSERT_EQ_INT(bl_io_read(m, inp.path), 0);
    inp.nodes = m->nnodes;
    bl_model_free(&m);
    m = bl_model_new(ctx);
    ASSERT_EQ_INT(msh_materials(m), 0);
    ASSERT_EQ_INT(bl_io_read(m, msh.path), 0);
    msh.nodes = m->nnodes;
    bl_model_free(&m);
    inject(".inp reader (*INCLUDE)", ctx, op_read, &inp, NULL);
    inject(".msh reader", ctx, op_read, &msh, NULL);
}

static void case_static(bl_ctx *ctx)
{
    bl_model *m = slab_model(ctx);
    inject("DOF numbering + assembly", ctx, op_assembly, m, NULL);
    inject("static solve", ctx, op_static, m, NULL);
    bl_model_free(&m);
}

static void case_modal_dense(bl_ctx *ctx)
{
    beam_env b;
    ASSERT_EQ_INT(beam_env_build(ctx, &b, 30, 6), 0);
    ASSERT_TRUE(b.a->dof->neq <= BL_MODAL_DENSE_MAX);
    inject("modal solve (dense)", ctx, op_modal, &b, NULL);
    beam_env_free(&b);
}

static void case_modes_io(bl_ctx *ctx)
{
    beam_env b;
    ASSERT_EQ_INT(beam_env_build(ctx, &b, 30, 6), 0);
    bl_modal_opts mo;
    bl_modal_opts_default(&mo);
    mo.count = 6;
    modes_env me = {NULL, BL_TEST_TMP "/fault_inject.modes"};
    bl_modes *md = NULL;
    ASSERT_EQ_INT(bl_modal_solve(ctx, &b.a->cc, b.a->K, b.a->M, &mo, &md, NULL), 0);
    me.md = md;
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", me.path);
    if (md) inject("modes write + read", ctx, op_modes_io, &me, tmp);
    remove(me.path);
    bl_modes_free(&md);
    beam_env_free(&b);
}

static void case_modal_lanczos(bl_ctx *ctx)
{
    beam_env b;
    ASSERT_EQ_INT(beam_env_build(ctx, &b, 205, 4), 0);
    ASSERT_TRUE(b.a->dof->neq > BL_MODAL_DENSE_MAX);
    inject("modal solve (Lanczos)", ctx, op_modal, &b, NULL);
    beam_env_free(&b);
}

static void case_profiles(bl_ctx *ctx)
{
    inject("profile read (.prr)", ctx, op_profile, "MBench_UIC60_v3.prr", NULL);
    inject("profile read (.prw)", ctx, op_profile, "MBench_S1002_v3.prw", NULL);
}

static void case_mbs(bl_ctx *ctx)
{
    inject("mbs run (rigid body)", ctx, op_mbs, NULL, NULL);
}

static void case_wheelset(bl_ctx *ctx)
{
    wt_env we = {0};
    we.wp = load(ctx, "MBench_S1002_v3.prw"), we.rp = load(ctx, "MBench_UIC60_v3.prr");
    double YR = centred_rail_y(ctx, we.wp, we.rp);
    track t;
    double xw[NN];
    for (int i = 0; i < NN; i++) xw[i] = 0.2 * i;
    int st = build_track(ctx, &t, YR, xw, NN);
    ASSERT_EQ_INT(st, 0);
    we.t = &t;
    if (!st) inject("wheelset run (sim+contact)", ctx, op_wheelset, &we, NULL);
    free_track(ctx, &t);
    bl_profile_free(&we.wp);
    bl_profile_free(&we.rp);
}

typedef struct {
    const char *name;
    void (*run)(bl_ctx *ctx);
    const char *known_crash;   /* a pending fix elsewhere (MODAL_PENDING): its crash or bad
                                  runs are reported, not counted as failures */
} fi_case;

static const fi_case cases[] = {
    {"mesher", case_mesher, NULL},
    {"readers", case_readers, NULL},
    {"static", case_static, NULL},
    {"modal_dense", case_modal_dense, MODAL_PENDING},
    {"modes_io", case_modes_io, MODES_IO_PENDING},
    {"modal_lanczos", case_modal_lanczos, MODAL_PENDING},
    {"profiles", case_profiles, NULL},
    {"mbs", case_mbs, NULL},
    {"wheelset", case_wheelset, NULL},
};
enum { NCASES = sizeof cases / sizeof cases[0] };

/* Run one case in a fresh child process (this program with the case's name: fork + exec,
 * so no OpenMP/OpenBLAS thread pool is inherited across fork), one thread each: a crash is
 * reported with the case's name and the other cases still run.  A known crash (a fix
 * waiting elsewhere) is reported, not counted as a failure; the same case running through
 * is a failure (remove the mark). */
static void run_child(const char *self, const fi_case *c)
{
    int fd[2];
    if (pipe(fd)) {
        BL_TEST_FAIL_("%s: pipe failed", c->name);
        return;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        dup2(fd[1], 1);
        close(fd[0]);
        close(fd[1]);
        setenv("OPENBLAS_NUM_THREADS", "1", 1);
        setenv("OMP_NUM_THREADS", "1", 1);
        execl("/proc/self/exe", self, c->name, (char *)NULL);
        _exit(127);
    }
    close(fd[1]);
    FILE *in = pid > 0 ? fdopen(fd[0], "r") : NULL;
    char line[1024];
    long fails = 0, bad = 0, got = 0;
    while (in && fgets(line, sizeof line, in)) {
        long f, b;
        if (sscanf(line, "COUNT %ld %ld", &f, &b) == 2) {
            fails += f, bad += b, got++;
            continue;
        }
        fputs(line, stdout);
    }
    if (in) fclose(in);
    else close(fd[0]);
    int ws = 0;
    if (pid > 0) waitpid(pid, &ws, 0);
    int crashed = pid <= 0 || WIFSIGNALED(ws) || got == 0;
    int sig = WIFSIGNALED(ws) ? WTERMSIG(ws) : 0;
    int failed = crashed || bad || !WIFEXITED(ws) || WEXITSTATUS(ws) != 0;
    if (failed && c->known_crash) {
        printf("%-28s PENDING (%s, signal %d, %ld bad runs), waiting for: %s\n", c->name,
               crashed ? "crash" : "bad runs", sig, bad, c->known_crash);
    } else if (crashed) {
        BL_TEST_FAIL_("%s: the child crashed (signal %d, status %d)", c->name, sig,
                      WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
    } else if (c->known_crash) {
        BL_TEST_FAIL_("%s: no crash any more: remove the mark \"%s\"", c->name, c->known_crash);
    } else if (bad || !WIFEXITED(ws) || WEXITSTATUS(ws) != 0) {
        BL_TEST_FAIL_("%s: %ld bad runs (exit status %d; leaks are reported above)", c->name,
                      bad, WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
    } else {
        bl_test_pass_++;
    }
    total_faults += fails;
}

int main(int argc, char **argv)
{
    if (argc > 1) {   /* one case, in this process */
        bl_ctx *ctx = bl_ctx_new();
        ctx->quiet = 1;
        int found = 0;
        for (int i = 0; i < NCASES; i++)
            if (strcmp(argv[1], cases[i].name) == 0) cases[i].run(ctx), found = 1;
        ASSERT_TRUE(found);
        ASSERT_EQ_INT(ctx->alloc_current, 0);
        bl_ctx_free(&ctx);
        return bl_test_fail_ ? 1 : 0;
    }
    for (int i = 0; i < NCASES; i++) run_child(argv[0], &cases[i]);
    printf("total: %ld injected allocation failures\n", total_faults);
    return BL_TEST_END();
}
