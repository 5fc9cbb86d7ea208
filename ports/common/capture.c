/* capture.c - dispatch through a port's ops table, pixel format names. */
#include "vvs/capture.h"

const char *vvs_pixfmt_name(int32_t pixfmt)
{
    switch (pixfmt) {
    case VVS_PIXFMT_ANY: return "any";
    case VVS_PIXFMT_GREY: return "GREY";
    case VVS_PIXFMT_YUYV: return "YUYV";
    case VVS_PIXFMT_NV12: return "NV12";
    case VVS_PIXFMT_YUV420: return "YUV420";
    case VVS_PIXFMT_MJPEG: return "MJPEG";
    default: return "unknown";
    }
}

/* A capture is usable when its table is complete and it has a context. */
static int usable(const vvs_capture *cap)
{
    const vvs_capture_ops *o;
    if (!cap || !cap->ops || !cap->ctx)
        return 0;
    o = cap->ops;
    return o->open && o->start && o->acquire && o->release && o->stop && o->close;
}

vvs_err vvs_capture_open(const vvs_capture *cap, const char *source,
                         const vvs_capture_format *want, vvs_capture_format *got)
{
    return usable(cap) ? cap->ops->open(cap->ctx, source, want, got) : VVS_ERR_INVALID;
}

vvs_err vvs_capture_start(const vvs_capture *cap)
{
    return usable(cap) ? cap->ops->start(cap->ctx) : VVS_ERR_INVALID;
}

vvs_err vvs_capture_acquire(const vvs_capture *cap, int32_t timeout_ms, vvs_frame *frame)
{
    return usable(cap) ? cap->ops->acquire(cap->ctx, timeout_ms, frame) : VVS_ERR_INVALID;
}

vvs_err vvs_capture_release(const vvs_capture *cap, const vvs_frame *frame)
{
    return usable(cap) ? cap->ops->release(cap->ctx, frame) : VVS_ERR_INVALID;
}

vvs_err vvs_capture_stop(const vvs_capture *cap)
{
    return usable(cap) ? cap->ops->stop(cap->ctx) : VVS_ERR_INVALID;
}

vvs_err vvs_capture_close(const vvs_capture *cap)
{
    return usable(cap) ? cap->ops->close(cap->ctx) : VVS_ERR_INVALID;
}
