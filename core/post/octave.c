/*
 * octave.c -- one-third-octave band levels of a sampled signal (octave.h; docs/theory/
 * results.md "One-third-octave bands").
 *
 * The spectrum is the DFT of the whole record (FFTW3 r2c; rectangular window by default:
 * Parseval holds exactly, so the band powers of a record add up to its mean square; or a
 * Hann window, power-corrected by 8/3), turned into one-sided
 * bin powers P_j; every bin stands for a strip of width df around its frequency and is
 * shared between the bands in proportion to the overlap.  The bands are the base-10 ones
 * of IEC 61260-1 (exact centres 1000 * 10^(k/10) Hz).  The running RMS is the exponential
 * running r.m.s. of ISO 2631-1 §6.3, integrated exactly for v^2 piecewise linear.
 */
#include "octave.h"

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* IEC 61260-1 eq. (1): octave ratio G = 10^(3/10); b = 3 bands per octave, so the band
 * ratio is G^(1/3) = 10^(1/10) and the half-band ratio G^(1/6) = 10^(1/20). */
double bl_octave_centre(int k)
{
    return 1000.0 * pow(10.0, k / 10.0);
}

void bl_octave_edges(int k, double *lower, double *upper)
{
    double fm = bl_octave_centre(k);
    if (lower) *lower = fm * pow(10.0, -1.0 / 20.0);
    if (upper) *upper = fm * pow(10.0, 1.0 / 20.0);
}

/* IEC 61260-1 Annex E / ISO 266 (R10 preferred numbers): the nominal one-third-octave
 * midband frequencies repeat per decade.  k = 0 is 1000 Hz, so k = 10 d + r is table[r]
 * x 10^(3 + d). */
double bl_octave_nominal(int k)
{
    static const double table[10] = { 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0 };
    int r = ((k % 10) + 10) % 10;
    int e = 3 + (k - r) / 10;
    double p = 1.0;
    for (int i = 0; i < (e < 0 ? -e : e); i++) p *= 10.0;
    return e >= 0 ? table[r] * p : table[r] / p;   /* one rounding, as the literal */
}

void bl_octave_opts_default(bl_octave_opts *o)
{
    memset(o, 0, sizeof *o);
    o->ref = BL_OCTAVE_VREF;
    o->tau = 1.0;
}

/* 1 - (1 - e^-r)/r, the weight of the sample-interval slope in the exact recursion; by its
 * series for small r (cancellation otherwise: r = 1e-4 would lose 4 digits). */
static double slope_weight(double r)
{
    if (r < 1e-3) return r / 2 - r * r / 6 + r * r * r / 24 - r * r * r * r / 120;
    return 1.0 + expm1(-r) / r;
}

/* ISO 2631-1:1997 §6.3, exponential running r.m.s.: y(t) = (1/tau) int v^2(s)
 * exp(-(t - s)/tau) ds, i.e. tau y' = v^2 - y.  Over one interval h with x = v^2 linear
 * from x0 to x1 the exact solution is y1 = a y0 + (1 - a) x0 + (x1 - x0) (1 - tau (1 - a)/h), a = exp(-h/tau). */
double bl_octave_running_rms(const double *v, int n, double dt, double tau, double *out)
{
    double r = dt / tau, a = exp(-r), b = -expm1(-r), c = slope_weight(r);
    double y = 0, mx = 0;
    if (n > 0) out[0] = 0;
    for (int i = 1; i < n; i++) {
        double x0 = v[i - 1] * v[i - 1], x1 = v[i] * v[i];
        y = a * y + b * x0 + (x1 - x0) * c;
        if (y < 0) y = 0;          /* rounding only: every term is a non-negative average */
        out[i] = sqrt(y);
        if (out[i] > mx) mx = out[i];
    }
    return mx;
}

/* One-sided bin powers of v: P[j], j = 0..n/2, with sum P = mean(v^2) (Parseval).  With the
 * Hann window the powers are those of w v divided by mean(w^2) = 3/8 (sum of (1 - cos)^2/4
 * over a whole period, n >= 3), so a stationary signal keeps its power. */
static int bin_powers(bl_ctx *ctx, const double *v, int n, int window, double *P)
{
    int nb = n / 2 + 1;
    double *in = fftw_malloc(sizeof(double) * (size_t)n);
    fftw_complex *X = fftw_malloc(sizeof(fftw_complex) * (size_t)nb);
    fftw_plan plan = NULL;
    if (in && X) plan = fftw_plan_dft_r2c_1d(n, in, X, FFTW_ESTIMATE);
    if (!plan) {
        fftw_free(in);
        fftw_free(X);
        return bl_ctx_error(ctx, BL_ENOMEM, "no memory for the FFT of %d samples", n);
    }
    memcpy(in, v, sizeof(double) * (size_t)n);
    if (window == BL_OCTAVE_HANN)
        for (int i = 0; i < n; i++) in[i] *= 0.5 * (1.0 - cos(2.0 * M_PI * i / n));
    fftw_execute(plan);
    /* mean square = (1/n^2) sum_j |X_j|^2 over all n bins; the bins j and n - j of a real
     * signal are conjugate, so the one-sided power doubles every bin but DC and (n even)
     * Nyquist. */
    double s = 1.0 / ((double)n * (double)n) / (window == BL_OCTAVE_HANN ? 3.0 / 8.0 : 1.0);
    for (int j = 0; j < nb; j++) {
        double m2 = X[j][0] * X[j][0] + X[j][1] * X[j][1];
        int twice = j > 0 && !(n % 2 == 0 && j == n / 2);
        P[j] = (twice ? 2.0 : 1.0) * m2 * s;
    }
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(X);
    return 0;
}

