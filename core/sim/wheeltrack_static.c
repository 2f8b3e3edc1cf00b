/*
 * wheeltrack_static.c -- the static start of the wheelset/track element and its time step
 * (wheeltrack.h).  Theory: docs/theory/wheeltrack.md.
 *
 * Static start.  Unknowns: the wheelset height z and roll phi (yaw and lateral position as
 * given), and the track's modal coordinates eta.  Equations: sum of the vertical wheel forces
 * = static_load, roll moment about the axle centre = 0, and the modal static equations
 * omega_k^2 eta_k = Q_k(eta, z, phi) (the fixed-frame FFR track: K_modal = diag(omega^2) for
 * mass-normalized modes).  Solved as a fixed point over eta (the contact forces hardly move
 * the contact points, so it converges in a few passes), and for given eta by a Hertz-law
 * update of the two penetrations: with N ~ K_H delta^1.5 (Hertz 1882; Johnson, Contact
 * Mechanics 1985, eq. 4.23) the penetration that carries W_k is delta (W_k / F_k)^(2/3); the
 * loads W_k split static_load so that the roll moment vanishes (lateral creep/normal-force
 * moments included); the penetration changes map to (dz, dphi) through the contact points'
 * vertical motion dz + y_k dphi.  A rolling wheelset is started in steady rolling: the
 * evaluation uses its forward velocity and the spin Omega for which the creep forces exert
 * no moment about the axle (one contact per wheel: xi = 0, Omega = V / r), so the steady
 * spin-creep forces (whose lateral component is inclined by the contact angle and so also
 * carries load) are part of the equilibrium.
 *
 * Time step.  The explicit coupling resolves the contact resonance: the wheel (half the
 * wheelset mass m_w) on the linearized Hertz spring k = dN/ddelta = 1.5 N / delta against the
 * rail.  The rail's dynamic mass at the contact is 1 / sum phi_n,k^2 over the modes below the
 * contact frequency (phi_n,k the modal displacement along the contact normal, mass-normalized
 * modes: a unit force excites mode k with phi_n,k), the modes above it act as a static
 * compliance sum phi_n,k^2 / omega_k^2 in series with the spring (the mode-acceleration
 * split, e.g. Craig & Kurdila, Fundamentals of Structural Dynamics 2006, sec. 14.5); the
 * frequency omega_c = sqrt(k_eff (1/m_w + 1/m_r)) is found by fixed-point iteration.
 */
#include <math.h>
#include <string.h>

#include "wheeltrack_internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Stability bounds of the explicit (ABM4 PECE) coupling, measured (docs/theory/
 * wheeltrack.md): omega_c h on the contact spring, the stiff-mode loop gain, and the creep
 * damping rate times h. */
#define BL_WT_STAB 0.3
#define BL_WT_GAIN 0.5
#define BL_WT_STAB_CREEP 0.5
/* Steps per contact period recommended for accuracy. */
#define BL_WT_STEPS_PER_PERIOD 40.0

static const double ZERO3[3] = {0, 0, 0};

/* Index of the contact carrying the largest N, or -1. */
static int dominant(const bl_contact_result *r)
{
    int b = -1;
    for (int i = 0; i < r->ncontact; i++)
        if (b < 0 || r->c[i].N > r->c[b].N) b = i;
    return b;
}

/* One static evaluation at height z, roll phi, forward velocity V (global, from the state)
 * and spin Om about the axle (cold contact searches). */
static int eval_static(bl_wheeltrack *wt, const double R0[3], double yaw, double z, double phi,
                       const double V[3], double Om, const double *q, double A[9])
{
    double R[3] = {R0[0], R0[1], z}, w[3];
    bl_rotation_rpy(phi, yaw, 0, A);
    for (int i = 0; i < 3; i++) w[i] = Om * A[3 * i + 1];
    for (int k = 0; k < 2; k++) memset(&wt->sd[k].st, 0, sizeof wt->sd[k].st);
    return bl_wt_eval(wt, 0, R, A, V, w, q, NULL);
}

