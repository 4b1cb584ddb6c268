/* test_surfaces.c: one battery over every registered surface (surf_registry), so a
 * surface is tested the moment its SURF line is added to surfaces/list.h.
 *
 * At 16 irregular interior parameter points (fractions 0.137, 0.385, 0.61, 0.872 of
 * each range, combined), for the default parameters and for a second valid set:
 *   - n is unit, orthogonal to Xu and Xv and along +Xu x Xv, where Xu, Xv are
 *     gsl_deriv_central derivatives of eval's position;
 *   - the first and second fundamental forms from numerical derivatives of the
 *     position alone (second derivatives: gsl_deriv_central of a function that
 *     itself differentiates by gsl_deriv_central) give, through the generalised
 *     eigenproblem II x = k I x (gsl_eigen_gensymmv), k1, k2, H, K equal to eval's
 *     to 1e-5 of the curvature scale;
 *   - d1, d2 are unit, tangent, orthogonal, d2 = n x d1; away from umbilics
 *     (|k1 - k2| >= 1e-6) II(d1,d1)/I(d1,d1) = k1, II(d2,d2)/I(d2,d2) = k2 and
 *     II(d1,d2) = 0 (numerically, which is linear in the direction error);
 *   - H = (k1 + k2)/2, K = k1 k2 to 1e-12, k1 >= k2;
 *   - per-surface closed forms (H = 0 on the minimal surfaces, the sphere's
 *     K = 1/r^2, the torus', ellipsoid's, Enneper's K, ...).
 * Per surface: eval is finite slightly outside the domain, periodic seams match,
 * a perturbed 20 x 20 sampling has area-weighted ring normals on the side of the
 * exact normal at every interior vertex (catches orientation errors) and the
 * interior count the periodic flags imply, h too large gives HX_EINVAL, and on
 * closed surfaces sum K dA over a 200 x 200 grid (vertex area = 1/3 of the
 * incident faces) is 2 pi chi (Gauss-Bonnet).  Then: torus area 4 pi^2 R r, the
 * paper's mesh sizes (torus 63 x 63 all interior, Enneper 81 x 81 with 320
 * boundary vertices), project inverting eval, the monkey saddle's flat point, and
 * rejected parameters.                                                              */
#include "surface.h"

#include "../harness/hx.h"
#include "../harness/hxtest.h"
#include "../harness/mesh.h"
#include "../harness/samp.h"
#include "../harness/vec3.h"

#include <gsl/gsl_deriv.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- reporting with the surface and parameter point named ------------------ */

typedef struct {
    const surface *s;
    double u, v;
} where;

static void expect_near(const char *file, int line, const where *w, const char *what,
                        double got, double want, double epsabs)
{
    int ok = fabs(got - want) <= epsabs; /* NaN fails */
    if (ok) {
        hxt_report(1, file, line, what, got, want);
        return;
    }
    char msg[512];
    snprintf(msg, sizeof msg, "%s at (u, v) = (%.6g, %.6g): %s: got %.17g, want %.17g (tolerance %.3g)",
             w->s->name, w->u, w->v, what, got, want, epsabs);
    hxt_fail_msg(file, line, msg);
}
#define EXPECT_NEAR(w, what, got, want, epsabs) \
    expect_near(__FILE__, __LINE__, (w), (what), (got), (want), (epsabs))
#define EXPECT(w, what, cond) EXPECT_NEAR((w), (what), (cond) ? 1.0 : 0.0, 1.0, 0.0)

/* ---- numerical derivatives of eval's position ------------------------------ */

typedef struct {
    const surface *s;
    const double *par;
    double u, v;
    int comp;  /* coordinate of X */
    int dir;   /* inner derivative: 0 = d/du, 1 = d/dv */
    int dir2;  /* direction the outer derivative moves along */
} fd_ctx;

static const double fd_step = 1e-3; /* initial step; gsl_deriv_central adapts it */

