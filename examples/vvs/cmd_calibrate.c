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
 * above the others' are flagged (cli_flag_outliers) and, with
 * --drop-outliers, left out of a second solve.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/camfile.h"
#include "collect.h"
#include "vvs/host/imgfile.h"
#include "scene.h"
#include "source.h"
#include "vvs/host/targetspec.h"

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
    "                       circles:COLSxROWS:SPACING[:RADIUS], acircles:... (circle\n"
    "                       centroids are biased under perspective: prefer boards)\n"
    "  IMAGE...             image files (PGM; JPEG, PNG when built with them), one\n"
    "                       view per image with the target; --images GLOB adds files\n"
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
    "  --drop-outliers      solve again without the views flagged as outliers (RMS\n"
    "                       above 3 x the median view RMS and above 0.2 px)\n"
    "  -o, --output FILE    write the camera (OpenCV YAML) there, only on success\n"
    "                       ('-': standard output, the report then goes to\n"
    "                       standard error)\n"
    "  --json               print one JSON object instead of the report\n"
    "\n"
    "Collecting views from a stream:\n"
    "  --frames N           views to collect (1..." CLI_STR(VVS_MAX_VIEWS) ")\n"
    "  --max-frames M       frames to look at, at most (default 50 N)\n"
    "  --min-move PX        a frame whose corners moved less than PX pixels on\n"
    "                       average from a kept view is a near duplicate (default\n"
    "                       5 % of the image diagonal)\n"
    "  --camera FILE        --synthetic: the camera to render with (default the\n"
    "                       640x480 lens of vvs synth, in the --model given)\n";
static const char usage_tail[] =
    "\n"
    "Exit status: 0 success, 1 the solver failed (report still printed, no file\n"
    "written), 2 bad arguments or input (message on stderr).\n";

static void print_usage(void)
{
    fputs(usage_head, stdout);
    fputs(src_usage, stdout);
    fputs(usage_tail, stdout);
}

/* One solve over the views with use[i] set (all when use is NULL);
 * results for those views in poses / vrep.  errbuf receives a message on
 * failure. */
static vvs_err solve(const vvs_pts_set *ps, const char *points, const vvs_view *all, const int *use,
                     int intr, const vvs_camera *cam0, const vvs_solve_opts *opts, vvs_camera *cam,
                     vvs_pose *poses, vvs_view_report *vrep, vvs_report *rep, vvs_real *work,
                     size_t work_len, char *errbuf, size_t errcap)
{
    vvs_view *views = malloc((size_t)ps->nviews * sizeof *views);
    vvs_pose *vp = malloc((size_t)ps->nviews * sizeof *vp);
    vvs_view_report *vr = malloc((size_t)ps->nviews * sizeof *vr);
    int32_t i, m = 0;
    vvs_err rc = VVS_OK;
    if (!views || !vp || !vr) {
        free(views);
        free(vp);
        free(vr);
        snprintf(errbuf, errcap, "out of memory");
        return VVS_ERR_CAPACITY;
    }
    *cam = *cam0;
    for (i = 0; i < ps->nviews; i++)
        if (!use || use[i])
            views[m++] = all[i];
    memset(rep, 0, sizeof *rep);
    if (intr) {
        int32_t k = 0;
        for (i = 0; i < ps->nviews && rc == VVS_OK; i++) {
            if (use && !use[i])
                continue;
            if (ps->views[i].has_guess) {
                vvs_pose_from_vec(ps->views[i].guess, &vp[k]);
            } else {
                rc = vvs_pose_estimate(cam, all[i].pts, all[i].n, NULL, &vp[k], NULL, NULL);
                if (rc != VVS_OK) {
                    if (ps->views[i].line > 0)
                        snprintf(errbuf, errcap, "initial pose of view '%s' (%s:%d): %s",
                                 ps->views[i].name, points, (int)ps->views[i].line,
                                 vvs_strerror(rc));
                    else
                        snprintf(errbuf, errcap, "initial pose of view '%s': %s",
                                 ps->views[i].name, vvs_strerror(rc));
                }
            }
            k++;
        }
        if (rc == VVS_OK)
            rc = vvs_calib_solve(cam, views, m, opts, work, work_len, vp, rep, vr);
    } else {
        rc = vvs_calibrate(cam, views, m, opts, work, work_len, vp, rep, vr);
    }
    if (rc != VVS_OK && errbuf[0] == '\0')
        snprintf(errbuf, errcap, "calibration failed: %s", vvs_strerror(rc));
    /* scatter the per-view results back to the full list */
    m = 0;
    for (i = 0; i < ps->nviews; i++)
        if (!use || use[i]) {
            poses[i] = vp[m];
            vrep[i] = vr[m];
            m++;
        }
    free(views);
    free(vp);
    free(vr);
    return rc;
}