/* Moment of the wheel forces about the axle [N m]. */
static double axle_moment(const bl_wheeltrack *wt, const double A[9])
{
    double M = 0;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 3; i++) M += wt->sd[k].res.res.Fw[3 + i] * A[3 * i + 1];
    return M;
}

/* Spin for steady rolling at the pose: the creep forces' moment about the axle vanishes.
 * Each contact's longitudinal creepage changes sign at Omega = V / r_c (r_c its rolling
 * radius), so the root lies in [V / r_max, V / r_min] over the active contacts (one radius:
 * Omega = V / r, xi = 0); bracketed Illinois iteration (the moment saturates at mu N, a secant
 * alone can run away). */
static int solve_spin(bl_wheeltrack *wt, const double R0[3], double yaw, double z, double phi,
                      const double V[3], const double *q, double *Om, double A[9])
{
    double tol = 1e-13 * wt->o.static_load * wt->o.r0, rmin = INFINITY, rmax = 0;
    double a[3] = {A[1], A[4], A[7]}, R[3] = {R0[0], R0[1], z}, xw[3], Aw[9];
    bl_wt_wheel_frame(A, Aw);
    for (int i = 0; i < 3; i++) xw[i] = Aw[3 * i];
    double Vf = bl_dot3(V, xw);
    for (int k = 0; k < 2; k++) {
        const bl_contact_result *r = &wt->sd[k].res.res;
        for (int i = 0; i < r->ncontact; i++) {
            double l[3], la;
            for (int j = 0; j < 3; j++) l[j] = r->c[i].p_w[j] - R[j];
            la = bl_dot3(l, a);
            for (int j = 0; j < 3; j++) l[j] -= la * a[j];
            double rc = sqrt(bl_dot3(l, l));
            rmin = fmin(rmin, rc), rmax = fmax(rmax, rc);
        }
    }
    if (!(rmax > 0) || Vf == 0) return BL_OK;
    double o0 = Vf / rmax * (1 - 1e-6 * (Vf > 0 ? 1 : -1)), o1 = Vf / rmin * (1 + 1e-6 * (Vf > 0 ? 1 : -1));
    int st = eval_static(wt, R0, yaw, z, phi, V, o0, q, A);
    if (st) return st;
    double f0 = axle_moment(wt, A);
    if (fabs(f0) <= tol) return *Om = o0, BL_OK;
    if ((st = eval_static(wt, R0, yaw, z, phi, V, o1, q, A))) return st;
    double f1 = axle_moment(wt, A);
    if (fabs(f1) <= tol || f0 * f1 > 0) {        /* root at a bound (or none: the better end) */
        if (f0 * f1 > 0 && fabs(f0) < fabs(f1)) {
            *Om = o0;
            return eval_static(wt, R0, yaw, z, phi, V, o0, q, A);
        }
        return *Om = o1, BL_OK;
    }
    int side = 0;
    double o = o1;
    for (int it = 0; it < 100; it++) {
        o = (o0 * f1 - o1 * f0) / (f1 - f0);
        if ((st = eval_static(wt, R0, yaw, z, phi, V, o, q, A))) return st;
        double f = axle_moment(wt, A);
        if (fabs(f) <= tol || fabs(o1 - o0) <= 1e-15 * fabs(o)) break;
        if (f * f1 < 0) {
            o0 = o1, f0 = f1;
            side = 0;
        } else if (++side > 1) {
            f0 *= 0.5;
        }
        o1 = o, f1 = f;
    }
    *Om = o;
    return BL_OK;
}

/* The pose solve works in the heights u_k = z + y_k phi of the two wheels (y_k = -+ the
 * wheel offset: a parametrization of (z, phi)); F_k(u_k) falls as wheel k rises. */
