/*
 * sturm.c -- inertia (Sturm sequence) count for K phi = lambda M phi and the completeness
 * check of a computed modal basis.
 *
 * Sylvester's law of inertia: if P (K - s M) P^T = L D L^T with L unit lower triangular, the
 * number of negative entries of D equals the number of negative eigenvalues of K - s M,
 * which (M positive semi-definite, K - s M non-singular) is the number of eigenvalues
 * lambda < s of the pencil (Parlett, The Symmetric Eigenvalue Problem, 1998, §3.3 and §15.4;
 * Bathe, Finite Element Procedures, 2014, §11.4.3 "Sturm sequence check").
 *
 * Factorization: CHOLMOD's simplicial LDL^T (cholmod_rowfac) with the fill-reducing
 * ordering of cholmod_analyze and no numerical pivoting.  Why that is acceptable here: the
 * check shift s is placed mid-gap between the last returned eigenvalue and the next one, so
 * K - s M is well away from singular relative to the gap; the LDL^T of the (quasi-definite
 * after ordering) FE stiffness shifted into a gap is the classical FE Sturm check (Bathe
 * §11.4.3, used without pivoting by subspace-iteration codes).  The smallest relative pivot
 * min|d_j|/max|d_j| is published as ctx stat "modal.sturm_min_pivot" so a user can see a
 * near-breakdown; a zero or non-finite pivot is an error, never a silent count.
 *
 * Speed: CHOLMOD's LDL^T is simplicial (column by column, no BLAS-3), about 8x slower than
 * its supernodal LL^T on 3D meshes (bench/modal.sh: 14 s vs 1.8 s at 24 000 DOF), and it
 * grows with the fill to minutes at 10^5 DOF.  So when ballast is built with MUMPS
 * (Debian libmumps-seq-dev, BL_HAVE_MUMPS; Amestoy et al., SIAM J. Matrix Anal. Appl. 23,
 * 2001) the count uses its multifrontal symmetric-indefinite LDL^T instead (SYM = 2,
 * threshold partial pivoting with 1x1/2x2 pivots, BLAS-3 fronts) and reads the inertia from
 * INFOG(12), the number of negative pivots: faster and numerically pivoted, so robust even
 * when s falls close to an eigenvalue.  The CHOLMOD path stays as the fallback.
 */
#include "modal_internal.h"

#include <math.h>
#include <string.h>

#include "progress.h"

/* LDL^T of A with CHOLMOD simplicial: count negative pivots. */
static int sturm_ldl(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *A, double s, int *count,
                     double *minpiv)
{
    int sn = cc->supernodal, fll = cc->final_ll, quick = cc->quick_return_if_not_posdef;
    cc->supernodal = CHOLMOD_SIMPLICIAL;
    cc->final_ll = 0;
    cc->quick_return_if_not_posdef = 0;
    cholmod_factor *L = cholmod_analyze(A, cc);
    if (L) cholmod_factorize(A, L, cc);
    cc->supernodal = sn;
    cc->final_ll = fll;
    cc->quick_return_if_not_posdef = quick;
    if (!L || cc->status < CHOLMOD_OK) {
        if (L) cholmod_free_factor(&L, cc);
        return bl_ctx_error(ctx, BL_ENOMEM, "Sturm check: LDL^T of K - s M failed (CHOLMOD "
                            "status %d)", cc->status);
    }
    const int *Lp = L->p;
    const double *Lx = L->x;
    int neg = 0, bad = -1;
    double dmin = INFINITY, dmax = 0;
    for (size_t j = 0; j < L->n; j++) {
        double d = Lx[Lp[j]];   /* simplicial LDL^T stores D(j,j) on L's diagonal */
        if (!isfinite(d) || d == 0) {
            bad = (int)j;
            break;
        }
        if (d < 0) neg++;
        dmin = fmin(dmin, fabs(d));
        dmax = fmax(dmax, fabs(d));
    }
    cholmod_free_factor(&L, cc);
    if (bad >= 0)
        return bl_ctx_error(ctx, BL_ESINGULAR, "Sturm check: zero or non-finite pivot %d in the "
                            "LDL^T of K - s M at s = %.10g (s is an eigenvalue)", bad + 1, s);
    *count = neg;
    if (minpiv) *minpiv = dmax > 0 ? dmin / dmax : 0;
    return BL_OK;
}

int bl_sturm_count(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                   double s, int *count, double *min_pivot)
{
    return bl_sturm_count_ex(ctx, cc, K, M, s, BL_STURM_AUTO, count, min_pivot);
}

