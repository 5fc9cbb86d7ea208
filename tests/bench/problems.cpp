/* problems.cpp - the synthetic problems every contender shares.
 *
 * Pose: a 9x6 board (25 mm squares, 54 corners) or the paper's rig (three
 * orthogonal planes, 192 points, 20 mm spacing) seen by a 640x480
 * perspective camera (px 601.6, py 603.2, u0 323.5, v0 237.75, the demo's
 * camera without distortion), 0.5 px Gaussian noise per coordinate.
 * N below the target's count: the first N points of a fixed-seed shuffle of
 * the target; N above it: the shuffle repeated (same 3-D points, new noise).
 * Trial t has the same true pose at every N (tilt 10-45 deg, azimuth by the
 * golden angle for the board, 45 +- 20 deg for the rig, roll +-15 deg; the
 * camera backs off until every target point is 8 px inside the image).
 * Guess: the truth rotated by 5 deg about a random axis (camera frame) and
 * its translation moved by 5 % of |t| in a random direction.
 *
 * Calibration: the same board seen from V views with tilts spread evenly
 * over 10-45 deg, azimuths by the golden angle, rolls +-15 deg (as in the
 * vvs demo), through the demo's brown camera (k1 -0.28 k2 0.09 p1 8e-4
 * p2 -6e-4 k3 -0.02) or the paper's radial one (Kd -5e-7 / px^2).
 *
 * Every number handed to a contender (object and image coordinates) is
 * rounded to float first: cv::calibrateCamera converts its input to float,
 * and this way all contenders solve the very same data.
 */
#include <cstring>

#include "bench.hpp"

