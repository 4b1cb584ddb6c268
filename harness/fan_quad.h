/* fan_quad.h: the face-averaged normals eight or four vertices at a time (AVX-512
 * and AVX lanes).
 *
 * FAN_NORMAL_LOOP8(m, out, lanes, TERM, TERM2, QUAD, OCT) is harness/fan.h's
 * FAN_NORMAL_LOOP with an eight-lane and a four-lane kernel in front:
 * out[3i..3i+2] = fan_normal_average(m, i, TERM) for every vertex i, bit for bit.
 * lanes comes from fan_lanes: 8 when the processor has AVX-512 F and DQ
 * (fan_have_avx512), 4 when it has AVX (fan_have_avx), 2 otherwise; the environment
 * variable HX_FAN_LANES = 2, 4 or 8 lowers it (the tests run every width on one
 * machine; another value is refused with HX_EINVAL).  With 8 the vertices run in
 * groups i = 8g .. 8g + 7: OCT(m, i, out) (FAN_NORMAL_OCT) computes a group whose
 * eight vertices all have faces and returns 1, else returns 0 having written
 * nothing, and the group runs as two groups of four; with 4 (and
 * for the vertices after the last group of eight) in groups of four: all with faces
 * to QUAD(m, i, out) (FAN_NORMAL_QUAD), else two FAN_NORMAL_PAIRs; the rest run
 * FAN_NORMAL_LOOP's pairs and the lone last vertex.
 * FAN_NORMAL_QUAD(QUAD, TERM4) defines the four-lane kernel: lane l is vertex i + l;
 * face j = (P, Q_j, Q_{j+1}) runs in all four lanes at once, TERM4(a, b) being TERM
 * on four faces (v3x4 edges; the same IEEE operations lane by lane, in TERM's
 * order, no fused multiply-add); a lane past its own face count adds -0.0 (f4_keep;
 * x + -0.0 = x for every x), so each lane's sum is fan_normal_average's sum in its
 * order, and so is the normalisation s (1 / sqrt(<s, s>)).  TERM4 must carry
 * FAN_QUAD_TERM (AVX, always inlined).
 * FAN_NORMAL_OCT(OCT, S1, FRONT8, S2, MID8, BACK8) defines the eight-lane kernel, the
 * same rules with f8 / v3x8 and __mmask8, the term in three stages that the loop
 * software-pipelines (see the macro); the stages carry FAN_OCT_TERM.  Its
 * bookkeeping is vector work too: the eight face counts (fan_nfaces) from two
 * 256-bit loads of ring_off and one of vflag (fo_nfaces), their min and max by
 * three shuffle steps, the lanes to keep past fmin by one compare; the group test
 * "all eight have faces" is fmin > 0 there, not eight more fan_nfaces calls in
 * the caller; and the next edge's ring positions need the wrap to 0 (a closed
 * fan's last face) only once j + 2 reaches the smallest valence, so the steps
 * before it load r[l][j + 2] unmasked.  This saved about 2 ns per vertex of
 * normal_angle and 1.5 of normal_uniform (the figures are in normal_angle.c: the
 * scalar bookkeeping, with its branches on vflag, cost more than the two
 * divisions of normal_angle's term).
 * Why four lanes for these two: the pairs pay one packed square root or division
 * per two faces (about 2.3 and 1.2 ns each on this machine, fan.h), and
 * normal_uniform needs a square root and a division per face, normal_angle a square
 * root and two divisions plus a 14-term polynomial (harness/fastmath.h): there the
 * divider and the arithmetic, halved again by four lanes, outweigh the cost of
 * gathering four fans' points, which made four lanes lose for normal_max (one
 * division per face).  Why eight: on this AMD EPYC (Zen 5, full-width 512-bit units)
 * a 512-bit square root, division, multiply or add costs what a 256-bit one does
 * (measured with independent chains: 2.05 and 1.1 ns per square root and division,
 * two multiplies and two adds per cycle, at either width), so eight lanes halve the
 * arithmetic per vertex again;
 * with the pipelined loop, bin/bench at 1e6 vertices, one thread (four alternating
 * runs at load 1.4 .. 1.9): normal_angle 34.0 -> 14.5 ns per vertex, normal_uniform
 * 13.7 -> 9.5 (touch floor 4.7 .. 4.8; the steps are in normal_angle.c), and with
 * the vector bookkeeping 12.4 and 7.9.  Used by
 * estimators/normal_uniform.c and normal_angle.c; estimators/test_lanes.c checks the
 * bits at every width.                                                            */
