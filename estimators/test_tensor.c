/* test_tensor.c: the curvature-tensor estimators taubin, taubin_quad,
 * taubin_quad_beta, gi_cubic and rusinkiewicz.
 *   fan:          taubin_quad_beta is exact for exact samples at irregular angles
 *                 (k1, k2 to 1e-10, d1 to 1e-8), also after a rigid rotation; the
 *                 classic taubin is not (error > 1e-4).
 *   gi_cubic:     exact on a cubic graph z = p(x,y) with exact normals (1e-10),
 *                 also rotated.
 *   rusinkiewicz: sphere r = 2 with exact normals: k1, k2 within 1e-2 of 1/2, H > 0.
 *   consistency:  every estimator on the perturbed exp graph (h = 0.05, rho 0.3):
 *                 >= 99% finite interior vertices, k1 >= k2, |d1| = 1, d1 _|_ n,
 *                 H = (k1+k2)/2, K = k1 k2, a loose bound on the median H error,
 *                 and results identical with 1 and 3 threads.                   */
#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../harness/vec3.h"
#include "../surfaces/surface.h"
#include "estimator.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const tt_names[] = {"taubin", "taubin_quad", "taubin_quad_beta", "gi_cubic",
                                       "rusinkiewicz"};
#define TT_NEST ((int) (sizeof tt_names / sizeof tt_names[0]))


/* Run estimator name on (m, n) into freshly allocated, NaN-filled outputs. */
static int tt_run(const char *name, const mesh *m, const double *n, est_out *o)
{
    memset(o, 0, sizeof *o);
    const estimator *e = est_find(name);
    if (!e || e->kind != EST_TENSOR || !e->needs_normal) {
        hxt_fail_msg(__FILE__, __LINE__, "tensor estimator missing from the registry");
        return -1;
    }
    HX_ASSERT(est_out_alloc(e->kind, m->nv, o) == HX_OK);
    int rc = est_compute_default(e, m, n, o);
    CHECK(rc == HX_OK);
    return rc;
}

/* Rotation matrix from three angles (any fixed non-trivial rotation will do). */
static void tt_rotation(double a, double b, double c, double R[3][3])
{
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    double Q[3][3] = {{ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc},
                      {sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc},
                      {-sb, cb * sc, cb * cc}};
    memcpy(R, Q, sizeof Q);
}

static vec3 tt_apply(double R[3][3], vec3 p)
{
    return v3(R[0][0] * p.x + R[0][1] * p.y + R[0][2] * p.z, R[1][0] * p.x + R[1][1] * p.y + R[1][2] * p.z,
              R[2][0] * p.x + R[2][1] * p.y + R[2][2] * p.z);
}

/* Rotate positions and normals of a mesh in place. */
static void tt_rotate_all(double R[3][3], mesh *m, double *n)
{
    for (size_t i = 0; i < m->nv; i++) {
        v3_store(m->x + 3 * i, tt_apply(R, v3_load(m->x + 3 * i)));
        v3_store(n + 3 * i, tt_apply(R, v3_load(n + 3 * i)));
    }
}

/* sin of the angle between two lines (direction modulo sign). */
static double tt_line_sin(vec3 a, vec3 b) { return v3_norm(v3_cross(v3_unit(a), v3_unit(b))); }

/* Check k1, k2, d1 at vertex 0 against the truth to tol_k (relative) and tol_d. */
static void tt_check_vertex0(const est_out *o, double k1, double k2, vec3 d1, double tol_k, double tol_d)
{
    CHECK_CLOSE(o->k1[0], k1, tol_k);
    CHECK_CLOSE(o->k2[0], k2, tol_k);
    CHECK_CLOSE(o->H[0], 0.5 * (k1 + k2), tol_k);
    CHECK_CLOSE(o->K[0], k1 * k2, tol_k);
    CHECK_LE(tt_line_sin(v3_load(o->d1), d1), tol_d);
}

/* ---- taubin_quad_beta exact on a fan, classic taubin not ---------------------- */
static void tt_fan(void)
{
    /* Irregular directions: gaps 0.62 .. 1.23 rad, none near 45 or 90 degrees, and
     * none where kappa(phi) is near 0 (tu_fan's lift (1 - sqrt(1 - k^2 s^2)) / k
     * loses digits there: 3e-10 at k = -0.008).                                   */
    const double phi[7] = {0.2, 0.83, 1.45, 2.35, 3.18, 4.1, 5.25};
    const double s[7] = {1.0e-2, 1.3e-2, 0.7e-2, 1.1e-2, 0.9e-2, 1.4e-2, 0.8e-2};
    const double k1 = 1.7, k2 = -0.45, theta0 = 0.61;
    double kappa[7];
    for (int j = 0; j < 7; j++)
        kappa[j] = tu_euler_kappa(k1, k2, theta0, phi[j]);
    mesh *m = tu_fan(7, phi, kappa, s);
    double *n = tu_normals(m);
    vec3 dir = v3(cos(theta0), sin(theta0), 0.0);
    est_out o;

    /* Exact quadrature with the projected angles beta. */
    if (tt_run("taubin_quad_beta", m, n, &o) == HX_OK)
        tt_check_vertex0(&o, k1, k2, dir, 1e-10, 1e-8);
    est_out_free(&o);

    /* The classic area weights are not an exact quadrature. */
    if (tt_run("taubin", m, n, &o) == HX_OK) {
        double err = fmax(fabs(o.k1[0] - k1), fabs(o.k2[0] - k2));
        CHECK(err > 1e-4);
        CHECK(isfinite(err));
    }
    est_out_free(&o);

    /* A rigid rotation of positions and normal changes nothing (frame handling). */
    double R[3][3];
    tt_rotation(0.7, -1.9, 2.3, R);
    tt_rotate_all(R, m, n);
    if (tt_run("taubin_quad_beta", m, n, &o) == HX_OK)
        tt_check_vertex0(&o, k1, k2, tt_apply(R, dir), 1e-10, 1e-8);
    est_out_free(&o);
    free(n);
    mesh_free(m);
}

