/*
 * static.c -- linear statics and the under-constraint diagnosis (static.h).
 *
 * Rigid-body count (docs/theory/assembly.md): K is symmetric positive semi-definite; its
 * near-zero eigenvalues (rigid-body modes, mechanisms) are the eigenvalues below a small
 * sigma.  By Sylvester's law of inertia the number of eigenvalues of K below sigma equals
 * the number of negative pivots d_j of any LDL' factorization of K - sigma I (the same
 * principle as the Sturm check of shift-invert eigensolvers; Ericsson & Ruhe 1980).
 * sigma = 1e-12 max_j K_jj separates round-off eigenvalues (~1e-16 ||K||) from elastic ones
 * for conditioning up to 1e12; the count is only run when the Cholesky factorization
 * failed or its diagonal-based condition estimate (cholmod_rcond) is below 1e-12.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "progress.h"
#include "membudget.h"
#include "static.h"

/* Describe free equation j as "node 123 at (x, y, z) (uz)". */
static void describe_eq(const bl_assembly *a, int j, char *buf, size_t n)
{
    const bl_model *m = a->model;
    int node = a->dof->eq_node[j];
    if (node < 0) { /* internal DOF of a hex (model.h BL_INCOMPAT_GLOBAL) */
        int e = bl_dof_internal_element(a->dof, j);
        snprintf(buf, n, "internal (incompatible-mode) DOF %d of element %d",
                 j - (e >= 0 ? a->dof->el_bub[e] : 0) + 1, e >= 0 ? m->el[e].id : -1);
        return;
    }
    snprintf(buf, n, "node %d at (%g, %g, %g) (%s)", m->node_id[node], m->x[3 * node],
             m->x[3 * node + 1], m->x[3 * node + 2], bl_model_dof_name(a->dof->eq_dof[j]));
}

/* Free DOFs with a zero diagonal: no element stiffens them. */
static int zero_rows(bl_assembly *a)
{
    const cholmod_sparse *K = a->K;
    const int *p = K->p, *ri = K->i;
    const double *x = K->x;
    int nz = 0, first = -1;
    for (int j = 0; j < (int)K->ncol; j++) {
        double d = 0;
        int last = p[j + 1] - 1;
        if (last >= p[j] && ri[last] == j) d = x[last]; /* sorted: diagonal is last */
        if (!(d > 0)) {
            if (first < 0) first = j;
            nz++;
        }
    }
    if (!nz) return BL_OK;
    char where[160];
    describe_eq(a, first, where, sizeof where);
    return bl_ctx_error(a->ctx, BL_ESINGULAR,
                        "%d free DOF%s touched by no element stiffness (zero rows of K), "
                        "first at %s; constrain them or connect the node",
                        nz, nz > 1 ? "s" : "", where);
}

int bl_static_count_below(bl_assembly *a, double sigma, int *count, int *col)
{
    cholmod_common *cc = &a->cc;
    int sn = cc->supernodal, fl = cc->final_ll;
    cc->supernodal = CHOLMOD_SIMPLICIAL;
    cc->final_ll = 0;
    cholmod_factor *L = cholmod_analyze(a->K, cc);
    double beta[2] = {-sigma, 0};
    int ok = L && cholmod_factorize_p(a->K, beta, NULL, 0, L, cc);
    cc->supernodal = sn;
    cc->final_ll = fl;
    if (!ok || cc->status < CHOLMOD_OK || L->is_ll) {
        cholmod_free_factor(&L, cc);
        return bl_ctx_error(a->ctx, BL_ESINGULAR, "LDL' factorization of K - sigma I failed "
                            "(CHOLMOD status %d)", cc->status);
    }
    const int *Lp = L->p, *perm = L->Perm;
    const double *Lx = L->x;
    int cnt = 0, first = -1;
    for (size_t j = 0; j < L->n; j++) {
        double d = Lx[Lp[j]];
        if (d < 0 || !isfinite(d)) {
            if (first < 0) first = perm ? perm[j] : (int)j;
            cnt++;
        }
    }
    cholmod_free_factor(&L, cc);
    *count = cnt;
    if (col) *col = first;
    return BL_OK;
}

