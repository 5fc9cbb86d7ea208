/* test_paper.c - the experiments of Marchand & Chaumette (2001), section 4.1,
 * on a simulated version of their rig.
 *
 * The rig.  Three orthogonal planes (the inside of a cube corner), 8 x 8
 * points per plane starting one spacing from the shared edges, 192 points,
 * RIG_SPACING apart.  Object frame: origin at the corner, the corner's
 * diagonal along -Z, i.e. the faces rise towards a camera that looks along
 * +Z into the corner (the cube axes are the images of X, Y, Z under the
 * smallest rotation taking (1,1,1)/sqrt(3) to (0,0,-1)).  At the table 2
 * pose the rig fills most of the 730 x 512 image; points falling outside it
 * are dropped, as in the paper (170 of 192 there).
 *
 * The camera.  The paper's radial model (vvs VVS_MODEL_RADIAL) with its
 * final intrinsics px = 557.38, py = 556.93, u0 = 379.10, v0 = 248.84,
 * Kd = -4.96e-7; observations are the exact pixels plus N(0, 0.1^2) noise
 * per coordinate ("a precision of 0.1 pixel").
 *
 * Rotations in tables 2 and 3.  The paper prints R = (Rx, Ry, Rz) in
 * degrees.  We read them as the authors' ViSP vpRxyzVector: R = Rx(a) Ry(b)
 * Rz(c) (fixed-axis x-y-z Euler angles), cMo: Xc = R Xo + T.  With this rig,
 * this reading (rather than a rotation vector in degrees) puts the rig in
 * view at the final pose and reproduces the paper's initial mean errors of
 * table 2 best (see the printed table: same order of magnitude on every
 * row, within 15 % on rows 2-5 and 8), and keeps every initial pose in front
 * of the rig.
 *
 * What is checked.  The reference solution is vvs_calib_single started at
 * the truth; it must lie within TRUTH_SIGMAS reported standard deviations of
 * the truth.  Every row of tables 1-3 - including the rows the paper marks
 * NC - must end VVS_OK / converged at that same solution, every parameter
 * within AGREE_SIGMA_FRAC of its standard deviation.  The iteration counts
 * are printed next to the paper's (they are not asserted; the lead quotes
 * them).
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

#define RIG_SPACING 0.045 /* metres */
#define RIG_PER_FACE 8
#define RIG_POINTS (3 * RIG_PER_FACE * RIG_PER_FACE)
#define NOISE_PX 0.1      /* pixels, per coordinate */
#define NOISE_SEED 2001u
#define TRUTH_SIGMAS 5.0  /* reference solution vs truth, in reported sigmas */
#if VVS_REAL_IS_FLOAT
/* the float solver stops on a relative change of E of 1e-5: rows land
 * ~0.02-0.07 sigma apart (measured) */
#define AGREE_SIGMA_FRAC 0.2 /* every row vs the reference solution, in sigmas */
#else
#define AGREE_SIGMA_FRAC 0.01 /* measured <= 0.0014 */
#endif
#define GAIN_MAX_ITER 2000 /* table 1, lambda = 0.1 needs ~150 */
#define NP 5               /* px py u0 v0 Kd */

static const double D2R = 3.14159265358979323846 / 180.0;

/* ---- small geometry (double) -------------------------------------------------- */
static void mat_mul(double A[3][3], double B[3][3], double C[3][3])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            C[i][j] = 0;
            for (k = 0; k < 3; k++)
                C[i][j] += A[i][k] * B[k][j];
        }
}

static void axis_rot(int axis, double ang, double R[3][3])
{
    double c = cos(ang), s = sin(ang);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    memset(R, 0, 9 * sizeof(double));
    R[axis][axis] = 1;
    R[i][i] = c;
    R[i][j] = -s;
    R[j][i] = s;
    R[j][j] = c;
}

/* R = Rx(a) Ry(b) Rz(c), angles in degrees (ViSP's vpRxyzVector). */
static void rxyz(const double deg[3], double R[3][3])
{
    double X[3][3], Y[3][3], Z[3][3], XY[3][3];
    axis_rot(0, deg[0] * D2R, X);
    axis_rot(1, deg[1] * D2R, Y);
    axis_rot(2, deg[2] * D2R, Z);
    mat_mul(X, Y, XY);
    mat_mul(XY, Z, R);
}

