# coverage.mk: line and branch coverage of the tests (included by the top Makefile).
#
#   make coverage   build the tests with gcc --coverage in build-cov/ and bin-cov/,
#                   run them (and, with COVERAGE_HOSTILE=1, scripts/hostile.sh against
#                   bin-cov/harness too, except readonly-dir: its unprivileged user
#                   cannot write the .gcda files), and print gcov's line and branch
#                   coverage:
#                   first the output and mesh I/O files (out.c, meshio.c, mesh_ply.c,
#                   mesh_off.c, mesh_obj.c, mesh_clean.c, cmd_eval.c), then every other
#                   file of harness/ (tests and main.c left out), then the total.  The .gcov files stay in
#                   build-cov/gcov/ for reading line by line.
#                   The files of issue 15's bar (out.c, the mesh readers, num.c, param.c,
#                   study_parse.c) are marked "bar ok" at >= COV_BAR % of their branches
#                   taken, else "BELOW", followed by that file's untaken branches
#                   (file:line: source).  Every untaken branch of a bar file is
#                   explained in docs/coverage.md.  A process killed by a signal writes
#                   no counters, so the lines only such processes run (out.c's signal
#                   handler) count as not taken.  COV_B / COV_BIN choose the directories.
#                   At -O0 gcc's format-truncation analysis differs from -O2's, so that
#                   warning is not an error here (it still prints).

COV_B    ?= build-cov
COV_BIN  ?= bin-cov
COV_MAIN := out meshio mesh_ply mesh_off mesh_obj mesh_clean num param study_parse cmd_eval
# The files of issue 15's bar: at least COV_BAR % of their branches taken.
COV_BARF := out meshio mesh_ply mesh_off mesh_obj mesh_clean num param study_parse
COV_BAR  := 95
COV_ABS   = $(abspath $(COV_B))

coverage:
	@rm -f $(COV_B)/harness/*.gcda $(COV_B)/harness/samplers/*.gcda
	@$(MAKE) --no-print-directory B=$(COV_B) BIN=$(COV_BIN) CC=gcc OPT='-O0 -g' \
	    EXTRA_CFLAGS='--coverage -Wno-error=format-truncation' EXTRA_LDFLAGS='--coverage' $(COV_BIN)/test $(COV_BIN)/harness
	@$(COV_BIN)/test > $(COV_B)/test.log 2>&1; tail -n 1 $(COV_B)/test.log
	@if [ -n "$(COVERAGE_HOSTILE)" ]; then HOSTILE_SKIP=readonly-dir sh scripts/hostile.sh $(COV_BIN)/harness | tail -n 1; fi
	@mkdir -p $(COV_B)/gcov
	@for g in $(COV_ABS)/harness/*.gcda; do f=$$(basename $$g .gcda); \
	    gcov -b -c -t -o $(COV_ABS)/harness "harness/$$f.c" > $(COV_B)/gcov/$$f.c.gcov 2>/dev/null; done
	@cd $(COV_B)/gcov && gcov -b -n -o $(COV_ABS)/harness $(CURDIR)/harness/*.c 2>/dev/null | awk -v main='$(COV_MAIN)' -v barf='$(COV_BARF)' -v bar=$(COV_BAR) ' \
	    BEGIN { n = split(main, m, " "); for (i = 1; i <= n; i++) want[m[i]] = i } \
	    /^File / { f = $$2; gsub(/\047/, "", f); sub(/.*\//, "", f); sub(/\.c$$/, "", f); cur = (f ~ /\.h$$/ || f ~ /^test_/ || f == "main") ? "" : f; next } \
	    cur != "" && /^Lines executed:/ { split($$2, a, "%"); sub(/.*:/, "", a[1]); l[cur] = a[1]; ln[cur] = $$4; tl += a[1] * $$4 / 100; tn += $$4 } \
	    cur != "" && /^Taken at least once:/ { split($$4, a, "%"); sub(/.*:/, "", a[1]); b[cur] = a[1]; bn[cur] = $$6; tb += a[1] * $$6 / 100; tbn += $$6 } \
	    END { nb = split(barf, bf, " "); for (i = 1; i <= nb; i++) isbar[bf[i]] = 1; \
	          printf "%-16s %8s %6s %8s %6s\n", "file", "lines", "of", "branches", "of"; \
	          for (i = 1; i <= n; i++) { f = m[i]; if (f in l) printf "%-16s %7.1f%% %6d %7.1f%% %6d  <-%s\n", f, l[f], ln[f], b[f], bn[f], \
	              (f in isbar) ? (b[f] + 0 >= bar ? " bar ok" : " BELOW the bar of " bar "%") : "" } \
	          for (f in l) if (!(f in want)) printf "%-16s %7.1f%% %6d %7.1f%% %6d\n", f, l[f], ln[f], b[f], bn[f] | "sort"; \
	          close("sort"); \
	          printf "%-16s %7.1f%% %6d %7.1f%% %6d\n", "total harness/", 100 * tl / tn, tn, 100 * tb / tbn, tbn; \
	          for (i = 1; i <= nb; i++) if ((bf[i] in b) && b[bf[i]] + 0 < bar) print bf[i] > "$(COV_ABS)/gcov/below" }'
	@touch $(COV_B)/gcov/below; for f in $$(cat $(COV_B)/gcov/below); do echo "untaken branches of harness/$$f.c (below the bar; docs/coverage.md):"; \
	    awk -v f=harness/$$f.c '/^ *[-#=0-9*]+: *[0-9]+:/ { src = $$0; sub(/^ *[-#=0-9*]+: */, "", src); split(src, a, ":"); ln = a[1] + 0; sub(/^[0-9]+:/, "", src); next } \
	        /^branch/ && (/never executed/ || /taken 0( |$$)/) && ln != last { printf "  %s:%d:%s\n", f, ln, src; last = ln }' $(COV_B)/gcov/$$f.c.gcov; done; \
	    rm -f $(COV_B)/gcov/below; echo "why the bar files' untaken branches are not taken: docs/coverage.md"

.PHONY: coverage
