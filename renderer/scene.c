/*
 * scene.c -- the drawable geometry of a model: exterior faces of the hexahedral mesh,
 * beam and spring lines, node-to-face adjacency for smooth normals (see render.h).
 *
 * Exterior faces: every hex contributes its six quadrilaterals; a face shared by two hexes
 * is interior.  Faces are keyed by their sorted node indices in an open-addressing hash
 * table (linear probing, power-of-two size >= 2x the number of faces), so the extraction
 * is O(number of hexes).  A face of a degenerate hex (collapsed nodes) with fewer than
 * three distinct nodes is dropped.
 *
 * Outlines (on request) use a second table keyed by the sorted node pair of every
 * exterior-face edge: an edge seen by two faces of one part that meet at less than 30
 * degrees is inside a smooth surface and not drawn; part boundaries, creases and edges not
 * shared by exactly two faces are.  The default framing box (bl_scene_bbox_flexible) is
 * documented in render.h and docs/theory/render.md section 4.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "element_kind.h"
#include "render.h"
#include "scene_impl.h"

/* C3D8 local faces, counter-clockwise seen from outside for a positive Jacobian: the
 * element descriptor's (core/fe/element_kind.c). */
#define hex_faces (bl_element_kinds[BL_EL_HEX8].faces)

typedef struct hslot {
    int key[4];   /* sorted nodes; key[0] == -1 empty */
    int face;     /* index in the candidate list */
    int count;
} hslot;

static uint64_t face_hash(const int k[4])
{
    uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 4; i++) {
        h ^= (uint64_t)(uint32_t)k[i];
        h *= 1099511628211ull;
        h ^= h >> 29;
    }
    return h;
}

static void sort4(int k[4])
{
    for (int i = 1; i < 4; i++)
        for (int j = i; j > 0 && k[j - 1] > k[j]; j--) {
            int t = k[j];
            k[j] = k[j - 1];
            k[j - 1] = t;
        }
}

static int distinct3(const int k[4])
{
    int d = 1;
    for (int i = 1; i < 4; i++) d += k[i] != k[i - 1];
    return d >= 3;
}

/* Count every hex face in the table; returns the table (caller frees) or NULL. */
static hslot *count_faces(bl_ctx *ctx, int nhex, const int *hex, size_t *mask_out)
{
    size_t cap = 16;
    while (cap < 12 * (size_t)nhex) cap <<= 1;
    hslot *t = bl_malloc(ctx, cap * sizeof *t);
    if (!t) return NULL;
    for (size_t i = 0; i < cap; i++) t[i].key[0] = -1;
    size_t mask = cap - 1;
    for (int e = 0; e < nhex; e++) {
        if ((e & 4095) == 4095 && bl_draw_interrupted(ctx)) {
            bl_free(ctx, t);
            return NULL;
        }
        for (int f = 0; f < 6; f++) {
            int k[4];
            for (int i = 0; i < 4; i++) k[i] = hex[8 * e + hex_faces[f][i]];
            sort4(k);
            if (!distinct3(k)) continue;
            size_t h = face_hash(k) & mask;
            while (t[h].key[0] != -1 && memcmp(t[h].key, k, sizeof k) != 0) h = (h + 1) & mask;
            if (t[h].key[0] == -1) {
                memcpy(t[h].key, k, sizeof k);
                t[h].face = 6 * e + f;
                t[h].count = 0;
            }
            t[h].count++;
        }
    }
    *mask_out = mask;
    return t;
}

static int validate_hex(bl_ctx *ctx, int nnodes, int nhex, const int *hex)
{
    for (int e = 0; e < nhex; e++)
        for (int i = 0; i < 8; i++)
            if (hex[8 * e + i] < 0 || hex[8 * e + i] >= nnodes)
                return bl_ctx_error(ctx, BL_EINVAL, "scene: hex %d node %d is %d, outside "
                                    "0..%d", e, i + 1, hex[8 * e + i], nnodes - 1);
    return BL_OK;
}

/* Collect exterior faces (count == 1) into s->face / s->face_cell / s->face_part, in the
 * order of the hexes (deterministic). */
