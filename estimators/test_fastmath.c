/* test_fastmath.c: harness/fastmath.h's hx_atan2p against libm, lane by lane.
 *
 * Group "fastmath":
 *  - the coefficient table: Q_n(w) = sum_k C_k w^k against Q(w) = (atan sqrt w -
 *    sqrt w) / w^(3/2), the power series summed in long double, on 20001 points of
 *    [0, 0.56^2]: the arctangent's relative truncation error |u^3 (Q - Q_n)| /
 *    atan u must stay below 2^-56 (scripts/gen_atan.c measured 2^-57.1), so a
 *    changed or mistyped coefficient fails here even where the ulp test would not
 *    see it;
 *  - accuracy: |hx_atan2p(y, x) - atan2(y, x)| <= 2 ulp of libm's result, and
 *    <= 2 ulp of the exact value (atan2l, 64-bit long double), on 400000 random
 *    inputs of the corner-angle domain (y >= 0, any x: uniform angles in [0, pi]
 *    at magnitudes 1e-150 .. 1e150; ratios y / |x| within 1e-12 of the 0.55 range
 *    threshold and of 1, both orders and both signs of x; y or |x| subnormal beside
 *    a normal partner; near-right and near-straight angles) and on edge inputs
 *    (y = 0 with x > 0 and x < 0, x = +0 and -0, tiny, huge, 2^1021 and beyond,
 *    infinities, NaN, y = -0, both subnormal): those outside the main path must be
 *    libm's result bit for bit;
 *  - lanes: hx_atan2p2 (SSE2), hx_atan2p4 (AVX) and hx_atan2p8 (AVX-512: its front
 *    and back halves, as normal_angle's pipelined loop runs them), the last two when
 *    the processor has them, give hx_atan2p's bits in every lane on all those
 *    inputs, edge lanes mixed with ordinary ones (the output says which ran);
 *  - normal_angle on a Delaunay mesh against the same formula with libm's atan2:
 *    the normals agree to 1e-14 (the angles move by rounding only).
 * It prints the largest errors it measured.                                      */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fastmath.h"
#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../surfaces/surface.h"

#include <float.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* |got - want| in ulps of want (the spacing of doubles at |want|; the smallest
 * subnormal at 0). */
static double fm_ulps(long double got, long double want)
{
    double w = fabs((double) want);
    double ulp = w == 0.0 ? 0x1p-1074 : nextafter(w, INFINITY) - w;
    if (!isfinite(ulp))
        ulp = w - nextafter(w, 0.0);
    return (double) (fabsl(got - want) / (long double) ulp);
}

/* Q(w) by its power series in long double (w <= 0.5: 60 terms suffice). */
static long double fm_q_series(long double w)
{
    long double s = 0.0L;
    for (int k = 60; k >= 1; k--) {
        long double t = powl(w, (long double) (k - 1)) / (long double) (2 * k + 1);
        s += (k % 2 ? -t : t);
    }
    return s;
}

static void test_fastmath_table(void)
{
    double worst = 0.0;
    for (int i = 1; i <= 20000; i++) {
        long double u = 0.56L * i / 20000.0L, w = u * u, q = 0.0L;
        for (int k = HX_ATAN_NC - 1; k >= 0; k--)
            q = q * w + (long double) HX_ATAN_C[k];
        double e = (double) (fabsl(u * w * (fm_q_series(w) - q)) / atanl(u));
        worst = e > worst ? e : worst;
    }
    printf("fastmath: coefficient table, largest relative truncation error %.3g = 2^%.1f\n", worst, log2(worst));
    CHECK_LE(worst, 0x1p-56);
    /* K_lo = K_hi * HX_PI_RATIO is exactly the low part of each constant. */
    CHECK(HX_PI_HI * HX_PI_RATIO == HX_PI_LO && HX_PI2_HI * HX_PI_RATIO == HX_PI2_LO);
    CHECK(HX_PI4_HI * HX_PI_RATIO == HX_PI4_LO && HX_3PI4_HI * HX_PI_RATIO == HX_3PI4_LO);
    /* and hi + lo is the constant to 2^-106: 4 (pi/4) = pi, 3 (pi/4) = 3pi/4, in long double. */
    CHECK(fabsl(4.0L * ((long double) HX_PI4_HI + HX_PI4_LO) - ((long double) HX_PI_HI + HX_PI_LO)) < 1e-30L);
    CHECK(fabsl(3.0L * ((long double) HX_PI4_HI + HX_PI4_LO) - ((long double) HX_3PI4_HI + HX_3PI4_LO)) < 1e-18L);
    CHECK(fabsl((long double) HX_PI_HI + HX_PI_LO - 3.14159265358979323846264338327950288L) < 1e-18L);
}

