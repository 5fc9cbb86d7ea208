/* test_source.c - frame sources opened by name (src/host/source.c), the
 * file lists, view collection (src/host/collect.c, src/views.c), image
 * views (src/host/image_views.c), outlier flagging (src/outliers.c) and
 * the --intrinsics start (src/calib_start.c).
 *
 * Every URI kind that works without hardware: synthetic (default and with
 * parameters), files, a bad URI, v4l2 on a node that does not exist, on
 * nodes that are no video device, and the emulated V4L2 device.
 */
#define _XOPEN_SOURCE 700 /* mkdtemp */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vvs/host/imgfile.h"
#include "vvs/host/targetspec.h"
#include "vvs/calib_start.h"
#include "vvs/capture_collect.h"
#include "vvs/host/image_views.h"
#include "vvs/capture_source.h"
#include "vvs/outliers.h"
#include "vvs/views.h"

#define TARGET "chessboard:9x6:0.025"
#define NPTS 54
#define POSE_TOL_MM 2.0 /* pose from intrinsics, 0.5 grey-level noise */

static vvs_source src; /* large: port contexts */
static vvs_pts_set set;
static vvs_point storage[8 * NPTS];
static char dir[512];

static void synth_config(vvs_source_config *c)
{
    vvs_diag d;
    memset(c, 0, sizeof *c);
    assert_int_equal(vvs_targetspec_parse(TARGET, &c->synth.target, &d), VVS_OK);
    assert_int_equal(vvs_camera_init(&c->synth.cam, VVS_MODEL_PERSPECTIVE, 640, 480, VVS_R(600.0),
                                     VVS_R(600.0), VVS_R(320.0), VVS_R(240.0)),
                     VVS_OK);
    c->synth.render.noise_sigma = VVS_R(0.5);
    c->synth.render.seed = 1;
}

static void test_uri_parse(void **state)
{
    vvs_source_kind k;
    const char *arg;
    (void)state;
    assert_int_equal(vvs_source_parse_uri("v4l2:/dev/video3", &k, &arg), VVS_OK);
    assert_int_equal(k, VVS_SOURCE_V4L2);
    assert_string_equal(arg, "/dev/video3");
    assert_int_equal(vvs_source_parse_uri("libcamera:", &k, &arg), VVS_OK);
    assert_int_equal(k, VVS_SOURCE_LIBCAMERA);
    assert_string_equal(arg, "");
    assert_int_equal(vvs_source_parse_uri("files:*.pgm", &k, &arg), VVS_OK);
    assert_int_equal(k, VVS_SOURCE_FILES);
    assert_int_equal(vvs_source_parse_uri("synthetic:", &k, &arg), VVS_OK);
    assert_int_equal(k, VVS_SOURCE_SYNTHETIC);
    assert_int_equal(vvs_source_parse_uri("video0", &k, &arg), VVS_ERR_INVALID);
    assert_int_equal(vvs_source_parse_uri(NULL, &k, &arg), VVS_ERR_INVALID);
}

static void test_bad_uri(void **state)
{
    vvs_diag d;
    (void)state;
    assert_int_equal(vvs_source_open(&src, "camera:0", NULL, &d), VVS_ERR_INVALID);
    assert_non_null(strstr(d.msg, "unknown frame source"));
    assert_int_equal(vvs_source_open(&src, NULL, NULL, &d), VVS_ERR_INVALID);
    assert_int_equal(vvs_source_close(&src), VVS_OK);
}

static void test_v4l2_missing(void **state)
{
    vvs_diag d;
    vvs_source_frame f;
    (void)state;
    assert_int_not_equal(vvs_source_open(&src, "v4l2:/dev/vvs-no-such-node", NULL, &d), VVS_OK);
    assert_non_null(strstr(d.msg, "cannot open v4l2 /dev/vvs-no-such-node"));
    /* closed on error: no frame, close is harmless */
    assert_int_equal(vvs_source_next(&src, 10, &f, &d), VVS_ERR_INVALID);
    assert_int_equal(vvs_source_close(&src), VVS_OK);
}

