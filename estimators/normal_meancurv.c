/* normal_meancurv.c: vertex normal along the discrete mean curvature vector.
 *
 *   k = (1 / (4 A)) sum_j w_j a_j,  w_j = cot gamma_j + cot delta_j,  a_j = Q_j - P,
 *   n = sigma S / |S|,  S = sum_j w_j a_j,  sigma = +1 if <S, N> > 0 else -1,
 * with N the sum of the fan's face cross products (area normal).  S = -4 A H n for a
 * smooth surface, so S points against the outward normal where H > 0; sigma orients
 * the result like the faces.  A (Voronoi or mixed) only scales k and drops out.
 * Flat fallback: where |S| <= 1024 DBL_EPSILON sum_j |a_j| the vector is round-off
 * (a planar or nearly planar fan, H ~ 0) and has no direction; the vertex then gets
 * the area normal N / |N| instead.  The threshold is the round-off level of S
 * relative to the fan's edge scale, not a tuning constant.
 * Caveat (Theorem 2.3 bounds k - H n, not the angle): the direction is only as good
 * as |H| is large against that O(h) error, so near curves H = 0 and on coarse
 * irregular fans single vertices can be far off, unlike face-averaged normals.
 * Interior vertices only (the cotangent sum of an open fan is not a curvature
 * vector); boundary, non-manifold and degenerate fans give NaN.
 * Langer, Belyaev, Seidel, Sec. 2.2 and Theorem 2.3 (linear convergence, quadratic
 * at regular vertices); Meyer, Desbrun, Schroeder, Barr 2003, eq. (8).
 * Cost: per face one cross product, one square root, one division and the two
 * cotangents (cotan_vertex_normal: S, N, L2 only; the Voronoi and mixed areas of
 * cotan_vertex are not formed).  Groups of eight consecutive interior vertices run
 * in harness/cotan_quad.h's AVX-512 lanes where the processor has AVX-512 F and
 * VL, of four in AVX lanes where it has AVX; every lane does the scalar operations
 * in the scalar order, so the normals are bit for bit those of the one-vertex loop
 * (estimators/test_lanes.c; experiments/normals.exp: no table cell moves).  The
 * lanes end with |S|, the bound 1024 eps sqrt(deg L2) and S sigma / |S|; a lane
 * with a degenerate face or |S| at or below that bound (flat or near the flat
 * threshold) is redone by mc_vertex, the scalar path, which decides as before.
 * bin/bench --sizes 1e6 --no-samplers --only touch,normal_meancurv --repeats 7
 * (one thread, CPU time, median; grid on the perturbed exp graph, 1001385
 * vertices), three alternating runs of the old and new builds at load 1.5 .. 1.7
 * on this 2-core AMD EPYC (Zen 5): 72.3 .. 72.8 -> 12.1 .. 12.3 ns per vertex,
 * 15.3 -> 2.6 times the touch floor (4.7 ns).  Of that: dropping the areas,
 * 74 -> 55 ns; the same code limited to AVX lanes 26.2 ns, to no lanes 57
 * (HX_FAN_LANES=4 and 2).  At 1e7 vertices (--repeats 3):
 * 74.1 -> 12.2 ns, 14.3 -> 2.4 times the floor.  Delaunay sampler at 1e6
 * (irregular valences, --repeats 5, two runs each): 97 .. 138 -> 26 .. 27 ns
 * per vertex (touch 13 .. 19 ns on that mesh).  With the eight points passed to
 * fo_load as arguments instead of through a stack array (cotan_quad.h): 12.3 ->
 * 10.4 ns at 1e6, 2.7 -> 2.3 times the floor (4.5 ns; two alternating runs, --repeats
 * 5, near idle).                                                                  */
#include "estimator.h"

#include "../harness/cotan.h"
#include "../harness/cotan_quad.h"

#include <float.h>
#include <math.h>

#define MC_TOL (1024.0 * DBL_EPSILON)

