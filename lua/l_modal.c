/*
 * l_modal.c -- Lua binding of the modal solver: Model:modal{}, the ballast.Modes class and
 * ballast.load_modes.  See docs/api/modal.md; the method is docs/theory/modal.md.
 *
 * A Modes userdata owns a bl_modes and a copy of the free-DOF map (equation -> node, DOF)
 * of the model it was computed for, so shapes can be addressed by node.  Node indices and
 * mode numbers are 1-based here (0-based in core).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "bl_lua.h"
#include "io.h"
#include "l_modal.h"
#include "modal.h"
#include "modal_run.h"
#include "modal_truncation.h"
#include "modes.h"

#define MODES_T "ballast.Modes"

typedef struct lmodes {
    bl_modes *m;
    int nnodes;             /* nodes of the model (0 when loaded without a model) */
    int *eq_node;           /* ndof rows: node of each row (global equations), or NULL */
    unsigned char *eq_dof;  /* ndof rows: DOF 0..5 of each row */
} lmodes;

const char *const bl_lua_dof_names[] = {"ux", "uy", "uz", "rx", "ry", "rz", NULL};

static lmodes *checkmodes(lua_State *L, int idx)
{
    lmodes *u = luaL_checkudata(L, idx, MODES_T);
    if (!u->m) bl_lua_freed(L, idx, MODES_T);
    return u;
}

static int modes_gc(lua_State *L)
{
    lmodes *u = luaL_checkudata(L, 1, MODES_T);
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_modes_free(&u->m);
    bl_free(ctx, u->eq_node);
    bl_free(ctx, u->eq_dof);
    u->eq_node = NULL;
    u->eq_dof = NULL;
    return 0;
}

static lmodes *push_modes(lua_State *L)
{
    lmodes *u = lua_newuserdatauv(L, sizeof *u, 2);   /* user values: truncation, stats */
    memset(u, 0, sizeof *u);
    luaL_setmetatable(L, MODES_T);
    return u;
}

/* Copy the equation -> (node, dof) map of a DOF numbering into u. */
static int modes_set_map(bl_ctx *ctx, lmodes *u, const bl_dofmap *d)
{
    u->eq_node = bl_malloc(ctx, sizeof(int) * (size_t)(d->neq > 0 ? d->neq : 1));
    u->eq_dof = bl_malloc(ctx, (size_t)(d->neq > 0 ? d->neq : 1));
    if (!u->eq_node || !u->eq_dof) return BL_ENOMEM;
    memcpy(u->eq_node, d->eq_node, sizeof(int) * (size_t)d->neq);
    memcpy(u->eq_dof, d->eq_dof, (size_t)d->neq);
    u->nnodes = d->nnodes;
    return BL_OK;
}

/* copy the node map of u into v (the rows of v are global equations of u's map) */
static int modes_copy_map(lua_State *L, const lmodes *u, lmodes *v)
{
    v->nnodes = u->nnodes;
    if (!u->eq_node) return 0;
    bl_dofmap d = {.nnodes = u->nnodes, .neq = 0, .eq_node = u->eq_node, .eq_dof = u->eq_dof};
    for (int r = 0; r < u->m->ndof; r++) {
        int g = u->m->rows ? u->m->rows[r] : r;
        d.neq = g + 1 > d.neq ? g + 1 : d.neq;
    }
    return modes_set_map(bl_lua_ctx(L), v, &d);
}

/* Node indices (0-based) from a Selection (its :list()) or a table of 1-based integers, in
 * Lua-owned scratch left on the top of the stack (an error later leaks nothing). */
static int *node_list(lua_State *L, int idx, const char *fn, int nnodes, int *n)
{
    idx = lua_absindex(L, idx);
    if (lua_isuserdata(L, idx)) {
        lua_getfield(L, idx, "list");
        if (!lua_isfunction(L, -1)) luaL_error(L, "%s: expected a node Selection or table", fn);
        lua_pushvalue(L, idx);
        lua_call(L, 1, 1);
    } else {
        if (!lua_istable(L, idx))
            luaL_error(L, "%s: expected a node Selection or a list of node numbers, got %s", fn,
                       luaL_typename(L, idx));
        lua_pushvalue(L, idx);
    }
    int k = (int)luaL_len(L, -1);
    int *v = lua_newuserdatauv(L, sizeof(int) * (size_t)(k > 0 ? k : 1), 0);
    for (int i = 0; i < k; i++) {
        lua_geti(L, -2, i + 1);
        int isint;
        lua_Integer x = lua_tointegerx(L, -1, &isint);
        if (!isint)
            luaL_error(L, "%s: entry %d must be a node number (an integer), got %s", fn, i + 1,
                       luaL_typename(L, -1));
        lua_pop(L, 1);
        if (x < 1 || x > nnodes)
            luaL_error(L, "%s: node %d (entry %d) out of range 1..%d", fn, (int)x, i + 1, nnodes);
        v[i] = (int)x - 1;
    }
    lua_remove(L, -2); /* the list; the scratch stays on top */
    *n = k;
    return v;
}

