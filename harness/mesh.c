/* mesh.c: mesh allocation and O(n) one-ring construction.
 *
 * Rings are built from the vertex-to-face incidence in compressed form: count
 * faces per vertex, prefix sums, fill.  For vertex P each incident face
 * (P, a, b) (rotated so that P comes first) gives a directed link a -> b in P's
 * fan.  A manifold fan is one chain: closed when every a has exactly one
 * successor and one predecessor, open when exactly one vertex has no
 * predecessor (the start Q_0).  Anything else is flagged MESH_NONMANIFOLD.
 * The work per vertex is O(valence^2) on a fan of valence m (about m^2 / 2
 * comparisons for a closed fan), with m bounded in practice; total work
 * O(nv + nf).
 *
 * The rings are written over the incidence lists (one int array, no second one),
 * and the face of each ring slot is not stored with them: mesh_need_ring_faces and
 * mesh_need_ring_corners find it when asked (each face, at each corner v with next
 * corner a, is the face of the slot of v's ring holding a), O(nf x valence).
 *
 * Derived quantities (mesh.h, mesh_need_*): a block allocated on the first request,
 * each array inside it on its own first request, filled serially in face or ring
 * order under the OpenMP critical section "mesh_derived"; the formulas are in
 * mesh.h (mixed area: Meyer, Desbrun, Schroeder, Barr 2003, Fig. 4; summed in ring
 * order from corner areas recomputed per ring slot, not from a cache).        */
#include "mesh.h"

#include "hx.h"
#include "vec3.h"
#include "fan.h"

#if defined(__SSE2__) && !defined(FAN_SCALAR)
#define MESH_SSE2 1
#else
#define MESH_SSE2 0
#endif

#include <stdlib.h>
#include <math.h>
#include <string.h>

mesh *mesh_alloc(size_t nv, size_t nf, int with_uv)
{
    mesh *m = calloc(1, sizeof *m);
    if (!m) {
        HX_REPORT(HX_ENOMEM, "out of memory allocating a mesh");
        return NULL;
    }
    m->nv = nv;
    m->nf = nf;
    m->x = hx_alloc(3 * nv, sizeof(double), "vertex positions");
    m->f = hx_alloc(3 * nf, sizeof(int), "faces");
    if (with_uv)
        m->uv = hx_alloc(2 * nv, sizeof(double), "parameter points");
    if (!m->x || !m->f || (with_uv && !m->uv)) {
        mesh_free(m);
        return NULL;
    }
    return m;
}

struct mesh_derived {
    double *face_area;    /* nf */
    double *face_normal;  /* 3 nf */
    double *corner_area;  /* 3 nf */
    double *mixed_area;   /* nv */
    double *bary_area;    /* nv */
    int *ring_face;       /* ring_off[nv] */
    unsigned char *ring_corner; /* ring_off[nv] */
    unsigned fills;
};

static void derived_free(struct mesh_derived *d)
{
    if (!d)
        return;
    free(d->face_area);
    free(d->face_normal);
    free(d->corner_area);
    free(d->mixed_area);
    free(d->bary_area);
    free(d->ring_face);
    free(d->ring_corner);
    free(d);
}

void mesh_drop_derived(mesh *m)
{
    derived_free(m->derived);
    m->derived = NULL;
    free(m->ring_off);
    free(m->ring);
    free(m->vflag);
    m->ring_off = m->ring = NULL;
    m->vflag = NULL;
    m->max_valence = 0;
}

void mesh_drop_quantities(mesh *m)
{
    derived_free(m->derived);
    m->derived = NULL;
}

void mesh_free(mesh *m)
{
    if (!m)
        return;
    mesh_drop_derived(m);
    free(m->x);
    free(m->uv);
    free(m->f);
    free(m);
}

/* The first l < deg with key[l] == v, or -1. */
static inline int fan_find(const int *key, int deg, int v)
{
    for (int l = 0; l < deg; l++)
        if (key[l] == v)
            return l;
    return -1;
}

