/*
 * io_msh.c -- reader for Gmsh .msh 4.1 ASCII files (Gmsh reference manual, section
 * "MSH file format", version 4.1).
 *
 * Sections read: $MeshFormat (must be 4.1, ASCII), $PhysicalNames, $Entities, $Nodes,
 * $Elements; any other section ($NodeData, $Periodic, ...) is skipped up to its $End line
 * and counted in the ctx stat "io.msh_skipped_sections".
 *
 * Elements: 8-node hexahedra (type 5) become BL_EL_HEX8, 2-node lines (type 1)
 * BL_EL_BEAM2.  Gmsh's hexahedron numbering (nodes 0-3 counter-clockwise on the face
 * zeta = -1, 4-7 above them) is the same as Abaqus/CalculiX C3D8, so nodes are taken in
 * file order.  Points, triangles and quadrangles (types 15, 2, 3, 9, 10, 16) are skipped
 * but their nodes go into the node sets of their physical groups (so a physical surface
 * "bottom" becomes the node set "bottom" for boundary conditions); their number goes into
 * the stat "io.msh_skipped_elements".  Other volume and higher-order types are errors.
 * Physical groups: an element's part is the first physical group of its entity; each
 * group also becomes an element set (its hexes and lines) and a node set (all the nodes
 * of its elements, skipped ones included).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "element_kind.h"
#include "io.h"

typedef struct mgroup {
    int dim, tag, part;             /* part: model part index, -1 none yet */
    char name[BL_NAME_MAX];
    int *nodes, nn, cap_n;          /* node indices (duplicates removed by set_put) */
    int *els, ne, cap_e;            /* element indices */
} mgroup;

typedef struct ment {
    int dim, tag, first, nphys;     /* physical tags at phys[first .. first+nphys) */
} ment;

typedef struct mrd {
    bl_model *m;
    bl_ctx *ctx;
    const char *path;
    char *buf, *pos, *end;          /* end: the terminating NUL of buf */
    int line, tline;                /* current line, line of the last token */
    int hex_variant;
    mgroup *grp;
    int ngrp, cap_grp;
    ment *ent;
    int nent, cap_ent;
    int *phys, nphys, cap_phys;
    int *nodemap, nodemap_n;        /* node tag -> model index (dense, -1 absent) */
    int skipped_el, skipped_sec;
    int have_format;
} mrd;

