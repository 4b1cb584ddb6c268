#!/bin/sh
# bench_test.sh: make-level tests of the side-by-side peer timing (make bench-peers,
# scripts/peers/bench_peers.py, docs/peers.md "Side by side in make bench"); "make test"
# runs it through "make bench-peers-test" (after peers-test, which builds the CGAL
# driver).  Each case prints "bench-peers-test: PASS|FAIL|SKIP NAME" and the last line
# counts them; a case whose peers are not installed is SKIP, never a failure.  On the
# perturbed exp graph at about 2e3 vertices, 5 runs (12 s with the peers at a load
# average of 3, 1.9 s with HX_NO_PEERS=1):
#   table      (peers installed) the table has the provenance line, the 13 comparable
#              pairs (PAIRS) with their quantities, status ok (MeshLab: ok or
#              "unreliable": at 2e3 vertices its per-filter time is below the start-up
#              jitter), 5 runs, finite positive times, ratio = peer / ours median
#              (to the printed digits), spreads >= 1, a finite positive cpu_ratio
#              for VTK and MeshLab and "-" for CGAL (whose driver times wall clock)
#   scores     (peers installed) the scores are the harness's: VTK's Gaussian
#              curvature and our angle_defect_barycentric (the same formula) have the
#              same RMS to 1e-9 relative, MeshLab's discrete mean and our cotan_mixed
#              to 1e-3 (single precision), CGAL's jets and ours to 2e-2
#   figure     (peers installed) the PNG and the PDF exist and are not empty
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

# ---- with the peers --------------------------------------------------------------
if sh "$here/setup.sh" --check && [ -x "$pb/cgal_jet" ]; then
    if bp --work "$tmp/w" -o "$tmp/t.tsv" --figure "$tmp/f.png" 2>"$tmp/err"; then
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
    if r["runs"] != "5":
        print("%s: runs %s, not 5" % (name, r["runs"])); sys.exit()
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
        if r["peer"].startswith("cgal"):
            if r["cpu_ratio"] != "-":
                print("%s: cpu_ratio %s, but the CGAL driver times no CPU" % (name, r["cpu_ratio"])); sys.exit()
        elif not (float(r["cpu_ratio"]) > 0 and math.isfinite(float(r["cpu_ratio"]))):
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
    else
        bad table "bench_peers.py failed: $(tail -n 1 "$tmp/err")"
        bad scores "no table"
        bad figure "no table"
    fi
else
    for c in table scores figure; do skp $c "peers not installed or CGAL driver not built in $pb"; done
fi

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
