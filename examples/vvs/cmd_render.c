/* cmd_render.c - `vvs render`: a synthetic frame of a target, with the truth.
 *
 * vvs_render_target draws the target through any camera model (distortion
 * included) at the given pose; the frame goes to a PGM file and the exact
 * image positions of the target's points to a .pts file (one view, the
 * true pose on its guess line).
 */
#include "cli.h"

#include <math.h>
#include <stddef.h>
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

/* The arguments as given. */
typedef struct render_args {
    const char *target, *camera, *intr, *pose, *look, *size, *noise, *blur, *light, *occ;
    const char *seed, *output, *truth, *ss;
} render_args;

static const cli_option render_options[] = {
    {"--target", NULL, CLI_VALUE, offsetof(render_args, target), NULL},
    {"--camera", NULL, CLI_VALUE, offsetof(render_args, camera), NULL},
    {"--intrinsics", NULL, CLI_VALUE, offsetof(render_args, intr), NULL},
    {"--pose", NULL, CLI_VALUE, offsetof(render_args, pose), NULL},
    {"--look", NULL, CLI_VALUE, offsetof(render_args, look), NULL},
    {"--size", NULL, CLI_VALUE, offsetof(render_args, size), NULL},
    {"--noise", NULL, CLI_VALUE, offsetof(render_args, noise), NULL},
    {"--blur", NULL, CLI_VALUE, offsetof(render_args, blur), NULL},
    {"--light", NULL, CLI_VALUE, offsetof(render_args, light), NULL},
    {"--occlude", NULL, CLI_VALUE, offsetof(render_args, occ), NULL},
    {"--seed", NULL, CLI_VALUE, offsetof(render_args, seed), NULL},
    {"--supersample", NULL, CLI_VALUE, offsetof(render_args, ss), NULL},
    {"--output", "-o", CLI_VALUE, offsetof(render_args, output), NULL},
    {"--truth", NULL, CLI_VALUE, offsetof(render_args, truth), NULL},
};

/* One run. */
typedef struct render_run {
    const char *cmd;
    render_args a;
    vvs_target t;
    vvs_camera cam;
    vvs_pose cMo;
    vvs_render_opts ro;
    int32_t w, h, npts;
    FILE *rep;
    uint8_t *pix;
    vvs_real *work;
    vvs_point *tp;
} render_run;

/* --noise, --blur, --light, --occlude. */
static int parse_look(render_run *r)
{
    const render_args *a = &r->a;
    vvs_render_opts *ro = &r->ro;
    int k;
    if (a->noise && (cli_parse_reals(a->noise, &ro->noise_sigma, 1) != 0 ||
                     ro->noise_sigma < VVS_R(0.0) || ro->noise_sigma > VVS_R(100.0))) {
        cli_error(r->cmd, "--noise: grey levels in [0, 100], got '%s'", a->noise);
        return -1;
    }
    if (a->blur && (cli_parse_reals(a->blur, &ro->blur_sigma, 1) != 0 ||
                    ro->blur_sigma < VVS_R(0.0) ||
                    ro->blur_sigma * VVS_R(3.0) > (vvs_real)VVS_RENDER_MAX_BLUR_RADIUS)) {
        cli_error(r->cmd, "--blur: pixels in [0, %g], got '%s'",
                  (double)VVS_RENDER_MAX_BLUR_RADIUS / 3.0, a->blur);
        return -1;
    }
    if (a->light) {
        vvs_real l[2];
        if (cli_parse_reals(a->light, l, 2) != 0 || fabs((double)l[0]) >= 1.0 ||
            fabs((double)l[1]) >= 1.0) {
            cli_error(r->cmd, "--light: LU,LV each in (-1, 1), got '%s'", a->light);
            return -1;
        }
        ro->light_u = l[0];
        ro->light_v = l[1];
    }
    if (a->occ) {
        vvs_real o[4];
        if (cli_parse_reals(a->occ, o, 4) != 0) {
            cli_error(r->cmd, "--occlude: X0,Y0,X1,Y1 in pixels, got '%s'", a->occ);
            return -1;
        }
        for (k = 0; k < 4; k++) {
            double c = (double)o[k];
            ro->occluder[k] = (int32_t)(c < -1e6 ? -1e6 : c > 1e6 ? 1e6 : c);
        }
    }
    return 0;
}

