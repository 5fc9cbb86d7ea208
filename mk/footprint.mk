# footprint.mk - flash, static RAM and stack of the core per target.
#
#   make sizes   flash (text + rodata + data) and static RAM of the core, all
#                public functions kept and vvs_pose_solve alone, plus the
#                libm/libc/libgcc code the core pulls in (bare-metal targets)
#   make stack   worst-case stack of every public function from gcc's
#                -fstack-usage / -fcallgraph-info=su (tests/footprint/stack.py)
#
# Each FP_TARGETS entry is built under build/fp/<target> with -Os
# -ffunction-sections -fdata-sections and linked with --gc-sections three
# times: a main that does nothing, the same with every public vvs_* function
# kept (-Wl,--require-defined), with vvs_pose_solve only and with the
# fixed-point vvs_fx_pose_solve only (vvs/fixed.h); the map files
# say which input sections came from libvvs.a (tests/footprint/mapsize.py).
# The bare-metal links use the firmware example's startup code and linker
# script (mps2.ld; rv32_virt.ld and picolibc for rv32, RV32IMC).

FP_TARGETS ?= m4f-float m7-double m0p-float aarch64-double rv32-float
FP_BUILD := build/fp
FP_PY := /usr/bin/python3 -B
VVS_PKGS_targets += python3
# The firmware configuration measured (vvs/config.h): the robust pose solve
# left out (VVS_ROBUST=0) and the camera models perspective, radial, weng
# and brown (VVS_MODELS=0x0F: no fisheye, no rational); `make sizes
# FP_CONFIG=` measures everything built in.  check-footprint also builds the
# core for the host in this configuration and runs test_config there.
FP_CONFIG ?= -DVVS_ROBUST=0 -DVVS_MODELS=0x0F
FP_HOST_BUILD := build/fp-host
FP_OPT := -Os -ffunction-sections -fdata-sections -ffp-contract=off -fno-math-errno -fstack-usage -fcallgraph-info=su

FP_CC_m4f := arm-none-eabi-
FP_CC_m7 := arm-none-eabi-
FP_CC_m0p := arm-none-eabi-
FP_CC_aarch64 := aarch64-linux-gnu-
FP_CC_rv32 := riscv64-unknown-elf-
FP_CPU_m4f := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
FP_CPU_m7 := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
FP_CPU_m0p := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft
FP_CPU_aarch64 :=
FP_CPU_rv32 := -march=rv32imc -mabi=ilp32 --specs=picolibc.specs
# bare-metal targets: their startup file and link flags
FP_BARE_m4f := startup
FP_BARE_m7 := startup
FP_BARE_m0p := startup
FP_BARE_rv32 := startup_rv
FP_BARE_aarch64 :=
FP_BARE_LDFLAGS_startup := -nostartfiles --specs=nano.specs -T examples/firmware/mps2.ld
FP_BARE_LDFLAGS_startup_rv := -nostartfiles -T examples/firmware/rv32_virt.ld
FP_LIBS := -lm -lc -lgcc

# $(call fp_rules,target) with target = <cpu>-<real>
define fp_rules
FP_$(1)_CPU := $$(word 1,$$(subst -, ,$(1)))
FP_$(1)_REAL := $$(word 2,$$(subst -, ,$(1)))
FP_$(1)_CC := $$(FP_CC_$$(FP_$(1)_CPU))gcc
FP_$(1)_FLAGS := -std=c99 -MMD -MP $$(FP_OPT) $(FP_CONFIG) $$(FP_CPU_$$(FP_$(1)_CPU)) -Iinclude -Iexamples/firmware \
                 $$(if $$(filter float,$$(FP_$(1)_REAL)),-DVVS_USE_FLOAT)
FP_$(1)_APP := $(FP_BUILD)/$(1)/probe_main.o \
               $$(if $$(FP_BARE_$$(FP_$(1)_CPU)),$(FP_BUILD)/$(1)/$$(FP_BARE_$$(FP_$(1)_CPU)).o $(FP_BUILD)/$(1)/semihost.o)
FP_$(1)_LD := $$(FP_$(1)_CC) $$(FP_CPU_$$(FP_$(1)_CPU)) $$(FP_BARE_LDFLAGS_$$(FP_BARE_$$(FP_$(1)_CPU))) \
              -Wl,--gc-sections
FP_$(1)_LDLIBS := $$(if $$(FP_BARE_$$(FP_$(1)_CPU)),$$(FP_LIBS),-lm)

$(call vvs_core_rules,$(FP_BUILD)/$(1),$$(FP_$(1)_CC),$$(FP_CC_$$(FP_$(1)_CPU))ar,$$(FP_$(1)_FLAGS))
$(FP_BUILD)/$(1)/%.o: examples/firmware/%.c
	@mkdir -p $$(dir $$@)
	$$(FP_$(1)_CC) $$(FP_$(1)_FLAGS) -c $$< -o $$@
$(FP_BUILD)/$(1)/probe_main.o: tests/footprint/probe_main.c
	@mkdir -p $$(dir $$@)
	$$(FP_$(1)_CC) $$(FP_$(1)_FLAGS) -c $$< -o $$@
