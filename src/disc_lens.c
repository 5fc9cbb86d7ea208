/* disc_lens.c - the centroid of a disc's image under a lens model (BROWN,
 * RATIONAL, FISHEYE) to second order in the disc's size, and its exact
 * derivatives (vvs/disc.h).
 *
 * Theory.  These lenses distort normalised coordinates by
 *     d(x) = x k(u) + t(x),  u = x^2 + y^2,
 * k the radial factor (BROWN 1 + k1 u + k2 u^2 + k3 u^3; RATIONAL that
 * over 1 + k4 u + k5 u^2 + k6 u^3; FISHEYE a(u) P(u a(u)^2) with
 * a = atan(sqrt u) / sqrt u, vvs/camera.h) and t the tangential terms of
 * BROWN and RATIONAL.  x k(u) is the gradient of (1/2) int k du and t of
 * p1 (x^2 y + y^3) + p2 (x^3 + x y^2), so d's derivatives A = dd/dx,
 * B = d2d/dx2 and T = d3d/dx3 are symmetric in all their indices: an entry
 * depends only on how many of its indices are y, and is stored so (a[3],
 * b[4], t[5]; A_il = a[i + l], B_ikl = b[i + k + l]).  They need k and its
 * derivatives in u to third order, taken from k's truncated Taylor series
 * at u (products, quotients and polynomials of series).  The moments S
 * (S_ab = S[a + b]) are stored as A.  With P = diag(px, py),
 *     pix = (u0, v0) + P (d(x) + s),  s = A S g + (1/2) B:S,
 *     g_k = tr(A^-1 B_k) = d log det A / d x_k,
 * the centroid of vvs/disc.h (J = P A).  Along a change (dA, dB, dS),
 *     ds = dA S g + A dS g + A S dg + (1/2) (dB:S + B:dS),
 *     dg_k = tr(-A^-1 dA A^-1 B_k + A^-1 dB_k),
 * with (dA, dB) = (B_m, T_m) for x_m, (0, 0) for a moment, and for a
 * distortion coefficient c the derivatives of d d / d c: the jet of the
 * series of d k / d c (p1, p2: their tangential term alone).  The pose
 * rows chain d/dx with d xc / dV and d/dS with d S / dV. */
#include "disc_model.h"
#include "interaction.h"

#define NS 4           /* series terms: k and its derivatives to third order */
#define MAX_COEF 8     /* distortion coefficients (RATIONAL's) */

/* Derivatives of orders 1 to 3 of a distortion, symmetric storage. */
typedef struct jet {
    vvs_real a[3], b[4], t[5];
} jet;

/* out = x y, truncated Taylor series in u (out may be x or y) */
static void ser_mul(const vvs_real x[NS], const vvs_real y[NS], vvs_real out[NS])
{
    vvs_real r[NS];
    int32_t i, j;
    for (i = 0; i < NS; i++) {
        r[i] = VVS_R(0.0);
        for (j = 0; j <= i; j++)
            r[i] += x[j] * y[i - j];
    }
    for (i = 0; i < NS; i++)
        out[i] = r[i];
}

/* out = x / y (y[0] != 0; out may be x) */
static void ser_div(const vvs_real x[NS], const vvs_real y[NS], vvs_real out[NS])
{
    vvs_real r[NS], iy = VVS_R(1.0) / y[0];
    int32_t i, j;
    for (i = 0; i < NS; i++) {
        r[i] = x[i];
        for (j = 1; j <= i; j++)
            r[i] -= y[j] * r[i - j];
        r[i] *= iy;
    }
    for (i = 0; i < NS; i++)
        out[i] = r[i];
}

/* out = q[0] + q[1] s + ... + q[n - 1] s^(n - 1) of the series s */
static void ser_poly(const vvs_real *q, int32_t n, const vvs_real s[NS], vvs_real out[NS])
{
    int32_t i;
    out[0] = q[n - 1];
    out[1] = out[2] = out[3] = VVS_R(0.0);
    for (i = n - 2; i >= 0; i--) {
        ser_mul(out, s, out);
        out[0] += q[i];
    }
}

