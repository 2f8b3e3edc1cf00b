/*
 * l_mbs.c -- Lua binding of the multibody core (core/mbs/mbs.h): ballast.system{} returning a
 * ballast.System, the parameter/marker helpers shared with l_mbs_build.c (which holds the
 * methods that add rigid and FFR bodies, joints and drivers, force elements and the Table II
 * wheelset), and the methods to step, run (the loop and its history are core's bl_mbs_run,
 * run.h: this file translates the arguments and the history), read the state, energies and
 * multipliers.  Documented in docs/api/mbs.md.
 *
 * Conventions: bodies are numbered as in C (ground = 0, then 1, 2, ... in creation order,
 * names accepted too); joints, modes and FFR nodes are 1-based here, 0-based in C.  Joint
 * and force positions are given as GLOBAL points and axes at the initial configuration; the
 * binding converts them into body-frame markers.  Lua callbacks (driver values, time
 * functions) run under lua_pcall inside the integration: their errors become core errors.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "l_mbs.h"
#include "mbs.h"
#include "run.h"

#define SYS "ballast.System"

lsys *bl_lua_mbs_checksys(lua_State *L)
{
    lsys *u = luaL_checkudata(L, 1, SYS);
    if (!u->s) bl_lua_freed(L, 1, SYS);
    /* a force callback calling back into its own System (sys:run, sys:rigid, ...) would
     * re-enter or reallocate the core in the middle of a step */
    if (u->busy)
        luaL_argerror(L, 1, "the system is running: its methods cannot be called from its own "
                            "callbacks");
    return u;
}

static int sys_gc(lua_State *L)
{
    lsys *u = luaL_checkudata(L, 1, SYS);
    /* only an explicit __gc from a callback can come here while running (the System is on the
     * stack of the running method, so the collector cannot) */
    if (u->busy)
        return luaL_error(L, "ballast.System: cannot free a running system (from one of its own "
                             "callbacks)");
    bl_mbs_free(&u->s);
    for (int i = 0; i < u->ncb; i++) {
        luaL_unref(L, LUA_REGISTRYINDEX, u->cb[i]->ref);
        free(u->cb[i]);
    }
    free(u->cb);
    u->cb = NULL;
    bl_mbs_hist_free(&u->hist);
    u->ncb = 0;
    if (u->hist_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, u->hist_ref);
    u->hist_ref = LUA_NOREF;
    return 0;
}

static int fail(lua_State *L, const char *fn) { return bl_lua_fail(L, fn); }

/* ---- parameter helpers -------------------------------------------------------------- */

/* body reference at the top of the stack: number (0 = ground) or name */
static int body_ref(lua_State *L, lsys *u, int idx, const char *fn, const char *field)
{
    if (lua_type(L, idx) == LUA_TSTRING) {
        int b = bl_mbs_find_body(u->s, lua_tostring(L, idx));
        if (b < 0)
            luaL_error(L, "%s: field '%s': no body named '%s'", fn, field,
                       bl_lua_safe(L, lua_tostring(L, idx)));
        return b;
    }
    if (!lua_isinteger(L, idx))
        luaL_error(L, "%s: field '%s' must be a body number or name, got %s", fn, field,
                   luaL_typename(L, idx));
    lua_Integer b = lua_tointeger(L, idx);
    if (b < 0 || b >= u->s->nb)
        luaL_error(L, "%s: field '%s': no body %d (bodies 0..%d, 0 = ground)", fn, field, (int)b,
                   u->s->nb - 1);
    return (int)b;
}

int bl_lua_mbs_body_field(lua_State *L, lsys *u, int idx, const char *fn, const char *field,
                          int def)
{
    lua_getfield(L, idx, field);
    int b = def;
    if (!lua_isnil(L, -1)) b = body_ref(L, u, -1, fn, field);
    else if (def < 0) luaL_error(L, "%s: missing required field '%s'", fn, field);
    lua_pop(L, 1);
    return b;
}

