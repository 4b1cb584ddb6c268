/* rusinkiewicz.c: curvature tensor from per-face normal variation (Rusinkiewicz).
 *
 * Per face (v0, v1, v2) with supplied vertex normals n0, n1, n2, in the face frame
 * u = (v1 - v0)/|v1 - v0|, nf = unit((v1 - v0) x (v2 - v0)), w = nf x u, the second
 * fundamental form S_f = [[a, b], [b, c]] is the least-squares solution of
 *   S_f (<e,u>, <e,w>)^T = (<dn,u>, <dn,w>)^T   for the three edges
 *   e = v2 - v1, v0 - v2, v1 - v0  with  dn = n2 - n1, n0 - n2, n1 - n0
 * (6 equations, 3 unknowns; least squares by the 3 by 3 normal equations, GSL's QR
 * when they are ill-conditioned).  Sign: the normal changes along
 * dx by dn = S dx with S the shape operator of docs/conventions.md (unit sphere, outward n:
 * dn = dx, so S = I and k1 = k2 = +1; a graph z = A/2 x^2 with upward n has
 * dn_x = -A dx, kappa = -A).  Each vertex then sums the face tensors re-expressed in
 * its own tangent frame (up, vp) of its normal: the face frame is rotated about
 * nf x n onto the vertex's tangent plane (u', w'), and with p = (<up,u'>, <up,w'>),
 * q = (<vp,u'>, <vp,w'>) the face contributes [[p^T S_f p, p^T S_f q], [., q^T S_f q]],
 * weighted by the vertex's mixed Voronoi area in that face (Meyer et al. 2003:
 * Voronoi part for non-obtuse faces, half the area at an obtuse corner, a quarter at
 * the others), normalised by the sum of the weights.  k1 >= k2 are the eigenvalues,
 * d1 the eigenvector of k1 (closed form); H = (k1 + k2)/2, K = k1 k2.
 * Rusinkiewicz, "Estimating curvatures and their derivatives on triangle meshes",
 * 3DPVT 2004 (per-face least squares on the normal differences along the edges,
 * rotation of the face frame onto the vertex frame, Voronoi-area weighting;
 * section numbers not checked).
 * Degenerate faces (zero area) get weight 0 and are skipped; a vertex without a
 * face of positive weight (isolated, non-manifold) gets NaN.  Boundary vertices use
 * the faces they have.
 * Cost: nothing is allocated but the mesh's ring faces (mesh_need_ring_faces, 4
 * bytes per ring slot, the face of each fan slot; the per-face array of the first
 * version cost a page fault per 4 KB; the mesh's shared corner-area cache, 24 bytes
 * per face, is not used either, since the corner areas cost little beside the face's solve and the
 * cache made rusinkiewicz the largest study at 1e7 vertices); each face tensor is computed at its corners as they are visited,
 * with a small per-thread cache (the vertex loop's scratch, harness/vloop.h) that saves the recomputation for the
 * neighbour visited next (a third of the faces on grids; a hit gives the same bits),
 * so the results do not depend on the thread count.                              */
#include "estimator.h"

#include "../harness/lsq.h"
#include "../harness/tensor2.h"
#include "../harness/vloop.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <math.h>

/* The face tensor of one face. */
typedef struct {
    double a, b, c;     /* S_f = [[a, b], [b, c]] in the face frame (u, w) */
    vec3 u, w, nf;      /* face frame, nf = u x w */
    double wt[3];       /* mixed Voronoi areas of the corners */
    long face;          /* the face (for the cache of rusinkiewicz_compute), or -1 */
} rz_face_t;

/* QR least squares of the 6 by 3 per-face system (the fallback of rz_face). */
static int rz_face_qr(const double eu[3], const double ew[3], const double yu[3], const double yw[3],
                      double x[3])
{
    double A[18], y[6], tau[3], res[6];
    for (int c = 0; c < 3; c++) {
        double *r0 = A + 6 * c, *r1 = r0 + 3;
        r0[0] = eu[c]; r0[1] = ew[c]; r0[2] = 0.0;
        r1[0] = 0.0; r1[1] = eu[c]; r1[2] = ew[c];
        y[2 * c] = yu[c];
        y[2 * c + 1] = yw[c];
    }
    gsl_matrix_view Am = gsl_matrix_view_array(A, 6, 3);
    gsl_vector_view yv = gsl_vector_view_array(y, 6), tv = gsl_vector_view_array(tau, 3);
    gsl_vector_view xv = gsl_vector_view_array(x, 3), rv = gsl_vector_view_array(res, 6);
    if (gsl_linalg_QR_decomp(&Am.matrix, &tv.vector) != 0 ||
        gsl_linalg_QR_lssolve(&Am.matrix, &tv.vector, &yv.vector, &xv.vector, &rv.vector) != 0)
        return -1;
    return 0;
}

