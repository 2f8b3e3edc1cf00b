/*
 * test_kalker.c -- Kalker's linear-theory creepage coefficients (core/contact/kalker.c).
 *  1. C11, C22, C23: EVERY entry of the stored table (19 rows x 3 nu) against the copy of
 *     Kalker's Table E3 (Kalker 1990, "Three-dimensional elastic bodies in rolling contact",
 *     Kluwer, App. E) in the open-source CONTACT program: E.A.H. Vollebregt, CONTACT
 *     (github.com/eve70a/CONTACT, Apache 2.0), src/m_hertz.f90, subroutine linrol, DATA
 *     statement cij(2,10,3,3).  (src/usetab_table.f90 of the same program has a second copy
 *     with one typo, C23(a/b = 0.8, nu = 0.25) = 1.15 for 1.25; m_hertz.f90 agrees with the
 *     smooth trend and with the independent solution below.)
 *  2. C33 (absent from CONTACT): no published copy of the column was found with the search
 *     tools (docs/theory/contact.md lists what was searched).  Every entry is checked against
 *     an independent boundary-element solution of Kalker's linear theory,
 *     tests/data/kalker_linear_bem.py (M = 36); its accuracy is established on the same runs
 *     by C11, C22, C23, which deviate from the CONTACT copy by at most 3.5 % (column 4 below
 *     is the largest such deviation on each row), so C33 must agree to that accuracy.  The C33 column
 *     held before this check (rows a/b = 0.8 ... b/a = 0.1) fails this by up to 230 %.
 *  3. C33 for a/b -> 0 against the strip limit pi^2/(16 (1 - nu) g) (each strip y a 2D
 *     rolling contact with creepage -phi y; derived in docs/theory/contact.md from Kalker's
 *     asymptote C11 -> pi^2/(4 (1 - nu)), the one used by CONTACT's linrol for g < 0.1).
 *  4. Interpolation between nodes; C11 = C22 for nu = 0 (Kalker 1990 sec. 2.3); errors.
 */
#include <math.h>

#include "bl_test.h"
#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* node g of row i (ballast order: a/b = 0.1 ... 1, then b/a = 0.9 ... 0.1) */
static double row_g(int i) { return i < 10 ? 0.1 * (i + 1) : 1.0 / (0.1 * (19 - i)); }

/* CONTACT src/m_hertz.f90 linrol: {C11, C22, C23} x {nu = 0, 0.25, 0.5} */
static const double contact_tab[19][3][3] = {
    /* a/b 0.1 */ {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}},
    /* 0.2     */ {{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}},
    /* 0.3     */ {{2.68, 3.44, 4.8}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}},
    /* 0.4     */ {{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.72, 0.823, 0.977}},
    /* 0.5     */ {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}},
    /* 0.6     */ {{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.93, 1.03, 1.18}},
    /* 0.7     */ {{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}},
    /* 0.8     */ {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.4}},
    /* 0.9     */ {{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}},
    /* 1.0     */ {{3.4, 4.12, 5.2}, {3.4, 3.67, 3.98}, {1.33, 1.47, 1.63}},
    /* b/a 0.9 */ {{3.51, 4.22, 5.3}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}},
    /* 0.8     */ {{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}},
    /* 0.7     */ {{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}},
    /* 0.6     */ {{4.06, 4.78, 5.8}, {4.06, 4.5, 5.04}, {2.01, 2.23, 2.5}},
    /* 0.5     */ {{4.37, 5.1, 6.11}, {4.37, 4.9, 5.56}, {2.35, 2.62, 2.96}},
    /* 0.4     */ {{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.7}},
    /* 0.3     */ {{5.57, 6.34, 7.34}, {5.57, 6.4, 7.51}, {3.79, 4.32, 5.01}},
    /* 0.2     */ {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}},
    /* 0.1     */ {{10.7, 11.7, 12.9}, {10.7, 12.8, 16}, {12.2, 14.6, 18}},
};

/* tests/data/kalker_linear_bem.py 36: C33 at nu = 0, 0.25, 0.5 and the largest relative
 * deviation of the same run's C11, C22, C23 (all nu) from contact_tab on that row */
