/*
 * beam.c -- 3D two-node Timoshenko beam (12 DOF): stiffness and consistent mass with
 * rotary inertia, in global coordinates.
 *
 * Local DOF order per node: u v w rx ry rz (x along the beam from node 1 to node 2).
 * Bending in the local x-y plane (v, rz) uses Izz and the shear coefficient ky,
 * bending in the local x-z plane (w, ry) uses Iyy and kz.
 *
 * Stiffness: Przemieniecki, "Theory of Matrix Structural Analysis" (1968), eq. 5.116
 * (also Cook, Malkus, Plesha, Witt, "Concepts and Applications of FEA", 4th ed., §2.7),
 * with the shear parameter Phi = 12 E I / (k G A L^2).  It is exact for end-loaded
 * static bending with shear deformation (tip deflection P L^3/(3EI) + P L/(kGA)).
 * k <= 0 is taken as "no shear deformation" (Phi = 0, Euler-Bernoulli).
 *
 * Mass: Przemieniecki eq. 11.41-11.42 (consistent mass of the Timoshenko beam, translational
 * plus rotary-inertia parts, both as functions of Phi); axial rho A L/6 [2 1; 1 2];
 * torsion rho Ip L/6 [2 1; 1 2] with the polar moment Ip = Iyy + Izz (exact kinetic energy
 * of a rigid rotation about the axis for a section whose shear centre is the centroid).
 *
 * Local frame: e1 = (x2 - x1)/L.  If sec->orient is non-zero it lies in the local x-y
 * plane: e3 = e1 x orient / |.|, e2 = e3 x e1.  If it is zero (automatic, the ANSYS
 * BEAM188 convention), local y is horizontal: e2 = Z x e1 / |.| (Z = global z), so that
 * for a beam in the horizontal plane local z is global z and Iyy is the vertical-bending
 * inertia (rail along x: y lateral, z up).  For a vertical beam (|e1 x Z| < 1e-6) local y
 * is global Y.  Global matrices: K = T^T K_l T with T = diag(R, R, R, R), R rows = e1 e2 e3.
 */
#include <math.h>
#include <string.h>

#include "element.h"
#include "vec3.h"

int bl_beam_frame(bl_ctx *ctx, const double x1[3], const double x2[3], const double orient[3],
                  double R[9])
{
    double e1[3], e2[3], e3[3], v[3], L, n;
    for (int i = 0; i < 3; i++) e1[i] = x2[i] - x1[i];
    L = sqrt(bl_dot3(e1, e1));
    if (!(L > 0.0) || !isfinite(L))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "beam: zero or invalid length %g between (%g, %g, %g) and "
                            "(%g, %g, %g)", L, x1[0], x1[1], x1[2], x2[0], x2[1], x2[2]);
    for (int i = 0; i < 3; i++) e1[i] /= L;
    if (orient && (orient[0] != 0.0 || orient[1] != 0.0 || orient[2] != 0.0)) {
        bl_cross3(e1, orient, e3);
        n = sqrt(bl_dot3(e3, e3));
        if (!(n > 1e-9 * sqrt(bl_dot3(orient, orient))))
            return bl_ctx_error(ctx, BL_EINVAL,
                                "beam: orientation vector (%g, %g, %g) is parallel to the "
                                "beam axis (%g, %g, %g)", orient[0], orient[1], orient[2],
                                e1[0], e1[1], e1[2]);
        for (int i = 0; i < 3; i++) e3[i] /= n;
        bl_cross3(e3, e1, e2);
    } else {
        const double Z[3] = {0, 0, 1};
        bl_cross3(Z, e1, v);
        n = sqrt(bl_dot3(v, v));
        if (n < 1e-6) {           /* vertical beam: local y = global Y */
            v[0] = 0; v[1] = 1; v[2] = 0;
            n = 1.0;
        }
        for (int i = 0; i < 3; i++) e2[i] = v[i] / n;
        bl_cross3(e1, e2, e3);
    }
    for (int i = 0; i < 3; i++) {
        R[i] = e1[i];
        R[3 + i] = e2[i];
        R[6 + i] = e3[i];
    }
    return BL_OK;
}

