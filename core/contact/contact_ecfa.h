/*
 * contact_ecfa.h -- 3D wheel/rail contact on a deforming rail: the rail surface (profile
 * swept along a rail space curve interpolated from beam nodes with displacements and
 * rotations), the wheel as a surface of revolution on a 6-DOF pose, the ECFA contact
 * search (seed sec. 2.4; Shabana, Zaazaa & Sugiyama 2008, ch. 5), Hertz normal force with
 * damping, creepages including the rail's elastic velocity, creep forces, and the
 * generalized forces on the wheel and on the rail nodal DOF.
 *
 * Global frame: x along the (undeformed) rail, y lateral, z up.  A rail is straight in its
 * reference state, at lateral position Y0 and top height Z0; side is the sign of global y
 * towards the rail's field side: +1 (profile y to +Y) for a rail at y > 0, -1 (profile
 * mirrored) for a rail at y < 0.  In ballast's frame (y to the left of the running
 * direction, docs/api/track.md "Rail sides") the right rail is side -1, the left rail +1.
 *
 * Rail kinematics (linear in the nodal DOF q, small rotations): rail nodes i at x_i with
 * DOF q_i = (ux, uy, uz, rx, ry, rz) (the FE beam node order of model.h).  Between nodes,
 * uy(x), uz(x) are cubic Hermite in (uy, rz) and (uz, -ry) (beam convention
 * rz = duy/dx, ry = -duz/dx), ux and the twist rx are linear.  A material point of the rail
 * surface at (x, s) (s: profile parameter) is
 *     r(x, s) = (x, Y0 + side*y_p(s), Z0 + z_p(s)) + u(x) + theta(x) x d(s),
 * with d(s) = (0, side*y_p(s), z_p(s)) and theta(x) = (rx(x), -duz/dx, duy/dx), so r is
 * linear in q: r = r_ref + sum_k N_k(x, s) q_k.  The generalized force of a contact force
 * F (on the rail) and moment M at (x, s) is Q_k = F . N_k + M . Theta_k (virtual work).
 */
#ifndef BL_CONTACT_ECFA_H
#define BL_CONTACT_ECFA_H

#include "contact.h"
#include "contact_profile.h"

/* ---------------------------------------------------------------- railcurve.c */

typedef struct bl_rail {
    bl_ctx *ctx;
    const bl_profile *profile;   /* borrowed; must outlive the rail */
    int side;                    /* sign of y towards the field side: -1 right rail (y < 0),
                                    +1 left rail (ballast's rail sides) */
    double Y0, Z0;               /* lateral position and top height of the profile origin */
    int n;                       /* number of rail (geometric) nodes */
    double *x;                   /* node positions along x [m], increasing (owned) */
    double *q, *qd;              /* 6n nodal DOF and their velocities (owned, zero) */
    int orient;                  /* +1/-1: sense of the profile parameter (outward normal) */
    int ng;                      /* upper-envelope lookup for cold starts: ng samples */
    double gy0, gdy;             /*   from profile y = gy0, step gdy */
    double *gs, *gz;             /*   parameter and height of the upper envelope (owned) */
} bl_rail;

/* Create a rail with n >= 2 nodes at increasing x[] (copied); DOF start at zero.
 * Errors: n < 2, non-increasing x, side not +-1. */
int bl_rail_new(bl_ctx *ctx, const bl_profile *profile, int side, double Y0, double Z0,
                int n, const double *x, bl_rail **out);
void bl_rail_free(bl_rail **r);
/* Set all nodal DOF (6n values, model.h order) and optionally their velocities (may be
 * NULL = zero). */
void bl_rail_set_state(bl_rail *r, const double *q, const double *qd);

/* Shape-function data at a rail abscissa x: the element index e (nodes e, e+1), the
 * weights of the element's 12 DOF for ux, uy, uz, the twist rx and the cross-section
 * rotations ry = -duz/dx, rz = duy/dx, and of the derivatives along x. */
