/* surface.h: analytic surfaces with exact truth, and their registry.
 *
 * A surface is a parametrisation X(u,v) over a rectangle [u0,u1] x [v0,v1] with a
 * chosen unit normal n: upward (+z) for graphs, outward for closed surfaces, else
 * along X_u x X_v.  Curvatures follow docs/conventions.md: positive where the surface
 * bends away from n (unit sphere, outward n: k1 = k2 = H = 1, K = 1), k1 >= k2,
 * H = (k1 + k2)/2, K = k1 k2, d1 the unit principal direction of k1, d2 = n x d1.
 * At an umbilic d1, d2 are any orthonormal tangent pair.
 * Orientation: n must point along X_u x X_v (choose the parametrisation so), so that
 * grid triangles ordered counter-clockwise in (u,v) are counter-clockwise seen from
 * the normal side.  A surface may be evaluated slightly outside its domain (perturbed
 * boundary samples), so eval must be defined on a neighbourhood of the rectangle.
 *
 * Fixed shape parameters (torus radii, ...) are a small array par[npar] with names
 * and defaults; experiment files may override them (key "params"), and check()
 * rejects values outside the valid range.
 *
 * Registry: one line SURF(name) in surfaces/list.h; surfaces/NAME.c defines
 * const surface surf_NAME.                                                        */
#ifndef SURFACE_H
#define SURFACE_H

#include <stddef.h>

#define SURF_MAXPAR 4

/* surf_point (x, n, H, K, k1, k2, d1, d2) lives in harness/estbase.h, shared with
 * the fitting kernels. */
#include "../harness/estbase.h"

struct mesh_s;

typedef struct surface {
    const char *name;          /* = file stem */
    const char *description;   /* formula and parameters, one line */
    double u0, u1, v0, v1;     /* parameter domain */
    int periodic_u, periodic_v;
    int closed;                /* closed surface (then euler is its Euler characteristic) */
    int euler;
    /* The parametrisation is longitude u in [0, 2 pi) and (parametric) latitude v of
     * a closed genus-0 surface, X regular for |v| < pi/2: X at u = atan2(p_y, p_x),
     * v = asin(p_z) is the surface's point in unit direction p, so samplers that make
     * closed meshes (icosphere) may sample the whole surface though the domain is a
     * band.  0 for every other surface.                                            */
    int spherical;
    int npar;                  /* number of shape parameters, <= SURF_MAXPAR */
    const char *par_names[SURF_MAXPAR];
    double par_default[SURF_MAXPAR];
    /* Validate par (HX_EINVAL with a message naming the parameter and the valid
     * range); NULL when every value is valid.                                   */
    int (*check)(const double *par);
    /* Everything at (u, v). */
    void (*eval)(const double *par, double u, double v, surf_point *p);
    /* Optional: the position alone, bit-identical to eval's x (samplers need only
     * x, and the full truth costs several times more); NULL: eval is used.     */
    void (*position)(const double *par, double u, double v, double x[3]);
    /* Optional: the parameter point of a point x on the surface (for samplings that
     * move points in space and re-project); NULL when not available.            */
    int (*project)(const double *par, const double x[3], double *u, double *v);
} surface;

extern const surface *const surf_registry[];   /* NULL-terminated, order of list.h */
/* The surface called name, or NULL. */
const surface *surf_find(const char *name);
/* The surface called name; else HX_EINVAL with the list of valid names. */
int surf_lookup(const char *name, const surface **out);
/* Fill par with the defaults, then apply "name=value name=value ..." from spec
 * (NULL or "" keeps the defaults), then check.  HX_EINVAL names the bad item.   */
int surf_params(const surface *s, const char *spec, double *par);

#endif
