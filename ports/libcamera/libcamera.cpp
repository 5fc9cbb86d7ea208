/* libcamera.cpp - libcamera capture port behind the vvs_capture ops table.
 *
 * See vvs/capture_libcamera.h for the behaviour.  The frame logic (ring,
 * mapping, buffer table) is in lc_queue.cpp; this file talks to libcamera:
 * the shared camera manager, configuration, allocation, requests, signals.
 */
#include "vvs/capture_libcamera.h"

#include <cerrno>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#include <libcamera/control_ids.h>
#include <libcamera/controls.h>
#include <libcamera/formats.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/logging.h>
#include <libcamera/request.h>
#include <libcamera/stream.h>
#include <libcamera/version.h>

#include "lc_queue.hpp"

using namespace libcamera;

namespace {

enum { ST_CLOSED = 0, ST_OPEN = 1, ST_STREAMING = 2 };

/* ---- the process-wide camera manager (libcamera allows one) ---------------- */

std::mutex g_cm_mutex;
std::unique_ptr<CameraManager> g_cm;
int g_cm_users = 0;

vvs_err manager_get(bool keep_log, CameraManager **out)
{
    std::lock_guard<std::mutex> lock(g_cm_mutex);
    if (!g_cm) {
        if (!keep_log)
            logSetTarget(LoggingTargetNone); /* the library does not print */
        std::unique_ptr<CameraManager> cm(new CameraManager());
        int r = cm->start();
        if (r < 0)
            return r == -ENOMEM ? VVS_ERR_CAPACITY : VVS_ERR_IO;
        g_cm = std::move(cm);
    }
    g_cm_users++;
    *out = g_cm.get();
    return VVS_OK;
}

void manager_put()
{
    std::lock_guard<std::mutex> lock(g_cm_mutex);
    if (--g_cm_users == 0) {
        g_cm->stop();
        g_cm.reset();
    }
}

/* ---- formats ------------------------------------------------------------- */

PixelFormat lc_format(int32_t pixfmt)
{
    switch (pixfmt) {
    case VVS_PIXFMT_GREY: return formats::R8;
    case VVS_PIXFMT_YUYV: return formats::YUYV;
    case VVS_PIXFMT_NV12: return formats::NV12;
    case VVS_PIXFMT_YUV420: return formats::YUV420;
    default: return PixelFormat();
    }
}

int32_t vvs_format(const PixelFormat &f)
{
    if (f == formats::R8)
        return VVS_PIXFMT_GREY;
    if (f == formats::YUYV)
        return VVS_PIXFMT_YUYV;
    if (f == formats::NV12)
        return VVS_PIXFMT_NV12;
    if (f == formats::YUV420)
        return VVS_PIXFMT_YUV420;
    return VVS_PIXFMT_ANY;
}

std::unique_ptr<CameraConfiguration> viewfinder_config(Camera &cam)
{
#if LIBCAMERA_VERSION_MAJOR > 0 || LIBCAMERA_VERSION_MINOR >= 1
    /* 0.1 and later take a Span<const StreamRole>; StreamRoles is gone */
    const StreamRole roles[] = {StreamRole::Viewfinder};
    return cam.generateConfiguration(roles);
#else
    return cam.generateConfiguration(StreamRoles{StreamRole::Viewfinder});
#endif
}

/* ---- the port's state (placement-new'd into the caller's context) ------------ */

struct Port final : vvs_lc::Requeuer {
    CameraManager *cm = nullptr;
    std::shared_ptr<Camera> camera;
    bool acquired = false, connected = false, started = false;
    std::unique_ptr<CameraConfiguration> config;
    Stream *stream = nullptr;
    std::unique_ptr<FrameBufferAllocator> allocator;
    std::vector<std::unique_ptr<Request>> requests;
    uint32_t nbuf = 0;
    int64_t frame_us = 0; /* requested frame duration, 0 = default */
    vvs_lc::FrameQueue q;

    /* libcamera's thread: only push, and wake the reader */
    void on_request_completed(Request *r)
    {
        q.ring.push({static_cast<uint32_t>(r->cookie()), r->status() == Request::RequestCancelled,
                     r->findBuffer(stream)});
    }
    void on_disconnected() { q.disconnect(); }

    int requeue(uint32_t i) override
    {
        requests[i]->reuse(Request::ReuseBuffers);
        return camera->queueRequest(requests[i].get());
    }

