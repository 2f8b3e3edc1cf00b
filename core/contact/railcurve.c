/*
 * railcurve.c -- the rail space curve and rail surface from beam nodes with displacements
 * and rotations (contact_ecfa.h).
 *
 * Interpolation: cubic Hermite (Euler-Bernoulli beam shape functions, e.g. Przemieniecki,
 * "Theory of matrix structural analysis", 1968, eq. 5.x; Shabana, "Dynamics of multibody
 * systems", 2005, ch. 6) for the transverse displacements with the nodal rotations as
 * slopes, linear for the axial displacement and twist.  The surface point is linear in the
 * nodal DOF (small-rotation kinematics of the floating-frame rail, seed eqs. 2.3.1-2.3.4),
 * so the generalized forces F . N_k are exactly consistent with the virtual work.  The
 * geometric nodes are whatever x[] the caller gives (they need not be FE nodes; the
 * caller interpolates the FE or modal state onto them).
 */
#include <math.h>
#include <string.h>

#include "contact_ecfa.h"
#include "vec3.h"

int bl_rail_new(bl_ctx *ctx, const bl_profile *profile, int side, double Y0, double Z0,
                int n, const double *x, bl_rail **out)
{
    *out = NULL;
    if (!profile) return bl_ctx_error(ctx, BL_EINVAL, "rail: no profile");
    if (side != 1 && side != -1)
        return bl_ctx_error(ctx, BL_EINVAL, "rail: side must be -1 (the right rail, y < 0) or "
                            "+1 (the left rail, y > 0)");
    if (n < 2) return bl_ctx_error(ctx, BL_EINVAL, "rail: need at least 2 nodes, got %d", n);
    for (int i = 1; i < n; i++)
        if (!(x[i] > x[i - 1]))
            return bl_ctx_error(ctx, BL_EINVAL, "rail: node positions must increase; node %d "
                                "(x = %g) follows x = %g", i + 1, x[i], x[i - 1]);
    bl_rail *r = bl_calloc(ctx, 1, sizeof *r);
    if (!r) return BL_ENOMEM;
    r->ctx = ctx;
    r->profile = profile;
    r->side = side;
    r->Y0 = Y0;
    r->Z0 = Z0;
    r->n = n;
    r->x = bl_malloc(ctx, (size_t)n * sizeof(double));
    r->q = bl_calloc(ctx, 6 * (size_t)n, sizeof(double));
    r->qd = bl_calloc(ctx, 6 * (size_t)n, sizeof(double));
    if (!r->x || !r->q || !r->qd) {
        bl_rail_free(&r);
        return BL_ENOMEM;
    }
    memcpy(r->x, x, (size_t)n * sizeof(double));
    /* sense of the profile parameter: dy/ds at the highest point > 0 means the 2D
     * outward normal is (-z', y') */
    int top = 0;
    for (int i = 1; i < profile->n; i++)
        if (profile->z[i] > profile->z[top]) top = i;
    double dy;
    bl_spline_eval(&profile->sy, profile->s[top], &dy, NULL);
    r->orient = dy > 0 ? 1 : -1;
    /* upper envelope table (0.2 mm) for the cold-start search of ecfa.c */
    double y0, y1;
    bl_profile_yrange(profile, &y0, &y1);
    r->gdy = 2e-4;
    r->gy0 = y0;
    r->ng = (int)((y1 - y0) / r->gdy) + 1;
    r->gs = bl_malloc(ctx, (size_t)r->ng * sizeof(double));
    r->gz = bl_malloc(ctx, (size_t)r->ng * sizeof(double));
    if (!r->gs || !r->gz) {
        bl_rail_free(&r);
        return BL_ENOMEM;
    }
    for (int i = 0; i < r->ng; i++) {
        double yy = y0 + i * r->gdy, sv, zv;
        if (bl_profile_s_at_y(profile, yy, 1, &sv) == 0 &&
            bl_profile_z_at_y(profile, yy, 1, &zv, NULL, NULL) == 0)
            r->gs[i] = sv, r->gz[i] = zv;
        else
            r->gs[i] = NAN, r->gz[i] = NAN;
    }
    *out = r;
    return BL_OK;
}

