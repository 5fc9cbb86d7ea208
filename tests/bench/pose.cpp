/* pose.cpp - the pose contenders.
 *
 * With a guess (the perturbed truth): vvs_pose_solve, cv::solvePnP
 * ITERATIVE with useExtrinsicGuess, cv::solvePnPRefineLM,
 * cv::solvePnPRefineVVS, ViSP vpPose VIRTUAL_VS.
 * Without: vvs_pose_estimate, cv::solvePnP ITERATIVE / EPNP / SQPNP / IPPE
 * (IPPE on the planar board only), ViSP vpPose LAGRANGE_VIRTUAL_VS and
 * DEMENTHON_VIRTUAL_VS.  All with the library defaults.
 *
 * ViSP's vpPose takes normalised coordinates: x = (u - u0) / px computed
 * outside the measurement, and the vpPose objects are filled outside it too
 * (for every contender the measured call starts from data in the form its
 * API takes).  ViSP minimises the error in normalised coordinates, i.e. the
 * pixel error weighted by 1/px, 1/py: with px != py its minimum is not
 * exactly the pixel-error minimum the others find.
 *
 * Scoring: a call fails when it throws / returns an error / gives a
 * non-finite pose, or is further than 10 deg or 20 % of |t| from the truth
 * (a flipped planar view or a lost solve).  Rotation, translation and RMS
 * are medians over the calls that did not fail; "dmin" is the largest
 * distance (max of the rotation angle in radians and |dt| / |t|) to the
 * reference minimum: cv::solvePnPRefineLM started at the truth and run for
 * 200 iterations with a DBL_EPSILON step tolerance.
 */
#include <memory>

#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

#include "peers.hpp"

