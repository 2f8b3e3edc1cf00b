/*
 * mbs.c -- the multibody system: bodies, state layout, the augmented equations of motion
 * and their solution for the accelerations and Lagrange multipliers, constraint
 * stabilization by coordinate projection, initial assembly, energies and state access.
 *
 * Equations (seed §2.5; Shabana, Dynamics of Multibody Systems 2013, eq. 5.150):
 *   M(q) vdot + C_q^T lambda = Q(t, q, v)          (Q: external + quadratic velocity +
 *   C_q vdot              = gamma(t, q, v)           elastic forces; C_q over v)
 * Range-space solution (Nikravesh 1988 §13.4, Haug 1989 §6.3): with the block-diagonal
 * M factored body by body (rigid: constant; moving FFR: Cholesky each evaluation; fixed-frame
 * FFR: identity), a0 = M^-1 Q, W = C M^-1 C^T, W lambda = C a0 - gamma, vdot = a0 -
 * M^-1 C^T lambda.  This is the exact solution of the augmented system, cheaper than a dense
 * factorization of [M C^T; C 0] when M holds a 300-mode track body.
 *
 * Drift: after each accepted step, Newton iterations dq = -M^-1 C^T W^-1 Phi bring the
 * positions back to Phi = 0 and v <- v - M^-1 C^T W^-1 (C v + Phi_t) the velocities
 * (mass-orthogonal projection; Hairer & Wanner, Solving ODEs II, §VII.2).  Euler parameters
 * are renormalized.  Redundant constraints are detected at initialization from a rank-
 * revealing QR (LAPACKE dgeqp3) of C_q^T and reported by joint and equation.
 */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mbs_internal.h"

int bl_mbs_new(bl_ctx *ctx, bl_mbs **out)
{
    *out = NULL;
    bl_mbs *s = bl_calloc(ctx, 1, sizeof *s);
    if (!s) return BL_ENOMEM;
    s->ctx = ctx;
    s->cap_b = 8;
    s->bodies = bl_calloc(ctx, s->cap_b, sizeof(bl_body));
    if (!s->bodies) {
        bl_free(ctx, s);
        return BL_ENOMEM;
    }
    s->nb = 1;
    snprintf(s->bodies[0].name, sizeof s->bodies[0].name, "ground");
    s->bodies[0].type = BL_BODY_GROUND;
    s->bodies[0].p0[0] = 1;
    s->proj_tol = 1e-10;
    s->project = 1;
    s->oopts.method = BL_INT_ABM;
    s->oopts.order = 4;
    s->oopts.h = 1e-3;
    *out = s;
    return 0;
}

static void free_arrays(bl_mbs *s)
{
    bl_ctx *c = s->ctx;
    bl_free(c, s->y), bl_free(c, s->ydot), bl_free(c, s->lambda), bl_free(c, s->Cq);
    bl_free(c, s->phi), bl_free(c, s->gam), bl_free(c, s->phit), bl_free(c, s->W);
    bl_free(c, s->MiCt), bl_free(c, s->tmp), bl_free(c, s->tmp2), bl_free(c, s->Q);
    bl_free(c, s->jscr);
    s->jscr = NULL;
    s->y = s->ydot = s->lambda = s->Cq = s->phi = s->gam = s->phit = s->W = s->MiCt = NULL;
    s->tmp = s->tmp2 = s->Q = NULL;
}

void bl_mbs_free(bl_mbs **ps)
{
    if (!ps || !*ps) return;
    bl_mbs *s = *ps;
    bl_ctx *c = s->ctx;
    for (int i = 0; i < s->nb; i++) {
        bl_ffr_free(c, &s->bodies[i].ffr);
        bl_free(c, s->bodies[i].Mb);
        bl_free(c, s->bodies[i].init);
    }
    bl_free(c, s->bodies);
    bl_free(c, s->joints);
    bl_free(c, s->forces);
    free_arrays(s);
    bl_ode_free(&s->ode);
    bl_free(c, s);
    *ps = NULL;
}

