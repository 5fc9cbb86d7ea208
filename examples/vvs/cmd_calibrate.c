/* cmd_calibrate.c - `vvs calibrate`: multi-view calibration from a .pts
 * file, from images of a target, or from views collected from a camera.
 *
 * The correspondences come from one of three places, then take one path:
 * - --points FILE: read as they are;
 * - --target SPEC IMAGE...: the target detected in every image (board.c),
 *   one view per image where it was found;
 * - --target SPEC with --synthetic / --device / --libcamera and --frames N:
 *   N views collected from the stream, near duplicates rejected
 *   (collect.c).
 * Without --intrinsics: vvs_calibrate (linear initialisation, then VVS over
 * all views); guess lines are not needed and not used.  With --intrinsics
 * px,py,u0,v0: those start the intrinsics (distortion at zero), each view
 * starts from its guess line or, without one, from vvs_pose_estimate under
 * the given intrinsics, then vvs_calib_solve.  Views whose RMS error is far
 * above the others' are flagged (vvs_flag_outliers) and, with
 * --drop-outliers, left out of a second solve.  Discs (circle grids found in
 * images, disc lines of a .pts file): a view of discs alone enters that path
 * with their centroids as points, then vvs_calib_solve_discs refines from
 * its result with every view's points and discs (the centroid bias gone).
 * The final solve's quality (vvs_calib_assess: projection uncertainty over
 * the image, coverage, what is missing) joins the report and the JSON;
 * --report DIR draws it (vvs/host/calib_pictures.h).  From a stream each
 * kept view is calibrated with those before it and a line says what is
 * still missing; --until-good stops there once the done rule holds.
 */
#include "cli.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/camfile.h"
#include "scene.h"
#include "source.h"
#include "vvs/host/targetspec.h"
#include "vvs/calib_start.h"
#include "vvs/capture_collect.h"
#include "vvs/host/calib_pictures.h"

static const char usage_head[] =
    "usage: vvs calibrate --points FILE [options]\n"
    "       vvs calibrate --target SPEC IMAGE... [options]\n"
    "       vvs calibrate --target SPEC --frames N (--synthetic | --device DEV |\n"
    "                     --libcamera [ID]) [options]\n"
    "\n"
    "Calibrate a camera from the 2-D/3-D correspondences of one or more views\n"
    "(.pts format), or from images of a target, by virtual visual servoing over\n"
    "all views at once.\n"
    "\n"
    "  --points FILE        correspondences (.pts; '-' reads stdin)\n"
    "  --target SPEC        find this target in the images / frames:\n"
    "                       chessboard:COLSxROWS:SQUARE, e.g. chessboard:9x6:0.025,\n"
    "                       circles:COLSxROWS:SPACING[:RADIUS], acircles:... (each\n"
    "                       disc's image is modelled, not its centroid: vvs/disc.h)\n"
    "  IMAGE...             image files (PGM; JPEG, PNG when built with them), one\n"
    "                       view per image with the target; --images GLOB adds files\n"
    "  --model SPEC         perspective | radial | weng | brown[:SUBSET] |\n"
    "                       fisheye[:FSUBSET]\n"
    "                       SUBSET: k1 | k1k2 | k1k2p1p2 | full (k1 k2 p1 p2 k3) |\n"
    "                       rational (OpenCV's CALIB_RATIONAL_MODEL, k1..k6 p1 p2);\n"
    "                       default " CLI_DEFAULT_MODEL " (brown is brown:k1k2p1p2:\n"
    "                       k3 is rarely observable for ordinary lenses)\n"
    "                       fisheye: OpenCV's cv::fisheye (Kannala-Brandt), for\n"
    "                       lenses past ~120 degrees; FSUBSET: k1 | k1k2 | k1k2k3 |\n"
    "                       full (k1 k2 k3 k4, the default)\n"
    "  --fix NAMES          hold parameters at their initial value, comma-separated:\n"
    "                       px py u0 v0, Kd (radial, weng), g1..g4 (weng),\n"
    "                       k1 k2 p1 p2 k3 (brown), k4 k5 k6 (brown:rational),\n"
    "                       k1 k2 k3 k4 (fisheye)\n"
    "  --tie-aspect         keep py/px at its initial ratio\n"
    "  --intrinsics P       px,py,u0,v0 initial intrinsics (pixels) instead of the\n"
    "                       linear initialisation; views start from their guess line\n"
    "                       or from a pose estimate under P (guess lines are used\n"
    "                       only with --intrinsics)\n"
    "  --max-iter N         iteration budget (default " CLI_STR(VVS_DEFAULT_MAX_ITER) ")\n"
    "  --drop-outliers      solve again without the views flagged as outliers (RMS\n"
    "                       above 3 x the median view RMS and above 0.2 px)\n"
    "  -o, --output FILE    write the camera there, only on success ('-': standard\n"
    "                       output, the report then goes to standard error)\n"
    CLI_FORMAT_HELP
    "  --json               print one JSON object instead of the report\n"
    "  --report DIR         draw the calibration's quality into DIR: coverage,\n"
    "                       projection uncertainty, distortion and residual\n"
    "                       pictures (PNG) and index.md with the numbers\n"
    "\n"
    "Collecting views from a stream:\n"
    "  --frames N           views to collect (1..." CLI_STR(VVS_MAX_VIEWS) ")\n"
    "  --max-frames M       frames to look at, at most (default 50 N)\n"
    "  --min-move PX        a frame whose corners moved less than PX pixels on\n"
    "                       average from a kept view is a near duplicate (default\n"
    "                       5 % of the image diagonal)\n"
    "  --camera FILE        --synthetic: the camera to render with (default the\n"
    "                       640x480 lens of vvs synth, in the --model given)\n"
    "  --until-good         stop collecting once the calibration is good: every\n"
    "                       border region of the image has corners and the\n"
    "                       projection uncertainty at the image corners (1 m)\n"
    "                       is at most --good-px; N of --frames is the cap\n"
    "  --good-px PX         that corner uncertainty, pixels (default 0.2)\n";
