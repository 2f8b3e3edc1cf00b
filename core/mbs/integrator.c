/*
 * integrator.c -- time integrators for ydot = f(t, y):
 *
 *  - Adams-Bashforth-Moulton predictor-corrector in PECE mode (seed §2.5, Shampine &
 *    Gordon, Computer Solution of ODEs, 1975), order k = 1..6: predictor AB_k over the
 *    last k derivatives, corrector AM_k over f^p_{n+1} and the last k-1 derivatives.  The
 *    coefficients are the integrals over [t_n, t_n + h] of the Lagrange polynomials through
 *    the (possibly non-uniform) history times, computed by Gauss-Legendre quadrature, so the
 *    same code serves the fixed and the variable step.  Fixed step: classical RK4 supplies
 *    the first k-1 steps.  Variable step: Dormand-Prince starts it; the local error of the
 *    corrector is Milne's estimate  err = g_k / (g*_k - g_k) (y_c - y_p)  with the error
 *    constants g*_k of AB_k and g_k of AM_k (Hairer, Norsett & Wanner I, §III.1, Table 1.1
 *    and 1.2), the step is accepted for a weighted RMS norm <= 1 and changed by
 *    0.9 err^(-1/(k+1)) within [0.5, 2].
 *  - Dormand-Prince RK5(4) with FSAL and the standard controller (Dormand & Prince 1980;
 *    Hairer, Norsett & Wanner I, §II.5, Table 5.2) -- the independent cross-check.
 *  - Classical RK4 fixed step.
 * After every accepted step the post hook may project y (constraints, quaternion norm); the
 * stored derivative is then re-evaluated at the projected state.
 */
#include <math.h>
#include <string.h>

#include "ode.h"

#define KMAX 6

static const double g_ab[KMAX + 1] = { 0, 1.0 / 2, 5.0 / 12, 3.0 / 8, 251.0 / 720,
                                       95.0 / 288, 19087.0 / 60480 };
static const double g_am[KMAX + 1] = { 0, -1.0 / 2, -1.0 / 12, -1.0 / 24, -19.0 / 720,
                                       -3.0 / 160, -863.0 / 60480 };

void bl_ode_free(bl_ode **ps)
{
    if (!ps || !*ps) return;
    bl_ode *s = *ps;
    bl_ctx *c = s->ctx;
    bl_free(c, s->y);
    bl_free(c, s->fh);
    bl_free(c, s->w1);
    for (int i = 0; i < 7; i++) bl_free(c, s->k[i]);
    bl_free(c, s->oq), bl_free(c, s->ov), bl_free(c, s->olam), bl_free(c, s->oc);
    bl_free(c, s->ocoef), bl_free(c, s->ofn), bl_free(c, s->ofp);
    bl_free(c, s);
    *ps = NULL;
}

int bl_ode_new(bl_ctx *ctx, int n, bl_ode_fn f, bl_ode_post_fn post, void *user,
               const bl_ode_opts *o, double t0, const double *y0, bl_ode **out)
{
    *out = NULL;
    if (n < 1 || !f) return bl_ctx_error(ctx, BL_EINVAL, "integrator: empty system");
    bl_ode_opts op = *o;
    if (op.method < BL_INT_ABM || op.method > BL_INT_RK4)
        return bl_ctx_error(ctx, BL_EINVAL, "integrator: unknown method %d", op.method);
    if (op.order == 0) op.order = 4;
    if (op.order < 1 || op.order > KMAX)
        return bl_ctx_error(ctx, BL_EINVAL, "integrator: ABM order must be 1..%d, got %d", KMAX,
                            op.order);
    if (!(op.h > 0) || !isfinite(op.h))
        return bl_ctx_error(ctx, BL_EINVAL, "integrator: step h must be > 0, got %g", op.h);
    if (op.rtol == 0) op.rtol = 1e-6;
    if (op.atol == 0) op.atol = 1e-9;
    if (!(op.rtol > 0) || !(op.atol > 0))
        return bl_ctx_error(ctx, BL_EINVAL, "integrator: tolerances must be > 0 (rtol %g, atol %g)",
                            op.rtol, op.atol);
    if (op.hmax == 0) op.hmax = INFINITY;
    bl_ode *s = bl_calloc(ctx, 1, sizeof *s);
    if (!s) return BL_ENOMEM;
    s->ctx = ctx;
    s->n = n;
    s->f = f;
    s->post = post;
    s->user = user;
    s->o = op;
    s->t = t0;
    s->h = op.h;
    s->kmax = op.order;
    s->y = bl_malloc(ctx, (size_t)n * sizeof(double));
    s->fh = bl_calloc(ctx, (size_t)(KMAX + 1) * n, sizeof(double));
    s->w1 = bl_calloc(ctx, (size_t)8 * n, sizeof(double));
    int ok = s->y && s->fh && s->w1;
    for (int i = 0; i < 7 && ok; i++) ok = (s->k[i] = bl_calloc(ctx, n, sizeof(double))) != NULL;
    if (!ok) {
        bl_ode_free(&s);
        return BL_ENOMEM;
    }
    s->w2 = s->w1 + n, s->w3 = s->w2 + n, s->w4 = s->w3 + n, s->w5 = s->w4 + n;
    s->w6 = s->w5 + n, s->w7 = s->w6 + n, s->w8 = s->w7 + n;
    memcpy(s->y, y0, (size_t)n * sizeof(double));
    *out = s;
    return 0;
}