void bl_rail_free(bl_rail **pr)
{
    if (!pr || !*pr) return;
    bl_rail *r = *pr;
    bl_free(r->ctx, r->x);
    bl_free(r->ctx, r->q);
    bl_free(r->ctx, r->qd);
    bl_free(r->ctx, r->gs);
    bl_free(r->ctx, r->gz);
    bl_free(r->ctx, r);
    *pr = NULL;
}

void bl_rail_set_state(bl_rail *r, const double *q, const double *qd)
{
    memcpy(r->q, q, 6 * (size_t)r->n * sizeof(double));
    if (qd) memcpy(r->qd, qd, 6 * (size_t)r->n * sizeof(double));
    else memset(r->qd, 0, 6 * (size_t)r->n * sizeof(double));
}

/* Hermite functions and derivatives on [0, L] at xi. */
static void hermite(double xi, double L, double H[4], double H1[4], double H2[4])
{
    double x2 = xi * xi, x3 = x2 * xi;
    H[0] = 1 - 3 * x2 + 2 * x3;
    H[1] = L * (xi - 2 * x2 + x3);
    H[2] = 3 * x2 - 2 * x3;
    H[3] = L * (-x2 + x3);
    H1[0] = (-6 * xi + 6 * x2) / L;
    H1[1] = 1 - 4 * xi + 3 * x2;
    H1[2] = (6 * xi - 6 * x2) / L;
    H1[3] = -2 * xi + 3 * x2;
    H2[0] = (-6 + 12 * xi) / (L * L);
    H2[1] = (-4 + 6 * xi) / L;
    H2[2] = (6 - 12 * xi) / (L * L);
    H2[3] = (-2 + 6 * xi) / L;
}

/* The element holding x (x_lo <= x <= x_lo+1; its index, length and local coordinate), or
 * -1 outside the rail. */
static inline int element_at(const bl_rail *r, double x, double *L, double *xi)
{
    if (!(x >= r->x[0] && x <= r->x[r->n - 1])) return -1;
    int lo = 0, hi = r->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->x[mid] <= x) lo = mid;
        else hi = mid;
    }
    *L = r->x[lo + 1] - r->x[lo];
    *xi = (x - r->x[lo]) / *L;
    return lo;
}

int bl_rail_shape_at(const bl_rail *r, double x, bl_rail_shape *sh)
{
    double L, xi, H[4], H1[4], H2[4];
    int lo = element_at(r, x, &L, &xi);
    if (lo < 0) return BL_EINVAL;
    hermite(xi, L, H, H1, H2);
    memset(sh, 0, sizeof *sh);
    sh->e = lo;
    sh->L = L;
    sh->xi = xi;
    /* ux, rx linear */
    sh->w[0][0] = 1 - xi, sh->w[0][6] = xi, sh->dw[0][0] = -1 / L, sh->dw[0][6] = 1 / L;
    sh->w[3][3] = 1 - xi, sh->w[3][9] = xi, sh->dw[3][3] = -1 / L, sh->dw[3][9] = 1 / L;
    /* uy from (uy, rz): DOF 1, 5, 7, 11; uz from (uz, -ry): DOF 2, 4, 8, 10 */
    const int iy[4] = {1, 5, 7, 11}, iz[4] = {2, 4, 8, 10};
    const double sz[4] = {1, -1, 1, -1};
    for (int k = 0; k < 4; k++) {
        sh->w[1][iy[k]] = H[k];
        sh->dw[1][iy[k]] = H1[k];
        sh->d2w[1][iy[k]] = H2[k];
        sh->w[2][iz[k]] = sz[k] * H[k];
        sh->dw[2][iz[k]] = sz[k] * H1[k];
        sh->d2w[2][iz[k]] = sz[k] * H2[k];
        sh->w[5][iy[k]] = H1[k];           /* rz = duy/dx */
        sh->dw[5][iy[k]] = H2[k];
        sh->w[4][iz[k]] = -sz[k] * H1[k];  /* ry = -duz/dx */
        sh->dw[4][iz[k]] = -sz[k] * H2[k];
    }
    return BL_OK;
}

/* Interpolate component c (0..5) of the field (value or derivative table) from q. */
static double interp(const double wrow[12], const double *q, int e)
{
    const double *qe = q + 6 * e;
    double s = 0;
    for (int k = 0; k < 12; k++) s += wrow[k] * qe[k];
    return s;
}