typedef struct pose {
    bl_wheeltrack *wt;
    const double *R0, *V, *q;
    double yaw, Om, y[2], u[2];
    double A[9];
    double Fz[2], Mx;         /* of the last evaluation */
    int nin;
} pose;

static int pose_eval(pose *P)
{
    double phi = (P->u[0] - P->u[1]) / (P->y[0] - P->y[1]), z = P->u[0] - P->y[0] * phi;
    int st = eval_static(P->wt, P->R0, P->yaw, z, phi, P->V, P->Om, P->q, P->A);
    if (st) return st;
    P->Mx = 0, P->nin = 0;
    for (int k = 0; k < 2; k++) {
        const bl_contact_result *r = &P->wt->sd[k].res.res;
        P->Fz[k] = r->Fw[2], P->Mx += r->Fw[3];
        P->nin += r->ncontact > 0;
    }
    return BL_OK;
}

/* Hertz-law step of wheel k's height towards the load Wk from its current contact (N ~
 * K_H delta^1.5: the penetration for Wk is delta (Wk / F)^(2/3)); 0.1 mm down when it does not
 * touch. */
static double hertz_step(const pose *P, int k, double Wk)
{
    const bl_contact_result *r = &P->wt->sd[k].res.res;
    int b = dominant(r);
    if (b < 0 || !(P->Fz[k] > 0)) return -1e-4;
    double d = r->c[b].delta, nz = fmax(0.2, r->c[b].n[2]);
    double st = -(d * pow(fmax(Wk, 1e-3 * P->wt->o.static_load) / P->Fz[k], 2.0 / 3.0) - d) / nz;
    return fmax(-5e-4, fmin(5e-4, st));
}

/* Height of wheel k where F_k = Wk (the other wheel held): Hertz-law steps until the root is
 * bracketed, then Illinois regula falsi (robust where a second contact appears and the slope
 * of F_k jumps). */
static int wheel_height(pose *P, int k, double Wk, double tol)
{
    double u0 = P->u[k], f0 = P->Fz[k] - Wk, u1 = u0, f1 = f0;
    if (fabs(f0) <= tol) return BL_OK;
    int st;
    for (int it = 0; it < 100; it++) {             /* bracket */
        double step = hertz_step(P, k, Wk);
        if (fabs(step) < 1e-13) step = f1 > 0 ? 1e-13 : -1e-13;
        u0 = u1, f0 = f1;
        u1 = u0 + step;
        P->u[k] = u1;
        if ((st = pose_eval(P))) return st;
        f1 = P->Fz[k] - Wk;
        if (fabs(f1) <= tol || f1 * f0 < 0) break;
    }
    if (fabs(f1) <= tol || f1 * f0 > 0) return BL_OK;
    int side = 0;
    for (int it = 0; it < 80; it++) {              /* Illinois */
        double u = (u0 * f1 - u1 * f0) / (f1 - f0);
        P->u[k] = u;
        if ((st = pose_eval(P))) return st;
        double f = P->Fz[k] - Wk;
        if (fabs(f) <= tol || fabs(u1 - u0) < 1e-15) return BL_OK;
        if (f * f1 < 0) {
            u0 = u1, f0 = f1;
            side = 0;
        } else if (++side > 1) {
            f0 *= 0.5;
        }
        u1 = u, f1 = f;
    }
    return BL_OK;
}

/* z, phi and the spin where both wheels carry static_load with no roll or axle moment.
 * Returns 0, or an error naming the wheel that finds no rail. */
