/* cmd_render.c - `vvs render`: a synthetic frame of a target, with the truth.
 *
 * vvs_render_target draws the target through any camera model (distortion
 * included) at the given pose; the frame goes to a PGM file and the exact
 * image positions of the target's points to a .pts file (one view, the
 * true pose on its guess line).
 */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/imgfile.h"
#include "vvs/synth.h"
#include "vvs/host/targetspec.h"
#include "vvs/render.h"

static const char usage[] =
    "usage: vvs render --target SPEC (--camera FILE | --intrinsics px,py,u0,v0)\n"
    "                  (--pose tx,ty,tz,rx,ry,rz | --look DIST,TILT,AZ[,ROLL]) -o FRAME.pgm\n"
    "                  [options]\n"
    "\n"
    "Render an 8-bit grey frame of a planar target seen by a camera, and the exact\n"
    "image positions of its points (the truth).\n"
    "\n"
    "  --target SPEC        chessboard:COLSxROWS:SQUARE (inner corners, e.g.\n"
    "                       chessboard:9x6:0.025), circles:COLSxROWS:SPACING[:RADIUS],\n"
    "                       acircles:COLSxROWS:SPACING[:RADIUS]; metres or 25mm\n"
    "  --camera FILE        camera file (OpenCV YAML), any model and its distortion\n"
    "  --intrinsics P       px,py,u0,v0 (pixels) of a distortion-free camera\n"
    "  --pose P             camera-from-target tx,ty,tz (m), rx,ry,rz (theta-u, rad)\n"
    "  --look D,T,A[,R]     the camera D metres from the target's centre, its axis\n"
    "                       tilted T degrees towards azimuth A, rolled R degrees\n"
    "  --size WxH           frame size (default: the camera file's, else 640x480)\n"
    "  --noise S            additive Gaussian noise, grey levels (default 0)\n"
    "  --blur S             Gaussian blur, pixels (default 0; at most 4)\n"
    "  --light LU,LV        relative light change across the frame (default 0,0)\n"
    "  --occlude X0,Y0,X1,Y1  a black rectangle over the frame (pixels, half-open)\n"
    "  --seed N             noise seed (default 1)\n"
    "  --supersample N      samples per pixel side on edge pixels (default 8)\n"
    "  -o, --output FILE    the frame: binary PGM, or PNG / JPEG (quality 95) when the\n"
    "                       name ends in .png / .jpg and the build has the library\n"
    "                       ('-': PGM on standard output)\n"
    "  --truth FILE         the truth (.pts: one view named after the frame, with the\n"
    "                       true pose as its guess line; '-': standard output)\n"
    "\n"
    "The report goes to standard output, or to standard error when a file does.\n"
    "\n"
    "A circle's truth is the projection of the disc's centre, which under\n"
    "perspective is not the centre of the disc's image.\n"
    "\n"
    "Exit status: 0 written, 2 bad arguments, a pose that puts the target behind\n"
    "the camera, or a file that cannot be written (message on stderr).\n";

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s && s[1] ? s + 1 : p;
}

