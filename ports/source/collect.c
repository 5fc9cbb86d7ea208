/* collect.c - views of a target from a frame source (vvs/capture_collect.h). */
#include "vvs/capture_collect.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/track.h"
#include "vvs/views.h"

/* The detector workspace, grown to the widest frame. */
typedef struct workspace {
    vvs_real *work;
    size_t len;
    int32_t width;
} workspace;

static vvs_err fit(workspace *w, const vvs_target *t, int32_t width)
{
    vvs_real *nw;
    size_t len;
    if (width <= w->width)
        return VVS_OK;
    len = VVS_TRACK_WORK_LEN(width, t->rows, t->cols);
    nw = realloc(w->work, len * sizeof *nw);
    if (!nw)
        return VVS_ERR_CAPACITY;
    w->work = nw;
    w->len = len;
    w->width = width;
    return VVS_OK;
}

/* Detect t in frame f; keep the view unless a near duplicate.  *stop is
 * set when the progress callback asks for it. */
static vvs_err take_frame(const vvs_source_frame *f, const vvs_target *t, const vvs_collect_opts *o,
                          workspace *w, vvs_point *pts, vvs_pts_set *out, vvs_pose *truth,
                          vvs_collect_stats *st, int *stop, vvs_diag *d)
{
    int32_t n = t->rows * t->cols, is_new;
    vvs_detect_info info;
    char name[32];
    vvs_err e = fit(w, t, f->image.width);
    if (e != VVS_OK) {
        vvs_diag_set(d, 0, "out of memory");
        return e;
    }
    if (st->frames == 1) {
        out->width = f->image.width;
        out->height = f->image.height;
    }
    if (vvs_detect_target(&f->image, SIZE_MAX, t, NULL, w->work, w->len, pts, n, &info) != VVS_OK) {
        st->not_found++;
        return VVS_OK;
    }
    st->found++;
    /* the views of out are stored one after the other, n points each */
    vvs_views_nearest(pts, n, out->pts, out->nviews, (vvs_real)o->min_move_px, NULL, &is_new);
    if (!is_new) {
        st->duplicates++;
        return VVS_OK;
    }
    snprintf(name, sizeof name, "frame%06lu", (unsigned long)f->sequence);
    e = vvs_pts_add_view(out, name, NULL, pts, n, d);
    if (e != VVS_OK)
        return e;
    if (truth && f->has_truth)
        truth[out->nviews - 1] = f->truth;
    if (o->progress)
        *stop = o->progress(o->user, out, o->nviews, f->sequence) != 0;
    return VVS_OK;
}

vvs_err vvs_collect_views(vvs_source *src, const vvs_target *t, const vvs_collect_opts *o,
                          vvs_pts_set *out, vvs_pose *truth, vvs_collect_stats *st, vvs_diag *d)
{
    long max_frames = o && o->max_frames > 0 ? o->max_frames : 50L * (o ? o->nviews : 0);
    int32_t timeout_ms = o && o->timeout_ms > 0 ? o->timeout_ms : 2000;
    int32_t max_timeouts = o && o->max_timeouts > 0 ? o->max_timeouts : 5;
    workspace w = {NULL, 0, 0};
    vvs_point *pts;
    vvs_err e = VVS_OK;
    int stop = 0;
    vvs_diag_clear(d);
    if (!src || !t || !o || !out || !st || o->nviews < 1 || t->rows < 1 || t->cols < 1 ||
        out->nviews != 0)
        return VVS_ERR_INVALID;
    memset(st, 0, sizeof *st);
    pts = malloc((size_t)(t->rows * t->cols) * sizeof *pts);
    if (!pts) {
        vvs_diag_set(d, 0, "out of memory");
        return VVS_ERR_CAPACITY;
    }
    while (e == VVS_OK && !stop && out->nviews < o->nviews && st->frames < max_frames) {
        vvs_source_frame f;
        e = vvs_source_next(src, timeout_ms, &f, d);
        if (e == VVS_ERR_TIMEOUT || e == VVS_ERR_AGAIN) {
            e = VVS_OK;
            if (++st->timeouts >= max_timeouts) {
                vvs_diag_set(d, 0, "no frame for %d x %ld ms: giving up", (int)max_timeouts,
                         (long)timeout_ms);
                e = VVS_ERR_TIMEOUT;
            }
            continue;
        }
        if (e != VVS_OK) {
            vvs_diag_set(d, 0, "frame source: %s", vvs_strerror(e));
            break;
        }
        st->frames++;
        e = take_frame(&f, t, o, &w, pts, out, truth, st, &stop, d);
        vvs_source_release(src, &f);
    }
    free(pts);
    free(w.work);
    return e;
}
