/*
 * bl_lua.h -- shared helpers for the Lua bindings (lua/l_*.c).
 *
 * - The core context of a Lua state lives in the registry (one per state, created by
 *   luaopen_ballast); bl_lua_ctx(L) returns it.
 * - bl_lua_checkopts validates a parameter table: unknown keys are errors naming the key,
 *   the function and the accepted keys (with a "did you mean" hint), so a typo such as
 *   `speeed = 30` never silently falls back to a default.
 * - bl_lua_fail raises the context's message as a Lua error at the caller's position.
 * - Field getters (bl_lua_optnumber_field, ...) name the function and the field in errors.
 */
#ifndef BL_LUA_H
#define BL_LUA_H

#include <lauxlib.h>
#include <lua.h>

#include "ctx.h"

#define BL_LUA_CTX_KEY "ballast.ctx"

/* The context of this Lua state (created on first use). */
bl_ctx *bl_lua_ctx(lua_State *L);

/* Raise the context's last error as a Lua error: "fn: message".  Never returns. */
int bl_lua_fail(lua_State *L, const char *fn);
/* A user's string made safe to quote in an error message: control bytes (ESC, NUL, ...) become
 * \ooo escapes, so a message never writes raw terminal codes; at most 200 bytes are kept.
 * Pushed on the stack (the caller raises right after), returned. */
