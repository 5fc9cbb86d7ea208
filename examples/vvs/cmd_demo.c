/* cmd_demo.c - `vvs demo`: the whole job on built-in synthetic data.
 *
 * 1. Calibration: a 9 x 6 chessboard (25 mm squares) seen in 12 views tilted
 *    10-45 degrees by a 640 x 480 camera with OpenCV-style (brown) distortion,
 *    0.2 px noise, fixed seed; vvs_calibrate recovers intrinsics and poses.
 * 2. Pose: a new view of the board, solved from scratch with the calibrated
 *    camera (vvs_pose_estimate), compared with the true pose.
 * 3. The paper's set-up: its three-plane rig, one image, its radial model.
 *
 * Each recovered value is printed next to the truth; the demo fails (exit 1)
 * if an error exceeds its bound, so `make demo` doubles as a smoke test.
 */
#include "cli.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"

#define DEMO_VIEWS 12

/* Bounds the recovered values must meet (0.2 px noise, either precision):
 * several times the expected standard deviations. */
#define BOUND_FOCAL_REL 0.005  /* |px - px*| / px* */
#define BOUND_CENTRE_PX 3.0    /* |u0 - u0*|, |v0 - v0*| in pixels */
#define BOUND_K1 0.02
#define BOUND_ANGLE_DEG 0.25
#define BOUND_TRANS_MM 2.0
#define BOUND_RMS_PX 0.3

static const char usage[] =
    "usage: vvs demo [--seed S]\n"
    "\n"
    "Calibrate a synthetic camera from 12 views of a chessboard, solve the pose\n"
    "of a new view, and calibrate the paper's radial model from one image of\n"
    "its three-plane rig, printing each recovered value next to the truth.\n"
    "Exit status 1 if a value misses its bound.\n";

static vvs_point g_storage[(DEMO_VIEWS + 1) * SCENE_MAX_OBJ];
static vvs_pts_set g_set;
static vvs_real g_work[VVS_CALIB_WORK_LEN(DEMO_VIEWS)];

static int check(int *ok, int pass)
{
    if (!pass)
        *ok = 0;
    return pass;
}

static void print_params(const vvs_camera *truth, const vvs_camera *est, const vvs_report *rep,
                         uint32_t fix)
{
    int32_t i, np = vvs_model_nparams(est->model);
    printf("  %-6s %16s %16s %12s %12s %8s\n", "param", "truth", "estimate", "error", "std dev",
           "err/std");
    for (i = 0; i < np; i++) {
        double t = (double)truth->p[i], e = (double)est->p[i], s = (double)rep->stddev_p[i];
        printf("  %-6s %16.8g %16.8g %12.3g ", vvs_param_name(est->model, i), t, e, e - t);
        if ((fix >> i) & 1u)
            printf("%12s %8s\n", "fixed", "");
        else if (s > 0.0)
            printf("%12.3g %8.2f\n", s, (e - t) / s);
        else
            printf("%12.3g %8s\n", s, "-");
    }
}

static int pose_report(const char *label, const vvs_pose *truth, const vvs_pose *est, int *ok)
{
    vvs_real ang, dist;
    vvs_real vt[6], ve[6];
    double ang_deg, dist_mm;
    int pass;
    vvs_pose_distance(truth, est, &ang, &dist);
    vvs_pose_to_vec(truth, vt);
    vvs_pose_to_vec(est, ve);
    ang_deg = (double)ang * 180.0 / 3.14159265358979323846;
    dist_mm = (double)dist * 1000.0;
    printf("  %-9s t [m] % .6f % .6f % .6f   r [rad] % .6f % .6f % .6f\n", "truth", (double)vt[0],
           (double)vt[1], (double)vt[2], (double)vt[3], (double)vt[4], (double)vt[5]);
    printf("  %-9s t [m] % .6f % .6f % .6f   r [rad] % .6f % .6f % .6f\n", label, (double)ve[0],
           (double)ve[1], (double)ve[2], (double)ve[3], (double)ve[4], (double)ve[5]);
    pass = check(ok, ang_deg < BOUND_ANGLE_DEG && dist_mm < BOUND_TRANS_MM);
    printf("  error: rotation %.4f deg, translation %.3f mm  [%s: < %.2f deg, < %.1f mm]\n",
           ang_deg, dist_mm, pass ? "ok" : "FAIL", BOUND_ANGLE_DEG, BOUND_TRANS_MM);
    return pass;
}

