/* test_libcamera.cpp - the libcamera port: its ring and buffer logic with
 * real libcamera::FrameBuffer objects over memfds, and the whole port
 * against the real camera manager (this machine has no camera).
 *
 * Built as a "skipped" stub when libcamera is not available (the ports
 * fragment defines VVS_WITH_LIBCAMERA when `pkg-config libcamera` works).
 */
#include <cstdio>

#ifndef VVS_WITH_LIBCAMERA
int main()
{
    std::printf("test_libcamera: skipped (built without libcamera)\n");
    return 0;
}
#else

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" { /* cmocka.h declares C linkage only on Windows */
#include <cmocka.h>
}

#include <libcamera/framebuffer.h>

#include "lc_queue.hpp"
#include "vvs/capture_libcamera.h"

using libcamera::FrameBuffer;
using libcamera::FrameMetadata;
using libcamera::SharedFD;
using vvs_lc::Completed;
using vvs_lc::FrameQueue;
using vvs_lc::Ring;

namespace {

constexpr int32_t kW = 64, kH = 48, kStride = 80; /* padded rows */
constexpr uint32_t kBufs = 3;

uint8_t luma(uint32_t x, uint32_t y, uint32_t i)
{
    return static_cast<uint8_t>(x + 3 * y + 50 * i);
}

/* An NV12 FrameBuffer: both planes in one memfd, plane 0 at an offset that
 * is not page aligned (as some pipelines export them). */
struct TestBuffer {
    std::unique_ptr<FrameBuffer> fb;
    uint8_t *mem = nullptr; /* the test's own writable mapping */
    size_t len = 0;

    static constexpr unsigned kOffset = 256;

    explicit TestBuffer(uint32_t index)
    {
        const unsigned ylen = kStride * kH, uvlen = kStride * kH / 2;
        len = kOffset + ylen + uvlen;
        int fd = memfd_create("vvs-lc-test", MFD_CLOEXEC);
        assert_true(fd >= 0);
        assert_int_equal(ftruncate(fd, static_cast<off_t>(len)), 0);
        mem = static_cast<uint8_t *>(mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0));
        assert_true(mem != MAP_FAILED);
        for (uint32_t y = 0; y < kH; y++)
            for (uint32_t x = 0; x < kStride; x++)
                mem[kOffset + y * kStride + x] = x < kW ? luma(x, y, index) : 0xEE;
        SharedFD sfd(std::move(fd)); /* takes the fd */
        FrameBuffer::Plane y, uv;
        y.fd = sfd;
        y.offset = kOffset;
        y.length = ylen;
        uv.fd = sfd;
        uv.offset = kOffset + ylen;
        uv.length = uvlen;
        fb = std::make_unique<FrameBuffer>(std::vector<FrameBuffer::Plane>{y, uv}, index);
        complete(FrameMetadata::FrameSuccess, index, ylen);
    }
    ~TestBuffer() { munmap(mem, len); }

    /* What a pipeline handler writes into the metadata on completion. */
    void complete(FrameMetadata::Status status, uint32_t sequence, unsigned bytesused)
    {
        FrameMetadata &md = const_cast<FrameMetadata &>(fb->metadata());
        md.status = status;
        md.sequence = sequence;
        md.timestamp = 1000000ull * (sequence + 1);
        md.planes()[0].bytesused = bytesused;
        md.planes()[1].bytesused = kStride * kH / 2;
    }
};

/* The camera side of re-queueing: records, and fails on demand. */
struct FakeCamera final : vvs_lc::Requeuer {
    std::vector<uint32_t> requeued;
    int fail = 0;
    int requeue(uint32_t index) override
    {
        requeued.push_back(index);
        return fail;
    }
};

struct Fixture {
    std::vector<std::unique_ptr<TestBuffer>> bufs;
    FrameQueue q;
    FakeCamera cam;

