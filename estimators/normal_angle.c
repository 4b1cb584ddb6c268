/* normal_angle.c: vertex normal weighted by the faces' angles at the vertex.
 *
 *   n ~ sum_j alpha_j n_j,  n_j = (a_j x a_{j+1}) / |a_j x a_{j+1}|,
 *   alpha_j = angle(a_j, a_{j+1}),  a_j = Q_j - P,
 * over the faces of the (closed or open) fan, normalised.  A zero-area face has no
 * normal and makes the vertex NaN.  Thuermer and Wuethrich, "Computing vertex
 * normals from polygonal facets", J. Graphics Tools 1998; an instance of Langer,
 * Belyaev, Seidel, Theorem 2.2 (weights from the included angles).               */
#include "estimator.h"

#include "../harness/fan.h"

#include <math.h>

static vec3 angle_term(vec3 a, vec3 b)
{
    /* alpha n_j = (a x b) alpha / |a x b|, alpha = atan2(|a x b|, <a, b>) (v3_angle),
     * one cross product and one square root for both.                               */
    vec3 c = v3_cross(a, b);
    double s = v3_norm(c);
    return v3_scale(c, atan2(s, v3_dot(a, b)) / s);
}

static int normal_angle_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++)
        v3_store(out->n + 3 * i, fan_normal_average(m, (size_t) i, angle_term));
    return HX_OK;
}

const estimator est_normal_angle = {
    .name = "normal_angle",
    .kind = EST_NORMAL,
    .compute = normal_angle_compute,
    .needs_normal = 0,
    .description = "face normals weighted by the angle at the vertex (Thuermer, Wuethrich 1998)",
};
