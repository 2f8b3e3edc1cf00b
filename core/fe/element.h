/*
 * element.h -- element matrices in global coordinates, one physical model per file:
 *   beam.c    3D two-node Timoshenko beam (12 DOF: u v w rx ry rz at node 1, then node 2)
 *   hex8.c    8-node hexahedron, full 2x2x2 Gauss (CalculiX C3D8) or incompatible modes
 *             (CalculiX C3D8I); strains/stresses at the Gauss points
 *   spring.c  linear spring-damper (COMBIN14-like) and point mass
 *   section.c beam section properties from rectangle / I-section / the seed's sleeper
 *
 * Matrices are dense, row-major, in GLOBAL coordinates, ordered node by node: for the
 * beam [u1 v1 w1 rx1 ry1 rz1 u2 ... rz2] (12x12), for the hex [u1 v1 w1 ... u8 v8 w8]
 * (24x24).  Callers own all arrays.  Functions return BL_OK or a negative status with a
 * message in ctx naming the problem (zero length, negative Jacobian with its value...).
 */
#ifndef BL_ELEMENT_H
#define BL_ELEMENT_H

#include "ctx.h"
#include "model.h"

/* Beam: x1, x2 node coordinates; the section's orient vector (a vector in the local x-y
 * plane) fixes local y.  When orient is zero the automatic choice is the ANSYS BEAM188
 * one: local y horizontal (y = Z x x / |.|), so a horizontal beam has local z = global z
 * and Iyy is its vertical-bending inertia; a vertical beam gets local y = global Y.
 * Shear coefficient ky/kz = 0 means no shear deformation (Euler-Bernoulli).
 * K, M may be NULL when not wanted.  Consistent mass with rotary inertia. */
int bl_beam_matrices(bl_ctx *ctx, const double x1[3], const double x2[3],
                     const bl_material *mat, const bl_section *sec, double K[144],
                     double M[144]);
/* Local frame of a beam (rows: local x, y, z unit vectors) as used above. */
int bl_beam_frame(bl_ctx *ctx, const double x1[3], const double x2[3], const double orient[3],
                  double R[9]);

/* Extra hex variant (beyond model.h's BL_HEX_FULL / BL_HEX_INCOMPATIBLE): incompatible
 * modes with the Taylor-Beresford-Wilson (1976) det J0/det J correction, which passes the
 * patch test on distorted meshes.  BL_HEX_INCOMPATIBLE is exactly CalculiX's C3D8I
 * (Wilson 1973 modes with J0^-1, passes the patch test only on parallelepipeds). */
enum { BL_HEX_INCOMPATIBLE_TBW = 2 };

/* Hex: X node coordinates [8][3] (C3D8 node order), isotropic material, variant
 * BL_HEX_FULL, BL_HEX_INCOMPATIBLE or BL_HEX_INCOMPATIBLE_TBW (the incompatible modes are
 * condensed out statically, so K is 24x24).  Consistent mass with 2x2x2 Gauss (8-node
 * shape functions for all variants).  K, M may be NULL.  Gauss point order g = i+2j+4k
 * (xi, eta, zeta = -+1/sqrt3), as CalculiX.  An inverted/degenerate hex gives BL_EINVAL
 * with a message naming the Jacobian determinant (the caller adds the element id). */
int bl_hex8_matrices(bl_ctx *ctx, const double X[24], const bl_material *mat, int variant,
                     double K[576], double M[576]);
/* Incompatible variants only: the UNcondensed 33x33 matrices (24 nodal DOF, then the 9
 * internal ones, mode-major: a_m = (ax, ay, az) of P_m = 1 - xi_m^2).  M gives the
 * internal modes CalculiX's bubble mass (shape8humass.f), so keeping the internal DOF
 * in a model reproduces ccx *FREQUENCY for C3D8I; bl_hex8_matrices instead condenses
 * them statically and leaves them massless. */
int bl_hex8_matrices_uncondensed(bl_ctx *ctx, const double X[24], const bl_material *mat,
                                 int variant, double K[1089], double M[1089]);
/* Volume of the hex (Gauss-integrated); negative/zero Jacobians reported as error. */
int bl_hex8_volume(bl_ctx *ctx, const double X[24], double *vol);
/* Strains and stresses at the 8 Gauss points from nodal displacements u[24]:
 * eps[8][6], sig[8][6] in Voigt order xx yy zz xy yz zx (engineering shear strains),
 * either may be NULL.  For the incompatible variant the internal modes are recovered
 * from u.  Also returns Gauss point coordinates xg[8][3] if not NULL. */
int bl_hex8_stress(bl_ctx *ctx, const double X[24], const bl_material *mat, int variant,
                   const double u[24], double eps[48], double sig[48], double xg[24]);
/* Extrapolate Gauss-point values g[8][ncomp] to the 8 nodes (inverse of the trilinear
 * interpolation at the Gauss points): out[8][ncomp]. */
void bl_hex8_extrapolate(const double *g, int ncomp, double *out);

/* Spring between two nodes (or node and ground when x2 == NULL): direction BL_DIR_X/Y/Z
 * or BL_DIR_AXIAL (along x2 - x1).  K and C are 6x6 for node-node (3 translations of each
 * node) or 3x3 for node-ground. */
int bl_spring_matrices(bl_ctx *ctx, const double x1[3], const double x2[3], int dir, double k,
                       double c, double *K, double *C);

/* Point mass: 3x3 translational mass matrix m I. */
void bl_point_mass_matrix(double m, double M[9]);

/* Section helpers (fill A, Iyy, Izz, J, ky, kz; leave orient and name).  Local y is the
 * width direction, local z the height direction.  Formulas and references in section.c. */
void bl_section_rectangle(double width_y, double height_z, bl_section *s);
/* Doubly symmetric thin-walled I-section (height = overall depth along z). */
void bl_section_isection(double height, double flange_width, double flange_thick,
                         double web_thick, bl_section *s);
/* General (mono-symmetric) I-section in ANSYS SECTYPE,I order: bottom flange width w1,
 * top flange width w2, overall depth w3, bottom/top flange thickness t1, t2, web t3
 * (the seed's rail: 0.1524, 0.07, 0.19, 0.0165, 0.045, 0.0175).  Properties about the
 * centroid. */
void bl_section_ibeam(double w1, double w2, double w3, double t1, double t2, double t3,
                      bl_section *s);
/* Symmetric trapezoid: bottom width b_bottom, top width b_top (along y), height h (along
 * z), e.g. the seed's sleeper SECTYPE,QUAD (0.27, 0.18, 0.22).  About the centroid. */
void bl_section_trapezoid(double b_bottom, double b_top, double h, bl_section *s);
/* Check a section's properties are usable by a beam: BL_OK or BL_EINVAL naming the field. */
int bl_section_check(bl_ctx *ctx, const bl_section *s);

/* The same matrices in the element-table form (element_kind.h, bl_element_matrices_fn):
 * material, section, variant, spring data taken from the model and the element. */
int bl_beam_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                    double *K, double *M, double *C);
int bl_hex8_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                    double *K, double *M, double *C);
int bl_hex8_element_stress(bl_ctx *ctx, const bl_model *m, const bl_element *e,
                           const double *X, const double *u, double *eps_gp, double *sig_gp,
                           double *eps_n, double *sig_n);
int bl_spring_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                      double *K, double *M, double *C);
int bl_mass_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                    double *K, double *M, double *C);

/* von Mises stress of a Voigt stress vector (xx yy zz xy yz zx). */
double bl_von_mises(const double s[6]);

#endif
