/* fan.h: one-ring data for the tangent-weight quadratures (shared kernel).
 *
 * For an interior vertex P (vflag == 0, closed fan Q_0..Q_{m-1}, ordered
 * counter-clockwise seen from the normal side, see mesh.h) and a unit normal n at P,
 * fan_load fills, for j = 0..m-1 with edges a_j = Q_j - P and a_m = a_0:
 *   k[j]   = -2 <a_j, n> / |a_j|^2         discrete normal curvature along a_j
 *                                           (docs/conventions.md sign: unit sphere, outward n: +1)
 *   ang[j] (ang may be NULL: no angles, e.g. for classic Taubin, which saves the atan2)
 *          = the angle from direction j to direction j+1 (indices modulo m):
 *            use_beta == 0: alpha_j = angle(a_j, a_{j+1}) in [0, pi], the angle between
 *                           the edges themselves (the paper's practical choice);
 *            use_beta != 0: beta_j = atan2(<n, p_j x p_{j+1}>, <p_j, p_{j+1}>) in
 *                           (-pi, pi], the signed angle between the projections
 *                           p_j = a_j - <a_j, n> n onto the tangent plane (exact
 *                           geodesic angles when the a_j point along the geodesics);
 *   t[3j..3j+2] (t may be NULL) = p_j / |p_j|, the unit tangent direction of edge j,
 *            in world coordinates (for tensor quadratures: sum w_j k_j t_j t_j^T).
 * Langer, Belyaev, Seidel, Sec. 3.3 ("Discrete estimates for normal curvatures and
 * geodesic angles"); beta_j = phi_{j+1} - phi_j of Sec. 3.2.
 * Arrays are caller-provided with room for cap entries (t: 3 cap); cap =
 * m->max_valence always suffices.  Returns the valence m (>= 3), or -1 when the
 * vertex is not interior (boundary, non-manifold, isolated) or m > cap; the arrays
 * are then untouched.  A zero-length edge gives NaN in k (0/0), never a silent zero.
 * Nothing is allocated; the call is thread-safe.
 *
 * fan_tan_weights fills w[j] = (tan(mult ang[j-1]) + tan(mult ang[j])) / sum_l (...),
 * the paper's tangent weights (mult = 1, Theorem 3.2, eq. 5) or the Gaussian weights
 * w~ (mult = 2, eq. 6), raw: tan is infinite at mult*ang = 90 degrees and the sum can
 * be near zero, which gives huge or non-finite weights by design (no stabilisation).
 * Returns the raw sum (the denominator), so a caller can inspect it.
 * The weights stay tan(mult ang) of the stored angles, not the closed forms
 * |p x q| / <p, q> and 2 t / (1 - t^2) that would save the atan2 and tan: on the
 * rho = 0 torus of Table 1, exact right angles make the closed form infinite where
 * tan(atan2(s, 0)) = 1.6e16 stays finite, and the frozen table1 moves (taubin_quad
 * 378 non-finite vertices instead of 0, tangent_gauss 126 instead of 0,
 * taubin_quad_beta RMS K 1e30 instead of 2.6e6): a change of science, not of speed.
 *
 * fan_nfaces is the number of faces (P, Q_j, Q_{j+1}) of the fan of vertex i: the
 * valence m for an interior vertex, m - 1 for a boundary vertex (open fan, faces
 * j = 0..m-2), 0 for a non-manifold or isolated vertex (its ring is empty).  Face j
 * uses ring entries j and (j + 1) mod m.
 *
 * fan_gauss_quad evaluates Theorem 3.3 from normal curvatures k, mean-curvature
 * weights w (sum 1, killing e^{2i phi}) and Gaussian weights wt (sum 1, killing
 * e^{4i phi}):  H = sum_j w_j k_j,
 *   K = 3 H^2 - 2 sum_j wt_j k_j^2 + 4 H (sum_j wt_j k_j - H),
 * exact (K = k1 k2) for exact k_j = kappa(phi_j) whenever the weights satisfy those
 * conditions; any weights with those properties may be passed (e.g. stabilised ones).
 * If H is non-NULL it receives sum_j w_j k_j.
 *
 * fan_normal_average is the unit vector along sum_j term(a_j, a_{j+1}) over those
 * faces (a_j = Q_j - P), the common form of the face-averaged vertex normals
 * (Langer et al. Theorem 2.2: uniform, area, angle, Max's weights); term gets the
 * two edges of one face in counter-clockwise order.  A vertex without faces, or a
 * zero or non-finite sum, gives the NaN vector (v3_unit of zero).
 *
 * Scratch pattern for estimators (one allocation per thread, none per vertex):
 *     int cap = m->max_valence, fail = 0;
 *     #pragma omp parallel
 *     {
 *         double *k = hx_alloc(2 * (size_t) cap + 2, sizeof *k, "fan scratch");
 *         double *ang = k ? k + cap + 1 : NULL;      (+1: cap may be 0)
 *         if (!k) { #pragma omp atomic write  fail = 1; }
 *         #pragma omp for schedule(static)
 *         for (long i = 0; i < (long) m->nv; i++) {
 *             int deg = k ? fan_load(m, (size_t) i, n + 3 * i, 1, k, ang, NULL, cap) : -1;
 *             ...  (deg < 0: write NAN)
 *         }
 *         free(k);
 *     }
 *     if (fail) return HX_ENOMEM;   (hx_alloc has reported it)
 * Used by the tangent-weight estimators (tangent_beta, tangent_gauss, ...); the
 * face-averaged normals (normal_uniform, normal_area, normal_angle, normal_max) run
 * FAN_NORMAL_LOOP below, whose one-vertex form is fan_normal_average.
 *
 * fan_tangent_compute(m, n, out, use_beta, what) is that loop for the raw tangent-
 * weight quadratures: for every interior vertex, fan_load with use_beta, then
 *   what == FAN_MEAN:   out->H = sum_j w_j k_j            (Theorem 3.2, eq. 5),
 *   what == FAN_GAUSS:  out->K = fan_gauss_quad(k, w, w~)  (Theorem 3.3, eqs. 5, 6),
 * w = fan_tan_weights(ang, 1), w~ = fan_tan_weights(ang, 2); NaN for the vertices
 * fan_load rejects.  HX_OK, or HX_ENOMEM after reporting.  (tangent_beta,
 * tangent_gauss, tangent_gauss_beta.)                                              */
