/*
 * sim_direct.c -- moving forces over the full FE model by Newmark's average-acceleration
 * scheme (sim_direct.h): one CHOLMOD factorization of K_eff = K + a0 M + a1 C, then per step
 *   K_eff u_{n+1} = F_{n+1} + M (a0 u_n + a2 v_n + a_n) + C (a1 u_n + v_n),
 *   a_{n+1} = a0 (u_{n+1} - u_n) - a2 v_n - a_n,  v_{n+1} = v_n + dt/2 (a_n + a_{n+1}),
 * a0 = 4/dt^2, a1 = 2/dt, a2 = 4/dt (gamma = 1/2, beta = 1/4: unconditionally stable, second
 * order, no numerical damping; Chopra, Dynamics of Structures, Table 5.4.2).  The nodal forces
 * of a load are the consistent loads of the beam's Hermite functions (sim_load.c), mapped to
 * the model's equations.
 */
#include "sim_direct.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "membudget.h"
#include "progress.h"
#include "sim_internal.h"

struct bl_direct {
    bl_ctx *ctx;
    const bl_model *model;
    bl_assembly *a;
    int damping, n;
    cholmod_factor *L;
    double hfac;              /* dt of the factorization */
    bl_modes_rows geo;        /* x and ndof of the path nodes (no phi): for sim_load_where */
    int ng, capg;
    int nl, capl;
    sim_load *loads;
    int np, capp;
    int *pnode;
    char (*pname)[64];
    bl_hist *hist;
    double t;
    long nstep;
    int started;
    cholmod_dense *u, *v, *acc, *rhs, *w, *X, *Y, *E;
    int col_t, *pcol, *lcol;
};

int bl_direct_new(bl_ctx *ctx, const bl_model *model, int damping, bl_direct **out)
{
    *out = NULL;
    bl_direct *d = bl_calloc(ctx, 1, sizeof *d);
    if (!d) return BL_ENOMEM;
    d->ctx = ctx, d->model = model, d->damping = damping;
    int st = bl_assembly_new(ctx, model, &d->a);
    if (!st) st = bl_assembly_build(d->a, BL_ASM_K | BL_ASM_M | (damping ? BL_ASM_C : 0));
    if (!st) st = bl_hist_new(ctx, &d->hist);
    if (st) {
        bl_direct_free(&d);
        return st;
    }
    d->n = d->a->dof->neq;
    *out = d;
    return 0;
}

void bl_direct_free(bl_direct **pd)
{
    if (!pd || !*pd) return;
    bl_direct *d = *pd;
    bl_ctx *c = d->ctx;
    if (d->a) {
        cholmod_common *cc = &d->a->cc;
        cholmod_free_factor(&d->L, cc);
        cholmod_dense **v[] = { &d->u, &d->v, &d->acc, &d->rhs, &d->w, &d->X, &d->Y, &d->E };
        for (int i = 0; i < 8; i++) cholmod_free_dense(v[i], cc);
    }
    bl_assembly_free(&d->a);
    for (int i = 0; i < d->nl; i++) bl_free(c, d->loads[i].path), bl_free(c, d->loads[i].scum);
    bl_free(c, d->loads);
    bl_free(c, d->geo.x), bl_free(c, d->geo.ndof), bl_free(c, d->geo.node);
    bl_free(c, d->pnode), bl_free(c, d->pname), bl_free(c, d->pcol), bl_free(c, d->lcol);
    bl_hist_free(&d->hist);
    bl_free(c, d);
    *pd = NULL;
}

double bl_direct_time(const bl_direct *d) { return d->t; }
const bl_hist *bl_direct_history(const bl_direct *d) { return d->hist; }

/* A load refused after its arrays were allocated is not counted (nl): free them (found by
 * test_fault_inject; the coincident-nodes error leaked them too). */
static int direct_load_abort(bl_direct *d, sim_load *L, int st)
{
    bl_free(d->ctx, L->path), bl_free(d->ctx, L->scum);
    L->path = NULL, L->scum = NULL;
    return st;
}

