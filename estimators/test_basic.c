/* test_basic.c: exactness facts of the basic estimators (normals, projected-angle
 * tangent weights, angle defect, cotangent H on spheres) and of harness/fan.c.
 *   - Max's normals are exact on a sphere for any mesh (Max 1999); area normals are not.
 *   - tangent weights with exact k_j and exact beta_j give H exactly (Theorem 3.2),
 *     and the Gaussian quadrature gives K = k1 k2 exactly (Theorem 3.3); a uniform
 *     average of the same k_j does not.
 *   - angle defects satisfy discrete Gauss-Bonnet: sum_i K_i A_i = 2 pi chi.
 *   - cotangent H on a sphere is positive (orientation) and near 1/r.
 *   - every normal estimator agrees with the exact normal on a perturbed graph.   */
#include "estimator.h"

#include "../harness/cotan.h"
#include "../harness/fan.h"
#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../surfaces/surface.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const normal_names[] = {"normal_uniform", "normal_area", "normal_angle",
                                           "normal_max", "normal_meancurv", NULL};

/* Largest angle (radians) between estimated normals and x/|x| over all vertices;
 * a non-finite normal counts as pi.                                               */
static double sphere_normal_error(const mesh *m, const double *n)
{
    double worst = 0.0;
    for (size_t i = 0; i < m->nv; i++) {
        vec3 e = v3_load(n + 3 * i), t = v3_unit(v3_load(m->x + 3 * i));
        double err = v3_angle(e, t);
        if (!isfinite(err))
            err = HX_PI;
        worst = fmax(worst, err);
    }
    return worst;
}

/* tu_sphere(level, r) with every vertex moved by 0.3 mean edge lengths in a random
 * direction and projected back onto the sphere: an irregular mesh on the sphere.  */
static mesh *basic_sphere(int level, double r, unsigned long seed)
{
    mesh *m = tu_sphere(level, r);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    double step = 0.3 * mesh_mean_edge(m);
    for (size_t i = 0; i < m->nv; i++) {
        double d[3];
        gsl_ran_dir_3d(rng, d, d + 1, d + 2);
        vec3 p = v3_axpy(step, v3_load(d), v3_load(m->x + 3 * i));
        v3_store(m->x + 3 * i, v3_scale(v3_unit(p), r));
    }
    gsl_rng_free(rng);
    return m;
}

/* Max's normals exact on a sphere, whatever the mesh; the others are not. */
static void test_max_sphere(void)
{
    mesh *m = basic_sphere(3, 1.7, 20240611UL);
    for (int k = 0; normal_names[k]; k++) {
        double *n = tu_run(normal_names[k], m, NULL, (double) NAN);
        if (!n)
            continue;
        double err = sphere_normal_error(m, n);
        if (strcmp(normal_names[k], "normal_max") == 0)
            CHECK_LE(err, 1e-12);
        else
            CHECK(err > 1e-8 && err < 0.2); /* close, not exact: the test distinguishes */
        free(n);
    }
    mesh_free(m);
}

/* A 7-neighbour fan with irregular tangent directions, lengths and exact normal
 * curvatures kappa(phi_j) of a surface with k1, k2, theta0.  Gaps avoid 45 and 90
 * degrees by 5 degrees so tan(2 beta) stays finite.                                */
enum { FAN_DEG = 7 };
static const double fan_k1 = 2.385, fan_k2 = -0.713, fan_theta0 = 0.4172;

static mesh *basic_fan(double *gap, double *kappa)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 77UL);
    double phi[FAN_DEG], s[FAN_DEG], deg = HX_PI / 180.0;
    int ok = 0;
    while (!ok) {
        double sum = 0.0;
        for (int j = 0; j < FAN_DEG; j++)
            sum += gap[j] = 0.4 + 1.2 * gsl_rng_uniform(rng);
        ok = 1;
        for (int j = 0; j < FAN_DEG; j++) {
            gap[j] *= 2.0 * HX_PI / sum;
            ok &= fabs(gap[j] - 45 * deg) > 5 * deg && fabs(gap[j] - 90 * deg) > 5 * deg;
        }
    }
    phi[0] = 2.0 * HX_PI * gsl_rng_uniform(rng);
    for (int j = 1; j < FAN_DEG; j++)
        phi[j] = phi[j - 1] + gap[j - 1];
    for (int j = 0; j < FAN_DEG; j++) {
        kappa[j] = tu_euler_kappa(fan_k1, fan_k2, fan_theta0, phi[j]);
        s[j] = 0.1 + 0.2 * gsl_rng_uniform(rng); /* |k s| < 1, mild cancellation in tu_fan */
    }
    gsl_rng_free(rng);
    return tu_fan(FAN_DEG, phi, kappa, s);
}

