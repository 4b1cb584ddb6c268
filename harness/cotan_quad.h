/* cotan_quad.h: the sums S, N and L2 of cotan_vertex_normal (cotan.h) for four or
 * eight interior vertices at a time, in AVX or AVX-512 lanes (chosen at run time).
 *
 * For a closed fan Q_0..Q_{m-1} of P (vflag == 0), a_j = Q_j - P, face j = (P, Q_j,
 * Q_{j+1}) with a = a_j, b = a_{j+1} (a_m = a_0):
 *   cr = a x b,  s = sqrt(<cr, cr>),  itw = 1 / s,  c = b - a,
 *   cot_qj = -<a, c> itw,  cot_qj1 = <b, c> itw,
 *   S += a cot_qj1 + b cot_qj,  N += cr,  L2 += <a, a>,
 * cotan_fan's operations in cotan_fan's order (harness/cotan.c; Meyer et al. 2003
 * eq. 8).  Lane l is vertex i + l; every lane performs exactly those IEEE
 * operations (no fused multiply-add: the build is -std=c11, which contracts
 * nothing, and the intrinsics used are plain adds, multiplies, divisions and
 * square roots), so each lane gives the bits of cotan_vertex_normal.  A lane past
 * its own valence keeps its sums (AVX: it adds f4_keep's -0.0, x + -0.0 = x for
 * every x; AVX-512: a masked add leaves the lane as it was).  bad has bit l set
 * when a face of lane l has !(s > 0) (zero area or NaN), where cotan_vertex_normal
 * returns -1; that lane's sums are then meaningless and the caller must take the
 * scalar path for it.  All the group's vertices must be interior
 * (cotan_group_closed).
 *
 * Why lanes: a face costs a square root, a division and some fifty other
 * operations, and a packed operation costs about what a scalar one does (measured
 * here: 2.1 ns per square root and 1.1 per division, 4 or 8 lanes alike), so
 * every lane shares them.  Eight lanes take about 10.4 ns per vertex, four 26, one
 * 56 (bin/bench, see normal_meancurv.c): above the divider's share (about 3 ns
 * per vertex with eight lanes), the rest being the face's other arithmetic and
 * the loads (issuing face j + 1's square root and division before the rest of
 * face j, by hand, gained nothing).  The points come by fan_quad.h's fq_load
 * (four) and fo_load (eight).
 * cotan_sums_quad needs AVX (fan_have_avx), cotan_sums_oct AVX-512 F and VL
 * (cotan_have_avx512); both are compiled for those targets by attribute, the
 * rest of the build staying base x86-64.
 *
 * The caller picks the width with fan_quad.h's fan_lanes (the environment
 * variable HX_FAN_LANES = 8, 4 or 2 caps it, so that the tests run the narrower
 * paths on a processor that has the wider ones, estimators/test_lanes.c).  Used
 * by estimators/normal_meancurv.c.                                               */
#ifndef COTAN_QUAD_H
#define COTAN_QUAD_H

#include "cotan.h"
#include "fan.h"
#include "fan_quad.h"

#include <stdint.h>
#include <string.h>

/* Vertices i .. i + w - 1 all interior (w = 4 or 8). */
static inline int cotan_group_closed(const mesh *m, size_t i, int w)
{
    if (w == 8) {
        uint64_t f;
        memcpy(&f, m->vflag + i, sizeof f);
        return f == 0;
    }
    uint32_t f;
    memcpy(&f, m->vflag + i, sizeof f);
    return f == 0;
}

#ifdef FAN_AVX
#define COTAN_AVX_FN __attribute__((target("avx"), always_inline)) static inline

typedef struct {
    v3x4 S, N;
    f4 L2;
    int bad; /* bit l: lane l has a degenerate face */
} cotan_sums4;