static const char usage_tail[] =
    "\n"
    "Exit status: 0 success, 1 the solver failed (report still printed, no file\n"
    "written), 2 bad arguments or input (message on stderr).\n";

/* The arguments as given. */
typedef struct calib_args {
    const char *points, *model, *fix, *intr, *max_iter, *output, *format, *target;
    const char *frames, *max_frames, *min_move, *camera, *report, *good_px;
    int json, tie, drop, until_good;
    src_args src;
} calib_args;

static const cli_option calib_options[] = {
    {"--json", NULL, CLI_FLAG, offsetof(calib_args, json), NULL},
    {"--tie-aspect", NULL, CLI_FLAG, offsetof(calib_args, tie), NULL},
    {"--drop-outliers", NULL, CLI_FLAG, offsetof(calib_args, drop), NULL},
    {"--points", NULL, CLI_VALUE, offsetof(calib_args, points), NULL},
    {"--model", NULL, CLI_VALUE, offsetof(calib_args, model), NULL},
    {"--fix", NULL, CLI_VALUE, offsetof(calib_args, fix), NULL},
    {"--intrinsics", NULL, CLI_VALUE, offsetof(calib_args, intr), NULL},
    {"--max-iter", NULL, CLI_VALUE, offsetof(calib_args, max_iter), NULL},
    {"--output", "-o", CLI_VALUE, offsetof(calib_args, output), NULL},
    {"--format", NULL, CLI_VALUE, offsetof(calib_args, format), NULL},
    {"--target", NULL, CLI_VALUE, offsetof(calib_args, target), NULL},
    {"--frames", NULL, CLI_VALUE, offsetof(calib_args, frames), NULL},
    {"--max-frames", NULL, CLI_VALUE, offsetof(calib_args, max_frames), NULL},
    {"--min-move", NULL, CLI_VALUE, offsetof(calib_args, min_move), NULL},
    {"--camera", NULL, CLI_VALUE, offsetof(calib_args, camera), NULL},
    {"--report", NULL, CLI_VALUE, offsetof(calib_args, report), NULL},
    {"--until-good", NULL, CLI_FLAG, offsetof(calib_args, until_good), NULL},
    {"--good-px", NULL, CLI_VALUE, offsetof(calib_args, good_px), NULL},
};

/* One run. */
typedef struct calib_run {
    const char *cmd;
    calib_args a;
    char **images;            /* IMAGE... then the files of --images */
    int nimages;
    vvs_file_list glob;
    vvs_pts_set *ps;
    vvs_model model;
    uint32_t fix;
    vvs_camfile_format format; /* of -o */
    vvs_solve_opts opts;
    vvs_camera cam, cam0, truth_cam;
    vvs_view *views;          /* each view's points (a view of discs: their centroids) */
    vvs_point *centroids;     /* cli_disc_centroids */
    vvs_pose *poses, *truth_poses;
    vvs_view_report *vrep;
    cli_view_result *vres;
    vvs_image_view_result *imres;
    vvs_real *work;
    size_t work_len;
    vvs_report rep;
    FILE *report_to;
    vvs_err rc;
    vvs_target target;
    vvs_collect_stats cst;
    int *use;
    int32_t n_out, n_drop, has_truth;
    vvs_source src;
    vvs_quality_opts qopts;
    vvs_calib_quality quality; /* of the last solve assessed (live, then final) */
    int has_quality, live_done;
    vvs_real *live_work;       /* the live calibrations of the views kept so far */
    vvs_view *live_views;
    vvs_pose *live_poses;
    char errbuf[256], spec[VVS_TARGETSPEC_MAX_LEN], desc[256];
} calib_run;

