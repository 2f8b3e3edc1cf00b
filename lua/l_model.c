/*
 * l_model.c -- Lua binding of the FE model: ballast.model() (ballast.import is in l_io.c), the
 * ballast.Model builder methods (material, section, part, block, beam, spring, mass),
 * fix/load/gravity, inspection (node, element, count, mass_of, fields) and registration.
 * Selections (ballast.Selection, Model:select, Model:set) are in l_model_select.c;
 * solve_static (ballast.StaticResult), stresses and export in l_model_result.c.
 * 1-based indices in Lua, 0-based in C.
 * Other bindings add Model methods with bl_lua_model_addmethod (e.g. model:modal{}).
 * See docs/api/model.md.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "l_model.h"
#include "dof.h"
#include "element.h"
#include "element_kind.h"
#include "mesher.h"
#include "model.h"
#include "select.h"

#define MODEL_T "ballast.Model"

typedef struct lmodel { bl_model *m; } lmodel;

static const char *const HEX_NAMES[] = {"full", "incompatible", "tbw", NULL};
static const char *const DIR_NAMES[] = {"x", "y", "z", "axial", NULL};

/* ---- model userdata ------------------------------------------------------------------ */

bl_model *bl_lua_checkmodel(lua_State *L, int idx)
{
    lmodel *u = luaL_checkudata(L, idx, MODEL_T);
    if (!u->m) bl_lua_freed(L, idx, MODEL_T);
    return u->m;
}

static int model_gc(lua_State *L)
{
    lmodel *u = luaL_checkudata(L, 1, MODEL_T);
    bl_model_free(&u->m);
    return 0;
}

static void model_class(lua_State *L);

struct bl_model **bl_lua_newmodel(lua_State *L)
{
    model_class(L);
    lmodel *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->m = NULL;
    luaL_setmetatable(L, MODEL_T);
    return &u->m;
}

static int l_model_new(lua_State *L)
{
    static const char *const keys[] = {"merge_tol", "beam_solid", "beam_solid_scale",
                                       "incompatible", NULL};
    static const char *const bs[] = {"curl", "fix", "none", NULL};
    static const char *const inc[] = {"condensed", "global", NULL};
    double tol = 1e-8;
    int mode = BL_BEAMSOLID_CURL, incompat = BL_INCOMPAT_CONDENSED;
    double scale = 1.0;
    if (!lua_isnoneornil(L, 1)) {
        bl_lua_checkopts(L, 1, "ballast.model", keys);
        tol = bl_lua_optnumber_field(L, 1, "ballast.model", "merge_tol", 1e-8);
        if (!(tol >= 0)) luaL_error(L, "ballast.model: field 'merge_tol' must be >= 0");
        mode = bl_lua_optenum_field(L, 1, "ballast.model", "beam_solid", bs, 0);
        scale = bl_lua_optnumber_field(L, 1, "ballast.model", "beam_solid_scale", 1.0);
        if (!(scale > 0) || !isfinite(scale))
            luaL_error(L, "ballast.model: field 'beam_solid_scale' must be > 0");
        incompat = bl_lua_optenum_field(L, 1, "ballast.model", "incompatible", inc, 0);
    }
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_model **pm = bl_lua_newmodel(L), *m = *pm = bl_model_new(ctx);
    if (!m) return bl_lua_fail(L, "ballast.model");
    m->merge_tol = tol;
    m->beam_solid = mode;
    m->beam_solid_scale = scale;
    m->incompatible_dofs = incompat;
    return 1;
}

/* ---- small helpers ------------------------------------------------------------------- */

int bl_lua_model_named_field(lua_State *L, int idx, const char *fn, const char *f, bl_model *m,
                             int (*find)(const bl_model *, const char *), int n, int def)
{
    const char *name = bl_lua_optstring_field(L, idx, fn, f, NULL);
    if (!name) {
        if (def == -2 && n == 1) return 0; /* the only one */
        if (def == -2)
            luaL_error(L, "%s: field '%s' is required (the model has %d)", fn, f, n);
        return def;
    }
    int k = find(m, name);
    if (k < 0) luaL_error(L, "%s: field '%s': unknown %s '%s'", fn, f, f, bl_lua_safe(L, name));
    return k;
}

