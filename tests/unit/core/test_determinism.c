/* test_determinism.c - the same inputs give bit-identical outputs: pose
 * solve, pose estimate, one- and multi-image calibration, and the chessboard
 * detector on a rendered frame (then a pose from its corners).
 *
 * Each computation hashes (FNV-1a) its status and every output field.  It
 * runs repeatedly, each time after the stack below the caller and the
 * workspaces have been filled with a different pattern (0x00, 0xFF = NaN,
 * ...) and with the workspaces at different addresses and alignments, so
 * a read of uninitialised memory or an address-dependent result changes a
 * hash.  A forked process computes the same hashes again, from its own
 * heap layout, and they must match the parent's. */
#define _POSIX_C_SOURCE 200809L /* fork, pipe */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/wait.h>
#include <cmocka.h>
#include "testutil.h"

#define W 320
#define H 240
#define NV 6
#define ROWS 4
#define COLS 6
#define DIRT (1 << 17) /* bytes of stack dirtied before each computation */

typedef struct ctx {
    unsigned char pattern;
    size_t shift; /* reals the workspaces are moved by */
} ctx;

/* ---- inputs, built once ---- */
static vvs_camera g_cam_brown, g_cam_radial;
static vvs_point g_board[54], g_rig[192], g_views_pts[NV][54];
static vvs_pose g_guess, g_rig_guess;
static vvs_view g_views[NV];
static int32_t g_nrig;
static vvs_pose g_board_pose;
static vvs_target g_target;

/* ---- hashing ---- */
static void fnv(uint64_t *h, const void *p, size_t n)
{
    const unsigned char *c = p;
    size_t k;
    for (k = 0; k < n; k++) {
        *h ^= c[k];
        *h *= 1099511628211u;
    }
}
static void h_real(uint64_t *h, vvs_real x) { fnv(h, &x, sizeof x); }
static void h_int(uint64_t *h, int32_t x) { fnv(h, &x, sizeof x); }
static void h_reals(uint64_t *h, const vvs_real *x, size_t n)
{
    size_t k;
    for (k = 0; k < n; k++)
        h_real(h, x[k]);
}
/* field by field: struct padding is not output */
static void h_pose(uint64_t *h, const vvs_pose *p)
{
    h_reals(h, &p->R.m[0][0], 9);
    h_real(h, p->t.x);
    h_real(h, p->t.y);
    h_real(h, p->t.z);
}
static void h_stats(uint64_t *h, const vvs_err_stats *s)
{
    h_int(h, s->n);
    h_real(h, s->mean_px);
    h_real(h, s->rms_px);
    h_real(h, s->std_px);
    h_real(h, s->max_px);
}
static void h_report(uint64_t *h, const vvs_report *r)
{
    h_int(h, (int32_t)r->termination);
    h_int(h, r->iterations);
    h_int(h, r->n_unknowns);
    h_real(h, r->initial_mean_px);
    h_stats(h, &r->err);
    h_real(h, r->sigma_px);
    h_real(h, r->cond);
    h_reals(h, r->stddev_p, VVS_CAM_MAX_PARAMS);
    h_reals(h, r->stddev_pose, 6);
}
static void h_camera(uint64_t *h, const vvs_camera *c)
{
    h_int(h, (int32_t)c->model);
    h_int(h, c->width);
    h_int(h, c->height);
    h_reals(h, c->p, VVS_CAM_MAX_PARAMS);
}

/* A workspace of n reals filled with the pattern, moved by shift reals. */
static vvs_real *workspace(const ctx *c, size_t n, void **block)
{
    unsigned char *b = malloc((n + c->shift + 1) * sizeof(vvs_real));
    assert_non_null(b);
    memset(b, c->pattern, (n + c->shift + 1) * sizeof(vvs_real));
    *block = b;
    return (vvs_real *)(void *)b + c->shift;
}