/* The index in dk of radial_series of BROWN's and RATIONAL's k1 k2 k3. */
static int32_t num_coef(int32_t j) { return j < 2 ? j : VVS_P_K3 - VVS_P_K1; }

/* k's series at u into k and, when dk is not NULL, for coefficient
 * VVS_P_K1 + i the series of d k / d p_i into dk[i] (zero for the
 * tangential p1, p2); returns the coefficients' count.  m is BROWN,
 * RATIONAL or FISHEYE. */
static int32_t radial_series(vvs_model m, const vvs_real *p, vvs_real u, vvs_real k[NS],
                             vvs_real (*dk)[NS])
{
    const vvs_real U[NS] = {u, VVS_R(1.0), VVS_R(0.0), VVS_R(0.0)};
    int32_t i, j, nc, rational;
    if (VVS__MODEL_BUILT(VVS_MODEL_FISHEYE) && m == VVS_MODEL_FISHEYE) {
        vvs_real A[NS], t[NS], q[5] = {VVS_R(1.0), p[VVS_P_FK1], p[VVS_P_FK2], p[VVS_P_FK3], p[VVS_P_FK4]};
        vvs__fisheye_atan_series(u, NS - 1, A);
        ser_mul(A, A, t);
        ser_mul(t, U, t); /* theta^2 = u a^2 */
        ser_poly(q, 5, t, k);
        ser_mul(k, A, k);
        if (dk) {
            ser_mul(A, t, dk[0]); /* d k / d k_i = a t^i */
            for (i = 1; i < 4; i++)
                ser_mul(dk[i - 1], t, dk[i]);
        }
        return 4;
    }
    rational = VVS__MODEL_BUILT(VVS_MODEL_RATIONAL) && m == VVS_MODEL_RATIONAL;
    nc = rational ? MAX_COEF : 5;
    {
        vvs_real num[4] = {VVS_R(1.0), p[VVS_P_K1], p[VVS_P_K2], p[VVS_P_K3]};
        ser_poly(num, 4, U, k);
    }
    if (dk) {
        for (i = 0; i < nc; i++)
            for (j = 0; j < NS; j++)
                dk[i][j] = VVS_R(0.0);
        for (j = 0; j < NS; j++) /* k1 k2 k3: u, u^2, u^3 */
            dk[num_coef(0)][j] = U[j];
        for (j = 1; j < 3; j++)
            ser_mul(dk[num_coef(j - 1)], U, dk[num_coef(j)]);
    }
    if (rational) {
        vvs_real dq[4] = {VVS_R(1.0), p[VVS_P_K4], p[VVS_P_K5], p[VVS_P_K6]}, den[NS];
        ser_poly(dq, 4, U, den);
        ser_div(k, den, k);
        for (j = 0; dk && j < 3; j++) { /* k1 k2 k3: u^j / den; k4 k5 k6: -k u^j / den */
            vvs_real *n = dk[num_coef(j)], *d = dk[VVS_P_K4 - VVS_P_K1 + j];
            ser_div(n, den, n);
            ser_mul(k, n, d);
            for (i = 0; i < NS; i++)
                d[i] = -d[i];
        }
    }
    return nc;
}

/* The jet at (x, y) of the map x k(u) with k's series ks, plus the
 * tangential terms p1, p2. */
