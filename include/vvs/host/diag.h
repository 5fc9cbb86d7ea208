/* diag.h - a diagnostic for host-side readers and writers: where and why.
 *
 * Readers fill one on failure so the tool can print "file:line: message"
 * the way compilers do.  line is 1-based; 0 means "not tied to a line"
 * (I/O errors, a missing key noticed at the end of the file).
 */
#ifndef VVS_DIAG_H
#define VVS_DIAG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DIAG_MSG_LEN 256

typedef struct diag {
    int32_t line;           /* 1-based line of the problem, 0 if none */
    char msg[DIAG_MSG_LEN]; /* English, no trailing newline; "" when clear */
} diag;

/* Clear d (may be NULL). */
void diag_clear(diag *d);

/* Set d (may be NULL) to line and a printf-formatted message.  A message
 * longer than DIAG_MSG_LEN is cut with "..." so the reader can tell. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 3, 4)))
#endif
void diag_set(diag *d, int32_t line, const char *fmt, ...);

#ifdef __cplusplus
}
#endif

#endif /* VVS_DIAG_H */
