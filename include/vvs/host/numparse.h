/* vvs/host/numparse.h - strict decimal numbers for the text readers (host side).
 *
 * C-locale decimal only ("12", "-0.5", "1e-3", "0." as OpenCV writes it).
 * Hexadecimal floats, trailing junk and empty tokens are malformed;
 * inf/nan in any spelling (including YAML's .Inf / .NaN) and values that
 * overflow are reported as non-finite so the reader can say so.
 *
 * Memory: none allocated.  Errors: a vvs_num_status (not a vvs_err: the
 * readers turn it into VVS_ERR_PARSE or VVS_ERR_NONFINITE with a line);
 * *out is written only on VVS_NUM_OK.
 */
#ifndef VVS_HOST_NUMPARSE_H
#define VVS_HOST_NUMPARSE_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vvs_num_status {
    VVS_NUM_OK = 0,
    VVS_NUM_MALFORMED = 1,
    VVS_NUM_NONFINITE = 2, /* inf, nan, overflow (of double or of vvs_real) */
    VVS_NUM_RANGE = 3      /* integer out of the requested range / not integral */
} vvs_num_status;

/* Parse tok[len] as a finite double. */
vvs_num_status vvs_num_parse_double(const char *tok, size_t len, double *out);

/* Parse tok[len] as a finite vvs_real (in a float build, a double beyond
 * FLT_MAX is non-finite, not undefined behaviour). */
vvs_num_status vvs_num_parse_real(const char *tok, size_t len, vvs_real *out);

/* Parse tok[len] as a decimal integer in [lo, hi]. */
vvs_num_status vvs_num_parse_int(const char *tok, size_t len, long lo, long hi, long *out);

/* Convert a finite double to vvs_real; VVS_NUM_NONFINITE if it does not fit. */
vvs_num_status vvs_num_to_real(double v, vvs_real *out);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_NUMPARSE_H */
