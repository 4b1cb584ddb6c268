/* test_util.h: meshes and helpers for tests (compiled into bin/test only).
 *
 * tu_fan: a one-ring with centre vertex 0 at the origin, exact normal n = +z, and
 * neighbours Q_j (j = 1..deg) in tangent directions t_j = (cos phi_j, sin phi_j, 0)
 * at horizontal distance s_j (s = NULL: all 1e-2), lifted along -n so that the chord
 * normal curvature -2 <a_j, n> / |a_j|^2 equals kappa[j] EXACTLY.  Faces
 * (0, Q_j, Q_{j+1}) counter-clockwise seen from +z (phi increasing), closed fan, so
 * vertex 0 is interior; the Q_j are boundary vertices.  The projections of the a_j
 * onto the tangent plane make the angles beta_j = phi_{j+1} - phi_j exactly.
 * tu_euler_kappa: kappa(phi) = k1 cos^2(phi - theta0) + k2 sin^2(phi - theta0).
 * tu_normals: nv by 3 array of +z normals (caller frees).
 * tu_sphere: an icosahedron subdivided `level` times, projected onto the sphere of
 * radius r centred at the origin, faces outward (closed, genus 0); uv = NULL.
 * tu_rigid: apply x -> s R x + t in place (R from Euler angles a, b, c).
 * tu_run: run the registered estimator `name` (a normal, mean or Gauss kind) on m
 * at its defaults, normals given to it when it takes one; returns its one output
 * array (nv, or nv by 3 for a normal; caller frees), prefilled with `fill` so that a
 * test can see unwritten slots, or NULL (a test failure) if the name is unknown.
 * tu_put_file: write n bytes to path (a test failure if it cannot).
 * tu_same_bits: a and b are the same double bit for bit, or both NaN (any payload). */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H

#include "mesh.h"

mesh *tu_fan(int deg, const double *phi, const double *kappa, const double *s);
double tu_euler_kappa(double k1, double k2, double theta0, double phi);
double *tu_normals(const mesh *m);
mesh *tu_sphere(int level, double r);
void tu_rigid(mesh *m, double s, double a, double b, double c, const double t[3]);
double *tu_run(const char *name, const mesh *m, const double *normals, double fill);
void tu_put_file(const char *path, const void *data, size_t n);
int tu_same_bits(double a, double b);

#endif
