/*
 * wheeltrack_sim.c -- a Table II wheelset in a coupled run (wheeltrack_sim.h): the body
 * (bl_wheelset_add: mass, inertia, longitudinal/lateral suspension to a frame moving at the
 * set speed, the vertical load as a constant force), the two rails from the run's rows, the
 * wheel/rail element, and the hooks of bl_sim_element.
 *
 * Energy (docs/theory/wheeltrack.md sec. 6): the element's share of the run's balance is
 *   stored = wheelset kinetic (1/2 m v^2 + 1/2 w^T J w) + suspension springs + Hertz energy,
 *   work rate = vertical load . v_z + the moving frame's power on the suspension,
 *   dissipation = suspension dampers + creep slip and contact damping;
 * the contact forces between wheel and rail are internal (their power is -D - dE_H/dt).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wheeltrack_sim.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct wt_sim {
    bl_ctx *ctx;
    bl_wheeltrack *wt;
    bl_mbs *mbs;
    int k, body, col0;
    bl_wheelset_opts ws;
    double y0, yaw;
    int placed;
    char name[32];
    int have_pitch;          /* unwrapping of the recorded pitch: */
    double pitch, tpitch;    /*   last value and its time */
} wt_sim;

void bl_wheeltrack_sim_defaults(bl_wheeltrack_sim_opts *o)
{
    memset(o, 0, sizeof *o);
    bl_wheelset_defaults(&o->ws);
    bl_wheeltrack_defaults(&o->wt);
}

static const char *const CNAME[13] = {"N", "Fx", "Fy", "Mz", "delta", "xi", "eta", "phi", "a",
                                      "b", "x", "y", "ncontact"};
static const char *const CUNIT[13] = {"N", "N", "N", "N m", "m", "-", "-", "1/m", "m", "m",
                                      "m", "m", "-"};
static const char *const BNAME[6] = {"x", "y", "z", "roll", "yaw", "pitch"};
static const char *const BUNIT[6] = {"m", "m", "m", "rad", "rad", "rad"};

static int h_statics(void *self, bl_sim *sim, const double *q, double *Q)
{
    wt_sim *w = self;
    bl_body *b = &w->mbs->bodies[w->body];
    if (!w->placed) {             /* lateral offset and yaw as asked, once */
        double A[9];
        bl_rotation_rpy(0, w->yaw, 0, A);
        w->mbs->y[b->iq + 1] = w->y0;
        bl_quat_from_mat(A, w->mbs->y + b->iq + 3);
        w->placed = 1;
    }
    (void)sim;
    return bl_wheeltrack_statics(w->wt, w->mbs, q, Q);
}

static int h_dt(void *self, bl_sim *sim, double *dt_rec, double *dt_max)
{
    (void)sim;
    wt_sim *w = self;
    return bl_wheeltrack_dt(w->wt, w->mbs, dt_rec, dt_max, NULL);
}

static int h_columns(void *self, bl_sim *sim, bl_hist *h)
{
    (void)sim;
    wt_sim *w = self;
    char nm[96];
    int c = -1;
    for (int i = 0; i < 6; i++) {
        snprintf(nm, sizeof nm, "wheelsets.%d.%s", w->k, BNAME[i]);
        if ((c = bl_hist_column(h, nm, BUNIT[i])) < 0) return c;
        if (i == 0) w->col0 = c;
    }
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 13; i++) {
            snprintf(nm, sizeof nm, "wheelsets.%d.contact.%s.%s", w->k, s ? "left" : "right",
                     CNAME[i]);
            if ((c = bl_hist_column(h, nm, CUNIT[i])) < 0) return c;
        }
    /* the run's state is final here (after the static start): results and energy figures
     * of the starting state, before the first sample */
    return bl_wheeltrack_update(w->wt, w->mbs);
}

