/* iccm.c: interpolated corrected curvature measures (needs a normal field).
 *
 * The corrected normal field u is the linear interpolation of the vertex normals
 * (the study's normal array) over each triangle (a, b, c) with normals (ua, ub, uc),
 * ubar = (ua + ub + uc)/3.  Per triangle (Lachaud, Romon, Thibert, Coeurjolly 2020,
 * Sec. 4, the closed forms of the interpolated corrected measures):
 *   mu0 = 1/2 <ubar, (b - a) x (c - a)>                                   (area)
 *   mu1 = 1/2 <ubar, (uc - ub) x a + (ua - uc) x b + (ub - ua) x c>       (2 H dA)
 *   mu2 = 1/2 <ua, ub x uc>                                               (K dA)
 *   mu^{X,Y} = 1/2 <ubar, <Y, uc - ua> X x (b - a) - <Y, ub - ua> X x (c - a)>
 *            = X^T T Y,  T = 1/2 [ ((b-a) x ubar) (uc-ua)^T - ((c-a) x ubar) (ub-ua)^T ].
 * mu1 is translation invariant; it is evaluated with a at the origin.
 * Vertex values: the measures summed over the faces of the vertex's fan (the ratio is
 * the same with the 1/3 weights of a vertex's share), then
 *   H = mu1 / (2 mu0),  K = mu2 / mu0,  k1,2 = H +- sqrt(max(H^2 - K, 0)),
 * so H = (k1 + k2)/2 always and K = k1 k2 whenever H^2 >= K.  d1: the eigenvector of
 * the largest eigenvalue of  B = -P sym(T) P / mu0  (sym(T) = (T + T^T)/2, P the
 * projection on the tangent plane of the vertex normal), the discrete shape operator
 * (its trace is exactly mu1/mu0 up to the normal component, since tr T = -mu1).
 * Derivation of the factors and signs (checked in estimators/test_fits.c): if u is
 * an affine field u(x) = A x + u0 on the triangle, the integrands are
 *   mu0: <u, N>,  mu1: <u, (A e1) x e2 + e1 x (A e2)> = tr(A) <u, N> - <A u, N>,
 *   mu2: <u, A e1 x A e2> = <cof(A)^T u, N>   (e1, e2 orthonormal, N = e1 x e2),
 * so on a mesh inscribed in the sphere of radius r with u = x/r (A = I/r) every
 * triangle has mu1 = (2/r) mu0 and mu2 = mu0/r^2: H = 1/r, K = 1/r^2 exactly, positive
 * for outward normals as in docs/conventions.md; on a cylinder of radius r with u = (x, y, 0)/r,
 * mu1 = mu0/r and mu2 = 0: H = 1/(2r), K = 0 exactly.  With u affine, T = 1/2 N2 (A
 * ubar)^T - mu0 A^T (N2 = (b-a) x (c-a)), so B = A + O(h^2) on the tangent plane.
 * k1, k2 come from H and K (exact in the cases above) rather than from B's
 * eigenvalues (exact only up to O(h^2)).  NaN where mu0 <= 0 (degenerate or folded
 * fan, or normals against the faces) or the vertex has no faces.
 * Lachaud, Romon, Thibert, Coeurjolly, "Interpolated corrected curvature measures for
 * polygonal surfaces", Computer Graphics Forum 39(5) (SGP 2020).                    */
#include "estimator.h"

#include "../harness/tensor2.h"

#include "../harness/fit.h"
#include "../harness/vloop.h"

#include <gsl/gsl_errno.h>
#include <math.h>

/* Per-vertex sums of the measures over the fan. */
typedef struct {
    double mu0, mu1, mu2;
    double T[3][3];
} iccm_sums;

