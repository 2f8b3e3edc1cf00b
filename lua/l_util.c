/*
 * l_util.c -- binding helpers shared by every l_*.c (see bl_lua.h) and the utility part
 * of the `ballast` table: checkopts, options, stats, memory, progress objects.
 */
#include <limits.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_lua.h"
#include "membudget.h"
#include "progress.h"

static int ctx_gc(lua_State *L)
{
    bl_ctx **pc = luaL_checkudata(L, 1, "ballast.Context");
    bl_ctx_free(pc);
    return 0;
}

bl_ctx *bl_lua_ctx(lua_State *L)
{
    bl_ctx *c = NULL;
    if (lua_getfield(L, LUA_REGISTRYINDEX, BL_LUA_CTX_KEY) == LUA_TUSERDATA)
        c = *(bl_ctx **)lua_touserdata(L, -1);
    lua_pop(L, 1);
    if (c) return c;
    bl_ctx **pc = lua_newuserdatauv(L, sizeof *pc, 0);
    *pc = NULL;
    if (luaL_newmetatable(L, "ballast.Context")) {
        lua_pushcfunction(L, ctx_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    *pc = bl_ctx_new();
    if (!*pc) luaL_error(L, "ballast: out of memory creating the context");
    const char *q = getenv("BALLAST_QUIET");
    if (q && *q && strcmp(q, "0") != 0) (*pc)->quiet = 1;
    lua_setfield(L, LUA_REGISTRYINDEX, BL_LUA_CTX_KEY);
    return *pc;
}

/* copy src into dst[n] with control bytes as \ooo (n >= 8) */
static void safe_copy(char *dst, size_t n, const char *src)
{
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)src; *p && k + 5 < n; p++) {
        if (*p < 32 && *p != '\n' && *p != '\t') k += (size_t)snprintf(dst + k, n - k, "\\%03o", *p);
        else if (*p == 127) k += (size_t)snprintf(dst + k, n - k, "\\177");
        else dst[k++] = (char)*p;
    }
    dst[k] = 0;
}

const char *bl_lua_safe(lua_State *L, const char *s)
{
    char buf[4 * 200 + 8];
    char cut[201];
    snprintf(cut, sizeof cut, "%s", s ? s : "");
    safe_copy(buf, sizeof buf, cut);
    return lua_pushstring(L, buf);
}

int bl_lua_fail(lua_State *L, const char *fn)
{
    bl_ctx *c = bl_lua_ctx(L);
    char msg[4 * BL_MSG_MAX + 64];
    safe_copy(msg, sizeof msg, bl_ctx_message(c)); /* core messages quote file names, names */
    int st = c->status;
    bl_ctx_clear(c);
    if (!msg[0]) snprintf(msg, sizeof msg, "failed (%s)", bl_status_name(st));
    /* Ctrl-C seen by the core: drop the runner's stop hook (main.c), whose call hook would
     * otherwise fire in the error handler and replace "interrupted by user during <what>" */
    if (st == BL_EINTR) lua_sethook(L, NULL, 0, 0);
    return luaL_error(L, "%s: %s", fn, msg);
}

/* Levenshtein distance of two short keys, for the "did you mean" hint. */
static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    int d[64][64];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < c) c = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < c) c = d[i][j - 1] + 1;
            d[i][j] = c;
        }
    return d[la][lb];
}

/* Push the error message for the first bad key of the table at idx, or return 0. */
static int checkopts_msg(lua_State *L, int idx, const char *fn, const char *const keys[])
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx)) {
        lua_pushfstring(L, "%s: expected a parameter table, got %s", fn, luaL_typename(L, idx));
        return 1;
    }
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        lua_pop(L, 1);
        if (lua_type(L, -1) != LUA_TSTRING) {
            lua_pushfstring(L, "%s: parameter keys must be names, got a %s key", fn,
                            luaL_typename(L, -1));
            lua_remove(L, -2);
            return 1;
        }
        const char *k = lua_tostring(L, -1);
        int found = 0;
        for (int i = 0; keys[i] && !found; i++) found = strcmp(keys[i], k) == 0;
        if (found) continue;
        luaL_Buffer b;
        luaL_buffinit(L, &b);
        const char *best = NULL;
        int bestd = strlen(k) <= 3 ? 2 : 3; /* suggest within 1 edit (short keys) or 2 */
        for (int i = 0; keys[i]; i++) {
            int d = edit_distance(k, keys[i]);
            if (d < bestd) bestd = d, best = keys[i];
            if (i) luaL_addstring(&b, ", ");
            luaL_addstring(&b, keys[i]);
        }
        luaL_pushresult(&b);
        if (best)
            lua_pushfstring(L, "%s: unknown parameter '%s' (did you mean '%s'?); accepted: %s", fn,
                            k, best, lua_tostring(L, -1));
        else
            lua_pushfstring(L, "%s: unknown parameter '%s'; accepted: %s", fn, k,
                            lua_tostring(L, -1));
        lua_replace(L, -3); /* drop key and list, keep message */
        lua_pop(L, 1);
        return 1;
    }
    return 0;
}

