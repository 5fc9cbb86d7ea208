/* se3.c - rotation vectors, exponential map, pose algebra. */
#include "vvs/se3.h"
#include "linalg.h"
#include "vmath.h"

void vvs_rotvec_to_mat(const vvs_vec3 *r, vvs_mat3 *R)
{
    vvs_real th2 = r->x * r->x + r->y * r->y + r->z * r->z;
    vvs_real a, b, c; /* R = c I + a [r]x + b r r^T  (Rodrigues, eq. 27) */
    if (th2 < VVS_EPS) {
        /* Taylor: sin t / t = 1 - t^2/6, (1 - cos t)/t^2 = 1/2 - t^2/24 */
        a = VVS_R(1.0) - th2 / VVS_R(6.0);
        b = VVS_R(0.5) - th2 / VVS_R(24.0);
        c = VVS_R(1.0) - th2 * VVS_R(0.5);
    } else {
        vvs_real th = vvs__sqrt(th2);
        a = vvs__sin(th) / th;
        c = vvs__cos(th);
        b = (VVS_R(1.0) - c) / th2;
    }
    R->m[0][0] = c + b * r->x * r->x;
    R->m[0][1] = b * r->x * r->y - a * r->z;
    R->m[0][2] = b * r->x * r->z + a * r->y;
    R->m[1][0] = b * r->y * r->x + a * r->z;
    R->m[1][1] = c + b * r->y * r->y;
    R->m[1][2] = b * r->y * r->z - a * r->x;
    R->m[2][0] = b * r->z * r->x - a * r->y;
    R->m[2][1] = b * r->z * r->y + a * r->x;
    R->m[2][2] = c + b * r->z * r->z;
}

vvs_err vvs_mat_to_rotvec(const vvs_mat3 *Rm, vvs_vec3 *r)
{
    const vvs_real(*m)[3] = Rm->m;
    vvs_real tr, c, s, th;
    vvs_real sx, sy, sz;
    int32_t i, j;
    /* orthonormality check: R^T R = I within 1e-3 (float tolerant); a NaN
     * or Inf anywhere reaches the diagonal of R^T R */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            vvs_real d = m[0][i] * m[0][j] + m[1][i] * m[1][j] + m[2][i] * m[2][j];
            if (!vvs__finite(d))
                return VVS_ERR_NONFINITE;
            if (vvs__fabs(d - (i == j ? VVS_R(1.0) : VVS_R(0.0))) > VVS_R(1e-3))
                return VVS_ERR_INVALID;
        }
    if (vvs__mat3_det(Rm) < VVS_R(0.0))
        return VVS_ERR_INVALID;
    tr = m[0][0] + m[1][1] + m[2][2];
    c = (tr - VVS_R(1.0)) * VVS_R(0.5);
    sx = m[2][1] - m[1][2];
    sy = m[0][2] - m[2][0];
    sz = m[1][0] - m[0][1];
    s = VVS_R(0.5) * vvs__sqrt(sx * sx + sy * sy + sz * sz); /* sin(theta) */
    th = vvs__atan2(s, c);
    if (c > VVS_R(-0.99)) {
        /* away from pi: r = theta / (2 sin theta) * vee(R - R^T) */
        vvs_real k = s < VVS_EPS ? VVS_R(0.5) + th * th / VVS_R(12.0) : VVS_R(0.5) * th / s;
        r->x = k * sx;
        r->y = k * sy;
        r->z = k * sz;
    } else {
        /* near pi: axis from the largest diagonal of (R + I)/2 = u u^T (approx) */
        vvs_real b = VVS_R(1.0) - c; /* 1 - cos theta */
        vvs_real ux, uy, uz, n;
        vvs_real dx = (m[0][0] - c) / b, dy = (m[1][1] - c) / b, dz = (m[2][2] - c) / b;
        if (dx >= dy && dx >= dz) {
            ux = vvs__sqrt(vvs__max(dx, VVS_R(0.0)));
            uy = (m[0][1] + m[1][0]) / (VVS_R(2.0) * b * ux);
            uz = (m[0][2] + m[2][0]) / (VVS_R(2.0) * b * ux);
        } else if (dy >= dz) {
            uy = vvs__sqrt(vvs__max(dy, VVS_R(0.0)));
            ux = (m[0][1] + m[1][0]) / (VVS_R(2.0) * b * uy);
            uz = (m[1][2] + m[2][1]) / (VVS_R(2.0) * b * uy);
        } else {
            uz = vvs__sqrt(vvs__max(dz, VVS_R(0.0)));
            ux = (m[0][2] + m[2][0]) / (VVS_R(2.0) * b * uz);
            uy = (m[1][2] + m[2][1]) / (VVS_R(2.0) * b * uz);
        }
        /* sign of the axis from the antisymmetric part */
        if (ux * sx + uy * sy + uz * sz < VVS_R(0.0)) {
            ux = -ux;
            uy = -uy;
            uz = -uz;
        }
        n = vvs__sqrt(ux * ux + uy * uy + uz * uz);
        r->x = th * ux / n;
        r->y = th * uy / n;
        r->z = th * uz / n;
    }
    return VVS_OK;
}

void vvs_pose_from_vec(const vvs_real v[6], vvs_pose *pose)
{
    vvs_vec3 r;
    r.x = v[3];
    r.y = v[4];
    r.z = v[5];
    vvs_rotvec_to_mat(&r, &pose->R);
    pose->t.x = v[0];
    pose->t.y = v[1];
    pose->t.z = v[2];
}

