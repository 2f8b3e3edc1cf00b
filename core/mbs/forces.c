/*
 * forces.c -- force elements: point-to-point spring-damper, linear 6-DOF bushing, point
 * forces and torques (constant or a function of time) and generalized modal forces.
 *
 * Generalized forces follow from virtual work: a force F at a point with velocity
 * rdot = L v contributes Q = L^T F (Shabana 2013 §5.6), i.e. F, sbar x (A^T F) and
 * Phi^T A^T F on the translational, rotational and modal coordinates (mbs.c).
 *
 * Spring-damper (Nikravesh 1988 §5.4): d = r_j - r_i, L = |d|, tension
 * T = k (L - L0) + c dL/dt, force +T d/L on i and -T d/L on j.
 * Bushing: d and the small relative rotation theta = vee(R - R^T)/2, R = A_mi^T A_mj, are
 * measured in marker-i axes; F = -(K d + C ddot), M = -(K_r theta + C_r w_rel) act on j and
 * the opposite on i (with the moment of the pair about the marker points).  Linear: valid
 * for small relative rotations.  A ground marker i may move at a constant velocity (the
 * frame pulled along the track by a wheelset's suspension).
 */
#include <math.h>
#include <string.h>

#include "mbs_internal.h"

static int new_force(bl_mbs *s, const char *name, int type, bl_force **out)
{
    if (s->ready)
        return bl_ctx_error(s->ctx, BL_ESTATE, "force '%s': system already initialized",
                            name ? name : "");
    int st = bl_grow(s->ctx, (void **)&s->forces, &s->cap_f, s->nf + 1, sizeof(bl_force),
                     "force elements");
    if (st) return st;
    bl_force *f = &s->forces[s->nf];
    memset(f, 0, sizeof *f);
    snprintf(f->name, sizeof f->name, "%s", name && *name ? name : "force");
    f->type = type;
    *out = f;
    return 0;
}

static int check_body_marker(bl_mbs *s, const char *name, const bl_marker *m)
{
    if (m->body < 0 || m->body >= s->nb)
        return bl_ctx_error(s->ctx, BL_EINVAL, "force '%s': marker on unknown body %d", name,
                            m->body);
    const bl_body *b = &s->bodies[m->body];
    if (m->node >= 0 && (b->type != BL_BODY_FFR || m->node >= b->ffr->nn))
        return bl_ctx_error(s->ctx, BL_EINVAL, "force '%s': node %d does not exist on body '%s'",
                            name, m->node, b->name);
    return 0;
}

int bl_mbs_add_spring(bl_mbs *s, const char *name, const bl_marker *mi, const bl_marker *mj,
                      double k, double c, double L0, const double vel_i[3])
{
    int st;
    if ((st = check_body_marker(s, name, mi)) || (st = check_body_marker(s, name, mj))) return st;
    if (!(k >= 0) || !(c >= 0) || !isfinite(k) || !isfinite(c))
        return bl_ctx_error(s->ctx, BL_EINVAL, "spring '%s': k = %g and c = %g must be >= 0", name,
                            k, c);
    bl_force *f;
    if ((st = new_force(s, name, BL_FORCE_SPRING, &f))) return st;
    f->mi = *mi, f->mj = *mj, f->k = k, f->c = c, f->L0 = L0;
    if (vel_i) memcpy(f->vel_i, vel_i, sizeof f->vel_i);
    return s->nf++;
}

int bl_mbs_add_bushing(bl_mbs *s, const char *name, const bl_marker *mi, const bl_marker *mj,
                       const double K[6], const double C[6], const double vel_i[3])
{
    int st;
    if ((st = check_body_marker(s, name, mi)) || (st = check_body_marker(s, name, mj))) return st;
    for (int i = 0; i < 6; i++)
        if (!(K[i] >= 0) || !(C[i] >= 0) || !isfinite(K[i]) || !isfinite(C[i]))
            return bl_ctx_error(s->ctx, BL_EINVAL, "bushing '%s': K[%d] = %g, C[%d] = %g must be "
                                ">= 0", name, i, K[i], i, C[i]);
    bl_force *f;
    if ((st = new_force(s, name, BL_FORCE_BUSHING, &f))) return st;
    f->mi = *mi, f->mj = *mj;
    memcpy(f->K, K, sizeof f->K);
    memcpy(f->C, C, sizeof f->C);
    if (vel_i) memcpy(f->vel_i, vel_i, sizeof f->vel_i);
    return s->nf++;
}

