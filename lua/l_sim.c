/*
 * l_sim.c -- Lua binding of the coupled runs (core/sim/sim.h): ballast.simulation{} returning a
 * ballast.Simulation with :run(), :step(n), :state(), :time(), :history().  The binding only
 * translates: it collects the track nodes the run needs (rails, load paths, probes), has the
 * FE-side adapter extract their modal rows in C (modes_rows.h), builds the loads and probes,
 * and turns the core history's dotted column names into nested tables (h.probes.mid.uz,
 * h.loads[1].x, h.energy.work).  Documented in docs/api/simulation.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "model.h"
#include "modes.h"
#include "modes_rows.h"
#include "sim.h"
#include "sim_direct.h"
#include "sim_lua.h"

#define SIM_T "ballast.Simulation"
static const char *const FN = "ballast.simulation";

static lsim *checksim(lua_State *L, int idx)
{
    lsim *u = luaL_checkudata(L, idx, SIM_T);
    if (!u->s && !u->d) bl_lua_freed(L, idx, SIM_T);
    bl_lua_sim_check_profiles(L, idx);
    return u;
}

static int sim_gc(lua_State *L)
{
    lsim *u = luaL_checkudata(L, 1, SIM_T);
    bl_lua_sim_results_free(L, u);
    bl_sim_free(&u->s);
    bl_direct_free(&u->d);
    return 0;
}

/* ---- node collection --------------------------------------------------------------------- */

/* append model node numbers (1-based, a table at idx) to the node buffer; field names the
 * table in errors */
static void add_nodes(lua_State *L, lsim_nodes *nb, int idx, const char *field, int nnodes)
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx)) luaL_error(L, "%s: %s must be a list of node numbers, got %s", FN, field,
                                         luaL_typename(L, idx));
    int n = (int)luaL_len(L, idx);
    for (int i = 1; i <= n; i++) {
        lua_geti(L, idx, i);
        int isint = lua_isinteger(L, -1);
        lua_Integer v = lua_tointeger(L, -1);
        lua_pop(L, 1);
        if (!isint || v < 1 || v > nnodes)
            luaL_error(L, "%s: %s[%d] is not a node of the model (1..%d)", FN, field, i, nnodes);
        if (nb->n == nb->cap) {
            int nc = nb->cap ? 2 * nb->cap : 256;
            int *p = lua_newuserdatauv(L, (size_t)nc * sizeof(int), 0);
            if (nb->n) memcpy(p, nb->v, (size_t)nb->n * sizeof(int));
            lua_rawseti(L, nb->keep, nb->nkeep++ + 1);   /* keep it alive */
            nb->v = p, nb->cap = nc;
        }
        nb->v[nb->n++] = (int)v - 1;
    }
}

/* rails.right / rails.left from `rails` = {right = {...}, left = {...}} or layout.rails with
 * .nodes; pushes nothing */
static void collect_rails(lua_State *L, lsim_nodes *nb, int nnodes, int rails[2][2])
{
    static const char *const side[2] = { "right", "left" };
    rails[0][0] = rails[0][1] = rails[1][0] = rails[1][1] = 0;
    int has_rails = lua_getfield(L, 1, "rails") == LUA_TTABLE;
    int has_layout = lua_getfield(L, 1, "layout") == LUA_TTABLE;
    if (has_rails && has_layout) luaL_error(L, "%s: give 'layout' or 'rails', not both", FN);
    int top = lua_gettop(L);
    if (has_layout) {
        if (lua_getfield(L, -1, "rails") != LUA_TTABLE)
            luaL_error(L, "%s: layout has no 'rails' (a layout of ballast.track / ballast.bridge)", FN);
    } else if (has_rails) {
        lua_pushvalue(L, top - 1);
    } else {
        lua_settop(L, top - 2);
        return;
    }
    for (int s = 0; s < 2; s++) {
        char field[64];
        snprintf(field, sizeof field, "%s.%s%s", has_layout ? "layout.rails" : "rails", side[s],
                 has_layout ? ".nodes" : "");
        if (lua_getfield(L, -1, side[s]) == LUA_TNIL) {
            lua_pop(L, 1);
            continue;
        }
        if (has_layout && lua_istable(L, -1)) lua_getfield(L, -1, "nodes");
        else lua_pushvalue(L, -1);
        rails[s][0] = nb->n;
        add_nodes(L, nb, -1, field, nnodes);
        rails[s][1] = nb->n - rails[s][0];
        lua_pop(L, 2);
    }
    lua_settop(L, top - 2);
}