/* --seed, --supersample. */
static int parse_sampling(render_run *r)
{
    long n;
    if (r->a.seed) {
        if (cli_parse_long(r->a.seed, 0, 2147483647L, &n) != 0) {
            cli_error(r->cmd, "--seed: an integer in [0, 2147483647], got '%s'", r->a.seed);
            return -1;
        }
        r->ro.seed = (uint64_t)n;
    }
    if (r->a.ss) {
        if (cli_parse_long(r->a.ss, 1, 16, &n) != 0) {
            cli_error(r->cmd, "--supersample: an integer in [1, 16], got '%s'", r->a.ss);
            return -1;
        }
        r->ro.supersample = (int32_t)n;
    }
    return 0;
}

/* --pose or --look into r->cMo. */
static int parse_pose(render_run *r)
{
    const char *look = r->a.look;
    vvs_real lv[4] = {0, 0, 0, 0};
    vvs_vec3 c;
    if (r->a.pose) {
        vvs_real pv[6];
        if (cli_parse_reals(r->a.pose, pv, 6) != 0) {
            cli_error(r->cmd, "--pose: tx,ty,tz,rx,ry,rz (metres, radians), got '%s'", r->a.pose);
            return -1;
        }
        vvs_pose_from_vec(pv, &r->cMo);
        return 0;
    }
    if (cli_parse_reals(look, lv, 4) != 0 && cli_parse_reals(look, lv, 3) != 0) {
        cli_error(r->cmd, "--look: DIST,TILT,AZ[,ROLL] (metres, degrees), got '%s'", look);
        return -1;
    }
    if (!(lv[0] > VVS_R(0.0))) {
        cli_error(r->cmd, "--look: the distance must be positive, got '%s'", look);
        return -1;
    }
    /* the centre of the point grid */
    vvs_target_point(&r->t, r->t.rows * r->t.cols - 1, &c);
    c.x *= VVS_R(0.5);
    c.y *= VVS_R(0.5);
    vvs_synth_look_at(&c, lv[0], lv[1], lv[2], lv[3], &r->cMo);
    return 0;
}

/* --size against the camera's. */
static int parse_size(render_run *r)
{
    if (r->cam.width > 0 && r->cam.height > 0) {
        r->w = r->cam.width;
        r->h = r->cam.height;
    }
    if (!r->a.size)
        return 0;
    if (cli_parse_size(r->a.size, &r->w, &r->h) != 0 || r->w > VVS_RENDER_MAX_WIDTH) {
        cli_error(r->cmd, "--size: WxH with sides in [1, %d], got '%s'", VVS_RENDER_MAX_WIDTH,
                  r->a.size);
        return -1;
    }
    if (r->cam.width > 0 && (r->cam.width != r->w || r->cam.height != r->h)) {
        cli_error(r->cmd, "--size %dx%d differs from the camera's %dx%d (intrinsics belong to "
                          "one image size)",
                  (int)r->w, (int)r->h, (int)r->cam.width, (int)r->cam.height);
        return -1;
    }
    return 0;
}

/* Parse and check everything: 0, CLI_PARSE_HELP or -1. */
static int setup(render_run *r, int argc, char **argv)
{
    cli_table tab = CLI_TABLE(render_options, NULL);
    const render_args *a = &r->a;
    int p;
    tab.args = &r->a;
    p = cli_parse(r->cmd, argc, argv, &tab, 1, NULL, NULL);
    if (p == CLI_PARSE_HELP) {
        fputs(usage, stdout);
        return cli_usage_check(r->cmd, usage, &tab, 1) == 0 ? p : -1;
    }
    if (p != CLI_PARSE_OK)
        return -1;
    if (!a->target) {
        cli_error(r->cmd, "--target SPEC is required (e.g. chessboard:9x6:0.025)");
        return -1;
    }
    if (!a->output || !a->output[0]) {
        cli_error(r->cmd, "-o FRAME.pgm is required");
        return -1;
    }
    if (!(r->rep = cli_report_stream(r->cmd, a->output, a->truth)))
        return -1;
    if (!a->pose == !a->look) {
        cli_error(r->cmd, "give exactly one of --pose tx,ty,tz,rx,ry,rz and --look "
                          "DIST,TILT,AZ[,ROLL]");
        return -1;
    }
    if (cli_parse_target(r->cmd, a->target, &r->t) != 0 ||
        cli_load_camera(r->cmd, a->camera, a->intr, &r->cam) != 0 || parse_size(r) != 0)
        return -1;
    r->ro.seed = 1;
    if (parse_look(r) != 0 || parse_sampling(r) != 0 || parse_pose(r) != 0)
        return -1;
    if (r->cam.width == 0) {
        r->cam.width = r->w;
        r->cam.height = r->h;
    }
    return 0;
}

