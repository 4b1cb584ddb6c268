/* closest.c: closest points on an analytic surface (closest.h).
 *
 * Problem.  For a point x, minimise f(u, v) = |X(u, v) - x|^2 / 2 over the
 * parameter domain: periodic directions wrapped, the others clamped to their
 * bounds; a spherical surface (surface.h) is taken whole, latitude in
 * [-pi/2, pi/2], and a step past a pole continues on the other side by
 * X(u + pi, pi - v) = X(u, v) (true of both spherical surfaces, checked by the
 * closest test group), so it has no boundary at all; a solve that starts within
 * pi/4 of a pole runs in a second chart whose regular points include the poles
 * (chart_uv below), since Xu vanishes at the poles of (u, v).
 *
 * Global start.  The surface is sampled on a fixed grid of CL_GRID x CL_GRID
 * parameter points; the samples go into a spatial hash (cubic cells of side the
 * largest distance between neighbouring samples, hashed into a table of twice as
 * many buckets as samples, filled by a counting sort) and the start is the nearest
 * sample, found by scanning shells of cells around x's cell until no unscanned
 * cell can hold a closer one (all samples when x lies far outside their bounding
 * box).  O(1) per point near the surface.  A hint (the mesh's own uv, say) is
 * the start instead when it starts at least as close as that sample; the other
 * start is tried only when the first one fails.
 *
 * Local solve.  Newton on f with the derivatives Xu, Xv from the 5-point central
 * difference (X(a - 2h) - 8 X(a - h) + 8 X(a + h) - X(a + 2h)) / (12 h),
 * h = 5e-4 times the side of the domain (error ~ h^4 |X^(5)| / 30 + eps |X| / h,
 * about 1e-13 here).  With r = X - x, n the surface's exact unit normal and
 * g = r - <r, n> n the tangential residual:
 *   gradient   G_a = <X_a, g>           (= <X_a, r>: X_a is tangent to the surface),
 *   Hessian    A_ab = <X_a, X_b> + <r, n> <X_ab, n>,
 *              <X_ab, n> = -(k1 <d1, X_a><d1, X_b> + k2 <d2, X_a><d2, X_b>)
 * from the surface's own principal curvatures and directions (docs/conventions.md:
 * curvature positive where the surface bends away from n), dropping <g, X_ab>,
 * which vanishes at the solution, so the iteration converges quadratically.
 * Using g rather than r makes the fixed point exact whatever the difference error
 * in X_a: G = 0 with Xu, Xv independent means r is parallel to the exact normal.
 * When A is not positive definite (x beyond a focal point) or the Newton step is
 * not a descent direction, the step is Gauss-Newton (A = J^T J, damped by 1e-12
 * of its trace where J^T J is singular, at a pole).  Bounds: a clamped direction
 * whose gradient points out of the domain is held fixed (active) and the step
 * solves for the others (projected Newton, with the full second derivative
 * |X_a|^2 + <r, X_aa> along the free direction, X_aa by the 5-point second
 * difference, since r is not along n on an edge); the step is then clamped to the
 * domain and halved until f decreases (Armijo, factor 1e-4).  Near the solution
 * the decrease of f falls below its round-off before the gradient does, so a full
 * step whose predicted decrease is below that round-off is taken when f does not
 * grow beyond it.
 * Stop: the relative gradient max_a |G_a| / |X_a| over free directions (the
 * tangential residual in length units) is <= 1e-14 max(1, |x|), after which one
 * more Newton step (polish) takes it to round-off; or stagnation (no descent
 * direction, no decrease in 60 halvings, a move below 1e-16 max(1, |x|) in space,
 * or three iterations without halving the relative gradient), accepted when the
 * relative gradient is below 1e-12 max(1, |x|) (a round-off floor), else the point
 * failed; at most 100 iterations.  A point clamped at the end with an
 * outward gradient is status 1.  The truth is sf->eval at the final uv; any
 * non-finite field there makes the point failed (status 2, everything NaN).     */