COTAN_AVX_FN v3x4 cq_term4(v3x4 a, v3x4 b, f4 *cr_x, f4 *cr_y, f4 *cr_z, f4 *tw)
{
    v3x4 c = v3x4_sub(b, a);
    v3x4 cr = v3x4_cross(a, b);
    f4 s = f4_sqrt(v3x4_dot(cr, cr));
    f4 itw = f4_div(f4_dup(1.0), s);
    f4 cot_qj = f4_mul(_mm256_xor_pd(v3x4_dot(a, c), _mm256_set1_pd(-0.0)), itw);
    f4 cot_qj1 = f4_mul(v3x4_dot(b, c), itw);
    v3x4 t = {f4_add(f4_mul(a.x, cot_qj1), f4_mul(b.x, cot_qj)),
              f4_add(f4_mul(a.y, cot_qj1), f4_mul(b.y, cot_qj)),
              f4_add(f4_mul(a.z, cot_qj1), f4_mul(b.z, cot_qj))};
    *cr_x = cr.x;
    *cr_y = cr.y;
    *cr_z = cr.z;
    *tw = s;
    return t;
}

COTAN_AVX_FN void cotan_sums_quad(const mesh *m, size_t i, cotan_sums4 *out)
{
    const int *r[4];
    int d[4], dmin, dmax;
    fan_group_rings(m, i, 4, r, d, &dmin, &dmax);
    const double *x = m->x;
    int v = (int) i;
    v3x4 P = fq_load(x, v, v + 1, v + 2, v + 3);
    v3x4 a = v3x4_sub(fq_load(x, r[0][0], r[1][0], r[2][0], r[3][0]), P);
    f4 a2 = v3x4_dot(a, a), zero = f4_dup(0.0), bad = zero;
    v3x4 S = {zero, zero, zero}, N = S;
    f4 L2 = zero;
    for (int j = 0; j < dmax; j++) {
        int sj[4];
        for (int l = 0; l < 4; l++)
            sj[l] = j + 1 < d[l] ? j + 1 : 0;
        v3x4 b = v3x4_sub(fq_load(x, r[0][sj[0]], r[1][sj[1]], r[2][sj[2]], r[3][sj[3]]), P);
        f4 b2 = v3x4_dot(b, b), tw;
        v3x4 cr;
        v3x4 t = cq_term4(a, b, &cr.x, &cr.y, &cr.z, &tw);
        f4 bj = _mm256_cmp_pd(tw, zero, _CMP_NGT_UQ);
        f4 aj = a2;
        if (j >= dmin) {
            int keep[4];
            for (int l = 0; l < 4; l++)
                keep[l] = j < d[l];
            t.x = f4_keep(t.x, keep);
            t.y = f4_keep(t.y, keep);
            t.z = f4_keep(t.z, keep);
            cr.x = f4_keep(cr.x, keep);
            cr.y = f4_keep(cr.y, keep);
            cr.z = f4_keep(cr.z, keep);
            aj = f4_keep(aj, keep);
            bj =
                _mm256_and_pd(bj, _mm256_castsi256_pd(_mm256_set_epi64x(keep[3] ? -1 : 0, keep[2] ? -1 : 0,
                                                                        keep[1] ? -1 : 0, keep[0] ? -1 : 0)));
        }
        S = fq_add(S, t);
        N = fq_add(N, cr);
        L2 = f4_add(L2, aj);
        bad = _mm256_or_pd(bad, bj);
        a = b;
        a2 = b2;
    }
    out->S = S;
    out->N = N;
    out->L2 = L2;
    out->bad = _mm256_movemask_pd(bad);
}
#endif

#ifdef FAN_AVX512
#define COTAN_AVX512 1
/* The target includes fan.h's (F and DQ) so that its f8 and v3x8 helpers and
 * fan_quad.h's fo_load inline here; VL for the 256-bit integer compare.       */
#define COTAN_AVX512_FN __attribute__((target("avx512f,avx512dq,avx512vl"), always_inline)) static inline
static inline int cotan_have_avx512(void)
{
    return fan_have_avx512() && __builtin_cpu_supports("avx512vl");
}

typedef struct {
    v3x8 S, N;
    f8 L2;
    __m256i deg;  /* the valences, lane l = vertex i + l */
    unsigned bad; /* bit l: lane l has a degenerate face */
} cotan_sums8;

