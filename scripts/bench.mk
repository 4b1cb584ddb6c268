# bench.mk: the benchmark (issue 7) and the fine Figure 4 study; included by the Makefile.
#
#   make bench            speed and memory of every estimator on 1e4 .. 1e7 vertices
#                         (median, min, max and quartiles of the runs: >= 5 for every
#                         row a target of the performance issue judges, at 1e7 too, and
#                         for issue 7's below 1e7 (3 at 1e7); 3 for the other rows from
#                         1e6 on, as many as fit the 6 s budget (at least one) for the
#                         estimators no target judges and for the samplers, 1 for the
#                         estimators' all-threads rows at 1e7; the touch floor; every
#                         sampler's sample+build at 1e5 and 1e6):
#                         results/bench.tsv, results/bench.png/.pdf, results/bench-table1.tsv
#                         (Table 1's timing column); exponents and targets (at 1e6 and
#                         1e7) on stdout; 352 s near idle (load about 1) in a whole make
#                         bench on a fresh clone (the previous plan: 479-580 s near idle,
#                         721 s at a load of 5-7; the one before it 1513 s at 4-6)
#   (then, when the peers are installed, make bench-peers: scripts/peers/peers.mk)
#   make bench-peers      the peers (CGAL jets, VTK vtkCurvatures, MeshLab's curvature
#                         filters) timed beside our estimators of the comparable pairs
#                         on the same ~1e6-vertex perturbed exp graph and torus, in the
#                         same run, after the bench's own table: results/bench-peers.tsv
#                         (peer / ours ratio of the medians, runs, spreads max/min, RMS
#                         errors, status) and results/bench-peers.png/.pdf (time per
#                         vertex against RMS error on the exp graph).  What is timed: ours
#                         by "bin/bench --mesh FILE" (compute alone, one thread, wall
#                         clock, 5 runs); CGAL the driver's steady_clock sum over its
#                         Monge_via_jet_fitting calls on every 20th vertex
#                         (BENCH_PEERS_CGAL_STRIDE; 5 passes in one process); VTK
#                         vtkCurvatures.Update() (5 runs in one process); MeshLab, which
#                         has no timer, (wall(C filters) - median wall(no filter)) / C,
#                         C = 3 (BENCH_PEERS_MESHLAB_COPIES).  The
#                         peers' timers are wall clocks, so ours is wall too here (CPU in
#                         results/bench.tsv); under load both are upper bounds, and the
#                         ratios hold only when the load was steady (the table header
#                         has the load average before and after).  Without the peers it
#                         prints one line saying they were skipped (docs/peers.md).
#                         It took 179 s at 1e6 vertices near idle (210-223 s with C = 5;
#                         301 s at a load of 2-4; the old scheme, 5 CGAL processes and
#                         10 MeshLab runs per surface: 1164 s at 3.7-4.0); the whole make
#                         bench 579 s (9.7 minutes) near idle on a fresh clone, build
#                         included (738-805 s with the previous plan, 1025 s loaded);
#                         the timing of CGAL on a
#                         subset is measured against the full run in docs/peers.md;
#                         BENCH_PEERS_SURFACES=expgraph halves the peer part
#   make reproduce-fine   Figure 4 top extended to h = 0.002, 0.001 (3 and 12 million
#                         vertices): results/fig4-fine.tsv, results/fig4-fine.png/.pdf
#
# bin/bench has its own main (scripts/bench_main.c, compiled by the pattern rule of the
# Makefile); it links every library object but not harness/main.o.  Both targets are
# outside "make reproduce": the bench measures this machine, and the fine study is
# scripts/fig4-fine.exp, not experiments/, so that reproduce does not run it.
# BENCH_FLAGS passes options to bin/bench, e.g. make bench BENCH_FLAGS='--sizes 1e4,1e5',
# BENCH_FLAGS='--sampler delaunay' (the estimators on another sampler's mesh) or
# BENCH_FLAGS='--no-samplers'.
#
# BENCH_ENV: both run with glibc's malloc asking for transparent huge pages
# (madvise(MADV_HUGEPAGE) on large blocks).  On this VM a first touch of a 4 KB page
# costs about 10 us (0.4 us per 4 KB with 2 MB pages), which made page faults half
# of the time of sampling a mesh.  make bench BENCH_ENV= measures without it; the
# table header records the setting.  Both programs also keep freed blocks of up to
# 32 MB for reuse (hx_malloc_reuse, harness/hx.h), as a study reuses them across its
# sizes and seeds: without that, sample+build at 1e5 vertices (blocks under the huge
# page threshold, given back and faulted in again on every run) took 155 ns per
# vertex against 95 at 1e6, and the fitted exponent over 1e5 .. 1e7 was 0.886.

BENCH_FLAGS ?=
BENCH_ENV   ?= GLIBC_TUNABLES=glibc.malloc.hugetlb=1
FINE_EXP    := scripts/fig4-fine.exp
FINE_EST    := tangent cotan_mixed cotan_voronoi

$(BIN)/bench: $(B)/scripts/bench_main.o $(LIB_OBJ)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(LDLIBS) -o $@
# (the commit and flags of the "# provenance:" line of bench --mesh tables; spelled
# out because provenance.mk, which names it PROV_OBJ, is included after this file)
$(BIN)/bench: $(B)/gen/provenance_build.o