vvs_err vvs_pose_to_vec(const vvs_pose *pose, vvs_real v[6])
{
    vvs_vec3 r;
    vvs_err e = vvs_mat_to_rotvec(&pose->R, &r);
    if (e != VVS_OK)
        return e;
    if (!vvs__finite(pose->t.x) || !vvs__finite(pose->t.y) || !vvs__finite(pose->t.z))
        return VVS_ERR_NONFINITE;
    v[0] = pose->t.x;
    v[1] = pose->t.y;
    v[2] = pose->t.z;
    v[3] = r.x;
    v[4] = r.y;
    v[5] = r.z;
    return VVS_OK;
}

void vvs_pose_apply(const vvs_pose *pose, const vvs_vec3 *Xo, vvs_vec3 *Xc)
{
    vvs_real x = Xo->x, y = Xo->y, z = Xo->z;
    Xc->x = pose->R.m[0][0] * x + pose->R.m[0][1] * y + pose->R.m[0][2] * z + pose->t.x;
    Xc->y = pose->R.m[1][0] * x + pose->R.m[1][1] * y + pose->R.m[1][2] * z + pose->t.y;
    Xc->z = pose->R.m[2][0] * x + pose->R.m[2][1] * y + pose->R.m[2][2] * z + pose->t.z;
}

void vvs_pose_compose(const vvs_pose *a, const vvs_pose *b, vvs_pose *out)
{
    vvs_pose r;
    vvs__mat3_mul(&a->R, &b->R, &r.R);
    vvs_pose_apply(a, &b->t, &r.t);
    *out = r;
}

void vvs_pose_inverse(const vvs_pose *p, vvs_pose *out)
{
    vvs_pose r;
    vvs__mat3_transpose(&p->R, &r.R);
    r.t.x = -(r.R.m[0][0] * p->t.x + r.R.m[0][1] * p->t.y + r.R.m[0][2] * p->t.z);
    r.t.y = -(r.R.m[1][0] * p->t.x + r.R.m[1][1] * p->t.y + r.R.m[1][2] * p->t.z);
    r.t.z = -(r.R.m[2][0] * p->t.x + r.R.m[2][1] * p->t.y + r.R.m[2][2] * p->t.z);
    *out = r;
}

void vvs_pose_exp(const vvs_real V[6], vvs_pose *out)
{
    /* exp([v w]) = (exp([w]x), J(w) v), J = I + b [w]x + c [w]x^2,
     * b = (1 - cos t)/t^2, c = (t - sin t)/t^3 */
    vvs_vec3 w;
    vvs_real th2, b, c, wv[3];
    w.x = V[3];
    w.y = V[4];
    w.z = V[5];
    vvs_rotvec_to_mat(&w, &out->R);
    th2 = w.x * w.x + w.y * w.y + w.z * w.z;
    if (th2 < VVS_R(1e-4)) {
        b = VVS_R(0.5) - th2 / VVS_R(24.0);
        c = VVS_R(1.0) / VVS_R(6.0) - th2 / VVS_R(120.0);
    } else {
        vvs_real th = vvs__sqrt(th2);
        b = (VVS_R(1.0) - vvs__cos(th)) / th2;
        c = (th - vvs__sin(th)) / (th2 * th);
    }
    /* w x v and w x (w x v) */
    wv[0] = w.y * V[2] - w.z * V[1];
    wv[1] = w.z * V[0] - w.x * V[2];
    wv[2] = w.x * V[1] - w.y * V[0];
    out->t.x = V[0] + b * wv[0] + c * (w.y * wv[2] - w.z * wv[1]);
    out->t.y = V[1] + b * wv[1] + c * (w.z * wv[0] - w.x * wv[2]);
    out->t.z = V[2] + b * wv[2] + c * (w.x * wv[1] - w.y * wv[0]);
}

/* One Gram-Schmidt pass keeps R orthonormal after many small updates. */
static void orthonormalise(vvs_mat3 *R)
{
    vvs_real(*m)[3] = R->m;
    vvs_real n, d;
    int32_t j;
    n = vvs__sqrt(m[0][0] * m[0][0] + m[0][1] * m[0][1] + m[0][2] * m[0][2]);
    for (j = 0; j < 3; j++)
        m[0][j] /= n;
    d = m[0][0] * m[1][0] + m[0][1] * m[1][1] + m[0][2] * m[1][2];
    for (j = 0; j < 3; j++)
        m[1][j] -= d * m[0][j];
    n = vvs__sqrt(m[1][0] * m[1][0] + m[1][1] * m[1][1] + m[1][2] * m[1][2]);
    for (j = 0; j < 3; j++)
        m[1][j] /= n;
    m[2][0] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    m[2][1] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    m[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
}

void vvs_pose_move_camera(vvs_pose *cMo, const vvs_real V[6])
{
    vvs_pose ei;
    vvs_real mV[6];
    int32_t j;
    for (j = 0; j < 6; j++)
        mV[j] = -V[j]; /* exp(V)^-1 = exp(-V) */
    vvs_pose_exp(mV, &ei);
    vvs_pose_compose(&ei, cMo, cMo);
    orthonormalise(&cMo->R);
}

void vvs_pose_distance(const vvs_pose *a, const vvs_pose *b, vvs_real *angle, vvs_real *dist)
{
    if (angle) {
        /* |Ra - Rb|_F^2 = 4 (1 - cos angle) = 8 sin^2(angle / 2): accurate
         * for small angles, unlike acos of the trace */
        vvs_real s2 = VVS_R(0.0);
        int32_t i, j;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                s2 += vvs__sq(a->R.m[i][j] - b->R.m[i][j]);
        *angle = VVS_R(2.0) * vvs__asin(vvs__min(VVS_R(1.0), vvs__sqrt(s2 / VVS_R(8.0))));
    }
    if (dist)
        *dist = vvs__sqrt(vvs__sq(a->t.x - b->t.x) + vvs__sq(a->t.y - b->t.y) + vvs__sq(a->t.z - b->t.z));
}
