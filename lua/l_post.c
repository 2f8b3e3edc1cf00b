/*
 * l_post.c -- bindings of the results layer (core/post): ballast.third_octave, the
 * one-third-octave band levels of a velocity history (octave.h; docs/api/results.md).
 *
 * The signal comes as Lua arrays (v and its times t, or a sampling interval dt); the
 * result is a plain table of band arrays and overall values, and, with `out`, a PNG of the
 * band levels through ballast.plot.  The core result is copied into Lua and freed before
 * anything else can raise, so an error in the plot leaks nothing.
 */
#include <math.h>
#include <stdio.h>

#include "bl_lua.h"
#include "l_render.h"   /* bl_lr_errorf: luaL_error with printf formats */
#include "octave.h"

/* relative tolerance of the uniform-sampling check of t (history times are k * every, with
 * rounding in the last digits) */
#define T_UNIFORM_RTOL 1e-6

static int first_irregular(const double *t, int m, double dt)
{
    for (int i = 1; i < m; i++)
        if (fabs(t[i] - (t[0] + i * dt)) > T_UNIFORM_RTOL * dt) return i;
    return 0;
}

/* t at idx (n entries, the length of v): uniform -> its interval; a last interval shorter
 * than the others (the final state a history records whatever `every` is) is dropped:
 * *n becomes n - 1 and *dropped 1.  Raises naming the first irregular entry otherwise. */
static double uniform_dt(lua_State *L, int idx, const char *fn, int *n, int *dropped, double *t0)
{
    int nt;
    const double *t = bl_lua_checkarray(L, idx, fn, "field 't'", 0, &nt);
    *t0 = t[0];
    if (nt != *n) bl_lr_errorf(L, "%s: field 't' has %d entries, field 'v' %d: they must match", fn, nt, *n);
    if (nt < 8) bl_lr_errorf(L, "%s: fields 't' and 'v' have %d entries; at least 8 are needed", fn, nt);
    for (int i = 1; i < nt; i++)
        if (!(t[i] > t[i - 1]))
            bl_lr_errorf(L, "%s: field 't' must increase: t[%d] = %g, t[%d] = %g", fn, i, t[i - 1], i + 1, t[i]);
    *dropped = 0;
    double dt = (t[nt - 1] - t[0]) / (nt - 1);
    if (!first_irregular(t, nt, dt)) return dt;
    double dt1 = (t[nt - 2] - t[0]) / (nt - 2);
    if (!first_irregular(t, nt - 1, dt1) && t[nt - 1] - t[nt - 2] < dt1) {
        *n = nt - 1;
        *dropped = 1;
        return dt1;
    }
    double d0 = t[1] - t[0];
    for (int i = 2; i < nt; i++)
        if (fabs(t[i] - t[i - 1] - d0) > T_UNIFORM_RTOL * d0 * i)
            bl_lr_errorf(L, "%s: field 't' is not uniformly sampled: t[%d] - t[%d] = %.9g s, t[2] - t[1] = "
                       "%.9g s (one-third-octave bands need a uniform record: resample it)", fn, i + 1, i,
                       t[i] - t[i - 1], d0);
    bl_lr_errorf(L, "%s: field 't' is not uniformly sampled (its mean interval %g s)", fn, dt);
    return 0;
}

static void set_num(lua_State *L, const char *k, double v)
{
    lua_pushnumber(L, v);
    lua_setfield(L, -2, k);
}

static void set_vec(lua_State *L, const char *k, const double *v, int n)
{
    bl_lua_pushvec(L, v, n);
    lua_setfield(L, -2, k);
}

