/*
 * test_ffr_modes.c -- the FE-side adapter (modes_rows.h) and the FFR body built from its rows
 * (bl_sim_ffr_data): node shapes picked from the rows of the ux, uy, uz equations (0 for
 * constrained DOF), all 6 rows per node with the rotations 0 for a 3-DOF node,
 * omega = sqrt(lambda), zeta from the modal damping, the same data through a restricted
 * ("nodal elimination") basis; and the resulting fixed-frame body under a constant point
 * force settles at the static modal solution u = sum_k phi_k phi_k^T F / omega_k^2.
 */
#include <math.h>
#include <string.h>

#include "bl_test.h"
#include "dof.h"
#include "mbs.h"
#include "modes.h"
#include "modes_rows.h"
#include "sim.h"

int main(void)
{
    bl_ctx *c = bl_ctx_new();
    bl_modes *m = NULL;
    ASSERT_EQ_INT(bl_modes_new(c, 5, 2, 0, &m), 0);
    m->lambda[0] = 100, m->lambda[1] = 400;
    double col0[5] = { 0.1, 0.2, 0.3, 0.4, 0.5 }, col1[5] = { -0.5, 0.1, 0.0, 0.2, -0.3 };
    memcpy(m->phi, col0, sizeof col0);
    memcpy(m->phi + 5, col1, sizeof col1);
    bl_modes_damping_uniform(m, 0.3);
    /* node 0: ux uy uz -> eq 0 1 2; node 1: ux eq 3, uy constrained, uz eq 4 */
    int eq[12] = { 0, 1, 2, -2, -2, -2, 3, -1, 4, -2, -2, -2 };
    bl_dofmap dm;
    memset(&dm, 0, sizeof dm);
    dm.nnodes = 2, dm.eq = eq, dm.neq = 5;
    double xyz[6] = { 0, 0, 0, 1.5, 0, 0 };
    int nodes[2] = { 1, 0 };
    bl_ffr_data d;
    bl_modes_rows *rw = NULL;
    ASSERT_EQ_INT(bl_modes_rows_extract(c, m, &dm, xyz, nodes, 2, 0, &rw), 0);
    ASSERT_EQ_INT(rw->ncols, 2);
    ASSERT_EQ_INT(rw->ndof[0], 3);
    ASSERT_ABS(rw->phi[(6 * 0 + 4) * 2 + 0], 0, 0);   /* no rotation rows on a 3-DOF node */
    ASSERT_NEAR(rw->phi[(6 * 1 + 1) * 2 + 0], 0.2, 1e-15);  /* node 0 uy: row 1 */
    ASSERT_EQ_INT(bl_sim_ffr_data(c, rw, &d), 0);
    ASSERT_EQ_INT(d.nmodes, 2);
    ASSERT_NEAR(d.omega[0], 10, 1e-15);
    ASSERT_NEAR(d.omega[1], 20, 1e-15);
    ASSERT_NEAR(d.zeta[1], 0.3, 1e-15);
    ASSERT_NEAR(d.nx[0], 1.5, 1e-15);
    /* node 1 (attachment 0): ux row 3, uy 0, uz row 4 */
    ASSERT_NEAR(d.nphi[0 * 2 + 0], 0.4, 1e-15);
    ASSERT_NEAR(d.nphi[0 * 2 + 1], 0.2, 1e-15);
    ASSERT_ABS(d.nphi[1 * 2 + 0], 0, 0);
    ASSERT_NEAR(d.nphi[2 * 2 + 0], 0.5, 1e-15);
    ASSERT_NEAR(d.nphi[2 * 2 + 1], -0.3, 1e-15);
    /* node 0 (attachment 1): rows 0 1 2 */
    ASSERT_NEAR(d.nphi[(3 + 1) * 2 + 0], 0.2, 1e-15);
    ASSERT_NEAR(d.nphi[(3 + 0) * 2 + 1], -0.5, 1e-15);
    /* the same through a restricted basis (rows 4 and 3 only, in that order) */
    bl_modes *r = NULL;
    int sel[2] = { 4, 3 };
    ASSERT_EQ_INT(bl_modes_restrict(m, sel, 2, &r), 0);
    bl_modes_rows *r2 = NULL;
    ASSERT_EQ_INT(bl_modes_rows_extract(c, r, &dm, xyz, nodes, 1, 0, &r2), 0);
    for (int i = 0; i < 12; i++) ASSERT_ABS(r2->phi[i], rw->phi[i], 0);
    bl_modes_rows_free(c, &r2);
    int bad[1] = { 9 };
    ASSERT_EQ_INT(bl_modes_rows_extract(c, m, &dm, xyz, bad, 1, 0, &r2), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "node index 9 out of range");
    ASSERT_EQ_INT(bl_modes_rows_extract(c, m, &dm, xyz, nodes, 1, 3, &r2), BL_EINVAL);
    ASSERT_STR_CONTAINS(bl_ctx_message(c), "3 columns asked");
    bl_modes_rows_free(c, &rw);
    /* fixed-frame body, constant force at model node 1 -> static modal solution */
    bl_mbs *s = NULL;
    bl_mbs_new(c, &s);
    int b = bl_mbs_add_ffr(s, "track", &d, 1, NULL, NULL, NULL, NULL);
    bl_marker mk;
    bl_marker_set(&mk, b, NULL, NULL, 0);
    double F[3] = { 200, 0, -1000 };
    bl_mbs_add_point_force(s, "wheel", &mk, F, NULL, NULL);
    bl_ode_opts o = { 0 };
    o.method = BL_INT_ABM, o.h = 1e-3;
    bl_mbs_set_integrator(s, &o);
    ASSERT_EQ_INT(bl_mbs_advance(s, 12), 0);
    double rr[3], rd[3], ue[3] = { 0, 0, 0 };
    bl_mbs_marker_state(s, &mk, rr, rd);
    for (int k = 0; k < 2; k++) {
        double f = 0;
        for (int a = 0; a < 3; a++) f += d.nphi[a * 2 + k] * F[a];
        for (int a = 0; a < 3; a++) ue[a] += d.nphi[a * 2 + k] * f / (d.omega[k] * d.omega[k]);
    }
    printf("static: u = %.9f %.9f %.9f, expected %.9f %.9f %.9f\n", rr[0] - 1.5, rr[1], rr[2],
           ue[0], ue[1], ue[2]);
    ASSERT_NEAR(rr[0] - 1.5, ue[0], 1e-8);
    ASSERT_NEAR(rr[2], ue[2], 1e-8);
    bl_mbs_free(&s);
    bl_ffr_data_release(c, &d);
    bl_modes_free(&r);
    bl_modes_free(&m);
    ASSERT_EQ_INT(c->alloc_current, 0);
    bl_ctx_free(&c);
    return BL_TEST_END();
}