/* enrich = {nodes = <selection|table>, dofs = {"uz", ...}}: parsed before anything is
 * allocated (Lua errors would leak core objects).  *nodes (0-based) is Lua-owned scratch
 * left on the top of the stack, above the enrich table at idx. */
static void enrich_parse(lua_State *L, int idx, int nnodes, int **nodes, int *nn, int *dmask)
{
    const char *fn = "Model:modal";
    static const char *const keys[] = {"nodes", "dofs", NULL};
    bl_lua_checkopts(L, idx, "Model:modal enrich", keys);
    *dmask = 0;
    if (lua_getfield(L, idx, "dofs") == LUA_TNIL) *dmask = 4;   /* default: uz */
    else {
        if (!lua_istable(L, -1))
            luaL_error(L, "%s: field 'enrich.dofs' must be a list of DOF names, got %s", fn,
                       luaL_typename(L, -1));
        for (int i = 1; i <= (int)luaL_len(L, -1); i++) {
            lua_geti(L, -1, i);
            *dmask |= 1 << bl_lua_checkenum(L, -1, fn, "enrich.dofs entry", bl_lua_dof_names);
            lua_pop(L, 1);
        }
    }
    lua_pop(L, 1);
    if (lua_getfield(L, idx, "nodes") == LUA_TNIL) luaL_error(L, "%s: enrich needs nodes=", fn);
    *nodes = node_list(L, -1, "Model:modal (enrich.nodes)", nnodes, nn);
    lua_remove(L, -2); /* the nodes field */
}

/* Parse Model:modal options into o (ranges, shift, block...).  Returns 1 if damping given. */
static void modal_opts(lua_State *L, bl_modal_opts *o)
{
    const char *fn = "Model:modal";
    bl_modal_opts_default(o);
    int has_count = lua_getfield(L, 2, "count") != LUA_TNIL;
    lua_pop(L, 1);
    o->count = (int)bl_lua_optinteger_field(L, 2, fn, "count", 0);
    if (lua_getfield(L, 2, "range") != LUA_TNIL) {
        double r[2];
        bl_lua_checkvec(L, -1, fn, "field 'range'", 2, r);   /* {f1, f2} [Hz], finite */
        o->fmin = r[0];
        o->fmax = r[1];
        if (has_count) luaL_error(L, "%s: give count or range, not both", fn);
    } else if (!has_count) o->count = 10;
    lua_pop(L, 1);
    if (lua_getfield(L, 2, "shift") != LUA_TNIL) o->shift_set = 1;
    lua_pop(L, 1);
    if (o->shift_set) o->shift = bl_lua_optfinite_field(L, 2, fn, "shift", 0);
    o->block = (int)bl_lua_optinteger_field(L, 2, fn, "block", 0);
    o->tol = bl_lua_optnumber_field(L, 2, fn, "tol", o->tol);
    o->sturm = bl_lua_optboolean_field(L, 2, fn, "sturm", 1);
    /* band = true | false | nil: the shift inside the range (true), below the spectrum
     * (false), or chosen (nil: inside when fmin >= fmax / sqrt 2) -- range solves only */
    int bt = lua_getfield(L, 2, "band");
    if (bt != LUA_TNIL) {
        if (bt != LUA_TBOOLEAN)
            luaL_error(L, "%s: field 'band' must be true (shift inside the range), false (shift "
                       "below the spectrum) or omitted (automatic), got %s", fn, luaL_typename(L, -1));
        if (o->count != 0)
            luaL_error(L, "%s: field 'band' needs range = {fmin, fmax}, not count", fn);
        o->band = lua_toboolean(L, -1) ? 1 : -1;
    }
    lua_pop(L, 1);
}

