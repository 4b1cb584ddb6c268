# hostile.mk: the catalogue of hostile cases (included by the top Makefile).
#
#   make hostile    replay scripts/hostile.sh against bin/harness: broken and lying
#                   mesh files (PLY, OFF, OBJ), bad numbers in every command's options,
#                   disk full (/dev/full as output and as standard output), outputs
#                   that are inputs, modes and links, signals at deterministic points
#                   (out.h's HX_TEST_KILL_* hooks), stale temporaries, the mixed state
#                   after a kill between renames, concurrent runs into one output,
#                   libgomp's thread creation failure, the input size cap.  Each case
#                   checks the exit status, a one-line message naming the file / line
#                   / option / value, every previous output byte-identical and no
#                   temporary left.  Last line "N passed, N failed"; one to three
#                   minutes (249 cases).
#                   HOSTILE_ONLY=word runs the cases whose name contains word,
#                   HOSTILE_VERBOSE=1 lists the passing ones too.

hostile: $(BIN)/harness
	@sh scripts/hostile.sh $(BIN)/harness

.PHONY: hostile
