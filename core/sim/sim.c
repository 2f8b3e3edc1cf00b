/*
 * sim.c -- the coupled-run layer (sim.h): the track as a fixed-frame FFR body of the modal
 * rows inside a bl_mbs system advanced with the exact modal propagator, the moving loads as
 * one user force element, the static start, the run loop with progress bar and Ctrl-C, the
 * probes, energy balance and history.  Theory: docs/theory/sim.md.
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "element.h"
#include "membudget.h"
#include "sim_internal.h"

/* ---- life cycle ---------------------------------------------------------------------- */

static int loads_force(bl_mbs *m, double t, const double *y, void *user);

int bl_sim_new(bl_ctx *ctx, bl_modes_rows *rows, bl_sim **out)
{
    *out = NULL;
    bl_sim *s = bl_calloc(ctx, 1, sizeof *s);
    if (!s) {
        bl_modes_rows_free(ctx, &rows);
        return BL_ENOMEM;
    }
    s->ctx = ctx;
    s->rows = rows;
    s->dt_rec = s->dt_max = INFINITY;
    int st = bl_mbs_new(ctx, &s->mbs);
    if (!st) st = bl_hist_new(ctx, &s->hist);
    if (!st && !(s->Qs = bl_calloc(ctx, (size_t)rows->ncols + 1, sizeof(double)))) st = BL_ENOMEM;
    if (!st) {
        bl_ffr_data d;
        memset(&d, 0, sizeof d);
        d.nmodes = rows->ncols, d.omega = rows->omega, d.zeta = rows->zeta;
        st = bl_mbs_add_ffr(s->mbs, "track", &d, 1, NULL, NULL, NULL, NULL);
        if (st > 0) s->tb = st, st = 0;
    }
    if (!st) {
        st = bl_mbs_add_user_force(s->mbs, "moving loads", loads_force, s);
        if (st > 0) st = 0;
    }
    if (!st) s->mbs->exact_modal = 1;
    if (st < 0) {
        bl_sim_free(&s);
        return st;
    }
    *out = s;
    return 0;
}

void bl_sim_free(bl_sim **ps)
{
    if (!ps || !*ps) return;
    bl_sim *s = *ps;
    bl_ctx *c = s->ctx;
    bl_mbs_free(&s->mbs);
    for (int i = 0; i < s->ne; i++)
        if (s->el[i].destroy) s->el[i].destroy(s->el[i].self);
    bl_free(c, s->el);
    for (int i = 0; i < s->nl; i++) bl_free(c, s->loads[i].path), bl_free(c, s->loads[i].scum);
    bl_free(c, s->loads);
    for (int i = 0; i < s->np; i++) {
        sim_probe *p = &s->probes[i];
        bl_free(c, p->geo.path), bl_free(c, p->geo.scum);
        bl_free(c, p->C), bl_free(c, p->c0), bl_free(c, p->label);
    }
    bl_free(c, s->qh);
    bl_free(c, s->probes);
    bl_hist_free(&s->hist);
    bl_free(c, s->Qs);
    bl_modes_rows_free(c, &s->rows);
    bl_free(c, s);
    *ps = NULL;
}

bl_mbs *bl_sim_mbs(bl_sim *s) { return s->mbs; }
int bl_sim_track_body(const bl_sim *s) { return s->tb; }
const bl_modes_rows *bl_sim_rows(const bl_sim *s) { return s->rows; }
const bl_hist *bl_sim_history(const bl_sim *s) { return s->hist; }
double bl_sim_time(const bl_sim *s) { return s->mbs->t; }
double bl_sim_step_size(const bl_sim *s) { return s->ready ? s->o.dt : 0; }
const char *bl_sim_warning(const bl_sim *s) { return s->warning[0] ? s->warning : NULL; }
double bl_sim_lead_speed(const bl_sim *s) { return s->lead_speed; }
void bl_sim_set_lead_speed(bl_sim *s, double v)
{
    if (!s->has_lead) s->lead_speed = v, s->has_lead = 1;
}

void bl_sim_suggest_dt(bl_sim *s, double dt, const char *why)
{
    if (dt > 0 && dt < s->dt_rec) {
        s->dt_rec = dt;
        snprintf(s->why, sizeof s->why, "%s", why ? why : "");
    }
}

void bl_sim_limit_dt(bl_sim *s, double dt_max, const char *why)
{
    if (dt_max > 0 && dt_max < s->dt_max) {
        s->dt_max = dt_max;
        snprintf(s->why_max, sizeof s->why_max, "%s", why ? why : "");
    }
}

static int grow(bl_ctx *c, void **p, int *cap, int n, size_t sz)
{
    return bl_grow(c, p, cap, n + 1, sz, "simulation objects");
}

