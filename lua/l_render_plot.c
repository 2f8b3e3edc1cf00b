/*
 * l_render_plot.c -- Lua binding of the line plots and PNG reading: ballast.plot,
 * ballast.read_png (docs/api/render.md).  Series are copied into Lua-owned buffers, the
 * image lives in a garbage-collected box (l_render.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "l_render.h"
#include "plot.h"

/* ---- plots ------------------------------------------------------------------------- */

static unsigned read_color(lua_State *L, int idx, const char *fn, const char *what)
{
    if (lua_type(L, idx) == LUA_TSTRING) {
        const char *c = lua_tostring(L, idx);
        unsigned v;
        char end;
        if (c[0] == '#' && strlen(c) == 7 && sscanf(c + 1, "%6x%c", &v, &end) == 1) return v;
        luaL_error(L, "%s: %s = '%s' must be \"#rrggbb\" or {r, g, b} in 0..1", fn, what, c);
    }
    double rgb[3];
    bl_lr_read_vec(L, idx, fn, what, 3, rgb);
    unsigned v = 0;
    for (int k = 0; k < 3; k++) {
        if (!(rgb[k] >= 0 && rgb[k] <= 1)) luaL_error(L, "%s: %s components must be in 0..1", fn, what);
        v = (v << 8) | (unsigned)lround(rgb[k] * 255);
    }
    return v;
}

/* series[i] -> s (x, y copied into pushed userdata). */
static void read_series(lua_State *L, int idx, int i, const char *fn, bl_series *s)
{
    static const char *const keys[] = {"x", "y", "label", "color", "width", "dashed", "markers",
                                       NULL};
    char what[64];
    snprintf(what, sizeof what, "%s series %d", fn, i);
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx)) luaL_error(L, "%s: series[%d] must be a table {x=, y=, label=}", fn, i);
    bl_lua_checkopts(L, idx, what, keys);
    memset(s, 0, sizeof *s);
    lua_getfield(L, idx, "x");
    lua_getfield(L, idx, "y");
    if (!lua_istable(L, -2) || !lua_istable(L, -1))
        luaL_error(L, "%s: series %d needs x = {...} and y = {...} arrays", fn, i);
    lua_Integer nx = luaL_len(L, -2), ny = luaL_len(L, -1);
    if (nx != ny || nx < 1)
        luaL_error(L, "%s: series %d: x has %d values and y has %d (need equal, >= 1)", fn, i,
                   (int)nx, (int)ny);
    double *x = bl_lr_doubles(L, (size_t)nx), *y = bl_lr_doubles(L, (size_t)nx);
    snprintf(what, sizeof what, "series[%d].x", i);
    bl_lr_read_array(L, -4, fn, what, x, nx);
    snprintf(what, sizeof what, "series[%d].y", i);
    bl_lr_read_array(L, -3, fn, what, y, nx);
    lua_remove(L, -3);
    lua_remove(L, -3); /* keep the two buffers */
    s->n = (int)nx;
    s->x = x;
    s->y = y;
    s->label = bl_lua_optstring_field(L, idx, fn, "label", NULL);
    if (lua_getfield(L, idx, "color") != LUA_TNIL) {
        snprintf(what, sizeof what, "series[%d].color", i);
        s->color = read_color(L, -1, fn, what);
        s->has_color = 1;
    }
    lua_pop(L, 1);
    s->width = bl_lua_optnumber_field(L, idx, fn, "width", 2);
    s->dashed = bl_lua_optboolean_field(L, idx, fn, "dashed", 0);
    s->markers = bl_lua_optboolean_field(L, idx, fn, "markers", 0);
}