static bl_body *new_body(bl_mbs *s, const char *name, int type)
{
    if (s->ready) {
        bl_ctx_error(s->ctx, BL_ESTATE, "body '%s': the system is already initialized", name);
        return NULL;
    }
    if (bl_grow(s->ctx, (void **)&s->bodies, &s->cap_b, s->nb + 1, sizeof(bl_body), "bodies"))
        return NULL;
    bl_body *b = &s->bodies[s->nb];
    memset(b, 0, sizeof *b);
    snprintf(b->name, sizeof b->name, "%s", name && *name ? name : "body");
    if (!name || !*name) snprintf(b->name, sizeof b->name, "body %d", s->nb);
    b->type = type;
    b->p0[0] = 1;
    return b;
}

static int check_quat(bl_mbs *s, const char *who, const double p[4], double out[4])
{
    if (!p) {
        out[0] = 1, out[1] = out[2] = out[3] = 0;
        return 0;
    }
    memcpy(out, p, 4 * sizeof(double));
    double n = bl_quat_normalize(out);
    if (!(fabs(n - 1) < 1e-6))
        return bl_ctx_error(s->ctx, BL_EINVAL, "%s: orientation quaternion has norm %g (must be "
                            "1)", who, n);
    return 0;
}

int bl_mbs_add_rigid(bl_mbs *s, const char *name, double mass, const double J[9],
                     const double R[3], const double p[4], const double Rdot[3],
                     const double w[3])
{
    char who[96];
    snprintf(who, sizeof who, "rigid body '%s'", name ? name : "");
    int st = bl_rigid_check_inertia(s->ctx, who, mass, J);
    if (st) return st;
    double pq[4];
    if ((st = check_quat(s, who, p, pq))) return st;
    bl_body *b = new_body(s, name, BL_BODY_RIGID);
    if (!b) return s->ctx->status ? s->ctx->status : BL_ENOMEM;
    b->mass = mass;
    memcpy(b->J, J, sizeof b->J);
    /* J^-1 by cofactors (J is SPD, checked) */
    double d = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
               J[2] * (J[3] * J[7] - J[4] * J[6]);
    b->Jinv[0] = (J[4] * J[8] - J[5] * J[7]) / d, b->Jinv[1] = (J[2] * J[7] - J[1] * J[8]) / d;
    b->Jinv[2] = (J[1] * J[5] - J[2] * J[4]) / d, b->Jinv[3] = (J[5] * J[6] - J[3] * J[8]) / d;
    b->Jinv[4] = (J[0] * J[8] - J[2] * J[6]) / d, b->Jinv[5] = (J[2] * J[3] - J[0] * J[5]) / d;
    b->Jinv[6] = (J[3] * J[7] - J[4] * J[6]) / d, b->Jinv[7] = (J[1] * J[6] - J[0] * J[7]) / d;
    b->Jinv[8] = (J[0] * J[4] - J[1] * J[3]) / d;
    b->nq = 7, b->nv = 6;
    b->init = bl_calloc(s->ctx, 13, sizeof(double));
    if (!b->init) return BL_ENOMEM;
    for (int i = 0; i < 3; i++) {
        b->init[i] = R ? R[i] : 0;
        b->init[7 + i] = Rdot ? Rdot[i] : 0;
        b->init[10 + i] = w ? w[i] : 0;
    }
    memcpy(b->init + 3, pq, sizeof pq);
    return s->nb++;
}

