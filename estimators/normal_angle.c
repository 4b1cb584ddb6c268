/* normal_angle.c: vertex normal weighted by the faces' angles at the vertex.
 *
 *   n ~ sum_j alpha_j n_j,  n_j = (a_j x a_{j+1}) / |a_j x a_{j+1}|,
 *   alpha_j = angle(a_j, a_{j+1}),  a_j = Q_j - P,
 * over the faces of the (closed or open) fan, normalised.  A zero-area face has no
 * normal and makes the vertex NaN.  Thuermer and Wuethrich, "Computing vertex
 * normals from polygonal facets", J. Graphics Tools 1998; an instance of Langer,
 * Belyaev, Seidel, Theorem 2.2 (weights from the included angles).
 * Per face: c = a_j x a_{j+1}, s = |c| (one square root), alpha_j = atan2(s,
 * <a_j, a_{j+1}>), and the term c (alpha_j (1 / s)), so one cross product and one
 * square root serve the normal and the angle (1 / s is computed beside the angle,
 * off its dependency chain, instead of dividing alpha_j by s after it).  The weight
 * is the angle itself, so a transcendental per face is inherent; it is
 * harness/fastmath.h's hx_atan2p (range reduction to |t| <= 0.56, a 14-term
 * polynomial, one division; within 2 ulp of libm's atan2, tested in group
 * "fastmath"), written with plain IEEE operations so that it vectorises: vertices
 * run eight at a time in harness/fan_quad.h's AVX-512 lanes where the processor has
 * them (four in its AVX lanes, two in fan.h's SSE2 pairs otherwise, and for the
 * vertices left over or a group holding a vertex without faces), each lane with
 * exactly the scalar operations, so the normals are bit for bit
 * fan_normal_average's with angle_term (estimators/test_lanes.c, every width).
 * The eight lanes split the face term in three stages (angle_front8, angle_mid8,
 * angle_back8) that fan_quad.h's loop runs for three faces at once (software
 * pipelining: face j's cross product and square root, face j - 1's reduction and
 * divisions, face j - 2's polynomial), since one face's chain is long.
 * Cost (bin/bench --sizes 1e6 --no-samplers --only touch,normal_angle,normal_uniform
 * --repeats 7, one thread, CPU time per vertex, the median of each run; four
 * alternating runs of the old and new builds at load 1.4 .. 1.9 on this 2-core AMD
 * EPYC, Zen 5 with AVX-512): the four lanes 34.0 ns per vertex (7.2 times the touch
 * floor of 4.7 ns), the eight lanes 14.5 ns (3.06 times the floor of 4.8 ns: 2.92 ..
 * 3.07 in the four runs, so the target of 3 is met in some runs and missed by a
 * hair in others); at 1e7 vertices (--repeats 3) 34.3 -> 14.6 ns, 6.75 -> 2.74
 * times the floor (5.1 and 5.3 ns).  The steps (medians at 1e6): eight lanes alone
 * 20.1 ns (the first version took 44 ns: GCC wrote the eight ring indices to a
 * stack array and read them back as one vector, most likely a failed
 * store-to-load forwarding on every face; passing them as scalar arguments, as
 * fq_load does, fixed it), the front / back split 18.0, the next edge loaded one
 * face ahead 16.8, three stages 14.4; four stages (the
 * polynomial alone in one) 15.4, loading two faces ahead 14.8, two groups of eight
 * interleaved in one loop (sixteen vertices, two independent chains) 15.7 .. 16.5,
 * and other splits of the stages 15.3 .. 15.8 were slower.
 * Then the eight lanes' bookkeeping (harness/fan_quad.h; the arithmetic is
 * unchanged, so are the bits), against the build before, alternating runs at 1e6:
 * the face counts, their min and max and the keep masks as vector work (fo_nfaces)
 * 14.5 -> 13.5 ns, the "all eight have faces" test inside the kernel instead of
 * eight fan_nfaces calls in the caller 12.9, the next edge's ring positions
 * unmasked while j + 2 is below the smallest valence 12.4 (eight runs: 12.3 ..
 * 12.4 ns at a touch floor of 4.7, 2.63 .. 2.66 times; in the runs where the
 * machine was slower, floor 7.0 .. 7.3, 17.9 .. 18.1 ns, 2.47 .. 2.56 times, the
 * old build 2.76 .. 3.01 times); at 1e7 (--repeats 3) 18.5 .. 18.7 ns at a floor
 * of 6.8 .. 7.1 (2.63 .. 2.71 times; the old build 2.92 .. 3.04 in the same runs),
 * and before the last step 13.1 at 5.3 (2.5 times) in a quieter run.  Tried and dropped: one division
 * per face instead of two (r = 1 / (den s), u = num (s r), 1 / s = den r: three
 * multiplies for a division) 14.5 -> 15.2, whether the multiplies sat in the
 * middle stage or the polynomial's, so the divider is not what limits; the
 * points by AVX-512 gathers (the ring entries by one 32-bit gather, the
 * coordinates by three) 26.8; the 3 x 8 results stored by three permuted 512-bit
 * stores instead of through the stack, no change (14.5 and 12.9 either way).
 * Removing parts of the term (timing only, wrong results) bounds them: the
 * polynomial costs about 1.9 ns per vertex, the two divisions 0.55, the square root
 * 0.7.  A shorter polynomial by a third reduction interval (|u| <= 0.24 with
 * atan(1/2) as a constant, 10 coefficients instead of 14) would save 8 operations
 * per face but add about as many selections (numerator, denominator, K_hi, K_lo),
 * so it was not pursued.  Earlier, libm's atan2 per face (not vectorisable): 124 ns.
 * Against the libm version the normals move by rounding only (largest component
 * difference 3.3e-16 on a Delaunay mesh, group "fastmath"); no digit of the frozen
 * normals table moves (regress group, and results/reference/normals.tsv rerun).   */