void bl_lua_mbs_body_pose0(const bl_mbs *s, int b, double R[3], double A[9])
{
    const bl_body *bd = &s->bodies[b];
    if (bd->type == BL_BODY_GROUND || (bd->type == BL_BODY_FFR && bd->fixed_frame)) {
        memcpy(R, bd->R0, 3 * sizeof(double));
        bl_quat_to_mat(bd->p0, A);
        return;
    }
    memcpy(R, bd->init, 3 * sizeof(double));
    bl_quat_to_mat(bd->init + 3, A);
}

void bl_lua_mbs_make_marker(lua_State *L, lsys *u, const char *fn, bl_marker *m, int b,
                            const double *x, const double *zaxis, int node)
{
    double R[3], A[9], p[3] = { 0, 0, 0 }, ax[9], axg[9];
    bl_lua_mbs_body_pose0(u->s, b, R, A);
    if (x) {
        double d[3] = { x[0] - R[0], x[1] - R[1], x[2] - R[2] };
        bl_mat3t_vec(A, d, p);
    }
    const double *axes = NULL;
    if (zaxis) {
        if (!(zaxis[0] * zaxis[0] + zaxis[1] * zaxis[1] + zaxis[2] * zaxis[2] > 0))
            luaL_error(L, "%s: axis must be a non-zero vector", fn);
        bl_marker_axes_from_z(zaxis, axg);
        /* body-frame axes = A^T axg */
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                double v = 0;
                for (int k = 0; k < 3; k++) v += A[3 * k + r] * axg[3 * k + c];
                ax[3 * r + c] = v;
            }
        axes = ax;
    }
    if (node > 0) {
        const bl_body *bd = &u->s->bodies[b];
        if (bd->type != BL_BODY_FFR || node > bd->ffr->nn)
            luaL_error(L, "%s: node %d does not exist on body '%s'", fn, node, bd->name);
    }
    bl_marker_set(m, b, p, axes, node - 1);
}

/* ---- construction ------------------------------------------------------------------ */

static const char *const int_names[] = { "abm", "abm_var", "rk45", "rk4", NULL };

static void read_integrator(lua_State *L, int idx, const char *fn, bl_ode_opts *o)
{
    o->method = bl_lua_optenum_field(L, idx, fn, "integrator", int_names, o->method);
    o->h = bl_lua_optnumber_field(L, idx, fn, "dt", o->h);
    /* the core says "integrator: step h must be > 0": name the parameter the user gave */
    if (lua_getfield(L, idx, "dt") != LUA_TNIL && !(o->h > 0 && isfinite(o->h)))
        bl_lua_errorf(L, "%s: field 'dt' = %g must be a step > 0 s", fn, o->h);
    lua_pop(L, 1);
    o->order = (int)bl_lua_optinteger_field(L, idx, fn, "order", o->order ? o->order : 4);
    o->rtol = bl_lua_optnumber_field(L, idx, fn, "rtol", o->rtol);
    o->atol = bl_lua_optnumber_field(L, idx, fn, "atol", o->atol);
}

static int l_system(lua_State *L)
{
    static const char *const keys[] = { "gravity", "integrator", "dt", "order", "rtol", "atol",
                                        "projection", "tolerance", "exact_modal", NULL };
    const char *fn = "ballast.system";
    if (lua_isnoneornil(L, 1)) lua_newtable(L);
    bl_lua_checkopts(L, 1, fn, keys);
    double g[3] = { 0, 0, 0 };
    bl_lua_vec_field(L, 1, fn, "gravity", 3, g);
    bl_ode_opts o = { 0 };
    o.method = BL_INT_ABM, o.order = 4, o.h = 1e-3;
    read_integrator(L, 1, fn, &o);
    int proj = bl_lua_optboolean_field(L, 1, fn, "projection", 1);
    double tol = bl_lua_optnumber_field(L, 1, fn, "tolerance", 1e-10);
    lsys *u = lua_newuserdatauv(L, sizeof *u, 0);
    memset(u, 0, sizeof *u);
    u->hist_ref = LUA_NOREF;
    luaL_setmetatable(L, SYS);
    bl_ctx *c = bl_lua_ctx(L);
    if (bl_mbs_new(c, &u->s)) return fail(L, fn);
    bl_mbs_set_gravity(u->s, g);
    u->s->project = proj;
    u->s->proj_tol = tol;
    u->s->exact_modal = bl_lua_optboolean_field(L, 1, fn, "exact_modal", 0);
    if (bl_mbs_set_integrator(u->s, &o)) return fail(L, fn);
    return 1;
}