    explicit Fixture(int32_t pixfmt = VVS_PIXFMT_NV12)
    {
        q.geo.pixfmt = pixfmt;
        q.geo.pixel_stride = pixfmt == VVS_PIXFMT_YUYV ? 2 : 1;
        q.geo.width = pixfmt == VVS_PIXFMT_YUYV ? kW / 2 : kW;
        q.geo.height = kH;
        q.geo.stride = kStride;
        q.reset(kBufs);
        for (uint32_t i = 0; i < kBufs; i++) {
            bufs.push_back(std::make_unique<TestBuffer>(i));
            assert_int_equal(vvs_lc::map_plane0(*bufs[i]->fb, &q.maps[i]), VVS_OK);
            q.queued(i);
        }
    }
    ~Fixture()
    {
        for (vvs_lc::Mapping &m : q.maps)
            vvs_lc::unmap(&m);
    }
    /* libcamera's thread completing request i */
    void complete(uint32_t i, bool cancelled = false)
    {
        assert_true(q.ring.push({i, cancelled, bufs[i]->fb.get()}));
    }
};

void check_view(const vvs_frame &fr, uint32_t index)
{
    assert_int_equal(vvs_image_check(&fr.image, SIZE_MAX), VVS_OK);
    int32_t ps = fr.image.pixel_stride ? fr.image.pixel_stride : 1;
    for (int32_t y = 0; y < fr.image.height; y++)
        for (int32_t x = 0; x < fr.image.width; x++)
            assert_int_equal(fr.image.data[y * fr.image.stride + x * ps],
                             luma(static_cast<uint32_t>(x * ps), static_cast<uint32_t>(y), index));
}

/* ---- Ring ---------------------------------------------------------------- */

void test_ring_fifo(void **)
{
    Ring r;
    Completed c{};
    assert_int_equal(r.pop(&c, 0), Ring::Empty);
    for (uint32_t i = 0; i < Ring::kCapacity; i++)
        assert_true(r.push({i, false, nullptr}));
    assert_false(r.push({99, false, nullptr})); /* full */
    assert_int_equal(r.size(), Ring::kCapacity);
    for (uint32_t i = 0; i < 3; i++) {
        assert_int_equal(r.pop(&c, 0), Ring::Popped);
        assert_int_equal(c.index, i);
    }
    assert_true(r.push({100, true, nullptr})); /* wraps around */
    for (uint32_t i = 3; i < Ring::kCapacity; i++) {
        assert_int_equal(r.pop(&c, -1), Ring::Popped);
        assert_int_equal(c.index, i);
    }
    assert_int_equal(r.pop(&c, 0), Ring::Popped);
    assert_int_equal(c.index, 100);
    assert_true(c.cancelled);
    r.push({1, false, nullptr});
    r.clear(false);
    assert_int_equal(r.size(), 0);
}

void test_ring_wait(void **)
{
    Ring r;
    Completed c{};
    auto t0 = std::chrono::steady_clock::now();
    assert_int_equal(r.pop(&c, 30), Ring::Empty);
    auto waited = std::chrono::steady_clock::now() - t0;
    assert_true(waited >= std::chrono::milliseconds(25));
    /* a push from another thread wakes an unbounded wait */
    std::thread producer([&r] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        r.push({5, false, nullptr});
    });
    assert_int_equal(r.pop(&c, -1), Ring::Popped);
    assert_int_equal(c.index, 5);
    producer.join();
    /* and an interrupt wakes it too, ahead of queued entries */
    std::thread unplug([&r] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        r.interrupt();
    });
    assert_int_equal(r.pop(&c, -1), Ring::Interrupted);
    unplug.join();
    r.push({6, false, nullptr});
    assert_int_equal(r.pop(&c, 0), Ring::Interrupted);
    r.clear(true);
    assert_int_equal(r.pop(&c, 0), Ring::Interrupted); /* kept */
    r.clear(false);
    assert_int_equal(r.pop(&c, 0), Ring::Empty);
}

/* ---- mapping --------------------------------------------------------------- */

