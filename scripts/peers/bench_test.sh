#!/bin/sh
# bench_test.sh: make-level tests of the side-by-side peer timing (make bench-peers,
# scripts/peers/bench_peers.py, docs/peers.md "Side by side in make bench"); "make test"
# runs it through "make bench-peers-test" (after peers-test, which builds the CGAL
# driver).  Each case prints "bench-peers-test: PASS|FAIL|SKIP NAME" and the last line
# counts them; a case whose peers are not installed is SKIP, never a failure.  On the
# perturbed exp graph at about 2e3 vertices, 5 runs (9.6 s with the peers at a load
# average of 1.5, 1.2 s with HX_NO_PEERS=1):
#   table      (peers installed; --cgal-stride 1: CGAL timed at every vertex) the
#              table has the provenance line, the 13 comparable pairs (PAIRS) with
#              their quantities, status ok (MeshLab: ok or "unreliable": at 2e3
#              vertices its per-filter time is below the start-up jitter), 5 runs,
#              finite positive times, ratio = peer / ours median (to the printed
#              digits), spreads >= 1, a finite positive cpu_ratio for every peer, and
#              peer_timed_vertices = the mesh's vertices
#   scores     (peers installed) the scores are the harness's: VTK's Gaussian
#              curvature and our angle_defect_barycentric (the same formula) have the
#              same RMS to 1e-9 relative, MeshLab's discrete mean and our cotan_mixed
#              to 1e-3 (single precision), CGAL's jets and ours to 2e-2
#   subset     (CGAL built) the driver's timing mode, cgal_jet --subset 7 3: its value
#              file equals the full run's (bit for bit) at vertices 0, 7, 14, ... and
#              is nan elsewhere, and its times have 2 x 3 rows over ceil(nv / 7)
#              vertices; bench_peers.py --peers cgal --cgal-stride 7 gives CGAL rows
#              with peer_timed_vertices = ceil(nv / 7), status ok, a finite RMS and 0
#              non-finite (the mask's vertices outside the subset are not counted)
#   figure     (peers installed) the PNG and the PDF exist and are not empty
#   meshlab_values (peers installed) the six MeshLab quantities bench_peers.py took
#              from its timed runs' layers equal, digit for digit, those of peers.py's
#              single run per quantity (peers.py meshlab --untimed) on the same mesh
#   plan       (always) bin/bench's run plan at a size >= --few-from, at and below
#              --large, with a budget too small for any repeat: 5 runs for each row a
#              target of the performance issue judges (one thread: sample+build, touch,
#              tangent), 5 / 3 below / at --large for issue 7's (taubin), 3 for the
#              rows no target judges (rings, truth, sample+build on all threads), 1 for
#              the estimators' rows no target judges (iccm, all threads)
#   skipped    (always) with HX_NO_PEERS=1, --if-installed prints the one line
#              "bench: peer timing skipped ..." and writes no table
#   missing    (always) with HX_NO_PEERS=1 and no --if-installed: every pair's row
#              has status "missing", "-" for the peer's numbers and the ratio, and our
#              time and RMS filled in
# Usage: scripts/peers/bench_test.sh BIN_DIR PEER_BUILD_DIR   Exit status 1 when a case fails.
set -u
bin=$1
pb=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/hx-bench-peers-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT HUP INT TERM
pass=0 failn=0 skip=0
ok()  { echo "bench-peers-test: PASS $1"; pass=$((pass + 1)); }
bad() { echo "bench-peers-test: FAIL $1: $2" >&2; failn=$((failn + 1)); }
skp() { echo "bench-peers-test: SKIP $1 (${HX_NO_PEERS:+HX_NO_PEERS is set: }$2)"; skip=$((skip + 1)); }
bp() { python3 "$here/bench_peers.py" run --harness "$bin/harness" --bench "$bin/bench" --cgal "$pb/cgal_jet" \
           --surfaces expgraph --vertices 2e3 --runs 5 "$@"; }
nv_of() { sed -n 2p "$1" | cut -d' ' -f1; }

