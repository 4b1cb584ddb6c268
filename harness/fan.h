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
 * Used by the tangent-weight estimators (tangent_beta, tangent_gauss, ...) and the
 * face-averaged normals (normal_uniform, normal_area, normal_angle, normal_max).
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

int fan_nfaces(const mesh *m, size_t i);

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

#endif
