/* normal_uniform.c: vertex normal as the uniform average of the fan's face normals.
 *
 *   n = sum_j n_j / |sum_j n_j|,   n_j = (a_j x a_{j+1}) / |a_j x a_{j+1}|,
 * a_j = Q_j - P, over the faces of the (closed or open) fan.  A zero-area face has no
 * normal and makes the vertex NaN.  Langer, Belyaev, Seidel, Theorem 2.2 (uniform
 * weights; linear convergence, quadratic at regular vertices).                    */
#include "estimator.h"

#include "../harness/fan.h"

static vec3 uniform_term(vec3 a, vec3 b)
{
    return v3_unit(v3_cross(a, b));
}

static int normal_uniform_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++)
        v3_store(out->n + 3 * i, fan_normal_average(m, (size_t) i, uniform_term));
    return HX_OK;
}

const estimator est_normal_uniform = {
    .name = "normal_uniform",
    .kind = EST_NORMAL,
    .compute = normal_uniform_compute,
    .needs_normal = 0,
    .description = "uniform average of unit face normals (Langer et al. 2007, Thm 2.2)",
};
