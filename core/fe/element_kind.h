/*
 * element_kind.h -- the element descriptor table: one row per element type (BL_EL_* of
 * model.h) with what the model, the DOF numbering, the assembly and the writers need to
 * know about it.  A new element is one file (its matrices, declared in element.h) plus one
 * row in element_kind.c; see docs/architecture.md.
 */
#ifndef BL_ELEMENT_KIND_H
#define BL_ELEMENT_KIND_H

#include "model.h"

/* Element matrices in global coordinates, row-major, nd x nd with nd = nn * dof_per_node
 * (node by node), from the node coordinates X[3 * nn].  K, M, C may each be NULL; C is
 * written only by elements with own_damping (the assembly forms Rayleigh damping for the
 * others).  Returns BL_OK or a status with the message in ctx. */
typedef int (*bl_element_matrices_fn)(bl_ctx *ctx, const bl_model *m, const bl_element *e,
                                      const double *X, double *K, double *M, double *C);

/* Strains and stresses from the element's nodal displacements u[3 * nn]: at its ngauss
 * stress points (eps_gp, sig_gp: ngauss x 6, Voigt xx yy zz xy yz zx, engineering shear)
 * and extrapolated to its nodes (eps_n, sig_n: nn x 6).  Returns BL_OK or a status. */
typedef int (*bl_element_stress_fn)(bl_ctx *ctx, const bl_model *m, const bl_element *e,
                                    const double *X, const double *u, double *eps_gp,
                                    double *sig_gp, double *eps_n, double *sig_n);

/* Most stress points of any element type (recovery arrays are sized by it). */
#define BL_EL_MAX_GAUSS 8

typedef struct bl_element_kind {
    const char *name;          /* "beam", "hex8", "spring", "mass": Lua and messages */
    int nn_min, nn_max;        /* node count (a spring: 1 to ground or 2) */
    int dof_per_node;          /* 6 translations and rotations, 3 translations only */
    int needs_material;        /* refers to a material (E, nu, rho, Rayleigh alpha/beta) */
    int needs_section;         /* refers to a beam section */
    int own_damping;           /* has its own damping matrix (a dashpot), not Rayleigh */
    int vtk_cell;              /* VTK cell type with nn_max nodes (1 node: VTK_VERTEX) */
    int gmsh_type;             /* Gmsh .msh element type read as this element, 0 none */
    bl_element_matrices_fn matrices;
    int ngauss;                /* stress points (0: no stresses, e.g. beams and springs) */
    bl_element_stress_fn stress;     /* NULL when ngauss = 0 */
    int nfaces;                /* boundary faces of a solid (quadrilaterals), 0 otherwise */
    const int (*faces)[4];     /* local node numbers, counter-clockwise seen from outside */
} bl_element_kind;

/* The table, indexed by BL_EL_*. */
extern const bl_element_kind bl_element_kinds[BL_EL_NTYPES];
/* Names in BL_EL_* order, NULL-terminated (for name lookups in the bindings). */
extern const char *const bl_element_names[BL_EL_NTYPES + 1];
/* Row of a type, or NULL when the type is unknown. */
const bl_element_kind *bl_element_kind_of(int type);
/* VTK cell type of an element (depends on its node count for springs). */
int bl_element_vtk_cell(const bl_element *e);

#endif
