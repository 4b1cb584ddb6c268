# Makefile for the curvature harness (GNU Make, non-recursive).
#
#   make              build bin/harness (installs Debian packages first when root)
#   make test         build and run the tests (ends with "N passed, N failed")
#   make reproduce    run every study in experiments/, tables and figures in results/
#   make figures      redraw the figures from existing tables
#   make clean        remove build/ and bin/;  make distclean also removes results
#
# Results are a data flow: cell -> table -> figure.  A cell is one estimator on one
# study (results/cells/STUDY/SPEC.cell): a per-vertex store of estimates, errors,
# flags and local mesh quality (harness/store.h), with its timings in SPEC.cell.time;
# it depends on the study keys that shape its numbers (a key stamp written by
# "harness plan"), the objects of that estimator, of its normal source, of the
# surfaces and samplers, and on the numeric core.  So changing one estimator
# reruns only its cells, and tables (rows, masks, histograms, the angle table)
# are computed from the stores: a new metric or mask reruns no estimator.

# ---- settings ---------------------------------------------------------------
CC       ?= cc
OPT      ?= -O2 -g
B        ?= build
BIN      ?= bin
WARN     := -std=c11 -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
            -Wno-unknown-pragmas
# Deferred (=): evaluated after scripts/setup.sh has installed GSL and pkg-config.
GSL_CFLAGS = $(shell pkg-config --cflags gsl)
GSL_LIBS   = $(shell pkg-config --libs gsl)
CPPFLAGS += -D_DEFAULT_SOURCE
CFLAGS   += $(OPT) -fopenmp $(EXTRA_CFLAGS)
LDFLAGS  += -fopenmp $(EXTRA_LDFLAGS)
LDLIBS    = $(GSL_LIBS) -lqhull_r -lm