/* Orthonormalise the b columns of X (n x b, column-major) by two passes of modified
 * Gram-Schmidt; a column that vanishes is replaced by a unit vector. */
static void orthonormalise(double *X, int n, int b)
{
    for (int j = 0; j < b; j++) {
        double *x = X + (size_t)j * n;
        for (int pass = 0; pass < 2; pass++)
            for (int i = 0; i < j; i++) {
                const double *y = X + (size_t)i * n;
                double d = 0;
                for (int k = 0; k < n; k++) d += x[k] * y[k];
                for (int k = 0; k < n; k++) x[k] -= d * y[k];
            }
        double nr = 0;
        for (int k = 0; k < n; k++) nr += x[k] * x[k];
        nr = sqrt(nr);
        if (nr > 0)
            for (int k = 0; k < n; k++) x[k] /= nr;
        else
            x[j % n] = 1.0;
    }
}

/* One subspace-iteration estimate with block size b on the factor L of K + sigma I:
 * X <- (K + sigma I)^-1 X (6 times, orthonormalised), Rayleigh-Ritz with K, count Ritz
 * values below tau; *col = the free equation with the largest amplitude in the
 * near-null Ritz vectors. */
static int subspace_count(bl_assembly *a, cholmod_factor *L, int b, double tau, int *count,
                          int *col)
{
    cholmod_common *cc = &a->cc;
    int n = a->dof->neq, st = BL_OK;
    cholmod_dense *X = cholmod_allocate_dense((size_t)n, (size_t)b, (size_t)n, CHOLMOD_REAL, cc);
    double *H = bl_malloc(a->ctx, (size_t)b * b * sizeof(double) + (size_t)(b + n) * sizeof(double));
    if (!X || !H) {
        cholmod_free_dense(&X, cc);
        bl_free(a->ctx, H);
        return bl_ctx_error(a->ctx, BL_ENOMEM, "rigid-body check: out of memory");
    }
    double *w = H + (size_t)b * b, *y = w + b, *x = X->x;
    uint64_t seed = 0x9E3779B97F4A7C15ull; /* deterministic start */
    for (size_t k = 0; k < (size_t)n * b; k++) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        x[k] = (double)(seed >> 11) / 9007199254740992.0 - 0.5;
    }
    for (int it = 0; it < 6 && !st; it++) {
        orthonormalise(X->x, n, b);
        cholmod_dense *Y = bl_cholmod_solve(CHOLMOD_A, L, X, cc);
        if (!Y) st = bl_ctx_error(a->ctx, BL_ENOMEM, "rigid-body check: solve failed: %s",
                                  bl_cholmod_why(cc));
        cholmod_free_dense(&X, cc);
        X = Y;
    }
    if (!st) {
        x = X->x;
        orthonormalise(x, n, b);
        for (int j = 0; j < b; j++) {
            bl_assembly_symv(a->K, x + (size_t)j * n, y);
            for (int i = 0; i < b; i++) {
                double d = 0;
                for (int k = 0; k < n; k++) d += x[(size_t)i * n + k] * y[k];
                H[(size_t)j * b + i] = d;
            }
        }
        if (LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', b, H, b, w))
            st = bl_ctx_error(a->ctx, BL_ESINGULAR, "rigid-body check: dsyev failed");
    }
    int cnt = 0, best = -1;
    double bamp = -1;
    for (int j = 0; !st && j < b; j++) cnt += w[j] < tau;
    for (int k = 0; !st && cnt && k < n; k++) { /* amplitude over the near-null vectors */
        double s2 = 0;
        for (int j = 0; j < cnt; j++) {
            double v = 0;
            for (int i = 0; i < b; i++) v += x[(size_t)i * n + k] * H[(size_t)j * b + i];
            s2 += v * v;
        }
        if (s2 > bamp * (1 + 1e-9)) bamp = s2, best = k;
    }
    cholmod_free_dense(&X, cc);
    bl_free(a->ctx, H);
    *count = cnt;
    *col = best;
    return st;
}

