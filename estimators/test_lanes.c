/* test_lanes.c: the two-lane one-ring loops (harness/fan.h's f2 and v3x2) give the
 * bits of the one-edge-at-a-time formulas.
 *
 * tangent and the face-averaged normals (normal_area, normal_max, normal_uniform,
 * normal_angle) run two vertices per step, vertex 2p in the low lane and 2p + 1 in
 * the high one, a lane past its own valence adding -0.0.  Each lane performs the
 * IEEE operations of the scalar expression in its order, so the outputs must equal,
 * bit for bit, the scalar formulas written out again below (not shared with the
 * estimators):
 *   tangent  H = sum_j w_j k_j / sum_j w_j,  w_j = tan a_{j-1} + tan a_j,
 *            tan a_j = |a_j x a_{j+1}| / <a_j, a_{j+1}>,  k_j = -2 <a_j, n> / |a_j|^2,
 *   normals  n = unit(sum over the fan's faces of term(a_j, a_{j+1})).
 * normal_uniform and normal_angle run four vertices per step where the processor has
 * AVX (harness/fan_quad.h; pairs for the vertices left over), normal_angle's angle
 * being harness/fastmath.h's hx_atan2p (its own accuracy: group "fastmath"): the
 * same comparison covers those lanes.
 * Meshes: a Delaunay mesh of the exp graph (valences 3 to 10 or so, so most vertex
 * pairs have different valences and the masked steps run), a perturbed grid with its
 * boundary (open fans, the scalar path for pairs with a boundary vertex), an
 * icosphere (valences 5 and 6, closed) and the Delaunay mesh without its last vertex
 * (an odd count: the lone last vertex).  The test also checks that mixed-valence
 * pairs occurred on the Delaunay mesh (a tenth of the pairs at least), so the
 * masked path was exercised, and the lane primitives on
 * random numbers (f2_keep's -0.0 leaves every sum unchanged, zeros included).    */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fastmath.h"
#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../surfaces/surface.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>


/* ---- the scalar formulas, one edge at a time ---- */

static double ref_tangent(const mesh *m, size_t i, const double *n)
{
    if (m->vflag[i] != 0)
        return (double) NAN;
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i);
    vec3 P = v3_load(m->x + 3 * i), nv = v3_load(n + 3 * i);
    double num = 0.0, den = 0.0;
    for (int j = 0; j < deg; j++) {
        vec3 a = v3_sub(v3_load(m->x + 3 * r[j]), P);
        vec3 b = v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P);
        vec3 z = v3_sub(v3_load(m->x + 3 * r[(j + deg - 1) % deg]), P);
        double tan_prev = sqrt(v3_norm2(v3_cross(z, a))) / v3_dot(z, a);
        double tan_j = sqrt(v3_norm2(v3_cross(a, b))) / v3_dot(a, b);
        double w = tan_prev + tan_j;
        num += w * (-2.0 * v3_dot(a, nv) / v3_norm2(a));
        den += w;
    }
    return num / den;
}

enum { REF_AREA, REF_MAX, REF_UNIFORM, REF_ANGLE };

static vec3 ref_term(int kind, vec3 a, vec3 b)
{
    vec3 c = v3_cross(a, b);
    switch (kind) {
    case REF_AREA:
        return c;
    case REF_MAX:
        return v3_scale(c, 1.0 / (v3_dot(a, a) * v3_dot(b, b)));
    case REF_UNIFORM:
        return v3_scale(c, 1.0 / sqrt(v3_dot(c, c)));
    default: {
        double s = sqrt(v3_dot(c, c));
        return v3_scale(c, hx_atan2p(s, v3_dot(a, b)) * (1.0 / s));
    }
    }
}

static vec3 ref_normal(int kind, const mesh *m, size_t i)
{
    int deg = mesh_ring_len(m, i);
    int nf = m->vflag[i] == 0 ? deg : m->vflag[i] == MESH_BOUNDARY && deg >= 2 ? deg - 1 : 0;
    if (nf <= 0)
        return v3((double) NAN, (double) NAN, (double) NAN);
    const int *r = m->ring + m->ring_off[i];
    vec3 P = v3_load(m->x + 3 * i), s = v3(0.0, 0.0, 0.0);
    for (int j = 0; j < nf; j++) {
        vec3 a = v3_sub(v3_load(m->x + 3 * r[j]), P);
        vec3 b = v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P);
        s = v3_add(s, ref_term(kind, a, b));
    }
    return v3_scale(s, 1.0 / sqrt(v3_dot(s, s)));
}

/* ---- running the estimators ---- */

/* Pairs (2p, 2p + 1) where the lanes' step counts differ: valences of two interior
 * vertices, or face counts of two vertices with faces.                           */
static long lanes_mixed_pairs(const mesh *m)
{
    long mixed = 0;
    for (size_t i = 0; i + 1 < m->nv; i += 2)
        mixed += fan_nfaces(m, i) > 0 && fan_nfaces(m, i + 1) > 0 && fan_nfaces(m, i) != fan_nfaces(m, i + 1);
    return mixed;
}

