/* test_core.c: mesh core, sampler, metrics, experiment parser and study runner. */
#include "cotan.h"
#include "hx.h"
#include "hxtest.h"
#include "mesh.h"
#include "metrics.h"
#include "run.h"
#include "samp.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* A hexagon fan: centre 0, ring 1..6 counter-clockwise seen from +z. */
static mesh *hexagon(void)
{
    mesh *m = mesh_alloc(7, 6, 0);
    m->x[0] = m->x[1] = m->x[2] = 0.0;
    for (int j = 0; j < 6; j++) {
        m->x[3 * (j + 1)] = cos(j * HX_PI / 3);
        m->x[3 * (j + 1) + 1] = sin(j * HX_PI / 3);
        m->x[3 * (j + 1) + 2] = 0.0;
        m->f[3 * j] = 0;
        m->f[3 * j + 1] = j + 1;
        m->f[3 * j + 2] = (j + 1) % 6 + 1;
    }
    return m;
}

static void test_rings(void)
{
    mesh *m = hexagon();
    /* Shuffle face order: rings must not depend on it. */
    int t[3];
    memcpy(t, m->f, sizeof t);
    memcpy(m->f, m->f + 9, sizeof t);
    memcpy(m->f + 9, t, sizeof t);
    CHECK(mesh_need_rings(m) == HX_OK);
    CHECK(m->vflag[0] == 0);
    CHECK(mesh_ring_len(m, 0) == 6);
    const int *r = m->ring + m->ring_off[0];
    int ok = 1;
    for (int j = 0; j < 6; j++)
        ok &= r[(j + 1) % 6] == r[j] % 6 + 1; /* successor of k is k+1 (6 -> 1) */
    CHECK(ok);
    const int *rf = mesh_need_ring_faces(m);
    const unsigned char *rc = mesh_need_ring_corners(m);
    CHECK(rf && rc);
    if (!rf || !rc) {
        mesh_free(m);
        return;
    }
    for (int j = 0; j < 6; j++) {
        int face = rf[m->ring_off[0] + j];
        const int *fv = m->f + 3 * face;
        CHECK(fv[0] == 0 && fv[1] == r[j] && fv[2] == r[(j + 1) % 6]);
        CHECK(rc[m->ring_off[0] + j] == 0);
    }
    /* Boundary vertex 1: faces (0,1,2) and (0,6,1): open fan 2, 0, 6. */
    CHECK(m->vflag[1] == MESH_BOUNDARY);
    CHECK(mesh_ring_len(m, 1) == 3);
    const int *r1 = m->ring + m->ring_off[1];
    CHECK(r1[0] == 2 && r1[1] == 0 && r1[2] == 6);
    CHECK(rf[m->ring_off[1] + 2] == -1 && rc[m->ring_off[1] + 2] == MESH_NO_CORNER);
    CHECK(mesh_fan_faces(m, 0) == 6 && mesh_fan_faces(m, 1) == 2);
    /* Vertex 1 is stored at corner 1 of (0, 1, 2) and corner 2 of (0, 6, 1). */
    CHECK(rc[m->ring_off[1]] == 1 && rc[m->ring_off[1] + 1] == 2);
    CHECK(mesh_interior_count(m) == 1);
    CHECK(m->max_valence == 6);
    CHECK_CLOSE(mesh_mean_edge(m), 1.0, 1e-12);
    mesh_free(m);

    /* Bow tie: two triangles sharing only vertex 0 -> non-manifold; plus an isolated vertex. */
    mesh *b = mesh_alloc(6, 2, 0);
    double x[18] = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0, 5, 5, 5};
    int f[6] = {0, 1, 2, 0, 3, 4};
    memcpy(b->x, x, sizeof x);
    memcpy(b->f, f, sizeof f);
    CHECK(mesh_need_rings(b) == HX_OK);
    CHECK(b->vflag[0] == MESH_NONMANIFOLD);
    CHECK(mesh_ring_len(b, 0) == 0);
    CHECK(b->vflag[5] == MESH_ISOLATED);
    CHECK(b->vflag[1] == MESH_BOUNDARY);
    mesh_free(b);

    /* Bad faces are errors, not crashes. */
    mesh *c = hexagon();
    c->f[4] = 7;
    int old = hx_set_quiet(1);
    CHECK(mesh_need_rings(c) == HX_EINVAL);
    CHECK(strstr(hx_last_error(), "vertex 7") != NULL);
    c->f[4] = 0;
    CHECK(mesh_need_rings(c) == HX_EINVAL);
    hx_set_quiet(old);
    mesh_free(c);
}

