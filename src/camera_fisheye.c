/* camera_fisheye.c - the Kannala-Brandt model of OpenCV's cv::fisheye on
 * normalised coordinates (k1..k4, no skew), forward: ideal -> distorted.
 *
 * Theory.  With r = |xn|, theta = atan r, t = theta^2 and
 * P(t) = 1 + k1 t + k2 t^2 + k3 t^3 + k4 t^4, the distorted point is
 * xd = s(r) xn with s = theta P / r = a P, a = atan(r) / r.  Its 2x2
 * derivative is s I + q xn xn^T with q = (ds/dr) / r
 *   = b P + 2 a^2 P'(t) / (1 + r^2),   b = a'(r) / r.
 * a and b are even in r: near r = 0 both are evaluated by their series in
 * r^2 (a = sum (-1)^k r^2k / (2k+1), b = sum (-1)^k 2k / (2k+1) r^(2k-2)),
 * elsewhere in closed form, so r = 0 is exact and b has no cancellation.
 * Undistortion solves theta P(theta^2) = |xd| for theta on [0, theta_max)
 * (vvs/camera.h states the validity rule) by Newton's method kept inside
 * a bracket, then xn = tan(theta) xd / |xd|.
 */
#include "camera_models.h"
#include "vmath.h"

#define SERIES_R2 VVS_R(1e-2) /* r^2 below which a and b use their series */
#define SERIES_TERMS 10       /* (1e-2)^10: far below the precision */
#define SERIES_HI_R2 VVS_R(0.05) /* the same for the second and third derivatives */
#define SERIES_HI_TERMS 16       /* 0.05^14 C(17, 3) / 35: below double's precision */
#define FOLD_SLOPE VVS_R(1e-3) /* d theta_d / d theta at the edge of validity */
#define FOLD_STEPS 64
#define NEWTON_ITERS 80
#define HALF_PI VVS_R(1.5707963267948966)

/* The Taylor coefficients at u = r^2 of a(u) = atan(r) / r to order n
 * (c[j] = a^(j)(u) / j!, n <= 3).  a solves 2 u a' + a = 1 / (1 + u), so
 * with w = 1 / (1 + u): a' = (w - a) / (2 u), a'' = (-w^2 - 3 a') / (2 u)
 * and a''' = (2 w^3 - 5 a'') / (2 u), which cancel for small u; there the
 * series c[j] = sum_k (-1)^k C(k, j) u^(k - j) / (2k + 1) is used (orders
 * 0 and 1 below SERIES_R2, orders 2 and 3 below SERIES_HI_R2, above which
 * the closed form loses at most about SERIES_HI_R2^-2 = 400 ulps of c[3]). */
void vvs__fisheye_atan_series(vvs_real u, int32_t n, vvs_real c[4])
{
    int series_lo = u < SERIES_R2, series_hi = n >= 2 && u < SERIES_HI_R2;
    if (series_lo || series_hi) {
        int32_t k, terms = series_hi ? SERIES_HI_TERMS : SERIES_TERMS;
        vvs_real s[4] = {VVS_R(0.0), VVS_R(0.0), VVS_R(0.0), VVS_R(0.0)};
        for (k = terms; k >= 0; k--) { /* Horner, every order at once */
            vvs_real fk = (vvs_real)k, d = (vvs_real)(2 * k + 1);
            vvs_real sign = (k & 1) ? VVS_R(-1.0) : VVS_R(1.0);
            s[0] = s[0] * u + sign / d;
            if (k >= 1)
                s[1] = s[1] * u + sign * fk / d;
            if (k >= 2 && series_hi)
                s[2] = s[2] * u + sign * (fk * (fk - VVS_R(1.0)) * VVS_R(0.5)) / d;
            if (k >= 3 && series_hi)
                s[3] = s[3] * u + sign * (fk * (fk - VVS_R(1.0)) * (fk - VVS_R(2.0)) / VVS_R(6.0)) / d;
        }
        c[0] = s[0];
        c[1] = s[1];
        if (n >= 2) {
            c[2] = s[2];
            c[3] = s[3];
        }
    }
    if (!series_lo) {
        vvs_real r = vvs__sqrt(u), th = vvs__atan2(r, VVS_R(1.0));
        c[0] = th / r;
        c[1] = VVS_R(0.5) * ((r / (VVS_R(1.0) + u) - th) / (u * r));
    }
    if (n >= 2 && !series_hi) {
        vvs_real w = VVS_R(1.0) / (VVS_R(1.0) + u), i2u = VVS_R(0.5) / u;
        c[2] = VVS_R(0.5) * ((-w * w - VVS_R(3.0) * c[1]) * i2u);                 /* a'' / 2 */
        c[3] = ((VVS_R(2.0) * w * w * w - VVS_R(10.0) * c[2]) * i2u) / VVS_R(6.0); /* a''' / 6 */
    }
}

/* P(t) and P'(t) */
static vvs_real poly(const vvs_real *p, vvs_real t, vvs_real *dpoly)
{
    vvs_real k1 = p[VVS_P_FK1], k2 = p[VVS_P_FK2], k3 = p[VVS_P_FK3], k4 = p[VVS_P_FK4];
    if (dpoly)
        *dpoly = k1 + t * (VVS_R(2.0) * k2 + t * (VVS_R(3.0) * k3 + t * VVS_R(4.0) * k4));
    return VVS_R(1.0) + t * (k1 + t * (k2 + t * (k3 + t * k4)));
}

