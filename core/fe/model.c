/*
 * model.c -- the FE model container (model.h): growable arrays of nodes, elements,
 * materials, sections, parts and named sets; validation of every entity at insertion so
 * that a bad input is reported where it enters (field name, element id, Jacobian) and
 * never reaches a solver; constraints and loads; mass totals.
 *
 * Validation of hexes uses bl_hex8_volume (hex8.c), whose Gauss-point Jacobian check
 * reports inverted or degenerate elements; this file prefixes the element id.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "element.h"
#include "element_kind.h"
#include "model.h"

bl_model *bl_model_new(bl_ctx *ctx)
{
    bl_model *m = bl_calloc(ctx, 1, sizeof *m);
    if (!m) return NULL;
    m->ctx = ctx;
    m->merge_tol = 1e-8;
    m->beam_solid_scale = 1.0;
    m->id_index_n = -1;
    return m;
}

void bl_model_free(bl_model **pm)
{
    if (!pm || !*pm) return;
    bl_model *m = *pm;
    bl_ctx *c = m->ctx;
    bl_free(c, m->x);
    bl_free(c, m->node_id);
    bl_free(c, m->fixed);
    bl_free(c, m->fixval);
    bl_free(c, m->load);
    bl_free(c, m->el);
    bl_free(c, m->mat);
    bl_free(c, m->sec);
    bl_free(c, m->part);
    for (int i = 0; i < m->nset; i++) bl_free(c, m->set[i].items);
    bl_free(c, m->set);
    bl_free(c, m->id_index);
    if (m->hash && m->hash_free) m->hash_free(c, &m->hash);
    bl_free(c, m);
    *pm = NULL;
}

static void touch(bl_model *m)
{
    m->revision++;
}

int bl_model_add_node(bl_model *m, const double x[3], int id)
{
    bl_ctx *c = m->ctx;
    if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
        return bl_ctx_error(c, BL_EINVAL, "node %d: coordinates are not finite", id);
    int n = m->nnodes, cap = m->cap_nodes, st;
    if (n + 1 > cap) {
        int nc = cap;
        if ((st = bl_grow(c, (void **)&m->x, &nc, n + 1, 3 * sizeof(double), "nodes"))) return st;
        nc = cap;
        if ((st = bl_grow(c, (void **)&m->node_id, &nc, n + 1, sizeof(int), "nodes"))) return st;
        nc = cap;
        if ((st = bl_grow(c, (void **)&m->fixed, &nc, n + 1, 1, "nodes"))) return st;
        nc = cap;
        if ((st = bl_grow(c, (void **)&m->fixval, &nc, n + 1, 6 * sizeof(double),
                          "nodes"))) return st;
        nc = cap;
        if ((st = bl_grow(c, (void **)&m->load, &nc, n + 1, 6 * sizeof(double),
                          "nodes"))) return st;
        m->cap_nodes = nc;
    }
    if (id <= 0) id = n ? m->node_id[n - 1] + 1 : 1;
    memcpy(m->x + 3 * n, x, 3 * sizeof(double));
    m->node_id[n] = id;
    m->fixed[n] = 0;
    memset(m->fixval + 6 * n, 0, 6 * sizeof(double));
    memset(m->load + 6 * n, 0, 6 * sizeof(double));
    m->nnodes = n + 1;
    m->id_index_n = -1;
    touch(m);
    return n;
}

/* Copy name into dst, or make "<prefix><n>" when empty. */
static void set_name(char dst[BL_NAME_MAX], const char *name, const char *prefix, int n)
{
    if (name && name[0]) snprintf(dst, BL_NAME_MAX, "%s", name);
    else snprintf(dst, BL_NAME_MAX, "%s%d", prefix, n + 1);
}

static int check_pos(bl_ctx *c, const char *what, const char *name, const char *field,
                     double v, int allow_zero)
{
    if (!isfinite(v) || v < 0 || (!allow_zero && v == 0))
        return bl_ctx_error(c, BL_EINVAL, "%s '%s': %s = %g must be %s", what, name, field, v,
                            allow_zero ? ">= 0" : "> 0");
    return BL_OK;
}

