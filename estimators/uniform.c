/* uniform.c: mean curvature as the plain average of the edge normal curvatures.
 * THE TEMPLATE: copy this file to start a new estimator (README, "Add an estimator").
 *
 *   H = (1/m) sum_{j=0}^{m-1} k_j,   k_j = -2 <a_j, n> / |a_j|^2,   a_j = Q_j - P,
 * over the m neighbours Q_j of an interior vertex P, with n the unit normal at P
 * supplied by the study (exact, or from a normal estimator: "uniform@normal_max").
 * k_j is the curvature of the circle through P and Q_j tangent to the plane of n
 * (the sign of docs/conventions.md: positive where the surface bends away from n).
 * By Euler's formula k(phi) = H + D cos 2(phi - theta0), so the uniform average is
 * exact for exact k_j iff sum_j e^{2i phi_j} = 0 (evenly spaced directions, as in a
 * regular valence-6 ring); on general meshes it is biased, which is why the paper
 * builds weights that satisfy that condition (the tangent weights, tangent.c).
 * Langer, Belyaev, Seidel, "Exact and interpolatory quadratures for curvature tensor
 * estimation", 2007, Sec. 1.2 ("the well-known formula H = (1/n) sum_i kappa_i that
 * holds if all angles beta_i are equal") and Sec. 3.2 (quadratures sum_i w_i kappa_i).
 *
 * How to make your own estimator from this file:
 *   1. cp estimators/uniform.c estimators/NAME.c and replace "uniform" by NAME
 *      (the function name, est_NAME and .name must all be NAME, the file stem).
 *   2. Add the line EST(NAME, EST_MEAN) to estimators/list.h (EST_GAUSS, EST_TENSOR
 *      or EST_NORMAL for the other kinds; estimator.h says what each one fills in).
 *   3. make; then: bin/harness study --surface expgraph --estimators NAME
 *      --h 0.1,0.05,0.025 --rho 0.3   (make test runs the registry battery on it).
 */

/* estimator.h brings the contract (est_out, estimator), the mesh (mesh.h: flat
 * arrays and one-rings), the vec3 helpers and HX_ERROR / HX_OK.                   */
#include "estimator.h"

#include <math.h>

/* The compute function.  The runner calls it once per mesh:
 *   m    the mesh, with one-rings built: the neighbours of vertex i are
 *        m->ring[m->ring_off[i] .. m->ring_off[i+1]-1], counter-clockwise seen from
 *        the normal side; m->vflag[i] == 0 marks an interior vertex (closed fan).
 *   n    nv by 3 unit normals, because this estimator sets needs_normal = 1
 *        (without it n is NULL: an estimator cannot peek at the exact normal).
 *   out  the outputs of the kind, one slot per vertex, already filled with NaN;
 *        an EST_MEAN estimator writes out->H only.
 * It must not keep state between calls, must not allocate per vertex, and must give
 * the same numbers whatever the thread count.  Return HX_OK, or an HX_E* code
 * through HX_ERROR (e.g. out of memory for scratch); per-vertex failures are NaN. */
static int uniform_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    /* Vertices are independent, so one OpenMP loop over them; every variable that
     * changes per vertex is declared inside the loop (private to its thread), so
     * the result cannot depend on the thread count.                              */
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        /* Only interior vertices are measured.  Boundary, non-manifold and isolated
         * vertices get NaN: "undefined here", counted by the runner, never 0.      */
        if (m->vflag[i] != 0) {
            out->H[i] = (double) NAN;
            continue;
        }
        const int *ring = m->ring + m->ring_off[i];
        int deg = mesh_ring_len(m, (size_t) i);
        vec3 P = v3_load(m->x + 3 * i), nrm = v3_load(n + 3 * i);

        /* Sum the normal curvature of each edge a_j = Q_j - P.  A zero-length edge
         * gives 0/0 = NaN, which propagates to H: a failed vertex, as it should.   */
        double sum = 0.0;
        for (int j = 0; j < deg; j++) {
            vec3 a = v3_sub(v3_load(m->x + 3 * ring[j]), P);
            sum += -2.0 * v3_dot(a, nrm) / v3_norm2(a);
        }

        /* Uniform weights w_j = 1/m. */
        out->H[i] = sum / deg;
    }
    return HX_OK;
}

/* The plugin record: registry.c finds it by the name est_NAME, from the line
 * EST(NAME, KIND) in list.h.  name = file stem ([a-z0-9_]+, used in file names);
 * description = one line for 'harness list': method, formula, authors, year.     */
const estimator est_uniform = {
    .name = "uniform",
    .kind = EST_MEAN,
    .compute = uniform_compute,
    .needs_normal = 1,
    .description = "uniform weights: H = mean of k_j = -2<a_j,n>/|a_j|^2 over the one-ring (template)",
};
