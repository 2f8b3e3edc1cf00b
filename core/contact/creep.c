/*
 * creep.c -- tangential creep forces and spin moment of a Hertzian contact: Kalker's linear
 * theory, its saturation by Johnson-Vermeulen and by Shen-Hedrick-Elkins, and dispatch to
 * FASTSIM (fastsim.c).
 *
 * Linear theory (Kalker 1967/1990), c = sqrt(a b), forces on the wheel:
 *     Fx = -G c^2 C11 xi,
 *     Fy = -G c^2 C22 eta - G c^3 C23 phi,
 *     Mz =  G c^3 C23 eta - G c^4 C33 phi.
 * Saturation with u = |F_lin| / (mu N):
 *     F / (mu N) = u - u^2/3 + u^3/27  for u < 3,   1 otherwise,
 * the cubic of Johnson & Vermeulen (1964, "Contact of nonspherical elastic bodies
 * transmitting tangential forces", J. Appl. Mech. 31) written in the linear force.
 *   - "johnson_vermeulen": u from the creepage force of (xi, eta) only (their theory has no
 *     spin); Fx, Fy are scaled by F/|F_lin|, the linear Mz likewise.
 *   - "shen_hedrick_elkins" (Shen, Hedrick & Elkins 1983, "A comparison of alternative creep
 *     force models for rail vehicle dynamic analysis", VSD 12 suppl.): u from the linear
 *     force including the spin term of Fy; Fx, Fy and Mz scaled by the same ratio.
 */
#include <math.h>
#include <string.h>

#include "contact.h"

const char *const bl_creep_method_names[] = {"linear", "johnson_vermeulen",
                                             "shen_hedrick_elkins", "fastsim", NULL};

const char *bl_creep_method_name(int method)
{
    if (method < 0 || method > BL_CREEP_FASTSIM) return "?";
    return bl_creep_method_names[method];
}

int bl_creep_method(const char *name)
{
    for (int i = 0; bl_creep_method_names[i]; i++)
        if (strcmp(name, bl_creep_method_names[i]) == 0) return i;
    return -1;
}

void bl_creep_defaults(bl_creep_input *in)
{
    memset(in, 0, sizeof *in);
    in->mu = 0.3;
    in->G = 8.1e10;
    in->nu = 0.28;
    in->nx = 20;
    in->ny = 20;
    in->parabolic = 1;
}

static int validate(bl_ctx *ctx, const bl_creep_input *in)
{
    struct { const char *name; double v; int strict; } f[] = {
        {"a", in->a, 1}, {"b", in->b, 1}, {"G", in->G, 1}, {"N", in->N, 0}, {"mu", in->mu, 0},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        int ok = isfinite(f[i].v) && (f[i].strict ? f[i].v > 0 : f[i].v >= 0);
        if (!ok)
            return bl_ctx_error(ctx, BL_EINVAL, "creep: %s must be %s and finite, got %g",
                                f[i].name, f[i].strict ? "> 0" : ">= 0", f[i].v);
    }
    if (!isfinite(in->xi) || !isfinite(in->eta) || !isfinite(in->phi))
        return bl_ctx_error(ctx, BL_EINVAL, "creep: creepages must be finite, got xi=%g "
                            "eta=%g phi=%g", in->xi, in->eta, in->phi);
    return BL_OK;
}

/* Cubic saturation factor F/(mu N) as a function of u = |F_lin|/(mu N). */
static double jv_cubic(double u)
{
    return u < 3.0 ? u - u * u / 3.0 + u * u * u / 27.0 : 1.0;
}

static void saturate(const bl_creep_input *in, double fx, double fy, double fref,
                     double mz, bl_creep_output *out)
{
    double muN = in->mu * in->N;
    double s = 0.0;
    if (fref > 0 && muN > 0) s = muN * jv_cubic(fref / muN) / fref;
    out->Fx = s * fx;
    out->Fy = s * fy;
    out->Mz = s * mz;
}

int bl_creep_forces(bl_ctx *ctx, int method, const bl_creep_input *in, bl_creep_output *out)
{
    int st = validate(ctx, in);
    if (st) return st;
    out->Fx = out->Fy = out->Mz = 0;
    out->adhesion = -1;
    bl_kalker k;
    st = bl_kalker_coeffs(ctx, in->a / in->b, in->nu, &k);
    if (st) return st;
    if (method == BL_CREEP_FASTSIM) {
        if (in->N == 0 || in->mu == 0) {
            out->adhesion = 0;
            return BL_OK;
        }
        return bl_fastsim(ctx, in, &k, out);
    }
    double c2 = in->a * in->b, c = sqrt(c2), G = in->G;
    double fx = -G * c2 * k.C11 * in->xi;
    double fy_c = -G * c2 * k.C22 * in->eta;
    double fy_s = -G * c2 * c * k.C23 * in->phi;
    double mz = G * c2 * c * k.C23 * in->eta - G * c2 * c2 * k.C33 * in->phi;
    switch (method) {
    case BL_CREEP_LINEAR:
        out->Fx = fx;
        out->Fy = fy_c + fy_s;
        out->Mz = mz;
        return BL_OK;
    case BL_CREEP_JV:
        saturate(in, fx, fy_c, hypot(fx, fy_c), mz, out);
        return BL_OK;
    case BL_CREEP_SHE:
        saturate(in, fx, fy_c + fy_s, hypot(fx, fy_c + fy_s), mz, out);
        return BL_OK;
    default:
        return bl_ctx_error(ctx, BL_EINVAL, "creep: unknown method %d", method);
    }
}
