/*
 * l_sim_field.c -- Lua binding of a run's results (core/post/field.h): stress probes of
 * ballast.simulation, and the history methods h:field{}, h:fields{}, h:write_pvd() that
 * recover full fields from the recorded modal coordinates, plus the ballast.Field class (one
 * recovered frame, usable as `deform` of ballast.render).  h:animate is in l_sim_anim.c.
 * Documented in docs/api/simulation.md ("Results"); theory docs/theory/results.md.
 *
 * The binding translates: frames are chosen here, the products u = Phi Q and sigma = S Q are
 * done in core in blocks, and nothing is copied into Lua that the caller did not ask for.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bl_lua.h"
#include "element.h"
#include "field.h"
#include "io.h"
#include "membudget.h"
#include "model.h"
#include "modes.h"
#include "progress.h"
#include "recovery.h"
#include "sim.h"
#include "sim_field_lua.h"
#include "sim_lua.h"

#define FIELD_T "ballast.Field"

/* ---- shared: basis, gravity, frames, field names ---------------------------------------- */

void bl_lua_sim_results_free(lua_State *L, lsim *u)
{
    bl_field_basis_free(&u->fb);
    bl_free(bl_lua_ctx(L), u->ug);
    u->ug = NULL;
}

void bl_lua_sim_check_profiles(lua_State *L, int simidx)
{
    simidx = lua_absindex(L, simidx);
    if (lua_getiuservalue(L, simidx, 1) == LUA_TTABLE) {   /* the wheelsets' profiles */
        for (int i = 1; lua_rawgeti(L, -1, i) != LUA_TNIL; i++) {
            bl_lua_checkprofile(L, -1);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
}

void bl_lua_sim_check_deps(lua_State *L, int simidx, const lsim *u)
{
    bl_lua_sim_check_profiles(L, simidx);
    if (lua_getiuservalue(L, simidx, 2) != LUA_TTABLE) {   /* method = "direct": none kept */
        lua_pop(L, 1);
        return;
    }
    lua_getfield(L, -1, "model");
    if (u->model && bl_lua_checkmodel(L, -1) != u->model)
        luaL_error(L, "ballast.Simulation: its model was replaced");
    lua_getfield(L, -2, "modes");
    if (u->modes && bl_lua_checkmodes(L, -1) != u->modes)
        luaL_error(L, "ballast.Simulation: its modes were replaced");
    lua_pop(L, 3);
}

bl_field_basis *bl_lua_sim_basis(lua_State *L, lsim *u, const char *fn)
{
    if (!u->s) luaL_error(L, "%s: full fields need the modal run (method = \"modal\")", fn);
    if (!u->fb && bl_field_basis_new(bl_lua_ctx(L), u->model, u->modes, &u->fb))
        bl_lua_fail(L, fn);
    return u->fb;
}

const double *bl_lua_sim_gravity(lua_State *L, lsim *u, const char *fn)
{
    if (!u->ug) {
        bl_ctx *ctx = bl_lua_ctx(L);
        double *g = bl_malloc(ctx, (6 * (size_t)u->model->nnodes + 1) * sizeof(double));
        if (!g) return (void *)(intptr_t)bl_lua_fail(L, fn);
        /* self-weight: the model's gravity if it has one, else 9.81 m/s^2 downwards (-z) */
        double gv[3] = { u->model->gravity[0], u->model->gravity[1], u->model->gravity[2] };
        if (gv[0] == 0 && gv[1] == 0 && gv[2] == 0) gv[2] = -9.81;
        if (bl_field_gravity_state(ctx, u->model, gv, g)) {
            bl_free(ctx, g);
            bl_lua_fail(L, fn);
        }
        u->ug = g;
    }
    return u->ug;
}

int bl_lua_field_kind(const char *name, int *comp)
{
    static const char *const disp[] = { "ux", "uy", "uz", "rx", "ry", "rz" };
    for (int d = 0; d < 6; d++)
        if (!strcmp(name, disp[d])) return *comp = d, BL_FK_DISP;
    if (!strcmp(name, "umag")) return *comp = 6, BL_FK_DISP;
    if (!strcmp(name, "vm")) return *comp = 0, BL_FK_VM;
    int c = bl_field_component(name);
    if (c >= 0) return *comp = c, BL_FK_STRESS;
    return BL_FK_NONE;
}

const char *bl_lua_field_unit(const char *name)
{
    int c;
    switch (bl_lua_field_kind(name, &c)) {
    case BL_FK_DISP: return c >= 3 && c < 6 ? "rad" : "m";
    case BL_FK_VM: return "Pa";
    case BL_FK_STRESS: return c < 6 ? "Pa" : "-";
    default: return "";
    }
}

/* the time column and the modal coordinates of the history */
static const double *hist_q(lua_State *L, lsim *u, const char *fn, int *nrow, const double **t)
{
    int nc;
    const double *Q = bl_sim_qhist(u->s, nrow, &nc);
    const bl_hist *h = bl_sim_history(u->s);
    int ct = bl_hist_find(h, "t");
    if (*nrow < 1 || ct < 0) luaL_error(L, "%s: the history is empty", fn);
    *t = h->col[ct];
    return Q;
}

int bl_lua_sim_rows(lua_State *L, int opt, lsim *u, const char *fn, int **rows)
{
    int nrow;
    const double *t;
    hist_q(L, u, fn, &nrow, &t);
    lua_Integer every = opt ? bl_lua_optinteger_field(L, opt, fn, "every", 1) : 1;
    if (every < 1) luaL_error(L, "%s: every = %d must be >= 1 (history rows)", fn, (int)every);
    double from = opt ? bl_lua_optnumber_field(L, opt, fn, "from", t[0]) : t[0];
    double to = opt ? bl_lua_optnumber_field(L, opt, fn, "to", t[nrow - 1]) : t[nrow - 1];
    if (!(to >= from)) bl_lua_errorf(L, "%s: to = %g s is before from = %g s", fn, to, from);
    int *r = lua_newuserdatauv(L, ((size_t)nrow + 1) * sizeof(int), 0);
    int n = 0;
    for (int i = 0; i < nrow; i += (int)(every > nrow ? nrow : every))
        if (t[i] >= from - 1e-12 && t[i] <= to + 1e-12) r[n++] = i;
    if (!n) bl_lua_errorf(L, "%s: no recorded time in [%g, %g] s (the history has %g .. %g s)", fn,
                       from, to, t[0], t[nrow - 1]);
    *rows = r;
    return n;
}

int bl_lua_sim_opt_part(lua_State *L, int opt, const char *fn, const bl_model *m)
{
    const char *pn = opt ? bl_lua_optstring_field(L, opt, fn, "part", NULL) : NULL;
    if (!pn) return -1;
    int p = bl_model_find_part(m, pn);
    if (p < 0) luaL_error(L, "%s: field 'part': unknown part '%s'", fn, bl_lua_safe(L, pn));
    return p;
}

/* ---- stress probes ------------------------------------------------------------------------ */

int bl_lua_sim_read_stress_probe(lua_State *L, int t, const char *fn, bl_model *m, lprobe *p)
{
    int tf = lua_getfield(L, t, "field");
    int tp = lua_getfield(L, t, "part");
    int tt = lua_getfield(L, t, "total");
    lua_pop(L, 3);
    if (tf == LUA_TNIL) {
        if (tp != LUA_TNIL || tt != LUA_TNIL)
            luaL_error(L, "%s: 'part' and 'total' need 'field' (a stress or strain component, e.g. "
                       "field = \"szz\")", fn);
        return 0;
    }
    p->part = bl_lua_optstring_field(L, t, fn, "part", NULL);
    if (p->part && bl_model_find_part(m, p->part) < 0)
        luaL_error(L, "%s: field 'part': unknown part '%s'", fn, bl_lua_safe(L, p->part));
    p->total = bl_lua_optboolean_field(L, t, fn, "total", 0);
    lua_getfield(L, t, "field");
    int n = lua_istable(L, -1) ? (int)luaL_len(L, -1) : 1;
    if (n < 1 || n > 12) luaL_error(L, "%s: field: 1 to 12 component names", fn);
    for (int i = 1; i <= n; i++) {
        if (lua_istable(L, -1)) lua_geti(L, -1, i);
        else lua_pushvalue(L, -1);
        const char *nm = lua_tostring(L, -1);
        int c = -1;
        if (!nm || (bl_lua_field_kind(nm, &c) != BL_FK_STRESS && strcmp(nm, "vm")))
            luaL_error(L, "%s: field: '%s' is not a stress or strain component (sxx syy szz sxy "
                       "syz szx, exx .. gzx, vm)", fn, nm ? nm : luaL_typename(L, -1));
        if (!strcmp(nm, "vm")) p->vm = 1;
        else p->comp[p->nf++] = c;
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    if (p->vm) {                       /* the six stresses first, then the rest */
        int keep[16], nk = 0;
        for (int i = 0; i < p->nf; i++)
            if (p->comp[i] >= 6) keep[nk++] = p->comp[i];
        for (int c = 0; c < 6; c++) p->comp[c] = c;
        for (int i = 0; i < nk; i++) p->comp[6 + i] = keep[i];
        p->nf = 6 + nk;
    }
    return 1;
}

int bl_lua_sim_stress_probes(lua_State *L, lsim *u, const lprobe *pr, int np)
{
    const char *fn = "ballast.simulation: probes";
    bl_ctx *ctx = bl_lua_ctx(L);
    int any = 0;
    for (int i = 0; i < np; i++) any |= pr[i].nf > 0;
    if (!any) return 0;
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    int nc = b->ncols;
    const bl_model *m = u->model;
    static const int all[BL_FC_N] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 };
    unsigned char *done = lua_newuserdatauv(L, (size_t)np + 1, 0);
    memset(done, 0, (size_t)np + 1);
    int *nodes = lua_newuserdatauv(L, ((size_t)np + 1) * sizeof(int), 0);
    double *C = lua_newuserdatauv(L, ((size_t)BL_FC_N * nc + 1) * sizeof(double), 0);
    for (int i = 0; i < np; i++) {
        if (!pr[i].nf || done[i]) continue;
        /* every stress probe of this part: one set of stress shapes at their nodes */
        int part = pr[i].part ? bl_model_find_part(m, pr[i].part) : -1, nn = 0;
        for (int j = i; j < np; j++) {
            int pj = pr[j].part ? bl_model_find_part(m, pr[j].part) : -1;
            if (!pr[j].nf || done[j] || pj != part) continue;
            int dup = 0;              /* two probes at one node share its row of S */
            for (int q = 0; q < nn; q++) dup |= nodes[q] == pr[j].node;
            if (!dup) nodes[nn++] = pr[j].node;
        }
        bl_stress_shapes *ss = NULL;
        if (bl_stress_shapes_new(b, part, nodes, nn, all, BL_FC_N, &ss)) {
            char msg[400];
            snprintf(msg, sizeof msg, "%s", bl_ctx_message(ctx));
            return luaL_error(L, "%s: %s", fn, msg);
        }
        double sg[BL_FC_N * 64];
        const double *ug = NULL;
        bl_recovery *rg = NULL;
        for (int j = i; j < np; j++) {
            int pj = pr[j].part ? bl_model_find_part(m, pr[j].part) : -1;
            if (!pr[j].nf || done[j] || pj != part) continue;
            done[j] = 1;
            const lprobe *p = &pr[j];
            int k = 0;                /* the probe's node among the shapes' nodes */
            while (nodes[k] != p->node) k++;
            /* total: add the stress of the self-weight state at the node */
            if (p->total && !rg) {
                ug = bl_lua_sim_gravity(L, u, fn);
                if (bl_recovery_stress(ctx, m, ug, part, &rg)) {
                    bl_stress_shapes_free(ctx, &ss);
                    return bl_lua_fail(L, fn);
                }
            }
            /* split into the stresses (Pa, with vm) and the strains (-) */
            for (int grp = 0; grp < 2; grp++) {
                int nv = 0;
                const char *lab[16];
                for (int c = 0; c < p->nf; c++) {
                    int cc = p->comp[c];
                    if ((cc < 6) != (grp == 0)) continue;
                    for (int kk = 0; kk < nc; kk++)
                        C[(size_t)nv * nc + kk] = ss->S[(size_t)kk * ss->nsel * BL_FC_N + (size_t)k * BL_FC_N + cc];
                    sg[nv] = !p->total ? 0 : cc < 6 ? rg->sig_node[6 * (size_t)p->node + cc]
                                                   : rg->eps_node[6 * (size_t)p->node + cc - 6];
                    lab[nv++] = bl_field_component_name(cc);
                }
                if (!nv) continue;
                if (bl_sim_add_linear_probe(u->s, p->name, nv, C, sg, lab, grp == 0 ? "Pa" : "-",
                                            grp == 0 && p->vm) < 0) {
                    bl_stress_shapes_free(ctx, &ss);
                    bl_recovery_free(ctx, &rg);
                    return bl_lua_fail(L, fn);
                }
            }
        }
        bl_recovery_free(ctx, &rg);
        bl_stress_shapes_free(ctx, &ss);
    }
    lua_pop(L, 3);
    return 0;
}

/* ---- ballast.Field: one recovered frame ---------------------------------------------------- */

typedef struct lfield {
    int nn, row, part, gravity;
    double t;
    double *u6;                        /* [6*nn] (in the same userdata) */
} lfield;

static lfield *checkfield(lua_State *L, int i)
{
    return luaL_checkudata(L, i, FIELD_T);
}

/* push a Field of history row `row`: u = u0 + Phi q (+ u_g); user value 1 = the Simulation */
void bl_lua_push_field(lua_State *L, int simidx, lsim *u, int row, int part, int gravity,
                       const char *fn)
{
    simidx = lua_absindex(L, simidx);
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    int nrow;
    const double *t, *Q = hist_q(L, u, fn, &nrow, &t);
    const double *ug = gravity ? bl_lua_sim_gravity(L, u, fn) : NULL;
    size_t n6 = 6 * (size_t)b->nnodes;
    lfield *f = lua_newuserdatauv(L, sizeof *f + (n6 + 1) * sizeof(double), 1);
    f->nn = b->nnodes, f->row = row, f->part = part, f->gravity = gravity, f->t = t[row];
    f->u6 = (double *)(f + 1);
    luaL_setmetatable(L, FIELD_T);
    lua_pushvalue(L, simidx);
    lua_setiuservalue(L, -2, 1);
    if (bl_field_displacements(b, Q + (size_t)row * b->ncols, 1, 6, f->u6)) bl_lua_fail(L, fn);
    if (ug)
        for (size_t j = 0; j < n6; j++) f->u6[j] += ug[j] - b->u0[j];   /* ug holds u0 too */
}

static lsim *field_sim(lua_State *L, int i)
{
    lua_getiuservalue(L, i, 1);
    lsim *u = lua_touserdata(L, -1);
    if (u && (u->s || u->d)) bl_lua_sim_check_deps(L, lua_gettop(L), u);
    lua_pop(L, 1);
    return u;
}

static int field_displacements(lua_State *L)
{
    lfield *f = checkfield(L, 1);
    lua_createtable(L, 3 * f->nn, 0);
    for (int i = 0; i < f->nn; i++)
        for (int d = 0; d < 3; d++) {
            lua_pushnumber(L, f->u6[6 * (size_t)i + d]);
            lua_rawseti(L, -2, 3 * i + d + 1);
        }
    return 1;
}

/* f:field(name [, {part=}]) -> one value per node */
static int field_field(lua_State *L)
{
    const char *fn = "Field:field";
    lfield *f = checkfield(L, 1);
    const char *name = luaL_checkstring(L, 2);
    lsim *u = field_sim(L, 1);
    int part = f->part;
    if (!lua_isnoneornil(L, 3)) {
        static const char *const keys[] = { "part", NULL };
        bl_lua_checkopts(L, 3, fn, keys);
        int p = bl_lua_sim_opt_part(L, 3, fn, u->model);
        if (p >= 0) part = p;
    }
    int c, k = bl_lua_field_kind(name, &c);
    if (k == BL_FK_NONE)
        return luaL_error(L, "%s: unknown field '%s' (ux uy uz umag rx ry rz, sxx syy szz sxy "
                          "syz szx, exx eyy ezz gxy gyz gzx, vm)", fn, bl_lua_safe(L, name));
    lua_createtable(L, f->nn, 0);
    if (k == BL_FK_DISP) {
        for (int i = 0; i < f->nn; i++) {
            const double *v = f->u6 + 6 * (size_t)i;
            lua_pushnumber(L, c < 6 ? v[c] : sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
            lua_rawseti(L, -2, i + 1);
        }
        return 1;
    }
    /* stresses: one recovery of this frame (equal to S q by linearity, field.h) */
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    double *ud = lua_newuserdatauv(L, (6 * (size_t)f->nn + 1) * sizeof(double), 0);
    for (size_t j = 0; j < 6 * (size_t)f->nn; j++) ud[j] = f->u6[j] - (f->gravity ? 0 : b->u0[j]);
    bl_recovery *r;
    if (bl_recovery_stress(ctx, u->model, ud, part, &r)) return bl_lua_fail(L, fn);
    for (int i = 0; i < f->nn; i++) {
        double v = k == BL_FK_VM ? r->vm_node[i] : c < 6 ? r->sig_node[6 * (size_t)i + c]
                                                          : r->eps_node[6 * (size_t)i + c - 6];
        lua_pushnumber(L, v);
        lua_rawseti(L, -3, i + 1);
    }
    bl_recovery_free(ctx, &r);
    lua_pop(L, 1);
    return 1;
}

/* f:u(node) -> ux, uy, uz */
static int field_u(lua_State *L)
{
    lfield *f = checkfield(L, 1);
    lua_Integer n = luaL_checkinteger(L, 2);
    if (n < 1 || n > f->nn) return luaL_error(L, "Field:u: node %d out of range 1..%d", (int)n, f->nn);
    for (int d = 0; d < 3; d++) lua_pushnumber(L, f->u6[6 * (size_t)(n - 1) + d]);
    return 3;
}

static int field_index(lua_State *L)
{
    lfield *f = checkfield(L, 1);
    const char *k = lua_tostring(L, 2);
    if (k && !strcmp(k, "t")) return lua_pushnumber(L, f->t), 1;
    if (k && !strcmp(k, "index")) return lua_pushinteger(L, f->row + 1), 1;
    if (k && !strcmp(k, "gravity")) return lua_pushboolean(L, f->gravity), 1;
    luaL_getmetatable(L, FIELD_T);
    lua_getfield(L, -1, "__methods");
    lua_pushvalue(L, 2);
    lua_rawget(L, -2);
    return 1;
}

static int field_tostring(lua_State *L)
{
    lfield *f = checkfield(L, 1);
    lua_pushfstring(L, "Field: t = %f s (history row %d), %d nodes%s", f->t, f->row + 1, f->nn,
                    f->gravity ? ", with self-weight" : "");
    return 1;
}

/* ---- h:field{ t = | index =, part =, gravity = } -------------------------------------------- */

static lsim *upsim(lua_State *L, const char *fn)
{
    lsim *u = lua_touserdata(L, lua_upvalueindex(1));
    if (!u || (!u->s && !u->d)) luaL_error(L, "%s: attempt to use a freed ballast.Simulation", fn);
    bl_lua_sim_check_deps(L, lua_upvalueindex(1), u);
    return u;
}

static int hist_field(lua_State *L)
{
    const char *fn = "history:field";
    lsim *u = upsim(L, fn);
    luaL_checktype(L, 2, LUA_TTABLE);
    static const char *const keys[] = { "t", "index", "part", "gravity", NULL };
    bl_lua_checkopts(L, 2, fn, keys);
    if (!u->s) luaL_error(L, "%s: full fields need the modal run (method = \"modal\")", fn);
    int nrow;
    const double *t;
    hist_q(L, u, fn, &nrow, &t);
    int row;
    lua_getfield(L, 2, "index");
    lua_getfield(L, 2, "t");
    if (!lua_isnil(L, -2) && !lua_isnil(L, -1)) luaL_error(L, "%s: give 't' or 'index', not both", fn);
    if (!lua_isnil(L, -2)) {
        lua_Integer i = bl_lua_optinteger_field(L, 2, fn, "index", 1);
        if (i < 1 || i > nrow) luaL_error(L, "%s: index = %d out of range 1..%d", fn, (int)i, nrow);
        row = (int)i - 1;
    } else if (!lua_isnil(L, -1)) {
        double tt = bl_lua_checknumber_field(L, 2, fn, "t");
        if (!(tt >= t[0] - 1e-12 && tt <= t[nrow - 1] + 1e-12))
            bl_lua_errorf(L, "%s: t = %g s is outside the history (%g .. %g s)", fn, tt, t[0], t[nrow - 1]);
        row = 0;   /* the recorded time nearest to t */
        for (int i = 1; i < nrow; i++)
            if (fabs(t[i] - tt) < fabs(t[row] - tt)) row = i;
    } else {
        row = nrow - 1;
    }
    lua_pop(L, 2);
    int part = bl_lua_sim_opt_part(L, 2, fn, u->model);
    int grav = bl_lua_optboolean_field(L, 2, fn, "gravity", 0);
    bl_lua_push_field(L, lua_upvalueindex(1), u, row, part, grav, fn);
    return 1;
}

/* ---- h:fields{ fields =, every =, from =, to =, nodes =, part =, gravity = } ----------------- */

void bl_lua_fieldset_free(lua_State *L, fieldset *fs)
{
    bl_ctx *ctx = bl_lua_ctx(L);
    bl_stress_shapes_free(ctx, &fs->ss);
    bl_recovery_free(ctx, &fs->rg);
}

/* read fields = {names} (or one name) at opt; builds the shapes when a stress is asked */
int bl_lua_fieldset_read(lua_State *L, int opt, const char *key, lsim *u, int part, int grav,
                         const char *fn, fieldset **out)
{
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    fieldset *fs = lua_newuserdatauv(L, sizeof *fs, 0);
    memset(fs, 0, sizeof *fs);
    int tp = lua_getfield(L, opt, key);
    if (tp == LUA_TNIL) luaL_error(L, "%s: missing required field '%s' (e.g. { \"uz\", \"szz\" })", fn, key);
    int n = tp == LUA_TTABLE ? (int)luaL_len(L, -1) : 1;
    if (n < 1 || n > 24) luaL_error(L, "%s: %s: 1 to 24 names", fn, key);
    for (int i = 0; i < n; i++) {
        if (tp == LUA_TTABLE) lua_geti(L, -1, i + 1);
        else lua_pushvalue(L, -1);
        const char *nm = lua_tostring(L, -1);
        int c = 0, k = nm ? bl_lua_field_kind(nm, &c) : BL_FK_NONE;
        if (k == BL_FK_NONE)
            luaL_error(L, "%s: %s[%d] = '%s' is not a field (ux uy uz umag rx ry rz, sxx syy szz "
                       "sxy syz szx, exx .. gzx, vm)", fn, key, i + 1,
                       nm ? bl_lua_safe(L, nm) : luaL_typename(L, -1));
        lua_pop(L, 1);
        fs->name[i] = nm;   /* kept alive by the options table */
        fs->kind[i] = k, fs->comp[i] = c;
        if (k == BL_FK_DISP) fs->need_u = 1;
        else fs->need_s = 1;
    }
    lua_pop(L, 1);
    fs->nf = n;
    bl_ctx *ctx = bl_lua_ctx(L);
    if (grav) fs->ug = bl_lua_sim_gravity(L, u, fn);
    if (fs->need_s) {
        static const int all[BL_FC_N] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 };
        if (bl_stress_shapes_new(b, part, NULL, 0, all, BL_FC_N, &fs->ss)) return bl_lua_fail(L, fn);
        fs->slot = lua_newuserdatauv(L, ((size_t)b->nnodes + 1) * sizeof(int), 0);
        for (int i = 0; i < b->nnodes; i++) fs->slot[i] = -1;
        for (int i = 0; i < fs->ss->nsel; i++) fs->slot[fs->ss->node[i]] = i;
        if (grav && bl_recovery_stress(ctx, u->model, fs->ug, part, &fs->rg)) {
            bl_lua_fieldset_free(L, fs);
            return bl_lua_fail(L, fn);
        }
    }
    *out = fs;
    return 0;
}

/* values of field i of a frame at node nd: U6 (6 per node) the frame's displacements, Sv
 * (12 per stress-shape node) its stresses/strains */
double bl_lua_fieldset_value(const fieldset *fs, int i, int nd, const double *U6,
                             const double *Sv, const bl_field_basis *b)
{
    int k = fs->kind[i], c = fs->comp[i];
    if (k == BL_FK_DISP) {
        const double *v = U6 + 6 * (size_t)nd;
        double g[6] = { 0 };
        if (fs->ug)
            for (int d = 0; d < 6; d++) g[d] = fs->ug[6 * (size_t)nd + d] - b->u0[6 * (size_t)nd + d];
        if (c < 6) return v[c] + g[c];
        double x = v[0] + g[0], y = v[1] + g[1], z = v[2] + g[2];
        return sqrt(x * x + y * y + z * z);
    }
    int s = fs->slot[nd];
    if (s < 0) return 0;               /* not a node of the part's hexes */
    const double *sv = Sv + (size_t)s * BL_FC_N;
    double tot[BL_FC_N];
    for (int j = 0; j < BL_FC_N; j++) {
        tot[j] = sv[j];
        if (fs->rg) tot[j] += j < 6 ? fs->rg->sig_node[6 * (size_t)nd + j] : fs->rg->eps_node[6 * (size_t)nd + j - 6];
    }
    return k == BL_FK_VM ? bl_von_mises(tot) : tot[c];
}

int bl_lua_fieldset_eval(lua_State *L, lsim *u, const fieldset *fs, const int *rows, int n,
                         const char *fn, bl_lua_frame_cb cb, void *user)
{
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    int nb = n < BL_FIELD_BLOCK ? n : BL_FIELD_BLOCK, nc = b->ncols;
    bl_ctx *ctx = bl_lua_ctx(L);
    size_t n6 = 6 * (size_t)b->nnodes, ns = fs->ss ? (size_t)fs->ss->nsel * BL_FC_N : 0;
    double *Qb = bl_malloc(ctx, ((size_t)nc * nb + 1) * sizeof(double));
    double *U = fs->need_u ? bl_malloc(ctx, (n6 * nb + 1) * sizeof(double)) : NULL;
    double *S = fs->ss ? bl_malloc(ctx, (ns * nb + 1) * sizeof(double)) : NULL;
    if (!Qb || (fs->need_u && !U) || (fs->ss && !S)) {
        bl_free(ctx, Qb), bl_free(ctx, U), bl_free(ctx, S);
        return BL_ENOMEM;
    }
    int nrow, ncq;
    const double *Q = bl_sim_qhist(u->s, &nrow, &ncq);
    int st = 0;
    for (int f0 = 0; f0 < n && !st; f0 += nb) {
        int k = n - f0 < nb ? n - f0 : nb;
        for (int i = 0; i < k; i++)
            memcpy(Qb + (size_t)i * nc, Q + (size_t)rows[f0 + i] * nc, (size_t)nc * sizeof(double));
        if (U) st = bl_field_displacements(b, Qb, k, 6, U);
        if (!st && S) bl_stress_shapes_eval(fs->ss, Qb, k, S);
        for (int i = 0; i < k && !st; i++)
            st = cb(user, f0 + i, U ? U + (size_t)i * n6 : NULL, S ? S + (size_t)i * ns : NULL);
    }
    bl_free(ctx, Qb), bl_free(ctx, U), bl_free(ctx, S);
    return st;
}

typedef struct fields_ctx {
    lua_State *L;
    int out;                /* the result table */
    const fieldset *fs;
    const bl_field_basis *b;
    const int *sel;         /* nodes (0-based) or NULL: all */
    int nsel;
} fields_ctx;

static int fields_frame(void *user, int f, const double *U6, const double *Sv)
{
    fields_ctx *c = user;
    lua_State *L = c->L;
    for (int i = 0; i < c->fs->nf; i++) {
        lua_getfield(L, c->out, c->fs->name[i]);
        lua_createtable(L, c->nsel, 0);
        for (int j = 0; j < c->nsel; j++) {
            int nd = c->sel ? c->sel[j] : j;
            lua_pushnumber(L, bl_lua_fieldset_value(c->fs, i, nd, U6, Sv, c->b));
            lua_rawseti(L, -2, j + 1);
        }
        lua_rawseti(L, -2, f + 1);
        lua_pop(L, 1);
    }
    return 0;
}

static int hist_fields(lua_State *L)
{
    const char *fn = "history:fields";
    lsim *u = upsim(L, fn);
    luaL_checktype(L, 2, LUA_TTABLE);
    static const char *const keys[] = { "fields", "every", "from", "to", "nodes", "part",
                                        "gravity", NULL };
    bl_lua_checkopts(L, 2, fn, keys);
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    int *rows, n = bl_lua_sim_rows(L, 2, u, fn, &rows);
    int part = bl_lua_sim_opt_part(L, 2, fn, u->model);
    int grav = bl_lua_optboolean_field(L, 2, fn, "gravity", 0);
    /* nodes */
    int *sel = NULL, nsel = b->nnodes;
    if (lua_getfield(L, 2, "nodes") != LUA_TNIL) {
        if (!lua_istable(L, -1)) luaL_error(L, "%s: nodes must be a list of node numbers", fn);
        nsel = (int)luaL_len(L, -1);
        sel = lua_newuserdatauv(L, ((size_t)nsel + 1) * sizeof(int), 0);
        lua_insert(L, -2);
        for (int i = 0; i < nsel; i++) {
            lua_geti(L, -1, i + 1);
            int isint = lua_isinteger(L, -1);
            lua_Integer v = lua_tointeger(L, -1);
            lua_pop(L, 1);
            if (!isint || v < 1 || v > b->nnodes)
                luaL_error(L, "%s: nodes[%d] is not a node of the model (1..%d)", fn, i + 1, b->nnodes);
            sel[i] = (int)v - 1;
        }
    }
    lua_pop(L, 1);
    /* the memory of the result: Lua numbers in array tables (16 bytes each) */
    lua_getfield(L, 2, "fields");
    int nfld = lua_istable(L, -1) ? (int)luaL_len(L, -1) : 1;
    lua_pop(L, 1);
    double need = (double)n * nsel * nfld * 16.0 + (double)n * nfld * 64;
    const char *src;
    double budget = bl_mem_budget(&src);
    if (need > budget) {
        char a[32], c[32];
        bl_mem_format(need, a, sizeof a), bl_mem_format(budget, c, sizeof c);
        int every = (int)ceil(need / budget);
        luaL_error(L, "%s: %d frames x %d nodes x %d fields would take %s in Lua tables, more "
                   "than the %s allowed (%s): take fewer frames (every = %d or more, or from/to), "
                   "fewer nodes (nodes = {...}), or stream the frames to disk with "
                   "h:write_pvd(dir, { every = ... })", fn, n, nsel, nfld, a, c, src, every);
    }
    fieldset *fs;
    bl_lua_fieldset_read(L, 2, "fields", u, part, grav, fn, &fs);
    int fsi = lua_gettop(L);
    if (fs->ss && sel)
        for (int i = 0; i < nsel; i++)
            if (fs->slot[sel[i]] < 0) {
                bl_lua_fieldset_free(L, fs);
                luaL_error(L, "%s: nodes[%d] (node %d) is not a node of a hexahedron of part '%s'",
                           fn, i + 1, sel[i] + 1, part >= 0 ? u->model->part[part].name : "(all)");
            }
    lua_createtable(L, 0, fs->nf + 2);
    int out = lua_gettop(L);
    int nrow;
    const double *t;
    hist_q(L, u, fn, &nrow, &t);
    lua_createtable(L, n, 0);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, t[rows[i]]), lua_rawseti(L, -3, i + 1);
        lua_pushinteger(L, rows[i] + 1), lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, out, "index");
    lua_setfield(L, out, "t");
    for (int i = 0; i < fs->nf; i++) lua_createtable(L, n, 0), lua_setfield(L, out, fs->name[i]);
    fields_ctx c = { L, out, fs, b, sel, nsel };
    int st = bl_lua_fieldset_eval(L, u, fs, rows, n, fn, fields_frame, &c);
    bl_lua_fieldset_free(L, fs);
    (void)fsi;
    if (st) return bl_lua_fail(L, fn);
    return 1;
}