/* One vertex, the scalar path (and the reference of the lanes).  Never inlined
 * into the lanes' AVX-512 functions: compiled for the base target, a compiler that
 * contracts a * b + c (clang's default) finds no fused multiply-add to use.     */
__attribute__((noinline)) static void mc_vertex(const mesh *m, size_t i, double *out)
{
    cotan_sums c;
    if (cotan_vertex_normal(m, i, &c) != 0) {
        v3_store(out + 3 * i, v3((double) NAN, (double) NAN, (double) NAN));
        return;
    }
    /* Flat fan: fall back to the area normal.  The edge scale L = sum_j |a_j| of
     * the round-off test lies between sqrt(L2) and sqrt(deg L2) (L2 = sum_j
     * |a_j|^2, Cauchy-Schwarz), so its square roots are only taken when |S| is
     * within those bounds of the threshold: the same decision (up to the rounding
     * of the bounds themselves), rarely any work.                               */
    int deg = mesh_ring_len(m, i);
    double s = v3_norm(c.S), tol = MC_TOL;
    int flat = s <= tol * sqrt(c.L2);
    if (!flat && s <= tol * sqrt((double) deg * c.L2)) {
        const int *r = m->ring + m->ring_off[i];
        vec3 P = v3_load(m->x + 3 * i);
        double L = 0.0;
        for (int j = 0; j < deg; j++)
            L += v3_norm(v3_sub(v3_load(m->x + 3 * r[j]), P));
        flat = s <= tol * L;
    }
    if (flat) {
        v3_store(out + 3 * i, v3_unit(c.N));
        return;
    }
    /* Orient the mean curvature vector like the faces. */
    double sigma = v3_dot(c.S, c.N) > 0.0 ? 1.0 : -1.0;
    v3_store(out + 3 * i, v3_scale(c.S, sigma / s));
}

/* The w lanes' normals (components tx, ty, tz) into out for vertices i .. i + w - 1,
 * then the lanes with bit l of redo set redone by mc_vertex. */
static inline void mc_store(const mesh *m, size_t i, int w, const double *tx, const double *ty, const double *tz,
                            unsigned redo, double *out)
{
    double *o = out + 3 * i;
    for (int l = 0; l < w; l++) {
        o[3 * l] = tx[l];
        o[3 * l + 1] = ty[l];
        o[3 * l + 2] = tz[l];
    }
    for (int l = 0; redo && l < w; l++)
        if (redo >> l & 1u)
            mc_vertex(m, i + (size_t) l, out);
}

/* The lanes' end of mc_vertex: s = |S| and the upper bound tol sqrt(deg L2) in
 * the lanes; a lane with s above it is not flat (s > tol sqrt(deg L2) >= tol
 * sqrt(L2), the rounded bounds being monotone in deg), so it gets S sigma / s,
 * mc_vertex's operations; every other lane (degenerate, flat or near the
 * threshold: rare) is redone by mc_vertex, which decides exactly as before.    */
#ifdef COTAN_AVX512
__attribute__((target("avx512f,avx512dq,avx512vl"))) static void mc_oct(const mesh *m, size_t i, double *out)
{
    cotan_sums8 c;
    cotan_sums_oct(m, i, &c);
    f8 s = _mm512_sqrt_pd(v3x8_dot(c.S, c.S));
    f8 degL2 = _mm512_mul_pd(_mm512_cvtepi32_pd(c.deg), c.L2); /* (double) deg exactly */
    f8 bound = _mm512_mul_pd(_mm512_set1_pd(MC_TOL), _mm512_sqrt_pd(degL2));
    unsigned redo = c.bad | _mm512_cmp_pd_mask(s, bound, _CMP_LE_OQ);
    __mmask8 pos = _mm512_cmp_pd_mask(v3x8_dot(c.S, c.N), _mm512_setzero_pd(), _CMP_GT_OQ);
    f8 q = _mm512_div_pd(_mm512_mask_blend_pd(pos, _mm512_set1_pd(-1.0), _mm512_set1_pd(1.0)), s);
    double tx[8], ty[8], tz[8];
    _mm512_storeu_pd(tx, _mm512_mul_pd(c.S.x, q));
    _mm512_storeu_pd(ty, _mm512_mul_pd(c.S.y, q));
    _mm512_storeu_pd(tz, _mm512_mul_pd(c.S.z, q));
    mc_store(m, i, 8, tx, ty, tz, redo, out);
}
#endif

