#!/bin/sh
# test_install.sh - vvs as an integrator gets it (`make check-install`):
# `make install` into a scratch prefix (and the same into a DESTDIR), then
#   - consumer.c built with `cc $(pkg-config --cflags --libs vvs-host)` and
#     ports.c with `pkg-config --static --libs vvs-ports`;
#   - the same two from a CMake project with find_package(vvs)
#     (tests/install/cmake: vvs::host, vvs::ports);
#   - the installed tool: its version, and the libcamera module it finds in
#     ../lib/vvs/ (when built);
#   - the firmware example built by CMake with the repository as a
#     subdirectory and a toolchain file (tests/install/firmware,
#     arm-none-eabi.cmake), run under qemu-system-arm like mk/firmware.mk
#     runs it: exit status 0, a "result: PASS" line, no allocator linked;
#   - `make uninstall` leaves no file behind.
# Every program reports the precision it was compiled with: it must be the
# installed libraries' (VVS_REAL), so the installed flags carry it.
#
# Env: MAKE, CC, BUILDDIR, VVS_REAL, VVS_WITH_LIBCAMERA (the build's),
#      FW_GEN (the firmware example's generated files, `make firmware-gen`).
set -u
. "$(dirname "$0")/../support/check.sh"
MAKE=${MAKE:-make}
CC=${CC:-cc}
REAL=${VVS_REAL:-double}
FW_GEN=${FW_GEN:?set FW_GEN}
SRC=$PWD
T=$PWD/${BUILDDIR:?set BUILDDIR}/install-test
P=$T/prefix
QEMU_TIMEOUT=300
FAILS=0
CHECKS=0
rm -rf "$T"
mkdir -p "$T" || exit 1

# installs: into a prefix, and staged into a DESTDIR (the same files)
run install 0 "$MAKE" --no-print-directory install PREFIX="$P" DESTDIR= || exit 1
run install_destdir 0 "$MAKE" --no-print-directory install PREFIX=/usr/local DESTDIR="$T/stage"
(cd "$P" && find . -type f | sort) >"$T/prefix.list"
(cd "$T/stage/usr/local" && find . -type f | sort) >"$T/stage.list"
if cmp -s "$T/prefix.list" "$T/stage.list"; then ok; else fail "DESTDIR install: other files than PREFIX's"; fi
expect_in "$T/stage/usr/local/lib/pkgconfig/vvs.pc" "prefix=/usr/local" "DESTDIR install's vvs.pc"

# pkg-config
PKG_CONFIG_PATH=$P/lib/pkgconfig
export PKG_CONFIG_PATH
version=$("$P/bin/vvs" --version | sed -n 's/^vvs \([0-9.]*\) .*/\1/p')
run modversion 0 pkg-config --modversion vvs-ports
expect_in "$T/modversion.out" "$version" "pkg-config --modversion (the tool says $version)"
run cflags 0 pkg-config --cflags vvs
if [ "$REAL" = float ]; then expect_in "$T/cflags.out" "-DVVS_USE_FLOAT" "float build: vvs.pc Cflags"
elif grep -q VVS_USE_FLOAT "$T/cflags.out"; then fail "double build: vvs.pc Cflags say float"; else ok; fi
# shellcheck disable=SC2046,SC2086  # CC and the flags are words
run pc_build 0 $CC -std=c99 -Wall -Wextra -Werror $(pkg-config --cflags vvs-host) \
    "$SRC/tests/install/consumer.c" $(pkg-config --libs vvs-host) -o "$T/pc_consumer" &&
    run pc_consumer 0 "$T/pc_consumer" "$T/pc.pts" &&
    expect_in "$T/pc_consumer.out" "reals: $REAL" "pkg-config consumer"
# shellcheck disable=SC2046,SC2086
run pc_ports_build 0 $CC -std=c99 -Wall -Wextra -Werror $(pkg-config --cflags vvs-ports) \
    "$SRC/tests/install/ports.c" $(pkg-config --static --libs vvs-ports) -o "$T/pc_ports" &&
    run pc_ports 0 "$T/pc_ports"

# find_package(vvs)
run cmake_config 0 cmake -S "$SRC/tests/install/cmake" -B "$T/cmake" -DCMAKE_PREFIX_PATH="$P" \
    -DCMAKE_C_COMPILER="$CC" &&
    expect_in "$T/cmake_config.out" "vvs $version, $REAL reals" "find_package(vvs)" &&
    run cmake_build 0 cmake --build "$T/cmake" &&
    run cmake_consumer 0 "$T/cmake/consumer" "$T/cmake.pts" &&
    expect_in "$T/cmake_consumer.out" "reals: $REAL" "CMake consumer" &&
    run cmake_ports 0 "$T/cmake/consumer_ports"
run cmake_too_new 1 cmake -S "$SRC/tests/install/cmake" -B "$T/cmake-new" -DCMAKE_PREFIX_PATH="$P" \
    -DCMAKE_C_COMPILER="$CC" -DVVS_WANT=9.0

# the installed tool and its libcamera module (no camera here: any error
# but "cannot load the libcamera port" shows the module was found)
run tool 0 "$P/bin/vvs" --version
if [ "${VVS_WITH_LIBCAMERA:-0}" = 1 ]; then
    env -u VVS_LIBCAMERA_MODULE "$P/bin/vvs" track --libcamera --target chessboard:9x6:0.025 \
        --intrinsics 800,800,320,240 --frames 1 >"$T/lc.out" 2>&1
    if grep -q "cannot load the libcamera port" "$T/lc.out"; then
        fail "installed tool: no libcamera module in $P/lib/vvs:"; sed 's/^/    /' "$T/lc.out"
    else ok; fi
fi

# the firmware example: CMake, add_subdirectory, a toolchain file, QEMU
run fw_config 0 cmake -S "$SRC/tests/install/firmware" -B "$T/fw" \
    -DCMAKE_TOOLCHAIN_FILE="$SRC/tests/install/arm-none-eabi.cmake" -DCMAKE_BUILD_TYPE=Release \
    -DVVS_SOURCE_DIR="$SRC" -DFW_GENDIR="$FW_GEN" &&
    run fw_build 0 cmake --build "$T/fw" &&
    if arm-none-eabi-nm "$T/fw/vvs_fw.elf" | grep -Eq ' (malloc|_malloc_r|calloc|realloc|free|_free_r|_sbrk|_sbrk_r)$'; then
        fail "firmware (CMake): an allocator is linked in"
    else ok; fi &&
    run fw_run 0 timeout $QEMU_TIMEOUT qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -kernel "$T/fw/vvs_fw.elf" &&
    expect_in "$T/fw_run.err" "result: PASS" "firmware (CMake) under qemu-system-arm (semihosting: stderr)"

run uninstall 0 "$MAKE" --no-print-directory uninstall PREFIX="$P" DESTDIR=
left=$(find "$P" -type f | head -5)
if [ -z "$left" ]; then ok; else fail "make uninstall left: $left"; fi

echo "test_install.sh: $CHECKS checks, $FAILS failed"
[ "$FAILS" -eq 0 ] && echo "tests (install): 1 passed, 0 failed" || echo "tests (install): 0 passed, 1 failed"
[ "$FAILS" -eq 0 ]
