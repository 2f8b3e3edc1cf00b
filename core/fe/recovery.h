/*
 * recovery.h -- strains and stresses of the hexahedra from any displacement field (a
 * static solution, a mode shape, u = Phi q of a time step): at the 2x2x2 Gauss points,
 * extrapolated to each element's nodes (bl_hex8_extrapolate) and averaged over the
 * elements sharing a node; von Mises from the averaged tensor.  Voigt order
 * xx yy zz xy yz zx, engineering shear strains, SI units (Pa).
 */
#ifndef BL_RECOVERY_H
#define BL_RECOVERY_H

#include "model.h"

typedef struct bl_recovery {
    int nnodes, nhex;
    int *hex;          /* nhex: element index of each recovered hex */
    double *sig_gp;    /* nhex*8*6 Gauss-point stresses [Pa] */
    double *eps_gp;    /* nhex*8*6 Gauss-point strains [-] */
    double *sig_node;  /* nnodes*6 averaged nodal stresses (0 where count == 0) */
    double *eps_node;  /* nnodes*6 averaged nodal strains */
    double *vm_node;   /* nnodes von Mises of sig_node [Pa] */
    int *count;        /* nnodes: number of hexes averaged at the node */
} bl_recovery;

/* Recover from u6 (6 values per node, as bl_static_result.u) for the hexes of `part`
 * (-1: all parts; averaging stays within the selection, so pass a part to avoid smearing
 * across material interfaces).  *out owned by the caller (bl_recovery_free). */
int bl_recovery_stress(bl_ctx *ctx, const bl_model *m, const double *u6, int part,
                       bl_recovery **out);
void bl_recovery_free(bl_ctx *ctx, bl_recovery **r);

#endif