int mesh_need_rings(mesh *m)
{
    if (m->ring_off)
        return HX_OK;
    size_t nv = m->nv, nf = m->nf;
    if (nv > (size_t) 0x7fffffff || 3 * nf + nv > (size_t) 0x7fffffff)
        HX_ERROR(HX_EINVAL, "mesh too large: %zu vertices, %zu faces (at most 2^31 - 1 indices)", nv, nf);

    /* Memory: the rings are written over the incidence lists they are made from,
     * and the incidence offsets become the ring offsets, so building takes 4 bytes
     * per ring slot (3 nf + nv of them before step 4, about 28 per vertex on a
     * grid) and 4 + 1 per vertex beside the mesh: no second array.  The face of
     * each ring slot is not kept (mesh_need_ring_faces finds it when asked).      */
    /* Step 1: vertex-to-face incidence in compressed form: the faces of vertex i are
     * fidx[foff[i] .. foff[i+1]-1] in increasing order, fidx = rg + nv (the room
     * before it takes the extra slot of each open fan, step 3).                  */
    int *foff = calloc(nv + 1, sizeof(int));
    int *rg = hx_alloc(3 * nf + nv, sizeof(int), "rings");
    if (!foff || !rg) {
        free(foff);
        free(rg);
        HX_ERROR(HX_ENOMEM, "out of memory building one-rings of %zu vertices", nv);
    }
    int *fidx = rg + nv;
    for (size_t t = 0; t < nf; t++) {
        const int *ft = m->f + 3 * t;
        for (int c = 0; c < 3; c++) {
            if (ft[c] < 0 || (size_t) ft[c] >= nv) {
                free(foff);
                free(rg);
                HX_ERROR(HX_EINVAL, "face %zu uses vertex %d, mesh has %zu vertices", t, ft[c], nv);
            }
        }
        if (ft[0] == ft[1] || ft[1] == ft[2] || ft[0] == ft[2]) {
            free(foff);
            free(rg);
            HX_ERROR(HX_EINVAL, "face %zu repeats a vertex (%d %d %d)", t, ft[0], ft[1], ft[2]);
        }
        foff[ft[0] + 1]++;
        foff[ft[1] + 1]++;
        foff[ft[2] + 1]++;
    }
    int maxdeg = 0;
    for (size_t i = 0; i < nv; i++) {
        if (foff[i + 1] > maxdeg)
            maxdeg = foff[i + 1];
        foff[i + 1] += foff[i];
    }
    /* Fill with foff[v] as v's cursor (it ends at v's end, the start of v + 1),
     * then shift the offsets back.                                               */
    for (size_t t = 0; t < nf; t++)
        for (int c = 0; c < 3; c++)
            fidx[foff[m->f[3 * t + c]]++] = (int) t;
    for (size_t i = nv; i > 0; i--)
        foff[i] = foff[i - 1];
    foff[0] = 0;

    /* Step 2: flags and the fan scratch (the links of one vertex). */
    m->vflag = hx_alloc(nv, 1, "vertex flags");
    int *a = hx_alloc((size_t) maxdeg + 1, sizeof(int), "fan scratch");
    int *b = hx_alloc((size_t) maxdeg + 1, sizeof(int), "fan scratch");
    int *used = hx_alloc((size_t) maxdeg + 1, sizeof(int), "fan scratch");
    if (!m->vflag || !a || !b || !used) {
        free(foff);
        free(rg);
        free(a);
        free(b);
        free(used);
        mesh_drop_derived(m);
        return HX_ENOMEM;
    }

    /* Step 3: chain each vertex's links a -> b into an ordered fan.  Vertex i's
     * links are read from its incidence list (all of it, into a and b) before
     * its fan is written at pos <= foff[i] + i (one extra slot per earlier open
     * fan), which ends at or before foff[i+1] + i + 1 <= nv + foff[i+1], where
     * the next list starts; foff[i] is read before it is overwritten with
     * ring_off[i] = pos.                                                         */
    int pos = 0, maxval = 0;
    for (size_t i = 0; i < nv; i++) {
        int deg = foff[i + 1] - foff[i];
        const int *fi = fidx + foff[i];
        foff[i] = pos;
        if (deg == 0) {
            m->vflag[i] = MESH_ISOLATED;
            continue;
        }
        for (int k = 0; k < deg; k++) {
            const int *ft = m->f + 3 * fi[k];
            int c = ft[0] == (int) i ? 0 : ft[1] == (int) i ? 1 : 2;
            a[k] = ft[(c + 1) % 3];
            b[k] = ft[(c + 2) % 3];
            used[k] = 0;
        }
        /* Walk the links from link 0, each to its successor (the first link whose a
         * is this one's b).  A closed fan comes back to link 0; an open one stops
         * at its end, and is walked again from its start, found by walking back
         * (the first link whose b is this one's a) from link 0.  A fan that is not
         * one chain (two links with the same a or b, or several components) leaves
         * a link unvisited, so the count test below flags it.                    */
        int *r = rg + pos;
        int start = 0, open = 0, count = 0, k = 0, bad = 0;
        for (int pass = 0; pass < 2; pass++) {
            for (int l = 0; l < deg; l++)
                used[l] = 0;
            count = 0;
            k = start;
            open = 0;
            while (k >= 0 && !used[k]) {
                used[k] = 1;
                r[count++] = a[k];
                int next = fan_find(a, deg, b[k]);
                if (next < 0) { /* open end: b[k] closes the fan */
                    r[count++] = b[k];
                    open = 1;
                }
                k = next;
            }
            if (!open || pass == 1)
                break;
            /* Open: back from link 0 to the link nobody precedes. */
            int steps = 0, p;
            start = 0;
            while ((p = fan_find(b, deg, a[start])) >= 0 && steps++ < deg)
                start = p;
            if (p >= 0) {
                bad = 1;
                break;
            }
            if (start == 0)
                break; /* the walk already began at the start */
        }
        if (bad) {
            m->vflag[i] = MESH_NONMANIFOLD;
            continue;
        }
        if ((open && count != deg + 1) || (!open && (count != deg || k != start))) {
            m->vflag[i] = MESH_NONMANIFOLD; /* several components in one fan */
            continue;
        }
        m->vflag[i] = open ? MESH_BOUNDARY : 0;
        pos += count;
        if (count > maxval)
            maxval = count;
    }
    foff[nv] = pos;
    m->ring_off = foff;
    m->ring = rg;
    m->max_valence = maxval;
    /* Step 4: give back the slots the rings did not use (the incidence had one
     * more per interior vertex: 4 bytes per vertex); on failure keep the block.  */
    if (pos > 0) {
        int *rs = realloc(m->ring, (size_t) pos * sizeof(int));
        if (rs)
            m->ring = rs;
    }
    free(a);
    free(b);
    free(used);
    return HX_OK;
}