int bl_sturm_have_mumps(void)
{
#ifdef BL_HAVE_MUMPS
    return 1;
#else
    return 0;
#endif
}

int bl_sturm_count_ex(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                      double s, int method, int *count, double *min_pivot)
{
    return bl_sturm_count_perm(ctx, cc, K, M, s, method, NULL, count, min_pivot);
}

int bl_sturm_count_perm(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K, cholmod_sparse *M,
                        double s, int method, const int *perm, int *count, double *min_pivot)
{
    bl_progress pr;
    if (!isfinite(s))
        return bl_ctx_error(ctx, BL_EINVAL, "Sturm check: shift s = %g is not finite", s);
    cholmod_sparse *A = bl_modal_shifted(cc, K, M, s);
    if (!A)
        return bl_ctx_error(ctx, BL_ENOMEM, "Sturm check: forming K - s M failed (CHOLMOD "
                            "status %d)", cc->status);
    double mp = NAN;
    int st;
    if (method == BL_STURM_AUTO) method = bl_sturm_have_mumps() ? BL_STURM_MUMPS : BL_STURM_CHOLMOD;
    bl_progress_begin(&pr, ctx, NULL, method == BL_STURM_MUMPS ? "modal: Sturm count (MUMPS "
                      "LDL^T)" : "modal: Sturm count (CHOLMOD LDL^T)", 0, "");
    if (method == BL_STURM_MUMPS) {   /* mumps_ldl.c: factors discarded, inertia only */
        bl_ldl *none = NULL;
        st = bl_ldl_factor(ctx, A, s, perm, 0, &none, count);
    } else st = sturm_ldl(ctx, cc, A, s, count, &mp);
    bl_progress_end(&pr);
    cholmod_free_sparse(&A, cc);
    if (!st) {
        bl_ctx_stat_set(ctx, "modal.sturm_min_pivot", mp);
        if (min_pivot) *min_pivot = mp;
    }
    return st;
}

int bl_modal_check_complete(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                            cholmod_sparse *M, bl_modes *m, double next)
{
    return bl_modal_check_complete_perm(ctx, cc, K, M, m, next, NULL);
}

int bl_modal_check_complete_with(bl_ctx *ctx, bl_modes *m, double next,
                                 bl_modal_inertia_fn count, void *data)
{
    if (m->nmodes == 0) return BL_OK;
    double last = m->lambda[0];
    for (int j = 1; j < m->nmodes; j++) last = fmax(last, m->lambda[j]);
    double scale = fmax(fabs(last), fmax(fabs(m->shift), 1e-6));
    double s = next > last + 1e-8 * scale ? last + 0.5 * (next - last) : last + 1e-3 * scale;
    int cnt = -1, st = BL_ESINGULAR;
    for (int tries = 0; tries < 3 && st == BL_ESINGULAR; tries++) {
        st = count(data, s, &cnt);
        if (st == BL_ESINGULAR) s += 1e-6 * scale;   /* s hit an eigenvalue: nudge it */
    }
    if (st) return st;
    return bl_modal_sturm_verdict(ctx, m, s, cnt, m->nmodes);
}

typedef struct serial_inertia {
    bl_ctx *ctx;
    cholmod_common *cc;
    cholmod_sparse *K, *M;
    const int *perm;
} serial_inertia;

static int serial_count(void *data, double s, int *cnt)
{
    serial_inertia *q = data;
    return bl_sturm_count_perm(q->ctx, q->cc, q->K, q->M, s, BL_STURM_AUTO, q->perm, cnt, NULL);
}

int bl_modal_check_complete_perm(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                                 cholmod_sparse *M, bl_modes *m, double next, const int *perm)
{
    serial_inertia q = {ctx, cc, K, M, perm};
    return bl_modal_check_complete_with(ctx, m, next, serial_count, &q);
}

int bl_modal_sturm_verdict(bl_ctx *ctx, bl_modes *m, double s, int cnt, int held)
{
    m->sturm_count = cnt;
    m->sturm_shift = s;
    if (cnt == held) return BL_OK;
    double f = s > 0 ? sqrt(s) / (2 * M_PI) : 0;
    if (cnt > held)
        return bl_ctx_error(ctx, BL_ESTATE, "Sturm check: %d eigenvalues lie below s = %.10g "
                            "(%.6g Hz) but the modes hold %d: %d mode(s) missed", cnt, s, f,
                            held, cnt - held);
    return bl_ctx_error(ctx, BL_ESTATE, "Sturm check: only %d eigenvalues lie below s = %.10g "
                        "(%.6g Hz) but the modes hold %d: %d spurious or duplicated mode(s)",
                        cnt, s, f, held, held - cnt);
}