static int add_vec_force(bl_mbs *s, const char *name, int type, const bl_marker *m,
                         const double v[3], bl_mbs_force_fn fn, void *user)
{
    int st;
    if ((st = check_body_marker(s, name, m))) return st;
    if (!fn && (!v || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])))
        return bl_ctx_error(s->ctx, BL_EINVAL, "force '%s': value must be 3 finite numbers", name);
    bl_force *f;
    if ((st = new_force(s, name, type, &f))) return st;
    f->mi = *m;
    if (v) memcpy(f->f, v, sizeof f->f);
    f->fn = fn, f->user = user;
    return s->nf++;
}

int bl_mbs_add_point_force(bl_mbs *s, const char *name, const bl_marker *m, const double f[3],
                           bl_mbs_force_fn fn, void *user)
{
    return add_vec_force(s, name, BL_FORCE_POINT, m, f, fn, user);
}

int bl_mbs_add_torque(bl_mbs *s, const char *name, const bl_marker *m, const double f[3],
                      bl_mbs_force_fn fn, void *user)
{
    return add_vec_force(s, name, BL_FORCE_TORQUE, m, f, fn, user);
}

int bl_mbs_add_modal_force(bl_mbs *s, const char *name, int body, int mode, double fv,
                           bl_mbs_force_fn fn, void *user)
{
    if (body <= 0 || body >= s->nb || s->bodies[body].type != BL_BODY_FFR)
        return bl_ctx_error(s->ctx, BL_EINVAL, "modal force '%s': body %d is not an FFR body",
                            name, body);
    if (mode < 0 || mode >= s->bodies[body].nmodes)
        return bl_ctx_error(s->ctx, BL_EINVAL, "modal force '%s': mode %d out of range (body has "
                            "%d)", name, mode, s->bodies[body].nmodes);
    double v[3] = { fv, 0, 0 };
    bl_marker m;
    bl_marker_set(&m, body, NULL, NULL, -1);
    int st = add_vec_force(s, name, BL_FORCE_MODAL, &m, v, fn, user);
    if (st >= 0) s->forces[st].mode = mode;
    return st;
}

int bl_mbs_add_user_force(bl_mbs *s, const char *name, bl_mbs_user_fn fn, void *user)
{
    if (!fn) return bl_ctx_error(s->ctx, BL_EINVAL, "user force '%s': no function", name);
    bl_force *f;
    int st = new_force(s, name, BL_FORCE_USER, &f);
    if (st) return st;
    f->ufn = fn, f->user = user;
    return s->nf++;
}

/* marker position/velocity including a moving ground anchor */
static void mpoint(bl_mbs *s, const bl_force *f, const bl_marker *m, int is_i, double t,
                   const double *y, double r[3], double rd[3])
{
    bl_mbs_kin_point(s, m, y, r, rd, NULL, NULL);
    if (is_i && m->body == 0)
        for (int a = 0; a < 3; a++) {
            r[a] += f->vel_i[a] * t;
            rd[a] = f->vel_i[a];
        }
}

static void spring(bl_mbs *s, bl_force *f, double t, const double *y)
{
    double ri[3], rdi[3], rj[3], rdj[3], d[3], e[3];
    mpoint(s, f, &f->mi, 1, t, y, ri, rdi);
    mpoint(s, f, &f->mj, 0, t, y, rj, rdj);
    for (int a = 0; a < 3; a++) d[a] = rj[a] - ri[a];
    double L = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (f->L0 < 0) f->L0 = L;
    if (L < 1e-300) return;
    for (int a = 0; a < 3; a++) e[a] = d[a] / L;
    double Ld = e[0] * (rdj[0] - rdi[0]) + e[1] * (rdj[1] - rdi[1]) + e[2] * (rdj[2] - rdi[2]);
    double T = f->k * (L - f->L0) + f->c * Ld;
    double F[3] = { T * e[0], T * e[1], T * e[2] };
    bl_mbs_kin_apply_force(s, &f->mi, y, F, 1);
    bl_mbs_kin_apply_force(s, &f->mj, y, F, -1);
}

