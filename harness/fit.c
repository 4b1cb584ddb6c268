/* fit.c: one- and two-ring gathering and local polynomial height fits (see fit.h).
 *
 * The fit is the local-frame height function of the osculating-jet method:
 *   Z = sum_{i+j <= deg} c_ij X^i Y^j  over the neighbourhood, in a frame (t1, t2, n),
 * solved in the least-squares sense with X, Y scaled by the neighbourhood radius.
 * Cazals and Pouget, "Estimating differential quantities using polynomial fitting of
 * osculating jets", SGP 2003, Sec. 3 (the scaled Vandermonde system) and Sec. 4
 * (differential quantities from the jet's first and second fundamental forms).   */
#include "fit.h"

#include "hx.h"
#include "shape.h"
#include "tensor2.h"
#include "vloop.h"

#include <float.h>
#include <gsl/gsl_errno.h>
#include "lsq.h"
#include "nbhd.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

int fit_work_init(fit_work *w, const mesh *m)
{
    memset(w, 0, sizeof *w);
    w->m = m;
    if (nbhd_init(&w->nb, m) || fit_sync(w)) {
        fit_work_clear(w);
        return HX_ENOMEM;
    }
    return HX_OK;
}

void fit_work_clear(fit_work *w)
{
    nbhd_free(&w->nb);
    free(w->A);
    free(w->b);
    free(w->resid);
    free(w->xyz);
    memset(w, 0, sizeof *w);
}

fit_work *fit_work_alloc(const mesh *m)
{
    fit_work *w = hx_alloc(1, sizeof *w, "fit work space");
    if (w && fit_work_init(w, m)) {
        free(w);
        return NULL;
    }
    return w;
}

void fit_work_free(fit_work *w)
{
    if (!w)
        return;
    fit_work_clear(w);
    free(w);
}

int fit_sync(fit_work *w)
{
    w->idx = w->nb.idx;
    w->cap = w->nb.cap;
    if (w->cap + 1 <= w->acap)
        return 0;
    /* Grow the per-point arrays with the neighbourhood (room for the centre). */
    size_t rows = (size_t) w->cap + 1;
    free(w->A);
    free(w->b);
    free(w->resid);
    free(w->xyz);
    w->A = hx_alloc(rows * FIT_NTERMS, sizeof *w->A, "fit design matrix");
    w->b = hx_alloc(rows, sizeof *w->b, "fit right-hand side");
    w->resid = hx_alloc(rows, sizeof *w->resid, "fit residual");
    w->xyz = hx_alloc(3 * rows, sizeof *w->xyz, "fit local coordinates");
    if (!w->A || !w->b || !w->resid || !w->xyz) {
        w->acap = 0;
        return -1;
    }
    w->acap = (int) rows;
    return 0;
}

int fit_rings(fit_work *w, size_t i, int k)
{
    int n = nbhd_rings(&w->nb, i, k);
    if (n < 0 || fit_sync(w))
        return -1;
    return n;
}

int fit_ring1(fit_work *w, size_t i) { return fit_rings(w, i, 1); }

int fit_ring2(fit_work *w, size_t i) { return fit_rings(w, i, 2); }

vec3 fit_area_normal(const mesh *m, size_t i)
{
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i), nface = mesh_fan_faces(m, i);
    vec3 P = v3_load(m->x + 3 * i), N = v3(0.0, 0.0, 0.0);
    /* Sum of face cross products (twice the area-weighted normal). */
    for (int j = 0; j < nface; j++) {
        vec3 a = v3_sub(v3_load(m->x + 3 * r[j]), P);
        vec3 b = v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P);
        N = v3_add(N, v3_cross(a, b));
    }
    return v3_unit(N);
}

void fit_frame_make(vec3 o, vec3 n, fit_frame *fr)
{
    /* Tangent pair from the world axis least aligned with n (tensor2.h). */
    fr->o = o;
    fr->n = n;
    t2_frame(n, &fr->t1, &fr->t2);
}

/* Exponents of the graded monomials: term k is X^fit_ex[k] Y^fit_ey[k]. */
static const int fit_ex[FIT_NTERMS] = {0, 1, 0, 2, 1, 0, 3, 2, 1, 0, 4, 3, 2, 1, 0};
static const int fit_ey[FIT_NTERMS] = {0, 0, 1, 0, 1, 2, 0, 1, 2, 3, 0, 1, 2, 3, 4};

