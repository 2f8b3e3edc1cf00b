/*
 * contact_geometry.c -- rigid wheelset/track contact geometry (see contact_geometry.h).
 *
 * Method (the "rigid contact" geometry of vehicle-dynamics preprocessors, e.g. Polach,
 * "Wheel/rail contact geometry parameters", and EN 15302): both profiles are sampled into
 * envelope tables (rail: upper envelope, wheel: lower envelope, cubic Hermite between
 * samples).  For a trial roll phi the axle height z makes the right wheel touch
 * (min gap = 0); phi is then found by a bracketed secant iteration so that the left wheel
 * touches too.  The vertical gap at a wheel profile point is measured at the lowest point of
 * that wheel circle; with yaw psi the circle's lowest point relative to the sloped rail
 * moves by the rolling angle theta with tan(theta) ~ z_r' sin(psi)/cos(phi), found by a
 * fixed-point iteration (the classical yaw correction of the contact point, second order
 * in psi).  The minimum over the sampled profile is refined by golden-section search.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "contact_geometry.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct envtab {
    double y0, h;
    int n;
    double *z, *dz;
    unsigned char *ok;
} envtab;

struct bl_geometry {
    bl_ctx *ctx;
    bl_geom_params p;
    bl_profile *rail, *wheel;      /* owned copies (rail canted) */
    envtab er, ew;
    double YR, YW;                 /* profile origins in track Y (right side) */
    double wy0, wy1, ry0, ry1;     /* lateral extents */
    double ytip;                   /* wheel profile position of the flange tip (lowest) */
};

void bl_geom_params_default(bl_geom_params *p)
{
    memset(p, 0, sizeof *p);
    p->gauge = 1.435;
    p->gauge_height = 0.014;
    p->flange_back = 1.360;
    p->fb_pos = -0.070;
    p->r0 = 0.46;
    p->cant = 0.0;
    p->step = 1e-4;
}

static void env_free(bl_ctx *ctx, envtab *e)
{
    bl_free(ctx, e->z);
    bl_free(ctx, e->dz);
    bl_free(ctx, e->ok);
    memset(e, 0, sizeof *e);
}

static int env_build(bl_ctx *ctx, envtab *e, const bl_profile *p, int top, double h)
{
    double y0, y1;
    bl_profile_yrange(p, &y0, &y1);
    e->y0 = y0;
    e->h = h;
    e->n = (int)floor((y1 - y0) / h) + 1;
    e->z = bl_malloc(ctx, (size_t)e->n * sizeof(double));
    e->dz = bl_malloc(ctx, (size_t)e->n * sizeof(double));
    e->ok = bl_calloc(ctx, (size_t)e->n, 1);
    if (!e->z || !e->dz || !e->ok) return BL_ENOMEM;
    for (int i = 0; i < e->n; i++) {
        double z, d;
        if (bl_profile_z_at_y(p, y0 + i * h, top, &z, &d, NULL) == 0 && isfinite(d)) {
            e->z[i] = z;
            e->dz[i] = d;
            e->ok[i] = 1;
        }
    }
    return BL_OK;
}

/* Envelope value and slope at y; returns 0 when y is outside or between invalid samples. */
static int env_eval(const envtab *e, double y, double *z, double *dz)
{
    double t = (y - e->y0) / e->h;
    int i = (int)floor(t);
    if (i < 0 || i >= e->n - 1 || !e->ok[i] || !e->ok[i + 1]) return 0;
    t -= i;
    double z0 = e->z[i], z1 = e->z[i + 1], m0 = e->dz[i] * e->h, m1 = e->dz[i + 1] * e->h;
    if (fabs(e->dz[i]) > 20 || fabs(e->dz[i + 1]) > 20) {   /* steep: linear, no overshoot */
        *z = z0 + t * (z1 - z0);
        if (dz) *dz = (z1 - z0) / e->h;
        return 1;
    }
    double t2 = t * t, t3 = t2 * t;
    *z = (2 * t3 - 3 * t2 + 1) * z0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * z1 +
         (t3 - t2) * m1;
    if (dz)
        *dz = ((6 * t2 - 6 * t) * z0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * z1 +
               (3 * t2 - 2 * t) * m1) / e->h;
    return 1;
}

