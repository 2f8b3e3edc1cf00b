/*
 * profile.c -- wheel/rail profile curves: reading SIMPACK .prr/.prw files and plain y,z
 * tables, the parametric spline representation (y(s), z(s)) and queries on it.
 *
 * SIMPACK profile files (SIMPACK Rail documentation; the format of the Manchester
 * benchmark profiles shipped with CONTACT): "header.begin ... header.end" with
 * `type = 0` (rail) or 1 (wheel), "spline.begin ... spline.end" with processing keys and a
 * "point.begin ... point.end" block of "y z [weight]" lines, comments after '!' (and '%'
 * lines), lengths in user units (units.len.f = user units per metre), z DOWNWARDS.  The
 * processing steps are applied in the file's numbering: 1 point.dist.min, 2 shift.y/z,
 * 3 rotate, 4 bound.y/z (active when min < max), 5 mirror.y/z, 6 inversion, 7 units.
 * ballast then flips z to point up (see contact_profile.h).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_profile.h"

void bl_profile_opts_default(bl_profile_opts *o)
{
    o->unit = 0;
    o->mirror_y = 0;
    o->smooth = -1;
    o->kind = BL_PROFILE_UNKNOWN;
}

void bl_profile_free(bl_profile **pp)
{
    if (!pp || !*pp) return;
    bl_profile *p = *pp;
    bl_ctx *ctx = p->ctx;
    bl_spline_free(ctx, &p->sy);
    bl_spline_free(ctx, &p->sz);
    bl_free(ctx, p->y);
    bl_free(ctx, p->z);
    bl_free(ctx, p->s);
    bl_free(ctx, p);
    *pp = NULL;
}

/* (Re)build s and the two splines from p->y, p->z. */
static int refit(bl_profile *p)
{
    bl_spline_free(p->ctx, &p->sy);
    bl_spline_free(p->ctx, &p->sz);
    p->s[0] = 0;
    for (int i = 1; i < p->n; i++)
        p->s[i] = p->s[i - 1] + hypot(p->y[i] - p->y[i - 1], p->z[i] - p->z[i - 1]);
    int st = bl_spline_fit(p->ctx, &p->sy, p->n, p->s, p->y, NULL, p->smooth);
    if (!st) st = bl_spline_fit(p->ctx, &p->sz, p->n, p->s, p->z, NULL, p->smooth);
    if (st) bl_ctx_wrap(p->ctx, "profile '%s': ", p->name);
    return st;
}

int bl_profile_from_points(bl_ctx *ctx, int n, const double *y, const double *z,
                           double smooth, int kind, const char *name, bl_profile **out)
{
    *out = NULL;
    bl_profile *p = bl_calloc(ctx, 1, sizeof *p);
    if (!p) return BL_ENOMEM;
    p->ctx = ctx;
    p->kind = kind;
    p->smooth = smooth > 0 ? smooth : 0;
    snprintf(p->name, sizeof p->name, "%s", name ? name : "profile");
    p->y = bl_malloc(ctx, (size_t)(n > 0 ? n : 1) * sizeof(double));
    p->z = bl_malloc(ctx, (size_t)(n > 0 ? n : 1) * sizeof(double));
    p->s = bl_malloc(ctx, (size_t)(n > 0 ? n : 1) * sizeof(double));
    if (!p->y || !p->z || !p->s) {
        bl_profile_free(&p);
        return BL_ENOMEM;
    }
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(y[i]) || !isfinite(z[i])) {
            bl_profile_free(&p);
            return bl_ctx_error(ctx, BL_EINVAL, "profile '%s': point %d is not finite",
                                name ? name : "", i + 1);
        }
        if (m && y[i] == p->y[m - 1] && z[i] == p->z[m - 1]) continue;   /* duplicate */
        p->y[m] = y[i];
        p->z[m] = z[i];
        m++;
    }
    p->n = m;
    if (m < 3) {
        bl_profile_free(&p);
        return bl_ctx_error(ctx, BL_EINVAL, "profile '%s': need at least 3 distinct points, "
                            "got %d", name ? name : "", m);
    }
    int st = refit(p);
    if (st) {
        bl_profile_free(&p);
        return st;
    }
    *out = p;
    return BL_OK;
}

double bl_profile_smin(const bl_profile *p) { return p->s[0]; }
double bl_profile_smax(const bl_profile *p) { return p->s[p->n - 1]; }

