/*
 * test_numfault.c -- numerical faults are reported with where they come from, and a run that
 * fails keeps its results so far (issue 18):
 *  1. assembly: a NaN/inf material, section, spring, point-mass value or node coordinate set
 *     behind the checks of bl_model_add_* (the C structs are writable) -> BL_EINVAL naming
 *     the element and the offending value (the element kinds check most inputs; the
 *     assembly's finiteness check of every element matrix catches the rest: rho, beta, the
 *     shear coefficients, point masses); a non-finite load, gravity or
 *     prescribed value -> naming the node and DOF; the static solve stops there too;
 *     A static solve whose factorization exceeds the memory budget is refused before it
 *     starts (BL_ENOMEM naming the option to change);
 *  2. mbs: a stiff oscillator integrated with a step 100x beyond RK4's stability limit
 *     diverges -> BL_EDIVERGE naming the time and the body; the history keeps the rows up
 *     to the last good step (finite, before the failure time);
 *     The same for a flexible body: the track's modes integrated far beyond their stable step
 *     -> naming the FFR body and the mode;
 *  3. sim: a time step above the contact's stability limit is refused before the run, an
 *     absurd end time (1e300 s, NaN) and a history beyond the memory budget are refused with
 *     the parameter to change; a wheelset running off the rails stops with the error
 *     (time, position) and the history up to it kept.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bl_test.h"
#include "test_slab_model.h"
#include "assembly.h"
#include "element.h"
#include "membudget.h"
#include "mesher.h"
#include "run.h"
#include "static.h"
#include "test_wheeltrack_track.h"
#include "wheeltrack_sim.h"

/* a hex block on a fixed base, a beam on it, springs and a point mass */
static bl_model *model(bl_ctx *ctx)
{
    int *nodes = NULL, nn = 0, ip = 0;   /* ip: the slab model's only part */
    bl_model *m = test_slab_model(ctx, 2, 2, 1, 2, 0, 0, &nodes, &nn);
    bl_mesh_mass(m, nodes[1], 50, ip);
    double f[6] = {0, 0, -1e5, 0, 0, 0};
    bl_model_add_load(m, nodes[1], f);
    bl_free(ctx, nodes);
    return m;
}

static int first_of(const bl_model *m, int type)
{
    for (int e = 0; e < m->nel; e++)
        if (m->el[e].type == type) return e;
    return -1;
}

/* assemble (K, M, C, f) and return the status; message in ctx */
static int assemble(bl_ctx *ctx, const bl_model *m)
{
    bl_ctx_clear(ctx);
    bl_assembly *a = NULL;
    int st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_ALL);
    bl_assembly_free(&a);
    return st;
}

