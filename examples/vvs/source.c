/* source.c - frame sources of the tool (see source.h). */
#define _POSIX_C_SOURCE 200809L /* glob, readlink, dlopen */
#include "source.h"

#include <glob.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/imgfile.h"
#include "vvs/capture_fake.h"
#include "vvs/capture_v4l2.h"
#ifdef VVS_WITH_LIBCAMERA
#include <dlfcn.h>
#include <unistd.h>
#include "vvs/capture_libcamera.h"
#define LIBCAMERA_MODULE "vvs-libcamera.so"
#endif

#define MJPEG_MAX_PIXELS (4096u * 2160u)

const char src_usage[] =
    "  --synthetic          a rendered moving target with known truth (the default)\n"
    "  --device DEV         a V4L2 camera (e.g. /dev/video0)\n"
    "  --libcamera [ID]     a libcamera camera (default: the first)\n"
    "  --images GLOB        image files (quote the pattern), in name order\n"
    "  --size WxH           frame size to ask the camera for (synthetic: the\n"
    "                       camera's, default 640x480)\n"
    "  --fps N              frame rate to ask for (synthetic: its clock, default 30)\n"
    "  --noise S, --blur S  synthetic: noise (grey levels, default 2) and blur\n"
    "                       (pixels, default 0.7)\n"
    "  --seed N             synthetic: noise seed (default 1)\n"
    "  --speed X            synthetic: motion speed factor (default 1)\n"
    "  --supersample N      synthetic: samples per pixel side on edge pixels (default 8)\n";

int src_parse_arg(int argc, char **argv, int *i, const char *cmd, src_args *a)
{
    const char *v;
    int r;
    if (strcmp(argv[*i], "--synthetic") == 0) {
        a->nsources++;
        a->kind = SRC_SYNTHETIC;
        return 1;
    }
    if (strcmp(argv[*i], "--libcamera") == 0 || strncmp(argv[*i], "--libcamera=", 12) == 0) {
        a->nsources++;
        a->kind = SRC_LIBCAMERA;
        a->name = NULL;
        if (argv[*i][11] == '=')
            a->name = argv[*i] + 12;
        else if (*i + 1 < argc && argv[*i + 1][0] != '-')
            a->name = argv[++*i];
        return 1;
    }
#define OPT(nm, var)                                                                              \
    if ((r = cli_opt(argc, argv, i, cmd, nm, &v)) != 0) {                                         \
        if (r < 0)                                                                                \
            return -1;                                                                            \
        var = v;                                                                                  \
        return 1;                                                                                 \
    }
    if ((r = cli_opt(argc, argv, i, cmd, "--device", &v)) != 0) {
        if (r < 0)
            return -1;
        a->nsources++;
        a->kind = SRC_V4L2;
        a->name = v;
        return 1;
    }
    if ((r = cli_opt(argc, argv, i, cmd, "--images", &v)) != 0) {
        if (r < 0)
            return -1;
        a->nsources++;
        a->kind = SRC_IMAGES;
        a->name = v;
        return 1;
    }
    OPT("--size", a->size)
    OPT("--fps", a->fps)
    OPT("--noise", a->noise)
    OPT("--blur", a->blur)
    OPT("--seed", a->seed)
    OPT("--speed", a->speed)
    OPT("--supersample", a->supersample)
#undef OPT
    return 0;
}