/* global axes of a marker: Am = A_body * axes */
static void marker_frame(bl_mbs *s, const bl_marker *m, const double *y, double Am[9],
                         double w[3])
{
    double A[9];
    /* the body rotation matrix column by column from the body axes */
    for (int c = 0; c < 3; c++) {
        double e[3] = { c == 0, c == 1, c == 2 }, a[3];
        bl_mbs_kin_vector(s, m->body, e, y, a, NULL, NULL, NULL);
        for (int r = 0; r < 3; r++) A[3 * r + c] = a[r];
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double v = 0;
            for (int k = 0; k < 3; k++) v += A[3 * r + k] * m->axes[3 * k + c];
            Am[3 * r + c] = v;
        }
    /* global angular velocity A wbar from the state */
    w[0] = w[1] = w[2] = 0;
    const bl_body *b = &s->bodies[m->body];
    if (b->type == BL_BODY_RIGID || (b->type == BL_BODY_FFR && !b->fixed_frame))
        bl_mat3_vec(A, y + s->nq + b->iv + 3, w);
}

static void bushing_rel(bl_mbs *s, bl_force *f, double t, const double *y, double d[6],
                        double dd[6], double Ai[9], double ri[3], double rj[3])
{
    double rdi[3], rdj[3], Aj[9], wi[3], wj[3], x[3], xd[3];
    mpoint(s, f, &f->mi, 1, t, y, ri, rdi);
    mpoint(s, f, &f->mj, 0, t, y, rj, rdj);
    marker_frame(s, &f->mi, y, Ai, wi);
    marker_frame(s, &f->mj, y, Aj, wj);
    for (int a = 0; a < 3; a++) x[a] = rj[a] - ri[a], xd[a] = rdj[a] - rdi[a];
    /* d = Ai^T x;  dd = Ai^T (xd - wi x x) */
    double wx[3];
    bl_cross3(wi, x, wx);
    for (int a = 0; a < 3; a++) wx[a] = xd[a] - wx[a];
    bl_mat3t_vec(Ai, x, d);
    bl_mat3t_vec(Ai, wx, dd);
    double Rr[9];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double v = 0;
            for (int k = 0; k < 3; k++) v += Ai[3 * k + r] * Aj[3 * k + c];
            Rr[3 * r + c] = v;
        }
    d[3] = 0.5 * (Rr[7] - Rr[5]);
    d[4] = 0.5 * (Rr[2] - Rr[6]);
    d[5] = 0.5 * (Rr[3] - Rr[1]);
    double wr[3] = { wj[0] - wi[0], wj[1] - wi[1], wj[2] - wi[2] };
    bl_mat3t_vec(Ai, wr, dd + 3);
}

static void bushing(bl_mbs *s, bl_force *f, double t, const double *y)
{
    double d[6], dd[6], Ai[9], ri[3], rj[3], Fl[3], Ml[3], F[3], M[3];
    bushing_rel(s, f, t, y, d, dd, Ai, ri, rj);
    for (int a = 0; a < 3; a++) {
        Fl[a] = -(f->K[a] * d[a] + f->C[a] * dd[a]);
        Ml[a] = -(f->K[3 + a] * d[3 + a] + f->C[3 + a] * dd[3 + a]);
    }
    bl_mat3_vec(Ai, Fl, F);
    bl_mat3_vec(Ai, Ml, M);
    bl_mbs_kin_apply_force(s, &f->mj, y, F, 1);
    bl_mbs_kin_apply_force(s, &f->mi, y, F, -1);
    /* the pair (F at rj on j, -F at ri on i) leaves a moment (rj - ri) x F on i */
    double x[3] = { rj[0] - ri[0], rj[1] - ri[1], rj[2] - ri[2] }, Mc[3], Mi[3];
    bl_cross3(x, F, Mc);
    bl_mbs_kin_apply_torque(s, f->mj.body, y, M);
    for (int a = 0; a < 3; a++) Mi[a] = -M[a] - Mc[a];
    bl_mbs_kin_apply_torque(s, f->mi.body, y, Mi);
}