namespace bench {

const char *const VVS_GUESS = "vvs_pose_solve";
const char *const VVS_NOGUESS = "vvs_pose_estimate";

namespace {

struct PoseShared {
    const PoseProblem *P;
    std::vector<std::vector<cv::Point3d>> obj;
    std::vector<std::vector<cv::Point2d>> img;
    cv::Mat K;
    std::vector<vvs_pose> ref; /* reference minimum per trial (lazy) */
};

struct PoseOut {
    std::vector<vvs_pose> pose;
    std::vector<char> ok;
    std::vector<int> iters;   /* vvs: iterations of each call */
    std::string first_err;    /* why the first failed call failed */
    explicit PoseOut(size_t n) : pose(n), ok(n, 0), iters(n, 0) {}
    void fail(const std::string &why)
    {
        if (first_err.empty())
            first_err = why;
    }
};

double rms_px(const vvs_camera &c, const vvs_pose &p, const std::vector<vvs_point> &pts)
{
    double s = 0;
    for (const vvs_point &q : pts) {
        vvs_vec3 X;
        vvs_pose_apply(&p, &q.obj, &X);
        double u = c.p[VVS_P_U0] + c.p[VVS_P_PX] * X.x / X.z;
        double v = c.p[VVS_P_V0] + c.p[VVS_P_PY] * X.y / X.z;
        s += (u - q.img.x) * (u - q.img.x) + (v - q.img.y) * (v - q.img.y);
    }
    return std::sqrt(s / (double)pts.size());
}

void ensure_ref(PoseShared &S)
{
    if (!S.ref.empty())
        return;
    for (size_t t = 0; t < S.P->trials.size(); t++) {
        cv::Mat r, tv;
        cv_from_pose(S.P->trials[t].truth, r, tv);
        cv::solvePnPRefineLM(S.obj[t], S.img[t], S.K, cv::Mat(), r, tv,
                             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, DBL_EPSILON));
        vvs_pose p;
        pose_from_cv(r, tv, p);
        S.ref.push_back(p);
    }
}

void score(PoseShared &S, const PoseOut &o, Record &rec)
{
    ensure_ref(S);
    std::vector<double> rot, tr, rms;
    double dmin = 0;
    int fails = 0;
    std::string flip;
    for (size_t t = 0; t < S.P->trials.size(); t++) {
        const PoseTrial &T = S.P->trials[t];
        if (!o.ok[t] || !pose_finite(o.pose[t])) {
            fails++;
            continue;
        }
        double a = rot_angle(T.truth.R, o.pose[t].R), d = dist3(T.truth.t, o.pose[t].t);
        if (!(a < 10.0 * M_PI / 180.0) || !(d < 0.2 * norm3(T.truth.t))) {
            fails++;
            if (flip.empty()) {
                char b[96];
                std::snprintf(b, sizeof b, "%.1f deg / %.0f mm off (flip or lost)", a * 180.0 / M_PI, d * 1000.0);
                flip = b;
            }
            continue;
        }
        rot.push_back(a * 180.0 / M_PI);
        tr.push_back(d * 1000.0);
        rms.push_back(rms_px(S.P->cam, o.pose[t], T.pts));
        double dm = std::max(rot_angle(S.ref[t].R, o.pose[t].R),
                             dist3(S.ref[t].t, o.pose[t].t) / norm3(S.ref[t].t));
        dmin = std::max(dmin, dm);
    }
    rec.fails = fails;
    double it = 0;
    for (int k : o.iters)
        it += k;
    if (it > 0) {
        char b[48];
        std::snprintf(b, sizeof b, "iter %.2f", it / (double)o.iters.size());
        rec.note = b;
    }
    std::string why = !o.first_err.empty() ? o.first_err : flip;
    if (fails && !why.empty())
        rec.note += (rec.note.empty() ? "" : "; ") + ("first failure: " + why);
    if (!rot.empty()) {
        rec.rot_deg = median(rot);
        rec.trans_mm = median(tr);
        rec.rms_px = median(rms);
        rec.dmin = dmin;
    }
}

Run make_run(const std::shared_ptr<PoseShared> &S, const char *name, const char *pair, bool guess)
{
    Run r;
    r.cell = S->P->id;
    r.contender = name;
    r.pair = pair;
    r.family = guess ? "pose-guess" : "pose-noguess";
    r.calls = (int)S->P->trials.size();
    return r;
}

void add_vvs(const std::shared_ptr<PoseShared> &S, bool guess, std::vector<Run> &out)
{
    auto o = std::make_shared<PoseOut>(S->P->trials.size());
    Run r = make_run(S, guess ? VVS_GUESS : VVS_NOGUESS, "", guess);
    const PoseProblem *P = S->P;
    r.prepare = [o, P, guess](int i) {
        if (guess)
            o->pose[(size_t)i] = P->trials[(size_t)i].guess;
    };
    r.call = [o, P, guess](int i) {
        const PoseTrial &T = P->trials[(size_t)i];
        vvs_report rep;
        vvs_err e;
        if (guess)
            e = vvs_pose_solve(&P->cam, T.pts.data(), (int32_t)T.pts.size(), nullptr, &o->pose[(size_t)i], &rep);
        else
            e = vvs_pose_estimate(&P->cam, T.pts.data(), (int32_t)T.pts.size(), nullptr, &o->pose[(size_t)i], nullptr,
                                  &rep);
        o->ok[(size_t)i] = e == VVS_OK;
        o->iters[(size_t)i] = rep.iterations;
        if (e != VVS_OK)
            o->fail(vvs_strerror(e));
    };
    r.score = [S, o](Record &rec) { score(*S, *o, rec); };
    out.push_back(r);
}

/* cv::solvePnP / refine, rvec tvec as the state */
void add_cv(const std::shared_ptr<PoseShared> &S, const char *name, bool guess, int method, int refine,
            std::vector<Run> &out)
{
    struct St {
        std::vector<cv::Mat> r, t;
        PoseOut o;
        explicit St(size_t n) : r(n), t(n), o(n) {}
    };
    auto st = std::make_shared<St>(S->P->trials.size());
    Run run = make_run(S, name, guess ? VVS_GUESS : VVS_NOGUESS, guess);
    const PoseShared *s = S.get();
    run.prepare = [st, s, guess](int i) {
        if (guess)
            cv_from_pose(s->P->trials[(size_t)i].guess, st->r[(size_t)i], st->t[(size_t)i]);
    };
    run.call = [st, s, guess, method, refine](int i) {
        size_t k = (size_t)i;
        bool ok = false;
        try {
            if (refine == 1) {
                cv::solvePnPRefineLM(s->obj[k], s->img[k], s->K, cv::Mat(), st->r[k], st->t[k]);
                ok = true;
            } else if (refine == 2) {
                cv::solvePnPRefineVVS(s->obj[k], s->img[k], s->K, cv::Mat(), st->r[k], st->t[k]);
                ok = true;
            } else {
                ok = cv::solvePnP(s->obj[k], s->img[k], s->K, cv::Mat(), st->r[k], st->t[k], guess, method);
                if (!ok)
                    st->o.fail("returned false");
            }
        } catch (const cv::Exception &ex) {
            ok = false;
            st->o.fail(ex.err);
        } catch (...) {
            ok = false;
            st->o.fail("exception");
        }
        st->o.ok[k] = ok;
    };
    run.score = [S, st](Record &rec) {
        for (size_t k = 0; k < st->o.ok.size(); k++)
            if (st->o.ok[k] && !pose_from_cv(st->r[k], st->t[k], st->o.pose[k]))
                st->o.ok[k] = 0;
        score(*S, st->o, rec);
    };
    out.push_back(run);
}

void add_visp(const std::shared_ptr<PoseShared> &S, const char *name, bool guess, vpPose::vpPoseMethodType m,
              std::vector<Run> &out)
{
    struct St {
        std::vector<vpPose> pose;
        std::vector<vpHomogeneousMatrix> M;
        PoseOut o;
        explicit St(size_t n) : pose(n), M(n), o(n) {}
    };
    const PoseProblem *P = S->P;
    auto st = std::make_shared<St>(P->trials.size());
    const vvs_camera &c = P->cam;
    for (size_t t = 0; t < P->trials.size(); t++)
        for (const vvs_point &q : P->trials[t].pts) {
            vpPoint pt(q.obj.x, q.obj.y, q.obj.z);
            pt.set_x((q.img.x - c.p[VVS_P_U0]) / c.p[VVS_P_PX]);
            pt.set_y((q.img.y - c.p[VVS_P_V0]) / c.p[VVS_P_PY]);
            st->pose[t].addPoint(pt);
        }
    Run run = make_run(S, name, guess ? VVS_GUESS : VVS_NOGUESS, guess);
    run.prepare = [st, P, guess](int i) {
        if (guess)
            st->M[(size_t)i] = visp_from_pose(P->trials[(size_t)i].guess);
    };
    run.call = [st, m](int i) {
        size_t k = (size_t)i;
        bool ok = false;
        try {
            ok = st->pose[k].computePose(m, st->M[k]);
            if (!ok)
                st->o.fail("returned false");
        } catch (const std::exception &ex) {
            ok = false;
            st->o.fail(ex.what());
        } catch (...) {
            ok = false;
            st->o.fail("exception");
        }
        st->o.ok[k] = ok;
    };
    run.score = [S, st](Record &rec) {
        for (size_t k = 0; k < st->o.ok.size(); k++)
            st->o.pose[k] = pose_from_visp(st->M[k]);
        score(*S, st->o, rec);
    };
    out.push_back(run);
}

} // namespace

