/* vvs/capture_fake.h - a synthetic, fault-injecting frame source.
 *
 * For tests of code that consumes frames (tracking, the tool): it follows
 * the vvs_capture contract exactly, never blocks, and fails on a script.
 *
 *   static uint8_t mem[VVS_FAKE_MEM_LEN(640, 480, 1, 0, 2)];
 *   static const vvs_fake_fault faults[] = {{5, VVS_FAKE_TIMEOUT, 1}, {9, VVS_FAKE_UNPLUG, 0}};
 *   static vvs_fake cam;
 *   cam.config.mem = mem; cam.config.mem_len = sizeof mem;
 *   cam.config.faults = faults; cam.config.nfaults = 2;
 *   vvs_capture cap = vvs_fake_capture(&cam);
 *
 * Theory:
 * - Time is virtual: frame n is due at n / rate seconds (plus any stall
 *   before it); an acquire that would wait advances the virtual clock by
 *   the time it waits, instead of sleeping.  Without faults every acquire
 *   returns the next frame at once, the clock jumping to its due time.
 * - Frame n carries sequence n (gaps where VVS_FAKE_DROP loses frames) and
 *   timestamp_ns = the virtual time it was delivered.
 * - Pixels come from config.render when set (GREY only), else from
 *   vvs_fake_pattern(): a 32-pixel checkerboard that scrolls one pixel per
 *   frame to the right.
 * - Faults apply to a frame number (the n-th frame the fake produces,
 *   counting dropped ones) and each fires once:
 *     VVS_FAKE_TIMEOUT       arg (>= 1) acquires before frame n time out
 *                            (VVS_ERR_AGAIN when called with timeout 0)
 *     VVS_FAKE_IO            arg (>= 1) acquires before frame n fail, VVS_ERR_IO
 *     VVS_FAKE_STALL         frame n comes arg ms late: shorter waits time out
 *                            and use up the stall (a zero wait counts 1 ms)
 *     VVS_FAKE_SHORT_STRIDE  frame n is delivered with stride < width * pixel
 *                            stride: a broken view consumers must reject
 *     VVS_FAKE_DROP          frame n is lost upstream (a sequence gap)
 *     VVS_FAKE_CORRUPT       frame n is flagged bad and dropped by the port
 *                            (counted in the next frame's `dropped`)
 *     VVS_FAKE_UNPLUG        from frame n on acquire and release return
 *                            VVS_ERR_NODEV, stop and close succeed
 *   config.open_err / start_err make open / start fail with that code.
 */
#ifndef VVS_CAPTURE_FAKE_H
#define VVS_CAPTURE_FAKE_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/capture.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef VVS_FAKE_MAX_BUFFERS
#define VVS_FAKE_MAX_BUFFERS 4
#endif
#ifndef VVS_FAKE_MAX_FAULTS
#define VVS_FAKE_MAX_FAULTS 32
#endif
#if VVS_FAKE_MAX_BUFFERS < 1 || VVS_FAKE_MAX_BUFFERS > 32
#error "vvs: VVS_FAKE_MAX_BUFFERS must be in [1, 32]"
#endif
#if VVS_FAKE_MAX_FAULTS < 1
#error "vvs: VVS_FAKE_MAX_FAULTS must be positive"
#endif

/* Bytes of frame memory for `buffers` frames of width x height pixels,
 * pixel_stride bytes per pixel and pad bytes at the end of every row. */
#define VVS_FAKE_MEM_LEN(width, height, pixel_stride, pad, buffers) \
    ((size_t)((width) * (pixel_stride) + (pad)) * (size_t)(height) * (size_t)(buffers))

enum vvs_fake_fault_kind {
    VVS_FAKE_TIMEOUT = 1,
    VVS_FAKE_IO = 2,
    VVS_FAKE_STALL = 3,
    VVS_FAKE_SHORT_STRIDE = 4,
    VVS_FAKE_DROP = 5,
    VVS_FAKE_CORRUPT = 6,
    VVS_FAKE_UNPLUG = 7
};

typedef struct vvs_fake_fault {
    uint32_t frame; /* frame number it applies to (0 = first) */
    int32_t kind;   /* vvs_fake_fault_kind */
    uint32_t arg;   /* TIMEOUT, IO: count (0 means 1); STALL: ms */
} vvs_fake_fault;

/* Fills out (pixel stride 1) with frame `sequence`; a failure is returned
 * by acquire. */
typedef vvs_err (*vvs_fake_render_fn)(void *user, uint32_t sequence, uint64_t timestamp_ns,
                                      const vvs_image_mut *out);

typedef struct vvs_fake_config {
    uint8_t *mem;      /* frame memory, >= VVS_FAKE_MEM_LEN(...) bytes */
    size_t mem_len;    /* bytes at mem */
    int32_t width;     /* pixels the fake delivers; 0 = want's, else 640 */
    int32_t height;    /* pixels; 0 = want's, else 480 */
    int32_t row_pad;   /* bytes after each row (stride = width * pixel stride + pad); 0 = none */
    const vvs_fake_fault *faults; /* script, caller-owned, read during the session */
    uint32_t nfaults;  /* <= VVS_FAKE_MAX_FAULTS */
    vvs_err open_err;  /* nonzero: open fails with it */
    vvs_err start_err; /* nonzero: start fails with it */
    vvs_fake_render_fn render; /* NULL = vvs_fake_pattern */
    void *render_user;
} vvs_fake_config;

typedef struct vvs_fake {
    vvs_fake_config config; /* set before open; zero = defaults (mem is required) */

    /* ---- internal: written by the port only ---- */
    struct vvs_fake_internal {
        int32_t state;          /* 0 closed, 1 open, 2 streaming */
        int32_t gone;           /* unplugged */
        int32_t pixfmt;         /* GREY or YUYV */
        int32_t width, height;  /* pixels */
        int32_t pixel_stride;   /* bytes */
        int32_t stride;         /* bytes */
        uint32_t nbuf;
        uint32_t generation;
        uint32_t rate_num, rate_den; /* frames per second = num / den */
        uint32_t next;          /* number of the next frame to produce */
        uint32_t dropped;       /* since the last delivered frame */
        uint64_t now_ns;        /* virtual clock */
        uint64_t stall_ns;      /* delay accumulated by stalls */
        uint64_t stall_left_ns; /* of the current stall */
        uint8_t held[VVS_FAKE_MAX_BUFFERS];
        uint32_t fired[VVS_FAKE_MAX_FAULTS]; /* times each fault has acted */
    } internal;
} vvs_fake;

extern const vvs_capture_ops vvs_fake_ops;

/* {&vvs_fake_ops, ctx} */
vvs_capture vvs_fake_capture(vvs_fake *ctx);

/* The default picture: pixel (x, y) of frame `sequence`. */
uint8_t vvs_fake_pattern(uint32_t x, uint32_t y, uint32_t sequence);

#ifdef __cplusplus
}
#endif

#endif /* VVS_CAPTURE_FAKE_H */
