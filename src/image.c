/* image.c - validation of frame views. */
#include "vvs/image.h"

vvs_err vvs_image_check(const vvs_image *img, size_t buf_len)
{
    int64_t ps, last;
    if (!img || !img->data)
        return VVS_ERR_INVALID;
    ps = img->pixel_stride == 0 ? 1 : img->pixel_stride;
    if (img->width < 1 || img->height < 1 || ps < 1 || ps > 4 || img->stride < 1)
        return VVS_ERR_INVALID;
    if ((int64_t)img->stride < (int64_t)img->width * ps)
        return VVS_ERR_INVALID;
    /* offset of the last byte addressed, computed in 64 bits */
    last = (int64_t)(img->height - 1) * img->stride + (int64_t)(img->width - 1) * ps;
    if ((uint64_t)last >= (uint64_t)buf_len)
        return VVS_ERR_CAPACITY;
    return VVS_OK;
}
