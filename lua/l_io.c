/*
 * l_io.c -- Lua binding of the mesh import/export (core/io/io.h):
 *   ballast.import(path [, {materials=, sections=, hex=}])   .inp or .msh -> ballast.Model
 *   ballast.write_vtu(model, path [, {fields=, cell_fields=, binary=}])
 *   ballast.write_pvd(path, {{file=, time=}, ...})
 * Model:export (in l_model_result.c) writes .inp and .vtu with a static result; write_vtu takes
 * any user fields as Lua tables.  Materials and sections given to import are created with
 * Model:material / Model:section, so they accept the same keys.  See docs/api/io.md.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "bl_lua.h"
#include "io.h"
#include "model.h"

static int has_ext(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && !strcasecmp(path + n - e, ext);
}

/* For each name = {...} in the table at tidx, call model:<method>(copy with name = key).
 * Errors are re-raised as "ballast.import: <what>['name']: message". */
static void add_catalogue(lua_State *L, int model, int tidx, const char *method,
                          const char *what)
{
    const char *fn = "ballast.import";
    if (!lua_istable(L, tidx))
        luaL_error(L, "%s: field '%s' must be a table {name = {...}}, got %s", fn, what,
                   luaL_typename(L, tidx));
    lua_pushnil(L);
    while (lua_next(L, tidx)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            luaL_error(L, "%s: field '%s' must map names to tables, found a %s key", fn, what,
                       luaL_typename(L, -2));
        if (!lua_istable(L, -1))
            luaL_error(L, "%s: field '%s': %s = must be a table of parameters, got %s", fn, what,
                       lua_tostring(L, -2), luaL_typename(L, -1));
        const char *name = lua_tostring(L, -2);
        int val = lua_gettop(L);
        lua_getfield(L, model, method);          /* the method */
        lua_pushvalue(L, model);                 /* self */
        lua_newtable(L);                         /* copy of the parameters */
        lua_pushnil(L);
        while (lua_next(L, val)) {
            lua_pushvalue(L, -2);
            lua_insert(L, -2);
            lua_settable(L, -4);
        }
        lua_pushstring(L, name);
        lua_setfield(L, -2, "name");
        if (lua_pcall(L, 2, 0, 0) != LUA_OK)
            luaL_error(L, "%s: %s['%s']: %s", fn, what, name, lua_tostring(L, -1));
        lua_pop(L, 1);                           /* the value; keep the key */
    }
}

static int l_import(lua_State *L)
{
    static const char *const keys[] = {"materials", "sections", "hex", "incompatible", NULL};
    static const char *const hex[] = {"full", "incompatible", NULL};
    static const char *const inc[] = {"condensed", "global", NULL};
    const char *fn = "ballast.import";
    const char *path = luaL_checkstring(L, 1);
    int msh = has_ext(path, ".msh"), hv = BL_HEX_FULL, opts = !lua_isnoneornil(L, 2);
    int incompat = BL_INCOMPAT_CONDENSED;   /* one default whatever the file type (issue 13) */
    if (opts) {
        bl_lua_checkopts(L, 2, fn, keys);
        if (!msh) {
            for (int i = 0; i < 3; i++) /* materials, sections, hex */
                if (lua_getfield(L, 2, keys[i]) != LUA_TNIL)
                    luaL_error(L, "%s: '%s' is only for .msh files (an .inp file defines its "
                               "own materials, sections and element types)", fn, keys[i]);
            lua_settop(L, 2);
        }
        hv = bl_lua_optenum_field(L, 2, fn, "hex", hex, BL_HEX_FULL);
        /* default "condensed" for both formats; "global" reproduces ccx C3D8I frequencies */
        incompat = bl_lua_optenum_field(L, 2, fn, "incompatible", inc, BL_INCOMPAT_CONDENSED);
    }
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_model **pm = bl_lua_newmodel(L), *m = *pm = bl_model_new(ctx); /* owned by Lua */
    if (!m) return bl_lua_fail(L, fn);
    int model = lua_gettop(L);
    if (opts) {
        if (lua_getfield(L, 2, "materials") != LUA_TNIL)
            add_catalogue(L, model, lua_gettop(L), "material", "materials");
        lua_settop(L, model);
        if (lua_getfield(L, 2, "sections") != LUA_TNIL)
            add_catalogue(L, model, lua_gettop(L), "section", "sections");
        lua_settop(L, model);
    }
    int st = msh ? bl_io_read_msh(m, path, hv) : bl_io_read(m, path);
    if (st) return bl_lua_fail(L, fn);
    m->incompatible_dofs = incompat;
    return 1;
}