enum { FM_N = 400000 };

/* Input t of the random set (kinds cycle with t). */
static void fm_input(gsl_rng *r, int t, double *y, double *x)
{
    double sx = gsl_rng_uniform(r) < 0.5 ? -1.0 : 1.0;
    switch (t % 8) {
    case 0:
    case 1: { /* uniform angle, any magnitude */
        double a = M_PI * gsl_rng_uniform(r), m = pow(10.0, 300.0 * (gsl_rng_uniform(r) - 0.5));
        *y = m * sin(a);
        *x = m * cos(a);
        break;
    }
    case 2: { /* ratio at the range threshold, either order */
        double q = HX_ATAN_SPLIT * (1.0 + 2e-12 * (gsl_rng_uniform(r) - 0.5)), m = exp(gsl_rng_uniform(r) * 20.0 - 10.0);
        if (gsl_rng_uniform(r) < 0.5)
            *y = q * m, *x = sx * m;
        else
            *y = m, *x = sx * q * m;
        break;
    }
    case 3: { /* ratio near 1 (angles near pi/4 and 3 pi/4) */
        double m = exp(gsl_rng_uniform(r) * 20.0 - 10.0);
        *y = m;
        *x = sx * m * (1.0 + 2e-12 * (gsl_rng_uniform(r) - 0.5));
        break;
    }
    case 4: /* near-right angles: |x| << y */
        *y = 1.0 + gsl_rng_uniform(r);
        *x = sx * pow(10.0, -20.0 * gsl_rng_uniform(r));
        break;
    case 5: /* near 0 and near pi: y << |x| */
        *y = pow(10.0, -20.0 * gsl_rng_uniform(r));
        *x = sx * (1.0 + gsl_rng_uniform(r));
        break;
    case 6: /* a subnormal beside a normal partner (mx >= 2^-1020: the main path) */
        if (gsl_rng_uniform(r) < 0.5)
            *y = gsl_rng_uniform(r) * 0x1p-1022, *x = sx * 0x1p-1010 * (1.0 + gsl_rng_uniform(r));
        else
            *y = 0x1p-1010 * (1.0 + gsl_rng_uniform(r)), *x = sx * gsl_rng_uniform(r) * 0x1p-1022;
        break;
    default: { /* small integers: exact ratios, equal magnitudes */
        *y = (double) gsl_rng_uniform_int(r, 8);
        *x = sx * (double) gsl_rng_uniform_int(r, 8);
        break;
    }
    }
}

static const double fm_edges[][2] = {
    {0.0, 1.0}, {0.0, -1.0}, {0.0, 0x1p-1000}, {0.0, -0x1p-1000}, {1.0, 0.0}, {1.0, -0.0},
    {0x1p-1000, 0.0}, {0x1p-1000, -0.0}, {0.0, 0.0}, {0.0, -0.0}, {-0.0, 1.0}, {-0.0, -1.0},
    {0x1p-1074, 0x1p-1074}, {0x1p-1074, -0x1p-1074}, {0x1p-1074, 1.0}, {0x1p-1074, -1.0},
    {1.0, 0x1p-1074}, {1.0, -0x1p-1074}, {0x1p-1022, 0x1p-1022}, {0x1p-1020, -0x1p-1020},
    {0x1p-1021, 0x1p-1021}, {DBL_MAX, DBL_MAX}, {DBL_MAX, -1.0}, {1.0, -DBL_MAX},
    {0x1p1020, 0x1p1020}, {0x1p1021, 1.0}, {0x1p1020, -0x1p1020}, {INFINITY, 1.0},
    {INFINITY, INFINITY}, {INFINITY, -INFINITY}, {1.0, INFINITY}, {1.0, -INFINITY},
    {0.0, INFINITY}, {0.0, -INFINITY}, {NAN, 1.0}, {1.0, NAN}, {-1.0, 1.0}, {-1.0, -1.0},
    {0.55, 1.0}, {0.55, -1.0}, {1.0, 0.55}, {1.0, -0.55}, {1.0, 1.0}, {1.0, -1.0},
    {1e-300, 1e300}, {1e300, -1e-300}, {3.0, 4.0}, {4.0, -3.0},
};