/* The discs of the m views index[]: from the point solve's *cam and vp,
 * vvs_calib_solve_discs over each view's points and discs (vvs/disc.h). */
static vvs_err solve_discs(calib_run *r, const int32_t *index, int32_t m, vvs_camera *cam,
                           vvs_pose *vp, vvs_report *rep, vvs_view_report *vr, char *errbuf,
                           size_t errcap)
{
    const vvs_pts_set *ps = r->ps;
    vvs_view *pv = malloc((size_t)m * sizeof *pv);
    vvs_disc_view *dv = malloc((size_t)m * sizeof *dv);
    int32_t i;
    vvs_err rc = VVS_ERR_CAPACITY;
    if (!pv || !dv) {
        snprintf(errbuf, errcap, "out of memory");
    } else {
        for (i = 0; i < m; i++) {
            const vvs_pts_view *v = &ps->views[index[i]];
            pv[i].pts = ps->pts + v->first;
            pv[i].n = v->n;
            dv[i].discs = ps->discs + v->first_disc;
            dv[i].n = v->nd;
        }
        rc = vvs_calib_solve_discs(cam, pv, dv, m, &r->opts, r->work, r->work_len, vp, rep, vr);
        if (rc != VVS_OK)
            snprintf(errbuf, errcap, "calibration from the discs failed: %s", vvs_strerror(rc));
    }
    free(pv);
    free(dv);
    return rc;
}

/* One solve over the views with use[i] set (all when use is NULL):
 * from r->cam0 into *cam, the results of those views scattered into
 * r->poses / r->vrep.  errbuf receives a message on failure. */
static vvs_err solve(calib_run *r, const int *use, vvs_camera *cam, vvs_report *rep, char *errbuf,
                     size_t errcap)
{
    const vvs_pts_set *ps = r->ps;
    size_t nv = (size_t)ps->nviews;
    vvs_view *views = malloc(nv * sizeof *views);
    vvs_pose *vp = malloc(nv * sizeof *vp), *guess = malloc(nv * sizeof *guess);
    vvs_view_report *vr = malloc(nv * sizeof *vr);
    int32_t *has_guess = malloc(nv * sizeof *has_guess), *index = malloc(nv * sizeof *index);
    int32_t i, m = 0, failed;
    vvs_err rc = VVS_ERR_CAPACITY;
    if (!views || !vp || !guess || !vr || !has_guess || !index) {
        snprintf(errbuf, errcap, "out of memory");
        goto out;
    }
    *cam = r->cam0;
    for (i = 0; i < ps->nviews; i++)
        if (!use || use[i]) {
            views[m] = r->views[i];
            has_guess[m] = ps->views[i].has_guess;
            if (has_guess[m])
                vvs_pose_from_vec(ps->views[i].guess, &guess[m]);
            index[m++] = i;
        }
    memset(rep, 0, sizeof *rep);
    if (r->a.intr) {
        rc = vvs_calib_start_poses(cam, views, m, guess, has_guess, vp, &failed);
        if (rc != VVS_OK) {
            const vvs_pts_view *v = &ps->views[index[failed]];
            if (v->line > 0)
                snprintf(errbuf, errcap, "initial pose of view '%s' (%s:%d): %s", v->name,
                         r->a.points, (int)v->line, vvs_strerror(rc));
            else
                snprintf(errbuf, errcap, "initial pose of view '%s': %s", v->name,
                         vvs_strerror(rc));
        }
        if (rc == VVS_OK)
            rc = vvs_calib_solve(cam, views, m, &r->opts, r->work, r->work_len, vp, rep, vr);
    } else {
        rc = vvs_calibrate(cam, views, m, &r->opts, r->work, r->work_len, vp, rep, vr);
    }
    if (rc == VVS_OK && ps->ndiscs > 0)
        rc = solve_discs(r, index, m, cam, vp, rep, vr, errbuf, errcap);
    if (rc != VVS_OK && errbuf[0] == '\0')
        snprintf(errbuf, errcap, "calibration failed: %s", vvs_strerror(rc));
    for (i = 0; i < m; i++) { /* scatter the per-view results back to the full list */
        r->poses[index[i]] = vp[i];
        r->vrep[index[i]] = vr[i];
    }
out:
    free(views);
    free(vp);
    free(guess);
    free(vr);
    free(has_guess);
    free(index);
    return rc;
}

