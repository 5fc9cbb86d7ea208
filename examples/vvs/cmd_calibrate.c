/* cmd_calibrate.c - `vvs calibrate`: multi-view calibration from a .pts file.
 *
 * Without --intrinsics: vvs_calibrate (linear initialisation, then VVS over
 * all views); guess lines are not needed and not used.  With --intrinsics
 * px,py,u0,v0: those start the intrinsics (distortion at zero), each view
 * starts from its guess line or, without one, from vvs_pose_estimate under
 * the given intrinsics, then vvs_calib_solve.
 */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "camfile.h"

static const char usage[] =
    "usage: vvs calibrate --points FILE [options]\n"
    "\n"
    "Calibrate a camera from the 2-D/3-D correspondences of one or more views\n"
    "(.pts format) by virtual visual servoing over all views at once.\n"
    "\n"
    "  --points FILE        correspondences (.pts; '-' reads stdin)\n"
    "  --model SPEC         perspective | radial | weng | brown[:SUBSET]\n"
    "                       SUBSET: k1 | k1k2 | k1k2p1p2 | full (k1 k2 p1 p2 k3);\n"
    "                       default " CLI_DEFAULT_MODEL " (brown is brown:k1k2p1p2:\n"
    "                       k3 is rarely observable for ordinary lenses)\n"
    "  --fix NAMES          hold parameters at their initial value, comma-separated:\n"
    "                       px py u0 v0, Kd (radial, weng), g1..g4 (weng),\n"
    "                       k1 k2 p1 p2 k3 (brown)\n"
    "  --tie-aspect         keep py/px at its initial ratio\n"
    "  --intrinsics P       px,py,u0,v0 initial intrinsics (pixels) instead of the\n"
    "                       linear initialisation; views start from their guess line\n"
    "                       or from a pose estimate under P (guess lines are used\n"
    "                       only with --intrinsics)\n"
    "  --max-iter N         iteration budget (default " CLI_STR(VVS_DEFAULT_MAX_ITER) ")\n"
    "  -o, --output FILE    write the camera (OpenCV YAML) there, only on success\n"
    "  --json               print one JSON object instead of the report\n"
    "\n"
    "Exit status: 0 success, 1 the solver failed (report still printed, no file\n"
    "written), 2 bad arguments or input (message on stderr).\n";

int cmd_calibrate(int argc, char **argv)
{
    const char *cmd = "calibrate";
    const char *points = NULL, *model_spec = CLI_DEFAULT_MODEL, *fix_names = NULL;
    const char *intr = NULL, *output = NULL, *max_iter_s = NULL;
    int json = 0, tie = 0, i, rc_exit;
    pts_set *ps = NULL;
    vvs_model model;
    uint32_t fix = 0;
    vvs_solve_opts opts;
    vvs_camera cam;
    vvs_view *views = NULL;
    vvs_pose *poses = NULL;
    vvs_view_report *vrep = NULL;
    cli_view_result *vres = NULL;
    vvs_real *work = NULL;
    size_t work_len;
    vvs_report rep;
    vvs_err rc;
    cli_result res;
    char errbuf[256] = "";

    for (i = 1; i < argc; i++) {
        const char *v;
        int r;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            return CLI_OK;
        }
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
            continue;
        }
        if (strcmp(argv[i], "--tie-aspect") == 0) {
            tie = 1;
            continue;
        }
#define OPT(name, var)                                                                             \
    if ((r = cli_opt(argc, argv, &i, cmd, name, &v)) != 0) {                                       \
        if (r < 0)                                                                                 \
            return CLI_USAGE;                                                                      \
        var = v;                                                                                   \
        continue;                                                                                  \
    }
        OPT("--points", points)
        OPT("--model", model_spec)
        OPT("--fix", fix_names)
        OPT("--intrinsics", intr)
        OPT("--max-iter", max_iter_s)
        OPT("--output", output)
        OPT("-o", output)
