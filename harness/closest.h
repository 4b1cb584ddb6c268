/* closest.h: closest points of arbitrary points on an analytic surface.
 *
 * For "bin/harness eval --surface NAME": the truth at each vertex's closest point
 * on the analytic surface (the mesh is not moved; the projection distance is
 * reported).  The closest point of x is the parameter point (u, v) minimising
 * f(u, v) = |X(u, v) - x|^2 / 2 over the parameter domain of the surface, periodic
 * directions wrapped into [u0, u1) / [v0, v1), the others clamped to their bounds.
 * For a surface marked spherical (sphere, ellipsoid: a latitude band whose
 * parametrisation covers the whole closed surface for |v| <= pi/2, which the
 * closed samplers mesh) the latitude range is [-pi/2, pi/2], the whole surface,
 * so that the vertices of an icosphere near a pole are not clamped to the band.
 * Method and tolerances: harness/closest.c.                                      */
#ifndef CLOSEST_H
#define CLOSEST_H

#include "../surfaces/surface.h"

#include <stddef.h>

enum { CLOSEST_OK = 0, CLOSEST_CLAMPED = 1, CLOSEST_FAILED = 2 };

/* For each of n points xyz[3i..3i+2]: uv[2i..2i+1] of its closest point on sf
 * (shape parameters par, NULL: the defaults) within the parameter domain
 * (periodic directions wrapped), p[i] the surface's full truth there (as sf->eval
 * gives it), dist[i] the distance |x - X(uv)|.  hint_uv (may be NULL; NaN entries
 * are ignored) is a starting guess per point, used when it starts closer than the
 * global start.  status[i]: CLOSEST_OK (0) converged to a stationary point inside
 * the domain; CLOSEST_CLAMPED (1) on the domain boundary with the distance still
 * decreasing outwards (the closest point clamped); CLOSEST_FAILED (2) failed (a
 * non-finite input point, or no convergence): uv, p and dist are then NaN.
 * p, dist, status may be NULL when not wanted.  HX_OK, or HX_EINVAL (bad par) /
 * HX_ENOMEM after reporting.  Parallel over points (OpenMP), results independent
 * of the thread count; no allocation per point.                                  */
int closest_points(const surface *sf, const double *par, size_t n, const double *xyz,
                   const double *hint_uv, double *uv, surf_point *p, double *dist,
                   unsigned char *status);

/* The counts of each status in status[0 .. n-1] (counts[3]). */
void closest_status_counts(const unsigned char *status, size_t n, size_t counts[3]);

#endif
