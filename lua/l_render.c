/*
 * l_render.c -- Lua binding of the renderer: ballast.render and the frame reader shared
 * with ballast.render_sequence (l_render_seq.c) (docs/api/render.md); ballast.plot and
 * ballast.read_png are in l_render_plot.c.  A frame explains itself by default: the
 * colour bar names the field's unit, the caption names the magnification, an axes triad
 * and a scale bar sit under the model, and the camera frames the flexible part; a mode
 * shape is magnified automatically (AUTO_FRACTION of the model size).
 *
 * Everything read from Lua (fields, displacements, series) is copied into buffers owned
 * by Lua userdata, and the C objects that need freeing (scene, images) live in a
 * garbage-collected box, so a Lua error raised half way (bad field, a frame callback
 * failing) leaks nothing.  The OSMesa renderer is created once per Lua state and kept in
 * the registry.  Generic inputs: `deform` is an array of 3 n (ux uy uz per node) or 6 n
 * (with rotations) numbers, an array of n {ux, uy, uz}, or any object with a
 * :displacements() method returning such an array (static results, mode shapes, run
 * frames); `field` is a built-in name, an array of nodal or element values, or a name
 * that the deform object resolves through its :field(name) method (stresses ...).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "colormap.h"
#include "model.h"
#include "plot.h"
#include "progress.h"
#include "render.h"
#include "l_render.h"

#define RENDERER_KEY "ballast.renderer"


/* ---- gc box for C objects ---------------------------------------------------------- */


int bl_lr_box_gc(lua_State *L)
{
    /* a RenderBox or an Image (the two classes share the box); anything else raises */
    bl_lr_box *b = luaL_testudata(L, 1, "ballast.RenderBox");
    if (!b) b = luaL_checkudata(L, 1, "ballast.Image");
    if (b->p && b->fn) b->fn(&b->p);
    b->p = NULL;
    return 0;
}

