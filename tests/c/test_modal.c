/*
 * test_modal.c -- the shift-invert block Lanczos solver against closed-form eigenvalues of
 * discrete test pencils (test_modal_mats.h): a 1D bar (consistent and lumped mass), a spring-
 * mass chain, 2D and 3D tensor-product (bilinear/trilinear) grids with repeated eigenvalues,
 * forced thick restarts, the frequency-range mode, the dense path and purification on
 * demand.  Every run must also
 * give residuals <= 1e-8, Phi^T M Phi = I to 1e-10 and pass its Sturm check.
 */
#include <cblas.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bl_test.h"
#include "modal.h"
#include "modal_internal.h"   /* bl_modal_sturm_shift_ok */
#include "test_modal_mats.h"

static cholmod_common cc;
static bl_ctx *ctx;

/* The residuals and orthogonality kept in m (from the locking test or the purification)
 * equal a fresh bl_modal_residuals; returns the largest kept residual. */
static double check_kept_figures(cholmod_sparse *K, cholmod_sparse *M, bl_modes *m)
{
    double *r0 = malloc(sizeof(double) * (size_t)(m->nmodes + 1)), o0 = m->orth_err, rmax = 0;
    for (int j = 0; j < m->nmodes; j++) r0[j] = m->resid[j], rmax = fmax(rmax, r0[j]);
    ASSERT_EQ_INT(bl_modal_residuals(ctx, &cc, K, M, m), 0);
    for (int j = 0; j < m->nmodes; j++) ASSERT_NEAR(r0[j], m->resid[j], 1e-3 * m->resid[j]);
    /* the figure is max |(Phi^T M Phi - I)_ij| over inner products of M-unit vectors, each
     * known to the rounding of its sum (~ eps = 2.2e-16 of the unit scale); kept and fresh
     * entries come from two dgemm calls of different shapes ((c0 + k) x k in the locking
     * test, nc x k here), which may accumulate differently: equal to a few eps absolute
     * (seen: 2.1e-17 on a 6.9e-14 figure) */
    ASSERT_ABS(o0, m->orth_err, 4.4e-16);
    free(r0);
    return rmax;
}

