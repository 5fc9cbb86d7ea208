/* test_v4l2_fake.c - the emulated V4L2 device (vvs/capture_v4l2_fake.h) used
 * from outside the port's own tests: frames a program draws itself (a test
 * callback, a chessboard from vvs_render_target) streamed through the real
 * V4L2 port, two fake devices open at once, a failing renderer, the API's
 * argument checks.
 */
#define _POSIX_C_SOURCE 200809L /* struct timespec in <linux/videodev2.h> */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <setjmp.h>
#include <linux/videodev2.h>
#include <cmocka.h>

#include "testutil.h"
#include "vvs/capture_v4l2.h"
#include "vvs/capture_v4l2_fake.h"
#include "vvs/detect.h"
#include "vvs/render.h"

#define CORNER_PX 0.1 /* detected chessboard corner vs truth, pixels */
#define W 640
#define H 480
#define ROWS 6
#define COLS 9

/* What the test's renderer saw: the calls, the last sequence and time. */
typedef struct drawer {
    uint32_t salt;     /* makes two devices' pictures differ */
    uint32_t calls;
    uint32_t fail_seq; /* this sequence fails (0 = none) */
    uint64_t ts_ns[16];
} drawer;

static uint8_t drawn(uint32_t x, uint32_t y, uint32_t seq, uint32_t salt)
{
    return (uint8_t)((x * 7u + y * 3u + seq * 11u + salt) & 0xffu);
}

static vvs_err draw(void *user, uint32_t seq, uint64_t ts, const vvs_image_mut *out)
{
    drawer *d = user;
    int32_t x, y;
    d->calls++;
    if (seq < 16)
        d->ts_ns[seq] = ts;
    if (d->fail_seq && seq == d->fail_seq)
        return VVS_ERR_IO;
    for (y = 0; y < out->height; y++)
        for (x = 0; x < out->width; x++)
            out->data[(size_t)y * (size_t)out->stride + (size_t)x] =
                drawn((uint32_t)x, (uint32_t)y, seq, d->salt);
    return VVS_OK;
}

static void check_drawn(const vvs_frame *fr, uint32_t salt)
{
    int32_t x, y, ps = fr->image.pixel_stride ? fr->image.pixel_stride : 1;
    assert_int_equal(vvs_image_check(&fr->image, SIZE_MAX), VVS_OK);
    for (y = 0; y < fr->image.height; y++)
        for (x = 0; x < fr->image.width; x++) {
            uint8_t v = fr->image.data[(size_t)y * (size_t)fr->image.stride + (size_t)(x * ps)];
            if (v != drawn((uint32_t)x, (uint32_t)y, fr->sequence, salt))
                fail_msg("pixel (%d,%d) of frame %u is %u", (int)x, (int)y,
                         (unsigned)fr->sequence, v);
        }
}

/* A port instance talking to fake device f. */
static vvs_capture attach(vvs_v4l2 *cam, vvs_v4l2_fake *f)
{
    memset(cam, 0, sizeof *cam);
    cam->config.sys = &vvs_v4l2_sys_fake;
    cam->config.sys_user = f;
    return vvs_v4l2_capture(cam);
}

/* The port closed and nothing left behind. */
static void check_clean(vvs_v4l2_fake *f)
{
    assert_int_equal(f->stats.violations, 0);
    assert_int_equal(f->stats.live_maps, 0);
    assert_int_equal(f->stats.opens, f->stats.closes);
    assert_int_equal(vvs_v4l2_fake_deinit(f), VVS_OK);
}

/* The caller's frames, YUYV with padded rows: pixels, sequence, and the
 * capture time the fake handed the renderer (V4L2 carries microseconds). */