/* Parse argv: 0, CLI_PARSE_HELP or -1. */
static int parse_args(calib_run *r, int argc, char **argv)
{
    cli_table tables[2] = {CLI_TABLE(calib_options, NULL), {NULL, 0, NULL}};
    int p;
    tables[0].args = &r->a;
    tables[1] = src_table(&r->a.src);
    r->a.model = CLI_DEFAULT_MODEL;
    r->images = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *r->images);
    if (!r->images) {
        cli_error(r->cmd, "out of memory");
        return -1;
    }
    p = cli_parse(r->cmd, argc, argv, tables, 2, r->images, &r->nimages);
    if (p == CLI_PARSE_HELP) {
        fputs(usage_head, stdout);
        fputs(src_usage, stdout);
        fputs(usage_tail, stdout);
        if (cli_usage_check(r->cmd, usage_head, tables, 1) != 0 ||
            cli_usage_check(r->cmd, src_usage, tables + 1, 1) != 0)
            return -1;
    }
    return p;
}

/* The checks and settings that need no input: 0 or -1. */
static int check_args(calib_run *r)
{
    const calib_args *a = &r->a;
    if (!a->points && !a->target) {
        cli_error(r->cmd, "--points FILE is required, or --target SPEC with images or a frame "
                          "source (see vvs calibrate --help)");
        return -1;
    }
    if (a->points && (a->target || r->nimages || a->src.nsources)) {
        cli_error(r->cmd, "--points takes no images, --target or frame source");
        return -1;
    }
    if (a->output && a->output[0] == '\0') {
        cli_error(r->cmd, "-o needs a file name");
        return -1;
    }
    if (cli_parse_format(r->cmd, a->format, &r->format) != 0)
        return -1;
    r->report_to = cli_report_stream(r->cmd, a->output, NULL);
    if (cli_parse_model(r->cmd, a->model, &r->model, &r->fix) != 0)
        return -1;
    if (a->fix && cli_parse_fix(r->cmd, a->fix, r->model, &r->fix) != 0)
        return -1;
    r->opts.fix = r->fix;
    r->opts.tie_aspect = a->tie;
    if (a->max_iter && cli_parse_max_iter(r->cmd, a->max_iter, &r->opts.max_iter) != 0)
        return -1;
    r->cam.model = r->model;
    if (a->intr && cli_parse_intrinsics(r->cmd, a->intr, r->model, &r->cam) != 0)
        return -1;
    if ((a->until_good || a->good_px) &&
        (a->points || !a->src.nsources || a->src.kind == VVS_SOURCE_FILES)) {
        cli_error(r->cmd, "--until-good and --good-px need a frame source (--synthetic, --device, "
                          "--libcamera) and --frames N");
        return -1;
    }
    if (a->good_px && (cli_parse_reals(a->good_px, &r->qopts.max_corner_px, 1) != 0 ||
                       !(r->qopts.max_corner_px > VVS_R(0.0)))) {
        cli_error(r->cmd, "--good-px: pixels > 0, got '%s'", a->good_px);
        return -1;
    }
    if (a->report && a->report[0] == '\0') {
        cli_error(r->cmd, "--report needs a directory name");
        return -1;
    }
    return 0;
}

/* The synthetic source's camera and truth storage. */
static int setup_synthetic(calib_run *r, src_config *sc, int32_t nviews)
{
    if (r->a.camera) {
        if (cli_load_camera(r->cmd, r->a.camera, NULL, &r->truth_cam) != 0)
            return -1;
        if (r->truth_cam.width == 0) {
            r->truth_cam.width = sc->c.width > 0 ? sc->c.width : 640;
            r->truth_cam.height = sc->c.height > 0 ? sc->c.height : 480;
        }
    } else {
        vvs_scene_opts so;
        memset(&so, 0, sizeof so);
        so.model = r->model;
        so.fix = r->fix;
        so.width = sc->c.width > 0 ? sc->c.width : 640;
        so.height = sc->c.height > 0 ? sc->c.height : 480;
        vvs_scene_truth_camera(&so, &r->truth_cam);
    }
    if (!r->a.src.sequence) /* a calibration session unless told otherwise */
        sc->c.synth.motion.sequence = VVS_SEQUENCE_CALIB;
    sc->c.synth.target = r->target;
    sc->c.synth.cam = r->truth_cam;
    r->has_truth = 1;
    r->truth_poses = calloc((size_t)nviews, sizeof *r->truth_poses);
    if (!r->truth_poses) {
        cli_error(r->cmd, "out of memory");
        return -1;
    }
    return 0;
}

