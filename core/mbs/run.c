/*
 * run.c -- the run loop of a multibody system and its history (run.h): steps cut at the
 * recording times, a progress bar polling Ctrl-C, the rows kept up to a failure.
 */
#include "run.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#include "membudget.h"
#include "progress.h"

const char *const bl_mbs_hist_top_cols[] = { "t", "kinetic", "potential", "energy",
                                             "violation", NULL };
const char *const bl_mbs_hist_body_cols[] = { "x",  "y",  "z",  "vx", "vy",
                                              "vz", "wx", "wy", "wz", NULL };
const char *const bl_mbs_hist_probe_cols[] = { "x", "y", "z", "ux", "uy", "uz", NULL };

void bl_mbs_hist_free(bl_mbs_hist **ph)
{
    if (!ph || !*ph) return;
    bl_mbs_hist *h = *ph;
    bl_free(h->ctx, h->v);
    bl_free(h->ctx, h->r0);
    bl_free(h->ctx, h);
    *ph = NULL;
}

/* Append the row of the current state. */
static int record(bl_mbs *s, bl_mbs_hist *h, const bl_marker *probes)
{
    int st = bl_grow(h->ctx, (void **)&h->v, &h->caprow, h->nrow + 1,
                     (size_t)h->stride * sizeof(double), "run history rows");
    if (st) return st;
    double *row = h->v + (size_t)h->nrow * (size_t)h->stride, K, V;
    bl_mbs_energy(s, &K, &V);
    row[0] = s->t;
    row[1] = K;
    row[2] = V;
    row[3] = K + V;
    row[4] = bl_mbs_violation(s);
    double *p = row + BL_MBS_HIST_NTOP;
    for (int b = 1; b <= h->nbody; b++, p += BL_MBS_HIST_NBODY) {
        double R[3], Rd[3], w[3];
        bl_mbs_body_state(s, b, R, NULL, Rd, w);
        const double vals[BL_MBS_HIST_NBODY] = { R[0],  R[1],  R[2], Rd[0], Rd[1],
                                                 Rd[2], w[0], w[1], w[2] };
        memcpy(p, vals, sizeof vals);
    }
    for (int k = 0; k < h->nprobe; k++, p += BL_MBS_HIST_NPROBE) {
        double r[3], rd[3];
        const double *r0 = h->r0 + 3 * k;
        bl_mbs_marker_state(s, &probes[k], r, rd);
        const double vals[BL_MBS_HIST_NPROBE] = { r[0],         r[1],         r[2],
                                                  r[0] - r0[0], r[1] - r0[1], r[2] - r0[2] };
        memcpy(p, vals, sizeof vals);
    }
    h->nrow++;
    return 0;
}

static int hist_new(bl_mbs *s, const bl_mbs_run_opts *o, bl_mbs_hist **out)
{
    bl_mbs_hist *h = bl_calloc(s->ctx, 1, sizeof *h);
    if (!h) return BL_ENOMEM;
    *out = h;
    h->ctx = s->ctx;
    h->nbody = s->nb - 1;
    h->nprobe = o->nprobe;
    h->stride = BL_MBS_HIST_NTOP + BL_MBS_HIST_NBODY * h->nbody + BL_MBS_HIST_NPROBE * h->nprobe;
    h->r0 = bl_calloc(s->ctx, (size_t)(o->nprobe > 0 ? o->nprobe : 1), 3 * sizeof(double));
    if (!h->r0) return BL_ENOMEM;
    for (int k = 0; k < o->nprobe; k++) {
        double rd[3];
        int st = bl_mbs_marker_state(s, &o->probes[k], h->r0 + 3 * k, rd);
        if (st) return st;
    }
    return 0;
}

/* Absurd runs are refused before they start: a non-finite span, more fixed steps or history
 * rows than an int counts, a history beyond the memory budget (membudget.h).  With every = 0
 * an adaptive integrator's row count is unknown beforehand: the rows then grow until the
 * allocation fails (BL_ENOMEM, the rows so far kept). */