static double fd_pos(double t, void *vp)
{
    const fd_ctx *c = vp;
    surf_point p;
    c->s->eval(c->par, c->u + (c->dir == 0 ? t : 0.0), c->v + (c->dir == 1 ? t : 0.0), &p);
    return p.x[c->comp];
}

/* d X[comp] / d (u or v) at (u, v). */
static double fd_first_at(const surface *s, const double *par, double u, double v, int comp,
                          int dir)
{
    fd_ctx c = {s, par, u, v, comp, dir, 0};
    gsl_function F = {fd_pos, &c};
    double r, abserr;
    gsl_deriv_central(&F, 0.0, fd_step, &r, &abserr);
    return r;
}

static double fd_first(double t, void *vp)
{
    const fd_ctx *c = vp;
    return fd_first_at(c->s, c->par, c->u + (c->dir2 == 0 ? t : 0.0),
                       c->v + (c->dir2 == 1 ? t : 0.0), c->comp, c->dir);
}

/* d[0..4] = Xu, Xv, Xuu, Xuv, Xvv at (u, v). */
static void fd_derivs(const surface *s, const double *par, double u, double v, vec3 d[5])
{
    static const int second[3][2] = {{0, 0}, {0, 1}, {1, 1}};
    double a[5][3];
    for (int k = 0; k < 3; k++) {
        a[0][k] = fd_first_at(s, par, u, v, k, 0);
        a[1][k] = fd_first_at(s, par, u, v, k, 1);
        for (int j = 0; j < 3; j++) {
            fd_ctx c = {s, par, u, v, k, second[j][0], second[j][1]};
            gsl_function F = {fd_first, &c};
            double r, abserr;
            gsl_deriv_central(&F, 0.0, fd_step, &r, &abserr);
            a[2 + j][k] = r;
        }
    }
    for (int j = 0; j < 5; j++)
        d[j] = v3_load(a[j]);
}

/* Quadratic form [[A, B], [B, C]] at (a, b) and (c, d). */
static double form2(double A, double B, double C, double a, double b, double c, double d)
{
    return A * a * c + B * (a * d + b * c) + C * b * d;
}

/* ---- the pointwise battery ------------------------------------------------- */