    vvs_err open(const char *source, const vvs_capture_format &want, bool keep_log,
                 vvs_capture_format *got);
    vvs_err choose_stream(const vvs_capture_format &want);
    vvs_err setup_buffers();
    vvs_err start();
    vvs_err stop();
    vvs_err teardown();
};

static_assert(sizeof(Port) <= VVS_LIBCAMERA_STATE_BYTES,
              "vvs: raise VVS_LIBCAMERA_STATE_BYTES for this libcamera / C++ library");
static_assert(alignof(Port) <= alignof(decltype(std::declval<vvs_libcamera &>().internal.storage)),
              "vvs: the context storage is not aligned enough for the port state");

vvs_err Port::choose_stream(const vvs_capture_format &want)
{
    static const int32_t order[] = {VVS_PIXFMT_GREY, VVS_PIXFMT_NV12, VVS_PIXFMT_YUV420,
                                    VVS_PIXFMT_YUYV};
    const uint32_t count = want.buffers ? want.buffers : VVS_LIBCAMERA_DEFAULT_BUFFERS;
    for (int32_t pf : order) {
        if (want.pixfmt != VVS_PIXFMT_ANY)
            pf = want.pixfmt;
        config = viewfinder_config(*camera);
        if (!config || config->size() != 1)
            return VVS_ERR_UNSUPPORTED; /* no viewfinder role */
        StreamConfiguration &sc = config->at(0);
        sc.pixelFormat = lc_format(pf);
        if (want.width > 0 && want.height > 0)
            sc.size = Size(static_cast<unsigned int>(want.width),
                           static_cast<unsigned int>(want.height));
        sc.bufferCount = count;
        /* Adjusted: the camera changed something; what it chose is reported */
        if (config->validate() != CameraConfiguration::Invalid &&
            vvs_format(sc.pixelFormat) != VVS_PIXFMT_ANY)
            return VVS_OK;
        config.reset();
        if (want.pixfmt != VVS_PIXFMT_ANY)
            break;
    }
    return VVS_ERR_UNSUPPORTED;
}

vvs_err Port::setup_buffers()
{
    allocator = std::make_unique<FrameBufferAllocator>(camera);
    int n = allocator->allocate(stream);
    if (n < 0)
        return vvs_lc::err_of(n) == VVS_ERR_NODEV ? VVS_ERR_NODEV : VVS_ERR_CAPACITY;
    const std::vector<std::unique_ptr<FrameBuffer>> &bufs = allocator->buffers(stream);
    if (n == 0 || bufs.empty())
        return VVS_ERR_CAPACITY;
    if (bufs.size() > VVS_LIBCAMERA_MAX_BUFFERS)
        return VVS_ERR_CAPACITY;
    nbuf = static_cast<uint32_t>(bufs.size());
    q.reset(nbuf);
    for (uint32_t i = 0; i < nbuf; i++) {
        vvs_err e = vvs_lc::map_plane0(*bufs[i], &q.maps[i]);
        if (e)
            return e;
        if (q.maps[i].len < vvs_lc::plane0_need(q.geo))
            return VVS_ERR_IO; /* plane 0 cannot hold the view */
        std::unique_ptr<Request> r = camera->createRequest(i);
        if (!r)
            return VVS_ERR_CAPACITY;
        int rr = r->addBuffer(stream, bufs[i].get());
        if (rr < 0)
            return vvs_lc::err_of(rr) == VVS_ERR_NODEV ? VVS_ERR_NODEV : VVS_ERR_IO;
        requests.push_back(std::move(r));
    }
    return VVS_OK;
}

vvs_err Port::open(const char *source, const vvs_capture_format &want, bool keep_log,
                   vvs_capture_format *got)
{
    vvs_err e = manager_get(keep_log, &cm);
    if (e) {
        cm = nullptr;
        return e;
    }
    if (source) {
        camera = cm->get(source);
    } else {
        std::vector<std::shared_ptr<Camera>> cams = cm->cameras();
        if (!cams.empty())
            camera = cams.front();
    }
    if (!camera)
        return VVS_ERR_NOT_FOUND; /* no camera (with that id) */
    int r = camera->acquire();
    if (r < 0)
        return r == -EBUSY ? VVS_ERR_BUSY : vvs_lc::err_of(r) == VVS_ERR_NODEV ? VVS_ERR_NODEV
                                                                               : VVS_ERR_IO;
    acquired = true;
    if ((e = choose_stream(want)) != VVS_OK)
        return e;
    r = camera->configure(config.get());
    if (r < 0)
        return r == -EBUSY ? VVS_ERR_BUSY : r == -ENODEV ? VVS_ERR_NODEV : VVS_ERR_IO;
    const StreamConfiguration &sc = config->at(0);
    stream = sc.stream();
    if (!stream)
        return VVS_ERR_IO;
    q.geo.pixfmt = vvs_format(sc.pixelFormat);
    q.geo.width = static_cast<int32_t>(sc.size.width);
    q.geo.height = static_cast<int32_t>(sc.size.height);
    q.geo.pixel_stride = q.geo.pixfmt == VVS_PIXFMT_YUYV ? 2 : 1;
    q.geo.stride = sc.stride ? static_cast<int32_t>(sc.stride) : q.geo.width * q.geo.pixel_stride;
    if (q.geo.width < 1 || q.geo.height < 1 || q.geo.stride < q.geo.width * q.geo.pixel_stride)
        return VVS_ERR_IO;
    if ((e = setup_buffers()) != VVS_OK)
        return e;
    camera->requestCompleted.connect(this, &Port::on_request_completed);
    camera->disconnected.connect(this, &Port::on_disconnected);
    connected = true;
    if (want.rate_num > 0 && want.rate_den > 0)
        frame_us = static_cast<int64_t>(1000000.0 * want.rate_den / want.rate_num + 0.5);
    if (got) {
        got->pixfmt = q.geo.pixfmt;
        got->width = q.geo.width;
        got->height = q.geo.height;
        got->rate_num = 0; /* not knowable before frames arrive */
        got->rate_den = 0;
        got->buffers = nbuf;
        got->stride = q.geo.stride;
        got->pixel_stride = q.geo.pixel_stride;
        got->frame_bytes = sc.frameSize ? sc.frameSize : static_cast<uint32_t>(q.maps[0].len);
    }
    return VVS_OK;
}

vvs_err Port::start()
{
    if (q.gone())
        return VVS_ERR_NODEV;
    ControlList controls(camera->controls());
    if (frame_us > 0 && camera->controls().count(&controls::FrameDurationLimits)) {
        const int64_t lim[2] = {frame_us, frame_us};
        controls.set(controls::FrameDurationLimits, Span<const int64_t, 2>(lim));
    }
    int r = camera->start(&controls);
    if (r < 0)
        return vvs_lc::err_of(r) == VVS_ERR_NODEV ? VVS_ERR_NODEV : VVS_ERR_IO;
    started = true;
    for (uint32_t i = 0; i < nbuf; i++) {
        r = requeue(i);
        if (r < 0) {
            vvs_err e = vvs_lc::err_of(r);
            stop();
            return e == VVS_ERR_NODEV ? e : VVS_ERR_IO;
        }
        q.queued(i);
    }
    return VVS_OK;
}

/* Camera::stop() cancels what is queued (its completions land in the ring,
 * which is then emptied); every buffer is the port's again. */
vvs_err Port::stop()
{
    int r = 0;
    if (started) {
        r = camera->stop();
        started = false;
    }
    q.stopped();
    return r < 0 && !q.gone() && r != -ENODEV ? VVS_ERR_IO : VVS_OK;
}

vvs_err Port::teardown()
{
    vvs_err err = VVS_OK;
    if (started)
        err = stop();
    if (connected) {
        camera->requestCompleted.disconnect(this, &Port::on_request_completed);
        camera->disconnected.disconnect(this, &Port::on_disconnected);
        connected = false;
    }
    requests.clear();
    for (vvs_lc::Mapping &m : q.maps)
        vvs_lc::unmap(&m);
    if (allocator) {
        allocator->free(stream);
        allocator.reset();
    }
    config.reset();
    if (acquired) {
        camera->release();
        acquired = false;
    }
    camera.reset();
    if (cm) {
        manager_put();
        cm = nullptr;
    }
    return err;
}

Port *port_of(vvs_libcamera *c)
{
    return std::launder(reinterpret_cast<Port *>(c->internal.storage.bytes));
}

/* ---- ops: C linkage, never throw ---------------------------------------------- */

vvs_err lc_open(void *ctx, const char *source, const vvs_capture_format *want_in,
                vvs_capture_format *got)
{
    vvs_libcamera *c = static_cast<vvs_libcamera *>(ctx);
    if (!c || c->internal.state != ST_CLOSED)
        return VVS_ERR_INVALID;
    vvs_capture_format want = {};
    if (want_in)
        want = *want_in;
    if (want.pixfmt < VVS_PIXFMT_ANY || want.pixfmt > VVS_PIXFMT_MJPEG || want.width < 0 ||
        want.height < 0 || (want.rate_num > 0) != (want.rate_den > 0))
        return VVS_ERR_INVALID;
    if (want.pixfmt == VVS_PIXFMT_MJPEG)
        return VVS_ERR_UNSUPPORTED;
    if (want.buffers > VVS_LIBCAMERA_MAX_BUFFERS)
        return VVS_ERR_CAPACITY;
    Port *p = nullptr;
    try {
        p = new (c->internal.storage.bytes) Port();
        vvs_err e = p->open(source, want, c->config.keep_log != 0, got);
        if (e) {
            p->teardown();
            p->~Port();
            return e;
        }
    } catch (...) {
        if (p) {
            p->teardown();
            p->~Port();
        }
        return VVS_ERR_CAPACITY; /* std::bad_alloc, the only thing that throws */
    }
    c->internal.state = ST_OPEN;
    return VVS_OK;
}

vvs_err lc_start(void *ctx)
{
    vvs_libcamera *c = static_cast<vvs_libcamera *>(ctx);
    if (!c || c->internal.state != ST_OPEN)
        return VVS_ERR_INVALID;
    try {
        vvs_err e = port_of(c)->start();
        if (e)
            return e;
    } catch (...) {
        return VVS_ERR_CAPACITY;
    }
    c->internal.state = ST_STREAMING;
    return VVS_OK;
}

vvs_err lc_acquire(void *ctx, int32_t timeout_ms, vvs_frame *frame)
{
    vvs_libcamera *c = static_cast<vvs_libcamera *>(ctx);
    if (!c || !frame || c->internal.state != ST_STREAMING)
        return VVS_ERR_INVALID;
    try {
        Port *p = port_of(c);
        return p->q.acquire(timeout_ms, frame, *p);
    } catch (...) {
        return VVS_ERR_IO;
    }
}

vvs_err lc_release(void *ctx, const vvs_frame *frame)
{
    vvs_libcamera *c = static_cast<vvs_libcamera *>(ctx);
    if (!c || !frame || c->internal.state != ST_STREAMING)
        return VVS_ERR_INVALID;
    try {
        Port *p = port_of(c);
        return p->q.release(frame, *p);
    } catch (...) {
        return VVS_ERR_IO;
    }
}

vvs_err lc_stop(void *ctx)
{
    vvs_libcamera *c = static_cast<vvs_libcamera *>(ctx);
    if (!c || c->internal.state == ST_CLOSED)
        return VVS_ERR_INVALID;
    if (c->internal.state == ST_OPEN)
        return VVS_OK;
    vvs_err e;
    try {
        e = port_of(c)->stop();
    } catch (...) {
        e = VVS_ERR_IO;
    }
    c->internal.state = ST_OPEN;
    return e;
}

vvs_err lc_close(void *ctx)
{
    vvs_libcamera *c = static_cast<vvs_libcamera *>(ctx);
    if (!c)
        return VVS_ERR_INVALID;
    if (c->internal.state == ST_CLOSED)
        return VVS_OK;
    vvs_err e;
    Port *p = port_of(c);
    try {
        e = p->teardown();
    } catch (...) {
        e = VVS_ERR_IO;
    }
    p->~Port();
    c->internal.state = ST_CLOSED;
    return e;
}

} // namespace

extern "C" {

const vvs_capture_ops vvs_libcamera_ops = {
    "libcamera", lc_open, lc_start, lc_acquire, lc_release, lc_stop, lc_close,
};

vvs_err vvs_libcamera_capture(vvs_libcamera *ctx, vvs_capture *out)
{
    if (!ctx || !out)
        return VVS_ERR_INVALID;
    out->ops = &vvs_libcamera_ops;
    out->ctx = ctx;
    return VVS_OK;
}

} // extern "C"
