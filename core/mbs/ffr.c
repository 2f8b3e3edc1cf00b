/*
 * ffr.c -- floating frame of reference (FFR) flexible body: the inertia shape integrals,
 * the configuration-dependent mass matrix, the quadratic velocity (gyroscopic, centrifugal,
 * Coriolis) forces, gravity, modal stiffness/damping and the geometric (centrifugal)
 * stiffening from the reference motion.
 *
 * A point of the body is r = R + A (x + Phi(x) qf) (seed eq. 2.3.3, Shabana, Dynamics of
 * Multibody Systems, 4th ed. 2013, eq. 5.4).  With the velocity coordinates
 * v = (Rdot, wbar, qfdot) its velocity is rdot = L v, L = [I, -A u~, A Phi], u = x + Phi qf,
 * and the mass matrix M = int rho L^T L dV (Shabana eq. 5.33, written in the body-frame
 * angular velocity as in his §5.5 Newton-Euler form) is assembled from the invariants
 *   m, s0 = int rho x, S1 = int rho Phi, J0 = int rho x x^T, P1 = int rho x_a Phi_b,
 *   P2_ab = int rho Phi_a^T Phi_b                             (Shabana eqs. 5.45-5.60)
 * computed once from mass points: lumped nodal masses, quadrature points with weights, or
 * a scalar consistent mass matrix Ms with M_FE = Ms (x) I3 (then int rho f g = f^T Ms g).
 *
 * The quadratic velocity vector is Q_v = -int rho L^T a_v, a_v = A [w x (w x u) + 2 w x udot]
 * (Shabana eq. 5.61 ff.), giving
 *   Q_vR = -A [w x (w x st) + 2 w x (S1 qfdot)],            st = s0 + S1 qf
 *   Q_vw = -[w x (I_ww w) + 2 (w tr V - V^T w)],             V = int rho u (Phi qfdot)^T
 *   Q_vf = -[sum_ab (w w^T - |w|^2 I)_ab T_ba + 2 sum_ab w~_ab P2_ab qfdot]
 * with T_ab,k = int rho u_a Phi_b,k.  Elastic forces -Omega^2 qf - 2 zeta Omega qfdot, and
 * the geometric stiffening K_g(w) qf of Wallrapp (1994) / Schwertassek & Wallrapp, Dynamik
 * flexibler Mehrkoerpersysteme (1999) §6.3: the modal geometric stiffness of the stress
 * state induced by the centrifugal load of the reference rotation, linear in w_a w_b.
 * Without it a linear FFR beam softens under spin (Kane, Ryan & Banerjee 1987).
 *
 * The modal mass block is int rho Phi^T Phi (= I for mass-normalized modes up to the mass
 * model); a fixed-frame body (mbs.c) uses exactly I and reduces to the modal equations.
 */
#include <cblas.h>
#include <math.h>
#include <string.h>

#include "mbs_internal.h"

void bl_ffr_free(bl_ctx *ctx, bl_ffr **pf)
{
    if (!pf || !*pf) return;
    bl_ffr *f = *pf;
    bl_free(ctx, f->omega2);
    bl_free(ctx, f->cdamp);
    bl_free(ctx, f->nx);
    bl_free(ctx, f->nphi);
    bl_free(ctx, f->S1);
    bl_free(ctx, f->P1);
    bl_free(ctx, f->P2);
    bl_free(ctx, f->geo);
    bl_free(ctx, f->work);
    bl_free(ctx, f->amp);
    bl_free(ctx, f);
    *pf = NULL;
}

static int all_finite(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i])) return 0;
    return 1;
}