static void test_callback_frames(void **st)
{
    static vvs_v4l2_fake f;
    static vvs_v4l2 cam;
    drawer d;
    vvs_capture cap = attach(&cam, &f);
    vvs_capture_format want, got;
    vvs_frame fr, held;
    uint32_t i;
    (void)st;
    memset(&f, 0, sizeof f);
    memset(&d, 0, sizeof d);
    f.config.formats[0] = V4L2_PIX_FMT_YUYV;
    f.config.nformats = 1;
    f.config.sizes[0][0] = 320;
    f.config.sizes[0][1] = 240;
    f.config.nsizes = 1;
    f.config.bpl_align = 256;
    f.config.fps = 15;
    f.config.render = draw;
    f.config.render_user = &d;
    assert_int_equal(vvs_v4l2_fake_init(&f), VVS_OK);
    memset(&want, 0, sizeof want);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_YUYV);
    assert_int_equal(got.width, 320);
    assert_int_equal(got.stride, 768);
    assert_int_equal(got.rate_num, 15);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, -1, &held), VVS_OK);
    for (i = 1; i < 6; i++) {
        assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
        assert_int_equal(fr.sequence, i);
        assert_int_equal(fr.dropped, 0);
        assert_true(fr.timestamp_ns == d.ts_ns[i] / 1000u * 1000u);
        assert_true(d.ts_ns[i] == (uint64_t)(i + 1) * (1000000000u / 15));
        check_drawn(&fr, 0);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    check_drawn(&held, 0); /* a held buffer is never drawn over */
    assert_int_equal(held.sequence, 0);
    assert_int_equal(d.calls, 6);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(f.stats.render_errors, 0);
    check_clean(&f);
}

/* The renderer fails on one frame: that buffer is flagged, the port drops it. */
static void test_render_failure(void **st)
{
    static vvs_v4l2_fake f;
    static vvs_v4l2 cam;
    drawer d;
    vvs_capture cap = attach(&cam, &f);
    vvs_frame fr;
    (void)st;
    memset(&f, 0, sizeof f);
    memset(&d, 0, sizeof d);
    d.fail_seq = 1;
    f.config.render = draw;
    f.config.render_user = &d;
    assert_int_equal(vvs_v4l2_fake_init(&f), VVS_OK);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 2);
    assert_int_equal(fr.dropped, 1);
    check_drawn(&fr, 0);
    assert_int_equal(f.stats.render_errors, 1);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    check_clean(&f);
}

/* Two devices at once, each with its own node, format, clock and picture. */
static void test_two_devices(void **st)
{
    static vvs_v4l2_fake a, b;
    static vvs_v4l2 cam_a, cam_b, cam_x;
    drawer da, db;
    vvs_capture ca = attach(&cam_a, &a), cb = attach(&cam_b, &b), cx = attach(&cam_x, &a);
    vvs_capture_format got_a, got_b;
    vvs_frame fa, fb;
    uint32_t i, q = 0;
    (void)st;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    memset(&da, 0, sizeof da);
    memset(&db, 0, sizeof db);
    da.salt = 0;
    db.salt = 100;
    a.config.render = draw;
    a.config.render_user = &da;
    b.config.path = "/dev/video1";
    b.config.mplane = 1;
    b.config.formats[0] = V4L2_PIX_FMT_NV12M;
    b.config.nformats = 1;
    b.config.data_offset = 64;
    b.config.fps = 15;
    b.config.render = draw;
    b.config.render_user = &db;
    assert_int_equal(vvs_v4l2_fake_init(&a), VVS_OK);
    assert_int_equal(vvs_v4l2_fake_init(&b), VVS_OK);
    assert_int_equal(vvs_capture_open(&ca, "/dev/video0", NULL, &got_a), VVS_OK);
    assert_int_equal(vvs_capture_open(&cb, "/dev/video1", NULL, &got_b), VVS_OK);
    assert_int_equal(vvs_capture_open(&cx, "/dev/video1", NULL, NULL), VVS_ERR_NOT_FOUND);
    assert_int_equal(got_a.pixfmt, VVS_PIXFMT_GREY);
    assert_int_equal(got_b.pixfmt, VVS_PIXFMT_NV12);
    assert_int_equal(cam_b.internal.num_planes, 2);
    assert_int_equal(vvs_capture_start(&ca), VVS_OK);
    assert_int_equal(vvs_capture_start(&cb), VVS_OK);
    for (i = 0; i < 4; i++) {
        assert_int_equal(vvs_capture_acquire(&ca, 1000, &fa), VVS_OK);
        assert_int_equal(vvs_capture_acquire(&cb, 1000, &fb), VVS_OK);
        assert_int_equal(fa.sequence, i);
        assert_int_equal(fb.sequence, i);
        assert_true(fa.timestamp_ns == (uint64_t)(i + 1) * (1000000000u / 30) / 1000u * 1000u);
        assert_true(fb.timestamp_ns == (uint64_t)(i + 1) * (1000000000u / 15) / 1000u * 1000u);
        check_drawn(&fa, 0);
        check_drawn(&fb, 100);
        assert_int_equal(vvs_capture_release(&ca, &fa), VVS_OK);
        assert_int_equal(vvs_capture_release(&cb, &fb), VVS_OK);
    }
    assert_true(a.internal.now_ns < b.internal.now_ns); /* separate clocks */
    assert_int_equal(vvs_v4l2_fake_queued(&b, &q), VVS_OK);
    assert_int_equal(q, VVS_V4L2_DEFAULT_BUFFERS);
    assert_int_equal(a.stats.opens, 1); /* the other node is not its own: ENOENT */
    assert_int_equal(b.stats.opens, 1);
    assert_int_equal(b.stats.chroma_maps, 0);
    assert_int_equal(vvs_capture_close(&ca), VVS_OK);
    assert_int_equal(b.stats.closes, 0); /* closing one leaves the other */
    assert_int_equal(vvs_capture_close(&cb), VVS_OK);
    check_clean(&a);
    check_clean(&b);
}

