/* test_montecarlo.c - are the reported standard deviations right?
 *
 * The same problem is solved for MC_DRAWS independent draws of Gaussian
 * pixel noise (sigma NOISE_PX per coordinate, fixed seeds).  For every
 * estimated parameter the empirical standard deviation over the draws must
 * match the sigma the solver reports, sqrt(mean of reported sigma^2), to
 * within SIGMA_RATIO_TOL (20 %).  With MC_DRAWS = 300 the sampling error of
 * an empirical standard deviation is 1/sqrt(2 * 300) = 4 %, so a 20 % miss is
 * five standard errors.  Problems:
 *   1. pose with known intrinsics (brown camera, planar board):
 *      vvs_report.stddev_pose, [tx ty tz rx ry rz] (metres, rotation vector);
 *   2. one-view calibration on a three-plane rig (paper's radial model):
 *      vvs_report.stddev_p and stddev_pose;
 *   3. multi-view calibration (brown k1 k2 p1 p2, 5 views of a board):
 *      vvs_report.stddev_p and every vvs_view_report.stddev_pose.
 * The rotation vector of each estimate is computed here from R (not with
 * vvs's se3), and the data are generated here from camera.h's formulas.
 * Both precisions: the float solver stops within ~1e-4 relative of the
 * minimum, far inside the noise spread of these problems.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "vvs.h"
#include "vvs/synth.h"

#define MC_DRAWS 300          /* noise draws per problem */
#define SIGMA_RATIO_TOL 0.20  /* |empirical / reported - 1| */
#define NOISE_PX 0.3          /* pixels, per coordinate */
#define MC_NV 5               /* views of the multi-view problem */
#define MC_MAXPTS 256

#define NPOSE 6

/* ---- data generation (camera.h's formulas) ------------------------------- */
static void pose_apply(const vvs_pose *P, const vvs_vec3 *X, double out[3])
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = (double)P->R.m[i][0] * (double)X->x + (double)P->R.m[i][1] * (double)X->y +
                 (double)P->R.m[i][2] * (double)X->z + (double)(i == 0 ? P->t.x : i == 1 ? P->t.y : P->t.z);
}

/* Exact observed pixel of camera-frame point Xc: closed form for
 * PERSPECTIVE/BROWN; for RADIAL the pixel whose distortion, evaluated at
 * itself, maps it onto the ideal one: rho (1 - Kd rho^2) = rho_ideal. */
static int observe_exact(const vvs_camera *cam, const double Xc[3], double uv[2])
{
    const double px = (double)cam->p[0], py = (double)cam->p[1], u0 = (double)cam->p[2],
                 v0 = (double)cam->p[3];
    double x, y;
    if (Xc[2] <= 0)
        return 0;
    x = Xc[0] / Xc[2];
    y = Xc[1] / Xc[2];
    if (cam->model == VVS_MODEL_BROWN) {
        const double k1 = (double)cam->p[4], k2 = (double)cam->p[5], p1 = (double)cam->p[6],
                     p2 = (double)cam->p[7], k3 = (double)cam->p[8];
        const double r2 = x * x + y * y, k = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
        uv[0] = u0 + px * (x * k + 2 * p1 * x * y + p2 * (r2 + 2 * x * x));
        uv[1] = v0 + py * (y * k + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
    } else if (cam->model == VVS_MODEL_RADIAL) {
        const double Kd = (double)cam->p[4], a = px * x, b = py * y, rho0 = sqrt(a * a + b * b);
        double rho = rho0, s;
        int it;
        for (it = 0; it < 60; it++)
            rho -= (rho * (1 - Kd * rho * rho) - rho0) / (1 - 3 * Kd * rho * rho);
        s = rho0 > 0 ? rho / rho0 : 1;
        uv[0] = u0 + a * s;
        uv[1] = v0 + b * s;
    } else {
        uv[0] = u0 + px * x;
        uv[1] = v0 + py * y;
    }
    return 1;
}

/* Noise-free observations of the points that fall inside the image. */
static int32_t view_points(const vvs_camera *cam, const vvs_pose *P, const vvs_vec3 *obj, int32_t n,
                           vvs_point *pts, double (*exact)[2])
{
    int32_t i, m = 0;
    for (i = 0; i < n; i++) {
        double Xc[3], uv[2];
        pose_apply(P, &obj[i], Xc);
        if (!observe_exact(cam, Xc, uv))
            continue;
        if (uv[0] < 0 || uv[1] < 0 || uv[0] > cam->width - 1 || uv[1] > cam->height - 1)
            continue;
        pts[m].obj = obj[i];
        exact[m][0] = uv[0];
        exact[m][1] = uv[1];
        m++;
    }
    return m;
}

static void add_noise(vvs_point *pts, const double (*exact)[2], int32_t n, vvs_rng *rng)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        pts[i].img.x = (vvs_real)(exact[i][0] + NOISE_PX * (double)vvs_rng_gauss(rng));
        pts[i].img.y = (vvs_real)(exact[i][1] + NOISE_PX * (double)vvs_rng_gauss(rng));
    }
}

