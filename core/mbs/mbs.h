/*
 * mbs.h -- multibody dynamics: ground, rigid bodies, floating-frame-of-reference (FFR)
 * flexible bodies, joints and driving constraints, force elements, the augmented equations
 * of motion and the time integrators.  Theory and references: docs/theory/mbs.md.
 *
 * Coordinates.  Every body contributes position coordinates q and velocity coordinates v:
 *   rigid body        q = (R[3], p[4])        v = (Rdot[3], wbar[3])
 *   FFR, moving frame q = (R[3], p[4], qf[n]) v = (Rdot[3], wbar[3], qfdot[n])
 *   FFR, fixed frame  q = qf[n]               v = qfdot[n]   (the track: frame never moves)
 * R is the frame origin in the global frame, p the Euler parameters (unit quaternion,
 * scalar first) of the frame orientation A(p), wbar the angular velocity in the body frame,
 * qf the modal (elastic) coordinates.  The system state is y = (q, v); the ODE is
 * ydot = (qdot(q, v), vdot) with vdot and the Lagrange multipliers from the augmented
 * equations  [M C^T; C 0] [vdot; lambda] = [Q; gamma]  (seed eq. of §2.5, Shabana 2013
 * ch. 5), solved by a range-space (Schur complement) factorization with LAPACKE.
 *
 * Constraint drift: after every accepted step the positions and then the velocities are
 * projected back on the constraint manifold in the mass metric (coordinate projection,
 * Eich 1993; Hairer & Wanner VII.2), and the Euler parameters are renormalized.
 *
 * Indices are 0-based; body 0 is the ground.  SI units.  Ownership: the system owns its
 * bodies, joints and forces; data passed in (FFR arrays, names) is copied.  Every call that
 * can fail returns a status from ctx.h and records a message naming the body/joint/force.
 */
#ifndef BL_MBS_H
#define BL_MBS_H

#include <stdio.h>

#include "ctx.h"
#include "ode.h"
#include "vec3.h" /* bl_dot3, bl_cross3 */

/* ---------------------------------------------------------------------------------------
 * Small 3D helpers (rigid.c).  Matrices are row-major double[9].
 * ------------------------------------------------------------------------------------- */

/* Rotation matrix A(p) of a unit quaternion p = (p0, p1, p2, p3) (Nikravesh 1988 eq. 6.19):
 * A = (2 p0^2 - 1) I + 2 (e e^T + p0 e~). */
void bl_quat_to_mat(const double p[4], double A[9]);
/* Unit quaternion of a proper rotation matrix (Shepperd's method). */
void bl_quat_from_mat(const double A[9], double p[4]);
/* Quaternion of a rotation by angle [rad] about unit-normalized axis. */
void bl_quat_from_axis_angle(const double axis[3], double angle, double p[4]);
/* Hamilton product r = a * b. */
void bl_quat_mul(const double a[4], const double b[4], double r[4]);
/* Normalize in place; returns the norm before normalization. */
double bl_quat_normalize(double p[4]);
/* Time derivative pdot = 1/2 p * (0, wbar) for a body-frame angular velocity wbar. */
void bl_quat_rate(const double p[4], const double wbar[3], double pdot[4]);
/* p <- p * exp(dtheta/2) for a small body-frame rotation vector dtheta (then normalized). */
void bl_quat_rotate_body(double p[4], const double dtheta[3]);
/* y = A x and y = A^T x for row-major 3x3 A. */
void bl_mat3_vec(const double A[9], const double x[3], double y[3]);
void bl_mat3t_vec(const double A[9], const double x[3], double y[3]);
/* Check an inertia tensor (row-major 3x3 about the centre of mass) for symmetry, positive
 * definiteness and the triangle inequalities of its principal moments.  Returns 0 or
 * BL_ESINGULAR / BL_EINVAL with a message naming `who`. */
int bl_rigid_check_inertia(bl_ctx *ctx, const char *who, double mass, const double J[9]);

/* ---------------------------------------------------------------------------------------
 * FFR body data (ffr.c)
 * ------------------------------------------------------------------------------------- */

/* Input of an FFR body, all arrays borrowed (copied by bl_ffr_new).
 * Modes are mass-normalized: Phi^T M Phi = I for the FE mass M.  Mass points describe the
 * mass distribution for the inertia shape integrals (Shabana 2013 §5.4): nodes with lumped
 * masses, or quadrature points of the elements with their weights, or nodes with a scalar
 * consistent mass matrix (M_FE = Ms (x) I3).  They are needed only for a moving frame.
 * Attachment nodes are the points where markers (joints, forces) may sit. */
