/*
 * hex8.c -- 8-node isoparametric hexahedron (CalculiX/Abaqus C3D8 node order), isotropic
 * linear elasticity: stiffness, consistent mass, volume, Gauss-point strains/stresses and
 * their extrapolation to the nodes.
 *
 * Variants (docs/theory/elements.md):
 *   BL_HEX_FULL             full 2x2x2 Gauss integration of B^T D B (= CalculiX C3D8;
 *                           Cook et al., "Concepts and Applications of FEA", §6.3-6.5).
 *   BL_HEX_INCOMPATIBLE     Wilson's incompatible modes (Wilson, Taylor, Doherty, Ghaboussi
 *                           1973): 9 internal DOF a (3 bubble functions P = 1-xi^2, 1-eta^2,
 *                           1-zeta^2 per displacement component), their natural derivatives
 *                           mapped with the inverse Jacobian at the element CENTRE and
 *                           integrated with det J(xi) at the 2x2x2 Gauss points.  This is
 *                           exactly what CalculiX 2.20 does for C3D8I (O.-E. Bernhardi's
 *                           shape8hu.f: the incompatible derivatives use xsi0 = J0^-1, the
 *                           integration weight is the Gauss-point det J), verified against
 *                           ccx in tests/c/test_ccx_element.c.  Like Wilson's original
 *                           element it passes the patch test only for parallelepipeds.
 *   BL_HEX_INCOMPATIBLE_TBW Taylor, Beresford, Wilson (1976) correction: the incompatible
 *                           B matrix is additionally scaled by det J0 / det J(xi), so
 *                           integral(B_a dV) = 0 and the patch test is passed on any mesh.
 * The internal DOF are condensed statically: K = Kuu - Kua Kaa^-1 Kau (Wilson et al. 1973).
 * Mass: consistent, rho N^T N det J at 2x2x2 Gauss points (8-node N for every variant: the
 * incompatible modes carry no mass here; CalculiX gives them bubble mass in *FREQUENCY,
 * which a condensed element cannot carry: bl_hex8_matrices_uncondensed returns the 33x33
 * matrices with that mass -- see docs/theory/elements.md).
 *
 * Gauss point order (as CalculiX gauss3d2): g = i + 2 j + 4 k, xi = (2i-1)/sqrt3,
 * eta = (2j-1)/sqrt3, zeta = (2k-1)/sqrt3.  Voigt order xx yy zz xy yz zx, engineering
 * shear strains.
 */
#include <math.h>
#include <string.h>

#include "element.h"

/* natural coordinates of the C3D8 nodes */
static const double NXI[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                 {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

static void gauss_point(int g, double xi[3])
{
    const double a = 1.0 / sqrt(3.0);
    xi[0] = (g & 1) ? a : -a;
    xi[1] = (g & 2) ? a : -a;
    xi[2] = (g & 4) ? a : -a;
}

/* Trilinear shape functions N[8] and natural derivatives dN[8][3] at xi. */
static void shape(const double xi[3], double N[8], double dN[8][3])
{
    for (int a = 0; a < 8; a++) {
        double f0 = 1 + NXI[a][0] * xi[0], f1 = 1 + NXI[a][1] * xi[1];
        double f2 = 1 + NXI[a][2] * xi[2];
        N[a] = f0 * f1 * f2 / 8.0;
        dN[a][0] = NXI[a][0] * f1 * f2 / 8.0;
        dN[a][1] = f0 * NXI[a][1] * f2 / 8.0;
        dN[a][2] = f0 * f1 * NXI[a][2] / 8.0;
    }
}

/* Jacobian J[i][j] = dx_i/dxi_j, its inverse Ji[j][i] = dxi_j/dx_i, determinant. */
static double jacobian(const double X[24], double dN[8][3], double Ji[3][3])
{
    double J[3][3] = {{0}};
    for (int a = 0; a < 8; a++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) J[i][j] += X[3 * a + i] * dN[a][j];
    double c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1];
    double c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2];
    double c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
    double det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
    if (det == 0.0 || !isfinite(det)) return det;
    Ji[0][0] = c00 / det;
    Ji[1][0] = c01 / det;
    Ji[2][0] = c02 / det;
    Ji[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) / det;
    Ji[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) / det;
    Ji[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) / det;
    Ji[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) / det;
    Ji[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) / det;
    Ji[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) / det;
    return det;
}