#ifndef FAN_QUAD_H
#define FAN_QUAD_H

#include "fan.h"
#include "hx.h"
#include "num.h"

#include <stdlib.h>

/* The widest lanes for FAN_NORMAL_LOOP8 on this processor: 8, 4 or 2; the
 * environment variable HX_FAN_LANES (2, 4 or 8) lowers it, so that the tests can run
 * every path on one machine (estimators/test_lanes.c).  HX_OK, or HX_EINVAL after
 * reporting a value that is not 2, 4 or 8.                                        */
static inline int fan_lanes(int *lanes)
{
    *lanes = fan_have_avx512() ? 8 : fan_have_avx() ? 4 : 2;
    const char *e = getenv("HX_FAN_LANES");
    long v;
    if (!e)
        return HX_OK;
    if (num_long("HX_FAN_LANES (environment)", e, 2, 8, &v))
        return HX_EINVAL;
    if (v != 2 && v != 4 && v != 8)
        HX_ERROR(HX_EINVAL, "HX_FAN_LANES (environment): %ld lanes; valid: 2, 4 or 8", v);
    *lanes = (int) v < *lanes ? (int) v : *lanes;
    return HX_OK;
}

#ifdef FAN_AVX
/* For TERM4: AVX and always inlined (the kernel calls TERM4 in two loops, and GCC 12
 * then made it a call, spilling the kernel's registers around every face). */
#define FAN_QUAD_TERM __attribute__((target("avx"), always_inline)) static inline
FAN_AVX_FN v3x4 fq_add(v3x4 a, v3x4 b)
{
    v3x4 r = {f4_add(a.x, b.x), f4_add(a.y, b.y), f4_add(a.z, b.z)};
    return r;
}
FAN_AVX_FN v3x4 fq_scale(v3x4 a, f4 s)
{
    v3x4 r = {f4_mul(a.x, s), f4_mul(a.y, s), f4_mul(a.z, s)};
    return r;
}
/* Points x[3 i_l .. 3 i_l + 2] of four vertices, lane l = point l: the (x, y) pairs
 * by 128-bit loads, two points per register ([p0 p2], [p1 p3]), and one unpack per
 * component puts them in order; the z by scalar loads the same way.  Fewer
 * instructions than v3x4_load's twelve scalar inserts, the same values.  Nothing
 * beyond the point's three doubles is read.                                     */
FAN_AVX_FN v3x4 fq_load(const double *x, int i0, int i1, int i2, int i3)
{
    const double *p0 = x + 3 * (size_t) i0, *p1 = x + 3 * (size_t) i1;
    const double *p2 = x + 3 * (size_t) i2, *p3 = x + 3 * (size_t) i3;
    f4 a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p0)), _mm_loadu_pd(p2), 1);
    f4 b = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p1)), _mm_loadu_pd(p3), 1);
    f4 c = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_sd(p0 + 2)), _mm_load_sd(p2 + 2), 1);
    f4 d = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_sd(p1 + 2)), _mm_load_sd(p3 + 2), 1);
    v3x4 r = {_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b), _mm256_unpacklo_pd(c, d)};
    return r;
}

