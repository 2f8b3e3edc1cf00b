/*
 * test_modal_slepc.c -- the distributed modal backend (core/modal/modal_slepc.c), run by
 * ctest under `mpirun -n 2` (and usable on any number of ranks):
 *  1. the slab-on-springs mixed model (hex8 block, Timoshenko beam, springs; free
 *     DOF: 1 947, above the dense limit, so the serial solver takes its Lanczos path): 30
 *     modes by SLEPc equal the serial
 *     CHOLMOD block Lanczos's to 1e-8 relative, the shapes agree (|phi_s^T M phi_p| = 1 to
 *     1e-6 for the simple modes), residuals <= 1e-8, Phi^T M Phi = I to 1e-10, and the
 *     Sturm count from MUMPS's distributed inertia equals 30 (and the serial LDL^T count);
 *  2. an imported .inp (the distorted C3D8 cantilever of test_modal_ccx.c) against CalculiX
 *     ccx 2.20 on the same file to 2e-6 (ccx prints 7 digits);
 *  3. the Sturm check catches a dropped mode: the modes with column 4 removed give
 *     "1 mode(s) missed" from bl_modal_slepc_check, on every rank;
 *  4. a free block: refused at sigma = 0 ("negative shift"), with sigma = -1 its 6 rigid-body
 *     modes and the elastic ones equal to the serial solver's (1e-8);
 *  5. the collective pieces: every rank holds the same modes (bitwise: a checksum of lambda
 *     and phi all-reduced), the elements were shared (each rank assembled some).
 */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#include "assembly.h"
#include "bl_test.h"
#include "io.h"
#include "modal.h"
#include "modal_slepc.h"
#include "par.h"
#include "test_ccx_cantilever.h"
#include "test_slab_model.h"

static int rank;