static void check_closed_forms(const where *w, const double *par, const surf_point *p,
                               double cs)
{
    const char *name = w->s->name;
    double u = w->u, v = w->v;
    double tol = 1e-12 * cs;
    if (strcmp(name, "enneper") == 0 || strcmp(name, "catenoid") == 0 ||
        strcmp(name, "helicoid") == 0)
        EXPECT_NEAR(w, "minimal surface: H = 0", p->H, 0.0, tol);
    if (strcmp(name, "sphere") == 0) {
        double r = par[0];
        EXPECT_NEAR(w, "sphere: H = 1/r", p->H, 1.0 / r, tol);
        EXPECT_NEAR(w, "sphere: K = 1/r^2", p->K, 1.0 / (r * r), tol * cs);
        EXPECT_NEAR(w, "sphere: k1 = 1/r", p->k1, 1.0 / r, tol);
        EXPECT_NEAR(w, "sphere: k2 = 1/r", p->k2, 1.0 / r, tol);
    } else if (strcmp(name, "cylinder") == 0) {
        EXPECT_NEAR(w, "cylinder: K = 0", p->K, 0.0, tol * cs);
        EXPECT_NEAR(w, "cylinder: H = 1/(2r)", p->H, 0.5 / par[0], tol);
        EXPECT_NEAR(w, "cylinder: k1 = 1/r", p->k1, 1.0 / par[0], tol);
    } else if (strcmp(name, "enneper") == 0) {
        double s = 1.0 + u * u + v * v;
        EXPECT_NEAR(w, "enneper: K = -4/(1+u^2+v^2)^4", p->K, -4.0 / pow(s, 4), tol * cs);
    } else if (strcmp(name, "torus") == 0) {
        double R = par[0], r = par[1], rho = R + r * cos(v);
        EXPECT_NEAR(w, "torus: K = cos v/(r (R + r cos v))", p->K, cos(v) / (r * rho), tol * cs);
        EXPECT_NEAR(w, "torus: H", p->H, (R + 2.0 * r * cos(v)) / (2.0 * r * rho), tol);
        EXPECT_NEAR(w, "torus: k1 = 1/r", p->k1, 1.0 / r, tol);
        EXPECT_NEAR(w, "torus: k2 = cos v/(R + r cos v)", p->k2, cos(v) / rho, tol);
        vec3 meridian = v3(-sin(v) * cos(u), -sin(v) * sin(u), cos(v));
        EXPECT_NEAR(w, "torus: d1 along the meridian", fabs(v3_dot(v3_load(p->d1), meridian)),
                    1.0, 1e-12);
    } else if (strcmp(name, "catenoid") == 0) {
        double c = par[0], ch = cosh(v / c);
        EXPECT_NEAR(w, "catenoid: K = -1/(c^2 cosh^4)", p->K, -1.0 / (c * c * pow(ch, 4)), tol * cs);
    } else if (strcmp(name, "helicoid") == 0) {
        double c = par[0], q = c * c + u * u;
        EXPECT_NEAR(w, "helicoid: K = -c^2/(c^2+u^2)^2", p->K, -c * c / (q * q), tol * cs);
    } else if (strcmp(name, "ellipsoid") == 0) {
        double a = par[0], b = par[1], c = par[2];
        double x = p->x[0], y = p->x[1], z = p->x[2];
        double s = x * x / pow(a, 4) + y * y / pow(b, 4) + z * z / pow(c, 4);
        double abc2 = a * a * b * b * c * c;
        EXPECT_NEAR(w, "ellipsoid: K = 1/(a^2 b^2 c^2 s^2)", p->K, 1.0 / (abc2 * s * s), tol * cs);
        EXPECT_NEAR(w, "ellipsoid: H", p->H,
                    (a * a + b * b + c * c - x * x - y * y - z * z) / (2.0 * abc2 * pow(s, 1.5)), tol);
    } else if (strcmp(name, "monkeysaddle") == 0) {
        double fx = 3.0 * (u * u - v * v), fy = -6.0 * u * v;
        double fxx = 6.0 * u, fxy = -6.0 * v, fyy = -6.0 * u;
        double W2 = 1.0 + fx * fx + fy * fy, W = sqrt(W2);
        double H = -((1.0 + fy * fy) * fxx - 2.0 * fx * fy * fxy + (1.0 + fx * fx) * fyy) /
                   (2.0 * W2 * W);
        EXPECT_NEAR(w, "monkeysaddle: H (graph formula)", p->H, H, tol);
        EXPECT_NEAR(w, "monkeysaddle: K (graph formula)", p->K, (fxx * fyy - fxy * fxy) / (W2 * W2),
                    tol * cs);
    }
}

