/*
 * modal_slepc.c -- the distributed modal backend (modal_slepc.h; docs/theory/modal.md §8).
 *
 * Assembly: every rank runs the same symbolic phase (bl_assembly_new: DOF numbering and the
 * upper pattern, which gives the exact PETSc preallocation of its rows) and computes only
 * the elements whose lowest free equation lies in its row range, so most entries are local
 * and each element is computed once in the whole group; MatAssembly sends the rest.  The
 * eigenproblem K phi = lambda M phi is solved by SLEPc's Krylov-Schur (Stewart 2001;
 * Hernandez, Roman & Vidal, ACM TOMS 31, 2005) on the shift-and-invert operator
 * (K - sigma M)^{-1} M (Ericsson & Ruhe 1980), whose factorization is MUMPS's parallel
 * multifrontal LDL^T (Amestoy et al. 2001).  Completeness is Sylvester's law of inertia as
 * in the serial solver: the negative pivots of a MUMPS LDL^T of K - s M (ICNTL(13) = 1 so the
 * root front is factored without ScaLAPACK and its pivots are counted; PETSc MatGetInertia)
 * count the eigenvalues below s.  Every returned vector is M-normalized here and its true
 * residual measured with the distributed K and M, so the figures mean what the serial ones
 * mean.
 */
#include <math.h>
#include <string.h>

#include <cblas.h>

#include "modal_internal.h"
#include "modal_slepc.h"
#include "par.h"
#include "progress.h"

#ifndef BL_HAVE_MPI

int bl_modal_slepc_solve(bl_ctx *ctx, const bl_assembly *a, const bl_modal_opts *o,
                         bl_modes **out, bl_modal_stats *stats)
{
    (void)a, (void)o, (void)out, (void)stats;
    return bl_par_init(ctx);   /* BL_EUNSUP with the reason */
}

int bl_modal_slepc_check(bl_ctx *ctx, const bl_assembly *a, bl_modes *m, double next)
{
    (void)a, (void)m, (void)next;
    return bl_par_init(ctx);
}

#else

#include <slepceps.h>