int bl_mbs_add_ffr(bl_mbs *s, const char *name, const bl_ffr_data *d, int fixed_frame,
                   const double R[3], const double p[4], const double *q0, const double *qd0)
{
    char who[96];
    snprintf(who, sizeof who, "FFR body '%s'", name ? name : "");
    double pq[4];
    int st = check_quat(s, who, p, pq);
    if (st) return st;
    bl_ffr *f = NULL;
    if ((st = bl_ffr_new(s->ctx, d, &f))) return bl_ctx_wrap(s->ctx, "%s: ", who), st;
    if (!fixed_frame && !f->has_mass) {
        bl_ffr_free(s->ctx, &f);
        return bl_ctx_error(s->ctx, BL_EINVAL, "%s: a moving frame needs mass points for the "
                            "inertia shape integrals (or set fixed_frame)", who);
    }
    bl_body *b = new_body(s, name, BL_BODY_FFR);
    if (!b) {
        bl_ffr_free(s->ctx, &f);
        return s->ctx->status ? s->ctx->status : BL_ENOMEM;
    }
    int n = f->n;
    b->ffr = f;
    b->nmodes = n;
    b->fixed_frame = fixed_frame;
    b->mass = f->m;
    for (int i = 0; i < 3; i++) b->R0[i] = R ? R[i] : 0;
    memcpy(b->p0, pq, sizeof pq);
    b->nq = fixed_frame ? n : 7 + n;
    b->nv = fixed_frame ? n : 6 + n;
    b->init = bl_calloc(s->ctx, (size_t)(b->nq + b->nv), sizeof(double));
    if (!fixed_frame) b->Mb = bl_calloc(s->ctx, (size_t)(6 + n) * (6 + n), sizeof(double));
    if (!b->init || (!fixed_frame && !b->Mb)) {
        /* the body is not counted yet (nb): free what it holds here (test_fault_inject) */
        bl_free(s->ctx, b->init);
        bl_free(s->ctx, b->Mb);
        b->init = b->Mb = NULL;
        bl_ffr_free(s->ctx, &b->ffr);
        return BL_ENOMEM;
    }
    int oq = fixed_frame ? 0 : 7, ov = b->nq + (fixed_frame ? 0 : 6);
    if (!fixed_frame) {
        memcpy(b->init, b->R0, 3 * sizeof(double));
        memcpy(b->init + 3, pq, sizeof pq);
    }
    for (int k = 0; k < n; k++) {
        b->init[oq + k] = q0 ? q0[k] : 0;
        b->init[ov + k] = qd0 ? qd0[k] : 0;
    }
    return s->nb++;
}

int bl_mbs_ffr_stiffening(bl_mbs *s, int body, int on)
{
    if (body <= 0 || body >= s->nb || s->bodies[body].type != BL_BODY_FFR)
        return bl_ctx_error(s->ctx, BL_EINVAL, "stiffening: body %d is not an FFR body", body);
    if (on && !s->bodies[body].ffr->has_geo)
        return bl_ctx_error(s->ctx, BL_EINVAL, "FFR body '%s': no geometric stiffness data",
                            s->bodies[body].name);
    s->bodies[body].geo_on = on;
    return 0;
}

void bl_mbs_set_gravity(bl_mbs *s, const double g[3]) { memcpy(s->g, g, sizeof s->g); }

int bl_mbs_find_body(const bl_mbs *s, const char *name)
{
    for (int i = 0; i < s->nb; i++)
        if (strcmp(s->bodies[i].name, name) == 0) return i;
    return -1;
}


static int eval_bodies(bl_mbs *s, double t, const double *y)
{
    memset(s->Q, 0, (size_t)s->nv * sizeof(double));
    s->cache_y = NULL;
    for (int i = 1; i < s->nb; i++) {
        bl_body *b = &s->bodies[i];
        double R[3];
        const double *v;
        bl_mbs_kin_frame(s, i, y, R, b->A, &v);
        double *Q = s->Q + b->iv;
        if (b->type == BL_BODY_RIGID) {
            double h[3], c[3];
            for (int a = 0; a < 3; a++) Q[a] = b->mass * s->g[a];
            bl_mat3_vec(b->J, v + 3, h);
            bl_cross3(v + 3, h, c);
            for (int a = 0; a < 3; a++) Q[3 + a] = -c[a];
        } else if (b->fixed_frame) {
            const bl_ffr *f = b->ffr;
            const double *q = bl_mbs_kin_modal(s, b, y);
            for (int k = 0; k < f->n; k++) Q[k] = -f->omega2[k] * q[k] - f->cdamp[k] * v[k];
        } else {
            int ld = 6 + b->nmodes;
            const double *qf = bl_mbs_kin_modal(s, b, y);
            bl_ffr_mass(b->ffr, qf, b->A, b->Mb, ld);
            bl_ffr_forces(b->ffr, b->A, qf, v + 6, v + 3, s->g, b->geo_on, Q);
            if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', ld, b->Mb, ld) != 0)
                return bl_ctx_error(s->ctx, BL_ESINGULAR,
                                    "FFR body '%s': mass matrix is not positive definite at t = "
                                    "%g s (check the mass points and mode shapes)", b->name, t);
        }
    }
    s->cache_y = y;
    int st = bl_forces_eval(s, t, y);
    s->cache_y = NULL;
    return st;
}

