/*
 * mumps_ldl.c -- the symmetric-indefinite LDL^T of K - s M with MUMPS (SYM = 2: threshold
 * partial pivoting with 1x1/2x2 pivots, multifrontal, BLAS-3 fronts; Amestoy et al., SIAM
 * J. Matrix Anal. Appl. 23, 2001): its inertia (INFOG(12), the number of negative pivots,
 * = the number of eigenvalues below s by Sylvester's law, sturm.c) and, when the factors
 * are kept, block solves with it -- the operator of a Lanczos run at a shift inside the
 * spectrum, where CHOLMOD's LL^T does not exist (modal_band.c).
 */
#include "modal_internal.h"

#ifdef BL_HAVE_MUMPS
#include <dmumps_c.h>
#include <stdlib.h>
#include <string.h>
#ifdef BL_HAVE_MPI
#include <mpi.h>

#include "par.h"
#endif

struct bl_ldl {
    DMUMPS_STRUC_C id;
    bl_ctx *ctx;
    int n;
};

void bl_ldl_free(bl_ldl **pf)
{
    bl_ldl *f = *pf;
    if (!f) return;
    f->id.job = -2;   /* MUMPS frees its own data */
    dmumps_c(&f->id);
    bl_free(f->ctx, f);
    *pf = NULL;
}

int bl_ldl_factor(bl_ctx *ctx, const cholmod_sparse *A, double s, const int *perm, int keep,
                  bl_ldl **out, int *neg)
{
    *out = NULL;
    const int *Ap = A->p, *Ai = A->i;
    const double *Ax = A->x;
    int n = (int)A->nrow, nz = 0;
    for (int j = 0; j < n; j++)
        for (int p = Ap[j]; p < Ap[j + 1]; p++) nz += (A->stype > 0 ? Ai[p] <= j : Ai[p] >= j);
    bl_ldl *f = bl_calloc(ctx, 1, sizeof *f);
    int *irn = f ? bl_malloc(ctx, sizeof(int) * (size_t)(nz + 1)) : NULL;
    int *jcn = irn ? bl_malloc(ctx, sizeof(int) * (size_t)(nz + 1)) : NULL;
    double *a = jcn ? bl_malloc(ctx, sizeof(double) * (size_t)(nz + 1)) : NULL;
    int *pin = a && perm ? bl_malloc(ctx, sizeof(int) * (size_t)n) : NULL;
    if (!f || !irn || !jcn || !a || (perm && !pin)) {
        bl_free(ctx, f), bl_free(ctx, irn), bl_free(ctx, jcn), bl_free(ctx, a), bl_free(ctx, pin);
        return bl_ctx_error(ctx, BL_ENOMEM, "LDL^T of K - s M: out of memory (%d entries)", nz);
    }
    f->ctx = ctx;
    f->n = n;
    int k = 0;
    for (int j = 0; j < n; j++)
        for (int p = Ap[j]; p < Ap[j + 1]; p++)
            if (A->stype > 0 ? Ai[p] <= j : Ai[p] >= j) {
                irn[k] = Ai[p] + 1;   /* MUMPS is 1-based */
                jcn[k] = j + 1;
                a[k++] = Ax[p];
            }
    DMUMPS_STRUC_C *id = &f->id;
#ifdef BL_HAVE_MPI
    /* an MPI build links MUMPS's parallel library (the sequential one's MPI stubs would
     * clash with MPI): one process, MPI_COMM_SELF, MPI started if needed (par.h) */
    int pst = bl_par_init(ctx);
    if (pst) {
        bl_free(ctx, f), bl_free(ctx, irn), bl_free(ctx, jcn), bl_free(ctx, a), bl_free(ctx, pin);
        return pst;
    }
    id->comm_fortran = (MUMPS_INT)MPI_Comm_c2f(MPI_COMM_SELF);
#else
    id->comm_fortran = -987654;   /* USE_COMM_WORLD of the sequential MPI stub */
#endif
    id->par = 1;
    id->sym = 2;                  /* general symmetric: LDL^T with 1x1/2x2 pivoting */
    id->job = -1;
    dmumps_c(id);
    id->icntl[0] = id->icntl[1] = id->icntl[2] = -1;   /* no output */
    id->icntl[3] = 0;
    id->icntl[13] = 50;           /* ICNTL(14): 50 % workspace relaxation */
    id->icntl[30] = keep ? 0 : 1; /* ICNTL(31) = 1: factors discarded (only the inertia) */
    if (pin) {
        for (int i = 0; i < n; i++) pin[perm[i]] = i + 1;   /* PERM_IN(i): pivot position of i */
        id->icntl[6] = 1;         /* ICNTL(7) = 1: the given ordering */
        id->perm_in = pin;
    }
    id->n = n;
    id->nnz = nz;
    id->irn = irn;
    id->jcn = jcn;
    id->a = a;
    double t0 = bl_time_now();
    id->job = 1;                  /* analysis */
    dmumps_c(id);
    double t1 = bl_time_now();
    if (id->infog[0] >= 0) {
        id->job = 2;              /* factorization */
        dmumps_c(id);
    }
    if (getenv("BL_MODAL_TRACE"))
        fprintf(stderr, "MUMPS analysis %.2f s factorization %.2f s ordering %d nnz(L) %g%s\n",
                t1 - t0, bl_time_now() - t1, id->infog[6], (double)id->infog[28],
                keep ? " (kept)" : "");
    int info1 = id->infog[0], info2 = id->infog[1];
    *neg = id->infog[11];
    /* the solves need only the factors (no iterative refinement, ICNTL(10) = 0, and no
     * error analysis, ICNTL(11) = 0): the matrix copy goes now */
    id->irn = id->jcn = NULL;
    id->a = NULL;
    id->perm_in = NULL;
    bl_free(ctx, irn), bl_free(ctx, jcn), bl_free(ctx, a), bl_free(ctx, pin);
    if (info1 < 0 || !keep) {
        bl_ldl_free(&f);
        if (info1 < 0)
            return bl_ctx_error(ctx, info1 == -9 || info1 == -13 ? BL_ENOMEM : BL_ESINGULAR,
                                "LDL^T (MUMPS) of K - s M at s = %.10g failed (INFOG(1) = %d, "
                                "INFOG(2) = %d%s)", s, info1, info2,
                                info1 == -10 ? ": singular, s is an eigenvalue" : "");
        return BL_OK;
    }
    *out = f;
    return BL_OK;
}

