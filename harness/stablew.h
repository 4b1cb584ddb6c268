/* stablew.h: bounded exact quadrature weights for one-ring normal curvatures, and the
 * least-squares fit of Euler's formula (shared kernel of estimators/stable_mean.c,
 * stable_gauss.c, stable_tensor.c, euler_fit.c).  Beyond the paper: its conclusion
 * names a stable evaluation of the tangent weights as open work (docs/methods.md, section
 * "Quadratures: what makes them exact, and where they break").
 *
 * Setting.  Interior vertex P, closed fan Q_0..Q_{m-1}, unit normal n at P, edges
 * a_j = Q_j - P (fan_load, fan.h).  t_j = unit projection of a_j onto the tangent
 * plane, phi_j its angle in the frame (e1, e2): e1 = unit projection of the coordinate
 * axis least aligned with n, e2 = n x e1 (only differences of phi matter).
 * k_j = -2 <a_j, n> / |a_j|^2.  For exact samples of Euler's formula
 *     k_j = kappa(phi_j) = H + D cos 2(phi_j - theta0),   D = (k1 - k2) / 2.
 *
 * Exactness conditions.  With sum_j w_j = 1,
 *     sum_j w_j kappa(phi_j) = H          iff  sum_j w_j e^{2i phi_j} = 0      (F2)
 * and the Gaussian / tensor quadratures of Langer et al. (Theorem 3.3 and docs/conventions.md)
 *     K = 3H^2 - 2 sum w~_j k_j^2 + 4H (sum w~_j k_j - H),
 *     M = sum w~_j (k_j - H) t_j t_j^T + (H - (1/2) sum w~_j k_j) I
 * are exact (H from F2 weights) iff sum w~_j = 1 and sum w~_j e^{4i phi_j} = 0  (F4).
 * (Expanding kappa^2 and kappa t t^T in frequencies 0, 2, 4 of phi: the 4H term and
 * the H terms of M cancel the frequency-2 part exactly, so w~ need not kill e^{2i phi};
 * the paper's w~ ~ tan 2beta_{j-1} + tan 2beta_j, the mean value coordinates of 0 with
 * respect to the points e^{4i phi_j}, do not kill it either.)
 *
 * stablew_weights: the weights closest (Euclidean norm) to the prior w0 subject to the
 * p linear equations C w = b, the rows of C being 1, then cos 2phi_j, sin 2phi_j (F2),
 * then cos 4phi_j, sin 4phi_j (F4), b = (1, 0, ..., 0):
 *     w = w0 - C^T (C C^T)^{-1} (C w0 - b),
 * evaluated from the thin SVD C^T = U S V^T (gsl_linalg_SV_decomp) as
 *     w = w0 - U S^{-1} V^T (C w0 - b).
 * Prior: the trapezoid rule on the circle, w0_j = (beta_{j-1} + beta_j) / (2 sum_l beta_l),
 * beta_j = (phi_{j+1} - phi_j) mod 2pi in [0, 2pi) (indices mod m); all beta zero:
 * uniform 1/m.  (With the uniform prior the result would be exactly the Euler fit's
 * H weights below: both are then the minimum-norm solution of C w = b.)
 * Rank: C has full rank p iff the points e^{2i phi_j} (F2: p = 3) or e^{4i phi_j}
 * (F4 alone: p = 3) take >= 3 distinct values, i.e. >= 3 directions distinct modulo
 * pi, resp. modulo pi/2; for F2|F4 (p = 5) >= 5 directions distinct modulo pi (a
 * non-zero trigonometric polynomial of degree 2 has at most 4 zeros).  Numerically
 * rank deficient when S_min <= STABLEW_RCOND S_max (or m < p): w is filled with NaN
 * and the return value is -1; else 0.
 *
 * stablew_euler: least-squares fit k_j ~ H + A cos 2phi_j + B sin 2phi_j (unweighted,
 * same SVD with F2), x = (H, A, B) = V S^{-1} U^T k; then D = sqrt(A^2 + B^2),
 * k1 = H + D, k2 = H - D, theta0 = atan2(B, A) / 2, d1 = cos theta0 e1 + sin theta0 e2.
 * Exact for exact samples when >= 3 directions differ modulo pi; else NaN, -1.
 *
 * stablew_gauss_weights: the w~ of the Gaussian and tensor quadratures, ws->wt =
 * stablew_weights(F4).  They are used only when that system is well away from rank
 * deficiency, S_min >= STABLEW_WT_RCOND S_max (0.2; the largest possible ratio, for
 * evenly spread directions, is 1/sqrt 2); else the caller falls back to the Euler
 * fit, which is exact for exact samples under the weaker condition of 3 directions
 * distinct modulo pi.  Accepted weights are bounded: |w~ - w0|_2 <= |C w0 - b| / S_min
 * <= 1 / (STABLEW_WT_RCOND sqrt m), as |C w0 - b| = |sum w0 e^{4i phi}| <= 1 for the
 * positive prior and S_max >= sqrt m (the column of ones).  Why a margin, not the rank:
 * F4 degenerates where directions repeat modulo pi/2, as on a regular grid whose u and
 * v edges are (nearly) orthogonal; near there the w~ grow, and, worse, stop weighting
 * opposite edges alike, so the O(h) errors of the k_j that are odd under
 * phi -> phi + pi no longer cancel.  Measured (exact normals): torus R = 2, r = 1,
 * 63 x 63, every vertex has S_min / S_max <= 0.15, and accepting the w~ there gave
 * K rms 0.03-0.07 against 0.0016 for the fit (so both estimators fall back everywhere
 * on that mesh); on the perturbed exp graph (rho = 0.3, h = 0.05) 0.8% of the
 * vertices fall back, on the unperturbed one (h = 0.01) 94%.  The threshold is a
 * choice, not a theorem: both branches are exact for exact samples.  Also requiring
 * e^{2i phi} moments to vanish (F2|F4, 5 equations, >= 5 directions distinct modulo
 * pi) is possible but gave 10-80 times larger K errors on the perturbed exp graph
 * (rms and max, without the margin).
 *
 * Workspace: stablew_ws_alloc(cap) holds every per-vertex array for valence <= cap
 * (cap = m->max_valence); allocate one per thread, never per vertex.
 * stablew_compute is the common vertex loop: per-thread workspace inside one OpenMP
 * parallel region, fan loaded by stablew_load, then fn(ws, deg, i, out); a vertex
 * that is not interior, or whose fan has a zero-length edge or an edge along n, gets
 * NaN in every output field (H, K, k1, k2, d1 that are non-NULL).                  */