#if defined(__GNUC__)
#define FIT_INLINE static inline __attribute__((always_inline))
#else
#define FIT_INLINE static inline
#endif

/* fit_poly for constant deg and first (= 1 without the constant term): inlined into
 * one copy per case, so the loops over the monomials are unrolled.                */
FIT_INLINE int fit_poly_k(fit_work *w, const fit_frame *fr, int np, const int deg, const int first,
                          double c[FIT_NTERMS])
{
    const double *x = w->m->x;
    const int nterm = (deg + 1) * (deg + 2) / 2, p = nterm - first, d2 = 2 * deg;
    for (int k = 0; k < FIT_NTERMS; k++)
        c[k] = 0.0;
    if (np < p)
        return FIT_FEW;
    /* Local coordinates and the neighbourhood radius in the tangent plane (the scale
     * of X and Y): sqrt of the largest X^2 + Y^2 is the largest sqrt (monotone).  */
    double *xyz = w->xyz, r2 = 0.0;
    int finite = 1;
    for (int a = 0; a < np; a++) {
        vec3 q = v3_sub(v3_load(x + 3 * w->idx[a]), fr->o);
        double X = v3_dot(q, fr->t1), Y = v3_dot(q, fr->t2), Z = v3_dot(q, fr->n);
        xyz[3 * a] = X;
        xyz[3 * a + 1] = Y;
        xyz[3 * a + 2] = Z;
        finite &= isfinite(X) && isfinite(Y) && isfinite(Z);
        double rr = X * X + Y * Y;
        r2 = rr > r2 ? rr : r2;   /* fmax without the libm call (no NaN: checked) */
    }
    double r = sqrt(r2);
    if (!finite || !(r > 0.0) || !isfinite(r))
        return FIT_SINGULAR;
    /* Normal equations of the scaled Vandermonde system, from the moments
     * mo[fit_term(i, j)] = sum X'^i Y'^j (i + j <= 2 deg; X' = X / r, Y' = Y / r):
     * G_kl = mo[ex_k + ex_l, ey_k + ey_l] and R_k = sum Z X'^ex_k Y'^ey_k.            */
    double mo[FIT_NMOM] = {0}, R[FIT_NTERMS] = {0};
    const double ir = 1.0 / r;
    for (int a = 0; a < np; a++) {
        double X = xyz[3 * a] * ir, Y = xyz[3 * a + 1] * ir, Z = xyz[3 * a + 2];
        double xp[2 * FIT_MAXDEG + 1], yp[2 * FIT_MAXDEG + 1];
        xp[0] = yp[0] = 1.0;
#pragma GCC unroll 45
        for (int e = 1; e <= d2; e++) {
            xp[e] = xp[e - 1] * X;
            yp[e] = yp[e - 1] * Y;
        }
#pragma GCC unroll 45
        for (int d = 2 * first; d <= d2; d++)
#pragma GCC unroll 45
            for (int j = 0; j <= d; j++)
                mo[d * (d + 1) / 2 + j] += xp[d - j] * yp[j];
#pragma GCC unroll 45
        for (int k = first; k < nterm; k++)
            R[k - first] += Z * (xp[fit_ex[k]] * yp[fit_ey[k]]);
    }
    double G[FIT_NTERMS * FIT_NTERMS];
#pragma GCC unroll 45
    for (int k = first; k < nterm; k++)
#pragma GCC unroll 45
        for (int l = k; l < nterm; l++)
            G[(k - first) * p + (l - first)] = mo[fit_term(fit_ex[k] + fit_ex[l], fit_ey[k] + fit_ey[l])];
    /* Scaled Cholesky (harness/lsq.h); when the conditioning check refuses, the
     * pivoted QR on the design matrix decides (singular when the numerical rank is
     * below the number of unknowns).                                              */
    if (lsq_chol(G, (size_t) p, R, w->sol, LSQ_COND_MAX) != LSQ_OK) {
        for (int a = 0; a < np; a++) {
            double X = xyz[3 * a] * ir, Y = xyz[3 * a + 1] * ir;
            double *row = w->A + (size_t) a * p;
            double xp[FIT_MAXDEG + 1], yp[FIT_MAXDEG + 1];
            xp[0] = yp[0] = 1.0;
#pragma GCC unroll 45
            for (int e = 1; e <= deg; e++) {
                xp[e] = xp[e - 1] * X;
                yp[e] = yp[e - 1] * Y;
            }
#pragma GCC unroll 45
            for (int k = first; k < nterm; k++)
                row[k - first] = xp[fit_ex[k]] * yp[fit_ey[k]];
            w->b[a] = xyz[3 * a + 2];
        }
        if (lsq_solve_qrpt(w->A, (size_t) np, (size_t) p, w->b, w->sol, w->resid, FIT_RANK_TOL) != 0)
            return FIT_SINGULAR;
    }
    /* Undo the scaling: c_ij = c'_ij / r^(i+j). */
    double rd[FIT_MAXDEG + 1] = {1.0, r, r * r, r * r * r, r * r * r * r};
#pragma GCC unroll 45
    for (int k = first; k < nterm; k++)
        c[k] = w->sol[k - first] / rd[fit_ex[k] + fit_ey[k]];
    return FIT_OK;
}