# ---- with the peers --------------------------------------------------------------
if sh "$here/setup.sh" --check && [ -x "$pb/cgal_jet" ]; then
    if bp --cgal-stride 1 --keep --work "$tmp/w" -o "$tmp/t.tsv" --figure "$tmp/f.png" 2>"$tmp/err"; then
        msg=$(python3 - "$tmp/t.tsv" <<'EOF'
import math, sys
lines = open(sys.argv[1]).read().splitlines()
if not lines[0].startswith("# provenance: commit "):
    print("first line is not the provenance line: %r" % lines[0][:80]); sys.exit()
rows = [l.split("\t") for l in lines if not l.startswith("#")]
hdr, rows = rows[0], [dict(zip(rows[0], r)) for r in rows[1:]]
want = {("cgal_jet3", "jet3", "H"), ("cgal_jet3", "jet3", "K"), ("cgal_jet2", "jet2", "H"), ("cgal_jet2", "jet2", "K"),
        ("vtk", "cotan_mixed", "H"), ("vtk", "angle_defect_barycentric", "K"), ("vtk", "angle_defect_mixed", "K"),
        ("meshlab_discrete", "cotan_mixed", "H"), ("meshlab_discrete", "angle_defect_mixed", "K"),
        ("meshlab_taubin", "taubin", "H"), ("meshlab_taubin", "taubin", "K"),
        ("meshlab_quadric", "quadric", "H"), ("meshlab_quadric", "quadric", "K")}
got = {(r["peer"], r["ours"], r["quantity"]) for r in rows}
if got != want or len(rows) != len(want):
    print("pairs differ: extra %s, missing %s" % (sorted(got - want), sorted(want - got))); sys.exit()
for r in rows:
    name = "%s/%s %s" % (r["peer"], r["ours"], r["quantity"])
    ml = r["peer"].startswith("meshlab")
    if r["status"] != "ok" and not (ml and r["status"].startswith("unreliable")):
        print("%s: status %s (%s)" % (name, r["status"], r["notes"])); sys.exit()
    if r["runs"] != ("3" if ml else "5"):   # MeshLab: --meshlab-copies, default 3
        print("%s: runs %s, not %s" % (name, r["runs"], "3" if ml else "5")); sys.exit()
    if r["peer_timed_vertices"] != r["vertices"]:
        print("%s: %s timed vertices of %s" % (name, r["peer_timed_vertices"], r["vertices"])); sys.exit()
    o = float(r["ours_ns_per_vertex"])
    if not (math.isfinite(o) and o > 0 and float(r["ours_spread"]) >= 1):
        print("%s: our time %s, spread %s" % (name, r["ours_ns_per_vertex"], r["ours_spread"])); sys.exit()
    if r["status"] == "ok":
        p, q = float(r["peer_ns_per_vertex"]), float(r["ratio"])
        if not (math.isfinite(p) and p > 0 and math.isfinite(q) and q > 0 and float(r["peer_spread"]) >= 1):
            print("%s: peer time %s, ratio %s, spread %s" % (name, r["peer_ns_per_vertex"], r["ratio"],
                                                           r["peer_spread"])); sys.exit()
        if abs(q - p / o) > 1e-3 * q + 2e-3:
            print("%s: ratio %s is not %g / %g" % (name, r["ratio"], p, o)); sys.exit()
        if not (float(r["cpu_ratio"]) > 0 and math.isfinite(float(r["cpu_ratio"]))):
            print("%s: cpu_ratio %s" % (name, r["cpu_ratio"])); sys.exit()
    elif r["ratio"] != "-":
        print("%s: ratio %s with status %s" % (name, r["ratio"], r["status"])); sys.exit()
print("ok")
EOF
)
        [ "$msg" = ok ] && ok table || bad table "$msg"
        msg=$(python3 - "$tmp/t.tsv" <<'EOF'
import sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines() if not l.startswith("#")]
rows = [dict(zip(rows[0], r)) for r in rows[1:]]
lim = {"vtk": 1e-9, "meshlab_discrete": 1e-3, "cgal_jet2": 2e-2, "cgal_jet3": 2e-2}
n = 0
for r in rows:
    if (r["peer"], r["ours"]) in (("vtk", "angle_defect_barycentric"), ("meshlab_discrete", "cotan_mixed"),
                                  ("cgal_jet2", "jet2"), ("cgal_jet3", "jet3")):
        a, b = float(r["peer_rms"]), float(r["ours_rms"])
        if not abs(a - b) <= lim[r["peer"]] * b:
            print("%s/%s %s: rms %g against %g (limit %g relative)" % (r["peer"], r["ours"], r["quantity"], a, b,
                                                                       lim[r["peer"]])); sys.exit()
        n += 1
