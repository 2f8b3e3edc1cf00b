/*
 * sim_direct.h -- the reference for the modal runs: moving forces over the FULL FE model,
 * integrated directly by Newmark's average-acceleration scheme on the assembled K, M (and
 * C) with one sparse Cholesky factorization of K + 4/dt^2 M + 2/dt C (Newmark 1959; Chopra,
 * Dynamics of Structures, 4th ed., Table 5.4.2).  No modes, no truncation: what the modal
 * reduction is checked against (tests) and what it saves (bench).  Constant moving forces
 * only (the loads' force field; masses and oscillators are the modal path's).  Starts from
 * the static solution under the initial forces, at rest, like bl_sim.  The same history
 * column names as bl_sim (probes.<name>.ux ... vz, loads.<k>.x, force, fx, fy, fz, uz).
 */
#ifndef BL_SIM_DIRECT_H
#define BL_SIM_DIRECT_H

#include "hist.h"
#include "model.h"
#include "sim.h"

typedef struct bl_direct bl_direct;

/* Assemble K, M (and C when damping != 0) of `model` (borrowed, must outlive the object).
 * *out owned by the caller.  Errors: assembly failures, an unsupported model. */
int bl_direct_new(bl_ctx *ctx, const bl_model *model, int damping, bl_direct **out);
void bl_direct_free(bl_direct **d);
/* A moving force; l->path holds MODEL node indices (0-based) here.  mass/oscillator must be 0
 * (BL_EUNSUP).  Returns the load index or a status. */
int bl_direct_add_load(bl_direct *d, const bl_sim_load *l);
/* A probe at model node `node`. */
int bl_direct_add_probe(bl_direct *d, const char *name, int node);
/* Static start (first call) and Newmark steps to t_end; o->dt > 0 required (no coupling
 * limits here), o->every as in bl_sim.  Progress bar; BL_EINTR on Ctrl-C (history kept). */
int bl_direct_run(bl_direct *d, const bl_sim_opts *o, double t_end);
double bl_direct_time(const bl_direct *d);
const bl_hist *bl_direct_history(const bl_direct *d);

#endif
