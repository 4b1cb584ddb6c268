/* test_fits.c: the fitting estimators (quadric, jet, jet2, jet3), the corrected
 * measures (iccm), the shared kernel harness/fit.c and the neighbourhoods of
 * harness/nbhd.c (against brute-force graph distances).
 *
 * Exactness set-up for the fits.  A height fit in the frame (t1, t2, n) at a vertex P is
 * exact when the surface, written as a height over that frame, is a polynomial of the
 * fitted form.  The graph z = p(x, y) of a polynomial is such a height over a frame
 * only when n is vertical (a rotation about z keeps the degree; a tilt does not).  The
 * fits take n = the area normal of P's fan, whose horizontal part is linear in the
 * heights of the ring: with a_j = Q_j - P = (X_j, Y_j, Z_j),
 *   N_x = sum_faces (Y_j Z_{j+1} - Z_j Y_{j+1}),  N_y = sum_faces (Z_j X_{j+1} - X_j Z_{j+1}),
 * and adding d x + e y to p changes them by -d S and -e S, S = N_z the planar double
 * area of the fan.  So after one sampling we set d = N_x / S, e = N_y / S and sample
 * again at the same (x, y) (same seed): P's area normal is then exactly +z (to
 * round-off), while the graph keeps non-zero slopes at P (the linear terms of the fit
 * are exercised), and the fit must reproduce the graph's curvature at P to round-off. */
#include "../harness/fit.h"
#include "../harness/hxtest.h"
#include "../harness/metrics.h"
#include "../harness/nbhd.h"
#include "../harness/samp.h"
#include "../harness/shape.h"
#include "../harness/test_util.h"
#include "estimator.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* ---- test surfaces ------------------------------------------------------------ */

/* z = q(x, y) + c x^3 + ... + par[0] x + par[1] y; par[2] selects the polynomial. */
static const double poly_coef[3][FIT_NTERMS] = {
    {0, 0, 0, 0.3, -0.7, 0.45, 0, 0, 0, 0},               /* the quadric of the brief */
    {0, 0, 0, 0.3, -0.7, 0.45, 0.23, -0.41, 0.17, 0.36}, /* plus a general cubic part */
    {0, 0, 0, 0.3, -0.7, 0.45, 0.23, -0.41, 0.17, 0.36,  /* plus a general quartic part */
     0.11, -0.19, 0.27, 0.08, -0.14},
};

/* z = sum c_ij x^i y^j (graded order, fit_term) + d x + e y, with its derivatives. */
static void poly_eval(const double *par, double x, double y, surf_point *p)
{
    const double *c = poly_coef[(int) par[2]];
    double f = par[0] * x + par[1] * y, fx = par[0], fy = par[1], fxx = 0, fxy = 0, fyy = 0;
    for (int d = 2; d <= 4; d++)
        for (int j = 0; j <= d; j++) {
            int i = d - j;
            double a = c[fit_term(i, j)];
            f += a * pow(x, i) * pow(y, j);
            fx += i ? a * i * pow(x, i - 1) * pow(y, j) : 0.0;
            fy += j ? a * j * pow(x, i) * pow(y, j - 1) : 0.0;
            fxx += i > 1 ? a * i * (i - 1) * pow(x, i - 2) * pow(y, j) : 0.0;
            fxy += i && j ? a * i * j * pow(x, i - 1) * pow(y, j - 1) : 0.0;
            fyy += j > 1 ? a * j * (j - 1) * pow(x, i) * pow(y, j - 2) : 0.0;
        }
    shape_graph(x, y, f, fx, fy, fxx, fxy, fyy, p);
}

static const surface poly_surf = {
    .name = "testpoly",
    .description = "test graph: quadric or cubic plus linear terms",
    .u0 = -2.0, .u1 = 2.0, .v0 = -2.0, .v1 = 2.0,
    .npar = 3,
    .par_names = {"d", "e", "sel"},
    .eval = poly_eval,
};

/* Cylinder of radius par[0] about the z axis, outward normal, k1 = 1/r along the circle. */
static void cyl_eval(const double *par, double u, double v, surf_point *p)
{
    double r = par[0], cu = cos(u), su = sin(u);
    const double xu[3] = {-r * su, r * cu, 0.0}, xv[3] = {0.0, 0.0, 1.0};
    const double xuu[3] = {-r * cu, -r * su, 0.0}, zero[3] = {0.0, 0.0, 0.0};
    p->x[0] = r * cu;
    p->x[1] = r * su;
    p->x[2] = v;
    p->n[0] = cu;
    p->n[1] = su;
    p->n[2] = 0.0;
    shape_from_derivs(xu, xv, xuu, zero, zero, p);
}

