/* mesh.h: triangle mesh core: flat arrays, one-rings in compressed form.
 *
 * Storage (row-major flat arrays):
 *   x    nv by 3   vertex positions
 *   uv   nv by 2   parameter point each vertex was sampled at (NULL for meshes read
 *                  from files); the truth of a vertex is the surface at uv
 *   f    nf by 3   triangles, counter-clockwise seen from the normal side
 *
 * One-rings (mesh_need_rings): the neighbours of vertex i are
 *   ring[ring_off[i] .. ring_off[i+1]-1]  =  Q_0, Q_1, ..., Q_{m-1}
 * ordered counter-clockwise seen from the normal side, so that (i, Q_j, Q_{j+1})
 * is a face of the mesh.  For an interior vertex the fan is closed: m = valence and
 * (i, Q_{m-1}, Q_0) is a face too.  For a boundary vertex the fan is open: Q_0 and
 * Q_{m-1} are its boundary neighbours and there are m - 1 faces (mesh_fan_faces).
 * The face (i, Q_j, Q_{j+1}) of each slot is not stored with the rings (24 bytes
 * per vertex): mesh_need_ring_faces and mesh_need_ring_corners below give it when
 * asked.  vflag[i] is 0 for an interior vertex, else a combination of MESH_BOUNDARY,
 * MESH_NONMANIFOLD (fan is not a single closed or open chain; its ring is empty)
 * and MESH_ISOLATED (no faces).  Error metrics use only vflag == 0 vertices.
 * Built in O(nv + nf), in place: the rings are written over the vertex-to-face
 * incidence they are made from (4 bytes per ring slot, 3 nf + nv slots before the
 * unused ones are given back).                                                   */
#ifndef MESH_H
#define MESH_H

#include <stddef.h>

enum { MESH_BOUNDARY = 1, MESH_NONMANIFOLD = 2, MESH_ISOLATED = 4 };

typedef struct {
    size_t nv, nf;
    double *x;          /* nv by 3 */
    double *uv;         /* nv by 2, or NULL */
    int *f;             /* nf by 3 */
    /* derived by mesh_need_rings */
    int *ring_off;      /* nv + 1 */
    int *ring;          /* ring_off[nv] neighbour indices */
    unsigned char *vflag; /* nv */
    int max_valence;    /* largest ring length */
    /* derived by the mesh_need_* quantity functions below, NULL until one is asked */
    struct mesh_derived *derived;
} mesh;

/* Allocate a mesh with room for nv vertices and nf faces (uv allocated when
 * with_uv is non-zero).  Returns NULL after reporting HX_ENOMEM.  Free with mesh_free. */
mesh *mesh_alloc(size_t nv, size_t nf, int with_uv);
void mesh_free(mesh *m);             /* NULL is a no-op */

/* Build one-rings and vertex flags (idempotent).  HX_OK, HX_ENOMEM,
 * or HX_EINVAL for a face with an index out of range or a repeated vertex.   */
int mesh_need_rings(mesh *m);
/* Drop derived data (after positions or faces changed). */
void mesh_drop_derived(mesh *m);
/* Drop only the quantities of the mesh_need_* functions below (the rings stay):
 * the study runner gives them back after each estimator.                        */
void mesh_drop_quantities(mesh *m);