const char *bl_lua_safe(lua_State *L, const char *s);
/* luaL_error with printf formats (lua_pushfstring knows no %g, %.3f, %zu); raises. */
int bl_lua_errorf(lua_State *L, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Objects after __gc (an explicit getmetatable(o).__gc(o), or a dependency freed first):
 * raise "calling 'f' on bad self (attempt to use a freed ballast.X)" (a method),
 * "bad argument #k to 'f' (attempt to use a freed ballast.X)" (an argument), or for a value
 * that is not an argument (idx < 0: a field) "attempt to use a freed ballast.X"; like a
 * closed Lua file.  Never returns. */
int bl_lua_freed(lua_State *L, int idx, const char *tname);
/* For a C __index of class tname: if the key at 2 names a method (mt.__methods), push it and
 * return 1 (also for a freed object, so that o:method() raises the method's own "freed"
 * error instead of "bad argument #1 to 'index'"), else return 0. */
int bl_lua_index_method(lua_State *L, const char *tname);
/* The userdata of class tname at stack index idx, which holds field `field` of fn's parameter
 * table (so a negative idx is fine): raises "fn: field 'model' must be a ballast.Model, got
 * boolean" instead of luaL_checkudata's "bad argument #-1". */
void *bl_lua_checkudata_field(lua_State *L, int idx, const char *fn, const char *field,
                              const char *tname);
/* A count or index: an integer-valued number in [lo, hi] (2^32 + 1 or 1e12 are not silently
 * truncated), else "fn: <what> must be an integer in lo..hi, got 4294967297".  `what` names
 * the value ("field 'count'", "the step count"). */
lua_Integer bl_lua_checkcount(lua_State *L, int idx, const char *fn, const char *what,
                              lua_Integer lo, lua_Integer hi);
/* luaL_checkinteger for a value kept in an int: |v| < INT_MAX (so v - 1 cannot overflow),
 * else "bad argument #arg to 'f' (integer out of range, got 4294967297)" -- never the silent
 * (int) truncation of 2^32 + 1 to 1. */
int bl_lua_checkint(lua_State *L, int arg);
/* Field `field` of the table at idx read with bl_lua_checkcount; def when absent. */
lua_Integer bl_lua_optcount_field(lua_State *L, int idx, const char *fn, const char *field,
                                  lua_Integer def, lua_Integer lo, lua_Integer hi);
/* Time stepping: the count span / h (steps of a run of `span` seconds at step h, or history
 * rows at sampling h) must be finite and at most BL_LUA_MAX_STEPS, else raise
 * "fn: field 't_end': 1e+300 s / 0.001 s = 1e+303 steps (at most 2147483647)" -- an absurd
 * duration or `every = 1e-320` is refused with the count it implies instead of hanging.
 * h <= 0 (not known yet) checks only that span is finite. */
#define BL_LUA_MAX_STEPS 2147483647.0
void bl_lua_check_steps(lua_State *L, const char *fn, const char *what, double span, double h,
                        const char *unit);
/* A finite number field (NaN and infinities refused naming the field); def when absent. */
double bl_lua_optfinite_field(lua_State *L, int idx, const char *fn, const char *field,
                              double def);

/* lua_call of a ballast function on behalf of fn (h:plot calls ballast.plot): an error that
 * does not name fn is raised again as "<where>fn: <message>", so the user sees the function
 * they called and their own line. */
void bl_lua_call_as(lua_State *L, int nargs, int nresults, const char *fn);

/* Check that the table at idx has only keys from `keys` (NULL-terminated).  Raises
 * "fn: unknown parameter 'k' (did you mean 'x'?); accepted: a, b, c" otherwise.  Non-string
 * keys are errors too.  idx must be a table (raises "fn: expected a parameter table"). */
void bl_lua_checkopts(lua_State *L, int idx, const char *fn, const char *const keys[]);

/* Field getters on the parameter table at idx.  Errors name fn and the field and the
 * value found ("ballast.x: field 'dt' must be a number, got string"). */
double bl_lua_optnumber_field(lua_State *L, int idx, const char *fn, const char *field,
                              double def);
double bl_lua_checknumber_field(lua_State *L, int idx, const char *fn, const char *field);
/* An integer field kept in an int: |v| < INT_MAX - 1 (2^32 + 1 is refused naming the field, not
 * truncated to 1); NaN is refused by the number getters too. */
lua_Integer bl_lua_optinteger_field(lua_State *L, int idx, const char *fn, const char *field,
                                    lua_Integer def);
int bl_lua_optboolean_field(lua_State *L, int idx, const char *fn, const char *field, int def);
const char *bl_lua_optstring_field(lua_State *L, int idx, const char *fn, const char *field,
                                   const char *def);
/* String field restricted to one of `choices` (NULL-terminated); returns its index. */
int bl_lua_optenum_field(lua_State *L, int idx, const char *fn, const char *field,
                         const char *const choices[], int def);
/* The value at stack index idx must be one of `choices`; returns its index, else raises
 * "fn: <what> is "x"; expected one of "a", "b"" (what: e.g. "field 'damping'"). */
int bl_lua_checkenum(lua_State *L, int idx, const char *fn, const char *what,
                     const char *const choices[]);

/* Numbers from Lua arrays: one reader for every binding, one message style.  `what` names
 * the value in errors ("field 'at'", "the acceleration", "box[1]"), so that messages read
 *   "fn: field 'at' must be a table of 3 numbers, got string"
 *   "fn: field 'q' must have 246 entries, got 3"
 *   "fn: field 'at'[2] must be a finite number, got string"
 *   "fn: field 'nodes'[4] must be a table of 3 numbers, got number"   (matrix rows)
 * Entries are numbers (or numeric strings, as Lua converts them); NaN and infinities are
 * refused. */
/* Exactly n numbers from the array at stack index idx into out. */
void bl_lua_checkvec(lua_State *L, int idx, const char *fn, const char *what, int n,
                     double *out);
/* Field `field` of the table at idx read with bl_lua_checkvec: 0 if absent (out untouched),
 * else 1. */
int bl_lua_vec_field(lua_State *L, int idx, const char *fn, const char *field, int n,
                     double *out);
/* An array of any length >= min at idx: its numbers in Lua-owned scratch pushed on the
 * stack (freed by the GC, so a later error leaks nothing); *n receives the length. */
double *bl_lua_checkarray(lua_State *L, int idx, const char *fn, const char *what, int min,
                          int *n);
/* A rows x cols table of rows {{a, b, ...}, ...} at idx into out (row-major). */
void bl_lua_checkmatrix(lua_State *L, int idx, const char *fn, const char *what, int rows,
                        int cols, double *out);
/* Push n numbers as a Lua array. */
void bl_lua_pushvec(lua_State *L, const double *v, int n);

/* Register a class metatable: name (e.g. "ballast.Model"), methods, __gc/__tostring in
 * `meta`.  Methods are reachable through __index: the methods table itself, or, when `meta`
 * has its own (C) __index, mt.__methods for that function to consult.  __name is set for
 * error messages. */
void bl_lua_newclass(lua_State *L, const char *name, const luaL_Reg *methods,
                     const luaL_Reg *meta);

/* Sub-module openers, each adds its functions to the `ballast` table at the top. */
void bl_lua_open_util(lua_State *L);
void bl_lua_open_contact(lua_State *L);   /* ballast.contact (l_contact.c) */
void bl_lua_open_render(lua_State *L);    /* ballast.render, render_sequence, plot, read_png (l_render.c) */

/* Cross-binding accessors (implemented by the binding that owns the class):
 * the ballast.Model userdata at idx (raises a type error naming "ballast.Model"). */
struct bl_model;
struct bl_model *bl_lua_checkmodel(lua_State *L, int idx);
void bl_lua_open_model(lua_State *L);     /* ballast.model, Model, Selection, StaticResult (l_model.c) */
void bl_lua_open_io(lua_State *L);        /* ballast.import (with options), write_vtu, write_pvd (l_io.c) */
/* push an empty ballast.Model and return its slot for the core to fill (Lua owns what it
 * holds: a raise after the core made the model leaks nothing) */
struct bl_model **bl_lua_newmodel(lua_State *L);
void bl_lua_model_addmethod(lua_State *L, const char *name, lua_CFunction fn); /* Model:name */
void bl_lua_open_mbs(lua_State *L);       /* ballast.system, ballast.System (l_mbs.c) */
/* the bl_modes of the ballast.Modes at idx (borrowed; raises a type error naming it) */
struct bl_modes;
struct bl_modes *bl_lua_checkmodes(lua_State *L, int idx);
/* the bl_profile of the ballast.Profile at idx (borrowed; l_contact.c) */
struct bl_profile;
struct bl_profile *bl_lua_checkprofile(lua_State *L, int idx);
void bl_lua_open_sim(lua_State *L);       /* ballast.simulation (l_sim.c) */
void bl_lua_open_modal(lua_State *L);     /* Model:modal, ballast.Modes, ballast.load_modes (l_modal.c) */
void bl_lua_open_post(lua_State *L);      /* ballast.third_octave (l_post.c) */
void bl_lua_open_mpi(lua_State *L);       /* ballast.mpi (l_mpi.c) */

/* Entry point of the module (also called by the executable). */
int luaopen_ballast(lua_State *L);

#endif