typedef struct bl_ffr_data {
    int nmodes;              /* n >= 1 */
    const double *omega;     /* [n] natural circular frequencies [rad/s], >= 0 */
    const double *zeta;      /* [n] modal damping ratios, or NULL (0) */
    int npoints;             /* mass points (0 allowed for a fixed frame) */
    const double *px;        /* [3*npoints] undeformed positions in the body frame [m] */
    const double *pmass;     /* [npoints] lumped masses [kg], or NULL if pmassmat given */
    const double *pmassmat;  /* [npoints*npoints] symmetric scalar mass matrix, or NULL */
    const double *pphi;      /* [3*npoints*n] translational shapes, row (3*i+d), col k:
                                pphi[(3*i+d)*n + k] */
    int nnodes;              /* attachment nodes */
    const double *nx;        /* [3*nnodes] positions in the body frame [m] */
    const double *nphi;      /* [3*nnodes*n] shapes at the nodes, same layout as pphi */
    /* Geometric (centrifugal) stiffening, Wallrapp 1994 / Schwertassek & Wallrapp 1999:
     * geo[c] is the n x n modal geometric stiffness (row-major) of the stress field of the
     * unit centrifugal load case c, c = xx, yy, zz, xy, yz, zx; the stiffness added is
     * K_g = sum_a w_a^2 G_aa + 2 sum_{a<b} w_a w_b G_ab.  NULL entries are zero. */
    const double *geo[6];
} bl_ffr_data;

/* Precomputed FFR invariants (owned by the body). */
typedef struct bl_ffr {
    int n, nn;
    double *omega2, *cdamp;  /* [n] omega^2 and 2 zeta omega */
    double *nx, *nphi;       /* attachment nodes (copied) */
    int has_mass;            /* mass points given */
    double m;                /* total mass */
    double s0[3];            /* sum m x */
    double *S1;              /* [3*n]  sum m phi_a,k  (row a, col k) */
    double J0[9];            /* sum m x_a x_b */
    double *P1;              /* [9*n]  sum m x_a phi_b,k : P1[(3a+b)*n + k] */
    double *P2;              /* [9*n*n] sum m phi_a,k phi_b,l : P2[((3a+b)*n + k)*n + l] */
    double *geo;             /* [6*n*n] or NULL */
    int has_geo;
    double *work;            /* scratch: T [9n] (sum m u_a phi_b,k), Ith [9], st [3], [n] */
    double size;             /* extent of the points and nodes [m] (>= 1e-3) */
    double *amp;             /* [n] max |phi_k| over points and nodes */
} bl_ffr;

/* Release the arrays of a bl_ffr_data filled by an adapter that allocates them with
 * bl_malloc (core/sim/ bl_sim_ffr_data: omega, zeta, nx, nphi). */
void bl_ffr_data_release(bl_ctx *ctx, bl_ffr_data *d);

/* Build the invariants from `d`.  Errors: n < 1, negative omega/zeta, non-finite data,
 * a mass matrix that is not symmetric, negative masses.  *out owned by the caller. */
int bl_ffr_new(bl_ctx *ctx, const bl_ffr_data *d, bl_ffr **out);
void bl_ffr_free(bl_ctx *ctx, bl_ffr **f);

/* ---------------------------------------------------------------------------------------
 * System
 * ------------------------------------------------------------------------------------- */

enum { BL_BODY_GROUND = 0, BL_BODY_RIGID = 1, BL_BODY_FFR = 2 };

typedef struct bl_body {
    char name[64];
    int type;                /* BL_BODY_* */
    int fixed_frame;         /* FFR: reference frame fixed at (R0, p0) */
    int iq, iv;              /* offsets into q and v */
    int nq, nv;
    int nmodes;              /* FFR */
    double mass, J[9], Jinv[9];   /* rigid */
    bl_ffr *ffr;             /* FFR invariants */
    double R0[3], p0[4];     /* frame pose of a fixed-frame body (or initial pose) */
    int geo_on;              /* geometric stiffening active (FFR) */
    double *init;            /* initial (q, v) of this body [nq + nv] */
    /* per-evaluation cache */
    double A[9];             /* rotation matrix */
    double *Mb;              /* moving FFR: (6+n)^2 mass matrix, Cholesky factor */
    double *Qb;              /* generalized forces [nv] */
} bl_body;

/* A marker: a point and axes on a body.  On an FFR body with node >= 0 the point moves
 * with the elastic displacement of that attachment node (axes follow the reference frame).
 * axes: row-major 3x3 whose COLUMNS are the marker's x, y, z axes in the body frame. */
