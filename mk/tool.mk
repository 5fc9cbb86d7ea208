# tool.mk - what the vvs tool links beyond libvvs_host + libvvs: image
# formats and the capture ports (issues 4 and 5).
#
# Knobs: VVS_WITH_PNG=0|1 lets src/host/imgfile.c read and write
#        PNG; JPEG follows VVS_WITH_TURBOJPEG (both detected for the target
#        by mk/features.mk).
# The top Makefile's $(CLI) rule links
#   $(CLI_SRC) $(CLI_EXTRA_LIBS) $(HOSTLIB) $(LIB) ... $(LDLIBS) $(CLI_EXTRA_LDLIBS)
# and this fragment fills the two variables.  (Included after ports.mk.)
#   $(BUILDDIR)/vvs-libcamera.so   the libcamera port as a module (below)

IMAGE_IO_DEFS :=
IMAGE_IO_LDLIBS :=
ifeq ($(VVS_WITH_TURBOJPEG),1)
IMAGE_IO_DEFS += -DVVS_WITH_TURBOJPEG
IMAGE_IO_LDLIBS += $(shell $(PKG_CONFIG) --libs libturbojpeg)
endif
ifeq ($(VVS_WITH_PNG),1)
IMAGE_IO_DEFS += -DVVS_WITH_PNG $(patsubst -I%,-isystem %,$(shell $(PKG_CONFIG) --cflags libpng))
IMAGE_IO_LDLIBS += $(shell $(PKG_CONFIG) --libs libpng)
endif
$(BUILDDIR)/host/imgfile.o: CPPFLAGS += $(IMAGE_IO_DEFS)

# The tool: the ports in front of the host layer (the file port decodes
# with it) and the core, then the ports' and imgfile's libraries
# (libturbojpeg once).
CLI_EXTRA_LIBS += $(PORTSLIB)
CLI_EXTRA_LDLIBS += $(sort $(PORTS_LDLIBS) $(IMAGE_IO_LDLIBS))
$(CLI): $(PORTSLIB)

# libcamera: the port is built a second time, position independent, as a
# module the tool dlopen()s for --libcamera only (at $VVS_LIBCAMERA_MODULE,
# else next to itself, else in ../lib/vvs/: mk/install.mk puts it there).
# Linked in, libcamera would load ~25 more shared libraries (gnutls,
# lttng-ust...) on every run of the tool: about 40 ms each time, 4x the
# tool's own start-up.
LCMOD := $(BUILDDIR)/vvs-libcamera.so
LCMOD_OBJ := $(patsubst ports/libcamera/%.cpp,$(BUILDDIR)/lcmod/%.o,$(LIBCAMERA_SRC))
ifeq ($(VVS_WITH_LIBCAMERA),1)
$(CLI): $(LCMOD)
all: $(LCMOD)
# clang's UBSan runtime has its C++ half (the port's vptr checks) only when
# asked for, as the tool is linked as C
ifeq ($(SAN),1)
ifneq ($(findstring clang,$(CCNAME)),)
CLI_EXTRA_LDLIBS += -fsanitize-link-c++-runtime -lstdc++
endif
endif
endif
$(BUILDDIR)/lcmod/%.o: ports/libcamera/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CPPFLAGS) $(LIBCAMERA_CFLAGS) $(CXXFLAGS) -fPIC -c $< -o $@
$(LCMOD): $(LCMOD_OBJ)
	$(CXX) -shared $(LDFLAGS) $(LCMOD_OBJ) $(LIBCAMERA_LIBS) -o $@
-include $(LCMOD_OBJ:.o=.d)

# Unit tests of imgfile link its libraries.
$(BUILDDIR)/tests/test_imgfile: TEST_CPPFLAGS += $(IMAGE_IO_DEFS)

# Debian packages for PNG input and output.
VVS_PKGS_tool := libpng-dev pkg-config
$(eval $(call vvs_deps,tool))


# The fuzz targets of the image decoders and the target specs (tests/fuzz/
# fuzz_image.c, fuzz_targetspec.c) are listed in mk/fuzz.mk; the decoders'
# libraries are this fragment's.
$(BUILDDIR)/fuzz/replay_image: LDLIBS += $(IMAGE_IO_LDLIBS)
