/* main.c - `vvs`: calibration and pose from the command line.
 *
 * One file per subcommand (cmd_*.c); this one only dispatches.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "usage: vvs COMMAND [options]\n"
    "\n"
    "Camera calibration and pose estimation by virtual visual servoing\n"
    "(Marchand & Chaumette 2001).\n"
    "\n"
    "commands:\n"
    "  calibrate   intrinsics and per-view poses from correspondences (.pts), from\n"
    "              images of a target, or from views collected from a camera\n"
    "  pose        the pose of each view (.pts or images) under a known camera\n"
    "  detect      find a calibration target in images, write its correspondences\n"
    "  track       follow a known target's pose frame to frame (camera, files,\n"
    "              or a synthetic moving target by default)\n"
    "  render      draw a synthetic frame of a target and write its exact points\n"
    "  demo        calibrate and solve a pose on built-in synthetic data\n"
    "\n"
    "'vvs COMMAND --help' describes a command.  Files: .pts correspondences\n"
    "(vvs-points 1), cameras in OpenCV FileStorage YAML, images in PGM (and\n"
    "JPEG, PNG when built with their libraries).  --json prints JSON.\n";

typedef int (*cmd_fn)(int argc, char **argv);

static const struct {
    const char *name;
    cmd_fn fn;
} commands[] = {
    {"calibrate", cmd_calibrate},
    {"pose", cmd_pose},
    {"detect", cmd_detect},
    {"track", cmd_track},
    {"render", cmd_render},
    {"demo", cmd_demo},
    {"synth", cmd_synth}, /* test-data generator; not listed in the help */
};

int main(int argc, char **argv)
{
    size_t k;
    if (argc < 2) {
        fputs(usage, stderr);
        return CLI_USAGE;
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0 ||
        strcmp(argv[1], "help") == 0) {
        if (strcmp(argv[1], "help") == 0 && argc > 2) {
            char help_flag[] = "--help";
            char *sub[2];
            sub[0] = argv[2];
            sub[1] = help_flag;
            for (k = 0; k < sizeof commands / sizeof commands[0]; k++)
                if (strcmp(argv[2], commands[k].name) == 0)
                    return commands[k].fn(2, sub);
            fprintf(stderr, "vvs: unknown command '%s'\n", argv[2]);
            return CLI_USAGE;
        }
        fputs(usage, stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("vvs %d.%d.%d (%s reals)\n", VVS_VERSION_MAJOR, VVS_VERSION_MINOR,
               VVS_VERSION_PATCH, VVS_REAL_IS_FLOAT ? "float" : "double");
        return CLI_OK;
    }
    for (k = 0; k < sizeof commands / sizeof commands[0]; k++)
        if (strcmp(argv[1], commands[k].name) == 0)
            return commands[k].fn(argc - 1, argv + 1);
    fprintf(stderr, "vvs: unknown command '%s' (see vvs --help)\n", argv[1]);
    return CLI_USAGE;
}
