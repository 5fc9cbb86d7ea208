/* camera.c - model table and the model-independent camera functions. */
#include <string.h>
#include "vvs/camera.h"
#include "vvs/se3.h"
#include "camera_models.h"
#include "vmath.h"
#include "static_assert.h"

/* vvs_param_id (vvs/camera.h): 4 bits of index, one bit per model above them */
VVS__STATIC_ASSERT(VVS_CAM_MAX_PARAMS <= 16 && VVS__PM_ALL == (1 << VVS_MODEL_COUNT) - 1,
                   param_id_layout);

static const char *const param_names[VVS_MODEL_COUNT][VVS_CAM_MAX_PARAMS] = {
    {"px", "py", "u0", "v0"},
    {"px", "py", "u0", "v0", "Kd"},
    {"px", "py", "u0", "v0", "Kd", "g1", "g2", "g3", "g4"},
    {"px", "py", "u0", "v0", "k1", "k2", "p1", "p2", "k3"},
    {"px", "py", "u0", "v0", "k1", "k2", "k3", "k4"},
    {"px", "py", "u0", "v0", "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"},
};
static const int32_t model_nparams[VVS_MODEL_COUNT] = {4, 5, 9, 9, 8, 12};
static const char *const model_names[VVS_MODEL_COUNT] = {"perspective", "radial", "weng", "brown",
                                                         "fisheye", "rational"};

static int model_ok(vvs_model m) { return (uint32_t)m < (uint32_t)VVS_MODEL_COUNT; }

int32_t vvs_model_nparams(vvs_model model) { return model_ok(model) ? model_nparams[model] : 0; }

const char *vvs_model_name(vvs_model model) { return model_ok(model) ? model_names[model] : "?"; }

const char *vvs_param_name(vvs_model model, int32_t i)
{
    if (!model_ok(model) || i < 0 || i >= VVS_CAM_MAX_PARAMS || !param_names[model][i])
        return "?";
    return param_names[model][i];
}

vvs_err vvs_camera_init(vvs_camera *cam, vvs_model model, int32_t width, int32_t height,
                        vvs_real px, vvs_real py, vvs_real u0, vvs_real v0)
{
    vvs_camera c;
    vvs_err e;
    if (!cam || width <= 0 || height <= 0)
        return VVS_ERR_INVALID;
    memset(&c, 0, sizeof c);
    c.model = model;
    c.width = width;
    c.height = height;
    c.p[VVS_P_PX] = px;
    c.p[VVS_P_PY] = py;
    c.p[VVS_P_U0] = u0;
    c.p[VVS_P_V0] = v0;
    e = vvs_camera_check(&c);
    if (e != VVS_OK)
        return e;
    *cam = c;
    return VVS_OK;
}

/* index into p[] of id for cam's model, -1 if cam's model has no such parameter */
static int32_t param_index(const vvs_camera *cam, vvs_param_id id)
{
    uint32_t u = (uint32_t)id, models = u >> 4;
    int32_t i = (int32_t)(u & 0xFu);
    if (!cam || !model_ok(cam->model) || models > (uint32_t)VVS__PM_ALL ||
        ((models >> (uint32_t)cam->model) & 1u) == 0 || i >= model_nparams[cam->model])
        return -1;
    return i;
}

vvs_err vvs_camera_param(const vvs_camera *cam, vvs_param_id id, vvs_real *value)
{
    int32_t i = param_index(cam, id);
    if (i < 0 || !value)
        return VVS_ERR_INVALID;
    *value = cam->p[i];
    return VVS_OK;
}

vvs_err vvs_camera_set_param(vvs_camera *cam, vvs_param_id id, vvs_real value)
{
    vvs_camera c;
    vvs_err e;
    int32_t i = param_index(cam, id);
    if (i < 0)
        return VVS_ERR_INVALID;
    c = *cam;
    c.p[i] = value;
    e = vvs_camera_check(&c);
    if (e != VVS_OK)
        return e;
    *cam = c;
    return VVS_OK;
}

vvs_err vvs_camera_check(const vvs_camera *cam)
{
    int32_t i;
    if (!cam || !model_ok(cam->model))
        return VVS_ERR_INVALID;
    if (!VVS__MODEL_BUILT(cam->model))
        return VVS_ERR_UNSUPPORTED;
    for (i = 0; i < VVS_CAM_MAX_PARAMS; i++)
        if (!vvs__finite(cam->p[i]))
            return VVS_ERR_NONFINITE;
    if (!(cam->p[VVS_P_PX] > VVS_R(0.0)) || !(cam->p[VVS_P_PY] > VVS_R(0.0)))
        return VVS_ERR_INVALID;
    if (cam->width < 0 || cam->height < 0)
        return VVS_ERR_INVALID;
    return VVS_OK;
}

