/* test_fake.c - the fault-injecting fake capture port. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <setjmp.h>
#include <cmocka.h>

#include "vvs/capture_fake.h"
#include "vvs/render.h"
#include "vvs/se3.h"

#define W 160
#define H 120
#define PERIOD_NS 33333333u /* 30 frames per second */

static uint8_t mem[VVS_FAKE_MEM_LEN(W, H, 2, 16, VVS_FAKE_MAX_BUFFERS) + 16];
static vvs_fake cam;
static vvs_capture cap;

static int setup(void **st)
{
    (void)st;
    memset(&cam, 0, sizeof cam);
    memset(mem, 0, sizeof mem);
    cam.config.mem = mem;
    cam.config.mem_len = sizeof mem - 16; /* the last 16 bytes are a canary */
    memset(mem + sizeof mem - 16, 0xA5, 16);
    cap = vvs_fake_capture(&cam);
    return 0;
}

static int teardown(void **st)
{
    size_t i;
    (void)st;
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    for (i = sizeof mem - 16; i < sizeof mem; i++)
        assert_int_equal(mem[i], 0xA5);
    return 0;
}

static vvs_capture_format fmt(int32_t pf, int32_t w, int32_t h)
{
    vvs_capture_format f;
    memset(&f, 0, sizeof f);
    f.pixfmt = pf;
    f.width = w;
    f.height = h;
    return f;
}

static void open_start(const vvs_fake_fault *faults, uint32_t n)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_GREY, W, H);
    cam.config.faults = faults;
    cam.config.nfaults = n;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
}

static void check_pattern(const vvs_frame *fr)
{
    int32_t x, y, ps = fr->image.pixel_stride ? fr->image.pixel_stride : 1;
    assert_int_equal(vvs_image_check(&fr->image, SIZE_MAX), VVS_OK);
    for (y = 0; y < fr->image.height; y++)
        for (x = 0; x < fr->image.width; x++)
            assert_int_equal(fr->image.data[(size_t)y * (size_t)fr->image.stride + (size_t)(x * ps)],
                             vvs_fake_pattern((uint32_t)x, (uint32_t)y, fr->sequence));
}

static void acquire_ok(vvs_frame *fr, int32_t timeout, uint32_t seq)
{
    assert_int_equal(vvs_capture_acquire(&cap, timeout, fr), VVS_OK);
    assert_int_equal(fr->sequence, seq);
}

static void next_ok(int32_t timeout, uint32_t seq)
{
    vvs_frame fr;
    acquire_ok(&fr, timeout, seq);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
}

static void test_defaults(void **st)
{
    static uint8_t big[VVS_FAKE_MEM_LEN(640, 480, 1, 0, 2)];
    vvs_capture_format got;
    vvs_frame fr;
    uint32_t i;
    (void)st;
    cam.config.mem = big;
    cam.config.mem_len = sizeof big;
    assert_int_equal(vvs_capture_open(&cap, NULL, NULL, &got), VVS_OK);
    assert_string_equal(cap.ops->name, "fake");
    assert_int_equal(got.pixfmt, VVS_PIXFMT_GREY);
    assert_int_equal(got.width, 640);
    assert_int_equal(got.height, 480);
    assert_int_equal(got.stride, 640);
    assert_int_equal(got.pixel_stride, 1);
    assert_int_equal(got.buffers, 2);
    assert_int_equal(got.rate_num, 30);
    assert_int_equal(got.rate_den, 1);
    assert_int_equal(got.frame_bytes, 640 * 480);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    for (i = 0; i < 4; i++) {
        acquire_ok(&fr, 0, i); /* never waits: frames are always due */
        assert_true(fr.timestamp_ns == (uint64_t)i * PERIOD_NS);
        assert_int_equal(fr.dropped, 0);
        check_pattern(&fr);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    /* the pattern moves */
    assert_int_not_equal(vvs_fake_pattern(32, 0, 0), vvs_fake_pattern(32, 0, 1));
}

static void test_size_format_rate(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_YUYV, 64, 48), got;
    vvs_frame fr;
    (void)st;
    want.rate_num = 15;
    want.rate_den = 2; /* 7.5 fps */
    want.buffers = 3;
    cam.config.row_pad = 16;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_YUYV);
    assert_int_equal(got.width, 64);
    assert_int_equal(got.stride, 64 * 2 + 16);
    assert_int_equal(got.pixel_stride, 2);
    assert_int_equal(got.buffers, 3);
    assert_int_equal(got.rate_num, 15);
    assert_int_equal(got.rate_den, 2);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    acquire_ok(&fr, 0, 0);
    check_pattern(&fr);
    assert_int_equal(fr.image.data[1], 128); /* chroma between the luma bytes */
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    acquire_ok(&fr, 0, 1);
    assert_true(fr.timestamp_ns == 2000000000u / 15);
    vvs_capture_close(&cap);
    /* a configured size is the only one the fake has: the request is clamped */
    cam.config.width = W;
    cam.config.height = H;
    cam.config.row_pad = 0;
    want = fmt(VVS_PIXFMT_ANY, 1920, 1080);
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, &got), VVS_OK);
    assert_int_equal(got.width, W);
    assert_int_equal(got.height, H);
}

