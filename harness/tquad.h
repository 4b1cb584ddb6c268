/* tquad.h: the Taubin curvature tensor by exact quadrature with the raw tangent
 * weights (shared kernel of estimators/taubin_quad.c and taubin_quad_beta.c, whose
 * headers give the formula and the citation).
 *
 * tquad_compute(m, n, out, use_beta): for every interior vertex, with k_j, the fan
 * angles ang_j (use_beta == 0: the edge angles alpha_j; != 0: the projected angles
 * beta_j; fan_load, fan.h) and the unit tangent directions t_j,
 *   w = fan_tan_weights(ang, 1), w~ = fan_tan_weights(ang, 2),  H = sum_j w_j k_j,
 *   M = sum_j w~_j (k_j - H) t_j t_j^T + (H - (1/2) sum_j w~_j k_j) I
 * in the frame of t2_frame (tensor2.h); m1 >= m2 its eigenvalues (t2_eigen),
 *   k1 = 3 m1 - m2, k2 = 3 m2 - m1, d1 = the eigenvector of m1, H = (k1 + k2)/2,
 *   K = k1 k2   (written by t2_store).
 * NaN for vertices that are not interior and where M is not finite (raw weights).
 * Per-thread scratch, none per vertex.  HX_OK, or HX_ENOMEM after reporting.      */
#ifndef TQUAD_H
#define TQUAD_H

#include "estbase.h"
#include "mesh.h"

int tquad_compute(const mesh *m, const double *n, est_out *out, int use_beta);

#endif