static int solve_pose(bl_wheeltrack *wt, const double R0[3], double yaw, const double V[3],
                      const double *q, double *z, double *phi, double *Om, double A[9])
{
    double W = wt->o.static_load, lowered = 0;
    const double tol = 1e-12;
    pose P = {.wt = wt, .R0 = R0, .V = V, .q = q, .yaw = yaw, .Om = *Om};
    P.y[0] = -wt->o.wheel_offset, P.y[1] = wt->o.wheel_offset;
    for (int k = 0; k < 2; k++) P.u[k] = *z + P.y[k] * *phi;
    int st = pose_eval(&P);
    while (!st && P.nin == 0) {                    /* lower until a wheel touches */
        for (int k = 0; k < 2; k++) P.u[k] -= 2.5e-4;
        lowered += 2.5e-4;
        if (lowered > 0.04) {
            int k = wt->sd[0].res.res.status == 2 ? 0 : 1;
            return bl_ctx_error(wt->ctx, BL_EINVAL, "wheelset '%s': the %s wheel is off "
                                "the rails at x = %g m, y = %g m (no rail below it within "
                                "%g mm of the nominal height %g m; rails at y = %g and %g "
                                "m)", wt->name, bl_wt_side_name(k), R0[0], R0[1],
                                40.0, wt->sd[k].rail->Z0 + wt->o.r0,
                                wt->sd[0].rail->Y0, wt->sd[1].rail->Y0);
        }
        st = pose_eval(&P);
    }
    for (int it = 0; it < 100 && !st; it++) {
        if (V[0] * V[0] + V[1] * V[1] > 0) {
            double phi_now = (P.u[0] - P.u[1]) / (P.y[0] - P.y[1]);
            st = solve_spin(wt, R0, yaw, P.u[0] - P.y[0] * phi_now, phi_now, V, q, &P.Om, P.A);
            if (!st) st = pose_eval(&P);
            if (st) break;
        }
        /* 1e-12 of the load (the run's fixed point over the track deflection needs it); where
         * the contact search's round-off keeps it above that, 1e-9 after 30 passes */
        double tl = it < 30 ? tol : 1e-9;
        if (P.nin == 2 && fabs(P.Fz[0] + P.Fz[1] - W) <= tl * W &&
            fabs(P.Mx) <= 100 * tl * W * wt->o.wheel_offset) {
            *phi = (P.u[0] - P.u[1]) / (P.y[0] - P.y[1]), *z = P.u[0] - P.y[0] * *phi;
            *Om = P.Om;
            memcpy(A, P.A, sizeof P.A);
            return BL_OK;
        }
        /* loads that cancel the roll moment: y_R W_R + y_L W_L = -(Mx - sum y_k F_k), with
         * the contact points' levers */
        double yk[2];
        for (int k = 0; k < 2; k++) {
            const bl_contact_result *r = &wt->sd[k].res.res;
            int b = dominant(r);
            yk[k] = b >= 0 ? r->c[b].p_w[1] - R0[1] : P.y[k];
        }
        double Mlat = P.Mx - yk[0] * P.Fz[0] - yk[1] * P.Fz[1];
        double WR = fmax(0.02 * W, fmin(0.98 * W, (-Mlat - yk[1] * W) / (yk[0] - yk[1])));
        double Wk[2] = {WR, W - WR};
        for (int k = 0; k < 2 && !st; k++) st = wheel_height(&P, k, Wk[k], 0.1 * tol * W);
    }
    if (st) return st;
    return bl_ctx_error(wt->ctx, BL_EDIVERGE, "wheelset '%s': no static equilibrium on the "
                        "rails found at x = %g m (sum of vertical wheel forces %.9g N, "
                        "static_load %.9g N, roll moment %g N m)", wt->name, R0[0],
                        P.Fz[0] + P.Fz[1], W, P.Mx);
}