int bl_direct_add_load(bl_direct *d, const bl_sim_load *l)
{
    bl_ctx *c = d->ctx;
    int k = d->nl + 1;
    if (d->started) return bl_ctx_error(c, BL_ESTATE, "loads[%d]: add loads before the run", k);
    if (l->mass > 0 || l->osc_m > 0)
        return bl_ctx_error(c, BL_EUNSUP, "loads[%d]: the direct full-FE run takes constant moving "
                            "forces only (mass and oscillator loads need the modal run)", k);
    if (l->npath < 2) return bl_ctx_error(c, BL_EINVAL, "loads[%d].path: needs at least 2 nodes", k);
    const bl_dofmap *dm = d->a->dof;
    int need = d->ng + l->npath;
    if (bl_grow(c, (void **)&d->geo.x, &d->capg, need, 3 * sizeof(double), "load paths"))
        return BL_ENOMEM;
    /* (the old blocks stay owned when a realloc fails: p = realloc(p) lost them) */
    int *gn = bl_realloc(c, d->geo.node, (size_t)d->capg * sizeof(int));
    if (!gn) return BL_ENOMEM;
    d->geo.node = gn;
    unsigned char *gd = bl_realloc(c, d->geo.ndof, (size_t)d->capg);
    if (!gd) return BL_ENOMEM;
    d->geo.ndof = gd;
    bl_sim_load cp = *l;
    int *slots = bl_malloc(c, (size_t)l->npath * sizeof(int));
    if (!slots) return BL_ENOMEM;
    for (int i = 0; i < l->npath; i++) {
        int nd = l->path[i];
        if (nd < 0 || nd >= d->model->nnodes) {
            bl_free(c, slots);
            return bl_ctx_error(c, BL_EINVAL, "loads[%d].path[%d]: node %d out of range", k, i + 1, nd + 1);
        }
        int g = d->ng + i;
        memcpy(d->geo.x + 3 * g, d->model->x + 3 * (size_t)nd, 3 * sizeof(double));
        d->geo.node[g] = nd;
        d->geo.ndof[g] = dm->ndof ? dm->ndof[nd] : 6;
        slots[i] = g;
    }
    d->ng = need;
    d->geo.nnodes = d->ng;
    cp.path = slots;
    if (bl_grow(c, (void **)&d->loads, &d->capl, d->nl + 1, sizeof *d->loads, "loads")) {
        bl_free(c, slots);
        return BL_ENOMEM;
    }
    sim_load *L = &d->loads[d->nl];
    memset(L, 0, sizeof *L);
    L->p = cp, L->npath = l->npath, L->path = slots;
    L->scum = bl_malloc(c, (size_t)l->npath * sizeof(double));
    if (!L->scum) return direct_load_abort(d, L, BL_ENOMEM);
    L->scum[0] = 0;
    for (int i = 1; i < l->npath; i++) {
        const double *a = d->geo.x + 3 * slots[i - 1], *b = d->geo.x + 3 * slots[i];
        L->scum[i] = L->scum[i - 1] + sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                           (b[2] - a[2]) * (b[2] - a[2]));
        if (!(L->scum[i] > L->scum[i - 1]))
            return direct_load_abort(d, L, bl_ctx_error(c, BL_EINVAL, "loads[%d].path[%d] and "
                                                        "[%d] coincide", k, i, i + 1));
    }
    L->len = L->scum[l->npath - 1];
    return d->nl++;
}

int bl_direct_add_probe(bl_direct *d, const char *name, int node)
{
    bl_ctx *c = d->ctx;
    if (node < 0 || node >= d->model->nnodes)
        return bl_ctx_error(c, BL_EINVAL, "probes.%s: node %d out of range", name, node + 1);
    int cap = d->capp;
    if (bl_grow(c, (void **)&d->pnode, &d->capp, d->np + 1, sizeof(int), "probes")) return BL_ENOMEM;
    if (d->capp != cap) {
        void *p = bl_realloc(c, d->pname, (size_t)d->capp * sizeof *d->pname);
        if (!p) return BL_ENOMEM;
        d->pname = p;
    }
    d->pnode[d->np] = node;
    snprintf(d->pname[d->np], sizeof d->pname[0], "%s", name);
    return d->np++;
}