/* the result table of ballast.third_octave (left on the stack) */
static void push_result(lua_State *L, const bl_octave *r, int dropped, double t0)
{
    lua_createtable(L, 0, 24);
    set_vec(L, "centre", r->centre, r->nbands);
    set_vec(L, "nominal", r->nominal, r->nbands);
    set_vec(L, "lower", r->lower, r->nbands);
    set_vec(L, "upper", r->upper, r->nbands);
    set_vec(L, "power", r->power, r->nbands);
    set_vec(L, "rms", r->rms, r->nbands);
    set_vec(L, "level", r->level, r->nbands);
    lua_createtable(L, r->nbands, 0);
    for (int i = 0; i < r->nbands; i++) lua_pushinteger(L, r->band[i]), lua_rawseti(L, -2, i + 1);
    lua_setfield(L, -2, "band");
    set_num(L, "rms_total", r->rms_total);
    set_num(L, "rms_bands", r->rms_bands);
    set_num(L, "level_total", r->level_total);
    set_num(L, "level_bands", r->level_bands);
    set_num(L, "peak", r->peak);
    set_num(L, "t_peak", t0 + r->peak_at * r->dt);
    set_num(L, "ref", r->ref);
    set_num(L, "dt", r->dt);
    set_num(L, "df", r->df);
    set_num(L, "T", r->T);
    lua_pushstring(L, r->window == BL_OCTAVE_HANN ? "hann" : "rectangular");
    lua_setfield(L, -2, "window");
    lua_pushinteger(L, r->n);
    lua_setfield(L, -2, "n");
    lua_pushboolean(L, dropped);
    lua_setfield(L, -2, "dropped_last");
    if (r->running) {
        set_num(L, "tau", r->tau);
        set_vec(L, "running", r->running, r->n);
        set_num(L, "running_max", r->running_max);
    }
}

/* ballast.plot{ series = {{ x = log10(centre), y = level, markers = true }}, ... } for the
 * result table at idx */
static void plot_bands(lua_State *L, int res, const char *out, const char *title, const char *label)
{
    lua_getglobal(L, "require");
    lua_pushliteral(L, "ballast");
    lua_call(L, 1, 1);
    lua_getfield(L, -1, "plot");
    lua_createtable(L, 0, 6);
    lua_createtable(L, 1, 0);
    lua_createtable(L, 0, 4);
    lua_getfield(L, res, "centre");
    lua_Integer nb = luaL_len(L, -1);
    lua_createtable(L, (int)nb, 0);
    for (lua_Integer i = 1; i <= nb; i++) {
        lua_geti(L, -2, i);
        lua_pushnumber(L, log10(lua_tonumber(L, -1)));
        lua_rawseti(L, -3, i);
        lua_pop(L, 1);
    }
    lua_setfield(L, -3, "x");
    lua_pop(L, 1);
    lua_getfield(L, res, "level");
    lua_setfield(L, -2, "y");
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, "markers");
    if (label) {
        lua_pushstring(L, label);
        lua_setfield(L, -2, "label");
    }
    lua_rawseti(L, -2, 1);
    lua_setfield(L, -2, "series");
    lua_pushstring(L, out);
    lua_setfield(L, -2, "out");
    lua_pushliteral(L, "band centre log10(f / 1 Hz)  (1 = 10 Hz, 2 = 100 Hz)");
    lua_setfield(L, -2, "xlabel");
    lua_getfield(L, res, "ref");
    lua_pushfstring(L, "velocity level L_v [dB re %s m/s]", lua_tostring(L, -1));
    lua_remove(L, -2);
    lua_setfield(L, -2, "ylabel");
    if (title) {
        lua_pushstring(L, title);
        lua_setfield(L, -2, "title");
    }
    lua_pushstring(L, label ? "upper right" : "none");   /* one series: a legend only when labelled */
    lua_setfield(L, -2, "legend");
    bl_lua_call_as(L, 1, 0, "ballast.third_octave");
    lua_pop(L, 1);
}

