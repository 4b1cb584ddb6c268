/* monkeysaddle.c: the monkey saddle, a graph with a flat point.
 *
 *   z = f(x, y) = x^3 - 3 x y^2  over (u, v) = (x, y) in [-1, 1]^2; upward normal
 *   n = (-fx, -fy, 1)/W,  W = sqrt(1 + fx^2 + fy^2).
 *   fx = 3x^2 - 3y^2, fy = -6xy, fxx = 6x, fxy = -6y, fyy = -6x.
 *   H = -((1 + fy^2) fxx - 2 fx fy fxy + (1 + fx^2) fyy) / (2 W^3),
 *   K = (fxx fyy - fxy^2) / W^4 = -36 (x^2 + y^2) / W^4 <= 0   (docs/conventions.md).
 *   The origin is a flat point: k1 = k2 = 0 (an umbilic, d1 = +x).
 * The truth comes from the exact derivatives through shape_graph.
 * do Carmo, Differential Geometry of Curves and Surfaces, 1976, sec. 3-3.  */
#include "surface.h"

#include "../harness/shape.h"

static void monkeysaddle_eval(const double *par, double x, double y, surf_point *p)
{
    (void) par;
    double f = x * x * x - 3.0 * x * y * y;
    double fx = 3.0 * (x * x - y * y), fy = -6.0 * x * y;
    shape_graph(x, y, f, fx, fy, 6.0 * x, -6.0 * y, -6.0 * x, p);
}

/* x alone: the same expressions as monkeysaddle_eval, so the same bits. */
static void monkeysaddle_position(const double *par, double u, double v, double x[3])
{
    (void) par;
    x[0] = u;
    x[1] = v;
    x[2] = u * u * u - 3.0 * u * v * v;
}

const surface surf_monkeysaddle = {
    .name = "monkeysaddle",
    .description = "monkey saddle graph z = x^3 - 3 x y^2 on [-1,1]^2, flat point at the origin",
    .u0 = -1.0, .u1 = 1.0, .v0 = -1.0, .v1 = 1.0,
    .eval = monkeysaddle_eval,
    .position = monkeysaddle_position,
};