size_t mesh_interior_count(const mesh *m)
{
    size_t n = 0;
    for (size_t i = 0; i < m->nv; i++)
        n += m->vflag[i] == 0;
    return n;
}

double mesh_mean_edge(const mesh *m)
{
    double sum = 0.0;
    for (size_t t = 0; t < m->nf; t++) {
        const int *ft = m->f + 3 * t;
        for (int c = 0; c < 3; c++) {
            const double *p = m->x + 3 * ft[c], *q = m->x + 3 * ft[(c + 1) % 3];
            double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
            sum += sqrt(dx * dx + dy * dy + dz * dz);
        }
    }
    return m->nf ? sum / (3.0 * (double) m->nf) : 0.0;
}

/* ---- derived quantities ------------------------------------------------------ */

/* The fillers run inside the critical section and do not take it again. */
static struct mesh_derived *derived_block(mesh *m)
{
    if (!m->derived) {
        m->derived = calloc(1, sizeof *m->derived);
        if (!m->derived)
            HX_REPORT(HX_ENOMEM, "out of memory allocating the derived quantities of a mesh");
    }
    return m->derived;
}

/* |cr| / 2 of face t (the one expression of face_area and bary_area). */
static inline double face_area_of(const mesh *m, size_t t)
{
    const int *ft = m->f + 3 * t;
    vec3 p0 = v3_load(m->x + 3 * ft[0]), p1 = v3_load(m->x + 3 * ft[1]), p2 = v3_load(m->x + 3 * ft[2]);
    return 0.5 * v3_norm(v3_cross(v3_sub(p1, p0), v3_sub(p2, p0)));
}

static void *fill_face_area(mesh *m, struct mesh_derived *d)
{
    if (d->face_area)
        return d->face_area;
    double *a = hx_alloc(m->nf ? m->nf : 1, sizeof *a, "face areas");
    if (!a)
        return NULL;
    for (size_t t = 0; t < m->nf; t++)
        a[t] = face_area_of(m, t);
    d->fills++;
    return d->face_area = a;
}

