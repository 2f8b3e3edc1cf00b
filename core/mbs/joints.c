/*
 * joints.c -- kinematic joints and driving constraints built from the basic constraints of
 * Haug, Computer-Aided Kinematics and Dynamics of Mechanical Systems (1989) §9.2 and
 * Nikravesh (1988) ch. 7, written in the velocity coordinates v = (Rdot, wbar, qfdot):
 *
 *   spherical  r_i - r_j = 0                              (3 rows)
 *   dot-1      a_i . a_j = 0       (perpendicular body-fixed vectors)
 *   dot-2      a_i . d   = 0,      d = r_j - r_i
 *
 *   spherical:   sph                                     3
 *   revolute:    sph + dot1(x_i, z_j) + dot1(y_i, z_j)    5  (rotation about z)
 *   cylindrical: dot1(x_i,z_j) dot1(y_i,z_j) dot2(x_i,d) dot2(y_i,d)   4
 *   prismatic:   cylindrical + dot1(x_i, y_j)            5  (translation along z)
 *   fixed:       sph + dot1(x_i,z_j) dot1(y_i,z_j) dot1(x_i,y_j)      6
 *   angle driver: sin(theta_ij - theta(t)) = (y_i.x_j) cos theta - (x_i.x_j) sin theta = 0
 *   distance driver: z_i . d - s(t) = 0
 *
 * For each row: Phi, its Jacobian C_q (over v), Phi_t, and the right side of the
 * acceleration equation gamma = -(dC_q/dt v + 2 C_qt v + Phi_tt) from the quadratic
 * velocity terms of the points and vectors (a_v, Haug eqs. 9.2.7-9.2.24).
 */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "mbs_internal.h"

int bl_joints_nrows(int type)
{
    static const int nr[BL_JOINT_NTYPES] = { 6, 3, 5, 5, 4, 1, 1 };
    return type >= 0 && type < BL_JOINT_NTYPES ? nr[type] : 0;
}

static int check_marker(bl_mbs *s, const char *who, const bl_marker *m, const char *which)
{
    if (m->body < 0 || m->body >= s->nb)
        return bl_ctx_error(s->ctx, BL_EINVAL, "%s: marker %s is on unknown body %d", who, which,
                            m->body);
    const bl_body *b = &s->bodies[m->body];
    if (m->node >= 0 && (b->type != BL_BODY_FFR || m->node >= b->ffr->nn))
        return bl_ctx_error(s->ctx, BL_EINVAL, "%s: marker %s node %d does not exist on body '%s'",
                            who, which, m->node, b->name);
    /* axes must be orthonormal (columns) */
    for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) {
            double d = 0;
            for (int r = 0; r < 3; r++) d += m->axes[3 * r + a] * m->axes[3 * r + c];
            if (fabs(d - (a == c)) > 1e-8)
                return bl_ctx_error(s->ctx, BL_EINVAL, "%s: marker %s axes are not orthonormal",
                                    who, which);
        }
    return 0;
}

int bl_mbs_add_joint(bl_mbs *s, const char *name, int type, const bl_marker *mi,
                     const bl_marker *mj, bl_mbs_drive_fn fn, void *user, const double sp[3])
{
    char who[96];
    snprintf(who, sizeof who, "joint '%s'", name ? name : "");
    if (s->ready) return bl_ctx_error(s->ctx, BL_ESTATE, "%s: system already initialized", who);
    if (type < 0 || type >= BL_JOINT_NTYPES)
        return bl_ctx_error(s->ctx, BL_EINVAL, "%s: unknown joint type %d", who, type);
    int st;
    if ((st = check_marker(s, who, mi, "i")) || (st = check_marker(s, who, mj, "j"))) return st;
    if (mi->body == mj->body)
        return bl_ctx_error(s->ctx, BL_EINVAL, "%s: both markers are on body '%s'", who,
                            s->bodies[mi->body].name);
    if ((st = bl_grow(s->ctx, (void **)&s->joints, &s->cap_j, s->nj + 1, sizeof(bl_joint),
                      "joints")))
        return st;
    bl_joint *j = &s->joints[s->nj];
    memset(j, 0, sizeof *j);
    snprintf(j->name, sizeof j->name, "%s", name && *name ? name : "joint");
    j->type = type;
    j->mi = *mi;
    j->mj = *mj;
    j->nrow = bl_joints_nrows(type);
    j->fn = fn;
    j->user = user;
    if (sp) memcpy(j->s, sp, sizeof j->s);
    return s->nj++;
}

