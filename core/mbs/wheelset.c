/*
 * wheelset.c -- the suspended wheelset preset of the seed (Table II, Figure 7): a rigid
 * wheelset of mass 1568 kg, Ixx = Izz = 656 kg m^2, Iyy = 168 kg m^2 (y = axle), connected
 * on each side by a longitudinal spring k_l = 13 500 N/m with damper c_l = 1000 N s/m and a
 * lateral spring k_t = 25 000 N/m (c_t = 0) to a frame that moves along x at the set speed.
 * The vertical load is the weight m g plus an optional axle load, applied as a constant
 * downward force at the axle centre (so do not also put the wheelset under system gravity).
 * The vertical support comes from the wheel/rail contact, which is not part of this preset.
 */
#include <math.h>
#include <stdio.h>

#include "mbs.h"

void bl_wheelset_defaults(bl_wheelset_opts *o)
{
    o->mass = 1568;
    o->Ixx = 656, o->Iyy = 168, o->Izz = 656;
    o->kl = 13500, o->kt = 25000;
    o->cl = 1000, o->ct = 0;
    o->half_span = 1.0;
    o->speed = 0;
    o->x0 = 0, o->z0 = 0.46;
    o->r0 = 0.46;
    o->axle_load = 0;
    o->g = 9.81;
}

int bl_wheelset_add(bl_mbs *s, const char *name, const bl_wheelset_opts *o)
{
    if (!(o->half_span > 0) || !(o->r0 > 0) || !isfinite(o->speed) || !(o->axle_load >= 0) ||
        !(o->g >= 0))
        return bl_ctx_error(s->ctx, BL_EINVAL,
                            "wheelset '%s': half_span (%g) and r0 (%g) must be > 0, axle_load (%g)"
                            " and g (%g) >= 0, speed finite", name, o->half_span, o->r0,
                            o->axle_load, o->g);
    double J[9] = { o->Ixx, 0, 0, 0, o->Iyy, 0, 0, 0, o->Izz };
    double R[3] = { o->x0, 0, o->z0 }, V[3] = { o->speed, 0, 0 };
    /* rolling without slip: spin about the axle -y... w_y = V / r0 (x forward, z up) */
    double w[3] = { 0, o->speed / o->r0, 0 };
    int b = bl_mbs_add_rigid(s, name, o->mass, J, R, NULL, V, w);
    if (b < 0) return b;
    double vel[3] = { o->speed, 0, 0 };
    char nm[96];
    for (int side = 0; side < 2; side++) {
        double yoff = side ? -o->half_span : o->half_span;
        double pg[3] = { o->x0, yoff, o->z0 }, pb[3] = { 0, yoff, 0 };
        bl_marker mg, mb;
        bl_marker_set(&mg, 0, pg, NULL, -1);
        bl_marker_set(&mb, b, pb, NULL, -1);
        /* translational stiffness only: x longitudinal, y lateral (Table II) */
        double K[6] = { o->kl, o->kt, 0, 0, 0, 0 }, C[6] = { o->cl, o->ct, 0, 0, 0, 0 };
        snprintf(nm, sizeof nm, "%s suspension %s", name, side ? "right" : "left");
        int st = bl_mbs_add_bushing(s, nm, &mg, &mb, K, C, vel);
        if (st < 0) return st;
    }
    double F[3] = { 0, 0, -(o->mass * o->g + o->axle_load) };
    bl_marker mc;
    bl_marker_set(&mc, b, NULL, NULL, -1);
    snprintf(nm, sizeof nm, "%s vertical load", name);
    int st = bl_mbs_add_point_force(s, nm, &mc, F, NULL, NULL);
    return st < 0 ? st : b;
}
