/* test_mask.c: vertex masks from declared supports (group mask).
 *
 * Facts checked, each exactly (integer counts and per-vertex equality):
 *  - on an nu x nv grid with boundary (expgraph, regular, main diagonals) the hop
 *    distance to the boundary of vertex (i, j) is min(i, j, nu-1-i, nv-1-j) (a
 *    diagonal step changes i and j by one each, so no path is shorter), so the
 *    k-ring complete set is that distance >= k: (nu-2k)(nv-2k) vertices; the
 *    one-ring complete set is the interior;
 *  - a spec with a normal source composes: tangent@jet3 (1 ring over a 2-ring
 *    source) is complete exactly at distance >= 3, tangent@exact at >= 1;
 *  - on a closed torus grid every vertex is complete for any k;
 *  - on a Delaunay mesh (irregular, boundary) mask_hops equals the hop distance
 *    by Bellman-Ford relaxation over the face edges;
 *  - a radius support on a perturbed grid equals the brute-force O(n^2) test, alone
 *    and composed with a ring mask as the required source mask;
 *  - mask_and / mask_and_finite / mask_count on a hand-made case.                 */
#include "hxtest.h"
#include "mask.h"
#include "samp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static mesh *grid(const char *surf, int nu, int nv, double rho)
{
    const surface *s = surf_find(surf);
    double par[SURF_MAXPAR];
    HX_ASSERT(s && surf_params(s, NULL, par) == HX_OK);
    samp_opts o = {.nu = nu, .nv = nv, .rho = rho, .seed = 7};
    o.p[0] = SAMP_DIAG_MAIN;
    mesh *m = NULL;
    samp_info info;
    if (samp_grid_mesh(s, par, &o, &m, &info) != HX_OK)
        return NULL;
    HX_ASSERT(info.grid_rows == nu && m->nv == (size_t) nu * nv);
    return m;
}

static int min4(int a, int b, int c, int d)
{
    int x = a < b ? a : b, y = c < d ? c : d;
    return x < y ? x : y;
}

/* Every vertex of the nu x nv grid: mask[v] == (distance >= k). */
static int grid_matches(const unsigned char *mask, int nu, int nv, int k)
{
    int bad = 0;
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nu; i++)
            bad += mask[(size_t) j * nu + i] != (min4(i, j, nu - 1 - i, nv - 1 - j) >= k);
    return bad;
}

static void spec_mask(const mesh *m, const char *text, unsigned char *mask)
{
    est_spec s;
    HX_ASSERT(est_spec_parse(text, "exact", &s) == HX_OK);
    HX_ASSERT(mask_complete(m, &s, mask) == HX_OK);
}

static void test_rings_grid(void)
{
    int nu = 23, nv = 17;
    mesh *m = grid("expgraph", nu, nv, 0.0);
    CHECK(m != NULL);
    if (!m)
        return;
    size_t nvx = m->nv;
    unsigned char *mask = malloc(nvx), *in = malloc(nvx);
    HX_ASSERT(mask && in);
    mask_interior(m, in);
    CHECK(mask_count(in, nvx) == (size_t) (nu - 2) * (nv - 2));
    /* one-ring estimators: complete == interior */
    spec_mask(m, "cotan_mixed", mask);
    CHECK(memcmp(mask, in, nvx) == 0);
    CHECK(grid_matches(mask, nu, nv, 1) == 0);
    spec_mask(m, "tangent@exact", mask);
    CHECK(memcmp(mask, in, nvx) == 0);
    /* two-ring fit: distance >= 2 */
    spec_mask(m, "jet3", mask);
    CHECK(mask_count(mask, nvx) == (size_t) (nu - 4) * (nv - 4));
    CHECK(grid_matches(mask, nu, nv, 2) == 0);
    /* composition: one ring over a two-ring source: distance >= 3 */
    spec_mask(m, "tangent@jet3", mask);
    CHECK(mask_count(mask, nvx) == (size_t) (nu - 6) * (nv - 6));
    CHECK(grid_matches(mask, nu, nv, 3) == 0);
    /* k rings directly, k = 1 .. 8 (8 leaves 23-16 = 7 by 17-16 = 1) */
    for (int k = 1; k <= 8; k++) {
        est_support sup = {EST_SUPPORT_RINGS, k};
        CHECK(mask_support(m, &sup, NULL, mask) == HX_OK);
        CHECK(mask_count(mask, nvx) == (size_t) (nu - 2 * k) * (nv - 2 * k));
        CHECK(grid_matches(mask, nu, nv, k) == 0);
        /* k rings over a k'-ring requirement: distance >= k + k' */
        est_support one = {EST_SUPPORT_RINGS, 2};
        unsigned char *req = malloc(nvx);
        HX_ASSERT(req);
        CHECK(mask_support(m, &one, NULL, req) == HX_OK);
        if (k <= 6) {
            CHECK(mask_support(m, &sup, req, mask) == HX_OK);
            CHECK(grid_matches(mask, nu, nv, k + 2) == 0);
        }
        free(req);
    }
    /* hop distances themselves */
    int *hops = malloc(nvx * sizeof *hops);
    HX_ASSERT(hops);
    CHECK(mask_hops(m, in, 100, hops) == HX_OK);
    int bad = 0;
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nu; i++)
            bad += hops[(size_t) j * nu + i] != min4(i, j, nu - 1 - i, nv - 1 - j);
    CHECK(bad == 0);
    /* bad supports are refused */
    int q = hx_set_quiet(1);
    est_support zero = {EST_SUPPORT_RINGS, 0}, half = {EST_SUPPORT_RINGS, 1.5},
                neg = {EST_SUPPORT_RADIUS, -1.0};
    CHECK(mask_support(m, &zero, NULL, mask) == HX_EINVAL);
    CHECK(mask_support(m, &half, NULL, mask) == HX_EINVAL);
    CHECK(mask_support(m, &neg, NULL, mask) == HX_EINVAL);
    hx_set_quiet(q);
    free(hops);
    free(mask);
    free(in);
    mesh_free(m);
}