static void lens_jet(const vvs_real ks[NS], vvs_real p1, vvs_real p2, vvs_real x, vvs_real y, jet *j)
{
    vvs_real r2 = x * x + y * y, xx = x * x, yy = y * y, xy = x * y;
    vvs_real k = ks[0], kp2 = VVS_R(2.0) * ks[1];                   /* 2 dk/du */
    vvs_real kpp4 = VVS_R(8.0) * ks[2], kppp8 = VVS_R(48.0) * ks[3]; /* 4 d2k/du2, 8 d3k/du3 */
    j->a[0] = k + kp2 * xx + VVS_R(6.0) * p2 * x + VVS_R(2.0) * p1 * y;
    j->a[1] = kp2 * xy + VVS_R(2.0) * (p1 * x + p2 * y);
    j->a[2] = k + kp2 * yy + VVS_R(6.0) * p1 * y + VVS_R(2.0) * p2 * x;
    j->b[0] = VVS_R(3.0) * kp2 * x + kpp4 * xx * x + VVS_R(6.0) * p2;
    j->b[1] = kp2 * y + kpp4 * xx * y + VVS_R(2.0) * p1;
    j->b[2] = kp2 * x + kpp4 * x * yy + VVS_R(2.0) * p2;
    j->b[3] = VVS_R(3.0) * kp2 * y + kpp4 * yy * y + VVS_R(6.0) * p1;
    j->t[0] = VVS_R(3.0) * kp2 + VVS_R(6.0) * kpp4 * xx + kppp8 * xx * xx;
    j->t[1] = VVS_R(3.0) * kpp4 * xy + kppp8 * xx * xy;
    j->t[2] = kp2 + kpp4 * r2 + kppp8 * xx * yy;
    j->t[3] = VVS_R(3.0) * kpp4 * xy + kppp8 * xy * yy;
    j->t[4] = VVS_R(3.0) * kp2 + VVS_R(6.0) * kpp4 * yy + kppp8 * yy * yy;
}

/* g_k = sum_il M_il b_{i k l}, M symmetric */
static void trace_b(const vvs_real M[3], const vvs_real b[4], vvs_real g[2])
{
    g[0] = M[0] * b[0] + VVS_R(2.0) * M[1] * b[1] + M[2] * b[2];
    g[1] = M[0] * b[1] + VVS_R(2.0) * M[1] * b[2] + M[2] * b[3];
}

/* out += A S g (A, S symmetric) */
static void add_asg(const vvs_real A[3], const vvs_real S[3], const vvs_real g[2], vvs_real out[2])
{
    vvs_real w0 = S[0] * g[0] + S[1] * g[1], w1 = S[1] * g[0] + S[2] * g[1];
    out[0] += A[0] * w0 + A[1] * w1;
    out[1] += A[1] * w0 + A[2] * w1;
}

/* out += (1/2) B:S */
static void add_bs(const vvs_real b[4], const vvs_real S[3], vvs_real out[2])
{
    int32_t i;
    for (i = 0; i < 2; i++)
        out[i] += VVS_R(0.5) * (b[i] * S[0] + VVS_R(2.0) * b[i + 1] * S[1] + b[i + 2] * S[2]);
}

/* The second-order terms at one point: the map's jet, A^-1, g, S. */
typedef struct shift {
    jet J;
    vvs_real Ai[3], g[2];
    const vvs_real *S;
} shift;

/* ds along (dA, dB, dS) (theory above; a NULL part is zero) */
static void shift_along(const shift *c, const vvs_real dA[3], const vvs_real dB[4], const vvs_real dS[3],
                        vvs_real ds[2])
{
    const vvs_real *Ai = c->Ai;
    vvs_real dg[2] = {VVS_R(0.0), VVS_R(0.0)};
    ds[0] = ds[1] = VVS_R(0.0);
    if (dA) {
        /* -A^-1 dA A^-1 */
        vvs_real m00 = dA[0] * Ai[0] + dA[1] * Ai[1], m01 = dA[0] * Ai[1] + dA[1] * Ai[2];
        vvs_real m10 = dA[1] * Ai[0] + dA[2] * Ai[1], m11 = dA[1] * Ai[1] + dA[2] * Ai[2];
        vvs_real dAi[3];
        dAi[0] = -(Ai[0] * m00 + Ai[1] * m10);
        dAi[1] = -(Ai[0] * m01 + Ai[1] * m11);
        dAi[2] = -(Ai[1] * m01 + Ai[2] * m11);
        trace_b(dAi, c->J.b, dg);
        add_asg(dA, c->S, c->g, ds);
    }
    if (dB) {
        vvs_real t[2];
        trace_b(Ai, dB, t);
        dg[0] += t[0];
        dg[1] += t[1];
        add_bs(dB, c->S, ds);
    }
    if (dS) {
        add_asg(c->J.a, dS, c->g, ds);
        add_bs(c->J.b, dS, ds);
    }
    add_asg(c->J.a, c->S, dg, ds);
}