/* harness/fan.c reproduces the fan's exact k_j and beta_j; alpha_j differ. */
static void test_fan_load(void)
{
    double gap[FAN_DEG], kappa[FAN_DEG], k[FAN_DEG], ang[FAN_DEG], t[3 * FAN_DEG];
    mesh *m = basic_fan(gap, kappa);
    double *n = tu_normals(m);
    CHECK(fan_load(m, 0, n, 1, k, ang, t, m->max_valence) == FAN_DEG);
    double dk = 0.0, db = 0.0, dt = 0.0;
    for (int j = 0; j < FAN_DEG; j++) {
        dk = fmax(dk, fabs(k[j] - kappa[j]));
        db = fmax(db, fabs(ang[j] - gap[j]));
        dt = fmax(dt, fabs(t[3 * j + 2]) + fabs(hypot(t[3 * j], t[3 * j + 1]) - 1.0));
    }
    CHECK_LE(dk, 1e-12);
    CHECK_LE(db, 1e-13);
    CHECK_LE(dt, 1e-15);
    CHECK(fan_load(m, 0, n, 0, k, ang, NULL, m->max_valence) == FAN_DEG);
    double da = 0.0;
    for (int j = 0; j < FAN_DEG; j++)
        da = fmax(da, fabs(ang[j] - gap[j]));
    CHECK(da > 1e-8);                               /* alpha is not beta off the plane */
    CHECK(fan_load(m, 1, n, 1, k, ang, NULL, m->max_valence) == -1);  /* boundary */
    CHECK(fan_load(m, 0, n, 1, k, ang, NULL, FAN_DEG - 1) == -1);      /* too small */
    /* Weights sum to one. */
    double w[FAN_DEG], sw = 0.0;
    fan_load(m, 0, n, 1, k, ang, NULL, m->max_valence);
    fan_tan_weights(FAN_DEG, ang, 2.0, w);
    for (int j = 0; j < FAN_DEG; j++)
        sw += w[j];
    CHECK_CLOSE(sw, 1.0, 1e-13);
    free(n);
    mesh_free(m);
}

/* Theorems 3.2 and 3.3 with exact k_j and beta_j: H and K exact. */
static void test_tangent_beta_exact(void)
{
    double gap[FAN_DEG], kappa[FAN_DEG];
    mesh *m = basic_fan(gap, kappa);
    double *n = tu_normals(m);
    double *H = tu_run("tangent_beta", m, n, (double) NAN);
    double *K = tu_run("tangent_gauss_beta", m, n, (double) NAN);
    double uniform = 0.0;
    for (int j = 0; j < FAN_DEG; j++)
        uniform += kappa[j] / FAN_DEG;
    if (H) {
        CHECK_CLOSE(H[0], 0.5 * (fan_k1 + fan_k2), 1e-12);
        CHECK(fabs(uniform - 0.5 * (fan_k1 + fan_k2)) > 1e-6);
        CHECK(isnan(H[1]));                         /* boundary vertex */
    }
    if (K) {
        CHECK_CLOSE(K[0], fan_k1 * fan_k2, 1e-10);
        CHECK(isnan(K[1]));
    }
    free(H);
    free(K);
    free(n);
    mesh_free(m);
}

/* sum_i K_i A_i over a closed mesh, A_i the area the estimator divides by
 * (recomputed through harness/cotan.c).                                           */
static double gauss_bonnet(const char *name, const mesh *m, int mixed)
{
    double *K = tu_run(name, m, NULL, (double) NAN);
    if (!K)
        return (double) NAN;
    double total = 0.0;
    for (size_t i = 0; i < m->nv; i++) {
        cotan_sums c;
        HX_ASSERT(cotan_vertex(m, i, &c) == 0);
        total += K[i] * (mixed ? c.A_mixed : c.A_voronoi);
    }
    free(K);
    return total;
}