#include "closest.h"

#include "hx.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define CL_GRID 256         /* samples per direction for the global start */
#define CL_SHELLS 6         /* shells scanned before a point counts as far */
#define CL_MAXIT 100
#define CL_TOL 1e-14
#define CL_TOL_STALL 1e-12

typedef struct {
    const surface *sf;
    const double *par;
    double lo[2], hi[2];    /* domain */
    int per[2];             /* periodic directions */
    int spherical;
    double h[2];            /* difference steps */
} cl_dom;

typedef struct {
    size_t ns;              /* samples */
    double *x;              /* ns by 3 */
    double *uv;             /* ns by 2 */
    size_t nb;              /* buckets, a power of two */
    size_t *start;          /* nb + 1 */
    int *item;              /* ns */
    double lo[3], cs;       /* cell origin and side */
    int64_t ncell[3];
} cl_grid;

static uint64_t cl_hash(int64_t i, int64_t j, int64_t k)
{
    uint64_t h = (uint64_t) i * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t) j * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= (uint64_t) k * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return h ^ (h >> 29);
}

static double wrap(double a, double lo, double L)
{
    if (a >= lo && a < lo + L)
        return a; /* exact: no round trip through a - lo */
    double t = fmod(a - lo, L);
    if (t < 0.0)
        t += L;
    if (t >= L) /* fmod of a tiny negative number plus L rounds to L */
        t = 0.0;
    return lo + t;
}

/* Bring (u, v) into the domain: wrap periodic directions, reflect over the poles
 * of a spherical surface, clamp the rest.  Sets at[a] = -1 / +1 when clamped at
 * the lower / upper bound, else 0.                                              */
static void dom_fix(const cl_dom *d, double *uv, int at[2])
{
    if (d->spherical) {
        /* Latitude into (-pi, pi], then over a pole: (u, v) -> (u + pi, +-pi - v). */
        double v = wrap(uv[1], -HX_PI, 2.0 * HX_PI);
        if (v > 0.5 * HX_PI) {
            v = HX_PI - v;
            uv[0] += HX_PI;
        } else if (v < -0.5 * HX_PI) {
            v = -HX_PI - v;
            uv[0] += HX_PI;
        }
        uv[1] = v;
    }
    for (int a = 0; a < 2; a++) {
        at[a] = 0;
        if (d->per[a])
            uv[a] = wrap(uv[a], d->lo[a], d->hi[a] - d->lo[a]);
        else if (!d->spherical || a == 0) {
            if (uv[a] <= d->lo[a]) {
                uv[a] = d->lo[a];
                at[a] = -1;
            } else if (uv[a] >= d->hi[a]) {
                uv[a] = d->hi[a];
                at[a] = 1;
            }
        }
    }
}

/* Charts.  Chart 0 is the surface's own (u, v), brought into the domain by
 * dom_fix.  Chart 1, for spherical surfaces near a pole (where Xu -> 0 and
 * Newton in (u, v) crawls), is the same surface over unit directions with the
 * axes x and z swapped: c = (c0, c1) gives q = (cos c1 cos c0, cos c1 sin c0,
 * sin c1), p = (q_z, q_y, q_x), and (u, v) = (atan2(p_y, p_x), atan2(p_z,
 * hypot(p_x, p_y))), so the poles p = (0, 0, +-1) are at c = (0, 0) and (pi, 0),
 * regular points of chart 1 (its own poles lie on the equator of chart 0).
 * Chart 1 has no bounds.  (u, v) is the surface's point in direction p by the
 * spherical contract of surface.h.                                              */