/* Power of the bins in [lo, hi]: bin j stands for the strip [(j - 1/2) df, (j + 1/2) df]
 * clipped to [0, fs/2] and counts with the fraction of that strip inside [lo, hi]. */
static double band_power(const double *P, int nb, double df, double fnyq, double lo, double hi)
{
    int j0 = (int)floor(lo / df - 0.5), j1 = (int)ceil(hi / df + 0.5);
    if (j0 < 0) j0 = 0;
    if (j1 > nb - 1) j1 = nb - 1;
    double sum = 0;
    for (int j = j0; j <= j1; j++) {
        double a = fmax(0.0, (j - 0.5) * df), b = fmin(fnyq, (j + 0.5) * df);
        double ov = fmin(b, hi) - fmax(a, lo);
        if (ov > 0 && b > a) sum += P[j] * ov / (b - a);
    }
    return sum;
}

static int check_input(bl_ctx *ctx, const double *v, int n, double dt, const bl_octave_opts *o)
{
    if (n < 8) return bl_ctx_error(ctx, BL_EINVAL, "the signal v has %d samples; at least 8 "
                                   "are needed", n);
    if (!isfinite(dt) || dt <= 0) return bl_ctx_error(ctx, BL_EINVAL, "dt = %g must be a "
                                                      "finite sampling interval > 0 s", dt);
    /* a sampling rate 1/dt or a record n dt out of the double range (dt = 1e-320) would
     * make the band search below run forever (no band ends above an infinite Nyquist) */
    if (!isfinite(1.0 / dt) || !isfinite(n * dt))
        return bl_ctx_error(ctx, BL_EINVAL, "dt = %g s gives a sampling rate %g Hz and a record of "
                            "%g s: out of range", dt, 1.0 / dt, n * dt);
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return bl_ctx_error(ctx, BL_EINVAL, "v[%d] (0-based) = %g is not "
                                                 "finite", i, v[i]);
    if (!isfinite(o->ref) || o->ref < 0) return bl_ctx_error(ctx, BL_EINVAL, "ref = %g must be "
                                                             "a finite reference > 0", o->ref);
    if (!isfinite(o->fmin) || !isfinite(o->fmax) || o->fmin < 0 || o->fmax < 0)
        return bl_ctx_error(ctx, BL_EINVAL, "fmin = %g, fmax = %g must be finite and >= 0 Hz",
                            o->fmin, o->fmax);
    if (o->fmax > 0 && o->fmin > o->fmax)
        return bl_ctx_error(ctx, BL_EINVAL, "fmin = %g Hz is above fmax = %g Hz", o->fmin, o->fmax);
    if (o->window != BL_OCTAVE_RECT && o->window != BL_OCTAVE_HANN)
        return bl_ctx_error(ctx, BL_EINVAL, "window = %d is not BL_OCTAVE_RECT or BL_OCTAVE_HANN", o->window);
    if (!isfinite(o->tau)) return bl_ctx_error(ctx, BL_EINVAL, "tau = %g must be finite", o->tau);
    return 0;
}

/* The bands k with width >= df (resolved by the record) and upper edge <= fs/2, centres in
 * [fmin, fmax]: the first in *k0, their count returned. */
static int band_range(double df, double fnyq, const bl_octave_opts *o, int *k0)
{
    double c = pow(10.0, 1.0 / 20.0) - pow(10.0, -1.0 / 20.0);   /* width / f_m = 0.2316 */
    int k = (int)floor(10.0 * log10(df / c / 1000.0)) - 2, nb = 0;
    *k0 = 0;
    for (;; k++) {
        double lo, hi, fm = bl_octave_centre(k);
        bl_octave_edges(k, &lo, &hi);
        if (hi > fnyq || (o->fmax > 0 && fm > o->fmax)) break;
        if (hi - lo < df || fm < o->fmin) continue;
        if (!nb) *k0 = k;
        nb++;
    }
    return nb;
}

/* The bands to report: *k0 the first, *nb their count; errors when the record resolves none
 * or fmin/fmax exclude all it resolves. */
