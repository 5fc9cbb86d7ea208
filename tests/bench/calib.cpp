/* calib.cpp - the calibration contenders.
 *
 * Brown cells (data from OpenCV's model, k1 k2 p1 p2 k3):
 *   vvs_calibrate (VVS_MODEL_BROWN, all nine parameters free) against
 *   cv::calibrateCamera (flags 0: fx fy cx cy k1 k2 p1 p2 k3 free, its own
 *   initialisation, default criteria).  Same model and same cost, so the
 *   same minimum is expected.
 * Radial cells (data from the paper's model, Kd at the observed pixel):
 *   vvs_calibrate (VVS_MODEL_RADIAL) against ViSP computeCalibrationMulti
 *   CALIB_VIRTUAL_VS_DIST, and vvs_calibrate (VVS_MODEL_PERSPECTIVE)
 *   against CALIB_VIRTUAL_VS (both pinhole, no distortion: same model and
 *   cost, the same minimum is expected; the fit is poor by design).
 *   ViSP has no multi-view linear initialisation: it starts from the nominal
 *   camera px = py = 600, (u0, v0) = image centre (its calibration tool
 *   starts from a nominal camera too), computes each view's pose with
 *   Lagrange/Dementhon + VVS, then runs its multi-view VVS (gain 0.25, a
 *   pseudo-inverse of the whole 2N x (6 views + 4) matrix per iteration).
 *   VIRTUAL_VS_DIST runs VIRTUAL_VS first, then its distortion stage.
 *
 * ViSP's distortion is not the paper's: it fits two coefficients at once,
 * kud (undistorted -> distorted, u = u0 + px x (1 + kud r^2), r on normalised
 * coordinates) and kdu (distorted -> undistorted, u = u0 + px x - kdu
 * (u~^2/px^2 + v~^2/py^2) u~ at the observed pixel), and minimises the sum of
 * both residuals (each half weighted).  The kdu half is the paper's model up
 * to the normalisation: Kd = -kdu / (px py) when px = py.  The table gives
 * ViSP's Kd as -kdu / (px py) and its RMS under the kdu model, next to vvs
 * radial's RMS under the paper's model.
 *
 * Scoring: intrinsics relative error (max over px py u0 v0), distortion
 * relative error (k1 or Kd), worst view rotation / translation, RMS computed
 * here (cv::projectPoints for pinhole and brown results of every contender,
 * the formulas above for the radial ones), and against the paired vvs result
 * the RMS difference and "dmin": max |dp| / px over px py u0 v0 and, for
 * brown, max |dk| over the five (dimensionless) distortion coefficients.
 */
#include <memory>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/vision/vpCalibration.h>

#include "peers.hpp"

