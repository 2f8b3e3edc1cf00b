/*
 * profile_param.c -- parametric wheel and rail profiles built from straight lines and
 * tangent circular arcs, and profile export.
 *
 * Wheel (coordinates of contact_profile.h: y to the field side, z up, taping line y = 0):
 * conical tread z = gamma y (rolling radius r0 - gamma y), a concave root fillet tangent
 * to the tread and to the flange flank (inclined at the flange angle), a convex tip arc
 * tangent to the flank whose lowest point is the flange height below the taping line and
 * which meets the vertical flange back at y = -flange_thickness.  Tangent circles are
 * found from the signed distances to the two lines (elementary geometry).
 *
 * Rail head: crown arc, shoulder arcs and corner arcs with continuous tangent (each arc
 * continues the tangent angle of the previous one), then vertical sides.  The defaults
 * follow the UIC60 head radii 300 / 80 / 13 mm (EN 13674-1) but the widths are nominal.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic.h"
#include "contact_profile.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct pts {
    bl_ctx *ctx;
    int n, cap;
    double *y, *z;
} pts;

static int push(pts *p, double y, double z)
{
    if (p->n == p->cap) { /* two parallel arrays of one capacity */
        int cy = p->cap, cz = p->cap, st;
        if ((st = bl_grow(p->ctx, (void **)&p->y, &cy, p->n + 1, sizeof(double), "points")) ||
            (st = bl_grow(p->ctx, (void **)&p->z, &cz, p->n + 1, sizeof(double), "points")))
            return st;
        p->cap = cy;
    }
    p->y[p->n] = y;
    p->z[p->n] = z;
    p->n++;
    return BL_OK;
}

/* Points along a segment (excluding its start), about every ds. */
static int line_to(pts *p, double y1, double z1, double ds)
{
    double y0 = p->y[p->n - 1], z0 = p->z[p->n - 1];
    int k = (int)ceil(hypot(y1 - y0, z1 - z0) / ds);
    for (int i = 1; i <= k; i++)
        if (push(p, y0 + (y1 - y0) * i / k, z0 + (z1 - z0) * i / k)) return BL_ENOMEM;
    return BL_OK;
}

/* Arc about (cy, cz) of radius r from angle a0 to a1 (excluding the start). */
static int arc(pts *p, double cy, double cz, double r, double a0, double a1, double ds)
{
    int k = (int)ceil(fabs(a1 - a0) * r / ds);
    if (k < 1) k = 1;
    for (int i = 1; i <= k; i++) {
        double a = a0 + (a1 - a0) * i / k;
        if (push(p, cy + r * cos(a), cz + r * sin(a))) return BL_ENOMEM;
    }
    return BL_OK;
}

void bl_wheel_params_default(bl_wheel_params *w)
{
    w->tread_slope = 1.0 / 40.0;
    w->flange_height = 0.028;
    w->flange_angle = 70.0 * M_PI / 180.0;
    w->root_radius = 0.015;
    w->tip_radius = 0.010;
    w->flange_thickness = 0.070;
    w->field_width = 0.060;
}

static int wheel_check(bl_ctx *ctx, const bl_wheel_params *w)
{
    if (!(w->tread_slope >= 0 && w->tread_slope < 1))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel profile: tread_slope must be in [0, 1)");
    if (!(w->flange_angle > 0.2 && w->flange_angle < 1.5))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel profile: flange_angle must be in "
                            "(0.2, 1.5) rad, got %g", w->flange_angle);
    if (!(w->root_radius > 0 && w->tip_radius > 0 && w->field_width > 0))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel profile: radii and field_width must be > 0");
    if (!(w->flange_height > w->tip_radius))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel profile: flange_height (%g) must exceed "
                            "tip_radius (%g)", w->flange_height, w->tip_radius);
    return BL_OK;
}

int bl_profile_wheel(bl_ctx *ctx, const bl_wheel_params *w, bl_profile **out)
{
    *out = NULL;
    int st = wheel_check(ctx, w);
    if (st) return st;
    double g = w->tread_slope, al = w->flange_angle, rt = w->tip_radius, rr = w->root_radius;
    double cy = -w->flange_thickness + rt, cz = -w->flange_height + rt;   /* tip centre */
    double nfy = sin(al), nfz = -cos(al);               /* flank outward normal */
    double Ty = cy + rt * nfy, Tz = cz + rt * nfz;      /* flank/tip tangent point */
    double q = sqrt(1 + g * g), nty = g / q, ntz = -1 / q;  /* tread outward normal */
    /* fillet centre: n_t.x = rr, n_f.(x - T) = rr */
    double det = nty * nfz - ntz * nfy;
    double r2 = rr + nfy * Ty + nfz * Tz;
    double fy = (rr * nfz - ntz * r2) / det, fz = (nty * r2 - nfy * rr) / det;
    double t1y = fy - rr * nty, t1z = fz - rr * ntz;    /* fillet on tread */
    double t2y = fy - rr * nfy, t2z = fz - rr * nfz;    /* fillet on flank */
    double flank = -(Ty - t2y) * cos(al) - (Tz - t2z) * sin(al);   /* length t2 -> T */
    if (!(t1y < w->field_width && t1y > t2y && flank >= 0))
        return bl_ctx_error(ctx, BL_EINVAL, "wheel profile: root_radius %g and flange "
                            "dimensions are inconsistent (fillet does not fit)", rr);
    pts p = {.ctx = ctx};
    double ds = 2e-4;
    st = push(&p, w->field_width, g * w->field_width);
    if (!st) st = line_to(&p, t1y, t1z, ds);
    double a1 = atan2(t1z - fz, t1y - fy), a2 = atan2(t2z - fz, t2y - fy);
    if (!st) st = arc(&p, fy, fz, rr, a1, a2 + (a2 < a1 ? 2 * M_PI : 0), ds);
    if (!st) st = line_to(&p, Ty, Tz, ds);
    double aT = atan2(nfz, nfy);
    if (!st) st = arc(&p, cy, cz, rt, aT, -M_PI, ds);
    if (!st) st = line_to(&p, cy - rt, 0.005, ds);
    if (!st) {
        char name[128];
        snprintf(name, sizeof name, "parametric wheel (slope %g, flange %g mm, %g deg)", g,
                 w->flange_height * 1e3, al * 180 / M_PI);
        st = bl_profile_from_points(ctx, p.n, p.y, p.z, 0, BL_PROFILE_WHEEL, name, out);
    }
    bl_free(ctx, p.y);
    bl_free(ctx, p.z);
    return st;
}

