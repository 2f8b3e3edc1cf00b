/*
 * l_sim_wheelset.c -- `wheelsets = {...}` of ballast.simulation: the Table II wheelset on the
 * modal rails through the wheel/rail force element of core/sim/wheeltrack.h.
 */
#include "sim_lua.h"

int bl_lua_sim_wheelsets(lua_State *L, lsim *u, int rails[2][2])
{
    (void)u, (void)rails;
    if (lua_getfield(L, 1, "wheelsets") != LUA_TNIL)
        luaL_error(L, "ballast.simulation: wheelsets are not wired yet in this build (use loads)");
    lua_pop(L, 1);
    return 0;
}