typedef struct bl_rail_shape {
    int e;                  /* element (first node) */
    double L, xi;           /* element length, local coordinate in [0, 1] */
    double w[6][12];        /* value of (ux, uy, uz, rx, ry, rz) per element DOF */
    double dw[6][12];       /* d/dx of the same */
    double d2w[3][12];      /* d2/dx2 of (ux, uy, uz) */
} bl_rail_shape;

/* Shape functions at x; BL_EINVAL when x is outside [x_0, x_{n-1}]. */
int bl_rail_shape_at(const bl_rail *r, double x, bl_rail_shape *sh);

/* Surface point, tangents r_x, r_s, second derivatives r_xx, r_xs, r_ss at (x, s) for the
 * current DOF; any output may be NULL.  Returns BL_EINVAL outside the rail. */
int bl_rail_surface(const bl_rail *r, double x, double s, double p[3], double rx[3],
                    double rs[3], double rxx[3], double rxs[3], double rss[3]);
/* Velocity of the rail material point (x, s) and the rail's rotation rate there. */
int bl_rail_velocity(const bl_rail *r, double x, double s, double v[3], double w[3]);
/* Generalized forces of force F (on the rail) and moment M applied at (x, s): adds
 * Q_k for the 12 DOF of the element to Q (6n values).  *elem receives the element. */
int bl_rail_generalized(const bl_rail *r, double x, double s, const double F[3],
                        const double M[3], double *Q, int *elem);

/* Modal form: the rail DOF are q = Phi eta with Phi the rows of the modal matrix at the
 * rail nodes (6n rows, m columns, row-major with row stride ld >= m).
 * bl_rail_set_modal sets q = Phi eta and qd = Phi etad (etad may be NULL);
 * bl_rail_generalized_modal adds Phi^T Q_k of a contact load to Qm (m values). */
void bl_rail_set_modal(bl_rail *r, const double *Phi, int ld, int m, const double *eta,
                       const double *etad);
int bl_rail_generalized_modal(const bl_rail *r, double x, double s, const double F[3],
                              const double M[3], const double *Phi, int ld, int m,
                              double *Qm);

/* Geometric nodes need not be the FE nodes: bl_rail_resample sets dst's DOF (and
 * velocities) by evaluating src's interpolated field (u and the consistent rotations) at
 * dst's node positions, q_dst = T q_src (exact for fields cubic between src nodes);
 * bl_rail_forces_back adds T^T Q_dst to Q_src (6 n_src values), so the virtual work is
 * preserved.  Errors when a dst node lies outside src. */
int bl_rail_resample(const bl_rail *src, bl_rail *dst);
int bl_rail_forces_back(const bl_rail *src, const bl_rail *dst, const double *Qdst,
                        double *Qsrc);

/* ---------------------------------------------------------------- ecfa.c */

/* Wheel: surface of revolution of `profile` (lower envelope towards the rail), rolling
 * radius r0 at profile y = 0; the profile origin lies at lateral offset `offset` from the
 * wheel centre along the axle (right wheel: +side).  Pose: centre R, rotation matrix A
 * (body -> global, columns = body axes; body y = axle), velocity Rd, angular velocity w
 * (global). */
typedef struct bl_wheel {
    const bl_profile *profile;
    int side;                  /* as the rail's: -1 right wheel (y < 0), +1 left wheel */
    double r0, offset;
    double R[3], A[9], Rd[3], w[3];
    int orient;                /* set by bl_wheel_init: sense of the profile parameter */
    double s_tread, s_flange;  /* start parameters of the two contact slots */
} bl_wheel;

/* Initialise a wheel at rest at R = (0, 0, r0) with A = I (pose and velocities are then
 * set by the caller); records the tread (y = 0) and flange (steepest gauge-side slope)
 * parameters (informational; cold starts sample the whole profile).  Errors when the
 * profile has no point at y = 0. */
int bl_wheel_init(bl_ctx *ctx, bl_wheel *w, const bl_profile *profile, int side, double r0);

/* Rotation matrix from roll (about x), yaw (about z) and pitch (about the axle y):
 * A = Rz(yaw) Rx(roll) Ry(pitch), row-major. */
void bl_rotation_rpy(double roll, double yaw, double pitch, double A[9]);

