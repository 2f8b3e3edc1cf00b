/*
 * l_model_select.c -- the selection side of the Model binding (split from l_model.c): the
 * ballast.Selection class (+ * - set algebra, list, nodes, kind), the node/element list
 * arguments accepted by the Model methods (a Selection, an index, a table of indices or a set
 * name), Model:select{} and Model:set.  1-based indices in Lua, 0-based in C.
 * See docs/api/model.md.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "l_model.h"
#include "element.h"
#include "model.h"
#include "select.h"

#define SEL_T "ballast.Selection"

typedef struct lsel { int n, is_el; int *items; } lsel;

/* ---- selections ---------------------------------------------------------------------- */

static int sel_gc(lua_State *L)
{
    lsel *s = luaL_checkudata(L, 1, SEL_T);
    free(s->items);
    s->items = NULL; /* freed: push_sel always allocates, so NULL marks a collected one */
    s->n = 0;
    return 0;
}

/* the selection at idx, not freed */
static lsel *check_sel(lua_State *L, int idx)
{
    lsel *s = luaL_checkudata(L, idx, SEL_T);
    if (!s->items) bl_lua_freed(L, idx, SEL_T);
    return s;
}

/* Push a selection copying items[n]; the model userdata at model_idx is its uservalue. */
static lsel *push_sel(lua_State *L, int model_idx, const int *items, int n, int is_el)
{
    model_idx = lua_absindex(L, model_idx);
    lsel *s = lua_newuserdatauv(L, sizeof *s, 1);
    s->n = 0;
    s->is_el = is_el;
    s->items = malloc((size_t)(n > 0 ? n : 1) * sizeof(int));
    luaL_setmetatable(L, SEL_T);
    if (!s->items) luaL_error(L, "ballast.Selection: out of memory");
    if (n > 0) memcpy(s->items, items, (size_t)n * sizeof(int));
    s->n = n;
    lua_pushvalue(L, model_idx);
    lua_setiuservalue(L, -2, 1);
    return s;
}

/* (model, items, n, is_el) -> the selection; run under lua_pcall by the function below */
static int push_sel_protected(lua_State *L)
{
    push_sel(L, 1, lua_touserdata(L, 2), (int)lua_tointeger(L, 3), lua_toboolean(L, 4));
    return 1;
}

void bl_lua_model_push_selection(lua_State *L, int model_idx, bl_model *m, int *items, int n,
                                 int is_el)
{
    /* the copy is made under lua_pcall: items (the core's) is freed whatever happens */
    model_idx = lua_absindex(L, model_idx);
    lua_pushcfunction(L, push_sel_protected);
    lua_pushvalue(L, model_idx);
    lua_pushlightuserdata(L, items);
    lua_pushinteger(L, n);
    lua_pushboolean(L, is_el);
    int st = lua_pcall(L, 4, 1, 0);
    bl_free(m->ctx, items);
    if (st != LUA_OK) lua_error(L);
}

/* A node/element list given as a Selection, a 1-based index, a table of indices or a set
 * name, at stack index idx.  Returns a pointer valid while the value stays on the stack
 * (a temporary userdata is pushed for tables and numbers). */
static const int *toitems(lua_State *L, int idx, bl_model *m, int want_el, const char *fn,
                          const char *what, int *n)
{
    idx = lua_absindex(L, idx);
    int lim = want_el ? m->nel : m->nnodes;
    const char *kind = want_el ? "element" : "node";
    lsel *s = luaL_testudata(L, idx, SEL_T);
    if (s && !s->items) bl_lua_freed(L, idx, SEL_T);
    if (s) {
        if (s->is_el != want_el)
            luaL_error(L, "%s: %s is a selection of %ss, expected %ss", fn, what,
                       s->is_el ? "element" : "node", kind);
        for (int i = 0; i < s->n; i++)
            if (s->items[i] >= lim)
                luaL_error(L, "%s: %s belongs to another model", fn, what);
        *n = s->n;
        lua_pushnil(L);
        return s->items;
    }
    if (lua_type(L, idx) == LUA_TSTRING) {
        int k = bl_model_find_set(m, lua_tostring(L, idx), want_el);
        if (k < 0) luaL_error(L, "%s: %s: no %s set named '%s'", fn, what, kind,
                              bl_lua_safe(L, lua_tostring(L, idx)));
        *n = m->set[k].n;
        lua_pushnil(L);
        return m->set[k].items;
    }
    int cnt = lua_istable(L, idx) ? (int)luaL_len(L, idx) : 1;
    if (!lua_istable(L, idx) && !lua_isinteger(L, idx))
        luaL_error(L, "%s: %s must be a Selection, a %s index, a table of indices or a set "
                   "name, got %s", fn, what, kind, luaL_typename(L, idx));
    int *tmp = lua_newuserdatauv(L, (size_t)(cnt > 0 ? cnt : 1) * sizeof(int), 0);
    for (int i = 0; i < cnt; i++) {
        lua_Integer v;
        if (lua_istable(L, idx)) {
            lua_geti(L, idx, i + 1);
            int ok;
            v = lua_tointegerx(L, -1, &ok);
            lua_pop(L, 1);
            if (!ok) luaL_error(L, "%s: %s[%d] must be an integer index", fn, what, i + 1);
        } else {
            v = lua_tointeger(L, idx);
        }
        if (v < 1 || v > lim)
            luaL_error(L, "%s: %s: %s index %d out of range 1..%d", fn, what, kind, (int)v, lim);
        tmp[i] = (int)v - 1;
    }
    *n = bl_select_sort_unique(tmp, cnt);
    return tmp;
}

