/*
 * modal_truncation.h -- how much of a model's static flexibility a modal basis captures at
 * the loaded (or rail) DOFs: the modal-truncation check run after a modal solve.
 *
 * For a load pattern f on the free DOFs the exact static compliance is c_s = f^T K^{-1} f
 * (= f . u_static, twice the strain energy) and the basis' compliance is
 *     c_m = f^T Phi Lambda^{-1} Phi^T f = sum_j (phi_j^T f)^2 / lambda_j ,
 * valid for every column of a basis with Phi^T K Phi = diag(lambda) (eigenvectors and the
 * Rayleigh-Ritz'ed static corrections, modes.h).  The ratio c_m / c_s lies in [0, 1]
 * (Rayleigh-Ritz: the projected flexibility never exceeds the exact one) and is 1 exactly
 * when K^{-1} f lies in the span of Phi, e.g. with static corrections for unit loads on the
 * loaded DOFs.  For one point load it is the ratio of the modal to the static deflection
 * under the load (mode-displacement method vs mode-acceleration; Craig & Kurdila,
 * Fundamentals of Structural Dynamics, 2006, sections 11.4 and 14.6; docs/theory/modal.md
 * section "Modal truncation check").
 */
#ifndef BL_MODAL_TRUNCATION_H
#define BL_MODAL_TRUNCATION_H

#include <cholmod.h>

#include "ctx.h"
#include "modes.h"

/* Below this captured share of the static flexibility the bindings warn. */
#define BL_MODAL_TRUNCATION_WARN 0.95

/* For nf load patterns F (m->ndof x nf, column-major, on the free equations the modes'
 * rows are numbered by; m unrestricted) compute per pattern k
 *     out[3k] = c_m / c_s,  out[3k+1] = c_s = f^T K^{-1} f,  out[3k+2] = c_m,
 * factoring K itself (supernodal Cholesky of K - 0 M; M only fixes the pattern; K must be
 * positive definite).  A pattern with
 * f = 0 gets ratio 1 and zero compliances.  Errors: BL_EINVAL (sizes, restricted modes,
 * a non-positive lambda: a free model has no static flexibility), BL_ESINGULAR (K not
 * positive definite), BL_ENOMEM, BL_EINTR. */
int bl_modal_truncation(bl_ctx *ctx, cholmod_common *cc, cholmod_sparse *K,
                        cholmod_sparse *M, const bl_modes *m, const double *F, int nf, double *out);

#endif
