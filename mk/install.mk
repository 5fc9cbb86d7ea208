# install.mk - `make install`, `make uninstall`, and `make check-install`
# (programs built against an installed tree: tests/install).
#
#   make install PREFIX=/usr/local DESTDIR=
#     lib/     libvvs.a (core), libvvs_host.a, libvvs_ports.a,
#              libvvs_libcamera.a and vvs/vvs-libcamera.so (when built)
#     include/ vvs.h, vvs.hpp, vvs/**/*.h
#     bin/     vvs (finds the libcamera module as ../lib/vvs/vvs-libcamera.so)
#     lib/pkgconfig/ vvs.pc, vvs-host.pc, vvs-ports.pc
#     lib/cmake/vvs/ vvsConfig.cmake, vvsConfigVersion.cmake (find_package(vvs):
#              vvs::core, vvs::host, vvs::ports, vvs::libcamera)
# What is installed is this build directory's (CC, VVS_REAL, features): a
# float build's Cflags carry -DVVS_USE_FLOAT.  The libraries are static;
# `pkg-config --static --libs` adds what their optional parts link
# (libturbojpeg, libpng, libcamera).  The version is include/vvs.h's.

PREFIX ?= /usr/local
DESTDIR ?=
VVS_VERSION = $(shell awk '/^.define VVS_VERSION_/ { printf "%s%s", s, $$3; s = "." }' include/vvs.h)
vvs_version_part = $(word $(1),$(subst ., ,$(VVS_VERSION)))

# the public headers, subdirectories kept (the host layer's in include/vvs/host/)
VVS_INSTALL_HDRS := include/vvs.h include/vvs.hpp $(sort $(shell find include/vvs -name '*.h'))
VVS_HAS_LC := $(filter 1,$(VVS_WITH_LIBCAMERA))

# what the generated files say (mk/install/*.in)
vvs_empty :=
vvs_space := $(vvs_empty) $(vvs_empty)
vvs_cmake_list = $(subst $(vvs_space),;,$(strip $(1)))
VVS_HOST_REQ := $(if $(filter 1,$(VVS_WITH_TURBOJPEG)),libturbojpeg) $(if $(filter 1,$(VVS_WITH_PNG)),libpng)
VVS_PORTS_REQ := $(if $(filter 1,$(VVS_WITH_TURBOJPEG)),libturbojpeg) $(if $(VVS_HAS_LC),libcamera)
VVS_LC_LDLIBS := $(if $(VVS_HAS_LC),-lstdc++ -lpthread -ldl)
VVS_POINTER_SIZE = $(shell echo __SIZEOF_POINTER__ | $(CC) -E -P - 2>/dev/null | tail -n 1)
vvs_install_subst = sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VVS_VERSION)|g' \
  -e 's|@MAJOR@|$(call vvs_version_part,1)|g' -e 's|@MINOR@|$(call vvs_version_part,2)|g' \
  -e 's|@REAL@|$(VVS_REAL)|g' -e 's|@DEFS@|$(filter -D%,$(VVS_CFLAGS))|g' \
  -e 's|@HOST_REQ@|$(strip $(VVS_HOST_REQ))|g' -e 's|@PORTS_REQ@|$(strip $(VVS_PORTS_REQ))|g' \
  -e 's|@LC_LIB@|$(if $(VVS_HAS_LC),-lvvs_libcamera)|g' -e 's|@PORTS_PRIV@|$(VVS_LC_LDLIBS)|g' \
  -e 's|@SIZEOF_VOID_P@|$(VVS_POINTER_SIZE)|g' -e 's|@HAS_LC@|$(if $(VVS_HAS_LC),TRUE,FALSE)|g' \
  -e 's|@CMAKE_DEFS@|$(patsubst -D%,%,$(filter -D%,$(VVS_CFLAGS)))|g' \
  -e 's|@HOST_LINK@|$(call vvs_cmake_list,vvs::core $(IMAGE_IO_LDLIBS))|g' \
  -e 's|@PORTS_LINK@|$(call vvs_cmake_list,vvs::host vvs::core $(PORTS_LDLIBS))|g' \
  -e 's|@LC_LINK@|$(call vvs_cmake_list,vvs::ports $(LIBCAMERA_LIBS) -lstdc++)|g'
VVS_GENERATED := lib/pkgconfig/vvs.pc lib/pkgconfig/vvs-host.pc lib/pkgconfig/vvs-ports.pc \
  lib/cmake/vvs/vvsConfig.cmake lib/cmake/vvs/vvsConfigVersion.cmake

# every installed file, relative to the prefix (for uninstall)
VVS_INSTALLED := bin/vvs lib/libvvs.a lib/libvvs_host.a lib/libvvs_ports.a \
  $(if $(VVS_HAS_LC),lib/libvvs_libcamera.a lib/vvs/vvs-libcamera.so) $(VVS_INSTALL_HDRS) \
  $(VVS_GENERATED)

.PHONY: install uninstall check-install
install: D = $(DESTDIR)$(PREFIX)
install: $(LIB) $(HOSTLIB) $(PORTS_ALL) $(CLI) $(if $(VVS_HAS_LC),$(LCMOD))
	@rm -rf $(BUILDDIR)/install && mkdir -p $(BUILDDIR)/install
	@for f in $(VVS_GENERATED); do \
	  $(vvs_install_subst) mk/install/$$(basename $$f).in > $(BUILDDIR)/install/$$(basename $$f) || exit 1; \
	done
	install -d $(D)/bin $(D)/lib/pkgconfig $(D)/lib/cmake/vvs $(D)/include/vvs
	install -m 755 $(CLI) $(D)/bin/vvs
	install -m 644 $(LIB) $(D)/lib/libvvs.a
	install -m 644 $(HOSTLIB) $(D)/lib/libvvs_host.a
	install -m 644 $(PORTSLIB) $(D)/lib/libvvs_ports.a
ifneq ($(VVS_HAS_LC),)
	install -m 644 $(LIBCAMERALIB) $(D)/lib/libvvs_libcamera.a
	install -D -m 755 $(LCMOD) $(D)/lib/vvs/vvs-libcamera.so
endif
	@for h in $(VVS_INSTALL_HDRS); do install -D -m 644 $$h $(D)/$$h || exit 1; done
	@for f in $(VVS_GENERATED); do install -m 644 $(BUILDDIR)/install/$${f##*/} $(D)/$$f || exit 1; done
	@echo "installed vvs $(VVS_VERSION) ($(VVS_REAL)) under $(D)"

uninstall: D = $(DESTDIR)$(PREFIX)
uninstall:
	cd $(D) && rm -f $(VVS_INSTALLED)
	-cd $(D) && rmdir include/vvs/host include/vvs lib/vvs lib/cmake/vvs 2>/dev/null

# Programs of an integrator built against an installed tree (pkg-config,
# find_package) and the firmware example built by CMake with the repository
# as a subdirectory, run under QEMU: tests/install/test_install.sh.
VVS_PKGS_install := cmake pkg-config
$(eval $(call vvs_deps,install))
check-install: deps-install deps-targets firmware-gen $(LIB) $(HOSTLIB) $(PORTS_ALL) $(CLI) \
               $(if $(VVS_HAS_LC),$(LCMOD))
	MAKE="$(MAKE)" CC="$(CC)" BUILDDIR=$(BUILDDIR) VVS_REAL=$(VVS_REAL) VVS_WITH_LIBCAMERA=$(VVS_WITH_LIBCAMERA) \
	  FW_GEN=$(FW_BUILD)/gen sh tests/install/test_install.sh