static int count_edges(const mesh *m)
{
    size_t e2 = 0;
    for (size_t i = 0; i < m->nv; i++)
        e2 += (size_t) mesh_ring_len(m, i);
    return (int) (e2 / 2); /* each edge appears in both end rings (ring length = degree) */
}

static void test_samp(void)
{
    const surface *s = surf_find("expgraph");
    CHECK(s != NULL);
    if (!s)
        return;
    double par[SURF_MAXPAR];
    CHECK(surf_params(s, NULL, par) == HX_OK);
    samp_opts o = {.h = 0.5, .rho = 0.3, .seed = 7, .p = {SAMP_DIAG_MAIN}};
    mesh *a, *b, *c;
    samp_info info;
    CHECK(samp_grid_mesh(s, par, &o, &a, &info) == HX_OK);
    CHECK(info.nv == 63 && strcmp(info.shape, "7 x 9") == 0);
    CHECK(a->nv == 63 && a->nf == 2 * 6 * 8);
    /* Euler characteristic of a disc: V - E + F = 1. */
    CHECK((int) a->nv - count_edges(a) + (int) a->nf == 1);
    CHECK(mesh_interior_count(a) == 5 * 7);
    /* Reproducible bit for bit; another seed differs. */
    CHECK(samp_grid_mesh(s, par, &o, &b, NULL) == HX_OK);
    CHECK(memcmp(a->x, b->x, 3 * a->nv * sizeof(double)) == 0);
    o.seed = 8;
    CHECK(samp_grid_mesh(s, par, &o, &c, NULL) == HX_OK);
    CHECK(memcmp(a->x, c->x, 3 * a->nv * sizeof(double)) != 0);
    /* Each sample moved by exactly rho h from its grid point (grid centred: offset 0). */
    double maxdev = 0.0;
    for (int j = 0; j < 9; j++)
        for (int i = 0; i < 7; i++) {
            size_t k = (size_t) j * 7 + (size_t) i;
            double du = a->uv[2 * k] - (-2.0 + 0.5 * i), dv = a->uv[2 * k + 1] - (-2.0 + 0.5 * j);
            maxdev = fmax(maxdev, fabs(sqrt(du * du + dv * dv) - 0.15));
        }
    CHECK_LE(maxdev, 1e-12);
    /* Positions are the surface at uv. */
    surf_point p;
    s->eval(par, a->uv[2 * 20], a->uv[2 * 20 + 1], &p);
    CHECK(memcmp(p.x, a->x + 60, sizeof p.x) == 0);
    mesh_free(a);
    mesh_free(b);
    mesh_free(c);

    /* Diagonals: main gives interior valence 6; alternate gives 4 and 8. */
    o.rho = 0.0;
    o.p[0] = SAMP_DIAG_ALTERNATE;
    CHECK(samp_grid_mesh(s, par, &o, &a, NULL) == HX_OK);
    int n4 = 0, n8 = 0, other = 0;
    for (size_t i = 0; i < a->nv; i++)
        if (a->vflag[i] == 0) {
            int d = mesh_ring_len(a, i);
            n4 += d == 4;
            n8 += d == 8;
            other += d != 4 && d != 8;
        }
    CHECK(n4 > 0 && n8 > 0 && other == 0);
    mesh_free(a);
    o.p[0] = SAMP_DIAG_MAIN;
    CHECK(samp_grid_mesh(s, par, &o, &a, NULL) == HX_OK);
    other = 0;
    for (size_t i = 0; i < a->nv; i++)
        other += a->vflag[i] == 0 && mesh_ring_len(a, i) != 6;
    CHECK(other == 0);
    mesh_free(a);

    /* Periodic surfaces close up: the torus has V - E + F = 0 and no boundary. */
    const surface *t = surf_find("torus");
    if (t) {
        double tp[SURF_MAXPAR];
        surf_params(t, NULL, tp);
        samp_opts ot = {.nu = 63, .nv = 63, .rho = 0.3, .seed = 3};
        CHECK(samp_grid_mesh(t, tp, &ot, &a, NULL) == HX_OK);
        CHECK(a->nv == 3969);
        CHECK(mesh_interior_count(a) == 3969);
        CHECK((int) a->nv - count_edges(a) + (int) a->nf == 0);
        mesh_free(a);
    }

    /* Bad input. */
    int old = hx_set_quiet(1);
    o.h = 0.0;
    CHECK(samp_grid_mesh(s, par, &o, &a, NULL) == HX_EINVAL && a == NULL);
    o.h = 2.0;
    CHECK(samp_grid_mesh(s, par, &o, &a, NULL) == HX_EINVAL);
    CHECK(strstr(hx_last_error(), "at least 3") != NULL);
    o.h = 0.1;
    o.rho = 0.7;
    CHECK(samp_grid_mesh(s, par, &o, &a, NULL) == HX_EINVAL);
    hx_set_quiet(old);
}