/* the geometry of a path of track slots into L (path, scum, len); who names it in errors */
static int path_init(bl_sim *s, sim_load *L, const int *path, int npath, const char *who)
{
    bl_ctx *c = s->ctx;
    if (npath < 2) return bl_ctx_error(c, BL_EINVAL, "%s: needs at least 2 nodes", who);
    for (int i = 0; i < npath; i++)
        if (path[i] < 0 || path[i] >= s->rows->nnodes)
            return bl_ctx_error(c, BL_EINVAL, "%s[%d]: slot %d out of range", who, i + 1, path[i]);
    L->npath = npath;
    L->path = bl_malloc(c, (size_t)npath * sizeof(int));
    L->scum = bl_malloc(c, (size_t)npath * sizeof(double));
    if (!L->path || !L->scum) {
        bl_free(c, L->path), bl_free(c, L->scum);
        L->path = NULL, L->scum = NULL;
        return BL_ENOMEM;
    }
    memcpy(L->path, path, (size_t)npath * sizeof(int));
    L->scum[0] = 0;
    for (int i = 1; i < npath; i++) {
        const double *a = s->rows->x + 3 * path[i - 1], *b = s->rows->x + 3 * path[i];
        double d = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                        (b[2] - a[2]) * (b[2] - a[2]));
        if (!(d > 0)) {
            bl_free(c, L->path), bl_free(c, L->scum);
            L->path = NULL, L->scum = NULL;
            return bl_ctx_error(c, BL_EINVAL, "%s[%d] and [%d] are at the same point (model nodes "
                                "%d and %d)", who, i, i + 1, s->rows->node[path[i - 1]] + 1,
                                s->rows->node[path[i]] + 1);
        }
        L->scum[i] = L->scum[i - 1] + d;
    }
    L->len = L->scum[npath - 1];
    return 0;
}

/* A load that failed after its path was set up is not counted (nl): free its arrays here
 * (found by test_fault_inject). */
static int load_abort(bl_sim *s, sim_load *L, int st)
{
    bl_free(s->ctx, L->path), bl_free(s->ctx, L->scum);
    L->path = NULL, L->scum = NULL;
    return st;
}

int bl_sim_add_load(bl_sim *s, const bl_sim_load *l)
{
    bl_ctx *c = s->ctx;
    int k = s->nl + 1;
    if (s->ready) return bl_ctx_error(c, BL_ESTATE, "loads[%d]: add loads before the run starts", k);
    if (!(l->speed >= 0) || !isfinite(l->speed))
        return bl_ctx_error(c, BL_EINVAL, "loads[%d].speed = %g must be >= 0", k, l->speed);
    if (!(l->mass >= 0) || !(l->osc_m >= 0) || !(l->osc_k >= 0) || !(l->osc_c >= 0) ||
        !(l->kc >= 0) || !isfinite(l->g))
        return bl_ctx_error(c, BL_EINVAL, "loads[%d]: mass, oscillator m/k/c and contact stiffness "
                            "must be >= 0 and g finite", k);
    if (l->osc_m > 0 && !(l->osc_k > 0))
        return bl_ctx_error(c, BL_EINVAL, "loads[%d].oscillator.k must be > 0", k);
    if (!isfinite(l->x0)) return bl_ctx_error(c, BL_EINVAL, "loads[%d].x0 must be finite", k);
    if (grow(c, (void **)&s->loads, &s->capl, s->nl, sizeof *s->loads)) return BL_ENOMEM;
    sim_load *L = &s->loads[s->nl];
    memset(L, 0, sizeof *L);
    L->p = *l;
    char who[48];
    snprintf(who, sizeof who, "loads[%d].path", k);
    int st = path_init(s, L, l->path, l->npath, who);
    if (st) return st;
    L->p.path = L->path;
    L->kc = l->kc > 0 ? l->kc : BL_SIM_KC_DEFAULT;
    double J[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, R[3] = { 0, 0, 0 };
    char nm[64];
    if (l->mass > 0) {
        for (int i = 0; i < 9; i += 4) J[i] = 1e-2 * l->mass;
        snprintf(nm, sizeof nm, "load %d mass", k);
        int b = bl_mbs_add_rigid(s->mbs, nm, l->mass, J, R, NULL, NULL, NULL);
        if (b < 0) return load_abort(s, L, b);
        L->bu = b;
        bl_marker_set(&L->mu, b, NULL, NULL, -1);
    }
    if (l->osc_m > 0) {
        for (int i = 0; i < 9; i += 4) J[i] = 1e-2 * l->osc_m;
        snprintf(nm, sizeof nm, "load %d oscillator", k);
        int b = bl_mbs_add_rigid(s->mbs, nm, l->osc_m, J, R, NULL, NULL, NULL);
        if (b < 0) return load_abort(s, L, b);
        L->bs = b;
        bl_marker_set(&L->ms, b, NULL, NULL, -1);
    }
    if (!s->has_lead) s->lead_speed = l->speed, s->has_lead = 1;
    return s->nl++;
}

int bl_sim_add_probe(bl_sim *s, const char *name, int slot)
{
    if (slot < 0 || slot >= s->rows->nnodes)
        return bl_ctx_error(s->ctx, BL_EINVAL, "probes.%s: slot %d out of range", name, slot);
    if (s->rows->ndof[slot] == 0)
        return bl_ctx_error(s->ctx, BL_EINVAL, "probes.%s: model node %d carries no DOF (not "
                            "part of any element)", name, s->rows->node[slot] + 1);
    if (grow(s->ctx, (void **)&s->probes, &s->capp, s->np, sizeof *s->probes)) return BL_ENOMEM;
    sim_probe *p = &s->probes[s->np];
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name);
    p->slot = slot;
    return s->np++;
}

