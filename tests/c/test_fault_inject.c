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
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bl_test.h"
#include "test_slab_model.h"
#include "bl_test_profile.h"
#include "assembly.h"
#include "element.h"
#include "io.h"
#include "mesher.h"
#include "modal.h"
#include "modes.h"
#include "field.h"
#include "modes_rows.h"
#include "recovery.h"
#include "run.h"
#include "sim_direct.h"
#include "static.h"
#include "test_wheeltrack_track.h"
#include "wheeltrack_sim.h"

typedef int (*op_fn)(bl_ctx *ctx, void *env);

/* A case whose fix is pending elsewhere is marked with the reason (the field known_crash of
 * the case table): its crash or bad runs are reported, not counted.  The modal cases were
 * marked until the lead fixed core/modal (cholmod_solve2 workspaces allocated first, the
 * failures propagated, BL_ENOMEM kept by bl_modes_save); none is marked now. */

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
    if (only < 0) {   /* FI_ONLY=-1: the operation once, nothing armed */
        int st = op(ctx, env);
        printf("%s unarmed: %s %s\n", name, bl_status_name(st), bl_ctx_message(ctx));
        return;
    }
    /* the allocation points of one run, counted with a countdown that never fires; above
     * FI_MAX (default 400) failure points are sampled with an even stride (N = 1, 1 + s, ...)
     * to keep the test fast; FI_ALL=1 tries every one (the long run, docs/robustness.md) */
    bl_ctx_clear(ctx);
    bl_ctx_fail_alloc_after(ctx, LONG_MAX);
    int st0 = op(ctx, env);
    long total = LONG_MAX - ctx->fault_countdown;
    bl_ctx_fail_alloc_after(ctx, 0);
    if (st0 != BL_OK)
        BL_TEST_FAIL_("%s without a fault: %s %s", name, bl_status_name(st0), bl_ctx_message(ctx));
    long maxrun = getenv("FI_MAX") ? atol(getenv("FI_MAX")) : 400, stride = 1;
    if (!getenv("FI_ALL") && only == 0 && maxrun > 0 && total > maxrun)
        stride = (total + maxrun - 1) / maxrun;
    char sample[160] = "";
    for (;; n += stride) {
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
    printf("%-28s %5ld injected failures (of %ld allocation points%s; %ld recovered by "
           "CHOLMOD), %ld bad   e.g. \"%s\"\n", name, fails, total,
           stride > 1 ? ", sampled" : "", recovered, bad, sample);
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
    int *nodes = NULL, nn = 0;
    bl_model *m = test_slab_model(ctx, 4, 2, 2, 4, 0.1, 1e-4, &nodes, &nn);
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
    double f1;               /* expected first frequency [Hz] (Euler-Bernoulli, 3.516; the
                                Timoshenko beam is within 1e-3 at L/h = 67) */
} beam_env;

