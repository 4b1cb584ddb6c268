/* test_closest.c: closest points on the analytic surfaces (group closest).
 *
 * For every registered surface (default parameters), with a fixed generator:
 *  - 300 parameter points uv inside the domain and x = X(uv) + t n(uv), |t| <= 0.01
 *    (half of them |t| log-uniform from 1e-9; all below every surface's reach: the smallest radius of curvature of the nine
 *    is about 0.3, the ellipsoid's c^2/a): without a hint, the closest point is uv
 *    again (mod periods) to 1e-10, dist = |t| to 1e-12, status 0, and the truth
 *    equals eval(uv) (H, K, k1, k2, x, n to 1e-9; d1 up to sign off umbilics);
 *  - with the exact hint, the same, and a point on the surface (t = 0) gives
 *    dist 0 exactly; without the hint its dist is round-off (<= 1e-14);
 *  - 60 points anywhere in the surface's bounding box widened by 0.5: status 0
 *    or 1 and dist no larger than the brute-force minimum over a 401 x 401 sample
 *    of the domain (the global start finds the global minimum), and the returned
 *    point is stationary: x - X is along n (status 0);
 *  - a point beyond a non-periodic edge is clamped (status 1, u on the bound; at
 *    a corner both); NaN input gives status 2 with NaN uv, dist and truth;
 *  - spherical surfaces: X(u + pi, pi - v) = X(u, v) (closest.c relies on it), and
 *    points over the poles (beyond the band, down to 1e-3 from a pole) project
 *    with status 0 to uv within 1e-9 (the u of a point 1e-3 from the pole is
 *    ill-conditioned by 1/cos v);
 *  - every returned uv lies in the domain (periodic coordinates wrapped).      */
#include "closest.h"
#include "hx.h"
#include "hxtest.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NPT 300

/* max that keeps a NaN (fmax drops it, which would hide a failed point) */
static double worse(double a, double b)
{
    return isnan(a) ? a : (isnan(b) || b > a) ? b : a;
}

static double wrapd(double a, double L)
{
    /* the difference a mod L, in [-L/2, L/2] */
    return a - L * round(a / L);
}

/* Parameter-space distance between uv and w, periodic directions mod their period. */
static double uv_err(const surface *s, const double *uv, const double *w)
{
    double du = uv[0] - w[0], dv = uv[1] - w[1];
    if (s->periodic_u)
        du = wrapd(du, s->u1 - s->u0);
    if (s->periodic_v)
        dv = wrapd(dv, s->v1 - s->v0);
    return worse(fabs(du), fabs(dv));
}

/* Returned parameter points outside the domain (periodic: [u0, u1); spherical
 * latitude: [-pi/2, pi/2]); failed points (NaN) are not counted here. */
static int out_of_domain(const surface *s, const double *uv, size_t n)
{
    double v0 = s->spherical ? -0.5 * HX_PI : s->v0, v1 = s->spherical ? 0.5 * HX_PI : s->v1;
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        double u = uv[2 * i], v = uv[2 * i + 1];
        if (isnan(u) && isnan(v))
            continue;
        bad += !(u >= s->u0 && (s->periodic_u ? u < s->u1 : u <= s->u1));
        bad += !(v >= v0 && (s->periodic_v ? v < v1 : v <= v1));
    }
    return bad;
}

static double truth_err(const surf_point *a, const surf_point *b)
{
    double e = worse(worse(fabs(a->H - b->H), fabs(a->K - b->K)),
                     worse(fabs(a->k1 - b->k1), fabs(a->k2 - b->k2)));
    for (int c = 0; c < 3; c++)
        e = worse(e, worse(fabs(a->x[c] - b->x[c]), fabs(a->n[c] - b->n[c])));
    if (fabs(b->k1 - b->k2) > 1e-3) {
        double d = fabs(a->d1[0] * b->d1[0] + a->d1[1] * b->d1[1] + a->d1[2] * b->d1[2]);
        e = worse(e, 1.0 - d);
    }
    return e;
}

static void report(const char *what, const surface *s, double got, double bound, int line)
{
    char msg[256];
    int ok = got <= bound;
    snprintf(msg, sizeof msg, "%s on %s: %.3g (bound %.3g)", what, s->name, got, bound);
    if (!ok)
        hxt_fail_msg(__FILE__, line, msg);
    else
        hxt_report(1, __FILE__, line, msg, got, bound);
}

