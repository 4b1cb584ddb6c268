/* test_estimators.c: one battery over the whole estimator registry (GSL rng/test.c
 * style): names, the normal contract, sanity on a sphere, invariance under rigid
 * motion, scaling (H ~ 1/s, K ~ 1/s^2), and NaN (never a crash, never a silent
 * zero) at vertices where a method is undefined.  A new estimator is tested the
 * moment its list.h line exists.                                                  */
#include "estimator.h"

#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../surfaces/surface.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    est_out o;
    int ok;
} result;

static void result_free(result *r)
{
    est_out_free(&r->o);
    r->ok = 0;
}

/* Run e on m; normals passed only when the estimator declares it needs them. */
static result run(const estimator *e, const mesh *m, const double *normals)
{
    result r;
    memset(&r, 0, sizeof r);
    HX_ASSERT(est_out_alloc(e->kind, m->nv, &r.o) == HX_OK);
    r.ok = est_compute_default(e, m, e->needs_normal ? normals : NULL, &r.o) == HX_OK;
    return r;
}

/* The scalar outputs of a result, as a list of (array, scale exponent). */
static int scalars(const estimator *e, const result *r, const double **arr, int *power)
{
    int n = 0;
    if (r->o.H) { arr[n] = r->o.H; power[n++] = 1; }
    if (r->o.K) { arr[n] = r->o.K; power[n++] = 2; }
    if (r->o.k1) { arr[n] = r->o.k1; power[n++] = 1; }
    if (r->o.k2) { arr[n] = r->o.k2; power[n++] = 1; }
    (void) e;
    return n;
}

static void test_names(void)
{
    int n = 0;
    for (const estimator *const *p = est_registry; *p; p++, n++) {
        const estimator *e = *p;
        int valid = e->name && *e->name && e->compute && e->description && *e->description;
        for (const char *c = e->name; valid && *c; c++)
            valid = (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_';
        CHECK(valid);
        CHECK(est_find(e->name) == e);
        for (const estimator *const *q = est_registry; *q != e; q++)
            CHECK(strcmp((*q)->name, e->name) != 0);
        CHECK(e->kind != EST_NORMAL || !e->needs_normal);
    }
    CHECK(n >= 3);
    CHECK(est_find("no_such_estimator") == NULL);
}

/* Unit-ish sphere: every estimator finite at >= 99% of vertices and roughly right. */
static void test_sphere(void)
{
    double r = 1.7;
    mesh *m = tu_sphere(3, r);
    double *n = malloc(3 * m->nv * sizeof *n);
    for (size_t i = 0; i < m->nv; i++)
        v3_store(n + 3 * i, v3_unit(v3_load(m->x + 3 * i)));
    for (const estimator *const *p = est_registry; *p; p++) {
        const estimator *e = *p;
        result res = run(e, m, n);
        CHECK(res.ok);
        size_t finite = 0, bad = 0;
        for (size_t i = 0; i < m->nv; i++) {
            int fin = 1, close = 1;
            if (res.o.n) {
                fin &= isfinite(res.o.n[3 * i]);
                close &= v3_dot(v3_load(res.o.n + 3 * i), v3_load(n + 3 * i)) > cos(0.05);
            }
            if (res.o.H) {
                fin &= isfinite(res.o.H[i]);
                close &= fabs(res.o.H[i] - 1.0 / r) < 0.1 / r;
            }
            if (res.o.K) {
                fin &= isfinite(res.o.K[i]);
                close &= fabs(res.o.K[i] - 1.0 / (r * r)) < 0.3 / (r * r);
            }
            if (res.o.k1) {
                fin &= isfinite(res.o.k1[i]) && isfinite(res.o.k2[i]);
                close &= res.o.k1[i] >= res.o.k2[i] && fabs(res.o.k1[i] - 1.0 / r) < 0.3 / r &&
                         fabs(res.o.k2[i] - 1.0 / r) < 0.3 / r;
                close &= fabs(v3_norm(v3_load(res.o.d1 + 3 * i)) - 1.0) < 1e-9;
            }
            finite += fin;
            bad += fin && !close;
        }
        if (finite < 0.99 * m->nv || bad > m->nv / 100) {
            char msg[256];
            snprintf(msg, sizeof msg, "%s on a sphere: %zu of %zu finite, %zu far from the truth",
                     e->name, finite, m->nv, bad);
            hxt_fail_msg(__FILE__, __LINE__, msg);
        } else
            CHECK(1);
        result_free(&res);
    }
    free(n);
    mesh_free(m);
}

/* Rigid motion changes nothing; uniform scaling by s scales H by 1/s, K by 1/s^2. */
static void test_invariance(void)
{
    const surface *s = surf_find("expgraph");
    double par[SURF_MAXPAR];
    surf_params(s, NULL, par);
    samp_opts o = {.h = 0.1, .rho = 0.3, .seed = 11};
    mesh *m, *mm;
    samp_grid_mesh(s, par, &o, &m, NULL);
    samp_grid_mesh(s, par, &o, &mm, NULL);
    double *n = malloc(3 * m->nv * sizeof *n), *nm = malloc(3 * m->nv * sizeof *nm);
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(n + 3 * i, p.n, sizeof p.n);
    }
    const double sc = 2.5, t[3] = {0.3, -1.2, 4.0}, zero[3] = {0, 0, 0};
    const double ang[3] = {0.7, -0.4, 1.9};
    tu_rigid(mm, sc, ang[0], ang[1], ang[2], t);
    /* Rotate the normals the same way (as points, with no scale or translation). */
    mesh *nmesh = mesh_alloc(m->nv, 0, 0);
    memcpy(nmesh->x, n, 3 * m->nv * sizeof *n);
    tu_rigid(nmesh, 1.0, ang[0], ang[1], ang[2], zero);
    memcpy(nm, nmesh->x, 3 * m->nv * sizeof *n);
    mesh *d1rot = mesh_alloc(m->nv, 0, 0);
    for (const estimator *const *p = est_registry; *p; p++) {
        const estimator *e = *p;
        result a = run(e, m, n), b = run(e, mm, nm);
        const double *aa[4], *bb[4];
        int pw[4], pw2[4];
        int na = scalars(e, &a, aa, pw);
        scalars(e, &b, bb, pw2);
        double worst = 0.0, scale = 0.0;
        size_t mismatch_nan = 0;
        for (size_t i = 0; i < m->nv; i++) {
            if (m->vflag[i] != 0)
                continue;
            for (int q = 0; q < na; q++) {
                double want = aa[q][i] / pow(sc, pw[q]), got = bb[q][i];
                if (isfinite(want) != isfinite(got)) {
                    mismatch_nan++;
                    continue;
                }
                if (!isfinite(want))
                    continue;
                scale = fmax(scale, fabs(want));
                worst = fmax(worst, fabs(got - want) / (1.0 + fabs(want)));
            }
        }
        double dworst = 0.0;
        if (a.o.n || a.o.d1) {
            const double *va = a.o.n ? a.o.n : a.o.d1, *vb = b.o.n ? b.o.n : b.o.d1;
            memcpy(d1rot->x, va, 3 * m->nv * sizeof(double));
            tu_rigid(d1rot, 1.0, ang[0], ang[1], ang[2], zero);
            for (size_t i = 0; i < m->nv; i++) {
                if (m->vflag[i] != 0 || !isfinite(d1rot->x[3 * i]) || !isfinite(vb[3 * i]))
                    continue;
                /* Near-umbilic vertices may swap directions; skip where k1 ~ k2. */
                if (a.o.k1 && fabs(a.o.k1[i] - a.o.k2[i]) < 1e-3)
                    continue;
                double c = fabs(v3_dot(v3_load(d1rot->x + 3 * i), v3_load(vb + 3 * i)));
                dworst = fmax(dworst, 1.0 - fmin(c, 1.0));
            }
        }
        if (worst > 1e-7 || mismatch_nan > 0 || dworst > 1e-8) {
            char msg[256];
            snprintf(msg, sizeof msg, "%s not invariant under rigid motion + scaling: rel err %.3g, "
                     "NaN mismatches %zu, direction 1-cos %.3g", e->name, worst, mismatch_nan, dworst);
            hxt_fail_msg(__FILE__, __LINE__, msg);
        } else
            CHECK(1);
        result_free(&a);
        result_free(&b);
    }
    mesh_free(d1rot);
    mesh_free(nmesh);
    free(n);
    free(nm);
    mesh_free(m);
    mesh_free(mm);
}