static int extract_faces(bl_scene *s, int nhex, const int *hex, const int *hex_cell,
                         const int *hex_part)
{
    size_t mask;
    hslot *t = count_faces(s->ctx, nhex, hex, &mask);
    if (!t && bl_draw_interrupted(s->ctx)) return bl_ctx_check_interrupt(s->ctx, "rendering");
    if (!t) return BL_ENOMEM;
    unsigned char *ext = bl_calloc(s->ctx, (size_t)6 * (size_t)nhex + 1, 1);
    if (!ext) {
        bl_free(s->ctx, t);
        return BL_ENOMEM;
    }
    int nf = 0;
    for (size_t i = 0; i <= mask; i++)
        if (t[i].key[0] != -1 && t[i].count == 1) {
            ext[t[i].face] = 1;
            nf++;
        }
    bl_free(s->ctx, t);
    s->face = bl_malloc(s->ctx, (size_t)4 * (size_t)nf * sizeof *s->face + 1);
    s->face_cell = bl_malloc(s->ctx, (size_t)nf * sizeof *s->face_cell + 1);
    s->face_part = bl_malloc(s->ctx, (size_t)nf * sizeof *s->face_part + 1);
    if (!s->face || !s->face_cell || !s->face_part) {
        bl_free(s->ctx, ext);
        return BL_ENOMEM;
    }
    int j = 0;
    for (int g = 0; g < 6 * nhex; g++) {
        if (!ext[g]) continue;
        int e = g / 6, f = g % 6;
        for (int i = 0; i < 4; i++) s->face[4 * j + i] = hex[8 * e + hex_faces[f][i]];
        s->face_cell[j] = hex_cell ? hex_cell[e] : e;
        s->face_part[j] = hex_part ? hex_part[e] : 0;
        j++;
    }
    s->nfaces = nf;
    bl_free(s->ctx, ext);
    return BL_OK;
}

/* Node -> exterior faces adjacency (CSR), for the feature-angle vertex normals. */
static int build_adjacency(bl_scene *s)
{
    s->adj_start = bl_calloc(s->ctx, (size_t)s->nnodes + 1, sizeof *s->adj_start);
    s->adj = bl_malloc(s->ctx, (size_t)4 * (size_t)s->nfaces * sizeof *s->adj + 1);
    if (!s->adj_start || !s->adj) return BL_ENOMEM;
    for (int i = 0; i < 4 * s->nfaces; i++) s->adj_start[s->face[i] + 1]++;
    for (int n = 0; n < s->nnodes; n++) s->adj_start[n + 1] += s->adj_start[n];
    int *fill = bl_calloc(s->ctx, (size_t)s->nnodes + 1, sizeof *fill);
    if (!fill) return BL_ENOMEM;
    for (int i = 0; i < 4 * s->nfaces; i++) {
        int n = s->face[i];
        s->adj[s->adj_start[n] + fill[n]++] = i / 4;
    }
    bl_free(s->ctx, fill);
    return BL_OK;
}

int bl_scene_new(bl_ctx *ctx, int nnodes, const double *x, int nhex, const int *hex,
                 const int *hex_cell, const int *hex_part, int ncells, bl_scene **out)
{
    *out = NULL;
    if (nnodes < 0 || nhex < 0 || (nnodes > 0 && !x) || (nhex > 0 && !hex))
        return bl_ctx_error(ctx, BL_EINVAL, "scene: bad sizes (%d nodes, %d hexes)", nnodes,
                            nhex);
    int st = validate_hex(ctx, nnodes, nhex, hex);
    if (st) return st;
    bl_scene *s = bl_calloc(ctx, 1, sizeof *s);
    if (!s) return BL_ENOMEM;
    s->ctx = ctx;
    s->noutl = -1;
    s->nnodes = nnodes;
    s->ncells = ncells > 0 ? ncells : nhex;
    s->x = bl_malloc(ctx, (size_t)3 * (size_t)nnodes * sizeof *s->x + 1);
    s->used = bl_calloc(ctx, (size_t)nnodes + 1, 1);
    if (!s->x || !s->used) {
        bl_scene_free(&s);
        return BL_ENOMEM;
    }
    if (nnodes) memcpy(s->x, x, (size_t)3 * (size_t)nnodes * sizeof *s->x);
    st = extract_faces(s, nhex, hex, hex_cell, hex_part);
    if (!st) st = build_adjacency(s);
    if (st) {
        bl_scene_free(&s);
        return st;
    }
    for (int i = 0; i < 4 * s->nfaces; i++) s->used[s->face[i]] = 1;
    *out = s;
    return BL_OK;
}

