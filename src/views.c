/* views.c - near-duplicate views (vvs/views.h). */
#include "vvs/views.h"

#include <stddef.h>
#include "vmath.h"

vvs_err vvs_views_mean_move(const vvs_point *a, const vvs_point *b, int32_t n, vvs_real *move_px)
{
    vvs_real s = VVS_R(0.0);
    int32_t k;
    if (!a || !b || !move_px || n < 1)
        return VVS_ERR_INVALID;
    for (k = 0; k < n; k++) {
        vvs_real dx = a[k].img.x - b[k].img.x, dy = a[k].img.y - b[k].img.y;
        s += vvs__sqrt(dx * dx + dy * dy); /* not hypot: the core links sqrt only */
    }
    *move_px = s / (vvs_real)n;
    return VVS_OK;
}

vvs_err vvs_views_nearest(const vvs_point *pts, int32_t n, const vvs_point *kept, int32_t nkept,
                          vvs_real min_move_px, vvs_real *nearest_px, int32_t *is_new)
{
    vvs_real nearest = (vvs_real)INFINITY;
    int32_t v;
    if (!pts || n < 1 || nkept < 0 || (nkept > 0 && !kept))
        return VVS_ERR_INVALID;
    for (v = 0; v < nkept; v++) {
        vvs_real m = (vvs_real)INFINITY;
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
