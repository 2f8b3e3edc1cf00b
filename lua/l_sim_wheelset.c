/*
 * l_sim_wheelset.c -- `wheelsets = {...}` of ballast.simulation: each entry is the Table II
 * wheelset (every field of System:wheelset) plus x0, y0, yaw, mu, creep, profiles = { wheel =,
 * rail = } on both rails of the run, through core/sim/wheeltrack_sim.h (ECFA contact, Hertz,
 * creep).  Default profiles: S1002 on UIC60 canted 1:40, the shipped MBench files.  Profiles
 * are kept alive in the Simulation's user value (the element borrows them).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "contact_profile.h"
#include "sim_lua.h"
#include "wheeltrack_sim.h"

#ifndef BL_DATA_DIR
#define BL_DATA_DIR "data"
#endif

/* a profile from wheelsets[k].profiles.<which> (Profile or file name) or the shipped default;
 * the Profile userdata is stored in the keep table at index keep */
static bl_profile *profile(lua_State *L, int wi, int k, const char *which, const char *def, int keep)
{
    char fn[80];
    snprintf(fn, sizeof fn, "ballast.simulation: wheelsets[%d].profiles", k);
    int t = LUA_TNIL;
    if (lua_getfield(L, wi, "profiles") == LUA_TTABLE) {
        static const char *const keys[] = { "wheel", "rail", NULL };
        bl_lua_checkopts(L, -1, fn, keys);
        t = lua_getfield(L, -1, which);
        lua_remove(L, -2);
    } else if (!lua_isnil(L, -1)) {
        luaL_error(L, "%s must be a table { wheel =, rail = }", fn);
    }
    if (t == LUA_TUSERDATA) {
        bl_lua_checkudata_field(L, -1, fn, which, "ballast.Profile");
        bl_profile *p = bl_lua_checkprofile(L, -1);
        lua_rawseti(L, keep, (int)luaL_len(L, keep) + 1);
        return p;
    }
    if (t != LUA_TNIL && t != LUA_TSTRING)
        luaL_error(L, "%s.%s must be a ballast.Profile or a profile file name", fn, which);
    char path[1024];
    const char *d = getenv("BALLAST_DATA");
    if (t == LUA_TSTRING) snprintf(path, sizeof path, "%s", lua_tostring(L, -1));
    else snprintf(path, sizeof path, "%s/profiles/%s", d && *d ? d : BL_DATA_DIR, def);
    lua_pop(L, 1);
    /* load into a Profile userdata through ballast.contact.profile so the GC owns it */
    lua_getglobal(L, "require");
    lua_pushliteral(L, "ballast");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, "contact");
    lua_getfield(L, -1, "profile");
    lua_pushstring(L, path);
    lua_call(L, 1, 1);
    bl_profile *p = bl_lua_checkprofile(L, -1);
    lua_rawseti(L, keep, (int)luaL_len(L, keep) + 1);
    lua_pop(L, 2);
    return p;
}

static void read_wheelset(lua_State *L, int wi, int k, bl_wheeltrack_sim_opts *o, int keep)
{
    static const char *const keys[] = { "name", "speed", "axle_load", "x0", "z0", "r0",
                                        "half_span", "mass", "Ixx", "Iyy", "Izz", "kl", "kt",
                                        "cl", "ct", "g", "y0", "yaw", "mu", "creep", "profiles",
                                        "rail_torsion", NULL };
    char fn[64];
    snprintf(fn, sizeof fn, "ballast.simulation: wheelsets[%d]", k);
    bl_lua_checkopts(L, wi, fn, keys);
    bl_wheeltrack_sim_defaults(o);
    double *f[] = { &o->ws.speed, &o->ws.axle_load, &o->ws.x0, &o->ws.z0, &o->ws.r0,
                    &o->ws.half_span, &o->ws.mass, &o->ws.Ixx, &o->ws.Iyy, &o->ws.Izz,
                    &o->ws.kl, &o->ws.kt, &o->ws.cl, &o->ws.ct, &o->ws.g };
    /* finite: x0 = inf reached the contact search as "a wheelset at x = inf m" */
    for (int i = 0; i < 15; i++) *f[i] = bl_lua_optfinite_field(L, wi, fn, keys[i + 1], *f[i]);
    o->y0 = bl_lua_optfinite_field(L, wi, fn, "y0", 0);
    o->yaw = bl_lua_optfinite_field(L, wi, fn, "yaw", 0);
    o->wt.contact.mu = bl_lua_optfinite_field(L, wi, fn, "mu", o->wt.contact.mu);
    o->wt.rail_torsion = bl_lua_optboolean_field(L, wi, fn, "rail_torsion", 0);
    const char *cr = bl_lua_optstring_field(L, wi, fn, "creep", NULL);
    if (cr) {
        int cm = bl_creep_method(cr);
        if (cm < 0)
            luaL_error(L, "%s: field 'creep' = '%s': expected one of %s, %s, %s, %s", fn, cr,
                       bl_creep_method_name(0), bl_creep_method_name(1), bl_creep_method_name(2),
                       bl_creep_method_name(3));
        o->wt.contact.creep_method = cm;
    }
    o->wt.wheel = profile(L, wi, k, "wheel", "MBench_S1002_v3.prw", keep);
    o->wt.rail = profile(L, wi, k, "rail", "MBench_UIC60_v3.prr", keep);
}