/* Number of (near-)zero eigenvalues of K by subspace iteration on the supernodal factor of
 * K + sigma I (symbolic analysis of L reused), doubling the block while it is full. */
static int count_rigid(bl_assembly *a, cholmod_factor *L, double dmax, int *count, int *col)
{
    /* shift sigma: (K + sigma I)^-1 amplifies null vectors by 1/sigma over elastic ones by
     * 1/(lambda + sigma); tau separates round-off Ritz values (~1e-16 dmax) from elastic
     * eigenvalues (>= 1e-12 dmax for conditioning up to 1e12).  Cauchy interlacing makes
     * the count exact once the block holds the null space. */
    const double sigma = 1e-10 * dmax, tau = 1e-12 * dmax;
    double beta[2] = {sigma, 0};
    if (!cholmod_factorize_p(a->K, beta, NULL, 0, L, &a->cc) || a->cc.status < CHOLMOD_OK)
        return bl_ctx_error(a->ctx, BL_ENOMEM, "rigid-body check: the factorization of K + "
                            "sigma I failed: %s", bl_cholmod_why(&a->cc));
    if (a->cc.status != CHOLMOD_OK)
        return bl_static_count_below(a, 1e-12 * dmax, count, col); /* should not happen */
    int b = 8, n = a->dof->neq;
    for (;;) {
        if (b > n) b = n;
        int st = subspace_count(a, L, b, tau, count, col);
        if (st || *count < b || b >= n || b >= 512) return st;
        b *= 2;
    }
}

/* Build the BL_ESINGULAR message from the rigid count and a located column. */
static int rigid_error(bl_assembly *a, int nrigid, int col)
{
    char where[160] = "";
    if (col >= 0) describe_eq(a, col, where, sizeof where);
    if (nrigid > 0)
        return bl_ctx_error(a->ctx, BL_ESINGULAR,
                            "the model is under-constrained: %d rigid-body mode%s; free DOFs "
                            "near %s; add supports (model:fix) or springs to ground",
                            nrigid, nrigid > 1 ? "s" : "", where);
    return bl_ctx_error(a->ctx, BL_ESINGULAR, "the stiffness matrix is not positive definite "
                        "at %s", where);
}

/* Memory the factorization will take, checked after the ordering (nnz(L) known) and before
 * the numeric factorization: the factor (its values and about a quarter more for the
 * supernodal indices) and a few vectors of n.  The limit is as for the modal solve
 * (modal_work.c): the memory budget (membudget.h) when the user set one, else all the
 * available memory (a factorization cannot stream). */
static int memory_check(bl_assembly *a, double lnz)
{
    const char *src = NULL;
    double budget = bl_mem_budget(&src), need = 1.25 * 8 * lnz + 8.0 * 8 * a->dof->neq;
    int dflt = src && !strncmp(src, "half", 4);
    if (dflt) budget *= 2;
    if (need <= budget) return BL_OK;
    char b1[32], b2[32];
    bl_mem_format(need, b1, sizeof b1);
    bl_mem_format(budget, b2, sizeof b2);
    return bl_ctx_error(a->ctx, BL_ENOMEM, "static: the factorization of K (%d DOF, %.3g "
                        "nonzeros in the factor) needs about %s but %s %s: use a coarser mesh "
                        "or raise the limit (ballast.options{ memory = } or BALLAST_MEMORY)",
                        a->dof->neq, lnz, b1, dflt ? "the machine has" : "the memory budget is",
                        b2);
}