static const surface cyl_surf = {
    .name = "testcyl",
    .description = "test cylinder (r cos u, r sin u, v)",
    .u0 = 0.0, .u1 = 2.0, .v0 = -1.0, .v1 = 1.0,
    .npar = 1,
    .par_names = {"r"},
    .eval = cyl_eval,
};

/* ---- helpers ------------------------------------------------------------------ */

static void out_alloc(size_t nv, est_out *o)
{
    memset(o, 0, sizeof *o);
    o->H = malloc(nv * sizeof(double));
    o->K = malloc(nv * sizeof(double));
    o->k1 = malloc(nv * sizeof(double));
    o->k2 = malloc(nv * sizeof(double));
    o->d1 = malloc(3 * nv * sizeof(double));
    HX_ASSERT(o->H && o->K && o->k1 && o->k2 && o->d1);
}

static void out_free(est_out *o)
{
    free(o->n);
    o->n = NULL;
    free(o->H);
    free(o->K);
    free(o->k1);
    free(o->k2);
    free(o->d1);
}

/* Exact normals of a sampled mesh (nv by 3, caller frees). */
static double *exact_normals(const surface *s, const double *par, const mesh *m)
{
    double *n = malloc(3 * m->nv * sizeof *n);
    HX_ASSERT(n != NULL);
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(n + 3 * i, p.n, sizeof p.n);
    }
    return n;
}

static mesh *sample(const surface *s, const double *par, double h, double rho,
                    unsigned long seed, int diag, samp_info *info)
{
    samp_opts o = {.h = h, .rho = rho, .seed = seed, .p = {diag}};
    mesh *m = NULL;
    HX_ASSERT(samp_grid_mesh(s, par, &o, &m, info) == HX_OK);
    return m;
}

/* Horizontal part of the (unnormalised) area normal of vertex v, and S = N_z. */
static vec3 fan_normal_sum(const mesh *m, size_t v)
{
    const int *r = m->ring + m->ring_off[v];
    int deg = mesh_ring_len(m, v);
    vec3 P = v3_load(m->x + 3 * v), N = v3(0, 0, 0);
    for (int j = 0; j < deg; j++)
        N = v3_add(N, v3_cross(v3_sub(v3_load(m->x + 3 * r[j]), P),
                               v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P)));
    return N;
}

/* The exactness mesh of the file header: polynomial sel sampled on a perturbed grid
 * of side h, with linear terms making the area normal at vertex *v vertical.  *v is
 * the grid centre, or its right neighbour when want_valence asks for another valence. */
static mesh *exact_mesh(int sel, int diag, unsigned long seed, int want_valence, size_t *v,
                        double par[3])
{
    samp_info info;
    par[0] = par[1] = 0.0;
    par[2] = sel;
    mesh *m = sample(&poly_surf, par, 0.5, 0.3, seed, diag, &info);
    size_t c = (info.nv / (size_t) info.grid_rows / 2) * (size_t) info.grid_rows + (size_t) (info.grid_rows / 2);
    if (want_valence > 0 && mesh_ring_len(m, c) != want_valence)
        c++;
    HX_ASSERT(m->vflag[c] == 0);
    HX_ASSERT(want_valence <= 0 || mesh_ring_len(m, c) == want_valence);
    vec3 N = fan_normal_sum(m, c);
    par[0] = N.x / N.z;
    par[1] = N.y / N.z;
    mesh_free(m);
    m = sample(&poly_surf, par, 0.5, 0.3, seed, diag, &info);
    *v = c;
    return m;
}

/* Run the estimator spec name ("jet3", "jet(degree=4)") on m (normals n or NULL)
 * into o (allocated here; o->n too when the estimator yields a normal).         */
static void run_est(const char *name, const mesh *m, const double *n, est_out *o)
{
    est_spec sp;
    HX_ASSERT(est_spec_parse(name, "exact", &sp) == HX_OK);
    const estimator *e = sp.e;
    HX_ASSERT(e->kind == EST_TENSOR);
    out_alloc(m->nv, o);
    if (e->gives_normal) {
        o->n = malloc(3 * m->nv * sizeof(double));
        HX_ASSERT(o->n != NULL);
    }
    HX_ASSERT(est_run_into(e, sp.par, m, n, o, NULL) == HX_OK);
}