/* global load vector at time t into f (neq) */
static void force_at(bl_direct *d, double t, double *f)
{
    const bl_dofmap *dm = d->a->dof;
    memset(f, 0, (size_t)d->n * sizeof(double));
    for (int i = 0; i < d->nl; i++) {
        const sim_load *L = &d->loads[i];
        sim_contact c;
        if (!sim_load_where(L, &d->geo, L->p.x0 + L->p.speed * t, &c)) continue;
        for (int side = 0; side < 2; side++) {
            const double *C = side ? c.Cb : c.Ca;
            int nd = d->geo.node[side ? c.b : c.a];
            for (int k = 0; k < 6; k++) {
                int e = dm->eq[6 * (size_t)nd + k];
                if (e < 0) continue;
                f[e] += C[k] * L->p.force[0] + C[6 + k] * L->p.force[1] + C[12 + k] * L->p.force[2];
            }
        }
    }
}

static int columns(bl_direct *d)
{
    bl_hist *h = d->hist;
    static const char *const pc[] = { "ux", "uy", "uz", "vx", "vy", "vz" };
    static const char *const pu[] = { "m", "m", "m", "m/s", "m/s", "m/s" };
    static const char *const lc[] = { "x", "force", "fx", "fy", "fz", "uz" };
    static const char *const lu[] = { "m", "N", "N", "N", "N", "m" };
    char nm[96];
    if ((d->col_t = bl_hist_column(h, "t", "s")) < 0) return d->col_t;
    d->pcol = bl_calloc(d->ctx, (size_t)d->np + 1, sizeof(int));
    d->lcol = bl_calloc(d->ctx, (size_t)d->nl + 1, sizeof(int));
    if (!d->pcol || !d->lcol) return BL_ENOMEM;
    for (int i = 0; i < d->np; i++)
        for (int k = 0; k < 6; k++) {
            snprintf(nm, sizeof nm, "probes.%s.%s", d->pname[i], pc[k]);
            int c = bl_hist_column(h, nm, pu[k]);
            if (c < 0) return c;
            if (!k) d->pcol[i] = c;
        }
    for (int i = 0; i < d->nl; i++)
        for (int k = 0; k < 6; k++) {
            snprintf(nm, sizeof nm, "loads.%d.%s", i + 1, lc[k]);
            int c = bl_hist_column(h, nm, lu[k]);
            if (c < 0) return c;
            if (!k) d->lcol[i] = c;
        }
    return 0;
}

static int record(bl_direct *d)
{
    bl_hist *h = d->hist;
    int st = bl_hist_row(h);
    if (st < 0) return st;
    const bl_dofmap *dm = d->a->dof;
    const double *u = d->u->x, *v = d->v->x;
    bl_hist_set(h, d->col_t, d->t);
    for (int i = 0; i < d->np; i++)
        for (int k = 0; k < 3; k++) {
            int e = dm->eq[6 * (size_t)d->pnode[i] + k];
            bl_hist_set(h, d->pcol[i] + k, e >= 0 ? u[e] : 0);
            bl_hist_set(h, d->pcol[i] + 3 + k, e >= 0 ? v[e] : 0);
        }
    for (int i = 0; i < d->nl; i++) {
        const sim_load *L = &d->loads[i];
        sim_contact c;
        double sp = L->p.x0 + L->p.speed * d->t, w = 0;
        int on = sim_load_where(L, &d->geo, sp, &c);
        for (int side = 0; on && side < 2; side++) {
            const double *C = side ? c.Cb : c.Ca;
            int nd = d->geo.node[side ? c.b : c.a];
            for (int k = 0; k < 6; k++) {
                int e = dm->eq[6 * (size_t)nd + k];
                if (e >= 0) w += C[12 + k] * u[e];
            }
        }
        double vals[6] = { sp, on ? -L->p.force[2] : 0, on ? L->p.force[0] : 0,
                           on ? L->p.force[1] : 0, on ? L->p.force[2] : 0, w };
        for (int k = 0; k < 6; k++) bl_hist_set(h, d->lcol[i] + k, vals[k]);
    }
    return 0;
}

