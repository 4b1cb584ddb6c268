/* mask.c: vertex masks from the estimators' declared supports (mask.h).
 *
 * Rings.  Let d(v) be the hop distance from v to the nearest vertex outside a set
 * (the interior vertices, or the vertices where a required mask is 1).  The k-ring
 * of v (the vertices within k edges) is a closed disk when every vertex within
 * k - 1 edges of v is interior (their one-rings are closed fans, so the k-ring's
 * faces close up around v), i.e. when d_interior(v) >= k.  A required mask req
 * (a normal source's) must be 1 at every vertex within k edges of v, i.e.
 * d_req(v) >= k + 1.  Since d is 1-Lipschitz along edges and attains d(v) - j at
 * hop j on a shortest path to the excluded set, a k'-ring source under a k-ring
 * estimator gives exactly d_interior(v) >= k + k'.  d comes from one multi-source
 * breadth-first search: the vertices with an excluded neighbour get 1 (found from
 * their own rings, which are complete, so a non-manifold excluded vertex with an
 * empty ring still counts), then the search runs through rings of included
 * vertices only.  O(n + ring entries).
 *
 * Balls.  The support of radius r at v is every vertex w with
 * |x_w - x_v| <= R(v) = r l(v), l(v) = the mean length of v's one-ring edges.  It
 * is complete when v is interior and no excluded vertex (non-interior, or with
 * req[w] == 0) lies in the ball.  The excluded vertices go into a spatial hash
 * (cells of side the mean R over interior vertices, hashed into a table of twice
 * as many buckets as points, filled by a counting sort: two flat arrays); a query
 * scans the buckets of the cells the ball's bounding box overlaps, clamped to the
 * excluded set's bounding box, and stops at the first hit.  Near O(n) when R
 * varies little across the mesh.                                                 */
#include "mask.h"

#include "hx.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void mask_interior(const mesh *m, unsigned char *mask)
{
    for (size_t v = 0; v < m->nv; v++)
        mask[v] = m->vflag[v] == 0;
}

void mask_and(unsigned char *mask, const unsigned char *other, size_t nv)
{
    for (size_t v = 0; v < nv; v++)
        mask[v] = mask[v] && other[v];
}

void mask_and_finite(unsigned char *mask, const double *val, size_t stride, size_t nv)
{
    if (!val)
        return;
    for (size_t v = 0; v < nv; v++)
        mask[v] = mask[v] && isfinite(val[v * stride]);
}

size_t mask_count(const unsigned char *mask, size_t nv)
{
    size_t c = 0;
    for (size_t v = 0; v < nv; v++)
        c += mask[v] != 0;
    return c;
}

int mask_hops(const mesh *m, const unsigned char *mask, int cap, int *hops)
{
    HX_ASSERT(m->ring_off && cap >= 1);
    size_t nv = m->nv;
    int *queue = hx_alloc(nv ? nv : 1, sizeof *queue, "mask: search queue");
    if (!queue)
        return HX_ENOMEM;
    size_t head = 0, tail = 0;
    /* -1: not reached yet. */
    for (size_t v = 0; v < nv; v++)
        hops[v] = mask[v] ? -1 : 0;
    for (size_t v = 0; v < nv; v++) {
        if (hops[v] != 0) {
            for (int j = m->ring_off[v]; j < m->ring_off[v + 1]; j++)
                if (!mask[m->ring[j]]) {
                    hops[v] = 1;
                    if (cap > 1)
                        queue[tail++] = (int) v;
                    break;
                }
        }
    }
    while (head < tail) {
        int v = queue[head++];
        int next = hops[v] + 1;
        for (int j = m->ring_off[v]; j < m->ring_off[v + 1]; j++) {
            int w = m->ring[j];
            if (hops[w] == -1) {
                hops[w] = next;
                if (next < cap)
                    queue[tail++] = w;
            }
        }
    }
    for (size_t v = 0; v < nv; v++)
        if (hops[v] < 0 || hops[v] > cap)
            hops[v] = cap;
    free(queue);
    return HX_OK;
}

/* ---- rings ------------------------------------------------------------------- */