/* ---- the computations: status and outputs into the hash ---- */
static vvs_err c_pose_solve(const ctx *c, uint64_t *h)
{
    vvs_pose p = g_guess;
    vvs_report r;
    vvs_err e;
    (void)c;
    memset(&r, c->pattern, sizeof r);
    e = vvs_pose_solve(&g_cam_brown, g_board, 54, NULL, &p, &r);
    h_int(h, e);
    h_pose(h, &p);
    h_report(h, &r);
    return e;
}

static vvs_err c_pose_estimate(const ctx *c, uint64_t *h)
{
    vvs_pose p;
    vvs_report r;
    vvs_real amb;
    vvs_err e;
    memset(&p, c->pattern, sizeof p);
    memset(&r, c->pattern, sizeof r);
    memset(&amb, c->pattern, sizeof amb);
    e = vvs_pose_estimate(&g_cam_brown, g_board, 54, NULL, &p, &amb, &r);
    h_int(h, e);
    h_pose(h, &p);
    h_report(h, &r);
    h_real(h, amb);
    return e;
}

static vvs_err c_calib_single(const ctx *c, uint64_t *h)
{
    vvs_camera cam = g_cam_radial;
    vvs_pose p = g_rig_guess;
    vvs_report r;
    vvs_err e;
    cam.p[VVS_P_PX] *= VVS_R(1.04);
    cam.p[VVS_P_KD] = VVS_R(0.0);
    memset(&r, c->pattern, sizeof r);
    e = vvs_calib_single(&cam, g_rig, g_nrig, NULL, &p, &r);
    h_int(h, e);
    h_camera(h, &cam);
    h_pose(h, &p);
    h_report(h, &r);
    return e;
}

static vvs_err c_calibrate(const ctx *c, uint64_t *h)
{
    vvs_camera cam;
    vvs_pose poses[NV];
    vvs_report r;
    vvs_view_report vr[NV];
    vvs_solve_opts o;
    void *block;
    vvs_real *work = workspace(c, VVS_CALIB_WORK_LEN(NV), &block);
    int32_t v;
    vvs_err e;
    memset(&cam, 0, sizeof cam);
    cam.model = VVS_MODEL_BROWN;
    cam.width = 640;
    cam.height = 480;
    memset(&o, 0, sizeof o);
    o.fix = 1u << VVS_P_K3;
    memset(poses, c->pattern, sizeof poses);
    memset(&r, c->pattern, sizeof r);
    memset(vr, c->pattern, sizeof vr);
    e = vvs_calibrate(&cam, g_views, NV, &o, work, VVS_CALIB_WORK_LEN(NV), poses, &r, vr);
    h_int(h, e);
    h_camera(h, &cam);
    h_report(h, &r);
    for (v = 0; v < NV; v++) {
        h_pose(h, &poses[v]);
        h_stats(h, &vr[v].err);
        h_reals(h, vr[v].stddev_pose, 6);
    }
    free(block);
    return e;
}

