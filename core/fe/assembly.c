/*
 * assembly.c -- symbolic and numeric sparse assembly of K, M, C, f (assembly.h).
 *
 * Symbolic: the node graph (two nodes are adjacent when an element contains both) is built
 * from the node->element incidence with a marker array, O(sum of element node counts
 * squared).  Equations are numbered node-major in node order (dof.c), so for the column of
 * equation j at node a the rows of the upper triangle are exactly the free equations of
 * the adjacent nodes b < a followed by those of a up to j: every column comes out sorted
 * with no triplet sort.  The pattern counts element couplings of all DOF of two adjacent
 * nodes (a spring between two beam nodes leaves explicit zeros in the rotation blocks).
 * Numeric: each element matrix entry (p, q) with code[p] <= code[q] free is added at
 * (row code[p], column code[q]) found by binary search in the column; entries coupling a
 * free row with a prescribed column go to the right-hand side: f_f -= K_fc u_c.
 * Internal (incompatible-mode) equations of hexes kept global (model.h BL_INCOMPAT_GLOBAL,
 * dof.c) come after all node equations: their columns are appended after the node columns
 * (rows: the element's free node equations, then its own internal ones), and such a hex
 * is assembled from its uncondensed 33x33 K and M (bl_hex8_matrices_uncondensed: Wilson
 * et al. 1973 modes as CalculiX C3D8I, with ccx's bubble mass).  Loads never act on the
 * internal rows (no gravity on the bubbles), so static solutions equal the condensed ones.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "element.h"
#include "element_kind.h"
#include "progress.h"

void bl_assembly_free(bl_assembly **pa)
{
    if (!pa || !*pa) return;
    bl_assembly *a = *pa;
    bl_ctx *c = a->ctx;
    cholmod_free_sparse(&a->K, &a->cc);
    cholmod_free_sparse(&a->M, &a->cc);
    cholmod_free_sparse(&a->C, &a->cc);
    cholmod_finish(&a->cc);
    bl_dof_free(c, &a->dof);
    bl_free(c, a->f);
    bl_free(c, a->fc);
    bl_free(c, a->colp);
    bl_free(c, a->rowi);
    bl_free(c, a->couple);
    bl_free(c, a);
    *pa = NULL;
}

int bl_assembly_element_dofs(const bl_assembly *a, int el, int *code, int *node6)
{
    const bl_element *e = &a->model->el[el];
    const bl_dofmap *d = a->dof;
    int per = bl_element_kinds[e->type].dof_per_node, nd = 0;
    for (int j = 0; j < e->nn; j++)
        for (int k = 0; k < per; k++) {
            int n6 = 6 * e->n[j] + k, eq = d->eq[n6];
            code[nd] = eq >= 0 ? eq : -(d->ceq[n6] + 1);
            node6[nd++] = n6;
        }
    return nd;
}

/* Gather the coordinates of element e's nodes into X[nn][3]. */
static void gather_x(const bl_model *m, const bl_element *e, double *X)
{
    for (int j = 0; j < e->nn; j++) memcpy(X + 3 * j, m->x + 3 * e->n[j], 3 * sizeof(double));
}

int bl_assembly_element_matrices(const bl_assembly *a, int el, double *K, double *M,
                                 double *C, int *nd)
{
    const bl_model *m = a->model;
    const bl_element *e = &m->el[el];
    bl_ctx *ctx = a->ctx;
    double X[24], Kl[576], Ml[576];
    int st = BL_OK, n = 0;
    gather_x(m, e, X);
    double *Kp = K || C ? Kl : NULL, *Mp = M || C ? Ml : NULL;
    const bl_element_kind *kind = bl_element_kind_of(e->type);
    if (!kind) return bl_ctx_error(ctx, BL_EINVAL, "element %d: unknown type %d", e->id, e->type);
    n = e->nn * kind->dof_per_node;
    /* an element with its own damping writes C; the others get Rayleigh damping below */
    st = kind->matrices(ctx, m, e, X, Kp, Mp, kind->own_damping ? C : NULL);
    if (st) return bl_ctx_wrap(ctx, "element %d: ", e->id);
    size_t sz = (size_t)(n * n) * sizeof(double);
    if (K) memcpy(K, Kl, sz);
    if (M) memcpy(M, Ml, sz);
    if (C && !kind->own_damping) {
        double al = 0, be = 0;
        if (e->mat >= 0) {
            al = m->mat[e->mat].alpha;
            be = m->mat[e->mat].beta;
        }
        for (int i = 0; i < n * n; i++) C[i] = al * Ml[i] + be * Kl[i];
    }
    *nd = n;
    return BL_OK;
}

