/*
 * l_mbs.h -- private seam between the two halves of the System binding: l_mbs.c
 * (ballast.system, the System userdata, parameter and marker helpers, run/history/state,
 * registration) and l_mbs_build.c (bodies, joints, force elements).  Not for other bindings
 * (use bl_lua.h).
 */
#ifndef BL_L_MBS_H
#define BL_L_MBS_H

#include <lua.h>

#include "mbs.h"
#include "run.h"

/* a Lua function called from the integration (driver value, time function) */
typedef struct lcb {
    lua_State *L;
    int ref;
    bl_ctx *ctx;
    int *busy;                /* the owning System's busy count (lsys.busy) */
} lcb;

/* the ballast.System userdata */
typedef struct lsys {
    bl_mbs *s;
    lcb **cb;
    int ncb, capcb;
    int hist_ref;             /* registry ref of the last history table */
    bl_mbs_hist *hist;        /* core history of a run while it is translated (else NULL) */
    int busy;                 /* > 0 while one of its Lua callbacks runs inside the core: the
                                 System is mid-step, so its methods and __gc refuse */
} lsys;

/* l_mbs.c */
lsys *bl_lua_mbs_checksys(lua_State *L); /* the System at argument 1 */
/* body number from field (number, 0 = ground, or name); def when absent, def < 0: required */
int bl_lua_mbs_body_field(lua_State *L, lsys *u, int idx, const char *fn, const char *field,
                          int def);
/* initial pose of a body */
void bl_lua_mbs_body_pose0(const bl_mbs *s, int b, double R[3], double A[9]);
/* marker on body b at global point x (NULL: origin of the body) with global z axis (NULL:
 * body axes) or an FFR node (1-based, 0 = none) */
void bl_lua_mbs_make_marker(lua_State *L, lsys *u, const char *fn, bl_marker *m, int b,
                            const double *x, const double *zaxis, int node);

/* l_mbs_build.c: System methods */
int bl_lua_mbs_rigid(lua_State *L);       /* System:rigid */
int bl_lua_mbs_flexible(lua_State *L);    /* System:flexible */
int bl_lua_mbs_wheelset(lua_State *L);    /* System:wheelset */
int bl_lua_mbs_joint(lua_State *L);       /* System:joint */
int bl_lua_mbs_spring(lua_State *L);      /* System:spring */
int bl_lua_mbs_bushing(lua_State *L);     /* System:bushing */
int bl_lua_mbs_force(lua_State *L);       /* System:force */
int bl_lua_mbs_torque(lua_State *L);      /* System:torque */
int bl_lua_mbs_modal_force(lua_State *L); /* System:modal_force */

#endif