static int intrinsics_ok(const vvs_camera *truth, const vvs_camera *est, int *ok)
{
    double fe = fabs((double)est->p[VVS_P_PX] - (double)truth->p[VVS_P_PX]) / (double)truth->p[VVS_P_PX];
    double ge = fabs((double)est->p[VVS_P_PY] - (double)truth->p[VVS_P_PY]) / (double)truth->p[VVS_P_PY];
    double ue = fabs((double)est->p[VVS_P_U0] - (double)truth->p[VVS_P_U0]);
    double ve = fabs((double)est->p[VVS_P_V0] - (double)truth->p[VVS_P_V0]);
    int pass = fe < BOUND_FOCAL_REL && ge < BOUND_FOCAL_REL && ue < BOUND_CENTRE_PX &&
               ve < BOUND_CENTRE_PX;
    printf("  focal error %.3f%% / %.3f%%, principal point error %.2f / %.2f px  [%s: < %.1f%%, < %.0f px]\n",
           100.0 * fe, 100.0 * ge, ue, ve, pass ? "ok" : "FAIL", 100.0 * BOUND_FOCAL_REL,
           BOUND_CENTRE_PX);
    return check(ok, pass);
}

static void print_solver(const vvs_report *rep)
{
    printf("  solver: %s after %d iterations, condition %.3g; initial mean error %.2f px\n",
           cli_term_name(rep->termination), (int)rep->iterations, (double)rep->cond,
           (double)rep->initial_mean_px);
    printf("  reprojection: rms %.4f px, max %.4f px, sigma %.4f px (noise 0.2 px)\n",
           (double)rep->err.rms_px, (double)rep->err.max_px, (double)rep->sigma_px);
}

/* 1. multi-view calibration: *cam from the views of scene o (truth *truth,
 * poses poses_true).  0, or the exit status on failure. */