int src_args_apply(const char *cmd, const src_args *a, src_config *c)
{
    if (a->nsources > 1) {
        cli_error(cmd, "give at most one of --synthetic, --device, --libcamera and --images");
        return -1;
    }
    if (a->nsources == 1) {
        c->kind = a->kind;
        c->name = a->name;
    }
    if (a->size && cli_parse_size(a->size, &c->width, &c->height) != 0) {
        cli_error(cmd, "--size: WxH with sides in [1, 32768], got '%s'", a->size);
        return -1;
    }
    if (a->fps) {
        long n;
        if (cli_parse_long(a->fps, 1, 1000, &n) != 0) {
            cli_error(cmd, "--fps: an integer in [1, 1000], got '%s'", a->fps);
            return -1;
        }
        c->fps = (uint32_t)n;
        c->motion.fps = (vvs_real)n;
    }
    if ((a->noise || a->blur || a->seed || a->speed || a->supersample) && c->kind != SRC_SYNTHETIC) {
        cli_error(cmd, "--noise, --blur, --seed, --speed and --supersample apply to --synthetic "
                       "only");
        return -1;
    }
    if (a->noise && (cli_parse_reals(a->noise, &c->render.noise_sigma, 1) != 0 ||
                     c->render.noise_sigma < VVS_R(0.0) || c->render.noise_sigma > VVS_R(100.0))) {
        cli_error(cmd, "--noise: grey levels in [0, 100], got '%s'", a->noise);
        return -1;
    }
    if (a->blur && (cli_parse_reals(a->blur, &c->render.blur_sigma, 1) != 0 ||
                    c->render.blur_sigma < VVS_R(0.0) ||
                    c->render.blur_sigma * VVS_R(3.0) > (vvs_real)VVS_RENDER_MAX_BLUR_RADIUS)) {
        cli_error(cmd, "--blur: pixels in [0, %g], got '%s'",
                  (double)VVS_RENDER_MAX_BLUR_RADIUS / 3.0, a->blur);
        return -1;
    }
    if (a->seed) {
        long n;
        if (cli_parse_long(a->seed, 0, 2147483647L, &n) != 0) {
            cli_error(cmd, "--seed: an integer in [0, 2147483647], got '%s'", a->seed);
            return -1;
        }
        c->render.seed = (uint64_t)n;
    }
    if (a->supersample) {
        long n;
        if (cli_parse_long(a->supersample, 1, 16, &n) != 0) {
            cli_error(cmd, "--supersample: an integer in [1, 16], got '%s'", a->supersample);
            return -1;
        }
        c->render.supersample = (int32_t)n;
    }
    if (a->speed) {
        vvs_real x;
        if (cli_parse_reals(a->speed, &x, 1) != 0 || !(x > VVS_R(0.0)) || x > VVS_R(100.0)) {
            cli_error(cmd, "--speed: a factor in (0, 100], got '%s'", a->speed);
            return -1;
        }
        c->motion.speed = (vvs_real)x;
    }
    return 0;
}

static struct {
    src_kind kind;
    int open;
    vvs_capture cap;
    /* ports */
    vvs_fake fake;
    vvs_v4l2 v4l2;
#ifdef VVS_WITH_LIBCAMERA
    vvs_libcamera lc;
#endif
    uint8_t *mem;
    vvs_motion_scene scene;
    vvs_real *work;
    /* images */
    glob_t g;
    int have_glob;
    char *const *paths;
    int32_t npaths, next;
    vvs_grey_image img;
    int32_t width, height;
} S;

static int finish_port_open(const char *cmd, const char *what, const char *name, vvs_err e,
                            const vvs_capture_format *got, char *desc, size_t cap)
{
    if (e != VVS_OK) {
        const char *hint = "";
        if (e == VVS_ERR_NOT_FOUND)
            hint = S.kind == SRC_LIBCAMERA ? " (no camera: is one connected and supported?)"
                                           : " (no such device)";
        else if (e == VVS_ERR_BUSY)
            hint = " (in use by another program)";
        else if (e == VVS_ERR_UNSUPPORTED)
            hint = " (no pixel format the port can read, or not a capture device)";
        cli_error(cmd, "cannot open %s %s: %s%s", what, name ? name : "(default)", vvs_strerror(e),
                  hint);
        vvs_capture_close(&S.cap);
        return -1;
    }
    e = vvs_capture_start(&S.cap);
    if (e != VVS_OK) {
        cli_error(cmd, "cannot start %s %s: %s", what, name ? name : "(default)", vvs_strerror(e));
        vvs_capture_close(&S.cap);
        return -1;
    }
    S.width = got->width;
    S.height = got->height;
    if (desc && cap) {
        if (got->rate_num && got->rate_den)
            snprintf(desc, cap, "%s %s: %dx%d %s %lu/%lu fps", what, name ? name : "(default)",
                     (int)got->width, (int)got->height, vvs_pixfmt_name(got->pixfmt),
                     (unsigned long)got->rate_num, (unsigned long)got->rate_den);
        else
            snprintf(desc, cap, "%s %s: %dx%d %s", what, name ? name : "(default)",
                     (int)got->width, (int)got->height, vvs_pixfmt_name(got->pixfmt));
    }
    S.open = 1;
    return 0;
}

#ifdef VVS_WITH_LIBCAMERA
/* dlopen() the module at <the tool's directory>/rel (into path[len]). */
static void *open_beside_tool(char *path, size_t len, const char *rel)
{
    ssize_t n = readlink("/proc/self/exe", path, len - 1);
    char *slash;
    if (n <= 0)
        n = 0;
    path[n] = '\0';
    slash = strrchr(path, '/');
    if (slash)
        slash[1] = '\0';
    else
        path[0] = '\0';
    if (strlen(path) + strlen(rel) >= len)
        return NULL;
    strcat(path, rel);
    return dlopen(path, RTLD_NOW | RTLD_LOCAL);
}