/* [tx ty tz rx ry rz] of a pose, the rotation vector computed here. */
static void pose_vec(const vvs_pose *P, const double ref_r[3], double v[6])
{
    double R[3][3], c, th, s, w[3], k;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[i][j] = (double)P->R.m[i][j];
    v[0] = (double)P->t.x;
    v[1] = (double)P->t.y;
    v[2] = (double)P->t.z;
    c = 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1);
    c = c > 1 ? 1 : c < -1 ? -1 : c;
    th = acos(c);
    s = sin(th);
    w[0] = R[2][1] - R[1][2];
    w[1] = R[0][2] - R[2][0];
    w[2] = R[1][0] - R[0][1];
    k = s > 1e-12 ? th / (2 * s) : 0.5;
    for (i = 0; i < 3; i++)
        v[3 + i] = k * w[i];
    (void)ref_r; /* the problems keep the angle well below pi: no wrap */
}

/* ---- statistics ------------------------------------------------------------ */
typedef struct acc {
    double sum, sum2, rep2; /* of the estimate, its square, the reported sigma^2 */
    int n;
} acc;

static void acc_add(acc *a, double x, double sigma)
{
    a->sum += x;
    a->sum2 += x * x;
    a->rep2 += sigma * sigma;
    a->n++;
}

/* empirical sd / reported sd */
static double acc_ratio(const acc *a, double *emp, double *rep)
{
    double m = a->sum / a->n;
    *emp = sqrt((a->sum2 - a->n * m * m) / (a->n - 1));
    *rep = sqrt(a->rep2 / a->n);
    return *rep > 0 ? *emp / *rep : HUGE_VAL;
}

static const char *POSE_NAMES[NPOSE] = {"tx", "ty", "tz", "rx", "ry", "rz"};

/* Prints one ratio and returns 1 when it is out of bounds. */
static int check_ratio(const char *problem, const char *name, const acc *a, double *worst)
{
    double emp, rep, q = acc_ratio(a, &emp, &rep);
    int bad = !(fabs(q - 1) <= SIGMA_RATIO_TOL);
    if (fabs(q - 1) > *worst || q != q)
        *worst = fabs(q - 1);
    print_message("  %-10s %-6s empirical %.4e reported %.4e ratio %.3f%s\n", problem, name, emp, rep, q,
                  bad ? "  <-- out of bounds" : "");
    return bad;
}

/* ---- 1. pose with known intrinsics ------------------------------------------ */
static void test_mc_pose(void **state)
{
    vvs_camera cam;
    vvs_vec3 obj[MC_MAXPTS];
    vvs_point pts[MC_MAXPTS];
    double exact[MC_MAXPTS][2];
    vvs_pose truth;
    vvs_vec3 centre;
    vvs_rng rng;
    acc a[NPOSE];
    int32_t n, nb, d, k, bad = 0, fails = 0;
    double worst = 0, tv[6];
    (void)state;
    memset(a, 0, sizeof a);
    assert_int_equal(vvs_camera_init(&cam, VVS_MODEL_BROWN, 640, 480, VVS_R(800.0), VVS_R(805.0),
                                     VVS_R(322.0), VVS_R(236.0)), VVS_OK);
    cam.p[VVS_P_K1] = VVS_R(-0.2);
    cam.p[VVS_P_K2] = VVS_R(0.05);
    cam.p[VVS_P_P1] = VVS_R(0.001);
    nb = vvs_synth_board(8, 10, VVS_R(0.025), obj, MC_MAXPTS);
    centre.x = VVS_R(0.1125);
    centre.y = VVS_R(0.0875);
    centre.z = VVS_R(0.0);
    vvs_synth_look_at(&centre, VVS_R(0.45), VVS_R(25.0), VVS_R(40.0), VVS_R(20.0), &truth);
    n = view_points(&cam, &truth, obj, nb, pts, exact);
    assert_true(n >= 60);
    pose_vec(&truth, NULL, tv);
    vvs_rng_seed(&rng, 0x5EED0001u);
    for (d = 0; d < MC_DRAWS; d++) {
        vvs_pose est = truth;
        vvs_report rep;
        double v[6];
        add_noise(pts, (const double(*)[2])exact, n, &rng);
        if (vvs_pose_solve(&cam, pts, n, NULL, &est, &rep) != VVS_OK) {
            fails++;
            continue;
        }
        pose_vec(&est, tv + 3, v);
        for (k = 0; k < NPOSE; k++)
            acc_add(&a[k], v[k], (double)rep.stddev_pose[k]);
    }
    assert_int_equal(fails, 0);
    print_message("[ montecarlo ] pose, brown camera, %d board points, %d draws, noise %.2f px\n", (int)n,
                  MC_DRAWS, NOISE_PX);
    for (k = 0; k < NPOSE; k++)
        bad += check_ratio("pose", POSE_NAMES[k], &a[k], &worst);
    print_message("[ montecarlo ] pose: worst |ratio - 1| = %.3f (bound %.2f)\n", worst, SIGMA_RATIO_TOL);
    assert_int_equal(bad, 0);
}