/* ---- gi_cubic exact on a cubic graph ------------------------------------------- */
/* z = A/2 x^2 + B xy + C/2 y^2 + D x^3 + E x^2 y + F x y^2 + G y^3. */
static const double tt_c[7] = {1.3, -0.4, -0.7, 0.9, -1.1, 0.6, 0.35};

static double tt_cubic(double x, double y, double *fx, double *fy)
{
    const double *c = tt_c;
    *fx = c[0] * x + c[1] * y + 3 * c[3] * x * x + 2 * c[4] * x * y + c[5] * y * y;
    *fy = c[1] * x + c[2] * y + c[4] * x * x + 2 * c[5] * x * y + 3 * c[6] * y * y;
    return 0.5 * c[0] * x * x + c[1] * x * y + 0.5 * c[2] * y * y + c[3] * x * x * x +
           c[4] * x * x * y + c[5] * x * y * y + c[6] * y * y * y;
}

static void tt_gi_cubic(void)
{
    const double phi[7] = {0.1, 0.95, 1.6, 2.7, 3.3, 4.4, 5.5};
    const double s[7] = {0.08, 0.12, 0.06, 0.1, 0.09, 0.13, 0.07};
    const double zero[7] = {0};
    mesh *m = tu_fan(7, phi, zero, s);
    double *n = tu_normals(m);
    /* Lift the ring onto the cubic graph, with its exact upward normals. */
    for (size_t i = 0; i < m->nv; i++) {
        double *p = m->x + 3 * i, fx, fy;
        p[2] = tt_cubic(p[0], p[1], &fx, &fy);
        v3_store(n + 3 * i, v3_unit(v3(-fx, -fy, 1.0)));
    }
    /* Truth at the origin (gradient 0): shape operator -[[A, B], [B, C]]. */
    double a = -tt_c[0], b = -tt_c[1], c = -tt_c[2];
    double mid = 0.5 * (a + c), rad = hypot(0.5 * (a - c), b);
    double k1 = mid + rad, k2 = mid - rad, th = 0.5 * atan2(2.0 * b, a - c);
    vec3 dir = v3(cos(th), sin(th), 0.0);
    est_out o;
    if (tt_run("gi_cubic", m, n, &o) == HX_OK)
        tt_check_vertex0(&o, k1, k2, dir, 1e-10, 1e-8);
    est_out_free(&o);

    /* The same after a rigid rotation (the local frame is no longer x, y). */
    double R[3][3];
    tt_rotation(-0.4, 1.2, 0.9, R);
    tt_rotate_all(R, m, n);
    if (tt_run("gi_cubic", m, n, &o) == HX_OK)
        tt_check_vertex0(&o, k1, k2, tt_apply(R, dir), 1e-10, 1e-8);
    est_out_free(&o);
    free(n);
    mesh_free(m);
}

/* ---- rusinkiewicz on a sphere -------------------------------------------------- */
static void tt_rusinkiewicz_sphere(void)
{
    mesh *m = tu_sphere(3, 2.0);
    double *n = tu_normals(m);
    for (size_t i = 0; i < m->nv; i++)
        v3_store(n + 3 * i, v3_unit(v3_load(m->x + 3 * i)));
    est_out o;
    if (tt_run("rusinkiewicz", m, n, &o) == HX_OK) {
        double worst = 0.0;
        size_t bad_h = 0;
        for (size_t i = 0; i < m->nv; i++) {
            double e = fmax(fabs(o.k1[i] - 0.5), fabs(o.k2[i] - 0.5));
            worst = isfinite(e) ? fmax(worst, e) : INFINITY;
            bad_h += !(o.H[i] > 0.0);
        }
        CHECK_LE(worst, 1e-2);
        CHECK_LE((double) bad_h, 0.0);
    }
    est_out_free(&o);
    free(n);
    mesh_free(m);
}

/* ---- consistency and sanity on the perturbed exp graph ------------------------ */
static int tt_cmp(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return (x > y) - (x < y);
}