/* G_ab = B_a^T Ms B_b with B_a = [1 | x_a | phi_a] (np x (n+2)): every invariant at once */
static int mass_integrals(bl_ctx *ctx, bl_ffr *f, const bl_ffr_data *d)
{
    int n = f->n, np = d->npoints, nc = n + 2;
    double *B = bl_calloc(ctx, (size_t)3 * np * nc, sizeof *B);
    double *WB = bl_calloc(ctx, (size_t)3 * np * nc, sizeof *WB);
    double *G = bl_calloc(ctx, (size_t)nc * nc, sizeof *G);
    if (!B || !WB || !G) {
        bl_free(ctx, B), bl_free(ctx, WB), bl_free(ctx, G);
        return BL_ENOMEM;
    }
    for (int a = 0; a < 3; a++) {
        double *Ba = B + (size_t)a * np * nc;
        for (int i = 0; i < np; i++) {
            Ba[(size_t)i * nc] = 1;
            Ba[(size_t)i * nc + 1] = d->px[3 * i + a];
            for (int k = 0; k < n; k++) Ba[(size_t)i * nc + 2 + k] = d->pphi[(size_t)(3 * i + a) * n + k];
        }
        double *Wa = WB + (size_t)a * np * nc;
        if (d->pmassmat)
            cblas_dsymm(CblasRowMajor, CblasLeft, CblasUpper, np, nc, 1.0, d->pmassmat, np, Ba,
                        nc, 0.0, Wa, nc);
        else
            for (int i = 0; i < np; i++)
                for (int c = 0; c < nc; c++)
                    Wa[(size_t)i * nc + c] = d->pmass[i] * Ba[(size_t)i * nc + c];
    }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, nc, nc, np, 1.0,
                        B + (size_t)a * np * nc, nc, WB + (size_t)b * np * nc, nc, 0.0, G, nc);
            /* G[r][c] = sum B_a[.,r] Ms B_b[.,c] */
            if (a == 0 && b == 0) f->m = G[0];
            if (b == 0) f->s0[a] = G[1 * nc + 0];                 /* int x_a */
            if (b == 0)
                for (int k = 0; k < n; k++) f->S1[a * n + k] = G[(2 + k) * nc + 0];
            f->J0[3 * a + b] = G[1 * nc + 1];
            for (int k = 0; k < n; k++) f->P1[(size_t)(3 * a + b) * n + k] = G[1 * nc + 2 + k];
            for (int k = 0; k < n; k++)
                for (int l = 0; l < n; l++)
                    f->P2[((size_t)(3 * a + b) * n + k) * n + l] = G[(2 + k) * nc + 2 + l];
        }
    bl_free(ctx, B), bl_free(ctx, WB), bl_free(ctx, G);
    return 0;
}

static void extent(bl_ffr *f, const bl_ffr_data *d);

static int check_data(bl_ctx *ctx, const bl_ffr_data *d)
{
    int n = d->nmodes;
    if (n < 1) return bl_ctx_error(ctx, BL_EINVAL, "FFR body: nmodes must be >= 1, got %d", n);
    if (!d->omega) return bl_ctx_error(ctx, BL_EINVAL, "FFR body: omega missing");
    for (int k = 0; k < n; k++) {
        if (!isfinite(d->omega[k]) || d->omega[k] < 0)
            return bl_ctx_error(ctx, BL_EINVAL, "FFR body: omega[%d] = %g must be >= 0", k,
                                d->omega[k]);
        if (d->zeta && (!isfinite(d->zeta[k]) || d->zeta[k] < 0))
            return bl_ctx_error(ctx, BL_EINVAL, "FFR body: zeta[%d] = %g must be >= 0", k,
                                d->zeta[k]);
    }
    if (d->npoints < 0 || d->nnodes < 0)
        return bl_ctx_error(ctx, BL_EINVAL, "FFR body: negative point/node count");
    if (d->npoints > 0) {
        if (!d->px || !d->pphi || (!d->pmass && !d->pmassmat))
            return bl_ctx_error(ctx, BL_EINVAL,
                                "FFR body: mass points need positions, shapes and masses");
        size_t np = (size_t)d->npoints;
        if (!all_finite(d->px, 3 * np) || !all_finite(d->pphi, 3 * np * n))
            return bl_ctx_error(ctx, BL_EINVAL, "FFR body: non-finite mass point data");
        if (d->pmass)
            for (size_t i = 0; i < np; i++)
                if (!(d->pmass[i] >= 0))
                    return bl_ctx_error(ctx, BL_EINVAL,
                                        "FFR body: mass of point %zu is %g (must be >= 0)", i,
                                        d->pmass[i]);
        if (!d->pmass && d->pmassmat)
            for (size_t i = 0; i < np; i++)
                for (size_t j = 0; j < i; j++) {
                    double a = d->pmassmat[i * np + j], b = d->pmassmat[j * np + i];
                    if (!isfinite(a) || fabs(a - b) > 1e-10 * (fabs(a) + fabs(b)))
                        return bl_ctx_error(ctx, BL_EINVAL,
                                            "FFR body: mass matrix not symmetric at (%zu,%zu)",
                                            i, j);
                }
    }
    if (d->nnodes > 0 && (!d->nx || !d->nphi))
        return bl_ctx_error(ctx, BL_EINVAL, "FFR body: nodes need positions and shapes");
    if (d->nnodes > 0 && (!all_finite(d->nx, 3 * (size_t)d->nnodes) ||
                          !all_finite(d->nphi, 3 * (size_t)d->nnodes * n)))
        return bl_ctx_error(ctx, BL_EINVAL, "FFR body: non-finite node data");
    return 0;
}

