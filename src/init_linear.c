/* init_linear.c - initial pose with no guess: homography decomposition for
 * planar targets, DLT for non-planar ones (Hartley-normalised, solved by
 * the eigenvector of the accumulated normal matrix: no per-point storage),
 * and the second minimum of the planar ambiguity. */
#include <string.h>
#include "init.h"
#include "solver.h"
#include "linalg.h"
#include "vmath.h"
#include "camera_models.h"

#ifdef VVS_USE_FLOAT
#define PLANAR_REL 1e-5f /* smallest/largest variance of a planar target */
#else
#define PLANAR_REL 1e-7
#endif

vvs_err vvs__object_frame(const vvs_point *pts, int32_t n, vvs_mat3 *Q, vvs_vec3 *c, int32_t *planar)
{
    vvs_real S[9], w[3], V[9], m[3] = {VVS_R(0.0), VVS_R(0.0), VVS_R(0.0)};
    int32_t i, j, k;
    vvs_mat3 q;
    for (i = 0; i < n; i++) {
        m[0] += pts[i].obj.x;
        m[1] += pts[i].obj.y;
        m[2] += pts[i].obj.z;
    }
    for (k = 0; k < 3; k++)
        m[k] /= (vvs_real)n;
    memset(S, 0, sizeof S);
    for (i = 0; i < n; i++) {
        vvs_real d[3];
        d[0] = pts[i].obj.x - m[0];
        d[1] = pts[i].obj.y - m[1];
        d[2] = pts[i].obj.z - m[2];
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                S[j * 3 + k] += d[j] * d[k];
    }
    if (vvs__sym_eig(3, S, 3, w, V, 3) != VVS_OK)
        return VVS_ERR_NONFINITE;
    if (!(w[0] > VVS_R(0.0)) || !(w[1] > w[0] * VVS__COLLINEAR_REL))
        return VVS_ERR_DEGENERATE;
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            q.m[j][k] = V[k * 3 + j]; /* row j = eigenvector j */
    if (vvs__mat3_det(&q) < VVS_R(0.0))
        for (k = 0; k < 3; k++)
            q.m[2][k] = -q.m[2][k];
    *Q = q;
    c->x = m[0];
    c->y = m[1];
    c->z = m[2];
    *planar = w[2] <= w[0] * PLANAR_REL;
    return VVS_OK;
}

/* image point of a correspondence: undistorted normalised or raw pixel */
static vvs_err image_point(const vvs_camera *cam, const vvs_point *p, vvs_real *x, vvs_real *y)
{
    vvs_vec2 xn;
    *x = *y = VVS_R(0.0);
    if (!cam) {
        *x = p->img.x;
        *y = p->img.y;
        return VVS_OK;
    }
    if (vvs__undistort(cam, &p->img, &xn) != VVS_OK)
        return VVS_ERR_DEGENERATE;
    *x = xn.x;
    *y = xn.y;
    return VVS_OK;
}

static void plane_point(const vvs_point *p, const vvs_mat3 *Q, const vvs_vec3 *c, vvs_real *a, vvs_real *b)
{
    vvs_real dx = p->obj.x - c->x, dy = p->obj.y - c->y, dz = p->obj.z - c->z;
    *a = Q->m[0][0] * dx + Q->m[0][1] * dy + Q->m[0][2] * dz;
    *b = Q->m[1][0] * dx + Q->m[1][1] * dy + Q->m[1][2] * dz;
}

/* Hartley normalisation of image points: centroid and mean distance. */
static vvs_err image_norm(const vvs_point *pts, int32_t n, const vvs_camera *cam, vvs_real T[3])
{
    vvs_real mx = VVS_R(0.0), my = VVS_R(0.0), d = VVS_R(0.0), x, y;
    int32_t i;
    for (i = 0; i < n; i++) {
        if (image_point(cam, &pts[i], &x, &y) != VVS_OK)
            return VVS_ERR_DEGENERATE;
        mx += x;
        my += y;
    }
    mx /= (vvs_real)n;
    my /= (vvs_real)n;
    for (i = 0; i < n; i++) {
        (void)image_point(cam, &pts[i], &x, &y);
        d += vvs__sqrt(vvs__sq(x - mx) + vvs__sq(y - my));
    }
    d /= (vvs_real)n;
    if (!(d > VVS_R(0.0)) || !vvs__finite(d))
        return VVS_ERR_DEGENERATE;
    T[0] = mx;
    T[1] = my;
    T[2] = VVS_R(1.4142135623730951) / d; /* x' = s (x - m) */
    return VVS_OK;
}

