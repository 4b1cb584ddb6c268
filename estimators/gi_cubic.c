/* gi_cubic.c: curvature tensor by the Goldfeather-Interrante cubic fit.
 *
 * In the local frame (e1, e2, n) of the supplied vertex normal n at P, each one-ring
 * neighbour Q_j gives (x_j, y_j, z_j) = (<a_j,e1>, <a_j,e2>, <a_j,n>), a_j = Q_j - P,
 * and its supplied normal n_j = (a_j, b_j, c_j) in the same frame.  Fit
 *   z = A/2 x^2 + B x y + C/2 y^2 + D x^3 + E x^2 y + F x y^2 + G y^3
 * by least squares to the positions and the normals:
 *   z(x_j, y_j) = z_j,   z_x(x_j, y_j) = -a_j / c_j,   z_y(x_j, y_j) = -b_j / c_j,
 * 3 m rows for m neighbours, 7 unknowns (harness/lsq.h: scaled normal equations by
 * Cholesky, the pivoted QR when they are ill-conditioned; a fit of rank < 7 gives
 * NaN).  Lengths are divided by the
 * ring's mean edge length l first (x' = x/l, y' = y/l, z' = z/l; then A = A'/l):
 * the position rows are lengths and the normal rows slopes, so without a length
 * unit their relative weight, and with it the fit, would change when the mesh is
 * scaled.  The paper's unscaled system is the case l = 1; exact cubics stay exact.  The Weingarten matrix of the
 * fitted graph at the origin is W = [[A, B], [B, C]]; in the sign of docs/conventions.md (z =
 * A/2 x^2 with upward n has kappa = -A) the shape operator is S = -W, so
 *   k1 >= k2 = eigenvalues of -W,  d1 = its eigenvector of k1,  H = (k1+k2)/2, K = k1 k2.
 * Goldfeather and Interrante, "A novel cubic-order algorithm for approximating
 * principal direction vectors", ACM TOG 23(1), 2004 (the cubic-order fit to the
 * one-ring positions and normals; section numbers not checked).  Uses the supplied normals at P and at every
 * neighbour.  A neighbour whose normal is not on the positive side of the tangent
 * plane (c_j <= 0: slope infinite) contributes only its position row.  Needs at
 * least 3 neighbours; boundary vertices are fitted too (their open fan), non-manifold
 * and isolated vertices get NaN.                                                   */
#include "estimator.h"

#include "../harness/lsq.h"
#include "../harness/tensor2.h"
#include "../harness/vloop.h"

#include <math.h>
#include <stdlib.h>

#define GI_NCOEF 7
/* Relative singular value (after GSL's column balancing) below which the fit is
 * treated as rank deficient: the inherent level of a singular design, not tuned. */
#define GI_RANK_TOL 1e-12

/* Fill the rows of one vertex into X (row-major, GI_NCOEF columns) and y, in
 * lengths divided by *unit (set to the ring's mean edge length); returns the row
 * count, or -1 when an input is not finite.                                      */
