# vvs.mk - the vvs core for inclusion in another project's Makefile.
#
#   VVS_DIR := path/to/vvs
#   include $(VVS_DIR)/vvs.mk
#   CFLAGS += $(VVS_CFLAGS)          # include path and precision
#   SRCS   += $(VVS_CORE_SRC)
#
# Set VVS_REAL=float before including for a float build (default double).
# The core needs only <math.h> and <string.h>: no heap, no OS, no I/O.
VVS_DIR ?= .
VVS_REAL ?= double
VVS_CORE_SRC := $(sort $(wildcard $(VVS_DIR)/src/*.c))
VVS_CFLAGS := -I$(VVS_DIR)/include -fno-math-errno  # the core never reads errno
ifeq ($(VVS_REAL),float)
VVS_CFLAGS += -DVVS_USE_FLOAT
else ifneq ($(VVS_REAL),double)
$(error VVS_REAL must be float or double)
endif