/* out = M^-1 x using the factors of the last eval_bodies (in place allowed) */
static void apply_minv(const bl_mbs *s, const double *x, double *out)
{
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        const double *xb = x + b->iv;
        double *ob = out + b->iv;
        if (b->type == BL_BODY_RIGID) {
            double t[3];
            for (int a = 0; a < 3; a++) ob[a] = xb[a] / b->mass;
            bl_mat3_vec(b->Jinv, xb + 3, t);
            memcpy(ob + 3, t, sizeof t);
        } else if (b->fixed_frame) {
            if (ob != xb) memcpy(ob, xb, (size_t)b->nv * sizeof(double));
        } else {
            if (ob != xb) memcpy(ob, xb, (size_t)b->nv * sizeof(double));
            LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', b->nv, 1, b->Mb, b->nv, ob, 1);
        }
    }
}

/* MiCt (row r = M^-1 C_r^T) and W = C M^-1 C^T, Cholesky-factored.  Returns status. */
static int build_w(bl_mbs *s, double t)
{
    int nc = s->nc, nv = s->nv;
    for (int r = 0; r < nc; r++) apply_minv(s, s->Cq + (size_t)r * nv, s->MiCt + (size_t)r * nv);
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, nc, nc, nv, 1.0, s->Cq, nv, s->MiCt, nv,
                0.0, s->W, nc);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', nc, s->W, nc) != 0)
        return bl_ctx_error(s->ctx, BL_ESINGULAR,
                            "constraint Jacobian lost rank at t = %g s (the mechanism reached a "
                            "singular configuration or the constraints are redundant)", t);
    return 0;
}

static int check_state(bl_mbs *s, double t, const double *yd)
{
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        for (int j = 0; j < b->nv; j++)
            if (!isfinite(yd[s->nq + b->iv + j]))
                return bl_ctx_error(s->ctx, BL_EDIVERGE,
                                    "at t = %.9g s: non-finite acceleration of body '%s' "
                                    "(velocity coordinate %d)", t, b->name, j);
    }
    return 0;
}

int bl_mbs_rhs(double t, const double *y, double *yd, void *user)
{
    bl_mbs *s = user;
    int st = eval_bodies(s, t, y);
    if (st) return st;
    double *a = yd + s->nq;
    apply_minv(s, s->Q, a);
    if (s->nc) {
        s->cache_y = y; /* the rotations of eval_bodies are valid for this y */
        st = bl_joints_eval(s, t, y, 1);
        s->cache_y = NULL;
        if (st) return st;
        if ((st = build_w(s, t))) return st;
        int nc = s->nc, nv = s->nv;
        cblas_dgemv(CblasRowMajor, CblasNoTrans, nc, nv, 1.0, s->Cq, nv, a, 1, 0.0, s->lambda, 1);
        for (int r = 0; r < nc; r++) s->lambda[r] -= s->gam[r];
        LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', nc, 1, s->W, nc, s->lambda, 1);
        cblas_dgemv(CblasRowMajor, CblasTrans, nc, nv, -1.0, s->MiCt, nv, s->lambda, 1, 1.0, a, 1);
    }
    /* kinematic equations */
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        const double *q = y + b->iq, *v = y + s->nq + b->iv;
        double *qd = yd + b->iq;
        if (b->type == BL_BODY_FFR && b->fixed_frame) {
            memcpy(qd, v, (size_t)b->nv * sizeof(double));
            continue;
        }
        memcpy(qd, v, 3 * sizeof(double));
        bl_quat_rate(q + 3, v + 3, qd + 3);
        if (b->type == BL_BODY_FFR) memcpy(qd + 7, v + 6, (size_t)b->nmodes * sizeof(double));
    }
    return check_state(s, t, yd);
}

/* position update by a velocity-space increment dv (R += dR, p <- p exp(dtheta), qf += dqf) */
static void apply_dq(bl_mbs *s, double *y, const double *dv)
{
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        double *q = y + b->iq;
        const double *d = dv + b->iv;
        if (b->type == BL_BODY_FFR && b->fixed_frame) {
            for (int k = 0; k < b->nv; k++) q[k] += d[k];
            continue;
        }
        for (int a = 0; a < 3; a++) q[a] += d[a];
        bl_quat_rotate_body(q + 3, d + 3);
        for (int k = 0; k < b->nmodes; k++) q[7 + k] += d[6 + k];
    }
}

static double max_abs(const double *x, int n, int *where)
{
    double m = 0;
    *where = 0;
    for (int i = 0; i < n; i++)
        if (fabs(x[i]) > m || !isfinite(x[i])) {
            m = isfinite(x[i]) ? fabs(x[i]) : INFINITY;
            *where = i;
        }
    return m;
}

