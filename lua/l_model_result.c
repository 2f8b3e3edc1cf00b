/*
 * l_model_result.c -- the static-solution side of the Model binding (split from
 * l_model.c): Model:solve_static and the ballast.StaticResult class (displacements,
 * reactions, fields, totals), Model:stresses (hex stress recovery) and Model:export
 * (.inp / .vtu through core/io/io.h).  See docs/api/model.md.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bl_lua.h"
#include "io.h"
#include "l_model.h"
#include "model.h"
#include "recovery.h"
#include "static.h"

#define RES_T "ballast.StaticResult"

typedef struct lres { bl_static_result *r; } lres;

static int res_gc(lua_State *L)
{
    lres *u = luaL_checkudata(L, 1, RES_T);
    bl_static_result_free(bl_lua_ctx(L), &u->r);
    return 0;
}

static bl_static_result *checkres(lua_State *L, int idx)
{
    lres *u = luaL_checkudata(L, idx, RES_T);
    if (!u->r) bl_lua_freed(L, idx, RES_T);
    return u->r;
}

int bl_lua_model_solve_static(lua_State *L)
{
    static const char *const keys[] = {NULL};
    const char *fn = "Model:solve_static";
    bl_model *m = bl_lua_checkmodel(L, 1);
    if (!lua_isnoneornil(L, 2)) bl_lua_checkopts(L, 2, fn, keys);
    lres *u = lua_newuserdatauv(L, sizeof *u, 1);
    u->r = NULL;
    luaL_setmetatable(L, RES_T);
    lua_pushvalue(L, 1);
    lua_setiuservalue(L, -2, 1);
    if (bl_static_solve(m->ctx, m, &u->r)) return bl_lua_fail(L, fn);
    return 1;
}

static int node_arg(lua_State *L, int idx, int nnodes, const char *fn)
{
    lua_Integer i = luaL_checkinteger(L, idx);
    if (i < 1 || i > nnodes) luaL_error(L, "%s: node %d out of range 1..%d", fn, (int)i, nnodes);
    return (int)i - 1;
}

static int push6(lua_State *L, const double *v)
{
    for (int d = 0; d < 6; d++) lua_pushnumber(L, v[d]);
    return 6;
}

static int res_u(lua_State *L)
{
    bl_static_result *r = checkres(L, 1);
    return push6(L, r->u + 6 * node_arg(L, 2, r->nnodes, "StaticResult:u"));
}

static int res_reaction(lua_State *L)
{
    bl_static_result *r = checkres(L, 1);
    return push6(L, r->r + 6 * node_arg(L, 2, r->nnodes, "StaticResult:reaction"));
}

/* Component k of node i: 0..5 displacement, 6 |u|, 7..12 reaction. */
static double res_comp(const bl_static_result *r, int i, int k)
{
    const double *u = r->u + 6 * i;
    if (k < 6) return u[k];
    if (k == 6) return sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    return r->r[6 * i + k - 7];
}

static const char *const RES_FIELDS[] = {"ux", "uy", "uz", "rx", "ry", "rz", "umag", "fx",
                                         "fy", "fz", "mx", "my", "mz", NULL};

static int res_field(lua_State *L)
{
    bl_static_result *r = checkres(L, 1);
    int k = bl_lua_checkenum(L, 2, "StaticResult:field", "the component", RES_FIELDS);
    lua_createtable(L, r->nnodes, 0);
    for (int i = 0; i < r->nnodes; i++) {
        lua_pushnumber(L, res_comp(r, i, k));
        lua_seti(L, -2, i + 1);
    }
    return 1;
}

/* res:max(name) -> value of largest magnitude (signed), node index */
static int res_max(lua_State *L)
{
    bl_static_result *r = checkres(L, 1);
    int k = bl_lua_checkenum(L, 2, "StaticResult:max", "the component", RES_FIELDS), best = 0;
    for (int i = 1; i < r->nnodes; i++)
        if (fabs(res_comp(r, i, k)) > fabs(res_comp(r, best, k))) best = i;
    lua_pushnumber(L, r->nnodes ? res_comp(r, best, k) : 0.0);
    lua_pushinteger(L, best + 1);
    return 2;
}

/* res:total_reaction() -> Fx Fy Fz and moments about the origin Mx My Mz. */
static int res_total(lua_State *L)
{
    bl_static_result *r = checkres(L, 1);
    lua_getiuservalue(L, 1, 1);
    bl_model *m = bl_lua_checkmodel(L, -1);
    double t[6] = {0};
    for (int i = 0; i < r->nnodes && i < m->nnodes; i++) {
        const double *f = r->r + 6 * i, *x = m->x + 3 * i;
        for (int d = 0; d < 6; d++) t[d] += f[d];
        t[3] += x[1] * f[2] - x[2] * f[1];
        t[4] += x[2] * f[0] - x[0] * f[2];
        t[5] += x[0] * f[1] - x[1] * f[0];
    }
    return push6(L, t);
}

