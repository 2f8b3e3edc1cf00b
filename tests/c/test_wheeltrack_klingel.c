/*
 * test_wheeltrack_klingel.c -- the lateral behaviour of the wheelset/track element: a Table II
 * wheelset (S1002 on UIC60 1:40, rigid rails) started 1 mm off centre at 10 m/s sways with
 * Klingel's kinematic wavelength
 *     L = 2 pi sqrt(r0 e / lambda_e)
 * (Klingel 1883; Wickens, Fundamentals of Rail Vehicle Dynamics 2003, eq. 2.9), e the half
 * distance of the contact points, lambda_e the equivalent conicity at that amplitude from the
 * independent 2D contact-geometry table (contact_geometry.c, harmonic linearisation).  The
 * suspension (13.5 / 25 kN/m) is weak against the creep forces (f11 ~ 10 MN), so the motion is
 * the kinematic one to a few per cent (measured 9.11 m against 8.81 m: 3.4 %); from the zero
 * crossings of y(x) over 3 waves.  1 mm keeps the sway in the linear range of this profile
 * pair (equivalent conicity 0.173 at 1 mm, 0.182 at 2 mm, 0.56 at 3 mm where the contact jumps
 * to the flange root); no contact loss on the way.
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

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_profile *wp = load(ctx, "MBench_S1002_v3.prw"), *rp = load(ctx, "MBench_UIC60_v3.prr");
    ASSERT_TRUE(wp && rp);
    if (!wp || !rp) return BL_TEST_END();
    const double A0 = 1e-3, V = 10.0;
    bl_geom_params gp;
    bl_geom_params_default(&gp);
    gp.wheel = wp, gp.rail = rp, gp.gauge = 1.430;
    bl_geometry *g = NULL;
    bl_geom_row row;
    double lam = 0;
    ASSERT_EQ_INT(bl_geometry_new(ctx, &gp, &g), 0);
    ASSERT_EQ_INT(bl_geometry_eval(g, 0.0, 0.0, &row), 0);
    ASSERT_EQ_INT(bl_geometry_conicity(g, A0, 64, &lam), 0);
    for (int i = 1; i <= 3; i++) {
        double l;
        bl_geometry_conicity(g, 1e-3 * i, 64, &l);
        printf("equivalent conicity at %d mm: %.4f\n", i, l);
    }
    double YR = row.right.Y - row.right.y_rail, e = row.right.Y;
    bl_geometry_free(&g);

    bl_mbs *s = NULL;
    bl_mbs_new(ctx, &s);
    bl_wheelset_opts wo;
    bl_wheelset_defaults(&wo);
    wo.speed = V, wo.x0 = 0, wo.axle_load = 1e5;
    int b = bl_wheelset_add(s, "ws", &wo);
    double xs[2] = {-5, 100};
    bl_wheeltrack_rail rails[2];
    memset(rails, 0, sizeof rails);
    for (int k = 0; k < 2; k++) rails[k].n = 2, rails[k].x = xs;
    rails[BL_WT_RIGHT].Y0 = -YR, rails[BL_WT_LEFT].Y0 = YR;
    bl_wheeltrack_opts o;
    bl_wheeltrack_defaults(&o);
    o.wheel = wp, o.rail = rp, o.static_load = wo.mass * wo.g + wo.axle_load;
    bl_wheeltrack *wt = NULL;
    ASSERT_EQ_INT(bl_wheeltrack_new(s, "ws", b, 0, rails, &o, &wt), 0);
    ASSERT_EQ_INT(bl_mbs_init(s), 0);
    s->y[s->bodies[b].iq + 1] = A0;           /* 3 mm towards the left rail */
    int st = bl_wheeltrack_equilibrium(&wt, 1, s, NULL);
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    double dt, dtm;
    bl_wheeltrack_dt(wt, s, &dt, &dtm, NULL);
    bl_ode_opts oo = {0};
    oo.method = BL_INT_ABM, oo.h = dt;
    bl_mbs_set_integrator(s, &oo);
    double xc[8], yprev = A0, xprev = 0, ymax = 0;
    int nc = 0;
    while (!st && nc < 7 && s->t < 10.0) {
        st = bl_mbs_step(s, 10.0);
        if (!st) st = bl_wheeltrack_update(wt, s);
        double R[3];
        bl_mbs_body_state(s, b, R, NULL, NULL, NULL);
        ymax = fmax(ymax, fabs(R[1]));
        if ((R[1] < 0) != (yprev < 0))          /* zero crossing, linear interpolation */
            xc[nc++] = xprev + (R[0] - xprev) * yprev / (yprev - R[1]);
        yprev = R[1], xprev = R[0];
    }
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    ASSERT_TRUE(nc >= 7);
    if (nc >= 7) {
        double L = (xc[6] - xc[0]) / 3, Lk = 2 * M_PI * sqrt(wo.r0 * e / lam);
        printf("sway at %g m/s from y = %g mm: wavelength %.3f m over 3 waves (Klingel %.3f m "
               "with conicity %.4f, e = %.4f m), max |y| %.2f mm\n", V, A0 * 1e3, L, Lk, lam,
               e, ymax * 1e3);
        ASSERT_NEAR(L, Lk, 0.05);
    }
    int nev;
    const bl_wheeltrack_event *ev = bl_wheeltrack_events(wt, &nev);
    for (int i = 0; i < nev && i < 6; i++) {
        char line[160];
        bl_wheeltrack_event_text(wt, &ev[i], line, sizeof line);
        printf("  %s\n", line);
    }
    ASSERT_EQ_INT(nev, 0);
    bl_mbs_free(&s);
    bl_wheeltrack_free(&wt);
    bl_profile_free(&wp);
    bl_profile_free(&rp);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
