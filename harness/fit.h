/* fit.h: local polynomial height fits (shared kernel of the fitting estimators
 * quadric, jet, jet2, jet3; iccm uses fit_frame_make).
 *
 * Neighbourhoods (harness/nbhd.h).  fit_rings(w, i, k) gathers the k-ring of vertex
 * i (every vertex within k edges), without i and without duplicates, into
 * w->idx[0..count-1] and returns count (-1 when the scratch could not grow; the
 * vertex fails).  Order: layer by layer, the one-ring in ring order, then the new
 * vertices of each ring of the previous layer in the order met, so the result is
 * deterministic; fit_ring1 / fit_ring2 are k = 1 and 2.  A non-manifold or isolated
 * vertex has an empty ring (count 0); boundary vertices gather their open fans.
 *
 * Work space.  fit_work_alloc(m) allocates a neighbourhood scratch (nbhd_init: the
 * stamp array and a growing list) and the per-point arrays of the least-squares
 * solve, which fit_sync grows with the list (w->cap; room for cap + 1 points, the
 * centre included): no fixed two-ring capacity, and after the first few vertices
 * no gather allocates.  One work space per thread per compute call: allocate it
 * inside the "omp parallel" region, never share it.  NULL after reporting
 * HX_ENOMEM.  fit_work_free(NULL) is a no-op.
 *
 * Local frame.  fit_frame_make(o, n): origin o, z axis the unit vector n, and an
 * orthonormal tangent pair t1, t2 with t1 x t2 = n, so a right-handed frame whose +z
 * is the side n points to (the mesh's normal side when n is fit_area_normal).
 * Local coordinates of a point q: X = <q - o, t1>, Y = <q - o, t2>, Z = <q - o, n>.
 *
 * Height fit.  fit_poly fits, by linear least squares over the mesh vertices
 * w->idx[0..np-1] (a gathered neighbourhood; a caller that wants the centre vertex
 * as a data point appends it, w->idx[np++] = i: cap leaves room for it),
 *   Z = sum_{1 <= i+j <= deg} c_ij X^i Y^j   (+ c_00 when with_const)
 * for deg = 1, 2, 3 or 4.  Conditioning: X and Y are divided by the neighbourhood radius
 * r = max sqrt(X^2 + Y^2) before the solve, so every monomial is at most 1 in size,
 * and the coefficients are rescaled by r^-(i+j) afterwards.  The solve: the normal
 * equations G c = R of the scaled Vandermonde system are formed from the moments
 * sum X^i Y^j (i + j <= 2 deg: 28 sums for the cubic instead of the 55 products of
 * G per point, 45 for the quartic) and solved by lsq_chol (harness/lsq.h: scaled Cholesky); when its
 * conditioning bound refuses them (condition above 1e3, fewer than 1 vertex in
 * 10^4 on the bench mesh) the design matrix is built on the work space and solved by
 * the pivoted QR (lsq_solve_qrpt).  The system counts as rank deficient when
 * |R_nn| <= FIT_RANK_TOL |R_11| of that QR (the inherent level of a singular
 * design, not a tuning constant; systems lsq_chol accepts are far from it); nearly
 * singular systems are not caught and show up as large errors.
 * c[FIT_NTERMS] gets the coefficients in graded order, index fit_term(i, j):
 *   1, X, Y, X^2, XY, Y^2, X^3, X^2 Y, X Y^2, Y^3, X^4, X^3 Y, ..., Y^4;
 * unused entries (c_00 without a constant, degrees above deg) are 0.
 * Returns FIT_OK, FIT_FEW (fewer rows than unknowns), or FIT_SINGULAR (rank
 * deficient, zero radius, or non-finite data).  Nothing is allocated.
 *
 * Curvature of the fit.  fit_graph_shape evaluates the graph of the fitted height
 * at (X, Y) = (0, 0): the point (0, 0, c_00), the derivatives fx = c_10, fy = c_01,
 * fxx = 2 c_20, fxy = c_11, fyy = 2 c_02, through shape_graph (harness/shape.h), so
 * the linear terms (a normal tilted from the frame's z) are taken exactly into
 * account; the sign is docs/conventions.md's for the upward normal of the frame (+n side).
 * Fills the whole surf_point in world coordinates: x, n, H, K, k1 >= k2, d1, d2
 * (unit, tangent to the fitted graph).  H, K, k1, k2 are shape_graph's bit for bit;
 * d1 comes from the closed-form eigenvector instead of atan2, cos and sin (the same
 * direction and sign to round-off; estimators/test_lsq.c).
 *
 * The fitting estimators' vertex loop.  fit_estimate(m, out, deg, with_const, hood,
 * rings) fits, at every vertex P, the height polynomial of degree deg (fit_poly,
 * with or without c_00) in the frame fit_frame_make(P, fit_area_normal(m, P)) over
 * the neighbourhood hood:
 *   FIT_HOOD_RINGS_CENTRE   the k-ring (k = rings) plus P itself (jet, jet2, jet3);
 *   FIT_HOOD_RINGS          the k-ring without P (quadric(rings=k), k >= 2: without
 *                           a constant term P would be a zero row);
 *   FIT_HOOD_RING1_ELSE_RING2  the one-ring if it has at least FIT_RING1_MIN vertices
 *                           and its fit succeeds, else the two-ring (quadric);
 * and writes H, K, k1, k2, d1 of fit_graph_shape into out (EST_TENSOR fields), and
 * the unit normal of the fitted graph at (0, 0) into out->n when the runner
 * allocated it (the estimator serves as a normal source: gives_normal), NaN where
 * the area normal or the fit fails.  A degree-d jet's first-order coefficients have
 * error O(h^d) (Cazals and Pouget, Sec. 3), so its normal converges at order d.  One fit_work per thread (the vertex loop
 * of harness/vloop.h).  HX_OK, or HX_ENOMEM after reporting.                        */