static void test_metrics(void)
{
    double e[6] = {1.0, -2.0, (double) NAN, 3.0, (double) INFINITY, -4.0};
    met_stats st;
    met_compute(e, 6, &st);
    CHECK(st.n == 6 && st.nonfinite == 2);
    CHECK_CLOSE(st.rms, sqrt(30.0 / 4.0), 1e-15);
    CHECK_CLOSE(st.mean, -0.5, 1e-15);
    CHECK_CLOSE(st.max, 4.0, 0);
    CHECK_CLOSE(st.median, 2.5, 1e-15);
    CHECK_CLOSE(st.p99, 3.0 + 0.97, 1e-12); /* (n-1) * 0.99 = 2.97 between 3 and 4 */
    double none[2] = {(double) NAN, (double) NAN};
    met_compute(none, 2, &st);
    CHECK(st.nonfinite == 2 && isnan(st.rms) && isnan(st.median));
    double h[4] = {0.1, 0.05, 0.025, 0.0125}, err[4];
    for (int i = 0; i < 4; i++)
        err[i] = 3.0 * h[i] * h[i];
    size_t k;
    CHECK_CLOSE(met_order(h, err, 4, &k), 2.0, 1e-12);
    CHECK(k == 4);
    err[2] = (double) NAN;
    CHECK_CLOSE(met_order(h, err, 4, &k), 2.0, 1e-12);
    CHECK(k == 3);
    double a[3] = {1, 0, 0}, b[3] = {-1, 0, 0}, c[3] = {0, 1, 0};
    CHECK_CLOSE(met_dir_angle(a, b), 0.0, 0);
    CHECK_CLOSE(met_dir_angle(a, c), HX_PI / 2, 1e-15);
    CHECK_CLOSE(met_vec_angle(a, b), HX_PI, 1e-15);
}