static int merr(mrd *r, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static int merr(mrd *r, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int st = bl_ctx_verror_at(r->ctx, status, r->path, r->tline, fmt, ap);
    va_end(ap);
    return st;
}

/* Next whitespace-separated token (NUL-terminated in place), NULL at end of file. */
static char *tok(mrd *r)
{
    while (*r->pos && isspace((unsigned char)*r->pos)) {
        if (*r->pos == '\n') r->line++;
        r->pos++;
    }
    if (!*r->pos) return NULL;  /* tline stays at the last token's line */
    r->tline = r->line;
    char *s = r->pos;
    while (*r->pos && !isspace((unsigned char)*r->pos)) r->pos++;
    if (*r->pos) {
        if (*r->pos == '\n') r->line++;
        *r->pos++ = 0;
    }
    return s;
}

static int get_int(mrd *r, const char *what, int *v)
{
    char *t = tok(r), *end;
    if (!t) return merr(r, BL_EPARSE, "expected %s, found the end of the file", what);
    errno = 0;
    long x = strtol(t, &end, 10);
    if (*end || errno || x < -2147483647L || x > 2147483647L)
        return merr(r, BL_EPARSE, "expected %s (an integer), found '%.40s'", what, t);
    *v = (int)x;
    return BL_OK;
}

static int get_double(mrd *r, const char *what, double *v)
{
    char *t = tok(r), *end;
    if (!t) return merr(r, BL_EPARSE, "expected %s, found the end of the file", what);
    errno = 0;
    *v = strtod(t, &end);
    if (*end || errno == ERANGE || !isfinite(*v))
        return merr(r, BL_EPARSE, "expected %s (a number), found '%.40s'", what, t);
    return BL_OK;
}

static int expect(mrd *r, const char *want)
{
    char *t = tok(r);
    if (!t || strcmp(t, want))
        return merr(r, BL_EPARSE, "expected %s, found '%.40s'", want, t ? t : "end of file");
    return BL_OK;
}

/* The last token must end its line (msh 4.1 writes one record per line: a node tag, a
 * node's coordinates, an element): otherwise a record with too many values. */
static int line_done(mrd *r, const char *what)
{
    if (r->line != r->tline) return BL_OK;   /* the token's newline was consumed */
    const char *p = r->pos;
    while (*p == ' ' || *p == '\t' || *p == '\r') p++;
    if (!*p || *p == '\n') return BL_OK;
    int n = 0;
    while (p[n] && !isspace((unsigned char)p[n]) && n < 40) n++;
    return merr(r, BL_EPARSE, "%s: expected the end of the line, found '%.*s' (one record per "
                "line in .msh 4.1)", what, n, p);
}

/* A token read for a record that started on line `line` must be on that line; otherwise the
 * record is short: report it at its own line. */
static int same_line(mrd *r, int line)
{
    if (r->tline == line) return 1;
    r->tline = line;
    return 0;
}

static int get_count(mrd *r, const char *what, int *v)
{
    int st = get_int(r, what, v);
    if (!st && *v < 0) return merr(r, BL_EPARSE, "expected %s >= 0, found %d", what, *v);
    return st;
}

/* ---- groups and entities -------------------------------------------------------------- */

static int find_group(mrd *r, int dim, int tag, int create)
{
    for (int i = 0; i < r->ngrp; i++)
        if (r->grp[i].dim == dim && r->grp[i].tag == tag) return i;
    if (!create) return -1;
    if (bl_grow(r->ctx, (void **)&r->grp, &r->cap_grp, r->ngrp + 1, sizeof(mgroup),
                "physical groups")) return -2;
    mgroup *g = &r->grp[r->ngrp];
    memset(g, 0, sizeof *g);
    g->dim = dim;
    g->tag = tag;
    g->part = -1;
    snprintf(g->name, BL_NAME_MAX, "dim%d_%d", dim, tag);
    return r->ngrp++;
}

static int sec_format(mrd *r)
{
    char *v = tok(r);
    int ft, ds, st;
    if (!v || strcmp(v, "4.1"))
        return merr(r, BL_EUNSUP, "$MeshFormat: expected version 4.1, found '%s' (re-save the "
                    "mesh from Gmsh with Mesh.MshFileVersion = 4.1)", v ? v : "end of file");
    if ((st = get_int(r, "the file type", &ft)) || (st = get_int(r, "the data size", &ds)))
        return st;
    if (ft != 0)
        return merr(r, BL_EUNSUP, "$MeshFormat: expected file type 0 (ASCII), found %d (binary "
                    ".msh is not supported; save with Mesh.Binary = 0)", ft);
    r->have_format = 1;
    return expect(r, "$EndMeshFormat");
}

static int sec_physnames(mrd *r)
{
    int n, st;
    if ((st = get_count(r, "the number of physical names", &n))) return st;
    for (int i = 0; i < n; i++) {
        int dim, tag;
        if ((st = get_int(r, "the physical dimension", &dim)) ||
            (st = get_int(r, "the physical tag", &tag)))
            return st;
        /* the name: quoted, may contain blanks; rest of the line */
        while (*r->pos == ' ' || *r->pos == '\t') r->pos++;
        char *s = r->pos, *e = strchr(s, '\n');
        if (!e) e = s + strlen(s);
        char *q1 = memchr(s, '"', (size_t)(e - s)), *q2 = NULL;
        if (q1) q2 = memchr(q1 + 1, '"', (size_t)(e - q1 - 1));
        if (!q1 || !q2)
            return merr(r, BL_EPARSE, "$PhysicalNames: expected a quoted name after '%d %d', "
                        "found '%.*s'", dim, tag, (int)(e - s), s);
        int gi = find_group(r, dim, tag, 1);
        if (gi < 0) return BL_ENOMEM;
        if (q2 - q1 - 1 >= BL_NAME_MAX)
            return merr(r, BL_EPARSE, "$PhysicalNames: name longer than %d characters",
                        BL_NAME_MAX - 1);
        snprintf(r->grp[gi].name, BL_NAME_MAX, "%.*s", (int)(q2 - q1 - 1), q1 + 1);
        r->pos = e;
    }
    return expect(r, "$EndPhysicalNames");
}

static int read_entity(mrd *r, int dim)
{
    int tag, np, st;
    double x;
    if ((st = get_int(r, "the entity tag", &tag))) return st;
    for (int i = 0; i < (dim ? 6 : 3); i++)
        if ((st = get_double(r, dim ? "a bounding-box coordinate" : "a point coordinate", &x)))
            return st;
    if ((st = get_count(r, "the number of physical tags", &np))) return st;
    /* each tag takes at least two characters of the rest of the file: a larger count is a
     * corrupt file, refused before the array is sized by it (fuzz_msh: a count of 2^31 - 1
     * asked for 8 GB) */
    if (np > (r->end - r->pos) / 2)
        return merr(r, BL_EPARSE, "$Entities: %d physical tags announced but the file has only "
                    "%ld bytes left", np, (long)(r->end - r->pos));
    if ((st = bl_grow(r->ctx, (void **)&r->ent, &r->cap_ent, r->nent + 1, sizeof(ment),
                      "entities")) ||
        (st = bl_grow(r->ctx, (void **)&r->phys, &r->cap_phys, r->nphys + np, sizeof(int),
                      "physical tags")))
        return st;
    ment *e = &r->ent[r->nent++];
    e->dim = dim;
    e->tag = tag;
    e->first = r->nphys;
    e->nphys = np;
    for (int i = 0; i < np; i++) {
        int pt;
        if ((st = get_int(r, "a physical tag", &pt))) return st;
        r->phys[r->nphys++] = pt < 0 ? -pt : pt;  /* sign = orientation */
    }
    if (dim) {
        int nb, b;
        if ((st = get_count(r, "the number of bounding entities", &nb))) return st;
        for (int i = 0; i < nb; i++)
            if ((st = get_int(r, "a bounding entity tag", &b))) return st;
    }
    return BL_OK;
}

static int sec_entities(mrd *r)
{
    int n[4], st;
    for (int d = 0; d < 4; d++)
        if ((st = get_count(r, "an entity count", &n[d]))) return st;
    for (int d = 0; d < 4; d++)
        for (int i = 0; i < n[d]; i++)
            if ((st = read_entity(r, d))) return st;
    return expect(r, "$EndEntities");
}

static const ment *find_entity(const mrd *r, int dim, int tag)
{
    for (int i = 0; i < r->nent; i++)
        if (r->ent[i].dim == dim && r->ent[i].tag == tag) return &r->ent[i];
    return NULL;
}

/* ---- nodes ---------------------------------------------------------------------------- */

static int map_node(mrd *r, int tag, int idx)
{
    if (tag <= 0) return merr(r, BL_EPARSE, "$Nodes: expected a positive node tag, found %d", tag);
    if (tag >= r->nodemap_n) {
        int n = r->nodemap_n ? r->nodemap_n : 1024;
        while (n <= tag) n *= 2;
        int *nm = bl_realloc(r->ctx, r->nodemap, (size_t)n * sizeof(int));
        if (!nm) return BL_ENOMEM;
        for (int i = r->nodemap_n; i < n; i++) nm[i] = -1;
        r->nodemap = nm;
        r->nodemap_n = n;
    }
    if (r->nodemap[tag] >= 0) return merr(r, BL_EPARSE, "$Nodes: node %d is defined twice", tag);
    r->nodemap[tag] = idx;
    return BL_OK;
}

/* One node block: n tags (one per line), then n coordinate lines.  *count += n; tags must
 * lie in the header's [lo, hi]. */
static int node_block(mrd *r, int lo, int hi, int *count)
{
    int dim, etag, par, n, st;
    if ((st = get_int(r, "the entity dimension", &dim)) ||
        (st = get_int(r, "the entity tag", &etag)) ||
        (st = get_int(r, "the parametric flag", &par)) ||
        (st = get_count(r, "the number of nodes in the block", &n)) ||
        (st = line_done(r, "$Nodes: block header")))
        return st;
    *count += n;
    int *tags = bl_malloc(r->ctx, (size_t)(n ? n : 1) * sizeof(int));
    if (!tags) return BL_ENOMEM;
    for (int i = 0; i < n && !st; i++) {
        st = get_int(r, "a node tag", &tags[i]);
        if (!st) st = line_done(r, "$Nodes: node tag");
        if (!st && (tags[i] < lo || tags[i] > hi))
            st = merr(r, BL_EPARSE, "$Nodes: node tag %d is outside the range %d..%d the "
                      "section header declares", tags[i], lo, hi);
    }
    for (int i = 0; i < n && !st; i++) {
        double x[3], u;
        int line = -1;
        for (int c = 0; c < 3 && !st; c++) {
            st = get_double(r, "a node coordinate", &x[c]);
            if (!st && c == 0) line = r->tline;
            else if (!st && !same_line(r, line))
                st = merr(r, BL_EPARSE, "$Nodes: node %d: expected 3 coordinates on its line, "
                          "found %d", tags[i], c);
        }
        for (int c = 0; c < (par ? dim : 0) && !st; c++)
            st = get_double(r, "a parametric coordinate", &u);
        if (!st) st = line_done(r, "$Nodes: node coordinates");
        if (st) break;
        if (tags[i] > 0 && tags[i] < r->nodemap_n && r->nodemap[tags[i]] >= 0) {
            st = merr(r, BL_EPARSE, "$Nodes: node %d is defined twice", tags[i]);
            break;
        }
        int idx = bl_model_add_node(r->m, x, tags[i]);
        if (idx < 0) {
            st = idx;
            break;
        }
        st = map_node(r, tags[i], idx);
    }
    bl_free(r->ctx, tags);
    return st;
}

static int sec_nodes(mrd *r)
{
    int nb, nn, lo, hi, st, line, got = 0;
    if ((st = get_count(r, "the number of node blocks", &nb))) return st;
    line = r->tline;
    if ((st = get_count(r, "the number of nodes", &nn)) ||
        (st = get_int(r, "the minimum node tag", &lo)) ||
        (st = get_int(r, "the maximum node tag", &hi)))
        return st;
    for (int b = 0; b < nb; b++)
        if ((st = node_block(r, lo, hi, &got))) return st;
    if (got != nn) {
        r->tline = line;
        return merr(r, BL_EPARSE, "$Nodes: the section header declares %d nodes, its %d "
                    "block(s) hold %d", nn, nb, got);
    }
    return expect(r, "$EndNodes");
}

/* ---- elements ------------------------------------------------------------------------- */

/* Nodes per Gmsh element type (1..31), 0 unknown. */
static int type_nodes(int t)
{
    static const int n[] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1, 8, 20, 15,
                            13, 9, 10, 12, 15, 15, 21, 4, 5, 6, 20, 35, 56};
    return t >= 1 && t <= 31 ? n[t] : 0;
}