#ifndef FIT_H
#define FIT_H

#include "mesh.h"
#include "vec3.h"
#include "estbase.h"

#include <stddef.h>

#include "nbhd.h"

/* Degree at most 4: FIT_NTERMS = 15 monomials (15 unknowns <= LSQ_MAXN), FIT_NMOM
 * = 45 moments X^i Y^j with i + j <= 8.                                            */
enum { FIT_MAXDEG = 4, FIT_NTERMS = 15, FIT_NMOM = 45 };
enum { FIT_OK = 0, FIT_FEW = 1, FIT_SINGULAR = 2 };
enum { FIT_HOOD_RINGS_CENTRE = 0, FIT_HOOD_RING1_ELSE_RING2 = 1, FIT_HOOD_RINGS = 2 };

/* Fewest one-ring vertices FIT_HOOD_RING1_ELSE_RING2 fits before taking the two-ring
 * (one more than the 5 unknowns of the quadric without constant).                */
#define FIT_RING1_MIN 6

/* Relative rank tolerance of the fits: |R_nn| / |R_11| of the pivoted QR (lsq.h). */
#define FIT_RANK_TOL 1e-12

typedef struct {
    const mesh *m;      /* the mesh fit_poly reads positions from */
    nbhd nb;            /* the neighbourhood scratch (harness/nbhd.h) */
    int *idx;           /* = nb.idx after every gather: room for cap + 1 */
    int cap;            /* = nb.cap */
    int acap;           /* rows of the arrays below (>= cap + 1) */
    double *A, *b;      /* acap by FIT_NTERMS design matrix, acap right-hand side */
    double *resid;      /* acap, least-squares scratch */
    double *xyz;        /* 3 acap, local coordinates of the gathered points */
    double sol[FIT_NTERMS];
} fit_work;

typedef struct {
    vec3 o, t1, t2, n;
} fit_frame;

fit_work *fit_work_alloc(const mesh *m);
void fit_work_free(fit_work *w);
/* The same in a caller's block (the vertex loop's per-thread scratch, vloop.h):
 * HX_OK, or HX_ENOMEM after reporting with w left clearable; fit_work_clear frees
 * what init allocated and zeroes w.                                              */
int fit_work_init(fit_work *w, const mesh *m);
void fit_work_clear(fit_work *w);

int fit_rings(fit_work *w, size_t i, int k);
int fit_ring1(fit_work *w, size_t i);
int fit_ring2(fit_work *w, size_t i);
/* After a gather into w->nb by other means: mirror idx and cap, grow the arrays
 * (0, or -1 out of memory, reported).                                           */
int fit_sync(fit_work *w);

/* Unit area-weighted normal of the fan of vertex i: the sum of the cross products
 * (Q_j - P) x (Q_{j+1} - P) over the fan's faces (open fans: their m - 1 faces),
 * normalised; it points to the mesh's normal side.  NaNs for a vertex without faces
 * or a fan whose sum is the zero vector.                                            */
vec3 fit_area_normal(const mesh *m, size_t i);

void fit_frame_make(vec3 o, vec3 n, fit_frame *fr);

int fit_poly(fit_work *w, const fit_frame *fr, int np, int deg, int with_const,
             double c[FIT_NTERMS]);

void fit_graph_shape(const fit_frame *fr, const double c[FIT_NTERMS], surf_point *p);

/* All curvature fields of p set to NaN (a failed vertex). */
void fit_point_nan(surf_point *p);

int fit_estimate(const mesh *m, est_out *out, int deg, int with_const, int hood, int rings);

/* Index of the coefficient of X^i Y^j in c (graded order). */
static inline int fit_term(int i, int j)
{
    int d = i + j;
    return d * (d + 1) / 2 + j;
}

#endif
