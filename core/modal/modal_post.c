/*
 * modal_post.c -- what is done with a computed modal basis and the FE matrices: true
 * residuals and M-orthogonality error, projection of a damping matrix on the modes, and the
 * static-correction (residual flexibility) enrichment.
 *
 * Enrichment (Dickens, Nakagawa & Wittbrodt, "A critique of mode acceleration and modal
 * truncation augmentation methods", Comput. Struct. 62, 1997; Craig & Kurdila, Fundamentals
 * of Structural Dynamics, 2006, §14.6): the quasi-static response to a unit load f_j that
 * the truncated modes miss is u_j - Phi Phi^T f_j-part; here u_j = (K - sigma M)^{-1} f_j is
 * M-orthogonalized against the modes (u -= Phi Phi^T M u, twice), the set is M-orthonormalized
 * (rank revealing: directions with Gram eigenvalue below 1e-20 of the largest are dropped)
 * and Rayleigh-Ritz on K gives its Ritz values.  For exact eigenvectors phi_i^T K u =
 * lambda_i phi_i^T M u = 0, so the enriched basis' Ritz problem decouples into the modes
 * (unchanged) and the enrichment block alone.
 */
#include "modal_internal.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#define POST_BLK 32

int bl_modal_residuals(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                       bl_modes *m)
{
    return bl_modal_residuals_from(ctx, cc, K, M, m, 0);
}

int bl_modal_residuals_from(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                            cholmod_sparse *M, bl_modes *m, int first)
{
    if (m->rows || (size_t)m->ndof != K->nrow)
        return bl_ctx_error(ctx, BL_EINVAL, "modal residuals: the modes have %d rows%s, K has "
                            "%zu", m->ndof, m->rows ? " (restricted)" : "", K->nrow);
    bl_modal_stats st0;
    bl_modal_work w;
    memset(&st0, 0, sizeof st0);
    bl_modal_work_init(&w, ctx, cc, m->ndof, 0, &st0);
    int n = m->ndof, nc = m->ncols, st = 0;
    double *KX = bl_malloc(ctx, sizeof(double) * (size_t)n * POST_BLK);
    double *MX = bl_malloc(ctx, sizeof(double) * (size_t)n * POST_BLK);
    double *G = bl_malloc(ctx, sizeof(double) * (size_t)(nc > 0 ? nc : 1) * POST_BLK);
    /* columns before `first` keep their residuals and orth_err (measured before, among
     * themselves); the others are measured, with their inner products against all columns */
    double err = first > 0 && isfinite(m->orth_err) ? m->orth_err : 0;
    if (first < 0 || first > nc) first = 0;
    if (!KX || !MX || !G) st = BL_ENOMEM;
    /* the residual's scale ||(K - sigma M) phi|| with the solve's sigma when it lies below
     * every eigenvalue (then = (lambda - sigma) ||M phi|| > 0, also for rigid-body modes at a
     * negative sigma); a sigma inside the set (a band solve) would make the scale vanish
     * for lambda near sigma: ||K phi|| then (no rigid mode lies in a band above fmin > 0) */
    double sg = m->shift;
    for (int j = 0; j < nc; j++)
        if (m->lambda[j] <= sg) sg = 0;
    for (int j0 = first; !st && j0 < nc; j0 += POST_BLK) {
        int k = nc - j0 < POST_BLK ? nc - j0 : POST_BLK;
        const double *P = m->phi + (size_t)j0 * n;
        if ((st = bl_modal_mmul(&w, K, P, KX, k)) || (st = bl_modal_mmul(&w, M, P, MX, k)))
            break;
        for (int j = 0; j < k; j++) {
            double lam = m->lambda[j0 + j], nk = 0, nr = 0;
            const double *kx = KX + (size_t)j * n, *mx = MX + (size_t)j * n;
            for (int i = 0; i < n; i++) {
                double r = kx[i] - lam * mx[i], a = kx[i] - sg * mx[i];
                nk += a * a;   /* ||(K - sigma M) phi||: = ||K phi|| for sigma = 0 */
                nr += r * r;
            }
            m->resid[j0 + j] = nk > 0 ? sqrt(nr / nk) : sqrt(nr);
        }
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nc, k, n, 1.0, m->phi, n, MX, n,
                    0.0, G, nc);
        /* the upper triangle (i <= j) of the symmetric Phi^T M Phi, each pair once: the
         * entries the locking test measures (modal.c lz_true_check), so kept and fresh
         * figures are the same numbers; a lower entry differs from its mirror only by
         * rounding of the two products (~1e-5 of a 1e-13 figure) */
        for (int j = 0; j < k; j++)
            for (int i = 0; i <= j0 + j; i++)
                err = fmax(err, fabs(G[i + (size_t)j * nc] - (i == j0 + j ? 1.0 : 0.0)));
    }
    if (!st) m->orth_err = err;
    bl_free(ctx, KX);
    bl_free(ctx, MX);
    bl_free(ctx, G);
    bl_modal_work_free(&w);
    return st;
}

