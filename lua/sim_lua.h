/*
 * sim_lua.h -- private to the ballast.simulation binding (l_sim.c, l_sim_wheelset.c).
 */
#ifndef BL_SIM_LUA_H
#define BL_SIM_LUA_H

#include "bl_lua.h"
#include "sim.h"

struct bl_direct;
struct bl_model;
struct bl_modes;
struct bl_field_basis;
typedef struct lsim {
    bl_sim *s;               /* modal run, or */
    struct bl_direct *d;     /* method = "direct" */
    bl_sim_opts o;           /* direct: dt, every, quiet */
    double t_end;            /* from t_end or distance (< 0: none) */
#define BL_LSIM_MAXWS 64
    struct bl_wheeltrack *wt[BL_LSIM_MAXWS];  /* the wheelsets' elements (owned by the run) */
    int nwt;
    int nreported[BL_LSIM_MAXWS];             /* contact events already printed */
    /* results (l_sim_field.c): the model and modes of the run (kept alive by user value 2
     * of the Simulation userdata), the field basis and the gravity state, made on demand */
    struct bl_model *model;
    struct bl_modes *modes;
    struct bl_field_basis *fb;
    double *ug;              /* [6*nnodes] static displacements under self-weight, or NULL */
} lsim;

/* a probe of ballast.simulation: a model node (n = 0, first = its slot) or a point at x along
 * n path slots; a stress probe (nf > 0) at model node `node` of part `part` */
typedef struct lprobe {
    const char *name;
    int first, n;
    double x;
    int node;                /* 0-based model node of a stress probe */
    const char *part;        /* its part (NULL: all hexes) */
    int nf, comp[16];        /* requested components (BL_FC_*), vm */
    int vm, total;
} lprobe;

/* The stress probes among pr[0..np-1] (nf > 0): modal stress shapes of their nodes, one
 * linear probe each (l_sim_field.c).  Raises on bad fields; returns 0 or a status. */
int bl_lua_sim_stress_probes(lua_State *L, lsim *u, const lprobe *pr, int np);
/* Read the stress keys (part, field, total) of probe table t into p (node already set);
 * returns 1 when it is a stress probe. */
int bl_lua_sim_read_stress_probe(lua_State *L, int t, const char *fn, struct bl_model *m,
                                 lprobe *p);
/* Put the result methods (field, fields, write_pvd, animate) bound to the Simulation at
 * simidx into the table at the top of the stack. */
void bl_lua_sim_hist_methods(lua_State *L, int simidx);
/* Free the results' caches of u (at __gc). */
void bl_lua_sim_results_free(lua_State *L, lsim *u);
/* The Model and Modes the Simulation at simidx was made of (its user value 2 keeps them from
 * the collector) are still alive: an explicit __gc of either raises "attempt to use a freed
 * ballast.Model" here instead of letting the results read freed memory. */
void bl_lua_sim_check_deps(lua_State *L, int simidx, const lsim *u);
/* The wheelsets' Profiles (user value 1) are alive: the run evaluates them. */
void bl_lua_sim_check_profiles(lua_State *L, int simidx);
/* The ballast.Field class (one recovered frame). */
void bl_lua_open_sim_field(lua_State *L);

/* After a run: print the new contact events of every wheelset to stderr ("wheelset 'W':
 * right wheel lost contact at t = .. s, x = .. m") and put all of them, as text, in
 * h.wheelsets[k].events of the history table at index h. */
void bl_lua_sim_events(lua_State *L, lsim *u, int h);

/* growing list of model node indices (0-based) in Lua-owned blocks kept in table `keep` */
typedef struct lsim_nodes {
    int *v;
    int n, cap;
    int keep, nkeep;         /* stack index of the keep-alive table, entries in it */
} lsim_nodes;

/* wheelsets = {...} of ballast.simulation (table at index 1): adds one wheel/rail element per
 * wheelset; rails[s] = {first slot, count} of the right (0) and left (1) rail.  Returns 0 or
 * a status with the message in the context (raises itself for bad fields). */
int bl_lua_sim_wheelsets(lua_State *L, lsim *u, int rails[2][2]);

/* history:plot{} (l_sim_plot.c); upvalue 1 = the Simulation */
int bl_lua_sim_hist_plot(lua_State *L);

void bl_lua_open_sim(lua_State *L);

#endif
