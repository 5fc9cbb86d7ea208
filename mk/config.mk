# config.mk - a build directory's objects follow its configuration.
#
# Everything that changes what the compiler or the linker is given (the
# compilers and their versions, flags, precision, sanitizers, the cross
# prefix, FMA, and the optional libraries found for the target with their
# flags) is written to $(BUILDDIR)/config.stamp when it differs from what is
# there; every object and program of the build directory depends on the
# stamp.  So `make demo; make check`, or installing libturbojpeg0-dev between
# two builds, rebuilds what the change touches, and an unchanged
# configuration rebuilds nothing.  Included last: it sees every fragment's
# flags.  tests/make/test_stamp.sh checks both halves.

VVS_STAMP := $(BUILDDIR)/config.stamp
VVS_CONFIG = cc=$(CC) $(shell $(CC) -dumpversion 2>/dev/null) $(VVS_MULTIARCH) | \
  cxx=$(CXX) | ar=$(AR) | cppflags=$(CPPFLAGS) | cflags=$(CFLAGS) | \
  cxxflags=$(CXXFLAGS) | ldflags=$(LDFLAGS) | ldlibs=$(LDLIBS) | \
  features: jpeg=$(VVS_WITH_TURBOJPEG) png=$(VVS_WITH_PNG) libcamera=$(VVS_WITH_LIBCAMERA) | \
  ports=$(PORTS_DEFS) $(PORTS_LDLIBS) | image_io=$(IMAGE_IO_DEFS) $(IMAGE_IO_LDLIBS) | \
  libcamera=$(LIBCAMERA_CFLAGS) $(LIBCAMERA_LIBS) | test=$(TEST_CPPFLAGS) $(TEST_LIBS)
VVS_CONFIG_NOW := $(strip $(VVS_CONFIG))
ifneq ($(file < $(VVS_STAMP)),$(VVS_CONFIG_NOW))
$(shell mkdir -p $(BUILDDIR))
$(file > $(VVS_STAMP),$(VVS_CONFIG_NOW))
endif

$(CORE_OBJ) $(HOST_OBJ) $(TEST_SUPPORT_OBJ) $(TEST_BIN) $(CLI) $(PORTS_OBJ) $(LIBCAMERA_OBJ) \
  $(LCMOD_OBJ) $(LCMOD) $(FUZZ_REPLAY) $(DETECT_FUZZ_REPLAY): $(VVS_STAMP)
