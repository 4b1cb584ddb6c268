/* quality.c: triangle angles and valences of a mesh (mesh_quality in mesh.h). */
#include "mesh.h"
#include "vec3.h"

#include <math.h>

/* The angle at a between edges to b and c, in degrees (atan2 of |x| and <,>: exact
 * near 0 and 180 degrees, where acos loses digits).                             */
double mesh_corner_deg(const double *a, const double *b, const double *c)
{
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double s = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    double d = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    return atan2(s, d) * (180.0 / 3.14159265358979323846);
}

void mesh_quality(const mesh *m, mesh_qual *q)
{
    double lo = 180.0, hi = 0.0;
#pragma omp parallel for reduction(min : lo) reduction(max : hi) schedule(static)
    for (long f = 0; f < (long) m->nf; f++) {
        const int *t = m->f + 3 * f;
        const double *a = m->x + 3 * t[0], *b = m->x + 3 * t[1], *c = m->x + 3 * t[2];
        double g[3] = {mesh_corner_deg(a, b, c), mesh_corner_deg(b, c, a), mesh_corner_deg(c, a, b)};
        for (int k = 0; k < 3; k++) {
            lo = fmin(lo, g[k]);
            hi = fmax(hi, g[k]);
        }
    }
    int vmin = 0, vmax = 0, any = 0;
    for (size_t i = 0; i < m->nv; i++) {
        if (m->vflag[i] != 0)
            continue;
        int n = mesh_ring_len(m, i);
        if (!any || n < vmin)
            vmin = n;
        if (!any || n > vmax)
            vmax = n;
        any = 1;
    }
    q->min_angle = m->nf ? lo : (double) NAN;
    q->max_angle = m->nf ? hi : (double) NAN;
    q->valence_min = vmin;
    q->valence_max = vmax;
}
