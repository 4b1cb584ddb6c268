/* jet.c: curvature tensor and normal from an osculating jet of degree 2, 3 or 4
 * fitted over the k-ring (the general jet; jet2 and jet3 are degree 2 and 3 on the
 * two-ring, the defaults' names).
 *
 *   Z = sum_{0 <= i+j <= d} c_ij X^i Y^j     ((d + 1)(d + 2)/2 unknowns: 6, 10, 15)
 * in the local frame (t1, t2, n0) at the vertex P, n0 the unit area-weighted normal of
 * P's fan (a first estimate only: the linear terms correct it), least squares over the
 * k-ring and P itself with X, Y scaled by the neighbourhood radius (harness/fit.h).
 * H, K, k1 >= k2, d1 and the normal are those of the fitted graph at (0, 0), i.e. at
 * the projection of P on the jet along n0, from its fundamental forms
 *   fx = c_10, fy = c_01, fxx = 2 c_20, fxy = c_11, fyy = 2 c_02.
 * Exact when the surface, as a height over the frame, is a polynomial of degree <= d.
 * A degree-d jet gives order-k coefficients with error O(h^(d-k+1)) (Cazals and
 * Pouget, Sec. 3, for a fit whose points are O(h) from P), so curvature errors are
 * O(h^(d-1)) and normal errors O(h^d), without exact normals; more rings widen the
 * neighbourhood (more points, a larger constant).  Sign: docs/conventions.md for the
 * +n0 side.  NaN with fewer points than unknowns (the degree-4 jet needs 15: the
 * one-ring never suffices) or a rank-deficient system; boundary vertices get the fit
 * of their partial k-ring.  Normal source: "stable_mean@jet(degree=4)" (gives_normal).
 * Cazals and Pouget, "Estimating differential quantities using polynomial fitting of
 * osculating jets", SGP 2003, Secs. 3-4; CAGD 22(2), 2005.                          */
#include "estimator.h"

#include "../harness/fit.h"

static const hx_param jet_params[] = {
    {"degree", HX_PARAM_INT, 3, 2, 4, NULL, "degree d of the fitted jet (2, 3 or 4)"},
    {"rings", HX_PARAM_INT, 2, 1, 6, NULL, "fit over the k-ring of the vertex, k = rings"},
};

static void jet_support(const double *par, est_support *s)
{
    s->kind = EST_SUPPORT_RINGS;
    s->size = par[1];
}

static int jet_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) n;
    return fit_estimate(m, out, (int) par[0], 1, FIT_HOOD_RINGS_CENTRE, (int) par[1]);
}

const estimator est_jet = {
    .name = "jet",
    .kind = EST_TENSOR,
    .compute = jet_compute,
    .params = jet_params,
    .nparam = 2,
    .support = jet_support,
    .needs_normal = 0,
    .gives_normal = 1,
    .description = "osculating jet of degree 2-4 over the k-ring, area-normal frame (Cazals and Pouget 2003)",
};
