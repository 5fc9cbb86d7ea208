/* camera_brown.c - OpenCV's radial-tangential model on normalised
 * coordinates (k1 k2 p1 p2 k3), forward: ideal -> distorted. */
#include "camera_models.h"
#include "vmath.h"

/* distorted normalised point and its 2x2 derivative */
static void distort_norm(const vvs_real *p, vvs_real x, vvs_real y, vvs_real *xd, vvs_real *yd,
                         vvs_real J[2][2])
{
    vvs_real k1 = p[VVS_P_K1], k2 = p[VVS_P_K2], p1 = p[VVS_P_P1], p2 = p[VVS_P_P2], k3 = p[VVS_P_K3];
    vvs_real r2 = x * x + y * y;
    vvs_real k = VVS_R(1.0) + r2 * (k1 + r2 * (k2 + r2 * k3));
    vvs_real dk = k1 + r2 * (VVS_R(2.0) * k2 + VVS_R(3.0) * k3 * r2); /* dk / dr2 */
    *xd = x * k + VVS_R(2.0) * p1 * x * y + p2 * (r2 + VVS_R(2.0) * x * x);
    *yd = y * k + p1 * (r2 + VVS_R(2.0) * y * y) + VVS_R(2.0) * p2 * x * y;
    if (J) {
        J[0][0] = k + VVS_R(2.0) * x * x * dk + VVS_R(2.0) * p1 * y + VVS_R(6.0) * p2 * x;
        J[0][1] = VVS_R(2.0) * x * y * dk + VVS_R(2.0) * p1 * x + VVS_R(2.0) * p2 * y;
        J[1][0] = J[0][1];
        J[1][1] = k + VVS_R(2.0) * y * y * dk + VVS_R(6.0) * p1 * y + VVS_R(2.0) * p2 * x;
    }
}

void vvs__brown_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix, vvs_real d_xn[2][2],
                        vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    vvs_real x = xn->x, y = xn->y, xd, yd, J[2][2];
    vvs_real px = p[VVS_P_PX], py = p[VVS_P_PY];
    distort_norm(p, x, y, &xd, &yd, d_xn ? J : NULL);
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
        d_p[0][VVS_P_PX] = xd;
        d_p[0][VVS_P_PY] = VVS_R(0.0);
        d_p[0][VVS_P_U0] = VVS_R(1.0);
        d_p[0][VVS_P_V0] = VVS_R(0.0);
        d_p[1][VVS_P_PX] = VVS_R(0.0);
        d_p[1][VVS_P_PY] = yd;
        d_p[1][VVS_P_U0] = VVS_R(0.0);
        d_p[1][VVS_P_V0] = VVS_R(1.0);
        d_p[0][VVS_P_K1] = px * x * r2;
        d_p[1][VVS_P_K1] = py * y * r2;
        d_p[0][VVS_P_K2] = px * x * r4;
        d_p[1][VVS_P_K2] = py * y * r4;
        d_p[0][VVS_P_P1] = px * VVS_R(2.0) * x * y;
        d_p[1][VVS_P_P1] = py * (r2 + VVS_R(2.0) * y * y);
        d_p[0][VVS_P_P2] = px * (r2 + VVS_R(2.0) * x * x);
        d_p[1][VVS_P_P2] = py * VVS_R(2.0) * x * y;
        d_p[0][VVS_P_K3] = px * x * r4 * r2;
        d_p[1][VVS_P_K3] = py * y * r4 * r2;
    }
}

vvs_err vvs__brown_undistort(const vvs_real *p, const vvs_vec2 *pix, vvs_vec2 *xn)
{
    /* Newton on the 2x2 forward map from the distorted point; refuses
     * points past the fold (Jacobian determinant <= 0), where the model has
     * no unique inverse. */
    vvs_real txd = (pix->x - p[VVS_P_U0]) / p[VVS_P_PX];
    vvs_real tyd = (pix->y - p[VVS_P_V0]) / p[VVS_P_PY];
    vvs_real x = txd, y = tyd;
    vvs_real scale = VVS_R(1.0) + vvs__fabs(txd) + vvs__fabs(tyd);
    int32_t it;
    for (it = 0; it < 50; it++) {
        vvs_real xd, yd, J[2][2], fx, fy, det, sx, sy;
        distort_norm(p, x, y, &xd, &yd, J);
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
        vvs_real xd, yd;
        distort_norm(p, x, y, &xd, &yd, NULL);
        if (vvs__fabs(xd - txd) + vvs__fabs(yd - tyd) <= VVS_R(64.0) * VVS_EPS * scale) {
            xn->x = x;
            xn->y = y;
            return VVS_OK;
        }
    }
    return VVS_ERR_NO_CONVERGENCE;
}