static void check_point(const surface *s, const double *par, double u, double v,
                        gsl_eigen_gensymmv_workspace *ws)
{
    where w = {s, u, v};
    surf_point p;
    s->eval(par, u, v, &p);
    vec3 n = v3_load(p.n), d1 = v3_load(p.d1), d2 = v3_load(p.d2);
    double cs = fmax(fmax(fabs(p.k1), fabs(p.k2)), 1e-2); /* curvature scale */

    /* Normal against numerical tangents. */
    vec3 d[5];
    fd_derivs(s, par, u, v, d);
    vec3 xu = d[0], xv = d[1];
    vec3 cr = v3_cross(xu, xv);
    EXPECT_NEAR(&w, "|n| = 1", v3_norm(n), 1.0, 1e-12);
    EXPECT_NEAR(&w, "<n, Xu>/|Xu| = 0", v3_dot(n, xu) / v3_norm(xu), 0.0, 1e-8);
    EXPECT_NEAR(&w, "<n, Xv>/|Xv| = 0", v3_dot(n, xv) / v3_norm(xv), 0.0, 1e-8);
    EXPECT_NEAR(&w, "<n, unit(Xu x Xv)> = 1", v3_dot(n, v3_unit(cr)), 1.0, 1e-8);

    /* Fundamental forms from the numerical derivatives, normal from Xu x Xv. */
    vec3 nn = v3_unit(cr);
    double E = v3_dot(xu, xu), F = v3_dot(xu, xv), G = v3_dot(xv, xv);
    double L = -v3_dot(d[2], nn), M = -v3_dot(d[3], nn), N = -v3_dot(d[4], nn);

    /* Principal curvatures: II x = k I x. */
    double IIa[4] = {L, M, M, N}, Ia[4] = {E, F, F, G}, ka[2], Va[4];
    gsl_matrix_view IIm = gsl_matrix_view_array(IIa, 2, 2), Im = gsl_matrix_view_array(Ia, 2, 2);
    gsl_vector_view kv = gsl_vector_view_array(ka, 2);
    gsl_matrix_view Vm = gsl_matrix_view_array(Va, 2, 2);
    int rc = gsl_eigen_gensymmv(&IIm.matrix, &Im.matrix, &kv.vector, &Vm.matrix, ws);
    EXPECT(&w, "gsl_eigen_gensymmv succeeds", rc == 0);
    gsl_eigen_gensymmv_sort(&kv.vector, &Vm.matrix, GSL_EIGEN_SORT_VAL_DESC);
    double k1n = ka[0], k2n = ka[1];
    double tol = 1e-5 * cs;
    EXPECT_NEAR(&w, "k1 = numerical k1", p.k1, k1n, tol);
    EXPECT_NEAR(&w, "k2 = numerical k2", p.k2, k2n, tol);
    EXPECT_NEAR(&w, "H = numerical H", p.H, 0.5 * (k1n + k2n), tol);
    EXPECT_NEAR(&w, "K = numerical K", p.K, k1n * k2n, tol * cs);

    /* Consistency of eval's own numbers. */
    EXPECT(&w, "k1 >= k2", p.k1 >= p.k2);
    EXPECT_NEAR(&w, "H = (k1 + k2)/2", p.H, 0.5 * (p.k1 + p.k2), 1e-12 * cs);
    EXPECT_NEAR(&w, "K = k1 k2", p.K, p.k1 * p.k2, 1e-12 * cs * cs);

    /* Principal frame: unit, tangent, orthogonal, d2 = n x d1. */
    EXPECT_NEAR(&w, "|d1| = 1", v3_norm(d1), 1.0, 1e-12);
    EXPECT_NEAR(&w, "|d2| = 1", v3_norm(d2), 1.0, 1e-12);
    EXPECT_NEAR(&w, "<d1, n> = 0", v3_dot(d1, n), 0.0, 1e-12);
    EXPECT_NEAR(&w, "<d2, n> = 0", v3_dot(d2, n), 0.0, 1e-12);
    EXPECT_NEAR(&w, "<d1, d2> = 0", v3_dot(d1, d2), 0.0, 1e-12);
    EXPECT_NEAR(&w, "d2 = n x d1", v3_norm(v3_sub(d2, v3_cross(n, d1))), 0.0, 1e-12);

    /* d1, d2 are eigen-directions (away from umbilics): coordinates (a, b) with
     * d = a Xu + b Xv from the normal equations I (a, b) = (<d,Xu>, <d,Xv>).    */
    if (fabs(p.k1 - p.k2) >= 1e-6) {
        double det = E * G - F * F;
        double p1 = v3_dot(d1, xu), q1 = v3_dot(d1, xv), p2 = v3_dot(d2, xu), q2 = v3_dot(d2, xv);
        double a1 = (G * p1 - F * q1) / det, b1 = (E * q1 - F * p1) / det;
        double a2 = (G * p2 - F * q2) / det, b2 = (E * q2 - F * p2) / det;
        double I11 = form2(E, F, G, a1, b1, a1, b1), I22 = form2(E, F, G, a2, b2, a2, b2);
        EXPECT_NEAR(&w, "II(d1,d1)/I(d1,d1) = k1", form2(L, M, N, a1, b1, a1, b1) / I11, p.k1, tol);
        EXPECT_NEAR(&w, "II(d2,d2)/I(d2,d2) = k2", form2(L, M, N, a2, b2, a2, b2) / I22, p.k2, tol);
        EXPECT_NEAR(&w, "II(d1,d2) = 0", form2(L, M, N, a1, b1, a2, b2) / sqrt(I11 * I22), 0.0, tol);
    }
    check_closed_forms(&w, par, &p, cs);
}

