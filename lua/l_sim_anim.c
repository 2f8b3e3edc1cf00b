/*
 * l_sim_anim.c -- h:animate{}: the wheelset (or load) running over the deformed track, one
 * frame per chosen history row, through ballast.render_sequence (l_render_seq.c): each frame
 * is a ballast.Field (u = Phi q of that row, l_sim_field.c) as `deform`, the wheel marker at
 * the vehicle's x, the "follow" camera centred on it, and one colour range for all frames
 * computed here beforehand over every node of every frame (so the frames are drawn once),
 * in displayed units (times field_scale).
 * Documented in docs/api/simulation.md ("Results").
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "l_render.h"
#include "model.h"
#include "sim.h"
#include "sim_field_lua.h"

static const char *const FN = "history:animate";

/* render keys passed through to every frame of ballast.render_sequence */
static const char *const PASS[] = { "scale", "size", "colormap", "symmetric", "field_scale",
                                    "units", "label", "title", "edges", "outlines", "ghost",
                                    "lighting", "aa", "fps", "ffmpeg", "axes", "scale_bar",
                                    "colorbar", NULL };

typedef struct range_ctx {
    const fieldset *fs;
    const bl_field_basis *b;
    double lo, hi;
} range_ctx;

static int range_frame(void *user, int f, const double *U6, const double *Sv)
{
    (void)f;
    range_ctx *c = user;
    for (int j = 0; j < c->b->nnodes; j++) {
        if (c->fs->kind[0] != BL_FK_DISP && c->fs->slot[j] < 0) continue;  /* not in the part */
        double v = bl_lua_fieldset_value(c->fs, 0, j, U6, Sv, c->b);
        if (v < c->lo) c->lo = v;
        if (v > c->hi) c->hi = v;
    }
    return 0;
}

/* frames(i) of the sequence; upvalues: 1 Simulation, 2 rows, 3 wheel x (or nil), 4 times,
 * 5 options {follow =, span =, part =, gravity =} */
static int anim_frame(lua_State *L)
{
    lsim *u = lua_touserdata(L, lua_upvalueindex(1));
    const int *rows = lua_touserdata(L, lua_upvalueindex(2));
    const double *wx = lua_touserdata(L, lua_upvalueindex(3));
    const double *tt = lua_touserdata(L, lua_upvalueindex(4));
    int i = bl_lua_checkint(L, 1) - 1;
    lua_getfield(L, lua_upvalueindex(5), "part");
    int part = (int)lua_tointeger(L, -1);
    lua_getfield(L, lua_upvalueindex(5), "gravity");
    int grav = lua_toboolean(L, -1);
    lua_getfield(L, lua_upvalueindex(5), "follow");
    int follow = lua_toboolean(L, -1);
    lua_getfield(L, lua_upvalueindex(5), "span");
    double span = lua_tonumber(L, -1);
    lua_pop(L, 4);
    lua_createtable(L, 0, 6);
    bl_lua_push_field(L, lua_upvalueindex(1), u, rows[i], part, grav, FN);
    lua_setfield(L, -2, "deform");
    lua_pushnumber(L, tt[i]);
    lua_setfield(L, -2, "time");
    if (wx) {
        lua_pushnumber(L, wx[i]);
        lua_setfield(L, -2, "wheel");
        char cap[96];
        snprintf(cap, sizeof cap, "t = %.4f s, wheel at x = %.2f m", tt[i], wx[i]);
        lua_pushstring(L, cap);
        lua_setfield(L, -2, "caption");
        if (follow) {
            lua_createtable(L, 0, 3);
            lua_pushstring(L, "follow"), lua_setfield(L, -2, "preset");
            lua_pushnumber(L, wx[i]), lua_setfield(L, -2, "x");
            if (span > 0) lua_pushnumber(L, span), lua_setfield(L, -2, "span");
            lua_setfield(L, -2, "camera");
        }
    }
    return 1;
}

