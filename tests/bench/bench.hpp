/* bench.hpp - vvs against OpenCV and ViSP on the same synthetic problems, in
 * the same process (host tool, C++17; `make bench`, see mk/bench.mk).
 *
 * Theory of the measurement.
 * - A *cell* is one problem family at one size (pose of the board at N = 54,
 *   calibration from 20 brown views at 0.5 px, ...).  Every contender of a
 *   cell solves exactly the same point sets (made once from fixed seeds by
 *   problems.cpp through vvs/synth.h, rounded to float so that
 *   OpenCV's float-only calibrateCamera sees the same numbers as the others).
 * - A *run* is one contender on one cell: prepare(i) resets the state of call
 *   i outside the measurement (the initial pose, the initial camera), call(i)
 *   is the measured call, score() turns the results of the last pass into
 *   accuracy figures against the truth.
 * - Wall time (mode `time`, no valgrind): every call is timed alone with
 *   steady_clock; the figure is the median over all calls of all passes but
 *   the first (warm-up), passes repeated until a time budget is spent.
 * - Instructions (mode `cg`, under valgrind --tool=callgrind
 *   --collect-atstart=no --instr-atstart=no): instrumentation is started
 *   once; per run, one warm-up call is made with collection off (lazy
 *   binding, first allocations), collection is toggled on around each
 *   measured call only, and the run ends with CALLGRIND_DUMP_STATS_AT(label)
 *   so that each run has its own dump (totals / calls = instructions per call).
 */
#ifndef VVS_BENCH_HPP
#define VVS_BENCH_HPP

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "vvs/synth.h"

namespace bench {

/* ---- the grid of issue 3 ------------------------------------------------ */
inline std::vector<int> kPoseNList() { return {4, 8, 16, 54, 100, 192, 500, 1000}; }
inline std::vector<int> kViewsList() { return {5, 10, 20, 40, 80}; }
inline std::vector<double> kNoiseList() { return {0.1, 0.5}; }

/* ---- problems (problems.cpp) ------------------------------------------ */

struct PoseTrial {
    vvs_pose truth;              /* cMo */
    vvs_pose guess;              /* truth rotated 5 deg, shifted 5 % of |t| */
    std::vector<vvs_point> pts;  /* object metres, observed pixels */
};

struct PoseProblem {
    std::string id;  /* e.g. "pose board N=54" */
    bool planar;
    int n;
    vvs_camera cam;  /* perspective, 640x480 (known intrinsics) */
    std::vector<PoseTrial> trials;
};

struct CalibProblem {
    std::string id;  /* e.g. "calib brown 20v 0.5px" */
    vvs_model model; /* model of the truth: BROWN or RADIAL */
    int views;
    double noise_px;
    vvs_camera truth;
    std::vector<vvs_pose> poses;              /* truth, per view */
    std::vector<std::vector<vvs_point>> pts;  /* per view */
};

PoseProblem make_pose_problem(bool planar, int n, int trials);
CalibProblem make_calib_problem(vvs_model model, int views, double noise_px);

/* ---- geometry helpers (problems.cpp) ---------------------------------- */

/* angle of Ra^T Rb in radians, accurate near 0 (atan2 form) */
double rot_angle(const vvs_mat3 &a, const vvs_mat3 &b);
double dist3(const vvs_vec3 &a, const vvs_vec3 &b);
double norm3(const vvs_vec3 &a);

/* ---- one run ------------------------------------------------------------ */

struct Record {
    std::string cell, contender;
    std::string pair;     /* the vvs contender this peer is compared with ("" for vvs) */
    std::string family;   /* pose-guess, pose-noguess, calib-brown, calib-radial */
    int calls = 0;        /* calls per pass (trials) */
    int passes = 0;
    double t_med_ns = NAN;
    int fails = 0;        /* failed / flipped calls of the last pass */
    double rot_deg = NAN, trans_mm = NAN, rms_px = NAN;
    double dmin = NAN;    /* pose: max distance to the reference minimum; calib: max rel.
                             parameter difference to the paired vvs minimum */
    double drms = NAN;    /* RMS - RMS of the paired vvs result (calib), px */
    double frel = NAN;    /* max relative error of px py u0 v0 (calib) */
    double krel = NAN;    /* relative error of the first distortion coefficient */
    std::string note;
};

struct Run {
    std::string cell, contender, pair, family;
    int calls = 0;
    std::function<void(int)> prepare; /* untimed: reset the state of call i */
    std::function<void(int)> call;    /* measured */
    std::function<void(Record &)> score;
    bool skip = false;                /* not run (reason in skip_note) */
    std::string skip_note;
};

/* contenders (pose.cpp, calib.cpp): append the runs of one cell */
void pose_runs(const PoseProblem &p, bool guess, std::vector<Run> &out);
void calib_runs(const CalibProblem &p, std::vector<Run> &out);

/* names */
extern const char *const VVS_GUESS, *const VVS_NOGUESS;
extern const char *const VVS_BROWN, *const VVS_RADIAL, *const VVS_PERSP;

/* ---- report (report.cpp) -------------------------------------------- */
struct CgRow {
    double instr = NAN; /* per call */
    int calls = 0;
    std::string note;   /* "" measured, else why estimated / skipped */
};

int report_main(const std::string &times_tsv, const std::string &cg_tsv,
                const std::string &cg_dir, const std::string &md_out,
                const std::string &machine, const std::string &command, bool strict);

std::vector<Record> read_records(const std::string &path);
void write_record(FILE *f, const Record &r);

} // namespace bench

#endif