/* The emulated V4L2 device by URI: its parameters, a stream of flagged
 * frames (drops by cause), unplug (the message names the device), the
 * stop flag, and the reasons an open fails. */
static void test_v4l2_fake(void **state)
{
    static volatile sig_atomic_t stop;
    vvs_source_config c;
    vvs_source_frame f;
    vvs_capture_drops dr;
    vvs_diag d;
    uint32_t k;
    (void)state;
    memset(&c, 0, sizeof c);
    assert_int_equal(vvs_source_open(&src, "v4l2-fake:format=YUYV,size=320x240,fps=15,unplug=3",
                                     &c, &d), VVS_OK);
    assert_non_null(strstr(src.desc, "v4l2-fake /dev/video0: 320x240 YUYV 15/1 fps"));
    for (k = 0; k < 3; k++) {
        assert_int_equal(vvs_source_next(&src, 1000, &f, &d), VVS_OK);
        assert_int_equal(f.sequence, k);
        assert_int_equal(vvs_source_release(&src, &f), VVS_OK);
    }
    assert_int_equal(vvs_source_next(&src, 1000, &f, &d), VVS_ERR_NODEV);
    assert_non_null(strstr(d.msg, "v4l2-fake /dev/video0: device gone"));
    assert_int_equal(vvs_source_close(&src), VVS_OK);
    /* flagged frames: a timeout, and the port's count of them */
    assert_int_equal(vvs_source_open(&src, "v4l2-fake:frames=error", &c, &d), VVS_OK);
    assert_int_equal(vvs_source_next(&src, 200, &f, &d), VVS_ERR_TIMEOUT);
    assert_int_equal(vvs_source_drops(&src, &dr), VVS_OK);
    assert_int_equal(dr.flagged, 200u * 30u / 1000u); /* 30 fps, virtual time */
    assert_int_equal(dr.truncated, 0);
    /* the stop flag: no wait at all */
    assert_int_equal(vvs_source_close(&src), VVS_OK);
    stop = 1;
    c.stop = &stop;
    assert_int_equal(vvs_source_open(&src, "v4l2-fake:frames=short,instant", &c, &d), VVS_OK);
    assert_int_equal(vvs_source_next(&src, -1, &f, &d), VVS_ERR_AGAIN);
    assert_int_equal(vvs_source_close(&src), VVS_OK);
    assert_int_equal(vvs_source_drops(&src, &dr), VVS_ERR_UNSUPPORTED); /* closed */
    c.stop = NULL;
}

static void test_v4l2_fake_failures(void **state)
{
    static const struct {
        const char *uri, *msg;
    } bad[] = {
        {"v4l2-fake:format=RGB3", "bad parameter 'format=RGB3'"},
        {"v4l2-fake:size=640", "bad parameter 'size=640'"},
        {"v4l2-fake:frames=odd", "bad parameter 'frames=odd'"},
        {"v4l2-fake:instant=1", "bad parameter 'instant=1'"},
        {"v4l2-fake:format=NV12,size=640x481",
         "cannot open v4l2-fake /dev/video0: unsupported format/geometry: the driver gives NV12 "
         "at 640x481"},
        {"v4l2-fake:format=YUYV,size=641x480", "YUYV needs an even width"},
        {"v4l2:/tmp", "cannot open v4l2 /tmp: not a video device"},
        {"v4l2:/dev/null", "cannot open v4l2 /dev/null: not a video device"},
    };
    vvs_source_config c;
    vvs_diag d;
    size_t i;
    (void)state;
    memset(&c, 0, sizeof c);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_not_equal(vvs_source_open(&src, bad[i].uri, &c, &d), VVS_OK);
        if (!strstr(d.msg, bad[i].msg))
            fail_msg("%s: '%s', want '%s'", bad[i].uri, d.msg, bad[i].msg);
        assert_int_equal(vvs_source_close(&src), VVS_OK);
    }
