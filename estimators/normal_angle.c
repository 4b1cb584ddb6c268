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

/* angle_term of two faces at once; atan2 (libm's, as above) lane by lane. */
static v3x2 angle_term2(v3x2 a, v3x2 b, f2 la, f2 lb)
{
    (void) la;
    (void) lb;
    v3x2 c = v3x2_cross(a, b);
    f2 s = f2_sqrt(v3x2_dot(c, c)), e = v3x2_dot(a, b);
    f2 ang = f2_set(atan2(f2_lo(s), f2_lo(e)), atan2(f2_hi(s), f2_hi(e)));
    return v3x2_scale(c, f2_div(ang, s));
}

static int normal_angle_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    FAN_NORMAL_LOOP(m, out->n, angle_term, angle_term2);
    return HX_OK;
}

const estimator est_normal_angle = {
    .name = "normal_angle",
    .kind = EST_NORMAL,
    .compute = normal_angle_compute,
    .needs_normal = 0,
    .description = "face normals weighted by the angle at the vertex (Thuermer, Wuethrich 1998)",
};
