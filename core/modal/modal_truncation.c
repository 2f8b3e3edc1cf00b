/*
 * modal_truncation.c -- the modal-truncation check (modal_truncation.h): the share of the
 * exact static compliance f^T K^{-1} f that a modal basis captures, sum_j (phi_j^T f)^2 /
 * lambda_j, for given load patterns.  Inside a modal solve (bl_modal_opts.trunc_*) the
 * solver's own factorization of K (sigma = 0) is reused; standalone, K is factored here.
 * Theory and references: modal_truncation.h, docs/theory/modal.md.
 */
#include "modal_internal.h"
#include "modal_truncation.h"

#include <cblas.h>
#include <math.h>
#include <string.h>

#define TRUNC_BLK 16

/* Patterns [k0, k0 + k) of F: static solves with the work's factor, then the ratios. */
static int trunc_block(bl_modal_work *w, const bl_modes *m, const double *F, int k,
                       double *U, double *G, double *out)
{
    int n = w->n, nc = m->ncols;
    int st = bl_modal_solve_rhs(w, F, U, k);
    if (st) return st;
    if (nc > 0)   /* G = Phi^T F (nc x k) */
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nc, k, n, 1.0, m->phi, n, F, n,
                    0.0, G, nc);
    for (int j = 0; j < k; j++) {
        const double *f = F + (size_t)j * n, *u = U + (size_t)j * n;
        double cs = 0, cm = 0;
        for (int i = 0; i < n; i++) cs += f[i] * u[i];
        for (int i = 0; i < nc; i++) {
            double g = G[i + (size_t)j * nc];
            cm += g * g / m->lambda[i];
        }
        out[3 * j] = cs > 0 ? cm / cs : 1.0;
        out[3 * j + 1] = cs;
        out[3 * j + 2] = cm;
    }
    return BL_OK;
}

int bl_modal_truncation_work(bl_modal_work *w, const bl_modes *m, const double *F, int nf,
                             double *out)
{
    if (!m || m->rows || m->ndof != w->n || nf < 0 || (nf > 0 && (!F || !out)))
        return bl_ctx_error(w->ctx, BL_EINVAL, "modal truncation check: need unrestricted "
                            "modes matching K (%d rows vs %d) and the load patterns",
                            m ? m->ndof : -1, w->n);
    if (w->sigma != 0 || !w->L)
        return bl_ctx_error(w->ctx, BL_EINVAL, "modal truncation check: needs a factorization "
                            "of K itself (shift 0)");
    for (int i = 0; i < m->ncols; i++)
        if (!(m->lambda[i] > 0))
            return bl_ctx_error(w->ctx, BL_EINVAL, "modal truncation check: column %d has "
                                "lambda = %g <= 0 (a free model has no static flexibility)",
                                i + 1, m->lambda[i]);
    int n = w->n, kb = nf < TRUNC_BLK ? nf : TRUNC_BLK, st = 0;
    if (nf == 0) return BL_OK;
    double *U = bl_malloc(w->ctx, sizeof(double) * (size_t)n * kb);
    double *G = bl_malloc(w->ctx, sizeof(double) * (size_t)(m->ncols > 0 ? m->ncols : 1) * kb);
    if (!U || !G) st = BL_ENOMEM;
    for (int k0 = 0; !st && k0 < nf; k0 += kb) {
        int k = nf - k0 < kb ? nf - k0 : kb;
        st = trunc_block(w, m, F + (size_t)k0 * n, k, U, G, out + 3 * (size_t)k0);
        if (!st) st = bl_ctx_check_interrupt(w->ctx, "the modal truncation check");
    }
    bl_free(w->ctx, U);
    bl_free(w->ctx, G);
    return st;
}

int bl_modal_truncation(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                        cholmod_sparse *M, const bl_modes *m, const double *F, int nf, double *out)
{
    if (!K || !m || (size_t)m->ndof != K->nrow)
        return bl_ctx_error(ctx, BL_EINVAL, "modal truncation check: the modes (%d rows) do "
                            "not match K (%zu)", m ? m->ndof : -1, K ? K->nrow : 0);
    bl_modal_stats s;
    bl_modal_work w;
    memset(&s, 0, sizeof s);
    bl_modal_work_init(&w, ctx, cc, m->ndof, 0, &s);
    w.K = K;
    int st = bl_modal_work_set_mass(&w, M);
    if (!st) st = bl_modal_work_factor(&w, K, M, NULL);
    if (!st) st = bl_modal_truncation_work(&w, m, F, nf, out);
    bl_modal_work_free(&w);
    return st;
}
