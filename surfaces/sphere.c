/* sphere.c: a latitude band of the sphere of radius r, outward normal.
 *
 *   X(u, v) = r (cos v cos u, cos v sin u, sin v),
 *   u = longitude, periodic on [0, 2 pi);  v = latitude in [-1.3, 1.3] (radians).
 *   The band keeps away from the poles, where this parametrisation degenerates
 *   (Xu = 0), so the sampled surface is an open band with two boundary circles
 *   (closed = 0); eval is regular for |v| < pi/2, which covers perturbed samples.
 *   Radius r = 1 (parameter "r"), valid for r > 0.
 *   Xu x Xv = r^2 cos v n with the outward normal n = X / r.
 *   Umbilic everywhere: k1 = k2 = H = 1/r, K = 1/r^2; d1 = Xu/|Xu| (east), d2 = n x d1.
 *   project: x -> (atan2(y, x) in [0, 2 pi), atan2(z, sqrt(x^2 + y^2))), the radial
 *   projection onto the sphere; it returns latitudes outside the band as they are.
 * The truth comes from the exact derivatives through shape_from_derivs, with k1 and
 * k2 then set to H: sqrt(H^2 - K) would turn round-off in H^2 - K into ~1e-8.
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 2-2.  */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int sphere_check(const double *par)
{
    if (!(par[0] > 0.0 && isfinite(par[0])))
        HX_ERROR(HX_EINVAL, "surface sphere: r = %g out of range; valid: r > 0", par[0]);
    return HX_OK;
}

static void sphere_eval(const double *par, double u, double v, surf_point *p)
{
    double r = par[0];
    double cu = cos(u), su = sin(u), cv = cos(v), sv = sin(v);
    /* Outward normal and position. */
    p->n[0] = cv * cu;
    p->n[1] = cv * su;
    p->n[2] = sv;
    for (int k = 0; k < 3; k++)
        p->x[k] = r * p->n[k];
    /* Exact first and second derivatives. */
    const double xu[3] = {-r * cv * su, r * cv * cu, 0.0};
    const double xv[3] = {-r * sv * cu, -r * sv * su, r * cv};
    const double xuu[3] = {-r * cv * cu, -r * cv * su, 0.0};
    const double xuv[3] = {r * sv * su, -r * sv * cu, 0.0};
    const double xvv[3] = {-r * cv * cu, -r * cv * su, -r * sv};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
    /* Umbilic: k1 = k2 = H exactly; d1 = Xu/|Xu| (east), d2 = n x d1 (north). */
    p->k1 = p->H;
    p->k2 = p->H;
    const double d1[3] = {-su, cu, 0.0};
    const double d2[3] = {-sv * cu, -sv * su, cv};
    for (int k = 0; k < 3; k++) {
        p->d1[k] = d1[k];
        p->d2[k] = d2[k];
    }
}

static int sphere_project(const double *par, const double x[3], double *u, double *v)
{
    (void) par;
    double rxy = hypot(x[0], x[1]);
    if (!(rxy > 0.0))
        HX_ERROR(HX_EINVAL, "surface sphere: point (%g, %g, %g) on the axis has no longitude",
                 x[0], x[1], x[2]);
    double lon = atan2(x[1], x[0]);
    *u = lon < 0.0 ? lon + 2.0 * HX_PI : lon;
    *v = atan2(x[2], rxy);
    return HX_OK;
}

/* x alone: the same expressions as sphere_eval, so the same bits. */
static void sphere_position(const double *par, double u, double v, double x[3])
{
    double r = par[0];
    double cv = cos(v);
    x[0] = r * (cv * cos(u));
    x[1] = r * (cv * sin(u));
    x[2] = r * sin(v);
}

const surface surf_sphere = {
    .name = "sphere",
    .description = "sphere band r (cos v cos u, cos v sin u, sin v), r = 1, latitude v in "
                   "[-1.3, 1.3], u periodic, outward normal",
    .u0 = 0.0, .u1 = 2.0 * HX_PI, .v0 = -1.3, .v1 = 1.3,
    .periodic_u = 1,
    .spherical = 1,
    .npar = 1,
    .par_names = {"r"},
    .par_default = {1.0},
    .check = sphere_check,
    .eval = sphere_eval,
    .position = sphere_position,
    .project = sphere_project,
};
