/* helicoid.c: the helicoid, a ruled minimal surface.
 *
 *   X(u, v) = (u cos v, u sin v, c v),
 *   u = signed distance from the axis in [-1, 1], v = turning angle in
 *   [-pi/2, pi/2] (half a turn); pitch parameter c = 1 (parameter "c", rise 2 pi c
 *   per turn), valid for c > 0.
 *   Xu x Xv = (c sin v, -c cos v, u), n = (c sin v, -c cos v, u) / sqrt(c^2 + u^2).
 *   H = 0,  K = -c^2 / (c^2 + u^2)^2,  k1 = -k2 = c / (c^2 + u^2); the principal
 *   directions bisect the rulings (Xu) and the helices (Xv).
 * The truth comes from the exact derivatives through shape_from_derivs.
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 3-5. */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int helicoid_check(const double *par)
{
    if (!(par[0] > 0.0 && isfinite(par[0])))
        HX_ERROR(HX_EINVAL, "surface helicoid: c = %g out of range; valid: c > 0", par[0]);
    return HX_OK;
}

static void helicoid_eval(const double *par, double u, double v, surf_point *p)
{
    double c = par[0];
    double cv = cos(v), sv = sin(v), W = sqrt(c * c + u * u);
    /* Position and normal along Xu x Xv. */
    p->x[0] = u * cv;
    p->x[1] = u * sv;
    p->x[2] = c * v;
    p->n[0] = c * sv / W;
    p->n[1] = -c * cv / W;
    p->n[2] = u / W;
    /* Exact first and second derivatives. */
    const double xu[3] = {cv, sv, 0.0};
    const double xv[3] = {-u * sv, u * cv, c};
    const double xuu[3] = {0.0, 0.0, 0.0};
    const double xuv[3] = {-sv, cv, 0.0};
    const double xvv[3] = {-u * cv, -u * sv, 0.0};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
}

/* x alone: the same expressions as helicoid_eval, so the same bits. */
static void helicoid_position(const double *par, double u, double v, double x[3])
{
    x[0] = u * cos(v);
    x[1] = u * sin(v);
    x[2] = par[0] * v;
}

const surface surf_helicoid = {
    .name = "helicoid",
    .description = "helicoid (u cos v, u sin v, c v), c = 1, u in [-1, 1], v in [-pi/2, pi/2], "
                   "H = 0",
    .u0 = -1.0, .u1 = 1.0, .v0 = -0.5 * HX_PI, .v1 = 0.5 * HX_PI,
    .npar = 1,
    .par_names = {"c"},
    .par_default = {1.0},
    .check = helicoid_check,
    .eval = helicoid_eval,
    .position = helicoid_position,
};
