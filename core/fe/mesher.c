/*
 * mesher.c -- structured mesher (mesher.h): graded hexahedral blocks mapped trilinearly
 * from 8 corners, beams along polylines, springs, point masses; coincident nodes are
 * merged on creation through a spatial hash of all model nodes.
 *
 * Spatial hash: cubic cells of size h = 2 tol; a point within tol of x lies in x's cell or
 * one of its 26 neighbours, so a lookup inspects 27 buckets (chained, O(1) expected).  The
 * hash covers nodes [0, hashed) and catches up lazily with nodes added by other code; it is
 * rebuilt when merge_tol changes or the table gets half full (amortised O(n)).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "mesher.h"
#include "select.h"

struct bl_nodehash {
    double h;            /* cell size [m] */
    double tol;          /* tolerance the hash was built for */
    int nb;              /* number of buckets (power of two) */
    int *head;           /* nb bucket heads (-1 = empty) */
    int *next;           /* per node: next node in the same bucket */
    int cap;             /* capacity of next */
    int hashed;          /* nodes [0, hashed) are in the table */
};

void bl_nodehash_free(bl_ctx *ctx, bl_nodehash **ph)
{
    if (!ph || !*ph) return;
    bl_free(ctx, (*ph)->head);
    bl_free(ctx, (*ph)->next);
    bl_free(ctx, *ph);
    *ph = NULL;
}

static int64_t cell_of(double v, double h)
{
    double c = floor(v / h);
    if (c > 4e18) c = 4e18;
    if (c < -4e18) c = -4e18;
    return (int64_t)c;
}

/* 64-bit mix of a cell's integer coordinates (splitmix64 finaliser). */
static uint32_t bucket_of(int64_t i, int64_t j, int64_t k, int nb)
{
    uint64_t z = (uint64_t)i * 0x9E3779B97F4A7C15ull ^ (uint64_t)j * 0xC2B2AE3D27D4EB4Full ^
                 (uint64_t)k * 0x165667B19E3779F9ull;
    z ^= z >> 30;
    z *= 0xBF58476D1CE4E5B9ull;
    z ^= z >> 27;
    z *= 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (uint32_t)(z & (uint64_t)(nb - 1));
}

static void hash_insert(bl_nodehash *H, const double *x, int i)
{
    uint32_t b = bucket_of(cell_of(x[0], H->h), cell_of(x[1], H->h), cell_of(x[2], H->h), H->nb);
    H->next[i] = H->head[b];
    H->head[b] = i;
}

/* (Re)build the table for m->merge_tol with room for `need` nodes. */
static int hash_rebuild(bl_model *m, int need)
{
    bl_ctx *c = m->ctx;
    bl_nodehash *H = m->hash;
    if (!H) {
        H = m->hash = bl_calloc(c, 1, sizeof *H);
        m->hash_free = bl_nodehash_free;
        if (!H) return BL_ENOMEM;
    }
    int nb = 1024;
    while (nb < 2 * need) nb *= 2;
    bl_free(c, H->head);
    bl_free(c, H->next);
    H->head = bl_malloc(c, (size_t)nb * sizeof(int));
    H->cap = nb / 2;
    H->next = bl_malloc(c, (size_t)H->cap * sizeof(int));
    if (!H->head || !H->next) {
        bl_nodehash_free(c, &m->hash);
        return BL_ENOMEM;
    }
    H->nb = nb;
    H->tol = m->merge_tol;
    H->h = 2.0 * (m->merge_tol > 0 ? m->merge_tol : 1e-12);
    for (int b = 0; b < nb; b++) H->head[b] = -1;
    for (int i = 0; i < m->nnodes; i++) hash_insert(H, m->x + 3 * i, i);
    H->hashed = m->nnodes;
    return BL_OK;
}

