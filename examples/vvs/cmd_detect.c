/* cmd_detect.c - `vvs detect`: find a target in image files, write the
 * correspondences (.pts) for calibrate / pose or any other tool. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "vvs/host/imgfile.h"
#include "source.h"
#include "vvs/host/targetspec.h"

static const char usage[] =
    "usage: vvs detect --target SPEC IMAGE... [--images GLOB] [-o POINTS.pts] [--json]\n"
    "\n"
    "Find the target in every image and write one view per image where it was\n"
    "found (named by the file) with the object point and the sub-pixel image\n"
    "position of every corner.\n"
    "\n"
    "  --target SPEC        chessboard:COLSxROWS:SQUARE, e.g. chessboard:9x6:0.025\n"
    "                       (COLS x ROWS inner corners; metres, or 25mm),\n"
    "                       circles:COLSxROWS:SPACING[:RADIUS] (dark discs, radius\n"
    "                       default SPACING/4), acircles:COLSxROWS:SPACING[:RADIUS]\n"
    "                       (OpenCV's asymmetric grid)\n"
    "  --images GLOB        add the files a pattern matches (quoted), in name order\n"
    "  -o, --output FILE    the .pts file ('-': standard output, the report then\n"
    "                       goes to standard error); written when a target was found\n"
    "  --json               print one JSON object instead of the report\n"
    "\n"
    "Images: the format is told by the content; this build reads %s.\n"
    "\n"
    "Exit status: 0 the target was found in every image, 1 in some or none of\n"
    "them (the report says which; the file holds the others), 2 bad arguments\n"
    "or an unreadable image (message on stderr).\n";

int cmd_detect(int argc, char **argv)
{
    const char *cmd = "detect";
    const char *target_s = NULL, *output = NULL, *glob_s = NULL;
    char **images = NULL;
    int nimages = 0, json = 0, i, rc_exit = CLI_USAGE;
    int32_t found = 0;
    vvs_target t;
    vvs_pts_set *ps = NULL;
    cli_image_result *res = NULL;
    FILE *rep;
    char spec[VVS_TARGETSPEC_MAX_LEN];

    images = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *images);
    if (!images) {
        cli_error(cmd, "out of memory");
        return CLI_USAGE;
    }
    for (i = 1; i < argc; i++) {
        const char *v;
        int r;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            printf(usage, vvs_imgfile_readable_list());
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
            goto out;                                                                              \
        var = v;                                                                                   \
        continue;                                                                                  \
    }
        OPT("--target", target_s)
        OPT("--images", glob_s)
        OPT("--output", output)
        OPT("-o", output)
#undef OPT
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            cli_error(cmd, "unknown argument '%s' (see vvs detect --help)", argv[i]);
            goto out;
        }
        images[nimages++] = argv[i];
    }
    if (!target_s) {
        cli_error(cmd, "--target SPEC is required (e.g. chessboard:9x6:0.025)");
        goto out;
    }
    if (output && !output[0]) {
        cli_error(cmd, "-o needs a file name");
        goto out;
    }
    rep = cli_report_stream(cmd, output, NULL);
    if (glob_s && src_glob(cmd, glob_s, &images, &nimages) != 0)
        goto out;
    if (nimages == 0) {
        cli_error(cmd, "no images given (see vvs detect --help)");
        goto out;
    }
    if (cli_parse_target(cmd, target_s, &t) != 0)
        goto out;
    res = calloc((size_t)nimages, sizeof *res);
    if (!res) {
        cli_error(cmd, "out of memory");
        goto out;
    }
    if (cli_detect_images(cmd, &t, images, nimages, &ps, res) != 0)
        goto out;
    found = ps->nviews;
    vvs_targetspec_format(&t, spec, sizeof spec);
    if (output && found > 0) {
        vvs_diag d;
        if (vvs_pts_write_file(output, ps, &d) != VVS_OK) {
            cli_diag(cmd, output, &d);
            goto out;
        }
    }
    if (json) {
        vvs_json_writer w;
        vvs_json_init(&w, rep, 1);
        vvs_json_obj_begin(&w);
        vvs_json_key(&w, "command");
        vvs_json_str(&w, cmd);
        vvs_json_key(&w, "status");
        vvs_json_str(&w, found == nimages ? "ok" : "not_found");
        vvs_json_key(&w, "target");
        vvs_json_str(&w, spec);
        vvs_json_key(&w, "image_size");
        vvs_json_arr_begin_flat(&w);
        vvs_json_int(&w, (long)ps->width);
        vvs_json_int(&w, (long)ps->height);
        vvs_json_arr_end(&w);
        vvs_json_key(&w, "n_found");
        vvs_json_int(&w, (long)found);
        vvs_json_key(&w, "output");
        vvs_json_str(&w, output && found > 0 ? output : NULL);
        vvs_json_key(&w, "images");
        cli_json_images(&w, res, nimages);
        vvs_json_obj_end(&w);
        if (vvs_json_end(&w) != VVS_OK) {
            cli_error(cmd, "writing the JSON output failed");
            goto out;
        }
    } else {
        fprintf(rep, "detect: %s, %d image%s, %dx%d: target found in %d\n", spec, nimages,
                nimages == 1 ? "" : "s", (int)ps->width, (int)ps->height, (int)found);
        cli_print_images(rep, res, nimages);
        if (output && found > 0 && strcmp(output, "-") != 0)
            fprintf(rep, "wrote %s (%d view%s)\n", output, (int)found, found == 1 ? "" : "s");
        else if (output && found == 0)
            fprintf(rep, "no target found: %s not written\n", output);
    }
    rc_exit = found == nimages ? CLI_OK : CLI_SOLVE_FAILED;
out:
    free(images);
    free(res);
    src_glob_free();
    return rc_exit;
}