int cmd_render(int argc, char **argv)
{
    const char *cmd = "render";
    const char *target_s = NULL, *camera = NULL, *intr = NULL, *pose_s = NULL, *look_s = NULL;
    const char *size_s = NULL, *noise_s = NULL, *blur_s = NULL, *light_s = NULL, *occ_s = NULL;
    const char *seed_s = NULL, *output = NULL, *truth = NULL, *ss_s = NULL;
    vvs_target t;
    vvs_camera cam;
    vvs_pose cMo;
    vvs_render_opts ro;
    vvs_image_mut frame;
    vvs_image view;
    vvs_real *work = NULL;
    vvs_point *tp = NULL;
    uint8_t *pix = NULL;
    int32_t w = 640, h = 480, npts, inside = 0, k;
    int i, rc_exit = CLI_USAGE;
    vvs_err e;
    vvs_diag d;
    FILE *rep;
    char spec[VVS_TARGETSPEC_MAX_LEN], comment[256];

    for (i = 1; i < argc; i++) {
        const char *v;
        int r;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            return CLI_OK;
        }
#define OPT(name, var)                                                                             \
    if ((r = cli_opt(argc, argv, &i, cmd, name, &v)) != 0) {                                       \
        if (r < 0)                                                                                 \
            return CLI_USAGE;                                                                      \
        var = v;                                                                                   \
        continue;                                                                                  \
    }
        OPT("--target", target_s)
        OPT("--camera", camera)
        OPT("--intrinsics", intr)
        OPT("--pose", pose_s)
        OPT("--look", look_s)
        OPT("--size", size_s)
        OPT("--noise", noise_s)
        OPT("--blur", blur_s)
        OPT("--light", light_s)
        OPT("--occlude", occ_s)
        OPT("--seed", seed_s)
        OPT("--supersample", ss_s)
        OPT("--output", output)
        OPT("-o", output)
        OPT("--truth", truth)
#undef OPT
        cli_error(cmd, "unknown argument '%s' (see vvs render --help)", argv[i]);
        return CLI_USAGE;
    }
    if (!target_s) {
        cli_error(cmd, "--target SPEC is required (e.g. chessboard:9x6:0.025)");
        return CLI_USAGE;
    }
    if (!output || !output[0]) {
        cli_error(cmd, "-o FRAME.pgm is required");
        return CLI_USAGE;
    }
    if (!(rep = cli_report_stream(cmd, output, truth)))
        return CLI_USAGE;
    if (!pose_s == !look_s) {
        cli_error(cmd, "give exactly one of --pose tx,ty,tz,rx,ry,rz and --look DIST,TILT,AZ[,ROLL]");
        return CLI_USAGE;
    }
    if (cli_parse_target(cmd, target_s, &t) != 0 || cli_load_camera(cmd, camera, intr, &cam) != 0)
        return CLI_USAGE;
    if (cam.width > 0 && cam.height > 0) {
        w = cam.width;
        h = cam.height;
    }
    if (size_s) {
        if (cli_parse_size(size_s, &w, &h) != 0 || w > VVS_RENDER_MAX_WIDTH) {
            cli_error(cmd, "--size: WxH with sides in [1, %d], got '%s'", VVS_RENDER_MAX_WIDTH,
                      size_s);
            return CLI_USAGE;
        }
        if (cam.width > 0 && (cam.width != w || cam.height != h)) {
            cli_error(cmd, "--size %dx%d differs from the camera's %dx%d (intrinsics belong to "
                           "one image size)",
                      (int)w, (int)h, (int)cam.width, (int)cam.height);
            return CLI_USAGE;
        }
    }
    memset(&ro, 0, sizeof ro);
    ro.seed = 1;
    if (noise_s && (cli_parse_reals(noise_s, &ro.noise_sigma, 1) != 0 ||
                    ro.noise_sigma < VVS_R(0.0) || ro.noise_sigma > VVS_R(100.0))) {
        cli_error(cmd, "--noise: grey levels in [0, 100], got '%s'", noise_s);
        return CLI_USAGE;
    }
    if (blur_s && (cli_parse_reals(blur_s, &ro.blur_sigma, 1) != 0 || ro.blur_sigma < VVS_R(0.0) ||
                   ro.blur_sigma * VVS_R(3.0) > (vvs_real)VVS_RENDER_MAX_BLUR_RADIUS)) {
        cli_error(cmd, "--blur: pixels in [0, %g], got '%s'",
                  (double)VVS_RENDER_MAX_BLUR_RADIUS / 3.0, blur_s);
        return CLI_USAGE;
    }
    if (light_s) {
        vvs_real l[2];
        if (cli_parse_reals(light_s, l, 2) != 0 || fabs((double)l[0]) >= 1.0 ||
            fabs((double)l[1]) >= 1.0) {
            cli_error(cmd, "--light: LU,LV each in (-1, 1), got '%s'", light_s);
            return CLI_USAGE;
        }
        ro.light_u = l[0];
        ro.light_v = l[1];
    }
    if (occ_s) {
        vvs_real o[4];
        if (cli_parse_reals(occ_s, o, 4) != 0) {
            cli_error(cmd, "--occlude: X0,Y0,X1,Y1 in pixels, got '%s'", occ_s);
            return CLI_USAGE;
        }
        for (k = 0; k < 4; k++) {
            double c = (double)o[k];
            ro.occluder[k] = (int32_t)(c < -1e6 ? -1e6 : c > 1e6 ? 1e6 : c);
        }
    }
    if (seed_s) {
        long s;
        if (cli_parse_long(seed_s, 0, 2147483647L, &s) != 0) {
            cli_error(cmd, "--seed: an integer in [0, 2147483647], got '%s'", seed_s);
            return CLI_USAGE;
        }
        ro.seed = (uint64_t)s;
    }
    if (ss_s) {
        long n;
        if (cli_parse_long(ss_s, 1, 16, &n) != 0) {
            cli_error(cmd, "--supersample: an integer in [1, 16], got '%s'", ss_s);
            return CLI_USAGE;
        }
        ro.supersample = (int32_t)n;
    }
    if (pose_s) {
        vvs_real pv[6];
        if (cli_parse_reals(pose_s, pv, 6) != 0) {
            cli_error(cmd, "--pose: tx,ty,tz,rx,ry,rz (metres, radians), got '%s'", pose_s);
            return CLI_USAGE;
        }
        vvs_pose_from_vec(pv, &cMo);
    } else {
        vvs_real lv[4] = {0, 0, 0, 0};
        vvs_vec3 c;
        if (cli_parse_reals(look_s, lv, 4) != 0 && cli_parse_reals(look_s, lv, 3) != 0) {
            cli_error(cmd, "--look: DIST,TILT,AZ[,ROLL] (metres, degrees), got '%s'", look_s);
            return CLI_USAGE;
        }
        if (!(lv[0] > VVS_R(0.0))) {
            cli_error(cmd, "--look: the distance must be positive, got '%s'", look_s);
            return CLI_USAGE;
        }
        /* the centre of the point grid */
        vvs_target_point(&t, t.rows * t.cols - 1, &c);
        c.x *= VVS_R(0.5);
        c.y *= VVS_R(0.5);
        vvs_synth_look_at(&c, (vvs_real)lv[0], (vvs_real)lv[1], (vvs_real)lv[2], (vvs_real)lv[3], &cMo);
    }
    if (cam.width == 0) {
        cam.width = w;
        cam.height = h;
    }

    npts = t.rows * t.cols;
    pix = malloc((size_t)w * (size_t)h);
    work = malloc(VVS_RENDER_WORK_LEN(w) * sizeof *work);
    tp = malloc((size_t)npts * sizeof *tp);
    if (!pix || !work || !tp) {
        cli_error(cmd, "out of memory");
        goto out;
    }
    frame.data = pix;
    frame.width = w;
    frame.height = h;
    frame.stride = w;
    e = vvs_render_target(&t, &cam, &cMo, &ro, work, VVS_RENDER_WORK_LEN(w), &frame, tp, npts);
    if (e != VVS_OK) {
        if (e == VVS_ERR_BEHIND_CAMERA)
            cli_error(cmd, "cannot render: a point of the target is behind the camera (check "
                           "--pose: t is camera-from-target, tz > 0 in front)");
        else
            cli_error(cmd, "cannot render: %s", vvs_strerror(e));
        goto out;
    }
    for (k = 0; k < npts; k++)
        if (tp[k].img.x >= VVS_R(-0.5) && tp[k].img.y >= VVS_R(-0.5) &&
            tp[k].img.x < (vvs_real)w - VVS_R(0.5) && tp[k].img.y < (vvs_real)h - VVS_R(0.5))
            inside++;
    vvs_targetspec_format(&t, spec, sizeof spec);
    snprintf(comment, sizeof comment, "vvs render %s", spec);
    view.data = pix;
    view.width = w;
    view.height = h;
    view.stride = w;
    view.pixel_stride = 1;
    if (vvs_imgfile_write(output, &view, comment, &d) != VVS_OK) {
        cli_diag(cmd, output, &d);
        goto out;
    }
    if (truth) {
        static vvs_pts_set set;
        vvs_point *store = malloc((size_t)npts * sizeof *store);
        vvs_real pv[6];
        char name[VVS_PTS_NAME_MAX];
        const char *b = base_name(output);
        size_t bl = strlen(b), j;
        if (bl > VVS_PTS_NAME_MAX - 1)
            b += bl - (VVS_PTS_NAME_MAX - 1);
        for (j = 0; b[j]; j++)
            name[j] = (b[j] > ' ' && b[j] < 127) ? b[j] : '_';
        name[j] = '\0';
        if (!store) {
            cli_error(cmd, "out of memory");
            goto out;
        }
        vvs_pts_init(&set, store, npts);
        set.width = w;
        set.height = h;
        vvs_pose_to_vec(&cMo, pv);
        if (vvs_pts_add_view(&set, name, pv, tp, npts, &d) != VVS_OK ||
            vvs_pts_write_file(truth, &set, &d) != VVS_OK) {
            cli_diag(cmd, truth, &d);
            free(store);
            goto out;
        }
        free(store);
    }
    fprintf(rep, "render: %s %dx%d, %s, %d of %d points inside the frame\n", output, (int)w,
            (int)h, spec, (int)inside, (int)npts);
    if (truth)
        fprintf(rep, "truth: %s\n", truth);
    rc_exit = CLI_OK;
out:
    free(pix);
    free(work);
    free(tp);
    return rc_exit;
}