/* Newton projection of positions onto Phi = 0; returns status, residual in *res */
static int project_positions(bl_mbs *s, double t, double *y, int maxit, double *res, int *row)
{
    int nc = s->nc, nv = s->nv, st;
    *res = 0;
    for (int it = 0; it <= maxit; it++) {
        if ((st = bl_joints_eval(s, t, y, 1))) return st;
        *res = max_abs(s->phi, nc, row);
        if (it == 0 && *res > s->max_violation_raw) s->max_violation_raw = *res;
        if (*res <= s->proj_tol || it == maxit || !isfinite(*res)) break;
        if ((st = build_w(s, t))) return st;
        double *lam = s->tmp2; /* nc <= nv after the rank check */
        memcpy(lam, s->phi, (size_t)nc * sizeof(double));
        LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', nc, 1, s->W, nc, lam, 1);
        cblas_dgemv(CblasRowMajor, CblasTrans, nc, nv, -1.0, s->MiCt, nv, lam, 1, 0.0, s->tmp,
                    1);
        apply_dq(s, y, s->tmp);
    }
    return 0;
}

static int project_velocities(bl_mbs *s, double t, double *y)
{
    int nc = s->nc, nv = s->nv, st, row;
    if ((st = bl_joints_eval(s, t, y, 1))) return st;
    if ((st = build_w(s, t))) return st;
    double *v = y + s->nq, *lam = s->tmp2;
    cblas_dgemv(CblasRowMajor, CblasNoTrans, nc, nv, 1.0, s->Cq, nv, v, 1, 0.0, lam, 1);
    for (int r = 0; r < nc; r++) lam[r] += s->phit[r];
    double e = max_abs(lam, nc, &row);
    if (e > s->max_vel_violation) s->max_vel_violation = e;
    LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', nc, 1, s->W, nc, lam, 1);
    cblas_dgemv(CblasRowMajor, CblasTrans, nc, nv, -1.0, s->MiCt, nv, lam, 1, 1.0, v, 1);
    return 0;
}


static int check_magnitudes(bl_mbs *s, double t, const double *y)
{
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        for (int j = 0; j < b->nq; j++) {
            double x = y[b->iq + j];
            int jm = j - (b->type == BL_BODY_FFR && !b->fixed_frame ? 7 : 0);
            if ((!isfinite(x) || fabs(x) > 1e15) && b->type == BL_BODY_FFR && jm >= 0)
                return bl_ctx_error(s->ctx, BL_EDIVERGE,
                                    "integration diverged at t = %.9g s: FFR body '%s' modal "
                                    "coordinate of mode %d = %g; results up to the previous "
                                    "step are kept (reduce the step or check stiffness/"
                                    "constraints)", t, b->name, jm + 1, x);
            if (!isfinite(x) || fabs(x) > 1e15)
                return bl_ctx_error(s->ctx, BL_EDIVERGE,
                                    "integration diverged at t = %.9g s: body '%s' position "
                                    "coordinate %d = %g; results up to the previous step are "
                                    "kept (reduce the step or check stiffness/constraints)", t,
                                    b->name, j, x);
        }
        if (b->type != BL_BODY_FFR) continue;
        /* small-deformation FFR: an elastic displacement beyond 10x the body size (at least
         * 10 m) means the solution has diverged (e.g. a linear spinning beam without
         * stiffening) */
        const double *q = bl_mbs_kin_modal(s, b, y);
        double u = 0, umax = -1;
        int kmax = 0;
        for (int k = 0; k < b->nmodes; k++) {
            double uk = fabs(q[k]) * b->ffr->amp[k];
            u += uk;
            if (!(uk <= umax)) umax = uk, kmax = k;   /* the largest part (NaN first) */
        }
        if (!(u <= 10 * fmax(b->ffr->size, 1.0)))   /* NaN too */
            return bl_ctx_error(s->ctx, BL_EDIVERGE,
                                "integration diverged at t = %.9g s: the elastic displacement of "
                                "FFR body '%s' reached %.3g m, more than 10 times its size %.3g m, "
                                "the largest part in mode %d (unstable model or step); results "
                                "up to the previous step are kept", t, b->name, u, b->ffr->size,
                                kmax + 1);
    }
    return 0;
}