#ifdef VVS_WITH_TURBOJPEG
    /* an MJPEG camera choosing 800x600 when 640x480 is asked: it opens, and
     * the source says the size it delivers */
    c.width = 640;
    c.height = 480;
    assert_int_equal(vvs_source_open(&src, "v4l2-fake:format=MJPEG,size=800x600", &c, &d), VVS_OK);
    assert_int_equal(src.width, 800);
    assert_int_equal(src.height, 600);
    assert_non_null(strstr(src.desc, "800x600 MJPEG"));
    assert_int_equal(vvs_source_close(&src), VVS_OK);
#endif
}

static void test_libcamera_no_module(void **state)
{
    vvs_diag d;
    (void)state;
    /* no module next to the test program (and no camera): an error, never a crash */
    assert_int_not_equal(vvs_source_open(&src, "libcamera:", NULL, &d), VVS_OK);
    assert_true(d.msg[0] != '\0');
    vvs_source_close(&src);
}

static void test_synthetic(void **state)
{
    vvs_source_config c;
    vvs_source_frame f;
    vvs_diag d;
    uint32_t k;
    (void)state;
    synth_config(&c);
    assert_int_equal(vvs_source_open(&src, "synthetic:", &c, &d), VVS_OK);
    assert_int_equal(src.kind, VVS_SOURCE_SYNTHETIC);
    assert_int_equal(src.width, 640);
    assert_int_equal(src.height, 480);
    assert_non_null(strstr(src.desc, "synthetic moving target: 640x480"));
    for (k = 0; k < 3; k++) {
        assert_int_equal(vvs_source_next(&src, 1000, &f, &d), VVS_OK);
        assert_int_equal(f.sequence, k);
        assert_int_equal(f.image.width, 640);
        assert_true(f.has_truth);
        assert_true(f.truth.t.z > VVS_R(0.0));
        assert_int_equal(vvs_source_release(&src, &f), VVS_OK);
    }
    assert_int_equal(vvs_source_close(&src), VVS_OK);
    assert_int_equal(vvs_source_close(&src), VVS_OK);
}

static void test_synthetic_params(void **state)
{
    vvs_source_config c;
    vvs_diag d;
    (void)state;
    synth_config(&c);
    assert_int_equal(vvs_source_open(&src, "synthetic:noise=0,blur=0.5,seed=7,speed=2", &c, &d),
                     VVS_OK);
    assert_true(src.scene.render.noise_sigma == VVS_R(0.0));
    assert_int_equal((int)src.scene.render.seed, 7);
    assert_true(src.scene.motion.speed == VVS_R(2.0));
    vvs_source_close(&src);
    assert_int_equal(vvs_source_open(&src, "synthetic:bogus=1", &c, &d), VVS_ERR_INVALID);
    assert_non_null(strstr(d.msg, "bogus"));
    assert_int_equal(vvs_source_open(&src, "synthetic:noise", &c, &d), VVS_ERR_INVALID);
    assert_int_equal(vvs_source_open(&src, "synthetic:blur=100", &c, &d), VVS_ERR_INVALID);
    c.synth.cam.width = 0; /* no frame size */
    assert_int_equal(vvs_source_open(&src, "synthetic:", &c, &d), VVS_ERR_INVALID);
    vvs_source_close(&src);
}

/* Two frames of the synthetic source as dir/frame{0,1}.pgm. */
static void write_frames(void)
{
    vvs_source_config c;
    vvs_source_frame f;
    vvs_diag d;
    int k;
    synth_config(&c);
    assert_int_equal(vvs_source_open(&src, "synthetic:", &c, &d), VVS_OK);
    for (k = 0; k < 2; k++) {
        char path[600];
        assert_int_equal(vvs_source_next(&src, 1000, &f, &d), VVS_OK);
        snprintf(path, sizeof path, "%s/frame%d.pgm", dir, k);
        assert_int_equal(vvs_imgfile_write_pgm(path, &f.image, "test_source", &d), VVS_OK);
        vvs_source_release(&src, &f);
    }
    vvs_source_close(&src);
}

