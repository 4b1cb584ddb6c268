/* mesh_clean.c: mesh clean-up, not I/O: the defect survey (meshio_survey) and the
 * welding of duplicate vertices (meshio_weld), declared in meshio.h.
 *
 * Welding sorts the vertices by (x, y, z, index) with coordinates compared as bit
 * patterns (-0 taken as +0), O(nv log nv): each run of equal keys is one position,
 * its head the smallest index.  First occurrences keep their order, faces are
 * renumbered, faces that then repeat a vertex are dropped, and the welded faces go
 * through the readers' edge check (meshio_check_faces) before anything in the mesh
 * is replaced.  The survey counts a face as zero-area when
 *   |(p1 - p0) x (p2 - p0)| <= 1e-14 * (longest edge)^2,
 * i.e. its height over the longest edge is below 1e-14 of that edge: zero up to
 * the rounding of the cross product (about 10 ulps).                              */
#include "meshio.h"

#include "hx.h"
#include "mesh_fmt.h"
#include "vec3.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    uint64_t k[3];   /* bits of x y z, -0 read as +0 */
    int i;           /* vertex */
} wkey;

static uint64_t coord_bits(double v)
{
    double z = v == 0.0 ? 0.0 : v;   /* -0 and +0 are one position */
    uint64_t b;
    memcpy(&b, &z, sizeof b);
    return b;
}

