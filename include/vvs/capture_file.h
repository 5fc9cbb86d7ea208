/* vvs/capture_file.h - a sequence of image files as a frame source.
 *
 *   static uint8_t mem[2 * 640 * 480];
 *   static vvs_file_cam cam;
 *   cam.config.mem = mem; cam.config.mem_len = sizeof mem;
 *   vvs_capture cap = vvs_file_cam_capture(&cam);
 *   err = vvs_capture_open(&cap, "shots/frame_%04d.pgm", NULL, &got);
 *
 * Theory:
 * - Files: config.paths[0 .. npaths-1] when given, else the source is a
 *   pattern with one integer conversion (%d, %u, %Nd, %0Nd; %% is a
 *   literal %) numbered from config.first until the first number with no
 *   file.  A pattern without a conversion names one file.
 * - Formats: what the host layer's decoder reads (vvs/host/imgfile.h,
 *   told by the first bytes): PGM (P5, P2; 8 or 16 bits, maxval other than
 *   255 scaled to 0..255), PPM (converted to grey), PNG when built with
 *   libpng; JPEG when built with libturbojpeg and given config.file_buf to
 *   read it into.  A file other than a JPEG is read into memory the host
 *   layer allocates and frees again (the port links libvvs_host.a).
 * - open reads the first file: it fixes the size (a nonzero want.width or
 *   height that differs gives VVS_ERR_UNSUPPORTED).  Frames are decoded
 *   into the caller's mem (buffers x width x height bytes, stride = width):
 *   a copy, unlike the device ports.
 * - acquire never waits (files are always ready).  A listed file that is
 *   missing, and a file that is malformed, truncated or of another size,
 *   is skipped and counted in frame.dropped; one that cannot be read (an
 *   I/O error) is reported as VVS_ERR_IO and tried again by the next
 *   acquire.  After the last file acquire returns VVS_ERR_NOT_FOUND ("end
 *   of sequence"), or with config.loop starts again (VVS_ERR_PARSE when a
 *   whole pass had no usable file).
 * - sequence counts files read (skipped ones included); timestamp_ns is
 *   sequence / rate (want's rate, default 30/1).
 */
#ifndef VVS_CAPTURE_FILE_H
#define VVS_CAPTURE_FILE_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/capture.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef VVS_FILE_MAX_BUFFERS
#define VVS_FILE_MAX_BUFFERS 4
#endif
#ifndef VVS_FILE_MAX_PATH
#define VVS_FILE_MAX_PATH 1024 /* bytes of one expanded path, with the NUL */
#endif
#if VVS_FILE_MAX_BUFFERS < 1 || VVS_FILE_MAX_BUFFERS > 32
#error "vvs: VVS_FILE_MAX_BUFFERS must be in [1, 32]"
#endif
#if VVS_FILE_MAX_PATH < 16
#error "vvs: VVS_FILE_MAX_PATH must be at least 16"
#endif

typedef struct vvs_file_config {
    uint8_t *mem;              /* frame memory, >= buffers * width * height bytes */
    size_t mem_len;            /* bytes at mem */
    const char *const *paths;  /* explicit file list; NULL = the source is a pattern */
    uint32_t npaths;           /* entries in paths */
    uint32_t first;            /* first number of a pattern; 0 */
    int32_t loop;              /* nonzero: start again after the last file */
    uint8_t *file_buf;         /* JPEG only: a whole compressed file is read here */
    size_t file_buf_len;       /* bytes at file_buf; 0 = no JPEG */
} vvs_file_config;

typedef struct vvs_file_cam {
    vvs_file_config config; /* set before open; zero = defaults (mem is required) */

    /* ---- internal: written by the port only ---- */
    struct vvs_file_internal {
        int32_t state;           /* 0 closed, 1 open, 2 streaming */
        int32_t ended;           /* the sequence ran out */
        int32_t good_in_pass;    /* a usable file since the last wrap */
        int32_t width, height;   /* pixels */
        uint32_t nbuf;
        uint32_t generation;
        uint32_t rate_num, rate_den;
        uint32_t index;          /* next file: position in paths, or number */
        uint32_t sequence;       /* files read */
        uint32_t dropped;
        uint8_t held[VVS_FILE_MAX_BUFFERS];
        char pattern[VVS_FILE_MAX_PATH]; /* copy of the source */
    } internal;
} vvs_file_cam;

extern const vvs_capture_ops vvs_file_cam_ops;

/* {&vvs_file_cam_ops, ctx} */
vvs_capture vvs_file_cam_capture(vvs_file_cam *ctx);

/* Read one image file (the formats above) as 8-bit grey into out
 * (stride = out->stride).  With out->data NULL only the size is read
 * into *width, *height.  VVS_ERR_NOT_FOUND (no file), VVS_ERR_IO,
 * VVS_ERR_PARSE (malformed, truncated or larger than the decoder takes),
 * VVS_ERR_UNSUPPORTED (another format), VVS_ERR_CAPACITY (out or file_buf too small). */
vvs_err vvs_file_read_grey(const char *path, uint8_t *file_buf, size_t file_buf_len,
                           const vvs_image_mut *out, int32_t *width, int32_t *height);

#ifdef __cplusplus
}
#endif

#endif /* VVS_CAPTURE_FILE_H */
