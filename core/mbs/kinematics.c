/*
 * kinematics.c -- body kinematics of the multibody system, shared by the equations of
 * motion (mbs.c), the joints (joints.c) and the force elements (forces.c): body frames at a
 * stage state, global position, velocity, velocity Jacobian and quadratic-velocity
 * acceleration of a marker point or a body-fixed vector, the generalized forces of a point
 * force or a torque, markers, and the public state queries built on them.
 *
 * A point of body i is r = R + A (x + Phi(x) qf) (seed eq. 2.3.3, Shabana, Dynamics of
 * Multibody Systems 2013, eq. 5.4); its velocity is rdot = L v, L = [I, -A u~, A Phi]
 * (Shabana eq. 5.15), and the virtual work of a force F at it gives Q = L^T F.
 */
#include <math.h>
#include <string.h>

#include "mbs_internal.h"

void bl_marker_set(bl_marker *m, int body, const double p[3], const double axes[9], int node)
{
    memset(m, 0, sizeof *m);
    m->body = body;
    if (p) memcpy(m->p, p, sizeof m->p);
    if (axes) memcpy(m->axes, axes, sizeof m->axes);
    else m->axes[0] = m->axes[4] = m->axes[8] = 1;
    m->node = node;
}

void bl_marker_axes_from_z(const double z[3], double axes[9])
{
    double n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    double zz[3] = { z[0] / n, z[1] / n, z[2] / n }, x[3], y[3];
    /* a helper direction least aligned with z */
    double h[3] = { 0, 0, 0 };
    int k = fabs(zz[0]) < fabs(zz[1]) ? (fabs(zz[0]) < fabs(zz[2]) ? 0 : 2)
                                      : (fabs(zz[1]) < fabs(zz[2]) ? 1 : 2);
    h[k] = 1;
    bl_cross3(h, zz, x);
    double nx = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int i = 0; i < 3; i++) x[i] /= nx;
    bl_cross3(zz, x, y);
    for (int i = 0; i < 3; i++) {
        axes[3 * i + 0] = x[i];
        axes[3 * i + 1] = y[i];
        axes[3 * i + 2] = zz[i];
    }
}

/* ---- kinematics ------------------------------------------------------------------ */

void bl_mbs_kin_frame(const bl_mbs *s, int bi, const double *y, double R[3], double A[9],
                      const double **v)
{
    const bl_body *b = &s->bodies[bi];
    *v = NULL;
    if (b->type == BL_BODY_GROUND || (b->type == BL_BODY_FFR && b->fixed_frame)) {
        memcpy(R, b->R0, 3 * sizeof(double));
        bl_quat_to_mat(b->p0, A);
        if (b->type == BL_BODY_FFR) *v = y + s->nq + b->iv;
        return;
    }
    const double *q = y + b->iq;
    memcpy(R, q, 3 * sizeof(double));
    *v = y + s->nq + b->iv;
    if (y == s->cache_y) { /* rotations computed once per evaluation by eval_bodies */
        memcpy(A, b->A, 9 * sizeof(double));
        return;
    }
    double p[4] = { q[3], q[4], q[5], q[6] };
    bl_quat_normalize(p);
    bl_quat_to_mat(p, A);
}

const double *bl_mbs_kin_modal(const bl_mbs *s, const bl_body *b, const double *y)
{
    (void)s;
    return y + b->iq + (b->fixed_frame ? 0 : 7);
}

/* dot product with four partial sums (breaks the add latency chain; 300-mode node rows) */
static double dot(const double *a, const double *b, int n)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    int k = 0;
    for (; k + 3 < n; k += 4) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    for (; k < n; k++) s0 += a[k] * b[k];
    return (s0 + s1) + (s2 + s3);
}

/* point Jacobian over the body's velocity coordinates (3 x nvb, row-major):
 * moving frame [I, -A sb~, A Phi], fixed frame [A Phi] (Shabana eq. 5.15) */
static void point_jacobian(const double A[9], const double sb[3], const double *ph, int n,
                           int nvb, int fixed, double *J)
{
    int of = fixed ? 0 : 6;
    if (!fixed) {
        double sk[9] = { 0, -sb[2], sb[1], sb[2], 0, -sb[0], -sb[1], sb[0], 0 };
        for (int a = 0; a < 3; a++)
            for (int c = 0; c < 3; c++) {
                J[a * nvb + c] = a == c;
                double s2 = 0;
                for (int e = 0; e < 3; e++) s2 -= A[3 * a + e] * sk[3 * e + c];
                J[a * nvb + 3 + c] = s2;
            }
    }
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < n; k++) {
            double s2 = 0;
            if (ph)
                for (int c = 0; c < 3; c++) s2 += A[3 * a + c] * ph[c * n + k];
            J[a * nvb + of + k] = s2;
        }
}