/* damping = zeta | {z1, z2, ...} | {alpha=, beta=} | "rayleigh" | "full" into o (no
 * allocation of core objects yet, so Lua errors are safe; a per-mode list is Lua-owned
 * scratch left on the stack) */
static void damping_parse(lua_State *L, bl_modal_run_opts *o)
{
    o->damping = BL_MODAL_DAMP_NONE;
    int t = lua_getfield(L, 2, "damping");
    if (t == LUA_TNUMBER) {
        o->damping = BL_MODAL_DAMP_UNIFORM;
        o->zeta = lua_tonumber(L, -1);
    } else if (t == LUA_TSTRING) {
        static const char *const kinds[] = {"rayleigh", "full", NULL};
        o->damping = BL_MODAL_DAMP_MATERIALS +
                     bl_lua_checkenum(L, -1, "Model:modal", "field 'damping'", kinds);
    } else if (t == LUA_TTABLE && lua_getfield(L, -1, "alpha") != LUA_TNIL) {
        static const char *const rk[] = {"alpha", "beta", NULL};
        lua_pop(L, 1);
        bl_lua_checkopts(L, -1, "Model:modal damping", rk);
        o->damping = BL_MODAL_DAMP_RAYLEIGH;
        o->alpha = bl_lua_checknumber_field(L, -1, "Model:modal damping", "alpha");
        o->beta = bl_lua_optnumber_field(L, -1, "Model:modal damping", "beta", 0);
    } else if (t == LUA_TTABLE) {
        lua_pop(L, 1);
        if (lua_getfield(L, -1, "beta") != LUA_TNIL)
            luaL_error(L, "Model:modal: field 'damping' has beta but no alpha: give both "
                       "{alpha =, beta =} (Rayleigh) or a list {zeta1, zeta2, ...}");
        lua_pop(L, 1);
        o->damping = BL_MODAL_DAMP_PERMODE;
        o->z = bl_lua_checkarray(L, -1, "Model:modal", "field 'damping'", 0, &o->nz);
        lua_insert(L, -2); /* Lua-owned scratch, kept below the damping field popped below */
    } else if (t != LUA_TNIL)
        luaL_error(L, "Model:modal: damping must be a number, a list, {alpha=, beta=}, "
                   "\"rayleigh\" or \"full\"");
    lua_pop(L, 1);
}

/* ---- modal-truncation check (core/modal/modal_run.c, modal_truncation.c) ------------ */

/* modes.truncation = { captured =, loads = {captured, static, modal}, rail = {captured,
 * mean, node, nodes}, warning = } as the user value of the Modes at idx; warns on stderr. */
static void trunc_publish(lua_State *L, int idx, const bl_modal_truncation_report *t)
{
    if (t->worst < 0) return;   /* no patterns, or a shifted solve */
    lua_createtable(L, 0, 4);
    lua_pushnumber(L, t->out[3 * t->worst]);
    lua_setfield(L, -2, "captured");
    if (t->has_loads) {
        lua_createtable(L, 0, 3);
        lua_pushnumber(L, t->out[0]), lua_setfield(L, -2, "captured");
        lua_pushnumber(L, t->out[1]), lua_setfield(L, -2, "static");
        lua_pushnumber(L, t->out[2]), lua_setfield(L, -2, "modal");
        lua_setfield(L, -2, "loads");
    }
    if (t->nrail) {
        lua_createtable(L, 0, 4);
        lua_pushnumber(L, t->out[3 * t->wrail]), lua_setfield(L, -2, "captured");
        lua_pushnumber(L, t->mean), lua_setfield(L, -2, "mean");
        lua_pushinteger(L, t->node[t->wrail] + 1), lua_setfield(L, -2, "node");
        lua_pushinteger(L, t->nrail), lua_setfield(L, -2, "nodes");
        lua_setfield(L, -2, "rail");
    }
    if (t->warning[0]) {
        lua_pushstring(L, t->warning);
        lua_setfield(L, -2, "warning");
        fprintf(stderr, "%s\n", t->warning);
    }
    lua_setiuservalue(L, idx, 1);
}

