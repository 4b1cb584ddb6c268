/* angle_defect_voronoi.c: Gaussian curvature from the angle defect over the Voronoi area.
 *
 *   K = (2 pi - sum_j alpha_j) / A,   alpha_j = angle(a_j, a_{j+1}),  a_j = Q_j - P,
 * A = harness/cotan.c's A_voronoi: the Voronoi area (1/8) sum_j w_j |a_j|^2 with
 * cotangent weights w_j, which can exceed the one-ring region on obtuse fans.
 * Summed over a closed mesh, K_i A_i gives 2 pi chi exactly (discrete Gauss-Bonnet).
 * Interior vertices only: boundary, non-manifold and degenerate fans give NaN.
 * Xu, "Convergence analysis of a discretization scheme for Gaussian curvature
 * over triangular surfaces", CAGD 2006 (Voronoi-area variant, convergent on spheres,
 * see Langer, Belyaev, Seidel Sec. 1.1); Meyer et al. 2003 (the angle deficit).
 * Kernel: harness/cotan.h (cotan_defect_compute).
 */
#include "estimator.h"

#include "../harness/cotan.h"

static int angle_defect_voronoi_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    return cotan_defect_compute(m, out, COTAN_VORONOI);
}

const estimator est_angle_defect_voronoi = {
    .name = "angle_defect_voronoi",
    .kind = EST_GAUSS,
    .compute = angle_defect_voronoi_compute,
    .needs_normal = 0,
    .description = "angle defect over the Voronoi area (Xu 2006)",
};
