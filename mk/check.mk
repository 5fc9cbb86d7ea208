# check.mk - `make check`: every stage of the suite, in order, in one list.
#
# tests/run_stages.sh runs check-stage-<name> for each name of CHECK_STAGES,
# prints one line per stage (duration, tests passed) and a summary, and stops
# at the first failure; each stage's output is in build/check/<name>.log (its
# last lines are printed when it fails).
# `make check CHECK_STAGES="host-gcc-double demo"` runs some;
# `make check-stage-<name>` runs one alone.  Builds inside a stage use
# CHECK_JOBS parallel jobs (default: the number of CPUs).
#
# What each stage needs is installed by the first (deps): the groups of
# mk/deps.mk that the suite uses.  On a fresh Debian 12 machine (root, make,
# a C compiler) the whole suite must stay under 45 minutes on 2 cores.
# host-clang-float and host-clang-double are not in the list: san-clang-float
# builds every layer with clang (float, -O2 -Werror) and runs every test
# under the sanitizers, lint compiles the core with clang's warnings in both
# precisions (clang-tidy, warnings as errors), and the gcc stages run the
# sweeps whole in both precisions; run them with
# `make check-stage-host-clang-double` / `-float`.  (host-clang-double took
# 2 min 24 s of the 48 min 20 s of a pristine-root run at af216e3.)
CHECK_STAGES ?= deps host-gcc-double host-gcc-float \
  san-gcc-double san-clang-float demo build-stamp noheap ports-headers \
  fuzz-replay fuzz-short lint cross-aarch64-double cross-aarch64-float cross-armhf-double \
  tool-aarch64 firmware footprint install
CHECK_DEPS := test ports tool fuzz lint targets install
CHECK_JOBS ?= $(shell nproc 2>/dev/null || echo 1)
CHECK_LOGDIR := build/check
check_make = $(MAKE) --no-print-directory -j$(CHECK_JOBS)

.PHONY: check $(addprefix check-stage-,$(CHECK_STAGES))
check:
	@MAKE="$(MAKE)" exec sh tests/run_stages.sh $(CHECK_LOGDIR) $(CHECK_STAGES)

check-stage-deps:
	$(call vvs_deps_install,$(foreach g,$(CHECK_DEPS),$(VVS_PKGS_$(g))))
# the host configurations of `make test` (stage suffix: compiler, precision)
check-stage-host-gcc-double check-stage-host-gcc-float: check-stage-host-gcc-%:
	+$(check_make) test VVS_REAL=$*
check-stage-host-clang-double check-stage-host-clang-float: check-stage-host-clang-%:
	+$(check_make) test VVS_REAL=$* CC=clang CXX=clang++
check-stage-san-gcc-double:
	+$(check_make) test VVS_REAL=double SAN=1
check-stage-san-clang-float:
	+$(check_make) test VVS_REAL=float SAN=1 CC=clang CXX=clang++
check-stage-demo:
	+$(check_make) demo
check-stage-build-stamp:
	MAKE="$(MAKE)" sh tests/make/test_stamp.sh
check-stage-noheap:
	+$(check_make) lib VVS_REAL=double
	+$(check_make) lib VVS_REAL=float
	sh tests/check_noheap.sh build/gcc-double/libvvs.a --float build/gcc-float/libvvs.a
	sh tests/make/test_abi.sh build/gcc-double/libvvs.a build/gcc-float/libvvs.a
check-stage-ports-headers:
	+$(check_make) ports-headers
check-stage-fuzz-replay:
	+$(check_make) fuzz-replay fuzz-detect-replay
check-stage-fuzz-short:
	+$(check_make) fuzz-short
check-stage-lint:
	+$(check_make) lint
check-stage-cross-aarch64-double check-stage-cross-aarch64-float: check-stage-cross-aarch64-%:
	+$(check_make) check-aarch64-$*
check-stage-cross-armhf-double check-stage-cross-armhf-float: check-stage-cross-armhf-%:
	+$(check_make) check-armhf-$*
check-stage-tool-aarch64:
	+$(check_make) check-tool-aarch64
check-stage-firmware:
	+$(check_make) check-firmware
check-stage-footprint:
	+$(check_make) check-footprint
check-stage-install:
	+$(check_make) check-install