int bl_model_add_material(bl_model *m, const bl_material *mat)
{
    bl_ctx *c = m->ctx;
    bl_material t = *mat;
    set_name(t.name, mat->name, "material", m->nmat);
    int st;
    if ((st = check_pos(c, "material", t.name, "E", t.E, 0))) return st;
    if (!isfinite(t.nu) || t.nu <= -1.0 || t.nu >= 0.5)
        return bl_ctx_error(c, BL_EINVAL,
                            "material '%s': nu = %g must satisfy -1 < nu < 0.5 (0.5 is "
                            "incompressible, not supported by displacement elements)",
                            t.name, t.nu);
    if ((st = check_pos(c, "material", t.name, "rho", t.rho, 1))) return st;
    if ((st = check_pos(c, "material", t.name, "alpha", t.alpha, 1))) return st;
    if ((st = check_pos(c, "material", t.name, "beta", t.beta, 1))) return st;
    if (bl_model_find_material(m, t.name) >= 0)
        return bl_ctx_error(c, BL_EINVAL, "material '%s' already exists", t.name);
    if ((st = bl_grow(c, (void **)&m->mat, &m->cap_mat, m->nmat + 1, sizeof t,
                      "materials"))) return st;
    m->mat[m->nmat] = t;
    touch(m);
    return m->nmat++;
}

int bl_model_add_section(bl_model *m, const bl_section *sec)
{
    bl_ctx *c = m->ctx;
    bl_section t = *sec;
    set_name(t.name, sec->name, "section", m->nsec);
    int st;
    if ((st = check_pos(c, "section", t.name, "A", t.A, 0))) return st;
    if ((st = check_pos(c, "section", t.name, "Iyy", t.Iyy, 0))) return st;
    if ((st = check_pos(c, "section", t.name, "Izz", t.Izz, 0))) return st;
    if ((st = check_pos(c, "section", t.name, "J", t.J, 0))) return st;
    if ((st = check_pos(c, "section", t.name, "ky", t.ky, 1))) return st;
    if ((st = check_pos(c, "section", t.name, "kz", t.kz, 1))) return st;
    for (int i = 0; i < 3; i++)
        if (!isfinite(t.orient[i]))
            return bl_ctx_error(c, BL_EINVAL, "section '%s': orient is not finite", t.name);
    if (bl_model_find_section(m, t.name) >= 0)
        return bl_ctx_error(c, BL_EINVAL, "section '%s' already exists", t.name);
    if ((st = bl_grow(c, (void **)&m->sec, &m->cap_sec, m->nsec + 1, sizeof t,
                      "sections"))) return st;
    m->sec[m->nsec] = t;
    touch(m);
    return m->nsec++;
}

int bl_model_add_part(bl_model *m, const char *name, int hex_variant)
{
    bl_ctx *c = m->ctx;
    if (hex_variant < BL_HEX_FULL || hex_variant > BL_HEX_INCOMPATIBLE_TBW)
        return bl_ctx_error(c, BL_EINVAL, "part '%s': unknown hex variant %d", name ? name : "",
                            hex_variant);
    bl_part p;
    memset(&p, 0, sizeof p);
    set_name(p.name, name, "part", m->npart);
    p.hex_variant = hex_variant;
    if (bl_model_find_part(m, p.name) >= 0)
        return bl_ctx_error(c, BL_EINVAL, "part '%s' already exists", p.name);
    int st;
    if ((st = bl_grow(c, (void **)&m->part, &m->cap_part, m->npart + 1, sizeof p,
                      "parts"))) return st;
    m->part[m->npart] = p;
    touch(m);
    return m->npart++;
}

static const char *type_name(int t)
{
    const bl_element_kind *k = bl_element_kind_of(t);
    return k ? k->name : "?";
}

/* Node count, index range and distinctness of an element's nodes. */
static int check_nodes(const bl_model *m, const bl_element *e, int id)
{
    bl_ctx *c = m->ctx;
    const bl_element_kind *k = bl_element_kind_of(e->type);
    if (!k) return bl_ctx_error(c, BL_EINVAL, "element %d: unknown type %d", id, e->type);
    if (e->nn < k->nn_min || e->nn > k->nn_max)
        return bl_ctx_error(c, BL_EINVAL, "element %d (%s): %d nodes given", id,
                            type_name(e->type), e->nn);
    for (int i = 0; i < e->nn; i++) {
        if (e->n[i] < 0 || e->n[i] >= m->nnodes)
            return bl_ctx_error(c, BL_EINVAL, "element %d (%s): node index %d out of range "
                                "(model has %d nodes)", id, type_name(e->type), e->n[i],
                                m->nnodes);
        for (int j = 0; j < i; j++)
            if (e->n[j] == e->n[i])
                return bl_ctx_error(c, BL_EINVAL, "element %d (%s): node %d appears twice",
                                    id, type_name(e->type), m->node_id[e->n[i]]);
    }
    return BL_OK;
}

