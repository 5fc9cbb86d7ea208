/* lc_queue.hpp - the libcamera port's frame logic, apart from the camera.
 *
 * Private to ports/libcamera/ and its test.  Everything here works on
 * libcamera::FrameBuffer objects and request indices only, so the test can
 * drive it with real FrameBuffers over memfds and no camera:
 * - Ring: the fixed ring the completion slot pushes into (libcamera's
 *   thread) and acquire pops from (the caller's thread), with a timeout.
 * - Mapping: plane 0 of a FrameBuffer mapped once (mmap of its dmabuf/memfd
 *   from offset 0, so an unaligned plane offset is fine).
 * - FrameQueue: the buffer table and the acquire/release/stop rules of
 *   vvs/capture.h; re-queueing goes through a Requeuer (the camera).
 */
#ifndef VVS_LC_QUEUE_HPP
#define VVS_LC_QUEUE_HPP

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include <libcamera/framebuffer.h>

#include "vvs/capture_libcamera.h"

namespace vvs_lc {

/* One completed request, as the slot saw it. */
struct Completed {
    uint32_t index;                      /* request cookie = buffer index */
    bool cancelled;                      /* Request::RequestCancelled */
    const libcamera::FrameBuffer *buffer;
};

class Ring {
public:
    static constexpr size_t kCapacity = VVS_LIBCAMERA_MAX_BUFFERS;
    enum Result { Popped, Empty, Interrupted };

    /* From any thread; false when full (cannot happen: one slot per buffer). */
    bool push(const Completed &c);
    /* Waits up to timeout_ms (< 0: no limit, 0: no wait).  Interrupted once
     * interrupt() was called, until clear(true). */
    Result pop(Completed *out, int32_t timeout_ms);
    void interrupt();
    /* Drops every entry; keep_interrupt leaves an interrupt in force. */
    void clear(bool keep_interrupt);
    size_t size();

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    Completed items_[kCapacity] = {};
    size_t head_ = 0, count_ = 0;
    bool interrupted_ = false;
};

struct Mapping {
    uint8_t *base = nullptr; /* mmap result */
    size_t map_len = 0;      /* bytes mapped */
    const uint8_t *data = nullptr; /* plane 0 */
    size_t len = 0;          /* bytes of plane 0 */
};

/* Map plane 0 of buf (read only).  VVS_ERR_IO for a buffer without planes
 * or an invalid fd, VVS_ERR_CAPACITY / VVS_ERR_IO when mmap fails. */
vvs_err map_plane0(const libcamera::FrameBuffer &buf, Mapping *m);
void unmap(Mapping *m);

/* The delivered view: pixfmt (vvs_pixfmt), size, stride of plane 0. */
struct Geometry {
    int32_t pixfmt = 0;
    int32_t width = 0, height = 0; /* pixels */
    int32_t stride = 0;            /* bytes */
    int32_t pixel_stride = 1;      /* bytes */
};

/* Bytes of plane 0 a frame needs: stride * (height - 1) + width * pixel stride. */
size_t plane0_need(const Geometry &g);

class Requeuer {
public:
    /* Give request `index` back to the camera: 0 or a negative errno. */
    virtual int requeue(uint32_t index) = 0;

protected:
    ~Requeuer() = default;
};

class FrameQueue {
public:
    enum Owner : uint8_t { Camera = 0, Caller = 1, Port = 2 };

    /* nbuf buffers, all with the port; maps and geo filled by the caller. */
    void reset(uint32_t nbuf);
    /* Buffer i was queued to the camera. */
    void queued(uint32_t i);
    vvs_err acquire(int32_t timeout_ms, vvs_frame *frame, Requeuer &cam);
    vvs_err release(const vvs_frame *frame, Requeuer &cam);
    /* After Camera::stop(): every buffer back with the port, held frames stale. */
    void stopped();
    /* Camera::disconnected (any thread). */
    void disconnect();
    bool gone() const { return gone_.load(); }
    uint32_t count(Owner o) const;

    Ring ring;
    Mapping maps[VVS_LIBCAMERA_MAX_BUFFERS];
    Geometry geo;

private:
    vvs_err give_back(uint32_t i, Requeuer &cam);

    uint8_t owner_[VVS_LIBCAMERA_MAX_BUFFERS] = {};
    uint32_t nbuf_ = 0, generation_ = 0, dropped_ = 0;
    std::atomic<bool> gone_{false};
};

/* A negative errno from libcamera as a vvs_err. */
vvs_err err_of(int r);

} // namespace vvs_lc

#endif /* VVS_LC_QUEUE_HPP */