#undef OPT
        cli_error(cmd, "unknown argument '%s' (see vvs calibrate --help)", argv[i]);
        return CLI_USAGE;
    }
    if (!points) {
        cli_error(cmd, "--points FILE is required (see vvs calibrate --help)");
        return CLI_USAGE;
    }
    if (output && output[0] == '\0') {
        cli_error(cmd, "-o needs a file name");
        return CLI_USAGE;
    }
    if (cli_parse_model(cmd, model_spec, &model, &fix) != 0)
        return CLI_USAGE;
    if (fix_names && cli_parse_fix(cmd, fix_names, model, &fix) != 0)
        return CLI_USAGE;
    memset(&opts, 0, sizeof opts);
    opts.fix = fix;
    opts.tie_aspect = tie;
    if (max_iter_s) {
        long n;
        if (cli_parse_long(max_iter_s, 1, 1000000, &n) != 0) {
            cli_error(cmd, "--max-iter: expected an integer in [1, 1000000], got '%s'", max_iter_s);
            return CLI_USAGE;
        }
        opts.max_iter = (int32_t)n;
    }
    memset(&cam, 0, sizeof cam);
    cam.model = model;
    if (intr) {
        vvs_real k[4];
        if (cli_parse_reals(intr, k, 4) != 0 ||
            vvs_camera_init(&cam, model, k[0], k[1], k[2], k[3]) != VVS_OK) {
            cli_error(cmd, "--intrinsics: expected px,py,u0,v0 (finite, px and py > 0), got '%s'",
                      intr);
            return CLI_USAGE;
        }
    }
    if (cli_load_points(cmd, points, &ps) != 0)
        return CLI_USAGE;
    cam.width = ps->width;
    cam.height = ps->height;

    views = calloc((size_t)ps->nviews, sizeof *views);
    poses = calloc((size_t)ps->nviews, sizeof *poses);
    vrep = calloc((size_t)ps->nviews, sizeof *vrep);
    vres = calloc((size_t)ps->nviews, sizeof *vres);
    work_len = VVS_CALIB_WORK_LEN(ps->nviews);
    work = calloc(work_len, sizeof *work);
    if (!views || !poses || !vrep || !vres || !work) {
        cli_error(cmd, "out of memory");
        rc_exit = CLI_USAGE;
        goto out;
    }
    for (i = 0; i < ps->nviews; i++) {
        views[i].pts = ps->pts + ps->views[i].first;
        views[i].n = ps->views[i].n;
    }
    memset(&rep, 0, sizeof rep);

    if (intr) {
        rc = VVS_OK;
        for (i = 0; i < ps->nviews && rc == VVS_OK; i++) {
            if (ps->views[i].has_guess) {
                vvs_pose_from_vec(ps->views[i].guess, &poses[i]);
            } else {
                rc = vvs_pose_estimate(&cam, views[i].pts, views[i].n, NULL, &poses[i], NULL, NULL);
                if (rc != VVS_OK)
                    snprintf(errbuf, sizeof errbuf, "initial pose of view '%s' (%s:%d): %s",
                             ps->views[i].name, points, (int)ps->views[i].line, vvs_strerror(rc));
            }
        }
        if (rc == VVS_OK)
            rc = vvs_calib_solve(&cam, views, ps->nviews, poses, &opts, work, work_len, &rep, vrep);
    } else {
        rc = vvs_calibrate(&cam, views, ps->nviews, poses, &opts, work, work_len, &rep, vrep);
    }
    if (rc != VVS_OK && errbuf[0] == '\0')
        snprintf(errbuf, sizeof errbuf, "calibration failed: %s", vvs_strerror(rc));

    /* Only a trusted result is written. */
    if (rc == VVS_OK && output) {
        diag d;
        if (camfile_write_file(output, &cam, (double)rep.err.rms_px, &d) != VVS_OK) {
            cli_diag(cmd, output, &d);
            rc_exit = CLI_USAGE;
            goto out;
        }
    }

    memset(&res, 0, sizeof res);
    res.command = cmd;
    res.status = rc;
    res.error = errbuf[0] ? errbuf : NULL;
    res.cam = cam;
    res.fix = fix;
    res.estimated = 1;
    res.iterations = rep.iterations;
    res.termination = rep.termination;
    res.err = rep.err;
    res.n_points = ps->npts;
    res.sigma_px = rep.sigma_px;
    res.cond = rep.cond;
    res.initial_mean_px = rep.initial_mean_px;
    memcpy(res.stddev_p, rep.stddev_p, sizeof res.stddev_p);
    res.output = rc == VVS_OK ? output : NULL;
    res.nviews = ps->nviews;
    res.views = vres;
    for (i = 0; i < ps->nviews; i++) {
        cli_view_result *v = &vres[i];
        v->name = ps->views[i].name;
        v->status = rc;
        v->ambiguity = VVS_R(-1.0);
        /* On failure the solver leaves the poses untouched: nothing to show. */
        v->has_pose = rc == VVS_OK && vvs_pose_to_vec(&poses[i], v->pose) == VVS_OK;
        v->err = vrep[i].err;
        v->err.n = views[i].n;
        memcpy(v->stddev_pose, vrep[i].stddev_pose, sizeof v->stddev_pose);
    }
    if (rc != VVS_OK)
        cli_error(cmd, "%s", errbuf);
    if (json) {
        if (cli_print_json(stdout, &res) != 0) {
            cli_error(cmd, "writing the JSON output failed");
            rc_exit = CLI_USAGE;
            goto out;
        }
    } else {
        cli_print_human(stdout, &res);
    }
    rc_exit = rc == VVS_OK ? CLI_OK : CLI_SOLVE_FAILED;
out:
    free(views);
    free(poses);
    free(vrep);
    free(vres);
    free(work);
    return rc_exit;
}
