/* motion.h - a synthetic moving target with known truth (host side): the
 * default frame source of `vvs track` and `vvs calibrate --synthetic`.
 *
 * Theory.  The camera looks at the target's centre plus an offset in the
 * target plane that sweeps +-18 % / +-12 % of the sheet's size (so the
 * board crosses the frame), from a distance that breathes by +-12 %, its
 * axis tilted from the target's normal by 0.25..1 x max_tilt_deg towards an
 * azimuth that turns a full circle every 3 s, and rolled by +-20 deg.  The
 * periods are incommensurate, so the views do not repeat and cover tilts in
 * every direction (what calibration needs), while the corners move about
 * 5 px per frame on average, 9 px at most, at 30 frames/s (a hand-held
 * camera).  The default distance puts the printed sheet across half the
 * frame width; the whole board stays in the frame.  Frame k is at time
 * k / fps.
 *
 * The render hook draws frame `sequence` with vvs_render_target (any camera
 * model, distortion included) into the fake port's buffer; motion_pose
 * gives its truth.
 */
#ifndef VVS_MOTION_H
#define VVS_MOTION_H

#include <stddef.h>
#include <stdint.h>
#include "vvs.h"
#include "vvs/render.h"
#include "vvs/target.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct motion_opts {
    double fps;          /* frames per second of the trajectory clock; 0 -> 30 */
    double speed;        /* multiplies every rate; 0 -> 1 */
    double distance;     /* metres to the target's centre, mean; 0 -> about half
                            the frame width covered by the sheet */
    double max_tilt_deg; /* largest tilt; 0 -> 40 */
} motion_opts;

/* True pose cMo of frame k. */
void motion_pose(const motion_opts *o, const vvs_target *t, const vvs_camera *cam, uint32_t k,
                 vvs_pose *cMo);

/* Everything the render hook needs; the caller owns work[work_len]
 * (VVS_RENDER_WORK_LEN(width) reals). */
typedef struct motion_scene {
    vvs_target target;
    vvs_camera cam;
    motion_opts motion;
    vvs_render_opts render; /* noise, blur...; the seed is mixed with the frame number */
    vvs_real *work;
    size_t work_len;
} motion_scene;

/* A vvs_fake_render_fn (user = the motion_scene): renders frame sequence. */
vvs_err motion_render(void *user, uint32_t sequence, uint64_t timestamp_ns,
                      const vvs_image_mut *out);

#ifdef __cplusplus
}
#endif

#endif /* VVS_MOTION_H */