/* modes.stats: where the solve's time went (bl_modal_stats; seconds and counts). */
static void stats_publish(lua_State *L, int idx, const bl_modal_stats *s)
{
    static const char *const tn[] = {"factor", "solves", "products", "orthogonalization",
                                     "rayleigh_ritz", "residuals", "sturm", "sturm_beside",
                                     "total"};
    double tv[] = {s->t_factor, s->t_solve, s->t_mmul, s->t_orth, s->t_rr, s->t_resid,
                   s->t_sturm, s->t_sturm_beside, s->t_total};
    const char *cn[] = {"rhs", "products_columns", "restarts", "second_passes", "purified",
                        "sturm_factorizations", "threads", "band"};
    int cv[] = {s->nsolve_cols, s->nmmul_cols, s->nrestart, s->nreorth, s->purified,
                s->nsturm, s->threads, s->band};
    lua_createtable(L, 0, 20);
    for (size_t i = 0; i < sizeof tv / sizeof tv[0]; i++) {
        lua_pushnumber(L, tv[i]);
        lua_setfield(L, -2, tn[i]);
    }
    for (size_t i = 0; i < sizeof cv / sizeof cv[0]; i++) {
        lua_pushinteger(L, cv[i]);
        lua_setfield(L, -2, cn[i]);
    }
    lua_pushnumber(L, s->nnz_L);
    lua_setfield(L, -2, "nnz_L");
    lua_setiuservalue(L, idx, 2);
}

/* Model:modal{count=, range={f1,f2}, shift=, damping=, enrich=, block=, tol=, sturm=,
 * check=, backend="cholmod"|"slepc", ncv=, band=} */
static int m_modal(lua_State *L)
{
    static const char *const keys[] = {"count", "range", "shift", "damping", "enrich",
                                       "block", "tol", "sturm", "check", "backend", "ncv",
                                       "band", NULL};
    static const char *const backends[] = {"cholmod", "slepc", NULL};
    const char *fn = "Model:modal";
    bl_model *model = bl_lua_checkmodel(L, 1);
    if (lua_isnoneornil(L, 2)) {
        lua_settop(L, 1);
        lua_newtable(L);
    }
    bl_lua_checkopts(L, 2, fn, keys);
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_modal_run_opts o;
    memset(&o, 0, sizeof o);
    modal_opts(L, &o.solve);
    o.backend = bl_lua_optenum_field(L, 2, fn, "backend", backends, BL_MODAL_BACKEND_CHOLMOD);
    o.solve.ncv = (int)bl_lua_optinteger_field(L, 2, fn, "ncv", 0);
    if (o.solve.ncv < 0) luaL_error(L, "%s: ncv = %d must be >= 0 (0: automatic)", fn, o.solve.ncv);
    /* the truncation check needs the serial factorization: off by default with slepc */
    o.check = bl_lua_optboolean_field(L, 2, fn, "check", o.backend == BL_MODAL_BACKEND_CHOLMOD);
    int *enodes = NULL, enn = 0, emask = 0;
    if (lua_getfield(L, 2, "enrich") != LUA_TNIL) {
        enrich_parse(L, -1, model->nnodes, &enodes, &enn, &emask);
        lua_remove(L, -2); /* the enrich table; the node scratch stays */
    } else
        lua_pop(L, 1);
    o.enrich_nodes = enodes, o.enrich_nn = enn, o.enrich_dofs = (unsigned)emask;
    damping_parse(L, &o);
    lmodes *u = push_modes(L);   /* exists before the core allocates anything */
    int ui = lua_gettop(L);
    bl_modal_run_result r;
    if (bl_modal_run(ctx, model, &o, &r)) return bl_lua_fail(L, fn);
    u->m = r.modes, u->eq_node = r.eq_node, u->eq_dof = r.eq_dof, u->nnodes = r.nnodes;
    r.modes = NULL, r.eq_node = NULL, r.eq_dof = NULL;   /* now the userdata's */
    trunc_publish(L, ui, &r.trunc);   /* (raises only when Lua runs out of memory) */
    stats_publish(L, ui, &r.stats);
    bl_modal_run_result_free(ctx, &r, 0);
    lua_settop(L, ui);
    return 1;
}

/* model:fingerprint() -> the 16-hex-digit FNV-1a fingerprint a modes file is checked
 * against (bl_modal_fingerprint): equal for equal nodes, constraints, elements, materials,
 * sections, whatever process built the model. */
static int m_fingerprint(lua_State *L)
{
    char hex[17];
    snprintf(hex, sizeof hex, "%016llx",
             (unsigned long long)bl_modal_fingerprint(bl_lua_checkmodel(L, 1)));
    lua_pushstring(L, hex);
    return 1;
}

