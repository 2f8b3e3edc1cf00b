/*
 * l_ballast.c -- luaopen_ballast: the `ballast` module table.
 *
 * Fills the table with the version, the utilities (l_util.c) and every binding's
 * functions, and installs a package searcher so that `require "ballast.track"` loads
 * scripts/track.lua (the pure-Lua standard library).  The scripts directory is
 * $BALLAST_PATH if set, else the source tree's scripts/ compiled in (BL_SCRIPTS_DIR).
 *
 * The library modules are also fields of the table, loaded on first use: ballast.track is
 * require "ballast.track" (ballast.bridge, ballast.help ... likewise: every scripts/<name>.lua
 * found when the table is made, listed in the metatable's __lazy for the REPL's completion).
 * They are not stored in the table (require caches them), so pairs(ballast) still lists the
 * C API only.  ballast.docs_dir is where ballast.help reads the API reference: $BALLAST_DOCS
 * if set, else the docs/ beside the data directory (<data_dir>/../docs, as shipped).
 */
#include <dirent.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"

#ifndef BL_VERSION
#define BL_VERSION "0.0.0"
#endif
#ifndef BL_SCRIPTS_DIR
#define BL_SCRIPTS_DIR "scripts"
#endif
#ifndef BL_DATA_DIR
#define BL_DATA_DIR "data"
#endif

static const char *scripts_dir(void)
{
    const char *p = getenv("BALLAST_PATH");
    return p && *p ? p : BL_SCRIPTS_DIR;
}

/* package searcher: "ballast.name" -> <scripts>/name.lua ("ballast.a.b" -> a/b.lua) */
static int searcher(lua_State *L)
{
    const char *name = luaL_checkstring(L, 1);
    if (strncmp(name, "ballast.", 8) != 0) {
        lua_pushfstring(L, "no field package.preload['%s'] (not a ballast module)", name);
        return 1;
    }
    lua_pushstring(L, scripts_dir());
    lua_pushliteral(L, "/");
    luaL_gsub(L, name + 8, ".", "/");
    lua_pushliteral(L, ".lua");
    lua_concat(L, 4);
    const char *path = lua_tostring(L, -1);
    if (luaL_loadfile(L, path) != LUA_OK) {
        if (strstr(lua_tostring(L, -1), "cannot open")) {
            lua_pushfstring(L, "no ballast script '%s'", path);
            return 1;
        }
        return luaL_error(L, "error loading ballast module '%s':\n\t%s", name,
                          lua_tostring(L, -1));
    }
    lua_pushstring(L, path);
    return 2;
}

static void install_searcher(lua_State *L)
{
    lua_getglobal(L, "package");
    if (!lua_istable(L, -1)) {
        lua_pop(L, 1);
        return;
    }
    lua_getfield(L, -1, "searchers");
    if (lua_istable(L, -1)) {
        /* insert at position 2 (after preload), only once */
        lua_Integer n = luaL_len(L, -1);
        int present = 0;
        for (lua_Integer i = 1; i <= n; i++) {
            lua_geti(L, -1, i);
            if (lua_tocfunction(L, -1) == searcher) present = 1;
            lua_pop(L, 1);
        }
        if (!present) {
            for (lua_Integer i = n; i >= 2; i--) {
                lua_geti(L, -1, i);
                lua_seti(L, -2, i + 1);
            }
            lua_pushcfunction(L, searcher);
            lua_seti(L, -2, 2);
        }
    }
    lua_pop(L, 2);
}

/* __index(ballast, name): require "ballast.<name>" for a library module listed in
 * __lazy, else nil. */
static int lazy_index(lua_State *L)
{
    if (lua_type(L, 2) != LUA_TSTRING || !lua_getmetatable(L, 1)) return 0;
    lua_getfield(L, -1, "__lazy");
    if (!lua_istable(L, -1)) return 0;
    lua_pushvalue(L, 2);
    lua_rawget(L, -2);
    if (!lua_toboolean(L, -1)) return 0;
    lua_getglobal(L, "require");
    lua_pushfstring(L, "ballast.%s", lua_tostring(L, 2));
    lua_call(L, 1, 1);
    return 1;
}

/* Metatable of the ballast table: __lazy = {name = true} for every scripts/<name>.lua. */
static void install_lazy(lua_State *L)
{
    lua_newtable(L);
    lua_newtable(L);
    DIR *d = opendir(scripts_dir());
    struct dirent *e;
    while (d && (e = readdir(d))) {
        size_t n = strlen(e->d_name);
        if (n < 5 || strcmp(e->d_name + n - 4, ".lua") != 0) continue;
        int ident = 1;
        for (size_t i = 0; i + 4 < n; i++) {
            char c = e->d_name[i];
            ident &= (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
                     (i > 0 && c >= '0' && c <= '9');
        }
        if (!ident) continue;
        lua_pushlstring(L, e->d_name, n - 4);
        lua_pushboolean(L, 1);
        lua_rawset(L, -3);
    }
    if (d) closedir(d);
    lua_setfield(L, -2, "__lazy");
    lua_pushcfunction(L, lazy_index);
    lua_setfield(L, -2, "__index");
    lua_setmetatable(L, -2);
}

/* ballast.docs_dir: $BALLAST_DOCS, else <data_dir>/../docs. */
static void push_docs_dir(lua_State *L, const char *data)
{
    const char *env = getenv("BALLAST_DOCS");
    if (env && *env) {
        lua_pushstring(L, env);
        return;
    }
    size_t n = strlen(data);
    while (n > 1 && data[n - 1] == '/') n--;     /* trailing slashes */
    while (n > 0 && data[n - 1] != '/') n--;     /* the last component */
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    luaL_addlstring(&b, data, n);
    luaL_addstring(&b, "docs");
    luaL_pushresult(&b);
}

/* the path of this executable (child processes of ballast.study run it again) */
static void push_executable(lua_State *L)
{
    char buf[4096];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        buf[n] = 0;
        lua_pushstring(L, buf);
    } else {
        lua_pushliteral(L, "ballast");
    }
}

int luaopen_ballast(lua_State *L)
{
    bl_lua_ctx(L);
    install_searcher(L);
    lua_newtable(L);
    lua_pushliteral(L, BL_VERSION);
    lua_setfield(L, -2, "version");
    lua_pushstring(L, scripts_dir());
    lua_setfield(L, -2, "scripts_dir");
    const char *d = getenv("BALLAST_DATA");
    lua_pushstring(L, d && *d ? d : BL_DATA_DIR);
    lua_setfield(L, -2, "data_dir");
    push_docs_dir(L, d && *d ? d : BL_DATA_DIR);
    lua_setfield(L, -2, "docs_dir");
    push_executable(L);
    lua_setfield(L, -2, "executable");
    bl_lua_open_util(L);
    bl_lua_open_model(L);
    bl_lua_open_modal(L);
    bl_lua_open_mbs(L);
    bl_lua_open_sim(L);       /* ballast.simulation (l_sim.c) */
    bl_lua_open_post(L);      /* ballast.third_octave (l_post.c) */
    bl_lua_open_io(L);
    bl_lua_open_contact(L);
    bl_lua_open_render(L);
    bl_lua_open_mpi(L);       /* ballast.mpi (l_mpi.c) */
    install_lazy(L);
    return 1;
}
