/* source.h - the tool's frame sources: a V4L2 or libcamera camera, image
 * files, or the synthetic moving target (motion.h, through the fake port's
 * render hook).  One source per run. */
#ifndef VVS_CLI_SOURCE_H
#define VVS_CLI_SOURCE_H

#include "cli.h"
#include "vvs/synth.h"
#include "vvs/capture.h"

typedef enum src_kind {
    SRC_SYNTHETIC = 0,
    SRC_V4L2 = 1,
    SRC_LIBCAMERA = 2,
    SRC_IMAGES = 3
} src_kind;

typedef struct src_config {
    src_kind kind;
    const char *name;       /* V4L2: device node (NULL: /dev/video0); libcamera:
                               camera id (NULL: the first); images: a glob pattern
                               (NULL: use paths) */
    char *const *paths;     /* images: explicit files, when name is NULL */
    int32_t npaths;
    int32_t width, height;  /* requested size, pixels; 0 = the source's default */
    uint32_t fps;           /* requested rate; 0 = the source's default */
    /* synthetic only */
    vvs_target target;
    vvs_camera cam;         /* its width x height is the frame size */
    vvs_motion_opts motion;
    vvs_render_opts render;
} src_config;

typedef struct src_frame {
    vvs_image image;        /* grey view, valid until src_release */
    uint64_t timestamp_ns;  /* the port's (devices: CLOCK_MONOTONIC capture time) */
    uint32_t sequence;
    uint32_t dropped;       /* frames the port discarded before this one */
    const char *path;       /* images: the file */
    int32_t has_truth;      /* synthetic: truth holds the true pose */
    vvs_pose truth;
    double t_ms;            /* cli_now_ms() when the frame was in hand */
    double acquire_ms;      /* time spent acquiring it (synthetic: rendering) */
    /* ---- internal ---- */
    vvs_frame vf;
    int32_t held;
} src_frame;

/* Source options shared by track and calibrate, as given. */
typedef struct src_args {
    int32_t nsources;        /* how many of --synthetic/--device/--libcamera/--images */
    src_kind kind;
    const char *name;        /* device node, camera id, glob */
    const char *size, *fps, *noise, *blur, *seed, *speed, *supersample;
} src_args;

/* If argv[*i] is a source option, take it (and its value), advance *i and
 * return 1; -1 after printing an error; 0 for another argument. */
int src_parse_arg(int argc, char **argv, int *i, const char *cmd, src_args *a);

/* Usage lines of the source options. */
extern const char src_usage[];

/* Turn a into c (kind, name, size, rate, synthetic noise...; c->target,
 * c->cam and the synthetic defaults are the caller's).  0 or -1 (message
 * printed). */
int src_args_apply(const char *cmd, const src_args *a, src_config *c);

/* Open and start the source.  0 on success; -1 with a message printed.
 * desc (cap bytes) receives a description ("v4l2 /dev/video0: 640x480 YUYV
 * 30/1 fps"). */
int src_open(const char *cmd, const src_config *c, char *desc, size_t cap);

/* The next frame.  VVS_OK; VVS_ERR_NOT_FOUND after the last image; the
 * port's error otherwise (d says more for images). */
vvs_err src_next(src_frame *f, int32_t timeout_ms, vvs_diag *d);

/* Give the frame back. */
void src_release(src_frame *f);

/* Stop and close. */
void src_close(void);

/* Append the files matching pattern (in name order) to the malloc'd list
 * *paths of *n entries (reallocated).  The names live until
 * src_glob_free.  0, or -1 with a message printed. */
int src_glob(const char *cmd, const char *pattern, char ***paths, int *n);
void src_glob_free(void);

/* Frame size the open source delivers. */
void src_size(int32_t *w, int32_t *h);

#endif /* VVS_CLI_SOURCE_H */