static int is_skipped_type(int t)
{
    return t == 15 || t == 2 || t == 3 || t == 9 || t == 10 || t == 16;
}

/* Part for group g (created on first use); material / section by the group's name. */
static int group_part(mrd *r, mgroup *g, int is_beam, int *part, int *mat, int *sec)
{
    bl_model *m = r->m;
    if (g->part < 0) {
        g->part = bl_model_find_part(m, g->name);
        if (g->part < 0 && (g->part = bl_model_add_part(m, g->name, r->hex_variant)) < 0)
            return g->part;
    }
    *part = g->part;
    *mat = bl_model_find_material(m, g->name);
    if (*mat < 0 && m->nmat == 1) *mat = 0;
    if (*mat < 0)
        return merr(r, BL_EINVAL, "physical group '%s' (dimension %d): no material named '%s' "
                    "in the model (the .msh format carries none: give materials = {%s = {E = "
                    "..., nu = ..., rho = ...}} to ballast.import)", g->name, g->dim, g->name,
                    g->name);
    *sec = -1;
    if (is_beam) {
        *sec = bl_model_find_section(m, g->name);
        if (*sec < 0 && m->nsec == 1) *sec = 0;
        if (*sec < 0)
            return merr(r, BL_EINVAL, "physical group '%s' (lines): no beam section named '%s' "
                        "in the model (give sections = {%s = {...}} to ballast.import)",
                        g->name, g->name, g->name);
    }
    return BL_OK;
}

