/* nbhd.c: k-rings, Euclidean and geodesic balls into caller-owned scratch (nbhd.h).
 *
 * Breadth-first search over the ring graph with a stamp array (a running mark per
 * gather) for the rings and the Euclidean ball; Dijkstra's algorithm with a binary
 * heap and lazy deletion (an entry is pushed only on a strict decrease, so a popped
 * entry whose key exceeds the vertex's tentative distance is stale) for the
 * geodesic ball.  Dijkstra, "A note on two problems in connexion with graphs",
 * Numerische Mathematik 1, 1959.                                                  */
#include "nbhd.h"

#include "hx.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int nbhd_init(nbhd *b, const mesh *m)
{
    memset(b, 0, sizeof *b);
    b->m = m;
    int mv = m->max_valence;
    b->cap = mv + mv * (mv > 0 ? mv - 1 : 0) + 1;
    b->stamp = hx_alloc(m->nv > 0 ? m->nv : 1, sizeof *b->stamp, "neighbourhood stamps");
    b->idx = hx_alloc((size_t) b->cap + 1, sizeof *b->idx, "neighbourhood");
    if (!b->stamp || !b->idx) {
        nbhd_free(b);
        return HX_ENOMEM;
    }
    memset(b->stamp, 0, m->nv * sizeof *b->stamp);
    return HX_OK;
}

void nbhd_free(nbhd *b)
{
    free(b->stamp);
    free(b->idx);
    free(b->vdist);
    free(b->heap);
    free(b->hd);
    memset(b, 0, sizeof *b);
}

/* A fresh mark; on wrap-around (after 2^32 gathers) clear the stamps once. */
static unsigned next_mark(nbhd *b)
{
    if (++b->mark == 0) {
        memset(b->stamp, 0, b->m->nv * sizeof *b->stamp);
        b->mark = 1;
    }
    return b->mark;
}

/* Room for n + 1 entries in idx (the + 1: the caller's centre). */
static int reserve(nbhd *b, int n)
{
    if (n < b->cap)
        return 0;
    int cap = 2 * b->cap > n + 1 ? 2 * b->cap : n + 1;
    int *idx = hx_alloc((size_t) cap + 1, sizeof *idx, "neighbourhood");
    if (!idx)
        return -1;
    memcpy(idx, b->idx, (size_t) b->cap * sizeof *idx);
    free(b->idx);
    b->idx = idx;
    b->cap = cap;
    b->grew++;
    return 0;
}

int nbhd_rings(nbhd *b, size_t i, int k)
{
    const mesh *m = b->m;
    unsigned mark = next_mark(b);
    b->stamp[i] = mark;
    int n = 0, lo = 0;
    /* Layer 0 is P itself: handled by starting from its ring. */
    for (int a = m->ring_off[i]; a < m->ring_off[i + 1]; a++) {
        int q = m->ring[a];
        if (b->stamp[q] != mark) {
            b->stamp[q] = mark;
            if (reserve(b, n))
                return -1;
            b->idx[n++] = q;
        }
    }
    for (int layer = 2; layer <= k; layer++) {
        int hi = n;
        for (int s = lo; s < hi; s++) {
            int v = b->idx[s];
            for (int a = m->ring_off[v]; a < m->ring_off[v + 1]; a++) {
                int q = m->ring[a];
                if (b->stamp[q] != mark) {
                    b->stamp[q] = mark;
                    if (reserve(b, n))
                        return -1;
                    b->idx[n++] = q;
                }
            }
        }
        if (hi == n)
            break;
        lo = hi;
    }
    return n;
}

double nbhd_mean_edge(const mesh *m, size_t i)
{
    int deg = mesh_ring_len(m, i);
    if (deg <= 0)
        return (double) NAN;
    vec3 P = v3_load(m->x + 3 * i);
    double s = 0.0;
    for (int a = m->ring_off[i]; a < m->ring_off[i + 1]; a++)
        s += v3_norm(v3_sub(v3_load(m->x + 3 * m->ring[a]), P));
    return s / deg;
}

