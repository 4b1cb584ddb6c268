/* test_lsq.c: the small solvers and closed forms that replaced general GSL calls in
 * the estimators' inner loops, each against the GSL routine it replaced:
 *   lsq_solve (scaled normal equations + Cholesky, pivoted-QR fallback), lsq_chol and
 *   lsq_solve_gsl_chol (GSL's Cholesky on views) against GSL's pivoted QR
 *   (lsq_solve_qrpt) on random well-conditioned, ill-conditioned and rank-deficient
 *   systems of the fits' sizes (19 x 15: the degree-4 jet on a valence-6 two-ring);
 *   t2_eigen (closed form) against gsl_eigen_symmv, which it replaced;
 *   the fit's closed-form principal direction (fit_graph_shape) against shape_graph;
 *   the one-atan2 angle sum of cotan_vertex_angles against the sum of v3_angle.
 * Random systems: A = U diag(s) V^T with U (m by n, orthonormal columns) and V
 * (n by n, orthogonal) from the QR of Gaussian matrices and singular values s
 * spread log-uniformly over [1/cond, 1], so cond(A) = cond exactly; the columns are
 * then scaled by random powers of ten (the solvers' column scaling must undo that).  */
#include "../harness/cotan.h"
#include "../harness/fit.h"
#include "../harness/hxtest.h"
#include "../harness/lsq.h"
#include "../harness/shape.h"
#include "../harness/tensor2.h"
#include "../harness/test_util.h"
#include "estimator.h"

#include <float.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TL_MAXM 40

/* Orthonormal columns: the first cols columns of Q in the QR of a Gaussian rows x cols. */
static void tl_orth(gsl_rng *rng, size_t rows, size_t cols, double *Q)
{
    double M[TL_MAXM * LSQ_MAXN], tau[LSQ_MAXN], Qf[TL_MAXM * TL_MAXM], R[TL_MAXM * LSQ_MAXN];
    for (size_t k = 0; k < rows * cols; k++)
        M[k] = gsl_ran_gaussian(rng, 1.0);
    gsl_matrix_view Mm = gsl_matrix_view_array(M, rows, cols);
    gsl_vector_view tv = gsl_vector_view_array(tau, cols);
    gsl_matrix_view Qm = gsl_matrix_view_array(Qf, rows, rows), Rm = gsl_matrix_view_array(R, rows, cols);
    HX_ASSERT(gsl_linalg_QR_decomp(&Mm.matrix, &tv.vector) == 0);
    HX_ASSERT(gsl_linalg_QR_unpack(&Mm.matrix, &tv.vector, &Qm.matrix, &Rm.matrix) == 0);
    for (size_t i = 0; i < rows; i++)
        for (size_t j = 0; j < cols; j++)
            Q[i * cols + j] = Qf[i * rows + j];
}

/* A random m x n system whose column-scaled matrix has condition about cond (rank
 * n - 1 when cond is infinite: one column a combination of two others); columns
 * scaled by sc (returned), b = A x + noise * random residual, x returned.         */
static void tl_system(gsl_rng *rng, size_t m, size_t n, double cond, double noise, double *A,
                      double *b, double *x, double *sc)
{
    double U[TL_MAXM * LSQ_MAXN], V[LSQ_MAXN * LSQ_MAXN], s[LSQ_MAXN];
    tl_orth(rng, m, n, U);
    tl_orth(rng, n, n, V);
    for (size_t k = 0; k < n; k++)
        s[k] = isfinite(cond) ? pow(cond, -gsl_rng_uniform(rng)) : 0.1 + gsl_rng_uniform(rng);
    if (isfinite(cond)) {
        s[0] = 1.0;
        s[n - 1] = 1.0 / cond;
    }
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < n; j++) {
            double v = 0.0;
            for (size_t k = 0; k < n; k++)
                v += U[i * n + k] * s[k] * V[j * n + k];
            A[i * n + j] = v;
        }
    if (!isfinite(cond))
        for (size_t i = 0; i < m; i++)
            A[i * n + n - 1] = 0.5 * A[i * n] - 2.0 * A[i * n + 1];
    /* Columns in different units (and the solution in their inverse units, so that
     * every column contributes to b alike).                                      */
    for (size_t j = 0; j < n; j++) {
        sc[j] = pow(10.0, floor(6.0 * gsl_rng_uniform(rng)) - 3.0);
        for (size_t i = 0; i < m; i++)
            A[i * n + j] *= sc[j];
        x[j] = gsl_ran_gaussian(rng, 1.0) / sc[j];
    }
    for (size_t i = 0; i < m; i++) {
        double v = 0.0;
        for (size_t j = 0; j < n; j++)
            v += A[i * n + j] * x[j];
        b[i] = v + noise * gsl_ran_gaussian(rng, 1.0);
    }
}

