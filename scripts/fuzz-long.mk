# fuzz-long.mk: long fuzzing (included by the top Makefile; not in CI).
#
#   make fuzz-long   every parser for FUZZ_LONG_SECONDS (default 600 s = 10 minutes)
#                    each, one after the other, with ASan and UBSan (the flags of
#                    "make fuzz", scripts/cli.mk):
#                      exp  the study-file parser and a small run  (fuzz_exp.c)
#                      ply  the PLY reader alone                   (fuzz_ply.c)
#                      off  the OFF reader alone                   (fuzz_off.c)
#                      obj  the OBJ reader alone                   (fuzz_obj.c)
#                      num  the number parser, declared parameters and estimator
#                           spec lists                             (fuzz_num.c)
#                    Seeds in scripts/fuzz/corpus/NAME/ (corpus/ply, off, obj are
#                    corpus/mesh/ without its format byte: see fuzz_mesh.c),
#                    dictionaries scripts/fuzz/NAME.dict (mesh.dict for the three
#                    readers: edge values LONG_MIN, INT_MAX + 1, 2^64, 1e400, 1e-400,
#                    subnormals, OFF BINARY, line continuations, ...).  Prints the
#                    execution count of each; a crash leaves its input in
#                    FUZZ_LONG_B/crashes/ and makes the target fail.
#                    FUZZ_LONG_NAMES picks the parsers, FUZZ_LONG_B / FUZZ_LONG_BIN
#                    the build directories (default build-fuzz, bin-fuzz).

FUZZ_LONG_SECONDS ?= 600
FUZZ_LONG_NAMES   ?= exp ply off obj num
FUZZ_LONG_B       ?= build-fuzz
FUZZ_LONG_BIN     ?= bin-fuzz
FUZZ_LONG_CC      ?= clang

fuzz-long:
	@command -v $(FUZZ_LONG_CC) >/dev/null 2>&1 || { echo "fuzz-long: $(FUZZ_LONG_CC) not found;" \
	    "run: apt-get install clang-14 libclang-rt-14-dev (or make fuzz-long FUZZ_LONG_CC=clang-14)" >&2; exit 1; }
	@$(MAKE) --no-print-directory B=$(FUZZ_LONG_B) BIN=$(FUZZ_LONG_BIN) CC=$(FUZZ_LONG_CC) OPT='-O1 -g' \
	    EXTRA_CFLAGS='-fsanitize=fuzzer-no-link $(FUZZ_SAN) -Wno-error' \
	    EXTRA_LDFLAGS='-fsanitize=fuzzer $(FUZZ_SAN)' $(FUZZ_LONG_NAMES:%=$(FUZZ_LONG_BIN)/fuzz_%)
	@failed=""; for t in $(FUZZ_LONG_NAMES); do \
	  case $$t in ply|off|obj) dict=mesh ;; *) dict=$$t ;; esac; \
	  mkdir -p $(FUZZ_LONG_B)/corpus-long/$$t $(FUZZ_LONG_B)/crashes; \
	  echo "fuzz-long: fuzz_$$t for $(FUZZ_LONG_SECONDS) s (log: $(FUZZ_LONG_B)/fuzz-long-$$t.log)"; \
	  OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
	  UBSAN_OPTIONS=print_stacktrace=1 \
	  $(FUZZ_LONG_BIN)/fuzz_$$t -max_total_time=$(FUZZ_LONG_SECONDS) -timeout=20 -rss_limit_mb=2048 \
	      -max_len=8192 -dict=scripts/fuzz/$$dict.dict -artifact_prefix=$(FUZZ_LONG_B)/crashes/$$t- \
	      -print_final_stats=1 $(FUZZ_LONG_B)/corpus-long/$$t scripts/fuzz/corpus/$$t \
	      >$(FUZZ_LONG_B)/fuzz-long-$$t.log 2>&1 \
	  || { grep -E -A 12 'ERROR: |runtime error|ALARM' $(FUZZ_LONG_B)/fuzz-long-$$t.log | head -n 40 >&2; \
	       echo "fuzz-long: fuzz_$$t failed; the input is in $(FUZZ_LONG_B)/crashes/ (rerun: $(FUZZ_LONG_BIN)/fuzz_$$t FILE)" >&2; \
	       failed="$$failed $$t"; }; \
	  sed -n 's/^stat::number_of_executed_units: */  runs: /p; s/^stat::new_units_added: */  new inputs: /p' \
	      $(FUZZ_LONG_B)/fuzz-long-$$t.log; \
	done; \
	if [ -n "$$failed" ]; then echo "fuzz-long: problems found by:$$failed" >&2; exit 1; fi
	@echo "fuzz-long: no crash in $(FUZZ_LONG_NAMES) ($(FUZZ_LONG_SECONDS) s each)"

.PHONY: fuzz-long