/* Side state: shift u towards this side's field, roll phi (raises this side), axle
 * height z, yaw psi (mirrored per side). */
typedef struct side_state { double u, phi, z, psi; } side_state;

/* Vertical gap of the wheel circle point at rolling angle th (profile position yw,
 * radius r, lateral Yw in the wheelset frame); 0 if the rail is absent there. */
static int gap_theta(const bl_geometry *g, const side_state *s, double r, double Yw,
                     double th, double *gap, double *yr)
{
    double cp = cos(s->phi), sp = sin(s->phi);
    double x = r * sin(th), Zp = -r * cos(th);
    double Y = Yw * cp - Zp * sp;
    double Yt = s->u + x * sin(s->psi) + Y * cos(s->psi), zr;
    *yr = Yt - g->YR;
    if (!env_eval(&g->er, *yr, &zr, NULL)) return 0;
    *gap = s->z + Yw * sp + Zp * cp - zr;
    return 1;
}

/* Vertical gap at wheel profile position yw (minimum over the wheel circle when yawed);
 * fills the rail profile position and the rolling angle of the closest point. */
static int gap_at(const bl_geometry *g, const side_state *s, double yw, double *gap,
                  double *yr_out, double *th_out)
{
    double zw, yr, best = INFINITY, bth = 0, byr = 0;
    if (!env_eval(&g->ew, yw, &zw, NULL)) return 0;
    double r = g->p.r0 - zw, Yw = g->YW + yw;
    if (s->psi == 0) {
        if (!gap_theta(g, s, r, Yw, 0.0, gap, &yr)) return 0;
        if (yr_out) *yr_out = yr;
        if (th_out) *th_out = 0;
        return 1;
    }
    /* yawed: the closest point of the circle leads or lags; scan |theta| <= 0.3 rad
     * (leads up to ~0.14 m), then golden-section refinement */
    const int nth = 21;
    for (int k = 0; k < nth; k++) {
        double th = -0.3 + 0.6 * k / (nth - 1), gp;
        if (gap_theta(g, s, r, Yw, th, &gp, &yr) && gp < best) best = gp, bth = th, byr = yr;
    }
    if (!isfinite(best)) return 0;
    double a = bth - 0.03, b = bth + 0.03, gr = 0.5 * (sqrt(5.0) - 1);
    for (int it = 0; it < 22; it++) {
        double c = b - gr * (b - a), d = a + gr * (b - a), gc = INFINITY, gd = INFINITY;
        gap_theta(g, s, r, Yw, c, &gc, &yr);
        gap_theta(g, s, r, Yw, d, &gd, &yr);
        if (gc < gd) b = d;
        else a = c;
    }
    double th = 0.5 * (a + b), gp;
    if (gap_theta(g, s, r, Yw, th, &gp, &yr) && gp < best) best = gp, bth = th, byr = yr;
    *gap = best;
    if (yr_out) *yr_out = byr;
    if (th_out) *th_out = bth;
    return 1;
}

typedef struct side_min {
    double gap, yw, yr, th;
    int at_edge;
    double gap2, yr2;
} side_min;

/* Minimum gap over the wheel profile: coarse scan with the sampling step, golden-section
 * refinement, and the best separate local minimum (for two-point contact). */