/* max_k |x_k - y_k| sc_k / max_k |y_k| sc_k: the difference in the column units. */
static double tl_reldiff(const double *x, const double *y, const double *sc, size_t n)
{
    double d = 0.0, s = 0.0;
    for (size_t k = 0; k < n; k++) {
        double u = sc ? sc[k] : 1.0;
        d = fmax(d, fabs(x[k] - y[k]) * u);
        s = fmax(s, fabs(y[k]) * u);
    }
    return d / s;
}

/* Every solver against GSL's pivoted QR on the same systems. */
static void test_lsq_random(void)
{
    static const size_t sizes[][2] = {{6, 3}, {6, 5}, {12, 6}, {18, 7}, {19, 10}, {30, 10}, {19, 15}, {40, 15}, {40, 16}};
    static const double conds[] = {1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e7, 1e10, 1e14, INFINITY};
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 42);
    double worst_acc = 0.0, worst_gsl = 0.0, worst_direct = 0.0, worst_true = 0.0;
    int accepted_ill = 0, refused_well = 0, fallback_diff = 0, singular_diff = 0, nsys = 0;
    for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
        size_t m = sizes[z][0], n = sizes[z][1];
        for (size_t c = 0; c < sizeof conds / sizeof conds[0]; c++)
            for (int rep = 0; rep < 20; rep++) {
                double A[TL_MAXM * LSQ_MAXN], b[TL_MAXM], A1[TL_MAXM * LSQ_MAXN], b1[TL_MAXM];
                double A2[TL_MAXM * LSQ_MAXN], b2[TL_MAXM], res[TL_MAXM];
                double xq[LSQ_MAXN], xs[LSQ_MAXN], xc[LSQ_MAXN], xg[LSQ_MAXN], xt[LSQ_MAXN], sc[LSQ_MAXN];
                tl_system(rng, m, n, conds[c], rep % 2 ? 1e-3 : 0.0, A, b, xt, sc);
                nsys++;
                memcpy(A1, A, sizeof A);
                memcpy(b1, b, sizeof b);
                memcpy(A2, A, sizeof A);
                memcpy(b2, b, sizeof b);
                int rq = lsq_solve_qrpt(A1, m, n, b1, xq, res, 1e-12);
                int rs = lsq_solve(A2, m, n, b2, xs, res, 1e-12);
                double G[LSQ_MAXN * LSQ_MAXN], r[LSQ_MAXN];
                lsq_gram(A, m, n, b, G, r);
                int rc = lsq_chol(G, n, r, xc, LSQ_COND_MAX);
                if (!isfinite(conds[c])) {
                    /* Rank deficient: the decision is the pivoted QR's. */
                    singular_diff += rc == LSQ_OK || rs != rq;
                    continue;
                }
                /* cond(A D) <= 100 is always accepted (the bound is within n of it);
                 * above 1e3 never (the bound is a bound).                            */
                if (conds[c] <= 100.0 / (double) n)
                    refused_well += rc != LSQ_OK;
                if (conds[c] >= 1e4)
                    accepted_ill += rc == LSQ_OK;
                if (rc == LSQ_OK) {
                    /* Accepted: within 1e6 eps of the pivoted QR (lsq.h), and lsq_solve
                     * is exactly that solution.                                      */
                    HX_ASSERT(rq == 0);
                    worst_acc = fmax(worst_acc, tl_reldiff(xc, xq, sc, n));
                    worst_true = fmax(worst_true, tl_reldiff(xc, xt, sc, n) - 2.0 * tl_reldiff(xq, xt, sc, n));
                    worst_direct = fmax(worst_direct, rs == 0 ? tl_reldiff(xs, xc, sc, n) : 1.0);
                    if (conds[c] <= 100.0 && lsq_solve_gsl_chol(A, m, n, b, xg) == 0)
                        worst_gsl = fmax(worst_gsl, tl_reldiff(xg, xq, sc, n));
                } else {
                    /* Refused: lsq_solve is the pivoted QR, bit for bit. */
                    fallback_diff += rs != rq || (rq == 0 && memcmp(xs, xq, n * sizeof *xs) != 0);
                }
            }
    }
    CHECK(nsys == (int) (sizeof sizes / sizeof sizes[0]) * 10 * 20);
    CHECK(refused_well == 0);
    CHECK(accepted_ill == 0);
    CHECK(fallback_diff == 0);
    CHECK(singular_diff == 0);
    /* Accepted: within 1e6 eps of the pivoted QR, and no more than that worse than it
     * against the true solution of the (consistent or noisy) system.            */
    CHECK_LE(worst_acc, 1e6 * DBL_EPSILON);
    CHECK_LE(worst_true, 1e6 * DBL_EPSILON);
    CHECK(worst_direct == 0.0);
    CHECK_LE(worst_gsl, 1e-10);
    gsl_rng_free(rng);
}