static void test_assembly(bl_ctx *ctx)
{
    bl_model *m = model(ctx);
    ASSERT_EQ_INT(assemble(ctx, m), 0);
    /* the API refuses NaN up front */
    bl_material bad = {.E = NAN, .nu = 0.3, .rho = 1};
    snprintf(bad.name, sizeof bad.name, "bad");
    ASSERT_EQ_INT(bl_model_add_material(m, &bad), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "E");

    /* behind the API: each value in turn, then restored */
    struct {
        double *v;
        double bad;
        int el_type;
        const char *want;
    } c[] = {
        {&m->mat[0].E, NAN, BL_EL_HEX8, "material 'concrete' invalid: E = nan"},
        {&m->mat[0].rho, INFINITY, BL_EL_HEX8, "material 'concrete' rho = inf"},
        {&m->mat[0].beta, NAN, BL_EL_HEX8, "material 'concrete' beta = nan"},
        {&m->sec[0].Izz, -INFINITY, BL_EL_BEAM2, "section 'sq' invalid (A = 0.04, Iyy = "},
        {&m->sec[0].kz, NAN, BL_EL_BEAM2, "kz = nan"},
        {NULL, NAN, BL_EL_SPRING, "k = nan"},
        {NULL, NAN, BL_EL_MASS, "the point mass m = nan"},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        int e = first_of(m, c[i].el_type);
        ASSERT_TRUE(e >= 0);
        double *v = c[i].v ? c[i].v : c[i].el_type == BL_EL_SPRING ? &m->el[e].k : &m->el[e].m;
        double keep = *v;
        *v = c[i].bad;
        ASSERT_EQ_INT(assemble(ctx, m), BL_EINVAL);
        /* the element kinds' own input checks (element %d: type: ...) or, behind them,
         * the assembly's finiteness check (element %d (type, part ...): ...) */
        char el[64];
        snprintf(el, sizeof el, "element %d", m->el[e].id);
        ASSERT_STR_CONTAINS(bl_ctx_message(ctx), el);
        ASSERT_STR_CONTAINS(bl_ctx_message(ctx), c[i].want);
        printf("%s\n", bl_ctx_message(ctx));
        *v = keep;
    }
    /* a node coordinate */
    int hx = first_of(m, BL_EL_HEX8), nd = m->el[hx].n[6];
    double keep = m->x[3 * nd + 1];
    m->x[3 * nd + 1] = NAN;
    ASSERT_TRUE(assemble(ctx, m) < 0);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "coordinate 2 is not finite");
    printf("%s\n", bl_ctx_message(ctx));
    m->x[3 * nd + 1] = keep;
    /* loads and gravity */
    int ln = m->el[first_of(m, BL_EL_MASS)].n[0];
    m->load[6 * ln + 2] = NAN;
    ASSERT_EQ_INT(assemble(ctx, m), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "load uz = nan on node");
    printf("%s\n", bl_ctx_message(ctx));
    /* the static solve stops at the same place */
    bl_static_result *r = NULL;
    bl_ctx_clear(ctx);
    ASSERT_EQ_INT(bl_static_solve(ctx, m, &r), BL_EINVAL);
    ASSERT_TRUE(r == NULL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "load uz = nan");
    m->load[6 * ln + 2] = -1e5;
    m->gravity[2] = -INFINITY;
    ASSERT_EQ_INT(assemble(ctx, m), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "gravity component 3 = -inf");
    m->gravity[2] = 0;
    m->mat[0].E = NAN;
    bl_ctx_clear(ctx);
    ASSERT_EQ_INT(bl_static_solve(ctx, m, &r), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "E = nan");
    m->mat[0].E = 30e9;
    int sp = first_of(m, BL_EL_SPRING);
    m->el[sp].c = INFINITY;   /* damping only: K and M are finite, C is not */
    ASSERT_EQ_INT(assemble(ctx, m), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "c = inf");
    printf("%s\n", bl_ctx_message(ctx));
    m->el[sp].c = 1e3;
    ASSERT_EQ_INT(assemble(ctx, m), 0);
    /* resource limit: the factorization's memory is estimated after the ordering and
     * refused beyond the budget, naming what to change; within it the solve runs */
    bl_mem_budget_set(2e3);
    bl_ctx_clear(ctx);
    ASSERT_EQ_INT(bl_static_solve(ctx, m, &r), BL_ENOMEM);
    ASSERT_TRUE(r == NULL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "static: the factorization of K");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "memory = ");
    printf("budget: %s\n", bl_ctx_message(ctx));
    bl_mem_budget_set(0);
    ASSERT_EQ_INT(bl_static_solve(ctx, m, &r), 0);
    bl_static_result_free(ctx, &r);
    bl_model_free(&m);
}

