/* test_config.c - the build configuration of vvs/config.h holds what it
 * says, in whatever configuration the core was built with (`make test`:
 * everything in; `make check-footprint`: the firmware configuration of
 * mk/footprint.mk, FP_CONFIG, built for the host and run):
 * 1. VVS_MODELS: a model built in is accepted and solves a pose at the
 *    truth; a model left out is refused (VVS_ERR_UNSUPPORTED) by
 *    vvs_camera_check, vvs_camera_init, vvs_camera_project and
 *    vvs_pose_solve, outputs untouched.
 * 2. VVS_ROBUST: a robust pose solve runs when built in and is refused
 *    (VVS_ERR_UNSUPPORTED) when left out.
 * 3. VVS_MODELS on the disc path (vvs/disc.h): a model built in solves a
 *    pose from discs at the truth; a model left out is refused by
 *    vvs_disc_project and vvs_pose_solve_discs, outputs untouched. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>
#include "testutil.h"

#if VVS_REAL_IS_FLOAT
#define POSE_TOL 1e-3 /* rad and m: noise-free pose from a perturbed start */
#else
#define POSE_TOL 1e-8
#endif
#define NPT 54

static void board(const vvs_camera *cam, vvs_point pts[NPT], vvs_pose *truth, vvs_pose *start)
{
    vvs_rng rng;
    vvs_rng_seed(&rng, 7);
    assert_int_equal(tu_board_view(cam, 0.5, 20.0, 30.0, 10.0, 0.0, &rng, pts, truth), NPT);
    *start = *truth;
    start->t.x += VVS_R(0.01);
    start->t.z += VVS_R(0.02);
    start->t.y -= VVS_R(0.015);
}

static void test_models(void **state)
{
    int32_t m, built = 0;
    (void)state;
    for (m = 0; m < VVS_MODEL_COUNT; m++) {
        vvs_camera cam, probe;
        vvs_point pts[NPT];
        vvs_pose truth, pose;
        vvs_vec3 X = {VVS_R(0.01), VVS_R(0.02), VVS_R(1.0)};
        vvs_vec2 pix = {VVS_R(-1.0), VVS_R(-2.0)};
        memset(&probe, 0, sizeof probe);
        probe.model = (vvs_model)m;
        probe.width = 640;
        probe.height = 480;
        probe.p[VVS_P_PX] = probe.p[VVS_P_PY] = VVS_R(600.0);
        if (!VVS__MODEL_BUILT(m)) {
            assert_int_equal(vvs_camera_check(&probe), VVS_ERR_UNSUPPORTED);
            cam = probe;
            assert_int_equal(vvs_camera_init(&cam, (vvs_model)m, 640, 480, VVS_R(600.0), VVS_R(600.0),
                                             VVS_R(320.0), VVS_R(240.0)),
                             VVS_ERR_UNSUPPORTED);
            assert_int_equal(vvs_camera_project(&probe, &X, NULL, &pix), VVS_ERR_UNSUPPORTED);
            assert_true(pix.x == VVS_R(-1.0) && pix.y == VVS_R(-2.0));
            tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
            board(&cam, pts, &truth, &pose);
            {
                vvs_pose keep = pose;
                vvs_report rep;
                assert_int_equal(vvs_pose_solve(&probe, pts, NPT, NULL, &pose, &rep), VVS_ERR_UNSUPPORTED);
                assert_memory_equal(&keep, &pose, sizeof pose);
            }
            continue;
        }
        built |= 1 << m;
        assert_int_equal(vvs_camera_check(&probe), VVS_OK);
        tu_camera((vvs_model)m, &cam);
        assert_int_equal(vvs_camera_check(&cam), VVS_OK);
        board(&cam, pts, &truth, &pose);
        assert_int_equal(vvs_pose_solve(&cam, pts, NPT, NULL, &pose, NULL), VVS_OK);
        assert_true(fabs((double)(pose.t.x - truth.t.x)) <= POSE_TOL &&
                    fabs((double)(pose.t.z - truth.t.z)) <= POSE_TOL &&
                    fabs((double)(pose.t.y - truth.t.y)) <= POSE_TOL &&
                    fabs((double)(pose.R.m[0][2] - truth.R.m[0][2])) <= POSE_TOL);
    }
    assert_int_equal(built, VVS_MODELS);
    print_message("VVS_MODELS 0x%02x: built and solved %d of %d models\n", (unsigned)VVS_MODELS,
                  (int)(((built >> 0) & 1) + ((built >> 1) & 1) + ((built >> 2) & 1) + ((built >> 3) & 1) +
                        ((built >> 4) & 1) + ((built >> 5) & 1)),
                  (int)VVS_MODEL_COUNT);
}