/* Size scale of the element (half the bounding-box diagonal) for the degeneracy test. */
static double size_scale(const double X[24])
{
    double lo[3], hi[3], d = 0;
    for (int i = 0; i < 3; i++) lo[i] = hi[i] = X[i];
    for (int a = 1; a < 8; a++)
        for (int i = 0; i < 3; i++) {
            if (X[3 * a + i] < lo[i]) lo[i] = X[3 * a + i];
            if (X[3 * a + i] > hi[i]) hi[i] = X[3 * a + i];
        }
    for (int i = 0; i < 3; i++) d += (hi[i] - lo[i]) * (hi[i] - lo[i]);
    return 0.5 * sqrt(d);
}

/* Geometry at the 8 Gauss points: shape functions, global gradients of the 8 nodal
 * functions and (incompatible variants) of the 3 modes P_m = 1 - xi_m^2, det J. */
typedef struct {
    int nf;                 /* 8 (full) or 11 (with the incompatible modes) */
    double N[8][8];         /* N[g][a] */
    double d[8][11][3];     /* d[g][f][i] = d(function f)/dx_i at Gauss point g */
    double detJ[8];
} hexgeo;

/* det J and inverse at xi, with the validity check; g = -1 means the centre. */
static int jac_at(bl_ctx *ctx, const double X[24], double h, int g, const double xi[3],
                  double N[8], double dN[8][3], double Ji[3][3], double *detJ)
{
    shape(xi, N, dN);
    double det = jacobian(X, dN, Ji);
    if (!(det > 1e-12 * h * h * h))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "hex8: %s element: Jacobian determinant %.6g at %s (%.3f, %.3f, "
                            "%.3f) (element size %.3g m; check the C3D8 node order)",
                            det < -1e-12 * h * h * h ? "inverted" : "degenerate", det,
                            g >= 0 ? "Gauss point" : "centre", xi[0], xi[1], xi[2], 2 * h);
    *detJ = det;
    return BL_OK;
}

static int geometry(bl_ctx *ctx, const double X[24], int variant, hexgeo *G)
{
    double xi[3] = {0, 0, 0}, N[8], dN[8][3], Ji[3][3], J0i[3][3], det0 = 0;
    for (int i = 0; i < 24; i++)
        if (!isfinite(X[i]))
            return bl_ctx_error(ctx, BL_EINVAL, "hex8: node %d coordinate %d is not finite",
                                i / 3 + 1, i % 3 + 1);
    double h = size_scale(X);
    int st, inc = variant != BL_HEX_FULL;
    G->nf = inc ? 11 : 8;
    if (inc && (st = jac_at(ctx, X, h, -1, xi, N, dN, J0i, &det0))) return st;
    for (int g = 0; g < 8; g++) {
        gauss_point(g, xi);
        if ((st = jac_at(ctx, X, h, g, xi, G->N[g], dN, Ji, &G->detJ[g]))) return st;
        for (int a = 0; a < 8; a++)
            for (int i = 0; i < 3; i++)
                G->d[g][a][i] = dN[a][0] * Ji[0][i] + dN[a][1] * Ji[1][i] + dN[a][2] * Ji[2][i];
        if (!inc) continue;
        /* natural gradient of P_m is -2 xi_m e_m, mapped with J0^-1 (CalculiX shape8hu);
         * TBW additionally scales by det J0 / det J (Taylor et al. 1976) */
        double sc = variant == BL_HEX_INCOMPATIBLE_TBW ? det0 / G->detJ[g] : 1.0;
        for (int m = 0; m < 3; m++)
            for (int i = 0; i < 3; i++) G->d[g][8 + m][i] = -2.0 * xi[m] * J0i[m][i] * sc;
    }
    return BL_OK;
}