/* One field table (at tidx) -> values in a new userdata pushed on the stack; returns
 * the number of components.  Entries are numbers (1 component) or tables of equal length. */
static int read_field(lua_State *L, int tidx, const char *fn, const char *name, int n,
                      const char *what, double **out)
{
    if (!lua_istable(L, tidx))
        luaL_error(L, "%s: field '%s' must be a table of %d numbers or {a, b, c} tables (one "
                   "per %s), got %s", fn, name, n, what, luaL_typename(L, tidx));
    if ((int)luaL_len(L, tidx) != n)
        luaL_error(L, "%s: field '%s' has %d entries, expected %d (one per %s)", fn, name,
                   (int)luaL_len(L, tidx), n, what);
    int ncomp = 1;
    if (n > 0 && lua_geti(L, tidx, 1) == LUA_TTABLE) ncomp = (int)luaL_len(L, -1);
    if (n > 0) lua_pop(L, 1);
    if (ncomp < 1 || ncomp > 9)
        luaL_error(L, "%s: field '%s': entries must have 1 to 9 components, found %d", fn, name,
                   ncomp);
    double *v = lua_newuserdatauv(L, (size_t)(n ? n : 1) * (size_t)ncomp * sizeof(double), 0);
    for (int i = 0; i < n; i++) {
        char ename[96];
        snprintf(ename, sizeof ename, "field '%s'[%d]", name, i + 1);
        int t = lua_geti(L, tidx, i + 1);
        if (t == LUA_TNUMBER && ncomp == 1) {
            v[i] = lua_tonumber(L, -1);
            if (!isfinite(v[i]))
                luaL_error(L, "%s: %s must be a finite number, got %s", fn, ename,
                           lua_tostring(L, -1));
        } else if (ncomp == 1 && t != LUA_TTABLE) {
            luaL_error(L, "%s: %s must be a number (as entry 1), got %s", fn, ename,
                       luaL_typename(L, -1));
        } else {
            bl_lua_checkvec(L, -1, fn, ename, ncomp, v + (size_t)i * ncomp); /* as entry 1 */
        }
        lua_pop(L, 1);
    }
    *out = v;
    return ncomp;
}

/* Names written by bl_io_write_vtu itself. */
static int reserved(const char *s)
{
    return !strcmp(s, "node_id") || !strcmp(s, "part") || !strcmp(s, "element_type") ||
           !strcmp(s, "element_id");
}

/* Read opts.fields and opts.cell_fields (table at idx) into f[]; returns the count.  The
 * value arrays are userdata anchored in a table left on the Lua stack. */