void test_map_plane0(void **)
{
    TestBuffer b(2);
    vvs_lc::Mapping m;
    assert_int_equal(vvs_lc::map_plane0(*b.fb, &m), VVS_OK);
    assert_ptr_equal(m.data, m.base + TestBuffer::kOffset);
    assert_int_equal(m.len, kStride * kH);
    assert_int_equal(m.data[3 * kStride + 5], luma(5, 3, 2));
    b.mem[TestBuffer::kOffset] = 0x42; /* the same memory, not a copy */
    assert_int_equal(m.data[0], 0x42);
    vvs_lc::unmap(&m);
    assert_null(m.base);
    vvs_lc::unmap(&m); /* twice is harmless */

    FrameBuffer::Plane bad;
    bad.offset = 0; /* (libcamera itself asserts on kInvalidOffset) */
    bad.length = 100; /* fd -1 */
    FrameBuffer nofd(std::vector<FrameBuffer::Plane>{bad});
    assert_int_equal(vvs_lc::map_plane0(nofd, &m), VVS_ERR_IO);
    FrameBuffer none(std::vector<FrameBuffer::Plane>{});
    assert_int_equal(vvs_lc::map_plane0(none, &m), VVS_ERR_IO);
    assert_null(m.base);
}

/* ---- the frame table --------------------------------------------------------- */

void test_queue_deliver_release(void **)
{
    Fixture f;
    vvs_frame fr;
    f.complete(1);
    assert_int_equal(f.q.acquire(100, &fr, f.cam), VVS_OK);
    check_view(fr, 1);
    assert_int_equal(fr.sequence, 1);
    assert_true(fr.timestamp_ns == 2000000u);
    assert_int_equal(fr.bytes_used, kStride * kH);
    assert_int_equal(fr.dropped, 0);
    assert_ptr_equal(fr.image.data, f.q.maps[1].data); /* zero copy */
    assert_int_equal(f.q.count(FrameQueue::Caller), 1);
    assert_int_equal(f.q.release(&fr, f.cam), VVS_OK);
    assert_int_equal(f.cam.requeued.size(), 1);
    assert_int_equal(f.cam.requeued[0], 1);
    assert_int_equal(f.q.count(FrameQueue::Camera), kBufs);
    assert_int_equal(f.q.release(&fr, f.cam), VVS_ERR_INVALID); /* twice */
    assert_int_equal(f.q.acquire(0, nullptr, f.cam), VVS_ERR_INVALID);
    assert_int_equal(f.q.release(nullptr, f.cam), VVS_ERR_INVALID);
}

void test_queue_timeouts_and_busy(void **)
{
    Fixture f;
    vvs_frame fr[kBufs + 1];
    assert_int_equal(f.q.acquire(0, &fr[0], f.cam), VVS_ERR_AGAIN);
    auto t0 = std::chrono::steady_clock::now();
    assert_int_equal(f.q.acquire(20, &fr[0], f.cam), VVS_ERR_TIMEOUT);
    assert_true(std::chrono::steady_clock::now() - t0 >= std::chrono::milliseconds(15));
    /* a completion arriving during the wait is delivered */
    std::thread cam_thread([&f] {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        f.complete(0);
    });
    assert_int_equal(f.q.acquire(2000, &fr[0], f.cam), VVS_OK);
    cam_thread.join();
    f.complete(1);
    f.complete(2);
    assert_int_equal(f.q.acquire(0, &fr[1], f.cam), VVS_OK);
    assert_int_equal(f.q.acquire(0, &fr[2], f.cam), VVS_OK);
    assert_int_equal(f.q.acquire(1000, &fr[3], f.cam), VVS_ERR_BUSY); /* all held */
    check_view(fr[0], 0);
    check_view(fr[2], 2);
    assert_int_equal(f.q.release(&fr[1], f.cam), VVS_OK);
    f.complete(1);
    assert_int_equal(f.q.acquire(0, &fr[1], f.cam), VVS_OK);
}

