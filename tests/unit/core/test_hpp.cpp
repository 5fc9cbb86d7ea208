/* test_hpp.cpp - the Eigen view of include/vvs.hpp.
 *
 * Every wrapper must give bit-for-bit the result of the C call it wraps on
 * the same data (it only converts), keep the guess and report the C status
 * on failure, and reject mismatched sizes with VVS_ERR_INVALID.  The
 * conversions round-trip; project() agrees with camera.h's formulas.
 */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized" /* GCC 12 false positives in Eigen 3.4 */
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "vvs.hpp"
#include "vvs/synth.h"

extern "C" {
#include <cmocka.h> /* after the C++ headers: cmocka defines fail() */
}

namespace {

#if VVS_REAL_IS_FLOAT
constexpr double ROUNDTRIP_TOL = 1e-6; /* double -> vvs_real -> double, relative */
constexpr double PROJ_TOL = 1e-3;      /* pixels */
#else
constexpr double ROUNDTRIP_TOL = 1e-15;
constexpr double PROJ_TOL = 1e-9;
#endif
constexpr double NOISE_PX = 0.2;
constexpr int NV = 4;

/* A board seen from a look-at pose, as Eigen lists (and as the C points). */
struct Data {
    vvs::Points3 obj;
    vvs::Points2 img;
    std::vector<vvs_point> pts;
    vvs_pose truth;
};

Data board_view(const vvs_camera &cam, double dist, double tilt, double az, double roll, uint64_t seed) {
    vvs_vec3 b[64];
    const int32_t n = vvs_synth_board(6, 8, 0.03, b, 64);
    vvs_vec3 centre;
    centre.x = (vvs_real)0.105;
    centre.y = (vvs_real)0.075;
    centre.z = (vvs_real)0.0;
    Data d;
    vvs_synth_look_at(&centre, dist, tilt, az, roll, &d.truth);
    vvs_rng rng;
    vvs_rng_seed(&rng, seed);
    d.pts.resize((size_t)n);
    assert_int_equal(vvs_synth_observe(&cam, &d.truth, b, n, NOISE_PX, &rng, d.pts.data()), VVS_OK);
    for (const vvs_point &p : d.pts) {
        d.obj.push_back(vvs::toEigen(p.obj));
        d.img.push_back(vvs::toEigen(p.img));
    }
    return d;
}

vvs_camera brown_cam() {
    Eigen::VectorXd dist(5);
    dist << -0.2, 0.05, 0.001, -0.0005, 0.0;
    return vvs::makeCamera(VVS_MODEL_BROWN, 800, 805, 322, 236, 640, 480, dist);
}

bool same_pose(const Eigen::Isometry3d &T, const vvs_pose &p) {
    const Eigen::Isometry3d Q = vvs::toIsometry(p);
    return T.matrix() == Q.matrix();
}

bool same_report(const vvs_report &a, const vvs_report &b) {
    return a.termination == b.termination && a.iterations == b.iterations && a.n_unknowns == b.n_unknowns &&
           a.err.rms_px == b.err.rms_px && a.sigma_px == b.sigma_px &&
           std::memcmp(a.stddev_p, b.stddev_p, sizeof a.stddev_p) == 0 &&
           std::memcmp(a.stddev_pose, b.stddev_pose, sizeof a.stddev_pose) == 0;
}

Eigen::Isometry3d perturbed(const vvs_pose &p, double dt, double drot) {
    Eigen::Isometry3d T = vvs::toIsometry(p);
    T.linear() = Eigen::AngleAxisd(drot, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * T.linear();
    T.translation() += Eigen::Vector3d(dt, -dt, 0.5 * dt);
    return T;
}

/* ---- conversions ------------------------------------------------------------ */
void test_conversions(void **state) {
    (void)state;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
    const vvs_pose p = vvs::toPose(T);
    /* layout: R row-major, t in metres */
    assert_true(std::fabs((double)p.R.m[0][1] - T.linear()(0, 1)) <= ROUNDTRIP_TOL);
    assert_true(std::fabs((double)p.t.z - 1.5) <= ROUNDTRIP_TOL * 1.5);
    const Eigen::Isometry3d T2 = vvs::toIsometry(p);
    assert_true((T2.matrix() - T.matrix()).cwiseAbs().maxCoeff() <= ROUNDTRIP_TOL * 2);
    /* the pose acts like vvs_pose_apply */
    const Eigen::Vector3d X(0.3, 0.2, -0.1);
    vvs_vec3 Xc;
    const vvs_vec3 Xo = vvs::toVvs(X);
    vvs_pose_apply(&p, &Xo, &Xc);
    assert_true((vvs::toEigen(Xc) - T * X).norm() <= 10 * ROUNDTRIP_TOL);

    const vvs_camera c = brown_cam();
    assert_int_equal(vvs_camera_check(&c), VVS_OK);
    assert_int_equal(c.width, 640);
    const Eigen::Matrix3d K = vvs::cameraMatrix(c);
    assert_true(K(0, 0) == 800 && K(1, 1) == 805 && K(0, 2) == 322 && K(1, 2) == 236 && K(2, 2) == 1 && K(0, 1) == 0);
    const Eigen::VectorXd d = vvs::distortion(c);
    assert_int_equal((int)d.size(), 5);
    assert_true(std::fabs(d[0] + 0.2) <= ROUNDTRIP_TOL && std::fabs(d[3] + 0.0005) <= ROUNDTRIP_TOL);
    const vvs_camera r = vvs::makeCamera(VVS_MODEL_RADIAL, 557.38, 556.93, 379.1, 248.84, 730, 512,
                                         Eigen::VectorXd::Constant(3, -4.96e-7)); /* extra terms ignored */
    assert_int_equal((int)vvs::distortion(r).size(), 1);
    assert_true(r.p[VVS_P_G1] == (vvs_real)0);
    assert_int_equal((int)vvs::distortion(vvs::makeCamera(VVS_MODEL_PERSPECTIVE, 1, 1, 0, 0)).size(), 0);
}

void test_make_points(void **state) {
    (void)state;
    vvs::Points3 o = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)};
    vvs::Points2 i2;
    i2.push_back(Eigen::Vector2d(7, 8));
    std::vector<vvs_point> pts;
    assert_false(vvs::makePoints(o, i2, pts)); /* sizes differ */
    assert_true(pts.empty());
    i2.push_back(Eigen::Vector2d(9, 10));
    assert_true(vvs::makePoints(o, i2, pts));
    assert_int_equal((int)pts.size(), 2);
    assert_true(pts[1].obj.z == (vvs_real)6 && pts[1].img.x == (vvs_real)9);
    Eigen::Matrix<double, 3, Eigen::Dynamic> O(3, 2);
    Eigen::Matrix<double, 2, Eigen::Dynamic> I(2, 2);
    O << 1, 4, 2, 5, 3, 6;
    I << 7, 9, 8, 10;
    std::vector<vvs_point> q;
    assert_true(vvs::makePoints(O, I, q));
    assert_memory_equal(q.data(), pts.data(), 2 * sizeof(vvs_point));
    Eigen::Matrix<double, 2, Eigen::Dynamic> I1(2, 1);
    I1 << 0, 0;
    assert_false(vvs::makePoints(O, I1, q));
}