/* ---- running ------------------------------------------------------------------------ */

static int m_init(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    if (bl_mbs_init(u->s)) return fail(L, "System:init");
    lua_pushvalue(L, 1);
    return 1;
}

static int m_integrator(lua_State *L)
{
    static const char *const keys[] = { "integrator", "dt", "order", "rtol", "atol", NULL };
    const char *fn = "System:integrator";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_lua_checkopts(L, 2, fn, keys);
    bl_ode_opts o = u->s->oopts;
    read_integrator(L, 2, fn, &o);
    if (bl_mbs_set_integrator(u->s, &o)) return fail(L, fn);
    return 0;
}

static int m_step(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    int n = lua_isnoneornil(L, 2) ? 1
                                  : (int)bl_lua_checkcount(L, 2, "System:step", "the step count", 0,
                                                           (lua_Integer)BL_LUA_MAX_STEPS);
    for (int i = 0; i < n; i++)
        if (bl_mbs_step(u->s, INFINITY)) return fail(L, "System:step");
    lua_pushnumber(L, u->s->t);
    return 1;
}

/* probes = {{body=, node= or at=}, ...}: markers in Lua-owned scratch left on the stack */
static int read_probes(lua_State *L, lsys *u, const char *fn, bl_marker **out)
{
    *out = NULL;
    if (lua_getfield(L, 2, "probes") != LUA_TTABLE) {
        lua_pop(L, 1);
        return 0;
    }
    int n = (int)luaL_len(L, -1), pt = lua_gettop(L);
    bl_marker *pr = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *pr, 0);
    lua_insert(L, pt); /* keep alive below the probes table */
    pt++;
    for (int k = 0; k < n; k++) {
        lua_geti(L, pt, k + 1);
        int e = lua_gettop(L);
        if (!lua_istable(L, e)) luaL_error(L, "%s: probes[%d] must be a table {body=, node= or at=}", fn, k + 1);
        static const char *const pk[] = { "body", "node", "at", NULL };
        bl_lua_checkopts(L, e, fn, pk);
        int b = bl_lua_mbs_body_field(L, u, e, fn, "body", -1);
        double at[3];
        int ha = bl_lua_vec_field(L, e, fn, "at", 3, at);
        bl_lua_mbs_make_marker(L, u, fn, &pr[k], b, ha ? at : NULL, NULL,
                    (int)bl_lua_optinteger_field(L, e, fn, "node", 0));
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    *out = pr;
    return n;
}

/* column `col` of a history block (offset off in each row) as a Lua array into table t */
static void hist_column(lua_State *L, const bl_mbs_hist *h, int t, const char *key, size_t off)
{
    lua_createtable(L, h->nrow, 0);
    for (int r = 0; r < h->nrow; r++) {
        lua_pushnumber(L, bl_mbs_hist_row(h, r)[off]);
        lua_rawseti(L, -2, r + 1);
    }
    lua_setfield(L, t, key);
}

/* push the history table {t=, kinetic=, ..., bodies = {[b] = {name=, x=, ...}}, probes =
 * {{x=, ..., ux=, ...}}} of h, remembered as the system's last history */
