/* vvs/host/calib_pictures.h - the pictures of a calibration's quality
 * (host side): what vvs/calib_quality.h computes, drawn.
 *
 * vvs_calib_pictures_write creates the directory dir (if needed) and
 * writes, each atomically (vvs/host/atomic_file.h):
 *   coverage.png     the grid of cells shaded by the points they hold,
 *                    border cells without points in red, every view's
 *                    points in its own colour;
 *   uncertainty.png  the worst-direction sigma over the image at the map's
 *                    distance (mean-pcam), a colour scale with contour
 *                    levels;
 *   distortion.png   arrows from the pinhole pixel of a ray to the
 *                    observed one, over the image: true length, magnified
 *                    when all are short, shrunk when one would leave the
 *                    plot (the subtitle gives the factor);
 *   residuals.png    one panel per view: its points and their residual
 *                    vectors (model minus observed) magnified;
 *   index.md         the numbers and the pictures.
 * Every picture has its axes in image pixels, a title and a legend; text in
 * the canvas's upper-case font.  Without libpng the pictures are PPM files
 * (.ppm) and index.md names those.
 * Errors: VVS_ERR_INVALID (NULL, no views, a camera without image size),
 * VVS_ERR_IO (d says which file), VVS_ERR_CAPACITY (out of memory).
 */
#ifndef VVS_HOST_CALIB_PICTURES_H
#define VVS_HOST_CALIB_PICTURES_H

#include "vvs/calib_quality.h"
#include "vvs/host/diag.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vvs_calib_pictures_in {
    const vvs_camera *cam;          /* the calibrated camera, image size set */
    const vvs_view *views;          /* the views of the calibration */
    int32_t nviews;
    const vvs_pose *poses;          /* their solved poses */
    const char *const *names;       /* view names (may be NULL: "view N") */
    const vvs_calib_quality *q;     /* vvs_calib_assess of the same */
    const vvs_report *rep;          /* the solve's report (may be NULL) */
    const vvs_quality_opts *qopts;  /* the thresholds used (may be NULL) */
} vvs_calib_pictures_in;

vvs_err vvs_calib_pictures_write(const char *dir, const vvs_calib_pictures_in *in, vvs_diag *d);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_CALIB_PICTURES_H */
