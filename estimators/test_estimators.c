/* test_estimators.c: one battery over the whole estimator registry (GSL rng/test.c
 * style): names, the normal contract, sanity on a sphere, invariance under rigid
 * motion, scaling (H ~ 1/s, K ~ 1/s^2), and NaN (never a crash, never a silent
 * zero) at vertices where a method is undefined; every estimator at its defaults
 * and at both ends of each declared parameter's range, with the normal output
 * when it yields one, bit-identical for 1 and 2 threads; the spec parser's bad
 * cases (one-line errors naming estimator, parameter, value and range) and sweeps;
 * the exactness facts of the new estimators (angle_defect_barycentric: discrete
 * Gauss-Bonnet; bsw: H = 0 on any planar mesh, order on regular grids).  A new
 * estimator is tested the moment its list.h line exists.                         */
#include "estimator.h"

#include "../harness/hxtest.h"
#include "../harness/metrics.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../surfaces/surface.h"

#include <math.h>
#include <omp.h>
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
        /* The kind column of estimators/list.h states the descriptor's kind. */
        if (est_registry_listed_kind[n] != e->kind) {
            char msg[160];
            snprintf(msg, sizeof msg, "list.h says %s is %s, its descriptor says %s", e->name,
                     est_kind_name(est_registry_listed_kind[n]), est_kind_name(e->kind));
            hxt_fail_msg(__FILE__, __LINE__, msg);
        }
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

/* ---- parameters, normal output, thread count --------------------------------- */

/* Every output field of o and p bit-identical (NaNs included, as bytes). */
static int same_out(const est_out *o, const est_out *p, size_t nv)
{
    const double *a[6] = {o->n, o->H, o->K, o->k1, o->k2, o->d1}, *b[6] = {p->n, p->H, p->K, p->k1, p->k2, p->d1};
    size_t w[6] = {3, 1, 1, 1, 1, 3};
    for (int q = 0; q < 6; q++) {
        if (!a[q] != !b[q])
            return 0;
        if (a[q] && memcmp(a[q], b[q], w[q] * nv * sizeof(double)) != 0)
            return 0;
    }
    return 1;
}

/* Every value finite or NaN (never infinite); finite normals and d1 unit. */
static int sane_out(const est_out *o, size_t nv)
{
    const double *sc[5] = {o->H, o->K, o->k1, o->k2, NULL};
    for (size_t i = 0; i < nv; i++) {
        for (int q = 0; sc[q]; q++)
            if (sc[q][i] && isinf(sc[q][i]))
                return 0;
        const double *v[2] = {o->n ? o->n + 3 * i : NULL, o->d1 ? o->d1 + 3 * i : NULL};
        for (int q = 0; q < 2; q++)
            if (v[q] && isfinite(v[q][0]) && fabs(v3_norm(v3_load(v[q])) - 1.0) > 1e-12)
                return 0;
    }
    return 1;
}

/* Each estimator at its defaults and at the ends of each parameter's range on the
 * perturbed expgraph (with boundary): runs, sane outputs, the normal output when
 * it yields one (finite where H is), identical for 1 and 2 threads; its spec label
 * names exactly the non-default parameters and parses back to the same values.   */