static vvs_err c_detect(const ctx *c, uint64_t *h)
{
    static uint8_t img[W * H];
    vvs_render_opts o;
    vvs_image_mut out;
    vvs_image im;
    vvs_camera cam;
    vvs_point pts[ROWS * COLS];
    vvs_chessboard_info info;
    vvs_pose p;
    vvs_report r;
    void *rb, *db;
    vvs_real *rwork = workspace(c, VVS_RENDER_WORK_LEN(W), &rb);
    vvs_real *dwork = workspace(c, VVS_CHESSBOARD_WORK_LEN(W, ROWS, COLS), &db);
    int32_t k;
    vvs_err e;
    vvs_camera_init(&cam, VVS_MODEL_BROWN, W, H, VVS_R(300.0), VVS_R(300.0), VVS_R(161.0), VVS_R(118.0));
    cam.p[VVS_P_K1] = VVS_R(-0.15);
    memset(&o, 0, sizeof o);
    o.noise_sigma = VVS_R(2.0);
    o.blur_sigma = VVS_R(0.7);
    o.offset = VVS_R(30.0);
    o.gain = VVS_R(180.0);
    o.seed = 42;
    memset(img, c->pattern, sizeof img);
    out.data = img;
    out.width = W;
    out.height = H;
    out.stride = W;
    e = vvs_render_target(&g_target, &cam, &g_board_pose, &o, rwork, VVS_RENDER_WORK_LEN(W), &out, NULL, 0);
    h_int(h, e);
    fnv(h, img, sizeof img);
    im.data = img;
    im.width = W;
    im.height = H;
    im.stride = W;
    im.pixel_stride = 1;
    memset(pts, c->pattern, sizeof pts);
    memset(&info, c->pattern, sizeof info);
    if (e == VVS_OK)
        e = vvs_detect_chessboard(&im, sizeof img, &g_target, NULL, dwork,
                                  VVS_CHESSBOARD_WORK_LEN(W, ROWS, COLS), pts, ROWS * COLS, &info);
    h_int(h, e);
    for (k = 0; k < ROWS * COLS; k++) {
        h_real(h, pts[k].obj.x);
        h_real(h, pts[k].obj.y);
        h_real(h, pts[k].obj.z);
        h_real(h, pts[k].img.x);
        h_real(h, pts[k].img.y);
    }
    h_int(h, info.candidates);
    h_int(h, info.largest);
    h_int(h, info.symmetric);
    h_real(h, info.contrast);
    h_real(h, info.min_spacing_px);
    h_real(h, info.max_spacing_px);
    memset(&p, c->pattern, sizeof p);
    memset(&r, c->pattern, sizeof r);
    if (e == VVS_OK)
        e = vvs_pose_estimate(&cam, pts, ROWS * COLS, NULL, &p, NULL, &r);
    h_int(h, e);
    h_pose(h, &p);
    h_report(h, &r);
    free(rb);
    free(db);
    return e;
}

typedef vvs_err (*computation)(const ctx *c, uint64_t *h);
static const computation comps[] = {c_pose_solve, c_pose_estimate, c_calib_single, c_calibrate, c_detect};
static const char *const comp_names[] = {"pose_solve", "pose_estimate", "calib_single", "calibrate",
                                         "detect+estimate"};
#define NCOMP (sizeof comps / sizeof comps[0])

static void dirty_stack(unsigned char pattern)
{
    volatile unsigned char junk[DIRT];
    size_t k;
    for (k = 0; k < sizeof junk; k++)
        junk[k] = pattern;
}

/* Every computation, each right after dirtying the stack its frames use. */
static void run_all(const ctx *c, uint64_t out[NCOMP], vvs_err st[NCOMP])
{
    size_t k;
    for (k = 0; k < NCOMP; k++) {
        out[k] = 14695981039346656037u;
        dirty_stack(c->pattern);
        st[k] = comps[k](c, &out[k]);
    }
}

static int setup(void **state)
{
    vvs_rng rng;
    vvs_vec3 rig[192], cr = {VVS_R(0.06), VVS_R(0.06), VVS_R(0.06)};
    vvs_pose truth;
    vvs_real V[6] = {VVS_R(0.01), VVS_R(-0.01), VVS_R(0.02), VVS_R(0.03), VVS_R(-0.02), VVS_R(0.04)};
    vvs_vec3 c;
    int32_t v;
    (void)state;
    tu_camera(VVS_MODEL_BROWN, &g_cam_brown);
    tu_camera(VVS_MODEL_RADIAL, &g_cam_radial);
    vvs_rng_seed(&rng, 99);
    if (tu_board_view(&g_cam_brown, 0.5, 25.0, 30.0, 10.0, 0.3, &rng, g_board, &truth) != 54)
        return -1;
    g_guess = truth;
    vvs_pose_move_camera(&g_guess, V);
    g_nrig = vvs_synth_rig(VVS_R(0.015), rig, 192);
    vvs_synth_look_at(&cr, VVS_R(0.5), VVS_R(35.0), VVS_R(225.0), VVS_R(5.0), &truth);
    if (vvs_synth_observe(&g_cam_radial, &truth, rig, g_nrig, VVS_R(0.2), &rng, g_rig) != VVS_OK)
        return -1;
    g_rig_guess = truth;
    vvs_pose_move_camera(&g_rig_guess, V);
    for (v = 0; v < NV; v++) {
        if (tu_board_view(&g_cam_brown, 0.4 + 0.03 * v, 15.0 + 5.0 * v, 50.0 * v, 20.0 * v, 0.2, &rng,
                          g_views_pts[v], &truth) != 54)
            return -1;
        g_views[v].pts = g_views_pts[v];
        g_views[v].n = 54;
    }
    memset(&g_target, 0, sizeof g_target);
    g_target.type = VVS_TARGET_CHESSBOARD;
    g_target.rows = ROWS;
    g_target.cols = COLS;
    g_target.spacing = VVS_R(0.03);
    c.x = VVS_R(0.075);
    c.y = VVS_R(0.045);
    c.z = VVS_R(0.0);
    vvs_synth_look_at(&c, VVS_R(0.45), VVS_R(25.0), VVS_R(40.0), VVS_R(15.0), &g_board_pose);
    return 0;
}

