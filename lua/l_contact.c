/*
 * l_contact.c -- the `ballast.contact` sub-table: Hertz, Kalker coefficients, creep forces,
 * wheel/rail profiles (ballast.Profile) and the contact-geometry table.
 *
 * Parameter tables are validated (unknown keys are errors); SI units throughout (m, N,
 * Pa, 1/m).  Core errors are raised as "ballast.contact.fn: message" at the caller's line.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "contact.h"
#include "contact_ecfa.h"
#include "contact_geometry.h"
#include "contact_profile.h"
#include "plot.h"

/* A required or optional positive number field. */
static double num(lua_State *L, const char *fn, const char *field, double def, int required)
{
    /* contact parameters are finite (NaN/inf made e.g. a Rail at Y0 = inf; issue 18), but for
     * those whose default is infinite (a flat surface's radius R2y) */
    double v = required ? bl_lua_checknumber_field(L, 1, fn, field)
                        : bl_lua_optnumber_field(L, 1, fn, field, def);
    if (!isfinite(v) && !(!required && (isinf(def) || isnan(def)) && (v == def || isnan(v))))
        bl_lua_errorf(L, "%s: field '%s' must be a finite number, got %g", fn, field, v);
    return v;
}

static int has(lua_State *L, const char *field)
{
    int t = lua_getfield(L, 1, field);
    lua_pop(L, 1);
    return t != LUA_TNIL;
}

static void setnum(lua_State *L, const char *k, double v)
{
    lua_pushnumber(L, v);
    lua_setfield(L, -2, k);
}

/* ---- ballast.contact.kalker{g=, nu=} ------------------------------------------------ */

static int l_kalker(lua_State *L)
{
    static const char *const keys[] = {"g", "nu", NULL};
    const char *fn = "ballast.contact.kalker";
    bl_lua_checkopts(L, 1, fn, keys);
    double g = num(L, fn, "g", 0, 1), nu = num(L, fn, "nu", 0.28, 0);
    bl_kalker k;
    if (bl_kalker_coeffs(bl_lua_ctx(L), g, nu, &k)) return bl_lua_fail(L, fn);
    lua_createtable(L, 0, 5);
    setnum(L, "C11", k.C11);
    setnum(L, "C22", k.C22);
    setnum(L, "C23", k.C23);
    setnum(L, "C33", k.C33);
    lua_pushboolean(L, bl_kalker_in_range(g));
    lua_setfield(L, -2, "in_table");
    return 1;
}

/* ---- ballast.contact.hertz{...} ----------------------------------------------------- */

static int l_hertz(lua_State *L)
{
    static const char *const keys[] = {"N", "delta", "E", "nu", "E2", "nu2", "A", "B",
                                       "R1x", "R1y", "R2x", "R2y", NULL};
    const char *fn = "ballast.contact.hertz";
    bl_lua_checkopts(L, 1, fn, keys);
    bl_ctx *ctx = bl_lua_ctx(L);
    double E = num(L, fn, "E", 2.1e11, 0), nu = num(L, fn, "nu", 0.3, 0);
    double E2 = num(L, fn, "E2", E, 0), nu2 = num(L, fn, "nu2", nu, 0);
    if (!(E > 0) || !(E2 > 0) || !(nu > -1 && nu < 0.5) || !(nu2 > -1 && nu2 < 0.5))
        return luaL_error(L, "%s: need E, E2 > 0 [Pa] and -1 < nu, nu2 < 0.5", fn);
    double A, B;
    int by_ab = has(L, "A") || has(L, "B");
    int by_r = has(L, "R1x") || has(L, "R1y") || has(L, "R2x") || has(L, "R2y");
    if (by_ab && by_r)
        return luaL_error(L, "%s: give either A, B or the radii R1x, R1y, R2x, R2y, not both",
                          fn);
    if (by_r) {
        bl_hertz_curvatures(num(L, fn, "R1x", INFINITY, 0), num(L, fn, "R1y", INFINITY, 0),
                            num(L, fn, "R2x", INFINITY, 0), num(L, fn, "R2y", INFINITY, 0),
                            &A, &B);
    } else {
        A = num(L, fn, "A", 0, 1);
        B = num(L, fn, "B", 0, 1);
    }
    double Es = bl_hertz_estar(E, nu, E2, nu2);
    bl_hertz h;
    int st;
    if (has(L, "N") == has(L, "delta"))
        return luaL_error(L, "%s: give exactly one of N (normal force [N]) or delta "
                          "(penetration [m])", fn);
    if (has(L, "N")) st = bl_hertz_solve(ctx, A, B, Es, num(L, fn, "N", 0, 1), &h);
    else st = bl_hertz_from_delta(ctx, A, B, Es, num(L, fn, "delta", 0, 1), &h);
    if (st) return bl_lua_fail(L, fn);
    lua_createtable(L, 0, 9);
    setnum(L, "a", h.a);
    setnum(L, "b", h.b);
    setnum(L, "delta", h.delta);
    setnum(L, "p0", h.p0);
    setnum(L, "K", h.K);
    setnum(L, "N", h.K * pow(h.delta, 1.5));
    setnum(L, "e", h.e);
    setnum(L, "Estar", Es);
    setnum(L, "A", A);
    setnum(L, "B", B);
    return 1;
}

