/* tquad.c: Taubin tensor by exact quadrature with raw tangent weights (see tquad.h).
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", 2007, Sec. 3.2 (eqs. 5, 6, the Taubin integral (4)); the tensor
 * formula is derived in docs/methods.md ("Quadratures").                      */
#include "tquad.h"

#include "fan.h"
#include "hx.h"
#include "tensor2.h"
#include "vloop.h"

#include <stdlib.h>

typedef struct {
    const mesh *m;
    const double *n;
    est_out *out;
    int use_beta;
} tquad_ctx;

/* Per-thread scratch: k, angles, tangents (3 cap), w, w~. */
static size_t tquad_size(const void *ctx)
{
    const tquad_ctx *c = ctx;
    return vloop_doubles_size(7 * (size_t) c->m->max_valence);
}

static const vloop_type tquad_scratch = {"tquad scratch", tquad_size, NULL, NULL};

static void tquad_vertex(const void *ctx, void *scratch, size_t i)
{
    const tquad_ctx *c = ctx;
    const mesh *m = c->m;
    int cap = m->max_valence;
    double *k = scratch, *ang = k ? k + cap : NULL, *t = k ? k + 2 * cap : NULL;
    double *w = k ? k + 5 * cap : NULL, *wg = k ? k + 6 * cap : NULL;
    int deg = k ? fan_load(m, i, c->n + 3 * i, c->use_beta, k, ang, t, cap) : -1;
    if (deg < 0) {
        t2_nan(c->out, i);
        return;
    }
    /* Tangent weights (eq. 5) give H; the doubled-angle weights w~ (eq. 6). */
    fan_tan_weights(deg, ang, 1.0, w);
    fan_tan_weights(deg, ang, 2.0, wg);
    double H = 0.0, Sk = 0.0;
    for (int j = 0; j < deg; j++) {
        H += w[j] * k[j];
        Sk += wg[j] * k[j];
    }
    /* M = sum w~_j (k_j - H) t_j t_j^T + (H - Sk/2) I in the frame (e1, e2). */
    vec3 nv = v3_load(c->n + 3 * i), e1, e2;
    t2_frame(nv, &e1, &e2);
    double M[3];
    t2_sum(deg, t, wg, 1.0, k, H, e1, e2, M);
    M[0] += H - 0.5 * Sk;
    M[2] += H - 0.5 * Sk;
    /* Eigenvalues m1 >= m2 -> principal curvatures (Taubin 1995). */
    t2_taubin(c->out, i, M, e1, e2);
}

int tquad_compute(const mesh *m, const double *n, est_out *out, int use_beta)
{
    tquad_ctx c = {m, n, out, use_beta};
    int status;
    VLOOP_RUN(status, m, &c, &tquad_scratch, tquad_vertex);
    return status;
}
