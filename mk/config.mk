# config.mk - a build directory's objects follow its configuration.
#
# Everything that changes what the compiler or the linker is given (the
# compilers and their versions, flags, precision, sanitizers, the cross
# prefix, FMA, and the optional libraries found for the target with their
# flags) is written to <dir>/config.stamp when it differs from what is
# there; every object and program of the directory depends on the stamp.
# So `make demo; make check`, or installing libturbojpeg0-dev between two
# builds, rebuilds the build directory, and an unchanged configuration
# rebuilds nothing.  `make -n` leaves the stamp alone; `make -q` leaves it
# alone and reports the directory out of date.  Included last: it sees every
# fragment's flags.  tests/make/test_stamp.sh checks both halves.
ifneq ($(firstword $(sort 4.2 $(MAKE_VERSION))),4.2)
$(error GNU make 4.2 or later is needed (this is $(MAKE_VERSION)))
endif

# $(call vvs_stamp,dir,configuration text): the stamp's path, written when the text changed
VVS_MAKE_DRY := $(findstring n,$(filter-out -%,$(firstword $(MAKEFLAGS))))$(findstring q,$(filter-out -%,$(firstword $(MAKEFLAGS))))
define vvs_stamp_rules
ifneq ($$(file < $(1)/config.stamp),$(2))
ifeq ($(VVS_MAKE_DRY),)
$$(shell mkdir -p $(1))
$$(file > $(1)/config.stamp,$(2))
else
$(1)/config.stamp: vvs-stamp-changed ; @:
endif
endif
endef
vvs_stamp = $(eval $(call vvs_stamp_rules,$(1),$(strip $(2))))$(1)/config.stamp
.PHONY: vvs-stamp-changed
vvs-stamp-changed:

vvs_cc_id = $(1) $(shell $(firstword $(1)) -dumpfullversion 2>/dev/null || $(firstword $(1)) -dumpversion 2>/dev/null)
VVS_STAMP := $(call vvs_stamp,$(BUILDDIR),cc=$(call vvs_cc_id,$(CC)) $(VVS_MULTIARCH) | \
  cxx=$(call vvs_cc_id,$(CXX)) | ar=$(AR) | cppflags=$(CPPFLAGS) | cflags=$(CFLAGS) | \
  cxxflags=$(CXXFLAGS) | ldflags=$(LDFLAGS) | ldlibs=$(LDLIBS) | \
  features: jpeg=$(VVS_WITH_TURBOJPEG) png=$(VVS_WITH_PNG) libcamera=$(VVS_WITH_LIBCAMERA) | \
  ports=$(PORTS_DEFS) $(PORTS_LDLIBS) | image_io=$(IMAGE_IO_DEFS) $(IMAGE_IO_LDLIBS) | \
  libcamera=$(LIBCAMERA_CFLAGS) $(LIBCAMERA_LIBS) | test=$(TEST_CPPFLAGS) $(TEST_LIBS))
$(CORE_OBJ) $(HOST_OBJ) $(TEST_SUPPORT_OBJ) $(TEST_BIN) $(CLI) $(PORTS_OBJ) $(LIBCAMERA_OBJ) \
  $(LCMOD_OBJ) $(LCMOD) $(FUZZ_REPLAY) $(DETECT_FUZZ_REPLAY): $(VVS_STAMP)

# the libFuzzer build directory (mk/fuzz.mk) has its own compiler and flags
FUZZ_STAMP := $(call vvs_stamp,$(FUZZ_DIR),cc=$(call vvs_cc_id,$(FUZZ_CC)) | \
  cflags=$(FUZZ_CFLAGS) | ldlibs=$(IMAGE_IO_LDLIBS))
$(FUZZ_OBJ) $(FUZZ_BIN): $(FUZZ_STAMP)
