/*
 * test_wheeltrack_rolling.c -- the wheelset/track element (core/sim/wheeltrack.c) on an
 * undeformable straight track: S1002 wheels on UIC60 1:40 rails, the seed's Table II
 * wheelset (bl_wheelset_add) with a 100 kN axle load.
 *  1. static start against the independent 2D contact-geometry table (contact_geometry.c:
 *     the touching height and the contact point of a centred wheelset) and the closed-form
 *     Hertz approach: the axle sits delta = (N / K_H)^(2/3) (Hertz 1882; Johnson 1985 eq.
 *     4.23) below the touching height (along the contact normal), both wheels carry half the
 *     load (symmetry), the sum of the vertical forces is the load (1e-9);
 *  2. rolling at 30 m/s for 0.05 s (ABM4): no drop transient (height within 1e-8 m of the
 *     static one), N = weight to 1e-6, longitudinal and lateral creepages ~0 (|xi|, |eta| <
 *     1e-6), the spin creepage equal to the geometric spin of a coned wheel rolling without
 *     slip, phi = Omega (a . n) / V (Kalker 1990; a the axle, n the contact normal), and no
 *     lateral drift;
 *  2b. thrown up at 0.3 m/s: both wheels report contact loss at once (time, x = x0 + V t) and
 *     regain after the ballistic flight 2 v / g' (3 %);
 *  2c. moved 0.1 m sideways: derailment reported (error + event) with time and position;
 *  2d. FASTSIM: steady rolling as well; its spin creep force within 25 % of SHE's (7.7 %);
 *  1b. gauge 1.435 m: the two-point contact of the 2D table (11 mm apart) with opposite
 *     longitudinal creepages and no axle moment;
 *  3. bad input, each a clear error: a wheelset off the rails (laterally), a wheelset beyond
 *     the rail ends, the right rail given at y > 0 (the convention), a wheel pressed far into
 *     the rail (force sanity), a time step beyond the contact's stability limit, and the
 *     recommended dt checked against the closed-form Hertz frequency sqrt(1.5 N / (delta m/2)).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bl_test.h"
#include "bl_test_profile.h"
#include "contact_geometry.h"
#include "wheeltrack.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static bl_profile *load(bl_ctx *ctx, const char *name) { return bl_test_profile(ctx, name, NULL); }

typedef struct {
    bl_mbs *s;
    bl_wheeltrack *wt;
    int body;
    double W;
} rig;

/* System: wheelset preset at x0, speed V; rigid rails from -5 to 200 m at Y = -+YR. */
static int creep_method = BL_CREEP_SHE;

static int build(bl_ctx *ctx, rig *r, const bl_profile *wp, const bl_profile *rp, double YR,
                 double x0, double V, double right_Y)
{
    memset(r, 0, sizeof *r);
    bl_mbs_new(ctx, &r->s);
    bl_wheelset_opts wo;
    bl_wheelset_defaults(&wo);
    wo.speed = V, wo.x0 = x0, wo.axle_load = 1e5;
    r->body = bl_wheelset_add(r->s, "ws", &wo);
    r->W = wo.mass * wo.g + wo.axle_load;
    double xs[2] = {-5, 200};
    bl_wheeltrack_rail rails[2];
    memset(rails, 0, sizeof rails);
    for (int k = 0; k < 2; k++) rails[k].n = 2, rails[k].x = xs;
    rails[BL_WT_RIGHT].Y0 = right_Y, rails[BL_WT_LEFT].Y0 = YR;
    bl_wheeltrack_opts o;
    bl_wheeltrack_defaults(&o);
    o.wheel = wp, o.rail = rp, o.static_load = r->W;
    o.contact.creep_method = creep_method;
    return bl_wheeltrack_new(r->s, "ws", r->body, 0, rails, &o, &r->wt);
}

