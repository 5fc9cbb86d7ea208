/* vvs/host/diag.h - a diagnostic for host-side readers and writers: where and why.
 *
 * Readers fill one on failure so the tool can print "file:line: message"
 * the way compilers do.  line is 1-based; 0 means "not tied to a line"
 * (I/O errors, a missing key noticed at the end of the file).
 *
 * Memory: a caller-owned fixed-size struct, nothing allocated.  Every host
 * function that takes a vvs_diag accepts NULL (no message wanted).
 */
#ifndef VVS_HOST_DIAG_H
#define VVS_HOST_DIAG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VVS_DIAG_MSG_LEN 256

typedef struct vvs_diag {
    int32_t line;           /* 1-based line of the problem, 0 if none */
    char msg[VVS_DIAG_MSG_LEN]; /* English, no trailing newline; "" when clear */
} vvs_diag;

/* Clear d (may be NULL). */
void vvs_diag_clear(vvs_diag *d);

/* Set d (may be NULL) to line and a printf-formatted message.  A message
 * longer than VVS_DIAG_MSG_LEN is cut with "..." so the reader can tell. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 3, 4)))
#endif
void vvs_diag_set(vvs_diag *d, int32_t line, const char *fmt, ...);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_DIAG_H */
