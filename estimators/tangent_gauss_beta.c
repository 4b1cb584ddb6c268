/* tangent_gauss_beta.c: Gaussian curvature by the exact quadrature of Theorem 3.3, angles beta.
 *
 *   K = 3 H^2 - 2 sum_j w~_j k_j^2 + 4 H (sum_j w~_j k_j - H),
 *   H = sum_j w_j k_j,   w_j ~ tan beta_{j-1} + tan beta_j        (eq. 5, sum 1),
 *                       w~_j ~ tan 2 beta_{j-1} + tan 2 beta_j    (eq. 6, sum 1),
 *   k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign), n the supplied normal,
 *   beta_j = atan2(<n, p_j x p_{j+1}>, <p_j, p_{j+1}>),  p_j = a_j - <a_j, n> n,
 * the signed angle between the projections onto the tangent plane of n.
 * Exact for exact k_j and beta_j.  estimators/tangent_gauss.c uses alpha_j.
 * Langer, Belyaev, Seidel, Theorem 3.3 and eqs. (5), (6).  Raw weights: tan 2x is
 * infinite at x = 45 and 135 degrees, tan x at 90 degrees, and the sums can vanish;
 * such vertices give huge or non-finite values (rectangular grids split by
 * diagonals sit right at 45/90 degrees), which the runner counts.  No stabilisation
 * here, by design.
 * Kernel: harness/fan.h (fan_tangent_compute: fan_load, fan_tan_weights,
 * fan_gauss_quad).                                                                 */
#include "estimator.h"

#include "../harness/fan.h"

static int tangent_gauss_beta_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return fan_tangent_compute(m, n, out, 1, FAN_GAUSS);
}

const estimator est_tangent_gauss_beta = {
    .name = "tangent_gauss_beta",
    .kind = EST_GAUSS,
    .compute = tangent_gauss_beta_compute,
    .needs_normal = 1,
    .description = "Gaussian curvature by tangent weights of projected angles (Langer et al. 2007, Thm 3.3)",
};
