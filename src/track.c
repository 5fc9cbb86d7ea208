/* track.c - frame-to-frame tracking of a planar target (see vvs/track.h). */
#include "vvs/track.h"

#include <string.h>
#include "vvs/pose.h"
#include "vmath.h"

#define DEFAULT_MAX_ITER 10
#define DEFAULT_MAX_RMS VVS_R(1.0)
#define MIN_MARGIN VVS_R(16.0) /* pixels: the detector wants corners 7 px inside */
#define MARGIN_SPACINGS VVS_R(1.0)
#define MIN_WINDOW 24          /* pixels: a smaller window is not worth it */

const char *vvs_track_state_name(vvs_track_state s)
{
    switch (s) {
    case VVS_TRACK_DETECTED: return "detected";
    case VVS_TRACK_TRACKED: return "tracked";
    default: return "lost";
    }
}

vvs_err vvs_tracker_init(vvs_tracker *t, const vvs_target *tg, const vvs_camera *cam,
                         const vvs_track_opts *opts, vvs_real *work, size_t work_len,
                         vvs_point *pts, vvs_point *tmp, vvs_vec2 *pred, int32_t n)
{
    vvs_err e;
    if (!t || !tg || !cam || !work || !pts || !tmp || !pred)
        return VVS_ERR_INVALID;
    if ((e = vvs_target_check(tg)) != VVS_OK)
        return e;
    if ((e = vvs_camera_check(cam)) != VVS_OK)
        return e;
    if (n < tg->rows * tg->cols)
        return VVS_ERR_CAPACITY;
    memset(t, 0, sizeof *t);
    t->target = *tg;
    t->cam = *cam;
    if (opts)
        t->opts = *opts;
    if (t->opts.max_iter <= 0)
        t->opts.max_iter = DEFAULT_MAX_ITER;
    if (!(t->opts.max_rms_px > VVS_R(0.0)))
        t->opts.max_rms_px = DEFAULT_MAX_RMS;
    t->work = work;
    t->work_len = work_len;
    t->pts = pts;
    t->tmp = tmp;
    t->pred = pred;
    t->n = tg->rows * tg->cols;
    return VVS_OK;
}

vvs_err vvs_tracker_set_work(vvs_tracker *t, vvs_real *work, size_t work_len)
{
    if (!t || !work)
        return VVS_ERR_INVALID;
    t->work = work;
    t->work_len = work_len;
    t->have_pose = 0;
    return VVS_OK;
}

void vvs_tracker_reset(vvs_tracker *t)
{
    if (t)
        t->have_pose = 0;
}

/* Predicted pixels of every point under the previous pose; 0 when one
 * cannot be predicted (behind the camera, distortion not invertible). */
static int predict(vvs_tracker *t)
{
    int32_t k;
    for (k = 0; k < t->n; k++) {
        vvs_vec3 X;
        vvs_target_point(&t->target, k, &X);
        if (vvs_camera_observe(&t->cam, &t->pose, &X, &t->pred[k]) != VVS_OK)
            return 0;
    }
    return 1;
}

static vvs_real dist2(const vvs_vec2 *a, const vvs_vec2 *b)
{
    vvs_real dx = a->x - b->x, dy = a->y - b->y;
    return dx * dx + dy * dy;
}

/* Largest squared distance between neighbours of the prediction, pixels^2. */
static vvs_real max_spacing2(const vvs_tracker *t)
{
    vvs_real sp = VVS_R(0.0);
    int32_t k, cols = t->target.cols;
    for (k = 0; k < t->n; k++) {
        if (k % cols + 1 < cols)
            sp = vvs__max(sp, dist2(&t->pred[k], &t->pred[k + 1]));
        if (k + cols < t->n)
            sp = vvs__max(sp, dist2(&t->pred[k], &t->pred[k + cols]));
    }
    return sp;
}

/* The search window around the prediction, clipped to the frame; 0 when
 * it is empty or too small to bother. */