typedef struct bl_marker {
    int body;
    double p[3];
    double axes[9];
    int node;                /* FFR attachment node or -1 */
} bl_marker;

/* Prescribed motion s(t) of a driving constraint: value, first and second derivative.
 * Returns 0 or a status (message set through ctx). */
typedef int (*bl_mbs_drive_fn)(double t, double out[3], void *user);

enum {
    BL_JOINT_FIXED = 0, BL_JOINT_SPHERICAL, BL_JOINT_REVOLUTE, BL_JOINT_PRISMATIC,
    BL_JOINT_CYLINDRICAL,
    BL_DRIVE_ANGLE,          /* angle of mj.x from mi.x about mi.z (use with a revolute) */
    BL_DRIVE_DISTANCE,       /* (r_j - r_i) . mi.z = s(t) (use with prismatic/cylindrical) */
    BL_JOINT_NTYPES
};

typedef struct bl_joint {
    char name[64];
    int type;
    bl_marker mi, mj;
    int row, nrow;           /* first constraint row and count */
    bl_mbs_drive_fn fn;      /* driver: s(t) (NULL: s0 + s1 t + s2 t^2/2) */
    void *user;
    double s[3];
} bl_joint;

enum { BL_FORCE_SPRING = 0, BL_FORCE_BUSHING, BL_FORCE_POINT, BL_FORCE_TORQUE,
       BL_FORCE_MODAL, BL_FORCE_USER };

struct bl_mbs;
/* A user force element (e.g. wheel/rail contact): evaluated inside every right-hand side at
 * the stage state (t, y).  It reads positions/velocities with bl_mbs_marker_eval and
 * bl_mbs_body_eval on that y, and adds forces with bl_mbs_add_point_load, bl_mbs_add_torque_load
 * and bl_mbs_add_modal_load.  Returns 0 or a status (message set in the context). */
typedef int (*bl_mbs_user_fn)(struct bl_mbs *s, double t, const double *y, void *user);

/* Time function for point forces/torques: writes the global vector f[3] at time t. */
typedef int (*bl_mbs_force_fn)(double t, double f[3], void *user);

typedef struct bl_force {
    char name[64];
    int type;
    bl_marker mi, mj;        /* spring/bushing: i and j; point/torque: mi */
    double vel_i[3];         /* ground marker mi moves at this constant velocity [m/s] */
    double k, c, L0;         /* spring: axial stiffness, damping, free length */
    double K[6], C[6];       /* bushing: diag translational (x,y,z) and rotational stiffness
                                and damping in marker i axes */
    double f[3];             /* point force / torque (global) when fn == NULL */
    int mode;                /* BL_FORCE_MODAL: modal coordinate index */
    bl_mbs_force_fn fn;
    bl_mbs_user_fn ufn;      /* BL_FORCE_USER */
    void *user;
} bl_force;

/* The ODE integrators (bl_ode_*) are declared in ode.h. */


/* The system. */
typedef struct bl_mbs {
    bl_ctx *ctx;
    int nb, cap_b;
    bl_body *bodies;         /* bodies[0] is ground */
    int nj, cap_j;
    bl_joint *joints;
    int nf, cap_f;
    bl_force *forces;
    double g[3];             /* gravity [m/s^2] */
    int nq, nv, nc;          /* sizes after bl_mbs_init */
    int ready;
    double t;
    double *y;               /* [nq+nv] state */
    double *ydot;            /* [nq+nv] last derivative */
    double *lambda;          /* [nc] multipliers of the last evaluation */
    double *Cq;              /* [nc*nv] constraint Jacobian (row-major) */
    double *phi, *gam, *phit;/* [nc] residual, acceleration rhs, partial time derivative */
    double *W, *MiCt;        /* [nc*nc], [nv*nc] */
    double *tmp, *tmp2;      /* [nv] scratch (x2) */
    double *Q;               /* [nv] generalized forces */
    double *jscr;            /* [24 * max body nv] Jacobian blocks scratch */
    const double *cache_y;   /* state whose body rotations are in bodies[].A (or NULL) */
    double proj_tol;         /* position projection tolerance (default 1e-10) */
    int project;             /* coordinate projection after each step (default 1) */
    double max_violation;    /* max |Phi| seen after projection */
    double max_violation_raw;/* max |Phi| before projection */
    double max_vel_violation;
    bl_ode *ode;
    bl_ode_opts oopts;
    int exact_modal;         /* advance fixed-frame modal coordinates exactly (fixed ABM) */
} bl_mbs;

/* Create an empty system (ground only).  *out owned by the caller. */
int bl_mbs_new(bl_ctx *ctx, bl_mbs **out);
void bl_mbs_free(bl_mbs **s);

