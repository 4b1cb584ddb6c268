/* expgraph.c: the graph of the paper's convergence experiment (Figure 4, top).
 *
 *   z = f(x, y) = c exp(2x + y - y^2),  c = 0.1 (parameter "c"),
 *   over (u, v) = (x, y) in [-2, 1] x [-2, 2]; upward normal n = (-fx, -fy, 1)/W.
 *   fx = 2f, fy = (1 - 2y) f, fxx = 4f, fxy = 2(1 - 2y) f, fyy = ((1 - 2y)^2 - 2) f.
 *   H = -((1 + fy^2) fxx - 2 fx fy fxy + (1 + fx^2) fyy) / (2 W^3),
 *   K = (fxx fyy - fxy^2) / W^4,  W = sqrt(1 + fx^2 + fy^2)   (docs/conventions.md).
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", Sec. 4.1; the same function as Cazals and Pouget 2003.             */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/shape.h"

#include <math.h>

static int expgraph_check(const double *par)
{
    if (!isfinite(par[0]) || fabs(par[0]) > 10.0)
        HX_ERROR(HX_EINVAL, "surface expgraph: c = %g out of range; valid: |c| <= 10", par[0]);
    return HX_OK;
}

static void expgraph_eval(const double *par, double x, double y, surf_point *p)
{
    double f = par[0] * exp(2.0 * x + y - y * y);
    double g = 1.0 - 2.0 * y;
    shape_graph(x, y, f, 2.0 * f, g * f, 4.0 * f, 2.0 * g * f, (g * g - 2.0) * f, p);
}

/* x alone: the same expressions as expgraph_eval, so the same bits. */
static void expgraph_position(const double *par, double u, double v, double x[3])
{
    x[0] = u;
    x[1] = v;
    x[2] = par[0] * exp(2.0 * u + v - v * v);
}

const surface surf_expgraph = {
    .name = "expgraph",
    .description = "graph z = c exp(2x + y - y^2) on [-2,1] x [-2,2], c = 0.1 (paper Fig. 4 top)",
    .u0 = -2.0, .u1 = 1.0, .v0 = -2.0, .v1 = 2.0,
    .npar = 1,
    .par_names = {"c"},
    .par_default = {0.1},
    .check = expgraph_check,
    .eval = expgraph_eval,
    .position = expgraph_position,
};