void bl_rail_params_default(bl_rail_params *r)
{
    r->r_crown = 0.300;
    r->w_crown = 0.010;
    r->r_shoulder = 0.080;
    r->w_shoulder = 0.026;
    r->r_corner = 0.013;
    r->half_width = 0.036;   /* informational: follows from the arcs */
    r->depth = 0.030;
}

/* Half head from the top (y = 0) towards +y; angles are tangent angles below horizontal. */
static int rail_half(pts *p, const bl_rail_params *r, double sgn, double ds)
{
    double th1 = asin(r->w_crown / r->r_crown);
    double s2 = sin(th1) + (r->w_shoulder - r->w_crown) / r->r_shoulder;
    if (!(s2 < 1)) return BL_EINVAL;
    double th2 = asin(s2);
    double radii[3] = {r->r_crown, r->r_shoulder, r->r_corner};
    double a[4] = {0, th1, th2, M_PI / 2};
    for (int k = 0; k < 3; k++) {
        /* centre of the arc: the current point minus R times the outward normal */
        double y0 = p->y[p->n - 1], z0 = p->z[p->n - 1], R = radii[k];
        double cy = y0 - sgn * R * sin(a[k]), cz = z0 - R * cos(a[k]);
        double b0 = M_PI / 2 - a[k], b1 = M_PI / 2 - a[k + 1];
        if (sgn < 0) b0 = M_PI - b0, b1 = M_PI - b1;
        if (arc(p, cy, cz, R, b0, b1, ds)) return BL_ENOMEM;
    }
    return line_to(p, p->y[p->n - 1], -r->depth, ds);
}

int bl_profile_rail(bl_ctx *ctx, const bl_rail_params *r, bl_profile **out)
{
    *out = NULL;
    if (!(r->r_crown > 0 && r->r_shoulder > 0 && r->r_corner > 0 && r->w_crown > 0 &&
          r->w_shoulder > r->w_crown && r->w_crown < r->r_crown && r->depth > 0))
        return bl_ctx_error(ctx, BL_EINVAL, "rail profile: need radii > 0, 0 < w_crown < "
                            "w_shoulder, w_crown < r_crown, depth > 0");
    pts L = {.ctx = ctx}, R = {.ctx = ctx};
    double ds = 2e-4;
    int st = push(&L, 0, 0);
    if (!st) st = push(&R, 0, 0);
    if (!st) st = rail_half(&L, r, -1, ds);
    if (!st) st = rail_half(&R, r, 1, ds);
    if (st == BL_EINVAL)
        st = bl_ctx_error(ctx, BL_EINVAL, "rail profile: shoulder arc cannot reach w_shoulder");
    pts all = {.ctx = ctx};
    for (int i = L.n - 1; i >= 0 && !st; i--) st = push(&all, L.y[i], L.z[i]);
    for (int i = 1; i < R.n && !st; i++) st = push(&all, R.y[i], R.z[i]);
    if (!st)
        st = bl_profile_from_points(ctx, all.n, all.y, all.z, 0, BL_PROFILE_RAIL,
                                    "parametric rail head", out);
    bl_free(ctx, L.y), bl_free(ctx, L.z), bl_free(ctx, R.y), bl_free(ctx, R.z);
    bl_free(ctx, all.y), bl_free(ctx, all.z);
    return st;
}

int bl_profile_write(bl_ctx *ctx, const bl_profile *p, const char *path, double ds,
                     int simpack)
{
    bl_out *o = bl_out_open(ctx, path);
    if (!o) return ctx->status < 0 ? ctx->status : BL_EIO;   /* BL_ENOMEM stays */
    FILE *f = bl_out_file(o);
    if (simpack)
        fprintf(f, "header.begin\n  version = 1\n  type = %d\nheader.end\nspline.begin\n"
                   "  approx.smooth = 0\n  comment = '%s (written by ballast)'\n"
                   "  units.len.f = 1000.\n  units.ang.f = 1.\n  point.begin\n",
                p->kind == BL_PROFILE_WHEEL ? 1 : 0, p->name);
    else
        fprintf(f, "# %s: y z [mm], y to the field side, z up (written by ballast)\n", p->name);
    double s0 = bl_profile_smin(p), s1 = bl_profile_smax(p);
    int n = ds > 0 ? (int)ceil((s1 - s0) / ds) + 1 : p->n;
    for (int i = 0; i < n; i++) {
        double y, z;
        if (ds > 0) bl_profile_eval(p, s0 + (s1 - s0) * i / (n - 1), &y, &z, 0, 0, 0, 0);
        else y = p->y[i], z = p->z[i];
        fprintf(f, "  %.9f %.9f\n", y * 1e3, (simpack ? -z : z) * 1e3);
    }
    if (simpack) fprintf(f, "  point.end\nspline.end\n");
    return bl_out_close(o, 1);
}
