/* fan_quad.h: the face-averaged normals four vertices at a time (AVX lanes).
 *
 * FAN_NORMAL_LOOP4(m, out, TERM, TERM2, QUAD) is harness/fan.h's FAN_NORMAL_LOOP
 * with a four-lane kernel in front: out[3i..3i+2] = fan_normal_average(m, i, TERM)
 * for every vertex i, bit for bit.  When the processor has AVX (fan_have_avx), the
 * vertices run in groups i = 4g .. 4g + 3; a group whose four vertices all have
 * faces goes to QUAD(m, i, out), defined by FAN_NORMAL_QUAD(QUAD, TERM4); any other
 * group runs as two FAN_NORMAL_PAIRs, and the vertices after the last group (and
 * every vertex without AVX) run FAN_NORMAL_LOOP's pairs.
 * FAN_NORMAL_QUAD(QUAD, TERM4) defines the kernel: lane l is vertex i + l; face j
 * = (P, Q_j, Q_{j+1}) runs in all four lanes at once, TERM4(a, b) being TERM on
 * four faces (v3x4 edges; the same IEEE operations lane by lane, in TERM's order,
 * no fused multiply-add); a lane past its own face count adds -0.0 (f4_keep; x +
 * -0.0 = x for every x), so each lane's sum is fan_normal_average's sum in its
 * order, and so is the normalisation s (1 / sqrt(<s, s>)).  TERM4 must carry
 * FAN_QUAD_TERM (AVX, always inlined).
 * Why four lanes for these two: the pairs pay one packed square root or division
 * per two faces (about 2.3 and 1.2 ns each on this machine, fan.h), and
 * normal_uniform needs a square root and a division per face, normal_angle a square
 * root and two divisions plus a 14-term polynomial (harness/fastmath.h): there the
 * divider and the arithmetic, halved again by four lanes, outweigh the cost of
 * gathering four fans' points, which made four lanes lose for normal_max (one
 * division per face).  Used by estimators/normal_uniform.c and normal_angle.c;
 * estimators/test_lanes.c checks the bits.                                        */
#ifndef FAN_QUAD_H
#define FAN_QUAD_H

#include "fan.h"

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

#define FAN_NORMAL_LOOP4(m, out, TERM, TERM2, QUAD)                                               \
    do {                                                                                          \
        const mesh *f4_m_ = (m);                                                                  \
        double *f4_out_ = (out);                                                                  \
        size_t f4_nv_ = f4_m_->nv, f4_done_ = 0;                                                  \
        if (fan_have_avx()) {                                                                     \
            long f4_ng_ = (long) (f4_nv_ / 4);                                                    \
            _Pragma("omp parallel for schedule(static)")                                          \
            for (long f4_g_ = 0; f4_g_ < f4_ng_; f4_g_++) {                                       \
                size_t f4_i_ = 4 * (size_t) f4_g_;                                                \
                if (fan_nfaces(f4_m_, f4_i_) > 0 && fan_nfaces(f4_m_, f4_i_ + 1) > 0 &&           \
                    fan_nfaces(f4_m_, f4_i_ + 2) > 0 && fan_nfaces(f4_m_, f4_i_ + 3) > 0) {       \
                    QUAD(f4_m_, f4_i_, f4_out_);                                                  \
                    continue;                                                                     \
                }                                                                                 \
                FAN_NORMAL_PAIR(f4_m_, f4_i_, f4_out_, TERM, TERM2);                              \
                FAN_NORMAL_PAIR(f4_m_, f4_i_ + 2, f4_out_, TERM, TERM2);                          \
            }                                                                                     \
            f4_done_ = 4 * (size_t) f4_ng_;                                                       \
        }                                                                                         \
        long f4_np_ = (long) ((f4_nv_ - f4_done_) / 2);                                           \
        _Pragma("omp parallel for schedule(static)")                                              \
        for (long f4_p_ = 0; f4_p_ < f4_np_; f4_p_++)                                             \
            FAN_NORMAL_PAIR(f4_m_, f4_done_ + 2 * (size_t) f4_p_, f4_out_, TERM, TERM2);          \
        if ((f4_nv_ - f4_done_) % 2)                                                              \
            v3_store(f4_out_ + 3 * (f4_nv_ - 1), fan_normal_average(f4_m_, f4_nv_ - 1, TERM));    \
    } while (0)
#else
#define FAN_NORMAL_QUAD(QUAD, TERM4)
#define FAN_NORMAL_LOOP4(m, out, TERM, TERM2, QUAD) FAN_NORMAL_LOOP(m, out, TERM, TERM2)
#endif

#endif