static vvs_pose make_pose(const double T[3], const double Rdeg[3])
{
    double R[3][3];
    vvs_pose P;
    int i, j;
    rxyz(Rdeg, R);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            P.R.m[i][j] = (vvs_real)R[i][j];
    P.t.x = (vvs_real)T[0];
    P.t.y = (vvs_real)T[1];
    P.t.z = (vvs_real)T[2];
    return P;
}

/* The rig (see the header comment). */
static void make_rig(vvs_vec3 *obj)
{
    /* B: rotation about (-1, 1, 0)/sqrt(2) by acos(-1/sqrt(3)), taking
     * (1,1,1)/sqrt(3) to (0,0,-1) */
    const double ax[3] = {-1 / sqrt(2.0), 1 / sqrt(2.0), 0}, th = acos(-1 / sqrt(3.0));
    double B[3][3], c = cos(th), s = sin(th);
    int f, i, j, k, n = 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            B[i][j] = c * (i == j) + (1 - c) * ax[i] * ax[j];
    B[0][1] -= s * ax[2];
    B[0][2] += s * ax[1];
    B[1][0] += s * ax[2];
    B[1][2] -= s * ax[0];
    B[2][0] -= s * ax[1];
    B[2][1] += s * ax[0];
    for (f = 0; f < 3; f++)
        for (i = 1; i <= RIG_PER_FACE; i++)
            for (j = 1; j <= RIG_PER_FACE; j++) {
                double X[3] = {0, 0, 0}, Y[3];
                X[(f + 1) % 3] = i * RIG_SPACING;
                X[(f + 2) % 3] = j * RIG_SPACING;
                for (k = 0; k < 3; k++)
                    Y[k] = B[k][0] * X[0] + B[k][1] * X[1] + B[k][2] * X[2];
                obj[n].x = (vvs_real)Y[0];
                obj[n].y = (vvs_real)Y[1];
                obj[n].z = (vvs_real)Y[2];
                n++;
            }
}

/* Exact observed pixel under the radial model: distortion evaluated at the
 * observed pixel, so |p - c| (1 - Kd |p - c|^2) = |ideal - c|. */
static int observe_radial(const vvs_camera *cam, const vvs_pose *P, const vvs_vec3 *X, double uv[2])
{
    double Xc[3], a, b, rho0, rho, sc, Kd = (double)cam->p[VVS_P_KD];
    int i, it;
    for (i = 0; i < 3; i++)
        Xc[i] = (double)P->R.m[i][0] * (double)X->x + (double)P->R.m[i][1] * (double)X->y +
                (double)P->R.m[i][2] * (double)X->z + (double)(i == 0 ? P->t.x : i == 1 ? P->t.y : P->t.z);
    if (Xc[2] <= 0)
        return 0;
    a = (double)cam->p[VVS_P_PX] * Xc[0] / Xc[2];
    b = (double)cam->p[VVS_P_PY] * Xc[1] / Xc[2];
    rho0 = sqrt(a * a + b * b);
    rho = rho0;
    for (it = 0; it < 60; it++)
        rho -= (rho * (1 - Kd * rho * rho) - rho0) / (1 - 3 * Kd * rho * rho);
    sc = rho0 > 0 ? rho / rho0 : 1;
    uv[0] = (double)cam->p[VVS_P_U0] + a * sc;
    uv[1] = (double)cam->p[VVS_P_V0] + b * sc;
    return 1;
}

/* ---- the simulated experiment --------------------------------------------------- */
static const double TRUE_T[3] = {0.038, 0.039, 1.08};
static const double TRUE_R[3] = {3.42, 21.87, 118.97};

typedef struct experiment {
    vvs_camera truth;
    vvs_pose true_pose;
    vvs_point pts[RIG_POINTS];
    int32_t n;
    vvs_camera ref_cam; /* reference solution: vvs from the truth */
    vvs_pose ref_pose;
    vvs_report ref_rep;
} experiment;

static experiment g_ex;

static void camera_of(const double pxpyu0v0kd[NP], vvs_camera *cam)
{
    int i;
    memset(cam, 0, sizeof *cam);
    cam->model = VVS_MODEL_RADIAL;
    cam->width = 730;
    cam->height = 512;
    for (i = 0; i < NP; i++)
        cam->p[i] = (vvs_real)pxpyu0v0kd[i];
}

