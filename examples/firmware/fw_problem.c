/* fw_problem.c - the three solves of the firmware example, on static data
 * and static memory only. */
#include <string.h>
#include "fw_problem.h"

/* Multi-view calibration workspace: an integer constant expression, so it
 * is a file-scope static array (no heap, no large stack frame). */
static vvs_real calib_work[VVS_CALIB_WORK_LEN(FW_NVIEWS)];

void fw_run_pose_solve(fw_results *r)
{
    r->pose_solve = fw_pose_guess;
    r->pose_solve_err = vvs_pose_solve(&fw_cam, fw_pose_pts, FW_NPTS, NULL, &r->pose_solve,
                                       &r->pose_solve_rep);
}

void fw_run_pose_estimate(fw_results *r)
{
    memset(&r->pose_est, 0, sizeof r->pose_est);
    r->pose_est_ambiguity = VVS_R(0.0);
    r->pose_est_err = vvs_pose_estimate(&fw_cam, fw_pose_pts, FW_NPTS, NULL, &r->pose_est,
                                        &r->pose_est_ambiguity, &r->pose_est_rep);
}

void fw_run_calibrate(fw_results *r)
{
    vvs_view views[FW_NVIEWS];
    int32_t v;
    for (v = 0; v < FW_NVIEWS; v++) {
        views[v].pts = fw_calib_pts[v];
        views[v].n = FW_NPTS;
    }
    /* no guess: only the model and the image size */
    memset(&r->calib_cam, 0, sizeof r->calib_cam);
    r->calib_cam.model = fw_cam.model;
    r->calib_cam.width = fw_cam.width;
    r->calib_cam.height = fw_cam.height;
    memset(r->calib_poses, 0, sizeof r->calib_poses);
    r->calib_err = vvs_calibrate(&r->calib_cam, views, FW_NVIEWS, NULL, calib_work,
                                 sizeof calib_work / sizeof calib_work[0], r->calib_poses,
                                 &r->calib_rep, NULL);
}