static void test_files(void **state)
{
    char uri[600];
    vvs_source_frame f;
    vvs_diag d;
    (void)state;
    write_frames();
    snprintf(uri, sizeof uri, "files:%s/frame*.pgm", dir);
    assert_int_equal(vvs_source_open(&src, uri, NULL, &d), VVS_OK);
    assert_non_null(strstr(src.desc, "images: 2 files matching"));
    assert_int_equal(vvs_source_next(&src, 0, &f, &d), VVS_OK);
    assert_non_null(strstr(f.path, "frame0.pgm"));
    assert_int_equal(f.image.width, 640);
    assert_false(f.has_truth);
    assert_int_equal(vvs_source_next(&src, 0, &f, &d), VVS_OK);
    assert_non_null(strstr(f.path, "frame1.pgm"));
    assert_int_equal(vvs_source_next(&src, 0, &f, &d), VVS_ERR_NOT_FOUND);
    vvs_source_close(&src);
    snprintf(uri, sizeof uri, "files:%s/none*.pgm", dir);
    assert_int_equal(vvs_source_open(&src, uri, NULL, &d), VVS_ERR_NOT_FOUND);
    assert_non_null(strstr(d.msg, "no file matches"));
}

static void test_file_list(void **state)
{
    vvs_file_list l;
    char pat[600];
    vvs_diag d;
    (void)state;
    memset(&l, 0, sizeof l);
    snprintf(pat, sizeof pat, "%s/frame*.pgm", dir);
    assert_int_equal(vvs_file_list_add(&l, "first"), VVS_OK);
    assert_int_equal(vvs_file_list_glob(&l, pat, &d), VVS_OK);
    assert_int_equal(l.n, 3);
    assert_string_equal(l.paths[0], "first");
    assert_true(strcmp(l.paths[1], l.paths[2]) < 0);
    snprintf(pat, sizeof pat, "%s/none*", dir);
    assert_int_equal(vvs_file_list_glob(&l, pat, &d), VVS_ERR_NOT_FOUND);
    assert_int_equal(l.n, 3);
    assert_int_equal(vvs_file_list_free(&l), VVS_OK);
    assert_int_equal(l.n, 0);
}

static void test_image_views(void **state)
{
    static vvs_image_view_result res[3];
    char p0[600], p1[600];
    char *paths[3];
    vvs_target t;
    int32_t failed;
    vvs_diag d;
    (void)state;
    snprintf(p0, sizeof p0, "%s/frame0.pgm", dir);
    snprintf(p1, sizeof p1, "%s/frame1.pgm", dir);
    paths[0] = p0;
    paths[1] = p1;
    paths[2] = p0;
    assert_int_equal(vvs_targetspec_parse(TARGET, &t, &d), VVS_OK);
    vvs_pts_init(&set, storage, 3 * NPTS);
    assert_int_equal(vvs_image_views_detect(&t, paths, 3, &set, res, &failed, &d), VVS_OK);
    assert_int_equal(set.nviews, 3);
    assert_int_equal(set.width, 640);
    assert_int_equal(res[0].status, VVS_OK);
    assert_int_equal(res[0].n, NPTS);
    assert_string_equal(res[0].name, "frame0.pgm");
    assert_string_not_equal(res[2].name, res[0].name); /* made unique */
    /* an unreadable file: its index */
    paths[1] = (char *)"/nonexistent/x.pgm";
    vvs_pts_init(&set, storage, 3 * NPTS);
    assert_int_not_equal(vvs_image_views_detect(&t, paths, 3, &set, res, &failed, &d), VVS_OK);
    assert_int_equal(failed, 1);
    assert_int_equal(vvs_image_views_detect(&t, paths, 0, &set, res, &failed, &d),
                     VVS_ERR_INVALID);
}

/* Progress callback: stops once *user views are kept; counts its calls. */
static int g_progress_calls;
static int stop_at(void *user, const vvs_pts_set *out, int32_t wanted, uint32_t sequence)
{
    (void)sequence;
    assert_int_equal(out->nviews, g_progress_calls + 1); /* once per kept view, the set filled */
    assert_true(wanted == 4);
    g_progress_calls++;
    return out->nviews >= *(const int32_t *)user;
}