static void read_insets(lua_State *L, const char *fn, bl_plot_opts *o)
{
    static const char *const keys[] = {"x", "y", "pos", NULL};
    if (lua_getfield(L, 1, "insets") == LUA_TNIL) {
        lua_pop(L, 1);
        return;
    }
    if (!lua_istable(L, -1)) luaL_error(L, "%s: insets must be a list of {x=, y=, pos=}", fn);
    lua_Integer n = luaL_len(L, -1);
    if (n > BL_PLOT_MAX_INSETS) luaL_error(L, "%s: at most %d insets", fn, BL_PLOT_MAX_INSETS);
    for (lua_Integer i = 1; i <= n; i++) {
        bl_inset *in = &o->inset[i - 1];
        lua_geti(L, -1, i);
        if (!lua_istable(L, -1)) luaL_error(L, "%s: insets[%d] must be a table", fn, (int)i);
        bl_lua_checkopts(L, -1, "ballast.plot inset", keys);
        lua_getfield(L, -1, "x");
        bl_lr_read_vec(L, -1, fn, "inset x", 2, in->xrange);
        lua_pop(L, 1);
        if (lua_getfield(L, -1, "y") != LUA_TNIL) {
            bl_lr_read_vec(L, -1, fn, "inset y", 2, in->yrange);
            in->has_yrange = 1;
        }
        lua_pop(L, 1);
        double def[4] = {0.55, 0.08, 0.4, 0.4};
        if (lua_getfield(L, -1, "pos") != LUA_TNIL) bl_lr_read_vec(L, -1, fn, "inset pos", 4, def);
        lua_pop(L, 1);
        memcpy(in->pos, def, sizeof def);
        lua_pop(L, 1);
    }
    o->ninsets = (int)n;
    lua_pop(L, 1);
}

static void read_plot_opts(lua_State *L, const char *fn, bl_plot_opts *o)
{
    static const char *const legends[] = {"none", "upper right", "upper left", "lower right",
                                          "lower left", NULL};
    bl_plot_opts_default(o);
    o->title = bl_lua_optstring_field(L, 1, fn, "title", NULL);
    o->xlabel = bl_lua_optstring_field(L, 1, fn, "xlabel", NULL);
    o->ylabel = bl_lua_optstring_field(L, 1, fn, "ylabel", NULL);
    if (lua_getfield(L, 1, "size") != LUA_TNIL) {
        double wh[2];
        bl_lr_read_vec(L, -1, fn, "size", 2, wh);
        if (!(wh[0] >= 64 && wh[1] >= 64 && wh[0] <= 8192 && wh[1] <= 8192))
            bl_lr_errorf(L, "%s: size {%g, %g}: width and height must be in 64..8192 pixels", fn,
                       wh[0], wh[1]);
        o->width = (int)wh[0];
        o->height = (int)wh[1];
    }
    lua_pop(L, 1);
    const char *rn[2] = {"xrange", "yrange"};
    for (int k = 0; k < 2; k++) {
        if (lua_getfield(L, 1, rn[k]) != LUA_TNIL) {
            double *r = k ? o->yrange : o->xrange;
            bl_lr_read_vec(L, -1, fn, rn[k], 2, r);
            if (!(r[1] > r[0])) bl_lr_errorf(L, "%s: %s {%g, %g} must have min < max", fn, rn[k], r[0], r[1]);
            if (k) o->has_yrange = 1;
            else o->has_xrange = 1;
        }
        lua_pop(L, 1);
    }
    o->grid = bl_lua_optboolean_field(L, 1, fn, "grid", 1);
    o->legend = bl_lua_optenum_field(L, 1, fn, "legend", legends, 1);
    read_insets(L, fn, o);
}

static void push_axes(lua_State *L, const bl_plot_axes *a)
{
    lua_createtable(L, 0, 8);
    const char *names[8] = {"x0", "x1", "y0", "y1", "left", "top", "right", "bottom"};
    double v[8] = {a->x0, a->x1, a->y0, a->y1, a->left, a->top, a->right, a->bottom};
    for (int i = 0; i < 8; i++) {
        lua_pushnumber(L, v[i]);
        lua_setfield(L, -2, names[i]);
    }
}