int fit_poly(fit_work *w, const fit_frame *fr, int np, int deg, int with_const,
             double c[FIT_NTERMS])
{
    HX_ASSERT(deg >= 1 && deg <= FIT_MAXDEG && np >= 0 && np <= w->cap + 1 && np <= w->acap);
    switch (deg * 2 + !with_const) {
    case 2: return fit_poly_k(w, fr, np, 1, 0, c);
    case 3: return fit_poly_k(w, fr, np, 1, 1, c);
    case 4: return fit_poly_k(w, fr, np, 2, 0, c);
    case 5: return fit_poly_k(w, fr, np, 2, 1, c);
    case 6: return fit_poly_k(w, fr, np, 3, 0, c);
    case 7: return fit_poly_k(w, fr, np, 3, 1, c);
    case 8: return fit_poly_k(w, fr, np, 4, 0, c);
    default: return fit_poly_k(w, fr, np, 4, 1, c);
    }
}

/* Local vector (a, b, c) in world coordinates. */
static vec3 fit_to_world(const fit_frame *fr, const double *l)
{
    return v3_add(v3_add(v3_scale(fr->t1, l[0]), v3_scale(fr->t2, l[1])), v3_scale(fr->n, l[2]));
}

/* shape_graph (harness/shape.h) at (0, 0), with the principal direction in closed
 * form instead of trigonometry: the same fundamental forms and the same H, K, k1, k2
 * bit for bit; d1 = the unit eigenvector of the shape operator S = [[s11, s12],
 * [s12, s22]] (orthonormal frame e1 = Xu/|Xu|, e2 = n x e1) for k1, taken as
 * (half + root, s12) when half = (s11 - s22)/2 >= 0 and (s12, root - half) otherwise
 * (no cancellation in either), signed like shape.c's cos t e1 + sin t e2 with
 * t = atan2(s12, half)/2 in (-pi/2, pi/2] (so its e1 part is >= 0); e1 at an
 * umbilic (root = 0), as in shape.c.                                              */
static void fit_graph_local(double f, double fx, double fy, double fxx, double fxy, double fyy,
                            surf_point *p)
{
    double W = sqrt(1.0 + fx * fx + fy * fy);
    vec3 n = v3(-fx / W, -fy / W, 1.0 / W);
    v3_store(p->x, v3(0.0, 0.0, f));
    v3_store(p->n, n);
    const double xu[3] = {1.0, 0.0, fx}, xv[3] = {0.0, 1.0, fy};
    const double xuu[3] = {0.0, 0.0, fxx}, xuv[3] = {0.0, 0.0, fxy}, xvv[3] = {0.0, 0.0, fyy};
    double sh[3], e1_[3], e2_[3];
    shape_operator(xu, xv, xuu, xuv, xvv, p, sh, e1_, e2_);
    vec3 e1 = v3_load(e1_), e2 = v3_load(e2_);
    double s12 = sh[1], half = 0.5 * (sh[0] - sh[2]), root = sqrt(half * half + s12 * s12);
    vec3 d1 = e1;
    if (root > 0.0) {
        double vx, vy;
        if (half >= 0.0) {
            vx = half + root;
            vy = s12;
        } else {
            vx = s12 < 0.0 ? -s12 : s12;
            vy = s12 < 0.0 ? half - root : root - half;
        }
        double il = 1.0 / sqrt(vx * vx + vy * vy);
        d1 = v3_add(v3_scale(e1, vx * il), v3_scale(e2, vy * il));
    }
    v3_store(p->d1, d1);
    v3_store(p->d2, v3_cross(n, d1));
}

