/*
 * ecfa.c -- the elastic contact formulation with algebraic equations (ECFA): contact
 * search between a wheel (surface of revolution, 6-DOF pose) and a deforming rail, with
 * normal force, creepages, creep forces and generalized forces (contact_ecfa.h).
 *
 * ECFA (seed eq. 2.4.1; Shabana, Zaazaa & Sugiyama, "Railroad vehicle dynamics: a
 * computational approach", CRC 2008, sec. 5.4): with surface parameters
 * p = (x, s_r) on the rail and (theta, s_w) on the wheel, solve
 *     t_x^r . r^wr = 0,   t_s^r . r^wr = 0,   t_theta^w . n^r = 0,   t_s^w . n^r = 0,
 * r^wr = r^w - r^r, by Newton's method (analytic Jacobian of the equivalent equations
 * with unnormalised tangents), warm-started from the previous solution.  The
 * penetration is delta = -r^wr . n^r (n^r out of the rail; the seed's sign is the
 * opposite), so separations and penetrations are both solutions.
 *
 * Normal force (seed sec. 2.4): N = K_H delta^1.5 + C delta_dot delta for delta > 0,
 * compressive only, K_H from the Hertz solution (hertz.c) with the relative curvatures
 * A (rolling direction) and B (lateral), each the sum of the normal curvatures of the
 * rail and the wheel along the surface parameter directions (principal directions
 * assumed aligned with the rolling and lateral directions, as in Shabana et al. 2008).
 * Creepages (Kalker 1990): xi = (v_w - v_r).t1 / V, eta = (v_w - v_r).t2 / V,
 * phi = (w_w - w_r).n / V with the material-point velocities of both bodies at the
 * contact (the rail's from its nodal velocities, i.e. including its elastic velocity)
 * and V the wheel centre's speed along t1 (at least 0.01 m/s).
 */
#include <math.h>
#include <string.h>

#include "contact_ecfa.h"
#include "vec3.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void normalize(double a[3])
{
    double n = sqrt(bl_dot3(a, a));
    if (n > 0) a[0] /= n, a[1] /= n, a[2] /= n;
}

/* y = A x (row-major 3x3) */
static void matvec(const double A[9], const double x[3], double y[3])
{
    for (int i = 0; i < 3; i++) y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

void bl_rotation_rpy(double roll, double yaw, double pitch, double A[9])
{
    double cr = cos(roll), sr = sin(roll), cy = cos(yaw), sy = sin(yaw);
    double cp = cos(pitch), sp = sin(pitch);
    double Rz[9] = {cy, -sy, 0, sy, cy, 0, 0, 0, 1};
    double Rx[9] = {1, 0, 0, 0, cr, -sr, 0, sr, cr};
    double Ry[9] = {cp, 0, sp, 0, 1, 0, -sp, 0, cp};
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[3 * i + j] = 0;
            for (int k = 0; k < 3; k++) T[3 * i + j] += Rz[3 * i + k] * Rx[3 * k + j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            A[3 * i + j] = 0;
            for (int k = 0; k < 3; k++) A[3 * i + j] += T[3 * i + k] * Ry[3 * k + j];
        }
}

int bl_wheel_init(bl_ctx *ctx, bl_wheel *w, const bl_profile *profile, int side, double r0)
{
    memset(w, 0, sizeof *w);
    if (!profile || (side != 1 && side != -1) || !(r0 > 0))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel: need a profile, side +-1 and r0 > 0");
    w->profile = profile;
    w->side = side;
    w->r0 = r0;
    w->R[2] = r0;
    w->A[0] = w->A[4] = w->A[8] = 1;
    if (bl_profile_s_at_y(profile, 0.0, 0, &w->s_tread))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel: profile '%s' has no point at the taping "
                            "line y = 0", profile->name);
    /* flange slot: the steepest point of the lower envelope on the gauge side */
    double best = 0, y0, y1;
    bl_profile_yrange(profile, &y0, &y1);
    w->s_flange = w->s_tread;
    for (double y = -0.002; y > y0 + 0.005; y -= 2e-4) {
        double z, d, s;
        if (bl_profile_z_at_y(profile, y, 0, &z, &d, NULL)) continue;
        if (d > 0 && atan(d) > best && atan(d) < 1.35) {
            if (bl_profile_s_at_y(profile, y, 0, &s) == 0) best = atan(d), w->s_flange = s;
        }
    }
    int low = 0;
    for (int i = 1; i < profile->n; i++)
        if (profile->z[i] < profile->z[low]) low = i;
    double dy;
    bl_spline_eval(&profile->sy, profile->s[low], &dy, NULL);
    w->orient = dy > 0 ? 1 : -1;
    return BL_OK;
}

