/*
 * wheeltrack_sim.h -- a Table II wheelset (bl_wheelset_add) running on the rails of a coupled
 * run (sim.h) through the wheel/rail force element (wheeltrack.h): builds the wheelset body,
 * the two modal rails from slots of the run's rows, and the bl_sim_element hooks (static
 * start, history columns, update after every step, energy).  Theory:
 * docs/theory/wheeltrack.md.
 */
#ifndef BL_WHEELTRACK_SIM_H
#define BL_WHEELTRACK_SIM_H

#include "sim.h"
#include "wheeltrack.h"

typedef struct bl_wheeltrack_sim_opts {
    bl_wheelset_opts ws;       /* body, suspension, speed, x0, axle_load, g, r0 (z0 is set
                                  5 mm above the rails; the static start places it) */
    double y0, yaw;            /* initial lateral offset [m] and yaw [rad] of the axle */
    bl_wheeltrack_opts wt;     /* profiles (borrowed), contact parameters, v_creep, max_force
                                  (static_load and r0 are taken from ws) */
    int rail_first[2], rail_n[2];  /* right (0) / left (1) rail: slots [first, first + n) of
                                      the run's rows, beam nodes in increasing x */
    double x_min, x_max;       /* rigid rail ends beyond the slots (0, 0: none) [m] */
    double head;               /* rail top (profile origin) above the rail nodes [m] (0) */
} bl_wheeltrack_sim_opts;

/* Table II wheelset, contact defaults, no profiles (must be set). */
void bl_wheeltrack_sim_defaults(bl_wheeltrack_sim_opts *o);

/* Add wheelset number k (1-based: its history columns are wheelsets.k.{x,y,z,roll,yaw,pitch}
 * [m, rad] and wheelsets.k.contact.{right,left}.{N,Fx,Fy,Mz,delta,xi,eta,phi,a,b,x,y,ncontact})
 * to the run before it starts.  The element (owned by the run) is returned in *out if not
 * NULL.  Errors name "wheelsets[k]" and the field: rail slots out of range, not beam nodes or
 * not increasing in x, the element's checks (rail sides, profiles). */
int bl_wheeltrack_sim_add(bl_sim *sim, int k, const bl_wheeltrack_sim_opts *o,
                          bl_wheeltrack **out);

#endif
