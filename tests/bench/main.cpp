/* main.cpp - the bench driver.
 *
 *   vvsbench time   [--smoke] [--filter S] --out times.tsv
 *       wall-clock medians and accuracy, no valgrind
 *   vvsbench cg     [--smoke] [--filter S] --times times.tsv --out cg.tsv
 *       under valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no:
 *       one dump per run (label R<k>), instructions of the measured calls only
 *   vvsbench report --times times.tsv --cg cg.tsv --cgdir DIR --md results.md
 *                   [--machine LABEL] [--command CMD] [--strict]
 *       merges both, prints the table with the vvs/peer ratios and writes it;
 *       --strict: exit 1 when a vvs run failed or has no instruction count
 *
 * Knobs (environment): BENCH_TRIALS (pose calls per cell, default 16),
 * BENCH_MAX_CALL_S (time mode: calibration runs predicted slower than this
 * per call are skipped, default 45), BENCH_CG_RUN_S (cg mode: a run whose
 * callgrind time is predicted above this is cut to fewer calls, or, for
 * a single-call calibration, left to the report's estimate; default 30;
 * the smallest cell of each calibration series is measured anyway when
 * predicted below BENCH_CG_ANCHOR_S, default 120; with --smoke 8 and 0),
 * BENCH_CG_SLOWDOWN (callgrind / native time ratio used for that
 * prediction, default 40).
 *
 * In cg mode instrumentation is switched on once, before the first cell, and
 * stays on (switching it off and on again per run re-translates all the code
 * and cost ~0.2 s a run); only the collection is toggled, around each call.
 */
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <opencv2/core.hpp>
#include <valgrind/callgrind.h>

#include "peers.hpp"

static_assert(sizeof(vvs_real) == sizeof(double), "the bench compares double-precision vvs");

