/* test_quadrature.c: the bounded exact quadratures stable_mean, stable_gauss,
 * stable_tensor and the Euler fit euler_fit (kernel harness/stablew.h).
 *   exact:     on fans (tu_fan) with exact normal curvatures of Euler's formula at
 *              irregular angles, including a gap of exactly 90 and of exactly 45
 *              degrees, a fan where sum tan beta ~ 0, and a grid-like fan on which
 *              the w~ system is rank deficient (fallback): H, K, k1, k2 to 1e-10,
 *              d1 modulo sign to 1e-8, for all four estimators; both w~ branches
 *              (quadrature and fallback) are exercised.
 *              The "near grid" and "90 and 45" fans have a full-rank w~ system that
 *              is declined (S_min < 0.2 S_max), the grid fan a rank-deficient one.
 *   raw:       the raw weights (tangent_beta or fan_tan_weights; tangent_gauss_beta)
 *              where sum tan beta ~ 0 (one gap of 96.4 degrees): H (K) error > 1e-6 or
 *              not finite, while the stable estimators are exact.  At a gap of exactly
 *              90 (45) degrees the raw weights are NOT the failure in floating point:
 *              tan overflows to ~1e16 at both ends of the gap, and the quotient tends
 *              to (k_j + k_{j+1}) / 2 = H (measured error ~1e-12); a vanishing sum of
 *              tangents, reached just above 90 degrees, is what breaks them.
 *   bounded:   1000 random fans (valence 5..9): the weights satisfy their equations
 *              to 1e-12, and max |w_j| < 10 whenever the largest gap is < 150 degrees
 *              (the raw tangent weights exceed that on some of the same fans); the
 *              w~ that stablew_gauss_weights would accept keep |w~ - w0| within the
 *              proven 1 / (0.2 sqrt m).
 *   deficient: valence 2, all directions equal modulo pi, or only two directions
 *              modulo pi: NaN (not zero, no crash), in the kernel and the estimators.
 *   expgraph:  perturbed exp graph (h = 0.05, rho = 0.3, exact normals): >= 99.9%
 *              finite interior values, max |H error| of stable_mean < 0.2 and < 1/10 of
 *              the raw tangent estimator's, K errors of the three K estimators < 0.2,
 *              stable_tensor's H = stable_mean's H (trace identity) to 1e-12, and
 *              results identical with 1 and 2 threads.                            */
#include "../harness/fan.h"
#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/stablew.h"
#include "../harness/test_util.h"
#include "../harness/vec3.h"
#include "../surfaces/surface.h"
#include "estimator.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#define TQ_DEG (HX_PI / 180.0)

static const char *const tq_names[] = {"stable_mean", "stable_gauss", "stable_tensor", "euler_fit"};
#define TQ_NEST 4


/* Run estimator e on (m, n) into NaN-filled outputs for the fields of its kind. */
static void tq_run(const estimator *e, const mesh *m, const double *n, est_out *o)
{
    HX_ASSERT(est_out_alloc(e->kind, m->nv, o) == HX_OK);
    CHECK(est_compute_default(e, m, n, o) == HX_OK);
}

static const estimator *tq_find(const char *name)
{
    const estimator *e = est_find(name);
    if (!e)
        hxt_fail_msg(__FILE__, __LINE__, "stable estimator missing from the registry");
    return e;
}

/* A test fan: angles phi (degrees), exact normal curvatures of Euler's formula. */
typedef struct {
    const char *what;
    int deg;
    double phi[12];
    int fallback;    /* expected: 1 if the w~ system is declined (Euler-fit branch) */
} tq_fan;

static const double tq_k1 = 2.385, tq_k2 = -0.731, tq_theta0 = 0.4123;

static mesh *tq_make_fan(int deg, const double *phi_rad)
{
    double kappa[12], s[12];
    for (int j = 0; j < deg; j++) {
        kappa[j] = tu_euler_kappa(tq_k1, tq_k2, tq_theta0, phi_rad[j]);
        s[j] = 1e-2 * (1.0 + 0.37 * sin(2.1 * j + 0.3));   /* irregular edge lengths */
    }
    return tu_fan(deg, phi_rad, kappa, s);
}

