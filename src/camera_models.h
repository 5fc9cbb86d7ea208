/* camera_models.h - private: per-model projection kernels behind camera.c.
 * p is the model's parameter vector (see vvs/camera.h); d_xn and d_p may be
 * NULL; d_p has the model's parameter count of columns in use. */
#ifndef VVS_CAMERA_MODELS_H
#define VVS_CAMERA_MODELS_H

#include "vvs/camera.h"
#include "vvs/config.h"

/* A kernel body shared by models and specialised by a constant flag
 * (camera_brown.c: brown and rational): always inlined, so each model's
 * code holds only its own branch.  At -Os gcc would otherwise keep one copy
 * with the flag as a run-time argument, and a brown-only firmware would
 * link the rational code. */
#if defined(__GNUC__)
#define VVS__SPECIALISE static inline __attribute__((always_inline))
#else
#define VVS__SPECIALISE static inline
#endif

/* The columns px py u0 v0 of d pix / d p for u = u0 + px xd, v = v0 + py yd
 * (every model but radial and weng, whose distortion sits on the pixel). */
static inline void vvs__pinhole_dp(vvs_real d_p[2][VVS_CAM_MAX_PARAMS], vvs_real xd, vvs_real yd)
{
    d_p[0][VVS_P_PX] = xd;
    d_p[0][VVS_P_PY] = VVS_R(0.0);
    d_p[0][VVS_P_U0] = VVS_R(1.0);
    d_p[0][VVS_P_V0] = VVS_R(0.0);
    d_p[1][VVS_P_PX] = VVS_R(0.0);
    d_p[1][VVS_P_PY] = yd;
    d_p[1][VVS_P_U0] = VVS_R(0.0);
    d_p[1][VVS_P_V0] = VVS_R(1.0);
}

void vvs__persp_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix,
                        vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS]);

/* RADIAL (g terms ignored) and WENG: distortion evaluated at obs. */
void vvs__radial_project(vvs_model model, const vvs_real *p, const vvs_vec2 *xn, const vvs_vec2 *obs,
                         vvs_vec2 *pix, vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS]);
void vvs__radial_undistort(vvs_model model, const vvs_real *p, const vvs_vec2 *pix, vvs_vec2 *xn);
vvs_err vvs__radial_distort(vvs_model model, const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix);

/* BROWN and RATIONAL: one kernel (camera_brown.c). */
void vvs__brown_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix, vvs_real d_xn[2][2],
                        vvs_real d_p[2][VVS_CAM_MAX_PARAMS]);
void vvs__rational_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix,
                           vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS]);
/* 1 when the rational denominator is > 0 at xn (the model is a lens there). */
int vvs__rational_in_domain(const vvs_real *p, const vvs_vec2 *xn);
/* model: VVS_MODEL_BROWN or VVS_MODEL_RATIONAL; Newton from start (a
 * normalised point near the answer), NULL: from the distorted point. */
vvs_err vvs__brown_undistort(vvs_model model, const vvs_real *p, const vvs_vec2 *pix,
                             const vvs_vec2 *start, vvs_vec2 *xn);

void vvs__fisheye_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix,
                          vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS]);
/* Taylor coefficients c[0..n] (n <= 3) at u = r^2 of atan(r) / r, the
 * factor of theta_d / r (c[j]: the j-th derivative in u over j!). */
void vvs__fisheye_atan_series(vvs_real u, int32_t n, vvs_real c[4]);
/* the validity rule of vvs/camera.h: VVS_ERR_BEHIND_CAMERA / NO_CONVERGENCE */
vvs_err vvs__fisheye_undistort(const vvs_real *p, const vvs_vec2 *pix, vvs_vec2 *xn);

/* vvs_camera_undistort without argument checks (callers checked cam). */
vvs_err vvs__undistort(const vvs_camera *cam, const vvs_vec2 *pix, vvs_vec2 *xn);
/* The same, the iterative models starting from start (a normalised point
 * near the answer, e.g. a neighbouring pixel's; NULL: their own start):
 * the same answer to the iteration's tolerance, in fewer iterations. */
vvs_err vvs__undistort_near(const vvs_camera *cam, const vvs_vec2 *pix, const vvs_vec2 *start,
                            vvs_vec2 *xn);

#endif