vvs_err vvs__homography(const vvs_point *pts, int32_t n, const vvs_mat3 *Q, const vvs_vec3 *c,
                        const vvs_camera *cam, vvs_real H[3][3])
{
    vvs_real Ti[3], To[3], a9[81], h[9], ma = VVS_R(0.0), mb = VVS_R(0.0), d = VVS_R(0.0);
    vvs_real Hn[3][3], A[3][3], B[3][3];
    int32_t i, j, k;
    vvs_err e;
    if (n < 4)
        return VVS_ERR_TOO_FEW_POINTS;
    if ((e = image_norm(pts, n, cam, Ti)) != VVS_OK)
        return e;
    for (i = 0; i < n; i++) {
        vvs_real a, b;
        plane_point(&pts[i], Q, c, &a, &b);
        ma += a;
        mb += b;
    }
    ma /= (vvs_real)n;
    mb /= (vvs_real)n;
    for (i = 0; i < n; i++) {
        vvs_real a, b;
        plane_point(&pts[i], Q, c, &a, &b);
        d += vvs__sqrt(vvs__sq(a - ma) + vvs__sq(b - mb));
    }
    d /= (vvs_real)n;
    if (!(d > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    To[0] = ma;
    To[1] = mb;
    To[2] = VVS_R(1.4142135623730951) / d;
    memset(a9, 0, sizeof a9);
    memset(h, 0, sizeof h);
    for (i = 0; i < n; i++) {
        vvs_real a, b, x, y, r0[8], r1[8];
        plane_point(&pts[i], Q, c, &a, &b);
        (void)image_point(cam, &pts[i], &x, &y);
        a = (a - To[0]) * To[2];
        b = (b - To[1]) * To[2];
        x = (x - Ti[0]) * Ti[2];
        y = (y - Ti[1]) * Ti[2];
        r0[0] = a; r0[1] = b; r0[2] = VVS_R(1.0);
        r0[3] = r0[4] = r0[5] = VVS_R(0.0);
        r0[6] = -x * a; r0[7] = -x * b;
        r1[0] = r1[1] = r1[2] = VVS_R(0.0);
        r1[3] = a; r1[4] = b; r1[5] = VVS_R(1.0);
        r1[6] = -y * a; r1[7] = -y * b;
        for (j = 0; j < 8; j++) {
            for (k = j; k < 8; k++)
                a9[j * 8 + k] += r0[j] * r0[k] + r1[j] * r1[k];
            h[j] += r0[j] * x + r1[j] * y;
        }
    }
    /* h33 = 1: in normalised coordinates the plane's centroid maps near
     * the image centroid, so h33 dominates and the 8x8 solve is well posed
     * (cheaper than the 9x9 eigenvector, same minimum after VVS) */
    for (j = 0; j < 8; j++)
        for (k = 0; k < j; k++)
            a9[j * 8 + k] = a9[k * 8 + j];
    if (vvs__chol(8, a9, 8) != VVS_OK)
        return VVS_ERR_DEGENERATE;
    vvs__chol_solve(8, a9, 8, h);
    h[8] = VVS_R(1.0);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            Hn[j][k] = h[j * 3 + k];
    /* H = Ti^-1 Hn To */
    memset(A, 0, sizeof A);
    A[0][0] = A[1][1] = VVS_R(1.0) / Ti[2];
    A[0][2] = Ti[0];
    A[1][2] = Ti[1];
    A[2][2] = VVS_R(1.0);
    memset(B, 0, sizeof B);
    B[0][0] = B[1][1] = To[2];
    B[0][2] = -To[2] * To[0];
    B[1][2] = -To[2] * To[1];
    B[2][2] = VVS_R(1.0);
    {
        vvs_real t[3][3], nrm = VVS_R(0.0);
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                t[j][k] = A[j][0] * Hn[0][k] + A[j][1] * Hn[1][k] + A[j][2] * Hn[2][k];
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                H[j][k] = t[j][0] * B[0][k] + t[j][1] * B[1][k] + t[j][2] * B[2][k];
                nrm += H[j][k] * H[j][k];
            }
        nrm = vvs__sqrt(nrm);
        if (!(nrm > VVS_R(0.0)) || !vvs__finite(nrm))
            return VVS_ERR_DEGENERATE;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                H[j][k] /= nrm;
    }
    return VVS_OK;
}

vvs_err vvs__dlt(const vvs_point *pts, int32_t n, const vvs_camera *cam, vvs_real P[3][4])
{
    vvs_real Ti[3], m[3] = {VVS_R(0.0), VVS_R(0.0), VVS_R(0.0)}, s = VVS_R(0.0);
    vvs_real a12[144], p[12], Pn[3][4];
    int32_t i, j, k;
    vvs_err e;
    if (n < 6)
        return VVS_ERR_TOO_FEW_POINTS;
    if ((e = image_norm(pts, n, cam, Ti)) != VVS_OK)
        return e;
    for (i = 0; i < n; i++) {
        m[0] += pts[i].obj.x;
        m[1] += pts[i].obj.y;
        m[2] += pts[i].obj.z;
    }
    for (k = 0; k < 3; k++)
        m[k] /= (vvs_real)n;
    for (i = 0; i < n; i++)
        s += vvs__sqrt(vvs__sq(pts[i].obj.x - m[0]) + vvs__sq(pts[i].obj.y - m[1]) +
                       vvs__sq(pts[i].obj.z - m[2]));
    s /= (vvs_real)n;
    if (!(s > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    s = VVS_R(1.7320508075688772) / s;
    memset(a12, 0, sizeof a12);
    memset(p, 0, sizeof p);
    for (i = 0; i < n; i++) {
        vvs_real X = (pts[i].obj.x - m[0]) * s, Y = (pts[i].obj.y - m[1]) * s;
        vvs_real Z = (pts[i].obj.z - m[2]) * s, x, y, r0[11], r1[11];
        (void)image_point(cam, &pts[i], &x, &y);
        x = (x - Ti[0]) * Ti[2];
        y = (y - Ti[1]) * Ti[2];
        r0[0] = X; r0[1] = Y; r0[2] = Z; r0[3] = VVS_R(1.0);
        r0[4] = r0[5] = r0[6] = r0[7] = VVS_R(0.0);
        r0[8] = -x * X; r0[9] = -x * Y; r0[10] = -x * Z;
        r1[0] = r1[1] = r1[2] = r1[3] = VVS_R(0.0);
        r1[4] = X; r1[5] = Y; r1[6] = Z; r1[7] = VVS_R(1.0);
        r1[8] = -y * X; r1[9] = -y * Y; r1[10] = -y * Z;
        for (j = 0; j < 11; j++) {
            for (k = j; k < 11; k++)
                a12[j * 11 + k] += r0[j] * r0[k] + r1[j] * r1[k];
            p[j] += r0[j] * x + r1[j] * y;
        }
    }
    /* p34 = 1: the depth of the centroid, which is in front of the camera */
    for (j = 0; j < 11; j++)
        for (k = 0; k < j; k++)
            a12[j * 11 + k] = a12[k * 11 + j];
    if (vvs__chol(11, a12, 11) != VVS_OK)
        return VVS_ERR_DEGENERATE;
    vvs__chol_solve(11, a12, 11, p);
    p[11] = VVS_R(1.0);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 4; k++)
            Pn[j][k] = p[j * 4 + k];
    /* P = Ti^-1 Pn To, To = [s I, -s m; 0 1] */
    {
        vvs_real t[3][4], nrm = VVS_R(0.0);
        for (k = 0; k < 4; k++) {
            t[0][k] = Pn[0][k] / Ti[2] + Ti[0] * Pn[2][k];
            t[1][k] = Pn[1][k] / Ti[2] + Ti[1] * Pn[2][k];
            t[2][k] = Pn[2][k];
        }
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++)
                P[j][k] = t[j][k] * s;
            P[j][3] = t[j][3] - s * (t[j][0] * m[0] + t[j][1] * m[1] + t[j][2] * m[2]);
            for (k = 0; k < 4; k++)
                nrm += P[j][k] * P[j][k];
        }
        nrm = vvs__sqrt(nrm);
        if (!(nrm > VVS_R(0.0)) || !vvs__finite(nrm))
            return VVS_ERR_DEGENERATE;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 4; k++)
                P[j][k] /= nrm;
    }
    return VVS_OK;
}