static int group_add(mrd *r, mgroup *g, const int *nodes, int nn, int el)
{
    int st;
    if ((st = bl_grow(r->ctx, (void **)&g->nodes, &g->cap_n, g->nn + nn, sizeof(int),
                      "nodes"))) return st;
    memcpy(g->nodes + g->nn, nodes, (size_t)nn * sizeof(int));
    g->nn += nn;
    if (el >= 0) {
        if ((st = bl_grow(r->ctx, (void **)&g->els, &g->cap_e, g->ne + 1, sizeof(int),
                          "elements"))) return st;
        g->els[g->ne++] = el;
    }
    return BL_OK;
}

/* The groups of an entity: indices into grp (at most 64); an entity without physical
 * groups gets its own "dim<d>_<tag>" group. */
static int entity_groups(mrd *r, int dim, int etag, int *gi, int *ng)
{
    const ment *e = find_entity(r, dim, etag);
    *ng = 0;
    if (!e || !e->nphys) {
        int g = find_group(r, dim, -etag - 1, 1);  /* private key: negative tag */
        if (g < 0) return BL_ENOMEM;
        if (!e || !e->nphys) snprintf(r->grp[g].name, BL_NAME_MAX, "dim%d_entity%d", dim, etag);
        gi[(*ng)++] = g;
        return BL_OK;
    }
    for (int i = 0; i < e->nphys && *ng < 64; i++) {
        int g = find_group(r, dim, r->phys[e->first + i], 1);
        if (g < 0) return BL_ENOMEM;
        gi[(*ng)++] = g;
    }
    return BL_OK;
}

