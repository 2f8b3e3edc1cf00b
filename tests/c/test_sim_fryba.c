/*
 * test_sim_fryba.c -- a constant force P crossing a simply supported Euler-Bernoulli beam at
 * constant speed v (core/sim moving load on the modal rows of an FE beam) against the
 * closed-form modal series of Fryba, Vibration of Solids and Structures under Moving Loads
 * (1972/1999), §1.2, eqs. (1.12)-(1.27):
 *     w(x, t) = sum_j sin(j pi x / L) q_j(t) 2 / (mu L),
 *     q_j'' + 2 zeta w_j q_j' + w_j^2 q_j = P sin(Omega_j t),   Omega_j = j pi v / L,
 *     w_j = (j pi / L)^2 sqrt(EI / mu),
 * q_j from rest, solved exactly (particular + homogeneous part); 200 terms.  Speed
 * parameters alpha = v / v_cr = 0.1 and 0.5 (v_cr = w_1 L / pi), undamped and 5 % damping,
 * deflection at mid-span and at L/4 within 1 % of its peak over the crossing.
 * Also: the FE-side adapter's lumped node masses add up to the beam's mass; the energy
 * balance of the same runs: work of the force = kinetic + strain +
 * dissipated (the energy is conserved when undamped), to 1e-3 of the work.
 */
#include "test_sim_beam.h"

/* exact response of q'' + 2 z w q' + w^2 q = F sin(W t), q(0) = q'(0) = 0 */
static double sdof_sine(double w, double z, double F, double W, double t)
{
    double D = (w * w - W * W) * (w * w - W * W) + 4 * z * z * w * w * W * W;
    double A = F * (w * w - W * W) / D, B = -F * 2 * z * w * W / D;
    double wd = w * sqrt(1 - z * z), C1 = -B, C2 = (z * w * C1 - A * W) / wd;
    return A * sin(W * t) + B * cos(W * t) + exp(-z * w * t) * (C1 * cos(wd * t) + C2 * sin(wd * t));
}

static double fryba(const sbeam *b, double P, double v, double zeta, double x, double t)
{
    double s = 0;
    for (int j = 1; j <= 200; j++) {
        double k = j * M_PI / b->L, w = k * k * sqrt(b->EI / b->mu);
        s += sin(k * x) * sdof_sine(w, zeta, P, k * v, t);
    }
    return 2 * s / (b->mu * b->L);
}

static void run_case(sbeam *b, double alpha, double zeta)
{
    bl_ctx *c = b->ctx;
    double P = 1e5, w1 = (M_PI / b->L) * (M_PI / b->L) * sqrt(b->EI / b->mu);
    double v = alpha * w1 * b->L / M_PI, T = b->L / v;
    ASSERT_EQ_INT(bl_modes_damping_uniform(b->md, zeta), 0);
    bl_sim *s = NULL;
    ASSERT_EQ_INT(sbeam_sim(b, 0, &s), 0);
    if (!s) return;
    int *path = bl_malloc(c, (size_t)b->nn * sizeof(int));
    for (int i = 0; i < b->nn; i++) path[i] = i;
    bl_sim_load ld;
    memset(&ld, 0, sizeof ld);
    ld.npath = b->nn, ld.path = path, ld.speed = v, ld.force[2] = -P, ld.g = 9.81;
    ASSERT_TRUE(bl_sim_add_load(s, &ld) >= 0);
    int mid = b->nn / 2, quarter = b->nn / 4;
    ASSERT_TRUE(bl_sim_add_probe(s, "mid", mid) >= 0);
    ASSERT_TRUE(bl_sim_add_probe(s, "quarter", quarter) >= 0);
    bl_sim_opts o = { 0 };
    o.dt = T / 4000, o.quiet = 1;
    ASSERT_EQ_INT(bl_sim_init(s, &o), 0);
    int st = bl_sim_run(s, T);
    if (st) printf("%s\n", bl_ctx_message(c));
    ASSERT_EQ_INT(st, 0);
    const bl_hist *h = bl_sim_history(s);
    int ct = bl_hist_find(h, "t"), cm = bl_hist_find(h, "probes.mid.uz"),
        cq = bl_hist_find(h, "probes.quarter.uz");
    int ek = bl_hist_find(h, "energy.kinetic"), es = bl_hist_find(h, "energy.strain"),
        ed = bl_hist_find(h, "energy.dissipated"), ew = bl_hist_find(h, "energy.work");
    ASSERT_TRUE(ct >= 0 && cm >= 0 && cq >= 0 && ew >= 0);
    double xs[2] = { b->m->x[3 * b->nodes[mid]], b->m->x[3 * b->nodes[quarter]] };
    int cols[2] = { cm, cq };
    for (int p = 0; p < 2; p++) {
        double emax = 0, wmax = 0;
        for (int r = 0; r < h->nrow; r++) {
            double t = h->col[ct][r], wref = fryba(b, P, v, zeta, xs[p], t);
            double wfe = -h->col[cols[p]][r];   /* Fryba's w is positive downwards */
            emax = fmax(emax, fabs(wfe - wref));
            wmax = fmax(wmax, fabs(wref));
        }
        printf("alpha %.1f zeta %.2f x = %.2f m: peak %.6e m, max |FE modal - Fryba| = %.3e "
               "(%.3f %% of the peak), %d samples\n", alpha, zeta, xs[p], wmax, emax,
               100 * emax / wmax, h->nrow);
        ASSERT_TRUE(wmax > 0);
        ASSERT_TRUE(emax <= 0.01 * wmax);
    }
    double bmax = 0, wk = 0;
    for (int r = 0; r < h->nrow; r++) {
        double E = h->col[ek][r] + h->col[es][r] - h->col[ek][0] - h->col[es][0];
        bmax = fmax(bmax, fabs(E + h->col[ed][r] - h->col[ew][r]));
        wk = fmax(wk, fabs(h->col[ew][r]));
    }
    printf("   energy: max |dE + dissipated - work| = %.3e J of work %.4e J (%.2e)\n", bmax, wk,
           bmax / wk);
    ASSERT_TRUE(bmax <= 1e-3 * wk);
    bl_free(c, path);
    bl_sim_free(&s);
}

int main(void)
{
    sbeam b;
    ASSERT_EQ_INT(sbeam_build(&b, 20.0, 0.3, 40, 24, 0, 0), 0);
    if (!b.md) return BL_TEST_END();
    /* the adapter's lumped masses: the beam's mass shared by its nodes (each element's half) */
    bl_modes_rows *r = NULL;
    ASSERT_EQ_INT(bl_modes_rows_from_model(b.ctx, b.md, b.m, b.nodes, b.nn, 0, &r), 0);
    if (r) {
        double msum = 0;
        for (int i = 0; i < r->nnodes; i++) msum += r->mass[i];
        ASSERT_NEAR(msum, b.mu * b.L, 1e-12);
        ASSERT_NEAR(r->mass[1], b.mu * b.L / (b.nn - 1), 1e-12);
        ASSERT_NEAR(r->mass[0], 0.5 * b.mu * b.L / (b.nn - 1), 1e-12);
        bl_modes_rows_free(b.ctx, &r);
    }
    run_case(&b, 0.1, 0.0);
    run_case(&b, 0.5, 0.0);
    run_case(&b, 0.1, 0.05);
    run_case(&b, 0.5, 0.05);
    sbeam_free(&b);
    return BL_TEST_END();
}
