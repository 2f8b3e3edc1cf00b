/*
 * l_mbs_build.c -- the building side of the System binding (split from l_mbs.c): the
 * ballast.System methods that add rigid bodies, FFR bodies (from explicit data or from a
 * Modes/Model pair), the Table II wheelset, joints and drivers, springs, bushings, point
 * forces, torques and modal forces, with the Lua callbacks they may take (driver values,
 * time functions).  Conventions as in l_mbs.c; documented in docs/api/mbs.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "l_mbs.h"
#include "mbs.h"
#include "model.h"
#include "modes.h"
#include "modes_rows.h"

/* ---- Lua callbacks ------------------------------------------------------------------ */

static lcb *new_cb(lua_State *L, lsys *u, int idx)
{
    if (u->ncb == u->capcb) {
        int nc = u->capcb ? 2 * u->capcb : 8;
        lcb **p = realloc(u->cb, nc * sizeof *p);
        if (!p) luaL_error(L, "out of memory");
        u->cb = p;
        u->capcb = nc;
    }
    /* everything that can raise comes before the malloc: the callback is owned by the
     * System (freed by its __gc) from the moment it exists */
    bl_ctx *ctx = bl_lua_ctx(L);
    lua_pushvalue(L, idx);
    int ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lcb *c = malloc(sizeof *c);
    if (!c) {
        luaL_unref(L, LUA_REGISTRYINDEX, ref);
        luaL_error(L, "out of memory");
    }
    c->ref = ref;
    c->L = L;
    c->ctx = ctx;
    c->busy = &u->busy;
    u->cb[u->ncb++] = c;
    return c;
}

/* call the Lua function of c with t; up to 3 numeric results into out (missing = 0) */
static int call_cb(lcb *c, double t, double out[3], int nres)
{
    lua_State *L = c->L;
    lua_rawgeti(L, LUA_REGISTRYINDEX, c->ref);
    lua_pushnumber(L, t);
    ++*c->busy;
    int st = lua_pcall(L, 1, nres, 0);
    --*c->busy;
    if (st != LUA_OK) {
        bl_ctx_error(c->ctx, BL_EINVAL, "Lua function failed: %s", lua_tostring(L, -1));
        lua_pop(L, 1);
        return BL_EINVAL;
    }
    for (int i = 0; i < nres; i++) {
        int k = -nres + i;
        out[i] = lua_isnil(L, k) ? 0 : lua_tonumber(L, k);
        if (!lua_isnil(L, k) && !lua_isnumber(L, k)) {
            lua_pop(L, nres);
            return bl_ctx_error(c->ctx, BL_EINVAL, "Lua function returned a %s, expected numbers",
                                lua_typename(L, lua_type(L, k)));
        }
    }
    lua_pop(L, nres);
    return 0;
}

static int drive_cb(double t, double out[3], void *user) { return call_cb(user, t, out, 3); }
static int force_cb(double t, double out[3], void *user) { return call_cb(user, t, out, 3); }

/* ---- construction ------------------------------------------------------------------ */

int bl_lua_mbs_rigid(lua_State *L)
{
    static const char *const keys[] = { "name", "mass", "inertia", "position", "orientation",
                                        "rotation", "velocity", "omega", NULL };
    const char *fn = "System:rigid";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "");
    double m = bl_lua_checknumber_field(L, 2, fn, "mass");
    double J[9] = { 0 }, d3[3], R[3] = { 0, 0, 0 }, p[4] = { 1, 0, 0, 0 }, v[3] = { 0, 0, 0 },
           w[3] = { 0, 0, 0 };
    lua_getfield(L, 2, "inertia");
    if (lua_istable(L, -1) && luaL_len(L, -1) == 9) {
        lua_pop(L, 1);
        bl_lua_vec_field(L, 2, fn, "inertia", 9, J);
    } else {
        lua_pop(L, 1);
        if (!bl_lua_vec_field(L, 2, fn, "inertia", 3, d3))
            luaL_error(L, "%s: missing required field 'inertia' ({Ixx, Iyy, Izz} or 9 values)", fn);
        J[0] = d3[0], J[4] = d3[1], J[8] = d3[2];
    }
    bl_lua_vec_field(L, 2, fn, "position", 3, R);
    bl_lua_vec_field(L, 2, fn, "orientation", 4, p);
    if (lua_getfield(L, 2, "rotation") == LUA_TTABLE) {
        double ax[3] = { 0, 0, 1 };
        bl_lua_vec_field(L, -1, fn, "axis", 3, ax);
        double ang = bl_lua_checknumber_field(L, lua_gettop(L), fn, "angle");
        bl_quat_from_axis_angle(ax, ang, p);
    }
    lua_pop(L, 1);
    bl_lua_vec_field(L, 2, fn, "velocity", 3, v);
    bl_lua_vec_field(L, 2, fn, "omega", 3, w);
    int b = bl_mbs_add_rigid(u->s, name, m, J, R, p, v, w);
    if (b < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, b);
    return 1;
}

