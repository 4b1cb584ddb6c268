/* ellipsoid.c: a latitude band of a triaxial ellipsoid, outward normal.
 *
 *   X(u, v) = (a cos v cos u, b cos v sin u, c sin v),
 *   u = longitude, periodic on [0, 2 pi);  v = (parametric) latitude in [-1.3, 1.3],
 *   away from the poles where Xu = 0, as for sphere.c (an open band, closed = 0).
 *   Semi-axes a = 1.5, b = 1.0, c = 0.7 (parameters "a", "b", "c"), valid when all
 *   are > 0.
 *   Xu x Xv = cos v (b c cos v cos u, a c cos v sin u, a b sin v)
 *           = a b c cos v (x/a^2, y/b^2, z/c^2),  so n = g/|g| with g = (x/a^2, y/b^2,
 *   z/c^2) is outward.  With s = x^2/a^4 + y^2/b^4 + z^2/c^4 = |g|^2:
 *   K = 1 / (a^2 b^2 c^2 s^2),
 *   H = (a^2 + b^2 + c^2 - x^2 - y^2 - z^2) / (2 a^2 b^2 c^2 s^(3/2)).
 *   For a > b > c the four umbilics lie in the plane y = 0 at
 *   x^2 = a^2 (a^2 - b^2)/(a^2 - c^2), z^2 = c^2 (b^2 - c^2)/(a^2 - c^2), i.e. at
 *   u = 0 or pi, |v| = 0.568 for the defaults: inside the band.
 * The truth comes from the exact derivatives through shape_from_derivs.
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 3-3. */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int ellipsoid_check(const double *par)
{
    static const char *const names[3] = {"a", "b", "c"};
    for (int k = 0; k < 3; k++)
        if (!(par[k] > 0.0 && isfinite(par[k])))
            HX_ERROR(HX_EINVAL, "surface ellipsoid: %s = %g out of range; valid: %s > 0",
                     names[k], par[k], names[k]);
    return HX_OK;
}

static void ellipsoid_eval(const double *par, double u, double v, surf_point *p)
{
    double a = par[0], b = par[1], c = par[2];
    double cu = cos(u), su = sin(u), cv = cos(v), sv = sin(v);
    /* Position and outward normal (the gradient of x^2/a^2 + y^2/b^2 + z^2/c^2). */
    p->x[0] = a * cv * cu;
    p->x[1] = b * cv * su;
    p->x[2] = c * sv;
    double g[3] = {b * c * cv * cu, a * c * cv * su, a * b * sv};
    double glen = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int k = 0; k < 3; k++)
        p->n[k] = g[k] / glen;
    /* Exact first and second derivatives. */
    const double xu[3] = {-a * cv * su, b * cv * cu, 0.0};
    const double xv[3] = {-a * sv * cu, -b * sv * su, c * cv};
    const double xuu[3] = {-a * cv * cu, -b * cv * su, 0.0};
    const double xuv[3] = {a * sv * su, -b * sv * cu, 0.0};
    const double xvv[3] = {-a * cv * cu, -b * cv * su, -c * sv};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
}

/* x alone: the same expressions as ellipsoid_eval, so the same bits. */
static void ellipsoid_position(const double *par, double u, double v, double x[3])
{
    double a = par[0], b = par[1], c = par[2];
    double cv = cos(v);
    x[0] = a * cv * cos(u);
    x[1] = b * cv * sin(u);
    x[2] = c * sin(v);
}

const surface surf_ellipsoid = {
    .name = "ellipsoid",
    .description = "ellipsoid band (a cos v cos u, b cos v sin u, c sin v), a = 1.5, b = 1, "
                   "c = 0.7, v in [-1.3, 1.3], u periodic, outward normal",
    .u0 = 0.0, .u1 = 2.0 * HX_PI, .v0 = -1.3, .v1 = 1.3,
    .periodic_u = 1,
    .spherical = 1,
    .npar = 3,
    .par_names = {"a", "b", "c"},
    .par_default = {1.5, 1.0, 0.7},
    .check = ellipsoid_check,
    .eval = ellipsoid_eval,
    .position = ellipsoid_position,
};