int bl_sim_add_probe_at(bl_sim *s, const char *name, const int *path, int npath, double x)
{
    if (grow(s->ctx, (void **)&s->probes, &s->capp, s->np, sizeof *s->probes)) return BL_ENOMEM;
    sim_probe *p = &s->probes[s->np];
    memset(p, 0, sizeof *p);
    char who[96];
    snprintf(who, sizeof who, "probes.%s.path", name);
    int st = path_init(s, &p->geo, path, npath, who);
    if (st) return st;
    if (!(x >= 0 && x <= p->geo.len)) {
        bl_free(s->ctx, p->geo.path), bl_free(s->ctx, p->geo.scum);
        return bl_ctx_error(s->ctx, BL_EINVAL, "probes.%s.x = %g is not on its path (0 .. %g m)",
                            name, x, p->geo.len);
    }
    snprintf(p->name, sizeof p->name, "%s", name);
    p->slot = -1, p->x = x;
    return s->np++;
}

int bl_sim_add_linear_probe(bl_sim *s, const char *name, int nval, const double *C,
                            const double *c0, const char *const *labels, const char *unit,
                            int vm)
{
    bl_ctx *c = s->ctx;
    if (s->cols_done)
        return bl_ctx_error(c, BL_ESTATE, "probes.%s: add probes before the run starts", name);
    if (nval < 1 || (vm && nval < 6))
        return bl_ctx_error(c, BL_EINVAL, "probes.%s: %d values (von Mises needs the six stress "
                            "components)", name, nval);
    size_t n = (size_t)nval * s->rows->ncols;
    for (size_t j = 0; j < n; j++)
        if (!isfinite(C[j]))
            return bl_ctx_error(c, BL_EINVAL, "probes.%s: non-finite coefficient %zu", name, j + 1);
    if (grow(c, (void **)&s->probes, &s->capp, s->np, sizeof *s->probes)) return BL_ENOMEM;
    sim_probe *p = &s->probes[s->np];
    memset(p, 0, sizeof *p);
    p->C = bl_malloc(c, (n + 1) * sizeof(double));
    p->c0 = bl_calloc(c, (size_t)nval + 1, sizeof(double));
    p->label = bl_calloc(c, (size_t)nval + 1, sizeof *p->label);
    if (!p->C || !p->c0 || !p->label) {
        bl_free(c, p->C), bl_free(c, p->c0), bl_free(c, p->label);
        return BL_ENOMEM;
    }
    memcpy(p->C, C, n * sizeof(double));
    if (c0) memcpy(p->c0, c0, (size_t)nval * sizeof(double));
    for (int j = 0; j < nval; j++) snprintf(p->label[j], sizeof p->label[j], "%s", labels[j]);
    snprintf(p->name, sizeof p->name, "%s", name);
    snprintf(p->unit, sizeof p->unit, "%s", unit ? unit : "");
    p->slot = -2, p->nval = nval, p->vm = vm;
    return s->np++;
}

const double *bl_sim_qhist(const bl_sim *s, int *nrow, int *ncols)
{
    *nrow = s->hist->nrow, *ncols = s->rows->ncols;
    return s->qh;
}

int bl_sim_add_element(bl_sim *s, const bl_sim_element *e)
{
    if (s->ready) return bl_ctx_error(s->ctx, BL_ESTATE, "%s: add elements before the run starts",
                                      e->name ? e->name : "element");
    if (grow(s->ctx, (void **)&s->el, &s->cape, s->ne, sizeof *s->el)) return BL_ENOMEM;
    s->el[s->ne] = *e;
    return s->ne++;
}

/* ---- state access ---------------------------------------------------------------------- */