/* ---- per-surface checks ---------------------------------------------------- */

static int point_finite(const surf_point *p)
{
    int ok = isfinite(p->H) && isfinite(p->K) && isfinite(p->k1) && isfinite(p->k2);
    for (int k = 0; k < 3; k++)
        ok &= isfinite(p->x[k]) && isfinite(p->n[k]) && isfinite(p->d1[k]) && isfinite(p->d2[k]);
    return ok;
}

/* eval slightly outside the domain, and periodic seams. */
static void check_domain(const surface *s, const double *par)
{
    double Lu = s->u1 - s->u0, Lv = s->v1 - s->v0;
    static const double out[2] = {-0.03, 1.03};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            where w = {s, s->u0 + out[a] * Lu, s->v0 + out[b] * Lv};
            surf_point p;
            s->eval(par, w.u, w.v, &p);
            EXPECT(&w, "eval outside the domain is finite", point_finite(&p));
            EXPECT_NEAR(&w, "|n| = 1 outside the domain", v3_norm(v3_load(p.n)), 1.0, 1e-12);
        }
    for (int j = 0; j < 2; j++) {
        if (!(j == 0 ? s->periodic_u : s->periodic_v))
            continue;
        double t = j == 0 ? s->v0 + 0.385 * Lv : s->u0 + 0.385 * Lu;
        surf_point p0, p1;
        if (j == 0) {
            s->eval(par, s->u0, t, &p0);
            s->eval(par, s->u1, t, &p1);
        } else {
            s->eval(par, t, s->v0, &p0);
            s->eval(par, t, s->v1, &p1);
        }
        where w = {s, j == 0 ? s->u0 : t, j == 0 ? t : s->v0};
        double size = v3_norm(v3_load(p0.x)) + 1.0;
        EXPECT_NEAR(&w, "periodic seam: same position", v3_norm(v3_sub(v3_load(p0.x), v3_load(p1.x))),
                    0.0, 1e-12 * size);
        EXPECT_NEAR(&w, "periodic seam: same normal", v3_norm(v3_sub(v3_load(p0.n), v3_load(p1.n))),
                    0.0, 1e-12);
        EXPECT_NEAR(&w, "periodic seam: same H", p0.H, p1.H, 1e-12 * (fabs(p0.H) + 1.0));
    }
}