/* ---- loads ------------------------------------------------------------------------------- */

static void read_load(lua_State *L, int li, int k, lsim_nodes *nb, int nnodes, int rails[2][2],
                      bl_sim_load *ld, int *first)
{
    static const char *const keys[] = { "path", "force", "speed", "x0", "mass", "oscillator", "g",
                                        "contact_stiffness", NULL };
    char fn[64];
    snprintf(fn, sizeof fn, "%s: loads[%d]", FN, k);
    bl_lua_checkopts(L, li, fn, keys);
    memset(ld, 0, sizeof *ld);
    char field[64];
    snprintf(field, sizeof field, "loads[%d].path", k);
    int t = lua_getfield(L, li, "path");
    *first = nb->n;
    if (t == LUA_TSTRING) {
        const char *r = lua_tostring(L, -1);
        int s = !strcmp(r, "right") ? 0 : !strcmp(r, "left") ? 1 : -1;
        if (s < 0 || rails[s][1] < 2)
            luaL_error(L, "%s: %s = \"%s\": expected a list of nodes, or \"right\"/\"left\" with a "
                       "layout or rails", FN, field, r);
        *first = rails[s][0];
        ld->npath = rails[s][1];
    } else if (t == LUA_TNIL) {
        luaL_error(L, "%s: missing required field '%s'", FN, field);
    } else {
        add_nodes(L, nb, -1, field, nnodes);
        ld->npath = nb->n - *first;
    }
    lua_pop(L, 1);
    if (ld->npath < 2) luaL_error(L, "%s: %s needs at least 2 nodes", FN, field);
    bl_lua_vec_field(L, li, fn, "force", 3, ld->force); /* {fx, fy, fz} [N] */
    ld->speed = bl_lua_optnumber_field(L, li, fn, "speed", 0);
    ld->x0 = bl_lua_optnumber_field(L, li, fn, "x0", 0);
    ld->mass = bl_lua_optnumber_field(L, li, fn, "mass", 0);
    ld->g = bl_lua_optnumber_field(L, li, fn, "g", 9.81);
    ld->kc = bl_lua_optnumber_field(L, li, fn, "contact_stiffness", 0);
    if (lua_getfield(L, li, "oscillator") != LUA_TNIL) {
        static const char *const ok[] = { "m", "k", "c", NULL };
        char ofn[80];
        snprintf(ofn, sizeof ofn, "%s.oscillator", fn);
        int oi = lua_gettop(L);
        bl_lua_checkopts(L, oi, ofn, ok);
        ld->osc_m = bl_lua_checknumber_field(L, oi, ofn, "m");
        ld->osc_k = bl_lua_checknumber_field(L, oi, ofn, "k");
        ld->osc_c = bl_lua_optnumber_field(L, oi, ofn, "c", 0);
        if (!(ld->osc_m > 0) || !(ld->osc_k > 0))
            luaL_error(L, "%s: m and k must be > 0", ofn);
    }
    lua_pop(L, 1);
    if (ld->force[0] == 0 && ld->force[1] == 0 && ld->force[2] == 0 && ld->mass == 0 &&
        ld->osc_m == 0)
        luaL_error(L, "%s: give at least one of 'force', 'mass', 'oscillator'", fn);
}

/* ---- probes -------------------------------------------------------------------------------- */

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* the model node nearest to the point p among the nodes of the elements of `part` (-1: of
 * any element; nodes that carry no element are skipped) */
static int nearest_node(const bl_model *m, const double p[3], int part, double *dist)
{
    unsigned char *used = calloc((size_t)m->nnodes + 1, 1);
    if (used)
        for (int e = 0; e < m->nel; e++)
            if (part < 0 || m->el[e].part == part)
                for (int k = 0; k < m->el[e].nn; k++) used[m->el[e].n[k]] = 1;
    int best = -1;
    double bd = 0;
    for (int i = 0; i < m->nnodes; i++) {
        if (used && !used[i]) continue;
        const double *x = m->x + 3 * (size_t)i;
        double d = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) +
                   (x[2] - p[2]) * (x[2] - p[2]);
        if (best < 0 || d < bd) best = i, bd = d;
    }
    free(used);
    *dist = sqrt(bd);
    return best;
}

