/*
 * section.c -- beam cross-section properties (A, Iyy, Izz, J, shear coefficients) of
 * rectangles, I-sections and trapezoids, and the von Mises stress.
 *
 * Axes: local y across the width, local z along the height; Iyy = int z^2 dA (bending in
 * the x-z plane), Izz = int y^2 dA, both about the centroid.
 * - Rectangle torsion constant (Roark's Formulas for Stress and Strain, 7th ed., Table 10.7
 *   case 4; Timoshenko & Goodier, Theory of Elasticity, §109):
 *     J = a b^3 [1/3 - 0.21 (b/a) (1 - b^4 / (12 a^4))],  a >= b the long/short sides,
 *   accurate to about 0.5 % for every aspect ratio.
 * - Thin-walled open sections: J = sum(b t^3)/3 (Roark Table 10.7 case 26).
 * - Shear coefficients: 5/6 for solid rectangles/trapezoids (Cowper 1966, nu-independent
 *   value); for I-sections the web carries the shear along z: kz = (w3 - t1 - t2) t3 / A,
 *   and the flanges the shear along y: ky = (5/6)(w1 t1 + w2 t2) / A (Cook et al. §2.7,
 *   "shear area" approximations).
 * - Trapezoid: exact A, centroid and second moments; J by the Roark rectangle formula on
 *   the equivalent rectangle of mean width (approximation, within a few % for the mild
 *   taper of a sleeper).
 */
#include <math.h>

#include "element.h"

/* Roark Table 10.7 case 4: solid rectangle of sides p, q. */
static double rect_torsion(double p, double q)
{
    double a = p > q ? p : q, b = p > q ? q : p, r = b / a;
    return a * b * b * b * (1.0 / 3.0 - 0.21 * r * (1.0 - r * r * r * r / 12.0));
}

void bl_section_rectangle(double width_y, double height_z, bl_section *s)
{
    double b = width_y, h = height_z;
    s->A = b * h;
    s->Iyy = b * h * h * h / 12.0;
    s->Izz = h * b * b * b / 12.0;
    s->J = rect_torsion(b, h);
    s->ky = s->kz = 5.0 / 6.0;
}

void bl_section_ibeam(double w1, double w2, double w3, double t1, double t2, double t3,
                      bl_section *s)
{
    double hw = w3 - t1 - t2;                 /* clear web height */
    double A1 = w1 * t1, A2 = w2 * t2, Aw = hw * t3, A = A1 + A2 + Aw;
    /* centroids measured from the bottom face */
    double z1 = t1 / 2, zw = t1 + hw / 2, z2 = w3 - t2 / 2;
    double zc = (A1 * z1 + Aw * zw + A2 * z2) / A;
    s->A = A;
    s->Iyy = w1 * t1 * t1 * t1 / 12 + A1 * (z1 - zc) * (z1 - zc) +
             t3 * hw * hw * hw / 12 + Aw * (zw - zc) * (zw - zc) +
             w2 * t2 * t2 * t2 / 12 + A2 * (z2 - zc) * (z2 - zc);
    s->Izz = t1 * w1 * w1 * w1 / 12 + hw * t3 * t3 * t3 / 12 + t2 * w2 * w2 * w2 / 12;
    s->J = (w1 * t1 * t1 * t1 + w2 * t2 * t2 * t2 + hw * t3 * t3 * t3) / 3.0;
    s->kz = Aw / A;
    s->ky = 5.0 / 6.0 * (A1 + A2) / A;
}

void bl_section_isection(double height, double flange_width, double flange_thick,
                         double web_thick, bl_section *s)
{
    bl_section_ibeam(flange_width, flange_width, height, flange_thick, flange_thick, web_thick,
                     s);
}

void bl_section_trapezoid(double b_bottom, double b_top, double h, bl_section *s)
{
    double a = b_bottom, b = b_top;
    s->A = (a + b) * h / 2.0;
    /* centroid from the bottom: h (a + 2b) / (3 (a + b)); Iyy about it (Roark Table A.1) */
    s->Iyy = h * h * h * (a * a + 4 * a * b + b * b) / (36.0 * (a + b));
    /* symmetric about z: int y^2 dA = int_0^h w(z)^3/12 dz, w linear from a to b */
    s->Izz = h * (a + b) * (a * a + b * b) / 48.0;
    s->J = rect_torsion((a + b) / 2.0, h);
    s->ky = s->kz = 5.0 / 6.0;
}

int bl_section_check(bl_ctx *ctx, const bl_section *s)
{
    const char *bad = NULL;
    double v = 0;
    if (!(s->A > 0)) bad = "A", v = s->A;
    else if (!(s->Iyy > 0)) bad = "Iyy", v = s->Iyy;
    else if (!(s->Izz > 0)) bad = "Izz", v = s->Izz;
    else if (!(s->J > 0)) bad = "J", v = s->J;
    else if (!(s->ky >= 0) || !isfinite(s->ky)) bad = "ky", v = s->ky;
    else if (!(s->kz >= 0) || !isfinite(s->kz)) bad = "kz", v = s->kz;
    if (bad)
        return bl_ctx_error(ctx, BL_EINVAL, "section '%s': %s = %g is invalid (must be > 0; "
                            "shear coefficients >= 0)", s->name, bad, v);
    return BL_OK;
}

double bl_von_mises(const double s[6])
{
    double a = s[0] - s[1], b = s[1] - s[2], c = s[2] - s[0];
    return sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
}