/* matrix field: rows x cols numbers (table of rows) into Lua-owned scratch left on the
 * stack until the call returns; NULL when the field is not a table */
static double *mat_field(lua_State *L, int idx, const char *fn, const char *field, int rows,
                         int cols)
{
    if (lua_getfield(L, idx, field) != LUA_TTABLE) {
        lua_pop(L, 1);
        return NULL;
    }
    double *a = lua_newuserdatauv(L, (size_t)rows * cols * sizeof(double) + 1, 0);
    char what[96];
    snprintf(what, sizeof what, "field '%s'", field);
    bl_lua_checkmatrix(L, -2, fn, what, rows, cols, a);
    lua_insert(L, -2);
    lua_pop(L, 1);
    return a;
}

static double *num_list(lua_State *L, int idx, const char *fn, const char *field, int n,
                        int required, double def)
{
    int t = lua_getfield(L, idx, field);
    double *a = lua_newuserdatauv(L, (size_t)n * sizeof(double) + 1, 0);
    lua_insert(L, -2);
    if (t == LUA_TNUMBER) {
        for (int i = 0; i < n; i++) a[i] = lua_tonumber(L, -1);
        if (!isfinite(a[0])) bl_lua_errorf(L, "%s: field '%s' must be a finite number, got %g", fn, field, a[0]);
    } else if (t == LUA_TTABLE) {
        char what[96];
        snprintf(what, sizeof what, "field '%s'", field);
        bl_lua_checkvec(L, -1, fn, what, n, a);
    } else if (t == LUA_TNIL) {
        if (required) luaL_error(L, "%s: missing required field '%s'", fn, field);
        for (int i = 0; i < n; i++) a[i] = def;
    } else {
        luaL_error(L, "%s: field '%s' must be a number or a table", fn, field);
    }
    lua_pop(L, 1);
    return a;
}

/* System:flexible{ modes = Modes, model = Model, model_nodes = {...}, count = n, ...}: the
 * FE-side adapter (modes_rows.h) extracts omega, zeta and the rows of the listed nodes in one
 * pass in C; they are copied into Lua-owned scratch (freed by the GC even if a later field
 * raises) and the node part of d is filled: positions and the ux uy uz rows.  Returns n. */