/* Wheel surface point and derivatives in global coordinates at (th, s). */
static void wheel_surface(const bl_wheel *w, double th, double s, double p[3], double pt[3],
                          double ps[3], double ptt[3], double pss[3], double pts[3])
{
    double yp, zp, dy, dz, d2y, d2z;
    bl_profile_eval(w->profile, s, &yp, &zp, &dy, &dz, &d2y, &d2z);
    double rho = w->r0 - zp, r1 = -dz, r2 = -d2z, c = cos(th), sn = sin(th);
    double b[3] = {rho * sn, w->side * (w->offset + yp), -rho * c};
    double bt[3] = {rho * c, 0, rho * sn}, bs[3] = {r1 * sn, w->side * dy, -r1 * c};
    double btt[3] = {-rho * sn, 0, rho * c}, bss[3] = {r2 * sn, w->side * d2y, -r2 * c};
    double bts[3] = {r1 * c, 0, r1 * sn};
    if (p) {
        matvec(w->A, b, p);
        for (int i = 0; i < 3; i++) p[i] += w->R[i];
    }
    if (pt) matvec(w->A, bt, pt);
    if (ps) matvec(w->A, bs, ps);
    if (ptt) matvec(w->A, btt, ptt);
    if (pss) matvec(w->A, bss, pss);
    if (pts) matvec(w->A, bts, pts);
}

/* Rail outward unit normal from the tangents. */
static void rail_normal(const bl_rail *r, const double rx[3], const double rs[3], double n[3])
{
    bl_cross3(rx, rs, n);
    normalize(n);
    double sg = r->side * r->orient;
    for (int i = 0; i < 3; i++) n[i] *= sg;
}

/* ECFA residual E and its analytic Jacobian J (may be NULL) in the equivalent form with
 * unnormalised tangents and normal m = r_x x r_s:
 *   E = (r_x . d, r_s . d, w_th . m, w_s . m),  d = r^w - r^r.
 * Returns 0 when both surfaces are defined at p. */
static int residual(const bl_rail *r, const bl_wheel *w, const double p[4], double E[4],
                    double J[4][4])
{
    double pr[3], rx[3], rs[3], rxx[3], rxs[3], rss[3];
    double pw[3], wt[3], ws[3], wtt[3], wss[3], wts[3], m[3], d[3];
    if (p[1] < bl_profile_smin(r->profile) || p[1] > bl_profile_smax(r->profile)) return 1;
    if (p[3] < bl_profile_smin(w->profile) || p[3] > bl_profile_smax(w->profile)) return 1;
    if (!(fabs(p[2]) < 1.0)) return 1;
    if (bl_rail_surface(r, p[0], p[1], pr, rx, rs, rxx, rxs, rss)) return 1;
    wheel_surface(w, p[2], p[3], pw, wt, ws, wtt, wss, wts);
    bl_cross3(rx, rs, m);
    for (int i = 0; i < 3; i++) d[i] = pw[i] - pr[i];
    E[0] = bl_dot3(rx, d);
    E[1] = bl_dot3(rs, d);
    E[2] = bl_dot3(wt, m);
    E[3] = bl_dot3(ws, m);
    if (!J) return 0;
    double mx[3], ms[3], a[3], b[3];          /* dm/dx, dm/ds_r */
    bl_cross3(rxx, rs, a), bl_cross3(rx, rxs, b);
    for (int i = 0; i < 3; i++) mx[i] = a[i] + b[i];
    bl_cross3(rxs, rs, a), bl_cross3(rx, rss, b);
    for (int i = 0; i < 3; i++) ms[i] = a[i] + b[i];
    J[0][0] = bl_dot3(rxx, d) - bl_dot3(rx, rx), J[0][1] = bl_dot3(rxs, d) - bl_dot3(rx, rs);
    J[0][2] = bl_dot3(rx, wt), J[0][3] = bl_dot3(rx, ws);
    J[1][0] = bl_dot3(rxs, d) - bl_dot3(rs, rx), J[1][1] = bl_dot3(rss, d) - bl_dot3(rs, rs);
    J[1][2] = bl_dot3(rs, wt), J[1][3] = bl_dot3(rs, ws);
    J[2][0] = bl_dot3(wt, mx), J[2][1] = bl_dot3(wt, ms), J[2][2] = bl_dot3(wtt, m), J[2][3] = bl_dot3(wts, m);
    J[3][0] = bl_dot3(ws, mx), J[3][1] = bl_dot3(ws, ms), J[3][2] = bl_dot3(wts, m), J[3][3] = bl_dot3(wss, m);
    return 0;
}