int bl_ffr_new(bl_ctx *ctx, const bl_ffr_data *d, bl_ffr **out)
{
    *out = NULL;
    int st = check_data(ctx, d);
    if (st) return st;
    int n = d->nmodes, nn = d->nnodes;
    bl_ffr *f = bl_calloc(ctx, 1, sizeof *f);
    if (!f) return BL_ENOMEM;
    f->n = n;
    f->nn = nn;
    f->omega2 = bl_calloc(ctx, n, sizeof(double));
    f->cdamp = bl_calloc(ctx, n, sizeof(double));
    f->nx = bl_calloc(ctx, 3 * (size_t)nn + 1, sizeof(double));
    f->nphi = bl_calloc(ctx, 3 * (size_t)nn * n + 1, sizeof(double));
    f->S1 = bl_calloc(ctx, 3 * (size_t)n, sizeof(double));
    f->P1 = bl_calloc(ctx, 9 * (size_t)n, sizeof(double));
    f->work = bl_calloc(ctx, 10 * (size_t)n + 12, sizeof(double));
    f->has_mass = d->npoints > 0;
    f->P2 = f->has_mass ? bl_calloc(ctx, 9 * (size_t)n * n, sizeof(double)) : NULL;
    if (!f->omega2 || !f->cdamp || !f->nx || !f->nphi || !f->S1 || !f->P1 || !f->work ||
        (f->has_mass && !f->P2)) {
        bl_ffr_free(ctx, &f);
        return BL_ENOMEM;
    }
    for (int k = 0; k < n; k++) {
        f->omega2[k] = d->omega[k] * d->omega[k];
        f->cdamp[k] = 2 * (d->zeta ? d->zeta[k] : 0) * d->omega[k];
    }
    if (nn) {
        memcpy(f->nx, d->nx, 3 * (size_t)nn * sizeof(double));
        memcpy(f->nphi, d->nphi, 3 * (size_t)nn * n * sizeof(double));
    }
    for (int c = 0; c < 6; c++)
        if (d->geo[c]) f->has_geo = 1;
    if (f->has_geo) {
        f->geo = bl_calloc(ctx, 6 * (size_t)n * n, sizeof(double));
        if (!f->geo) {
            bl_ffr_free(ctx, &f);
            return BL_ENOMEM;
        }
        for (int c = 0; c < 6; c++)
            if (d->geo[c]) {
                if (!all_finite(d->geo[c], (size_t)n * n)) {
                    bl_ffr_free(ctx, &f);
                    return bl_ctx_error(ctx, BL_EINVAL, "FFR body: non-finite geo[%d]", c);
                }
                memcpy(f->geo + (size_t)c * n * n, d->geo[c], (size_t)n * n * sizeof(double));
            }
    }
    if (!(f->amp = bl_calloc(ctx, n, sizeof(double)))) {
        bl_ffr_free(ctx, &f);
        return BL_ENOMEM;
    }
    extent(f, d);
    if (f->has_mass && (st = mass_integrals(ctx, f, d))) {
        bl_ffr_free(ctx, &f);
        return st;
    }
    if (f->has_mass && !(f->m > 0)) {
        bl_ffr_free(ctx, &f);
        return bl_ctx_error(ctx, BL_ESINGULAR, "FFR body: total mass of the mass points is %g",
                            0.0);
    }
    *out = f;
    return 0;
}

/* size of the body and the largest shape value of each mode (divergence check in mbs.c) */
static void extent(bl_ffr *f, const bl_ffr_data *d)
{
    int n = f->n;
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int set = 0; set < 2; set++) {
        int np = set ? d->nnodes : d->npoints;
        const double *x = set ? d->nx : d->px, *ph = set ? d->nphi : d->pphi;
        for (int i = 0; i < np; i++)
            for (int a = 0; a < 3; a++) {
                lo[a] = fmin(lo[a], x[3 * i + a]), hi[a] = fmax(hi[a], x[3 * i + a]);
                for (int k = 0; k < n; k++)
                    f->amp[k] = fmax(f->amp[k], fabs(ph[(size_t)(3 * i + a) * n + k]));
            }
    }
    f->size = 1e-3;
    for (int a = 0; a < 3; a++)
        if (hi[a] > lo[a]) f->size = fmax(f->size, hi[a] - lo[a]);
}

