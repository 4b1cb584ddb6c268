/* fastmath.h: atan2 for the corner angles, vectorisable, within 2 ulp of libm's.
 *
 * hx_atan2p(y, x) is atan2(y, x) for y >= 0, the angle between two vectors from
 * y = |p x q| and x = <p, q> (estimators/normal_angle.c), written with IEEE adds,
 * multiplies, one division and bit selections only, so that harness/fan.h's two
 * lanes (hx_atan2p2, SSE2), four lanes (hx_atan2p4, AVX) and eight lanes
 * (hx_atan2p8, AVX-512, also in three parts for a pipelined loop) run the very same
 * operations and give the same bits as the scalar function (no fused multiply-add:
 * the project builds for the base x86-64 and never contracts).  The method:
 *
 *   range reduction  a = |x|, mn = min(y, a), mx = max(y, a), t = mn / mx in [0, 1],
 *                    atan2(y, x) = K + sigma atan(t') with
 *     t <= 0.55:  t' = mn / mx                          (t' in [0, 0.55])
 *     t >  0.55:  t' = (mn - mx) / (mn + mx)            (t' in [-0.29, 0]),
 *                 atan t = pi/4 + atan t'  (the tangent subtraction formula);
 *                 mn - mx is exact there (Sterbenz: mx / 2 <= mn <= mx), so t' has
 *                 two roundings (the sum and the quotient), and the result, at least
 *                 pi/4 - atan 0.29 = 0.503, has the ulp of [0.5, 1) or larger;
 *     K, sigma:   y <= a, x >= 0:  atan t       (K = 0 or pi/4,    sigma = +1)
 *                 y >  a, x >= 0:  pi/2 - atan t (K = pi/2 or pi/4, sigma = -1)
 *                 y <= a, x <  0:  pi - atan t   (K = pi or 3pi/4,  sigma = -1)
 *                 y >  a, x <  0:  pi/2 + atan t (K = pi/2 or 3pi/4, sigma = +1)
 *                 (the two cases' constants merged: K = outer constant + sigma
 *                 (0 or pi/4)), and the sum is K_hi + (K_lo + sigma atan t') with
 *                 K = K_hi + K_lo to 106 bits, so one rounding at the end.
 *   polynomial       atan u = u + u^3 Q(u^2), Q(w) = sum_{k=0..13} C_k w^k on w in
 *                    [0, 0.56^2]: the Chebyshev series of Q truncated after degree 13,
 *                    computed by scripts/gen_atan.c (make atan-coefs), which also
 *                    measures the truncation error: 6.3e-18 = 2^-57.1 relative to
 *                    atan u, a sixteenth of an ulp.  Estrin's scheme in w
 *                    (HX_ATAN_POLY).
 * Accuracy (estimators/test_fastmath.c, group "fastmath"): at most 2 ulp from libm's
 * atan2 and from the exact value, over random and edge inputs (tiny, huge,
 * subnormal, y = 0, x < 0, x = +-0, ratios at the 0.55 threshold and at 1); measured
 * there on 399229 main-path inputs: 1.000 ulp from libm's, 1.382 ulp from the exact
 * value (atan2l; libm's own: 0.510).
 * Inputs outside the domain go to libm's atan2 (and a vector with such a lane
 * computes every lane with hx_atan2p, whose main path is the vector's): y < 0 or
 * y = -0, NaN, max(y, |x|) >= 2^1021 (inf included; mn + mx must not overflow), or
 * max(y, |x|) < 2^-1020 (x = y = 0 included: there 0.55 mx is a subnormal with too
 * few bits to decide the range, e.g. 0.55 * 2^-1074 rounds to 2^-1074; a smaller y
 * or |x| alone may be subnormal, the quotient mn / mx is correctly rounded).  So
 * hx_atan2p(y, x) is atan2(y, x) for every y >= +0, within 2 ulp as tested, and
 * bit for bit libm's for the special inputs.
 * Cost: 16 multiplies and 13 adds for the polynomial, one division, about 25 other
 * operations (min, max, compares, bit selections, the K constants); no branch but
 * the special-input test (the scalar form's selections may compile to branches;
 * the lanes' are bit masks).  What it does to normal_angle: see that file.        */