/* Lame constants (and the 6x6 D, Voigt xx yy zz xy yz zx) of an isotropic material. */
static int lame(bl_ctx *ctx, const bl_material *mat, double *lam, double *mu, double D[36])
{
    if (!mat) return bl_ctx_error(ctx, BL_EINVAL, "hex8: missing material");
    double E = mat->E, nu = mat->nu;
    if (!(E > 0) || !(nu > -1.0 && nu < 0.5) || !isfinite(E))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "hex8: material '%s' invalid: E = %g must be > 0 and nu = %g in "
                            "(-1, 0.5)", mat->name, E, nu);
    *lam = E * nu / ((1 + nu) * (1 - 2 * nu));
    *mu = E / (2 * (1 + nu));
    if (D) {
        memset(D, 0, 36 * sizeof(double));
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) D[i * 6 + j] = *lam;
            D[i * 6 + i] = *lam + 2 * *mu;
            D[(i + 3) * 6 + i + 3] = *mu;
        }
    }
    return BL_OK;
}

/* Full (nf*3)^2 stiffness, row-major with leading dimension 33:
 *   K_ab[i][k] = sum_g w [lam da_i db_k + mu (da_k db_i + delta_ik da.db)]
 * (B^T D B written out for isotropic D; the same products as CalculiX e_c3d.f). */
static void stiffness_full(const hexgeo *G, double lam, double mu, double *K)
{
    const int n = G->nf, ld = 33;
    double sd[8][11][3];
    for (int g = 0; g < 8; g++) {   /* gradients scaled by sqrt(det J): w folded in */
        double r = sqrt(G->detJ[g]);
        for (int a = 0; a < n; a++)
            for (int i = 0; i < 3; i++) sd[g][a][i] = G->d[g][a][i] * r;
    }
    for (int a = 0; a < n; a++)
        for (int b = a; b < n; b++) {
            /* H[i][k] = sum_g w da_i db_k */
            double H[3][3] = {{0}};
            for (int g = 0; g < 8; g++) {
                const double *da = sd[g][a], *db = sd[g][b];
                for (int i = 0; i < 3; i++) {
                    H[i][0] += da[i] * db[0];
                    H[i][1] += da[i] * db[1];
                    H[i][2] += da[i] * db[2];
                }
            }
            double tr = mu * (H[0][0] + H[1][1] + H[2][2]);
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++) {
                    double v = lam * H[i][k] + mu * H[k][i] + (i == k ? tr : 0.0);
                    K[(3 * a + i) * ld + 3 * b + k] = v;
                    K[(3 * b + k) * ld + 3 * a + i] = v;
                }
        }
}

/* In-place Cholesky of the 9x9 block at A (leading dimension ld); 0 or -1 if not SPD. */
static int chol9(double *A, int ld)
{
    for (int j = 0; j < 9; j++) {
        double s = A[j * ld + j];
        for (int k = 0; k < j; k++) s -= A[j * ld + k] * A[j * ld + k];
        if (!(s > 0)) return -1;
        A[j * ld + j] = sqrt(s);
        for (int i = j + 1; i < 9; i++) {
            double t = A[i * ld + j];
            for (int k = 0; k < j; k++) t -= A[i * ld + k] * A[j * ld + k];
            A[i * ld + j] = t / A[j * ld + j];
        }
    }
    return 0;
}

/* Solve L L^T x = b for the factor from chol9 (b overwritten). */
static void cholsolve9(const double *L, int ld, double *b)
{
    for (int i = 0; i < 9; i++) {
        for (int k = 0; k < i; k++) b[i] -= L[i * ld + k] * b[k];
        b[i] /= L[i * ld + i];
    }
    for (int i = 8; i >= 0; i--) {
        for (int k = i + 1; k < 9; k++) b[i] -= L[k * ld + i] * b[k];
        b[i] /= L[i * ld + i];
    }
}

/* Validate variant and material, compute the geometry; with K33 != NULL also the full
 * stiffness and the Cholesky factor of Kaa (incompatible variants). */