/* Part by name in field 'part', created if missing (hex variant from field 'hex'). */
static int part_field(lua_State *L, int idx, const char *fn, bl_model *m)
{
    const char *name = bl_lua_optstring_field(L, idx, fn, "part", "default");
    int k = bl_model_find_part(m, name);
    if (k >= 0) return k;
    int hv = 0;
    if (lua_getfield(L, idx, "hex") != LUA_TNIL) hv = -1;
    lua_pop(L, 1);
    if (hv < 0) hv = bl_lua_optenum_field(L, idx, fn, "hex", HEX_NAMES, 0);
    k = bl_model_add_part(m, name, hv);
    if (k < 0) bl_lua_fail(L, fn);
    return k;
}

/* ---- catalogues ---------------------------------------------------------------------- */

static int m_material(lua_State *L)
{
    static const char *const keys[] = {"name", "E", "nu", "rho", "alpha", "beta", NULL};
    const char *fn = "Model:material";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    bl_material t;
    memset(&t, 0, sizeof t);
    snprintf(t.name, sizeof t.name, "%s", bl_lua_optstring_field(L, 2, fn, "name", ""));
    t.E = bl_lua_checknumber_field(L, 2, fn, "E");
    t.nu = bl_lua_checknumber_field(L, 2, fn, "nu");
    t.rho = bl_lua_checknumber_field(L, 2, fn, "rho");
    t.alpha = bl_lua_optnumber_field(L, 2, fn, "alpha", 0);
    t.beta = bl_lua_optnumber_field(L, 2, fn, "beta", 0);
    int k = bl_model_add_material(m, &t);
    if (k < 0) return bl_lua_fail(L, fn);
    lua_pushstring(L, m->mat[k].name);
    return 1;
}

/* Fill shape-derived properties from rectangle = {b, h} or isection = {h, bf, tf, tw}. */
static void section_shape(lua_State *L, const char *fn, bl_section *t)
{
    double v[4];
    static const char *const shapes[] = {"rectangle", "isection"};
    static const int want[] = {2, 4};
    for (int s = 0; s < 2; s++) {
        if (lua_getfield(L, 2, shapes[s]) != LUA_TNIL) {
            char what[32];
            snprintf(what, sizeof what, "field '%s'", shapes[s]);
            bl_lua_checkvec(L, -1, fn, what, want[s], v);
            for (int i = 0; i < want[s]; i++)
                if (!(v[i] > 0)) luaL_error(L, "%s: %s[%d] must be > 0 [m]", fn, what, i + 1);
            if (s == 0) bl_section_rectangle(v[0], v[1], t);
            else bl_section_isection(v[0], v[1], v[2], v[3], t);
        }
        lua_pop(L, 1);
    }
}

static int m_section(lua_State *L)
{
    static const char *const keys[] = {"name", "A", "Iyy", "Izz", "J", "ky", "kz", "k",
                                       "orient", "rectangle", "isection", NULL};
    const char *fn = "Model:section";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    bl_section t;
    memset(&t, 0, sizeof t);
    t.ky = t.kz = 5.0 / 6.0;
    section_shape(L, fn, &t);
    snprintf(t.name, sizeof t.name, "%s", bl_lua_optstring_field(L, 2, fn, "name", ""));
    t.A = bl_lua_optfinite_field(L, 2, fn, "A", t.A);
    t.Iyy = bl_lua_optfinite_field(L, 2, fn, "Iyy", t.Iyy);
    t.Izz = bl_lua_optfinite_field(L, 2, fn, "Izz", t.Izz);
    t.J = bl_lua_optfinite_field(L, 2, fn, "J", t.J);
    double k = bl_lua_optfinite_field(L, 2, fn, "k", -1);
    if (k >= 0) t.ky = t.kz = k;
    t.ky = bl_lua_optfinite_field(L, 2, fn, "ky", t.ky);
    t.kz = bl_lua_optfinite_field(L, 2, fn, "kz", t.kz);
    bl_lua_vec_field(L, 2, fn, "orient", 3, t.orient);
    int r = bl_model_add_section(m, &t);
    if (r < 0) return bl_lua_fail(L, fn);
    lua_pushstring(L, m->sec[r].name);
    return 1;
}