static int flexible_from_modes(lua_State *L, const char *fn, bl_ffr_data *d)
{
    bl_ctx *ctx = bl_lua_ctx(L);
    lua_getfield(L, 2, "modes");
    bl_lua_checkudata_field(L, -1, fn, "modes", "ballast.Modes");
    bl_modes *modes = bl_lua_checkmodes(L, -1);
    lua_pop(L, 1);
    if (lua_getfield(L, 2, "model") != LUA_TUSERDATA)
        luaL_error(L, "%s: 'modes' needs 'model' (the Model the modes were computed for)", fn);
    bl_lua_checkudata_field(L, -1, fn, "model", "ballast.Model");
    bl_model *model = bl_lua_checkmodel(L, -1);
    lua_pop(L, 1);
    if (lua_getfield(L, 2, "model_nodes") != LUA_TTABLE)
        luaL_error(L, "%s: 'modes' needs 'model_nodes' (a list of model node numbers)", fn);
    int nn = (int)luaL_len(L, -1);
    int *nodes = lua_newuserdatauv(L, ((size_t)nn + 1) * sizeof(int), 0);
    for (int i = 0; i < nn; i++) {
        lua_geti(L, -2, i + 1);
        lua_Integer v = lua_tointeger(L, -1);
        if (!lua_isinteger(L, -1) || v < 1 || v > model->nnodes)
            luaL_error(L, "%s: model_nodes[%d] is not a node of the model (1..%d)", fn, i + 1,
                       model->nnodes);
        nodes[i] = (int)v - 1;
        lua_pop(L, 1);
    }
    int nall = modes->ncols;  /* eigenmodes followed by the static corrections, if any */
    int n = (int)bl_lua_optinteger_field(L, 2, fn, "count", nall);
    if (n < 1 || n > nall) luaL_error(L, "%s: count = %d but the modes object has %d modes", fn, n, nall);
    bl_modes_rows *r = NULL;
    if (bl_modes_rows_from_model(ctx, modes, model, nodes, nn, n, &r)) return bl_lua_fail(L, fn);
    double *om = lua_newuserdatauv(L, (size_t)n * sizeof(double), 0);
    double *ze = lua_newuserdatauv(L, (size_t)n * sizeof(double), 0);
    double *nx = lua_newuserdatauv(L, 3 * (size_t)nn * sizeof(double) + 1, 0);
    double *ph = lua_newuserdatauv(L, 3 * (size_t)nn * n * sizeof(double) + 1, 0);
    memcpy(om, r->omega, (size_t)n * sizeof(double));
    memcpy(ze, r->zeta, (size_t)n * sizeof(double));
    memcpy(nx, r->x, 3 * (size_t)nn * sizeof(double));
    for (int i = 0; i < nn; i++)
        memcpy(ph + 3 * (size_t)i * n, r->phi + 6 * (size_t)i * n, 3 * (size_t)n * sizeof(double));
    bl_modes_rows_free(ctx, &r);
    d->nmodes = n, d->omega = om, d->zeta = ze;
    d->nnodes = nn, d->nx = nx, d->nphi = ph;
    return n;
}