void fit_graph_shape(const fit_frame *fr, const double c[FIT_NTERMS], surf_point *p)
{
    /* Fundamental forms of the graph at (0, 0) (docs/conventions.md sign, upward = +n). */
    surf_point q;
    fit_graph_local(c[0], c[1], c[2], 2.0 * c[3], c[4], 2.0 * c[5], &q);
    /* Back to world coordinates. */
    v3_store(p->x, v3_add(fr->o, fit_to_world(fr, q.x)));
    v3_store(p->n, fit_to_world(fr, q.n));
    v3_store(p->d1, fit_to_world(fr, q.d1));
    v3_store(p->d2, fit_to_world(fr, q.d2));
    p->H = q.H;
    p->K = q.K;
    p->k1 = q.k1;
    p->k2 = q.k2;
}

void fit_point_nan(surf_point *p)
{
    const double nan = (double) NAN;
    p->H = p->K = p->k1 = p->k2 = nan;
    for (int a = 0; a < 3; a++)
        p->x[a] = p->n[a] = p->d1[a] = p->d2[a] = nan;
}

/* Copy one vertex's result (or its NaNs) to the outputs; the fitted normal too
 * when the runner asked for it (out->n: a normal source).                      */
static void fit_store(est_out *out, size_t i, const surf_point *p)
{
    out->H[i] = p->H;
    out->K[i] = p->K;
    out->k1[i] = p->k1;
    out->k2[i] = p->k2;
    for (int a = 0; a < 3; a++)
        out->d1[3 * i + a] = p->d1[a];
    if (out->n)
        for (int a = 0; a < 3; a++)
            out->n[3 * i + a] = p->n[a];
}

typedef struct {
    const mesh *m;
    est_out *out;
    int deg, with_const, hood, rings;
} fit_ctx;

static size_t fit_size(const void *ctx)
{
    (void) ctx;
    return sizeof(fit_work);
}

static int fit_init(const void *ctx, void *w)
{
    return fit_work_init(w, ((const fit_ctx *) ctx)->m);
}

static void fit_clear(void *w)
{
    fit_work_clear(w);
}

static const vloop_type fit_scratch = {"fit work space", fit_size, fit_init, fit_clear};

static void fit_vertex(const void *ctx, void *scratch, size_t i)
{
    const fit_ctx *cx = ctx;
    const mesh *m = cx->m;
    fit_work *w = scratch;
    surf_point p;
    fit_point_nan(&p);
    vec3 N = fit_area_normal(m, i);
    if (w && isfinite(N.x)) {
        /* Frame at P from the area normal. */
        fit_frame fr;
        double c[FIT_NTERMS];
        fit_frame_make(v3_load(m->x + 3 * i), N, &fr);
        int ok, np;
        switch (cx->hood) {
        case FIT_HOOD_RINGS_CENTRE:
            /* The k-ring and P. */
            np = fit_rings(w, i, cx->rings);
            ok = np >= 0;
            if (ok) {
                w->idx[np++] = (int) i;
                ok = fit_poly(w, &fr, np, cx->deg, cx->with_const, c) == FIT_OK;
            }
            break;
        case FIT_HOOD_RINGS:
            np = fit_rings(w, i, cx->rings);
            ok = np >= 0 && fit_poly(w, &fr, np, cx->deg, cx->with_const, c) == FIT_OK;
            break;
        default:
            /* One-ring fit, else the two-ring. */
            np = fit_ring1(w, i);
            ok = np >= FIT_RING1_MIN && fit_poly(w, &fr, np, cx->deg, cx->with_const, c) == FIT_OK;
            if (!ok) {
                np = fit_ring2(w, i);
                ok = np >= 0 && fit_poly(w, &fr, np, cx->deg, cx->with_const, c) == FIT_OK;
            }
            break;
        }
        if (ok)
            fit_graph_shape(&fr, c, &p);
    }
    fit_store(cx->out, i, &p);
}

int fit_estimate(const mesh *m, est_out *out, int deg, int with_const, int hood, int rings)
{
    HX_ASSERT(deg >= 1 && deg <= FIT_MAXDEG && rings >= 1);
    fit_ctx c = {m, out, deg, with_const, hood, rings};
    int status;
    VLOOP_RUN(status, m, &c, &fit_scratch, fit_vertex);
    return status;
}
