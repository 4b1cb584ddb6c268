/* fan.c: normal curvatures, fan angles and tangent weights of one-rings (see fan.h).
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", Sec. 3.2 (eqs. 5, 6) and Sec. 3.3.                                 */
#include "fan.h"

#include "hx.h"
#include "vec3.h"
#include "vloop.h"

#include <math.h>
#include <stdlib.h>

int fan_load(const mesh *m, size_t i, const double n[3], int use_beta, double *k, double *ang,
             double *t, int cap)
{
    if (m->vflag[i] != 0)
        return -1;
    int deg = mesh_ring_len(m, i);
    if (deg < 3 || deg > cap)
        return -1;
    const int *r = m->ring + m->ring_off[i];
    vec3 P = v3_load(m->x + 3 * i), nv = v3_load(n);
    vec3 a0 = v3_sub(v3_load(m->x + 3 * r[0]), P);
    vec3 a = a0;
    for (int j = 0; j < deg; j++) {
        vec3 b = j + 1 < deg ? v3_sub(v3_load(m->x + 3 * r[j + 1]), P) : a0;
        /* Normal curvature along the edge: k_j = -2 <a_j, n> / |a_j|^2. */
        k[j] = -2.0 * v3_dot(a, nv) / v3_norm2(a);
        /* Angle to the next direction: edges (alpha) or tangent projections (beta).
         * <n, p_j x p_{j+1}> = <n, a_j x a_{j+1}>: the normal parts drop out.      */
        if (!ang) {
            /* angles not wanted (classic Taubin) */
        } else if (use_beta) {
            vec3 p = v3_reject(a, nv), q = v3_reject(b, nv);
            ang[j] = atan2(v3_dot(nv, v3_cross(a, b)), v3_dot(p, q));
        } else {
            ang[j] = v3_angle(a, b);
        }
        /* Unit tangent direction of edge j. */
        if (t)
            v3_store(t + 3 * j, v3_unit(v3_reject(a, nv)));
        a = b;
    }
    return deg;
}

double fan_tan_weights(int deg, const double *ang, double mult, double *w)
{
    /* Raw weights tan(mult ang_{j-1}) + tan(mult ang_j) (eq. 5 for mult 1, eq. 6 for 2). */
    double tan_prev = tan(mult * ang[deg - 1]), sum = 0.0;
    for (int j = 0; j < deg; j++) {
        double tan_j = tan(mult * ang[j]);
        w[j] = tan_prev + tan_j;
        sum += w[j];
        tan_prev = tan_j;
    }
    /* Normalise to sum 1 (non-finite when the sum vanishes: counted by the runner). */
    for (int j = 0; j < deg; j++)
        w[j] /= sum;
    return sum;
}

double fan_gauss_quad(int deg, const double *k, const double *w, const double *wt, double *H)
{
    /* Quadratures of kappa (weights w, eq. 5) and of kappa, kappa^2 (weights wt, eq. 6). */
    double h = 0.0, s1 = 0.0, s2 = 0.0;
    for (int j = 0; j < deg; j++) {
        h += w[j] * k[j];
        s1 += wt[j] * k[j];
        s2 += wt[j] * k[j] * k[j];
    }
    if (H)
        *H = h;
    /* Theorem 3.3: the H terms cancel the frequency-2 error of the wt quadrature. */
    return 3.0 * h * h - 2.0 * s2 + 4.0 * h * (s1 - h);
}

typedef struct {
    const mesh *m;
    const double *n;
    double *dst;
    int use_beta, what;
} fan_tangent_ctx;

/* Per-thread scratch: k, angles, w, w~ (+1 each: cap may be 0). */
static size_t fan_tangent_size(const void *ctx)
{
    const fan_tangent_ctx *c = ctx;
    return vloop_doubles_size(4 * ((size_t) c->m->max_valence + 1));
}

static const vloop_type fan_tangent_scratch = {"tangent weight scratch", fan_tangent_size, NULL, NULL};

static void fan_tangent_vertex(const void *ctx, void *scratch, size_t i)
{
    const fan_tangent_ctx *c = ctx;
    int cap = c->m->max_valence;
    size_t stride = (size_t) cap + 1;
    double *k = scratch, *ang = k ? k + stride : NULL, *w = k ? k + 2 * stride : NULL;
    double *wt = k ? k + 3 * stride : NULL;
    int deg = k ? fan_load(c->m, i, c->n + 3 * i, c->use_beta, k, ang, NULL, cap) : -1;
    if (deg < 0) {
        c->dst[i] = (double) NAN;
        return;
    }
    /* Weights of eq. (5); H by Theorem 3.2. */
    fan_tan_weights(deg, ang, 1.0, w);
    if (c->what != FAN_GAUSS) {
        double H = 0.0;
        for (int j = 0; j < deg; j++)
            H += w[j] * k[j];
        c->dst[i] = H;
        return;
    }
    /* Weights of eq. (6), then Theorem 3.3. */
    fan_tan_weights(deg, ang, 2.0, wt);
    c->dst[i] = fan_gauss_quad(deg, k, w, wt, NULL);
}

int fan_tangent_compute(const mesh *m, const double *n, est_out *out, int use_beta, int what)
{
    fan_tangent_ctx c = {m, n, what == FAN_GAUSS ? out->K : out->H, use_beta, what};
    int status;
    VLOOP_RUN(status, m, &c, &fan_tangent_scratch, fan_tangent_vertex);
    return status;
}
