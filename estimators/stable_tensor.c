/* stable_tensor.c: the Taubin curvature tensor by bounded exact quadrature weights
 * (beyond the paper).
 *
 *   M = sum_j w~_j (k_j - H) t_j t_j^T + (H - (1/2) sum_j w~_j k_j) I   (2 by 2),
 *   m1 >= m2 its eigenvalues, k1 = 3 m1 - m2, k2 = 3 m2 - m1, d1 = eigenvector of m1,
 *   H = sum_j w_j k_j = trace M,  K = k1 k2,
 * t_j = (cos phi_j, sin phi_j) the unit projection of edge a_j onto the tangent plane
 * of the supplied normal n, in a tangent frame (e1, e2); k_j = -2 <a_j, n> / |a_j|^2
 * (docs/conventions.md sign); w, w~ the bounded weights of harness/stablew.h (sum 1, zero
 * e^{2i phi} resp. e^{4i phi} moment, nearest the trapezoid prior).  The quadrature
 * of M = (1/2pi) Int kappa t t^T dphi = (H/2) I + (D/4) R(2 theta0) (Taubin 1995) is
 * exact for exact normal curvatures (docs/methods.md); Langer, Belyaev,
 * Seidel 2007 use the raw tan 2beta weights.  Fallback where the w~ system is rank
 * deficient or close to it (S_min < 0.2 S_max, STABLEW_WT_RCOND; every vertex of a
 * regular torus grid): k1,2 = H +- D, d1 at theta0 = atan2(B, A) / 2 from the Euler
 * fit (euler_fit.c), H from w: also exact.  NaN where the w system is rank deficient
 * (fewer than 3 directions distinct modulo pi).
 * Eigen decomposition: closed form (t2_eigen, harness/tensor2.h).             */
#include "estimator.h"

#include "../harness/stablew.h"
#include "../harness/tensor2.h"

#include <math.h>

static void stable_tensor_vertex(stablew_ws *ws, int deg, size_t i, est_out *out)
{
    /* H from the bounded weights w (F2). */
    if (stablew_weights(ws, deg, ws->phi, STABLEW_F2, ws->w) != 0) {
        t2_nan(out, i);
        return;
    }
    double H = 0.0;
    for (int j = 0; j < deg; j++)
        H += ws->w[j] * ws->k[j];
    /* Fallback: Euler fit's anisotropy and direction around H. */
    if (stablew_gauss_weights(ws, deg) != 0) {
        double x[3];
        stablew_euler(ws, deg, ws->phi, ws->k, x);
        double D = hypot(x[1], x[2]);
        t2_store(out, i, H + D, H - D, stablew_dir(ws, 0.5 * atan2(x[2], x[1])));
        return;
    }
    /* Tensor quadrature in the tangent frame. */
    double s1 = 0.0, M[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < deg; j++) {
        double c = cos(ws->phi[j]), s = sin(ws->phi[j]), q = ws->wt[j] * (ws->k[j] - H);
        M[0] += q * c * c;
        M[1] += q * c * s;
        M[2] += q * s * s;
        s1 += ws->wt[j] * ws->k[j];
    }
    M[0] += H - 0.5 * s1;
    M[2] += H - 0.5 * s1;
    /* Eigenvalues m1 >= m2, k1 = 3 m1 - m2, k2 = 3 m2 - m1, d1 the eigenvector of m1. */
    t2_taubin(out, i, M, ws->e1, ws->e2);
}

static int stable_tensor_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return stablew_compute(m, n, out, stable_tensor_vertex);
}

const estimator est_stable_tensor = {
    .name = "stable_tensor",
    .kind = EST_TENSOR,
    .compute = stable_tensor_compute,
    .needs_normal = 1,
    .description = "Taubin tensor by exact quadrature with bounded weights (sum w~ e^{4i phi} = 0), Euler-fit fallback",
};