/* Pose from a normalised-coordinate homography of the plane frame. */
static vvs_err pose_from_homography(vvs_real H[3][3], vvs_pose *pp)
{
    vvs_real n1, n2, s;
    vvs_mat3 M;
    int32_t j;
    n1 = vvs__sqrt(H[0][0] * H[0][0] + H[1][0] * H[1][0] + H[2][0] * H[2][0]);
    n2 = vvs__sqrt(H[0][1] * H[0][1] + H[1][1] * H[1][1] + H[2][1] * H[2][1]);
    if (!(n1 > VVS_R(0.0)) || !(n2 > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    s = VVS_R(2.0) / (n1 + n2);
    if (H[2][2] < VVS_R(0.0)) /* the plane origin must be in front: tz > 0 */
        s = -s;
    for (j = 0; j < 3; j++) {
        M.m[j][0] = H[j][0] * s;
        M.m[j][1] = H[j][1] * s;
    }
    M.m[0][2] = M.m[1][0] * M.m[2][1] - M.m[2][0] * M.m[1][1];
    M.m[1][2] = M.m[2][0] * M.m[0][1] - M.m[0][0] * M.m[2][1];
    M.m[2][2] = M.m[0][0] * M.m[1][1] - M.m[1][0] * M.m[0][1];
    if (vvs__mat3_nearest_rotation(&M, &pp->R) != VVS_OK)
        return VVS_ERR_DEGENERATE;
    pp->t.x = H[0][2] * s;
    pp->t.y = H[1][2] * s;
    pp->t.z = H[2][2] * s;
    return VVS_OK;
}

/* The other minimum of the planar ambiguity: the plane normal mirrored
 * about the line of sight to the target centre. */
static void flip_pose(const vvs_pose *pp, vvs_pose *alt)
{
    vvs_real nt = vvs__sqrt(pp->t.x * pp->t.x + pp->t.y * pp->t.y + pp->t.z * pp->t.z);
    vvs_real d[3], n[3], m[3], ax[3], c, sa;
    vvs_vec3 rv;
    vvs_mat3 Rr;
    int32_t j;
    *alt = *pp;
    if (!(nt > VVS_R(0.0)))
        return;
    d[0] = pp->t.x / nt;
    d[1] = pp->t.y / nt;
    d[2] = pp->t.z / nt;
    for (j = 0; j < 3; j++)
        n[j] = pp->R.m[j][2];
    c = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    for (j = 0; j < 3; j++)
        m[j] = VVS_R(2.0) * c * d[j] - n[j];
    ax[0] = n[1] * m[2] - n[2] * m[1];
    ax[1] = n[2] * m[0] - n[0] * m[2];
    ax[2] = n[0] * m[1] - n[1] * m[0];
    sa = vvs__sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    if (!(sa > VVS_R(1e-9)))
        return; /* fronto-parallel: the two minima coincide */
    c = n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
    {
        vvs_real ang = vvs__atan2(sa, c);
        rv.x = ax[0] / sa * ang;
        rv.y = ax[1] / sa * ang;
        rv.z = ax[2] / sa * ang;
    }
    vvs_rotvec_to_mat(&rv, &Rr);
    vvs__mat3_mul(&Rr, &pp->R, &alt->R);
}

/* cMo = cMp * pMo with pMo: q = Q (X - c) */
static void plane_to_object(const vvs_pose *cMp, const vvs_mat3 *Q, const vvs_vec3 *c, vvs_pose *cMo)
{
    vvs_pose pMo;
    pMo.R = *Q;
    pMo.t.x = -(Q->m[0][0] * c->x + Q->m[0][1] * c->y + Q->m[0][2] * c->z);
    pMo.t.y = -(Q->m[1][0] * c->x + Q->m[1][1] * c->y + Q->m[1][2] * c->z);
    pMo.t.z = -(Q->m[2][0] * c->x + Q->m[2][1] * c->y + Q->m[2][2] * c->z);
    vvs_pose_compose(cMp, &pMo, cMo);
}

static vvs_err pose_from_dlt(vvs_real P[3][4], vvs_pose *pose)
{
    vvs_mat3 M, R;
    vvs_real s, sign;
    int32_t j, k;
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            M.m[j][k] = P[j][k];
    /* P ~ lambda [R | t]: det(M) has the sign of lambda */
    sign = vvs__mat3_det(&M) < VVS_R(0.0) ? VVS_R(-1.0) : VVS_R(1.0);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            M.m[j][k] *= sign;
    if (vvs__mat3_nearest_rotation(&M, &R) != VVS_OK)
        return VVS_ERR_DEGENERATE;
    /* scale = mean singular value = trace(R^T M) / 3 */
    s = VVS_R(0.0);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            s += R.m[j][k] * M.m[j][k];
    s = sign * s / VVS_R(3.0);
    pose->R = R;
    pose->t.x = P[0][3] / s;
    pose->t.y = P[1][3] / s;
    pose->t.z = P[2][3] / s;
    return VVS_OK;
}

static int all_in_front(const vvs_pose *pose, const vvs_point *pts, int32_t n)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        vvs_vec3 Xc;
        vvs_pose_apply(pose, &pts[i].obj, &Xc);
        if (!(Xc.z > VVS_R(0.0)))
            return 0;
    }
    return 1;
}

