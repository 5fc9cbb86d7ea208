/* image_io.h - image files as 8-bit grey frames (host side).
 *
 * Reading: the format is told by the file's first bytes, never its name.
 *   PGM (P5 binary, P2 plain; maxval 1..65535, scaled to 0..255)  always
 *   PPM (P6, P3; converted to luma Y = (77 R + 150 G + 29 B) / 256) always
 *   JPEG (decoded to grey by libturbojpeg)     built with VVS_WITH_TURBOJPEG
 *   PNG (any colour type and depth, libpng's simplified API to 8-bit grey,
 *        transparency composited on white)     built with VVS_WITH_PNG
 * Other formats that are recognised (BMP, GIF, TIFF, WebP, PAM) and JPEG /
 * PNG in a build without their library are VVS_ERR_UNSUPPORTED, with a
 * message naming the format and what this build reads.  A malformed or
 * truncated file is VVS_ERR_PARSE, never a partial image.  Images larger
 * than IMAGE_MAX_SIDE on a side or IMAGE_MAX_PIXELS in all are refused
 * (VVS_ERR_CAPACITY) before anything is allocated for them.
 *
 * Writing: binary PGM (P5, maxval 255); PNG (8-bit grey) and JPEG (grey,
 * quality 95) when built with their library; atomically (the file appears
 * whole or not at all, see atomic_file.h).
 *
 * The pixels live in malloc'd memory owned by the image_grey (this is the
 * tool's side, not the core); image_free releases them.
 */
#ifndef VVS_IMAGE_IO_H
#define VVS_IMAGE_IO_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/error.h"
#include "vvs/image.h"
#include "diag.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IMAGE_MAX_SIDE
#define IMAGE_MAX_SIDE 32768 /* pixels */
#endif
#ifndef IMAGE_MAX_PIXELS
#define IMAGE_MAX_PIXELS ((size_t)1 << 28) /* width * height */
#endif

typedef enum image_format {
    IMAGE_UNKNOWN = 0,
    IMAGE_PGM,
    IMAGE_PPM,
    IMAGE_JPEG,
    IMAGE_PNG,
    IMAGE_BMP,
    IMAGE_GIF,
    IMAGE_TIFF,
    IMAGE_WEBP,
    IMAGE_PAM,
    IMAGE_PBM
} image_format;

/* An 8-bit grey image; stride = width, pixel stride 1. */
typedef struct image_grey {
    uint8_t *data; /* malloc'd width * height bytes; NULL when empty */
    int32_t width, height; /* pixels */
} image_grey;

/* The format of a file from its first n bytes (n >= 12 recommended). */
image_format image_sniff(const uint8_t *b, size_t n);

/* "PGM", "JPEG", ...; "unknown" for IMAGE_UNKNOWN. */
const char *image_format_name(image_format f);

/* Nonzero when this build decodes f. */
int image_format_readable(image_format f);

/* The formats this build reads, e.g. "PGM, PPM, JPEG, PNG". */
const char *image_readable_list(void);

/* Decode b[n] into *out (which is overwritten; free it with image_free).
 * On failure *out is empty and d->msg says why (d->line is 0). */
vvs_err image_decode(const uint8_t *b, size_t n, image_grey *out, diag *d);

/* Read and decode a file ("-" reads stdin). */
vvs_err image_read(const char *path, image_grey *out, diag *d);

/* Release the pixels; *img becomes empty.  Safe on an empty image. */
void image_free(image_grey *img);

/* A core view of img. */
vvs_image image_view(const image_grey *img);

/* Write img (any stride and pixel stride) as a binary PGM, atomically.
 * comment (may be NULL; one line, no newline) goes into the header. */
vvs_err image_write_pgm(const char *path, const vvs_image *img, const char *comment, diag *d);

/* The format a file name asks for: .png PNG, .jpg / .jpeg JPEG, anything
 * else PGM (case-insensitive). */
image_format image_format_for_path(const char *path);

/* Write img in the format its name asks for (PGM's comment as above);
 * VVS_ERR_UNSUPPORTED for PNG / JPEG in a build without the library. */
vvs_err image_write(const char *path, const vvs_image *img, const char *comment, diag *d);

#ifdef __cplusplus
}
#endif

#endif /* VVS_IMAGE_IO_H */