static int side_minimum(const bl_geometry *g, const side_state *s, side_min *m)
{
    double h = g->p.step, best = INFINITY, by = 0, prev2 = INFINITY, prev = INFINITY;
    int n = (int)floor((g->wy1 - g->wy0) / h), bi = -1, first = -1, last = -1;
    double locy[64], locg[64];
    int nloc = 0;
    for (int i = 0; i <= n; i++) {
        double yw = g->wy0 + i * h, gp;
        if (!gap_at(g, s, yw, &gp, NULL, NULL)) { prev2 = prev = INFINITY; continue; }
        if (first < 0) first = i;
        last = i;
        if (gp < best) best = gp, by = yw, bi = i;
        if (prev < prev2 && prev <= gp && nloc < 64) {
            locy[nloc] = yw - h;
            locg[nloc++] = prev;
        }
        prev2 = prev;
        prev = gp;
    }
    if (bi < 0) return BL_EINVAL;
    m->at_edge = bi <= first + 1 || bi >= last - 1;
    double a = by - h, b = by + h, gr = 0.5 * (sqrt(5.0) - 1);
    for (int it = 0; it < 40; it++) {                 /* golden section */
        double c = b - gr * (b - a), d = a + gr * (b - a), gc, gd;
        if (!gap_at(g, s, c, &gc, NULL, NULL)) gc = INFINITY;
        if (!gap_at(g, s, d, &gd, NULL, NULL)) gd = INFINITY;
        if (gc < gd) b = d;
        else a = c;
    }
    m->yw = 0.5 * (a + b);
    if (!gap_at(g, s, m->yw, &m->gap, &m->yr, &m->th)) m->gap = best, m->yw = by,
        gap_at(g, s, by, &m->gap, &m->yr, &m->th);
    m->gap2 = INFINITY;
    m->yr2 = 0;
    for (int k = 0; k < nloc; k++)
        if (fabs(locy[k] - m->yw) > 2e-3 && locg[k] < m->gap2) {
            m->gap2 = locg[k];
            gap_at(g, s, locy[k], &locg[k], &m->yr2, NULL);
        }
    if (isfinite(m->gap2)) m->gap2 -= m->gap;
    return BL_OK;
}

/* Both sides for roll phi: z from the right side, returns the left-side gap in *f. */
static int both(const bl_geometry *g, double y, double yaw, double phi, double *f,
                side_min *R, side_min *L, double *z)
{
    side_state sr = {y, phi, 0, yaw}, sl = {-y, -phi, 0, -yaw};
    if (side_minimum(g, &sr, R)) return BL_EINVAL;
    *z = -R->gap;
    sl.z = *z;
    if (side_minimum(g, &sl, L)) return BL_EINVAL;
    *f = L->gap;
    R->gap = 0;
    return BL_OK;
}

/* The roll that makes both wheels touch: bracketed secant (Illinois). */
static int solve_roll(bl_geometry *g, double y, double yaw, side_min *R, side_min *L,
                      double *phi, double *z)
{
    double a = -0.06, b = 0.06, fa, fb, f;
    if (both(g, y, yaw, a, &fa, R, L, z) || both(g, y, yaw, b, &fb, R, L, z))
        return bl_ctx_error(g->ctx, BL_EINVAL, "contact geometry: wheel and rail do not "
                            "overlap laterally at y = %g m (contact lost / derailment)", y);
    if (fa * fb > 0)
        return bl_ctx_error(g->ctx, BL_EINVAL, "contact geometry: no roll angle in +-0.06 rad "
                            "puts both wheels on the rails at y = %g m", y);
    int side = 0;
    double c = 0;
    for (int it = 0; it < 100; it++) {
        c = (a * fb - b * fa) / (fb - fa);
        both(g, y, yaw, c, &f, R, L, z);
        if (fabs(f) < 1e-12 || fabs(b - a) < 1e-12) break;
        if ((f < 0) == (fa < 0)) {
            a = c, fa = f;
            if (side == -1) fb *= 0.5;
            side = -1;
        } else {
            b = c, fb = f;
            if (side == 1) fa *= 0.5;
            side = 1;
        }
    }
    *phi = c;
    return BL_OK;
}