/* --frames, --max-frames, the source: 0 or -1. */
static int open_live(calib_run *r, vvs_collect_opts *co)
{
    src_config sc;
    long nf;
    if (r->nimages) {
        cli_error(r->cmd, "give images or a frame source, not both");
        return -1;
    }
    if (!r->a.frames || cli_parse_long(r->a.frames, 1, VVS_MAX_VIEWS, &nf) != 0) {
        cli_error(r->cmd, "--frames N (views to collect, 1..%d) is required with a frame "
                          "source", VVS_MAX_VIEWS);
        return -1;
    }
    co->nviews = (int32_t)nf;
    co->max_frames = 50 * nf;
    if (r->a.max_frames && cli_parse_long(r->a.max_frames, 1, 100000000L, &co->max_frames) != 0) {
        cli_error(r->cmd, "--max-frames: an integer in [1, 100000000], got '%s'",
                  r->a.max_frames);
        return -1;
    }
    src_config_init(&sc);
    if (src_args_apply(r->cmd, &r->a.src, &sc) != 0)
        return -1;
    if (sc.kind == VVS_SOURCE_SYNTHETIC && setup_synthetic(r, &sc, co->nviews) != 0)
        return -1;
    return src_open(r->cmd, &sc, &r->src);
}

/* The views kept so far, calibrated and assessed into r->quality. */
static vvs_err live_assess(calib_run *r, const vvs_pts_set *ps)
{
    vvs_camera cam = r->cam;
    int32_t i;
    vvs_err e;
    for (i = 0; i < ps->nviews; i++) {
        r->live_views[i].pts = ps->pts + ps->views[i].first;
        r->live_views[i].n = ps->views[i].n;
    }
    cam.width = ps->width;
    cam.height = ps->height;
    e = vvs_calibrate(&cam, r->live_views, ps->nviews, &r->opts, r->live_work,
                      VVS_CALIB_WORK_LEN(ps->nviews), r->live_poses, NULL, NULL);
    if (e == VVS_OK)
        e = vvs_calib_assess(&cam, r->live_views, ps->nviews, r->live_poses, &r->opts, &r->qopts,
                             &r->quality);
    return e;
}

/* After each kept view: the live line; nonzero (stop) under --until-good
 * once the done rule holds. */
static int progress(void *user, const vvs_pts_set *ps, int32_t wanted, uint32_t sequence)
{
    calib_run *r = user;
    vvs_err e = live_assess(r, ps);
    r->live_done = e == VVS_OK && r->quality.done;
    if (!r->a.json)
        cli_quality_live(stderr, r->cmd, ps->nviews, wanted, sequence, e == VVS_OK ? &r->quality : NULL,
                         e);
    return r->a.until_good && r->live_done;
}

/* The live calibrations' arrays for up to n views: 0 or -1. */
static int alloc_live(calib_run *r, int32_t n)
{
    r->live_work = malloc(VVS_CALIB_WORK_LEN(n) * sizeof *r->live_work);
    r->live_views = malloc((size_t)n * sizeof *r->live_views);
    r->live_poses = malloc((size_t)n * sizeof *r->live_poses);
    if (!r->live_work || !r->live_views || !r->live_poses) {
        cli_error(r->cmd, "out of memory");
        return -1;
    }
    return 0;
}

/* Views collected from a frame source: 0, or the exit status. */
static int collect_live(calib_run *r)
{
    static vvs_pts_set collected; /* large: one per run */
    vvs_collect_opts co;
    vvs_point *storage;
    vvs_diag d;
    memset(&co, 0, sizeof co);
    if (open_live(r, &co) != 0)
        return CLI_USAGE;
    snprintf(r->desc, sizeof r->desc, "%s", r->src.desc);
    co.min_move_px = 0.05 * sqrt((double)r->src.width * (double)r->src.width +
                                 (double)r->src.height * (double)r->src.height);
    if (r->a.min_move) {
        vvs_real mm;
        if (cli_parse_reals(r->a.min_move, &mm, 1) != 0 || mm < VVS_R(0.0)) {
            cli_error(r->cmd, "--min-move: pixels >= 0, got '%s'", r->a.min_move);
            return CLI_USAGE;
        }
        co.min_move_px = (double)mm;
    }
    co.timeout_ms = 2000;
    co.progress = progress;
    co.user = r;
    if (alloc_live(r, co.nviews) != 0)
        return CLI_USAGE;
    storage = malloc((size_t)co.nviews * (size_t)(r->target.rows * r->target.cols) *
                     sizeof *storage);
    if (!storage) {
        cli_error(r->cmd, "out of memory");
        return CLI_USAGE;
    }
    vvs_pts_init(&collected, storage, co.nviews * r->target.rows * r->target.cols);
    r->ps = &collected;
    if (vvs_collect_views(&r->src, &r->target, &co, &collected, r->truth_poses, &r->cst, &d) !=
        VVS_OK) {
        cli_error(r->cmd, "%s", d.msg);
        return CLI_USAGE;
    }
    vvs_source_close(&r->src);
    if (r->a.until_good && !r->live_done)
        fprintf(stderr, "vvs %s: --until-good: the done rule does not hold after %d views\n", r->cmd,
                (int)collected.nviews);
    if (collected.nviews < co.nviews && !r->live_done)
        fprintf(stderr, "vvs %s: only %d of %d views after %ld frames (%ld without the "
                        "target, %ld near duplicates)\n",
                r->cmd, (int)collected.nviews, (int)co.nviews, r->cst.frames, r->cst.not_found,
                r->cst.duplicates);
    if (collected.nviews == 0) {
        cli_error(r->cmd, "no view of the target in %ld frames", r->cst.frames);
        return CLI_SOLVE_FAILED;
    }
    return 0;
}