/* The libcamera port lives in a module (see mk/tool.mk): libcamera's own
 * libraries load only when a libcamera camera is asked for.  It is at
 * $VVS_LIBCAMERA_MODULE, else next to the tool (the build tree), else in
 * ../lib/vvs/ from it (an installed tool, mk/install.mk).  Its ops table is
 * a data symbol, so no function pointer goes through dlsym's void *. */
static const vvs_capture_ops *load_libcamera(const char *cmd)
{
    static void *module;
    static char path[4096];
    const char *env = getenv("VVS_LIBCAMERA_MODULE");
    const vvs_capture_ops *ops;
    if (!module && env && env[0]) {
        snprintf(path, sizeof path, "%s", env);
        module = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    } else if (!module) {
        module = open_beside_tool(path, sizeof path, LIBCAMERA_MODULE);
        if (!module)
            module = open_beside_tool(path, sizeof path, "../lib/vvs/" LIBCAMERA_MODULE);
    }
    if (!module) {
        cli_error(cmd, "cannot load the libcamera port: %s (set VVS_LIBCAMERA_MODULE to the "
                       "module's path)",
                  dlerror());
        return NULL;
    }
    ops = (const vvs_capture_ops *)dlsym(module, "vvs_libcamera_ops");
    if (!ops)
        cli_error(cmd, "%s: no vvs_libcamera_ops in it", path);
    return ops;
}
#endif

int src_open(const char *cmd, const src_config *c, char *desc, size_t cap)
{
    vvs_capture_format want, got;
    vvs_err e;
    memset(&S, 0, sizeof S);
    S.kind = c->kind;
    memset(&want, 0, sizeof want);
    memset(&got, 0, sizeof got);
    want.width = c->width;
    want.height = c->height;
    if (c->fps) {
        want.rate_num = c->fps;
        want.rate_den = 1;
    }
    switch (c->kind) {
    case SRC_SYNTHETIC: {
        int32_t w = c->cam.width, h = c->cam.height;
        size_t len = VVS_FAKE_MEM_LEN(w, h, 1, 0, 2);
        S.mem = malloc(len);
        S.scene.work_len = VVS_RENDER_WORK_LEN(w);
        S.work = malloc(S.scene.work_len * sizeof *S.work);
        if (!S.mem || !S.work) {
            cli_error(cmd, "out of memory");
            free(S.mem);
            free(S.work);
            return -1;
        }
        S.scene.target = c->target;
        S.scene.cam = c->cam;
        S.scene.motion = c->motion;
        S.scene.render = c->render;
        S.scene.work = S.work;
        S.fake.config.mem = S.mem;
        S.fake.config.mem_len = len;
        S.fake.config.width = w;
        S.fake.config.height = h;
        S.fake.config.render = vvs_motion_render;
        S.fake.config.render_user = &S.scene;
        S.cap = vvs_fake_capture(&S.fake);
        want.width = w;
        want.height = h;
        want.buffers = 2;
        if (!want.rate_num) {
            want.rate_num = c->motion.fps > VVS_R(0.0) ? (uint32_t)(c->motion.fps + VVS_R(0.5)) : 30u;
            want.rate_den = 1;
        }
        e = vvs_capture_open(&S.cap, "synthetic", &want, &got);
        return finish_port_open(cmd, "synthetic", "moving target", e, &got, desc, cap);
    }
    case SRC_V4L2: {
        const char *dev = c->name ? c->name : "/dev/video0";
#ifdef VVS_WITH_TURBOJPEG
        size_t px = c->width > 0 && c->height > 0 ? (size_t)c->width * (size_t)c->height
                                                  : (size_t)MJPEG_MAX_PIXELS;
        S.mem = malloc(px);
        if (S.mem) {
            S.v4l2.config.decode_buf = S.mem;
            S.v4l2.config.decode_len = px;
        }
#endif
        S.cap = vvs_v4l2_capture(&S.v4l2);
        e = vvs_capture_open(&S.cap, dev, &want, &got);
        return finish_port_open(cmd, "v4l2", dev, e, &got, desc, cap);
    }
    case SRC_LIBCAMERA:
#ifdef VVS_WITH_LIBCAMERA
        S.cap.ops = load_libcamera(cmd);
        S.cap.ctx = &S.lc;
        if (!S.cap.ops)
            return -1;
        e = vvs_capture_open(&S.cap, c->name, &want, &got);
        return finish_port_open(cmd, "libcamera", c->name, e, &got, desc, cap);
#else
        cli_error(cmd, "this build has no libcamera port (install libcamera-dev and rebuild)");
        return -1;
#endif
    case SRC_IMAGES:
        if (c->name) {
            int g = glob(c->name, 0, NULL, &S.g);
            if (g == GLOB_NOMATCH) {
                cli_error(cmd, "--images: no file matches '%s'", c->name);
                return -1;
            }
            if (g != 0) {
                cli_error(cmd, "--images: cannot expand '%s'", c->name);
                return -1;
            }
            S.have_glob = 1;
            S.paths = S.g.gl_pathv;
            S.npaths = (int32_t)S.g.gl_pathc;
        } else {
            S.paths = c->paths;
            S.npaths = c->npaths;
        }
        if (S.npaths < 1) {
            cli_error(cmd, "no images given");
            return -1;
        }
        if (desc && cap)
            snprintf(desc, cap, "images: %d file%s%s%s", (int)S.npaths, S.npaths == 1 ? "" : "s",
                     c->name ? " matching " : "", c->name ? c->name : "");
        S.open = 1;
        return 0;
    }
    cli_error(cmd, "unknown frame source");
    return -1;
}