static int m_part(lua_State *L)
{
    static const char *const keys[] = {"name", "hex", NULL};
    const char *fn = "Model:part";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    const char *name = bl_lua_optstring_field(L, 2, fn, "name", "");
    int hv = bl_lua_optenum_field(L, 2, fn, "hex", HEX_NAMES, 0);
    int k = bl_model_add_part(m, name, hv);
    if (k < 0) return bl_lua_fail(L, fn);
    lua_pushstring(L, m->part[k].name);
    return 1;
}

/* ---- mesher -------------------------------------------------------------------------- */

/* Integer triple field (cells per direction) or a number for all three. */
static void int3_field(lua_State *L, const char *fn, const char *f, int v[3], double *dv,
                       double def)
{
    int t = lua_getfield(L, 2, f);
    if (t == LUA_TNIL) {
        for (int d = 0; d < 3; d++) {
            if (v) v[d] = (int)def;
            if (dv) dv[d] = def;
        }
    } else if (t == LUA_TNUMBER) {
        for (int d = 0; d < 3; d++) {
            if (v) v[d] = (int)lua_tointeger(L, -1);
            if (dv) dv[d] = lua_tonumber(L, -1);
        }
    } else if (t == LUA_TTABLE) {
        for (int d = 0; d < 3; d++) {
            lua_geti(L, -1, d + 1);
            int ok;
            double x = lua_tonumberx(L, -1, &ok);
            if (!ok) luaL_error(L, "%s: field '%s'[%d] must be a number", fn, f, d + 1);
            if (v) {
                if (x != floor(x)) luaL_error(L, "%s: field '%s'[%d] must be an integer", fn, f, d + 1);
                v[d] = (int)x;
            }
            if (dv) dv[d] = x;
            lua_pop(L, 1);
        }
    } else {
        luaL_error(L, "%s: field '%s' must be a number or a table of 3, got %s", fn, f,
                   luaL_typename(L, -1));
    }
    lua_pop(L, 1);
}

static void block_corners(lua_State *L, const char *fn, bl_block_opts *o)
{
    if (lua_getfield(L, 2, "corners") != LUA_TNIL) {
        if (!lua_istable(L, -1) || luaL_len(L, -1) != 8)
            luaL_error(L, "%s: field 'corners' must hold 8 points {x, y, z} (C3D8 order)", fn);
        bl_lua_checkmatrix(L, -1, fn, "field 'corners'", 8, 3, &o->corner[0][0]);
        lua_pop(L, 1);
        if (lua_getfield(L, 2, "box") != LUA_TNIL)
            luaL_error(L, "%s: give either 'corners' or 'box', not both", fn);
        lua_pop(L, 1);
        return;
    }
    lua_pop(L, 1);
    if (lua_getfield(L, 2, "box") == LUA_TNIL)
        luaL_error(L, "%s: field 'corners' (8 points) or 'box' ({x0,y0,z0},{x1,y1,z1}) required", fn);
    double box[6], *lo = box, *hi = box + 3;
    bl_lua_checkmatrix(L, -1, fn, "field 'box'", 2, 3, box);
    lua_pop(L, 1);
    for (int a = 0; a < 8; a++) {
        o->corner[a][0] = (a == 1 || a == 2 || a == 5 || a == 6) ? hi[0] : lo[0];
        o->corner[a][1] = (a == 2 || a == 3 || a == 6 || a == 7) ? hi[1] : lo[1];
        o->corner[a][2] = a >= 4 ? hi[2] : lo[2];
    }
}

