/*
 * l_modal_receptance.c -- modes:receptance{ node =, dof =, freqs = {...} [, response =,
 * response_dof =, out =, title =] } of the ballast.Modes class (docs/api/modal.md): the point
 * or transfer receptance from the modal basis and its damping (core/modal/receptance.h), and
 * optionally its plot (renderer/plot.h), magnitude in dB re 1 m/N against frequency.
 * Node numbers are 1-based; frequencies in Hz here, rad/s in core.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "l_modal.h"
#include "modes.h"
#include "plot.h"
#include "receptance.h"

/* The unit of H for excitation DOF de and response DOF dr (translations 0..2, rotations). */
static const char *receptance_unit(int de, int dr)
{
    static const char *const u[2][2] = {{"m/N", "rad/N"}, {"m/(N m)", "rad/(N m)"}};
    return u[de >= 3][dr >= 3];
}

/* The PNG of 20 log10 |H| against f (the plot has linear axes: the decibel scale is the
 * logarithmic magnitude axis, said in the label). */
static int receptance_plot(lua_State *L, const char *fn, const char *path, const char *title,
                           const double *f, const double *re, const double *im, int nf,
                           const char *unit)
{
    double *db = lua_newuserdatauv(L, sizeof(double) * (size_t)nf, 0);
    for (int i = 0; i < nf; i++) db[i] = 20 * log10(hypot(re[i], im[i]));   /* -inf breaks */
    char ylabel[96];
    snprintf(ylabel, sizeof ylabel, "receptance 20 log10 |H| [dB re 1 %s]", unit);
    bl_series s = {.label = NULL, .n = nf, .x = f, .y = db};
    bl_plot_opts o;
    bl_plot_opts_default(&o);
    o.title = title;
    o.xlabel = "frequency [Hz]";
    o.ylabel = ylabel;
    o.legend = BL_LEGEND_NONE;
    if (bl_plot_png(bl_lua_ctx(L), &o, &s, 1, path)) return bl_lua_fail(L, fn);
    lua_pop(L, 1);
    return 0;
}

/* A node number field (1-based integer): 1 and *node when present, 0 when absent. */
static int node_field(lua_State *L, const char *fn, const char *field, int *node)
{
    if (lua_getfield(L, 2, field) == LUA_TNIL) {
        lua_pop(L, 1);
        return 0;
    }
    int ok;
    lua_Integer n = lua_tointegerx(L, -1, &ok);
    if (!ok)
        return luaL_error(L, "%s: field '%s' must be a node number (integer), got %s", fn, field,
                          luaL_typename(L, -1));
    lua_pop(L, 1);
    *node = n < 0 ? 0 : n > 0x7fffffff ? 0x7fffffff : (int)n;
    return 1;
}

int bl_lua_modes_receptance(lua_State *L)
{
    static const char *const keys[] = {"node", "dof", "freqs", "response", "response_dof",
                                       "out", "title", NULL};
    const char *fn = "Modes:receptance";
    bl_modes *m = bl_lua_checkmodes(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    int node = 0, resp = 0;
    if (!node_field(L, fn, "node", &node))
        return luaL_error(L, "%s: field 'node' (a node number) is required", fn);
    int de = bl_lua_optenum_field(L, 2, fn, "dof", bl_lua_dof_names, 2);
    if (!node_field(L, fn, "response", &resp)) resp = node;
    int dr = bl_lua_optenum_field(L, 2, fn, "response_dof", bl_lua_dof_names, de);
    const char *out = bl_lua_optstring_field(L, 2, fn, "out", NULL);
    if (out && !*out) return luaL_error(L, "%s: field 'out' is an empty file name", fn);
    const char *title = bl_lua_optstring_field(L, 2, fn, "title", NULL);
    int re_row = bl_lua_modes_row(L, 1, fn, "node", node, de);
    int rr_row = bl_lua_modes_row(L, 1, fn, "response", resp, dr);
    if (lua_getfield(L, 2, "freqs") == LUA_TNIL)
        return luaL_error(L, "%s: field 'freqs' (a list of frequencies in Hz) is required", fn);
    int nf = 0;
    double *f = bl_lua_checkarray(L, -1, fn, "field 'freqs'", 1, &nf);
    for (int i = 0; i < nf; i++)
        if (!(f[i] > 0)) {
            char v[32];
            snprintf(v, sizeof v, "%g", f[i]);
            return luaL_error(L, "%s: field 'freqs'[%d] = %s must be > 0 Hz", fn, i + 1, v);
        }
    /* Lua-owned scratch: a raise below leaks nothing */
    double *w = lua_newuserdatauv(L, sizeof(double) * 3 * (size_t)nf, 0), *re = w + nf,
           *im = re + nf;
    for (int i = 0; i < nf; i++) w[i] = 2 * M_PI * f[i];
    if (bl_modes_receptance(m, re_row, rr_row, w, nf, re, im)) return bl_lua_fail(L, fn);
    const char *unit = receptance_unit(de, dr);
    char deftitle[160];
    if (out && !title) {
        if (resp == node && dr == de)
            snprintf(deftitle, sizeof deftitle, "point receptance, node %d %s", node,
                     bl_lua_dof_names[de]);
        else
            snprintf(deftitle, sizeof deftitle, "transfer receptance: %s at node %d per force "
                     "%s at node %d", bl_lua_dof_names[dr], resp, bl_lua_dof_names[de], node);
        title = deftitle;
    }
    if (out) receptance_plot(L, fn, out, title, f, re, im, nf, unit);
    /* the highest eigenfrequency of the basis: above it the modal sum is truncated */
    double fhigh = m->nmodes > 0 ? m->freq[m->nmodes - 1] : 0;
    lua_createtable(L, 0, 9);
    bl_lua_pushvec(L, f, nf);
    lua_setfield(L, -2, "freqs");
    for (int i = 0; i < nf; i++) w[i] = hypot(re[i], im[i]);
    bl_lua_pushvec(L, w, nf);
    lua_setfield(L, -2, "magnitude");
    for (int i = 0; i < nf; i++) w[i] = atan2(im[i], re[i]);
    bl_lua_pushvec(L, w, nf);
    lua_setfield(L, -2, "phase");
    bl_lua_pushvec(L, re, nf);
    lua_setfield(L, -2, "re");
    bl_lua_pushvec(L, im, nf);
    lua_setfield(L, -2, "im");
    lua_pushstring(L, unit);
    lua_setfield(L, -2, "unit");
    lua_pushnumber(L, fhigh);
    lua_setfield(L, -2, "highest_mode");
    if (out) {
        lua_pushstring(L, out);
        lua_setfield(L, -2, "out");
    }
    double ftop = 0;
    for (int i = 0; i < nf; i++) ftop = fmax(ftop, f[i]);
    if (ftop > fhigh) {
        char msg[320];
        snprintf(msg, sizeof msg, "%s: freqs reach %.5g Hz, above the highest mode of the basis "
                 "(%.5g Hz): the response there misses the modes not computed (more modes: "
                 "Model:modal{count=})", fn, ftop, fhigh);
        fprintf(stderr, "%s\n", msg);
        lua_pushstring(L, msg);
        lua_setfield(L, -2, "warning");
    }
    return 1;
}
