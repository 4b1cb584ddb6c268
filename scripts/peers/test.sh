#!/bin/sh
# test.sh: make-level tests of the peers (scripts/peers/, docs/peers.md); "make test"
# runs it through "make peers-test".  Each case prints "peers-test: PASS|FAIL|SKIP NAME"
# and the last line counts them; a case whose peer is not installed is SKIP, never
# a failure.
#   status      (always) fake CGAL drivers that crash, print garbage or write the
#               wrong vertex count, and a missing one: peers.py writes a row with that
#               status and no numbers for each, and completes the table
#   scored      (needs "harness eval --values") a fake peer that writes the exact
#               truth is scored with rms 0
#   meshlab_mean   our cotan_mixed H against MeshLab's discrete mean curvature on the
#               Table 1 torus: relative RMS difference < 1e-3 (MeshLab is single precision)
#   meshlab_taubin our taubin H against MeshLab's Taubin approximation, Table 1 torus: < 0.5%
#               (both from "peers.py meshlab", as the peer rows get them)
#   meshlab_layers the ten quantities of peers.py's one layered meshlabserver run equal
#               ten single-filter runs bit for bit (Delaunay exp graph, 1200 vertices)
#   cgal_torus  our jet2 and jet3 H, K against CGAL's jets, Table 1 torus: < 2%
#   cgal_fine   the same on the finest exp-graph mesh of tensor-convergence.exp
#               (h = 0.016, rho = 0.3, seed 1): < 1%
#   vtk_gauss   VTK's Gaussian curvature against our angle_defect_barycentric on the
#               Table 1 torus: < 1e-9 (the same formula; skipped while the estimator
#               does not exist)
#   pooled      (always) a fake peer with a seed-dependent error on a 2-seed study:
#               the "seed all" rows pool the seeds (measured = the sum, rms^2 the
#               measured-weighted mean of the seeds' rms^2, max the larger max,
#               seconds the mean)
#   summary     (always) small tables: peer curves "vtk" and "meshlab_discrete" pair
#               with our cotan_mixed, status ok, the right RMS ratio, a curve whose
#               finest size was skipped compared at the sizes it has, our order fitted
#               on the same sizes, the skipped size in "note"
#   signals     (always; the Xvfb part when xvfb is installed) SIGTERM / SIGINT to
#               peers.py run while a fake peer hangs: exit 128 + signal, no child left
#               (pgrep on a unique name; Xvfb's pid), no temporary, no table written
#   taubin_fan  (our part always) our taubin@normal_area on the one-vertex fans of
#               scripts/peers/taubin_fan.py equals Taubin's formula by hand (1e-9);
#               with MeshLab: its Taubin H equals the shifted-weight variant (1e-5,
#               single precision) and is over 1% off the formula (docs/peers.md)
# HX_NO_PEERS=1 makes every peer look missing (the cases that need one are SKIP).
# Usage: scripts/peers/test.sh BIN_DIR PEER_BUILD_DIR    Exit status 1 when a case fails.
set -u
bin=${1:-bin}
pb=${2:-build/peers}
here=$(cd "$(dirname "$0")" && pwd)
harness=$(cd "$bin" && pwd)/harness
mkdir -p "$pb"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/hx-peers-test.XXXXXX")
[ -n "${KEEP:-}" ] || trap 'rm -rf "$tmp"' EXIT HUP INT TERM
pass=0 failn=0 skip=0
ok()   { echo "peers-test: PASS $1"; pass=$((pass + 1)); }
bad()  { echo "peers-test: FAIL $1: $2" >&2; failn=$((failn + 1)); }
skp()  { echo "peers-test: SKIP $1 (${HX_NO_PEERS:+HX_NO_PEERS is set: }$2)"; skip=$((skip + 1)); }
# the fake drivers are not peers: their cases run with HX_NO_PEERS too
py="env -u HX_NO_PEERS python3 $here/peers.py"

