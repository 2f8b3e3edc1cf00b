/*
 * test_modal_truncation.c -- the modal-truncation check (modal_truncation.h) against the
 * closed form of a simply supported Euler-Bernoulli beam under a point load P at x = a
 * (b = L - a), planar (z) bending:
 *   static deflection under the load  w_s = P a^2 b^2 / (3 EI L)               (Roark)
 *   mode n: phi_n = sqrt(2 / (rho A L)) sin(n pi x / L), omega_n^2 = (n pi / L)^4 EI / (rho A)
 *   so the captured share with modes 1..N is
 *     r_N = sum_n 2 L^3 sin^2(n pi a / L) / (n^4 pi^4)  /  (a^2 b^2 / (3 L)),
 *   e.g. 96 / pi^4 = 0.98555 for one mode and a = L/2, 0.7262 for a = L/10
 *   (sum over all n gives 1: the Fourier series of the static deflection).
 * Also: static corrections for a unit load at the loaded DOF make the share 1 (to rounding);
 * the check inside bl_modal_solve (the solver's factorization) equals the standalone
 * bl_modal_truncation; a shifted solve gives NAN; bad input is refused.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "bl_test.h"
#include "mesher.h"
#include "modal.h"
#include "modal_truncation.h"

static const double L = 10.0, H = 0.05, B = 0.3, E = 210e9, RHO = 7850;
#define NEL 100

/* Closed-form share with the first nmodes modes, load at a. */
static double share(double a, int nmodes)
{
    double b = L - a, c = 0;
    for (int n = 1; n <= nmodes; n++) {
        double s = sin(n * M_PI * a / L);
        c += 2 * L * L * L * s * s / (pow(n, 4) * pow(M_PI, 4));
    }
    return c / (a * a * b * b / (3 * L));
}

typedef struct beam {
    bl_model *m;
    bl_assembly *a;
    int node[NEL + 1];
} beam;

/* Planar simply supported beam: uy, rx, rz fixed everywhere, ux also at x = 0. */
static int beam_new(bl_ctx *ctx, beam *bm)
{
    bm->m = bl_model_new(ctx);
    bl_material mat = {.E = E, .nu = 0.3, .rho = RHO};
    snprintf(mat.name, sizeof mat.name, "steel");
    bl_section sec;
    memset(&sec, 0, sizeof sec);
    snprintf(sec.name, sizeof sec.name, "flat");
    sec.A = B * H;
    sec.Iyy = B * H * H * H / 12;   /* local y horizontal (orient): vertical bending */
    sec.Izz = H * B * B * B / 12;
    sec.J = 1e-6;
    sec.orient[1] = 1;              /* ky = kz = 0: Euler-Bernoulli */
    int im = bl_model_add_material(bm->m, &mat), is = bl_model_add_section(bm->m, &sec);
    int ip = bl_model_add_part(bm->m, "beam", BL_HEX_FULL), *nodes = NULL, nn = 0;
    double pts[6] = {0, 0, 0, L, 0, 0};
    int st = bl_mesh_beam(bm->m, pts, 2, NEL, im, is, ip, NULL, &nodes, &nn);
    if (st || nn != NEL + 1) return st ? st : -1;
    for (int i = 0; i <= NEL; i++) bm->node[i] = nodes[i];
    bl_free(ctx, nodes);
    for (int i = 0; !st && i <= NEL; i++) {
        unsigned mask = 2u | 8u | 32u;                 /* uy, rx, rz */
        if (i == 0) mask |= 1u | 4u;                   /* ux, uz */
        if (i == NEL) mask |= 4u;                      /* uz */
        st = bl_model_fix(bm->m, bm->node[i], mask, NULL);
    }
    if (!st) st = bl_assembly_new(ctx, bm->m, &bm->a);
    if (!st) st = bl_assembly_build(bm->a, BL_ASM_K | BL_ASM_M);
    return st;
}

