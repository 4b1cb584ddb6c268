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
 * normal_uniform and normal_angle run eight vertices per step where the processor
 * has AVX-512, four where it has AVX (harness/fan_quad.h; groups of four, then pairs,
 * for the vertices left over and the groups with a vertex without faces),
 * normal_angle's angle being harness/fastmath.h's hx_atan2p (its own accuracy: group
 * "fastmath"): the same comparison covers those lanes, run once for each width the
 * processor has (HX_FAN_LANES = 8, 4, 2; the output says which ran), and a value of
 * HX_FAN_LANES other than 2, 4, 8 must be refused (HX_EINVAL).  On the Delaunay mesh
 * a tenth of the groups of eight at least must mix face counts (the masked steps
 * of the eight lanes).
 * Meshes: a Delaunay mesh of the exp graph (valences 3 to 10 or so, so most vertex
 * pairs have different valences and the masked steps run), a perturbed grid with its
 * boundary (open fans, the scalar path for pairs with a boundary vertex), an
 * icosphere (valences 5 and 6, closed), the Delaunay mesh without its last vertex
 * (an odd count: the lone last vertex) and with every 29th vertex flagged
 * non-manifold (groups holding a vertex without faces).  The test also checks that mixed-valence
 * pairs occurred on the Delaunay mesh (a tenth of the pairs at least), so the
 * masked path was exercised, and the lane primitives on
 * random numbers (f2_keep's -0.0 leaves every sum unchanged, zeros included).
 * normal_meancurv (harness/cotan_quad.h: eight vertices per step with AVX-512,
 * four with AVX, a lane that is degenerate, flat or near the flat threshold redone
 * by the scalar path) against ref_meancurv, its formula written out again, with
 * HX_FAN_LANES at 8, 4 and 2 (no lanes; so every path this processor has runs), on the
 * same meshes and on two variants: the Delaunay and grid meshes made planar on
 * half their x range (the flat fallback, inside groups of curved vertices) and
 * the Delaunay mesh with every 37th vertex moved onto a neighbour (zero-area
 * faces: NaN); the test checks that flat and NaN vertices occur in groups of
 * eight interior vertices, so the redo path ran.                              */
#include "estimator.h"

#include "../harness/cotan.h"
#include "../harness/fan.h"
#include "../harness/fastmath.h"
#include "../harness/hxtest.h"
#include "../harness/samp.h"
#include "../harness/test_util.h"
#include "../surfaces/surface.h"

#include <float.h>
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

/* normal_meancurv (harness/cotan_quad.h's lanes, 8 or 4 vertices per step): the
 * cotangent sum S, the area normal N and L2 = sum |a_j|^2 face by face, then the
 * flat test (|S| against 1024 eps sum_j |a_j|, decided from sqrt(L2) and
 * sqrt(deg L2) where those bounds settle it) and the orientation.             */
static vec3 ref_meancurv(const mesh *m, size_t i, int *flat_out)
{
    vec3 nan3 = v3((double) NAN, (double) NAN, (double) NAN);
    *flat_out = 0;
    if (m->vflag[i] != 0)
        return nan3;
    const int *r = m->ring + m->ring_off[i];
    int deg = mesh_ring_len(m, i);
    vec3 P = v3_load(m->x + 3 * i), S = v3(0.0, 0.0, 0.0), N = S;
    double L2 = 0.0;
    for (int j = 0; j < deg; j++) {
        vec3 a = v3_sub(v3_load(m->x + 3 * r[j]), P);
        vec3 b = v3_sub(v3_load(m->x + 3 * r[(j + 1) % deg]), P);
        vec3 cr = v3_cross(a, b), c = v3_sub(b, a);
        double tw = sqrt(v3_dot(cr, cr));
        if (!(tw > 0.0))
            return nan3;
        double itw = 1.0 / tw;
        double cot_qj = -v3_dot(a, c) * itw, cot_qj1 = v3_dot(b, c) * itw;
        S = v3_add(S, v3_add(v3_scale(a, cot_qj1), v3_scale(b, cot_qj)));
        N = v3_add(N, cr);
        L2 += v3_dot(a, a);
    }
    double s = sqrt(v3_dot(S, S)), tol = 1024.0 * DBL_EPSILON;
    int flat = s <= tol * sqrt(L2);
    if (!flat && s <= tol * sqrt((double) deg * L2)) {
        double L = 0.0;
        for (int j = 0; j < deg; j++) {
            vec3 a = v3_sub(v3_load(m->x + 3 * r[j]), P);
            L += sqrt(v3_dot(a, a));
        }
        flat = s <= tol * L;
    }
    *flat_out = flat;
    if (flat)
        return v3_scale(N, 1.0 / sqrt(v3_dot(N, N)));
    return v3_scale(S, (v3_dot(S, N) > 0.0 ? 1.0 : -1.0) / s);
}

/* normal_meancurv against ref_meancurv with the lanes capped at 8, 4 and 1 (the
 * AVX-512, AVX and scalar paths, as far as the processor has them); counts the
 * vertices that are flat and NaN in groups of eight interior vertices (the lanes'
 * scalar redo), into *flat8 and *nan8.                                          */
static void lanes_check_meancurv(const mesh *m, const char *what, long *flat8, long *nan8)
{
    static const char *const limits[] = {"8", "4", "2"};
    *flat8 = *nan8 = 0;
    for (size_t g = 0; g + 8 <= m->nv; g += 8) {
        int closed = 1;
        for (size_t l = 0; l < 8; l++)
            closed &= m->vflag[g + l] == 0;
        for (size_t l = 0; closed && l < 8; l++) {
            int flat;
            vec3 want = ref_meancurv(m, g + l, &flat);
            *flat8 += flat;
            *nan8 += isnan(want.x);
        }
    }
    for (int k = 0; k < 3; k++) {
        HX_ASSERT(setenv("HX_FAN_LANES", limits[k], 1) == 0);
        double *e = tu_run("normal_meancurv", m, NULL, 12345.0);
        unsetenv("HX_FAN_LANES");
        long bad = 0, finite = 0;
        for (size_t i = 0; e && i < m->nv; i++) {
            int flat;
            vec3 want = ref_meancurv(m, i, &flat);
            bad += !tu_same_bits(e[3 * i], want.x) || !tu_same_bits(e[3 * i + 1], want.y) ||
                   !tu_same_bits(e[3 * i + 2], want.z);
            finite += isfinite(e[3 * i]);
        }
        if (bad)
            printf("FAIL detail: %s: normal_meancurv (lanes <= %s) differs from the scalar formula at %ld "
                   "of %zu vertices\n",
                   what, limits[k], bad, m->nv);
        CHECK(bad == 0);
        CHECK(finite > 0);
        free(e);
    }
}

/* m with z = 0 at the vertices left of the middle of its x range (planar fans,
 * the flat fallback, next to
 * curved ones) and, when degen, every 37th vertex moved onto its first neighbour
 * (zero-area faces: NaN).  Shares m's rings; free the result's x only.         */
static mesh lanes_variant(const mesh *m, int degen)
{
    mesh v = *m;
    v.derived = NULL;
    v.x = malloc(3 * m->nv * sizeof *v.x);
    HX_ASSERT(v.x != NULL);
    memcpy(v.x, m->x, 3 * m->nv * sizeof *v.x);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < m->nv; i++) {
        lo = fmin(lo, v.x[3 * i]);
        hi = fmax(hi, v.x[3 * i]);
    }
    for (size_t i = 0; i < m->nv; i++)
        if (v.x[3 * i] < 0.5 * (lo + hi))
            v.x[3 * i + 2] = 0.0;
    for (size_t i = 0; degen && i < m->nv; i += 37)
        if (mesh_ring_len(m, i) > 0)
            memcpy(v.x + 3 * i, v.x + 3 * (size_t) m->ring[m->ring_off[i]], 3 * sizeof *v.x);
    return v;
}

