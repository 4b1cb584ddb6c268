/* stable_mean.c: mean curvature by bounded exact quadrature weights (beyond the paper).
 *
 *   H = sum_j w_j k_j,   k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign),
 *   w = argmin |w - w0|^2  subject to  sum w_j = 1,  sum w_j e^{2i phi_j} = 0,
 *   w0_j = (beta_{j-1} + beta_j) / (2 sum_l beta_l)   (trapezoid rule on the circle),
 * phi_j the angles of the edges projected onto the tangent plane of the supplied
 * normal n, beta_j = phi_{j+1} - phi_j.  The constraints are the exactness conditions
 * of the paper's tangent weights (Langer, Belyaev, Seidel 2007, Theorem 3.2: H is
 * exact for any weights with sum 1 that kill e^{2i phi}), so H is exact for exact
 * normal curvatures; the minimum-norm correction of the prior keeps the weights
 * bounded where tan(beta) is infinite or sum_j (tan beta_{j-1} + tan beta_j) ~ 0.
 * NaN where the constraints are rank deficient (fewer than 3 directions distinct
 * modulo pi).  Kernel: harness/stablew.c.                                         */
#include "estimator.h"

#include "../harness/stablew.h"

static void stable_mean_vertex(stablew_ws *ws, int deg, size_t i, est_out *out)
{
    /* Weights closest to the trapezoid prior with sum 1 and zero e^{2i phi} moment. */
    if (stablew_weights(ws, deg, ws->phi, STABLEW_F2, ws->w) != 0) {
        out->H[i] = (double) NAN;
        return;
    }
    /* Quadrature of the normal curvatures. */
    double H = 0.0;
    for (int j = 0; j < deg; j++)
        H += ws->w[j] * ws->k[j];
    out->H[i] = H;
}

static int stable_mean_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return stablew_compute(m, n, out, stable_mean_vertex);
}

const estimator est_stable_mean = {
    .name = "stable_mean",
    .kind = EST_MEAN,
    .compute = stable_mean_compute,
    .needs_normal = 1,
    .description = "weights nearest a trapezoid prior with sum 1, sum w e^{2i phi} = 0 (exact like Langer et al. 2007 Thm 3.2, bounded)",
};