/* kinematic quantities of a point or vector on one body */
typedef struct kin {
    int body;
    double a[3], ad[3], av[3];
    double *J;                 /* 3 x nv_body */
} kin;

static void point(bl_mbs *s, const bl_marker *m, const double *y, kin *k, double *buf)
{
    k->body = m->body;
    k->J = buf;
    bl_mbs_kin_point(s, m, y, k->a, k->ad, buf, k->av);
}

static void axis(bl_mbs *s, const bl_marker *m, int c, const double *y, kin *k, double *buf)
{
    double ab[3] = { m->axes[c], m->axes[3 + c], m->axes[6 + c] };
    k->body = m->body;
    k->J = buf;
    bl_mbs_kin_vector(s, m->body, ab, y, k->a, k->ad, buf, k->av);
}

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Cq[row] += sum_c w[c] * J[c][:] on body columns */
static void add_row(bl_mbs *s, int row, const kin *k, const double w[3], double coef)
{
    const bl_body *b = &s->bodies[k->body];
    if (b->type == BL_BODY_GROUND || b->nv == 0) return;
    double *r = s->Cq + (size_t)row * s->nv + b->iv;
    int nvb = b->nv;
    for (int c = 0; c < 3; c++) {
        double f = coef * w[c];
        if (f == 0) continue;
        const double *Jc = k->J + (size_t)c * nvb;
        for (int l = 0; l < nvb; l++) r[l] += f * Jc[l];
    }
}

static void zero_row(bl_mbs *s, int row) { memset(s->Cq + (size_t)row * s->nv, 0, (size_t)s->nv * sizeof(double)); }

/* dot-1 on vectors u (body i) and w (body j): value, rate, Gamma (quadratic term) */
static void dot1(bl_mbs *s, int row, const kin *u, const kin *w, double coef, double *val,
                 double *rate, double *Gam)
{
    *val = dot(u->a, w->a);
    *rate = dot(u->ad, w->a) + dot(u->a, w->ad);
    *Gam = dot(u->av, w->a) + dot(u->a, w->av) + 2 * dot(u->ad, w->ad);
    if (row >= 0) {
        add_row(s, row, u, w->a, coef);
        add_row(s, row, w, u->a, coef);
    }
}

static void set_row(bl_mbs *s, int row, double phi, double phit, double gam)
{
    s->phi[row] = phi;
    s->phit[row] = phit;
    s->gam[row] = gam;
}

static void sph(bl_mbs *s, int row, const kin *pi, const kin *pj)
{
    for (int c = 0; c < 3; c++) {
        double e[3] = { c == 0, c == 1, c == 2 };
        zero_row(s, row + c);
        add_row(s, row + c, pi, e, 1);
        add_row(s, row + c, pj, e, -1);
        set_row(s, row + c, pi->a[c] - pj->a[c], 0, -(pi->av[c] - pj->av[c]));
    }
}

static void dot1_row(bl_mbs *s, int row, const kin *u, const kin *w)
{
    double v, r, g;
    zero_row(s, row);
    dot1(s, row, u, w, 1, &v, &r, &g);
    set_row(s, row, v, 0, -g);
}

/* dot-2: a_i . d, d = r_j - r_i; extra phit/gamma terms from drivers added by caller */
static void dot2_row(bl_mbs *s, int row, const kin *u, const kin *pi, const kin *pj,
                     double *Gam)
{
    double d[3], dd[3], dav[3];
    for (int c = 0; c < 3; c++) {
        d[c] = pj->a[c] - pi->a[c];
        dd[c] = pj->ad[c] - pi->ad[c];
        dav[c] = pj->av[c] - pi->av[c];
    }
    zero_row(s, row);
    add_row(s, row, u, d, 1);
    add_row(s, row, pj, u->a, 1);
    add_row(s, row, pi, u->a, -1);
    *Gam = dot(u->av, d) + dot(u->a, dav) + 2 * dot(u->ad, dd);
    set_row(s, row, dot(u->a, d), 0, -*Gam);
}