/* ---- ballast.contact.creep{...} ----------------------------------------------------- */

static int l_creep(lua_State *L)
{
    static const char *const keys[] = {"method", "a", "b", "N", "mu", "G", "nu", "xi", "eta",
                                       "phi", "nx", "ny", "bound", NULL};
    static const char *const bounds[] = {"parabolic", "elliptic", NULL};
    const char *fn = "ballast.contact.creep";
    bl_lua_checkopts(L, 1, fn, keys);
    bl_creep_input in;
    bl_creep_defaults(&in);
    int method =
        bl_lua_optenum_field(L, 1, fn, "method", bl_creep_method_names, BL_CREEP_FASTSIM);
    in.a = num(L, fn, "a", 0, 1);
    in.b = num(L, fn, "b", 0, 1);
    in.N = num(L, fn, "N", 0, 1);
    in.mu = num(L, fn, "mu", in.mu, 0);
    in.G = num(L, fn, "G", in.G, 0);
    in.nu = num(L, fn, "nu", in.nu, 0);
    in.xi = num(L, fn, "xi", 0, 0);
    in.eta = num(L, fn, "eta", 0, 0);
    in.phi = num(L, fn, "phi", 0, 0);
    in.nx = (int)bl_lua_optinteger_field(L, 1, fn, "nx", in.nx);
    in.ny = (int)bl_lua_optinteger_field(L, 1, fn, "ny", in.ny);
    in.parabolic = bl_lua_optenum_field(L, 1, fn, "bound", bounds, 0) == 0;
    bl_creep_output o;
    if (bl_creep_forces(bl_lua_ctx(L), method, &in, &o)) return bl_lua_fail(L, fn);
    lua_createtable(L, 0, 4);
    setnum(L, "Fx", o.Fx);
    setnum(L, "Fy", o.Fy);
    setnum(L, "Mz", o.Mz);
    if (o.adhesion >= 0) setnum(L, "adhesion", o.adhesion);
    return 1;
}

/* ---- ballast.Profile ---------------------------------------------------------------- */

#define PROFILE_T "ballast.Profile"

typedef struct lprofile {
    bl_profile *p;
} lprofile;

static bl_profile *check_profile(lua_State *L, int idx)
{
    lprofile *u = luaL_checkudata(L, idx, PROFILE_T);
    if (!u->p) bl_lua_freed(L, idx, PROFILE_T);
    return u->p;
}

/* The bl_profile of the ballast.Profile at idx (borrowed), for other bindings (bl_lua.h). */
struct bl_profile *bl_lua_checkprofile(lua_State *L, int idx) { return check_profile(L, idx); }

/* Push a new Profile userdata owning p. */
/* Push an empty ballast.Profile for the core to fill (&u->p): it exists before the profile,
 * so nothing leaks if a Lua call raises (out of memory) once the profile is made. */
static lprofile *new_profile(lua_State *L)
{
    lprofile *u = lua_newuserdatauv(L, sizeof *u, 0);
    u->p = NULL;
    luaL_setmetatable(L, PROFILE_T);
    return u;
}

static int profile_gc(lua_State *L)
{
    lprofile *u = luaL_checkudata(L, 1, PROFILE_T);
    bl_profile_free(&u->p);
    return 0;
}

static int profile_tostring(lua_State *L)
{
    bl_profile *p = check_profile(L, 1);
    double y0, y1;
    bl_profile_yrange(p, &y0, &y1);
    lua_pushfstring(L, "Profile: %s (%s, %d points, y %f..%f mm)", p->name,
                    p->kind == BL_PROFILE_WHEEL ? "wheel" : p->kind == BL_PROFILE_RAIL ? "rail"
                                                                                   : "?",
                    p->n, y0 * 1e3, y1 * 1e3);
    return 1;
}

static int envelope_side(lua_State *L, const bl_profile *p, int idx)
{
    static const char *const sides[] = {"auto", "top", "bottom", NULL};
    int side = lua_isnoneornil(L, idx)
                   ? 0 : bl_lua_checkenum(L, idx, "Profile", "the envelope side", sides);
    if (side == 0) return p->kind != BL_PROFILE_WHEEL;   /* rails: top, wheels: bottom */
    return side == 1;
}

/* p:evaluate(y [, "top"|"bottom"]) -> z, dz/dy, d2z/dy2 */
static int profile_evaluate(lua_State *L)
{
    bl_profile *p = check_profile(L, 1);
    double y = luaL_checknumber(L, 2), z, d1, d2;
    if (bl_profile_z_at_y(p, y, envelope_side(L, p, 3), &z, &d1, &d2)) {
        double y0, y1;
        bl_profile_yrange(p, &y0, &y1);
        return luaL_error(L, "Profile:evaluate: y = %f m is outside the profile (%f .. %f m)",
                          y, y0, y1);
    }
    lua_pushnumber(L, z);
    lua_pushnumber(L, d1);
    lua_pushnumber(L, d2);
    return 3;
}

