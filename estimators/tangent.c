/* tangent.c: mean curvature by the paper's tangent weights, edge angles alpha_j.
 *
 *   H = sum_j w_j k_j,  w_j = (tan alpha_{j-1} + tan alpha_j) / sum_l (tan alpha_{l-1} + tan alpha_l),
 *   k_j = -2 <a_j, n> / |a_j|^2 (docs/conventions.md sign),  alpha_j = angle(a_j, a_{j+1}),
 * with n the normal supplied by the study (exact, or a normal estimator).
 * Langer, Belyaev, Seidel, Theorem 3.2 with beta_j ~ alpha_j (Sec. 3.3, Cor. 3.4).
 * The weights are the raw formula: tan alpha is infinite at 90 degrees, and the
 * denominator can approach zero; such vertices give huge or non-finite values,
 * which the runner counts.  No stabilisation here, by design.
 * Cost: per edge one cross product, one square root and two divisions (tan alpha_j
 * = |a_j x a_{j+1}| / <a_j, a_{j+1}>, no atan2 or tan), which make the divider the
 * bound; so vertices run four at a time in harness/fan.h's AVX lanes when the
 * processor has AVX, two at a time in its SSE2 pairs otherwise (and where a group
 * holds a vertex that is not interior), each lane with exactly the scalar loop's
 * operations: H is bit for bit tangent_vertex's on every path
 * (estimators/test_lanes.c), so no table digit moves.  bin/bench at 1e6 vertices,
 * one thread, on this 2-core machine under load 8: 36.9 -> 15.5 ns per vertex
 * (pairs only: 19.3), touch floor 5.6.  With AVX-512, eight at a time
 * (tangent_vertex8; HX_FAN_LANES caps the width, fan_quad.h): 13.7 .. 14.0 ->
 * 12.7 .. 12.8 ns per vertex, 3.0 -> 2.7 times the touch floor (4.6 ns; bin/bench
 * --sizes 1e6 --only touch,tangent --threads 1, two alternating runs of each
 * build at load 1.2 .. 1.8).                                                     */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fan_quad.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* H at interior vertex i (vflag 0, valence >= 3), one edge at a time. */
static double tangent_vertex(const mesh *m, size_t i, const double *n)
{
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i);
    vec3 P = v3_load(m->x + 3 * i), nv = v3_load(n + 3 * i);
    /* Walk the fan once: tan alpha_{j-1} + tan alpha_j weights k_j. */
    vec3 a0 = v3_sub(v3_load(m->x + 3 * r[0]), P);
    vec3 a = a0, prev = v3_sub(v3_load(m->x + 3 * r[deg - 1]), P);
    double tan_prev = v3_norm(v3_cross(prev, a)) / v3_dot(prev, a);
    double num = 0.0, den = 0.0;
    for (int j = 0; j < deg; j++) {
        vec3 b = j + 1 < deg ? v3_sub(v3_load(m->x + 3 * r[j + 1]), P) : a0;
        double tan_j = v3_norm(v3_cross(a, b)) / v3_dot(a, b);
        double k = -2.0 * v3_dot(a, nv) / v3_norm2(a);
        double w = tan_prev + tan_j;
        num += w * k;
        den += w;
        tan_prev = tan_j;
        a = b;
    }
    return num / den;
}

/* The same for the interior vertices i and i + 1 at once, vertex i in the low lane
 * and i + 1 in the high lane of fan.h's pairs: every lane runs exactly the
 * operations of tangent_vertex in its order (steps j >= its own valence add -0.0,
 * which changes no sum), so both results are bit for bit tangent_vertex's, while
 * one instruction does the arithmetic of both fans and their two dependency
 * chains overlap.                                                                 */