void bl_lua_checkopts(lua_State *L, int idx, const char *fn, const char *const keys[])
{
    if (checkopts_msg(L, idx, fn, keys)) {
        luaL_where(L, 1);
        lua_insert(L, -2);
        lua_concat(L, 2);
        lua_error(L);
    }
}

int bl_lua_freed(lua_State *L, int idx, const char *tname)
{
    if (idx > 0) return luaL_argerror(L, idx, lua_pushfstring(L, "attempt to use a freed %s", tname));
    return luaL_error(L, "attempt to use a freed %s", tname);
}

void bl_lua_call_as(lua_State *L, int nargs, int nresults, const char *fn)
{
    if (lua_pcall(L, nargs, nresults, 0) == LUA_OK) return;
    const char *msg = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
    if (!msg || strstr(msg, fn)) lua_error(L);
    luaL_where(L, 1);
    lua_pushfstring(L, "%s: %s", fn, msg);
    lua_concat(L, 2);
    lua_error(L);
}

int bl_lua_index_method(lua_State *L, const char *tname)
{
    if (lua_type(L, 2) != LUA_TSTRING) return 0;
    int top = lua_gettop(L);
    luaL_getmetatable(L, tname);
    if (lua_getfield(L, -1, "__methods") == LUA_TTABLE &&
        lua_getfield(L, -1, lua_tostring(L, 2)) != LUA_TNIL) {
        lua_replace(L, top + 1);
        lua_settop(L, top + 1);
        return 1;
    }
    lua_settop(L, top);
    return 0;
}

void *bl_lua_checkudata_field(lua_State *L, int idx, const char *fn, const char *field,
                              const char *tname)
{
    void *p = luaL_testudata(L, idx, tname);
    if (!p) {
        const char *got = luaL_typename(L, idx);
        if (luaL_getmetafield(L, idx, "__name") == LUA_TSTRING) got = lua_tostring(L, -1);
        luaL_error(L, "%s: field '%s' must be a %s, got %s", fn, field, tname, got);
    }
    return p;
}

/* "%.17g" of a number for messages (lua_pushfstring has no %g) */
static const char *num_str(char *buf, size_t n, lua_State *L, int idx)
{
    if (lua_isinteger(L, idx)) snprintf(buf, n, "%lld", (long long)lua_tointeger(L, idx));
    else if (isnan(lua_tonumber(L, idx))) snprintf(buf, n, "NaN");
    else snprintf(buf, n, "%.17g", (double)lua_tonumber(L, idx));
    return buf;
}

lua_Integer bl_lua_checkcount(lua_State *L, int idx, const char *fn, const char *what,
                              lua_Integer lo, lua_Integer hi)
{
    lua_Integer v = 0;
    if (lua_type(L, idx) != LUA_TNUMBER)
        return luaL_error(L, "%s: %s must be an integer, got %s", fn, what, luaL_typename(L, idx));
    int in_range = 1;
    if (lua_isinteger(L, idx)) v = lua_tointeger(L, idx);
    else {
        lua_Number x = lua_tonumber(L, idx);
        char b[48];
        if (x != floor(x)) /* 0.5, NaN */
            return bl_lua_errorf(L, "%s: %s must be an integer, got %s", fn, what,
                                 num_str(b, sizeof b, L, idx));
        in_range = lua_numbertointeger(x, &v); /* 1e300, inf: whole but beyond any count */
    }
    if (!in_range || v < lo || v > hi) {
        char b[48];
        return bl_lua_errorf(L, "%s: %s must be an integer in %lld..%lld, got %s", fn, what,
                             (long long)lo, (long long)hi, num_str(b, sizeof b, L, idx));
    }
    return v;
}