/* The kernels; inputs already validated. */
static void project_norm(const vvs_camera *cam, const vvs_vec2 *xn, const vvs_vec2 *obs,
                         vvs_vec2 *pix, vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    switch (cam->model) {
    case VVS_MODEL_RADIAL:
    case VVS_MODEL_WENG:
        vvs__radial_project(cam->model, cam->p, xn, obs, pix, d_xn, d_p);
        break;
    case VVS_MODEL_BROWN:
        if (VVS__MODEL_BUILT(VVS_MODEL_BROWN))
            vvs__brown_project(cam->p, xn, pix, d_xn, d_p);
        break;
    case VVS_MODEL_FISHEYE:
        if (VVS__MODEL_BUILT(VVS_MODEL_FISHEYE))
            vvs__fisheye_project(cam->p, xn, pix, d_xn, d_p);
        break;
    case VVS_MODEL_RATIONAL:
        if (VVS__MODEL_BUILT(VVS_MODEL_RATIONAL))
            vvs__rational_project(cam->p, xn, pix, d_xn, d_p);
        break;
    case VVS_MODEL_PERSPECTIVE:
    default:
        vvs__persp_project(cam->p, xn, pix, d_xn, d_p);
        break;
    }
}

/* xn where cam's model is a lens (the rational denominator > 0) */
static int in_domain(const vvs_camera *cam, const vvs_vec2 *xn)
{
    return cam->model != VVS_MODEL_RATIONAL || !VVS__MODEL_BUILT(VVS_MODEL_RATIONAL) ||
           vvs__rational_in_domain(cam->p, xn);
}

static int needs_obs(vvs_model m) { return m == VVS_MODEL_RADIAL || m == VVS_MODEL_WENG; }

vvs_err vvs_camera_project_norm(const vvs_camera *cam, const vvs_vec2 *xn, const vvs_vec2 *obs,
                                vvs_vec2 *pix, vvs_real d_xn[2][2],
                                vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    vvs_err e = vvs_camera_check(cam);
    if (e != VVS_OK)
        return e;
    if (!xn || !pix || (needs_obs(cam->model) && !obs))
        return VVS_ERR_INVALID;
    if (!vvs__finite(xn->x) || !vvs__finite(xn->y) ||
        (obs && (!vvs__finite(obs->x) || !vvs__finite(obs->y))))
        return VVS_ERR_NONFINITE;
    if (!in_domain(cam, xn))
        return VVS_ERR_DEGENERATE;
    project_norm(cam, xn, obs, pix, d_xn, d_p);
    return VVS_OK;
}

vvs_err vvs_camera_project(const vvs_camera *cam, const vvs_vec3 *Xc, const vvs_vec2 *obs,
                           vvs_vec2 *pix)
{
    vvs_vec2 xn;
    if (!Xc)
        return VVS_ERR_INVALID;
    if (!vvs__finite(Xc->x) || !vvs__finite(Xc->y) || !vvs__finite(Xc->z))
        return VVS_ERR_NONFINITE;
    if (!(Xc->z > VVS_R(0.0)))
        return VVS_ERR_BEHIND_CAMERA;
    xn.x = Xc->x / Xc->z;
    xn.y = Xc->y / Xc->z;
    return vvs_camera_project_norm(cam, &xn, obs, pix, NULL, NULL);
}

vvs_err vvs_camera_point_jacobian(const vvs_camera *cam, const vvs_vec3 *Xc, const vvs_vec2 *obs,
                                  vvs_vec2 *pix, vvs_real H[2][6 + VVS_CAM_MAX_PARAMS])
{
    vvs_vec2 xn;
    vvs_real dxn[2][2], dp[2][VVS_CAM_MAX_PARAMS], L[2][6], iz;
    int32_t i, j, np;
    vvs_err e;
    if (!Xc || !H)
        return VVS_ERR_INVALID;
    if (!vvs__finite(Xc->x) || !vvs__finite(Xc->y) || !vvs__finite(Xc->z))
        return VVS_ERR_NONFINITE;
    if (!(Xc->z > VVS_R(0.0)))
        return VVS_ERR_BEHIND_CAMERA;
    iz = VVS_R(1.0) / Xc->z;
    xn.x = Xc->x * iz;
    xn.y = Xc->y * iz;
    e = vvs_camera_project_norm(cam, &xn, obs, pix, dxn, dp);
    if (e != VVS_OK)
        return e;
    /* L_p of eq. 17 */
    L[0][0] = -iz;
    L[0][1] = VVS_R(0.0);
    L[0][2] = xn.x * iz;
    L[0][3] = xn.x * xn.y;
    L[0][4] = -(VVS_R(1.0) + xn.x * xn.x);
    L[0][5] = xn.y;
    L[1][0] = VVS_R(0.0);
    L[1][1] = -iz;
    L[1][2] = xn.y * iz;
    L[1][3] = VVS_R(1.0) + xn.y * xn.y;
    L[1][4] = -xn.x * xn.y;
    L[1][5] = -xn.x;
    np = vvs_model_nparams(cam->model);
    for (i = 0; i < 2; i++) {
        for (j = 0; j < 6; j++)
            H[i][j] = dxn[i][0] * L[0][j] + dxn[i][1] * L[1][j]; /* eq. 16 */
        for (j = 0; j < VVS_CAM_MAX_PARAMS; j++)
            H[i][6 + j] = j < np ? dp[i][j] : VVS_R(0.0);
    }
    return VVS_OK;
}

