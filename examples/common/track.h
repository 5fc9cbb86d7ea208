/* track.h - following a known planar target from frame to frame (host
 * side; no heap: the caller owns every buffer).
 *
 * Theory.  Each frame goes through four steps.
 *  1. Search window.  With the pose of the previous frame, the target's
 *     points are projected with it (the prediction) and the detector runs
 *     on their bounding box grown by a margin: a zero-copy sub-view of the
 *     frame, so its cost falls with the area.  If the target is not found
 *     there, or there is no previous pose, the whole frame is searched.
 *     (The detectors have no entry point that refines given points, so
 *     every frame is a detection; the window is what tracking saves.)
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
#include "vvs.h"
#include "vvs/detect.h"
#include "vvs/target.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum track_state {
    TRACK_LOST = 0,     /* no target, or no pose */
    TRACK_DETECTED = 1, /* pose solved from scratch */
    TRACK_TRACKED = 2   /* pose refined from the previous frame's */
} track_state;

/* "lost", "detected", "tracked". */
const char *track_state_name(track_state s);

/* What a detector saw, for either kind of target. */
typedef struct track_detect_info {
    int32_t candidates;      /* X-corner candidates / elliptic blobs kept */
    int32_t largest;         /* points in the largest consistent group */
    int32_t symmetric;       /* 1: the image position rule chose the origin */
    vvs_real contrast;       /* chessboard: bright - dark at the corners, grey
                                levels; circles: 0 */
    vvs_real min_spacing_px; /* chessboard: shortest / longest neighbour distance */
    vvs_real max_spacing_px; /*   of the board, pixels; circles: 0 */
} track_detect_info;

#define TRACK__MAX(a, b) ((a) > (b) ? (a) : (b))
/* Reals of detector workspace for frames up to width pixels wide, any
 * target type of rows x cols points (an integer constant expression). */
#define TRACK_WORK_LEN(width, rows, cols)                                                        \
    TRACK__MAX(VVS_CHESSBOARD_WORK_LEN(width, rows, cols), VVS_CIRCLES_WORK_LEN(width, rows, cols))

/* Options.  A zeroed struct means all defaults. */
typedef struct track_opts {
    int32_t max_iter;     /* VVS iterations of a tracked frame's solve; 0 -> 10 */
    vvs_real max_rms_px;  /* a tracked solve ending above this RMS, pixels, is
                             redone from scratch; 0 -> 1.0 */
    vvs_real margin_px;   /* search window beyond the predicted points, pixels;
                             0 -> 1.5 x the largest predicted spacing, >= 16 */
    int32_t full_frame;   /* nonzero: always search the whole frame */
    vvs_chessboard_opts chessboard; /* passed to the chessboard detector */
    vvs_circles_opts circles;       /* passed to the circle-grid detector */
} track_opts;

/* Detect t (any type) in img with the detector for its type; opts may be
 * NULL.  As vvs_detect_chessboard / vvs_detect_circles; info may be NULL. */
vvs_err track_detect(const vvs_image *img, size_t img_len, const vvs_target *t,
                     const track_opts *opts, vvs_real *work, size_t work_len, vvs_point *pts,
                     int32_t pts_cap, track_detect_info *info);

typedef struct tracker {
    /* set by tracker_init, read-only afterwards */
    vvs_target target;
    vvs_camera cam;
    track_opts opts;
    vvs_real *work;   /* TRACK_WORK_LEN(max width, rows, cols) reals */
    size_t work_len;
    vvs_point *pts;   /* rows * cols: the last frame's correspondences */
    vvs_vec2 *pred;   /* rows * cols: predicted pixels */
    vvs_point *tmp;   /* rows * cols: scratch for reordering */
    int32_t n;        /* rows * cols */
    /* ---- internal: state between frames ---- */
    int32_t have_pose;
    vvs_pose pose;    /* cMo of the last frame that had one */
} tracker;

/* What one frame gave. */
typedef struct track_result {
    track_state state;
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
    track_detect_info info; /* the detector's account (last search) */
} track_result;

/* Set up t for target tg (a chessboard or a circle grid) seen by cam, with
 * the caller's buffers: work[work_len] (TRACK_WORK_LEN of the widest
 * frame), pts[n], tmp[n], pred[n] with n >= rows * cols.  opts may be NULL.
 * VVS_ERR_INVALID / VVS_ERR_CAPACITY. */
vvs_err tracker_init(tracker *t, const vvs_target *tg, const vvs_camera *cam,
                     const track_opts *opts, vvs_real *work, size_t work_len, vvs_point *pts,
                     vvs_point *tmp, vvs_vec2 *pred, int32_t n);

/* Process one frame (img_len readable bytes, SIZE_MAX if unknown); *r is
 * always written.  Returns r->status. */
vvs_err tracker_step(tracker *t, const vvs_image *img, size_t img_len, track_result *r);

/* Forget the previous pose: the next frame is searched from scratch. */
void tracker_reset(tracker *t);

#ifdef __cplusplus
}
#endif

#endif /* VVS_TRACK_H */
