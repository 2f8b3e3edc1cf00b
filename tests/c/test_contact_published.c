/*
 * test_contact_published.c -- FASTSIM (core/contact/fastsim.c) and the Kalker coefficients
 * (core/contact/kalker.c) against PUBLISHED numbers:
 *
 *  A. Kalker's own FASTSIM results in nondimensional form (Kalker 1982, "A fast algorithm
 *     for the simplified theory of rolling contact", Vehicle System Dynamics 11, 1-13), as
 *     quoted with the inputs in github.com/criogenox/C_Normal_Tangential_Railway_Contact
 *     (MIT licence), tang_fastsim/tests/test_paper.cpp, commit
 *     4f23f10cecedbc733e4043c04b3d03e63dde0fcf.  Data values only; no code taken.
 *  B. CONTACT (E.A.H. Vollebregt & J.J. Kalker; github.com/eve70a/CONTACT, Apache-2.0)
 *     reference output examples/tractcurv.ref_out (input examples/tractcurv.inp), stored
 *     version commit 424e4e6077facc8ac54d70114caf6a1dc2c1e931, CONTACT revision 2356
 *     (2023-05-10): traction curve Fx/(mu N) vs longitudinal creepage for the Eurosprinter
 *     case (Polach 2005, Vollebregt 2014): Hertz, FN = 106.7 kN, a = 6.304 mm (rolling),
 *     b = 12.61 mm (a/b = 0.5), nu = 0.28, G = 82 GPa, Coulomb mu = 0.33, steady rolling,
 *     48 x 44 grid (DX = 0.2889 mm, DY = 0.6304 mm).  Series 1 (cases 1-12) = Kalker's
 *     EXACT theory; series 3 (cases 62-73) = original FASTSIM, parabolic traction bound
 *     (B=3), no slope reduction (K0 = ALFA = 1), flexibility printed FLX1 = 0.5491e-4 mm^3/N.
 *  C. CONTACT reference output examples/fastsim.ref_out (same commit and revision): the
 *     printed FASTSIM flexibilities FLX1-3 at a/b = 2, nu = 0.28 (C11, C22, C23; part C
 *     below).  Kalker's C33 could NOT be checked against CONTACT: CONTACT has no C33, and
 *     none of the 18 example inputs (examples/NAME.inp) nor testbank/testbank.inp has a
 *     (near) pure-spin case in the linear regime: every spin case there is combined with
 *     xi or eta, and is in partial slip or (testbank "non-quasi-identical" cases) has
 *     dissimilar materials, outside Kalker's linear theory.
 *
 * Mapping of Kalker's nondimensional FASTSIM inputs (read from the criogenox port, which
 * reproduces the paper's values): coordinates scaled by a and b (unit circle), traction
 * by the parabolic bound mu 2N/(pi a b), force T = F/(mu N).  The strip march
 *     dP/dx = -(ux - fx y),   dP/dx (lateral) = -(uy + fy x),   |P| <= 1 - x^2 - y^2
 * equals ballast's with  ux = a xi/(L1 mu p'),  uy = a eta/(L2 mu p'),
 * fy = a^2 phi/(L3 mu p'),  fx = a b phi/(L3 mu p'),  p' = 2N/(pi a b), i.e.
 *     ux = 3 pi G a b C11 xi/(16 mu N),  uy = 3 pi G a b C22 eta/(16 mu N),
 *     fy = 2 G (ab)^1.5 C23 phi/(mu N),  fx = fy b/a.
 * fx = fy b/a fixes a/b: (fx, fy) = (2, 4) means a/b = 2, (2, 1) means a/b = 0.5.  The
 * coefficients cancel (ballast's L's are built from the same C's), so the test does not
 * depend on the table values.  Sign: ballast's force opposes the creepage, Kalker's Tx is
 * printed with the opposite sign (the port flips it): Fx/(mu N) = -Tx, Fy/(mu N) = +Ty.
 * Grid: mx = 5 equal elements per strip, tractions at element centres -- as ballast.  In y
 * Kalker's program (cases with |ux| <= |fx| and |uy| <= |fy|) places a strip boundary at
 * y = ux/fx and refines the strips next to it until their half-width is below TOL (the
 * "TOL" column); otherwise it uses my = 5 uniform strips.  Ballast has uniform strips only,
 * so only the uniform case N4 is reproduced on the SAME grid; for N0-N3 the strip layout
 * differs (see tolerances).  (Helper check during this verification: a re-implementation
 * of that adaptive layout around ballast's strip march reproduced N0-N3 to 1e-4, which
 * confirms the mapping; the converged values, 400 x 400, are quite different, e.g. N2
 * Tx = 0.5228, Ty = 0.2284, so the 1982 numbers are grid-specific, 5 x 5, values.)
 */