/* Views detected in image files: 0, or the exit status. */
static int detect_files(calib_run *r)
{
    if (r->a.frames || r->a.max_frames || r->a.min_move) {
        cli_error(r->cmd, "--frames, --max-frames and --min-move need a frame source "
                          "(--synthetic, --device, --libcamera)");
        return CLI_USAGE;
    }
    if (r->a.src.nsources && r->a.src.kind == VVS_SOURCE_FILES) {
        /* --images GLOB: the files it matches, after the others */
        src_config gc;
        memset(&gc, 0, sizeof gc);
        if (src_args_apply(r->cmd, &r->a.src, &gc) != 0 ||
            cli_glob(r->cmd, r->a.src.name, &r->glob, &r->images, &r->nimages) != 0)
            return CLI_USAGE;
    }
    if (r->nimages == 0) {
        cli_error(r->cmd, "--target needs images (IMAGE... or --images GLOB) or a frame "
                          "source with --frames N");
        return CLI_USAGE;
    }
    r->imres = calloc((size_t)r->nimages, sizeof *r->imres);
    if (!r->imres) {
        cli_error(r->cmd, "out of memory");
        return CLI_USAGE;
    }
    if (cli_detect_images(r->cmd, &r->target, r->images, r->nimages, 1, &r->ps, r->imres) != 0)
        return CLI_USAGE;
    if (r->ps->nviews == 0) {
        cli_error(r->cmd, "the target was found in none of the %d images", r->nimages);
        if (!r->a.json)
            cli_print_images(stderr, r->imres, r->nimages);
        return CLI_SOLVE_FAILED;
    }
    return 0;
}

/* The views, from whichever input: 0, or the exit status. */
static int load_views(calib_run *r)
{
    int live = r->a.src.nsources > 0 && r->a.src.kind != VVS_SOURCE_FILES;
    if (r->a.points)
        return cli_load_points(r->cmd, r->a.points, &r->ps) != 0 ? CLI_USAGE : 0;
    if (cli_parse_target(r->cmd, r->a.target, &r->target) != 0)
        return CLI_USAGE;
    vvs_targetspec_format(&r->target, r->spec, sizeof r->spec);
    if (r->a.camera && !(live && r->a.src.kind == VVS_SOURCE_SYNTHETIC)) {
        cli_error(r->cmd, "--camera is for --synthetic only (the camera to render with)");
        return CLI_USAGE;
    }
    return live ? collect_live(r) : detect_files(r);
}

/* The per-run arrays over the views: 0 or -1. */
static int alloc_views(calib_run *r)
{
    size_t n = (size_t)r->ps->nviews;
    int32_t i;
    r->views = calloc(n, sizeof *r->views);
    r->poses = calloc(n, sizeof *r->poses);
    r->vrep = calloc(n, sizeof *r->vrep);
    r->vres = calloc(n, sizeof *r->vres);
    r->use = calloc(n, sizeof *r->use);
    r->work_len = VVS_CALIB_WORK_LEN(r->ps->nviews);
    r->work = calloc(r->work_len, sizeof *r->work);
    if (!r->views || !r->poses || !r->vrep || !r->vres || !r->work || !r->use) {
        cli_error(r->cmd, "out of memory");
        return -1;
    }
    if (!(r->centroids = cli_disc_centroids(r->cmd, r->ps)))
        return -1;
    for (i = 0; i < r->ps->nviews; i++) {
        const vvs_pts_view *v = &r->ps->views[i];
        /* a view of discs alone starts from their centroids as points */
        r->views[i].pts = v->n > 0 ? r->ps->pts + v->first : r->centroids + v->first_disc;
        r->views[i].n = v->n > 0 ? v->n : v->nd;
    }
    return 0;
}