/* The points come by fan_quad.h's fo_load (eight indices as arguments).  Measured
 * alternatives (bin/bench at 1e6, ns per vertex of normal_meancurv): gathers
 * (vpgatherdd for the ring slots, vgatherdpd for the coordinates; the same values)
 * 33.5 against 12.1 (an array of indices then; 10.4 with fo_load); one masked
 * 256-bit load per point and a 4 x 4 transpose of 128-bit pieces 17.3.         */
COTAN_AVX512_FN void cotan_sums_oct(const mesh *m, size_t i, cotan_sums8 *out)
{
    const double *x = m->x;
    const int *r[8];
    int dv[8], dmin, dmax;
    fan_group_rings(m, i, 8, r, dv, &dmin, &dmax);
    __m256i deg = _mm256_loadu_si256((const __m256i *) dv);
    int v = (int) i;
    v3x8 P = fo_load(x, v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7);
#define CQ_FIRST(l) 0
#define CQ_NEXT(l) j + 1
#define CQ_WRAP(l) (j + 1 < dv[l] ? j + 1 : 0)
    v3x8 a = v3x8_sub(FO_LOAD_RING(x, r, CQ_FIRST), P);
    f8 a2 = v3x8_dot(a, a), zero = _mm512_setzero_pd();
    v3x8 S = {zero, zero, zero}, N = S;
    f8 L2 = zero, one = _mm512_set1_pd(1.0);
    __m512i negz = _mm512_set1_epi64(INT64_MIN); /* the sign bit: xor negates */
    __mmask8 bad = 0;
    for (int j = 0; j < dmax; j++) {
        __mmask8 valid = _mm256_cmplt_epi32_mask(_mm256_set1_epi32(j), deg);
        /* Q_{j+1}, Q_0 for the last face (and past the valence: any point). */
        v3x8 b = v3x8_sub(j + 1 < dmin ? FO_LOAD_RING(x, r, CQ_NEXT) : FO_LOAD_RING(x, r, CQ_WRAP), P);
        f8 b2 = v3x8_dot(b, b);
        v3x8 c = v3x8_sub(b, a);
        v3x8 cr = v3x8_cross(a, b);
        f8 tw = _mm512_sqrt_pd(v3x8_dot(cr, cr));
        bad |= _mm512_mask_cmp_pd_mask(valid, tw, zero, _CMP_NGT_UQ);
        f8 itw = _mm512_div_pd(one, tw);
        f8 cot_qj = _mm512_mul_pd(
            _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(v3x8_dot(a, c)), negz)), itw);
        f8 cot_qj1 = _mm512_mul_pd(v3x8_dot(b, c), itw);
        S.x = _mm512_mask_add_pd(S.x, valid, S.x,
                                 _mm512_add_pd(_mm512_mul_pd(a.x, cot_qj1), _mm512_mul_pd(b.x, cot_qj)));
        S.y = _mm512_mask_add_pd(S.y, valid, S.y,
                                 _mm512_add_pd(_mm512_mul_pd(a.y, cot_qj1), _mm512_mul_pd(b.y, cot_qj)));
        S.z = _mm512_mask_add_pd(S.z, valid, S.z,
                                 _mm512_add_pd(_mm512_mul_pd(a.z, cot_qj1), _mm512_mul_pd(b.z, cot_qj)));
        N.x = _mm512_mask_add_pd(N.x, valid, N.x, cr.x);
        N.y = _mm512_mask_add_pd(N.y, valid, N.y, cr.y);
        N.z = _mm512_mask_add_pd(N.z, valid, N.z, cr.z);
        L2 = _mm512_mask_add_pd(L2, valid, L2, a2);
        a = b;
        a2 = b2;
    }
#undef CQ_FIRST
#undef CQ_NEXT
#undef CQ_WRAP
    out->S = S;
    out->N = N;
    out->L2 = L2;
    out->deg = deg;
    out->bad = bad;
}
#endif

#endif