static int drive_value(bl_mbs *s, const bl_joint *j, double t, double v[3])
{
    if (j->fn) {
        int st = j->fn(t, v, j->user);
        if (st) return bl_ctx_wrap(s->ctx, "joint '%s' driver at t = %g s: ", j->name, t), st;
        if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
            return bl_ctx_error(s->ctx, BL_EINVAL, "joint '%s': driver returned non-finite "
                                "values at t = %g s", j->name, t);
        return 0;
    }
    v[0] = j->s[0] + j->s[1] * t + 0.5 * j->s[2] * t * t;
    v[1] = j->s[1] + j->s[2] * t;
    v[2] = j->s[2];
    return 0;
}

static int eval_drive_angle(bl_mbs *s, const bl_joint *j, double t, const double *y, double *buf,
                            int nvb)
{
    kin xi, yi, xj;
    axis(s, &j->mi, 0, y, &xi, buf);
    axis(s, &j->mi, 1, y, &yi, buf + 3 * nvb);
    axis(s, &j->mj, 0, y, &xj, buf + 6 * nvb);
    double th[3];
    int st = drive_value(s, j, t, th);
    if (st) return st;
    double c = cos(th[0]), sn = sin(th[0]), u, ud, gu, w, wd, gw;
    int row = j->row;
    zero_row(s, row);
    dot1(s, row, &yi, &xj, c, &w, &wd, &gw);
    dot1(s, row, &xi, &xj, -sn, &u, &ud, &gu);
    double td = th[1], tdd = th[2];
    double phi = w * c - u * sn;
    double phit = -td * (w * sn + u * c);
    double gam = -(c * gw - sn * gu - 2 * td * (wd * sn + ud * c) - tdd * (w * sn + u * c) -
                   td * td * (w * c - u * sn));
    set_row(s, row, phi, phit, gam);
    return 0;
}

static int eval_joint(bl_mbs *s, const bl_joint *j, double t, const double *y)
{
    int mb = 0;
    for (int i = 1; i < s->nb; i++)
        if (s->bodies[i].nv > mb) mb = s->bodies[i].nv;
    double *buf = s->jscr;
    /* 8 blocks of 3 x nv_max */
    kin pi, pj, xi, yi, zj, yj, zi;
    int r = j->row;
    if (j->type == BL_DRIVE_ANGLE) return eval_drive_angle(s, j, t, y, buf, mb);
    point(s, &j->mi, y, &pi, buf);
    point(s, &j->mj, y, &pj, buf + 3 * mb);
    switch (j->type) {
    case BL_JOINT_SPHERICAL: sph(s, r, &pi, &pj); break;
    case BL_JOINT_REVOLUTE:
    case BL_JOINT_FIXED:
        sph(s, r, &pi, &pj);
        axis(s, &j->mi, 0, y, &xi, buf + 6 * mb);
        axis(s, &j->mi, 1, y, &yi, buf + 9 * mb);
        axis(s, &j->mj, 2, y, &zj, buf + 12 * mb);
        dot1_row(s, r + 3, &xi, &zj);
        dot1_row(s, r + 4, &yi, &zj);
        if (j->type == BL_JOINT_FIXED) {
            axis(s, &j->mj, 1, y, &yj, buf + 15 * mb);
            dot1_row(s, r + 5, &xi, &yj);
        }
        break;
    case BL_JOINT_CYLINDRICAL:
    case BL_JOINT_PRISMATIC: {
        double g;
        axis(s, &j->mi, 0, y, &xi, buf + 6 * mb);
        axis(s, &j->mi, 1, y, &yi, buf + 9 * mb);
        axis(s, &j->mj, 2, y, &zj, buf + 12 * mb);
        dot1_row(s, r, &xi, &zj);
        dot1_row(s, r + 1, &yi, &zj);
        dot2_row(s, r + 2, &xi, &pi, &pj, &g);
        dot2_row(s, r + 3, &yi, &pi, &pj, &g);
        if (j->type == BL_JOINT_PRISMATIC) {
            axis(s, &j->mj, 1, y, &yj, buf + 15 * mb);
            dot1_row(s, r + 4, &xi, &yj);
        }
        break;
    }
    case BL_DRIVE_DISTANCE: {
        double g, sv[3];
        int st = drive_value(s, j, t, sv);
        if (st) return st;
        axis(s, &j->mi, 2, y, &zi, buf + 6 * mb);
        dot2_row(s, r, &zi, &pi, &pj, &g);
        s->phi[r] -= sv[0];
        s->phit[r] = -sv[1];
        s->gam[r] += sv[2];
        break;
    }
    default: break;
    }
    return 0;
}

