/*
 * model.h -- the FE model data: nodes, elements, materials, sections, parts, named sets,
 * constraints and loads.  SI units throughout (m, kg, s, N, Pa).
 *
 * This is the seam between the builders (mesher.c, io_*.c, the Lua binding) and the
 * solvers (dof.c, assembly.c, static.c, modal.c, recovery.c, renderer).  Arrays are owned
 * by the model and grow with bl_model_add_*; indices are 0-based everywhere in C (Lua
 * bindings convert).  User-visible ids (from .inp files, or 1-based creation order) are
 * kept in node_id / el[i].id for messages and export.
 *
 * Element kinds (one file each for their matrices):
 *   BL_EL_BEAM2  2-node 3D Timoshenko beam, 12 DOF           (beam.c)
 *   BL_EL_HEX8   8-node hexahedron, full 2x2x2 or incompatible modes (hex8.c)
 *   BL_EL_SPRING linear spring-damper node-node or node-ground (spring.c)
 *   BL_EL_MASS   point mass at a node                           (spring.c)
 * Node DOF: a node touched by a beam carries 6 (ux uy uz rx ry rz), otherwise 3.
 */
#ifndef BL_MODEL_H
#define BL_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "ctx.h"

enum { BL_EL_BEAM2 = 0, BL_EL_HEX8 = 1, BL_EL_SPRING = 2, BL_EL_MASS = 3, BL_EL_NTYPES = 4 };
/* Most nodes of any element type (the descriptor table, element_kind.h, has each count). */
#define BL_EL_MAX_NODES 8
enum { BL_HEX_FULL = 0, BL_HEX_INCOMPATIBLE = 1 };      /* C3D8 / C3D8I */
enum { BL_DIR_X = 0, BL_DIR_Y = 1, BL_DIR_Z = 2, BL_DIR_AXIAL = 3 };  /* spring direction */
enum { BL_DOF_UX = 0, BL_DOF_UY, BL_DOF_UZ, BL_DOF_RX, BL_DOF_RY, BL_DOF_RZ };

/* Rotations of a beam node shared with hexes (the solid gives them no stiffness):
 *   CURL  (default) tie them to the local rotation of the solid, 1/2 curl u at the centre of
 *         each adjacent hex, by a penalty kappa = E V of that hex (assembly.c; derived, exact
 *         for rigid motions, docs/theory/assembly.md); rotations the user constrained are
 *         not coupled;
 *   FIX   constrain them to zero (what the seed's APDL does for sleeper nodes on solids);
 *   NONE  leave them to the beams (a beam touching a solid at one node is then a hinge). */
enum { BL_BEAMSOLID_CURL = 0, BL_BEAMSOLID_FIX = 1, BL_BEAMSOLID_NONE = 2 };

/* The 9 incompatible-mode DOF of BL_HEX_INCOMPATIBLE(_TBW) hexes (model.incompatible_dofs):
 *   CONDENSED (the default, for builders and for .inp and .msh import alike) condensed
 *             statically in each element, massless;
 *   GLOBAL    kept as 9 global DOF per such element (numbered after all node DOF, dof.c)
 *             with CalculiX's bubble mass (shape8humass.f), so modal results equal ccx
 *             *FREQUENCY for C3D8I (on request; the readers keep the model's setting).
 *             Static displacements are the same either way (static condensation is exact,
 *             no load on the bubbles). */
enum { BL_INCOMPAT_CONDENSED = 0, BL_INCOMPAT_GLOBAL = 1 };

#define BL_NAME_MAX 64

typedef struct bl_material {
    char name[BL_NAME_MAX];
    double E, nu, rho;     /* Young's modulus [Pa], Poisson ratio [-], density [kg/m^3] */
    double alpha, beta;    /* Rayleigh damping C = alpha M + beta K (seed ALPD, BETD) */
} bl_material;

typedef struct bl_section {
    char name[BL_NAME_MAX];
    double A;              /* area [m^2] */
    double Iyy, Izz;       /* second moments about local y and z [m^4] */
    double J;              /* torsion constant [m^4] */
    double ky, kz;         /* shear coefficients for shear along local y and z [-]; 0 = no
                              shear deformation (Euler-Bernoulli) */
    double orient[3];      /* vector in the local x-y plane (defines local y); 0,0,0 = auto */
} bl_section;

typedef struct bl_element {
    int type;              /* BL_EL_* */
    int id;                /* user id (1-based creation order or file id) */
    int part;              /* index into parts */
    int mat;               /* material index, -1 if none (springs, masses) */
    int sec;               /* section index for beams, -1 otherwise */
    int nn;                /* number of nodes: beam 2, hex 8, spring 1 (to ground) or 2, mass 1 */
    int n[BL_EL_MAX_NODES];/* node indices (hex: CalculiX/Abaqus C3D8 order) */
    int variant;           /* hex: BL_HEX_FULL / BL_HEX_INCOMPATIBLE */
    int dir;               /* spring: BL_DIR_* */
    double k, c;           /* spring stiffness [N/m], damping [N s/m] */
    double m;              /* point mass [kg] */
} bl_element;

