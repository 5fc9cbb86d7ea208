#!/bin/sh
# Fails if a core object references an allocator or any symbol outside the
# allow-list of libm / string functions (nm -u on the static libraries).
# NM=arm-none-eabi-nm (or another target's nm) for cross-built libraries.
# On ARM EABI targets the run-time helpers of libgcc (__aeabi_*: soft-float
# arithmetic, integer division, 64-bit shifts) are allowed too; gcc turns
# sin+cos of one angle into sincos/sincosf.
# Libraries after --float are float builds (VVS_REAL=float): they must not
# reference any double-precision libm function either (sin, sqrt, atan2...:
# a double computation hidden in a float core).
#   tests/check_noheap.sh build/gcc-double/libvvs.a --float build/gcc-float/libvvs.a
set -eu
NM=${NM:-nm}
allow='^(sqrt|sqrtf|fabs|fabsf|sin|sinf|cos|cosf|sincos|sincosf|atan2|atan2f|acos|acosf|asin|asinf|floor|floorf|ceil|ceilf|exp|expf|log|logf|pow|powf|memcpy|memset|memmove|strcmp|__stack_chk_fail|__stack_chk_guard|_GLOBAL_OFFSET_TABLE_|__aeabi_[a-z0-9]+)$'
double_libm='^(sin|cos|tan|sincos|asin|acos|atan|atan2|sinh|cosh|tanh|asinh|acosh|atanh|exp|exp2|expm1|log|log2|log10|log1p|pow|sqrt|cbrt|hypot|fabs|floor|ceil|round|lround|llround|trunc|rint|lrint|nearbyint|fmod|remainder|fmin|fmax|fma|frexp|ldexp|modf|erf|erfc|tgamma|lgamma)$'
status=0
float=0
for lib in "$@"; do
  if [ "$lib" = --float ]; then float=1; continue; fi
  [ -f "$lib" ] || { echo "check_noheap: missing $lib"; exit 1; }
  bad=$($NM -u "$lib" 2>/dev/null | awk '{print $NF}' | grep -v ':$' | sort -u | grep -Ev "$allow" || true)
  # symbols defined inside the library itself are not external
  defined=$($NM --defined-only "$lib" 2>/dev/null | awk 'NF==3{print $3}' | sort -u)
  ext=""
  for s in $bad; do echo "$defined" | grep -qx "$s" || ext="$ext $s"; done
  if [ -n "$ext" ]; then echo "check_noheap: $lib references:$ext"; status=1;
  else echo "check_noheap: $lib references only the allow-list"; fi
  if [ $float -eq 1 ]; then
    dbl=$($NM -u "$lib" 2>/dev/null | awk '{print $NF}' | grep -v ':$' | sort -u | grep -E "$double_libm" || true)
    if [ -n "$dbl" ]; then echo "check_noheap: float build $lib calls double-precision libm:" $dbl; status=1;
    else echo "check_noheap: float build $lib calls no double-precision libm function"; fi
  fi
done
exit $status