int cmd_calibrate(int argc, char **argv)
{
    const char *cmd = "calibrate";
    const char *points = NULL, *model_spec = CLI_DEFAULT_MODEL, *fix_names = NULL;
    const char *intr = NULL, *output = NULL, *max_iter_s = NULL, *target_s = NULL;
    const char *frames_s = NULL, *max_frames_s = NULL, *min_move_s = NULL, *camera = NULL;
    int json = 0, tie = 0, drop = 0, i, rc_exit = CLI_USAGE, nimages = 0, src_opened = 0;
    char **images = NULL;
    vvs_pts_set *ps = NULL;
    vvs_model model;
    uint32_t fix = 0;
    vvs_solve_opts opts;
    vvs_camera cam, cam0, truth_cam;
    vvs_view *views = NULL;
    vvs_pose *poses = NULL, *truth_poses = NULL;
    vvs_view_report *vrep = NULL;
    cli_view_result *vres = NULL;
    cli_image_result *imres = NULL;
    vvs_real *work = NULL;
    size_t work_len;
    vvs_report rep;
    FILE *report_to;
    vvs_err rc;
    cli_result res;
    vvs_target target;
    src_args sa;
    src_config sc;
    collect_stats cst;
    int *use = NULL;
    int32_t n_out = 0, n_drop = 0, has_truth = 0;
    char errbuf[256] = "", spec[VVS_TARGETSPEC_MAX_LEN] = "", desc[256] = "";

    memset(&sa, 0, sizeof sa);
    memset(&cst, 0, sizeof cst);
    images = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *images);
    if (!images) {
        cli_error(cmd, "out of memory");
        return CLI_USAGE;
    }
    for (i = 1; i < argc; i++) {
        const char *v;
        int r;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            print_usage();
            free(images);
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
        if (strcmp(argv[i], "--drop-outliers") == 0) {
            drop = 1;
            continue;
        }
        if ((r = src_parse_arg(argc, argv, &i, cmd, &sa)) != 0) {
            if (r < 0)
                goto out;
            continue;
        }
#define OPT(name, var)                                                                             \
    if ((r = cli_opt(argc, argv, &i, cmd, name, &v)) != 0) {                                       \
        if (r < 0)                                                                                 \
            goto out;                                                                              \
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
        OPT("--target", target_s)
        OPT("--frames", frames_s)
        OPT("--max-frames", max_frames_s)
        OPT("--min-move", min_move_s)
        OPT("--camera", camera)
#undef OPT
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            cli_error(cmd, "unknown argument '%s' (see vvs calibrate --help)", argv[i]);
            goto out;
        }
        images[nimages++] = argv[i];
    }
    if (!points && !target_s) {
        cli_error(cmd, "--points FILE is required, or --target SPEC with images or a frame "
                       "source (see vvs calibrate --help)");
        goto out;
    }
    if (points && (target_s || nimages || sa.nsources)) {
        cli_error(cmd, "--points takes no images, --target or frame source");
        goto out;
    }
    if (output && output[0] == '\0') {
        cli_error(cmd, "-o needs a file name");
        goto out;
    }
    report_to = cli_report_stream(cmd, output, NULL);
    if (cli_parse_model(cmd, model_spec, &model, &fix) != 0)
        goto out;
    if (fix_names && cli_parse_fix(cmd, fix_names, model, &fix) != 0)
        goto out;
    memset(&opts, 0, sizeof opts);
    opts.fix = fix;
    opts.tie_aspect = tie;
    if (max_iter_s) {
        long n;
        if (cli_parse_long(max_iter_s, 1, 1000000, &n) != 0) {
            cli_error(cmd, "--max-iter: expected an integer in [1, 1000000], got '%s'", max_iter_s);
            goto out;
        }
        opts.max_iter = (int32_t)n;
    }
    memset(&cam, 0, sizeof cam);
    cam.model = model;
    if (intr) {
        vvs_real k[4];
        if (cli_parse_reals(intr, k, 4) != 0 ||
            vvs_camera_init(&cam, model, 1, 1, k[0], k[1], k[2], k[3]) != VVS_OK) {
            cli_error(cmd, "--intrinsics: expected px,py,u0,v0 (finite, px and py > 0), got '%s'",
                      intr);
            goto out;
        }
        cam.width = cam.height = 0; /* unknown until the points are read */
    }

    if (points) {
        if (cli_load_points(cmd, points, &ps) != 0)
            goto out;
    } else {
        int live = sa.nsources > 0 && sa.kind != SRC_IMAGES;
        if (cli_parse_target(cmd, target_s, &target) != 0)
            goto out;
        vvs_targetspec_format(&target, spec, sizeof spec);
        if (camera && !(live && sa.kind == SRC_SYNTHETIC)) {
            cli_error(cmd, "--camera is for --synthetic only (the camera to render with)");
            goto out;
        }
        if (live) {
            collect_opts co;
            long nf;
            memset(&co, 0, sizeof co);
            if (nimages) {
                cli_error(cmd, "give images or a frame source, not both");
                goto out;
            }
            if (!frames_s || cli_parse_long(frames_s, 1, VVS_MAX_VIEWS, &nf) != 0) {
                cli_error(cmd, "--frames N (views to collect, 1..%d) is required with a frame "
                               "source",
                          VVS_MAX_VIEWS);
                goto out;
            }
            co.nviews = (int32_t)nf;
            co.max_frames = 50 * nf;
            if (max_frames_s && cli_parse_long(max_frames_s, 1, 100000000L, &co.max_frames) != 0) {
                cli_error(cmd, "--max-frames: an integer in [1, 100000000], got '%s'",
                          max_frames_s);
                goto out;
            }
            memset(&sc, 0, sizeof sc);
            sc.kind = SRC_SYNTHETIC;
            sc.render.noise_sigma = VVS_R(2.0);
            sc.render.blur_sigma = VVS_R(0.7);
            sc.render.seed = 1;
            if (src_args_apply(cmd, &sa, &sc) != 0)
                goto out;
            if (sc.kind == SRC_SYNTHETIC) {
                if (camera) {
                    if (cli_load_camera(cmd, camera, NULL, &truth_cam) != 0)
                        goto out;
                    if (truth_cam.width == 0) {
                        truth_cam.width = sc.width > 0 ? sc.width : 640;
                        truth_cam.height = sc.height > 0 ? sc.height : 480;
                    }
                } else {
                    vvs_scene_opts so;
                    memset(&so, 0, sizeof so);
                    so.model = model;
                    so.fix = fix;
                    so.width = sc.width > 0 ? sc.width : 640;
                    so.height = sc.height > 0 ? sc.height : 480;
                    vvs_scene_truth_camera(&so, &truth_cam);
                }
                sc.target = target;
                sc.cam = truth_cam;
                has_truth = 1;
                truth_poses = calloc((size_t)co.nviews, sizeof *truth_poses);
                if (!truth_poses) {
                    cli_error(cmd, "out of memory");
                    goto out;
                }
            }
            if (src_open(cmd, &sc, desc, sizeof desc) != 0)
                goto out;
            src_opened = 1;
            {
                int32_t w, h;
                double diag_px;
                src_size(&w, &h);
                diag_px = sqrt((double)w * (double)w + (double)h * (double)h);
                co.min_move_px = 0.05 * diag_px;
            }
            if (min_move_s) {
                vvs_real mm;
                if (cli_parse_reals(min_move_s, &mm, 1) != 0 || mm < VVS_R(0.0)) {
                    cli_error(cmd, "--min-move: pixels >= 0, got '%s'", min_move_s);
                    goto out;
                }
                co.min_move_px = (double)mm;
            }
            co.timeout_ms = 2000;
            co.progress = !json;
            if (cli_collect_views(cmd, &target, &co, &ps, &cst, truth_poses) != 0)
                goto out;
            src_close();
            src_opened = 0;
            if (ps->nviews < co.nviews)
                fprintf(stderr, "vvs %s: only %d of %d views after %ld frames (%ld without the "
                                "target, %ld near duplicates)\n",
                        cmd, (int)ps->nviews, (int)co.nviews, cst.frames, cst.not_found,
                        cst.duplicates);
            if (ps->nviews == 0) {
                cli_error(cmd, "no view of the target in %ld frames", cst.frames);
                rc_exit = CLI_SOLVE_FAILED;
                goto out;
            }
        } else {
            if (frames_s || max_frames_s || min_move_s) {
                cli_error(cmd, "--frames, --max-frames and --min-move need a frame source "
                               "(--synthetic, --device, --libcamera)");
                goto out;
            }
            if (sa.nsources && sa.kind == SRC_IMAGES) {
                /* --images GLOB: the files it matches, after the others */
                src_config gc;
                memset(&gc, 0, sizeof gc);
                if (src_args_apply(cmd, &sa, &gc) != 0 || src_glob(cmd, sa.name, &images, &nimages) != 0)
                    goto out;
            }
            if (nimages == 0) {
                cli_error(cmd, "--target needs images (IMAGE... or --images GLOB) or a frame "
                               "source with --frames N");
                goto out;
            }
            imres = calloc((size_t)nimages, sizeof *imres);
            if (!imres) {
                cli_error(cmd, "out of memory");
                goto out;
            }
            if (cli_detect_images(cmd, &target, images, nimages, &ps, imres) != 0)
                goto out;
            if (ps->nviews == 0) {
                cli_error(cmd, "the target was found in none of the %d images", nimages);
                if (!json)
                    cli_print_images(stderr, imres, nimages);
                rc_exit = CLI_SOLVE_FAILED;
                goto out;
            }
        }
    }
    cam.width = ps->width;
    cam.height = ps->height;

    views = calloc((size_t)ps->nviews, sizeof *views);
    poses = calloc((size_t)ps->nviews, sizeof *poses);
    vrep = calloc((size_t)ps->nviews, sizeof *vrep);
    vres = calloc((size_t)ps->nviews, sizeof *vres);
    use = calloc((size_t)ps->nviews, sizeof *use);
    work_len = VVS_CALIB_WORK_LEN(ps->nviews);
    work = calloc(work_len, sizeof *work);
    if (!views || !poses || !vrep || !vres || !work || !use) {
        cli_error(cmd, "out of memory");
        rc_exit = CLI_USAGE;
        goto out;
    }
    for (i = 0; i < ps->nviews; i++) {
        views[i].pts = ps->pts + ps->views[i].first;
        views[i].n = ps->views[i].n;
    }
    cam0 = cam;
    rc = solve(ps, points, views, NULL, intr != NULL, &cam0, &opts, &cam, poses, vrep, &rep, work,
               work_len, errbuf, sizeof errbuf);

    /* per-view results, outliers */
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
    if (rc == VVS_OK)
        n_out = cli_flag_outliers(vres, ps->nviews);
    if (rc == VVS_OK && drop && n_out > 0) {
        vvs_err rc2;
        char err2[256] = "";
        vvs_camera cam2;
        vvs_report rep2;
        for (i = 0; i < ps->nviews; i++)
            use[i] = !vres[i].outlier;
        rc2 = solve(ps, points, views, use, intr != NULL, &cam0, &opts, &cam2, poses, vrep, &rep2,
                    work, work_len, err2, sizeof err2);
        if (rc2 != VVS_OK)
            snprintf(errbuf, sizeof errbuf, "calibration without the %d outlier view%s failed: %s",
                     (int)n_out, n_out == 1 ? "" : "s", vvs_strerror(rc2));
        rc = rc2;
        cam = cam2;
        rep = rep2;
        for (i = 0; i < ps->nviews; i++) {
            cli_view_result *v = &vres[i];
            v->status = rc;
            v->first_rms_px = v->err.rms_px;
            if (!use[i]) {
                v->dropped = 1;
                v->has_pose = 0;
                n_drop++;
                continue;
            }
            v->has_pose = rc == VVS_OK && vvs_pose_to_vec(&poses[i], v->pose) == VVS_OK;
            v->err = vrep[i].err;
            v->err.n = views[i].n;
            memcpy(v->stddev_pose, vrep[i].stddev_pose, sizeof v->stddev_pose);
        }
    }
    if (has_truth && truth_poses)
        for (i = 0; i < ps->nviews; i++)
            if (vres[i].has_pose) {
                vvs_real a, d;
                vvs_pose_distance(&poses[i], &truth_poses[i], &a, &d);
                vres[i].has_truth = 1;
                vres[i].truth_rot_deg = a * VVS_R(57.29577951308232);
                vres[i].truth_trans_mm = d * VVS_R(1000.0);
            }

    /* Only a trusted result is written. */
    if (rc == VVS_OK && output) {
        vvs_diag d;
        if (vvs_camfile_write_file(output, &cam, (double)rep.err.rms_px, &d) != VVS_OK) {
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
    res.target = spec[0] ? spec : NULL;
    res.nimages = imres ? nimages : 0;
    res.images = imres;
    res.source = desc[0] ? desc : NULL;
    res.frames_seen = (int32_t)cst.frames;
    res.n_outliers = n_out;
    res.n_dropped = n_drop;
    res.truth = has_truth ? &truth_cam : NULL;
    if (n_drop > 0) {
        /* the points of the final solve */
        res.n_points = 0;
        for (i = 0; i < ps->nviews; i++)
            if (use[i])
                res.n_points += views[i].n;
    }
    if (rc != VVS_OK)
        cli_error(cmd, "%s", errbuf);
    if (json) {
        if (cli_print_json(report_to, &res) != 0) {
            cli_error(cmd, "writing the JSON output failed");
            rc_exit = CLI_USAGE;
            goto out;
        }
    } else {
        cli_print_human(report_to, &res);
    }
    rc_exit = rc == VVS_OK ? CLI_OK : CLI_SOLVE_FAILED;
out:
    if (src_opened)
        src_close();
    src_glob_free();
    free(images);
    free(imres);
    free(views);
    free(poses);
    free(truth_poses);
    free(vrep);
    free(vres);
    free(use);
    free(work);
    return rc_exit;
}