/* Solve the 4x4 system J dx = -E by Gaussian elimination with partial pivoting. */
static int solve4(double J[4][4], double E[4], double dx[4])
{
    double M[4][5];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) M[i][j] = J[i][j];
        M[i][4] = -E[i];
    }
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int i = c + 1; i < 4; i++)
            if (fabs(M[i][c]) > fabs(M[piv][c])) piv = i;
        if (fabs(M[piv][c]) < 1e-300) return 1;
        for (int j = 0; j < 5; j++) {
            double t = M[c][j];
            M[c][j] = M[piv][j];
            M[piv][j] = t;
        }
        for (int i = c + 1; i < 4; i++) {
            double f = M[i][c] / M[c][c];
            for (int j = c; j < 5; j++) M[i][j] -= f * M[c][j];
        }
    }
    for (int i = 3; i >= 0; i--) {
        double s = M[i][4];
        for (int j = i + 1; j < 4; j++) s -= M[i][j] * dx[j];
        dx[i] = s / M[i][i];
    }
    return 0;
}

/* Geometry at a converged p: points, frame, penetration, curvatures. */
static void fill_geometry(const bl_rail *r, const bl_wheel *w, const double p[4],
                          bl_contact_point *cp)
{
    double rx[3], rs[3], rxx[3], rss[3], wt[3], ws[3], wtt[3], wss[3], d[3];
    bl_rail_surface(r, p[0], p[1], cp->p_r, rx, rs, rxx, NULL, rss);
    wheel_surface(w, p[2], p[3], cp->p_w, wt, ws, wtt, wss, NULL);
    rail_normal(r, rx, rs, cp->n);
    for (int i = 0; i < 3; i++) d[i] = cp->p_w[i] - cp->p_r[i];
    cp->delta = -bl_dot3(d, cp->n);
    double c = bl_dot3(rx, cp->n);
    for (int i = 0; i < 3; i++) cp->t1[i] = rx[i] - c * cp->n[i];
    normalize(cp->t1);
    bl_cross3(cp->n, cp->t1, cp->t2);
    cp->angle = atan2(-r->side * cp->n[1], cp->n[2]);
    /* normal curvatures, positive when convex towards the other body */
    double krx = -bl_dot3(rxx, cp->n) / bl_dot3(rx, rx), krs = -bl_dot3(rss, cp->n) / bl_dot3(rs, rs);
    double kwt = bl_dot3(wtt, cp->n) / bl_dot3(wt, wt), kws = bl_dot3(wss, cp->n) / bl_dot3(ws, ws);
    cp->A = 0.5 * (krx + kwt);
    cp->B = 0.5 * (krs + kws);
    cp->x = p[0], cp->s_r = p[1], cp->th = p[2], cp->s_w = p[3];
}

int bl_ecfa_solve(const bl_rail *r, const bl_wheel *w, const bl_contact_params *par,
                  double p[4], bl_contact_point *cp)
{
    double E[4], J[4][4];
    memset(cp, 0, sizeof *cp);
    for (int it = 0; it < par->max_iter; it++) {
        double dx[4];
        if (residual(r, w, p, E, J)) return BL_EINVAL;
        if (solve4(J, E, dx)) return BL_EINVAL;
        double step = 0;
        for (int j = 0; j < 4; j++) {      /* limit the step: 5 mm, 0.05 rad */
            double lim = j == 2 ? 0.05 : 0.005;
            if (fabs(dx[j]) > lim) dx[j] = dx[j] > 0 ? lim : -lim;
            p[j] += dx[j];
            step = fmax(step, fabs(j == 2 ? dx[j] * w->r0 : dx[j]));
        }
        cp->iterations = it + 1;
        if (step < par->tol) {
            if (residual(r, w, p, E, NULL)) return BL_EINVAL;
            fill_geometry(r, w, p, cp);
            return BL_OK;
        }
    }
    if (residual(r, w, p, E, NULL)) return BL_EINVAL;
    fill_geometry(r, w, p, cp);
    return BL_WNOCONV;
}

void bl_contact_params_default(bl_contact_params *p)
{
    p->E = 2.1e11;
    p->nu = 0.28;
    p->damping = 0.0;
    p->mu = 0.3;
    p->creep_method = BL_CREEP_SHE;
    p->nx = p->ny = 20;
    p->max_sep = 1e-3;
    p->tol = 1e-10;
    p->max_iter = 20;
}

/* Cold start: sample the wheel profile in the plane of the lowest wheel points and take
 * the smallest vertical gap to the rail (slot 0) and the best separate local minimum at
 * least 5 mm away on the rail (slot 1, e.g. the flange). */
