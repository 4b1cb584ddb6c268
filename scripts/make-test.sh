#!/bin/sh
# make-test.sh: make-level tests of the study plan ("harness plan", $(B)/plan.mk and
# the key stamps; see the Makefile's "the plan" section and harness/cmd_plan.c).
# In a temporary copy of the working tree (tracked and untracked files, not ignored
# ones; the caller's objects and bin/harness are copied with their times, so only
# what a step touches compiles) with a tiny study of its own (experiments/mt.exp:
# the exp graph at two sizes; the tree's other studies are removed from the copy),
# it checks which cells make runs, read from the commands make prints:
#    1. a fresh make runs every cell, the table and the figure
#    2. a second make runs nothing
#    3. adding an estimator to the estimators line runs only the new cell
#    4. editing title runs no cell and no table, only the figure
#       (and, after 9, measure = common runs no cell, only the table, whose
#       measured counts agree across estimators)
#    5. touching one estimator's source reruns only its cells
#    6. touching harness/cli.c reruns no cell (the harness relinks, the plan is
#       remade, no stamp changes)
#    7. a comma-separated estimators line (plus one new spec name@source) works
#       and runs only the new cell
#    8. touching a normal estimator's source reruns only the cells fed by it
#    9. a cosmetic edit (commas, a comment) runs nothing; changing rho runs every cell
#   10. a second study runs only its own cells
#   11. CELL_RUNNER: after removing results/cells (the stamps are rewritten), a
#       wrapper that logs its calls prefixes every cell command: one log line
#       per cell
#   12. cell file names: "harness plan --name" escapes ( ) , = | : + and capitals
# Usage: scripts/make-test.sh [BUILD_DIR [BIN_DIR]]   (default build bin; "make make-test")
# KEEP=1 keeps the copy.  Environment: CC OPT EXTRA_CFLAGS EXTRA_LDFLAGS reach make.
# Exit status 0 when every case passes, 1 naming the first that failed.
set -eu

src=$(cd "$(dirname "$0")/.." && pwd)
seed=${1:-build}
binseed=${2:-bin}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/hx-make-test.XXXXXX")
[ -n "${KEEP:-}" ] || trap 'rm -rf "$tmp"' EXIT HUP INT TERM
log="$tmp/log"
fail() {
    echo "make-test: FAIL: $*" >&2
    [ -s "$log" ] && tail -n 30 "$log" >&2
    exit 1
}