static void near_points(const surface *s, const double *par, gsl_rng *rng)
{
    double *uv0 = malloc(2 * NPT * sizeof *uv0), *x = malloc(3 * NPT * sizeof *x);
    double *t = malloc(NPT * sizeof *t), *uv = malloc(2 * NPT * sizeof *uv);
    double *dist = malloc(NPT * sizeof *dist);
    surf_point *p = malloc(NPT * sizeof *p), *q = malloc(NPT * sizeof *q);
    unsigned char *st = malloc(NPT);
    HX_ASSERT(uv0 && x && t && uv && dist && p && q && st);
    /* Inside the domain, 2% away from non-periodic edges. */
    double mu = s->periodic_u ? 0.0 : 0.02 * (s->u1 - s->u0);
    double mv = s->periodic_v ? 0.0 : 0.02 * (s->v1 - s->v0);
    for (int i = 0; i < NPT; i++) {
        uv0[2 * i] = s->u0 + mu + (s->u1 - s->u0 - 2 * mu) * gsl_rng_uniform(rng);
        uv0[2 * i + 1] = s->v0 + mv + (s->v1 - s->v0 - 2 * mv) * gsl_rng_uniform(rng);
        /* half uniform in [-0.01, 0.01], half log-uniform in [1e-9, 1e-2] with a
         * random sign (tiny offsets, where the decrease of f is below its
         * round-off before the gradient is) */
        if (i % 2 == 0)
            t[i] = 0.02 * (gsl_rng_uniform(rng) - 0.5);
        else
            t[i] = (gsl_rng_uniform(rng) < 0.5 ? -1.0 : 1.0) * pow(10.0, -9.0 + 7.0 * gsl_rng_uniform(rng));
        s->eval(par, uv0[2 * i], uv0[2 * i + 1], q + i);
        for (int c = 0; c < 3; c++)
            x[3 * i + c] = q[i].x[c] + t[i] * q[i].n[c];
    }
    for (int hint = 0; hint < 2; hint++) {
        CHECK(closest_points(s, par, NPT, x, hint ? uv0 : NULL, uv, p, dist, st) == HX_OK);
        double eu = 0.0, ed = 0.0, et = 0.0;
        int bad = 0;
        for (int i = 0; i < NPT; i++) {
            bad += st[i] != CLOSEST_OK;
            eu = worse(eu, uv_err(s, uv + 2 * i, uv0 + 2 * i));
            ed = worse(ed, fabs(dist[i] - fabs(t[i])));
            et = worse(et, truth_err(p + i, q + i));
            /* the truth is exactly eval at the returned uv */
            surf_point e;
            s->eval(par, uv[2 * i], uv[2 * i + 1], &e);
            bad += memcmp(&e, p + i, sizeof e) != 0;
        }
        char what[64];
        snprintf(what, sizeof what, "near points%s: status or truth mismatches", hint ? " (hint)" : "");
        report(what, s, bad, 0, __LINE__);
        report("near points: uv out of the domain", s, out_of_domain(s, uv, NPT), 0, __LINE__);
        report(hint ? "uv error (hint)" : "uv error", s, eu, 1e-10, __LINE__);
        report(hint ? "dist - |t| (hint)" : "dist - |t|", s, ed, 1e-12, __LINE__);
        report(hint ? "truth error (hint)" : "truth error", s, et, 1e-9, __LINE__);
    }
    /* On the surface. */
    for (int i = 0; i < NPT; i++)
        memcpy(x + 3 * i, q[i].x, sizeof q[i].x);
    CHECK(closest_points(s, par, NPT, x, uv0, uv, p, dist, st) == HX_OK);
    double dmax = 0.0;
    for (int i = 0; i < NPT; i++)
        dmax = worse(dmax, dist[i] + (st[i] != CLOSEST_OK));
    report("dist of points on the surface (hint)", s, dmax, 0.0, __LINE__);
    CHECK(closest_points(s, par, NPT, x, NULL, uv, NULL, dist, st) == HX_OK);
    dmax = 0.0;
    for (int i = 0; i < NPT; i++)
        dmax = worse(dmax, dist[i] + (st[i] != CLOSEST_OK));
    report("dist of points on the surface", s, dmax, 1e-14, __LINE__);
    free(uv0);
    free(x);
    free(t);
    free(uv);
    free(dist);
    free(p);
    free(q);
    free(st);
}

