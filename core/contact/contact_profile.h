/*
 * contact_profile.h -- wheel and rail profiles: C2 cubic (smoothing) splines, SIMPACK
 * .prr/.prw and plain y,z files, parametric profiles, rail cant, export.
 *
 * Coordinates (SI, metres): y lateral, positive towards the FIELD side of the rail/wheel
 * pair (away from the track centre, as in SIMPACK/CONTACT profile files), z VERTICAL UP.
 * (SIMPACK files have z downwards; readers flip it.)  The rail top and the wheel tread are
 * near z = 0 at y = 0; the wheel flange hangs below (z < 0) at y < 0 (gauge side).
 * A wheel's rolling radius at lateral profile position y is r0 - z_wheel(y).
 *
 * A profile is a parametric curve (y(s), z(s)) with s the chord length along the points,
 * interpolated (or smoothed) by two C2 cubic splines; any point, tangent and curvature is
 * available for s in [s_min, s_max].  Profiles own their arrays; free with
 * bl_profile_free.
 */
#ifndef BL_CONTACT_PROFILE_H
#define BL_CONTACT_PROFILE_H

#include "ctx.h"

/* ---------------------------------------------------------------- spline (spline.c) */

/* Cubic spline g(t) with natural end conditions: knots t[0..n-1] (increasing), fitted
 * values g[] and second derivatives c[] (c[0] = c[n-1] = 0).  Owned arrays. */
typedef struct bl_spline {
    int n;
    double *t, *g, *c;
    /* interval lookup in O(1): n equal buckets over [t0, t_{n-1}], bucket[k] = the interval
     * holding the bucket's left edge (the contact search evaluates profiles ~1e5 times/s) */
    int *bucket;
    double binv;           /* buckets per unit of t */
} bl_spline;

/* Fit a C2 cubic spline through (t_i, v_i), i < n (n >= 2, t strictly increasing).
 * smooth = 0: interpolating natural spline; smooth = lambda > 0: Reinsch smoothing spline
 * minimising sum w_i (v_i - g(t_i))^2 + lambda int g''^2 dt (w = 1 or the given weights,
 * may be NULL).  Errors: n < 2, non-increasing t (message with the index), lambda < 0. */
int bl_spline_fit(bl_ctx *ctx, bl_spline *sp, int n, const double *t, const double *v,
                  const double *w, double smooth);
/* Release the arrays (sp itself is the caller's). */
void bl_spline_free(bl_ctx *ctx, bl_spline *sp);
/* Value, first and second derivative at t (d1, d2 may be NULL).  Outside [t0, tn-1] the
 * end cubic is extended linearly (natural ends). */
double bl_spline_eval(const bl_spline *sp, double t, double *d1, double *d2);
/* Interval index lo with t[lo] < t < t[lo+1], or -1 when t is at or outside the ends;
 * and the cubic of interval lo at t (splines sharing knots can share the search). */
int bl_spline_find(const bl_spline *sp, double t);
double bl_spline_eval_interval(const bl_spline *sp, int lo, double t, double *d1, double *d2);

/* ---------------------------------------------------------------- profile (profile.c) */

enum { BL_PROFILE_UNKNOWN = -1, BL_PROFILE_RAIL = 0, BL_PROFILE_WHEEL = 1 };

typedef struct bl_profile {
    char name[256];        /* file name or a description */
    int kind;              /* BL_PROFILE_* */
    int n;                 /* number of (processed) points */
    double *y, *z;         /* points [m], y to the field side, z up */
    double *s;             /* chord-length parameter of the points [m] */
    bl_spline sy, sz;      /* y(s), z(s) */
    double smooth;         /* smoothing parameter used */
    bl_ctx *ctx;           /* borrowed, for allocation */
} bl_profile;

/* Options for reading: unit = metres per file length unit (0 = from the file, which
 * means mm for plain tables and units.len.f for SIMPACK files); mirror_y = 1 mirrors
 * y -> -y after the file's own processing; smooth < 0 = use the file's approx.smooth
 * (SIMPACK) or 0. */
typedef struct bl_profile_opts {
    double unit;
    int mirror_y;
    double smooth;
    int kind;              /* BL_PROFILE_* or UNKNOWN (from the file / extension) */
} bl_profile_opts;

void bl_profile_opts_default(bl_profile_opts *o);