static void *fill_face_normal(mesh *m, struct mesh_derived *d)
{
    if (d->face_normal)
        return d->face_normal;
    double *nrm = hx_alloc(3 * (m->nf ? m->nf : 1), sizeof *nrm, "face normals");
    if (!nrm)
        return NULL;
    for (size_t t = 0; t < m->nf; t++) {
        const int *ft = m->f + 3 * t;
        vec3 p0 = v3_load(m->x + 3 * ft[0]), p1 = v3_load(m->x + 3 * ft[1]), p2 = v3_load(m->x + 3 * ft[2]);
        vec3 cr = v3_cross(v3_sub(p1, p0), v3_sub(p2, p0));
        double twice = v3_norm(cr);
        v3_store(nrm + 3 * t, twice > 0.0 ? v3_scale(cr, 1.0 / twice) : v3(0.0, 0.0, 0.0));
    }
    d->fills++;
    return d->face_normal = nrm;
}

/* Corner mixed areas of the face (x0, x1, x2) into wt[3] (mesh.h; the expressions
 * of the per-face weights estimators/rusinkiewicz.c used before this cache, to the
 * bit).  mesh_corner_areas and the mixed area both call it with the corners in the
 * face's stored order, so they give the same bits.                               */
/* The body of mesh_corner_areas_xyz on loaded corners (inlined into the mixed-area
 * fill, which passes its corners in registers).                                  */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void corner_areas_v(vec3 p0, vec3 p1, vec3 p2, double wt[3])
{
    /* Edges E_k from corner k to corner k + 1. */
    vec3 E0 = v3_sub(p1, p0), E1 = v3_sub(p2, p1), E2 = v3_sub(p0, p2);
    double twice = v3_norm(v3_cross(E0, v3_sub(p2, p0)));
    wt[0] = wt[1] = wt[2] = 0.0;
    if (!(twice > 0.0))
        return; /* zero area: no weight (inherent, not a tolerance) */
    /* cot of the angle at each corner, and the squared opposite edge. */
    double itw = 1.0 / twice, cot[3], len2[3];
    cot[0] = -v3_dot(E0, E2) * itw;
    cot[1] = -v3_dot(E1, E0) * itw;
    cot[2] = -v3_dot(E2, E1) * itw;
    len2[0] = v3_norm2(E1);
    len2[1] = v3_norm2(E2);
    len2[2] = v3_norm2(E0);
    int obtuse = cot[2] < 0.0 ? 2 : cot[1] < 0.0 ? 1 : cot[0] < 0.0 ? 0 : -1;
    if (obtuse >= 0) {
        for (int c = 0; c < 3; c++)
            wt[c] = obtuse == c ? 0.25 * twice : 0.125 * twice;
    } else {
        wt[0] = 0.125 * (len2[2] * cot[2] + len2[1] * cot[1]);
        wt[1] = 0.125 * (len2[0] * cot[0] + len2[2] * cot[2]);
        wt[2] = 0.125 * (len2[1] * cot[1] + len2[0] * cot[0]);
    }
    if (!(wt[0] + wt[1] + wt[2] > 0.0))
        wt[0] = wt[1] = wt[2] = 0.0;
}

void mesh_corner_areas_xyz(const double *x0, const double *x1, const double *x2, double wt[3])
{
    corner_areas_v(v3_load(x0), v3_load(x1), v3_load(x2), wt);
}

void mesh_corner_areas(const mesh *m, size_t t, double wt[3])
{
    const int *ft = m->f + 3 * t;
    mesh_corner_areas_xyz(m->x + 3 * ft[0], m->x + 3 * ft[1], m->x + 3 * ft[2], wt);
}

#if MESH_SSE2
/* corner_areas_v on two faces at once, lane l the face with corners v[l][0..2] in
 * stored order, returning in w[l] the corner area at corner c_l: every operation
 * of corner_areas_v per lane in its order (negation by the sign bit, the branches
 * as bit selections), so w[l] has corner_areas_v's bits.                         */
static inline __m128d sel2(__m128d k, __m128d a, __m128d b) /* k ? a : b */
{
    return _mm_or_pd(_mm_and_pd(k, a), _mm_andnot_pd(k, b));
}

static inline __m128d lane_eq2(int lo, int hi, int c)
{
    return _mm_castsi128_pd(_mm_set_epi64x(hi == c ? -1 : 0, lo == c ? -1 : 0));
}