/* ---- a synthetic chessboard through the V4L2 code path ---------------- */

typedef struct scene {
    vvs_target t;
    vvs_camera cam;
    vvs_pose cMo;
    vvs_render_opts opts;
    vvs_point truth[ROWS * COLS];
} scene;

static vvs_real g_rwork[VVS_RENDER_WORK_LEN(W)];
static vvs_real g_dwork[VVS_CHESSBOARD_WORK_LEN(W, ROWS, COLS)];
static uint8_t g_direct[W * H];

static vvs_err draw_board(void *user, uint32_t seq, uint64_t ts, const vvs_image_mut *out)
{
    scene *s = user;
    vvs_image_mut im = *out;
    (void)ts;
    s->opts.seed = seq; /* fresh noise per frame */
    return vvs_render_target(&s->t, &s->cam, &s->cMo, &s->opts, g_rwork, VVS_RENDER_WORK_LEN(W),
                             &im, s->truth, ROWS * COLS);
}

static void board_scene(scene *s)
{
    memset(s, 0, sizeof *s);
    s->t.type = VVS_TARGET_CHESSBOARD;
    s->t.rows = ROWS;
    s->t.cols = COLS;
    s->t.spacing = VVS_R(0.025);
    tu_camera(VVS_MODEL_PERSPECTIVE, &s->cam);
    s->cMo.R.m[0][0] = s->cMo.R.m[1][1] = s->cMo.R.m[2][2] = VVS_R(1.0); /* frontal */
    s->cMo.t.x = -(vvs_real)(COLS - 1) * s->t.spacing / 2;
    s->cMo.t.y = -(vvs_real)(ROWS - 1) * s->t.spacing / 2;
    s->cMo.t.z = VVS_R(0.6);
    s->opts.noise_sigma = VVS_R(1.0);
    s->opts.offset = VVS_R(30.0);
    s->opts.background = VVS_R(0.35);
}

/* The frame the port delivers is the renderer's, byte for byte, and the
 * detector finds the board in it at the rendered truth. */
