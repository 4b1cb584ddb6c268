/* shape.h: curvature truth from the first and second fundamental forms.
 *
 * Given the partial derivatives of a parametrisation X(u,v) at one point and the
 * chosen unit normal n, fills the curvature part of a surf_point (x and n are set
 * by the caller) in the sign convention of docs/conventions.md:
 *   E = <Xu,Xu>, F = <Xu,Xv>, G = <Xv,Xv>,
 *   L = -<Xuu,n>, M = -<Xuv,n>, N = -<Xvv,n>   (positive = bends away from n)
 *   H = (E N - 2 F M + G L) / (2 (E G - F^2)),  K = (L N - M^2) / (E G - F^2),
 * computed stably as the eigen-decomposition of the shape operator written in the
 * orthonormal frame e1 = Xu/|Xu|, e2 = n x e1 (a symmetric 2x2 [[s11, s12], [s12, s22]]):
 *   k1,2 = (s11 + s22)/2 +- sqrt(((s11 - s22)/2)^2 + s12^2),
 *   d1 = cos t e1 + sin t e2 with t = atan2(s12, (s11 - s22)/2) / 2,  d2 = n x d1.
 * At an exact umbilic d1 = e1.  n must be the unit normal along Xu x Xv.           */
#ifndef SHAPE_H
#define SHAPE_H

#include "estbase.h"

void shape_from_derivs(const double xu[3], const double xv[3], const double xuu[3],
                       const double xuv[3], const double xvv[3], surf_point *p);
/* The part of shape_from_derivs before the principal direction: fills p->H, K, k1, k2
 * and gives the shape operator s = (s11, s12, s22) in the frame e1, e2 above, for
 * callers that take the direction another way (the fits: a closed-form eigenvector). */
void shape_operator(const double xu[3], const double xv[3], const double xuu[3], const double xuv[3],
                    const double xvv[3], surf_point *p, double s[3], double e1[3], double e2[3]);

/* For a graph z = f(x,y) with upward normal: fills all of p from f and its
 * derivatives at (x, y).                                                       */
void shape_graph(double x, double y, double f, double fx, double fy, double fxx,
                 double fxy, double fyy, surf_point *p);

#endif