/* probes = { name = { node = n } | { at = {x, y, z} } | { path = nodes | "right" | "left", x = d }
 * | { node = n, part =, field = } }, sorted by name (deterministic order); node slots appended
 * to nb.  Leaves a table on the stack that keeps the names alive; returns the count, the
 * descriptions in *out (Lua-owned). */
static int collect_probes(lua_State *L, lsim_nodes *nb, bl_model *model, int rails[2][2],
                          lprobe **out)
{
    int nnodes = model->nnodes;
    lua_newtable(L);
    int nt = lua_gettop(L), n = 0;
    *out = NULL;
    if (lua_getfield(L, 1, "probes") == LUA_TNIL) {
        lua_pop(L, 1);
        return 0;
    }
    if (!lua_istable(L, -1))
        luaL_error(L, "%s: probes must be a table name = { node = n } or { path =, x = }", FN);
    int pt = lua_gettop(L);
    lua_pushnil(L);
    while (lua_next(L, pt)) {
        lua_pop(L, 1);
        if (lua_type(L, -1) != LUA_TSTRING)
            luaL_error(L, "%s: probes: keys must be names (probes = { mid = { node = n } })", FN);
        /* a '.' would split the history column "probes.<name>.uz" into nested tables */
        const char *pn = lua_tostring(L, -1);
        if (!*pn || strchr(pn, '.') || strlen(pn) > 60)
            luaL_error(L, "%s: probes: name '%s' must be 1..60 characters without '.' (it becomes "
                       "h.probes[name]; e.g. \"y146cm\" for 1.46 m)", FN, pn);
        lua_pushvalue(L, -1);
        lua_rawseti(L, nt, ++n);
    }
    const char **nm = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *nm, 0);
    lua_rawseti(L, nt, n + 1);
    lprobe *pr = lua_newuserdatauv(L, (size_t)(n + 1) * sizeof *pr, 0);
    lua_rawseti(L, nt, n + 2);
    for (int i = 0; i < n; i++) {
        lua_rawgeti(L, nt, i + 1);
        nm[i] = lua_tostring(L, -1);
        lua_pop(L, 1);
    }
    qsort(nm, (size_t)n, sizeof *nm, cmp_str);
    for (int i = 0; i < n; i++) {
        char fn[96], field[96];
        snprintf(fn, sizeof fn, "%s: probes.%s", FN, nm[i]);
        lua_getfield(L, pt, nm[i]);
        if (!lua_istable(L, -1))
            luaL_error(L, "%s must be a table { node = n } or { path =, x = }", fn);
        static const char *const keys[] = { "node", "at", "path", "x", "part", "field", "total",
                                            NULL };
        bl_lua_checkopts(L, -1, fn, keys);
        memset(&pr[i], 0, sizeof pr[i]);
        pr[i].name = nm[i], pr[i].n = 0, pr[i].x = 0;
        lua_Integer at_node = 0;
        if (lua_getfield(L, -1, "at") != LUA_TNIL) {   /* the node nearest to a point */
            double p[3], d;
            if (lua_getfield(L, -2, "node") != LUA_TNIL || lua_getfield(L, -3, "path") != LUA_TNIL)
                luaL_error(L, "%s: give 'at' or 'node' / 'path', not both", fn);
            lua_pop(L, 2);
            char what[96];
            snprintf(what, sizeof what, "probes.%s.at", nm[i]);
            bl_lua_checkvec(L, -1, FN, what, 3, p);
            /* with a part (a stress probe): the nearest node of that part's elements */
            int part = -1;
            if (lua_getfield(L, -2, "part") == LUA_TSTRING) part = bl_model_find_part(model, lua_tostring(L, -1));
            lua_pop(L, 1);
            int nd = nearest_node(model, p, part, &d);
            if (nd < 0) luaL_error(L, "%s: the model has no nodes", fn);
            at_node = nd + 1;
        }
        lua_pop(L, 1);
        int tp = lua_getfield(L, -1, "path");
        if (tp != LUA_TNIL) {                       /* a point along a path */
            snprintf(field, sizeof field, "probes.%s.path", nm[i]);
            if (tp == LUA_TSTRING) {
                const char *r = lua_tostring(L, -1);
                int sd = !strcmp(r, "right") ? 0 : !strcmp(r, "left") ? 1 : -1;
                if (sd < 0 || rails[sd][1] < 2)
                    luaL_error(L, "%s: %s = \"%s\": expected a list of nodes, or \"right\"/"
                               "\"left\" with a layout or rails", FN, field, r);
                pr[i].first = rails[sd][0], pr[i].n = rails[sd][1];
            } else {
                pr[i].first = nb->n;
                add_nodes(L, nb, -1, field, nnodes);
                pr[i].n = nb->n - pr[i].first;
            }
            lua_pop(L, 1);
            pr[i].x = bl_lua_checknumber_field(L, lua_gettop(L), fn, "x");
            lua_pop(L, 1);
            continue;
        }
        lua_pop(L, 1);
        lua_getfield(L, -1, "node");
        int isint = lua_isinteger(L, -1);
        lua_Integer v = lua_tointeger(L, -1);
        if (at_node) isint = 1, v = at_node;
        if (!isint || v < 1 || v > nnodes)
            luaL_error(L, "%s: probes.%s.node is not a node of the model (1..%d)", FN, nm[i], nnodes);
        lua_pop(L, 1);
        pr[i].node = (int)v - 1;
        if (bl_lua_sim_read_stress_probe(L, lua_gettop(L), fn, model, &pr[i])) {
            lua_pop(L, 1);
            pr[i].first = -1;
            continue;
        }
        lua_pop(L, 1);
        lua_createtable(L, 1, 0);
        lua_pushinteger(L, v);
        lua_rawseti(L, -2, 1);
        snprintf(field, sizeof field, "probes.%s.node", nm[i]);
        pr[i].first = nb->n;
        add_nodes(L, nb, -1, field, nnodes);
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    *out = pr;
    return n;
}