#include <math.h>
#include <stdio.h>

#include "bl_test.h"
#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---------------------------------------------------------------- A. Kalker 1982 */

/* ux, uy, fx, fy, TOL, uniform-strip case?, published Tx, Ty (mx = my = 5) */
static const struct { double ux, uy, fx, fy, tol; int uniform; double Tx, Ty; } k82[] = {
    {0, -2, 2, 4, 3.00, 0, 0.0, 0.1843},      /* N0 */
    {0, -2, 2, 4, 0.09, 0, 0.0, 0.1850},      /* N1 */
    {1, -2, 2, 4, 0.09, 0, 0.5720, 0.1838},   /* N2 */
    {1, -2, 2, 4, 3.00, 0, 0.5684, 0.1857},   /* N3 */
    {1, -2, 2, 1, 0.09, 1, 0.4530, 0.8299},   /* N4: |uy| > |fy| -> uniform strips */
};

static void test_kalker1982(bl_ctx *ctx)
{
    for (size_t i = 0; i < sizeof k82 / sizeof k82[0]; i++) {
        double g = k82[i].fy / k82[i].fx;   /* a/b from fx = fy b/a */
        bl_creep_input in;
        bl_creep_defaults(&in);
        in.b = 5e-3;
        in.a = g * in.b;
        in.N = 1e4;
        in.mu = 0.3;
        in.G = 8e10;
        in.nu = 0.28;
        in.nx = in.ny = 5;
        bl_kalker k;
        ASSERT_EQ_INT(bl_kalker_coeffs(ctx, g, in.nu, &k), 0);
        double muN = in.mu * in.N, ab = in.a * in.b;
        in.xi = k82[i].ux * 16 * muN / (3 * M_PI * in.G * ab * k.C11);
        in.eta = k82[i].uy * 16 * muN / (3 * M_PI * in.G * ab * k.C22);
        in.phi = k82[i].fy * muN / (2 * pow(ab, 1.5) * in.G * k.C23);
        /* the implied fx = a b phi/(L3 mu p') must be Kalker's fx */
        double L3 = M_PI * in.a * sqrt(in.a / in.b) / (4 * in.G * k.C23);
        double pp = 2 * in.N / (M_PI * ab);
        ASSERT_NEAR(in.a * in.b * in.phi / (L3 * in.mu * pp), k82[i].fx, 1e-12);
        bl_creep_output o;
        ASSERT_EQ_INT(bl_fastsim(ctx, &in, &k, &o), 0);
        double tx = -o.Fx / muN, ty = o.Fy / muN;
        printf("Kalker 1982 N%zu (ux %g uy %g fx %g fy %g, %s): ballast Tx %.4f Ty %.4f, "
               "published %.4f %.4f\n", i, k82[i].ux, k82[i].uy, k82[i].fx, k82[i].fy,
               k82[i].uniform ? "same 5x5 grid" : "uniform 5x5 vs Kalker's adaptive strips",
               tx, ty, k82[i].Tx, k82[i].Ty);
        if (k82[i].ux == 0) ASSERT_ABS(o.Fx, 0.0, 1e-12 * muN);   /* odd in y: Tx = 0 */
        if (k82[i].uniform) {
            /* Same grid: measured |dTx| = 0.0006, |dTy| = 0.0015.  The published values
             * are 4-digit prints; the residual 0.0015 in Ty is not explained by the
             * algorithm as described (a faithful re-implementation gives ballast's
             * 0.8314 too) -- tolerance 0.002 = that residual + print rounding. */
            ASSERT_ABS(tx, k82[i].Tx, 0.002);
            ASSERT_ABS(ty, k82[i].Ty, 0.002);
        } else {
            /* Different y layout on a 5-strip grid: the y-quadrature itself moves the
             * result by this much -- Kalker's own two layouts (TOL 3 vs 0.09) differ by
             * 0.0036 in Tx and 0.0019 in Ty; ballast's 5 uniform strips differ from his
             * by 0.006 at most (measured: 0.0063 Ty N0, 0.0060 Tx/Ty N2).  Tolerance
             * 0.008 = that layout effect + rounding; a wrong mapping (a factor in ux,
             * uy or the spin term) moves Tx, Ty by > 0.03. */
            ASSERT_ABS(tx, k82[i].Tx, 0.008);
            ASSERT_ABS(ty, k82[i].Ty, 0.008);
        }
    }
}

