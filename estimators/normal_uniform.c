/* normal_uniform.c: vertex normal as the uniform average of the fan's face normals.
 *
 *   n = sum_j n_j / |sum_j n_j|,   n_j = (a_j x a_{j+1}) / |a_j x a_{j+1}|,
 * a_j = Q_j - P, over the faces of the (closed or open) fan.  A zero-area face has no
 * normal and makes the vertex NaN.  Langer, Belyaev, Seidel, Theorem 2.2 (uniform
 * weights; linear convergence, quadratic at regular vertices).
 * Cost: per face one cross product, one square root and one division (n_j = c *
 * (1 / sqrt(<c, c>)), v3_unit), which make the divider the bound; so vertices run
 * eight at a time in harness/fan_quad.h's AVX-512 lanes where the processor has
 * them, four in its AVX lanes otherwise (two at a time in fan.h's SSE2 pairs
 * without AVX, and for the vertices left over or a group holding a vertex without
 * faces), every lane with exactly the scalar operations: the normals are bit for
 * bit fan_normal_average's (estimators/test_lanes.c, every width), no table digit
 * moves.  bin/bench at 1e6 vertices, one thread, CPU time: 16.3 -> 13.7 ns per
 * vertex with four lanes (median of 15 runs, six alternating runs at load 2.7 ..
 * 3.7; 3.5 -> 2.9 times the touch floor of 4.7 ns; normal_area 10.0, so the square
 * root and division cost 3.7 ns per vertex), 13.7 -> 9.5 with eight (bin/bench
 * --sizes 1e6 --no-samplers --only touch,normal_angle,normal_uniform --repeats 7,
 * four alternating runs at load 1.4 .. 1.9 on this AMD EPYC, Zen 5: 2.9 -> 2.0 times
 * the floor of 4.7 .. 4.8 ns; at 1e7 vertices 13.9 -> 9.4 ns, 2.7 -> 1.8 times;
 * with fan_quad.h's vector bookkeeping of the eight lanes 9.4 -> 7.9 ns at 1e6, 1.70
 * .. 1.75 times the floor, 1.79 .. 1.83 at 1e7 in slower runs), in the
 * same software-pipelined loop as normal_angle (front: cross product and square
 * root, middle: the division and the term).  A reciprocal square root by Newton
 * steps instead (no divider, not bit for bit) was slower: 21 ns (pairs).          */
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

#ifdef FAN_AVX512
/* uniform_term of eight faces at once, in the three stages of harness/fan_quad.h's
 * pipelined loop: the front (cross product c, its length), the middle (1 / length,
 * the term), the back (nothing left: the term passes on). */
typedef struct {
    v3x8 c;
    f8 len;
} uniform_s1;
FAN_OCT_TERM uniform_s1 uniform_front8(v3x8 a, v3x8 b)
{
    uniform_s1 r;
    r.c = v3x8_cross(a, b);
    r.len = f8_sqrt(v3x8_dot(r.c, r.c));
    return r;
}
FAN_OCT_TERM v3x8 uniform_mid8(uniform_s1 q) { return v3x8_scale(q.c, f8_div(f8_dup(1.0), q.len)); }
FAN_OCT_TERM v3x8 uniform_back8(v3x8 t) { return t; }
#endif
FAN_NORMAL_OCT(uniform_oct, uniform_s1, uniform_front8, v3x8, uniform_mid8, uniform_back8)

static int normal_uniform_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    int lanes;
    if (fan_lanes(&lanes) != HX_OK)
        return HX_EINVAL;
    FAN_NORMAL_LOOP8(m, out->n, lanes, uniform_term, uniform_term2, uniform_quad, uniform_oct);
    return HX_OK;
}

const estimator est_normal_uniform = {
    .name = "normal_uniform",
    .kind = EST_NORMAL,
    .compute = normal_uniform_compute,
    .needs_normal = 0,
    .description = "uniform average of unit face normals (Langer et al. 2007, Thm 2.2)",
};
