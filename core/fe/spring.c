/*
 * spring.c -- linear spring-damper (ANSYS COMBIN14-like, KEYOPT(2) = 1/2/3 for global
 * x/y/z, or axial along the two nodes) and point mass matrices.
 *
 * A spring of stiffness k and damper c acting along the unit direction n between the
 * translations of two nodes stores the energy k/2 (n . (u2 - u1))^2, hence
 *   K = k [ n n^T  -n n^T ; -n n^T  n n^T ],  C likewise with c        (6x6)
 * and to ground (u2 = 0) K = k n n^T (3x3).  n = e_x, e_y, e_z, or (x2-x1)/|x2-x1| for
 * BL_DIR_AXIAL (linearized about the initial geometry; ANSYS Theory Reference, COMBIN14).
 * Springs act on translations only: a spring attached to a beam node adds no rotational
 * stiffness (the beam's own rotational DOF stay supported by the beam).
 */
#include <math.h>
#include <string.h>

#include "element.h"

int bl_spring_matrices(bl_ctx *ctx, const double x1[3], const double x2[3], int dir, double k,
                       double c, double *K, double *C)
{
    double n[3] = {0, 0, 0};
    if (!(k >= 0) || !(c >= 0) || !isfinite(k) || !isfinite(c))
        return bl_ctx_error(ctx, BL_EINVAL,
                            "spring: stiffness k = %g and damping c = %g must be finite and "
                            ">= 0", k, c);
    if (dir == BL_DIR_X || dir == BL_DIR_Y || dir == BL_DIR_Z) {
        n[dir] = 1.0;
    } else if (dir == BL_DIR_AXIAL) {
        if (!x1 || !x2)
            return bl_ctx_error(ctx, BL_EINVAL,
                                "spring: an axial spring needs two nodes (node-to-ground "
                                "springs must use direction x, y or z)");
        double L = 0;
        for (int i = 0; i < 3; i++) {
            n[i] = x2[i] - x1[i];
            L += n[i] * n[i];
        }
        L = sqrt(L);
        if (!(L > 0))
            return bl_ctx_error(ctx, BL_EINVAL,
                                "spring: axial spring between coincident points (%g, %g, %g) "
                                "has no direction", x1[0], x1[1], x1[2]);
        for (int i = 0; i < 3; i++) n[i] /= L;
    } else {
        return bl_ctx_error(ctx, BL_EINVAL, "spring: unknown direction %d", dir);
    }
    int nd = x2 ? 6 : 3;
    for (int pass = 0; pass < 2; pass++) {
        double *A = pass ? C : K, v = pass ? c : k;
        if (!A) continue;
        memset(A, 0, (size_t)(nd * nd) * sizeof(double));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double a = v * n[i] * n[j];
                A[i * nd + j] = a;
                if (nd == 6) {
                    A[(i + 3) * nd + j + 3] = a;
                    A[i * nd + j + 3] = -a;
                    A[(i + 3) * nd + j] = -a;
                }
            }
    }
    return BL_OK;
}

void bl_point_mass_matrix(double m, double M[9])
{
    memset(M, 0, 9 * sizeof(double));
    M[0] = M[4] = M[8] = m;
}

int bl_spring_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                      double *K, double *M, double *C)
{
    (void)m;
    int n = 3 * e->nn;
    if (M) memset(M, 0, (size_t)(n * n) * sizeof(double)); /* massless */
    return bl_spring_matrices(ctx, X, e->nn == 2 ? X + 3 : NULL, e->dir, e->k, e->c, K, C);
}

int bl_mass_element(bl_ctx *ctx, const bl_model *m, const bl_element *e, const double *X,
                    double *K, double *M, double *C)
{
    (void)ctx, (void)m, (void)X, (void)C;
    if (K) memset(K, 0, 9 * sizeof(double));
    if (M) bl_point_mass_matrix(e->m, M);
    return BL_OK;
}