#ifndef FAN_H
#define FAN_H

#include "estbase.h"
#include "mesh.h"
#include "vec3.h"

#include <stddef.h>

int fan_load(const mesh *m, size_t i, const double n[3], int use_beta, double *k, double *ang,
             double *t, int cap);

double fan_tan_weights(int deg, const double *ang, double mult, double *w);

double fan_gauss_quad(int deg, const double *k, const double *w, const double *wt, double *H);

/* The rings of the w vertices i .. i + w - 1 of a lane group: r[l] the ring of
 * vertex i + l, d[l] its valence, and their smallest and largest. */
static inline void fan_group_rings(const mesh *m, size_t i, int w, const int **r, int *d, int *dmin, int *dmax)
{
    int lo = 1 << 30, hi = 0;
    for (int l = 0; l < w; l++) {
        r[l] = m->ring + m->ring_off[i + (size_t) l];
        d[l] = mesh_ring_len(m, i + (size_t) l);
        lo = d[l] < lo ? d[l] : lo;
        hi = d[l] > hi ? d[l] : hi;
    }
    *dmin = lo;
    *dmax = hi;
}

static inline int fan_nfaces(const mesh *m, size_t i)
{
    int deg = mesh_ring_len(m, i);
    if (m->vflag[i] == 0)
        return deg;
    if (m->vflag[i] == MESH_BOUNDARY && deg >= 2)
        return deg - 1;
    return 0;
}

/* Inline, so that the compiler inlines term as well (no call per face). */
static inline vec3 fan_normal_average(const mesh *m, size_t i, vec3 (*term)(vec3 a, vec3 b))
{
    int nf = fan_nfaces(m, i);
    if (nf <= 0)
        return v3((double) NAN, (double) NAN, (double) NAN);
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i);
    vec3 P = v3_load(m->x + 3 * i), sum = v3(0.0, 0.0, 0.0);
    /* Face j = (P, Q_j, Q_{j+1}); the last one of a closed fan wraps to Q_0. */
    vec3 a0 = v3_sub(v3_load(m->x + 3 * r[0]), P), a = a0;
    for (int j = 0; j < nf; j++) {
        vec3 b = j + 1 < deg ? v3_sub(v3_load(m->x + 3 * r[j + 1]), P) : a0;
        sum = v3_add(sum, term(a, b));
        a = b;
    }
    return v3_unit(sum);
}

