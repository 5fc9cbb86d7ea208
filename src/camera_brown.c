/* camera_brown.c - OpenCV's radial-tangential model on normalised
 * coordinates, forward: ideal -> distorted.  One implementation for both
 * of OpenCV's forms: BROWN (k1 k2 p1 p2 k3) and RATIONAL (CALIB_RATIONAL_MODEL,
 * k1 k2 p1 p2 k3 k4 k5 k6: the radial factor gets the denominator
 * 1 + k4 r2 + k5 r2^2 + k6 r2^3).  The kernels take `rational` as a
 * constant of each caller, so BROWN compiles to the code without the
 * denominator. */
#include "camera_models.h"
#include "vmath.h"

/* The radial factor k (num / den), dk / dr2, and den (1 for brown). */
VVS__SPECIALISE vvs_real radial_factor(const vvs_real *p, int rational, vvs_real r2, vvs_real *k,
                                      vvs_real *dk)
{
    vvs_real k1 = p[VVS_P_K1], k2 = p[VVS_P_K2], k3 = p[VVS_P_K3];
    *k = VVS_R(1.0) + r2 * (k1 + r2 * (k2 + r2 * k3));
    *dk = k1 + r2 * (VVS_R(2.0) * k2 + VVS_R(3.0) * k3 * r2);
    if (rational) {
        vvs_real k4 = p[VVS_P_K4], k5 = p[VVS_P_K5], k6 = p[VVS_P_K6];
        vvs_real den = VVS_R(1.0) + r2 * (k4 + r2 * (k5 + r2 * k6));
        vvs_real dden = k4 + r2 * (VVS_R(2.0) * k5 + VVS_R(3.0) * k6 * r2);
        vvs_real id = VVS_R(1.0) / den;
        *k *= id;
        *dk = (*dk - *k * dden) * id; /* (num' den - num den') / den^2 */
        return den;
    }
    return VVS_R(1.0);
}

/* distorted normalised point, its 2x2 derivative (J may be NULL) and the
 * radial factor k; returns the denominator of k (1 for brown) */
VVS__SPECIALISE vvs_real distort_norm(const vvs_real *p, int rational, vvs_real x, vvs_real y,
                                     vvs_real *xd, vvs_real *yd, vvs_real J[2][2], vvs_real *kr)
{
    vvs_real p1 = p[VVS_P_P1], p2 = p[VVS_P_P2];
    vvs_real r2 = x * x + y * y, k, dk;
    vvs_real den = radial_factor(p, rational, r2, &k, &dk);
    *kr = k;
    *xd = x * k + VVS_R(2.0) * p1 * x * y + p2 * (r2 + VVS_R(2.0) * x * x);
    *yd = y * k + p1 * (r2 + VVS_R(2.0) * y * y) + VVS_R(2.0) * p2 * x * y;
    if (J) {
        J[0][0] = k + VVS_R(2.0) * x * x * dk + VVS_R(2.0) * p1 * y + VVS_R(6.0) * p2 * x;
        J[0][1] = VVS_R(2.0) * x * y * dk + VVS_R(2.0) * p1 * x + VVS_R(2.0) * p2 * y;
        J[1][0] = J[0][1];
        J[1][1] = k + VVS_R(2.0) * y * y * dk + VVS_R(6.0) * p1 * y + VVS_R(2.0) * p2 * x;
    }
    return den;
}

