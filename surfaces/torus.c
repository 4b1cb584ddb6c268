/* torus.c: the torus of the paper's curvature tensor experiment (Table 1).
 *
 *   X(u, v) = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v),
 *   u = longitude about the z axis, v = angle around the tube, both periodic on
 *   [0, 2 pi); centre radius R = 2 (parameter "R"), tube radius r = 1 ("r"),
 *   valid for r > 0 and R > r (no self-intersection).  Closed, Euler characteristic 0.
 *   Xu x Xv = r (R + r cos v) n with the outward normal
 *   n = (cos v cos u, cos v sin u, sin v)   (away from the tube's centre circle).
 *   k1 = 1/r (meridian, d1 along Xv),  k2 = cos v / (R + r cos v) (parallel),
 *   H = (R + 2 r cos v) / (2 r (R + r cos v)),  K = cos v / (r (R + r cos v)),
 *   so with R = 2, r = 1:  K runs from -1 (v = pi) to 1/3 (v = 0).
 *   Area 4 pi^2 R r.
 * The truth comes from the exact derivatives through shape_from_derivs.
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", 2007, Sec. 4.3 and Table 1 (63 x 63 = 3969 vertices); forms:
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 3-3. */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int torus_check(const double *par)
{
    double R = par[0], r = par[1];
    if (!(r > 0.0 && isfinite(r)))
        HX_ERROR(HX_EINVAL, "surface torus: r = %g out of range; valid: r > 0", r);
    if (!(R > r && isfinite(R)))
        HX_ERROR(HX_EINVAL, "surface torus: R = %g out of range; valid: R > r = %g", R, r);
    return HX_OK;
}

static void torus_eval(const double *par, double u, double v, surf_point *p)
{
    double R = par[0], r = par[1];
    double cu = cos(u), su = sin(u), cv = cos(v), sv = sin(v);
    double rho = R + r * cv; /* distance from the z axis */
    /* Position and outward normal. */
    p->x[0] = rho * cu;
    p->x[1] = rho * su;
    p->x[2] = r * sv;
    p->n[0] = cv * cu;
    p->n[1] = cv * su;
    p->n[2] = sv;
    /* Exact first and second derivatives. */
    const double xu[3] = {-rho * su, rho * cu, 0.0};
    const double xv[3] = {-r * sv * cu, -r * sv * su, r * cv};
    const double xuu[3] = {-rho * cu, -rho * su, 0.0};
    const double xuv[3] = {r * sv * su, -r * sv * cu, 0.0};
    const double xvv[3] = {-r * cv * cu, -r * cv * su, -r * sv};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
}

/* x alone: the same expressions as torus_eval, so the same bits. */
static void torus_position(const double *par, double u, double v, double x[3])
{
    double R = par[0], r = par[1];
    double rho = R + r * cos(v);
    x[0] = rho * cos(u);
    x[1] = rho * sin(u);
    x[2] = r * sin(v);
}

const surface surf_torus = {
    .name = "torus",
    .description = "torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v), R = 2, r = 1, "
                   "outward normal, periodic in u and v (paper Table 1)",
    .u0 = 0.0, .u1 = 2.0 * HX_PI, .v0 = 0.0, .v1 = 2.0 * HX_PI,
    .periodic_u = 1, .periodic_v = 1,
    .closed = 1, .euler = 0,
    .npar = 2,
    .par_names = {"R", "r"},
    .par_default = {2.0, 1.0},
    .check = torus_check,
    .eval = torus_eval,
    .position = torus_position,
};