static void chart_uv(const cl_dom *d, int chart, double *c, double *uv, int at[2])
{
    if (chart == 0) {
        dom_fix(d, c, at);
        uv[0] = c[0];
        uv[1] = c[1];
        return;
    }
    at[0] = at[1] = 0;
    double q[3] = {cos(c[1]) * cos(c[0]), cos(c[1]) * sin(c[0]), sin(c[1])};
    double px = q[2], py = q[1], pz = q[0];
    double u = atan2(py, px);
    uv[0] = wrap(u, d->lo[0], d->hi[0] - d->lo[0]);
    uv[1] = atan2(pz, hypot(px, py));
}

/* Chart-1 coordinates of the surface point (u, v). */
static void chart1_of(double u, double v, double *c)
{
    double p[3] = {cos(v) * cos(u), cos(v) * sin(u), sin(v)};
    double qx = p[2], qy = p[1], qz = p[0];
    c[0] = atan2(qy, qx);
    c[1] = atan2(qz, hypot(qx, qy));
}

static double dist2(const double *a, const double *b)
{
    double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
}

/* ---- the global start ---------------------------------------------------------- */

static void grid_free(cl_grid *g)
{
    free(g->x);
    free(g->uv);
    free(g->start);
    free(g->item);
    memset(g, 0, sizeof *g);
}

static int64_t grid_cell(const cl_grid *g, const double *x, int c)
{
    double t = floor((x[c] - g->lo[c]) / g->cs);
    if (t < 0.0)
        return -1;
    if (t >= (double) g->ncell[c])
        return g->ncell[c];
    return (int64_t) t;
}

static int grid_build(const cl_dom *d, cl_grid *g)
{
    memset(g, 0, sizeof *g);
    int nu = CL_GRID, nv = CL_GRID;
    /* Periodic: no duplicate seam; else both bounds sampled. */
    int su = d->per[0] ? nu : nu + 1, sv = d->per[1] ? nv : nv + 1;
    g->ns = (size_t) su * (size_t) sv;
    g->x = hx_alloc(3 * g->ns, sizeof *g->x, "closest: start samples");
    g->uv = hx_alloc(2 * g->ns, sizeof *g->uv, "closest: start samples");
    if (!g->x || !g->uv) {
        grid_free(g);
        return HX_ENOMEM;
    }
#pragma omp parallel for schedule(static)
    for (int j = 0; j < sv; j++)
        for (int i = 0; i < su; i++) {
            size_t s = (size_t) j * su + i;
            double u = d->lo[0] + (d->hi[0] - d->lo[0]) * i / nu;
            double v = d->lo[1] + (d->hi[1] - d->lo[1]) * j / nv;
            surf_point p;
            d->sf->eval(d->par, u, v, &p);
            memcpy(g->x + 3 * s, p.x, sizeof p.x);
            g->uv[2 * s] = u;
            g->uv[2 * s + 1] = v;
        }
    /* Cell side: the largest distance between grid neighbours (so a point on the
     * surface has a sample within one cell), and the bounding box. */
    double cs = 0.0;
    for (int c = 0; c < 3; c++) {
        g->lo[c] = INFINITY;
        g->ncell[c] = 0;
    }
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t nfin = 0;
    for (int j = 0; j < sv; j++)
        for (int i = 0; i < su; i++) {
            size_t s = (size_t) j * su + i;
            const double *x = g->x + 3 * s;
            if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])))
                continue;
            nfin++;
            for (int c = 0; c < 3; c++) {
                g->lo[c] = fmin(g->lo[c], x[c]);
                hi[c] = fmax(hi[c], x[c]);
            }
            if (i + 1 < su || d->per[0]) {
                const double *y = g->x + 3 * ((size_t) j * su + (i + 1) % su);
                double e = sqrt(dist2(x, y));
                if (e > cs)
                    cs = e;
            }
            if (j + 1 < sv || d->per[1]) {
                const double *y = g->x + 3 * ((size_t) ((j + 1) % sv) * su + i);
                double e = sqrt(dist2(x, y));
                if (e > cs)
                    cs = e;
            }
        }
    if (nfin == 0 || !(cs > 0.0) || !isfinite(cs)) {
        grid_free(g);
        HX_ERROR(HX_ENUMERIC, "closest: surface %s gives no finite samples on its domain",
                 d->sf->name);
    }
    for (int c = 0; c < 3; c++)
        cs = fmax(cs, (hi[c] - g->lo[c]) / 1e6);
    g->cs = cs;
    for (int c = 0; c < 3; c++)
        g->ncell[c] = (int64_t) floor((hi[c] - g->lo[c]) / cs) + 1;
    g->nb = 1;
    while (g->nb < 2 * g->ns)
        g->nb <<= 1;
    g->start = hx_alloc(g->nb + 1, sizeof *g->start, "closest: hash buckets");
    g->item = hx_alloc(g->ns, sizeof *g->item, "closest: hash items");
    if (!g->start || !g->item) {
        grid_free(g);
        return HX_ENOMEM;
    }
    memset(g->start, 0, (g->nb + 1) * sizeof *g->start);
    for (size_t s = 0; s < g->ns; s++) {
        const double *x = g->x + 3 * s;
        if (isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]))
            g->start[(cl_hash(grid_cell(g, x, 0), grid_cell(g, x, 1), grid_cell(g, x, 2)) &
                      (g->nb - 1)) + 1]++;
    }
    for (size_t b = 0; b < g->nb; b++)
        g->start[b + 1] += g->start[b];
    for (size_t s = 0; s < g->ns; s++) {
        const double *x = g->x + 3 * s;
        if (isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])) {
            size_t b = cl_hash(grid_cell(g, x, 0), grid_cell(g, x, 1), grid_cell(g, x, 2)) &
                       (g->nb - 1);
            g->item[g->start[b]++] = (int) s;
        }
    }
    for (size_t b = g->nb; b > 0; b--)
        g->start[b] = g->start[b - 1];
    g->start[0] = 0;
    return HX_OK;
}

