/* calib_start.c - starting poses from given intrinsics (vvs/calib_start.h). */
#include "vvs/calib_start.h"

#include <stddef.h>

#include "vvs/pose.h"

vvs_err vvs_calib_start_poses(const vvs_camera *cam, const vvs_view *views, int32_t nviews,
                              const vvs_pose *guesses, const int32_t *has_guess, vvs_pose *poses,
                              int32_t *failed)
{
    int32_t i;
    if (failed)
        *failed = -1;
    if (!cam || !views || !poses || nviews < 0)
        return VVS_ERR_INVALID;
    for (i = 0; i < nviews; i++) {
        vvs_err e;
        if (guesses && has_guess && has_guess[i]) {
            poses[i] = guesses[i];
            continue;
        }
        e = vvs_pose_estimate(cam, views[i].pts, views[i].n, NULL, &poses[i], NULL, NULL);
        if (e != VVS_OK) {
            if (failed)
                *failed = i;
            return e;
        }
    }
    return VVS_OK;
}
