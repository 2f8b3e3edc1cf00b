/*
 * spline.c -- C2 cubic splines with natural ends: interpolating, or Reinsch's smoothing
 * spline, in one formulation.
 *
 * Following Green & Silverman ("Nonparametric regression and generalized linear models",
 * 1994, sections 2.1-2.3; Reinsch, Numer. Math. 10, 1967): with h_i = t_{i+1} - t_i, the
 * natural cubic spline with values g and second derivatives c (c_0 = c_{n-1} = 0) satisfies
 * Q^T g = R c, where Q is n x (n-2) with columns (1/h_{j-1}, -1/h_{j-1} - 1/h_j, 1/h_j) and
 * R is the (n-2) tridiagonal matrix with diagonal (h_{j-1} + h_j)/3 and off-diagonal
 * h_j/6.  Minimising sum w_i (v_i - g_i)^2 + lambda int g''^2 gives
 *     (R + lambda Q^T W^-1 Q) c = Q^T v,    g = v - lambda W^-1 Q c,
 * a symmetric positive definite pentadiagonal system, solved by a banded LDL^T.
 * lambda = 0 is the interpolating spline.
 */
#include <math.h>
#include <string.h>

#include "contact_profile.h"

void bl_spline_free(bl_ctx *ctx, bl_spline *sp)
{
    if (!sp) return;
    bl_free(ctx, sp->t);
    bl_free(ctx, sp->g);
    bl_free(ctx, sp->c);
    bl_free(ctx, sp->bucket);
    sp->t = sp->g = sp->c = NULL;
    sp->bucket = NULL;
    sp->n = 0;
}

/* Solve the symmetric pentadiagonal system with diagonals d0 (main), d1 (first off),
 * d2 (second off), size m, in place: on return rhs holds the solution.  LDL^T without
 * pivoting (the matrix is SPD). */
static void penta_solve(int m, double *d0, double *d1, double *d2, double *rhs)
{
    /* factor: A = L D L^T with unit lower L having sub-diagonals l1, l2 (stored in d1, d2) */
    for (int i = 0; i < m; i++) {
        if (i >= 1) {
            double l1 = d1[i - 1];               /* b_{i-1} - k_i D_{i-2} l_{i-1} */
            if (i >= 2) l1 -= d2[i - 2] * d1[i - 2];
            d1[i - 1] = l1 / d0[i - 1];
        }
        if (i >= 2) d2[i - 2] = d2[i - 2] / d0[i - 2];
        double di = d0[i];
        if (i >= 1) di -= d1[i - 1] * d1[i - 1] * d0[i - 1];
        if (i >= 2) di -= d2[i - 2] * d2[i - 2] * d0[i - 2];
        d0[i] = di;
    }
    for (int i = 0; i < m; i++) {               /* L z = rhs */
        if (i >= 1) rhs[i] -= d1[i - 1] * rhs[i - 1];
        if (i >= 2) rhs[i] -= d2[i - 2] * rhs[i - 2];
    }
    for (int i = 0; i < m; i++) rhs[i] /= d0[i];
    for (int i = m - 1; i >= 0; i--) {          /* L^T x = z */
        if (i + 1 < m) rhs[i] -= d1[i] * rhs[i + 1];
        if (i + 2 < m) rhs[i] -= d2[i] * rhs[i + 2];
    }
}

/* Q column j (interior knot j = 1..n-2) entries at rows j-1, j, j+1. */
static void qcol(const double *h, int j, double q[3])
{
    q[0] = 1.0 / h[j - 1];
    q[1] = -1.0 / h[j - 1] - 1.0 / h[j];
    q[2] = 1.0 / h[j];
}

static int assemble_and_solve(bl_ctx *ctx, bl_spline *sp, const double *v, const double *w,
                              double lam)
{
    int n = sp->n, m = n - 2;
    double *buf = bl_calloc(ctx, (size_t)(5 * (m > 0 ? m : 1) + n), sizeof(double));
    if (!buf) return BL_ENOMEM;
    double *d0 = buf, *d1 = d0 + m, *d2 = d1 + m, *rhs = d2 + m, *h = rhs + m;
    for (int i = 0; i + 1 < n; i++) h[i] = sp->t[i + 1] - sp->t[i];
    for (int k = 0; k < m; k++) {               /* row k <-> interior knot j = k+1 */
        int j = k + 1;
        double q[3];
        qcol(h, j, q);
        d0[k] = (h[j - 1] + h[j]) / 3.0;
        if (k + 1 < m) d1[k] = h[j] / 6.0;
        rhs[k] = q[0] * v[j - 1] + q[1] * v[j] + q[2] * v[j + 1];
        if (lam > 0) {                          /* + lambda Q^T W^-1 Q */
            for (int dk = 0; dk <= 2 && k + dk < m; dk++) {
                double qo[3], s = 0;
                qcol(h, j + dk, qo);
                for (int r = 0; r < 3; r++) {   /* rows j-1+r of column j, j+dk-1+r' */
                    int row = j - 1 + r, ro = row - (j + dk - 1);
                    if (ro < 0 || ro > 2) continue;
                    s += q[r] * qo[ro] / (w ? w[row] : 1.0);
                }
                if (dk == 0) d0[k] += lam * s;
                else if (dk == 1) d1[k] += lam * s;
                else d2[k] += lam * s;
            }
        }
    }
    if (m > 0) penta_solve(m, d0, d1, d2, rhs);
    sp->c[0] = sp->c[n - 1] = 0.0;
    for (int k = 0; k < m; k++) sp->c[k + 1] = rhs[k];
    for (int i = 0; i < n; i++) {
        double qc = 0;                          /* (Q c)_i */
        if (i >= 2) qc += sp->c[i - 1] * (1.0 / h[i - 1]);
        if (i >= 1 && i <= n - 2) qc += sp->c[i] * (-1.0 / h[i - 1] - 1.0 / h[i]);
        if (i <= n - 3) qc += sp->c[i + 1] * (1.0 / h[i]);
        sp->g[i] = lam > 0 ? v[i] - lam * qc / (w ? w[i] : 1.0) : v[i];
    }
    bl_free(ctx, buf);
    return BL_OK;
}