/* Area-weighted ring normals of a perturbed 20 x 20 sampling against n. */
static void check_orientation(const surface *s, const double *par)
{
    where w = {s, (double) NAN, (double) NAN};
    samp_opts o = {.nu = 20, .nv = 20, .rho = 0.3, .seed = 1, .p = {SAMP_DIAG_MAIN}};
    mesh *m = NULL;
    int rc = samp_grid_mesh(s, par, &o, &m, NULL);
    EXPECT(&w, "samp_grid 20 x 20 succeeds", rc == HX_OK && m);
    if (!m)
        return;
    size_t want_interior = (size_t) (20 - (s->periodic_u ? 0 : 2)) * (20 - (s->periodic_v ? 0 : 2));
    EXPECT_NEAR(&w, "interior vertices as the periodic flags imply", (double) mesh_interior_count(m),
                (double) want_interior, 0.0);
    size_t bad = 0;
    for (size_t i = 0; i < m->nv; i++) {
        if (m->vflag[i])
            continue;
        int len = mesh_ring_len(m, i);
        const int *ring = m->ring + m->ring_off[i];
        vec3 P = v3_load(m->x + 3 * i), sum = v3(0.0, 0.0, 0.0);
        for (int j = 0; j < len; j++) {
            vec3 a = v3_sub(v3_load(m->x + 3 * ring[j]), P);
            vec3 b = v3_sub(v3_load(m->x + 3 * ring[(j + 1) % len]), P);
            sum = v3_add(sum, v3_cross(a, b));
        }
        surf_point p;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        bad += !(v3_dot(sum, v3_load(p.n)) > 0.0);
    }
    EXPECT_NEAR(&w, "interior rings facing against n (perturbed 20 x 20)", (double) bad, 0.0, 0.0);
    mesh_free(m);

    /* A grid side larger than the domain. */
    double h = fmax(s->u1 - s->u0, s->v1 - s->v0);
    samp_opts big = {.h = h, .rho = 0.0, .seed = 1};
    int quiet = hx_set_quiet(1);
    rc = samp_grid_mesh(s, par, &big, &m, NULL);
    hx_set_quiet(quiet);
    EXPECT(&w, "samp_grid with h larger than the domain: HX_EINVAL", rc == HX_EINVAL && !m);
    mesh_free(m);
}

/* Sum of per-vertex K times 1/3 of the incident face areas, |K| likewise, and area. */
static int integrate_K(const surface *s, const double *par, const mesh *m, double *sumK,
                       double *sumabsK, double *area)
{
    double *A = hx_alloc(m->nv, sizeof *A, "vertex areas");
    if (!A)
        return HX_ENOMEM;
    for (size_t i = 0; i < m->nv; i++)
        A[i] = 0.0;
    *area = 0.0;
    for (size_t f = 0; f < m->nf; f++) {
        const int *fi = m->f + 3 * f;
        vec3 p0 = v3_load(m->x + 3 * fi[0]), p1 = v3_load(m->x + 3 * fi[1]),
             p2 = v3_load(m->x + 3 * fi[2]);
        double af = 0.5 * v3_norm(v3_cross(v3_sub(p1, p0), v3_sub(p2, p0)));
        *area += af;
        for (int k = 0; k < 3; k++)
            A[fi[k]] += af / 3.0;
    }
    *sumK = *sumabsK = 0.0;
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        s->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        *sumK += p.K * A[i];
        *sumabsK += fabs(p.K) * A[i];
    }
    free(A);
    return HX_OK;
}

/* Gauss-Bonnet on a closed surface, and the torus' area. */
static void check_gauss_bonnet(const surface *s, const double *par)
{
    where w = {s, (double) NAN, (double) NAN};
    EXPECT(&w, "closed surface is periodic in u and v", s->periodic_u && s->periodic_v);
    samp_opts o = {.nu = 200, .nv = 200, .rho = 0.0, .seed = 1};
    mesh *m = NULL;
    int rc = samp_grid_mesh(s, par, &o, &m, NULL);
    EXPECT(&w, "samp_grid 200 x 200 succeeds", rc == HX_OK && m);
    if (!m)
        return;
    EXPECT_NEAR(&w, "closed: every vertex interior", (double) mesh_interior_count(m),
                (double) m->nv, 0.0);
    double sumK, sumabsK, area;
    if (integrate_K(s, par, m, &sumK, &sumabsK, &area) == HX_OK) {
        EXPECT_NEAR(&w, "Gauss-Bonnet: sum K dA = 2 pi euler", sumK, 2.0 * HX_PI * s->euler,
                    1e-3 * sumabsK);
        if (strcmp(s->name, "torus") == 0) {
            double want = 4.0 * HX_PI * HX_PI * par[0] * par[1];
            EXPECT_NEAR(&w, "torus area 4 pi^2 R r", area, want, 1e-3 * want);
            EXPECT_NEAR(&w, "torus: sum |K| dA = 8 pi", sumabsK, 8.0 * HX_PI, 1e-3 * 8.0 * HX_PI);
        }
    }
    mesh_free(m);
}