vvs_err vvs_camera_undistort(const vvs_camera *cam, const vvs_vec2 *pix, vvs_vec2 *xn)
{
    vvs_err e = vvs_camera_check(cam);
    if (e != VVS_OK)
        return e;
    if (!pix || !xn)
        return VVS_ERR_INVALID;
    if (!vvs__finite(pix->x) || !vvs__finite(pix->y))
        return VVS_ERR_NONFINITE;
    return vvs__undistort(cam, pix, xn);
}

vvs_err vvs__undistort(const vvs_camera *cam, const vvs_vec2 *pix, vvs_vec2 *xn)
{
    return vvs__undistort_near(cam, pix, NULL, xn);
}

vvs_err vvs__undistort_near(const vvs_camera *cam, const vvs_vec2 *pix, const vvs_vec2 *start,
                            vvs_vec2 *xn)
{
    switch (cam->model) {
    case VVS_MODEL_RADIAL:
    case VVS_MODEL_WENG:
        vvs__radial_undistort(cam->model, cam->p, pix, xn);
        return VVS_OK;
    case VVS_MODEL_BROWN:
    case VVS_MODEL_RATIONAL:
        return VVS__MODEL_BUILT(cam->model)
                   ? vvs__brown_undistort(cam->model, cam->p, pix, start, xn)
                   : VVS_ERR_UNSUPPORTED;
    case VVS_MODEL_FISHEYE:
        return VVS__MODEL_BUILT(VVS_MODEL_FISHEYE) ? vvs__fisheye_undistort(cam->p, pix, xn)
                                                   : VVS_ERR_UNSUPPORTED;
    case VVS_MODEL_PERSPECTIVE:
    default:
        xn->x = (pix->x - cam->p[VVS_P_U0]) / cam->p[VVS_P_PX];
        xn->y = (pix->y - cam->p[VVS_P_V0]) / cam->p[VVS_P_PY];
        return VVS_OK;
    }
}

vvs_err vvs_camera_distort(const vvs_camera *cam, const vvs_vec2 *xn, vvs_vec2 *pix)
{
    vvs_err e = vvs_camera_check(cam);
    if (e != VVS_OK)
        return e;
    if (!pix || !xn)
        return VVS_ERR_INVALID;
    if (!vvs__finite(xn->x) || !vvs__finite(xn->y))
        return VVS_ERR_NONFINITE;
    if (!in_domain(cam, xn))
        return VVS_ERR_DEGENERATE;
    switch (cam->model) {
    case VVS_MODEL_RADIAL:
    case VVS_MODEL_WENG:
        return vvs__radial_distort(cam->model, cam->p, xn, pix);
    case VVS_MODEL_BROWN:
        if (VVS__MODEL_BUILT(VVS_MODEL_BROWN))
            vvs__brown_project(cam->p, xn, pix, NULL, NULL);
        return VVS_OK;
    case VVS_MODEL_FISHEYE:
        if (VVS__MODEL_BUILT(VVS_MODEL_FISHEYE))
            vvs__fisheye_project(cam->p, xn, pix, NULL, NULL);
        return VVS_OK;
    case VVS_MODEL_RATIONAL:
        if (VVS__MODEL_BUILT(VVS_MODEL_RATIONAL))
            vvs__rational_project(cam->p, xn, pix, NULL, NULL);
        return VVS_OK;
    case VVS_MODEL_PERSPECTIVE:
    default:
        vvs__persp_project(cam->p, xn, pix, NULL, NULL);
        return VVS_OK;
    }
}

vvs_err vvs_camera_observe(const vvs_camera *cam, const vvs_pose *cMo, const vvs_vec3 *Xo,
                           vvs_vec2 *pix)
{
    vvs_vec3 Xc;
    vvs_vec2 xn;
    if (!cMo || !Xo)
        return VVS_ERR_INVALID;
    vvs_pose_apply(cMo, Xo, &Xc);
    if (!(Xc.z > VVS_R(0.0)))
        return VVS_ERR_BEHIND_CAMERA;
    xn.x = Xc.x / Xc.z;
    xn.y = Xc.y / Xc.z;
    return vvs_camera_distort(cam, &xn, pix);
}