const double *bl_sim_q(const bl_sim *s, const double **qdot)
{
    double R[3], A[9], Rd[3], w[3];
    const double *q, *qd;
    bl_mbs_body_eval(s->mbs, s->tb, s->mbs->y, R, A, Rd, w, &q, &qd);
    if (qdot) *qdot = qd;
    return q;
}

/* vertical position and rate of the load's bodies in state y */
static void body_z(const bl_sim *s, const sim_load *L, const double *y, double zb[4])
{
    double R[3], A[9], Rd[3], w[3];
    zb[0] = zb[1] = zb[2] = zb[3] = 0;
    if (L->bu) {
        bl_mbs_body_eval(s->mbs, L->bu, y, R, A, Rd, w, NULL, NULL);
        zb[0] = R[2], zb[1] = Rd[2];
    }
    if (L->bs) {
        bl_mbs_body_eval(s->mbs, L->bs, y, R, A, Rd, w, NULL, NULL);
        zb[2] = R[2], zb[3] = Rd[2];
    }
}

/* the user force element of all moving loads: forces on the bodies and on the track */
static int loads_force(bl_mbs *m, double t, const double *y, void *user)
{
    bl_sim *s = user;
    double R[3], A[9], Rd[3], w[3];
    const double *q, *qd;
    bl_mbs_body_eval(m, s->tb, y, R, A, Rd, w, &q, &qd);
    int n = s->rows->ncols;
    memset(s->Qs, 0, (size_t)n * sizeof(double));
    int any = 0;
    for (int i = 0; i < s->nl; i++) {
        sim_load *L = &s->loads[i];
        double zb[4];
        body_z(s, L, y, zb);
        sim_eval e;
        sim_load_eval(s, L, t, q, qd, zb, &e);
        if (L->bu) {
            double F[3] = { 0, 0, e.fu };
            bl_mbs_add_point_load(m, &L->mu, y, F);
        }
        if (L->bs) {
            double F[3] = { 0, 0, e.fs };
            bl_mbs_add_point_load(m, &L->ms, y, F);
        }
        if (e.c.on) sim_contact_force(s->rows, &e.c, e.frail, s->Qs), any = 1;
    }
    if (any)
        for (int k = 0; k < n; k++)
            if (s->Qs[k] != 0) bl_mbs_add_modal_load(m, s->tb, k, s->Qs[k]);
    return 0;
}

int bl_sim_load_state(bl_sim *s, int k, double *x, double u[3], double f[3], double *zu,
                      double *zs)
{
    if (k < 0 || k >= s->nl) return bl_ctx_error(s->ctx, BL_EINVAL, "load %d out of range", k + 1);
    const double *qd, *q = bl_sim_q(s, &qd);
    double zb[4];
    body_z(s, &s->loads[k], s->mbs->y, zb);
    sim_eval e;
    sim_load_eval(s, &s->loads[k], s->mbs->t, q, qd, zb, &e);
    *x = e.sp;
    memcpy(u, e.u, sizeof e.u);
    memcpy(f, e.frail, sizeof e.frail);
    *zu = zb[0], *zs = zb[2];
    return 0;
}

/* energies of the current state and the power/dissipation rates */
static void energy_now(bl_sim *s, double *kin, double *strain, double *pw, double *pd)
{
    const double *qd, *q = bl_sim_q(s, &qd);
    const bl_modes_rows *r = s->rows;
    double T = 0, V = 0, W = 0, D = 0;
    for (int k = 0; k < r->ncols; k++) {
        T += 0.5 * qd[k] * qd[k];
        V += 0.5 * r->omega[k] * r->omega[k] * q[k] * q[k];
        D += 2 * r->zeta[k] * r->omega[k] * qd[k] * qd[k];
    }
    for (int i = 0; i < s->nl; i++) {
        double zb[4];
        body_z(s, &s->loads[i], s->mbs->y, zb);
        sim_eval e;
        sim_load_eval(s, &s->loads[i], s->mbs->t, q, qd, zb, &e);
        T += e.kin, V += e.estore, W += e.pwork, D += e.pdiss;
    }
    for (int i = 0; i < s->ne; i++)
        if (s->el[i].energy) {
            double st = 0, w = 0, d = 0;
            s->el[i].energy(s->el[i].self, s, &st, &w, &d);
            double k = s->el[i].kinetic ? s->el[i].kinetic(s->el[i].self, s) : 0;
            T += k, V += st - k, W += w, D += d;
        }
    *kin = T, *strain = V;
    if (pw) *pw = W;
    if (pd) *pd = D;
}

void bl_sim_energy(const bl_sim *s, double *kin, double *strain, double *diss, double *work)
{
    energy_now((bl_sim *)s, kin, strain, NULL, NULL);
    *diss = s->diss, *work = s->work;
}

