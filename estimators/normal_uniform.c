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

/* uniform_term of two faces at once: v3_unit is c * (1 / sqrt(<c, c>)). */
static v3x2 uniform_term2(v3x2 a, v3x2 b, f2 la, f2 lb)
{
    (void) la;
    (void) lb;
    v3x2 c = v3x2_cross(a, b);
    return v3x2_scale(c, f2_div(f2_dup(1.0), f2_sqrt(v3x2_dot(c, c))));
}

static int normal_uniform_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    FAN_NORMAL_LOOP(m, out->n, uniform_term, uniform_term2);
    return HX_OK;
}

const estimator est_normal_uniform = {
    .name = "normal_uniform",
    .kind = EST_NORMAL,
    .compute = normal_uniform_compute,
    .needs_normal = 0,
    .description = "uniform average of unit face normals (Langer et al. 2007, Thm 2.2)",
};