/* a 1 kg mass on a 1e6 N/m spring (omega 1000 rad/s): RK4 is stable for h omega < 2.8 */
static void test_mbs_diverge(bl_ctx *ctx)
{
    bl_ctx_clear(ctx);
    bl_mbs *s = NULL;
    ASSERT_EQ_INT(bl_mbs_new(ctx, &s), 0);
    double J[9] = {0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1}, R0[3] = {0, 0, 0.01};
    int b = bl_mbs_add_rigid(s, "bouncer", 1.0, J, R0, NULL, NULL, NULL);
    ASSERT_EQ_INT(b, 1);
    bl_marker mk, g0;
    const double p[3] = {0, 0, 0}, p0[3] = {0, 0, 0};
    bl_marker_set(&mk, b, p, NULL, -1);
    bl_marker_set(&g0, 0, p0, NULL, -1);
    ASSERT_TRUE(bl_mbs_add_spring(s, "stiff", &g0, &mk, 1e6, 0, 0, NULL) >= 0);
    bl_ode_opts o = {0};
    o.method = BL_INT_RK4, o.h = 0.28;   /* 100 x the stable step */
    ASSERT_EQ_INT(bl_mbs_set_integrator(s, &o), 0);
    bl_mbs_run_opts ro = {.t_end = 1e4, .every = 0};
    bl_mbs_hist *h = NULL;
    int st = bl_mbs_run(s, &ro, &h);
    printf("divergence: %s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, BL_EDIVERGE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "diverged at t = ");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "bouncer");
    ASSERT_TRUE(h != NULL);
    if (h) {
        ASSERT_TRUE(h->nrow >= 2);
        int finite = 1;
        for (int r = 0; r < h->nrow; r++)
            for (int k = 0; k < h->stride; k++) finite &= isfinite(bl_mbs_hist_row(h, r)[k]);
        ASSERT_TRUE(finite);
        double tlast = bl_mbs_hist_row(h, h->nrow - 1)[0];
        ASSERT_TRUE(tlast < 1e4);
        ASSERT_TRUE(tlast <= s->t + 1e-12);
        printf("divergence: %d rows kept, the last at t = %g s\n", h->nrow, tlast);
    }
    bl_mbs_hist_free(&h);
    /* absurd runs refused before they start (the state stays) */
    double t = s->t;
    bl_mbs_run_opts big = {.t_end = 1e300};
    ASSERT_EQ_INT(bl_mbs_run(s, &big, &h), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "steps");
    printf("mbs: %s\n", bl_ctx_message(ctx));
    big.t_end = INFINITY;
    ASSERT_EQ_INT(bl_mbs_run(s, &big, &h), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "finite");
    o.method = BL_INT_RK45, o.h = 1e-3;
    ASSERT_EQ_INT(bl_mbs_set_integrator(s, &o), 0);
    big.t_end = t + 1.0, big.every = 1e-320;
    ASSERT_EQ_INT(bl_mbs_run(s, &big, &h), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "every");
    printf("mbs: %s\n", bl_ctx_message(ctx));
    bl_mem_budget_set(1e3);
    big.every = 1e-3;
    ASSERT_EQ_INT(bl_mbs_run(s, &big, &h), BL_ENOMEM);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "memory budget");
    printf("mbs: %s\n", bl_ctx_message(ctx));
    bl_mem_budget_set(0);
    ASSERT_TRUE(s->t == t);
    bl_mbs_hist_free(&h);
    bl_mbs_free(&s);
}

static bl_sim *wheelset_run(bl_ctx *ctx, const track *t, const bl_profile *wp,
                            const bl_profile *rp, double x0, double V, double x_max)
{
    int nodes[2 * NN];
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < NN; i++) nodes[k * NN + i] = t->node[k][i];
    bl_modes_rows *rows = NULL;
    bl_sim *s = NULL;
    if (bl_modes_rows_extract(ctx, t->md, t->dm, t->m->x, nodes, 2 * NN, 0, &rows) ||
        bl_sim_new(ctx, rows, &s))
        return NULL;
    bl_wheeltrack_sim_opts o;
    bl_wheeltrack_sim_defaults(&o);
    o.ws.speed = V, o.ws.x0 = x0, o.ws.axle_load = 1e5;
    o.wt.wheel = wp, o.wt.rail = rp;
    o.rail_first[0] = 0, o.rail_n[0] = NN, o.rail_first[1] = NN, o.rail_n[1] = NN;
    o.x_min = -1, o.x_max = x_max;
    if (bl_wheeltrack_sim_add(s, 1, &o, NULL)) bl_sim_free(&s);
    return s;
}

