/* accumulate.c - the interaction matrix of a view's points (eq. 14-18),
 * folded straight into the normal equations: nothing is stored per point. */
#include <string.h>
#include "solver.h"
#include "camera_models.h"
#include "vmath.h"
#include "linalg.h"

vvs_err vvs__fmap_build(const vvs_camera *cam, uint32_t fix, int32_t tie_aspect, vvs__fmap *fm)
{
    int32_t np = vvs_model_nparams(cam->model), i;
    if (np == 0 || (np < 32 && (fix >> np) != 0u))
        return VVS_ERR_INVALID;
    memset(fm, 0, sizeof *fm);
    fm->tied = tie_aspect && !(fix & (1u << VVS_P_PX));
    fm->ratio = cam->p[VVS_P_PY] / cam->p[VVS_P_PX];
    for (i = 0; i < np; i++) {
        if (fix & (1u << i))
            continue;
        if (i == VVS_P_PY && (fm->tied || (tie_aspect && (fix & (1u << VVS_P_PX)))))
            continue; /* py follows px (or stays fixed with it) */
        fm->idx[fm->nf++] = i;
    }
    return VVS_OK;
}

vvs_err vvs__accumulate(const vvs_camera *cam, const vvs__fmap *fm, const vvs_pose *pose,
                        const vvs_point *pts, int32_t n, vvs_real *A, vvs_real *B, vvs_real *gp,
                        vvs_real *C, vvs_real *gi, vvs__sums *sums)
{
    const int32_t nf = fm->nf;
    const int full = A != NULL;
    const vvs_real(*R)[3] = pose->R.m;
    vvs_real a[21], g[6]; /* upper triangle of A, row by row */
    vvs_real ssr = VVS_R(0.0), sum_e = VVS_R(0.0), max_e = VVS_R(0.0);
    int32_t i, j, k, m;
    memset(a, 0, sizeof a);
    memset(g, 0, sizeof g);
    if (full && nf > 0)
        memset(B, 0, (size_t)(6 * nf) * sizeof *B);
    for (i = 0; i < n; i++) {
        const vvs_vec3 *X = &pts[i].obj;
        const vvs_vec2 *obs = &pts[i].img;
        vvs_real Xc = R[0][0] * X->x + R[0][1] * X->y + R[0][2] * X->z + pose->t.x;
        vvs_real Yc = R[1][0] * X->x + R[1][1] * X->y + R[1][2] * X->z + pose->t.y;
        vvs_real Zc = R[2][0] * X->x + R[2][1] * X->y + R[2][2] * X->z + pose->t.z;
        vvs_real iz, x, y, e0, e1, en2;
        vvs_vec2 xn, pix;
        vvs_real dxn[2][2], dp[2][VVS_CAM_MAX_PARAMS];
        if (!(Zc > VVS_R(0.0)))
            return VVS_ERR_BEHIND_CAMERA;
        iz = VVS_R(1.0) / Zc;
        x = Xc * iz;
        y = Yc * iz;
        xn.x = x;
        xn.y = y;
        switch (cam->model) {
        case VVS_MODEL_RADIAL:
        case VVS_MODEL_WENG:
            vvs__radial_project(cam->model, cam->p, &xn, obs, &pix, dxn, nf ? dp : NULL);
            break;
        case VVS_MODEL_BROWN:
            vvs__brown_project(cam->p, &xn, &pix, dxn, nf ? dp : NULL);
            break;
        default:
            vvs__persp_project(cam->p, &xn, &pix, dxn, nf ? dp : NULL);
            break;
        }
        e0 = pix.x - obs->x; /* eq. 2: e = p - p_d */
        e1 = pix.y - obs->y;
        en2 = e0 * e0 + e1 * e1;
        if (!vvs__finite(en2))
            return VVS_ERR_NONFINITE;
        ssr += en2;
        {
            vvs_real en = vvs__sqrt(en2);
            sum_e += en;
            if (en > max_e)
                max_e = en;
        }
        if (!full)
            continue;
        {
            /* L_p (eq. 17) and J = d pix / d xn * L_p (eq. 16) */
            vvs_real L0[6], L1[6], j0[6], j1[6], k0[VVS_CAM_MAX_PARAMS], k1[VVS_CAM_MAX_PARAMS];
            L0[0] = -iz;
            L0[1] = VVS_R(0.0);
            L0[2] = x * iz;
            L0[3] = x * y;
            L0[4] = -(VVS_R(1.0) + x * x);
            L0[5] = y;
            L1[0] = VVS_R(0.0);
            L1[1] = -iz;
            L1[2] = y * iz;
            L1[3] = VVS_R(1.0) + y * y;
            L1[4] = -L0[3];
            L1[5] = -x;
            if (dxn[0][1] == VVS_R(0.0) && dxn[1][0] == VVS_R(0.0)) {
                for (j = 0; j < 6; j++) {
                    j0[j] = dxn[0][0] * L0[j];
                    j1[j] = dxn[1][1] * L1[j];
                }
            } else {
                for (j = 0; j < 6; j++) {
                    j0[j] = dxn[0][0] * L0[j] + dxn[0][1] * L1[j];
                    j1[j] = dxn[1][0] * L0[j] + dxn[1][1] * L1[j];
                }
            }
            for (j = 0, m = 0; j < 6; j++) {
                for (k = j; k < 6; k++)
                    a[m++] += j0[j] * j0[k] + j1[j] * j1[k];
                g[j] += j0[j] * e0 + j1[j] * e1;
            }
            if (nf == 0)
                continue;
            for (k = 0; k < nf; k++) {
                int32_t c = fm->idx[k];
                k0[k] = dp[0][c];
                k1[k] = dp[1][c];
                if (c == VVS_P_PX && fm->tied) {
                    k0[k] += fm->ratio * dp[0][VVS_P_PY];
                    k1[k] += fm->ratio * dp[1][VVS_P_PY];
                }
            }
            for (j = 0; j < 6; j++)
                for (k = 0; k < nf; k++)
                    B[j * nf + k] += j0[j] * k0[k] + j1[j] * k1[k];
            for (j = 0; j < nf; j++) {
                for (k = j; k < nf; k++)
                    C[j * nf + k] += k0[j] * k0[k] + k1[j] * k1[k];
                gi[j] += k0[j] * e0 + k1[j] * e1;
            }
        }
    }
    if (full) {
        for (j = 0, m = 0; j < 6; j++)
            for (k = j; k < 6; k++, m++)
                A[j * 6 + k] = A[k * 6 + j] = a[m];
        memcpy(gp, g, sizeof g);
    }
    sums->ssr = ssr;
    sums->sum_e = sum_e;
    sums->max_e = max_e;
    return VVS_OK;
}