static int check_size(bl_mbs *s, const bl_mbs_run_opts *o, double span)
{
    if (!isfinite(span))
        return bl_ctx_error(s->ctx, BL_EINVAL, "run: t_end = %g s must be finite", o->t_end);
    int fixed = s->oopts.method == BL_INT_ABM || s->oopts.method == BL_INT_RK4;
    double h = s->oopts.h, steps = fixed && h > 0 ? span / h : 0;
    if (steps > (double)INT_MAX)
        return bl_ctx_error(s->ctx, BL_EINVAL, "run: %.3g s in steps of h = %.3g s are %.3g steps, "
                            "more than %d in one run: shorten the run or run it in pieces",
                            span, h, steps, INT_MAX);
    double rows = o->every > 0 ? span / o->every : steps;
    if (rows > (double)INT_MAX)
        return bl_ctx_error(s->ctx, BL_EINVAL, "run: %.3g history rows (every = %g s over %.3g s) "
                            "are more than %d: record less often (a larger every)", rows,
                            o->every, span, INT_MAX);
    double bytes = (rows + 2) * sizeof(double) *
                   (BL_MBS_HIST_NTOP + BL_MBS_HIST_NBODY * (s->nb - 1) +
                    BL_MBS_HIST_NPROBE * o->nprobe);
    const char *src = NULL;
    double budget = bl_mem_budget(&src);
    if (bytes > budget) {
        char need[32], have[32];
        bl_mem_format(bytes, need, sizeof need);
        bl_mem_format(budget, have, sizeof have);
        return bl_ctx_error(s->ctx, BL_ENOMEM, "run: the history would take %s (%.3g rows), more "
                            "than the memory budget %s (%s): record less often (every = a larger "
                            "interval), shorten the run, or raise the budget", need, rows, have,
                            src ? src : "");
    }
    return BL_OK;
}

int bl_mbs_run(bl_mbs *s, const bl_mbs_run_opts *o, bl_mbs_hist **out)
{
    *out = NULL;
    int st = bl_mbs_init(s);
    if (st) return st;
    double t0 = s->t, tend = o->t_end, every = o->every;
    if (!(tend > t0))
        return bl_ctx_error(s->ctx, BL_EINVAL, "end time %g s is not after the current time %g s",
                            tend, t0);
    if (!(every >= 0))
        return bl_ctx_error(s->ctx, BL_EINVAL, "record interval %g s must be >= 0", every);
    if (o->nprobe < 0 || (o->nprobe > 0 && !o->probes))
        return bl_ctx_error(s->ctx, BL_EINVAL, "bad probe list (%d probes)", o->nprobe);
    if ((st = check_size(s, o, tend - t0))) return st;
    if ((st = hist_new(s, o, out))) return st;
    bl_mbs_hist *h = *out;
    if ((st = record(s, h, o->probes))) return st;
    bl_ctx *c = s->ctx;
    int quiet = c->quiet;
    if (!o->progress) c->quiet = 1;
    bl_progress p;
    bl_progress_begin(&p, c, NULL, "mbs run", tend - t0, "s");
    /* times within 1e-12 relative of a target count as reached (no sliver steps) */
    double tnext = every > 0 ? t0 + every : tend;
    while (s->t < tend - 1e-12 * fmax(1.0, fabs(tend))) {
        double stop = fmin(tnext, tend);
        st = bl_mbs_step(s, stop);
        if (st) break;
        if (every == 0 || s->t >= tnext - 1e-12 * fmax(1.0, fabs(tnext))) {
            if ((st = record(s, h, o->probes))) break;
            if (every > 0)
                while (tnext <= s->t + 1e-12 * fmax(1.0, fabs(tnext))) tnext += every;
        }
        if ((st = bl_progress_update(&p, s->t - t0))) break;
    }
    bl_progress_end(&p);
    c->quiet = quiet;
    return st;
}