/* jv = P [(A + ds/dx) L + ds/dS LS] */
static void pose_rows(const shift *c, const vvs__disc_img *im, const vvs_real *p, vvs_real jv[2][6])
{
    vvs_real LS[3][6], dx[2][2], dS[3][2];
    int32_t i, j, m;
    for (m = 0; m < 2; m++)
        shift_along(c, &c->J.b[m], &c->J.t[m], NULL, dx[m]);
    for (m = 0; m < 3; m++) {
        vvs_real e[3] = {VVS_R(0.0), VVS_R(0.0), VVS_R(0.0)};
        e[m] = VVS_R(1.0);
        shift_along(c, NULL, NULL, e, dS[m]);
    }
    vvs__disc_moment_rows(im, LS);
    for (i = 0; i < 2; i++)
        for (j = 0; j < 6; j++)
            jv[i][j] = p[VVS_P_PX + i] *
                       ((c->J.a[i] + dx[0][i]) * im->L[0][j] + (c->J.a[i + 1] + dx[1][i]) * im->L[1][j] +
                        dS[0][i] * LS[0][j] + dS[1][i] * LS[1][j] + dS[2][i] * LS[2][j]);
}

/* dp: the model's columns at xc plus the terms': for px, py the terms
 * themselves, for a distortion coefficient its jet's change of s (dk, nc:
 * radial_series's) */
static void param_cols(const shift *c, const vvs__disc_img *im, vvs_model m, const vvs_real *p,
                       const vvs_real s[2], const vvs_real (*dk)[NS], int32_t nc,
                       vvs_real dp[2][VVS_CAM_MAX_PARAMS])
{
    int32_t j;
    dp[0][VVS_P_PX] += s[0];
    dp[1][VVS_P_PY] += s[1];
    for (j = 0; j < nc; j++) {
        int32_t i = VVS_P_K1 + j, tang = m != VVS_MODEL_FISHEYE && (i == VVS_P_P1 || i == VVS_P_P2);
        vvs_real ds[2];
        jet tj;
        lens_jet(dk[j], tang && i == VVS_P_P1 ? VVS_R(1.0) : VVS_R(0.0),
                 tang && i == VVS_P_P2 ? VVS_R(1.0) : VVS_R(0.0), im->xc.x, im->xc.y, &tj);
        shift_along(c, tj.a, tj.b, NULL, ds);
        dp[0][i] += p[VVS_P_PX] * ds[0];
        dp[1][i] += p[VVS_P_PY] * ds[1];
    }
}

void vvs__disc_lens(const vvs_camera *cam, const vvs__disc_img *im, vvs_vec2 *pix, vvs_real dxn[2][2],
                    vvs_real jv[2][6], vvs_real dp[2][VVS_CAM_MAX_PARAMS])
{
    const vvs_real *p = cam->p;
    const int tang = cam->model != VVS_MODEL_FISHEYE;
    vvs_real k[NS], dk[MAX_COEF][NS], s[2] = {VVS_R(0.0), VVS_R(0.0)}, det;
    int32_t nc;
    shift c;
    vvs__project_model(cam, &im->xc, &im->xc, pix, dxn, dp); /* obs: read by RADIAL, WENG only */
    nc = radial_series(cam->model, p, im->xc.x * im->xc.x + im->xc.y * im->xc.y, k, dp ? dk : NULL);
    lens_jet(k, tang ? p[VVS_P_P1] : VVS_R(0.0), tang ? p[VVS_P_P2] : VVS_R(0.0), im->xc.x, im->xc.y,
             &c.J);
    det = c.J.a[0] * c.J.a[2] - c.J.a[1] * c.J.a[1];
    c.Ai[0] = c.J.a[2] / det;
    c.Ai[1] = -c.J.a[1] / det;
    c.Ai[2] = c.J.a[0] / det;
    trace_b(c.Ai, c.J.b, c.g);
    c.S = im->sig;
    add_asg(c.J.a, c.S, c.g, s);
    add_bs(c.J.b, c.S, s);
    pix->x += p[VVS_P_PX] * s[0];
    pix->y += p[VVS_P_PY] * s[1];
    if (jv)
        pose_rows(&c, im, p, jv);
    if (dp)
        param_cols(&c, im, cam->model, p, s, (const vvs_real(*)[NS])dk, nc, dp);
}