int bl_scene_add_lines(bl_scene *s, int kind, int n, const int *conn, const int *cell,
                       const int *part)
{
    if (kind != BL_LINE_BEAM && kind != BL_LINE_SPRING)
        return bl_ctx_error(s->ctx, BL_EINVAL, "scene: unknown line kind %d", kind);
    for (int i = 0; i < n; i++) {
        int a = conn[2 * i], b = conn[2 * i + 1];
        if (a < 0 || a >= s->nnodes || b >= s->nnodes || (b < 0 && kind == BL_LINE_BEAM) ||
            b < -1)
            return bl_ctx_error(s->ctx, BL_EINVAL, "scene: %s %d has nodes %d, %d outside "
                                "0..%d", kind ? "spring" : "beam", i, a, b, s->nnodes - 1);
    }
    bl_lines *L = &s->lines[kind];
    int *c2 = bl_realloc(s->ctx, L->conn, (size_t)2 * (size_t)(L->n + n) * sizeof *c2 + 1);
    if (!c2) return BL_ENOMEM;
    L->conn = c2;
    int *ce = bl_realloc(s->ctx, L->cell, (size_t)(L->n + n) * sizeof *ce + 1);
    if (!ce) return BL_ENOMEM;
    L->cell = ce;
    int *pa = bl_realloc(s->ctx, L->part, (size_t)(L->n + n) * sizeof *pa + 1);
    if (!pa) return BL_ENOMEM;
    L->part = pa;
    for (int i = 0; i < n; i++) {
        L->conn[2 * (L->n + i)] = conn[2 * i];
        L->conn[2 * (L->n + i) + 1] = conn[2 * i + 1];
        L->cell[L->n + i] = cell ? cell[i] : -1;
        L->part[L->n + i] = part ? part[i] : 0;
        s->used[conn[2 * i]] = 1;
        if (conn[2 * i + 1] >= 0) s->used[conn[2 * i + 1]] = 1;
    }
    L->n += n;
    return BL_OK;
}

void bl_scene_free(bl_scene **sp)
{
    if (!sp || !*sp) return;
    bl_scene *s = *sp;
    bl_ctx *ctx = s->ctx;
    bl_free(ctx, s->x);
    bl_free(ctx, s->used);
    bl_free(ctx, s->face);
    bl_free(ctx, s->face_cell);
    bl_free(ctx, s->face_part);
    bl_free(ctx, s->adj_start);
    bl_free(ctx, s->adj);
    bl_free(ctx, s->outl);
    for (int k = 0; k < 2; k++) {
        bl_free(ctx, s->lines[k].conn);
        bl_free(ctx, s->lines[k].cell);
        bl_free(ctx, s->lines[k].part);
    }
    bl_free(ctx, s);
    *sp = NULL;
}

int bl_scene_nnodes(const bl_scene *s) { return s->nnodes; }
int bl_scene_ncells(const bl_scene *s) { return s->ncells; }
int bl_scene_nfaces(const bl_scene *s) { return s->nfaces; }
int bl_scene_nlines(const bl_scene *s, int kind)
{
    return kind == BL_LINE_BEAM || kind == BL_LINE_SPRING ? s->lines[kind].n : 0;
}

void bl_scene_face(const bl_scene *s, int i, int nodes[4], int *cell)
{
    memcpy(nodes, s->face + 4 * i, 4 * sizeof *nodes);
    if (cell) *cell = s->face_cell[i];
}

