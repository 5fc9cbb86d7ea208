/* vvs/disc.h - the disc (circle) feature: its image, an ellipse, and the
 * pose and calibration from discs mixed with points.
 *
 * Theory.  A disc of radius r (metres) lies in the plane z = obj.z of the
 * target frame (normal: the target's z axis), centre obj.  In the camera
 * frame its centre is C = R obj + t and its normal n = R e_z.  With the
 * disc's in-plane axes a, b, the homography x ~ [a b C] (s, t, 1) maps its
 * dual conic diag(r^2, r^2, -1) to the dual conic of its perspective image
 * (normalised coordinates)
 *     Q* = r^2 (I - n n^T) - C C^T,
 * an ellipse when D = C_z^2 - r^2 (1 - n_z^2) > 0, i.e. when the whole disc
 * is in front of the camera (its nearest depth is C_z - r sqrt(1 - n_z^2)).
 * Scaled to Q*_33 = -1, Q* = [[M^-1 - c c^T, -c], [-c^T, -1]] for the
 * ellipse (x - c)^T M (x - c) = 1, so the centre (the centroid of the
 * ellipse's area) is exact in closed form:
 *     c = (C_x C_z + r^2 n_x n_z, C_y C_z + r^2 n_y n_z) / D,
 * which is NOT the image C_xy / C_z of the disc's centre: to first order
 * in r^2 the offset is r^2 (n_x n_z + (C_x / C_z) (1 - n_z^2)) / C_z^2 (and
 * the same in y), r^2 sin(tilt) cos(tilt) / Z^2 on the optical axis; the
 * second central moments of the area are
 *     Sigma = M^-1 / 4,  M^-1 = (r^2 (I - n n^T)_2x2 - C_xy C_xy^T) / D + c c^T
 * (computed expanded, as r^2 times terms without cancellation).
 * Interaction matrix of the centre: with the camera twist (v, w),
 * dC = -v + C x w and dn = n x w, so d c / d v = -g_C and d c / d w =
 * g_C x C + g_n x n, g_C and g_n the gradients of c in C and n (r = 0 gives
 * the point's eq. 17).
 *
 * Camera models.  Pixels are the model's image of c (vvs_camera_project_norm,
 * the radial models' distortion at the observed centroid as for points),
 * and the moments are mapped by the model's local affine map J = d pix /
 * d xn at c: Sigma_pix = J Sigma J^T.  Exact for the perspective model (an
 * affine map keeps centroids and moments).  Under a distortion f the
 * centroid of the distorted area is, to second order in the disc's size,
 *     f(c) + J Sigma grad(log |det J|) + (1/2) f''[Sigma],
 * the first-order map being off by terms of the size of f'' Sigma (the
 * square of the disc's image times the distortion's curvature).  For BROWN,
 * RATIONAL and FISHEYE the centroid includes both second-order terms, with
 * the distortion's derivatives to third order (the radial factor's from its
 * Taylor series, src/disc_lens.c).  RADIAL and WENG put their distortion on
 * the observed pixel (vvs/camera.h): their centroid is the model's image of
 * c with the distortion at the observed centroid, first order, and their
 * moments are mapped by G^-1 J, G = d (ideal pixel) / d (observed pixel).
 * Against the polygon of 4096 distorted boundary samples
 * (test_distortion_bound: discs of 10-40 px, tilted 0-60 deg off the line
 * of sight, from the centre to two corners of a 640x480 frame, the test's
 * lenses), the worst centroid error in pixels at 10 / 20 / 30 / 40 px, the
 * moments' (relative), and the centroid's offset from the image of the
 * disc's centre at 40 px (what a point model is off by), double:
 *     BROWN (k1 = -0.21)      3.7e-6 5.9e-5 3.0e-4 9.5e-4 px, 9.3e-4; 0.62 px
 *     FISHEYE (k1 = 0.045)    3.1e-6 5.0e-5 2.5e-4 7.9e-4 px, 1.3e-3; 0.58 px
 *     RATIONAL (k1 0.35, k4 0.56) 3.6e-6 5.7e-5 2.9e-4 9.2e-4 px, 9.3e-4; 0.58 px
 *     RADIAL (Kd = -4e-7)     0.022  0.089  0.20   0.36 px,  6.5e-4; 0.67 px
 *     WENG                    0.022  0.089  0.20   0.36 px,  6.4e-4; 0.68 px
 *     FISHEYE ~170 deg, to 75 deg off axis
 *                             4.8e-4 7.7e-3 0.039  0.125 px, 0.058;  1.36 px
 * (float within 1e-4 px of these; asserted: 2e-3 px / 2e-3 (fisheye
 * 3e-3), 0.5 px / 2e-3 for RADIAL and WENG, 0.2 px / 0.08 for the wide
 * fisheye, where the terms of third order and up are what is left).
 * Under RADIAL and WENG the first-order centroid is off by half the offset
 * the disc model removes: prefer BROWN for circle grids.  The interaction
 * matrix is the derivative of this whole model, the second-order terms
 * included (their derivatives in the centroid xc, in the moments Sigma
 * through d Sigma / d V, and in every distortion coefficient): exact for
 * every model, within 7e-9 (relative) of central differences in double,
 * 4e-4 in float (test_disc).
 *
 * Residual.  The solvers use the centroid: e = c_pix - img, pixels, two
 * components like a point, so points and discs mix with one weight and the
 * reports count a disc as one point.  It needs no boundary correspondence,
 * and a symmetric blur (optics, pixel area) leaves a centroid unbiased.
 * The moments are not in the residual: a measured moment is the disc's plus
 * the blur's (Sigma_psf added to each variance; 1/12 px^2 for the pixel
 * area, which the detector removes, plus the unknown optics), which would
 * bias the depth and the focal length.  vvs_disc_project gives them for
 * checks and gating.
 */