/* Every output of m against the scalar formulas; returns the vertices compared. */
static size_t lanes_check_mesh(const mesh *m, const char *what)
{
    static const char *const names[] = {"normal_area", "normal_max", "normal_uniform", "normal_angle"};
    static const int kinds[] = {REF_AREA, REF_MAX, REF_UNIFORM, REF_ANGLE};
    /* Normal field for tangent: Max's normals (any unit field would do). */
    double *n = tu_run("normal_max", m, NULL, 12345.0);
    if (!n)
        return 0;
    for (size_t i = 0; i < m->nv; i++)
        if (!isfinite(n[3 * i]))
            n[3 * i] = 0.0, n[3 * i + 1] = 0.0, n[3 * i + 2] = 1.0;
    long bad = 0, finite = 0;
    double *H = tu_run("tangent", m, n, 12345.0);
    for (size_t i = 0; H && i < m->nv; i++) {
        double want = ref_tangent(m, i, n);
        bad += !tu_same_bits(H[i], want);
        finite += isfinite(H[i]);
    }
    if (bad)
        printf("FAIL detail: %s: tangent differs from the scalar formula at %ld of %zu vertices\n", what, bad,
               m->nv);
    CHECK(bad == 0);
    CHECK(finite > 0);
    free(H);
    for (int k = 0; k < 4; k++) {
        double *e = tu_run(names[k], m, NULL, 12345.0);
        bad = 0;
        for (size_t i = 0; e && i < m->nv; i++) {
            vec3 want = ref_normal(kinds[k], m, i);
            bad += !tu_same_bits(e[3 * i], want.x) || !tu_same_bits(e[3 * i + 1], want.y) ||
                   !tu_same_bits(e[3 * i + 2], want.z);
        }
        if (bad)
            printf("FAIL detail: %s: %s differs from the scalar formula at %ld of %zu vertices\n", what, names[k],
                   bad, m->nv);
        CHECK(bad == 0);
        free(e);
    }
    free(n);
    return m->nv;
}

static mesh *lanes_sample(const char *sampler_name, double h, double rho)
{
    const surface *s = surf_find("expgraph");
    const sampler *sm = samp_find(sampler_name);
    CHECK(s && sm);
    if (!s || !sm)
        return NULL;
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_opts o = {.h = h, .rho = rho, .seed = 7};
    samp_defaults(sm, &o);
    o.h = h;
    o.rho = rho;
    mesh *m = NULL;
    CHECK(samp_mesh(sm, s, par, &o, NULL, &m, NULL) == HX_OK);
    return m;
}

static void test_lanes_meshes(void)
{
    mesh *del = lanes_sample("delaunay", 0.05, 0.0);
    mesh *grid = lanes_sample("grid", 0.07, 0.3);
    mesh *ico = tu_sphere(3, 1.3);
    if (del) {
        CHECK(lanes_mixed_pairs(del) > (long) del->nv / 10);
        lanes_check_mesh(del, "delaunay");
        /* The same mesh without its last vertex: an odd count, so the lone last
         * vertex takes the scalar path (its neighbours still exist in x).      */
        mesh odd = *del;
        odd.nv = del->nv % 2 ? del->nv : del->nv - 1;
        if (odd.nv == del->nv)
            odd.nv--;
        CHECK(odd.nv % 2 == 1);
        lanes_check_mesh(&odd, "delaunay, odd count");
    }
    if (grid) {
        long boundary = 0;
        for (size_t i = 0; i < grid->nv; i++)
            boundary += grid->vflag[i] == MESH_BOUNDARY;
        CHECK(boundary > 0);
        lanes_check_mesh(grid, "perturbed grid");
    }
    if (ico)
        lanes_check_mesh(ico, "icosphere");
    mesh_free(del);
    mesh_free(grid);
    mesh_free(ico);
}

/* The primitives lane by lane on random numbers of all signs and magnitudes. */
static void test_lanes_primitives(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 16);
    long bad = 0;
    for (int t = 0; t < 2000; t++) {
        double v[4];
        for (int q = 0; q < 4; q++)
            v[q] = (gsl_rng_uniform(rng) - 0.5) * pow(10.0, 8.0 * (gsl_rng_uniform(rng) - 0.5));
        if (t % 50 == 0)
            v[t / 50 % 4] = t % 100 ? 0.0 : -0.0;
        f2 a = f2_set(v[0], v[1]), b = f2_set(v[2], v[3]);
        bad += !tu_same_bits(f2_lo(f2_add(a, b)), v[0] + v[2]) || !tu_same_bits(f2_hi(f2_add(a, b)), v[1] + v[3]);
        bad += !tu_same_bits(f2_lo(f2_sub(a, b)), v[0] - v[2]) || !tu_same_bits(f2_hi(f2_sub(a, b)), v[1] - v[3]);
        bad += !tu_same_bits(f2_lo(f2_mul(a, b)), v[0] * v[2]) || !tu_same_bits(f2_hi(f2_mul(a, b)), v[1] * v[3]);
        bad += !tu_same_bits(f2_lo(f2_div(a, b)), v[0] / v[2]) || !tu_same_bits(f2_hi(f2_div(a, b)), v[1] / v[3]);
        bad += !tu_same_bits(f2_lo(f2_sqrt(f2_mul(a, a))), sqrt(v[0] * v[0])) ||
               !tu_same_bits(f2_hi(f2_sqrt(f2_mul(a, a))), sqrt(v[1] * v[1]));
        /* keep: the dropped lane adds nothing, even to a zero of either sign. */
        f2 k = f2_add(a, f2_keep(b, 0, 1));
        bad += !tu_same_bits(f2_lo(k), v[0]) || !tu_same_bits(f2_hi(k), v[1] + v[3]);
        k = f2_add(a, f2_keep(b, 1, 0));
        bad += !tu_same_bits(f2_lo(k), v[0] + v[2]) || !tu_same_bits(f2_hi(k), v[1]);
        bad += !tu_same_bits(f2_lo(f2_add(f2_dup(-0.0), f2_keep(b, 0, 0))), -0.0);
    }
    CHECK(bad == 0);
    gsl_rng_free(rng);
}

void test_lanes(void)
{
    test_lanes_primitives();
    test_lanes_meshes();
}
