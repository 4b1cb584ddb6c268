#!/usr/bin/env python3
"""taubin_fan.py: the minimal mesh behind the MeshLab Taubin disagreement
(docs/peers.md, "Known disagreements"; scripts/peers/test.sh case meshlab_taubin_fan).

    taubin_fan.py N SEED OUT.off     write the fan, print the hand-computed values

The mesh is one vertex C = (0, 0, 0) of the graph z = x^2/2 + y^2/5 + 3 x y^2/10
(H = 0.7 at C for the normal +z) and N neighbours Q_0..Q_{N-1} on the graph at
jittered angles and radii, with the N triangles (C, Q_j, Q_{j+1}) written in that
order.  At C, Taubin (ICCV 1995) is, for a unit normal n,
    M = sum_j w_j k_j T_j T_j^T,   k_j = 2 n.(Q_j - C) / |Q_j - C|^2,
    w_j = (A_{j-1} + A_j) / (2 sum A),   A_j = area(C, Q_j, Q_{j+1}),
and since |T_j| = 1 and n is a null vector of M, H = (k1 + k2)/2 = trace M =
sum_j w_j k_j (positive: the surface bends toward +n here).  Printed, one per line:
    formula_area     H of Taubin's formula, n = the area-weighted normal (our
                     taubin@normal_area: the same number to round-off)
    formula_angle    the same with the angle-weighted normal
    shifted_angle    the weights MeshLab 2020.09 uses, found by matching its output:
                     the weight of Q_j is that of edge j - 1, (A_{j-2} + A_{j-1}) / (2 sum A),
                     and for j = 0 the face index j - 2 is (2^64 - 1) mod N of the
                     one-ring walk (an unsigned wrap-around: face N - 1 only when N
                     divides 2^64), with the angle-weighted normal
All from the formulas above, in double precision; nothing from MeshLab's code."""
import math
import random
import sys


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def graph(x, y):
    return 0.5 * x * x + 0.2 * y * y + 0.3 * x * y * y


def fan(n, seed):
    rnd = random.Random(seed)
    q = []
    for j in range(n):
        ang = 2 * math.pi * (j + rnd.uniform(-0.35, 0.35)) / n
        r = 0.1 * rnd.uniform(0.6, 1.4)
        q.append([r * math.cos(ang), r * math.sin(ang), graph(r * math.cos(ang), r * math.sin(ang))])
    return [0.0, 0.0, graph(0.0, 0.0)], q


def normal(c, q, weighting):
    n, s = len(q), [0.0, 0.0, 0.0]
    for j in range(n):
        a, b = sub(q[j], c), sub(q[(j + 1) % n], c)
        f = cross(a, b)   # 2 area x unit face normal
        if weighting == "angle":
            w = math.acos(dot(a, b) / math.sqrt(dot(a, a) * dot(b, b))) / math.sqrt(dot(f, f))
        else:
            w = 1.0
        s = [s[i] + w * f[i] for i in range(3)]
    ln = math.sqrt(dot(s, s))
    return [x / ln for x in s]


def mean_curvature(c, q, weighting, shifted):
    n = len(q)
    area = [0.5 * math.sqrt(dot(cross(sub(q[j], c), sub(q[(j + 1) % n], c)),
                                cross(sub(q[j], c), sub(q[(j + 1) % n], c)))) for j in range(n)]
    total = sum(area)
    if shifted:
        # face j - 1 holds edges j - 1 and j; the walk enters Q_j on face j - 1 and
        # takes the face before it; at the walk's first step (Q_1 on face 0) that
        # "face before" is entry (2^64 - 1) mod n of the walk, i.e. face that index
        def face_before(j):
            step = (j - 1) % n                 # position of Q_j's face in the walk from face 0
            prev = ((1 << 64) - 1) % n if step == 0 else step - 1
            return prev
        w = [0.5 * (area[(j - 1) % n] + area[face_before(j)]) / total for j in range(n)]
    else:
        w = [0.5 * (area[(j - 1) % n] + area[j]) / total for j in range(n)]
    nv = normal(c, q, weighting)
    return sum(w[j] * 2 * dot(nv, sub(q[j], c)) / dot(sub(q[j], c), sub(q[j], c)) for j in range(n))


def main():
    if len(sys.argv) != 4:
        sys.stderr.write("usage: taubin_fan.py N SEED OUT.off\n")
        sys.exit(2)
    n, seed, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    if n < 3:
        sys.stderr.write("taubin_fan.py: N = %d: need at least 3 neighbours\n" % n)
        sys.exit(2)
    c, q = fan(n, seed)
    with open(out, "w") as f:
        f.write("OFF\n%d %d 0\n" % (n + 1, n))
        for p in [c] + q:
            f.write("%r %r %r\n" % tuple(p))
        for j in range(n):
            f.write("3 0 %d %d\n" % (1 + j, 1 + (j + 1) % n))
    print("formula_area %.12g" % mean_curvature(c, q, "area", False))
    print("formula_angle %.12g" % mean_curvature(c, q, "angle", False))
    print("shifted_angle %.12g" % mean_curvature(c, q, "angle", True))


if __name__ == "__main__":
    main()
