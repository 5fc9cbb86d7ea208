/* disc.c - the disc feature: the exact perspective image of a disc (a
 * conic), its centroid's interaction matrix, and its image under any camera
 * model (vvs/disc.h's theory). */
#include <string.h>
#include "vvs/disc.h"
#include "disc_model.h"
#include "interaction.h"
#include "vmath.h"

/* g x a into out (3-vectors) */
static void cross3(const vvs_real g[3], const vvs_real a[3], vvs_real out[3])
{
    out[0] = g[1] * a[2] - g[2] * a[1];
    out[1] = g[2] * a[0] - g[0] * a[2];
    out[2] = g[0] * a[1] - g[1] * a[0];
}

/* Row of d f / d V of a function f of C and n with gradients gC and gn:
 * dC = -v + C x w and dn = n x w give -gC and gC x C + gn x n. */
static void twist_row(const vvs_real gC[3], const vvs_real gn[3], const vvs_real C[3], const vvs_real n[3],
                      vvs_real L[6])
{
    vvs_real wC[3], wn[3];
    int32_t j;
    cross3(gC, C, wC);
    cross3(gn, n, wn);
    for (j = 0; j < 3; j++) {
        L[j] = -gC[j];
        L[3 + j] = wC[j] + wn[j];
    }
}

/* Row of d xc_k / d V for the centroid coordinate k (0: x, 1: y) of value
 * ck: g_C = (dN_k/dC - ck dD/dC) / D, g_n = r^2 (dN_k/dn - ck dD/dn) / D. */
static void centre_row(int32_t k, vvs_real ck, const vvs__disc_img *im, vvs_real L[6])
{
    const vvs_real *C = im->C, *n = im->n;
    vvs_real gC[3], gn[3], r2 = im->r2;
    int32_t j;
    gC[0] = k == 0 ? C[2] : VVS_R(0.0);
    gC[1] = k == 1 ? C[2] : VVS_R(0.0);
    gC[2] = C[k] - VVS_R(2.0) * ck * C[2];
    gn[0] = k == 0 ? r2 * n[2] : VVS_R(0.0);
    gn[1] = k == 1 ? r2 * n[2] : VVS_R(0.0);
    gn[2] = r2 * (n[k] - VVS_R(2.0) * ck * n[2]);
    for (j = 0; j < 3; j++) {
        gC[j] *= im->iD;
        gn[j] *= im->iD;
    }
    twist_row(gC, gn, C, n, L);
}

vvs_err vvs__disc_image(const vvs_pose *pose, const vvs_disc *d, int rows, vvs__disc_img *im)
{
    const vvs_real(*R)[3] = pose->R.m;
    const vvs_vec3 *X = &d->obj;
    vvs_real C[3], n[3], r2 = d->radius * d->radius, D, iD, cx, cy;
    vvs_real q, h, g, s, s2;
    int32_t i;
    for (i = 0; i < 3; i++) {
        C[i] = R[i][0] * X->x + R[i][1] * X->y + R[i][2] * X->z;
        n[i] = R[i][2];
    }
    C[0] += pose->t.x;
    C[1] += pose->t.y;
    C[2] += pose->t.z;
    D = C[2] * C[2] - r2 * (VVS_R(1.0) - n[2] * n[2]);
    if (!vvs__finite(D) || !vvs__finite(C[0] + C[1]))
        return VVS_ERR_NONFINITE;
    if (!(C[2] > VVS_R(0.0)) || !(D > VVS_R(0.0)))
        return VVS_ERR_BEHIND_CAMERA;
    iD = VVS_R(1.0) / D;
    memcpy(im->C, C, sizeof C);
    memcpy(im->n, n, sizeof n);
    im->r2 = r2;
    im->iD = iD;
    cx = (C[0] * C[2] + r2 * n[0] * n[2]) * iD;
    cy = (C[1] * C[2] + r2 * n[1] * n[2]) * iD;
    im->xc.x = cx;
    im->xc.y = cy;
    /* M^-1 / 4 with c c^T - C C^T / D expanded, so nothing of order |c|^2
     * cancels: M^-1 = r^2 [(I - n n^T) / D + ((1 - n_z^2) C C^T + n_z C_z
     * (C n^T + n C^T) + r^2 n_z^2 n n^T) / D^2] (x, y blocks) */
    q = VVS_R(1.0) - n[2] * n[2];
    h = n[2] * C[2];
    g = r2 * n[2] * n[2];
    s = VVS_R(0.25) * r2 * iD;
    s2 = s * iD;
    im->sig[0] = s * (VVS_R(1.0) - n[0] * n[0]) +
                 s2 * (q * C[0] * C[0] + VVS_R(2.0) * h * C[0] * n[0] + g * n[0] * n[0]);
    im->sig[1] = -s * n[0] * n[1] +
                 s2 * (q * C[0] * C[1] + h * (C[0] * n[1] + n[0] * C[1]) + g * n[0] * n[1]);
    im->sig[2] = s * (VVS_R(1.0) - n[1] * n[1]) +
                 s2 * (q * C[1] * C[1] + VVS_R(2.0) * h * C[1] * n[1] + g * n[1] * n[1]);
    if (rows) {
        centre_row(0, cx, im, im->L[0]);
        centre_row(1, cy, im, im->L[1]);
    }
    return VVS_OK;
}