static int post_step(double t, double *y, void *user)
{
    bl_mbs *s = user;
    int st = check_magnitudes(s, t, y);
    if (st) return st;
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        if (b->type == BL_BODY_RIGID || (b->type == BL_BODY_FFR && !b->fixed_frame))
            bl_quat_normalize(y + b->iq + 3);
    }
    if (s->nc && s->project) {
        double res;
        int row;
        if ((st = project_positions(s, t, y, 3, &res, &row))) return st;
        if (res > s->max_violation) s->max_violation = res;
        if ((st = project_velocities(s, t, y))) return st;
    }
    return 1;
}

/* ---- initialization ---------------------------------------------------------------- */

static int alloc_arrays(bl_mbs *s)
{
    bl_ctx *c = s->ctx;
    int n = s->nq + s->nv, nc = s->nc, nv = s->nv;
    free_arrays(s);
    s->y = bl_calloc(c, n, sizeof(double));
    s->ydot = bl_calloc(c, n, sizeof(double));
    s->lambda = bl_calloc(c, nc + 1, sizeof(double));
    s->Cq = bl_calloc(c, (size_t)nc * nv + 1, sizeof(double));
    s->phi = bl_calloc(c, nc + 1, sizeof(double));
    s->gam = bl_calloc(c, nc + 1, sizeof(double));
    s->phit = bl_calloc(c, nc + 1, sizeof(double));
    s->W = bl_calloc(c, (size_t)nc * nc + 1, sizeof(double));
    s->MiCt = bl_calloc(c, (size_t)nc * nv + 1, sizeof(double));
    s->tmp = bl_calloc(c, nv + 1, sizeof(double));
    s->tmp2 = bl_calloc(c, nv + 1, sizeof(double));
    s->Q = bl_calloc(c, nv + 1, sizeof(double));
    int mb = 1;
    for (int i = 1; i < s->nb; i++)
        if (s->bodies[i].nv > mb) mb = s->bodies[i].nv;
    s->jscr = bl_calloc(c, (size_t)24 * mb, sizeof(double));
    if (!s->jscr || !s->y || !s->ydot || !s->lambda || !s->Cq || !s->phi || !s->gam || !s->phit || !s->W ||
        !s->MiCt || !s->tmp || !s->tmp2 || !s->Q)
        return BL_ENOMEM;
    return 0;
}


int bl_mbs_init(bl_mbs *s)
{
    if (s->ready) return 0;
    int iq = 0, iv = 0, st;
    for (int i = 1; i < s->nb; i++) {
        bl_body *b = &s->bodies[i];
        b->iq = iq, b->iv = iv;
        iq += b->nq, iv += b->nv;
    }
    s->nq = iq, s->nv = iv;
    if (iv == 0) return bl_ctx_error(s->ctx, BL_EINVAL, "system has no moving bodies");
    s->nc = 0;
    for (int j = 0; j < s->nj; j++) {
        s->joints[j].row = s->nc;
        s->nc += s->joints[j].nrow;
    }
    if ((st = alloc_arrays(s))) return st;
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        memcpy(s->y + b->iq, b->init, (size_t)b->nq * sizeof(double));
        memcpy(s->y + s->nq + b->iv, b->init + b->nq, (size_t)b->nv * sizeof(double));
    }
    s->t = 0;
    if ((st = eval_bodies(s, 0, s->y))) return st;
    if (s->nc) {
        if ((st = bl_joints_eval(s, 0, s->y, 1))) return st;
        if ((st = bl_joints_check_rank(s))) return st;
        double res;
        int row, eq;
        if ((st = project_positions(s, 0, s->y, 30, &res, &row))) return st;
        if (!(res <= 1e3 * s->proj_tol)) {
            const char *jn = bl_joints_row_name(s, row, &eq);
            return bl_ctx_error(s->ctx, BL_EINVAL,
                                "inconsistent constraints: the initial positions cannot be "
                                "assembled; after 30 Newton iterations joint '%s' equation %d is "
                                "still violated by %g", jn, eq + 1, res);
        }
        if ((st = eval_bodies(s, 0, s->y))) return st;
        if ((st = project_velocities(s, 0, s->y))) return st;
        s->max_violation_raw = s->max_violation = s->max_vel_violation = 0;
    }
    if ((st = bl_mbs_rhs(0, s->y, s->ydot, s))) return st;
    s->ready = 1;
    return 0;
}

