/* vvs/calib_start.h - starting poses for vvs_calib_solve when the
 * intrinsics are roughly known (e.g. from a data sheet).
 *
 * Theory.  vvs_calibrate starts from the linear initialisation; with
 * intrinsics given instead, each view needs a starting pose: its own guess
 * when the caller has one, else the pose estimated from the view's points
 * under those intrinsics (vvs_pose_estimate).  Pure computation.
 */
#ifndef VVS_CALIB_START_H
#define VVS_CALIB_START_H

#include "vvs/calib.h"
#include "vvs/camera.h"

#ifdef __cplusplus
extern "C" {
#endif

/* poses[i] = guesses[i] when guesses and has_guess[i] are set, else the
 * pose of views[i] under cam.  On failure *failed (may be NULL) is the
 * view at fault (else -1) and the error is vvs_pose_estimate's; poses of
 * the views before it are written. */
vvs_err vvs_calib_start_poses(const vvs_camera *cam, const vvs_view *views, int32_t nviews,
                              const vvs_pose *guesses, const int32_t *has_guess, vvs_pose *poses,
                              int32_t *failed);

#ifdef __cplusplus
}
#endif

#endif /* VVS_CALIB_START_H */