namespace bench {

double median(std::vector<double> v)
{
    if (v.empty())
        return NAN;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double env_num(const char *name, double def)
{
    const char *s = std::getenv(name);
    return s && *s ? std::atof(s) : def;
}

/* ---- the cells ---------------------------------------------------------- */


struct Options {
    bool smoke = false;
    std::string filter;
};

/* Calls fn(problem-holder, runs) for each cell in a fixed order. */
struct Cell {
    std::shared_ptr<void> problem; /* keeps the problem alive for the runs */
    std::vector<Run> runs;
};

template <class F> static void for_each_cell(const Options &o, F fn)
{
    int trials = (int)env_num("BENCH_TRIALS", 16);
    for (int planar = 1; planar >= 0; planar--)
        for (int n : kPoseNList()) {
            if (o.smoke && !((planar && n == 54) || (!planar && n == 192)))
                continue;
            auto p = std::make_shared<PoseProblem>(make_pose_problem(planar != 0, n, trials));
            if (!o.filter.empty() && p->id.find(o.filter) == std::string::npos)
                continue;
            Cell c;
            c.problem = p;
            pose_runs(*p, true, c.runs);
            pose_runs(*p, false, c.runs);
            fn(c);
        }
    for (vvs_model m : {VVS_MODEL_BROWN, VVS_MODEL_RADIAL})
        for (double noise : kNoiseList())
            for (int v : kViewsList()) {
                if (o.smoke && !(v == 5 && noise == 0.5))
                    continue;
                auto p = std::make_shared<CalibProblem>(make_calib_problem(m, v, noise));
                if (!o.filter.empty() && p->id.find(o.filter) == std::string::npos)
                    continue;
                Cell c;
                c.problem = p;
                calib_runs(*p, c.runs);
                fn(c);
            }
}

static std::string key(const std::string &cell, const std::string &contender) { return cell + "|" + contender; }

/* calibration cost history per contender and series: (views, seconds) */
static std::string series_of(const std::string &cell, const std::string &contender)
{
    /* "calib brown 20v 0.5px" -> "calib brown 0.5px|contender" */
    size_t a = cell.find(' ', 6), b = cell.rfind(' ');
    return cell.substr(0, a) + cell.substr(b) + "|" + contender;
}
static int views_of(const std::string &cell) { return std::atoi(cell.c_str() + cell.find(' ', 6) + 1); }

/* ---- mode time ------------------------------------------------------------ */

static int mode_time(const Options &o, const std::string &out)
{
    FILE *f = std::fopen(out.c_str(), "w");
    if (!f) {
        std::perror(out.c_str());
        return 1;
    }
    const double max_call_s = env_num("BENCH_MAX_CALL_S", 45);
    std::map<std::string, std::vector<std::pair<int, double>>> hist;
    using clk = std::chrono::steady_clock;
    for_each_cell(o, [&](Cell &c) {
        for (Run &r : c.runs) {
            Record rec;
            rec.cell = r.cell;
            rec.contender = r.contender;
            rec.pair = r.pair;
            rec.family = r.family;
            rec.calls = r.calls;
            bool calib = r.family.rfind("calib", 0) == 0;
            if (calib) {
                auto &h = hist[series_of(r.cell, r.contender)];
                int v = views_of(r.cell);
                if (!h.empty()) {
                    double slope = 2.0;
                    if (h.size() >= 2) {
                        auto a = h[h.size() - 2], b = h.back();
                        slope = std::log(b.second / a.second) / std::log((double)b.first / a.first);
                        slope = std::min(4.0, std::max(1.0, slope));
                    }
                    double pred = h.back().second * std::pow((double)v / h.back().first, slope);
                    if (pred > max_call_s) {
                        char buf[128];
                        std::snprintf(buf, sizeof buf, "skipped: predicted %.0f s per call > BENCH_MAX_CALL_S=%.0f",
                                      pred, max_call_s);
                        rec.note = buf;
                        rec.passes = 0;
                        write_record(f, rec);
                        std::fprintf(stderr, "%-26s %-26s %s\n", r.cell.c_str(), r.contender.c_str(), buf);
                        continue;
                    }
                }
            }
            const double budget = calib ? 1.5 : 0.25;
            const int max_passes = calib ? 9 : 400, min_passes = calib ? 1 : 3;
            std::vector<double> first, samples;
            double spent = 0;
            int pass = 0;
            for (; pass < max_passes + 1; pass++) {
                std::vector<double> &dst = pass == 0 ? first : samples;
                for (int i = 0; i < r.calls; i++) {
                    r.prepare(i);
                    auto t0 = clk::now();
                    r.call(i);
                    auto t1 = clk::now();
                    double ns = (double)std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
                    dst.push_back(ns);
                    spent += ns * 1e-9;
                }
                if (pass >= min_passes && spent > budget)
                    break;
                if (calib && pass == 0 && spent > budget)
                    break; /* one slow call: it is the measurement */
            }
            rec.passes = samples.empty() ? 1 : pass;
            rec.t_med_ns = median(samples.empty() ? first : samples);
            r.score(rec);
            if (calib)
                hist[series_of(r.cell, r.contender)].emplace_back(views_of(r.cell), rec.t_med_ns * 1e-9);
            write_record(f, rec);
            std::fflush(f);
            std::fprintf(stderr, "%-26s %-26s %12.1f us  fails %d/%d%s%s\n", r.cell.c_str(), r.contender.c_str(),
                         rec.t_med_ns * 1e-3, rec.fails, calib ? 1 : rec.calls, rec.note.empty() ? "" : "  ",
                         rec.note.c_str());
        }
    });
    std::fclose(f);
    return 0;
}

/* ---- mode cg ---------------------------------------------------------------- */

static int mode_cg(const Options &o, const std::string &times, const std::string &out)
{
    std::map<std::string, Record> tm;
    for (const Record &r : read_records(times))
        tm[key(r.cell, r.contender)] = r;
    FILE *f = std::fopen(out.c_str(), "w");
    if (!f) {
        std::perror(out.c_str());
        return 1;
    }
    if (!RUNNING_ON_VALGRIND)
        std::fprintf(stderr, "vvsbench cg: not running under valgrind; the dumps will be missing\n");
    /* the smoke subset stays quick: no multi-second peer run under callgrind */
    const double run_s = env_num("BENCH_CG_RUN_S", o.smoke ? 8 : 30), slow = env_num("BENCH_CG_SLOWDOWN", 40);
    const double anchor_s = env_num("BENCH_CG_ANCHOR_S", o.smoke ? 0 : 120);
    std::map<std::string, bool> warmed, anchored;
    int label = 0;
    using clk = std::chrono::steady_clock;
    CALLGRIND_START_INSTRUMENTATION;
    for_each_cell(o, [&](Cell &c) {
        for (Run &r : c.runs) {
            auto it = tm.find(key(r.cell, r.contender));
            std::string note;
            int calls = r.calls;
            if (it == tm.end() || !(it->second.t_med_ns > 0)) {
                note = "no wall-time record";
                calls = 0;
            } else {
                double pred = it->second.t_med_ns * 1e-9 * slow * r.calls;
                bool calib1 = r.family.rfind("calib", 0) == 0;
                std::string ser = calib1 ? series_of(r.cell, r.contender) : "";
                if (calib1 && !anchored[ser] && pred <= anchor_s) {
                    /* the smallest cell of a calibration series is measured
                     * anyway: the report's estimates need one anchor */
                    anchored[ser] = true;
                } else if (pred > run_s) {
                    if (r.calls > 1) {
                        calls = std::max(1, (int)(run_s / (it->second.t_med_ns * 1e-9 * slow)));
                        note = "first " + std::to_string(calls) + " calls";
                    } else {
                        calls = 0;
                        char buf[96];
                        std::snprintf(buf, sizeof buf, "not under callgrind (~%.0f s predicted)", pred);
                        note = buf;
                    }
                } else if (calib1) {
                    anchored[ser] = true;
                }
            }
            char lab[32];
            std::snprintf(lab, sizeof lab, "R%d", label++);
            std::fprintf(f, "%s\t%s\t%s\t%d\t%s\n", lab, r.cell.c_str(), r.contender.c_str(), calls, note.c_str());
            std::fflush(f);
            if (calls == 0)
                continue;
            bool calib = r.family.rfind("calib", 0) == 0;
            if (!calib || !warmed[r.contender]) {
                r.prepare(0); /* warm-up, not collected: lazy binding, first allocations */
                r.call(0);
                warmed[r.contender] = true;
            }
            auto t0 = clk::now();
            CALLGRIND_ZERO_STATS;
            for (int i = 0; i < calls; i++) {
                r.prepare(i);
                CALLGRIND_TOGGLE_COLLECT;
                r.call(i);
                CALLGRIND_TOGGLE_COLLECT;
            }
            CALLGRIND_DUMP_STATS_AT(lab);
            double sec = std::chrono::duration<double>(clk::now() - t0).count();
            std::fprintf(stderr, "cg %-6s %-26s %-26s %3d calls %7.2f s (%.0fx native) %s\n", lab, r.cell.c_str(),
                         r.contender.c_str(), calls, sec, sec / (it->second.t_med_ns * 1e-9 * calls), note.c_str());
        }
    });
    std::fclose(f);
    return 0;
}

} // namespace bench

int main(int argc, char **argv)
{
    using namespace bench;
    if (argc < 2) {
        std::fprintf(stderr, "usage: vvsbench time|cg|report [options]  (see tests/bench/main.cpp)\n");
        return 2;
    }
    cv::setNumThreads(0); /* OpenCV sequential: no worker threads */
    std::string mode = argv[1], out, times, cg, cgdir, md, machine, command;
    Options o;
    bool strict = false;
    for (int i = 2; i < argc; i++) {
        std::string a = argv[i];
        auto val = [&](std::string &dst) {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "vvsbench: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            dst = argv[++i];
        };
        if (a == "--smoke")
            o.smoke = true;
        else if (a == "--strict")
            strict = true;
        else if (a == "--filter")
            val(o.filter);
        else if (a == "--out")
            val(out);
        else if (a == "--times")
            val(times);
        else if (a == "--cg")
            val(cg);
        else if (a == "--cgdir")
            val(cgdir);
        else if (a == "--md")
            val(md);
        else if (a == "--machine")
            val(machine);
        else if (a == "--command")
            val(command);
        else {
            std::fprintf(stderr, "vvsbench: unknown option %s\n", a.c_str());
            return 2;
        }
    }
    if (mode == "time" && !out.empty())
        return mode_time(o, out);
    if (mode == "cg" && !out.empty() && !times.empty())
        return mode_cg(o, times, out);
    if (mode == "report" && !times.empty())
        return report_main(times, cg, cgdir, md, machine, command, strict);
    std::fprintf(stderr, "vvsbench: bad arguments for mode %s\n", mode.c_str());
    return 2;
}
