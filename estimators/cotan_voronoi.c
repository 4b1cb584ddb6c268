/* cotan_voronoi.c: mean curvature from the cotangent Laplacian with the voronoi area.
 *
 *   k = (1 / (4 A)) sum_j (cot gamma_j + cot delta_j) a_j,   a_j = Q_j - P,
 *   H = -sign(<k, N>) |k|,  N the area-weighted face normal of the fan,
 * so H is the signed norm of the mean curvature vector (the paper's Sec. 4.2 notes
 * that the norm avoids H = 0).  A = harness/cotan.c's A_voronoi.
 * Langer, Belyaev, Seidel, Sec. 2.2 and Theorem 3.1; Xu 2004 (Voronoi area).
 * Kernel: harness/cotan.h (cotan_mean_compute).
 */
#include "estimator.h"

#include "../harness/cotan.h"

static int cotan_voronoi_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    return cotan_mean_compute(m, out, COTAN_VORONOI);
}

const estimator est_cotan_voronoi = {
    .name = "cotan_voronoi",
    .kind = EST_MEAN,
    .compute = cotan_voronoi_compute,
    .needs_normal = 0,
    .description = "cotangent weights, Voronoi area A = sum w_j a_j^2 / 8 (Langer et al. Sec. 2.2, Xu 2004)",
};
