/*
 * test_mbs_run.c -- bl_mbs_run (core/mbs/run.h), the loop behind System:run, against a
 * closed form: a rigid sphere thrown under gravity follows R(t) = R0 + v0 t + g t^2 / 2
 * and spins at constant omega (torque-free, isotropic inertia); classical RK4 integrates a
 * quadratic exactly, so the recorded rows must match to round-off.  Also: rows at the
 * multiples of `every` (the steps are cut there) or after every step, the mechanical
 * energy constant, a probe's displacement, the rows kept when Ctrl-C (the context's
 * interrupt flag) stops a run, bad arguments, and every counted allocation released.
 */
#include <math.h>
#include <string.h>

#include "bl_test.h"
#include "mbs.h"
#include "ode.h"
#include "run.h"

int main(void)
{
    bl_ctx *c = bl_ctx_new();
    c->quiet = 1;
    bl_mbs *s = NULL;
    ASSERT_EQ_INT(bl_mbs_new(c, &s), 0);
    const double m = 2.0, g[3] = { 0, 0, -9.81 }, R0[3] = { 1, 2, 3 }, v0[3] = { 1, 0, 5 };
    const double w0[3] = { 0, 0, 4 }; /* spin about the vertical */
    double J[9] = { 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1 };
    bl_mbs_set_gravity(s, g);
    int b = bl_mbs_add_rigid(s, "ball", m, J, R0, NULL, v0, w0);
    ASSERT_EQ_INT(b, 1);
    bl_ode_opts o = { 0 };
    o.method = BL_INT_RK4, o.h = 1e-3;
    ASSERT_EQ_INT(bl_mbs_set_integrator(s, &o), 0);
    bl_marker probe;
    double p[3] = { 0, 0, 0.5 }; /* on the spin axis: moves with the centre */
    bl_marker_set(&probe, b, p, NULL, -1);

    /* every = 0.25 s up to 1 s: rows at 0, 0.25, 0.5, 0.75, 1 */
    bl_mbs_run_opts ro = { .t_end = 1.0, .every = 0.25, .progress = 0, .probes = &probe,
                           .nprobe = 1 };
    bl_mbs_hist *h = NULL;
    ASSERT_EQ_INT(bl_mbs_run(s, &ro, &h), 0);
    ASSERT_EQ_INT(h->nrow, 5);
    ASSERT_EQ_INT(h->nbody, 1);
    ASSERT_EQ_INT(h->stride, BL_MBS_HIST_NTOP + BL_MBS_HIST_NBODY + BL_MBS_HIST_NPROBE);
    const double E0 = bl_mbs_hist_row(h, 0)[3];
    for (int r = 0; r < h->nrow; r++) {
        const double *top = bl_mbs_hist_row(h, r), *bd = bl_mbs_hist_body(h, r, 1);
        const double *pr = bl_mbs_hist_probe(h, r, 0), t = top[0];
        ASSERT_ABS(t, 0.25 * r, 1e-12);
        for (int k = 0; k < 3; k++) {
            double x = R0[k] + v0[k] * t + 0.5 * g[k] * t * t, v = v0[k] + g[k] * t;
            ASSERT_ABS(bd[k], x, 1e-11);      /* position */
            ASSERT_ABS(bd[3 + k], v, 1e-11);  /* velocity */
            ASSERT_ABS(bd[6 + k], w0[k], 1e-11); /* global omega (spin axis is global z) */
            ASSERT_ABS(pr[3 + k], x - R0[k], 1e-11); /* probe displacement */
        }
        ASSERT_ABS(pr[2], R0[2] + v0[2] * t + 0.5 * g[2] * t * t + 0.5, 1e-11);
        ASSERT_NEAR(top[1] + top[2], top[3], 1e-15); /* energy = kinetic + potential */
        ASSERT_ABS(top[3], E0, 1e-9 * fabs(E0));
    }
    /* kinetic energy at the start: translation + spin */
    ASSERT_NEAR(bl_mbs_hist_row(h, 0)[1],
                0.5 * m * (v0[0] * v0[0] + v0[2] * v0[2]) + 0.5 * 0.1 * w0[2] * w0[2], 1e-12);
    bl_mbs_hist_free(&h);
    ASSERT_TRUE(h == NULL);

    /* every = 0: a row after every step (0.2 s at h = 1e-3: 200 steps), continuing at t = 1 */
    ro.t_end = 1.2, ro.every = 0;
    ASSERT_EQ_INT(bl_mbs_run(s, &ro, &h), 0);
    ASSERT_EQ_INT(h->nrow, 201);
    ASSERT_ABS(bl_mbs_hist_row(h, 0)[0], 1.0, 1e-12);
    ASSERT_ABS(bl_mbs_hist_row(h, 200)[0], 1.2, 1e-12);
    /* probe displacements count from the start of this run */
    ASSERT_ABS(bl_mbs_hist_probe(h, 0, 0)[5], 0.0, 0.0);
    bl_mbs_hist_free(&h);

    /* bad arguments: an end time before the current one, a negative interval */
    ro.t_end = 1.0;
    ASSERT_EQ_INT(bl_mbs_run(s, &ro, &h), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "not after the current time");
    ASSERT_TRUE(h == NULL);
    ro.t_end = 2, ro.every = -1;
    ASSERT_EQ_INT(bl_mbs_run(s, &ro, &h), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "must be >= 0");
    bl_ctx_clear(c);

    /* Ctrl-C: the run stops with BL_EINTR, the rows so far are kept, the state stays */
    ro.every = 0.1;
    bl_ctx_interrupt(c);
    ASSERT_EQ_INT(bl_mbs_run(s, &ro, &h), BL_EINTR);
    ASSERT_TRUE(h != NULL && h->nrow >= 1);
    ASSERT_TRUE(s->t < 2.0);
    ASSERT_TRUE(bl_mbs_hist_row(h, h->nrow - 1)[0] <= s->t);
    bl_mbs_hist_free(&h);
    bl_ctx_clear(c);

    bl_mbs_free(&s);
    ASSERT_EQ_INT((int)c->alloc_current, 0);
    bl_ctx_free(&c);
    return BL_TEST_END();
}