int bl_lua_checkint(lua_State *L, int arg)
{
    lua_Integer v = luaL_checkinteger(L, arg);
    if (v <= -INT_MAX || v >= INT_MAX)
        luaL_argerror(L, arg, lua_pushfstring(L, "integer out of range, got %I", (LUAI_UACINT)v));
    return (int)v;
}

lua_Integer bl_lua_optcount_field(lua_State *L, int idx, const char *fn, const char *field,
                                  lua_Integer def, lua_Integer lo, lua_Integer hi)
{
    if (lua_getfield(L, idx, field) == LUA_TNIL) {
        lua_pop(L, 1);
        return def;
    }
    char what[96];
    snprintf(what, sizeof what, "field '%s'", field);
    lua_Integer v = bl_lua_checkcount(L, -1, fn, what, lo, hi);
    lua_pop(L, 1);
    return v;
}

double bl_lua_optfinite_field(lua_State *L, int idx, const char *fn, const char *field,
                              double def)
{
    double v = bl_lua_optnumber_field(L, idx, fn, field, def);
    if (!isfinite(v)) bl_lua_errorf(L, "%s: field '%s' must be a finite number, got %g", fn, field, v);
    return v;
}

void bl_lua_check_steps(lua_State *L, const char *fn, const char *what, double span, double h,
                        const char *unit)
{
    if (!isfinite(span)) bl_lua_errorf(L, "%s: %s: a run of %g s is not a finite duration", fn, what, span);
    if (!(h > 0) || !isfinite(h) || span <= 0) return;
    double n = span / h;
    if (!(n <= BL_LUA_MAX_STEPS))
        bl_lua_errorf(L, "%s: %s: %g s / %g s = %.3g %s (at most %.0f)", fn, what, span, h, n,
                      unit, BL_LUA_MAX_STEPS);
}

static int field_type(lua_State *L, int idx, const char *field)
{
    return lua_getfield(L, idx, field);
}

static void bad_field(lua_State *L, const char *fn, const char *field, const char *want)
{
    luaL_error(L, "%s: field '%s' must be %s, got %s", fn, field, want, luaL_typename(L, -1));
}

/* a NaN given for a number: no parameter means "not a number" */
static void nan_field(lua_State *L, const char *fn, const char *field)
{
    luaL_error(L, "%s: field '%s' is NaN; a number is needed", fn, field);
}

double bl_lua_optnumber_field(lua_State *L, int idx, const char *fn, const char *field,
                              double def)
{
    int t = field_type(L, idx, field);
    double v = def;
    if (t == LUA_TNUMBER) v = lua_tonumber(L, -1);
    else if (t != LUA_TNIL) bad_field(L, fn, field, "a number");
    if (t == LUA_TNUMBER && isnan(v)) nan_field(L, fn, field); /* never meant */
    lua_pop(L, 1);
    return v;
}

double bl_lua_checknumber_field(lua_State *L, int idx, const char *fn, const char *field)
{
    int t = field_type(L, idx, field);
    if (t == LUA_TNIL) luaL_error(L, "%s: missing required field '%s'", fn, field);
    if (t != LUA_TNUMBER) bad_field(L, fn, field, "a number");
    double v = lua_tonumber(L, -1);
    if (isnan(v)) nan_field(L, fn, field);
    lua_pop(L, 1);
    return v;
}

lua_Integer bl_lua_optinteger_field(lua_State *L, int idx, const char *fn, const char *field,
                                    lua_Integer def)
{
    /* every caller keeps the value in an int (and many turn a 1-based index into a 0-based
     * one): out of that range is an error, not a wrap or an overflow of i - 1 */
    return bl_lua_optcount_field(L, idx, fn, field, def, -(INT_MAX - 1), INT_MAX - 1);
}

int bl_lua_optboolean_field(lua_State *L, int idx, const char *fn, const char *field, int def)
{
    int t = field_type(L, idx, field);
    int v = def;
    if (t == LUA_TBOOLEAN) v = lua_toboolean(L, -1);
    else if (t != LUA_TNIL) bad_field(L, fn, field, "a boolean");
    lua_pop(L, 1);
    return v;
}

const char *bl_lua_optstring_field(lua_State *L, int idx, const char *fn, const char *field,
                                   const char *def)
{
    int t = field_type(L, idx, field);
    const char *v = def;
    if (t == LUA_TSTRING) v = lua_tostring(L, -1);
    else if (t != LUA_TNIL) bad_field(L, fn, field, "a string");
    /* C sees a string up to its first NUL: "out.png\0x" would silently name another file */
    if (t == LUA_TSTRING && strlen(v) != lua_rawlen(L, -1))
        luaL_error(L, "%s: field '%s' contains a NUL byte", fn, field);
    lua_pop(L, 1); /* the string stays alive: it is referenced by the table */
    return v;
}