/* ---- h:write_pvd(dir, { every =, fields =, part =, gravity =, binary =, name = }) ------------ */

typedef struct pvd_ctx {
    lua_State *L;
    const bl_model *m;
    const fieldset *fs;
    const bl_field_basis *b;
    const char *dir, *name;
    int binary;
    double *buf;            /* [nnodes * (3 + nscalar)] */
    const char **files;
    char (*fname)[64];
    bl_progress *pg;
} pvd_ctx;

static int pvd_frame(void *user, int f, const double *U6, const double *Sv)
{
    pvd_ctx *c = user;
    int nn = c->b->nnodes;
    bl_io_field fl[26];
    int nfl = 0;
    double *p = c->buf;
    /* the displacement vector when any displacement field is asked */
    int has_u = 0;
    for (int i = 0; i < c->fs->nf; i++) has_u |= c->fs->kind[i] == BL_FK_DISP;
    if (has_u) {
        for (int i = 0; i < nn; i++)
            for (int d = 0; d < 3; d++) {
                double g = c->fs->ug ? c->fs->ug[6 * (size_t)i + d] - c->b->u0[6 * (size_t)i + d] : 0;
                p[3 * (size_t)i + d] = U6[6 * (size_t)i + d] + g;
            }
        fl[nfl++] = (bl_io_field){ "displacement", 3, 0, p };
        p += 3 * (size_t)nn;
    }
    for (int i = 0; i < c->fs->nf; i++) {
        if (c->fs->kind[i] == BL_FK_DISP && c->fs->comp[i] < 3) continue;  /* in the vector */
        for (int j = 0; j < nn; j++) p[j] = bl_lua_fieldset_value(c->fs, i, j, U6, Sv, c->b);
        fl[nfl++] = (bl_io_field){ c->fs->name[i], 1, 0, p };
        p += nn;
    }
    snprintf(c->fname[f], sizeof c->fname[f], "%s_%05d.vtu", c->name, f + 1);
    c->files[f] = c->fname[f];
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", c->dir, c->fname[f]);
    int st = bl_io_write_vtu(c->m, path, fl, nfl, c->binary);
    if (!st) st = bl_progress_update(c->pg, f + 1);
    return st;
}

