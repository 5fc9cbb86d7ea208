# vvs - GNU make build.  `make help` lists the targets.
#
# Knobs: CROSS_COMPILE=aarch64-linux-gnu-  CC=clang  VVS_REAL=float|double
#        DEBUG=1  SAN=1 (ASan+UBSan)  EXEC="qemu-aarch64 -L ..." (run tests)
#        BUILDDIR=build/...  WERROR=0
CROSS_COMPILE ?=
ifeq ($(origin CC),default)
CC := $(CROSS_COMPILE)gcc
endif
ifeq ($(origin CXX),default)
CXX := $(CROSS_COMPILE)g++
endif
ifeq ($(origin AR),default)
AR := $(CROSS_COMPILE)ar
endif
VVS_REAL ?= double
DEBUG ?= 0
SAN ?= 0
WERROR ?= 1
EXEC ?=

VVS_DIR := .
include vvs.mk
include mk/deps.mk

CCNAME := $(notdir $(firstword $(CC)))
BUILDDIR ?= build/$(CCNAME)-$(VVS_REAL)$(if $(filter 1,$(SAN)),-san)$(if $(filter 1,$(DEBUG)),-dbg)

WARN := -Wall -Wextra -pedantic -Wmissing-prototypes -Wconversion -Wdouble-promotion -Wshadow \
        -Wstrict-prototypes -Wvla -Wundef
ifeq ($(WERROR),1)
WARN += -Werror
endif
OPT := $(if $(filter 1,$(DEBUG)),-O0 -g3,-O2 -g)
ifeq ($(SAN),1)
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
else
SANFLAGS :=
endif
# 64-bit file offsets and inode numbers in the host code on 32-bit Linux
# (armhf): without them stat() and readdir() fail with EOVERFLOW on large
# file systems.  The core does no I/O; this changes nothing there.
CPPFLAGS += $(VVS_CFLAGS) -D_FILE_OFFSET_BITS=64 -MMD -MP
CFLAGS ?= $(OPT)
CFLAGS += -std=c99 $(WARN) $(SANFLAGS) -ffp-contract=off -fno-math-errno
CXXFLAGS ?= $(OPT)
CXXFLAGS += -std=c++17 -Wall -Wextra -Wshadow $(if $(filter 1,$(WERROR)),-Werror) $(SANFLAGS) -ffp-contract=off
LDFLAGS += $(SANFLAGS)
LDLIBS += -lm

LIB := $(BUILDDIR)/libvvs.a
CORE_OBJ := $(call vvs_core_obj,$(BUILDDIR))