/* Largest sum tan beta ~ 0 fan: gaps (b0, b, b, b, b), b0 + 4b = 2pi, tan b0 + 4 tan b = 0. */
static double tq_singular_gap(void)
{
    double lo = 91.0 * TQ_DEG, hi = 119.0 * TQ_DEG;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        double f = tan(mid) + 4.0 * tan((2.0 * HX_PI - mid) / 4.0);
        if (f > 0.0)
            hi = mid;     /* tan b0 -> -inf just above 90 degrees, so f rises with b0 */
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

static void test_exact(void)
{
    tq_fan fans[] = {
        {"irregular 7", 7, {5.7, 51.6, 97.4, 136.7, 189.1, 252.1, 315.1}, 0},
        {"gap of exactly 90", 6, {0.0, 90.0, 151.3, 203.9, 262.0, 311.4}, 0},
        {"gap of exactly 45", 6, {17.2, 62.2, 131.9, 188.0, 241.5, 297.3}, 0},
        {"90 and 45 gaps", 7, {0.0, 90.0, 135.0, 180.0, 230.4, 275.0, 320.0}, 1},
        {"grid valence 6", 6, {0.0, 45.0, 90.0, 180.0, 225.0, 270.0}, 1},
        {"near grid", 6, {0.0, 45.0, 90.7, 180.4, 225.0, 270.3}, 1},
        {"valence 4 skew", 4, {10.0, 80.0, 200.0, 300.0}, 0},
        {"valence 9", 9, {3.0, 41.0, 77.0, 120.0, 161.0, 199.0, 243.0, 281.0, 322.0}, 0},
        {"sum tan beta ~ 0", 5, {0}, 0},
    };
    int nfan = (int) (sizeof fans / sizeof fans[0]);
    /* The last fan: one gap slightly above 90 degrees that cancels the other tangents. */
    double b0 = tq_singular_gap(), b = (360.0 - b0 / TQ_DEG) / 4.0;
    for (int j = 0; j < 5; j++)
        fans[nfan - 1].phi[j] = 12.5 + (j == 0 ? 0.0 : b0 / TQ_DEG + (j - 1) * b);

    const estimator *raw = est_find("tangent_beta");
    stablew_ws *ws = stablew_ws_alloc(12);
    HX_ASSERT(ws != NULL);
    double Ht = 0.5 * (tq_k1 + tq_k2), Kt = tq_k1 * tq_k2;
    vec3 d1t = v3(cos(tq_theta0), sin(tq_theta0), 0.0);
    for (int f = 0; f < nfan; f++) {
        double phi[12];
        for (int j = 0; j < fans[f].deg; j++)
            phi[j] = fans[f].phi[j] * TQ_DEG;
        mesh *m = tq_make_fan(fans[f].deg, phi);
        double *n = tu_normals(m);
        /* Which w~ branch the fan takes. */
        CHECK(stablew_load(ws, m, 0, n) == fans[f].deg);
        CHECK((stablew_gauss_weights(ws, fans[f].deg) != 0) == fans[f].fallback);
        for (int q = 0; q < TQ_NEST; q++) {
            const estimator *e = tq_find(tq_names[q]);
            if (!e)
                continue;
            est_out o;
            tq_run(e, m, n, &o);
            if (o.H)
                CHECK_CLOSE(o.H[0], Ht, 1e-10);
            if (o.K)
                CHECK_CLOSE(o.K[0], Kt, 1e-10);
            if (o.k1) {
                CHECK_CLOSE(o.k1[0], tq_k1, 1e-10);
                CHECK_CLOSE(o.k2[0], tq_k2, 1e-10);
                vec3 d1 = v3_load(o.d1);
                CHECK_CLOSE(v3_norm(d1), 1.0, 1e-12);
                CHECK_LE(v3_norm(v3_cross(d1, d1t)), 1e-8);
            }
            est_out_free(&o);
        }
        /* The raw tangent weights on the fan where their sum vanishes. */
        if (f == nfan - 1) {
            double Hraw;
            if (raw) {
                est_out o;
                tq_run(raw, m, n, &o);
                Hraw = o.H[0];
                est_out_free(&o);
            } else {
                double w[12];
                fan_tan_weights(5, ws->ang, 1.0, w);
                Hraw = 0.0;
                for (int j = 0; j < 5; j++)
                    Hraw += w[j] * ws->k[j];
            }
            CHECK(!isfinite(Hraw) || fabs(Hraw - Ht) > 1e-6);
            const estimator *rawK = est_find("tangent_gauss_beta");
            if (rawK) {
                est_out o;
                tq_run(rawK, m, n, &o);
                CHECK(!isfinite(o.K[0]) || fabs(o.K[0] - Kt) > 1e-6);
                est_out_free(&o);
            }
        }
        free(n);
        mesh_free(m);
    }
    stablew_ws_free(ws);
}

/* Equations of a weight set: sum w - 1 and the moments of its frequencies. */
static double tq_residual(int m, const double *phi, const double *w, int freq)
{
    double s0 = -1.0, c = 0.0, s = 0.0;
    for (int j = 0; j < m; j++) {
        s0 += w[j];
        c += w[j] * cos(freq * phi[j]);
        s += w[j] * sin(freq * phi[j]);
    }
    return fmax(fabs(s0), fmax(fabs(c), fabs(s)));
}

static void test_bounded(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 2385);
    stablew_ws *ws = stablew_ws_alloc(9);
    HX_ASSERT(r && ws);
    int nsmall = 0, rawbig = 0, nfull4 = 0, nacc4 = 0;
    double wmax = 0.0, res2 = 0.0, res4 = 0.0, dev4 = 0.0;
    for (int it = 0; it < 1000; it++) {
        /* Valence 5..9, gaps uniform in (0, 1] normalised to 2pi, random rotation. */
        int m = 5 + (int) gsl_rng_uniform_int(r, 5);
        double gap[9], phi[9], w[9], wt[9], wraw[9], sum = 0.0, big = 0.0;
        for (int j = 0; j < m; j++)
            sum += gap[j] = gsl_rng_uniform_pos(r);
        double p = 2.0 * HX_PI * gsl_rng_uniform(r);
        for (int j = 0; j < m; j++) {
            gap[j] *= 2.0 * HX_PI / sum;
            phi[j] = p;
            p += gap[j];
            big = fmax(big, gap[j]);
        }
        if (stablew_weights(ws, m, phi, STABLEW_F2, w) == 0)
            res2 = fmax(res2, tq_residual(m, phi, w, 2));
        else
            res2 = HUGE_VAL;
        if (stablew_weights(ws, m, phi, STABLEW_F4, wt) == 0) {
            nfull4++;
            res4 = fmax(res4, tq_residual(m, phi, wt, 4));
            /* Accepted w~ (S_min >= 0.2 S_max): |w~ - w0| <= 1 / (0.2 sqrt m). */
            if (ws->S[2] >= STABLEW_WT_RCOND * ws->S[0]) {
                double w0[9], d2 = 0.0;
                stablew_prior(m, phi, w0);
                for (int j = 0; j < m; j++)
                    d2 += (wt[j] - w0[j]) * (wt[j] - w0[j]);
                nacc4++;
                dev4 = fmax(dev4, sqrt(d2) * STABLEW_WT_RCOND * sqrt((double) m));
            }
        }
        if (big >= 150.0 * TQ_DEG)
            continue;
        nsmall++;
        fan_tan_weights(m, gap, 1.0, wraw);
        double amax = 0.0, rmax = 0.0;
        for (int j = 0; j < m; j++) {
            amax = fmax(amax, fabs(w[j]));
            rmax = fmax(rmax, isfinite(wraw[j]) ? fabs(wraw[j]) : HUGE_VAL);
        }
        wmax = fmax(wmax, isfinite(amax) ? amax : HUGE_VAL);
        rawbig += rmax >= 10.0;
    }
    CHECK(nsmall >= 500);
    CHECK(nfull4 >= 900);
    CHECK_LE(res2, 1e-12);
    CHECK_LE(res4, 1e-12);
    CHECK(nacc4 >= 300);
    CHECK_LE(dev4, 1.0);
    CHECK_LE(wmax, 10.0);
    CHECK(rawbig > 0);
    gsl_rng_free(r);
    stablew_ws_free(ws);
}