# A benchmark measures the machine now: "make bench" always reruns it (FORCE);
# "make bench-figure" redraws the figure from the existing table.
results/bench.tsv: $(BIN)/bench FORCE
	@mkdir -p $(@D)
	$(BENCH_ENV) $(BIN)/bench -o $@ --table1 experiments/table1.exp \
	    --table1-out results/bench-table1.tsv $(BENCH_FLAGS)
results/bench.png: results/bench.tsv scripts/bench.gp
	gnuplot -c scripts/bench.gp $< $@.tmp.png $(@:.png=.pdf).tmp.pdf \
	    "time per vertex, expgraph rho = 0.3" && mv $@.tmp.png $@ && mv $(@:.png=.pdf).tmp.pdf $(@:.png=.pdf)
bench: results/bench.tsv results/bench.png
bench-figure:
	@test -f results/bench.tsv || { echo "bench-figure: results/bench.tsv missing; run 'make bench'" >&2; exit 1; }
	gnuplot -c scripts/bench.gp results/bench.tsv results/bench.png results/bench.pdf \
	    "time per vertex, expgraph rho = 0.3"
FORCE:

# The fine study runs in one process (each mesh sampled once for the three estimators).
results/fig4-fine.tsv: $(FINE_EXP) $(RUN_OBJ) $(B)/surfaces/expgraph.o \
                       $(FINE_EST:%=$(B)/estimators/%.o) | $(BIN)/harness
	@mkdir -p $(@D)
	$(BENCH_ENV) $(BIN)/harness run $< -o $@
results/fig4-fine.png: results/fig4-fine.tsv scripts/convergence.gp
	gnuplot -c scripts/convergence.gp $< $@.tmp.png $(@:.png=.pdf).tmp.pdf \
	    "$(shell sed -n 's/^title[ 	]*=[ 	]*//p' $(FINE_EXP))" \
	    && mv $@.tmp.png $@ && mv $(@:.png=.pdf).tmp.pdf $(@:.png=.pdf)
reproduce-fine: results/fig4-fine.tsv results/fig4-fine.png | $(BIN)/harness
	@$(BIN)/harness orders results/fig4-fine.tsv
	@echo "results: results/fig4-fine.tsv and figure results/fig4-fine.png"

.PHONY: bench bench-figure reproduce-fine FORCE

# make bench-memory: issue 16's memory targets, measured (not in make test: about
# 10 minutes and 2 GB).  Two studies on the perturbed exp graph at 3163 x 3163 =
# 10,004,569 vertices, each run as "harness run STUDY -o TABLE" (the study path:
# stores to temporary files, rows from them) under a peak-RSS probe (python3's
# getrusage of the child, the figure /usr/bin/time -v prints as "Maximum resident
# set size"): an H study (tangent with the exact normal and cotan_mixed, one
# thread) against MEM_H_KB, and the tensor study (every estimator of
# experiments/tensor-convergence.exp, listed in MEM_TENSOR, H K theta, exact
# normals, two threads) against MEM_T_KB; one pass/fail line each, the tables and
# logs in MEM_DIR, and a non-zero status when a study fails or exceeds its limit.
# The memory model behind the figures: docs/metrics.md, "Memory of a run".
MEM_DIR    ?= /tmp/hx-bench-memory
MEM_GRID   ?= 3163x3163
MEM_H_KB   ?= 1200000
MEM_T_KB   ?= 2000000
MEM_TENSOR := taubin taubin_quad taubin_quad_beta gi_cubic rusinkiewicz quadric jet2 jet3 iccm stable_tensor euler_fit
MEM_PROBE  := python3 -c 'import resource, subprocess, sys; \
    rc = subprocess.call(sys.argv[2:], stdout=subprocess.DEVNULL, stderr=open(sys.argv[1], "w")); \
    print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(rc)'
bench-memory: $(BIN)/harness
	@rm -rf $(MEM_DIR) && mkdir -p $(MEM_DIR)
	@printf 'surface = expgraph\ngrid = $(MEM_GRID)\nrho = 0.3\nestimators = tangent cotan_mixed\nnormals = exact\nquantities = H\nthreads = 1\n' >$(MEM_DIR)/H.exp
	@printf 'surface = expgraph\ngrid = $(MEM_GRID)\nrho = 0.3\nestimators = $(MEM_TENSOR)\nnormals = exact\nquantities = H K theta\numbilic = 1e-3\nthreads = 2\n' >$(MEM_DIR)/tensor.exp
	@fail=0; for s in H:$(MEM_H_KB) tensor:$(MEM_T_KB); do n=$${s%%:*}; lim=$${s#*:}; \
	    t0=$$(date +%s); \
	    kb=$$($(MEM_PROBE) $(MEM_DIR)/$$n.log $(BIN)/harness run $(MEM_DIR)/$$n.exp -o $(MEM_DIR)/$$n.tsv --quiet); \
	    rc=$$?; t1=$$(date +%s); \
	    if [ $$rc -ne 0 ]; then echo "bench-memory: $$n study FAILED (exit $$rc; $(MEM_DIR)/$$n.log)"; fail=1; \
	    elif [ "$$kb" -le "$$lim" ]; then echo "bench-memory: $$n study $$kb kB max RSS <= $$lim kB: pass ($$((t1 - t0)) s)"; \
	    else echo "bench-memory: $$n study $$kb kB max RSS > $$lim kB: FAIL ($$((t1 - t0)) s)"; fail=1; fi; \
	done; exit $$fail

.PHONY: bench-memory