/* bucket[k]: the interval i (x[i] <= b_k < x[i+1]) of bucket k's left edge b_k = x0 + k/binv */
static int build_buckets(bl_ctx *ctx, bl_spline *sp)
{
    int n = sp->n;
    const double *x = sp->t;
    sp->binv = (n - 1) / (x[n - 1] - x[0]);
    if (!(sp->bucket = bl_malloc(ctx, (size_t)n * sizeof(int)))) return BL_ENOMEM;
    for (int k = 0, i = 0; k < n; k++) {
        double b = x[0] + k / sp->binv;
        while (i < n - 2 && x[i + 1] <= b) i++;
        sp->bucket[k] = i;
    }
    return BL_OK;
}

/* the interval lo with x[lo] <= t < x[lo+1], for x[0] <= t < x[n-1] (the binary search's
 * answer: from the bucket's interval forward, a few knots at most) */
static int locate(const bl_spline *sp, double t)
{
    const double *x = sp->t;
    int k = (int)((t - x[0]) * sp->binv);
    if (k < 0) k = 0;
    if (k > sp->n - 1) k = sp->n - 1;
    int lo = sp->bucket[k];
    while (lo > 0 && x[lo] > t) lo--;          /* rounding of the bucket edge */
    while (lo < sp->n - 2 && x[lo + 1] <= t) lo++;
    return lo;
}

int bl_spline_fit(bl_ctx *ctx, bl_spline *sp, int n, const double *t, const double *v,
                  const double *w, double smooth)
{
    memset(sp, 0, sizeof *sp);
    if (n < 2) return bl_ctx_error(ctx, BL_EINVAL, "spline: need at least 2 points, got %d", n);
    if (!(smooth >= 0) || !isfinite(smooth))
        return bl_ctx_error(ctx, BL_EINVAL, "spline: smoothing parameter must be >= 0, got %g",
                            smooth);
    for (int i = 0; i < n; i++) {
        if (!isfinite(t[i]) || !isfinite(v[i]))
            return bl_ctx_error(ctx, BL_EINVAL, "spline: point %d is not finite", i + 1);
        if (i && !(t[i] > t[i - 1]))
            return bl_ctx_error(ctx, BL_EINVAL, "spline: abscissae must increase strictly; "
                                "point %d (%g) follows %g", i + 1, t[i], t[i - 1]);
        if (w && !(w[i] > 0))
            return bl_ctx_error(ctx, BL_EINVAL, "spline: weight of point %d must be > 0",
                                i + 1);
    }
    sp->n = n;
    sp->t = bl_malloc(ctx, (size_t)n * sizeof(double));
    sp->g = bl_malloc(ctx, (size_t)n * sizeof(double));
    sp->c = bl_malloc(ctx, (size_t)n * sizeof(double));
    if (!sp->t || !sp->g || !sp->c) {
        bl_spline_free(ctx, sp);
        return BL_ENOMEM;
    }
    memcpy(sp->t, t, (size_t)n * sizeof(double));
    int st = assemble_and_solve(ctx, sp, v, w, smooth);
    if (!st) st = build_buckets(ctx, sp);
    if (st) bl_spline_free(ctx, sp);
    return st;
}

/* Cubic of interval [x[lo], x[lo+1]] at t (t may lie outside for the end extension). */
double bl_spline_eval_interval(const bl_spline *sp, int lo, double t, double *d1, double *d2)
{
    const double *x = sp->t, *g = sp->g, *c = sp->c;
    int hi = lo + 1;
    double h = x[hi] - x[lo], A = (x[hi] - t) / h, B = 1.0 - A;
    if (d1)
        *d1 = (g[hi] - g[lo]) / h - (3 * A * A - 1) / 6.0 * h * c[lo] +
              (3 * B * B - 1) / 6.0 * h * c[hi];
    if (d2) *d2 = A * c[lo] + B * c[hi];
    return A * g[lo] + B * g[hi] +
           ((A * A * A - A) * c[lo] + (B * B * B - B) * c[hi]) * h * h / 6.0;
}

int bl_spline_find(const bl_spline *sp, double t)
{
    const double *x = sp->t;
    if (t <= x[0] || t >= x[sp->n - 1]) return -1;
    return locate(sp, t);
}

double bl_spline_eval(const bl_spline *sp, double t, double *d1, double *d2)
{
    int n = sp->n;
    const double *x = sp->t;
    if (t < x[0] || t > x[n - 1]) {            /* linear extension (natural ends) */
        int first = t < x[0];
        double te = first ? x[0] : x[n - 1], dd;
        double ve = bl_spline_eval_interval(sp, first ? 0 : n - 2, te, &dd, NULL);
        if (d1) *d1 = dd;
        if (d2) *d2 = 0;
        return ve + dd * (t - te);
    }
    int lo = t >= x[n - 1] ? n - 2 : locate(sp, t);   /* x[lo] <= t <= x[lo+1] */
    return bl_spline_eval_interval(sp, lo, t, d1, d2);
}