/* T_ab,k = P1_ab,k + sum_j qf_j P2_ab,jk (= int rho u_a Phi_b,k) into work */
static void compute_T(const bl_ffr *f, const double *qf)
{
    int n = f->n;
    double *T = f->work;
    for (int ab = 0; ab < 9; ab++) {
        double *Tab = T + (size_t)ab * n;
        memcpy(Tab, f->P1 + (size_t)ab * n, n * sizeof(double));
        cblas_dgemv(CblasRowMajor, CblasTrans, n, n, 1.0, f->P2 + (size_t)ab * n * n, n, qf, 1,
                    1.0, Tab, 1);
    }
}

int bl_ffr_mass(const bl_ffr *f, const double *qf, double A[9], double *M, int ld)
{
    int n = f->n;
    compute_T(f, qf);
    const double *T = f->work;
    double *Ith = f->work + 9 * (size_t)n, *st = Ith + 9;
    /* st = s0 + S1 qf; J2_ab = int u_a u_b = J0_ab + P1_ba.qf + T_ab.qf */
    double J2[9];
    for (int a = 0; a < 3; a++) {
        st[a] = f->s0[a];
        for (int k = 0; k < n; k++) st[a] += f->S1[a * n + k] * qf[k];
    }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double s = f->J0[3 * a + b];
            const double *p1 = f->P1 + (size_t)(3 * b + a) * n, *t = T + (size_t)(3 * a + b) * n;
            for (int k = 0; k < n; k++) s += (p1[k] + t[k]) * qf[k];
            J2[3 * a + b] = s;
        }
    double tr = J2[0] + J2[4] + J2[8];
    for (int i = 0; i < 9; i++) Ith[i] = (i % 4 == 0 ? tr : 0) - 0.5 * (J2[i] + J2[3 * (i % 3) + i / 3]);
    for (int i = 0; i < ld * ld; i++) M[i] = 0;
    /* M_RR = m I */
    for (int a = 0; a < 3; a++) M[a * ld + a] = f->m;
    /* M_Rw = -A st~ */
    double sk[9] = { 0, -st[2], st[1], st[2], 0, -st[0], -st[1], st[0], 0 };
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double s = 0;
            for (int c = 0; c < 3; c++) s -= A[3 * a + c] * sk[3 * c + b];
            M[a * ld + 3 + b] = M[(3 + b) * ld + a] = s;
            M[(3 + a) * ld + 3 + b] = Ith[3 * a + b];
        }
    /* M_Rf = A S1; M_wf col k = int u x Phi_k = eps_cab T_ab,k */
    for (int k = 0; k < n; k++) {
        for (int a = 0; a < 3; a++) {
            double s = 0;
            for (int c = 0; c < 3; c++) s += A[3 * a + c] * f->S1[c * n + k];
            M[a * ld + 6 + k] = M[(6 + k) * ld + a] = s;
        }
        double w0 = T[(size_t)(3 * 1 + 2) * n + k] - T[(size_t)(3 * 2 + 1) * n + k];
        double w1 = T[(size_t)(3 * 2 + 0) * n + k] - T[(size_t)(3 * 0 + 2) * n + k];
        double w2 = T[(size_t)(3 * 0 + 1) * n + k] - T[(size_t)(3 * 1 + 0) * n + k];
        M[3 * ld + 6 + k] = M[(6 + k) * ld + 3] = w0;
        M[4 * ld + 6 + k] = M[(6 + k) * ld + 4] = w1;
        M[5 * ld + 6 + k] = M[(6 + k) * ld + 5] = w2;
    }
    /* M_ff = sum_a P2_aa */
    for (int k = 0; k < n; k++)
        for (int l = 0; l < n; l++) {
            size_t o = (size_t)k * n + l;
            M[(6 + k) * ld + 6 + l] = f->P2[0 * (size_t)n * n + o] + f->P2[4 * (size_t)n * n + o] +
                                      f->P2[8 * (size_t)n * n + o];
        }
    return 0;
}

/* K_g qf for the centrifugal load cases (geo: xx yy zz xy yz zx), subtracted from Qf */
static void geo_force(const bl_ffr *f, const double w[3], const double *qf, double *Qf)
{
    int n = f->n;
    double c[6] = { w[0] * w[0], w[1] * w[1], w[2] * w[2], 2 * w[0] * w[1], 2 * w[1] * w[2],
                    2 * w[2] * w[0] };
    for (int j = 0; j < 6; j++)
        if (c[j] != 0)
            cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, -c[j], f->geo + (size_t)j * n * n, n,
                        qf, 1, 1.0, Qf, 1);
}

