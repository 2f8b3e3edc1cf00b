/*
 * sim_lua.h -- private to the ballast.simulation binding (l_sim.c, l_sim_wheelset.c).
 */
#ifndef BL_SIM_LUA_H
#define BL_SIM_LUA_H

#include "bl_lua.h"
#include "sim.h"

struct bl_direct;
typedef struct lsim {
    bl_sim *s;               /* modal run, or */
    struct bl_direct *d;     /* method = "direct" */
    bl_sim_opts o;           /* direct: dt, every, quiet */
    double t_end;            /* from t_end or distance (< 0: none) */
#define BL_LSIM_MAXWS 64
    struct bl_wheeltrack *wt[BL_LSIM_MAXWS];  /* the wheelsets' elements (owned by the run) */
    int nwt;
    int nreported[BL_LSIM_MAXWS];             /* contact events already printed */
} lsim;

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