void bl_ode_restart(bl_ode *s)
{
    s->nh = 0;
    s->fsal_ok = 0;
    s->onf = 0;
}

int bl_ode_set_oscillators(bl_ode *s, int n, const int *iq, const int *iv, const double *lam,
                           const double *c)
{
    bl_ctx *x = s->ctx;
    if (s->o.method != BL_INT_ABM)
        return bl_ctx_error(x, BL_EUNSUP, "exact modal integration needs the fixed-step ABM "
                            "integrator");
    if (n < 0) return bl_ctx_error(x, BL_EINVAL, "oscillators: negative count");
    for (int i = 0; i < n; i++)
        if (iq[i] < 0 || iq[i] >= s->n || iv[i] < 0 || iv[i] >= s->n || !(lam[i] >= 0) ||
            !(c[i] >= 0))
            return bl_ctx_error(x, BL_EINVAL, "oscillator %d: bad index or negative "
                                "stiffness/damping", i);
    s->oq = bl_malloc(x, (size_t)(n + 1) * sizeof(int));
    s->ov = bl_malloc(x, (size_t)(n + 1) * sizeof(int));
    s->olam = bl_malloc(x, (size_t)(n + 1) * sizeof(double));
    s->oc = bl_malloc(x, (size_t)(n + 1) * sizeof(double));
    s->ocoef = bl_calloc(x, (size_t)8 * (n + 1), sizeof(double));
    s->ofn = bl_calloc(x, (size_t)n + 1, sizeof(double));
    s->ofp = bl_calloc(x, (size_t)n + 1, sizeof(double));
    if (!s->oq || !s->ov || !s->olam || !s->oc || !s->ocoef || !s->ofn || !s->ofp)
        return BL_ENOMEM;
    memcpy(s->oq, iq, (size_t)n * sizeof(int));
    memcpy(s->ov, iv, (size_t)n * sizeof(int));
    memcpy(s->olam, lam, (size_t)n * sizeof(double));
    memcpy(s->oc, c, (size_t)n * sizeof(double));
    s->nosc = n;
    s->ohh = 0;
    s->onf = 0;
    return 0;
}

/* exp(A) of a 4x4 (row-major) by scaling and squaring with a degree-16 Taylor series */
static void expm4(const double *A, double *E)
{
    double nrm = 0;
    for (int r = 0; r < 4; r++) {
        double s = 0;
        for (int c = 0; c < 4; c++) s += fabs(A[4 * r + c]);
        nrm = fmax(nrm, s);
    }
    int sq = 0;
    while (nrm > 0.25 && sq < 200) nrm /= 2, sq++;
    double B[16], T[16], P[16];
    double sc = ldexp(1.0, -sq);
    for (int i = 0; i < 16; i++) B[i] = A[i] * sc, E[i] = (i % 5 == 0), T[i] = (i % 5 == 0);
    for (int k = 1; k <= 16; k++) {
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                double v = 0;
                for (int j = 0; j < 4; j++) v += T[4 * r + j] * B[4 * j + c];
                P[4 * r + c] = v / k;
            }
        memcpy(T, P, sizeof T);
        for (int i = 0; i < 16; i++) E[i] += T[i];
    }
    for (int q = 0; q < sq; q++) {
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                double v = 0;
                for (int j = 0; j < 4; j++) v += E[4 * r + j] * E[4 * j + c];
                P[4 * r + c] = v;
            }
        memcpy(E, P, sizeof P);
    }
}