/* Codes and matrices of element el as assembled: the uncondensed 33x33 matrices (24 node
 * DOF, then 9 internal with node6 = -1) for a hex with global internal DOF, otherwise
 * bl_assembly_element_dofs / _matrices.  K, M, C: 1089 entries, any may be NULL. */
int bl_assembly_element_full(const bl_assembly *a, int el, int *code, int *node6, double *K,
                             double *M, double *C, int *nd)
{
    int b = a->dof->el_bub ? a->dof->el_bub[el] : -1;
    bl_assembly_element_dofs(a, el, code, node6);
    if (b < 0) return bl_assembly_element_matrices(a, el, K, M, C, nd);
    const bl_model *m = a->model;
    const bl_element *e = &m->el[el];
    const bl_material *mat = &m->mat[e->mat];
    double X[24];
    gather_x(m, e, X);
    for (int k = 0; k < 9; k++) code[24 + k] = b + k, node6[24 + k] = -1;
    int st = bl_hex8_matrices_uncondensed(a->ctx, X, mat, e->variant, K || C ? K : NULL,
                                          M || C ? M : NULL);
    if (st) return bl_ctx_wrap(a->ctx, "element %d: ", e->id);
    for (int i = 0; C && i < 1089; i++) C[i] = mat->alpha * M[i] + mat->beta * K[i];
    *nd = 33;
    return BL_OK;
}

/* Node -> element incidence in CSR form. */
static int incidence(bl_ctx *c, const bl_model *m, int **pp, int **pe)
{
    int *p = bl_calloc(c, (size_t)m->nnodes + 1, sizeof(int));
    if (!p) return BL_ENOMEM;
    for (int i = 0; i < m->nel; i++)
        for (int j = 0; j < m->el[i].nn; j++) p[m->el[i].n[j] + 1]++;
    for (int i = 0; i < m->nnodes; i++) p[i + 1] += p[i];
    int *e = bl_malloc(c, (size_t)(p[m->nnodes] + 1) * sizeof(int));
    int *fill = bl_malloc(c, (size_t)(m->nnodes + 1) * sizeof(int));
    if (!e || !fill) {
        bl_free(c, p);
        bl_free(c, e);
        bl_free(c, fill);
        return BL_ENOMEM;
    }
    memcpy(fill, p, (size_t)m->nnodes * sizeof(int));
    for (int i = 0; i < m->nel; i++)
        for (int j = 0; j < m->el[i].nn; j++) e[fill[m->el[i].n[j]]++] = i;
    bl_free(c, fill);
    *pp = p;
    *pe = e;
    return BL_OK;
}

/* Sorted neighbours b <= a of node a into nb (marker: mark[b] == a + 1 means seen). */
static int lower_neighbours(const bl_model *m, const int *ip, const int *ie, int a, int *mark,
                            int *nb)
{
    int cnt = 0;
    for (int t = ip[a]; t < ip[a + 1]; t++) {
        const bl_element *e = &m->el[ie[t]];
        for (int j = 0; j < e->nn; j++) {
            int b = e->n[j];
            if (b <= a && mark[b] != a + 1) {
                mark[b] = a + 1;
                nb[cnt++] = b;
            }
        }
    }
    for (int i = 1; i < cnt; i++) { /* insertion sort: short lists */
        int v = nb[i], k = i;
        for (; k > 0 && nb[k - 1] > v; k--) nb[k] = nb[k - 1];
        nb[k] = v;
    }
    return cnt;
}