/* run length, step and sampling from the parameter table (index 1) */
static void run_opts(lua_State *L, lsim *u, double lead_speed, bl_sim_opts *o)
{
    double t_end = bl_lua_optnumber_field(L, 1, FN, "t_end", -1);
    double dist = bl_lua_optnumber_field(L, 1, FN, "distance", -1);
    if (t_end >= 0 && dist >= 0) luaL_error(L, "%s: give 't_end' or 'distance', not both", FN);
    if (dist >= 0) {
        if (!(lead_speed > 0)) luaL_error(L, "%s: distance needs a first vehicle with speed > 0", FN);
        t_end = dist / lead_speed;
    }
    u->t_end = t_end;
    memset(o, 0, sizeof *o);
    o->dt = bl_lua_optnumber_field(L, 1, FN, "dt", 0);
    /* default sampling 0.1 ms (every step when dt is larger): a 1e-5 s run keeps a tenth */
    o->every = bl_lua_optnumber_field(L, 1, FN, "every", 1e-4);
    if (!(o->dt >= 0) || !isfinite(o->dt)) bl_lua_errorf(L, "%s: field 'dt' = %g must be >= 0 s", FN, o->dt);
    if (!(o->every >= 0) || !isfinite(o->every))
        bl_lua_errorf(L, "%s: field 'every' = %g must be >= 0 s", FN, o->every);
    if (t_end >= 0) {
        bl_lua_check_steps(L, FN, dist >= 0 ? "fields 'distance' (over the speed) and 'dt'"
                                            : "fields 't_end' and 'dt'", t_end, o->dt, "steps");
        /* sampling finer than the step records every step */
        bl_lua_check_steps(L, FN, dist >= 0 ? "fields 'distance' (over the speed) and 'every'"
                                            : "fields 't_end' and 'every'", t_end,
                           o->every > o->dt ? o->every : o->dt, "history rows");
    }
    o->quiet = !bl_lua_optboolean_field(L, 1, FN, "progress", 1);
}