#ifndef HX_FASTMATH_H
#define HX_FASTMATH_H

#include "fan.h"

#include <math.h>
#include <stdint.h>

/* scripts/gen_atan 0.56 13: Q_n(w) = sum_k c_k w^k on w in [0, 0.3136]; largest
 * truncation error |u^3 (Q - Q_n)| / atan u on [0, 0.56]: 6.28e-18 = 2^-57.1. */
#define HX_ATAN_NC 14
static const double HX_ATAN_C[HX_ATAN_NC] = {
    -0.33333333333333331,
    0.19999999999999618,
    -0.14285714285632917,
    0.11111111104326328,
    -0.090909087959176266,
    0.07692299995326532,
    -0.066665360647603311,
    0.0588083965965513,
    -0.052508246683203939,
    0.046900586495183458,
    -0.040470098386167101,
    0.030975344440389126,
    -0.017800957799856739,
    0.005437659384066258,
};
/* The range threshold and the constants K = K_hi + K_lo (hi the double nearest). */
#define HX_ATAN_SPLIT 0.55
#define HX_ATAN_BIG 0x1p1021
#define HX_ATAN_TINY 0x1p-1020
#define HX_PI_HI 0x1.921fb54442d18p+1
#define HX_PI_LO 0x1.1a62633145c07p-53
#define HX_PI2_HI 0x1.921fb54442d18p+0
#define HX_PI2_LO 0x1.1a62633145c07p-54
#define HX_PI4_HI 0x1.921fb54442d18p-1
#define HX_PI4_LO 0x1.1a62633145c07p-55
#define HX_3PI4_HI 0x1.2d97c7f3321d2p+1
#define HX_3PI4_LO 0x1.a79394c9e8a0ap-54
/* K_lo = K_hi * HX_PI_RATIO, HX_PI_RATIO = pi_lo / pi_hi rounded: exactly the K_lo
 * above for each of the five K (K_hi is pi_hi times 0, 1/4, 1/2, 3/4 or 1, each
 * product exact, as 3 pi_hi needs only 53 bits), one multiply instead of selecting. */
#define HX_PI_RATIO 0x1.678afae35cdd1p-55

/* q = Q_n(w) by Estrin's scheme, the same operations for every type T (double,
 * f2, f4, with their ADD, MUL and constant DUP): pairs c_2i + c_2i+1 w, then pairs
 * of those with w^2, w^4, w^8.  Depth 4 multiply-adds instead of Horner's 13, so
 * each face's dependency chain is shorter (three more multiplies); every term is
 * smaller than the one before (|c_k| w^k decreases, w <= 0.3136), so the rounding
 * is as benign as Horner's (the accuracy test measures the result).             */
#define HX_ATAN_POLY(T, ADD, MUL, DUP, w, q)                                                   \
    do {                                                                                      \
        T w2_ = MUL(w, w), w4_ = MUL(w2_, w2_), w8_ = MUL(w4_, w4_);                          \
        T p0_ = ADD(DUP(HX_ATAN_C[0]), MUL(DUP(HX_ATAN_C[1]), w));                            \
        T p1_ = ADD(DUP(HX_ATAN_C[2]), MUL(DUP(HX_ATAN_C[3]), w));                            \
        T p2_ = ADD(DUP(HX_ATAN_C[4]), MUL(DUP(HX_ATAN_C[5]), w));                            \
        T p3_ = ADD(DUP(HX_ATAN_C[6]), MUL(DUP(HX_ATAN_C[7]), w));                            \
        T p4_ = ADD(DUP(HX_ATAN_C[8]), MUL(DUP(HX_ATAN_C[9]), w));                            \
        T p5_ = ADD(DUP(HX_ATAN_C[10]), MUL(DUP(HX_ATAN_C[11]), w));                          \
        T p6_ = ADD(DUP(HX_ATAN_C[12]), MUL(DUP(HX_ATAN_C[13]), w));                          \
        T q0_ = ADD(p0_, MUL(p1_, w2_)), q1_ = ADD(p2_, MUL(p3_, w2_));                       \
        T q2_ = ADD(p4_, MUL(p5_, w2_));                                                      \
        T r0_ = ADD(q0_, MUL(q1_, w4_)), r1_ = ADD(q2_, MUL(p6_, w4_));                       \
        (q) = ADD(r0_, MUL(r1_, w8_));                                                        \
    } while (0)
