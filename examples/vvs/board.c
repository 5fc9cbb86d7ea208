/* board.c - the tool's image input: read image files, detect the target in
 * each, and collect one view per image with a board (see cli.h). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "vvs/host/imgfile.h"

/* One set per run, like cli_load_points's (the view table is large). */
static vvs_pts_set g_detected;

/* The view name of a path: its base name with anything that is not a
 * printable non-space character replaced, made unique in s. */
static void view_name(const vvs_pts_set *s, const char *path, char *name)
{
    const char *base = strrchr(path, '/');
    const char *src;
    size_t k, n;
    int pass, u;
    base = base && base[1] ? base + 1 : path;
    for (pass = 0; pass < 2; pass++) {
        src = pass == 0 ? base : path;
        n = strlen(src);
        if (n > VVS_PTS_NAME_MAX - 1)
            src += n - (VVS_PTS_NAME_MAX - 1); /* keep the end: it tells files apart */
        for (k = 0; src[k] && k < VVS_PTS_NAME_MAX - 1; k++)
            name[k] = (src[k] > ' ' && src[k] < 127) ? src[k] : '_';
        name[k] = '\0';
        if (k == 0)
            memcpy(name, "image", 6);
        if (!vvs_pts_find(s, name))
            return;
    }
    for (u = 2;; u++) {
        char tail[16];
        size_t tl = (size_t)snprintf(tail, sizeof tail, "~%d", u), keep = strlen(name);
        if (keep + tl > VVS_PTS_NAME_MAX - 1)
            keep = VVS_PTS_NAME_MAX - 1 - tl;
        memcpy(name + keep, tail, tl + 1);
        if (!vvs_pts_find(s, name))
            return;
    }
}

int cli_detect_images(const char *cmd, const vvs_target *t, char *const *paths, int n,
                      vvs_pts_set **out, cli_image_result *res)
{
    int32_t npts = t->rows * t->cols;
    vvs_point *storage = NULL, *pts = NULL;
    vvs_real *work = NULL;
    size_t work_len = 0;
    int32_t work_width = 0;
    int i, rc = -1;

    if (n < 1) {
        cli_error(cmd, "no images given");
        return -1;
    }
    if (n > VVS_MAX_VIEWS) {
        cli_error(cmd, "%d images: more than this build's VVS_MAX_VIEWS (%d)", n, VVS_MAX_VIEWS);
        return -1;
    }
    storage = malloc((size_t)n * (size_t)npts * sizeof *storage);
    pts = malloc((size_t)npts * sizeof *pts);
    if (!storage || !pts) {
        cli_error(cmd, "out of memory");
        goto out;
    }
    vvs_pts_init(&g_detected, storage, n * npts);
    for (i = 0; i < n; i++) {
        cli_image_result *r = &res[i];
        vvs_grey_image img;
        vvs_image view;
        vvs_err e;
        vvs_diag d;
        double t0;
        memset(r, 0, sizeof *r);
        r->path = paths[i];
        r->view = -1;
        e = vvs_imgfile_read(paths[i], &img, &d);
        if (e != VVS_OK) {
            cli_diag(cmd, paths[i], &d);
            goto out;
        }
        if (i == 0) {
            g_detected.width = img.width;
            g_detected.height = img.height;
        } else if (img.width != g_detected.width || img.height != g_detected.height) {
            cli_error(cmd, "%s: %dx%d pixels, but %s is %dx%d: all images must have one size",
                      paths[i], (int)img.width, (int)img.height, paths[0], (int)g_detected.width,
                      (int)g_detected.height);
            vvs_grey_image_free(&img);
            goto out;
        }
        if (img.width > work_width) {
            vvs_real *nw;
            work_len = VVS_DETECT_WORK_LEN(img.width, t->rows, t->cols);
            nw = realloc(work, work_len * sizeof *work);
            if (!nw) {
                vvs_grey_image_free(&img);
                cli_error(cmd, "out of memory");
                goto out;
            }
            work = nw;
            work_width = img.width;
        }
        view = vvs_grey_image_view(&img);
        view_name(&g_detected, paths[i], r->name);
        t0 = cli_now_ms();
        e = vvs_detect_target(&view, (size_t)img.width * (size_t)img.height, t, NULL, work, work_len,
                         pts, npts, &r->info);
        r->ms = cli_now_ms() - t0;
        vvs_grey_image_free(&img);
        r->status = e;
        if (e == VVS_OK) {
            if (vvs_pts_add_view(&g_detected, r->name, NULL, pts, npts, &d) != VVS_OK) {
                cli_error(cmd, "%s: %s", paths[i], d.msg);
                goto out;
            }
            r->view = g_detected.nviews - 1;
            r->n = npts;
            if (r->info.symmetric)
                snprintf(r->detail, sizeof r->detail, "%s",
                         t->type == VVS_TARGET_CHESSBOARD
                             ? "symmetric board: origin chosen by image position (use rows + "
                               "cols odd)"
                             : "symmetric grid: origin chosen by image position");
        } else if (e == VVS_ERR_NOT_FOUND) {
            snprintf(r->detail, sizeof r->detail,
                     "no complete %dx%d %s: largest consistent group %d of %d points, %d %s",
                     (int)t->cols, (int)t->rows,
                     t->type == VVS_TARGET_CHESSBOARD ? "board" : "grid", (int)r->info.largest,
                     (int)npts, (int)r->info.candidates,
                     t->type == VVS_TARGET_CHESSBOARD ? "corner candidates" : "blobs");
        } else {
            snprintf(r->detail, sizeof r->detail, "detector: %s", vvs_strerror(e));
        }
    }
    *out = &g_detected;
    rc = 0;
out:
    free(pts);
    free(work);
    if (rc != 0) {
        free(storage);
        vvs_pts_init(&g_detected, NULL, 0);
    }
    return rc;
}