const int *bl_lua_model_items_field(lua_State *L, int idx, bl_model *m, int want_el,
                                    const char *fn, const char *f, int *n)
{
    lua_getfield(L, idx, f);
    if (lua_isnil(L, -1)) {
        *n = 0;
        return NULL;
    }
    char what[64];
    snprintf(what, sizeof what, "field '%s'", f);
    const int *it = toitems(L, -1, m, want_el, fn, what, n);
    lua_remove(L, -2); /* the table still references the field's value */
    return it;
}

static int sel_len(lua_State *L)
{
    lua_pushinteger(L, check_sel(L, 1)->n);
    return 1;
}

static int sel_index_get(lua_State *L);

static int sel_combine(lua_State *L, int op, const char *opname)
{
    lsel *a = check_sel(L, 1), *b = check_sel(L, 2);
    lua_getiuservalue(L, 1, 1);
    lua_getiuservalue(L, 2, 1);
    if (!lua_rawequal(L, -1, -2))
        luaL_error(L, "ballast.Selection %s: selections of different models", opname);
    if (a->is_el != b->is_el)
        luaL_error(L, "ballast.Selection %s: a node and an element selection", opname);
    lua_pop(L, 1);
    bl_model *m = bl_lua_checkmodel(L, -1);
    int *out, n;
    if (bl_select_combine(m->ctx, a->items, a->n, b->items, b->n, op, &out, &n))
        return bl_lua_fail(L, "ballast.Selection");
    bl_lua_model_push_selection(L, -1, m, out, n, a->is_el);
    return 1;
}

static int sel_add(lua_State *L) { return sel_combine(L, BL_SEL_UNION, "+"); }
static int sel_mul(lua_State *L) { return sel_combine(L, BL_SEL_INTERSECTION, "*"); }
static int sel_sub(lua_State *L) { return sel_combine(L, BL_SEL_DIFFERENCE, "-"); }

static int sel_tostring(lua_State *L)
{
    lsel *s = check_sel(L, 1);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushfstring(L, "Selection: %d %s%s", s->n, s->is_el ? "element" : "node",
                    s->n == 1 ? "" : "s");
    luaL_addvalue(&b);
    for (int i = 0; i < s->n && i < 8; i++) {
        lua_pushfstring(L, "%s%d", i ? ", " : " [", s->items[i] + 1);
        luaL_addvalue(&b);
    }
    if (s->n) luaL_addstring(&b, s->n > 8 ? ", ...]" : "]");
    luaL_pushresult(&b);
    return 1;
}

/* sel:list() -> table of 1-based indices. */
static int sel_list(lua_State *L)
{
    lsel *s = check_sel(L, 1);
    lua_createtable(L, s->n, 0);
    for (int i = 0; i < s->n; i++) {
        lua_pushinteger(L, s->items[i] + 1);
        lua_seti(L, -2, i + 1);
    }
    return 1;
}

/* sel:nodes() -> node Selection of an element selection (the nodes of its elements);
 * a node selection is returned as is. */
static int sel_nodes(lua_State *L)
{
    lsel *s = check_sel(L, 1);
    if (!s->is_el) {
        lua_settop(L, 1);
        return 1;
    }
    lua_getiuservalue(L, 1, 1);
    bl_model *m = bl_lua_checkmodel(L, -1);
    int *out, n;
    if (bl_select_nodes_of(m, s->items, s->n, &out, &n)) return bl_lua_fail(L, "Selection:nodes");
    bl_lua_model_push_selection(L, -1, m, out, n, 0);
    return 1;
}