int bl_lua_optenum_field(lua_State *L, int idx, const char *fn, const char *field,
                         const char *const choices[], int def)
{
    if (!bl_lua_optstring_field(L, idx, fn, field, NULL)) return def;
    char what[96];
    snprintf(what, sizeof what, "field '%s'", field);
    lua_getfield(L, idx, field);
    int k = bl_lua_checkenum(L, -1, fn, what, choices);
    lua_pop(L, 1);
    return k;
}

int bl_lua_checkenum(lua_State *L, int idx, const char *fn, const char *what,
                     const char *const choices[])
{
    const char *s = lua_type(L, idx) == LUA_TSTRING ? lua_tostring(L, idx) : NULL;
    if (!s)
        return luaL_error(L, "%s: %s must be a string, got %s", fn, what, luaL_typename(L, idx));
    for (int i = 0; choices[i]; i++)
        if (strcmp(choices[i], s) == 0) return i;
    s = bl_lua_safe(L, s);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int i = 0; choices[i]; i++) {
        if (i) luaL_addstring(&b, ", ");
        luaL_addchar(&b, '"');
        luaL_addstring(&b, choices[i]);
        luaL_addchar(&b, '"');
    }
    luaL_pushresult(&b);
    return luaL_error(L, "%s: %s is \"%s\"; expected one of %s", fn, what, s,
                      lua_tostring(L, -1));
}

/* ---- numbers from Lua arrays ---------------------------------------------------------- */

static void check_numbers(lua_State *L, int idx, const char *fn, const char *what, int n,
                          double *out)
{
    for (int i = 0; i < n; i++) {
        lua_geti(L, idx, i + 1);
        int ok;
        double v = lua_tonumberx(L, -1, &ok);
        if (!ok || !isfinite(v))
            luaL_error(L, "%s: %s[%d] must be a finite number, got %s", fn, what, i + 1,
                       ok ? lua_tostring(L, -1) : luaL_typename(L, -1));
        out[i] = v;
        lua_pop(L, 1);
    }
}

void bl_lua_checkvec(lua_State *L, int idx, const char *fn, const char *what, int n,
                     double *out)
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx))
        luaL_error(L, "%s: %s must be a table of %d numbers, got %s", fn, what, n,
                   luaL_typename(L, idx));
    lua_Integer len = luaL_len(L, idx);
    if (len != n) luaL_error(L, "%s: %s must have %d entries, got %d", fn, what, n, (int)len);
    check_numbers(L, idx, fn, what, n, out);
}

int bl_lua_vec_field(lua_State *L, int idx, const char *fn, const char *field, int n,
                     double *out)
{
    if (lua_getfield(L, idx, field) == LUA_TNIL) {
        lua_pop(L, 1);
        return 0;
    }
    char what[96];
    snprintf(what, sizeof what, "field '%s'", field);
    bl_lua_checkvec(L, -1, fn, what, n, out);
    lua_pop(L, 1);
    return 1;
}

double *bl_lua_checkarray(lua_State *L, int idx, const char *fn, const char *what, int min,
                          int *n)
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx))
        luaL_error(L, "%s: %s must be a table of numbers, got %s", fn, what,
                   luaL_typename(L, idx));
    lua_Integer len = luaL_len(L, idx);
    if (len < min)
        luaL_error(L, "%s: %s must have at least %d entries, got %d", fn, what, min, (int)len);
    if (len > INT_MAX / (lua_Integer)sizeof(double))
        luaL_error(L, "%s: %s has too many entries (%d)", fn, what, (int)len);
    double *v = lua_newuserdatauv(L, ((size_t)len + 1) * sizeof(double), 0);
    check_numbers(L, idx, fn, what, (int)len, v);
    *n = (int)len;
    return v;
}

