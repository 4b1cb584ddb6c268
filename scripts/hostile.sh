#!/bin/sh
# hostile.sh: replay a catalogue of hostile cases against bin/harness ("make hostile").
#
# Each case runs one command in a fresh copy of a fixture directory (meshes, study
# files and "precious" previous outputs) and checks
#   1. the exit status;
#   2. stderr: exactly one line for a failure (NLINES= otherwise), containing every
#      '|'-separated WANT string (the file, line, option or value it must name);
#   3. every file that existed before is byte-identical, with its mode and, for
#      links, its target (except the outputs a successful case may replace: ALLOW),
#      and no file appeared that the case does not allow;
#   4. no temporary (*.tmp.*) or commit journal (*.commit.*) is left;
#   5. an optional POST shell snippet (run in the case directory) succeeds.
# Categories: mesh readers (PLY, OFF, OBJ defects and valid variants that older
# limits refused), bad numbers in every command's options, disk full (/dev/full as
# output and as standard output), outputs that are inputs, modes and symbolic links,
# signals at deterministic points (HX_TEST_KILL_AFTER / HX_TEST_KILL_AT /
# HX_TEST_KILL_SIGNAL, out.h), stale temporaries of dead processes, the mixed
# state after a kill between renames, concurrent runs into one output, libgomp's
# thread creation failure under a memory limit, the input size cap.
# Every case is deterministic (no timing, no randomness that matters).
#
#   sh scripts/hostile.sh [bin/harness]     HOSTILE_ONLY=word: only cases whose name contains
#                                           it; HOSTILE_SKIP=word: not those
# Prints one line per failed case (with the start of its stderr), every case with
# HOSTILE_VERBOSE=1; the last line is "N passed, N failed"; exit status 1 when a
# case failed.  About a minute on two cores.
set -u
H=${1:-bin/harness}
case $H in /*) ;; *) H=$(pwd)/$H ;; esac
[ -x "$H" ] || { echo "hostile: $H not found (run make first)" >&2; exit 2; }
W=$(mktemp -d /tmp/hx-hostile-XXXXXX)
chmod 755 "$W"   # the readonly-dir case runs the harness as nobody
# (an INT or TERM trap must exit: a trap that only cleans up lets the script go on)
trap 'rm -rf "$W"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
export HARNESS_PROGRESS=none OMP_NUM_THREADS=1 LC_ALL=C
unset HX_TEST_KILL_AFTER HX_TEST_KILL_AT HX_TEST_KILL_SIGNAL HX_MESH_MAX_BYTES
ONLY=${HOSTILE_ONLY:-}
n=0
pass=0
fail=0
M=$W/m
mkdir -p "$M" "$W/c"

# ---- the fixture --------------------------------------------------------------------
F=$W/fix
mkdir -p "$F"
(
    cd "$F" || exit 1
    "$H" export --surface torus --grid 12x10 -o t.ply --quiet &&
    "$H" export --surface expgraph --grid 9x7 --rho 0.3 --seed 5 -o g.off --quiet &&
    printf 'surface = expgraph\nh = 0.2 0.1\nestimators = tangent uniform@normal_max\nquantities = H\nthreads = 1\n' > E.exp &&
    printf 'surface = enneper\ngrid = 9x9\nestimators = tangent@exact cotan_mixed\nquantities = H\nhistogram = -0.25 0.25 5\nlayout = histogram\ndump = tangent@exact\nthreads = 1\n' > Hs.exp &&
    printf 'surface = expgraph\nh = 0.05\nestimators = tangent jet3\nthreads = 8\n' > T8.exp &&
    for f in out.tsv out.ply out.off out2.tsv cell.cell cell.cell.hist cell.cell.vtx tab.tsv tab-stats.tsv; do
        printf 'precious %s\n' "$f" > "$f"
    done &&
    printf 'precious ro\n' > ro.tsv && chmod 600 ro.tsv &&
    ln -s out.tsv link.tsv && ln -s t.ply tlink.ply && ln t.ply thard.ply &&
    ln -s missing-target.tsv dangling.tsv &&
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' > tet.obj
) || { echo "hostile: cannot build the fixture with $H" >&2; exit 2; }
"$H" run "$F/E.exp" -o "$F/ref.tsv" --quiet || exit 2
HOST=$(hostname 2>/dev/null || echo localhost)
export H M HOST

# ---- meshes ---------------------------------------------------------------------------
f0='\000\000\000\000'
f1='\000\000\200\077'
finf='\000\000\200\177'
i0='\000\000\000\000'
i1='\001\000\000\000'
i2='\002\000\000\000'
i3='\003\000\000\000'
i9='\011\000\000\000'
TV="$f0$f0$f0$f1$f0$f0$f0$f1$f0$f0$f0$f1"
TF="\003$i0$i2$i1\003$i0$i1$i3\003$i0$i3$i2\003$i1$i2$i3"
PH='ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n'
AH='ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n'
AV='0 0 0\n1 0 0\n0 1 0\n0 0 1\n'
AF='3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n'
OV='0 0 0\n1 0 0\n0 1 0\n0 0 1\n'
OH='OFF\n4 4 6\n'
JV='v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n'
JF='f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n'
mk() { printf "$2" > "$M/$1"; }
# Big-endian int32 and the float32 values 0 and 1, as printf escapes.
be() { printf '\\%03o\\%03o\\%03o\\%03o' $(($1 >> 24 & 255)) $(($1 >> 16 & 255)) $(($1 >> 8 & 255)) $(($1 & 255)); }
b0='\000\000\000\000'
b1='\077\200\000\000'
BV="$b0$b0$b0$b1$b0$b0$b0$b1$b0$b0$b0$b1"
bface() { printf '%s%s%s%s' "$(be 3)" "$(be $1)" "$(be $2)" "$(be $3)"; }
BF="\003$(bface 0 2 1 | cut -c17-)\003$(bface 0 1 3 | cut -c17-)\003$(bface 0 3 2 | cut -c17-)\003$(bface 1 2 3 | cut -c17-)"
OBF="$(bface 0 2 1)$(be 0)$(bface 0 1 3)$(be 3)$b1$b1$b1$(bface 0 3 2)$(be 0)$(bface 1 2 3)$(be 0)"
# Valid variants
mk ok-bin.ply "$PH$TV$TF"
mk ok-ascii.ply "$AH$AV$AF"
mk ok-be.ply "$(printf "$PH" | sed 's/little/big/')\n$BV$BF"
long=$(printf '%03000d' 0)
mk ok-longline.ply "ply\nformat ascii 1.0\ncomment $long\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n$AV$AF"
els=""
k=0
while [ $k -lt 40 ]; do els="${els}element extra$k 0\n"; k=$((k + 1)); done
mk ok-40elements.ply "ply\nformat ascii 1.0\n${els}element vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n$AV$AF"
mk ok-crlf.ply "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\nelement face 4\r\nproperty list uchar int vertex_indices\r\nend_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n"
mk ok-skip.ply "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty list uchar float extra\nelement junk 2\nproperty int a\nelement face 4\nproperty list uchar int vertex_indices\nproperty uchar red\nend_header\n0 0 0 2 1.5 2.5\n1 0 0 0\n0 1 0 1 7\n0 0 1 0\n5\n6\n3 0 2 1 255\n3 0 1 3 0\n3 0 3 2 1\n3 1 2 3 2\n"
mk ok-nanprop.ply "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty double q\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0 nan\n1 0 0 -inf\n0 1 0 1\n0 0 1 -nan\n$AF"
mk ok.off "$OH$OV$AF"
mk ok-comments.off "# a comment\n\nOFF # keyword\n# counts next\n4 4 6\n$OV\n# faces\n$AF"
mk ok-sameline.off "OFF 4 4 6\n$OV$AF"
mk ok-colors.off "COFF\n4 4 6\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n0 1 0 1 0 0 1\n0 0 1 1 0 0 1\n3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2 0.5 0.5 0.5 1\n3 1 2 3\n"
mk ok-binary.off "OFF BINARY\n$(be 4)$(be 4)$(be 6)$BV$OBF"
mk ok-crlf.off "OFF\r\n4 4 6\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n"
mk ok.obj "$JV$JF"
mk ok-forms.obj "# tet\nmtllib x.mtl\no tet\nv 0 0 0\nv 1 0 0 1\nv 0 1 0\nv 0 0 1 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\ns off\nusemtl m\nf 1/1 3/1 2/1\nf 1//1 2//1 4//1\nf 1/1/1 4/1/1 3/1/1\nf -3 -2 -1\n"
mk ok-continued.obj "v 0 0 \\\\\n0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 \\\\\n  2\nf 1 2 4\nf 1 4 3\nf 2 3 \\\\\n\\\\\n4\n"
mk ok-forward.obj "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n$JV"
# PLY defects
mk p-magic.ply "PLY\nformat ascii 1.0\nend_header\n"
mk p-magic2.ply "plyx\n"
mk p-noend.ply "ply\nformat ascii 1.0\nelement vertex 3\n"
mk p-noendnl.ply "ply\nformat ascii 1.0\nend_header"
mk p-format.ply "ply\nformat ebcdic 1.0\nend_header\n"
mk p-format2.ply "ply\nformat ascii\nend_header\n"
mk p-noformat.ply "ply\nelement vertex 0\nend_header\n"
mk p-keyword.ply "ply\nformat ascii 1.0\nvertex 3\nend_header\n"
mk p-elemcount.ply "ply\nformat ascii 1.0\nelement vertex three\nend_header\n"
mk p-elemneg.ply "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n"
mk p-elemhuge.ply "ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nend_header\n"
mk p-elemshort.ply "ply\nformat ascii 1.0\nelement vertex\nend_header\n"
mk p-propfirst.ply "ply\nformat ascii 1.0\nproperty float x\nend_header\n"
mk p-proptype.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n"
mk p-listcount.ply "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n"
mk p-propshort.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float\nend_header\n"
mk p-novertex.ply "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n3 0 1 2\n"
mk p-noz.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0\n1 0\n0 1\n3 0 1 2\n"
mk p-noface.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
mk p-facezero.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
mk p-facefloat.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
mk p-quad.ply "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"
mk p-range.ply "$AH${AV}3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 4\n"
mk p-negidx.ply "$AH${AV}3 0 2 1\n3 0 1 3\n3 0 3 -2\n3 1 2 3\n"
mk p-idxover.ply "$AH${AV}3 0 2 1\n3 0 1 4294967296\n3 0 3 2\n3 1 2 3\n"
mk p-ucharover.ply "$AH${AV}3 0 2 1\n256 0 1 3\n3 0 3 2\n3 1 2 3\n"
mk p-nancoord.ply "${AH}0 0 0\n1 0 nan\n0 1 0\n0 0 1\n$AF"
mk p-infbin.ply "$PH$f0$f0$f0$f1$f0$finf$f0$f1$f0$f0$f0$f1$TF"
mk p-badnum.ply "${AH}0 0 0\n1 0 0x\n0 1 0\n0 0 1\n$AF"
mk p-over.ply "${AH}0 0 0\n1 0 1e400\n0 1 0\n0 0 1\n$AF"
mk p-under.ply "${AH}0 0 0\n1 0 1e-400\n0 1 0\n0 0 1\n$AF"
mk p-trailing.ply "$AH$AV${AF}3 0 1 2\n"
mk p-trailbin.ply "$PH$TV$TF\000"
mk p-truncbin.ply "$PH$TV\003$i0$i2$i1\003$i0$i1"
mk p-truncascii.ply "$AH${AV}3 0 2 1\n3 0 1\n"
mk p-shortbin.ply "$PH$f0$f0"
mk p-lies.ply "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
mk p-nulhead.ply "ply\nformat ascii 1.0\ncomment a\000b\nend_header\n"
mk p-nonmanifold.ply "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nelement face 3\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"
mk p-orient.ply "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 0 1 3\n"
mk p-repeat.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"
mk p-negcount.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list char int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n"
: > "$M/p-empty.ply"
mkdir -p "$M/p-dir.ply"
printf 'ply\nformat ascii 1.0\n' > "$M/p-sparse.ply"
truncate -s 1G "$M/p-sparse.ply"
ln -s /dev/zero "$M/p-zero.ply"
ln -s /dev/urandom "$M/p-urandom.ply"
# OFF defects
mk o-keyword.off "OFFX\n4 4 6\n$OV$AF"
mk o-nokeyword.off "4 4 6\n$OV$AF"
mk o-4off.off "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n"
mk o-noff.off "nOFF\n3\n3 1 0\n"
mk o-nocounts.off "OFF\n"
mk o-countsword.off "OFF\nfour 4 6\n"
mk o-countsneg.off "OFF\n-4 4 6\n"
mk o-countsover.off "OFF\n99999999999999999999 4 6\n"
mk o-countsfloat.off "OFF\n4.0 4 6\n"
mk o-countsextra.off "OFF\n4 4 6 7\n$OV$AF"
mk o-lies.off "OFF\n100000000 200000000 0\n$OV$AF"
mk o-fewverts.off "OFF\n5 4 6\n$OV$AF"
mk o-fewverts2.off "OFF\n5 4 6\n$OV#                     padding\n$AF"
mk o-morefaces.off "$OH$OV${AF}3 0 1 2\n"
mk o-fewfaces.off "OFF\n4 5 6\n$OV$AF"
mk o-fewfaces2.off "OFF\n4 5 6\n$OV$AF# padding\n"
mk o-coord.off "${OH}0 0 0\n1 0 zero\n0 1 0\n0 0 1\n$AF"
mk o-over.off "${OH}0 0 0\n1e400 0 0\n0 1 0\n0 0 1\n$AF"
mk o-under.off "${OH}0 0 0\n1e-400 0 0\n0 1 0\n0 0 1\n$AF"
mk o-nan.off "${OH}0 0 0\nnan 0 0\n0 1 0\n0 0 1\n$AF"
mk o-inf.off "${OH}0 0 0\n-inf 0 0\n0 1 0\n0 0 1\n$AF"
mk o-twocoords.off "${OH}0 0 0\n1.0000 0\n0 1 0\n0 0 1\n$AF"
mk o-quad.off "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"
mk o-range.off "$OH${OV}3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 4\n"
mk o-idxover.off "$OH${OV}3 0 2 1\n3 0 1 99999999999999999999\n3 0 3 2\n3 1 2 3\n"
mk o-idxneg.off "$OH${OV}3 0 2 1\n3 0 1 -1\n3 0 3 2\n3 1 2 3\n"
mk o-nul.off "${OH}0 0 0\n1 0\000 0\n0 1 0\n0 0 1\n$AF"
mk o-bincounts.off "OFF BINARY\n\377\377\377\377\000\000\000\001\000\000\000\000"
mk o-bintrunc.off "OFF BINARY\n$(be 4)$(be 4)$(be 6)$BV$OBF" && truncate -s -3 "$M/o-bintrunc.off"
mk o-binquad.off "OFF BINARY\n$(be 4)$(be 1)$(be 0)$BV$(be 4)$(be 0)$(be 1)$(be 2)$(be 3)$(be 0)"
mk o-binextra.off "OFF BINARY x\n"
ln -s /dev/zero "$M/o-zero.off"
# OBJ defects
mk j-lmin.obj "${JV}f -9223372036854775808 1 2\n"
mk j-lmax.obj "${JV}f 9223372036854775807 1 2\n"
mk j-lover.obj "${JV}f 1 2 99999999999999999999999\n"
mk j-imin.obj "${JV}f -2147483648 1 2\n"
mk j-imax.obj "${JV}f 2147483647 1 2\n"
mk j-zero.obj "${JV}f 0 1 2\n"
mk j-negrange.obj "${JV}f 1 2 -5\n"
mk j-fwdrange.obj "${JV}f 1 3 2\nf 1 2 9\n"
mk j-quad.obj "${JV}f 1 2 3 4\n"
mk j-two.obj "${JV}f 1 2\n"
mk j-junkref.obj "${JV}f 1 2 x3\n"
mk j-refslash.obj "${JV}f 1 2 /3\n"
mk j-twocoords.obj "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
mk j-nan.obj "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"
mk j-over.obj "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n"
mk j-under.obj "v 0 0 0\nv 1e-400 0 0\nv 0 1 0\nf 1 2 3\n"
mk j-hex.obj "v 0 0 0\nv 0x1p0 0 0\nv 0 1 0\nf 1 2 3\n"
mk j-nul.obj "v 0 0 0\nv 1 0 0\000\nv 0 1 0\nf 1 2 3\n"
mk j-novert.obj "# only a comment\nvn 0 0 1\n"
mk j-nonmanifold.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n"
mk j-orient.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 2 4\n"
mk j-contend.obj "$JV${JF}f 1 2 \\\\\n"
: > "$M/j-empty.obj"
ln -s /dev/zero "$M/j-devzero.obj"
yes 'v 0 0 0' 2>/dev/null | head -c 300000 > "$M/j-big.obj"
mk x.stl "solid x\n"
mk noext "OFF\n"

# ---- the runner -----------------------------------------------------------------------
snapshot() {   # type, name, mode, link target; then the checksum of each file
    (cd "$1" && { find . -mindepth 1 -printf '%y %p %m %l\n'; find . -type f -exec cksum {} +; } | sort -k2)
}

# hcase NAME STATUS WANTS COMMAND
#   STATUS: expected exit status; WANTS: '|'-separated substrings of stderr ('' none);
#   COMMAND: shell text run in the case directory ($H is the harness, $M the meshes).
# Set before a call (reset after it): ALLOW (outputs that may change or appear),
# NLINES (stderr lines, default 1 on failure and 0 on success; 'any'), PRE (set-up
# run in the case directory before the snapshot), POST (check run after), OUT (stdout
# of the command, default /dev/null), TMPOK (temporaries that may remain: a glob).
ALLOW='' NLINES='' PRE='' POST='' OUT=/dev/null TMPOK=''
hcase() {
    name=$1 want=$2 wants=$3 cmd=$4
    n=$((n + 1))
    if { [ -n "$ONLY" ] && ! echo "$name" | grep -q -- "$ONLY"; } ||
       { [ -n "${HOSTILE_SKIP:-}" ] && echo "$name" | grep -q -- "$HOSTILE_SKIP"; }; then
        ALLOW='' NLINES='' PRE='' POST='' OUT=/dev/null TMPOK=''
        return
    fi
    d=$W/c/$n
    cp -a "$F" "$d"
    why=''
    if [ -n "$PRE" ] && ! (cd "$d" && eval "$PRE") >/dev/null 2>&1; then why="set-up failed"; fi
    snapshot "$d" > "$W/before"
    # (braces: the shell's own "Terminated" for a killed case is not the case's stderr)
    { (cd "$d" && timeout 60 sh -c "$cmd") > "$OUT" 2> "$W/err"; rc=$?; } 2>/dev/null
    snapshot "$d" > "$W/after"
    [ -z "$why" ] && [ "$rc" != "$want" ] && why="exit status $rc, want $want"
    nl=$(wc -l < "$W/err")
    lines=$NLINES
    [ -z "$lines" ] && { [ "$want" = 0 ] && lines=0 || lines=1; }
    [ -z "$why" ] && [ "$lines" != any ] && [ "$nl" != "$lines" ] && why="$nl stderr lines, want $lines"
    if [ -z "$why" ] && [ -n "$wants" ]; then
        old_ifs=$IFS
        IFS='|'
        for w in $wants; do
            grep -q -F -- "$w" "$W/err" || { why="stderr lacks '$w'"; break; }
        done
        IFS=$old_ifs
    fi
    if [ -z "$why" ]; then
        for f in $ALLOW; do
            grep -v -e " ./$f\( \|$\)" "$W/before" > "$W/b2"; mv "$W/b2" "$W/before"
            grep -v -e " ./$f\( \|$\)" "$W/after" > "$W/a2"; mv "$W/a2" "$W/after"
        done
        if [ -n "$TMPOK" ]; then
            grep -v -e "$TMPOK" "$W/before" > "$W/b2"; mv "$W/b2" "$W/before"
            grep -v -e "$TMPOK" "$W/after" > "$W/a2"; mv "$W/a2" "$W/after"
        fi
        diff "$W/before" "$W/after" > "$W/diff" || why="files changed: $(tr '\n' ' ' < "$W/diff" | cut -c1-200)"
    fi
    if [ -z "$why" ]; then
        left=$(cd "$d" && find . \( -name '*.tmp.*' -o -name '*.commit.*' \) | grep -v -e "${TMPOK:-^$}" | tr '\n' ' ')
        [ -n "$left" ] && why="temporaries left: $left"
    fi
    if [ -z "$why" ] && [ -n "$POST" ] && ! (cd "$d" && eval "$POST") >/dev/null 2>&1; then
        why="check failed: $POST"
    fi
    if [ -z "$why" ]; then
        pass=$((pass + 1))
        [ -n "${HOSTILE_VERBOSE:-}" ] && echo "ok $n $name"
    else
        fail=$((fail + 1))
        echo "FAIL $n $name: $why"
        sed 's/^/    | /' "$W/err" | head -5
    fi
    ALLOW='' NLINES='' PRE='' POST='' OUT=/dev/null TMPOK=''
}

EV='$H eval --estimators normal_area --quiet -o out.ply --mesh'
ok_mesh() { ALLOW='out.ply x2.ply' POST='$H eval --mesh out.ply --estimators normal_area -o x2.ply --quiet' hcase "$1" 0 '' "$EV $M/$1"; }
bad_mesh() { hcase "$1" 1 "$1$2" "$EV $M/$1"; }

# ---- 1. mesh readers ------------------------------------------------------------------
for f in ok-bin.ply ok-ascii.ply ok-be.ply ok-longline.ply ok-40elements.ply ok-crlf.ply \
         ok-skip.ply ok-nanprop.ply ok.off ok-comments.off ok-sameline.off ok-colors.off \
         ok-binary.off ok-crlf.off ok.obj ok-forms.obj ok-continued.obj ok-forward.obj; do
    ok_mesh "$f"
done
bad_mesh p-magic.ply ": not a PLY file"
bad_mesh p-magic2.ply ": not a PLY file"
bad_mesh p-noend.ply ": no end_header"
bad_mesh p-noendnl.ply ": no end_header"
bad_mesh p-format.ply ":2: unknown PLY format 'ebcdic'"
bad_mesh p-format2.ply ":2: bad format line"
bad_mesh p-noformat.ply ": no format line"
bad_mesh p-keyword.ply ":3: unknown header keyword 'vertex'"
bad_mesh p-elemcount.ply ":3: element vertex: count 'three' is not a number"
bad_mesh p-elemneg.ply ":3: element vertex: count '-3'"
bad_mesh p-elemhuge.ply ":3: element vertex: count '99999999999999999999' is out of range"
bad_mesh p-elemshort.ply ":3: expected 'element NAME COUNT'"
bad_mesh p-propfirst.ply ":3: property before any element"
bad_mesh p-proptype.ply ":4: unknown property type 'float128'"
bad_mesh p-listcount.ply ":4: list count type 'float'"
bad_mesh p-propshort.ply ":4: expected 'property TYPE NAME'"
bad_mesh p-novertex.ply ": no 'vertex' element"
bad_mesh p-noz.ply ": the vertex element lacks a scalar property z"
bad_mesh p-noface.ply ": empty mesh: no faces (no 'face' element)"
bad_mesh p-facezero.ply ": empty mesh: no faces (face count 0)"
bad_mesh p-facefloat.ply ": face property vertex_indices must be a list of integers"
bad_mesh p-quad.ply ":14: face 0 has 4 vertices"
bad_mesh p-range.ply ":17: face 3 uses vertex 4, out of range"
bad_mesh p-negidx.ply ":16: face 2 uses vertex -2, out of range"
bad_mesh p-idxover.ply ":15: element 'face' item 1: vertex index '4294967296' is out of range"
bad_mesh p-ucharover.ply ":15: element 'face' item 1: list count '256' is out of range"
bad_mesh p-nancoord.ply ":11: vertex 1 has a non-finite coordinate"
bad_mesh p-infbin.ply ": vertex 1 has a non-finite coordinate"
bad_mesh p-badnum.ply ":11: element 'vertex' item 1: z '0x' is not a number"
bad_mesh p-over.ply ":11: element 'vertex' item 1: z '1e400' is out of range"
bad_mesh p-under.ply ":11: element 'vertex' item 1: z '1e-400' is out of range"
bad_mesh p-trailing.ply ": unexpected data after the last element"
bad_mesh p-trailbin.ply ": unexpected data after the last element, at byte"
bad_mesh p-truncbin.ply ": truncated"
bad_mesh p-truncascii.ply ": truncated"
bad_mesh p-shortbin.ply ": truncated: the header's element counts need"
bad_mesh p-lies.ply ": truncated: the header's element counts need at least"
bad_mesh p-nulhead.ply ":3: not a text file"
bad_mesh p-nonmanifold.ply ":17: edge 0-1 is shared by 3 faces"
bad_mesh p-orient.ply ":15: faces 0 and 1 both use edge 0->1"
bad_mesh p-repeat.ply ":13: face 0 repeats a vertex"
bad_mesh p-negcount.ply ":13: element 'face' item 0: negative list count -1"
bad_mesh p-empty.ply ": empty file"
bad_mesh p-dir.ply ": Is a directory"
bad_mesh p-sparse.ply ":3: not a text file"
bad_mesh p-zero.ply ": not a PLY file"
bad_mesh p-urandom.ply ": not a PLY file"
bad_mesh o-keyword.off ":1: not an OFF file: first line starts with 'OFFX'"
bad_mesh o-nokeyword.off ":1: not an OFF file"
bad_mesh o-4off.off ":1: '4OFF' (homogeneous 4-D vertices) is not supported"
bad_mesh o-noff.off ":1: 'nOFF' (n-dimensional vertices) is not supported"
bad_mesh o-nocounts.off ":1: file ends before the counts line"
bad_mesh o-countsword.off ":2: expected the counts 'nv nf ne'"
bad_mesh o-countsneg.off ":2: expected the counts 'nv nf ne'"
bad_mesh o-countsover.off ":2: expected the counts 'nv nf ne' (integers, 0 <= nv <= 2147483647"
bad_mesh o-countsfloat.off ":2: expected the counts"
bad_mesh o-countsextra.off ":2: expected the counts"
bad_mesh o-lies.off ": header counts 100000000 vertices and 200000000 faces, which need at least"
bad_mesh o-fewverts.off ": header counts 5 vertices and 4 faces, which need at least 62 bytes"
bad_mesh o-fewverts2.off ":11: file ends after 3 of 4 faces"
bad_mesh o-morefaces.off ":11: unexpected data '3' after the last face"
bad_mesh o-fewfaces.off ": header counts 4 vertices and 5 faces"
bad_mesh o-fewfaces2.off ":11: file ends after 4 of 5 faces"
bad_mesh o-coord.off ":4: vertex 1: expected three coordinates x y z, found 'zero'"
bad_mesh o-over.off ":4: vertex 1: coordinate '1e400' is out of range"
bad_mesh o-under.off ":4: vertex 1: coordinate '1e-400' is out of range"
bad_mesh o-nan.off ":4: vertex 1 has a non-finite coordinate 'nan'"
bad_mesh o-inf.off ":4: vertex 1 has a non-finite coordinate '-inf'"
bad_mesh o-twocoords.off ":4: vertex 1: expected three coordinates x y z, found 'end of line'"
bad_mesh o-quad.off ":7: face 0 has 4 vertices; only triangles are supported"
bad_mesh o-range.off ":10: face 3 uses vertex 4, out of range"
bad_mesh o-idxover.off ":8: face 1 uses vertex 99999999999999999999, out of range"
bad_mesh o-idxneg.off ":8: face 1 uses vertex -1, out of range"
bad_mesh o-nul.off ":4: not a text file"
bad_mesh o-bincounts.off ": binary OFF: bad counts -1 vertices"
bad_mesh o-bintrunc.off ": truncated: binary OFF ends in face 3 of 4"
bad_mesh o-binquad.off ": face 0 has 4 vertices"
bad_mesh o-binextra.off ":1: unexpected 'x' after 'OFF BINARY'"
bad_mesh o-zero.off ":1: not a text file"
bad_mesh j-lmin.obj ":5: face 0: vertex reference '-9223372036854775808' is out of range"
bad_mesh j-lmax.obj ":5: face 0: vertex reference '9223372036854775807' is out of range"
bad_mesh j-lover.obj ":5: face 0: vertex reference '99999999999999999999999' is out of range"
bad_mesh j-imin.obj ":5: face 0: vertex reference '-2147483648' is out of range"
bad_mesh j-imax.obj ":5: face 0 uses vertex 2147483647, out of range (the file has 4 vertices"
bad_mesh j-zero.obj ":5: face 0 uses vertex 0; OBJ indices start at 1"
bad_mesh j-negrange.obj ":5: face 0 uses vertex -5, out of range (4 vertices defined so far)"
bad_mesh j-fwdrange.obj ":6: face 1 uses vertex 9, out of range"
bad_mesh j-quad.obj ":5: face 0 has 4 vertices; only triangles are supported"
bad_mesh j-two.obj ":5: face 0 has 2 vertices"
bad_mesh j-junkref.obj ":5: face 0: 'x3' is not a vertex reference"
bad_mesh j-refslash.obj ":5: face 0: '/3' is not a vertex reference"
bad_mesh j-twocoords.obj ":1: vertex 0: expected three coordinates 'v x y z', found 'end of line'"
bad_mesh j-nan.obj ":2: vertex 1 has a non-finite coordinate 'nan'"
bad_mesh j-over.obj ":2: vertex 1: coordinate '1e400' is out of range"
bad_mesh j-under.obj ":2: vertex 1: coordinate '1e-400' is out of range"
bad_mesh j-hex.obj ":2: vertex 1: expected three coordinates 'v x y z', found '0x1p0'"
bad_mesh j-nul.obj ":2: not a text file"
bad_mesh j-novert.obj ": empty mesh (0 vertices, 0 faces)"
bad_mesh j-nonmanifold.obj ":8: edge 0-1 is shared by 3 faces"
bad_mesh j-orient.obj ":6: faces 0 and 1 both use edge 0->1"
bad_mesh j-contend.obj ":9: face 4 has 2 vertices"
bad_mesh j-empty.obj ": empty file"
bad_mesh j-devzero.obj ":1: not a text file"
bad_mesh x.stl ": unknown mesh format '.stl'; supported: .ply .off .obj"
bad_mesh noext ": unknown mesh format '(no extension)'"
hcase missing-mesh 1 "nosuch.ply: No such file" "$EV nosuch.ply"
hcase size-cap 1 "j-big.obj: 300000 bytes, more than the limit of 100000 bytes|HX_MESH_MAX_BYTES" "HX_MESH_MAX_BYTES=100000 $EV $M/j-big.obj"
hcase size-cap-regular 1 "t.ply:|more than the limit of 1000 bytes" "HX_MESH_MAX_BYTES=1000 $EV t.ply"
hcase size-cap-bad 1 "HX_MESH_MAX_BYTES (environment): 'lots'" "HX_MESH_MAX_BYTES=lots $EV t.ply"
PRE='mkfifo endless.obj' hcase endless-stream 1 "endless.obj: more than 200000 bytes" \
    "(yes 'v 0 0 0' > endless.obj 2>/dev/null &) ; HX_MESH_MAX_BYTES=200000 $EV endless.obj"

# ---- 2. bad numbers in options ----------------------------------------------------------
EX='$H export --surface torus --quiet -o out.ply'
for v in 0 -1 4294967296 4294967301 99999999999999999999999 1.5 ' 5' '5 ' 0x10 ''; do
    hcase "export-seed[$v]" 1 "--seed|'$v'" "$EX --grid 12x10 --seed '$v'"
done
for v in 1e-400 0.5 nan inf -0.1 1e400 abc 0.1x; do
    hcase "export-rho[$v]" 1 "rho|$v" "$EX --grid 12x10 --rho '$v'"
done
for v in 0 -1 abc 1e-400 nan 1e999; do
    hcase "export-h[$v]" 1 "--h|'$v'" "$EX --h '$v'"
done
for v in 2x2 12by5 0x5 99999999999x3 12x 'x10' 12x10x3; do
    hcase "export-grid[$v]" 1 "--grid|'$v'" "$EX --grid '$v'"
done
for v in two -1 2000 99999999999999999999 ' 2' 1.0; do
    hcase "run-threads[$v]" 1 "--threads|'$v'" "\$H run E.exp --threads '$v' --quiet -o out.tsv"
done
ST='$H study --surface expgraph --estimators tangent --quiet -o out.tsv'
for v in 0 4294967296 -3 1.5 99999999999999999999; do
    hcase "study-seeds[$v]" 1 "--seeds|'$v'" "$ST --h 0.2 --seeds '$v'"
done
for v in 1e-400 0.5 nan; do
    hcase "study-rho[$v]" 1 "--rho|'$v'" "$ST --h 0.2 --rho '$v'"
done
for v in nan 1e999 -0.1 0; do
    hcase "study-h[$v]" 1 "--h|'$v'" "$ST --h '$v'"
done
hcase study-threads 1 "--threads|'99999999999999999999'" "$ST --h 0.2 --threads 99999999999999999999"
hcase orders-missing 1 "nosuch.tsv" "\$H orders nosuch.tsv"
hcase table-missing-cell 1 "nosuch.cell" "\$H table --study E.exp -o tab.tsv nosuch.cell"
hcase list-bad 2 "unknown category 'colours'" "\$H list colours"

# ---- 3. disk full -----------------------------------------------------------------------
hcase full-run-o 1 "cannot write /dev/full: No space left on device" "\$H run E.exp --quiet -o /dev/full"
hcase full-run-cell 1 "/dev/full: No space left on device" "\$H run E.exp --only tangent --quiet --cell /dev/full"
ALLOW='cell.cell cell.cell.time' PRE='rm cell.cell.vtx && ln -s /dev/full cell.cell.vtx' hcase full-dump-vtx 1 "cell.cell.vtx|No space left" "\$H run Hs.exp --only tangent@exact --quiet --cell cell.cell && \$H dump cell.cell -o cell.cell.vtx"
hcase full-study-o 1 "/dev/full|No space left" "$ST --h 0.2 -o /dev/full"
hcase full-export 1 "cannot write /dev/full: No space left" "\$H export --surface torus --grid 12x10 --quiet -o /dev/full"
hcase full-export-off 1 "cannot write /dev/full: No space left" "\$H export --surface torus --grid 12x10 --quiet --format off -o /dev/full"
hcase full-eval-o 1 "cannot write /dev/full: No space left" "\$H eval --mesh t.ply --estimators jet3 --quiet -o /dev/full --tsv out.tsv"
hcase full-eval-tsv 1 "cannot write /dev/full: No space left|no output was replaced" "\$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv /dev/full"
PRE='$H run E.exp --only tangent --cell c1.cell --quiet' hcase full-table 1 "/dev/full|No space left" "\$H table --study E.exp -o /dev/full c1.cell"
OUT=/dev/full hcase full-stdout-run 1 "cannot write standard output: No space left" "\$H run E.exp --quiet"
OUT=/dev/full hcase full-stdout-study 1 "standard output: No space left" "\$H study --surface expgraph --estimators tangent --h 0.2 --quiet"
for c in list 'list surfaces' '--help' '--version' 'list --help' 'run --help' 'study --help' 'eval --help' 'export --help' 'table --help' 'orders --help' 'help run' 'orders ref.tsv'; do
    OUT=/dev/full hcase "full-stdout[$c]" 1 "cannot write standard output: No space left" "\$H $c"
done

# ---- 4. outputs that are inputs, one file twice ------------------------------------------
hcase self-run-o 1 "run: -o E.exp is the same file as the experiment file E.exp" "\$H run E.exp --quiet -o E.exp"
hcase self-run-cell 1 "--cell E.exp is the same file as the experiment file" "\$H run E.exp --quiet --cell E.exp"
PRE='ln -s E.exp elink.exp' hcase self-run-link 1 "elink.exp|E.exp|refusing to overwrite an input" "\$H run E.exp --quiet -o elink.exp"
hcase self-eval-o 1 "eval: -o t.ply is the same file as --mesh t.ply" "\$H eval --mesh t.ply --estimators jet3 --quiet -o t.ply"
hcase self-eval-tsv 1 "eval: --tsv t.ply is the same file as --mesh t.ply" "\$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv t.ply"
hcase self-eval-symlink 1 "tlink.ply|t.ply|refusing to overwrite an input" "\$H eval --mesh t.ply --estimators jet3 --quiet -o tlink.ply"
hcase self-eval-hardlink 1 "thard.ply|t.ply|refusing to overwrite an input" "\$H eval --mesh t.ply --estimators jet3 --quiet -o thard.ply"
hcase twice-eval 1 "eval: -o out.tsv and --tsv out.tsv name the same file" "\$H eval --mesh t.ply --estimators jet3 --quiet -o out.tsv --tsv out.tsv"
hcase twice-eval-link 1 "name the same file" "\$H eval --mesh t.ply --estimators jet3 --quiet -o link.tsv --tsv out.tsv"
hcase twice-eval-new 1 "name the same file" "\$H eval --mesh t.ply --estimators jet3 --quiet -o new.x --tsv ./new.x"
hcase self-table-cell 1 "table: -o ref.tsv is the same file as the cell ref.tsv" "\$H table --study E.exp -o ref.tsv ref.tsv"
hcase self-table-study 1 "table: -o E.exp is the same file as --study E.exp" "\$H table --study E.exp -o E.exp ref.tsv"

# ---- 5. modes, links, successful replacements ---------------------------------------------
ALLOW=ro.tsv POST='[ "$(stat -c %a ro.tsv)" = 600 ] && [ "$(wc -l < ro.tsv)" = 5 ]' \
    hcase mode-kept 0 '' "\$H run E.exp --quiet -o ro.tsv"
ALLOW=out.tsv POST='[ -L link.tsv ] && [ "$(readlink link.tsv)" = out.tsv ] && [ "$(wc -l < out.tsv)" = 5 ]' \
    hcase symlink-kept 0 '' "\$H run E.exp --quiet -o link.tsv"
ALLOW='missing-target.tsv' POST='[ -L dangling.tsv ] && [ "$(wc -l < missing-target.tsv)" = 5 ]' \
    hcase dangling-symlink 0 '' "\$H run E.exp --quiet -o dangling.tsv"
ALLOW='out.ply out.tsv' POST='head -c 3 out.ply | grep -q ply && head -n 1 out.tsv | grep -q ^vertex' \
    hcase eval-both 0 '' "\$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv"
ALLOW='cell.cell cell.cell.hist cell.cell.vtx cell.cell.time' POST='[ -s cell.cell ] && [ -s cell.cell.vtx ]' \
    hcase cell-group 0 '' "\$H run Hs.exp --only tangent@exact --quiet --cell cell.cell && \$H dump cell.cell -o cell.cell.vtx"
# (only where an unprivileged user can run the harness here: root with setpriv)
setpriv --reuid=65534 --regid=65534 --clear-groups "$H" --version >/dev/null 2>&1 && hcase readonly-dir 1 "rodir/x.tsv|Permission denied" "mkdir rodir && chmod 555 rodir && setpriv --reuid=65534 --regid=65534 --clear-groups \$H run \$PWD/E.exp --quiet -o rodir/x.tsv; rc=\$?; chmod 755 rodir; rmdir rodir; exit \$rc"
hcase missing-dir 1 "no/such/dir/x.tsv: No such file or directory" "\$H run E.exp --quiet -o no/such/dir/x.tsv"
hcase output-is-dir 1 "cannot write adir: Is a directory" "mkdir adir && \$H run E.exp --quiet -o adir; rc=\$?; rmdir adir; exit \$rc"

# Durable commits: every temporary synced before the first rename, the directory after.
if strace -qq -e trace=none true >/dev/null 2>&1; then
    ALLOW='out.ply out.tsv tr.txt' POST='awk "/fsync\\(/ { f++; if (r) after = 1 } /rename\\(/ { if (!r) before = f; r++ } END { exit !(r == 2 && before >= 2 && after) }" tr.txt' \
        hcase durable-group-commit 0 '' "strace -f -qq -e trace=fsync,rename -o tr.txt \$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv"
    ALLOW='out.tsv tr.txt' POST='awk "/fsync\\(/ { f++; if (r) after = 1 } /rename\\(/ { if (!r) before = f; r++ } END { exit !(r == 1 && before >= 1 && after) }" tr.txt' \
        hcase durable-commit 0 '' "strace -f -qq -e trace=fsync,rename -o tr.txt \$H run E.exp --quiet -o out.tsv"
fi

# ---- 6. signals at deterministic points ----------------------------------------------------
for s in TERM INT HUP; do
    case $s in TERM) code=143 ;; INT) code=130 ;; HUP) code=129 ;; esac
    NLINES=0 hcase "kill-run-row[$s]" $code '' "exec env HX_TEST_KILL_AFTER=2 HX_TEST_KILL_SIGNAL=$s \$H run E.exp --quiet -o out.tsv"
    NLINES=0 hcase "kill-cell-row[$s]" $code '' "exec env HX_TEST_KILL_AFTER=1 HX_TEST_KILL_SIGNAL=$s \$H run Hs.exp --only tangent@exact --quiet --cell cell.cell"
    NLINES=0 hcase "kill-eval-tsv[$s]" $code '' "exec env HX_TEST_KILL_AFTER=3 HX_TEST_KILL_SIGNAL=$s \$H eval --mesh t.ply --estimators jet3 --ascii --quiet -o out.ply --tsv out.tsv"
done
NLINES=0 hcase kill-study-row 143 '' "exec env HX_TEST_KILL_AFTER=2 $ST --h 0.2,0.1"
NLINES=0 hcase kill-export 143 '' "exec env HX_TEST_KILL_AFTER=5 \$H export --surface torus --grid 12x10 --ascii --quiet -o out.ply"
PRE='$H run E.exp --only tangent --cell c1.cell --quiet' NLINES=0 hcase kill-table 143 '' "exec env HX_TEST_KILL_AFTER=1 \$H table --study E.exp -o tab.tsv c1.cell"
NLINES=0 hcase kill-at-commit 143 '' "exec env HX_TEST_KILL_AT=commit \$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv"
ALLOW='out.ply out.tsv' NLINES=0 POST='head -n 1 out.tsv | grep -q ^vertex && head -c 3 out.ply | grep -q ply' \
    hcase term-between-renames-held 143 '' "exec env HX_TEST_KILL_AT=rename \$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv"
# SIGKILL leaves a temporary behind; the next run sweeps it (and never a live one).
ALLOW='out.tsv' NLINES=0 POST='[ -z "$(ls | grep tmp)" ]' \
    hcase kill9-then-sweep 0 '' "{ env HX_TEST_KILL_AFTER=2 HX_TEST_KILL_SIGNAL=KILL \$H run E.exp --quiet -o out.tsv; } 2>/dev/null; ls | grep -q 'out.tsv.tmp.$HOST.' && \$H run E.exp --quiet -o out.tsv"
ALLOW='out.tsv' TMPOK='out.tsv.tmp' POST='[ -f out.tsv.tmp.$HOST.1 ] && [ -f out.tsv.tmp.elsewhere.999999 ]' \
    hcase sweep-spares-live-and-foreign 0 '' "echo live > out.tsv.tmp.$HOST.1 && echo other > out.tsv.tmp.elsewhere.999999 && \$H run E.exp --quiet -o out.tsv"
# SIGKILL between two renames: a mixed state, reported by the next run in that directory.
ALLOW='out.ply out.tsv x.tsv' NLINES=1 \
    hcase kill9-between-renames 0 "warning: process|mixed state|replaced|out.tsv" "{ env HX_TEST_KILL_AT=rename HX_TEST_KILL_SIGNAL=KILL \$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv; } 2>/dev/null; \$H run E.exp --quiet -o x.tsv"
# libgomp cannot create its threads (memory limit, huge stacks): one line, cleaned up.
NLINES=any hcase thread-creation-failed 1 "Thread creation failed|out.tsv|temporary was removed" \
    "ulimit -v 4000000; OMP_STACKSIZE=1G OMP_NUM_THREADS=8 \$H run T8.exp --quiet -o out.tsv"

# ---- 7. concurrent runs into one output ------------------------------------------------------
same_rows='[ "$(cut -f1-10 out.tsv)" = "$(cut -f1-10 ref.tsv)" ]'
ALLOW=out.tsv POST="$same_rows" hcase concurrent-run-2 0 '' \
    "\$H run E.exp --quiet -o out.tsv & a=\$!; \$H run E.exp --quiet -o out.tsv & b=\$!; wait \$a && wait \$b"
ALLOW=out.tsv POST="$same_rows" hcase concurrent-run-4 0 '' \
    "for i in 1 2 3 4; do \$H run E.exp --quiet -o out.tsv & done; wait"
ALLOW='out.ply out.tsv' POST='head -n 1 out.tsv | grep -q ^vertex' hcase concurrent-eval 0 '' \
    "\$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv & \$H eval --mesh t.ply --estimators jet3 --quiet -o out.ply --tsv out.tsv & wait"
ALLOW=out.tsv POST="$same_rows" hcase concurrent-kill-and-run 0 '' \
    "{ env HX_TEST_KILL_AFTER=2 \$H run E.exp --quiet -o out.tsv & \$H run E.exp --quiet -o out.tsv; wait; } 2>/dev/null; true"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
