# vvs.mk - the vvs core for inclusion in another project's Makefile.
#
#   VVS_DIR := path/to/vvs
#   include $(VVS_DIR)/vvs.mk
#   CFLAGS += $(VVS_CFLAGS)          # include path and precision
#   SRCS   += $(VVS_CORE_SRC)
#
# or let vvs.mk write the rules of a static library (the recipe every build
# of this repository uses, host and targets alike):
#
#   $(eval $(call vvs_core_rules,build/m4f,arm-none-eabi-gcc,arm-none-eabi-ar,\
#                 -Os -mcpu=cortex-m4 ... $(call vvs_cflags,float)))
#   app.elf: main.o build/m4f/libvvs.a
#
# Set VVS_REAL=float before including for a float build (default double).
# The core needs only <math.h> and <string.h>: no heap, no OS, no I/O.
VVS_DIR ?= .
VVS_REAL ?= double
VVS_CORE_SRC := $(sort $(wildcard $(VVS_DIR)/src/*.c))

# $(call vvs_cflags,float|double): include path and precision of the core
# (-fno-math-errno: the core never reads errno).
vvs_cflags = -I$(VVS_DIR)/include -fno-math-errno $(if $(filter float,$(1)),-DVVS_USE_FLOAT)
ifeq ($(filter float double,$(VVS_REAL)),)
$(error VVS_REAL must be float or double)
endif
VVS_CFLAGS := $(call vvs_cflags,$(VVS_REAL))

# $(call vvs_core_obj,DIR): the core's objects in DIR/src/.
vvs_core_obj = $(patsubst $(VVS_DIR)/src/%.c,$(1)/src/%.o,$(VVS_CORE_SRC))

# $(eval $(call vvs_core_rules,DIR,CC,AR,FLAGS[,ORDER-ONLY])): DIR/libvvs.a,
# the core compiled by CC with FLAGS (which carry the precision: see
# vvs_cflags) and archived by AR; dependency files included.  CC, AR and
# FLAGS may be written as $$(VAR) to be read when the recipe runs.
define vvs_core_rules
$(1)/src/%.o: $(VVS_DIR)/src/%.c $(if $(5),| $(5))
	@mkdir -p $$(@D)
	$(2) $(4) -MMD -MP -c $$< -o $$@
$(1)/libvvs.a: $(call vvs_core_obj,$(1))
	rm -f $$@ && $(3) rcs $$@ $$^
-include $(patsubst %.o,%.d,$(call vvs_core_obj,$(1)))
endef
