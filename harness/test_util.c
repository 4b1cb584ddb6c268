/* test_util.c: synthetic meshes for exactness tests (see test_util.h). */
#include "test_util.h"

#include "../estimators/estimator.h"
#include "hx.h"
#include "hxtest.h"
#include "vec3.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

double tu_euler_kappa(double k1, double k2, double theta0, double phi)
{
    double c = cos(phi - theta0), s = sin(phi - theta0);
    return k1 * c * c + k2 * s * s;
}

mesh *tu_fan(int deg, const double *phi, const double *kappa, const double *s)
{
    mesh *m = mesh_alloc((size_t) deg + 1, (size_t) deg, 0);
    if (!m)
        return NULL;
    memset(m->x, 0, 3 * sizeof(double));
    for (int j = 0; j < deg; j++) {
        double sj = s ? s[j] : 1e-2, k = kappa[j];
        /* z with 2 z / (s^2 + z^2) = k, the root that vanishes with s (written without
         * cancellation): the chord curvature is exact to round-off.                 */
        double z = k * sj * sj / (1.0 + sqrt(1.0 - k * k * sj * sj));
        double *q = m->x + 3 * (j + 1);
        q[0] = sj * cos(phi[j]);
        q[1] = sj * sin(phi[j]);
        q[2] = -z;
        int *f = m->f + 3 * j;
        f[0] = 0;
        f[1] = j + 1;
        f[2] = (j + 1) % deg + 1;
    }
    HX_ASSERT(mesh_need_rings(m) == HX_OK);
    return m;
}

double *tu_normals(const mesh *m)
{
    double *n = malloc(3 * m->nv * sizeof *n);
    HX_ASSERT(n != NULL);
    for (size_t i = 0; i < m->nv; i++) {
        n[3 * i] = n[3 * i + 1] = 0.0;
        n[3 * i + 2] = 1.0;
    }
    return n;
}

mesh *tu_sphere(int level, double r)
{
    /* Icosahedron. */
    const double g = (1.0 + sqrt(5.0)) / 2.0;
    double v0[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                        {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    int f0[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                     {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                     {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    size_t nf = 20, nv = 12;
    for (int l = 0; l < level; l++) {
        nf *= 4;
        nv = nv + nf * 3 / 8; /* V = F/2 + 2 */
    }
    nv = nf / 2 + 2;
    mesh *m = mesh_alloc(nv, nf, 0);
    HX_ASSERT(m != NULL);
    memcpy(m->x, v0, sizeof v0);
    memcpy(m->f, f0, sizeof f0);
    size_t cv = 12, cf = 20;
    /* Midpoint subdivision; edge midpoints found by a map from (min, max) kept in a
     * simple open-addressing table.                                                */
    for (int l = 0; l < level; l++) {
        size_t cap = 8 * cf + 16;
        long *keys = malloc(cap * sizeof *keys);
        int *vals = malloc(cap * sizeof *vals);
        HX_ASSERT(keys && vals);
        for (size_t k = 0; k < cap; k++)
            keys[k] = -1;
        int *nfaces = malloc(4 * cf * 3 * sizeof *nfaces);
        HX_ASSERT(nfaces != NULL);
        for (size_t t = 0; t < cf; t++) {
            int *ft = m->f + 3 * t, mid[3];
            for (int c = 0; c < 3; c++) {
                int a = ft[c], b = ft[(c + 1) % 3];
                long key = (long) (a < b ? a : b) * 1000003L + (a < b ? b : a);
                size_t hsh = (size_t) key % cap;
                while (keys[hsh] != -1 && keys[hsh] != key)
                    hsh = (hsh + 1) % cap;
                if (keys[hsh] == -1) {
                    keys[hsh] = key;
                    vals[hsh] = (int) cv;
                    for (int d = 0; d < 3; d++)
                        m->x[3 * cv + d] = 0.5 * (m->x[3 * a + d] + m->x[3 * b + d]);
                    cv++;
                }
                mid[c] = vals[hsh];
            }
            int quad[4][3] = {{ft[0], mid[0], mid[2]}, {ft[1], mid[1], mid[0]}, {ft[2], mid[2], mid[1]},
                              {mid[0], mid[1], mid[2]}};
            memcpy(nfaces + 12 * t, quad, sizeof quad);
        }
        cf *= 4;
        memcpy(m->f, nfaces, cf * 3 * sizeof(int));
        free(nfaces);
        free(keys);
        free(vals);
    }
    HX_ASSERT(cv == nv && cf == nf);
    for (size_t i = 0; i < nv; i++) {
        vec3 p = v3_scale(v3_unit(v3_load(m->x + 3 * i)), r);
        v3_store(m->x + 3 * i, p);
    }
    HX_ASSERT(mesh_need_rings(m) == HX_OK);
    return m;
}

void tu_rigid(mesh *m, double s, double a, double b, double c, const double t[3])
{
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    double R[3][3] = {{ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc},
                      {sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc},
                      {-sb, cb * sc, cb * cc}};
    for (size_t i = 0; i < m->nv; i++) {
        double *p = m->x + 3 * i, q[3];
        for (int r = 0; r < 3; r++)
            q[r] = s * (R[r][0] * p[0] + R[r][1] * p[1] + R[r][2] * p[2]) + t[r];
        memcpy(p, q, sizeof q);
    }
}

double *tu_run(const char *name, const mesh *m, const double *normals, double fill)
{
    const estimator *e = est_find(name);
    if (!e) {
        hxt_fail_msg(__FILE__, __LINE__, name);
        return NULL;
    }
    size_t w = e->kind == EST_NORMAL ? 3 : 1;
    double *a = malloc(w * m->nv * sizeof *a);
    HX_ASSERT(a != NULL);
    for (size_t i = 0; i < w * m->nv; i++)
        a[i] = fill;
    est_out o;
    memset(&o, 0, sizeof o);
    if (e->kind == EST_NORMAL)
        o.n = a;
    else if (e->kind == EST_MEAN)
        o.H = a;
    else
        o.K = a;
    CHECK(est_compute_default(e, m, e->needs_normal ? normals : NULL, &o) == HX_OK);
    return a;
}

void tu_put_file(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    HX_ASSERT(fp);
    HX_ASSERT(fwrite(data, 1, n, fp) == n);
    HX_ASSERT(fclose(fp) == 0);
}

int tu_same_bits(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    uint64_t x, y;
    memcpy(&x, &a, sizeof x);
    memcpy(&y, &b, sizeof y);
    return x == y;
}
