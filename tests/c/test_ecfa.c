/*
 * test_ecfa.c -- 3D contact search on a deforming rail (core/contact/railcurve.c, core/contact/ecfa.c).
 *  1. analytic: a conical wheel (slope gamma, r0 = 0.46 m) on a straight cylindrical rail
 *     head (R = 0.3 m, circ_r300.prr): the contact lies in the axle plane; the penetration
 *     is delta = R - (gamma (Y0 - Yw) + R + Zc - r0) / sqrt(1 + gamma^2) (distance from the
 *     circle centre to the cone generator), the rail contact at y = -R gamma/sqrt(1+gamma^2),
 *     contact angle atan(gamma), curvatures A = cos(angle)/(2 rho), B = 1/(2 R);
 *     N = K_H delta^1.5 with K_H from hertz.c;
 *  2. a rail deflected as the static solution of a beam on a Winkler foundation under a
 *     point load, w(x) = -w0 e^(-b|x-x0|) (cos b|x-x0| + sin b|x-x0|) (Timoshenko,
 *     "Strength of materials" II, ch. 1), nodes every 0.3 m with the exact slopes as
 *     rotations: the wheel swept along it with its height following the rail keeps the
 *     ECFA search converged in <= 4 warm-started iterations and the prescribed penetration;
 *  3. virtual work: for the contact force F and spin moment M on the rail and any virtual
 *     nodal displacement dq, Q . dq = F . dr + M . dtheta at the contact material point
 *     (and with modal coordinates dq = Phi deta: (Phi^T Q) . deta); sum of vertical nodal
 *     forces = F_z (partition of unity);
 *  4. the wheel lifted off: no contact (status), not an error; wheel outside the rail: error;
 *  5. S1002 on UIC60 1:40 against the independent 2D geometry table (contact_geometry.c):
 *     with the wheel posed at the table's roll and height, the ECFA solution touches
 *     (|delta| < 1 um) at the table's rail contact point; at y = 6.5 mm the flange slot
 *     finds the flange contact (angle > 60 deg) and the tread slot a separation;
 *  6. two simultaneous contacts: at the shift y* where the 2D table's contact jumps from
 *     the tread to the flange root (found by bisection), both regions touch; the 3D search
 *     pressed 5 um returns two active contacts at the table's two rail positions;
 *  7. FE -> geometric nodes: a field cubic between FE nodes is reproduced exactly on a
 *     different set of geometric nodes, and the forces mapped back preserve the virtual
 *     work (Q_geo . T dq = T^T Q_geo . dq).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bl_test.h"
#include "bl_test_profile.h"
#include "contact_ecfa.h"
#include "contact_geometry.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The profile data are printed to 1e-6 mm: a light smoothing spline (lambda 1e-10)
 * removes the rounding noise from the curvature (see test_profile.c). */
static bl_profile *load(bl_ctx *ctx, const char *name)
{
    bl_profile_opts o;
    bl_profile_opts_default(&o);
    o.smooth = 1e-10;
    return bl_test_profile(ctx, name, &o);
}

static const double GAM = 0.025, RR = 0.3, R0 = 0.46, Y0 = 0.75;

static double exact_delta(double Yw, double Zc)
{
    return RR - (GAM * (Y0 - Yw) + RR + Zc - R0) / sqrt(1 + GAM * GAM);
}