/* ---- pose ----------------------------------------------------------------------- */
void test_solve_pose(void **state) {
    (void)state;
    const vvs_camera cam = brown_cam();
    const Data d = board_view(cam, 0.5, 25, 30, 10, 11);
    const Eigen::Isometry3d guess = perturbed(d.truth, 0.02, 0.05);

    const vvs::PoseResult r = vvs::solvePose(cam, d.obj, d.img, guess);
    assert_true(r.ok());
    assert_int_equal(r.status, VVS_OK);
    vvs_pose p = vvs::toPose(guess);
    vvs_report rep;
    assert_int_equal(vvs_pose_solve(&cam, d.pts.data(), (int32_t)d.pts.size(), nullptr, &p, &rep), VVS_OK);
    assert_true(same_pose(r.cMo, p));
    assert_true(same_report(r.report, rep));
    /* near the truth */
    assert_true((r.cMo.translation() - vvs::toIsometry(d.truth).translation()).norm() < 2e-3);

    /* the matrix overload gives the same */
    Eigen::Matrix<double, 3, Eigen::Dynamic> O(3, (Eigen::Index)d.obj.size());
    Eigen::Matrix<double, 2, Eigen::Dynamic> I(2, (Eigen::Index)d.img.size());
    for (size_t k = 0; k < d.obj.size(); k++) {
        O.col((Eigen::Index)k) = d.obj[k];
        I.col((Eigen::Index)k) = d.img[k];
    }
    const vvs::PoseResult rm = vvs::solvePose(cam, O, I, guess);
    assert_true(rm.ok() && rm.cMo.matrix() == r.cMo.matrix());

    /* options pass through */
    vvs_solve_opts o;
    std::memset(&o, 0, sizeof o);
    o.max_iter = 1;
    const vvs::PoseResult r1 = vvs::solvePose(cam, d.obj, d.img, guess, &o);
    assert_int_equal(r1.status, VVS_ERR_NO_CONVERGENCE);
    assert_false(r1.ok());
    assert_true(r1.cMo.matrix() == guess.matrix()); /* the guess on failure */
    assert_int_equal(r1.report.termination, VVS_TERM_MAX_ITER);
    assert_true(std::strcmp(r1.message(), vvs_strerror(VVS_ERR_NO_CONVERGENCE)) == 0);

    /* mismatched sizes */
    vvs::Points2 short_img(d.img.begin(), d.img.end() - 1);
    const vvs::PoseResult rb = vvs::solvePose(cam, d.obj, short_img, guess);
    assert_int_equal(rb.status, VVS_ERR_INVALID);
    assert_true(rb.cMo.matrix() == guess.matrix());
    /* too few points: the C status comes through */
    const vvs::Points3 o3(d.obj.begin(), d.obj.begin() + 3);
    const vvs::Points2 i3(d.img.begin(), d.img.begin() + 3);
    assert_int_equal(vvs::solvePose(cam, o3, i3, guess).status, VVS_ERR_TOO_FEW_POINTS);
}