static int sel_index_get(lua_State *L)
{
    luaL_checkudata(L, 1, SEL_T);
    const char *key = lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : "";
    if (strcmp(key, "list") == 0) return lua_pushcfunction(L, sel_list), 1;
    if (strcmp(key, "nodes") == 0) return lua_pushcfunction(L, sel_nodes), 1;
    lsel *s = check_sel(L, 1);
    if (lua_isinteger(L, 2)) {
        lua_Integer i = lua_tointeger(L, 2);
        if (i >= 1 && i <= s->n) lua_pushinteger(L, s->items[i - 1] + 1);
        else lua_pushnil(L);
        return 1;
    }
    const char *k = luaL_checkstring(L, 2);
    if (strcmp(k, "list") == 0) lua_pushcfunction(L, sel_list);
    else if (strcmp(k, "nodes") == 0) lua_pushcfunction(L, sel_nodes);
    else if (strcmp(k, "kind") == 0) lua_pushstring(L, s->is_el ? "elements" : "nodes");
    else lua_pushnil(L);
    return 1;
}

/* ---- model:select{} ------------------------------------------------------------------ */

/* Keep the items of cur[*n] satisfying the Lua predicate at fidx: f(x, y, z, index). */
static void filter_where(lua_State *L, int fidx, bl_model *m, int is_el, int *cur, int *n)
{
    int k = 0;
    for (int i = 0; i < *n; i++) {
        double c[3] = {0, 0, 0};
        if (is_el) {
            const bl_element *e = &m->el[cur[i]];
            for (int j = 0; j < e->nn; j++)
                for (int d = 0; d < 3; d++) c[d] += m->x[3 * e->n[j] + d] / e->nn;
        } else {
            memcpy(c, m->x + 3 * cur[i], sizeof c);
        }
        lua_pushvalue(L, fidx);
        for (int d = 0; d < 3; d++) lua_pushnumber(L, c[d]);
        lua_pushinteger(L, cur[i] + 1);
        lua_call(L, 4, 1);
        /* the predicate may have freed the model (getmetatable(m).__gc(m)): m would dangle */
        bl_lua_checkmodel(L, 1);
        if (lua_toboolean(L, -1)) cur[k++] = cur[i];
        lua_pop(L, 1);
    }
    *n = k;
}

/* Intersect cur[*n] (sorted) with the bl_malloc'd core result b[nb] (freed). */
static void intersect_core(bl_model *m, int *cur, int *n, int *b, int nb)
{
    int i = 0, j = 0, k = 0;
    while (i < *n && j < nb) {
        if (cur[i] < b[j]) i++;
        else if (b[j] < cur[i]) j++;
        else {
            cur[k++] = cur[i];
            i++;
            j++;
        }
    }
    *n = k;
    bl_free(m->ctx, b);
}

/* Element centroids inside a box: core selects nodes, we test centroids here. */
static void elements_in_box(bl_model *m, const double lo[3], const double hi[3], double tol,
                            int *cur, int *n)
{
    int k = 0;
    for (int i = 0; i < *n; i++) {
        const bl_element *e = &m->el[cur[i]];
        int in = 1;
        for (int d = 0; d < 3 && in; d++) {
            double c = 0;
            for (int j = 0; j < e->nn; j++) c += m->x[3 * e->n[j] + d] / e->nn;
            in = c >= lo[d] - tol && c <= hi[d] + tol;
        }
        if (in) cur[k++] = cur[i];
    }
    *n = k;
}

static void select_geometry(lua_State *L, bl_model *m, int is_el, double tol, int *cur, int *n)
{
    const char *fn = "Model:select";
    int *b, nb;
    if (lua_getfield(L, 2, "box") != LUA_TNIL) {
        double box[6], *lo = box, *hi = box + 3;
        if (!lua_istable(L, -1)) luaL_error(L, "%s: field 'box' must be {{x0,y0,z0},{x1,y1,z1}}", fn);
        bl_lua_checkmatrix(L, -1, fn, "field 'box'", 2, 3, box);
        for (int d = 0; d < 3; d++)
            if (lo[d] > hi[d]) {
                double t = lo[d];
                lo[d] = hi[d];
                hi[d] = t;
            }
        if (is_el) elements_in_box(m, lo, hi, tol, cur, n);
        else if (bl_select_box(m, lo, hi, tol, &b, &nb)) bl_lua_fail(L, fn);
        else intersect_core(m, cur, n, b, nb);
    }
    lua_pop(L, 1);
    if (lua_getfield(L, 2, "plane") != LUA_TNIL) {
        static const char *const pk[] = {"point", "normal", "tol", NULL};
        double p[3], nr[3];
        bl_lua_checkopts(L, -1, "Model:select plane", pk);
        if (!bl_lua_vec_field(L, -1, "Model:select plane", "point", 3, p) ||
            !bl_lua_vec_field(L, -1, "Model:select plane", "normal", 3, nr))
            luaL_error(L, "%s: field 'plane' needs point = {x,y,z} and normal = {nx,ny,nz}", fn);
        double pt = bl_lua_optfinite_field(L, -1, "Model:select plane", "tol", tol);
        if (is_el) luaL_error(L, "%s: 'plane' selects nodes (use elements = false)", fn);
        if (bl_select_plane(m, p, nr, pt, &b, &nb)) bl_lua_fail(L, fn);
        intersect_core(m, cur, n, b, nb);
    }
    lua_pop(L, 1);
}

