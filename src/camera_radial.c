/* camera_radial.c - the paper's radial model (eq. 12-13, 18) and its Weng
 * extension with decentering and thin-prism terms (appendix A, eq. 20-21).
 *
 * The distortion d(u~, v~) is a function of the OBSERVED pixel relative to
 * the principal point, so the modelled pixel is
 *     p = (u0 + px x, v0 + py y) + d(obs - (u0, v0))
 * and it depends on the principal point through d as well (the 1 - Kd(..)
 * terms of eq. 18). */
#include "camera_models.h"
#include "vmath.h"

/* d and its derivatives with respect to (u~, v~) at (a, b) = (u~, v~). */
static void distortion(vvs_model model, const vvs_real *p, vvs_real a, vvs_real b, vvs_real d[2],
                       vvs_real dd[2][2])
{
    vvs_real kd = p[VVS_P_KD];
    vvs_real r2 = a * a + b * b;
    d[0] = kd * r2 * a;
    d[1] = kd * r2 * b;
    dd[0][0] = kd * (r2 + VVS_R(2.0) * a * a);
    dd[0][1] = VVS_R(2.0) * kd * a * b;
    dd[1][0] = dd[0][1];
    dd[1][1] = kd * (r2 + VVS_R(2.0) * b * b);
    if (model == VVS_MODEL_WENG) {
        vvs_real g1 = p[VVS_P_G1], g2 = p[VVS_P_G2], g3 = p[VVS_P_G3], g4 = p[VVS_P_G4];
        d[0] += (g1 + g3) * a * a + g4 * a * b + g1 * b * b;
        d[1] += g2 * a * a + g3 * a * b + (g2 + g4) * b * b;
        dd[0][0] += VVS_R(2.0) * (g1 + g3) * a + g4 * b;
        dd[0][1] += g4 * a + VVS_R(2.0) * g1 * b;
        dd[1][0] += VVS_R(2.0) * g2 * a + g3 * b;
        dd[1][1] += g3 * a + VVS_R(2.0) * (g2 + g4) * b;
    }
}

void vvs__radial_project(vvs_model model, const vvs_real *p, const vvs_vec2 *xn, const vvs_vec2 *obs,
                         vvs_vec2 *pix, vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    vvs_real a = obs->x - p[VVS_P_U0], b = obs->y - p[VVS_P_V0];
    vvs_real d[2], dd[2][2];
    distortion(model, p, a, b, d, dd);
    pix->x = p[VVS_P_U0] + p[VVS_P_PX] * xn->x + d[0];
    pix->y = p[VVS_P_V0] + p[VVS_P_PY] * xn->y + d[1];
    if (d_xn) {
        d_xn[0][0] = p[VVS_P_PX];
        d_xn[0][1] = VVS_R(0.0);
        d_xn[1][0] = VVS_R(0.0);
        d_xn[1][1] = p[VVS_P_PY];
    }
    if (d_p) {
        vvs_real r2 = a * a + b * b;
        d_p[0][VVS_P_PX] = xn->x;
        d_p[0][VVS_P_PY] = VVS_R(0.0);
        d_p[1][VVS_P_PX] = VVS_R(0.0);
        d_p[1][VVS_P_PY] = xn->y;
        /* u~ = u - u0: d/du0 = 1 - dd/du~ (eq. 18, 21) */
        d_p[0][VVS_P_U0] = VVS_R(1.0) - dd[0][0];
        d_p[0][VVS_P_V0] = -dd[0][1];
        d_p[1][VVS_P_U0] = -dd[1][0];
        d_p[1][VVS_P_V0] = VVS_R(1.0) - dd[1][1];
        d_p[0][VVS_P_KD] = a * r2;
        d_p[1][VVS_P_KD] = b * r2;
        if (model == VVS_MODEL_WENG) {
            d_p[0][VVS_P_G1] = r2;
            d_p[1][VVS_P_G1] = VVS_R(0.0);
            d_p[0][VVS_P_G2] = VVS_R(0.0);
            d_p[1][VVS_P_G2] = r2;
            d_p[0][VVS_P_G3] = a * a;
            d_p[1][VVS_P_G3] = a * b;
            d_p[0][VVS_P_G4] = a * b;
            d_p[1][VVS_P_G4] = b * b;
        }
    }
}

void vvs__radial_undistort(vvs_model model, const vvs_real *p, const vvs_vec2 *pix, vvs_vec2 *xn)
{
    vvs_real a = pix->x - p[VVS_P_U0], b = pix->y - p[VVS_P_V0];
    vvs_real d[2], dd[2][2];
    distortion(model, p, a, b, d, dd);
    xn->x = (a - d[0]) / p[VVS_P_PX];
    xn->y = (b - d[1]) / p[VVS_P_PY];
}

vvs_err vvs__radial_distort(vvs_model model, const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix)
{
    /* Solve (a, b) - d(a, b) = (px x, py y) for the observed offsets by
     * Newton's method from the undistorted position. */
    vvs_real ta = p[VVS_P_PX] * xn->x, tb = p[VVS_P_PY] * xn->y;
    vvs_real a = ta, b = tb;
    vvs_real scale = VVS_R(1.0) + vvs__fabs(ta) + vvs__fabs(tb);
    int32_t it;
    for (it = 0; it < 50; it++) {
        vvs_real d[2], dd[2][2], fa, fb, j00, j01, j10, j11, det, sa, sb;
        distortion(model, p, a, b, d, dd);
        fa = a - d[0] - ta;
        fb = b - d[1] - tb;
        j00 = VVS_R(1.0) - dd[0][0];
        j01 = -dd[0][1];
        j10 = -dd[1][0];
        j11 = VVS_R(1.0) - dd[1][1];
        det = j00 * j11 - j01 * j10;
        /* past the fold of the mapping the inverse is not unique */
        if (!(det > VVS_R(1e-6)))
            return VVS_ERR_NO_CONVERGENCE;
        sa = (j11 * fa - j01 * fb) / det;
        sb = (j00 * fb - j10 * fa) / det;
        a -= sa;
        b -= sb;
        if (!vvs__finite(a) || !vvs__finite(b))
            return VVS_ERR_NO_CONVERGENCE;
        if (vvs__fabs(sa) + vvs__fabs(sb) <= VVS_R(4.0) * VVS_EPS * scale) {
            pix->x = p[VVS_P_U0] + a;
            pix->y = p[VVS_P_V0] + b;
            return VVS_OK;
        }
    }
    /* rounding may stall just above the threshold: accept a tiny residual */
    {
        vvs_real d[2], dd[2][2];
        distortion(model, p, a, b, d, dd);
        if (vvs__fabs(a - d[0] - ta) + vvs__fabs(b - d[1] - tb) <= VVS_R(64.0) * VVS_EPS * scale) {
            pix->x = p[VVS_P_U0] + a;
            pix->y = p[VVS_P_V0] + b;
            return VVS_OK;
        }
    }
    return VVS_ERR_NO_CONVERGENCE;
}