#ifndef STABLEW_H
#define STABLEW_H

#include "estbase.h"
#include "mesh.h"
#include "vec3.h"

#include <gsl/gsl_eigen.h>
#include <stddef.h>

enum { STABLEW_F2 = 1, STABLEW_F4 = 2 };

/* Relative singular-value threshold below which a constraint system is rank deficient. */
#define STABLEW_RCOND 1e-8
#define STABLEW_PMAX 5

typedef struct {
    int cap;                    /* largest valence the arrays hold */
    vec3 e1, e2;                /* tangent frame of the loaded vertex */
    double *k, *ang, *t, *phi;  /* fan data (cap, cap, 3 cap, cap) */
    double *w, *wt;             /* weights for the caller (cap each) */
    double *U;                  /* cap by STABLEW_PMAX, SVD scratch */
    double V[STABLEW_PMAX * STABLEW_PMAX], S[STABLEW_PMAX], work[STABLEW_PMAX];
    gsl_eigen_symmv_workspace *eig;  /* 2 by 2 symmetric eigenproblems */
} stablew_ws;

/* NULL after reporting HX_ENOMEM.  stablew_ws_free(NULL) is a no-op. */
stablew_ws *stablew_ws_alloc(int cap);
void stablew_ws_free(stablew_ws *ws);
/* The same in a caller's block (the vertex loop's scratch, vloop.h): HX_OK, or
 * HX_ENOMEM after reporting with ws left clearable; stablew_ws_clear frees what
 * init allocated and zeroes ws.                                                 */
int stablew_ws_init(stablew_ws *ws, int cap);
void stablew_ws_clear(stablew_ws *ws);

/* Load vertex i with normal n[3] into ws (k, ang = signed beta, t, phi, e1, e2).
 * Returns the valence m >= 3, or -1 (not interior, m > cap, non-finite data).      */
int stablew_load(stablew_ws *ws, const mesh *m, size_t i, const double n[3]);

/* Trapezoid prior w0 (m entries) from the angles phi. */
void stablew_prior(int m, const double *phi, double *w0);

/* Weights closest to the prior with sum w = 1 and the moments of freqs zero (see
 * above).  w has m entries (may be ws->w or ws->wt).  0, or -1 with w = NaN.       */
int stablew_weights(stablew_ws *ws, int m, const double *phi, unsigned freqs, double *w);

/* Euler fit: x[0..2] = (H, A, B).  0, or -1 with x = NaN. */
int stablew_euler(stablew_ws *ws, int m, const double *phi, const double *k, double x[3]);

/* Relative singular-value margin below which stablew_gauss_weights declines the w~. */
#define STABLEW_WT_RCOND 0.2

/* w~ into ws->wt for the loaded fan of valence m: 0 when usable, -1 when the caller
 * should fall back to the Euler fit (see above).                                  */
int stablew_gauss_weights(stablew_ws *ws, int m);

/* Tangent vector cos(theta) e1 + sin(theta) e2 of the loaded frame. */
vec3 stablew_dir(const stablew_ws *ws, double theta);

typedef void stablew_vertex_fn(stablew_ws *ws, int deg, size_t i, est_out *out);
/* The vertex loop (see above).  HX_OK or HX_ENOMEM (reported). */
int stablew_compute(const mesh *m, const double *n, est_out *out, stablew_vertex_fn *fn);

#endif