/* Index of the sample nearest to x. */
static size_t grid_nearest(const cl_grid *g, const double *x)
{
    size_t best = 0;
    double bd = INFINITY;
    int64_t c[3];
    int far = 0;
    for (int k = 0; k < 3; k++) {
        double t = floor((x[k] - g->lo[k]) / g->cs);
        far |= t < -(CL_SHELLS - 1) || t > (double) (g->ncell[k] + CL_SHELLS - 2);
        c[k] = far ? 0 : (int64_t) t;
    }
    if (!far) {
        for (int64_t sh = 0; sh < CL_SHELLS; sh++) {
            int64_t a[3], b[3];
            int empty = 0;
            for (int k = 0; k < 3; k++) {
                a[k] = c[k] - sh < 0 ? 0 : c[k] - sh;
                b[k] = c[k] + sh >= g->ncell[k] ? g->ncell[k] - 1 : c[k] + sh;
                empty |= a[k] > b[k];
            }
            for (int64_t i = a[0]; !empty && i <= b[0]; i++)
                for (int64_t j = a[1]; j <= b[1]; j++)
                    for (int64_t k = a[2]; k <= b[2]; k++) {
                        int64_t di = llabs(i - c[0]), dj = llabs(j - c[1]), dk = llabs(k - c[2]);
                        int64_t cheb = di > dj ? di : dj;
                        cheb = cheb > dk ? cheb : dk;
                        if (cheb != sh)
                            continue;
                        size_t bk = cl_hash(i, j, k) & (g->nb - 1);
                        for (size_t t = g->start[bk]; t < g->start[bk + 1]; t++) {
                            double e = dist2(x, g->x + 3 * (size_t) g->item[t]);
                            if (e < bd || (e == bd && (size_t) g->item[t] < best)) {
                                bd = e;
                                best = (size_t) g->item[t];
                            }
                        }
                    }
            /* Unscanned cells are at least sh cells away in some coordinate. */
            double reach = (double) sh * g->cs;
            if (bd <= reach * reach)
                return best;
        }
    }
    /* Far from every sample (or no sample within the shells): scan them all. */
    bd = INFINITY;
    for (size_t s = 0; s < g->ns; s++) {
        double e = dist2(x, g->x + 3 * s);
        if (e < bd) {
            bd = e;
            best = s;
        }
    }
    return best;
}