static int beam_env_build(bl_ctx *ctx, beam_env *b, int nel, int count)
{
    memset(b, 0, sizeof *b);
    b->m = bl_model_new(ctx);
    bl_material mat = {.E = 210e9, .nu = 0.3, .rho = 7850};
    snprintf(mat.name, sizeof mat.name, "steel");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    bl_section_rectangle(0.05, 0.03, &sec);   /* distinct y and z bending */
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
    double EI = mat.E * fmin(sec.Iyy, sec.Izz), mu = mat.rho * sec.A;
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
    if (!st && fabs(md->freq[0] / b->f1 - 1) > 1e-2)   /* Timoshenko: shear ~1e-3 */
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

/* results: static solve, stress recovery, .vtu with the fields, .pvd, .inp export */
typedef struct {
    const bl_model *m;
    char vtu[512], pvd[512], inp[512];
} write_env;

static int op_results(bl_ctx *ctx, void *env)
{
    write_env *e = env;
    bl_static_result *r = NULL;
    bl_recovery *rc = NULL;
    int st = bl_static_solve(ctx, e->m, &r);
    if (!st) st = bl_recovery_stress(ctx, e->m, r->u, 0, &rc);
    if (!st) {
        bl_io_field f[2] = {{"u", 6, 0, r->u}, {"von_mises", 1, 0, rc->vm_node}};
        st = bl_io_write_vtu(e->m, e->vtu, f, 2, 1);
    }
    const char *files[1] = {"a.vtu"};
    double times[1] = {0};
    if (!st) st = bl_io_write_pvd(ctx, e->pvd, files, times, 1);
    if (!st) st = bl_io_write_inp(e->m, e->inp);
    bl_recovery_free(ctx, &rc);
    bl_static_result_free(ctx, &r);
    return st;
}

/* the field basis of a modal basis: displacements and stress shapes of a few frames */
typedef struct {
    const bl_model *m;
    const bl_modes *md;
} field_env;

static int op_field(bl_ctx *ctx, void *env)
{
    field_env *e = env;
    bl_field_basis *b = NULL;
    bl_stress_shapes *ss = NULL;
    int st = bl_field_basis_new(ctx, e->m, e->md, &b);
    double Q[3 * 16], *U = NULL, *S = NULL;
    for (int i = 0; i < 3 * 16; i++) Q[i] = 1e-3 * ((i * 7) % 5 - 2);
    int nc = e->md->ncols < 16 ? e->md->ncols : 16, comp[2] = {BL_FC_SXX, BL_FC_SZZ};
    if (!st && !(U = bl_malloc(ctx, sizeof(double) * 3 * 6 * (size_t)e->m->nnodes)))
        st = BL_ENOMEM;
    if (!st) st = bl_field_displacements(b, Q, nc == e->md->ncols ? 3 : 0, 6, U);
    if (!st) st = bl_stress_shapes_new(b, 0, NULL, 0, comp, 2, &ss);
    if (!st && !(S = bl_malloc(ctx, sizeof(double) * 3 * (size_t)ss->nsel * 2))) st = BL_ENOMEM;
    if (!st) bl_stress_shapes_eval(ss, Q, 3, S);
    bl_free(ctx, S);
    bl_free(ctx, U);
    bl_stress_shapes_free(ctx, &ss);
    bl_field_basis_free(&b);
    return st;
}

/* moving loads on a beam: the modal run (a mass and an oscillator, core/sim/sim_load.c) and
 * the direct FE run (core/sim/sim_direct.c, CHOLMOD) */
typedef struct {
    beam_env *b;
    const bl_modes *md;
    int path[32], npath;
} load_env;

static void load_def(const load_env *e, bl_sim_load *l)
{
    memset(l, 0, sizeof *l);
    l->npath = e->npath, l->path = e->path, l->x0 = 0.2, l->speed = 10;
    l->force[2] = -1e3, l->mass = 5, l->osc_m = 10, l->osc_k = 1e5, l->osc_c = 50, l->g = 9.81;
}

static int op_sim_loads(bl_ctx *ctx, void *env)
{
    load_env *e = env;
    bl_modes_rows *r = NULL;
    bl_sim *s = NULL;
    int st = bl_modes_rows_from_model(ctx, e->md, e->b->m, e->path, e->npath, 0, &r);
    if (!st) st = bl_sim_new(ctx, r, &s);
    bl_sim_load l;
    load_def(e, &l);
    if (!st) {
        int k = bl_sim_add_load(s, &l);
        if (k < 0) st = k;
    }
    if (!st) {
        int k = bl_sim_add_probe(s, "tip", e->npath - 1);
        if (k < 0) st = k;
    }
    bl_sim_opts so = {0};
    so.quiet = 1, so.every = 1e-4;   /* dt: the recommended step */
    if (!st) st = bl_sim_init(s, &so);
    if (!st) st = bl_sim_run(s, 0.002);
    char path[512];
    snprintf(path, sizeof path, "%s/fault_inject_hist.csv", BL_TEST_TMP);
    if (!st) st = bl_hist_write_csv(bl_sim_history(s), path);
    bl_sim_free(&s);
    return st;
}

static int op_direct(bl_ctx *ctx, void *env)
{
    load_env *e = env;
    bl_direct *d = NULL;
    int st = bl_direct_new(ctx, e->b->m, 1, &d);
    bl_sim_load l;
    load_def(e, &l);
    l.osc_m = 0, l.mass = 0;   /* the direct run takes constant forces only */
    if (!st) {
        int k = bl_direct_add_load(d, &l);
        if (k < 0) st = k;
    }
    if (!st) {
        int k = bl_direct_add_probe(d, "tip", e->path[e->npath - 1]);
        if (k < 0) st = k;
    }
    bl_sim_opts so = {0};
    so.quiet = 1, so.dt = 1e-4, so.every = 1e-3;
    if (!st) st = bl_direct_run(d, &so, 0.005);
    bl_direct_free(&d);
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
    ASSERT_EQ_INT(beam_env_build(ctx, &b, 240, 8), 0);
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

static void case_results(bl_ctx *ctx)
{
    bl_model *m = slab_model(ctx);
    write_env w = {m, "", "", ""};
    snprintf(w.vtu, sizeof w.vtu, "%s/fault_inject.vtu", BL_TEST_TMP);
    snprintf(w.pvd, sizeof w.pvd, "%s/fault_inject.pvd", BL_TEST_TMP);
    snprintf(w.inp, sizeof w.inp, "%s/fault_inject.inp", BL_TEST_TMP);
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", w.vtu);
    for (int e = 0; e < m->nel; e++) m->el[e].c = 0;   /* .inp: springs without dashpots */
    inject("static + recovery + writers", ctx, op_results, &w, tmp);
    remove(w.vtu), remove(w.pvd), remove(w.inp);
    /* the field basis of the slab's modes */
    bl_assembly *a = NULL;
    bl_modes *md = NULL;
    bl_modal_opts mo;
    bl_modal_opts_default(&mo);
    mo.count = 6;
    mo.fingerprint = bl_modal_fingerprint(m);
    int st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_K | BL_ASM_M);
    if (!st) st = bl_modal_solve(ctx, &a->cc, a->K, a->M, &mo, &md, NULL);
    ASSERT_EQ_INT(st, 0);
    field_env fe = {m, md};
    if (!st) inject("field basis + stress shapes", ctx, op_field, &fe, NULL);
    bl_modes_free(&md);
    bl_assembly_free(&a);
    bl_model_free(&m);
}

static void case_loads(bl_ctx *ctx)
{
    beam_env b;
    ASSERT_EQ_INT(beam_env_build(ctx, &b, 20, 6), 0);
    /* simply supported at the far end too (a bridge span), path = the beam nodes */
    load_env le = {&b, NULL, {0}, 0};
    for (int i = 0; i < b.m->nnodes && le.npath < 32; i++) le.path[le.npath++] = i;
    bl_model_fix(b.m, le.path[le.npath - 1], 2u | 4u, NULL);
    bl_assembly_free(&b.a);
    int st = bl_assembly_new(ctx, b.m, &b.a);
    if (!st) st = bl_assembly_build(b.a, BL_ASM_K | BL_ASM_M);
    bl_modal_opts mo;
    bl_modal_opts_default(&mo);
    mo.count = 6;
    mo.fingerprint = bl_modal_fingerprint(b.m);
    bl_modes *md = NULL;
    if (!st) st = bl_modal_solve(ctx, &b.a->cc, b.a->K, b.a->M, &mo, &md, NULL);
    ASSERT_EQ_INT(st, 0);
    le.md = md;
    if (!st) inject("moving loads (modal run)", ctx, op_sim_loads, &le, NULL);
    if (!st) inject("moving load (direct FE run)", ctx, op_direct, &le, NULL);
    bl_modes_free(&md);
    beam_env_free(&b);
}

typedef struct {
    const char *name;
    void (*run)(bl_ctx *ctx);
    const char *known_crash;   /* a pending fix elsewhere (see above): its crash or bad
                                  runs are reported, not counted as failures */
} fi_case;

static const fi_case cases[] = {
    {"mesher", case_mesher, NULL},
    {"readers", case_readers, NULL},
    {"static", case_static, NULL},
    {"modal_dense", case_modal_dense, NULL},
    {"modes_io", case_modes_io, NULL},
    {"modal_lanczos", case_modal_lanczos, NULL},
    {"profiles", case_profiles, NULL},
    {"mbs", case_mbs, NULL},
    {"wheelset", case_wheelset, NULL},
    {"results", case_results, NULL},
    {"loads", case_loads, NULL},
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
