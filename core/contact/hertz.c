/*
 * hertz.c -- Hertz normal contact of two elastic bodies with an elliptic contact area, and
 * the complete elliptic integrals it needs.
 *
 * Theory (Johnson 1985, "Contact Mechanics", section 4.2): for the gap
 * h = A x^2 + B y^2 and the semi-ellipsoidal pressure p = p0 sqrt(1 - x^2/a^2 - y^2/b^2)
 * with a >= b (so A <= B), the surface displacement inside the ellipse is
 * u = (1/(pi E*)) (L - M x^2 - N y^2); matching u = delta - h gives (eqs. 4.39-4.41)
 *     A     = p0 b (K(e) - E(e)) / (E* e^2 a^2),
 *     B     = p0 b ((a/b)^2 E(e) - K(e)) / (E* e^2 a^2),
 *     delta = p0 b K(e) / E*,        N = (2/3) pi a b p0,
 * with e^2 = 1 - b^2/a^2.  The eccentricity follows from the ratio
 *     A/B = (K - E) / (E/(1-e^2) - K),
 * solved here by a bracketed secant iteration in ln(b/a) started from Greenwood's
 * b/a ~ (A/B)^(2/3).  Then a^3 = 3 N (K - E)/(2 pi E* A e^2), and K_H = N / delta^1.5.
 * K(m), E(m) come from the arithmetic-geometric mean (Abramowitz & Stegun 17.6.1-17.6.4),
 * and from their power series (A&S 17.3.11-12) for small m, where the differences K - E
 * would lose digits.
 */
#include <math.h>

#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Series coefficients c_n = ((2n)! / (2^2n n!^2))^2 of K(m) = pi/2 sum c_n m^n
 * (A&S 17.3.11), n = 0..14: ((2n-1)!!/(2n)!!)^2. */
static double kcoef(int n)
{
    static const double c[15] = {
        1.0, 0.25, 0.140625,
        0.09765625, 0.07476806640625, 0.0605621337890625,
        0.050889015197753906, 0.043878793716430664, 0.03856534603983164,
        0.034399336436763406, 0.031045401134178974, 0.0282872353309358,
        0.025979075503585136, 0.02401911566529691, 0.022334101173471232};
    return c[n];
}

/* For m < 0.05: D1 = (K - E)/m and D2 = (E/(1-m) - K)/m by series (no cancellation):
 * K - E = pi/2 sum_{n>=1} c_n 2n/(2n-1) m^n,  E - (1-m) K = pi/2 sum_{n>=1}
 * (c_{n-1} - c_n 2n/(2n-1)) m^n. */
static void diff_series(double m, double *K, double *E, double *D1, double *D2)
{
    double sk = 0, se = 0, s1 = 0, s3 = 0, mp = 1, mq = 1;   /* mp = m^n, mq = m^(n-1) */
    for (int n = 0; n <= 14; n++) {
        double cn = kcoef(n);
        sk += cn * mp;
        se += (n == 0 ? 1.0 : -cn / (2.0 * n - 1.0)) * mp;
        if (n >= 1) {
            double t = cn * 2.0 * n / (2.0 * n - 1.0);
            s1 += t * mq;
            s3 += (kcoef(n - 1) - t) * mq;
            mq *= m;
        }
        mp *= m;
    }
    *K = M_PI / 2 * sk;
    *E = M_PI / 2 * se;
    *D1 = M_PI / 2 * s1;
    *D2 = M_PI / 2 * s3 / (1.0 - m);
}

/* K, E by the AGM given m and m1 = 1 - m (passed separately so that m -> 1 keeps digits). */
static void ke_agm(double m, double m1, double *K, double *E)
{
    double a = 1.0, b = sqrt(m1), c2sum = 0.5 * m, p2 = 0.5;
    for (int it = 0; it < 40; it++) {
        double c = 0.5 * (a - b);
        double an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
        p2 *= 2.0;
        c2sum += p2 * c * c;
        if (fabs(c) < 1e-15 * a) break;   /* next term c^2 ~ 1e-30: negligible */
    }
    *K = M_PI / (2.0 * a);
    *E = *K * (1.0 - c2sum);
}

int bl_elliptic_ke(double m, double *K, double *E)
{
    if (!(m >= 0.0 && m < 1.0)) return BL_EINVAL;
    if (m < 0.05) {
        double d1, d2;
        diff_series(m, K, E, &d1, &d2);
    } else {
        ke_agm(m, 1.0 - m, K, E);
    }
    return BL_OK;
}

/* For the aspect g = b/a in (0, 1]: K, E and D1 = (K-E)/m, D2 = (E/g^2 - K)/m, m = 1 - g^2. */
static void ellipse_terms(double g, double *K, double *E, double *D1, double *D2)
{
    double m1 = g * g, m = 1.0 - m1;
    if (m < 0.05) {
        diff_series(m, K, E, D1, D2);
        return;
    }
    ke_agm(m, m1, K, E);
    *D1 = (*K - *E) / m;
    *D2 = (*E / m1 - *K) / m;
}