/* Add a rigid body: mass [kg] > 0, inertia J about the centre of mass in body axes
 * (row-major 3x3, SPD), the body frame origin is the centre of mass.  Initial position
 * R [m], orientation p (unit quaternion, NULL = identity), velocity Rdot [m/s] and body-frame
 * angular velocity w [rad/s] (NULL = 0).  Returns the body index (> 0) or a status < 0. */
int bl_mbs_add_rigid(bl_mbs *s, const char *name, double mass, const double J[9],
                     const double R[3], const double p[4], const double Rdot[3],
                     const double w[3]);
/* Add an FFR body from d (copied).  fixed_frame: the frame stays at (R, p) and only the
 * modal coordinates move (then mass points are not needed).  q0, qd0: initial modal
 * coordinates and rates (NULL = 0).  Returns the body index or a status < 0. */
int bl_mbs_add_ffr(bl_mbs *s, const char *name, const bl_ffr_data *d, int fixed_frame,
                   const double R[3], const double p[4], const double *q0, const double *qd0);
/* Enable/disable geometric stiffening of an FFR body (needs geo data). */
int bl_mbs_ffr_stiffening(bl_mbs *s, int body, int on);

/* Fill a marker on `body` at body-frame point p (NULL = origin) with axes (NULL = body
 * axes) and FFR node (-1 = none). */
void bl_marker_set(bl_marker *m, int body, const double p[3], const double axes[9], int node);
/* Axes whose z is the given body-frame direction (x, y completed orthonormally). */
void bl_marker_axes_from_z(const double z[3], double axes[9]);

/* Add a joint between markers mi and mj (joints.c).  Drivers: fn(t) or, if fn is NULL, the
 * polynomial s(t) = s[0] + s[1] t + s[2] t^2 / 2.  Returns the joint index or status < 0. */
int bl_mbs_add_joint(bl_mbs *s, const char *name, int type, const bl_marker *mi,
                     const bl_marker *mj, bl_mbs_drive_fn fn, void *user, const double sp[3]);

/* Force elements (forces.c).  Return the force index or a status < 0. */
/* Spring-damper along the line between two markers: tension k (L - L0) + c dL/dt.
 * L0 < 0: use the initial distance.  vel_i: ground marker mi moves at this velocity (NULL). */
int bl_mbs_add_spring(bl_mbs *s, const char *name, const bl_marker *mi, const bl_marker *mj,
                      double k, double c, double L0, const double vel_i[3]);
/* Linear 6-DOF bushing: force/torque on j = -(K d + C d') in marker-i axes, d the relative
 * translation of mj from mi and the small relative rotation; vel_i as above. */
int bl_mbs_add_bushing(bl_mbs *s, const char *name, const bl_marker *mi, const bl_marker *mj,
                       const double K[6], const double C[6], const double vel_i[3]);
/* Point force (global components [N]) at marker m: constant f or fn(t) (fn != NULL). */
int bl_mbs_add_point_force(bl_mbs *s, const char *name, const bl_marker *m, const double f[3],
                           bl_mbs_force_fn fn, void *user);
/* Torque (global components [N m]) on the body of marker m: constant or fn(t). */
int bl_mbs_add_torque(bl_mbs *s, const char *name, const bl_marker *m, const double f[3],
                      bl_mbs_force_fn fn, void *user);
/* Generalized force on modal coordinate `mode` of FFR body: value f[0] or fn(t)[0]. */
int bl_mbs_add_modal_force(bl_mbs *s, const char *name, int body, int mode, double f,
                           bl_mbs_force_fn fn, void *user);
/* User force element (see bl_mbs_user_fn). */
int bl_mbs_add_user_force(bl_mbs *s, const char *name, bl_mbs_user_fn fn, void *user);
/* Inside a user force: global position and velocity of marker m at the stage state y. */
void bl_mbs_marker_eval(const bl_mbs *s, const bl_marker *m, const double *y, double r[3],
                        double rdot[3]);
/* Inside a user force: frame position R, rotation A (row-major), velocity and global angular
 * velocity of body b at y, and its modal coordinates/rates (NULL if not FFR). */
void bl_mbs_body_eval(const bl_mbs *s, int b, const double *y, double R[3], double A[9],
                      double Rdot[3], double w[3], const double **q, const double **qdot);
/* Inside a user force: add a global force F [N] at marker m, a global torque T [N m] on
 * body b, or a generalized force f on modal coordinate k of FFR body b. */
