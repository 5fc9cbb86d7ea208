/* scene.c - synthetic views for the demo and the test generator. */
#include "scene.h"

#include <stdio.h>
#include <string.h>

void scene_truth_camera(const scene_opts *o, vvs_camera *cam)
{
    /* A 60-degree-ish lens: px about 0.94 W, slightly non-square pixels,
     * principal point a few pixels off the centre. */
    vvs_real w = (vvs_real)o->width, h = (vvs_real)o->height;
    vvs_real s = w / VVS_R(640.0); /* the distortion values are for 640 px */
    int32_t i;
    memset(cam, 0, sizeof *cam);
    vvs_camera_init(cam, o->model, o->width, o->height, VVS_R(0.94) * w, VVS_R(0.9425) * w,
                    VVS_R(0.5) * w + VVS_R(3.5), VVS_R(0.5) * h - VVS_R(2.25));
    switch (o->model) {
    case VVS_MODEL_BROWN:
        cam->p[VVS_P_K1] = VVS_R(-0.28);
        cam->p[VVS_P_K2] = VVS_R(0.09);
        cam->p[VVS_P_P1] = VVS_R(0.0008);
        cam->p[VVS_P_P2] = VVS_R(-0.0006);
        cam->p[VVS_P_K3] = VVS_R(-0.02);
        break;
    case VVS_MODEL_WENG:
        cam->p[VVS_P_G1] = VVS_R(1.5e-6) / s;
        cam->p[VVS_P_G2] = VVS_R(-1.0e-6) / s;
        cam->p[VVS_P_G3] = VVS_R(1.0e-6) / s;
        cam->p[VVS_P_G4] = VVS_R(-0.5e-6) / s;
        cam->p[VVS_P_KD] = VVS_R(-5e-7) / (s * s);
        break;
    case VVS_MODEL_RADIAL:
        /* barrel: about 8 % at the corners */
        cam->p[VVS_P_KD] = VVS_R(-5e-7) / (s * s);
        break;
    default:
        break;
    }
    for (i = 4; i < VVS_CAM_MAX_PARAMS; i++)
        if ((o->fix >> i) & 1u)
            cam->p[i] = VVS_R(0.0);
}

int32_t scene_target(const scene_opts *o, vvs_vec3 *obj, int32_t cap)
{
    if (o->rig)
        return synth_rig(0.02, obj, cap);
    return synth_board(6, 9, 0.025, obj, cap);
}

static void centroid(const vvs_vec3 *obj, int32_t n, vvs_vec3 *c)
{
    double s[3] = {0, 0, 0};
    int32_t i;
    for (i = 0; i < n; i++) {
        s[0] += (double)obj[i].x;
        s[1] += (double)obj[i].y;
        s[2] += (double)obj[i].z;
    }
    c->x = (vvs_real)(s[0] / (double)n);
    c->y = (vvs_real)(s[1] / (double)n);
    c->z = (vvs_real)(s[2] / (double)n);
}

vvs_err scene_view_pose(const scene_opts *o, const vvs_camera *cam, const vvs_vec3 *obj,
                        int32_t nobj, int32_t i, int32_t n, double tilt_deg, double az_deg,
                        double roll_deg, vvs_pose *cMo)
{
    static vvs_point pts[SCENE_MAX_OBJ];
    vvs_vec3 c;
    synth_rng quiet; /* noise 0: never drawn from, but synth_observe wants one */
    double dist = o->rig ? 0.30 : 0.28;
    int attempt;
    vvs_err rc = VVS_ERR_INVALID;
    (void)i;
    (void)n;
    if (nobj > SCENE_MAX_OBJ)
        return VVS_ERR_CAPACITY;
    synth_seed(&quiet, 0);
    centroid(obj, nobj, &c);
    dist *= (double)cam->p[VVS_P_PX] / (0.94 * (double)o->width);
    for (attempt = 0; attempt < 40; attempt++, dist *= 1.08) {
        synth_look_at(&c, dist, tilt_deg, az_deg, roll_deg, cMo);
        rc = synth_observe(cam, cMo, obj, nobj, 0.0, &quiet, pts);
        /* a margin of 8 px so that noise cannot push a point outside */
        if (rc == VVS_OK) {
            int32_t k, inside = 1;
            for (k = 0; k < nobj; k++)
                if (pts[k].img.x < VVS_R(8.0) || pts[k].img.y < VVS_R(8.0) ||
                    pts[k].img.x > (vvs_real)(o->width - 9) ||
                    pts[k].img.y > (vvs_real)(o->height - 9))
                    inside = 0;
            if (inside)
                return VVS_OK;
            rc = VVS_ERR_NOT_FOUND;
        }
    }
    return rc;
}

vvs_err scene_make(const scene_opts *o, const vvs_camera *cam, pts_set *s, vvs_pose *poses,
                   synth_rng *guess_rng)
{
    static vvs_vec3 obj[SCENE_MAX_OBJ];
    static vvs_point pts[SCENE_MAX_OBJ];
    synth_rng rng;
    int32_t nobj = scene_target(o, obj, SCENE_MAX_OBJ), i;
    synth_seed(&rng, o->seed);
    s->width = o->width;
    s->height = o->height;
    for (i = 0; i < o->nviews; i++) {
        char name[16];
        vvs_real g[6];
        double frac = o->nviews > 1 ? (double)i / (double)(o->nviews - 1) : 0.5;
        double tilt = 10.0 + 35.0 * frac;     /* 10..45 degrees */
        double az = 137.50776 * (double)i;   /* golden angle: azimuths spread evenly */
        double roll = -15.0 + 30.0 * synth_uniform(&rng);
        vvs_err rc;
        diag d;
        if (o->rig) /* the rig is seen from its open side */
            az = 45.0 + 40.0 * (synth_uniform(&rng) - 0.5);
        rc = scene_view_pose(o, cam, obj, nobj, i, o->nviews, tilt, az, roll, &poses[i]);
        if (rc == VVS_OK)
            rc = synth_observe(cam, &poses[i], obj, nobj, o->noise_px, &rng, pts);
        if (rc != VVS_OK)
            return rc;
        snprintf(name, sizeof name, "v%02d", (int)i);
        if (guess_rng) {
            int k;
            vvs_pose_to_vec(&poses[i], g);
            for (k = 0; k < 3; k++)
                g[k] += (vvs_real)(0.005 * synth_gauss(guess_rng));
            for (k = 3; k < 6; k++)
                g[k] += (vvs_real)(0.02 * synth_gauss(guess_rng));
        }
        rc = pts_add_view(s, name, guess_rng ? g : NULL, pts, nobj, &d);
        if (rc != VVS_OK)
            return rc;
    }
    return VVS_OK;
}