/* ---- 2. one-view calibration, three-plane rig, radial model ----------------- */
static void test_mc_calib_single(void **state)
{
    vvs_camera cam;
    vvs_vec3 obj[MC_MAXPTS];
    vvs_point pts[MC_MAXPTS];
    double exact[MC_MAXPTS][2];
    vvs_pose truth;
    vvs_vec3 centre;
    vvs_rng rng;
    acc a[NPOSE + VVS_CAM_MAX_PARAMS];
    int32_t n, nr, d, k, np, bad = 0, fails = 0;
    double worst = 0, tv[6];
    (void)state;
    memset(a, 0, sizeof a);
    assert_int_equal(vvs_camera_init(&cam, VVS_MODEL_RADIAL, 730, 512, VVS_R(557.38), VVS_R(556.93),
                                     VVS_R(379.10), VVS_R(248.84)), VVS_OK);
    cam.p[VVS_P_KD] = VVS_R(-4.96e-7);
    np = vvs_model_nparams(cam.model);
    nr = vvs_synth_rig(VVS_R(0.03), obj, MC_MAXPTS);
    centre.x = centre.y = centre.z = VVS_R(0.12);
    /* look into the corner along its diagonal (camera on the +X+Y+Z side) */
    vvs_synth_look_at(&centre, VVS_R(0.6), VVS_R(125.26), VVS_R(45.0), VVS_R(10.0), &truth);
    n = view_points(&cam, &truth, obj, nr, pts, exact);
    assert_true(n >= 150);
    pose_vec(&truth, NULL, tv);
    vvs_rng_seed(&rng, 0x5EED0002u);
    for (d = 0; d < MC_DRAWS; d++) {
        vvs_pose est = truth;
        vvs_camera c = cam;
        vvs_report rep;
        double v[6];
        add_noise(pts, (const double(*)[2])exact, n, &rng);
        if (vvs_calib_single(&c, pts, n, NULL, &est, &rep) != VVS_OK) {
            fails++;
            continue;
        }
        pose_vec(&est, tv + 3, v);
        for (k = 0; k < NPOSE; k++)
            acc_add(&a[k], v[k], (double)rep.stddev_pose[k]);
        for (k = 0; k < np; k++)
            acc_add(&a[NPOSE + k], (double)c.p[k], (double)rep.stddev_p[k]);
    }
    assert_int_equal(fails, 0);
    print_message("[ montecarlo ] one-view calibration, radial model, %d rig points, %d draws\n", (int)n,
                  MC_DRAWS);
    for (k = 0; k < np; k++)
        bad += check_ratio("calib1", vvs_param_name(cam.model, k), &a[NPOSE + k], &worst);
    for (k = 0; k < NPOSE; k++)
        bad += check_ratio("calib1", POSE_NAMES[k], &a[k], &worst);
    print_message("[ montecarlo ] one-view calibration: worst |ratio - 1| = %.3f (bound %.2f)\n", worst,
                  SIGMA_RATIO_TOL);
    assert_int_equal(bad, 0);
}

/* ---- 3. multi-view calibration ------------------------------------------------ */
static vvs_real g_work[VVS_CALIB_WORK_LEN(MC_NV)];

