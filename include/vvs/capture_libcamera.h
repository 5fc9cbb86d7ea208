/* vvs/capture_libcamera.h - libcamera capture port (C++17 inside, C API).
 *
 *   static vvs_libcamera cam;                  // zeroed: closed, defaults
 *   vvs_capture cap;
 *   err = vvs_libcamera_capture(&cam, &cap);   // link liblcport.a, -lcamera
 *   err = vvs_capture_open(&cap, NULL, &want, &got);   // NULL: the first camera
 *
 * Theory:
 * - One process-wide libcamera::CameraManager, started by the first open
 *   and stopped by the last close (libcamera allows one at a time).  The
 *   source is a camera id (CameraManager::get); NULL takes the first camera.
 *   No camera, or no camera with that id: VVS_ERR_NOT_FOUND.  A camera
 *   another process or context holds: VVS_ERR_BUSY.
 * - One Viewfinder stream.  Candidates (want.pixfmt, or R8 = GREY, NV12,
 *   YUV420, YUYV) are tried in turn; validate() may answer Adjusted, and the
 *   adjusted configuration is what `got` reports when its pixel format is
 *   one the port reads (else the next candidate).  MJPEG is not offered.
 * - Buffers come from a FrameBufferAllocator (want.buffers, default
 *   VVS_LIBCAMERA_DEFAULT_BUFFERS, at most VVS_LIBCAMERA_MAX_BUFFERS),
 *   each with one Request.  Plane 0 of every buffer is mapped once, at
 *   open, and unmapped at close.
 * - libcamera completes requests on its own thread; the completion slot
 *   only pushes the request into a fixed ring (capacity = the buffer table)
 *   and signals; acquire pops it, with the timeout, on the caller's thread.
 *   Cancelled requests, frames with FrameMetadata status other than
 *   FrameSuccess and frames with bytesused short of stride * height are
 *   re-queued and counted in frame.dropped.  Camera::disconnected makes
 *   acquire return VVS_ERR_NODEV.
 * - The rate, when asked, is set through controls::FrameDurationLimits if
 *   the camera has it; got.rate_* is 0/0 (the port cannot know it for sure).
 * - Teardown order: stop the camera, drain the ring, free the requests,
 *   unmap, free the buffers, release the camera, drop the manager.
 * - config.keep_log: libcamera logs to stderr by default; the port turns
 *   that off (logSetTarget(LoggingTargetNone)) unless keep_log is set.
 */
#ifndef VVS_CAPTURE_LIBCAMERA_H
#define VVS_CAPTURE_LIBCAMERA_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/capture.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef VVS_LIBCAMERA_MAX_BUFFERS
#define VVS_LIBCAMERA_MAX_BUFFERS 8
#endif
#ifndef VVS_LIBCAMERA_DEFAULT_BUFFERS
#define VVS_LIBCAMERA_DEFAULT_BUFFERS 4
#endif
/* Bytes reserved in the context for the port's C++ state (checked by a
 * static_assert in the port; about 650 bytes with 8 buffers on x86-64). */
#ifndef VVS_LIBCAMERA_STATE_BYTES
#define VVS_LIBCAMERA_STATE_BYTES (512 + 64 * VVS_LIBCAMERA_MAX_BUFFERS)
#endif
#if VVS_LIBCAMERA_MAX_BUFFERS < 1 || VVS_LIBCAMERA_MAX_BUFFERS > 32
#error "vvs: VVS_LIBCAMERA_MAX_BUFFERS must be in [1, 32]"
#endif
#if VVS_LIBCAMERA_DEFAULT_BUFFERS < 1 || VVS_LIBCAMERA_DEFAULT_BUFFERS > VVS_LIBCAMERA_MAX_BUFFERS
#error "vvs: VVS_LIBCAMERA_DEFAULT_BUFFERS must be in [1, VVS_LIBCAMERA_MAX_BUFFERS]"
#endif

typedef struct vvs_libcamera_config {
    int32_t keep_log; /* nonzero: leave libcamera's own logging as it is; 0 = silence it */
} vvs_libcamera_config;

typedef struct vvs_libcamera {
    vvs_libcamera_config config; /* set before open; zero = defaults */

    /* ---- internal: written by the port only ---- */
    struct vvs_libcamera_internal {
        int32_t state; /* 0 closed, 1 open, 2 streaming */
        union {        /* the C++ state lives here (placement new), no heap of ours */
            long double align_ld;
            void *align_p;
            uint64_t align_u;
            unsigned char bytes[VVS_LIBCAMERA_STATE_BYTES];
        } storage;
    } internal;
} vvs_libcamera;

/* The ops table; defined only in a build with the libcamera port. */
extern const vvs_capture_ops vvs_libcamera_ops;

/* The factory: *out = {&vvs_libcamera_ops, ctx}.  VVS_ERR_INVALID for NULL. */
vvs_err vvs_libcamera_capture(vvs_libcamera *ctx, vvs_capture *out);

#ifdef __cplusplus
}
#endif

#endif /* VVS_CAPTURE_LIBCAMERA_H */
