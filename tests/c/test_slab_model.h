/*
 * test_slab_model.h -- the small mixed model several C tests build: a 2 x 1 x 0.5 m concrete
 * hex block (nx x ny x nz cells) fixed at its base, a 0.2 m square concrete beam of nbeam
 * elements along its top, and a y spring (1e7 N/m, 1e3 N s/m) at every beam node.  The beam's
 * nodes are returned (bl_malloc on ctx: the caller adds its masses/loads and frees them).
 */
#ifndef BL_TEST_SLAB_MODEL_H
#define BL_TEST_SLAB_MODEL_H

#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "element.h"
#include "mesher.h"
#include "model.h"

static inline bl_model *test_slab_model(bl_ctx *ctx, int nx, int ny, int nz, int nbeam,
                                        double alpha, double beta, int **beam_nodes, int *nbn)
{
    bl_model *m = bl_model_new(ctx);
    bl_material mat = {.E = 30e9, .nu = 0.2, .rho = 2400, .alpha = alpha, .beta = beta};
    snprintf(mat.name, sizeof mat.name, "concrete");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    bl_section_rectangle(0.2, 0.2, &sec);
    snprintf(sec.name, sizeof sec.name, "sq");
    int im = bl_model_add_material(m, &mat), is = bl_model_add_section(m, &sec);
    int ip = bl_model_add_part(m, "slab", BL_HEX_FULL);
    bl_block_opts o;
    memset(&o, 0, sizeof o);
    const double c[8][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                            {0, 0, 0.5}, {2, 0, 0.5}, {2, 1, 0.5}, {0, 1, 0.5}};
    memcpy(o.corner, c, sizeof c);
    o.n[0] = nx, o.n[1] = ny, o.n[2] = nz, o.mat = im, o.part = ip, o.variant = -1;
    int first = 0, *nodes = NULL, nn = 0;
    bl_mesh_block(m, &o, &first, &nodes, &nn);
    for (int i = 0; i < nn; i++)
        if (m->x[3 * nodes[i] + 2] < 1e-9) bl_model_fix(m, nodes[i], 7u, NULL);
    bl_free(ctx, nodes);
    nodes = NULL;
    double pts[6] = {0, 0.5, 0.5, 2, 0.5, 0.5};
    bl_mesh_beam(m, pts, 2, nbeam, im, is, ip, &first, &nodes, &nn);
    for (int i = 0; i < nn; i++) bl_mesh_spring(m, nodes[i], -1, BL_DIR_Y, 1e7, 1e3, ip);
    *beam_nodes = nodes;
    *nbn = nn;
    return m;
}

/* The same slab (no damping) with K and M assembled, for the tests of the sparse kernels:
 * *m receives the model (the caller frees it and the assembly); NULL if a step failed. */
static inline bl_assembly *test_slab_assembled(bl_ctx *ctx, int nx, int ny, int nz, int nbeam,
                                               bl_model **m)
{
    int *bn = NULL, nbn = 0;
    *m = test_slab_model(ctx, nx, ny, nz, nbeam, 0, 0, &bn, &nbn);
    bl_free(ctx, bn);
    bl_assembly *a = NULL;
    if (bl_assembly_new(ctx, *m, &a) || bl_assembly_build(a, BL_ASM_K | BL_ASM_M))
        bl_assembly_free(&a);
    return a;
}

#endif
