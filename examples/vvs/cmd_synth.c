/* cmd_synth.c - `vvs synth`: write synthetic .pts data with known truth.
 *
 * A test-data generator (used by tests/cli/test_cli.sh), not listed in
 * `vvs --help`.  The truth goes to stdout as JSON with --json (stderr when
 * a file goes to stdout) and to a camera file with --truth.
 */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "vvs/host/camfile.h"
#include "scene.h"

static const char usage[] =
    "usage: vvs synth -o FILE [options]\n"
    "\n"
    "Write synthetic correspondences with known truth (test data).\n"
    "\n"
    "  -o, --output FILE    the .pts file to write ('-': standard output)\n"
    "  --model SPEC         truth camera model (as for calibrate; default " CLI_DEFAULT_MODEL ")\n"
    "  --target T           board (9x6 corners, 25 mm; default) or rig (the paper's 3 planes)\n"
    "  --views N            number of views (default 12)\n"
    "  --noise PX           Gaussian pixel noise, standard deviation (default 0.2)\n"
    "  --seed S             random seed (default 2001)\n"
    "  --image WxH          image size (default 640x480)\n"
    "  --guess              add a guess line per view (truth perturbed by 5 mm, 0.02 rad)\n"
    "  --truth FILE         write the truth camera there (OpenCV YAML; '-': standard\n"
    "                       output)\n"
    "  --json               print the truth (model, intrinsics, distortion, views' poses;\n"
    "                       on standard error when -o or --truth is '-')\n";

