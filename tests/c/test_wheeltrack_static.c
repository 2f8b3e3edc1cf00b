/*
 * test_wheeltrack_static.c -- wheelsets at rest on a flexible modal track
 * (core/sim/wheeltrack*.c): the static start against the FE static solve.
 *
 * Track (test_wheeltrack_track.h): two rails (Timoshenko beams, the seed's rail section of
 * Table I) 6 m long on discrete springs every 0.2 m (x, y, z), twist held; its modal basis =
 * 30 eigenmodes + static corrections at the rail DOF near the wheels (core/modal), the track a
 * fixed-frame FFR body of the rows of Phi at the rail nodes.  Two Table II wheelsets (100 kN axle load each, a
 * bogie 2 m apart, one of them between nodes) with S1002 wheels on UIC60 1:40 rails.
 *  1. the static start: the contact forces carry each wheelset's load (1e-9; required 1 %);
 *  2. the rail deflection of the modal track equals the FE static solve (core/fe/static.c,
 *     CHOLMOD on the assembled K, not the modal path) under the same contact forces mapped to
 *     the nodes by the rail shape functions (2 %; the basis spans the static response, so it
 *     agrees to round-off), and the deflection under the wheel is near the Winkler beam's
 *     P beta / 2k (Timoshenko 1915; Hetenyi 1946) for the smeared foundation (10 %: the
 *     Timoshenko rail's shear deformation and the discrete supports add 6 %);
 *  3. no drop transient: integrated for 0.02 s (ABM4 with the exact modal propagator, at the
 *     element's recommended dt) the wheelset heights stay within 1 % of the Hertz approach of
 *     their static values and the loads within 1 %;
 *  4. a wheelset starting on the rigid rail extension (x_min) is in equilibrium there.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bl_test.h"
#include "contact_geometry.h"
#include "static.h"
#include "test_wheeltrack_track.h"
#include "wheeltrack.h"

typedef struct {
    bl_mbs *s;
    int track, nw, body[2];
    bl_wheeltrack *wt[2];
    double W;
} sys;

static int build_sys(bl_ctx *ctx, sys *y, const track *t, const bl_profile *wp,
                     const bl_profile *rp, double YR, const double *x0, int nw, double x_min)
{
    memset(y, 0, sizeof *y);
    bl_mbs_new(ctx, &y->s);
    bl_ffr_data d;
    memset(&d, 0, sizeof d);
    d.nmodes = t->md->ncols, d.omega = t->omega;
    y->track = bl_mbs_add_ffr(y->s, "track", &d, 1, NULL, NULL, NULL, NULL);
    bl_wheeltrack_rail rails[2];
    memset(rails, 0, sizeof rails);
    for (int k = 0; k < 2; k++) {
        rails[k].n = NN, rails[k].x = t->x, rails[k].phi = t->phi[k];
        rails[k].ld = t->md->ncols, rails[k].Y0 = k == 0 ? -YR : YR;
        rails[k].x_min = x_min;
    }
    y->nw = nw;
    for (int i = 0; i < nw; i++) {
        bl_wheelset_opts wo;
        bl_wheelset_defaults(&wo);
        wo.x0 = x0[i], wo.axle_load = 1e5, wo.z0 = 0.47;
        char nm[16];
        snprintf(nm, sizeof nm, "ws%d", i + 1);
        y->body[i] = bl_wheelset_add(y->s, nm, &wo);
        y->W = wo.mass * wo.g + wo.axle_load;
        bl_wheeltrack_opts o;
        bl_wheeltrack_defaults(&o);
        o.wheel = wp, o.rail = rp, o.static_load = y->W;
        int st = bl_wheeltrack_new(y->s, nm, y->body[i], y->track, rails, &o, &y->wt[i]);
        if (st) return st;
    }
    int st = bl_mbs_init(y->s);
    if (!st) st = bl_wheeltrack_equilibrium(y->wt, nw, y->s, NULL);
    return st;
}

static void free_sys(sys *y)
{
    bl_mbs_free(&y->s);
    for (int i = 0; i < y->nw; i++) bl_wheeltrack_free(&y->wt[i]);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    bl_profile *wp = load(ctx, "MBench_S1002_v3.prw"), *rp = load(ctx, "MBench_UIC60_v3.prr");
    /* rail profile origins where a centred wheelset touches at one point per wheel */
    double YR = centred_rail_y(ctx, wp, rp);
    track t;
    const double xw[3] = {2.05, 4.05, 0.0};
    int st = build_track(ctx, &t, YR, xw, 3);
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    if (st) return BL_TEST_END();
    int nc = t.md->ncols;
    printf("track: %d DOF, %d modes + %d static corrections (%.1f .. %.0f Hz)\n", t.md->ndof,
           t.md->nmodes, t.md->nenrich, t.md->freq[0], t.md->freq[nc - 1]);

    /* 1. two wheelsets at rest */
    sys y;
    const double x0[2] = {2.05, 4.05};
    st = build_sys(ctx, &y, &t, wp, rp, YR, x0, 2, 0);
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    double passes = 0;
    bl_ctx_stat_get(ctx, "wheeltrack.static_passes", &passes);
    double Fz[2] = {0, 0};
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++) {
            const bl_wheeltrack_wheel *r = bl_wheeltrack_result(y.wt[i], k);
            ASSERT_TRUE(r->ncontact >= 1);
            Fz[i] += r->Fw[2];
        }
    printf("static start: %g passes, wheel loads %.3f / %.3f kN (W = %.3f kN)\n", passes,
           Fz[0] / 1e3, Fz[1] / 1e3, y.W / 1e3);
    ASSERT_NEAR(Fz[0], y.W, 1e-9);
    ASSERT_NEAR(Fz[1], y.W, 1e-9);

    /* 2. the FE static solve with the contact forces as nodal loads */
    bl_rail *fr[2] = {NULL, NULL};
    double *Q6 = bl_calloc(ctx, 6 * NN, sizeof(double));
    for (int k = 0; k < 2; k++) {
        bl_rail_new(ctx, rp, k == 0 ? -1 : 1, k == 0 ? -YR : YR, 0, NN, t.x, &fr[k]);
        memset(Q6, 0, 6 * NN * sizeof(double));
        for (int i = 0; i < 2; i++) {
            const bl_contact_result *res = &bl_wheeltrack_result(y.wt[i], k)->res;
            for (int c = 0; c < res->ncontact; c++) {
                const bl_contact_point *cp = &res->c[c];
                double F[3] = {-cp->F[0], -cp->F[1], -cp->F[2]}, M[3] = {-cp->M[0], -cp->M[1], -cp->M[2]};
                ASSERT_EQ_INT(bl_rail_generalized(fr[k], cp->x, cp->s_r, F, M, Q6, NULL), 0);
            }
        }
        for (int i = 0; i < NN; i++) bl_model_add_load(t.m, t.node[k][i], Q6 + 6 * i);
    }
    bl_static_result *sr = NULL;
    ASSERT_EQ_INT(bl_static_solve(ctx, t.m, &sr), 0);
    const double *eta = bl_mbs_modal_q(y.s, y.track, NULL);
    double emax = 0, umax = 0, uz_modal_mid = 0, uz_fe_mid = 0;
    for (int k = 0; k < 2 && sr; k++)
        for (int i = 0; i < NN; i++)
            for (int d = 1; d < 3; d++) {
                double um = 0, ufe = sr->u[6 * t.node[k][i] + d];
                for (int j = 0; j < nc; j++) um += t.phi[k][(6 * i + d) * nc + j] * eta[j];
                emax = fmax(emax, fabs(um - ufe));
                if (d == 2) umax = fmax(umax, fabs(ufe));
                if (d == 2 && k == 0 && i == 10) uz_modal_mid = um, uz_fe_mid = ufe;
            }
    /* Winkler: k = KZ / 0.2 m, EI = E Iyy; w0 = P beta / (2 k), P one wheel's load */
    double kf = KZ / (LEN / NEL), EI = 210e9 * 2010e-8, beta = pow(kf / (4 * EI), 0.25);
    double P = 0.5 * y.W, w0 = P * beta / (2 * kf);
    printf("rail deflection: modal vs FE static max diff %.3g m of max %.4g m (%.2g %%); "
           "uz at x = 2 m: modal %.6e, FE %.6e; Winkler under the wheel %.4e m\n", emax, umax,
           100 * emax / umax, uz_modal_mid, uz_fe_mid, w0);
    ASSERT_TRUE(emax <= 0.02 * umax);
    ASSERT_NEAR(uz_modal_mid, uz_fe_mid, 0.02);
    ASSERT_NEAR(umax, w0, 0.10);    /* shear deformation and discrete supports: +6 % */
    bl_static_result_free(ctx, &sr);
    for (int k = 0; k < 2; k++) bl_rail_free(&fr[k]);
    bl_free(ctx, Q6);

    /* 3. hold for 0.02 s: no drop transient */
    double dtr, dtm, om;
    ASSERT_EQ_INT(bl_wheeltrack_dt(y.wt[0], y.s, &dtr, &dtm, &om), 0);
    printf("contact frequency on the track %.1f Hz, dt recommended %.3g s (max %.3g s)\n",
           om / (2 * M_PI), dtr, dtm);
    /* the rail's modal mass at the contact raises the frequency above the rigid-rail one */
    const bl_wheeltrack_wheel *w0r = bl_wheeltrack_result(y.wt[0], 0);
    ASSERT_TRUE(om > sqrt(1.5 * w0r->N / w0r->delta / (0.5 * 1568)));
    ASSERT_EQ_INT(bl_wheeltrack_check_dt(y.wt[0], y.s, dtr), 0);
    ASSERT_EQ_INT(bl_wheeltrack_check_dt(y.wt[0], y.s, 2.5 * dtm), BL_EINVAL);
    bl_ctx_clear(ctx);
    y.s->exact_modal = 1;
    bl_ode_opts oo = {0};
    oo.method = BL_INT_ABM, oo.h = dtr;
    bl_mbs_set_integrator(y.s, &oo);
    double z0[2], dmax = 0, fmaxd = 0, delta0 = bl_wheeltrack_result(y.wt[0], 0)->delta;
    for (int i = 0; i < 2; i++) z0[i] = y.s->y[y.s->bodies[y.body[i]].iq + 2];
    int nst = (int)ceil(0.02 / dtr);
    for (int n = 0; n < nst && !st; n++) {
        st = bl_mbs_step(y.s, 1.0);
        for (int i = 0; i < 2 && !st; i++) {
            st = bl_wheeltrack_update(y.wt[i], y.s);
            double f = bl_wheeltrack_result(y.wt[i], 0)->Fw[2] + bl_wheeltrack_result(y.wt[i], 1)->Fw[2];
            fmaxd = fmax(fmaxd, fabs(f - y.W) / y.W);
            dmax = fmax(dmax, fabs(y.s->y[y.s->bodies[y.body[i]].iq + 2] - z0[i]));
        }
    }
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    printf("hold %d steps: max height change %.3g m (Hertz approach %.3g m), max load change "
           "%.3g\n", nst, dmax, delta0, fmaxd);
    ASSERT_TRUE(dmax < 0.01 * delta0);
    ASSERT_TRUE(fmaxd < 0.01);
    free_sys(&y);

    /* 4. on the rigid rail extension */
    const double xr[1] = {-1.0};
    st = build_sys(ctx, &y, &t, wp, rp, YR, xr, 1, -3.0);
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    double f = bl_wheeltrack_result(y.wt[0], 0)->Fw[2] + bl_wheeltrack_result(y.wt[0], 1)->Fw[2];
    ASSERT_NEAR(f, y.W, 1e-7);
    free_sys(&y);

    free_track(ctx, &t);
    bl_profile_free(&wp);
    bl_profile_free(&rp);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