static void test_mc_calib_multi(void **state)
{
    static vvs_point pts[MC_NV][MC_MAXPTS];
    static double exact[MC_NV][MC_MAXPTS][2];
    vvs_camera cam;
    vvs_vec3 obj[MC_MAXPTS], centre;
    vvs_pose truth[MC_NV];
    vvs_view views[MC_NV];
    vvs_rng rng;
    static acc a[MC_NV * NPOSE + VVS_CAM_MAX_PARAMS];
    const uint32_t fix = 1u << VVS_P_K3;
    int32_t nb, d, k, v, np, bad = 0, fails = 0;
    double worst = 0;
    char name[32];
    (void)state;
    memset(a, 0, sizeof a);
    assert_int_equal(vvs_camera_init(&cam, VVS_MODEL_BROWN, 640, 480, VVS_R(800.0), VVS_R(805.0),
                                     VVS_R(322.0), VVS_R(236.0)), VVS_OK);
    cam.p[VVS_P_K1] = VVS_R(-0.2);
    cam.p[VVS_P_K2] = VVS_R(0.05);
    cam.p[VVS_P_P1] = VVS_R(0.001);
    cam.p[VVS_P_P2] = VVS_R(-0.0005);
    np = vvs_model_nparams(cam.model);
    nb = vvs_synth_board(8, 10, VVS_R(0.025), obj, MC_MAXPTS);
    centre.x = VVS_R(0.1125);
    centre.y = VVS_R(0.0875);
    centre.z = VVS_R(0.0);
    for (v = 0; v < MC_NV; v++) {
        vvs_synth_look_at(&centre, (vvs_real)(0.4 + 0.03 * v), VVS_R(35.0), (vvs_real)(72.0 * v + 10.0), (vvs_real)(15.0 * v - 30.0), &truth[v]);
        views[v].pts = pts[v];
        views[v].n = view_points(&cam, &truth[v], obj, nb, pts[v], exact[v]);
        assert_true(views[v].n >= 50);
    }
    vvs_rng_seed(&rng, 0x5EED0003u);
    for (d = 0; d < MC_DRAWS; d++) {
        vvs_pose est[MC_NV];
        vvs_camera c = cam;
        vvs_report rep;
        vvs_view_report vrep[MC_NV];
        vvs_solve_opts opts;
        memset(&opts, 0, sizeof opts);
        opts.fix = fix;
        for (v = 0; v < MC_NV; v++) {
            est[v] = truth[v];
            add_noise(pts[v], (const double(*)[2])exact[v], views[v].n, &rng);
        }
        if (vvs_calib_solve(&c, views, MC_NV, &opts, g_work, VVS_CALIB_WORK_LEN(MC_NV), est, &rep, vrep) !=
            VVS_OK) {
            fails++;
            continue;
        }
        for (v = 0; v < MC_NV; v++) {
            double pv[6];
            pose_vec(&est[v], NULL, pv);
            for (k = 0; k < NPOSE; k++)
                acc_add(&a[v * NPOSE + k], pv[k], (double)vrep[v].stddev_pose[k]);
        }
        for (k = 0; k < np; k++)
            acc_add(&a[MC_NV * NPOSE + k], (double)c.p[k], (double)rep.stddev_p[k]);
        if (rep.stddev_p[VVS_P_K3] != VVS_R(0.0)) /* solve.h: 0 if fixed */
            fails++;
    }
    assert_int_equal(fails, 0);
    print_message("[ montecarlo ] %d-view calibration, brown k1 k2 p1 p2, %d draws\n", MC_NV, MC_DRAWS);
    for (k = 0; k < np; k++)
        if (!(fix & (1u << k)))
            bad += check_ratio("calibN", vvs_param_name(cam.model, k), &a[MC_NV * NPOSE + k], &worst);
    for (v = 0; v < MC_NV; v++)
        for (k = 0; k < NPOSE; k++) {
            snprintf(name, sizeof name, "v%d.%s", (int)v, POSE_NAMES[k]);
            bad += check_ratio("calibN", name, &a[v * NPOSE + k], &worst);
        }
    print_message("[ montecarlo ] %d-view calibration: worst |ratio - 1| = %.3f (bound %.2f)\n", MC_NV, worst,
                  SIGMA_RATIO_TOL);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mc_pose),
        cmocka_unit_test(test_mc_calib_single),
        cmocka_unit_test(test_mc_calib_multi),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