/* View i's printed result from the last solve. */
static void view_result(calib_run *r, int32_t i)
{
    cli_view_result *v = &r->vres[i];
    /* On failure the solver leaves the poses untouched: nothing to show. */
    v->has_pose = r->rc == VVS_OK && vvs_pose_to_vec(&r->poses[i], v->pose) == VVS_OK;
    v->err = r->vrep[i].err;
    v->err.n = r->ps->views[i].n + r->ps->views[i].nd;
    memcpy(v->stddev_pose, r->vrep[i].stddev_pose, sizeof v->stddev_pose);
}

/* --drop-outliers: solve again without the views flagged. */
static void drop_outliers(calib_run *r)
{
    vvs_err rc2;
    char err2[256] = "";
    vvs_camera cam2;
    vvs_report rep2;
    int32_t i;
    for (i = 0; i < r->ps->nviews; i++)
        r->use[i] = !r->vres[i].outlier;
    rc2 = solve(r, r->use, &cam2, &rep2, err2, sizeof err2);
    if (rc2 != VVS_OK)
        snprintf(r->errbuf, sizeof r->errbuf, "calibration without the %d outlier view%s failed: %s",
                 (int)r->n_out, r->n_out == 1 ? "" : "s", vvs_strerror(rc2));
    r->rc = rc2;
    r->cam = cam2;
    r->rep = rep2;
    for (i = 0; i < r->ps->nviews; i++) {
        cli_view_result *v = &r->vres[i];
        v->status = r->rc;
        v->first_rms_px = v->err.rms_px;
        if (!r->use[i]) {
            v->dropped = 1;
            v->has_pose = 0;
            r->n_drop++;
            continue;
        }
        view_result(r, i);
    }
}

/* Solve, flag outliers, maybe solve again, compare with the truth. */
static void solve_all(calib_run *r)
{
    int32_t i;
    r->cam.width = r->ps->width;
    r->cam.height = r->ps->height;
    r->cam0 = r->cam;
    r->rc = solve(r, NULL, &r->cam, &r->rep, r->errbuf, sizeof r->errbuf);
    for (i = 0; i < r->ps->nviews; i++) {
        r->vres[i].name = r->ps->views[i].name;
        r->vres[i].status = r->rc;
        r->vres[i].ambiguity = VVS_R(-1.0);
        view_result(r, i);
    }
    if (r->rc == VVS_OK)
        r->n_out = cli_flag_outliers(r->vres, r->ps->nviews);
    if (r->rc == VVS_OK && r->a.drop && r->n_out > 0)
        drop_outliers(r);
    if (r->has_truth && r->truth_poses)
        for (i = 0; i < r->ps->nviews; i++)
            if (r->vres[i].has_pose) {
                vvs_real a, d;
                vvs_pose_distance(&r->poses[i], &r->truth_poses[i], &a, &d);
                r->vres[i].has_truth = 1;
                r->vres[i].truth_rot_deg = a * VVS_R(57.29577951308232);
                r->vres[i].truth_trans_mm = d * VVS_R(1000.0);
            }
}

/* The final solve's quality and, with --report, its pictures: 0 or the
 * exit status (the solve's failure is report()'s to tell). */
static int assess(calib_run *r)
{
    size_t n = (size_t)r->ps->nviews;
    vvs_view *v = malloc(n * sizeof *v);
    vvs_pose *p = malloc(n * sizeof *p);
    const char **names = malloc(n * sizeof *names);
    vvs_calib_pictures_in in;
    int32_t i, m = 0;
    int rc = 0;
    vvs_diag d;
    vvs_err e = VVS_ERR_CAPACITY;
    for (i = 0; v && p && names && r->rc == VVS_OK && i < r->ps->nviews; i++)
        if (r->n_drop == 0 || r->use[i]) {
            v[m] = r->views[i];
            p[m] = r->poses[i];
            names[m++] = r->ps->views[i].name;
        }
    if (r->rc == VVS_OK && v && p && names)
        e = vvs_calib_assess(&r->cam, v, m, p, &r->opts, &r->qopts, &r->quality);
    r->has_quality = e == VVS_OK;
    if (r->rc == VVS_OK && e != VVS_OK)
        cli_error(r->cmd, "calibration quality: %s", vvs_strerror(e));
    if (r->a.report && r->has_quality) {
        memset(&in, 0, sizeof in);
        in.cam = &r->cam;
        in.views = v;
        in.nviews = m;
        in.poses = p;
        in.names = names;
        in.q = &r->quality;
        in.rep = &r->rep;
        in.qopts = &r->qopts;
        if (vvs_calib_pictures_write(r->a.report, &in, &d) != VVS_OK) {
            cli_error(r->cmd, "--report: %s", d.msg);
            rc = CLI_USAGE;
        } else {
            fprintf(stderr, "vvs %s: wrote the report into %s (index.md)\n", r->cmd, r->a.report);
        }
    } else if (r->a.report) {
        cli_error(r->cmd, "--report: no pictures without a calibration");
    }
    free(v);
    free(p);
    free(names);
    return rc;
}