/* Estimate of `name` at the exactness vertex against the graph's truth there. */
static double exact_check(const char *name, int sel, int diag, unsigned long seed,
                          int want_valence, double tol)
{
    double par[3];
    size_t v;
    mesh *m = exact_mesh(sel, diag, seed, want_valence, &v, par);
    /* The precondition the argument needs: P's area normal is +z to round-off. */
    vec3 N = fan_normal_sum(m, v);
    CHECK_LE(hypot(N.x, N.y) / N.z, 1e-14);
    surf_point t;
    poly_eval(par, m->uv[2 * v], m->uv[2 * v + 1], &t);
    /* The graph is tilted at P: ignoring the fit's linear terms would cost O(tilt^2). */
    CHECK(hypot(t.n[0], t.n[1]) > 0.01);
    CHECK(t.k1 - t.k2 > 0.1);                            /* d1 is well defined */
    est_out o;
    run_est(name, m, NULL, &o);
    double err = fabs(o.H[v] - t.H);
    err = fmax(err, fabs(o.K[v] - t.K));
    err = fmax(err, fabs(o.k1[v] - t.k1));
    err = fmax(err, fabs(o.k2[v] - t.k2));
    if (tol > 0.0) {
        CHECK_CLOSE(o.H[v], t.H, tol);
        CHECK_CLOSE(o.K[v], t.K, tol);
        CHECK_CLOSE(o.k1[v], t.k1, tol);
        CHECK_CLOSE(o.k2[v], t.k2, tol);
        CHECK_LE(met_dir_angle(o.d1 + 3 * v, t.d1), tol);
        /* The fitted normal is the graph's normal. */
        if (o.n)
            CHECK_LE(v3_norm(v3_sub(v3_load(o.n + 3 * v), v3_load(t.n))), tol);  /* chord ~ angle */
    }
    if (o.n)
        err = fmax(err, v3_norm(v3_sub(v3_load(o.n + 3 * v), v3_load(t.n))));
    out_free(&o);
    mesh_free(m);
    return err;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *) a, y = *(const int *) b;
    return (x > y) - (x < y);
}

/* ---- tests -------------------------------------------------------------------- */

/* fit_ring1 / fit_ring2 against a brute-force neighbourhood, on every vertex. */
static void test_fits_rings(void)
{
    /* Regular valence-6 grid: one-ring 6, two-ring 6 + 12 at an inner vertex. */
    double par[3] = {0, 0, 0};
    samp_info info;
    mesh *m = sample(&poly_surf, par, 0.25, 0.0, 1, SAMP_DIAG_MAIN, &info);
    fit_work *w = fit_work_alloc(m);
    size_t c = (info.nv / (size_t) info.grid_rows / 2) * (size_t) info.grid_rows + (size_t) (info.grid_rows / 2);
    CHECK(fit_ring1(w, c) == 6);
    CHECK(fit_ring2(w, c) == 18);
    fit_work_free(w);
    mesh_free(m);

    /* Perturbed alternate grid (valences 4 and 8, boundary fans): sets equal. */
    m = sample(&poly_surf, par, 0.125, 0.3, 3, SAMP_DIAG_ALTERNATE, &info);
    w = fit_work_alloc(m);
    int *want = malloc((size_t) w->cap * sizeof *want), *got = malloc((size_t) w->cap * sizeof *got);
    size_t bad1 = 0, bad2 = 0;
    for (size_t i = 0; i < m->nv; i++) {
        /* One-ring: the ring itself. */
        int n1 = fit_ring1(w, i), deg = mesh_ring_len(m, i);
        memcpy(got, w->idx, (size_t) n1 * sizeof *got);
        memcpy(want, m->ring + m->ring_off[i], (size_t) deg * sizeof *want);
        qsort(got, (size_t) n1, sizeof *got, cmp_int);
        qsort(want, (size_t) deg, sizeof *want, cmp_int);
        bad1 += n1 != deg || memcmp(got, want, (size_t) deg * sizeof *got) != 0;
        /* Two-ring: union of rings of i and its neighbours, minus i, deduplicated. */
        int nw = 0;
        for (int a = m->ring_off[i]; a < m->ring_off[i + 1]; a++) {
            int q = m->ring[a];
            want[nw++] = q;
            for (int b = m->ring_off[q]; b < m->ring_off[q + 1]; b++)
                if (m->ring[b] != (int) i)
                    want[nw++] = m->ring[b];
            HX_ASSERT(nw <= w->cap);
        }
        qsort(want, (size_t) nw, sizeof *want, cmp_int);
        int u = 0;
        for (int a = 0; a < nw; a++)
            if (u == 0 || want[a] != want[u - 1])
                want[u++] = want[a];
        int n2 = fit_ring2(w, i);
        memcpy(got, w->idx, (size_t) n2 * sizeof *got);
        qsort(got, (size_t) n2, sizeof *got, cmp_int);
        bad2 += n2 != u || memcmp(got, want, (size_t) u * sizeof *got) != 0;
    }
    CHECK(bad1 == 0);
    CHECK(bad2 == 0);
    free(want);
    free(got);
    fit_work_free(w);
    mesh_free(m);
}