static void test_gauss_bonnet(void)
{
    mesh *m = basic_sphere(2, 1.3, 31UL);   /* irregular: mixed and Voronoi areas differ */
    CHECK_CLOSE(gauss_bonnet("angle_defect_mixed", m, 1), 4.0 * HX_PI, 1e-10);
    CHECK_CLOSE(gauss_bonnet("angle_defect_voronoi", m, 0), 4.0 * HX_PI, 1e-10);
    mesh_free(m);
    /* A torus (chi = 0), if another helper has registered one. */
    const surface *s = surf_find("torus");
    if (!s)
        return;
    double par[SURF_MAXPAR];
    samp_opts o = {.h = 0, .nu = 24, .nv = 16, .rho = 0.3, .seed = 5, .p = {SAMP_DIAG_MAIN}};
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    HX_ASSERT(samp_grid_mesh(s, par, &o, &m, NULL) == HX_OK);
    CHECK(mesh_interior_count(m) == m->nv);
    CHECK_CLOSE(gauss_bonnet("angle_defect_mixed", m, 1), 0.0, 1e-10);
    CHECK_CLOSE(gauss_bonnet("angle_defect_voronoi", m, 0), 0.0, 1e-10);
    mesh_free(m);
}

/* Cotangent mean curvature on a sphere: positive (orientation) and close to 1/r, on
 * the icosphere and on an irregular mesh of the sphere, where only Xu's Voronoi
 * variant stays close (it converges on spheres for any mesh, Langer et al. Sec. 1.1;
 * the mixed area does not).                                                        */
static void test_cotan_sphere(void)
{
    const double r = 1.7;
    const char *names[] = {"cotan_voronoi", "cotan_mixed"};
    for (int irregular = 0; irregular < 2; irregular++) {
        mesh *m = irregular ? basic_sphere(3, r, 99UL) : tu_sphere(3, r);
        for (int k = 0; k < 2; k++) {
            double *H = tu_run(names[k], m, NULL, (double) NAN);
            if (!H)
                continue;
            double lo = INFINITY, worst = 0.0;
            for (size_t i = 0; i < m->nv; i++) {
                lo = fmin(lo, H[i]);
                worst = fmax(worst, isfinite(H[i]) ? fabs(H[i] * r - 1.0) : INFINITY);
            }
            CHECK(lo > 0.0);
            if (!irregular)
                CHECK_LE(worst, 1e-4);
            else if (k == 0)
                CHECK_LE(worst, 1e-2);      /* Voronoi area: still close (0.2% here) */
            else
                CHECK(worst > 1e-2);        /* mixed area: not (35% here) */
            free(H);
        }
        mesh_free(m);
    }
}

/* Normals on a perturbed graph: like the exact normal (positive dot, < 0.1 rad). */
static void test_normals_graph(void)
{
    const surface *s = surf_find("expgraph");
    if (!s) {
        hxt_fail_msg(__FILE__, __LINE__, "surface expgraph missing");
        return;
    }
    double par[SURF_MAXPAR];
    samp_opts o = {.h = 0.1, .rho = 0.3, .seed = 3, .p = {SAMP_DIAG_MAIN}};
    mesh *m;
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    HX_ASSERT(samp_grid_mesh(s, par, &o, &m, NULL) == HX_OK);
    for (int k = 0; normal_names[k]; k++) {
        double *n = tu_run(normal_names[k], m, NULL, (double) NAN);
        if (!n)
            continue;
        double min_dot = INFINITY, worst = 0.0;
        size_t boundary_finite = 0, boundary = 0, interior = 0, far = 0;
        for (size_t i = 0; i < m->nv; i++) {
            vec3 e = v3_load(n + 3 * i);
            if (m->vflag[i] != 0) {
                boundary++;
                boundary_finite += isfinite(e.x) && isfinite(e.y) && isfinite(e.z);
                continue;
            }
            surf_point p;
            s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
            vec3 t = v3_load(p.n);
            double d = v3_dot(e, t), err = v3_angle(e, t);
            min_dot = fmin(min_dot, isfinite(d) ? d : -INFINITY);
            worst = fmax(worst, isfinite(err) ? err : INFINITY);
            interior++;
            far += !(err <= 0.1);
        }
        CHECK(min_dot > 0.0);
        if (strcmp(normal_names[k], "normal_meancurv") != 0) {
            CHECK_LE(worst, 0.1);
            /* Face averages have boundary normals too (open fans). */
            CHECK(boundary > 0 && boundary_finite == boundary);
        } else {
            /* The mean curvature vector's direction is only as good as |H| is large
             * against its O(h) error (Theorem 2.3 bounds k - H n, not the angle), so
             * near the curve H = 0 and on coarse perturbed fans single vertices are
             * far off (max about 1.5 rad here, also at smaller h); most are close. */
            CHECK_LE((double) far, 0.1 * (double) interior);
            CHECK(boundary > 0 && boundary_finite == 0);
        }
        free(n);
    }
    mesh_free(m);
}

void test_basic(void)
{
    test_max_sphere();
    test_fan_load();
    test_tangent_beta_exact();
    test_gauss_bonnet();
    test_cotan_sphere();
    test_normals_graph();
}
