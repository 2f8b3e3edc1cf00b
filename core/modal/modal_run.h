/*
 * modal_run.h -- the whole modal workflow of a model in one call (what `Model:modal{}`
 * does): assemble K and M, select the static-correction equations from nodes and DOFs,
 * build the modal-truncation load patterns, solve (modal.h), apply the modal damping and
 * keep the equation -> (node, DOF) map.  The binding only translates its arguments into
 * bl_modal_run_opts and the result into Lua.
 */
#ifndef BL_MODAL_RUN_H
#define BL_MODAL_RUN_H

#include "modal.h"
#include "modal_truncation.h"
#include "model.h"

/* Modal damping requested with the solve (modes.h, docs/theory/modal.md §5). */
enum {
    BL_MODAL_DAMP_NONE = 0,
    BL_MODAL_DAMP_UNIFORM,     /* zeta for every column */
    BL_MODAL_DAMP_PERMODE,     /* z[0..n-1], the last repeated */
    BL_MODAL_DAMP_RAYLEIGH,    /* alpha M + beta K, projected (diagonal) */
    BL_MODAL_DAMP_MATERIALS,   /* the materials' assembled C, diagonal of Phi^T C Phi */
    BL_MODAL_DAMP_FULL         /* the materials' assembled C, full Phi^T C Phi */
};

/* Which solver (modal.h serial CHOLMOD block Lanczos, or modal_slepc.h on MPI ranks). */
enum { BL_MODAL_BACKEND_CHOLMOD = 0, BL_MODAL_BACKEND_SLEPC = 1 };

typedef struct bl_modal_run_opts {
    int backend;               /* BL_MODAL_BACKEND_*: the slepc one is collective over the
                                  MPI ranks, assembles K and M distributed (not here) and
                                  refuses enrich and the truncation check */
    bl_modal_opts solve;       /* count/range/shift/block/tol/sturm (enrich, trunc_*,
                                  fingerprint are filled by bl_modal_run) */
    const int *enrich_nodes;   /* static corrections at these nodes (0-based), or NULL */
    int enrich_nn;
    unsigned enrich_dofs;      /* bit d = DOF d (ux..rz) of those nodes */
    int check;                 /* modal-truncation check (model's loads, "rail" node set) */
    int damping;               /* BL_MODAL_DAMP_* */
    double zeta, alpha, beta;
    const double *z;           /* per-mode ratios (n values), borrowed */
    int nz;
} bl_modal_run_opts;

/* Truncation figures of a run: per load pattern k (the model's loads first when it has
 * any, then unit uz loads at up to BL_MODAL_TRUNCATION_RAIL nodes of the set "rail")
 * out[3k] = captured share, out[3k+1] static, out[3k+2] modal compliance (NAN for a shifted
 * solve); worst = the pattern with the smallest share (-1 none), wrail the worst rail
 * pattern, mean the rail patterns' mean; warning: the message when the share is below
 * BL_MODAL_TRUNCATION_WARN (empty otherwise).  Arrays owned; bl_modal_run_result_free. */
#define BL_MODAL_TRUNCATION_RAIL 64
typedef struct bl_modal_truncation_report {
    int nf, has_loads;
    int *node;                 /* per pattern: rail node (0-based), -1 for the loads */
    double *out;
    int worst, wrail, nrail;
    double mean;
    char warning[768];
} bl_modal_truncation_report;

typedef struct bl_modal_run_result {
    bl_modes *modes;           /* owned by the caller after the call (bl_modes_free) */
    int nnodes, neq;           /* the DOF numbering the modes' rows refer to */
    int *eq_node;              /* [neq] node of each equation (-1: internal DOF), owned */
    unsigned char *eq_dof;     /* [neq] its DOF 0..5, owned */
    bl_modal_truncation_report trunc;
    bl_modal_stats stats;      /* timings and counts of the solve (modes.stats) */
} bl_modal_run_result;

/* Run the workflow for model m.  On success r->modes and the arrays are set (free the
 * arrays with bl_modal_run_result_free; r->modes is then still the caller's unless freed
 * there too, see below).  Errors (message in ctx): assembly failures, "enrich selects no
 * free DOF", the solver's and the damping's errors; nothing is left allocated. */
int bl_modal_run(bl_ctx *ctx, const bl_model *m, const bl_modal_run_opts *o,
                 bl_modal_run_result *r);
/* Free the result's arrays; with free_modes also r->modes. */
void bl_modal_run_result_free(bl_ctx *ctx, bl_modal_run_result *r, int free_modes);

#endif