#define FAN_NORMAL_QUAD(QUAD, TERM4)                                                              \
    FAN_AVX_FN void QUAD(const mesh *m, size_t i, double *out)                                    \
    {                                                                                             \
        const int *r[4];                                                                          \
        int d[4], f[4], fmin = 1 << 30, fmax = 0;                                                 \
        for (int l = 0; l < 4; l++) {                                                             \
            r[l] = m->ring + m->ring_off[i + (size_t) l];                                         \
            d[l] = mesh_ring_len(m, i + (size_t) l);                                              \
            f[l] = fan_nfaces(m, i + (size_t) l);                                                 \
            fmin = f[l] < fmin ? f[l] : fmin;                                                     \
            fmax = f[l] > fmax ? f[l] : fmax;                                                     \
        }                                                                                         \
        const double *x = m->x;                                                                   \
        int v = (int) i;                                                                          \
        v3x4 P = fq_load(x, v, v + 1, v + 2, v + 3);                                              \
        v3x4 a = v3x4_sub(fq_load(x, r[0][0], r[1][0], r[2][0], r[3][0]), P);                     \
        f4 z = f4_dup(0.0);                                                                       \
        v3x4 s = {z, z, z};                                                                       \
        int dmin = d[0] < d[1] ? d[0] : d[1];                                                     \
        dmin = d[2] < dmin ? d[2] : dmin;                                                         \
        dmin = d[3] < dmin ? d[3] : dmin;                                                         \
        int jsimple = fmin < dmin - 1 ? fmin : dmin - 1;                                          \
        for (int j = 0; j < jsimple; j++) {                                                       \
            /* Every lane has face j and successor j + 1 < its valence. */                       \
            v3x4 b = v3x4_sub(fq_load(x, r[0][j + 1], r[1][j + 1], r[2][j + 1], r[3][j + 1]), P);  \
            s = fq_add(s, TERM4(a, b));                                                           \
            a = b;                                                                                \
        }                                                                                         \
        for (int j = jsimple < 0 ? 0 : jsimple; j < fmax; j++) {                                  \
            int sj[4];                                                                            \
            for (int l = 0; l < 4; l++)                                                           \
                sj[l] = j + 1 < d[l] ? j + 1 : 0;                                                 \
            v3x4 b = v3x4_sub(fq_load(x, r[0][sj[0]], r[1][sj[1]], r[2][sj[2]], r[3][sj[3]]), P);   \
            v3x4 t = TERM4(a, b);                                                                 \
            if (j >= fmin) {                                                                      \
                int keep[4];                                                                      \
                for (int l = 0; l < 4; l++)                                                       \
                    keep[l] = j < f[l];                                                           \
                t.x = f4_keep(t.x, keep);                                                         \
                t.y = f4_keep(t.y, keep);                                                         \
                t.z = f4_keep(t.z, keep);                                                         \
            }                                                                                     \
            s = fq_add(s, t);                                                                     \
            a = b;                                                                                \
        }                                                                                         \
        s = fq_scale(s, f4_div(f4_dup(1.0), f4_sqrt(v3x4_dot(s, s))));                            \
        double tx[4], ty[4], tz[4];                                                               \
        _mm256_storeu_pd(tx, s.x);                                                                \
        _mm256_storeu_pd(ty, s.y);                                                                \
        _mm256_storeu_pd(tz, s.z);                                                                \
        for (int l = 0; l < 4; l++) {                                                             \
            out[3 * (i + (size_t) l)] = tx[l];                                                    \
            out[3 * (i + (size_t) l) + 1] = ty[l];                                                \
            out[3 * (i + (size_t) l) + 2] = tz[l];                                                \
        }                                                                                         \
    }

#ifdef FAN_AVX512
/* For TERM8: AVX-512 and always inlined (as FAN_QUAD_TERM). */
#define FAN_OCT_TERM __attribute__((FAN_AVX512_TARGET, always_inline)) static inline
/* Points x[3 i_l .. 3 i_l + 2] of eight vertices, lane l = point l: fq_load's scheme
 * in 512 bits, the (x, y) pairs of the even points in one register, of the odd ones
 * in another, and x, y by one unpack each; the (y, z) pairs (x + 1) the same way for
 * z.  Nothing beyond the point's three doubles is read.  (Masked 256-bit loads of
 * [x y z 0] and a transposition by unpacks and lane shuffles, 8 loads instead of
 * 16, were slower: normal_angle 16.7 instead of 14.3 ns per vertex, normal_uniform
 * 12.7 instead of 9.3.  The indices come as scalar arguments: from a stack array,
 * read back as one vector, each face waited, 44 instead of 20 ns.)              */
FAN_AVX512_FN f8 fo_pairs(const double *p0, const double *p1, const double *p2, const double *p3)
{
    __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p0)), _mm_loadu_pd(p1), 1);
    __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p2)), _mm_loadu_pd(p3), 1);
    return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}
FAN_AVX512_FN v3x8 fo_load(const double *x, int i0, int i1, int i2, int i3, int i4, int i5, int i6, int i7)
{
    const double *p0 = x + 3 * (size_t) i0, *p1 = x + 3 * (size_t) i1, *p2 = x + 3 * (size_t) i2;
    const double *p3 = x + 3 * (size_t) i3, *p4 = x + 3 * (size_t) i4, *p5 = x + 3 * (size_t) i5;
    const double *p6 = x + 3 * (size_t) i6, *p7 = x + 3 * (size_t) i7;
    f8 a = fo_pairs(p0, p2, p4, p6), b = fo_pairs(p1, p3, p5, p7);
    f8 c = fo_pairs(p0 + 1, p2 + 1, p4 + 1, p6 + 1), d = fo_pairs(p1 + 1, p3 + 1, p5 + 1, p7 + 1);
    v3x8 r = {_mm512_unpacklo_pd(a, b), _mm512_unpackhi_pd(a, b), _mm512_unpackhi_pd(c, d)};
    return r;
}
/* fo_load of the points r[l][J(l)], l = 0..7 (J an expression in l). */
#define FO_LOAD_RING(x, r, J)                                                                     \
    fo_load(x, (r)[0][J(0)], (r)[1][J(1)], (r)[2][J(2)], (r)[3][J(3)], (r)[4][J(4)], (r)[5][J(5)],  \
            (r)[6][J(6)], (r)[7][J(7)])

