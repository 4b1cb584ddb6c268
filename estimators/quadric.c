/* quadric.c: curvature tensor and normal from a least-squares quadric height fit
 * (no normals needed), over the one-ring or the k-ring.
 *
 *   Z = a X^2 + b X Y + c Y^2 + d X + e Y        (no constant: the fit passes through P)
 * in the local frame (t1, t2, n) at the vertex P, n the unit area-weighted normal of P's
 * fan (harness/fit.h), least squares (5 unknowns) over
 *   rings = 1 (the default): the one-ring; the two-ring instead when the one-ring has
 *           fewer than 6 vertices or its system is rank deficient;
 *   rings = k >= 2: the k-ring.
 * H, K, k1 >= k2, d1 and the normal are those of the fitted graph at (0, 0), from its
 * fundamental forms with the linear terms (fx = d, fy = e: the fitted normal is tilted
 * from n), so the fit is exact when the surface, written as a height over the frame,
 * is such a quadric.  Sign: docs/conventions.md for the +n side (the mesh's normal side).
 * Boundary vertices get the fit of their open fan.  NaN when no fit is possible.
 * The classical local quadric fit: Hamann, "Curvature approximation for triangulated
 * surfaces", Computing Suppl. 8, 1993.  libigl's principal_curvature fits the same
 * five-term quadric, but over k rings (5 by default, never fewer than 2) and in a
 * frame of its own (the neighbourhood's average normal) with a different evaluation,
 * so quadric(rings=5) is the same kind of fit, not libigl's numbers; the default
 * one-ring fit is not what libigl does.  Normal source: "stable_mean@quadric".      */
#include "estimator.h"

#include "../harness/fit.h"

static const hx_param quadric_params[] = {
    {"rings", HX_PARAM_INT, 1, 1, 6, NULL,
     "1: the one-ring (two-ring fallback); k >= 2: the k-ring"},
};

static void quadric_support(const double *par, est_support *s)
{
    s->kind = EST_SUPPORT_RINGS;
    s->size = par[0] < 2 ? 2 : par[0];
}

static int quadric_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) n;
    int k = (int) par[0];
    if (k <= 1)
        return fit_estimate(m, out, 2, 0, FIT_HOOD_RING1_ELSE_RING2, 2);
    return fit_estimate(m, out, 2, 0, FIT_HOOD_RINGS, k);
}

const estimator est_quadric = {
    .name = "quadric",
    .kind = EST_TENSOR,
    .compute = quadric_compute,
    .params = quadric_params,
    .nparam = 1,
    .support = quadric_support,
    .needs_normal = 0,
    .gives_normal = 1,
    .description = "quadric height fit z = ax^2+bxy+cy^2+dx+ey, one-ring (two-ring fallback) or k rings, area-normal frame",
};
