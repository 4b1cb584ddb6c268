/* tangent_gauss.c: Gaussian curvature by the exact quadrature of Theorem 3.3, angles alpha.
 *
 *   K = 3 H^2 - 2 sum_j w~_j k_j^2 + 4 H (sum_j w~_j k_j - H),
 *   H = sum_j w_j k_j,   w_j ~ tan alpha_{j-1} + tan alpha_j        (eq. 5, sum 1),
 *                       w~_j ~ tan 2 alpha_{j-1} + tan 2 alpha_j    (eq. 6, sum 1),
 *   k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign), n the supplied normal,
 *   alpha_j = angle(a_j, a_{j+1})  (angle between the edges, the paper's Sec. 3.3).
 * estimators/tangent_gauss_beta.c uses the projected angles beta_j instead.
 * Langer, Belyaev, Seidel, Theorem 3.3 and eqs. (5), (6).  Raw weights: tan 2x is
 * infinite at x = 45 and 135 degrees, tan x at 90 degrees, and the sums can vanish;
 * such vertices give huge or non-finite values (rectangular grids split by
 * diagonals sit right at 45/90 degrees), which the runner counts.  No stabilisation
 * here, by design.
 * Kernel: harness/fan.h (fan_tangent_compute: fan_load, fan_tan_weights,
 * fan_gauss_quad).                                                                 */
#include "estimator.h"

#include "../harness/fan.h"

static int tangent_gauss_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return fan_tangent_compute(m, n, out, 0, FAN_GAUSS);
}

const estimator est_tangent_gauss = {
    .name = "tangent_gauss",
    .kind = EST_GAUSS,
    .compute = tangent_gauss_compute,
    .needs_normal = 1,
    .description = "Gaussian curvature by tangent weights of edge angles (Langer et al. 2007, Thm 3.3)",
};