int bl_lua_model_select(lua_State *L)
{
    static const char *const keys[] = {"box", "plane", "near", "where", "set", "part",
                                       "elements", "tol", "among", "within", NULL};
    const char *fn = "Model:select";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    int is_el = bl_lua_optboolean_field(L, 2, fn, "elements", 0);
    double tol = bl_lua_optfinite_field(L, 2, fn, "tol", 1e-6);
    int lim = is_el ? m->nel : m->nnodes;
    int *cur = lua_newuserdatauv(L, (size_t)(lim > 0 ? lim : 1) * sizeof(int), 0);
    int n = lim;
    for (int i = 0; i < lim; i++) cur[i] = i;
    int na;
    const int *among = bl_lua_model_items_field(L, 2, m, is_el, fn, "among", &na);
    if (among) {
        memcpy(cur, among, (size_t)na * sizeof(int));
        n = na;
    }
    lua_pop(L, 1);
    const int *set = bl_lua_model_items_field(L, 2, m, is_el, fn, "set", &na);
    if (set) {
        int *cp = bl_malloc(m->ctx, (size_t)(na + 1) * sizeof(int));
        if (!cp) return bl_lua_fail(L, fn);
        memcpy(cp, set, (size_t)na * sizeof(int));
        intersect_core(m, cur, &n, cp, na);
    }
    lua_pop(L, 1);
    const int *win = bl_lua_model_items_field(L, 2, m, 0, fn, "within", &na);
    if (win) {
        if (!is_el) luaL_error(L, "%s: 'within' (nodes) selects elements: add elements = true", fn);
        int *b, nb;
        if (bl_select_elements_within(m, win, na, &b, &nb)) return bl_lua_fail(L, fn);
        intersect_core(m, cur, &n, b, nb);
    }
    lua_pop(L, 1);
    int part = bl_lua_model_named_field(L, 2, fn, "part", m, bl_model_find_part, m->npart, -1);
    if (part >= 0) {
        int *b, nb;
        if (bl_select_elements(m, part, -1, &b, &nb)) return bl_lua_fail(L, fn);
        if (!is_el) {
            int *nodes, nn;
            int st = bl_select_nodes_of(m, b, nb, &nodes, &nn);
            bl_free(m->ctx, b);
            if (st) return bl_lua_fail(L, fn);
            b = nodes;
            nb = nn;
        }
        intersect_core(m, cur, &n, b, nb);
    }
    select_geometry(L, m, is_el, tol, cur, &n);
    if (lua_getfield(L, 2, "where") != LUA_TNIL) {
        if (!lua_isfunction(L, -1))
            luaL_error(L, "%s: field 'where' must be a function(x, y, z, index)", fn);
        filter_where(L, lua_gettop(L), m, is_el, cur, &n);
    }
    lua_pop(L, 1);
    double x[3];
    if (bl_lua_vec_field(L, 2, fn, "near", 3, x)) {
        if (is_el) luaL_error(L, "%s: 'near' selects nodes", fn);
        int k = bl_select_near(m, x, cur, n, NULL);
        n = k >= 0;
        if (k >= 0) cur[0] = k;
    }
    push_sel(L, 1, cur, n, is_el);
    return 1;
}

/* model:set(name, selection) -- store a named node/element set. */
int bl_lua_model_set(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    const char *name = luaL_checkstring(L, 2);
    lsel *s = check_sel(L, 3);
    if (bl_model_set_put(m, name, s->is_el, s->items, s->n) < 0)
        return bl_lua_fail(L, "Model:set");
    return 0;
}


void bl_lua_model_selection_class(lua_State *L)
{
    static const luaL_Reg sel_meta[] = {{"__gc", sel_gc},   {"__len", sel_len},
                                        {"__add", sel_add}, {"__mul", sel_mul},
                                        {"__sub", sel_sub}, {"__tostring", sel_tostring},
                                        {"__index", sel_index_get}, {NULL, NULL}};
    bl_lua_newclass(L, SEL_T, NULL, sel_meta);
}