# ---- sources: found by wildcard, never listed --------------------------------
obj       = $(patsubst %.c,$(B)/%.o,$1)
CORE_SRC := $(filter-out harness/main.c harness/test_%.c,$(wildcard harness/*.c harness/samplers/*.c))
SURF_SRC := $(filter-out surfaces/test_%.c,$(wildcard surfaces/*.c))
EST_SRC  := $(filter-out estimators/test_%.c,$(wildcard estimators/*.c))
TEST_SRC := $(wildcard harness/test_*.c surfaces/test_*.c estimators/test_*.c)
LIB_OBJ  := $(call obj,$(CORE_SRC) $(SURF_SRC) $(EST_SRC))
RUN_OBJ  := $(call obj,$(CORE_SRC))

# ---- set-up: Debian packages (libgsl-dev, gnuplot-nox, pkg-config) -----------
$(B)/.setup-ok: scripts/setup.sh
	@mkdir -p $(@D)
	@sh scripts/setup.sh
	@touch $@

# ---- compile and link --------------------------------------------------------
$(B)/%.o: %.c | $(B)/.setup-ok
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(GSL_CFLAGS) $(WARN) $(CFLAGS) -MMD -MP -c $< -o $@
-include $(wildcard $(B)/*/*.d $(B)/*/*/*.d)
# The build id of the per-vertex stores (harness/store.c) hashes the compiler and
# these flags, so a cell written by a differently built harness is refused.
$(B)/harness/store.o: CPPFLAGS += -DHX_BUILD_FLAGS='"$(OPT) $(EXTRA_CFLAGS)"'

$(BIN)/harness: $(B)/harness/main.o $(LIB_OBJ)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(LDLIBS) -o $@
$(BIN)/test: $(call obj,$(TEST_SRC)) $(LIB_OBJ)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(LDLIBS) -o $@

# ---- the plan, read from experiments/*.exp ------------------------------------
# make's view of the studies comes from the harness's own parser, never from sed:
# "harness plan" (harness/cmd_plan.c) writes $(B)/plan.mk with, per study, its
# cells (each cell's file, the spec it runs and its exact prerequisites), its
# table and side table, figure, dump and mesh figure and title, and the rules for
# all of them; and per cell a key stamp results/cells/STUDY/SPEC.key with the
# study keys that shape that cell's numbers (plus table.stamp: layout and specs,
# and figure.stamp: plot and title), each rewritten only when its content
# changes.  plan.mk is remade when a study file or the harness changes (or a
# study or a stamp is missing) and make then restarts to read it, so it works
# from a fresh clone.  It is read only for the goals that need it (PLAN_GOALS):
# "make", "make test" and "make clean" never build or run the harness for it.
EXP_FILES  := $(sort $(wildcard experiments/*.exp))
EXPS       := $(basename $(notdir $(EXP_FILES)))
PLAN_GOALS := reproduce figures freeze plan results/%

# The numeric core: every object of the harness that computes a cell's numbers
# (meshes, the sampler table and the samplers' shared code, truth, metrics, the
# runner and the study parser, numbers and parameters, mesh quality, the mesh
# cache, the estimators' shared kernels fan/cotan/fit/lsq/stablew/tquad, the
# registries, hx's allocation and GSL error handler).  It is the library minus
# what does not change numbers (NOT_NUMERIC: command line, progress, output, mesh
# I/O, tables; docs are not in the library) minus the plugins (PLUGIN_SRC: one
# file per estimator, surface or sampler; a plugin file with its own header, such
# as samplers/grid.c or samplers/pointset.c, is shared code and stays in the
# core).  A cell depends on the core plus the objects of its own estimator,
# normal source, surface(s) and sampler(s), so a new file is in the core until
# it is listed here: it can rerun too much, never too little.  (table.c is out,
# but the cells' column header it declares is in every key stamp.)
NOT_NUMERIC  := harness/cli.c harness/cli_mesh.c $(wildcard harness/cmd_*.c) harness/progress.c \
                harness/out.c harness/meshio.c $(filter-out harness/mesh_cache.c,$(wildcard harness/mesh_*.c)) \
                harness/table.c harness/orders.c harness/provenance.c harness/colormap.c harness/closest.c \
                harness/dump.c
PLUGIN_SRC   := $(filter-out %/registry.c $(patsubst %.h,%.c,$(wildcard estimators/*.h surfaces/*.h \
                    harness/samplers/*.h)),$(EST_SRC) $(SURF_SRC) $(wildcard harness/samplers/*.c))
NUMERIC_CORE := $(call obj,$(filter-out $(NOT_NUMERIC) $(PLUGIN_SRC),$(CORE_SRC) $(SURF_SRC) $(EST_SRC)))
# gnuplot scripts that the figure scripts load.
GP_LIB       := $(wildcard scripts/style.gp scripts/panels.gp) $(B)/harness/cmd_plot.o

ifneq ($(filter $(PLAN_GOALS),$(MAKECMDGOALS)),)
include $(B)/plan.mk
endif
# The mesh pictures' rules in plan.mk name scripts/meshcolor.gp but not the code
# that draws them: a change to "harness picture" (or to the figure helpers of
# cmd_plot.c it uses) redraws them too.
GP_PICTURE   := $(B)/harness/cmd_picture.o $(B)/harness/cmd_plot.o
ifneq ($(strip $(PLAN_MESHFIGS)),)
$(PLAN_MESHFIGS): $(GP_PICTURE)
endif
# Remade (once per make run) also when a study was added or removed or a stamp is
# missing (after "make distclean"); "make plan" remakes it by hand.
plan_stale = $(strip $(if $(MAKE_RESTARTS),,$(filter-out $(PLAN_EXPS),$(EXPS)) $(filter-out $(EXPS),$(PLAN_EXPS)) \
             $(filter-out $(wildcard $(PLAN_STAMPS)),$(PLAN_STAMPS))))
$(B)/plan.mk: $(EXP_FILES) $(BIN)/harness $(if $(plan_stale),plan-force)
	$(BIN)/harness plan -o $@ $(EXP_FILES)
plan: $(B)/plan.mk
plan-force:

# ---- results: cell -> table -> figure ---------------------------------------
# The rules are in $(B)/plan.mk; their commands are these.  A cell's rule reads
#   results/cells/STUDY/SPEC.cell: results/cells/STUDY/SPEC.key $(B)/estimators/EST.o
#       [$(B)/estimators/NORMAL.o] $(B)/surfaces/SURF.o ... $(B)/harness/samplers/SAMPLER.o ...
#       $(NUMERIC_CORE) | $(BIN)/harness
# with CELL_EXP, CELL_STUDY and CELL_ONLY (the spec, shell-quoted) set for it.  The
# binary is order-only: relinking it (a new estimator, a CLI change) leaves cells
# fresh.  CELL_RUNNER prefixes every cell command (empty: run here), e.g.
# make reproduce CELL_RUNNER='srun -n1 -c2' (README); OMP_WAIT_POLICY is set by
# env inside the command, so it reaches a remote host too.
.DELETE_ON_ERROR:
CELL_RUNNER ?=
define cell_cmd
@mkdir -p $(@D)
$(CELL_RUNNER) env OMP_WAIT_POLICY=passive $(BIN)/harness run $(CELL_EXP) --only $(CELL_ONLY) --cell $@ \
    --mesh-cache results/cells/$(CELL_STUDY)/meshes
endef
# A table (and its side table: TABLE-long.tsv or TABLE-stats.tsv) on its cells and
# table.stamp; a figure on the table, its script, $(GP_LIB) and figure.stamp.
table_cmd   = $(BIN)/harness table --study $($1.exp) -o $($1.table) $($1.cells)
# Figures go through "harness plot" / "harness picture" (harness/cmd_plot.c,
# cmd_picture.c), the same path as a user's plot; they write PNG and PDF atomically.
figure_cmd  = $(BIN)/harness plot $($1.table) --layout $($1.plot) --title $($1.title) -o $@
# The vertex dump (CELL.vtx) of each of the study's "dump" specs is computed from its
# cell's store ("harness dump", harness/dump.c; no estimator runs), on mesh
# STUDY.dumpmesh; TABLE-mesh.tsv describes that mesh (for the report's caption);
# the picture draws one panel per dump on one colour scale.
dump_cmd     = $(BIN)/harness dump $< --mesh $($1.dumpmesh) -o $@
meshinfo_cmd = $(BIN)/harness dump $< --mesh $($1.dumpmesh) --info $@
meshfig_cmd  = $(BIN)/harness picture $($1.dumpvtx) --title $($1.meshtitle) -o $@

# The report: the templates scripts/report/*.md.in filled from the tables by
# "harness report" (cmd_report.c; the language: scripts/report/README.md).
results/REPORT.md: $(PLAN_TABLES) $(PLAN_FIGURES) $(PLAN_MESHFIGS) $(wildcard scripts/report/*.md.in) \
                   $(wildcard results/reference/paper/*.tsv) $(BIN)/harness
	$(BIN)/harness report --templates scripts/report --results results -o $@

# Naming the cells keeps them: they are the cache, not intermediates.
reproduce: $(PLAN_CELLS) $(PLAN_TABLES) $(PLAN_FIGURES) $(PLAN_MESHFIGS) results/REPORT.md | $(BIN)/harness
	@$(BIN)/harness orders $(PLAN_LONGTABS)
	@echo "tables: $(PLAN_TABLES)"
	@echo "figures: $(PLAN_FIGURES) $(PLAN_MESHFIGS)"
	@echo "report: results/REPORT.md"
figures:
	@for t in $(PLAN_TABLES); do [ -f $$t ] || { echo "figures: $$t missing; run 'make reproduce'" >&2; exit 1; }; done
	@$(MAKE) --no-print-directory $(addprefix -W ,$(PLAN_TABLES) $(PLAN_DUMPCELLS)) $(PLAN_FIGURES) $(PLAN_MESHFIGS)

# ---- the frozen reference set (read by the regress test group) ----------------
REF_STUDIES := table1 fig4-bottom normals
freeze: $(REF_STUDIES:%=results/%.tsv)
	@mkdir -p results/reference
	cp $^ results/reference/
	@echo "froze $^ into results/reference/ (commit them to make the change of science official)"

# ---- tests -------------------------------------------------------------------
check-registry:                 # estimators/NAME.c <-> EST(NAME, ...) in list.h; same for surfaces and samplers
	@for d in estimators:EST surfaces:SURF; do dir=$${d%%:*}; mac=$${d##*:}; \
	  ls $$dir/*.c | sed 's|.*/||; s|\.c$$||' | grep -v -e '^registry$$' -e '^test_' | sort > $(B)/$$dir-files; \
	  sed -n "s/^$$mac(\([a-z0-9_]*\).*/\1/p" $$dir/list.h | sort > $(B)/$$dir-list; \
	  diff $(B)/$$dir-files $(B)/$$dir-list >/dev/null || { echo "$$dir/list.h and $$dir/*.c disagree:" >&2; \
	    diff $(B)/$$dir-files $(B)/$$dir-list >&2; exit 1; }; done
	@grep -l '^const sampler samp_' harness/samplers/*.c | sed 's|.*/||; s|\.c$$||' | sort > $(B)/samplers-files; \
	  sed -n 's/^SAMP(\([a-z0-9_]*\)).*/\1/p' harness/samplers/list.h | sort > $(B)/samplers-list; \
	  diff $(B)/samplers-files $(B)/samplers-list >/dev/null || { echo "harness/samplers/list.h and the samplers disagree:" >&2; \
	    diff $(B)/samplers-files $(B)/samplers-list >&2; exit 1; }
test: $(BIN)/test $(BIN)/harness
	@$(MAKE) --no-print-directory check-registry
	@$(MAKE) --no-print-directory B=$(B) BIN=$(BIN) tutorial-test
	$(BIN)/test
check: test
clean:
	rm -rf $(B) $(BIN)
distclean: clean
	rm -rf results/cells results/*.tsv results/*.png results/*.pdf results/REPORT.md
all: $(BIN)/harness
.DEFAULT_GOAL := all

# ---- more targets, one fragment per concern (bench, fuzz, sanitize, ...) ------
include $(wildcard scripts/*.mk)
# make peers: peer libraries' rows (scripts/peers/peers.mk, docs/peers.md)
include $(wildcard scripts/peers/peers.mk)
.PHONY: all test check check-registry reproduce figures freeze plan plan-force clean distclean
