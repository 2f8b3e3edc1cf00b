/*
 * l_sim_plot.c -- h:plot{} of a ballast.simulation history: line plots of history columns
 * by their dotted names ("t", "probes.mid.uz", "loads.1.force", "wheelsets.1.contact.right.N")
 * through ballast.plot, with the units of the core history in the axis labels.
 */
#include <string.h>

#include "sim_direct.h"
#include "sim_lua.h"

static const bl_hist *hist_of_sim(lua_State *L, int idx)
{
    lsim *u = luaL_checkudata(L, idx, "ballast.Simulation");
    if (!u->s && !u->d) bl_lua_freed(L, idx, "ballast.Simulation");
    return u->s ? bl_sim_history(u->s) : bl_direct_history(u->d);
}

static const bl_hist *hist_of(lua_State *L) { return hist_of_sim(L, lua_upvalueindex(1)); }

/* the core history of another run's history table at idx (its methods carry the Simulation
 * as their upvalue), or NULL if idx is not a history table */
static const bl_hist *hist_of_table(lua_State *L, int idx)
{
    const bl_hist *h = NULL;
    if (lua_istable(L, idx) && lua_getmetatable(L, idx)) {
        if (lua_getfield(L, -1, "__index") == LUA_TTABLE && lua_getfield(L, -1, "plot") == LUA_TFUNCTION &&
            lua_getupvalue(L, -1, 1)) {
            if (luaL_testudata(L, -1, "ballast.Simulation")) h = hist_of_sim(L, -1);
            lua_pop(L, 1);
        }
        lua_pop(L, 3);
    }
    return h;
}

static int column(lua_State *L, const bl_hist *h, const char *name, const char *field)
{
    int c = bl_hist_find(h, name);
    if (c < 0) luaL_error(L, "history:plot: field '%s': no history column '%s' (e.g. t, probes.<name>.uz, "
                          "loads.1.force, energy.work)", field, bl_lua_safe(L, name));
    return c;
}

static void push_col(lua_State *L, const bl_hist *h, int c, double scale)
{
    lua_createtable(L, h->nrow, 0);
    for (int r = 0; r < h->nrow; r++) lua_pushnumber(L, scale * h->col[c][r]), lua_rawseti(L, -2, r + 1);
}

/* h:plot{ x = "t", y = "probes.mid.uz" | {...}, out =, csv =, title =, xlabel =, ylabel =,
 * scale =, labels = {...}, runs = {h2, ...}, run_labels = {...} } -> the info table of
 * ballast.plot; with runs, every y of this history and of each other run (same columns) */