static void test_cone_cylinder(bl_ctx *ctx, bl_rail *rail, bl_wheel *w)
{
    bl_contact_params par;
    bl_contact_params_default(&par);
    bl_contact_state st;
    memset(&st, 0, sizeof st);
    const double cases[][2] = {{0.750, 0.0001}, {0.752, 0.00005}, {0.747, 0.0002}};
    for (int k = 0; k < 3; k++) {
        w->R[0] = 4.2, w->R[1] = cases[k][0];
        /* choose the height that gives penetration cases[k][1] */
        w->R[2] = R0 - RR + (RR - cases[k][1]) * sqrt(1 + GAM * GAM) - GAM * (Y0 - w->R[1]);
        bl_contact_result res;
        ASSERT_EQ_INT(bl_contact_eval(ctx, rail, w, &par, &st, &res, NULL), 0);
        ASSERT_EQ_INT(res.ncontact, 1);
        if (res.ncontact < 1) continue;
        bl_contact_point *c = &res.c[0];
        ASSERT_ABS(c->delta, exact_delta(w->R[1], w->R[2]), 1e-9);
        ASSERT_ABS(c->delta, cases[k][1], 1e-9);
        ASSERT_ABS(c->p_r[1] - Y0, -RR * GAM / sqrt(1 + GAM * GAM), 1e-6);
        ASSERT_ABS(c->p_r[0], 4.2, 1e-9);
        ASSERT_NEAR(c->angle, atan(GAM), 1e-7);
        double rho = R0 - GAM * (c->p_w[1] - w->R[1]);
        ASSERT_NEAR(c->A, 0.5 * cos(atan(GAM)) / rho, 1e-5);
        ASSERT_NEAR(c->B, 0.5 / RR, 2e-3);   /* data rounded to 1e-6 mm */
        bl_hertz h;
        bl_hertz_solve(ctx, c->A, c->B, bl_hertz_estar(par.E, par.nu, par.E, par.nu), 1.0, &h);
        ASSERT_NEAR(c->N, h.K * pow(c->delta, 1.5), 1e-10);
        ASSERT_TRUE(c->n[2] > 0.99);
    }
}

/* Winkler-beam static deflection and slope. */
static double wdefl(double x, double x0, double b, double w0, double *slope)
{
    double u = fabs(x - x0), e = exp(-b * u);
    *slope = 2 * b * w0 * e * sin(b * u) * (x >= x0 ? 1 : -1);
    return -w0 * e * (cos(b * u) + sin(b * u));
}

static void test_swept_deformed(bl_ctx *ctx, bl_rail *rail, bl_wheel *w)
{
    int n = rail->n;
    double q[6 * 64] = {0}, b = 1.2, w0 = 1e-3, x0 = 6.0;
    for (int i = 0; i < n; i++) {
        double sl, wz = wdefl(rail->x[i], x0, b, w0, &sl);
        q[6 * i + 2] = wz;
        q[6 * i + 4] = -sl;         /* ry = -duz/dx */
    }
    bl_rail_set_state(rail, q, NULL);
    bl_contact_params par;
    bl_contact_params_default(&par);
    bl_contact_state st;
    memset(&st, 0, sizeof st);
    int maxit = 0, fails = 0;
    double maxerr = 0;
    for (int k = 0; k <= 800; k++) {
        double xw = 2.0 + 0.01 * k, sl, wz = wdefl(xw, x0, b, w0, &sl);
        w->R[0] = xw, w->R[1] = Y0;
        double d0 = 1e-4;
        w->R[2] = wz + R0 - RR + (RR - d0) * sqrt(1 + GAM * GAM);
        bl_contact_result res;
        if (bl_contact_eval(ctx, rail, w, &par, &st, &res, NULL) || res.ncontact != 1) {
            fails++;
            continue;
        }
        if (k > 0 && res.c[0].iterations > maxit) maxit = res.c[0].iterations;
        /* the rail is curved (|w''| < 3e-3 /m): penetration as prescribed to 2 % */
        double err = fabs(res.c[0].delta - d0) / d0;
        if (err > maxerr) maxerr = err;
        ASSERT_TRUE(fabs(res.c[0].x - xw) < R0 * fabs(sl) + 1e-4);
    }
    printf("swept deformed rail: 801 positions, %d failures, max warm-start iterations %d, "
           "max penetration error %.2e\n", fails, maxit, maxerr);
    ASSERT_EQ_INT(fails, 0);
    ASSERT_TRUE(maxit <= 4);
    ASSERT_TRUE(maxerr < 0.02);
}

static double lcg(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return ((*s >> 8) / 16777216.0) * 2 - 1;
}

