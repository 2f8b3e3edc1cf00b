/*
 * par.c -- the MPI process group (par.h): launch detection, lazy MPI and PETSc/SLEPc
 * initialization, rank/size, barrier, all-gather of byte strings, abort.
 *
 * The state here (initialized or not) is process-wide because MPI is: MPI_Init may be
 * called once per process.  Everything else in core stays on contexts.
 */
#include <stdlib.h>
#include <string.h>

#include "par.h"

#ifdef BL_HAVE_MPI
#include <mpi.h>
#include <slepcsys.h>

static int g_mpi_ours;     /* 1: we called MPI_Init (and must finalize) */
static int g_petsc;        /* 1: SlepcInitialize done by us */
#endif

int bl_par_available(void)
{
#ifdef BL_HAVE_MPI
    return 1;
#else
    return 0;
#endif
}

static int env_int(const char *name)
{
    const char *v = getenv(name);
    return v && *v ? atoi(v) : -1;
}

int bl_par_launched(void)
{
    /* Open MPI, MPICH/Hydra (PMI), PMIx (Open MPI 4+, Slurm), Slurm's srun */
    if (env_int("OMPI_COMM_WORLD_SIZE") > 0 || env_int("PMI_SIZE") > 0 ||
        getenv("PMIX_RANK") != NULL)
        return 1;
    return env_int("SLURM_NTASKS") > 1 && getenv("SLURM_PROCID") != NULL &&
           getenv("SLURM_STEP_ID") != NULL;
}

int bl_par_init(bl_ctx *ctx)
{
#ifdef BL_HAVE_MPI
    int done = 0;
    MPI_Initialized(&done);
    if (done) return BL_OK;
    /* A process that was not started by mpirun becomes a singleton; without this Open MPI
     * forks a runtime daemon for it (0.5 s instead of 0.25 s, and a process left behind
     * when we are killed). */
    if (!bl_par_launched()) {
        setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
        /* a singleton talks only to itself: the ob1 point-to-point layer with the self
         * transport.  Without these Open MPI probes its network layers (ucx, cm) at start:
         * 0.25 s per process against 0.04 s (measured), paid by every serial Sturm check. */
        setenv("OMPI_MCA_pml", "ob1", 0);
        setenv("OMPI_MCA_btl", "self", 0);
    }
    int provided = 0;
    /* SERIALIZED: the Sturm check may run MUMPS (MPI calls on MPI_COMM_SELF) in a helper
     * thread beside the iteration, while the main thread makes no MPI call (modal.c) */
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
        return ctx ? bl_ctx_error(ctx, BL_ESTATE, "MPI: MPI_Init failed") : BL_ESTATE;
    g_mpi_ours = 1;
    atexit(bl_par_finalize);   /* also on os.exit and on the study's child exits */
    return BL_OK;
#else
    return ctx ? bl_ctx_error(ctx, BL_EUNSUP, "MPI: ballast was built without MPI "
                              "(PETSc/SLEPc not found at configure time; tools/setup.sh "
                              "installs petsc-dev slepc-dev)") : BL_EUNSUP;
#endif
}

int bl_par_threads_ok(void)
{
#ifdef BL_HAVE_MPI
    int done = 0;
    MPI_Initialized(&done);
    if (!done) return 0;
    int level = 0;   /* what MPI_Init_thread gave, ours or a host program's */
    MPI_Query_thread(&level);
    return level >= MPI_THREAD_SERIALIZED;
#else
    return 1;
#endif
}

int bl_par_petsc(bl_ctx *ctx)
{
#ifdef BL_HAVE_MPI
    int st = bl_par_init(ctx);
    if (st) return st;
    PetscBool done = PETSC_FALSE;
    SlepcInitialized(&done);
    if (done) return BL_OK;
    /* no PETSc signal handler (ours reports Ctrl-C); no report of unused options at exit */
    PetscOptionsSetValue(NULL, "-no_signal_handler", NULL);
    PetscOptionsSetValue(NULL, "-options_left", "0");
    if (SlepcInitialize(NULL, NULL, NULL, NULL) != 0)
        return bl_ctx_error(ctx, BL_ESTATE, "SLEPc: SlepcInitialize failed");
    /* errors come back as codes with their text in our messages, not printed by PETSc */
    PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
    g_petsc = 1;
    return BL_OK;
#else
    return bl_par_init(ctx);
#endif
}

