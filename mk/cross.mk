# cross.mk - ARM Linux cross checks: libvvs and the C unit tests built with
# Debian's cross compilers and run under qemu-user.
#
#   make check-aarch64   aarch64-linux-gnu-, double and float
#   make check-armhf     arm-linux-gnueabihf- (VFPv3-D16, hard float), double
#                        (CROSS_ARMHF_REALS="double float" for both)
#   make check-cross     both
#   make check-aarch64-fma   aarch64, both precisions, with -ffp-contract=fast
#                            (FMA contraction on): informational, see below
#
# Each configuration is one `make test` in its own build dir
# (build/<arch>-<real>) with EXEC="timeout ... qemu-<arch> -L <sysroot>".
# The tests see VVS_TEST_EMULATED=1 in their environment: a test whose
# sweep is long (qemu-user runs ~20x slower than native) may thin it.
# The tests' own per-precision bounds apply unchanged: the cross results
# must agree with the host within them.  Shell tests of the tool (TEST_SH)
# are off under EXEC; the C++ tests (Eigen reference) are built only when
# the target's g++ is installed (CROSS_CXX=1 installs it).  The optional
# libraries are those found for the target (mk/features.mk), except that the
# unit tests' ports are built without libturbojpeg / libcamera: the
# cross-built tool's JPEG and PNG are checked by check-tool-aarch64.
#
# FMA: the top Makefile compiles with -ffp-contract=off, so the cross builds
# round exactly like the host's SSE2 code; only libm (glibc's per-arch
# sin/cos/atan2...) may differ by an ulp.  VVS_FMA=1 appends
# -ffp-contract=fast to see what fused multiply-adds change.  Measured
# (aarch64): double passes every test with 418 fused instructions in the
# core; float fails one bound, test_pose's |max_px(reproj_stats) -
# max_px(report)| < 1e-5 px, at 1.05e-5: below the float resolution of a
# pixel coordinate (ulp(640) = 6.1e-5), met only because both paths round
# alike without FMA.

# Debian packages of the target checks (mk/firmware.mk adds its own to the
# group, so one deps-targets run installs everything at once).  The cross
# gcc only recommends its libc headers; the :arm64 / :armhf packages are the
# target's CMocka and, for the cross-built tool (check-tool-aarch64), its
# JPEG and PNG libraries on Debian's multiarch paths.
VVS_PKGS_targets += gcc-aarch64-linux-gnu libc6-dev-arm64-cross \
                    gcc-arm-linux-gnueabihf libc6-dev-armhf-cross qemu-user \
                    libcmocka-dev:arm64 libcmocka-dev:armhf \
                    libturbojpeg0-dev:arm64 libpng-dev:arm64 pkg-config
CROSS_CXX ?= 0
ifeq ($(CROSS_CXX),1)
VVS_PKGS_targets += g++-aarch64-linux-gnu g++-arm-linux-gnueabihf
endif
# seconds one test executable may run under qemu-user
CROSS_TIMEOUT ?= 900
# Unit tests left out of the cross runs, and why:
#   test_detect_chessboard, test_detect_circles  their rendered sweeps take
#              minutes under qemu-user (190 s for the chessboard) in each of
#              the cross configurations; run them with CROSS_SKIP=.
#   CROSS_ONCE  run in one cross configuration only, CROSS_ONCE_IN (aarch64
#              float, a Raspberry Pi class board's): most of their time is
#              the renderer's frames (qemu-user, aarch64 double, thinned:
#              test_track 179 s, test_render 74 s, test_render_effects 33 s,
#              test_source 26 s; test_disc 474 s on armhf double, its
#              rendered calibration and distortion sweep, where the other
#              22 tests of that stage take 110 s together), while the core
#              arithmetic they use is checked in every configuration by the
#              other tests.
# test_v4l2 runs: its real-syscall case ioctl()s /dev/null, which qemu-user
# answers with ENOSYS (it does not translate V4L2 ioctls) where a kernel says
# ENOTTY; the port maps both to VVS_ERR_UNSUPPORTED.
CROSS_SKIP ?= test_detect_chessboard test_detect_circles
CROSS_ONCE ?= test_track test_render test_render_effects test_source test_disc
CROSS_ONCE_IN ?= build/aarch64-float
CROSS_ARMHF_REALS ?= double
# $(call cross_test_c,builddir): the C unit tests of that cross build
cross_test_c = $(foreach f,$(TEST_C),$(if $(filter $(CROSS_SKIP) $(if $(filter $(1),$(CROSS_ONCE_IN)),,$(CROSS_ONCE)),$(basename $(notdir $(f)))),,$(f)))

