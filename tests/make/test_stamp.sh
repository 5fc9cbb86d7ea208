#!/bin/sh
# test_stamp.sh - a build directory's objects follow its configuration
# (mk/config.mk): turning an optional library on, as installing it between
# two builds does, rebuilds the objects that use it; building again with the
# same configuration rebuilds nothing; turning it off rebuilds them again.
#
# The library is made to appear by a pkg-config stand-in that hides
# libturbojpeg until told otherwise, so the auto-detection itself is tested
# (not only VVS_WITH_TURBOJPEG=1 on the command line).  Needs
# libturbojpeg0-dev (deps-ports).
set -u
MAKE=${MAKE:-make}
T=build/stamp-test
rm -rf "$T"
mkdir -p "$T/bin" || exit 1
FAILS=0
CHECKS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
check() { CHECKS=$((CHECKS + 1)); }
cat > "$T/bin/pkg-config" <<'PC'
#!/bin/sh
# hides libturbojpeg unless $STAMP_TEST_JPEG is 1
for a in "$@"; do
    [ "$a" = libturbojpeg ] && [ "${STAMP_TEST_JPEG:-0}" != 1 ] && exit 1
done
exec /usr/bin/pkg-config "$@"
PC
chmod +x "$T/bin/pkg-config"
OBJ=$T/out/host/imgfile.o  # the image decoder (the file port and the tool use it)
GOALS="lib ports $T/out/vvs"
# mk/features.mk detects: VVS_WITH_* must come from the stand-in, not the environment
# (PNG and libcamera off: only the time of building them twice would change)
b() { env -u VVS_WITH_TURBOJPEG STAMP_TEST_JPEG=$1 "$MAKE" --no-print-directory -j2 \
        BUILDDIR=$T/out PKG_CONFIG="$PWD/$T/bin/pkg-config" VVS_WITH_PNG=0 VVS_WITH_LIBCAMERA=0 \
        ${2:-} $GOALS; }
uses_jpeg() { nm "$OBJ" 2>/dev/null | grep -q ' U tjDecompress'; }

b 0 >"$T/off.log" 2>&1 || { fail "build with JPEG hidden"; tail -20 "$T/off.log"; }
check; uses_jpeg && fail "JPEG hidden, but $OBJ calls libturbojpeg"
check; b 0 -q || fail "same configuration again: make -q says something is out of date"
sleep 1
check; b 1 -q && fail "JPEG installed: make -q says nothing to rebuild"
b 1 >"$T/on.log" 2>&1 || { fail "build with JPEG"; tail -20 "$T/on.log"; }
check; uses_jpeg || fail "JPEG installed, but $OBJ was not rebuilt with it"
check; "$T/out/vvs" detect --help | grep -q 'this build reads .*JPEG' || fail "tool not relinked with JPEG"
check; b 1 -q || fail "JPEG build again: make -q says something is out of date"
b 0 >"$T/off2.log" 2>&1 || { fail "build with JPEG hidden again"; tail -20 "$T/off2.log"; }
check; uses_jpeg && fail "JPEG hidden again, but $OBJ still calls libturbojpeg"
check; "$T/out/vvs" detect --help | grep -q 'this build reads .*JPEG' && fail "tool still reads JPEG"
echo "test_stamp.sh: $CHECKS checks, $FAILS failed"
if [ "$FAILS" -eq 0 ]; then
    rm -rf "$T"
    echo "tests (build stamp): 1 passed, 0 failed"
else
    echo "tests (build stamp): 0 passed, 1 failed"
    exit 1
fi