void test_estimate_pose(void **state) {
    (void)state;
    const vvs_camera cam = brown_cam();
    const Data d = board_view(cam, 0.5, 30, 120, -20, 12);
    const vvs::PoseResult r = vvs::estimatePose(cam, d.obj, d.img);
    assert_true(r.ok());
    vvs_pose p;
    vvs_report rep;
    vvs_real amb = 0;
    assert_int_equal(vvs_pose_estimate(&cam, d.pts.data(), (int32_t)d.pts.size(), nullptr, &p, &amb, &rep), VVS_OK);
    assert_true(same_pose(r.cMo, p));
    assert_true(r.ambiguity == (double)amb);
    assert_true((r.cMo.translation() - vvs::toIsometry(d.truth).translation()).norm() < 2e-3);
}

/* ---- calibration ----------------------------------------------------------------- */
void test_calibrate_single(void **state) {
    (void)state;
    const vvs_camera cam = vvs::makeCamera(VVS_MODEL_RADIAL, 557.38, 556.93, 379.1, 248.84, 730, 512,
                                           Eigen::VectorXd::Constant(1, -4.96e-7));
    vvs_vec3 rig[192];
    const int32_t n = vvs_synth_rig(0.03, rig, 192);
    vvs_vec3 centre;
    centre.x = centre.y = centre.z = (vvs_real)0.12;
    vvs_pose truth;
    vvs_synth_look_at(&centre, 0.6, 125.26, 45.0, 10.0, &truth);
    std::vector<vvs_point> pts((size_t)n);
    vvs_rng rng;
    vvs_rng_seed(&rng, 13);
    assert_int_equal(vvs_synth_observe(&cam, &truth, rig, n, NOISE_PX, &rng, pts.data()), VVS_OK);
    vvs::Points3 obj;
    vvs::Points2 img;
    for (const vvs_point &q : pts) {
        obj.push_back(vvs::toEigen(q.obj));
        img.push_back(vvs::toEigen(q.img));
    }
    const vvs_camera guess = vvs::makeCamera(VVS_MODEL_RADIAL, 600, 600, 365, 256, 730, 512);
    const Eigen::Isometry3d pg = perturbed(truth, 0.02, 0.03);
    const vvs::CalibResult r = vvs::calibrateSingle(guess, obj, img, pg);
    assert_true(r.ok());
    assert_int_equal((int)r.cMo.size(), 1);
    vvs_camera c = guess;
    vvs_pose p = vvs::toPose(pg);
    vvs_report rep;
    assert_int_equal(vvs_calib_single(&c, pts.data(), n, nullptr, &p, &rep), VVS_OK);
    assert_memory_equal(&r.camera, &c, sizeof c);
    assert_true(same_pose(r.cMo[0], p));
    assert_true(same_report(r.report, rep));
    assert_true(std::fabs((double)r.camera.p[VVS_P_PX] - 557.38) < 5 * (double)r.report.stddev_p[VVS_P_PX]);
}

struct MultiData {
    std::vector<vvs::Points3> obj;
    std::vector<vvs::Points2> img;
    std::vector<std::vector<vvs_point> > pts;
    std::vector<vvs_view> views;
    vvs::Poses truth;
};