void bl_mbs_add_point_load(bl_mbs *s, const bl_marker *m, const double *y, const double F[3]);
void bl_mbs_add_torque_load(bl_mbs *s, int b, const double *y, const double T[3]);
void bl_mbs_add_modal_load(bl_mbs *s, int b, int k, double f);
/* Gravity [m/s^2] acting on every body. */
void bl_mbs_set_gravity(bl_mbs *s, const double g[3]);

/* Finish the model: sizes, checks (singular inertia, redundant constraints), the initial
 * state, initial assembly onto the constraints (Newton, reports inconsistent constraints
 * naming the joint) and velocity projection.  Called by the first step if needed. */
int bl_mbs_init(bl_mbs *s);
/* Choose the integrator (defaults: ABM order 4, h = 1e-3). Resets the history.  With
 * s->exact_modal set (before the first step) and the fixed-step ABM, the modal coordinates
 * of fixed-frame FFR bodies are advanced by the exact propagator (bl_ode_set_oscillators):
 * unconditionally stable for high modes (static-correction vectors), second order in the
 * coupling forces. */
int bl_mbs_set_integrator(bl_mbs *s, const bl_ode_opts *o);
/* Advance one integrator step (adaptive: at most to t_stop).  On BL_EDIVERGE the message
 * names the time and the cause; the state stays at the last good step. */
int bl_mbs_step(bl_mbs *s, double t_stop);
/* Advance to t_end.  Polls the context's interrupt flag every step (BL_EINTR, Ctrl-C). */
int bl_mbs_advance(bl_mbs *s, double t_end);
/* Call after writing s->y directly (e.g. new velocities): the integrator restarts from it. */
void bl_mbs_state_changed(bl_mbs *s);

/* ODE right-hand side of the system (exposed for tests and other integrators). */
int bl_mbs_rhs(double t, const double *y, double *ydot, void *user);

/* State access.  Body position/orientation/velocity (global), angular velocity (global). */
int bl_mbs_body_state(const bl_mbs *s, int body, double R[3], double A[9], double Rdot[3],
                      double w[3]);
/* Global position and velocity of a marker at the current state. */
int bl_mbs_marker_state(bl_mbs *s, const bl_marker *m, double r[3], double rdot[3]);
/* Modal coordinates of an FFR body: pointers into the state (q and qdot), NULL otherwise. */
double *bl_mbs_modal_q(bl_mbs *s, int body, double **qdot);
/* Energies at the current state [J]: kinetic, potential (gravity, springs, bushings, modal
 * strain).  Work of drivers and dampers is not included. */
void bl_mbs_energy(bl_mbs *s, double *kinetic, double *potential);
/* Total linear and angular momentum about the global origin [kg m/s, kg m^2/s] of the
 * rigid and moving-frame FFR bodies (fixed-frame bodies excluded). */
void bl_mbs_momentum(bl_mbs *s, double P[3], double H[3]);
/* Max |Phi| of the position constraints at the current state. */
double bl_mbs_violation(bl_mbs *s);
/* Constraint reaction of joint j: the multipliers of its rows (nrow values, into out). */
int bl_mbs_joint_lambda(const bl_mbs *s, int j, double *out);
/* Body index by name, or -1. */
int bl_mbs_find_body(const bl_mbs *s, const char *name);

/* ---------------------------------------------------------------------------------------
 * Wheelset preset (wheelset.c): the suspended wheelset of seed Table II
 * ------------------------------------------------------------------------------------- */
typedef struct bl_wheelset_opts {
    double mass;             /* 1568 kg */
    double Ixx, Iyy, Izz;    /* 656, 168, 656 kg m^2 (y = axle) */
    double kl, kt;           /* longitudinal 13 500 N/m, lateral 25 000 N/m per side */
    double cl, ct;           /* longitudinal 1000 N s/m, lateral 0 per side */
    double half_span;        /* lateral distance of the suspension points, default 1.0 m */
    double speed;            /* forward speed of the frame [m/s] */
    double x0, z0;           /* initial position of the axle centre [m] */
    double r0;               /* rolling radius for the initial spin (0.46 m) */
    double axle_load;        /* extra vertical load [N] (downwards), default 0 */
    double g;                /* gravity magnitude, default 9.81 */
} bl_wheelset_opts;

/* Table II defaults (speed 0). */
void bl_wheelset_defaults(bl_wheelset_opts *o);
/* Add the wheelset body, its springs/dampers to a frame moving at o->speed along x and the
 * vertical load (its weight as gravity on the body plus axle_load as a point force).
 * Returns the body index or a status < 0.  The vertical support (contact) is not added. */
int bl_wheelset_add(bl_mbs *s, const char *name, const bl_wheelset_opts *o);

#endif