int bl_lua_sim_hist_animate(lua_State *L)
{
    lsim *u = lua_touserdata(L, lua_upvalueindex(1));
    if (!u || (!u->s && !u->d)) return luaL_error(L, "%s: attempt to use a freed ballast.Simulation", FN);
    bl_lua_sim_check_deps(L, lua_upvalueindex(1), u);
    luaL_checktype(L, 2, LUA_TTABLE);
    lua_settop(L, 2);
    static const char *const keys[] = { "path", "out", "field", "camera", "span", "every", "from", "to",
                                        "part", "gravity", "range", "scale", "size", "colormap",
                                        "symmetric", "field_scale", "units", "label", "title",
                                        "edges", "outlines", "ghost", "lighting", "aa", "fps",
                                        "ffmpeg", "axes", "scale_bar", "colorbar", NULL };
    bl_lua_checkopts(L, 2, FN, keys);
    /* path (the name); out (as ballast.render_sequence) is accepted too */
    const char *out = bl_lua_optstring_field(L, 2, FN, "path", NULL);
    const char *out2 = bl_lua_optstring_field(L, 2, FN, "out", NULL);
    if (out && out2) return luaL_error(L, "%s: give 'path' or 'out', not both", FN);
    if (!out) out = out2;
    if (out && !*out) return luaL_error(L, "%s: field '%s' is an empty file name", FN, out2 ? "out" : "path");
    if (!out) return luaL_error(L, "%s: missing required field 'path' (\"run.mp4\", \"run.gif\" or "
                                "\"frames.png\")", FN);
    bl_field_basis *b = bl_lua_sim_basis(L, u, FN);
    int *rows, n = bl_lua_sim_rows(L, 2, u, FN, &rows);
    int rows_i = lua_gettop(L);
    int part = bl_lua_sim_opt_part(L, 2, FN, u->model);
    int grav = bl_lua_optboolean_field(L, 2, FN, "gravity", 0);
    const char *field = bl_lua_optstring_field(L, 2, FN, "field", "uz");
    double span = bl_lua_optnumber_field(L, 2, FN, "span", 0);
    if (!(span >= 0)) return bl_lua_errorf(L, "%s: span = %g must be > 0 [m]", FN, span);
    /* the camera: "follow" (default) moves with the vehicle; anything else is passed on */
    int follow = 1;
    if (lua_getfield(L, 2, "camera") == LUA_TSTRING) follow = !strcmp(lua_tostring(L, -1), "follow");
    else if (!lua_isnil(L, -1)) follow = 0;
    lua_pop(L, 1);
    /* times and the first vehicle's x at the chosen rows */
    const bl_hist *h = bl_sim_history(u->s);
    int ct = bl_hist_find(h, "t");
    int cx = bl_hist_find(h, "wheelsets.1.x");
    if (cx < 0) cx = bl_hist_find(h, "loads.1.x");
    double *tt = lua_newuserdatauv(L, ((size_t)n + 1) * sizeof(double), 0);
    int tt_i = lua_gettop(L);
    double *wx = NULL;
    if (cx >= 0) wx = lua_newuserdatauv(L, ((size_t)n + 1) * sizeof(double), 0);
    else lua_pushnil(L);
    int wx_i = lua_gettop(L);
    for (int i = 0; i < n; i++) {
        tt[i] = h->col[ct][rows[i]];
        if (wx) wx[i] = h->col[cx][rows[i]];
    }
    if (follow && !wx)
        return luaL_error(L, "%s: camera = \"follow\" needs a load or wheelset in the run; give "
                          "another camera", FN);
    /* one colour range over all frames (unless given) */
    double lo = INFINITY, hi = -INFINITY;
    if (lua_getfield(L, 2, "range") == LUA_TNIL) {
        lua_pop(L, 1);
        lua_createtable(L, 0, 1);
        lua_pushstring(L, field);
        lua_setfield(L, -2, "fields");
        fieldset *fs;
        bl_lua_fieldset_read(L, lua_gettop(L), "fields", u, part, grav, FN, &fs);
        range_ctx rc = { fs, b, INFINITY, -INFINITY };
        int st = bl_lua_fieldset_eval(L, u, fs, rows, n, FN, range_frame, &rc);
        bl_lua_fieldset_free(L, fs);
        if (st) return bl_lua_fail(L, FN);
        /* the range is in displayed units: times field_scale, as ballast.render scales */
        double fsc = bl_lua_optnumber_field(L, 2, FN, "field_scale", 1);
        lo = rc.lo * fsc, hi = rc.hi * fsc;
        if (lo > hi) {
            double tmp = lo;
            lo = hi, hi = tmp;
        }
        if (!(hi > lo)) hi = lo + (lo != 0 ? 1e-6 * fabs(lo) : 1e-12);
        if (bl_lua_optboolean_field(L, 2, FN, "symmetric", 0)) {
            double a = fmax(fabs(lo), fabs(hi));
            lo = -a, hi = a;
        }
        lua_createtable(L, 2, 0);
        lua_pushnumber(L, lo), lua_rawseti(L, -2, 1);
        lua_pushnumber(L, hi), lua_rawseti(L, -2, 2);
    }
    int range_i = lua_gettop(L);
    /* the ballast.render_sequence call */
    lua_pushcfunction(L, bl_lr_render_sequence);
    lua_createtable(L, 0, 16);
    int t = lua_gettop(L);
    lua_getiuservalue(L, lua_upvalueindex(1), 2);
    lua_getfield(L, -1, "model");
    lua_setfield(L, t, "model");
    lua_pop(L, 1);
    lua_pushstring(L, out), lua_setfield(L, t, "out");
    lua_pushstring(L, field), lua_setfield(L, t, "field");
    lua_pushinteger(L, n), lua_setfield(L, t, "count");
    lua_pushvalue(L, range_i), lua_setfield(L, t, "range");
    if (!follow) lua_getfield(L, 2, "camera"), lua_setfield(L, t, "camera");
    for (int k = 0; PASS[k]; k++) {
        if (!strcmp(PASS[k], "symmetric")) continue;   /* applied to the range above */
        lua_getfield(L, 2, PASS[k]);
        lua_setfield(L, t, PASS[k]);
    }
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_pushvalue(L, rows_i);
    lua_pushvalue(L, wx_i);
    lua_pushvalue(L, tt_i);
    lua_createtable(L, 0, 4);
    lua_pushinteger(L, part), lua_setfield(L, -2, "part");
    lua_pushboolean(L, grav), lua_setfield(L, -2, "gravity");
    lua_pushboolean(L, follow), lua_setfield(L, -2, "follow");
    lua_pushnumber(L, span), lua_setfield(L, -2, "span");
    lua_pushcclosure(L, anim_frame, 5);
    lua_setfield(L, t, "frames");
    bl_lua_call_as(L, 1, 1, FN);
    /* the wheel positions of the frames, for the caller's checks */
    if (wx) {
        lua_createtable(L, n, 0);
        for (int i = 0; i < n; i++) lua_pushnumber(L, wx[i]), lua_rawseti(L, -2, i + 1);
        lua_setfield(L, -2, "wheel_x");
    }
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) lua_pushnumber(L, tt[i]), lua_rawseti(L, -2, i + 1);
    lua_setfield(L, -2, "t");
    return 1;
}