/* fit_poly reproduces a polynomial height exactly, in a frame rotated about n. */
static void test_fits_poly(void)
{
    double par[3] = {0, 0, 1};
    samp_info info;
    mesh *m = sample(&poly_surf, par, 0.25, 0.3, 5, SAMP_DIAG_MAIN, &info);
    fit_work *w = fit_work_alloc(m);
    size_t c = (info.nv / (size_t) info.grid_rows / 2) * (size_t) info.grid_rows + (size_t) (info.grid_rows / 2);
    /* World frame moved down by 0.3 (not at the vertex): the cubic's coefficients,
     * and the constant 0.3, over the two-ring of c (c itself not a data point).    */
    fit_frame fr = {v3(0, 0, -0.3), v3(1, 0, 0), v3(0, 1, 0), v3(0, 0, 1)};
    double co[FIT_NTERMS];
    int np = fit_ring2(w, c);
    CHECK(fit_poly(w, &fr, np, 3, 1, co) == FIT_OK);
    CHECK(fabs(co[0] - 0.3) <= 1e-10);
    for (int k = 1; k < FIT_NTERMS; k++)
        CHECK(fabs(co[k] - poly_coef[1][k]) <= 1e-10);
    /* Without the constant the same data cannot be matched. */
    CHECK(fit_poly(w, &fr, np, 3, 0, co) == FIT_OK);
    CHECK(co[0] == 0.0 && fabs(co[3] - poly_coef[1][3]) > 1e-3);
    /* Too few points: fewer rows than unknowns. */
    CHECK(fit_poly(w, &fr, 4, 3, 1, co) == FIT_FEW);
    /* Collinear points (a single line of the grid) are rank deficient. */
    int save[3] = {w->idx[0], w->idx[1], w->idx[2]};
    w->idx[0] = (int) c - 1;
    w->idx[1] = (int) c + 1;
    w->idx[2] = (int) c + 2;
    mesh *flat = sample(&poly_surf, par, 0.25, 0.0, 5, SAMP_DIAG_MAIN, &info);
    w->m = flat;
    fit_frame fr2 = {v3_load(flat->x + 3 * c), v3(1, 0, 0), v3(0, 1, 0), v3(0, 0, 1)};
    CHECK(fit_poly(w, &fr2, 3, 1, 0, co) == FIT_SINGULAR);
    w->m = m;
    w->idx[0] = save[0];
    w->idx[1] = save[1];
    w->idx[2] = save[2];
    mesh_free(flat);
    fit_work_free(w);
    mesh_free(m);
}

