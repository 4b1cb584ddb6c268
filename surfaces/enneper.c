/* enneper.c: Enneper's minimal surface, the paper's error-distribution experiment.
 *
 *   X(u, v) = (u - u^3/3 + u v^2,  v - v^3/3 + v u^2,  u^2 - v^2)
 *   over the square (u, v) in [-1, 1]^2 (fixed, no parameters; the paper does not
 *   give its domain, only that the mesh has 320 boundary vertices, which an
 *   81 x 81 grid has).  The surface is embedded for u^2 + v^2 < 3, so the square
 *   and a neighbourhood of it are free of self-intersections.
 *   Xu x Xv = (1 + u^2 + v^2) (-2u, 2v, 1 - u^2 - v^2), |Xu x Xv| = (1 + u^2 + v^2)^2,
 *   n = (-2u, 2v, 1 - u^2 - v^2) / (1 + u^2 + v^2)   (n = +z at the origin),
 *   H = 0,  K = -4 / (1 + u^2 + v^2)^4,  k1 = -k2 = 2 / (1 + u^2 + v^2)^2.
 * The truth comes from the exact derivatives through shape_from_derivs.
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", 2007, Sec. 4.2 and Figure 4 (bottom); do Carmo, Differential
 * Geometry of Curves and Surfaces, 1976, sec. 3-5.                        */
#include "surface.h"

#include "../harness/shape.h"

#include <math.h>

static void enneper_eval(const double *par, double u, double v, surf_point *p)
{
    (void) par;
    double uu = u * u, vv = v * v, s = 1.0 + uu + vv;
    /* Position and normal along Xu x Xv. */
    p->x[0] = u - uu * u / 3.0 + u * vv;
    p->x[1] = v - vv * v / 3.0 + v * uu;
    p->x[2] = uu - vv;
    p->n[0] = -2.0 * u / s;
    p->n[1] = 2.0 * v / s;
    p->n[2] = (1.0 - uu - vv) / s;
    /* Exact first and second derivatives. */
    const double xu[3] = {1.0 - uu + vv, 2.0 * u * v, 2.0 * u};
    const double xv[3] = {2.0 * u * v, 1.0 - vv + uu, -2.0 * v};
    const double xuu[3] = {-2.0 * u, 2.0 * v, 2.0};
    const double xuv[3] = {2.0 * v, 2.0 * u, 0.0};
    const double xvv[3] = {2.0 * u, -2.0 * v, -2.0};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
}

/* x alone: the same expressions as enneper_eval, so the same bits. */
static void enneper_position(const double *par, double u, double v, double x[3])
{
    (void) par;
    double uu = u * u, vv = v * v;
    x[0] = u - uu * u / 3.0 + u * vv;
    x[1] = v - vv * v / 3.0 + v * uu;
    x[2] = uu - vv;
}

const surface surf_enneper = {
    .name = "enneper",
    .description = "Enneper (u - u^3/3 + u v^2, v - v^3/3 + v u^2, u^2 - v^2) on [-1,1]^2, "
                   "H = 0 (paper Fig. 4 bottom)",
    .u0 = -1.0, .u1 = 1.0, .v0 = -1.0, .v1 = 1.0,
    .eval = enneper_eval,
    .position = enneper_position,
};
