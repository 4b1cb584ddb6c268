/* cotan.h: cotangent-weight kernel shared by the cotangent mean-curvature
 * estimators and the mean-curvature-vector normal.
 *
 * For an interior vertex P with closed fan Q_0..Q_{m-1} and edges a_j = Q_j - P:
 *   w_j = cot(gamma_j) + cot(delta_j), the angles opposite edge a_j in its two faces,
 *   S   = sum_j w_j a_j                 (= -4 A H n for the mean curvature vector),
 *   A_voronoi = (1/8) sum_j w_j |a_j|^2 (Voronoi area, Meyer et al. 2003 eq. 7),
 *   A_mixed   = Meyer et al. 2003, Fig. 4: Voronoi part of each non-obtuse face,
 *               area/2 of a face obtuse at P, area/4 of a face obtuse elsewhere,
 *   N   = sum of the fan's face cross products (twice the area-weighted normal),
 *   L2  = sum_j |a_j|^2.
 * Returns 0 on success, -1 for a boundary or non-manifold vertex or a degenerate
 * face (zero area: the cotangent is undefined).
 *
 * The estimators' vertex loops, with A = the walk's own A_mixed (area ==
 * COTAN_MIXED) or A = A_voronoi (COTAN_VORONOI); NaN where cotan_vertex fails or
 * A <= 0:
 *   cotan_mean_compute:   out->H = |S| / (4 A), negated when <S, N> > 0 (S points
 *                         against the normal where the surface bends away from it);
 *   cotan_defect_compute: out->K = (2 pi - sum_j alpha_j) / A, alpha_j =
 *                         angle(a_j, a_{j+1}) the angles at P of the closed fan.
 * Both return HX_OK.  (They read no mesh cache: the mixed area comes with the walk,
 * so they need nothing beyond the mesh.  Until issue 16 they divided by
 * mesh_need_mixed_area, the same Fig. 4 rule summed from per-face corner areas:
 * equal to A_mixed up to round-off, within 1e-15 relative (test group core), but
 * costing a second pass over the faces and 14 to 56 bytes per vertex.)            */
#ifndef COTAN_H
#define COTAN_H

#include "estbase.h"
#include "mesh.h"
#include "vec3.h"

typedef struct {
    vec3 S;          /* sum_j w_j a_j */
    vec3 N;          /* sum of face cross products (a_j x a_{j+1}) */
    double A_voronoi;
    double A_mixed;
    double L2;       /* sum_j |a_j|^2 */
} cotan_sums;

int cotan_vertex(const mesh *m, size_t i, cotan_sums *out);
/* cotan_vertex without the areas: S, N and L2 by the same operations (the same
 * bits), A_voronoi = A_mixed = 0 (for the mean-curvature-vector normal, which needs
 * no area; harness/cotan_quad.h has its lane form).                              */
int cotan_vertex_normal(const mesh *m, size_t i, cotan_sums *out);
/* cotan_vertex plus *angles = sum_j alpha_j, the angles at P of the closed fan,
 * alpha_j = angle(a_j, a_{j+1}) in [0, pi] (from the same walk, one atan2 in all). */
int cotan_vertex_angles(const mesh *m, size_t i, cotan_sums *out, double *angles);

enum { COTAN_MIXED = 0, COTAN_VORONOI = 1 };

int cotan_mean_compute(const mesh *m, est_out *out, int area);
int cotan_defect_compute(const mesh *m, est_out *out, int area);

#endif