/* ---------------------------------------------------------------- B. CONTACT tractcurv */

/* CKSI; exact theory FX/FSTAT/FN (series 1, cases 1-12); FASTSIM (series 3, cases 61-72,
 * parabolic bound; case 61 = CKSI 1e-5 not transcribed: -1 marks "not used").  Printed
 * with a minus sign (force on body 1 opposing the creepage), magnitudes stored here. */
static const double tc[][3] = {
    {1.0e-5, 7.015e-3, -1},
    {4.0e-4, 0.2588, 0.2577},
    {8.0e-4, 0.4742, 0.4653},
    {1.2e-3, 0.6482, 0.6281},
    {1.6e-3, 0.7831, 0.7521},
    {2.0e-3, 0.8816, 0.8433},
    {2.4e-3, 0.9467, 0.9075},
    {2.8e-3, 0.9832, 0.9505},
    {3.2e-3, 0.9976, 0.9770},
    {3.6e-3, 0.9991, 0.9915},
    {4.0e-3, 0.9993, 0.9978},
    {4.4e-3, 0.9994, 0.9998},
};
#define FLX1_CONTACT 0.5491e-4   /* mm^3/N, printed by CONTACT for series 3 */

static bl_creep_input tractcurv_input(void)
{
    bl_creep_input in;
    bl_creep_defaults(&in);
    in.a = 6.304e-3;
    in.b = 12.61e-3;
    in.N = 106700;
    in.mu = 0.33;
    in.G = 82e9;
    in.nu = 0.28;
    in.nx = in.ny = 100;
    in.parabolic = 1;
    return in;
}