int bl_modal_damping_project(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *C, bl_modes *m)
{
    if (m->rows || !C || (size_t)m->ndof != C->nrow || C->nrow != C->ncol || C->stype == 0)
        return bl_ctx_error(ctx, BL_EINVAL, "modal damping: C must be a symmetric %dx%d CHOLMOD "
                            "matrix matching the (unrestricted) modes", m->ndof, m->ndof);
    bl_modal_stats st0;
    bl_modal_work w;
    bl_modal_work_init(&w, ctx, cc, m->ndof, 0, &st0);
    int n = m->ndof, nc = m->ncols, st = 0;
    double *CX = bl_malloc(ctx, sizeof(double) * (size_t)n * POST_BLK);
    double *Cm = bl_malloc(ctx, sizeof(double) * (size_t)(nc > 0 ? nc * nc : 1));
    if (!CX || !Cm) st = BL_ENOMEM;
    for (int j0 = 0; !st && j0 < nc; j0 += POST_BLK) {
        int k = nc - j0 < POST_BLK ? nc - j0 : POST_BLK;
        if ((st = bl_modal_mmul(&w, C, m->phi + (size_t)j0 * n, CX, k)) != 0) break;
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nc, k, n, 1.0, m->phi, n, CX, n,
                    0.0, Cm + (size_t)j0 * nc, nc);
    }
    for (int j = 0; !st && j < nc; j++)
        for (int i = 0; i < j; i++) {
            double a = 0.5 * (Cm[i + (size_t)j * nc] + Cm[j + (size_t)i * nc]);
            Cm[i + (size_t)j * nc] = Cm[j + (size_t)i * nc] = a;
        }
    if (!st) st = bl_modes_damping_full(m, Cm);
    bl_free(ctx, CX);
    bl_free(ctx, Cm);
    bl_modal_work_free(&w);
    return st;
}

/* Y -= Phi (Phi^T M Y): one M-orthogonalization pass of k columns against nm modes. */
static int enrich_orth(bl_modal_work *w, const double *Phi, int nm, double *Y, int k, double *H)
{
    int n = w->n, st = bl_modal_mmul(w, w->M, Y, w->Z, k);
    if (st || nm == 0) return st;
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nm, k, n, 1.0, Phi, n, w->Z, n, 0.0, H,
                nm);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, k, nm, -1.0, Phi, n, H, nm, 1.0, Y,
                n);
    return BL_OK;
}

/* Rank-revealing M-orthonormalization of Y (n x k) into Q (n x *ne). */
static int enrich_basis(bl_modal_work *w, const double *Y, int k, double *Q, int *ne)
{
    int n = w->n, st;
    double *G = bl_malloc(w->ctx, sizeof(double) * (size_t)k * k * 2 + sizeof(double) * k);
    if (!G) return BL_ENOMEM;
    double *U = G + (size_t)k * k, *s = U + (size_t)k * k;
    if ((st = bl_modal_gram(w, Y, k, G)) == 0 && bl_modal_symeig_desc(G, k, s, U) != 0)
        st = bl_ctx_error(w->ctx, BL_EDIVERGE, "modal enrich: Gram eigen-decomposition failed");
    *ne = 0;
    for (int i = 0; !st && i < k && s[i] > 1e-20 * s[0] && s[0] > 0; i++) {
        double *q = Q + (size_t)i * n;
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, k, 1.0 / sqrt(s[i]), Y, n, U + (size_t)i * k,
                    1, 0.0, q, 1);
        (*ne)++;
    }
    bl_free(w->ctx, G);
    return st;
}

