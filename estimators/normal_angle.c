/* normal_angle.c: vertex normal weighted by the faces' angles at the vertex.
 *
 *   n ~ sum_j alpha_j n_j,  n_j = (a_j x a_{j+1}) / |a_j x a_{j+1}|,
 *   alpha_j = angle(a_j, a_{j+1}),  a_j = Q_j - P,
 * over the faces of the (closed or open) fan, normalised.  A zero-area face has no
 * normal and makes the vertex NaN.  Thuermer and Wuethrich, "Computing vertex
 * normals from polygonal facets", J. Graphics Tools 1998; an instance of Langer,
 * Belyaev, Seidel, Theorem 2.2 (weights from the included angles).
 * Per face: c = a_j x a_{j+1}, s = |c| (one square root), alpha_j = atan2(s,
 * <a_j, a_{j+1}>), and the term c (alpha_j (1 / s)), so one cross product and one
 * square root serve the normal and the angle (1 / s is computed beside the angle,
 * off its dependency chain, instead of dividing alpha_j by s after it).  The weight
 * is the angle itself, so a transcendental per face is inherent; it is
 * harness/fastmath.h's hx_atan2p (range reduction to |t| <= 0.56, a 14-term
 * polynomial, one division; within 2 ulp of libm's atan2, tested in group
 * "fastmath"), written with plain IEEE operations so that it vectorises: vertices
 * run four at a time in harness/fan_quad.h's AVX lanes (two at a time in fan.h's
 * SSE2 pairs without AVX, and where a group of four holds a vertex without faces),
 * each lane with exactly the scalar operations, so the normals are bit for bit
 * fan_normal_average's with angle_term (estimators/test_lanes.c).
 * Cost (bin/bench at 1e6 vertices, one thread, CPU time, median of 15 runs, six
 * alternating runs of the old and new builds at load 2.7 .. 3.7 on this 2-core
 * machine): 124 -> 34 ns per vertex, 27 -> 7.3 times the touch floor (4.7 ns);
 * normal_area 10.0.  So about 4 ns per face beyond the cross product (square root,
 * arctangent, reciprocal), where libm's atan2 (one call per face, not
 * vectorisable) took about 19.  Three times the floor is out of reach with an
 * angle per face: the arctangent's ~100 instructions per four faces alone cost more
 * than the 4 ns per vertex that would leave.
 * Against the libm version the normals move by rounding only (largest component
 * difference 3.3e-16 on a Delaunay mesh, group "fastmath"); no digit of the frozen
 * normals table moves (regress group, and results/reference/normals.tsv rerun).   */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fan_quad.h"
#include "../harness/fastmath.h"

static vec3 angle_term(vec3 a, vec3 b)
{
    vec3 c = v3_cross(a, b);
    double s = v3_norm(c);
    return v3_scale(c, hx_atan2p(s, v3_dot(a, b)) * (1.0 / s));
}

/* angle_term of two faces at once, the same operations lane by lane. */
static v3x2 angle_term2(v3x2 a, v3x2 b, f2 la, f2 lb)
{
    (void) la;
    (void) lb;
    v3x2 c = v3x2_cross(a, b);
    f2 s = f2_sqrt(v3x2_dot(c, c));
    return v3x2_scale(c, f2_mul(hx_atan2p2(s, v3x2_dot(a, b)), f2_div(f2_dup(1.0), s)));
}

#ifdef FAN_AVX
/* angle_term of four faces at once. */
FAN_QUAD_TERM v3x4 angle_term4(v3x4 a, v3x4 b)
{
    v3x4 c = v3x4_cross(a, b);
    f4 s = f4_sqrt(v3x4_dot(c, c));
    return fq_scale(c, f4_mul(hx_atan2p4(s, v3x4_dot(a, b)), f4_div(f4_dup(1.0), s)));
}
#endif
FAN_NORMAL_QUAD(angle_quad, angle_term4)

static int normal_angle_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    FAN_NORMAL_LOOP4(m, out->n, angle_term, angle_term2, angle_quad);
    return HX_OK;
}

const estimator est_normal_angle = {
    .name = "normal_angle",
    .kind = EST_NORMAL,
    .compute = normal_angle_compute,
    .needs_normal = 0,
    .description = "face normals weighted by the angle at the vertex (Thuermer, Wuethrich 1998)",
};
