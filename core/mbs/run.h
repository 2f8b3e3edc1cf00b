/*
 * run.h -- advance a multibody system to an end time while recording its history
 * (System:run in the Lua binding, which only translates the arguments and this history).
 *
 * A history row holds, at one recorded time: the top columns (t, kinetic, potential,
 * energy = kinetic + potential, constraint violation), then for every body 1..nbody
 * (ground excluded) its frame position, velocity and global angular velocity, then for
 * every probe (a marker) its global position and its displacement from the position at
 * the start of the run.  Column names are the bl_mbs_hist_*_cols tables below.
 */
#ifndef BL_MBS_RUN_H
#define BL_MBS_RUN_H

#include "mbs.h"

enum { BL_MBS_HIST_NTOP = 5, BL_MBS_HIST_NBODY = 9, BL_MBS_HIST_NPROBE = 6 };

/* "t", "kinetic", "potential", "energy", "violation" (NULL-terminated) */
extern const char *const bl_mbs_hist_top_cols[];
/* "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz" */
extern const char *const bl_mbs_hist_body_cols[];
/* "x", "y", "z", "ux", "uy", "uz" */
extern const char *const bl_mbs_hist_probe_cols[];

typedef struct bl_mbs_hist {
    bl_ctx *ctx;
    int nbody;               /* bodies recorded: 1..nbody (the system's nb - 1) */
    int nprobe;
    int stride;              /* doubles per row: NTOP + NBODY nbody + NPROBE nprobe */
    int nrow, caprow;
    double *v;               /* [nrow][stride] */
    double *r0;              /* [nprobe][3] probe positions at the start of the run */
} bl_mbs_hist;

/* Row r of h: top columns at [0, NTOP), body b (1-based) at bl_mbs_hist_body(h, r, b),
 * probe k (0-based) at bl_mbs_hist_probe(h, r, k). */
static inline const double *bl_mbs_hist_row(const bl_mbs_hist *h, int r)
{
    return h->v + (size_t)r * (size_t)h->stride;
}
static inline const double *bl_mbs_hist_body(const bl_mbs_hist *h, int r, int b)
{
    return bl_mbs_hist_row(h, r) + BL_MBS_HIST_NTOP + (size_t)(b - 1) * BL_MBS_HIST_NBODY;
}
static inline const double *bl_mbs_hist_probe(const bl_mbs_hist *h, int r, int k)
{
    return bl_mbs_hist_row(h, r) + BL_MBS_HIST_NTOP + (size_t)h->nbody * BL_MBS_HIST_NBODY +
           (size_t)k * BL_MBS_HIST_NPROBE;
}

typedef struct bl_mbs_run_opts {
    double t_end;            /* > current time */
    double every;            /* record interval [s]; 0: every integrator step */
    int progress;            /* progress bar on stderr (0: none, as if the context were quiet) */
    const bl_marker *probes; /* [nprobe] markers to record (may be NULL when nprobe = 0) */
    int nprobe;
} bl_mbs_run_opts;

/* Initialize s if needed and advance it to o->t_end, recording the start row, then a row at
 * every multiple of o->every past the start (the steps are cut there; t_end is recorded only
 * when it is one) or, with every = 0, after every integrator step.  *out (owned by the caller, bl_mbs_hist_free) is set even when the run
 * fails (divergence, a failing force element, BL_EINTR from Ctrl-C): it then holds the rows
 * up to the last good step, where the state of s stays.  Returns 0 or a status. */
int bl_mbs_run(bl_mbs *s, const bl_mbs_run_opts *o, bl_mbs_hist **out);
void bl_mbs_hist_free(bl_mbs_hist **h);

#endif