/* Both Gaussians of a Box-Muller pair, from uniforms in (0, 1) */
static void gauss2(vvs_rng *s, double *g0, double *g1)
{
    double u[2], r;
    int k;
    for (k = 0; k < 2; k++)
        u[k] = ((double)(vvs_rng_next(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    r = sqrt(-2 * log(u[0]));
    *g0 = r * cos(2 * 3.14159265358979323846 * u[1]);
    *g1 = r * sin(2 * 3.14159265358979323846 * u[1]);
}

static int setup(void **state)
{
    static const double cam_true[NP] = {557.38, 556.93, 379.10, 248.84, -4.96e-7};
    vvs_vec3 obj[RIG_POINTS];
    vvs_rng rng;
    int32_t i;
    vvs_err e;
    (void)state;
    vvs_rng_seed(&rng, NOISE_SEED);
    camera_of(cam_true, &g_ex.truth);
    g_ex.true_pose = make_pose(TRUE_T, TRUE_R);
    make_rig(obj);
    g_ex.n = 0;
    for (i = 0; i < RIG_POINTS; i++) {
        double uv[2], g0, g1;
        if (!observe_radial(&g_ex.truth, &g_ex.true_pose, &obj[i], uv))
            continue;
        if (uv[0] < 0 || uv[1] < 0 || uv[0] > 729 || uv[1] > 511)
            continue;
        gauss2(&rng, &g0, &g1);
        g_ex.pts[g_ex.n].obj = obj[i];
        g_ex.pts[g_ex.n].img.x = (vvs_real)(uv[0] + NOISE_PX * g0);
        g_ex.pts[g_ex.n].img.y = (vvs_real)(uv[1] + NOISE_PX * g1);
        g_ex.n++;
    }
    g_ex.ref_cam = g_ex.truth;
    g_ex.ref_pose = g_ex.true_pose;
    e = vvs_calib_single(&g_ex.ref_cam, g_ex.pts, g_ex.n, NULL, &g_ex.ref_pose, &g_ex.ref_rep);
    print_message("[ paper ] rig: %d of %d points in the 730x512 image; reference solve from the truth: %s, "
                  "%d iterations, mean error %.4f px\n",
                  (int)g_ex.n, RIG_POINTS, vvs_strerror(e), (int)g_ex.ref_rep.iterations,
                  (double)g_ex.ref_rep.err.mean_px);
    return e == VVS_OK ? 0 : -1;
}

/* [tx ty tz rx ry rz] with the rotation vector of R_ref^T R (small). */
static void pose_delta(const vvs_pose *a, const vvs_pose *ref, double d[6])
{
    double M[3][3], c, th, s, k;
    int i, j, l;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            M[i][j] = 0;
            for (l = 0; l < 3; l++)
                M[i][j] += (double)ref->R.m[l][i] * (double)a->R.m[l][j];
        }
    d[0] = (double)a->t.x - (double)ref->t.x;
    d[1] = (double)a->t.y - (double)ref->t.y;
    d[2] = (double)a->t.z - (double)ref->t.z;
    c = 0.5 * (M[0][0] + M[1][1] + M[2][2] - 1);
    c = c > 1 ? 1 : c < -1 ? -1 : c;
    th = acos(c);
    s = sin(th);
    k = s > 1e-12 ? th / (2 * s) : 0.5;
    d[3] = k * (M[2][1] - M[1][2]);
    d[4] = k * (M[0][2] - M[2][0]);
    d[5] = k * (M[1][0] - M[0][1]);
}

/* Largest |a - b| / sigma over the 5 intrinsics and 6 pose parameters (the
 * rotation as the angle vector of the relative rotation, against the
 * largest rotation sigma: a conservative reading). */
static double sigma_distance(const vvs_camera *ca, const vvs_pose *pa, const vvs_camera *cb, const vvs_pose *pb,
                             const vvs_report *rep)
{
    double d[6], worst = 0, srot = 0;
    int i;
    for (i = 0; i < NP; i++) {
        double q = fabs((double)ca->p[i] - (double)cb->p[i]) / (double)rep->stddev_p[i];
        worst = q > worst || q != q ? q : worst;
    }
    pose_delta(pa, pb, d);
    for (i = 3; i < 6; i++)
        srot = (double)rep->stddev_pose[i] > srot ? (double)rep->stddev_pose[i] : srot;
    for (i = 0; i < 3; i++) {
        double q = fabs(d[i]) / (double)rep->stddev_pose[i];
        worst = q > worst || q != q ? q : worst;
    }
    {
        double q = sqrt(d[3] * d[3] + d[4] * d[4] + d[5] * d[5]) / srot;
        worst = q > worst || q != q ? q : worst;
    }
    return worst;
}

/* One row: solve from (cam0, pose0) and check it lands on the reference. */
typedef struct row_result {
    vvs_err err;
    vvs_report rep;
    double dist_sigma;
} row_result;

static row_result run_row(const vvs_camera *cam0, const vvs_pose *pose0, const vvs_solve_opts *opts)
{
    row_result r;
    vvs_camera c = *cam0;
    vvs_pose p = *pose0;
    r.err = vvs_calib_single(&c, g_ex.pts, g_ex.n, opts, &p, &r.rep);
    r.dist_sigma = r.err == VVS_OK ? sigma_distance(&c, &p, &g_ex.ref_cam, &g_ex.ref_pose, &g_ex.ref_rep) : HUGE_VAL;
    return r;
}

static int row_ok(const row_result *r)
{
    return r->err == VVS_OK && r->rep.termination == VVS_TERM_CONVERGED && r->dist_sigma <= AGREE_SIGMA_FRAC;
}

static const double MANUFACTURER[NP] = {600, 600, 365, 256, 0}; /* px py u0 v0 Kd */

/* The reference solution is the truth, to within the noise. */
static void test_reference_near_truth(void **state)
{
    double q;
    (void)state;
    q = sigma_distance(&g_ex.ref_cam, &g_ex.ref_pose, &g_ex.truth, &g_ex.true_pose, &g_ex.ref_rep);
    print_message("[ paper ] reference solution: px %.3f py %.3f u0 %.3f v0 %.3f Kd %.4g (truth 557.38 556.93 "
                  "379.10 248.84 -4.96e-07); sigma px %.3f Kd %.3g; %.2f sigma from the truth (bound %.1f)\n",
                  (double)g_ex.ref_cam.p[0], (double)g_ex.ref_cam.p[1], (double)g_ex.ref_cam.p[2],
                  (double)g_ex.ref_cam.p[3], (double)g_ex.ref_cam.p[4], (double)g_ex.ref_rep.stddev_p[0],
                  (double)g_ex.ref_rep.stddev_p[4], q, TRUTH_SIGMAS);
    assert_true(g_ex.n >= 150);
    assert_true(q <= TRUTH_SIGMAS);
    assert_true((double)g_ex.ref_rep.err.mean_px < 2 * NOISE_PX);
}

/* Table 1: iterations of the paper's fixed-gain law vs lambda.  The paper
 * starts from "the pose of the first image of figure 1", which it does not
 * give; we start from table 2's second row, T = (1, 0.5, 1.5),
 * R = (20, 0, 100).  (From table 3's pose T = (-0.2, 0.2, 1.3),
 * R = (0, 0, 180), the undamped lambda = 1 law drives points behind the
 * camera and vvs reports VVS_ERR_DIVERGED; the other gains converge.) */
static const double T1_T[3] = {1, 0.5, 1.5};
static const double T1_R[3] = {20, 0, 100};
static const double T3_T[3] = {-0.2, 0.2, 1.3};
static const double T3_R[3] = {0, 0, 180};

static void test_table1_gain(void **state)
{
    static const double gains[5] = {0.1, 0.25, 0.5, 0.7, 1.0};
    static const int paper_iters[5] = {161, 63, 25, 20, 13};
    vvs_camera c0;
    vvs_pose p0 = make_pose(T1_T, T1_R);
    int i, bad = 0;
    (void)state;
    camera_of(MANUFACTURER, &c0);
    print_message("[ paper ] table 1 (VVS_STEP_GAIN, manufacturer intrinsics, pose T=(1,0.5,1.5) "
                  "R=(20,0,100)):\n");
    print_message("[ paper ]   gain  paper-iter  vvs-iter  initial-mean-px  final-mean-px  dist/sigma\n");
    for (i = 0; i < 5; i++) {
        vvs_solve_opts o;
        row_result r;
        memset(&o, 0, sizeof o);
        o.step = VVS_STEP_GAIN;
        o.gain = (vvs_real)gains[i];
        o.max_iter = GAIN_MAX_ITER;
        r = run_row(&c0, &p0, &o);
        print_message("[ paper ]   %4.2f  %10d  %8d  %15.2f  %13.4f  %10.4f %s\n", gains[i], paper_iters[i],
                      (int)r.rep.iterations, (double)r.rep.initial_mean_px, (double)r.rep.err.mean_px,
                      r.dist_sigma, row_ok(&r) ? "" : vvs_strerror(r.err));
        bad += !row_ok(&r);
    }
    assert_int_equal(bad, 0);
}

/* Table 2: initial poses, manufacturer intrinsics, adaptive step. */
static void test_table2_poses(void **state)
{
    static const double rows[8][6] = {
        {1, 0.5, 0.5, 20, 0, 100},    {1, 0.5, 1.5, 20, 0, 100},    {1, -1, 1.5, 20, 0, 100},
        {1, -1, 1.5, 20, -20, 80},    {-1, 0, 2, 0, 0, 0},          {1, -1, 0.5, 50, -50, 60},
        {1, -1, 0.5, 50, -50, 30},    {3, 3, 3, 0, 0, 0},
    };
    static const double paper_err[8] = {12129.5, 545.51, 655.57, 707.11, 411.37, 3088.66, 4127.71, 909.97};
    static const int paper_nc[8] = {0, 0, 0, 0, 0, 0, 0, 1};
    vvs_camera c0;
    int i, bad = 0;
    (void)state;
    camera_of(MANUFACTURER, &c0);
    print_message("[ paper ] table 2 (VVS_STEP_LM, manufacturer intrinsics px=py=600 u0=365 v0=256 Kd=0):\n");
    print_message("[ paper ]   Tx    Ty    Tz    Rx   Ry   Rz   paper-init-err  vvs-init-err  paper  "
                  "vvs-iter  final-mean-px  dist/sigma\n");
    for (i = 0; i < 8; i++) {
        vvs_pose p0 = make_pose(rows[i], rows[i] + 3);
        row_result r = run_row(&c0, &p0, NULL);
        print_message("[ paper ]   %4.1f  %4.1f  %4.1f  %3.0f  %3.0f  %3.0f  %14.2f  %12.2f  %5s  %8d  %13.4f  %10.4f %s\n",
                      rows[i][0], rows[i][1], rows[i][2], rows[i][3], rows[i][4], rows[i][5], paper_err[i],
                      (double)r.rep.initial_mean_px, paper_nc[i] ? "NC" : "ok", (int)r.rep.iterations,
                      (double)r.rep.err.mean_px, r.dist_sigma, row_ok(&r) ? "" : vvs_strerror(r.err));
        bad += !row_ok(&r);
    }
    assert_int_equal(bad, 0);
}

/* Table 3: initial intrinsics, pose T=(-0.2,0.2,1.3) R=(0,0,180), adaptive step. */
static void test_table3_intrinsics(void **state)
{
    /* paper's column order: u0 v0 px py Kd */
    static const double rows[7][5] = {
        {365, 256, 600, 600, 0},  {365, 256, 600, 600, -1e-6}, {0, 0, 600, 600, 0},     {0, 0, 600, 600, -1e-6},
        {0, 0, 600, 600, -1e-5},  {0, 0, 1000, 1000, 0},       {5000, 5000, 2500, 2500, 0},
    };
    static const double paper_err[7] = {267.53, 269.84, 564.63, 694.85, 1961.2, 669.36, 6757.3};
    static const int paper_nc[7] = {0, 0, 0, 0, 1, 0, 0};
    vvs_pose p0 = make_pose(T3_T, T3_R);
    int i, bad = 0;
    (void)state;
    print_message("[ paper ] table 3 (VVS_STEP_LM, pose T=(-0.2,0.2,1.3) R=(0,0,180)):\n");
    print_message("[ paper ]     u0    v0    px    py     Kd    paper-init-err  vvs-init-err  paper  vvs-iter  "
                  "final-mean-px  dist/sigma\n");
    for (i = 0; i < 7; i++) {
        const double xi[NP] = {rows[i][2], rows[i][3], rows[i][0], rows[i][1], rows[i][4]};
        vvs_camera c0;
        row_result r;
        camera_of(xi, &c0);
        r = run_row(&c0, &p0, NULL);
        print_message("[ paper ]   %5.0f %5.0f %5.0f %5.0f %7.0e  %14.2f  %12.2f  %5s  %8d  %13.4f  %10.4f %s\n",
                      rows[i][0], rows[i][1], rows[i][2], rows[i][3], rows[i][4], paper_err[i],
                      (double)r.rep.initial_mean_px, paper_nc[i] ? "NC" : "ok", (int)r.rep.iterations,
                      (double)r.rep.err.mean_px, r.dist_sigma, row_ok(&r) ? "" : vvs_strerror(r.err));
        bad += !row_ok(&r);
    }
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_near_truth),
        cmocka_unit_test(test_table1_gain),
        cmocka_unit_test(test_table2_poses),
        cmocka_unit_test(test_table3_intrinsics),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