static void test_virtual_work(bl_ctx *ctx, bl_rail *rail, bl_wheel *w)
{
    int n = rail->n, nd = 6 * n;
    double q[6 * 64], qd[6 * 64], Q[6 * 64] = {0}, dq[6 * 64];
    unsigned seed = 12345;
    for (int i = 0; i < nd; i++) {
        q[i] = 1e-5 * lcg(&seed) * ((i % 6) < 3 ? 1 : 1e-2);
        qd[i] = 1e-2 * lcg(&seed) * ((i % 6) < 3 ? 1 : 1e-2);
    }
    bl_rail_set_state(rail, q, qd);
    bl_contact_params par;
    bl_contact_params_default(&par);
    par.creep_method = BL_CREEP_FASTSIM;
    w->R[0] = 5.13, w->R[1] = 0.7505;
    w->R[2] = R0 - RR + (RR - 1e-4) * sqrt(1 + GAM * GAM) - GAM * (Y0 - w->R[1]);
    w->Rd[0] = 20, w->Rd[1] = 0.02, w->Rd[2] = 0;
    w->w[0] = 0, w->w[1] = 20 / R0 * 1.001, w->w[2] = 0.01;
    bl_contact_result res;
    ASSERT_EQ_INT(bl_contact_eval(ctx, rail, w, &par, NULL, &res, Q), 0);
    ASSERT_EQ_INT(res.ncontact, 1);
    if (res.ncontact != 1) return;
    bl_contact_point *c = &res.c[0];
    ASSERT_TRUE(fabs(c->Fx) > 1 && fabs(c->Fy) > 1 && fabs(c->Mz) > 0);
    double Fr[3] = {-c->F[0], -c->F[1], -c->F[2]}, Mr[3] = {-c->M[0], -c->M[1], -c->M[2]};
    /* partition of unity: the vertical nodal forces sum to F_z */
    double sz = 0, sy = 0;
    for (int i = 0; i < n; i++) sz += Q[6 * i + 2], sy += Q[6 * i + 1];
    ASSERT_NEAR(sz, Fr[2], 1e-12);
    ASSERT_NEAR(sy, Fr[1], 1e-12);
    /* virtual work with random virtual displacements */
    for (int trial = 0; trial < 3; trial++) {
        for (int i = 0; i < nd; i++) dq[i] = 1e-3 * lcg(&seed) * ((i % 6) < 3 ? 1 : 1e-2);
        double p0[3], p1[3], dW1 = 0, qq[6 * 64];
        bl_rail_surface(rail, c->x, c->s_r, p0, NULL, NULL, NULL, NULL, NULL);
        bl_rail_shape sh;
        bl_rail_shape_at(rail, c->x, &sh);
        double th0[3] = {0}, th1[3] = {0};
        for (int k = 0; k < 12; k++)
            for (int a = 0; a < 3; a++) th0[a] += sh.w[3 + a][k] * q[6 * sh.e + k];
        for (int i = 0; i < nd; i++) qq[i] = q[i] + dq[i], dW1 += Q[i] * dq[i];
        bl_rail_set_state(rail, qq, qd);
        bl_rail_surface(rail, c->x, c->s_r, p1, NULL, NULL, NULL, NULL, NULL);
        for (int k = 0; k < 12; k++)
            for (int a = 0; a < 3; a++) th1[a] += sh.w[3 + a][k] * qq[6 * sh.e + k];
        bl_rail_set_state(rail, q, qd);
        double dW2 = 0;
        for (int a = 0; a < 3; a++) dW2 += Fr[a] * (p1[a] - p0[a]) + Mr[a] * (th1[a] - th0[a]);
        ASSERT_NEAR(dW1, dW2, 1e-10);
    }
    /* modal coordinates: Phi (nd x 3) of smooth sine shapes */
    double Qm[3] = {0}, de[3] = {0.3, -0.2, 0.5}, dW1 = 0, dW2 = 0;
    for (int m = 0; m < 3; m++)
        for (int i = 0; i < n; i++) {
            double x = rail->x[i], k = (m + 1) * M_PI / 12.0;
            double phi_z = sin(k * x) * 1e-3, phi_ry = -k * cos(k * x) * 1e-3;
            Qm[m] += Q[6 * i + 2] * phi_z + Q[6 * i + 4] * phi_ry;
            dq[6 * i + 2] = 0, dq[6 * i + 4] = 0;
        }
    for (int m = 0; m < 3; m++) dW1 += Qm[m] * de[m];
    for (int i = 0; i < nd; i++) dq[i] = 0;
    for (int m = 0; m < 3; m++)
        for (int i = 0; i < n; i++) {
            double x = rail->x[i], k = (m + 1) * M_PI / 12.0;
            dq[6 * i + 2] += de[m] * sin(k * x) * 1e-3;
            dq[6 * i + 4] += de[m] * (-k * cos(k * x) * 1e-3);
        }
    for (int i = 0; i < nd; i++) dW2 += Q[i] * dq[i];
    ASSERT_NEAR(dW1, dW2, 1e-12);
    /* the same through bl_rail_generalized_modal / bl_rail_set_modal */
    double Phi[6 * 64 * 3] = {0}, Qm2[3] = {0};
    for (int m = 0; m < 3; m++)
        for (int i = 0; i < n; i++) {
            double x = rail->x[i], k = (m + 1) * M_PI / 12.0;
            Phi[(6 * i + 2) * 3 + m] = sin(k * x) * 1e-3;
            Phi[(6 * i + 4) * 3 + m] = -k * cos(k * x) * 1e-3;
        }
    ASSERT_EQ_INT(bl_rail_generalized_modal(rail, c->x, c->s_r, Fr, Mr, Phi, 3, 3, Qm2), 0);
    for (int m = 0; m < 3; m++) ASSERT_NEAR(Qm2[m], Qm[m], 1e-12);
    double pm0[3], pm1[3];
    bl_rail_set_modal(rail, Phi, 3, 3, (double[3]){0, 0, 0}, NULL);
    bl_rail_surface(rail, c->x, c->s_r, pm0, NULL, NULL, NULL, NULL, NULL);
    bl_rail_set_modal(rail, Phi, 3, 3, de, NULL);
    bl_rail_surface(rail, c->x, c->s_r, pm1, NULL, NULL, NULL, NULL, NULL);
    bl_rail_shape shm;
    bl_rail_shape_at(rail, c->x, &shm);
    double thm[3] = {0};
    for (int k = 0; k < 12; k++)
        for (int a = 0; a < 3; a++) thm[a] += shm.w[3 + a][k] * rail->q[6 * shm.e + k];
    double dWm = 0;
    for (int a = 0; a < 3; a++) dWm += Fr[a] * (pm1[a] - pm0[a]) + Mr[a] * thm[a];
    ASSERT_NEAR(dWm, dW1, 1e-10);
    /* wheel generalized force: force = sum F, moment about the centre */
    ASSERT_NEAR(res.Fw[2], c->F[2], 1e-14);
    double lever[3] = {c->p_w[0] - w->R[0], c->p_w[1] - w->R[1], c->p_w[2] - w->R[2]};
    ASSERT_NEAR(res.Fw[3], lever[1] * c->F[2] - lever[2] * c->F[1] + c->M[0], 1e-12);
    memset(w->Rd, 0, sizeof w->Rd);
    memset(w->w, 0, sizeof w->w);
    memset(q, 0, sizeof q);
    bl_rail_set_state(rail, q, NULL);
}

