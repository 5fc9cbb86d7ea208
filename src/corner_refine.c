/* corner_refine.c - sub-pixel position of a chessboard X-corner from the
 * image gradients around it (shared by the chessboard detector and the
 * tracker's local measurement; see detect_internal.h).
 *
 * Every gradient g at a pixel q near the corner c is orthogonal to q - c
 * (on an edge through c) or zero (inside a square): c minimises
 * sum w(q) (g . (q - c))^2, the 2 x 2 system A c = b with A = sum w g g^T,
 * b = sum w g g^T q; w is a Gaussian of width hw centred on the current
 * estimate, so the solve is iterated until the estimate stops moving. */
#include "detect_internal.h"

/* The Scharr gradients gx, gy of the (2R + 1)^2 window centred on pixel
 * (ix, iy), in g[0..1] (their products are formed where they are summed:
 * 4 bytes a pixel on the stack, not 12); the gradients separably:
 * gx = [3 10 3]^T (x) [-1 0 1], gy its transpose; dx and sm hold the
 * horizontal difference and smoothing of three rows in turn. */
static void gradients(const dm_view *m, int32_t ix, int32_t iy, int32_t R, int16_t (*g)[2])
{
    /* zeroed: the first two rows are read only after they are written, which
     * the static analyser cannot see */
    int32_t dx[3][2 * VVS__REFINE_MAX_WIN + 3] = {{0}}, sm[3][2 * VVS__REFINE_MAX_WIN + 3] = {{0}};
    int32_t *d0 = dx[0], *d1 = dx[1], *d2 = dx[2], *s0 = sm[0], *s1 = sm[1], *s2 = sm[2], *t;
    int32_t u, v, n = 2 * R + 1;
    ptrdiff_t rs = m->rs, ps = m->ps;
    for (v = -R - 1; v <= R + 1; v++) {
        /* rows v - 2, v - 1, v in d0 s0, d1 s1, d2 s2 */
        const uint8_t *q = m->p + (ptrdiff_t)(iy + v) * rs + (ptrdiff_t)(ix - R) * ps;
        for (u = 0; u < n; u++, q += ps) {
            int32_t l = q[-ps], r = q[ps];
            d2[u] = r - l;
            s2[u] = 3 * (l + r) + 10 * q[0];
        }
        if (v >= -R + 1) {
            int16_t (*o)[2] = g + (ptrdiff_t)(v - 1 + R) * n;
            for (u = 0; u < n; u++) {
                o[u][0] = (int16_t)(3 * (d0[u] + d2[u]) + 10 * d1[u]);
                o[u][1] = (int16_t)(s2[u] - s0[u]);
            }
        }
        t = d0, d0 = d1, d1 = d2, d2 = t;
        t = s0, s0 = s1, s1 = s2, s2 = t;
    }
}

/* w[u + R] = exp(-(u - q)^2 inv) for u in [-R, R], with two exp calls:
 * successive ratios are exp(-(2 (u - q) + 1) inv), themselves in the ratio
 * c = exp(-2 inv) (the caller's: one per window). */
static void gauss(vvs_real q, int32_t R, vvs_real inv, vvs_real c, vvs_real *w)
{
    vvs_real d = (vvs_real)(-R) - q, r = dm_exp(-(VVS_R(2.0) * d + VVS_R(1.0)) * inv);
    int32_t k;
    w[0] = dm_exp(-d * d * inv);
    for (k = 1; k < 2 * R + 1; k++) {
        w[k] = w[k - 1] * r;
        r *= c;
    }
}

/* One solve of the 2 x 2 system around (qx, qy) (pixels from the window's
 * centre): 1 and the new estimate in *nx, *ny; 0 if degenerate. */