void test_queue_drops(void **)
{
    Fixture f;
    vvs_frame fr;
    f.bufs[0]->complete(FrameMetadata::FrameError, 10, kStride * kH);
    f.bufs[1]->complete(FrameMetadata::FrameSuccess, 11, kStride * kH / 2); /* short */
    f.bufs[2]->complete(FrameMetadata::FrameSuccess, 12, kStride * kH);
    f.complete(0);
    f.complete(1);
    f.complete(2, true); /* cancelled */
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_AGAIN);
    assert_int_equal(f.cam.requeued.size(), 3); /* all three went back */
    f.bufs[0]->complete(FrameMetadata::FrameSuccess, 13, kStride * kH);
    f.complete(0);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_OK);
    assert_int_equal(fr.sequence, 13);
    assert_int_equal(fr.dropped, 3);
    check_view(fr, 0);
    /* the minimum a view needs is enough: stride * (h - 1) + width */
    f.bufs[1]->complete(FrameMetadata::FrameSuccess, 14, kStride * (kH - 1) + kW);
    f.complete(1);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_OK);
    assert_int_equal(fr.dropped, 0);
}

void test_queue_contract_breaks(void **)
{
    Fixture f;
    vvs_frame fr;
    f.q.ring.push({7, false, f.bufs[0]->fb.get()}); /* an index the port never queued */
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_IO);
    f.q.ring.push({0, false, nullptr}); /* no buffer */
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_IO);
    f.complete(1);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_OK);
    f.complete(1); /* completed again while the caller holds it */
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_IO);
    /* the camera refuses a re-queue */
    f.cam.fail = -EACCES;
    f.bufs[2]->complete(FrameMetadata::FrameError, 0, 0);
    f.complete(2);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_IO);
    assert_int_equal(f.q.count(FrameQueue::Port), 1); /* buffer 2, kept by the port */
}

void test_queue_stop_and_stale(void **)
{
    Fixture f;
    vvs_frame fr, old;
    f.complete(0);
    f.complete(1);
    assert_int_equal(f.q.acquire(0, &old, f.cam), VVS_OK);
    f.q.stopped(); /* Camera::stop(): the ring is emptied, buffers return */
    assert_int_equal(f.q.ring.size(), 0);
    assert_int_equal(f.q.count(FrameQueue::Port), kBufs);
    assert_int_equal(f.q.release(&old, f.cam), VVS_ERR_INVALID);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_BUSY); /* nothing queued */
    for (uint32_t i = 0; i < kBufs; i++)
        f.q.queued(i); /* started again */
    f.complete(0);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_OK);
    assert_int_equal(f.q.release(&old, f.cam), VVS_ERR_INVALID); /* same slot, old stream */
    assert_int_equal(f.q.release(&fr, f.cam), VVS_OK);
}

void test_queue_unplug(void **)
{
    Fixture f;
    vvs_frame fr, held;
    f.complete(0);
    assert_int_equal(f.q.acquire(0, &held, f.cam), VVS_OK);
    std::thread unplug([&f] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        f.q.disconnect(); /* Camera::disconnected, libcamera's thread */
    });
    assert_int_equal(f.q.acquire(-1, &fr, f.cam), VVS_ERR_NODEV);
    unplug.join();
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_ERR_NODEV);
    check_view(held, 0); /* still mapped */
    assert_int_equal(f.q.release(&held, f.cam), VVS_ERR_NODEV);
    f.q.stopped();
    assert_true(f.q.gone());
    /* a re-queue that finds the camera gone */
    Fixture g;
    g.complete(2);
    assert_int_equal(g.q.acquire(0, &fr, g.cam), VVS_OK);
    g.cam.fail = -ENODEV;
    assert_int_equal(g.q.release(&fr, g.cam), VVS_ERR_NODEV);
    assert_true(g.q.gone());
    assert_int_equal(g.q.acquire(0, &fr, g.cam), VVS_ERR_NODEV);
}

void test_queue_yuyv(void **)
{
    Fixture f(VVS_PIXFMT_YUYV); /* 32 pixels of 2 bytes in the same rows */
    vvs_frame fr;
    f.complete(2);
    assert_int_equal(f.q.acquire(0, &fr, f.cam), VVS_OK);
    assert_int_equal(fr.image.pixel_stride, 2);
    assert_int_equal(fr.image.width, kW / 2);
    check_view(fr, 2);
}