int bl_lua_mbs_flexible(lua_State *L)
{
    static const char *const keys[] = { "name", "omega", "frequencies", "damping", "nodes",
                                        "shapes", "points", "point_masses", "point_shapes",
                                        "fixed", "position", "orientation", "q0", "qdot0",
                                        "geometric", "stiffening", "modes", "model",
                                        "model_nodes", "count", NULL };
    const char *fn = "System:flexible";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    lua_settop(L, 2);
    int top = lua_gettop(L);
    int n = 0, from_modes = 0;
    bl_ffr_data d = { 0 };
    if (lua_getfield(L, 2, "modes") != LUA_TNIL) {
        lua_pop(L, 1);
        static const char *const excl[] = { "omega", "frequencies", "nodes", "shapes", NULL };
        for (int i = 0; excl[i]; i++) {
            if (lua_getfield(L, 2, excl[i]) != LUA_TNIL)
                luaL_error(L, "%s: give either 'modes' or '%s', not both", fn, excl[i]);
            lua_pop(L, 1);
        }
        n = flexible_from_modes(L, fn, &d);
        from_modes = 1;
        int has_damping = lua_getfield(L, 2, "damping") != LUA_TNIL;
        lua_pop(L, 1);
        if (has_damping) d.zeta = num_list(L, 2, fn, "damping", n, 0, 0);
    } else {
        lua_pop(L, 1);
    }
    int hz = 0;
    if (!from_modes) {
        if (lua_getfield(L, 2, "omega") == LUA_TTABLE) n = (int)luaL_len(L, -1);
        lua_pop(L, 1);
        if (!n && lua_getfield(L, 2, "frequencies") == LUA_TTABLE) n = (int)luaL_len(L, -1), hz = 1;
        if (hz || !n) lua_pop(L, 1);
        if (n < 1) luaL_error(L, "%s: give 'omega' [rad/s] or 'frequencies' [Hz] as a list of modes", fn);
        double *om = num_list(L, 2, fn, hz ? "frequencies" : "omega", n, 1, 0);
        if (hz)
            for (int k = 0; k < n; k++) om[k] *= 2 * M_PI;
        double *ze = num_list(L, 2, fn, "damping", n, 0, 0);
        d.nmodes = n, d.omega = om, d.zeta = ze;
        if (lua_getfield(L, 2, "nodes") == LUA_TTABLE) d.nnodes = (int)luaL_len(L, -1);
        lua_pop(L, 1);
        if (d.nnodes) {
            d.nx = mat_field(L, 2, fn, "nodes", d.nnodes, 3);
            d.nphi = mat_field(L, 2, fn, "shapes", 3 * d.nnodes, n);
            if (!d.nphi) luaL_error(L, "%s: 'nodes' need 'shapes' (3 rows per node, one column per mode)", fn);
        }
    }
    for (int i = 0; d.zeta && i < n; i++)
        if (!(d.zeta[i] >= 0))
            bl_lua_errorf(L, "%s: field 'damping' = %g (mode %d) must be a damping ratio >= 0", fn,
                          d.zeta[i], i + 1);
    if (lua_getfield(L, 2, "points") == LUA_TTABLE) d.npoints = (int)luaL_len(L, -1);
    lua_pop(L, 1);
    if (d.npoints) {
        d.px = mat_field(L, 2, fn, "points", d.npoints, 3);
        d.pmass = num_list(L, 2, fn, "point_masses", d.npoints, 1, 0);
        d.pphi = mat_field(L, 2, fn, "point_shapes", 3 * d.npoints, n);
        if (!d.pphi) luaL_error(L, "%s: 'points' need 'point_shapes'", fn);
    }
    if (lua_getfield(L, 2, "geometric") == LUA_TTABLE) {
        static const char *const gk[] = { "xx", "yy", "zz", "xy", "yz", "zx", NULL };
        int gi = lua_gettop(L);
        bl_lua_checkopts(L, gi, "System:flexible geometric", gk);
        for (int c = 0; c < 6; c++) d.geo[c] = mat_field(L, gi, fn, gk[c], n, n);
    }
    /* the matrices stay on the stack (kept alive) until lua_settop below */
    int fixed = bl_lua_optboolean_field(L, 2, fn, "fixed", 0);
    double R[3] = { 0, 0, 0 }, p[4] = { 1, 0, 0, 0 };
    bl_lua_vec_field(L, 2, fn, "position", 3, R);
    bl_lua_vec_field(L, 2, fn, "orientation", 4, p);
    double *q0 = num_list(L, 2, fn, "q0", n, 0, 0), *qd0 = num_list(L, 2, fn, "qdot0", n, 0, 0);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "");
    int b = bl_mbs_add_ffr(u->s, name, &d, fixed, R, p, q0, qd0);
    if (b < 0) return bl_lua_fail(L, fn);
    if (bl_lua_optboolean_field(L, 2, fn, "stiffening", 0) && bl_mbs_ffr_stiffening(u->s, b, 1))
        return bl_lua_fail(L, fn);
    lua_settop(L, top);
    lua_pushinteger(L, b);
    return 1;
}

int bl_lua_mbs_wheelset(lua_State *L)
{
    static const char *const keys[] = { "name", "speed", "axle_load", "x0", "z0", "r0",
                                        "half_span", "mass", "Ixx", "Iyy", "Izz", "kl", "kt",
                                        "cl", "ct", "g", NULL };
    const char *fn = "System:wheelset";
    lsys *u = bl_lua_mbs_checksys(L);
    if (lua_isnoneornil(L, 2)) lua_newtable(L);
    bl_lua_checkopts(L, 2, fn, keys);
    bl_wheelset_opts o;
    bl_wheelset_defaults(&o);
    double *f[] = { &o.speed, &o.axle_load, &o.x0, &o.z0, &o.r0, &o.half_span, &o.mass,
                    &o.Ixx, &o.Iyy, &o.Izz, &o.kl, &o.kt, &o.cl, &o.ct, &o.g };
    for (int i = 0; i < 15; i++) *f[i] = bl_lua_optnumber_field(L, 2, fn, keys[i + 1], *f[i]);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "wheelset");
    int b = bl_wheelset_add(u->s, name, &o);
    if (b < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, b);
    return 1;
}

static const char *const joint_names[] = { "fixed", "spherical", "revolute", "prismatic",
                                           "cylindrical", "angle", "distance", NULL };