static int hist_write_pvd(lua_State *L)
{
    const char *fn = "history:write_pvd";
    lsim *u = upsim(L, fn);
    const char *dir = luaL_checkstring(L, 2);
    if (lua_isnoneornil(L, 3)) lua_settop(L, 2), lua_newtable(L);
    luaL_checktype(L, 3, LUA_TTABLE);
    lua_settop(L, 3);
    static const char *const keys[] = { "fields", "every", "from", "to", "part", "gravity",
                                        "binary", "name", NULL };
    bl_lua_checkopts(L, 3, fn, keys);
    if (lua_getfield(L, 3, "fields") == LUA_TNIL) {   /* default: displacements and szz */
        lua_createtable(L, 2, 0);
        lua_pushstring(L, "ux"), lua_rawseti(L, -2, 1);
        lua_pushstring(L, "uy"), lua_rawseti(L, -2, 2);
        lua_pushstring(L, "uz"), lua_rawseti(L, -2, 3);
        lua_pushstring(L, "szz"), lua_rawseti(L, -2, 4);
        lua_setfield(L, 3, "fields");
    }
    lua_pop(L, 1);
    bl_field_basis *b = bl_lua_sim_basis(L, u, fn);
    int *rows, n = bl_lua_sim_rows(L, 3, u, fn, &rows);
    int part = bl_lua_sim_opt_part(L, 3, fn, u->model);
    int grav = bl_lua_optboolean_field(L, 3, fn, "gravity", 0);
    int binary = bl_lua_optboolean_field(L, 3, fn, "binary", 1);
    const char *name = bl_lua_optstring_field(L, 3, fn, "name", "frame");
    if (!*name || strchr(name, '/') || strlen(name) > 40)
        luaL_error(L, "%s: name = '%s' must be a short file name without '/'", fn, name);
    if (mkdir(dir, 0777) && errno != EEXIST)
        luaL_error(L, "%s: cannot create directory '%s': %s", fn, dir, strerror(errno));
    fieldset *fs;
    bl_lua_fieldset_read(L, 3, "fields", u, part, grav, fn, &fs);
    pvd_ctx c;
    memset(&c, 0, sizeof c);
    c.L = L, c.m = u->model, c.fs = fs, c.b = b, c.dir = dir, c.name = name, c.binary = binary;
    c.buf = lua_newuserdatauv(L, ((size_t)b->nnodes * (3 + fs->nf) + 1) * sizeof(double), 0);
    c.files = lua_newuserdatauv(L, ((size_t)n + 1) * sizeof *c.files, 0);
    c.fname = lua_newuserdatauv(L, ((size_t)n + 1) * sizeof *c.fname, 0);
    bl_progress pg;
    c.pg = &pg;
    char label[80];
    snprintf(label, sizeof label, "ParaView series, %d frames", n);
    bl_progress_begin(&pg, bl_lua_ctx(L), NULL, label, n, "frames");
    int st = bl_lua_fieldset_eval(L, u, fs, rows, n, fn, pvd_frame, &c);
    bl_progress_end(&pg);
    bl_lua_fieldset_free(L, fs);
    if (st) return bl_lua_fail(L, fn);
    int nrow;
    const double *t;
    hist_q(L, u, fn, &nrow, &t);
    double *times = lua_newuserdatauv(L, ((size_t)n + 1) * sizeof(double), 0);
    for (int i = 0; i < n; i++) times[i] = t[rows[i]];
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.pvd", dir, name);
    if (bl_io_write_pvd(bl_lua_ctx(L), path, c.files, times, n)) return bl_lua_fail(L, fn);
    lua_createtable(L, 0, 3);
    lua_pushstring(L, path), lua_setfield(L, -2, "pvd");
    lua_pushinteger(L, n), lua_setfield(L, -2, "frames");
    lua_pushstring(L, dir), lua_setfield(L, -2, "dir");
    return 1;
}

void bl_lua_sim_hist_methods(lua_State *L, int simidx)
{
    static const struct { const char *name; lua_CFunction f; } m[] = {
        { "field", hist_field }, { "fields", hist_fields }, { "write_pvd", hist_write_pvd },
        { "animate", bl_lua_sim_hist_animate }, { NULL, NULL } };
    for (int i = 0; m[i].name; i++) {
        lua_pushvalue(L, simidx);
        lua_pushcclosure(L, m[i].f, 1);
        lua_setfield(L, -2, m[i].name);
    }
}

void bl_lua_open_sim_field(lua_State *L)
{
    static const luaL_Reg methods[] = { { "displacements", field_displacements },
                                        { "field", field_field }, { "u", field_u },
                                        { NULL, NULL } };
    static const luaL_Reg meta[] = { { "__index", field_index }, { "__tostring", field_tostring },
                                     { NULL, NULL } };
    bl_lua_newclass(L, FIELD_T, methods, meta);
}