#include "estimator.h"

#include "../harness/fan.h"
#include "../harness/fan_quad.h"
#include "../harness/fastmath.h"

static vec3 angle_term(vec3 a, vec3 b)
{
    vec3 c = v3_cross(a, b);
    double s = v3_norm(c);
    return v3_scale(c, hx_atan2p(s, v3_dot(a, b)) * (1.0 / s));
}

/* angle_term of two faces at once, the same operations lane by lane. */
static v3x2 angle_term2(v3x2 a, v3x2 b, f2 la, f2 lb)
{
    (void) la;
    (void) lb;
    v3x2 c = v3x2_cross(a, b);
    f2 s = f2_sqrt(v3x2_dot(c, c));
    return v3x2_scale(c, f2_mul(hx_atan2p2(s, v3x2_dot(a, b)), f2_div(f2_dup(1.0), s)));
}

#ifdef FAN_AVX
/* angle_term of four faces at once. */
FAN_QUAD_TERM v3x4 angle_term4(v3x4 a, v3x4 b)
{
    v3x4 c = v3x4_cross(a, b);
    f4 s = f4_sqrt(v3x4_dot(c, c));
    return fq_scale(c, f4_mul(hx_atan2p4(s, v3x4_dot(a, b)), f4_div(f4_dup(1.0), s)));
}
#endif
FAN_NORMAL_QUAD(angle_quad, angle_term4)

#ifdef FAN_AVX512
/* angle_term of eight faces at once, in the three stages of harness/fan_quad.h's
 * pipelined loop: the front (cross product c, its length s, <a, b>), the middle
 * (the arctangent's reduction and division, 1 / s), the back (the arctangent's
 * polynomial and constants, the term). */
typedef struct {
    v3x8 c;
    f8 s, d;
} angle_s1;
typedef struct {
    v3x8 c;
    f8 inv;
    hx_at8 at;
} angle_s2;
FAN_OCT_TERM angle_s1 angle_front8(v3x8 a, v3x8 b)
{
    angle_s1 r;
    r.c = v3x8_cross(a, b);
    r.s = f8_sqrt(v3x8_dot(r.c, r.c));
    r.d = v3x8_dot(a, b);
    return r;
}
FAN_OCT_TERM angle_s2 angle_mid8(angle_s1 q)
{
    angle_s2 r;
    r.c = q.c;
    r.at = hx_atan2p8_front(q.s, q.d);
    r.inv = f8_div(f8_dup(1.0), q.s);
    return r;
}
FAN_OCT_TERM v3x8 angle_back8(angle_s2 q)
{
    return v3x8_scale(q.c, f8_mul(hx_atan2p8_back(hx_atan2p8_poly(q.at)), q.inv));
}
#endif
FAN_NORMAL_OCT(angle_oct, angle_s1, angle_front8, angle_s2, angle_mid8, angle_back8)

static int normal_angle_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
    (void) n;
    int lanes;
    if (fan_lanes(&lanes) != HX_OK)
        return HX_EINVAL;
    FAN_NORMAL_LOOP8(m, out->n, lanes, angle_term, angle_term2, angle_quad, angle_oct);
    return HX_OK;
}

const estimator est_normal_angle = {
    .name = "normal_angle",
    .kind = EST_NORMAL,
    .compute = normal_angle_compute,
    .needs_normal = 0,
    .description = "face normals weighted by the angle at the vertex (Thuermer, Wuethrich 1998)",
};
