/* lc_queue.cpp - ring, buffer mapping and frame table of the libcamera port.
 * See lc_queue.hpp. */
#include "lc_queue.hpp"

#include <cerrno>
#include <chrono>
#include <sys/mman.h>

namespace vvs_lc {

#define ID_INDEX_MASK 0xffu
#define ID_GEN(g) ((static_cast<uint32_t>(g) & 0xffffffu) << 8)

/* ---- Ring ------------------------------------------------------------ */

bool Ring::push(const Completed &c)
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (count_ == kCapacity)
            return false;
        items_[(head_ + count_) % kCapacity] = c;
        count_++;
    }
    cv_.notify_one();
    return true;
}

Ring::Result Ring::pop(Completed *out, int32_t timeout_ms)
{
    std::unique_lock<std::mutex> lock(mutex_);
    auto ready = [this] { return count_ > 0 || interrupted_; };
    if (timeout_ms < 0)
        cv_.wait(lock, ready);
    else if (timeout_ms > 0)
        cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), ready);
    if (interrupted_)
        return Interrupted;
    if (count_ == 0)
        return Empty;
    *out = items_[head_];
    head_ = (head_ + 1) % kCapacity;
    count_--;
    return Popped;
}

void Ring::interrupt()
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        interrupted_ = true;
    }
    cv_.notify_all();
}

void Ring::clear(bool keep_interrupt)
{
    std::lock_guard<std::mutex> lock(mutex_);
    head_ = 0;
    count_ = 0;
    interrupted_ = interrupted_ && keep_interrupt;
}

size_t Ring::size()
{
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
}

/* ---- Mapping ----------------------------------------------------------- */

vvs_err map_plane0(const libcamera::FrameBuffer &buf, Mapping *m)
{
    *m = Mapping();
    if (buf.planes().empty())
        return VVS_ERR_IO;
    const libcamera::FrameBuffer::Plane &p = buf.planes()[0];
    if (!p.fd.isValid() || p.offset == libcamera::FrameBuffer::Plane::kInvalidOffset ||
        p.length == 0)
        return VVS_ERR_IO;
    /* from offset 0: mmap offsets must be page aligned, plane offsets need not be */
    size_t len = static_cast<size_t>(p.offset) + p.length;
    void *addr = mmap(nullptr, len, PROT_READ, MAP_SHARED, p.fd.get(), 0);
    if (addr == MAP_FAILED)
        return errno == ENOMEM ? VVS_ERR_CAPACITY : VVS_ERR_IO;
    m->base = static_cast<uint8_t *>(addr);
    m->map_len = len;
    m->data = m->base + p.offset;
    m->len = p.length;
    return VVS_OK;
}

void unmap(Mapping *m)
{
    if (m->base)
        munmap(m->base, m->map_len);
    *m = Mapping();
}

size_t plane0_need(const Geometry &g)
{
    if (g.width < 1 || g.height < 1)
        return 0;
    return static_cast<size_t>(g.stride) * static_cast<size_t>(g.height - 1) +
           static_cast<size_t>(g.width) * static_cast<size_t>(g.pixel_stride);
}

/* ---- FrameQueue ---------------------------------------------------------- */

vvs_err err_of(int r)
{
    switch (-r) {
    case 0: return VVS_OK;
    case ENODEV: return VVS_ERR_NODEV;
    case EBUSY: return VVS_ERR_BUSY;
    case ENOMEM: return VVS_ERR_CAPACITY;
    case ETIMEDOUT: return VVS_ERR_TIMEOUT;
    case EAGAIN: return VVS_ERR_AGAIN;
    case ENOENT: case ENXIO: return VVS_ERR_NOT_FOUND;
    case EINVAL: case ENOTSUP: return VVS_ERR_UNSUPPORTED;
    default: return VVS_ERR_IO;
    }
}

void FrameQueue::reset(uint32_t nbuf)
{
    nbuf_ = nbuf;
    for (uint8_t &o : owner_)
        o = Port;
    generation_ = 0;
    dropped_ = 0;
    gone_ = false;
    ring.clear(false);
}

void FrameQueue::queued(uint32_t i)
{
    owner_[i] = Camera;
}

