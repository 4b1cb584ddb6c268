/* estbase.h: the two value types the numerical kernels share with the plugin
 * tables, so that the kernels (fan, cotan, fit, stablew, tquad, tensor2, shape)
 * include this small header instead of estimators/estimator.h or
 * surfaces/surface.h (no include back-edge from harness/ into the plugins).
 *
 * est_out: an estimator's per-vertex outputs, one slot per vertex, the fields of
 * its kind allocated by the runner and the others NULL (estimators/estimator.h
 * says which kind yields which):
 *   n   nv by 3  unit normals          H, K     mean and Gaussian curvature
 *   k1, k2       principal curvatures (k1 >= k2, signed)
 *   d1  nv by 3  unit principal direction of k1.
 * surf_point: the exact (surfaces/) or fitted (harness/fit.c, shape.c) differential
 * geometry at one point: position x, unit normal n, H, K, k1 >= k2, unit principal
 * directions d1 (of k1) and d2 = n x d1, signed as in docs/conventions.md.       */
#ifndef ESTBASE_H
#define ESTBASE_H

typedef struct {
    double *n;
    double *H;
    double *K;
    double *k1, *k2;
    double *d1;
} est_out;

typedef struct {
    double x[3], n[3];
    double H, K, k1, k2;
    double d1[3], d2[3];
} surf_point;

#endif
