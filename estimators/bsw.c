/* bsw.c: mean curvature from the Belkin-Sun-Wang mesh Laplacian of the position.
 *
 * The mesh Laplacian of Belkin, Sun and Wang (2008) applied to the coordinates:
 *   L x(P) = 1 / (4 pi t^2) sum_F (A_F / 3) sum_{Q in F} exp(-|Q - P|^2 / (4 t)) (Q - P)
 *          = 1 / (4 pi t^2) sum_Q A_Q exp(-|Q - P|^2 / (4 t)) (Q - P),
 * A_Q = one third of the area of Q's faces (the barycentric area: the sum over faces
 * regrouped by vertex).  L approximates the Laplace-Beltrami operator of the smooth
 * surface, and Delta x = -2 H n (docs/conventions.md sign: unit sphere, outward n,
 * H = 1), so
 *   H = -<L x(P), N> / 2,   N the unit area-weighted normal of P's fan
 * (the projection, not the norm of L x, so H = 0 stays near 0 without a bias).
 * Kernel width: t = t' e(P)^2, t' the parameter, e(P) the mean length of P's one-ring
 * edges (harness/nbhd.h), so the kernel's standard deviation is sqrt(2 t') e(P).
 * The sum is over the Euclidean ball |Q - P| <= sqrt(48 t') e(P) (nbhd_ball; outside
 * it the kernel is below exp(-12) = 6e-6 of its peak).  A vertex whose ball reaches a
 * boundary vertex gets NaN: the truncated kernel is not the method (this widens the
 * unmeasured band at a boundary to the ball's radius; counted as non-finite).
 * Convergence: BSW prove it for t -> 0 slower than h^2 (t = h^(1/(2.5 + a))); with
 * t proportional to h^2, as here, the continuum error O(t) vanishes, but the
 * quadrature error does so only on regular grids (where the vertex sum of a Gaussian
 * of width ~h is exact up to exp(-4 pi^2 t / h^2)), not on irregular meshes.
 * Belkin, Sun, Wang, "Discrete Laplace operator on meshed surfaces", SoCG 2008, Sec. 3
 * (the mesh Laplacian, eq. 2).                                                       */
#include "estimator.h"

#include "../harness/fit.h"
#include "../harness/nbhd.h"
#include "../harness/vloop.h"

#include <math.h>
#include <stdlib.h>

static const hx_param bsw_params[] = {
    {"t", HX_PARAM_REAL, 1.0, 0.25, 16.0, NULL,
     "kernel width t in squared mean one-ring edge lengths (std. dev. sqrt(2 t) edges)"},
};

#define BSW_CUT 48.0 /* ball radius^2 = BSW_CUT t: exp(-BSW_CUT / 4) at the edge */

static void bsw_support(const double *par, est_support *s)
{
    s->kind = EST_SUPPORT_RADIUS;
    s->size = sqrt(BSW_CUT * par[0]);
}

typedef struct {
    const mesh *m;
    const double *area; /* barycentric area per vertex */
    double t;           /* t' */
    double *H;
} bsw_ctx;

static size_t bsw_size(const void *ctx)
{
    (void) ctx;
    return sizeof(nbhd);
}

static int bsw_init(const void *ctx, void *s)
{
    return nbhd_init(s, ((const bsw_ctx *) ctx)->m);
}

static void bsw_clear(void *s)
{
    nbhd_free(s);
}

static const vloop_type bsw_scratch = {"bsw scratch", bsw_size, bsw_init, bsw_clear};

static void bsw_vertex(const void *ctx, void *scratch, size_t i)
{
    const bsw_ctx *c = ctx;
    const mesh *m = c->m;
    nbhd *b = scratch;
    c->H[i] = (double) NAN;
    if (!b || m->vflag[i] != 0)
        return;
    vec3 N = fit_area_normal(m, i);
    double e = nbhd_mean_edge(m, i), t = c->t * e * e;
    int n = nbhd_ball(b, i, sqrt(BSW_CUT * c->t));
    if (n <= 0 || !isfinite(N.x) || !(t > 0.0))
        return;
    vec3 P = v3_load(m->x + 3 * i), L = v3(0.0, 0.0, 0.0);
    double i4t = 1.0 / (4.0 * t);
    for (int a = 0; a < n; a++) {
        int q = b->idx[a];
        if (m->vflag[q] != 0)
            return;  /* the ball reaches the boundary */
        vec3 d = v3_sub(v3_load(m->x + 3 * q), P);
        L = v3_add(L, v3_scale(d, c->area[q] * exp(-v3_dot(d, d) * i4t)));
    }
    c->H[i] = -v3_dot(L, N) / (2.0 * 4.0 * HX_PI * t * t);
}

static int bsw_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) n;
    /* Barycentric areas, a third of each face's area to each of its vertices: the
     * mesh's shared cache (mesh_need_bary_area, harness/mesh.h).              */
    const double *area = mesh_need_bary_area(m);
    if (!area)
        return HX_ENOMEM;
    bsw_ctx c = {m, area, par[0], out->H};
    int status;
    VLOOP_RUN(status, m, &c, &bsw_scratch, bsw_vertex);
    return status;
}

const estimator est_bsw = {
    .name = "bsw",
    .kind = EST_MEAN,
    .compute = bsw_compute,
    .params = bsw_params,
    .nparam = 1,
    .support = bsw_support,
    .needs_normal = 0,
    .description = "mesh Laplacian of the position with a Gaussian kernel (Belkin, Sun and Wang 2008)",
};