print("ok" if n == 6 else "%d rows compared, not 6" % n)
EOF
)
        [ "$msg" = ok ] && ok scores || bad scores "$msg"
        if [ -s "$tmp/f.png" ] && [ -s "$tmp/f.pdf" ]; then ok figure; else bad figure "no f.png or f.pdf"; fi
        w=$tmp/w/expgraph
        if python3 "$here/peers.py" meshlab "$w/mesh.off" "$w/pm.tsv" "$w/pm-t.tsv" --untimed 2>"$tmp/err"; then
            msg=$(python3 - "$w/pm.tsv" "$w/meshlab-1.tsv" "$w/meshlab-2.tsv" <<'EOF'
import sys
def cols(path):
    rows = [l.split("\t") for l in open(path).read().splitlines()]
    return {c: [r[i] for r in rows[1:]] for i, c in enumerate(rows[0])}
ref, got = cols(sys.argv[1]), cols(sys.argv[2])
got.update(cols(sys.argv[3]))
names = [n + "_" + q for n in ("meshlab_discrete", "meshlab_taubin", "meshlab_quadric") for q in ("H", "K")]
for n in names:
    if n not in got or got[n] != ref[n]:
        print("%s differs from peers.py's single run" % n); sys.exit()
print("ok")
EOF
)
        else
            msg="peers.py meshlab failed: $(tail -n 1 "$tmp/err")"
        fi
        [ "$msg" = ok ] && ok meshlab_values || bad meshlab_values "$msg"
    else
        bad table "bench_peers.py failed: $(tail -n 1 "$tmp/err")"
        bad scores "no table"
        bad figure "no table"
        bad meshlab_values "no table"
    fi
else
    for c in table scores figure meshlab_values; do skp $c "peers not installed or CGAL driver not built in $pb"; done
fi

# ---- CGAL's timing mode on a subset --------------------------------------------------
if [ -x "$pb/cgal_jet" ] && [ -z "${HX_NO_PEERS:-}" ]; then
    h=$(python3 -c 'import math; print("%.8g" % math.sqrt(12 / 2e3))')
    "$bin/harness" export --surface expgraph --sampler grid --h "$h" --rho 0.3 --seed 1 --format off \
        -o "$tmp/s.off" 2>/dev/null
    if "$pb/cgal_jet" "$tmp/s.off" "$tmp/full.tsv" "$tmp/full-t.tsv" &&
       "$pb/cgal_jet" "$tmp/s.off" "$tmp/sub.tsv" "$tmp/sub-t.tsv" --subset 7 3; then
        msg=$(python3 - "$tmp/full.tsv" "$tmp/sub.tsv" "$tmp/sub-t.tsv" "$(nv_of "$tmp/s.off")" <<'EOF'
import sys
full, sub = open(sys.argv[1]).read().splitlines(), open(sys.argv[2]).read().splitlines()
nv, ns = int(sys.argv[4]), (int(sys.argv[4]) + 6) // 7
if len(full) != nv + 1 or len(sub) != nv + 1 or full[0] != sub[0]:
    print("%d and %d lines for %d vertices" % (len(full), len(sub), nv)); sys.exit()
for i in range(nv):
    a, b = full[i + 1], sub[i + 1]
    if i % 7 == 0 and a != b:
        print("vertex %d differs from the full run: %s | %s" % (i, a[:60], b[:60])); sys.exit()
    if i % 7 and any(w != "nan" for w in b.split("\t")[1:]):
        print("vertex %d outside the subset has values: %s" % (i, b[:60])); sys.exit()
t = [l.split("\t") for l in open(sys.argv[3]).read().splitlines()]
if t[0] != ["name", "run", "seconds", "cpu_seconds", "vertices", "stride"] or len(t) != 7:
    print("times: header %s, %d rows" % (t[0], len(t) - 1)); sys.exit()
for w in t[1:]:
    if w[4] != str(ns) or w[5] != "7" or not (float(w[2]) > 0 and float(w[3]) > 0):
        print("times row %s (want %d vertices, stride 7)" % (w, ns)); sys.exit()
print("ok")
EOF
)
    else
        msg="cgal_jet failed"
    fi
    if [ "$msg" = ok ] && bp --peers cgal --cgal-stride 7 --work "$tmp/c" -o "$tmp/c.tsv" 2>"$tmp/err"; then
        msg=$(python3 - "$tmp/c.tsv" <<'EOF'
import math, sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines() if not l.startswith("#")]
rows = [dict(zip(rows[0], r)) for r in rows[1:]]
if len(rows) != 4:
    print("%d rows, not 4" % len(rows)); sys.exit()
