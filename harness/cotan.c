/* cotan.c: cotangent weights, Voronoi and mixed areas at one vertex.
 * Meyer, Desbrun, Schroeder, Barr, "Discrete differential-geometry operators for
 * triangulated 2-manifolds", VisMath 2002 / 2003, eqs. (7)-(8) and Fig. 4.
 * Langer, Belyaev, Seidel, Sec. 2.2 (Voronoi area A = (1/8) sum w_j a_j^2).
 *
 * One walk around the fan computes everything: each face's cross product gives the
 * area normal, twice the area (one square root) and, with the edge dot products, the
 * two cotangents and the mixed-area case; the sum of the angles at P (for the angle
 * defect) comes from the same numbers without a per-face atan2 (see cotan_fan).  */
#include "cotan.h"

#include "hx.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__GNUC__)
#define COTAN_INLINE static inline __attribute__((always_inline))
#else
#define COTAN_INLINE static inline
#endif

/* The fan sums of vertex i (cotan.h), and when angles != NULL the sum of the angles
 * alpha_j = angle(a_j, a_{j+1}) at P.  Angles: face j contributes the complex number
 * <a_j, a_{j+1}> + i |a_j x a_{j+1}| = |a_j| |a_{j+1}| e^{i alpha_j} (alpha_j in
 * [0, pi]); their running product z has the argument sum_j alpha_j modulo 2 pi, and
 * every step turns it counter-clockwise by at most pi, so each passage of z from the
 * closed upper half plane to the open lower one is one more turn past pi (w counts
 * them).  sum_j alpha_j = atan2(Im z, Re z) + 2 pi w, one atan2 per vertex instead
 * of one per face; z is rescaled by exact powers of two when its size leaves
 * [2^-300, 2^300], so no factor can underflow it to zero.  Agrees with the sum of
 * atan2(|a x b|, <a, b>) to a few ulps of 2 pi (estimators/test_lsq.c).           */
/* k ? a : b bit for bit, without a branch (which obtuse case a face falls in
 * follows no pattern on a perturbed mesh: as branches, the mixed-area rule cost
 * about 40 ns per vertex in mispredictions).                                     */
COTAN_INLINE double cotan_sel(int k, double a, double b)
{
    uint64_t ua, ub, mk = (uint64_t) 0 - (uint64_t) (k != 0);
    memcpy(&ua, &a, sizeof ua);
    memcpy(&ub, &b, sizeof ub);
    ua = (ua & mk) | (ub & ~mk);
    memcpy(&a, &ua, sizeof a);
    return a;
}

/* mixed: form A_mixed (0: leave it 0, for the Voronoi loops, which do not read it;
 * COTAN_NO_AREA: form neither area, leave both 0, for cotan_vertex_normal).       */
enum { COTAN_NO_AREA = -1 };
COTAN_INLINE int cotan_fan(const mesh *m, size_t i, cotan_sums *out, double *angles, const int mixed)
{
    if (m->vflag[i] != 0)
        return -1;
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i);
    vec3 P = v3_load(m->x + 3 * i);
    vec3 S = v3(0, 0, 0), N = v3(0, 0, 0);
    double Av = 0.0, Am = 0.0, L2 = 0.0, zr = 1.0, zi = 0.0;
    int turns = 0;
    vec3 a0 = v3_sub(v3_load(m->x + 3 * r[0]), P), a = a0;
    double a2 = v3_norm2(a);
    for (int j = 0; j < deg; j++) {
        /* Face (P, Q_j, Q_{j+1}) with edges a = Q_j - P, b = Q_{j+1} - P. */
        vec3 b = j + 1 < deg ? v3_sub(v3_load(m->x + 3 * r[j + 1]), P) : a0;
        double b2 = v3_norm2(b);
        vec3 c = v3_sub(b, a);              /* Q_j -> Q_{j+1} */
        vec3 cr = v3_cross(a, b);
        double twice_area = v3_norm(cr);
        if (!(twice_area > 0.0))
            return -1;                      /* degenerate face: cot undefined */
        /* cot of the angle at Q_j (between -a and c), opposite edge b, and at Q_{j+1}
         * (between -b and -c), opposite edge a.                                    */
        double itw = 1.0 / twice_area;
        double cot_qj = -v3_dot(a, c) * itw;
        double cot_qj1 = v3_dot(b, c) * itw;
        S = v3_add(S, v3_add(v3_scale(a, cot_qj1), v3_scale(b, cot_qj)));
        N = v3_add(N, cr);
        L2 += a2;
        double vor = 0.125 * (cot_qj1 * a2 + cot_qj * b2);
        if (mixed != COTAN_NO_AREA)
            Av += vor;
        /* Mixed area: obtuse at P when <a,b> < 0, at Q_j or Q_{j+1} when its cot < 0. */
        double ab = v3_dot(a, b);
        if (mixed == 1) /* the three candidates selected without a branch: the same value */
            Am += cotan_sel(ab < 0.0, 0.25 * twice_area,
                            cotan_sel((cot_qj < 0.0) | (cot_qj1 < 0.0), 0.125 * twice_area, vor));
        if (angles) {
            /* z *= <a, b> + i |a x b|; a passage into the lower half plane is a turn. */
            double nr = zr * ab - zi * twice_area, ni = zr * twice_area + zi * ab;
            turns += zi >= 0.0 && ni < 0.0;
            zr = nr;
            zi = ni;
            double size = fabs(zr) + fabs(zi);
            if (!(size >= 0x1p-300 && size <= 0x1p300) && size > 0.0 && size < HUGE_VAL) {
                int ex;
                frexp(size, &ex);
                zr = ldexp(zr, -ex);
                zi = ldexp(zi, -ex);
            }
        }
        a = b;
        a2 = b2;
    }
    out->S = S;
    out->N = N;
    out->A_voronoi = Av;
    out->A_mixed = Am;
    out->L2 = L2;
    if (angles)
        *angles = atan2(zi == 0.0 ? 0.0 : zi, zr) + 2.0 * HX_PI * turns;
    return 0;
}