/* --truth: the exact points as a one-view .pts file. */
static int write_truth(render_run *r)
{
    static vvs_pts_set set;
    vvs_point *store = malloc((size_t)r->npts * sizeof *store);
    vvs_real pv[6];
    char name[VVS_PTS_NAME_MAX];
    const char *b = base_name(r->a.output);
    size_t bl = strlen(b), j;
    vvs_diag d;
    if (bl > VVS_PTS_NAME_MAX - 1)
        b += bl - (VVS_PTS_NAME_MAX - 1);
    for (j = 0; b[j]; j++)
        name[j] = (b[j] > ' ' && b[j] < 127) ? b[j] : '_';
    name[j] = '\0';
    if (!store) {
        cli_error(r->cmd, "out of memory");
        return -1;
    }
    vvs_pts_init(&set, store, r->npts);
    set.width = r->w;
    set.height = r->h;
    vvs_pose_to_vec(&r->cMo, pv);
    if (vvs_pts_add_view(&set, name, pv, r->tp, r->npts, &d) != VVS_OK ||
        vvs_pts_write_file(r->a.truth, &set, &d) != VVS_OK) {
        cli_diag(r->cmd, r->a.truth, &d);
        free(store);
        return -1;
    }
    free(store);
    return 0;
}

/* Render, write the frame (and the truth), report: the exit status. */
static int render(render_run *r)
{
    int32_t w = r->w, h = r->h, inside = 0, k;
    char spec[VVS_TARGETSPEC_MAX_LEN], comment[256];
    vvs_image_mut frame;
    vvs_image view;
    vvs_diag d;
    vvs_err e;
    r->npts = r->t.rows * r->t.cols;
    r->pix = malloc((size_t)w * (size_t)h);
    r->work = malloc(VVS_RENDER_WORK_LEN(w) * sizeof *r->work);
    r->tp = malloc((size_t)r->npts * sizeof *r->tp);
    if (!r->pix || !r->work || !r->tp) {
        cli_error(r->cmd, "out of memory");
        return CLI_USAGE;
    }
    frame.data = r->pix;
    frame.width = w;
    frame.height = h;
    frame.stride = w;
    e = vvs_render_target(&r->t, &r->cam, &r->cMo, &r->ro, r->work, VVS_RENDER_WORK_LEN(w),
                          &frame, r->tp, r->npts);
    if (e != VVS_OK) {
        if (e == VVS_ERR_BEHIND_CAMERA)
            cli_error(r->cmd, "cannot render: a point of the target is behind the camera (check "
                              "--pose: t is camera-from-target, tz > 0 in front)");
        else
            cli_error(r->cmd, "cannot render: %s", vvs_strerror(e));
        return CLI_USAGE;
    }
    for (k = 0; k < r->npts; k++)
        if (r->tp[k].img.x >= VVS_R(-0.5) && r->tp[k].img.y >= VVS_R(-0.5) &&
            r->tp[k].img.x < (vvs_real)w - VVS_R(0.5) && r->tp[k].img.y < (vvs_real)h - VVS_R(0.5))
            inside++;
    vvs_targetspec_format(&r->t, spec, sizeof spec);
    snprintf(comment, sizeof comment, "vvs render %s", spec);
    view.data = r->pix;
    view.width = w;
    view.height = h;
    view.stride = w;
    view.pixel_stride = 1;
    if (vvs_imgfile_write(r->a.output, &view, comment, &d) != VVS_OK) {
        cli_diag(r->cmd, r->a.output, &d);
        return CLI_USAGE;
    }
    if (r->a.truth && write_truth(r) != 0)
        return CLI_USAGE;
    fprintf(r->rep, "render: %s %dx%d, %s, %d of %d points inside the frame\n", r->a.output,
            (int)w, (int)h, spec, (int)inside, (int)r->npts);
    if (r->a.truth)
        fprintf(r->rep, "truth: %s\n", r->a.truth);
    return CLI_OK;
}

int cmd_render(int argc, char **argv)
{
    render_run r;
    int p, rc;
    memset(&r, 0, sizeof r);
    r.cmd = "render";
    r.w = 640;
    r.h = 480;
    p = setup(&r, argc, argv);
    if (p != CLI_PARSE_OK)
        return p == CLI_PARSE_HELP ? CLI_OK : CLI_USAGE;
    rc = render(&r);
    free(r.pix);
    free(r.work);
    free(r.tp);
    return rc;
}
