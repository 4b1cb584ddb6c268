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
    n=$(awk -F'\t' -v want="$2" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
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
        n=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
            $c["status"] == "ok" && $c["rms"] + 0 == 0 && $c["measured"] == 81 && $c["seconds"] + 0 == 1 { n++ }
            END { print n + 0 }' "$tmp/out/peers-tiny.tsv")
        [ "$n" = 4 ] && ok scored || { bad scored "expected 4 ok rows with rms 0, got $n"; cat "$tmp/out/peers-tiny.tsv" >&2; }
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
    { [ -n "${DISPLAY:-}" ] || command -v xvfb-run >/dev/null 2>&1; } && have_ml=1
if [ $have_ml = 1 ]; then
    run_ml() {   # run_ml TEMPLATE METHOD TYPE OUT.ply
        sed "s/@METHOD@/$2/; s/@TYPE@/$3/" "$here/meshlab/$1" > "$tmp/s.mlx"
        if [ -n "${DISPLAY:-}" ]; then meshlabserver -i "$tmp/t.off" -o "$4" -m vq -s "$tmp/s.mlx"
        else xvfb-run -a meshlabserver -i "$tmp/t.off" -o "$4" -m vq -s "$tmp/s.mlx"; fi >"$tmp/ml.log" 2>&1
    }
    ply2tsv() {  # ply2tsv IN.ply NAME OUT.tsv: the quality as column NAME
        python3 -c "
import sys; sys.path.insert(0, '$here'); import peers
v, _ = peers.read_ply('$1')
with open('$3', 'w') as f:
    f.write('vertex\t$2\n')
    for i, q in enumerate(v['quality']): f.write('%d\t%r\n' % (i, q))"
    }
    if run_ml discrete.mlx 0 0 "$tmp/md.ply" && ply2tsv "$tmp/md.ply" ml_H "$tmp/md.tsv"; then
        below meshlab_mean "$tmp/ours.tsv" cotan_mixed_H "$tmp/md.tsv" ml_H "$tmp/t.ply" 1e-3 && ok meshlab_mean
    else bad meshlab_mean "meshlabserver failed: $(tail -n 1 "$tmp/ml.log")"; fi
    if run_ml principal.mlx 0 0 "$tmp/mt.ply" && ply2tsv "$tmp/mt.ply" ml_H "$tmp/mt.tsv"; then
        below meshlab_taubin "$tmp/ours.tsv" taubin_H "$tmp/mt.tsv" ml_H "$tmp/t.ply" 5e-3 && ok meshlab_taubin
    else bad meshlab_taubin "meshlabserver failed: $(tail -n 1 "$tmp/ml.log")"; fi
else
    skp meshlab_mean "meshlab or xvfb not installed"
    skp meshlab_taubin "meshlab or xvfb not installed"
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
    r=$(awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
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
        sed "s/@METHOD@/0/; s/@TYPE@/0/" "$here/meshlab/principal.mlx" > "$tmp/fan.mlx"
        if [ -n "${DISPLAY:-}" ]; then meshlabserver -i "$tmp/fan$n.off" -o "$tmp/fm$n.ply" -m vq -s "$tmp/fan.mlx"
        else xvfb-run -a meshlabserver -i "$tmp/fan$n.off" -o "$tmp/fm$n.ply" -m vq -s "$tmp/fan.mlx"; fi >"$tmp/ml.log" 2>&1 ||
            { bad taubin_fan "meshlabserver on fan $n: $(tail -n 1 "$tmp/ml.log")"; fan_ok=0; continue; }
        ml=$(python3 -c "import sys; sys.path.insert(0, '$here'); import peers; print(repr(peers.read_ply('$tmp/fm$n.ply')[0]['quality'][0]))")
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