int bl_static_check(bl_assembly *a, cholmod_factor **Lout, int *nrigid)
{
    if (Lout) *Lout = NULL;
    if (nrigid) *nrigid = 0;
    if (!a->K) return bl_ctx_error(a->ctx, BL_ESTATE, "static check: K is not assembled");
    int st = zero_rows(a);
    if (st) return st;
    cholmod_common *cc = &a->cc;
    cc->supernodal = CHOLMOD_SUPERNODAL;
    cc->final_ll = 1;
    double t0 = bl_time_now();
    cholmod_factor *L = cholmod_analyze(a->K, cc);
    if (!L) return bl_ctx_error(a->ctx, BL_ENOMEM, "static: the ordering of K (%d DOF) failed: "
                                "%s", a->dof->neq, bl_cholmod_why(cc));
    if ((st = memory_check(a, cc->lnz))) {
        cholmod_free_factor(&L, cc);
        return st;
    }
    cholmod_factorize(a->K, L, cc);
    int failed = cc->status == CHOLMOD_NOT_POSDEF;
    if (cc->status < CHOLMOD_OK) {
        cholmod_free_factor(&L, cc);
        return bl_ctx_error(a->ctx, BL_ENOMEM, "static: the factorization of K (%d DOF) "
                            "failed: %s", a->dof->neq, bl_cholmod_why(cc));
    }
    int col = failed && L->minor < L->n ? ((int *)L->Perm)[L->minor] : -1;
    double rc = failed ? 0 : cholmod_rcond(L, cc);
    bl_ctx_stat_set(a->ctx, "static.t_factor", bl_time_now() - t0);
    bl_ctx_stat_set(a->ctx, "static.rcond", rc);
    if (!failed && rc > 1e-12) {
        if (Lout) *Lout = L;
        else cholmod_free_factor(&L, cc);
        return BL_OK;
    }
    double dmax = 0;
    for (int j = 0; j < (int)a->K->ncol; j++) {
        int last = ((int *)a->K->p)[j + 1] - 1;
        double d = ((double *)a->K->x)[last];
        if (d > dmax) dmax = d;
    }
    int cnt = 0, c2 = -1;
    st = count_rigid(a, L, dmax, &cnt, &c2);
    if (st) {
        cholmod_free_factor(&L, cc);
        return st;
    }
    if (nrigid) *nrigid = cnt;
    if (c2 >= 0) col = c2;
    if (cnt == 0 && !failed) { /* ill-conditioned but definite: factor K again, go on */
        if (!cholmod_factorize(a->K, L, cc) || cc->status < CHOLMOD_OK) {
            cholmod_free_factor(&L, cc);
            return bl_ctx_error(a->ctx, BL_ENOMEM, "static: the factorization of K failed: %s",
                                bl_cholmod_why(cc));
        }
        if (Lout) *Lout = L;
        else cholmod_free_factor(&L, cc);
        return BL_OK;
    }
    cholmod_free_factor(&L, cc);
    return rigid_error(a, cnt, col);
}

int bl_static_reactions(bl_assembly *a, const double *u6, double *r6)
{
    const bl_model *m = a->model;
    memset(r6, 0, (size_t)m->nnodes * 6 * sizeof(double));
    double Ke[576], ue[24];
    int code[24], node6[24], nd;
    for (int e = 0; e < m->nel; e++) {
        int nl = bl_assembly_element_dofs(a, e, code, node6), any = 0;
        for (int p = 0; p < nl; p++) any |= code[p] < 0;
        if (!any) continue;
        int st = bl_assembly_element_matrices(a, e, Ke, NULL, NULL, &nd);
        if (st) return st;
        for (int q = 0; q < nd; q++) ue[q] = u6[node6[q]];
        for (int p = 0; p < nd; p++) {
            if (code[p] >= 0) continue;
            double s = 0;
            for (int q = 0; q < nd; q++) s += Ke[p * nd + q] * ue[q];
            r6[node6[p]] += s;
        }
    }
    for (int k = 0; k < a->ncouple; k++) { /* beam-solid rotation couplings */
        double Kc[729];
        int cc[27], c6[27];
        int st = bl_assembly_coupling_matrix(a, k, cc, c6, Kc);
        if (st) return st;
        for (int p = 0; p < 27; p++) {
            if (cc[p] >= 0) continue;
            double s = 0;
            for (int q = 0; q < 27; q++) s += Kc[p * 27 + q] * u6[c6[q]];
            r6[c6[p]] += s;
        }
    }
    const bl_dofmap *d = a->dof;
    for (int c = 0; c < d->nc; c++) r6[6 * d->c_node[c] + d->c_dof[c]] -= a->fc[c];
    return BL_OK;
}