static void test_lanes_meancurv(const mesh *del, const mesh *grid, const mesh *ico)
{
    /* The flat and NaN counts: the lanes' redo paths ran inside interior groups. */
    long flat8, nan8;
    if (del) {
        lanes_check_meancurv(del, "delaunay", &flat8, &nan8);
        mesh odd = *del;
        odd.nv = del->nv % 2 ? del->nv - 2 : del->nv - 1; /* not a multiple of 8 or 4 */
        lanes_check_meancurv(&odd, "delaunay, odd count", &flat8, &nan8);
        mesh v = lanes_variant(del, 1);
        lanes_check_meancurv(&v, "delaunay, half flat, degenerate faces", &flat8, &nan8);
        CHECK(flat8 > 0);
        CHECK(nan8 > 0);
        free(v.x);
    }
    if (grid) {
        lanes_check_meancurv(grid, "perturbed grid", &flat8, &nan8);
        mesh v = lanes_variant(grid, 0);
        lanes_check_meancurv(&v, "perturbed grid, half flat", &flat8, &nan8);
        CHECK(flat8 > 0);
        free(v.x);
    }
    if (ico)
        lanes_check_meancurv(ico, "icosphere", &flat8, &nan8);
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

/* Groups of eight vertices 8g .. 8g + 7, all with faces, whose face counts differ. */
static long lanes_mixed_octs(const mesh *m)
{
    long mixed = 0;
    for (size_t i = 0; i + 8 <= m->nv; i += 8) {
        int all = 1, same = 1;
        for (size_t l = 0; l < 8; l++) {
            all &= fan_nfaces(m, i + l) > 0;
            same &= fan_nfaces(m, i + l) == fan_nfaces(m, i);
        }
        mixed += all && !same;
    }
    return mixed;
}

/* The lane widths of normal_uniform and normal_angle that this processor runs
 * (harness/fan_quad.h's fan_lanes): 8 with AVX-512, 4 with AVX, 2 always. */
static int lanes_widths(const char *w[3])
{
    int n = 0;
    if (fan_have_avx512())
        w[n++] = "8";
    if (fan_have_avx())
        w[n++] = "4";
    w[n++] = "2";
    return n;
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
    const char *twidths[3];
    int ntw = lanes_widths(twidths);
    /* tangent: once per lane width (HX_FAN_LANES: 8, 4, 2 where the processor has them). */
    for (int wi = 0; wi < ntw; wi++) {
        HX_ASSERT(setenv("HX_FAN_LANES", twidths[wi], 1) == 0);
        double *H = tu_run("tangent", m, n, 12345.0);
        unsetenv("HX_FAN_LANES");
        bad = finite = 0;
        for (size_t i = 0; H && i < m->nv; i++) {
            double want = ref_tangent(m, i, n);
            bad += !tu_same_bits(H[i], want);
            finite += isfinite(H[i]);
        }
        if (bad)
            printf("FAIL detail: %s: tangent (lanes <= %s) differs from the scalar formula at %ld of %zu vertices\n",
                   what, twidths[wi], bad, m->nv);
        CHECK(bad == 0);
        CHECK(finite > 0);
        free(H);
    }
    const char *widths[3];
    int nwidths = lanes_widths(widths);
    for (int k = 0; k < 4; k++) {
        /* normal_max, normal_uniform and normal_angle: once per lane width (HX_FAN_LANES). */
        for (int wi = 0; wi < (kinds[k] != REF_AREA ? nwidths : 1); wi++) {
            if (kinds[k] != REF_AREA)
                HX_ASSERT(setenv("HX_FAN_LANES", widths[wi], 1) == 0);
            double *e = tu_run(names[k], m, NULL, 12345.0);
            unsetenv("HX_FAN_LANES");
            bad = 0;
            for (size_t i = 0; e && i < m->nv; i++) {
                vec3 want = ref_normal(kinds[k], m, i);
                bad += !tu_same_bits(e[3 * i], want.x) || !tu_same_bits(e[3 * i + 1], want.y) ||
                       !tu_same_bits(e[3 * i + 2], want.z);
            }
            if (bad)
                printf("FAIL detail: %s: %s (lanes <= %s) differs from the scalar formula at %ld of %zu vertices\n",
                       what, names[k], kinds[k] != REF_AREA ? widths[wi] : "2", bad,
                       m->nv);
            CHECK(bad == 0);
            free(e);
        }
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
    const char *widths[3];
    int nwidths = lanes_widths(widths);
    printf("lanes: normal_max, normal_uniform and normal_angle checked with %s%s%s%s%s lanes (8: AVX-512, 4: AVX, 2: SSE2)\n",
           widths[0], nwidths > 1 ? ", " : "", nwidths > 1 ? widths[1] : "", nwidths > 2 ? ", " : "",
           nwidths > 2 ? widths[2] : "");
    if (del) {
        CHECK(lanes_mixed_pairs(del) > (long) del->nv / 10);
        CHECK(lanes_mixed_octs(del) > (long) del->nv / 80);
        /* A lane width other than 2, 4, 8 is refused, before anything is written. */
        const char *badw[] = {"3", "16", "8x", ""};
        for (int b = 0; b < 4; b++) {
            HX_ASSERT(setenv("HX_FAN_LANES", badw[b], 1) == 0);
            double *o = malloc(3 * del->nv * sizeof *o);
            HX_ASSERT(o != NULL);
            o[0] = 12345.0;
            est_out eo;
            memset(&eo, 0, sizeof eo);
            eo.n = o;
            int q = hx_set_quiet(1);
            CHECK(est_compute_default(est_find("normal_angle"), del, NULL, &eo) == HX_EINVAL);
            CHECK(est_compute_default(est_find("normal_uniform"), del, NULL, &eo) == HX_EINVAL);
            hx_set_quiet(q);
            CHECK(strstr(hx_last_error(), "HX_FAN_LANES") != NULL);
            CHECK(o[0] == 12345.0);
            free(o);
        }
        unsetenv("HX_FAN_LANES");
        lanes_check_mesh(del, "delaunay");
        /* The same mesh without its last vertex: an odd count, so the lone last
         * vertex takes the scalar path (its neighbours still exist in x).      */
        mesh odd = *del;
        odd.nv = del->nv % 2 ? del->nv : del->nv - 1;
        if (odd.nv == del->nv)
            odd.nv--;
        CHECK(odd.nv % 2 == 1);
        lanes_check_mesh(&odd, "delaunay, odd count");
        /* The same mesh with every 29th vertex flagged non-manifold (no faces, so
         * NaN): the eight lanes refuse a group holding one (fmin = 0 there) and
         * its groups of four and pairs do it; every other vertex keeps its bits. */
        mesh nm = *del;
        unsigned char *fl = malloc(del->nv);
        HX_ASSERT(fl != NULL);
        memcpy(fl, del->vflag, del->nv);
        for (size_t i = 3; i < del->nv; i += 29)
            fl[i] |= MESH_NONMANIFOLD;
        nm.vflag = fl;
        lanes_check_mesh(&nm, "delaunay, non-manifold vertices");
        free(fl);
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
    test_lanes_meancurv(del, grid, ico);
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