/* Quadric and jets exact on polynomial graphs of their degree (file header). */
static void test_fits_exact(void)
{
    for (unsigned long seed = 1; seed <= 3; seed++) {
        /* quadric: one-ring (valence 6) and the two-ring fallback (valence 4). */
        exact_check("quadric", 0, SAMP_DIAG_MAIN, seed, 6, 1e-8);
        exact_check("quadric", 0, SAMP_DIAG_ALTERNATE, seed, 4, 1e-8);
        /* jet2 on the quadric, jet3 on the cubic (and on the quadric). */
        exact_check("jet2", 0, SAMP_DIAG_MAIN, seed, 0, 1e-8);
        exact_check("jet3", 1, SAMP_DIAG_MAIN, seed, 0, 1e-8);
        exact_check("jet3", 0, SAMP_DIAG_ALTERNATE, seed, 0, 1e-8);
        /* Controls: below their degree the fits are not exact, so the checks above
         * are not vacuous.                                                        */
        CHECK(exact_check("quadric", 1, SAMP_DIAG_MAIN, seed, 6, 0.0) > 1e-4);
        CHECK(exact_check("jet2", 1, SAMP_DIAG_MAIN, seed, 0, 0.0) > 1e-4);
        /* The general jet: degree d exact on degree-d polynomials to 1e-9, on the
         * k-ring (quadric(rings=k) likewise); jet(degree=4) needs the two-ring.   */
        exact_check("jet(degree=4)", 2, SAMP_DIAG_MAIN, seed, 0, 1e-9);
        exact_check("jet(degree=4)", 2, SAMP_DIAG_ALTERNATE, seed, 0, 1e-9);
        exact_check("jet(degree=4,rings=3)", 2, SAMP_DIAG_MAIN, seed, 0, 1e-9);
        exact_check("jet", 1, SAMP_DIAG_MAIN, seed, 0, 1e-9);
        exact_check("jet(degree=3,rings=3)", 1, SAMP_DIAG_ALTERNATE, seed, 0, 1e-9);
        exact_check("jet(degree=2,rings=1)", 0, SAMP_DIAG_MAIN, seed, 0, 1e-9);
        exact_check("jet(degree=2,rings=4)", 0, SAMP_DIAG_MAIN, seed, 0, 1e-9);
        exact_check("quadric(rings=2)", 0, SAMP_DIAG_ALTERNATE, seed, 0, 1e-9);
        exact_check("quadric(rings=3)", 0, SAMP_DIAG_MAIN, seed, 0, 1e-9);
        CHECK(exact_check("jet3", 2, SAMP_DIAG_MAIN, seed, 0, 0.0) > 1e-4);
        CHECK(exact_check("jet(degree=3,rings=3)", 2, SAMP_DIAG_MAIN, seed, 0, 0.0) > 1e-4);
    }
}

/* iccm on a sphere-inscribed mesh with exact normals x/|x|: exact (iccm.c header). */
static void test_fits_iccm_sphere(void)
{
    const double r = 1.5;
    mesh *m = tu_sphere(3, r);
    double *n = malloc(3 * m->nv * sizeof *n);
    HX_ASSERT(n != NULL);
    for (size_t i = 0; i < m->nv; i++)
        v3_store(n + 3 * i, v3_unit(v3_load(m->x + 3 * i)));
    est_out o;
    run_est("iccm", m, n, &o);
    double eH = 0, eK = 0, ek = 0, ed = 0, eo = 0;
    for (size_t i = 0; i < m->nv; i++) {
        eH = fmax(eH, fabs(o.H[i] - 1.0 / r) * r);
        eK = fmax(eK, fabs(o.K[i] - 1.0 / (r * r)) * r * r);
        /* k1,2 = H +- sqrt(H^2 - K): the root turns round-off e into sqrt(e). */
        ek = fmax(ek, fmax(fabs(o.k1[i] - 1.0 / r), fabs(o.k2[i] - 1.0 / r)) * r);
        ed = fmax(ed, fabs(v3_norm(v3_load(o.d1 + 3 * i)) - 1.0));
        eo = fmax(eo, fabs(v3_dot(v3_load(o.d1 + 3 * i), v3_load(n + 3 * i))));
    }
    CHECK_LE(eH, 1e-12);
    CHECK_LE(eK, 1e-12);
    CHECK_LE(ek, 1e-6);
    CHECK_LE(ed, 1e-12);
    CHECK_LE(eo, 1e-12);
    out_free(&o);
    free(n);
    mesh_free(m);
}

/* iccm on a cylinder-inscribed perturbed mesh with exact normals: H = 1/(2r), K = 0
 * exactly; d1 along the circle up to O(h^2) (the tensor's error term, iccm.c).       */
static double iccm_cylinder_angle(double h)
{
    const double par[1] = {0.8}, r = par[0];
    samp_info info;
    mesh *m = sample(&cyl_surf, par, h, 0.3, 7, SAMP_DIAG_MAIN, &info);
    double *n = exact_normals(&cyl_surf, par, m);
    est_out o;
    run_est("iccm", m, n, &o);
    double eH = 0, eK = 0, ek = 0, ang = 0;
    for (size_t i = 0; i < m->nv; i++) {
        if (m->vflag[i] != 0)
            continue;
        surf_point t;
        cyl_eval(par, m->uv[2 * i], m->uv[2 * i + 1], &t);
        eH = fmax(eH, fabs(o.H[i] - 0.5 / r) * r);
        eK = fmax(eK, fabs(o.K[i]) * r * r);
        ek = fmax(ek, fmax(fabs(o.k1[i] - 1.0 / r), fabs(o.k2[i])) * r);
        ang = fmax(ang, met_dir_angle(o.d1 + 3 * i, t.d1));
    }
    CHECK_LE(eH, 1e-12);
    CHECK_LE(eK, 1e-12);
    CHECK_LE(ek, 1e-12);
    out_free(&o);
    free(n);
    mesh_free(m);
    return ang;
}