static int h_record(void *self, bl_sim *sim, bl_hist *h)
{
    (void)sim;
    wt_sim *w = self;
    double R[3], A[9], Aw[9];
    bl_mbs_body_state(w->mbs, w->body, R, A, NULL, NULL);
    double a[3] = {A[1], A[4], A[7]};
    /* A = Rz(yaw) Rx(roll) Ry(pitch): axle = (-sin yaw cos roll, cos yaw cos roll, sin roll) */
    double yaw = atan2(-a[0], a[1]), roll = asin(fmax(-1, fmin(1, a[2])));
    bl_rotation_rpy(roll, yaw, 0, Aw);      /* the frame without the spin */
    double xb[3] = {A[0], A[3], A[6]};
    double pitch = atan2(-(xb[0] * Aw[2] + xb[1] * Aw[5] + xb[2] * Aw[8]),
                         xb[0] * Aw[0] + xb[1] * Aw[3] + xb[2] * Aw[6]);
    /* unwrapped: the turn count that puts it nearest to the last value advanced at the
     * current spin rate (any sampling interval at a steady spin) */
    double om[3], wb[3], t = w->mbs->t;
    bl_mbs_body_state(w->mbs, w->body, NULL, NULL, NULL, om);
    bl_mat3t_vec(A, om, wb);
    if (w->have_pitch) {
        double pred = w->pitch + wb[1] * (t - w->tpitch);
        pitch += 2 * M_PI * floor((pred - pitch) / (2 * M_PI) + 0.5);
    }
    w->pitch = pitch, w->tpitch = t, w->have_pitch = 1;
    double bv[6] = {R[0], R[1], R[2], roll, yaw, pitch};
    for (int i = 0; i < 6; i++) bl_hist_set(h, w->col0 + i, bv[i]);
    for (int s = 0; s < 2; s++) {
        const bl_wheeltrack_wheel *r = bl_wheeltrack_result(w->wt, s);
        double v[13] = {r->N, r->Fx, r->Fy, r->Mz, r->delta, r->xi, r->eta, r->phi, r->a,
                        r->b, r->x, r->y, r->ncontact};
        for (int i = 0; i < 13; i++) bl_hist_set(h, w->col0 + 6 + 13 * s + i, v[i]);
    }
    return BL_OK;
}

static int h_update(void *self, bl_sim *sim)
{
    (void)sim;
    wt_sim *w = self;
    return bl_wheeltrack_update(w->wt, w->mbs);
}

/* the wheelset's kinetic energy (translation + rotation), the kinetic part of h_energy's
 * stored energy (the run reports it as kinetic) */
static double h_kinetic(void *self, bl_sim *sim)
{
    (void)sim;
    wt_sim *w = self;
    double R[3], A[9], Rd[3], om[3], wb[3];
    bl_mbs_body_state(w->mbs, w->body, R, A, Rd, om);
    bl_mat3t_vec(A, om, wb);
    return 0.5 * w->ws.mass * bl_dot3(Rd, Rd) +
           0.5 * (w->ws.Ixx * wb[0] * wb[0] + w->ws.Iyy * wb[1] * wb[1] + w->ws.Izz * wb[2] * wb[2]);
}

static void h_energy(void *self, bl_sim *sim, double *stored, double *work_rate,
                     double *diss_rate)
{
    (void)sim;
    wt_sim *w = self;
    const bl_wheelset_opts *o = &w->ws;
    double R[3], A[9], Rd[3], om[3], wb[3];
    bl_mbs_body_state(w->mbs, w->body, R, A, Rd, om);
    bl_mat3t_vec(A, om, wb);
    double T = 0.5 * o->mass * bl_dot3(Rd, Rd) +
               0.5 * (o->Ixx * wb[0] * wb[0] + o->Iyy * wb[1] * wb[1] + o->Izz * wb[2] * wb[2]);
    double Es = 0, W = -(o->mass * o->g + o->axle_load) * Rd[2], D = 0;
    double t = w->mbs->t;
    for (int side = 0; side < 2; side++) {   /* the two bushings of bl_wheelset_add */
        double yoff = side ? -o->half_span : o->half_span, pb[3] = {0, yoff, 0}, l[3], v[3];
        bl_mat3_vec(A, pb, l);
        bl_cross3(om, l, v);
        double d[2] = {R[0] + l[0] - (o->x0 + o->speed * t), R[1] + l[1] - yoff};
        double dd[2] = {Rd[0] + v[0] - o->speed, Rd[1] + v[1]};
        Es += 0.5 * (o->kl * d[0] * d[0] + o->kt * d[1] * d[1]);
        D += o->cl * dd[0] * dd[0] + o->ct * dd[1] * dd[1];
        W += -(o->kl * d[0] + o->cl * dd[0]) * o->speed;
    }
    double EH, P, DC;
    bl_wheeltrack_energy(w->wt, &EH, &P, &DC);
    *stored = T + Es + EH;
    *work_rate = W;
    *diss_rate = D + DC;
}

static void h_destroy(void *self)
{
    wt_sim *w = self;
    bl_ctx *ctx = w->ctx;
    bl_wheeltrack_free(&w->wt);
    bl_free(ctx, w);
}