/* The bl_modes of a ballast.Modes at idx (raises a type error otherwise); borrowed. */
struct bl_modes *bl_lua_checkmodes(lua_State *L, int idx) { return checkmodes(L, idx)->m; }

int bl_lua_modes_row(lua_State *L, int idx, const char *fn, const char *field, int node,
                     int dof)
{
    lmodes *u = checkmodes(L, idx);
    if (!u->eq_node) luaL_error(L, "%s: no node map (load the modes with their model)", fn);
    if (node < 1 || node > u->nnodes)
        luaL_error(L, "%s: field '%s' = %d is out of range 1..%d", fn, field, node, u->nnodes);
    for (int r = 0; r < u->m->ndof; r++) {
        int g = u->m->rows ? u->m->rows[r] : r;
        if (u->eq_node[g] == node - 1 && u->eq_dof[g] == dof) return r;
    }
    return luaL_error(L, "%s: field '%s' = %d: DOF %s of that node is constrained or not in "
                      "the basis", fn, field, node, bl_lua_dof_names[dof]);
}

/* modes:save(path) */
static int modes_save(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    if (bl_modes_save(u->m, luaL_checkstring(L, 2))) return bl_lua_fail(L, "Modes:save");
    lua_settop(L, 1);
    return 1;
}

/* ballast.load_modes(path [, model]) */
static int l_load_modes(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_model *model = lua_isnoneornil(L, 2) ? NULL : bl_lua_checkmodel(L, 2);
    uint64_t fp = model ? bl_modal_fingerprint(model) : 0;
    lmodes *u = push_modes(L);
    if (bl_modes_load(ctx, path, model ? &fp : NULL, &u->m))
        return bl_lua_fail(L, "ballast.load_modes");
    if (model) {
        bl_dofmap *d = NULL;
        int st = bl_dof_number(ctx, model, &d);
        if (!st && d->neq != u->m->ndof)
            st = bl_ctx_error(ctx, BL_ESTATE, "%s has %d rows, the model has %d free DOF", path,
                              u->m->ndof, d->neq);
        if (!st) st = modes_set_map(ctx, u, d);
        bl_dof_free(ctx, &d);
        if (st) return bl_lua_fail(L, "ballast.load_modes");
    }
    return 1;
}

/* modes:shape(j, node) -> ux, uy, uz, rx, ry, rz of mode j at node (absent/fixed DOF: 0) */
static int modes_shape(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    int j = (int)luaL_checkinteger(L, 2), node = (int)luaL_checkinteger(L, 3);
    if (j < 1 || j > u->m->ncols)
        return luaL_error(L, "Modes:shape: mode %d out of range 1..%d", j, u->m->ncols);
    if (!u->eq_node)
        return luaL_error(L, "Modes:shape: no node map (load the modes with their model)");
    if (node < 1 || node > u->nnodes)
        return luaL_error(L, "Modes:shape: node %d out of range 1..%d", node, u->nnodes);
    double v[6] = {0};
    const double *p = bl_modes_shape(u->m, j - 1);
    for (int r = 0; r < u->m->ndof; r++) {
        int g = u->m->rows ? u->m->rows[r] : r;
        if (u->eq_node[g] == node - 1) v[u->eq_dof[g]] = p[r];
    }
    for (int d = 0; d < 6; d++) lua_pushnumber(L, v[d]);
    return 6;
}

/* modes:displacements(q) -> {ux1, uy1, uz1, ux2, ...} (3 per model node) of u = Phi q, for q
 * the ncols modal coordinates (a table, e.g. sim:state().q).  Constrained DOF are 0. */