static void tangent_vertex2(const mesh *m, size_t i, const double *n, double *H)
{
    const int *r0 = m->ring + m->ring_off[i], *r1 = m->ring + m->ring_off[i + 1];
    int d0 = mesh_ring_len(m, i), d1 = mesh_ring_len(m, i + 1);
    int dmin = d0 < d1 ? d0 : d1, dmax = d0 < d1 ? d1 : d0;
    const double *x = m->x;
    v3x2 P = v3x2_load(x, (int) i, (int) i + 1), N = v3x2_load(n, (int) i, (int) i + 1);
    f2 m2 = f2_dup(-2.0);
    v3x2 a = v3x2_sub(v3x2_load(x, r0[0], r1[0]), P);
    v3x2 prev = v3x2_sub(v3x2_load(x, r0[d0 - 1], r1[d1 - 1]), P), c = v3x2_cross(prev, a);
    f2 tan_first = f2_div(f2_sqrt(v3x2_dot(c, c)), v3x2_dot(prev, a)), tan_prev = tan_first;
    f2 num = f2_dup(0.0), den = f2_dup(0.0);
    for (int j = 0; j < dmax; j++) {
        /* Successor j + 1, wrapping to entry 0 (a lane past its valence reads
         * entry 0 too; its terms are dropped below).                              */
        int s0 = j + 1 < d0 ? j + 1 : 0, s1 = j + 1 < d1 ? j + 1 : 0;
        v3x2 b = v3x2_sub(v3x2_load(x, r0[s0], r1[s1]), P);
        /* The last step's angle, alpha_{deg-1} of the lane still running, is the
         * first one's: the same operations on the same edges, so the same bits. */
        f2 tan_j = tan_first;
        if (j + 1 < dmax) {
            c = v3x2_cross(a, b);
            tan_j = f2_div(f2_sqrt(v3x2_dot(c, c)), v3x2_dot(a, b));
        }
        f2 k = f2_div(f2_mul(m2, v3x2_dot(a, N)), v3x2_dot(a, a));
        f2 w = f2_add(tan_prev, tan_j), wk = f2_mul(w, k);
        if (j >= dmin) {
            wk = f2_keep(wk, j < d0, j < d1);
            w = f2_keep(w, j < d0, j < d1);
        }
        num = f2_add(num, wk);
        den = f2_add(den, w);
        tan_prev = tan_j;
        a = b;
    }
    f2 h = f2_div(num, den);
    H[i] = f2_lo(h);
    H[i + 1] = f2_hi(h);
}

/* Vertices i and i + 1 (the pair path, or one at a time where one is not interior). */
static void tangent_two(const mesh *m, size_t i, const double *n, double *H)
{
    if (m->vflag[i] == 0 && m->vflag[i + 1] == 0) {
        tangent_vertex2(m, i, n, H);
        return;
    }
    H[i] = m->vflag[i] != 0 ? (double) NAN : tangent_vertex(m, i, n);
    H[i + 1] = m->vflag[i + 1] != 0 ? (double) NAN : tangent_vertex(m, i + 1, n);
}

#ifdef FAN_AVX
/* Four interior vertices i .. i + 3 at once in fan.h's four lanes (x86-64 with AVX,
 * chosen at run time): tangent_vertex2 with four lanes, the same operations per
 * lane in the same order, so the same bits.                                       */
FAN_AVX_FN void tangent_vertex4(const mesh *m, size_t i, const double *n, double *H)
{
    const int *r[4];
    int d[4], dmin, dmax;
    fan_group_rings(m, i, 4, r, d, &dmin, &dmax);
    const double *x = m->x;
    int v = (int) i;
    v3x4 P = v3x4_load(x, v, v + 1, v + 2, v + 3), N = v3x4_load(n, v, v + 1, v + 2, v + 3);
    f4 m2 = f4_dup(-2.0);
    v3x4 a = v3x4_sub(v3x4_load(x, r[0][0], r[1][0], r[2][0], r[3][0]), P);
    v3x4 prev = v3x4_sub(v3x4_load(x, r[0][d[0] - 1], r[1][d[1] - 1], r[2][d[2] - 1], r[3][d[3] - 1]), P);
    v3x4 c = v3x4_cross(prev, a);
    f4 tan_first = f4_div(f4_sqrt(v3x4_dot(c, c)), v3x4_dot(prev, a)), tan_prev = tan_first;
    f4 num = f4_dup(0.0), den = f4_dup(0.0);
    for (int j = 0; j < dmax; j++) {
        int s[4], keep[4];
        for (int l = 0; l < 4; l++) {
            s[l] = j + 1 < d[l] ? j + 1 : 0;
            keep[l] = j < d[l];
        }
        v3x4 b = v3x4_sub(v3x4_load(x, r[0][s[0]], r[1][s[1]], r[2][s[2]], r[3][s[3]]), P);
        f4 tan_j = tan_first;
        if (j + 1 < dmax) {
            c = v3x4_cross(a, b);
            tan_j = f4_div(f4_sqrt(v3x4_dot(c, c)), v3x4_dot(a, b));
        }
        f4 k = f4_div(f4_mul(m2, v3x4_dot(a, N)), v3x4_dot(a, a));
        f4 w = f4_add(tan_prev, tan_j), wk = f4_mul(w, k);
        if (j >= dmin) {
            wk = f4_keep(wk, keep);
            w = f4_keep(w, keep);
        }
        num = f4_add(num, wk);
        den = f4_add(den, w);
        tan_prev = tan_j;
        a = b;
    }
    _mm256_storeu_pd(H + i, f4_div(num, den));
}
#endif

#ifdef FAN_AVX
/* Vertices i .. i + 3: the four lanes when all are interior, else two pairs. */
FAN_AVX_FN void tangent_four(const mesh *m, size_t i, const double *n, double *H)
{
    if ((m->vflag[i] | m->vflag[i + 1] | m->vflag[i + 2] | m->vflag[i + 3]) == 0) {
        tangent_vertex4(m, i, n, H);
        return;
    }
    tangent_two(m, i, n, H);
    tangent_two(m, i + 2, n, H);
}
#endif