int bl_lua_mbs_joint(lua_State *L)
{
    static const char *const keys[] = { "name", "type", "i", "j", "at", "axis", "node_i",
                                        "node_j", "value", "rate", "accel", NULL };
    const char *fn = "System:joint";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    int type = bl_lua_optenum_field(L, 2, fn, "type", joint_names, -1);
    if (type < 0) luaL_error(L, "%s: missing required field 'type'", fn);
    int bi = bl_lua_mbs_body_field(L, u, 2, fn, "i", 0);
    int bj = bl_lua_mbs_body_field(L, u, 2, fn, "j", -1);
    double at[3] = { 0, 0, 0 }, ax[3] = { 0, 0, 1 };
    int has_at = bl_lua_vec_field(L, 2, fn, "at", 3, at);
    int has_ax = bl_lua_vec_field(L, 2, fn, "axis", 3, ax);
    (void)has_ax;
    int ni = (int)bl_lua_optinteger_field(L, 2, fn, "node_i", 0);
    int nj = (int)bl_lua_optinteger_field(L, 2, fn, "node_j", 0);
    bl_marker mi, mj;
    bl_lua_mbs_make_marker(L, u, fn, &mi, bi, has_at ? at : NULL, ax, ni);
    bl_lua_mbs_make_marker(L, u, fn, &mj, bj, has_at ? at : NULL, ax, nj);
    if (!has_at) {
        /* default: the origin of body j */
        double R[3], A[9];
        bl_lua_mbs_body_pose0(u->s, bj, R, A);
        bl_lua_mbs_make_marker(L, u, fn, &mi, bi, R, ax, ni);
        bl_lua_mbs_make_marker(L, u, fn, &mj, bj, R, ax, nj);
    }
    bl_mbs_drive_fn dfn = NULL;
    void *user = NULL;
    double sp[3] = { 0, 0, 0 };
    if (lua_getfield(L, 2, "value") == LUA_TFUNCTION) {
        dfn = drive_cb;
        user = new_cb(L, u, -1);
    } else if (lua_isnumber(L, -1)) {
        sp[0] = lua_tonumber(L, -1);
    } else if (!lua_isnil(L, -1)) {
        luaL_error(L, "%s: field 'value' must be a number or a function(t) returning value, "
                   "rate, acceleration", fn);
    }
    lua_pop(L, 1);
    sp[1] = bl_lua_optnumber_field(L, 2, fn, "rate", 0);
    sp[2] = bl_lua_optnumber_field(L, 2, fn, "accel", 0);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", joint_names[type]);
    int j = bl_mbs_add_joint(u->s, name, type, &mi, &mj, dfn, user, sp);
    if (j < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, j + 1);
    return 1;
}

int bl_lua_mbs_spring(lua_State *L)
{
    static const char *const keys[] = { "name", "i", "j", "pi", "pj", "node_i", "node_j", "k",
                                        "c", "length", "velocity", NULL };
    const char *fn = "System:spring";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    int bi = bl_lua_mbs_body_field(L, u, 2, fn, "i", 0);
    int bj = bl_lua_mbs_body_field(L, u, 2, fn, "j", -1);
    double pi[3], pj[3], vel[3] = { 0, 0, 0 };
    int hi = bl_lua_vec_field(L, 2, fn, "pi", 3, pi);
    int hj = bl_lua_vec_field(L, 2, fn, "pj", 3, pj);
    bl_lua_vec_field(L, 2, fn, "velocity", 3, vel);
    bl_marker mi, mj;
    bl_lua_mbs_make_marker(L, u, fn, &mi, bi, hi ? pi : NULL, NULL,
                           (int)bl_lua_optinteger_field(L, 2, fn, "node_i", 0));
    bl_lua_mbs_make_marker(L, u, fn, &mj, bj, hj ? pj : NULL, NULL,
                           (int)bl_lua_optinteger_field(L, 2, fn, "node_j", 0));
    double k = bl_lua_checknumber_field(L, 2, fn, "k"), c = bl_lua_optnumber_field(L, 2, fn, "c", 0);
    double L0 = bl_lua_optnumber_field(L, 2, fn, "length", -1);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "spring");
    int f = bl_mbs_add_spring(u->s, name, &mi, &mj, k, c, L0, vel);
    if (f < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, f + 1);
    return 1;
}