int nbhd_ball(nbhd *b, size_t i, double r)
{
    const mesh *m = b->m;
    double e = nbhd_mean_edge(m, i), R2 = (r * e) * (r * e);
    if (!isfinite(R2))
        return 0;
    unsigned mark = next_mark(b);
    b->stamp[i] = mark;
    vec3 P = v3_load(m->x + 3 * i);
    /* Breadth first from P: idx is the queue; visited vertices outside the ball are
     * stamped (so they are tested once) but not kept.                            */
    int n = 0, head = -1;
    for (;;) {
        size_t v = head < 0 ? i : (size_t) b->idx[head];
        for (int a = m->ring_off[v]; a < m->ring_off[v + 1]; a++) {
            int q = m->ring[a];
            if (b->stamp[q] == mark)
                continue;
            b->stamp[q] = mark;
            vec3 d = v3_sub(v3_load(m->x + 3 * q), P);
            if (v3_dot(d, d) <= R2) {
                if (reserve(b, n))
                    return -1;
                b->idx[n++] = q;
            }
        }
        if (++head >= n)
            break;
    }
    return n;
}

/* Binary min-heap on (key, vertex); ties by vertex index, so the order is total. */
static int heap_less(const nbhd *b, int x, int y)
{
    return b->hd[x] < b->hd[y] || (b->hd[x] == b->hd[y] && b->heap[x] < b->heap[y]);
}

static void heap_swap(nbhd *b, int x, int y)
{
    int v = b->heap[x];
    double d = b->hd[x];
    b->heap[x] = b->heap[y];
    b->hd[x] = b->hd[y];
    b->heap[y] = v;
    b->hd[y] = d;
}

static int heap_push(nbhd *b, int *len, int v, double d)
{
    if (*len >= b->hcap) {
        int cap = b->hcap ? 2 * b->hcap : 64;
        int *h = hx_alloc((size_t) cap, sizeof *h, "geodesic heap");
        double *hd = hx_alloc((size_t) cap, sizeof *hd, "geodesic heap");
        if (!h || !hd) {
            free(h);
            free(hd);
            return -1;
        }
        if (*len) {
            memcpy(h, b->heap, (size_t) *len * sizeof *h);
            memcpy(hd, b->hd, (size_t) *len * sizeof *hd);
        }
        free(b->heap);
        free(b->hd);
        b->heap = h;
        b->hd = hd;
        b->hcap = cap;
        b->grew++;
    }
    int c = (*len)++;
    b->heap[c] = v;
    b->hd[c] = d;
    while (c > 0 && heap_less(b, c, (c - 1) / 2)) {
        heap_swap(b, c, (c - 1) / 2);
        c = (c - 1) / 2;
    }
    return 0;
}

static void heap_pop(nbhd *b, int *len)
{
    int last = --(*len);
    b->heap[0] = b->heap[last];
    b->hd[0] = b->hd[last];
    for (int c = 0;;) {
        int l = 2 * c + 1, r = l + 1, s = c;
        if (l < *len && heap_less(b, l, s))
            s = l;
        if (r < *len && heap_less(b, r, s))
            s = r;
        if (s == c)
            break;
        heap_swap(b, c, s);
        c = s;
    }
}

int nbhd_geodesic(nbhd *b, size_t i, double r)
{
    const mesh *m = b->m;
    double R = r * nbhd_mean_edge(m, i);
    if (!isfinite(R))
        return 0;
    if (!b->vdist && !(b->vdist = hx_alloc(m->nv > 0 ? m->nv : 1, sizeof *b->vdist, "geodesic distances")))
        return -1;
    /* stamp == mark: tentative distance in vdist; settled vertices get vdist < 0
     * after output (-1 - distance), so a stale heap entry is recognised.         */
    unsigned mark = next_mark(b);
    int n = 0, len = 0;
    b->stamp[i] = mark;
    b->vdist[i] = 0.0;
    if (heap_push(b, &len, (int) i, 0.0))
        return -1;
    while (len > 0) {
        int v = b->heap[0];
        double d = b->hd[0];
        heap_pop(b, &len);
        if (b->vdist[v] < 0.0 || d > b->vdist[v])
            continue;  /* settled already, or a stale entry */
        b->vdist[v] = -1.0 - d;
        if ((size_t) v != i) {
            if (reserve(b, n))
                return -1;
            b->idx[n++] = v;
        }
        vec3 V = v3_load(m->x + 3 * v);
        for (int a = m->ring_off[v]; a < m->ring_off[v + 1]; a++) {
            int q = m->ring[a];
            double dq = d + v3_norm(v3_sub(v3_load(m->x + 3 * q), V));
            if (!(dq <= R))
                continue;
            if (b->stamp[q] == mark && (b->vdist[q] < 0.0 || b->vdist[q] <= dq))
                continue;
            b->stamp[q] = mark;
            b->vdist[q] = dq;
            if (heap_push(b, &len, q, dq))
                return -1;
        }
    }
    return n;
}