/* ---- time step -------------------------------------------------------------------------- */

/* Coupling frequencies of the loads' springs with the track (explicit in the integrator):
 * omega^2 = k (1/m + 1/m_base), 1/m_track = sum_k phi_z,k^2 at the stiffest path node. */
void bl_sim_dt(bl_sim *s, double *dt_rec, double *dt_max, const char **why,
               const char **why_max)
{
    static char buf[160];
    double rec = s->dt_rec, mx = s->dt_max;
    const char *w = s->why[0] ? s->why : "default";
    static char wmax[160];
    snprintf(wmax, sizeof wmax, "%s", s->why_max);
    for (int i = 0; i < s->nl; i++) {
        const sim_load *L = &s->loads[i];
        const bl_sim_load *p = &L->p;
        double flex = sim_load_flex(s, L), om = 0, rate = 0;
        const char *what = NULL;
        if (L->bu) {
            om = sqrt(L->kc * (1 / p->mass + flex));
            what = "contact spring of its mass";
        }
        if (L->bs) {
            double ib = L->bu ? 1 / p->mass : flex;
            double o2 = sqrt(p->osc_k * (1 / p->osc_m + ib));
            rate = p->osc_c * (1 / p->osc_m + ib);
            if (o2 > om) om = o2, what = "oscillator spring";
        }
        /* ABM4 PECE on y' = lambda y (sim.md §6): for lambda h = i w h the largest root grows
         * by 1e-6 per step at w h = 0.1, 1e-4 at 0.3, 0.5 % at 0.9; on the real axis it is
         * stable for -1.25 < lambda h < 0.  Refused above w h = 0.3 or c h = 1, recommended
         * w h = 0.1. */
        double lim = INFINITY, lrec = INFINITY;
        if (om > 0) lim = 0.3 / om, lrec = 0.1 / om;
        if (rate > 0 && 1.0 / rate < lim) lim = 1.0 / rate, what = "oscillator damper";
        if (rate > 0 && 0.3 / rate < lrec) lrec = 0.3 / rate;
        if (lim < mx) {
            mx = lim;
            snprintf(wmax, sizeof wmax, "loads[%d] %s", i + 1, what);
        }
        if (lrec < rec) {
            rec = lrec;
            snprintf(buf, sizeof buf, "loads[%d] %s", i + 1, what);
            w = buf;
        }
        /* resolve the passage over one segment (the kinks of the nodal load history) */
        if (p->speed > 0) {
            double seg = INFINITY;
            for (int j = 1; j < L->npath; j++) seg = fmin(seg, L->scum[j] - L->scum[j - 1]);
            if (seg / p->speed / 20 < rec) {
                rec = seg / p->speed / 20;
                snprintf(buf, sizeof buf, "loads[%d] crossing one path segment in 20 steps", i + 1);
                w = buf;
            }
        }
    }
    if (!isfinite(rec)) rec = 1e-4, w = "default";
    if (rec > 1e-3) rec = 1e-3;
    *dt_rec = rec, *dt_max = mx;
    if (why) *why = w;
    if (why_max) *why_max = wmax;
}

/* ---- static start ------------------------------------------------------------------------ */