static int prepare(bl_ctx *ctx, const double X[24], const bl_material *mat, int variant,
                   hexgeo *G, double *K33, double D[36])
{
    double lam = 0, mu = 0;
    int st;
    if (variant != BL_HEX_FULL && variant != BL_HEX_INCOMPATIBLE &&
        variant != BL_HEX_INCOMPATIBLE_TBW)
        return bl_ctx_error(ctx, BL_EINVAL, "hex8: unknown variant %d", variant);
    if ((st = lame(ctx, mat, &lam, &mu, D)) || (st = geometry(ctx, X, variant, G))) return st;
    if (!K33) return BL_OK;
    stiffness_full(G, lam, mu, K33);
    if (G->nf == 11 && chol9(K33 + 24 * 33 + 24, 33))
        return bl_ctx_error(ctx, BL_ESINGULAR,
                            "hex8: incompatible-mode stiffness is not positive definite "
                            "(degenerate element)");
    return BL_OK;
}

static void consistent_mass(const hexgeo *G, double rho, double M[576])
{
    memset(M, 0, 576 * sizeof(double));
    for (int g = 0; g < 8; g++)
        for (int a = 0; a < 8; a++)
            for (int b = 0; b < 8; b++) {
                double m = rho * G->N[g][a] * G->N[g][b] * G->detJ[g];
                for (int c = 0; c < 3; c++) M[(3 * a + c) * 24 + 3 * b + c] += m;
            }
}

int bl_hex8_matrices(bl_ctx *ctx, const double X[24], const bl_material *mat, int variant,
                     double K[576], double M[576])
{
    hexgeo G;
    double K33[33 * 33];
    int st = prepare(ctx, X, mat, variant, &G, K ? K33 : NULL, NULL);
    if (st) return st;
    if (!(mat->rho >= 0))
        return bl_ctx_error(ctx, BL_EINVAL, "hex8: material '%s' density %g must be >= 0",
                            mat->name, mat->rho);
    if (K) {
        for (int i = 0; i < 24; i++)
            for (int j = 0; j < 24; j++) K[i * 24 + j] = K33[i * 33 + j];
        if (G.nf == 11) {
            /* K -= Kua Kaa^-1 Kau = W^T W with W = L^-1 Kau, Kaa = L L^T (static
             * condensation, Wilson et al. 1973) */
            const double *L = K33 + 24 * 33 + 24;
            double W[9 * 24], dinv[9];
            for (int i = 0; i < 9; i++) dinv[i] = 1.0 / L[i * 33 + i];
            for (int i = 0; i < 9; i++)
                for (int j = 0; j < 24; j++) {
                    double b = K33[(24 + i) * 33 + j];
                    for (int k = 0; k < i; k++) b -= L[i * 33 + k] * W[k * 24 + j];
                    W[i * 24 + j] = b * dinv[i];
                }
            for (int i = 0; i < 24; i++)
                for (int j = i; j < 24; j++) {
                    double s = 0;
                    for (int k = 0; k < 9; k++) s += W[k * 24 + i] * W[k * 24 + j];
                    K[i * 24 + j] -= s;
                    K[j * 24 + i] = K[i * 24 + j];
                }
        }
    }
    if (M) consistent_mass(&G, mat->rho, M);
    return BL_OK;
}

int bl_hex8_matrices_uncondensed(bl_ctx *ctx, const double X[24], const bl_material *mat,
                                 int variant, double K[1089], double M[1089])
{
    hexgeo G;
    double lam, mu, xi[3], Nt[11];
    if (variant == BL_HEX_FULL)
        return bl_ctx_error(ctx, BL_EINVAL, "hex8: uncondensed matrices need an "
                            "incompatible-mode variant");
    int st = prepare(ctx, X, mat, variant, &G, NULL, NULL);
    if (st || (st = lame(ctx, mat, &lam, &mu, NULL))) return st;
    if (K) stiffness_full(&G, lam, mu, K);           /* leading dimension 33 */
    if (!M) return BL_OK;
    /* CalculiX shape8humass.f: N_1..8 and the bubbles P_m = 1 - xi_m^2 as mass shapes */
    memset(M, 0, 1089 * sizeof(double));
    for (int g = 0; g < 8; g++) {
        gauss_point(g, xi);
        for (int n = 0; n < 8; n++) Nt[n] = G.N[g][n];
        for (int m = 0; m < 3; m++) Nt[8 + m] = 1.0 - xi[m] * xi[m];
        for (int p = 0; p < 11; p++)
            for (int q = 0; q < 11; q++) {
                double v = mat->rho * Nt[p] * Nt[q] * G.detJ[g];
                for (int c = 0; c < 3; c++) M[(3 * p + c) * 33 + 3 * q + c] += v;
            }
    }
    return BL_OK;
}

