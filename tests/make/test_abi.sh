#!/bin/sh
# test_abi.sh - a program compiled for one precision does not link with a
# libvvs built for the other (vvs/types.h: the vvs_abi_*_v1 reference), and
# links with its own; also with --gc-sections and -s, and in C++.
#   sh tests/make/test_abi.sh DOUBLE_LIB FLOAT_LIB   (CC, CXX: compilers)
set -u
CC=${CC:-cc}
CXX=${CXX:-c++}
LIB_double=$1
LIB_float=$2
T=build/abi-test
rm -rf "$T"
mkdir -p "$T" || exit 1
FAILS=0
CHECKS=0
. tests/support/check.sh
cat > "$T/prog.c" <<'C'
#include "vvs.h"
int main(void)
{
    vvs_camera cam;
    return vvs_camera_init(&cam, VVS_MODEL_PERSPECTIVE, 640, 480, VVS_R(500.0), VVS_R(500.0),
                           VVS_R(320.0), VVS_R(240.0)) == VVS_OK ? 0 : 1;
}
C
cp "$T/prog.c" "$T/prog.cpp"
for prog in double float; do
    def=""
    [ "$prog" = float ] && def=-DVVS_USE_FLOAT
    run "cc-$prog" 0 $CC -std=c99 -Wall -Wextra -pedantic -Werror -Iinclude $def -c "$T/prog.c" \
        -o "$T/prog-$prog.o"
    run "cxx-$prog" 0 $CXX -Wall -Wextra -Werror -Iinclude $def -c "$T/prog.cpp" \
        -o "$T/progxx-$prog.o"
    for lib in double float; do
        for ld in "" "-Wl,--gc-sections -s"; do
            want=0
            [ "$prog" != "$lib" ] && want=1
            tag="$prog-prog-$lib-lib${ld:+-gc}"
            eval "l=\$LIB_$lib"
            run "link-$tag" $want $CC $ld "$T/prog-$prog.o" "$l" -lm -o "$T/$tag"
            run "linkxx-$tag" $want $CXX $ld "$T/progxx-$prog.o" "$l" -lm -o "$T/xx-$tag"
            if [ $want -eq 1 ]; then
                expect_in "$T/link-$tag.err" "vvs_abi_${prog}_v1" "link-$tag"
            else
                run "run-$tag" 0 "$T/$tag"
            fi
        done
    done
done
echo "test_abi: $CHECKS checks, $FAILS failures"
[ "$FAILS" -eq 0 ]