static int solve_once(const int16_t (*g)[2], int32_t R, int32_t hw, vvs_real c, vvs_real qx,
                      vvs_real qy, vvs_real *nx, vvs_real *ny)
{
    vvs_real wu[2 * VVS__REFINE_MAX_WIN + 3], wv[2 * VVS__REFINE_MAX_WIN + 3];
    vvs_real wuu[2 * VVS__REFINE_MAX_WIN + 3];
    vvs_real a11 = VVS_R(0.0), a12 = VVS_R(0.0), a22 = VVS_R(0.0), b1 = VVS_R(0.0),
             b2 = VVS_R(0.0), inv = VVS_R(1.0) / (vvs_real)(hw * hw), det2;
    vvs_real lim = (vvs_real)(hw * hw) + VVS_R(0.5);
    int32_t u, v, n = 2 * R + 1;
    gauss(qx, R, inv, c, wu);
    gauss(qy, R, inv, c, wv);
    for (u = 0; u < n; u++)
        wuu[u] = wu[u] * (vvs_real)(u - R);
    for (v = 0; v < n; v++) {
        /* row sums over the disc's chord:
         * sum w g g^T and sum w g g^T u, then weighted by the row */
        vvs_real sxx = VVS_R(0.0), sxy = VVS_R(0.0), syy = VVS_R(0.0), uxx = VVS_R(0.0),
                 uxy = VVS_R(0.0), fv = (vvs_real)(v - R), dv = fv - qy, rem = lim - dv * dv, w;
        const int16_t (*p)[2] = g + (ptrdiff_t)v * n;
        vvs_real h, lo;
        int32_t u0, u1;
        if (rem < VVS_R(0.0))
            continue;
        /* the chord (u - R - qx)^2 <= rem, inside [0, n): truncation of
         * these positive reals is floor (|qx| <= hw < R) */
        h = vvs__sqrt(rem);
        lo = qx - h + (vvs_real)R;
        u0 = lo > VVS_R(0.0) ? (int32_t)lo : 0;
        u0 += (vvs_real)u0 < lo;
        u1 = (int32_t)(qx + h + (vvs_real)R);
        u1 = u1 < n - 1 ? u1 : n - 1;
        for (u = u0; u <= u1; u++) {
            int32_t gx = p[u][0], gy = p[u][1];
            vvs_real pxx = (vvs_real)(gx * gx), pxy = (vvs_real)(gx * gy), pyy = (vvs_real)(gy * gy);
            sxx += wu[u] * pxx;
            sxy += wu[u] * pxy;
            syy += wu[u] * pyy;
            uxx += wuu[u] * pxx;
            uxy += wuu[u] * pxy;
        }
        w = wv[v];
        a11 += w * sxx;
        a12 += w * sxy;
        a22 += w * syy;
        b1 += w * (uxx + fv * sxy);
        b2 += w * (uxy + fv * syy);
    }
    det2 = a11 * a22 - a12 * a12;
    if (!(det2 > VVS_R(1e-4) * (a11 + a22) * (a11 + a22)))
        return 0;
    *nx = (a22 * b1 - a12 * b2) / det2;
    *ny = (a11 * b2 - a12 * b1) / det2;
    return vvs__finite(*nx) && vvs__finite(*ny);
}

int vvs__refine_corner(const dm_view *m, int32_t hw, int32_t max_iter, vvs_real eps, vvs_real *x,
                       vvs_real *y)
{
    /* Scharr gradients of 8-bit pixels: |g| <= 16 * 255 fits int16, and
     * their products int32 (and a float's 24 bits exactly) */
    int16_t g[(2 * VVS__REFINE_MAX_WIN + 3) * (2 * VVS__REFINE_MAX_WIN + 3)][2];
    int32_t ix = (int32_t)dm_floor(*x + VVS_R(0.5)), iy = (int32_t)dm_floor(*y + VVS_R(0.5));
    int32_t R = hw + 1, it;
    vvs_real qx = *x - (vvs_real)ix, qy = *y - (vvs_real)iy;
    vvs_real c = dm_exp(VVS_R(-2.0) * (VVS_R(1.0) / (vvs_real)(hw * hw))); /* solve_once's inv */
    if (ix - R - 1 < 0 || iy - R - 1 < 0 || ix + R + 1 >= m->w || iy + R + 1 >= m->h)
        return 0;
    gradients(m, ix, iy, R, g);
    for (it = 0; it < max_iter; it++) {
        vvs_real nx, ny;
        int done;
        if (!solve_once((const int16_t(*)[2])g, R, hw, c, qx, qy, &nx, &ny))
            return 0;
        if (vvs__fabs(nx) > (vvs_real)hw || vvs__fabs(ny) > (vvs_real)hw)
            return 0;
        done = vvs__fabs(nx - qx) < eps && vvs__fabs(ny - qy) < eps;
        qx = nx;
        qy = ny;
        if (done)
            break;
    }
    *x = (vvs_real)ix + qx;
    *y = (vvs_real)iy + qy;
    return 1;
}