/* The ballast element read for a Gmsh element type (the descriptor table's gmsh_type), or -1. */
static int element_type(int gmsh)
{
    for (int t = 0; t < BL_EL_NTYPES; t++)
        if (gmsh > 0 && bl_element_kinds[t].gmsh_type == gmsh) return t;
    return -1;
}

static int one_element(mrd *r, int type, int nn, const int *gi, int ng)
{
    int tag, ids[8], idx[8], st;
    if ((st = get_int(r, "an element tag", &tag))) return st;
    int line = r->tline;
    for (int i = 0; i < nn; i++) {
        if ((st = get_int(r, "a node tag", &ids[i]))) return st;
        if (!same_line(r, line))
            return merr(r, BL_EPARSE, "$Elements: element %d has %d node(s) on its line, "
                        "element type %d needs %d", tag, i, type, nn);
        idx[i] = ids[i] > 0 && ids[i] < r->nodemap_n ? r->nodemap[ids[i]] : -1;
        if (idx[i] < 0)
            return merr(r, BL_EPARSE, "$Elements: element %d: node %d is not defined in $Nodes",
                        tag, ids[i]);
    }
    if (line_done(r, "$Elements: element")) {
        r->tline = line;
        return merr(r, BL_EPARSE, "$Elements: element %d has more than the %d nodes element "
                    "type %d needs on its line", tag, nn, type);
    }
    int el = -1;
    if (!is_skipped_type(type)) {
        bl_element e;
        memset(&e, 0, sizeof e);
        e.type = element_type(type);
        e.id = tag;
        e.nn = nn;
        e.variant = r->hex_variant;
        memcpy(e.n, idx, (size_t)nn * sizeof(int));
        if ((st = group_part(r, &r->grp[gi[0]], e.type == BL_EL_BEAM2, &e.part, &e.mat,
                             &e.sec)))
            return st;
        if ((el = bl_model_add_element(r->m, &e)) < 0)
            return bl_ctx_wrap(r->ctx, "%s:%d: ", r->path, r->tline);
    } else {
        r->skipped_el++;
    }
    for (int g = 0; g < ng; g++)
        if ((st = group_add(r, &r->grp[gi[g]], idx, nn, el))) return st;
    return BL_OK;
}

static int element_block(mrd *r, int *count)
{
    int dim, etag, type, n, st, gi[64], ng;
    if ((st = get_int(r, "the entity dimension", &dim)) ||
        (st = get_int(r, "the entity tag", &etag)) ||
        (st = get_int(r, "the element type", &type)) ||
        (st = get_count(r, "the number of elements in the block", &n)) ||
        (st = line_done(r, "$Elements: block header")))
        return st;
    *count += n;
    int nn = type_nodes(type);
    if (element_type(type) < 0 && !is_skipped_type(type))
        return merr(r, BL_EUNSUP, "$Elements: element type %d (%d nodes) is not supported: "
                    "ballast imports 8-node hexahedra (type 5) and 2-node lines (type 1); "
                    "points, triangles and quadrangles are skipped", type, nn);
    if ((st = entity_groups(r, dim, etag, gi, &ng))) return st;
    for (int i = 0; i < n; i++)
        if ((st = one_element(r, type, nn, gi, ng))) return st;
    return BL_OK;
}