#define HX_D_ADD(a, b) ((a) + (b))
#define HX_D_MUL(a, b) ((a) * (b))
#define HX_D_DUP(a) (a)

/* The main path, for 0 <= y, 2^-1020 <= max(y, |x|) < 2^1021 (hx_atan2p tests that). */
static inline double hx_atan2p_main(double y, double x)
{
    double a = fabs(x);
    int sw = y > a, neg = x < 0.0;
    double mn = y < a ? y : a, mx = y > a ? y : a;
    int red = mn > HX_ATAN_SPLIT * mx;
    double num = mn - (red ? mx : 0.0), den = mx + (red ? mn : 0.0);
    double u = num / den, w = u * u;
    double q;
    HX_ATAN_POLY(double, HX_D_ADD, HX_D_MUL, HX_D_DUP, w, q);
    double p = u + u * w * q;
    if (sw != neg)
        p = -p;
    double khi = red ? (neg ? HX_3PI4_HI : HX_PI4_HI) : sw ? HX_PI2_HI : neg ? HX_PI_HI : 0.0;
    double klo = khi * HX_PI_RATIO;
    return khi + (klo + p);
}

/* atan2(y, x) for y >= 0 within 2 ulp (libm's atan2 outside the domain above). */
static inline double hx_atan2p(double y, double x)
{
    double a = fabs(x), mx = y > a ? y : a;
    if (signbit(y) || !(y >= 0.0) || !(mx < HX_ATAN_BIG) || mx < HX_ATAN_TINY)
        return atan2(y, x);
    return hx_atan2p_main(y, x);
}

/* ---- two lanes (fan.h's f2): hx_atan2p lane by lane, the same operations ---- */
#if defined(__SSE2__) && !defined(FAN_SCALAR)
/* m ? a : b, bit by bit. */
static inline f2 hx_f2_sel(f2 m, f2 a, f2 b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }

static inline f2 hx_atan2p2(f2 y, f2 x)
{
    const f2 sign = _mm_set1_pd(-0.0);
    f2 a = _mm_andnot_pd(sign, x);
    f2 sw = _mm_cmpgt_pd(y, a), neg = _mm_cmplt_pd(x, _mm_setzero_pd());
    f2 mn = _mm_min_pd(y, a), mx = _mm_max_pd(y, a);
    f2 bad = _mm_or_pd(_mm_or_pd(_mm_cmpnge_pd(y, _mm_setzero_pd()), _mm_cmpnlt_pd(mx, _mm_set1_pd(HX_ATAN_BIG))),
                       _mm_cmplt_pd(mx, _mm_set1_pd(HX_ATAN_TINY)));
    if (_mm_movemask_pd(bad) | _mm_movemask_pd(y))
        return f2_set(hx_atan2p(f2_lo(y), f2_lo(x)), hx_atan2p(f2_hi(y), f2_hi(x)));
    f2 red = _mm_cmpgt_pd(mn, _mm_mul_pd(_mm_set1_pd(HX_ATAN_SPLIT), mx));
    f2 num = _mm_sub_pd(mn, _mm_and_pd(red, mx)), den = _mm_add_pd(mx, _mm_and_pd(red, mn));
    f2 u = _mm_div_pd(num, den), w = _mm_mul_pd(u, u);
    f2 q;
    HX_ATAN_POLY(f2, _mm_add_pd, _mm_mul_pd, _mm_set1_pd, w, q);
    f2 p = _mm_add_pd(u, _mm_mul_pd(_mm_mul_pd(u, w), q));
    p = _mm_xor_pd(p, _mm_and_pd(_mm_xor_pd(sw, neg), sign));
    f2 khi = hx_f2_sel(red, hx_f2_sel(neg, _mm_set1_pd(HX_3PI4_HI), _mm_set1_pd(HX_PI4_HI)),
                       hx_f2_sel(sw, _mm_set1_pd(HX_PI2_HI), _mm_and_pd(neg, _mm_set1_pd(HX_PI_HI))));
    f2 klo = _mm_mul_pd(khi, _mm_set1_pd(HX_PI_RATIO));
    return _mm_add_pd(khi, _mm_add_pd(klo, p));
}
#else
static inline f2 hx_atan2p2(f2 y, f2 x)
{
    return f2_set(hx_atan2p(f2_lo(y), f2_lo(x)), hx_atan2p(f2_hi(y), f2_hi(x)));
}
#endif

