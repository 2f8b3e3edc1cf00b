/*
 * mbs_internal.h -- what the files of core/mbs/ share and users do not call: body
 * kinematics at a stage state (kinematics.c), the joints' and force elements' evaluation
 * (joints.c, forces.c) and the FFR body's mass matrix and forces (ffr.c).
 */
#ifndef BL_MBS_INTERNAL_H
#define BL_MBS_INTERNAL_H

#include "mbs.h"

/* kinematics.c: frame origin R and rotation A of body bi at state y and a pointer v to its
 * velocity coordinates (NULL for the ground); its modal coordinates at y. */
void bl_mbs_kin_frame(const bl_mbs *s, int bi, const double *y, double R[3], double A[9],
                      const double **v);
const double *bl_mbs_kin_modal(const bl_mbs *s, const bl_body *b, const double *y);
/* Marker point m at y: position r, velocity rd, velocity Jacobian J (3 x body nv, row-major)
 * and the quadratic-velocity acceleration av; any output but r may be NULL. */
void bl_mbs_kin_point(const bl_mbs *s, const bl_marker *m, const double *y, double r[3],
                      double rd[3], double *J, double av[3]);
/* The same for the body-fixed vector abar of body `body` (global a, its rate, Jacobian). */
void bl_mbs_kin_vector(const bl_mbs *s, int body, const double abar[3], const double *y,
                       double a[3], double ad[3], double *J, double av[3]);
/* kinematics.c: add the generalized force of the global force sign*F at marker m, or of
 * the global torque T on body `body`, to s->Q (virtual work, Q = L^T F). */
void bl_mbs_kin_apply_force(bl_mbs *s, const bl_marker *m, const double *y,
                            const double F[3], double sign);
void bl_mbs_kin_apply_torque(bl_mbs *s, int body, const double *y, const double T[3]);

/* joints.c: constraint rows of a joint type; evaluate Phi, C_q, gamma of every joint at
 * (t, y); a row's joint name and equation; the rank check of C_q at initialization. */
int bl_joints_nrows(int type);
int bl_joints_eval(bl_mbs *s, double t, const double *y, int want_jac);
const char *bl_joints_row_name(const bl_mbs *s, int row, int *eq);
int bl_joints_check_rank(bl_mbs *s);

/* forces.c: add every force element's generalized force at (t, y) to s->Q; the potential
 * energy of the springs and bushings at y. */
int bl_forces_eval(bl_mbs *s, double t, const double *y);
double bl_forces_potential(bl_mbs *s, const double *y);

/* ffr.c: the configuration-dependent mass matrix of a moving FFR body (into M, leading
 * dimension ld), its quadratic-velocity, elastic and gravity forces Q, and a node point. */
int bl_ffr_mass(const bl_ffr *f, const double *qf, double A[9], double *M, int ld);
void bl_ffr_forces(const bl_ffr *f, const double A[9], const double *qf, const double *qfd,
                   const double w[3], const double g[3], int geo_on, double *Q);
void bl_ffr_point(const bl_ffr *f, int node, const double *qf, const double pt[3],
                  double sbar[3], double *phi_row3);

#endif