/* A CHOLMOD failure in words: out of memory is BL_ENOMEM (found by test_fault_inject: it was
 * reported as a singular matrix or a divergence), the rest `st` with `what`. */
static int cm_fail(bl_direct *d, int st, const char *what)
{
    const cholmod_common *cc = &d->a->cc;
    if (cc->status == CHOLMOD_OUT_OF_MEMORY || cc->status == CHOLMOD_TOO_LARGE)
        return bl_ctx_error(d->ctx, BL_ENOMEM, "direct run: out of memory in %s", what);
    return bl_ctx_error(d->ctx, st, "direct run: %s failed (%s)", what, bl_cholmod_why(cc));
}

/* factor K + a0 M + a1 C for step h */
static int factor(bl_direct *d, double h)
{
    cholmod_common *cc = &d->a->cc;
    double a0[2] = { 4 / (h * h), 0 }, one[2] = { 1, 0 }, a1[2] = { 2 / h, 0 };
    cholmod_sparse *A = cholmod_add(d->a->K, d->a->M, one, a0, 1, 1, cc);
    if (A && d->damping && d->a->C) {
        cholmod_sparse *B = cholmod_add(A, d->a->C, one, a1, 1, 1, cc);
        cholmod_free_sparse(&A, cc);
        A = B;
    }
    if (!A) return cm_fail(d, BL_ENOMEM, "forming K + 4/dt^2 M");
    cholmod_free_factor(&d->L, cc);
    d->L = cholmod_analyze(A, cc);
    int ok = d->L && cholmod_factorize(A, d->L, cc) && cc->status == CHOLMOD_OK;
    cholmod_free_sparse(&A, cc);
    if (!ok && cc->status < CHOLMOD_OK) return cm_fail(d, BL_ENOMEM, "the factorization");
    if (!ok) return bl_ctx_error(d->ctx, BL_ESINGULAR, "direct run: K + 4/dt^2 M is not positive "
                                 "definite (CHOLMOD status %d)", cc->status);
    d->hfac = h;
    return 0;
}

/* static start: K u = F(0), v = a = 0 */
static int start(bl_direct *d)
{
    cholmod_common *cc = &d->a->cc;
    size_t n = (size_t)d->n;
    cholmod_dense **v[] = { &d->u, &d->v, &d->acc, &d->rhs, &d->w };
    for (int i = 0; i < 5; i++)
        if (!(*v[i] = cholmod_zeros(n, 1, CHOLMOD_REAL, cc)))
            return cm_fail(d, BL_ENOMEM, "the state vectors");
    force_at(d, 0, d->rhs->x);
    cholmod_factor *L = cholmod_analyze(d->a->K, cc);
    int ok = L && cholmod_factorize(d->a->K, L, cc) && cc->status == CHOLMOD_OK;
    if (ok) ok = cholmod_solve2(CHOLMOD_A, L, d->rhs, NULL, &d->X, NULL, &d->Y, &d->E, cc);
    cholmod_free_factor(&L, cc);
    if (!ok && cc->status < CHOLMOD_OK) return cm_fail(d, BL_ENOMEM, "the static start");
    if (!ok) return bl_ctx_error(d->ctx, BL_ESINGULAR, "direct run: static start failed "
                                 "(K singular: is the model supported?)");
    memcpy(d->u->x, d->X->x, n * sizeof(double));
    int st = columns(d);
    if (!st) st = record(d);
    d->started = 1;
    return st;
}

