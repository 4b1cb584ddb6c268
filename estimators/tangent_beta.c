/* tangent_beta.c: mean curvature by tangent weights of the projected angles beta_j.
 *
 *   H = sum_j w_j k_j,  w_j = (tan beta_{j-1} + tan beta_j) / sum_l (tan beta_{l-1} + tan beta_l),
 *   k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign),
 *   beta_j = atan2(<n, p_j x p_{j+1}>, <p_j, p_{j+1}>),  p_j = a_j - <a_j, n> n,
 * the signed angle between the projections of a_j and a_{j+1} onto the tangent plane
 * of the supplied normal n (exact, or a normal estimator).  With exact k_j and exact
 * beta_j this is exact (Theorem 3.2): the weights are mean value coordinates of the
 * origin for the points e^{2i phi_j}.  estimators/tangent.c uses alpha_j instead.
 * Langer, Belyaev, Seidel, Theorem 3.2, eq. (5).  Raw weights: tan beta is infinite
 * at 90 degrees and the sum can approach zero; such vertices give huge or
 * non-finite values, which the runner counts.  No stabilisation, by design.
 * Kernel: harness/fan.h (fan_tangent_compute: fan_load, fan_tan_weights).          */
#include "estimator.h"

#include "../harness/fan.h"

static int tangent_beta_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return fan_tangent_compute(m, n, out, 1, FAN_MEAN);
}

const estimator est_tangent_beta = {
    .name = "tangent_beta",
    .kind = EST_MEAN,
    .compute = tangent_beta_compute,
    .needs_normal = 1,
    .description = "tangent weights tan(b_{j-1}) + tan(b_j), projected angles (Langer et al. 2007, Thm 3.2)",
};