static void fill_side(const bl_geometry *g, const side_min *m, double u, double phi,
                      double z, bl_geom_side *o)
{
    double zr, dzr, zw;
    o->y_rail = m->yr;
    o->y_wheel = m->yw;
    bl_profile_z_at_y(g->rail, m->yr, 1, &zr, &dzr, NULL);
    o->angle = atan(dzr);
    bl_profile_z_at_y(g->wheel, m->yw, 0, &zw, NULL, NULL);
    o->r = g->p.r0 - zw;
    o->X = o->r * sin(m->th);
    o->Y = g->YR + m->yr;
    o->Z = zr;
    o->gap2 = m->gap2;
    o->y_rail2 = m->yr2;
    o->two_point = isfinite(m->gap2) && m->gap2 < 1e-4;
    (void)u, (void)phi, (void)z;
}

int bl_geometry_eval(bl_geometry *g, double y, double yaw, bl_geom_row *row)
{
    if (!isfinite(y) || !isfinite(yaw) || fabs(yaw) > 0.2)
        return bl_ctx_error(g->ctx, BL_EINVAL, "contact geometry: need finite y and |yaw| "
                            "<= 0.2 rad, got y = %g, yaw = %g", y, yaw);
    side_min R, L;
    double phi = 0, z = 0;
    int st = solve_roll(g, y, yaw, &R, &L, &phi, &z);
    if (st) return st;
    if (R.at_edge || L.at_edge)
        return bl_ctx_error(g->ctx, BL_EINVAL, "contact geometry: contact lost (derailment) at "
                            "y = %g m: the %s contact point reached the end of a profile", y,
                            R.at_edge ? "right" : "left");
    if (R.yw <= g->ytip + 1e-4 || L.yw <= g->ytip + 1e-4)
        return bl_ctx_error(g->ctx, BL_EINVAL, "contact geometry: derailment at y = %g m: the "
                            "%s wheel's contact passed its flange tip (flange climbed the rail)",
                            y, R.yw <= g->ytip + 1e-4 ? "right" : "left");
    memset(row, 0, sizeof *row);
    row->y = y;
    row->yaw = yaw;
    row->roll = phi;
    row->z = z;
    fill_side(g, &R, y, phi, z, &row->right);
    fill_side(g, &L, -y, -phi, z, &row->left);
    row->dr = row->right.r - row->left.r;
    row->conicity = y != 0 ? row->dr / (2 * y) : 0.0;
    return BL_OK;
}

int bl_geometry_conicity(bl_geometry *g, double A, int nt, double *lambda)
{
    if (!(A > 0) || nt < 8)
        return bl_ctx_error(g->ctx, BL_EINVAL, "conicity: amplitude must be > 0 [m]");
    double s = 0;
    for (int k = 0; k < nt; k++) {           /* periodic: trapezoid = spectral accuracy */
        double t = 2 * M_PI * (k + 0.5) / nt;
        bl_geom_row row;
        int st = bl_geometry_eval(g, A * sin(t), 0.0, &row);
        if (st) return st;
        s += 0.5 * row.dr * sin(t);
    }
    *lambda = s * (2 * M_PI / nt) / (M_PI * A);
    return BL_OK;
}

void bl_geometry_free(bl_geometry **pg)
{
    if (!pg || !*pg) return;
    bl_geometry *g = *pg;
    env_free(g->ctx, &g->er);
    env_free(g->ctx, &g->ew);
    bl_profile_free(&g->rail);
    bl_profile_free(&g->wheel);
    bl_free(g->ctx, g);
    *pg = NULL;
}

/* Gauge point of the (canted) rail: on the gauge side (y < y_top), gauge_height below
 * the top; returns its y. */
static int gauge_point(bl_geometry *g, double *ygp)
{
    double y0, y1, ztop = -INFINITY, ytop = 0, z;
    bl_profile_yrange(g->rail, &y0, &y1);
    for (double y = y0; y <= y1; y += 1e-5)
        if (!bl_profile_z_at_y(g->rail, y, 1, &z, NULL, NULL) && z > ztop) ztop = z, ytop = y;
    double target = ztop - g->p.gauge_height, prevz = ztop;
    for (double y = ytop; y >= y0; y -= 1e-5) {
        if (bl_profile_z_at_y(g->rail, y, 1, &z, NULL, NULL)) break;
        if (z <= target) {
            *ygp = y + 1e-5 * (target - z) / (prevz - z);
            return BL_OK;
        }
        prevz = z;
    }
    return bl_ctx_error(g->ctx, BL_EINVAL, "contact geometry: the rail profile '%s' does "
                        "not reach %g m below its top on the gauge side (y < 0)",
                        g->rail->name, g->p.gauge_height);
}