uint32_t FrameQueue::count(Owner o) const
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < nbuf_; i++)
        n += owner_[i] == o;
    return n;
}

vvs_err FrameQueue::give_back(uint32_t i, Requeuer &cam)
{
    int r = cam.requeue(i);
    if (r < 0) {
        owner_[i] = Port;
        vvs_err e = err_of(r);
        if (e == VVS_ERR_NODEV)
            disconnect();
        return e == VVS_ERR_NODEV || e == VVS_ERR_CAPACITY ? e : VVS_ERR_IO;
    }
    owner_[i] = Camera;
    return VVS_OK;
}

/* A completed buffer the caller may see: success, and plane 0 long enough
 * (a pipeline that reports no planes is trusted: the mapping was checked). */
static bool usable(const libcamera::FrameBuffer &b, const Geometry &g)
{
    const libcamera::FrameMetadata &md = b.metadata();
    if (md.status != libcamera::FrameMetadata::FrameSuccess)
        return false;
    return md.planes().empty() || md.planes()[0].bytesused >= plane0_need(g);
}

vvs_err FrameQueue::acquire(int32_t timeout_ms, vvs_frame *frame, Requeuer &cam)
{
    using clock = std::chrono::steady_clock;
    const clock::time_point deadline =
        clock::now() + std::chrono::milliseconds(timeout_ms > 0 ? timeout_ms : 0);
    if (!frame)
        return VVS_ERR_INVALID;
    for (;;) {
        if (gone())
            return VVS_ERR_NODEV;
        if (count(Camera) == 0)
            return VVS_ERR_BUSY; /* every buffer is with the caller */
        int32_t wait = timeout_ms;
        if (timeout_ms > 0) {
            auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - clock::now());
            long long ms = left.count() <= 0 ? 0 : (left.count() + 999) / 1000;
            wait = static_cast<int32_t>(ms); /* 0: one last look */
        }
        Completed c;
        Ring::Result r = ring.pop(&c, wait);
        if (r == Ring::Interrupted)
            return VVS_ERR_NODEV;
        if (r == Ring::Empty)
            return timeout_ms == 0 ? VVS_ERR_AGAIN : VVS_ERR_TIMEOUT;
        if (c.index >= nbuf_ || owner_[c.index] != Camera || !c.buffer)
            return VVS_ERR_IO; /* a request the port did not queue */
        uint32_t i = c.index;
        owner_[i] = Port;
        if (c.cancelled || !usable(*c.buffer, geo)) {
            dropped_++;
            vvs_err e = give_back(i, cam);
            if (e)
                return e;
            continue;
        }
        const libcamera::FrameMetadata &md = c.buffer->metadata();
        frame->image.data = maps[i].data;
        frame->image.width = geo.width;
        frame->image.height = geo.height;
        frame->image.stride = geo.stride;
        frame->image.pixel_stride = geo.pixel_stride;
        frame->timestamp_ns = md.timestamp;
        frame->sequence = md.sequence;
        frame->dropped = dropped_;
        frame->bytes_used = md.planes().empty() ? static_cast<uint32_t>(maps[i].len)
                                                : md.planes()[0].bytesused;
        frame->id = ID_GEN(generation_) | i;
        dropped_ = 0;
        owner_[i] = Caller;
        return VVS_OK;
    }
}

vvs_err FrameQueue::release(const vvs_frame *frame, Requeuer &cam)
{
    if (!frame)
        return VVS_ERR_INVALID;
    uint32_t i = frame->id & ID_INDEX_MASK;
    if ((frame->id & ~ID_INDEX_MASK) != ID_GEN(generation_) || i >= nbuf_ || owner_[i] != Caller)
        return VVS_ERR_INVALID; /* stale, released twice, or never acquired */
    owner_[i] = Port;
    if (gone())
        return VVS_ERR_NODEV;
    return give_back(i, cam);
}

void FrameQueue::stopped()
{
    ring.clear(gone());
    for (uint8_t &o : owner_)
        o = Port;
    generation_++;
    dropped_ = 0;
}

void FrameQueue::disconnect()
{
    gone_ = true;
    ring.interrupt();
}

} // namespace vvs_lc