/* Rail s from the rows' slots: node x (copied into xs), lateral and top position. */
static int rail_from_rows(bl_ctx *ctx, int k, int s, const bl_modes_rows *r,
                          const bl_wheeltrack_sim_opts *o, double *xs, bl_wheeltrack_rail *rl)
{
    const char *nm = s ? "left" : "right";
    int f = o->rail_first[s], n = o->rail_n[s];
    if (f < 0 || n < 2 || f + n > r->nnodes)
        return bl_ctx_error(ctx, BL_EINVAL, "wheelsets[%d]: the %s rail needs at least 2 track "
                            "nodes (got %d)", k, nm, n);
    double y = 0, z = 0;
    for (int i = 0; i < n; i++) {
        const double *p = r->x + 3 * (f + i);
        if (r->ndof[f + i] != 6)
            return bl_ctx_error(ctx, BL_EINVAL, "wheelsets[%d]: %s rail node %d (model node %d) "
                                "is not a beam node", k, nm, i + 1, r->node[f + i] + 1);
        if (i > 0 && !(p[0] > xs[i - 1]))
            return bl_ctx_error(ctx, BL_EINVAL, "wheelsets[%d]: %s rail nodes must be in "
                                "increasing x; node %d (x = %g m) follows x = %g m", k, nm,
                                i + 1, p[0], xs[i - 1]);
        xs[i] = p[0], y += p[1] / n, z += p[2] / n;
    }
    memset(rl, 0, sizeof *rl);
    rl->n = n, rl->x = xs, rl->phi = r->phi + (size_t)6 * f * r->ncols, rl->ld = r->ncols;
    rl->Y0 = y, rl->Z0 = z + o->head, rl->x_min = o->x_min, rl->x_max = o->x_max;
    return BL_OK;
}

int bl_wheeltrack_sim_add(bl_sim *sim, int k, const bl_wheeltrack_sim_opts *o,
                          bl_wheeltrack **out)
{
    bl_mbs *mbs = bl_sim_mbs(sim);
    bl_ctx *ctx = mbs->ctx;
    const bl_modes_rows *r = bl_sim_rows(sim);
    if (out) *out = NULL;
    int nmax = o->rail_n[0] > o->rail_n[1] ? o->rail_n[0] : o->rail_n[1];
    double *xs = bl_malloc(ctx, 2 * (size_t)(nmax > 0 ? nmax : 1) * sizeof(double));
    wt_sim *w = bl_calloc(ctx, 1, sizeof *w);
    if (!xs || !w) {
        bl_free(ctx, xs), bl_free(ctx, w);
        return BL_ENOMEM;
    }
    bl_wheeltrack_rail rails[2];
    int st = BL_OK;
    for (int s = 0; s < 2 && !st; s++) st = rail_from_rows(ctx, k, s, r, o, xs + s * nmax, &rails[s]);
    snprintf(w->name, sizeof w->name, "wheelset %d", k);
    w->ctx = ctx, w->mbs = mbs, w->k = k, w->y0 = o->y0, w->yaw = o->yaw, w->ws = o->ws;
    if (!st) {
        w->ws.z0 = 0.5 * (rails[0].Z0 + rails[1].Z0) + o->ws.r0 + 5e-3;
        w->body = bl_wheelset_add(mbs, w->name, &w->ws);
        if (w->body < 0) st = w->body;
    }
    bl_wheeltrack_opts wo = o->wt;
    wo.r0 = o->ws.r0;
    wo.static_load = o->ws.mass * o->ws.g + o->ws.axle_load;
    if (!st) st = bl_wheeltrack_new(mbs, w->name, w->body, bl_sim_track_body(sim), rails, &wo, &w->wt);
    bl_free(ctx, xs);
    if (st) {
        h_destroy(w);
        return bl_ctx_wrap(ctx, "wheelsets[%d]: ", k), st;
    }
    bl_sim_element el = {.name = w->name, .self = w, .statics = h_statics, .columns = h_columns,
                         .record = h_record, .update = h_update, .dt = h_dt,
                         .energy = h_energy, .kinetic = h_kinetic, .destroy = h_destroy};
    int idx = bl_sim_add_element(sim, &el);
    if (idx < 0) {
        h_destroy(w);
        return idx;
    }
    if (o->ws.speed > 0) bl_sim_set_lead_speed(sim, o->ws.speed);
    if (out) *out = w->wt;
    return BL_OK;
}
