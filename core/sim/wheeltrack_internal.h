/*
 * wheeltrack_internal.h -- the element's data, shared by wheeltrack.c (force, results,
 * events) and wheeltrack_static.c (static start, time step).  Not a public header.
 */
#ifndef BL_WHEELTRACK_INTERNAL_H
#define BL_WHEELTRACK_INTERNAL_H

#include "wheeltrack.h"

/* Half-width of the rail window updated from the modal coordinates around the wheel [m]. */
#define BL_WT_WIN 0.2

typedef struct wt_side {
    bl_rail *rail;            /* owned; nodes = [x_min] + FE rail nodes + [x_max] */
    bl_wheel wheel;
    bl_contact_state st;      /* warm starts of the two contact slots */
    const double *phi;        /* borrowed rows of Phi (NULL: rigid) */
    int ld, off, nfe;         /* rail node j <-> FE rail node j - off, 0 <= j - off < nfe */
    double *Q6;               /* [6 n] scratch for the nodal generalized force */
    bl_wheeltrack_wheel res;  /* last evaluation */
    int prev;                 /* status at the previous update (-1: none) */
} wt_side;

struct bl_wheeltrack {
    bl_ctx *ctx;
    char name[64];
    int body, track, m;       /* wheelset body, track body (0: none), track modes */
    bl_wheeltrack_opts o;
    double max_force, mass;
    wt_side sd[2];
    double *Qm;               /* [m] scratch */
    bl_marker centre;
    bl_wheeltrack_event *ev;
    int nev, cap_ev;
    int have_static;          /* static start done: */
    double zs[2], ys;         /*   wheel centre heights and axle y there */
    double z_eq, roll_eq;     /*   wheelset height, roll and spin (warm start of the next */
    double spin_eq;           /*   pass) */
    double E, P, D;           /* energy figures of the last update */
    int in_statics;           /* inside the static solve (no force sanity check) */
};

const char *bl_wt_side_name(int side);
/* Set the rail nodes near xw from modal coordinates q, qd (either may be NULL = 0). */
void bl_wt_set_rail(bl_wheeltrack *wt, wt_side *sd, const double *q, const double *qd,
                    double xw);
/* Add Phi^T of the nodal generalized force of (F, M) at rail point (x, s_r) to Qm. */
int bl_wt_rail_modal(bl_wheeltrack *wt, wt_side *sd, double x, double s_r, const double F[3],
                     const double M[3], double *Qm);
/* The wheel's contact frame: the wheelset rotation without the spin about the axle. */
void bl_wt_wheel_frame(const double A[9], double Aw[9]);
/* Both contacts at the wheelset pose/velocity on the track state (q, qd): fills sd[].res.
 * Errors: outside the rails, contact errors, force sanity. */
int bl_wt_eval(bl_wheeltrack *wt, double t, const double R[3], const double A[9],
               const double Rd[3], const double w[3], const double *q, const double *qd);

#endif