/* Free node equations of hex e, sorted, into r[24]; returns their count. */
static int hex_node_eqs(const bl_assembly *A, int e, int *r)
{
    const bl_element *el = &A->model->el[e];
    int n = 0;
    for (int j = 0; j < 8; j++)
        for (int k = 0; k < 3; k++) {
            int v = A->dof->eq[6 * el->n[j] + k], t = n++;
            if (v < 0) { n--; continue; }
            for (; t > 0 && r[t - 1] > v; t--) r[t] = r[t - 1];
            r[t] = v;
        }
    return n;
}

/* Columns of the internal equations (after all node columns, dof.c): rows are the free
 * node equations of the owning hex, then its internal equations up to the diagonal.
 * pass 0 counts into *nz, pass 1 fills colp/rowi as well. */
static void internal_pattern(bl_assembly *A, int pass, int64_t *nz)
{
    const bl_dofmap *d = A->dof;
    int r[24];
    for (int e = 0; d->nbub && e < A->model->nel; e++) {
        int b = d->el_bub[e];
        if (b < 0) continue;
        int nr = hex_node_eqs(A, e, r);
        for (int k = 0; k < 9; k++) {
            if (pass) A->colp[b + k] = (int)*nz;
            for (int t = 0; t < nr + k + 1; t++) {
                if (pass) A->rowi[*nz] = t < nr ? r[t] : b + t - nr;
                (*nz)++;
            }
        }
    }
}

/* Two passes over the nodes: count, then fill the column pattern. */
static int build_pattern(bl_assembly *A, const int *ip, const int *ie, int *mark, int *nb)
{
    const bl_model *m = A->model;
    const bl_dofmap *d = A->dof;
    for (int pass = 0; pass < 2; pass++) {
        int64_t nz = 0;
        for (int i = 0; i < m->nnodes; i++) mark[i] = 0;
        for (int a = 0; a < m->nnodes; a++) {
            int cnt = lower_neighbours(m, ip, ie, a, mark, nb);
            for (int k = 0; k < d->ndof[a]; k++) {
                int j = d->eq[6 * a + k];
                if (j < 0) continue;
                if (pass) A->colp[j] = (int)nz;
                for (int t = 0; t < cnt; t++) {
                    int b = nb[t];
                    for (int kk = 0; kk < d->ndof[b]; kk++) {
                        int r = d->eq[6 * b + kk];
                        if (r < 0 || r > j) continue;
                        if (pass) A->rowi[nz] = r;
                        nz++;
                    }
                }
            }
        }
        internal_pattern(A, pass, &nz);
        if (!pass) {
            if (nz > 2147483647LL)
                return bl_ctx_error(A->ctx, BL_ENOMEM, "assembly: %lld nonzeros exceed the "
                                    "32-bit index range", (long long)nz);
            A->nnz = nz;
            A->colp = bl_malloc(A->ctx, (size_t)(d->neq + 1) * sizeof(int));
            A->rowi = bl_malloc(A->ctx, (size_t)(nz + 1) * sizeof(int));
            if (!A->colp || !A->rowi) return BL_ENOMEM;
        } else {
            A->colp[d->neq] = (int)nz;
        }
    }
    return BL_OK;
}

/* (node, hex) pairs for every node shared by beams and hexes (BL_BEAMSOLID_CURL). */
static int build_couplings(bl_assembly *A, const int *ip, const int *ie)
{
    const bl_model *m = A->model;
    const bl_dofmap *d = A->dof;
    if (m->beam_solid != BL_BEAMSOLID_CURL || d->nmixed == 0) return BL_OK;
    int n = 0;
    for (int pass = 0; pass < 2; pass++) {
        n = 0;
        for (int a = 0; a < m->nnodes; a++) {
            if (!d->mixed[a]) continue;
            for (int t = ip[a]; t < ip[a + 1]; t++) {
                if (m->el[ie[t]].type != BL_EL_HEX8) continue;
                if (pass) {
                    A->couple[2 * n] = a;
                    A->couple[2 * n + 1] = ie[t];
                }
                n++;
            }
        }
        if (!pass && !(A->couple = bl_malloc(A->ctx, (size_t)(2 * n + 2) * sizeof(int))))
            return BL_ENOMEM;
    }
    A->ncouple = n;
    return BL_OK;
}