static int demo_calibrate(uint64_t seed, vvs_scene_opts *o, vvs_camera *truth, vvs_camera *cam,
                          vvs_pose *poses_true, int *ok)
{
    vvs_pose poses[DEMO_VIEWS];
    vvs_view views[DEMO_VIEWS];
    vvs_view_report vrep[DEMO_VIEWS];
    vvs_solve_opts opts;
    vvs_report rep;
    vvs_err rc;
    int32_t i;
    memset(o, 0, sizeof *o);
    o->model = VVS_MODEL_BROWN;
    o->fix = 1u << VVS_P_K3; /* brown:k1k2p1p2, the tool's default */
    o->nviews = DEMO_VIEWS;
    o->noise_px = VVS_R(0.2);
    o->seed = seed;
    o->width = 640;
    o->height = 480;
    vvs_scene_truth_camera(o, truth);
    vvs_pts_init(&g_set, g_storage, (int32_t)(sizeof g_storage / sizeof g_storage[0]));
    rc = scene_make(o, truth, &g_set, poses_true, NULL);
    if (rc != VVS_OK) {
        cli_error("demo", "making the synthetic views failed: %s", vvs_strerror(rc));
        return CLI_SOLVE_FAILED;
    }
    printf("vvs demo (%s reals, seed %lu)\n\n", VVS_REAL_IS_FLOAT ? "float" : "double",
           (unsigned long)seed);
    printf("1. Calibration: %d views of a 9x6 chessboard (25 mm), tilts 10-45 deg,\n"
           "   640x480 camera, brown distortion (k1 k2 p1 p2), 0.2 px noise\n",
           (int)DEMO_VIEWS);
    for (i = 0; i < DEMO_VIEWS; i++) {
        views[i].pts = g_set.pts + g_set.views[i].first;
        views[i].n = g_set.views[i].n;
    }
    memset(cam, 0, sizeof *cam);
    cam->model = VVS_MODEL_BROWN;
    cam->width = o->width;
    cam->height = o->height;
    memset(&opts, 0, sizeof opts);
    opts.fix = o->fix;
    rc = vvs_calibrate(cam, views, DEMO_VIEWS, &opts, g_work, sizeof g_work / sizeof g_work[0],
                       poses, &rep, vrep);
    if (rc != VVS_OK) {
        printf("  calibration FAILED: %s\n", vvs_strerror(rc));
        print_solver(&rep);
        return CLI_SOLVE_FAILED;
    }
    print_solver(&rep);
    check(ok, (double)rep.err.rms_px < BOUND_RMS_PX);
    print_params(truth, cam, &rep, opts.fix);
    intrinsics_ok(truth, cam, ok);
    {
        double ke = fabs((double)cam->p[VVS_P_K1] - (double)truth->p[VVS_P_K1]);
        int pass = check(ok, ke < BOUND_K1);
        printf("  k1 error %.4f  [%s: < %.2f]\n", ke, pass ? "ok" : "FAIL", BOUND_K1);
    }
    {
        /* the worst view pose */
        double worst_a = 0.0, worst_t = 0.0;
        for (i = 0; i < DEMO_VIEWS; i++) {
            vvs_real a, t;
            vvs_pose_distance(&poses_true[i], &poses[i], &a, &t);
            if ((double)a > worst_a)
                worst_a = (double)a;
            if ((double)t > worst_t)
                worst_t = (double)t;
        }
        printf("  view poses: worst rotation error %.4f deg, worst translation error %.3f mm\n",
               worst_a * 180.0 / 3.14159265358979323846, worst_t * 1000.0);
    }
    return 0;
}

/* 2. pose of a new view with the calibrated camera.  0 or the exit status. */
static int demo_pose(uint64_t seed, const vvs_scene_opts *o, const vvs_camera *truth,
                     const vvs_camera *cam, vvs_pose *pose_true, int *ok)
{
    static vvs_vec3 obj[SCENE_MAX_OBJ];
    static vvs_point pts[SCENE_MAX_OBJ];
    vvs_pose est;
    vvs_real amb = VVS_R(0.0);
    vvs_report rep;
    vvs_rng rng;
    vvs_err rc;
    int32_t nobj = vvs_scene_target(o, obj, SCENE_MAX_OBJ);
    printf("\n2. Pose: a new view (tilt 30 deg), no initial guess, calibrated camera\n");
    vvs_rng_seed(&rng, seed + 1);
    rc = vvs_scene_view_pose(o, truth, obj, nobj, VVS_R(30.0), VVS_R(200.0), VVS_R(5.0), pose_true);
    if (rc == VVS_OK)
        rc = vvs_synth_observe(truth, pose_true, obj, nobj, VVS_R(0.2), &rng, pts);
    if (rc == VVS_OK)
        rc = vvs_pose_estimate(cam, pts, nobj, NULL, &est, &amb, &rep);
    if (rc != VVS_OK) {
        printf("  pose FAILED: %s\n", vvs_strerror(rc));
        return CLI_SOLVE_FAILED;
    }
    printf("  solver: %s after %d iterations; rms %.4f px; planar ambiguity %.3f\n",
           cli_term_name(rep.termination), (int)rep.iterations, (double)rep.err.rms_px,
           (double)amb);
    pose_report("estimate", pose_true, &est, ok);
    return 0;
}

/* 3. the paper: radial model, one image of the 3-D rig.  0 or the exit
 * status. */