# ---- the copy ------------------------------------------------------------------
cd "$src"
. "$src/scripts/scratch-copy.sh"
scratch_copy "$src" "$tmp" "$seed"
case "$binseed" in
    /* | *..* | "" | *' '*) binseed=bin ;;
    *) [ -f "$binseed/harness" ] && { mkdir -p "$tmp/src/$binseed" && cp -p "$binseed/harness" "$tmp/src/$binseed/" ||
                                      fail "cannot copy $binseed/harness"; } ;;
esac
cd "$tmp/src"
rm -f experiments/*.exp "$seed/plan.mk"
rm -rf results/cells

# CC OPT EXTRA_CFLAGS EXTRA_LDFLAGS reach make from the environment (they override
# its defaults); B and BIN are given on the command line.
jobs=$(nproc 2>/dev/null || echo 2)

study() {   # study ESTIMATORS-LINE TITLE [RHO-LINE]
    {
        echo "# make-test: a tiny study of its own"
        echo "title      = $2"
        echo "surface    = expgraph"
        echo "h          = 0.2 0.1"
        echo "${3:-rho        = 0.3}"
        echo "estimators = $1"
        echo "quantities = H"
        echo "plot       = convergence"
    } >experiments/mt.exp
}

# mk CASE [MAKE ARGS]: run make on the study's figure; $ran = the cells it ran
# (STUDY/SPEC, sorted, one space apart), from the commands make printed.
mk() {
    what=$1
    shift
    make -j"$jobs" --no-print-directory "B=$seed" "BIN=$binseed" "$@" results/mt.png >"$log" 2>&1 ||
        fail "$what: make failed"
    ran=$(sed -n 's|.* --cell results/cells/\([^ ]*\)\.cell .*|\1|p' "$log" | sort | tr '\n' ' ' | sed 's/ $//')
}
expect() {  # expect CASE "CELLS"
    [ "$ran" = "$2" ] || fail "$1: ran cells [$ran], want [$2]"
}
has() { grep -q -e "$2" "$log" || fail "$1: make did not run '$2'"; }
hasnt() { ! grep -q -e "$2" "$log" || fail "$1: make ran '$2'"; }

# 1 ---------------------------------------------------------------------------------
study "tangent cotan_mixed" "make-test A"
mk "1 fresh"
expect "1 fresh" "mt/cotan_mixed mt/tangent"
has "1 fresh" "harness plan"
has "1 fresh" "harness table"
has "1 fresh" "harness plot"
[ -f results/mt.png ] && [ -f results/mt.tsv ] || fail "1 fresh: no results/mt.tsv or results/mt.png"
[ -f results/cells/mt/tangent.key ] || fail "1 fresh: no key stamp results/cells/mt/tangent.key"

# 2 ---------------------------------------------------------------------------------
mk "2 again"
expect "2 again" ""
grep -q "is up to date" "$log" || fail "2 again: make did something"

# 3 ---------------------------------------------------------------------------------
study "tangent cotan_mixed stable_mean" "make-test A"
mk "3 add an estimator"
expect "3 add an estimator" "mt/stable_mean"
has "3 add an estimator" "harness table"
[ "$(grep -c '^stable_mean' results/mt.tsv)" -gt 0 ] || fail "3 add an estimator: no stable_mean rows in the table"

# 4 ---------------------------------------------------------------------------------
study "tangent cotan_mixed stable_mean" "make-test B, a new title"
mk "4 title"
expect "4 title" ""
hasnt "4 title" "harness table"
has "4 title" "harness plot"
has "4 title" "make-test B, a new title"

# 5 ---------------------------------------------------------------------------------
touch estimators/tangent.c
mk "5 touch tangent.c"
expect "5 touch tangent.c" "mt/tangent"
has "5 touch tangent.c" "estimators/tangent.c"

# 6 ---------------------------------------------------------------------------------
touch harness/cli.c
mk "6 touch cli.c"
expect "6 touch cli.c" ""
has "6 touch cli.c" "harness/cli.c"
has "6 touch cli.c" "harness plan"
hasnt "6 touch cli.c" "harness table"

# 7 ---------------------------------------------------------------------------------
study "tangent,cotan_mixed,stable_mean,tangent@normal_max" "make-test B, a new title"
mk "7 commas"
expect "7 commas" "mt/tangent@normal_max"
[ -f results/cells/mt/tangent@normal_max.cell ] || fail "7 commas: no results/cells/mt/tangent@normal_max.cell"
[ "$(grep -v '^#' results/mt.tsv | cut -f 1,2 | sort -u | grep -c -v estimator)" -eq 4 ] ||
    fail "7 commas: the table does not hold the four estimators"

# 8 ---------------------------------------------------------------------------------
touch estimators/normal_max.c
mk "8 touch normal_max.c"
expect "8 touch normal_max.c" "mt/tangent@normal_max"

# 9 ---------------------------------------------------------------------------------
study "tangent, cotan_mixed, stable_mean   tangent@normal_max   # the same four" "make-test B, a new title" \
    "rho        = 0.30         # the same rho"
mk "9 cosmetic edit"
expect "9 cosmetic edit" ""
study "tangent cotan_mixed stable_mean tangent@normal_max" "make-test B, a new title" "rho        = 0.25"
mk "9 rho"
expect "9 rho" "mt/cotan_mixed mt/stable_mean mt/tangent mt/tangent@normal_max"
# a mask is computed from the stores: measure = common rebuilds the table, no cell,
# and gives every estimator the same measured count on each mesh
echo "measure    = common" >>experiments/mt.exp
mk "9 measure"
expect "9 measure" ""
has "9 measure" "harness table"
n=$(awk -F'\t' '/^#/ { next } !c { for (i = 1; i <= NF; i++) if ($i == "measured") c = i; next }
    { k = $6 " " $9; if (k in m && m[k] != $c) bad = 1; m[k] = $c } END { print bad ? "differ" : "same" }' results/mt.tsv)
[ "$n" = same ] || fail "9 measure: measure = common gave different measured counts per mesh"

# 10 --------------------------------------------------------------------------------
printf 'surface = torus\ngrid = 9x9 17x17\nestimators = cotan_mixed\nquantities = H\n' >experiments/mt2.exp
make -j"$jobs" --no-print-directory "B=$seed" "BIN=$binseed" results/mt.png results/mt2.tsv >"$log" 2>&1 || fail "10 second study: make failed"
ran=$(sed -n 's|.* --cell results/cells/\([^ ]*\)\.cell .*|\1|p' "$log" | sort | tr '\n' ' ' | sed 's/ $//')
expect "10 second study" "mt2/cotan_mixed"

# 11 --------------------------------------------------------------------------------
rm -f experiments/mt2.exp
rm -rf results/cells
cat >"$tmp/runner.sh" <<EOF
#!/bin/sh
printf '%s\n' "\$*" >>"$tmp/runner.log"
exec "\$@"
EOF
chmod +x "$tmp/runner.sh"
: >"$tmp/runner.log"
mk "11 CELL_RUNNER" "CELL_RUNNER=$tmp/runner.sh"
expect "11 CELL_RUNNER" "mt/cotan_mixed mt/stable_mean mt/tangent mt/tangent@normal_max"
[ "$(wc -l <"$tmp/runner.log")" -eq 4 ] || { cp "$tmp/runner.log" "$log"; fail "11 CELL_RUNNER: the runner log has not one line per cell"; }
logged=$(sed -n 's|.* --cell results/cells/\([^ ]*\)\.cell .*|\1|p' "$tmp/runner.log" | sort | tr '\n' ' ' | sed 's/ $//')
[ "$logged" = "$ran" ] || fail "11 CELL_RUNNER: the runner ran [$logged], make ran [$ran]"
[ "$(grep -c -e '--cell' "$log")" -eq "$(grep -c -e "^$tmp/runner.sh .*--cell" "$log")" ] ||
    fail "11 CELL_RUNNER: a cell command does not start with the runner"
grep -q 'OMP_WAIT_POLICY=passive' "$tmp/runner.log" || fail "11 CELL_RUNNER: OMP_WAIT_POLICY not set for the cell"

# 12 --------------------------------------------------------------------------------
names=$("$binseed/harness" plan --name -- 'jet(degree=4,rings=3)@normal_max' 'a|b:c+D' tangent@exact -x .a) ||
    fail "12 names: harness plan --name failed"
want='jet+28degree+3d4+2crings+3d3+29@normal_max
a+7cb+3ac+2b+44
tangent@exact
+2dx
+2ea'
[ "$names" = "$want" ] || fail "12 names: got $(echo $names), want $(echo $want)"
long=$("$binseed/harness" plan --name "$(printf '(%.0s' $(seq 1 90))")
[ ${#long} -le 120 ] && case "$long" in *+h????????????????) ;; *) false ;; esac ||
    fail "12 names: a long spec gives '$long', want at most 120 bytes ending in +h and a hash"

echo "make-test: ok: 12 cases (cells rerun exactly when their inputs change; CELL_RUNNER; file names)"