static void test_param_ranges(void)
{
    const surface *s = surf_find("expgraph");
    double spar[SURF_MAXPAR];
    surf_params(s, NULL, spar);
    samp_opts so = {.h = 0.1, .rho = 0.3, .seed = 5};
    mesh *m;
    HX_ASSERT(samp_grid_mesh(s, spar, &so, &m, NULL) == HX_OK);
    double *n = malloc(3 * m->nv * sizeof *n);
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        s->eval(spar, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(n + 3 * i, p.n, sizeof p.n);
    }
    int nthr = omp_get_max_threads(), runs = 0;
    for (const estimator *const *pe = est_registry; *pe; pe++) {
        const estimator *e = *pe;
        CHECK(e->nparam >= 0 && e->nparam <= EST_MAXPAR && (e->nparam == 0 || e->params));
        for (int k = -1; k < e->nparam; k++)
            for (int end = 0; end < (k < 0 ? 1 : 2); end++) {
                double par[EST_MAXPAR];
                est_defaults(e, par);
                if (k >= 0) {
                    const hx_param *p = &e->params[k];
                    CHECK(p->def >= p->lo && p->def <= p->hi);
                    par[k] = end ? p->hi : p->lo;
                }
                /* The label of this choice, and the spec it parses back to. */
                char text[EST_LABEL_MAX];
                size_t len = (size_t) snprintf(text, sizeof text, "%s", e->name);
                if (k >= 0 && par[k] != e->params[k].def) {
                    char v[64];
                    hx_param_format(&e->params[k], par[k], v, sizeof v);
                    len += (size_t) snprintf(text + len, sizeof text - len, "(%s=%s)", e->params[k].name, v);
                }
                est_spec sp;
                CHECK(est_spec_parse(text, "exact", &sp) == HX_OK);
                CHECK(strcmp(sp.name, text) == 0);
                CHECK(memcmp(sp.par, par, (size_t) e->nparam * sizeof *par) == 0);
                est_out o1, o2;
                double secs;
                int wn = est_yields_normal(e);
                omp_set_num_threads(1);
                int rc1 = est_run(e, par, m, n, wn, &o1, &secs);
                omp_set_num_threads(2);
                int rc2 = est_run(e, par, m, n, wn, &o2, &secs);
                omp_set_num_threads(nthr);
                if (rc1 != HX_OK || rc2 != HX_OK) {
                    char msg[EST_LABEL_MAX + 100];
                    snprintf(msg, sizeof msg, "%s: est_run failed (%d, %d)", text, rc1, rc2);
                    hxt_fail_msg(__FILE__, __LINE__, msg);
                    continue;
                }
                int same = same_out(&o1, &o2, m->nv), sane = sane_out(&o1, m->nv), nok = 1;
                if (e->gives_normal && o1.H)
                    for (size_t i = 0; i < m->nv && nok; i++)
                        nok = isfinite(o1.H[i]) == isfinite(o1.n[3 * i]);
                if (!same || !sane || !nok || (wn && !o1.n)) {
                    char msg[EST_LABEL_MAX + 200];
                    snprintf(msg, sizeof msg, "%s: thread-independent %d, finite-or-NaN and unit %d, "
                             "normal where H %d", text, same, sane, nok);
                    hxt_fail_msg(__FILE__, __LINE__, msg);
                } else
                    CHECK(1);
                runs++;
                est_out_free(&o1);
                est_out_free(&o2);
            }
        /* A tensor estimator without a normal cannot be a normal source. */
        if (!est_yields_normal(e)) {
            est_out o;
            double secs;
            int old = hx_set_quiet(1);
            CHECK(est_run(e, NULL, m, n, 1, &o, &secs) == HX_EINVAL);
            hx_set_quiet(old);
        }
    }
    CHECK(runs > 30);
    free(n);
    mesh_free(m);
}

/* hx_last_error() after a failed parse of text: one line containing every needle. */
static void bad_spec(const char *text, const char *const *needles)
{
    est_spec sp[8];
    int n, old = hx_set_quiet(1);
    int rc = est_spec_list("t", text, "exact", sp, NULL, 8, &n);
    hx_set_quiet(old);
    const char *msg = hx_last_error();
    int ok = rc == HX_EINVAL && !strchr(msg, '\n');
    for (int k = 0; needles[k] && ok; k++)
        ok = strstr(msg, needles[k]) != NULL;
    if (!ok) {
        char buf[600];
        snprintf(buf, sizeof buf, "spec '%s': rc %d, message '%s'", text, rc, msg);
        hxt_fail_msg(__FILE__, __LINE__, buf);
    } else
        CHECK(1);
}

