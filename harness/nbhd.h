/* nbhd.h: vertex neighbourhoods for the fitting and kernel estimators: k-rings,
 * Euclidean balls and geodesic balls, gathered into caller-owned scratch.
 *
 * A neighbourhood of vertex P is a list of vertex indices in b->idx[0 .. count-1],
 * without P (the caller appends it when it wants it: b->idx has room for one more),
 * without duplicates, in a deterministic order:
 *
 *   nbhd_rings(b, P, k)     the k-ring: every vertex within k edges of P, layer by
 *                           layer (layer 1 = P's ring in ring order; layer l + 1 =
 *                           the unseen ring members of each layer-l vertex, in the
 *                           order met).  k = 2 is the classical two-ring, in the
 *                           order the fits always used.
 *   nbhd_ball(b, P, r)      the Euclidean ball: vertices Q with |Q - P| <= r e(P)
 *                           reachable from P through vertices of the ball (breadth
 *                           first over the ring graph, so a far sheet of the surface
 *                           that comes back into the ball is not taken), order of
 *                           discovery.  e(P) = nbhd_mean_edge(m, P).
 *   nbhd_geodesic(b, P, r)  the geodesic ball: vertices whose shortest edge path
 *                           from P (Dijkstra over the edge graph, lengths |Q_a - Q_b|)
 *                           is <= r e(P), in the order they are settled (increasing
 *                           distance; ties by index).  The edge-path distance is an
 *                           upper bound of the geodesic distance (within a factor
 *                           of about 2/sqrt(3) on good triangulations).
 *
 * Each returns the count (>= 0), or -1 when the scratch could not grow (reported by
 * hx_alloc; the caller treats the vertex as failed).  A non-manifold or isolated
 * vertex has an empty ring, so its neighbourhoods are empty; a boundary vertex
 * gathers what its open fans reach.
 *
 * Scratch: nbhd_init(b, m) allocates the stamp array (nv entries, with a running
 * mark, so no gather clears an O(nv) array) and a list whose capacity starts at a
 * two-ring bound and doubles when a gather needs more (no fixed capacity; after the
 * first few vertices no gather allocates).  b->grew counts the growths, so callers
 * with arrays parallel to idx (fit.c) resize them when b->cap changed.  One nbhd per
 * thread; nbhd_free releases it (a zeroed nbhd is fine).  HX_OK or HX_ENOMEM.
 *
 * nbhd_mean_edge(m, P) = the mean length of the edges from P to its ring (NaN for an
 * empty ring): the unit of the radii above and of EST_SUPPORT_RADIUS.             */
#ifndef NBHD_H
#define NBHD_H

#include "mesh.h"

#include <stddef.h>

typedef struct {
    const mesh *m;
    unsigned *stamp;  /* nv; stamp[j] == mark: j gathered by the current call */
    unsigned mark;
    int *idx;         /* gathered vertices, room for cap (+ 1 for the centre) */
    int cap;
    unsigned grew;    /* number of growths of idx (and of the heap) so far */
    double *vdist;    /* geodesic: nv tentative distances (allocated on first use) */
    int *heap;        /* geodesic: binary heap of vertex indices, hcap */
    double *hd;       /* geodesic: its keys */
    int hcap;
} nbhd;

int nbhd_init(nbhd *b, const mesh *m);
void nbhd_free(nbhd *b);

int nbhd_rings(nbhd *b, size_t i, int k);
int nbhd_ball(nbhd *b, size_t i, double r);
int nbhd_geodesic(nbhd *b, size_t i, double r);

double nbhd_mean_edge(const mesh *m, size_t i);

#endif