static int m_block(lua_State *L)
{
    static const char *const keys[] = {"corners", "box", "n", "ratio", "material", "part",
                                       "hex", "merge", NULL};
    const char *fn = "Model:block";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    bl_block_opts o;
    memset(&o, 0, sizeof o);
    block_corners(L, fn, &o);
    if (lua_getfield(L, 2, "n") == LUA_TNIL) luaL_error(L, "%s: field 'n' (cells per direction) is required", fn);
    lua_pop(L, 1);
    int3_field(L, fn, "n", o.n, NULL, 1);
    int3_field(L, fn, "ratio", NULL, o.ratio, 1.0);
    o.mat = bl_lua_model_named_field(L, 2, fn, "material", m, bl_model_find_material, m->nmat,
                                     -2);
    o.part = part_field(L, 2, fn, m);
    o.variant = -1;
    if (lua_getfield(L, 2, "hex") != LUA_TNIL) o.variant = bl_lua_optenum_field(L, 2, fn, "hex", HEX_NAMES, 0);
    lua_pop(L, 1);
    int *nodes, nn, merge = bl_lua_optboolean_field(L, 2, fn, "merge", 1);
    double tol = m->merge_tol;
    if (!merge) m->merge_tol = -1;
    int st = bl_mesh_block(m, &o, NULL, &nodes, &nn);
    m->merge_tol = tol;
    if (st) return bl_lua_fail(L, fn);
    bl_lua_model_push_selection(L, 1, m, nodes, nn, 0);
    return 1;
}

static int m_beam(lua_State *L)
{
    static const char *const keys[] = {"points", "from", "to", "n", "section", "material",
                                       "part", "merge", NULL};
    const char *fn = "Model:beam";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    int np = 0;
    double *pts;
    if (lua_getfield(L, 2, "points") != LUA_TNIL) {
        if (!lua_istable(L, -1)) luaL_error(L, "%s: field 'points' must be a table of points", fn);
        np = (int)luaL_len(L, -1);
        pts = lua_newuserdatauv(L, (size_t)(np > 0 ? np : 1) * 3 * sizeof(double), 0);
        bl_lua_checkmatrix(L, -2, fn, "field 'points'", np, 3, pts);
    } else {
        pts = lua_newuserdatauv(L, 6 * sizeof(double), 0);
        if (!bl_lua_vec_field(L, 2, fn, "from", 3, pts) ||
            !bl_lua_vec_field(L, 2, fn, "to", 3, pts + 3))
            luaL_error(L, "%s: give 'points' = {{x,y,z}, ...} or 'from' and 'to'", fn);
        np = 2;
    }
    /* at most 10^6 elements per segment (a finer beam is no mesh anyone needs; the limit keeps
     * the node count of a many-segment path in an int) */
    lua_Integer n = bl_lua_optcount_field(L, 2, fn, "n", 1, 1, 1000000);
    int sec = bl_lua_model_named_field(L, 2, fn, "section", m, bl_model_find_section, m->nsec,
                                       -2);
    int mat = bl_lua_model_named_field(L, 2, fn, "material", m, bl_model_find_material, m->nmat,
                                       -2);
    int part = part_field(L, 2, fn, m);
    int *nodes, nn, merge = bl_lua_optboolean_field(L, 2, fn, "merge", 1);
    double tol = m->merge_tol;
    if (!merge) m->merge_tol = -1;
    int st = bl_mesh_beam(m, pts, np, (int)n, mat, sec, part, NULL, &nodes, &nn);
    m->merge_tol = tol;
    if (st) return bl_lua_fail(L, fn);
    lua_createtable(L, nn, 0); /* second result: the nodes in path order */
    for (int i = 0; i < nn; i++) {
        lua_pushinteger(L, nodes[i] + 1);
        lua_seti(L, -2, i + 1);
    }
    bl_select_sort_unique(nodes, nn);
    bl_lua_model_push_selection(L, 1, m, nodes, nn, 0);
    lua_insert(L, -2);
    return 2;
}

/* model:spring{a=, b= | ground=true, k=, c=, dir=} -> number of springs.  With a and b
 * selections each node of a is paired with the nearest node of b. */