# Host layer (src/host/, include/vvs/host/: file formats, may allocate);
# objects under $(BUILDDIR)/host/, not under a /src/ path (that is the core's).
HOST_SRC := $(sort $(wildcard src/host/*.c))
HOST_OBJ := $(patsubst src/host/%.c,$(BUILDDIR)/host/%.o,$(HOST_SRC))
HOSTLIB := $(BUILDDIR)/libvvs_host.a
CLI_SRC := $(sort $(wildcard examples/vvs/*.c))
CLI := $(BUILDDIR)/vvs

# Unit tests: one CMocka executable per tests/unit/<layer>/test_*.c (C) or
# .cpp (C++, Eigen), linked with its layer and those below only: a core test
# links libvvs.a alone, so it cannot lean on the host layer (rules below).
TEST_LAYERS := core host ports
TEST_C := $(sort $(wildcard $(TEST_LAYERS:%=tests/unit/%/test_*.c)))
TEST_CXX := $(sort $(wildcard $(TEST_LAYERS:%=tests/unit/%/test_*.cpp)))
TEST_SUPPORT := $(sort $(wildcard tests/support/*.c))
TEST_SUPPORT_OBJ := $(patsubst %.c,$(BUILDDIR)/%.o,$(TEST_SUPPORT))
TEST_BIN := $(addprefix $(BUILDDIR)/tests/,$(basename $(notdir $(TEST_C) $(TEST_CXX))))
# Shell-driven tests of the tool (skipped under EXEC= cross runs).
TEST_SH := $(if $(EXEC),,$(sort $(wildcard tests/cli/test_*.sh)))
TEST_CPPFLAGS := -Itests/support -I/usr/include/eigen3
TEST_LIBS := -lcmocka -lm

# Module fragments (ports, firmware, cross checks, benchmarks) add their own
# rules and may append to TEST_BIN and TEST_SH; mk/check.mk lists the stages
# of `make check`.
# What the vvs tool links beyond libvvs_host and libvvs (mk/tool.mk fills them).
CLI_EXTRA_LIBS :=
CLI_EXTRA_LDLIBS :=
# Debian packages of the host test suite (clang's runtime is for the
# sanitizers and -fsanitize=fuzzer; python3-opencv for the CLI's cross-checks;
# python3-mrcal, python3-yaml, libvisp-dev and pkg-config for the camera files'
# interop checks, tests/cli/test_camfile_interop.sh).
VVS_PKGS_test := libcmocka-dev libeigen3-dev python3-opencv python3 clang libclang-rt-14-dev g++ \
  python3-mrcal python3-yaml libvisp-dev pkg-config
$(eval $(call vvs_deps,test))
.DEFAULT_GOAL := all
# The fragments, in this order: features first (the optional libraries for the
# target); ports before tool (the tool links the ports); detect before fuzz
# (fuzz.mk's rules list the detectors' fuzz targets); config (the build
# directory's stamp) after every flag is known; check (the stage list) last.
include mk/features.mk mk/ports.mk mk/tool.mk mk/detect.mk mk/fuzz.mk mk/lint.mk \
        mk/cross.mk mk/firmware.mk mk/footprint.mk mk/insncount.mk mk/bench.mk \
        mk/install.mk mk/config.mk mk/check.mk

.PHONY: all lib test demo examples clean help sizes stack lint
all: lib $(CLI)
lib: $(LIB)
examples: $(CLI)

$(BUILDDIR)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(eval $(call vvs_core_rules,$(BUILDDIR),$$(CC),$$(AR),$$(CPPFLAGS) $$(CFLAGS)))
$(BUILDDIR)/host/%.o: src/host/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(HOSTLIB): $(HOST_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && $(AR) rcs $@ $^
$(CLI): $(CLI_SRC) $(HOSTLIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(CLI_SRC) $(CLI_EXTRA_LIBS) $(HOSTLIB) $(LIB) $(LDFLAGS) $(LDLIBS) $(CLI_EXTRA_LDLIBS) -o $@

# aarch64-linux-gnu-gcc 12 (float) ICEs vectorising a reduction in this test
$(BUILDDIR)/tests/test_pose_engine: TEST_CPPFLAGS += -fno-tree-vectorize
# The libraries of each layer's tests, in link order (PORTSLIB and the
# image libraries come from the fragments: the rules are written after them).
TEST_LAYER_LIBS_core = $(LIB)
TEST_LAYER_LIBS_host = $(HOSTLIB) $(LIB) $(IMAGE_IO_LDLIBS)
TEST_LAYER_LIBS_ports = $(PORTSLIB) $(HOSTLIB) $(LIB) $(sort $(PORTS_LDLIBS) $(IMAGE_IO_LDLIBS))
# C++ tests (Eigen) keep line tables only: full debug information for Eigen's
# templates doubled their compile time (test_reference.cpp: 77 s at -O2 -g,
# 42 s at -O2 -g1, gcc 12), in every configuration of `make check`.
TEST_CXXFLAGS := $(if $(filter 1,$(DEBUG)),,-g1)
define test_layer_rules
$(BUILDDIR)/tests/%: tests/unit/$(1)/%.c $(TEST_SUPPORT_OBJ) $(filter %.a,$(TEST_LAYER_LIBS_$(1)))
	@mkdir -p $$(@D)
	$$(CC) $$(CPPFLAGS) $$(TEST_CPPFLAGS) $$(CFLAGS) -Wno-missing-prototypes $$< $(TEST_SUPPORT_OBJ) $$(TEST_LAYER_LIBS_$(1)) $$(LDFLAGS) $$(TEST_LIBS) -o $$@
$(BUILDDIR)/tests/%: tests/unit/$(1)/%.cpp $(TEST_SUPPORT_OBJ) $(filter %.a,$(TEST_LAYER_LIBS_$(1)))
	@mkdir -p $$(@D)
	$$(CXX) $$(CPPFLAGS) $$(TEST_CPPFLAGS) $$(CXXFLAGS) $$(TEST_CXXFLAGS) $$< $(TEST_SUPPORT_OBJ) $$(TEST_LAYER_LIBS_$(1)) $$(LDFLAGS) $$(TEST_LIBS) -o $$@
endef
$(foreach l,$(TEST_LAYERS),$(eval $(call test_layer_rules,$(l))))
# The tests' old places (tests/unit/test_*, before the layer folders): a
# dependency file written before the move still names them, and this keeps
# such a build directory building (the relink rewrites the file).
$(addprefix tests/unit/,$(notdir $(TEST_C) $(TEST_CXX))):
$(TEST_SUPPORT_OBJ): CPPFLAGS += $(TEST_CPPFLAGS)

# Run every unit test, TEST_JOBS at a time (default: the CPUs); the summary
# line is the plain "N passed, N failed".  The slowest go first so that the
# parallel run packs well (tests/run_tests.sh).  Under the sanitizers and
# under emulation (SAN=1, EXEC=) the long sweeps are thinned about four
# times (VVS_TEST_SHORT=1: same bounds, fewer poses); the plain host builds
# run them whole.
TEST_JOBS ?= $(shell nproc 2>/dev/null || echo 1)
TEST_SLOW := test_detect_chessboard test_detect_circles test_cli.sh test_pipeline.sh test_track
TEST_ORDER = $(foreach s,$(TEST_SLOW),$(filter %/$(s),$(TEST_BIN) $(TEST_SH))) \
  $(filter-out $(addprefix %/,$(TEST_SLOW)),$(TEST_BIN) $(TEST_SH))
test: $(TEST_BIN) $(CLI)
	@VVS_CLI=$(CLI) VVS_BUILDDIR=$(BUILDDIR) VVS_REAL=$(VVS_REAL) VVS_EXEC="$(EXEC)" \
	  VVS_TEST_SHORT=$(if $(or $(EXEC),$(filter 1,$(SAN))),1,0) \
	  sh tests/run_tests.sh $(TEST_JOBS) $(BUILDDIR)/test-logs $(TEST_ORDER)

# The main job on built-in synthetic data: needs only a C compiler.
demo: $(CLI)
	$(CLI) demo


clean:
	rm -rf build

help:
	@echo "make demo      build with only a C compiler and run the synthetic calibration + pose demo"
	@echo "make check     install the packages the suite needs when missing, run every stage (mk/check.mk), one line each"
	@echo "make deps      install every Debian package any target uses (make deps-list: which)"
	@echo "make features  the optional libraries found for the target (JPEG, PNG, libcamera)"
	@echo "make test      build and run the unit tests for one configuration (VVS_REAL=, CC=, SAN=)"
	@echo "make lib       build $(LIB)"
	@echo "make all       library and the vvs tool"
	@echo "make install   libraries, headers, the tool, pkg-config and CMake files under DESTDIR+PREFIX=$(PREFIX) (make uninstall)"
	@echo "make lint      static analysis of the core (cppcheck, clang-tidy, gcc -fanalyzer; double+float), MISRA report"
	@echo "make fuzz      libFuzzer on the readers, decoders, detectors and solvers (FUZZ_TIME=, FUZZ_RUN=)"
	@echo "make sizes / make stack / make insn-count   footprint tables (README)"
	@echo "make bench    instruction ratios against OpenCV and ViSP"
	@echo "make clean     remove build/"

-include $(HOST_OBJ:.o=.d) $(TEST_SUPPORT_OBJ:.o=.d) $(TEST_BIN:=.d)
