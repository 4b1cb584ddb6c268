/* angle_defect_barycentric.c: Gaussian curvature from the angle defect over the
 * barycentric area (what VTK's vtkCurvatures computes for its Gaussian curvature).
 *
 *   K = (2 pi - sum_j alpha_j) / A_bary,   alpha_j = angle(a_j, a_{j+1}),  a_j = Q_j - P,
 *   A_bary = (1/3) sum_j area(P, Q_j, Q_{j+1}) = (1/6) sum_j |a_j x a_{j+1}|,
 * one third of the area of each face of the closed fan.  The barycentric areas of all
 * vertices tile the surface, so on a closed mesh sum_i K_i A_bary,i = 2 pi chi exactly
 * (discrete Gauss-Bonnet), as with the mixed area.  Unlike the Voronoi and mixed
 * areas, A_bary is not the area the angle defect is consistent with on regular
 * valence-6 grids in general (Xu 2006; Meyer et al. 2003 Sec. 3.3), so K is biased
 * even there; measured by the harness (results/REPORT.md).
 * Interior vertices only: boundary, non-manifold and degenerate fans give NaN.
 * Angle sum: harness/cotan.h (cotan_vertex_angles, one atan2 per vertex); A_bary:
 * harness/mesh.h (mesh_need_bary_area, computed once per mesh).
 * The vtkCurvatures class documentation (Gaussian curvature: "the angle deficit
 * divided by one third of the sum of the surrounding face areas"); Meyer, Desbrun,
 * Schroeder, Barr 2003 (angle deficit).                                              */
#include "estimator.h"

#include "../harness/cotan.h"

#include <math.h>

static int angle_defect_barycentric_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    /* A_bary from the mesh's shared cache (mesh_need_bary_area: face areas / 3
     * summed in face order; for an interior vertex that is the (1/6) sum above). */
    const double *bary = mesh_need_bary_area(m);
    if (!bary)
        return HX_ENOMEM;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        cotan_sums c;
        double sum;
        out->K[i] = (double) NAN;
        if (cotan_vertex_angles(m, (size_t) i, &c, &sum) != 0)
            continue;
        double A = bary[i];
        if (A > 0.0)
            out->K[i] = (2.0 * HX_PI - sum) / A;
    }
    return HX_OK;
}

const estimator est_angle_defect_barycentric = {
    .name = "angle_defect_barycentric",
    .kind = EST_GAUSS,
    .compute = angle_defect_barycentric_compute,
    .needs_normal = 0,
    .description = "angle defect over the barycentric area, as vtkCurvatures (Meyer et al. 2003)",
};