static void test_open_errors(void **st)
{
    static const vvs_fake_fault bad_kind[] = {{0, 99, 0}};
    static vvs_fake_fault many[VVS_FAKE_MAX_FAULTS + 1];
    uint32_t i;
    vvs_capture_format want = fmt(VVS_PIXFMT_NV12, W, H);
    (void)st;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_UNSUPPORTED);
    want = fmt(VVS_PIXFMT_GREY, 4000, 4000); /* more than the memory */
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_CAPACITY);
    want = fmt(VVS_PIXFMT_GREY, 20000, 10);
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_UNSUPPORTED);
    want = fmt(VVS_PIXFMT_GREY, -1, H);
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_INVALID);
    want = fmt(VVS_PIXFMT_GREY, W, H);
    want.buffers = VVS_FAKE_MAX_BUFFERS + 1;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_CAPACITY);
    want.buffers = 0;
    want.rate_den = 1; /* no numerator */
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_INVALID);
    want.rate_den = 0;
    cam.config.faults = bad_kind;
    cam.config.nfaults = 1;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_INVALID);
    cam.config.faults = NULL; /* a count without a script */
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_INVALID);
    for (i = 0; i <= VVS_FAKE_MAX_FAULTS; i++)
        many[i].kind = VVS_FAKE_DROP;
    cam.config.faults = many;
    cam.config.nfaults = VVS_FAKE_MAX_FAULTS + 1;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_CAPACITY);
    cam.config.nfaults = 0;
    cam.config.mem = NULL;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_INVALID);
    cam.config.mem = mem;
    cam.config.open_err = VVS_ERR_NOT_FOUND;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_NOT_FOUND);
    cam.config.open_err = VVS_OK;
    cam.config.start_err = VVS_ERR_BUSY;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_BUSY);
    assert_int_equal(cam.internal.state, 1);
    assert_int_equal(vvs_fake_ops.open(NULL, NULL, NULL, NULL), VVS_ERR_INVALID);
}

static void test_timeouts_and_io(void **st)
{
    static const vvs_fake_fault f[] = {
        {1, VVS_FAKE_TIMEOUT, 2}, {2, VVS_FAKE_IO, 0}, {3, VVS_FAKE_TIMEOUT, 0}};
    vvs_frame fr;
    (void)st;
    open_start(f, 3);
    next_ok(100, 0);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_TIMEOUT);
    assert_int_equal(vvs_capture_acquire(&cap, 50, &fr), VVS_ERR_TIMEOUT);
    assert_true(cam.internal.now_ns == 150u * 1000000u); /* the waits went by */
    acquire_ok(&fr, 100, 1);                             /* the frame was not lost */
    assert_true(fr.timestamp_ns == 150u * 1000000u);     /* late, by the waits */
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
    next_ok(100, 2);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_AGAIN); /* a poll */
    next_ok(0, 3);
}