/* The well-conditioned systems of a real fit: lsq_solve against the pivoted QR. */
static void test_lsq_fit_systems(void)
{
    /* The jet3 design of a perturbed valence-6 two-ring in the unit disc. */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    double worst = 0.0;
    int refused = 0;
    for (int rep = 0; rep < 200; rep++) {
        double A[19 * 10], b[19], A1[19 * 10], b1[19], res[19], xq[10], xs[10];
        for (int a = 0; a < 19; a++) {
            double rad = a == 0 ? 0.0 : a <= 6 ? 0.5 : 1.0;
            double ph = 2.0 * HX_PI * a / (a <= 6 ? 6.0 : 12.0) + 0.3 * gsl_ran_gaussian(rng, 0.1);
            double X = rad * cos(ph) + 0.05 * gsl_ran_gaussian(rng, 1.0);
            double Y = rad * sin(ph) + 0.05 * gsl_ran_gaussian(rng, 1.0);
            double xp[4] = {1, X, X * X, X * X * X}, yp[4] = {1, Y, Y * Y, Y * Y * Y};
            for (int k = 0, d = 0; d <= 3; d++)
                for (int j = 0; j <= d; j++)
                    A[a * 10 + k++] = xp[d - j] * yp[j];
            b[a] = 0.3 * X * X - 0.2 * X * Y + 0.1 * Y * Y * Y + 1e-4 * gsl_ran_gaussian(rng, 1.0);
        }
        double G[100], r[10], xc[10];
        lsq_gram(A, 19, 10, b, G, r);
        refused += lsq_chol(G, 10, r, xc, LSQ_COND_MAX) != LSQ_OK;
        memcpy(A1, A, sizeof A);
        memcpy(b1, b, sizeof b);
        CHECK(lsq_solve_qrpt(A1, 19, 10, b1, xq, res, 1e-12) == 0);
        CHECK(lsq_solve(A, 19, 10, b, xs, res, 1e-12) == 0);
        worst = fmax(worst, tl_reldiff(xs, xq, NULL, 10));
    }
    CHECK(refused == 0);
    CHECK_LE(worst, 1e-11);
    gsl_rng_free(rng);
}