static void test_deficient(void)
{
    stablew_ws *ws = stablew_ws_alloc(8);
    HX_ASSERT(ws != NULL);
    double w[8], x[3];
    /* Kernel: valence 2; all directions equal modulo pi; F4 with directions equal mod pi/2. */
    double two[2] = {0.3, 1.9}, same[5] = {0.3, 0.3 + HX_PI, 0.3 + 2 * HX_PI, 0.3 - HX_PI, 0.3};
    double cross[4] = {0.3, 0.3 + HX_PI / 2, 0.3 + HX_PI, 0.3 + 1.5 * HX_PI};
    CHECK(stablew_weights(ws, 2, two, STABLEW_F2, w) == -1);
    CHECK(isnan(w[0]) && isnan(w[1]));
    CHECK(stablew_weights(ws, 5, same, STABLEW_F2, w) == -1);
    CHECK(isnan(w[0]) && isnan(w[4]));
    CHECK(stablew_euler(ws, 5, same, same, x) == -1);
    CHECK(isnan(x[0]) && isnan(x[1]) && isnan(x[2]));
    CHECK(stablew_weights(ws, 4, cross, STABLEW_F4, w) == -1);
    CHECK(isnan(w[3]));
    CHECK(stablew_weights(ws, 4, cross, STABLEW_F2, w) == -1); /* two directions mod pi */
    stablew_ws_free(ws);
    /* Estimators: fans whose directions are all equal, or only two, modulo pi. */
    double fan_same[4] = {0.2, 0.2 + HX_PI, 0.2 + 2 * HX_PI, 0.2 + 3 * HX_PI};
    double fan_two[4] = {0.2, 1.4, 0.2 + HX_PI, 1.4 + HX_PI};
    double *cases[2] = {fan_same, fan_two};
    for (int c = 0; c < 2; c++) {
        mesh *m = tq_make_fan(4, cases[c]);
        double *n = tu_normals(m);
        CHECK(m->vflag[0] == 0);
        for (int q = 0; q < TQ_NEST; q++) {
            const estimator *e = tq_find(tq_names[q]);
            if (!e)
                continue;
            est_out o;
            tq_run(e, m, n, &o);
            if (o.H)
                CHECK(isnan(o.H[0]));
            if (o.K)
                CHECK(isnan(o.K[0]));
            if (o.k1)
                CHECK(isnan(o.k1[0]) && isnan(o.k2[0]) && isnan(o.d1[0]));
            est_out_free(&o);
        }
        free(n);
        mesh_free(m);
    }
}