/* Static description and parameter table. */
static void check_table(const surface *s, double *par)
{
    where w = {s, (double) NAN, (double) NAN};
    EXPECT(&w, "name and description set", s->name && *s->name && s->description && *s->description);
    EXPECT(&w, "u0 < u1 and v0 < v1", s->u0 < s->u1 && s->v0 < s->v1);
    EXPECT(&w, "npar <= SURF_MAXPAR", s->npar >= 0 && s->npar <= SURF_MAXPAR);
    for (int k = 0; k < s->npar && k < SURF_MAXPAR; k++)
        EXPECT(&w, "parameter named", s->par_names[k] && *s->par_names[k]);
    EXPECT(&w, "defaults are valid", surf_params(s, NULL, par) == HX_OK);
}

/* position(), where given, is eval's x to the bit, inside the domain and a little
 * outside it (perturbed boundary samples), for both parameter sets.             */
static void check_position(const surface *s, const double *par)
{
    if (!s->position)
        return;
    where w = {s, (double) NAN, (double) NAN};
    int same = 1;
    for (int i = -2; i <= 22 && same; i++)
        for (int j = -2; j <= 22 && same; j++) {
            double u = s->u0 + (s->u1 - s->u0) * (i + 0.31 * j / 22.0) / 20.0;
            double v = s->v0 + (s->v1 - s->v0) * (j + 0.17 * i / 22.0) / 20.0;
            surf_point p;
            double x[3];
            s->eval(par, u, v, &p);
            s->position(par, u, v, x);
            same = memcmp(x, p.x, sizeof x) == 0;
        }
    EXPECT(&w, "position() is eval's x bit for bit", same);
}

/* ---- the battery and the one-off checks ------------------------------------ */

static void battery(void)
{
    static const double frac[4] = {0.137, 0.385, 0.61, 0.872};
    gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(2);
    for (const surface *const *sp = surf_registry; *sp; sp++) {
        const surface *s = *sp;
        double par[SURF_MAXPAR] = {0}, alt[SURF_MAXPAR] = {0};
        check_table(s, par);
        /* A second parameter set: each parameter scaled by 1 + 0.137 (k + 1). */
        int nsets = 1;
        if (s->npar > 0) {
            for (int k = 0; k < s->npar; k++)
                alt[k] = par[k] * (1.0 + 0.137 * (k + 1));
            int quiet = hx_set_quiet(1);
            nsets += !s->check || s->check(alt) == HX_OK;
            hx_set_quiet(quiet);
        }
        for (int set = 0; set < nsets; set++) {
            const double *q = set == 0 ? par : alt;
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    check_point(s, q, s->u0 + frac[i] * (s->u1 - s->u0),
                                s->v0 + frac[j] * (s->v1 - s->v0), ws);
            check_position(s, q);
        }
        check_domain(s, par);
        check_orientation(s, par);
        if (s->closed)
            check_gauss_bonnet(s, par);
    }
    gsl_eigen_gensymmv_free(ws);
}