/* Cholesky QR in the M-inner product (Q ~ orthonormal already) and Rayleigh-Ritz on K. */
static int enrich_rr(bl_modal_work *w, cholmod_sparse *K, double *Q, int ne, double *mu)
{
    int n = w->n, st;
    double *G = bl_malloc(w->ctx, sizeof(double) * (size_t)ne * ne * 2);
    double *T = bl_malloc(w->ctx, sizeof(double) * (size_t)n * ne);
    if (!G || !T) {
        st = BL_ENOMEM;
        goto out;
    }
    double *U = G + (size_t)ne * ne;
    if ((st = bl_modal_gram(w, Q, ne, G)) != 0) goto out;
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', ne, G, ne) != 0) {
        st = bl_ctx_error(w->ctx, BL_EDIVERGE, "modal enrich: Cholesky QR failed");
        goto out;
    }
    cblas_dtrsm(CblasColMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, n, ne, 1.0, G,
                ne, Q, n);
    if ((st = bl_modal_mmul(w, K, Q, T, ne)) != 0) goto out;
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, ne, ne, n, 1.0, Q, n, T, n, 0.0, G, ne);
    for (int j = 0; j < ne; j++)
        for (int i = 0; i < j; i++)
            G[i + (size_t)j * ne] = G[j + (size_t)i * ne] =
                0.5 * (G[i + (size_t)j * ne] + G[j + (size_t)i * ne]);
    if (bl_modal_symeig(G, ne, mu, U) != 0) {
        st = bl_ctx_error(w->ctx, BL_EDIVERGE, "modal enrich: Rayleigh-Ritz dsyevr failed");
        goto out;
    }
    memcpy(T, Q, sizeof(double) * (size_t)n * ne);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, ne, ne, 1.0, T, n, U, ne, 0.0, Q,
                n);
out:
    bl_free(w->ctx, G);
    bl_free(w->ctx, T);
    return st;
}

/* New modes object: the eigen columns of *m followed by ne enrichment columns Q. */
static int enrich_pack(bl_modal_work *w, bl_modes **mp, const double *Q, const double *mu,
                       int ne)
{
    bl_modes *m = *mp, *r = NULL;
    int n = w->n, nm = m->nmodes;
    int st = bl_modes_new(w->ctx, n, nm, ne, &r);
    if (st) return st;
    memcpy(r->phi, m->phi, sizeof(double) * (size_t)n * nm);
    memcpy(r->phi + (size_t)n * nm, Q, sizeof(double) * (size_t)n * ne);
    for (int j = 0; j < nm; j++) {
        r->lambda[j] = m->lambda[j];
        r->resid[j] = m->resid[j];
        r->zeta[j] = m->zeta[j];
        r->cdiag[j] = m->cdiag[j];
    }
    for (int j = 0; j < ne; j++) r->lambda[nm + j] = mu[j];
    bl_modes_update_freq(r);
    r->shift = m->shift;
    r->sturm_count = m->sturm_count;
    r->sturm_shift = m->sturm_shift;
    r->fingerprint = m->fingerprint;
    r->orth_err = m->orth_err;   /* of the mode block; the enrichment's is measured after */
    bl_modes_free(mp);
    *mp = r;
    return BL_OK;
}

int bl_modal_enrich_work(bl_modal_work *w, cholmod_sparse *K, cholmod_sparse *M,
                         const int *dofs, int nd, bl_modes **mp)
{
    bl_modes *m = *mp;
    int n = w->n, nm = m->nmodes, ne = 0, st = bl_modal_work_set_mass(w, M);
    if (st) return st;
    double *Y = bl_calloc(w->ctx, (size_t)n * nd, sizeof(double));
    double *Q = bl_malloc(w->ctx, sizeof(double) * (size_t)n * nd);
    double *H = bl_malloc(w->ctx, sizeof(double) * (size_t)(nm > 0 ? nm : 1) * nd);
    double *mu = bl_malloc(w->ctx, sizeof(double) * (size_t)nd);
    if (!Y || !Q || !H || !mu || (st = bl_modal_work_block(w, nd)) != 0) {
        st = BL_ENOMEM;
        goto out;
    }
    for (int j = 0; j < nd; j++) Y[dofs[j] + (size_t)j * n] = 1.0;
    /* u = (K - sigma M)^{-1} e, POST_BLK columns per solve: CHOLMOD's solve workspaces grow
     * to the widest block, and n x nd of them would double the peak memory */
    for (int j0 = 0; j0 < nd && !st; j0 += POST_BLK) {
        int k = nd - j0 < POST_BLK ? nd - j0 : POST_BLK;
        st = bl_modal_solve_rhs(w, Y + (size_t)j0 * n, Y + (size_t)j0 * n, k);
    }
    if (st) goto out;
    for (int pass = 0; pass < 2 && !st; pass++) st = enrich_orth(w, m->phi, nm, Y, nd, H);
    if (!st) st = enrich_basis(w, Y, nd, Q, &ne);
    bl_free(w->ctx, Y);   /* Q holds the basis now */
    Y = NULL;
    if (!st && ne == 0)
        st = bl_ctx_error(w->ctx, BL_EINVAL, "modal enrich: the %d static-correction vectors "
                          "lie in the span of the modes (nothing to add)", nd);
    if (!st) st = enrich_orth(w, m->phi, nm, Q, ne, H);
    if (!st) st = enrich_rr(w, K, Q, ne, mu);
    /* the n x nd scratch (Gram products) is not needed by the packing, which allocates the
     * new n x (nm + ne) basis: release it first (bl_modal_work_block regrows it on demand) */
    bl_free(w->ctx, w->Z);
    w->Z = NULL;
    w->zcols = 0;
    if (!st) st = enrich_pack(w, mp, Q, mu, ne);
out:
    bl_free(w->ctx, Y);
    bl_free(w->ctx, Q);
    bl_free(w->ctx, H);
    bl_free(w->ctx, mu);
    return st;
}