/* Add the measures of the triangle (a, b, c) with normals (ua, ub, uc). */
static void iccm_face(vec3 a, vec3 b, vec3 c, vec3 ua, vec3 ub, vec3 uc, iccm_sums *s)
{
    vec3 e1 = v3_sub(b, a), e2 = v3_sub(c, a);
    vec3 ubar = v3_scale(v3_add(v3_add(ua, ub), uc), 1.0 / 3.0);
    vec3 dub = v3_sub(ub, ua), duc = v3_sub(uc, ua);
    /* Scalar measures mu0, mu1 (with a at the origin), mu2. */
    s->mu0 += 0.5 * v3_dot(ubar, v3_cross(e1, e2));
    vec3 m1 = v3_add(v3_cross(v3_sub(ua, uc), e1), v3_cross(dub, e2));
    s->mu1 += 0.5 * v3_dot(ubar, m1);
    s->mu2 += 0.5 * v3_dot(ua, v3_cross(ub, uc));
    /* Anisotropic measure T = 1/2 [(e1 x ubar) duc^T - (e2 x ubar) dub^T]. */
    vec3 p = v3_cross(e1, ubar), q = v3_cross(e2, ubar);
    double pv[3] = {p.x, p.y, p.z}, qv[3] = {q.x, q.y, q.z};
    double cv[3] = {duc.x, duc.y, duc.z}, bv[3] = {dub.x, dub.y, dub.z};
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++)
            s->T[r][k] += 0.5 * (pv[r] * cv[k] - qv[r] * bv[k]);
}

/* <x, sym(T) y> for the 3 by 3 tensor T. */
static double iccm_form(const double T[3][3], vec3 x, vec3 y)
{
    double xv[3] = {x.x, x.y, x.z}, yv[3] = {y.x, y.y, y.z}, s = 0.0;
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 3; k++)
            s += 0.5 * (T[r][k] + T[k][r]) * xv[r] * yv[k];
    return s;
}

typedef struct {
    const mesh *m;
    const double *n;
    est_out *out;
} iccm_ctx;

/* No scratch: the sums live on the stack. */
static const vloop_type iccm_scratch = {"iccm", NULL, NULL, NULL};

static void iccm_vertex(const void *ctx, void *scratch, size_t i)
{
    const iccm_ctx *c = ctx;
    const mesh *m = c->m;
    const double *n = c->n;
    est_out *out = c->out;
    (void) scratch;
    double H = (double) NAN, K = (double) NAN, k1 = (double) NAN, k2 = (double) NAN;
    vec3 d1 = v3((double) NAN, (double) NAN, (double) NAN);
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, (size_t) i), nfan = mesh_fan_faces(m, (size_t) i);
    vec3 P = v3_load(m->x + 3 * i), uP = v3_load(n + 3 * i);
    /* Sum the measures of the fan's faces (P, Q_j, Q_{j+1}). */
    iccm_sums s = {0};
    int nface = 0;
    for (int j = 0; j < nfan; j++) {
        int qb = r[j], qc = r[(j + 1) % deg];
        iccm_face(P, v3_load(m->x + 3 * qb), v3_load(m->x + 3 * qc), uP,
                  v3_load(n + 3 * qb), v3_load(n + 3 * qc), &s);
        nface++;
    }
    /* mu0 > 0 is inherent: the measures are densities with respect to it. */
    if (nface > 0 && s.mu0 > 0.0) {
        H = s.mu1 / (2.0 * s.mu0);
        K = s.mu2 / s.mu0;
        double disc = H * H - K;
        double root = disc > 0.0 ? sqrt(disc) : 0.0;
        k1 = H + root;
        k2 = H - root;
        /* Shape operator B = -sym(T)/mu0 on the tangent plane of uP. */
        fit_frame fr;
        fit_frame_make(P, v3_unit(uP), &fr);
        double b00 = -iccm_form(s.T, fr.t1, fr.t1) / s.mu0;
        double b01 = -iccm_form(s.T, fr.t1, fr.t2) / s.mu0;
        double b11 = -iccm_form(s.T, fr.t2, fr.t2) / s.mu0;
        /* d1: the eigenvector of the largest eigenvalue (harness/tensor2.h). */
        double ev[2], v[2];
        if (t2_eigen(b00, b01, b11, ev, v) == 0)
            d1 = t2_dir(fr.t1, fr.t2, v);
    }
    out->H[i] = H;
    out->K[i] = K;
    out->k1[i] = k1;
    out->k2[i] = k2;
    v3_store(out->d1 + 3 * i, d1);
}

static int iccm_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    iccm_ctx c = {m, n, out};
    int status;
    VLOOP_RUN(status, m, &c, &iccm_scratch, iccm_vertex);
    return status;
}

const estimator est_iccm = {
    .name = "iccm",
    .kind = EST_TENSOR,
    .compute = iccm_compute,
    .needs_normal = 1,
    .description = "interpolated corrected curvature measures, one-ring (Lachaud et al. 2020)",
};