void bl_lua_checkmatrix(lua_State *L, int idx, const char *fn, const char *what, int rows,
                        int cols, double *out)
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx))
        luaL_error(L, "%s: %s must be a table of %d rows of %d numbers, got %s", fn, what, rows,
                   cols, luaL_typename(L, idx));
    lua_Integer len = luaL_len(L, idx);
    if (len != rows)
        luaL_error(L, "%s: %s must have %d rows, got %d", fn, what, rows, (int)len);
    char row[128];
    for (int r = 0; r < rows; r++) {
        lua_geti(L, idx, r + 1);
        snprintf(row, sizeof row, "%s[%d]", what, r + 1);
        bl_lua_checkvec(L, -1, fn, row, cols, out + (size_t)r * (size_t)cols);
        lua_pop(L, 1);
    }
}

void bl_lua_pushvec(lua_State *L, const double *v, int n)
{
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, v[i]);
        lua_rawseti(L, -2, i + 1);
    }
}

void bl_lua_newclass(lua_State *L, const char *name, const luaL_Reg *methods,
                     const luaL_Reg *meta)
{
    if (!luaL_newmetatable(L, name)) {
        lua_pop(L, 1);
        return;
    }
    if (meta) luaL_setfuncs(L, meta, 0);
    if (methods) {
        /* no __index in meta: the methods table is __index; a C __index in meta finds them
         * in mt.__methods (fields first, then methods; the REPL completes from it too) */
        int has_index = lua_getfield(L, -1, "__index") != LUA_TNIL;
        lua_pop(L, 1);
        lua_newtable(L);
        luaL_setfuncs(L, methods, 0);
        lua_setfield(L, -2, has_index ? "__methods" : "__index");
    }
    lua_pop(L, 1);
}

/* ---- Lua-visible utilities ------------------------------------------------------------ */

/* ballast.checkopts(tbl, {"a","b"}, "fn" [, level]) -- the same checker for pure-Lua APIs.
 * The error position is `level` (default 2: the line that called the Lua API function
 * which called checkopts), so users see their own scenario line. */
static int l_checkopts(lua_State *L)
{
    luaL_checktype(L, 2, LUA_TTABLE);
    const char *fn = luaL_optstring(L, 3, "ballast");
    int level = (int)luaL_optinteger(L, 4, 2);
    lua_Integer n = luaL_len(L, 2);
    if (n > 256) return luaL_error(L, "ballast.checkopts: too many accepted keys");
    const char *keys[257];
    for (lua_Integer i = 1; i <= n; i++) {
        if (lua_geti(L, 2, i) != LUA_TSTRING)
            return luaL_error(L, "ballast.checkopts: accepted[%d] must be a key name (a string), got %s",
                              (int)i, luaL_typename(L, -1));
        keys[i - 1] = lua_tostring(L, -1);
        lua_pop(L, 1); /* the string is kept alive by the keys table */
    }
    keys[n] = NULL;
    if (checkopts_msg(L, 1, fn, keys)) {
        luaL_where(L, level);
        lua_insert(L, -2);
        lua_concat(L, 2);
        return lua_error(L);
    }
    lua_settop(L, 1);
    return 1;
}

int bl_lua_errorf(lua_State *L, const char *fmt, ...)
{
    char buf[1024], safe[4 * 1024 + 8];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    safe_copy(safe, sizeof safe, buf);
    return luaL_error(L, "%s", safe);
}

static int l_options(lua_State *L)
{
    bl_ctx *c = bl_lua_ctx(L);
    if (!lua_isnoneornil(L, 1)) {
        static const char *const keys[] = {"quiet", "progress", "verbose", "memory", NULL};
        bl_lua_checkopts(L, 1, "ballast.options", keys);
        /* memory: the budget of in-memory results (membudget.h): bytes, "2G", or false */
        int tm = lua_getfield(L, 1, "memory");
        if (tm == LUA_TBOOLEAN && !lua_toboolean(L, -1)) bl_mem_budget_set(0);
        else if (tm == LUA_TNUMBER || tm == LUA_TSTRING) {
            double b = tm == LUA_TNUMBER ? lua_tonumber(L, -1) : bl_mem_parse(lua_tostring(L, -1));
            if (!(b > 0) || !isfinite(b))
                return luaL_error(L, "ballast.options: memory = %s: give bytes > 0, a size like "
                                  "\"2G\" or \"512M\", or false", bl_lua_safe(L, lua_tostring(L, -1)));
            bl_mem_budget_set(b);
        } else if (tm != LUA_TNIL)
            return luaL_error(L, "ballast.options: memory must be a number, a string or false");
        lua_pop(L, 1);
        c->quiet = bl_lua_optboolean_field(L, 1, "ballast.options", "quiet", c->quiet);
        static const char *const modes[] = {"auto", "line", "bar", NULL};
        int m = bl_lua_optenum_field(L, 1, "ballast.options", "progress", modes,
                                     c->progress_tty < 0 ? 0 : c->progress_tty + 1);
        c->progress_tty = m - 1;
        c->verbose = bl_lua_optboolean_field(L, 1, "ballast.options", "verbose", c->verbose);
    }
    lua_createtable(L, 0, 3);
    lua_pushboolean(L, c->quiet);
    lua_setfield(L, -2, "quiet");
    lua_pushstring(L, c->progress_tty < 0 ? "auto" : c->progress_tty ? "bar" : "line");
    lua_setfield(L, -2, "progress");
    lua_pushboolean(L, c->verbose);
    lua_setfield(L, -2, "verbose");
    lua_pushnumber(L, bl_mem_budget(NULL));
    lua_setfield(L, -2, "memory");
    return 1;
}