static int modes_displacements(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    const char *fn = "Modes:displacements";
    if (!u->eq_node) return luaL_error(L, "%s: no node map (load the modes with their model)", fn);
    luaL_checktype(L, 2, LUA_TTABLE);
    int nq = (int)luaL_len(L, 2), n = u->m->ncols;
    if (nq != n)
        return luaL_error(L, "%s: q has %d entries, the basis has %d columns (modes + static "
                          "corrections)", fn, nq, n);
    double *q = lua_newuserdatauv(L, sizeof(double) * (size_t)(n + 1), 0);
    double *v = lua_newuserdatauv(L, sizeof(double) * (size_t)(u->m->ndof + 1), 0);
    for (int k = 0; k < n; k++) {
        lua_geti(L, 2, k + 1);
        int ok;
        q[k] = lua_tonumberx(L, -1, &ok);
        if (!ok || !isfinite(q[k]))
            return luaL_error(L, "%s: q[%d] must be a finite number", fn, k + 1);
        lua_pop(L, 1);
    }
    if (bl_modes_superpose(u->m, q, n, 1, v)) return bl_lua_fail(L, fn);
    lua_createtable(L, 3 * u->nnodes, 0);
    for (int i = 1; i <= 3 * u->nnodes; i++) lua_pushnumber(L, 0), lua_seti(L, -2, i);
    for (int r = 0; r < u->m->ndof; r++) {
        int g = u->m->rows ? u->m->rows[r] : r, nd = u->eq_node[g], d = u->eq_dof[g];
        if (nd >= 0 && d < 3) lua_pushnumber(L, v[r]), lua_seti(L, -2, 3 * nd + d + 1);
    }
    return 1;
}

/* modes:truncate(n) -> Modes with the first n eigenmodes (no static corrections) */
static int modes_truncate(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    const char *fn = "Modes:truncate";
    lua_Integer n = luaL_checkinteger(L, 2);
    if (n < 1 || n > u->m->nmodes)
        return luaL_error(L, "%s: n = %d out of range 1..%d (the eigenmodes of this basis)", fn,
                          (int)n, u->m->nmodes);
    lmodes *v = push_modes(L);
    if (bl_modes_truncate(u->m, (int)n, &v->m) || modes_copy_map(L, u, v)) return bl_lua_fail(L, fn);
    return 1;
}

/* modes:set_damping(zeta | {zeta_1, ...}) -> modes (modal damping ratios, in place) */
static int modes_set_damping(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    const char *fn = "Modes:set_damping";
    int st;
    if (lua_type(L, 2) == LUA_TNUMBER) {
        st = bl_modes_damping_uniform(u->m, lua_tonumber(L, 2));
    } else if (lua_istable(L, 2)) {
        int n = (int)luaL_len(L, 2);
        if (n < 1) return luaL_error(L, "%s: an empty list of damping ratios", fn);
        double *z = lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
        bl_lua_checkvec(L, 2, fn, "zeta", n, z);
        st = bl_modes_damping_permode(u->m, z, n);
    } else {
        return luaL_error(L, "%s: give a damping ratio zeta >= 0 (e.g. 0.03) or a list per mode, "
                          "got %s", fn, luaL_typename(L, 2));
    }
    if (st) return bl_lua_fail(L, fn);
    lua_settop(L, 1);
    return 1;
}

/* modes:restrict(nodes) -> Modes with only the rows of those nodes (nodal elimination) */
static int modes_restrict(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    const char *fn = "Modes:restrict";
    if (!u->eq_node) return luaL_error(L, "%s: no node map (load with the model)", fn);
    int nn = 0, *nodes = node_list(L, 2, fn, u->nnodes, &nn), ns = 0;
    /* Lua-owned scratch: nothing leaks if a call below raises */
    unsigned char *want = lua_newuserdatauv(L, (size_t)u->nnodes + 1, 0);
    int *sel = lua_newuserdatauv(L, sizeof(int) * (size_t)(u->m->ndof > 0 ? u->m->ndof : 1), 0);
    memset(want, 0, (size_t)u->nnodes + 1);
    for (int i = 0; i < nn; i++) want[nodes[i]] = 1;
    for (int r = 0; r < u->m->ndof; r++) {
        int g = u->m->rows ? u->m->rows[r] : r;
        if (u->eq_node[g] >= 0 && want[u->eq_node[g]]) sel[ns++] = r; /* -1: internal */
    }
    lmodes *v = push_modes(L);
    int st = bl_modes_restrict(u->m, sel, ns, &v->m);
    if (!st) st = modes_copy_map(L, u, v);
    if (st) return bl_lua_fail(L, fn);
    return 1;
}