/* fan_nfaces of vertices i .. i + 7 (i + 7 < nv) in 32-bit lanes, and their min and
 * max: deg = ring_off[i + l + 1] - ring_off[i + l]; deg when vflag == 0, deg - 1
 * when vflag == MESH_BOUNDARY and deg >= 2, else 0 (fan_nfaces lane by lane).    */
FAN_AVX512_FN __m256i fo_nfaces(const mesh *m, size_t i, int *fmin, int *fmax)
{
    __m256i off = _mm256_loadu_si256((const __m256i *) (m->ring_off + i));
    __m256i d = _mm256_sub_epi32(_mm256_loadu_si256((const __m256i *) (m->ring_off + i + 1)), off);
    __m256i fl = _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *) (m->vflag + i)));
    __m256i one = _mm256_set1_epi32(1);
    __m256i in = _mm256_cmpeq_epi32(fl, _mm256_setzero_si256());
    __m256i bd = _mm256_and_si256(_mm256_cmpeq_epi32(fl, _mm256_set1_epi32(MESH_BOUNDARY)), _mm256_cmpgt_epi32(d, one));
    __m256i f = _mm256_or_si256(_mm256_and_si256(in, d), _mm256_and_si256(bd, _mm256_sub_epi32(d, one)));
    __m256i lo = _mm256_min_epi32(f, _mm256_permute2x128_si256(f, f, 1));
    __m256i hi = _mm256_max_epi32(f, _mm256_permute2x128_si256(f, f, 1));
    lo = _mm256_min_epi32(lo, _mm256_shuffle_epi32(lo, 0x4e));
    hi = _mm256_max_epi32(hi, _mm256_shuffle_epi32(hi, 0x4e));
    lo = _mm256_min_epi32(lo, _mm256_shuffle_epi32(lo, 0xb1));
    hi = _mm256_max_epi32(hi, _mm256_shuffle_epi32(hi, 0xb1));
    *fmin = _mm256_cvtsi256_si32(lo);
    *fmax = _mm256_cvtsi256_si32(hi);
    return f;
}
#define FO_J0_(l) 0
#define FO_JS_(l) (j + 1) & -(j + 1 < d[l])
#define FO_JS2_(l) (j + 2) & -(j + 2 < d[l])
#define FO_J2_(l) (j + 2)
/* Step j's front (face j, while j < fmax) into n1, with the edge loads. */
#define FO_FRONT_STEP_(FRONT8)                                                                    \
    do {                                                                                          \
        n1 = s1;                                                                                  \
        if (j < fmax) {                                                                           \
            b = bn;                                                                               \
            /* r[l][j + 2 < d[l] ? j + 2 : 0], without branches */                                \
            if (j + 2 < dmin) /* no lane wraps yet */                                             \
                bn = v3x8_sub(FO_LOAD_RING(x, r, FO_J2_), P);                                     \
            else                                                                                  \
                bn = v3x8_sub(FO_LOAD_RING(x, r, FO_JS2_), P);                                    \
            n1 = FRONT8(a, b);                                                                    \
            a = b;                                                                                \
        }                                                                                         \
    } while (0)
/* FAN_NORMAL_OCT(OCT, S1, FRONT8, S2, MID8, BACK8): FAN_NORMAL_QUAD with eight lanes,
 * lane l = vertex i + l (returning 1; 0 without writing when a lane has no faces),
 * __mmask8 for the lanes past their face counts, and the
 * term in three stages: S1 FRONT8(a, b), S2 MID8(S1), v3x8 BACK8(S2), so that
 * BACK8(MID8(FRONT8(a, b))) is TERM on eight faces (the same IEEE operations lane by
 * lane).  Software pipelining: step j runs face j's front, face j - 1's middle and
 * face j - 2's back, each from values the step before produced, and loads the edge
 * face j + 1 will need; so the long chain of one face (loads, square root,
 * divisions, polynomial) is spread over three steps and the scheduler holds work
 * whose inputs are ready instead of operations waiting for their own face's
 * chain.  The sum is still over j = 0, 1, ... in order.                          */