/* Points anywhere near the surface against a brute-force sample of the domain. */
#define NB 401
static void far_points(const surface *s, const double *par, gsl_rng *rng)
{
    enum { NF = 60 };
    double lo0 = s->u0, lo1 = s->v0, hi0 = s->u1, hi1 = s->v1;
    if (s->spherical) {
        lo1 = -0.5 * HX_PI;
        hi1 = 0.5 * HX_PI;
    }
    double *sx = malloc(3 * (size_t) NB * NB * sizeof *sx);
    HX_ASSERT(sx);
    double bl[3] = {INFINITY, INFINITY, INFINITY}, bh[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int j = 0; j < NB; j++)
        for (int i = 0; i < NB; i++) {
            surf_point e;
            s->eval(par, lo0 + (hi0 - lo0) * i / (NB - 1), lo1 + (hi1 - lo1) * j / (NB - 1), &e);
            memcpy(sx + 3 * ((size_t) j * NB + i), e.x, sizeof e.x);
            for (int c = 0; c < 3; c++) {
                bl[c] = fmin(bl[c], e.x[c]);
                bh[c] = fmax(bh[c], e.x[c]);
            }
        }
    double x[3 * NF], uv[2 * NF], dist[NF];
    surf_point p[NF];
    unsigned char st[NF];
    for (int i = 0; i < NF; i++)
        for (int c = 0; c < 3; c++)
            x[3 * i + c] = bl[c] - 0.5 + (bh[c] - bl[c] + 1.0) * gsl_rng_uniform(rng);
    CHECK(closest_points(s, par, NF, x, NULL, uv, p, dist, st) == HX_OK);
    int bad = 0, clamped = 0;
    double excess = 0.0, tang = 0.0;
    for (int i = 0; i < NF; i++) {
        const double *y = x + 3 * i;
        double b = INFINITY;
        for (size_t k = 0; k < (size_t) NB * NB; k++) {
            const double *z = sx + 3 * k;
            double d2 = (z[0] - y[0]) * (z[0] - y[0]) + (z[1] - y[1]) * (z[1] - y[1]) +
                        (z[2] - y[2]) * (z[2] - y[2]);
            b = d2 < b ? d2 : b;
        }
        bad += st[i] == CLOSEST_FAILED;
        clamped += st[i] == CLOSEST_CLAMPED;
        excess = worse(excess, dist[i] - sqrt(b));
        if (st[i] == CLOSEST_OK) {
            /* stationary: x - X along n */
            double r[3], rn = 0.0, rt = 0.0;
            for (int c = 0; c < 3; c++) {
                r[c] = y[c] - p[i].x[c];
                rn += r[c] * p[i].n[c];
            }
            for (int c = 0; c < 3; c++)
                rt += (r[c] - rn * p[i].n[c]) * (r[c] - rn * p[i].n[c]);
            tang = worse(tang, sqrt(rt));
        }
    }
    report("far points: failed", s, bad, 0, __LINE__);
    report("far points: uv out of the domain", s, out_of_domain(s, uv, NF), 0, __LINE__);
    report("far points: dist - brute-force minimum", s, excess, 1e-12, __LINE__);
    report("far points: tangential residual", s, tang, 1e-12, __LINE__);
    if (s->periodic_u && (s->periodic_v || s->spherical))
        report("far points: clamped on a surface without boundary", s, clamped, 0, __LINE__);
    free(sx);
}

