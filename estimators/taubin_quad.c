/* taubin_quad.c: the Taubin curvature tensor by exact quadrature, edge angles alpha.
 *
 * In an orthonormal tangent frame (e1, e2) of the supplied normal n, with
 *   k_i = -2 <a_i, n> / |a_i|^2       (docs/conventions.md sign), a_i = Q_i - P,
 *   t_i = unit projection of a_i onto the tangent plane,
 *   w_i ~ tan(ang_{i-1}) + tan(ang_i),      H  = sum_i w_i k_i       (Thm 3.2, eq. 5),
 *   w~_i ~ tan(2 ang_{i-1}) + tan(2 ang_i)  (both normalised to sum 1; eq. 6),
 *   M = sum_i w~_i (k_i - H) t_i t_i^T + (H - (1/2) sum_i w~_i k_i) I,
 * which equals (1/2pi) Int kappa t t^T = (H/2) I + (D/4) R(2 theta0) exactly when
 * ang = beta (the geodesic angles) and the k_i are exact (docs/methods.md).
 * Eigenvalues m1 >= m2 of M: k1 = 3 m1 - m2, k2 = 3 m2 - m1; d1 = the eigenvector
 * of m1;  H = (k1 + k2)/2 and K = k1 k2 are reported from k1, k2.
 * Here ang_i = alpha_i, the angle between the edges a_i and a_{i+1} (the paper's
 * practical choice, Sec. 3.3); taubin_quad_beta.c uses the projected angles beta_i.
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", Sec. 3.2 (Taubin integral (4)) and Table 1 (b).  The paper does not
 * spell the tensor formula out; the one above is derived in docs/methods.md.
 * Raw weights (no stabilisation): near 45/90-degree angles they blow up, giving huge
 * or non-finite values that the runner counts.  Interior vertices only.
 * K here is k1 k2 of the tensor.  On the Table 1 torus (63 x 63, exact normals) it
 * gives RMS K 0.11, while the paper's 0.041 for row (b) matches Theorem 3.3's K
 * (tangent_gauss.c: 0.040), so the paper's K column seems to come from that formula.
 * Kernel: harness/tquad.h (tquad_compute).                                        */
#include "estimator.h"

#include "../harness/tquad.h"

static int taubin_quad_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    return tquad_compute(m, n, out, 0);
}

const estimator est_taubin_quad = {
    .name = "taubin_quad",
    .kind = EST_TENSOR,
    .compute = taubin_quad_compute,
    .needs_normal = 1,
    .description = "Taubin tensor by exact quadrature, tangent weights, edge angles (Langer et al. 2007)",
};