int bl_forces_eval(bl_mbs *s, double t, const double *y)
{
    for (int i = 0; i < s->nf; i++) {
        bl_force *f = &s->forces[i];
        double v[3] = { f->f[0], f->f[1], f->f[2] };
        if ((f->type == BL_FORCE_POINT || f->type == BL_FORCE_TORQUE ||
             f->type == BL_FORCE_MODAL) && f->fn) {
            int st = f->fn(t, v, f->user);
            if (st) return bl_ctx_wrap(s->ctx, "force '%s' at t = %g s: ", f->name, t), st;
            if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
                return bl_ctx_error(s->ctx, BL_EINVAL, "force '%s': function returned a "
                                    "non-finite value at t = %g s", f->name, t);
        }
        switch (f->type) {
        case BL_FORCE_SPRING: spring(s, f, t, y); break;
        case BL_FORCE_BUSHING: bushing(s, f, t, y); break;
        case BL_FORCE_POINT: bl_mbs_kin_apply_force(s, &f->mi, y, v, 1); break;
        case BL_FORCE_TORQUE: bl_mbs_kin_apply_torque(s, f->mi.body, y, v); break;
        case BL_FORCE_USER: {
            int st = f->ufn(s, t, y, f->user);
            if (st) return bl_ctx_wrap(s->ctx, "force '%s' at t = %g s: ", f->name, t), st;
            break;
        }
        case BL_FORCE_MODAL: {
            const bl_body *b = &s->bodies[f->mi.body];
            s->Q[b->iv + (b->fixed_frame ? 0 : 6) + f->mode] += v[0];
            break;
        }
        default: break;
        }
    }
    return 0;
}

double bl_forces_potential(bl_mbs *s, const double *y)
{
    double V = 0;
    for (int i = 0; i < s->nf; i++) {
        bl_force *f = &s->forces[i];
        if (f->type == BL_FORCE_SPRING) {
            double ri[3], rdi[3], rj[3], rdj[3];
            mpoint(s, f, &f->mi, 1, s->t, y, ri, rdi);
            mpoint(s, f, &f->mj, 0, s->t, y, rj, rdj);
            double d[3] = { rj[0] - ri[0], rj[1] - ri[1], rj[2] - ri[2] };
            double L = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double L0 = f->L0 < 0 ? L : f->L0;
            V += 0.5 * f->k * (L - L0) * (L - L0);
        } else if (f->type == BL_FORCE_BUSHING) {
            double d[6], dd[6], Ai[9], ri[3], rj[3];
            bushing_rel(s, f, s->t, y, d, dd, Ai, ri, rj);
            for (int a = 0; a < 6; a++) V += 0.5 * f->K[a] * d[a] * d[a];
        }
    }
    return V;
}

/* ---- helpers for user force elements (mbs.h) ---- */

void bl_mbs_marker_eval(const bl_mbs *s, const bl_marker *m, const double *y, double r[3],
                        double rdot[3])
{
    bl_mbs_kin_point(s, m, y, r, rdot, NULL, NULL);
}

void bl_mbs_add_point_load(bl_mbs *s, const bl_marker *m, const double *y, const double F[3])
{
    bl_mbs_kin_apply_force(s, m, y, F, 1);
}

void bl_mbs_add_torque_load(bl_mbs *s, int b, const double *y, const double T[3])
{
    bl_mbs_kin_apply_torque(s, b, y, T);
}

void bl_mbs_add_modal_load(bl_mbs *s, int bi, int k, double f)
{
    const bl_body *b = &s->bodies[bi];
    if (b->type != BL_BODY_FFR || k < 0 || k >= b->nmodes) return;
    s->Q[b->iv + (b->fixed_frame ? 0 : 6) + k] += f;
}