static inline void corner_areas_2(const double *x, int v[2][3], int c0, int c1, double w[2])
{
    v3x2 p0 = v3x2_load(x, v[0][0], v[1][0]), p1 = v3x2_load(x, v[0][1], v[1][1]);
    v3x2 p2 = v3x2_load(x, v[0][2], v[1][2]);
    v3x2 E0 = v3x2_sub(p1, p0), E1 = v3x2_sub(p2, p1), E2 = v3x2_sub(p0, p2);
    v3x2 cr = v3x2_cross(E0, v3x2_sub(p2, p0));
    __m128d twice = _mm_sqrt_pd(v3x2_dot(cr, cr)), zero = _mm_setzero_pd();
    __m128d pos = _mm_cmpgt_pd(twice, zero), sign = _mm_set1_pd(-0.0);
    __m128d itw = _mm_div_pd(_mm_set1_pd(1.0), twice);
    __m128d cot0 = _mm_mul_pd(_mm_xor_pd(v3x2_dot(E0, E2), sign), itw);
    __m128d cot1 = _mm_mul_pd(_mm_xor_pd(v3x2_dot(E1, E0), sign), itw);
    __m128d cot2 = _mm_mul_pd(_mm_xor_pd(v3x2_dot(E2, E1), sign), itw);
    __m128d l0 = v3x2_dot(E1, E1), l1 = v3x2_dot(E2, E2), l2 = v3x2_dot(E0, E0);
    __m128d o2 = _mm_cmplt_pd(cot2, zero), o1 = _mm_andnot_pd(o2, _mm_cmplt_pd(cot1, zero));
    __m128d o0 = _mm_andnot_pd(_mm_or_pd(o2, o1), _mm_cmplt_pd(cot0, zero));
    __m128d ob = _mm_or_pd(_mm_or_pd(o0, o1), o2);
    __m128d q = _mm_mul_pd(_mm_set1_pd(0.25), twice), e = _mm_mul_pd(_mm_set1_pd(0.125), twice);
    __m128d h = _mm_set1_pd(0.125);
    __m128d w0 = sel2(ob, sel2(o0, q, e), _mm_mul_pd(h, _mm_add_pd(_mm_mul_pd(l2, cot2), _mm_mul_pd(l1, cot1))));
    __m128d w1 = sel2(ob, sel2(o1, q, e), _mm_mul_pd(h, _mm_add_pd(_mm_mul_pd(l0, cot0), _mm_mul_pd(l2, cot2))));
    __m128d w2 = sel2(ob, sel2(o2, q, e), _mm_mul_pd(h, _mm_add_pd(_mm_mul_pd(l1, cot1), _mm_mul_pd(l0, cot0))));
    __m128d ok = _mm_and_pd(pos, _mm_cmpgt_pd(_mm_add_pd(_mm_add_pd(w0, w1), w2), zero));
    __m128d wc = sel2(lane_eq2(c0, c1, 0), w0, sel2(lane_eq2(c0, c1, 1), w1, w2));
    _mm_storeu_pd(w, _mm_and_pd(ok, wc));
}
#endif

static void *fill_corner_area(mesh *m, struct mesh_derived *d)
{
    if (d->corner_area)
        return d->corner_area;
    double *w = hx_alloc(3 * (m->nf ? m->nf : 1), sizeof *w, "corner areas");
    if (!w)
        return NULL;
    for (size_t t = 0; t < m->nf; t++)
        mesh_corner_areas(m, t, w + 3 * t);
    d->fills++;
    return d->corner_area = w;
}

/* The slot j of vertex v's ring with ring[j] == a, or -1 (a face slot when the
 * fan has a face (v, a, .)).  Ring entries of a fan are distinct.               */
static inline int ring_slot_of(const mesh *m, int v, int a)
{
    const int *r = m->ring + m->ring_off[v];
    int deg = m->ring_off[v + 1] - m->ring_off[v];
    for (int j = 0; j < deg; j++)
        if (r[j] == a)
            return j;
    return -1;
}

/* The absolute ring slot whose face is face t seen from its corner c (slot j of
 * v = f[3t+c] with Q_j = f[3t+(c+1)%3]), or -1 (no ring: a non-manifold vertex). */
