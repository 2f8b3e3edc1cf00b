/*
 * test_modal_ccx.c -- frequencies of an imported .inp solid model against CalculiX ccx 2.20
 * *FREQUENCY on the same file: a distorted 16 x 4 x 5 C3D8 cantilever block (1440 free DOF,
 * so the Lanczos path, not the dense one), 20 modes.  ccx prints eigenvalues with 7
 * significant digits, so agreement is required to 1e-6 relative; residuals <= 1e-8,
 * Phi^T M Phi = I to 1e-10 and the Sturm check as for every solve.  The same mesh with
 * C3D8I to the same 1e-6: an imported model keeps the 9 incompatible-mode DOF of each
 * C3D8I as global DOF with ccx's bubble mass (model.h BL_INCOMPAT_GLOBAL, 2880 extra DOF
 * here); the condensed (massless-bubble) model is 10-16 % off in lambda for modes 5..20,
 * which the test also checks, so the comparison can fail.  Statics: the same file with
 * gravity, a tip load and a prescribed tip displacement gives the same nodal displacements
 * and reactions with global and condensed internal DOF (static condensation is exact).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "assembly.h"
#include "bl_test.h"
#include "io.h"
#include "modal.h"
#include "static.h"

#include "test_ccx_cantilever.h"

/* Compare the first ncheck eigenvalues to tol (all NMODES are printed); incompat < 0 keeps
 * the importer's choice, else sets model.incompatible_dofs.  Returns the largest relative
 * eigenvalue difference to ccx. */
static double compare(const char *type, double tol, int ncheck, int incompat)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    char mesh[1024], job[64];
    snprintf(job, sizeof job, "modal_ccx_%s", type);
    snprintf(mesh, sizeof mesh, "%s/%s_mesh.inp", BL_TEST_TMP, job);
    write_mesh(mesh, type);
    bl_model *m = bl_model_new(ctx);
    bl_assembly *a = NULL;
    bl_modes *md = NULL;
    int st = bl_io_read_inp(m, mesh);
    if (incompat >= 0) m->incompatible_dofs = incompat;
    if (!st) st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_K | BL_ASM_M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = NMODES;
    if (!st) st = bl_modal_solve(ctx, &a->cc, a->K, a->M, &o, &md, NULL);
    if (st) printf("%s: %s\n", type, bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    double eig[NMODES];
    char name[80];
    snprintf(name, sizeof name, "%s_mesh.inp", job);
    int rc = run_ccx(job, name, eig);
    ASSERT_EQ_INT(rc, 0);
    double dmax = 0;
    if (md && rc == 0) {
        double rmax = 0;
        ASSERT_TRUE(md->ndof > BL_MODAL_DENSE_MAX);
        for (int j = 0; j < NMODES; j++) {
            dmax = fmax(dmax, fabs(md->lambda[j] - eig[j]) / eig[j]);
            rmax = fmax(rmax, md->resid[j]);
            if (j < ncheck) ASSERT_NEAR(md->lambda[j], eig[j], tol);
        }
        printf("%s: %d DOF, f1 = %.6f Hz (ccx %.6f), f%d = %.4f Hz; max |dlambda|/lambda vs "
               "ccx %.2e; max resid %.2e; orth %.2e; Sturm %d\n", type, md->ndof, md->freq[0],
               sqrt(eig[0]) / (2 * M_PI), NMODES, md->freq[NMODES - 1], dmax, rmax,
               md->orth_err, md->sturm_count);
        ASSERT_TRUE(rmax <= 1e-8);
        ASSERT_TRUE(md->orth_err <= 1e-10);
        ASSERT_EQ_INT(md->sturm_count, NMODES);
    }
    bl_modes_free(&md);
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
    return dmax;
}

/* Static solution of the C3D8I mesh with global or condensed internal DOF: gravity, a
 * tip load and a prescribed tip displacement (exercises f -= K_fc u_c on internal rows). */
static bl_static_result *solve_static(bl_ctx *ctx, const char *mesh, int incompat, int *neq)
{
    bl_model *m = bl_model_new(ctx);
    bl_static_result *r = NULL;
    int st = bl_io_read_inp(m, mesh);
    m->incompatible_dofs = incompat;
    m->gravity[2] = -9.81;
    double f[6] = {0, 2e5, -1e6, 0, 0, 0}, v[6] = {0, 0, -1e-4, 0, 0, 0};
    if (!st) st = bl_model_add_load(m, bl_model_node_by_id(m, nid(NX, NY, NZ)), f);
    if (!st) st = bl_model_fix(m, bl_model_node_by_id(m, nid(NX, 0, 0)), 4u, v);
    if (!st) st = bl_static_solve(ctx, m, &r);
    if (st) printf("static: %s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    *neq = r ? r->neq : 0;
    bl_model_free(&m);
    return r;
}

static void static_same(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    char mesh[1024];
    snprintf(mesh, sizeof mesh, "%s/modal_ccx_C3D8I_mesh.inp", BL_TEST_TMP);
    int ng = 0, nc = 0;
    bl_static_result *g = solve_static(ctx, mesh, BL_INCOMPAT_GLOBAL, &ng);
    bl_static_result *c = solve_static(ctx, mesh, BL_INCOMPAT_CONDENSED, &nc);
    ASSERT_EQ_INT(ng - nc, 9 * NX * NY * NZ);
    if (g && c) {
        double umax = 0, du = 0, rmax = 0, dr = 0;
        int n6 = 6 * (NX + 1) * (NY + 1) * (NZ + 1);
        for (int i = 0; i < n6; i++) {
            umax = fmax(umax, fabs(c->u[i]));
            du = fmax(du, fabs(g->u[i] - c->u[i]));
            rmax = fmax(rmax, fabs(c->r[i]));
            dr = fmax(dr, fabs(g->r[i] - c->r[i]));
        }
        printf("static C3D8I global vs condensed: %d vs %d DOF, max |du|/max|u| %.2e, "
               "max |dR|/max|R| %.2e\n", ng, nc, du / umax, dr / rmax);
        ASSERT_TRUE(umax > 0 && du <= 1e-9 * umax);
        ASSERT_TRUE(rmax > 0 && dr <= 1e-9 * rmax);
    }
    bl_static_result_free(ctx, &g);
    bl_static_result_free(ctx, &c);
    bl_ctx_free(&ctx);
}

int main(void)
{
    compare("C3D8", 1e-6, NMODES, -1);
    /* C3D8I with global internal DOF and ccx's bubble mass (on request; the default for
     * every file type is condensed) */
    compare("C3D8I", 1e-6, NMODES, BL_INCOMPAT_GLOBAL);
    /* condensed, massless bubbles: close for the lowest bending modes only, far above */
    double dcond = compare("C3D8I", 5e-3, 3, BL_INCOMPAT_CONDENSED);
    ASSERT_TRUE(dcond > 0.05);
    static_same();
    return BL_TEST_END();
}