#ifndef VVS_DISC_H
#define VVS_DISC_H

#include "vvs/solve.h"
#include "vvs/se3.h"
#include "vvs/calib.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One disc observation. */
typedef struct vvs_disc {
    vvs_vec3 obj;    /* metres, target frame: centre; the disc lies in z = obj.z */
    vvs_real radius; /* metres, > 0 */
    vvs_vec2 img;    /* pixels, observed centroid of the disc's image */
    vvs_real mu[3];  /* pixels^2, observed second central moments of the image's
                        area, mu20 mu11 mu02 (informative; 0 0 0: not measured) */
} vvs_disc;

/* The image of a disc. */
typedef struct vvs_ellipse {
    vvs_vec2 c;     /* pixels: centroid */
    vvs_real mu[3]; /* pixels^2: mu20 mu11 mu02 (a^2 / 4 along a semi-axis a) */
} vvs_ellipse;

/* The discs of one view (beside the view's points, vvs/calib.h). */
typedef struct vvs_disc_view {
    const vvs_disc *discs;
    int32_t n;
} vvs_disc_view;

/* The modelled image of disc d seen by cam at cMo (theory above; d->img is
 * read only by the radial models).  H (may be NULL): the centroid's
 * interaction matrix, d c_pix / d V (2x6, V the camera twist) in
 * H[.][0..5] and d c_pix / d p in H[.][6..6+nparams-1].
 * VVS_ERR_BEHIND_CAMERA when part of the disc is at or behind the camera
 * plane; VVS_ERR_INVALID for a radius <= 0; *el and H untouched on error. */
vvs_err vvs_disc_project(const vvs_camera *cam, const vvs_pose *cMo, const vvs_disc *d,
                         vvs_ellipse *el, vvs_real H[2][6 + VVS_CAM_MAX_PARAMS]);

/* vvs_pose_solve with n points and nd discs (the centroid residual above):
 * n is 0 or >= 4 (points as vvs_pose_solve), n + nd >= 4.  Robust opts are
 * VVS_ERR_INVALID.  A start: vvs_pose_estimate on the discs' centroids as
 * points (biased by the centroid offset, well within the basin). */
vvs_err vvs_pose_solve_discs(const vvs_camera *cam, const vvs_point *pts, int32_t n,
                             const vvs_disc *discs, int32_t nd, const vvs_solve_opts *opts,
                             vvs_pose *pose, vvs_report *rep);

/* vvs_calib_solve whose view v holds the points views[v] and the discs
 * dviews[v] (either may be empty, n = 0; points as vvs_calib_solve; at
 * least 4 features per view).  Workspace VVS_CALIB_WORK_LEN(nviews).
 * A start: vvs_calibrate on the discs' centroids as points. */
vvs_err vvs_calib_solve_discs(vvs_camera *cam, const vvs_view *views, const vvs_disc_view *dviews,
                              int32_t nviews, const vvs_solve_opts *opts, vvs_real *work,
                              size_t work_len, vvs_pose *poses, vvs_report *rep,
                              vvs_view_report *vrep);

#ifdef __cplusplus
}
#endif

#endif /* VVS_DISC_H */
