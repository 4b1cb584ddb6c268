/* normal_max.c: Max's vertex normals, exact when the one-ring lies on a sphere.
 *
 *   n ~ sum_j (a_j x a_{j+1}) / (|a_j|^2 |a_{j+1}|^2),   a_j = Q_j - P,
 * over the faces of the (closed or open) fan, normalised: each face normal weighted
 * by sin(alpha_j) / (|a_j| |a_{j+1}|).  If P and all Q_j lie on one sphere the
 * result of a closed fan is the sphere's normal at P exactly, for any mesh: with c
 * the centre, |a_j|^2 = 2 <a_j, c - P>, so the points x_j = a_j / |a_j|^2 lie in one
 * plane orthogonal to c - P, and sum_j x_j x x_{j+1} (the terms above, twice the
 * vector area of that closed planar polygon) is parallel to c - P.  Open fans
 * (boundary vertices) get the same formula without that guarantee.
 * N. Max, "Weights for computing vertex normals from facet normals", J. Graphics
 * Tools 4(2), 1999; Langer, Belyaev, Seidel, Sec. 1.1 and Theorem 2.2.           */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fan_quad.h"

static vec3 max_term(vec3 a, vec3 b)
{
    return v3_scale(v3_cross(a, b), 1.0 / (v3_norm2(a) * v3_norm2(b)));
}

/* max_term of two faces at once (fan.h's lanes; the same operations), with the
 * squared lengths la = <a, a>, lb = <b, b> from the loop. */
static v3x2 max_term2(v3x2 a, v3x2 b, f2 la, f2 lb)
{
    return v3x2_scale(v3x2_cross(a, b), f2_div(f2_dup(1.0), f2_mul(la, lb)));
}

#ifdef FAN_AVX
/* max_term of four faces at once (the groups of four that fan_quad.h's eight-lane
 * loop falls back to, and processors with AVX but not AVX-512). */
FAN_QUAD_TERM v3x4 max_term4(v3x4 a, v3x4 b)
{
    return fq_scale(v3x4_cross(a, b), f4_div(f4_dup(1.0), f4_mul(v3x4_dot(a, a), v3x4_dot(b, b))));
}
#endif
FAN_NORMAL_QUAD(max_quad, max_term4)

#ifdef FAN_AVX512
/* max_term of eight faces at once, in the stages of fan_quad.h's pipelined loop:
 * the front (cross product c, the product of the squared lengths), the middle
 * (1 / that, the term), the back (nothing left). */
typedef struct {
    v3x8 c;
    f8 l2;
} max_s1;
FAN_OCT_TERM max_s1 max_front8(v3x8 a, v3x8 b)
{
    max_s1 r;
    r.c = v3x8_cross(a, b);
    r.l2 = f8_mul(v3x8_dot(a, a), v3x8_dot(b, b));
    return r;
}
FAN_OCT_TERM v3x8 max_mid8(max_s1 q) { return v3x8_scale(q.c, f8_div(f8_dup(1.0), q.l2)); }
FAN_OCT_TERM v3x8 max_back8(v3x8 t) { return t; }
#endif
FAN_NORMAL_OCT(max_oct, max_s1, max_front8, v3x8, max_mid8, max_back8)

/* Eight vertices per step with AVX-512 (fan_quad.h; four with AVX only, two with
 * SSE2), every lane the scalar operations: the same bits (estimators/test_lanes.c,
 * at every width).  With pairs alone it ran at 13.4 ns per vertex at 1e6, 3.0
 * times the touch floor (make bench, one thread). */
static int normal_max_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    int lanes;
    if (fan_lanes(&lanes) != HX_OK)
        return HX_EINVAL;
    FAN_NORMAL_LOOP8(m, out->n, lanes, max_term, max_term2, max_quad, max_oct);
    return HX_OK;
}

const estimator est_normal_max = {
    .name = "normal_max",
    .kind = EST_NORMAL,
    .compute = normal_max_compute,
    .needs_normal = 0,
    .description = "Max's spherical weights (a_j x a_j+1)/(|a_j|^2 |a_j+1|^2) (Max 1999)",
};