static int read_fields(lua_State *L, int idx, const char *fn, const bl_model *m, bl_io_field *f,
                       int max)
{
    static const char *const keys[] = {"fields", "cell_fields"};
    int nf = 0;
    lua_newtable(L);
    int anchor = lua_gettop(L);
    for (int k = 0; k < 2; k++) {
        if (lua_getfield(L, idx, keys[k]) == LUA_TNIL) {
            lua_pop(L, 1);
            continue;
        }
        int t = lua_gettop(L);
        if (!lua_istable(L, t))
            luaL_error(L, "%s: '%s' must be a table {name = values}, got %s", fn, keys[k],
                       luaL_typename(L, t));
        lua_pushnil(L);
        while (lua_next(L, t)) {
            if (lua_type(L, -2) != LUA_TSTRING)
                luaL_error(L, "%s: '%s' keys must be field names (strings)", fn, keys[k]);
            const char *name = lua_tostring(L, -2);  /* anchored by the fields table */
            if (reserved(name))
                luaL_error(L, "%s: field name '%s' is reserved (written automatically)", fn,
                           name);
            if (nf >= max) luaL_error(L, "%s: at most %d fields", fn, max);
            double *v;
            int nc = read_field(L, lua_gettop(L), fn, name, k ? m->nel : m->nnodes,
                                k ? "element" : "node", &v);
            lua_rawseti(L, anchor, nf + 1);
            f[nf++] = (bl_io_field){name, nc, k, v};
            lua_pop(L, 1);                       /* the value; keep the key */
        }
        lua_pop(L, 1);                           /* the fields table stays referenced by opts */
    }
    return nf;
}

static int l_write_vtu(lua_State *L)
{
    static const char *const keys[] = {"fields", "cell_fields", "binary", NULL};
    const char *fn = "ballast.write_vtu";
    bl_model *m = bl_lua_checkmodel(L, 1);
    const char *path = luaL_checkstring(L, 2);
    bl_io_field f[48];
    int nf = 0, binary = 1;
    if (!lua_isnoneornil(L, 3)) {
        bl_lua_checkopts(L, 3, fn, keys);
        binary = bl_lua_optboolean_field(L, 3, fn, "binary", 1);
        nf = read_fields(L, 3, fn, m, f, 48);
    }
    if (!has_ext(path, ".vtu"))
        return luaL_error(L, "%s: '%s' must end in .vtu", fn, path);
    if (bl_io_write_vtu(m, path, f, nf, binary)) return bl_lua_fail(L, fn);
    return 0;
}

static int l_write_pvd(lua_State *L)
{
    static const char *const keys[] = {"file", "time", NULL};
    const char *fn = "ballast.write_pvd";
    const char *path = luaL_checkstring(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    int n = (int)luaL_len(L, 2);
    const char **files = lua_newuserdatauv(L, (size_t)(n ? n : 1) * sizeof(char *), 0);
    double *times = lua_newuserdatauv(L, (size_t)(n ? n : 1) * sizeof(double), 0);
    for (int i = 0; i < n; i++) {
        lua_geti(L, 2, i + 1);
        int e = lua_gettop(L);
        if (!lua_istable(L, e))
            return luaL_error(L, "%s: entry %d must be a table {file = ..., time = ...}", fn,
                              i + 1);
        bl_lua_checkopts(L, e, fn, keys);
        if (lua_getfield(L, e, "file") != LUA_TSTRING)
            return luaL_error(L, "%s: entry %d: field 'file' must be a string", fn, i + 1);
        files[i] = lua_tostring(L, -1);          /* anchored by the entry table */
        lua_pop(L, 1);
        times[i] = bl_lua_checknumber_field(L, e, fn, "time");
        if (i && !(times[i] >= times[i - 1])) {
            char msg[128];  /* lua_pushfstring has no %g */
            snprintf(msg, sizeof msg, "%g after %g", times[i], times[i - 1]);
            return luaL_error(L, "%s: entry %d: times must not decrease (%s)", fn, i + 1, msg);
        }
        lua_pop(L, 1);
    }
    if (bl_io_write_pvd(bl_lua_ctx(L), path, files, times, n)) return bl_lua_fail(L, fn);
    return 0;
}

void bl_lua_open_io(lua_State *L)
{
    static const luaL_Reg fns[] = {{"import", l_import},
                                   {"write_vtu", l_write_vtu},
                                   {"write_pvd", l_write_pvd},
                                   {NULL, NULL}};
    luaL_setfuncs(L, fns, 0);
}