static void test_fits_iccm_cylinder(void)
{
    double a1 = iccm_cylinder_angle(0.1), a2 = iccm_cylinder_angle(0.05);
    /* O(h^2): small (3.7e-4 rad measured at h = 0.1), and at least 3 times smaller at
     * half the spacing (3.7 measured).                                              */
    CHECK_LE(a1, 2e-3);
    CHECK_LE(a2 * 3.0, a1);
}

/* All four on the perturbed expgraph: finite, ordered, unit directions, consistent,
 * thread-count independent, and loosely accurate (breakage, not accuracy).         */
static void test_fits_expgraph(void)
{
    static const char *const names[] = {"quadric", "jet2", "jet3", "iccm"};
    /* Loose RMS bounds on H and on the angle of d1 (radians): about 4 times the values
     * measured when the estimators were written (H: quadric 4.5e-3, jet2 5.0e-3, jet3
     * 5.7e-4, iccm with exact normals 3.4e-3; angle: 1.3e-2, 9.7e-3, 1.9e-3, 6.9e-3),
     * to catch breakage, not to rank methods.                                       */
    static const double rms_bound[] = {0.02, 0.02, 0.0025, 0.015};
    static const double ang_bound[] = {0.05, 0.04, 0.008, 0.03};
    const surface *s = surf_find("expgraph");
    HX_ASSERT(s != NULL);
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_info info;
    mesh *m = sample(s, par, 0.05, 0.3, 1, SAMP_DIAG_MAIN, &info);
    double *n = exact_normals(s, par, m);
    size_t nint = mesh_interior_count(m);
    int nthr = omp_get_max_threads();
    for (int e = 0; e < 4; e++) {
        est_out o, o1;
        omp_set_num_threads(3);
        run_est(names[e], m, n, &o);
        omp_set_num_threads(1);
        run_est(names[e], m, n, &o1);
        size_t fin = 0, order = 0, unit = 0, cons = 0, nang = 0;
        double sq = 0.0, sqa = 0.0;
        for (size_t i = 0; i < m->nv; i++) {
            if (m->vflag[i] != 0)
                continue;
            const double *d = o.d1 + 3 * i;
            if (!(isfinite(o.H[i]) && isfinite(o.K[i]) && isfinite(o.k1[i]) && isfinite(o.k2[i]) &&
                  isfinite(d[0]) && isfinite(d[1]) && isfinite(d[2])))
                continue;
            fin++;
            order += o.k1[i] >= o.k2[i];
            unit += fabs(v3_norm(v3_load(d)) - 1.0) <= 1e-12;
            cons += fabs(o.H[i] - 0.5 * (o.k1[i] + o.k2[i])) <= 1e-12 * (1.0 + fabs(o.H[i]));
            surf_point t;
            s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &t);
            sq += (o.H[i] - t.H) * (o.H[i] - t.H);
            /* Directions away from umbilics (|k1 - k2| >= 0.05; expgraph reaches ~10). */
            if (t.k1 - t.k2 >= 0.05) {
                double a = met_dir_angle(d, t.d1);
                sqa += a * a;
                nang++;
            }
        }
        CHECK(fin >= (size_t) ceil(0.99 * (double) nint));
        CHECK(order == fin);
        CHECK(unit == fin);
        CHECK(cons == fin);
        CHECK_LE(sqrt(sq / (double) fin), rms_bound[e]);
        CHECK(nang > nint / 2);
        CHECK_LE(sqrt(sqa / (double) nang), ang_bound[e]);
        CHECK(memcmp(o.H, o1.H, m->nv * sizeof(double)) == 0);
        CHECK(memcmp(o.d1, o1.d1, 3 * m->nv * sizeof(double)) == 0);
        out_free(&o);
        out_free(&o1);
    }
    omp_set_num_threads(nthr);
    free(n);
    mesh_free(m);
}

/* RMS H error of estimator name on the perturbed expgraph at side h. */
static double expgraph_rms(const char *name, double h)
{
    const surface *s = surf_find("expgraph");
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_info info;
    mesh *m = sample(s, par, h, 0.3, 1, SAMP_DIAG_MAIN, &info);
    est_out o;
    run_est(name, m, NULL, &o);
    double sq = 0.0;
    size_t cnt = 0;
    for (size_t i = 0; i < m->nv; i++) {
        if (m->vflag[i] != 0 || !isfinite(o.H[i]))
            continue;
        surf_point t;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &t);
        sq += (o.H[i] - t.H) * (o.H[i] - t.H);
        cnt++;
    }
    out_free(&o);
    mesh_free(m);
    return sqrt(sq / (double) cnt);
}