static void test_collect(void **state)
{
    static vvs_pose truth[4];
    vvs_source_config c;
    vvs_collect_opts o;
    vvs_collect_stats st;
    vvs_view views[4];
    vvs_pose start[4];
    int32_t i, failed;
    vvs_diag d;
    (void)state;
    synth_config(&c);
    assert_int_equal(vvs_source_open(&src, "synthetic:", &c, &d), VVS_OK);
    memset(&o, 0, sizeof o);
    o.nviews = 4;
    o.min_move_px = 20.0;
    vvs_pts_init(&set, storage, 4 * NPTS);
    assert_int_equal(vvs_collect_views(&src, &c.synth.target, &o, &set, truth, &st, &d), VVS_OK);
    assert_int_equal(set.nviews, 4);
    assert_int_equal(st.found, 4 + st.duplicates);
    assert_int_equal(strncmp(set.views[0].name, "frame", 5), 0);
    /* the --intrinsics start: poses from the true camera, near the truth */
    for (i = 0; i < 4; i++) {
        views[i].pts = set.pts + set.views[i].first;
        views[i].n = set.views[i].n;
    }
    assert_int_equal(vvs_calib_start_poses(&c.synth.cam, views, 4, NULL, NULL, start, &failed),
                     VVS_OK);
    assert_int_equal(failed, -1);
    for (i = 0; i < 4; i++) {
        vvs_real a, t;
        vvs_pose_distance(&start[i], &truth[i], &a, &t);
        assert_true((double)t * 1e3 < POSE_TOL_MM);
    }
    vvs_source_close(&src);

    /* the progress callback stops the collection after 2 of the 4 views */
    assert_int_equal(vvs_source_open(&src, "synthetic:", &c, &d), VVS_OK);
    {
        int32_t two = 2;
        g_progress_calls = 0;
        o.progress = stop_at;
        o.user = &two;
        vvs_pts_init(&set, storage, 4 * NPTS);
        assert_int_equal(vvs_collect_views(&src, &c.synth.target, &o, &set, NULL, &st, &d), VVS_OK);
        assert_int_equal(set.nviews, 2);
        assert_int_equal(g_progress_calls, 2);
        o.progress = NULL;
        o.user = NULL;
    }
    vvs_source_close(&src);

    /* every frame a near duplicate of the first */
    assert_int_equal(vvs_source_open(&src, "synthetic:", &c, &d), VVS_OK);
    o.min_move_px = 1e9;
    o.max_frames = 6;
    vvs_pts_init(&set, storage, 4 * NPTS);
    assert_int_equal(vvs_collect_views(&src, &c.synth.target, &o, &set, NULL, &st, &d), VVS_OK);
    assert_int_equal(set.nviews, 1);
    assert_int_equal(st.frames, 6);
    assert_int_equal(st.duplicates, 5);
    /* the set must start empty */
    assert_int_equal(vvs_collect_views(&src, &c.synth.target, &o, &set, NULL, &st, &d),
                     VVS_ERR_INVALID);
    vvs_source_close(&src);
}

static void test_calib_start_guess(void **state)
{
    vvs_camera cam;
    vvs_view v = {storage, 0}; /* no points: would fail without the guess */
    vvs_pose g, out;
    int32_t has = 1, failed;
    (void)state;
    memset(&g, 0, sizeof g);
    g.t.z = VVS_R(0.5);
    vvs_camera_init(&cam, VVS_MODEL_PERSPECTIVE, 640, 480, VVS_R(600.0), VVS_R(600.0),
                    VVS_R(320.0), VVS_R(240.0));
    assert_int_equal(vvs_calib_start_poses(&cam, &v, 1, &g, &has, &out, &failed), VVS_OK);
    assert_true(out.t.z == VVS_R(0.5));
    has = 0;
    assert_int_not_equal(vvs_calib_start_poses(&cam, &v, 1, &g, &has, &out, &failed), VVS_OK);
    assert_int_equal(failed, 0);
}