vvs_err vvs_pose_init(const vvs_camera *cam, const vvs_point *pts, int32_t n, vvs_pose *pose,
                      vvs_pose *alt, int32_t *planar)
{
    vvs_mat3 Q;
    vvs_vec3 c;
    vvs_pose out, out2;
    int32_t pl;
    vvs_err e;
    if (!pose)
        return VVS_ERR_INVALID;
    if ((e = vvs_camera_check(cam)) != VVS_OK || (e = vvs__check_points(pts, n)) != VVS_OK)
        return e;
    if ((e = vvs__object_frame(pts, n, &Q, &c, &pl)) != VVS_OK)
        return e;
    if (pl) {
        vvs_real H[3][3];
        vvs_pose pp, pf;
        if ((e = vvs__homography(pts, n, &Q, &c, cam, H)) != VVS_OK)
            return e;
        if ((e = pose_from_homography(H, &pp)) != VVS_OK)
            return e;
        flip_pose(&pp, &pf);
        plane_to_object(&pp, &Q, &c, &out);
        plane_to_object(&pf, &Q, &c, &out2);
    } else {
        vvs_real P[3][4];
        if (n < 6)
            return VVS_ERR_TOO_FEW_POINTS;
        if ((e = vvs__dlt(pts, n, cam, P)) != VVS_OK)
            return e;
        if ((e = pose_from_dlt(P, &out)) != VVS_OK)
            return e;
        out2 = out;
    }
    if (!all_in_front(&out, pts, n))
        return VVS_ERR_BEHIND_CAMERA;
    *pose = out;
    if (alt)
        *alt = all_in_front(&out2, pts, n) ? out2 : out;
    if (planar)
        *planar = pl;
    return VVS_OK;
}