static void test_sim(bl_ctx *ctx)
{
    bl_ctx_clear(ctx);
    bl_profile *wp = load(ctx, "MBench_S1002_v3.prw"), *rp = load(ctx, "MBench_UIC60_v3.prr");
    double YR = centred_rail_y(ctx, wp, rp);
    track t;
    double xw[NN];
    for (int i = 0; i < NN; i++) xw[i] = 0.2 * i;
    ASSERT_EQ_INT(build_track(ctx, &t, YR, xw, NN), 0);

    bl_sim *s = wheelset_run(ctx, &t, wp, rp, 2.0, 30, 7.0);
    ASSERT_TRUE(s != NULL);
    double rec = 0, mx = 0;
    bl_sim_dt(s, &rec, &mx, NULL, NULL);
    bl_sim_opts so = {0};
    so.quiet = 1;
    /* a step far beyond the stability limit: refused before anything runs */
    ASSERT_EQ_INT(bl_sim_init(s, &so), 0);
    bl_sim_dt(s, &rec, &mx, NULL, NULL);
    bl_sim_free(&s);
    s = wheelset_run(ctx, &t, wp, rp, 2.0, 30, 7.0);
    so.dt = 100 * mx;
    ASSERT_EQ_INT(bl_sim_init(s, &so), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "is too large");
    printf("dt: %s\n", bl_ctx_message(ctx));
    bl_sim_free(&s);

    /* absurd end times and a history beyond the memory budget: refused, nothing run */
    s = wheelset_run(ctx, &t, wp, rp, 2.0, 30, 7.0);
    so.dt = 0;
    ASSERT_EQ_INT(bl_sim_init(s, &so), 0);
    int nrow0 = bl_sim_history(s)->nrow;
    ASSERT_EQ_INT(bl_sim_run(s, 1e300), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "steps");
    printf("t_end: %s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(bl_sim_run(s, NAN), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "t_end = nan");
    bl_mem_budget_set(1e5);
    ASSERT_EQ_INT(bl_sim_run(s, 1.0), BL_ENOMEM);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "every");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "memory");
    printf("budget: %s\n", bl_ctx_message(ctx));
    bl_mem_budget_set(0);
    ASSERT_EQ_INT(bl_sim_history(s)->nrow, nrow0);
    ASSERT_NEAR(bl_sim_time(s) + 1, 1, 1e-15);

    /* off the end of the rails (x_max = 7 m from x0 = 2 m at 30 m/s: t ~ 0.17 s): the error
     * names the time and place, the history up to it is kept */
    int st = bl_sim_run(s, 0.5);
    printf("off the rails: %s\n", bl_ctx_message(ctx));
    ASSERT_TRUE(st < 0);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "t = ");
    const bl_hist *h = bl_sim_history(s);
    int cx = bl_hist_find(h, "wheelsets.1.x"), ct = bl_hist_find(h, "t");
    ASSERT_TRUE(cx >= 0 && ct >= 0);
    if (cx >= 0 && ct >= 0 && h->nrow > 0) {
        double tl = h->col[ct][h->nrow - 1], xl = h->col[cx][h->nrow - 1];
        printf("off the rails: %d rows kept, the last at t = %.4f s, x = %.3f m\n", h->nrow, tl,
               xl);
        ASSERT_TRUE(h->nrow > 100);
        ASSERT_TRUE(tl > 0.1 && tl < 0.5);
        ASSERT_TRUE(xl > 5.0 && isfinite(xl));
    }
    bl_sim_free(&s);

    /* the track's modes as a fixed-frame FFR body, integrated by RK4 at 10x the stable step
     * of its highest mode from a small initial deflection: the divergence names the mode */
    int nodes[2 * NN];
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < NN; i++) nodes[k * NN + i] = t.node[k][i];
    bl_modes_rows *rows = NULL;
    bl_ffr_data fd;
    memset(&fd, 0, sizeof fd);
    ASSERT_EQ_INT(bl_modes_rows_extract(ctx, t.md, t.dm, t.m->x, nodes, 2 * NN, 0, &rows), 0);
    ASSERT_EQ_INT(bl_sim_ffr_data(ctx, rows, &fd), 0);
    bl_mbs *ms = NULL;
    ASSERT_EQ_INT(bl_mbs_new(ctx, &ms), 0);
    double *q0 = bl_calloc(ctx, (size_t)fd.nmodes, sizeof(double)), wmax = 0;
    for (int k = 0; k < fd.nmodes; k++) {
        q0[k] = 1e-6;
        wmax = fmax(wmax, fd.omega[k]);
    }
    ASSERT_TRUE(bl_mbs_add_ffr(ms, "track", &fd, 1, NULL, NULL, q0, NULL) > 0);
    bl_ode_opts oo = {0};
    oo.method = BL_INT_RK4, oo.h = 28 / wmax;
    ASSERT_EQ_INT(bl_mbs_set_integrator(ms, &oo), 0);
    bl_mbs_run_opts ro = {.t_end = 2000 / wmax * 28};
    bl_mbs_hist *mh = NULL;
    ASSERT_EQ_INT(bl_mbs_run(ms, &ro, &mh), BL_EDIVERGE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "FFR body 'track'");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "the largest part in mode ");
    printf("FFR: %s\n", bl_ctx_message(ctx));
    ASSERT_TRUE(mh && mh->nrow >= 1);
    bl_mbs_hist_free(&mh);
    bl_mbs_free(&ms);
    bl_free(ctx, q0);
    bl_ffr_data_release(ctx, &fd);
    bl_modes_rows_free(ctx, &rows);
    free_track(ctx, &t);
    bl_profile_free(&wp);
    bl_profile_free(&rp);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    test_assembly(ctx);
    test_mbs_diverge(ctx);
    test_sim(ctx);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