enum { FAN_MEAN = 0, FAN_GAUSS = 1 };

int fan_tangent_compute(const mesh *m, const double *n, est_out *out, int use_beta, int what);

/* ---- two lanes: the one-ring loops run two vertices at a time ---------------
 * The one-ring estimators are bound by instructions and by the divider, not by
 * memory: the scalar tangent loop took about 500 instructions per vertex
 * (valgrind --tool=callgrind; the touch floor of bin/bench 88), and a square root
 * and two divisions per edge.  f2 is a pair of doubles, v3x2 a pair of 3-vectors
 * stored by component (the x of both lanes, the y, the z), so one instruction does
 * the arithmetic of two vertices' fans: SSE2 (every x86-64) when the compiler
 * offers it, else a struct of two doubles with the same operations (FAN_SCALAR
 * forces it).  A packed square root or division costs about what a scalar one does
 * (measured on this machine: 2.2 and 1.2 ns per instruction either way), so two
 * vertices per instruction halve the divider's time, and the two fans' dependency
 * chains overlap.  Every operation is one IEEE-rounded add, subtract, multiply,
 * divide or square root per lane, written in the order of the scalar vec3.h
 * expression it mirrors, and the compiler contracts nothing into fused
 * multiply-adds (-std=c11; the base x86-64 has none): a lane gives exactly the
 * bits of the scalar formula, so the estimators that use it (tangent,
 * FAN_NORMAL_LOOP's normals) produce the numbers of their one-vertex-at-a-time
 * forms; estimators/test_lanes.c checks this bit for bit on meshes whose vertex
 * pairs have different valences.  A lane that has run out of edges adds
 * f2_keep's -0.0, which leaves every sum as it was (x + -0.0 = x, also for x = +0
 * and -0).
 *   f2_set(lo, hi), f2_dup(a), f2_load2(p, q) = {*p, *q}, f2_lo, f2_hi, f2_add,
 *   f2_sub, f2_mul, f2_div, f2_sqrt, f2_keep(a, lo, hi) (the lanes not kept become
 *   -0.0);
 *   v3x2_load(x, i, j) = {x[3i..3i+2], x[3j..3j+2]}, v3x2_sub,
 *   v3x2_add, v3x2_scale(a, s), v3x2_cross, v3x2_dot (v3_cross's and v3_dot's
 *   expressions), v3x2_lane(a, l) (lane l as a vec3).                            */
#if defined(__SSE2__) && !defined(FAN_SCALAR)
#include <emmintrin.h>
typedef __m128d f2;
static inline f2 f2_set(double lo, double hi) { return _mm_set_pd(hi, lo); }
static inline f2 f2_dup(double a) { return _mm_set1_pd(a); }
static inline f2 f2_load2(const double *p, const double *q) { return _mm_loadh_pd(_mm_load_sd(p), q); }
static inline double f2_lo(f2 a) { return _mm_cvtsd_f64(a); }
static inline double f2_hi(f2 a) { return _mm_cvtsd_f64(_mm_unpackhi_pd(a, a)); }
static inline f2 f2_add(f2 a, f2 b) { return _mm_add_pd(a, b); }
static inline f2 f2_sub(f2 a, f2 b) { return _mm_sub_pd(a, b); }
static inline f2 f2_mul(f2 a, f2 b) { return _mm_mul_pd(a, b); }
static inline f2 f2_div(f2 a, f2 b) { return _mm_div_pd(a, b); }
static inline f2 f2_sqrt(f2 a) { return _mm_sqrt_pd(a); }
static inline f2 f2_keep(f2 a, int lo, int hi)
{
    __m128d k = _mm_castsi128_pd(_mm_set_epi64x(hi ? -1 : 0, lo ? -1 : 0));
    return _mm_or_pd(_mm_and_pd(k, a), _mm_andnot_pd(k, _mm_set1_pd(-0.0)));
}
#else
typedef struct { double lo, hi; } f2;
static inline f2 f2_set(double lo, double hi) { f2 r = {lo, hi}; return r; }
static inline f2 f2_dup(double a) { return f2_set(a, a); }
static inline f2 f2_load2(const double *p, const double *q) { return f2_set(*p, *q); }
static inline double f2_lo(f2 a) { return a.lo; }
static inline double f2_hi(f2 a) { return a.hi; }
static inline f2 f2_add(f2 a, f2 b) { return f2_set(a.lo + b.lo, a.hi + b.hi); }
static inline f2 f2_sub(f2 a, f2 b) { return f2_set(a.lo - b.lo, a.hi - b.hi); }
static inline f2 f2_mul(f2 a, f2 b) { return f2_set(a.lo * b.lo, a.hi * b.hi); }
static inline f2 f2_div(f2 a, f2 b) { return f2_set(a.lo / b.lo, a.hi / b.hi); }
static inline f2 f2_sqrt(f2 a) { return f2_set(sqrt(a.lo), sqrt(a.hi)); }
static inline f2 f2_keep(f2 a, int lo, int hi) { return f2_set(lo ? a.lo : -0.0, hi ? a.hi : -0.0); }
#endif

