/*
 * test_fastsim_spin.c -- FASTSIM (core/contact/fastsim.c) under COMBINED lateral and spin
 * creepage, the combination the wheels of a running wheelset see, against CONTACT's
 * published reference output (E.A.H. Vollebregt & J.J. Kalker; github.com/eve70a/CONTACT,
 * Apache-2.0), examples/fastsim.ref_out of commit d431cdbd125084c79bd59df83b4ac4c63c570ac9
 * (CONTACT revision 2707, 2025-07-23); data values only, no code taken.
 *
 * The case (examples/fastsim.inp): Hertzian ellipse a = 8 mm (rolling direction), b = 4 mm,
 * FN = 82 kN, G = 82 GPa, nu = 0.28, mu = 0.3, steady rolling, CKSI = 0,
 * CETA = -6.25e-4, CPHI = 6.25e-4 rad/mm.  Printed totals:
 *   case 1, Kalker's EXACT theory (44 x 44 potential contact): FY = -1.494e4 N,
 *           MZ = -4.821e4 N mm;
 *   case 5, FASTSIM, parabolic traction bound, 220 x 220 potential contact (200 x 200
 *           elements over the ellipse): FY = -1.564e4 N, MZ = -3.798e4 N mm, with
 *           CONTACT's simplified-theory flexibilities FLX1-3 = 0.4937e-4, 0.5152e-4,
 *           0.4090e-4 mm^3/N (blended towards one flexibility, docs/theory/contact.md).
 * Checks:
 *   1. ballast's FASTSIM with its own Kalker coefficients on a 200 x 200 grid is within 3 %
 *      of CONTACT's FASTSIM (issue 14's tolerance; measured 1.9 % in FY, 1.1 % in MZ);
 *   2. with CONTACT's printed flexibilities (C11 = 8a/(3 G FLX1), C22 = 8a/(3 G FLX2),
 *      C23 = pi a sqrt(a/b)/(4 G FLX3), the L1-L3 of fastsim.c inverted) the difference left
 *      is the discretisation's: within 1.5 % (measured 1.1 %, 0.9 %);
 *   3. against the exact theory FASTSIM is what it is: FY 6-7 % high, MZ about 21 % low --
 *      CONTACT's own FASTSIM shows the same deficit (FY +4.7 %, MZ -21.2 %); the ratios of
 *      ballast's and CONTACT's FASTSIM to the exact values agree within 3 %.
 * Signs: both print the force on the wheel opposing the creepage (negative FY for
 * negative CETA), as ballast.
 */
#include <math.h>
#include <stdio.h>

#include "bl_test.h"
#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double A = 8e-3, B = 4e-3, FN = 82e3, G = 82e9, NU = 0.28, MU = 0.3;
static const double ETA = -6.25e-4, PHI = 0.625;                    /* -, rad/m */
static const double FY_FS = -1.564e4, MZ_FS = -37.98;               /* case 5 [N, N m] */
static const double FY_EX = -1.494e4, MZ_EX = -48.21;               /* case 1 [N, N m] */

static void run(bl_ctx *ctx, const bl_kalker *k, int grid, bl_creep_output *o)
{
    bl_creep_input in;
    bl_creep_defaults(&in);
    in.a = A, in.b = B, in.N = FN, in.mu = MU, in.G = G, in.nu = NU;
    in.xi = 0, in.eta = ETA, in.phi = PHI;
    in.nx = in.ny = grid;
    in.parabolic = 1;
    ASSERT_EQ_INT(bl_fastsim(ctx, &in, k, o), 0);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_kalker k;
    ASSERT_EQ_INT(bl_kalker_coeffs(ctx, A / B, NU, &k), 0);
    bl_creep_output o;
    run(ctx, &k, 200, &o);
    printf("ballast FASTSIM 200x200, Kalker C: FY %.5g N (CONTACT FASTSIM %.5g, exact %.5g), "
           "MZ %.4g N m (CONTACT FASTSIM %.4g, exact %.4g)\n", o.Fy, FY_FS, FY_EX, o.Mz, MZ_FS,
           MZ_EX);
    ASSERT_NEAR(o.Fy, FY_FS, 0.03);
    ASSERT_NEAR(o.Mz, MZ_FS, 0.03);
    ASSERT_ABS(o.Fx, 0, 1e-9 * FN);                /* no longitudinal creepage: odd in y */
    /* 3. the FASTSIM deficit against the exact theory, as CONTACT's own FASTSIM */
    ASSERT_NEAR(o.Fy / FY_EX, FY_FS / FY_EX, 0.03);
    ASSERT_NEAR(o.Mz / MZ_EX, MZ_FS / MZ_EX, 0.03);

    /* 2. CONTACT's flexibilities [mm^3/N] -> coefficients, in mm and N/mm^2 */
    const double a = 8, b = 4, Gm = 82000, flx[3] = {0.4937e-4, 0.5152e-4, 0.4090e-4};
    bl_kalker kc = k;
    kc.C11 = 8 * a / (3 * Gm * flx[0]);
    kc.C22 = 8 * a / (3 * Gm * flx[1]);
    kc.C23 = M_PI * a * sqrt(a / b) / (4 * Gm * flx[2]);
    run(ctx, &kc, 200, &o);
    printf("ballast FASTSIM 200x200, CONTACT's FLX: FY %.5g N, MZ %.4g N m\n", o.Fy, o.Mz);
    ASSERT_NEAR(o.Fy, FY_FS, 0.015);
    ASSERT_NEAR(o.Mz, MZ_FS, 0.015);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