namespace bench {

const char *const VVS_BROWN = "vvs_calibrate brown";
const char *const VVS_RADIAL = "vvs_calibrate radial";
const char *const VVS_PERSP = "vvs_calibrate perspective";

namespace {

struct CalibOut {
    bool ok = false;
    vvs_model model = VVS_MODEL_PERSPECTIVE; /* model of the fitted parameters */
    double p[VVS_CAM_MAX_PARAMS] = {0};
    bool visp_dist = false;                  /* p[4] = kdu, p[5] = kud (ViSP) */
    std::vector<vvs_pose> poses;
    std::string err;
};

struct CalibShared {
    const CalibProblem *P;
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    std::map<std::string, CalibOut> results; /* by contender, filled by score() */
};

double rms_of(const CalibShared &S, const CalibOut &o)
{
    const CalibProblem &P = *S.P;
    double s = 0;
    size_t n = 0;
    if (o.model == VVS_MODEL_RADIAL) {
        for (size_t v = 0; v < P.pts.size(); v++)
            for (const vvs_point &q : P.pts[v]) {
                vvs_vec3 X;
                vvs_pose_apply(&o.poses[v], &q.obj, &X);
                double x = X.x / X.z, y = X.y / X.z;
                double px = o.p[0], py = o.p[1], u0 = o.p[2], v0 = o.p[3];
                double ut = q.img.x - u0, vt = q.img.y - v0, du, dv;
                if (o.visp_dist) {
                    double r2 = ut * ut / (px * px) + vt * vt / (py * py);
                    du = -o.p[4] * r2 * ut;
                    dv = -o.p[4] * r2 * vt;
                } else {
                    double r2 = ut * ut + vt * vt;
                    du = o.p[4] * r2 * ut;
                    dv = o.p[4] * r2 * vt;
                }
                double eu = u0 + px * x + du - q.img.x, ev = v0 + py * y + dv - q.img.y;
                s += eu * eu + ev * ev;
                n++;
            }
        return std::sqrt(s / (double)n);
    }
    cv::Mat K = (cv::Mat_<double>(3, 3) << o.p[0], 0, o.p[2], 0, o.p[1], o.p[3], 0, 0, 1);
    cv::Mat D = cv::Mat::zeros(1, 5, CV_64F);
    if (o.model == VVS_MODEL_BROWN)
        for (int k = 0; k < 5; k++)
            D.at<double>(k) = o.p[4 + k];
    for (size_t v = 0; v < P.pts.size(); v++) {
        cv::Mat r, t;
        cv_from_pose(o.poses[v], r, t);
        std::vector<cv::Point3d> ob;
        for (const vvs_point &q : P.pts[v])
            ob.emplace_back(q.obj.x, q.obj.y, q.obj.z);
        std::vector<cv::Point2d> pr;
        cv::projectPoints(ob, r, t, K, D, pr);
        for (size_t i = 0; i < pr.size(); i++) {
            double eu = pr[i].x - P.pts[v][i].img.x, ev = pr[i].y - P.pts[v][i].img.y;
            s += eu * eu + ev * ev;
            n++;
        }
    }
    return std::sqrt(s / (double)n);
}

void score(CalibShared &S, const std::string &name, const std::string &pair, const CalibOut &o, Record &rec)
{
    const CalibProblem &P = *S.P;
    S.results[name] = o;
    if (!o.ok) {
        rec.fails = 1;
        rec.note = o.err;
        return;
    }
    rec.fails = 0;
    double fr = 0;
    for (int k = 0; k < 4; k++)
        fr = std::max(fr, std::fabs(o.p[k] - P.truth.p[k]) / std::fabs(P.truth.p[k]));
    rec.frel = fr;
    if (o.model == VVS_MODEL_BROWN || o.model == VVS_MODEL_RADIAL) {
        double k = o.p[4];
        if (o.visp_dist)
            k = -o.p[4] / (o.p[0] * o.p[1]);
        rec.krel = std::fabs(k - P.truth.p[4]) / std::fabs(P.truth.p[4]);
    }
    double wa = 0, wt = 0;
    for (size_t v = 0; v < P.poses.size(); v++) {
        wa = std::max(wa, rot_angle(P.poses[v].R, o.poses[v].R));
        wt = std::max(wt, dist3(P.poses[v].t, o.poses[v].t));
    }
    rec.rot_deg = wa * 180.0 / M_PI;
    rec.trans_mm = wt * 1000.0;
    rec.rms_px = rms_of(S, o);
    auto it = S.results.find(pair);
    if (!pair.empty() && it != S.results.end() && it->second.ok) {
        const CalibOut &b = it->second;
        double d = 0;
        for (int k = 0; k < 4; k++)
            d = std::max(d, std::fabs(o.p[k] - b.p[k]) / b.p[0]);
        if (o.model == VVS_MODEL_BROWN && b.model == VVS_MODEL_BROWN)
            for (int k = 4; k < 9; k++)
                d = std::max(d, std::fabs(o.p[k] - b.p[k]));
        rec.dmin = d;
        rec.drms = rec.rms_px - rms_of(S, b);
    }
}

Run make_run(const std::shared_ptr<CalibShared> &S, const char *name, const char *pair)
{
    Run r;
    r.cell = S->P->id;
    r.contender = name;
    r.pair = pair;
    r.family = S->P->model == VVS_MODEL_BROWN ? "calib-brown" : "calib-radial";
    r.calls = 1;
    return r;
}

void add_vvs(const std::shared_ptr<CalibShared> &S, const char *name, vvs_model model, std::vector<Run> &out)
{
    struct St {
        std::vector<vvs_view> views;
        std::vector<vvs_pose> poses;
        std::vector<vvs_real> work;
        vvs_camera cam;
        vvs_err e = VVS_OK;
        int iters = 0;
    };
    const CalibProblem *P = S->P;
    auto st = std::make_shared<St>();
    for (const auto &v : P->pts)
        st->views.push_back(vvs_view{v.data(), (int32_t)v.size()});
    st->poses.resize((size_t)P->views);
    st->work.resize(VVS_CALIB_WORK_LEN(P->views));
    Run r = make_run(S, name, "");
    r.prepare = [st, model](int) {
        std::memset(&st->cam, 0, sizeof st->cam);
        st->cam.model = model;
        st->cam.width = 640;
        st->cam.height = 480;
    };
    r.call = [st](int) {
        vvs_report rep;
        st->e = vvs_calibrate(&st->cam, st->views.data(), (int32_t)st->views.size(), nullptr, st->work.data(),
                              st->work.size(), st->poses.data(), &rep, nullptr);
        st->iters = rep.iterations;
    };
    std::string nm = name;
    r.score = [S, st, nm, model](Record &rec) {
        CalibOut o;
        o.ok = st->e == VVS_OK;
        o.model = model;
        o.err = o.ok ? "" : vvs_strerror(st->e);
        for (int k = 0; k < VVS_CAM_MAX_PARAMS; k++)
            o.p[k] = st->cam.p[k];
        o.poses = st->poses;
        score(*S, nm, "", o, rec);
        if (o.ok)
            rec.note = "iter " + std::to_string(st->iters);
    };
    out.push_back(r);
}

void add_cv(const std::shared_ptr<CalibShared> &S, std::vector<Run> &out)
{
    struct St {
        cv::Mat K, D;
        std::vector<cv::Mat> r, t;
        bool ok = false;
        double rms = NAN; /* as returned */
        std::string err;
    };
    auto st = std::make_shared<St>();
    const CalibShared *s = S.get();
    Run run = make_run(S, "cv calibrateCamera", VVS_BROWN);
    run.prepare = [](int) {};
    run.call = [st, s](int) {
        try {
            st->rms = cv::calibrateCamera(s->obj, s->img, cv::Size(640, 480), st->K, st->D, st->r, st->t, 0);
            st->ok = true;
        } catch (const std::exception &ex) {
            st->ok = false;
            st->err = ex.what();
        }
    };
    run.score = [S, st](Record &rec) {
        CalibOut o;
        o.ok = st->ok;
        o.model = VVS_MODEL_BROWN;
        o.err = st->err;
        if (o.ok) {
            o.p[0] = st->K.at<double>(0, 0);
            o.p[1] = st->K.at<double>(1, 1);
            o.p[2] = st->K.at<double>(0, 2);
            o.p[3] = st->K.at<double>(1, 2);
            for (int k = 0; k < 5; k++)
                o.p[4 + k] = st->D.at<double>(k);
            for (size_t v = 0; v < st->r.size(); v++) {
                vvs_pose p;
                pose_from_cv(st->r[v], st->t[v], p);
                o.poses.push_back(p);
            }
        }
        score(*S, "cv calibrateCamera", VVS_BROWN, o, rec);
        if (o.ok) {
            char b[80];
            std::snprintf(b, sizeof b, "returned RMS %+.1e px off the RMS at its parameters", st->rms - rec.rms_px);
            rec.note = b;
        }
    };
    out.push_back(run);
}

void add_visp(const std::shared_ptr<CalibShared> &S, bool dist, std::vector<Run> &out)
{
    struct St {
        std::vector<vpCalibration> table;
        vpCameraParameters cam;
        double err = 0;
        bool ok = false;
        std::string msg;
    };
    const CalibProblem *P = S->P;
    auto st = std::make_shared<St>();
    st->table.resize((size_t)P->views);
    for (size_t v = 0; v < P->pts.size(); v++) {
        st->table[v].clearPoint();
        for (const vvs_point &q : P->pts[v]) {
            vpImagePoint ip(q.img.y, q.img.x); /* (row i, column j) = (v, u) */
            st->table[v].addPoint(q.obj.x, q.obj.y, q.obj.z, ip);
        }
    }
    const char *name = dist ? "visp VIRTUAL_VS_DIST" : "visp VIRTUAL_VS";
    const char *pair = dist ? VVS_RADIAL : VVS_PERSP;
    Run run = make_run(S, name, pair);
    run.prepare = [st](int) { st->cam.initPersProjWithoutDistortion(600.0, 600.0, 320.0, 240.0); };
    run.call = [st, dist](int) {
        try {
            int rc = vpCalibration::computeCalibrationMulti(
                dist ? vpCalibration::CALIB_VIRTUAL_VS_DIST : vpCalibration::CALIB_VIRTUAL_VS, st->table, st->cam,
                st->err, false);
            st->ok = rc == 0;
            if (!st->ok)
                st->msg = "computeCalibrationMulti returned an error";
        } catch (const std::exception &ex) {
            st->ok = false;
            st->msg = ex.what();
        }
    };
    std::string nm = name, pr = pair;
    run.score = [S, st, dist, nm, pr](Record &rec) {
        CalibOut o;
        o.ok = st->ok;
        o.err = st->msg;
        o.model = dist ? VVS_MODEL_RADIAL : VVS_MODEL_PERSPECTIVE;
        o.visp_dist = dist;
        o.p[0] = st->cam.get_px();
        o.p[1] = st->cam.get_py();
        o.p[2] = st->cam.get_u0();
        o.p[3] = st->cam.get_v0();
        if (dist) {
            o.p[4] = st->cam.get_kdu();
            o.p[5] = st->cam.get_kud();
        }
        for (const vpCalibration &c : st->table)
            o.poses.push_back(pose_from_visp(dist ? c.cMo_dist : c.cMo));
        score(*S, nm, pr, o, rec);
    };
    out.push_back(run);
}

} // namespace

void calib_runs(const CalibProblem &p, std::vector<Run> &out)
{
    auto S = std::make_shared<CalibShared>();
    S->P = &p;
    for (const auto &v : p.pts) {
        std::vector<cv::Point3f> o;
        std::vector<cv::Point2f> m;
        for (const vvs_point &q : v) {
            o.emplace_back((float)q.obj.x, (float)q.obj.y, (float)q.obj.z);
            m.emplace_back((float)q.img.x, (float)q.img.y);
        }
        S->obj.push_back(o);
        S->img.push_back(m);
    }
    if (p.model == VVS_MODEL_BROWN) {
        add_vvs(S, VVS_BROWN, VVS_MODEL_BROWN, out);
        add_cv(S, out);
    } else {
        add_vvs(S, VVS_RADIAL, VVS_MODEL_RADIAL, out);
        add_vvs(S, VVS_PERSP, VVS_MODEL_PERSPECTIVE, out);
        add_visp(S, true, out);
        add_visp(S, false, out);
    }
}

} // namespace bench