for r in rows:
    ns = (int(r["vertices"]) + 6) // 7
    if r["status"] != "ok" or r["peer_timed_vertices"] != str(ns) or r["peer_nonfinite"] != "0" or \
       not (math.isfinite(float(r["peer_rms"])) and float(r["peer_rms"]) > 0 and float(r["ratio"]) > 0):
        print("%s %s: status %s, %s timed vertices (want %d), rms %s, %s non-finite" % (
            r["peer"], r["quantity"], r["status"], r["peer_timed_vertices"], ns, r["peer_rms"],
            r["peer_nonfinite"])); sys.exit()
print("ok")
EOF
)
    elif [ "$msg" = ok ]; then
        msg="bench_peers.py --cgal-stride 7 failed: $(tail -n 1 "$tmp/err")"
    fi
    [ "$msg" = ok ] && ok subset || bad subset "$msg"
else
    skp subset "CGAL driver not built in $pb"
fi

# ---- bin/bench's run plan (no peers needed) -------------------------------------------
# At a size >= --few-from with a budget too small for any repeat: every row a target of
# the performance issue judges keeps 5 runs (one thread: sample+build, touch, tangent),
# a row of issue 7's targets alone (taubin) 5 below --large and 3 from there on, the
# estimators' rows no target judges (iccm, every all-threads row) as many as fit the
# budget, so 1, the others no target judges 3 (rings, truth, sample+build on all
# threads) (scripts/bench_main.c, the R rules).  Once at --large (taubin/1=3), once
# below it (taubin/1=5).
plan_ok=1
for large in 2e4 1e9; do
    if [ "$large" = 2e4 ]; then tau=3; else tau=5; fi
    if "$bin/bench" --sizes 2e4 --large $large --few-from 2e4 --repeats-small 5 --budget 1e-9 --threads 2 --no-samplers \
           --only sample+build,rings,truth,touch,tangent,taubin,iccm -o "$tmp/plan.tsv" >/dev/null 2>"$tmp/err"; then
        got=$(awk -F'\t' '!/^#/ && NR > 1 && $1 != "estimator" {printf "%s/%s=%s ", $1, $5, $6}' "$tmp/plan.tsv")
        want="sample+build/1=5 sample+build/2=3 rings/1=3 truth/2=3 touch/1=5 touch/2=1 iccm/1=1 iccm/2=1 tangent/1=5 tangent/2=1 taubin/1=$tau taubin/2=1 "
        sorted() { printf '%s\n' $1 | sort | tr '\n' ' '; }
        if [ "$(sorted "$got")" != "$(sorted "$want")" ]; then
            plan_ok=0
            bad plan "--large $large: runs $(sorted "$got"), want $(sorted "$want")"
        fi
    else
        plan_ok=0
        bad plan "bench --large $large failed: $(tail -n 1 "$tmp/err")"
    fi
done
[ $plan_ok = 1 ] && ok plan

# ---- without them ------------------------------------------------------------------
out=$(HX_NO_PEERS=1 bp --if-installed --work "$tmp/n" -o "$tmp/n.tsv" 2>&1)
if [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] && printf '%s' "$out" | grep -q '^bench: peer timing skipped (not installed: ' &&
   [ ! -e "$tmp/n.tsv" ]; then ok skipped; else bad skipped "output '$out', table $(ls "$tmp"/n.tsv 2>&1)"; fi
if HX_NO_PEERS=1 bp --work "$tmp/m" -o "$tmp/m.tsv" 2>"$tmp/err"; then
    msg=$(python3 - "$tmp/m.tsv" <<'EOF'
import math, sys
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines() if not l.startswith("#")]
rows = [dict(zip(rows[0], r)) for r in rows[1:]]
if len(rows) != 13:
    print("%d rows, not 13" % len(rows)); sys.exit()
for r in rows:
    if r["status"] != "missing" or r["ratio"] != "-" or r["peer_ns_per_vertex"] != "-" or r["peer_rms"] != "-":
        print("%s/%s: status %s ratio %s peer %s" % (r["peer"], r["ours"], r["status"], r["ratio"],
                                                    r["peer_ns_per_vertex"])); sys.exit()
    if not (float(r["ours_ns_per_vertex"]) > 0 and math.isfinite(float(r["ours_rms"]))):
        print("%s/%s: ours %s %s" % (r["peer"], r["ours"], r["ours_ns_per_vertex"], r["ours_rms"])); sys.exit()
print("ok")
EOF
)
    [ "$msg" = ok ] && ok missing || bad missing "$msg"
else
    bad missing "bench_peers.py failed: $(tail -n 1 "$tmp/err")"
fi

echo "bench-peers-test: $pass passed, $failn failed, $skip skipped"
[ "$failn" -eq 0 ]
