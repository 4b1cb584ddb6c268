#!/usr/bin/env python3
"""meshlab_taubin_model.py: MeshLab's Taubin mean curvature modelled on a whole mesh
(docs/peers.md, "Known disagreements"; the one-vertex version is taubin_fan.py).

    meshlab_taubin_model.py MESH.ply MESHLAB.ply
        MESH.ply: an exported mesh (harness export; positions, faces, 'interior');
        MESHLAB.ply: meshlabserver's output on the same mesh (as OFF) with the
        "Compute curvature principal directions" filter, Taubin, Mean as quality
        (scripts/peers/meshlab/principal.mlx with METHOD 0, TYPE 0)

Prints, over the interior vertices, the relative RMS difference to MeshLab's H of
    formula        Taubin's formula: edge (c, b) weighted by the areas of its two faces,
                   area-weighted vertex normal (what our taubin@normal_area computes)
    formula_angle  the same with the angle-weighted normal (our taubin@normal_angle)
    meshlab_model  the weights of taubin_fan.py's shifted_angle: the walk around c starts
                   at the face after the last face (in file order) holding c, step i
                   reaches vertex b on walk face i, and b's weight is the mean area of
                   walk faces i and i - 1, with i - 1 = (2^64 - 1) mod n at i = 0;
                   angle-weighted normal
MeshLab's sign is ours; the model's sign is Taubin's (positive toward n), hence -quality."""
import math, sys
import os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers
if len(sys.argv) != 3:
    sys.stderr.write('usage: meshlab_taubin_model.py MESH.ply MESHLAB.ply\n'); sys.exit(2)
v, F = peers.read_ply(sys.argv[1]); ml = peers.read_ply(sys.argv[2])[0]['quality']
X = list(zip(v['x'], v['y'], v['z'])); nv = len(X); interior = v['interior']
def sub(a,b): return (a[0]-b[0],a[1]-b[1],a[2]-b[2])
def dot(a,b): return a[0]*b[0]+a[1]*b[1]+a[2]*b[2]
def cross(a,b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
faces_of = [[] for _ in range(nv)]
for fi, t in enumerate(F):
    for c in t: faces_of[c].append(fi)
def fan(c):
    """faces around c in orientation order: face (c, a, b) is followed by the face (c, b, .)"""
    nxt = {}
    for fi in faces_of[c]:
        t = F[fi]; k = t.index(c); a, b = t[(k+1)%3], t[(k+2)%3]
        nxt[a] = (fi, b)
    last = faces_of[c][-1]                    # the last face in file order holding c
    t = F[last]; k = t.index(c); a = t[(k+1)%3]
    order, cur = [], t[(k+2)%3]               # start: the face across (c, b) of the last face
    for _ in range(len(faces_of[c])):
        fi, b = nxt[cur]; order.append((fi, cur, b)); cur = b
    return order
def H(c, model):
    order = fan(c); n = len(order)
    A = [0.5*math.sqrt(dot(*(2*[cross(sub(X[a],X[c]), sub(X[b],X[c]))]))) for fi, a, b in order]
    N = [0,0,0]
    for fi, a, b in order:
        e1, e2 = sub(X[a],X[c]), sub(X[b],X[c]); cr = cross(e1, e2); l = math.sqrt(dot(cr,cr))
        w = math.acos(max(-1,min(1,dot(e1,e2)/math.sqrt(dot(e1,e1)*dot(e2,e2)))))/l if model != "formula" else 1.0
        N = [N[i]+w*cr[i] for i in range(3)]
    l = math.sqrt(dot(N,N)); N = [x/l for x in N]
    tot = sum(A); s = 0.0
    for i, (fi, a, b) in enumerate(order):     # step i reaches vertex b on face i
        if model != "meshlab_model":
            w = 0.5*(A[i] + A[(i+1) % n])/tot        # faces on edge (c, b): this one and the next
        else:
            prev = ((1 << 64) - 1) % n if i == 0 else i - 1
            w = 0.5*(A[i] + A[prev])/tot
        e = sub(X[b], X[c]); s += w*2*dot(N, e)/dot(e, e)
    return s
res = {m: [] for m in ("formula", "formula_angle", "meshlab_model")}
for c in range(nv):
    if not interior[c]: continue
    for m in res: res[m].append((H(c, m), -ml[c], c))
def relrms(a, b): return math.sqrt(sum((x-y)**2 for x, y in zip(a, b))/sum(y*y for y in b))
mlv = [r[1] for r in res["formula"]]
for m in res:
    print("%-14s vs MeshLab: relative RMS difference %.3e, max abs %.3e" % (m, relrms([r[0] for r in res[m]], mlv),
          max(abs(r[0]-r[1]) for r in res[m])))