static int choose_bands(bl_ctx *ctx, int n, double dt, const bl_octave_opts *o, int *k0, int *nb)
{
    double T = n * dt, df = 1.0 / T, fnyq = 0.5 / dt;
    bl_octave_opts all = *o;
    all.fmin = all.fmax = 0;
    int kr, nr = band_range(df, fnyq, &all, &kr);
    if (nr == 0)
        return bl_ctx_error(ctx, BL_EINVAL, "no one-third-octave band is resolved: the record of %d samples "
                            "spans T = %g s (bin width 1/T = %g Hz) at %g samples/s (Nyquist %g Hz); a band "
                            "must be at least 1/T wide (centre >= 4.32/T) and end below Nyquist: a longer "
                            "record or a finer dt", n, T, df, 1.0 / dt, fnyq);
    *nb = band_range(df, fnyq, o, k0);
    if (*nb > 0) return 0;
    char lim[96];
    if (o->fmin > 0 && o->fmax > 0)
        snprintf(lim, sizeof lim, "fmin = %g Hz, fmax = %g Hz exclude", o->fmin, o->fmax);
    else
        snprintf(lim, sizeof lim, "%s = %g Hz excludes", o->fmin > 0 ? "fmin" : "fmax",
                 o->fmin > 0 ? o->fmin : o->fmax);
    return bl_ctx_error(ctx, BL_EINVAL, "%s every resolved band (this record resolves the bands centred "
                        "%g .. %g Hz)", lim, bl_octave_nominal(kr), bl_octave_nominal(kr + nr - 1));
}

static int alloc_result(bl_ctx *ctx, bl_octave *r, int nb, int n, int running)
{
    size_t m = (size_t)(nb > 0 ? nb : 1);
    r->band = bl_calloc(ctx, m, sizeof(int));
    double **arrs[] = { &r->centre, &r->nominal, &r->lower, &r->upper, &r->power, &r->rms, &r->level };
    int ok = r->band != NULL;
    for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++)
        ok &= (*arrs[i] = bl_calloc(ctx, m, sizeof(double))) != NULL;
    if (running) ok &= (r->running = bl_calloc(ctx, (size_t)n, sizeof(double))) != NULL;
    return ok ? 0 : BL_ENOMEM;
}

static double level_of(double rms, double ref)
{
    return rms > 0 ? 20.0 * log10(rms / ref) : -HUGE_VAL;
}

int bl_octave_analyse(bl_ctx *ctx, const double *v, int n, double dt, const bl_octave_opts *opts,
                      bl_octave **out)
{
    bl_octave_opts o;
    if (opts) o = *opts;
    else bl_octave_opts_default(&o);
    if (o.ref == 0) o.ref = BL_OCTAVE_VREF;
    if (o.tau == 0) o.tau = 1.0;
    *out = NULL;
    int st = check_input(ctx, v, n, dt, &o);
    if (st) return st;
    double T = n * dt, df = 1.0 / T, fnyq = 0.5 / dt;
    int k0 = 0, nb = 0;
    st = choose_bands(ctx, n, dt, &o, &k0, &nb);
    if (st) return st;
    bl_octave *r = bl_calloc(ctx, 1, sizeof *r);
    if (!r) return BL_ENOMEM;
    r->ctx = ctx;
    r->n = n, r->dt = dt, r->fs = 1.0 / dt, r->T = T, r->df = df, r->ref = o.ref, r->nbands = nb;
    r->window = o.window;
    r->tau = o.tau > 0 ? o.tau : 0;
    double *P = bl_malloc(ctx, sizeof(double) * (size_t)(n / 2 + 1));
    if (!P || alloc_result(ctx, r, nb, n, o.tau > 0) || bin_powers(ctx, v, n, o.window, P)) {
        bl_free(ctx, P);
        bl_octave_free(&r);
        return ctx->status ? ctx->status : BL_ENOMEM;
    }
    double sum = 0;
    for (int i = 0; i < nb; i++) {
        int k = k0 + i;
        r->band[i] = k;
        r->centre[i] = bl_octave_centre(k);
        r->nominal[i] = bl_octave_nominal(k);
        bl_octave_edges(k, &r->lower[i], &r->upper[i]);
        r->power[i] = band_power(P, n / 2 + 1, df, fnyq, r->lower[i], r->upper[i]);
        r->rms[i] = sqrt(r->power[i]);
        r->level[i] = level_of(r->rms[i], o.ref);
        sum += r->power[i];
    }
    bl_free(ctx, P);
    double ms = 0;
    for (int i = 0; i < n; i++) {
        ms += v[i] * v[i];
        if (fabs(v[i]) > r->peak) r->peak = fabs(v[i]), r->peak_at = i;
    }
    r->rms_total = sqrt(ms / n);
    r->rms_bands = sqrt(sum);
    r->level_total = level_of(r->rms_total, o.ref);
    r->level_bands = level_of(r->rms_bands, o.ref);
    if (r->running) r->running_max = bl_octave_running_rms(v, n, dt, o.tau, r->running);
    *out = r;
    return 0;
}

void bl_octave_free(bl_octave **b)
{
    if (!b || !*b) return;
    bl_octave *r = *b;
    bl_ctx *ctx = r->ctx;
    bl_free(ctx, r->band);
    double *arrs[] = { r->centre, r->nominal, r->lower, r->upper, r->power, r->rms, r->level, r->running };
    for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) bl_free(ctx, arrs[i]);
    bl_free(ctx, r);
    *b = NULL;
}
