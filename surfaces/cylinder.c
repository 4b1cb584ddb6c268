/* cylinder.c: a circular cylinder, outward normal.
 *
 *   X(u, v) = (r cos u, r sin u, v),
 *   u = longitude, periodic on [0, 2 pi);  v = height in [-1, 1];
 *   radius r = 1 (parameter "r"), valid for r > 0.
 *   Xu x Xv = r n with the outward normal n = (cos u, sin u, 0).
 *   k1 = 1/r (parallel, d1 along Xu),  k2 = 0 (ruling),  H = 1/(2r),  K = 0.
 * The truth comes from the exact derivatives through shape_from_derivs.
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 3-3.        */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int cylinder_check(const double *par)
{
    if (!(par[0] > 0.0 && isfinite(par[0])))
        HX_ERROR(HX_EINVAL, "surface cylinder: r = %g out of range; valid: r > 0", par[0]);
    return HX_OK;
}

static void cylinder_eval(const double *par, double u, double v, surf_point *p)
{
    double r = par[0];
    double cu = cos(u), su = sin(u);
    /* Position and outward normal. */
    p->x[0] = r * cu;
    p->x[1] = r * su;
    p->x[2] = v;
    p->n[0] = cu;
    p->n[1] = su;
    p->n[2] = 0.0;
    /* Exact first and second derivatives. */
    const double xu[3] = {-r * su, r * cu, 0.0};
    const double xv[3] = {0.0, 0.0, 1.0};
    const double xuu[3] = {-r * cu, -r * su, 0.0};
    const double xuv[3] = {0.0, 0.0, 0.0};
    const double xvv[3] = {0.0, 0.0, 0.0};
    shape_from_derivs(xu, xv, xuu, xuv, xvv, p);
}

/* x alone: the same expressions as cylinder_eval, so the same bits. */
static void cylinder_position(const double *par, double u, double v, double x[3])
{
    double r = par[0];
    x[0] = r * cos(u);
    x[1] = r * sin(u);
    x[2] = v;
}

const surface surf_cylinder = {
    .name = "cylinder",
    .description = "cylinder (r cos u, r sin u, v), r = 1, v in [-1, 1], u periodic, "
                   "outward normal, K = 0",
    .u0 = 0.0, .u1 = 2.0 * HX_PI, .v0 = -1.0, .v1 = 1.0,
    .periodic_u = 1,
    .npar = 1,
    .par_names = {"r"},
    .par_default = {1.0},
    .check = cylinder_check,
    .eval = cylinder_eval,
    .position = cylinder_position,
};