/* d theta_d / d theta = P + 2 t P' at t = theta^2 */
static vvs_real slope(const vvs_real *p, vvs_real t)
{
    return VVS_R(1.0) + t * (VVS_R(3.0) * p[VVS_P_FK1] +
                             t * (VVS_R(5.0) * p[VVS_P_FK2] +
                                  t * (VVS_R(7.0) * p[VVS_P_FK3] + t * VVS_R(9.0) * p[VVS_P_FK4])));
}

void vvs__fisheye_project(const vvs_real *p, const vvs_vec2 *xn, vvs_vec2 *pix,
                          vvs_real d_xn[2][2], vvs_real d_p[2][VVS_CAM_MAX_PARAMS])
{
    vvs_real x = xn->x, y = xn->y, r2 = x * x + y * y, a, b, t, P, dP, s, xd, yd;
    vvs_real px = p[VVS_P_PX], py = p[VVS_P_PY];
    {
        vvs_real c[4];
        vvs__fisheye_atan_series(r2, 1, c);
        a = c[0];
        b = VVS_R(2.0) * c[1]; /* a'(r) / r */
    }
    t = a * a * r2; /* theta^2 */
    P = poly(p, t, &dP);
    s = a * P;
    xd = s * x;
    yd = s * y;
    pix->x = p[VVS_P_U0] + px * xd;
    pix->y = p[VVS_P_V0] + py * yd;
    if (d_xn) {
        vvs_real q = b * P + VVS_R(2.0) * a * a * dP / (VVS_R(1.0) + r2);
        d_xn[0][0] = px * (s + q * x * x);
        d_xn[0][1] = px * q * x * y;
        d_xn[1][0] = py * q * x * y;
        d_xn[1][1] = py * (s + q * y * y);
    }
    if (d_p) {
        vvs_real at = a * t;
        int32_t i;
        vvs__pinhole_dp(d_p, xd, yd);
        for (i = VVS_P_FK1; i <= VVS_P_FK4; i++) { /* d s / d k_i = a t^i */
            d_p[0][i] = px * at * x;
            d_p[1][i] = py * at * y;
            at *= t;
        }
    }
}

/* theta_max^2 of the validity rule: the slope stays >= FOLD_SLOPE on
 * [0, theta_max], proven by steps no longer than (slope - FOLD_SLOPE) / L,
 * L a bound of |d slope / d t| on [0, (pi/2)^2]. */
static vvs_real valid_t(const vvs_real *p)
{
    vvs_real T = HALF_PI * HALF_PI, t = VVS_R(0.0);
    vvs_real L = VVS_R(3.0) * vvs__fabs(p[VVS_P_FK1]) + VVS_R(10.0) * vvs__fabs(p[VVS_P_FK2]) * T +
                 VVS_R(21.0) * vvs__fabs(p[VVS_P_FK3]) * T * T +
                 VVS_R(36.0) * vvs__fabs(p[VVS_P_FK4]) * T * T * T;
    int32_t k;
    for (k = 0; k < FOLD_STEPS; k++) {
        vvs_real margin = slope(p, t) - FOLD_SLOPE;
        if (!(margin > VVS_R(0.0)))
            return t;
        if (!(margin < (T - t) * L)) /* also L = 0 */
            return T;
        t += margin / L;
    }
    return t;
}

vvs_err vvs__fisheye_undistort(const vvs_real *p, const vvs_vec2 *pix, vvs_vec2 *xn)
{
    vvs_real xd = (pix->x - p[VVS_P_U0]) / p[VVS_P_PX];
    vvs_real yd = (pix->y - p[VVS_P_V0]) / p[VVS_P_PY];
    vvs_real rho = vvs__sqrt(xd * xd + yd * yd), tmax = valid_t(p), lo = VVS_R(0.0), hi, th, c;
    int32_t it;
    if (!vvs__finite(rho))
        return VVS_ERR_NONFINITE;
    if (rho == VVS_R(0.0)) {
        xn->x = xn->y = VVS_R(0.0);
        return VVS_OK;
    }
    hi = vvs__sqrt(tmax);
    if (!(rho < hi * poly(p, tmax, NULL)))
        return tmax >= HALF_PI * HALF_PI ? VVS_ERR_BEHIND_CAMERA : VVS_ERR_NO_CONVERGENCE;
    /* theta P(theta^2) - rho rises strictly on [lo, hi]: Newton, bisecting
     * whenever a step leaves the bracket */
    th = rho < hi ? rho : VVS_R(0.5) * hi;
    for (it = 0; it < NEWTON_ITERS; it++) {
        vvs_real t = th * th, f = th * poly(p, t, NULL) - rho, step, next;
        if (f > VVS_R(0.0))
            hi = th;
        else
            lo = th;
        step = f / slope(p, t);
        if (vvs__fabs(step) <= VVS_R(2.0) * VVS_EPS * th) { /* converged (also f = 0) */
            th -= step;
            break;
        }
        next = th - step;
        th = next > lo && next < hi ? next : VVS_R(0.5) * (lo + hi);
    }
    c = vvs__cos(th);
    if (!(c > VVS_R(0.0))) /* pi/2 rounded up (float) */
        return VVS_ERR_BEHIND_CAMERA;
    c = vvs__sin(th) / (c * rho); /* tan(theta) / rho */
    xn->x = xd * c;
    xn->y = yd * c;
    return VVS_OK;
}