void bl_par_finalize(void)
{
#ifdef BL_HAVE_MPI
    if (g_petsc) SlepcFinalize();
    g_petsc = 0;
    int done = 0, fin = 0;
    MPI_Initialized(&done);
    MPI_Finalized(&fin);
    if (g_mpi_ours && done && !fin) MPI_Finalize();
    g_mpi_ours = 0;
#endif
}

#ifdef BL_HAVE_MPI
static int mpi_up(void)
{
    int done = 0, fin = 0;
    MPI_Initialized(&done);
    if (done) MPI_Finalized(&fin);
    return done && !fin;
}
#endif

int bl_par_rank(void)
{
#ifdef BL_HAVE_MPI
    int r = 0;
    if (mpi_up()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
#else
    return 0;
#endif
}

int bl_par_size(void)
{
#ifdef BL_HAVE_MPI
    int s = 1;
    if (mpi_up()) MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
#else
    return 1;
#endif
}

int bl_par_barrier(bl_ctx *ctx)
{
    (void)ctx;
#ifdef BL_HAVE_MPI
    if (mpi_up() && MPI_Barrier(MPI_COMM_WORLD) != MPI_SUCCESS)
        return bl_ctx_error(ctx, BL_ESTATE, "MPI: barrier failed");
#endif
    return BL_OK;
}

void bl_par_strings_free(bl_ctx *ctx, char **s, size_t *lens, int n)
{
    for (int i = 0; s && i < n; i++) bl_free(ctx, s[i]);
    bl_free(ctx, s);
    bl_free(ctx, lens);
}

int bl_par_allgather(bl_ctx *ctx, const char *s, size_t n, char ***out, size_t **lens)
{
    int size = bl_par_size();
    char **v = bl_calloc(ctx, (size_t)size, sizeof(char *));
    size_t *l = bl_calloc(ctx, (size_t)size, sizeof(size_t));
    long long *ln = bl_calloc(ctx, (size_t)size, sizeof(long long));
    int st = (v && l && ln) ? BL_OK : BL_ENOMEM;
#ifdef BL_HAVE_MPI
    long long mine = (long long)n;
    if (!st && size > 1 &&
        MPI_Allgather(&mine, 1, MPI_LONG_LONG, ln, 1, MPI_LONG_LONG, MPI_COMM_WORLD) != MPI_SUCCESS)
        st = bl_ctx_error(ctx, BL_ESTATE, "MPI: all-gather of lengths failed");
#endif
    if (!st && size == 1) ln[0] = (long long)n;
    for (int r = 0; !st && r < size; r++) {
        l[r] = (size_t)ln[r];
        if (!(v[r] = bl_malloc(ctx, l[r] + 1))) st = BL_ENOMEM;
        else v[r][l[r]] = 0;
    }
    if (!st && size == 1) memcpy(v[0], s, n);
#ifdef BL_HAVE_MPI
    /* one broadcast per rank: strings may exceed the int counts of MPI_Allgatherv in sum */
    for (int r = 0; !st && size > 1 && r < size; r++) {
        if (r == bl_par_rank()) memcpy(v[r], s, n);
        for (size_t off = 0; !st && off < l[r];) {
            size_t c = l[r] - off > (1u << 30) ? (1u << 30) : l[r] - off;
            if (MPI_Bcast(v[r] + off, (int)c, MPI_CHAR, r, MPI_COMM_WORLD) != MPI_SUCCESS)
                st = bl_ctx_error(ctx, BL_ESTATE, "MPI: broadcast from rank %d failed", r);
            off += c;
        }
    }
#endif
    bl_free(ctx, ln);
    if (st) {
        bl_par_strings_free(ctx, v, l, size);
        return st;
    }
    *out = v;
    *lens = l;
    return BL_OK;
}

void bl_par_abort(int code)
{
#ifdef BL_HAVE_MPI
    if (mpi_up() && bl_par_size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    (void)code;
}