typedef struct { f2 x, y, z; } v3x2;

static inline v3x2 v3x2_load(const double *x, int i, int j)
{
    const double *p = x + 3 * (size_t) i, *q = x + 3 * (size_t) j;
    v3x2 r = {f2_load2(p, q), f2_load2(p + 1, q + 1), f2_load2(p + 2, q + 2)};
    return r;
}
static inline v3x2 v3x2_sub(v3x2 a, v3x2 b)
{
    v3x2 r = {f2_sub(a.x, b.x), f2_sub(a.y, b.y), f2_sub(a.z, b.z)};
    return r;
}
/* Same expression and order as v3_cross and v3_dot. */
static inline v3x2 v3x2_cross(v3x2 a, v3x2 b)
{
    v3x2 r = {f2_sub(f2_mul(a.y, b.z), f2_mul(a.z, b.y)), f2_sub(f2_mul(a.z, b.x), f2_mul(a.x, b.z)),
              f2_sub(f2_mul(a.x, b.y), f2_mul(a.y, b.x))};
    return r;
}
static inline f2 v3x2_dot(v3x2 a, v3x2 b)
{
    return f2_add(f2_add(f2_mul(a.x, b.x), f2_mul(a.y, b.y)), f2_mul(a.z, b.z));
}
static inline v3x2 v3x2_add(v3x2 a, v3x2 b)
{
    v3x2 r = {f2_add(a.x, b.x), f2_add(a.y, b.y), f2_add(a.z, b.z)};
    return r;
}
static inline v3x2 v3x2_scale(v3x2 a, f2 s)
{
    v3x2 r = {f2_mul(a.x, s), f2_mul(a.y, s), f2_mul(a.z, s)};
    return r;
}
static inline vec3 v3x2_lane(v3x2 a, int l)
{
    return l ? v3(f2_hi(a.x), f2_hi(a.y), f2_hi(a.z)) : v3(f2_lo(a.x), f2_lo(a.y), f2_lo(a.z));
}

/* FAN_NORMAL_LOOP(m, out, TERM, TERM2): the vertex loop of a face-averaged normal,
 * out[3i..3i+2] = fan_normal_average(m, i, TERM) for every vertex i, bit for bit,
 * two vertices at a time.  FAN_NORMAL_PAIR does vertices i (low lane) and
 * i + 1 (high lane): when both have faces they run face j = 0, 1, ... together,
 * TERM2 being TERM on the pairs (the same operations lane by lane); a lane past its
 * own face count adds -0.0 (x + -0.0 = x for every x, the zero of either sign
 * included), so each lane's sum is fan_normal_average's sum in its order, and so is
 * the normalisation.  A vertex without faces takes fan_normal_average.
 * TERM2(a, b, la, lb) also gets la = <a, a> and lb = <b, b>, computed once per edge
 * (the same bits as recomputing them; a TERM2 that does not read them costs
 * nothing, the compiler drops them).  TERM and TERM2 are function names (direct
 * calls, inlined).  OpenMP static schedule over the pairs; the results do not
 * depend on the thread count.  (Four lanes do not pay for the normals with at
 * most one division per face: gathering four fans' points costs more than the
 * divider saves, normal_max 18.6 against 15.6 ns per vertex with pairs.  They pay
 * where a face costs a square root and a division (normal_uniform) or an
 * arctangent (normal_angle): harness/fan_quad.h, also with eight lanes.)         */
