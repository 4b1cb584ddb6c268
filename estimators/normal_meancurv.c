/* normal_meancurv.c: vertex normal along the discrete mean curvature vector.
 *
 *   k = (1 / (4 A)) sum_j w_j a_j,  w_j = cot gamma_j + cot delta_j,  a_j = Q_j - P,
 *   n = sigma S / |S|,  S = sum_j w_j a_j,  sigma = +1 if <S, N> > 0 else -1,
 * with N the sum of the fan's face cross products (area normal).  S = -4 A H n for a
 * smooth surface, so S points against the outward normal where H > 0; sigma orients
 * the result like the faces.  A (Voronoi or mixed) only scales k and drops out.
 * Flat fallback: where |S| <= 1024 DBL_EPSILON sum_j |a_j| the vector is round-off
 * (a planar or nearly planar fan, H ~ 0) and has no direction; the vertex then gets
 * the area normal N / |N| instead.  The threshold is the round-off level of S
 * relative to the fan's edge scale, not a tuning constant.
 * Caveat (Theorem 2.3 bounds k - H n, not the angle): the direction is only as good
 * as |H| is large against that O(h) error, so near curves H = 0 and on coarse
 * irregular fans single vertices can be far off, unlike face-averaged normals.
 * Interior vertices only (the cotangent sum of an open fan is not a curvature
 * vector); boundary, non-manifold and degenerate fans give NaN.
 * Langer, Belyaev, Seidel, Sec. 2.2 and Theorem 2.3 (linear convergence, quadratic
 * at regular vertices); Meyer, Desbrun, Schroeder, Barr 2003, eq. (8).            */
#include "estimator.h"

#include "../harness/cotan.h"

#include <float.h>
#include <math.h>

static int normal_meancurv_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        cotan_sums c;
        if (cotan_vertex(m, (size_t) i, &c) != 0) {
            v3_store(out->n + 3 * i, v3((double) NAN, (double) NAN, (double) NAN));
            continue;
        }
        /* Flat fan: fall back to the area normal.  The edge scale L = sum_j |a_j| of
         * the round-off test lies between sqrt(L2) and sqrt(deg L2) (L2 = sum_j
         * |a_j|^2, Cauchy-Schwarz), so its square roots are only taken when |S| is
         * within those bounds of the threshold: the same decision (up to the rounding
         * of the bounds themselves), rarely any work.                               */
        int deg = mesh_ring_len(m, (size_t) i);
        double s = v3_norm(c.S), tol = 1024.0 * DBL_EPSILON;
        int flat = s <= tol * sqrt(c.L2);
        if (!flat && s <= tol * sqrt((double) deg * c.L2)) {
            const int *r = m->ring + m->ring_off[i];
            vec3 P = v3_load(m->x + 3 * i);
            double L = 0.0;
            for (int j = 0; j < deg; j++)
                L += v3_norm(v3_sub(v3_load(m->x + 3 * r[j]), P));
            flat = s <= tol * L;
        }
        if (flat) {
            v3_store(out->n + 3 * i, v3_unit(c.N));
            continue;
        }
        /* Orient the mean curvature vector like the faces. */
        double sigma = v3_dot(c.S, c.N) > 0.0 ? 1.0 : -1.0;
        v3_store(out->n + 3 * i, v3_scale(c.S, sigma / s));
    }
    return HX_OK;
}

const estimator est_normal_meancurv = {
    .name = "normal_meancurv",
    .kind = EST_NORMAL,
    .compute = normal_meancurv_compute,
    .needs_normal = 0,
    .description = "cotangent mean curvature vector direction, area normal if flat (Langer et al. 2007, Sec. 2.2)",
};