static int step(bl_direct *d, double h)
{
    cholmod_common *cc = &d->a->cc;
    int n = d->n;
    double *u = d->u->x, *v = d->v->x, *a = d->acc->x, *w = d->w->x, *r = d->rhs->x;
    double a0 = 4 / (h * h), a1 = 2 / h, a2 = 4 / h;
    double one[2] = { 1, 0 };
    force_at(d, d->t + h, r);
    for (int i = 0; i < n; i++) w[i] = a0 * u[i] + a2 * v[i] + a[i];
    cholmod_sdmult(d->a->M, 0, one, one, d->w, d->rhs, cc);
    if (d->damping && d->a->C) {
        for (int i = 0; i < n; i++) w[i] = a1 * u[i] + v[i];
        cholmod_sdmult(d->a->C, 0, one, one, d->w, d->rhs, cc);
    }
    if (!cholmod_solve2(CHOLMOD_A, d->L, d->rhs, NULL, &d->X, NULL, &d->Y, &d->E, cc)) {
        char what[64];
        snprintf(what, sizeof what, "the solve at t = %g s", d->t);
        return cm_fail(d, BL_EDIVERGE, what);
    }
    const double *x = d->X->x;
    for (int i = 0; i < n; i++) {
        double an = a0 * (x[i] - u[i]) - a2 * v[i] - a[i];
        v[i] += 0.5 * h * (a[i] + an);
        a[i] = an, u[i] = x[i];
    }
    d->t += h;
    d->nstep++;
    return 0;
}

int bl_direct_run(bl_direct *d, const bl_sim_opts *o, double t_end)
{
    if (!(o->dt > 0)) return bl_ctx_error(d->ctx, BL_EINVAL, "dt = %g must be > 0", o->dt);
    int st = d->started ? 0 : start(d);
    if (!st && d->hfac != o->dt) st = factor(d, o->dt);
    if (st) return st;
    int every = o->every > 0 ? (int)fmax(1, floor(o->every / o->dt + 0.5)) : 1;
    if (!isfinite(t_end))
        return bl_ctx_error(d->ctx, BL_EINVAL, "direct run: t_end = %g s must be finite", t_end);
    double nd = floor((t_end - d->t) / o->dt + 0.5);
    if (nd > (double)INT_MAX)   /* as bl_sim_run: refused, not a double -> long overflow */
        return bl_ctx_error(d->ctx, BL_EINVAL, "direct run: %.3g s in steps of dt = %.3g s are "
                            "%.3g steps, more than %d in one run", t_end - d->t, o->dt, nd,
                            INT_MAX);
    long n = nd > 0 ? (long)nd : 0;
    double bytes = (d->hist->nrow + nd / every + 2) * (d->hist->ncol + 1) * sizeof(double);
    const char *src = NULL;
    double budget = bl_mem_budget(&src);
    if (bytes > budget) {   /* as bl_sim_run */
        char need[32], have[32];
        bl_mem_format(bytes, need, sizeof need);
        bl_mem_format(budget, have, sizeof have);
        return bl_ctx_error(d->ctx, BL_ENOMEM, "direct run: the history would take %s, more "
                            "than the memory budget %s (%s): sample less often (every = a "
                            "larger interval), shorten the run, or raise the budget", need, have,
                            src ? src : "");
    }
    bl_progress p;
    int quiet = d->ctx->quiet;
    if (o->quiet) d->ctx->quiet = 1;
    bl_progress_begin(&p, d->ctx, NULL, "direct full-FE Newmark", (double)n * o->dt, "s");
    for (long i = 0; i < n && !st; i++) {
        st = step(d, o->dt);
        if (!st && d->nstep % every == 0) st = record(d);
        if (!st) st = bl_progress_update(&p, (double)(i + 1) * o->dt);
    }
    bl_progress_end(&p);
    d->ctx->quiet = quiet;
    /* the last state (end or Ctrl-C) is recorded even off the sampling grid, as bl_sim does */
    if ((!st || st == BL_EINTR) && d->hist->nrow && d->hist->col[d->col_t][d->hist->nrow - 1] < d->t) {
        int sr = record(d);
        if (!st) st = sr;
    }
    return st;
}