static int demo_paper(uint64_t seed, const vvs_scene_opts *o, int *ok)
{
    vvs_scene_opts r = *o;
    vvs_camera rtruth, rcam;
    vvs_pose rpose_true, rpose;
    vvs_view rview;
    vvs_view_report vrep[DEMO_VIEWS];
    vvs_solve_opts opts;
    vvs_report rep;
    vvs_err rc;
    r.model = VVS_MODEL_RADIAL;
    r.fix = 0;
    r.rig = 1;
    r.nviews = 1;
    r.seed = seed + 2;
    printf("\n3. The paper's set-up: one image of its three-plane rig (192 points),\n"
           "   its radial model (Kd in 1/px^2, at the observed pixel), 0.2 px noise\n");
    vvs_scene_truth_camera(&r, &rtruth);
    vvs_pts_init(&g_set, g_storage, (int32_t)(sizeof g_storage / sizeof g_storage[0]));
    rc = scene_make(&r, &rtruth, &g_set, &rpose_true, NULL);
    if (rc != VVS_OK) {
        cli_error("demo", "making the rig view failed: %s", vvs_strerror(rc));
        return CLI_SOLVE_FAILED;
    }
    rview.pts = g_set.pts;
    rview.n = g_set.views[0].n;
    memset(&rcam, 0, sizeof rcam);
    rcam.model = VVS_MODEL_RADIAL;
    rcam.width = r.width;
    rcam.height = r.height;
    memset(&opts, 0, sizeof opts);
    rc = vvs_calibrate(&rcam, &rview, 1, &opts, g_work, sizeof g_work / sizeof g_work[0], &rpose,
                       &rep, vrep);
    if (rc != VVS_OK) {
        printf("  calibration FAILED: %s\n", vvs_strerror(rc));
        print_solver(&rep);
        return CLI_SOLVE_FAILED;
    }
    print_solver(&rep);
    print_params(&rtruth, &rcam, &rep, 0);
    intrinsics_ok(&rtruth, &rcam, ok);
    pose_report("estimate", &rpose_true, &rpose, ok);
    return 0;
}

typedef struct demo_args {
    const char *seed;
} demo_args;

static const cli_option demo_options[] = {
    {"--seed", NULL, CLI_VALUE, offsetof(demo_args, seed), NULL},
};

int cmd_demo(int argc, char **argv)
{
    vvs_scene_opts o;
    vvs_camera truth, cam;
    vvs_pose poses_true[DEMO_VIEWS + 1];
    demo_args a;
    cli_table tab = CLI_TABLE(demo_options, NULL);
    int ok = 1, p, rc;
    uint64_t seed = 2001;
    memset(&a, 0, sizeof a);
    tab.args = &a;
    p = cli_parse("demo", argc, argv, &tab, 1, NULL, NULL);
    if (p == CLI_PARSE_HELP) {
        fputs(usage, stdout);
        return cli_usage_check("demo", usage, &tab, 1) == 0 ? CLI_OK : CLI_USAGE;
    }
    if (p != CLI_PARSE_OK)
        return CLI_USAGE;
    if (a.seed) {
        long n;
        if (cli_parse_long(a.seed, 0, 2147483647L, &n) != 0) {
            cli_error("demo", "--seed: an integer in [0, 2147483647], got '%s'", a.seed);
            return CLI_USAGE;
        }
        seed = (uint64_t)n;
    }
    if ((rc = demo_calibrate(seed, &o, &truth, &cam, poses_true, &ok)) != 0 ||
        (rc = demo_pose(seed, &o, &truth, &cam, &poses_true[DEMO_VIEWS], &ok)) != 0 ||
        (rc = demo_paper(seed, &o, &ok)) != 0)
        return rc;
    printf("\ndemo: %s\n", ok ? "all recovered values within their bounds"
                               : "FAILED: a recovered value is outside its bound");
    return ok ? CLI_OK : CLI_SOLVE_FAILED;
}