static void unbuild(rig *r)
{
    bl_mbs_free(&r->s);
    bl_wheeltrack_free(&r->wt);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_profile *wp = load(ctx, "MBench_S1002_v3.prw"), *rp = load(ctx, "MBench_UIC60_v3.prr");
    ASSERT_TRUE(wp && rp);
    if (!wp || !rp) return BL_TEST_END();
    /* the 2D geometry table: centred wheelset touching height and contact point */
    bl_geom_params gp;
    bl_geom_params_default(&gp);
    gp.wheel = wp, gp.rail = rp;
    gp.gauge = 1.430;   /* one contact per wheel when centred (1.435: two-point, below) */
    bl_geometry *g = NULL;
    bl_geom_row row;
    ASSERT_EQ_INT(bl_geometry_new(ctx, &gp, &g), 0);
    ASSERT_EQ_INT(bl_geometry_eval(g, 0.0, 0.0, &row), 0);
    double YR = row.right.Y - row.right.y_rail;
    bl_geometry_free(&g);

    /* 1. static start */
    rig r;
    ASSERT_EQ_INT(build(ctx, &r, wp, rp, YR, 1.0, 30.0, -YR), 0);
    ASSERT_EQ_INT(bl_mbs_init(r.s), 0);
    int st = bl_wheeltrack_equilibrium(&r.wt, 1, r.s, NULL);
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    const bl_wheeltrack_wheel *wr = bl_wheeltrack_result(r.wt, BL_WT_RIGHT);
    const bl_wheeltrack_wheel *wl = bl_wheeltrack_result(r.wt, BL_WT_LEFT);
    double R[3], A[9], Rd[3], w[3];
    bl_mbs_body_state(r.s, r.body, R, A, Rd, w);
    ASSERT_EQ_INT(wr->ncontact, 1);
    ASSERT_EQ_INT(wl->ncontact, 1);
    ASSERT_NEAR(wr->Fw[2] + wl->Fw[2], r.W, 1e-9);
    ASSERT_NEAR(wr->Fw[2], 0.5 * r.W, 1e-6);
    ASSERT_NEAR(wr->N, wl->N, 1e-6);
    ASSERT_ABS(wr->y, -(YR + row.right.y_rail), 2e-4);   /* contact point, mirrored table */
    ASSERT_ABS(wl->y, YR + row.right.y_rail, 2e-4);
    const bl_contact_point *c = &wr->res.c[0];
    double dh = c->delta / c->n[2];       /* approach along the normal -> vertical drop */
    double dhertz = pow(c->N / c->hertz.K, 2.0 / 3.0);
    printf("static: z = %.9f m, touching height (2D table) %.9f m, N = %.1f N, delta = %.3f um "
           "(Hertz %.3f um), contact y = %.2f mm (table %.2f mm), a x b = %.2f x %.2f mm\n",
           R[2], row.z, c->N, c->delta * 1e6, dhertz * 1e6, (wr->y + YR) * 1e3,
           -row.right.y_rail * 1e3, c->hertz.a * 1e3, c->hertz.b * 1e3);
    ASSERT_NEAR(c->delta, dhertz, 1e-9);
    ASSERT_ABS(R[2], row.z - dh, 2e-6);   /* 2D table samples the profile at 0.1 mm */
    ASSERT_ABS(R[1], 0, 1e-12);
    ASSERT_ABS(Rd[2], 0, 0);

    /* recommended dt against the closed-form Hertz frequency on a rigid rail */
    double dtr, dtm, om;
    ASSERT_EQ_INT(bl_wheeltrack_dt(r.wt, r.s, &dtr, &dtm, &om), 0);
    double om_h = sqrt(1.5 * c->N / c->delta / (0.5 * 1568));
    ASSERT_NEAR(om, om_h, 1e-9);
    ASSERT_NEAR(dtm, 0.3 / om_h, 1e-9);       /* ABM4 on the contact spring (measured 0.35) */
    ASSERT_NEAR(dtr, fmin(2 * M_PI / om_h / 40, 0.7 * dtm), 1e-9);   /* the rule, theory §5 */
    printf("contact frequency %.1f Hz, dt recommended %.3g s, max %.3g s\n", om / (2 * M_PI),
           dtr, dtm);
    ASSERT_EQ_INT(bl_wheeltrack_check_dt(r.wt, r.s, 0.5 * dtr), 0);
    ASSERT_EQ_INT(bl_wheeltrack_check_dt(r.wt, r.s, 0.5 * (dtr + dtm)), 1);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "recommended");
    ASSERT_EQ_INT(bl_wheeltrack_check_dt(r.wt, r.s, 2 * dtm), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "stability limit");
    bl_ctx_clear(ctx);

    /* 2. rolling at 30 m/s */
    bl_ode_opts oo = {0};
    oo.method = BL_INT_ABM, oo.h = 2e-5;
    bl_mbs_set_integrator(r.s, &oo);
    double z0 = R[2], dz = 0, dN = 0, xi = 0, eta = 0, dphi = 0, ymax = 0;
    for (int i = 0; i < 2500 && !st; i++) {
        st = bl_mbs_step(r.s, 1.0);
        if (!st) st = bl_wheeltrack_update(r.wt, r.s);
        if (st) break;
        bl_mbs_body_state(r.s, r.body, R, A, Rd, w);
        dz = fmax(dz, fabs(R[2] - z0));
        ymax = fmax(ymax, fabs(R[1]));
        dN = fmax(dN, fabs(wr->Fw[2] + wl->Fw[2] - r.W) / r.W);
        for (int k = 0; k < 2; k++) {
            const bl_wheeltrack_wheel *ww = bl_wheeltrack_result(r.wt, k);
            const bl_contact_point *cc = &ww->res.c[0];
            double a[3] = {A[1], A[4], A[7]}, Om = bl_dot3(w, a);
            double phig = Om * bl_dot3(a, cc->n) / bl_dot3(Rd, cc->t1);
            xi = fmax(xi, fabs(ww->xi)), eta = fmax(eta, fabs(ww->eta));
            dphi = fmax(dphi, fabs(ww->phi - phig) / fabs(phig));
        }
    }
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    printf("rolling 0.05 s at 30 m/s: max |dz| %.3g m, max |sum Fz - W|/W %.3g, max |xi| %.3g, "
           "|eta| %.3g, spin vs geometric %.3g (phi = %.5f 1/m), max |y| %.3g m\n", dz, dN, xi,
           eta, dphi, wr->phi, ymax);
    ASSERT_TRUE(r.s->t > 0.0499);
    ASSERT_TRUE(dz < 1e-8);
    ASSERT_TRUE(dN < 1e-6);
    ASSERT_TRUE(xi < 1e-6 && eta < 1e-6);
    ASSERT_TRUE(dphi < 1e-6);
    ASSERT_TRUE(fabs(wr->phi) > 0.01);     /* the coned wheel's spin is not zero */
    ASSERT_TRUE(ymax < 1e-9);
    int nev;
    bl_wheeltrack_events(r.wt, &nev);
    ASSERT_EQ_INT(nev, 0);
    double Fy_she = wr->Fy;

    /* 2b. a jump: thrown up at 0.3 m/s the wheels leave the rails and land after about
     * 2 v / g' (g' = W / m, the vertical load over the mass); events say when and where */
    bl_body *b = &r.s->bodies[r.body];
    double t0 = r.s->t, gp2 = r.W / 1568, tland = -1;
    r.s->y[r.s->nq + b->iv + 2] = 0.3;
    bl_mbs_state_changed(r.s);
    for (int i = 0; i < 1000 && !st; i++) {
        st = bl_mbs_step(r.s, 1.0);
        if (!st) st = bl_wheeltrack_update(r.wt, r.s);
        const bl_wheeltrack_event *ev = bl_wheeltrack_events(r.wt, &nev);
        if (tland < 0 && nev >= 3 && ev[nev - 1].type == BL_WT_REGAIN) tland = ev[nev - 1].t;
    }
    ASSERT_EQ_INT(st, 0);
    const bl_wheeltrack_event *ev = bl_wheeltrack_events(r.wt, &nev);
    ASSERT_TRUE(nev >= 4);
    if (nev >= 4) {
        char line[160];
        bl_wheeltrack_event_text(r.wt, &ev[0], line, sizeof line);
        printf("jump: %d events; first: %s; landing after %.4f s (2 v / g' = %.4f s)\n", nev,
               line, tland - t0, 2 * 0.3 / gp2);
        ASSERT_STR_CONTAINS(line, "wheel lost contact at t = ");
        ASSERT_EQ_INT(ev[0].type, BL_WT_LOSS);
        ASSERT_EQ_INT(ev[1].type, BL_WT_LOSS);
        ASSERT_TRUE(ev[0].wheel != ev[1].wheel);
        ASSERT_TRUE(ev[0].t - t0 < 5e-4);            /* the Hertz spring lets go at once */
        ASSERT_NEAR(ev[0].x, 1.0 + 30 * ev[0].t, 1e-6);
        ASSERT_NEAR(tland - t0, 2 * 0.3 / gp2, 0.03);  /* flight + release/compression */
    }

    /* 2c. derailment: the wheelset moved 0.1 m sideways at the same height */
    double ysave = r.s->y[b->iq + 1];
    r.s->y[b->iq + 1] += 0.1;
    ASSERT_EQ_INT(bl_wheeltrack_update(r.wt, r.s), BL_EDIVERGE);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "derailed at t = ");
    printf("derailment: %s\n", bl_ctx_message(ctx));
    ev = bl_wheeltrack_events(r.wt, &nev);
    ASSERT_EQ_INT(ev[nev - 1].type, BL_WT_DERAIL);
    bl_ctx_clear(ctx);
    r.s->y[b->iq + 1] = ysave;

    /* 3a. force sanity: the wheel pushed 5 mm into the rail */
    r.s->y[b->iq + 2] -= 5e-3;
    ASSERT_EQ_INT(bl_wheeltrack_update(r.wt, r.s), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "beyond any physical wheel load");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "right rail at y < 0");
    bl_ctx_clear(ctx);
    unbuild(&r);

    /* 2d. FASTSIM instead of Shen-Hedrick-Elkins: steady rolling too; the spin creep force
     * of the coned wheel against SHE's (Kalker's linear spin coefficient C23, saturated) */
    creep_method = BL_CREEP_FASTSIM;
    ASSERT_EQ_INT(build(ctx, &r, wp, rp, YR, 1.0, 30.0, -YR), 0);
    bl_mbs_init(r.s);
    ASSERT_EQ_INT(bl_wheeltrack_equilibrium(&r.wt, 1, r.s, NULL), 0);
    wr = bl_wheeltrack_result(r.wt, BL_WT_RIGHT), wl = bl_wheeltrack_result(r.wt, BL_WT_LEFT);
    bl_mbs_set_integrator(r.s, &oo);
    bl_mbs_body_state(r.s, r.body, R, NULL, NULL, NULL);
    z0 = R[2], dz = 0, dN = 0;
    for (int i = 0; i < 500 && !st; i++) {
        st = bl_mbs_step(r.s, 1.0);
        if (!st) st = bl_wheeltrack_update(r.wt, r.s);
        bl_mbs_body_state(r.s, r.body, R, NULL, NULL, NULL);
        dz = fmax(dz, fabs(R[2] - z0));
        dN = fmax(dN, fabs(wr->Fw[2] + wl->Fw[2] - r.W) / r.W);
    }
    ASSERT_EQ_INT(st, 0);
    printf("FASTSIM: max |dz| %.3g m, max |sum Fz - W|/W %.3g, xi %.3g, spin creep Fy %.1f N "
           "(SHE %.1f N)\n", dz, dN, wr->xi, wr->Fy, Fy_she);
    ASSERT_TRUE(dz < 1e-8 && dN < 1e-6);
    ASSERT_TRUE(fabs(wr->xi) < 1e-5);
    ASSERT_TRUE(wr->Fy * Fy_she > 0);
    ASSERT_NEAR(wr->Fy, Fy_she, 0.25);
    creep_method = BL_CREEP_SHE;
    unbuild(&r);

    /* 1b. gauge 1.435 m: the centred S1002 touches UIC60 at two points 11 mm apart (2D table:
     * second gap 8 um < the Hertz approach); rolling on both radii at once is impossible for
     * a rigid axle: the steady spin balances the two longitudinal creep forces' moments */
    gp.gauge = 1.435;
    ASSERT_EQ_INT(bl_geometry_new(ctx, &gp, &g), 0);
    ASSERT_EQ_INT(bl_geometry_eval(g, 0.0, 0.0, &row), 0);
    ASSERT_TRUE(row.right.two_point && row.right.gap2 < 2e-5);
    double YR2 = row.right.Y - row.right.y_rail;
    bl_geometry_free(&g);
    ASSERT_EQ_INT(build(ctx, &r, wp, rp, YR2, 1.0, 30.0, -YR2), 0);
    bl_mbs_init(r.s);
    ASSERT_EQ_INT(bl_wheeltrack_equilibrium(&r.wt, 1, r.s, NULL), 0);
    wr = bl_wheeltrack_result(r.wt, BL_WT_RIGHT), wl = bl_wheeltrack_result(r.wt, BL_WT_LEFT);
    bl_mbs_body_state(r.s, r.body, R, A, Rd, w);
    ASSERT_EQ_INT(wr->ncontact, 2);
    ASSERT_EQ_INT(wl->ncontact, 2);
    ASSERT_NEAR(wr->Fw[2] + wl->Fw[2], r.W, 1e-9);
    double Max = 0;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 3; i++) Max += bl_wheeltrack_result(r.wt, k)->Fw[3 + i] * A[3 * i + 1];
    ASSERT_ABS(Max, 0, 1e-6);
    if (wr->ncontact == 2) {
        const bl_contact_point *c0 = &wr->res.c[0], *c1 = &wr->res.c[1];
        printf("two-point: N = %.0f + %.0f N, xi = %.3g / %.3g, axle moment %.2g N m\n", c0->N,
               c1->N, c0->xi, c1->xi, Max);
        ASSERT_TRUE(c0->xi * c1->xi < 0);
        ASSERT_ABS(fabs(c1->p_r[1] - c0->p_r[1]), fabs(row.right.y_rail2 - row.right.y_rail), 5e-4);
    }
    unbuild(&r);

    /* 3b. off the rails laterally */
    ASSERT_EQ_INT(build(ctx, &r, wp, rp, YR, 1.0, 0.0, -YR), 0);
    bl_mbs_init(r.s);
    r.s->y[r.s->bodies[r.body].iq + 1] = 0.3;
    ASSERT_EQ_INT(bl_wheeltrack_equilibrium(&r.wt, 1, r.s, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "off the rails");
    printf("off the rails: %s\n", bl_ctx_message(ctx));
    bl_ctx_clear(ctx);
    unbuild(&r);
    /* 3c. beyond the rail ends */
    ASSERT_EQ_INT(build(ctx, &r, wp, rp, YR, 250.0, 0.0, -YR), 0);
    bl_mbs_init(r.s);
    ASSERT_EQ_INT(bl_wheeltrack_equilibrium(&r.wt, 1, r.s, NULL), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "outside the right rail");
    printf("beyond the rails: %s\n", bl_ctx_message(ctx));
    bl_ctx_clear(ctx);
    unbuild(&r);
    /* 3d. the right rail at +y */
    ASSERT_EQ_INT(build(ctx, &r, wp, rp, YR, 1.0, 0.0, +YR), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "rails.right is at Y0 = 0.7");
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "right rail at y < 0");
    printf("wrong side: %s\n", bl_ctx_message(ctx));
    bl_ctx_clear(ctx);
    ASSERT_TRUE(r.wt == NULL);
    unbuild(&r);

    bl_profile_free(&wp);
    bl_profile_free(&rp);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
