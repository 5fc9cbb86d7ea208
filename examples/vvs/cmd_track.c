/* cmd_track.c - `vvs track`: the pose of a known target, frame to frame.
 *
 * Frames come from a source (source.h): a camera, image files, or by
 * default the synthetic moving target, whose true pose is known, so the
 * run also measures the tracking error.  Each frame goes through the
 * tracker (track.h): detection in a window around the prediction, pose
 * from the previous one within an iteration budget, re-detection from
 * scratch when the target was lost.
 */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"
#include "source.h"
#include "vvs/host/targetspec.h"
#include "vvs/track.h"

#define DEFAULT_TARGET "chessboard:9x6:0.025"
#define DEFAULT_SYNTH_FRAMES 300
#define MAX_TIMEOUTS 5

static const char usage_head[] =
    "usage: vvs track [--target SPEC] [--camera FILE | --intrinsics P] [SOURCE] [options]\n"
    "\n"
    "Follow the pose of a known target from frame to frame: detect it, solve its\n"
    "pose, then refine each new pose from the previous one within an iteration\n"
    "budget, searching near where the target is predicted; re-detect when lost.\n"
    "One line per frame: sequence, time, state (detected / tracked / lost), RMS\n"
    "reprojection error, iterations, latency, pose; a summary at the end.\n"
    "\n"
    "  --target SPEC        chessboard:COLSxROWS:SQUARE (default " DEFAULT_TARGET "),\n"
    "                       circles:COLSxROWS:SPACING[:RADIUS], acircles:...\n"
    "  --camera FILE        camera file (OpenCV YAML); required but for --synthetic\n"
    "  --intrinsics P       px,py,u0,v0 of a distortion-free camera\n"
    "  --max-iter N         VVS iterations per tracked frame (default 10): bounds the\n"
    "                       time per frame\n"
    "  --frames N           stop after N frames (default: synthetic "
    CLI_STR(DEFAULT_SYNTH_FRAMES) ", else all /\n"
    "                       until interrupted)\n"
    "  --full-frame         search the whole frame every time (no window)\n"
    "  --timeout MS         wait at most MS for a frame (default 2000)\n"
    "  --json               one JSON object per frame, then a summary object\n"
    "  --quiet              the summary only\n"
    "\n"
    "SOURCE (default --synthetic; its camera, without --camera, is a 640x480\n"
    "brown lens, the one vvs synth uses):\n";
static const char usage_tail[] =
    "\n"
    "Latency: from the frame in hand to its pose (detection + solve); for cameras\n"
    "also from the capture timestamp.  With --synthetic every frame's pose is\n"
    "compared with the truth (rotation error in degrees, translation in mm).\n"
    "\n"
    "Exit status: 0 the run completed with at least one pose, 1 no frame gave a\n"
    "pose, 2 bad arguments or a source that cannot be opened or fails.\n";

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct stats {
    long frames, detected, tracked, lost, windowed, with_truth, timeouts, dropped;
    long iters_sum, iters_max;
    double lat_sum, lat_max, cap_sum, age_sum, age_max;
    double rot_sum, rot_max, tr_sum, tr_max; /* degrees, millimetres */
    double t_first, t_last;
} stats;

static void print_pose_json(vvs_json_writer *w, const vvs_pose *p)
{
    vvs_real v[6];
    int k;
    vvs_pose_to_vec(p, v);
    vvs_json_arr_begin_flat(w);
    for (k = 0; k < 6; k++)
        vvs_json_num(w, (double)v[k]);
    vvs_json_arr_end(w);
}