VVS__SPECIALISE void project(const vvs_real *p, int rational, const vvs_vec2 *xn, vvs_vec2 *pix,
                            vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    vvs_real x = xn->x, y = xn->y, xd, yd, J[2][2], k;
    vvs_real px = p[VVS_P_PX], py = p[VVS_P_PY];
    vvs_real den = distort_norm(p, rational, x, y, &xd, &yd, d_xn ? J : NULL, &k);
    pix->x = p[VVS_P_U0] + px * xd;
    pix->y = p[VVS_P_V0] + py * yd;
    if (d_xn) {
        d_xn[0][0] = px * J[0][0];
        d_xn[0][1] = px * J[0][1];
        d_xn[1][0] = py * J[1][0];
        d_xn[1][1] = py * J[1][1];
    }
    if (d_p) {
        vvs_real r2 = x * x + y * y, r4 = r2 * r2;
        /* the numerator's terms are divided by den: (px x / den) r2 ... */
        vvs_real ax = px * x, ay = py * y;
        if (rational) {
            ax /= den;
            ay /= den;
        }
        vvs__pinhole_dp(d_p, xd, yd);
        d_p[0][VVS_P_K1] = ax * r2;
        d_p[1][VVS_P_K1] = ay * r2;
        d_p[0][VVS_P_K2] = ax * r4;
        d_p[1][VVS_P_K2] = ay * r4;
        d_p[0][VVS_P_P1] = px * VVS_R(2.0) * x * y;
        d_p[1][VVS_P_P1] = py * (r2 + VVS_R(2.0) * y * y);
        d_p[0][VVS_P_P2] = px * (r2 + VVS_R(2.0) * x * x);
        d_p[1][VVS_P_P2] = py * VVS_R(2.0) * x * y;
        d_p[0][VVS_P_K3] = ax * r4 * r2;
        d_p[1][VVS_P_K3] = ay * r4 * r2;
        if (rational) {
            /* d k / d k4 = -k r2 / den */
            vvs_real bx = -ax * k, by = -ay * k;
            d_p[0][VVS_P_K4] = bx * r2;
            d_p[1][VVS_P_K4] = by * r2;
            d_p[0][VVS_P_K5] = bx * r4;
            d_p[1][VVS_P_K5] = by * r4;
            d_p[0][VVS_P_K6] = bx * r4 * r2;
            d_p[1][VVS_P_K6] = by * r4 * r2;
        }
    }
}

void vvs__brown_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix, vvs_real d_xn[2][2],
                        vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    project(p, 0, xn, pix, d_xn, d_p);
}

void vvs__rational_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix,
                           vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    project(p, 1, xn, pix, d_xn, d_p);
}

int vvs__rational_in_domain(const vvs_real *p, const vvs_vec2 *xn)
{
    vvs_real r2 = xn->x * xn->x + xn->y * xn->y, k, dk;
    return radial_factor(p, 1, r2, &k, &dk) > VVS_R(0.0);
}

vvs_err vvs__brown_undistort(vvs_model model, const vvs_real *p, const vvs_vec2 *pix,
                             const vvs_vec2 *start, vvs_vec2 *xn)
{
    /* Newton on the 2x2 forward map from the distorted point; refuses
     * points past the fold (Jacobian determinant <= 0), where the model has
     * no unique inverse, and where the rational denominator is not > 0
     * (the model is no lens there). */
    const int rational = model == VVS_MODEL_RATIONAL;
    vvs_real txd = (pix->x - p[VVS_P_U0]) / p[VVS_P_PX];
    vvs_real tyd = (pix->y - p[VVS_P_V0]) / p[VVS_P_PY];
    vvs_real x = start ? start->x : txd, y = start ? start->y : tyd;
    vvs_real scale = VVS_R(1.0) + vvs__fabs(txd) + vvs__fabs(tyd);
    int32_t it;
    for (it = 0; it < 50; it++) {
        vvs_real xd, yd, J[2][2], k, fx, fy, det, sx, sy;
        if (!(distort_norm(p, rational, x, y, &xd, &yd, J, &k) > VVS_R(0.0)))
            return VVS_ERR_NO_CONVERGENCE;
        fx = xd - txd;
        fy = yd - tyd;
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        if (!(det > VVS_R(1e-6)))
            return VVS_ERR_NO_CONVERGENCE;
        sx = (J[1][1] * fx - J[0][1] * fy) / det;
        sy = (J[0][0] * fy - J[1][0] * fx) / det;
        /* damp huge first steps of strongly distorted lenses */
        if (vvs__fabs(sx) + vvs__fabs(sy) > scale) {
            vvs_real f = scale / (vvs__fabs(sx) + vvs__fabs(sy));
            sx *= f;
            sy *= f;
        }
        x -= sx;
        y -= sy;
        if (!vvs__finite(x) || !vvs__finite(y))
            return VVS_ERR_NO_CONVERGENCE;
        if (vvs__fabs(sx) + vvs__fabs(sy) <= VVS_R(4.0) * VVS_EPS * scale) {
            xn->x = x;
            xn->y = y;
            return VVS_OK;
        }
    }
    {
        vvs_real xd, yd, k;
        if (distort_norm(p, rational, x, y, &xd, &yd, NULL, &k) > VVS_R(0.0) &&
            vvs__fabs(xd - txd) + vvs__fabs(yd - tyd) <= VVS_R(64.0) * VVS_EPS * scale) {
            xn->x = x;
            xn->y = y;
            return VVS_OK;
        }
    }
    return VVS_ERR_NO_CONVERGENCE;
}
