/* stablew.c: bounded exact quadrature weights and the Euler fit (see stablew.h).
 *
 *   w = w0 - U S^{-1} V^T (C w0 - b),   C^T = U S V^T,  rows of C: 1, cos 2phi, sin 2phi
 *   (F2), cos 4phi, sin 4phi (F4);  Euler fit (H, A, B) = V S^{-1} U^T k.
 * Exactness conditions from Langer, Belyaev, Seidel, "Exact and interpolatory
 * quadratures for curvature tensor estimation" (2007), Sec. 3.2 (Theorems 3.2, 3.3);
 * the bounded weights and the fit are this harness's own (docs/conventions.md).              */
#include "stablew.h"

#include "fan.h"
#include "hx.h"
#include "tensor2.h"
#include "vloop.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int stablew_ws_init(stablew_ws *ws, int cap)
{
    memset(ws, 0, sizeof *ws);
    if (cap < 1)
        cap = 1;
    ws->cap = cap;
    /* One block: k, ang, phi, w, wt (cap each), t (3 cap), U (STABLEW_PMAX cap). */
    size_t c = (size_t) cap;
    ws->k = hx_alloc((8 + STABLEW_PMAX) * c, sizeof(double), "stablew workspace");
    ws->eig = gsl_eigen_symmv_alloc(2);
    if (!ws->k || !ws->eig) {
        if (ws->k && !ws->eig)
            HX_REPORT(HX_ENOMEM, "out of memory: stablew eigen workspace");
        stablew_ws_clear(ws);
        return HX_ENOMEM;
    }
    ws->ang = ws->k + c;
    ws->phi = ws->ang + c;
    ws->w = ws->phi + c;
    ws->wt = ws->w + c;
    ws->t = ws->wt + c;
    ws->U = ws->t + 3 * c;
    return HX_OK;
}

void stablew_ws_clear(stablew_ws *ws)
{
    if (ws->eig)
        gsl_eigen_symmv_free(ws->eig);
    free(ws->k);
    memset(ws, 0, sizeof *ws);
}

stablew_ws *stablew_ws_alloc(int cap)
{
    stablew_ws *ws = hx_alloc(1, sizeof *ws, "stablew workspace");
    if (ws && stablew_ws_init(ws, cap)) {
        free(ws);
        return NULL;
    }
    return ws;
}

void stablew_ws_free(stablew_ws *ws)
{
    if (!ws)
        return;
    stablew_ws_clear(ws);
    free(ws);
}

int stablew_load(stablew_ws *ws, const mesh *m, size_t i, const double n[3])
{
    int deg = fan_load(m, i, n, 1, ws->k, ws->ang, ws->t, ws->cap);
    if (deg < 0)
        return -1;
    /* Tangent frame from n alone: project the axis least aligned with n. */
    t2_frame(v3_load(n), &ws->e1, &ws->e2);
    /* Angles of the projected edges in that frame. */
    for (int j = 0; j < deg; j++) {
        vec3 t = v3_load(ws->t + 3 * j);
        ws->phi[j] = atan2(v3_dot(t, ws->e2), v3_dot(t, ws->e1));
        if (!isfinite(ws->phi[j]) || !isfinite(ws->k[j]))
            return -1;
    }
    return deg;
}

void stablew_prior(int m, const double *phi, double *w0)
{
    /* beta_j = (phi_{j+1} - phi_j) mod 2pi in [0, 2pi); w0_j ~ (beta_{j-1} + beta_j) / 2. */
    double sum = 0.0, beta_prev = 0.0, beta0 = 0.0;
    for (int j = 0; j < m; j++) {
        double beta = fmod(phi[(j + 1) % m] - phi[j], 2.0 * HX_PI);
        if (beta < 0.0)
            beta += 2.0 * HX_PI;
        if (j == 0)
            beta0 = beta;
        else
            w0[j] = 0.5 * (beta_prev + beta);
        sum += beta;
        beta_prev = beta;
    }
    if (m > 0)
        w0[0] = 0.5 * (beta_prev + beta0);
    for (int j = 0; j < m; j++)
        w0[j] = sum > 0.0 ? w0[j] / sum : 1.0 / m;
}

/* Row j of C^T: 1, cos 2phi, sin 2phi (F2), cos 4phi, sin 4phi (F4). */
static int stablew_row(double phi, unsigned freqs, double *row)
{
    int p = 0;
    row[p++] = 1.0;
    if (freqs & STABLEW_F2) {
        row[p++] = cos(2.0 * phi);
        row[p++] = sin(2.0 * phi);
    }
    if (freqs & STABLEW_F4) {
        row[p++] = cos(4.0 * phi);
        row[p++] = sin(4.0 * phi);
    }
    return p;
}

static int stablew_nconstr(unsigned freqs)
{
    return 1 + ((freqs & STABLEW_F2) ? 2 : 0) + ((freqs & STABLEW_F4) ? 2 : 0);
}

