/* motion.c - the synthetic moving target (see vvs/synth.h). */
#include "vvs/synth.h"

#include "vmath.h"

#define TWO_PI VVS_R(6.283185307179586)

void vvs_motion_pose(const vvs_motion_opts *o, const vvs_target *t, const vvs_camera *cam,
                     uint32_t k, vvs_pose *cMo)
{
    vvs_real fps = o && o->fps > VVS_R(0.0) ? o->fps : VVS_R(30.0);
    vvs_real speed = o && o->speed > VVS_R(0.0) ? o->speed : VVS_R(1.0);
    vvs_real tilt_max = o && o->max_tilt_deg > VVS_R(0.0) ? o->max_tilt_deg : VVS_R(40.0);
    vvs_real s = t->spacing, margin, wx, wy, extent, d0, dist, tilt, az, roll, ts;
    int32_t w = cam->width > 0 ? cam->width : 640;
    vvs_vec3 last, c;

    /* the printed sheet: the point grid plus a spacing of margin around */
    (void)vvs_target_point(t, t->rows * t->cols - 1, &last);
    margin = (t->type == VVS_TARGET_CHESSBOARD ? VVS_R(4.0) : VVS_R(2.0)) * s;
    wx = last.x + margin;
    wy = last.y + margin;
    extent = wx > wy ? wx : wy;
    d0 = o && o->distance > VVS_R(0.0) ? o->distance
                                        : cam->p[VVS_P_PX] * extent / (VVS_R(0.5) * (vvs_real)w);

    /* incommensurate periods (seconds at speed 1) */
    ts = speed * (vvs_real)k / fps;
    dist = d0 * (VVS_R(1.0) + VVS_R(0.12) * vvs__sin(TWO_PI * ts / VVS_R(2.15)));
    tilt = tilt_max * (VVS_R(0.625) + VVS_R(0.375) * vvs__sin(TWO_PI * ts / VVS_R(3.65)));
    az = VVS_R(360.0) * ts / VVS_R(3.0);
    roll = VVS_R(20.0) * vvs__sin(TWO_PI * ts / VVS_R(2.55));
    c.x = VVS_R(0.5) * last.x + VVS_R(0.18) * extent * vvs__sin(TWO_PI * ts / VVS_R(1.85));
    c.y = VVS_R(0.5) * last.y +
          VVS_R(0.12) * extent * vvs__sin(TWO_PI * ts / VVS_R(2.95) + VVS_R(1.0));
    c.z = VVS_R(0.0);
    vvs_synth_look_at(&c, dist, tilt, az, roll, cMo);
}

vvs_err vvs_motion_render(void *user, uint32_t sequence, uint64_t timestamp_ns,
                          const vvs_image_mut *out)
{
    vvs_motion_scene *sc = (vvs_motion_scene *)user;
    vvs_render_opts ro;
    vvs_image_mut frame;
    vvs_pose cMo;
    (void)timestamp_ns;
    if (!sc || !out)
        return VVS_ERR_INVALID;
    vvs_motion_pose(&sc->motion, &sc->target, &sc->cam, sequence, &cMo);
    ro = sc->render;
    ro.seed = sc->render.seed * 0x9E3779B97F4A7C15ULL + sequence;
    frame = *out;
    return vvs_render_target(&sc->target, &sc->cam, &cMo, &ro, sc->work, sc->work_len, &frame,
                             NULL, 0);
}