static const double bem_c33[19][4] = {
    /* a/b 0.1 */ {6.516, 8.393, 11.813, 0.0299},
    /* 0.2     */ {3.535, 4.368, 5.784, 0.0352},
    /* 0.3     */ {2.555, 3.032, 3.801, 0.0329},
    /* 0.4     */ {2.049, 2.346, 2.806, 0.0264},
    /* 0.5     */ {1.772, 1.964, 2.255, 0.0254},
    /* 0.6     */ {1.570, 1.691, 1.871, 0.0237},
    /* 0.7     */ {1.446, 1.517, 1.624, 0.0217},
    /* 0.8     */ {1.350, 1.384, 1.437, 0.0240},
    /* 0.9     */ {1.271, 1.274, 1.282, 0.0184},
    /* 1.0     */ {1.216, 1.196, 1.173, 0.0211},
    /* b/a 0.9 */ {1.163, 1.121, 1.069, 0.0208},
    /* 0.8     */ {1.100, 1.033, 0.951, 0.0160},
    /* 0.7     */ {1.050, 0.961, 0.851, 0.0164},
    /* 0.6     */ {0.997, 0.885, 0.746, 0.0204},
    /* 0.5     */ {0.953, 0.819, 0.654, 0.0200},
    /* 0.4     */ {0.902, 0.741, 0.548, 0.0208},
    /* 0.3     */ {0.853, 0.667, 0.446, 0.0153},
    /* 0.2     */ {0.808, 0.590, 0.338, 0.0126},
    /* 0.1     */ {0.779, 0.521, 0.231, 0.0238},
};

static void test_contact_copy(bl_ctx *ctx)
{
    const double nus[3] = {0.0, 0.25, 0.5};
    for (int i = 0; i < 19; i++)
        for (int j = 0; j < 3; j++) {
            bl_kalker k;
            ASSERT_EQ_INT(bl_kalker_coeffs(ctx, row_g(i), nus[j], &k), 0);
            ASSERT_NEAR(k.C11, contact_tab[i][0][j], 1e-9);
            ASSERT_NEAR(k.C22, contact_tab[i][1][j], 1e-9);
            ASSERT_NEAR(k.C23, contact_tab[i][2][j], 1e-9);
        }
}

static void test_c33_bem(bl_ctx *ctx)
{
    const double nus[3] = {0.0, 0.25, 0.5};
    double devmax = 0, worst = 0;
    for (int i = 0; i < 19; i++)
        if (bem_c33[i][3] > devmax) devmax = bem_c33[i][3];
    ASSERT_TRUE(devmax < 0.036);    /* BEM accuracy demonstrated on C11, C22, C23 */
    for (int i = 0; i < 19; i++)
        for (int j = 0; j < 3; j++) {
            bl_kalker k;
            bl_kalker_coeffs(ctx, row_g(i), nus[j], &k);
            double d = fabs(k.C33 / bem_c33[i][j] - 1);
            if (d > worst) worst = d;
            ASSERT_NEAR(k.C33, bem_c33[i][j], devmax);   /* the tolerance IS that accuracy */
        }
    printf("C33: max deviation from the BEM solution %.2f %% (BEM C11-C23 accuracy %.2f %%)\n",
           100 * worst, 100 * devmax);
}

static void test_c33_strip_limit(bl_ctx *ctx)
{
    /* a/b = 0.1: within 6 % of the leading-order strip limit (C11 at this row is within
     * 1.7 % of its own limit pi^2/(4(1-nu)); the limit has O(g ln g) corrections) */
    const double nus[3] = {0.0, 0.25, 0.5};
    for (int j = 0; j < 3; j++) {
        bl_kalker k;
        bl_kalker_coeffs(ctx, 0.1, nus[j], &k);
        ASSERT_NEAR(k.C33, M_PI * M_PI / (16 * (1 - nus[j]) * 0.1), 0.06);
        ASSERT_NEAR(k.C11, M_PI * M_PI / (4 * (1 - nus[j])), 0.02);
    }
}

/* {g = a/b, nu, C11, C22, C23, C33}: a sample of nodes (C11-C23 as in CONTACT, C33 as
 * stored after the check above) */
static const double nodes[][6] = {
    {0.1, 0.0, 2.51, 2.51, 0.334, 6.42},   {0.1, 0.25, 3.31, 2.52, 0.473, 8.28},
    {0.1, 0.5, 4.85, 2.53, 0.731, 11.7},   {0.5, 0.0, 2.88, 2.88, 0.827, 1.74},
    {0.5, 0.25, 3.62, 3.01, 0.929, 1.93},  {0.5, 0.5, 4.83, 3.14, 1.07, 2.22},
    {1.0, 0.0, 3.40, 3.40, 1.33, 1.21},    {1.0, 0.25, 4.12, 3.67, 1.47, 1.19},
    {1.0, 0.5, 5.20, 3.98, 1.63, 1.16},    {2.0, 0.0, 4.37, 4.37, 2.35, 0.958},
    {2.0, 0.25, 5.10, 4.90, 2.62, 0.819},  {2.0, 0.5, 6.11, 5.56, 2.96, 0.650},
    {1.0 / 0.3, 0.25, 6.34, 6.40, 4.32, 0.674},
    {10.0, 0.0, 10.7, 10.7, 12.2, 0.795},  {10.0, 0.25, 11.7, 12.8, 14.6, 0.526},
    {10.0, 0.5, 12.9, 16.0, 18.0, 0.228},  {0.8, 0.25, 3.91, 3.41, 1.25, 1.37},
};