/* Shared per-face and per-vertex quantities, computed once per mesh on first request
 * and kept until mesh_drop_derived or mesh_free (trimesh2's need_* pattern): the
 * mesh pointer stays const, the block behind m->derived is filled in place.  Each
 * array is allocated only when asked for.  Safe to call from any thread (the fill
 * runs under one named OpenMP critical section and is serial, so the values do not
 * depend on the thread count), but meant to be called once before a vertex loop.
 * Whoever changes x or f after a call must call mesh_drop_derived.  NULL after
 * reporting HX_ENOMEM, or HX_EINVAL for the per-vertex ones without rings.
 * Formulas, with p0, p1, p2 a face's corners and cr = (p1 - p0) x (p2 - p0):
 *   face_area   nf      |cr| / 2
 *   face_normal nf by 3 cr / |cr| (0 0 0 for a zero-area face)
 *   corner_area nf by 3 the mixed area of each corner in its face (Meyer, Desbrun,
 *               Schroeder, Barr 2003, Fig. 4): for a non-obtuse face the Voronoi
 *               part (1/8)(|e|^2 cot + |e'|^2 cot') of the two edges at the corner,
 *               each times the cot of the angle opposite it; for an obtuse face
 *               area/2 at the obtuse corner and area/4 at the others; 0 0 0 for a
 *               zero-area face
 *   mixed_area  nv      sum of the corner areas of a vertex's fan faces, in ring
 *               order (needs rings; 0 for isolated and non-manifold vertices;
 *               boundary vertices sum the faces they have); each face's corner
 *               areas are recomputed from its corners in stored order (ring
 *               corners), so the values are corner_area's to the bit
 *   bary_area   nv      sum over the vertex's faces of face_area / 3, in face order
 * Bytes per vertex once asked (nf ~ 2 nv on a closed mesh): 16, 48, 48, 8, 8;
 * mixed_area keeps the ring corners it reads (6 more, 14 in all), not the corner
 * areas; bary_area computes the face areas it sums without keeping them (unless
 * asked for themselves: 8).
 * Ring slots (ring_off[nv] entries, needs rings; about 6 per vertex on a grid):
 *   ring_faces   int   the face (i, Q_j, Q_{j+1}) of slot j of vertex i's ring, -1
 *                      for the last slot of an open fan (24 bytes per vertex)
 *   ring_corners byte  the corner c (0, 1, 2) of that face where i is stored,
 *                      f[3 t + c] = i, f[3 t + (c+1) % 3] = Q_j; MESH_NO_CORNER for
 *                      the last slot of an open fan (6 bytes per vertex)
 * Both are found without temporaries, in O(nf x valence).                       */
const double *mesh_need_face_area(const mesh *m);
const double *mesh_need_face_normal(const mesh *m);
const double *mesh_need_corner_area(const mesh *m);
const double *mesh_need_mixed_area(const mesh *m);
const double *mesh_need_bary_area(const mesh *m);
enum { MESH_NO_CORNER = 255 };
const int *mesh_need_ring_faces(const mesh *m);
const unsigned char *mesh_need_ring_corners(const mesh *m);
/* The corner areas of face t alone (corner_area's three values for it, to the
 * bit), for a caller that computes them where it uses them instead of keeping
 * corner_area's 48 bytes per vertex.                                             */
void mesh_corner_areas(const mesh *m, size_t t, double wt[3]);
/* The same from the three corners' positions, in the face's stored order. */
void mesh_corner_areas_xyz(const double *x0, const double *x1, const double *x2, double wt[3]);
/* How many arrays the cache has computed since the mesh was made or last dropped
 * (each quantity counts once: the test of "computed once").                      */
unsigned mesh_derived_fills(const mesh *m);

/* Number of interior vertices (vflag == 0); needs rings. */
size_t mesh_interior_count(const mesh *m);
/* Mean edge length over all face edges (each interior edge counted twice). */
double mesh_mean_edge(const mesh *m);

/* Shape of a mesh, for the study rows: the smallest and largest triangle angle in
 * degrees over all faces (in space), and the valence range of interior vertices
 * (0 and 0 when there are none).  Needs rings.                                  */
typedef struct {
    double min_angle, max_angle;
    int valence_min, valence_max;
} mesh_qual;
void mesh_quality(const mesh *m, mesh_qual *q);
/* The angle at a between the edges to b and c, in degrees (atan2 of |x| and <,>:
 * exact near 0 and 180 degrees, where acos loses digits). */
double mesh_corner_deg(const double *a, const double *b, const double *c);

static inline int mesh_ring_len(const mesh *m, size_t i)
{
    return m->ring_off[i + 1] - m->ring_off[i];
}

/* Number of faces of vertex i's fan: its slots 0 .. mesh_fan_faces - 1 are faces
 * (i, Q_j, Q_{j+1}); an open fan's last slot is not (0 without a ring).          */
static inline int mesh_fan_faces(const mesh *m, size_t i)
{
    int deg = mesh_ring_len(m, i);
    return (m->vflag[i] & MESH_BOUNDARY) ? deg - 1 : deg;
}

#endif