void bl_static_result_free(bl_ctx *ctx, bl_static_result **pr)
{
    if (!pr || !*pr) return;
    bl_free(ctx, (*pr)->u);
    bl_free(ctx, (*pr)->r);
    bl_free(ctx, *pr);
    *pr = NULL;
}

/* Solve with the factor L, check the result, fill r->u. */
static int solve_with(bl_assembly *a, cholmod_factor *L, bl_static_result *r)
{
    cholmod_common *cc = &a->cc;
    int n = a->dof->neq;
    cholmod_dense *b = cholmod_allocate_dense((size_t)n, 1, (size_t)n, CHOLMOD_REAL, cc);
    if (!b) return bl_ctx_error(a->ctx, BL_ENOMEM, "static: out of memory for the load vector");
    memcpy(b->x, a->f, (size_t)n * sizeof(double));
    cholmod_dense *x = bl_cholmod_solve(CHOLMOD_A, L, b, cc);
    cholmod_free_dense(&b, cc);
    if (!x) return bl_ctx_error(a->ctx, BL_ENOMEM, "static: the solve failed: %s",
                                bl_cholmod_why(cc));
    double *u = x->x, *Ku = bl_malloc(a->ctx, (size_t)n * sizeof(double));
    if (!Ku) {
        cholmod_free_dense(&x, cc);
        return BL_ENOMEM;
    }
    bl_assembly_symv(a->K, u, Ku);
    double rn = 0, fn = 0;
    int bad = -1;
    for (int j = 0; j < n; j++) {
        if (!isfinite(u[j]) && bad < 0) bad = j;
        rn += (Ku[j] - a->f[j]) * (Ku[j] - a->f[j]);
        fn += a->f[j] * a->f[j];
    }
    bl_free(a->ctx, Ku);
    r->residual = fn > 0 ? sqrt(rn / fn) : sqrt(rn);
    if (bad >= 0) {
        char where[160];
        describe_eq(a, bad, where, sizeof where);
        cholmod_free_dense(&x, cc);
        return bl_ctx_error(a->ctx, BL_ESINGULAR, "static: non-finite displacement at %s", where);
    }
    bl_dof_expand(a->dof, u, r->u);
    cholmod_free_dense(&x, cc);
    return BL_OK;
}

int bl_static_solve(bl_ctx *ctx, const bl_model *m, bl_static_result **out)
{
    *out = NULL;
    double t0 = bl_time_now();
    bl_assembly *a = NULL;
    int st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_K | BL_ASM_F);
    if (st) {
        bl_assembly_free(&a);
        return st;
    }
    bl_static_result *r = bl_calloc(ctx, 1, sizeof *r);
    if (r) {
        r->nnodes = m->nnodes;
        r->neq = a->dof->neq;
        r->u = bl_calloc(ctx, (size_t)m->nnodes * 6 + 1, sizeof(double));
        r->r = bl_calloc(ctx, (size_t)m->nnodes * 6 + 1, sizeof(double));
    }
    if (!r || !r->u || !r->r) st = BL_ENOMEM;
    double t1 = bl_time_now();
    cholmod_factor *L = NULL;
    bl_progress pg;
    if (!st) {
        char label[64];
        snprintf(label, sizeof label, "factorization (%d DOF)", a->dof->neq);
        bl_progress_begin(&pg, ctx, NULL, label, 1, "factorization");
        st = bl_static_check(a, &L, NULL);
        bl_progress_update(&pg, 1);
        bl_progress_end(&pg);
    }
    double t2 = bl_time_now();
    if (!st) st = solve_with(a, L, r);
    if (!st) st = bl_static_reactions(a, r->u, r->r);
    cholmod_free_factor(&L, &a->cc);
    if (r) {
        r->t_assemble = t1 - t0;
        r->t_factor = t2 - t1;
        r->t_solve = bl_time_now() - t2;
    }
    bl_assembly_free(&a);
    if (st) {
        bl_static_result_free(ctx, &r);
        return st;
    }
    bl_ctx_stat_set(ctx, "static.residual", r->residual);
    *out = r;
    return BL_OK;
}