static int gi_rows(const mesh *m, const double *n, size_t i, vec3 e1, vec3 e2, vec3 nv, double *X,
                   double *y, double *unit)
{
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i), rows = 0;
    vec3 P = v3_load(m->x + 3 * i);
    /* Length unit: the mean edge length of the ring. */
    double l = 0.0;
    for (int j = 0; j < deg; j++)
        l += v3_norm(v3_sub(v3_load(m->x + 3 * r[j]), P));
    l /= deg;
    *unit = l;
    for (int j = 0; j < deg; j++) {
        vec3 a = v3_scale(v3_sub(v3_load(m->x + 3 * r[j]), P), 1.0 / l), nj = v3_load(n + 3 * r[j]);
        double x = v3_dot(a, e1), yy = v3_dot(a, e2), z = v3_dot(a, nv);
        double na = v3_dot(nj, e1), nb = v3_dot(nj, e2), nc = v3_dot(nj, nv);
        if (!isfinite(x) || !isfinite(yy) || !isfinite(z) || !isfinite(na) || !isfinite(nb) ||
            !isfinite(nc))
            return -1;
        /* Position: z = A/2 x^2 + B xy + C/2 y^2 + D x^3 + E x^2 y + F x y^2 + G y^3. */
        double *p = X + GI_NCOEF * rows;
        p[0] = 0.5 * x * x; p[1] = x * yy; p[2] = 0.5 * yy * yy;
        p[3] = x * x * x; p[4] = x * x * yy; p[5] = x * yy * yy; p[6] = yy * yy * yy;
        y[rows++] = z;
        if (!(nc > 0.0))
            continue;
        /* Normal, x slope: z_x = A x + B y + 3D x^2 + 2E xy + F y^2 = -a/c. */
        p = X + GI_NCOEF * rows;
        p[0] = x; p[1] = yy; p[2] = 0.0;
        p[3] = 3.0 * x * x; p[4] = 2.0 * x * yy; p[5] = yy * yy; p[6] = 0.0;
        y[rows++] = -na / nc;
        /* Normal, y slope: z_y = B x + C y + E x^2 + 2F xy + 3G y^2 = -b/c. */
        p = X + GI_NCOEF * rows;
        p[0] = 0.0; p[1] = x; p[2] = yy;
        p[3] = 0.0; p[4] = x * x; p[5] = 2.0 * x * yy; p[6] = 3.0 * yy * yy;
        y[rows++] = -nb / nc;
    }
    return rows;
}

typedef struct {
    const mesh *m;
    const double *n;
    est_out *out;
    size_t cap;          /* rows of the scratch: 3 per neighbour, at least GI_NCOEF */
} gi_ctx;

/* Per-thread scratch: design matrix (cap by 7), right side, coefficients,
 * least-squares residual.                                                  */
static size_t gi_size(const void *ctx)
{
    const gi_ctx *c = ctx;
    return vloop_doubles_size(c->cap * (GI_NCOEF + 2) + GI_NCOEF);
}

static const vloop_type gi_scratch = {"gi_cubic scratch", gi_size, NULL, NULL};

static void gi_vertex(const void *ctx, void *scratch, size_t i)
{
    const gi_ctx *c = ctx;
    const mesh *m = c->m;
    double *X = scratch;
    if (!X || mesh_ring_len(m, i) < 3) {
        t2_nan(c->out, i);
        return;
    }
    double *y = X + c->cap * GI_NCOEF, *coef = y + c->cap, *resid = coef + GI_NCOEF;
    /* Local frame of the vertex normal. */
    vec3 nv = v3_load(c->n + 3 * i), e1, e2;
    t2_frame(nv, &e1, &e2);
    /* Stack the position and normal equations of the one-ring. */
    double l;
    int rows = gi_rows(m, c->n, i, e1, e2, nv, X, y, &l);
    if (rows < GI_NCOEF) {
        t2_nan(c->out, i);
        return;
    }
    /* Least squares (harness/lsq.h); rank < 7 is a singular fit. */
    if (lsq_solve(X, (size_t) rows, GI_NCOEF, y, coef, resid, GI_RANK_TOL) != 0) {
        t2_nan(c->out, i);
        return;
    }
    /* Shape operator S = -W, W = [[A, B], [B, C]] = [[A', B'], [B', C']] / l
     * (docs/conventions.md sign).                                                        */
    double ev[2], v[2];
    if (t2_eigen(-coef[0] / l, -coef[1] / l, -coef[2] / l, ev, v) != 0) {
        t2_nan(c->out, i);
        return;
    }
    t2_store(c->out, i, ev[0], ev[1], t2_dir(e1, e2, v));
}

static int gi_cubic_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    size_t cap = 3 * (size_t) (m->max_valence > 0 ? m->max_valence : 1);
    if (cap < GI_NCOEF)
        cap = GI_NCOEF;
    gi_ctx c = {m, n, out, cap};
    int status;
    VLOOP_RUN(status, m, &c, &gi_scratch, gi_vertex);
    return status;
}

const estimator est_gi_cubic = {
    .name = "gi_cubic",
    .kind = EST_TENSOR,
    .compute = gi_cubic_compute,
    .needs_normal = 1,
    .description = "cubic fit to one-ring positions and normals (Goldfeather, Interrante 2004)",
};