int bl_lua_mbs_bushing(lua_State *L)
{
    static const char *const keys[] = { "name", "i", "j", "at", "node_i", "node_j", "K", "C",
                                        "velocity", NULL };
    const char *fn = "System:bushing";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    int bi = bl_lua_mbs_body_field(L, u, 2, fn, "i", 0);
    int bj = bl_lua_mbs_body_field(L, u, 2, fn, "j", -1);
    double at[3], K[6] = { 0 }, C[6] = { 0 }, vel[3] = { 0, 0, 0 };
    int ha = bl_lua_vec_field(L, 2, fn, "at", 3, at);
    if (!bl_lua_vec_field(L, 2, fn, "K", 6, K))
        luaL_error(L, "%s: missing required field 'K'", fn);
    bl_lua_vec_field(L, 2, fn, "C", 6, C);
    bl_lua_vec_field(L, 2, fn, "velocity", 3, vel);
    double ez[3] = { 0, 0, 1 };
    bl_marker mi, mj;
    bl_lua_mbs_make_marker(L, u, fn, &mi, bi, ha ? at : NULL, ez,
                           (int)bl_lua_optinteger_field(L, 2, fn, "node_i", 0));
    bl_lua_mbs_make_marker(L, u, fn, &mj, bj, ha ? at : NULL, ez,
                           (int)bl_lua_optinteger_field(L, 2, fn, "node_j", 0));
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "bushing");
    int f = bl_mbs_add_bushing(u->s, name, &mi, &mj, K, C, vel);
    if (f < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, f + 1);
    return 1;
}

static int vec_force(lua_State *L, int torque)
{
    static const char *const keys[] = { "name", "body", "at", "node", "value", NULL };
    const char *fn = torque ? "System:torque" : "System:force";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    int b = bl_lua_mbs_body_field(L, u, 2, fn, "body", -1);
    double at[3], v[3] = { 0, 0, 0 };
    int ha = bl_lua_vec_field(L, 2, fn, "at", 3, at);
    bl_marker m;
    bl_lua_mbs_make_marker(L, u, fn, &m, b, ha ? at : NULL, NULL,
                           (int)bl_lua_optinteger_field(L, 2, fn, "node", 0));
    bl_mbs_force_fn ffn = NULL;
    void *user = NULL;
    if (lua_getfield(L, 2, "value") == LUA_TFUNCTION) {
        ffn = force_cb;
        user = new_cb(L, u, -1);
        lua_pop(L, 1);
    } else {
        lua_pop(L, 1);
        if (!bl_lua_vec_field(L, 2, fn, "value", 3, v))
            luaL_error(L, "%s: missing required field 'value' ({x, y, z} or function(t))", fn);
    }
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", torque ? "torque" : "force");
    int f = torque ? bl_mbs_add_torque(u->s, name, &m, v, ffn, user)
                   : bl_mbs_add_point_force(u->s, name, &m, v, ffn, user);
    if (f < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, f + 1);
    return 1;
}

int bl_lua_mbs_force(lua_State *L) { return vec_force(L, 0); }
int bl_lua_mbs_torque(lua_State *L) { return vec_force(L, 1); }

int bl_lua_mbs_modal_force(lua_State *L)
{
    static const char *const keys[] = { "name", "body", "mode", "value", NULL };
    const char *fn = "System:modal_force";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    int b = bl_lua_mbs_body_field(L, u, 2, fn, "body", -1);
    int mode = (int)bl_lua_optinteger_field(L, 2, fn, "mode", 0);
    double v = 0;
    bl_mbs_force_fn ffn = NULL;
    void *user = NULL;
    if (lua_getfield(L, 2, "value") == LUA_TFUNCTION) ffn = force_cb, user = new_cb(L, u, -1);
    else if (lua_isnumber(L, -1)) v = lua_tonumber(L, -1);
    else luaL_error(L, "%s: field 'value' must be a number or a function(t)", fn);
    if (!isfinite(v)) bl_lua_errorf(L, "%s: field 'value' must be finite, got %g", fn, v);
    lua_pop(L, 1);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "modal force");
    int f = bl_mbs_add_modal_force(u->s, name, b, mode - 1, v, ffn, user);
    if (f < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, f + 1);
    return 1;
}