/* Bring the hash up to date with the model's nodes. */
static int hash_sync(bl_model *m, int extra)
{
    bl_nodehash *H = m->hash;
    int need = m->nnodes + extra;
    if (!H || H->tol != m->merge_tol || need > H->cap || H->hashed > m->nnodes)
        return hash_rebuild(m, need);
    for (int i = H->hashed; i < m->nnodes; i++) hash_insert(H, m->x + 3 * i, i);
    H->hashed = m->nnodes;
    return BL_OK;
}

/* Nearest node within tol of x among the hashed ones (the hash must be in sync and built
 * with cell size >= tol, which holds for tol <= merge_tol). */
static int hash_find(const bl_model *m, const double x[3], double tol)
{
    const bl_nodehash *H = m->hash;
    int64_t ci = cell_of(x[0], H->h), cj = cell_of(x[1], H->h), ck = cell_of(x[2], H->h);
    int best = -1;
    double bd = tol * tol;
    for (int di = -1; di <= 1; di++)
        for (int dj = -1; dj <= 1; dj++)
            for (int dk = -1; dk <= 1; dk++) {
                uint32_t b = bucket_of(ci + di, cj + dj, ck + dk, H->nb);
                for (int i = H->head[b]; i >= 0; i = H->next[i]) {
                    const double *y = m->x + 3 * i;
                    double d0 = y[0] - x[0], d1 = y[1] - x[1], d2 = y[2] - x[2];
                    double d = d0 * d0 + d1 * d1 + d2 * d2;
                    if (d <= bd && (best < 0 || d < bd || i < best)) {
                        best = i;
                        bd = d;
                    }
                }
            }
    return best;
}

int bl_mesh_find_node(bl_model *m, const double x[3], double tol)
{
    if (tol > m->merge_tol) { /* wider than the hash cells: linear scan */
        int best = -1;
        double bd = tol * tol;
        for (int i = 0; i < m->nnodes; i++) {
            const double *y = m->x + 3 * i;
            double d = (y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) +
                       (y[2] - x[2]) * (y[2] - x[2]);
            if (d <= bd) {
                best = i;
                bd = d;
            }
        }
        return best;
    }
    if (hash_sync(m, 0)) return -1;
    return hash_find(m, x, tol);
}

int bl_mesh_node(bl_model *m, const double x[3])
{
    if (m->merge_tol < 0) return bl_model_add_node(m, x, 0); /* merging disabled */
    int st = hash_sync(m, 1);
    if (st) return st;
    int i = hash_find(m, x, m->merge_tol);
    if (i >= 0) return i;
    i = bl_model_add_node(m, x, 0);
    if (i < 0) return i;
    hash_insert(m->hash, m->x + 3 * i, i);
    m->hash->hashed = m->nnodes;
    return i;
}

void bl_mesh_grading(int n, double ratio, double *t)
{
    if (!(ratio > 0) || n < 2 || fabs(ratio - 1.0) < 1e-12) {
        for (int i = 0; i <= n; i++) t[i] = (double)i / n;
        return;
    }
    /* sizes s_i = s_0 q^i, q = ratio^(1/(n-1)); t_i = (q^i - 1)/(q^n - 1) */
    double q = pow(ratio, 1.0 / (n - 1)), qn = pow(q, n);
    for (int i = 0; i <= n; i++) t[i] = (pow(q, i) - 1.0) / (qn - 1.0);
    t[n] = 1.0;
}

/* Undo a failed block/beam: new nodes and elements are at the ends of the arrays (merged
 * nodes pre-existed), so truncation restores the model; the hash rebuilds lazily. */
static void rollback(bl_model *m, int nnodes, int nel)
{
    m->nnodes = nnodes;
    m->nel = nel;
    m->id_index_n = -1;
    m->revision++;
}

/* Trilinear map of the unit cube onto the 8 corners (C3D8 order). */
static void trilinear(const double c[8][3], double u, double v, double w, double x[3])
{
    const double N[8] = {(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), u * v * (1 - w),
                         (1 - u) * v * (1 - w),       (1 - u) * (1 - v) * w, u * (1 - v) * w,
                         u * v * w,                   (1 - u) * v * w};
    for (int k = 0; k < 3; k++) {
        x[k] = 0;
        for (int a = 0; a < 8; a++) x[k] += N[a] * c[a][k];
    }
}

