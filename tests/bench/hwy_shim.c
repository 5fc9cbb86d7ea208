/* hwy_shim.c - preloaded only into the callgrind run of the bench.
 *
 * libvisp_vision pulls in libvisp_io -> libopencv_videoio -> libavcodec ->
 * libjxl -> libhwy, whose static initialiser times the clock with RDTSCP.
 * On this kind of (virtual) CPU valgrind 3.19 does not accept RDTSCP and
 * the process dies with SIGILL before main.  This library interposes the
 * one function (called through the PLT) that runs it; nothing the bench
 * measures uses libhwy.  Build: cc -shared -fPIC -O2 hwy_shim.c. */
#include <stdint.h>

uint64_t _ZN3hwy8platform15TimerResolutionEv(void);

/* hwy::platform::TimerResolution(): a lower bound on the timer resolution in
 * ticks; any positive value will do for an encoder we never call */
uint64_t _ZN3hwy8platform15TimerResolutionEv(void) { return 1u; }