static int window(const vvs_tracker *t, const vvs_image *img, int32_t win[4])
{
    vvs_real x0 = VVS__REAL_MAX, y0 = VVS__REAL_MAX, x1 = -VVS__REAL_MAX, y1 = -VVS__REAL_MAX, m;
    int32_t k;
    for (k = 0; k < t->n; k++) {
        x0 = vvs__min(x0, t->pred[k].x);
        x1 = vvs__max(x1, t->pred[k].x);
        y0 = vvs__min(y0, t->pred[k].y);
        y1 = vvs__max(y1, t->pred[k].y);
    }
    /* a chessboard's outer squares reach one spacing beyond its corners, a
     * disc its radius (< one spacing) beyond its centre */
    m = t->opts.margin_px > VVS_R(0.0) ? t->opts.margin_px
                                       : MARGIN_SPACINGS * vvs__sqrt(max_spacing2(t));
    m = vvs__max(m, MIN_MARGIN);
    x0 = vvs__max(vvs__floor(x0 - m), VVS_R(0.0));
    y0 = vvs__max(vvs__floor(y0 - m), VVS_R(0.0));
    x1 = vvs__min(vvs__ceil(x1 + m) + VVS_R(1.0), (vvs_real)img->width);
    y1 = vvs__min(vvs__ceil(y1 + m) + VVS_R(1.0), (vvs_real)img->height);
    if (!(x1 - x0 >= (vvs_real)MIN_WINDOW && y1 - y0 >= (vvs_real)MIN_WINDOW))
        return 0;
    win[0] = (int32_t)x0;
    win[1] = (int32_t)y0;
    win[2] = (int32_t)x1;
    win[3] = (int32_t)y1;
    return 1;
}

static vvs_err detect_in(vvs_tracker *t, const vvs_image *img, size_t img_len, const int32_t *win,
                         vvs_detect_info *info)
{
    vvs_image sub = *img;
    size_t off = 0;
    vvs_err e;
    if (win) {
        int32_t ps = img->pixel_stride ? img->pixel_stride : 1;
        off = (size_t)win[1] * (size_t)img->stride + (size_t)win[0] * (size_t)ps;
        if (img_len != SIZE_MAX && off >= img_len)
            return VVS_ERR_NOT_FOUND;
        sub.data = img->data + off;
        sub.width = win[2] - win[0];
        sub.height = win[3] - win[1];
    }
    e = vvs_detect_target(&sub, img_len == SIZE_MAX ? SIZE_MAX : img_len - off, &t->target,
                          &t->opts.detect, t->work, t->work_len, t->pts, t->n, info);
    if (e == VVS_OK && win) {
        int32_t k;
        for (k = 0; k < t->n; k++) {
            t->pts[k].img.x += (vvs_real)win[0];
            t->pts[k].img.y += (vvs_real)win[1];
        }
    }
    return e;
}

/* Of the orderings a symmetric target allows, keep the one nearest the
 * prediction; 1 when it is not the detector's.  The half turn maps point
 * (i, j) to (rows-1-i, cols-1-j) for every target type (for an asymmetric
 * grid only when rows is even, which is when the detector says symmetric);
 * quarter turns exist for square lattices: circles with rows == cols,
 * chessboards with rows == cols even. */