/* modes:participation(dir) -> gamma{}, meff{} for a unit rigid translation along dir. */
static int modes_participation(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    static const char *const dirs[] = {"x", "y", "z", NULL};
    int d = bl_lua_checkenum(L, 2, "Modes:participation", "the direction", dirs);
    lua_Integer nm = u->m->ncols;
    luaL_checktype(L, 3, LUA_TUSERDATA);
    bl_model *model = bl_lua_checkmodel(L, 3);
    bl_ctx *ctx = bl_lua_ctx(L);
    /* Lua-owned scratch, allocated before the assembly exists (nothing leaks on a raise) */
    size_t n = (size_t)(u->m->ndof > 0 ? u->m->ndof : 1);
    double *r = lua_newuserdatauv(L, 2 * n * sizeof(double), 0), *mr = r + n;
    double *g = lua_newuserdatauv(L, 2 * (size_t)(nm + 1) * sizeof(double), 0), *me = g + nm + 1;
    bl_assembly *a = NULL;
    int st = bl_assembly_new(ctx, model, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_M);
    if (!st && (a->dof->neq != u->m->ndof || u->m->rows))
        st = bl_ctx_error(ctx, BL_ESTATE, "Modes:participation: modes (%d rows) do not match "
                          "the model (%d free DOF)", u->m->ndof, a->dof->neq);
    if (!st) {
        memset(mr, 0, n * sizeof(double));
        memset(g, 0, 2 * (size_t)(nm + 1) * sizeof(double));
        for (int i = 0; i < a->dof->neq; i++) r[i] = a->dof->eq_dof[i] == d ? 1.0 : 0.0;
        bl_assembly_symv(a->M, r, mr);
        bl_modes_participation(u->m, mr, g, me);
    }
    bl_assembly_free(&a);
    if (st) return bl_lua_fail(L, "Modes:participation");
    bl_lua_pushvec(L, g, (int)nm);
    bl_lua_pushvec(L, me, (int)nm);
    return 2;
}

/* modes:write_vtu(path, model [, {modes = {1, 2, ...}, binary = true}]) -- the mesh with
 * point fields "mode_<j>" (ux, uy, uz of mode j, mass-normalized) and "freq" in the names */
static int modes_write_vtu(lua_State *L)
{
    static const char *const keys[] = {"modes", "binary", NULL};
    const char *fn = "Modes:write_vtu";
    lmodes *u = checkmodes(L, 1);
    const char *path = luaL_checkstring(L, 2);
    bl_model *model = bl_lua_checkmodel(L, 3);
    int binary = 1, nsel = u->m->ncols < 20 ? u->m->ncols : 20, sel[64];
    for (int j = 0; j < nsel; j++) sel[j] = j;
    if (!lua_isnoneornil(L, 4)) {
        bl_lua_checkopts(L, 4, fn, keys);
        binary = bl_lua_optboolean_field(L, 4, fn, "binary", 1);
        if (lua_getfield(L, 4, "modes") != LUA_TNIL) {
            if (!lua_istable(L, -1))
                luaL_error(L, "%s: field 'modes' must be a list of mode numbers, got %s", fn,
                           luaL_typename(L, -1));
            nsel = (int)luaL_len(L, -1);
            if (nsel > 64) luaL_error(L, "%s: at most 64 modes per file", fn);
            for (int i = 0; i < nsel; i++) {
                lua_geti(L, -1, i + 1);
                int isint;
                lua_Integer jj = lua_tointegerx(L, -1, &isint);
                if (!isint)
                    luaL_error(L, "%s: field 'modes'[%d] must be a mode number (an integer)", fn,
                               i + 1);
                if (jj < 1 || jj > u->m->ncols)
                    bl_lua_errorf(L, "%s: mode %lld out of range 1..%d", fn, (long long)jj, u->m->ncols);
                int j = (int)jj;
                sel[i] = j - 1;
                lua_pop(L, 1);
            }
        }
        lua_pop(L, 1);
    }
    if (!u->eq_node || u->nnodes != model->nnodes)
        return luaL_error(L, "%s: the modes do not belong to this model (%d nodes vs %d)", fn,
                          u->nnodes, model->nnodes);
    size_t nn = (size_t)model->nnodes;
    double *data = calloc(nn * 3 * (size_t)(nsel > 0 ? nsel : 1), sizeof(double));
    bl_io_field *f = calloc((size_t)(nsel > 0 ? nsel : 1), sizeof *f);
    char (*names)[48] = calloc((size_t)(nsel > 0 ? nsel : 1), sizeof *names);
    if (!data || !f || !names) {
        free(data), free(f), free(names);
        return luaL_error(L, "%s: out of memory", fn);
    }
    for (int i = 0; i < nsel; i++) {
        const double *p = bl_modes_shape(u->m, sel[i]);
        double *d = data + nn * 3 * (size_t)i;
        for (int r = 0; r < u->m->ndof; r++) {
            int g = u->m->rows ? u->m->rows[r] : r;
            if (u->eq_dof[g] < 3) d[3 * (size_t)u->eq_node[g] + u->eq_dof[g]] = p[r];
        }
        snprintf(names[i], sizeof names[i], "mode_%d_%.4gHz", sel[i] + 1, u->m->freq[sel[i]]);
        f[i].name = names[i];
        f[i].ncomp = 3;
        f[i].data = d;
    }
    int st = bl_io_write_vtu(model, path, f, nsel, binary);
    free(data), free(f), free(names);
    if (st) return bl_lua_fail(L, fn);
    lua_settop(L, 1);
    return 1;
}

