/*
 * fastsim.c -- Kalker's FASTSIM algorithm for the simplified theory of rolling contact.
 *
 * Reference: J.J. Kalker, "A fast algorithm for the simplified theory of rolling contact",
 * Vehicle System Dynamics 11 (1982) 1-13; Kalker 1990, section 3.
 *
 * Simplified theory: the surface displacement is u = L p (a bed of independent springs).
 * With three flexibilities chosen so that the small-creepage limit reproduces Kalker's
 * linear theory,
 *     L1 = 8a / (3 G C11),  L2 = 8a / (3 G C22),  L3 = pi a sqrt(a/b) / (4 G C23),
 * steady rolling in +x gives, in adhesion, traction increments along x
 *     dp_x/dx = xi/L1 - phi y/L3,     dp_y/dx = eta/L2 + phi x/L3,
 * integrated strip by strip from the leading edge x = a(y) = a sqrt(1 - y^2/b^2) (where
 * p = 0) to the trailing edge.  Where |p| exceeds the traction bound mu p_n(x, y) the
 * element slips and p is scaled back onto the bound (in the direction of the adhesion
 * trial, Kalker's rule).  p_n is the parabolic p = 2N/(pi a b)(1 - x^2/a^2 - y^2/b^2)
 * (Kalker 1982, the default) or the Hertzian ellipsoid 3N/(2 pi a b) sqrt(...).
 *
 * Grid: ny strips of equal width (midpoint in y), nx equal elements in each strip
 * (Kalker's choice), tractions at the element centres; forces and moment by the midpoint
 * rule, which is exact in adhesion for the linear traction of xi and eta.  Note: with
 * L1 != L2 the full-slip traction points along (xi/L1, eta/L2), not exactly along the
 * creepage (a property of Kalker's algorithm).  Sign: forces on the wheel (body 1), opposing
 * the creepages: Fx = -G a b C11 xi for small xi.
 */
#include <math.h>

#include "contact.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* One strip at lateral position y: accumulates Fx, Fy, Mz (per unit strip width) and the
 * adhesion length.  Tractions live at the element centres x_i = ay - (i - 1/2) dx
 * (Kalker 1982): the bound is never evaluated on the edge where it vanishes, and the
 * midpoint sums are exact for the linear adhesion traction of xi and eta. */
static void strip(const bl_creep_input *in, double L1, double L2, double L3, double y,
                  double *fx, double *fy, double *mz, double *adh)
{
    const double a = in->a, b = in->b;
    double ry = 1.0 - y * y / (b * b);               /* 1 - y^2/b^2 */
    double ay = a * sqrt(fmax(0.0, ry));
    if (ay <= 0) return;
    int nx = in->nx, parab = in->parabolic;
    double dx = 2.0 * ay / nx, ia2 = 1.0 / (a * a);
    /* traction bound mu p_n(x, y) = k (ry - x^2/a^2) (parabolic) or k sqrt(...) */
    double k = in->mu * in->N / (M_PI * a * b) * (parab ? 2.0 : 1.5);
    double cx = in->xi / L1 - in->phi * y / L3;   /* dp_x/dx, constant along the strip */
    double ey = in->eta / L2, hp = in->phi / (2.0 * L3);
    double px = 0, py = 0, x = ay, sfx = 0, sfy = 0, smz = 0, sadh = 0;
    for (int i = 1; i <= nx; i++) {
        double xn = ay - (i - 0.5) * dx, step = x - xn;
        double qx = px - cx * step;
        double qy = py - ey * step + hp * (xn * xn - x * x);
        double r = ry - xn * xn * ia2;
        double gb = r > 0 ? (parab ? k * r : k * sqrt(r)) : 0.0;
        double q2 = qx * qx + qy * qy;
        if (q2 > gb * gb) {                        /* slip: onto the bound */
            double sc = gb / sqrt(q2);
            qx *= sc;
            qy *= sc;
        } else {
            sadh += dx;
        }
        sfx += qx;
        sfy += qy;
        smz += xn * qy - y * qx;
        px = qx;
        py = qy;
        x = xn;
    }
    *fx += sfx * dx;
    *fy += sfy * dx;
    *mz += smz * dx;
    *adh += sadh;
}

int bl_fastsim(bl_ctx *ctx, const bl_creep_input *in, const bl_kalker *k,
               bl_creep_output *out)
{
    if (in->nx < 1 || in->ny < 1 || in->nx > 2000 || in->ny > 2000)
        return bl_ctx_error(ctx, BL_EINVAL, "fastsim: grid nx, ny must be in 1..2000, got "
                            "%d x %d", in->nx, in->ny);
    const double a = in->a, b = in->b, G = in->G;
    double L1 = 8.0 * a / (3.0 * G * k->C11);
    double L2 = 8.0 * a / (3.0 * G * k->C22);
    double L3 = M_PI * a * sqrt(a / b) / (4.0 * G * k->C23);
    double dy = 2.0 * b / in->ny, fx = 0, fy = 0, mz = 0, adh = 0, area = 0;
    for (int j = 0; j < in->ny; j++) {
        double y = -b + (j + 0.5) * dy;
        double sfx = 0, sfy = 0, smz = 0, sadh = 0;
        strip(in, L1, L2, L3, y, &sfx, &sfy, &smz, &sadh);
        fx += sfx * dy;
        fy += sfy * dy;
        mz += smz * dy;
        adh += sadh * dy;
        area += 2.0 * a * sqrt(fmax(0.0, 1.0 - y * y / (b * b))) * dy;
    }
    out->Fx = fx;
    out->Fy = fy;
    out->Mz = mz;
    out->adhesion = area > 0 ? adh / area : 0.0;
    return BL_OK;
}