static int l_stats(lua_State *L)
{
    bl_ctx *c = bl_lua_ctx(L);
    lua_createtable(L, 0, c->nstats);
    for (int i = 0; i < c->nstats; i++) {
        lua_pushnumber(L, c->stat_value[i]);
        lua_setfield(L, -2, c->stat_name[i]);
    }
    return 1;
}

static int l_memory(lua_State *L)
{
    bl_ctx *c = bl_lua_ctx(L);
    lua_createtable(L, 0, 3);
    lua_pushinteger(L, (lua_Integer)c->alloc_current);
    lua_setfield(L, -2, "current");
    lua_pushinteger(L, (lua_Integer)c->alloc_peak);
    lua_setfield(L, -2, "peak");
    lua_pushinteger(L, (lua_Integer)c->alloc_count);
    lua_setfield(L, -2, "count");
    return 1;
}

/* ---- ballast.progress{label=, total=, unit=}: a progress bar for Lua loops ------------- */

#define PROGRESS_MT "ballast.Progress"

static bl_progress *check_progress(lua_State *L)
{
    return luaL_checkudata(L, 1, PROGRESS_MT);
}

static int l_progress_new(lua_State *L)
{
    static const char *const keys[] = {"label", "total", "unit", NULL};
    bl_lua_checkopts(L, 1, "ballast.progress", keys);
    const char *label = bl_lua_optstring_field(L, 1, "ballast.progress", "label", "working");
    double total = bl_lua_optnumber_field(L, 1, "ballast.progress", "total", 0);
    const char *unit = bl_lua_optstring_field(L, 1, "ballast.progress", "unit", "it");
    bl_progress *p = lua_newuserdatauv(L, sizeof *p, 0);
    bl_progress_begin(p, bl_lua_ctx(L), NULL, label, total, unit);
    luaL_setmetatable(L, PROGRESS_MT);
    return 1;
}

static int l_progress_update(lua_State *L)
{
    bl_progress *p = check_progress(L);
    if (bl_progress_update(p, luaL_checknumber(L, 2)) != BL_OK) {
        bl_progress_end(p);
        return bl_lua_fail(L, "ballast.progress");
    }
    return 0;
}

static int l_progress_done(lua_State *L)
{
    bl_progress_end(check_progress(L));
    return 0;
}

static int l_progress_tostring(lua_State *L)
{
    bl_progress *p = check_progress(L);
    lua_pushfstring(L, "Progress: %s %f/%f %s", p->label, p->done, p->total, p->unit);
    return 1;
}

/* ballast.clock() -> wall-clock seconds from a monotonic clock (for timings and benchmarks;
 * os.clock is CPU time of the process, os.time whole seconds) */
static int l_clock(lua_State *L)
{
    lua_pushnumber(L, bl_time_now());
    return 1;
}

void bl_lua_open_util(lua_State *L)
{
    static const luaL_Reg pmethods[] = {
        {"update", l_progress_update}, {"done", l_progress_done}, {NULL, NULL}};
    static const luaL_Reg pmeta[] = {
        {"__tostring", l_progress_tostring}, {"__gc", l_progress_done}, {NULL, NULL}};
    bl_lua_newclass(L, PROGRESS_MT, pmethods, pmeta);
    static const luaL_Reg fns[] = {{"checkopts", l_checkopts}, {"options", l_options},
                                   {"stats", l_stats},         {"memory", l_memory},
                                   {"progress", l_progress_new}, {"clock", l_clock},
                                   {NULL, NULL}};
    luaL_setfuncs(L, fns, 0);
}