/* Undefined vertices get NaN: an isolated vertex, and nothing crashes on a mesh
 * with a boundary, a zero-area triangle and a valence-3 vertex.                  */
static void test_undefined(void)
{
    /* Hexagon fan (interior vertex 0) + a degenerate fan vertex + an isolated vertex. */
    mesh *m = mesh_alloc(9, 7, 0);
    for (int j = 0; j < 6; j++) {
        double a = j * HX_PI / 3 + 0.1 * j;
        double *q = m->x + 3 * (j + 1);
        q[0] = cos(a);
        q[1] = sin(a);
        q[2] = 0.1 * cos(2 * a);
        int *f = m->f + 3 * j;
        f[0] = 0;
        f[1] = j + 1;
        f[2] = (j + 1) % 6 + 1;
    }
    m->x[0] = m->x[1] = 0.0;
    m->x[2] = -0.05;
    /* Vertex 7 lies on the segment 1-2: face (1, 7, 2) has zero area. */
    for (int d = 0; d < 3; d++)
        m->x[21 + d] = 0.5 * (m->x[3 + d] + m->x[6 + d]);
    int extra[3] = {1, 7, 2};
    memcpy(m->f + 18, extra, sizeof extra);
    m->x[24] = 9;
    m->x[25] = 9;
    m->x[26] = 9; /* vertex 8 isolated */
    CHECK(mesh_need_rings(m) == HX_OK);
    CHECK(m->vflag[8] == MESH_ISOLATED);
    double *n = malloc(3 * m->nv * sizeof *n);
    for (size_t i = 0; i < m->nv; i++) {
        n[3 * i] = n[3 * i + 1] = 0;
        n[3 * i + 2] = 1;
    }
    for (const estimator *const *p = est_registry; *p; p++) {
        const estimator *e = *p;
        result r = run(e, m, n);
        CHECK(r.ok);
        const double *v = r.o.n ? r.o.n : r.o.H ? r.o.H : r.o.K;
        int nan_isolated = isnan(v[r.o.n ? 3 * 8 : 8]);
        if (!nan_isolated) {
            char msg[160];
            snprintf(msg, sizeof msg, "%s: isolated vertex got %g, want NaN", e->name, v[r.o.n ? 24 : 8]);
            hxt_fail_msg(__FILE__, __LINE__, msg);
        } else
            CHECK(1);
        result_free(&r);
    }
    free(n);
    mesh_free(m);
}

void test_estimators(void)
{
    test_names();
    test_sphere();
    test_invariance();
    test_undefined();
}