static void test_param_parser(void)
{
    /* Unknown parameter: names the estimator, the parameter and the valid ones. */
    bad_spec("jet(degre=4)", (const char *[]){"jet", "'degre'", "degree rings", NULL});
    /* Out of range: estimator, parameter, value and range. */
    bad_spec("jet(degree=5)", (const char *[]){"jet", "degree", "'5'", "[2, 4]", NULL});
    bad_spec("jet(rings=0)", (const char *[]){"jet", "rings", "'0'", "[1, 6]", NULL});
    bad_spec("bsw(t=100)", (const char *[]){"bsw", "t =", "'100'", "[0.25, 16]", NULL});
    bad_spec("quadric(rings=7)", (const char *[]){"quadric", "rings", "'7'", "[1, 6]", NULL});
    bad_spec("stable_mean@jet(degree=1)", (const char *[]){"jet", "degree", "'1'", "[2, 4]", NULL});
    bad_spec("jet(degree=2|3|9)", (const char *[]){"jet", "degree", "'9'", "[2, 4]", NULL});
    /* Malformed: not an integer, no value, no '=' , unbalanced, junk. */
    bad_spec("jet(degree=3.5)", (const char *[]){"jet", "degree", "'3.5'", "integer", NULL});
    bad_spec("bsw(t=1x)", (const char *[]){"bsw", "'1x'", "[0.25, 16]", NULL});
    bad_spec("bsw(t=)", (const char *[]){"bsw", "t", "[0.25, 16]", NULL});
    bad_spec("jet(degree)", (const char *[]){"jet", "'degree'", "name=value", NULL});
    bad_spec("jet(degree=4", (const char *[]){"jet(degree=4", "unbalanced", NULL});
    bad_spec("jet(degree=4)x", (const char *[]){"jet(degree=4)x", NULL});
    /* Given twice. */
    bad_spec("jet(degree=3,degree=4)", (const char *[]){"jet", "'degree'", "twice", NULL});
    /* Parameters on an estimator that has none. */
    bad_spec("tangent(t=1)", (const char *[]){"tangent", "no parameters", NULL});
    /* The same spec twice, once through its default value. */
    bad_spec("jet jet(degree=3)", (const char *[]){"listed twice", NULL});
    /* Sweeps: one spec per value, labels with the non-default values only. */
    est_spec sp[8];
    int n = 0;
    CHECK(est_spec_list("t", "jet(degree=2|3|4),stable_mean@jet(degree=4|2)", "exact", sp, NULL, 8, &n) == HX_OK);
    CHECK(n == 5);
    static const char *const want[] = {"jet(degree=2)", "jet", "jet(degree=4)", "stable_mean@jet(degree=4)",
                                       "stable_mean@jet(degree=2)"};
    for (int k = 0; k < n && k < 5; k++)
        CHECK(strcmp(sp[k].label, want[k]) == 0);
    CHECK(n == 5 && sp[3].normal == est_find("jet") && sp[3].npar[0] == 4.0);
    CHECK(est_spec_parse("bsw(t=4)", NULL, &sp[0]) == HX_OK && sp[0].par[0] == 4.0);
    CHECK(strcmp(sp[0].label, "bsw(t=4)") == 0);
    est_support su;
    est_support_of(sp[0].e, sp[0].par, &su);
    CHECK(su.kind == EST_SUPPORT_RADIUS && fabs(su.size - sqrt(48.0 * 4.0)) < 1e-12);
    CHECK(est_spec_parse("jet(rings=4)", NULL, &sp[0]) == HX_OK);
    est_support_of(sp[0].e, sp[0].par, &su);
    CHECK(su.kind == EST_SUPPORT_RINGS && su.size == 4.0);
    /* Fitted normals feed the quadratures. */
    CHECK(est_spec_parse("gi_cubic@jet3", NULL, &sp[0]) == HX_OK && strcmp(sp[0].source, "jet3") == 0);
    CHECK(est_spec_parse("tangent@jet(degree=4)", NULL, &sp[0]) == HX_OK &&
          strcmp(sp[0].label, "tangent@jet(degree=4)") == 0);
}