static void test_in_process(void **state)
{
    static const ctx variants[] = {{0x00, 0}, {0xFF, 1}, {0xA5, 2}, {0x7F, 3}, {0x00, 0}};
    uint64_t ref[NCOMP], got[NCOMP];
    vvs_err st[NCOMP];
    size_t k, i;
    (void)state;
    run_all(&variants[0], ref, st);
    for (k = 0; k < NCOMP; k++)
        if (st[k] != VVS_OK) /* the hashes must be of real results */
            fail_msg("%s: %s", comp_names[k], vvs_strerror(st[k]));
    for (i = 1; i < sizeof variants / sizeof variants[0]; i++) {
        run_all(&variants[i], got, st);
        for (k = 0; k < NCOMP; k++)
            if (got[k] != ref[k])
                fail_msg("%s differs with stack/workspace pattern 0x%02x shifted %d reals", comp_names[k],
                         (unsigned)variants[i].pattern, (int)variants[i].shift);
    }
}

/* A second process (its own heap, other addresses and patterns) writes its
 * hashes into a pipe; they must be the parent's. */
static void test_across_processes(void **state)
{
    static const ctx mine = {0x5A, 0}, theirs = {0xC3, 5};
    uint64_t ref[NCOMP], child[NCOMP];
    vvs_err st[NCOMP];
    int fd[2], status = 0;
    size_t k, got = 0;
    pid_t pid;
    const char *emu = getenv("VVS_TEST_EMULATED");
    (void)state;
    if (emu && emu[0] == '1') {
        /* qemu-user: a forked guest deadlocks in the emulator's own threads */
        print_message("skipped under emulation (fork)\n");
        skip();
    }
    assert_int_equal(pipe(fd), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        void *skew = malloc(12345); /* a different heap layout */
        uint64_t out[NCOMP];
        size_t off = 0;
        close(fd[0]);
        run_all(&theirs, out, st);
        while (off < sizeof out) {
            ssize_t w = write(fd[1], (const char *)out + off, sizeof out - off);
            if (w <= 0)
                _exit(2);
            off += (size_t)w;
        }
        free(skew);
        _exit(0);
    }
    close(fd[1]);
    while (got < sizeof child) {
        ssize_t r = read(fd[0], (char *)child + got, sizeof child - got);
        if (r <= 0)
            break;
        got += (size_t)r;
    }
    close(fd[0]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_int_equal(got, sizeof child);
    run_all(&mine, ref, st);
    for (k = 0; k < NCOMP; k++) {
        assert_int_equal(st[k], VVS_OK);
        if (ref[k] != child[k])
            fail_msg("%s: hash %016llx here, %016llx in the other process", comp_names[k],
                     (unsigned long long)ref[k], (unsigned long long)child[k]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_in_process),
        cmocka_unit_test(test_across_processes),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