static int statics(bl_sim *s)
{
    const bl_modes_rows *r = s->rows;
    int n = r->ncols, st = 0;
    double *Q0 = bl_calloc(s->ctx, 3 * (size_t)n + 1, sizeof(double));
    if (!Q0) return BL_ENOMEM;
    double *Q = Q0 + n, *q = Q + n;
    for (int i = 0; i < s->nl; i++) {
        const sim_load *L = &s->loads[i];
        sim_contact c;
        if (!sim_load_where(L, r, L->p.x0, &c)) continue;
        double F[3] = { L->p.force[0], L->p.force[1],
                        L->p.force[2] - (L->p.mass + L->p.osc_m) * L->p.g };
        sim_contact_force(r, &c, F, Q0);
    }
    double *y = s->mbs->y, *qt = (double *)bl_sim_q(s, NULL);
    int maxit = s->ne ? 100 : 1;
    double dq_prev = INFINITY;
    for (int it = 0; it < maxit && !st; it++) {
        memcpy(Q, Q0, (size_t)n * sizeof(double));
        for (int i = 0; i < s->ne && !st; i++)
            if (s->el[i].statics) st = s->el[i].statics(s->el[i].self, s, q, Q);
        if (st) break;
        double dq = 0, qq = 0, lmax = 0, qmax = 0;
        for (int k = 0; k < n; k++)
            lmax = fmax(lmax, r->omega[k] * r->omega[k]), qmax = fmax(qmax, fabs(Q[k]));
        for (int k = 0; k < n; k++) {
            /* a rigid-body mode: omega^2 at round-off level of the largest (1e-12) */
            double lam = r->omega[k] * r->omega[k], qn;
            if (lam > 1e-12 * lmax) qn = Q[k] / lam;
            else if (fabs(Q[k]) > 1e-10 * qmax) {
                st = bl_ctx_error(s->ctx, BL_ESINGULAR, "static start: the loads act on column "
                                  "%d of the basis, a rigid-body mode (%.3g Hz): the track is "
                                  "not supported", k + 1, r->omega[k] / (2 * M_PI));
                break;
            } else qn = 0;
            dq = fmax(dq, fabs(qn - q[k])), qq = fmax(qq, fabs(qn));
            q[k] = qn;
        }
        /* converged; or stagnated at round-off: the change no longer decreases but is below
         * 1e-9 of q (the iteration then cycles in its last bits: 9.25e-15 of 9.24e-3 on the
         * 5-sleeper track, found by the API torture test) */
        if (!s->ne || dq <= 1e-12 * qq || (it > 0 && dq >= 0.5 * dq_prev && dq <= 1e-9 * qq))
            break;   /* (linear: one solve without elements) */
        dq_prev = dq;
        if (it == maxit - 1)
            st = bl_ctx_error(s->ctx, BL_EDIVERGE, "static start: no fixed point after %d "
                              "iterations (change %g of %g)", maxit, dq, qq);
    }
    if (!st) {
        memcpy(qt, q, (size_t)n * sizeof(double));
        /* the load masses at their static positions, at rest */
        for (int i = 0; i < s->nl; i++) {
            const sim_load *L = &s->loads[i];
            sim_contact c;
            double u[3], ud[3], up[3];
            sim_load_where(L, r, L->p.x0, &c);
            sim_contact_field(r, &c, q, NULL, u, ud, up);
            double base = u[2];
            if (L->bu) {
                double *R = y + s->mbs->bodies[L->bu].iq;
                R[2] = base - (L->p.mass + L->p.osc_m) * L->p.g / L->kc;
                base = R[2];
            }
            if (L->bs) y[s->mbs->bodies[L->bs].iq + 2] = base - L->p.osc_m * L->p.g / L->p.osc_k;
        }
        bl_mbs_state_changed(s->mbs);
    }
    bl_free(s->ctx, Q0);
    return st;
}

/* ---- history ------------------------------------------------------------------------------ */

static int add_columns(bl_sim *s)
{
    bl_hist *h = s->hist;
    char nm[96];
    static const char *const pc[] = { "ux", "uy", "uz", "vx", "vy", "vz" };
    static const char *const pu[] = { "m", "m", "m", "m/s", "m/s", "m/s" };
    int c = bl_hist_column(h, "t", "s");
    if (c < 0) return c;
    s->col_t = c;
    for (int i = 0; i < s->np; i++) {
        const sim_probe *p = &s->probes[i];
        if (p->slot == -2) {                     /* a linear probe */
            for (int j = 0; j <= p->nval; j++) {
                if (j == p->nval && !p->vm) break;
                snprintf(nm, sizeof nm, "probes.%s.%s", p->name, j < p->nval ? p->label[j] : "vm");
                if ((c = bl_hist_column(h, nm, p->unit)) < 0) return c;
                if (j == 0) s->probes[i].col0 = c;
            }
            continue;
        }
        for (int d = 0; d < 6; d++) {
            snprintf(nm, sizeof nm, "probes.%s.%s", s->probes[i].name, pc[d]);
            if ((c = bl_hist_column(h, nm, pu[d])) < 0) return c;
            if (d == 0) s->probes[i].col0 = c;
        }
    }
    static const char *const lc[] = { "x", "force", "fx", "fy", "fz", "uz", "z_mass", "z_osc" };
    static const char *const lu[] = { "m", "N", "N", "N", "N", "m", "m", "m" };
    for (int i = 0; i < s->nl; i++)
        for (int d = 0; d < 8; d++) {
            snprintf(nm, sizeof nm, "loads.%d.%s", i + 1, lc[d]);
            if ((c = bl_hist_column(h, nm, lu[d])) < 0) return c;
            if (d == 0) s->loads[i].col0 = c;
        }
    static const char *const ec[] = { "energy.kinetic", "energy.strain", "energy.dissipated",
                                      "energy.work" };
    for (int d = 0; d < 4; d++) {
        if ((c = bl_hist_column(h, ec[d], "J")) < 0) return c;
        if (d == 0) s->col_e = c;
    }
    for (int i = 0; i < s->ne; i++)
        if (s->el[i].columns && (c = s->el[i].columns(s->el[i].self, s, h)) < 0) return c;
    s->cols_done = 1;
    return 0;
}

