/*
 * l_ballast.c -- luaopen_ballast: the `ballast` module table.
 *
 * Fills the table with the version, the utilities (l_util.c) and every binding's
 * functions, and installs a package searcher so that `require "ballast.track"` loads
 * scripts/track.lua (the pure-Lua standard library).  The scripts directory is
 * $BALLAST_PATH if set, else the source tree's scripts/ compiled in (BL_SCRIPTS_DIR).
 */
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
    bl_lua_open_util(L);
    bl_lua_open_model(L);
    bl_lua_open_modal(L);
    bl_lua_open_mbs(L);
    bl_lua_open_sim(L);       /* ballast.simulation (l_sim.c) */
    bl_lua_open_io(L);
    bl_lua_open_contact(L);
    bl_lua_open_render(L);
    return 1;
}
