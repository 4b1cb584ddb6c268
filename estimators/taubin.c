/* taubin.c: curvature tensor by Taubin's classic area-weighted quadrature.
 *
 *   M = sum_j w_j k_j T_j T_j^T,   k_j = -2 <a_j, n> / |a_j|^2   (docs/conventions.md sign),
 *   T_j = unit projection of the edge a_j = Q_j - P onto the tangent plane of n,
 *   w_j ~ area(P, Q_{j-1}, Q_j) + area(P, Q_j, Q_{j+1})  (the faces incident to
 *         edge j), normalised so that sum_j w_j = 1.
 * M restricted to the tangent plane (2x2 in an orthonormal frame e1, e2) has the
 * eigenvalues m1 >= m2 of (1/2pi) Int kappa t t^T = (3k1+k2)/8, (k1+3k2)/8, so
 *   k1 = 3 m1 - m2,  k2 = 3 m2 - m1,  d1 = the eigenvector of m1;  H = (k1+k2)/2, K = k1 k2.
 * Taubin, "Estimating the tensor of curvature of a surface from a polyhedral
 * approximation", ICCV 1995 (the matrix M_v, its face-area weights, and the
 * eigenvalue relations k1 = 3 m1 - m2, k2 = 3 m2 - m1; equation numbers not checked).
 * The area weights are not an exact quadrature of the integral, so the method is
 * inaccurate by nature (paper Table 1: RMS H 0.082, K 0.38 on the 63x63 torus);
 * it is implemented as published, not tuned.  Interior vertices only (NaN elsewhere). */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/tensor2.h"
#include "../harness/vloop.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
    const mesh *m;
    const double *n;
    est_out *out;
} taubin_ctx;

/* Per-thread scratch: k, (a slot for angles, unused), tangents (3 cap), weights. */
static size_t taubin_size(const void *ctx)
{
    const taubin_ctx *c = ctx;
    return vloop_doubles_size(6 * (size_t) c->m->max_valence);
}

static const vloop_type taubin_scratch = {"taubin scratch", taubin_size, NULL, NULL};

static void taubin_vertex(const void *ctx, void *scratch, size_t i)
{
    const taubin_ctx *c = ctx;
    const mesh *m = c->m;
    int cap = m->max_valence;
    double *k = scratch, *t = k ? k + 2 * cap : NULL, *w = k ? k + 5 * cap : NULL;
    int deg = k ? fan_load(m, i, c->n + 3 * i, 0, k, NULL, t, cap) : -1;
    if (deg < 0) {
        t2_nan(c->out, i);
        return;
    }
    /* Face areas A_j of (P, Q_j, Q_{j+1}); edge weight w_j = A_{j-1} + A_j. */
    const int *r = m->ring + m->ring_off[i];
    vec3 P = v3_load(m->x + 3 * i);
    vec3 a0 = v3_sub(v3_load(m->x + 3 * r[0]), P), a = a0;
    for (int j = 0; j < deg; j++) {
        vec3 b = j + 1 < deg ? v3_sub(v3_load(m->x + 3 * r[j + 1]), P) : a0;
        w[j] = 0.5 * v3_norm(v3_cross(a, b));
        a = b;
    }
    double A_prev = w[deg - 1], wsum = 0.0;
    for (int j = 0; j < deg; j++) {
        double A_j = w[j];
        w[j] = A_prev + A_j;
        wsum += w[j];
        A_prev = A_j;
    }
    /* M = sum_j w_j k_j T_j T_j^T in the tangent frame (Taubin 1995). */
    vec3 nv = v3_load(c->n + 3 * i), e1, e2;
    t2_frame(nv, &e1, &e2);
    double M[3];
    t2_sum(deg, t, w, wsum, k, 0.0, e1, e2, M);
    /* Eigenvalues m1 >= m2 -> principal curvatures (Taubin 1995). */
    t2_taubin(c->out, i, M, e1, e2);
}

static int taubin_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    taubin_ctx c = {m, n, out};
    int status;
    VLOOP_RUN(status, m, &c, &taubin_scratch, taubin_vertex);
    return status;
}

const estimator est_taubin = {
    .name = "taubin",
    .kind = EST_TENSOR,
    .compute = taubin_compute,
    .needs_normal = 1,
    .description = "Taubin tensor, classic incident-face-area weights (Taubin 1995)",
};