/* RMS angle (radians) between the fitted normal of spec name and the exact normal
 * on the perturbed expgraph at side h, interior vertices.                        */
static double expgraph_normal_rms(const char *name, double h)
{
    const surface *s = surf_find("expgraph");
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_info info;
    mesh *m = sample(s, par, h, 0.3, 1, SAMP_DIAG_MAIN, &info);
    est_out o;
    run_est(name, m, NULL, &o);
    HX_ASSERT(o.n != NULL);
    double sq = 0.0;
    size_t cnt = 0;
    for (size_t i = 0; i < m->nv; i++) {
        if (m->vflag[i] != 0 || !isfinite(o.n[3 * i]))
            continue;
        surf_point t;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &t);
        double a = met_vec_angle(o.n + 3 * i, t.n);
        sq += a * a;
        cnt++;
    }
    CHECK(cnt >= mesh_interior_count(m) - mesh_interior_count(m) / 100);
    out_free(&o);
    mesh_free(m);
    return sqrt(sq / (double) cnt);
}

/* Cazals and Pouget: a degree-d jet converges at order d - 1 without exact normals,
 * and its normal (first-order coefficients) at order d.  Measured when written
 * (h = 0.1, 0.05, 0.025, seed 1): H orders jet2 1.05, jet3 1.93, jet(degree=4)
 * 3.00; RMS normal-angle orders jet2 1.92, jet3 2.91, jet(degree=4) 4.10.          */
static void test_fits_order(void)
{
    const double h[3] = {0.1, 0.05, 0.025};
    double e3[3], e2[3], e4[3];
    for (int k = 0; k < 3; k++) {
        e3[k] = expgraph_rms("jet3", h[k]);
        e2[k] = expgraph_rms("jet2", h[k]);
        e4[k] = expgraph_rms("jet(degree=4)", h[k]);
    }
    size_t np;
    double o3 = met_order(h, e3, 3, &np);
    CHECK(np == 3);
    CHECK(o3 >= 1.6);
    double o2 = met_order(h, e2, 3, &np);
    CHECK(o2 >= 0.8);
    double o4 = met_order(h, e4, 3, &np);
    CHECK(o4 >= 2.6);
    /* Fitted normals: order d (d = 2, 3, 4), with a margin of 0.3 (measured RMS
     * angle orders 1.92, 2.91, 4.10).                                           */
    static const char *const jets[3] = {"jet2", "jet3", "jet(degree=4)"};
    for (int d = 2; d <= 4; d++) {
        double en[3];
        for (int k = 0; k < 3; k++)
            en[k] = expgraph_normal_rms(jets[d - 2], h[k]);
        double on = met_order(h, en, 3, &np);
        CHECK(np == 3);
        CHECK(on >= d - 0.3);
    }
}

/* Single-source shortest edge-path distances from v by Bellman-Ford relaxation
 * (unit lengths when hops, else |Q_a - Q_b|): the brute force the neighbourhoods
 * are checked against.  dist has nv entries (INFINITY: unreached).               */
static void brute_dist(const mesh *m, size_t v, int hops, double *dist)
{
    for (size_t i = 0; i < m->nv; i++)
        dist[i] = INFINITY;
    dist[v] = 0.0;
    for (int changed = 1; changed;) {
        changed = 0;
        for (size_t a = 0; a < m->nv; a++) {
            if (!isfinite(dist[a]))
                continue;
            for (int k = m->ring_off[a]; k < m->ring_off[a + 1]; k++) {
                int q = m->ring[k];
                double l = hops ? 1.0 : v3_norm(v3_sub(v3_load(m->x + 3 * q), v3_load(m->x + 3 * a)));
                if (dist[a] + l < dist[q]) {
                    dist[q] = dist[a] + l;
                    changed = 1;
                }
            }
        }
    }
}

/* nbhd_rings, nbhd_ball and nbhd_geodesic against brute force on a perturbed mesh
 * with boundary: the same sets, no duplicates, never the centre, geodesic order by
 * increasing distance; the two-ring in fit_ring2's order; growth beyond the
 * initial capacity (6 rings) keeps the results right.                            */