static void test_tractcurv(bl_ctx *ctx)
{
    bl_creep_input in = tractcurv_input();
    bl_kalker k;
    ASSERT_EQ_INT(bl_kalker_coeffs(ctx, in.a / in.b, in.nu, &k), 0);

    /* C11 behind CONTACT's flexibility: L1 = 8a/(3 G C11) -> C11 = 8a/(3 G FLX1) (mm,
     * N/mm^2).  CONTACT interpolates 1/C quadratically in nu (m_hertz.f90, linrol), ballast
     * C itself, through the same table nodes (2.88, 3.62, 4.83 at a/b = 0.5): */
    double c11_contact = 8 * 6.304 / (3 * 82000.0 * FLX1_CONTACT);
    double l0 = (0.28 - 0.25) * (0.28 - 0.5) / ((0 - 0.25) * (0 - 0.5));
    double l1 = 0.28 * (0.28 - 0.5) / (0.25 * (0.25 - 0.5));
    double l2 = 0.28 * (0.28 - 0.25) / (0.5 * 0.25);
    double c11_inv = 1 / (l0 / 2.88 + l1 / 3.62 + l2 / 4.83);
    printf("C11(a/b = 0.5, nu = 0.28): ballast %.4f, from CONTACT's FLX1 %.4f, 1/C-interp %.4f\n",
           k.C11, c11_contact, c11_inv);
    ASSERT_NEAR(c11_contact, c11_inv, 5e-4);   /* FLX1 printed to 4 digits: 2e-4 */
    ASSERT_NEAR(k.C11, c11_contact, 4e-3);     /* measured 0.19 %: C vs 1/C interpolation */

    /* Linear regime, exact theory case 1 (CKSI 1e-5, 1382 of 1384 elements in adhesion):
     * C11_eff = |FX|/(G a b CKSI) = 247.0 N / ...  CONTACT's 48 x 44 BEM is stiffer than
     * Kalker's table by its discretisation error (the BEM of tests/data/kalker_linear_bem.py
     * shows 1.3-3.5 % on ~1000-2000 elements); tolerance 3 %. */
    double c11_exact = 247.0 / (82000.0 * 6.304 * 12.61 * 1e-5);
    printf("C11 from CONTACT exact case 1: %.4f (ballast table %.4f, ratio %.4f)\n",
           c11_exact, k.C11, c11_exact / k.C11);
    ASSERT_NEAR(c11_exact, k.C11, 0.03);

    /* FASTSIM with CONTACT's own flexibility (C11 from FLX1) so that only the
     * discretisation differs from CONTACT's FASTSIM series. */
    bl_kalker kc = k;
    kc.C11 = c11_contact;
    double muN = in.mu * in.N, dev_fs = 0, dev_ex = 0, dev_cfs = 0;
    for (size_t i = 0; i < sizeof tc / sizeof tc[0]; i++) {
        in.xi = tc[i][0];
        bl_creep_output o, oc;
        ASSERT_EQ_INT(bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &o), 0);
        ASSERT_EQ_INT(bl_fastsim(ctx, &in, &kc, &oc), 0);
        double f = -o.Fx / muN, fc = -oc.Fx / muN, ex = tc[i][1], fs = tc[i][2];
        printf("CKSI %.1e: ballast FASTSIM %.4f (with CONTACT's L1 %.4f)  CONTACT FASTSIM "
               "%7.4f  CONTACT exact %.4f\n", tc[i][0], f, fc, fs >= 0 ? fs : NAN, ex);
        if (fs >= 0) {
            /* 1. against CONTACT's FASTSIM: same simplified theory, same bound, same L1;
             * the two differ in the discretisation only -- ballast: equal elements per
             * strip from the exact leading edge (converged: 48 x 44, 100 x 100 and
             * 400 x 400 agree to 2e-4); CONTACT: rectangular 48 x 44 grid, elements
             * selected by the discrete Hertz area (1376 elements vs pi a b).  Measured:
             * CONTACT is HIGHER by 0.0127 mu N at most (CKSI 1.2e-3, 2.0 %), 0.0068 at
             * 4e-4 (2.7 % of the force, i.e. in the linear slope), -> 0 at saturation.
             * Cause, from CONTACT's source (src/m_solvpt.f90, modif_fastsim, run here
             * with k_eff = 1 = plain FASTSIM): its rows march from the first interior
             * element with a full step xi*DX of displacement wherever the true leading
             * edge lies, i.e. about DX/2 = 0.144 mm more adhesion path per strip, a
             * first-order grid error: slope x (1 + 3 pi DX/(16 a)) = 1.027.  A Python
             * emulation of that scheme (outside the repository) reproduced all ten
             * CONTACT values to 1e-4 and, refined 8x, fell to within 1e-3 of the
             * continuous FASTSIM, which ballast matches to 1e-4.  Tolerance 0.015 mu N:
             * the artefact (<= 0.0128) plus the C11 interpolation difference. */
            ASSERT_ABS(fc, fs, 0.015);
            if (fabs(fc - fs) > dev_fs) dev_fs = fabs(fc - fs);
            /* 2. against CONTACT's exact theory: FASTSIM is known to fall below it in the
             * transition; CONTACT's own FASTSIM series shows |FASTSIM - exact| up to
             * 0.039 mu N here (CKSI 2.4e-3).  Tolerance per point: CONTACT's own
             * FASTSIM-vs-exact deviation at that creepage + the 0.015 of check 1. */
            ASSERT_ABS(f, ex, fabs(fs - ex) + 0.015);
            if (tc[i][0] >= 4e-4 && tc[i][0] <= 3.2e-3) ASSERT_TRUE(f < ex);
            if (fabs(f - ex) > dev_ex) dev_ex = fabs(f - ex);
            if (fabs(fs - ex) > dev_cfs) dev_cfs = fabs(fs - ex);
        } else {
            /* linear regime: FASTSIM = linear theory (C11 table) to the y-quadrature
             * error; exact CONTACT is 1.3 % stiffer (above). */
            ASSERT_NEAR(f, ex, 0.03);
        }
    }
    printf("max |ballast - CONTACT FASTSIM| = %.4f mu N; max |ballast FASTSIM - exact| = "
           "%.4f mu N; max |CONTACT FASTSIM - exact| = %.4f mu N\n", dev_fs, dev_ex, dev_cfs);
    /* saturation: both FASTSIMs reach mu N */
    in.xi = 4.8e-3;
    bl_creep_output o;
    bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &o);
    ASSERT_ABS(-o.Fx / muN, 1.000, 1e-3);   /* CONTACT case 73: -1.000 */
}

