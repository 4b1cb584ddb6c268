/* tensor2.h: 2 by 2 curvature tensors in a tangent frame (shared kernel of the tensor
 * estimators taubin, taubin_quad(_beta) via tquad.c, gi_cubic, rusinkiewicz,
 * stable_tensor, euler_fit, and of the frames in fit.c and stablew.c).  Header only:
 * every function is static inline, as each runs once per vertex (the estimators'
 * former private copies were inlined too, so the cost per vertex stays the same).
 *
 * t2_frame(n, e1, e2): the tangent frame of the unit normal n: e1 = unit projection
 * onto the tangent plane of the coordinate axis least aligned with n (the first of x,
 * y, z on ties; never parallel to n), e2 = n x e1, so (e1, e2, n) is right-handed.
 * Depends on n alone, so every estimator that calls it with the same n gets the same
 * frame.  A NaN n gives a NaN frame.
 *
 * t2_eigen(a, b, c, l, v): eigen-decomposition of the symmetric [[a, b], [b, c]] in
 * closed form: l[0] >= l[1] the eigenvalues (a + c)/2 +- sqrt(((a - c)/2)^2 + b^2),
 * (v[0], v[1]) the unit eigenvector of l[0], from (half + root, b) when half =
 * (a - c)/2 >= 0, else (b, root - half) (no cancellation in either), normalised;
 * v = (1, 0) when l[0] = l[1] (a multiple of the identity, the zero matrix too).
 * Entries far from 1 (below 2^-500 or above 2^500, where the squares would underflow
 * or overflow) are first scaled exactly by a power of two.  Backward stable like
 * GSL's gsl_eigen_symmv, which it replaced (eigenvalues within 8 eps max|entry| of
 * GSL's, eigenvectors parallel to 1e-9; estimators/test_lsq.c), about 10 times
 * faster and without a workspace; the eigenvector's sign may differ from GSL's
 * (directions are compared modulo pi).  Returns 0, or -1 for non-finite input
 * (l, v then unset).
 *
 * t2_dir(e1, e2, v) = unit(v[0] e1 + v[1] e2): a frame vector back in world
 * coordinates (d1 from the eigenvector of t2_eigen).
 *
 * t2_sum(deg, t, w, s, k, h, e1, e2, M): the tangent tensor
 *   M = sum_j (w_j / s) (k_j - h) t_j t_j^T
 * of the world vectors t_j (t[3j..3j+2]) in the frame (e1, e2), M = [[M[0], M[1]],
 * [M[1], M[2]]], accumulated in the order j = 0..deg-1.  Dividing by s = 1 and
 * subtracting h = 0 are exact, so either form gives a caller's plain product bit
 * for bit.
 *
 * t2_taubin(out, i, M, e1, e2): the principal curvatures of a Taubin tensor
 * M = (1/2pi) Int kappa t t^T dphi, whose eigenvalues are m1 = (3 k1 + k2)/8 and
 * m2 = (k1 + 3 k2)/8: k1 = 3 m1 - m2, k2 = 3 m2 - m1, d1 = t2_dir of the eigenvector
 * of m1, all stored by t2_store; NaN (t2_nan) where t2_eigen fails.  Taubin,
 * "Estimating the tensor of curvature of a surface from a polyhedral approximation",
 * ICCV 1995.
 *
 * t2_store(out, i, k1, k2, d1) writes, into the fields of out that are not NULL,
 *   k1, k2, H = (k1 + k2) / 2, K = k1 k2, d1 (k1 >= k2 is the caller's duty);
 * t2_nan(out, i) writes NaN into all of them (a failed vertex).  Nothing allocates;
 * all are thread-safe.                                          */
#ifndef TENSOR2_H
#define TENSOR2_H

#include "estbase.h"
#include "vec3.h"

#include <math.h>
#include <stddef.h>

