/* views.c - near-duplicate views (vvs/views.h). */
#include "vvs/views.h"

#include <math.h>
#include <stddef.h>

vvs_err vvs_views_mean_move(const vvs_point *a, const vvs_point *b, int32_t n, double *move_px)
{
    double s = 0.0;
    int32_t k;
    if (!a || !b || !move_px || n < 1)
        return VVS_ERR_INVALID;
    for (k = 0; k < n; k++) {
        double dx = (double)a[k].img.x - (double)b[k].img.x;
        double dy = (double)a[k].img.y - (double)b[k].img.y;
        s += sqrt(dx * dx + dy * dy); /* not hypot: the core links sqrt only (check_noheap.sh) */
    }
    *move_px = s / (double)n;
    return VVS_OK;
}

vvs_err vvs_views_nearest(const vvs_point *pts, int32_t n, const vvs_point *kept, int32_t nkept,
                          double min_move_px, double *nearest_px, int32_t *is_new)
{
    double nearest = HUGE_VAL;
    int32_t v;
    if (!pts || n < 1 || nkept < 0 || (nkept > 0 && !kept))
        return VVS_ERR_INVALID;
    for (v = 0; v < nkept; v++) {
        double m = HUGE_VAL;
        vvs_err e = vvs_views_mean_move(pts, kept + (size_t)v * (size_t)n, n, &m);
        if (e != VVS_OK)
            return e;
        if (m < nearest)
            nearest = m;
    }
    if (nearest_px)
        *nearest_px = nearest;
    if (is_new)
        *is_new = !(nearest < min_move_px);
    return VVS_OK;
}
