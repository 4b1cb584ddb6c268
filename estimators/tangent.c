/* tangent.c: mean curvature by the paper's tangent weights, edge angles alpha_j.
 *
 *   H = sum_j w_j k_j,  w_j = (tan alpha_{j-1} + tan alpha_j) / sum_l (tan alpha_{l-1} + tan alpha_l),
 *   k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign),  alpha_j = angle(a_j, a_{j+1}),
 * with n the normal supplied by the study (exact, or a normal estimator).
 * Langer, Belyaev, Seidel, Theorem 3.2 with beta_j ~ alpha_j (Sec. 3.3, Cor. 3.4).
 * The weights are the raw formula: tan alpha is infinite at 90 degrees, and the
 * denominator can approach zero; such vertices give huge or non-finite values,
 * which the runner counts.  No stabilisation here, by design.                    */
#include "estimator.h"

#include <math.h>

static int tangent_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        if (m->vflag[i] != 0) {
            out->H[i] = (double) NAN;
            continue;
        }
        const int *r = m->ring + m->ring_off[i];
        int deg = mesh_ring_len(m, (size_t) i);
        vec3 P = v3_load(m->x + 3 * i), nv = v3_load(n + 3 * i);
        /* Walk the fan once: tan alpha_{j-1} + tan alpha_j weights k_j. */
        vec3 a0 = v3_sub(v3_load(m->x + 3 * r[0]), P);
        vec3 a = a0, prev = v3_sub(v3_load(m->x + 3 * r[deg - 1]), P);
        double tan_prev = v3_norm(v3_cross(prev, a)) / v3_dot(prev, a);
        double num = 0.0, den = 0.0;
        for (int j = 0; j < deg; j++) {
            vec3 b = j + 1 < deg ? v3_sub(v3_load(m->x + 3 * r[j + 1]), P) : a0;
            double tan_j = v3_norm(v3_cross(a, b)) / v3_dot(a, b);
            double k = -2.0 * v3_dot(a, nv) / v3_norm2(a);
            double w = tan_prev + tan_j;
            num += w * k;
            den += w;
            tan_prev = tan_j;
            a = b;
        }
        out->H[i] = num / den;
    }
    return HX_OK;
}

const estimator est_tangent = {
    .name = "tangent",
    .kind = EST_MEAN,
    .compute = tangent_compute,
    .needs_normal = 1,
    .description = "tangent weights tan(a_{j-1}) + tan(a_j), edge angles (Langer et al. 2007, Thm 3.2)",
};