static void test_closed(void)
{
    mesh *m = grid("torus", 20, 14, 0.0);
    CHECK(m != NULL);
    if (!m)
        return;
    unsigned char *mask = malloc(m->nv);
    HX_ASSERT(mask);
    const char *specs[] = {"cotan_mixed", "jet3", "tangent@jet3", "quadric"};
    for (int k = 0; k < 4; k++) {
        spec_mask(m, specs[k], mask);
        CHECK(mask_count(mask, m->nv) == m->nv);
    }
    est_support sup = {EST_SUPPORT_RINGS, 50}, ball = {EST_SUPPORT_RADIUS, 30.0};
    CHECK(mask_support(m, &sup, NULL, mask) == HX_OK);
    CHECK(mask_count(mask, m->nv) == m->nv);
    CHECK(mask_support(m, &ball, NULL, mask) == HX_OK);
    CHECK(mask_count(mask, m->nv) == m->nv);
    int *hops = malloc(m->nv * sizeof *hops);
    HX_ASSERT(hops);
    mask_interior(m, mask);
    CHECK(mask_hops(m, mask, 9, hops) == HX_OK);
    int bad = 0;
    for (size_t v = 0; v < m->nv; v++)
        bad += hops[v] != 9;
    CHECK(bad == 0);
    free(hops);
    free(mask);
    mesh_free(m);
}

/* Hop distances to the vertices with mask 0 by relaxation over face edges. */
static void relax_hops(const mesh *m, const unsigned char *mask, int cap, int *d)
{
    for (size_t v = 0; v < m->nv; v++)
        d[v] = mask[v] ? cap : 0;
    for (int changed = 1; changed;) {
        changed = 0;
        for (size_t f = 0; f < m->nf; f++)
            for (int e = 0; e < 3; e++) {
                int a = m->f[3 * f + e], b = m->f[3 * f + (e + 1) % 3];
                if (d[a] + 1 < d[b]) {
                    d[b] = d[a] + 1;
                    changed = 1;
                }
                if (d[b] + 1 < d[a]) {
                    d[a] = d[b] + 1;
                    changed = 1;
                }
            }
    }
}

static void test_irregular(void)
{
    const surface *s = surf_find("expgraph");
    const sampler *sm = samp_find("delaunay");
    CHECK(s && sm);
    if (!s || !sm)
        return;
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_opts o = {.h = 0.06, .seed = 3};
    samp_defaults(sm, &o);
    mesh *m = NULL;
    CHECK(samp_mesh(sm, s, par, &o, NULL, &m, NULL) == HX_OK);
    if (!m)
        return;
    size_t n = m->nv;
    unsigned char *in = malloc(n), *mask = malloc(n);
    int *h = malloc(n * sizeof *h), *d = malloc(n * sizeof *d);
    HX_ASSERT(in && mask && h && d);
    mask_interior(m, in);
    CHECK(mask_hops(m, in, 1000, h) == HX_OK);
    relax_hops(m, in, 1000, d);
    CHECK(memcmp(h, d, n * sizeof *h) == 0);
    int maxd = 0;
    for (size_t v = 0; v < n; v++)
        maxd = d[v] > maxd ? d[v] : maxd;
    CHECK(maxd >= 5);
    /* 2-ring spec on the irregular mesh: exactly hop distance >= 2; tangent@jet3 >= 3 */
    spec_mask(m, "jet3", mask);
    int bad = 0;
    for (size_t v = 0; v < n; v++)
        bad += mask[v] != (d[v] >= 2);
    CHECK(bad == 0);
    spec_mask(m, "tangent@jet3", mask);
    bad = 0;
    for (size_t v = 0; v < n; v++)
        bad += mask[v] != (d[v] >= 3);
    CHECK(bad == 0);
    free(in);
    free(mask);
    free(h);
    free(d);
    mesh_free(m);
}

/* Brute force: v interior, req[w] (if req) at every w within r l(v), and no
 * non-interior w within r l(v). */
