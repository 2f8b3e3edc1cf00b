/*
 * l_model.h -- private seam between the parts of the Model binding: l_model.c (model,
 * builders, loads, inspection, registration), l_model_select.c (ballast.Selection,
 * Model:select, Model:set) and l_model_result.c (solve_static, StaticResult, stresses,
 * export).  Not for other bindings (use bl_lua.h).
 */
#ifndef BL_L_MODEL_H
#define BL_L_MODEL_H

#include <lua.h>

struct bl_model;

/* l_model.c: parameter helpers shared by the Model methods. */
/* (3-vectors: bl_lua_checkvec / bl_lua_vec_field of bl_lua.h) */
/* Index of a named catalogue entry given in field f (string); def when absent. */
int bl_lua_model_named_field(lua_State *L, int idx, const char *fn, const char *f,
                             struct bl_model *m,
                             int (*find)(const struct bl_model *, const char *), int n, int def);

/* l_model_select.c */
/* Push a selection from a bl_malloc'd core array and free the array; the model userdata at
 * model_idx becomes its uservalue. */
void bl_lua_model_push_selection(lua_State *L, int model_idx, struct bl_model *m, int *items,
                                 int n, int is_el);
/* Items of the field f of the parameter table at idx (pushes one value); NULL if absent.  The
 * field may be a Selection, a 1-based index, a table of indices or a set name. */
const int *bl_lua_model_items_field(lua_State *L, int idx, struct bl_model *m, int want_el,
                                    const char *fn, const char *f, int *n);
int bl_lua_model_select(lua_State *L);           /* Model:select */
int bl_lua_model_set(lua_State *L);              /* Model:set */
void bl_lua_model_selection_class(lua_State *L); /* registers ballast.Selection */

/* l_model_result.c */
int bl_lua_model_solve_static(lua_State *L);  /* Model:solve_static */
int bl_lua_model_stresses(lua_State *L);      /* Model:stresses */
int bl_lua_model_export(lua_State *L);        /* Model:export */
void bl_lua_model_result_class(lua_State *L); /* registers ballast.StaticResult */

#endif
