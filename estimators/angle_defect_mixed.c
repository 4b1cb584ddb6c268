/* angle_defect_mixed.c: Gaussian curvature from the angle defect over the mixed area.
 *
 *   K = (2 pi - sum_j alpha_j) / A,   alpha_j = angle(a_j, a_{j+1}),  a_j = Q_j - P,
 * A = harness/cotan.c's A_mixed, the mixed area of Meyer et al. (Fig. 4).
 * Summed over a closed mesh, K_i A_i gives 2 pi chi exactly (discrete Gauss-Bonnet).
 * Interior vertices only: boundary, non-manifold and degenerate fans give NaN.
 * Meyer, Desbrun, Schroeder, Barr, "Discrete differential-geometry operators for
 * triangulated 2-manifolds", VisMath 2002 / 2003 (angle deficit, mixed area).
 * Kernel: harness/cotan.h (cotan_defect_compute).
 */
#include "estimator.h"

#include "../harness/cotan.h"

static int angle_defect_mixed_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    return cotan_defect_compute(m, out, COTAN_MIXED);
}

const estimator est_angle_defect_mixed = {
    .name = "angle_defect_mixed",
    .kind = EST_GAUSS,
    .compute = angle_defect_mixed_compute,
    .needs_normal = 0,
    .description = "angle defect over the mixed area (Meyer et al. 2003)",
};