static void brute_ball(const mesh *m, double r, const unsigned char *req, unsigned char *mask)
{
    for (size_t v = 0; v < m->nv; v++) {
        mask[v] = 0;
        if (m->vflag[v] != 0)
            continue;
        const double *x = m->x + 3 * v;
        double l = 0.0;
        int a = m->ring_off[v], b = m->ring_off[v + 1];
        for (int j = a; j < b; j++) {
            const double *y = m->x + 3 * m->ring[j];
            l += sqrt((y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) +
                      (y[2] - x[2]) * (y[2] - x[2]));
        }
        double R = r * l / (b - a);
        int ok = 1;
        for (size_t w = 0; w < m->nv && ok; w++) {
            const double *y = m->x + 3 * w;
            double d2 = (y[0] - x[0]) * (y[0] - x[0]) + (y[1] - x[1]) * (y[1] - x[1]) +
                        (y[2] - x[2]) * (y[2] - x[2]);
            if (d2 <= R * R && (m->vflag[w] != 0 || (req && !req[w])))
                ok = 0;
        }
        mask[v] = (unsigned char) ok;
    }
}

static void test_ball(void)
{
    mesh *m = grid("enneper", 41, 37, 0.3);
    CHECK(m != NULL);
    if (!m)
        return;
    size_t n = m->nv;
    unsigned char *a = malloc(n), *b = malloc(n), *req = malloc(n);
    HX_ASSERT(a && b && req);
    const double radii[] = {0.5, 1.0, 2.5, 4.0, 7.5};
    for (int k = 0; k < 5; k++) {
        est_support sup = {EST_SUPPORT_RADIUS, radii[k]};
        CHECK(mask_support(m, &sup, NULL, a) == HX_OK);
        brute_ball(m, radii[k], NULL, b);
        CHECK(memcmp(a, b, n) == 0);
        /* strictly inside the interior, and shrinking as r grows */
        size_t c = mask_count(a, n);
        CHECK(c > 0 && c < mesh_interior_count(m));
        /* composed with a 3-ring source mask */
        est_support three = {EST_SUPPORT_RINGS, 3};
        CHECK(mask_support(m, &three, NULL, req) == HX_OK);
        CHECK(mask_support(m, &sup, req, a) == HX_OK);
        brute_ball(m, radii[k], req, b);
        CHECK(memcmp(a, b, n) == 0);
        /* two rings over a ball source, against the definition: the 2-ring mask
         * and req = 1 at v and at every vertex within 2 edges of v */
        unsigned char *ring = malloc(n), *own = malloc(n);
        HX_ASSERT(ring && own);
        est_support two = {EST_SUPPORT_RINGS, 2};
        CHECK(mask_support(m, &sup, NULL, req) == HX_OK);
        CHECK(mask_support(m, &two, req, ring) == HX_OK);
        CHECK(mask_support(m, &two, NULL, own) == HX_OK);
        int bad = 0;
        size_t kept = 0;
        for (size_t v = 0; v < n; v++) {
            int ok = own[v] && req[v];
            for (int j = m->ring_off[v]; ok && j < m->ring_off[v + 1]; j++) {
                int w = m->ring[j];
                ok = req[w];
                for (int i = m->ring_off[w]; ok && i < m->ring_off[w + 1]; i++)
                    ok = req[m->ring[i]];
            }
            bad += ring[v] != ok;
            kept += ring[v];
        }
        CHECK(bad == 0);
        CHECK(kept > 0);
        free(ring);
        free(own);
    }
    /* radius 7.5 keeps fewer vertices than 1.0 */
    est_support s1 = {EST_SUPPORT_RADIUS, 1.0}, s7 = {EST_SUPPORT_RADIUS, 7.5};
    CHECK(mask_support(m, &s1, NULL, a) == HX_OK);
    CHECK(mask_support(m, &s7, NULL, b) == HX_OK);
    CHECK(mask_count(b, n) < mask_count(a, n));
    free(a);
    free(b);
    free(req);
    mesh_free(m);
}

static void test_and(void)
{
    unsigned char a[6] = {1, 1, 1, 0, 1, 1}, b[6] = {1, 0, 1, 1, 1, 1};
    double val[12] = {1, 0, 2, 0, NAN, 0, 4, 0, INFINITY, 0, 6, 0};
    mask_and(a, b, 6);
    CHECK(a[0] == 1 && a[1] == 0 && a[2] == 1 && a[3] == 0 && a[4] == 1 && a[5] == 1);
    mask_and_finite(a, val, 2, 6);
    CHECK(a[0] == 1 && a[1] == 0 && a[2] == 0 && a[3] == 0 && a[4] == 0 && a[5] == 1);
    CHECK(mask_count(a, 6) == 2);
    mask_and_finite(a, NULL, 1, 6);
    CHECK(mask_count(a, 6) == 2);
}

void test_mask(void)
{
    test_rings_grid();
    test_closed();
    test_irregular();
    test_ball();
    test_and();
}
