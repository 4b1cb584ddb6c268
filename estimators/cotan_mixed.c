/* cotan_mixed.c: mean curvature from the cotangent Laplacian with the mixed area.
 *
 *   k = (1 / (4 A)) sum_j (cot gamma_j + cot delta_j) a_j,   a_j = Q_j - P,
 *   H = -sign(<k, N>) |k|,  N the area-weighted face normal of the fan,
 * so H is the signed norm of the mean curvature vector (the paper's Sec. 4.2 notes
 * that the norm avoids H = 0).  A = harness/cotan.c's A_mixed.
 * Meyer, Desbrun, Schroeder, Barr 2003, eq. (8) and Fig. 4 (mixed area).
 * Kernel: harness/cotan.h (cotan_mean_compute).
 */
#include "estimator.h"

#include "../harness/cotan.h"

static int cotan_mixed_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    return cotan_mean_compute(m, out, COTAN_MIXED);
}

const estimator est_cotan_mixed = {
    .name = "cotan_mixed",
    .kind = EST_MEAN,
    .compute = cotan_mixed_compute,
    .needs_normal = 0,
    .description = "cotangent weights, mixed area: H = |sum w_j a_j| / (4 A_mixed) (Meyer et al. 2003)",
};
