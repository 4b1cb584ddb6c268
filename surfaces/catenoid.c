/* catenoid.c: the catenoid, a minimal surface of revolution.
 *
 *   X(u, v) = (c cosh(v/c) cos u, c cosh(v/c) sin u, v),
 *   u = longitude, periodic on [0, 2 pi);  v = height in [-1, 1];
 *   neck radius c = 1 (parameter "c"), valid for c > 0.
 *   Xu x Xv = c cosh(v/c) (cos u, sin u, -sinh(v/c)), so the normal
 *   n = (cos u, sin u, -sinh(v/c)) / cosh(v/c) points away from the axis.
 *   k1 = 1/(c cosh^2(v/c)) (parallel, d1 along Xu),  k2 = -k1 (meridian),
 *   H = 0,  K = -1 / (c^2 cosh^4(v/c)).
 * The truth comes from the exact derivatives through shape_from_derivs.
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 3-5. */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int catenoid_check(const double *par)
{
    if (!(par[0] > 0.0 && isfinite(par[0])))
        HX_ERROR(HX_EINVAL, "surface catenoid: c = %g out of range; valid: c > 0", par[0]);
    return HX_OK;
}

static void catenoid_eval(const double *par, double u, double v, surf_point *p)
{
    double c = par[0];
    double cu = cos(u), su = sin(u), ch = cosh(v / c), sh = sinh(v / c);
    /* Position and normal away from the axis. */
    p->x[0] = c * ch * cu;
    p->x[1] = c * ch * su;
    p->x[2] = v;
    p->n[0] = cu / ch;
    p->n[1] = su / ch;
    p->n[2] = -sh / ch;
    /* Exact first and second derivatives. */
    const double xu[3] = {-c * ch * su, c * ch * cu, 0.0};
    const double xv[3] = {sh * cu, sh * su, 1.0};
    const double xuu[3] = {-c * ch * cu, -c * ch * su, 0.0};
    const double xuv[3] = {-sh * su, sh * cu, 0.0};
    const double xvv[3] = {ch * cu / c, ch * su / c, 0.0};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
}

/* x alone: the same expressions as catenoid_eval, so the same bits. */
static void catenoid_position(const double *par, double u, double v, double x[3])
{
    double c = par[0];
    double ch = cosh(v / c);
    x[0] = c * ch * cos(u);
    x[1] = c * ch * sin(u);
    x[2] = v;
}

const surface surf_catenoid = {
    .name = "catenoid",
    .description = "catenoid (c cosh(v/c) cos u, c cosh(v/c) sin u, v), c = 1, v in [-1, 1], "
                   "u periodic, normal away from the axis, H = 0",
    .u0 = 0.0, .u1 = 2.0 * HX_PI, .v0 = -1.0, .v1 = 1.0,
    .periodic_u = 1,
    .npar = 1,
    .par_names = {"c"},
    .par_default = {1.0},
    .check = catenoid_check,
    .eval = catenoid_eval,
    .position = catenoid_position,
};
