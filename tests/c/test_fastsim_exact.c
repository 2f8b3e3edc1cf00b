/*
 * test_fastsim_exact.c -- FASTSIM (Kalker's simplified theory, core/contact/fastsim.c) against the
 * EXACT theory of rolling contact for a creep curve: circular Hertz contact, nu = 0, pure
 * longitudinal creepage, Coulomb friction, steady rolling.
 *
 * No published table of CONTACT / FASTSIM creep-curve values could be found (see
 * docs/theory/contact.md, "Published reference values"), so the exact-theory values below
 * are computed independently by a boundary-element solution of Kalker's exact steady-state
 * rolling problem (tests/data/kalker_exact_creep.py, the half-space model of
 * tests/data/kalker_linear_bem.py with the Coulomb bound mu p_n on the Hertz pressure and an
 * adhesion/slip active-set iteration; 52 x 52 grid, converged to ~0.5 %: the 36 x 36 values
 * differ by at most 0.5 %).  For nu = 0 the longitudinal problem decouples from the lateral
 * one (Cerruti's cross term is proportional to nu), so the exact solution has p_y = 0.
 *
 * Abscissa: u = G c^2 C11 xi / (3 mu N) (Kalker's scaled creepage; u = 1 is the onset of
 * full sliding in the Johnson-Vermeulen cubic).  Checks:
 *  1. small u: FASTSIM and the exact theory both follow the linear theory (C11);
 *  2. the curve: FASTSIM (parabolic bound, Kalker 1982; 60 x 60) lies BELOW the exact
 *     theory in the transition region (measured: by 0.038 mu N at most, at u = 0.5, i.e.
 *     4 %; the simplified theory replaces the half-space by independent springs) and within
 *     0.06 mu N of it everywhere (tolerance = measured deficit + BEM error ~0.005 + margin;
 *     a wrong flexibility or bound in FASTSIM shifts the curve by more);
 *  3. saturation: both reach mu N at u = 1.
 */
#include <math.h>
#include <stdio.h>

#include "bl_test.h"
#include "contact.h"

/* u, exact F/(mu N) (BEM 52 x 52) */
static const double exact[][2] = {
    {0.05, 0.1447}, {0.10, 0.2761}, {0.20, 0.5006}, {0.30, 0.6769},
    {0.40, 0.8092}, {0.50, 0.9023}, {0.70, 0.9909}, {1.00, 1.0000},
};

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    bl_creep_input in;
    bl_creep_defaults(&in);
    in.a = in.b = 6e-3;
    in.N = 8e4;
    in.mu = 0.3;
    in.G = 8.2e10;
    in.nu = 0.0;
    in.nx = in.ny = 60;
    bl_kalker k;
    ASSERT_EQ_INT(bl_kalker_coeffs(ctx, 1.0, 0.0, &k), 0);
    double c2 = in.a * in.b, worst = 0, uworst = 0;
    for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++) {
        double u = exact[i][0];
        in.xi = u * 3 * in.mu * in.N / (in.G * c2 * k.C11);
        bl_creep_output o;
        ASSERT_EQ_INT(bl_creep_forces(ctx, BL_CREEP_FASTSIM, &in, &o), 0);
        double f = -o.Fx / (in.mu * in.N);
        printf("u = %.2f: FASTSIM %.4f  exact %.4f  (diff %+.4f)\n", u, f, exact[i][1],
               f - exact[i][1]);
        if (fabs(f - exact[i][1]) > worst) worst = fabs(f - exact[i][1]), uworst = u;
        ASSERT_ABS(f, exact[i][1], 0.06);
        if (u <= 0.05) ASSERT_NEAR(f, exact[i][1], 0.03);   /* linear range: both ~ C11 */
        if (u >= 0.1 && u <= 0.7) ASSERT_TRUE(f < exact[i][1]);
        if (u >= 1.0) ASSERT_ABS(f, 1.0, 2e-3);
    }
    printf("largest |FASTSIM - exact| = %.4f mu N at u = %.2f\n", worst, uworst);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