# three links: nothing kept, every public function kept, vvs_pose_solve kept
$(FP_BUILD)/$(1)/sizes.txt: $(FP_BUILD)/$(1)/libvvs.a $$(FP_$(1)_APP) tests/footprint/mapsize.py
	$$(FP_$(1)_LD) -Wl,-Map=$(FP_BUILD)/$(1)/base.map $$(FP_$(1)_APP) $(FP_BUILD)/$(1)/libvvs.a \
	  $$(FP_$(1)_LDLIBS) -o $(FP_BUILD)/$(1)/base.elf
	syms=$$$$($$(FP_CC_$$(FP_$(1)_CPU))nm -g --defined-only $(FP_BUILD)/$(1)/libvvs.a | \
	  awk '$$$$2 == "T" && $$$$3 ~ /^vvs_/ && $$$$3 !~ /^vvs__/ { printf " -Wl,--require-defined=%s", $$$$3 }'); \
	$$(FP_$(1)_LD) -Wl,-Map=$(FP_BUILD)/$(1)/all.map $$(FP_$(1)_APP) $$$$syms $(FP_BUILD)/$(1)/libvvs.a \
	  $$(FP_$(1)_LDLIBS) -o $(FP_BUILD)/$(1)/all.elf
	$$(FP_$(1)_LD) -Wl,-Map=$(FP_BUILD)/$(1)/pose.map $$(FP_$(1)_APP) -Wl,--require-defined=vvs_pose_solve \
	  $(FP_BUILD)/$(1)/libvvs.a $$(FP_$(1)_LDLIBS) -o $(FP_BUILD)/$(1)/pose.elf
	$$(FP_$(1)_LD) -Wl,-Map=$(FP_BUILD)/$(1)/fixed.map $$(FP_$(1)_APP) -Wl,--require-defined=vvs_fx_pose_solve \
	  $(FP_BUILD)/$(1)/libvvs.a $$(FP_$(1)_LDLIBS) -o $(FP_BUILD)/$(1)/fixed.elf
	$(FP_PY) tests/footprint/mapsize.py $(1) $(FP_BUILD)/$(1)/base.map $(FP_BUILD)/$(1)/all.map \
	  $(FP_BUILD)/$(1)/pose.map $(FP_BUILD)/$(1)/fixed.map > $$@
endef
$(foreach t,$(FP_TARGETS),$(eval $(call fp_rules,$(t))))

.PHONY: sizes stack
FP_SIZES := $(foreach t,$(FP_TARGETS),$(FP_BUILD)/$(t)/sizes.txt)

sizes: deps-targets $(FP_SIZES)
	@echo "vvs core footprint, bytes (-Os -ffunction-sections -fdata-sections, --gc-sections)"
	@echo "flash = text + rodata + data; RAM = data + bss (static); +libs = libm/libc/libgcc code the core pulls in"
	@printf '%-16s | %-28s | %-28s | %-28s\n' "" "all public functions" "vvs_pose_solve alone" "vvs_fx_pose_solve alone"
	@printf '%-16s | %8s %8s %10s | %8s %8s %10s | %8s %8s %10s\n' target flash RAM +libs flash RAM +libs flash RAM +libs
	@cat $(FP_SIZES) | while read t a b c d e f g h i; do \
	  printf '%-16s | %8s %8s %10s | %8s %8s %10s | %8s %8s %10s\n' $$t $$a $$b $$c $$d $$e $$f $$g $$h $$i; done
	@echo "RAM per point of capacity: the caller's vvs_point array, 5 reals per point (20 B float, 40 B double);"
	@echo "the solvers keep nothing per point.  Calibration workspace: VVS_CALIB_WORK_LEN(views) reals."

stack: deps-targets $(FP_SIZES)
	@$(FP_PY) tests/footprint/stack.py $(foreach t,$(FP_TARGETS),$(t)=$(FP_BUILD)/$(t)/src)

# The budget for the pose solver alone on Cortex-M4F (float): flash of the
# core and worst-case stack (core frames); a stage of `make check`.
FP_BUDGET_TARGET ?= m4f-float
FP_BUDGET_POSE_FLASH ?= 8192
FP_BUDGET_POSE_STACK ?= 2048
.PHONY: check-footprint check-footprint-config
check-footprint-config:
	+@$(MAKE) --no-print-directory BUILDDIR=$(FP_HOST_BUILD) VVS_CFLAGS="$(VVS_CFLAGS) $(FP_CONFIG)" \
	  $(FP_HOST_BUILD)/tests/test_config >$(FP_HOST_BUILD).log 2>&1 || { cat $(FP_HOST_BUILD).log; exit 1; }
	@$(FP_HOST_BUILD)/tests/test_config
check-footprint: $(FP_BUILD)/$(FP_BUDGET_TARGET)/sizes.txt check-footprint-config
	@flash=$$(awk '{print $$5}' $<); \
	stack=$$($(FP_PY) tests/footprint/stack.py --value vvs_pose_solve $(FP_BUILD)/$(FP_BUDGET_TARGET)/src); \
	echo "vvs_pose_solve alone on $(FP_BUDGET_TARGET): flash $$flash B (budget $(FP_BUDGET_POSE_FLASH)), stack $$stack B (budget $(FP_BUDGET_POSE_STACK))"; \
	[ "$$flash" -le $(FP_BUDGET_POSE_FLASH) ] && [ "$$stack" -le $(FP_BUDGET_POSE_STACK) ] || \
	  { echo "check-footprint: over budget"; exit 1; }
	@# a single-precision FPU runs the float core without soft double (the
	@# run-time's __aeabi_d* helpers, __aeabi_f2d and the like)
	@d=$$($(FP_CC_m4f)nm -u $(FP_BUILD)/m4f-float/libvvs.a | awk '$$2 ~ /^__aeabi_([a-z]*2d|d[a-z0-9]*)$$/ {print $$2}' | sort -u | tr '\n' ' '); \
	[ -z "$$d" ] || { echo "check-footprint: the m4f-float core calls soft double: $$d"; exit 1; }; \
	echo "m4f-float core: no soft-double call"