static int wkey_cmp(const void *pa, const void *pb)
{
    const wkey *a = pa, *b = pb;
    for (int c = 0; c < 3; c++)
        if (a->k[c] != b->k[c])
            return a->k[c] < b->k[c] ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

/* rep[i] = the smallest index of a vertex at the position of vertex i (i itself for a
 * first occurrence); *ndup = the number of vertices with rep[i] < i.  The keys are
 * sorted by (x, y, z, index), so the head of each run of equal keys is its smallest
 * index: O(nv log nv), one allocation.                                             */
static int weld_groups(const mesh *m, int *rep, size_t *ndup)
{
    size_t nv = m->nv;
    *ndup = 0;
    wkey *w = hx_alloc(nv, sizeof *w, "weld keys");
    if (!w)
        return HX_ENOMEM;
    for (size_t i = 0; i < nv; i++) {
        for (int c = 0; c < 3; c++)
            w[i].k[c] = coord_bits(m->x[3 * i + (size_t) c]);
        w[i].i = (int) i;
    }
    qsort(w, nv, sizeof *w, wkey_cmp);
    size_t dup = 0;
    for (size_t s = 0; s < nv;) {
        size_t e = s + 1;
        while (e < nv && memcmp(w[e].k, w[s].k, sizeof w[s].k) == 0)
            e++;
        for (size_t j = s; j < e; j++)
            rep[w[j].i] = w[s].i;
        dup += e - s - 1;
        s = e;
    }
    free(w);
    *ndup = dup;
    return HX_OK;
}

/* Step 1 of meshio_weld: rep[i] = i's new index (a first occurrence is numbered in
 * input order, a duplicate takes the number of its group's head, which comes
 * earlier), first[j] = the input index of new vertex j; *nv2 new vertices.     */
static int weld_map(const mesh *m, int *rep, int *first, size_t *nv2, size_t *ndup)
{
    int rc = weld_groups(m, rep, ndup);
    if (rc)
        return rc;
    size_t n = 0;
    for (size_t i = 0; i < m->nv; i++) {
        if (rep[i] == (int) i) {
            first[n] = (int) i;
            rep[i] = (int) n++;
        } else {
            HX_ASSERT(rep[i] < (int) i);
            rep[i] = rep[rep[i]];
        }
    }
    *nv2 = n;
    return HX_OK;
}

/* Steps 2 and 3: the welded mesh t (positions and parameter points of the first
 * occurrences, faces through the map, collapsed ones dropped; fmap[k] = input face). */
static int weld_build(const mesh *m, const int *rep, const int *first, size_t nv2, mesh *t,
                      int *fmap, size_t *ndrop)
{
    size_t nf = m->nf;
    t->nv = nv2;
    t->x = hx_alloc(3 * nv2, sizeof(double), "welded positions");
    t->uv = m->uv ? hx_alloc(2 * nv2, sizeof(double), "welded parameter points") : NULL;
    t->f = hx_alloc(3 * nf, sizeof(int), "welded faces");
    if (!t->x || (m->uv && !t->uv) || !t->f)
        return HX_ENOMEM;
    for (size_t j = 0; j < nv2; j++) {
        size_t i = (size_t) first[j];
        memcpy(t->x + 3 * j, m->x + 3 * i, 3 * sizeof(double));
        if (m->uv)
            memcpy(t->uv + 2 * j, m->uv + 2 * i, 2 * sizeof(double));
    }
    *ndrop = 0;
    for (size_t k = 0; k < nf; k++) {
        const int *fk = m->f + 3 * k;
        int a = rep[fk[0]], b = rep[fk[1]], c = rep[fk[2]];
        if (a == b || b == c || a == c) {
            ++*ndrop;
            continue;
        }
        int *g = t->f + 3 * t->nf;
        g[0] = a, g[1] = b, g[2] = c;
        fmap[t->nf++] = (int) k;
    }
    return HX_OK;
}

int meshio_weld(mesh *m, const char *name, int *input_vertex, size_t *merged, size_t *dropped)
{
    const char *path = name ? name : "mesh";
    size_t nv = m->nv, nf = m->nf, ndup = 0, nv2 = 0, ndrop = 0;
    *merged = 0;
    *dropped = 0;
    if (meshio_too_large(nv, nf))
        HX_ERROR(HX_EINVAL, "%s: mesh too large to weld (%zu vertices, %zu faces)", path, nv, nf);
    int *rep = hx_alloc(nv, sizeof(int), "weld map");
    int *first = hx_alloc(nv, sizeof(int), "weld map");
    int *fmap = hx_alloc(nf, sizeof(int), "welded face map");
    mesh t;
    memset(&t, 0, sizeof t);
    int rc = !rep || !first || !fmap ? HX_ENOMEM : weld_map(m, rep, first, &nv2, &ndup);
    if (!rc && ndup == 0) {
        if (input_vertex)
            memcpy(input_vertex, first, nv * sizeof(int));
        rc = mesh_need_rings(m);
        goto done;
    }
    if (!rc)
        rc = weld_build(m, rep, first, nv2, &t, fmap, &ndrop);
    if (!rc && t.nf == 0) {
        HX_REPORT(HX_EINVAL, "%s: welding duplicate vertices leaves no face (all %zu degenerate)",
                  path, nf);
        rc = HX_EINVAL;
    }
    /* Step 4: the edge check of meshio_read on the welded faces, then the rings. */
    if (!rc && !(rc = meshio_check_faces(path, &t, NULL, first, fmap)))
        rc = mesh_need_rings(&t);
    if (!rc) {
        /* Step 5: commit. */
        mesh_drop_derived(m);
        free(m->x);
        free(m->uv);
        free(m->f);
        *m = t;
        memset(&t, 0, sizeof t);
        if (input_vertex)
            memcpy(input_vertex, first, nv2 * sizeof(int));
        *merged = ndup;
        *dropped = ndrop;
    }
done:
    mesh_drop_derived(&t);
    free(t.x);
    free(t.uv);
    free(t.f);
    free(rep);
    free(first);
    free(fmap);
    return rc;
}

int meshio_survey(const mesh *m, meshio_stats *s)
{
    HX_ASSERT(m->ring_off && m->vflag);
    size_t nv = m->nv, nf = m->nf;
    memset(s, 0, sizeof *s);
    s->nv = nv;
    s->nf = nf;

    /* Step 1: vertex flags and the valence of interior vertices. */
    for (size_t i = 0; i < nv; i++) {
        unsigned char fl = m->vflag[i];
        s->boundary += (fl & MESH_BOUNDARY) != 0;
        s->nonmanifold += (fl & MESH_NONMANIFOLD) != 0;
        s->isolated += (fl & MESH_ISOLATED) != 0;
        if (fl == 0) {
            s->interior++;
            s->low_valence += mesh_ring_len(m, i) < 3;
        }
    }

    /* Step 2: zero-area faces, |e1 x e2| <= epsrel * (longest edge)^2, i.e. the
     * height over the longest edge is below epsrel times its length; their vertices. */
    unsigned char *mark = hx_calloc(nv, 1, "survey marks");
    int *rep = mark ? hx_alloc(nv, sizeof(int), "survey map") : NULL;
    if (!rep) {   /* reported by hx_alloc */
        free(mark);
        return HX_ENOMEM;
    }
    for (size_t t = 0; t < nf; t++) {
        const int *ft = m->f + 3 * t;
        vec3 p0 = v3_load(m->x + 3 * ft[0]);
        vec3 p1 = v3_load(m->x + 3 * ft[1]);
        vec3 p2 = v3_load(m->x + 3 * ft[2]);
        vec3 e1 = v3_sub(p1, p0), e2 = v3_sub(p2, p0), e3 = v3_sub(p2, p1);
        double cross = v3_norm(v3_cross(e1, e2));
        double l2 = fmax(v3_norm2(e1), fmax(v3_norm2(e2), v3_norm2(e3)));
        if (cross <= MESHIO_ZERO_AREA_EPSREL * l2) {
            s->zero_area++;
            mark[ft[0]] = mark[ft[1]] = mark[ft[2]] = 1;
        }
    }
    for (size_t i = 0; i < nv; i++)
        s->zero_area_vertices += mark[i];
    free(mark);

    /* Step 3: vertices at the position of a vertex with a smaller index. */
    int rc = weld_groups(m, rep, &s->duplicate);
    free(rep);
    return rc;
}

