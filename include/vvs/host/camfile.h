/* vvs/host/camfile.h - camera files: OpenCV FileStorage YAML (host side).
 *
 * Written (and read back) layout:
 *
 *   %YAML:1.0
 *   ---
 *   image_width: 640                       pixels
 *   image_height: 480
 *   camera_matrix: !!opencv-matrix         [px 0 u0; 0 py v0; 0 0 1]
 *      rows: 3
 *      cols: 3
 *      dt: d
 *      data: [ ... ]
 *   distortion_coefficients: !!opencv-matrix   1x5: k1 k2 p1 p2 k3
 *      ...
 *   avg_reprojection_error: 0.21           RMS reprojection error, pixels
 *   vvs_model: brown                       perspective | radial | weng | brown
 *   vvs_params: !!opencv-matrix            1xN: the full vvs_camera.p vector
 *      ...
 *
 * What distortion_coefficients holds: for brown the real k1 k2 p1 p2 k3
 * (the same model as OpenCV's); for perspective zeros (exact).  The paper's
 * radial and weng models map the observed pixel to the ideal one, the
 * inverse direction of OpenCV's, so they are not exactly representable
 * there: the file holds zeros (so an OpenCV reader gets an honest pinhole,
 * not a wrong lens) and vvs_model / vvs_params carry the truth.  A comment
 * in the file says so.
 *
 * Reading accepts what cv2.FileStorage writes, including OpenCV's
 * calibration samples (extra keys such as calibration_time, flags,
 * extrinsic_parameters or image_points are ignored) and ROS camera_info
 * files (untagged matrices without dt, distortion_model: plumb_bob):
 * keys in any order, comments, data spanning lines, dt d or f, block or
 * flow mappings.  Without vvs_model the camera is brown (or perspective
 * when there is no distortion_coefficients).  distortion_coefficients may
 * hold 4, 5, 8, 12 or 14 entries (OpenCV's orders); entries past k3 must be
 * zero (rational, thin-prism and tilt terms are refused, not dropped).  A
 * camera_matrix with skew is refused.  With vvs_model the camera_matrix
 * (and, for brown, the distortion) must agree with vvs_params.
 *
 * Memory: the caller owns every argument; vvs_camfile_read holds the file
 * in malloc'd memory while it parses and frees it before returning.
 * Errors: a vvs_err; on failure the vvs_diag (may be NULL) says where and
 * why and the outputs are untouched.
 */
#ifndef VVS_HOST_CAMFILE_H
#define VVS_HOST_CAMFILE_H

#include <stdio.h>
#include "vvs.h"
#include "vvs/host/diag.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VVS_CAMFILE_MAX_SIDE 1000000 /* pixels: larger image sizes are refused */

/* Parse text[len].  *cam receives model, p and width/height (0 when the file
 * has no image size).  avg_err (may be NULL) receives avg_reprojection_error
 * or -1 when absent.  VVS_ERR_PARSE / VVS_ERR_NONFINITE /
 * VVS_ERR_UNSUPPORTED with d->line and d->msg on failure; *cam untouched. */
vvs_err vvs_camfile_parse(const char *text, size_t len, vvs_camera *cam, double *avg_err,
                          vvs_diag *d);

/* Read and parse a file ("-" is stdin). */
vvs_err vvs_camfile_read(const char *path, vvs_camera *cam, double *avg_err, vvs_diag *d);

/* Write the layout above to f.  avg_err < 0 (or non-finite) omits the key.
 * VVS_ERR_INVALID for a camera vvs_camera_check refuses. */
vvs_err vvs_camfile_write(FILE *f, const vvs_camera *cam, double avg_err);

/* Write to path atomically: on any failure nothing is written. */
vvs_err vvs_camfile_write_file(const char *path, const vvs_camera *cam, double avg_err,
                               vvs_diag *d);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_CAMFILE_H */
