# detect.mk - fuzzing of the target detectors (issue 4).
#
#   make fuzz-detect-replay   replay main() of each detector's target over its
#                             corpus tests/fuzz/corpus/<detector> (any C
#                             compiler; part of `make check`)
#   make fuzz-detect FUZZ_DETECT_TIME=60
#                             libFuzzer + ASan/UBSan with clang, that many
#                             seconds per detector (mk/fuzz.mk's `fuzz` with
#                             FUZZ_RUN=detect_*), seeded with the checked-in
#                             corpus; new inputs land in build/fuzz/corpus_detect_<detector>
#   make fuzz-detect-corpus   regenerate the seed corpora with the renderer
FUZZ_DETECT_TIME ?= 60
DETECT_FUZZ := chessboard circles
DETECT_FUZZ_REPLAY := $(patsubst %,$(BUILDDIR)/fuzz/replay_detect_%,$(DETECT_FUZZ))

$(BUILDDIR)/fuzz/replay_detect_%: tests/fuzz/fuzz_detect_%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB) $(LDFLAGS) $(LDLIBS) -o $@

.PHONY: fuzz-detect fuzz-detect-replay fuzz-detect-corpus
fuzz-detect-replay: $(DETECT_FUZZ_REPLAY)
	@for d in $(DETECT_FUZZ); do \
	  $(EXEC) $(BUILDDIR)/fuzz/replay_detect_$$d tests/fuzz/corpus/$$d/* || exit 1; \
	done

fuzz-detect-corpus: $(DETECT_FUZZ_REPLAY)
	@for d in $(DETECT_FUZZ); do \
	  mkdir -p tests/fuzz/corpus/$$d; \
	  $(BUILDDIR)/fuzz/replay_detect_$$d --make-corpus tests/fuzz/corpus/$$d || exit 1; \
	done

# the libFuzzer build and run are mk/fuzz.mk's (`make fuzz` runs these too)
fuzz-detect:
	$(MAKE) --no-print-directory fuzz FUZZ_RUN="$(addprefix detect_,$(DETECT_FUZZ))" FUZZ_TIME=$(FUZZ_DETECT_TIME)


# ---- bench: vvs_detect_chessboard vs OpenCV on the same rendered frames ----
#   make bench-detect   wall time and accuracy over 168 frames, then the
#                       instructions of each detector alone (callgrind, over
#                       BENCH_DETECT_CG_FRAMES frames) and their ratio
# Host tool only (OpenCV, valgrind); the library never depends on them.
BENCH_DETECT_DIR := build/bench-detect
BENCH_DETECT_BIN := $(BENCH_DETECT_DIR)/bench_detect
VVS_PKGS_bench-detect := libopencv-dev valgrind pkg-config g++
# callgrind runs: every BENCH_DETECT_CG_STRIDE-th frame of the sweep (all
# tilts and rotations), BENCH_DETECT_CG_FRAMES of them
BENCH_DETECT_CG_FRAMES ?= 12
BENCH_DETECT_CG_STRIDE ?= 14
.PHONY: bench-detect
$(eval $(call vvs_deps,bench-detect))
$(BENCH_DETECT_BIN): tests/bench/detect/bench_detect.cpp $(wildcard src/*.c include/vvs/*.h) | deps-bench-detect
	$(MAKE) --no-print-directory BUILDDIR=$(BENCH_DETECT_DIR)/lib VVS_REAL=double lib
	$(CXX) -O2 -g -std=c++17 -Wall -Wextra -ffp-contract=off -Iinclude \
	  $(patsubst -I%,-isystem %,$(filter -I%,$(shell pkg-config --cflags opencv4 2>/dev/null))) \
	  $< $(BENCH_DETECT_DIR)/lib/libvvs.a -lopencv_calib3d -lopencv_imgproc -lopencv_core -lm -o $@
bench-detect: $(BENCH_DETECT_BIN)
	$(BENCH_DETECT_BIN)
	@cd $(BENCH_DETECT_DIR) && for d in vvs opencv; do \
	  valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file=cg.$$d ./bench_detect \
	    --frames $(BENCH_DETECT_CG_FRAMES) --stride $(BENCH_DETECT_CG_STRIDE) --only $$d --quiet >/dev/null 2>cg.$$d.log || exit 1; \
	done; \
	v=$$(awk '/^summary:/{print $$2}' cg.vvs); o=$$(awk '/^summary:/{print $$2}' cg.opencv); \
	echo "instructions per frame ($(BENCH_DETECT_CG_FRAMES) frames, every $(BENCH_DETECT_CG_STRIDE)th, callgrind): vvs $$((v / $(BENCH_DETECT_CG_FRAMES))), OpenCV $$((o / $(BENCH_DETECT_CG_FRAMES))), ratio 1/$$((o / (v > 0 ? v : 1)))"
