/*
 * rigid.c -- rigid-body kinematics helpers: Euler parameters (unit quaternions, scalar
 * first), rotation matrices, the quaternion rate from the body-frame angular velocity, and
 * the physical admissibility of an inertia tensor.
 *
 * References: P. E. Nikravesh, Computer-Aided Analysis of Mechanical Systems (1988) ch. 6
 * (Euler parameters, A(p) eq. 6.19, pdot = 1/2 G^T wbar eq. 6.95); S. W. Shepperd,
 * "Quaternion from rotation matrix", J. Guidance Control 1 (1978) 223.
 */
#include <math.h>
#include <string.h>

#include "mbs.h"

void bl_mat3_vec(const double A[9], const double x[3], double y[3])
{
    double a = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
    double b = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
    double c = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
    y[0] = a;
    y[1] = b;
    y[2] = c;
}

void bl_mat3t_vec(const double A[9], const double x[3], double y[3])
{
    double a = A[0] * x[0] + A[3] * x[1] + A[6] * x[2];
    double b = A[1] * x[0] + A[4] * x[1] + A[7] * x[2];
    double c = A[2] * x[0] + A[5] * x[1] + A[8] * x[2];
    y[0] = a;
    y[1] = b;
    y[2] = c;
}

void bl_quat_to_mat(const double p[4], double A[9])
{
    double e0 = p[0], e1 = p[1], e2 = p[2], e3 = p[3];
    /* Nikravesh eq. 6.19: A = (2 e0^2 - 1) I + 2 (e e^T + e0 e~) */
    A[0] = 2 * (e0 * e0 + e1 * e1) - 1;
    A[1] = 2 * (e1 * e2 - e0 * e3);
    A[2] = 2 * (e1 * e3 + e0 * e2);
    A[3] = 2 * (e1 * e2 + e0 * e3);
    A[4] = 2 * (e0 * e0 + e2 * e2) - 1;
    A[5] = 2 * (e2 * e3 - e0 * e1);
    A[6] = 2 * (e1 * e3 - e0 * e2);
    A[7] = 2 * (e2 * e3 + e0 * e1);
    A[8] = 2 * (e0 * e0 + e3 * e3) - 1;
}

void bl_quat_from_mat(const double A[9], double p[4])
{
    /* Shepperd: pick the largest of 4 e0^2, 4 e1^2, ... for stability */
    double tr = A[0] + A[4] + A[8];
    double v[4] = { 1 + tr, 1 + 2 * A[0] - tr, 1 + 2 * A[4] - tr, 1 + 2 * A[8] - tr };
    int k = 0;
    for (int i = 1; i < 4; i++)
        if (v[i] > v[k]) k = i;
    double s = 2 * sqrt(v[k] > 0 ? v[k] : 0);
    if (s <= 0) {
        p[0] = 1;
        p[1] = p[2] = p[3] = 0;
        return;
    }
    switch (k) {
    case 0:
        p[0] = s / 4;
        p[1] = (A[7] - A[5]) / s;
        p[2] = (A[2] - A[6]) / s;
        p[3] = (A[3] - A[1]) / s;
        break;
    case 1:
        p[1] = s / 4;
        p[0] = (A[7] - A[5]) / s;
        p[2] = (A[1] + A[3]) / s;
        p[3] = (A[2] + A[6]) / s;
        break;
    case 2:
        p[2] = s / 4;
        p[0] = (A[2] - A[6]) / s;
        p[1] = (A[1] + A[3]) / s;
        p[3] = (A[5] + A[7]) / s;
        break;
    default:
        p[3] = s / 4;
        p[0] = (A[3] - A[1]) / s;
        p[1] = (A[2] + A[6]) / s;
        p[2] = (A[5] + A[7]) / s;
        break;
    }
    if (p[0] < 0)
        for (int i = 0; i < 4; i++) p[i] = -p[i];
    bl_quat_normalize(p);
}

void bl_quat_from_axis_angle(const double axis[3], double angle, double p[4])
{
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double s = n > 0 ? sin(angle / 2) / n : 0;
    p[0] = cos(angle / 2);
    p[1] = axis[0] * s;
    p[2] = axis[1] * s;
    p[3] = axis[2] * s;
}

