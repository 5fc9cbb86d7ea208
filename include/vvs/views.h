/* vvs/views.h - bookkeeping of the views kept for calibration: near
 * duplicates.
 *
 * Theory.  Two views of one target that differ little add little to a
 * calibration (the same tilt, the same place in the frame) and weigh that
 * pose twice.  A candidate view is a near duplicate when the mean image
 * distance between its points and those of some view already kept, point
 * for point, is below a threshold (pixels; 5 % of the image diagonal is a
 * good default).  Pure computation over caller arrays; no state.
 */
#ifndef VVS_VIEWS_H
#define VVS_VIEWS_H

#include "vvs/types.h"
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mean distance, pixels, between the image points a[k] and b[k], k < n.
 * VVS_ERR_INVALID for NULL or n < 1. */
vvs_err vvs_views_mean_move(const vvs_point *a, const vvs_point *b, int32_t n, vvs_real *move_px);

/* The smallest mean move from pts[n] to any of the nkept views stored one
 * after the other in kept[nkept * n] (+inf when nkept is 0), and whether
 * pts is new: *is_new = nearest >= min_move_px.  Either output may be NULL. */
vvs_err vvs_views_nearest(const vvs_point *pts, int32_t n, const vvs_point *kept, int32_t nkept,
                          vvs_real min_move_px, vvs_real *nearest_px, int32_t *is_new);

#ifdef __cplusplus
}
#endif

#endif /* VVS_VIEWS_H */