int bl_joints_eval(bl_mbs *s, double t, const double *y, int want_jac)
{
    (void)want_jac;
    for (int j = 0; j < s->nj; j++) {
        int st = eval_joint(s, &s->joints[j], t, y);
        if (st) return st;
    }
    return 0;
}

int bl_mbs_joint_lambda(const bl_mbs *s, int j, double *out)
{
    if (j < 0 || j >= s->nj) return bl_ctx_error(s->ctx, BL_EINVAL, "no joint %d", j);
    if (!s->ready) return bl_ctx_error(s->ctx, BL_ESTATE, "system not initialized");
    memcpy(out, s->lambda + s->joints[j].row, (size_t)s->joints[j].nrow * sizeof(double));
    return s->joints[j].nrow;
}

const char *bl_joints_row_name(const bl_mbs *s, int row, int *eq)
{
    for (int j = 0; j < s->nj; j++)
        if (row >= s->joints[j].row && row < s->joints[j].row + s->joints[j].nrow) {
            *eq = row - s->joints[j].row;
            return s->joints[j].name;
        }
    *eq = 0;
    return "?";
}

/* rank-revealing QR of C^T: report the first dependent constraint row */
int bl_joints_check_rank(bl_mbs *s)
{
    int nc = s->nc, nv = s->nv;
    if (nc > nv) {
        int eq;
        const char *jn = bl_joints_row_name(s, nv, &eq);
        return bl_ctx_error(s->ctx, BL_ESINGULAR,
                            "redundant constraints: %d constraint equations for %d velocity "
                            "coordinates (joint '%s' equation %d and later are dependent)", nc, nv,
                            jn, eq + 1);
    }
    double *a = bl_malloc(s->ctx, (size_t)nc * nv * sizeof(double));
    double *tau = bl_malloc(s->ctx, (size_t)nc * sizeof(double));
    lapack_int *jp = bl_calloc(s->ctx, nc, sizeof(lapack_int));
    if (!a || !tau || !jp) {
        bl_free(s->ctx, a), bl_free(s->ctx, tau), bl_free(s->ctx, jp);
        return BL_ENOMEM;
    }
    memcpy(a, s->Cq, (size_t)nc * nv * sizeof(double));
    /* row-major nc x nv == column-major nv x nc = C^T */
    LAPACKE_dgeqp3(LAPACK_COL_MAJOR, nv, nc, a, nv, jp, tau);
    double r0 = fabs(a[0]);
    int rank = 0;
    for (int i = 0; i < nc; i++)
        if (fabs(a[(size_t)i * nv + i]) > 1e-9 * r0) rank++;
    int st = 0;
    if (r0 == 0 || rank < nc) {
        int worst = jp[rank < nc ? rank : 0] - 1, eq;
        const char *jn = bl_joints_row_name(s, worst, &eq);
        st = bl_ctx_error(s->ctx, BL_ESINGULAR,
                          "redundant constraints: the constraint Jacobian has rank %d for %d "
                          "equations; joint '%s' equation %d depends on the others (remove the "
                          "joint or use one with fewer equations)", rank, nc, jn, eq + 1);
    }
    bl_free(s->ctx, a), bl_free(s->ctx, tau), bl_free(s->ctx, jp);
    return st;
}