vvs_err vvs__check_points(const vvs_point *pts, int32_t n)
{
    vvs_real c[3] = {VVS_R(0.0), VVS_R(0.0), VVS_R(0.0)}, S[9], w[3];
    int32_t i, j, k;
    if (!pts)
        return VVS_ERR_INVALID;
    if (n < 4)
        return VVS_ERR_TOO_FEW_POINTS;
    if (n > VVS_MAX_POINTS)
        return VVS_ERR_CAPACITY;
    for (i = 0; i < n; i++) {
        const vvs_point *p = &pts[i];
        if (!vvs__finite(p->obj.x) || !vvs__finite(p->obj.y) || !vvs__finite(p->obj.z) ||
            !vvs__finite(p->img.x) || !vvs__finite(p->img.y))
            return VVS_ERR_NONFINITE;
        c[0] += p->obj.x;
        c[1] += p->obj.y;
        c[2] += p->obj.z;
    }
    for (k = 0; k < 3; k++)
        c[k] /= (vvs_real)n;
    memset(S, 0, sizeof S);
    for (i = 0; i < n; i++) {
        vvs_real d[3];
        d[0] = pts[i].obj.x - c[0];
        d[1] = pts[i].obj.y - c[1];
        d[2] = pts[i].obj.z - c[2];
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                S[j * 3 + k] += d[j] * d[k];
    }
    if (vvs__sym_eig(3, S, 3, w, NULL, 0) != VVS_OK)
        return VVS_ERR_NONFINITE;
    /* collinear (or coincident) object points: the pose is not determined */
    if (!(w[0] > VVS_R(0.0)) || !(w[1] > w[0] * VVS__COLLINEAR_REL))
        return VVS_ERR_DEGENERATE;
    {
        /* image points on one line (the target seen edge-on): same test on
         * the 2x2 scatter of the pixels */
        vvs_real mu = VVS_R(0.0), mv = VVS_R(0.0), suu = VVS_R(0.0), svv = VVS_R(0.0), suv = VVS_R(0.0);
        vvs_real tr, det, disc, l1, l2;
        for (i = 0; i < n; i++) {
            mu += pts[i].img.x;
            mv += pts[i].img.y;
        }
        mu /= (vvs_real)n;
        mv /= (vvs_real)n;
        for (i = 0; i < n; i++) {
            vvs_real du = pts[i].img.x - mu, dv = pts[i].img.y - mv;
            suu += du * du;
            svv += dv * dv;
            suv += du * dv;
        }
        tr = suu + svv;
        det = suu * svv - suv * suv;
        disc = vvs__sqrt(vvs__max(tr * tr * VVS_R(0.25) - det, VVS_R(0.0)));
        l1 = tr * VVS_R(0.5) + disc;
        l2 = det / (l1 > VVS_R(0.0) ? l1 : VVS_R(1.0));
        if (!(l1 > VVS_R(0.0)) || !(l2 > l1 * VVS__COLLINEAR_REL))
            return VVS_ERR_DEGENERATE;
    }
    return VVS_OK;
}