static void grow_box(double box[6], const double *x, const double *disp, double scale, int n)
{
    for (int k = 0; k < 3; k++) {
        double v = x[3 * n + k] + (disp ? scale * disp[3 * n + k] : 0);
        if (v < box[k]) box[k] = v;
        if (v > box[k + 3]) box[k + 3] = v;
    }
}

int bl_scene_bbox(const bl_scene *s, const double *disp, double scale, int part, double box[6])
{
    for (int k = 0; k < 3; k++) {
        box[k] = 1e300;
        box[k + 3] = -1e300;
    }
    int any = 0;
    if (part < 0) {
        for (int n = 0; n < s->nnodes; n++)
            if (s->used[n]) {
                grow_box(box, s->x, disp, scale, n);
                any = 1;
            }
    } else {
        for (int f = 0; f < s->nfaces; f++)
            if (s->face_part[f] == part) {
                for (int i = 0; i < 4; i++) grow_box(box, s->x, disp, scale, s->face[4 * f + i]);
                any = 1;
            }
        for (int k = 0; k < 2; k++)
            for (int l = 0; l < s->lines[k].n; l++)
                if (s->lines[k].part[l] == part)
                    for (int i = 0; i < 2; i++)
                        if (s->lines[k].conn[2 * l + i] >= 0) {
                            grow_box(box, s->x, disp, scale, s->lines[k].conn[2 * l + i]);
                            any = 1;
                        }
    }
    if (!any)
        return bl_ctx_error(s->ctx, BL_EINVAL, part < 0 ? "scene: nothing to draw (no hex, "
                            "beam or spring)" : "scene: part %d has no drawn element", part);
    return BL_OK;
}

/* ---- default framing ------------------------------------------------------------------ */

int bl_scene_bbox_flexible(const bl_scene *s, const double *disp, double scale, double box[6])
{
    /* core: the solid's nodes, else the springs' (first node: ground springs), else all */
    unsigned char *core = bl_calloc(s->ctx, (size_t)s->nnodes + 1, 1);
    if (!core) return BL_ENOMEM;
    int ncore = 0;
    for (int i = 0; i < 4 * s->nfaces; i++) ncore += !core[s->face[i]], core[s->face[i]] = 1;
    const bl_lines *sp = &s->lines[BL_LINE_SPRING];
    if (!ncore)
        for (int l = 0; l < sp->n; l++)
            for (int i = 0; i < 2; i++) {
                int n = sp->conn[2 * l + i];
                if (n >= 0 && !core[n]) core[n] = 1, ncore++;
            }
    if (!ncore) {
        bl_free(s->ctx, core);
        return bl_scene_bbox(s, disp, scale, -1, box);
    }
    double ext[4] = {1e300, 1e300, -1e300, -1e300}; /* undeformed x-y extent of the core */
    for (int k = 0; k < 3; k++) box[k] = 1e300, box[k + 3] = -1e300;
    for (int n = 0; n < s->nnodes; n++)
        if (core[n]) {
            ext[0] = fmin(ext[0], s->x[3 * n]), ext[2] = fmax(ext[2], s->x[3 * n]);
            ext[1] = fmin(ext[1], s->x[3 * n + 1]), ext[3] = fmax(ext[3], s->x[3 * n + 1]);
            grow_box(box, s->x, disp, scale, n);
        }
    /* a tolerance of 1e-9 of the extent: nodes on its border (rail ends at x = 0) count */
    double tol = 1e-9 * (fabs(ext[2] - ext[0]) + fabs(ext[3] - ext[1])) + 1e-12;
    for (int n = 0; n < s->nnodes; n++) {
        if (core[n] || !s->used[n]) continue;
        double x = s->x[3 * n], y = s->x[3 * n + 1];
        if (x >= ext[0] - tol && x <= ext[2] + tol && y >= ext[1] - tol && y <= ext[3] + tol)
            grow_box(box, s->x, disp, scale, n);
    }
    bl_free(s->ctx, core);
    return BL_OK;
}

/* ---- outlines ----------------------------------------------------------------------- */