/* f(u) = ln(A/B ratio at g = e^u) - ln r, increasing in u, f(0) = -ln r >= 0. */
static double ratio_residual(double u, double lnr)
{
    double K, E, D1, D2;
    ellipse_terms(exp(u), &K, &E, &D1, &D2);
    return log(D1 / D2) - lnr;
}

/* Solve for g = b/a in (0, 1] given r = A/B in (0, 1]. */
static double solve_aspect(double r)
{
    if (r >= 1.0) return 1.0;
    double lnr = log(r);
    double u = (2.0 / 3.0) * lnr;              /* Greenwood's estimate */
    double f = ratio_residual(u, lnr);
    double ulo, flo, uhi = 0.0, fhi = -lnr;
    if (f < 0) {
        ulo = u; flo = f;
    } else {
        uhi = u; fhi = f;
        ulo = u; flo = f;
        while (flo >= 0) {                      /* expand downwards */
            ulo = 2.0 * ulo - 0.1;
            flo = ratio_residual(ulo, lnr);
            if (ulo < -700) return exp(ulo);
        }
    }
    /* Illinois-modified regula falsi on [ulo, uhi]. */
    int side = 0;
    for (int it = 0; it < 100; it++) {
        double un = (ulo * fhi - uhi * flo) / (fhi - flo);
        double fn = ratio_residual(un, lnr);
        if (fabs(fn) < 1e-15 || fabs(uhi - ulo) < 1e-15) return exp(un);
        if (fn < 0) {
            ulo = un; flo = fn;
            if (side == -1) fhi *= 0.5;
            side = -1;
        } else {
            uhi = un; fhi = fn;
            if (side == 1) flo *= 0.5;
            side = 1;
        }
    }
    return exp(0.5 * (ulo + uhi));
}

double bl_hertz_estar(double E1, double nu1, double E2, double nu2)
{
    return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

void bl_hertz_curvatures(double R1x, double R1y, double R2x, double R2y, double *A, double *B)
{
    double k1x = (R1x == 0 || isinf(R1x)) ? 0.0 : 1.0 / R1x;
    double k1y = (R1y == 0 || isinf(R1y)) ? 0.0 : 1.0 / R1y;
    double k2x = (R2x == 0 || isinf(R2x)) ? 0.0 : 1.0 / R2x;
    double k2y = (R2y == 0 || isinf(R2y)) ? 0.0 : 1.0 / R2y;
    *A = 0.5 * (k1x + k2x);
    *B = 0.5 * (k1y + k2y);
}

static int check_args(bl_ctx *ctx, double A, double B, double Estar)
{
    if (!(A > 0) || !isfinite(A))
        return bl_ctx_error(ctx, BL_EINVAL, "hertz: relative curvature A must be > 0 and "
                            "finite [1/m], got %g (bodies not in convex contact?)", A);
    if (!(B > 0) || !isfinite(B))
        return bl_ctx_error(ctx, BL_EINVAL, "hertz: relative curvature B must be > 0 and "
                            "finite [1/m], got %g (bodies not in convex contact?)", B);
    if (!(Estar > 0) || !isfinite(Estar))
        return bl_ctx_error(ctx, BL_EINVAL, "hertz: contact modulus E* must be > 0 [Pa], "
                            "got %g", Estar);
    return BL_OK;
}

int bl_hertz_solve(bl_ctx *ctx, double A, double B, double Estar, double N, bl_hertz *out)
{
    int st = check_args(ctx, A, B, Estar);
    if (st) return st;
    if (!(N >= 0) || !isfinite(N))
        return bl_ctx_error(ctx, BL_EINVAL, "hertz: normal force N must be >= 0 and finite "
                            "[N], got %g", N);
    int swap = A > B;
    double Amin = swap ? B : A, Bmax = swap ? A : B;
    double g = solve_aspect(Amin / Bmax);
    double K, E, D1, D2;
    ellipse_terms(g, &K, &E, &D1, &D2);
    /* unit-force semi-axis and approach, then scale: a ~ N^(1/3), delta ~ N^(2/3) */
    double a1 = cbrt(3.0 * D1 / (2.0 * M_PI * Estar * Amin));
    double d1 = 3.0 * K / (2.0 * M_PI * a1 * Estar);
    double s = cbrt(N);
    double amaj = a1 * s, amin = g * amaj;
    out->K = pow(d1, -1.5);
    out->delta = d1 * s * s;
    out->p0 = N > 0 ? 3.0 * N / (2.0 * M_PI * amaj * amin) : 0.0;
    out->e = sqrt(fmax(0.0, 1.0 - g * g));
    out->Estar = Estar;
    out->a = swap ? amin : amaj;
    out->b = swap ? amaj : amin;
    return BL_OK;
}

int bl_hertz_from_delta(bl_ctx *ctx, double A, double B, double Estar, double delta,
                        bl_hertz *out)
{
    if (!(delta >= 0) || !isfinite(delta))
        return bl_ctx_error(ctx, BL_EINVAL, "hertz: penetration delta must be >= 0 and "
                            "finite [m], got %g", delta);
    int st = bl_hertz_solve(ctx, A, B, Estar, 0.0, out);
    if (st) return st;
    return bl_hertz_solve(ctx, A, B, Estar, out->K * pow(delta, 1.5), out);
}