static inline long ring_slot_at(const mesh *m, size_t t, int c)
{
    const int *ft = m->f + 3 * t;
    int j = ring_slot_of(m, ft[c], ft[(c + 1) % 3]);
    return j < 0 ? -1 : (long) m->ring_off[ft[c]] + j;
}

/* Whether the rings a per-slot quantity needs exist (else reported: what). */
static int rings_built(const mesh *m, const char *what)
{
    if (m->ring_off)
        return 1;
    HX_REPORT(HX_EINVAL, "%s asked for before the mesh's rings were built", what);
    return 0;
}

/* Ring faces and corners: every slot "no face" first, then each face t, at each
 * corner c, writes itself (and c) into the slot of v = f[3t+c] whose ring entry is
 * a = f[3t+(c+1)%3]: the face is (v, Q_j, Q_{j+1}) = (v, a, f[3t+(c+2)%3]), so it
 * is the face of slot j (the chain of mesh_need_rings links a to the next corner).
 * The last slot of an open fan (its end, from which no link starts) and the faces
 * of a non-manifold vertex (no ring) are left as they are.  No temporaries;
 * O(nf x valence).                                                               */
static void *fill_ring_face(mesh *m, struct mesh_derived *d)
{
    if (d->ring_face)
        return d->ring_face;
    if (!rings_built(m, "ring faces"))
        return NULL;
    size_t ns = (size_t) m->ring_off[m->nv];
    int *rf = hx_alloc(ns ? ns : 1, sizeof *rf, "ring faces");
    if (!rf)
        return NULL;
    for (size_t j = 0; j < ns; j++)
        rf[j] = -1;
    for (size_t t = 0; t < m->nf; t++)
        for (int c = 0; c < 3; c++) {
            long k = ring_slot_at(m, t, c);
            if (k >= 0)
                rf[k] = (int) t;
        }
    d->fills++;
    return d->ring_face = rf;
}

static void *fill_ring_corner(mesh *m, struct mesh_derived *d)
{
    if (d->ring_corner)
        return d->ring_corner;
    if (!rings_built(m, "ring corners"))
        return NULL;
    size_t ns = (size_t) m->ring_off[m->nv];
    unsigned char *rc = hx_alloc(ns ? ns : 1, 1, "ring corners");
    if (!rc)
        return NULL;
    memset(rc, MESH_NO_CORNER, ns);
    for (size_t t = 0; t < m->nf; t++)
        for (int c = 0; c < 3; c++) {
            long k = ring_slot_at(m, t, c);
            if (k >= 0)
                rc[k] = (unsigned char) c;
        }
    d->fills++;
    return d->ring_corner = rc;
}

/* Mixed areas in ring order, without the corner-area cache: the face of slot j,
 * (i, Q_j, Q_{j+1}), is stored with i at corner c (ring corners), Q_j at c + 1 and
 * Q_{j+1} at c + 2, so its corner areas are computed from the positions in that
 * order (the bits of mesh_corner_areas) and corner c's is added.  Each face is
 * computed at each of its three corners (three times the work of the cache, 48
 * bytes per vertex less; a table of recent faces to skip the repeats was slower
 * than recomputing, 180 to 250 against 125 ns per vertex on a 3e6 grid).         */
