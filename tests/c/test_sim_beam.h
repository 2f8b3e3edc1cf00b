/*
 * test_sim_beam.h -- shared by tests/c/test_sim_*.c: a simply supported steel beam along x
 * (pinned at x = 0, roller at x = L, torsion held), its assembly (K, M), its lowest modes and
 * the modal rows of all its nodes in path order.  Static inline helpers only.
 */
#ifndef TEST_SIM_BEAM_H
#define TEST_SIM_BEAM_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "bl_test.h"
#include "element.h"
#include "mesher.h"
#include "modal.h"
#include "modes_rows.h"
#include "sim.h"

typedef struct sbeam {
    bl_ctx *ctx;
    bl_model *m;
    bl_assembly *a;
    bl_modes *md;
    int *nodes, nn;          /* nodes in path order */
    double L, EI, mu;        /* span [m], bending stiffness [N m^2], mass per length [kg/m] */
} sbeam;

/* nel elements, square section h; shear = 0: Euler-Bernoulli elements; planar: only uz and
 * ry free (vertical bending in the x-z plane) */
static inline int sbeam_build(sbeam *b, double L, double h, int nel, int count, int shear,
                              int planar)
{
    memset(b, 0, sizeof *b);
    b->ctx = bl_ctx_new();
    b->ctx->quiet = 1;
    b->m = bl_model_new(b->ctx);
    bl_material mat = { .E = 210e9, .nu = 0.3, .rho = 7850 };
    snprintf(mat.name, sizeof mat.name, "steel");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    bl_section_rectangle(h, h, &sec);
    if (!shear) sec.ky = sec.kz = 0;
    snprintf(sec.name, sizeof sec.name, "sq");
    int im = bl_model_add_material(b->m, &mat), is = bl_model_add_section(b->m, &sec);
    int ip = bl_model_add_part(b->m, "beam", BL_HEX_FULL), first = 0;
    double pts[6] = { 0, 0, 0, L, 0, 0 };
    int st = bl_mesh_beam(b->m, pts, 2, nel, im, is, ip, &first, &b->nodes, &b->nn);
    if (!st) st = bl_model_fix(b->m, b->nodes[0], 1u | 2u | 4u | 8u, NULL);
    if (!st) st = bl_model_fix(b->m, b->nodes[b->nn - 1], 2u | 4u | 8u, NULL);
    for (int i = 0; planar && !st && i < b->nn; i++)
        st = bl_model_fix(b->m, b->nodes[i], 1u | 2u | 8u | 32u, NULL);
    if (!st) st = bl_assembly_new(b->ctx, b->m, &b->a);
    if (!st) st = bl_assembly_build(b->a, BL_ASM_K | BL_ASM_M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = count;
    o.fingerprint = bl_modal_fingerprint(b->m);
    if (!st) st = bl_modal_solve(b->ctx, &b->a->cc, b->a->K, b->a->M, &o, &b->md, NULL);
    if (st) printf("sbeam_build: %s\n", bl_ctx_message(b->ctx));
    b->L = L;
    b->EI = mat.E * sec.Iyy;
    b->mu = mat.rho * sec.A;
    return st;
}

static inline void sbeam_free(sbeam *b)
{
    bl_free(b->ctx, b->nodes);
    bl_modes_free(&b->md);
    bl_assembly_free(&b->a);
    bl_model_free(&b->m);
    ASSERT_EQ_INT((int)b->ctx->alloc_current, 0);   /* every bl_malloc of the run released */
    bl_ctx_free(&b->ctx);
}

/* a run over the beam's modal rows (all nodes, path order = slots 0..nn-1) */
static inline int sbeam_sim(sbeam *b, int ncols, bl_sim **out)
{
    bl_modes_rows *r = NULL;
    int st = bl_modes_rows_from_model(b->ctx, b->md, b->m, b->nodes, b->nn, ncols, &r);
    if (!st) st = bl_sim_new(b->ctx, r, out);
    if (st) printf("sbeam_sim: %s\n", bl_ctx_message(b->ctx));
    return st;
}

#endif