/* Material/section references and physical parameters of an element. */
static int check_refs(const bl_model *m, const bl_element *e, int id)
{
    bl_ctx *c = m->ctx;
    const char *tn = type_name(e->type);
    if (e->part < 0 || e->part >= m->npart)
        return bl_ctx_error(c, BL_EINVAL, "element %d (%s): missing part (index %d, model "
                            "has %d parts)", id, tn, e->part, m->npart);
    const bl_element_kind *k = &bl_element_kinds[e->type];
    if (k->needs_material && (e->mat < 0 || e->mat >= m->nmat))
        return bl_ctx_error(c, BL_EINVAL, "element %d (%s): missing material", id, tn);
    if (k->needs_section && (e->sec < 0 || e->sec >= m->nsec))
        return bl_ctx_error(c, BL_EINVAL, "element %d (%s): missing section", id, tn);
    if (e->type == BL_EL_HEX8 && (e->variant < BL_HEX_FULL || e->variant > BL_HEX_INCOMPATIBLE_TBW))
        return bl_ctx_error(c, BL_EINVAL, "element %d (hex8): unknown variant %d", id,
                            e->variant);
    if (e->type == BL_EL_SPRING) {
        if (!isfinite(e->k) || e->k < 0 || !isfinite(e->c) || e->c < 0 ||
            (e->k == 0 && e->c == 0))
            return bl_ctx_error(c, BL_EINVAL, "element %d (spring): k = %g, c = %g (need "
                                "k >= 0, c >= 0, not both zero)", id, e->k, e->c);
        if (e->dir < BL_DIR_X || e->dir > BL_DIR_AXIAL)
            return bl_ctx_error(c, BL_EINVAL, "element %d (spring): unknown direction %d", id,
                                e->dir);
        if (e->dir == BL_DIR_AXIAL && e->nn == 1)
            return bl_ctx_error(c, BL_EINVAL, "element %d (spring): an axial spring needs "
                                "two nodes (to ground give a direction x, y or z)", id);
    }
    if (e->type == BL_EL_MASS && (!isfinite(e->m) || e->m <= 0))
        return bl_ctx_error(c, BL_EINVAL, "element %d (mass): m = %g must be > 0", id, e->m);
    return BL_OK;
}