void cli_print_image(FILE *f, const cli_image_result *r)
{
    if (r->status == VVS_OK)
        fprintf(f, "  %-24s found %d points (%.1f ms)%s%s\n", r->path, (int)r->n, r->ms,
                r->detail[0] ? "; " : "", r->detail);
    else
        fprintf(f, "  %-24s NOT FOUND: %s (%.1f ms)\n", r->path, r->detail, r->ms);
}

void cli_print_images(FILE *f, const cli_image_result *r, int32_t n)
{
    int32_t i, found = 0;
    for (i = 0; i < n; i++)
        found += r[i].status == VVS_OK;
    fprintf(f, "images: %d (%d with the target, %d without)\n", (int)n, (int)found,
            (int)(n - found));
    for (i = 0; i < n; i++)
        cli_print_image(f, &r[i]);
}

void cli_json_images(vvs_json_writer *w, const cli_image_result *r, int32_t n)
{
    int32_t i;
    vvs_json_arr_begin(w);
    for (i = 0; i < n; i++) {
        vvs_json_obj_begin(w);
        vvs_json_key(w, "path");
        vvs_json_str(w, r[i].path);
        vvs_json_key(w, "name");
        vvs_json_str(w, r[i].name);
        vvs_json_key(w, "found");
        vvs_json_bool(w, r[i].status == VVS_OK);
        vvs_json_key(w, "status");
        vvs_json_str(w, cli_status_name(r[i].status));
        vvs_json_key(w, "n_points");
        vvs_json_int(w, (long)r[i].n);
        vvs_json_key(w, "detail");
        vvs_json_str(w, r[i].detail[0] ? r[i].detail : NULL);
        vvs_json_key(w, "candidates");
        vvs_json_int(w, (long)r[i].info.candidates);
        vvs_json_key(w, "largest");
        vvs_json_int(w, (long)r[i].info.largest);
        vvs_json_key(w, "symmetric");
        vvs_json_bool(w, r[i].info.symmetric != 0);
        vvs_json_key(w, "contrast");
        vvs_json_num(w, r[i].status == VVS_OK ? (double)r[i].info.contrast : 0.0);
        vvs_json_key(w, "spacing_px");
        vvs_json_arr_begin_flat(w);
        vvs_json_num(w, r[i].status == VVS_OK ? (double)r[i].info.min_spacing_px : 0.0);
        vvs_json_num(w, r[i].status == VVS_OK ? (double)r[i].info.max_spacing_px : 0.0);
        vvs_json_arr_end(w);
        vvs_json_key(w, "ms");
        vvs_json_num(w, r[i].ms);
        vvs_json_obj_end(w);
    }
    vvs_json_arr_end(w);
}