namespace bench {

static const double kGolden = 137.50776; /* degrees */

static vvs_real fl(double v) { return (vvs_real)(float)v; }

static uint64_t mix(uint64_t a, uint64_t b)
{
    uint64_t z = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static vvs_camera truth_camera(vvs_model model)
{
    vvs_camera c;
    std::memset(&c, 0, sizeof c);
    vvs_camera_init(&c, model, 640, 480, 601.6, 603.2, 323.5, 237.75);
    if (model == VVS_MODEL_BROWN) {
        c.p[VVS_P_K1] = -0.28;
        c.p[VVS_P_K2] = 0.09;
        c.p[VVS_P_P1] = 0.0008;
        c.p[VVS_P_P2] = -0.0006;
        c.p[VVS_P_K3] = -0.02;
    } else if (model == VVS_MODEL_RADIAL) {
        c.p[VVS_P_KD] = -5e-7;
    }
    return c;
}

static vvs_vec3 centroid(const std::vector<vvs_vec3> &obj)
{
    double s[3] = {0, 0, 0};
    for (const vvs_vec3 &p : obj) {
        s[0] += p.x;
        s[1] += p.y;
        s[2] += p.z;
    }
    double n = (double)obj.size();
    return vvs_vec3{s[0] / n, s[1] / n, s[2] / n};
}

/* a look-at pose from which every object point projects 8 px inside */
static bool view_pose(const vvs_camera &cam, const std::vector<vvs_vec3> &obj, double dist,
                      double tilt, double az, double roll, vvs_pose *cMo)
{
    std::vector<vvs_point> pts(obj.size());
    vvs_vec3 c = centroid(obj);
    vvs_rng quiet;
    vvs_rng_seed(&quiet, 0);
    dist *= cam.p[VVS_P_PX] / (0.94 * 640.0);
    for (int attempt = 0; attempt < 40; attempt++, dist *= 1.08) {
        vvs_synth_look_at(&c, dist, tilt, az, roll, cMo);
        if (vvs_synth_observe(&cam, cMo, obj.data(), (int32_t)obj.size(), 0.0, &quiet, pts.data()) != VVS_OK)
            continue;
        bool inside = true;
        for (const vvs_point &p : pts)
            if (p.img.x < 8.0 || p.img.y < 8.0 || p.img.x > cam.width - 9.0 || p.img.y > cam.height - 9.0)
                inside = false;
        if (inside)
            return true;
    }
    return false;
}

static std::vector<vvs_vec3> target(bool planar)
{
    std::vector<vvs_vec3> obj(256);
    int32_t n = planar ? vvs_synth_board(6, 9, 0.025, obj.data(), 256) : vvs_synth_rig(0.02, obj.data(), 256);
    obj.resize((size_t)n);
    for (vvs_vec3 &p : obj) {
        p.x = fl(p.x);
        p.y = fl(p.y);
        p.z = fl(p.z);
    }
    return obj;
}

static void rot_axis_angle(const double u[3], double a, vvs_mat3 *R)
{
    vvs_vec3 r{u[0] * a, u[1] * a, u[2] * a};
    vvs_rotvec_to_mat(&r, R);
}

static void unit_dir(vvs_rng *rng, double u[3])
{
    double n;
    do {
        u[0] = vvs_rng_gauss(rng);
        u[1] = vvs_rng_gauss(rng);
        u[2] = vvs_rng_gauss(rng);
        n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    } while (n < 1e-6);
    for (int k = 0; k < 3; k++)
        u[k] /= n;
}

PoseProblem make_pose_problem(bool planar, int n, int trials)
{
    PoseProblem P;
    char id[64];
    std::snprintf(id, sizeof id, "pose %s N=%d", planar ? "board" : "rig", n);
    P.id = id;
    P.planar = planar;
    P.n = n;
    P.cam = truth_camera(VVS_MODEL_PERSPECTIVE);
    std::vector<vvs_vec3> base = target(planar);
    const int nb = (int)base.size();
    /* fixed-seed shuffle of the target (Fisher-Yates) */
    std::vector<int> perm((size_t)nb);
    for (int i = 0; i < nb; i++)
        perm[(size_t)i] = i;
    {
        vvs_rng r;
        vvs_rng_seed(&r, planar ? 0xB0A2Du : 0x416u);
        for (int i = nb - 1; i > 0; i--) {
            int j = (int)(vvs_rng_uniform(&r) * (i + 1));
            std::swap(perm[(size_t)i], perm[(size_t)j]);
        }
    }
    std::vector<vvs_vec3> obj((size_t)n);
    for (int k = 0; k < n; k++)
        obj[(size_t)k] = base[(size_t)perm[(size_t)(k % nb)]];
    for (int t = 0; t < trials; t++) {
        PoseTrial T;
        vvs_rng g;
        vvs_rng_seed(&g, mix(planar ? 11 : 12, (uint64_t)t));
        double tilt = 10.0 + 35.0 * vvs_rng_uniform(&g);
        double az = planar ? kGolden * t : 45.0 + 40.0 * (vvs_rng_uniform(&g) - 0.5);
        double roll = -15.0 + 30.0 * vvs_rng_uniform(&g);
        if (!view_pose(P.cam, base, planar ? 0.28 : 0.30, tilt, az, roll, &T.truth)) {
            std::fprintf(stderr, "bench: no pose for %s trial %d\n", P.id.c_str(), t);
            std::exit(2);
        }
        /* the guess */
        double u[3], d[3];
        vvs_mat3 dR;
        unit_dir(&g, u);
        unit_dir(&g, d);
        rot_axis_angle(u, 5.0 * M_PI / 180.0, &dR);
        T.guess = T.truth;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = 0;
                for (int k = 0; k < 3; k++)
                    s += dR.m[i][k] * T.truth.R.m[k][j];
                T.guess.R.m[i][j] = s;
            }
        double tn = norm3(T.truth.t);
        T.guess.t.x += 0.05 * tn * d[0];
        T.guess.t.y += 0.05 * tn * d[1];
        T.guess.t.z += 0.05 * tn * d[2];
        /* observations: the noise depends on N too */
        vvs_rng noise;
        vvs_rng_seed(&noise, mix(mix(planar ? 21 : 22, (uint64_t)n), (uint64_t)t));
        T.pts.resize((size_t)n);
        if (vvs_synth_observe(&P.cam, &T.truth, obj.data(), n, 0.5, &noise, T.pts.data()) != VVS_OK) {
            std::fprintf(stderr, "bench: observe failed for %s\n", P.id.c_str());
            std::exit(2);
        }
        for (vvs_point &p : T.pts) {
            p.img.x = fl(p.img.x);
            p.img.y = fl(p.img.y);
        }
        P.trials.push_back(std::move(T));
    }
    return P;
}

CalibProblem make_calib_problem(vvs_model model, int views, double noise_px)
{
    CalibProblem P;
    char id[64];
    std::snprintf(id, sizeof id, "calib %s %dv %.1fpx", model == VVS_MODEL_BROWN ? "brown" : "radial",
                  views, noise_px);
    P.id = id;
    P.model = model;
    P.views = views;
    P.noise_px = noise_px;
    P.truth = truth_camera(model);
    std::vector<vvs_vec3> obj = target(true);
    vvs_rng rng;
    vvs_rng_seed(&rng, mix(mix((uint64_t)model, (uint64_t)(noise_px * 1000.0)), (uint64_t)views));
    for (int i = 0; i < views; i++) {
        double frac = views > 1 ? (double)i / (double)(views - 1) : 0.5;
        double tilt = 10.0 + 35.0 * frac;
        double az = kGolden * i;
        double roll = -15.0 + 30.0 * vvs_rng_uniform(&rng);
        vvs_pose cMo;
        if (!view_pose(P.truth, obj, 0.28, tilt, az, roll, &cMo)) {
            std::fprintf(stderr, "bench: no view pose for %s view %d\n", P.id.c_str(), i);
            std::exit(2);
        }
        std::vector<vvs_point> pts(obj.size());
        if (vvs_synth_observe(&P.truth, &cMo, obj.data(), (int32_t)obj.size(), noise_px, &rng, pts.data()) != VVS_OK) {
            std::fprintf(stderr, "bench: observe failed for %s\n", P.id.c_str());
            std::exit(2);
        }
        for (vvs_point &p : pts) {
            p.img.x = fl(p.img.x);
            p.img.y = fl(p.img.y);
        }
        P.poses.push_back(cMo);
        P.pts.push_back(std::move(pts));
    }
    return P;
}

double rot_angle(const vvs_mat3 &a, const vvs_mat3 &b)
{
    double M[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += a.m[k][i] * b.m[k][j];
            M[i][j] = s;
        }
    double sx = M[2][1] - M[1][2], sy = M[0][2] - M[2][0], sz = M[1][0] - M[0][1];
    double s = 0.5 * std::sqrt(sx * sx + sy * sy + sz * sz);
    double c = 0.5 * (M[0][0] + M[1][1] + M[2][2] - 1.0);
    return std::atan2(s, c);
}

double norm3(const vvs_vec3 &a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

double dist3(const vvs_vec3 &a, const vvs_vec3 &b)
{
    vvs_vec3 d{a.x - b.x, a.y - b.y, a.z - b.z};
    return norm3(d);
}

} // namespace bench