/* Read a SIMPACK .prr/.prw file (header/spline/point blocks; processing flags
 * shift.y/z, rotate, bound.*, mirror.y/z, inversion, units.len.f are applied) or a plain
 * table of "y z" lines (comments '#', '!', '%'; separators space, tab, comma, ';').
 * Errors name path:line and what was found (BL_EIO, BL_EPARSE).  *out owned by caller. */
int bl_profile_read(bl_ctx *ctx, const char *path, const bl_profile_opts *o,
                    bl_profile **out);
/* Profile through n points (copied; metres, z up), consecutive duplicates removed. */
int bl_profile_from_points(bl_ctx *ctx, int n, const double *y, const double *z,
                           double smooth, int kind, const char *name, bl_profile **out);
void bl_profile_free(bl_profile **p);

/* Point, tangent (derivatives wrt s) and second derivatives at parameter s.  Any of the
 * outputs may be NULL. */
void bl_profile_eval(const bl_profile *p, double s, double *y, double *z, double *dy,
                     double *dz, double *d2y, double *d2z);
/* Signed curvature at s [1/m] (y' z'' - z' y'') / (y'^2 + z'^2)^1.5: positive where
 * the curve turns counter-clockwise in the (y, z-up) plane. */
double bl_profile_curvature(const bl_profile *p, double s);
/* Parameter range. */
double bl_profile_smin(const bl_profile *p);
double bl_profile_smax(const bl_profile *p);

/* Find the parameter s where the profile passes lateral position y, choosing among the
 * crossings the upper one (top = 1, rails) or the lower one (top = 0, wheels).  Returns 0,
 * or BL_EINVAL when y is outside the profile's lateral extent. */
int bl_profile_s_at_y(const bl_profile *p, double y, int top, double *s);
/* Height z(y) of the upper (top = 1) or lower (top = 0) envelope, with dz/dy and
 * d2z/dy2 (may be NULL).  Returns 0 or BL_EINVAL outside the lateral extent. */
int bl_profile_z_at_y(const bl_profile *p, double y, int top, double *z, double *dzdy,
                      double *d2zdy2);
/* Lateral extent [ymin, ymax]. */
void bl_profile_yrange(const bl_profile *p, double *ymin, double *ymax);

/* Rotate the profile by angle [rad] about the point (y0, z0) (positive = counter-clock-
 * wise in (y, z-up)), and refit.  A rail cant of 1:40 towards the track centre is
 * bl_profile_rotate(p, atan(1/40.), 0, 0) in these coordinates (the gauge side y < 0
 * goes down). */
int bl_profile_rotate(bl_profile *p, double angle, double y0, double z0);
/* Shift by (dy, dz) and refit. */
int bl_profile_shift(bl_profile *p, double dy, double dz);

/* Write the profile sampled every ds [m] (0 = the points) as a plain "y z" table in mm,
 * or (simpack = 1) as a SIMPACK file (z down).  Written to a temporary name and renamed. */
int bl_profile_write(bl_ctx *ctx, const bl_profile *p, const char *path, double ds,
                     int simpack);

/* Parametric wheel profile: a cone with tread slope `tread_slope` (e.g. 1/40) around the
 * taping line y = 0, a flange on the gauge side (y < 0) of height `flange_height`, flank
 * angle `flange_angle` [rad], flange-root radius `root_radius`, flange-tip radius
 * `tip_radius`, flange back at y = -flange_back_dist; field side to y = field_width.
 * Lengths in metres.  Errors for inconsistent dimensions. */
typedef struct bl_wheel_params {
    double tread_slope, flange_height, flange_angle, root_radius, tip_radius;
    double flange_thickness;   /* lateral distance taping line -> flange back [m] */
    double field_width;        /* tread width on the field side of the taping line [m] */
} bl_wheel_params;
void bl_wheel_params_default(bl_wheel_params *w);
int bl_profile_wheel(bl_ctx *ctx, const bl_wheel_params *w, bl_profile **out);

/* Parametric rail head: crown of radius r_crown (|y| < w_crown), shoulders of radius
 * r_shoulder, corners of radius r_corner, vertical sides at y = +-half_width, down to
 * depth `depth`; centred on y = 0 with the top at z = 0.  Lengths in metres. */
typedef struct bl_rail_params {
    double r_crown, w_crown, r_shoulder, w_shoulder, r_corner, half_width, depth;
} bl_rail_params;
void bl_rail_params_default(bl_rail_params *r);
int bl_profile_rail(bl_ctx *ctx, const bl_rail_params *r, bl_profile **out);

#endif