static int m_spring(lua_State *L)
{
    static const char *const keys[] = {"a", "b", "ground", "k", "c", "dir", "part", NULL};
    const char *fn = "Model:spring";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    double k = bl_lua_optnumber_field(L, 2, fn, "k", 0), c = bl_lua_optnumber_field(L, 2, fn, "c", 0);
    int ground = bl_lua_optboolean_field(L, 2, fn, "ground", 0);
    int dir = bl_lua_optenum_field(L, 2, fn, "dir", DIR_NAMES, ground ? BL_DIR_Z : BL_DIR_AXIAL);
    int part = part_field(L, 2, fn, m);
    int na, nb = 0;
    const int *a = bl_lua_model_items_field(L, 2, m, 0, fn, "a", &na);
    if (!a) luaL_error(L, "%s: field 'a' (nodes) is required", fn);
    const int *b = bl_lua_model_items_field(L, 2, m, 0, fn, "b", &nb);
    if (!b && !ground) luaL_error(L, "%s: give 'b' (nodes) or ground = true", fn);
    if (b && ground) luaL_error(L, "%s: give either 'b' or ground = true, not both", fn);
    int cnt = 0;
    for (int i = 0; i < na; i++) {
        int j = b ? bl_select_near(m, m->x + 3 * a[i], b, nb, NULL) : -1;
        if (b && j < 0) luaL_error(L, "%s: field 'b' is empty", fn);
        if (bl_mesh_spring(m, a[i], j, dir, k, c, part) < 0) return bl_lua_fail(L, fn);
        cnt++;
    }
    lua_pushinteger(L, cnt);
    return 1;
}

static int m_mass(lua_State *L)
{
    static const char *const keys[] = {"at", "m", "total", "part", NULL};
    const char *fn = "Model:mass";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    double mass = bl_lua_checknumber_field(L, 2, fn, "m");
    int total = bl_lua_optboolean_field(L, 2, fn, "total", 0);
    int part = part_field(L, 2, fn, m);
    int n;
    const int *at = bl_lua_model_items_field(L, 2, m, 0, fn, "at", &n);
    if (!at || n == 0) luaL_error(L, "%s: field 'at' (nodes) is required and not empty", fn);
    for (int i = 0; i < n; i++)
        if (bl_mesh_mass(m, at[i], total ? mass / n : mass, part) < 0) return bl_lua_fail(L, fn);
    lua_pushinteger(L, n);
    return 1;
}

/* model:merge{tol=} -> number of nodes merged into earlier coincident ones */
static int m_merge(lua_State *L)
{
    static const char *const keys[] = {"tol", NULL};
    const char *fn = "Model:merge";
    bl_model *m = bl_lua_checkmodel(L, 1);
    double tol = m->merge_tol > 0 ? m->merge_tol : 1e-8;
    if (!lua_isnoneornil(L, 2)) {
        bl_lua_checkopts(L, 2, fn, keys);
        tol = bl_lua_optfinite_field(L, 2, fn, "tol", tol);
    }
    int n;
    if (bl_mesh_merge_nodes(m, tol, &n)) return bl_lua_fail(L, fn);
    lua_pushinteger(L, n);
    return 1;
}

/* ---- constraints and loads ----------------------------------------------------------- */