MultiData multi(const vvs_camera &cam) {
    MultiData m;
    m.pts.resize(NV);
    for (int v = 0; v < NV; v++) {
        Data d = board_view(cam, 0.45 + 0.03 * v, 35, 90.0 * v + 10, 15.0 * v - 20, 100u + (uint64_t)v);
        m.obj.push_back(d.obj);
        m.img.push_back(d.img);
        m.pts[(size_t)v] = d.pts;
        m.truth.push_back(vvs::toIsometry(d.truth));
    }
    for (int v = 0; v < NV; v++) {
        vvs_view w;
        w.pts = m.pts[(size_t)v].data();
        w.n = (int32_t)m.pts[(size_t)v].size();
        m.views.push_back(w);
    }
    return m;
}

void test_calibrate_multi(void **state) {
    (void)state;
    const vvs_camera cam = brown_cam();
    const MultiData m = multi(cam);
    vvs_solve_opts o;
    std::memset(&o, 0, sizeof o);
    o.fix = 1u << VVS_P_K3;
    static vvs_real work[VVS_CALIB_WORK_LEN(NV)];

    /* no guess: vvs_calibrate */
    vvs_camera bare = vvs::makeCamera(VVS_MODEL_BROWN, 0, 0, 0, 0, 640, 480);
    const vvs::CalibResult r = vvs::calibrate(bare, m.obj, m.img, &o);
    assert_true(r.ok());
    assert_int_equal((int)r.cMo.size(), NV);
    assert_int_equal((int)r.views.size(), NV);
    vvs_camera c = bare;
    vvs_pose p[NV];
    vvs_report rep;
    vvs_view_report vrep[NV];
    assert_int_equal(vvs_calibrate(&c, m.views.data(), NV, &o, work, VVS_CALIB_WORK_LEN(NV), p, &rep, vrep), VVS_OK);
    assert_memory_equal(&r.camera, &c, sizeof c);
    for (int v = 0; v < NV; v++) {
        assert_true(same_pose(r.cMo[(size_t)v], p[v]));
        assert_true(r.views[(size_t)v].err.rms_px == vrep[v].err.rms_px);
        assert_memory_equal(r.views[(size_t)v].stddev_pose, vrep[v].stddev_pose, sizeof vrep[v].stddev_pose);
    }
    assert_true(same_report(r.report, rep));
    assert_true(std::fabs((double)r.camera.p[VVS_P_PX] - 800) < 5 * (double)r.report.stddev_p[VVS_P_PX]);

    /* from guesses: vvs_calib_solve; a plain std::vector of poses is accepted */
    std::vector<Eigen::Isometry3d> pg;
    for (int v = 0; v < NV; v++) {
        vvs_pose tp = vvs::toPose(m.truth[(size_t)v]);
        pg.push_back(perturbed(tp, 0.01, 0.02));
    }
    const vvs_camera guess = vvs::makeCamera(VVS_MODEL_BROWN, 780, 780, 320, 240, 640, 480);
    const vvs::CalibResult s = vvs::calibrate(guess, m.obj, m.img, pg, &o);
    assert_true(s.ok());
    c = guess;
    for (int v = 0; v < NV; v++) p[v] = vvs::toPose(pg[(size_t)v]);
    assert_int_equal(vvs_calib_solve(&c, m.views.data(), NV, &o, work, VVS_CALIB_WORK_LEN(NV), p, &rep, vrep), VVS_OK);
    assert_memory_equal(&s.camera, &c, sizeof c);
    for (int v = 0; v < NV; v++) assert_true(same_pose(s.cMo[(size_t)v], p[v]));
    assert_true(same_report(s.report, rep));

    /* failures: guesses kept, status reported */
    std::vector<Eigen::Isometry3d> pg_short(pg.begin(), pg.end() - 1);
    const vvs::CalibResult f1 = vvs::calibrate(guess, m.obj, m.img, pg_short, &o);
    assert_int_equal(f1.status, VVS_ERR_INVALID);
    assert_memory_equal(&f1.camera, &guess, sizeof guess);
    assert_int_equal((int)f1.cMo.size(), NV - 1);
    std::vector<vvs::Points2> img_bad = m.img;
    img_bad[2].pop_back();
    assert_int_equal(vvs::calibrate(bare, m.obj, img_bad, &o).status, VVS_ERR_INVALID);
    const std::vector<vvs::Points3> none;
    const std::vector<vvs::Points2> none2;
    assert_int_equal(vvs::calibrate(bare, none, none2, &o).status, VVS_ERR_INVALID);
    vvs_solve_opts o1 = o;
    o1.max_iter = 1;
    const vvs::CalibResult f2 = vvs::calibrate(guess, m.obj, m.img, pg, &o1);
    assert_int_equal(f2.status, VVS_ERR_NO_CONVERGENCE);
    assert_memory_equal(&f2.camera, &guess, sizeof guess);
    assert_true(f2.cMo[0].matrix() == pg[0].matrix());
    assert_true(f2.views.empty());
}