int bl_wheeltrack_statics(bl_wheeltrack *wt, bl_mbs *s, const double *q, double *Q)
{
    if (!s->ready)
        return bl_ctx_error(wt->ctx, BL_ESTATE, "wheelset '%s': static start before "
                            "bl_mbs_init", wt->name);
    bl_body *b = &s->bodies[wt->body];
    double *yq = s->y + b->iq, *yv = s->y + s->nq + b->iv;
    double A[9], Aw[9];
    bl_quat_to_mat(yq + 3, A);
    double yaw = atan2(-A[1], A[4]), R[3] = {yq[0], yq[1], yq[2]};
    double z = wt->have_static ? wt->z_eq
                               : 0.5 * (wt->sd[0].rail->Z0 + wt->sd[1].rail->Z0) + wt->o.r0 + 5e-3;
    double phi = wt->have_static ? wt->roll_eq : 0;
    /* forward velocity as given; spin started at rolling on r0, then solved */
    double V[3] = {yv[0], yv[1], 0};
    bl_rotation_rpy(phi, yaw, 0, A);
    bl_wt_wheel_frame(A, Aw);
    double Om = wt->have_static ? wt->spin_eq : (V[0] * Aw[0] + V[1] * Aw[3]) / wt->o.r0;
    wt->in_statics = 1;      /* intermediate poses may press far in: no force sanity check */
    int st = solve_pose(wt, R, yaw, V, q, &z, &phi, &Om, A);
    wt->in_statics = 0;
    if (st) return st;
    /* the state: pose, no vertical/roll rates, spin of steady rolling */
    yq[2] = z;
    bl_quat_from_mat(A, yq + 3);
    yv[2] = 0;
    yv[3] = 0, yv[4] = Om, yv[5] = 0;
    wt->spin_eq = Om;
    wt->z_eq = z, wt->roll_eq = phi, wt->ys = R[1], wt->have_static = 1;
    for (int k = 0; k < 2; k++) wt->zs[k] = z + A[7] * (k == BL_WT_RIGHT ? -1 : 1) * wt->o.wheel_offset;
    if (!Q || !wt->m) return BL_OK;
    for (int k = 0; k < 2; k++) {
        const bl_contact_result *r = &wt->sd[k].res.res;
        for (int i = 0; i < r->ncontact; i++) {
            const bl_contact_point *c = &r->c[i];
            double Fr[3] = {-c->F[0], -c->F[1], -c->F[2]}, Mr[3] = {-c->M[0], -c->M[1], -c->M[2]};
            if (bl_wt_rail_modal(wt, &wt->sd[k], c->x, c->s_r, Fr, Mr, Q))
                return bl_ctx_error(wt->ctx, BL_EINVAL, "wheelset '%s': contact outside the "
                                    "rail", wt->name);
        }
    }
    return BL_OK;
}

int bl_wheeltrack_equilibrium(bl_wheeltrack **wts, int n, bl_mbs *s, const double *Qextra)
{
    if (n < 1) return BL_OK;
    bl_ctx *ctx = wts[0]->ctx;
    int track = wts[0]->track, m = wts[0]->m, st = BL_OK;
    for (int i = 1; i < n; i++)
        if (wts[i]->track != track)
            return bl_ctx_error(ctx, BL_EINVAL, "wheelsets '%s' and '%s' are on different "
                                "track bodies", wts[0]->name, wts[i]->name);
    if (!s->ready && (st = bl_mbs_init(s))) return st;
    if (track <= 0 || m == 0) {
        for (int i = 0; i < n && !st; i++) st = bl_wheeltrack_statics(wts[i], s, NULL, NULL);
    } else {
        const double *w2 = s->bodies[track].ffr->omega2;
        for (int k = 0; k < m; k++)
            if (!(w2[k] > 0))
                return bl_ctx_error(ctx, BL_EINVAL, "track mode %d has omega = 0: the track "
                                    "has a free rigid-body motion, no static start", k + 1);
        double *q = bl_calloc(ctx, 2 * (size_t)m, sizeof(double)), *Q = q + m;
        if (!q) return BL_ENOMEM;
        int conv = 0, it;
        for (it = 0; it < 100 && !st && !conv; it++) {
            for (int k = 0; k < m; k++) Q[k] = Qextra ? Qextra[k] : 0;
            for (int i = 0; i < n && !st; i++) st = bl_wheeltrack_statics(wts[i], s, q, Q);
            double dmax = 0, qmax = 0;
            for (int k = 0; k < m && !st; k++) {
                double qn = Q[k] / w2[k];
                dmax = fmax(dmax, fabs(qn - q[k]));
                qmax = fmax(qmax, fabs(qn));
                q[k] = qn;
            }
            conv = dmax <= 1e-9 * qmax;
        }
        if (!st && !conv)
            st = bl_ctx_error(ctx, BL_EDIVERGE, "static start of the wheelsets on the track: "
                              "no convergence in %d passes", it);
        if (!st) {
            double *qd, *qs = bl_mbs_modal_q(s, track, &qd);
            memcpy(qs, q, (size_t)m * sizeof(double));
            memset(qd, 0, (size_t)m * sizeof(double));
            bl_ctx_stat_set(ctx, "wheeltrack.static_passes", it);
        }
        bl_free(ctx, q);
    }
    if (st) return st;
    bl_mbs_state_changed(s);
    for (int i = 0; i < n && !st; i++) st = bl_wheeltrack_update(wts[i], s);
    return st;
}