typedef struct bl_part {
    char name[BL_NAME_MAX];
    int hex_variant;       /* default hex formulation for the part's hexes */
} bl_part;

typedef struct bl_set {
    char name[BL_NAME_MAX];
    int is_element;        /* 0 node set, 1 element set */
    int n, cap;
    int *items;            /* sorted, unique indices */
} bl_set;

typedef struct bl_model {
    bl_ctx *ctx;           /* not owned; used for errors and allocation */
    /* nodes */
    int nnodes, cap_nodes;
    double *x;             /* 3*nnodes coordinates [m] */
    int *node_id;          /* user ids */
    unsigned char *fixed;  /* per node: bit d set = DOF d constrained (value in fixval) */
    double *fixval;        /* 6*nnodes prescribed values (0 by default) [m, rad] */
    double *load;          /* 6*nnodes nodal forces/moments [N, N m] */
    double gravity[3];     /* body acceleration [m/s^2] applied to all mass */
    /* elements */
    int nel, cap_el;
    bl_element *el;
    /* catalogues */
    int nmat, cap_mat;
    bl_material *mat;
    int nsec, cap_sec;
    bl_section *sec;
    int npart, cap_part;
    bl_part *part;
    int nset, cap_set;
    bl_set *set;
    double merge_tol;      /* coincident-node tolerance [m] for the mesher (default 1e-8) */
    int beam_solid;        /* BL_BEAMSOLID_* (default CURL) */
    double beam_solid_scale;  /* CURL penalty kappa = scale * E V of the hex (default 1) */
    int incompatible_dofs; /* BL_INCOMPAT_* (default CONDENSED, also after import) */
    uint64_t revision;     /* bumped on every change; cached derived data compares it */
    /* private caches (model.c / mesher.c only; rebuilt lazily, freed by bl_model_free) */
    int *id_index;         /* node indices sorted by node_id (for bl_model_node_by_id) */
    int id_index_n;        /* nnodes when id_index was built; -1 = stale */
    struct bl_nodehash *hash;  /* spatial hash of node coordinates (mesher.c) */
    /* how to free `hash`: set by its owner (mesher.c), so the model needs no mesher code */
    void (*hash_free)(bl_ctx *ctx, struct bl_nodehash **h);
} bl_model;

/* Create an empty model; ctx is borrowed (must outlive the model). NULL on ENOMEM. */
bl_model *bl_model_new(bl_ctx *ctx);
void bl_model_free(bl_model **m);

/* Add a node; returns its index or a negative status. id <= 0 means "next id". */
int bl_model_add_node(bl_model *m, const double x[3], int id);
/* Add a material / section / part; returns its index or a negative status.  Validates
 * (E > 0, -1 < nu < 0.5, rho >= 0; A > 0, I > 0 ...) and records a message naming the
 * bad field otherwise.  Names must be unique within their catalogue. */
int bl_model_add_material(bl_model *m, const bl_material *mat);
int bl_model_add_section(bl_model *m, const bl_section *sec);
int bl_model_add_part(bl_model *m, const char *name, int hex_variant);
/* Add an element (copied); validates node indices, material/section presence and
 * geometry (zero-length beam, inverted hex with its Jacobian).  Returns index or status.
 * e->id <= 0 means "next id". */
int bl_model_add_element(bl_model *m, const bl_element *e);
/* Find by name; -1 if absent. */
int bl_model_find_material(const bl_model *m, const char *name);
int bl_model_find_section(const bl_model *m, const char *name);
int bl_model_find_part(const bl_model *m, const char *name);
int bl_model_find_set(const bl_model *m, const char *name, int is_element);
/* Create or replace a named set with the given indices (sorted/uniqued internally). */
int bl_model_set_put(bl_model *m, const char *name, int is_element, const int *items, int n);
/* Find a node by user id; -1 if absent (O(log n) after the first call builds an index). */
int bl_model_node_by_id(const bl_model *m, int id);

/* Constraints and loads on one node.  mask: bit d = DOF d. */
int bl_model_fix(bl_model *m, int node, unsigned mask, const double *values6);
int bl_model_add_load(bl_model *m, int node, const double f6[6]);

/* Number of DOF a node carries (3 or 6), from the elements touching it.  Fills ndof
 * (nnodes entries, caller-allocated); nodes touched by no element get 0. */
void bl_model_node_dofs(const bl_model *m, unsigned char *ndof);

/* Totals, for __tostring and tests. */
double bl_model_part_mass(const bl_model *m, int part);  /* -1: whole model */
int bl_model_count_type(const bl_model *m, int type);
/* Mass of element i [kg]: rho*V (hex, Gauss volume), rho*A*L (beam), m (point mass),
 * 0 (spring). */
double bl_model_element_mass(const bl_model *m, int i);
/* Names: "beam" "hex8" "spring" "mass"; DOF "ux" "uy" "uz" "rx" "ry" "rz". */
const char *bl_model_type_name(int type);
const char *bl_model_dof_name(int d);
/* Axis-aligned bounding box of the nodes (zeros for an empty model). */
void bl_model_bbox(const bl_model *m, double lo[3], double hi[3]);

#endif
