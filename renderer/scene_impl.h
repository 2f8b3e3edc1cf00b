/*
 * scene_impl.h -- the bl_scene structure, private to renderer/ (scene.c builds it,
 * render.c and scene_model.c read it).
 */
#ifndef BL_SCENE_IMPL_H
#define BL_SCENE_IMPL_H

#include "ctx.h"

typedef struct bl_lines {
    int n;
    int *conn;   /* 2n node indices; second -1 = ground */
    int *cell;   /* n cell ids (-1 none) */
    int *part;   /* n parts */
} bl_lines;

struct bl_scene {
    bl_ctx *ctx;
    int nnodes, ncells;
    double *x;               /* 3*nnodes */
    unsigned char *used;     /* node is drawn (in a face or line) */
    int nfaces;
    int *face;               /* 4*nfaces nodes, outward CCW */
    int *face_cell, *face_part;
    int *adj_start, *adj;    /* node -> faces CSR */
    bl_lines lines[2];       /* BL_LINE_BEAM, BL_LINE_SPRING */
    int noutl;               /* outline edges (bl_scene_build_outlines), -1 not built */
    int *outl;               /* 2*noutl node indices */
};

/* Outline edges of the scene (see bl_scene_noutlines) into a new array *edges (2*n node
 * indices, bl_free on s->ctx) without caching them.  BL_ENOMEM / BL_EINTR. */
int bl_scene_outline_edges(const bl_scene *s, int **edges, int *n);

#endif
