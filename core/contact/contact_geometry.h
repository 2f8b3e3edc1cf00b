/*
 * contact_geometry.h -- the classic wheelset/track contact-geometry table: for a rigid
 * wheelset with two equal wheel profiles on two equal (mirrored) rails, for each lateral
 * shift y (and optional yaw), the roll and vertical position that put both wheels in
 * contact, and per side the contact point in rail and wheel profile coordinates, the
 * contact angle, the rolling radius; the rolling-radius difference and the equivalent
 * conicity.
 *
 * Track coordinates: Y lateral positive to the right (in the running direction), Z up.
 * Each side is computed in its own profile coordinates (y to that side's field side), the
 * left side by mirror symmetry.  The right rail's profile is placed so that its gauge
 * point (gauge_height below the rail top, on the gauge side) lies at Y = gauge/2; the
 * right wheel's profile so that its flange back (profile position fb_pos, usually
 * -0.070 m) lies at Y = flange_back/2 for y = 0.  A positive shift y moves the wheelset
 * to the right (towards the right rail's flange contact); roll is positive when the
 * right wheel rises; dr = r_right - r_left.
 */
#ifndef BL_CONTACT_GEOMETRY_H
#define BL_CONTACT_GEOMETRY_H

#include "contact_profile.h"

typedef struct bl_geom_params {
    const bl_profile *wheel, *rail;   /* borrowed; copied/processed by bl_geometry_new */
    double gauge;          /* track gauge [m] (1.435) */
    double gauge_height;   /* depth of the gauge point below the rail top [m] (0.014) */
    double flange_back;    /* flange back (inner face) distance [m] (1.360) */
    double fb_pos;         /* flange back position in wheel profile coordinates [m] (-0.070) */
    double r0;             /* nominal rolling radius at the taping line [m] (0.46) */
    double cant;           /* rail inclination (1/40 -> 0.025) applied to the rail profile */
    double step;           /* lateral sampling step of the search [m] (1e-4) */
} bl_geom_params;

void bl_geom_params_default(bl_geom_params *p);

typedef struct bl_geom_side {
    double y_rail;         /* contact point lateral position in rail profile coords [m] */
    double y_wheel;        /* ... in wheel profile coordinates [m] */
    double angle;          /* contact angle [rad]: rail surface slope in the track frame,
                              positive towards the flange (gauge side lower) */
    double r;              /* rolling radius [m] = r0 - z_wheel(y_wheel) */
    double X, Y, Z;        /* contact point in track coordinates of this side [m]: X lead
                              ahead of the axle (yaw), Y lateral, Z height */
    int two_point;         /* 1 if a second, separate contact is within 0.1 mm gap */
    double y_rail2, gap2;  /* the best secondary contact (lateral pos, gap [m]) */
} bl_geom_side;

typedef struct bl_geom_row {
    double y, yaw;         /* input shift [m] and yaw [rad] */
    bl_geom_side right, left;
    double dr;             /* r_right - r_left [m] */
    double roll;           /* wheelset roll [rad] */
    double z;              /* vertical position of the axle centre relative to nominal [m] */
    double conicity;       /* secant conicity dr / (2 y) (0 at y = 0) */
} bl_geom_row;

typedef struct bl_geometry bl_geometry;

/* Prepare the geometry (copies, cants and samples the profiles).  Errors (message) for
 * missing/wrong-kind profiles, non-positive dimensions, or profiles whose lateral ranges
 * do not overlap in the nominal position. */
int bl_geometry_new(bl_ctx *ctx, const bl_geom_params *p, bl_geometry **out);
void bl_geometry_free(bl_geometry **g);

/* One row of the table.  Returns 0, or an error when the wheel leaves the rail
 * ("contact lost (derailment)" when a contact point would lie at the end of a profile). */
int bl_geometry_eval(bl_geometry *g, double y, double yaw, bl_geom_row *row);

/* Equivalent conicity by harmonic linearisation (UIC 519 / Klingel's describing function):
 * lambda(A) = 1/(pi A) int_0^2pi dr(A sin t)/2 sin t dt, evaluated with nt points. */
int bl_geometry_conicity(bl_geometry *g, double amplitude, int nt, double *lambda);

#endif