/* ---------------------------------------------------------------- C. CONTACT fastsim.inp */

/* CONTACT examples/fastsim.ref_out (input examples/fastsim.inp), stored version commit
 * 424e4e6077facc8ac54d70114caf6a1dc2c1e931, revision 2356: Hertz, a = 8 mm, b = 4 mm
 * (a/b = 2), nu = 0.28, G = 82 GPa, FN = 82 kN, mu = 0.3, CKSI = 0, CETA = -6.25e-4,
 * CPHI = 6.25e-4 rad/mm.  Cases 2-3 (FASTSIM) print FLX1-3 = 0.4914e-4, 0.5122e-4,
 * 0.4095e-4 mm^3/N.  These are NOT the plain Kalker flexibilities: CONTACT's simpflex
 * (src/m_hertz.f90, commit 0ecc556a) blends each L_i towards one combined flexibility
 * L_crss = (xi^2 + eta^2 + (phi f4/f3)^2)/(xi^2/L1 + eta^2/L2 + (phi f4/f3)^2/L3),
 * f3 = 8a/3, f4 = pi a^2/4, with weight w = min(1, f_crp/3), f_crp = |creepage|/|ch|,
 * ch_i = mu FN/(c^2 G C11), mu FN/(c^2 G C22), mu FN/(c^3 G C23), c = sqrt(ab) -- here
 * w = 0.110.  Rebuilt from ballast's C11, C22, C23 this reproduces the printed values,
 * which checks the a > b half of the table (C22, C23 had no published check here) and the
 * L1-L3 formulas of core/contact/fastsim.c.  No C33: CONTACT has no C33 (linrol returns C11,
 * C22, C23 only), and case 1 (exact theory) is 72 % slip (356 of 1276 elements in
 * adhesion), far from the linear regime, so its MZ = -4.821e4 N mm gives no C33. */
static void test_fastsim_flx(bl_ctx *ctx)
{
    const double a = 8, b = 4, G = 82000, FN = 82000, mu = 0.3;   /* mm, N/mm^2, N */
    const double xi = 0, eta = -6.25e-4, phi = 6.25e-4;             /* -, -, rad/mm */
    const double flx[3] = {0.4914e-4, 0.5122e-4, 0.4095e-4};       /* printed, mm^3/N */
    bl_kalker k;
    ASSERT_EQ_INT(bl_kalker_coeffs(ctx, a / b, 0.28, &k), 0);
    double L[3] = {8 * a / (3 * G * k.C11), 8 * a / (3 * G * k.C22),
                   M_PI * a * sqrt(a / b) / (4 * G * k.C23)};
    double c = sqrt(a * b), f3 = 8 * a / 3, f4 = M_PI * a * a / 4, s = phi * f4 / f3;
    double ch[3] = {mu * FN / (c * c * G * k.C11), mu * FN / (c * c * G * k.C22),
                    mu * FN / (c * c * c * G * k.C23)};
    double lc = (xi * xi + eta * eta + s * s) / (xi * xi / L[0] + eta * eta / L[1] + s * s / L[2]);
    double fcrp = sqrt((xi * xi + eta * eta + phi * phi)
                       / (ch[0] * ch[0] + ch[1] * ch[1] + ch[2] * ch[2]));
    double w = fmin(1.0, fcrp / 3.0);
    printf("fastsim.ref_out a/b = 2: ballast C11 %.4f C22 %.4f C23 %.4f; blend weight %.4f\n",
           k.C11, k.C22, k.C23, w);
    ASSERT_ABS(w, 0.110, 0.001);
    for (int i = 0; i < 3; i++) {
        double lb = (1 - w) * L[i] + w * lc;
        printf("  FLX%d: rebuilt %.4e (unblended %.4e), CONTACT %.4e\n", i + 1, lb, L[i], flx[i]);
        /* FLX printed to 4 digits (<= 1.1e-4 relative); CONTACT interpolates 1/C in nu,
         * ballast C (row b/a = 0.5 is a table node, so only the nu interpolation differs:
         * 0.05 % for C11, 0.02 % for C22, C23).  Measured <= 0.06 %; tolerance 0.15 %. */
        ASSERT_NEAR(lb, flx[i], 1.5e-3);
    }
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    test_kalker1982(ctx);
    test_tractcurv(ctx);
    test_fastsim_flx(ctx);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