/* method = "direct": Newmark on the full FE model (sim_direct.h), moving forces only */
static int direct_new(lua_State *L, bl_model *model, const lsim_nodes *nb, bl_sim_load *lds,
                      const int *lfirst, int nl, const lprobe *pr, int np)
{
    bl_ctx *ctx = bl_lua_ctx(L);
    if (lua_getfield(L, 1, "wheelsets") != LUA_TNIL)
        luaL_error(L, "%s: method = \"direct\" runs moving forces only (no wheelsets)", FN);
    lua_pop(L, 1);
    lsim *u = lua_newuserdatauv(L, sizeof *u, 0);
    memset(u, 0, sizeof *u);
    luaL_setmetatable(L, SIM_T);
    int damping = bl_lua_optboolean_field(L, 1, FN, "damping", 1);
    if (bl_direct_new(ctx, model, damping, &u->d)) return bl_lua_fail(L, FN);
    for (int k = 0; k < nl; k++) {
        lds[k].path = nb->v + lfirst[k];
        if (bl_direct_add_load(u->d, &lds[k]) < 0) return bl_lua_fail(L, FN);
    }
    for (int i = 0; i < np; i++)
        if (pr[i].nf) luaL_error(L, "%s: probes.%s: stress probes need the modal run", FN, pr[i].name);
        else if (pr[i].n) luaL_error(L, "%s: probes.%s: points along a path need the modal run (give a node)", FN, pr[i].name);
        else if (bl_direct_add_probe(u->d, pr[i].name, nb->v[pr[i].first]) < 0) return bl_lua_fail(L, FN);
    run_opts(L, u, nl ? lds[0].speed : 0, &u->o);
    if (!(u->o.dt > 0)) luaL_error(L, "%s: method = \"direct\" needs 'dt'", FN);
    return 1;
}

/* ---- constructor ---------------------------------------------------------------------------- */