/* Loop gain of the stiff modes at step h: modes with omega_k h > 1 respond within a step
 * quasi-statically, closing an explicit algebraic loop contact force -> rail displacement ->
 * penetration of gain k_c sum phi_n,k^2 / omega_k^2 (it diverges when the gain exceeds ~1). */
static double stiff_gain(const double *g, const double *w2, int m, double kc, double h)
{
    double c = 0;
    for (int j = 0; j < m; j++)
        if (w2[j] * h * h > 1) c += g[j] * g[j] / w2[j];
    return kc * c;
}

/* Contact frequency *om and largest stable step *h (at most hcap) for the modal
 * participations g of one rail point: the highest fixed point of
 * omega = sqrt(k_eff(omega) (1/m_w + 1/m_r(omega))), iterated from above (all modes as mass;
 * the map is monotone, so the iteration decreases to it), then the stiff-mode loop gain. */
static void point_dt(const double *g, const double *w2, int m, double kc, double mw,
                     double hcap, double *om, double *h)
{
    double o = 0;
    for (int j = 0; j < m; j++) o += g[j] * g[j];
    o = sqrt(kc * (1.0 / mw + o));
    for (int it = 0; it < 200; it++) {
        double inv_mr = 0, cqs = 0;
        for (int j = 0; j < m; j++) {
            double g2 = g[j] * g[j];
            if (w2[j] < o * o) inv_mr += g2;
            else cqs += g2 / w2[j];
        }
        double on = sqrt(1.0 / (1.0 / kc + cqs) * (1.0 / mw + inv_mr));
        if (!(on < o * (1 - 1e-12))) break;
        o = on;
    }
    *om = o;
    double hh = fmin(hcap, BL_WT_STAB / o);
    while (stiff_gain(g, w2, m, kc, hh) > BL_WT_GAIN && hh > 1e-9) hh /= 1.1;
    *h = hh;
}

/* Time-step figures of wheel k from its last evaluation: the contact frequency *om (0 if not
 * in contact) and the largest stable step *hmax -- at the contact point and, with the same
 * contact (load, profile point, normal), at every node and element middle of the flexible
 * rail, which the wheel will pass (a start on the rigid rail end must not set the step). */
