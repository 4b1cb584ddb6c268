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

static int normal_max_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    FAN_NORMAL_LOOP(m, out->n, max_term, max_term2);
    return HX_OK;
}

const estimator est_normal_max = {
    .name = "normal_max",
    .kind = EST_NORMAL,
    .compute = normal_max_compute,
    .needs_normal = 0,
    .description = "Max's spherical weights (a_j x a_j+1)/(|a_j|^2 |a_j+1|^2) (Max 1999)",
};