#ifdef FAN_AVX512
/* Eight interior vertices i .. i + 7 at once in fan.h's eight lanes (AVX-512,
 * chosen at run time): tangent_vertex4 with eight lanes (fan_quad.h's fo_load for
 * the points, masks for the lanes past their valence), the same operations per
 * lane in the same order, so the same bits.                                      */
FAN_AVX512_FN void tangent_vertex8(const mesh *m, size_t i, const double *n, double *H)
{
    const int *r[8];
    int d[8], dmin, dmax;
    fan_group_rings(m, i, 8, r, d, &dmin, &dmax);
    const double *x = m->x;
    int v = (int) i;
    v3x8 P = fo_load(x, v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7);
    v3x8 N = fo_load(n, v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7);
    f8 m2 = f8_dup(-2.0);
#define TANGENT_FIRST(l) 0
#define TANGENT_LAST(l) d[l] - 1
    v3x8 a = v3x8_sub(FO_LOAD_RING(x, r, TANGENT_FIRST), P);
    v3x8 prev = v3x8_sub(FO_LOAD_RING(x, r, TANGENT_LAST), P);
    v3x8 c = v3x8_cross(prev, a);
    f8 tan_first = f8_div(f8_sqrt(v3x8_dot(c, c)), v3x8_dot(prev, a)), tan_prev = tan_first;
    f8 num = f8_dup(0.0), den = f8_dup(0.0);
    for (int j = 0; j < dmax; j++) {
        int s[8];
        __mmask8 keep = 0;
        for (int l = 0; l < 8; l++) {
            s[l] = j + 1 < d[l] ? j + 1 : 0;
            keep = (__mmask8) (keep | (j < d[l]) << l);
        }
#define TANGENT_NEXT(l) s[l]
        v3x8 b = v3x8_sub(FO_LOAD_RING(x, r, TANGENT_NEXT), P);
        f8 tan_j = tan_first;
        if (j + 1 < dmax) {
            c = v3x8_cross(a, b);
            tan_j = f8_div(f8_sqrt(v3x8_dot(c, c)), v3x8_dot(a, b));
        }
        f8 k = f8_div(f8_mul(m2, v3x8_dot(a, N)), v3x8_dot(a, a));
        f8 w = f8_add(tan_prev, tan_j), wk = f8_mul(w, k);
        if (j >= dmin) {
            wk = f8_keep(wk, keep);
            w = f8_keep(w, keep);
        }
        num = f8_add(num, wk);
        den = f8_add(den, w);
        tan_prev = tan_j;
        a = b;
    }
#undef TANGENT_FIRST
#undef TANGENT_LAST
#undef TANGENT_NEXT
    _mm512_storeu_pd(H + i, f8_div(num, den));
}
#endif

static int tangent_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    size_t nv = m->nv, done = 0;
    /* The widest lanes this processor has, capped by HX_FAN_LANES (fan_quad.h). */
    int lanes;
    if (fan_lanes(&lanes) != HX_OK)
        return HX_EINVAL;
#ifdef FAN_AVX512
    if (lanes >= 8) {
        /* Groups of eight interior vertices (else two groups of four). */
        long no = (long) (nv / 8);
#pragma omp parallel for schedule(static)
        for (long g = 0; g < no; g++) {
            size_t i = 8 * (size_t) g;
            uint64_t f;
            memcpy(&f, m->vflag + i, sizeof f);
            if (f == 0) {
                tangent_vertex8(m, i, n, out->H);
                continue;
            }
            tangent_four(m, i, n, out->H);
            tangent_four(m, i + 4, n, out->H);
        }
        done = 8 * (size_t) no;
    }
#endif
#ifdef FAN_AVX
    if (lanes >= 4) {
        /* Groups of four interior vertices (else two pairs); the rest below. */
        long nq = (long) ((nv - done) / 4);
#pragma omp parallel for schedule(static)
        for (long g = 0; g < nq; g++)
            tangent_four(m, done + 4 * (size_t) g, n, out->H);
        done += 4 * (size_t) nq;
    }
#endif
    long np = (long) ((nv - done) / 2);
#pragma omp parallel for schedule(static)
    for (long p = 0; p < np; p++)
        tangent_two(m, done + 2 * (size_t) p, n, out->H);
    if ((nv - done) % 2) {
        size_t i = nv - 1;
        out->H[i] = m->vflag[i] != 0 ? (double) NAN : tangent_vertex(m, i, n);
    }
    return HX_OK;
}

const estimator est_tangent = {
    .name = "tangent",
    .kind = EST_MEAN,
    .compute = tangent_compute,
    .needs_normal = 1,
    .description = "tangent weights tan(a_{j-1}) + tan(a_j), edge angles (Langer et al. 2007, Thm 3.2)",
};
