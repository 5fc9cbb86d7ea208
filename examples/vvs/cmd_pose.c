/* cmd_pose.c - `vvs pose`: the pose of each view under known intrinsics.
 *
 * A view with a guess line is refined from it (vvs_pose_solve); one without
 * is solved from scratch (vvs_pose_estimate: linear initialisation, VVS from
 * each candidate, the best kept), which for a planar target also reports how
 * well the two minima of the planar ambiguity are told apart.
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/camfile.h"
#include "vvs/host/imgfile.h"
#include "source.h"
#include "vvs/host/targetspec.h"

static const char usage[] =
    "usage: vvs pose --points FILE (--camera FILE | --intrinsics px,py,u0,v0) [options]\n"
    "       vvs pose --target SPEC IMAGE... (--camera FILE | --intrinsics P) [options]\n"
    "\n"
    "Estimate the pose of every view of a .pts file, or of the target in every\n"
    "image, under known intrinsics.\n"
    "\n"
    "  --points FILE        correspondences (.pts; '-' reads stdin)\n"
    "  --target SPEC        find this target in the images: chessboard:COLSxROWS:SQUARE,\n"
    "                       circles:COLSxROWS:SPACING[:RADIUS], acircles:...\n"
    "  IMAGE...             image files (PGM; JPEG, PNG when built with them);\n"
    "                       --images GLOB adds the files a pattern matches\n"
    "  --camera FILE        camera file (OpenCV YAML: ours, cv2.FileStorage's, OpenCV's\n"
    "                       calibration samples', ROS camera_info)\n"
    "  --intrinsics P       px,py,u0,v0 (pixels) of a distortion-free camera\n"
    "  --max-iter N         iteration budget per view (default " CLI_STR(VVS_DEFAULT_MAX_ITER) ")\n"
    "  --json               print one JSON object instead of the report\n"
    "\n"
    "A view with a 'guess' line starts from it; a view without one is solved from\n"
    "scratch, and for a planar target the report gives the planar ambiguity\n"
    "RMS(best)/RMS(second) (near 1: the two mirror poses fit about equally).\n"
    "\n"
    "Exit status: 0 every view solved, 1 a view failed or an image had no target\n"
    "(report still printed), 2 bad arguments or input (message on stderr).\n";

int cmd_pose(int argc, char **argv)
{
    const char *cmd = "pose";
    const char *points = NULL, *camera = NULL, *intr = NULL, *max_iter_s = NULL;
    const char *target_s = NULL, *glob_s = NULL;
    char **images = NULL;
    int nimages = 0, nfound = 0;
    cli_image_result *imres = NULL;
    char spec[VVS_TARGETSPEC_MAX_LEN] = "";
    int json = 0, i, rc_exit = CLI_OK;
    vvs_pts_set *ps = NULL;
    vvs_camera cam;
    vvs_solve_opts opts;
    cli_view_result *vres = NULL;
    cli_result res;
    vvs_err first_err = VVS_OK;
    double sum_sq = 0.0, sum_abs = 0.0, max_px = 0.0, cond = 0.0;
    long iters = 0;
    vvs_term term = VVS_TERM_CONVERGED;
    char errbuf[256] = "";

    images = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *images);
    if (!images) {
        cli_error(cmd, "out of memory");
        return CLI_USAGE;
    }
    for (i = 1; i < argc; i++) {
        const char *v;
        int r;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            free(images);
            return CLI_OK;
        }
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
            continue;
        }
#define OPT(name, var)                                                                             \
    if ((r = cli_opt(argc, argv, &i, cmd, name, &v)) != 0) {                                       \
        if (r < 0)                                                                                 \
            goto usage_out;                                                                        \
        var = v;                                                                                   \
        continue;                                                                                  \
    }
        OPT("--points", points)
        OPT("--camera", camera)
        OPT("--intrinsics", intr)
        OPT("--max-iter", max_iter_s)
        OPT("--target", target_s)
        OPT("--images", glob_s)
#undef OPT
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            cli_error(cmd, "unknown argument '%s' (see vvs pose --help)", argv[i]);
            goto usage_out;
        }
        images[nimages++] = argv[i];
    }
    if (!points && !target_s) {
        cli_error(cmd, "--points FILE is required, or --target SPEC with images (see vvs pose "
                       "--help)");
        goto usage_out;
    }
    if (points && (target_s || nimages || glob_s)) {
        cli_error(cmd, "--points takes no images or --target");
        goto usage_out;
    }
    if (!camera == !intr) {
        cli_error(cmd, "give exactly one of --camera FILE and --intrinsics px,py,u0,v0");
        goto usage_out;
    }
    memset(&opts, 0, sizeof opts);
    if (max_iter_s) {
        long n;
        if (cli_parse_long(max_iter_s, 1, 1000000, &n) != 0) {
            cli_error(cmd, "--max-iter: expected an integer in [1, 1000000], got '%s'", max_iter_s);
            goto usage_out;
        }
        opts.max_iter = (int32_t)n;
    }
    if (camera) {
        vvs_diag d;
        if (vvs_camfile_read(camera, &cam, NULL, &d) != VVS_OK) {
            cli_diag(cmd, camera, &d);
            goto usage_out;
        }
    } else {
        vvs_real k[4];
        if (cli_parse_reals(intr, k, 4) != 0 ||
            vvs_camera_init(&cam, VVS_MODEL_PERSPECTIVE, 1, 1, k[0], k[1], k[2], k[3]) != VVS_OK) {
            cli_error(cmd, "--intrinsics: expected px,py,u0,v0 (finite, px and py > 0), got '%s'",
                      intr);
            goto usage_out;
        }
        cam.width = cam.height = 0; /* unknown until the points are read */
    }
    if (points) {
        if (cli_load_points(cmd, points, &ps) != 0)
            goto usage_out;
    } else {
        vvs_target t;
        if (cli_parse_target(cmd, target_s, &t) != 0)
            goto usage_out;
        vvs_targetspec_format(&t, spec, sizeof spec);
        if (glob_s && src_glob(cmd, glob_s, &images, &nimages) != 0)
            goto usage_out;
        if (nimages == 0) {
            cli_error(cmd, "--target needs images (IMAGE... or --images GLOB)");
            goto usage_out;
        }
        imres = calloc((size_t)nimages, sizeof *imres);
        if (!imres) {
            cli_error(cmd, "out of memory");
            goto usage_out;
        }
        if (cli_detect_images(cmd, &t, images, nimages, &ps, imres) != 0)
            goto usage_out;
        for (i = 0; i < nimages; i++)
            nfound += imres[i].status == VVS_OK;
    }
    if (cam.width > 0 && (cam.width != ps->width || cam.height != ps->height)) {
        /* Intrinsics are tied to the image size they were calibrated at. */
        if (points)
            cli_error(cmd, "%s is for %dx%d images but %s has image %d %d", camera,
                      (int)cam.width, (int)cam.height, points, (int)ps->width, (int)ps->height);
        else
            cli_error(cmd, "%s is for %dx%d images but the images are %dx%d", camera,
                      (int)cam.width, (int)cam.height, (int)ps->width, (int)ps->height);
        goto usage_out;
    }
    if (cam.width == 0) {
        cam.width = ps->width;
        cam.height = ps->height;
    }
    vres = calloc((size_t)(ps->nviews > 0 ? ps->nviews : 1), sizeof *vres);
    if (!vres) {
        cli_error(cmd, "out of memory");
        goto usage_out;
    }

    for (i = 0; i < ps->nviews; i++) {
        const vvs_pts_view *pv = &ps->views[i];
        const vvs_point *pts = ps->pts + pv->first;
        cli_view_result *v = &vres[i];
        vvs_report rep;
        vvs_pose pose;
        vvs_err rc;
        memset(&rep, 0, sizeof rep);
        v->name = pv->name;
        v->ambiguity = VVS_R(-1.0);
        if (pv->has_guess) {
            v->method = "guess";
            vvs_pose_from_vec(pv->guess, &pose);
            rc = vvs_pose_solve(&cam, pts, pv->n, &opts, &pose, &rep);
        } else {
            vvs_real amb = VVS_R(0.0);
            vvs_pose tmp;
            int32_t planar = 0;
            v->method = "estimate";
            rc = vvs_pose_estimate(&cam, pts, pv->n, &opts, &pose, &amb, &rep);
            /* The ambiguity is reported for planar targets only (0: both
             * starts reached the same minimum); ask the initialiser which. */
            if (rc == VVS_OK && vvs_pose_init(&cam, pts, pv->n, &tmp, NULL, &planar) == VVS_OK &&
                planar)
                v->ambiguity = amb;
        }
        v->status = rc;
        v->iterations = rep.iterations;
        v->termination = rep.termination;
        v->err = rep.err;
        v->err.n = pv->n;
        iters += rep.iterations;
        if (rc == VVS_OK && vvs_pose_to_vec(&pose, v->pose) == VVS_OK) {
            v->has_pose = 1;
            memcpy(v->stddev_pose, rep.stddev_pose, sizeof v->stddev_pose);
            sum_sq += (double)rep.err.rms_px * (double)rep.err.rms_px * (double)pv->n;
            sum_abs += (double)rep.err.mean_px * (double)pv->n;
            if ((double)rep.err.max_px > max_px)
                max_px = (double)rep.err.max_px;
            if ((double)rep.cond > cond)
                cond = (double)rep.cond;
        } else {
            if (first_err == VVS_OK) {
                first_err = rc != VVS_OK ? rc : VVS_ERR_INVALID;
                if (points)
                    snprintf(errbuf, sizeof errbuf, "view '%s' (%s:%d): %s", pv->name, points,
                             (int)pv->line, vvs_strerror(first_err));
                else
                    snprintf(errbuf, sizeof errbuf, "image %s: %s", pv->name,
                             vvs_strerror(first_err));
            }
            term = rep.termination != VVS_TERM_CONVERGED ? rep.termination : term;
        }
    }

    memset(&res, 0, sizeof res);
    res.command = cmd;
    res.status = first_err;
    res.error = errbuf[0] ? errbuf : NULL;
    res.cam = cam;
    res.estimated = 0;
    res.n_points = ps->npts;
    res.iterations = (int32_t)(iters > INT32_MAX ? INT32_MAX : iters);
    res.termination = first_err == VVS_OK ? VVS_TERM_CONVERGED : term;
    res.cond = (vvs_real)cond;
    res.camera_source = camera ? camera : "--intrinsics";
    res.nviews = ps->nviews;
    res.views = vres;
    res.target = spec[0] ? spec : NULL;
    res.nimages = imres ? nimages : 0;
    res.images = imres;
    if (imres && first_err == VVS_OK && nfound < nimages) {
        first_err = VVS_ERR_NOT_FOUND;
        snprintf(errbuf, sizeof errbuf, "the target was not found in %d of %d images",
                 nimages - nfound, nimages);
        res.status = first_err;
        res.error = errbuf;
    }
    {
        /* Statistics over the points of the views that solved. */
        long n = 0, dof;
        for (i = 0; i < ps->nviews; i++)
            if (vres[i].has_pose)
                n += vres[i].err.n;
        dof = 2 * n - 6 * (long)ps->nviews;
        res.err.n = (int32_t)n;
        if (n > 0) {
            double mean = sum_abs / (double)n, ms = sum_sq / (double)n;
            res.err.mean_px = (vvs_real)mean;
            res.err.rms_px = (vvs_real)sqrt(ms);
            res.err.std_px = (vvs_real)sqrt(ms > mean * mean ? ms - mean * mean : 0.0);
            res.err.max_px = (vvs_real)max_px;
            res.sigma_px = dof > 0 ? (vvs_real)sqrt(sum_sq / (double)dof) : VVS_R(0.0);
        }
    }
    if (first_err != VVS_OK) {
        cli_error(cmd, "%s", errbuf);
        rc_exit = CLI_SOLVE_FAILED;
    }
    if (json) {
        if (cli_print_json(stdout, &res) != 0) {
            cli_error(cmd, "writing the JSON output failed");
            rc_exit = CLI_USAGE;
        }
    } else {
        cli_print_human(stdout, &res);
    }
    free(vres);
    free(imres);
    free(images);
    src_glob_free();
    return rc_exit;
usage_out:
    free(vres);
    free(imres);
    free(images);
    src_glob_free();
    return CLI_USAGE;
}
