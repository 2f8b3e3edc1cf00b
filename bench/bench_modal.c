/*
 * bench_modal.c -- the modal benchmark: a hexahedral slab (the seed's bridge-like model:
 * C3D8 concrete block fixed on its base), assembled by core/assembly, lowest n modes by
 * bl_modal_solve with the time breakdown (factorization, block solves, orthogonalization,
 * Rayleigh-Ritz, Sturm check, residuals) and peak memory.  Optionally exports K, M as Matrix
 * Market for SciPy (bench/modal_peer.py) and the mesh as a CalculiX .inp with *FREQUENCY,
 * so bench/modal.sh can run the peers on the same matrices/mesh in the same run.
 *
 *   bench_modal [--cells NX NY NZ] [--modes N] [--block B] [--ncv M] [--tol T] [--[no-]purify]
 *               [--mm DIR] [--inp FILE]
 *               [--freq FILE] [--floor] [--sturm-beside -1|0|1] [--range FMIN FMAX]
 *               [--band -1|0|1]
 * --range solves for every mode in [FMIN, FMAX] Hz instead of --modes; --band picks where
 * its shift goes (bl_modal_opts.band: -1 below the spectrum, 1 inside the band, 0 auto).
 * Defaults: 80 x 26 x 28 cells (81*27*29 = 63 423 nodes, ~183 000 free DOF), 300 modes.
 */
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "assembly.h"
#include "ctx.h"
#include "io.h"
#include "mesher.h"
#include "modal.h"
#include "model.h"
#include "sn_solve.h"

static long peak_rss_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "VmHWM:", 6) == 0) kb = atol(line + 6);
    if (f) fclose(f);
    return kb;
}