static void cold_starts(const bl_rail *r, const bl_wheel *w, double p[2][4], int ok[2])
{
    enum { NS = 240 };
    double th = atan2(-w->A[6], w->A[8]), s0 = bl_profile_smin(w->profile);
    double s1 = bl_profile_smax(w->profile), gap[NS], sr[NS];
    int valid[NS];
    for (int i = 0; i < NS; i++) {
        double sw = s0 + (s1 - s0) * (i + 0.5) / NS, pw[3], zr;
        wheel_surface(w, th, sw, pw, NULL, NULL, NULL, NULL, NULL);
        double yr = r->side * (pw[1] - r->Y0), t = (yr - r->gy0) / r->gdy;
        int j = (int)floor(t);
        valid[i] = j >= 0 && j + 1 < r->ng && isfinite(r->gz[j]) && isfinite(r->gz[j + 1]);
        if (valid[i]) {
            t -= j;
            zr = (1 - t) * r->gz[j] + t * r->gz[j + 1];
            sr[i] = (1 - t) * r->gs[j] + t * r->gs[j + 1];
        }
        gap[i] = valid[i] ? pw[2] - (r->Z0 + zr) : INFINITY;
    }
    int b0 = -1, b1 = -1;
    for (int i = 0; i < NS; i++)
        if (valid[i] && (b0 < 0 || gap[i] < gap[b0])) b0 = i;
    for (int i = 1; i + 1 < NS; i++) {
        if (!valid[i] || b0 < 0 || fabs(sr[i] - sr[b0]) < 5e-3) continue;
        if (gap[i] <= gap[i - 1] && gap[i] <= gap[i + 1] && (b1 < 0 || gap[i] < gap[b1])) b1 = i;
    }
    int b[2] = {b0, b1};
    for (int k = 0; k < 2; k++) {
        ok[k] = b[k] >= 0;
        if (!ok[k]) continue;
        p[k][0] = w->R[0], p[k][1] = sr[b[k]], p[k][2] = th;
        p[k][3] = s0 + (s1 - s0) * (b[k] + 0.5) / NS;
    }
}

/* Normal force, creepages and creep forces of an active contact. */
static int forces(bl_ctx *ctx, const bl_rail *r, const bl_wheel *w,
                  const bl_contact_params *par, bl_contact_point *c)
{
    double vr[3], wr[3], vw[3], rel[3], dw[3], lever[3], tmp[3];
    if (bl_rail_velocity(r, c->x, c->s_r, vr, wr)) return BL_EINVAL;
    for (int i = 0; i < 3; i++) lever[i] = c->p_w[i] - w->R[i];
    bl_cross3(w->w, lever, tmp);
    for (int i = 0; i < 3; i++) vw[i] = w->Rd[i] + tmp[i], rel[i] = vw[i] - vr[i],
                                dw[i] = w->w[i] - wr[i];
    c->delta_dot = -bl_dot3(rel, c->n);
    double Es = bl_hertz_estar(par->E, par->nu, par->E, par->nu);
    c->conformal = c->A < BL_HERTZ_MIN_CURV || c->B < BL_HERTZ_MIN_CURV;
    double A = fmax(c->A, BL_HERTZ_MIN_CURV), B = fmax(c->B, BL_HERTZ_MIN_CURV);
    bl_hertz h1;
    int st = bl_hertz_solve(ctx, A, B, Es, 1.0, &h1);
    if (st) return st;
    double N = h1.K * pow(c->delta, 1.5) + par->damping * c->delta_dot * c->delta;
    c->N = N > 0 ? N : 0;
    double s3 = cbrt(c->N);
    c->hertz = h1;
    c->hertz.a = h1.a * s3, c->hertz.b = h1.b * s3;
    c->hertz.delta = c->delta;
    c->hertz.p0 = c->N > 0 ? 1.5 * c->N / (M_PI * c->hertz.a * c->hertz.b) : 0;
    double V = fmax(fabs(bl_dot3(w->Rd, c->t1)), 0.01);
    c->xi = bl_dot3(rel, c->t1) / V;
    c->eta = bl_dot3(rel, c->t2) / V;
    c->phi = bl_dot3(dw, c->n) / V;
    c->Fx = c->Fy = c->Mz = 0;
    if (c->N > 0) {
        bl_creep_input in;
        bl_creep_defaults(&in);
        in.a = c->hertz.a, in.b = c->hertz.b, in.N = c->N, in.mu = par->mu;
        in.G = par->E / (2 * (1 + par->nu)), in.nu = par->nu;
        in.xi = c->xi, in.eta = c->eta, in.phi = c->phi, in.nx = par->nx, in.ny = par->ny;
        bl_creep_output o;
        st = bl_creep_forces(ctx, par->creep_method, &in, &o);
        if (st) return st;
        c->Fx = o.Fx, c->Fy = o.Fy, c->Mz = o.Mz;
    }
    for (int i = 0; i < 3; i++) {
        c->F[i] = c->N * c->n[i] + c->Fx * c->t1[i] + c->Fy * c->t2[i];
        c->M[i] = c->Mz * c->n[i];
    }
    return BL_OK;
}