ifeq ($(VVS_FMA),1)
CFLAGS += -ffp-contract=fast
CXXFLAGS += -ffp-contract=fast
endif

.PHONY: check-cross check-aarch64 check-armhf check-aarch64-fma

$(eval $(call vvs_deps,targets))

# $(call cross_test,prefix,qemu,sysroot,real,builddir[,extra make args])
cross_test = $(MAKE) --no-print-directory test \
  CROSS_COMPILE=$(1) CC=$(1)gcc CXX=$(1)g++ AR=$(1)ar \
  VVS_REAL=$(4) BUILDDIR=$(5) SAN=0 DEBUG=0 \
  EXEC="env VVS_TEST_EMULATED=1 timeout $(CROSS_TIMEOUT) $(2) -L $(3)" \
  VVS_WITH_TURBOJPEG=0 VVS_WITH_LIBCAMERA=0 \
  TEST_C="$(call cross_test_c,$(5))" \
  $(if $(shell command -v $(1)g++ 2>/dev/null),,TEST_CXX=) $(6)

CROSS_AARCH64_REALS ?= double float
check-aarch64-%: deps-targets
	+$(call cross_test,aarch64-linux-gnu-,qemu-aarch64,/usr/aarch64-linux-gnu,$*,build/aarch64-$*)
check-armhf-%: deps-targets
	+$(call cross_test,arm-linux-gnueabihf-,qemu-arm,/usr/arm-linux-gnueabihf,$*,build/armhf-$*)
check-aarch64: $(addprefix check-aarch64-,$(CROSS_AARCH64_REALS))
check-armhf: $(addprefix check-armhf-,$(CROSS_ARMHF_REALS))
check-cross: check-aarch64 check-armhf

check-aarch64-fma: deps-targets
	+$(call cross_test,aarch64-linux-gnu-,qemu-aarch64,/usr/aarch64-linux-gnu,double,build/aarch64-double-fma,VVS_FMA=1)
	+$(call cross_test,aarch64-linux-gnu-,qemu-aarch64,/usr/aarch64-linux-gnu,float,build/aarch64-float-fma,VVS_FMA=1)

# The tool for a Raspberry Pi class board: cross-built with the JPEG and PNG
# libraries of the target (libturbojpeg0-dev:arm64, libpng-dev:arm64, found
# by mk/features.mk on Debian's multiarch path), run under qemu-user by
# tests/cross/test_tool.sh against the host's tool on the same images.
TOOL_CROSS_DIR := build/aarch64-tool
.PHONY: check-tool-aarch64
check-tool-aarch64: deps-targets deps-tool deps-ports all
	+$(MAKE) --no-print-directory CROSS_COMPILE=aarch64-linux-gnu- CC=aarch64-linux-gnu-gcc \
	  CXX=aarch64-linux-gnu-g++ AR=aarch64-linux-gnu-ar VVS_WITH_TURBOJPEG=1 VVS_WITH_PNG=1 \
	  BUILDDIR=$(TOOL_CROSS_DIR) all
	HOST_CLI=$(CLI) CROSS_CLI=$(TOOL_CROSS_DIR)/vvs CROSS_RUN="qemu-aarch64 -L /usr/aarch64-linux-gnu" \
	  VVS_BUILDDIR=$(TOOL_CROSS_DIR) sh tests/cross/test_tool.sh