void bl_profile_eval(const bl_profile *p, double s, double *y, double *z, double *dy,
                     double *dz, double *d2y, double *d2z)
{
    int lo = bl_spline_find(&p->sy, s);       /* y(s) and z(s) share the knots */
    double a, b;
    if (lo >= 0) {
        a = bl_spline_eval_interval(&p->sy, lo, s, dy, d2y);
        b = bl_spline_eval_interval(&p->sz, lo, s, dz, d2z);
    } else {
        a = bl_spline_eval(&p->sy, s, dy, d2y);
        b = bl_spline_eval(&p->sz, s, dz, d2z);
    }
    if (y) *y = a;
    if (z) *z = b;
}

double bl_profile_curvature(const bl_profile *p, double s)
{
    double dy, dz, d2y, d2z;
    bl_profile_eval(p, s, NULL, NULL, &dy, &dz, &d2y, &d2z);
    double q = dy * dy + dz * dz;
    return (dy * d2z - dz * d2y) / (q * sqrt(q));
}

void bl_profile_yrange(const bl_profile *p, double *ymin, double *ymax)
{
    double lo = p->y[0], hi = p->y[0];
    for (int i = 1; i < p->n; i++) {
        if (p->y[i] < lo) lo = p->y[i];
        if (p->y[i] > hi) hi = p->y[i];
    }
    *ymin = lo;
    *ymax = hi;
}

/* Solve y(s) = y0 in [sa, sb] where y(sa) - y0 and y(sb) - y0 differ in sign:
 * safeguarded Newton. */
static double solve_y(const bl_profile *p, double y0, double sa, double sb, double fa)
{
    double s = 0.5 * (sa + sb);
    for (int it = 0; it < 60; it++) {
        double d, f = bl_spline_eval(&p->sy, s, &d, NULL) - y0;
        if ((f < 0) == (fa < 0)) sa = s, fa = f;
        else sb = s;
        double sn = d != 0 ? s - f / d : 0.5 * (sa + sb);
        if (!(sn > sa && sn < sb)) sn = 0.5 * (sa + sb);
        if (fabs(sn - s) < 1e-14 * (1 + fabs(s))) return sn;
        s = sn;
    }
    return s;
}

int bl_profile_s_at_y(const bl_profile *p, double y, int top, double *s_out)
{
    int found = 0;
    double best_s = 0, best_z = 0;
    for (int i = 0; i + 1 < p->n; i++) {
        double fa = p->y[i] - y, fb = p->y[i + 1] - y;
        if (fa == 0 && i > 0) continue;          /* counted as the previous interval's end */
        if (fa * fb > 0) continue;
        double s = fa == 0 ? p->s[i] : fb == 0 ? p->s[i + 1]
                                               : solve_y(p, y, p->s[i], p->s[i + 1], fa);
        double z = bl_spline_eval(&p->sz, s, NULL, NULL);
        if (!found || (top ? z > best_z : z < best_z)) {
            best_s = s;
            best_z = z;
            found = 1;
        }
    }
    if (!found) return BL_EINVAL;
    *s_out = best_s;
    return BL_OK;
}

int bl_profile_z_at_y(const bl_profile *p, double y, int top, double *z, double *dzdy,
                      double *d2zdy2)
{
    double s;
    if (bl_profile_s_at_y(p, y, top, &s)) return BL_EINVAL;
    double dy, dz, d2y, d2z, zz;
    bl_profile_eval(p, s, NULL, &zz, &dy, &dz, &d2y, &d2z);
    if (z) *z = zz;
    if (dzdy) *dzdy = dz / dy;
    if (d2zdy2) *d2zdy2 = (d2z * dy - dz * d2y) / (dy * dy * dy);
    return BL_OK;
}

int bl_profile_rotate(bl_profile *p, double angle, double y0, double z0)
{
    double c = cos(angle), sn = sin(angle);
    for (int i = 0; i < p->n; i++) {
        double dy = p->y[i] - y0, dz = p->z[i] - z0;
        p->y[i] = y0 + c * dy - sn * dz;
        p->z[i] = z0 + sn * dy + c * dz;
    }
    return refit(p);
}

int bl_profile_shift(bl_profile *p, double dy, double dz)
{
    for (int i = 0; i < p->n; i++) {
        p->y[i] += dy;
        p->z[i] += dz;
    }
    return refit(p);
}
