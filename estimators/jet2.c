/* jet2.c: curvature tensor from a degree-2 osculating jet fitted over the two-ring.
 *
 *   Z = sum_{0 <= i+j <= 2} c_ij X^i Y^j     (6 unknowns, constant and linear terms included)
 * in the local frame (t1, t2, n) at the vertex P, n the unit area-weighted normal of P's
 * fan (a first normal estimate only: the linear terms correct it), least squares over
 * the two-ring and P itself with X, Y scaled by the neighbourhood radius (harness/fit.h).
 * H, K, k1 >= k2 and d1 are those of the fitted graph at (0, 0), i.e. at the projection
 * of P on the jet along n, from its fundamental forms:
 *   fx = c_10, fy = c_01, fxx = 2 c_20, fxy = c_11, fyy = 2 c_02.
 * Exact when the surface, as a height over the frame, is a polynomial of degree <= 2.
 * Degree-n jets give order-k coefficients with error O(h^(n-k+1)) (Cazals and Pouget,
 * Sec. 3), so curvature errors are O(h^1) here, without exact normals.  Sign: docs/conventions.md
 * for the +n side.  NaN with fewer points than unknowns or a rank-deficient system;
 * boundary vertices get the fit of their partial two-ring.  The same as
 * jet(degree=2) (estimators/jet.c); also a normal source (gives_normal: the fitted
 * graph's normal, error O(h^2)).
 * Cazals and Pouget, "Estimating differential quantities using polynomial fitting of
 * osculating jets", SGP 2003, Secs. 3-4.                                            */
#include "estimator.h"

#include "../harness/fit.h"

static int jet2_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    return fit_estimate(m, out, 2, 1, FIT_HOOD_RINGS_CENTRE, 2);
}

const estimator est_jet2 = {
    .name = "jet2",
    .kind = EST_TENSOR,
    .compute = jet2_compute,
    .rings = 2,
    .needs_normal = 0,
    .gives_normal = 1,
    .description = "degree-2 osculating jet over the two-ring, area-normal frame (Cazals and Pouget 2003)",
};