void pose_runs(const PoseProblem &p, bool guess, std::vector<Run> &out)
{
    auto S = std::make_shared<PoseShared>();
    S->P = &p;
    S->K = cv_K(p.cam);
    for (const PoseTrial &T : p.trials) {
        std::vector<cv::Point3d> o;
        std::vector<cv::Point2d> m;
        for (const vvs_point &q : T.pts) {
            o.emplace_back(q.obj.x, q.obj.y, q.obj.z);
            m.emplace_back(q.img.x, q.img.y);
        }
        S->obj.push_back(o);
        S->img.push_back(m);
    }
    add_vvs(S, guess, out);
    if (guess) {
        add_cv(S, "cv ITERATIVE+guess", true, cv::SOLVEPNP_ITERATIVE, 0, out);
        add_cv(S, "cv RefineLM", true, 0, 1, out);
        add_cv(S, "cv RefineVVS", true, 0, 2, out);
        add_visp(S, "visp VIRTUAL_VS", true, vpPose::VIRTUAL_VS, out);
    } else {
        add_cv(S, "cv ITERATIVE", false, cv::SOLVEPNP_ITERATIVE, 0, out);
        add_cv(S, "cv EPNP", false, cv::SOLVEPNP_EPNP, 0, out);
        add_cv(S, "cv SQPNP", false, cv::SOLVEPNP_SQPNP, 0, out);
        if (p.planar)
            add_cv(S, "cv IPPE", false, cv::SOLVEPNP_IPPE, 0, out);
        add_visp(S, "visp LAGRANGE+VVS", false, vpPose::LAGRANGE_VIRTUAL_VS, out);
        add_visp(S, "visp DEMENTHON+VVS", false, vpPose::DEMENTHON_VIRTUAL_VS, out);
    }
}

} // namespace bench