/* The GSL reference: gsl_eigen_symmv on stack views of [[a, b], [b, c]], scaled
 * exactly by a power of two (GSL does not converge on subnormal input); the former
 * t2_eigen.  l[0] >= l[1], v the eigenvector of l[0].                             */
static int tl_eigen_gsl(double a, double b, double c, gsl_eigen_symmv_workspace *ws, double l[2],
                        double v[2])
{
    double big = fmax(fabs(a), fmax(fabs(b), fabs(c)));
    if (big == 0.0) {
        l[0] = l[1] = 0.0;
        v[0] = 1.0;
        v[1] = 0.0;
        return 0;
    }
    int ex;
    frexp(big, &ex);
    double A[4] = {ldexp(a, -ex), ldexp(b, -ex), ldexp(b, -ex), ldexp(c, -ex)}, ev[2], V[4];
    gsl_matrix_view Am = gsl_matrix_view_array(A, 2, 2);
    gsl_vector_view e = gsl_vector_view_array(ev, 2);
    gsl_matrix_view Vm = gsl_matrix_view_array(V, 2, 2);
    if (gsl_eigen_symmv(&Am.matrix, &e.vector, &Vm.matrix, ws) != 0)
        return -1;
    gsl_eigen_symmv_sort(&e.vector, &Vm.matrix, GSL_EIGEN_SORT_VAL_DESC);
    l[0] = ldexp(ev[0], ex);
    l[1] = ldexp(ev[1], ex);
    v[0] = V[0];
    v[1] = V[2];
    return 0;
}

/* t2_eigen (closed form) against gsl_eigen_symmv. */
static void test_lsq_eigen2(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 3);
    gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(2);
    double worst_l = 0.0, worst_v = 0.0;
    int bad = 0;
    for (int rep = 0; rep < 2000; rep++) {
        double sc = rep < 100 ? 1e-310 : rep < 200 ? 1e300 : pow(10.0, 8.0 * gsl_rng_uniform(rng) - 4.0);
        double a = sc * gsl_ran_gaussian(rng, 1.0), b = sc * gsl_ran_gaussian(rng, 1.0);
        double c = sc * gsl_ran_gaussian(rng, 1.0);
        if (rep % 7 == 0)
            b = 0.0;
        if (rep % 11 == 0)
            c = a;
        double lg[2], vg[2], lc[2] = {0.0, 0.0}, vc[2] = {0.0, 0.0};
        int rg = tl_eigen_gsl(a, b, c, ws, lg, vg), rc = t2_eigen(a, b, c, lc, vc);
        bad += rg != rc;
        if (rg != 0)
            continue;
        double big = fmax(fabs(a), fmax(fabs(b), fabs(c)));
        worst_l = fmax(worst_l, fmax(fabs(lc[0] - lg[0]), fabs(lc[1] - lg[1])) / big);
        bad += !(lc[0] >= lc[1]) || fabs(hypot(vc[0], vc[1]) - 1.0) > 1e-15;
        /* Eigenvector of l[0] (modulo sign) where the eigenvalues are apart. */
        if (lg[0] - lg[1] > 1e-6 * big)
            worst_v = fmax(worst_v, 1.0 - fabs(vc[0] * vg[0] + vc[1] * vg[1]));
    }
    /* Special cases: zero, a multiple of the identity, non-finite. */
    double l[2], v[2];
    CHECK(t2_eigen(0.0, 0.0, 0.0, l, v) == 0 && l[0] == 0.0 && l[1] == 0.0 && v[0] == 1.0);
    CHECK(t2_eigen(2.5, 0.0, 2.5, l, v) == 0 && l[0] == 2.5 && l[1] == 2.5 && v[0] == 1.0);
    CHECK(t2_eigen((double) NAN, 0.0, 1.0, l, v) == -1);
    CHECK(t2_eigen(1.0, (double) INFINITY, 1.0, l, v) == -1);
    CHECK(bad == 0);
    CHECK_LE(worst_l, 8.0 * DBL_EPSILON);
    CHECK_LE(worst_v, 1e-9);
    gsl_eigen_symmv_free(ws);
    gsl_rng_free(rng);
}