int bl_hex8_volume(bl_ctx *ctx, const double X[24], double *vol)
{
    hexgeo G;
    int st = geometry(ctx, X, BL_HEX_FULL, &G);
    if (st) return st;
    double v = 0;
    for (int g = 0; g < 8; g++) v += G.detJ[g];
    *vol = v;
    return BL_OK;
}

int bl_hex8_stress(bl_ctx *ctx, const double X[24], const bl_material *mat, int variant,
                   const double u[24], double eps[48], double sig[48], double xg[24])
{
    hexgeo G;
    double K33[33 * 33], D[36], q[33];
    int st = prepare(ctx, X, mat, variant, &G, variant != BL_HEX_FULL ? K33 : NULL, D);
    if (st) return st;
    memcpy(q, u, 24 * sizeof(double));
    if (G.nf == 11) {
        /* recover the internal modes: a = -Kaa^-1 Kau u */
        for (int i = 0; i < 9; i++) {
            double s = 0;
            for (int j = 0; j < 24; j++) s += K33[(24 + i) * 33 + j] * u[j];
            q[24 + i] = -s;
        }
        cholsolve9(K33 + 24 * 33 + 24, 33, q + 24);
    }
    for (int g = 0; g < 8; g++) {
        double e[6] = {0, 0, 0, 0, 0, 0};
        for (int f = 0; f < G.nf; f++) {
            const double *d = G.d[g][f], *v = q + 3 * f;
            e[0] += d[0] * v[0];
            e[1] += d[1] * v[1];
            e[2] += d[2] * v[2];
            e[3] += d[1] * v[0] + d[0] * v[1];
            e[4] += d[2] * v[1] + d[1] * v[2];
            e[5] += d[2] * v[0] + d[0] * v[2];
        }
        if (eps) memcpy(eps + 6 * g, e, sizeof e);
        if (sig)
            for (int r = 0; r < 6; r++) {
                double s = 0;
                for (int k = 0; k < 6; k++) s += D[r * 6 + k] * e[k];
                sig[6 * g + r] = s;
            }
        if (xg)
            for (int i = 0; i < 3; i++) {
                double s = 0;
                for (int a = 0; a < 8; a++) s += G.N[g][a] * X[3 * a + i];
                xg[3 * g + i] = s;
            }
    }
    return BL_OK;
}

void bl_hex8_extrapolate(const double *g, int ncomp, double *out)
{
    /* Trilinear interpolation through the Gauss points (at +-1 in r = sqrt3 * xi)
     * evaluated at the nodes r = sqrt3 * xi_node (Cook et al. §6.10). */
    const double s3 = sqrt(3.0);
    for (int n = 0; n < 8; n++) {
        for (int c = 0; c < ncomp; c++) out[n * ncomp + c] = 0.0;
        for (int q = 0; q < 8; q++) {
            double w = 1.0, t[3] = {(q & 1) ? 1.0 : -1.0, (q & 2) ? 1.0 : -1.0,
                                     (q & 4) ? 1.0 : -1.0};
            for (int k = 0; k < 3; k++) w *= 0.5 * (1.0 + s3 * NXI[n][k] * t[k]);
            for (int c = 0; c < ncomp; c++) out[n * ncomp + c] += w * g[q * ncomp + c];
        }
    }
}

int bl_hex8_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                    double *K, double *M, double *C)
{
    (void)C;
    return bl_hex8_matrices(ctx, X, &m->mat[e->mat], e->variant, K, M);
}

int bl_hex8_element_stress(bl_ctx *ctx, const bl_model *m, const bl_element *e,
                           const double *X, const double *u, double *eps_gp, double *sig_gp,
                           double *eps_n, double *sig_n)
{
    int st = bl_hex8_stress(ctx, X, &m->mat[e->mat], e->variant, u, eps_gp, sig_gp, NULL);
    if (st) return st;
    bl_hex8_extrapolate(sig_gp, 6, sig_n);
    bl_hex8_extrapolate(eps_gp, 6, eps_n);
    return BL_OK;
}