#define FAN_NORMAL_PAIR(m, i, out, TERM, TERM2)                                                   \
    do {                                                                                          \
        const mesh *fl_m_ = (m);                                                                  \
        double *fl_out_ = (out);                                                                  \
        size_t fl_i_ = (i);                                                                       \
        int fl_f0_ = fan_nfaces(fl_m_, fl_i_), fl_f1_ = fan_nfaces(fl_m_, fl_i_ + 1);             \
        if (fl_f0_ <= 0 || fl_f1_ <= 0) {                                                         \
            v3_store(fl_out_ + 3 * fl_i_, fan_normal_average(fl_m_, fl_i_, TERM));                \
            v3_store(fl_out_ + 3 * fl_i_ + 3, fan_normal_average(fl_m_, fl_i_ + 1, TERM));        \
            break;                                                                                \
        }                                                                                         \
        const int *fl_r0_ = fl_m_->ring + fl_m_->ring_off[fl_i_];                                 \
        const int *fl_r1_ = fl_m_->ring + fl_m_->ring_off[fl_i_ + 1];                             \
        int fl_d0_ = mesh_ring_len(fl_m_, fl_i_), fl_d1_ = mesh_ring_len(fl_m_, fl_i_ + 1);       \
        int fl_fmin_ = fl_f0_ < fl_f1_ ? fl_f0_ : fl_f1_, fl_fmax_ = fl_f0_ < fl_f1_ ? fl_f1_ : fl_f0_; \
        v3x2 fl_P_ = v3x2_load(fl_m_->x, (int) fl_i_, (int) fl_i_ + 1);                           \
        v3x2 fl_a_ = v3x2_sub(v3x2_load(fl_m_->x, fl_r0_[0], fl_r1_[0]), fl_P_);                  \
        f2 fl_la_ = v3x2_dot(fl_a_, fl_a_);                                                       \
        f2 fl_z_ = f2_dup(0.0);                                                                   \
        v3x2 fl_s_ = {fl_z_, fl_z_, fl_z_};                                                       \
        for (int fl_j_ = 0; fl_j_ < fl_fmax_; fl_j_++) {                                          \
            int fl_s0_ = fl_j_ + 1 < fl_d0_ ? fl_j_ + 1 : 0;                                      \
            int fl_s1_ = fl_j_ + 1 < fl_d1_ ? fl_j_ + 1 : 0;                                      \
            v3x2 fl_b_ = v3x2_sub(v3x2_load(fl_m_->x, fl_r0_[fl_s0_], fl_r1_[fl_s1_]), fl_P_);    \
            f2 fl_lb_ = v3x2_dot(fl_b_, fl_b_);                                                   \
            v3x2 fl_t_ = TERM2(fl_a_, fl_b_, fl_la_, fl_lb_);                                     \
            if (fl_j_ >= fl_fmin_) {                                                              \
                int fl_k0_ = fl_j_ < fl_f0_, fl_k1_ = fl_j_ < fl_f1_;                             \
                fl_t_.x = f2_keep(fl_t_.x, fl_k0_, fl_k1_);                                       \
                fl_t_.y = f2_keep(fl_t_.y, fl_k0_, fl_k1_);                                       \
                fl_t_.z = f2_keep(fl_t_.z, fl_k0_, fl_k1_);                                       \
            }                                                                                     \
            fl_s_ = v3x2_add(fl_s_, fl_t_);                                                       \
            fl_a_ = fl_b_;                                                                        \
            fl_la_ = fl_lb_;                                                                      \
        }                                                                                         \
        fl_s_ = v3x2_scale(fl_s_, f2_div(f2_dup(1.0), f2_sqrt(v3x2_dot(fl_s_, fl_s_))));          \
        v3_store(fl_out_ + 3 * fl_i_, v3x2_lane(fl_s_, 0));                                       \
        v3_store(fl_out_ + 3 * fl_i_ + 3, v3x2_lane(fl_s_, 1));                                   \
    } while (0)