/* angle_defect_barycentric: sum_i K_i A_bary,i = 2 pi chi = 4 pi on a closed
 * sphere mesh (any positions: perturbed off the sphere too), A_bary recomputed
 * here from the faces.                                                           */
static void test_barycentric_gauss_bonnet(void)
{
    mesh *m = tu_sphere(3, 1.3);
    for (size_t i = 0; i < m->nv; i++)
        m->x[3 * i] *= 1.0 + 0.1 * sin(7.0 * (double) i);
    const estimator *e = est_find("angle_defect_barycentric");
    HX_ASSERT(e != NULL);
    result r = run(e, m, NULL);
    CHECK(r.ok);
    double *A = calloc(m->nv, sizeof *A), sum = 0.0;
    for (size_t f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        vec3 a = v3_load(m->x + 3 * t[0]);
        double ar = 0.5 * v3_norm(v3_cross(v3_sub(v3_load(m->x + 3 * t[1]), a), v3_sub(v3_load(m->x + 3 * t[2]), a)));
        for (int k = 0; k < 3; k++)
            A[t[k]] += ar / 3.0;
    }
    size_t fin = 0;
    for (size_t i = 0; i < m->nv; i++) {
        fin += isfinite(r.o.K[i]);
        sum += r.o.K[i] * A[i];
    }
    CHECK(fin == m->nv);
    CHECK_CLOSE(sum, 4.0 * HX_PI, 1e-11);
    free(A);
    result_free(&r);
    mesh_free(m);
}

/* bsw: on any planar mesh L x lies in the plane, so H = 0 to round-off; on the
 * regular expgraph grid its median error converges at order about 2 (measured
 * median orders 2.26 (t = 1) and 2.50 (t = 4), h = 0.1 .. 0.0125).               */
static void test_bsw(void)
{
    const surface *s = surf_find("expgraph");
    double spar[SURF_MAXPAR];
    surf_params(s, NULL, spar);
    const estimator *e = est_find("bsw");
    HX_ASSERT(e != NULL);
    samp_opts so = {.h = 0.05, .rho = 0.3, .seed = 2};
    mesh *m;
    HX_ASSERT(samp_grid_mesh(s, spar, &so, &m, NULL) == HX_OK);
    for (size_t i = 0; i < m->nv; i++)
        m->x[3 * i + 2] = 0.0;  /* flatten the perturbed grid */
    result r = run(e, m, NULL);
    size_t fin = 0;
    double worst = 0.0;
    for (size_t i = 0; i < m->nv; i++)
        if (isfinite(r.o.H[i])) {
            fin++;
            worst = fmax(worst, fabs(r.o.H[i]));
        }
    CHECK(fin > m->nv / 4);
    CHECK_LE(worst, 1e-9);
    result_free(&r);
    mesh_free(m);
    /* Regular grid: median |H error| at three sizes. */
    const double h[3] = {0.05, 0.025, 0.0125};
    double med[3];
    for (int k = 0; k < 3; k++) {
        samp_opts o = {.h = h[k], .rho = 0.0, .seed = 1};
        HX_ASSERT(samp_grid_mesh(s, spar, &o, &m, NULL) == HX_OK);
        r = run(e, m, NULL);
        double *err = malloc(m->nv * sizeof *err);
        size_t c = 0;
        for (size_t i = 0; i < m->nv; i++) {
            if (m->vflag[i] != 0 || !isfinite(r.o.H[i]))
                continue;
            surf_point p;
            s->eval(spar, m->uv[2 * i], m->uv[2 * i + 1], &p);
            err[c++] = r.o.H[i] - p.H;
        }
        met_stats st;
        met_compute(err, c, &st);
        med[k] = st.median;
        free(err);
        result_free(&r);
        mesh_free(m);
    }
    size_t np;
    CHECK(met_order(h, med, 3, &np) >= 1.7);
}

void test_estimators(void)
{
    test_names();
    test_sphere();
    test_invariance();
    test_undefined();
    test_param_ranges();
    test_param_parser();
    test_barycentric_gauss_bonnet();
    test_bsw();
}
