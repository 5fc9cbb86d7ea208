/* vvs/host/clock.h - the host layer's one clock.
 *
 * Milliseconds of CLOCK_MONOTONIC (POSIX): for frame times and latencies,
 * never for the time of day.  It cannot fail on a POSIX system, so it
 * returns the value itself.
 */
#ifndef VVS_HOST_CLOCK_H
#define VVS_HOST_CLOCK_H
#ifdef __cplusplus
extern "C" {
#endif

/* Milliseconds since an arbitrary fixed point (CLOCK_MONOTONIC). */
double vvs_clock_ms(void);

#ifdef __cplusplus
}
#endif
#endif /* VVS_HOST_CLOCK_H */