/* Propagator for step h (Van Loan 1978): exp(h [L b 0; 0 0 1; 0 0 0]) with
 * L = [0 1; -lam -c], b = (0, 1): x(h) = E11 x0 + E12 f0 + E13 (f1 - f0)/h, stored as
 * E11, G0 = E12 - E13/h, G1 = E13/h. */
static void osc_coef(bl_ode *s, double h)
{
    if (s->ohh == h) return;
    for (int i = 0; i < s->nosc; i++) {
        double A[16] = { 0 }, E[16], *c = s->ocoef + 8 * (size_t)i;
        A[1] = h, A[4] = -s->olam[i] * h, A[5] = -s->oc[i] * h, A[6] = h, A[11] = h;
        expm4(A, E);
        c[0] = E[0], c[1] = E[1], c[2] = E[4], c[3] = E[5];
        c[4] = E[2] - E[3] / h, c[5] = E[6] - E[7] / h;
        c[6] = E[3] / h, c[7] = E[7] / h;
    }
    s->ohh = h;
}

/* external oscillator forces from a derivative: f = ydot_v + lam q + c v */
static void osc_force(const bl_ode *s, const double *y, const double *yd, double *f)
{
    for (int i = 0; i < s->nosc; i++) {
        int q = s->oq[i], v = s->ov[i];
        f[i] = yd[v] + s->olam[i] * y[q] + s->oc[i] * y[v];
    }
}

/* overwrite the oscillator components of out with the exact update from s->y over h with
 * the force going linearly from f0 (t_n) to f1 (t_n + h) */
static void osc_advance(bl_ode *s, double h, const double *f0, const double *f1, double *out)
{
    osc_coef(s, h);
    for (int i = 0; i < s->nosc; i++) {
        const double *c = s->ocoef + 8 * (size_t)i;
        double q = s->y[s->oq[i]], v = s->y[s->ov[i]];
        out[s->oq[i]] = c[0] * q + c[1] * v + c[4] * f0[i] + c[6] * f1[i];
        out[s->ov[i]] = c[2] * q + c[3] * v + c[5] * f0[i] + c[7] * f1[i];
    }
}

static int finite_vec(const double *y, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(y[i])) return i;
    return -1;
}

static int diverged(bl_ode *s, double t, const char *what, int i)
{
    return bl_ctx_error(s->ctx, BL_EDIVERGE,
                        "integration diverged at t = %.9g s: %s (state component %d, step h = "
                        "%.3g s); results up to t = %.9g s are kept", t, what, i, s->h, s->t);
}

/* f at (t, y) with the status and finiteness checked */
static int feval(bl_ode *s, double t, const double *y, double *yd)
{
    s->nfev++;
    int st = s->f(t, y, yd, s->user);
    if (st) return st;
    int i = finite_vec(yd, s->n);
    if (i >= 0) return diverged(s, t, "non-finite derivative", i);
    return 0;
}

/* history slot j (0 = newest): a ring of KMAX+1 derivative vectors and their times */
static int slot(const bl_ode *s, int j) { return (s->hhead + j) % (KMAX + 1); }
static double *hist(bl_ode *s, int j) { return s->fh + (size_t)slot(s, j) * s->n; }
static double htime(const bl_ode *s, int j) { return s->th[slot(s, j)]; }

static void push_hist(bl_ode *s, double t, const double *f)
{
    s->hhead = (s->hhead + KMAX) % (KMAX + 1);
    memcpy(hist(s, 0), f, (size_t)s->n * sizeof(double));
    s->th[s->hhead] = t;
    if (s->nh < KMAX + 1) s->nh++;
}