int cotan_vertex(const mesh *m, size_t i, cotan_sums *out)
{
    return cotan_fan(m, i, out, NULL, 1);
}

int cotan_vertex_normal(const mesh *m, size_t i, cotan_sums *out)
{
    return cotan_fan(m, i, out, NULL, COTAN_NO_AREA);
}

int cotan_vertex_angles(const mesh *m, size_t i, cotan_sums *out, double *angles)
{
    return cotan_fan(m, i, out, angles, 1);
}

/* The area a vertex loop divides by: the walk's Voronoi or mixed area (the mixed
 * one is the Fig. 4 rule of mesh_need_mixed_area, summed over the same faces in
 * the same ring order, with the cross products taken at P: the two agree to
 * round-off, and the walk's costs nothing more).                               */
COTAN_INLINE double cotan_area(const cotan_sums *c, const int mixed)
{
    return mixed ? c->A_mixed : c->A_voronoi;
}

/* One vertex of each loop, mixed a constant at every call (0 or 1), so that the
 * Voronoi loops do not form the mixed area at all.                              */
COTAN_INLINE void cotan_mean_vertex(const mesh *m, est_out *out, size_t i, const int mixed)
{
    cotan_sums c;
    if (cotan_fan(m, i, &c, NULL, mixed) != 0 || !(cotan_area(&c, mixed) > 0.0)) {
        out->H[i] = (double) NAN;
        return;
    }
    double norm = v3_norm(c.S) / (4.0 * cotan_area(&c, mixed));
    /* S points against the normal where the surface bends away from it. */
    out->H[i] = v3_dot(c.S, c.N) <= 0.0 ? norm : -norm;
}

COTAN_INLINE void cotan_defect_vertex(const mesh *m, est_out *out, size_t i, const int mixed)
{
    cotan_sums c;
    double sum;
    if (cotan_fan(m, i, &c, &sum, mixed) != 0 || !(cotan_area(&c, mixed) > 0.0)) {
        out->K[i] = (double) NAN;
        return;
    }
    /* Defect per unit area. */
    out->K[i] = (2.0 * HX_PI - sum) / cotan_area(&c, mixed);
}

int cotan_mean_compute(const mesh *m, est_out *out, int area)
{
    if (area == COTAN_MIXED) {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < (long) m->nv; i++)
            cotan_mean_vertex(m, out, (size_t) i, 1);
    } else {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < (long) m->nv; i++)
            cotan_mean_vertex(m, out, (size_t) i, 0);
    }
    return HX_OK;
}

int cotan_defect_compute(const mesh *m, est_out *out, int area)
{
    if (area == COTAN_MIXED) {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < (long) m->nv; i++)
            cotan_defect_vertex(m, out, (size_t) i, 1);
    } else {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < (long) m->nv; i++)
            cotan_defect_vertex(m, out, (size_t) i, 0);
    }
    return HX_OK;
}
