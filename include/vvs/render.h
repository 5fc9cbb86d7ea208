/* vvs/render.h - synthetic 8-bit frames of a planar target, with the truth.
 *
 * Theory.  Each sample position (u, v) of the frame (pixels, centre of the
 * top-left pixel at (0, 0), pixel (x, y) covering [x - 1/2, x + 1/2] x
 * [y - 1/2, y + 1/2]) is mapped by vvs_camera_undistort to ideal normalised
 * coordinates, so any camera model and its distortion are rendered exactly;
 * the ray is cut with the target plane Z = 0 (vvs/target.h) and the
 * reflectance read there: black ink (ink), white paper (1) on the sheet
 * (pattern plus margin), background outside it or behind the camera.
 * Pixels whose four corners hit the same region take that region's value;
 * the others are averaged over supersample^2 samples (area anti-aliasing).
 * Then, in this order, grey = offset + gain * reflectance * light(u, v),
 * light = 1 + light_u (u / width - 1/2) + light_v (v / height - 1/2); the
 * optics are a Gaussian blur of blur_sigma pixels (the scene is rendered
 * beyond the frame edges, so there is no border effect); additive Gaussian
 * noise of noise_sigma grey levels from a seeded generator (splitmix64 and
 * Marsaglia's polar method: the same seed gives the same frame in a given
 * precision); the occluder; rounding and clamping to [0, 255].
 *
 * Truth: for every target point k (vvs_target_point), truth[k].obj is the
 * object point and truth[k].img = vvs_camera_distort(project(cMo obj)), the
 * exact observed pixel the camera model gives.  For circle grids that is
 * the projected disc centre, which is NOT the centre of the disc's image.
 * Points outside the frame are reported all the same.
 *
 * Memory: the caller's frame and a workspace of VVS_RENDER_WORK_LEN(width)
 * reals (an integer constant expression): the blur runs over a ring of rows,
 * so no full-frame scratch is needed.
 */
#ifndef VVS_RENDER_H
#define VVS_RENDER_H

#include "vvs/types.h"
#include "vvs/error.h"
#include "vvs/image.h"
#include "vvs/camera.h"
#include "vvs/target.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest blur kernel half-width in pixels: blur_sigma <= this / 3. */
#ifndef VVS_RENDER_MAX_BLUR_RADIUS
#define VVS_RENDER_MAX_BLUR_RADIUS 12
#endif
#if VVS_RENDER_MAX_BLUR_RADIUS < 1 || VVS_RENDER_MAX_BLUR_RADIUS > 64
#error "vvs: VVS_RENDER_MAX_BLUR_RADIUS must be in [1, 64]"
#endif
/* Largest frame width accepted (bounds the workspace arithmetic). */
#define VVS_RENDER_MAX_WIDTH 32768

/* Reals of workspace for frames up to width pixels wide. */
#define VVS_RENDER_WORK_LEN(width)                                                                \
    ((size_t)(2 * VVS_RENDER_MAX_BLUR_RADIUS + 4) *                                              \
         ((size_t)(width) + 2 * VVS_RENDER_MAX_BLUR_RADIUS + 2) +                                \
     2 * VVS_RENDER_MAX_BLUR_RADIUS + 1)

/* Rendering options.  A zeroed struct means all defaults. */
typedef struct vvs_render_opts {
    int32_t supersample;  /* samples per pixel side on edge pixels, [1, 16]; 0 -> 8 */
    vvs_real blur_sigma;  /* pixels, Gaussian PSF; 0 = none; <= MAX_BLUR_RADIUS / 3 */
    vvs_real noise_sigma; /* grey levels, additive Gaussian noise; 0 = none */
    vvs_real gain;        /* grey levels of white paper above offset; 0 -> 200 */
    vvs_real offset;      /* grey levels of zero reflectance; default 0 */
    vvs_real ink;         /* reflectance of the black ink, [0, 1); default 0 */
    vvs_real background;  /* reflectance outside the sheet, [0, 1]; default 0 */
    vvs_real light_u;     /* relative change of light from left to right edge; default 0 */
    vvs_real light_v;     /* relative change of light from top to bottom edge; default 0 */
    vvs_real margin;      /* metres of white paper around the pattern (beyond the
                             outer squares / the discs); 0 -> one spacing; < 0 -> none */
    int32_t occluder[4];  /* pixels x0 y0 x1 y1 (half-open) painted occluder_grey;
                             empty (x1 <= x0 or y1 <= y0) = none (the default) */
    vvs_real occluder_grey; /* grey level of the occluder; default 0 */
    uint64_t seed;        /* noise seed */
} vvs_render_opts;

/* Render target t seen by cam from pose cMo into out (every pixel written;
 * out->data must hold (height - 1) * stride + width bytes).  truth (may be
 * NULL) receives the rows * cols target points; truth_cap is its capacity.
 * work: VVS_RENDER_WORK_LEN(out->width) reals or more.
 * Errors: VVS_ERR_INVALID (bad target, options, frame), VVS_ERR_CAPACITY
 * (truth_cap or work_len too small, blur too wide), VVS_ERR_BEHIND_CAMERA
 * (a target point at or behind the camera plane), or the camera's error
 * for a point that cannot be distorted.  out is untouched on error. */
vvs_err vvs_render_target(const vvs_target *t, const vvs_camera *cam, const vvs_pose *cMo,
                          const vvs_render_opts *opts, vvs_real *work, size_t work_len,
                          vvs_image_mut *out, vvs_point *truth, int32_t truth_cap);

#ifdef __cplusplus
}
#endif

#endif /* VVS_RENDER_H */
