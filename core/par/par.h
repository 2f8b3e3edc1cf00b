/*
 * par.h -- the MPI process group ballast runs in (docs/mpi.md): whether it was started by
 * mpirun/srun, rank and size, the few collectives the Lua layer needs (barrier, gather of
 * byte strings), and the PETSc/SLEPc session of the distributed modal backend
 * (modal_slepc.c).
 *
 * MPI is process-wide state by nature; this file is the one place that owns it.  It is
 * started at program start when the process was launched by an MPI starter (bl_par_init
 * from main), else lazily on the first use that needs it (a SLEPc solve, or MUMPS's
 * parallel library used for the Sturm inertia in an MPI build, which needs MPI even on one
 * process).  Without MPI (a build without PETSc/SLEPc: BL_HAVE_MPI undefined) every call
 * works on a group of one: rank 0, size 1, gathers return the caller's own string.
 */
#ifndef BL_PAR_H
#define BL_PAR_H

#include <stddef.h>

#include "ctx.h"

/* 1 if this build has MPI + PETSc/SLEPc. */
int bl_par_available(void);
/* 1 if the environment says an MPI starter launched us (OMPI_COMM_WORLD_SIZE, PMI_SIZE,
 * PMIX_RANK, SLURM_PROCID with SLURM_NTASKS > 1...). */
int bl_par_launched(void);
/* Initialize MPI (MPI_Init_thread, MPI_THREAD_SERIALIZED) if not done yet.  On a process not
 * launched by mpirun the singleton starts without a runtime daemon.  Returns BL_OK, or
 * BL_EUNSUP (build without MPI) / BL_ESTATE (MPI_Init failed) with the reason in ctx (ctx
 * may be NULL: no message). */
int bl_par_init(bl_ctx *ctx);
/* 1 if a helper thread may make MPI calls while the main thread makes none: MPI is
 * initialized with at least MPI_THREAD_SERIALIZED (or the build has no MPI).  0 before
 * bl_par_init. */
int bl_par_threads_ok(void);
/* PETSc + SLEPc initialized on MPI_COMM_WORLD (after bl_par_init), once per process. */
int bl_par_petsc(bl_ctx *ctx);
/* Finalize PETSc/SLEPc and MPI if they were started (at program exit; idempotent). */
void bl_par_finalize(void);
/* Rank and size in MPI_COMM_WORLD (0 and 1 before init or without MPI). */
int bl_par_rank(void);
int bl_par_size(void);
/* Barrier over every rank (no-op on one). */
int bl_par_barrier(bl_ctx *ctx);
/* Every rank gives a byte string (s, n); every rank receives all of them in rank order:
 * *out (size ranks pointers, each malloc'ed through ctx with its length in *lens, both
 * arrays owned by the caller: bl_par_strings_free).  Collective. */
int bl_par_allgather(bl_ctx *ctx, const char *s, size_t n, char ***out, size_t **lens);
void bl_par_strings_free(bl_ctx *ctx, char **s, size_t *lens, int n);
/* Abort every rank with code (after an error on one rank that the others cannot see,
 * e.g. a script error while the others wait in a collective). */
void bl_par_abort(int code);

#endif