typedef struct eslot {
    int a, b;     /* a < b; a == -1 empty */
    int f1, f2;   /* first two faces (f2 -1) */
    int count;
} eslot;

static uint64_t edge_hash(int a, int b)
{
    uint64_t h = ((uint64_t)(uint32_t)a << 32 | (uint32_t)b) * 0x9E3779B97F4A7C15ull;
    return h ^ (h >> 31);
}

static void face_unit_normal(const bl_scene *s, int f, double n[3])
{
    const int *q = s->face + 4 * f;
    double d1[3], d2[3];
    for (int k = 0; k < 3; k++) {
        d1[k] = s->x[3 * q[2] + k] - s->x[3 * q[0] + k];
        d2[k] = s->x[3 * q[3] + k] - s->x[3 * q[1] + k];
    }
    n[0] = d1[1] * d2[2] - d1[2] * d2[1];
    n[1] = d1[2] * d2[0] - d1[0] * d2[2];
    n[2] = d1[0] * d2[1] - d1[1] * d2[0];
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l > 0)
        for (int k = 0; k < 3; k++) n[k] /= l;
}

static int edge_drawn(const bl_scene *s, const eslot *e)
{
    if (e->count != 2) return 1;
    if (s->face_part[e->f1] != s->face_part[e->f2]) return 1;
    double n1[3], n2[3];
    face_unit_normal(s, e->f1, n1);
    face_unit_normal(s, e->f2, n2);
    return n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2] < 0.866; /* cos 30 deg */
}

int bl_scene_outline_edges(const bl_scene *s, int **edges, int *nout)
{
    *edges = NULL;
    *nout = 0;
    size_t cap = 16;
    while (cap < 8 * (size_t)s->nfaces) cap <<= 1;
    eslot *t = bl_malloc(s->ctx, cap * sizeof *t);
    int *out = bl_malloc(s->ctx, (size_t)8 * (size_t)s->nfaces * sizeof *out + 1);
    if (!t || !out) {
        bl_free(s->ctx, t);
        bl_free(s->ctx, out);
        return BL_ENOMEM;
    }
    size_t mask = cap - 1;
    for (size_t i = 0; i < cap; i++) t[i].a = -1;
    /* pass 1: count the faces of every edge; pass 2: emit in face order (deterministic) */
    for (int pass = 0; pass < 2; pass++)
        for (int f = 0; f < s->nfaces; f++) {
            if ((f & 4095) == 4095 && bl_draw_interrupted(s->ctx)) {
                bl_free(s->ctx, t);
                bl_free(s->ctx, out);
                return bl_ctx_check_interrupt(s->ctx, "rendering");
            }
            for (int i = 0; i < 4; i++) {
                int a = s->face[4 * f + i], b = s->face[4 * f + (i + 1) % 4];
                if (a == b) continue;
                if (a > b) {
                    int tmp = a;
                    a = b;
                    b = tmp;
                }
                size_t h = edge_hash(a, b) & mask;
                while (t[h].a != -1 && !(t[h].a == a && t[h].b == b)) h = (h + 1) & mask;
                eslot *e = &t[h];
                if (pass == 0) {
                    if (e->a == -1) e->a = a, e->b = b, e->f1 = f, e->f2 = -1, e->count = 0;
                    else if (e->count == 1) e->f2 = f;
                    e->count++;
                } else if (e->count > 0) {
                    if (edge_drawn(s, e)) out[2 * *nout] = a, out[2 * *nout + 1] = b, (*nout)++;
                    e->count = 0; /* emitted (or rejected) once */
                }
            }
        }
    bl_free(s->ctx, t);
    *edges = out;
    return BL_OK;
}

int bl_scene_build_outlines(bl_scene *s)
{
    if (s->noutl >= 0) return BL_OK;
    int *e, n;
    int st = bl_scene_outline_edges(s, &e, &n);
    if (st) return st;
    s->outl = e;
    s->noutl = n;
    return BL_OK;
}

int bl_scene_noutlines(bl_scene *s)
{
    return bl_scene_build_outlines(s) ? -1 : s->noutl;
}