static int record(bl_sim *s)
{
    bl_hist *h = s->hist;
    int n = s->rows->ncols;
    if (bl_grow(s->ctx, (void **)&s->qh, &s->capq, h->nrow + 1, (size_t)n * sizeof(double),
                "modal coordinates of the history"))
        return BL_ENOMEM;
    int st = bl_hist_row(h);
    if (st < 0) return st;
    const double *qd, *q = bl_sim_q(s, &qd);
    memcpy(s->qh + (size_t)st * n, q, (size_t)n * sizeof(double));
    bl_hist_set(h, s->col_t, s->mbs->t);
    for (int i = 0; i < s->np; i++) {
        const sim_probe *p = &s->probes[i];
        if (p->slot == -2) {                      /* linear functionals of q */
            double v[16];
            for (int j = 0; j < p->nval; j++) {
                const double *cj = p->C + (size_t)j * n;
                double a = p->c0[j];
                for (int k = 0; k < n; k++) a += cj[k] * q[k];
                if (j < 16) v[j] = a;
                bl_hist_set(h, p->col0 + j, a);
            }
            if (p->vm) bl_hist_set(h, p->col0 + p->nval, bl_von_mises(v));
            continue;
        }
        if (s->probes[i].slot < 0) {              /* a point on a path */
            sim_contact c;
            double u[3], ud[3], up[3];
            sim_load_where(&s->probes[i].geo, s->rows, s->probes[i].x, &c);
            sim_contact_field(s->rows, &c, q, qd, u, ud, up);
            for (int d = 0; d < 3; d++) {
                bl_hist_set(h, s->probes[i].col0 + d, u[d]);
                bl_hist_set(h, s->probes[i].col0 + 3 + d, ud[d]);
            }
            continue;
        }
        const double *ph = s->rows->phi + 6 * (size_t)s->probes[i].slot * n;
        for (int d = 0; d < 3; d++) {
            double u = 0, v = 0;
            for (int k = 0; k < n; k++) u += ph[(size_t)d * n + k] * q[k], v += ph[(size_t)d * n + k] * qd[k];
            bl_hist_set(h, s->probes[i].col0 + d, u);
            bl_hist_set(h, s->probes[i].col0 + 3 + d, v);
        }
    }
    for (int i = 0; i < s->nl; i++) {
        const sim_load *L = &s->loads[i];
        double zb[4];
        body_z(s, L, s->mbs->y, zb);
        sim_eval e;
        sim_load_eval(s, L, s->mbs->t, q, qd, zb, &e);
        double v[8] = { e.sp, e.c.on ? -e.frail[2] : 0, e.frail[0], e.frail[1], e.frail[2], e.u[2],
                        zb[0], zb[2] };
        if (!e.c.on) v[2] = v[3] = v[4] = 0;
        for (int d = 0; d < 8; d++) bl_hist_set(h, L->col0 + d, v[d]);
    }
    double T, V;
    energy_now(s, &T, &V, NULL, NULL);
    bl_hist_set(h, s->col_e, T);
    bl_hist_set(h, s->col_e + 1, V);
    bl_hist_set(h, s->col_e + 2, s->diss);
    bl_hist_set(h, s->col_e + 3, s->work);
    for (int i = 0; i < s->ne; i++)
        if (s->el[i].record && (st = s->el[i].record(s->el[i].self, s, h))) return st;
    return 0;
}

/* ---- run ------------------------------------------------------------------------------------ */

int bl_sim_init(bl_sim *s, const bl_sim_opts *o)
{
    if (s->ready) return 0;
    bl_sim_opts op = { 0 };
    if (o) op = *o;
    int st = bl_mbs_init(s->mbs);
    if (!st) st = statics(s);
    for (int i = 0; i < s->ne && !st; i++)
        if (s->el[i].dt) {
            double rec = 0, mx = 0;
            char why[160];
            st = s->el[i].dt(s->el[i].self, s, &rec, &mx);
            snprintf(why, sizeof why, "%s contact", s->el[i].name ? s->el[i].name : "element");
            bl_sim_suggest_dt(s, rec, why);
            bl_sim_limit_dt(s, mx, why);
        }
    if (st) return st;
    double rec, mx;
    const char *why, *why_max;
    bl_sim_dt(s, &rec, &mx, &why, &why_max);
    if (op.dt < 0 || !isfinite(op.dt))
        return bl_ctx_error(s->ctx, BL_EINVAL, "dt = %g must be > 0", op.dt);
    if (op.dt == 0) op.dt = rec;
    else if (op.dt > 1.5 * rec && op.dt <= mx)
        snprintf(s->warning, sizeof s->warning, "dt = %.3g s is larger than the recommended %.3g s "
                 "(%s): stable, but the coupling is resolved coarsely", op.dt, rec, why);
    if (op.dt > mx)
        return bl_ctx_error(s->ctx, BL_EINVAL, "dt = %g s is too large: the explicit coupling is "
                            "stable only below %.3g s (%s); recommended %.3g s", op.dt, mx, why_max, rec);
    if (op.every < 0) return bl_ctx_error(s->ctx, BL_EINVAL, "every = %g must be >= 0", op.every);
    s->nevery = op.every > 0 ? (int)fmax(1, floor(op.every / op.dt + 0.5)) : 1;
    s->o = op;
    bl_ode_opts io = { 0 };
    io.method = BL_INT_ABM, io.order = 4, io.h = op.dt;
    if ((st = bl_mbs_set_integrator(s->mbs, &io))) return st;
    if (!s->cols_done && (st = add_columns(s))) return st;
    double T, V;
    energy_now(s, &T, &V, &s->prate_w, &s->prate_d);
    s->ready = 1;
    return record(s);
}