/* ballast.plot{series=, xlabel=, ylabel=, out=, csv=, ...} -> {out=, csv=, axes=} */
static int l_plot(lua_State *L)
{
    const char *fn = "ballast.plot";
    static const char *const keys[] = {"series", "title", "xlabel", "ylabel", "out", "csv",
                                       "size", "xrange", "yrange", "grid", "legend", "insets",
                                       NULL};
    bl_lua_checkopts(L, 1, fn, keys);
    const char *out = bl_lua_optstring_field(L, 1, fn, "out", NULL);
    if (out && !*out) return luaL_error(L, "%s: field 'out' is an empty file name", fn);
    const char *csv = bl_lua_optstring_field(L, 1, fn, "csv", NULL);
    if (!out && !csv) luaL_error(L, "%s: out = \"plot.png\" (and/or csv = \"data.csv\") is required", fn);
    if (lua_getfield(L, 1, "series") != LUA_TTABLE)
        luaL_error(L, "%s: series = {{x=, y=, label=}, ...} is required", fn);
    int sidx = lua_gettop(L);
    lua_Integer ns = luaL_len(L, sidx);
    if (ns < 1) luaL_error(L, "%s: series is empty", fn);
    bl_series *s = lua_newuserdatauv(L, (size_t)ns * sizeof *s, 0);
    for (lua_Integer i = 1; i <= ns; i++) {
        lua_geti(L, sidx, i);
        read_series(L, -1, (int)i, fn, &s[i - 1]);
        lua_remove(L, -3); /* the series table; its strings stay referenced by `series` */
    }
    bl_plot_opts o;
    read_plot_opts(L, fn, &o);
    bl_ctx *ctx = bl_lua_ctx(L);
    lua_createtable(L, 0, 3);
    if (out) {
        bl_lr_box *ib = bl_lr_push_box(L, bl_lr_free_image);
        bl_image *img = NULL;
        bl_plot_axes ax;
        if (bl_plot_render(ctx, &o, s, (int)ns, &img, &ax)) bl_lua_fail(L, fn);
        ib->p = img;
        if (bl_png_write(ctx, img, out)) bl_lua_fail(L, fn);
        lua_pop(L, 1);
        lua_pushstring(L, out);
        lua_setfield(L, -2, "out");
        push_axes(L, &ax);
        lua_setfield(L, -2, "axes");
    }
    if (csv) {
        if (bl_plot_csv(ctx, s, (int)ns, o.xlabel, o.ylabel, csv)) bl_lua_fail(L, fn);
        lua_pushstring(L, csv);
        lua_setfield(L, -2, "csv");
    }
    return 1;
}

/* ---- images ------------------------------------------------------------------------ */

static int img_pixel(lua_State *L)
{
    bl_lr_box *b = luaL_checkudata(L, 1, "ballast.Image");
    bl_image *img = b->p;
    if (!img) return bl_lua_freed(L, 1, "ballast.Image");
    lua_Integer x = luaL_checkinteger(L, 2), y = luaL_checkinteger(L, 3);
    if ( x < 1 || y < 1 || x > img->w || y > img->h)
        return luaL_error(L, "Image:pixel: (%d, %d) is outside 1..%d x 1..%d", (int)x, (int)y,
                          img ? img->w : 0, img ? img->h : 0);
    unsigned c = bl_image_get(img, (int)x - 1, (int)y - 1);
    lua_pushinteger(L, (c >> 16) & 255);
    lua_pushinteger(L, (c >> 8) & 255);
    lua_pushinteger(L, c & 255);
    return 3;
}

static int img_index(lua_State *L)
{
    bl_lr_box *b = luaL_checkudata(L, 1, "ballast.Image");
    const char *k = luaL_checkstring(L, 2);
    bl_image *img = b->p;
    if (strcmp(k, "width") == 0) lua_pushinteger(L, img ? img->w : 0);
    else if (strcmp(k, "height") == 0) lua_pushinteger(L, img ? img->h : 0);
    else if (strcmp(k, "pixel") == 0) lua_pushcfunction(L, img_pixel);
    else lua_pushnil(L);
    return 1;
}

static int img_tostring(lua_State *L)
{
    bl_lr_box *b = luaL_checkudata(L, 1, "ballast.Image");
    bl_image *img = b->p;
    lua_pushfstring(L, "Image: %d x %d pixels", img ? img->w : 0, img ? img->h : 0);
    return 1;
}

/* ballast.read_png(path) -> Image (img.width, img.height, img:pixel(x, y) -> r, g, b) */
static int l_read_png(lua_State *L)
{
    const char *path = luaL_checkstring(L, 1);
    bl_lr_box *b = lua_newuserdatauv(L, sizeof *b, 0);
    b->p = NULL;
    b->fn = bl_lr_free_image;
    if (luaL_newmetatable(L, "ballast.Image")) {
        lua_pushcfunction(L, bl_lr_box_gc);
        lua_setfield(L, -2, "__gc");
        lua_pushcfunction(L, img_index);
        lua_setfield(L, -2, "__index");
        lua_pushcfunction(L, img_tostring);
        lua_setfield(L, -2, "__tostring");
    }
    lua_setmetatable(L, -2);
    bl_image *img = NULL;
    if (bl_png_read(bl_lua_ctx(L), path, &img)) return bl_lua_fail(L, "ballast.read_png");
    b->p = img;
    return 1;
}

void bl_lua_open_render_plot(lua_State *L)
{
    static const luaL_Reg fns[] = {{"plot", l_plot}, {"read_png", l_read_png}, {NULL, NULL}};
    luaL_setfuncs(L, fns, 0);
}