int bl_lua_sim_wheelsets(lua_State *L, lsim *u, int rails[2][2])
{
    if (lua_getfield(L, 1, "wheelsets") == LUA_TNIL) {
        lua_pop(L, 1);
        return 0;
    }
    if (!lua_istable(L, -1)) luaL_error(L, "ballast.simulation: wheelsets must be a list of tables");
    int wl = lua_gettop(L), n = (int)luaL_len(L, wl), ui = wl - 1;  /* the Simulation below */
    if (n && (rails[0][1] < 2 || rails[1][1] < 2))
        luaL_error(L, "ballast.simulation: wheelsets need both rails: give layout (from "
                   "ballast.track / ballast.bridge) or rails = { right = {...}, left = {...} }");
    /* rigid rail ends of a layout */
    double xmin = 0, xmax = 0;
    if (lua_getfield(L, 1, "layout") == LUA_TTABLE) {
        double len = 0, rl = 0;
        if (lua_getfield(L, -1, "length") == LUA_TNUMBER) len = lua_tonumber(L, -1);
        lua_pop(L, 1);
        if (lua_getfield(L, -1, "params") == LUA_TTABLE && lua_getfield(L, -1, "rigid_length") == LUA_TNUMBER)
            rl = lua_tonumber(L, -1);
        lua_settop(L, wl + 1);
        if (rl > 0 && len > 0) xmin = -rl, xmax = len + rl;
    }
    lua_settop(L, wl);
    /* keep-alive table for the profiles in the Simulation's user value */
    lua_newtable(L);
    int keep = lua_gettop(L);
    if (n > BL_LSIM_MAXWS)
        luaL_error(L, "ballast.simulation: at most %d wheelsets, got %d", BL_LSIM_MAXWS, n);
    for (int k = 1; k <= n; k++) {
        if (lua_geti(L, wl, k) != LUA_TTABLE)
            luaL_error(L, "ballast.simulation: wheelsets[%d] must be a table", k);
        bl_wheeltrack_sim_opts o;
        read_wheelset(L, lua_gettop(L), k, &o, keep);
        lua_pop(L, 1);
        for (int s = 0; s < 2; s++) o.rail_first[s] = rails[s][0], o.rail_n[s] = rails[s][1];
        o.x_min = xmin, o.x_max = xmax;
        if (bl_wheeltrack_sim_add(u->s, k, &o, &u->wt[u->nwt])) return bl_lua_ctx(L)->status;
        u->nwt++;
    }
    lua_setiuservalue(L, ui, 1);
    lua_pop(L, 1);
    return 0;
}

void bl_lua_sim_events(lua_State *L, lsim *u, int h)
{
    h = lua_absindex(L, h);
    if (!u->nwt) return;
    if (lua_getfield(L, h, "wheelsets") != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_setfield(L, h, "wheelsets");
    }
    for (int k = 0; k < u->nwt; k++) {
        int n = 0;
        const bl_wheeltrack_event *ev = bl_wheeltrack_events(u->wt[k], &n);
        if (lua_geti(L, -1, k + 1) != LUA_TTABLE) {
            lua_pop(L, 1);
            lua_newtable(L);
            lua_pushvalue(L, -1);
            lua_seti(L, -3, k + 1);
        }
        lua_createtable(L, n, 0);
        for (int i = 0; i < n; i++) {
            char buf[256];
            bl_wheeltrack_event_text(u->wt[k], &ev[i], buf, sizeof buf);
            if (i >= u->nreported[k]) fprintf(stderr, "ballast.simulation: %s\n", buf);
            lua_pushstring(L, buf);
            lua_rawseti(L, -2, i + 1);
        }
        u->nreported[k] = n;
        lua_setfield(L, -2, "events");
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
}
