/* scene.c - synthetic views for the demo and the test generator. */
#include "scene.h"

#include <stdio.h>
#include <string.h>

vvs_err scene_make(const vvs_scene_opts *o, const vvs_camera *cam, vvs_pts_set *s, vvs_pose *poses,
                   vvs_rng *guess_rng)
{
    static vvs_vec3 obj[SCENE_MAX_OBJ];
    static vvs_point pts[SCENE_MAX_OBJ];
    vvs_rng rng;
    int32_t nobj = vvs_scene_target(o, obj, SCENE_MAX_OBJ), i;
    vvs_rng_seed(&rng, o->seed);
    s->width = o->width;
    s->height = o->height;
    for (i = 0; i < o->nviews; i++) {
        char name[16];
        vvs_real g[6];
        vvs_err rc;
        vvs_diag d;
        rc = vvs_scene_view(o, cam, obj, nobj, i, &rng, &poses[i]);
        if (rc == VVS_OK)
            rc = vvs_synth_observe(cam, &poses[i], obj, nobj, o->noise_px, &rng, pts);
        if (rc != VVS_OK)
            return rc;
        snprintf(name, sizeof name, "v%02d", (int)i);
        if (guess_rng) {
            int k;
            vvs_pose_to_vec(&poses[i], g);
            for (k = 0; k < 3; k++)
                g[k] += VVS_R(0.005) * vvs_rng_gauss(guess_rng);
            for (k = 3; k < 6; k++)
                g[k] += VVS_R(0.02) * vvs_rng_gauss(guess_rng);
        }
        rc = vvs_pts_add_view(s, name, guess_rng ? g : NULL, pts, nobj, &d);
        if (rc != VVS_OK)
            return rc;
    }
    return VVS_OK;
}