static int l_simulation(lua_State *L)
{
    static const char *const keys[] = { "model", "modes", "layout", "rails", "loads", "wheelsets",
                                        "t_end", "distance", "dt", "every", "probes", "progress",
                                        "method", "damping", NULL };
    static const char *const methods[] = { "modal", "direct", NULL };
    bl_lua_checkopts(L, 1, FN, keys);
    int direct = bl_lua_optenum_field(L, 1, FN, "method", methods, 0) == 1;
    lua_settop(L, 1);
    bl_ctx *ctx = bl_lua_ctx(L);
    if (lua_getfield(L, 1, "model") == LUA_TNIL) luaL_error(L, "%s: missing required field 'model'", FN);
    bl_lua_checkudata_field(L, -1, FN, "model", "ballast.Model");
    bl_model *model = bl_lua_checkmodel(L, -1);
    bl_modes *modes = NULL;
    if (lua_getfield(L, 1, "modes") == LUA_TNIL) {
        if (!direct) luaL_error(L, "%s: missing required field 'modes'", FN);
    } else if (direct) {
        luaL_error(L, "%s: method = \"direct\" integrates the full FE model: do not give 'modes'", FN);
    } else {
        bl_lua_checkudata_field(L, -1, FN, "modes", "ballast.Modes");
        modes = bl_lua_checkmodes(L, -1);
    }
    if (!direct && lua_getfield(L, 1, "damping") != LUA_TNIL)
        luaL_error(L, "%s: 'damping' is for method = \"direct\" (the modal run takes the modes' damping)", FN);
    lua_settop(L, 1);
    lsim_nodes nb = { 0 };
    lua_newtable(L);
    nb.keep = lua_gettop(L);
    int rails[2][2];
    collect_rails(L, &nb, model->nnodes, rails);
    int nws = lua_getfield(L, 1, "wheelsets") == LUA_TTABLE ? (int)luaL_len(L, -1) : 0;
    lua_pop(L, 1);
    if (nws && (rails[0][1] < 2 || rails[1][1] < 2))
        luaL_error(L, "%s: wheelsets need both rails: give layout (from ballast.track / "
                   "ballast.bridge) or rails = { right = {...}, left = {...} }", FN);
    /* loads */
    int nl = 0;
    bl_sim_load *lds = NULL;
    int *lfirst = NULL;
    if (lua_getfield(L, 1, "loads") != LUA_TNIL) {
        if (!lua_istable(L, -1)) luaL_error(L, "%s: loads must be a list of load tables", FN);
        nl = (int)luaL_len(L, -1);
        lds = lua_newuserdatauv(L, (size_t)(nl + 1) * sizeof *lds, 0);
        lua_rawseti(L, nb.keep, nb.nkeep++ + 1);
        lfirst = lua_newuserdatauv(L, (size_t)(nl + 1) * sizeof *lfirst, 0);
        lua_rawseti(L, nb.keep, nb.nkeep++ + 1);
        for (int k = 0; k < nl; k++) {
            if (lua_geti(L, -1, k + 1) != LUA_TTABLE) luaL_error(L, "%s: loads[%d] must be a table", FN, k + 1);
            read_load(L, lua_gettop(L), k + 1, &nb, model->nnodes, rails, &lds[k], &lfirst[k]);
            lua_pop(L, 1);
        }
    }
    lua_pop(L, 1);
    lprobe *pr = NULL;
    int np = collect_probes(L, &nb, model, rails, &pr);
    /* the table collect_probes left on the stack keeps the probe names alive */
    if (nb.n == 0) luaL_error(L, "%s: nothing to run: give loads, wheelsets or probes", FN);
    if (direct) return direct_new(L, model, &nb, lds, lfirst, nl, pr, np);
    /* the adapter: rows of all these nodes in one pass */
    bl_modes_rows *rows = NULL;
    if (bl_modes_rows_from_model(ctx, modes, model, nb.v, nb.n, 0, &rows))
        return bl_lua_fail(L, "ballast.simulation: modes");
    lsim *u = lua_newuserdatauv(L, sizeof *u, 2);
    memset(u, 0, sizeof *u);
    luaL_setmetatable(L, SIM_T);
    lua_createtable(L, 0, 2);          /* user value 2: the model and modes, for the results */
    lua_getfield(L, 1, "model");
    lua_setfield(L, -2, "model");
    lua_getfield(L, 1, "modes");
    lua_setfield(L, -2, "modes");
    lua_setiuservalue(L, -2, 2);
    u->model = model, u->modes = modes;
    if (bl_sim_new(ctx, rows, &u->s)) return bl_lua_fail(L, FN);
    for (int k = 0; k < nl; k++) {
        int *slots = lua_newuserdatauv(L, (size_t)lds[k].npath * sizeof(int), 0);
        for (int i = 0; i < lds[k].npath; i++) slots[i] = lfirst[k] + i;
        lds[k].path = slots;
        int st = bl_sim_add_load(u->s, &lds[k]);
        lua_pop(L, 1);
        if (st < 0) return bl_lua_fail(L, FN);
    }
    if (bl_lua_sim_stress_probes(L, u, pr, np)) return bl_lua_fail(L, FN);
    for (int i = 0; i < np; i++)
        if (pr[i].nf) {
            continue;                  /* a stress probe (above) */
        } else if (pr[i].n == 0) {
            if (bl_sim_add_probe(u->s, pr[i].name, pr[i].first) < 0) return bl_lua_fail(L, FN);
        } else {
            int *slots = lua_newuserdatauv(L, (size_t)pr[i].n * sizeof(int), 0);
            for (int j = 0; j < pr[i].n; j++) slots[j] = pr[i].first + j;
            int st = bl_sim_add_probe_at(u->s, pr[i].name, slots, pr[i].n, pr[i].x);
            lua_pop(L, 1);
            if (st < 0) return bl_lua_fail(L, FN);
        }
    if (bl_lua_sim_wheelsets(L, u, rails)) return bl_lua_fail(L, FN);
    bl_sim_opts o;
    run_opts(L, u, bl_sim_lead_speed(u->s), &o);
    if (bl_sim_init(u->s, &o)) return bl_lua_fail(L, FN);
    if (bl_sim_warning(u->s)) fprintf(stderr, "%s: warning: %s\n", FN, bl_sim_warning(u->s));
    return 1;
}

/* ---- history to Lua --------------------------------------------------------------------------- */

static int hist_write_csv(lua_State *L)
{
    lsim *u = checksim(L, lua_upvalueindex(1));
    const char *path = luaL_checkstring(L, 2);
    if (bl_hist_write_csv(u->s ? bl_sim_history(u->s) : bl_direct_history(u->d), path))
        return bl_lua_fail(L, "history:write_csv");
    lua_settop(L, 1);
    return 1;
}

/* navigate/create the table for the dotted path prefix of name at table t; pushes the leaf's
 * parent and returns the last segment */