#ifdef FAN_AVX
__attribute__((target("avx"))) static void mc_quad(const mesh *m, size_t i, double *out)
{
    cotan_sums4 c;
    cotan_sums_quad(m, i, &c);
    f4 s = f4_sqrt(v3x4_dot(c.S, c.S));
    f4 deg = _mm256_setr_pd((double) mesh_ring_len(m, i), (double) mesh_ring_len(m, i + 1),
                            (double) mesh_ring_len(m, i + 2), (double) mesh_ring_len(m, i + 3));
    f4 bound = f4_mul(f4_dup(MC_TOL), f4_sqrt(f4_mul(deg, c.L2)));
    int redo = c.bad | _mm256_movemask_pd(_mm256_cmp_pd(s, bound, _CMP_LE_OQ));
    f4 pos = _mm256_cmp_pd(v3x4_dot(c.S, c.N), f4_dup(0.0), _CMP_GT_OQ);
    f4 q = f4_div(_mm256_blendv_pd(f4_dup(-1.0), f4_dup(1.0), pos), s);
    double tx[4], ty[4], tz[4];
    _mm256_storeu_pd(tx, f4_mul(c.S.x, q));
    _mm256_storeu_pd(ty, f4_mul(c.S.y, q));
    _mm256_storeu_pd(tz, f4_mul(c.S.z, q));
    mc_store(m, i, 4, tx, ty, tz, (unsigned) redo, out);
}
#endif

/* Groups of w consecutive vertices, all interior, in the lanes; the others and
 * the vertices after the last group one by one.                                 */
static int normal_meancurv_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    size_t nv = m->nv, done = 0;
    /* The widest lanes this processor has, capped by HX_FAN_LANES (fan_quad.h's
     * fan_lanes, as for the face-averaged normals; 2 means none here: there is
     * no two-lane path).                                                      */
    int lanes, w = 1;
    if (fan_lanes(&lanes) != HX_OK)
        return HX_EINVAL;
#ifdef COTAN_AVX512
    if (lanes >= 8 && cotan_have_avx512())
        w = 8;
#endif
#ifdef FAN_AVX
    if (w == 1 && lanes >= 4 && fan_have_avx())
        w = 4;
#endif
    if (w > 1) {
        long ng = (long) (nv / (size_t) w);
#pragma omp parallel for schedule(static)
        for (long g = 0; g < ng; g++) {
            size_t i = (size_t) w * (size_t) g;
            if (!cotan_group_closed(m, i, w)) {
                for (int l = 0; l < w; l++)
                    mc_vertex(m, i + (size_t) l, out->n);
                continue;
            }
#ifdef COTAN_AVX512
            if (w == 8) {
                mc_oct(m, i, out->n);
                continue;
            }
#endif
#ifdef FAN_AVX
            mc_quad(m, i, out->n);
#endif
        }
        done = (size_t) w * (size_t) ng;
    }
#pragma omp parallel for schedule(static)
    for (long i = (long) done; i < (long) nv; i++)
        mc_vertex(m, (size_t) i, out->n);
    return HX_OK;
}

const estimator est_normal_meancurv = {
    .name = "normal_meancurv",
    .kind = EST_NORMAL,
    .compute = normal_meancurv_compute,
    .needs_normal = 0,
    .description = "cotangent mean curvature vector direction, area normal if flat (Langer et al. 2007, Sec. 2.2)",
};