static void test_parse(void)
{
    run_exp x;
    const char *good = "# comment\nsurface = expgraph\nh = 0.1, 0.05 # trailing\nrho = 0.3\n"
                       "seeds = 4 5\nestimators = tangent cotan_mixed\nquantities = H\n";
    CHECK(run_parse_text("good.exp", good, &x) == HX_OK);
    CHECK(x.nsize == 2 && x.h[1] == 0.05 && x.nseed == 2 && x.seed[1] == 5 && x.nspec == 2);
    CHECK(strcmp(x.spec[0].label, "tangent@exact") == 0);
    CHECK(strcmp(x.spec[1].label, "cotan_mixed") == 0);
    struct {
        const char *text, *want;
    } bad[] = {
        {"surface = expgraph\nh = 0.1\nestimators = tangent\ncolour = red\n", "bad.exp:4: unknown key 'colour'"},
        {"surface = expgraph\nh = -0.1\nestimators = tangent\n", "bad.exp:2: h = -0.1"},
        {"surface = nosuch\nh = 0.1\nestimators = tangent\n", "unknown surface 'nosuch'; valid: "},
        {"surface = expgraph\nh = 0.1\nestimators = nosuch\n", "bad.exp:3: estimators: unknown estimator 'nosuch'; valid:"},
        {"surface = expgraph\nh = 0.1\nestimators = cotan_mixed@exact\n", "uses no normal"},
        {"surface = expgraph\nh = 0.1\n", "missing key 'estimators'"},
        {"surface = expgraph\nh = 0.1x\nestimators = tangent\n", "bad.exp:2: h: '0.1x' is not a finite number"},
        {"surface = expgraph\nh 0.1\n", "bad.exp:2: 'h 0.1' is not 'key = value'"},
        {"surface = expgraph\nparams = c=99\nh = 0.1\nestimators = tangent\n", "bad.exp:2: params:"},
        {"surface = expgraph\nh = 0.1\nh = 0.2\nestimators = tangent\n", "bad.exp:3: key 'h' given twice"},
    };
    int old = hx_set_quiet(1);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = run_parse_text("bad.exp", bad[i].text, &x);
        int ok = rc == HX_EINVAL && strstr(hx_last_error(), bad[i].want) != NULL;
        if (!ok) {
            char msg[512];
            snprintf(msg, sizeof msg, "parse case %zu: rc %d, message '%s', want '%s'", i, rc,
                     hx_last_error(), bad[i].want);
            hxt_fail_msg(__FILE__, __LINE__, msg);
        } else
            CHECK(ok);
    }
    hx_set_quiet(old);
}

/* Run a study from text and read the median column of quantity H per (estimator, h). */
static int study_medians(const char *text, const char *est, double *h, double *med, int cap)
{
    run_exp x;
    if (run_parse_text("study.exp", text, &x))
        return -1;
    FILE *fp = tmpfile();
    run_sinks sk = {fp, NULL, NULL};
    if (run_study(&x, NULL, &sk, 0)) {
        fclose(fp);
        return -1;
    }
    rewind(fp);
    char line[4096];
    int n = 0;
    if (!fgets(line, sizeof line, fp) || strncmp(line, run_header, strlen(run_header)) != 0)
        n = -1;
    while (n >= 0 && fgets(line, sizeof line, fp) && n < cap) {
        char name[64], src[64], q[16], seed[16], surf[64];
        double hh, rms, mean, mx, md, rho;
        size_t nv, nm;
        if (sscanf(line, "%63s %63s %15s %63s %lf %lf %zu %zu %15s %lf %lf %lf %lf", name, src, q,
                   surf, &rho, &hh, &nv, &nm, seed, &rms, &mean, &mx, &md) == 13 &&
            strcmp(name, est) == 0) {
            h[n] = hh;
            med[n] = md;
            n++;
        }
    }
    fclose(fp);
    return n;
}

static void test_study(void)
{
    /* The Figure 4 (top) set-up at coarse h only. */
    const char *text = "surface = expgraph\nh = 0.128 0.064 0.032 0.016\nrho = 0.3\nseeds = 1\n"
                       "estimators = tangent cotan_mixed\n";
    double h[8], med[8];
    int n = study_medians(text, "tangent", h, med, 8);
    CHECK(n == 4);
    if (n == 4) {
        double order = met_order(h, med, 4, NULL);
        CHECK(order >= 0.8);
        if (order < 0.8)
            printf("  tangent median order %.3f\n", order);
    }
    n = study_medians(text, "cotan_mixed", h, med, 8);
    CHECK(n == 4);
    if (n == 4) {
        /* The cotangent weights do not converge: the median error does not fall. */
        CHECK(med[3] > 0.5 * med[0]);
        CHECK_LE(met_order(h, med, 4, NULL), 0.3);
    }
    /* --only selects one estimator; an unknown one is an error naming the study's list. */
    run_exp x;
    CHECK(run_parse_text("s.exp", text, &x) == HX_OK);
    FILE *fp = tmpfile();
    run_sinks sk = {fp, NULL, NULL};
    int old = hx_set_quiet(1);
    CHECK(run_study(&x, "nosuch", &sk, 0) == HX_EINVAL);
    CHECK(strstr(hx_last_error(), "tangent cotan_mixed") != NULL);
    hx_set_quiet(old);
    fclose(fp);
}