void test_errno_map(void **)
{
    assert_int_equal(vvs_lc::err_of(0), VVS_OK);
    assert_int_equal(vvs_lc::err_of(-ENODEV), VVS_ERR_NODEV);
    assert_int_equal(vvs_lc::err_of(-EBUSY), VVS_ERR_BUSY);
    assert_int_equal(vvs_lc::err_of(-ENOMEM), VVS_ERR_CAPACITY);
    assert_int_equal(vvs_lc::err_of(-EINVAL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(vvs_lc::err_of(-ENOENT), VVS_ERR_NOT_FOUND);
    assert_int_equal(vvs_lc::err_of(-EIO), VVS_ERR_IO);
}

/* ---- the whole port, real camera manager, no camera --------------------------- */

void test_port_no_camera(void **)
{
    static vvs_libcamera cam, cam2;
    vvs_capture cap, cap2;
    vvs_frame fr;
    assert_int_equal(vvs_libcamera_capture(&cam, &cap), VVS_OK);
    assert_int_equal(vvs_libcamera_capture(&cam2, &cap2), VVS_OK);
    assert_int_equal(vvs_libcamera_capture(nullptr, &cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_libcamera_capture(&cam, nullptr), VVS_ERR_INVALID);
    assert_string_equal(cap.ops->name, "libcamera");
    /* a clear "no camera", three times over: the manager comes and goes */
    for (int k = 0; k < 3; k++) {
        vvs_capture_format want = {}, got = {};
        want.width = 640;
        want.height = 480;
        assert_int_equal(vvs_capture_open(&cap, nullptr, &want, &got), VVS_ERR_NOT_FOUND);
        assert_int_equal(cam.internal.state, 0);
    }
    assert_int_equal(vvs_capture_open(&cap, "/base/soc/i2c0mux/i2c@1/imx219@10", nullptr, nullptr),
                     VVS_ERR_NOT_FOUND);
    cam.config.keep_log = 1;
    assert_int_equal(vvs_capture_open(&cap, nullptr, nullptr, nullptr), VVS_ERR_NOT_FOUND);
    cam.config.keep_log = 0;
    /* two contexts at once share the manager */
    assert_int_equal(vvs_capture_open(&cap, nullptr, nullptr, nullptr), VVS_ERR_NOT_FOUND);
    assert_int_equal(vvs_capture_open(&cap2, nullptr, nullptr, nullptr), VVS_ERR_NOT_FOUND);
    /* requests refused before the manager is touched */
    vvs_capture_format bad = {};
    bad.pixfmt = VVS_PIXFMT_MJPEG;
    assert_int_equal(vvs_capture_open(&cap, nullptr, &bad, nullptr), VVS_ERR_UNSUPPORTED);
    bad.pixfmt = 42;
    assert_int_equal(vvs_capture_open(&cap, nullptr, &bad, nullptr), VVS_ERR_INVALID);
    bad = {};
    bad.buffers = VVS_LIBCAMERA_MAX_BUFFERS + 1;
    assert_int_equal(vvs_capture_open(&cap, nullptr, &bad, nullptr), VVS_ERR_CAPACITY);
    bad = {};
    bad.rate_num = 30;
    assert_int_equal(vvs_capture_open(&cap, nullptr, &bad, nullptr), VVS_ERR_INVALID);
    /* the state machine of a closed context */
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(vvs_libcamera_ops.open(nullptr, nullptr, nullptr, nullptr), VVS_ERR_INVALID);
}

} // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ring_fifo),
        cmocka_unit_test(test_ring_wait),
        cmocka_unit_test(test_map_plane0),
        cmocka_unit_test(test_queue_deliver_release),
        cmocka_unit_test(test_queue_timeouts_and_busy),
        cmocka_unit_test(test_queue_drops),
        cmocka_unit_test(test_queue_contract_breaks),
        cmocka_unit_test(test_queue_stop_and_stale),
        cmocka_unit_test(test_queue_unplug),
        cmocka_unit_test(test_queue_yuyv),
        cmocka_unit_test(test_errno_map),
        cmocka_unit_test(test_port_no_camera),
    };
    return cmocka_run_group_tests_name("libcamera", tests, nullptr, nullptr);
}

#endif /* VVS_WITH_LIBCAMERA */