static void edges(void)
{
    /* Beyond the edge u = u1 of expgraph (eval is defined there), and a corner. */
    const surface *s = surf_find("expgraph");
    double par[SURF_MAXPAR];
    HX_ASSERT(s && surf_params(s, NULL, par) == HX_OK);
    surf_point e;
    double x[9], uv[6], dist[3];
    unsigned char st[3];
    s->eval(par, s->u1 + 0.1, 0.3, &e);
    memcpy(x, e.x, sizeof e.x);
    s->eval(par, s->u0 - 0.2, s->v1 + 0.15, &e);
    memcpy(x + 3, e.x, sizeof e.x);
    s->eval(par, 0.0, s->v0 - 0.1, &e);
    for (int c = 0; c < 3; c++)
        x[6 + c] = e.x[c] + 0.05 * e.n[c];
    CHECK(closest_points(s, par, 3, x, NULL, uv, NULL, dist, st) == HX_OK);
    CHECK(st[0] == CLOSEST_CLAMPED && uv[0] == s->u1 && uv[1] > s->v0 && uv[1] < s->v1);
    CHECK(st[1] == CLOSEST_CLAMPED && uv[2] == s->u0 && uv[3] == s->v1);
    CHECK(st[2] == CLOSEST_CLAMPED && uv[5] == s->v0);
    CHECK(dist[0] > 0.05 && dist[1] > 0.1 && dist[2] > 0.05);
    /* On the clamped edge the residual has no component along the free direction. */
    s->eval(par, uv[0], uv[1], &e);
    double xv[3], h = 1e-6, r = 0.0;
    surf_point a, b;
    s->eval(par, uv[0], uv[1] + h, &a);
    s->eval(par, uv[0], uv[1] - h, &b);
    for (int c = 0; c < 3; c++) {
        xv[c] = (a.x[c] - b.x[c]) / (2 * h);
        r += (x[c] - e.x[c]) * xv[c];
    }
    CHECK_LE(fabs(r), 1e-9);
    /* Non-finite input. */
    double y[6] = {NAN, 0.0, 0.0, 0.0, INFINITY, 0.0};
    surf_point p[2];
    CHECK(closest_points(s, par, 2, y, NULL, uv, p, dist, st) == HX_OK);
    for (int i = 0; i < 2; i++)
        CHECK(st[i] == CLOSEST_FAILED && isnan(uv[2 * i]) && isnan(uv[2 * i + 1]) && isnan(dist[i]) &&
              isnan(p[i].H) && isnan(p[i].x[0]));
    /* A bad shape parameter is refused. */
    const surface *t = surf_find("torus");
    double tp[2] = {1.0, 2.0};
    int q = hx_set_quiet(1);
    CHECK(closest_points(t, tp, 1, x, NULL, uv, NULL, NULL, NULL) == HX_EINVAL);
    hx_set_quiet(q);
    size_t cnt[3];
    unsigned char sv[5] = {0, 1, 2, 2, 0};
    closest_status_counts(sv, 5, cnt);
    CHECK(cnt[0] == 2 && cnt[1] == 1 && cnt[2] == 2);
}

static void spherical(const surface *s, const double *par, gsl_rng *rng)
{
    double worst = 0.0;
    for (int i = 0; i < 50; i++) {
        double u = 2 * HX_PI * gsl_rng_uniform(rng), v = HX_PI * (gsl_rng_uniform(rng) - 0.5);
        surf_point a, b;
        s->eval(par, u, v, &a);
        s->eval(par, u + HX_PI, HX_PI - v, &b);
        for (int c = 0; c < 3; c++)
            worst = worse(worst, fabs(a.x[c] - b.x[c]));
    }
    report("X(u + pi, pi - v) - X(u, v)", s, worst, 1e-14, __LINE__);
    /* Over the poles, beyond the band: latitude 1.45 and -1.5, near a pole, and
     * next to the poles (1e-3 away), where the start is the pole's sample at
     * u = 0 and the step crosses the pole (the reflection in closest.c). */
    enum { NP = 7 };
    double uv0[2 * NP] = {0.7, 1.45, 4.0, -1.5, 2.0, 1.56, 2.0, 1.5698, 4.0, -1.5698, 0.3, 1.57,
                          5.0, -1.5705};
    double x[3 * NP], uv[2 * NP], dist[NP];
    unsigned char st[NP];
    for (int i = 0; i < NP; i++) {
        surf_point e;
        s->eval(par, uv0[2 * i], uv0[2 * i + 1], &e);
        for (int c = 0; c < 3; c++)
            x[3 * i + c] = e.x[c] + 0.005 * e.n[c];
    }
    CHECK(closest_points(s, par, NP, x, NULL, uv, NULL, dist, st) == HX_OK);
    double eu = 0.0, ed = 0.0;
    for (int i = 0; i < NP; i++) {
        eu = worse(eu, uv_err(s, uv + 2 * i, uv0 + 2 * i) + (st[i] != CLOSEST_OK));
        ed = worse(ed, fabs(dist[i] - 0.005));
    }
    report("uv error over the poles", s, eu, 1e-9, __LINE__);
    report("poles: uv out of the domain", s, out_of_domain(s, uv, NP), 0, __LINE__);
    report("dist error over the poles", s, ed, 1e-12, __LINE__);
}

void test_closest(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    HX_ASSERT(rng);
    gsl_rng_set(rng, 20240611);
    int count = 0;
    for (int k = 0; surf_registry[k]; k++) {
        const surface *s = surf_registry[k];
        double par[SURF_MAXPAR];
        HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
        near_points(s, par, rng);
        far_points(s, par, rng);
        if (s->spherical)
            spherical(s, par, rng);
        count++;
    }
    CHECK(count >= 9);
    edges();
    gsl_rng_free(rng);
}
