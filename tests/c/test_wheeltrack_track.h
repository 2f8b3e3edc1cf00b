/*
 * test_wheeltrack_track.h -- the small flexible track of the wheeltrack tests: two rails
 * (Timoshenko beams with the seed's rail section of Table I) 6 m long on discrete springs
 * every 0.2 m (x, y, z), twist held; 30 eigenmodes + static corrections at uy, uz, ry, rz of
 * the rail nodes within 0.7 m of the given wheel positions; rows of Phi per rail.
 */
#ifndef TEST_WHEELTRACK_TRACK_H
#define TEST_WHEELTRACK_TRACK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bl_test_profile.h"
#include "assembly.h"
#include "contact_geometry.h"
#include "contact_profile.h"
#include "dof.h"
#include "mesher.h"
#include "modal.h"

#define NEL 30
#define NN (NEL + 1)
static const double LEN = 6.0, KZ = 4e7, KY = 2e7, KX = 1e7;

static inline bl_profile *load(bl_ctx *ctx, const char *name)
{
    return bl_test_profile(ctx, name, NULL);
}

typedef struct {
    bl_model *m;
    int node[2][NN];          /* rail nodes, right (y < 0) then left */
    double x[NN];
    bl_modes *md;
    bl_dofmap *dm;            /* borrowed from the assembly */
    bl_assembly *a;
    double *phi[2];           /* rows of Phi per rail, 6 NN x ncols */
    double *omega;
} track;

/* Lateral position of the rail profile origins at which a centred wheelset (gauge 1.430 m,
 * S1002 on UIC60) touches at one point per wheel, from the 2D contact-geometry table;
 * NAN when the table cannot be built. */
static inline double centred_rail_y(bl_ctx *ctx, bl_profile *wp, bl_profile *rp)
{
    bl_geom_params gp;
    bl_geom_params_default(&gp);
    gp.wheel = wp, gp.rail = rp, gp.gauge = 1.430;
    bl_geometry *g = NULL;
    bl_geom_row row;
    if (bl_geometry_new(ctx, &gp, &g) || bl_geometry_eval(g, 0.0, 0.0, &row)) {
        bl_geometry_free(&g);
        return NAN;
    }
    bl_geometry_free(&g);
    return row.right.Y - row.right.y_rail;
}

static inline int build_track(bl_ctx *ctx, track *t, double YR, const double *xw, int nxw)
{
    memset(t, 0, sizeof *t);
    t->m = bl_model_new(ctx);
    bl_material mat = {.E = 210e9, .nu = 0.3, .rho = 7700};
    snprintf(mat.name, sizeof mat.name, "rail");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    snprintf(sec.name, sizeof sec.name, "rail");
    sec.A = 64.5e-4, sec.Iyy = 2010e-8, sec.Izz = 326e-8, sec.J = 200e-8;
    sec.ky = sec.kz = 0.34;
    int im = bl_model_add_material(t->m, &mat), is = bl_model_add_section(t->m, &sec);
    int ip = bl_model_add_part(t->m, "rail", BL_HEX_FULL);
    for (int k = 0; k < 2; k++) {
        double y = k == 0 ? -YR : YR, pts[6] = {0, y, 0, LEN, y, 0};
        int first, *nodes = NULL, nn = 0;
        int st = bl_mesh_beam(t->m, pts, 2, NEL, im, is, ip, &first, &nodes, &nn);
        if (st || nn != NN) return st ? st : BL_EINVAL;
        for (int i = 0; i < NN; i++) {
            t->node[k][i] = nodes[i];
            t->x[i] = t->m->x[3 * nodes[i]];
            bl_mesh_spring(t->m, nodes[i], -1, BL_DIR_Z, KZ, 0, ip);
            bl_mesh_spring(t->m, nodes[i], -1, BL_DIR_Y, KY, 0, ip);
            bl_mesh_spring(t->m, nodes[i], -1, BL_DIR_X, KX, 0, ip);
            bl_model_fix(t->m, nodes[i], 1u << BL_DOF_RX, NULL);
        }
        bl_free(ctx, nodes);
    }
    int st = bl_assembly_new(ctx, t->m, &t->a);
    if (!st) st = bl_assembly_build(t->a, BL_ASM_K | BL_ASM_M);
    if (st) return st;
    t->dm = t->a->dof;
    /* static corrections at uy, uz, ry, rz of the rail nodes within 0.7 m of the wheels */
    int enr[2 * NN * 4], ne = 0;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < NN; i++) {
            int near = 0;
            for (int j = 0; j < nxw; j++) near |= fabs(t->x[i] - xw[j]) < 0.7;
            if (!near) continue;
            const int dd[4] = {BL_DOF_UY, BL_DOF_UZ, BL_DOF_RY, BL_DOF_RZ};
            for (int d = 0; d < 4; d++) {
                int eq = t->dm->eq[6 * t->node[k][i] + dd[d]];
                if (eq >= 0) enr[ne++] = eq;
            }
        }
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 30, o.enrich = enr, o.nenrich = ne;
    st = bl_modal_solve(ctx, &t->a->cc, t->a->K, t->a->M, &o, &t->md, NULL);
    if (st) return st;
    int nc = t->md->ncols;
    t->omega = bl_malloc(ctx, (size_t)nc * sizeof(double));
    for (int j = 0; j < nc; j++) t->omega[j] = sqrt(t->md->lambda[j]);
    for (int k = 0; k < 2; k++) {
        t->phi[k] = bl_calloc(ctx, 6 * (size_t)NN * nc, sizeof(double));
        for (int i = 0; i < NN; i++)
            for (int d = 0; d < 6; d++) {
                int eq = t->dm->eq[6 * t->node[k][i] + d];
                if (eq < 0) continue;
                for (int j = 0; j < nc; j++)
                    t->phi[k][(6 * i + d) * nc + j] = t->md->phi[(size_t)j * t->md->ndof + eq];
            }
    }
    return BL_OK;
}

static inline void free_track(bl_ctx *ctx, track *t)
{
    for (int k = 0; k < 2; k++) bl_free(ctx, t->phi[k]);
    bl_free(ctx, t->omega);
    bl_modes_free(&t->md);
    bl_assembly_free(&t->a);
    bl_model_free(&t->m);
}

#endif