/* sig_ab = (r^2 / 4) (E_ab / D + P_ab / D^2), E = I - n n^T, P the bracket
 * above (a, b in x, y; m = 0, 1, 2 for xx, xy, yy): its gradients in C and
 * n through E, P and D = C_z^2 - r^2 (1 - n_z^2). */
void vvs__disc_moment_rows(const vvs__disc_img *im, vvs_real LS[3][6])
{
    const vvs_real *C = im->C, *n = im->n;
    vvs_real r2 = im->r2, iD = im->iD, iD2 = iD * iD, nz = n[2], k = VVS_R(0.25) * r2;
    vvs_real q = VVS_R(1.0) - nz * nz, h = nz * C[2], g = r2 * nz * nz;
    int32_t m, c;
    for (m = 0; m < 3; m++) {
        int32_t a = m == 2, b = m >= 1;
        vvs_real E = (a == b ? VVS_R(1.0) : VVS_R(0.0)) - n[a] * n[b];
        vvs_real cn = C[a] * n[b] + n[a] * C[b], P = q * C[a] * C[b] + h * cn + g * n[a] * n[b];
        vvs_real gC[3], gn[3];
        for (c = 0; c < 3; c++) {
            vvs_real dac = a == c ? VVS_R(1.0) : VVS_R(0.0), dbc = b == c ? VVS_R(1.0) : VVS_R(0.0);
            vvs_real z = c == 2 ? VVS_R(1.0) : VVS_R(0.0);
            vvs_real dn = dac * n[b] + n[a] * dbc, dC = dac * C[b] + C[a] * dbc;
            vvs_real dPC = q * dC + h * dn + z * nz * cn;
            vvs_real dPn = z * (C[2] * cn - VVS_R(2.0) * nz * (C[a] * C[b] - r2 * n[a] * n[b])) + h * dC + g * dn;
            vvs_real dDC = z * VVS_R(2.0) * C[2], dDn = z * VVS_R(2.0) * r2 * nz;
            gC[c] = k * iD2 * (dPC - E * dDC - VVS_R(2.0) * P * dDC * iD);
            gn[c] = k * (-dn * iD + iD2 * (dPn - E * dDn - VVS_R(2.0) * P * dDn * iD));
        }
        twist_row(gC, gn, C, n, LS[m]);
    }
}

/* The radial models put their distortion d on the observed pixel: the
 * ideal pixel is g(obs) = obs - d(obs), so the observed image moves by
 * G^-1 per ideal pixel, G = dg / dobs, which is d pix / d (u0, v0) (the
 * columns U0, V0 of q).  dxn (the ideal pixel's d / d xn) becomes G^-1 dxn,
 * the map of the moments. */
static void observed_map(vvs_real q[2][VVS_CAM_MAX_PARAMS], vvs_real dxn[2][2])
{
    vvs_real g00 = q[0][VVS_P_U0], g01 = q[0][VVS_P_V0], g10 = q[1][VVS_P_U0], g11 = q[1][VVS_P_V0];
    vvs_real idet = VVS_R(1.0) / (g00 * g11 - g01 * g10), m[2][2];
    int32_t j;
    for (j = 0; j < 2; j++) {
        m[0][j] = idet * (g11 * dxn[0][j] - g01 * dxn[1][j]);
        m[1][j] = idet * (g00 * dxn[1][j] - g10 * dxn[0][j]);
    }
    for (j = 0; j < 2; j++) {
        dxn[0][j] = m[0][j];
        dxn[1][j] = m[1][j];
    }
}