bl_lr_box *bl_lr_push_box(lua_State *L, void (*fn)(void **))
{
    bl_lr_box *b = lua_newuserdatauv(L, sizeof *b, 0);
    b->p = NULL;
    b->fn = fn;
    if (luaL_newmetatable(L, "ballast.RenderBox")) {
        lua_pushcfunction(L, bl_lr_box_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    return b;
}

static void free_scene(void **p) { bl_scene_free((bl_scene **)p); }
void bl_lr_free_image(void **p) { bl_image_free((bl_image **)p); }
static void free_renderer(void **p) { bl_renderer_free((bl_renderer **)p); }

/* Scratch memory owned by a new userdata on the stack. */
double *bl_lr_doubles(lua_State *L, size_t n)
{
    return lua_newuserdatauv(L, (n ? n : 1) * sizeof(double), 0);
}

bl_renderer *bl_lr_renderer(lua_State *L, const char *fn)
{
    if (lua_getfield(L, LUA_REGISTRYINDEX, RENDERER_KEY) == LUA_TUSERDATA) {
        bl_lr_box *b = lua_touserdata(L, -1);
        lua_pop(L, 1);
        if (b->p) return b->p;
    } else {
        lua_pop(L, 1);
    }
    bl_lr_box *b = bl_lr_push_box(L, free_renderer);
    bl_renderer *r = NULL;
    if (bl_renderer_new(bl_lua_ctx(L), &r)) return bl_lua_fail(L, fn), NULL;
    b->p = r;
    lua_setfield(L, LUA_REGISTRYINDEX, RENDERER_KEY);
    return r;
}

/* ---- reading arrays ---------------------------------------------------------------- */

/* Copy the numeric array at idx (table or indexable object with __len) into out[n]. */
void bl_lr_read_array(lua_State *L, int idx, const char *fn, const char *what, double *out,
                       lua_Integer n)
{
    idx = lua_absindex(L, idx);
    for (lua_Integer i = 1; i <= n; i++) {
        lua_geti(L, idx, i);
        int isnum;
        double v = lua_tonumberx(L, -1, &isnum);
        if (!isnum)
            luaL_error(L, "%s: %s[%d] is a %s, expected a number", fn, what, (int)i,
                       luaL_typename(L, -1));
        out[i - 1] = v;
        lua_pop(L, 1);
    }
}

/* (obj, name) -> obj[name], run under pcall: an __index that raises on unknown keys
 * then simply means "no such method". */
static int get_field_protected(lua_State *L)
{
    lua_gettable(L, 1);
    return 1;
}

static int has_method(lua_State *L, int idx, const char *name)
{
    int t = lua_type(L, idx);
    if (t != LUA_TTABLE && t != LUA_TUSERDATA) return 0;
    if (t == LUA_TUSERDATA && !luaL_getmetafield(L, idx, "__index")) return 0;
    if (t == LUA_TUSERDATA) lua_pop(L, 1);
    idx = lua_absindex(L, idx);
    lua_pushcfunction(L, get_field_protected);
    lua_pushvalue(L, idx);
    lua_pushstring(L, name);
    int ok = lua_pcall(L, 2, 1, 0) == LUA_OK && lua_isfunction(L, -1);
    lua_pop(L, 1);
    return ok;
}

/* Mode `mode` (1-based) of a modes object with :shape(j, node) -> ux, uy, uz, ... */
static double *read_mode(lua_State *L, int idx, const char *fn, int nn, lua_Integer mode)
{
    double *u = bl_lr_doubles(L, 3 * (size_t)nn);
    for (int n = 0; n < nn; n++) {
        lua_getfield(L, idx, "shape");
        lua_pushvalue(L, idx);
        lua_pushinteger(L, mode);
        lua_pushinteger(L, n + 1);
        lua_call(L, 3, 3);
        for (int k = 0; k < 3; k++) {
            int ok;
            u[3 * n + k] = lua_tonumberx(L, k - 3, &ok);
            if (!ok) luaL_error(L, "%s: deform:shape(%d, %d) did not return numbers", fn,
                                (int)mode, n + 1);
        }
        lua_pop(L, 3);
    }
    return u;
}

/* A result object with only :field(name): assemble its "ux", "uy", "uz" fields. */
static double *read_components(lua_State *L, int idx, const char *fn, int nn)
{
    double *u = bl_lr_doubles(L, 3 * (size_t)nn);
    static const char *const comp[3] = {"ux", "uy", "uz"};
    for (int k = 0; k < 3; k++) {
        lua_getfield(L, idx, "field");
        lua_pushvalue(L, idx);
        lua_pushstring(L, comp[k]);
        lua_call(L, 2, 1);
        if (!lua_istable(L, -1) || luaL_len(L, -1) != nn)
            luaL_error(L, "%s: deform:field('%s') did not return %d nodal values", fn, comp[k],
                       nn);
        for (int n = 0; n < nn; n++) {
            lua_geti(L, -1, n + 1);
            u[3 * n + k] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
    return u;
}

/* Displacements of the value at idx -> 3*nn doubles (pushed userdata), or NULL for nil.
 * mode > 0 selects a mode of a modes object. */
static double *read_deform(lua_State *L, int idx, const char *fn, int nn, lua_Integer mode)
{
    idx = lua_absindex(L, idx);
    if (lua_isnil(L, idx)) {
        if (mode > 0) luaL_error(L, "%s: mode = %d needs deform = <modes>", fn, (int)mode);
        return NULL;
    }
    if (has_method(L, idx, "shape")) {
        if (mode < 1) luaL_error(L, "%s: deform is a set of modes: give mode = j (1-based)", fn);
        return read_mode(L, idx, fn, nn, mode);
    }
    if (mode > 0) luaL_error(L, "%s: mode = %d needs deform = <modes> (an object with :shape)",
                             fn, (int)mode);
    if (has_method(L, idx, "displacements")) {
        lua_getfield(L, idx, "displacements");
        lua_pushvalue(L, idx);
        lua_call(L, 1, 1);
        lua_replace(L, idx);
    } else if (has_method(L, idx, "field")) {
        return read_components(L, idx, fn, nn);
    }
    int t = lua_type(L, idx), has_len = 0;
    if (t == LUA_TUSERDATA && luaL_getmetafield(L, idx, "__len") != LUA_TNIL) has_len = 1, lua_pop(L, 1);
    if (t != LUA_TTABLE && !has_len) /* a userdata of another class has no length */
        luaL_error(L, "%s: deform must be an array of displacements or an object with "
                   ":displacements(), got %s", fn, luaL_typename(L, idx));
    lua_Integer len = luaL_len(L, idx);
    int first_is_table = 0;
    if (len >= 1) {
        first_is_table = lua_geti(L, idx, 1) == LUA_TTABLE;
        lua_pop(L, 1);
    }
    double *u = bl_lr_doubles(L, 3 * (size_t)nn);
    if (first_is_table && len == nn) {
        for (int n = 0; n < nn; n++) {
            char what[48];
            snprintf(what, sizeof what, "deform[%d]", n + 1);
            lua_geti(L, idx, n + 1);
            if (!lua_istable(L, -1) || luaL_len(L, -1) < 3)
                luaL_error(L, "%s: %s must be {ux, uy, uz}", fn, what);
            bl_lr_read_array(L, -1, fn, what, u + 3 * n, 3);
            lua_pop(L, 1);
        }
    } else if (len == 3 * (lua_Integer)nn) {
        bl_lr_read_array(L, idx, fn, "deform", u, len);
    } else if (len == 6 * (lua_Integer)nn) {
        double *u6 = bl_lr_doubles(L, 6 * (size_t)nn);
        bl_lr_read_array(L, idx, fn, "deform", u6, len);
        for (int n = 0; n < nn; n++) memcpy(u + 3 * n, u6 + 6 * n, 3 * sizeof *u);
        lua_pop(L, 1);
    } else {
        luaL_error(L, "%s: deform has %d values; expected %d (3 per node), %d (6 per node) or "
                   "%d {ux, uy, uz} tables", fn, (int)len, 3 * nn, 6 * nn, nn);
    }
    return u;
}

/* Read a vector of k numbers at idx into v; raises naming what. */
void bl_lr_read_vec(lua_State *L, int idx, const char *fn, const char *what, int k, double *v)
{
    bl_lua_checkvec(L, idx, fn, what, k, v); /* the bindings' one vector reader */
}

/* ---- fields ------------------------------------------------------------------------ */

static const char *const builtin_fields[] = {"ux", "uy", "uz", "umag", "x", "y", "z", "part",
                                             NULL};

static int builtin_index(const char *name)
{
    for (int i = 0; builtin_fields[i]; i++)
        if (strcmp(name, builtin_fields[i]) == 0) return i;
    return -1;
}

/* Built-in field `k` -> pushed values. */
static void builtin_field(lua_State *L, const char *fn, int k, const bl_model *m,
                          const double *u, bl_lr_field *f)
{
    int nn = m->nnodes;
    if (k <= 3 && !u) luaL_error(L, "%s: field '%s' needs deform = (a displacement field)", fn,
                                 builtin_fields[k]);
    if (k == 7) {
        f->v = bl_lr_doubles(L, (size_t)m->nel);
        for (int e = 0; e < m->nel; e++) f->v[e] = m->el[e].part + 1;
        f->n = m->nel;
        f->loc = BL_LOC_CELL;
        f->ncat = m->npart > 0 ? m->npart : 1;
        f->names = lua_newuserdatauv(L, sizeof *f->names * (size_t)f->ncat, 0);
        for (int p = 0; p < f->ncat; p++) f->names[p] = p < m->npart ? m->part[p].name : "";
        lua_insert(L, -2); /* keep the values on top for the caller's bookkeeping */
        return;
    }
    f->v = bl_lr_doubles(L, (size_t)nn);
    for (int n = 0; n < nn; n++) {
        const double *d = u ? u + 3 * n : NULL;
        f->v[n] = k < 3   ? d[k]
                  : k == 3 ? sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
                           : m->x[3 * n + (k - 4)];
    }
    f->n = nn;
    f->loc = BL_LOC_NODE;
    f->units = "m";
    f->displacement = k <= 3;
    if (k == 3) f->label = "|u|";
}

/* Units of the fields result objects name (StaticResult:field, Model:stresses keys), for
 * the colour bar of field = "<name>" resolved through deform:field(name). */
static const char *named_field_units(const char *name)
{
    static const char *const tab[][2] = {
        {"ux", "m"},   {"uy", "m"},   {"uz", "m"},   {"umag", "m"}, {"rx", "rad"},
        {"ry", "rad"}, {"rz", "rad"}, {"fx", "N"},   {"fy", "N"},   {"fz", "N"},
        {"mx", "N m"}, {"my", "N m"}, {"mz", "N m"}, {"sxx", "Pa"}, {"syy", "Pa"},
        {"szz", "Pa"}, {"sxy", "Pa"}, {"syz", "Pa"}, {"szx", "Pa"}, {"vm", "Pa"},
        {"exx", "-"},  {"eyy", "-"},  {"ezz", "-"},  {"gxy", "-"},  {"gyz", "-"},
        {"gzx", "-"}};
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++)
        if (strcmp(name, tab[i][0]) == 0) return tab[i][1];
    return NULL;
}

/* The unit of a field multiplied by fs for display: an SI prefix when fs is 10^(3k) and
 * the unit takes one ("m" x 1000 -> "mm", "Pa" x 1e-6 -> "MPa"), else "<unit> x fs". */
static void scaled_units(const char *unit, double fs, char *buf, size_t n)
{
    static const struct { double f; const char *p; } pre[] = {
        {1e9, "n"}, {1e6, "\xc2\xb5"}, {1e3, "m"}, {1e-3, "k"}, {1e-6, "M"}, {1e-9, "G"}};
    if (fs == 1) {
        snprintf(buf, n, "%s", unit);
        return;
    }
    int prefixable = strcmp(unit, "m") == 0 || strcmp(unit, "Pa") == 0 || strcmp(unit, "N") == 0;
    for (size_t i = 0; prefixable && i < sizeof pre / sizeof pre[0]; i++)
        if (fabs(fs / pre[i].f - 1) < 1e-12) {
            snprintf(buf, n, "%s%s", pre[i].p, unit);
            return;
        }
    snprintf(buf, n, "%s \xc3\x97%g", unit, fs);
}

/* The field option of the table at opt -> f (values pushed on the stack when present).
 * deform_obj: stack index of the original deform value (for :field(name)) or 0. */
static void read_field(lua_State *L, int opt, const char *fn, const bl_model *m,
                       const double *u, int deform_obj, bl_lr_field *f)
{
    memset(f, 0, sizeof *f);
    static const char *const at_names[] = {"node", "element", NULL};
    int at = -1;
    if (lua_getfield(L, opt, "field_at") != LUA_TNIL) at = bl_lua_optenum_field(L, opt, fn, "field_at", at_names, 0);
    lua_pop(L, 1);
    int t = lua_getfield(L, opt, "field");
    int vidx = lua_gettop(L);
    if (t == LUA_TNIL) {
        lua_pop(L, 1);
        return;
    }
    if (t == LUA_TSTRING) {
        const char *name = lua_tostring(L, vidx);
        f->label = name;
        int k = builtin_index(name);
        if (k >= 0) {
            builtin_field(L, fn, k, m, u, f);
            lua_remove(L, vidx); /* name stays alive in the options table */
            return;
        }
        if (!(deform_obj && has_method(L, deform_obj, "field")))
            luaL_error(L, "%s: unknown field '%s' (built-in: ux, uy, uz, umag, x, y, z, part; "
                       "or an array of %d nodal or %d element values)", fn, bl_lua_safe(L, name), m->nnodes,
                       m->nel);
        f->units = named_field_units(name);
        lua_getfield(L, deform_obj, "field");
        lua_pushvalue(L, deform_obj);
        lua_pushvalue(L, vidx);
        bl_lua_call_as(L, 2, 1, fn); /* "ballast.render: StaticResult:field: ..." */
        lua_replace(L, vidx);
        t = lua_type(L, vidx);
    }
    int has_len = 0;
    if (t == LUA_TUSERDATA && luaL_getmetafield(L, vidx, "__len") != LUA_TNIL) has_len = 1, lua_pop(L, 1);
    if (t != LUA_TTABLE && !has_len)
        luaL_error(L, "%s: field must be a name or an array of numbers, got %s", fn,
                   luaL_typename(L, vidx));
    lua_Integer len = luaL_len(L, vidx);
    if (at < 0) at = len == m->nnodes ? 0 : len == m->nel ? 1 : -1;
    if (at < 0 || len != (at ? m->nel : m->nnodes))
        luaL_error(L, "%s: the field has %d values; the model has %d nodes and %d elements",
                   fn, (int)len, m->nnodes, m->nel);
    f->v = bl_lr_doubles(L, (size_t)len);
    bl_lr_read_array(L, vidx, fn, "field", f->v, len);
    f->n = (int)len;
    f->loc = at ? BL_LOC_CELL : BL_LOC_NODE;
    lua_remove(L, vidx);
}

/* ---- camera ------------------------------------------------------------------------ */

static void read_box(lua_State *L, int idx, const char *fn, double b[6])
{
    idx = lua_absindex(L, idx);
    if (lua_istable(L, idx) && luaL_len(L, idx) == 2) {
        lua_geti(L, idx, 1);
        bl_lr_read_vec(L, -1, fn, "camera box[1]", 3, b);
        lua_geti(L, idx, 2);
        bl_lr_read_vec(L, -1, fn, "camera box[2]", 3, b + 3);
        lua_pop(L, 2);
    } else {
        bl_lr_read_vec(L, idx, fn, "camera box", 6, b);
    }
    for (int k = 0; k < 3; k++)
        if (!(b[k + 3] > b[k]))
            luaL_error(L, "%s: camera box must have min < max in x, y and z", fn);
}

static void read_camera(lua_State *L, int opt, const char *fn, const bl_model *m,
                        const bl_scene *s, const double *u, double scale, bl_camera *c)
{
    static const char *const keys[] = {"preset", "eye", "target", "up", "perspective",
                                       "fov_deg", "zoom", "box", "part", "x", "span", "frame",
                                       NULL};
    static const char *const presets[] = {"iso", "side", "top", "front", "follow", "free", NULL};
    static const char *const frames[] = {"flexible", "all", NULL};
    bl_camera_default(c);
    int t = lua_getfield(L, opt, "camera");
    int ci = lua_gettop(L);
    if (t == LUA_TSTRING) {
        c->preset = bl_lua_optenum_field(L, opt, fn, "camera", presets, 0);
    } else if (t == LUA_TTABLE) {
        bl_lua_checkopts(L, ci, "ballast.render camera", keys);
        if (lua_getfield(L, ci, "eye") != LUA_TNIL) {
            c->preset = BL_CAM_FREE;
            bl_lr_read_vec(L, -1, fn, "camera eye", 3, c->eye);
            lua_getfield(L, ci, "target");
            bl_lr_read_vec(L, -1, fn, "camera target", 3, c->target);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
        c->preset = bl_lua_optenum_field(L, ci, fn, "preset", presets, c->preset);
        if (c->preset == BL_CAM_FREE && lua_getfield(L, ci, "eye") == LUA_TNIL)
            luaL_error(L, "%s: camera preset 'free' needs eye = {x, y, z} and target = {x, y, z}", fn);
        if (c->preset == BL_CAM_FREE) lua_pop(L, 1);
        if (lua_getfield(L, ci, "up") != LUA_TNIL) bl_lr_read_vec(L, -1, fn, "camera up", 3, c->up);
        lua_pop(L, 1);
        c->perspective = bl_lua_optboolean_field(L, ci, fn, "perspective", 0);
        c->fov_deg = bl_lua_optnumber_field(L, ci, fn, "fov_deg", 30);
        c->zoom = bl_lua_optnumber_field(L, ci, fn, "zoom", 1);
        if (!(c->zoom > 0) || !(c->fov_deg > 0 && c->fov_deg < 170))
            luaL_error(L, "%s: camera zoom must be > 0 and fov_deg in (0, 170)", fn);
        if (lua_getfield(L, ci, "box") != LUA_TNIL) {
            read_box(L, -1, fn, c->box);
            c->has_box = 1;
        }
        lua_pop(L, 1);
        const char *part = bl_lua_optstring_field(L, ci, fn, "part", NULL);
        if (part) {
            int p = bl_model_find_part(m, part);
            if (p < 0) luaL_error(L, "%s: camera part '%s' is not a part of the model", fn, part);
            if (bl_scene_bbox(s, u, scale, p, c->box)) bl_lua_fail(L, fn);
            c->has_box = 1;
        }
        c->frame_all = bl_lua_optenum_field(L, ci, fn, "frame", frames, 0);
        c->follow_x = bl_lua_optnumber_field(L, ci, fn, "x", NAN);
        c->follow_span = bl_lua_optnumber_field(L, ci, fn, "span", 6);
    } else if (t != LUA_TNIL) {
        luaL_error(L, "%s: camera must be a preset name or a table, got %s", fn,
                   luaL_typename(L, ci));
    }
    lua_pop(L, 1);
}

/* ---- frame options ----------------------------------------------------------------- */

static const char *const render_keys[] = {"model", "out", FRAME_KEYS, NULL};

static void read_size(lua_State *L, int opt, const char *fn, bl_render_opts *o)
{
    if (lua_getfield(L, opt, "size") != LUA_TNIL) {
        double wh[2];
        bl_lr_read_vec(L, -1, fn, "size", 2, wh);
        if (!(wh[0] >= 16 && wh[1] >= 16 && wh[0] <= 8192 && wh[1] <= 8192))
            bl_lr_errorf(L, "%s: size {%g, %g}: width and height must be in 16..8192 pixels", fn,
                       wh[0], wh[1]);
        o->width = (int)wh[0];
        o->height = (int)wh[1];
    }
    lua_pop(L, 1);
}

static void read_colors(lua_State *L, int opt, const char *fn, bl_lr_prep *P)
{
    bl_render_opts *o = &P->o;
    const char *cm = bl_lua_optstring_field(L, opt, fn, "colormap", "viridis");
    o->colormap = bl_colormap_find(cm);
    if (o->colormap < 0)
        luaL_error(L, "%s: unknown colormap '%s' (one of %s)", fn, bl_lua_safe(L, cm), bl_colormap_names());
    if (lua_getfield(L, opt, "range") != LUA_TNIL) {
        double r[2];
        bl_lr_read_vec(L, -1, fn, "range", 2, r);
        if (!(r[1] > r[0])) bl_lr_errorf(L, "%s: range {%g, %g} must have min < max", fn, r[0], r[1]);
        o->fixed_range = 1;
        o->vmin = r[0];
        o->vmax = r[1];
    }
    lua_pop(L, 1);
    if (bl_lua_optboolean_field(L, opt, fn, "symmetric", 0) && o->field && !o->fixed_range) {
        double a = 0;
        for (int i = 0; i < o->field_n; i++) a = fmax(a, fabs(o->field[i]));
        o->fixed_range = 1;
        o->vmin = -(a > 0 ? a : 1);
        o->vmax = a > 0 ? a : 1;
    }
}

static void read_annotations(lua_State *L, int opt, const char *fn, const bl_scene *s, bl_lr_prep *P)
{
    bl_render_opts *o = &P->o;
    o->title = bl_lua_optstring_field(L, opt, fn, "title", NULL);
    double t = bl_lua_optnumber_field(L, opt, fn, "time", NAN);
    double v = bl_lua_optnumber_field(L, opt, fn, "speed", NAN);
    if (t == t) snprintf(P->annot[o->nannot], sizeof P->annot[0], "t = %.5g s", t), o->nannot++;
    if (v == v) snprintf(P->annot[o->nannot], sizeof P->annot[0], "v = %.4g m/s", v), o->nannot++;
    if (lua_getfield(L, opt, "annotations") != LUA_TNIL) {
        if (!lua_istable(L, -1)) luaL_error(L, "%s: annotations must be a list of strings", fn);
        lua_Integer n = luaL_len(L, -1);
        for (lua_Integer i = 1; i <= n && o->nannot < BL_RENDER_MAX_ANNOT; i++) {
            lua_geti(L, -1, i);
            const char *a = lua_tostring(L, -1);
            if (!a) luaL_error(L, "%s: annotations[%d] must be a string", fn, (int)i);
            snprintf(P->annot[o->nannot], sizeof P->annot[0], "%s", a);
            o->nannot++;
            lua_pop(L, 1);
        }
    }
    lua_pop(L, 1);
    for (int i = 0; i < o->nannot; i++) o->annot[i] = P->annot[i];
    int wt = lua_getfield(L, opt, "wheel");
    if (wt == LUA_TNUMBER) {
        double box[6];
        bl_scene_bbox(s, o->disp, o->scale, -1, box);
        o->marker[0] = lua_tonumber(L, -1);
        o->marker[1] = 0.5 * (box[1] + box[4]);
        o->marker[2] = box[5];
        o->has_marker = 1;
    } else if (wt != LUA_TNIL) {
        bl_lr_read_vec(L, -1, fn, "wheel", 3, o->marker);
        o->has_marker = 1;
    }
    lua_pop(L, 1);
    o->marker_label = "wheel";
    if (o->camera.preset == BL_CAM_FOLLOW && !(o->camera.follow_x == o->camera.follow_x)) {
        double box[6];
        bl_scene_bbox(s, o->disp, o->scale, -1, box);
        o->camera.follow_x = o->has_marker ? o->marker[0] : 0.5 * (box[0] + box[3]);
    }
}

/* Read all frame options of the table at opt (values pushed stay on the stack). */
/* scale = "auto": the largest displacement of deform (before amplitude) is drawn at this
 * fraction of the model size (the largest side of the undeformed default framing box). */
#define AUTO_FRACTION 0.08

static double max_disp(const double *u, int nn)
{
    double a = 0;
    for (int n = 0; u && n < nn; n++)
        a = fmax(a, sqrt(u[3 * n] * u[3 * n] + u[3 * n + 1] * u[3 * n + 1] + u[3 * n + 2] * u[3 * n + 2]));
    return a;
}

/* The magnification: a number, "auto", or the default (auto for a mode shape, else 1). */
static double read_scale(lua_State *L, int opt, const char *fn, const bl_scene *s, int is_mode,
                         double umax, int *is_auto)
{
    int t = lua_getfield(L, opt, "scale");
    double v = 1;
    *is_auto = t == LUA_TNIL ? is_mode : 0;
    if (t == LUA_TNUMBER) v = lua_tonumber(L, -1);
    else if (t == LUA_TSTRING && strcmp(lua_tostring(L, -1), "auto") == 0) *is_auto = 1;
    else if (t != LUA_TNIL)
        luaL_error(L, "%s: scale must be a number or \"auto\", got %s", fn, luaL_typename(L, -1));
    lua_pop(L, 1);
    if (!isfinite(v)) luaL_error(L, "%s: scale must be finite", fn);
    if (*is_auto) {
        double b[6], size = 0;
        if (bl_scene_bbox_flexible(s, NULL, 1, b)) bl_lua_fail(L, fn);
        for (int k = 0; k < 3; k++) size = fmax(size, b[k + 3] - b[k]);
        v = umax > 0 ? AUTO_FRACTION * size / umax : 1;
    }
    return v;
}

/* Label and units of the colour bar.  A mode shape's displacement field (mass-normalised,
 * in kg^-1/2) is shown divided by the mode's max |u| unless the user names units or a
 * field_scale; a known field gets its unit, scaled by field_scale ("m" x 1000 -> "mm"). */
static void field_caption(lua_State *L, int opt, const char *fn, int is_mode, double umax,
                          double fs, bl_lr_prep *P)
{
    bl_render_opts *o = &P->o;
    const char *lab = bl_lua_optstring_field(L, opt, fn, "label", NULL);
    const char *units = bl_lua_optstring_field(L, opt, fn, "units", NULL);
    const char *base = P->f.label ? P->f.label : "";
    if (is_mode && P->f.displacement && !units && fs == 1 && umax > 0) {
        for (int i = 0; i < P->f.n; i++) P->f.v[i] /= umax;
        snprintf(P->label, sizeof P->label, "%s / max|u|", lab ? lab : base);
        units = "-";
    } else {
        snprintf(P->label, sizeof P->label, "%s", lab ? lab : base);
    }
    if (units) snprintf(P->units, sizeof P->units, "%s", units);
    else if (P->f.units) scaled_units(P->f.units, fs, P->units, sizeof P->units);
    else if (P->f.v && !P->f.ncat) snprintf(P->units, sizeof P->units, "?");
    o->field_label = P->label;
    o->units = P->units[0] ? P->units : NULL;
}

/* caption = "text" | false; default: the magnification, with the rule when automatic. */
static void read_caption(lua_State *L, int opt, const char *fn, bl_lr_prep *P)
{
    bl_render_opts *o = &P->o;
    int t = lua_getfield(L, opt, "caption");
    if (t == LUA_TSTRING) {
        snprintf(P->caption, sizeof P->caption, "%s", lua_tostring(L, -1));
        o->caption = P->caption;
    } else if (t == LUA_TBOOLEAN && !lua_toboolean(L, -1)) {
        o->show_scale = 0;
    } else if (t != LUA_TNIL && !(t == LUA_TBOOLEAN)) {
        luaL_error(L, "%s: caption must be a string or false, got %s", fn, luaL_typename(L, -1));
    } else if (P->auto_scale && o->disp) {
        snprintf(P->caption, sizeof P->caption, "deformation \xc3\x97%.3g (auto: max |u| = %g %% "
                 "of the model size)", P->scale, 100 * AUTO_FRACTION);
        o->caption = P->caption;
    }
    lua_pop(L, 1);
}

/* The model of the options at opt is still m, alive and of the same size: a frames or deform
 * function (user Lua called while m is held) may have freed or grown it. */
static void model_unchanged(lua_State *L, int opt, const char *fn, const bl_model *m, int nn)
{
    lua_getfield(L, opt, "model");
    const bl_model *now = bl_lua_checkmodel(L, -1); /* raises "attempt to use a freed" */
    if (now != m || now->nnodes != nn)
        luaL_error(L, "%s: the model changed while it was drawn (by a frames or deform function)", fn);
    lua_pop(L, 1);
}

void bl_lr_prepare(lua_State *L, int opt, const char *fn, const bl_model *m,
                   const bl_scene *s, bl_lr_prep *P)
{
    int nn0 = bl_scene_nnodes(s); /* the scene's copy of the model's nodes */
    model_unchanged(L, opt, fn, m, nn0);
    memset(P, 0, sizeof *P);
    bl_render_opts *o = &P->o;
    bl_render_opts_default(o);
    read_size(L, opt, fn, o);
    o->aa = (int)bl_lua_optinteger_field(L, opt, fn, "aa", 2);
    if (o->aa < 1 || o->aa > 4) luaL_error(L, "%s: aa = %d must be 1..4", fn, o->aa);
    lua_getfield(L, opt, "deform");
    int dobj = lua_gettop(L);
    lua_pushvalue(L, dobj);
    lua_Integer mode = bl_lua_optinteger_field(L, opt, fn, "mode", 0);
    P->u = read_deform(L, -1, fn, m->nnodes, mode); /* replaces the copy, pushes the values */
    model_unchanged(L, opt, fn, m, nn0);             /* deform:displacements() is user code */
    double umax = max_disp(P->u, m->nnodes);
    o->scale = P->scale = read_scale(L, opt, fn, s, mode > 0, umax, &P->auto_scale);
    double amp = bl_lua_optnumber_field(L, opt, fn, "amplitude", 1);
    if (!isfinite(amp)) luaL_error(L, "%s: amplitude must be finite", fn);
    if (P->u && amp != 1)
        for (int i = 0; i < 3 * m->nnodes; i++) P->u[i] *= amp;
    o->disp = P->u;
    read_field(L, opt, fn, m, P->u, lua_isnil(L, dobj) ? 0 : dobj, &P->f);
    model_unchanged(L, opt, fn, m, nn0);             /* so is deform:field(name) */
    double fs = bl_lua_optnumber_field(L, opt, fn, "field_scale", 1);
    if (!isfinite(fs) || fs == 0) luaL_error(L, "%s: field_scale must be finite and non-zero", fn);
    if (P->f.v && fs != 1)
        for (int i = 0; i < P->f.n; i++) P->f.v[i] *= fs;
    o->field = P->f.v;
    o->field_n = P->f.n;
    o->field_loc = P->f.loc;
    o->ncat = P->f.ncat;
    o->cat_names = P->f.names;
    field_caption(L, opt, fn, mode > 0, umax, fs, P);
    read_colors(L, opt, fn, P);
    o->edges = bl_lua_optboolean_field(L, opt, fn, "edges", 1);
    o->ghost = bl_lua_optboolean_field(L, opt, fn, "ghost", 0);
    o->lighting = bl_lua_optboolean_field(L, opt, fn, "lighting", 1);
    o->beams = bl_lua_optboolean_field(L, opt, fn, "beams", 1);
    o->springs = bl_lua_optboolean_field(L, opt, fn, "springs", 1);
    o->colorbar = bl_lua_optboolean_field(L, opt, fn, "colorbar", 1);
    o->beam_width = bl_lua_optnumber_field(L, opt, fn, "beam_width", 3);
    o->outlines = bl_lua_optboolean_field(L, opt, fn, "outlines", 0);
    o->triad = bl_lua_optboolean_field(L, opt, fn, "axes", 1);
    o->scalebar = bl_lua_optboolean_field(L, opt, fn, "scale_bar", 1);
    read_caption(L, opt, fn, P);
    read_camera(L, opt, fn, m, s, P->u, o->scale, &o->camera);
    read_annotations(L, opt, fn, s, P);
}

bl_scene *bl_lr_model_scene(lua_State *L, int opt, const char *fn, bl_model **mp)
{
    if (lua_getfield(L, opt, "model") == LUA_TNIL) luaL_error(L, "%s: model = is required", fn);
    bl_lua_checkudata_field(L, -1, fn, "model", "ballast.Model");
    *mp = bl_lua_checkmodel(L, -1);
    lua_pop(L, 1);
    bl_lr_box *b = bl_lr_push_box(L, free_scene);
    bl_scene *s = NULL;
    if (bl_scene_from_model(bl_lua_ctx(L), *mp, &s)) bl_lua_fail(L, fn);
    b->p = s;
    return s;
}

void bl_lr_push_range(lua_State *L, const double r[2])
{
    lua_createtable(L, 2, 0);
    lua_pushnumber(L, r[0]);
    lua_rawseti(L, -2, 1);
    lua_pushnumber(L, r[1]);
    lua_rawseti(L, -2, 2);
}

/* ballast.render{model=, out=, ...} -> {out=, range={lo, hi}, faces=, width=, height=} */
/* Push a pixel rectangle {x0, y0, x1, y1} as 1-based inclusive image coordinates (as
 * Image:pixel takes them), or nothing (returns 0) when it was not drawn. */
static int push_box(lua_State *L, const int b[4])
{
    if (b[0] < 0) return 0;
    lua_createtable(L, 4, 0);
    int v[4] = {b[0] + 1, b[1] + 1, b[2], b[3]};
    for (int k = 0; k < 4; k++) {
        lua_pushinteger(L, v[k]);
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

static void set_box_field(lua_State *L, const char *name, const int b[4])
{
    if (push_box(L, b)) lua_setfield(L, -2, name);
}

/* The result table of ballast.render (see docs/api/render.md). */
static void push_render_info(lua_State *L, const char *out, const bl_scene *s,
                             const bl_image *img, const bl_lr_prep *P, const bl_render_info *in)
{
    lua_createtable(L, 0, 12);
    lua_pushstring(L, out);
    lua_setfield(L, -2, "out");
    bl_lr_push_range(L, in->range);
    lua_setfield(L, -2, "range");
    lua_pushinteger(L, bl_scene_nfaces(s));
    lua_setfield(L, -2, "faces");
    lua_pushinteger(L, img->w);
    lua_setfield(L, -2, "width");
    lua_pushinteger(L, img->h);
    lua_setfield(L, -2, "height");
    if (P->o.disp) {
        lua_pushnumber(L, P->scale);
        lua_setfield(L, -2, "scale");
    }
    lua_pushstring(L, in->caption);
    lua_setfield(L, -2, "caption");
    set_box_field(L, "caption_box", in->caption_box);
    if (in->bar_box[0] >= 0) {
        lua_createtable(L, 0, 2);
        lua_pushstring(L, in->bar_caption);
        lua_setfield(L, -2, "caption");
        set_box_field(L, "box", in->bar_box);
        lua_setfield(L, -2, "colorbar");
    }
    set_box_field(L, "axes_box", in->triad_box);
    if (in->scalebar_m > 0) {
        lua_pushnumber(L, in->scalebar_m);
        lua_setfield(L, -2, "scale_bar");
        set_box_field(L, "scale_bar_box", in->scalebar_box);
    }
    set_box_field(L, "viewport", in->viewport);
    lua_createtable(L, 2, 0);
    for (int c = 0; c < 2; c++) {
        lua_createtable(L, 3, 0);
        for (int k = 0; k < 3; k++) {
            lua_pushnumber(L, in->frame[3 * c + k]);
            lua_rawseti(L, -2, k + 1);
        }
        lua_rawseti(L, -2, c + 1);
    }
    lua_setfield(L, -2, "frame");
}

/* ballast.render{model=, out=, ...} -> info (docs/api/render.md) */
static int l_render(lua_State *L)
{
    const char *fn = "ballast.render";
    bl_lua_checkopts(L, 1, fn, render_keys);
    const char *out = bl_lua_optstring_field(L, 1, fn, "out", NULL);
    if (!out || !*out) luaL_error(L, "%s: out = \"file.png\" is required", fn);
    bl_model *m;
    bl_scene *s = bl_lr_model_scene(L, 1, fn, &m);
    bl_lr_prep P;
    bl_lr_prepare(L, 1, fn, m, s, &P);
    bl_renderer *r = bl_lr_renderer(L, fn);
    bl_lr_box *ib = bl_lr_push_box(L, bl_lr_free_image);
    bl_image *img = NULL;
    bl_render_info info;
    double t0 = bl_time_now();
    if (bl_render_frame_info(r, s, &P.o, &img, NULL, &info)) bl_lua_fail(L, fn);
    ib->p = img;
    double t1 = bl_time_now();
    if (bl_png_write(bl_lua_ctx(L), img, out)) bl_lua_fail(L, fn);
    bl_ctx_stat_set(bl_lua_ctx(L), "render_frame_s", t1 - t0);
    bl_ctx_stat_set(bl_lua_ctx(L), "render_png_s", bl_time_now() - t1);
    push_render_info(L, out, s, img, &P, &info);
    return 1;
}

void bl_lua_open_render(lua_State *L)
{
    static const luaL_Reg fns[] = {{"render", l_render},
                                   {"render_sequence", bl_lr_render_sequence},
                                   {NULL, NULL}};
    luaL_setfuncs(L, fns, 0);
    bl_lua_open_render_plot(L);
}