/* ref, fmin, fmax, tau, window of the parameter table at 1 */
static void read_opts(lua_State *L, const char *fn, bl_octave_opts *o)
{
    static const char *const windows[] = { "rectangular", "hann", NULL };
    bl_octave_opts_default(o);
    o->ref = bl_lua_optnumber_field(L, 1, fn, "ref", BL_OCTAVE_VREF);
    if (!(isfinite(o->ref) && o->ref > 0))
        bl_lr_errorf(L, "%s: field 'ref' = %g must be a reference > 0 (m/s)", fn, o->ref);
    o->fmin = bl_lua_optnumber_field(L, 1, fn, "fmin", 0);
    o->fmax = bl_lua_optnumber_field(L, 1, fn, "fmax", 0);
    if (!(isfinite(o->fmin) && o->fmin >= 0)) bl_lr_errorf(L, "%s: field 'fmin' = %g must be >= 0 Hz", fn, o->fmin);
    int has_fmax = lua_getfield(L, 1, "fmax") != LUA_TNIL;
    lua_pop(L, 1);
    if (has_fmax && !(isfinite(o->fmax) && o->fmax > 0))
        bl_lr_errorf(L, "%s: field 'fmax' = %g must be > 0 Hz", fn, o->fmax);
    if (has_fmax && o->fmin > o->fmax)
        bl_lr_errorf(L, "%s: field 'fmin' = %g Hz is above field 'fmax' = %g Hz", fn, o->fmin, o->fmax);
    o->tau = bl_lua_optnumber_field(L, 1, fn, "tau", 1.0);
    if (!(isfinite(o->tau) && o->tau > 0))
        bl_lr_errorf(L, "%s: field 'tau' = %g must be a time constant > 0 s", fn, o->tau);
    o->window = bl_lua_optenum_field(L, 1, fn, "window", windows, 0) == 1 ? BL_OCTAVE_HANN : BL_OCTAVE_RECT;
}

/* ballast.third_octave{ v =, t = | dt =, ref =, fmin =, fmax =, tau =, window =, out =,
 * title =, label = } -> { centre, nominal, lower, upper, band, power, rms, level, rms_total, ... } */
static int l_third_octave(lua_State *L)
{
    static const char *const keys[] = { "v", "t", "dt", "ref", "fmin", "fmax", "tau", "out", "title",
                                        "label", "window", NULL };
    const char *fn = "ballast.third_octave";
    bl_lua_checkopts(L, 1, fn, keys);
    if (lua_getfield(L, 1, "v") == LUA_TNIL)
        bl_lr_errorf(L, "%s: field 'v' (the signal, e.g. h.probes.p.vz [m/s]) is required", fn);
    int n;
    const double *v = bl_lua_checkarray(L, -1, fn, "field 'v'", 0, &n);
    int has_t = lua_getfield(L, 1, "t") != LUA_TNIL;
    int has_dt = lua_getfield(L, 1, "dt") != LUA_TNIL;
    lua_pop(L, 1);
    if (has_t == has_dt)
        bl_lr_errorf(L, "%s: give the sampling as either field 't' (the times, e.g. h.t) or field 'dt' [s]%s",
                   fn, has_t ? ", not both" : "");
    int dropped = 0;
    double t0 = 0;
    double dt = has_t ? uniform_dt(L, lua_gettop(L), fn, &n, &dropped, &t0)
                      : bl_lua_checknumber_field(L, 1, fn, "dt");
    if (!has_t && !(isfinite(dt) && dt > 0)) bl_lr_errorf(L, "%s: field 'dt' = %g must be > 0 s", fn, dt);
    if (n < 8) bl_lr_errorf(L, "%s: field 'v' has %d samples; at least 8 are needed", fn, n);
    bl_octave_opts o;
    read_opts(L, fn, &o);
    const char *out = bl_lua_optstring_field(L, 1, fn, "out", NULL);
    const char *title = bl_lua_optstring_field(L, 1, fn, "title", NULL);
    const char *label = bl_lua_optstring_field(L, 1, fn, "label", NULL);
    bl_octave *r = NULL;
    if (bl_octave_analyse(bl_lua_ctx(L), v, n, dt, &o, &r)) return bl_lua_fail(L, fn);
    push_result(L, r, dropped, t0);
    bl_octave_free(&r);
    if (out) {
        int res = lua_gettop(L);
        plot_bands(L, res, out, title, label);
        lua_pushstring(L, out);
        lua_setfield(L, res, "out");
    }
    return 1;
}

void bl_lua_open_post(lua_State *L)
{
    lua_pushcfunction(L, l_third_octave);
    lua_setfield(L, -2, "third_octave");
}