void vvs__disc_pixel(const vvs_camera *cam, const vvs__disc_img *im, const vvs_vec2 *obs, vvs_vec2 *pix,
                     vvs_real dxn[2][2], vvs_real jv[2][6], vvs_real dp[2][VVS_CAM_MAX_PARAMS])
{
    /* a model left out never gets here (vvs_camera_check refused it), and
     * the guard drops the lens kernel from a build with none of its models */
    if ((VVS__MODEL_BUILT(VVS_MODEL_BROWN) || VVS__MODEL_BUILT(VVS_MODEL_RATIONAL) ||
         VVS__MODEL_BUILT(VVS_MODEL_FISHEYE)) &&
        (cam->model == VVS_MODEL_BROWN || cam->model == VVS_MODEL_RATIONAL || cam->model == VVS_MODEL_FISHEYE)) {
        vvs__disc_lens(cam, im, pix, dxn, jv, dp);
        return;
    }
    {
        const int on_obs = cam->model == VVS_MODEL_RADIAL || cam->model == VVS_MODEL_WENG;
        vvs_real lp[2][VVS_CAM_MAX_PARAMS], (*q)[VVS_CAM_MAX_PARAMS] = dp ? dp : (on_obs ? lp : NULL);
        vvs__project_model(cam, &im->xc, obs, pix, dxn, q);
        if (jv) {
            int32_t i, j;
            for (i = 0; i < 2; i++)
                for (j = 0; j < 6; j++)
                    jv[i][j] = dxn[i][0] * im->L[0][j] + dxn[i][1] * im->L[1][j];
        }
        if (on_obs && q)
            observed_map(q, dxn);
    }
}

static int disc_ok(const vvs_disc *d)
{
    return vvs__finite(d->obj.x) && vvs__finite(d->obj.y) && vvs__finite(d->obj.z) &&
           vvs__finite(d->img.x) && vvs__finite(d->img.y) && vvs__finite(d->radius);
}

vvs_err vvs_disc_project(const vvs_camera *cam, const vvs_pose *cMo, const vvs_disc *d,
                         vvs_ellipse *el, vvs_real H[2][6 + VVS_CAM_MAX_PARAMS])
{
    vvs__disc_img im;
    vvs_vec2 pix;
    vvs_real dxn[2][2], jv[2][6], dp[2][VVS_CAM_MAX_PARAMS], Js[2][2];
    const vvs_real *sig = im.sig;
    int32_t i;
    vvs_err e;
    if (!cMo || !d || !el)
        return VVS_ERR_INVALID;
    if ((e = vvs_camera_check(cam)) != VVS_OK)
        return e;
    if (!disc_ok(d))
        return VVS_ERR_NONFINITE;
    if (!(d->radius > VVS_R(0.0)))
        return VVS_ERR_INVALID;
    if ((e = vvs__disc_image(cMo, d, H != NULL, &im)) != VVS_OK)
        return e;
    vvs__disc_pixel(cam, &im, &d->img, &pix, dxn, H ? jv : NULL, H ? dp : NULL);
    if (!vvs__finite(pix.x) || !vvs__finite(pix.y))
        return VVS_ERR_NONFINITE;
    /* Sigma_pix = J Sigma J^T */
    for (i = 0; i < 2; i++) {
        Js[i][0] = dxn[i][0] * sig[0] + dxn[i][1] * sig[1];
        Js[i][1] = dxn[i][0] * sig[1] + dxn[i][1] * sig[2];
    }
    el->c = pix;
    el->mu[0] = Js[0][0] * dxn[0][0] + Js[0][1] * dxn[0][1];
    el->mu[1] = Js[0][0] * dxn[1][0] + Js[0][1] * dxn[1][1];
    el->mu[2] = Js[1][0] * dxn[1][0] + Js[1][1] * dxn[1][1];
    if (H) {
        int32_t np = vvs_model_nparams(cam->model), j;
        for (i = 0; i < 2; i++) {
            for (j = 0; j < 6; j++)
                H[i][j] = jv[i][j];
            for (j = 0; j < VVS_CAM_MAX_PARAMS; j++)
                H[i][6 + j] = j < np ? dp[i][j] : VVS_R(0.0);
        }
    }
    return VVS_OK;
}