/* ---- the local solve ---------------------------------------------------------- */

static int point_finite(const surf_point *p)
{
    const double *f[] = {p->x, p->n, p->d1, p->d2};
    for (int k = 0; k < 4; k++)
        for (int c = 0; c < 3; c++)
            if (!isfinite(f[k][c]))
                return 0;
    return isfinite(p->H) && isfinite(p->K) && isfinite(p->k1) && isfinite(p->k2);
}

/* X_a at uv by the 5-point central difference, and X_aa by the 5-point second
 * difference (-X(a+2h) + 16 X(a+h) - 30 X(a) + 16 X(a-h) - X(a-2h)) / (12 h^2)
 * from the same evaluations (x0 = X(uv)).                                       */
static void tangents(const cl_dom *d, int chart, const double *uv, const double *x0, double J[2][3],
                     double D2[2][3])
{
    static const double w[4] = {1.0, -8.0, 8.0, -1.0}, w2[4] = {-1.0, 16.0, 16.0, -1.0},
                        o[4] = {-2.0, -1.0, 1.0, 2.0};
    for (int a = 0; a < 2; a++) {
        double s[3] = {0.0, 0.0, 0.0}, s2[3] = {0.0, 0.0, 0.0};
        for (int q = 0; q < 4; q++) {
            double t[2] = {uv[0], uv[1]};
            t[a] += o[q] * d->h[a];
            surf_point p;
            if (chart == 1) {
                double w2d[2];
                int at[2];
                chart_uv(d, 1, t, w2d, at);
                t[0] = w2d[0];
                t[1] = w2d[1];
            }
            d->sf->eval(d->par, t[0], t[1], &p);
            for (int c = 0; c < 3; c++) {
                s[c] += w[q] * p.x[c];
                s2[c] += w2[q] * p.x[c];
            }
        }
        for (int c = 0; c < 3; c++) {
            J[a][c] = s[c] / (12.0 * d->h[a]);
            D2[a][c] = (s2[c] - 30.0 * x0[c]) / (12.0 * d->h[a] * d->h[a]);
        }
    }
}

typedef struct {
    double uv[2];
    double f;               /* |X - x|^2 / 2 */
    int status;
    surf_point p;
} cl_result;

