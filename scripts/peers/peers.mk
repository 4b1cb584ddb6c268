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
# reproduce" makes only PEER_REPRODUCE_STUDIES' rows (Table 1: under a minute),
# because MeshLab's process starts make the others take about an hour together;
# "make peers" makes all four (or set PEER_STUDIES).
PEER_STUDIES_ALL       := table1 fig4-top tensor-convergence irregular
PEER_REPRODUCE_STUDIES ?= table1
ifneq ($(filter reproduce,$(MAKECMDGOALS)),)
PEER_STUDIES ?= $(PEER_REPRODUCE_STUDIES)
endif
PEER_STUDIES ?= $(PEER_STUDIES_ALL)
PEER_STUDIES_HERE := $(patsubst experiments/%.exp,%,$(wildcard $(PEER_STUDIES:%=experiments/%.exp)))
PEER_B       := $(B)/peers
PEER_CGAL    := $(PEER_B)/cgal_jet
PEER_SRC     := scripts/peers/peers.py scripts/peers/vtk_curv.py $(wildcard scripts/peers/meshlab/*.mlx)
PEER_TABLES  := $(PEER_STUDIES_HERE:%=results/peers-%.tsv)
PEER_SUMMARY := results/peer-summary.tsv
CXX          ?= g++
# MeshLab's meshlabserver starts about 13 times per mesh; meshes above this many
# vertices get "skipped" MeshLab rows (docs/peers.md).
PEER_MESHLAB_MAX ?= 300000

# The CGAL driver: header-only CGAL 5.5 with Eigen for its SVD.
$(PEER_CGAL): scripts/peers/cgal_jet.cpp
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -O2 -DCGAL_EIGEN3_ENABLED -I/usr/include/eigen3 $< -o $@

# (one work directory per study, so that make -j2 runs two studies apart)
results/peers-%.tsv: experiments/%.exp $(PEER_SRC) $(PEER_CGAL) | $(BIN)/harness
	python3 scripts/peers/peers.py run --harness $(BIN)/harness --work $(PEER_B)/work/$* --out results \
	    --cgal $(PEER_CGAL) --meshlab-max-vertices $(PEER_MESHLAB_MAX) $<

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
	@echo "reproduce: peer rows for $(PEER_STUDIES_HERE) only; 'make peers' adds" \
	  "$(filter-out $(PEER_STUDIES_HERE),$(PEER_STUDIES_ALL)) (about an hour, mostly MeshLab; docs/peers.md)"
peers-skipped:
	@echo "reproduce: peer rows skipped (not installed: $$(sh scripts/peers/setup.sh --missing));" \
	  "get them with 'make peers' (as root it installs them; otherwise it prints the apt-get line)"

peers-test: $(BIN)/harness
	@CXX='$(CXX)' sh scripts/peers/test.sh '$(BIN)' '$(PEER_B)'
test: peers-test

.PHONY: peers peers-setup peers-skipped peers-partial peers-test
