/* outliers.c - views whose error stands out (vvs/outliers.h). */
#include "vvs/outliers.h"

#include <stddef.h>

/* Ascending insertion sort of x[n] (n is a number of views: small). */
static void sort_reals(vvs_real *x, int32_t n)
{
    int32_t i, j;
    for (i = 1; i < n; i++) {
        vvs_real v = x[i];
        for (j = i; j > 0 && x[j - 1] > v; j--)
            x[j] = x[j - 1];
        x[j] = v;
    }
}

vvs_err vvs_flag_outliers(const vvs_real *rms_px, const int32_t *valid, int32_t n,
                          const vvs_outlier_opts *opts, vvs_real *work, size_t work_len,
                          int32_t *flags, int32_t *count)
{
    vvs_real ratio = opts && opts->ratio > VVS_R(0.0) ? opts->ratio : VVS_OUTLIER_RATIO;
    vvs_real min_px = opts && opts->min_px > VVS_R(0.0) ? opts->min_px : VVS_OUTLIER_MIN_PX;
    vvs_real med;
    int32_t i, m = 0;
    if (!rms_px || !flags || !count || n < 0 || (n > 0 && !work))
        return VVS_ERR_INVALID;
    if (work_len < (size_t)n)
        return VVS_ERR_CAPACITY;
    *count = 0;
    for (i = 0; i < n; i++) {
        flags[i] = 0;
        if (!valid || valid[i])
            work[m++] = rms_px[i];
    }
    if (m < 3) /* no meaningful median */
        return VVS_OK;
    sort_reals(work, m);
    med = m % 2 ? work[m / 2] : VVS_R(0.5) * (work[m / 2 - 1] + work[m / 2]);
    for (i = 0; i < n; i++) {
        vvs_real r = rms_px[i];
        if ((!valid || valid[i]) && r > ratio * med && r > min_px) {
            flags[i] = 1;
            (*count)++;
        }
    }
    return VVS_OK;
}
