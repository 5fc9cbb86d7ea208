/* disc_model.h - private: the perspective image of a disc and its image
 * under a camera model (vvs/disc.h's theory), shared by vvs_disc_project
 * and the disc accumulator. */
#ifndef VVS_DISC_MODEL_H
#define VVS_DISC_MODEL_H

#include "vvs/disc.h"

/* The perspective image of a disc at a pose, normalised coordinates, and
 * what its derivatives need. */
typedef struct vvs__disc_img {
    vvs_vec2 xc;                 /* centroid */
    vvs_real sig[3];             /* second central moments xx, xy, yy */
    vvs_real L[2][6];            /* d xc / d V (when asked for) */
    vvs_real C[3], n[3], r2, iD; /* camera frame: centre, normal; radius^2, 1 / D */
} vvs__disc_img;

/* The image of disc d at pose into *im, with its rows L when rows is
 * non-zero.  VVS_ERR_BEHIND_CAMERA when D <= 0 or the centre is not in
 * front; VVS_ERR_NONFINITE on a non-finite result. */
vvs_err vvs__disc_image(const vvs_pose *pose, const vvs_disc *d, int rows, vvs__disc_img *im);

/* d sig / d V (3x6) of an image vvs__disc_image made. */
void vvs__disc_moment_rows(const vvs__disc_img *im, vvs_real LS[3][6]);

/* The modelled centroid pix of the disc image im under cam (obs: the
 * observed centroid, for the radial models): the model's image of xc plus,
 * for BROWN, RATIONAL and FISHEYE, the second-order terms.  dxn: the
 * local affine map of the moments at xc, normalised to observed pixels
 * (the model's d pix / d xn, but for RADIAL and WENG, whose distortion
 * sits on the observed pixel, G^-1 times it, disc.c).  jv
 * (may be NULL; needs im's rows): d pix / d V, 2x6; dp (may be NULL):
 * d pix / d p.  Both exact, the second-order terms' derivatives included. */
void vvs__disc_pixel(const vvs_camera *cam, const vvs__disc_img *im, const vvs_vec2 *obs, vvs_vec2 *pix,
                     vvs_real dxn[2][2], vvs_real jv[2][6], vvs_real dp[2][VVS_CAM_MAX_PARAMS]);

/* vvs__disc_pixel for BROWN, RATIONAL and FISHEYE (disc_lens.c). */
void vvs__disc_lens(const vvs_camera *cam, const vvs__disc_img *im, vvs_vec2 *pix, vvs_real dxn[2][2],
                    vvs_real jv[2][6], vvs_real dp[2][VVS_CAM_MAX_PARAMS]);

#endif /* VVS_DISC_MODEL_H */