#define FAN_NORMAL_LOOP(m, out, TERM, TERM2)                                                      \
    do {                                                                                          \
        const mesh *fn_m_ = (m);                                                                  \
        double *fn_out_ = (out);                                                                  \
        size_t fn_nv_ = fn_m_->nv;                                                                \
        long fn_np_ = (long) (fn_nv_ / 2);                                                        \
        _Pragma("omp parallel for schedule(static)")                                              \
        for (long fn_p_ = 0; fn_p_ < fn_np_; fn_p_++)                                             \
            FAN_NORMAL_PAIR(fn_m_, 2 * (size_t) fn_p_, fn_out_, TERM, TERM2);                     \
        if (fn_nv_ % 2)                                                                           \
            v3_store(fn_out_ + 3 * (fn_nv_ - 1), fan_normal_average(fn_m_, fn_nv_ - 1, TERM));    \
    } while (0)

/* ---- four lanes (AVX, x86-64 with GCC or clang; chosen at run time) ----------
 * f4 and v3x4 are f2 and v3x2 with four lanes, for the processors that have AVX:
 * a packed square root or division of four doubles costs what one of two does
 * (measured here: 2.3 and 1.2 ns per instruction), so four vertices per
 * instruction halve the divider's time of the pairs again.  The same rule holds:
 * one IEEE operation per lane in the scalar order (AVX has no fused multiply-add),
 * so the same bits.  Functions using them carry FAN_AVX_FN (the target attribute);
 * fan_have_avx() says whether the processor has AVX.  Without FAN_AVX (another
 * processor or compiler, or FAN_SCALAR) the pairs do all the work.  Used by
 * tangent, whose two divisions and one square root per edge make the divider its
 * bound (19.2 -> 15.4 ns per vertex with four lanes).                            */
#if defined(__GNUC__) && defined(__x86_64__) && !defined(FAN_SCALAR)
#include <immintrin.h>
#define FAN_AVX 1
#define FAN_AVX_FN __attribute__((target("avx"))) static inline
typedef __m256d f4;
typedef struct { f4 x, y, z; } v3x4;
static inline int fan_have_avx(void) { return __builtin_cpu_supports("avx"); }
FAN_AVX_FN f4 f4_dup(double a) { return _mm256_set1_pd(a); }
FAN_AVX_FN f4 f4_add(f4 a, f4 b) { return _mm256_add_pd(a, b); }
FAN_AVX_FN f4 f4_sub(f4 a, f4 b) { return _mm256_sub_pd(a, b); }
FAN_AVX_FN f4 f4_mul(f4 a, f4 b) { return _mm256_mul_pd(a, b); }
FAN_AVX_FN f4 f4_div(f4 a, f4 b) { return _mm256_div_pd(a, b); }
FAN_AVX_FN f4 f4_sqrt(f4 a) { return _mm256_sqrt_pd(a); }
/* The lanes l with keep[l] == 0 become -0.0. */
FAN_AVX_FN f4 f4_keep(f4 a, const int keep[4])
{
    __m256d k = _mm256_castsi256_pd(_mm256_set_epi64x(keep[3] ? -1 : 0, keep[2] ? -1 : 0, keep[1] ? -1 : 0,
                                                      keep[0] ? -1 : 0));
    return _mm256_blendv_pd(_mm256_set1_pd(-0.0), a, k);
}
/* {x[o[0] + c], ..., x[o[3] + c]}: component c of four points. */
FAN_AVX_FN f4 f4_gather(const double *x, const size_t o[4], int c)
{
    return _mm256_set_pd(x[o[3] + (size_t) c], x[o[2] + (size_t) c], x[o[1] + (size_t) c], x[o[0] + (size_t) c]);
}
FAN_AVX_FN v3x4 v3x4_load(const double *x, int i0, int i1, int i2, int i3)
{
    size_t o[4] = {3 * (size_t) i0, 3 * (size_t) i1, 3 * (size_t) i2, 3 * (size_t) i3};
    v3x4 r = {f4_gather(x, o, 0), f4_gather(x, o, 1), f4_gather(x, o, 2)};
    return r;
}
FAN_AVX_FN v3x4 v3x4_sub(v3x4 a, v3x4 b)
{
    v3x4 r = {f4_sub(a.x, b.x), f4_sub(a.y, b.y), f4_sub(a.z, b.z)};
    return r;
}
FAN_AVX_FN v3x4 v3x4_cross(v3x4 a, v3x4 b)
{
    v3x4 r = {f4_sub(f4_mul(a.y, b.z), f4_mul(a.z, b.y)), f4_sub(f4_mul(a.z, b.x), f4_mul(a.x, b.z)),
              f4_sub(f4_mul(a.x, b.y), f4_mul(a.y, b.x))};
    return r;
}
FAN_AVX_FN f4 v3x4_dot(v3x4 a, v3x4 b)
{
    return f4_add(f4_add(f4_mul(a.x, b.x), f4_mul(a.y, b.y)), f4_mul(a.z, b.z));
}