int bl_mbs_set_integrator(bl_mbs *s, const bl_ode_opts *o)
{
    bl_ode_opts op = *o;
    if (op.order == 0) op.order = 4;
    if (!(op.h > 0)) return bl_ctx_error(s->ctx, BL_EINVAL, "integrator: step h must be > 0");
    if (op.method < BL_INT_ABM || op.method > BL_INT_RK4)
        return bl_ctx_error(s->ctx, BL_EINVAL, "integrator: unknown method %d", op.method);
    if (op.order < 1 || op.order > 6)
        return bl_ctx_error(s->ctx, BL_EINVAL, "integrator: order must be 1..6, got %d",
                            op.order);
    s->oopts = op;
    bl_ode_free(&s->ode);
    return 0;
}

static int ensure_ode(bl_mbs *s)
{
    int st;
    if (!s->ready && (st = bl_mbs_init(s))) return st;
    if (s->ode) return 0;
    st = bl_ode_new(s->ctx, s->nq + s->nv, bl_mbs_rhs, post_step, s, &s->oopts, s->t, s->y,
                    &s->ode);
    if (st || !s->exact_modal) return st;
    int n = 0;
    for (int i = 1; i < s->nb; i++)
        if (s->bodies[i].type == BL_BODY_FFR && s->bodies[i].fixed_frame) n += s->bodies[i].nmodes;
    int *iq = bl_malloc(s->ctx, (size_t)(n + 1) * sizeof(int));
    int *iv = bl_malloc(s->ctx, (size_t)(n + 1) * sizeof(int));
    double *lam = bl_malloc(s->ctx, (size_t)(n + 1) * sizeof(double));
    double *c = bl_malloc(s->ctx, (size_t)(n + 1) * sizeof(double));
    if (!iq || !iv || !lam || !c) st = BL_ENOMEM;
    for (int i = 1, m = 0; i < s->nb && !st; i++) {
        const bl_body *b = &s->bodies[i];
        if (b->type != BL_BODY_FFR || !b->fixed_frame) continue;
        for (int k = 0; k < b->nmodes; k++, m++) {
            iq[m] = b->iq + k, iv[m] = s->nq + b->iv + k;
            lam[m] = b->ffr->omega2[k], c[m] = b->ffr->cdamp[k];
        }
    }
    if (!st) st = bl_ode_set_oscillators(s->ode, n, iq, iv, lam, c);
    bl_free(s->ctx, iq), bl_free(s->ctx, iv), bl_free(s->ctx, lam), bl_free(s->ctx, c);
    if (st) bl_ode_free(&s->ode);
    return st;
}

int bl_mbs_step(bl_mbs *s, double t_stop)
{
    int st = ensure_ode(s);
    if (st) return st;
    st = bl_ode_step(s->ode, t_stop);
    memcpy(s->y, s->ode->y, (size_t)(s->nq + s->nv) * sizeof(double));
    const double *fd = bl_ode_deriv(s->ode);
    if (fd) memcpy(s->ydot, fd, (size_t)(s->nq + s->nv) * sizeof(double));
    s->t = s->ode->t;
    return st;
}

int bl_mbs_advance(bl_mbs *s, double t_end)
{
    int st = ensure_ode(s);
    if (st) return st;
    while (s->t < t_end - 1e-12 * fmax(1.0, fabs(t_end))) {
        if ((st = bl_mbs_step(s, t_end))) return st;
        if (s->ctx->interrupt && (st = bl_ctx_check_interrupt(s->ctx, "the multibody integration")))
            return st;
    }
    return 0;
}

void bl_mbs_state_changed(bl_mbs *s)
{
    if (!s->ode) return;
    memcpy(s->ode->y, s->y, (size_t)(s->nq + s->nv) * sizeof(double));
    bl_ode_restart(s->ode);
}


double *bl_mbs_modal_q(bl_mbs *s, int bi, double **qdot)
{
    if (qdot) *qdot = NULL;
    if (!s->ready || bi <= 0 || bi >= s->nb || s->bodies[bi].type != BL_BODY_FFR) return NULL;
    bl_body *b = &s->bodies[bi];
    if (qdot) *qdot = s->y + s->nq + b->iv + (b->fixed_frame ? 0 : 6);
    return s->y + b->iq + (b->fixed_frame ? 0 : 7);
}