void bl_mbs_kin_point(const bl_mbs *s, const bl_marker *m, const double *y, double r[3],
                   double rd[3], double *J, double av[3])
{
    const bl_body *b = &s->bodies[m->body];
    double R[3], A[9], sb[3], t[3], u[3];
    const double *v, *ph = NULL;
    bl_mbs_kin_frame(s, m->body, y, R, A, &v);
    int n = b->nmodes, nvb = b->nv;
    memcpy(sb, m->p, sizeof sb);
    if (b->type == BL_BODY_FFR && m->node >= 0) {
        const double *qf = bl_mbs_kin_modal(s, b, y);
        ph = b->ffr->nphi + 3 * (size_t)m->node * n;
        for (int a = 0; a < 3; a++) {
            sb[a] = b->ffr->nx[3 * m->node + a];
            sb[a] += dot(ph + a * n, qf, n);
        }
    }
    bl_mat3_vec(A, sb, t);
    for (int a = 0; a < 3; a++) r[a] = R[a] + t[a];
    if (rd) rd[0] = rd[1] = rd[2] = 0;
    if (av) av[0] = av[1] = av[2] = 0;
    if (b->type == BL_BODY_GROUND) return;
    /* elastic velocity A Phi qfd */
    double ue[3] = { 0, 0, 0 };
    const double *qfd = b->type == BL_BODY_FFR ? v + (b->fixed_frame ? 0 : 6) : NULL;
    if (ph && (rd || av))
        for (int a = 0; a < 3; a++) {
            ue[a] = dot(ph + a * n, qfd, n);
        }
    if (b->type == BL_BODY_FFR && b->fixed_frame) {
        if (rd) bl_mat3_vec(A, ue, rd);
        if (J) point_jacobian(A, sb, ph, n, nvb, 1, J);
        return;
    }
    const double *w = v + 3;
    if (rd) {
        bl_cross3(w, sb, u);
        for (int a = 0; a < 3; a++) u[a] += ue[a];
        bl_mat3_vec(A, u, t);
        for (int a = 0; a < 3; a++) rd[a] = v[a] + t[a];
    }
    if (av) {
        double w1[3], w2[3], w3[3];
        bl_cross3(w, sb, w1);
        bl_cross3(w, w1, w2);
        bl_cross3(w, ue, w3);
        for (int a = 0; a < 3; a++) w2[a] += 2 * w3[a];
        bl_mat3_vec(A, w2, av);
    }
    if (J) point_jacobian(A, sb, ph, n, nvb, 0, J);
}

void bl_mbs_kin_vector(const bl_mbs *s, int bi, const double ab[3], const double *y, double a[3],
                    double ad[3], double *J, double av[3])
{
    const bl_body *b = &s->bodies[bi];
    double R[3], A[9];
    const double *v;
    bl_mbs_kin_frame(s, bi, y, R, A, &v);
    bl_mat3_vec(A, ab, a);
    if (ad) ad[0] = ad[1] = ad[2] = 0;
    if (av) av[0] = av[1] = av[2] = 0;
    int nvb = b->nv;
    if (J)
        for (int i = 0; i < 3 * nvb; i++) J[i] = 0;
    if (b->type == BL_BODY_GROUND || (b->type == BL_BODY_FFR && b->fixed_frame)) return;
    const double *w = v + 3;
    double t[3], t2[3];
    bl_cross3(w, ab, t);
    if (ad) bl_mat3_vec(A, t, ad);
    if (av) {
        bl_cross3(w, t, t2);
        bl_mat3_vec(A, t2, av);
    }
    if (J) {
        double sk[9] = { 0, -ab[2], ab[1], ab[2], 0, -ab[0], -ab[1], ab[0], 0 };
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                double s2 = 0;
                for (int e = 0; e < 3; e++) s2 -= A[3 * r + e] * sk[3 * e + c];
                J[r * nvb + 3 + c] = s2;
            }
    }
}

/* ---- generalized forces applied by force elements --------------------------------- */