static int sec_elements(mrd *r)
{
    int nb, ne, lo, hi, st, line, got = 0;
    if ((st = get_count(r, "the number of element blocks", &nb))) return st;
    line = r->tline;
    if ((st = get_count(r, "the number of elements", &ne)) ||
        (st = get_int(r, "the minimum element tag", &lo)) ||
        (st = get_int(r, "the maximum element tag", &hi)))
        return st;
    for (int b = 0; b < nb; b++) {
        if ((st = element_block(r, &got))) return st;
        if (bl_ctx_check_interrupt(r->ctx, "reading .msh")) return BL_EINTR;
    }
    if (got != ne) {
        r->tline = line;
        return merr(r, BL_EPARSE, "$Elements: the section header declares %d elements, its %d "
                    "block(s) hold %d", ne, nb, got);
    }
    return expect(r, "$EndElements");
}

/* ---- driver --------------------------------------------------------------------------- */

static int skip_section(mrd *r, const char *name)
{
    char end[80];
    snprintf(end, sizeof end, "$End%s", name + 1);
    int line = r->tline;
    char *t;
    while ((t = tok(r)))
        if (!strcmp(t, end)) {
            r->skipped_sec++;
            return BL_OK;
        }
    r->tline = line;
    return merr(r, BL_EPARSE, "section %s: expected %s, found the end of the file", name, end);
}

static int put_sets(mrd *r)
{
    for (int i = 0; i < r->ngrp; i++) {
        mgroup *g = &r->grp[i];
        if (!g->nn || (g->tag < 0 && !g->ne)) continue;  /* unnamed surfaces/points */
        int st = bl_model_set_put(r->m, g->name, 0, g->nodes, g->nn);
        if (st >= 0 && g->ne) st = bl_model_set_put(r->m, g->name, 1, g->els, g->ne);
        if (st < 0) return st;
    }
    return BL_OK;
}

static int parse(mrd *r)
{
    char *t;
    int st = BL_OK, any = 0;
    while (!st && (t = tok(r))) {
        if (t[0] != '$')
            return merr(r, BL_EPARSE, "expected a section header ($Nodes, ...), found '%.40s'", t);
        if (!any++ && strcmp(t, "$MeshFormat"))
            return merr(r, BL_EPARSE, "expected $MeshFormat first, found '%.40s'", t);
        if (!strcmp(t, "$MeshFormat")) st = sec_format(r);
        else if (!strcmp(t, "$PhysicalNames")) st = sec_physnames(r);
        else if (!strcmp(t, "$Entities")) st = sec_entities(r);
        else if (!strcmp(t, "$Nodes")) st = sec_nodes(r);
        else if (!strcmp(t, "$Elements")) st = sec_elements(r);
        else if (!strncmp(t, "$End", 4))
            return merr(r, BL_EPARSE, "unexpected %s (no matching section start)", t);
        else {
            char name[64];
            snprintf(name, sizeof name, "%s", t);
            st = skip_section(r, name);
        }
    }
    if (!st && !any) return bl_ctx_error(r->ctx, BL_EPARSE, "%s:1: expected $MeshFormat, found "
                                         "an empty file", r->path);
    return st;
}

int bl_io_read_msh(bl_model *m, const char *path, int hex_variant)
{
    mrd r;
    memset(&r, 0, sizeof r);
    r.m = m;
    r.ctx = m->ctx;
    r.path = path;
    r.line = 1;
    r.hex_variant = hex_variant;
    int st = bl_io_read_text(m->ctx, path, &r.buf);
    if (st) return st;
    r.pos = r.buf;
    r.end = r.buf ? r.buf + strlen(r.buf) : NULL;
    st = parse(&r);
    if (!st) st = put_sets(&r);
    bl_ctx_stat_set(r.ctx, "io.msh_skipped_elements", r.skipped_el);
    bl_ctx_stat_set(r.ctx, "io.msh_skipped_sections", r.skipped_sec);
    for (int i = 0; i < r.ngrp; i++) {
        bl_free(r.ctx, r.grp[i].nodes);
        bl_free(r.ctx, r.grp[i].els);
    }
    bl_free(r.ctx, r.grp);
    bl_free(r.ctx, r.ent);
    bl_free(r.ctx, r.phys);
    bl_free(r.ctx, r.nodemap);
    bl_free(r.ctx, r.buf);
    return st;
}