#ifdef FAN_AVX
FAN_AVX_FN void fm_lanes4(const double *y, const double *x, double *out)
{
    _mm256_storeu_pd(out, hx_atan2p4(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
}
#endif
#ifdef FAN_AVX512
FAN_AVX512_FN void fm_lanes8(const double *y, const double *x, double *out)
{
    _mm512_storeu_pd(out, hx_atan2p8(_mm512_loadu_pd(y), _mm512_loadu_pd(x)));
}
#endif

static void test_fastmath_accuracy(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 2026);
    size_t ne = sizeof fm_edges / sizeof fm_edges[0], n = FM_N + ne;
    double *y = hx_alloc(4 * n, sizeof *y, "fastmath test");
    if (!y) {
        CHECK(y != NULL);
        gsl_rng_free(r);
        return;
    }
    double *x = y + n, *g = x + n, *v = g + n; /* v: the four-lane results */
    (void) v;
    for (size_t t = 0; t < FM_N; t++)
        fm_input(r, (int) t, y + t, x + t);
    /* The edges at scattered places, so that they share vectors with ordinary lanes. */
    for (size_t k = 0; k < ne; k++) {
        y[FM_N + k] = y[k * 7 + 1];
        x[FM_N + k] = x[k * 7 + 1];
        y[k * 7 + 1] = fm_edges[k][0];
        x[k * 7 + 1] = fm_edges[k][1];
    }
    double max_lib = 0.0, max_exact = 0.0, max_libm_exact = 0.0;
    long main_path = 0, special_bad = 0, lane2_bad = 0, lane4_bad = 0, lane8_bad = 0;
    const char *ran4 = "no", *ran8 = "no";
    for (size_t t = 0; t < n; t++) {
        double a = fabs(x[t]), mx = y[t] > a ? y[t] : a;
        int special = signbit(y[t]) || !(y[t] >= 0.0) || !(mx < HX_ATAN_BIG) || mx < HX_ATAN_TINY;
        g[t] = hx_atan2p(y[t], x[t]);
        double l = atan2(y[t], x[t]);
        if (special) {
            special_bad += !tu_same_bits(g[t], l);
            continue;
        }
        main_path++;
        long double e = atan2l((long double) y[t], (long double) x[t]);
        double d = fm_ulps(g[t], l), de = fm_ulps(g[t], e), dl = fm_ulps(l, e);
        if (!(d <= 2.0) || !(de <= 2.0))
            if (max_lib <= 2.0 && max_exact <= 2.0)
                printf("FAIL detail: hx_atan2p(%a, %a) = %a, libm %a (%.2f ulp), exact %.3Lg (%.2f ulp)\n", y[t],
                       x[t], g[t], l, d, e, de);
        max_lib = d > max_lib || isnan(d) ? d : max_lib;
        max_exact = de > max_exact || isnan(de) ? de : max_exact;
        max_libm_exact = dl > max_libm_exact ? dl : max_libm_exact;
    }
    for (size_t t = 0; t + 1 < n; t += 2) {
        f2 q = hx_atan2p2(f2_set(y[t], y[t + 1]), f2_set(x[t], x[t + 1]));
        lane2_bad += !tu_same_bits(f2_lo(q), g[t]) + !tu_same_bits(f2_hi(q), g[t + 1]);
    }
#ifdef FAN_AVX
    if (fan_have_avx()) {
        for (size_t t = 0; t + 3 < n; t += 4)
            fm_lanes4(y + t, x + t, v + t);
        for (size_t t = 0; t + 3 < n; t += 4)
            for (int l = 0; l < 4; l++)
                lane4_bad += !tu_same_bits(v[t + (size_t) l], g[t + (size_t) l]);
        ran4 = "yes";
    }
#endif
#ifdef FAN_AVX512
    if (fan_have_avx512()) {
        for (size_t t = 0; t + 7 < n; t += 8)
            fm_lanes8(y + t, x + t, v + t);
        for (size_t t = 0; t + 7 < n; t += 8)
            for (int l = 0; l < 8; l++)
                lane8_bad += !tu_same_bits(v[t + (size_t) l], g[t + (size_t) l]);
        ran8 = "yes";
    }
#endif
    printf("fastmath: lanes against hx_atan2p: 2 (SSE2) yes, 4 (AVX) %s, 8 (AVX-512) %s\n", ran4, ran8);
    printf("fastmath: hx_atan2p on %ld main-path inputs: largest error %.3f ulp against libm's atan2, %.3f ulp "
           "against the exact value (libm's own: %.3f); %zu edge inputs\n",
           main_path, max_lib, max_exact, max_libm_exact, ne);
    CHECK(main_path > FM_N - 1000);
    CHECK_LE(max_lib, 2.0);
    CHECK_LE(max_exact, 2.0);
    CHECK(special_bad == 0);
    CHECK(lane2_bad == 0);
    CHECK(lane4_bad == 0);
    CHECK(lane8_bad == 0);
    free(y);
    gsl_rng_free(r);
}

/* normal_angle against the formula with libm's atan2 (angles by rounding only). */
static void test_fastmath_normal_angle(void)
{
    const surface *s = surf_find("expgraph");
    const sampler *sm = samp_find("delaunay");
    CHECK(s && sm);
    if (!s || !sm)
        return;
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_opts o = {.h = 0.05, .rho = 0.0, .seed = 7};
    samp_defaults(sm, &o);
    o.h = 0.05;
    mesh *m = NULL;
    CHECK(samp_mesh(sm, s, par, &o, NULL, &m, NULL) == HX_OK);
    double *e = m ? tu_run("normal_angle", m, NULL, 12345.0) : NULL;
    double worst = 0.0;
    long finite = 0, mismatch = 0;
    for (size_t i = 0; e && i < m->nv; i++) {
        int deg = mesh_ring_len(m, i), nf = fan_nfaces(m, i);
        vec3 want = v3((double) NAN, (double) NAN, (double) NAN);
        if (nf > 0) {
            const int *r = m->ring + m->ring_off[i];
            vec3 P = v3_load(m->x + 3 * i), sum = v3(0.0, 0.0, 0.0);
            for (int j = 0; j < nf; j++) {
                vec3 a = v3_sub(v3_load(m->x + 3 * r[j]), P), b = v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P);
                vec3 c = v3_cross(a, b);
                double sn = sqrt(v3_dot(c, c));
                sum = v3_add(sum, v3_scale(c, atan2(sn, v3_dot(a, b)) / sn));
            }
            want = v3_unit(sum);
        }
        if (!isfinite(want.x) || !isfinite(e[3 * i])) {
            mismatch += isfinite(want.x) != isfinite(e[3 * i]);
            continue;
        }
        finite++;
        double d = fmax(fabs(e[3 * i] - want.x), fmax(fabs(e[3 * i + 1] - want.y), fabs(e[3 * i + 2] - want.z)));
        worst = d > worst ? d : worst;
    }
    printf("fastmath: normal_angle against libm's atan2 on %ld vertices: largest component difference %.3g\n",
           finite, worst);
    CHECK(finite > 100);
    CHECK(mismatch == 0);
    CHECK_LE(worst, 1e-14);
    free(e);
    mesh_free(m);
}

void test_fastmath(void)
{
    test_fastmath_table();
    test_fastmath_accuracy();
    test_fastmath_normal_angle();
}