static void test_loss_and_errors(bl_ctx *ctx, bl_rail *rail, bl_wheel *w)
{
    bl_contact_params par;
    bl_contact_params_default(&par);
    bl_contact_result res;
    w->R[0] = 5, w->R[1] = Y0, w->R[2] = R0 + 0.01;     /* lifted 1 cm */
    ASSERT_EQ_INT(bl_contact_eval(ctx, rail, w, &par, NULL, &res, NULL), 0);
    ASSERT_EQ_INT(res.ncontact, 0);
    ASSERT_TRUE(res.status != 0);
    w->R[0] = 50;
    ASSERT_TRUE(bl_contact_eval(ctx, rail, w, &par, NULL, &res, NULL) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "outside the rail");
    w->R[0] = 5, w->R[1] = NAN;
    ASSERT_TRUE(bl_contact_eval(ctx, rail, w, &par, NULL, &res, NULL) == BL_EINVAL);
    w->R[1] = Y0;
}

static void test_s1002(bl_ctx *ctx)
{
    char pw[1024], pr[1024];
    snprintf(pw, sizeof pw, "%s/data/profiles/MBench_S1002_v3.prw", BL_SOURCE_DIR);
    snprintf(pr, sizeof pr, "%s/data/profiles/MBench_UIC60_v3.prr", BL_SOURCE_DIR);
    bl_profile *w = NULL, *r = NULL;
    bl_profile_read(ctx, pw, NULL, &w);
    bl_profile_read(ctx, pr, NULL, &r);
    bl_geom_params gp;
    bl_geom_params_default(&gp);
    gp.wheel = w, gp.rail = r;
    bl_geometry *g = NULL;
    ASSERT_EQ_INT(bl_geometry_new(ctx, &gp, &g), 0);
    if (!g) return;
    const double ys[] = {0.002, 0.004, 0.0065};
    for (int k = 0; k < 3; k++) {
        bl_geom_row row;
        ASSERT_EQ_INT(bl_geometry_eval(g, ys[k], 0.0, &row), 0);
        double YR = row.right.Y - row.right.y_rail, YW = 0.5 * gp.flange_back - gp.fb_pos;
        double xs[3] = {0, 5, 10};
        bl_rail *rail = NULL;
        bl_rail_new(ctx, r, 1, YR, 0.0, 3, xs, &rail);
        bl_wheel wh;
        bl_wheel_init(ctx, &wh, w, 1, gp.r0);
        bl_rotation_rpy(row.roll, 0, 0, wh.A);
        wh.R[0] = 5.0;
        wh.R[1] = ys[k] + YW * cos(row.roll);
        wh.R[2] = row.z + YW * sin(row.roll);
        bl_contact_params par;
        bl_contact_params_default(&par);
        bl_contact_result res;
        bl_contact_point best;
        memset(&best, 0, sizeof best);
        double bestd = -1;
        par.max_sep = 0.05;
        ASSERT_EQ_INT(bl_contact_eval(ctx, rail, &wh, &par, NULL, &res, NULL), 0);
        /* inactive solutions are not returned: repeat with the wheel pressed 1 um */
        wh.R[2] -= 1e-6;
        ASSERT_EQ_INT(bl_contact_eval(ctx, rail, &wh, &par, NULL, &res, NULL), 0);
        for (int i = 0; i < res.ncontact; i++)
            if (res.c[i].delta > bestd) bestd = res.c[i].delta, best = res.c[i];
        if (bestd > 0) best.delta -= 1e-6 * best.n[2];
        ASSERT_TRUE(bestd > -1);
        if (bestd > -1) {
            ASSERT_ABS(best.delta, 0.0, 1e-6);
            ASSERT_ABS(best.p_r[1] - YR, row.right.y_rail, 2e-4);
            ASSERT_ABS(best.angle, row.right.angle, 2e-2);
            if (k == 2) ASSERT_TRUE(best.angle > 60 * M_PI / 180);
        }
        bl_rail_free(&rail);
    }
    /* two-point contact at the jump tread -> flange root between 4.5 and 5.0 mm */
    double lo = 0.0045, hi = 0.0050;
    bl_geom_row rl, rh;
    bl_geometry_eval(g, lo, 0.0, &rl);
    bl_geometry_eval(g, hi, 0.0, &rh);
    ASSERT_TRUE(rl.right.y_rail > -0.028 && rh.right.y_rail < -0.028);
    for (int it = 0; it < 40; it++) {
        double mid = 0.5 * (lo + hi);
        bl_geom_row rm;
        bl_geometry_eval(g, mid, 0.0, &rm);
        if (rm.right.y_rail > -0.028) lo = mid, rl = rm;
        else hi = mid, rh = rm;
    }
    double YR = rl.right.Y - rl.right.y_rail, YW = 0.5 * gp.flange_back - gp.fb_pos;
    double xs[3] = {0, 5, 10};
    bl_rail *rail = NULL;
    bl_rail_new(ctx, r, 1, YR, 0.0, 3, xs, &rail);
    bl_wheel wh;
    bl_wheel_init(ctx, &wh, w, 1, gp.r0);
    bl_rotation_rpy(rl.roll, 0, 0, wh.A);
    wh.R[0] = 5.0;
    wh.R[1] = lo + YW * cos(rl.roll);
    wh.R[2] = rl.z + YW * sin(rl.roll) - 5e-6;
    bl_contact_params par;
    bl_contact_params_default(&par);
    bl_contact_result res;
    ASSERT_EQ_INT(bl_contact_eval(ctx, rail, &wh, &par, NULL, &res, NULL), 0);
    ASSERT_EQ_INT(res.ncontact, 2);
    if (res.ncontact == 2) {
        double y0 = res.c[0].p_r[1] - YR, y1 = res.c[1].p_r[1] - YR;
        double ya = fmax(y0, y1), yb = fmin(y0, y1);
        ASSERT_ABS(ya, rl.right.y_rail, 3e-4);      /* tread side */
        ASSERT_ABS(yb, rh.right.y_rail, 3e-4);      /* flange root */
        ASSERT_TRUE(res.c[0].N > 0 && res.c[1].N > 0);
        printf("two-point contact at y = %.4f mm: rail y = %.2f and %.2f mm, N = %.0f, %.0f N\n",
               lo * 1e3, ya * 1e3, yb * 1e3, res.c[0].N, res.c[1].N);
    }
    bl_rail_free(&rail);
    bl_geometry_free(&g);
    bl_profile_free(&w);
    bl_profile_free(&r);
}