static void push_history(lua_State *L, lsys *u, const bl_mbs_hist *h)
{
    lua_newtable(L);
    int H = lua_gettop(L);
    for (int i = 0; i < BL_MBS_HIST_NTOP; i++)
        hist_column(L, h, H, bl_mbs_hist_top_cols[i], (size_t)i);
    lua_createtable(L, h->nbody, 0);
    for (int b = 1; b <= h->nbody; b++) {
        lua_newtable(L);
        int bt = lua_gettop(L);
        size_t off = (size_t)(bl_mbs_hist_body(h, 0, b) - bl_mbs_hist_row(h, 0));
        for (int i = 0; i < BL_MBS_HIST_NBODY; i++)
            hist_column(L, h, bt, bl_mbs_hist_body_cols[i], off + (size_t)i);
        lua_pushstring(L, u->s->bodies[b].name);
        lua_setfield(L, bt, "name");
        lua_rawseti(L, -2, b);
    }
    lua_setfield(L, H, "bodies");
    lua_createtable(L, h->nprobe, 0);
    for (int k = 0; k < h->nprobe; k++) {
        lua_newtable(L);
        int pt = lua_gettop(L);
        size_t off = (size_t)(bl_mbs_hist_probe(h, 0, k) - bl_mbs_hist_row(h, 0));
        for (int i = 0; i < BL_MBS_HIST_NPROBE; i++)
            hist_column(L, h, pt, bl_mbs_hist_probe_cols[i], off + (size_t)i);
        lua_rawseti(L, -2, k + 1);
    }
    lua_setfield(L, H, "probes");
    if (u->hist_ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, u->hist_ref);
    lua_pushvalue(L, H);
    u->hist_ref = luaL_ref(L, LUA_REGISTRYINDEX);
}

/* sys:run{t_end= | duration=, every=, progress=, probes=}: the loop is bl_mbs_run (run.h) */
static int m_run(lua_State *L)
{
    static const char *const keys[] = { "t_end", "duration", "every", "progress", "probes", NULL };
    const char *fn = "System:run";
    lsys *u = bl_lua_mbs_checksys(L);
    bl_mbs *s = u->s;
    if (lua_isnoneornil(L, 2)) luaL_error(L, "%s: expected a parameter table {t_end=, every=}", fn);
    bl_lua_checkopts(L, 2, fn, keys);
    if (bl_mbs_init(s)) return fail(L, fn);
    double t0 = s->t;
    bl_mbs_run_opts o = { 0 };
    o.t_end = bl_lua_optnumber_field(L, 2, fn, "t_end", NAN);
    double dur = bl_lua_optnumber_field(L, 2, fn, "duration", NAN);
    if (isnan(o.t_end)) o.t_end = t0 + dur;
    if (!(o.t_end > t0)) bl_lua_errorf(L, "%s: give t_end > current time %g s or duration > 0", fn, t0);
    const char *span = isnan(dur) ? "field 't_end'" : "field 'duration'";
    bl_lua_check_steps(L, fn, span, o.t_end - t0, s->oopts.h, "steps");
    o.every = bl_lua_optnumber_field(L, 2, fn, "every", 0);
    if (!(o.every >= 0) || !isfinite(o.every)) bl_lua_errorf(L, "%s: field 'every' = %g must be >= 0 s", fn, o.every);
    if (o.every > 0) bl_lua_check_steps(L, fn, "field 'every'", o.t_end - t0, o.every, "history rows");
    o.progress = bl_lua_optboolean_field(L, 2, fn, "progress", 1);
    bl_marker *pr;
    o.nprobe = read_probes(L, u, fn, &pr);
    o.probes = pr;
    bl_mbs_hist_free(&u->hist);
    int st = bl_mbs_run(s, &o, &u->hist); /* u->hist: freed by __gc if a Lua error follows */
    if (u->hist) push_history(L, u, u->hist);
    bl_mbs_hist_free(&u->hist);
    if (st) return fail(L, fn); /* the history so far stays in System:history() */
    return 1;
}