/* fit_graph_shape (closed-form direction) against shape_graph (atan2, cos, sin). */
static void test_lsq_graph_shape(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    fit_frame fr = {v3(0, 0, 0), v3(1, 0, 0), v3(0, 1, 0), v3(0, 0, 1)};
    int same = 0, n = 0;
    double worst = 0.0;
    for (int rep = 0; rep < 1000; rep++) {
        double c[FIT_NTERMS] = {0};
        for (int k = 0; k < 6; k++)
            c[k] = gsl_ran_gaussian(rng, 1.0);
        if (rep % 5 == 0)
            c[4] = 0.0, c[5] = c[3];    /* umbilic of the symmetric part */
        surf_point p, q;
        fit_graph_shape(&fr, c, &p);
        shape_graph(0.0, 0.0, c[0], c[1], c[2], 2.0 * c[3], c[4], 2.0 * c[5], &q);
        same += p.H == q.H && p.K == q.K && p.k1 == q.k1 && p.k2 == q.k2;
        n++;
        if (q.k1 - q.k2 > 1e-6)
            for (int a = 0; a < 3; a++)
                worst = fmax(worst, fabs(p.d1[a] - q.d1[a]) + fabs(p.d2[a] - q.d2[a]));
    }
    CHECK(same == n);
    CHECK_LE(worst, 1e-9);
    gsl_rng_free(rng);
}

/* cotan_vertex_angles: one atan2 per vertex, against the sum of v3_angle. */
static void test_lsq_angle_sum(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 9);
    double worst = 0.0;
    int bad = 0;
    for (int rep = 0; rep < 300; rep++) {
        int deg = 3 + rep % 14;
        double phi[32], kappa[32], s[32], step = 2.0 * HX_PI / deg;
        for (int j = 0; j < deg; j++) {
            phi[j] = j * step + 0.45 * step * (gsl_rng_uniform(rng) - 0.5);
            /* Cones (angle sum < 2 pi) and saddles (> 2 pi, up to about 3 pi). */
            kappa[j] = fmax(-14.0, fmin(14.0, (rep % 3 == 0 ? 12.0 : 4.0) * gsl_ran_gaussian(rng, 1.0)));
            s[j] = 0.02 + 0.04 * gsl_rng_uniform(rng);
        }
        mesh *m = tu_fan(deg, phi, kappa, s);
        /* Tiny and huge fans: the running product would underflow or overflow without
         * its rescaling (|a x b| itself is representable down to about 1e-75).     */
        double scale = rep % 10 == 0 ? 1e-70 : rep % 10 == 1 ? 1e70 : 1.0;
        for (size_t k = 0; k < 3 * m->nv; k++)
            m->x[k] *= scale;
        cotan_sums c, c0;
        double sum;
        if (cotan_vertex_angles(m, 0, &c, &sum) != 0 || cotan_vertex(m, 0, &c0) != 0) {
            bad++;
            mesh_free(m);
            continue;
        }
        const int *r = m->ring + m->ring_off[0];
        vec3 P = v3_load(m->x);
        double ref = 0.0;
        for (int j = 0; j < deg; j++)
            ref += v3_angle(v3_sub(v3_load(m->x + 3 * r[j]), P), v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P));
        worst = fmax(worst, fabs(sum - ref));
        bad += memcmp(&c, &c0, sizeof c) != 0;
        mesh_free(m);
    }
    CHECK(bad == 0);
    CHECK_LE(worst, 64.0 * DBL_EPSILON);
    gsl_rng_free(rng);
}

void test_lsq(void)
{
    test_lsq_random();
    test_lsq_fit_systems();
    test_lsq_eigen2();
    test_lsq_graph_shape();
    test_lsq_angle_sum();
}