static const char *descend(lua_State *L, int t, const char *name, char *seg, size_t n)
{
    lua_pushvalue(L, t);
    const char *p = name;
    for (;;) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        if (len >= n) len = n - 1;
        memcpy(seg, p, len);
        seg[len] = 0;
        if (!dot) return seg;
        char *end;
        long idx = strtol(seg, &end, 10);
        int num = *seg && !*end;
        if (num) lua_geti(L, -1, idx);
        else lua_getfield(L, -1, seg);
        if (!lua_istable(L, -1)) {
            lua_pop(L, 1);
            lua_newtable(L);
            lua_pushvalue(L, -1);
            if (num) lua_seti(L, -3, idx);
            else lua_setfield(L, -3, seg);
        }
        lua_remove(L, -2);
        p = dot + 1;
    }
}

static void push_history(lua_State *L, int simidx)
{
    lsim *u = checksim(L, simidx);
    const bl_hist *h = u->s ? bl_sim_history(u->s) : bl_direct_history(u->d);
    simidx = lua_absindex(L, simidx);
    lua_newtable(L);
    int t = lua_gettop(L);
    char seg[96];
    for (int c = 0; c < h->ncol; c++) {
        const char *leaf = descend(L, t, h->name[c], seg, sizeof seg);
        lua_createtable(L, h->nrow, 0);
        for (int r = 0; r < h->nrow; r++) lua_pushnumber(L, h->col[c][r]), lua_rawseti(L, -2, r + 1);
        char *end;
        long idx = strtol(leaf, &end, 10);
        if (*leaf && !*end) lua_seti(L, -2, idx);
        else lua_setfield(L, -2, leaf);
        lua_pop(L, 1);
    }
    lua_createtable(L, 0, 1);   /* metatable with write_csv and plot bound to this run */
    lua_createtable(L, 0, 2);
    lua_pushvalue(L, simidx);
    lua_pushcclosure(L, hist_write_csv, 1);
    lua_setfield(L, -2, "write_csv");
    lua_pushvalue(L, simidx);
    lua_pushcclosure(L, bl_lua_sim_hist_plot, 1);
    lua_setfield(L, -2, "plot");
    bl_lua_sim_hist_methods(L, simidx);
    lua_setfield(L, -2, "__index");
    lua_setmetatable(L, t);
}

/* ---- methods ----------------------------------------------------------------------------------- */

/* sim:run([t_end]) -> history; Ctrl-C stops with the history kept (h.interrupted = true) */
static int m_run(lua_State *L)
{
    lsim *u = checksim(L, 1);
    double t_end = luaL_optnumber(L, 2, u->t_end);
    if (!(t_end >= 0)) luaL_error(L, "Simulation:run: no end time: give t_end or distance to "
                                  "ballast.simulation, or sim:run(t_end)");
    double t0 = u->s ? bl_sim_time(u->s) : bl_direct_time(u->d);
    bl_lua_check_steps(L, "Simulation:run", "the end time", t_end - t0,
                       u->s ? bl_sim_step_size(u->s) : u->o.dt, "steps");
    int st = u->s ? bl_sim_run(u->s, t_end) : bl_direct_run(u->d, &u->o, t_end);
    if (st && st != BL_EINTR) {
        /* a derailment stops the run: the events printed first, then the error */
        char msg[512];
        snprintf(msg, sizeof msg, "%s", bl_ctx_message(bl_lua_ctx(L)));
        push_history(L, 1);
        bl_lua_sim_events(L, u, -1);
        return luaL_error(L, "Simulation:run: %s", msg);
    }
    push_history(L, 1);
    bl_lua_sim_events(L, u, -1);
    if (st == BL_EINTR) {
        fprintf(stderr, "ballast.simulation: %s at t = %.6g s; history kept\n",
                bl_ctx_message(bl_lua_ctx(L)), u->s ? bl_sim_time(u->s) : bl_direct_time(u->d));
        lua_pushboolean(L, 1);
        lua_setfield(L, -2, "interrupted");
    }
    return 1;
}

static lsim *checkmodal(lua_State *L, const char *fn)
{
    lsim *u = checksim(L, 1);
    if (!u->s) luaL_error(L, "%s: not available for method = \"direct\"", fn);
    return u;
}