static int m_history(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    if (u->hist_ref == LUA_NOREF) lua_pushnil(L);
    else lua_rawgeti(L, LUA_REGISTRYINDEX, u->hist_ref);
    return 1;
}

static int m_state(lua_State *L)
{
    const char *fn = "System:state";
    lsys *u = bl_lua_mbs_checksys(L);
    if (bl_mbs_init(u->s)) return fail(L, fn);
    int b = body_ref(L, u, 2, fn, "body");
    double R[3], A[9], Rd[3], w[3];
    if (bl_mbs_body_state(u->s, b, R, A, Rd, w)) return fail(L, fn);
    double p[4];
    bl_quat_from_mat(A, p);
    lua_newtable(L);
    bl_lua_pushvec(L, R, 3), lua_setfield(L, -2, "position");
    bl_lua_pushvec(L, Rd, 3), lua_setfield(L, -2, "velocity");
    bl_lua_pushvec(L, w, 3), lua_setfield(L, -2, "omega");
    bl_lua_pushvec(L, p, 4), lua_setfield(L, -2, "orientation");
    bl_lua_pushvec(L, A, 9), lua_setfield(L, -2, "rotation");
    double *qd, *q = bl_mbs_modal_q(u->s, b, &qd);
    if (q) {
        bl_lua_pushvec(L, q, u->s->bodies[b].nmodes), lua_setfield(L, -2, "q");
        bl_lua_pushvec(L, qd, u->s->bodies[b].nmodes), lua_setfield(L, -2, "qdot");
    }
    return 1;
}

static int m_set_state(lua_State *L)
{
    static const char *const keys[] = { "position", "orientation", "velocity", "omega", "q",
                                        "qdot", NULL };
    const char *fn = "System:set_state";
    lsys *u = bl_lua_mbs_checksys(L);
    if (bl_mbs_init(u->s)) return fail(L, fn);
    bl_mbs *s = u->s;
    int b = body_ref(L, u, 2, fn, "body");
    if (b == 0) luaL_error(L, "%s: the ground has no state", fn);
    bl_lua_checkopts(L, 3, fn, keys);
    bl_body *bd = &s->bodies[b];
    int moving = bd->type == BL_BODY_RIGID || !bd->fixed_frame;
    double *q = s->y + bd->iq, *v = s->y + s->nq + bd->iv, w[3], p[4];
    if (moving) {
        bl_lua_vec_field(L, 3, fn, "position", 3, q);
        if (bl_lua_vec_field(L, 3, fn, "orientation", 4, p)) {
            if (fabs(bl_quat_normalize(p) - 1) > 1e-6)
                luaL_error(L, "%s: orientation must be a unit quaternion", fn);
            memcpy(q + 3, p, sizeof p);
        }
        bl_lua_vec_field(L, 3, fn, "velocity", 3, v);
        /* omega is given in body axes, as for System:rigid */
        if (bl_lua_vec_field(L, 3, fn, "omega", 3, w)) memcpy(v + 3, w, sizeof w);
    } else {
        lua_getfield(L, 3, "position");
        int bad = !lua_isnil(L, -1);
        lua_getfield(L, 3, "velocity");
        bad |= !lua_isnil(L, -1);
        if (bad) luaL_error(L, "%s: body '%s' has a fixed frame (give q and qdot only)", fn, bd->name);
        lua_pop(L, 2);
    }
    if (bd->type == BL_BODY_FFR) {
        int n = bd->nmodes, oq = bd->fixed_frame ? 0 : 7, ov = bd->fixed_frame ? 0 : 6;
        bl_lua_vec_field(L, 3, fn, "q", n, q + oq);
        bl_lua_vec_field(L, 3, fn, "qdot", n, v + ov);
    }
    bl_mbs_state_changed(s);
    return 0;
}

static int m_energy(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    if (bl_mbs_init(u->s)) return fail(L, "System:energy");
    double K, V;
    bl_mbs_energy(u->s, &K, &V);
    lua_pushnumber(L, K);
    lua_pushnumber(L, V);
    return 2;
}

