# firmware.mk - the bare-metal Cortex-M example (examples/firmware) built
# with arm-none-eabi-gcc + newlib and run under qemu-system-arm.
#
#   make firmware          build every FW_TARGETS image under build/fw/<target>
#   make check-firmware    build, run each under QEMU (semihosting), check the
#                          exit status and the PASS line; also run the example
#                          on the host and the no-heap check on the Cortex-M
#                          core libraries; and the fixed-point pose on each
#                          target (bit for bit the host's) with the no-float
#                          check on its objects and images
#
# FW_TARGETS entries are <cpu>-<real>: m4f-float (Cortex-M4F, mps2-an386),
# m7-double (Cortex-M7, mps2-an500), and also m4f-double, m7-float,
# m0p-float (Cortex-M0+ soft float, run on mps2-an385's Cortex-M3).
# FW_FIXED_TARGETS run the fixed-point pose: every FW_TARGETS entry and
# rv32-float (RV32IMC, riscv64-unknown-elf-gcc + picolibc, QEMU virt under
# qemu-system-riscv32; the fixed-point pose only).
# The example's own Makefile does the work; a firmware project copies it.

FW_TARGETS ?= m4f-float m7-double m0p-float m7-float
FW_FIXED_TARGETS ?= $(FW_TARGETS) rv32-float
FW_BUILD := $(abspath build/fw)
FW_HOSTCC ?= gcc
VVS_PKGS_targets += gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm \
                    gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf qemu-system-misc

fw_make = $(MAKE) --no-print-directory -C examples/firmware VVS_DIR=$(abspath .) \
  CC=arm-none-eabi-gcc HOSTCC=$(FW_HOSTCC) GENDIR=$(FW_BUILD)/gen
# after firmware-gen: build from the generated files, never regenerate (no
# race between targets built in parallel)
fw_make_built = $(fw_make) FW_NO_GEN=1
fw_cpu = $(word 1,$(subst -, ,$(1)))
fw_real = $(word 2,$(subst -, ,$(1)))
# the cross tools of a target's CPU (the later CC= on the command line wins)
fw_cross = $(if $(filter rv32,$(call fw_cpu,$(1))),riscv64-unknown-elf-,arm-none-eabi-)
fw_args = TARGET=$(call fw_cpu,$(1)) VVS_REAL=$(call fw_real,$(1)) BUILDDIR=$(FW_BUILD)/$(1) \
  CC=$(call fw_cross,$(1))gcc

.PHONY: firmware firmware-gen check-firmware check-firmware-host check-noheap-fw $(addprefix firmware-,$(FW_TARGETS)) \
        $(addprefix check-firmware-,$(FW_TARGETS))

# data and expected values first (shared by all targets), then the images
firmware-gen:
	+$(fw_make) TARGET=m4f BUILDDIR=$(FW_BUILD)/gen gen
$(addprefix firmware-,$(FW_TARGETS)): firmware-%: firmware-gen deps-targets
	+$(fw_make_built) $(call fw_args,$*) all
firmware: $(addprefix firmware-,$(FW_TARGETS))

$(addprefix check-firmware-,$(FW_TARGETS)): check-firmware-%: firmware-%
	+$(fw_make_built) $(call fw_args,$*) run

# The example on the build machine in both precisions (it must agree with
# the host's own expected values exactly; this checks the example itself).
check-firmware-host: firmware-gen
	+@for r in double float; do \
	  $(fw_make_built) TARGET=m4f VVS_REAL=$$r BUILDDIR=$(FW_BUILD)/gen host >$(FW_BUILD)/gen/host-$$r.log 2>&1 \
	  || { cat $(FW_BUILD)/gen/host-$$r.log; echo "firmware example on the host ($$r): FAILED"; exit 1; }; \
	done
	@echo "firmware example on the host: passed (both precisions)"

# No allocator and nothing outside the libm/libc allow-list in the
# Cortex-M builds of the core.
check-noheap-fw: firmware
	NM=arm-none-eabi-nm sh tests/check_noheap.sh $(foreach t,$(FW_TARGETS),$(FW_BUILD)/$(t)/libvvs.a)

# The fixed-point pose (vvs/fixed.h, examples/firmware/main_fixed.c) on
# each target, and no float operation in the solver's objects or in the
# images (tests/check_nofloat.sh: soft-float helpers, libm, VFP and RISC-V
# F/D arithmetic), with each target's own nm and objdump.
FW_FIXED_OBJ := fixed_math fixed_accumulate fixed_step fixed_pose
.PHONY: check-nofloat-fw $(addprefix check-firmware-fixed-,$(FW_FIXED_TARGETS))
$(addprefix check-firmware-fixed-,$(FW_FIXED_TARGETS)): check-firmware-fixed-%: firmware-gen deps-targets
	+$(fw_make_built) $(call fw_args,$*) run-fixed
# A target's fixed-point run builds in its image's directory, so after the
# image: under make -j the two sub-makes archived the same libvvs.a at once
# (ld: "libvvs.a: file truncated", .ci/run at 52b3cb8).
$(foreach t,$(filter $(FW_TARGETS),$(FW_FIXED_TARGETS)),$(eval check-firmware-fixed-$(t): firmware-$(t)))
check-nofloat-fw: $(addprefix check-firmware-fixed-,$(FW_FIXED_TARGETS))
	@set -e; $(foreach t,$(FW_FIXED_TARGETS),NM=$(call fw_cross,$(t))nm OBJDUMP=$(call fw_cross,$(t))objdump \
	  sh tests/check_nofloat.sh $(FW_FIXED_OBJ:%=$(FW_BUILD)/$(t)/src/%.o) $(FW_BUILD)/$(t)/vvs_fixed.elf;)

check-firmware: check-firmware-host $(addprefix check-firmware-,$(FW_TARGETS)) check-noheap-fw check-nofloat-fw
	@echo "check-firmware: $(FW_TARGETS) passed under qemu-system-arm, the fixed-point pose on $(FW_FIXED_TARGETS)"