/* Accept y_new at t_new: post hook, derivative there into history.  y_new is s->w-buffer. */
static int accept(bl_ode *s, double tn, double *ynew, double *fnew, int have_f)
{
    int i = finite_vec(ynew, s->n);
    if (i >= 0) return diverged(s, tn, "non-finite state", i);
    int changed = 0;
    if (s->post) {
        changed = s->post(tn, ynew, s->user);
        if (changed < 0) return changed;
    }
    if (!have_f || changed) {
        int st = feval(s, tn, ynew, fnew);
        if (st) return st;
    }
    memcpy(s->y, ynew, (size_t)s->n * sizeof(double));
    s->t = tn;
    push_hist(s, tn, fnew);
    s->nsteps++;
    if (s->nosc) {
        double *tmp = s->ofp;
        s->ofp = s->ofn, s->otp = s->otn;
        s->ofn = tmp, s->otn = tn;
        osc_force(s, ynew, fnew, s->ofn);
        if (s->onf < 2) s->onf++;
    }
    return 0;
}

/* 4-point Gauss-Legendre on [0, 1] */
static const double gx[4] = { 0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                              0.9305681557970263 };
static const double gw[4] = { 0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                              0.1739274225687269 };

/* w_j = int_{a}^{a+h} l_j(t) dt, l_j the Lagrange basis on nodes x[0..m-1] (m <= 6: the
 * integrand has degree <= 5, which 4-point Gauss integrates exactly... up to degree 7). */
static void lagrange_weights(const double *x, int m, double a, double h, double *w)
{
    for (int j = 0; j < m; j++) {
        double s = 0;
        for (int g = 0; g < 4; g++) {
            double t = a + gx[g] * h, l = 1;
            for (int i = 0; i < m; i++)
                if (i != j) l *= (t - x[i]) / (x[j] - x[i]);
            s += gw[g] * l;
        }
        w[j] = s * h;
    }
}

static int rk4_step(bl_ode *s, double h)
{
    int n = s->n, st;
    double t = s->t, *y = s->y, **k = s->k, *yt = s->w1, *yn = s->w2, *fn = s->w3;
    if (s->nh > 0 && htime(s, 0) == t) memcpy(k[0], hist(s, 0), n * sizeof(double));
    else if ((st = feval(s, t, y, k[0]))) return st;
    for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * h * k[0][i];
    if ((st = feval(s, t + 0.5 * h, yt, k[1]))) return st;
    for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * h * k[1][i];
    if ((st = feval(s, t + 0.5 * h, yt, k[2]))) return st;
    for (int i = 0; i < n; i++) yt[i] = y[i] + h * k[2][i];
    if ((st = feval(s, t + h, yt, k[3]))) return st;
    for (int i = 0; i < n; i++) yn[i] = y[i] + h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    if (s->nh == 0 || htime(s, 0) != t) push_hist(s, t, k[0]);
    return accept(s, t + h, yn, fn, 0);
}

static double err_norm(const bl_ode *s, const double *e, const double *y0, const double *y1)
{
    double sum = 0;
    for (int i = 0; i < s->n; i++) {
        double sc = s->o.atol + s->o.rtol * fmax(fabs(y0[i]), fabs(y1[i]));
        double r = e[i] / sc;
        sum += r * r;
    }
    return sqrt(sum / s->n);
}

/* Dormand-Prince 5(4) coefficients (Hairer-Norsett-Wanner Table II.5.2) */
static const double dpc[7] = { 0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1 };
static const double dpa[7][6] = {
    { 0 },
    { 1.0 / 5 },
    { 3.0 / 40, 9.0 / 40 },
    { 44.0 / 45, -56.0 / 15, 32.0 / 9 },
    { 19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729 },
    { 9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656 },
    { 35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84 } };
static const double dpe[7] = { 71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200,
                               22.0 / 525, -1.0 / 40 };