int cmd_track(int argc, char **argv)
{
    const char *cmd = "track";
    const char *target_s = NULL, *camera = NULL, *intr = NULL, *max_iter_s = NULL;
    const char *frames_s = NULL, *timeout_s = NULL;
    int json = 0, quiet = 0, full = 0, i, rc_exit = CLI_USAGE, opened = 0;
    long max_frames = -1, timeout_ms = 2000;
    src_args sa;
    src_config sc;
    vvs_target t;
    vvs_camera cam;
    vvs_track_opts to;
    vvs_tracker tr;
    vvs_real *work = NULL;
    vvs_point *pts = NULL, *tmp = NULL;
    vvs_vec2 *pred = NULL;
    int32_t fw = 0, fh = 0, consecutive_timeouts = 0;
    stats st;
    char desc[256] = "", spec[VVS_TARGETSPEC_MAX_LEN];

    memset(&sa, 0, sizeof sa);
    memset(&to, 0, sizeof to);
    memset(&tr, 0, sizeof tr);
    for (i = 1; i < argc; i++) {
        const char *v;
        int r;
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(usage_head, stdout);
            fputs(src_usage, stdout);
            fputs(usage_tail, stdout);
            return CLI_OK;
        }
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
            continue;
        }
        if (strcmp(argv[i], "--quiet") == 0) {
            quiet = 1;
            continue;
        }
        if (strcmp(argv[i], "--full-frame") == 0) {
            full = 1;
            continue;
        }
        if ((r = src_parse_arg(argc, argv, &i, cmd, &sa)) != 0) {
            if (r < 0)
                return CLI_USAGE;
            continue;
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
        OPT("--max-iter", max_iter_s)
        OPT("--frames", frames_s)
        OPT("--timeout", timeout_s)
#undef OPT
        cli_error(cmd, "unknown argument '%s' (see vvs track --help)", argv[i]);
        return CLI_USAGE;
    }

    memset(&sc, 0, sizeof sc);
    sc.kind = SRC_SYNTHETIC;
    sc.render.noise_sigma = VVS_R(2.0);
    sc.render.blur_sigma = VVS_R(0.7);
    sc.render.seed = 1;
    if (src_args_apply(cmd, &sa, &sc) != 0)
        return CLI_USAGE;
    if (!target_s) {
        if (sc.kind != SRC_SYNTHETIC) {
            cli_error(cmd, "--target SPEC is required (e.g. " DEFAULT_TARGET ")");
            return CLI_USAGE;
        }
        target_s = DEFAULT_TARGET;
    }
    if (cli_parse_target(cmd, target_s, &t) != 0)
        return CLI_USAGE;
    if (camera || intr) {
        if (cli_load_camera(cmd, camera, intr, &cam) != 0)
            return CLI_USAGE;
    } else if (sc.kind == SRC_SYNTHETIC) {
        vvs_scene_opts so;
        memset(&so, 0, sizeof so);
        so.model = VVS_MODEL_BROWN;
        so.width = sc.width > 0 ? sc.width : 640;
        so.height = sc.height > 0 ? sc.height : 480;
        vvs_scene_truth_camera(&so, &cam);
    } else {
        cli_error(cmd, "--camera FILE (or --intrinsics) is required with a camera or images");
        return CLI_USAGE;
    }
    if (max_iter_s) {
        long n;
        if (cli_parse_long(max_iter_s, 1, 1000000, &n) != 0) {
            cli_error(cmd, "--max-iter: expected an integer in [1, 1000000], got '%s'", max_iter_s);
            return CLI_USAGE;
        }
        to.max_iter = (int32_t)n;
    }
    if (frames_s && cli_parse_long(frames_s, 1, 100000000L, &max_frames) != 0) {
        cli_error(cmd, "--frames: an integer in [1, 100000000], got '%s'", frames_s);
        return CLI_USAGE;
    }
    if (timeout_s && cli_parse_long(timeout_s, 1, 3600000L, &timeout_ms) != 0) {
        cli_error(cmd, "--timeout: milliseconds in [1, 3600000], got '%s'", timeout_s);
        return CLI_USAGE;
    }
    if (max_frames < 0 && sc.kind == SRC_SYNTHETIC)
        max_frames = DEFAULT_SYNTH_FRAMES;
    to.full_frame = full;
    if (sc.kind == SRC_SYNTHETIC) {
        if (cam.width == 0) {
            cam.width = sc.width > 0 ? sc.width : 640;
            cam.height = sc.height > 0 ? sc.height : 480;
        } else if (sc.width > 0 && (sc.width != cam.width || sc.height != cam.height)) {
            cli_error(cmd, "--size %dx%d differs from the camera's %dx%d", (int)sc.width,
                      (int)sc.height, (int)cam.width, (int)cam.height);
            return CLI_USAGE;
        }
        sc.target = t;
        sc.cam = cam;
    } else if (sc.width == 0 && cam.width > 0) {
        sc.width = cam.width; /* ask the camera for the size it was calibrated at */
        sc.height = cam.height;
    }

    if (src_open(cmd, &sc, desc, sizeof desc) != 0)
        return CLI_USAGE;
    opened = 1;
    pts = malloc((size_t)(t.rows * t.cols) * sizeof *pts);
    tmp = malloc((size_t)(t.rows * t.cols) * sizeof *tmp);
    pred = malloc((size_t)(t.rows * t.cols) * sizeof *pred);
    if (!pts || !tmp || !pred) {
        cli_error(cmd, "out of memory");
        goto out;
    }
    vvs_targetspec_format(&t, spec, sizeof spec);
    if (!json && !quiet) {
        printf("track: %s, %s, camera %s %s\n", spec, desc, vvs_model_name(cam.model),
               camera ? camera : intr ? "--intrinsics" : "(synthetic truth)");
        printf("%6s %9s %-8s %8s %4s %8s  %-30s %-26s%s\n", "seq", "t [s]", "state", "rms px",
               "it", "lat ms", "t [m]", "r [rad]",
               sc.kind == SRC_SYNTHETIC ? "  err deg    mm" : "");
    }
    memset(&st, 0, sizeof st);
    g_stop = 0;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    st.t_first = cli_now_ms();

    while (!g_stop && (max_frames < 0 || st.frames < max_frames)) {
        src_frame f;
        vvs_track_result r;
        vvs_diag d;
        double t_pose, lat, age = -1.0, erot = -1.0, etr = -1.0;
        vvs_err e = src_next(&f, (int32_t)timeout_ms, &d);
        if (e == VVS_ERR_NOT_FOUND && sc.kind == SRC_IMAGES)
            break; /* end of the files */
        if (e == VVS_ERR_TIMEOUT || e == VVS_ERR_AGAIN) {
            st.timeouts++;
            if (++consecutive_timeouts >= MAX_TIMEOUTS) {
                cli_error(cmd, "no frame for %d x %ld ms: giving up", MAX_TIMEOUTS, timeout_ms);
                goto out;
            }
            continue;
        }
        if (e != VVS_OK) {
            if (f.path)
                cli_diag(cmd, f.path, &d);
            else
                cli_error(cmd, "frame source: %s", vvs_strerror(e));
            goto out;
        }
        consecutive_timeouts = 0;
        if (f.image.width > fw) {
            vvs_real *nw;
            size_t wl = VVS_TRACK_WORK_LEN(f.image.width, t.rows, t.cols);
            nw = realloc(work, wl * sizeof *work);
            if (!nw) {
                src_release(&f);
                cli_error(cmd, "out of memory");
                goto out;
            }
            work = nw;
            fw = f.image.width;
            fh = f.image.height;
            if (st.frames == 0) {
                e = vvs_tracker_init(&tr, &t, &cam, &to, work, wl, pts, tmp, pred, t.rows * t.cols);
            } else {
                e = vvs_tracker_set_work(&tr, work, wl);
            }
            if (e != VVS_OK) {
                src_release(&f);
                cli_error(cmd, "cannot set up the tracker: %s", vvs_strerror(e));
                goto out;
            }
            if (cam.width > 0 && (cam.width != f.image.width || cam.height != f.image.height))
                fprintf(stderr, "vvs track: warning: frames are %dx%d but the camera was "
                                "calibrated at %dx%d\n",
                        (int)f.image.width, (int)f.image.height, (int)cam.width, (int)cam.height);
        }
        vvs_tracker_step(&tr, &f.image, SIZE_MAX, &r);
        t_pose = cli_now_ms();
        lat = t_pose - f.t_ms;
        if (sc.kind == SRC_V4L2 || sc.kind == SRC_LIBCAMERA)
            age = t_pose - (double)f.timestamp_ns * 1e-6;
        st.frames++;
        st.dropped += (long)f.dropped;
        st.lat_sum += lat;
        st.cap_sum += f.acquire_ms;
        if (lat > st.lat_max)
            st.lat_max = lat;
        if (age >= 0.0 && age < 1e7) {
            st.age_sum += age;
            if (age > st.age_max)
                st.age_max = age;
        }
        if (r.state == VVS_TRACK_LOST) {
            st.lost++;
        } else {
            if (r.state == VVS_TRACK_TRACKED)
                st.tracked++;
            else
                st.detected++;
            st.windowed += r.windowed;
            st.iters_sum += r.iterations;
            if (r.iterations > st.iters_max)
                st.iters_max = r.iterations;
            if (f.has_truth) {
                vvs_real a, dd;
                vvs_pose_distance(&r.pose, &f.truth, &a, &dd);
                erot = (double)a * 57.29577951308232;
                etr = (double)dd * 1e3;
                st.with_truth++;
                st.rot_sum += erot;
                st.tr_sum += etr;
                if (erot > st.rot_max)
                    st.rot_max = erot;
                if (etr > st.tr_max)
                    st.tr_max = etr;
            }
        }
        if (json) {
            vvs_json_writer w;
            vvs_json_init(&w, stdout, 0);
            vvs_json_obj_begin(&w);
            vvs_json_key(&w, "seq");
            vvs_json_int(&w, (long)f.sequence);
            vvs_json_key(&w, "t");
            vvs_json_num(&w, (double)f.timestamp_ns * 1e-9);
            if (f.path) {
                vvs_json_key(&w, "file");
                vvs_json_str(&w, f.path);
            }
            vvs_json_key(&w, "state");
            vvs_json_str(&w, vvs_track_state_name(r.state));
            vvs_json_key(&w, "status");
            vvs_json_str(&w, cli_status_name(r.status));
            vvs_json_key(&w, "pose");
            if (r.state != VVS_TRACK_LOST)
                print_pose_json(&w, &r.pose);
            else
                vvs_json_null(&w);
            vvs_json_key(&w, "rms_px");
            vvs_json_num(&w, r.state != VVS_TRACK_LOST ? (double)r.err.rms_px : (double)NAN);
            vvs_json_key(&w, "max_px");
            vvs_json_num(&w, r.state != VVS_TRACK_LOST ? (double)r.err.max_px : (double)NAN);
            vvs_json_key(&w, "iterations");
            vvs_json_int(&w, (long)r.iterations);
            vvs_json_key(&w, "termination");
            vvs_json_str(&w, cli_term_name(r.termination));
            vvs_json_key(&w, "windowed");
            vvs_json_bool(&w, r.windowed);
            vvs_json_key(&w, "latency_ms");
            vvs_json_num(&w, lat);
            vvs_json_key(&w, "capture_ms");
            vvs_json_num(&w, f.acquire_ms);
            if (age >= 0.0) {
                vvs_json_key(&w, "age_ms");
                vvs_json_num(&w, age);
            }
            if (f.has_truth) {
                vvs_json_key(&w, "truth");
                print_pose_json(&w, &f.truth);
                vvs_json_key(&w, "err_rot_deg");
                vvs_json_num(&w, erot >= 0.0 ? erot : (double)NAN);
                vvs_json_key(&w, "err_trans_mm");
                vvs_json_num(&w, etr >= 0.0 ? etr : (double)NAN);
            }
            vvs_json_obj_end(&w);
            if (vvs_json_end(&w) != VVS_OK) {
                src_release(&f);
                cli_error(cmd, "writing the JSON output failed");
                goto out;
            }
        } else if (!quiet) {
            vvs_real v[6];
            printf("%6lu %9.3f %-8s", (unsigned long)f.sequence, (double)f.timestamp_ns * 1e-9,
                   vvs_track_state_name(r.state));
            if (r.state == VVS_TRACK_LOST) {
                printf(" %8s %4s %8.2f  %s", "-", "-", lat,
                       r.status == VVS_ERR_NOT_FOUND ? "target not found" : vvs_strerror(r.status));
            } else {
                vvs_pose_to_vec(&r.pose, v);
                printf(" %8.4f %4d %8.2f  % .5f % .5f % .5f  % .5f % .5f % .5f", (double)r.err.rms_px,
                       (int)r.iterations, lat, (double)v[0], (double)v[1], (double)v[2],
                       (double)v[3], (double)v[4], (double)v[5]);
                if (f.has_truth)
                    printf("  %7.4f %6.3f", erot, etr);
            }
            if (f.path)
                printf("  %s", f.path);
            putchar('\n');
        }
        src_release(&f);
    }
    st.t_last = cli_now_ms();
    {
        long posed = st.detected + st.tracked;
        double wall = st.t_last - st.t_first;
        double fps = wall > 0.0 ? 1e3 * (double)st.frames / wall : 0.0;
        double mlat = st.frames ? st.lat_sum / (double)st.frames : 0.0;
        double mcap = st.frames ? st.cap_sum / (double)st.frames : 0.0;
        if (json) {
            vvs_json_writer w;
            vvs_json_init(&w, stdout, 0);
            vvs_json_obj_begin(&w);
            vvs_json_key(&w, "summary");
            vvs_json_obj_begin(&w);
            vvs_json_key(&w, "target");
            vvs_json_str(&w, spec);
            vvs_json_key(&w, "source");
            vvs_json_str(&w, desc);
            vvs_json_key(&w, "image_size");
            vvs_json_arr_begin_flat(&w);
            vvs_json_int(&w, (long)fw);
            vvs_json_int(&w, (long)fh);
            vvs_json_arr_end(&w);
            vvs_json_key(&w, "frames");
            vvs_json_int(&w, st.frames);
            vvs_json_key(&w, "detected");
            vvs_json_int(&w, st.detected);
            vvs_json_key(&w, "tracked");
            vvs_json_int(&w, st.tracked);
            vvs_json_key(&w, "lost");
            vvs_json_int(&w, st.lost);
            vvs_json_key(&w, "windowed");
            vvs_json_int(&w, st.windowed);
            vvs_json_key(&w, "timeouts");
            vvs_json_int(&w, st.timeouts);
            vvs_json_key(&w, "dropped");
            vvs_json_int(&w, st.dropped);
            vvs_json_key(&w, "max_iter");
            vvs_json_int(&w, (long)tr.opts.max_iter);
            vvs_json_key(&w, "iterations_mean");
            vvs_json_num(&w, posed ? (double)st.iters_sum / (double)posed : 0.0);
            vvs_json_key(&w, "iterations_max");
            vvs_json_int(&w, st.iters_max);
            vvs_json_key(&w, "latency_ms_mean");
            vvs_json_num(&w, mlat);
            vvs_json_key(&w, "latency_ms_max");
            vvs_json_num(&w, st.lat_max);
            vvs_json_key(&w, "capture_ms_mean");
            vvs_json_num(&w, mcap);
            if (st.age_sum > 0.0) {
                vvs_json_key(&w, "age_ms_mean");
                vvs_json_num(&w, st.age_sum / (double)st.frames);
            }
            vvs_json_key(&w, "fps");
            vvs_json_num(&w, fps);
            vvs_json_key(&w, "processing_fps");
            vvs_json_num(&w, mlat > 0.0 ? 1e3 / mlat : 0.0);
            if (st.with_truth) {
                vvs_json_key(&w, "err_rot_deg_mean");
                vvs_json_num(&w, st.rot_sum / (double)st.with_truth);
                vvs_json_key(&w, "err_rot_deg_max");
                vvs_json_num(&w, st.rot_max);
                vvs_json_key(&w, "err_trans_mm_mean");
                vvs_json_num(&w, st.tr_sum / (double)st.with_truth);
                vvs_json_key(&w, "err_trans_mm_max");
                vvs_json_num(&w, st.tr_max);
            }
            vvs_json_obj_end(&w);
            vvs_json_obj_end(&w);
            if (vvs_json_end(&w) != VVS_OK) {
                cli_error(cmd, "writing the JSON output failed");
                goto out;
            }
        } else {
            printf("summary: %ld frames %dx%d: %ld detected, %ld tracked (%ld found in the "
                   "window), %ld lost",
                   st.frames, (int)fw, (int)fh, st.detected, st.tracked, st.windowed, st.lost);
            if (st.timeouts || st.dropped)
                printf(", %ld timeouts, %ld dropped by the port", st.timeouts, st.dropped);
            printf("\niterations: mean %.2f, max %ld (budget %d per tracked frame)\n",
                   posed ? (double)st.iters_sum / (double)posed : 0.0, st.iters_max,
                   (int)tr.opts.max_iter);
            printf("latency (frame in hand -> pose): mean %.3f ms, max %.3f ms (%.0f frames/s of "
                   "processing)\n",
                   mlat, st.lat_max, mlat > 0.0 ? 1e3 / mlat : 0.0);
            if (st.age_sum > 0.0)
                printf("latency (capture timestamp -> pose): mean %.3f ms, max %.3f ms\n",
                       st.age_sum / (double)st.frames, st.age_max);
            printf("throughput: %.1f frames/s over %.2f s (%s %.3f ms per frame)\n", fps,
                   wall * 1e-3, sc.kind == SRC_SYNTHETIC ? "rendering" : "capture", mcap);
            if (st.with_truth)
                printf("pose error vs truth: rotation mean %.5f deg, max %.5f deg; translation "
                       "mean %.4f mm, max %.4f mm\n",
                       st.rot_sum / (double)st.with_truth, st.rot_max,
                       st.tr_sum / (double)st.with_truth, st.tr_max);
        }
        rc_exit = posed > 0 ? CLI_OK : CLI_SOLVE_FAILED;
        if (posed == 0)
            cli_error(cmd, "no frame gave a pose (%ld frames)", st.frames);
    }
out:
    if (opened)
        src_close();
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    free(work);
    free(pts);
    free(tmp);
    free(pred);
    return rc_exit;
}