static glob_t g_list;
static int g_list_used;

int src_glob(const char *cmd, const char *pattern, char ***paths, int *n)
{
    char **np;
    size_t k;
    int g;
    if (g_list_used) {
        cli_error(cmd, "--images may be given once");
        return -1;
    }
    g = glob(pattern, 0, NULL, &g_list);
    if (g == GLOB_NOMATCH) {
        cli_error(cmd, "--images: no file matches '%s'", pattern);
        return -1;
    }
    if (g != 0) {
        cli_error(cmd, "--images: cannot expand '%s'", pattern);
        return -1;
    }
    g_list_used = 1;
    np = realloc(*paths, ((size_t)*n + g_list.gl_pathc + 1) * sizeof *np);
    if (!np) {
        cli_error(cmd, "out of memory");
        return -1;
    }
    for (k = 0; k < g_list.gl_pathc; k++)
        np[(size_t)*n + k] = g_list.gl_pathv[k];
    *n += (int)g_list.gl_pathc;
    *paths = np;
    return 0;
}

void src_glob_free(void)
{
    if (g_list_used)
        globfree(&g_list);
    g_list_used = 0;
}

void src_size(int32_t *w, int32_t *h)
{
    *w = S.width;
    *h = S.height;
}

vvs_err src_next(src_frame *f, int32_t timeout_ms, vvs_diag *d)
{
    double t0 = cli_now_ms();
    vvs_err e;
    memset(f, 0, sizeof *f);
    vvs_diag_clear(d);
    if (!S.open)
        return VVS_ERR_INVALID;
    if (S.kind == SRC_IMAGES) {
        if (S.next >= S.npaths)
            return VVS_ERR_NOT_FOUND;
        f->path = S.paths[S.next];
        vvs_grey_image_free(&S.img);
        e = vvs_imgfile_read(f->path, &S.img, d);
        if (e != VVS_OK)
            return e;
        if (S.next == 0) {
            S.width = S.img.width;
            S.height = S.img.height;
        } else if (S.img.width != S.width || S.img.height != S.height) {
            vvs_diag_set(d, 0, "%dx%d pixels, but the first image is %dx%d", (int)S.img.width,
                     (int)S.img.height, (int)S.width, (int)S.height);
            return VVS_ERR_UNSUPPORTED;
        }
        f->image = vvs_grey_image_view(&S.img);
        f->sequence = (uint32_t)S.next;
        f->timestamp_ns = (uint64_t)S.next * 1000000000u / 30u;
        S.next++;
    } else {
        e = vvs_capture_acquire(&S.cap, timeout_ms, &f->vf);
        if (e != VVS_OK)
            return e;
        f->held = 1;
        f->image = f->vf.image;
        f->sequence = f->vf.sequence;
        f->timestamp_ns = f->vf.timestamp_ns;
        f->dropped = f->vf.dropped;
        if (S.kind == SRC_SYNTHETIC) {
            f->has_truth = 1;
            vvs_motion_pose(&S.scene.motion, &S.scene.target, &S.scene.cam, f->sequence, &f->truth);
        }
    }
    f->t_ms = cli_now_ms();
    f->acquire_ms = f->t_ms - t0;
    return VVS_OK;
}

void src_release(src_frame *f)
{
    if (f && f->held) {
        vvs_capture_release(&S.cap, &f->vf);
        f->held = 0;
    }
}

void src_close(void)
{
    if (S.open && S.kind != SRC_IMAGES) {
        vvs_capture_stop(&S.cap);
        vvs_capture_close(&S.cap);
    }
    if (S.have_glob)
        globfree(&S.g);
    vvs_grey_image_free(&S.img);
    free(S.mem);
    free(S.work);
    S.mem = NULL;
    S.work = NULL;
    S.have_glob = 0;
    S.open = 0;
}
