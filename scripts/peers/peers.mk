# peers.mk: peer libraries in the studies' tables (included by the top Makefile;
# scripts/peers/, docs/peers.md).
#
#   make peers        install the peers' Debian packages when root (otherwise print
#                     the apt-get line and stop), build the CGAL driver, and write
#                     results/peers-STUDY.tsv for the studies in PEER_STUDIES: CGAL
#                     jets, VTK vtkCurvatures and MeshLab's curvature filters on the
#                     study's own meshes, scored by "harness eval --values"
#   make peers-test   the peers' make-level tests (scripts/peers/test.sh; each case
#                     that needs a peer is reported as skipped when it is missing;
#                     HX_NO_PEERS=1 makes every peer look missing); "make test" runs it
# Besides the tables, results/peer-summary.tsv (not peers-*: the report reads
# those as one table) puts each peer next to our closest
# method in the study's own table (RMS, median, fitted orders, time per vertex;
# "peers.py summary"); the report's peers section (scripts/report/80-peers.md.in)
# is filled from it.
# "make reproduce" writes the same rows (after the study tables, before the report)
# when every peer is installed, and otherwise says that they were skipped and how to
# get them.

# The studies with peer rows (those of them that exist in experiments/).  "make
# reproduce" makes PEER_REPRODUCE_STUDIES' rows (all four) on the meshes of at most
# PEER_REPRODUCE_MAX_VERTICES vertices (fig4-top's h = 0.004, 751751 vertices, gets
# "skipped" rows: CGAL's jets alone take minutes there); "make peers" makes
# PEER_STUDIES (all four) without that limit (PEER_MAX_VERTICES = 0).
# (the longest first, so that "make -j2" runs it beside the three others)
PEER_STUDIES_ALL       := irregular fig4-top tensor-convergence table1
PEER_REPRODUCE_STUDIES ?= $(PEER_STUDIES_ALL)
PEER_REPRODUCE_MAX_VERTICES ?= 200000
ifneq ($(filter reproduce,$(MAKECMDGOALS)),)
PEER_STUDIES ?= $(PEER_REPRODUCE_STUDIES)
PEER_MAX_VERTICES ?= $(PEER_REPRODUCE_MAX_VERTICES)
endif
PEER_STUDIES ?= $(PEER_STUDIES_ALL)
PEER_MAX_VERTICES ?= 0
PEER_STUDIES_HERE := $(patsubst experiments/%.exp,%,$(wildcard $(PEER_STUDIES:%=experiments/%.exp)))
PEER_B       := $(B)/peers
PEER_CGAL    := $(PEER_B)/cgal_jet
PEER_SRC     := scripts/peers/peers.py scripts/peers/vtk_curv.py $(wildcard scripts/peers/meshlab/*.mlx)
PEER_TABLES  := $(PEER_STUDIES_HERE:%=results/peers-%.tsv)
PEER_SUMMARY := results/peer-summary.tsv
CXX          ?= g++
# Meshes above this many vertices get "skipped" MeshLab rows (docs/peers.md).
PEER_MESHLAB_MAX ?= 300000
# The vertex limit the tables were made with: a stamp per value, so that "make peers"
# after "make reproduce" (or another PEER_MAX_VERTICES) remakes the tables.
PEER_LIMIT_STAMP := $(PEER_B)/max-vertices-$(PEER_MAX_VERTICES).stamp

# The CGAL driver: header-only CGAL 5.5 with Eigen for its SVD.
$(PEER_CGAL): scripts/peers/cgal_jet.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -DCGAL_EIGEN3_ENABLED -I/usr/include/eigen3 $< -o $@

# (one work directory per study, so that make -j2 runs two studies apart)
results/peers-%.tsv: experiments/%.exp $(PEER_SRC) $(PEER_CGAL) $(PEER_LIMIT_STAMP) | $(BIN)/harness
	python3 scripts/peers/peers.py run --harness $(BIN)/harness --work $(PEER_B)/work/$* --out results \
	    --cgal $(PEER_CGAL) --meshlab-max-vertices $(PEER_MESHLAB_MAX) --max-vertices $(PEER_MAX_VERTICES) $<
$(PEER_LIMIT_STAMP):
	@mkdir -p $(@D)
	@touch $@

# The side-by-side table, from the peer tables and whatever study tables exist (in
# "make reproduce" they are made first; a study table that is missing gives rows
# saying "no study table (make reproduce)").
$(PEER_SUMMARY): $(PEER_TABLES) scripts/peers/peers.py $(wildcard $(PEER_STUDIES_HERE:%=results/%.tsv)) | $(BIN)/harness
	python3 scripts/peers/peers.py summary --harness $(BIN)/harness --results results -o $@ $(PEER_STUDIES_HERE)

peers-setup:
	@sh scripts/peers/setup.sh
peers: peers-setup $(BIN)/harness
	@$(MAKE) --no-print-directory B=$(B) BIN=$(BIN) $(PEER_TABLES) $(PEER_SUMMARY)
	@echo "peers: $(PEER_TABLES) $(PEER_SUMMARY)"

# In make reproduce: the rows when the peers are installed (after the study tables,
# and the report waits for them), else one line saying so.
ifneq ($(filter reproduce,$(MAKECMDGOALS)),)
PEERS_INSTALLED := $(shell sh scripts/peers/setup.sh --check && echo yes)
ifeq ($(PEERS_INSTALLED),yes)
$(PEER_SUMMARY): $(filter $(PEER_STUDIES_HERE:%=results/%.tsv),$(PLAN_TABLES))
results/REPORT.md: $(PEER_SUMMARY)
reproduce: $(PEER_SUMMARY) peers-partial
else
reproduce: peers-skipped
endif
endif
peers-partial:
	@echo "reproduce: peer rows for $(PEER_STUDIES_HERE) on meshes of at most $(PEER_MAX_VERTICES) vertices;" \
	  "'make peers' adds $(if $(filter-out $(PEER_STUDIES_HERE),$(PEER_STUDIES_ALL)),$(filter-out $(PEER_STUDIES_HERE),$(PEER_STUDIES_ALL)) and )the larger meshes (docs/peers.md)"
peers-skipped:
	@echo "reproduce: peer rows skipped (not installed: $$(sh scripts/peers/setup.sh --missing));" \
	  "get them with 'make peers' (as root it installs them; otherwise it prints the apt-get line)"

peers-test: $(BIN)/harness
	@CXX='$(CXX)' sh scripts/peers/test.sh '$(BIN)' '$(PEER_B)'
test: peers-test

.PHONY: peers peers-setup peers-skipped peers-partial peers-test

# ---- the peers timed beside ours in "make bench" (issue 16, "Side by side"; docs/peers.md
# "Side by side in make bench"; scripts/peers/bench_peers.py) ------------------------
#   make bench-peers        the exp graph and the torus at about BENCH_PEERS_VERTICES
#                           vertices: each peer's own timed call and our estimators of
#                           the comparable pairs, BENCH_PEERS_RUNS runs each, one thread,
#                           on the same mesh; results/bench-peers.tsv (peer / ours ratios,
#                           spreads, RMS errors) and results/bench-peers.png/.pdf (time
#                           per vertex against RMS error on the exp graph).  Without the
#                           peers one line says they were skipped and how to get them.
#   make bench              runs it after its own table and figure (never alongside them:
#                           two timed runs at once on two cores would slow each other)
#   make bench-peers-test   scripts/peers/bench_test.sh (in make test, after peers-test)
BENCH_PEERS_SURFACES ?= expgraph torus
BENCH_PEERS_VERTICES ?= 1e6
BENCH_PEERS_RUNS     ?= 5
# CGAL's jets (~20-50 us per vertex) are timed on every BENCH_PEERS_CGAL_STRIDE-th vertex
# (cgal_jet --subset: one process, the runs as passes after one mesh load; 1 = all)
BENCH_PEERS_CGAL_STRIDE ?= 20
# MeshLab's filters run BENCH_PEERS_MESHLAB_COPIES times in one meshlabserver process per
# timed filter (the time per filter is the difference to a run without it, over that)
BENCH_PEERS_MESHLAB_COPIES ?= 3
# (the CGAL driver's line apart from the run's, so that "make -n bench" runs nothing)
bench-peers: $(BIN)/harness $(BIN)/bench
	@if sh scripts/peers/setup.sh --check; then \
	  $(MAKE) --no-print-directory B=$(B) BIN=$(BIN) $(PEER_CGAL) || exit 1; fi
	$(BENCH_ENV) python3 scripts/peers/bench_peers.py run --if-installed --harness $(BIN)/harness \
	    --bench $(BIN)/bench --cgal $(PEER_CGAL) --work $(PEER_B)/bench --surfaces '$(BENCH_PEERS_SURFACES)' \
	    --vertices $(BENCH_PEERS_VERTICES) --runs $(BENCH_PEERS_RUNS) --cgal-stride $(BENCH_PEERS_CGAL_STRIDE) \
	    --meshlab-copies $(BENCH_PEERS_MESHLAB_COPIES) \
	    -o results/bench-peers.tsv \
	    --figure results/bench-peers.png
bench: bench-peers
ifneq ($(filter bench,$(MAKECMDGOALS)),)
bench-peers: results/bench.png
endif
bench-peers-test: $(BIN)/harness $(BIN)/bench peers-test
	@sh scripts/peers/bench_test.sh '$(BIN)' '$(PEER_B)'
test: bench-peers-test
.PHONY: bench-peers bench-peers-test