void bl_mbs_kin_apply_force(bl_mbs *s, const bl_marker *m, const double *y,
                               const double F[3], double sign)
{
    bl_body *b = &s->bodies[m->body];
    if (b->type == BL_BODY_GROUND) return;
    double R[3], A[9], Fb[3], sb[3], t[3];
    const double *v;
    bl_mbs_kin_frame(s, m->body, y, R, A, &v);
    double *Q = s->Q + b->iv;
    int n = b->nmodes;
    const double *ph = NULL;
    memcpy(sb, m->p, sizeof sb);
    int fixed = b->type == BL_BODY_FFR && b->fixed_frame;
    if (b->type == BL_BODY_FFR && m->node >= 0) {
        ph = b->ffr->nphi + 3 * (size_t)m->node * n;
        if (!fixed) { /* the moment arm is needed only for a moving frame */
            const double *qf = bl_mbs_kin_modal(s, b, y);
            for (int a = 0; a < 3; a++) {
                sb[a] = b->ffr->nx[3 * m->node + a];
                sb[a] += dot(ph + a * n, qf, n);
            }
        }
    }
    double Fs[3] = { sign * F[0], sign * F[1], sign * F[2] };
    bl_mat3t_vec(A, Fs, Fb);
    int of = 0;
    if (!fixed) {
        /* Q_R = F, Q_w = sb x (A^T F)  (virtual work of F on L v) */
        for (int a = 0; a < 3; a++) Q[a] += Fs[a];
        bl_cross3(sb, Fb, t);
        for (int a = 0; a < 3; a++) Q[3 + a] += t[a];
        of = 6;
    }
    if (ph) {
        const double *p0 = ph, *p1 = ph + n, *p2 = ph + 2 * n;
        double f0 = Fb[0], f1 = Fb[1], f2 = Fb[2];
        double *Qf = Q + of;
        for (int k = 0; k < n; k++) Qf[k] += p0[k] * f0 + p1[k] * f1 + p2[k] * f2;
    }
}

void bl_mbs_kin_apply_torque(bl_mbs *s, int bi, const double *y, const double T[3])
{
    bl_body *b = &s->bodies[bi];
    if (b->type == BL_BODY_GROUND || (b->type == BL_BODY_FFR && b->fixed_frame)) return;
    double R[3], A[9], Tb[3];
    const double *v;
    bl_mbs_kin_frame(s, bi, y, R, A, &v);
    bl_mat3t_vec(A, T, Tb);
    for (int a = 0; a < 3; a++) s->Q[b->iv + 3 + a] += Tb[a];
}

/* ---- equations of motion ----------------------------------------------------------- */

void bl_mbs_body_eval(const bl_mbs *s, int bi, const double *y, double R[3], double A[9],
                      double Rdot[3], double w[3], const double **q, const double **qdot)
{
    const bl_body *b = &s->bodies[bi];
    double Rl[3], Al[9];
    const double *v;
    bl_mbs_kin_frame(s, bi, y, Rl, Al, &v);
    if (R) memcpy(R, Rl, sizeof Rl);
    if (A) memcpy(A, Al, sizeof Al);
    int moving = b->type == BL_BODY_RIGID || (b->type == BL_BODY_FFR && !b->fixed_frame);
    if (Rdot) {
        Rdot[0] = Rdot[1] = Rdot[2] = 0;
        if (moving) memcpy(Rdot, v, 3 * sizeof(double));
    }
    if (w) {
        w[0] = w[1] = w[2] = 0;
        if (moving) bl_mat3_vec(Al, v + 3, w);
    }
    if (q) *q = b->type == BL_BODY_FFR ? bl_mbs_kin_modal(s, b, y) : NULL;
    if (qdot) *qdot = b->type == BL_BODY_FFR ? v + (b->fixed_frame ? 0 : 6) : NULL;
}

/* ---- state access ------------------------------------------------------------------- */

int bl_mbs_body_state(const bl_mbs *s, int bi, double R[3], double A[9], double Rdot[3],
                      double w[3])
{
    if (bi < 0 || bi >= s->nb)
        return bl_ctx_error(s->ctx, BL_EINVAL, "no body %d (system has %d)", bi, s->nb);
    if (!s->ready && bi > 0) return bl_ctx_error(s->ctx, BL_ESTATE, "system not initialized");
    bl_mbs_body_eval(s, bi, s->y, R, A, Rdot, w, NULL, NULL);
    return 0;
}

int bl_mbs_marker_state(bl_mbs *s, const bl_marker *m, double r[3], double rdot[3])
{
    if (m->body < 0 || m->body >= s->nb)
        return bl_ctx_error(s->ctx, BL_EINVAL, "marker on unknown body %d", m->body);
    if (!s->ready && m->body > 0) return bl_ctx_error(s->ctx, BL_ESTATE, "system not initialized");
    bl_mbs_kin_point(s, m, s->y, r, rdot, NULL, NULL);
    return 0;
}