/* Add the 4x4 bending block B (order: trans1 rot1 trans2 rot2) into the 12x12 local matrix
 * at DOF indices t (translation) and r (rotation) of each node. */
static void put_bending(double *A, const double B[16], int t, int r)
{
    const int idx[4] = {t, r, 6 + t, 6 + r};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) A[idx[i] * 12 + idx[j]] += B[i * 4 + j];
}

/* Symmetric 4x4 of the pattern [a b c d; b e -d f; c -d a -b; d f -b e]
 * (Przemieniecki's beam matrices); sgn = -1 flips the translation-rotation coupling
 * for the x-z plane, where a positive ry rotates w negatively. */
static void pattern4(double a, double b, double c, double d, double e, double f, double sgn,
                     double B[16])
{
    b *= sgn;
    d *= sgn;
    const double P[16] = {a, b, c, d, b, e, -d, f, c, -d, a, -b, d, f, -b, e};
    memcpy(B, P, sizeof P);
}

/* Timoshenko bending stiffness (Przemieniecki eq. 5.116) for one plane. */
static void bend_stiff(double EI, double L, double phi, double sgn, double B[16])
{
    double c = EI / ((1.0 + phi) * L * L * L);
    pattern4(12 * c, 6 * L * c, -12 * c, 6 * L * c, (4 + phi) * L * L * c,
             (2 - phi) * L * L * c, sgn, B);
}

/* Timoshenko consistent mass (Przemieniecki eqs. 11.41, 11.42) for one plane:
 * translational inertia rho A and rotary inertia rho I. */
static void bend_mass(double rhoA, double rhoI, double L, double p, double sgn, double B[16])
{
    double q = (1 + p) * (1 + p), mt = rhoA * L / q, mr = rhoI / (q * L), T[16], Rr[16];
    pattern4(mt * (13.0 / 35 + 7.0 / 10 * p + p * p / 3),
             mt * L * (11.0 / 210 + 11.0 / 120 * p + p * p / 24),
             mt * (9.0 / 70 + 3.0 / 10 * p + p * p / 6),
             -mt * L * (13.0 / 420 + 3.0 / 40 * p + p * p / 24),
             mt * L * L * (1.0 / 105 + p / 60 + p * p / 120),
             -mt * L * L * (1.0 / 140 + p / 60 + p * p / 120), sgn, T);
    pattern4(mr * 6.0 / 5, mr * L * (1.0 / 10 - p / 2), -mr * 6.0 / 5, mr * L * (1.0 / 10 - p / 2),
             mr * L * L * (2.0 / 15 + p / 6 + p * p / 3),
             mr * L * L * (-1.0 / 30 - p / 6 + p * p / 6), sgn, Rr);
    for (int i = 0; i < 16; i++) B[i] = T[i] + Rr[i];
}

/* A = T^T A_local T with T = diag(R,R,R,R), in place (12x12). */
static void to_global(double *A, const double R[9])
{
    double tmp[144];
    memset(tmp, 0, sizeof tmp);
    /* tmp = A_local T */
    for (int i = 0; i < 12; i++)
        for (int bj = 0; bj < 4; bj++)
            for (int j = 0; j < 3; j++) {
                double s = 0;
                for (int k = 0; k < 3; k++) s += A[i * 12 + bj * 3 + k] * R[k * 3 + j];
                tmp[i * 12 + bj * 3 + j] = s;
            }
    /* A = T^T tmp */
    for (int bi = 0; bi < 4; bi++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 12; j++) {
                double s = 0;
                for (int k = 0; k < 3; k++) s += R[k * 3 + i] * tmp[(bi * 3 + k) * 12 + j];
                A[(bi * 3 + i) * 12 + j] = s;
            }
}

