# fuzz.mk - fuzz targets: host parsers (.pts, camera YAML), image decoders
# (with libturbojpeg / libpng when mk/tool.mk finds them), target specs, the
# solvers; mk/detect.mk adds the detectors.
#
#   make fuzz-replay          replay main() over tests/fuzz/corpus (any C compiler; runs in check)
#   make fuzz FUZZ_TIME=60    libFuzzer + ASan/UBSan with clang, FUZZ_TIME seconds per target
#                             (every target: $(FUZZ_ALL)); FUZZ_RUN="solver pts" picks some.
#                             A crash, leak, UB report or invariant abort fails the run; the
#                             input lands in $(FUZZ_DIR)/crash_<target>-*, new inputs in
#                             $(FUZZ_DIR)/corpus_<target>, the log in $(FUZZ_DIR)/<target>.log
#   make fuzz-short           the same, FUZZ_SHORT_TIME (10) seconds per target (runs in check)
#   make fuzz-solver-corpus   regenerate tests/fuzz/corpus/solver (seeds checked to solve)
FUZZ_TARGETS := pts camfile image targetspec solver
FUZZ_TIME ?= 60
FUZZ_SHORT_TIME ?= 10
FUZZ_REPLAY := $(patsubst %,$(BUILDDIR)/fuzz/replay_%,$(FUZZ_TARGETS))

$(BUILDDIR)/fuzz/replay_%: tests/fuzz/fuzz_%.c $(HOSTLIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(HOSTLIB) $(LIB) $(LDFLAGS) $(LDLIBS) -o $@

.PHONY: fuzz fuzz-replay fuzz-short fuzz-build fuzz-solver-corpus
fuzz-replay: $(FUZZ_REPLAY)
	@for t in $(FUZZ_TARGETS); do $(EXEC) $(BUILDDIR)/fuzz/replay_$$t tests/fuzz/corpus/*/* || exit 1; done

fuzz-solver-corpus: $(BUILDDIR)/fuzz/replay_solver
	@mkdir -p tests/fuzz/corpus/solver
	$(BUILDDIR)/fuzz/replay_solver --make-corpus tests/fuzz/corpus/solver

# libFuzzer builds: the core and host code are compiled once (instrumented,
# JPEG/PNG decoders included when the tool has them), each target links them.
# UBSan does not recover, so undefined behaviour is a finding, not a log line.
# Recursive (=) variables: tool.mk and detect.mk, included later, extend them.
FUZZ_CC ?= clang
FUZZ_DIR ?= build/fuzz$(if $(filter float,$(VVS_REAL)),-float)
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_CFLAGS = -std=c99 -g -O1 $(FUZZ_SAN) -DVVS_LIBFUZZER $(VVS_CFLAGS) $(IMAGE_IO_DEFS)
FUZZ_ALL = $(FUZZ_TARGETS) $(addprefix detect_,$(DETECT_FUZZ))
FUZZ_RUN ?= $(FUZZ_ALL)
# (the host layer's objects under obj/host/: a /src/ path is the core's)
FUZZ_OBJ = $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(VVS_CORE_SRC:./%=%) $(filter-out src/host/%,$(HOST_SRC))) \
           $(patsubst src/host/%.c,$(FUZZ_DIR)/obj/host/%.o,$(filter src/host/%,$(HOST_SRC)))
FUZZ_BIN = $(patsubst %,$(FUZZ_DIR)/fuzz_%,$(FUZZ_RUN))
# per-target seeds and options (default: tests/fuzz/corpus/<target>, 4 KiB inputs)
FUZZ_SEEDS_detect_chessboard := tests/fuzz/corpus/chessboard
FUZZ_SEEDS_detect_circles := tests/fuzz/corpus/circles
FUZZ_OPTS := -max_len=4096 -timeout=10
FUZZ_OPTS_detect_chessboard := -max_len=300000 -timeout=10
FUZZ_OPTS_detect_circles := -max_len=300000 -timeout=10

# libFuzzer is clang's; the decoders' libraries as for the tool
VVS_PKGS_fuzz := clang libclang-rt-14-dev libturbojpeg0-dev libpng-dev pkg-config
$(eval $(call vvs_deps,fuzz))
$(FUZZ_DIR)/obj/%.o: %.c | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@
$(FUZZ_DIR)/obj/host/%.o: src/host/%.c | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@
$(FUZZ_DIR)/libfuzzvvs.a: $(FUZZ_OBJ)
	rm -f $@ && $(AR) rcs $@ $^
$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_DIR)/libfuzzvvs.a
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer $< $(FUZZ_DIR)/libfuzzvvs.a $(IMAGE_IO_LDLIBS) -lm -o $@

fuzz-build: $(FUZZ_BIN)

# One line per target: libFuzzer's "Done N runs in S second(s)" and the corpus size.
# The targets run side by side under -j (fuzz-short in `make check`: 2 at a
# time on 2 cores, each its FUZZ_TIME of wall clock); every target runs, a
# finding leaves $(FUZZ_DIR)/failed_<target>, and any such file fails the goal.
FUZZ_RUNS = $(addprefix fuzz-run-,$(FUZZ_RUN))
.PHONY: $(FUZZ_RUNS)
fuzz: $(FUZZ_RUNS)
	@failed=$$(cd $(FUZZ_DIR) && ls failed_* 2>/dev/null | sed 's/^failed_//' | tr '\n' ' '); \
	[ -z "$$failed" ] || { echo "fuzz: findings in: $$failed"; exit 1; }

$(FUZZ_RUNS): fuzz-run-%: $(FUZZ_DIR)/fuzz_%
	@t=$*; rm -f $(FUZZ_DIR)/failed_$$t; seeds=tests/fuzz/corpus/$$t; \
	case $$t in detect_chessboard) seeds="$(FUZZ_SEEDS_detect_chessboard)" o="$(FUZZ_OPTS_detect_chessboard)";; \
	  detect_circles) seeds="$(FUZZ_SEEDS_detect_circles)" o="$(FUZZ_OPTS_detect_circles)";; \
	  *) o="$(FUZZ_OPTS)";; esac; \
	dict=""; [ -f tests/fuzz/$$t.dict ] && dict="-dict=tests/fuzz/$$t.dict"; \
	mkdir -p $(FUZZ_DIR)/corpus_$$t; \
	if ! $(FUZZ_DIR)/fuzz_$$t -max_total_time=$(FUZZ_TIME) $$o $$dict \
	    -artifact_prefix=$(FUZZ_DIR)/crash_$$t- $(FUZZ_DIR)/corpus_$$t $$seeds \
	    > $(FUZZ_DIR)/$$t.log 2>&1; then \
	  tail -n 60 $(FUZZ_DIR)/$$t.log; echo "fuzz $$t: FAILED (log $(FUZZ_DIR)/$$t.log)"; \
	  touch $(FUZZ_DIR)/failed_$$t; exit 0; \
	fi; \
	echo "fuzz $$t: $$(grep -a '^Done' $(FUZZ_DIR)/$$t.log | tail -n 1), corpus $$(ls $(FUZZ_DIR)/corpus_$$t | wc -l) files"

fuzz-short:
	$(MAKE) --no-print-directory fuzz FUZZ_TIME=$(FUZZ_SHORT_TIME)

-include $(FUZZ_OBJ:.o=.d)