/* Every message is one line: control bytes in quoted input come out as \xNN, also
 * through the estimator spec parser (a name with a newline).                   */
static void test_one_line(void)
{
    int q = hx_set_quiet(1);
    hx_error(__FILE__, __LINE__, HX_EINVAL, "value '%s'", "a\nb\tc\x1b");
    CHECK(strcmp(hx_last_error(), "value 'a\\x0ab\\x09c\\x1b'") == 0);
    est_spec sp[2];
    int n;
    CHECK(est_spec_list("t", "jet\n", NULL, sp, NULL, 2, &n) == HX_EINVAL);
    CHECK(!strchr(hx_last_error(), '\n'));
    hx_set_quiet(q);
}

/* Relative difference, 0 when both are 0. */
static double rel_diff(double a, double b)
{
    double s = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    return s > 0.0 ? fabs(a - b) / s : 0.0;
}

/* Ring slots (mesh_need_ring_faces, mesh_need_ring_corners) of m against a search
 * over all faces: slot j < mesh_fan_faces of vertex i names the one face stored as a
 * rotation of (i, Q_j, Q_{j+1}) and the corner c where i sits in it; an open fan's
 * last slot has -1 and MESH_NO_CORNER; each face is named once at each of its
 * corners whose vertex has a ring.  Then the mixed area against the construction it
 * replaces (the corner-area cache summed through the ring faces in ring order),
 * bitwise.  Returns the number of slots checked.                                */
static size_t check_ring_slots(mesh *m, const char *what)
{
    const int *rf = mesh_need_ring_faces(m);
    const unsigned char *rc = mesh_need_ring_corners(m);
    const double *ca = mesh_need_corner_area(m), *ma = mesh_need_mixed_area(m);
    CHECK(rf && rc && ca && ma);
    if (!rf || !rc || !ca || !ma)
        return 0;
    int *named = calloc(m->nf ? m->nf : 1, sizeof *named);
    double *ref = calloc(m->nv ? m->nv : 1, sizeof *ref);
    HX_ASSERT(named && ref);
    size_t slots = 0, bad = 0;
    for (size_t i = 0; i < m->nv; i++) {
        const int *r = m->ring + m->ring_off[i];
        int deg = mesh_ring_len(m, i), nface = mesh_fan_faces(m, i);
        bad += nface != ((m->vflag[i] & MESH_BOUNDARY) ? deg - 1 : deg);
        for (int j = 0; j < deg; j++, slots++) {
            int s = m->ring_off[i] + j;
            if (j >= nface) {
                bad += rf[s] != -1 || rc[s] != MESH_NO_CORNER;
                continue;
            }
            int want = -1, wc = -1, found = 0;
            for (size_t t = 0; t < m->nf; t++)
                for (int c = 0; c < 3; c++)
                    if (m->f[3 * t + c] == (int) i && m->f[3 * t + (c + 1) % 3] == r[j] &&
                        m->f[3 * t + (c + 2) % 3] == r[(j + 1) % deg]) {
                        want = (int) t;
                        wc = c;
                        found++;
                    }
            bad += found != 1 || rf[s] != want || rc[s] != wc;
            if (rf[s] >= 0 && (size_t) rf[s] < m->nf)
                named[rf[s]]++;
            /* The old mixed area: the cached corner area of i in face rf[s]. */
            const int *ft = m->f + 3 * want;
            int c = ft[0] == (int) i ? 0 : ft[1] == (int) i ? 1 : 2;
            ref[i] += ca[3 * want + c];
        }
    }
    size_t bad_named = 0;
    for (size_t t = 0; t < m->nf; t++) {
        int corners = 0;
        for (int c = 0; c < 3; c++)
            corners += mesh_ring_len(m, (size_t) m->f[3 * t + c]) > 0;
        bad_named += named[t] != corners;
    }
    int same = memcmp(ref, ma, m->nv * sizeof *ref) == 0;
    if (bad || bad_named || !same)
        fprintf(stderr, "  ring slots of %s: %zu wrong slots, %zu faces named wrongly, mixed area %s\n", what,
                bad, bad_named, same ? "bitwise equal" : "DIFFERS from the corner-area cache");
    CHECK(bad == 0);
    CHECK(bad_named == 0);
    CHECK(same);
    free(named);
    free(ref);
    return slots;
}

