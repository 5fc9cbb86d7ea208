/* scene.h - the synthetic views of `vvs demo` and `vvs synth` as a .pts set
 * (the scene itself, truth cameras and view poses, is vvs/synth.h's). */
#ifndef VVS_CLI_SCENE_H
#define VVS_CLI_SCENE_H

#include "vvs.h"
#include "vvs/synth.h"
#include "vvs/host/pts.h"

#define SCENE_MAX_OBJ 256 /* object points of one target */

/* All o->nviews views (vvs_scene_view) into s ("v00", "v01"...), true poses
 * into poses.  guess_rng non-NULL: each view gets a guess line, the truth
 * perturbed by N(0, 5 mm) and N(0, 0.02 rad) drawn from it. */
vvs_err scene_make(const vvs_scene_opts *o, const vvs_camera *cam, vvs_pts_set *s, vvs_pose *poses,
                   vvs_rng *guess_rng);

#endif /* VVS_CLI_SCENE_H */