static void test_nodes(bl_ctx *ctx)
{
    for (size_t i = 0; i < sizeof nodes / sizeof nodes[0]; i++) {
        bl_kalker k;
        ASSERT_EQ_INT(bl_kalker_coeffs(ctx, nodes[i][0], nodes[i][1], &k), 0);
        ASSERT_NEAR(k.C11, nodes[i][2], 1e-9);
        ASSERT_NEAR(k.C22, nodes[i][3], 1e-9);
        ASSERT_NEAR(k.C23, nodes[i][4], 1e-9);
        ASSERT_NEAR(k.C33, nodes[i][5], 1e-9);
    }
}

static void test_between(bl_ctx *ctx)
{
    /* midway between a/b = 0.5 and 0.6 (nu = 0.25): C11 in (3.62, 3.72) etc. */
    bl_kalker k, k0, k1;
    bl_kalker_coeffs(ctx, 0.55, 0.25, &k);
    ASSERT_TRUE(k.C11 > 3.62 && k.C11 < 3.72);
    ASSERT_TRUE(k.C22 > 3.01 && k.C22 < 3.14);
    ASSERT_TRUE(k.C23 > 0.929 && k.C23 < 1.03);
    ASSERT_TRUE(k.C33 < 1.93 && k.C33 > 1.68);
    /* an interior value stays within 1 % of the chord between the nodes */
    ASSERT_NEAR(k.C11, 0.5 * (3.62 + 3.72), 0.01);
    /* b/a = 0.25 (between 0.3 and 0.2), nu = 0.28 (steel): between the neighbours */
    bl_kalker_coeffs(ctx, 4.0, 0.28, &k);
    bl_kalker_coeffs(ctx, 1 / 0.3, 0.28, &k0);
    bl_kalker_coeffs(ctx, 5.0, 0.28, &k1);
    ASSERT_TRUE(k.C11 > k0.C11 && k.C11 < k1.C11);
    ASSERT_TRUE(k.C23 > k0.C23 && k.C23 < k1.C23);
    ASSERT_TRUE(k.C33 < k0.C33 && k.C33 > k1.C33);
    /* nu between 0.25 and 0.5 at the circle: between the column values */
    bl_kalker_coeffs(ctx, 1.0, 0.3, &k);
    ASSERT_TRUE(k.C11 > 4.12 && k.C11 < 5.20);
    ASSERT_TRUE(k.C22 > 3.67 && k.C22 < 3.98);
    /* nu = 0: C11 = C22 everywhere, also off the nodes */
    const double gs[] = {0.13, 0.37, 0.71, 0.96, 1.3, 2.7, 6.1};
    for (int i = 0; i < 7; i++) {
        bl_kalker_coeffs(ctx, gs[i], 0.0, &k);
        ASSERT_NEAR(k.C11, k.C22, 1e-12);
    }
    /* continuity through the circle s = 1 */
    bl_kalker_coeffs(ctx, 1.0 - 1e-9, 0.28, &k0);
    bl_kalker_coeffs(ctx, 1.0 + 1e-9, 0.28, &k1);
    ASSERT_NEAR(k0.C23, k1.C23, 1e-7);
}

static void test_range_and_errors(bl_ctx *ctx)
{
    bl_kalker k;
    ASSERT_TRUE(bl_kalker_in_range(0.1) && bl_kalker_in_range(10.0));
    ASSERT_TRUE(!bl_kalker_in_range(0.05) && !bl_kalker_in_range(20.0));
    ASSERT_EQ_INT(bl_kalker_coeffs(ctx, 0.05, 0.25, &k), 0);   /* clamped to a/b = 0.1 */
    ASSERT_NEAR(k.C11, 3.31, 1e-9);
    ASSERT_TRUE(bl_kalker_coeffs(ctx, 0.0, 0.25, &k) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "g = a/b");
    ASSERT_TRUE(bl_kalker_coeffs(ctx, 1.0, 0.6, &k) == BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "Poisson");
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    test_contact_copy(ctx);
    test_c33_bem(ctx);
    test_c33_strip_limit(ctx);
    test_nodes(ctx);
    test_between(ctx);
    test_range_and_errors(ctx);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