static void test_resample(bl_ctx *ctx, const bl_profile *rp)
{
    double xf[7] = {0, 1, 2, 3, 4, 5, 6}, xg[13];
    for (int i = 0; i < 13; i++) xg[i] = 0.1 + 0.48 * i;
    bl_rail *fe = NULL, *geo = NULL;
    bl_rail_new(ctx, rp, 1, Y0, 0, 7, xf, &fe);
    bl_rail_new(ctx, rp, 1, Y0, 0, 13, xg, &geo);
    if (!fe || !geo) return;
    double q[42] = {0};
    for (int i = 0; i < 7; i++) {           /* uz = c x^3 (cubic: exact), ry = -3 c x^2 */
        double x = xf[i], cc = 1e-5;
        q[6 * i + 2] = cc * x * x * x, q[6 * i + 4] = -3 * cc * x * x;
        q[6 * i + 1] = 2e-4 * x, q[6 * i + 5] = 2e-4;   /* uy linear */
    }
    bl_rail_set_state(fe, q, NULL);
    ASSERT_EQ_INT(bl_rail_resample(fe, geo), 0);
    for (int j = 0; j < 13; j++) {
        double x = xg[j];
        ASSERT_NEAR(geo->q[6 * j + 2], 1e-5 * x * x * x, 1e-12);
        ASSERT_NEAR(geo->q[6 * j + 4], -3e-5 * x * x, 1e-12);
        ASSERT_NEAR(geo->q[6 * j + 1], 2e-4 * x, 1e-12);
    }
    double Qg[78], Qf[42] = {0}, dq[42], W1 = 0, W2 = 0;
    unsigned seed = 7;
    for (int i = 0; i < 78; i++) Qg[i] = lcg(&seed);
    for (int i = 0; i < 42; i++) dq[i] = lcg(&seed);
    ASSERT_EQ_INT(bl_rail_forces_back(fe, geo, Qg, Qf), 0);
    bl_rail_set_state(fe, dq, NULL);
    bl_rail_resample(fe, geo);
    for (int i = 0; i < 78; i++) W1 += Qg[i] * geo->q[i];
    for (int i = 0; i < 42; i++) W2 += Qf[i] * dq[i];
    ASSERT_NEAR(W1, W2, 1e-12);
    geo->x[12] = 7.0;
    ASSERT_TRUE(bl_rail_resample(fe, geo) == BL_EINVAL);
    bl_rail_free(&fe);
    bl_rail_free(&geo);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_profile *rp = load(ctx, "circ_r300.prr"), *wp = NULL;
    double y3[3] = {-0.06, 0, 0.06}, z3[3] = {-0.06 * GAM, 0, 0.06 * GAM};
    bl_profile_from_points(ctx, 3, y3, z3, 0, BL_PROFILE_WHEEL, "cone", &wp);
    double xs[41];
    for (int i = 0; i < 41; i++) xs[i] = 0.3 * i;
    bl_rail *rail = NULL;
    bl_wheel w;
    if (rp && wp && bl_rail_new(ctx, rp, 1, Y0, 0.0, 41, xs, &rail) == 0 &&
        bl_wheel_init(ctx, &w, wp, 1, R0) == 0) {
        test_cone_cylinder(ctx, rail, &w);
        test_swept_deformed(ctx, rail, &w);
        test_virtual_work(ctx, rail, &w);
        test_loss_and_errors(ctx, rail, &w);
        test_s1002(ctx);
        test_resample(ctx, rp);
    } else {
        ASSERT_TRUE(0);
    }
    bl_rail_free(&rail);
    bl_profile_free(&rp);
    bl_profile_free(&wp);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