/* The interpolated field at x from the nodal DOF q, the same sums as bl_rail_shape_at's
 * tables times q but over the non-zero entries only (the contact search evaluates the rail
 * surface ~1e5 times a second): u, theta = (rx, ry, rz) = (rx, -duz/dx, duy/dx) and their
 * x-derivatives, u''.  Any output but u, th may be NULL.  BL_EINVAL outside the rail. */
static int rail_fields(const bl_rail *r, const double *q, double x, double u[3], double th[3],
                       double du[3], double dth[3], double ddu[3])
{
    double L, xi, H[4], H1[4], H2[4];
    int lo = element_at(r, x, &L, &xi);
    if (lo < 0) return BL_EINVAL;
    hermite(xi, L, H, H1, H2);
    const double *a = q + 6 * lo, *b = a + 6;
    /* ux and the twist rx linear; uy from (uy, rz) = DOF 1, 5, 7, 11, uz from (uz, -ry) =
     * DOF 2, 4, 8, 10 (beam convention rz = duy/dx, ry = -duz/dx) */
    double y[4] = {a[1], a[5], b[1], b[5]}, z[4] = {a[2], -a[4], b[2], -b[4]};
    double uy = 0, duy = 0, dduy = 0, uz = 0, duz = 0, dduz = 0;
    for (int k = 0; k < 4; k++) {
        uy += H[k] * y[k], duy += H1[k] * y[k], dduy += H2[k] * y[k];
        uz += H[k] * z[k], duz += H1[k] * z[k], dduz += H2[k] * z[k];
    }
    u[0] = (1 - xi) * a[0] + xi * b[0], u[1] = uy, u[2] = uz;
    th[0] = (1 - xi) * a[3] + xi * b[3], th[1] = -duz, th[2] = duy;
    if (du) du[0] = (b[0] - a[0]) / L, du[1] = duy, du[2] = duz;
    if (dth) dth[0] = (b[3] - a[3]) / L, dth[1] = -dduz, dth[2] = dduy;
    if (ddu) ddu[0] = 0, ddu[1] = dduy, ddu[2] = dduz;
    return BL_OK;
}

int bl_rail_surface(const bl_rail *r, double x, double s, double p[3], double rx[3],
                    double rs[3], double rxx[3], double rxs[3], double rss[3])
{
    double u[3], th[3], du[3], dth[3], ddu[3], t[3];
    if (rail_fields(r, r->q, x, u, th, du, dth, ddu)) return BL_EINVAL;
    double yp, zp, dy, dz, d2y, d2z;
    bl_profile_eval(r->profile, s, &yp, &zp, &dy, &dz, &d2y, &d2z);
    double d[3] = {0, r->side * yp, zp}, d1[3] = {0, r->side * dy, dz};
    double d2[3] = {0, r->side * d2y, d2z};
    if (p) {
        bl_cross3(th, d, t);
        p[0] = x + u[0] + t[0];
        p[1] = r->Y0 + d[1] + u[1] + t[1];
        p[2] = r->Z0 + d[2] + u[2] + t[2];
    }
    if (rx) {
        bl_cross3(dth, d, t);
        for (int c = 0; c < 3; c++) rx[c] = (c == 0) + du[c] + t[c];
    }
    if (rs) {
        bl_cross3(th, d1, t);
        for (int c = 0; c < 3; c++) rs[c] = d1[c] + t[c];
    }
    if (rxx) for (int c = 0; c < 3; c++) rxx[c] = ddu[c];   /* theta'' x d neglected */
    if (rxs) bl_cross3(dth, d1, rxs);
    if (rss) {
        bl_cross3(th, d2, t);
        for (int c = 0; c < 3; c++) rss[c] = d2[c] + t[c];
    }
    return BL_OK;
}

int bl_rail_velocity(const bl_rail *r, double x, double s, double v[3], double w[3])
{
    double yp, zp, d[3], t[3], ud[3];
    if (rail_fields(r, r->qd, x, ud, w, NULL, NULL, NULL)) return BL_EINVAL;
    bl_profile_eval(r->profile, s, &yp, &zp, NULL, NULL, NULL, NULL);
    d[0] = 0, d[1] = r->side * yp, d[2] = zp;
    bl_cross3(w, d, t);
    for (int c = 0; c < 3; c++) v[c] = ud[c] + t[c];
    return BL_OK;
}