static void test_expgraph(void)
{
    const surface *s = surf_find("expgraph");
    if (!s) {
        hxt_fail_msg(__FILE__, __LINE__, "surface expgraph missing");
        return;
    }
    double par[SURF_MAXPAR];
    CHECK(surf_params(s, NULL, par) == HX_OK);
    samp_opts opts = {.h = 0.05, .rho = 0.3, .seed = 1, .p = {SAMP_DIAG_MAIN}};
    mesh *m = NULL;
    CHECK(samp_grid_mesh(s, par, &opts, &m, NULL) == HX_OK);
    if (!m)
        return;
    surf_point *tp = malloc(m->nv * sizeof *tp);
    double *n = malloc(3 * m->nv * sizeof *n);
    HX_ASSERT(tp && n);
    for (size_t i = 0; i < m->nv; i++) {
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &tp[i]);
        memcpy(n + 3 * i, tp[i].n, sizeof tp[i].n);
    }
    size_t ni = mesh_interior_count(m);
    double Hmean_max = NAN, *Hmean = NULL;
    for (int q = 0; q < TQ_NEST; q++) {
        const estimator *e = tq_find(tq_names[q]);
        if (!e)
            continue;
        est_out o;
        tq_run(e, m, n, &o);
        size_t finite = 0;
        double eH = 0.0, eK = 0.0;
        for (size_t i = 0; i < m->nv; i++) {
            if (m->vflag[i] != 0)
                continue;
            int ok = 1;
            if (o.H) {
                ok &= isfinite(o.H[i]);
                eH = fmax(eH, fabs(o.H[i] - tp[i].H));
            }
            if (o.K) {
                ok &= isfinite(o.K[i]);
                eK = fmax(eK, fabs(o.K[i] - tp[i].K));
            }
            if (o.k1)
                ok &= isfinite(o.k1[i]) && isfinite(o.k2[i]) && isfinite(o.d1[3 * i]);
            finite += (size_t) ok;
        }
        CHECK((double) finite >= 0.999 * (double) ni);
        if (o.K)
            CHECK_LE(eK, 0.2);
        if (q == 0) {
            CHECK_LE(eH, 0.2);
            Hmean_max = eH;
            Hmean = o.H;
            o.H = NULL;
        }
        if (q == 2 && Hmean) {
            /* trace M = H: the tensor's H is stable_mean's. */
            double d = 0.0;
            for (size_t i = 0; i < m->nv; i++)
                if (m->vflag[i] == 0)
                    d = fmax(d, fabs(o.H[i] - Hmean[i]));
            CHECK_LE(d, 1e-12);
            /* Same results with one thread and two. */
            int nt = omp_get_max_threads();
            est_out o1;
            omp_set_num_threads(1);
            tq_run(e, m, n, &o1);
            omp_set_num_threads(2);
            est_out o2;
            tq_run(e, m, n, &o2);
            omp_set_num_threads(nt);
            CHECK(memcmp(o1.k1, o2.k1, m->nv * sizeof(double)) == 0);
            CHECK(memcmp(o1.d1, o2.d1, 3 * m->nv * sizeof(double)) == 0);
            est_out_free(&o1);
            est_out_free(&o2);
        }
        est_out_free(&o);
    }
    /* The raw tangent weights on the same mesh: much larger worst case. */
    const estimator *raw = est_find("tangent");
    if (raw && isfinite(Hmean_max)) {
        est_out o;
        tq_run(raw, m, n, &o);
        double eH = 0.0;
        for (size_t i = 0; i < m->nv; i++)
            if (m->vflag[i] == 0)
                eH = fmax(eH, isfinite(o.H[i]) ? fabs(o.H[i] - tp[i].H) : HUGE_VAL);
        CHECK_LE(10.0 * Hmean_max, eH);
        est_out_free(&o);
    }
    free(Hmean);
    free(tp);
    free(n);
    mesh_free(m);
}

void test_quadrature(void)
{
    test_exact();
    test_bounded();
    test_deficient();
    test_expgraph();
}