void bl_mbs_energy(bl_mbs *s, double *kin, double *pot)
{
    double T = 0, V = 0;
    if (!s->ready) {
        *kin = *pot = 0;
        return;
    }
    const double *y = s->y;
    for (int i = 1; i < s->nb; i++) {
        bl_body *b = &s->bodies[i];
        double R[3], A[9], h[3];
        const double *v;
        bl_mbs_kin_frame(s, i, y, R, A, &v);
        if (b->type == BL_BODY_RIGID) {
            bl_mat3_vec(b->J, v + 3, h);
            T += 0.5 * b->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
                 0.5 * (v[3] * h[0] + v[4] * h[1] + v[5] * h[2]);
            V -= b->mass * (s->g[0] * R[0] + s->g[1] * R[1] + s->g[2] * R[2]);
            continue;
        }
        const bl_ffr *f = b->ffr;
        const double *q = bl_mbs_kin_modal(s, b, y);
        int n = f->n;
        for (int k = 0; k < n; k++) V += 0.5 * f->omega2[k] * q[k] * q[k];
        if (b->fixed_frame) {
            for (int k = 0; k < n; k++) T += 0.5 * v[k] * v[k];
            continue;
        }
        int ld = 6 + n;
        double *M = bl_malloc(s->ctx, (size_t)ld * ld * sizeof(double));
        if (!M) continue;
        bl_ffr_mass(f, q, A, M, ld);
        for (int r = 0; r < ld; r++)
            for (int c = 0; c < ld; c++) T += 0.5 * v[r] * M[r * ld + c] * v[c];
        bl_free(s->ctx, M);
        /* gravity: -g . (m R + A st) with st = s0 + S1 q */
        double st[3], gs[3];
        for (int a = 0; a < 3; a++) {
            st[a] = f->s0[a];
            for (int k = 0; k < n; k++) st[a] += f->S1[a * n + k] * q[k];
        }
        bl_mat3_vec(A, st, gs);
        for (int a = 0; a < 3; a++) V -= s->g[a] * (f->m * R[a] + gs[a]);
    }
    V += bl_forces_potential(s, y);
    *kin = T;
    *pot = V;
}

void bl_mbs_momentum(bl_mbs *s, double P[3], double H[3])
{
    P[0] = P[1] = P[2] = H[0] = H[1] = H[2] = 0;
    if (!s->ready) return;
    for (int i = 1; i < s->nb; i++) {
        const bl_body *b = &s->bodies[i];
        if (b->type == BL_BODY_GROUND || (b->type == BL_BODY_FFR && b->fixed_frame)) continue;
        double R[3], A[9], h[3] = { 0, 0, 0 }, hg[3], c[3], p[3] = { 0, 0, 0 };
        const double *v;
        bl_mbs_kin_frame(s, i, s->y, R, A, &v);
        if (b->type == BL_BODY_RIGID) {
            bl_mat3_vec(b->J, v + 3, h);
            for (int a = 0; a < 3; a++) p[a] = b->mass * v[a];
        } else {
            /* rows 0-2 of M v: linear momentum; rows 3-5: body-frame angular momentum about
             * the frame origin, int rho u x (A^T rdot) (L^T L v, Shabana §5.5) */
            int ld = 6 + b->nmodes;
            double *M = bl_malloc(s->ctx, (size_t)ld * ld * sizeof(double));
            if (!M) continue;
            bl_ffr_mass(b->ffr, bl_mbs_kin_modal(s, b, s->y), A, M, ld);
            for (int r = 0; r < 6; r++) {
                double acc = 0;
                for (int k = 0; k < ld; k++) acc += M[r * ld + k] * v[k];
                if (r < 3) p[r] = acc;
                else h[r - 3] = acc;
            }
            bl_free(s->ctx, M);
        }
        bl_mat3_vec(A, h, hg);
        bl_cross3(R, p, c);
        for (int a = 0; a < 3; a++) P[a] += p[a], H[a] += hg[a] + c[a];
    }
}

double bl_mbs_violation(bl_mbs *s)
{
    if (!s->ready || !s->nc) return 0;
    if (bl_joints_eval(s, s->t, s->y, 0)) return INFINITY;
    int w;
    return max_abs(s->phi, s->nc, &w);
}