static int copy_profile(bl_ctx *ctx, const bl_profile *p, bl_profile **out)
{
    int st = bl_profile_from_points(ctx, p->n, p->y, p->z, p->smooth, p->kind, p->name, out);
    return st;
}

static int check_params(bl_ctx *ctx, const bl_geom_params *p)
{
    if (!p->wheel || !p->rail)
        return bl_ctx_error(ctx, BL_EINVAL, "contact geometry: need a wheel and a rail profile");
    if (p->wheel->kind == BL_PROFILE_RAIL || p->rail->kind == BL_PROFILE_WHEEL)
        return bl_ctx_error(ctx, BL_EINVAL, "contact geometry: wheel/rail profiles swapped "
                            "('%s' is not a wheel or '%s' is not a rail)", p->wheel->name,
                            p->rail->name);
    if (!(p->gauge > 0.5 && p->flange_back > 0.3 && p->flange_back < p->gauge && p->r0 > 0.1 &&
          p->gauge_height >= 0 && p->step > 0 && p->step <= 1e-3 && fabs(p->cant) < 0.2))
        return bl_ctx_error(ctx, BL_EINVAL, "contact geometry: need gauge > flange_back > 0.3 "
                            "m, r0 > 0.1 m, gauge_height >= 0, 0 < step <= 1e-3 m, |cant| < 0.2");
    return BL_OK;
}

int bl_geometry_new(bl_ctx *ctx, const bl_geom_params *p, bl_geometry **out)
{
    *out = NULL;
    int st = check_params(ctx, p);
    if (st) return st;
    bl_geometry *g = bl_calloc(ctx, 1, sizeof *g);
    if (!g) return BL_ENOMEM;
    g->ctx = ctx;
    g->p = *p;
    st = copy_profile(ctx, p->rail, &g->rail);
    if (!st) st = copy_profile(ctx, p->wheel, &g->wheel);
    if (!st && p->cant != 0) st = bl_profile_rotate(g->rail, atan(p->cant), 0, 0);
    double ygp = 0;
    if (!st) st = gauge_point(g, &ygp);
    if (!st) st = env_build(ctx, &g->er, g->rail, 1, 2.5e-5);
    if (!st) st = env_build(ctx, &g->ew, g->wheel, 0, 2.5e-5);
    if (st) {
        bl_geometry_free(&g);
        return st;
    }
    g->YR = 0.5 * p->gauge - ygp;
    g->YW = 0.5 * p->flange_back - p->fb_pos;
    bl_profile_yrange(g->wheel, &g->wy0, &g->wy1);
    bl_profile_yrange(g->rail, &g->ry0, &g->ry1);
    double zlow = INFINITY;
    g->ytip = g->wy0 - 1;                        /* no flange: never triggers */
    for (int i = 0; i < g->ew.n; i++)
        if (g->ew.ok[i] && g->ew.z[i] < zlow && g->ew.y0 + i * g->ew.h < 0)
            zlow = g->ew.z[i], g->ytip = g->ew.y0 + i * g->ew.h;
    if (g->ytip <= g->wy0 + 1e-3) g->ytip = g->wy0 - 1;   /* lowest at the end: a cone */
    if (g->YW + g->wy1 < g->YR + g->ry0 || g->YW + g->wy0 > g->YR + g->ry1) {
        bl_geometry_free(&g);
        return bl_ctx_error(ctx, BL_EINVAL, "contact geometry: wheel '%s' and rail '%s' do not "
                            "overlap laterally in the nominal position (check gauge, "
                            "flange_back, fb_pos)", p->wheel->name, p->rail->name);
    }
    *out = g;
    return BL_OK;
}