static void test_stall(void **st)
{
    static const vvs_fake_fault f[] = {{2, VVS_FAKE_STALL, 250}, {4, VVS_FAKE_STALL, 40}};
    vvs_frame fr;
    (void)st;
    open_start(f, 2);
    next_ok(0, 0);
    next_ok(0, 1);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_TIMEOUT);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_AGAIN); /* counts 1 ms */
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_TIMEOUT);
    acquire_ok(&fr, 100, 2); /* 49 ms were left */
    assert_true(fr.timestamp_ns == 2u * PERIOD_NS + 250u * 1000000u);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    acquire_ok(&fr, 0, 3); /* later frames keep the delay */
    assert_true(fr.timestamp_ns == 3u * PERIOD_NS + 250u * 1000000u);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    acquire_ok(&fr, -1, 4); /* an unbounded wait sits the stall out */
    assert_true(fr.timestamp_ns == 4u * PERIOD_NS + 290u * 1000000u);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
}

static void test_bad_frames(void **st)
{
    static const vvs_fake_fault f[] = {
        {1, VVS_FAKE_SHORT_STRIDE, 0}, {2, VVS_FAKE_DROP, 0}, {3, VVS_FAKE_CORRUPT, 0},
        {4, VVS_FAKE_CORRUPT, 0}};
    vvs_frame fr;
    (void)st;
    open_start(f, 4);
    next_ok(0, 0);
    acquire_ok(&fr, 0, 1);
    assert_int_equal(vvs_image_check(&fr.image, SIZE_MAX), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    acquire_ok(&fr, 0, 5); /* 2 lost upstream, 3 and 4 dropped by the port */
    assert_int_equal(fr.dropped, 2);
    check_pattern(&fr);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    acquire_ok(&fr, 0, 6);
    assert_int_equal(fr.dropped, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
}

static void test_unplug(void **st)
{
    static const vvs_fake_fault f[] = {{2, VVS_FAKE_UNPLUG, 0}};
    vvs_frame fr, held;
    (void)st;
    open_start(f, 1);
    acquire_ok(&held, 0, 0);
    next_ok(0, 1);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_acquire(&cap, -1, &fr), VVS_ERR_NODEV);
    check_pattern(&held); /* memory stays readable */
    assert_int_equal(vvs_capture_release(&cap, &held), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* a new session gets a new device */
    cam.config.nfaults = 0;
    open_start(NULL, 0);
    next_ok(0, 0);
}

static void test_buffers_and_states(void **st)
{
    vvs_frame a, b, c;
    (void)st;
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &a), VVS_ERR_INVALID);
    open_start(NULL, 0);
    assert_int_equal(vvs_capture_open(&cap, NULL, NULL, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    acquire_ok(&a, 0, 0);
    acquire_ok(&b, 0, 1);
    assert_ptr_not_equal(a.image.data, b.image.data);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &c), VVS_ERR_BUSY); /* both held */
    check_pattern(&a);
    assert_int_equal(vvs_capture_release(&cap, &a), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &a), VVS_ERR_INVALID);
    acquire_ok(&c, 0, 2);
    check_pattern(&b); /* the held frame was not overwritten */
    assert_int_equal(vvs_capture_acquire(&cap, 0, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_release(&cap, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &b), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &c), VVS_ERR_INVALID); /* stale */
    next_ok(0, 3);
    next_ok(0, 4);
}

typedef struct render_log {
    uint32_t calls;
    uint32_t last_seq;
    vvs_err fail_at_3;
} render_log;