/* Search both slots; keep converged, distinct solutions. */
static void search(const bl_rail *r, const bl_wheel *w, const bl_contact_params *par,
                   bl_contact_state *st, bl_contact_point c[BL_MAX_CONTACTS], int ok[])
{
    double cold[2][4];
    int cok[2] = {0, 0}, have_cold = 0;
    for (int k = 0; k < BL_MAX_CONTACTS; k++) {
        double p[4];
        ok[k] = 0;
        int rc = BL_EINVAL;
        if (st && st->init[k]) {
            memcpy(p, st->p[k], sizeof p);
            rc = bl_ecfa_solve(r, w, par, p, &c[k]);
        }
        if (rc != BL_OK && st && st->wait[k] > 0) {     /* nothing near: search later */
            st->wait[k]--;
            st->init[k] = 0;
            continue;
        }
        if (rc != BL_OK) {                               /* cold (re)start */
            if (!have_cold) cold_starts(r, w, cold, cok), have_cold = 1;
            if (!cok[k]) {
                if (st) st->init[k] = 0, st->wait[k] = 16;
                continue;
            }
            memcpy(p, cold[k], sizeof p);
            rc = bl_ecfa_solve(r, w, par, p, &c[k]);
        }
        if (rc != BL_OK || c[k].delta < -par->max_sep || fabs(c[k].th) > 0.5) {
            if (st) st->init[k] = 0, st->wait[k] = 16;
            continue;
        }
        if (k == 1 && ok[0] && fabs(c[1].s_r - c[0].s_r) < 2e-3) {   /* same point */
            if (st) st->init[1] = 0, st->wait[1] = 16;
            continue;
        }
        ok[k] = 1;
        if (st) {
            st->init[k] = 1;
            memcpy(st->p[k], p, sizeof p);
        }
    }
}

int bl_contact_eval(bl_ctx *ctx, const bl_rail *r, const bl_wheel *w,
                    const bl_contact_params *par, bl_contact_state *st,
                    bl_contact_result *res, double *Qrail)
{
    memset(res, 0, sizeof *res);
    if (!r || !w || !w->profile)
        return bl_ctx_error(ctx, BL_EINVAL, "contact: rail and wheel must be set up");
    for (int i = 0; i < 3; i++)
        if (!isfinite(w->R[i]) || !isfinite(w->Rd[i]) || !isfinite(w->w[i]))
            return bl_ctx_error(ctx, BL_EINVAL, "contact: wheel pose/velocity not finite");
    if (w->R[0] < r->x[0] || w->R[0] > r->x[r->n - 1])
        return bl_ctx_error(ctx, BL_EINVAL, "contact: wheel at x = %g m is outside the rail "
                            "(%g .. %g m)", w->R[0], r->x[0], r->x[r->n - 1]);
    bl_contact_point c[BL_MAX_CONTACTS];
    int ok[BL_MAX_CONTACTS];
    search(r, w, par, st, c, ok);
    int nok = 0;
    for (int k = 0; k < BL_MAX_CONTACTS; k++) nok += ok[k];
    res->status = nok ? 1 : 2;
    for (int k = 0; k < BL_MAX_CONTACTS; k++) {
        if (!ok[k] || c[k].delta <= 0) continue;
        int s = forces(ctx, r, w, par, &c[k]);
        if (s) return s;
        c[k].active = 1;
        bl_contact_point *o = &res->c[res->ncontact++];
        *o = c[k];
        double lever[3], m[3], mF[3], Fr[3], Mr[3];
        for (int i = 0; i < 3; i++) lever[i] = o->p_w[i] - w->R[i];
        bl_cross3(lever, o->F, mF);
        for (int i = 0; i < 3; i++) {
            m[i] = mF[i] + o->M[i];
            res->Fw[i] += o->F[i];
            res->Fw[3 + i] += m[i];
            Fr[i] = -o->F[i], Mr[i] = -o->M[i];
        }
        if (Qrail) bl_rail_generalized(r, o->x, o->s_r, Fr, Mr, Qrail, NULL);
    }
    if (res->ncontact) res->status = 0;
    return BL_OK;
}