/* Face t = (p0, p1, p2): the corners' mixed Voronoi areas (mesh_corner_areas,
 * harness/mesh.h, the function that fills the mesh's shared cache: Meyer et al. 2003, Fig. 4, the
 * Voronoi part for non-obtuse faces, half the area at an obtuse corner, a quarter
 * at the others; 0 for a degenerate face), the face frame
 * u = unit(p1 - p0), nf = unit((p1 - p0) x (p2 - p0)), w = nf x u, and the
 * least-squares S_f of the 6 by 3 system
 *   S_f (<e,u>, <e,w>)^T = (<dn,u>, <dn,w>)^T  for the edges e opposite each corner,
 * through its normal equations: rows (eu, ew, 0) and (0, eu, ew) give the tridiagonal
 *   G = [[A, B, 0], [B, A + C, B], [0, B, C]],  A = sum eu^2, B = sum eu ew, C = sum ew^2,
 * solved by its adjugate (one division) after lsq_chol's conditioning bound
 * (harness/lsq.h) in closed form; when that fails (a sliver face) GSL's Householder
 * QR solves the 6 by 3 system, as the method always did.  NaN tensor for non-finite normals or a QR failure.        */
static void rz_face(const mesh *m, const double *n, size_t t, rz_face_t *F)
{
    const int *ft = m->f + 3 * t;
    vec3 p0 = v3_load(m->x + 3 * ft[0]), p1 = v3_load(m->x + 3 * ft[1]), p2 = v3_load(m->x + 3 * ft[2]);
    /* Edges E_k from corner k to corner k + 1. */
    vec3 E0 = v3_sub(p1, p0), E1 = v3_sub(p2, p1), E2 = v3_sub(p0, p2);
    vec3 cr = v3_cross(E0, v3_sub(p2, p0));
    double twice = v3_norm(cr);
    double *wt = F->wt;
    F->face = (long) t;
    /* The corners' mixed areas (0 0 0 for a zero-area face). */
    mesh_corner_areas(m, t, wt);
    if (!(wt[0] + wt[1] + wt[2] > 0.0))
        return; /* zero area: the face carries no weight (inherent, not a tolerance) */
    double itw = 1.0 / twice;
    /* Face frame (u, w, nf). */
    vec3 u = v3_scale(E0, 1.0 / sqrt(v3_norm2(E0))), nf = v3_scale(cr, itw), w = v3_cross(nf, u);
    F->u = u;
    F->w = w;
    F->nf = nf;
    F->a = F->b = F->c = (double) NAN;
    /* Edges opposite each corner and the normal differences along them. */
    vec3 n0 = v3_load(n + 3 * ft[0]), n1 = v3_load(n + 3 * ft[1]), n2 = v3_load(n + 3 * ft[2]);
    vec3 D0 = v3_sub(n2, n1), D1 = v3_sub(n0, n2), D2 = v3_sub(n1, n0);
    double eu[3] = {v3_dot(E1, u), v3_dot(E2, u), v3_dot(E0, u)};
    double ew[3] = {v3_dot(E1, w), v3_dot(E2, w), v3_dot(E0, w)};
    double yu[3] = {v3_dot(D0, u), v3_dot(D1, u), v3_dot(D2, u)};
    double yw[3] = {v3_dot(D0, w), v3_dot(D1, w), v3_dot(D2, w)};
    if (!(isfinite(yu[0]) && isfinite(yu[1]) && isfinite(yu[2]) && isfinite(yw[0]) && isfinite(yw[1]) &&
          isfinite(yw[2])))
        return;
    /* Normal equations: the tridiagonal G and r = A^T y. */
    double A = eu[0] * eu[0] + eu[1] * eu[1] + eu[2] * eu[2];
    double B = eu[0] * ew[0] + eu[1] * ew[1] + eu[2] * ew[2];
    double C = ew[0] * ew[0] + ew[1] * ew[1] + ew[2] * ew[2];
    double r0 = eu[0] * yu[0] + eu[1] * yu[1] + eu[2] * yu[2];
    double r1 = (ew[0] * yu[0] + ew[1] * yu[1] + ew[2] * yu[2]) + (eu[0] * yw[0] + eu[1] * yw[1] + eu[2] * yw[2]);
    double r2 = ew[0] * yw[0] + ew[1] * yw[1] + ew[2] * yw[2];
    double x[3];
    /* Conditioning (lsq_chol's bound, harness/lsq.h): with G_s the unit-diagonal
     * scaling of G, trace(G_s^-1) = sum_k G_kk (G^-1)_kk = (3 A C - B^2) / (A C - B^2)
     * for this G, and cond <= sqrt(3 trace(G_s^-1)) must not exceed LSQ_COND_MAX.   */
    double ac = A * C, bb = B * B, q = ac - bb;
    if (A > 0.0 && C > 0.0 && q > 0.0 && 3.0 * (3.0 * ac - bb) <= LSQ_COND_MAX * LSQ_COND_MAX * q &&
        isfinite(ac + r0 + r1 + r2)) {
        /* x = adj(G) r / det(G), det(G) = (A + C)(A C - B^2): one division (the
         * bound above keeps this within ~cond eps of a backward stable solve).     */
        double G11 = A + C, id = 1.0 / (G11 * q);
        x[0] = ((G11 * C - bb) * r0 - B * C * r1 + bb * r2) * id;
        x[1] = (-B * C * r0 + ac * r1 - A * B * r2) * id;
        x[2] = (bb * r0 - A * B * r1 + (A * G11 - bb) * r2) * id;
    } else if (rz_face_qr(eu, ew, yu, yw, x) != 0) {
        return;
    }
    F->a = x[0];
    F->b = x[1];
    F->c = x[2];
}