static int check_block(bl_model *m, const bl_block_opts *o)
{
    bl_ctx *c = m->ctx;
    for (int d = 0; d < 3; d++) {
        if (o->n[d] < 1 || o->n[d] > 100000)
            return bl_ctx_error(c, BL_EINVAL, "block: n[%d] = %d cells must be 1..100000", d + 1,
                                o->n[d]);
        if (!isfinite(o->ratio[d]) || o->ratio[d] < 0)
            return bl_ctx_error(c, BL_EINVAL, "block: ratio[%d] = %g must be > 0", d + 1,
                                o->ratio[d]);
    }
    for (int a = 0; a < 8; a++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(o->corner[a][k]))
                return bl_ctx_error(c, BL_EINVAL, "block: corner %d is not finite", a + 1);
    if (o->mat < 0 || o->mat >= m->nmat)
        return bl_ctx_error(c, BL_EINVAL, "block: missing material");
    if (o->part < 0 || o->part >= m->npart)
        return bl_ctx_error(c, BL_EINVAL, "block: missing part");
    double n = (double)(o->n[0] + 1) * (o->n[1] + 1) * (o->n[2] + 1);
    if (n > 5e7) return bl_ctx_error(c, BL_EINVAL, "block: %.0f nodes is too many", n);
    return BL_OK;
}

int bl_mesh_block(bl_model *m, const bl_block_opts *o, int *first_el, int **nodes, int *nn)
{
    bl_ctx *c = m->ctx;
    int st = check_block(m, o);
    if (st) return st;
    const int n0 = o->n[0], n1 = o->n[1], n2 = o->n[2];
    const int ng = (n0 + 1) * (n1 + 1) * (n2 + 1), nodes0 = m->nnodes;
    int *g = bl_malloc(c, (size_t)ng * sizeof(int));
    double *t = bl_malloc(c, (size_t)(n0 + n1 + n2 + 3) * sizeof(double));
    if (!g || !t) {
        bl_free(c, g);
        bl_free(c, t);
        return BL_ENOMEM;
    }
    double *t0 = t, *t1 = t + n0 + 1, *t2 = t1 + n1 + 1;
    bl_mesh_grading(n0, o->ratio[0], t0);
    bl_mesh_grading(n1, o->ratio[1], t1);
    bl_mesh_grading(n2, o->ratio[2], t2);
#define G(i, j, k) g[((k) * (n1 + 1) + (j)) * (n0 + 1) + (i)]
    st = m->merge_tol < 0 ? BL_OK : hash_sync(m, ng);
    for (int k = 0; k <= n2 && st >= 0; k++)
        for (int j = 0; j <= n1 && st >= 0; j++)
            for (int i = 0; i <= n0 && st >= 0; i++) {
                double x[3];
                trilinear(o->corner, t0[i], t1[j], t2[k], x);
                st = G(i, j, k) = bl_mesh_node(m, x);
            }
    int e0 = m->nel;
    int variant = o->variant >= 0 ? o->variant : m->part[o->part].hex_variant;
    for (int k = 0; k < n2 && st >= 0; k++)
        for (int j = 0; j < n1 && st >= 0; j++)
            for (int i = 0; i < n0 && st >= 0; i++) {
                bl_element e;
                memset(&e, 0, sizeof e);
                e.type = BL_EL_HEX8;
                e.mat = o->mat;
                e.sec = -1;
                e.part = o->part;
                e.variant = variant;
                e.nn = 8;
                const int n8[8] = {G(i, j, k),         G(i + 1, j, k),         G(i + 1, j + 1, k),
                                   G(i, j + 1, k),     G(i, j, k + 1),         G(i + 1, j, k + 1),
                                   G(i + 1, j + 1, k + 1), G(i, j + 1, k + 1)};
                memcpy(e.n, n8, sizeof n8);
                st = bl_model_add_element(m, &e);
            }
#undef G
    bl_free(c, t);
    if (st < 0) {
        bl_free(c, g);
        rollback(m, nodes0, e0);
        return st;
    }
    if (first_el) *first_el = e0;
    if (nodes) {
        *nn = bl_select_sort_unique(g, ng);
        *nodes = g;
    } else {
        bl_free(c, g);
    }
    return BL_OK;
}

