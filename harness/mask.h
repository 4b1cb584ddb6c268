/* mask.h: vertex masks: which vertices a metric compares.
 *
 * A mask is one unsigned char per vertex, 1 = measured.  Three kinds (study key
 * "measure", docs/metrics.md "Vertex masks and support"):
 *   interior  vflag == 0: the vertex's one-ring is a closed fan;
 *   complete  the support of the estimator's spec at the vertex is closed: every
 *             vertex the estimate may read lies where the mesh has no boundary;
 *   common    the AND of the complete masks of every spec of a study and of the
 *             finiteness of every estimate of every spec.
 * Supports are those of estimators/estimator.h (est_support_of): k rings, or a
 * Euclidean ball of radius r l(v), l(v) = the mean length of v's one-ring edges.
 * Definitions (d(v) = hop distance from v to the nearest non-interior vertex,
 * infinite on a mesh without boundary):
 *   k rings:  complete iff d(v) >= k (every vertex within k - 1 edges of v is
 *             interior, so the k-ring is a closed disk; the one-ring: interior);
 *   radius r: complete iff v is interior and no non-interior vertex w has
 *             |x_w - x_v| <= r l(v).
 * A spec "e@src" reads src's normal at every vertex of e's support, so it is
 * complete at v iff e's support is complete at v and src's mask is 1 at every
 * vertex of e's support at v (for rings: k rings over a k'-ring source give
 * d(v) >= k + k').  Cost O(n) for rings (breadth-first search from the boundary),
 * near O(n) for balls (a spatial hash of the excluded vertices).                   */
#ifndef MASK_H
#define MASK_H

#include "../estimators/estimator.h"
#include "mesh.h"

#include <stddef.h>

/* mask[v] = 1 when the support of spec s at v is complete (above), else 0.  m needs
 * rings (mesh_need_rings).  HX_OK, or HX_ENOMEM after reporting.                 */
int mask_complete(const mesh *m, const est_spec *s, unsigned char *mask);
/* The same for an estimator e with parameters par (NULL: its defaults) and no
 * normal source (or the exact normal).                                            */
int mask_complete_est(const mesh *m, const estimator *e, const double *par, unsigned char *mask);
/* The mask of a support sup at every vertex, composed with a required mask req
 * (NULL: none): mask[v] = 1 iff sup at v is complete and req[w] = 1 at every w of
 * sup at v.  mask may not alias req.                                              */
int mask_support(const mesh *m, const est_support *sup, const unsigned char *req,
                 unsigned char *mask);
/* interior mask: mask[v] = (vflag[v] == 0); needs rings. */
void mask_interior(const mesh *m, unsigned char *mask);
/* mask &= other, vertex by vertex. */
void mask_and(unsigned char *mask, const unsigned char *other, size_t nv);
/* mask[v] &= isfinite(v[v * stride]) (stride 1 for scalars, 3 for a component of a
 * vector field; a NULL array leaves mask alone).                                  */
void mask_and_finite(unsigned char *mask, const double *v, size_t stride, size_t nv);
/* Number of ones. */
size_t mask_count(const unsigned char *mask, size_t nv);
/* hops[v] = the hop distance (edges) from v to the nearest vertex w with
 * mask[w] == 0 (0 on those), capped at cap >= 1; cap on a component without such
 * vertices.  Needs rings; a vertex with mask 1 must have its complete neighbour
 * list as its ring (interior or manifold boundary vertex; every mask of this
 * module is 0 off the interior).  HX_OK or HX_ENOMEM after reporting.            */
int mask_hops(const mesh *m, const unsigned char *mask, int cap, int *hops);

#endif
