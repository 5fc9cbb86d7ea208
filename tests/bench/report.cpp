/* report.cpp - merge the wall-time records, the callgrind dumps and the
 * accuracy figures into one table with the vvs/peer ratios, the growth
 * exponents of calibration cost against views and the targets.
 *
 * Instructions per call = the dump's totals / the calls measured.  A run
 * not measured under callgrind (predicted too slow for the bench's time
 * budget) gets an estimate, marked "~": its median wall time times the
 * instructions per nanosecond of the same contender in its largest measured
 * cell of the same family.  Growth exponents use measured points only.
 */
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <sys/utsname.h>
#include <unistd.h>

#include <opencv2/core/version.hpp>
#include <visp3/core/vpConfig.h>

#include "bench.hpp"

namespace bench {

/* ---- records ---------------------------------------------------------------- */

static std::string num(double v)
{
    if (std::isnan(v))
        return "nan";
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

void write_record(FILE *f, const Record &r)
{
    std::fprintf(f, "%s\t%s\t%s\t%s\t%d\t%d\t%s\t%d\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", r.cell.c_str(),
                 r.contender.c_str(), r.pair.c_str(), r.family.c_str(), r.calls, r.passes, num(r.t_med_ns).c_str(),
                 r.fails, num(r.rot_deg).c_str(), num(r.trans_mm).c_str(), num(r.rms_px).c_str(),
                 num(r.dmin).c_str(), num(r.drms).c_str(), num(r.frel).c_str(), num(r.krel).c_str(), r.note.c_str());
}

static std::vector<std::string> split_tab(const std::string &s)
{
    std::vector<std::string> v;
    size_t a = 0;
    for (;;) {
        size_t b = s.find('\t', a);
        v.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
        if (b == std::string::npos)
            break;
        a = b + 1;
    }
    return v;
}

static double dnum(const std::string &s) { return s == "nan" || s.empty() ? NAN : std::atof(s.c_str()); }

std::vector<Record> read_records(const std::string &path)
{
    std::vector<Record> out;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        auto v = split_tab(line);
        if (v.size() < 16)
            continue;
        Record r;
        r.cell = v[0];
        r.contender = v[1];
        r.pair = v[2];
        r.family = v[3];
        r.calls = std::atoi(v[4].c_str());
        r.passes = std::atoi(v[5].c_str());
        r.t_med_ns = dnum(v[6]);
        r.fails = std::atoi(v[7].c_str());
        r.rot_deg = dnum(v[8]);
        r.trans_mm = dnum(v[9]);
        r.rms_px = dnum(v[10]);
        r.dmin = dnum(v[11]);
        r.drms = dnum(v[12]);
        r.frel = dnum(v[13]);
        r.krel = dnum(v[14]);
        r.note = v[15];
        out.push_back(r);
    }
    return out;
}

/* ---- callgrind dumps ------------------------------------------------------- */

static std::map<std::string, double> read_dumps(const std::string &dir)
{
    std::map<std::string, double> tot; /* label -> instructions */
    DIR *d = opendir(dir.c_str());
    if (!d)
        return tot;
    while (struct dirent *e = readdir(d)) {
        if (std::strncmp(e->d_name, "callgrind.out", 13) != 0)
            continue;
        std::ifstream in(dir + "/" + e->d_name);
        std::string line, label;
        double t = NAN;
        while (std::getline(in, line)) {
            static const char trig[] = "desc: Trigger: Client Request: ";
            if (line.compare(0, sizeof trig - 1, trig) == 0)
                label = line.substr(sizeof trig - 1);
            else if (line.compare(0, 8, "totals: ") == 0)
                t = std::atof(line.c_str() + 8);
            else if (line.compare(0, 9, "summary: ") == 0 && std::isnan(t))
                t = std::atof(line.c_str() + 9);
        }
        if (!label.empty() && !std::isnan(t))
            tot[label] = t;
    }
    closedir(d);
    return tot;
}

/* ---- formatting ---------------------------------------------------------------- */

static std::string fmt_si(double v, const char *unit)
{
    if (std::isnan(v))
        return "-";
    char b[48];
    double a = std::fabs(v);
    if (a >= 1e9)
        std::snprintf(b, sizeof b, "%.3g G%s", v / 1e9, unit);
    else if (a >= 1e6)
        std::snprintf(b, sizeof b, "%.3g M%s", v / 1e6, unit);
    else if (a >= 1e3)
        std::snprintf(b, sizeof b, "%.3g k%s", v / 1e3, unit);
    else
        std::snprintf(b, sizeof b, "%.3g %s", v, unit);
    return b;
}

static std::string fmt_time(double ns)
{
    if (std::isnan(ns))
        return "-";
    char b[48];
    if (ns >= 1e9)
        std::snprintf(b, sizeof b, "%.3g s", ns / 1e9);
    else if (ns >= 1e6)
        std::snprintf(b, sizeof b, "%.3g ms", ns / 1e6);
    else
        std::snprintf(b, sizeof b, "%.3g us", ns / 1e3);
    return b;
}

static std::string fmt_g(double v, const char *f = "%.3g")
{
    if (std::isnan(v))
        return "-";
    char b[48];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

static std::string fmt_ratio(double v)
{
    if (std::isnan(v))
        return "-";
    char b[48];
    if (v < 1 && v > 0)
        std::snprintf(b, sizeof b, "%.3g (1/%.3g)", v, 1.0 / v);
    else
        std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

/* a note fit for one markdown table cell */
static std::string cell_note(const std::string &n)
{
    std::string o;
    for (char c : n)
        o += c == '|' ? '/' : (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    while (!o.empty() && o.back() == ' ')
        o.pop_back();
    if (o.size() > 90)
        o = o.substr(0, 87) + "...";
    return o.empty() ? o : " " + o;
}

static double lsq_slope(const std::vector<std::pair<double, double>> &xy)
{
    if (xy.size() < 2)
        return NAN;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = (double)xy.size();
    for (auto &p : xy) {
        double x = std::log(p.first), y = std::log(p.second);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

static std::string shell(const char *cmd)
{
    std::string out;
    FILE *p = popen(cmd, "r");
    if (!p)
        return out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p))
        out += buf;
    pclose(p);
    while (!out.empty() && (out.back() == '\n' || out.back() == ' '))
        out.pop_back();
    return out;
}

/* ---- the report ---------------------------------------------------------------- */

struct Row {
    Record r;
    double instr = NAN;
    bool est = false;     /* instr estimated from wall time */
    std::string cg_note;
};

int report_main(const std::string &times_tsv, const std::string &cg_tsv, const std::string &cg_dir,
                const std::string &md_out, const std::string &machine_in, const std::string &command,
                bool strict)
{
    std::vector<Row> rows;
    for (const Record &r : read_records(times_tsv))
        rows.push_back(Row{r, NAN, false, ""});
    if (rows.empty()) {
        std::fprintf(stderr, "vvsbench report: no records in %s\n", times_tsv.c_str());
        return 1;
    }
    std::map<std::string, size_t> idx;
    for (size_t i = 0; i < rows.size(); i++)
        idx[rows[i].r.cell + "|" + rows[i].r.contender] = i;

    /* instructions */
    std::map<std::string, double> dumps = read_dumps(cg_dir);
    if (!cg_tsv.empty()) {
        std::ifstream in(cg_tsv);
        std::string line;
        while (std::getline(in, line)) {
            auto v = split_tab(line);
            if (v.size() < 5)
                continue;
            auto it = idx.find(v[1] + "|" + v[2]);
            if (it == idx.end())
                continue;
            Row &w = rows[it->second];
            int calls = std::atoi(v[3].c_str());
            w.cg_note = v[4];
            auto d = dumps.find(v[0]);
            if (calls > 0 && d != dumps.end())
                w.instr = d->second / calls;
        }
    }
    /* estimates for the runs callgrind did not see */
    for (Row &w : rows) {
        if (!std::isnan(w.instr) || !(w.r.t_med_ns > 0))
            continue;
        const Row *best = nullptr;
        for (const Row &o : rows)
            if (o.r.contender == w.r.contender && o.r.family == w.r.family && !std::isnan(o.instr) && !o.est &&
                o.r.t_med_ns > 0 && (!best || o.r.t_med_ns > best->r.t_med_ns))
                best = &o;
        if (best) {
            w.instr = w.r.t_med_ns * best->instr / best->r.t_med_ns;
            w.est = true;
        }
    }
    auto find = [&](const std::string &cell, const std::string &cont) -> const Row * {
        auto it = idx.find(cell + "|" + cont);
        return it == idx.end() ? nullptr : &rows[it->second];
    };

    /* machine, versions, libraries */
    std::string machine = machine_in;
    if (machine.empty()) {
        struct utsname u;
        uname(&u);
        std::string cpu = shell("grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'");
        long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
        char host[128] = "";
        gethostname(host, sizeof host - 1);
        machine = std::string(host) + ": " + cpu + ", " + std::to_string(ncpu) + " CPUs, Linux " + u.release;
    }
    std::string libs;
    {
        char exe[4096];
        ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (k > 0) {
            exe[k] = 0;
            libs = shell(("ldd '" + std::string(exe) +
                          "' | grep -E 'libblas|liblapack|libopenblas|libmkl|libtbb|libgomp' | awk '{print $3}' "
                          "| xargs -r readlink -f | tr '\\n' ' '")
                             .c_str());
        }
    }
    char when[64];
    std::time_t now = std::time(nullptr);
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));

    std::ostringstream md;
    md << "# vvs benchmark against OpenCV and ViSP\n\n";
    md << "- made by: `" << (command.empty() ? "make bench" : command) << "` on " << when << "\n";
    md << "- machine: " << machine << "\n";
    md << "- **instruction counts and medians on a shared machine**: wall times move with the other "
          "jobs on it; the callgrind instruction counts (instructions of the measured calls only, "
          "`valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no`, collection toggled "
          "around each call) are the repeatable figure.\n";
    md << "- peers: OpenCV " << CV_VERSION << ", ViSP " << VISP_VERSION_MAJOR << "." << VISP_VERSION_MINOR << "."
       << VISP_VERSION_PATCH << " (Debian packages), single-threaded (`cv::setNumThreads(0)`, "
          "OMP_NUM_THREADS=1); BLAS/LAPACK and threading libraries linked: " << libs << "\n";
    md << "- vvs: double precision, the library's own -O2 build; ratios are vvs / peer (below 1: vvs "
          "is cheaper). `~` marks an instruction count estimated from wall time (run too slow for "
          "callgrind within the bench's time budget, see tests/bench/report.cpp).\n";
    md << "- pose: 640x480 perspective camera, 0.5 px noise, " << (rows.empty() ? 0 : rows[0].r.calls)
       << " poses per cell (tilts 10-45 deg); figures are medians over the poses, `dmin` the largest "
          "distance to the reference minimum (max of rotation in rad and |dt|/|t|), `fail` the "
          "calls that errored or ended > 10 deg / 20 % from the truth (flips).\n";
    md << "- calibration: 9x6 board, tilts 10-45 deg, one data set per cell; `f,c rel` = max relative "
          "error of px py u0 v0, `k rel` = relative error of k1 (brown) / Kd (radial), rot/mm = worst "
          "view, `dRMS` and `dmin` against the paired vvs result (same model: the same minimum is "
          "expected).\n\n";

    /* ---- targets ---- */
    std::ostringstream tg;
    std::vector<std::string> misses;
    auto verdict = [&](bool ok, const std::string &what) {
        if (!ok)
            misses.push_back(what);
        return ok ? "met" : "**MISSED**";
    };
    tg << "## Targets of issue 3\n\n| target | measured | verdict |\n| --- | --- | --- |\n";
    for (const char *tgt : {"board", "rig"})
        for (int n : {54, 192}) {
            std::string cell = std::string("pose ") + tgt + " N=" + std::to_string(n);
            const Row *v = find(cell, VVS_GUESS), *c = find(cell, "cv ITERATIVE+guess");
            if (!v || !c)
                continue;
            double ratio = v->instr / c->instr;
            std::ostringstream m;
            m << "instr ratio " << fmt_ratio(ratio) << " (" << fmt_si(v->instr, "") << " vs " << fmt_si(c->instr, "")
              << "); dmin vvs " << fmt_g(v->r.dmin) << ", ITERATIVE " << fmt_g(c->r.dmin);
            bool ok = ratio <= 1.0 / 20.0 && v->r.dmin <= 1e-9 && v->r.fails == 0;
            tg << "| pose with guess, " << cell.substr(5) << ": <= 1/20 of ITERATIVE+guess, same minimum to 1e-9 | "
               << m.str() << " | " << verdict(ok, "pose with guess " + cell.substr(5) + ": " + m.str()) << " |\n";
        }
    for (const char *tgt : {"board", "rig"})
        for (const char *peer : {"cv IPPE", "cv SQPNP"}) {
            if (std::strcmp(tgt, "rig") == 0 && std::strcmp(peer, "cv IPPE") == 0)
                continue;
            double worst = 0;
            int worst_n = 0, fails = 0, cells = 0;
            double dmax = 0;
            for (int n : kPoseNList()) {
                std::string cell = std::string("pose ") + tgt + " N=" + std::to_string(n);
                const Row *v = find(cell, VVS_NOGUESS), *p = find(cell, peer);
                if (!v || !p)
                    continue;
                cells++;
                fails += v->r.fails;
                if (v->r.fails == v->r.calls)
                    continue; /* no cost to compare: counted as failures */
                double r = v->instr / p->instr;
                if (!(r <= worst)) {
                    worst = r;
                    worst_n = n;
                }
                if (!std::isnan(v->r.dmin))
                    dmax = std::max(dmax, v->r.dmin);
            }
            if (!cells)
                continue;
            std::ostringstream m;
            m << "worst instr ratio " << fmt_ratio(worst) << " at N=" << worst_n << "; vvs fails/flips " << fails
              << "; vvs dmin <= " << fmt_g(dmax);
            bool ok = worst < 1.0 && fails == 0 && dmax <= 1e-6;
            tg << "| pose without guess, " << tgt << ": fewer instructions than " << peer
               << " at every N, no flips, iterative accuracy | " << m.str() << " | "
               << verdict(ok, std::string("pose without guess ") + tgt + " vs " + peer + ": " + m.str()) << " |\n";
        }
    for (const char *nz : {"0.1px", "0.5px"}) {
        std::string cell = std::string("calib brown 20v ") + nz;
        const Row *v = find(cell, VVS_BROWN), *c = find(cell, "cv calibrateCamera");
        if (v && c) {
            double ratio = v->instr / c->instr;
            std::ostringstream m;
            m << "instr ratio " << fmt_ratio(ratio) << " (" << fmt_si(v->instr, "") << " vs "
              << (c->est ? "~" : "") << fmt_si(c->instr, "") << ")";
            tg << "| calibration 20 views " << nz << ": <= 1/50 of calibrateCamera | " << m.str() << " | "
               << verdict(ratio <= 1.0 / 50.0, "calibration 20 views " + std::string(nz) + ": " + m.str()) << " |\n";
        }
    }
    {
        /* growth exponent of vvs calibration and RMS agreement */
        for (const char *model : {"brown", "radial"})
            for (const char *nz : {"0.1px", "0.5px"}) {
                std::vector<std::pair<double, double>> xy;
                for (int v : kViewsList()) {
                    const Row *w = find(std::string("calib ") + model + " " + std::to_string(v) + "v " + nz,
                                        model[0] == 'b' ? VVS_BROWN : VVS_RADIAL);
                    if (w && !w->est && w->instr > 0)
                        xy.emplace_back(v, w->instr);
                }
                if (xy.size() < 2)
                    continue;
                double s = lsq_slope(xy);
                std::ostringstream m;
                m << "exponent " << fmt_g(s, "%.3f") << " over " << (int)xy.front().first << "-"
                  << (int)xy.back().first << " views";
                tg << "| vvs calibration growth, " << model << " " << nz << ": exponent <= 1.15 | " << m.str() << " | "
                   << verdict(s <= 1.15, std::string("calibration growth ") + model + " " + nz + ": " + m.str())
                   << " |\n";
            }
        double worst = 0;
        std::string where;
        int cells = 0;
        for (const Row &w : rows)
            if (w.r.contender == "cv calibrateCamera" && !std::isnan(w.r.drms)) {
                cells++;
                if (std::fabs(w.r.drms) >= worst) {
                    worst = std::fabs(w.r.drms);
                    where = w.r.cell;
                }
            }
        if (cells) {
            std::ostringstream m;
            m << "worst |RMS(cv) - RMS(vvs)| " << fmt_g(worst) << " px (" << where << "), " << cells << " cells";
            tg << "| calibration brown: same RMS as OpenCV within 1e-6 px | " << m.str() << " | "
               << verdict(worst <= 1e-6, "calibration RMS agreement: " + m.str()) << " |\n";
        }
    }
    if (misses.empty())
        tg << "\nAll targets measured here are met.\n\n";
    else {
        tg << "\n**Missed targets** (" << misses.size() << "):\n\n";
        for (auto &s : misses)
            tg << "- " << s << "\n";
        tg << "\n";
    }
    md << tg.str();

    /* ---- key pose ratios at a glance ---- */
    {
        struct Col {
            const char *tgt, *vvs, *peer;
        };
        const Col cols[] = {{"board", VVS_GUESS, "cv ITERATIVE+guess"}, {"rig", VVS_GUESS, "cv ITERATIVE+guess"},
                            {"board", VVS_NOGUESS, "cv IPPE"},           {"board", VVS_NOGUESS, "cv SQPNP"},
                            {"rig", VVS_NOGUESS, "cv SQPNP"},            {"board", VVS_NOGUESS, "cv EPNP"},
                            {"rig", VVS_NOGUESS, "cv EPNP"}};
        md << "## Pose: vvs / peer instructions per call at a glance\n\n| N |";
        for (const Col &c : cols)
            md << " " << c.tgt << ": " << (c.vvs == VVS_GUESS ? "solve" : "estimate") << " / " << c.peer << " |";
        md << "\n| --- |";
        for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++)
            md << " --- |";
        md << "\n";
        for (int n : kPoseNList()) {
            md << "| " << n << " |";
            for (const Col &c : cols) {
                std::string cell = std::string("pose ") + c.tgt + " N=" + std::to_string(n);
                const Row *v = find(cell, c.vvs), *p = find(cell, c.peer);
                if (!v || !p)
                    md << " - |";
                else if (v->r.fails == v->r.calls)
                    md << " vvs failed |";
                else
                    md << " " << fmt_g(v->instr / p->instr, "%.3f") << " |";
            }
            md << "\n";
        }
        md << "\n";
    }

    /* ---- growth exponents, every contender ---- */
    md << "## Growth of calibration cost with views\n\n"
          "Least-squares slope of log(cost) against log(views) over the measured cells "
          "(instructions: callgrind cells only; time: every timed cell).\n\n"
          "| series | contender | exponent (instructions) | views | exponent (time) | views |\n"
          "| --- | --- | --- | --- | --- | --- |\n";
    {
        std::vector<std::string> series;
        for (const Row &w : rows)
            if (w.r.family.rfind("calib", 0) == 0) {
                size_t a = w.r.cell.find(' ', 6), b = w.r.cell.rfind(' ');
                std::string s = w.r.cell.substr(6, a - 6) + w.r.cell.substr(b) + "|" + w.r.contender;
                if (std::find(series.begin(), series.end(), s) == series.end())
                    series.push_back(s);
            }
        for (const std::string &s : series) {
            size_t bar = s.find('|');
            std::string head = s.substr(0, bar), cont = s.substr(bar + 1);
            std::string model = head.substr(0, head.find(' ')), nz = head.substr(head.find(' ') + 1);
            std::vector<std::pair<double, double>> xi, xt;
            for (int v : kViewsList()) {
                const Row *w = find("calib " + model + " " + std::to_string(v) + "v " + nz, cont);
                if (!w)
                    continue;
                if (!w->est && w->instr > 0)
                    xi.emplace_back(v, w->instr);
                if (w->r.t_med_ns > 0)
                    xt.emplace_back(v, w->r.t_med_ns);
            }
            auto span = [](const std::vector<std::pair<double, double>> &x) {
                return x.empty() ? std::string("-")
                                 : std::to_string((int)x.front().first) + "-" + std::to_string((int)x.back().first);
            };
            md << "| " << head << " | " << cont << " | " << fmt_g(lsq_slope(xi), "%.3f") << " | " << span(xi) << " | "
               << fmt_g(lsq_slope(xt), "%.3f") << " | " << span(xt) << " |\n";
        }
        md << "\n";
    }

    md << "## Notes\n\n"
          "- Every contender of a cell solves the same point sets (tests/bench/problems.cpp, fixed "
          "splitmix64 seeds), every coordinate rounded to float first because cv::calibrateCamera "
          "works on float points. Pose: N below the target's size takes the first N points of a "
          "fixed shuffle, N above it repeats the shuffle with fresh noise.\n"
          "- `dmin` floor: the reference minimum (cv::solvePnPRefineLM from the truth, 200 "
          "iterations, DBL_EPSILON) reproduces itself only to about 1e-10 (a second 200 iterations "
          "move it by up to 1e-10, a tight vvs solve from it by up to 3e-10 on the board), so pose "
          "dmin values around 1e-10..1e-9 mean \"at the minimum to the resolution of the cost\".\n"
          "- ViSP's vpPose minimises the error in normalised coordinates (pixel error / px, / py) "
          "and stops when the squared error changes by < 1e-8: its minimum differs from the pixel "
          "one by ~1e-6 here (px != py), which is its `dmin`.\n"
          "- Brown: vvs and calibrateCamera fit the same nine parameters to the same cost. The RMS "
          "of both is recomputed here with cv::projectPoints at each one's parameters; the RMS "
          "cv::calibrateCamera returns is off that by up to a few 1e-7 px (see its notes). Their "
          "parameters differ by ~1e-5 along the k2/k3 valley where the cost is flat to 1e-10 px.\n"
          "- Radial: ViSP's distortion is not the paper's. VIRTUAL_VS_DIST fits kud "
          "(u = u0 + px x (1 + kud r^2), r on normalised coordinates) and kdu (u = u0 + px x - kdu "
          "(u~^2/px^2 + v~^2/py^2) u~ at the observed pixel) at once and minimises the mean of both "
          "residuals; the kdu half is the paper's model up to normalisation (Kd = -kdu / (px py) "
          "when px = py). Its RMS here is under the kdu model, its `k rel` uses -kdu / (px py); it "
          "is not expected at vvs radial's minimum. VIRTUAL_VS and vvs perspective are the same "
          "pinhole model and cost: the same minimum is expected (the fit is poor by design on "
          "distorted data). ViSP starts from px = py = 600 at the image centre (it has no "
          "multi-view linear initialisation), uses a gain of 0.25 and a pseudo-inverse of the full "
          "2N x (6 views + 4) matrix per iteration, hence its views^3 growth; cells it would spend "
          "more than BENCH_MAX_CALL_S on are skipped.\n"
          "- `iter` in the vvs notes: VVS iterations reported by vvs (accepted and refused steps; "
          "for vvs_calibrate both stages).\n\n";

    /* ---- the tables ---- */
    auto pose_table = [&](const std::string &family, const std::string &title) {
        md << "## " << title << "\n\n"
           << "| cell | contender | time/call | instr/call | vvs/peer instr | vvs/peer time | rot deg | mm | RMS px "
              "| dmin | fail |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const Row &w : rows) {
            if (w.r.family != family)
                continue;
            const Row *v = w.r.pair.empty() ? nullptr : find(w.r.cell, w.r.pair);
            std::string ri = v ? fmt_ratio(v->instr / w.instr) : "-", rt = v ? fmt_ratio(v->r.t_med_ns / w.r.t_med_ns) : "-";
            if (v && (w.est || v->est))
                ri = "~" + ri;
            if (v && v->r.fails == v->r.calls)
                ri = rt = "(vvs failed)";
            md << "| " << w.r.cell.substr(5) << " | " << (w.r.pair.empty() ? "**" + w.r.contender + "**" : w.r.contender)
               << " | " << fmt_time(w.r.t_med_ns) << " | " << (w.est ? "~" : "") << fmt_si(w.instr, "") << " | " << ri
               << " | " << rt << " | " << fmt_g(w.r.rot_deg, "%.4f") << " | " << fmt_g(w.r.trans_mm, "%.3f") << " | "
               << fmt_g(w.r.rms_px, "%.4f") << " | " << fmt_g(w.r.dmin, "%.2g") << " | " << w.r.fails << "/"
               << w.r.calls << cell_note(w.r.note) << " |\n";
        }
        md << "\n";
    };
    pose_table("pose-guess", "Pose with a guess (truth rotated 5 deg, shifted 5 %)");
    pose_table("pose-noguess", "Pose without a guess");
    for (const char *fam : {"calib-brown", "calib-radial"}) {
        md << "## Calibration, " << (fam[6] == 'b' ? "brown data (OpenCV's model)" : "radial data (the paper's model)")
           << "\n\n| cell | contender | time/call | instr/call | vvs/peer instr | vvs/peer time | f,c rel | k rel "
              "| rot deg | mm | RMS px | dRMS px | dmin | fail |\n"
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const Row &w : rows) {
            if (w.r.family != fam)
                continue;
            const Row *v = w.r.pair.empty() ? nullptr : find(w.r.cell, w.r.pair);
            std::string ri = v ? fmt_ratio(v->instr / w.instr) : "-", rt = v ? fmt_ratio(v->r.t_med_ns / w.r.t_med_ns) : "-";
            if (v && (w.est || v->est))
                ri = "~" + ri;
            if (v && v->r.fails > 0)
                ri = rt = "(vvs failed)";
            std::string fail = w.r.passes == 0 ? "-" : std::to_string(w.r.fails);
            md << "| " << w.r.cell.substr(6) << " | " << (w.r.pair.empty() ? "**" + w.r.contender + "**" : w.r.contender)
               << " | " << fmt_time(w.r.t_med_ns) << " | " << (w.est ? "~" : "") << fmt_si(w.instr, "") << " | " << ri
               << " | " << rt << " | " << fmt_g(w.r.frel, "%.2e") << " | " << fmt_g(w.r.krel, "%.2e") << " | "
               << fmt_g(w.r.rot_deg, "%.4f") << " | " << fmt_g(w.r.trans_mm, "%.3f") << " | "
               << fmt_g(w.r.rms_px, "%.6f") << " | " << fmt_g(w.r.drms, "%.2e") << " | " << fmt_g(w.r.dmin, "%.2e")
               << " | " << fail << cell_note(w.r.note) << " |\n";
        }
        md << "\n";
    }
    std::string text = md.str();
    std::fwrite(text.data(), 1, text.size(), stdout);
    if (!md_out.empty()) {
        FILE *f = std::fopen(md_out.c_str(), "w");
        if (!f) {
            std::perror(md_out.c_str());
            return 1;
        }
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    if (strict) {
        int bad = 0;
        for (const Row &w : rows)
            if (w.r.pair.empty() && (w.r.fails > 0 || std::isnan(w.instr) || w.est)) {
                std::fprintf(stderr, "bench: vvs run %s / %s: %d failures, instr %s\n", w.r.cell.c_str(),
                             w.r.contender.c_str(), w.r.fails, fmt_si(w.instr, "").c_str());
                bad++;
            }
        if (bad)
            return 1;
    }
    return 0;
}

} // namespace bench