static double dist3(const double *a, const double *b)
{
    double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

/* Geometry: beam and axial spring length, hex Jacobian (via bl_hex8_volume). */
static int check_geometry(const bl_model *m, const bl_element *e, int id)
{
    bl_ctx *c = m->ctx;
    if (e->type == BL_EL_BEAM2 || (e->type == BL_EL_SPRING && e->dir == BL_DIR_AXIAL)) {
        double L = dist3(m->x + 3 * e->n[0], m->x + 3 * e->n[1]);
        if (L <= 1e-12)
            return bl_ctx_error(c, BL_EINVAL, "element %d (%s): zero length (nodes %d and %d "
                                "coincide at (%g, %g, %g))", id, type_name(e->type),
                                m->node_id[e->n[0]], m->node_id[e->n[1]], m->x[3 * e->n[0]],
                                m->x[3 * e->n[0] + 1], m->x[3 * e->n[0] + 2]);
    }
    if (e->type == BL_EL_HEX8) {
        double X[24], vol;
        for (int i = 0; i < 8; i++) memcpy(X + 3 * i, m->x + 3 * e->n[i], 3 * sizeof(double));
        int st = bl_hex8_volume(c, X, &vol);
        if (st) {
            char old[BL_MSG_MAX];
            snprintf(old, sizeof old, "%s", bl_ctx_message(c));
            return bl_ctx_error(c, st, "element %d (hex8, nodes %d %d %d %d %d %d %d %d): %s",
                                id, m->node_id[e->n[0]], m->node_id[e->n[1]],
                                m->node_id[e->n[2]], m->node_id[e->n[3]], m->node_id[e->n[4]],
                                m->node_id[e->n[5]], m->node_id[e->n[6]], m->node_id[e->n[7]],
                                old);
        }
    }
    return BL_OK;
}

int bl_model_add_element(bl_model *m, const bl_element *e)
{
    int id = e->id > 0 ? e->id : (m->nel ? m->el[m->nel - 1].id + 1 : 1);
    int st;
    if ((st = check_nodes(m, e, id))) return st;
    if ((st = check_refs(m, e, id))) return st;
    if ((st = check_geometry(m, e, id))) return st;
    if ((st = bl_grow(m->ctx, (void **)&m->el, &m->cap_el, m->nel + 1, sizeof *e,
                      "elements"))) return st;
    bl_element *d = &m->el[m->nel];
    *d = *e;
    d->id = id;
    for (int i = e->nn; i < BL_EL_MAX_NODES; i++) d->n[i] = -1;
    if (!bl_element_kinds[e->type].needs_section) d->sec = -1;
    if (!bl_element_kinds[e->type].needs_material) d->mat = -1;
    touch(m);
    return m->nel++;
}

int bl_model_find_material(const bl_model *m, const char *name)
{
    for (int i = 0; i < m->nmat; i++)
        if (strcmp(m->mat[i].name, name) == 0) return i;
    return -1;
}

int bl_model_find_section(const bl_model *m, const char *name)
{
    for (int i = 0; i < m->nsec; i++)
        if (strcmp(m->sec[i].name, name) == 0) return i;
    return -1;
}

int bl_model_find_part(const bl_model *m, const char *name)
{
    for (int i = 0; i < m->npart; i++)
        if (strcmp(m->part[i].name, name) == 0) return i;
    return -1;
}

int bl_model_find_set(const bl_model *m, const char *name, int is_element)
{
    for (int i = 0; i < m->nset; i++)
        if (m->set[i].is_element == (is_element != 0) && strcmp(m->set[i].name, name) == 0)
            return i;
    return -1;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

int bl_model_set_put(bl_model *m, const char *name, int is_element, const int *items, int n)
{
    bl_ctx *c = m->ctx;
    if (!name || !name[0]) return bl_ctx_error(c, BL_EINVAL, "set name is empty");
    if (n < 0) return bl_ctx_error(c, BL_EINVAL, "set '%s': negative count %d", name, n);
    if (strlen(name) >= BL_NAME_MAX)
        return bl_ctx_error(c, BL_EINVAL, "set name '%s' longer than %d", name, BL_NAME_MAX - 1);
    int lim = is_element ? m->nel : m->nnodes;
    for (int i = 0; i < n; i++)
        if (items[i] < 0 || items[i] >= lim)
            return bl_ctx_error(c, BL_EINVAL, "set '%s': %s index %d out of range (0..%d)", name,
                                is_element ? "element" : "node", items[i], lim - 1);
    int *cp = bl_malloc(c, (size_t)(n > 0 ? n : 1) * sizeof(int));
    if (!cp) return BL_ENOMEM;
    if (n > 0) memcpy(cp, items, (size_t)n * sizeof(int));
    qsort(cp, (size_t)n, sizeof(int), cmp_int);
    int u = 0;
    for (int i = 0; i < n; i++)
        if (u == 0 || cp[u - 1] != cp[i]) cp[u++] = cp[i];
    int k = bl_model_find_set(m, name, is_element);
    if (k < 0) {
        int st = bl_grow(c, (void **)&m->set, &m->cap_set, m->nset + 1, sizeof(bl_set), "sets");
        if (st) {
            bl_free(c, cp);
            return st;
        }
        k = m->nset++;
        memset(&m->set[k], 0, sizeof(bl_set));
        snprintf(m->set[k].name, BL_NAME_MAX, "%s", name);
        m->set[k].is_element = is_element != 0;
    }
    bl_free(c, m->set[k].items);
    m->set[k].items = cp;
    m->set[k].n = u;
    m->set[k].cap = n > 0 ? n : 1;
    touch(m);
    return k;
}

/* Sort node indices by user id (a cache; the model is logically unchanged). */
static int build_id_index(bl_model *m)
{
    bl_free(m->ctx, m->id_index);
    m->id_index = bl_malloc(m->ctx, (size_t)(m->nnodes ? m->nnodes : 1) * 2 * sizeof(int));
    if (!m->id_index) return BL_ENOMEM;
    /* pairs (id, index) sorted by id: qsort on int[2] records */
    for (int i = 0; i < m->nnodes; i++) {
        m->id_index[2 * i] = m->node_id[i];
        m->id_index[2 * i + 1] = i;
    }
    qsort(m->id_index, (size_t)m->nnodes, 2 * sizeof(int), cmp_int);
    m->id_index_n = m->nnodes;
    return BL_OK;
}

int bl_model_node_by_id(const bl_model *cm, int id)
{
    bl_model *m = (bl_model *)cm; /* the index is a cache: logically const */
    if (m->id_index_n != m->nnodes && build_id_index(m)) return -1;
    int lo = 0, hi = m->nnodes - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2, v = m->id_index[2 * mid];
        if (v == id) return m->id_index[2 * mid + 1];
        if (v < id) lo = mid + 1;
        else hi = mid - 1;
    }
    return -1;
}

int bl_model_fix(bl_model *m, int node, unsigned mask, const double *values6)
{
    if (node < 0 || node >= m->nnodes)
        return bl_ctx_error(m->ctx, BL_EINVAL, "fix: node index %d out of range", node);
    if (mask & ~0x3fu) return bl_ctx_error(m->ctx, BL_EINVAL, "fix: bad DOF mask 0x%x", mask);
    for (int d = 0; d < 6; d++) {
        if (!(mask & (1u << d))) continue;
        double v = values6 ? values6[d] : 0.0;
        if (!isfinite(v))
            return bl_ctx_error(m->ctx, BL_EINVAL, "fix: node %d: value of DOF %d not finite",
                                m->node_id[node], d);
        m->fixval[6 * node + d] = v;
    }
    m->fixed[node] |= (unsigned char)mask;
    touch(m);
    return BL_OK;
}

int bl_model_add_load(bl_model *m, int node, const double f6[6])
{
    if (node < 0 || node >= m->nnodes)
        return bl_ctx_error(m->ctx, BL_EINVAL, "load: node index %d out of range", node);
    for (int d = 0; d < 6; d++)
        if (!isfinite(f6[d]))
            return bl_ctx_error(m->ctx, BL_EINVAL, "load: node %d: component %d not finite",
                                m->node_id[node], d);
    for (int d = 0; d < 6; d++) m->load[6 * node + d] += f6[d];
    touch(m);
    return BL_OK;
}

void bl_model_node_dofs(const bl_model *m, unsigned char *ndof)
{
    memset(ndof, 0, (size_t)m->nnodes);
    for (int i = 0; i < m->nel; i++) {
        const bl_element *e = &m->el[i];
        unsigned char d = (unsigned char)bl_element_kinds[e->type].dof_per_node;
        for (int j = 0; j < e->nn; j++)
            if (ndof[e->n[j]] < d) ndof[e->n[j]] = d;
    }
}

double bl_model_element_mass(const bl_model *m, int i)
{
    const bl_element *e = &m->el[i];
    switch (e->type) {
    case BL_EL_BEAM2:
        return m->mat[e->mat].rho * m->sec[e->sec].A *
               dist3(m->x + 3 * e->n[0], m->x + 3 * e->n[1]);
    case BL_EL_HEX8: {
        double X[24], vol = 0;
        for (int k = 0; k < 8; k++) memcpy(X + 3 * k, m->x + 3 * e->n[k], 3 * sizeof(double));
        if (bl_hex8_volume(NULL, X, &vol)) return NAN;
        return m->mat[e->mat].rho * vol;
    }
    case BL_EL_MASS: return e->m;
    default: return 0.0;
    }
}

double bl_model_part_mass(const bl_model *m, int part)
{
    double s = 0;
    for (int i = 0; i < m->nel; i++)
        if (part < 0 || m->el[i].part == part) s += bl_model_element_mass(m, i);
    return s;
}

int bl_model_count_type(const bl_model *m, int type)
{
    int n = 0;
    for (int i = 0; i < m->nel; i++) n += m->el[i].type == type;
    return n;
}

const char *bl_model_type_name(int type)
{
    return type_name(type);
}

const char *bl_model_dof_name(int d)
{
    static const char *const names[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
    return d >= 0 && d < 6 ? names[d] : "?";
}

void bl_model_bbox(const bl_model *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = m->nnodes ? INFINITY : 0;
        hi[k] = m->nnodes ? -INFINITY : 0;
    }
    for (int i = 0; i < m->nnodes; i++)
        for (int k = 0; k < 3; k++) {
            double v = m->x[3 * i + k];
            if (v < lo[k]) lo[k] = v;
            if (v > hi[k]) hi[k] = v;
        }
}