typedef struct bl_contact_params {
    double E, nu;              /* Young's modulus [Pa], Poisson ratio of both bodies */
    double damping;            /* C in N = K_H d^1.5 + C d_dot d  [N s/m^2] */
    double mu;                 /* friction coefficient */
    int creep_method;          /* BL_CREEP_* */
    int nx, ny;                /* FASTSIM grid */
    double max_sep;            /* separation beyond which a contact is dropped [m] (1e-3) */
    double tol;                /* Newton tolerance on the parameters [m] (1e-10) */
    int max_iter;              /* Newton iterations (20) */
} bl_contact_params;

void bl_contact_params_default(bl_contact_params *p);

#define BL_MAX_CONTACTS 2

/* Smallest relative curvature [1/m] passed to the Hertz solution (a 1 km radius): below
 * it the contact is conformal and Hertz does not apply; the point is flagged `conformal`. */
#define BL_HERTZ_MIN_CURV 1e-3

/* One contact point. */
typedef struct bl_contact_point {
    int active;                /* 1 in contact (delta > 0) */
    int iterations;            /* Newton iterations used */
    double x, s_r, th, s_w;    /* surface parameters: rail (x, s), wheel (angle, s) */
    double p_r[3], p_w[3];     /* contact points on rail and wheel [m] */
    double n[3], t1[3], t2[3]; /* rail normal (out of the rail), rolling and lateral
                                  directions of the contact frame */
    double delta, delta_dot;   /* penetration (> 0 in contact) [m] and its rate [m/s] */
    double angle;              /* contact angle: lateral inclination of n [rad] */
    double A, B;               /* relative curvatures [1/m] */
    int conformal;             /* 1: A or B was below BL_HERTZ_MIN_CURV (a conformal contact,
                                  outside Hertz's assumptions); the ellipse uses the bound */
    bl_hertz hertz;            /* ellipse, K_H */
    double N;                  /* normal force [N] */
    double xi, eta, phi;       /* creepages (phi in 1/m) */
    double Fx, Fy, Mz;         /* creep forces (t1, t2) and spin moment on the wheel */
    double F[3], M[3];         /* total force and moment (about p_w) on the wheel [N, N m] */
} bl_contact_point;

/* Persistent state for warm starts: one slot per potential contact (tread, flange). */
typedef struct bl_contact_state {
    int init[BL_MAX_CONTACTS];
    double p[BL_MAX_CONTACTS][4];
    int wait[BL_MAX_CONTACTS];   /* calls to skip before the next cold search of a slot
                                    that found nothing within max_sep (16: a candidate
                                    closing 1 mm cannot be missed at realistic steps) */
} bl_contact_state;

/* Result of one evaluation. */
typedef struct bl_contact_result {
    int ncontact;                        /* number of active contacts */
    int status;                          /* 0 ok, 1 no contact (separation), 2 lost/derailed */
    bl_contact_point c[BL_MAX_CONTACTS];
    double Fw[6];                        /* generalized force on the wheel: force, moment
                                            about the wheel centre (global) */
} bl_contact_result;

/* Solve the four ECFA tangency equations for one contact from the start p[4]
 * (x, s_r, theta, s_w); fills the geometric part of cp.  Returns 0 when converged, 1
 * (BL_WNOCONV) when not, BL_EINVAL when the iterate leaves a surface. */
int bl_ecfa_solve(const bl_rail *rail, const bl_wheel *wh, const bl_contact_params *cp_par,
                  double p[4], bl_contact_point *cp);

/* Full contact evaluation for one wheel on one rail: search (warm-started from st, else
 * cold-started from a sampled minimum-gap search in the axle plane: the closest point and
 * the best separate local minimum, e.g. tread and flange), normal and creep forces, wheel
 * generalized force.
 * When Qrail is non-NULL the rail generalized forces are added to it (6n values).
 * Contact loss is reported in res->status, not as an error; errors only for bad input. */
int bl_contact_eval(bl_ctx *ctx, const bl_rail *rail, const bl_wheel *wh,
                    const bl_contact_params *par, bl_contact_state *st,
                    bl_contact_result *res, double *Qrail);

#endif