/* Element generalized force of (F, M) at the profile point s of station x:
 * Qe_k = F . (w_u,k + Theta_k x d) + M . Theta_k, d the profile offset (virtual work). */
static int rail_element_force(const bl_rail *r, double x, double s, const double F[3],
                              const double M[3], double Qe[12], int *elem)
{
    bl_rail_shape sh;
    if (bl_rail_shape_at(r, x, &sh)) return BL_EINVAL;
    double yp, zp;
    bl_profile_eval(r->profile, s, &yp, &zp, NULL, NULL, NULL, NULL);
    double d[3] = {0, r->side * yp, zp};
    for (int k = 0; k < 12; k++) {
        double Th[3] = {sh.w[3][k], sh.w[4][k], sh.w[5][k]}, t[3];
        bl_cross3(Th, d, t);                      /* N_k = w_u,k + Theta_k x d */
        double Nk[3] = {sh.w[0][k] + t[0], sh.w[1][k] + t[1], sh.w[2][k] + t[2]};
        Qe[k] = F[0] * Nk[0] + F[1] * Nk[1] + F[2] * Nk[2] + M[0] * Th[0] + M[1] * Th[1] +
                M[2] * Th[2];
    }
    *elem = sh.e;
    return BL_OK;
}

int bl_rail_generalized(const bl_rail *r, double x, double s, const double F[3],
                        const double M[3], double *Q, int *elem)
{
    double Qe[12];
    int e;
    if (rail_element_force(r, x, s, F, M, Qe, &e)) return BL_EINVAL;
    for (int k = 0; k < 12; k++) Q[6 * e + k] += Qe[k];
    if (elem) *elem = e;
    return BL_OK;
}

void bl_rail_set_modal(bl_rail *r, const double *Phi, int ld, int m, const double *eta,
                       const double *etad)
{
    for (int i = 0; i < 6 * r->n; i++) {
        const double *row = Phi + (size_t)i * ld;
        double q = 0, qd = 0;
        for (int j = 0; j < m; j++) {
            q += row[j] * eta[j];
            if (etad) qd += row[j] * etad[j];
        }
        r->q[i] = q;
        r->qd[i] = qd;
    }
}

int bl_rail_generalized_modal(const bl_rail *r, double x, double s, const double F[3],
                              const double M[3], const double *Phi, int ld, int m,
                              double *Qm)
{
    double Qe[12];
    int e;
    if (rail_element_force(r, x, s, F, M, Qe, &e)) return BL_EINVAL;
    for (int k = 0; k < 12; k++) {
        const double *row = Phi + (size_t)(6 * e + k) * ld;
        for (int j = 0; j < m; j++) Qm[j] += row[j] * Qe[k];
    }
    return BL_OK;
}

int bl_rail_resample(const bl_rail *src, bl_rail *dst)
{
    for (int j = 0; j < dst->n; j++) {
        bl_rail_shape sh;
        if (bl_rail_shape_at(src, dst->x[j], &sh))
            return bl_ctx_error(dst->ctx, BL_EINVAL, "rail resample: node %d (x = %g m) is "
                                "outside the source rail (%g .. %g m)", j + 1, dst->x[j],
                                src->x[0], src->x[src->n - 1]);
        for (int c = 0; c < 6; c++) {
            dst->q[6 * j + c] = interp(sh.w[c], src->q, sh.e);
            dst->qd[6 * j + c] = interp(sh.w[c], src->qd, sh.e);
        }
    }
    return BL_OK;
}

int bl_rail_forces_back(const bl_rail *src, const bl_rail *dst, const double *Qdst,
                        double *Qsrc)
{
    for (int j = 0; j < dst->n; j++) {
        bl_rail_shape sh;
        if (bl_rail_shape_at(src, dst->x[j], &sh))
            return bl_ctx_error(dst->ctx, BL_EINVAL, "rail forces: node %d outside the "
                                "source rail", j + 1);
        for (int k = 0; k < 12; k++) {
            double s = 0;
            for (int c = 0; c < 6; c++) s += sh.w[c][k] * Qdst[6 * j + c];
            Qsrc[6 * sh.e + k] += s;
        }
    }
    return BL_OK;
}
