/* normal_uniform.c: vertex normal as the uniform average of the fan's face normals.
 *
 *   n = sum_j n_j / |sum_j n_j|,   n_j = (a_j x a_{j+1}) / |a_j x a_{j+1}|,
 * a_j = Q_j - P, over the faces of the (closed or open) fan.  A zero-area face has no
 * normal and makes the vertex NaN.  Langer, Belyaev, Seidel, Theorem 2.2 (uniform
 * weights; linear convergence, quadratic at regular vertices).
 * Cost: per face one cross product, one square root and one division (n_j = c *
 * (1 / sqrt(<c, c>)), v3_unit), which make the divider the bound; so vertices run
 * four at a time in harness/fan_quad.h's AVX lanes when the processor has AVX (two
 * at a time in fan.h's SSE2 pairs otherwise, and where a group of four holds a
 * vertex without faces), every lane with exactly the scalar operations: the
 * normals are bit for bit fan_normal_average's (estimators/test_lanes.c), no table
 * digit moves.  bin/bench at 1e6 vertices, one thread, CPU time, median of 15 runs,
 * six alternating runs of the old and new builds at load 2.7 .. 3.7 on this 2-core
 * machine: 16.3 -> 13.7 ns per vertex, 3.5 -> 2.9 times the touch floor (4.7 ns;
 * normal_area 10.0, so the square root and division cost 3.7 ns per vertex).  A
 * reciprocal square root by Newton steps instead (no divider, not bit for bit) was
 * slower: 21 ns.                                                                    */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fan_quad.h"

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

#ifdef FAN_AVX
/* uniform_term of four faces at once. */
FAN_QUAD_TERM v3x4 uniform_term4(v3x4 a, v3x4 b)
{
    v3x4 c = v3x4_cross(a, b);
    return fq_scale(c, f4_div(f4_dup(1.0), f4_sqrt(v3x4_dot(c, c))));
}
#endif
FAN_NORMAL_QUAD(uniform_quad, uniform_term4)

static int normal_uniform_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    FAN_NORMAL_LOOP4(m, out->n, uniform_term, uniform_term2, uniform_quad);
    return HX_OK;
}

const estimator est_normal_uniform = {
    .name = "normal_uniform",
    .kind = EST_NORMAL,
    .compute = normal_uniform_compute,
    .needs_normal = 0,
    .description = "uniform average of unit face normals (Langer et al. 2007, Thm 2.2)",
};
