# bench.mk - vvs against OpenCV and ViSP on the same synthetic problems
# (issue 3).  Host tool only: the library never depends on OpenCV or ViSP.
#
#   make bench          install the peers when missing, build, run every cell
#                       (wall time, then callgrind), print the table and write
#                       build/bench/results.md  (about 10-13 min on 2 cores)
#   make bench-smoke    a few cells end to end (about 1 min), results in
#                       build/bench/smoke/; fails if a vvs run fails
#   make bench-publish  copy build/bench/results.md to tests/bench/RESULTS.md
#   make bench-profile  callgrind_annotate of vvs's pose (board N=54, guess)
#                       and calibration (brown, 20 views) dumps of the last run
#
# Knobs: BENCH_TRIALS=16 (poses per pose cell), BENCH_FILTER="pose board"
# (cells whose name contains it), BENCH_MAX_CALL_S=45, BENCH_CG_RUN_S=25,
# BENCH_CG_SLOWDOWN=60 (see tests/bench/main.cpp), BENCH_MACHINE="label".
# The bench has its own build directory (build/bench): the library is built
# there by a sub-make in double precision with the default flags.

BENCH_DIR := build/bench
BENCH_LIBDIR := $(BENCH_DIR)/lib
BENCH_SRC := $(sort $(wildcard tests/bench/*.cpp))
BENCH_OBJ := $(patsubst tests/bench/%.cpp,$(BENCH_DIR)/obj/%.o,$(BENCH_SRC))
BENCH_BIN := $(BENCH_DIR)/vvsbench
# preloaded into the callgrind run only: see tests/bench/hwy_shim.c
BENCH_SHIM := $(BENCH_DIR)/libhwyshim.so
VVS_PKGS_bench := libopencv-dev libvisp-dev valgrind pkg-config g++
# peers' headers as system headers (their warnings are not ours); evaluated
# only when a bench rule runs, after deps-bench has installed them
BENCH_PEER_CFLAGS = $(patsubst -I%,-isystem %,$(filter -I%,$(shell pkg-config --cflags visp opencv4 2>/dev/null)))
BENCH_CXXFLAGS := -O2 -g -std=c++17 -Wall -Wextra -Wshadow -ffp-contract=off
BENCH_LDLIBS := -Wl,--as-needed -lvisp_vision -lvisp_core -lopencv_calib3d -lopencv_core -lm
# the peers single-threaded (the program also calls cv::setNumThreads(0))
BENCH_ENV := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
BENCH_VALGRIND := valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no
BENCH_FILTER ?=
BENCH_MACHINE ?=
BENCH_SEL = $(if $(BENCH_FILTER),--filter "$(BENCH_FILTER)")

.PHONY: bench bench-smoke bench-build bench-publish bench-profile


$(eval $(call vvs_deps,bench))

# the core and the host helpers (synth.c) in the bench's own build dir, by a
# sub-make whose BUILDDIR is that dir (there the top Makefile's rules apply)
ifneq ($(BUILDDIR),$(BENCH_LIBDIR))
$(BENCH_LIBDIR)/libvvs.a $(BENCH_LIBDIR)/libvvs_host.a: FORCE_BENCH_LIB
	+@$(MAKE) --no-print-directory BUILDDIR=$(BENCH_LIBDIR) VVS_REAL=double DEBUG=0 SAN=0 \
	  $(BENCH_LIBDIR)/libvvs.a $(BENCH_LIBDIR)/libvvs_host.a
.PHONY: FORCE_BENCH_LIB
FORCE_BENCH_LIB:
endif

$(BENCH_DIR)/obj/%.o: tests/bench/%.cpp | deps-bench
	@mkdir -p $(dir $@)
	$(CXX) $(VVS_CFLAGS) $(BENCH_PEER_CFLAGS) $(BENCH_CXXFLAGS) -MMD -MP -c $< -o $@

$(BENCH_BIN): $(BENCH_OBJ) $(BENCH_LIBDIR)/libvvs_host.a $(BENCH_LIBDIR)/libvvs.a
	$(CXX) $(BENCH_CXXFLAGS) $(BENCH_OBJ) $(BENCH_LIBDIR)/libvvs_host.a $(BENCH_LIBDIR)/libvvs.a $(BENCH_LDLIBS) -o $@

$(BENCH_SHIM): tests/bench/hwy_shim.c
	@mkdir -p $(dir $@)
	$(CC) -shared -fPIC -O2 -Wall $< -o $@

bench-build: deps-bench
	+@$(MAKE) --no-print-directory $(BENCH_BIN) $(BENCH_SHIM)

# $(call bench_run,outdir,extra args,command label)
define bench_run
	@mkdir -p $(1) && rm -rf $(1)/cg && mkdir -p $(1)/cg
	@echo "== bench: wall time ($(1)/times.tsv)"
	$(BENCH_ENV) $(BENCH_BIN) time $(2) --out $(1)/times.tsv 2>$(1)/time.log
	@echo "== bench: callgrind instruction counts ($(1)/cg)"
	$(BENCH_ENV) LD_PRELOAD=$(abspath $(BENCH_SHIM)) $(BENCH_VALGRIND) --callgrind-out-file=$(1)/cg/callgrind.out.%p \
	  $(BENCH_BIN) cg $(2) --times $(1)/times.tsv --out $(1)/cg.tsv 2>$(1)/cg.log
	$(BENCH_BIN) report --times $(1)/times.tsv --cg $(1)/cg.tsv --cgdir $(1)/cg --md $(1)/results.md \
	  --command "$(3)" $(if $(BENCH_MACHINE),--machine "$(BENCH_MACHINE)") $(4)
endef

bench: bench-build bench-detect
	$(call bench_run,$(BENCH_DIR),$(BENCH_SEL),make bench$(if $(BENCH_FILTER), BENCH_FILTER="$(BENCH_FILTER)"))
	@echo "bench: table in $(BENCH_DIR)/results.md (make bench-publish copies it to tests/bench/RESULTS.md)"

bench-smoke: bench-build
	$(call bench_run,$(BENCH_DIR)/smoke,--smoke,make bench-smoke,--strict >/dev/null)
	@echo "bench-smoke: passed ($(BENCH_DIR)/smoke/results.md)"

bench-publish:
	@test -f $(BENCH_DIR)/results.md || { echo "bench-publish: run make bench first"; exit 1; }
	cp $(BENCH_DIR)/results.md tests/bench/RESULTS.md

# The run labels of vvs's dumps come from cg.tsv (label, cell, contender).
# A dump's first line "calls=0" is the call into the measured region made
# before the counters were zeroed; callgrind_annotate 3.19 counts its
# inclusive cost as the caller's self cost, so it is dropped first.
BENCH_PROFILE_RUNS := "pose board N=54	vvs_pose_solve" "pose rig N=192	vvs_pose_solve" \
  "pose board N=54	vvs_pose_estimate" "pose rig N=192	vvs_pose_estimate" \
  "calib brown 20v 0.5px	vvs_calibrate brown"
bench-profile:
	@test -f $(BENCH_DIR)/cg.tsv || { echo "bench-profile: run make bench first"; exit 1; }
	@for sel in $(BENCH_PROFILE_RUNS); do \
	  lab=$$(grep -F "$$sel" $(BENCH_DIR)/cg.tsv | cut -f1 | head -1); \
	  f=$$(grep -l "Client Request: $$lab$$" $(BENCH_DIR)/cg/callgrind.out.* 2>/dev/null | head -1); \
	  echo "== $$sel ($$lab, $$f)"; \
	  [ -n "$$f" ] || continue; \
	  awk '/^calls=0 /{getline; next} {print}' $$f > $(BENCH_DIR)/profile.tmp; \
	  callgrind_annotate --inclusive=no $(BENCH_DIR)/profile.tmp | sed -n '/^Ir  *file:function/,/^$$/p' | head -16; \
	done; rm -f $(BENCH_DIR)/profile.tmp

-include $(BENCH_OBJ:.o=.d)