/* check_ring_slots on a perturbed grid (open, every diagonal rule), a Delaunay mesh of
 * random points, a closed sphere with obtuse faces and a mesh with non-manifold
 * vertices (two fans sharing a vertex, three faces on one edge); after the ring
 * quantities are dropped they come back equal.                                   */
static void test_ring_slots(void)
{
    const surface *s = surf_find("expgraph");
    CHECK(s != NULL);
    if (!s)
        return;
    double par[SURF_MAXPAR];
    CHECK(surf_params(s, NULL, par) == HX_OK);
    size_t slots = 0;
    for (int diag = SAMP_DIAG_MAIN; diag <= SAMP_DIAG_SHORTEST; diag++) {
        samp_opts o = {.h = 0.1, .rho = 0.3, .seed = 3, .p = {diag}};
        mesh *g = NULL;
        CHECK(samp_grid_mesh(s, par, &o, &g, NULL) == HX_OK);
        if (g) {
            slots += check_ring_slots(g, "a perturbed grid");
            /* Dropped and asked again: the same values. */
            int *keep = malloc((size_t) g->ring_off[g->nv] * sizeof *keep);
            HX_ASSERT(keep);
            memcpy(keep, mesh_need_ring_faces(g), (size_t) g->ring_off[g->nv] * sizeof *keep);
            mesh_drop_quantities(g);
            CHECK(mesh_derived_fills(g) == 0);
            const int *again = mesh_need_ring_faces(g);
            CHECK(again && memcmp(again, keep, (size_t) g->ring_off[g->nv] * sizeof *keep) == 0);
            CHECK(mesh_derived_fills(g) == 1);
            free(keep);
        }
        mesh_free(g);
    }
    const sampler *dl = samp_find("delaunay");
    CHECK(dl != NULL);
    if (dl) {
        samp_opts o = {.h = 0.1, .seed = 5};
        mesh *d = NULL;
        CHECK(samp_mesh(dl, s, par, &o, NULL, &d, NULL) == HX_OK);
        if (d)
            slots += check_ring_slots(d, "a Delaunay mesh");
        mesh_free(d);
    }
    mesh *sp = tu_sphere(2, 1.0);
    for (size_t i = 0; i < sp->nv; i++) {
        sp->x[3 * i] += 0.05 * sin(1.7 * (double) i);
        sp->x[3 * i + 1] += 0.05 * cos(2.3 * (double) i);
    }
    mesh_drop_derived(sp);
    CHECK(mesh_need_rings(sp) == HX_OK);
    slots += check_ring_slots(sp, "a perturbed sphere");
    mesh_free(sp);

    /* Non-manifold: the hexagon, a second fan (0, 7, 8), (0, 8, 9) at its centre,
     * and a fin (1, 2, 10) on the edge 1 -> 2; faces listed in a scrambled order. */
    mesh *h = hexagon();
    mesh *nm = mesh_alloc(11, 9, 0);
    memcpy(nm->x, h->x, 21 * sizeof(double));
    for (int k = 7; k < 11; k++) {
        nm->x[3 * k] = 0.3 * k;
        nm->x[3 * k + 1] = 0.1 * k * k;
        nm->x[3 * k + 2] = 1.0 + 0.2 * k;
    }
    int extra[9] = {0, 7, 8, 1, 2, 10, 0, 8, 9};
    memcpy(nm->f, extra + 3, 3 * sizeof(int));
    memcpy(nm->f + 3, h->f, 18 * sizeof(int));
    memcpy(nm->f + 21, extra, 3 * sizeof(int));
    memcpy(nm->f + 24, extra + 6, 3 * sizeof(int));
    mesh_free(h);
    CHECK(mesh_need_rings(nm) == HX_OK);
    CHECK(nm->vflag[0] == MESH_NONMANIFOLD && nm->vflag[1] == MESH_NONMANIFOLD &&
          nm->vflag[2] == MESH_NONMANIFOLD && nm->vflag[10] == MESH_BOUNDARY && nm->vflag[3] == MESH_BOUNDARY);
    slots += check_ring_slots(nm, "a non-manifold mesh");
    mesh_free(nm);
    CHECK(slots > 1000);
}