/* ---- four lanes (fan.h's f4, AVX): the same once more ---- */
#ifdef FAN_AVX
/* m ? a : b, bit by bit (and, andnot, or: with blendv GCC 12 turned the selections
 * into per-lane branches on the mask's sign bits, four times slower). */
FAN_AVX_FN f4 hx_f4_sel(f4 m, f4 a, f4 b) { return _mm256_or_pd(_mm256_and_pd(m, a), _mm256_andnot_pd(m, b)); }

/* Always inlined: as a call (GCC 12 did not inline it) the caller spilled its
 * registers around every face.                                                  */
__attribute__((target("avx"), always_inline)) static inline f4 hx_atan2p4(f4 y, f4 x)
{
    const f4 sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
    f4 a = _mm256_andnot_pd(sign, x);
    f4 sw = _mm256_cmp_pd(y, a, _CMP_GT_OQ), neg = _mm256_cmp_pd(x, zero, _CMP_LT_OQ);
    f4 mn = _mm256_min_pd(y, a), mx = _mm256_max_pd(y, a);
    f4 bad = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(y, zero, _CMP_NGE_UQ),
                                       _mm256_cmp_pd(mx, _mm256_set1_pd(HX_ATAN_BIG), _CMP_NLT_UQ)),
                          _mm256_cmp_pd(mx, _mm256_set1_pd(HX_ATAN_TINY), _CMP_LT_OQ));
    if (_mm256_movemask_pd(bad) | _mm256_movemask_pd(y)) {
        double ty[4], tx[4];
        _mm256_storeu_pd(ty, y);
        _mm256_storeu_pd(tx, x);
        for (int l = 0; l < 4; l++)
            ty[l] = hx_atan2p(ty[l], tx[l]);
        return _mm256_loadu_pd(ty);
    }
    f4 red = _mm256_cmp_pd(mn, _mm256_mul_pd(_mm256_set1_pd(HX_ATAN_SPLIT), mx), _CMP_GT_OQ);
    f4 num = _mm256_sub_pd(mn, _mm256_and_pd(red, mx)), den = _mm256_add_pd(mx, _mm256_and_pd(red, mn));
    f4 u = _mm256_div_pd(num, den), w = _mm256_mul_pd(u, u);
    f4 q;
    HX_ATAN_POLY(f4, _mm256_add_pd, _mm256_mul_pd, _mm256_set1_pd, w, q);
    f4 p = _mm256_add_pd(u, _mm256_mul_pd(_mm256_mul_pd(u, w), q));
    p = _mm256_xor_pd(p, _mm256_and_pd(_mm256_xor_pd(sw, neg), sign));
    f4 khi = hx_f4_sel(red, hx_f4_sel(neg, _mm256_set1_pd(HX_3PI4_HI), _mm256_set1_pd(HX_PI4_HI)),
                       hx_f4_sel(sw, _mm256_set1_pd(HX_PI2_HI), _mm256_and_pd(neg, _mm256_set1_pd(HX_PI_HI))));
    f4 klo = _mm256_mul_pd(khi, _mm256_set1_pd(HX_PI_RATIO));
    return _mm256_add_pd(khi, _mm256_add_pd(klo, p));
}
#endif

/* ---- eight lanes (fan.h's f8, AVX-512): the same with mask registers ----
 * The comparisons give __mmask8 masks and the selections are blends of whole lanes;
 * num = mn - mx or mn, den = mx + mn or mx by masked subtraction and addition (the
 * scalar's mn - 0.0 and mx + 0.0 are mn and mx for these mn, mx >= +0, so the same
 * bits); the sign flip is a masked xor of the sign bit, the scalar's -p.        */