/* ---- eight lanes (AVX-512 F and DQ; chosen at run time) ----------------------
 * f8 and v3x8 are f4 and v3x4 with eight lanes, for the processors with AVX-512
 * (F for the arithmetic and the masks, DQ for the bit operations on doubles): the
 * same rule, one IEEE operation per lane in the scalar order, no fused multiply-add
 * (the project never contracts), so the same bits.  Functions using them carry
 * FAN_AVX512_FN; fan_have_avx512() says whether the processor (and the operating
 * system, which must save the 512-bit registers: __builtin_cpu_supports checks
 * that) has both, and AVX2, whose integer loads fan_quad.h's face counts use (every
 * processor with AVX-512 F has it; the check says so explicitly).  Selections are masks (__mmask8) and blends, which pick whole
 * lanes, so they keep each lane's bits.  Used by harness/fan_quad.h's eight-vertex
 * kernels (normal_uniform, normal_angle).                                        */
#define FAN_AVX512 1
/* The target of every function using f8 (one string, so that they inline into each other). */
#define FAN_AVX512_TARGET target("avx512f,avx512dq")
#define FAN_AVX512_FN __attribute__((FAN_AVX512_TARGET)) static inline
typedef __m512d f8;
typedef struct { f8 x, y, z; } v3x8;
static inline int fan_have_avx512(void)
{
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx2");
}
FAN_AVX512_FN f8 f8_dup(double a) { return _mm512_set1_pd(a); }
FAN_AVX512_FN f8 f8_add(f8 a, f8 b) { return _mm512_add_pd(a, b); }
FAN_AVX512_FN f8 f8_sub(f8 a, f8 b) { return _mm512_sub_pd(a, b); }
FAN_AVX512_FN f8 f8_mul(f8 a, f8 b) { return _mm512_mul_pd(a, b); }
FAN_AVX512_FN f8 f8_div(f8 a, f8 b) { return _mm512_div_pd(a, b); }
FAN_AVX512_FN f8 f8_sqrt(f8 a) { return _mm512_sqrt_pd(a); }
/* The lanes l with bit l of keep clear become -0.0. */
FAN_AVX512_FN f8 f8_keep(f8 a, __mmask8 keep) { return _mm512_mask_blend_pd(keep, _mm512_set1_pd(-0.0), a); }
FAN_AVX512_FN v3x8 v3x8_sub(v3x8 a, v3x8 b)
{
    v3x8 r = {f8_sub(a.x, b.x), f8_sub(a.y, b.y), f8_sub(a.z, b.z)};
    return r;
}
FAN_AVX512_FN v3x8 v3x8_add(v3x8 a, v3x8 b)
{
    v3x8 r = {f8_add(a.x, b.x), f8_add(a.y, b.y), f8_add(a.z, b.z)};
    return r;
}
FAN_AVX512_FN v3x8 v3x8_scale(v3x8 a, f8 s)
{
    v3x8 r = {f8_mul(a.x, s), f8_mul(a.y, s), f8_mul(a.z, s)};
    return r;
}
FAN_AVX512_FN v3x8 v3x8_cross(v3x8 a, v3x8 b)
{
    v3x8 r = {f8_sub(f8_mul(a.y, b.z), f8_mul(a.z, b.y)), f8_sub(f8_mul(a.z, b.x), f8_mul(a.x, b.z)),
              f8_sub(f8_mul(a.x, b.y), f8_mul(a.y, b.x))};
    return r;
}
FAN_AVX512_FN f8 v3x8_dot(v3x8 a, v3x8 b)
{
    return f8_add(f8_add(f8_mul(a.x, b.x), f8_mul(a.y, b.y)), f8_mul(a.z, b.z));
}

#else
static inline int fan_have_avx(void) { return 0; }
static inline int fan_have_avx512(void) { return 0; }
#endif

#endif
