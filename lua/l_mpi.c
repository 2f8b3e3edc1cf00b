/*
 * l_mpi.c -- ballast.mpi: the MPI process group a script runs in (core/par/par.h,
 * docs/api/mpi.md).  Under `mpirun -n N ballast script.lua` every rank runs the whole
 * script (SPMD); ballast.study spreads its cases over the ranks with these calls, and
 * model:modal{backend = "slepc"} solves on all of them together.
 *
 *   ballast.mpi.available   true if this build has MPI/PETSc/SLEPc
 *   ballast.mpi.rank()      0 .. size-1 (0 without MPI)
 *   ballast.mpi.size()      ranks (1 without MPI)
 *   ballast.mpi.barrier()   wait for every rank
 *   ballast.mpi.allgather(s) -> {s_0, ..., s_{N-1}}  every rank's string, on every rank
 */
#include <string.h>

#include "bl_lua.h"
#include "par.h"

static int l_rank(lua_State *L)
{
    lua_pushinteger(L, bl_par_rank());
    return 1;
}

static int l_size(lua_State *L)
{
    lua_pushinteger(L, bl_par_size());
    return 1;
}

static int l_barrier(lua_State *L)
{
    if (bl_par_barrier(bl_lua_ctx(L))) return bl_lua_fail(L, "ballast.mpi.barrier");
    return 0;
}

static int l_allgather(lua_State *L)
{
    const char *fn = "ballast.mpi.allgather";
    if (lua_type(L, 1) != LUA_TSTRING)
        return luaL_error(L, "%s: expected a string, got %s", fn, luaL_typename(L, 1));
    size_t n;
    const char *s = lua_tolstring(L, 1, &n);
    bl_ctx *ctx = bl_lua_ctx(L);
    char **v = NULL;
    size_t *len = NULL;
    lua_createtable(L, bl_par_size(), 0);   /* before the core allocates */
    if (bl_par_allgather(ctx, s, n, &v, &len)) return bl_lua_fail(L, fn);
    int size = bl_par_size();
    for (int r = 0; r < size; r++) {
        lua_pushlstring(L, v[r], len[r]);
        lua_rawseti(L, -2, r + 1);
    }
    bl_par_strings_free(ctx, v, len, size);
    return 1;
}

void bl_lua_open_mpi(lua_State *L)
{
    static const luaL_Reg f[] = {{"rank", l_rank}, {"size", l_size}, {"barrier", l_barrier},
                                 {"allgather", l_allgather}, {NULL, NULL}};
    luaL_newlib(L, f);
    lua_pushboolean(L, bl_par_available());
    lua_setfield(L, -2, "available");
    lua_setfield(L, -2, "mpi");
}