static inline void t2_frame(vec3 n, vec3 *e1, vec3 *e2)
{
    /* Helper axis: the coordinate axis least aligned with n (first on ties). */
    double ax = fabs(n.x), ay = fabs(n.y), az = fabs(n.z);
    vec3 axis = ax <= ay && ax <= az ? v3(1, 0, 0) : ay <= az ? v3(0, 1, 0) : v3(0, 0, 1);
    *e1 = v3_unit(v3_reject(axis, n));
    *e2 = v3_cross(n, *e1);
}

static inline vec3 t2_dir(vec3 e1, vec3 e2, const double v[2])
{
    return v3_unit(v3_add(v3_scale(e1, v[0]), v3_scale(e2, v[1])));
}

static inline void t2_sum(int deg, const double *t, const double *w, double s, const double *k,
                          double h, vec3 e1, vec3 e2, double M[3])
{
    double m00 = 0.0, m01 = 0.0, m11 = 0.0;
    for (int j = 0; j < deg; j++) {
        vec3 tj = v3_load(t + 3 * j);
        double x = v3_dot(tj, e1), y = v3_dot(tj, e2), c = w[j] / s * (k[j] - h);
        m00 += c * x * x;
        m01 += c * x * y;
        m11 += c * y * y;
    }
    M[0] = m00;
    M[1] = m01;
    M[2] = m11;
}

static inline void t2_store(est_out *out, size_t i, double k1, double k2, vec3 d1)
{
    if (out->H)
        out->H[i] = 0.5 * (k1 + k2);
    if (out->K)
        out->K[i] = k1 * k2;
    if (out->k1)
        out->k1[i] = k1;
    if (out->k2)
        out->k2[i] = k2;
    if (out->d1)
        v3_store(out->d1 + 3 * i, d1);
}

static inline void t2_nan(est_out *out, size_t i)
{
    double nan = (double) NAN;
    t2_store(out, i, nan, nan, v3(nan, nan, nan));
}

static inline int t2_eigen(double a, double b, double c, double l[2], double v[2])
{
    if (!(a - a == 0.0 && b - b == 0.0 && c - c == 0.0))
        return -1; /* NaN or infinite input */
    double fa = fabs(a), fb = fabs(b), fc = fabs(c);
    double big = fa > fb ? fa : fb;
    big = big > fc ? big : fc;
    if (big == 0.0) {
        l[0] = l[1] = 0.0;
        v[0] = 1.0;
        v[1] = 0.0;
        return 0;
    }
    /* Far from 1 (subnormal or huge entries, where the squares below would underflow
     * or overflow), scale exactly by a power of two first.                          */
    int ex = 0;
    if (big < 0x1p-500 || big > 0x1p500) {
        frexp(big, &ex);
        a = ldexp(a, -ex);
        b = ldexp(b, -ex);
        c = ldexp(c, -ex);
    }
    double mean = 0.5 * (a + c), half = 0.5 * (a - c);
    double root = sqrt(half * half + b * b);
    l[0] = mean + root;
    l[1] = mean - root;
    if (ex != 0) {
        l[0] = ldexp(l[0], ex);
        l[1] = ldexp(l[1], ex);
    }
    if (!(root > 0.0)) {
        v[0] = 1.0; /* a multiple of the identity: any direction */
        v[1] = 0.0;
        return 0;
    }
    /* Eigenvector of l[0], from the better-conditioned of the two rows. */
    double vx, vy;
    if (half >= 0.0) {
        vx = half + root;
        vy = b;
    } else {
        vx = b;
        vy = root - half;
    }
    double il = 1.0 / sqrt(vx * vx + vy * vy);
    v[0] = vx * il;
    v[1] = vy * il;
    return 0;
}

static inline void t2_taubin(est_out *out, size_t i, const double M[3], vec3 e1, vec3 e2)
{
    /* Eigenvalues m1 >= m2 of M -> principal curvatures (Taubin 1995). */
    double l[2], v[2];
    if (t2_eigen(M[0], M[1], M[2], l, v) != 0) {
        t2_nan(out, i);
        return;
    }
    t2_store(out, i, 3.0 * l[0] - l[1], 3.0 * l[1] - l[0], t2_dir(e1, e2, v));
}

#endif
