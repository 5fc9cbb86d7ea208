/* vvs/track.h - following a known planar target from frame to frame (no
 * heap: the caller owns every buffer).
 *
 * Theory.  Each frame goes through four steps.
 *  1. Search window.  With the pose of the previous frame, the target's
 *     points are projected with it (the prediction) and the detector runs
 *     on their bounding box grown by a margin: a zero-copy sub-view of the
 *     frame, so its cost falls with the area.  If the target is not found
 *     there, or there is no previous pose, the whole frame is searched.
 *     (The detectors have no entry point that refines given points, so
 *     every frame is a detection, by vvs_detect_target; the window is what
 *     tracking saves.)
 *  2. Order.  A chessboard with rows + cols even looks the same after a
 *     half turn (a square one with rows even after a quarter turn), so do
 *     every symmetric circle grid and an asymmetric one with rows even; the
 *     detector then picks the origin by image position, which can jump as
 *     the target turns.  With a prediction the tracker keeps the ordering
 *     closest to it instead.
 *  3. Pose.  From the previous pose, vvs_pose_solve with a budget of
 *     max_iter iterations (budget_ok: a spent budget is an answer, the
 *     worst-case time per frame is bounded): state TRACKED.  If that solve
 *     fails or ends with an RMS error above max_rms_px, or there is no
 *     previous pose, vvs_pose_estimate solves from scratch (linear
 *     initialisation, VVS from each planar candidate): state DETECTED.
 *  4. Otherwise the frame is LOST and the next one searches everywhere.
 */
#ifndef VVS_TRACK_H
#define VVS_TRACK_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/types.h"
#include "vvs/error.h"
#include "vvs/camera.h"
#include "vvs/detect.h"
#include "vvs/image.h"
#include "vvs/solve.h"
#include "vvs/target.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vvs_track_state {
    VVS_TRACK_LOST = 0,     /* no target, or no pose */
    VVS_TRACK_DETECTED = 1, /* pose solved from scratch */
    VVS_TRACK_TRACKED = 2   /* pose refined from the previous frame's */
} vvs_track_state;

/* "lost", "detected", "tracked". */
const char *vvs_track_state_name(vvs_track_state s);

/* Reals of tracker workspace for frames up to width pixels wide, any target
 * type of rows x cols points (an integer constant expression). */
#define VVS_TRACK_WORK_LEN(width, rows, cols) VVS_DETECT_WORK_LEN(width, rows, cols)

/* Options.  A zeroed struct means all defaults. */
typedef struct vvs_track_opts {
    int32_t max_iter;       /* VVS iterations of a tracked frame's solve; 0 -> 10 */
    vvs_real max_rms_px;    /* a tracked solve ending above this RMS, pixels, is
                               redone from scratch; 0 -> 1.0 */
    vvs_real margin_px;     /* search window beyond the predicted points, pixels;
                               0 -> 1.5 x the largest predicted spacing, >= 16 */
    int32_t full_frame;     /* nonzero: always search the whole frame */
    vvs_detect_opts detect; /* passed to the detector of the target's type */
} vvs_track_opts;

typedef struct vvs_tracker {
    /* ---- internal: set by vvs_tracker_init / vvs_tracker_set_work, do not
     * write ---- */
    vvs_target target;
    vvs_camera cam;
    vvs_track_opts opts;
    vvs_real *work;   /* VVS_TRACK_WORK_LEN(max width, rows, cols) reals */
    size_t work_len;
    vvs_point *pts;   /* rows * cols: the last frame's correspondences */
    vvs_vec2 *pred;   /* rows * cols: predicted pixels */
    vvs_point *tmp;   /* rows * cols: scratch for reordering */
    int32_t n;        /* rows * cols */
    /* ---- internal: state between frames ---- */
    int32_t have_pose;
    vvs_pose pose;    /* cMo of the last frame that had one */
} vvs_tracker;

/* What one frame gave. */
typedef struct vvs_track_result {
    vvs_track_state state;
    vvs_err status;        /* VVS_OK unless LOST: VVS_ERR_NOT_FOUND (no target) or
                              the solver's / detector's error */
    vvs_pose pose;         /* cMo (metres, theta-u); valid unless LOST */
    vvs_err_stats err;     /* reprojection error of the final solve, pixels */
    int32_t iterations;    /* VVS iterations of the final solve */
    vvs_term termination;
    int32_t windowed;      /* found inside the search window */
    int32_t window[4];     /* x0 y0 x1 y1 of that window (half-open), pixels */
    int32_t reordered;     /* the ordering was turned to follow the prediction */
    int32_t retried;       /* a tracked solve was refused and redone from scratch */
    const vvs_point *pts;  /* the frame's correspondences (rows * cols) when the
                              target was found, else NULL; valid until the next step */
    vvs_detect_info info;  /* the detector's account (last search) */
} vvs_track_result;

/* Set up t for target tg (a chessboard or a circle grid) seen by cam, with
 * the caller's buffers: work[work_len] (VVS_TRACK_WORK_LEN of the widest
 * frame), pts[n], tmp[n], pred[n] with n >= rows * cols.  opts may be NULL.
 * VVS_ERR_INVALID / VVS_ERR_CAPACITY. */
vvs_err vvs_tracker_init(vvs_tracker *t, const vvs_target *tg, const vvs_camera *cam,
                         const vvs_track_opts *opts, vvs_real *work, size_t work_len,
                         vvs_point *pts, vvs_point *tmp, vvs_vec2 *pred, int32_t n);

/* Swap in another detector workspace work[work_len] (e.g. a larger one for
 * wider frames) and forget the previous pose.  VVS_ERR_INVALID. */
vvs_err vvs_tracker_set_work(vvs_tracker *t, vvs_real *work, size_t work_len);

/* Process one frame (img_len readable bytes, SIZE_MAX if unknown); *r is
 * always written.  Returns r->status. */
vvs_err vvs_tracker_step(vvs_tracker *t, const vvs_image *img, size_t img_len,
                         vvs_track_result *r);

/* Forget the previous pose: the next frame is searched from scratch. */
void vvs_tracker_reset(vvs_tracker *t);

#ifdef __cplusplus
}
#endif

#endif /* VVS_TRACK_H */
