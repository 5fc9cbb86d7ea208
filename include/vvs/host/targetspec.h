/* vvs/host/targetspec.h - calibration targets named on the command line (host side).
 *
 *   chessboard:COLSxROWS:SQUARE          inner corners, square side
 *   circles:COLSxROWS:SPACING[:RADIUS]   symmetric grid of discs
 *   acircles:COLSxROWS:SPACING[:RADIUS]  OpenCV's asymmetric grid
 *
 * COLSxROWS is OpenCV's patternSize order: points per row first, so
 * chessboard:9x6:0.025 is 9 columns by 6 rows of inner corners (cols 9,
 * rows 6 in vvs_target), x along the 9-point rows.  Lengths are metres, or
 * carry a unit: 0.025, 25mm, 2.5cm, 0.025m.  RADIUS defaults to SPACING / 4.
 * Everything vvs_target_check refuses is refused here with a message, and
 * so is a length of 2 m or more (a forgotten unit: "25" for 25 mm).
 *
 * Memory: none allocated.  Errors: a vvs_err, the vvs_diag (may be NULL)
 * filled on failure, outputs untouched.
 */
#ifndef VVS_HOST_TARGETSPEC_H
#define VVS_HOST_TARGETSPEC_H

#include <stddef.h>
#include "vvs.h"
#include "vvs/target.h"
#include "vvs/host/diag.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VVS_TARGETSPEC_MAX_LEN 128 /* bytes of a formatted spec, terminator included */

/* Parse spec into *t (untouched on failure).  VVS_OK, or VVS_ERR_PARSE /
 * VVS_ERR_INVALID / VVS_ERR_CAPACITY with d->msg saying what is wrong
 * (d->line is 0). */
vvs_err vvs_targetspec_parse(const char *spec, vvs_target *t, vvs_diag *d);

/* The spec of t ("chessboard:9x6:0.025") into buf[cap]; VVS_ERR_CAPACITY
 * when it does not fit, VVS_ERR_INVALID for a target vvs_target_check
 * refuses. */
vvs_err vvs_targetspec_format(const vvs_target *t, char *buf, size_t cap);

/* "chessboard", "circles", "acircles"; "?" for another value. */
const char *vvs_targetspec_type_name(vvs_target_type type);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_TARGETSPEC_H */