static double cpu_seconds(void)
{
    struct rusage r;
    getrusage(RUSAGE_SELF, &r);
    return r.ru_utime.tv_sec + r.ru_stime.tv_sec + 1e-6 * (r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}

/* The floor the solver is measured against (issue 17): one supernodal LL^T factorization of
 * K (analysis + numeric, the solver's settings) plus ceil(2.5 x modes / b) block solves of b
 * random right-hand sides, timed here on the same matrix with the same threads.  Prints the
 * figures and returns the floor [s]. */
static double floor_time(cholmod_sparse *K, cholmod_common *cc, int nmodes, int b)
{
    double t0 = bl_time_now();
    int sn = cc->supernodal, fll = cc->final_ll;
    cc->supernodal = CHOLMOD_SUPERNODAL;
    cc->final_ll = 1;
    cholmod_factor *L = cholmod_analyze(K, cc);
    if (L) cholmod_factorize(K, L, cc);
    cc->supernodal = sn;
    cc->final_ll = fll;
    double tf = bl_time_now() - t0;
    if (!L || cc->status < CHOLMOD_OK) return NAN;
    int n = (int)K->nrow, nb = (int)ceil(2.5 * nmodes / b);
    cholmod_dense *B = cholmod_allocate_dense((size_t)n, (size_t)b, (size_t)n, CHOLMOD_REAL, cc);
    cholmod_dense *X = NULL, *Y = NULL, *E = NULL;
    double *bx = B->x;
    unsigned long long r = 88172645463325252ULL;
    for (size_t i = 0; i < (size_t)n * b; i++) {
        r ^= r << 13, r ^= r >> 7, r ^= r << 17;
        bx[i] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
    }
    double t1 = bl_time_now();
    for (int k = 0; k < nb; k++) cholmod_solve2(CHOLMOD_A, L, B, NULL, &X, NULL, &Y, &E, cc);
    double ts = bl_time_now() - t1;
    printf("  floor: factorization %.2f s + %d block solves of %d (2.5 x %d modes) %.2f s = "
           "%.2f s\n", tf, nb, b, nmodes, ts, tf + ts);
    /* the same solves by ballast's kernels (core/fe/sn_solve.c): the floor is the faster */
    if (bl_sn_solve_ok(L)) {
        double *W = malloc(sizeof(double) * bl_sn_solve_work((size_t)n));
        double *Yb = malloc(sizeof(double) * (size_t)n * b);
        double t2 = bl_time_now();
        for (int k = 0; W && Yb && k < nb; k++) bl_sn_solve(L, bx, Yb, b, W);
        double tsn = bl_time_now() - t2;
        printf("  floor: the same %d block solves by ballast's kernels (one thread) %.2f s = "
               "%.2f s\n", nb, tsn, tf + tsn);
        if (W && Yb && tsn < ts) ts = tsn;
        free(W);
        free(Yb);
    }
    cholmod_free_dense(&B, cc);
    cholmod_free_dense(&X, cc);
    cholmod_free_dense(&Y, cc);
    cholmod_free_dense(&E, cc);
    cholmod_free_factor(&L, cc);
    return tf + ts;
}

/* Slab L x B x H [m] on a fixed base, C3D8, concrete E = 30 GPa, nu = 0.2, rho = 2400. */
static int build_model(bl_ctx *ctx, const int n[3], bl_model **out)
{
    bl_model *m = bl_model_new(ctx);
    if (!m) return BL_ENOMEM;
    bl_material mat = {.E = 30e9, .nu = 0.2, .rho = 2400};
    snprintf(mat.name, sizeof mat.name, "concrete");
    int im = bl_model_add_material(m, &mat), ip = bl_model_add_part(m, "slab", BL_HEX_FULL);
    double L = 40, B = 13, H = 14;
    bl_block_opts o;
    memset(&o, 0, sizeof o);
    double c[8][3] = {{0, 0, 0}, {L, 0, 0}, {L, B, 0}, {0, B, 0},
                      {0, 0, H}, {L, 0, H}, {L, B, H}, {0, B, H}};
    memcpy(o.corner, c, sizeof c);
    memcpy(o.n, n, sizeof o.n);
    o.mat = im;
    o.part = ip;
    o.variant = BL_HEX_FULL;
    int first, st = im < 0 ? im : ip < 0 ? ip : bl_mesh_block(m, &o, &first, NULL, NULL);
    for (int i = 0; !st && i < m->nnodes; i++)
        if (m->x[3 * i + 2] < 1e-9) st = bl_model_fix(m, i, 7u, NULL);
    if (st) {
        bl_model_free(&m);
        return st;
    }
    *out = m;
    return BL_OK;
}

static int write_freq(const bl_modes *md, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    for (int j = 0; j < md->nmodes; j++) fprintf(f, "%.15e\n", md->freq[j]);
    return fclose(f);
}

/* .inp of the mesh plus a *FREQUENCY step for ccx: nmodes, or for a range (fmax > 0) the
 * data line "nev, fmin, fmax" -- ccx then shifts to fmin and keeps the frequencies in the
 * range, so nev must cover every mode nearer fmin than the range's top (the caller passes
 * the count below fmax). */
static int write_inp(const bl_model *m, const char *path, int nmodes, double fmin, double fmax)
{
    if (bl_io_write_inp(m, path) != 0) return -1;
    FILE *f = fopen(path, "a");
    if (!f) return -1;
    fprintf(f, "*STEP\n*FREQUENCY,SOLVER=SPOOLES\n%d", nmodes);
    if (fmax > 0) fprintf(f, ", %.9g, %.9g", fmin, fmax);
    fprintf(f, "\n*END STEP\n");
    return fclose(f);
}

int main(int argc, char **argv)
{
    int n[3] = {80, 26, 28}, nmodes = 300, block = 0, ncv = 0, purify = 1, want_floor = 0,
        beside = 0, band = 0;
    double tol = 0, fmin = 0, fmax = 0;
    const char *mm = NULL, *inp = NULL, *freq = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--cells") && i + 3 < argc) {
            for (int d = 0; d < 3; d++) n[d] = atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--modes") && i + 1 < argc) nmodes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--block") && i + 1 < argc) block = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--ncv") && i + 1 < argc) ncv = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--tol") && i + 1 < argc) tol = atof(argv[++i]);
        else if (!strcmp(argv[i], "--no-purify")) purify = 0;
        else if (!strcmp(argv[i], "--sturm-beside") && i + 1 < argc) beside = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--purify")) purify = 2;
        else if (!strcmp(argv[i], "--range") && i + 2 < argc) {
            fmin = atof(argv[++i]);
            fmax = atof(argv[++i]);
        } else if (!strcmp(argv[i], "--band") && i + 1 < argc) band = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--mm") && i + 1 < argc) mm = argv[++i];
        else if (!strcmp(argv[i], "--inp") && i + 1 < argc) inp = argv[++i];
        else if (!strcmp(argv[i], "--freq") && i + 1 < argc) freq = argv[++i];
        else if (!strcmp(argv[i], "--floor")) want_floor = 1;
        else {
            fprintf(stderr, "bench_modal: unknown or incomplete argument '%s'\n", argv[i]);
            return 2;
        }
    }
    bl_ctx *ctx = bl_ctx_new();
    bl_model *m = NULL;
    bl_assembly *a = NULL;
    bl_modes *md = NULL;
    double t0 = bl_time_now();
    int st = build_model(ctx, n, &m);
    if (!st) st = bl_assembly_new(ctx, m, &a);
    if (!st) st = bl_assembly_build(a, BL_ASM_K | BL_ASM_M);
    double t_asm = bl_time_now() - t0;
    if (st) {
        fprintf(stderr, "bench_modal: %s\n", bl_ctx_message(ctx));
        return 1;
    }
    printf("model: %d nodes, %d hex8, %d free DOF; assembly %.2f s\n", m->nnodes, m->nel,
           a->dof->neq, t_asm);
    if (inp && !(fmax > 0) && write_inp(m, inp, nmodes, 0, 0) != 0)
        fprintf(stderr, "bench_modal: writing %s failed\n", inp);
    if (mm) {
        char p[4096];
        snprintf(p, sizeof p, "%s/K.mtx", mm);
        FILE *f = fopen(p, "w");
        if (f) cholmod_write_sparse(f, a->K, NULL, NULL, &a->cc), fclose(f);
        snprintf(p, sizeof p, "%s/M.mtx", mm);
        f = fopen(p, "w");
        if (f) cholmod_write_sparse(f, a->M, NULL, NULL, &a->cc), fclose(f);
    }
    bl_modal_opts o;
    bl_modal_opts_default(&o);
    o.count = nmodes;
    o.block = block;
    o.ncv = ncv;
    o.purify = purify;
    o.sturm_beside = beside;
    o.band = band;
    if (fmax > 0) {
        o.count = 0;
        o.fmin = fmin;
        o.fmax = fmax;
    }
    if (tol > 0) o.tol = tol;
    bl_modal_stats s;
    double c0 = cpu_seconds();
    st = bl_modal_solve(ctx, &a->cc, a->K, a->M, &o, &md, &s);
    if (st) {
        fprintf(stderr, "bench_modal: %s\n", bl_ctx_message(ctx));
        return 1;
    }
    double cpu = cpu_seconds() - c0, rmax = 0;
    if (inp && fmax > 0 && write_inp(m, inp, md->sturm_count + 1, fmin, fmax) != 0)
        fprintf(stderr, "bench_modal: writing %s failed\n", inp);
    for (int j = 0; j < md->nmodes; j++) rmax = rmax > md->resid[j] ? rmax : md->resid[j];
    printf("ballast modal: %d modes, f1 = %.6f Hz, f%d = %.6f Hz\n", md->nmodes, md->freq[0],
           md->nmodes, md->freq[md->nmodes - 1]);
    printf("  %-34s %10.2f s\n", s.band ? "factorization (MUMPS LDL', in band)" :
           "factorization (supernodal LL')", s.t_factor);
    printf("  %-34s %10.2f s  (%d right-hand sides)\n", "block solves", s.t_solve, s.nsolve_cols);
    printf("  %-34s %10.2f s  (%d second passes)\n", "M-orthogonalization (BCGS2)", s.t_orth,
           s.nreorth);
    printf("  %-34s %10.2f s  (%d restarts, %s)\n", "Rayleigh-Ritz + restart + purify", s.t_rr,
           s.nrestart, s.purified ? "purified" : "purification not needed");
    printf("  %-34s %10.2f s\n", "sparse products M X, K X", s.t_mmul);
    printf("  %-34s %10.2f s\n", "Sturm check (LDL')", s.t_sturm);
    printf("  %-34s %10.2f s\n", "residuals + orthogonality", s.t_resid);
    printf("  %-34s %10.2f s  (CPU %.2f s)\n", "total", s.t_total, cpu);
    printf("  nnz(L) %.3g, max residual %.2e, orth error %.2e, Sturm count %d at %.6g Hz\n",
           s.nnz_L, rmax, md->orth_err, md->sturm_count,
           md->sturm_shift > 0 ? sqrt(md->sturm_shift) / (2 * M_PI) : 0.0);
    printf("  peak RSS %.1f MB\n", peak_rss_kb() / 1024.0);
    printf("BENCH ballast %.3f %.1f %.3e %.3f\n", s.t_total, peak_rss_kb() / 1024.0, rmax, cpu);
    if (want_floor) {
        double fl = floor_time(a->K, &a->cc, nmodes, s.block > 0 ? s.block : 16);
        printf("BENCH floor %.3f %.2f\n", fl, s.t_total / fl);
        printf("  ballast total / floor = %.2f (target <= 2)\n", s.t_total / fl);
    }
    if (freq && write_freq(md, freq) != 0) fprintf(stderr, "bench_modal: writing %s failed\n", freq);
    bl_modes_free(&md);
    bl_assembly_free(&a);
    bl_model_free(&m);
    bl_ctx_free(&ctx);
    return 0;
}