int bl_mesh_beam(bl_model *m, const double *pts, int npts, int nseg, int mat, int sec,
                 int part, int *first_el, int **nodes, int *nn)
{
    bl_ctx *c = m->ctx;
    if (npts < 2) return bl_ctx_error(c, BL_EINVAL, "beam: need at least 2 points, got %d", npts);
    if (nseg < 1 || nseg > 1000000)
        return bl_ctx_error(c, BL_EINVAL, "beam: n = %d elements per segment must be >= 1", nseg);
    if (sec < 0 || sec >= m->nsec) return bl_ctx_error(c, BL_EINVAL, "beam: missing section");
    if (mat < 0 || mat >= m->nmat) return bl_ctx_error(c, BL_EINVAL, "beam: missing material");
    for (int s = 0; s + 1 < npts; s++) {
        const double *a = pts + 3 * s, *b = a + 3;
        double L = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                        (b[2] - a[2]) * (b[2] - a[2]));
        if (!(L > fmax(m->merge_tol, 0.0) * nseg) || !(L > 0) || !isfinite(L))
            return bl_ctx_error(c, BL_EINVAL, "beam: segment %d from (%g, %g, %g) to (%g, %g, "
                                "%g) has zero length (%g m for %d elements)", s + 1, a[0], a[1],
                                a[2], b[0], b[1], b[2], L, nseg);
    }
    int total = (npts - 1) * nseg + 1;
    int *nd = bl_malloc(c, (size_t)total * sizeof(int));
    if (!nd) return BL_ENOMEM;
    int st = BL_OK, k = 0, e0 = m->nel, nodes0 = m->nnodes;
    for (int s = 0; s + 1 < npts && st >= 0; s++) {
        const double *a = pts + 3 * s, *b = pts + 3 * s + 3;
        for (int i = (s == 0 ? 0 : 1); i <= nseg && st >= 0; i++) {
            double x[3], f = (double)i / nseg;
            for (int d = 0; d < 3; d++) x[d] = i == nseg ? b[d] : a[d] + f * (b[d] - a[d]);
            st = nd[k++] = bl_mesh_node(m, x);
        }
    }
    for (int i = 0; i + 1 < k && st >= 0; i++) {
        bl_element e;
        memset(&e, 0, sizeof e);
        e.type = BL_EL_BEAM2;
        e.mat = mat;
        e.sec = sec;
        e.part = part;
        e.nn = 2;
        e.n[0] = nd[i];
        e.n[1] = nd[i + 1];
        st = bl_model_add_element(m, &e);
    }
    if (st < 0) {
        bl_free(c, nd);
        rollback(m, nodes0, e0);
        return st;
    }
    if (first_el) *first_el = e0;
    if (nodes) {
        *nodes = nd;
        *nn = k;
    } else {
        bl_free(c, nd);
    }
    return BL_OK;
}

int bl_mesh_spring(bl_model *m, int a, int b, int dir, double k, double cdamp, int part)
{
    bl_element e;
    memset(&e, 0, sizeof e);
    e.type = BL_EL_SPRING;
    e.mat = e.sec = -1;
    e.part = part;
    e.nn = b < 0 ? 1 : 2;
    e.n[0] = a;
    e.n[1] = b;
    e.dir = dir;
    e.k = k;
    e.c = cdamp;
    return bl_model_add_element(m, &e);
}

int bl_mesh_mass(bl_model *m, int a, double mass, int part)
{
    bl_element e;
    memset(&e, 0, sizeof e);
    e.type = BL_EL_MASS;
    e.mat = e.sec = -1;
    e.part = part;
    e.nn = 1;
    e.n[0] = a;
    e.m = mass;
    return bl_model_add_element(m, &e);
}