static void wheel_dt(bl_wheeltrack *wt, bl_mbs *s, int k, double *om, double *hmax)
{
    wt_side *sd = &wt->sd[k];
    *om = 0, *hmax = INFINITY;
    int b = dominant(&sd->res.res);
    if (b < 0) return;
    const bl_contact_point *c = &sd->res.res.c[b];
    if (!(c->delta > 0) || !(c->N > 0)) return;
    double kc = 1.5 * c->N / c->delta, mw = 0.5 * wt->mass;
    /* creep damping: d F / d v = f11 / V (Kalker's linear theory), faded below v_creep */
    double V = fabs(bl_dot3(sd->wheel.Rd, c->t1)), rate = 0;
    bl_kalker kk;
    if (V > 0 && bl_kalker_coeffs(NULL, c->hertz.a / c->hertz.b, wt->o.contact.nu, &kk) == 0) {
        double G = wt->o.contact.E / (2 * (1 + wt->o.contact.nu));
        rate = G * c->hertz.a * c->hertz.b * kk.C11 / (fmax(V, wt->o.v_creep) * mw);
    }
    double hcap = rate > 0 ? BL_WT_STAB_CREEP / rate : INFINITY;
    *om = sqrt(kc / mw);                  /* the rigid rail */
    *hmax = fmin(hcap, BL_WT_STAB / *om);
    if (!wt->m || !sd->phi) return;
    const double *w2 = s->bodies[wt->track].ffr->omega2;
    const bl_rail *r = sd->rail;
    double *g = wt->Qm;
    for (int j = -1; j < 2 * sd->nfe - 1; j++) {
        int i = sd->off + j / 2;
        double x = j < 0 ? c->x : (j % 2 ? 0.5 * (r->x[i] + r->x[i + 1]) : r->x[i]);
        memset(g, 0, (size_t)wt->m * sizeof(double));
        if (bl_wt_rail_modal(wt, sd, x, c->s_r, c->n, ZERO3, g)) continue;
        double o, h;
        point_dt(g, w2, wt->m, kc, mw, hcap, &o, &h);
        *om = fmax(*om, o), *hmax = fmin(*hmax, h);
    }
}

int bl_wheeltrack_dt(bl_wheeltrack *wt, bl_mbs *s, double *dt_rec, double *dt_max,
                     double *omega_c)
{
    double om = 0, hm = INFINITY;
    for (int k = 0; k < 2; k++) {
        double o, h;
        wheel_dt(wt, s, k, &o, &h);
        om = fmax(om, o), hm = fmin(hm, h);
    }
    if (!(om > 0))
        return bl_ctx_error(wt->ctx, BL_ESTATE, "wheelset '%s': no wheel in contact: the time "
                            "step cannot be derived (do the static start first)", wt->name);
    /* 0.7 dt_max: dt_max keeps a margin of its own (gain 0.5 against divergence near 1,
     * omega h 0.3 against growth from 0.4); at 0.7 the verification track's contact forces
     * differ from a run at 0.5 dt_max by 0.15 % of their range (docs/theory/wheeltrack.md) */
    if (dt_rec) *dt_rec = fmin(2 * M_PI / om / BL_WT_STEPS_PER_PERIOD, 0.7 * hm);
    if (dt_max) *dt_max = hm;
    if (omega_c) *omega_c = om;
    return BL_OK;
}

int bl_wheeltrack_check_dt(bl_wheeltrack *wt, bl_mbs *s, double dt)
{
    double rec, mx, om;
    int st = bl_wheeltrack_dt(wt, s, &rec, &mx, &om);
    if (st) return st;
    if (dt > mx)
        return bl_ctx_error(wt->ctx, BL_EINVAL, "dt = %g s is above the stability limit %.3g s "
                            "of the wheel/rail contact of wheelset '%s' (contact frequency "
                            "%.0f Hz): use dt <= %.3g s (recommended)", dt, mx, wt->name,
                            om / (2 * M_PI), rec);
    if (dt > rec)
        return bl_ctx_error(wt->ctx, 1, "warning: dt = %g s is larger than the %.3g s "
                            "recommended for the wheel/rail contact of wheelset '%s' (contact "
                            "frequency %.0f Hz, %g steps per period): contact forces will be "
                            "inaccurate", dt, rec, wt->name, om / (2 * M_PI),
                            BL_WT_STEPS_PER_PERIOD);
    return BL_OK;
}
