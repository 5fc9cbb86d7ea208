# features.mk - optional libraries, detected for the machine being built for.
#
#   VVS_WITH_TURBOJPEG=0|1   MJPEG in the V4L2 and file ports, JPEG in the tool
#   VVS_WITH_PNG=0|1         PNG in the tool
#   VVS_WITH_LIBCAMERA=0|1   the libcamera port (needs $(CXX) too)
#
# Default: on when $(PKG_CONFIG) finds the library for the target.  For a
# native build that is pkg-config; for a cross build ($(CC) names another
# machine than this one) it is $(CROSS_COMPILE)pkg-config when there is one
# (a Yocto or Buildroot SDK), else pkg-config on Debian's multiarch path of
# the target, /usr/lib/<multiarch>/pkgconfig, where `apt-get install
# libpng-dev:arm64` puts it.  A target without the library gets the feature
# off; an explicit VVS_WITH_X=1 without it fails at compile or link time.
# `make features` prints what was chosen.

# the target's multiarch tuple (aarch64-linux-gnu), or its triplet where the
# compiler has none; a build is cross when CROSS_COMPILE is set or the
# target's architecture is not this machine's
VVS_MULTIARCH := $(or $(shell $(CC) -print-multiarch 2>/dev/null),$(shell $(CC) -dumpmachine 2>/dev/null))
vvs_arch = $(firstword $(subst -, ,$(1)))
VVS_CROSS := $(if $(CROSS_COMPILE),1,$(if $(filter $(shell uname -m),$(call vvs_arch,$(VVS_MULTIARCH))),0,1))

# pkg-config for the target: the SDK's (a prefixed one, or a plain one that
# the environment points at a sysroot, as a Yocto SDK does), else Debian's
# multiarch directory of the target when it exists, else none (features off)
ifeq ($(VVS_CROSS),1)
ifneq ($(and $(CROSS_COMPILE),$(shell command -v $(CROSS_COMPILE)pkg-config 2>/dev/null)),)
PKG_CONFIG ?= $(CROSS_COMPILE)pkg-config
else ifneq ($(PKG_CONFIG_SYSROOT_DIR)$(PKG_CONFIG_LIBDIR),)
PKG_CONFIG ?= pkg-config
else ifneq ($(wildcard /usr/lib/$(VVS_MULTIARCH)/pkgconfig),)
PKG_CONFIG ?= env PKG_CONFIG_PATH= PKG_CONFIG_SYSROOT_DIR= \
  PKG_CONFIG_LIBDIR=/usr/lib/$(VVS_MULTIARCH)/pkgconfig:/usr/share/pkgconfig pkg-config
else
PKG_CONFIG ?= false
endif
else
PKG_CONFIG ?= pkg-config
endif

# $(call vvs_pkg_exists,module): 1 when the target has it
vvs_pkg_exists = $(shell $(PKG_CONFIG) --exists $(1) 2>/dev/null && echo 1 || echo 0)
# a C++ compiler for the same architecture (CC=aarch64-linux-gnu-gcc with
# the default CXX=g++ has none)
VVS_HAVE_CXX := $(if $(filter $(call vvs_arch,$(VVS_MULTIARCH)),$(call vvs_arch,$(shell $(CXX) -dumpmachine 2>/dev/null))),1,0)

ifndef VVS_WITH_TURBOJPEG
VVS_WITH_TURBOJPEG := $(call vvs_pkg_exists,libturbojpeg)
endif
ifndef VVS_WITH_PNG
VVS_WITH_PNG := $(call vvs_pkg_exists,libpng)
endif
ifndef VVS_WITH_LIBCAMERA
VVS_WITH_LIBCAMERA := $(if $(filter 1,$(VVS_HAVE_CXX)),$(call vvs_pkg_exists,libcamera),0)
endif

.PHONY: features
features:
	@echo "target $(VVS_MULTIARCH)$(if $(filter 1,$(VVS_CROSS)), (cross),) pkg-config: $(PKG_CONFIG)"
	@echo "VVS_WITH_TURBOJPEG=$(VVS_WITH_TURBOJPEG) VVS_WITH_PNG=$(VVS_WITH_PNG) VVS_WITH_LIBCAMERA=$(VVS_WITH_LIBCAMERA)"
