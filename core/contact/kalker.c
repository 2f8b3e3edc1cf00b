/*
 * kalker.c -- Kalker's creepage coefficients C11, C22, C23, C33 of the linear theory of
 * rolling contact for elliptic contact areas.
 *
 * Source: J.J. Kalker, "On the rolling contact of two elastic bodies in the presence of
 * dry friction", thesis, Delft 1967; tabulated in Kalker, "Three-dimensional elastic bodies
 * in rolling contact", Kluwer 1990, Table E3 (and in Johnson, "Contact Mechanics", ch. 8).
 * Rows: a/b = 0.1 ... 1.0, then b/a = 0.9 ... 0.1; columns nu = 0, 0.25, 0.5.  The C11,
 * C22, C23 columns agree entry by entry with the copy of Table E3 in the open-source CONTACT
 * program (Vollebregt, src/m_hertz.f90 subroutine linrol; checked in tests/c/test_kalker.c).
 * The C33 column (not in CONTACT) was corrected in the verification pass: rows a/b = 0.8 ...
 * b/a = 0.1 had wrong values (up to 3.3x too large at b/a = 0.1, nu = 0.5); the values now
 * stored agree with an independent boundary-element solution of Kalker's linear theory
 * (tests/data/kalker_linear_bem.py) to within its discretisation error (docs/theory/contact.md).
 *
 * Interpolation: the 19 rows are placed at s = a/b (a <= b) and s = 2 - b/a (a > b), so s
 * runs 0.1 ... 1.9 with s = 1 the circle; each coefficient is interpolated in s by a
 * monotone piecewise cubic Hermite (Fritsch-Carlson) and in nu by the quadratic Lagrange
 * polynomial through nu = 0, 0.25, 0.5.  Both reproduce the table at its nodes.
 */
#include <math.h>

#include "contact.h"

#define NROW 19

/* tab[row][coef][nu]: coef 0 C11, 1 C22, 2 C23, 3 C33; rows a/b = 0.1..1, b/a = 0.9..0.1 */
static const double tab[NROW][4][3] = {
    /* 0.1 */ {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}, {6.42, 8.28, 11.7}},
    /* 0.2 */ {{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}, {3.46, 4.27, 5.66}},
    /* 0.3 */ {{2.68, 3.44, 4.80}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}, {2.49, 2.96, 3.72}},
    /* 0.4 */ {{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.720, 0.823, 0.977}, {2.02, 2.32, 2.77}},
    /* 0.5 */ {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}, {1.74, 1.93, 2.22}},
    /* 0.6 */ {{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.930, 1.03, 1.18}, {1.56, 1.68, 1.86}},
    /* 0.7 */ {{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}, {1.43, 1.50, 1.60}},
    /* 0.8 */ {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.40}, {1.34, 1.37, 1.42}},
    /* 0.9 */ {{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}, {1.27, 1.27, 1.27}},
    /* 1.0 */ {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}, {1.21, 1.19, 1.16}},
    /* b/a 0.9 */ {{3.51, 4.22, 5.30}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}, {1.16, 1.11, 1.06}},
    /* 0.8 */ {{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}, {1.10, 1.04, 0.954}},
    /* 0.7 */ {{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}, {1.05, 0.965, 0.852}},
    /* 0.6 */ {{4.06, 4.78, 5.80}, {4.06, 4.50, 5.04}, {2.01, 2.23, 2.50}, {1.01, 0.892, 0.751}},
    /* 0.5 */ {{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}, {0.958, 0.819, 0.650}},
    /* 0.4 */ {{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.70}, {0.912, 0.747, 0.549}},
    /* 0.3 */ {{5.57, 6.34, 7.34}, {5.57, 6.40, 7.51}, {3.79, 4.32, 5.01}, {0.868, 0.674, 0.446}},
    /* 0.2 */ {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}, {0.828, 0.601, 0.341}},
    /* 0.1 */ {{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}, {0.795, 0.526, 0.228}},
};

/* Abscissa of row i: 0.1, 0.2, ..., 1.9 (uniform). */
static double node_s(int i) { return 0.1 * (i + 1); }

static double to_s(double g)
{
    return g <= 1.0 ? g : 2.0 - 1.0 / g;
}

int bl_kalker_in_range(double g)
{
    return g >= 0.1 - 1e-12 && g <= 10.0 + 1e-9;
}

/* Fritsch-Carlson slope at node i of the values y[0], y[st], y[2 st], ... (one column of the
 * table read in place, stride st) on the uniform grid (step h). */
#define Y(i) y[(size_t)(i) * st]
static double pchip_slope(const double *y, size_t st, int i, double h)
{
    if (i == 0) return (Y(1) - Y(0)) / h;
    if (i == NROW - 1) return (Y(NROW - 1) - Y(NROW - 2)) / h;
    double d0 = (Y(i) - Y(i - 1)) / h, d1 = (Y(i + 1) - Y(i)) / h;
    if (d0 * d1 <= 0) return 0.0;
    return 2.0 * d0 * d1 / (d0 + d1);          /* harmonic mean: monotone */
}

static double interp_s(const double *y, size_t st, double s)
{
    const double h = 0.1;
    if (s <= node_s(0)) return Y(0);
    if (s >= node_s(NROW - 1)) return Y(NROW - 1);
    int i = (int)floor((s - node_s(0)) / h);
    if (i > NROW - 2) i = NROW - 2;
    double t = (s - node_s(i)) / h;
    double m0 = pchip_slope(y, st, i, h) * h, m1 = pchip_slope(y, st, i + 1, h) * h;
    double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * Y(i) + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * Y(i + 1)
           + (t3 - t2) * m1;
}
#undef Y

/* Quadratic Lagrange through nu = 0, 0.25, 0.5. */
static double interp_nu(const double v[3], double nu)
{
    double l0 = (nu - 0.25) * (nu - 0.5) / ((0.0 - 0.25) * (0.0 - 0.5));
    double l1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5));
    double l2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25));
    return l0 * v[0] + l1 * v[1] + l2 * v[2];
}

int bl_kalker_coeffs(bl_ctx *ctx, double g, double nu, bl_kalker *out)
{
    if (!(g > 0) || !isfinite(g))
        return bl_ctx_error(ctx, BL_EINVAL, "kalker: ellipse ratio g = a/b must be > 0 and "
                            "finite, got %g", g);
    if (!(nu >= 0.0 && nu <= 0.5))
        return bl_ctx_error(ctx, BL_EINVAL, "kalker: Poisson ratio nu must be in [0, 0.5] "
                            "(the range of Kalker's table), got %g", nu);
    double s = to_s(g), c[4];
    const size_t row = sizeof tab[0] / sizeof tab[0][0][0];   /* doubles per table row */
    for (int k = 0; k < 4; k++) {
        double v[3];
        for (int j = 0; j < 3; j++) v[j] = interp_s(&tab[0][k][j], row, s);  /* in place */
        c[k] = interp_nu(v, nu);
    }
    out->C11 = c[0];
    out->C22 = c[1];
    out->C23 = c[2];
    out->C33 = c[3];
    return BL_OK;
}
