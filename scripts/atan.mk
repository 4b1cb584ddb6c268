# atan.mk: the coefficient generator of harness/fastmath.h's arctangent (included by
# the top Makefile).
#
#   make atan-coefs   build scripts/gen_atan.c into $(BIN)/gen_atan, print its table
#                     (the Chebyshev series of Q(w) = (atan sqrt w - sqrt w) / w^(3/2)
#                     on [0, 0.56^2], degree 13, and its measured truncation error),
#                     and check that harness/fastmath.h's HX_ATAN_C holds exactly
#                     those 14 numbers (exit status 1 and a one-line message if not).

$(BIN)/gen_atan: scripts/gen_atan.c | $(B)/.setup-ok
	@mkdir -p $(@D)
	$(CC) $(WARN) -O2 $< -lm -o $@

atan-coefs: $(BIN)/gen_atan
	@$(BIN)/gen_atan > $(B)/atan-coefs.txt
	@cat $(B)/atan-coefs.txt
	@grep -E '^ +-?[0-9.e-]+,$$' $(B)/atan-coefs.txt > $(B)/atan-coefs.gen
	@sed -n '/^static const double HX_ATAN_C/,/^};/p' harness/fastmath.h | grep -E '^ +-?[0-9.e-]+,$$' > $(B)/atan-coefs.hdr
	@if cmp -s $(B)/atan-coefs.gen $(B)/atan-coefs.hdr; then \
	  echo "atan-coefs: harness/fastmath.h's HX_ATAN_C is this table"; \
	else echo "atan-coefs: harness/fastmath.h's HX_ATAN_C differs from scripts/gen_atan's table" >&2; exit 1; fi

.PHONY: atan-coefs