void bl_quat_mul(const double a[4], const double b[4], double r[4])
{
    double r0 = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    double r1 = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    double r2 = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    double r3 = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    r[0] = r0;
    r[1] = r1;
    r[2] = r2;
    r[3] = r3;
}

double bl_quat_normalize(double p[4])
{
    double n = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]);
    if (n > 0)
        for (int i = 0; i < 4; i++) p[i] /= n;
    return n;
}

void bl_quat_rate(const double p[4], const double w[3], double pd[4])
{
    /* pdot = 1/2 p * (0, wbar)  (Nikravesh eq. 6.95: pdot = 1/2 L^T wbar) */
    double o[4] = { 0, w[0], w[1], w[2] };
    bl_quat_mul(p, o, pd);
    for (int i = 0; i < 4; i++) pd[i] *= 0.5;
}

void bl_quat_rotate_body(double p[4], const double d[3])
{
    double ang = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double q[4];
    if (ang < 1e-300) return;
    bl_quat_from_axis_angle(d, ang, q);
    double r[4];
    bl_quat_mul(p, q, r);
    memcpy(p, r, sizeof r);
    bl_quat_normalize(p);
}

/* eigenvalues of a symmetric 3x3 (Smith 1961, trigonometric form), ascending */
static void sym3_eig(const double J[9], double e[3])
{
    double p1 = J[1] * J[1] + J[2] * J[2] + J[5] * J[5];
    double q = (J[0] + J[4] + J[8]) / 3;
    double p2 = (J[0] - q) * (J[0] - q) + (J[4] - q) * (J[4] - q) + (J[8] - q) * (J[8] - q) +
                2 * p1;
    double p = sqrt(p2 / 6);
    if (p < 1e-300) {
        e[0] = e[1] = e[2] = q;
        return;
    }
    double B[9];
    for (int i = 0; i < 9; i++) B[i] = (J[i] - (i % 4 == 0 ? q : 0)) / p;
    double detB = B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) +
                  B[2] * (B[3] * B[7] - B[4] * B[6]);
    double r = detB / 2;
    double phi = r <= -1 ? M_PI / 3 : r >= 1 ? 0 : acos(r) / 3;
    double e1 = q + 2 * p * cos(phi);
    double e3 = q + 2 * p * cos(phi + 2 * M_PI / 3);
    e[2] = e1;
    e[0] = e3;
    e[1] = 3 * q - e1 - e3;
}

int bl_rigid_check_inertia(bl_ctx *ctx, const char *who, double mass, const double J[9])
{
    if (!(mass > 0) || !isfinite(mass))
        return bl_ctx_error(ctx, BL_ESINGULAR, "%s: mass must be > 0 kg, got %g", who, mass);
    for (int i = 0; i < 9; i++)
        if (!isfinite(J[i]))
            return bl_ctx_error(ctx, BL_EINVAL, "%s: inertia entry %d is not finite", who, i);
    double scale = fabs(J[0]) + fabs(J[4]) + fabs(J[8]);
    if (fabs(J[1] - J[3]) > 1e-12 * scale || fabs(J[2] - J[6]) > 1e-12 * scale ||
        fabs(J[5] - J[7]) > 1e-12 * scale)
        return bl_ctx_error(ctx, BL_EINVAL, "%s: inertia tensor is not symmetric", who);
    double e[3];
    sym3_eig(J, e);
    if (!(e[0] > 1e-12 * scale) || !(scale > 0))
        return bl_ctx_error(ctx, BL_ESINGULAR,
                            "%s: inertia tensor is singular or not positive definite "
                            "(principal moments %g, %g, %g kg m^2)", who, e[0], e[1], e[2]);
    if (e[0] + e[1] < e[2] * (1 - 1e-9))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "%s: principal moments %g, %g, %g kg m^2 violate the triangle "
                            "inequality I1 + I2 >= I3 (no real mass distribution has them)",
                            who, e[0], e[1], e[2]);
    return 0;
}