static int follow_prediction(vvs_tracker *t)
{
    int32_t rows = t->target.rows, cols = t->target.cols, n = t->n, k, m, best = 0, nmaps = 2;
    vvs_real cost[4];
    if (rows == cols && (t->target.type == VVS_TARGET_CIRCLES ||
                         (t->target.type == VVS_TARGET_CHESSBOARD && rows % 2 == 0)))
        nmaps = 4;
    for (m = 0; m < nmaps; m++) {
        cost[m] = VVS_R(0.0);
        for (k = 0; k < n; k++) {
            int32_t i = k / cols, j = k % cols, src;
            switch (m) {
            case 0: src = k; break;
            case 1: src = n - 1 - k; break;                 /* half turn */
            case 2: src = j * cols + (cols - 1 - i); break; /* quarter turns (square) */
            default: src = (cols - 1 - j) * cols + i; break;
            }
            cost[m] += dist2(&t->pts[src].img, &t->pred[k]);
        }
        if (cost[m] < cost[best])
            best = m;
    }
    if (best == 0)
        return 0;
    for (k = 0; k < n; k++) {
        int32_t i = k / cols, j = k % cols, src;
        switch (best) {
        case 1: src = n - 1 - k; break;
        case 2: src = j * cols + (cols - 1 - i); break;
        default: src = (cols - 1 - j) * cols + i; break;
        }
        t->tmp[k].obj = t->pts[k].obj;
        t->tmp[k].img = t->pts[src].img;
    }
    memcpy(t->pts, t->tmp, (size_t)n * sizeof *t->pts);
    return 1;
}

vvs_err vvs_tracker_step(vvs_tracker *t, const vvs_image *img, size_t img_len,
                         vvs_track_result *r)
{
    int have_pred = 0;
    vvs_err e = VVS_ERR_NOT_FOUND;
    vvs_report rep;
    vvs_pose pose;
    if (!r)
        return VVS_ERR_INVALID;
    memset(&pose, 0, sizeof pose);
    memset(r, 0, sizeof *r);
    r->state = VVS_TRACK_LOST;
    r->status = VVS_ERR_INVALID;
    if (!t || !img || vvs_image_check(img, img_len) != VVS_OK)
        return r->status;
    r->window[2] = img->width;
    r->window[3] = img->height;

    /* 1. search: the window around the prediction, then the whole frame */
    if (t->have_pose)
        have_pred = predict(t);
    if (have_pred && !t->opts.full_frame && window(t, img, r->window)) {
        e = detect_in(t, img, img_len, r->window, &r->info);
        r->windowed = e == VVS_OK;
    }
    if (e != VVS_OK) {
        r->window[0] = r->window[1] = 0;
        r->window[2] = img->width;
        r->window[3] = img->height;
        e = detect_in(t, img, img_len, NULL, &r->info);
    }
    if (e != VVS_OK) {
        t->have_pose = 0;
        r->status = e;
        return e;
    }
    r->pts = t->pts;

    /* 2. ordering of a symmetric board */
    if (have_pred && r->info.symmetric)
        r->reordered = follow_prediction(t);

    /* 3. pose: from the previous one within the budget, else from scratch */
    memset(&rep, 0, sizeof rep);
    if (t->have_pose) {
        vvs_solve_opts so;
        memset(&so, 0, sizeof so);
        so.max_iter = t->opts.max_iter;
        so.budget_ok = 1;
        pose = t->pose;
        e = vvs_pose_solve(&t->cam, t->pts, t->n, &so, &pose, &rep);
        if (e == VVS_OK && rep.err.rms_px <= t->opts.max_rms_px) {
            r->state = VVS_TRACK_TRACKED;
        } else {
            r->retried = 1;
            e = VVS_ERR_NOT_FOUND;
        }
    }
    if (r->state != VVS_TRACK_TRACKED) {
        memset(&rep, 0, sizeof rep);
        e = vvs_pose_estimate(&t->cam, t->pts, t->n, NULL, &pose, NULL, &rep);
        if (e == VVS_OK)
            r->state = VVS_TRACK_DETECTED;
    }
    r->iterations = rep.iterations;
    r->termination = rep.termination;
    r->err = rep.err;
    if (e != VVS_OK) {
        t->have_pose = 0;
        r->state = VVS_TRACK_LOST;
        r->status = e;
        return e;
    }
    t->pose = pose;
    t->have_pose = 1;
    r->pose = pose;
    r->status = VVS_OK;
    return VVS_OK;
}
