/*
 * contact.h -- local wheel/rail contact mechanics: Hertz normal contact, Kalker's linear
 * creep coefficients, creep-force laws (linear, Johnson-Vermeulen, Shen-Hedrick-Elkins) and
 * Kalker's simplified theory FASTSIM.
 *
 * Everything here is a pure function of the contact-patch quantities: no geometry search
 * (that is contact_geometry.h / contact_ecfa.h).  SI units: m, N, Pa, 1/m; creepages are
 * dimensionless (xi, eta) and 1/m (spin phi).
 *
 * Conventions (Kalker 1990, "Three-dimensional elastic bodies in rolling contact"):
 *   x  rolling direction, y lateral, z normal into body 1 (the wheel);
 *   the gap between the undeformed surfaces near the initial contact point is
 *   h(x, y) = A x^2 + B y^2 (A, B > 0: the relative principal curvatures halved);
 *   the Hertz ellipse has semi-axis a along x and b along y;
 *   forces returned by the creep laws act on body 1 (the wheel) and oppose the creepages:
 *   Fx = -G c^2 C11 xi,  Fy = -G c^2 C22 eta - G c^3 C23 phi,  Mz = G c^3 C23 eta - G c^4 C33 phi,
 *   with c = sqrt(a b)  (Kalker's linear theory).
 */
#ifndef BL_CONTACT_H
#define BL_CONTACT_H

#include "ctx.h"

/* ---------------------------------------------------------------- elliptic integrals */

/* Complete elliptic integrals of the first and second kind K(m), E(m) of parameter
 * m = k^2 in [0, 1) by the arithmetic-geometric mean (Abramowitz & Stegun 17.6), with the
 * power series near m = 0.  Returns 0, or BL_EINVAL for m outside [0, 1). */
int bl_elliptic_ke(double m, double *K, double *E);

/* ---------------------------------------------------------------- Hertz (hertz.c) */

typedef struct bl_hertz {
    double a, b;     /* semi-axes [m]: a along x (the direction of curvature A), b along y */
    double delta;    /* approach of distant points (penetration) [m] */
    double p0;       /* maximum pressure [Pa] = 3N/(2 pi a b) */
    double K;        /* Hertz stiffness K_H [N/m^1.5]: N = K_H delta^1.5 */
    double e;        /* eccentricity of the ellipse, sqrt(1 - (minor/major)^2) */
    double Estar;    /* contact modulus E* [Pa] */
} bl_hertz;

/* Contact modulus 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2 (Johnson 1985, eq. 4.22). */
double bl_hertz_estar(double E1, double nu1, double E2, double nu2);

/* Hertz solution for the gap h = A x^2 + B y^2 (A, B > 0 [1/m]) pressed with normal force
 * N > 0 [N] between bodies of contact modulus Estar [Pa] (Johnson 1985, section 4.2,
 * eqs. 4.39-4.41): the eccentricity is solved from B/A (Newton-secant on the exact ratio of
 * complete elliptic integrals), then a, b, delta, p0 and K_H follow.  N = 0 gives
 * a = b = delta = p0 = 0 but still K_H and e.  Errors (BL_EINVAL, message naming the
 * argument) for A, B, Estar <= 0, N < 0 or non-finite input. */
int bl_hertz_solve(bl_ctx *ctx, double A, double B, double Estar, double N, bl_hertz *out);

/* Same, given the penetration delta >= 0 instead of the force (N = K_H delta^1.5). */
int bl_hertz_from_delta(bl_ctx *ctx, double A, double B, double Estar, double delta,
                        bl_hertz *out);

/* Relative curvatures of two bodies: principal radii R1x, R1y (body 1) and R2x, R2y
 * (body 2) with aligned principal axes [m]; 0 or +-inf means flat, negative means concave.
 * A = (1/R1x + 1/R2x)/2, B = (1/R1y + 1/R2y)/2 (Johnson 1985, eq. 4.3 with zero angle). */
void bl_hertz_curvatures(double R1x, double R1y, double R2x, double R2y, double *A, double *B);

/* ---------------------------------------------------------------- Kalker (kalker.c) */