static int res_index(lua_State *L)
{
    luaL_checkudata(L, 1, RES_T);
    if (bl_lua_index_method(L, RES_T)) return 1;
    bl_static_result *r = checkres(L, 1);
    const char *k = luaL_checkstring(L, 2);
    if (!strcmp(k, "neq")) lua_pushinteger(L, r->neq);
    else if (!strcmp(k, "nnodes")) lua_pushinteger(L, r->nnodes);
    else if (!strcmp(k, "residual")) lua_pushnumber(L, r->residual);
    else if (!strcmp(k, "time")) lua_pushnumber(L, r->t_assemble + r->t_factor + r->t_solve);
    else {
        luaL_getmetatable(L, RES_T);
        lua_getfield(L, -1, "__methods");
        lua_getfield(L, -1, k);
    }
    return 1;
}

static int res_tostring(lua_State *L)
{
    bl_static_result *r = checkres(L, 1);
    double umax = 0;
    for (int i = 0; i < r->nnodes; i++)
        if (res_comp(r, i, 6) > umax) umax = res_comp(r, i, 6);
    char buf[160];
    snprintf(buf, sizeof buf, "StaticResult: %d DOF, max |u| %.4g m, residual %.2g", r->neq,
             umax, r->residual);
    lua_pushstring(L, buf);
    return 1;
}

/* The displacement field (6 per node) of a StaticResult or of a table of per-node
 * {ux, uy, uz [, rx, ry, rz]} at idx; returns a pointer valid while the pushed value lives. */
static const double *field_arg(lua_State *L, int idx, bl_model *m, const char *fn)
{
    lres *u = luaL_testudata(L, idx, RES_T);
    if (u && u->r) {
        if (u->r->nnodes != m->nnodes)
            luaL_error(L, "%s: the result has %d nodes, the model %d", fn, u->r->nnodes, m->nnodes);
        lua_pushnil(L);
        return u->r->u;
    }
    if (!lua_istable(L, idx))
        luaL_error(L, "%s: expected a StaticResult or a table of per-node displacements", fn);
    if ((int)luaL_len(L, idx) != m->nnodes)
        luaL_error(L, "%s: displacement table has %d entries, the model %d nodes", fn,
                   (int)luaL_len(L, idx), m->nnodes);
    double *v = lua_newuserdatauv(L, (size_t)(m->nnodes ? m->nnodes : 1) * 6 * sizeof(double), 0);
    memset(v, 0, (size_t)(m->nnodes ? m->nnodes : 1) * 6 * sizeof(double));
    for (int i = 0; i < m->nnodes; i++) {
        char what[48];
        snprintf(what, sizeof what, "displacement[%d]", i + 1);
        lua_geti(L, idx, i + 1);
        /* {ux, uy, uz} or all six components; the missing rotations are 0 */
        int k = lua_istable(L, -1) ? (int)luaL_len(L, -1) : 0;
        bl_lua_checkvec(L, -1, fn, what, k < 3 ? 3 : k > 6 ? 6 : k, v + 6 * (size_t)i);
        lua_pop(L, 1);
    }
    return v;
}

/* model:stresses(result [, {part=}]) -> {sxx=..., syy, szz, sxy, syz, szx, vm, exx ... ,
 * count} nodal arrays (averaged over the part's hexes). */
int bl_lua_model_stresses(lua_State *L)
{
    static const char *const keys[] = {"part", NULL};
    static const char *const names[] = {"sxx", "syy", "szz", "sxy", "syz", "szx", "exx",
                                        "eyy", "ezz", "gxy", "gyz", "gzx", "vm",  "count"};
    const char *fn = "Model:stresses";
    bl_model *m = bl_lua_checkmodel(L, 1);
    lua_settop(L, 3); /* field_arg pushes its scratch above the arguments */
    const double *u6 = field_arg(L, 2, m, fn);
    int part = -1;
    if (!lua_isnil(L, 3)) {
        bl_lua_checkopts(L, 3, fn, keys);
        const char *pn = bl_lua_optstring_field(L, 3, fn, "part", NULL);
        if (pn && (part = bl_model_find_part(m, pn)) < 0)
            luaL_error(L, "%s: field 'part': unknown part '%s'", fn, bl_lua_safe(L, pn));
    }
    /* the result tables exist before the core recovery, filled without allocating after */
    lua_createtable(L, 0, 14);
    int out = lua_gettop(L);
    for (int c = 0; c < 14; c++) {
        lua_createtable(L, m->nnodes, 0);
        lua_setfield(L, out, names[c]);
    }
    bl_recovery *r;
    if (bl_recovery_stress(m->ctx, m, u6, part, &r)) return bl_lua_fail(L, fn);
    for (int c = 0; c < 14; c++) {
        lua_getfield(L, out, names[c]);
        for (int i = 0; i < m->nnodes; i++) {
            double v = c < 6 ? r->sig_node[6 * i + c] : c < 12 ? r->eps_node[6 * i + c - 6]
                     : c == 12 ? r->vm_node[i] : r->count[i];
            lua_pushnumber(L, v);
            lua_rawseti(L, -2, i + 1);
        }
        lua_pop(L, 1);
    }
    bl_recovery_free(m->ctx, &r);
    return 1;
}