/* The shared quantities of mesh.h (mesh_need_*) against direct computations, on a
 * closed sphere whose vertices are pushed off their places so that many faces are
 * obtuse, and on the open hexagon fan: face areas and normals from a different
 * corner, the mixed area against cotan_vertex's walk (cotan.c, its own formulas),
 * the barycentric area against the ring sum (1/6) sum |a_j x a_{j+1}|, both to
 * 1e-15 relative; on the closed mesh the mixed and the barycentric areas tile the
 * surface (each sums to the total face area).  Computed once: a second call gives
 * the same pointer and computes nothing (mesh_derived_fills); mesh_drop_derived
 * forgets it.  Thread count: called from every thread of a parallel region at once,
 * all get one array, bitwise equal to the serial one of a second copy.          */
static void test_derived(void)
{
    mesh *m = tu_sphere(3, 1.3);
    for (size_t i = 0; i < m->nv; i++) {
        double d = 0.04 * 1.3;
        m->x[3 * i] += d * sin(1.7 * (double) i);
        m->x[3 * i + 1] += d * cos(2.3 * (double) i);
        m->x[3 * i + 2] += d * sin(0.9 * (double) i + 0.5);
    }
    mesh_drop_derived(m);
    CHECK(mesh_need_rings(m) == HX_OK);
    CHECK(mesh_derived_fills(m) == 0 && m->derived == NULL);
    const double *fa = mesh_need_face_area(m), *fn = mesh_need_face_normal(m);
    const double *ca = mesh_need_corner_area(m), *ma = mesh_need_mixed_area(m);
    const double *ba = mesh_need_bary_area(m);
    CHECK(fa && fn && ca && ma && ba);
    if (!fa || !fn || !ca || !ma || !ba) {
        mesh_free(m);
        return;
    }
    CHECK(mesh_derived_fills(m) == 6); /* the five and the ring corners of mixed_area */
    CHECK(mesh_need_face_area(m) == fa && mesh_need_face_normal(m) == fn && mesh_need_corner_area(m) == ca &&
          mesh_need_mixed_area(m) == ma && mesh_need_bary_area(m) == ba);
    CHECK(mesh_derived_fills(m) == 6);
    double err_fa = 0.0, err_fn = 0.0, total = 0.0;
    int obtuse = 0;
    for (size_t t = 0; t < m->nf; t++) {
        const int *ft = m->f + 3 * t;
        vec3 p0 = v3_load(m->x + 3 * ft[0]), p1 = v3_load(m->x + 3 * ft[1]), p2 = v3_load(m->x + 3 * ft[2]);
        vec3 cr = v3_cross(v3_sub(p2, p1), v3_sub(p0, p1)); /* from corner 1 */
        err_fa = fmax(err_fa, rel_diff(fa[t], 0.5 * v3_norm(cr)));
        err_fn = fmax(err_fn, v3_norm(v3_sub(v3_load(fn + 3 * t), v3_unit(cr))));
        total += 0.5 * v3_norm(cr);
        obtuse += v3_dot(v3_sub(p1, p0), v3_sub(p2, p0)) < 0.0 || v3_dot(v3_sub(p0, p1), v3_sub(p2, p1)) < 0.0 ||
                  v3_dot(v3_sub(p0, p2), v3_sub(p1, p2)) < 0.0;
    }
    CHECK(obtuse > 20); /* the obtuse rule of the mixed area is exercised */
    CHECK_LE(err_fa, 1e-15);
    CHECK_LE(err_fn, 1e-15);
    double err_ma = 0.0, err_ba = 0.0, sum_ma = 0.0, sum_ba = 0.0;
    for (size_t i = 0; i < m->nv; i++) {
        cotan_sums c;
        CHECK(cotan_vertex(m, i, &c) == 0);
        err_ma = fmax(err_ma, rel_diff(ma[i], c.A_mixed));
        const int *r = m->ring + m->ring_off[i];
        int deg = mesh_ring_len(m, i);
        vec3 P = v3_load(m->x + 3 * i);
        double twice = 0.0;
        for (int j = 0; j < deg; j++)
            twice += v3_norm(v3_cross(v3_sub(v3_load(m->x + 3 * r[j]), P),
                                      v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P)));
        err_ba = fmax(err_ba, rel_diff(ba[i], twice / 6.0));
        sum_ma += ma[i];
        sum_ba += ba[i];
    }
    CHECK_LE(err_ma, 1e-15);
    CHECK_LE(err_ba, 1e-15);
    CHECK_LE(rel_diff(sum_ma, total), 1e-13);
    CHECK_LE(rel_diff(sum_ba, total), 1e-13);

    /* Thread count: a second copy, every thread asking at once. */
    mesh *m2 = tu_sphere(3, 1.3);
    memcpy(m2->x, m->x, 3 * m->nv * sizeof(double));
    mesh_drop_derived(m2);
    CHECK(mesh_need_rings(m2) == HX_OK);
    const double *seen[64] = {NULL};
    int nthr = 1;
