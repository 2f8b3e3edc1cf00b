/*
 * ode.h -- the generic ODE integrators of the multibody system (integrator.c): fixed- and
 * variable-step Adams-Bashforth-Moulton PECE (the seed's integrator), Dormand-Prince 5(4),
 * classical RK4, and the exact propagator of linear modal oscillators (bl_ode_set_oscillators)
 * that advances stiff modal coordinates unconditionally stably.  Nothing here knows about
 * bodies: the system (mbs.h) hands over a right-hand side ydot = f(t, y).
 * Theory and references: docs/theory/mbs.md.
 */
#ifndef BL_ODE_H
#define BL_ODE_H

#include "ctx.h"

/* Integrators */
enum { BL_INT_ABM = 0,       /* Adams-Bashforth-Moulton PECE, fixed step, RK4 start */
       BL_INT_ABM_VAR,       /* variable-step ABM PECE with error control */
       BL_INT_RK45,          /* Dormand-Prince 5(4) adaptive */
       BL_INT_RK4 };         /* classical RK4, fixed step */

typedef struct bl_ode bl_ode;
/* ODE right-hand side: ydot = f(t, y).  Returns 0 or a status (message in ctx). */
typedef int (*bl_ode_fn)(double t, const double *y, double *ydot, void *user);
/* Called after every accepted step; may modify y (projection).  Returns 1 if y changed,
 * 0 if not, or a status < 0 (e.g. BL_EDIVERGE) that stops the integration. */
typedef int (*bl_ode_post_fn)(double t, double *y, void *user);

/* Options of an integrator (zero-initialize, then set). */
typedef struct bl_ode_opts {
    int method;              /* BL_INT_* */
    int order;               /* ABM order 1..6 (default 4) */
    double h;                /* fixed step, or initial step for adaptive methods */
    double rtol, atol;       /* adaptive: error tolerances (defaults 1e-6, 1e-9) */
    double hmin, hmax;       /* adaptive limits (defaults 1e-14*|t| scale, inf) */
} bl_ode_opts;

struct bl_ode {
    bl_ctx *ctx;
    int n;
    bl_ode_fn f;
    bl_ode_post_fn post;
    void *user;
    bl_ode_opts o;
    double t, h;             /* current time, next step */
    double *y;               /* [n] current state (owned) */
    /* history for multistep: nh stored derivatives, newest first */
    int nh, kmax, hhead;
    double *fh;              /* [kmax+1][n] */
    double th[8];
    double *w1, *w2, *w3, *w4, *w5, *w6, *w7, *w8; /* scratch */
    double *k[7];            /* RK stages */
    int fsal_ok;
    long nsteps, nreject, nfev;
    double last_err;
    /* linear oscillators advanced exactly (bl_ode_set_oscillators) */
    int nosc;
    int *oq, *ov;            /* [nosc] indices of q and qdot in y */
    double *olam, *oc;       /* [nosc] stiffness omega^2 and damping 2 zeta omega */
    double *ocoef;           /* [nosc*8] propagator for step ohh: E11 (4), G0 (2), G1 (2) */
    double ohh;              /* step of the cached propagator (0 = none) */
    double *ofn, *ofp;       /* [nosc] external force at t_n and t_{n-1} */
    double otn, otp;         /* their times */
    int onf;                 /* number of stored force samples (0..2) */
};

/* Create an integrator for n states starting at (t0, y0).  y0 is copied.  *out owned by the
 * caller (bl_ode_free).  Errors: bad options (named). */
int bl_ode_new(bl_ctx *ctx, int n, bl_ode_fn f, bl_ode_post_fn post, void *user,
               const bl_ode_opts *o, double t0, const double *y0, bl_ode **out);
void bl_ode_free(bl_ode **s);
/* Advance one step (adaptive methods: one accepted step, never past t_stop).  Returns 0, or
 * BL_EDIVERGE ("at t = ...: <cause>") when the state becomes non-finite or the step falls
 * below hmin; the state is left at the last accepted step. */
int bl_ode_step(bl_ode *s, double t_stop);
/* Advance to exactly t_end (fixed-step methods: the step is shortened to land on t_end). */
int bl_ode_advance(bl_ode *s, double t_end);
/* Advance the n linear oscillators  q'' + c q' + lam q = f(t, y)  (q = y[iq[i]],
 * q' = y[iv[i]]) exactly for a force varying linearly over each step (first-order hold,
 * exponential integrator of the modal equations) instead of by the ABM formula; f is
 * recovered from the right-hand side as f = ydot[iv] + lam q + c q'.  Unconditionally stable
 * for any omega h; second order in the forcing.  Fixed-step ABM only (BL_INT_ABM); the
 * start uses ABM of increasing order instead of RK4.  Arrays are copied. */
int bl_ode_set_oscillators(bl_ode *s, int n, const int *iq, const int *iv, const double *lam,
                           const double *c);
/* The derivative f(t, y) at the current (accepted, projected) state, or NULL before the
 * first step.  Owned by the integrator. */
const double *bl_ode_deriv(bl_ode *s);
/* Discard the multistep history (after a discontinuity or an external change of y). */
void bl_ode_restart(bl_ode *s);

#endif