/* map[i]: the new index of node i (merged nodes map onto an earlier kept node). */
static int merge_map(bl_model *m, double tol, int *map, int *nkept)
{
    int n = m->nnodes, st;
    double old = m->merge_tol;
    m->merge_tol = tol;
    m->nnodes = 0; /* an empty table sized for n, filled as we go */
    st = hash_rebuild(m, n);
    m->nnodes = n;
    m->merge_tol = old;
    if (st) return st;
    int k = 0;
    for (int i = 0; i < n; i++) {
        int j = hash_find(m, m->x + 3 * i, tol);
        if (j >= 0) {
            map[i] = map[j];
        } else {
            map[i] = k++;
            hash_insert(m->hash, m->x + 3 * i, i);
        }
    }
    bl_nodehash_free(m->ctx, &m->hash); /* built for tol, with gaps: drop it */
    *nkept = k;
    return BL_OK;
}

/* Move node i into slot k (k <= i), or fold it into the kept node k. */
static void merge_node(bl_model *m, int i, int k, int kept)
{
    if (kept) {
        if (k != i) {
            memmove(m->x + 3 * k, m->x + 3 * i, 3 * sizeof(double));
            m->node_id[k] = m->node_id[i];
            m->fixed[k] = m->fixed[i];
            memmove(m->fixval + 6 * k, m->fixval + 6 * i, 6 * sizeof(double));
            memmove(m->load + 6 * k, m->load + 6 * i, 6 * sizeof(double));
        }
        return;
    }
    for (int d = 0; d < 6; d++) {
        if (((m->fixed[i] >> d) & 1) && !((m->fixed[k] >> d) & 1))
            m->fixval[6 * k + d] = m->fixval[6 * i + d];
        m->load[6 * k + d] += m->load[6 * i + d];
    }
    m->fixed[k] |= m->fixed[i];
}

int bl_mesh_merge_nodes(bl_model *m, double tol, int *nmerged)
{
    bl_ctx *c = m->ctx;
    if (nmerged) *nmerged = 0;
    if (!(tol >= 0) || !isfinite(tol))
        return bl_ctx_error(c, BL_EINVAL, "merge: tol = %g must be >= 0", tol);
    int n = m->nnodes, kept;
    int *map = bl_malloc(c, (size_t)(n > 0 ? n : 1) * sizeof(int));
    if (!map) return BL_ENOMEM;
    int st = merge_map(m, tol, map, &kept);
    for (int e = 0; e < m->nel && !st; e++) /* check first: no element may collapse */
        for (int a = 0; a < m->el[e].nn && !st; a++)
            for (int b = 0; b < a; b++)
                if (map[m->el[e].n[a]] == map[m->el[e].n[b]]) {
                    st = bl_ctx_error(c, BL_EINVAL, "merge: tol = %g would join nodes %d and "
                                      "%d of element %d", tol, m->node_id[m->el[e].n[b]],
                                      m->node_id[m->el[e].n[a]], m->el[e].id);
                    break;
                }
    if (st) {
        bl_free(c, map);
        return st;
    }
    for (int i = 0, next = 0; i < n; i++) {
        int is_kept = map[i] == next;
        merge_node(m, i, map[i], is_kept);
        next += is_kept;
    }
    for (int e = 0; e < m->nel; e++)
        for (int a = 0; a < m->el[e].nn; a++) m->el[e].n[a] = map[m->el[e].n[a]];
    for (int s = 0; s < m->nset; s++) {
        if (m->set[s].is_element) continue;
        for (int t = 0; t < m->set[s].n; t++) m->set[s].items[t] = map[m->set[s].items[t]];
        m->set[s].n = bl_select_sort_unique(m->set[s].items, m->set[s].n);
    }
    m->nnodes = kept;
    m->id_index_n = -1;
    m->revision++;
    if (nmerged) *nmerged = n - kept;
    bl_free(c, map);
    return BL_OK;
}
