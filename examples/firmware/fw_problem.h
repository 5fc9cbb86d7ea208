/* fw_problem.h - the problems the firmware example solves, shared by the
 * firmware, the host program that precomputes the expected results and the
 * instruction-count benchmark.
 *
 * The data (fw_data.c) is generated on the host at build time by gen_data.c
 * with the core's vvs/synth.h, written as exact hex literals of double
 * values wrapped in VVS_R(), so a float build rounds the very same numbers.
 * The expected results (fw_expect_<real>.c) come from running
 * fw_problem.c on the host in the same precision (gen_expect.c).
 */
#ifndef VVS_FW_PROBLEM_H
#define VVS_FW_PROBLEM_H

#include "vvs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FW_NPTS 54   /* a 9 x 6 chessboard, 25 mm squares */
#define FW_NVIEWS 5  /* calibration views */

/* Generated data (fw_data.c). */
extern const vvs_camera fw_cam;       /* true camera, VVS_MODEL_RADIAL, 640 x 480 */
extern const vvs_pose fw_pose_truth;  /* cMo of the pose problem */
extern const vvs_pose fw_pose_guess;  /* fw_pose_truth moved by a fixed twist */
extern const vvs_point fw_pose_pts[FW_NPTS];
extern const vvs_pose fw_calib_truth[FW_NVIEWS];
extern const vvs_point fw_calib_pts[FW_NVIEWS][FW_NPTS];
extern const double fw_noise_px;      /* pixel noise sigma of the data */

/* What one run produces. */
typedef struct fw_results {
    vvs_err pose_solve_err;           /* vvs_pose_solve from fw_pose_guess */
    vvs_pose pose_solve;
    vvs_report pose_solve_rep;
    vvs_err pose_est_err;             /* vvs_pose_estimate, no guess */
    vvs_pose pose_est;
    vvs_report pose_est_rep;
    vvs_real pose_est_ambiguity;
    vvs_err calib_err;                /* vvs_calibrate, 5 views, no guess */
    vvs_camera calib_cam;
    vvs_pose calib_poses[FW_NVIEWS];
    vvs_report calib_rep;
} fw_results;

void fw_run_pose_solve(fw_results *r);
void fw_run_pose_estimate(fw_results *r);
void fw_run_calibrate(fw_results *r);

/* Expected results: the host's, same precision (fw_expect_<real>.c). */
typedef struct fw_expect {
    vvs_err pose_solve_err;
    vvs_pose pose_solve;
    int32_t pose_solve_iter;
    vvs_real pose_solve_rms;          /* px */
    vvs_err pose_est_err;
    vvs_pose pose_est;
    int32_t pose_est_iter;
    vvs_real pose_est_rms;            /* px */
    vvs_err calib_err;
    vvs_camera calib_cam;
    vvs_pose calib_poses[FW_NVIEWS];
    int32_t calib_iter;
    vvs_real calib_rms;               /* px */
    vvs_real calib_stddev_p[VVS_CAM_MAX_PARAMS];
} fw_expect;

extern const fw_expect fw_host;
extern const char fw_host_desc[];     /* compiler and flags of the host run */

#ifdef __cplusplus
}
#endif

#endif /* VVS_FW_PROBLEM_H */