# ---- status: fake peers -------------------------------------------------------
cat > "$tmp/tiny.exp" <<'EOF'
surface    = torus
grid       = 9x9
estimators = taubin
quantities = H K
EOF
fake() {   # fake NAME BODY: an executable "cgal driver" (args IN.off OUT.tsv TIMES.tsv)
    printf '#!/bin/sh\n%s\n' "$2" > "$tmp/$1"
    chmod +x "$tmp/$1"
}
fake crash 'kill -SEGV $$'
fake garbage '{ printf "vertex\tcgal_jet2_H\n"; i=0; while [ $i -lt 81 ]; do printf "%d\tx\n" $i; i=$((i + 1)); done; } > "$2"; printf "name\tseconds\tvertices\n" > "$3"'
fake short 'printf "vertex\tcgal_jet2_H\tcgal_jet3_H\n0\t1\t1\n" > "$2"; printf "name\tseconds\tvertices\n" > "$3"'
status_case() {   # status_case PROGRAM EXPECTED
    rm -f "$tmp/out/peers-tiny.tsv"
    $py run --harness "$harness" --work "$tmp/w" --out "$tmp/out" --peers cgal --cgal "$1" "$tmp/tiny.exp" \
        2>"$tmp/err" || { bad status "peers.py failed with $1: $(tail -n 1 "$tmp/err")"; return; }
    f="$tmp/out/peers-tiny.tsv"
    # 2 labels (cgal_jet2, cgal_jet3) x 2 quantities, each with the status and "-" for rms
    n=$(awk -F'\t' -v want="$2" '/^# provenance: commit / { prov++; next } !hd++ { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $c["status"] == want && $c["rms"] == "-" && $c["seconds"] == "-" && $c["surface"] == "torus" { n++ }
        END { print n + 0 }' "$f")
    [ "$n" = 4 ] || { bad status "$1: expected 4 rows '$2' without numbers, got $n"; cat "$f" >&2; return; }
    echo ok
}
r1=$(status_case "$tmp/crash" crashed) && r2=$(status_case "$tmp/garbage" garbage) &&
    r3=$(status_case "$tmp/short" "wrong vertex count") && r4=$(status_case "$tmp/none" missing) &&
    [ "$r1$r2$r3$r4" = okokokok ] && ok status || [ $failn -gt 0 ] || bad status "$r1 $r2 $r3 $r4"

# ---- scored: a fake peer writing the exact truth gets rms 0 ------------------------
if "$harness" eval --help 2>&1 | grep -q -- '--values'; then
    cat > "$tmp/truth.py" <<EOF
import sys
sys.path.insert(0, "$here")
import peers
off, out, tim = sys.argv[1:4]
v, _ = peers.read_ply(off[:-4] + ".ply")
with open(out, "w") as f:
    f.write("vertex\tcgal_jet2_H\tcgal_jet2_K\tcgal_jet3_H\tcgal_jet3_K\n")
    for i, (h, k) in enumerate(zip(v["H"], v["K"])):
        f.write("%d\t%r\t%r\t%r\t%r\n" % (i, h, k, h, k))
open(tim, "w").write("name\tseconds\tvertices\ncgal_jet2\t1\t81\ncgal_jet3\t1\t81\n")
EOF
    fake truth "exec python3 '$tmp/truth.py' \"\$@\""
    if $py run --harness "$harness" --work "$tmp/w" --out "$tmp/out" --peers cgal --cgal "$tmp/truth" \
           "$tmp/tiny.exp" 2>"$tmp/err"; then
        n=$(awk -F'\t' '/^# provenance: commit / { prov++; next } !hd++ { for (i = 1; i <= NF; i++) c[$i] = i; next }
            $c["status"] == "ok" && $c["rms"] + 0 == 0 && $c["measured"] == 81 && $c["seconds"] + 0 == 1 { n++ }
            END { print (prov == 1 ? n + 0 : "no provenance line") }' "$tmp/out/peers-tiny.tsv")
        [ "$n" = 4 ] && ok scored || { bad scored "expected a provenance line and 4 ok rows with rms 0, got $n"; cat "$tmp/out/peers-tiny.tsv" >&2; }
    else
        bad scored "$(tail -n 1 "$tmp/err")"
    fi
else
    skp scored "harness eval has no --values yet"
fi

# ---- agreement with the same algorithms ------------------------------------------
"$harness" export --surface torus --grid 63x63 --quiet -o "$tmp/t.ply" || bad export "torus"
python3 -c "import sys; sys.path.insert(0, '$here'); import peers; v, f = peers.read_ply('$tmp/t.ply'); peers.write_off('$tmp/t.off', v, f)"
ours() {   # ours MESH.ply SPECS OUT.tsv
    "$harness" eval --mesh "$1" --estimators "$2" --quiet -o "$3.ply" --tsv "$3"
}
below() {   # below NAME A.tsv COLA B.tsv COLB MASK.ply LIMIT
    r=$($py compare "$2" "$3" "$4" "$5" "$6") || { bad "$1" "compare failed"; return 1; }
    set -- "$1" "$r" "$7"
    rel=${2%% *}
    awk -v r="$rel" -v l="$3" 'BEGIN { exit !(r == r + 0 && r < l) }' ||
        { bad "$1" "relative RMS difference $rel (compared, non-finite: ${2#* }) not below $3"; return 1; }
    echo "peers-test:      $1: relative RMS difference $rel < $3 (${2#* })"
}
[ -n "${HX_NO_PEERS:-}" ] || ours "$tmp/t.ply" cotan_mixed,taubin,jet2,jet3 "$tmp/ours.tsv" || bad ours "eval on the torus"

have_ml=0
[ -z "${HX_NO_PEERS:-}" ] && command -v meshlabserver >/dev/null 2>&1 &&
    { [ -n "${DISPLAY:-}" ] || command -v Xvfb >/dev/null 2>&1; } && have_ml=1
# MeshLab as the peer rows get it: "peers.py meshlab" (all ten quantities in one
# meshlabserver run, one layer each; its own Xvfb when DISPLAY is not set)
run_ml() {   # run_ml IN.off OUT.tsv
    $py meshlab "$1" "$2" "$2.times" --untimed >"$tmp/ml.log" 2>&1
}
if [ $have_ml = 1 ]; then
    if run_ml "$tmp/t.off" "$tmp/ml.tsv"; then
        below meshlab_mean "$tmp/ours.tsv" cotan_mixed_H "$tmp/ml.tsv" meshlab_discrete_H "$tmp/t.ply" 1e-3 && ok meshlab_mean
        below meshlab_taubin "$tmp/ours.tsv" taubin_H "$tmp/ml.tsv" meshlab_taubin_H "$tmp/t.ply" 5e-3 && ok meshlab_taubin
    else
        bad meshlab_mean "peers.py meshlab failed: $(tail -n 1 "$tmp/ml.log")"
        bad meshlab_taubin "peers.py meshlab failed"
    fi
    # meshlab_layers: the ten quantities of the one layered run equal ten runs of one
    # filter each, bit for bit, on an irregular mesh with a boundary (Delaunay exp graph)
    "$harness" export --surface expgraph --sampler delaunay --h 0.1 --seed 1 --quiet -o "$tmp/d.ply"
    python3 -c "import sys; sys.path.insert(0, '$here'); import peers; v, f = peers.read_ply('$tmp/d.ply'); peers.write_off('$tmp/d.off', v, f)"
    mkdir -p "$tmp/lay"
    if r=$(env -u HX_NO_PEERS python3 - "$here" "$tmp/d.off" "$tmp/lay" 2>"$tmp/lay.err" <<'EOF2'
import sys
sys.path.insert(0, sys.argv[1])
import peers
off, work = sys.argv[2:4]
peers.install_handlers()
peers.start_xvfb()
with open(off) as f:
    f.readline()
    nv = int(f.readline().split()[0])
    pts = [tuple(float(t) for t in f.readline().split()) for _ in range(nv)]
cols = peers.meshlab_values(off, nv, pts, work)
differ = runs = 0
for label, tmpl, method, qs in peers.MESHLAB_RUNS:
    for qn, qt in qs:
        mlx, out = work + "/single.mlx", [work + "/single.ply"]
        peers.meshlab_write_script(mlx, [peers.meshlab_filter(tmpl, method, qt)])
        peers.meshlab_server(off, out, mlx, "meshlabserver")
        _, q = peers.meshlab_read(out[0], nv)
        differ += sum(a != b for a, b in zip(q, cols[(label, qn)]))
        runs += 1
print("%d %d %d" % (differ, runs, nv))
EOF2
    ); then
        set -- $r
        [ "$1" = 0 ] && [ "$2" = 10 ] && ok meshlab_layers ||
            bad meshlab_layers "$1 values differ between the layered run and $2 single runs ($3 vertices)"
        [ "$1" = 0 ] && echo "peers-test:      meshlab_layers: 10 quantities x $3 vertices equal to single-filter runs"
    else
        bad meshlab_layers "$(tail -n 1 "$tmp/lay.err")"
    fi
else
    skp meshlab_mean "meshlab or xvfb not installed"
    skp meshlab_taubin "meshlab or xvfb not installed"
    skp meshlab_layers "meshlab or xvfb not installed"
fi

if [ -z "${HX_NO_PEERS:-}" ] && [ -f /usr/include/CGAL/Monge_via_jet_fitting.h ] && [ -d /usr/include/eigen3 ] &&
   command -v "${CXX:-g++}" >/dev/null 2>&1; then
    cg="$pb/cgal_jet"
    if [ ! -x "$cg" ] || [ "$here/cgal_jet.cpp" -nt "$cg" ]; then
        echo "peers-test: building $cg (CGAL headers: about a minute, once)"
        "${CXX:-g++}" -std=c++17 -O2 -DCGAL_EIGEN3_ENABLED -I/usr/include/eigen3 "$here/cgal_jet.cpp" -o "$cg" ||
            bad cgal "the CGAL driver does not compile"
    fi
    if "$cg" "$tmp/t.off" "$tmp/cg.tsv" "$tmp/cgt.tsv"; then
        good=1
        for q in H K; do for d in 2 3; do
            below "cgal_torus jet$d $q" "$tmp/ours.tsv" jet${d}_$q "$tmp/cg.tsv" cgal_jet${d}_$q "$tmp/t.ply" 0.02 || good=0
        done; done
        [ $good = 1 ] && ok cgal_torus
    else bad cgal_torus "cgal_jet failed"; fi
    "$harness" export --surface expgraph --h 0.016 --rho 0.3 --seed 1 --quiet -o "$tmp/e.ply"
    python3 -c "import sys; sys.path.insert(0, '$here'); import peers; v, f = peers.read_ply('$tmp/e.ply'); peers.write_off('$tmp/e.off', v, f)"
    ours "$tmp/e.ply" jet2,jet3 "$tmp/oe.tsv" || bad ours "eval on the exp graph"
    if "$cg" "$tmp/e.off" "$tmp/ce.tsv" "$tmp/cet.tsv"; then
        good=1
        for q in H K; do for d in 2 3; do
            below "cgal_fine jet$d $q" "$tmp/oe.tsv" jet${d}_$q "$tmp/ce.tsv" cgal_jet${d}_$q "$tmp/e.ply" 0.01 || good=0
        done; done
        [ $good = 1 ] && ok cgal_fine
    else bad cgal_fine "cgal_jet failed"; fi
else
    skp cgal_torus "libcgal-dev, libeigen3-dev or g++ not installed"
    skp cgal_fine "libcgal-dev, libeigen3-dev or g++ not installed"
fi

if [ -z "${HX_NO_PEERS:-}" ] && { /usr/bin/python3 -c 'import vtk' 2>/dev/null || python3 -c 'import vtk' 2>/dev/null; }; then
    if "$harness" list estimators 2>/dev/null | grep -q '^ *angle_defect_barycentric '; then
        vpy=/usr/bin/python3; $vpy -c 'import vtk' 2>/dev/null || vpy=python3
        ours "$tmp/t.ply" angle_defect_barycentric "$tmp/ob.tsv" &&
        $vpy "$here/vtk_curv.py" "$tmp/t.off" "$tmp/vt.tsv" "$tmp/vtt.tsv" &&
        below vtk_gauss "$tmp/ob.tsv" angle_defect_barycentric_K "$tmp/vt.tsv" vtk_K "$tmp/t.ply" 1e-9 && ok vtk_gauss
    else
        skp vtk_gauss "no estimator angle_defect_barycentric in this build"
    fi
else
    skp vtk_gauss "python3-vtk9 not installed"
fi

# ---- pooled: "seed all" rows pool the seeds' vertices --------------------------------
cat > "$tmp/two.exp" <<'EOF'
surface    = torus
sampler    = delaunay
h          = 0.4
seeds      = 1 2
estimators = taubin
quantities = H
EOF
cat > "$tmp/offset.py" <<EOF
import sys
sys.path.insert(0, "$here")
import peers
off, out, tim = sys.argv[1:4]
v, _ = peers.read_ply(off[:-4] + ".ply")
with open(out, "w") as f:
    f.write("vertex\tcgal_jet2_H\tcgal_jet3_H\n")
    for i, (h, x) in enumerate(zip(v["H"], v["x"])):   # errors x and x^2: they differ per seed
        f.write("%d\t%r\t%r\n" % (i, h + x, h + x * x))
open(tim, "w").write("name\tseconds\tvertices\ncgal_jet2\t1\t1\ncgal_jet3\t3\t1\n")
EOF
fake offset "exec python3 '$tmp/offset.py' \"\$@\""
if $py run --harness "$harness" --work "$tmp/w2" --out "$tmp/out" --peers cgal --cgal "$tmp/offset" \
       "$tmp/two.exp" 2>"$tmp/err"; then
    r=$(awk -F'\t' '/^# provenance: commit / { prov++; next } !hd++ { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { e = $c["estimator"] }
        $c["seed"] != "all" { n[e] += $c["measured"]; s[e] += $c["measured"] * $c["rms"]^2
                              if ($c["max"] + 0 > m[e] + 0) m[e] = $c["max"]; t[e] += $c["seconds"] / 2; next }
        { pn[e] = $c["measured"]; ps[e] = $c["rms"]^2; pm[e] = $c["max"]; pt[e] = $c["seconds"]; st[e] = $c["status"] }
        END { ok = 0
              for (e in n) { d = ps[e] / (s[e] / n[e]) - 1
                  if (st[e] == "ok" && pn[e] == n[e] && d < 1e-5 && d > -1e-5 && pm[e] == m[e] && pt[e] == t[e] && n[e] > 0) ok++ }
              print ok }' "$tmp/out/peers-two.tsv")
    [ "$r" = 2 ] && ok pooled || { bad pooled "pooled rows do not pool the seeds ($r of 2)"; cat "$tmp/out/peers-two.tsv" >&2; }
else
    bad pooled "$(tail -n 1 "$tmp/err")"
fi

# ---- summary: each peer curve next to our closest method ---------------------------
# Small tables: our cotan_mixed on a 2-seed, 4-size study ("harness run"), and a peer
# table made from it: "vtk" with twice our errors, "meshlab_discrete" with our errors
# and its finest size "skipped" (as MeshLab above --meshlab-max-vertices).  Both must
# pair with cotan_mixed (the closest method for H), status ok; vtk's RMS ratio 2;
# meshlab_discrete compared at its finest size, with our order fitted on the same
# sizes (so equal to the peer's), and a note naming the skipped size.
cat > "$tmp/sum.exp" <<'EOF2'
surface    = expgraph
h          = 0.2 0.1 0.05 0.025
rho        = 0.3
seeds      = 1 2
estimators = cotan_mixed
quantities = H
EOF2
mkdir -p "$tmp/sumres"
if "$harness" run "$tmp/sum.exp" --quiet -o "$tmp/sumres/sum.tsv" 2>"$tmp/err"; then
    awk -F'\t' 'BEGIN { OFS = "\t" }
        NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print $0, "status"; next }
        /^#/ { next }
        { r = $0; $c["estimator"] = "vtk"; $c["normals"] = "faces"
          $c["rms"] = 2 * $c["rms"]; $c["median"] = 2 * $c["median"]; print $0, "ok"
          $0 = r; $c["estimator"] = "meshlab_discrete"; $c["normals"] = "faces"
          if ($c["h"] + 0 < 0.03) { for (i = 1; i <= NF; i++) if (i != c["estimator"] && i != c["normals"] &&
              i != c["quantity"] && i != c["surface"] && i != c["rho"] && i != c["h"] && i != c["seed"] &&
              i != c["sampler"] && i != c["noise"] && i != c["sigma"] && i != c["noise_power"]) $i = "-"
              print $0, "skipped" }
          else print $0, "ok" }' "$tmp/sumres/sum.tsv" > "$tmp/sumres/peers-sum.tsv"
    if $py summary --harness "$harness" --results "$tmp/sumres" -o "$tmp/sumres/peer-summary.tsv" sum 2>"$tmp/err"; then
        r=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
            { p = $c["peer"]; n++ }
            p == "vtk" && $c["ours"] == "cotan_mixed" && $c["status"] == "ok" && $c["rms_ratio"] + 0 == 2 &&
                $c["h_finest"] + 0 == 0.025 && $c["seed"] == "all" && $c["peer_order_rms"] == $c["ours_order_rms"] &&
                $c["peer_order_rms"] != "-" { good++ }
            p == "meshlab_discrete" && $c["ours"] == "cotan_mixed" && $c["status"] == "ok" && $c["rms_ratio"] + 0 == 1 &&
                $c["h_finest"] + 0 == 0.05 && $c["peer_order_rms"] == $c["ours_order_rms"] && $c["peer_order_rms"] != "-" &&
                $c["note"] == "skipped at h = 0.025" { good++ }
            END { print good + 0, n + 0 }' "$tmp/sumres/peer-summary.tsv")
        [ "$r" = "2 2" ] && ok summary ||
            { bad summary "expected 2 matching rows of 2, got $r"; cat "$tmp/sumres/peer-summary.tsv" >&2; }
    else
        bad summary "peers.py summary: $(tail -n 1 "$tmp/err")"
    fi
else
    bad summary "harness run: $(tail -n 1 "$tmp/err")"
fi

# ---- signals: SIGTERM / SIGINT stop every child, leave no temporary or partial table --
# A fake peer hangs on the second mesh of a two-mesh study, with a uniquely named
# child (a copy of sleep); when its marker file appears, peers.py gets the signal.
# Then: exit status 128 + signal, no process of the fake peer alive (pgrep), no
# *.tmp* file in the work or output directory, and the table of an earlier run
# byte-identical (the interrupted run wrote nothing over it).  With Xvfb installed
# the same runs through a fake meshlabserver: the Xvfb server peers.py started is
# gone too.
cat > "$tmp/two-mesh.exp" <<'EOF2'
surface    = torus
grid       = 9x9 11x11
estimators = taubin
quantities = H
EOF2
slow="hxpeerslow$$"
cp "$(command -v sleep)" "$tmp/$slow"
# the fake driver: the first mesh gets the exact truth (truth.py, above), the second hangs
cat > "$tmp/hang" <<EOF2
#!/bin/sh
case "\$1" in *m000*) exec python3 '$tmp/hang-truth.py' "\$@" ;; esac
'$tmp/$slow' 1000 &
: > '$tmp/marker'
wait
EOF2
cat > "$tmp/hang-truth.py" <<EOF2
import sys
sys.path.insert(0, "$here")
import peers
off, out, tim = sys.argv[1:4]
v, _ = peers.read_ply(off[:-4] + ".ply")
with open(out, "w") as f:
    f.write("vertex\tcgal_jet2_H\tcgal_jet3_H\n")
    for i, h in enumerate(v["H"]):
        f.write("%d\t%r\t%r\n" % (i, h, h))
open(tim, "w").write("name\tseconds\tvertices\n")
EOF2
chmod +x "$tmp/hang"
# a fake meshlabserver: hangs at once (peers.py meshlab runs it under the Xvfb peers.py started)
cat > "$tmp/fake-meshlabserver" <<EOF2
#!/bin/sh
'$tmp/$slow' 1000 &
: > '$tmp/marker'
wait
EOF2
chmod +x "$tmp/fake-meshlabserver"
sig_case() {   # sig_case NAME SIGNUM PEER ENV...: prints "ok" or the failure
    name=$1 sg=$2 peer=$3; shift 3
    rm -rf "$tmp/ws" "$tmp/os" "$tmp/marker"
    mkdir -p "$tmp/os"
    printf 'an earlier, complete table\n' > "$tmp/os/peers-two-mesh.tsv"
    cp "$tmp/os/peers-two-mesh.tsv" "$tmp/earlier.tsv"
    env -u HX_NO_PEERS "$@" python3 "$here/peers.py" run --harness "$harness" --work "$tmp/ws" --out "$tmp/os" \
        --peers "$peer" --cgal "$tmp/hang" "$tmp/two-mesh.exp" 2>"$tmp/sig.err" &
    pid=$!
    n=0
    while [ ! -e "$tmp/marker" ] && [ $n -lt 600 ]; do sleep 0.1; n=$((n + 1)); done
    [ -e "$tmp/marker" ] || { kill -KILL $pid; echo "$name: the fake peer never started"; return; }
    kill -$sg $pid
    wait $pid
    rc=$?
    want=$((128 + sg))
    [ $rc = $want ] || { echo "$name: exit status $rc, not $want ($(tail -n 1 "$tmp/sig.err"))"; return; }
    left=$(pgrep -f "$tmp/$slow" | tr '\n' ' ')
    [ -z "$left" ] || { kill -KILL $left; echo "$name: processes left running: $left"; return; }
    tmps=$(find "$tmp/ws" "$tmp/os" -name '*.tmp*' | head -n 3)
    [ -z "$tmps" ] || { echo "$name: temporaries left: $tmps"; return; }
    cmp -s "$tmp/os/peers-two-mesh.tsv" "$tmp/earlier.tsv" || { echo "$name: the earlier table was changed"; return; }
    xp=$(sed -n 's/^peers: Xvfb :[0-9]* (pid \([0-9]*\)).*/\1/p' "$tmp/sig.err")
    if [ -n "$xp" ]; then
        n=0   # Xvfb was killed and reaped by peers.py; give the kernel a moment
        while kill -0 "$xp" 2>/dev/null && [ $n -lt 20 ]; do sleep 0.1; n=$((n + 1)); done
        kill -0 "$xp" 2>/dev/null && { echo "$name: Xvfb (pid $xp) left running"; return; }
    fi
    echo ok
}
r1=$(sig_case "SIGTERM, fake CGAL" 15 cgal)
r2=ok
have_xvfb=0
[ -z "${HX_NO_PEERS:-}" ] && command -v Xvfb >/dev/null 2>&1 && have_xvfb=1
if [ $have_xvfb = 1 ]; then
    r2=$(sig_case "SIGINT, fake meshlabserver under Xvfb" 2 meshlab -u DISPLAY MESHLABSERVER="$tmp/fake-meshlabserver")
    grep -q '^peers: Xvfb' "$tmp/sig.err" || r2="SIGINT case: peers.py started no Xvfb ($(tail -n 1 "$tmp/sig.err"))"
fi
if [ "$r1" = ok ] && [ "$r2" = ok ]; then
    ok signals
    [ $have_xvfb = 1 ] || echo "peers-test:      (signals: the Xvfb part skipped: ${HX_NO_PEERS:+HX_NO_PEERS is set: }xvfb not installed)"
else
    bad signals "$([ "$r1" = ok ] || echo "$r1") $([ "$r2" = ok ] || echo "$r2")"
fi

# ---- taubin_fan: the minimal mesh of the MeshLab Taubin disagreement ---------------
fan_ok=1
for n in 4 5 6; do
    python3 "$here/taubin_fan.py" $n 7 "$tmp/fan$n.off" > "$tmp/fan$n.txt" || { bad taubin_fan "taubin_fan.py $n"; fan_ok=0; continue; }
    "$harness" eval --mesh "$tmp/fan$n.off" --estimators taubin@normal_area --quiet --tsv "$tmp/fo$n.tsv" ||
        { bad taubin_fan "eval on fan $n"; fan_ok=0; continue; }
    ours=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i } NR == 2 { print $c["taubin_normal_area_H"] }' "$tmp/fo$n.tsv")
    form=$(awk '$1 == "formula_area" { print $2 }' "$tmp/fan$n.txt")
    # our sign convention: positive where the surface bends away from n (here it bends toward n)
    awk -v a="$ours" -v b="$form" 'BEGIN { d = a + b; exit !(d < 1e-9 && d > -1e-9) }' ||
        { bad taubin_fan "fan $n: our taubin H $ours, Taubin's formula by hand -$form"; fan_ok=0; continue; }
    echo "peers-test:      taubin_fan $n neighbours: our taubin H $ours = -(formula $form)"
    if [ $have_ml = 1 ]; then
        run_ml "$tmp/fan$n.off" "$tmp/fm$n.tsv" ||
            { bad taubin_fan "peers.py meshlab on fan $n: $(tail -n 1 "$tmp/ml.log")"; fan_ok=0; continue; }
        ml=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i } NR == 2 { print $c["meshlab_taubin_H"] }' "$tmp/fm$n.tsv")
        shf=$(awk '$1 == "shifted_angle" { print $2 }' "$tmp/fan$n.txt")
        # MeshLab's sign is ours: -ml matches the shifted weights, and is over 1% off the formula
        awk -v m="$ml" -v s="$shf" -v f="$form" 'BEGIN { d = (-m - s) / s; e = (-m - f) / f
            exit !(d < 1e-5 && d > -1e-5 && (e > 0.01 || e < -0.01)) }' ||
            { bad taubin_fan "fan $n: MeshLab $ml, shifted weights -$shf, formula -$form"; fan_ok=0; continue; }
        echo "peers-test:      taubin_fan $n neighbours: MeshLab H $ml = -(shifted weights $shf); formula $form"
    fi
done
if [ $fan_ok = 1 ]; then
    ok taubin_fan
    [ $have_ml = 1 ] || echo "peers-test:      (taubin_fan: MeshLab's part skipped: meshlab or xvfb not installed)"
fi

echo "peers-test: $pass passed, $failn failed, $skip skipped"
[ $failn -eq 0 ]