/* Faces kept by a thread for the next vertices (direct-mapped by face index, on the
 * stack: each face is needed at its three corners, and two of them are usually
 * visited one after the other); a hit gives the same bits as recomputing.        */
#define RZ_CACHE 64

typedef struct {
    const mesh *m;
    const double *n;
    const int *ring_face;           /* mesh_need_ring_faces */
    est_out *out;
} rz_ctx;

/* Per-thread scratch: the face cache, every slot empty. */
static size_t rz_size(const void *ctx)
{
    (void) ctx;
    return RZ_CACHE * sizeof(rz_face_t);
}

static int rz_init(const void *ctx, void *s)
{
    (void) ctx;
    rz_face_t *cache = s;
    for (int k = 0; k < RZ_CACHE; k++)
        cache[k].face = -1;
    return 0;
}

static const vloop_type rz_scratch = {"rusinkiewicz face cache", rz_size, rz_init, NULL};

/* Per vertex, the weighted sum of the tensors of its faces in its own frame.  No
 * per-face array: a face costs less to redo than its record costs to store. */
static void rz_vertex(const void *ctx, void *scratch, size_t i)
{
    const rz_ctx *cx = ctx;
    const mesh *m = cx->m;
    const double *n = cx->n;
    est_out *out = cx->out;
    rz_face_t *cache = scratch;
    int deg = mesh_ring_len(m, i);
    if (deg == 0 || !cache) {
        t2_nan(out, i);
        return;
    }
    vec3 nv = v3_load(n + 3 * i), up, vp;
    t2_frame(nv, &up, &vp);
    const int *rf = cx->ring_face + m->ring_off[i];
    double s00 = 0.0, s01 = 0.0, s11 = 0.0, wsum = 0.0;
    for (int j = 0; j < deg; j++) {
        if (rf[j] < 0)
            continue; /* past the last face of an open fan */
        const int *ft = m->f + 3 * rf[j];
        int c = ft[0] == (int) i ? 0 : ft[1] == (int) i ? 1 : 2;
        rz_face_t *F = cache + (rf[j] & (RZ_CACHE - 1));
        if (F->face != rf[j])
            rz_face(m, n, (size_t) rf[j], F);
        double wt = F->wt[c];
        if (!(wt > 0.0))
            continue; /* degenerate face: no weight */
        /* Rotate the face frame onto the vertex's tangent plane: the rotation
         * about nf x nv taking nf to nv maps x (orthogonal to nf) to
         *   x' = x - (<x, nv> / (1 + <nf, nv>)) (nf + nv)
         * (Rodrigues' formula c x + k x x + (<k,x> / (1 + c)) k, k = nf x nv,
         * c = <nf, nv>, rewritten), and only the projections of u' and w' on
         * the vertex frame are needed:  S_v = [p q]^T S_f [p q].             */
        vec3 u = F->u, w = F->w, sn = v3_add(F->nf, nv);
        double ic = 1.0 / (1.0 + v3_dot(F->nf, nv));
        double un = v3_dot(u, nv) * ic, wn = v3_dot(w, nv) * ic;
        double ups = v3_dot(up, sn), vps = v3_dot(vp, sn);
        double p0 = v3_dot(up, u) - un * ups, p1 = v3_dot(up, w) - wn * ups;
        double q0 = v3_dot(vp, u) - un * vps, q1 = v3_dot(vp, w) - wn * vps;
        double a = F->a, b = F->b, cc = F->c;
        s00 += wt * (a * p0 * p0 + 2.0 * b * p0 * p1 + cc * p1 * p1);
        s01 += wt * (a * p0 * q0 + b * (p0 * q1 + p1 * q0) + cc * p1 * q1);
        s11 += wt * (a * q0 * q0 + 2.0 * b * q0 * q1 + cc * q1 * q1);
        wsum += wt;
    }
    /* Principal curvatures and direction of the averaged tensor (closed form,
     * harness/tensor2.h).                                                  */
    double l[2], v[2];
    if (!(wsum > 0.0) || t2_eigen(s00 / wsum, s01 / wsum, s11 / wsum, l, v) != 0) {
        t2_nan(out, i);
        return;
    }
    t2_store(out, i, l[0], l[1], t2_dir(up, vp, v));
}

static int rusinkiewicz_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    const int *rf = mesh_need_ring_faces(m);
    if (!rf)
        return HX_ENOMEM;
    rz_ctx c = {m, n, rf, out};
    int status;
    VLOOP_RUN(status, m, &c, &rz_scratch, rz_vertex);
    return status;
}

const estimator est_rusinkiewicz = {
    .name = "rusinkiewicz",
    .kind = EST_TENSOR,
    .compute = rusinkiewicz_compute,
    .needs_normal = 1,
    .description = "per-face normal-variation tensor, Voronoi-area averaged (Rusinkiewicz 2004)",
};