static vvs_err render_flat(void *user, uint32_t seq, uint64_t t_ns, const vvs_image_mut *out)
{
    render_log *log = (render_log *)user;
    int32_t y;
    (void)t_ns;
    log->calls++;
    log->last_seq = seq;
    if (seq == 3 && log->fail_at_3)
        return log->fail_at_3;
    for (y = 0; y < out->height; y++)
        memset(out->data + (size_t)y * (size_t)out->stride, (int)(seq * 10u), (size_t)out->width);
    return VVS_OK;
}

static void test_render_hook(void **st)
{
    render_log log = {0, 0, VVS_ERR_IO};
    vvs_capture_format want = fmt(VVS_PIXFMT_YUYV, W, H);
    vvs_frame fr;
    uint32_t i;
    (void)st;
    cam.config.render = render_flat;
    cam.config.render_user = &log;
    assert_int_equal(vvs_capture_open(&cap, NULL, &want, NULL), VVS_ERR_UNSUPPORTED);
    open_start(NULL, 0);
    for (i = 0; i < 3; i++) {
        acquire_ok(&fr, 0, i);
        assert_int_equal(fr.image.data[W * H - 1], i * 10u);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_IO);
    assert_int_equal(log.calls, 4);
}

/* The renderer behind the hook: a chessboard moving 5 mm per frame along
 * x, with its truth; the fake delivers exactly what the renderer draws. */
typedef struct moving_board {
    vvs_target target;
    vvs_camera cam;
    vvs_real work[VVS_RENDER_WORK_LEN(W)];
} moving_board;

static void board_pose(uint32_t seq, vvs_pose *cMo)
{
    const vvs_real v[6] = {VVS_R(-0.05) + VVS_R(0.005) * (vvs_real)seq, VVS_R(-0.035), VVS_R(0.5),
                           VVS_R(0.05), VVS_R(-0.1), VVS_R(0.02)};
    vvs_pose_from_vec(v, cMo);
}

static vvs_err render_board(void *user, uint32_t seq, uint64_t t_ns, const vvs_image_mut *out)
{
    moving_board *b = (moving_board *)user;
    vvs_image_mut o = *out;
    vvs_pose cMo;
    (void)t_ns;
    board_pose(seq, &cMo);
    return vvs_render_target(&b->target, &b->cam, &cMo, NULL, b->work, sizeof b->work / sizeof b->work[0],
                             &o, NULL, 0);
}

static void test_renderer_source(void **st)
{
    static moving_board board;
    static uint8_t direct[W * H];
    vvs_image_mut d = {direct, W, H, W};
    vvs_pose cMo;
    vvs_frame fr;
    uint32_t i;
    (void)st;
    board.target.type = VVS_TARGET_CHESSBOARD;
    board.target.rows = 4;
    board.target.cols = 5;
    board.target.spacing = VVS_R(0.02);
    assert_int_equal(vvs_camera_init(&board.cam, VVS_MODEL_PERSPECTIVE, W, H, VVS_R(200.0), VVS_R(200.0),
                                     VVS_R(80.0), VVS_R(60.0)), VVS_OK);
    cam.config.render = render_board;
    cam.config.render_user = &board;
    open_start(NULL, 0);
    for (i = 0; i < 3; i++) {
        acquire_ok(&fr, 0, i);
        board_pose(i, &cMo);
        assert_int_equal(vvs_render_target(&board.target, &board.cam, &cMo, NULL, board.work, sizeof board.work / sizeof board.work[0],
                                           &d, NULL, 0),
                         VVS_OK);
        assert_memory_equal(fr.image.data, direct, W * H);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    /* the board moves: consecutive frames differ */
    acquire_ok(&fr, 0, 3);
    assert_memory_not_equal(fr.image.data, direct, W * H);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
        T(test_defaults),
        T(test_size_format_rate),
        T(test_open_errors),
        T(test_timeouts_and_io),
        T(test_stall),
        T(test_bad_frames),
        T(test_unplug),
        T(test_buffers_and_states),
        T(test_render_hook),
        T(test_renderer_source),
#undef T
    };
    return cmocka_run_group_tests_name("fake", tests, NULL, NULL);
}