static int check_props(bl_ctx *ctx, const bl_material *mat, const bl_section *sec)
{
    if (!mat || !sec) return bl_ctx_error(ctx, BL_EINVAL, "beam: missing material or section");
    if (!(mat->E > 0) || !(mat->nu > -1.0 && mat->nu < 0.5) || !(mat->rho >= 0))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "beam: material '%s' invalid (E = %g must be > 0, nu = %g in "
                            "(-1, 0.5), rho = %g >= 0)", mat->name, mat->E, mat->nu, mat->rho);
    if (!(sec->A > 0) || !(sec->Iyy > 0) || !(sec->Izz > 0) || !(sec->J > 0))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "beam: section '%s' invalid (A = %g, Iyy = %g, Izz = %g, J = %g "
                            "must all be > 0)", sec->name, sec->A, sec->Iyy, sec->Izz, sec->J);
    if (!(sec->ky >= 0) || !(sec->kz >= 0))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "beam: section '%s' shear coefficients ky = %g, kz = %g must be "
                            ">= 0 (0 = no shear deformation)", sec->name, sec->ky, sec->kz);
    return BL_OK;
}

int bl_beam_matrices(bl_ctx *ctx, const double x1[3], const double x2[3],
                     const bl_material *mat, const bl_section *sec, double K[144],
                     double M[144])
{
    double R[9], B[16], d[3], L;
    int st = check_props(ctx, mat, sec);
    if (st) return st;
    st = bl_beam_frame(ctx, x1, x2, sec->orient, R);
    if (st) return st;
    for (int i = 0; i < 3; i++) d[i] = x2[i] - x1[i];
    L = sqrt(bl_dot3(d, d));
    double E = mat->E, G = E / (2.0 * (1.0 + mat->nu)), A = sec->A;
    /* Phi_y: bending in x-y (shear along y, Izz); Phi_z: bending in x-z (shear along z, Iyy) */
    double phy = sec->ky > 0 ? 12.0 * E * sec->Izz / (sec->ky * G * A * L * L) : 0.0;
    double phz = sec->kz > 0 ? 12.0 * E * sec->Iyy / (sec->kz * G * A * L * L) : 0.0;
    if (K) {
        memset(K, 0, 144 * sizeof(double));
        double ka = E * A / L, kt = G * sec->J / L;
        K[0] = K[6 * 12 + 6] = ka;
        K[6] = K[6 * 12] = -ka;
        K[3 * 12 + 3] = K[9 * 12 + 9] = kt;
        K[3 * 12 + 9] = K[9 * 12 + 3] = -kt;
        bend_stiff(E * sec->Izz, L, phy, 1.0, B);
        put_bending(K, B, 1, 5);
        bend_stiff(E * sec->Iyy, L, phz, -1.0, B);
        put_bending(K, B, 2, 4);
        to_global(K, R);
    }
    if (M) {
        memset(M, 0, 144 * sizeof(double));
        double rho = mat->rho, ma = rho * A * L / 6.0, mt = rho * (sec->Iyy + sec->Izz) * L / 6.0;
        M[0] = M[6 * 12 + 6] = 2 * ma;
        M[6] = M[6 * 12] = ma;
        M[3 * 12 + 3] = M[9 * 12 + 9] = 2 * mt;
        M[3 * 12 + 9] = M[9 * 12 + 3] = mt;
        bend_mass(rho * A, rho * sec->Izz, L, phy, 1.0, B);
        put_bending(M, B, 1, 5);
        bend_mass(rho * A, rho * sec->Iyy, L, phz, -1.0, B);
        put_bending(M, B, 2, 4);
        to_global(M, R);
    }
    return BL_OK;
}

int bl_beam_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                    double *K, double *M, double *C)
{
    (void)C;
    return bl_beam_matrices(ctx, X, X + 3, &m->mat[e->mat], &m->sec[e->sec], K, M);
}