/* Write the camera (trusted results only) and print the report: the exit
 * status. */
static int report(calib_run *r)
{
    cli_result res;
    int32_t i;
    if (r->rc == VVS_OK && r->a.output) {
        vvs_diag d;
        if (vvs_camfile_write_file_as(r->a.output, r->format, &r->cam,
                                      (double)r->rep.err.rms_px, &d) != VVS_OK) {
            cli_diag(r->cmd, r->a.output, &d);
            return CLI_USAGE;
        }
    }
    memset(&res, 0, sizeof res);
    res.command = r->cmd;
    res.status = r->rc;
    res.error = r->errbuf[0] ? r->errbuf : NULL;
    res.cam = r->cam;
    res.fix = r->fix;
    res.estimated = 1;
    res.iterations = r->rep.iterations;
    res.termination = r->rep.termination;
    res.err = r->rep.err;
    res.n_points = r->ps->npts + r->ps->ndiscs;
    res.sigma_px = r->rep.sigma_px;
    res.cond = r->rep.cond;
    res.initial_mean_px = r->rep.initial_mean_px;
    memcpy(res.stddev_p, r->rep.stddev_p, sizeof res.stddev_p);
    res.output = r->rc == VVS_OK ? r->a.output : NULL;
    res.nviews = r->ps->nviews;
    res.views = r->vres;
    res.target = r->spec[0] ? r->spec : NULL;
    res.nimages = r->imres ? r->nimages : 0;
    res.images = r->imres;
    res.source = r->desc[0] ? r->desc : NULL;
    res.frames_seen = (int32_t)r->cst.frames;
    res.n_outliers = r->n_out;
    res.n_dropped = r->n_drop;
    res.truth = r->has_truth ? &r->truth_cam : NULL;
    res.quality = r->has_quality ? &r->quality : NULL;
    res.max_corner_px = r->qopts.max_corner_px > VVS_R(0.0) ? r->qopts.max_corner_px
                                                            : VVS_QUALITY_MAX_CORNER_PX;
    if (r->n_drop > 0) { /* the points of the final solve */
        res.n_points = 0;
        for (i = 0; i < r->ps->nviews; i++)
            if (r->use[i])
                res.n_points += r->ps->views[i].n + r->ps->views[i].nd;
    }
    if (r->rc != VVS_OK)
        cli_error(r->cmd, "%s", r->errbuf);
    if (r->a.json) {
        if (cli_print_json(r->report_to, &res) != 0) {
            cli_error(r->cmd, "writing the JSON output failed");
            return CLI_USAGE;
        }
    } else {
        cli_print_human(r->report_to, &res);
    }
    return r->rc == VVS_OK ? CLI_OK : CLI_SOLVE_FAILED;
}

static int run(calib_run *r, int argc, char **argv)
{
    int p = parse_args(r, argc, argv), rc;
    if (p != CLI_PARSE_OK)
        return p == CLI_PARSE_HELP ? CLI_OK : CLI_USAGE;
    if (check_args(r) != 0)
        return CLI_USAGE;
    if ((rc = load_views(r)) != 0)
        return rc;
    if (alloc_views(r) != 0)
        return CLI_USAGE;
    solve_all(r);
    p = assess(r);
    rc = report(r);
    return p ? p : rc;
}

int cmd_calibrate(int argc, char **argv)
{
    static calib_run r; /* large (the frame source's port contexts): one per run */
    int rc;
    memset(&r, 0, sizeof r);
    r.cmd = "calibrate";
    rc = run(&r, argc, argv);
    vvs_source_close(&r.src);
    vvs_file_list_free(&r.glob);
    free(r.images);
    free(r.imres);
    free(r.views);
    free(r.centroids);
    free(r.poses);
    free(r.truth_poses);
    free(r.vrep);
    free(r.vres);
    free(r.use);
    free(r.work);
    free(r.live_work);
    free(r.live_views);
    free(r.live_poses);
    return rc;
}
