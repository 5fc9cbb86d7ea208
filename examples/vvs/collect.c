/* collect.c - views of a target collected from a live source for
 * calibration (`vvs calibrate --synthetic | --device | --libcamera
 * --frames N`). */
#include "collect.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static vvs_pts_set g_collected;

/* Mean distance between the corners of two views of the same target. */
static double mean_move(const vvs_point *a, const vvs_point *b, int32_t n)
{
    double s = 0.0;
    int32_t k;
    for (k = 0; k < n; k++)
        s += hypot((double)a[k].img.x - (double)b[k].img.x, (double)a[k].img.y - (double)b[k].img.y);
    return s / (double)n;
}

int cli_collect_views(const char *cmd, const vvs_target *t, const collect_opts *o,
                      vvs_pts_set **out, collect_stats *st, vvs_pose *truth)
{
    int32_t n = t->rows * t->cols, width = 0;
    vvs_point *storage, *pts;
    vvs_real *work = NULL;
    size_t work_len = 0;
    int rc = -1;

    memset(st, 0, sizeof *st);
    storage = malloc((size_t)o->nviews * (size_t)n * sizeof *storage);
    pts = malloc((size_t)n * sizeof *pts);
    if (!storage || !pts) {
        cli_error(cmd, "out of memory");
        goto out;
    }
    vvs_pts_init(&g_collected, storage, o->nviews * n);
    while (g_collected.nviews < o->nviews && st->frames < o->max_frames) {
        src_frame f;
        vvs_detect_info info;
        vvs_diag d;
        vvs_err e = src_next(&f, o->timeout_ms, &d);
        int32_t v, keep = 1;
        double nearest = 1e300;
        if (e == VVS_ERR_TIMEOUT || e == VVS_ERR_AGAIN) {
            if (++st->timeouts >= 5) {
                cli_error(cmd, "no frame for 5 x %ld ms: giving up", (long)o->timeout_ms);
                goto out;
            }
            continue;
        }
        if (e != VVS_OK) {
            cli_error(cmd, "frame source: %s", vvs_strerror(e));
            goto out;
        }
        st->frames++;
        if (f.image.width > width) {
            vvs_real *nw;
            work_len = VVS_DETECT_WORK_LEN(f.image.width, t->rows, t->cols);
            nw = realloc(work, work_len * sizeof *work);
            if (!nw) {
                src_release(&f);
                cli_error(cmd, "out of memory");
                goto out;
            }
            work = nw;
            width = f.image.width;
        }
        if (st->frames == 1) {
            g_collected.width = f.image.width;
            g_collected.height = f.image.height;
        }
        e = vvs_detect_target(&f.image, SIZE_MAX, t, NULL, work, work_len, pts, n, &info);
        if (e != VVS_OK) {
            st->not_found++;
            src_release(&f);
            continue;
        }
        st->found++;
        for (v = 0; v < g_collected.nviews; v++) {
            double m = mean_move(pts, g_collected.pts + g_collected.views[v].first, n);
            if (m < nearest)
                nearest = m;
        }
        if (nearest < o->min_move_px) {
            keep = 0;
            st->duplicates++;
        }
        if (keep) {
            char name[32];
            snprintf(name, sizeof name, "frame%06lu", (unsigned long)f.sequence);
            if (vvs_pts_add_view(&g_collected, name, NULL, pts, n, &d) != VVS_OK) {
                src_release(&f);
                cli_error(cmd, "%s", d.msg);
                goto out;
            }
            if (truth && f.has_truth)
                truth[g_collected.nviews - 1] = f.truth;
            if (o->progress)
                fprintf(stderr, "vvs %s: view %d of %d from frame %lu\n", cmd,
                        (int)g_collected.nviews, (int)o->nviews, (unsigned long)f.sequence);
        }
        src_release(&f);
    }
    *out = &g_collected;
    rc = 0;
out:
    free(pts);
    free(work);
    if (rc != 0) {
        free(storage);
        vvs_pts_init(&g_collected, NULL, 0);
    }
    return rc;
}