static void *fill_mixed_area(mesh *m, struct mesh_derived *d)
{
    if (d->mixed_area)
        return d->mixed_area;
    if (!rings_built(m, "mixed areas"))
        return NULL;
    const unsigned char *rc = fill_ring_corner(m, d);
    double *a = rc ? hx_alloc(m->nv ? m->nv : 1, sizeof *a, "mixed areas") : NULL;
    if (!a)
        return NULL;
    /* Face (i, Q_j, Q_j+1) is stored as (i, a, b), (b, i, a) or (a, b, i):
     * corner c of i says which, and its corners go to corner_areas_v in that order
     * (each ring point loaded once: Q_j+1 of one slot is Q_j of the next).  With
     * SSE2, two slots at a time (corner_areas_2: the same operations per lane),
     * the sum still taken slot by slot in ring order.                           */
    for (size_t i = 0; i < m->nv; i++) {
        const int *r = m->ring + m->ring_off[i];
        const unsigned char *ri = rc + m->ring_off[i];
        int deg = mesh_ring_len(m, i);
        double s = 0.0;
        if (deg == 0) {
            a[i] = s;
            continue;
        }
        int j0 = 0;
#if MESH_SSE2
        int nfan = ri[deg - 1] == MESH_NO_CORNER ? deg - 1 : deg;
        for (; j0 + 1 < nfan; j0 += 2) {
            int v[2][3];
            for (int l = 0; l < 2; l++) {
                int j = j0 + l, qa = r[j], qb = r[j + 1 < deg ? j + 1 : 0], c = ri[j];
                v[l][0] = c == 0 ? (int) i : c == 1 ? qb : qa;
                v[l][1] = c == 0 ? qa : c == 1 ? (int) i : qb;
                v[l][2] = c == 0 ? qb : c == 1 ? qa : (int) i;
            }
            double w2[2];
            corner_areas_2(m->x, v, ri[j0], ri[j0 + 1], w2);
            s += w2[0];
            s += w2[1];
        }
        if (j0 == deg) {
            a[i] = s;
            continue;
        }
#endif
        vec3 pi = v3_load(m->x + 3 * i), qa = v3_load(m->x + 3 * r[j0]);
        for (int j = j0; j < deg; j++) {
            vec3 qb = v3_load(m->x + 3 * r[j + 1 < deg ? j + 1 : 0]);
            int c = ri[j];
            if (c == MESH_NO_CORNER) {
                qa = qb;
                continue; /* past the last face of an open fan */
            }
            /* Selections, not a branch per rotation (the rotations of a fan's
             * faces follow no pattern a branch predictor could learn).         */
            vec3 p0 = c == 0 ? pi : c == 1 ? qb : qa;
            vec3 p1 = c == 0 ? qa : c == 1 ? pi : qb;
            vec3 p2 = c == 0 ? qb : c == 1 ? qa : pi;
            double wt[3];
            corner_areas_v(p0, p1, p2, wt);
            s += c == 0 ? wt[0] : c == 1 ? wt[1] : wt[2];
            qa = qb;
        }
        a[i] = s;
    }
    d->fills++;
    return d->mixed_area = a;
}

static void *fill_bary_area(mesh *m, struct mesh_derived *d)
{
    if (d->bary_area)
        return d->bary_area;
    /* Face areas from the cache when something asked for it, else computed here
     * (the same expression; 16 bytes per vertex less).  Serial: a face adds to
     * three vertices, in face order.                                             */
    const double *fa = d->face_area;
    double *a = hx_alloc(m->nv ? m->nv : 1, sizeof *a, "barycentric areas");
    if (!a)
        return NULL;
    for (size_t v = 0; v < m->nv; v++)
        a[v] = 0.0;
    for (size_t t = 0; t < m->nf; t++) {
        double third = (fa ? fa[t] : face_area_of(m, t)) / 3.0;
        for (int k = 0; k < 3; k++)
            a[m->f[3 * t + k]] += third;
    }
    d->fills++;
    return d->bary_area = a;
}

typedef void *(*derived_filler)(mesh *m, struct mesh_derived *d);

/* The array of one quantity: the block and the array made on first use.  The
 * const is cast away on purpose: the cache is logically part of the mesh, and every
 * mesh is allocated writable (mesh_alloc).                                        */
static const void *derived_get(const mesh *cm, derived_filler fill)
{
    mesh *m = (mesh *) cm;
    const void *r = NULL;
#pragma omp critical(mesh_derived)
    {
        struct mesh_derived *d = derived_block(m);
        if (d)
            r = fill(m, d);
    }
    return r;
}

const double *mesh_need_face_area(const mesh *m) { return derived_get(m, fill_face_area); }
const double *mesh_need_face_normal(const mesh *m) { return derived_get(m, fill_face_normal); }
const double *mesh_need_corner_area(const mesh *m) { return derived_get(m, fill_corner_area); }
const double *mesh_need_mixed_area(const mesh *m) { return derived_get(m, fill_mixed_area); }
const double *mesh_need_bary_area(const mesh *m) { return derived_get(m, fill_bary_area); }
const int *mesh_need_ring_faces(const mesh *m) { return derived_get(m, fill_ring_face); }
const unsigned char *mesh_need_ring_corners(const mesh *m) { return derived_get(m, fill_ring_corner); }

unsigned mesh_derived_fills(const mesh *m)
{
    unsigned n = 0;
#pragma omp critical(mesh_derived)
    n = m->derived ? m->derived->fills : 0;
    return n;
}