static int m_momentum(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    if (bl_mbs_init(u->s)) return fail(L, "System:momentum");
    double P[3], H[3];
    bl_mbs_momentum(u->s, P, H);
    bl_lua_pushvec(L, P, 3);
    bl_lua_pushvec(L, H, 3);
    return 2;
}

static int m_time(lua_State *L)
{
    lua_pushnumber(L, bl_lua_mbs_checksys(L)->s->t);
    return 1;
}

static int m_violation(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    if (bl_mbs_init(u->s)) return fail(L, "System:violation");
    lua_pushnumber(L, bl_mbs_violation(u->s));
    return 1;
}

static int m_lambda(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    int j = bl_lua_checkint(L, 2);
    if (bl_mbs_init(u->s)) return fail(L, "System:lambda");
    double v[6];
    int n = bl_mbs_joint_lambda(u->s, j - 1, v);
    if (n < 0) return fail(L, "System:lambda");
    bl_lua_pushvec(L, v, n);
    return 1;
}

static int m_stiffening(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    int b = body_ref(L, u, 2, "System:stiffening", "body");
    if (bl_mbs_ffr_stiffening(u->s, b, lua_toboolean(L, 3))) return fail(L, "System:stiffening");
    return 0;
}

static int m_stats(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    bl_mbs *s = u->s;
    lua_newtable(L);
    lua_pushinteger(L, s->ode ? s->ode->nsteps : 0), lua_setfield(L, -2, "steps");
    lua_pushinteger(L, s->ode ? s->ode->nreject : 0), lua_setfield(L, -2, "rejected");
    lua_pushinteger(L, s->ode ? s->ode->nfev : 0), lua_setfield(L, -2, "evaluations");
    lua_pushnumber(L, s->ode ? s->ode->h : s->oopts.h), lua_setfield(L, -2, "dt");
    lua_pushnumber(L, s->max_violation), lua_setfield(L, -2, "max_violation");
    lua_pushnumber(L, s->max_violation_raw), lua_setfield(L, -2, "max_drift");
    lua_pushinteger(L, s->nq), lua_setfield(L, -2, "nq");
    lua_pushinteger(L, s->nv), lua_setfield(L, -2, "nv");
    lua_pushinteger(L, s->nc), lua_setfield(L, -2, "nc");
    return 1;
}

static int sys_tostring(lua_State *L)
{
    lsys *u = bl_lua_mbs_checksys(L);
    lua_pushfstring(L, "System: %d bodies, %d joints, %d forces, t = %f s", u->s->nb - 1, u->s->nj,
                    u->s->nf, u->s->t);
    return 1;
}

void bl_lua_open_mbs(lua_State *L)
{
    static const luaL_Reg methods[] = {
        { "rigid", bl_lua_mbs_rigid }, { "flexible", bl_lua_mbs_flexible },
        { "wheelset", bl_lua_mbs_wheelset }, { "joint", bl_lua_mbs_joint },
        { "spring", bl_lua_mbs_spring }, { "bushing", bl_lua_mbs_bushing },
        { "force", bl_lua_mbs_force }, { "torque", bl_lua_mbs_torque },
        { "modal_force", bl_lua_mbs_modal_force },
        { "init", m_init }, { "integrator", m_integrator }, { "step", m_step }, { "run", m_run },
        { "history", m_history }, { "state", m_state }, { "set_state", m_set_state },
        { "energy", m_energy },
        { "momentum", m_momentum }, { "time", m_time }, { "violation", m_violation },
        { "lambda", m_lambda }, { "stiffening", m_stiffening }, { "stats", m_stats },
        { NULL, NULL } };
    static const luaL_Reg meta[] = { { "__gc", sys_gc }, { "__tostring", sys_tostring },
                                     { NULL, NULL } };
    bl_lua_newclass(L, SYS, methods, meta);
    lua_pushcfunction(L, l_system);
    lua_setfield(L, -2, "system");
}