typedef struct bl_kalker {
    double C11, C22, C23, C33;
} bl_kalker;

/* Kalker's creepage coefficients of the linear theory for an elliptic contact with
 * g = a/b (a along the rolling direction) and Poisson ratio nu (Kalker 1967, tabulated in
 * Kalker 1990 Table E3, reproduced in Johnson 1985 ch. 8): interpolated from the published
 * table (piecewise cubic Hermite, monotone, in the abscissa s = a/b for a <= b and
 * s = 2 - b/a for a > b; quadratic Lagrange in nu through nu = 0, 0.25, 0.5).  Exact at
 * the table nodes.  g outside [0.1, 10] is clamped to the table end (message-free; the
 * caller may check bl_kalker_in_range).  Errors: g <= 0, nu outside [0, 0.5]. */
int bl_kalker_coeffs(bl_ctx *ctx, double g, double nu, bl_kalker *out);
/* 1 if g is within the published table (0.1 <= g <= 10), else 0. */
int bl_kalker_in_range(double g);

/* ---------------------------------------------------------------- creep laws (creep.c) */

enum {
    BL_CREEP_LINEAR = 0,        /* Kalker's linear theory, no saturation */
    BL_CREEP_JV = 1,            /* Johnson-Vermeulen cubic saturation of the (xi, eta) force */
    BL_CREEP_SHE = 2,           /* Shen-Hedrick-Elkins: JV cubic on the linear force incl. spin */
    BL_CREEP_FASTSIM = 3        /* Kalker's FASTSIM */
};

typedef struct bl_creep_input {
    double a, b;        /* semi-axes [m] (a along rolling direction x) */
    double N;           /* normal force [N] (>= 0) */
    double mu;          /* friction coefficient [-] */
    double G;           /* combined shear modulus [Pa] */
    double nu;          /* combined Poisson ratio [-] */
    double xi, eta;     /* longitudinal and lateral creepage [-] */
    double phi;         /* spin creepage [1/m] */
    int nx, ny;         /* FASTSIM grid: elements per strip and strips (defaults 20 x 20) */
    int parabolic;      /* FASTSIM traction bound: 1 parabolic (Kalker 1982), 0 elliptic */
} bl_creep_input;

typedef struct bl_creep_output {
    double Fx, Fy;      /* tangential force on the wheel [N] */
    double Mz;          /* spin moment on the wheel [N m] */
    double adhesion;    /* FASTSIM: fraction of the contact area in adhesion (others: -1) */
} bl_creep_output;

/* Fill a bl_creep_input with defaults (mu 0.3, G 8.1e10, nu 0.28, grid 20 x 20, parabolic). */
void bl_creep_defaults(bl_creep_input *in);

/* Creep forces by `method` (BL_CREEP_*).  Validates the input (a, b, G > 0; N, mu >= 0;
 * finite creepages; grid 1..2000) with a message naming the field.  N = 0 gives zero. */
int bl_creep_forces(bl_ctx *ctx, int method, const bl_creep_input *in, bl_creep_output *out);

/* FASTSIM (Kalker 1982, "A fast algorithm for the simplified theory of rolling contact",
 * Vehicle System Dynamics 11): the three flexibilities L1 = 8a/(3 G C11),
 * L2 = 8a/(3 G C22), L3 = pi a sqrt(a/b)/(4 G C23), a strip-wise march from the leading
 * edge with the traction bound mu p(x,y).  Called by bl_creep_forces; public for the
 * benchmark and tests.  k holds the Kalker coefficients (from bl_kalker_coeffs). */
int bl_fastsim(bl_ctx *ctx, const bl_creep_input *in, const bl_kalker *k,
               bl_creep_output *out);

/* Names of the methods ("linear", "johnson_vermeulen", "shen_hedrick_elkins", "fastsim"),
 * indexed by BL_CREEP_* and NULL-terminated (the bindings' choice list), and the lookup;
 * bl_creep_method returns -1 for an unknown name. */
extern const char *const bl_creep_method_names[];
const char *bl_creep_method_name(int method);
int bl_creep_method(const char *name);

#endif