/* Newton from uv0 for the point x (see the top of the file). */
static void solve_from(const cl_dom *d, const double *x, const double *uv0, cl_result *res)
{
    double L = fmax(1.0, sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
    /* uv: chart coordinates; suv: the surface's (u, v) there. */
    double uv[2] = {uv0[0], uv0[1]}, suv[2];
    int at[2];
    dom_fix(d, uv, at);
    int chart = d->spherical && fabs(uv[1]) > 0.25 * HX_PI;
    /* The start as given (no round trip through chart 1's formulas). */
    suv[0] = uv[0];
    suv[1] = uv[1];
    if (chart == 1)
        chart1_of(uv[0], uv[1], uv);
    surf_point p;
    d->sf->eval(d->par, suv[0], suv[1], &p);
    double r[3] = {p.x[0] - x[0], p.x[1] - x[1], p.x[2] - x[2]};
    double f = 0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    int done = 0, ok = 0;
    double rel = INFINITY;
    int active[2] = {0, 0};
    double best_rel = INFINITY;
    int stall = 0;
    for (int it = 0; it < CL_MAXIT && !done && isfinite(f); it++) {
        double J[2][3], D2[2][3];
        tangents(d, chart, uv, p.x, J, D2);
        double rn = r[0] * p.n[0] + r[1] * p.n[1] + r[2] * p.n[2];
        double g[3] = {r[0] - rn * p.n[0], r[1] - rn * p.n[1], r[2] - rn * p.n[2]};
        double G[2], len[2];
        for (int a = 0; a < 2; a++) {
            G[a] = J[a][0] * g[0] + J[a][1] * g[1] + J[a][2] * g[2];
            len[a] = sqrt(J[a][0] * J[a][0] + J[a][1] * J[a][1] + J[a][2] * J[a][2]);
            /* Clamped with the gradient pointing out: held fixed. */
            active[a] = (at[a] < 0 && G[a] > 0.0) || (at[a] > 0 && G[a] < 0.0);
        }
        rel = 0.0;
        for (int a = 0; a < 2; a++)
            if (!active[a] && len[a] > 0.0) {
                double q = fabs(G[a]) / len[a];
                rel = q > rel || isnan(q) ? q : rel; /* NaN stays NaN: never converged */
            }
        /* Converged: one more step (polish) takes the residual from the
         * tolerance down to round-off at the cost of one evaluation. */
        int polish = rel <= CL_TOL * L;
        if (polish)
            ok = 1;
        /* Stall: three iterations without halving the best relative gradient. */
        else if (rel < 0.5 * best_rel) {
            best_rel = rel;
            stall = 0;
        } else if (++stall >= 3) {
            break;
        }
        /* Newton's matrix from the truth's curvature, else Gauss-Newton. */
        double JJ[3] = {0.0, 0.0, 0.0}; /* (uu, uv, vv) */
        for (int c = 0; c < 3; c++) {
            JJ[0] += J[0][c] * J[0][c];
            JJ[1] += J[0][c] * J[1][c];
            JJ[2] += J[1][c] * J[1][c];
        }
        double A[3] = {JJ[0], JJ[1], JJ[2]};
        {
            double a1 = 0.0, b1 = 0.0, a2 = 0.0, b2 = 0.0;
            for (int c = 0; c < 3; c++) {
                a1 += p.d1[c] * J[0][c];
                b1 += p.d1[c] * J[1][c];
                a2 += p.d2[c] * J[0][c];
                b2 += p.d2[c] * J[1][c];
            }
            double II[3] = {-(p.k1 * a1 * a1 + p.k2 * a2 * a2), -(p.k1 * a1 * b1 + p.k2 * a2 * b2),
                            -(p.k1 * b1 * b1 + p.k2 * b2 * b2)};
            for (int k = 0; k < 3; k++)
                A[k] += rn * II[k];
        }
        double step[2] = {0.0, 0.0};
        for (int pass = 0; pass < 2; pass++) {
            const double *M = pass == 0 ? A : JJ;
            double Muu = M[0], Muv = M[1], Mvv = M[2];
            if (pass == 1) {
                double damp = 1e-12 * (Muu + Mvv);
                Muu += damp;
                Mvv += damp;
            }
            step[0] = step[1] = 0.0;
            int okm = 0;
            if (!active[0] && !active[1]) {
                double det = Muu * Mvv - Muv * Muv;
                if (Muu > 0.0 && det > 0.0 && isfinite(det)) {
                    step[0] = -(Mvv * G[0] - Muv * G[1]) / det;
                    step[1] = -(Muu * G[1] - Muv * G[0]) / det;
                    okm = 1;
                }
            } else if (!active[0] || !active[1]) {
                /* On an edge: 1-D Newton with the full second derivative
                 * |X_a|^2 + <r, X_aa> (r is not along n there), else Gauss-Newton. */
                int a = active[0] ? 1 : 0;
                double Maa = a == 0 ? Muu : Mvv;
                if (pass == 0)
                    Maa = len[a] * len[a] + r[0] * D2[a][0] + r[1] * D2[a][1] + r[2] * D2[a][2];
                if (Maa > 0.0 && isfinite(Maa)) {
                    step[a] = -G[a] / Maa;
                    okm = 1;
                }
            }
            if (okm && isfinite(step[0]) && isfinite(step[1]) &&
                step[0] * G[0] + step[1] * G[1] < 0.0)
                break;
            step[0] = step[1] = 0.0;
        }
        if (step[0] == 0.0 && step[1] == 0.0)
            break; /* no descent direction: stagnation (or converged) */
        /* Backtracking on the clamped step. */
        int accepted = 0;
        double t = 1.0;
        for (int k = 0; k < 60; k++, t *= 0.5) {
            double nuv[2] = {uv[0] + t * step[0], uv[1] + t * step[1]};
            int nat[2];
            double nsuv[2];
            chart_uv(d, chart, nuv, nsuv, nat);
            /* The move for the Armijo test: the step, or up to the bound where clamped
             * (wrapping and reflection do not move the point). */
            double du = nat[0] ? nuv[0] - uv[0] : t * step[0];
            double dv = nat[1] ? nuv[1] - uv[1] : t * step[1];
            surf_point q;
            d->sf->eval(d->par, nsuv[0], nsuv[1], &q);
            double nr[3] = {q.x[0] - x[0], q.x[1] - x[1], q.x[2] - x[2]};
            double nf = 0.5 * (nr[0] * nr[0] + nr[1] * nr[1] + nr[2] * nr[2]);
            /* Near the solution the decrease of f (about G.step, below 1e-20 f when
             * the relative gradient is 1e-10) is lost in the round-off of f,
             * noise = 4 eps max(1, |x|) |r|: a full step whose predicted decrease
             * is below 100 noise is taken when f grows by less than 10 noise, and
             * the stall counter ends a cycle. */
            double pred = -(G[0] * du + G[1] * dv);
            double noise = 4.0 * DBL_EPSILON * L * sqrt(2.0 * f);
            int tiny = k == 0 && pred <= 100.0 * noise && nf <= f + 10.0 * noise;
            if (polish ? nf <= f : nf <= f - 1e-4 * pred || tiny || (nf < f && k > 30)) {
                double moved = 0.0;
                for (int c = 0; c < 3; c++)
                    moved += (q.x[c] - p.x[c]) * (q.x[c] - p.x[c]);
                uv[0] = nuv[0];
                uv[1] = nuv[1];
                suv[0] = nsuv[0];
                suv[1] = nsuv[1];
                at[0] = nat[0];
                at[1] = nat[1];
                p = q;
                memcpy(r, nr, sizeof r);
                f = nf;
                accepted = 1;
                if (sqrt(moved) <= 1e-16 * L)
                    done = 1;
                break;
            }
            if (polish)
                break;
        }
        if (!accepted || polish)
            done = 1;
    }
    if (!ok) {
        /* Stagnated or out of iterations: the relative gradient at the last point. */
        double J[2][3], D2[2][3];
        tangents(d, chart, uv, p.x, J, D2);
        double rn = r[0] * p.n[0] + r[1] * p.n[1] + r[2] * p.n[2];
        double g[3] = {r[0] - rn * p.n[0], r[1] - rn * p.n[1], r[2] - rn * p.n[2]};
        rel = 0.0;
        for (int a = 0; a < 2; a++) {
            double G = J[a][0] * g[0] + J[a][1] * g[1] + J[a][2] * g[2];
            double len = sqrt(J[a][0] * J[a][0] + J[a][1] * J[a][1] + J[a][2] * J[a][2]);
            active[a] = (at[a] < 0 && G > 0.0) || (at[a] > 0 && G < 0.0);
            if (!active[a] && len > 0.0) {
                double q = fabs(G) / len;
                rel = q > rel || isnan(q) ? q : rel;
            }
        }
        ok = rel <= CL_TOL_STALL * L;
    }
    res->uv[0] = suv[0];
    res->uv[1] = suv[1];
    res->f = f;
    res->p = p;
    if (!ok || !isfinite(f) || !point_finite(&p))
        res->status = CLOSEST_FAILED;
    else
        res->status = active[0] || active[1] ? CLOSEST_CLAMPED : CLOSEST_OK;
}

/* ---- entry points --------------------------------------------------------------- */

static void set_failed(size_t i, double *uv, surf_point *p, double *dist, unsigned char *status)
{
    uv[2 * i] = uv[2 * i + 1] = NAN;
    if (p) {
        surf_point *q = p + i;
        for (int c = 0; c < 3; c++)
            q->x[c] = q->n[c] = q->d1[c] = q->d2[c] = NAN;
        q->H = q->K = q->k1 = q->k2 = NAN;
    }
    if (dist)
        dist[i] = NAN;
    if (status)
        status[i] = CLOSEST_FAILED;
}

int closest_points(const surface *sf, const double *par, size_t n, const double *xyz,
                   const double *hint_uv, double *uv, surf_point *p, double *dist,
                   unsigned char *status)
{
    double def[SURF_MAXPAR] = {0};
    if (!par) {
        for (int k = 0; k < sf->npar; k++)
            def[k] = sf->par_default[k];
        par = def;
    }
    if (sf->check && sf->check(par))
        return HX_EINVAL;
    if (n == 0)
        return HX_OK;
    cl_dom d = {.sf = sf, .par = par, .lo = {sf->u0, sf->v0}, .hi = {sf->u1, sf->v1},
                .per = {sf->periodic_u, sf->periodic_v}, .spherical = sf->spherical};
    if (d.spherical) {
        d.lo[1] = -0.5 * HX_PI;
        d.hi[1] = 0.5 * HX_PI;
    }
    for (int a = 0; a < 2; a++)
        d.h[a] = 5e-4 * (d.hi[a] - d.lo[a]);
    cl_grid g;
    int rc = grid_build(&d, &g);
    if (rc)
        return rc;
#pragma omp parallel for schedule(dynamic, 64)
    for (long li = 0; li < (long) n; li++) {
        size_t i = (size_t) li;
        const double *x = xyz + 3 * i;
        if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]))) {
            set_failed(i, uv, p, dist, status);
            continue;
        }
        cl_result best, other;
        size_t s = grid_nearest(&g, x);
        const double *start = g.uv + 2 * s, *second = NULL;
        if (hint_uv && isfinite(hint_uv[2 * i]) && isfinite(hint_uv[2 * i + 1])) {
            /* The hint, when it starts at least as close as the nearest sample; the
             * other start only if the first one fails. */
            double h[2] = {hint_uv[2 * i], hint_uv[2 * i + 1]};
            int at[2];
            dom_fix(&d, h, at);
            surf_point e;
            sf->eval(par, h[0], h[1], &e);
            if (dist2(e.x, x) <= dist2(g.x + 3 * s, x)) {
                second = start;
                start = hint_uv + 2 * i;
            } else {
                second = hint_uv + 2 * i;
            }
        }
        solve_from(&d, x, start, &best);
        if (best.status == CLOSEST_FAILED && second) {
            solve_from(&d, x, second, &other);
            best = other;
        }
        if (best.status == CLOSEST_FAILED) {
            set_failed(i, uv, p, dist, status);
            continue;
        }
        uv[2 * i] = best.uv[0];
        uv[2 * i + 1] = best.uv[1];
        if (p)
            p[i] = best.p;
        if (dist)
            dist[i] = sqrt(2.0 * best.f);
        if (status)
            status[i] = (unsigned char) best.status;
    }
    grid_free(&g);
    return HX_OK;
}

void closest_status_counts(const unsigned char *status, size_t n, size_t counts[3])
{
    counts[0] = counts[1] = counts[2] = 0;
    for (size_t i = 0; i < n; i++)
        counts[status[i] <= 2 ? status[i] : 2]++;
}