static int m_step(lua_State *L)
{
    lsim *u = checkmodal(L, "Simulation:step");
    lua_Integer n = lua_isnoneornil(L, 2) ? 1
                    : bl_lua_checkcount(L, 2, "Simulation:step", "the step count", 0,
                                        (lua_Integer)BL_LUA_MAX_STEPS);
    if (bl_sim_step(u->s, (int)n)) return bl_lua_fail(L, "Simulation:step");
    lua_pushnumber(L, bl_sim_time(u->s));
    return 1;
}

static int m_time(lua_State *L)
{
    lsim *u = checksim(L, 1);
    lua_pushnumber(L, u->s ? bl_sim_time(u->s) : bl_direct_time(u->d));
    return 1;
}

static int m_history(lua_State *L)
{
    lsim *u = checksim(L, 1);
    push_history(L, 1);
    bl_lua_sim_events(L, u, -1);
    return 1;
}

/* sim:state() -> { t, q, qdot, energy = {...}, loads = { {x, u, force, z_mass, z_osc} } } */
static int m_state(lua_State *L)
{
    lsim *u = checkmodal(L, "Simulation:state");
    bl_sim *s = u->s;
    int n = bl_sim_rows(s)->ncols;
    const double *qd, *q = bl_sim_q(s, &qd);
    lua_newtable(L);
    lua_pushnumber(L, bl_sim_time(s));
    lua_setfield(L, -2, "t");
    lua_pushnumber(L, bl_sim_step_size(s));
    lua_setfield(L, -2, "dt");
    bl_lua_pushvec(L, q, n);
    lua_setfield(L, -2, "q");
    bl_lua_pushvec(L, qd, n);
    lua_setfield(L, -2, "qdot");
    double e[4];
    bl_sim_energy(s, &e[0], &e[1], &e[2], &e[3]);
    lua_newtable(L);
    static const char *const en[] = { "kinetic", "strain", "dissipated", "work" };
    for (int i = 0; i < 4; i++) lua_pushnumber(L, e[i]), lua_setfield(L, -2, en[i]);
    lua_setfield(L, -2, "energy");
    lua_newtable(L);
    double x, uu[3], f[3], zu, zs;
    for (int k = 0; bl_sim_load_state(s, k, &x, uu, f, &zu, &zs) == 0; k++) {
        lua_newtable(L);
        lua_pushnumber(L, x), lua_setfield(L, -2, "x");
        bl_lua_pushvec(L, uu, 3), lua_setfield(L, -2, "u");
        bl_lua_pushvec(L, f, 3), lua_setfield(L, -2, "force");
        lua_pushnumber(L, zu), lua_setfield(L, -2, "z_mass");
        lua_pushnumber(L, zs), lua_setfield(L, -2, "z_osc");
        lua_rawseti(L, -2, k + 1);
    }
    bl_ctx_clear(bl_lua_ctx(L));
    lua_setfield(L, -2, "loads");
    return 1;
}

static int sim_tostring(lua_State *L)
{
    lsim *u = checksim(L, 1);
    if (!u->s) {
        lua_pushfstring(L, "Simulation (direct full-FE Newmark): t = %f s", bl_direct_time(u->d));
        return 1;
    }
    const bl_modes_rows *r = bl_sim_rows(u->s);
    char buf[256];
    snprintf(buf, sizeof buf, "Simulation: t = %.6g s, dt = %.3g s, %d track nodes x %d modal "
             "columns (%d static corrections)", bl_sim_time(u->s), bl_sim_step_size(u->s),
             r->nnodes, r->ncols, r->nenrich);
    lua_pushstring(L, buf);
    return 1;
}

void bl_lua_open_sim(lua_State *L)
{
    static const luaL_Reg methods[] = { { "run", m_run }, { "step", m_step }, { "time", m_time },
                                        { "state", m_state }, { "history", m_history },
                                        { NULL, NULL } };
    static const luaL_Reg meta[] = { { "__gc", sim_gc }, { "__tostring", sim_tostring },
                                     { NULL, NULL } };
    bl_lua_newclass(L, SIM_T, methods, meta);
    bl_lua_open_sim_field(L);
    lua_pushcfunction(L, l_simulation);
    lua_setfield(L, -2, "simulation");
}