/* ---- export -------------------------------------------------------------------------- */

static int has_ext(const char *p, const char *ext)
{
    size_t n = strlen(p), e = strlen(ext);
    if (n < e) return 0;
    for (size_t i = 0; i < e; i++) {
        char c = p[n - e + i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != ext[i]) return 0;
    }
    return 1;
}

/* Copy components [c0, c0+nc) of a 6-per-node array into a pushed 3-per-node buffer. */
static double *pick3(lua_State *L, const double *v6, int n, int c0)
{
    double *o = lua_newuserdatauv(L, (size_t)(n ? n : 1) * 3 * sizeof(double), 0);
    for (int i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) o[3 * i + d] = v6[6 * i + c0 + d];
    return o;
}

/* model:export(path [, {result=, binary=}]) -- .inp or .vtu by extension. */
int bl_lua_model_export(lua_State *L)
{
    static const char *const keys[] = {"result", "binary", NULL};
    const char *fn = "Model:export";
    bl_model *m = bl_lua_checkmodel(L, 1);
    const char *path = luaL_checkstring(L, 2);
    int binary = 0;
    bl_io_field f[6];
    int nf = 0;
    if (!lua_isnoneornil(L, 3)) {
        bl_lua_checkopts(L, 3, fn, keys);
        binary = bl_lua_optboolean_field(L, 3, fn, "binary", 0);
        lua_getfield(L, 3, "result");
        if (!lua_isnil(L, -1)) {
            bl_lua_checkudata_field(L, -1, fn, "result", RES_T);
            bl_static_result *r = checkres(L, lua_gettop(L));
            if (r->nnodes != m->nnodes) luaL_error(L, "%s: result of another model", fn);
            f[nf++] = (bl_io_field){"displacement", 3, 0, pick3(L, r->u, m->nnodes, 0)};
            if (bl_model_count_type(m, BL_EL_BEAM2))
                f[nf++] = (bl_io_field){"rotation", 3, 0, pick3(L, r->u, m->nnodes, 3)};
            f[nf++] = (bl_io_field){"reaction", 3, 0, pick3(L, r->r, m->nnodes, 0)};
            if (bl_model_count_type(m, BL_EL_HEX8)) {
                bl_recovery *rc;
                if (bl_recovery_stress(m->ctx, m, r->u, -1, &rc)) return bl_lua_fail(L, fn);
                size_t n = (size_t)(m->nnodes ? m->nnodes : 1);
                double *s = lua_newuserdatauv(L, n * 7 * sizeof(double), 0);
                memcpy(s, rc->sig_node, (size_t)m->nnodes * 6 * sizeof(double));
                memcpy(s + 6 * n, rc->vm_node, (size_t)m->nnodes * sizeof(double));
                bl_recovery_free(m->ctx, &rc);
                f[nf++] = (bl_io_field){"stress", 6, 0, s};
                f[nf++] = (bl_io_field){"von_mises", 1, 0, s + 6 * n};
            }
        }
    }
    int st;
    if (has_ext(path, ".inp")) st = bl_io_write_inp(m, path);
    else if (has_ext(path, ".vtu")) st = bl_io_write_vtu(m, path, f, nf, binary);
    else return luaL_error(L, "%s: unknown file type of '%s' (use .inp or .vtu)", fn, bl_lua_safe(L, path));
    if (st) return bl_lua_fail(L, fn);
    return 0;
}

void bl_lua_model_result_class(lua_State *L)
{
    static const luaL_Reg methods[] = {{"u", res_u}, {"reaction", res_reaction},
                                       {"field", res_field}, {"max", res_max},
                                       {"total_reaction", res_total}, {NULL, NULL}};
    static const luaL_Reg meta[] = {{"__gc", res_gc}, {"__tostring", res_tostring},
                                    {"__index", res_index}, {NULL, NULL}};
    bl_lua_newclass(L, RES_T, methods, meta);
}