#pragma omp parallel num_threads(4)
    {
        int k = 0;
#ifdef _OPENMP
        k = omp_get_thread_num();
#pragma omp single
        nthr = omp_get_num_threads();
#endif
        if (k < 64)
            seen[k] = mesh_need_mixed_area(m2);
    }
    int same = seen[0] != NULL;
    for (int k = 1; k < nthr && k < 64; k++)
        same &= seen[k] == seen[0];
    CHECK(same);
    CHECK(mesh_derived_fills(m2) == 2); /* ring corners and mixed areas, once each */
    CHECK(seen[0] && memcmp(seen[0], ma, m->nv * sizeof(double)) == 0);
    mesh_free(m2);

    /* Dropping forgets the quantities. */
    mesh_drop_derived(m);
    CHECK(m->derived == NULL && mesh_derived_fills(m) == 0);
    mesh_free(m);

    /* Open fan: the centre's mixed area is the hexagon's area over 3 (each
     * equilateral face gives a third of itself); a boundary vertex sums its two
     * faces (1/3 each); per-vertex quantities need rings.                       */
    mesh *h = hexagon();
    int q = hx_set_quiet(1);
    CHECK(mesh_need_mixed_area(h) == NULL);
    hx_set_quiet(q);
    CHECK(mesh_need_rings(h) == HX_OK);
    const double *hm = mesh_need_mixed_area(h), *hb = mesh_need_bary_area(h);
    double face = sqrt(3.0) / 4.0;
    CHECK(hm && hb);
    if (hm && hb) {
        CHECK_LE(rel_diff(hm[0], 2.0 * face), 1e-15);
        CHECK_LE(rel_diff(hm[1], 2.0 * face / 3.0), 1e-15);
        CHECK_LE(rel_diff(hb[0], 2.0 * face), 1e-15);
        CHECK_LE(rel_diff(hb[3], 2.0 * face / 3.0), 1e-15);
    }
    mesh_free(h);
}

void test_core(void)
{
    test_one_line();
    test_rings();
    test_ring_slots();
    test_derived();
    test_samp();
    test_metrics();
    test_parse();
    test_study();
}