static void test_synthetic_target(void **st)
{
    static vvs_v4l2_fake f;
    static vvs_v4l2 cam;
    static scene s;
    static vvs_point pts[ROWS * COLS];
    vvs_capture cap = attach(&cam, &f);
    vvs_capture_format want, got;
    vvs_chessboard_info info;
    vvs_image_mut direct;
    vvs_frame fr;
    int32_t k, y;
    uint32_t i;
    (void)st;
    board_scene(&s);
    memset(&f, 0, sizeof f);
    f.config.render = draw_board;
    f.config.render_user = &s;
    f.config.bpl_align = 64;
    assert_int_equal(vvs_v4l2_fake_init(&f), VVS_OK);
    memset(&want, 0, sizeof want);
    want.pixfmt = VVS_PIXFMT_GREY;
    want.width = W;
    want.height = H;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    for (i = 0; i < 2; i++) {
        assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
        assert_int_equal(fr.sequence, i);
        direct.data = g_direct;
        direct.width = W;
        direct.height = H;
        direct.stride = W;
        assert_int_equal(draw_board(&s, i, 0, &direct), VVS_OK);
        for (y = 0; y < H; y++)
            if (memcmp(fr.image.data + (size_t)y * (size_t)fr.image.stride,
                       g_direct + (size_t)y * W, W) != 0)
                fail_msg("row %d of frame %u differs from the direct render", (int)y, (unsigned)i);
        assert_int_equal(vvs_detect_chessboard(&fr.image, SIZE_MAX, &s.t, NULL, g_dwork,
                                               sizeof g_dwork / sizeof g_dwork[0], pts,
                                               ROWS * COLS, &info),
                         VVS_OK);
        for (k = 0; k < ROWS * COLS; k++) {
            double du = (double)(pts[k].img.x - s.truth[k].img.x);
            double dv = (double)(pts[k].img.y - s.truth[k].img.y);
            if (du * du + dv * dv > CORNER_PX * CORNER_PX)
                fail_msg("corner %d of frame %u is %g px off", (int)k, (unsigned)i,
                         du * du + dv * dv);
        }
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    check_clean(&f);
}

/* Arguments, and a device used before init. */
static void test_api(void **st)
{
    static vvs_v4l2_fake f;
    static vvs_v4l2 cam;
    vvs_capture cap = attach(&cam, &f);
    uint8_t px[4];
    vvs_image_mut im;
    uint32_t u, plane;
    size_t off;
    (void)st;
    memset(&f, 0, sizeof f);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_NOT_FOUND);
    assert_int_equal(vvs_v4l2_fake_init(NULL), VVS_ERR_INVALID);
    f.config.nformats = VVS_V4L2_FAKE_MAX_FORMATS + 1;
    assert_int_equal(vvs_v4l2_fake_init(&f), VVS_ERR_INVALID);
    f.config.nformats = 0;
    f.config.nfaults = 1; /* without the array */
    assert_int_equal(vvs_v4l2_fake_init(&f), VVS_ERR_INVALID);
    f.config.nfaults = 0;
    assert_int_equal(vvs_v4l2_fake_init(&f), VVS_OK);
    assert_string_equal(f.config.path, "/dev/video0");
    assert_int_equal(f.config.nformats, 1);
    assert_int_equal(f.config.formats[0], V4L2_PIX_FMT_GREY);
    assert_int_equal(vvs_v4l2_fake_queued(NULL, &u), VVS_ERR_INVALID);
    assert_int_equal(vvs_v4l2_fake_queued(&f, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_v4l2_fake_find_map(&f, px, &u, &plane, &off), VVS_ERR_NOT_FOUND);
    assert_int_equal(vvs_v4l2_fake_find_map(&f, NULL, &u, &plane, &off), VVS_ERR_INVALID);
    assert_int_equal(vvs_v4l2_fake_interrupt_polls(NULL, 1, 0), VVS_ERR_INVALID);
    assert_int_equal(vvs_v4l2_fake_deinit(NULL), VVS_ERR_INVALID);
    im.data = px;
    im.width = 2;
    im.height = 2;
    im.stride = 2;
    assert_int_equal(vvs_v4l2_fake_pattern(NULL, 1, 0, &im), VVS_OK);
    assert_int_equal(px[3], (1 + 2 + 3) & 0xff); /* x + 2 y + 3 sequence */
    im.stride = 1;
    assert_int_equal(vvs_v4l2_fake_pattern(NULL, 1, 0, &im), VVS_ERR_INVALID);
    assert_int_equal(vvs_v4l2_fake_pattern(NULL, 1, 0, NULL), VVS_ERR_INVALID);
    check_clean(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_callback_frames),
        cmocka_unit_test(test_render_failure),
        cmocka_unit_test(test_two_devices),
        cmocka_unit_test(test_synthetic_target),
        cmocka_unit_test(test_api),
    };
    return cmocka_run_group_tests_name("v4l2_fake", tests, NULL, NULL);
}
