/* stable_gauss.c: Gaussian curvature by bounded exact quadrature weights (beyond the
 * paper).
 *
 *   K = 3H^2 - 2 sum_j w~_j k_j^2 + 4H (sum_j w~_j k_j - H),   H = sum_j w_j k_j,
 *   w  = weights nearest the trapezoid prior with sum 1, sum w e^{2i phi} = 0,
 *   w~ = weights nearest the trapezoid prior with sum 1, sum w~ e^{4i phi} = 0,
 * k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign), phi_j the angles of the edges projected
 * onto the tangent plane of the supplied normal n.  This is the form of Langer,
 * Belyaev, Seidel 2007, Theorem 3.3, with their raw weights (tan beta, tan 2beta)
 * replaced by minimum-norm corrections of a bounded prior under the same exactness
 * conditions (harness/stablew.h), so K is exact for exact normal curvatures.
 * Fallback: where the w~ system is rank deficient (fewer than 3 directions distinct
 * modulo pi/2, e.g. valence 4, or 6 on an orthogonal grid) or close to it (S_min <
 * 0.2 S_max, STABLEW_WT_RCOND; every vertex of a regular torus grid), K = H^2 - D^2,
 * D = sqrt(A^2 + B^2) from the Euler fit k_j ~ H' + A cos 2phi_j + B sin 2phi_j
 * (euler_fit.c), H from w: also exact.
 * NaN where the w system is rank deficient (fewer than 3 directions distinct modulo
 * pi).                                                                            */
#include "estimator.h"

#include "../harness/stablew.h"

#include <math.h>

static void stable_gauss_vertex(stablew_ws *ws, int deg, size_t i, est_out *out)
{
    /* H from the bounded weights w (F2). */
    if (stablew_weights(ws, deg, ws->phi, STABLEW_F2, ws->w) != 0) {
        out->K[i] = (double) NAN;
        return;
    }
    double H = 0.0;
    for (int j = 0; j < deg; j++)
        H += ws->w[j] * ws->k[j];
    /* Theorem 3.3 form with the bounded w~ (F4). */
    if (stablew_gauss_weights(ws, deg) == 0) {
        double s1 = 0.0, s2 = 0.0;
        for (int j = 0; j < deg; j++) {
            s1 += ws->wt[j] * ws->k[j];
            s2 += ws->wt[j] * ws->k[j] * ws->k[j];
        }
        out->K[i] = 3.0 * H * H - 2.0 * s2 + 4.0 * H * (s1 - H);
        return;
    }
    /* Fallback: the anisotropy D of the Euler fit, K = H^2 - D^2. */
    double x[3];
    stablew_euler(ws, deg, ws->phi, ws->k, x);
    out->K[i] = H * H - (x[1] * x[1] + x[2] * x[2]);
}

static int stable_gauss_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return stablew_compute(m, n, out, stable_gauss_vertex);
}

const estimator est_stable_gauss = {
    .name = "stable_gauss",
    .kind = EST_GAUSS,
    .compute = stable_gauss_compute,
    .needs_normal = 1,
    .description = "Langer et al. 2007 Thm 3.3 form with bounded exact weights (sum w~ e^{4i phi} = 0), Euler-fit fallback",
};
