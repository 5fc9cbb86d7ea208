/* target.c - geometry of planar calibration targets (see vvs/target.h). */
#include "vvs/target.h"
#include "vmath.h"

vvs_err vvs_target_check(const vvs_target *t)
{
    vvs_real s, r;
    if (!t)
        return VVS_ERR_INVALID;
    if (t->type != VVS_TARGET_CHESSBOARD && t->type != VVS_TARGET_CIRCLES &&
        t->type != VVS_TARGET_ACIRCLES)
        return VVS_ERR_INVALID;
    if (t->rows < VVS_TARGET_MIN_DIM || t->cols < VVS_TARGET_MIN_DIM ||
        t->rows > VVS_TARGET_MAX_DIM || t->cols > VVS_TARGET_MAX_DIM)
        return VVS_ERR_INVALID;
    if ((int64_t)t->rows * t->cols > VVS_MAX_POINTS)
        return VVS_ERR_CAPACITY;
    s = t->spacing;
    r = t->radius;
    if (!vvs__finite(s) || !vvs__finite(r))
        return VVS_ERR_NONFINITE;
    if (!(s > VVS_R(0.0)) || r < VVS_R(0.0))
        return VVS_ERR_INVALID;
    if (t->type == VVS_TARGET_CHESSBOARD)
        return VVS_OK;
    if (r == VVS_R(0.0))
        r = s * VVS_R(0.25);
    if (t->type == VVS_TARGET_CIRCLES && !(r < VVS_R(0.5) * s))
        return VVS_ERR_INVALID;
    if (t->type == VVS_TARGET_ACIRCLES && !(r < VVS_R(0.70710678) * s))
        return VVS_ERR_INVALID;
    return VVS_OK;
}

vvs_err vvs_target_count(const vvs_target *t, int32_t *n)
{
    vvs_err e = vvs_target_check(t);
    if (e != VVS_OK)
        return e;
    if (!n)
        return VVS_ERR_INVALID;
    *n = t->rows * t->cols;
    return VVS_OK;
}

vvs_err vvs_target_point(const vvs_target *t, int32_t k, vvs_vec3 *obj)
{
    int32_t i, j;
    vvs_err e = vvs_target_check(t);
    if (e != VVS_OK)
        return e;
    if (!obj || k < 0 || k >= t->rows * t->cols)
        return VVS_ERR_INVALID;
    i = k / t->cols;
    j = k % t->cols;
    obj->x = (vvs_real)j * t->spacing;
    if (t->type == VVS_TARGET_ACIRCLES)
        obj->x = (vvs_real)(2 * j + (i & 1)) * t->spacing;
    obj->y = (vvs_real)i * t->spacing;
    obj->z = VVS_R(0.0);
    return VVS_OK;
}

vvs_err vvs_target_radius(const vvs_target *t, vvs_real *r)
{
    vvs_err e = vvs_target_check(t);
    if (e != VVS_OK)
        return e;
    if (!r)
        return VVS_ERR_INVALID;
    *r = t->radius == VVS_R(0.0) ? t->spacing * VVS_R(0.25) : t->radius;
    return VVS_OK;
}
