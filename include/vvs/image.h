/* vvs/image.h - views of 8-bit grayscale frames (no ownership, zero copy).
 *
 * Pixel (x, y) is at data[y * stride + x * pixel_stride].  pixel_stride is 1
 * for GREY / the Y plane of NV12 and YUV420, 2 for the Y bytes of YUYV read
 * in place.  The caller owns data; nothing is copied or freed.
 */
#ifndef VVS_IMAGE_H
#define VVS_IMAGE_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vvs_image {
    const uint8_t *data;  /* first pixel */
    int32_t width;        /* pixels */
    int32_t height;       /* pixels */
    int32_t stride;       /* bytes between rows */
    int32_t pixel_stride; /* bytes between pixels of a row; 0 means 1 */
} vvs_image;

/* A writable frame (renderer output). */
typedef struct vvs_image_mut {
    uint8_t *data;
    int32_t width, height, stride; /* pixels, pixels, bytes; pixel stride 1 */
} vvs_image_mut;

/* VVS_OK when the view is usable: data non-NULL, width and height >= 1,
 * pixel_stride in [0, 4], stride >= width * pixel_stride, and the last byte
 * addressed fits in buf_len bytes (pass SIZE_MAX when unknown). */
vvs_err vvs_image_check(const vvs_image *img, size_t buf_len);

#ifdef __cplusplus
}
#endif

#endif /* VVS_IMAGE_H */
