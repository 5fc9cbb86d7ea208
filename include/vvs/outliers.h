/* vvs/outliers.h - flagging the views of a calibration whose error stands
 * out.
 *
 * Theory.  One bad view (a misdetected board, motion blur) raises its own
 * reprojection error far more than the others'.  A view is an outlier
 * when its RMS error exceeds both ratio x the median RMS of the views and
 * min_px: the ratio makes the test scale-free, the floor keeps a set of
 * excellent views (all under a fifth of a pixel) from being thinned for
 * nothing.  With fewer than 3 views the median means little: none is
 * flagged.  Pure computation; the caller provides n reals of workspace.
 */
#ifndef VVS_OUTLIERS_H
#define VVS_OUTLIERS_H

#include "vvs/types.h"
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VVS_OUTLIER_RATIO VVS_R(3.0)  /* default ratio to the median */
#define VVS_OUTLIER_MIN_PX VVS_R(0.2) /* default floor, pixels */

typedef struct vvs_outlier_opts {
    vvs_real ratio;  /* x the median view RMS; 0 -> VVS_OUTLIER_RATIO */
    vvs_real min_px; /* pixels; 0 -> VVS_OUTLIER_MIN_PX */
} vvs_outlier_opts;

/* rms_px[n]: each view's RMS error (pixels); valid[n] (may be NULL: all):
 * nonzero for the views that count (those with a pose).  flags[n]
 * receives 1 for an outlier, 0 otherwise; *count the outliers.
 * work[work_len >= n] is scratch.  opts may be NULL.
 * VVS_ERR_INVALID for NULL arrays or n < 0; VVS_ERR_CAPACITY for short work. */
vvs_err vvs_flag_outliers(const vvs_real *rms_px, const int32_t *valid, int32_t n,
                          const vvs_outlier_opts *opts, vvs_real *work, size_t work_len,
                          int32_t *flags, int32_t *count);

#ifdef __cplusplus
}
#endif

#endif /* VVS_OUTLIERS_H */
