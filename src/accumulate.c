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

/* Fast path of the pose-only solve for models whose pixel is
 * (u0 + px x, v0 + py y) + a term of the observation alone (PERSPECTIVE,
 * RADIAL): the interaction matrix rows are px L0 and py L1 (eq. 16-17)
 * with their zeros skipped, accumulated in registers. */
static vvs_err accumulate_pose_fast(const vvs_camera *cam, const vvs_pose *pose, const vvs_point *pts,
                                    int32_t n, vvs_real *A, vvs_real *gp, vvs__sums *sums)
{
    const vvs_real(*R)[3] = pose->R.m;
    const vvs_real px = cam->p[VVS_P_PX], py = cam->p[VVS_P_PY];
    const vvs_real u0 = cam->p[VVS_P_U0], v0 = cam->p[VVS_P_V0];
    const vvs_real kd = cam->model == VVS_MODEL_RADIAL ? cam->p[VVS_P_KD] : VVS_R(0.0);
    /* a_ij: upper triangle of A = sum px^2 L0 L0^T + py^2 L1 L1^T */
    vvs_real a00 = 0, a02 = 0, a03 = 0, a04 = 0, a05 = 0, a11 = 0, a12 = 0, a13 = 0, a14 = 0, a15 = 0;
    vvs_real a22 = 0, a23 = 0, a24 = 0, a25 = 0, a33 = 0, a34 = 0, a35 = 0, a44 = 0, a45 = 0, a55 = 0;
    vvs_real g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0, g5 = 0;
    vvs_real ssr = 0, sum_e = 0, max_e = 0;
    int32_t i;
    for (i = 0; i < n; i++) {
        const vvs_vec3 *X = &pts[i].obj;
        const vvs_vec2 *o = &pts[i].img;
        vvs_real Zc = R[2][0] * X->x + R[2][1] * X->y + R[2][2] * X->z + pose->t.z;
        vvs_real Xc, Yc, iz, x, y, e0, e1, en2, en;
        vvs_real j0z, j02, j03, j04, j05, j1z, j12, j13, j14, j15;
        if (!(Zc > VVS_R(0.0)))
            return VVS_ERR_BEHIND_CAMERA;
        Xc = R[0][0] * X->x + R[0][1] * X->y + R[0][2] * X->z + pose->t.x;
        Yc = R[1][0] * X->x + R[1][1] * X->y + R[1][2] * X->z + pose->t.y;
        iz = VVS_R(1.0) / Zc;
        x = Xc * iz;
        y = Yc * iz;
        e0 = u0 + px * x - o->x;
        e1 = v0 + py * y - o->y;
        if (kd != VVS_R(0.0)) {
            vvs_real du = o->x - u0, dv = o->y - v0, k = kd * (du * du + dv * dv);
            e0 += k * du;
            e1 += k * dv;
        }
        en2 = e0 * e0 + e1 * e1;
        ssr += en2;
        en = vvs__sqrt(en2);
        sum_e += en;
        max_e = en > max_e ? en : max_e;
        /* J row u: px [-iz 0 x iz  xy  -(1+x^2)  y]; row v: py [0 -iz y iz  1+y^2  -xy  -x] */
        j0z = -px * iz;
        j02 = px * x * iz;
        j03 = px * x * y;
        j04 = -px * (VVS_R(1.0) + x * x);
        j05 = px * y;
        j1z = -py * iz;
        j12 = py * y * iz;
        j13 = py * (VVS_R(1.0) + y * y);
        j14 = -py * x * y;
        j15 = -py * x;
        a00 += j0z * j0z;
        a02 += j0z * j02;
        a03 += j0z * j03;
        a04 += j0z * j04;
        a05 += j0z * j05;
        a11 += j1z * j1z;
        a12 += j1z * j12;
        a13 += j1z * j13;
        a14 += j1z * j14;
        a15 += j1z * j15;
        a22 += j02 * j02 + j12 * j12;
        a23 += j02 * j03 + j12 * j13;
        a24 += j02 * j04 + j12 * j14;
        a25 += j02 * j05 + j12 * j15;
        a33 += j03 * j03 + j13 * j13;
        a34 += j03 * j04 + j13 * j14;
        a35 += j03 * j05 + j13 * j15;
        a44 += j04 * j04 + j14 * j14;
        a45 += j04 * j05 + j14 * j15;
        a55 += j05 * j05 + j15 * j15;
        g0 += j0z * e0;
        g1 += j1z * e1;
        g2 += j02 * e0 + j12 * e1;
        g3 += j03 * e0 + j13 * e1;
        g4 += j04 * e0 + j14 * e1;
        g5 += j05 * e0 + j15 * e1;
    }
    if (!vvs__finite(ssr))
        return VVS_ERR_NONFINITE;
    A[0] = a00; A[1] = 0;   A[2] = a02;  A[3] = a03;  A[4] = a04;  A[5] = a05;
    A[6] = 0;   A[7] = a11; A[8] = a12;  A[9] = a13;  A[10] = a14; A[11] = a15;
    A[12] = a02; A[13] = a12; A[14] = a22; A[15] = a23; A[16] = a24; A[17] = a25;
    A[18] = a03; A[19] = a13; A[20] = a23; A[21] = a33; A[22] = a34; A[23] = a35;
    A[24] = a04; A[25] = a14; A[26] = a24; A[27] = a34; A[28] = a44; A[29] = a45;
    A[30] = a05; A[31] = a15; A[32] = a25; A[33] = a35; A[34] = a45; A[35] = a55;
    gp[0] = g0; gp[1] = g1; gp[2] = g2; gp[3] = g3; gp[4] = g4; gp[5] = g5;
    sums->ssr = ssr;
    sums->sum_e = sum_e;
    sums->max_e = max_e;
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
    if (full && nf == 0 && (cam->model == VVS_MODEL_PERSPECTIVE || cam->model == VVS_MODEL_RADIAL))
        return accumulate_pose_fast(cam, pose, pts, n, A, gp, sums);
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
    /* one pass: raw moments of the object points (3-D) and the pixels
     * (2-D), centred afterwards about the first point to keep the
     * cancellation small */
    vvs_real s[3] = {0, 0, 0}, S[6] = {0, 0, 0, 0, 0, 0}, m[2] = {0, 0}, M[3] = {0, 0, 0};
    vvs_real o[3], q[2], inv;
    int32_t i;
    if (!pts)
        return VVS_ERR_INVALID;
    if (n < 4)
        return VVS_ERR_TOO_FEW_POINTS;
    if (n > VVS_MAX_POINTS)
        return VVS_ERR_CAPACITY;
    o[0] = pts[0].obj.x;
    o[1] = pts[0].obj.y;
    o[2] = pts[0].obj.z;
    q[0] = pts[0].img.x;
    q[1] = pts[0].img.y;
    for (i = 0; i < n; i++) {
        const vvs_point *p = &pts[i];
        vvs_real dx = p->obj.x - o[0], dy = p->obj.y - o[1], dz = p->obj.z - o[2];
        vvs_real du = p->img.x - q[0], dv = p->img.y - q[1];
        s[0] += dx;
        s[1] += dy;
        s[2] += dz;
        S[0] += dx * dx;
        S[1] += dx * dy;
        S[2] += dx * dz;
        S[3] += dy * dy;
        S[4] += dy * dz;
        S[5] += dz * dz;
        m[0] += du;
        m[1] += dv;
        M[0] += du * du;
        M[1] += du * dv;
        M[2] += dv * dv;
    }
    /* NaN / Inf anywhere reaches the sums */
    if (!vvs__finite(S[0] + S[3] + S[5] + s[0] + s[1] + s[2]) || !vvs__finite(M[0] + M[2] + m[0] + m[1]))
        return VVS_ERR_NONFINITE;
    inv = VVS_R(1.0) / (vvs_real)n;
    {
        /* collinear (or coincident) object points fix no pose.  With the
         * scatter's invariants I1 = l1 + l2 + l3 and I2 = l1 l2 + l1 l3 +
         * l2 l3 (l1 >= l2 >= l3): l2 / (9 l1) <= I2 / I1^2 <= 3 l2 / l1,
         * so I2 / I1^2 measures l2 / l1 without an eigen-solver. */
        vvs_real cxx = S[0] - s[0] * s[0] * inv, cxy = S[1] - s[0] * s[1] * inv, cxz = S[2] - s[0] * s[2] * inv;
        vvs_real cyy = S[3] - s[1] * s[1] * inv, cyz = S[4] - s[1] * s[2] * inv, czz = S[5] - s[2] * s[2] * inv;
        vvs_real I1 = cxx + cyy + czz;
        vvs_real I2 = cxx * cyy - cxy * cxy + cxx * czz - cxz * cxz + cyy * czz - cyz * cyz;
        if (!(I1 > VVS_R(0.0)) || !(I2 > I1 * I1 * VVS__COLLINEAR_REL))
            return VVS_ERR_DEGENERATE;
    }
    {
        /* pixels on one line (the target seen edge-on): det / trace^2 of
         * the 2x2 scatter measures l2 / l1 the same way */
        vvs_real cuu = M[0] - m[0] * m[0] * inv, cuv = M[1] - m[0] * m[1] * inv, cvv = M[2] - m[1] * m[1] * inv;
        vvs_real tr = cuu + cvv, det = cuu * cvv - cuv * cuv;
        if (!(tr > VVS_R(0.0)) || !(det > tr * tr * VVS__COLLINEAR_REL))
            return VVS_ERR_DEGENERATE;
    }
    return VVS_OK;
}