double bl_ldl_nnz(const bl_ldl *f)
{
    double e = f ? (double)f->id.infog[28] : 0;   /* INFOG(29): entries in the factors */
    return e < 0 ? -e * 1e6 : e;                  /* (negative: millions of entries) */
}

int bl_ldl_solve(bl_ldl *f, double *Y, int k)
{
    DMUMPS_STRUC_C *id = &f->id;
    id->icntl[19] = 0;   /* ICNTL(20) = 0: dense right-hand sides, centralized */
    id->icntl[20] = 0;   /* ICNTL(21) = 0: the solution overwrites them */
    id->nrhs = k;
    id->lrhs = f->n;
    id->rhs = Y;
    id->job = 3;
    dmumps_c(id);
    id->rhs = NULL;
    if (id->infog[0] < 0)
        return bl_ctx_error(f->ctx, id->infog[0] == -9 || id->infog[0] == -13 ? BL_ENOMEM :
                            BL_EDIVERGE, "modal: MUMPS block solve of %d right-hand sides failed "
                            "(INFOG(1) = %d, INFOG(2) = %d)", k, id->infog[0], id->infog[1]);
    return BL_OK;
}

#else   /* built without MUMPS: no indefinite factorization */

int bl_ldl_factor(bl_ctx *ctx, const cholmod_sparse *A, double s, const int *perm, int keep,
                  bl_ldl **out, int *neg)
{
    (void)A, (void)perm, (void)keep, (void)neg;
    *out = NULL;
    return bl_ctx_error(ctx, BL_EUNSUP, "LDL^T of K - s M at s = %g: ballast was built without "
                        "MUMPS", s);
}

int bl_ldl_solve(bl_ldl *f, double *Y, int k)
{
    (void)f, (void)Y, (void)k;
    return BL_EUNSUP;
}

void bl_ldl_free(bl_ldl **pf) { *pf = NULL; }

double bl_ldl_nnz(const bl_ldl *f)
{
    (void)f;
    return 0;
}

#endif
