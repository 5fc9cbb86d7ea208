/* clock.c - the host layer's one clock (vvs/host/clock.h). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "vvs/host/clock.h"

#include <time.h>

double vvs_clock_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}