int bl_lua_sim_hist_plot(lua_State *L)
{
    static const char *const keys[] = { "x", "y", "out", "csv", "title", "xlabel", "ylabel", "scale",
                                        "labels", "runs", "run_labels", NULL };
    const char *fn = "history:plot";
    const bl_hist *h = hist_of(L);
    bl_lua_checkopts(L, 2, fn, keys);
    const char *xn = bl_lua_optstring_field(L, 2, fn, "x", "t");
    int cx = column(L, h, xn, "x");
    double scale = bl_lua_optnumber_field(L, 2, fn, "scale", 1);
    lua_newtable(L);                               /* the names of y */
    int yn = lua_gettop(L), ny = 0;
    int t = lua_getfield(L, 2, "y");
    if (t == LUA_TSTRING) {
        lua_rawseti(L, yn, ++ny);
    } else if (t == LUA_TTABLE) {
        int n = (int)luaL_len(L, -1);
        for (int i = 1; i <= n; i++) {
            if (lua_geti(L, -1, i) != LUA_TSTRING) luaL_error(L, "%s: y[%d] must be a column name", fn, i);
            lua_rawseti(L, yn, ++ny);
        }
        lua_pop(L, 1);
    } else {
        luaL_error(L, "%s: field 'y' must be a column name or a list of names, e.g. "
                   "y = \"probes.mid.uz\"", fn);
    }
    if (!ny) luaL_error(L, "%s: field 'y' is empty", fn);
    int has_labels = lua_getfield(L, 2, "labels") == LUA_TTABLE;
    int lab = lua_gettop(L);
    /* the runs: this one, then runs = {...} */
    const bl_hist *hs[33];
    int nh = 1;
    hs[0] = h;
    if (lua_getfield(L, 2, "runs") != LUA_TNIL) {
        if (!lua_istable(L, -1)) luaL_error(L, "%s: runs must be a list of other histories", fn);
        int n = (int)luaL_len(L, -1);
        if (n > 32) luaL_error(L, "%s: at most 32 other runs", fn);
        for (int i = 1; i <= n; i++) {
            lua_geti(L, -1, i);
            hs[nh] = hist_of_table(L, -1);
            if (!hs[nh]) luaL_error(L, "%s: runs[%d] is not the history of a ballast.simulation", fn, i);
            nh++;
            lua_pop(L, 1);
        }
    }
    lua_pop(L, 1);
    int has_rl = lua_getfield(L, 2, "run_labels") == LUA_TTABLE;
    int rl = lua_gettop(L);
    /* ballast.plot{ series = ..., xlabel, ylabel, title, out, csv } */
    lua_getglobal(L, "require");
    lua_pushliteral(L, "ballast");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, "plot");
    lua_newtable(L);
    int pt = lua_gettop(L);
    lua_newtable(L);
    const char *unit0 = NULL;
    int ns = 0;
    for (int k = 0; k < nh; k++)
        for (int i = 1; i <= ny; i++) {
            lua_rawgeti(L, yn, i);
            const char *name = lua_tostring(L, -1);
            int cy = column(L, hs[k], name, "y"), ck = column(L, hs[k], xn, "x");
            if (!unit0) unit0 = hs[k]->unit[cy];
            lua_newtable(L);
            push_col(L, hs[k], ck, 1);
            lua_setfield(L, -2, "x");
            push_col(L, hs[k], cy, scale);
            lua_setfield(L, -2, "y");
            /* label: labels[i] or the column name, then " (run label)" with several runs */
            if (has_labels && lua_geti(L, lab, i) == LUA_TSTRING) {
            } else {
                if (has_labels) lua_pop(L, 1);
                lua_pushvalue(L, -2);
            }
            if (nh > 1) {
                if (has_rl && lua_geti(L, rl, k + 1) == LUA_TSTRING) {
                } else {
                    if (has_rl) lua_pop(L, 1);
                    lua_pushfstring(L, "run %d", k + 1);
                }
                if (ny > 1) {
                    lua_pushliteral(L, " (");
                    lua_insert(L, -2);
                    lua_pushliteral(L, ")");
                    lua_concat(L, 4);
                } else {
                    lua_remove(L, -2);     /* one column: the run's label alone */
                }
            }
            lua_setfield(L, -2, "label");
            lua_rawseti(L, -3, ++ns);
            lua_pop(L, 1);
        }
    lua_setfield(L, pt, "series");
    char buf[160];
    const char *xl = bl_lua_optstring_field(L, 2, fn, "xlabel", NULL);
    if (!xl) snprintf(buf, sizeof buf, "%s [%s]", xn, h->unit[cx]), xl = buf;
    lua_pushstring(L, xl);
    lua_setfield(L, pt, "xlabel");
    const char *yl = bl_lua_optstring_field(L, 2, fn, "ylabel", NULL);
    if (!yl && scale != 1)
        luaL_error(L, "%s: with scale = %f give 'ylabel' (with its unit, e.g. \"uz [mm]\")", fn, scale);
    if (!yl) {
        /* one series: its name; several: their common last segment ("uz"), else "value" */
        lua_rawgeti(L, yn, 1);
        const char *first = lua_tostring(L, -1), *leaf = strrchr(first, '.');
        leaf = ny == 1 ? first : leaf ? leaf + 1 : first;
        for (int i = 2; i <= ny && leaf; i++) {
            lua_rawgeti(L, yn, i);
            const char *o = strrchr(lua_tostring(L, -1), '.');
            if (!o || strcmp(o + 1, leaf)) leaf = NULL;
            lua_pop(L, 1);
        }
        snprintf(buf, sizeof buf, "%s [%s]", leaf ? leaf : "value", unit0);
        lua_pop(L, 1);
        yl = buf;
    }
    lua_pushstring(L, yl);
    lua_setfield(L, pt, "ylabel");
    static const char *const pass[] = { "title", "out", "csv" };
    for (int i = 0; i < 3; i++) {
        lua_getfield(L, 2, pass[i]);
        lua_setfield(L, pt, pass[i]);
    }
    bl_lua_call_as(L, 1, 1, "history:plot");
    return 1;
}
