/*
 * scene_model.c -- the adapter from the FE model (core/fe/model.h) to a render scene: the
 * model's HEX8 elements become the solid (exterior faces), BEAM2 elements beam lines,
 * SPRING elements spring lines (one-node springs go to ground).  Cell ids are the model's
 * element indices, so an element field has m->nel values; parts are the element parts.
 */
#include "model.h"
#include "render.h"

int bl_scene_from_model(bl_ctx *ctx, const bl_model *m, bl_scene **out)
{
    *out = NULL;
    int nhex = bl_model_count_type(m, BL_EL_HEX8);
    int nbeam = bl_model_count_type(m, BL_EL_BEAM2);
    int nspr = bl_model_count_type(m, BL_EL_SPRING);
    int *hex = bl_malloc(ctx, (size_t)(8 * nhex + 1) * sizeof *hex);
    int *hcell = bl_malloc(ctx, (size_t)(nhex + 1) * sizeof *hcell);
    int *hpart = bl_malloc(ctx, (size_t)(nhex + 1) * sizeof *hpart);
    int nl = nbeam > nspr ? nbeam : nspr;
    int *lconn = bl_malloc(ctx, (size_t)(2 * nl + 1) * sizeof *lconn);
    int *lcell = bl_malloc(ctx, (size_t)(nl + 1) * sizeof *lcell);
    int *lpart = bl_malloc(ctx, (size_t)(nl + 1) * sizeof *lpart);
    int st = hex && hcell && hpart && lconn && lcell && lpart ? BL_OK : BL_ENOMEM;
    if (!st) {
        int k = 0;
        for (int e = 0; e < m->nel; e++) {
            const bl_element *el = &m->el[e];
            if (el->type != BL_EL_HEX8) continue;
            for (int i = 0; i < 8; i++) hex[8 * k + i] = el->n[i];
            hcell[k] = e;
            hpart[k] = el->part;
            k++;
        }
        st = bl_scene_new(ctx, m->nnodes, m->x, k, hex, hcell, hpart, m->nel, out);
    }
    for (int kind = 0; kind < 2 && !st; kind++) {
        int type = kind == BL_LINE_BEAM ? BL_EL_BEAM2 : BL_EL_SPRING, k = 0;
        for (int e = 0; e < m->nel; e++) {
            const bl_element *el = &m->el[e];
            if (el->type != type || el->nn < 1) continue;
            lconn[2 * k] = el->n[0];
            lconn[2 * k + 1] = el->nn >= 2 ? el->n[1] : -1;
            lcell[k] = e;
            lpart[k] = el->part;
            k++;
        }
        st = bl_scene_add_lines(*out, kind, k, lconn, lcell, lpart);
    }
    if (st) bl_scene_free(out);
    bl_free(ctx, hex);
    bl_free(ctx, hcell);
    bl_free(ctx, hpart);
    bl_free(ctx, lconn);
    bl_free(ctx, lcell);
    bl_free(ctx, lpart);
    return st;
}