static void test_views_nearest(void **state)
{
    vvs_point a[2], b[4];
    vvs_real m;
    int32_t is_new;
    (void)state;
    memset(a, 0, sizeof a);
    memset(b, 0, sizeof b);
    b[2].img.x = VVS_R(3.0);
    b[2].img.y = VVS_R(4.0);
    b[3].img.x = VVS_R(3.0);
    b[3].img.y = VVS_R(4.0);
    assert_int_equal(vvs_views_mean_move(a, b + 2, 2, &m), VVS_OK);
    assert_true(m == VVS_R(5.0));
    assert_int_equal(vvs_views_nearest(a, 2, b + 2, 1, VVS_R(5.0), &m, &is_new), VVS_OK);
    assert_true(is_new); /* exactly at the threshold: new */
    assert_int_equal(vvs_views_nearest(a, 2, b, 2, VVS_R(1.0), &m, &is_new), VVS_OK);
    assert_true(m == VVS_R(0.0));
    assert_false(is_new);
    assert_int_equal(vvs_views_nearest(a, 2, NULL, 0, VVS_R(1.0), &m, &is_new), VVS_OK);
    assert_true(is_new);
    assert_true(isinf(m));
    assert_int_equal(vvs_views_nearest(a, 0, b, 1, VVS_R(1.0), &m, &is_new), VVS_ERR_INVALID);
}

static void test_outliers(void **state)
{
    const vvs_real rms[5] = {VVS_R(0.3), VVS_R(0.32), VVS_R(2.0), VVS_R(0.31), VVS_R(5.0)};
    const vvs_real tiny[4] = {VVS_R(0.01), VVS_R(0.01), VVS_R(0.01), VVS_R(0.15)};
    int32_t valid[5] = {1, 1, 1, 1, 0};
    int32_t flags[5], count;
    vvs_real work[5];
    vvs_outlier_opts o = {VVS_R(10.0), VVS_R(0.0)};
    (void)state;
    assert_int_equal(vvs_flag_outliers(rms, valid, 5, NULL, work, 5, flags, &count), VVS_OK);
    assert_int_equal(count, 1);
    assert_int_equal(flags[2], 1);
    assert_int_equal(flags[4], 0); /* not valid: never flagged */
    assert_int_equal(vvs_flag_outliers(rms, NULL, 5, NULL, work, 5, flags, &count), VVS_OK);
    assert_int_equal(count, 2);
    assert_int_equal(vvs_flag_outliers(rms, valid, 5, &o, work, 5, flags, &count), VVS_OK);
    assert_int_equal(count, 0); /* ratio 10 */
    /* 15 x the median but under the 0.2 px floor */
    assert_int_equal(vvs_flag_outliers(tiny, NULL, 4, NULL, work, 5, flags, &count), VVS_OK);
    assert_int_equal(count, 0);
    /* fewer than 3 views: no median */
    assert_int_equal(vvs_flag_outliers(rms + 2, NULL, 2, NULL, work, 5, flags, &count), VVS_OK);
    assert_int_equal(count, 0);
    assert_int_equal(vvs_flag_outliers(rms, NULL, 5, NULL, work, 4, flags, &count),
                     VVS_ERR_CAPACITY);
    assert_int_equal(vvs_flag_outliers(NULL, NULL, 5, NULL, work, 5, flags, &count),
                     VVS_ERR_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uri_parse),        cmocka_unit_test(test_bad_uri),
        cmocka_unit_test(test_v4l2_missing),     cmocka_unit_test(test_v4l2_fake),
        cmocka_unit_test(test_v4l2_fake_failures), cmocka_unit_test(test_libcamera_no_module),
        cmocka_unit_test(test_synthetic),        cmocka_unit_test(test_synthetic_params),
        cmocka_unit_test(test_files),            cmocka_unit_test(test_file_list),
        cmocka_unit_test(test_image_views),      cmocka_unit_test(test_collect),
        cmocka_unit_test(test_calib_start_guess), cmocka_unit_test(test_views_nearest),
        cmocka_unit_test(test_outliers),
    };
    const char *bd = getenv("VVS_BUILDDIR");
    int rc;
    char path[600];
    int k;
    snprintf(dir, sizeof dir, "%s/test_source.XXXXXX", bd && bd[0] ? bd : "/tmp");
    if (!mkdtemp(dir))
        return 1;
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    for (k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/frame%d.pgm", dir, k);
        remove(path);
    }
    rmdir(dir);
    return rc;
}