/* Solve and check quality figures; returns modes (caller frees) or NULL. */
static bl_modes *solve(trip *tk, trip *tm, bl_modal_opts *o, const char *what)
{
    cholmod_sparse *K = trip_to_sparse(tk, &cc), *M = trip_to_sparse(tm, &cc);
    bl_modes *m = NULL;
    bl_modal_stats s;
    int st = bl_modal_solve(ctx, &cc, K, M, o, &m, &s);
    if (st) fprintf(stderr, "%s: %s\n", what, bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    if (m) {
        double rmax = 0;
        for (int j = 0; j < m->nmodes; j++) rmax = fmax(rmax, m->resid[j]);
        printf("%-28s n=%6d modes=%4d  max resid %.2e  orth %.2e  sturm %d  restarts %d  "
               "solves %d  %.2fs\n", what, m->ndof, m->nmodes, rmax, m->orth_err,
               m->sturm_count, s.nrestart, s.nsolve_cols, s.t_total);
        ASSERT_TRUE(rmax <= 1e-8);
        ASSERT_TRUE(m->orth_err <= 1e-10);
        ASSERT_EQ_INT(m->sturm_count >= m->nmodes, 1);
        check_kept_figures(K, M, m);
    }
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    return m;
}

static void test_rod(int N, int lumped, int count, int block, int ncv, const char *what)
{
    trip K, M;
    rod1d(N, lumped, 0, &K, &M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = count;
    o.block = block;
    o.ncv = ncv;
    bl_modes *m = solve(&K, &M, &o, what);
    if (m) {
        ASSERT_EQ_INT(m->nmodes, count);
        double h = 1.0 / (N + 1);
        for (int k = 0; k < m->nmodes; k++)
            ASSERT_NEAR(m->lambda[k], rod1d_lambda(k + 1, h, lumped), 1e-10);
        /* shape of mode 1 is sin(pi x_j): cosine of the angle between them is 1 */
        double dot = 0, nn = 0, np = 0;
        for (int i = 0; i < N; i++) {
            double v = sin(M_PI * (i + 1) * h);
            dot += v * m->phi[i];
            nn += v * v;
            np += m->phi[i] * m->phi[i];
        }
        ASSERT_NEAR(fabs(dot) / sqrt(nn * np), 1.0, 1e-10);
    }
    bl_modes_free(&m);
    trip_free(&K);
    trip_free(&M);
}

static void test_chain(void)
{
    int N = 1500;
    trip K, M;
    chain1d(N, 2.0e6, 40.0, &K, &M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 25;
    o.block = 3;
    bl_modes *m = solve(&K, &M, &o, "spring-mass chain b=3");
    if (m)
        for (int r = 0; r < m->nmodes; r++)
            ASSERT_NEAR(m->lambda[r], chain_lambda(r + 1, N, 2.0e6, 40.0), 1e-10);
    bl_modes_free(&m);
    trip_free(&K);
    trip_free(&M);
}

/* Repeated eigenvalues: every member of every cluster found (2D: pairs, 3D: 3 and 6). */
static void test_tensor(int dim, int N, int count)
{
    trip K, M;
    tensor_pair(dim, N, &K, &M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = count;
    char what[64];
    snprintf(what, sizeof what, "%dD tensor grid %d^%d", dim, N, dim);
    bl_modes *m = solve(&K, &M, &o, what);
    if (m) {
        double *ref = malloc(sizeof(double) * (m->nmodes + 8));
        tensor_lambdas(dim, N, m->nmodes + 1, ref);
        ASSERT_TRUE(m->nmodes >= count);
        /* the returned set ends at a cluster boundary */
        ASSERT_TRUE(fabs(ref[m->nmodes] - ref[m->nmodes - 1]) > 1e-8 * ref[m->nmodes]);
        int rep = 0;
        for (int k = 0; k < m->nmodes; k++) {
            ASSERT_NEAR(m->lambda[k], ref[k], 1e-10);
            if (k > 0 && fabs(ref[k] - ref[k - 1]) < 1e-9 * ref[k]) rep++;
        }
        printf("   %d repeated eigenvalues among %d\n", rep, m->nmodes);
        ASSERT_TRUE(rep >= (dim == 2 ? count / 3 : count / 2));
        free(ref);
    }
    bl_modes_free(&m);
    trip_free(&K);
    trip_free(&M);
}

/* count = 0: every mode in [fmin, fmax]. */
static void test_range(void)
{
    int N = 2500;
    double h = 1.0 / (N + 1);
    trip K, M;
    rod1d(N, 0, 0, &K, &M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 0;
    o.fmin = 3.2;    /* omega_k ~ k pi -> f_k ~ k/2: modes 7..24 */
    o.fmax = 12.3;
    bl_modes *m = solve(&K, &M, &o, "range [3.2, 12.3] Hz");
    if (m) {
        int first = 1, last = 0;
        while (sqrt(rod1d_lambda(first, h, 0)) / (2 * M_PI) < o.fmin) first++;
        while (sqrt(rod1d_lambda(last + 1, h, 0)) / (2 * M_PI) <= o.fmax) last++;
        ASSERT_EQ_INT(m->nmodes, last - first + 1);
        ASSERT_EQ_INT(m->sturm_count, last);
        for (int k = 0; k < m->nmodes; k++)
            ASSERT_NEAR(m->lambda[k], rod1d_lambda(first + k, h, 0), 1e-10);
    }
    bl_modes_free(&m);
    trip_free(&K);
    trip_free(&M);
}

/* Free-free bar with a negative shift: the rigid mode (lambda = 0) and the cos modes. */
static void test_free_shift(int N)
{
    trip K, M;
    rod1d(N, 0, 1, &K, &M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 12;
    o.shift_set = 1;
    o.shift = -10.0;
    bl_modes *m = solve(&K, &M, &o, N > 1200 ? "free-free, shift -10" : "free-free dense");
    if (m) {
        ASSERT_ABS(m->lambda[0], 0.0, 1e-9);
        for (int k = 1; k < m->nmodes; k++)
            ASSERT_NEAR(m->lambda[k], rod1d_lambda(k, 1.0 / N, 0), 1e-10);
        /* rigid mode: constant, M-normalized (total mass 1) */
        ASSERT_NEAR(fabs(m->phi[0]), 1.0, 1e-9);
        ASSERT_NEAR(fabs(m->phi[N / 2]), 1.0, 1e-9);
    }
    bl_modes_free(&m);
    trip_free(&K);
    trip_free(&M);
}

/* Purification on demand: with purify = 1 the Lanczos pairs' true residuals and
 * M-orthogonality are measured and the extra Op application runs only if they miss
 * resid_tol; the figures kept from that measurement must equal a fresh computation
 * (bl_modal_residuals), and every mode (purify 0, 1 forced or not, 2) must match the closed
 * form. */
static void test_purify_modes(void)
{
    int N = 3000;
    trip tk, tm;
    rod1d(N, 0, 0, &tk, &tm);
    cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
    double h = 1.0 / (N + 1);
    struct { int purify; double rtol; int purified; } cs[] = {
        {1, 1e-3, 0}, {1, 1e-14, 1}, {2, 1e-3, 1}, {0, 1e-9, 0}};
    for (int c = 0; c < 4; c++) {
        bl_modal_opts o;
        bl_modal_opts_default(&o);
        o.count = 20;
        o.purify = cs[c].purify;
        o.resid_tol = cs[c].rtol;
        bl_modes *m = NULL;
        bl_modal_stats s;
        ASSERT_EQ_INT(bl_modal_solve(ctx, &cc, K, M, &o, &m, &s), 0);
        if (!m) continue;
        ASSERT_EQ_INT(s.purified, cs[c].purified);
        ASSERT_EQ_INT(m->nmodes, 20);
        for (int k = 0; k < m->nmodes; k++)
            ASSERT_NEAR(m->lambda[k], rod1d_lambda(k + 1, h, 0), 1e-10);
        double rmax = check_kept_figures(K, M, m);
        ASSERT_TRUE(m->orth_err <= 1e-10);
        if (cs[c].purify == 1 && cs[c].rtol >= 1e-9) ASSERT_TRUE(rmax <= cs[c].rtol);
        printf("purify %d resid_tol %.0e: purified %d, max resid %.2e, orth %.2e, solves %d\n",
               cs[c].purify, cs[c].rtol, s.purified, rmax, m->orth_err, s.nsolve_cols);
        bl_modes_free(&m);
    }
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&tk);
    trip_free(&tm);
}

/* Range mode proves completeness with the inertia that gave the count: one LDL^T in all
 * (stats.nsturm), Sturm shift = (2 pi fmax)^2; the count mode on the same pencil still
 * needs its own (one) and returns the same pairs. */
static void test_range_inertia(void)
{
    int N = 2500;
    trip tk, tm;
    rod1d(N, 0, 0, &tk, &tm);
    cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 0;
    o.fmax = 12.3;
    bl_modes *m = NULL, *c = NULL;
    bl_modal_stats s;
    ASSERT_EQ_INT(bl_modal_solve(ctx, &cc, K, M, &o, &m, &s), 0);
    ASSERT_EQ_INT(s.nsturm, 1);
    if (m) {
        ASSERT_NEAR(m->sturm_shift, pow(2 * M_PI * 12.3, 2), 1e-15);
        ASSERT_EQ_INT(m->sturm_count, m->nmodes);
        o.count = m->nmodes;
        o.fmax = 0;
        ASSERT_EQ_INT(bl_modal_solve(ctx, &cc, K, M, &o, &c, &s), 0);
        ASSERT_EQ_INT(s.nsturm, 1);
        for (int k = 0; c && k < m->nmodes; k++) ASSERT_NEAR(m->lambda[k], c->lambda[k], 1e-12);
    }
    bl_modes_free(&m);
    bl_modes_free(&c);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&tk);
    trip_free(&tm);
}

/* Frees the two solutions of a comparison and their pencil. */
static void release_pair(bl_modes *m[2], cholmod_sparse **K, cholmod_sparse **M, trip *tk,
                         trip *tm)
{
    bl_modes_free(&m[0]);
    bl_modes_free(&m[1]);
    cholmod_free_sparse(K, &cc);
    cholmod_free_sparse(M, &cc);
    trip_free(tk);
    trip_free(tm);
}

/* Band solves (count = 0, fmin > 0, modal.c modal_band): the shift inside [fmin, fmax], a
 * MUMPS LDL^T, Ritz pairs ordered by |theta|.  The modes equal the closed form and the
 * solve with the shift below the spectrum (band = -1, which computes every mode below fmax);
 * the run needs fewer right-hand sides; the counts prove it (sturm_count = the eigenvalues
 * below fmax).  On the 3D grid the band holds repeated eigenvalues, both ends at gaps; a
 * forced band (band = 1) starting low in the spectrum works too. */
static void test_band(void)
{
    for (int c = 0; c < 3; c++) {
        trip tk, tm;
        double ref[400], h = 1.0 / 3001;
        int lo, hi;   /* the band is ref[lo .. hi] (0-based, ascending) */
        if (c < 2) {
            rod1d(3000, 0, 0, &tk, &tm);
            for (int k = 0; k < 400; k++) ref[k] = rod1d_lambda(k + 1, h, 0);
            lo = c == 0 ? 199 : 5;
            hi = c == 0 ? 229 : 39;
        } else {
            tensor_pair(3, 16, &tk, &tm);
            tensor_lambdas(3, 16, 400, ref);
            lo = 60, hi = 100;
            while (ref[lo] - ref[lo - 1] < 1e-8 * ref[lo]) lo++;
            while (ref[hi + 1] - ref[hi] < 1e-8 * ref[hi]) hi++;
        }
        cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
        bl_modes *m[2] = {NULL, NULL};
        bl_modal_stats s[2];
        for (int b = 0; b < 2; b++) {
            bl_modal_opts o;
            bl_modal_opts_default(&o);
            o.count = 0;
            o.fmin = sqrt(0.5 * (ref[lo - 1] + ref[lo])) / (2 * M_PI);
            o.fmax = sqrt(0.5 * (ref[hi] + ref[hi + 1])) / (2 * M_PI);
            o.band = b ? (c == 1 ? 1 : 0) : -1;
            int st = bl_modal_solve(ctx, &cc, K, M, &o, &m[b], &s[b]);
            if (st) fprintf(stderr, "band %d/%d: %s\n", c, b, bl_ctx_message(ctx));
            ASSERT_EQ_INT(st, 0);
        }
        if (m[0] && m[1]) {
            ASSERT_EQ_INT(s[0].band, 0);
            ASSERT_EQ_INT(s[1].band, 1);
            ASSERT_EQ_INT(m[1]->nmodes, hi - lo + 1);
            ASSERT_EQ_INT(m[0]->nmodes, hi - lo + 1);
            ASSERT_EQ_INT(m[1]->sturm_count, hi + 1);
            ASSERT_TRUE(m[1]->shift > ref[lo] && m[1]->shift < ref[hi]);
            double rmax = 0;
            for (int k = 0; k < m[1]->nmodes; k++) {
                ASSERT_NEAR(m[1]->lambda[k], ref[lo + k], 1e-10 * ref[lo + k]);
                ASSERT_NEAR(m[1]->lambda[k], m[0]->lambda[k], 1e-10 * ref[lo + k]);
                rmax = fmax(rmax, m[1]->resid[k]);
            }
            ASSERT_TRUE(rmax <= 1e-8);
            ASSERT_TRUE(m[1]->orth_err <= 1e-10);
            check_kept_figures(K, M, m[1]);
            if (c != 1) ASSERT_TRUE(s[1].nsolve_cols < s[0].nsolve_cols);
            printf("band %s: modes %d..%d, shift %.6g: %d right-hand sides (shift below: %d), "
                   "%d LDL^T, %.2f s (%.2f s)\n", c == 2 ? "3D grid" : c ? "bar, forced" : "bar",
                   lo + 1, hi + 1, m[1]->shift, s[1].nsolve_cols, s[0].nsolve_cols, s[1].nsturm,
                   s[1].t_total, s[0].t_total);
        }
        release_pair(m, &K, &M, &tk, &tm);
    }
}

/* One thread or two (OpenBLAS in the factorization, solves, Gram-Schmidt and Rayleigh-Ritz): the same modes -- eigenvalues to rounding, eigenvectors equal up to
 * sign, the same Sturm count. */
static void test_threads(void)
{
    trip tk, tm;
    rod1d(20000, 0, 0, &tk, &tm);   /* distinct eigenvalues, blocks big enough to split */
    cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
    bl_modes *m[2] = {NULL, NULL};
    bl_modal_stats s[2];
    for (int t = 0; t < 2; t++) {
        openblas_set_num_threads(t + 1);
        bl_modal_opts o;
        bl_modal_opts_default(&o);
        o.count = 30;
        ASSERT_EQ_INT(bl_modal_solve(ctx, &cc, K, M, &o, &m[t], &s[t]), 0);
    }
    ASSERT_EQ_INT(s[1].threads, 2);
    if (m[0] && m[1]) {
        ASSERT_EQ_INT(m[0]->nmodes, m[1]->nmodes);
        ASSERT_EQ_INT(m[0]->sturm_count, m[1]->sturm_count);
        /* to rounding: on this rod a Rayleigh quotient x^T K x carries ~eps (2/h) / (lambda h)
         * / sqrt(n) ~ 3e-11 of relative rounding (the entries of K x cancel to 1e-8 of K's),
         * so both thread counts are checked against the closed form to 1e-10 (as in test_rod)
         * and against each other to 5e-11 (seen: 1.3e-11 and 3.8e-13 from the closed form
         * for lambda_2 with one and two threads) */
        double h = 1.0 / 20001;
        for (int k = 0; k < m[0]->nmodes && k < m[1]->nmodes; k++) {
            ASSERT_NEAR(m[0]->lambda[k], rod1d_lambda(k + 1, h, 0), 1e-10);
            ASSERT_NEAR(m[1]->lambda[k], rod1d_lambda(k + 1, h, 0), 1e-10);
            ASSERT_NEAR(m[0]->lambda[k], m[1]->lambda[k], 5e-11);
        }
        /* non-repeated eigenvalues: the vectors agree up to sign */
        int n = m[0]->ndof, checked = 0;
        for (int k = 0; k + 1 < m[0]->nmodes; k++) {
            double gap = fmin(k > 0 ? m[0]->lambda[k] - m[0]->lambda[k - 1] : INFINITY,
                              m[0]->lambda[k + 1] - m[0]->lambda[k]);
            if (gap < 1e-6 * m[0]->lambda[k]) continue;
            const double *a = m[0]->phi + (size_t)k * n, *b = m[1]->phi + (size_t)k * n;
            double sg = cblas_ddot(n, a, 1, b, 1) < 0 ? -1 : 1, d = 0, na = 0;
            for (int i = 0; i < n; i++) d = fmax(d, fabs(a[i] - sg * b[i])), na = fmax(na, fabs(a[i]));
            ASSERT_TRUE(d <= 1e-7 * na);
            checked++;
        }
        ASSERT_TRUE(checked >= 25);
        printf("threads 1 vs 2: %d modes, %d single vectors equal up to sign\n", m[0]->nmodes,
               checked);
    }
    openblas_set_num_threads(1);
    release_pair(m, &K, &M, &tk, &tm);
}

/* The Sturm check beside the iteration (sturm_async.c): forced on, on one BLAS thread, the
 * inertia LDL^T runs in a helper thread from the restart where the shift can be placed; the
 * modes are those of the check after the iteration, the count is the same, one LDL^T is
 * made, and the shift it used lies inside the final gap.  On the 3D grid the count-th
 * eigenvalue belongs to a cluster: a shift placed early could fall outside the gap of the
 * extended set, and the result must still be proved (early count or the serial fallback). */
static void test_sturm_beside(void)
{
    ASSERT_TRUE(bl_modal_sturm_shift_ok(1.0, 2.0, 1.5));
    ASSERT_TRUE(bl_modal_sturm_shift_ok(1.0, 2.0, 1.1));
    ASSERT_TRUE(!bl_modal_sturm_shift_ok(1.0, 2.0, 1.05));
    ASSERT_TRUE(!bl_modal_sturm_shift_ok(1.0, 2.0, 1.95));
    ASSERT_TRUE(!bl_modal_sturm_shift_ok(1.0, 2.0, 0.9));
    ASSERT_TRUE(!bl_modal_sturm_shift_ok(2.0, 2.0, 2.0));
    for (int fx = 0; fx < 2; fx++) {
        trip tk, tm;
        if (fx == 0) rod1d(20000, 0, 0, &tk, &tm);
        else tensor_pair(3, 16, &tk, &tm);
        cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
        bl_modes *m[2] = {NULL, NULL};
        bl_modal_stats s[2];
        for (int b = 0; b < 2; b++) {
            bl_modal_opts o;
            bl_modal_opts_default(&o);
            o.count = fx == 0 ? 30 : 50;
            o.sturm_beside = b ? 1 : -1;
            ASSERT_EQ_INT(bl_modal_solve(ctx, &cc, K, M, &o, &m[b], &s[b]), 0);
        }
        if (m[0] && m[1]) {
            ASSERT_EQ_INT(s[0].nsturm, 1);
            ASSERT_EQ_INT(s[1].nsturm, 1);
            ASSERT_TRUE(s[0].t_sturm_beside == 0);
            if (fx == 0) ASSERT_TRUE(s[1].t_sturm_beside > 0);   /* it did run beside */
            ASSERT_EQ_INT(m[1]->nmodes, m[0]->nmodes);
            ASSERT_EQ_INT(m[1]->sturm_count, m[1]->nmodes);
            ASSERT_EQ_INT(m[0]->sturm_count, m[0]->nmodes);
            double last = m[1]->lambda[m[1]->nmodes - 1], ref[128];
            if (fx == 0)
                for (int k = 0; k <= m[1]->nmodes; k++) ref[k] = rod1d_lambda(k + 1, 1.0 / 20001, 0);
            else tensor_lambdas(3, 16, m[1]->nmodes + 1, ref);
            ASSERT_TRUE(m[1]->sturm_shift > last && m[1]->sturm_shift < ref[m[1]->nmodes]);
            for (int k = 0; k < m[0]->nmodes && k < m[1]->nmodes; k++)
                ASSERT_NEAR(m[1]->lambda[k], m[0]->lambda[k], 1e-12);
            printf("Sturm beside (%s): %d modes, shift %.6g (after: %.6g), %.3f s beside, "
                   "waited %.3f s\n", fx == 0 ? "bar" : "3D grid", m[1]->nmodes,
                   m[1]->sturm_shift, m[0]->sturm_shift, s[1].t_sturm_beside, s[1].t_sturm);
        }
        release_pair(m, &K, &M, &tk, &tm);
    }
}

/* A vector pencil whose 3 x 3 node blocks store explicit zeros off the diagonal, as the
 * assembly stores a solid's consistent mass (the pattern of K; a mass entry couples only
 * like DOF of two nodes): bl_modal_work_set_mass keeps a copy without the zeros -- a third
 * of the entries here -- whose products equal those of M bit for bit, and the solve on the
 * pencil gives the closed form: every eigenvalue of the 2D grid three times. */
static void test_pruned_mass(void)
{
    trip k1, m1, tk, tm;
    tensor_pair(2, 30, &k1, &m1);
    trip_init(&tk, 3 * k1.n);
    trip_init(&tm, 3 * m1.n);
    for (int t = 0; t < 2; t++) {
        const trip *a = t ? &m1 : &k1;
        trip *c = t ? &tm : &tk;
        for (int p = 0; p < a->nz; p++)
            for (int r = 0; r < 3; r++)
                for (int q = 0; q < 3; q++)
                    trip_add(c, 3 * a->i[p] + r, 3 * a->j[p] + q, r == q ? a->x[p] : 0.0);
    }
    cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
    bl_modal_stats ws;
    bl_modal_work w;
    memset(&ws, 0, sizeof ws);
    bl_modal_work_init(&w, ctx, &cc, (int)M->nrow, 0, &ws);
    ASSERT_EQ_INT(bl_modal_work_set_mass(&w, M), 0);
    ASSERT_TRUE(w.M != M && w.M == w.Mp);
    size_t nz_all = cholmod_nnz(M, &cc), nz_kept = w.Mp ? cholmod_nnz(w.Mp, &cc) : 0, nz_true = 0;
    for (size_t p = 0; p < nz_all; p++) nz_true += ((double *)M->x)[p] != 0.0;
    ASSERT_EQ_INT((long)nz_kept, (long)nz_true);
    ASSERT_TRUE(3 * nz_kept <= nz_all + M->nrow);   /* a third, the diagonal blocks aside */
    int n = (int)M->nrow, k = 5;
    double *X = malloc(sizeof(double) * (size_t)n * k), *Y0 = malloc(sizeof(double) * (size_t)n * k),
           *Y1 = malloc(sizeof(double) * (size_t)n * k);
    for (int i = 0; i < n * k; i++) X[i] = sin(0.37 * i + 1.0);
    cholmod_sparse *Mp = w.M;
    w.M = M;
    ASSERT_EQ_INT(bl_modal_mmul(&w, M, X, Y0, k), 0);
    ASSERT_EQ_INT(bl_modal_mmul(&w, Mp, X, Y1, k), 0);
    ASSERT_TRUE(memcmp(Y0, Y1, sizeof(double) * (size_t)n * k) == 0);
    w.M = Mp;
    ASSERT_EQ_INT(bl_modal_work_set_mass(&w, M), 0);   /* again: the same copy is kept */
    ASSERT_TRUE(w.M == Mp);
    bl_modal_work_free(&w);
    free(X);
    free(Y0);
    free(Y1);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 24;
    bl_modes *m = solve(&tk, &tm, &o, "2D grid x 3 DOF, M zeros");
    if (m) {
        double ref[64];
        tensor_lambdas(2, 30, m->nmodes / 3 + 2, ref);
        ASSERT_TRUE(m->nmodes >= o.count && m->nmodes % 3 == 0);
        for (int j = 0; j < m->nmodes && j / 3 < 64; j++) ASSERT_NEAR(m->lambda[j], ref[j / 3], 1e-9 * ref[j / 3]);
    }
    bl_modes_free(&m);
    trip_free(&k1);
    trip_free(&m1);
    trip_free(&tk);
    trip_free(&tm);
}

/* With static corrections the modes keep the figures measured while locking and only the
 * enrichment columns are measured afterwards: all of them must equal a fresh computation of
 * every column (bl_modal_residuals). */
static void test_enrich_figures(void)
{
    trip tk, tm;
    tensor_pair(3, 16, &tk, &tm);   /* locks at 1e-9: not purified */
    cholmod_sparse *K = trip_to_sparse(&tk, &cc), *M = trip_to_sparse(&tm, &cc);
    int dofs[3] = {100, 1500, 2900};
    bl_modal_stats st;
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 12;
    o.enrich = dofs;
    o.nenrich = 3;
    bl_modes *m = NULL;
    ASSERT_EQ_INT(bl_modal_solve(ctx, &cc, K, M, &o, &m, &st), 0);
    ASSERT_EQ_INT(st.purified, 0);   /* the kept-figures path is the one under test */
    if (m) {
        ASSERT_EQ_INT(m->nenrich, 3);
        double *r0 = malloc(sizeof(double) * (size_t)m->ncols), o0 = m->orth_err;
        for (int j = 0; j < m->ncols; j++) r0[j] = m->resid[j];   /* a cluster may add modes */
        ASSERT_EQ_INT(bl_modal_residuals(ctx, &cc, K, M, m), 0);
        for (int j = 0; j < m->ncols; j++) ASSERT_NEAR(r0[j], m->resid[j], 1e-3);
        free(r0);
        ASSERT_TRUE(isfinite(o0) && o0 <= 1e-10);
        ASSERT_NEAR(o0, m->orth_err, 1e-3);
    }
    bl_modes_free(&m);
    cholmod_free_sparse(&K, &cc);
    cholmod_free_sparse(&M, &cc);
    trip_free(&tk);
    trip_free(&tm);
}

int main(void)
{
    ctx = bl_ctx_new();
    ctx->quiet = 1;
    cholmod_start(&cc);
    test_rod(3000, 0, 20, 0, 0, "bar consistent, Lanczos");
    test_rod(2000, 1, 40, 8, 0, "bar lumped, Lanczos b=8");
    test_rod(4000, 0, 60, 4, 96, "bar, forced restarts");
    test_rod(400, 0, 30, 0, 0, "bar consistent, dense");
    test_chain();
    test_tensor(2, 60, 40);
    test_tensor(3, 16, 50);
    test_range();
    test_band();
    test_range_inertia();
    test_threads();
    test_sturm_beside();
    test_enrich_figures();
    test_pruned_mass();
    test_free_shift(2000);
    test_free_shift(300);
    test_purify_modes();
    cholmod_finish(&cc);
    ASSERT_EQ_INT(ctx->alloc_current, 0);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