/* DOF mask from "all", "u", "r", "ux", ... or a table/comma list of those. */
static unsigned parse_dofs(lua_State *L, const char *fn, const char *s)
{
    static const char *const names[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
    unsigned mask = 0;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", s);
    for (char *t = strtok(buf, ", "); t; t = strtok(NULL, ", ")) {
        unsigned b = 0;
        if (!strcmp(t, "all")) b = 0x3f;
        else if (!strcmp(t, "u")) b = 0x7;
        else if (!strcmp(t, "r")) b = 0x38;
        for (int d = 0; d < 6; d++)
            if (!strcmp(t, names[d])) b = 1u << d;
        if (!b) luaL_error(L, "%s: field 'dof': unknown DOF '%s' (use ux uy uz rx ry rz, u, r or all)", fn,
                           bl_lua_safe(L, t));
        mask |= b;
    }
    return mask;
}

static unsigned dof_field(lua_State *L, const char *fn)
{
    unsigned mask = 0;
    int t = lua_getfield(L, 2, "dof");
    if (t == LUA_TNIL) mask = 0x3f;
    else if (t == LUA_TSTRING) mask = parse_dofs(L, fn, lua_tostring(L, -1));
    else if (t == LUA_TTABLE) {
        for (lua_Integer i = 1; i <= luaL_len(L, -1); i++) {
            lua_geti(L, -1, i);
            if (!lua_isstring(L, -1)) luaL_error(L, "%s: field 'dof'[%d] must be a string", fn, (int)i);
            mask |= parse_dofs(L, fn, lua_tostring(L, -1));
            lua_pop(L, 1);
        }
    } else luaL_error(L, "%s: field 'dof' must be a string or a table of strings", fn);
    lua_pop(L, 1);
    return mask;
}

static int m_fix(lua_State *L)
{
    static const char *const keys[] = {"nodes", "dof", "value", NULL};
    const char *fn = "Model:fix";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    unsigned mask = dof_field(L, fn);
    double v = bl_lua_optnumber_field(L, 2, fn, "value", 0), v6[6];
    for (int d = 0; d < 6; d++) v6[d] = v;
    int n;
    const int *nodes = bl_lua_model_items_field(L, 2, m, 0, fn, "nodes", &n);
    if (!nodes) luaL_error(L, "%s: field 'nodes' is required", fn);
    for (int i = 0; i < n; i++)
        if (bl_model_fix(m, nodes[i], mask, v6)) return bl_lua_fail(L, fn);
    lua_pushinteger(L, n);
    return 1;
}

static int m_load(lua_State *L)
{
    static const char *const keys[] = {"nodes", "force", "moment", "total", NULL};
    const char *fn = "Model:load";
    bl_model *m = bl_lua_checkmodel(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    double f6[6] = {0};
    int has = bl_lua_vec_field(L, 2, fn, "force", 3, f6);
    has |= bl_lua_vec_field(L, 2, fn, "moment", 3, f6 + 3);
    if (!has) luaL_error(L, "%s: give 'force' = {fx, fy, fz} [N] and/or 'moment' [N m]", fn);
    int total = bl_lua_optboolean_field(L, 2, fn, "total", 0);
    int n;
    const int *nodes = bl_lua_model_items_field(L, 2, m, 0, fn, "nodes", &n);
    if (!nodes || n == 0) luaL_error(L, "%s: field 'nodes' is required and not empty", fn);
    if (total)
        for (int d = 0; d < 6; d++) f6[d] /= n;
    for (int i = 0; i < n; i++)
        if (bl_model_add_load(m, nodes[i], f6)) return bl_lua_fail(L, fn);
    lua_pushinteger(L, n);
    return 1;
}

/* model:gravity{gx, gy, gz} [m/s^2]; returns the current vector when called without. */
static int m_gravity(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    if (!lua_isnoneornil(L, 2)) {
        double g[3];
        luaL_checktype(L, 2, LUA_TTABLE);
        lua_pushnil(L);
        while (lua_next(L, 2)) {
            lua_pop(L, 1);
            if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1 || lua_tointeger(L, -1) > 3)
                luaL_error(L, "Model:gravity: expected {gx, gy, gz} [m/s^2], found key %s",
                           lua_tostring(L, -1) ? lua_tostring(L, -1) : luaL_typename(L, -1));
        }
        bl_lua_checkvec(L, 2, "Model:gravity", "the acceleration", 3, g);
        memcpy(m->gravity, g, sizeof g);
        m->revision++;
    }
    for (int d = 0; d < 3; d++) lua_pushnumber(L, m->gravity[d]);
    return 3;
}

/* ---- inspection ---------------------------------------------------------------------- */

/* "24118" -> "24 118" */
static void thousands(char *buf, size_t n, long long v)
{
    char t[32];
    snprintf(t, sizeof t, "%lld", v);
    size_t len = strlen(t), o = 0;
    for (size_t i = 0; i < len && o + 2 < n; i++) {
        if (i && (len - i) % 3 == 0 && t[i - 1] != '-') buf[o++] = ' ';
        buf[o++] = t[i];
    }
    buf[o] = 0;
}

static int m_tostring(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    const char *const *tn = bl_element_names;
    static const int order[] = {BL_EL_HEX8, BL_EL_BEAM2, BL_EL_SPRING, BL_EL_MASS};
    luaL_Buffer b;
    char n1[32], n2[32], line[160];
    luaL_buffinit(L, &b);
    thousands(n1, sizeof n1, m->nnodes);
    int ndof = bl_dof_count(m->ctx, m); /* what the solvers number (dof.c) */
    if (ndof < 0) snprintf(n2, sizeof n2, "?");
    else thousands(n2, sizeof n2, ndof);
    snprintf(line, sizeof line, "Model: %s nodes, %s DOF", n1, n2);
    luaL_addstring(&b, line);
    for (int k = 0; k < 4; k++) {
        int c = bl_model_count_type(m, order[k]);
        if (!c) continue;
        thousands(n1, sizeof n1, c);
        snprintf(line, sizeof line, ", %s %s", tn[order[k]], n1);
        luaL_addstring(&b, line);
    }
    if (m->npart) {
        luaL_addstring(&b, "; parts: ");
        for (int p = 0; p < m->npart && p < 12; p++) {
            if (p) luaL_addstring(&b, ", ");
            luaL_addstring(&b, m->part[p].name);
        }
        if (m->npart > 12) luaL_addstring(&b, ", ...");
    }
    snprintf(line, sizeof line, "; mass %.3g kg", bl_model_part_mass(m, -1));
    luaL_addstring(&b, line);
    luaL_pushresult(&b);
    return 1;
}

static int node_arg(lua_State *L, int idx, int nnodes, const char *fn)
{
    lua_Integer i = luaL_checkinteger(L, idx);
    if (i < 1 || i > nnodes) luaL_error(L, "%s: node %d out of range 1..%d", fn, (int)i, nnodes);
    return (int)i - 1;
}

/* model:node(i) -> x, y, z, id */
static int m_node(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    int i = node_arg(L, 2, m->nnodes, "Model:node");
    for (int d = 0; d < 3; d++) lua_pushnumber(L, m->x[3 * i + d]);
    lua_pushinteger(L, m->node_id[i]);
    return 4;
}

/* model:element(i) -> {type=, id=, part=, material=, section=, nodes={...}} */
static int m_element(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    lua_Integer i = luaL_checkinteger(L, 2);
    if (i < 1 || i > m->nel) luaL_error(L, "Model:element: %d out of range 1..%d", (int)i, m->nel);
    const bl_element *e = &m->el[i - 1];
    lua_createtable(L, 0, 8);
    lua_pushstring(L, bl_model_type_name(e->type));
    lua_setfield(L, -2, "type");
    lua_pushinteger(L, e->id);
    lua_setfield(L, -2, "id");
    lua_pushstring(L, m->part[e->part].name);
    lua_setfield(L, -2, "part");
    if (e->mat >= 0) lua_pushstring(L, m->mat[e->mat].name), lua_setfield(L, -2, "material");
    if (e->sec >= 0) lua_pushstring(L, m->sec[e->sec].name), lua_setfield(L, -2, "section");
    if (e->type == BL_EL_SPRING) {
        lua_pushnumber(L, e->k), lua_setfield(L, -2, "k");
        lua_pushnumber(L, e->c), lua_setfield(L, -2, "c");
        lua_pushstring(L, DIR_NAMES[e->dir]), lua_setfield(L, -2, "dir");
    }
    if (e->type == BL_EL_MASS) lua_pushnumber(L, e->m), lua_setfield(L, -2, "m");
    lua_createtable(L, e->nn, 0);
    for (int j = 0; j < e->nn; j++) {
        lua_pushinteger(L, e->n[j] + 1);
        lua_seti(L, -2, j + 1);
    }
    lua_setfield(L, -2, "nodes");
    return 1;
}

/* model:count(type) -> number of elements of "hex8" / "beam" / "spring" / "mass" */
static int m_count(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    int k = bl_lua_checkenum(L, 2, "Model:count", "the element type", bl_element_names);
    lua_pushinteger(L, bl_model_count_type(m, k));
    return 1;
}

/* model:mass_of(part) -> kg (nil part: whole model) */
static int m_mass_of(lua_State *L)
{
    bl_model *m = bl_lua_checkmodel(L, 1);
    int p = -1;
    if (!lua_isnoneornil(L, 2)) {
        p = bl_model_find_part(m, luaL_checkstring(L, 2));
        if (p < 0) luaL_error(L, "Model:mass_of: unknown part '%s'", bl_lua_safe(L, lua_tostring(L, 2)));
    }
    lua_pushnumber(L, bl_model_part_mass(m, p));
    return 1;
}

static void push_names(lua_State *L, int n, const char *base, size_t stride)
{
    lua_createtable(L, n, 0);
    if (!base) return;
    for (int i = 0; i < n; i++) {
        lua_pushstring(L, base + (size_t)i * stride);
        lua_seti(L, -2, i + 1);
    }
}

static int m_index(lua_State *L)
{
    luaL_checkudata(L, 1, MODEL_T);
    if (bl_lua_index_method(L, MODEL_T)) return 1;
    bl_model *m = bl_lua_checkmodel(L, 1);
    const char *k = luaL_checkstring(L, 2);
    if (!strcmp(k, "nnodes")) lua_pushinteger(L, m->nnodes);
    else if (!strcmp(k, "nelements")) lua_pushinteger(L, m->nel);
    else if (!strcmp(k, "ndof")) {
        int nd = bl_dof_count(m->ctx, m); /* what the solvers number (dof.c) */
        if (nd < 0) bl_lua_fail(L, "Model.ndof");
        lua_pushinteger(L, nd);
    }
    /* total_mass, not mass: a "mass" property hid the method Model:mass (issue 18) */
    else if (!strcmp(k, "total_mass")) lua_pushnumber(L, bl_model_part_mass(m, -1));
    else if (!strcmp(k, "merge_tol")) lua_pushnumber(L, m->merge_tol);
    else if (!strcmp(k, "parts")) push_names(L, m->npart, m->part ? m->part[0].name : NULL, sizeof(bl_part));
    else if (!strcmp(k, "materials")) push_names(L, m->nmat, m->mat ? m->mat[0].name : NULL, sizeof(bl_material));
    else if (!strcmp(k, "sections")) push_names(L, m->nsec, m->sec ? m->sec[0].name : NULL, sizeof(bl_section));
    else {
        luaL_getmetatable(L, MODEL_T);
        lua_getfield(L, -1, "__methods");
        lua_getfield(L, -1, k);
    }
    return 1;
}

/* ---- registration -------------------------------------------------------------------- */

static const luaL_Reg model_methods[] = {
    {"material", m_material}, {"section", m_section}, {"part", m_part},
    {"block", m_block},       {"beam", m_beam},       {"spring", m_spring},
    {"mass", m_mass},         {"select", bl_lua_model_select},
    {"set", bl_lua_model_set},
    {"fix", m_fix},           {"load", m_load},       {"gravity", m_gravity},
    {"solve_static", bl_lua_model_solve_static}, {"stresses", bl_lua_model_stresses},
    {"export", bl_lua_model_export},
    {"node", m_node},         {"element", m_element}, {"count", m_count},
    {"mass_of", m_mass_of},   {"merge", m_merge},     {NULL, NULL}};

static void model_class(lua_State *L)
{
    static const luaL_Reg meta[] = {{"__gc", model_gc}, {"__tostring", m_tostring},
                                    {"__index", m_index}, {NULL, NULL}};
    bl_lua_newclass(L, MODEL_T, model_methods, meta);
    bl_lua_model_selection_class(L);
    bl_lua_model_result_class(L);
}

void bl_lua_model_addmethod(lua_State *L, const char *name, lua_CFunction fn)
{
    model_class(L);
    luaL_getmetatable(L, MODEL_T);
    lua_getfield(L, -1, "__methods");
    lua_pushcfunction(L, fn);
    lua_setfield(L, -2, name);
    lua_pop(L, 2);
}

void bl_lua_open_model(lua_State *L)
{
    model_class(L);
    lua_pushcfunction(L, l_model_new);
    lua_setfield(L, -2, "model");
}