/* The paper's mesh sizes, project, the monkey saddle's flat point. */
static void specials(void)
{
    const surface *torus = surf_find("torus"), *enneper = surf_find("enneper");
    const surface *monkey = surf_find("monkeysaddle");
    CHECK(torus && enneper && monkey);
    double par[SURF_MAXPAR];
    mesh *m = NULL;
    if (torus && surf_params(torus, NULL, par) == HX_OK) {
        samp_opts o = {.nu = 63, .nv = 63, .seed = 1};
        CHECK(samp_grid_mesh(torus, par, &o, &m, NULL) == HX_OK);
        if (m) {
            CHECK(m->nv == 3969 && m->nf == 2 * 3969);
            CHECK(mesh_interior_count(m) == 3969);
        }
        mesh_free(m);
        m = NULL;
    }
    if (enneper && surf_params(enneper, NULL, par) == HX_OK) {
        samp_opts o = {.nu = 81, .nv = 81, .seed = 1};
        CHECK(samp_grid_mesh(enneper, par, &o, &m, NULL) == HX_OK);
        if (m)
            CHECK(m->nv - mesh_interior_count(m) == 320);
        mesh_free(m);
        m = NULL;
    }
    /* Every project inverts eval (u in [u0, u1), v as sampled). */
    for (const surface *const *sp = surf_registry; *sp; sp++) {
        const surface *s = *sp;
        if (!s->project || surf_params(s, NULL, par) != HX_OK)
            continue;
        where w = {s, s->u0 + 0.872 * (s->u1 - s->u0), s->v0 + 0.137 * (s->v1 - s->v0)};
        surf_point p;
        s->eval(par, w.u, w.v, &p);
        double u = (double) NAN, v = (double) NAN;
        EXPECT(&w, "project succeeds", s->project(par, p.x, &u, &v) == HX_OK);
        EXPECT_NEAR(&w, "project: u", u, w.u, 1e-12);
        EXPECT_NEAR(&w, "project: v", v, w.v, 1e-12);
    }
    if (monkey) {
        surf_point p;
        monkey->eval(NULL, 0.0, 0.0, &p);
        CHECK(p.k1 == 0.0 && p.k2 == 0.0 && p.H == 0.0 && p.K == 0.0);
        CHECK_CLOSE(v3_norm(v3_load(p.d1)), 1.0, 1e-15);
        CHECK(fabs(v3_dot(v3_load(p.d1), v3_load(p.n))) < 1e-15);
    }
}

/* surf_params rejects invalid values with HX_EINVAL and accepts valid ones. */
static void parameters(void)
{
    static const struct {
        const char *surf, *spec;
        int want;
    } cases[] = {
        {"torus", "R=1 r=1", HX_EINVAL},   {"torus", "R=0.5", HX_EINVAL},
        {"torus", "r=-1", HX_EINVAL},      {"torus", "r=0", HX_EINVAL},
        {"torus", "R=-3 r=-4", HX_EINVAL}, {"torus", "R=3 r=0.5", HX_OK},
        {"sphere", "r=0", HX_EINVAL},      {"sphere", "r=-1", HX_EINVAL},
        {"sphere", "r=2.5", HX_OK},        {"cylinder", "r=-2", HX_EINVAL},
        {"catenoid", "c=0", HX_EINVAL},    {"helicoid", "c=-1", HX_EINVAL},
        {"ellipsoid", "a=0", HX_EINVAL},   {"ellipsoid", "b=-1", HX_EINVAL},
        {"ellipsoid", "c=-0.1", HX_EINVAL}, {"ellipsoid", "a=2 b=1.5 c=1", HX_OK},
        {"enneper", "a=2", HX_EINVAL},     {"torus", "R=nan", HX_EINVAL},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const surface *s = surf_find(cases[k].surf);
        CHECK(s != NULL);
        if (!s)
            continue;
        double par[SURF_MAXPAR];
        int quiet = hx_set_quiet(1);
        int rc = surf_params(s, cases[k].spec, par);
        hx_set_quiet(quiet);
        if (rc != cases[k].want) {
            char msg[256];
            snprintf(msg, sizeof msg, "surf_params(%s, \"%s\") = %d, want %d", cases[k].surf,
                     cases[k].spec, rc, cases[k].want);
            hxt_fail_msg(__FILE__, __LINE__, msg);
        } else {
            CHECK(rc == cases[k].want);
        }
    }
    double par[SURF_MAXPAR];
    const surface *torus = surf_find("torus");
    if (torus && surf_params(torus, "r=0.5 R=3", par) == HX_OK)
        CHECK(par[0] == 3.0 && par[1] == 0.5);
}

void test_surfaces(void)
{
    battery();
    specials();
    parameters();
}
