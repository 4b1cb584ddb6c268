/* normal_area.c: vertex normal as the area-weighted average of the face normals.
 *
 *   n = sum_j (a_j x a_{j+1}) / |sum_j (a_j x a_{j+1})|,   a_j = Q_j - P,
 * the sum of the face cross products (|a_j x a_{j+1}| = twice the face area) over
 * the faces of the (closed or open) fan.  Langer, Belyaev, Seidel, Theorem 2.2 (area
 * weights); Meek and Walton 2000.                                                  */
#include "estimator.h"

#include "../harness/fan.h"

static vec3 area_term(vec3 a, vec3 b)
{
    return v3_cross(a, b);
}

static v3x2 area_term2(v3x2 a, v3x2 b, f2 la, f2 lb)
{
    (void) la;
    (void) lb;
    return v3x2_cross(a, b);
}

static int normal_area_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    FAN_NORMAL_LOOP(m, out->n, area_term, area_term2);
    return HX_OK;
}

const estimator est_normal_area = {
    .name = "normal_area",
    .kind = EST_NORMAL,
    .compute = normal_area_compute,
    .needs_normal = 0,
    .description = "area-weighted face normals, sum of cross products (Langer et al. 2007, Thm 2.2)",
};