static void test_fits_nbhd(void)
{
    double par[3] = {0, 0, 1};
    samp_info info;
    mesh *m = sample(&poly_surf, par, 0.2, 0.3, 7, SAMP_DIAG_ALTERNATE, &info);
    nbhd b;
    HX_ASSERT(nbhd_init(&b, m) == HX_OK);
    int cap0 = b.cap;
    double *hop = malloc(m->nv * sizeof *hop), *geo = malloc(m->nv * sizeof *geo);
    HX_ASSERT(hop && geo);
    size_t bad_ring = 0, bad_ball = 0, bad_geo = 0, bad_order = 0, bad_two = 0, checked = 0;
    fit_work *w = fit_work_alloc(m);
    for (size_t v = 0; v < m->nv; v += 7, checked++) {
        brute_dist(m, v, 1, hop);
        brute_dist(m, v, 0, geo);
        double e = nbhd_mean_edge(m, v);
        for (int k = 1; k <= 6; k++) {
            int n = nbhd_rings(&b, v, k);
            size_t want = 0;
            for (size_t i = 0; i < m->nv; i++)
                want += i != v && hop[i] <= k;
            int ok = n >= 0 && (size_t) n == want;
            for (int a = 0; ok && a < n; a++)
                ok = b.idx[a] != (int) v && hop[b.idx[a]] <= k && (a == 0 || hop[b.idx[a]] >= hop[b.idx[a - 1]]);
            bad_ring += !ok;
        }
        /* fit_ring2 and nbhd_rings(2): the same list in the same order. */
        int n2 = fit_ring2(w, v), m2 = nbhd_rings(&b, v, 2);
        bad_two += n2 != m2 || memcmp(w->idx, b.idx, (size_t) (n2 > 0 ? n2 : 0) * sizeof *b.idx) != 0;
        for (double r = 1.0; r <= 4.0; r += 1.5) {
            /* Geodesic ball: exactly the vertices at edge-path distance <= r e. */
            int n = nbhd_geodesic(&b, v, r);
            size_t want = 0;
            for (size_t i = 0; i < m->nv; i++)
                want += i != v && geo[i] <= r * e;
            int ok = n >= 0 && (size_t) n == want;
            for (int a = 0; ok && a < n; a++) {
                ok = b.idx[a] != (int) v && geo[b.idx[a]] <= r * e * (1 + 1e-12);
                bad_order += a > 0 && geo[b.idx[a]] < geo[b.idx[a - 1]] * (1 - 1e-12);
            }
            bad_geo += !ok;
            /* Euclidean ball: exactly the vertices within r e connected to v
             * through vertices within r e (brute force: relaxation restricted to
             * the ball, in hop), no duplicates.                                 */
            n = nbhd_ball(&b, v, r);
            vec3 P = v3_load(m->x + 3 * v);
            for (size_t i = 0; i < m->nv; i++)
                hop[i] = i == v ? 0.0 : INFINITY;
            for (int changed = 1; changed;) {
                changed = 0;
                for (size_t a = 0; a < m->nv; a++)
                    for (int k = m->ring_off[a]; isfinite(hop[a]) && k < m->ring_off[a + 1]; k++) {
                        int q = m->ring[k];
                        if (!isfinite(hop[q]) && v3_norm(v3_sub(v3_load(m->x + 3 * q), P)) <= r * e) {
                            hop[q] = 1.0;
                            changed = 1;
                        }
                    }
            }
            size_t inside = 0;
            for (size_t i = 0; i < m->nv; i++)
                inside += i != v && isfinite(hop[i]);
            ok = n >= 0 && (size_t) n == inside;
            for (int a = 0; ok && a < n; a++) {
                ok = b.idx[a] != (int) v && isfinite(hop[b.idx[a]]);
                for (int c = 0; ok && c < a; c++)
                    ok = b.idx[c] != b.idx[a];
            }
            bad_ball += !ok;
        }
    }
    CHECK(checked > 50);
    CHECK(bad_ring == 0);
    CHECK(bad_two == 0);
    CHECK(bad_geo == 0);
    CHECK(bad_order == 0);
    CHECK(bad_ball == 0);
    CHECK(b.cap > cap0 && b.grew > 0);  /* 6 rings outgrew the two-ring capacity */
    fit_work_free(w);
    free(hop);
    free(geo);
    nbhd_free(&b);
    mesh_free(m);
}

void test_fits(void)
{
    test_fits_nbhd();
    test_fits_rings();
    test_fits_poly();
    test_fits_exact();
    test_fits_iccm_sphere();
    test_fits_iccm_cylinder();
    test_fits_expgraph();
    test_fits_order();
}