/* ---- camera model ------------------------------------------------------------------ */
void test_project(void **state) {
    (void)state;
    const vvs_camera cam = brown_cam();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.05, -0.02, 0.8);
    const Eigen::Vector3d X(0.1, 0.12, 0.05);
    vvs_err e = VVS_ERR_INVALID;
    const Eigen::Vector2d uv = vvs::project(cam, T, X, &e);
    assert_int_equal(e, VVS_OK);
    /* camera.h: OpenCV's model */
    const Eigen::Vector3d Xc = T * X;
    const double x = Xc.x() / Xc.z(), y = Xc.y() / Xc.z(), r2 = x * x + y * y;
    const double k1 = -0.2, k2 = 0.05, p1 = 0.001, p2 = -0.0005;
    const double k = 1 + k1 * r2 + k2 * r2 * r2;
    const double xd = x * k + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * k + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    assert_true((uv - Eigen::Vector2d(322 + 800 * xd, 236 + 805 * yd)).norm() <= PROJ_TOL);
    /* undistort inverts it */
    const Eigen::Vector2d xn = vvs::undistort(cam, uv, &e);
    assert_int_equal(e, VVS_OK);
    assert_true((xn - Eigen::Vector2d(x, y)).norm() <= PROJ_TOL / 800);
    /* behind the camera */
    e = VVS_OK;
    vvs::project(cam, T, Eigen::Vector3d(0, 0, -2), &e);
    assert_int_equal(e, VVS_ERR_BEHIND_CAMERA);
    /* radial model: the pixel is a fixed point of the model at the observed pixel */
    const vvs_camera rad = vvs::makeCamera(VVS_MODEL_RADIAL, 557.38, 556.93, 379.1, 248.84, 730, 512,
                                           Eigen::VectorXd::Constant(1, -4.96e-7));
    const Eigen::Vector2d o = vvs::project(rad, T, X, &e);
    assert_int_equal(e, VVS_OK);
    const double ut = o.x() - 379.1, vt = o.y() - 248.84, rr = ut * ut + vt * vt;
    assert_true(std::fabs(379.1 + 557.38 * x - 4.96e-7 * rr * ut - o.x()) <= PROJ_TOL);
    assert_true(std::fabs(248.84 + 556.93 * y - 4.96e-7 * rr * vt - o.y()) <= PROJ_TOL);
}

void test_reproj_stats(void **state) {
    (void)state;
    const vvs_camera cam = brown_cam();
    const Data d = board_view(cam, 0.5, 20, 200, 5, 14);
    vvs_err e = VVS_ERR_INVALID;
    const vvs_err_stats st = vvs::reprojStats(cam, vvs::toIsometry(d.truth), d.obj, d.img, &e);
    assert_int_equal(e, VVS_OK);
    assert_int_equal(st.n, (int32_t)d.obj.size());
    vvs_err_stats cst;
    assert_int_equal(vvs_reproj_stats(&cam, d.pts.data(), (int32_t)d.pts.size(), &d.truth, &cst), VVS_OK);
    assert_true(st.rms_px == cst.rms_px && st.max_px == cst.max_px);
    assert_true((double)st.rms_px > 0.5 * NOISE_PX && (double)st.rms_px < 3 * NOISE_PX);
    vvs::Points2 shorter(d.img.begin(), d.img.end() - 1);
    vvs::reprojStats(cam, vvs::toIsometry(d.truth), d.obj, shorter, &e);
    assert_int_equal(e, VVS_ERR_INVALID);
}

} /* namespace */

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conversions),    cmocka_unit_test(test_make_points),
        cmocka_unit_test(test_solve_pose),     cmocka_unit_test(test_estimate_pose),
        cmocka_unit_test(test_calibrate_single), cmocka_unit_test(test_calibrate_multi),
        cmocka_unit_test(test_project),        cmocka_unit_test(test_reproj_stats),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