static int modes_index(lua_State *L)
{
    luaL_checkudata(L, 1, MODES_T);
    if (bl_lua_index_method(L, MODES_T)) return 1; /* a freed object's methods say "freed" */
    lmodes *u = checkmodes(L, 1);
    const char *k = luaL_checkstring(L, 2);
    bl_modes *m = u->m;
    if (!strcmp(k, "frequencies")) bl_lua_pushvec(L, m->freq, m->nmodes);
    else if (!strcmp(k, "enrich_frequencies")) bl_lua_pushvec(L, m->freq + m->nmodes, m->nenrich);
    else if (!strcmp(k, "lambda")) bl_lua_pushvec(L, m->lambda, m->ncols);
    else if (!strcmp(k, "residuals")) bl_lua_pushvec(L, m->resid, m->ncols);
    else if (!strcmp(k, "zeta")) bl_lua_pushvec(L, m->zeta, m->ncols);
    else if (!strcmp(k, "count")) lua_pushinteger(L, m->nmodes);
    else if (!strcmp(k, "nenrich")) lua_pushinteger(L, m->nenrich);
    else if (!strcmp(k, "ndof")) lua_pushinteger(L, m->ndof);
    else if (!strcmp(k, "orth_error")) lua_pushnumber(L, m->orth_err);
    else if (!strcmp(k, "sturm_count")) lua_pushinteger(L, m->sturm_count);
    else if (!strcmp(k, "truncation")) lua_getiuservalue(L, 1, 1);
    else if (!strcmp(k, "stats")) lua_getiuservalue(L, 1, 2);
    else if (!strcmp(k, "max_residual")) {
        double r = 0;
        for (int j = 0; j < m->nmodes; j++) r = fmax(r, m->resid[j]);
        lua_pushnumber(L, r);
    } else {
        luaL_getmetatable(L, MODES_T);
        lua_getfield(L, -1, "__methods");
        lua_getfield(L, -1, k);
    }
    return 1;
}

static int modes_tostring(lua_State *L)
{
    lmodes *u = checkmodes(L, 1);
    bl_modes *m = u->m;
    /* frequencies with 5 significant digits (lua_pushfstring's %f prints 14) */
    char buf[160];
    snprintf(buf, sizeof buf, "Modes: %d modes (%.5g - %.5g Hz) + %d static corrections, %d rows",
             m->nmodes, m->nmodes ? m->freq[0] : 0.0, m->nmodes ? m->freq[m->nmodes - 1] : 0.0,
             m->nenrich, m->ndof);
    lua_pushstring(L, buf);
    return 1;
}

static int modes_len(lua_State *L)
{
    lua_pushinteger(L, checkmodes(L, 1)->m->nmodes);
    return 1;
}

void bl_lua_open_modal(lua_State *L)
{
    static const luaL_Reg methods[] = {{"save", modes_save}, {"shape", modes_shape},
                                       {"displacements", modes_displacements},
                                       {"restrict", modes_restrict},
                                       {"participation", modes_participation},
                                       {"write_vtu", modes_write_vtu},
                                       {"receptance", bl_lua_modes_receptance},
                                       {"truncate", modes_truncate},
                                       {"set_damping", modes_set_damping}, {NULL, NULL}};
    static const luaL_Reg meta[] = {{"__gc", modes_gc}, {"__index", modes_index},
                                    {"__tostring", modes_tostring}, {"__len", modes_len},
                                    {NULL, NULL}};
    bl_lua_newclass(L, MODES_T, methods, meta);
    bl_lua_model_addmethod(L, "modal", m_modal);
    bl_lua_model_addmethod(L, "fingerprint", m_fingerprint);
    lua_pushcfunction(L, l_load_modes);
    lua_setfield(L, -2, "load_modes");
}