#define FAN_NORMAL_OCT(OCT, S1, FRONT8, S2, MID8, BACK8)                                          \
    FAN_AVX512_FN int OCT(const mesh *m, size_t i, double *out)                                   \
    {                                                                                             \
        int fmin, fmax;                                                                           \
        __m256i fv8 = fo_nfaces(m, i, &fmin, &fmax);                                              \
        if (fmin <= 0)                                                                            \
            return 0; /* a vertex without faces: the caller's groups of four */                   \
        const int *r[8];                                                                          \
        int d[8], dmin = 1 << 30;                                                                 \
        for (int l = 0; l < 8; l++) {                                                             \
            r[l] = m->ring + m->ring_off[i + (size_t) l];                                         \
            d[l] = mesh_ring_len(m, i + (size_t) l);                                              \
            dmin = d[l] < dmin ? d[l] : dmin;                                                     \
        }                                                                                         \
        const double *x = m->x;                                                                   \
        int v = (int) i, j = 0;                                                                   \
        v3x8 P = fo_load(x, v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7);                  \
        /* Edges a = j, b = j + 1 and bn = j + 2 (index 0 past a lane's valence: for   \
         * b the closing edge of a closed fan, for bn a valid point, unused).  */                 \
        v3x8 a = v3x8_sub(FO_LOAD_RING(x, r, FO_J0_), P);                                         \
        v3x8 b = v3x8_sub(FO_LOAD_RING(x, r, FO_JS_), P);                                         \
        v3x8 bn = v3x8_sub(FO_LOAD_RING(x, r, FO_JS2_), P);                                       \
        S1 s1 = FRONT8(a, b), n1;                                                                 \
        a = b;                                                                                    \
        j = 1; /* step 1: the pipeline fills */                                                   \
        FO_FRONT_STEP_(FRONT8);                                                                   \
        S2 s2 = MID8(s1), n2;                                                                     \
        s1 = n1;                                                                                  \
        f8 z = f8_dup(0.0);                                                                       \
        v3x8 s = {z, z, z};                                                                       \
        for (j = 2;; j++) {                                                                       \
            /* Face j's front, face j - 1's middle, face j - 2's back (its term).  */            \
            FO_FRONT_STEP_(FRONT8);                                                               \
            n2 = j - 1 < fmax ? MID8(s1) : s2;                                                    \
            v3x8 t = BACK8(s2);                                                                   \
            if (j - 2 >= fmin) {                                                                  \
                /* the lanes with j - 2 < f[l] */                                                 \
                unsigned keep = (unsigned) _mm256_movemask_ps(                                    \
                    _mm256_castsi256_ps(_mm256_cmpgt_epi32(fv8, _mm256_set1_epi32(j - 2))));      \
                t.x = f8_keep(t.x, (__mmask8) keep);                                              \
                t.y = f8_keep(t.y, (__mmask8) keep);                                              \
                t.z = f8_keep(t.z, (__mmask8) keep);                                              \
            }                                                                                     \
            s = v3x8_add(s, t);                                                                   \
            if (j - 2 >= fmax - 1)                                                                \
                break;                                                                            \
            s1 = n1;                                                                              \
            s2 = n2;                                                                              \
        }                                                                                         \
        s = v3x8_scale(s, f8_div(f8_dup(1.0), f8_sqrt(v3x8_dot(s, s))));                          \
        double tx[8], ty[8], tz[8];                                                               \
        _mm512_storeu_pd(tx, s.x);                                                                \
        _mm512_storeu_pd(ty, s.y);                                                                \
        _mm512_storeu_pd(tz, s.z);                                                                \
        for (int l = 0; l < 8; l++) {                                                             \
            out[3 * (i + (size_t) l)] = tx[l];                                                    \
            out[3 * (i + (size_t) l) + 1] = ty[l];                                                \
            out[3 * (i + (size_t) l) + 2] = tz[l];                                                \
        }                                                                                         \
        return 1;                                                                                 \
    }
#else
#define FAN_NORMAL_OCT(OCT, S1, FRONT8, S2, MID8, BACK8)
#endif