/* Thin SVD of C^T (m by p) into ws->U, ws->S, ws->V; 0, or -1 if rank deficient. */
static int stablew_svd(stablew_ws *ws, int m, const double *phi, unsigned freqs)
{
    int p = stablew_nconstr(freqs);
    if (m < p || m > ws->cap)
        return -1;
    for (int j = 0; j < m; j++)
        stablew_row(phi[j], freqs, ws->U + (size_t) p * j);
    gsl_matrix_view A = gsl_matrix_view_array(ws->U, (size_t) m, (size_t) p);
    gsl_matrix_view V = gsl_matrix_view_array(ws->V, (size_t) p, (size_t) p);
    gsl_vector_view S = gsl_vector_view_array(ws->S, (size_t) p);
    gsl_vector_view work = gsl_vector_view_array(ws->work, (size_t) p);
    if (gsl_linalg_SV_decomp(&A.matrix, &V.matrix, &S.vector, &work.vector) != 0)
        return -1;
    /* Singular values come sorted, largest first. */
    if (!(ws->S[p - 1] > STABLEW_RCOND * ws->S[0]))
        return -1;
    return 0;
}

int stablew_weights(stablew_ws *ws, int m, const double *phi, unsigned freqs, double *w)
{
    int p = stablew_nconstr(freqs);
    if (m < 1 || stablew_svd(ws, m, phi, freqs) != 0) {
        for (int j = 0; j < m; j++)
            w[j] = (double) NAN;
        return -1;
    }
    /* Prior and its residual r = C w0 - b. */
    stablew_prior(m, phi, w);
    double r[STABLEW_PMAX] = {0}, row[STABLEW_PMAX];
    for (int j = 0; j < m; j++) {
        stablew_row(phi[j], freqs, row);
        for (int c = 0; c < p; c++)
            r[c] += row[c] * w[j];
    }
    r[0] -= 1.0;
    /* y = S^{-1} V^T r, then the minimum-norm correction w -= U y. */
    double y[STABLEW_PMAX];
    for (int c = 0; c < p; c++) {
        double s = 0.0;
        for (int d = 0; d < p; d++)
            s += ws->V[d * p + c] * r[d];
        y[c] = s / ws->S[c];
    }
    for (int j = 0; j < m; j++) {
        const double *u = ws->U + (size_t) p * j;
        double s = 0.0;
        for (int c = 0; c < p; c++)
            s += u[c] * y[c];
        w[j] -= s;
    }
    return 0;
}

int stablew_euler(stablew_ws *ws, int m, const double *phi, const double *k, double x[3])
{
    if (stablew_svd(ws, m, phi, STABLEW_F2) != 0) {
        x[0] = x[1] = x[2] = (double) NAN;
        return -1;
    }
    /* x = V S^{-1} U^T k. */
    double y[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < m; j++)
        for (int c = 0; c < 3; c++)
            y[c] += ws->U[3 * j + c] * k[j];
    for (int c = 0; c < 3; c++)
        y[c] /= ws->S[c];
    for (int r = 0; r < 3; r++)
        x[r] = ws->V[3 * r] * y[0] + ws->V[3 * r + 1] * y[1] + ws->V[3 * r + 2] * y[2];
    return 0;
}

vec3 stablew_dir(const stablew_ws *ws, double theta)
{
    return v3_add(v3_scale(ws->e1, cos(theta)), v3_scale(ws->e2, sin(theta)));
}

typedef struct {
    const mesh *m;
    const double *n;
    est_out *out;
    stablew_vertex_fn *fn;
} stablew_ctx;

/* Per-thread workspace; no allocation per vertex. */
static size_t stablew_size(const void *ctx)
{
    (void) ctx;
    return sizeof(stablew_ws);
}

static int stablew_init(const void *ctx, void *ws)
{
    return stablew_ws_init(ws, ((const stablew_ctx *) ctx)->m->max_valence);
}

static void stablew_clear(void *ws)
{
    stablew_ws_clear(ws);
}

static const vloop_type stablew_scratch = {"stablew workspace", stablew_size, stablew_init, stablew_clear};

static void stablew_vertex(const void *ctx, void *scratch, size_t i)
{
    const stablew_ctx *c = ctx;
    stablew_ws *ws = scratch;
    int deg = ws ? stablew_load(ws, c->m, i, c->n + 3 * i) : -1;
    if (deg < 0) {
        t2_nan(c->out, i);
        return;
    }
    c->fn(ws, deg, i, c->out);
}

int stablew_compute(const mesh *m, const double *n, est_out *out, stablew_vertex_fn *fn)
{
    stablew_ctx c = {m, n, out, fn};
    int status;
    VLOOP_RUN(status, m, &c, &stablew_scratch, stablew_vertex);
    return status;
}

int stablew_gauss_weights(stablew_ws *ws, int m)
{
    if (stablew_weights(ws, m, ws->phi, STABLEW_F4, ws->wt) != 0)
        return -1;
    /* Distance from rank deficiency of the 3-row system (S sorted, largest first). */
    return ws->S[2] >= STABLEW_WT_RCOND * ws->S[0] ? 0 : -1;
}