/* p:curvature(y [, side]) -> signed curvature [1/m] of the curve at lateral y */
static int profile_curvature(lua_State *L)
{
    bl_profile *p = check_profile(L, 1);
    double y = luaL_checknumber(L, 2), s;
    if (bl_profile_s_at_y(p, y, envelope_side(L, p, 3), &s))
        return luaL_error(L, "Profile:curvature: y = %f m is outside the profile", y);
    lua_pushnumber(L, bl_profile_curvature(p, s));
    return 1;
}

/* p:points() -> {y...}, {z...} (the processed points, m) */
static int profile_points(lua_State *L)
{
    bl_profile *p = check_profile(L, 1);
    lua_createtable(L, p->n, 0);
    lua_createtable(L, p->n, 0);
    for (int i = 0; i < p->n; i++) {
        lua_pushnumber(L, p->y[i]);
        lua_rawseti(L, -3, i + 1);
        lua_pushnumber(L, p->z[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 2;
}

/* p:export(path [, {ds=, format="table"|"simpack"}]) */
static int profile_export(lua_State *L)
{
    static const char *const keys[] = {"ds", "format", NULL};
    static const char *const fmts[] = {"table", "simpack", NULL};
    const char *fn = "Profile:export";
    bl_profile *p = check_profile(L, 1);
    const char *path = luaL_checkstring(L, 2);
    double ds = 0;
    int simpack = 0;
    if (!lua_isnoneornil(L, 3)) {
        bl_lua_checkopts(L, 3, fn, keys);
        ds = bl_lua_optnumber_field(L, 3, fn, "ds", 0);
        simpack = bl_lua_optenum_field(L, 3, fn, "format", fmts, 0);
    } else {
        size_t n = strlen(path);
        simpack = n > 4 && (!strcmp(path + n - 4, ".prr") || !strcmp(path + n - 4, ".prw"));
    }
    if (bl_profile_write(bl_lua_ctx(L), p, path, ds, simpack)) return bl_lua_fail(L, fn);
    return 0;
}

/* p:plot{out=, title=} -> PNG of z(y) in mm */
static int profile_plot(lua_State *L)
{
    static const char *const keys[] = {"out", "title", NULL};
    const char *fn = "Profile:plot";
    bl_profile *p = check_profile(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    const char *out = bl_lua_optstring_field(L, 2, fn, "out", NULL);
    if (!out || !*out) return luaL_error(L, "%s: field 'out' (the PNG file) is required", fn);
    const char *title = bl_lua_optstring_field(L, 2, fn, "title", p->name);
    bl_ctx *ctx = bl_lua_ctx(L);
    double *xy = bl_malloc(ctx, 2 * (size_t)p->n * sizeof(double));
    if (!xy) return bl_lua_fail(L, fn);
    for (int i = 0; i < p->n; i++) xy[i] = p->y[i] * 1e3, xy[p->n + i] = p->z[i] * 1e3;
    bl_series s = {.label = p->name, .n = p->n, .x = xy, .y = xy + p->n};
    bl_plot_opts o;
    bl_plot_opts_default(&o);
    o.title = title;
    o.xlabel = "lateral y [mm] (field side +)";
    o.ylabel = "height z [mm]";
    o.legend = BL_LEGEND_NONE;
    int st = bl_plot_png(ctx, &o, &s, 1, out);
    bl_free(ctx, xy);
    if (st) return bl_lua_fail(L, fn);
    return 0;
}

static int profile_index(lua_State *L)
{
    luaL_checkudata(L, 1, PROFILE_T);
    if (bl_lua_index_method(L, PROFILE_T)) return 1;
    bl_profile *p = check_profile(L, 1);
    const char *k = luaL_checkstring(L, 2);
    double y0, y1;
    bl_profile_yrange(p, &y0, &y1);
    if (!strcmp(k, "name")) lua_pushstring(L, p->name);
    else if (!strcmp(k, "kind"))
        lua_pushstring(L, p->kind == BL_PROFILE_WHEEL ? "wheel"
                          : p->kind == BL_PROFILE_RAIL ? "rail" : "unknown");
    else if (!strcmp(k, "n")) lua_pushinteger(L, p->n);
    else if (!strcmp(k, "ymin")) lua_pushnumber(L, y0);
    else if (!strcmp(k, "ymax")) lua_pushnumber(L, y1);
    else {
        luaL_getmetatable(L, PROFILE_T);
        lua_getfield(L, -1, "__methods");
        lua_getfield(L, -1, k);
        if (lua_isnil(L, -1))
            return luaL_error(L, "ballast.Profile has no field or method '%s'", k);
    }
    return 1;
}

static const char *const kinds[] = {"rail", "wheel", NULL};

/* ballast.contact.profile(path [, opts]) or profile{points=, kind=, smooth=, name=} */
static int l_profile(lua_State *L)
{
    const char *fn = "ballast.contact.profile";
    bl_ctx *ctx = bl_lua_ctx(L);
    if (lua_type(L, 1) == LUA_TSTRING) {
        static const char *const keys[] = {"unit", "mirror_y", "smooth", "kind", NULL};
        bl_profile_opts o;
        bl_profile_opts_default(&o);
        if (!lua_isnoneornil(L, 2)) {
            bl_lua_checkopts(L, 2, fn, keys);
            o.unit = bl_lua_optnumber_field(L, 2, fn, "unit", 0);
            o.mirror_y = bl_lua_optboolean_field(L, 2, fn, "mirror_y", 0);
            o.smooth = bl_lua_optfinite_field(L, 2, fn, "smooth", -1);
            if (lua_getfield(L, 2, "kind") != LUA_TNIL)
                o.kind = bl_lua_optenum_field(L, 2, fn, "kind", kinds, 0);
            lua_pop(L, 1);
        }
        lprofile *u = new_profile(L);
        if (bl_profile_read(ctx, lua_tostring(L, 1), &o, &u->p)) return bl_lua_fail(L, fn);
        return 1;
    }
    static const char *const keys[] = {"points", "kind", "smooth", "name", NULL};
    bl_lua_checkopts(L, 1, fn, keys);
    int kind = has(L, "kind") ? bl_lua_optenum_field(L, 1, fn, "kind", kinds, 0)
                              : BL_PROFILE_UNKNOWN;
    double smooth = bl_lua_optfinite_field(L, 1, fn, "smooth", 0);
    const char *name = bl_lua_optstring_field(L, 1, fn, "name", "points");
    if (lua_getfield(L, 1, "points") != LUA_TTABLE)
        return luaL_error(L, "%s: give a file path or points = {{y, z}, ...} [m]", fn);
    int n = (int)luaL_len(L, -1);
    /* Lua-owned scratch: rows {y, z}, then the y and z columns */
    double *rows = lua_newuserdatauv(L, 4 * (size_t)(n > 0 ? n : 1) * sizeof(double), 0);
    double *yz = rows + 2 * (size_t)n;
    bl_lua_checkmatrix(L, -2, fn, "points", n, 2, rows);
    for (int i = 0; i < n; i++) yz[i] = rows[2 * i], yz[n + i] = rows[2 * i + 1];
    lprofile *u = new_profile(L);
    if (bl_profile_from_points(ctx, n, yz, yz + n, smooth, kind, name, &u->p))
        return bl_lua_fail(L, fn);
    return 1;
}

/* ballast.contact.wheel_profile{...} (parametric) */
static int l_wheel_profile(lua_State *L)
{
    static const char *const keys[] = {"tread_slope", "flange_height", "flange_angle",
                                       "root_radius", "tip_radius", "flange_thickness",
                                       "field_width", NULL};
    const char *fn = "ballast.contact.wheel_profile";
    if (lua_isnoneornil(L, 1)) lua_newtable(L), lua_replace(L, 1);
    bl_lua_checkopts(L, 1, fn, keys);
    bl_wheel_params w;
    bl_wheel_params_default(&w);
    w.tread_slope = num(L, fn, "tread_slope", w.tread_slope, 0);
    w.flange_height = num(L, fn, "flange_height", w.flange_height, 0);
    w.flange_angle = num(L, fn, "flange_angle", w.flange_angle, 0);
    w.root_radius = num(L, fn, "root_radius", w.root_radius, 0);
    w.tip_radius = num(L, fn, "tip_radius", w.tip_radius, 0);
    w.flange_thickness = num(L, fn, "flange_thickness", w.flange_thickness, 0);
    w.field_width = num(L, fn, "field_width", w.field_width, 0);
    lprofile *u = new_profile(L);
    if (bl_profile_wheel(bl_lua_ctx(L), &w, &u->p)) return bl_lua_fail(L, fn);
    return 1;
}

/* ballast.contact.rail_profile{...} (parametric head, optional cant) */
static int l_rail_profile(lua_State *L)
{
    static const char *const keys[] = {"r_crown", "w_crown", "r_shoulder", "w_shoulder",
                                       "r_corner", "depth", "cant", NULL};
    const char *fn = "ballast.contact.rail_profile";
    if (lua_isnoneornil(L, 1)) lua_newtable(L), lua_replace(L, 1);
    bl_lua_checkopts(L, 1, fn, keys);
    bl_rail_params r;
    bl_rail_params_default(&r);
    r.r_crown = num(L, fn, "r_crown", r.r_crown, 0);
    r.w_crown = num(L, fn, "w_crown", r.w_crown, 0);
    r.r_shoulder = num(L, fn, "r_shoulder", r.r_shoulder, 0);
    r.w_shoulder = num(L, fn, "w_shoulder", r.w_shoulder, 0);
    r.r_corner = num(L, fn, "r_corner", r.r_corner, 0);
    r.depth = num(L, fn, "depth", r.depth, 0);
    double cant = num(L, fn, "cant", 0, 0);
    bl_ctx *ctx = bl_lua_ctx(L);
    lprofile *u = new_profile(L);
    if (bl_profile_rail(ctx, &r, &u->p)) return bl_lua_fail(L, fn);
    if (cant != 0 && bl_profile_rotate(u->p, atan(cant), 0, 0)) return bl_lua_fail(L, fn);
    return 1;
}

/* ---- ballast.contact.geometry / conicity ------------------------------------------- */

static const char *const geom_keys[] = {"wheel", "rail", "gauge", "flange_back", "r0", "cant",
                                        "y", "yaw", "fb_pos", "gauge_height", "step",
                                        "amplitude", NULL};

static void geom_params(lua_State *L, const char *fn, bl_geom_params *p)
{
    bl_geom_params_default(p);
    lua_getfield(L, 1, "wheel");
    bl_lua_checkudata_field(L, -1, fn, "wheel", PROFILE_T);
    p->wheel = check_profile(L, -1);
    lua_getfield(L, 1, "rail");
    bl_lua_checkudata_field(L, -1, fn, "rail", PROFILE_T);
    p->rail = check_profile(L, -1);
    lua_pop(L, 2);
    p->gauge = num(L, fn, "gauge", p->gauge, 0);
    p->flange_back = num(L, fn, "flange_back", p->flange_back, 0);
    p->r0 = num(L, fn, "r0", p->r0, 0);
    p->cant = num(L, fn, "cant", p->cant, 0);
    p->fb_pos = num(L, fn, "fb_pos", p->fb_pos, 0);
    p->gauge_height = num(L, fn, "gauge_height", p->gauge_height, 0);
    p->step = num(L, fn, "step", p->step, 0);
}

/* One side of a geometry row; ysign = -1 for the right side: the core gives each side's Y
 * in its own mirrored frame (outwards from the track centre), the binding reports track
 * coordinates (right rail at y < 0, docs/api/track.md "Rail sides"). */
static void push_side(lua_State *L, const bl_geom_side *s, double ysign)
{
    lua_createtable(L, 0, 10);
    setnum(L, "y_rail", s->y_rail);
    setnum(L, "y_wheel", s->y_wheel);
    setnum(L, "angle", s->angle);
    setnum(L, "r", s->r);
    setnum(L, "X", s->X);
    setnum(L, "Y", ysign * s->Y);
    setnum(L, "Z", s->Z);
    lua_pushboolean(L, s->two_point);
    lua_setfield(L, -2, "two_point");
    if (isfinite(s->gap2)) {
        setnum(L, "y_rail2", s->y_rail2);
        setnum(L, "gap2", s->gap2);
    }
}

static void push_row(lua_State *L, const bl_geom_row *r)
{
    lua_createtable(L, 0, 9);
    setnum(L, "y", r->y);
    setnum(L, "yaw", r->yaw);
    setnum(L, "roll", r->roll);
    setnum(L, "z", r->z);
    setnum(L, "dr", r->dr);
    setnum(L, "conicity", r->conicity);
    push_side(L, &r->right, -1.0);
    lua_setfield(L, -2, "right");
    push_side(L, &r->left, 1.0);
    lua_setfield(L, -2, "left");
}

/* Evaluate one y (at stack top if number) into a pushed row; frees g on error. */
/* Numbers of field k of the parameter table: a number, a list, or absent (then the ndef
 * values d0 + dstep i); *type is the field's Lua type.  Lua-owned scratch left on the
 * stack, read before any core object exists, so an error leaks nothing. */
static double *num_or_list(lua_State *L, const char *fn, const char *k, int ndef, double d0,
                           double dstep, int *n, int *type)
{
    int t = *type = lua_getfield(L, 1, k);
    double *v;
    if (t == LUA_TTABLE) {
        char what[32];
        snprintf(what, sizeof what, "field '%s'", k);
        v = bl_lua_checkarray(L, -1, fn, what, 0, n);
    } else if (t == LUA_TNUMBER || t == LUA_TNIL) {
        *n = t == LUA_TNUMBER ? 1 : ndef;
        v = lua_newuserdatauv(L, (size_t)*n * sizeof(double) + 1, 0);
        for (int i = 0; i < *n; i++) v[i] = t == LUA_TNUMBER ? lua_tonumber(L, -2) : d0 + dstep * i;
        if (t == LUA_TNUMBER && !isfinite(v[0]))
            bl_lua_errorf(L, "%s: field '%s' must be a finite number, got %g", fn, k, v[0]);
    } else {
        luaL_error(L, "%s: field '%s' must be a number or a list of numbers [m], got %s", fn, k,
                   luaL_typename(L, -1));
        return NULL;
    }
    lua_remove(L, -2); /* the field; the scratch stays */
    return v;
}

static int l_geometry(lua_State *L)
{
    const char *fn = "ballast.contact.geometry";
    bl_lua_checkopts(L, 1, fn, geom_keys);
    if (has(L, "amplitude")) return luaL_error(L, "%s: 'amplitude' belongs to "
                                                "ballast.contact.conicity", fn);
    bl_geom_params p;
    geom_params(L, fn, &p);
    double yaw = num(L, fn, "yaw", 0, 0);
    int n, t;
    const double *y = num_or_list(L, fn, "y", 41, -0.010, 0.0005, &n, &t);
    bl_geom_row *rows = lua_newuserdatauv(L, (size_t)n * sizeof *rows + 1, 0);
    bl_geometry *g = NULL;
    if (bl_geometry_new(bl_lua_ctx(L), &p, &g)) return bl_lua_fail(L, fn);
    int st = 0;
    for (int i = 0; i < n && !st; i++) st = bl_geometry_eval(g, y[i], yaw, &rows[i]);
    bl_geometry_free(&g); /* freed before anything is pushed */
    if (st) return bl_lua_fail(L, fn);
    if (t == LUA_TNUMBER) {
        push_row(L, &rows[0]);
        return 1;
    }
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        push_row(L, &rows[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

static int l_conicity(lua_State *L)
{
    const char *fn = "ballast.contact.conicity";
    bl_lua_checkopts(L, 1, fn, geom_keys);
    if (has(L, "y") || has(L, "yaw"))
        return luaL_error(L, "%s: use 'amplitude' (y and yaw belong to geometry)", fn);
    bl_geom_params p;
    geom_params(L, fn, &p);
    int n, t;
    const double *A = num_or_list(L, fn, "amplitude", 1, 0.003, 0, &n, &t);
    double *lam = lua_newuserdatauv(L, (size_t)n * sizeof(double) + 1, 0);
    bl_geometry *g = NULL;
    if (bl_geometry_new(bl_lua_ctx(L), &p, &g)) return bl_lua_fail(L, fn);
    int st = 0;
    for (int i = 0; i < n && !st; i++) st = bl_geometry_conicity(g, A[i], 32, &lam[i]);
    bl_geometry_free(&g);
    if (st) return bl_lua_fail(L, fn);
    if (t == LUA_TTABLE) bl_lua_pushvec(L, lam, n);
    else lua_pushnumber(L, lam[0]);
    return 1;
}

/* ---- ballast.Rail and ballast.contact.wheel_rail (3D contact element) -------------- */

#define RAIL_T "ballast.Rail"

typedef struct lrail {
    bl_rail *r;
    bl_contact_state st;          /* warm start of the last wheel evaluated on this rail */
} lrail;

static lrail *check_rail(lua_State *L, int idx)
{
    lrail *u = luaL_checkudata(L, idx, RAIL_T);
    if (!u->r) bl_lua_freed(L, idx, RAIL_T);
    /* the rail evaluates its Profile (user value 1, kept from the collector): an explicit
     * __gc of it would leave the rail reading freed memory */
    lua_getiuservalue(L, idx, 1);
    lprofile *p = luaL_testudata(L, -1, PROFILE_T);
    if (p && !p->p) {
        const char *msg = "its profile was freed (attempt to use a freed ballast.Profile)";
        if (idx > 0) luaL_argerror(L, idx, msg);
        luaL_error(L, "ballast.Rail: %s", msg);
    }
    lua_pop(L, 1);
    return u;
}

static int rail_gc(lua_State *L)
{
    lrail *u = luaL_checkudata(L, 1, RAIL_T);
    bl_rail_free(&u->r);
    return 0;
}

/* Rail sides (docs/api/track.md, "Rail sides"): x along the track, z up, y to the LEFT of
 * a vehicle running towards +x, so the RIGHT rail is at y < 0 (ballast.track's
 * layout.rails.right, the wheelset preset's right suspension) and the left rail at y > 0.
 * The core's side is the sign of Y towards the profile's field side: -1 right, +1 left. */
static const char *const RAIL_SIDES[] = {"right", "left", NULL};
#define TRACK_HALF_GAUGE 0.75565   /* ballast.track's default gauge 1.5113 m / 2 */
/* Contact forces above this are no physical wheel load (a 40 t heavy-haul axle puts 0.2 MN
 * on a wheel; impacts of wheel flats reach a few times that): a wrong rail side, position
 * or unit.  wheel_rail{max_force=} changes it. */
#define MAX_CONTACT_FORCE 2e6

/* side = "right" | "left" (numbers are refused: their meaning was ambiguous) -> core sign */
static int side_field(lua_State *L, const char *fn, int def)
{
    int t = lua_getfield(L, 1, "side");
    if (t == LUA_TNUMBER)
        luaL_error(L, "%s: field 'side' must be \"right\" (the rail at y < 0) or \"left\" "
                   "(y > 0), got the number %s (numbers are not accepted: x runs along the "
                   "track, z up, y to the left)", fn, luaL_tolstring(L, -1, NULL));
    lua_pop(L, 1);
    if (t == LUA_TNIL) return def;
    return bl_lua_optenum_field(L, 1, fn, "side", RAIL_SIDES, 0) == 0 ? -1 : 1;
}

/* ballast.contact.rail{profile=, x=, side=, Y0=, Z0=} */
static int l_rail(lua_State *L)
{
    static const char *const keys[] = {"profile", "x", "side", "Y0", "Z0", NULL};
    const char *fn = "ballast.contact.rail";
    bl_lua_checkopts(L, 1, fn, keys);
    lua_getfield(L, 1, "profile");
    bl_lua_checkudata_field(L, -1, fn, "profile", PROFILE_T);
    bl_profile *p = check_profile(L, -1);
    int side = side_field(L, fn, -1);
    double Y0 = num(L, fn, "Y0", side * TRACK_HALF_GAUGE, 0), Z0 = num(L, fn, "Z0", 0, 0);
    if (Y0 * side <= 0) {
        char msg[256];
        snprintf(msg, sizeof msg, "%s: field 'Y0' = %g m puts the %s rail on the wrong side: "
                 "the right rail lies at y < 0, the left at y > 0 (x along the track, z up)",
                 fn, Y0, side < 0 ? "right" : "left");
        return luaL_error(L, "%s", msg);
    }
    if (lua_getfield(L, 1, "x") != LUA_TTABLE)
        return luaL_error(L, "%s: field 'x' must list at least 2 node positions [m]", fn);
    int n;
    double *x = bl_lua_checkarray(L, -1, fn, "field 'x'", 2, &n); /* Lua-owned scratch */
    bl_ctx *ctx = bl_lua_ctx(L);
    lrail *u = lua_newuserdatauv(L, sizeof *u, 1);
    memset(u, 0, sizeof *u);
    luaL_setmetatable(L, RAIL_T);
    if (bl_rail_new(ctx, p, side, Y0, Z0, n, x, &u->r)) return bl_lua_fail(L, fn);
    lua_getfield(L, 1, "profile");          /* keep the profile alive */
    lua_setiuservalue(L, -2, 1);
    return 1;
}

/* rail:set_state{q=, qd=}: 6n nodal DOF (ux uy uz rx ry rz per node) and velocities */
static int rail_set_state(lua_State *L)
{
    static const char *const keys[] = {"q", "qd", NULL};
    const char *fn = "Rail:set_state";
    lrail *u = check_rail(L, 1);
    bl_lua_checkopts(L, 2, fn, keys);
    int nd = 6 * u->r->n;
    /* scratch owned by Lua, so that an error while reading the arrays leaks nothing */
    double *q = lua_newuserdatauv(L, 2 * (size_t)nd * sizeof(double), 0);
    memset(q, 0, 2 * (size_t)nd * sizeof(double));
    int hasqd = 0;
    bl_lua_vec_field(L, 2, fn, "q", nd, q);
    hasqd = bl_lua_vec_field(L, 2, fn, "qd", nd, q + nd);
    bl_rail_set_state(u->r, q, hasqd ? q + nd : NULL);
    return 0;
}

static int rail_index(lua_State *L)
{
    luaL_checkudata(L, 1, RAIL_T);
    if (bl_lua_index_method(L, RAIL_T)) return 1;
    lrail *u = check_rail(L, 1);
    const char *k = luaL_checkstring(L, 2);
    if (!strcmp(k, "n")) lua_pushinteger(L, u->r->n);
    else if (!strcmp(k, "side")) lua_pushstring(L, u->r->side < 0 ? "right" : "left");
    else if (!strcmp(k, "Y0")) lua_pushnumber(L, u->r->Y0);
    else {
        luaL_getmetatable(L, RAIL_T);
        lua_getfield(L, -1, "__methods");
        lua_getfield(L, -1, k);
        if (lua_isnil(L, -1))
            return luaL_error(L, "ballast.Rail has no field or method '%s'", k);
    }
    return 1;
}

/* t[k] = {v[0], ..., v[n-1]} for the table t at the top */
static void push_vec(lua_State *L, const double *v, int n, const char *k)
{
    bl_lua_pushvec(L, v, n);
    lua_setfield(L, -2, k);
}

static void push_point(lua_State *L, const bl_contact_point *c)
{
    lua_createtable(L, 0, 20);
    setnum(L, "delta", c->delta), setnum(L, "delta_dot", c->delta_dot);
    setnum(L, "N", c->N), setnum(L, "Fx", c->Fx), setnum(L, "Fy", c->Fy);
    setnum(L, "Mz", c->Mz), setnum(L, "xi", c->xi), setnum(L, "eta", c->eta);
    setnum(L, "phi", c->phi), setnum(L, "a", c->hertz.a), setnum(L, "b", c->hertz.b);
    setnum(L, "K", c->hertz.K), setnum(L, "A", c->A), setnum(L, "B", c->B);
    setnum(L, "angle", c->angle), setnum(L, "x", c->x);
    lua_pushinteger(L, c->iterations);
    lua_setfield(L, -2, "iterations");
    lua_pushboolean(L, c->conformal);
    lua_setfield(L, -2, "conformal");
    push_vec(L, c->p_r, 3, "point");
    push_vec(L, c->p_w, 3, "wheel_point");
    push_vec(L, c->n, 3, "normal");
    push_vec(L, c->F, 3, "force");
}

/* ballast.contact.wheel_rail{rail=, wheel=, side=, r0=, position=, roll=, yaw=, pitch=,
 *   velocity=, omega=, E=, nu=, mu=, damping=, method=, nx=, ny=} */
static int l_wheel_rail(lua_State *L)
{
    static const char *const keys[] = {"rail", "wheel", "side", "r0", "position", "roll",
                                       "yaw", "pitch", "velocity", "omega", "E", "nu", "mu",
                                       "damping", "method", "nx", "ny", "max_force", NULL};
    const char *fn = "ballast.contact.wheel_rail";
    bl_lua_checkopts(L, 1, fn, keys);
    lua_getfield(L, 1, "rail");
    bl_lua_checkudata_field(L, -1, fn, "rail", RAIL_T);
    lrail *u = check_rail(L, -1);
    lua_getfield(L, 1, "wheel");
    bl_lua_checkudata_field(L, -1, fn, "wheel", PROFILE_T);
    bl_profile *wp = check_profile(L, -1);
    lua_pop(L, 2);
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_wheel w;
    int side = side_field(L, fn, u->r->side);
    if (side != u->r->side)
        return luaL_error(L, "%s: field 'side' = \"%s\" but the rail is the %s rail (a wheel "
                          "runs on the rail of its own side)", fn, side < 0 ? "right" : "left",
                          u->r->side < 0 ? "right" : "left");
    double fmax = num(L, fn, "max_force", MAX_CONTACT_FORCE, 0);
    if (!(fmax > 0)) return luaL_error(L, "%s: field 'max_force' must be > 0", fn);
    if (bl_wheel_init(ctx, &w, wp, side, num(L, fn, "r0", 0.46, 0))) return bl_lua_fail(L, fn);
    bl_lua_vec_field(L, 1, fn, "position", 3, w.R);
    bl_lua_vec_field(L, 1, fn, "velocity", 3, w.Rd);
    bl_lua_vec_field(L, 1, fn, "omega", 3, w.w);
    bl_rotation_rpy(num(L, fn, "roll", 0, 0), num(L, fn, "yaw", 0, 0),
                    num(L, fn, "pitch", 0, 0), w.A);
    bl_contact_params par;
    bl_contact_params_default(&par);
    par.E = num(L, fn, "E", par.E, 0), par.nu = num(L, fn, "nu", par.nu, 0);
    par.mu = num(L, fn, "mu", par.mu, 0), par.damping = num(L, fn, "damping", 0, 0);
    par.creep_method =
        bl_lua_optenum_field(L, 1, fn, "method", bl_creep_method_names, par.creep_method);
    par.nx = (int)bl_lua_optinteger_field(L, 1, fn, "nx", par.nx);
    par.ny = (int)bl_lua_optinteger_field(L, 1, fn, "ny", par.ny);
    int nd = 6 * u->r->n;
    double *Q = lua_newuserdatauv(L, (size_t)nd * sizeof(double), 0); /* Lua-owned scratch */
    memset(Q, 0, (size_t)nd * sizeof(double));
    bl_contact_result res;
    /* the warm start is kept only from a call that found contact: a failed or lost call
     * (a hostile position, an error below) used to leave its search state -- and the
     * "skip the cold search for 16 calls" counters -- on the rail, so the next good call
     * reported "lost" (issue 18) */
    bl_contact_state st = u->st;
    memset(&u->st, 0, sizeof u->st);
    if (bl_contact_eval(ctx, u->r, &w, &par, &st, &res, Q)) return bl_lua_fail(L, fn);
    for (int i = 0; i < res.ncontact; i++)
        if (res.c[i].N > fmax) {
            char msg[384];
            snprintf(msg, sizeof msg, "%s: contact %d: normal force N = %.3g N exceeds "
                     "max_force = %.3g N, far beyond any wheel load (penetration %.3g mm at y "
                     "= %.4f m): check the rail side (right rail at y < 0), the wheel position "
                     "(m, wheel centre at the taping line) and Z0", fn, i + 1, res.c[i].N, fmax,
                     1e3 * res.c[i].delta, res.c[i].p_r[1]);
            return luaL_error(L, "%s", msg);
        }
    if (res.status == 0) u->st = st;
    lua_createtable(L, 0, 6);
    lua_pushinteger(L, res.ncontact);
    lua_setfield(L, -2, "ncontact");
    lua_pushstring(L, res.status == 0 ? "contact" : res.status == 1 ? "separated" : "lost");
    lua_setfield(L, -2, "status");
    lua_createtable(L, res.ncontact, 0);
    for (int i = 0; i < res.ncontact; i++) {
        push_point(L, &res.c[i]);
        lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, "contacts");
    push_vec(L, res.Fw, 6, "wheel_force");
    push_vec(L, Q, nd, "Q");
    return 1;
}

void bl_lua_open_contact(lua_State *L)
{
    static const luaL_Reg pmethods[] = {{"evaluate", profile_evaluate},
                                        {"curvature", profile_curvature},
                                        {"points", profile_points},
                                        {"export", profile_export},
                                        {"plot", profile_plot},
                                        {NULL, NULL}};
    static const luaL_Reg pmeta[] = {{"__index", profile_index}, {"__gc", profile_gc},
                                     {"__tostring", profile_tostring}, {NULL, NULL}};
    bl_lua_newclass(L, PROFILE_T, pmethods, pmeta);
    static const luaL_Reg rmethods[] = {{"set_state", rail_set_state}, {NULL, NULL}};
    static const luaL_Reg rmeta[] = {{"__index", rail_index}, {"__gc", rail_gc}, {NULL, NULL}};
    bl_lua_newclass(L, RAIL_T, rmethods, rmeta);
    static const luaL_Reg fns[] = {{"kalker", l_kalker},
                                   {"hertz", l_hertz},
                                   {"creep", l_creep},
                                   {"profile", l_profile},
                                   {"wheel_profile", l_wheel_profile},
                                   {"rail_profile", l_rail_profile},
                                   {"geometry", l_geometry},
                                   {"conicity", l_conicity},
                                   {"rail", l_rail},
                                   {"wheel_rail", l_wheel_rail},
                                   {NULL, NULL}};
    lua_newtable(L);
    luaL_setfuncs(L, fns, 0);
    lua_setfield(L, -2, "contact");
}

