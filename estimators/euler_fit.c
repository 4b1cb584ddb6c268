/* euler_fit.c: curvature tensor by a least-squares fit of Euler's formula (beyond
 * the paper).
 *
 *   k_j ~ H + A cos 2phi_j + B sin 2phi_j   (unweighted least squares, j = 0..m-1),
 *   D = sqrt(A^2 + B^2),  k1 = H + D,  k2 = H - D,  K = k1 k2,
 *   theta0 = atan2(B, A) / 2,  d1 = cos theta0 e1 + sin theta0 e2,
 * k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign), phi_j the angle of edge a_j projected
 * onto the tangent plane of the supplied normal n, in a tangent frame (e1, e2).
 * Euler's formula kappa(phi) = H + D cos 2(phi - theta0) has three unknowns, so the
 * fit is exact for exact normal curvatures whenever three directions differ modulo
 * pi (docs/methods.md); NaN where the 3-column design matrix is rank
 * deficient.  Its H equals the quadrature with the minimum-norm weights subject to
 * sum w = 1, sum w e^{2i phi} = 0 (stable_mean with a uniform prior).
 * Euler 1760; the sampling and normal curvatures as in Langer, Belyaev, Seidel 2007,
 * Sec. 3.3.  Kernel: harness/stablew.c (SVD, gsl_linalg_SV_decomp).            */
#include "estimator.h"

#include "../harness/stablew.h"
#include "../harness/tensor2.h"

#include <math.h>

static void euler_fit_vertex(stablew_ws *ws, int deg, size_t i, est_out *out)
{
    /* Fit (H, A, B) by least squares. */
    double x[3];
    stablew_euler(ws, deg, ws->phi, ws->k, x);
    /* Principal curvatures and the direction of k1 (NaN propagates). */
    double D = hypot(x[1], x[2]), theta0 = 0.5 * atan2(x[2], x[1]);
    t2_store(out, i, x[0] + D, x[0] - D, stablew_dir(ws, theta0));
}

static int euler_fit_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return stablew_compute(m, n, out, euler_fit_vertex);
}

const estimator est_euler_fit = {
    .name = "euler_fit",
    .kind = EST_TENSOR,
    .compute = euler_fit_compute,
    .needs_normal = 1,
    .description = "least-squares fit of Euler's formula k_j = H + A cos 2phi_j + B sin 2phi_j over the one-ring",
};