/* Free equation of uz at beam node i. */
static int eq_uz(const beam *bm, int i) { return bm->a->dof->eq[6 * bm->node[i] + 2]; }

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    beam bm;
    memset(&bm, 0, sizeof bm);
    int st = beam_new(ctx, &bm);
    if (st) printf("%s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    int n = bm.a->dof->neq, imid = NEL / 2, iten = NEL / 10;
    static double F[2 * 3 * (NEL + 1)];
    ASSERT_TRUE(n <= 3 * (NEL + 1));
    memset(F, 0, sizeof F);
    F[eq_uz(&bm, imid)] = -1e5;          /* pattern 1: midspan */
    F[n + eq_uz(&bm, iten)] = 2.0;       /* pattern 2: a = L/10 (ratio independent of P) */
    double out[6], out2[6];

    /* one mode (the hook inside the solve) and three modes */
    for (int nm = 1; nm <= 3; nm += 2) {
        bl_modal_opts o;
        bl_modal_opts_default(&o);
        o.count = nm;
        o.trunc_F = F;
        o.trunc_nf = 2;
        o.trunc_out = out;
        bl_modes *md = NULL;
        st = bl_modal_solve(ctx, &bm.a->cc, bm.a->K, bm.a->M, &o, &md, NULL);
        if (st) printf("%s\n", bl_ctx_message(ctx));
        ASSERT_EQ_INT(st, 0);
        if (!md) continue;
        printf("%d mode(s): midspan share %.6f (closed form %.6f), a = L/10 %.6f (%.6f)\n", nm,
               out[0], share(L / 2, nm), out[3], share(L / 10, nm));
        ASSERT_NEAR(out[0], share(L / 2, nm), 1e-4);
        ASSERT_NEAR(out[3], share(L / 10, nm), 1e-4);
        /* compliance f . u_static = P^2 a^2 b^2 / (3 EI L) */
        double EI = E * B * H * H * H / 12;
        ASSERT_NEAR(out[1], 1e10 * pow(L / 2, 4) / (3 * EI * L), 1e-8);
        ASSERT_NEAR(out[2], out[0] * out[1], 1e-12);
        if (nm == 1) {
            ASSERT_NEAR(out[0], 96 / pow(M_PI, 4), 1e-4);
            ASSERT_TRUE(out[3] < BL_MODAL_TRUNCATION_WARN);
        }
        /* the standalone check (own factorization) gives the same */
        st = bl_modal_truncation(ctx, &bm.a->cc, bm.a->K, bm.a->M, md, F, 2, out2);
        ASSERT_EQ_INT(st, 0);
        for (int k = 0; k < 6; k++) ASSERT_NEAR(out2[k], out[k], 1e-10);
        bl_modes_free(&md);
    }

    /* static corrections at both loaded DOFs: the whole static flexibility is captured */
    {
        int dofs[2] = {eq_uz(&bm, imid), eq_uz(&bm, iten)};
        bl_modal_opts o;
        bl_modal_opts_default(&o);
        o.count = 1;
        o.enrich = dofs;
        o.nenrich = 2;
        o.trunc_F = F;
        o.trunc_nf = 2;
        o.trunc_out = out;
        bl_modes *md = NULL;
        st = bl_modal_solve(ctx, &bm.a->cc, bm.a->K, bm.a->M, &o, &md, NULL);
        ASSERT_EQ_INT(st, 0);
        printf("1 mode + 2 static corrections: shares %.12f, %.12f\n", out[0], out[3]);
        ASSERT_NEAR(out[0], 1.0, 1e-9);
        ASSERT_NEAR(out[3], 1.0, 1e-9);
        bl_modes_free(&md);
    }

    /* a shifted solve has no factorization of K: NAN, not an error */
    {
        bl_modal_opts o;
        bl_modal_opts_default(&o);
        o.count = 2;
        o.shift_set = 1;
        o.shift = -10;
        o.trunc_F = F;
        o.trunc_nf = 1;
        o.trunc_out = out;
        bl_modes *md = NULL;
        st = bl_modal_solve(ctx, &bm.a->cc, bm.a->K, bm.a->M, &o, &md, NULL);
        ASSERT_EQ_INT(st, 0);
        ASSERT_TRUE(isnan(out[0]) && isnan(out[1]) && isnan(out[2]));
        /* bad input: restricted modes, missing output */
        int rows[2] = {0, 1};
        bl_modes *r = NULL;
        if (md && bl_modes_restrict(md, rows, 2, &r) == 0) {
            st = bl_modal_truncation(ctx, &bm.a->cc, bm.a->K, bm.a->M, r, F, 1, out);
            ASSERT_EQ_INT(st, BL_EINVAL);
            ASSERT_STR_CONTAINS(bl_ctx_message(ctx), "truncation");
        }
        bl_modes_free(&r);
        o.shift_set = 0;
        o.trunc_out = NULL;
        st = bl_modal_solve(ctx, &bm.a->cc, bm.a->K, bm.a->M, &o, &r, NULL);
        ASSERT_EQ_INT(st, BL_EINVAL);
        ASSERT_TRUE(r == NULL);
        bl_modes_free(&md);
    }
    bl_assembly_free(&bm.a);
    bl_model_free(&bm.m);
    bl_ctx_free(&ctx);
    return BL_TEST_END();
}