int bl_assembly_coupling_matrix(const bl_assembly *a, int k, int *code, int *node6, double *K)
{
    static const double S[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                   {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    const bl_model *m = a->model;
    int node = a->couple[2 * k];
    const bl_element *e = &m->el[a->couple[2 * k + 1]];
    /* Jacobian at the centre: J_ij = sum_b dN_b/dxi_i x_bj, dN_b/dxi_i = S_bi / 8 */
    double J[3][3] = {{0}}, Ji[3][3], dNx[8][3];
    for (int b = 0; b < 8; b++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) J[i][j] += S[b][i] / 8.0 * m->x[3 * e->n[b] + j];
    double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                 J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                 J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    if (!(det > 0))
        return bl_ctx_error(a->ctx, BL_EINVAL, "element %d (hex8): Jacobian determinant %g at "
                            "the centre", e->id, det);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            Ji[i][j] = (J[i1][j1] * J[i2][j2] - J[i1][j2] * J[i2][j1]) / det; /* adjugate */
        }
    for (int b = 0; b < 8; b++)
        for (int j = 0; j < 3; j++)
            dNx[b][j] = (Ji[j][0] * S[b][0] + Ji[j][1] * S[b][1] + Ji[j][2] * S[b][2]) / 8.0;
    /* B = [I3, -G], G u = 1/2 curl u: (dz/dy - dy/dz, dx/dz - dz/dx, dy/dx - dx/dy) / 2 */
    double B[3][27] = {{0}};
    for (int r = 0; r < 3; r++) B[r][r] = 1.0;
    /* a rotation the user constrained is not free: no coupling for that component */
    unsigned char on[3];
    for (int r = 0; r < 3; r++) on[r] = a->dof->eq[6 * node + 3 + r] >= 0;
    for (int b = 0; b < 8; b++) {
        double *c = &B[0][3 + 3 * b];
        c[2] -= 0.5 * dNx[b][1], c[1] += 0.5 * dNx[b][2];
        c = &B[1][3 + 3 * b];
        c[0] -= 0.5 * dNx[b][2], c[2] += 0.5 * dNx[b][0];
        c = &B[2][3 + 3 * b];
        c[1] -= 0.5 * dNx[b][0], c[0] += 0.5 * dNx[b][1];
    }
    double scale = m->beam_solid_scale > 0 ? m->beam_solid_scale : 1.0;
    double kappa = scale * m->mat[e->mat].E * 8.0 * det; /* scale * E V */
    for (int p = 0; p < 27; p++)
        for (int q = 0; q < 27; q++)
            K[p * 27 + q] = kappa * (on[0] * B[0][p] * B[0][q] + on[1] * B[1][p] * B[1][q] +
                                     on[2] * B[2][p] * B[2][q]);
    const bl_dofmap *d = a->dof;
    for (int p = 0; p < 27; p++) {
        int n6 = p < 3 ? 6 * node + 3 + p : 6 * e->n[(p - 3) / 3] + (p - 3) % 3;
        int eq = d->eq[n6];
        code[p] = eq >= 0 ? eq : -(d->ceq[n6] + 1); /* beam and hex DOF: always present */
        node6[p] = n6;
    }
    return BL_OK;
}

int bl_assembly_new(bl_ctx *ctx, const bl_model *m, bl_assembly **out)
{
    *out = NULL;
    double t0 = bl_time_now();
    bl_assembly *A = bl_calloc(ctx, 1, sizeof *A);
    if (!A) return BL_ENOMEM;
    A->ctx = ctx;
    A->model = m;
    bl_cholmod_hooks();
    cholmod_start(&A->cc);
    A->cc.print = 0;
    A->cc.error_handler = NULL;
    int st = bl_dof_number(ctx, m, &A->dof);
    if (!st && A->dof->neq == 0)
        st = bl_ctx_error(ctx, BL_EINVAL, "assembly: the model has no free DOF (%d nodes, %d "
                          "elements, %d constrained DOF)", m->nnodes, m->nel, A->dof->nc);
    int *ip = NULL, *ie = NULL, *mark = NULL, *nb = NULL;
    if (!st) st = incidence(ctx, m, &ip, &ie);
    if (!st) {
        mark = bl_malloc(ctx, (size_t)(m->nnodes + 1) * sizeof(int));
        int maxinc = 0;
        for (int i = 0; i < m->nnodes; i++)
            if (ip[i + 1] - ip[i] > maxinc) maxinc = ip[i + 1] - ip[i];
        nb = bl_malloc(ctx, (size_t)(8 * maxinc + 1) * sizeof(int));
        if (!mark || !nb) st = BL_ENOMEM;
    }
    if (!st) st = build_pattern(A, ip, ie, mark, nb);
    if (!st) st = build_couplings(A, ip, ie);
    bl_free(ctx, ip);
    bl_free(ctx, ie);
    bl_free(ctx, mark);
    bl_free(ctx, nb);
    if (!st) {
        A->f = bl_calloc(ctx, (size_t)A->dof->neq, sizeof(double));
        A->fc = bl_calloc(ctx, (size_t)A->dof->nc + 1, sizeof(double));
        if (!A->f || !A->fc) st = BL_ENOMEM;
    }
    if (st) {
        bl_assembly_free(&A);
        return st;
    }
    A->revision = m->revision;
    A->t_symbolic = bl_time_now() - t0;
    bl_ctx_stat_set(ctx, "assembly.neq", A->dof->neq);
    bl_ctx_stat_set(ctx, "assembly.nnz", (double)A->nnz);
    *out = A;
    return BL_OK;
}

/* A zeroed matrix with the assembly's pattern. */
static cholmod_sparse *new_matrix(bl_assembly *A)
{
    int n = A->dof->neq;
    cholmod_sparse *S = cholmod_allocate_sparse((size_t)n, (size_t)n, (size_t)A->nnz, 1, 1, 1,
                                                CHOLMOD_REAL, &A->cc);
    if (!S) {
        bl_ctx_error(A->ctx, BL_ENOMEM, "assembly: out of memory for a %d x %d matrix with %lld "
                     "nonzeros", n, n, (long long)A->nnz);
        return NULL;
    }
    memcpy(S->p, A->colp, (size_t)(n + 1) * sizeof(int));
    memcpy(S->i, A->rowi, (size_t)A->nnz * sizeof(int));
    memset(S->x, 0, (size_t)A->nnz * sizeof(double));
    return S;
}

/* Add the upper part of the element matrices E[0..nm) (nd x nd) into S[0..nm) (same
 * pattern).  The element's free DOF are sorted by equation once; in each column the rows
 * are then found by one forward scan of the column (both lists sorted), which is
 * sequential in memory and shared by all nm matrices. */
static void scatter(const bl_assembly *A, int nm, cholmod_sparse *const *S,
                    const double *const *E, const int *code, int nd)
{
    int ord[33], nf = 0;
    for (int p = 0; p < nd; p++) {
        if (code[p] < 0) continue;
        int k = nf++;
        for (; k > 0 && code[ord[k - 1]] > code[p]; k--) ord[k] = ord[k - 1];
        ord[k] = p;
    }
    double *x[3];
    for (int t = 0; t < nm; t++) x[t] = S[t]->x;
    for (int jq = 0; jq < nf; jq++) {
        int q = ord[jq], col = code[q];
        int pos = A->colp[col], end = A->colp[col + 1];
        for (int jp = 0; jp <= jq; jp++) {
            int p = ord[jp], row = code[p];
            while (pos < end && A->rowi[pos] < row) pos++;
            if (pos >= end) break; /* cannot happen with a consistent pattern */
            for (int t = 0; t < nm; t++) x[t][pos] += E[t][p * nd + q];
        }
    }
}

/* Right-hand side contributions of one element: consistent gravity M_e a (a = g on the
 * translations) and -K_fc u_c of prescribed displacements. */
static void element_rhs(bl_assembly *A, const int *code, const int *node6, int nd,
                        const double *Ke, const double *Me)
{
    const bl_model *m = A->model;
    const bl_dofmap *d = A->dof;
    double acc[33], uc[33]; /* up to 33 local DOF (hex with internal DOF) */
    int grav = 0, pres = 0;
    for (int p = 0; p < nd; p++) {
        int k = node6[p] % 6; /* node6 < 0: internal DOF, no gravity */
        acc[p] = node6[p] >= 0 && k < 3 ? m->gravity[k] : 0.0;
        grav |= acc[p] != 0.0;
        uc[p] = code[p] < 0 ? d->c_val[-code[p] - 1] : 0.0;
        pres |= uc[p] != 0.0;
    }
    for (int p = 0; p < nd; p++) {
        double s = 0;
        if (grav && Me && node6[p] >= 0) /* no load on internal DOF (condensation exact) */
            for (int q = 0; q < nd; q++) s += Me[p * nd + q] * acc[q];
        if (code[p] >= 0) {
            if (pres && Ke)
                for (int q = 0; q < nd; q++) s -= Ke[p * nd + q] * uc[q];
            A->f[code[p]] += s;
        } else {
            A->fc[-code[p] - 1] += s;
        }
    }
}

/* Nodal loads into f / fc; a load on a DOF the node does not carry is an error. */
static int nodal_loads(bl_assembly *A)
{
    const bl_model *m = A->model;
    const bl_dofmap *d = A->dof;
    for (int i = 0; i < m->nnodes; i++)
        for (int k = 0; k < 6; k++) {
            double v = m->load[6 * i + k];
            if (v == 0.0) continue;
            int eq = d->eq[6 * i + k], c = d->ceq[6 * i + k];
            if (eq >= 0) A->f[eq] += v;
            else if (c >= 0) A->fc[c] += v;
            else
                return bl_ctx_error(A->ctx, BL_EINVAL, "load %s = %g on node %d at (%g, %g, "
                                    "%g): the node %s", bl_model_dof_name(k), v, m->node_id[i],
                                    m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2],
                                    d->ndof[i] ? "has no rotational DOF (no beam)"
                                               : "belongs to no element");
        }
    return BL_OK;
}