static int rk45_step(bl_ode *s, double t_stop)
{
    int n = s->n, st;
    double t = s->t, *y = s->y, **k = s->k, *yt = s->w1, *yn = s->w2, *e = s->w3;
    if (!s->fsal_ok) {
        if ((st = feval(s, t, y, k[0]))) return st;
        s->fsal_ok = 1;
    }
    for (;;) {
        double h = fmin(s->h, s->o.hmax);
        int last = 0;
        if (t + h >= t_stop) h = t_stop - t, last = 1;
        double hmin = s->o.hmin > 0 ? s->o.hmin : 1e-14 * fmax(1.0, fabs(t));
        if (h < hmin && !last) return diverged(s, t, "step size fell below the minimum", 0);
        for (int j = 1; j < 7; j++) {
            for (int i = 0; i < n; i++) {
                double a = 0;
                for (int l = 0; l < j; l++) a += dpa[j][l] * k[l][i];
                yt[i] = y[i] + h * a;
            }
            if ((st = feval(s, t + dpc[j] * h, yt, k[j]))) return st;
        }
        memcpy(yn, yt, n * sizeof(double)); /* stage 7 is y_{n+1} (FSAL) */
        for (int i = 0; i < n; i++) {
            double a = 0;
            for (int l = 0; l < 7; l++) a += dpe[l] * k[l][i];
            e[i] = h * a;
        }
        double en = err_norm(s, e, y, yn);
        s->last_err = en;
        double fac = en > 0 ? 0.9 * pow(en, -0.2) : 5;
        fac = fmin(5, fmax(0.2, fac));
        if (en <= 1 || h <= hmin) {
            if (!last || fac < 1) s->h = h * fac;
            memcpy(k[0], k[6], n * sizeof(double));
            st = accept(s, t + h, yn, k[0], 1);
            /* after a projection k[0] was re-evaluated at the projected state */
            return st;
        }
        s->nreject++;
        s->h = h * fmax(0.2, fac);
    }
}

/* out = y + sum_j w[j] f[j] (+ w0 f0): one fused pass over the state (k <= KMAX) */
static void combine(int n, const double *y, int k, const double *const *f, const double *w,
                    const double *f0, double w0, double *out)
{
    if (k == 3 && f0) {
        const double *a = f[0], *b = f[1], *c = f[2];
        double wa = w[0], wb = w[1], wcc = w[2];
        for (int i = 0; i < n; i++) out[i] = y[i] + w0 * f0[i] + wa * a[i] + wb * b[i] + wcc * c[i];
        return;
    }
    if (k == 4 && !f0) {
        const double *a = f[0], *b = f[1], *c = f[2], *d = f[3];
        double wa = w[0], wb = w[1], wcc = w[2], wd = w[3];
        for (int i = 0; i < n; i++) out[i] = y[i] + wa * a[i] + wb * b[i] + wcc * c[i] + wd * d[i];
        return;
    }
    for (int i = 0; i < n; i++) {
        double v = y[i] + (f0 ? w0 * f0[i] : 0);
        for (int j = 0; j < k; j++) v += w[j] * f[j][i];
        out[i] = v;
    }
}

/* One ABM PECE step of size h with order k from the history; error estimate into *en. */
static int abm_pece(bl_ode *s, double h, int k, double *yn, double *fn, double *en)
{
    int n = s->n, st;
    double t = s->t, x[KMAX + 1] = { 0 }, wp[KMAX] = { 0 }, wc[KMAX] = { 0 };
    double *yp = s->w4, *fp = s->w5;
    for (int j = 0; j < k; j++) x[j] = htime(s, j);
    lagrange_weights(x, k, t, h, wp);
    const double *fj[KMAX] = { 0 };
    for (int j = 0; j < k; j++) fj[j] = hist(s, j);
    combine(n, s->y, k, fj, wp, NULL, 0, yp);
    double *f1 = s->w7;
    if (s->nosc) {
        /* predictor force: linear extrapolation of the last two samples */
        for (int i = 0; i < s->nosc; i++)
            f1[i] = s->onf >= 2 ? s->ofn[i] + (s->ofn[i] - s->ofp[i]) * h / (s->otn - s->otp)
                                : s->ofn[i];
        osc_advance(s, h, s->ofn, f1, yp);
    }
    if ((st = feval(s, t + h, yp, fp))) return st;
    x[0] = t + h;
    for (int j = 1; j < k; j++) x[j] = htime(s, j - 1);
    lagrange_weights(x, k, t, h, wc);
    /* corrector: wc[0] on f^p, wc[1..k-1] on the newest k-1 history entries */
    combine(n, s->y, k - 1, fj, wc + 1, fp, wc[0], yn);
    if (s->nosc) {
        osc_force(s, yp, fp, f1);
        osc_advance(s, h, s->ofn, f1, yn);
    }
    if (en) {
        double milne = g_am[k] / (g_ab[k] - g_am[k]), *e = s->w6;
        for (int i = 0; i < n; i++) e[i] = milne * (yn[i] - yp[i]);
        *en = err_norm(s, e, s->y, yn);
    }
    (void)fn;
    return 0;
}