int cmd_synth(int argc, char **argv)
{
    const char *cmd = "synth";
    const char *output = NULL, *model_spec = CLI_DEFAULT_MODEL, *target = "board";
    const char *views_s = NULL, *noise_s = NULL, *seed_s = NULL, *image_s = NULL, *truth = NULL;
    int json = 0, guess = 0, i;
    vvs_scene_opts o;
    vvs_camera cam;
    static vvs_pts_set set;
    vvs_point *storage;
    vvs_pose *poses;
    vvs_rng grng;
    vvs_err rc;
    vvs_diag d;
    FILE *rep;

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
        if (strcmp(argv[i], "--guess") == 0) {
            guess = 1;
            continue;
        }
#define OPT(name, var)                                                                             \
    if ((r = cli_opt(argc, argv, &i, cmd, name, &v)) != 0) {                                       \
        if (r < 0)                                                                                 \
            return CLI_USAGE;                                                                      \
        var = v;                                                                                   \
        continue;                                                                                  \
    }
        OPT("--output", output)
        OPT("-o", output)
        OPT("--model", model_spec)
        OPT("--target", target)
        OPT("--views", views_s)
        OPT("--noise", noise_s)
        OPT("--seed", seed_s)
        OPT("--image", image_s)
        OPT("--truth", truth)
#undef OPT
        cli_error(cmd, "unknown argument '%s' (see vvs synth --help)", argv[i]);
        return CLI_USAGE;
    }
    if (!output) {
        cli_error(cmd, "-o FILE is required");
        return CLI_USAGE;
    }
    if (!(rep = cli_report_stream(cmd, output, truth)))
        return CLI_USAGE;
    memset(&o, 0, sizeof o);
    o.nviews = 12;
    o.noise_px = VVS_R(0.2);
    o.seed = 2001;
    o.width = 640;
    o.height = 480;
    if (cli_parse_model(cmd, model_spec, &o.model, &o.fix) != 0)
        return CLI_USAGE;
    if (strcmp(target, "rig") == 0) {
        o.rig = 1;
    } else if (strcmp(target, "board") != 0) {
        cli_error(cmd, "--target: board or rig, got '%s'", target);
        return CLI_USAGE;
    }
    if (views_s) {
        long n;
        if (cli_parse_long(views_s, 1, VVS_MAX_VIEWS, &n) != 0) {
            cli_error(cmd, "--views: an integer in [1, %d], got '%s'", VVS_MAX_VIEWS, views_s);
            return CLI_USAGE;
        }
        o.nviews = (int32_t)n;
    }
    if (noise_s) {
        vvs_real n;
        if (cli_parse_reals(noise_s, &n, 1) != 0 || n < VVS_R(0.0)) {
            cli_error(cmd, "--noise: a number >= 0, got '%s'", noise_s);
            return CLI_USAGE;
        }
        o.noise_px = (vvs_real)n;
    }
    if (seed_s) {
        long n;
        if (cli_parse_long(seed_s, 0, 2147483647L, &n) != 0) {
            cli_error(cmd, "--seed: an integer in [0, 2147483647], got '%s'", seed_s);
            return CLI_USAGE;
        }
        o.seed = (uint64_t)n;
    }
    if (image_s) {
        char wbuf[16];
        const char *x = strchr(image_s, 'x');
        long w, h;
        size_t wl = x ? (size_t)(x - image_s) : 0;
        if (!x || wl == 0 || wl >= sizeof wbuf) {
            cli_error(cmd, "--image: WxH, got '%s'", image_s);
            return CLI_USAGE;
        }
        memcpy(wbuf, image_s, wl);
        wbuf[wl] = '\0';
        if (cli_parse_long(wbuf, 64, 100000, &w) != 0 || cli_parse_long(x + 1, 64, 100000, &h) != 0) {
            cli_error(cmd, "--image: WxH with sides in [64, 100000], got '%s'", image_s);
            return CLI_USAGE;
        }
        o.width = (int32_t)w;
        o.height = (int32_t)h;
    }

    vvs_scene_truth_camera(&o, &cam);
    storage = malloc((size_t)o.nviews * SCENE_MAX_OBJ * sizeof *storage);
    poses = malloc((size_t)o.nviews * sizeof *poses);
    if (!storage || !poses) {
        free(storage);
        free(poses);
        cli_error(cmd, "out of memory");
        return CLI_USAGE;
    }
    vvs_pts_init(&set, storage, o.nviews * SCENE_MAX_OBJ);
    vvs_rng_seed(&grng, o.seed ^ 0x5eedULL);
    rc = scene_make(&o, &cam, &set, poses, guess ? &grng : NULL);
    if (rc != VVS_OK) {
        cli_error(cmd, "cannot make the scene: %s", vvs_strerror(rc));
        free(storage);
        free(poses);
        return CLI_SOLVE_FAILED;
    }
    if (vvs_pts_write_file(output, &set, &d) != VVS_OK) {
        cli_diag(cmd, output, &d);
        free(storage);
        free(poses);
        return CLI_USAGE;
    }
    if (truth && vvs_camfile_write_file(truth, &cam, -1.0, &d) != VVS_OK) {
        cli_diag(cmd, truth, &d);
        free(storage);
        free(poses);
        return CLI_USAGE;
    }
    if (json) {
        vvs_json_writer w;
        int32_t np = vvs_model_nparams(cam.model);
        vvs_json_init(&w, rep, 1);
        vvs_json_obj_begin(&w);
        vvs_json_key(&w, "model");
        vvs_json_str(&w, vvs_model_name(cam.model));
        vvs_json_key(&w, "image_size");
        vvs_json_arr_begin_flat(&w);
        vvs_json_int(&w, (long)cam.width);
        vvs_json_int(&w, (long)cam.height);
        vvs_json_arr_end(&w);
        vvs_json_key(&w, "intrinsics");
        vvs_json_obj_begin(&w);
        for (i = 0; i < 4; i++) {
            vvs_json_key(&w, vvs_param_name(cam.model, i));
            vvs_json_num(&w, (double)cam.p[i]);
        }
        vvs_json_obj_end(&w);
        vvs_json_key(&w, "distortion");
        vvs_json_obj_begin(&w);
        for (i = 4; i < np; i++) {
            vvs_json_key(&w, vvs_param_name(cam.model, i));
            vvs_json_num(&w, (double)cam.p[i]);
        }
        vvs_json_obj_end(&w);
        vvs_json_key(&w, "views");
        vvs_json_arr_begin(&w);
        for (i = 0; i < o.nviews; i++) {
            vvs_real v[6];
            int k;
            vvs_pose_to_vec(&poses[i], v);
            vvs_json_obj_begin(&w);
            vvs_json_key(&w, "name");
            vvs_json_str(&w, set.views[i].name);
            vvs_json_key(&w, "pose");
            vvs_json_arr_begin_flat(&w);
            for (k = 0; k < 6; k++)
                vvs_json_num(&w, (double)v[k]);
            vvs_json_arr_end(&w);
            vvs_json_obj_end(&w);
        }
        vvs_json_arr_end(&w);
        vvs_json_obj_end(&w);
        if (vvs_json_end(&w) != VVS_OK) {
            free(storage);
            free(poses);
            cli_error(cmd, "writing the JSON output failed");
            return CLI_USAGE;
        }
    }
    free(storage);
    free(poses);
    return CLI_OK;
}