/* A PETSc call inside a function with `int st` and a `done:` label. */
#define P(call)                                                        \
    do {                                                               \
        PetscErrorCode e_ = (call);                                    \
        if (e_) {                                                      \
            st = petsc_fail(ctx, #call, e_);                           \
            goto done;                                                 \
        }                                                              \
    } while (0)

static int petsc_fail(bl_ctx *ctx, const char *what, PetscErrorCode e)
{
    const char *text = NULL;
    PetscErrorMessage(e, &text, NULL);
    int len = (int)strcspn(what, "(");
    return bl_ctx_error(ctx, e == PETSC_ERR_MEM ? BL_ENOMEM : BL_ESTATE,
                        "modal (slepc): %.*s failed: %s (PETSc error %d)", len, what,
                        text ? text : "unknown", (int)e);
}

/* Status agreed by every rank (the worst): a rank that failed alone must not leave the
 * others waiting in the next collective.  The failing rank keeps its message; the others
 * name it. */
static int agree(bl_ctx *ctx, int st)
{
    int mine[2] = {st < 0 ? -st : 0, bl_par_rank()}, all[2];
    MPI_Allreduce(mine, all, 1, MPI_2INT, MPI_MAXLOC, MPI_COMM_WORLD);
    if (all[0] == 0) return BL_OK;
    if (st < 0) return st;
    return bl_ctx_error(ctx, -all[0], "modal (slepc): rank %d failed (its message is on its "
                        "stderr)", all[1]);
}

typedef struct dist {
    Mat K, M;
    PetscInt r0, r1, n;   /* owned rows [r0, r1) of n */
} dist;

/* Rows per rank as PETSc's default split, and the exact preallocation of the owned rows
 * from the assembly's upper pattern (entry (i, j), i <= j, is in rows i and j). */
static int dist_create(bl_ctx *ctx, const bl_assembly *a, dist *d)
{
    int st = BL_OK;
    PetscInt n = a->dof->neq, nl = PETSC_DECIDE, *dn = NULL, *on = NULL;
    d->n = n;
    P(PetscSplitOwnership(PETSC_COMM_WORLD, &nl, &n));
    MPI_Scan(&nl, &d->r1, 1, MPIU_INT, MPI_SUM, MPI_COMM_WORLD);
    d->r0 = d->r1 - nl;
    dn = bl_calloc(ctx, (size_t)nl + 1, sizeof(PetscInt));
    on = bl_calloc(ctx, (size_t)nl + 1, sizeof(PetscInt));
    st = agree(ctx, dn && on ? BL_OK : BL_ENOMEM);
    if (st) goto done;
    for (PetscInt j = 0; j < n; j++)
        for (int t = a->colp[j]; t < a->colp[j + 1]; t++) {
            PetscInt i = a->rowi[t];
            if (i >= d->r0 && i < d->r1) {
                if (j >= d->r0 && j < d->r1) dn[i - d->r0]++;
                else on[i - d->r0]++;
            }
            if (i != j && j >= d->r0 && j < d->r1) {
                if (i >= d->r0 && i < d->r1) dn[j - d->r0]++;
                else on[j - d->r0]++;
            }
        }
    P(MatCreateAIJ(PETSC_COMM_WORLD, nl, nl, n, n, 0, dn, 0, on, &d->K));
    P(MatCreateAIJ(PETSC_COMM_WORLD, nl, nl, n, n, 0, dn, 0, on, &d->M));
done:
    bl_free(ctx, dn);
    bl_free(ctx, on);
    return st;
}

static void dist_free(dist *d)
{
    if (d->K) MatDestroy(&d->K);
    if (d->M) MatDestroy(&d->M);
}

/* The free equations of an element (codes >= 0) and its matrices restricted to them. */
static PetscInt compact(const int *code, int nd, const double *E, PetscInt *idx, double *Ec)
{
    int loc[33];
    PetscInt nf = 0;
    for (int i = 0; i < nd; i++)
        if (code[i] >= 0) loc[nf] = i, idx[nf++] = code[i];
    for (PetscInt r = 0; r < nf; r++)
        for (PetscInt c = 0; c < nf; c++) Ec[r * nf + c] = E[loc[r] * nd + loc[c]];
    return nf;
}

static int lowest_free(const int *code, int nd)
{
    int lo = -1;
    for (int i = 0; i < nd; i++)
        if (code[i] >= 0 && (lo < 0 || code[i] < lo)) lo = code[i];
    return lo;
}

/* This rank's share of the elements and beam-solid couplings into K and M. */
static int dist_elements(bl_ctx *ctx, const bl_assembly *a, dist *d)
{
    const bl_model *m = a->model;
    double Ke[1089], Me[1089], Kc[1089], Mc[1089];
    int code[33], node6[33], nd, st = BL_OK;
    PetscInt idx[33];
    for (int e = 0; e < m->nel && !st; e++) {
        int lo = lowest_free(code, bl_assembly_element_dofs(a, e, code, node6));
        int b = a->dof->el_bub ? a->dof->el_bub[e] : -1;   /* global internal DOF */
        if (b >= 0 && (lo < 0 || b < lo)) lo = b;
        if (lo < d->r0 || lo >= d->r1) continue;   /* another rank's, or no free DOF */
        st = bl_assembly_element_full(a, e, code, node6, Ke, Me, NULL, &nd);
        if (!st && !bl_assembly_finite(Ke, nd * nd))
            st = bl_assembly_nonfinite_element(a, e, "stiffness");
        if (!st && !bl_assembly_finite(Me, nd * nd))
            st = bl_assembly_nonfinite_element(a, e, "mass");
        if (st) break;
        PetscInt nf = compact(code, nd, Ke, idx, Kc);
        compact(code, nd, Me, idx, Mc);
        if (MatSetValues(d->K, nf, idx, nf, idx, Kc, ADD_VALUES) ||
            MatSetValues(d->M, nf, idx, nf, idx, Mc, ADD_VALUES))
            st = bl_ctx_error(ctx, BL_ESTATE, "modal (slepc): element %d outside the "
                              "preallocated pattern", m->el[e].id);
        if (!st && (e & 1023) == 1023 && ctx->interrupt) st = BL_EINTR;
    }
    for (int k = 0; k < a->ncouple && !st; k++) {
        int cc[27], c6[27];
        st = bl_assembly_coupling_matrix(a, k, cc, c6, Ke);
        int lo = lowest_free(cc, 27);
        if (st || lo < d->r0 || lo >= d->r1) continue;
        PetscInt nf = compact(cc, 27, Ke, idx, Kc);
        if (MatSetValues(d->K, nf, idx, nf, idx, Kc, ADD_VALUES))
            st = bl_ctx_error(ctx, BL_ESTATE, "modal (slepc): coupling %d outside the pattern", k);
    }
    return st;
}

/* K and M of the assembly's model, distributed (collective). */
static int dist_assemble(bl_ctx *ctx, const bl_assembly *a, dist *d)
{
    memset(d, 0, sizeof *d);
    int st = dist_create(ctx, a, d);
    if (st) return st;
    st = agree(ctx, dist_elements(ctx, a, d));
    if (st) return st;
    P(MatAssemblyBegin(d->K, MAT_FINAL_ASSEMBLY));
    P(MatAssemblyBegin(d->M, MAT_FINAL_ASSEMBLY));
    P(MatAssemblyEnd(d->K, MAT_FINAL_ASSEMBLY));
    P(MatAssemblyEnd(d->M, MAT_FINAL_ASSEMBLY));
    P(MatSetOption(d->K, MAT_SYMMETRIC, PETSC_TRUE));
    P(MatSetOption(d->M, MAT_SYMMETRIC, PETSC_TRUE));
    P(MatSetOption(d->K, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
    P(MatSetOption(d->M, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
done:
    return st;
}

/* Eigenvalues of K phi = lambda M phi below s: negative pivots of MUMPS's LDL^T of K - s M
 * (nzero > 0: s is an eigenvalue to the factorization's precision -> BL_ESINGULAR). */
typedef struct inertia_arg {
    bl_ctx *ctx;
    const dist *d;
} inertia_arg;

static int dist_inertia(void *data, double s, int *count)
{
    const inertia_arg *q = data;
    bl_ctx *ctx = q->ctx;
    const dist *d = q->d;
    Mat A = NULL, F = NULL;
    int st = BL_OK;
    PetscInt nneg = 0, nzero = 0, npos = 0;
    MatFactorInfo info;
    P(MatDuplicate(d->K, MAT_COPY_VALUES, &A));
    P(MatAXPY(A, -s, d->M, SUBSET_NONZERO_PATTERN));
    P(MatGetFactor(A, MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, &F));
    P(MatMumpsSetIcntl(F, 13, 1));     /* inertia of the root front too */
    P(MatMumpsSetIcntl(F, 24, 1));     /* null pivots detected, not failed */
    P(MatFactorInfoInitialize(&info));
    P(MatCholeskyFactorSymbolic(F, A, NULL, &info));
    P(MatCholeskyFactorNumeric(F, A, &info));
    P(MatGetInertia(F, &nneg, &nzero, &npos));
    *count = (int)nneg;
    if (nzero > 0)
        st = bl_ctx_error(ctx, BL_ESINGULAR, "Sturm check: K - s M singular at s = %.10g", s);
done:
    if (F) MatDestroy(&F);
    if (A) MatDestroy(&A);
    return st;
}

/* The completeness check (sturm.c's shift, nudge and verdict) with the distributed inertia. */
static int dist_check(bl_ctx *ctx, const dist *d, bl_modes *m, double next, double *t)
{
    double t0 = bl_time_now();
    inertia_arg q = {ctx, d};
    int st = bl_modal_check_complete_with(ctx, m, next, dist_inertia, &q);
    if (t) *t = bl_time_now() - t0;
    return st;
}

int bl_modal_slepc_check(bl_ctx *ctx, const bl_assembly *a, bl_modes *m, double next)
{
    int st = bl_par_petsc(ctx);
    if (st) return st;
    dist d;
    st = dist_assemble(ctx, a, &d);
    if (!st) st = dist_check(ctx, &d, m, next, NULL);
    dist_free(&d);
    return st;
}

/* ---- the solve -------------------------------------------------------------------------- */

typedef struct mon {
    bl_ctx *ctx;
    bl_progress pg;
    int nev, interrupted;
} mon;

static PetscErrorCode monitor(EPS eps, PetscInt its, PetscInt nconv, PetscScalar *er,
                              PetscScalar *ei, PetscReal *errest, PetscInt nest, void *p)
{
    (void)eps, (void)its, (void)er, (void)ei, (void)errest, (void)nest;
    mon *w = p;
    bl_progress_update(&w->pg, nconv < w->nev ? nconv : w->nev);
    return 0;
}

/* SLEPc's stopping test, plus Ctrl-C on any rank (agreed, so all stop together). */
static PetscErrorCode stopping(EPS eps, PetscInt its, PetscInt max_it, PetscInt nconv,
                               PetscInt nev, EPSConvergedReason *reason, void *p)
{
    mon *w = p;
    int mine = w->ctx->interrupt != 0, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (any) {
        w->interrupted = 1;
        *reason = EPS_DIVERGED_ITS;
        return 0;
    }
    return EPSStoppingBasic(eps, its, max_it, nconv, nev, reason, NULL);
}

static int eps_setup(bl_ctx *ctx, const dist *d, const bl_modal_opts *o, double sigma,
                     EPS *epsp, mon *w)
{
    int st = BL_OK;
    EPS eps = NULL;
    ST stx;
    KSP ksp;
    PC pc;
    P(EPSCreate(PETSC_COMM_WORLD, &eps));
    *epsp = eps;
    P(EPSSetOperators(eps, d->K, d->M));
    P(EPSSetProblemType(eps, EPS_GHEP));
    P(EPSSetType(eps, EPSKRYLOVSCHUR));
    /* one more than asked: the gap above the last mode places the Sturm shift */
    P(EPSSetDimensions(eps, o->count + 1, o->ncv > o->count + 1 ? o->ncv : PETSC_DEFAULT,
                       PETSC_DEFAULT));
    P(EPSSetTarget(eps, sigma));
    P(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE));
    P(EPSSetTolerances(eps, fmax(o->tol, 1e-14), o->maxrestart > 0 ? o->maxrestart : 1000));
    P(EPSGetST(eps, &stx));
    P(STSetType(stx, STSINVERT));
    P(STGetKSP(stx, &ksp));
    P(KSPSetType(ksp, KSPPREONLY));
    P(KSPGetPC(ksp, &pc));
    P(PCSetType(pc, PCCHOLESKY));
    P(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    /* null pivots detected (INFOG(28)) rather than divided by; the factor matrix exists only
     * inside EPSSetUp, so through the options of the ST's prefix (unless the user set it) */
    PetscBool set = PETSC_FALSE;
    P(PetscOptionsHasName(NULL, NULL, "-st_mat_mumps_icntl_24", &set));
    if (!set) P(PetscOptionsSetValue(NULL, "-st_mat_mumps_icntl_24", "1"));
    P(EPSMonitorSet(eps, monitor, w, NULL));
    P(EPSSetStoppingTestFunction(eps, stopping, w, NULL));
    P(EPSSetFromOptions(eps));   /* PETSC_OPTIONS="-eps_..." for experts */
done:
    return st;
}

/* Entries of MUMPS's factor of K - sigma M (INFOG(29); negative: millions), its negative
 * pivots (INFOG(12)) and null pivots (INFOG(28)). */
static double factor_entries(EPS eps, int *nneg, int *nnull)
{
    ST stx;
    KSP ksp;
    PC pc;
    Mat F;
    PetscInt v = 0, a = 0, b = 0;
    *nneg = *nnull = 0;
    if (EPSGetST(eps, &stx) || STGetKSP(stx, &ksp) || KSPGetPC(ksp, &pc) ||
        PCFactorGetMatrix(pc, &F) || MatMumpsGetInfog(F, 29, &v) ||
        MatMumpsGetInfog(F, 12, &a) || MatMumpsGetInfog(F, 28, &b))
        return NAN;
    *nneg = (int)a, *nnull = (int)b;
    return v < 0 ? -1e6 * (double)v : (double)v;
}

/* Count the pairs to return: o->count, extended over a cluster of equal eigenvalues. */
static int take_count(int count, PetscInt nconv, const double *lam, double *next)
{
    int n = count;
    while (n < nconv && fabs(lam[n] - lam[n - 1]) <= 1e-10 * fmax(fabs(lam[n]), 1e-300)) n++;
    *next = n < nconv ? lam[n] : -INFINITY;
    return n;
}

/* M-normalize x, its true relative residual, and gather it into column j of m->phi. */
static int vec_finish(bl_ctx *ctx, const dist *d, Vec x, Vec y, Vec z, double lam, double sigma,
                      VecScatter sc, Vec xall, bl_modes *m, int j)
{
    int st = BL_OK;
    PetscScalar xm;
    PetscReal rn, dn;
    const PetscScalar *p;
    P(MatMult(d->M, x, y));
    P(VecDot(x, y, &xm));
    if (!(xm > 0)) return bl_ctx_error(ctx, BL_ESTATE, "modal (slepc): mode %d has x^T M x = "
                                       "%g", j + 1, (double)xm);
    P(VecScale(x, 1 / sqrt(xm)));
    P(VecScale(y, 1 / sqrt(xm)));
    P(MatMult(d->K, x, z));            /* z = K x */
    P(VecAXPY(z, -sigma, y));          /* (K - sigma M) x */
    P(VecNorm(z, NORM_2, &dn));
    P(VecAXPY(z, sigma - lam, y));     /* K x - lambda M x */
    P(VecNorm(z, NORM_2, &rn));
    m->resid[j] = dn > 0 ? rn / dn : rn;
    m->lambda[j] = lam;
    P(VecScatterBegin(sc, x, xall, INSERT_VALUES, SCATTER_FORWARD));
    P(VecScatterEnd(sc, x, xall, INSERT_VALUES, SCATTER_FORWARD));
    P(VecGetArrayRead(xall, &p));
    memcpy(m->phi + (size_t)j * m->ndof, p, sizeof(double) * (size_t)m->ndof);
    P(VecRestoreArrayRead(xall, &p));
done:
    return st;
}

/* max |Phi^T M Phi - I| of the returned columns, from the gathered shapes and the
 * distributed M (each rank its rows, then a sum). */
static int orth_error(bl_ctx *ctx, const dist *d, bl_modes *m)
{
    int st = BL_OK, n = m->nmodes;
    PetscInt nl = d->r1 - d->r0;
    double *MX = bl_malloc(ctx, sizeof(double) * ((size_t)nl * n + 1));
    double *G = bl_calloc(ctx, (size_t)n * n + 1, sizeof(double));
    double *Gs = bl_calloc(ctx, (size_t)n * n + 1, sizeof(double));
    Vec x = NULL, y = NULL;
    if (agree(ctx, MX && G && Gs ? BL_OK : BL_ENOMEM)) {
        st = BL_ENOMEM;
        goto done;
    }
    P(MatCreateVecs(d->M, &x, &y));
    for (int j = 0; j < n; j++) {
        PetscScalar *px;
        const PetscScalar *py;
        P(VecGetArray(x, &px));
        memcpy(px, m->phi + (size_t)j * m->ndof + d->r0, sizeof(double) * (size_t)nl);
        P(VecRestoreArray(x, &px));
        P(MatMult(d->M, x, y));
        P(VecGetArrayRead(y, &py));
        memcpy(MX + (size_t)j * nl, py, sizeof(double) * (size_t)nl);
        P(VecRestoreArrayRead(y, &py));
    }
    /* G = Phi_local^T (M Phi)_local, one dgemm, then the sum over ranks */
    if (nl > 0)
        cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, n, n, (int)nl, 1.0,
                    m->phi + d->r0, m->ndof, MX, (int)nl, 0.0, G, n);
    MPI_Allreduce(G, Gs, n * n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    double e = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) e = fmax(e, fabs(Gs[i + (size_t)j * n] - (i == j)));
    m->orth_err = e;
done:
    if (x) VecDestroy(&x);
    if (y) VecDestroy(&y);
    bl_free(ctx, MX);
    bl_free(ctx, G);
    bl_free(ctx, Gs);
    return st;
}

static int solve_checks(bl_ctx *ctx, const bl_modal_opts *o)
{
    if (o->count <= 0)
        return bl_ctx_error(ctx, BL_EUNSUP, "modal (slepc): give count = the number of modes; "
                            "range solves need backend = \"cholmod\"");
    if (o->nenrich > 0 || o->trunc_nf > 0)
        return bl_ctx_error(ctx, BL_EUNSUP, "modal (slepc): %s needs backend = \"cholmod\"",
                            o->nenrich > 0 ? "enrich (static corrections)" :
                            "the modal-truncation check (check = true)");
    return BL_OK;
}

static void summary_line(bl_ctx *ctx, FILE *out, const bl_modes *m, const bl_modal_stats *s)
{
    if (ctx->quiet || bl_par_rank() != 0) return;
    fprintf(out ? out : stderr, "modal (slepc, %d rank%s): %d modes in %.2f s: assembly and "
            "factor %.2f s, Krylov-Schur %.2f s (%d right-hand sides, %.2f per mode), "
            "residuals %.2f s, Sturm %.2f s (%d LDL^T)\n", s->threads,
            s->threads > 1 ? "s" : "", m->nmodes, s->t_total, s->t_factor, s->t_solve,
            s->nsolve_cols, m->nmodes > 0 ? (double)s->nsolve_cols / m->nmodes : 0.0,
            s->t_resid, s->t_sturm, s->nsturm);
}

int bl_modal_slepc_solve(bl_ctx *ctx, const bl_assembly *a, const bl_modal_opts *o,
                         bl_modes **out, bl_modal_stats *stats)
{
    *out = NULL;
    bl_modal_stats sx;
    memset(&sx, 0, sizeof sx);
    int st = solve_checks(ctx, o);
    if (!st) st = bl_par_petsc(ctx);
    if (st) return st;
    double t0 = bl_time_now(), sigma = o->shift_set ? o->shift : 0.0, *lam = NULL, next;
    dist d;
    EPS eps = NULL;
    Vec x = NULL, y = NULL, z = NULL, xall = NULL;
    VecScatter sc = NULL;
    bl_modes *m = NULL;
    mon w = {.ctx = ctx, .nev = o->count};
    PetscInt nconv = 0, its = 0;
    int nneg = 0, nnull = 0;
    KSP ksp;
    ST stx;
    st = dist_assemble(ctx, a, &d);
    if (!st) st = eps_setup(ctx, &d, o, sigma, &eps, &w);
    if (st) goto done;
    if (EPSSetUp(eps)) {   /* the factorization of K - sigma M */
        st = bl_ctx_error(ctx, BL_ESINGULAR, "modal (slepc): the factorization of K - sigma M "
                          "(sigma = %g) failed: an unconstrained model (rigid-body modes) needs "
                          "a negative shift", sigma);
        goto done;
    }
    sx.t_factor = bl_time_now() - t0;
    sx.nnz_L = factor_entries(eps, &nneg, &nnull);
    if (nneg > 0 || nnull > 0) {   /* K - sigma M must be positive definite (§2) */
        st = bl_ctx_error(ctx, BL_ESINGULAR, "modal (slepc): K - sigma M (sigma = %g) is not "
                          "positive definite (%d negative, %d null pivots): the model is "
                          "unconstrained or has a mechanism, or sigma is not below the lowest "
                          "eigenvalue; add boundary conditions or pass a negative shift (e.g. "
                          "shift = -1) to compute rigid-body modes", sigma, nneg, nnull);
        goto done;
    }
    bl_progress_begin(&w.pg, ctx, o->progress_out, "modal: SLEPc Krylov-Schur", o->count, "modes");
    double t1 = bl_time_now();
    PetscErrorCode pe = EPSSolve(eps);
    bl_progress_end(&w.pg);
    if (w.interrupted) {
        st = bl_ctx_error(ctx, BL_EINTR, "modal (slepc): interrupted");
        goto done;
    }
    if (pe) P(pe);
    sx.t_solve = bl_time_now() - t1;
    P(EPSGetConverged(eps, &nconv));
    if (nconv < o->count) {
        st = bl_ctx_error(ctx, BL_WNOCONV, "modal (slepc): only %d of %d modes converged "
                          "(raise maxrestart or ncv)", (int)nconv, o->count);
        goto done;
    }
    lam = bl_malloc(ctx, sizeof(double) * (size_t)nconv);
    if ((st = agree(ctx, lam ? BL_OK : BL_ENOMEM))) goto done;
    for (PetscInt i = 0; i < nconv; i++) P(EPSGetEigenvalue(eps, i, &lam[i], NULL));
    int nm = take_count(o->count, nconv, lam, &next);
    st = agree(ctx, bl_modes_new(ctx, (int)d.n, nm, 0, &m));
    if (st) goto done;
    m->shift = sigma;
    m->fingerprint = o->fingerprint;
    double t2 = bl_time_now();
    P(MatCreateVecs(d.K, &x, &y));
    P(VecDuplicate(x, &z));
    P(VecScatterCreateToAll(x, &sc, &xall));
    for (int j = 0; j < nm && !st; j++) {
        PetscScalar kr;
        P(EPSGetEigenpair(eps, j, &kr, NULL, x, NULL));
        st = agree(ctx, vec_finish(ctx, &d, x, y, z, kr, sigma, sc, xall, m, j));
    }
    if (!st) st = agree(ctx, orth_error(ctx, &d, m));
    sx.t_resid = bl_time_now() - t2;
    if (st) goto done;
    bl_modes_update_freq(m);
    P(EPSGetST(eps, &stx));
    P(STGetKSP(stx, &ksp));
    P(KSPGetTotalIterations(ksp, &its));
    sx.nsolve_cols = (int)its;
    P(EPSGetIterationNumber(eps, &its));
    sx.nrestart = (int)its;
    EPSDestroy(&eps);   /* its factorization is freed before the Sturm one is made */
    eps = NULL;
    if (o->sturm) {
        st = dist_check(ctx, &d, m, next, &sx.t_sturm);
        sx.nsturm = 1;
    }
    sx.threads = bl_par_size();
    sx.t_total = bl_time_now() - t0;
    if (!st) summary_line(ctx, o->progress_out, m, &sx);
done:
    if (stats) *stats = sx;
    if (sc) VecScatterDestroy(&sc);
    if (xall) VecDestroy(&xall);
    if (x) VecDestroy(&x);
    if (y) VecDestroy(&y);
    if (z) VecDestroy(&z);
    if (eps) EPSDestroy(&eps);
    dist_free(&d);
    bl_free(ctx, lam);
    if (st) bl_modes_free(&m);
    *out = m;
    return st;
}

#endif