static int one_step(bl_sim *s)
{
    int st = bl_mbs_step(s->mbs, INFINITY);
    if (st) return st;
    s->nstep++;
    for (int i = 0; i < s->ne; i++)
        if (s->el[i].update && (st = s->el[i].update(s->el[i].self, s))) return st;
    double T, V, pw, pd, h = s->o.dt;
    energy_now(s, &T, &V, &pw, &pd);
    s->work += 0.5 * h * (pw + s->prate_w);
    s->diss += 0.5 * h * (pd + s->prate_d);
    s->prate_w = pw, s->prate_d = pd;
    if (s->nstep % s->nevery == 0) st = record(s);
    return st;
}

int bl_sim_step(bl_sim *s, int n)
{
    int st = s->ready ? 0 : bl_sim_init(s, &s->o);
    for (int i = 0; i < n && !st; i++) {
        st = one_step(s);
        if (!st) st = bl_ctx_check_interrupt(s->ctx, "simulation");
    }
    return st;
}

int bl_sim_run(bl_sim *s, double t_end)
{
    int st = s->ready ? 0 : bl_sim_init(s, &s->o);
    if (st) return st;
    double t0 = s->mbs->t, h = s->o.dt;
    if (!isfinite(t_end))
        return bl_ctx_error(s->ctx, BL_EINVAL, "run: t_end = %g s must be finite", t_end);
    double nd = floor((t_end - t0) / h + 0.5);
    if (nd <= 0) return 0;
    /* absurd step counts are refused before anything runs: the count, and the history they
     * would record against the memory budget (membudget.h) */
    if (nd > (double)INT_MAX)
        return bl_ctx_error(s->ctx, BL_EINVAL, "run: %.3g s in steps of dt = %.3g s are %.3g "
                            "steps, more than %d in one run: shorten the run (t_end / distance) "
                            "or run it in pieces", t_end - t0, h, nd, INT_MAX);
    double rows = s->hist->nrow + nd / s->nevery + 2;
    double bytes = rows * (s->hist->ncol + 1) * sizeof(double);
    const char *src = NULL;
    double budget = bl_mem_budget(&src);
    if (bytes > budget) {
        char need[32], have[32];
        bl_mem_format(bytes, need, sizeof need);
        bl_mem_format(budget, have, sizeof have);
        return bl_ctx_error(s->ctx, BL_ENOMEM, "run: the history of %.3g s would take %s (%.3g "
                            "rows of %d columns), more than the memory budget %s (%s): sample "
                            "less often (every = a larger interval), shorten the run, or raise "
                            "the budget (ballast.options{memory = ...} or BALLAST_MEMORY)",
                            t_end - t0, need, rows, s->hist->ncol, have, src ? src : "");
    }
    long n = (long)nd;
    char label[64];
    snprintf(label, sizeof label, "simulation %.3g s, %.3g m", t_end - t0,
             s->lead_speed * (t_end - t0));
    bl_progress p;
    int quiet = s->ctx->quiet;
    if (s->o.quiet) s->ctx->quiet = 1;
    bl_progress_begin(&p, s->ctx, NULL, label, (double)n * h, "s");
    for (long i = 0; i < n && !st; i++) {
        st = one_step(s);
        if (!st) st = bl_progress_update(&p, (double)(i + 1) * h);   /* also polls Ctrl-C */
    }
    bl_progress_end(&p);
    s->ctx->quiet = quiet;
    /* the last state (end or Ctrl-C) goes into the history even off the sampling grid */
    if ((!st || st == BL_EINTR) && s->hist->nrow &&
        s->hist->col[s->col_t][s->hist->nrow - 1] < s->mbs->t) {
        int sr = record(s);
        if (!st) st = sr;
    }
    return st;
}