static int any_prescribed(const bl_dofmap *d)
{
    for (int c = 0; c < d->nc; c++)
        if (d->c_val[c] != 0.0) return 1;
    return 0;
}

/* Beam-solid rotation couplings into K (doK) and the prescribed-displacement RHS (pres). */
static int couplings(bl_assembly *A, int doK, int pres)
{
    int cc[27], c6[27];
    double Kb[729];
    const double *Kp = Kb;
    for (int k = 0; k < A->ncouple; k++) {
        int st = bl_assembly_coupling_matrix(A, k, cc, c6, Kb);
        if (st) return st;
        if (doK) scatter(A, 1, &A->K, &Kp, cc, 27);
        if (pres) element_rhs(A, cc, c6, 27, Kb, NULL);
    }
    return BL_OK;
}

int bl_assembly_build(bl_assembly *A, unsigned what)
{
    const bl_model *m = A->model;
    bl_ctx *ctx = A->ctx;
    double t0 = bl_time_now();
    if (m->nnodes != A->dof->nnodes)
        return bl_ctx_error(ctx, BL_ESTATE, "assembly: the model changed (%d nodes, numbered "
                            "%d); create a new assembly", m->nnodes, A->dof->nnodes);
    cholmod_sparse **mats[3] = {&A->K, &A->M, &A->C};
    for (int t = 0; t < 3; t++) {
        if (!(what & (1u << t))) continue;
        if (!*mats[t] && !(*mats[t] = new_matrix(A))) return BL_ENOMEM;
        memset((*mats[t])->x, 0, (size_t)A->nnz * sizeof(double));
    }
    int doF = (what & BL_ASM_F) != 0;
    int grav = m->gravity[0] != 0 || m->gravity[1] != 0 || m->gravity[2] != 0;
    int pres = doF && any_prescribed(A->dof);
    if (doF) {
        int st = bl_assembly_check_loads(A);
        if (st) return st;
        memset(A->f, 0, (size_t)A->dof->neq * sizeof(double));
        memset(A->fc, 0, (size_t)(A->dof->nc + 1) * sizeof(double));
        st = nodal_loads(A);
        if (st) return st;
    }
    int needK = (what & (BL_ASM_K | BL_ASM_C)) || pres;
    int needM = (what & (BL_ASM_M | BL_ASM_C)) || (doF && grav);
    double Ke[1089], Me[1089], Ce[1089];
    int code[33], node6[33], nd;
    bl_progress pg;
    bl_progress_begin(&pg, ctx, NULL, "assembly", m->nel, "elements");
    for (int e = 0; e < m->nel; e++) {
        if ((e & 4095) == 4095 && bl_progress_update(&pg, e)) {
            bl_progress_end(&pg);
            return BL_EINTR;
        }
        int st = bl_assembly_element_full(A, e, code, node6, needK ? Ke : NULL, needM ? Me : NULL,
                                   (what & BL_ASM_C) ? Ce : NULL, &nd);
        if (!st) {   /* a NaN or infinity is reported here, by element (assembly_check.c) */
            int nn2 = nd * nd;
            if (needK && !bl_assembly_finite(Ke, nn2))
                st = bl_assembly_nonfinite_element(A, e, "stiffness");
            else if (needM && !bl_assembly_finite(Me, nn2))
                st = bl_assembly_nonfinite_element(A, e, "mass");
            else if ((what & BL_ASM_C) && !bl_assembly_finite(Ce, nn2))
                st = bl_assembly_nonfinite_element(A, e, "damping");
        }
        if (st) {
            bl_progress_end(&pg);
            return st;
        }
        cholmod_sparse *S[3];
        const double *Ep[3];
        int nm = 0;
        if (what & BL_ASM_K) S[nm] = A->K, Ep[nm++] = Ke;
        if (what & BL_ASM_M) S[nm] = A->M, Ep[nm++] = Me;
        if (what & BL_ASM_C) S[nm] = A->C, Ep[nm++] = Ce;
        if (nm) scatter(A, nm, S, Ep, code, nd);
        if (doF && (grav || pres)) element_rhs(A, code, node6, nd, needK ? Ke : NULL,
                                               needM ? Me : NULL);
    }
    bl_progress_update(&pg, m->nel);
    bl_progress_end(&pg);
    if (what & BL_ASM_K || pres) {
        int st = couplings(A, (what & BL_ASM_K) != 0, pres);
        if (st) return st;
    }
    A->revision = m->revision;
    A->t_numeric = bl_time_now() - t0;
    bl_ctx_stat_set(ctx, "assembly.t_numeric", A->t_numeric);
    return BL_OK;
}

void bl_assembly_symv(const cholmod_sparse *S, const double *x, double *y)
{
    const int *p = S->p, *i = S->i;
    const double *v = S->x;
    size_t n = S->ncol;
    memset(y, 0, n * sizeof(double));
    for (size_t j = 0; j < n; j++)
        for (int t = p[j]; t < p[j + 1]; t++) {
            size_t r = (size_t)i[t];
            y[r] += v[t] * x[j];
            if (r != j) y[j] += v[t] * x[r];
        }
}