/* got <= bound, with the estimator's name in the FAIL line. */
static void tt_le(int line, const char *est, const char *what, double got, double bound)
{
    char msg[160];
    snprintf(msg, sizeof msg, "%s: %s", est, what);
    hxt_report(got <= bound, __FILE__, line, msg, got, bound);
}

static void tt_consistency(void)
{
    const surface *sf = surf_find("expgraph");
    CHECK(sf != NULL);
    if (!sf)
        return;
    samp_opts so = {.h = 0.05, .rho = 0.3, .seed = 1, .p = {SAMP_DIAG_MAIN}};
    mesh *m = NULL;
    CHECK(samp_grid_mesh(sf, sf->par_default, &so, &m, NULL) == HX_OK);
    if (!m)
        return;
    /* Exact normals and truth at each vertex's (u, v). */
    double *n = malloc(3 * m->nv * sizeof *n), *Ht = malloc(m->nv * sizeof *Ht);
    HX_ASSERT(n && Ht);
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        sf->eval(sf->par_default, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(n + 3 * i, p.n, sizeof p.n);
        Ht[i] = p.H;
    }
    size_t interior = mesh_interior_count(m);
    /* Loose bounds on the median |H error| (median |H| is 0.029 here, so a sign
     * error fails): sanity against breakage, not accuracy claims.  The median, as
     * the raw tangent weights have rare huge outliers by design (docs/conventions.md); the
     * classic Taubin error is large by nature (paper Table 1).  Measured: 7.5e-3,
     * 8.3e-4, 8.3e-4, 4.4e-5, 5.1e-4.                                           */
    const double med_bound[TT_NEST] = {0.025, 0.004, 0.004, 4e-4, 0.003};
    double *err = malloc(m->nv * sizeof *err);
    HX_ASSERT(err != NULL);
    int nthr = omp_get_max_threads();
    for (int e = 0; e < TT_NEST; e++) {
        est_out o, o3;
        omp_set_num_threads(1);
        int rc = tt_run(tt_names[e], m, n, &o);
        omp_set_num_threads(3);
        int rc3 = tt_run(tt_names[e], m, n, &o3);
        omp_set_num_threads(nthr);
        if (rc == HX_OK && rc3 == HX_OK) {
            size_t finite = 0, bad_order = 0, bad_unit = 0, bad_tan = 0, bad_hk = 0;
            for (size_t i = 0; i < m->nv; i++) {
                if (m->vflag[i] != 0)
                    continue;
                vec3 d = v3_load(o.d1 + 3 * i);
                if (!isfinite(o.H[i]) || !isfinite(o.K[i]) || !isfinite(o.k1[i]) ||
                    !isfinite(o.k2[i]) || !isfinite(d.x) || !isfinite(d.y) || !isfinite(d.z))
                    continue;
                finite++;
                bad_order += !(o.k1[i] >= o.k2[i]);
                bad_unit += !(fabs(v3_norm(d) - 1.0) <= 1e-12);
                bad_tan += !(fabs(v3_dot(d, v3_load(n + 3 * i))) <= 1e-12);
                bad_hk += !hxt_close(o.H[i], 0.5 * (o.k1[i] + o.k2[i]), 1e-12) ||
                          !hxt_close(o.K[i], o.k1[i] * o.k2[i], 1e-12);
                err[finite - 1] = fabs(o.H[i] - Ht[i]);
            }
            const char *nm = tt_names[e];
            tt_le(__LINE__, nm, "non-finite interior vertices <= 1%", (double) (interior - finite),
                  0.01 * (double) interior);
            tt_le(__LINE__, nm, "vertices with k1 < k2", (double) bad_order, 0.0);
            tt_le(__LINE__, nm, "vertices with |d1| != 1", (double) bad_unit, 0.0);
            tt_le(__LINE__, nm, "vertices with <d1, n> != 0", (double) bad_tan, 0.0);
            tt_le(__LINE__, nm, "vertices with H, K inconsistent with k1, k2", (double) bad_hk, 0.0);
            qsort(err, finite, sizeof *err, tt_cmp);
            tt_le(__LINE__, nm, "median |H error| (loose bound)", finite ? err[finite / 2] : INFINITY,
                  med_bound[e]);
            /* Results do not depend on the thread count (bit for bit). */
            int same = memcmp(o.k1, o3.k1, m->nv * sizeof(double)) == 0 &&
                       memcmp(o.k2, o3.k2, m->nv * sizeof(double)) == 0 &&
                       memcmp(o.d1, o3.d1, 3 * m->nv * sizeof(double)) == 0;
            tt_le(__LINE__, nm, "results differ between 1 and 3 threads", same ? 0.0 : 1.0, 0.0);
        }
        est_out_free(&o);
        est_out_free(&o3);
    }
    free(err);
    free(Ht);
    free(n);
    mesh_free(m);
}

void test_tensor(void)
{
    tt_fan();
    tt_gi_cubic();
    tt_rusinkiewicz_sphere();
    tt_consistency();
}