void bl_ffr_forces(const bl_ffr *f, const double A[9], const double *qf, const double *qfd,
                    const double w[3], const double g[3], int geo_on, double *Q)
{
    int n = f->n;
    const double *T = f->work, *Ith = f->work + 9 * (size_t)n, *st = Ith + 9;
    double *Qf = Q + 6;
    /* velocity moments: vs = S1 qfd, V_ab = T_ab . qfd */
    double vs[3] = { 0, 0, 0 }, V[9];
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < n; k++) vs[a] += f->S1[a * n + k] * qfd[k];
    for (int ab = 0; ab < 9; ab++) {
        double s = 0;
        for (int k = 0; k < n; k++) s += T[(size_t)ab * n + k] * qfd[k];
        V[ab] = s;
    }
    /* Q_vR = -A [w x (w x st) + 2 w x vs] */
    double t1[3], t2[3], t3[3], h[3];
    bl_cross3(w, st, t1);
    bl_cross3(w, t1, t2);
    bl_cross3(w, vs, t3);
    for (int a = 0; a < 3; a++) t2[a] += 2 * t3[a];
    bl_mat3_vec(A, t2, t3);
    for (int a = 0; a < 3; a++) Q[a] -= t3[a];
    /* Q_vw = -[w x (I w) + 2 (w tr V - V^T w)] */
    bl_mat3_vec(Ith, w, h);
    bl_cross3(w, h, t1);
    double trV = V[0] + V[4] + V[8];
    for (int b = 0; b < 3; b++) {
        double vtw = V[0 * 3 + b] * w[0] + V[1 * 3 + b] * w[1] + V[2 * 3 + b] * w[2];
        Q[3 + b] -= t1[b] + 2 * (w[b] * trV - vtw);
    }
    /* Q_vf_k = -[sum_ab O2_ab T_ba,k + 2 sum_ab W_ab (P2_ab qfd)_k] */
    double ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    double W[9] = { 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0 };
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double o2 = w[a] * w[b] - (a == b ? ww : 0);
            if (o2 != 0) cblas_daxpy(n, -o2, T + (size_t)(3 * b + a) * n, 1, Qf, 1);
            if (W[3 * a + b] != 0)
                cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, -2 * W[3 * a + b],
                            f->P2 + (size_t)(3 * a + b) * n * n, n, qfd, 1, 1.0, Qf, 1);
        }
    /* gravity: Q_R = m g, Q_w = st x (A^T g), Q_f = S1^T A^T g */
    if (g[0] != 0 || g[1] != 0 || g[2] != 0) {
        double gb[3];
        bl_mat3t_vec(A, g, gb);
        for (int a = 0; a < 3; a++) Q[a] += f->m * g[a];
        bl_cross3(st, gb, t1);
        for (int a = 0; a < 3; a++) Q[3 + a] += t1[a];
        for (int k = 0; k < n; k++)
            Qf[k] += f->S1[k] * gb[0] + f->S1[n + k] * gb[1] + f->S1[2 * n + k] * gb[2];
    }
    for (int k = 0; k < n; k++) Qf[k] -= f->omega2[k] * qf[k] + f->cdamp[k] * qfd[k];
    if (geo_on && f->has_geo) geo_force(f, w, qf, Qf);
}

void bl_ffr_point(const bl_ffr *f, int node, const double *qf, const double pt[3],
                   double sbar[3], double *phi3)
{
    int n = f->n;
    if (node < 0) {
        memcpy(sbar, pt, 3 * sizeof(double));
        if (phi3) memset(phi3, 0, 3 * (size_t)n * sizeof(double));
        return;
    }
    const double *ph = f->nphi + 3 * (size_t)node * n;
    for (int a = 0; a < 3; a++) {
        double s = f->nx[3 * node + a];
        for (int k = 0; k < n; k++) s += ph[a * n + k] * qf[k];
        sbar[a] = s;
    }
    if (phi3) memcpy(phi3, ph, 3 * (size_t)n * sizeof(double));
}

void bl_ffr_data_release(bl_ctx *ctx, bl_ffr_data *d)
{
    bl_free(ctx, (void *)d->omega);
    bl_free(ctx, (void *)d->zeta);
    bl_free(ctx, (void *)d->nx);
    bl_free(ctx, (void *)d->nphi);
    d->omega = d->zeta = d->nx = d->nphi = NULL;
    d->nnodes = 0;
}