#ifdef FAN_AVX512
#define HX_AT8_FN __attribute__((FAN_AVX512_TARGET, always_inline)) static inline
/* hx_atan2p8 in three parts, so that a loop can run them for three faces at once
 * (normal_angle's pipelined loop, harness/fan_quad.h): the front (the range
 * reduction and its division: u, the reduced argument, or, when special, the angles
 * themselves, from the scalar function lane by lane; khi the constant K_hi; flip the
 * lanes whose polynomial changes sign), the polynomial (w = u^2, q = Q_n(w)), the
 * back (the sum with the constants).  hx_atan2p8(y, x) = back(poly(front(y, x))).  */
typedef struct {
    f8 u, khi, w, q;
    __mmask8 flip;
    int special;
} hx_at8;
HX_AT8_FN hx_at8 hx_atan2p8_front(f8 y, f8 x)
{
    const f8 sign = _mm512_set1_pd(-0.0), zero = _mm512_setzero_pd();
    hx_at8 r;
    f8 a = _mm512_andnot_pd(sign, x);
    __mmask8 sw = _mm512_cmp_pd_mask(y, a, _CMP_GT_OQ), neg = _mm512_cmp_pd_mask(x, zero, _CMP_LT_OQ);
    f8 mn = _mm512_min_pd(y, a), mx = _mm512_max_pd(y, a);
    __mmask8 bad = _mm512_cmp_pd_mask(y, zero, _CMP_NGE_UQ) |
                   _mm512_cmp_pd_mask(mx, _mm512_set1_pd(HX_ATAN_BIG), _CMP_NLT_UQ) |
                   _mm512_cmp_pd_mask(mx, _mm512_set1_pd(HX_ATAN_TINY), _CMP_LT_OQ) |
                   _mm512_movepi64_mask(_mm512_castpd_si512(y));
    r.special = bad != 0;
    if (r.special) {
        double ty[8], tx[8];
        _mm512_storeu_pd(ty, y);
        _mm512_storeu_pd(tx, x);
        for (int l = 0; l < 8; l++)
            ty[l] = hx_atan2p(ty[l], tx[l]);
        r.u = _mm512_loadu_pd(ty);
        r.khi = r.w = r.q = zero;
        r.flip = 0;
        return r;
    }
    __mmask8 red = _mm512_cmp_pd_mask(mn, _mm512_mul_pd(_mm512_set1_pd(HX_ATAN_SPLIT), mx), _CMP_GT_OQ);
    f8 num = _mm512_mask_sub_pd(mn, red, mn, mx), den = _mm512_mask_add_pd(mx, red, mx, mn);
    r.u = _mm512_div_pd(num, den);
    r.flip = (__mmask8) (sw ^ neg);
    f8 kred = _mm512_mask_blend_pd(neg, _mm512_set1_pd(HX_PI4_HI), _mm512_set1_pd(HX_3PI4_HI));
    f8 kdir = _mm512_mask_blend_pd(sw, _mm512_maskz_mov_pd(neg, _mm512_set1_pd(HX_PI_HI)), _mm512_set1_pd(HX_PI2_HI));
    r.khi = _mm512_mask_blend_pd(red, kdir, kred);
    r.w = r.q = zero;
    return r;
}
/* (On a special vector the polynomial runs on the angles, unused.) */
HX_AT8_FN hx_at8 hx_atan2p8_poly(hx_at8 r)
{
    r.w = _mm512_mul_pd(r.u, r.u);
    HX_ATAN_POLY(f8, _mm512_add_pd, _mm512_mul_pd, _mm512_set1_pd, r.w, r.q);
    return r;
}
HX_AT8_FN f8 hx_atan2p8_back(hx_at8 r)
{
    if (r.special)
        return r.u;
    f8 p = _mm512_add_pd(r.u, _mm512_mul_pd(_mm512_mul_pd(r.u, r.w), r.q));
    p = _mm512_mask_xor_pd(p, r.flip, p, _mm512_set1_pd(-0.0));
    f8 klo = _mm512_mul_pd(r.khi, _mm512_set1_pd(HX_PI_RATIO));
    return _mm512_add_pd(r.khi, _mm512_add_pd(klo, p));
}
HX_AT8_FN f8 hx_atan2p8(f8 y, f8 x) { return hx_atan2p8_back(hx_atan2p8_poly(hx_atan2p8_front(y, x))); }
#endif

#endif
