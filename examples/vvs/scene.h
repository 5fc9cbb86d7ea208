/* scene.h - synthetic scenes for `vvs demo` and `vvs synth` (on synth.h).
 *
 * A truth camera per model with realistic values, and views of a chessboard
 * (9 x 6 inner corners, 25 mm) or of the paper's three-plane rig seen from
 * tilts spread over 10-45 degrees, each kept whole inside the image.
 */
#ifndef VVS_CLI_SCENE_H
#define VVS_CLI_SCENE_H

#include "vvs.h"
#include "synth.h"
#include "vvs/host/pts.h"

#define SCENE_MAX_OBJ 256 /* object points of one target */

typedef struct scene_opts {
    vvs_model model;
    uint32_t fix;       /* truth holds these distortion terms at zero */
    int32_t rig;        /* nonzero: the paper's 3-D rig, else the board */
    int32_t nviews;
    double noise_px;    /* standard deviation per pixel coordinate */
    uint64_t seed;
    int32_t width, height; /* pixels */
} scene_opts;

/* The truth camera of a model at width x height. */
void scene_truth_camera(const scene_opts *o, vvs_camera *cam);

/* Object points of the target; returns their count. */
int32_t scene_target(const scene_opts *o, vvs_vec3 *obj, int32_t cap);

/* The pose of view i of n, moved back until every point of obj is inside
 * the image under cam.  VVS_OK or the error of the last attempt. */
vvs_err scene_view_pose(const scene_opts *o, const vvs_camera *cam, const vvs_vec3 *obj,
                        int32_t nobj, int32_t i, int32_t n, double tilt_deg, double az_deg,
                        double roll_deg, vvs_pose *cMo);

/* All o->nviews views into s ("v00", "v01"...), true poses into poses.
 * guess_rng non-NULL: each view gets a guess line, the truth perturbed by
 * N(0, 5 mm) and N(0, 0.02 rad) drawn from it. */
vvs_err scene_make(const scene_opts *o, const vvs_camera *cam, vvs_pts_set *s, vvs_pose *poses,
                   synth_rng *guess_rng);

#endif /* VVS_CLI_SCENE_H */
