/* motion.c - the synthetic moving target (see motion.h). */
#include "motion.h"

#include <math.h>
#include <string.h>

#include "synth.h"

#define TWO_PI 6.283185307179586

void motion_pose(const motion_opts *o, const vvs_target *t, const vvs_camera *cam, uint32_t k,
                 vvs_pose *cMo)
{
    double fps = o && o->fps > 0.0 ? o->fps : 30.0;
    double speed = o && o->speed > 0.0 ? o->speed : 1.0;
    double tilt_max = o && o->max_tilt_deg > 0.0 ? o->max_tilt_deg : 40.0;
    double s = (double)t->spacing, wx, wy, extent, d0, dist, tilt, az, roll, ts;
    int32_t w = cam->width > 0 ? cam->width : 640;
    vvs_vec3 last, c;

    /* the printed sheet: the point grid plus a spacing of margin around */
    vvs_target_point(t, t->rows * t->cols - 1, &last);
    wx = (double)last.x + (t->type == VVS_TARGET_CHESSBOARD ? 4.0 : 2.0) * s;
    wy = (double)last.y + (t->type == VVS_TARGET_CHESSBOARD ? 4.0 : 2.0) * s;
    extent = wx > wy ? wx : wy;
    d0 = o && o->distance > 0.0 ? o->distance : (double)cam->p[VVS_P_PX] * extent / (0.5 * (double)w);

    /* incommensurate periods (seconds at speed 1) */
    ts = speed * (double)k / fps;
    dist = d0 * (1.0 + 0.12 * sin(TWO_PI * ts / 2.15));
    tilt = tilt_max * (0.625 + 0.375 * sin(TWO_PI * ts / 3.65));
    az = 360.0 * ts / 3.0;
    roll = 20.0 * sin(TWO_PI * ts / 2.55);
    c.x = (vvs_real)(0.5 * (double)last.x + 0.18 * extent * sin(TWO_PI * ts / 1.85));
    c.y = (vvs_real)(0.5 * (double)last.y + 0.12 * extent * sin(TWO_PI * ts / 2.95 + 1.0));
    c.z = VVS_R(0.0);
    synth_look_at(&c, dist, tilt, az, roll, cMo);
}

vvs_err motion_render(void *user, uint32_t sequence, uint64_t timestamp_ns,
                      const vvs_image_mut *out)
{
    motion_scene *sc = (motion_scene *)user;
    vvs_render_opts ro;
    vvs_image_mut frame;
    vvs_pose cMo;
    (void)timestamp_ns;
    if (!sc || !out)
        return VVS_ERR_INVALID;
    motion_pose(&sc->motion, &sc->target, &sc->cam, sequence, &cMo);
    ro = sc->render;
    ro.seed = sc->render.seed * 0x9E3779B97F4A7C15ULL + sequence;
    frame = *out;
    return vvs_render_target(&sc->target, &sc->cam, &cMo, &ro, sc->work, sc->work_len, &frame,
                             NULL, 0);
}