/* One group of four from vertex i: QUAD when all four have faces, else two pairs. */
#define FAN_NORMAL_GROUP4(m, i, out, TERM, TERM2, QUAD)                                           \
    do {                                                                                          \
        size_t g4_i_ = (i);                                                                       \
        if (fan_nfaces(m, g4_i_) > 0 && fan_nfaces(m, g4_i_ + 1) > 0 && fan_nfaces(m, g4_i_ + 2) > 0 && \
            fan_nfaces(m, g4_i_ + 3) > 0) {                                                       \
            QUAD(m, g4_i_, out);                                                                  \
            break;                                                                                \
        }                                                                                         \
        FAN_NORMAL_PAIR(m, g4_i_, out, TERM, TERM2);                                              \
        FAN_NORMAL_PAIR(m, g4_i_ + 2, out, TERM, TERM2);                                          \
    } while (0)

#ifdef FAN_AVX512
/* Groups of eight (OCT, which does them when all eight have faces, else two groups
 * of four), from vertex 0 while fewer than eight are left; *done = the vertices
 * done.                                                                          */
#define FAN_NORMAL_RUN8(m, out, TERM, TERM2, QUAD, OCT, done)                                     \
    do {                                                                                          \
        long g8_ng_ = (long) ((m)->nv / 8);                                                       \
        _Pragma("omp parallel for schedule(static)")                                              \
        for (long g8_g_ = 0; g8_g_ < g8_ng_; g8_g_++) {                                           \
            size_t g8_i_ = 8 * (size_t) g8_g_;                                                    \
            if (OCT(m, g8_i_, out))                                                               \
                continue;                                                                         \
            FAN_NORMAL_GROUP4(m, g8_i_, out, TERM, TERM2, QUAD);                                  \
            FAN_NORMAL_GROUP4(m, g8_i_ + 4, out, TERM, TERM2, QUAD);                              \
        }                                                                                         \
        (done) = 8 * (size_t) g8_ng_;                                                             \
    } while (0)
#else
#define FAN_NORMAL_RUN8(m, out, TERM, TERM2, QUAD, OCT, done) ((void) 0)
#endif

/* FAN_NORMAL_LOOP8(m, out, lanes, TERM, TERM2, QUAD, OCT): every vertex, with groups
 * of eight when lanes >= 8 (fan_lanes), then groups of four when lanes >= 4, then
 * pairs and the lone last vertex; out[3i..3i+2] = fan_normal_average(m, i, TERM)
 * bit for bit whichever path a vertex takes.                                     */
#define FAN_NORMAL_LOOP8(m, out, lanes, TERM, TERM2, QUAD, OCT)                                   \
    do {                                                                                          \
        const mesh *f8_m_ = (m);                                                                  \
        double *f8_out_ = (out);                                                                  \
        int f8_lanes_ = (lanes);                                                                  \
        size_t f8_nv_ = f8_m_->nv, f8_done_ = 0;                                                  \
        if (f8_lanes_ >= 8)                                                                       \
            FAN_NORMAL_RUN8(f8_m_, f8_out_, TERM, TERM2, QUAD, OCT, f8_done_);                    \
        if (f8_lanes_ >= 4) {                                                                     \
            long f8_ng_ = (long) ((f8_nv_ - f8_done_) / 4);                                       \
            _Pragma("omp parallel for schedule(static)")                                          \
            for (long f8_g_ = 0; f8_g_ < f8_ng_; f8_g_++)                                         \
                FAN_NORMAL_GROUP4(f8_m_, f8_done_ + 4 * (size_t) f8_g_, f8_out_, TERM, TERM2, QUAD); \
            f8_done_ += 4 * (size_t) f8_ng_;                                                      \
        }                                                                                         \
        long f8_np_ = (long) ((f8_nv_ - f8_done_) / 2);                                           \
        _Pragma("omp parallel for schedule(static)")                                              \
        for (long f8_p_ = 0; f8_p_ < f8_np_; f8_p_++)                                             \
            FAN_NORMAL_PAIR(f8_m_, f8_done_ + 2 * (size_t) f8_p_, f8_out_, TERM, TERM2);          \
        if ((f8_nv_ - f8_done_) % 2)                                                              \
            v3_store(f8_out_ + 3 * (f8_nv_ - 1), fan_normal_average(f8_m_, f8_nv_ - 1, TERM));    \
    } while (0)
#else
#define FAN_NORMAL_QUAD(QUAD, TERM4)
#define FAN_NORMAL_OCT(OCT, S1, FRONT8, S2, MID8, BACK8)
#define FAN_NORMAL_LOOP8(m, out, lanes, TERM, TERM2, QUAD, OCT) FAN_NORMAL_LOOP(m, out, TERM, TERM2)
#endif

#endif