static int abm_fixed_step(bl_ode *s, double t_stop)
{
    double h = s->o.h;
    if (s->t + h > t_stop - 1e-12 * h) h = t_stop - s->t;
    s->h = h;
    int k = s->kmax;
    if (s->nosc) {
        /* exact oscillators: start with ABM of increasing order (no RK4 stages) */
        if (s->nh == 0) {
            int st = feval(s, s->t, s->y, s->w3);
            if (st) return st;
            push_hist(s, s->t, s->w3);
            s->otn = s->t;
            osc_force(s, s->y, s->w3, s->ofn);
            s->onf = 1;
        }
        if (s->nh < k) k = s->nh;
    } else if (s->nh < k) {
        return rk4_step(s, h);
    }
    double *yn = s->w2, *fn = s->w3;
    int st = abm_pece(s, h, k, yn, fn, NULL);
    if (st) return st;
    return accept(s, s->t + h, yn, fn, 0);
}

static int abm_var_step(bl_ode *s, double t_stop)
{
    if (s->nh < s->kmax) {
        /* start with Dormand-Prince steps at the same tolerance */
        if (s->nh == 0) {
            double *f0 = s->w7;
            int st = feval(s, s->t, s->y, f0);
            if (st) return st;
            push_hist(s, s->t, f0);
        }
        memcpy(s->k[0], hist(s, 0), (size_t)s->n * sizeof(double));
        s->fsal_ok = 1;
        return rk45_step(s, t_stop);
    }
    int k = s->kmax;
    double *yn = s->w2, *fn = s->w3;
    for (;;) {
        double h = fmin(s->h, s->o.hmax), en;
        int last = 0;
        if (s->t + h >= t_stop) h = t_stop - s->t, last = 1;
        double hmin = s->o.hmin > 0 ? s->o.hmin : 1e-14 * fmax(1.0, fabs(s->t));
        if (h < hmin && !last) return diverged(s, s->t, "step size fell below the minimum", 0);
        int st = abm_pece(s, h, k, yn, fn, &en);
        if (st) return st;
        s->last_err = en;
        double fac = en > 0 ? 0.9 * pow(en, -1.0 / (k + 1)) : 2;
        fac = fmin(2, fmax(0.5, fac));
        if (en <= 1 || h <= hmin) {
            if (!last || fac < 1) s->h = h * fac;
            s->fsal_ok = 0;
            return accept(s, s->t + h, yn, fn, 0);
        }
        s->nreject++;
        s->h = h * fac;
    }
}

int bl_ode_step(bl_ode *s, double t_stop)
{
    if (!(t_stop > s->t)) t_stop = INFINITY;
    switch (s->o.method) {
    case BL_INT_ABM: return abm_fixed_step(s, t_stop);
    case BL_INT_ABM_VAR: return abm_var_step(s, t_stop);
    case BL_INT_RK45: return rk45_step(s, t_stop);
    default: {
        double h = s->o.h;
        if (s->t + h > t_stop - 1e-12 * h) h = t_stop - s->t;
        s->h = h;
        s->nh = 0;
        return rk4_step(s, h);
    }
    }
}

const double *bl_ode_deriv(bl_ode *s) { return s->nh ? hist(s, 0) : NULL; }

int bl_ode_advance(bl_ode *s, double t_end)
{
    while (s->t < t_end - 1e-12 * fmax(1.0, fabs(t_end))) {
        int st = bl_ode_step(s, t_end);
        if (st) return st;
    }
    return 0;
}