static void test_robust(void **state)
{
    vvs_camera cam;
    vvs_point pts[NPT];
    vvs_pose truth, pose, keep;
    vvs_real w[NPT];
    vvs_solve_opts o;
    vvs_err e;
    (void)state;
    tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
    board(&cam, pts, &truth, &pose);
    keep = pose;
    memset(&o, 0, sizeof o);
    o.robust = VVS_ROBUST_TUKEY;
    o.weights = w;
    e = vvs_pose_solve(&cam, pts, NPT, &o, &pose, NULL);
#if VVS_ROBUST
    assert_int_equal(e, VVS_OK);
    assert_true(fabs((double)(pose.t.z - truth.t.z)) <= POSE_TOL);
    (void)keep;
#else
    assert_int_equal(e, VVS_ERR_UNSUPPORTED);
    assert_memory_equal(&keep, &pose, sizeof pose);
#endif
    print_message("VVS_ROBUST %d: robust pose solve %s\n", (int)VVS_ROBUST, e == VVS_OK ? "ran" : "refused");
}

/* The board's points as discs of radius 5 mm, observed at their modelled
 * centroids under cam at the board's truth (a fixed point for the radial
 * models, whose distortion is taken at the observed centroid). */
static void disc_board(const vvs_camera *cam, vvs_disc d[NPT], vvs_pose *truth, vvs_pose *start)
{
    vvs_point pts[NPT];
    int32_t k, i;
    board(cam, pts, truth, start);
    for (k = 0; k < NPT; k++) {
        vvs_ellipse el;
        memset(&d[k], 0, sizeof d[k]);
        d[k].obj = pts[k].obj;
        d[k].radius = VVS_R(0.005);
        d[k].img = pts[k].img;
        for (i = 0; i < 4; i++) {
            assert_int_equal(vvs_disc_project(cam, truth, &d[k], &el, NULL), VVS_OK);
            d[k].img = el.c;
        }
    }
}

static void test_disc_models(void **state)
{
    int32_t m, solved = 0;
    (void)state;
    for (m = 0; m < VVS_MODEL_COUNT; m++) {
        vvs_camera cam;
        vvs_disc d[NPT];
        vvs_pose truth, pose;
        if (!VVS__MODEL_BUILT(m)) {
            vvs_camera probe;
            vvs_ellipse el, keep_el;
            vvs_pose keep;
            tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
            disc_board(&cam, d, &truth, &pose);
            probe = cam;
            probe.model = (vvs_model)m;
            memset(&el, 0x5a, sizeof el);
            keep_el = el;
            keep = pose;
            assert_int_equal(vvs_disc_project(&probe, &truth, &d[0], &el, NULL), VVS_ERR_UNSUPPORTED);
            assert_memory_equal(&keep_el, &el, sizeof el);
            assert_int_equal(vvs_pose_solve_discs(&probe, NULL, 0, d, NPT, NULL, &pose, NULL),
                             VVS_ERR_UNSUPPORTED);
            assert_memory_equal(&keep, &pose, sizeof pose);
            continue;
        }
        tu_camera((vvs_model)m, &cam);
        disc_board(&cam, d, &truth, &pose);
        assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, d, NPT, NULL, &pose, NULL), VVS_OK);
        assert_true(fabs((double)(pose.t.x - truth.t.x)) <= POSE_TOL &&
                    fabs((double)(pose.t.z - truth.t.z)) <= POSE_TOL &&
                    fabs((double)(pose.t.y - truth.t.y)) <= POSE_TOL &&
                    fabs((double)(pose.R.m[0][2] - truth.R.m[0][2])) <= POSE_TOL);
        solved++;
    }
    print_message("VVS_MODELS 0x%02x: pose from discs under %d of %d models\n", (unsigned)VVS_MODELS,
                  (int)solved, (int)VVS_MODEL_COUNT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_models),
        cmocka_unit_test(test_robust),
        cmocka_unit_test(test_disc_models),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