static int support_rings(const mesh *m, int k, const unsigned char *req, unsigned char *mask)
{
    size_t nv = m->nv;
    int *hops = hx_alloc(nv ? nv : 1, sizeof *hops, "mask: hop distances");
    if (!hops)
        return HX_ENOMEM;
    mask_interior(m, mask);
    int rc = mask_hops(m, mask, k, hops);
    if (rc == HX_OK) {
        for (size_t v = 0; v < nv; v++)
            mask[v] = hops[v] >= k;
        if (req) {
            rc = mask_hops(m, req, k + 1, hops);
            if (rc == HX_OK)
                for (size_t v = 0; v < nv; v++)
                    mask[v] = mask[v] && hops[v] >= k + 1;
        }
    }
    free(hops);
    return rc;
}

/* ---- balls ------------------------------------------------------------------- */

static uint64_t cell_hash(int64_t i, int64_t j, int64_t k)
{
    uint64_t h = (uint64_t) i * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t) j * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= (uint64_t) k * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return h ^ (h >> 29);
}

/* Mean length of v's one-ring edges (NaN for an empty ring). */
static double ring_mean_edge(const mesh *m, size_t v)
{
    int a = m->ring_off[v], b = m->ring_off[v + 1];
    if (b <= a)
        return NAN;
    const double *p = m->x + 3 * v;
    double s = 0.0;
    for (int j = a; j < b; j++) {
        const double *q = m->x + 3 * m->ring[j];
        s += sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) +
                  (q[2] - p[2]) * (q[2] - p[2]));
    }
    return s / (b - a);
}

static int support_ball(const mesh *m, double r, const unsigned char *req, unsigned char *mask)
{
    size_t nv = m->nv;
    HX_ASSERT(r > 0.0);
    /* The excluded vertices with finite positions (a non-finite position is within
     * no distance of anything) and their bounding box. */
    size_t nz = 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double rsum = 0.0;
    size_t rcount = 0;
    for (size_t v = 0; v < nv; v++) {
        const double *x = m->x + 3 * v;
        int finite = isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]);
        if (m->vflag[v] != 0 || (req && !req[v])) {
            if (finite) {
                nz++;
                for (int c = 0; c < 3; c++) {
                    lo[c] = fmin(lo[c], x[c]);
                    hi[c] = fmax(hi[c], x[c]);
                }
            }
        } else {
            double R = r * ring_mean_edge(m, v);
            if (isfinite(R) && finite) {
                rsum += R;
                rcount++;
            }
        }
    }
    mask_interior(m, mask);
    if (nz == 0 || rcount == 0) {
        for (size_t v = 0; v < nv; v++)
            if (mask[v]) {
                const double *x = m->x + 3 * v;
                double R = r * ring_mean_edge(m, v);
                mask[v] = isfinite(R) && isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) &&
                          !(req && !req[v]);
            }
        return HX_OK;
    }
    double cs = rsum / (double) rcount;
    int64_t ncell[3];
    for (int c = 0; c < 3; c++) {
        double span = (hi[c] - lo[c]) / cs;
        /* Very coarse cells for an absurdly spread set keep the indices bounded. */
        if (!(span < 1e6))
            cs = fmax(cs, (hi[c] - lo[c]) / 1e6);
    }
    for (int c = 0; c < 3; c++)
        ncell[c] = (int64_t) floor((hi[c] - lo[c]) / cs) + 1;
    size_t nb = 1;
    while (nb < 2 * nz)
        nb <<= 1;
    size_t *start = hx_alloc(nb + 1, sizeof *start, "mask: hash buckets");
    int *item = hx_alloc(nz, sizeof *item, "mask: hash items");
    if (!start || !item) {
        free(start);
        free(item);
        return HX_ENOMEM;
    }
    memset(start, 0, (nb + 1) * sizeof *start);