int bl_modal_enrich(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                    double sigma, const int *dofs, int n, bl_modes **m)
{
    if (!m || !*m || !K || !M || (*m)->rows || (size_t)(*m)->ndof != K->nrow || n <= 0 || !dofs)
        return bl_ctx_error(ctx, BL_EINVAL, "modal enrich: need unrestricted modes matching K "
                            "and at least one load DOF");
    for (int i = 0; i < n; i++)
        if (dofs[i] < 0 || dofs[i] >= (*m)->ndof)
            return bl_ctx_error(ctx, BL_EINVAL, "modal enrich: load DOF %d (entry %d) out of "
                                "range [0,%d)", dofs[i], i + 1, (*m)->ndof);
    bl_modal_stats s;
    bl_modal_work w;
    memset(&s, 0, sizeof s);
    bl_modal_work_init(&w, ctx, cc, (*m)->ndof, sigma, &s);
    w.K = K;
    int st = bl_modal_work_factor(&w, K, M, NULL);
    if (!st) st = bl_modal_enrich_work(&w, K, M, dofs, n, m);
    bl_modal_work_free(&w);
    if (!st) st = bl_modal_residuals(ctx, cc, K, M, *m);
    return st;
}

uint64_t bl_modal_fingerprint(const bl_model *m)
{
    uint64_t h = BL_FNV_OFFSET;
    int cnt[5] = {m->nnodes, m->nel, m->nmat, m->nsec, m->beam_solid};
    h = bl_fnv1a64(h, cnt, sizeof cnt);
    h = bl_fnv1a64(h, m->x, sizeof(double) * 3 * (size_t)m->nnodes);
    h = bl_fnv1a64(h, m->fixed, (size_t)m->nnodes);
    if (m->incompatible_dofs) /* global internal DOF change the rows (hashed only if set) */
        h = bl_fnv1a64(h, &m->incompatible_dofs, sizeof m->incompatible_dofs);
    for (int e = 0; e < m->nel; e++) {
        const bl_element *el = &m->el[e];
        int iv[5] = {el->type, el->mat, el->sec, el->nn, el->variant};
        double dv[3] = {el->k, el->c, el->m};
        h = bl_fnv1a64(h, iv, sizeof iv);
        h = bl_fnv1a64(h, el->n, sizeof(int) * (size_t)(el->nn > 0 ? el->nn : 0));
        h = bl_fnv1a64(h, &el->dir, sizeof el->dir);
        h = bl_fnv1a64(h, dv, sizeof dv);
    }
    for (int i = 0; i < m->nmat; i++) {
        double dv[3] = {m->mat[i].E, m->mat[i].nu, m->mat[i].rho};
        h = bl_fnv1a64(h, dv, sizeof dv);
    }
    for (int i = 0; i < m->nsec; i++) {
        const bl_section *s = &m->sec[i];
        double dv[9] = {s->A, s->Iyy, s->Izz, s->J, s->ky, s->kz,
                        s->orient[0], s->orient[1], s->orient[2]};
        h = bl_fnv1a64(h, dv, sizeof dv);
    }
    return h;
}
