/* detect.c - one entry for every target type (see vvs/detect.h). */
#include <string.h>
#include "vvs/detect.h"

static vvs_err chessboard(const vvs_image *img, size_t img_len, const vvs_target *t,
                          const vvs_detect_opts *opts, vvs_real *work, size_t work_len,
                          vvs_point *pts, int32_t pts_cap, vvs_detect_info *info)
{
    vvs_chessboard_info ci;
    vvs_err e;
    memset(&ci, 0, sizeof ci);
    e = vvs_detect_chessboard(img, img_len, t, opts ? &opts->chessboard : NULL, work, work_len,
                              pts, pts_cap, &ci);
    if (info) {
        info->candidates = ci.candidates;
        info->largest = ci.largest;
        info->symmetric = ci.symmetric;
        info->contrast = ci.contrast;
        info->min_spacing_px = ci.min_spacing_px;
        info->max_spacing_px = ci.max_spacing_px;
    }
    return e;
}

static vvs_err circles(const vvs_image *img, size_t img_len, const vvs_target *t,
                       const vvs_detect_opts *opts, vvs_real *work, size_t work_len,
                       vvs_point *pts, int32_t pts_cap, vvs_detect_info *info)
{
    vvs_circles_info ci;
    vvs_err e;
    memset(&ci, 0, sizeof ci);
    e = vvs_detect_circles(img, img_len, t, opts ? &opts->circles : NULL, work, work_len, pts,
                           pts_cap, &ci);
    if (info) {
        info->candidates = ci.blobs;
        info->largest = ci.largest;
        info->symmetric = ci.symmetric;
    }
    return e;
}

vvs_err vvs_detect_target(const vvs_image *img, size_t img_len, const vvs_target *t,
                          const vvs_detect_opts *opts, vvs_real *work, size_t work_len,
                          vvs_point *pts, int32_t pts_cap, vvs_detect_info *info)
{
    if (info)
        memset(info, 0, sizeof *info);
    if (!t)
        return VVS_ERR_INVALID;
    if (t->type == VVS_TARGET_CHESSBOARD)
        return chessboard(img, img_len, t, opts, work, work_len, pts, pts_cap, info);
    return circles(img, img_len, t, opts, work, work_len, pts, pts_cap, info);
}