/* the same on every rank? (max and min of a checksum agree) */
static int same_on_all(const bl_modes *m)
{
    uint64_t h = bl_fnv1a64(BL_FNV_OFFSET, m->lambda, sizeof(double) * (size_t)m->ncols);
    h = bl_fnv1a64(h, m->phi, sizeof(double) * (size_t)m->ncols * (size_t)m->ndof);
    unsigned long long a = h, lo = 0, hi = 0;
    MPI_Allreduce(&a, &lo, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(&a, &hi, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
    return lo == hi;
}

static void slab_vs_serial(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    int *bn = NULL, nbn = 0;
    bl_model *m = test_slab_model(ctx, 16, 8, 4, 20, 0, 0, &bn, &nbn);
    bl_free(ctx, bn);
    bl_assembly *a = NULL;
    bl_modes *ms = NULL, *mp = NULL, *md = NULL;
    int st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_K | BL_ASM_M);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 30;
    if (!st) st = bl_modal_solve(ctx, &a->cc, a->K, a->M, &o, &ms, NULL);
    ASSERT_EQ_INT(st, 0);
    bl_modal_stats sx;
    if (!st) st = bl_modal_slepc_solve(ctx, a, &o, &mp, &sx);
    if (st) printf("rank %d: %s\n", rank, bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    if (ms && mp) {
        ASSERT_TRUE(ms->ndof > BL_MODAL_DENSE_MAX);
        ASSERT_EQ_INT(mp->nmodes, ms->nmodes);
        double dl = 0, rmax = 0, dshape = 0;
        double *Mx = malloc(sizeof(double) * (size_t)ms->ndof);
        for (int j = 0; j < ms->nmodes && j < mp->nmodes; j++) {
            dl = fmax(dl, fabs(mp->lambda[j] - ms->lambda[j]) / ms->lambda[j]);
            rmax = fmax(rmax, mp->resid[j]);
            /* simple eigenvalues only: a repeated pair's vectors span the same plane only */
            int simple = (j == 0 || ms->lambda[j] - ms->lambda[j - 1] > 1e-6 * ms->lambda[j]) &&
                         (j + 1 >= ms->nmodes || ms->lambda[j + 1] - ms->lambda[j] > 1e-6 * ms->lambda[j]);
            if (!simple) continue;
            bl_assembly_symv(a->M, bl_modes_shape(mp, j), Mx);
            double c = 0;
            for (int i = 0; i < ms->ndof; i++) c += bl_modes_shape(ms, j)[i] * Mx[i];
            dshape = fmax(dshape, fabs(fabs(c) - 1));
        }
        free(Mx);
        if (rank == 0)
            printf("slab: %d DOF, %d modes on %d ranks: max |dlambda|/lambda vs serial %.2e, "
                   "shapes 1 - |phi_s^T M phi_p| <= %.2e, max resid %.2e, orth %.2e, Sturm %d "
                   "(serial %d); factor %.2f s, solve %.2f s, %d right-hand sides\n", mp->ndof,
                   mp->nmodes, bl_par_size(), dl, dshape, rmax, mp->orth_err, mp->sturm_count,
                   ms->sturm_count, sx.t_factor, sx.t_solve, sx.nsolve_cols);
        ASSERT_TRUE(dl <= 1e-8);
        ASSERT_TRUE(dshape <= 1e-6);
        ASSERT_TRUE(rmax <= 1e-8);
        ASSERT_TRUE(mp->orth_err <= 1e-10);
        ASSERT_EQ_INT(mp->sturm_count, 30);
        ASSERT_EQ_INT(mp->sturm_count, ms->sturm_count);
        ASSERT_TRUE(same_on_all(mp));
        ASSERT_EQ_INT(sx.threads, bl_par_size());
        /* 3: a dropped mode is caught by the distributed inertia */
        st = bl_modes_drop(mp, 4, &md);
        ASSERT_EQ_INT(st, 0);
        st = bl_modal_slepc_check(ctx, a, md, mp->lambda[mp->nmodes - 1] * 1.05);
        if (rank == 0) printf("dropped mode 5: %s\n", bl_ctx_message(ctx));
        ASSERT_EQ_INT(st, BL_ESTATE);
        ASSERT_TRUE(strstr(bl_ctx_message(ctx), "1 mode(s) missed") != NULL);
        ASSERT_EQ_INT(md->sturm_count, 30);
        /* and the complete set passes the same check */
        st = bl_modal_slepc_check(ctx, a, mp, mp->lambda[mp->nmodes - 1] * 1.05);
        ASSERT_EQ_INT(st, 0);
    }
    /* what the backend refuses, by name */
    o.count = 0, o.fmin = 0, o.fmax = 100;
    bl_modes *mr = NULL;
    st = bl_modal_slepc_solve(ctx, a, &o, &mr, NULL);
    ASSERT_EQ_INT(st, BL_EUNSUP);
    ASSERT_TRUE(strstr(bl_ctx_message(ctx), "range") != NULL);
    bl_modes_free(&md);
    bl_modes_free(&mp);
    bl_modes_free(&ms);
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
}

/* a free (unconstrained) block: refused at sigma = 0 with the serial solver's advice; with a
 * negative shift the 6 rigid-body modes (f ~ 0) and the elastic ones, equal to the serial
 * solver's with the same shift */
static void free_block(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    bl_model *m = bl_model_new(ctx);
    bl_material mat = {.E = 30e9, .nu = 0.2, .rho = 2400};
    snprintf(mat.name, sizeof mat.name, "concrete");
    int im = bl_model_add_material(m, &mat), ip = bl_model_add_part(m, "b", BL_HEX_FULL);
    bl_block_opts bo;
    memset(&bo, 0, sizeof bo);
    const double c[8][3] = {{0, 0, 0}, {3, 0, 0}, {3, 1, 0}, {0, 1, 0},
                            {0, 0, 0.6}, {3, 0, 0.6}, {3, 1, 0.6}, {0, 1, 0.6}};
    memcpy(bo.corner, c, sizeof c);
    bo.n[0] = 15, bo.n[1] = 5, bo.n[2] = 4, bo.mat = im, bo.part = ip, bo.variant = -1;
    int first = 0, *nodes = NULL, nn = 0;
    bl_mesh_block(m, &bo, &first, &nodes, &nn);
    bl_free(ctx, nodes);
    bl_assembly *a = NULL;
    bl_modes *ms = NULL, *mp = NULL;
    int st = bl_assembly_new(ctx, m, &a);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = 12;
    if (!st) st = bl_modal_slepc_solve(ctx, a, &o, &mp, NULL);
    if (rank == 0) printf("free block, sigma = 0: %s\n", bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, BL_ESINGULAR);
    ASSERT_TRUE(strstr(bl_ctx_message(ctx), "negative shift") != NULL);
    o.shift_set = 1, o.shift = -1;
    st = bl_modal_slepc_solve(ctx, a, &o, &mp, NULL);
    ASSERT_EQ_INT(st, 0);
    st = bl_assembly_build(a, BL_ASM_K | BL_ASM_M);
    if (!st) st = bl_modal_solve(ctx, &a->cc, a->K, a->M, &o, &ms, NULL);
    ASSERT_EQ_INT(st, 0);
    if (ms && mp) {
        double rigid = 0, dl = 0;
        for (int j = 0; j < 6; j++) rigid = fmax(rigid, fabs(mp->lambda[j]));
        for (int j = 6; j < 12; j++) dl = fmax(dl, fabs(mp->lambda[j] - ms->lambda[j]) / ms->lambda[j]);
        if (rank == 0)
            printf("free block, sigma = -1: 6 rigid |lambda| <= %.2e, elastic 7..12 vs serial "
                   "%.2e, f7 = %.4f Hz, Sturm %d\n", rigid, dl, mp->freq[6], mp->sturm_count);
        ASSERT_TRUE(rigid <= 1e-6 * mp->lambda[6]);
        ASSERT_TRUE(dl <= 1e-8);
        ASSERT_EQ_INT(mp->sturm_count, 12);
    }
    bl_modes_free(&ms);
    bl_modes_free(&mp);
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
}

/* 2: ccx on rank 0, its eigenvalues broadcast */
static void imported_vs_ccx(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ctx->quiet = 1;
    char mesh[1024], job[64] = "slepc_ccx_C3D8";
    snprintf(mesh, sizeof mesh, "%s/%s_mesh.inp", BL_TEST_TMP, job);
    double eig[NMODES];
    int rc = 0;
    if (rank == 0) {
        write_mesh(mesh, "C3D8");
        char name[80];
        snprintf(name, sizeof name, "%s_mesh.inp", job);
        rc = run_ccx(job, name, eig);
    }
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast(eig, NMODES, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    ASSERT_EQ_INT(rc, 0);
    bl_model *m = bl_model_new(ctx);
    bl_assembly *a = NULL;
    bl_modes *md = NULL;
    int st = bl_io_read_inp(m, mesh);
    if (!st) st = bl_assembly_new(ctx, m, &a);
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = NMODES;
    if (!st) st = bl_modal_slepc_solve(ctx, a, &o, &md, NULL);
    if (st) printf("rank %d: %s\n", rank, bl_ctx_message(ctx));
    ASSERT_EQ_INT(st, 0);
    if (md && rc == 0) {
        double dmax = 0;
        for (int j = 0; j < NMODES; j++) dmax = fmax(dmax, fabs(md->lambda[j] - eig[j]) / eig[j]);
        if (rank == 0)
            printf("imported C3D8 cantilever: %d DOF, f1 = %.6f Hz (ccx %.6f), max "
                   "|dlambda|/lambda vs ccx %.2e, Sturm %d\n", md->ndof, md->freq[0],
                   sqrt(eig[0]) / (2 * M_PI), dmax, md->sturm_count);
        ASSERT_TRUE(dmax <= 2e-6);
        ASSERT_EQ_INT(md->sturm_count, NMODES);
    }
    bl_modes_free(&md);
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
}

int main(void)
{
    bl_ctx *ctx = bl_ctx_new();
    ASSERT_EQ_INT(bl_par_petsc(ctx), 0);
    bl_ctx_free(&ctx);
    rank = bl_par_rank();
    slab_vs_serial();
    imported_vs_ccx();
    free_block();
    int fails = bl_test_fail_, all = 0;
    MPI_Allreduce(&fails, &all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (rank == 0) printf("%d rank(s), %d failure(s) in all ranks\n", bl_par_size(), all);
    int r = BL_TEST_END();
    bl_par_finalize();
    return all ? 1 : r;
}