#define CELL_OF(x, c) ((int64_t) floor(((x)[c] - lo[c]) / cs))
#define IS_Z(v)                                                                              \
    ((m->vflag[v] != 0 || (req && !req[v])) && isfinite(m->x[3 * (v)]) &&                   \
     isfinite(m->x[3 * (v) + 1]) && isfinite(m->x[3 * (v) + 2]))
    for (size_t v = 0; v < nv; v++)
        if (IS_Z(v)) {
            const double *x = m->x + 3 * v;
            start[(cell_hash(CELL_OF(x, 0), CELL_OF(x, 1), CELL_OF(x, 2)) & (nb - 1)) + 1]++;
        }
    for (size_t b = 0; b < nb; b++)
        start[b + 1] += start[b];
    /* Fill with a moving cursor per bucket (start[b] advances, then is restored). */
    for (size_t v = 0; v < nv; v++)
        if (IS_Z(v)) {
            const double *x = m->x + 3 * v;
            size_t b = cell_hash(CELL_OF(x, 0), CELL_OF(x, 1), CELL_OF(x, 2)) & (nb - 1);
            item[start[b]++] = (int) v;
        }
    for (size_t b = nb; b > 0; b--)
        start[b] = start[b - 1];
    start[0] = 0;
#undef IS_Z

#pragma omp parallel for schedule(static)
    for (long lv = 0; lv < (long) nv; lv++) {
        size_t v = (size_t) lv;
        if (!mask[v])
            continue;
        if (req && !req[v]) {
            mask[v] = 0;
            continue;
        }
        const double *x = m->x + 3 * v;
        double R = r * ring_mean_edge(m, v);
        if (!(isfinite(R) && isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]))) {
            mask[v] = 0;
            continue;
        }
        int64_t a[3], b[3];
        int empty = 0;
        for (int c = 0; c < 3; c++) {
            double xa = (x[c] - R - lo[c]) / cs, xb = (x[c] + R - lo[c]) / cs;
            a[c] = xa < 0.0 ? 0 : (int64_t) floor(xa);
            b[c] = xb >= (double) ncell[c] ? ncell[c] - 1 : (int64_t) floor(xb);
            empty |= a[c] > b[c];
        }
        int hit = 0;
        double R2 = R * R;
        for (int64_t i = a[0]; !empty && !hit && i <= b[0]; i++)
            for (int64_t j = a[1]; !hit && j <= b[1]; j++)
                for (int64_t k = a[2]; !hit && k <= b[2]; k++) {
                    size_t bk = cell_hash(i, j, k) & (nb - 1);
                    for (size_t t = start[bk]; t < start[bk + 1]; t++) {
                        const double *y = m->x + 3 * (size_t) item[t];
                        double d2 = (y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) +
                                    (y[2] - x[2]) * (y[2] - x[2]);
                        if (d2 <= R2) {
                            hit = 1;
                            break;
                        }
                    }
                }
        mask[v] = !hit;
    }
#undef CELL_OF
    free(start);
    free(item);
    return HX_OK;
}

/* ---- entry points ------------------------------------------------------------- */

int mask_support(const mesh *m, const est_support *sup, const unsigned char *req,
                 unsigned char *mask)
{
    HX_ASSERT(m->ring_off && mask != req);
    if (sup->kind == EST_SUPPORT_RADIUS) {
        if (!(sup->size > 0.0 && isfinite(sup->size)))
            HX_ERROR(HX_EINVAL, "mask: support radius %g out of range; valid: r > 0", sup->size);
        return support_ball(m, sup->size, req, mask);
    }
    double k = sup->size;
    if (!(k >= 1.0 && k <= 1e6 && k == floor(k)))
        HX_ERROR(HX_EINVAL, "mask: support of %g rings out of range; valid: an integer k >= 1", k);
    return support_rings(m, (int) k, req, mask);
}

int mask_complete_est(const mesh *m, const estimator *e, const double *par, unsigned char *mask)
{
    est_support sup;
    est_support_of(e, par, &sup);
    return mask_support(m, &sup, NULL, mask);
}

int mask_complete(const mesh *m, const est_spec *s, unsigned char *mask)
{
    if (!s->normal)
        return mask_complete_est(m, s->e, s->par, mask);
    unsigned char *src = hx_alloc(m->nv ? m->nv : 1, 1, "mask: normal source mask");
    if (!src)
        return HX_ENOMEM;
    int rc = mask_complete_est(m, s->normal, s->npar, src);
    if (rc == HX_OK) {
        est_support sup;
        est_support_of(s->e, s->par, &sup);
        rc = mask_support(m, &sup, src, mask);
    }
    free(src);
    return rc;
}
