/* quadric.c: curvature tensor from a least-squares quadric height fit (no normals).
 *
 *   Z = a X^2 + b X Y + c Y^2 + d X + e Y        (no constant: the fit passes through P)
 * in the local frame (t1, t2, n) at the vertex P, n the unit area-weighted normal of P's
 * fan (harness/fit.h), least squares over the one-ring (5 unknowns); the two-ring is
 * used instead when the one-ring has fewer than 6 vertices or its system is rank
 * deficient.  H, K, k1 >= k2 and d1 are those of the fitted graph at (0, 0), from its
 * fundamental forms with the linear terms (fx = d, fy = e: the fitted normal is tilted
 * from n), so the fit is exact when the surface, written as a height over the frame,
 * is such a quadric.  Sign: docs/conventions.md for the +n side (the mesh's normal side).
 * Boundary vertices get the fit of their open fan.  NaN when no fit is possible.
 * The classical local quadric fit: Hamann, "Curvature approximation for triangulated
 * surfaces", Computing Suppl. 8, 1993; as in libigl's principal_curvature (not used). */
#include "estimator.h"

#include "../harness/fit.h"

static int quadric_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    return fit_estimate(m, out, 2, 0, FIT_HOOD_RING1_ELSE_RING2);
}

const estimator est_quadric = {
    .name = "quadric",
    .kind = EST_TENSOR,
    .compute = quadric_compute,
    .rings = 2,
    .needs_normal = 0,
    .description = "quadric height fit z = ax^2+bxy+cy^2+dx+ey, one-ring (two-ring fallback), area-normal frame",
};
