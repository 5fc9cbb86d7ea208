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
    vvs_real S[9], w[3], V[9], m[3] = {VVS_R(0.0), VVS_R(0.0), VVS_R(0.0)}, sc = VVS_R(0.0);
    int32_t i, j, k;
    vvs_mat3 q;
    for (i = 0; i < n; i++) {
        m[0] += pts[i].obj.x;
        m[1] += pts[i].obj.y;
        m[2] += pts[i].obj.z;
    }
    for (k = 0; k < 3; k++)
        m[k] /= (vvs_real)n;
    /* the scatter of the points scaled by their largest offset: its
     * squares neither overflow nor underflow (1e15 m or 1e-15 m in float) */
    for (i = 0; i < n; i++) {
        sc = vvs__max(sc, vvs__fabs(pts[i].obj.x - m[0]));
        sc = vvs__max(sc, vvs__fabs(pts[i].obj.y - m[1]));
        sc = vvs__max(sc, vvs__fabs(pts[i].obj.z - m[2]));
    }
    if (!vvs__finite(sc) || !vvs__finite(m[0] + m[1] + m[2]))
        return VVS_ERR_NONFINITE;
    if (!(sc > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    sc = VVS_R(1.0) / sc;
    memset(S, 0, sizeof S);
    for (i = 0; i < n; i++) {
        vvs_real d[3];
        d[0] = (pts[i].obj.x - m[0]) * sc;
        d[1] = (pts[i].obj.y - m[1]) * sc;
        d[2] = (pts[i].obj.z - m[2]) * sc;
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
    /* c is NULL only with Q NULL (vvs__dlt), when normalisations() does not
     * call this: cppcheck's whole-program pass does not pair them */
    /* cppcheck-suppress ctunullpointer */
    vvs_real dx = p->obj.x - c->x, dy = p->obj.y - c->y, dz = p->obj.z - c->z;
    *a = Q->m[0][0] * dx + Q->m[0][1] * dy + Q->m[0][2] * dz;
    *b = Q->m[1][0] * dx + Q->m[1][1] * dy + Q->m[1][2] * dz;
}

/* Hartley-style normalisation x' = s (x - m), from first and second
 * moments (RMS distance sqrt(2) instead of the mean distance: one pass). */
static vvs_err norm_from_moments(vvs_real n, vvs_real sx, vvs_real sy, vvs_real sxx, vvs_real syy,
                                 vvs_real T[3])
{
    vvs_real mx = sx / n, my = sy / n;
    vvs_real var = (sxx - sx * mx + syy - sy * my) / n;
    if (!(var > VVS_R(0.0)) || !vvs__finite(var))
        return VVS_ERR_DEGENERATE;
    T[0] = mx;
    T[1] = my;
    T[2] = VVS_R(1.4142135623730951) / vvs__sqrt(var);
    return VVS_OK;
}

/* First pass: normalisation of the image points (Ti) and, when Q is given,
 * of the plane coordinates (To); else of the 3-D points (To: mean, scale). */
static vvs_err normalisations(const vvs_point *pts, int32_t n, const vvs_mat3 *Q, const vvs_vec3 *c,
                              const vvs_camera *cam, vvs_real Ti[3], vvs_real To[4])
{
    vvs_real sx = 0, sy = 0, sxx = 0, syy = 0, sa = 0, sb = 0, sz = 0, saa = 0, sbb = 0, szz = 0;
    vvs_real fn = (vvs_real)n;
    int32_t i;
    vvs_err e;
    for (i = 0; i < n; i++) {
        vvs_real x, y, a, b, z = VVS_R(0.0);
        if (image_point(cam, &pts[i], &x, &y) != VVS_OK)
            return VVS_ERR_DEGENERATE;
        if (Q) {
            plane_point(&pts[i], Q, c, &a, &b);
        } else {
            a = pts[i].obj.x;
            b = pts[i].obj.y;
            z = pts[i].obj.z;
        }
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sa += a;
        sb += b;
        sz += z;
        saa += a * a;
        sbb += b * b;
        szz += z * z;
    }
    if ((e = norm_from_moments(fn, sx, sy, sxx, syy, Ti)) != VVS_OK)
        return e;
    {
        vvs_real ma = sa / fn, mb = sb / fn, mz = sz / fn;
        vvs_real var = (saa - sa * ma + sbb - sb * mb + szz - sz * mz) / fn;
        if (!(var > VVS_R(0.0)) || !vvs__finite(var))
            return VVS_ERR_DEGENERATE;
        To[0] = ma;
        To[1] = mb;
        To[2] = mz;
        /* sqrt(2) for a plane, sqrt(3) for a volume: unit RMS per axis */
        To[3] = (Q ? VVS_R(1.4142135623730951) : VVS_R(1.7320508075688772)) / vvs__sqrt(var);
    }
    return VVS_OK;
}

/* Mirror the upper triangle, factor, solve: the inhomogeneous normal
 * equations of a homography (8) or DLT (11). */
static vvs_err solve_normal(int32_t n, vvs_real *N, vvs_real *rhs)
{
    int32_t j, k;
    for (j = 0; j < n; j++)
        for (k = 0; k < j; k++)
            N[j * n + k] = N[k * n + j];
    if (vvs__chol(n, N, n) != VVS_OK)
        return VVS_ERR_DEGENERATE;
    vvs__chol_solve(n, N, n, rhs);
    return VVS_OK;
}

vvs_err vvs__homography(const vvs_point *pts, int32_t n, const vvs_mat3 *Q, const vvs_vec3 *c,
                        const vvs_camera *cam, vvs_real H[3][3])
{
    /* Rows of the DLT system with h33 = 1, P = (a, b, 1), q = (a, b):
     *   [P 0 -x q] h = x,   [0 P -y q] h = y.
     * Its normal matrix is made of moments: sum P P^T (twice), -sum x P q^T,
     * -sum y P q^T, sum (x^2 + y^2) q q^T; 22 sums per point instead of the
     * 72 products of the 8 x 8 outer products.  In normalised coordinates
     * the plane's centroid maps near the image centroid, so h33 dominates
     * and fixing it is well posed. */
    enum { AA, AB, BB, A_, B_, XAA, XAB, XBB, XA, XB, X_, YAA, YAB, YBB, YA, YB, Y_, RAA, RAB, RBB, RA, RB, NM };
    vvs_real Ti[3], To[4], m[NM], N[64], h[9];
    vvs_real Hn[3][3];
    int32_t i, j, k;
    vvs_err e;
    if (n < 4)
        return VVS_ERR_TOO_FEW_POINTS;
    if ((e = normalisations(pts, n, Q, c, cam, Ti, To)) != VVS_OK)
        return e;
    memset(m, 0, sizeof m);
    for (i = 0; i < n; i++) {
        vvs_real a, b, x, y, r;
        plane_point(&pts[i], Q, c, &a, &b);
        (void)image_point(cam, &pts[i], &x, &y);
        a = (a - To[0]) * To[3];
        b = (b - To[1]) * To[3];
        x = (x - Ti[0]) * Ti[2];
        y = (y - Ti[1]) * Ti[2];
        r = x * x + y * y;
        m[AA] += a * a;
        m[AB] += a * b;
        m[BB] += b * b;
        m[A_] += a;
        m[B_] += b;
        m[XAA] += x * a * a;
        m[XAB] += x * a * b;
        m[XBB] += x * b * b;
        m[XA] += x * a;
        m[XB] += x * b;
        m[X_] += x;
        m[YAA] += y * a * a;
        m[YAB] += y * a * b;
        m[YBB] += y * b * b;
        m[YA] += y * a;
        m[YB] += y * b;
        m[Y_] += y;
        m[RAA] += r * a * a;
        m[RAB] += r * a * b;
        m[RBB] += r * b * b;
        m[RA] += r * a;
        m[RB] += r * b;
    }
    memset(N, 0, sizeof N);
    {
        /* sum P P^T in both diagonal blocks */
        const vvs_real pp[3][3] = {{m[AA], m[AB], m[A_]}, {m[AB], m[BB], m[B_]}, {m[A_], m[B_], (vvs_real)n}};
        /* sum x P q^T, sum y P q^T (P rows, q columns) */
        const vvs_real xp[3][2] = {{m[XAA], m[XAB]}, {m[XAB], m[XBB]}, {m[XA], m[XB]}};
        const vvs_real yp[3][2] = {{m[YAA], m[YAB]}, {m[YAB], m[YBB]}, {m[YA], m[YB]}};
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++)
                N[j * 8 + k] = N[(j + 3) * 8 + (k + 3)] = pp[j][k];
            for (k = 0; k < 2; k++) {
                N[j * 8 + 6 + k] = -xp[j][k];
                N[(j + 3) * 8 + 6 + k] = -yp[j][k];
            }
        }
        N[6 * 8 + 6] = m[RAA];
        N[6 * 8 + 7] = m[RAB];
        N[7 * 8 + 7] = m[RBB];
        h[0] = m[XA];
        h[1] = m[XB];
        h[2] = m[X_];
        h[3] = m[YA];
        h[4] = m[YB];
        h[5] = m[Y_];
        h[6] = -m[RA];
        h[7] = -m[RB];
    }
    if ((e = solve_normal(8, N, h)) != VVS_OK)
        return e;
    h[8] = VVS_R(1.0);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            Hn[j][k] = h[j * 3 + k];
    {
        /* H = Ti^-1 Hn To, To = [s 0 -s ma; 0 s -s mb; 0 0 1], then |H| = 1 */
        vvs_real t[3][3], nrm = VVS_R(0.0), so = To[3];
        for (k = 0; k < 3; k++) {
            t[0][k] = Hn[0][k] / Ti[2] + Ti[0] * Hn[2][k];
            t[1][k] = Hn[1][k] / Ti[2] + Ti[1] * Hn[2][k];
            t[2][k] = Hn[2][k];
        }
        for (j = 0; j < 3; j++) {
            H[j][0] = t[j][0] * so;
            H[j][1] = t[j][1] * so;
            H[j][2] = t[j][2] - so * (t[j][0] * To[0] + t[j][1] * To[1]);
            for (k = 0; k < 3; k++)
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
    /* Rows with p34 = 1, P = (X, Y, Z, 1), q = (X, Y, Z):
     *   [P 0 -x q] p = x,   [0 P -y q] p = y
     * (p34 is the depth of the centroid, in front of the camera).  The
     * normal matrix from moments: sum P P^T, sum x P q^T, sum y P q^T,
     * sum r q q^T (r = x^2 + y^2): 38 sums per point, not 132 products. */
    vvs_real Ti[3], To[4], PP[4][4], XP[4][3], YP[4][3], RQ[3][3], XS[4], YS[4], RS[3];
    vvs_real N[121], p[12], Pn[3][4];
    int32_t i, j, k;
    vvs_err e;
    if (n < 6)
        return VVS_ERR_TOO_FEW_POINTS;
    if ((e = normalisations(pts, n, NULL, NULL, cam, Ti, To)) != VVS_OK)
        return e;
    memset(PP, 0, sizeof PP);
    memset(XP, 0, sizeof XP);
    memset(YP, 0, sizeof YP);
    memset(RQ, 0, sizeof RQ);
    memset(XS, 0, sizeof XS);
    memset(YS, 0, sizeof YS);
    memset(RS, 0, sizeof RS);
    for (i = 0; i < n; i++) {
        vvs_real q[4], x, y, r;
        q[0] = (pts[i].obj.x - To[0]) * To[3];
        q[1] = (pts[i].obj.y - To[1]) * To[3];
        q[2] = (pts[i].obj.z - To[2]) * To[3];
        q[3] = VVS_R(1.0);
        (void)image_point(cam, &pts[i], &x, &y);
        x = (x - Ti[0]) * Ti[2];
        y = (y - Ti[1]) * Ti[2];
        r = x * x + y * y;
        for (j = 0; j < 3; j++) {
            for (k = j; k < 3; k++) {
                vvs_real qq = q[j] * q[k];
                PP[j][k] += qq;
                XP[j][k] += x * qq;
                YP[j][k] += y * qq;
                RQ[j][k] += r * qq;
            }
            PP[j][3] += q[j];
            XS[j] += x * q[j];
            YS[j] += y * q[j];
            RS[j] += r * q[j];
        }
        XS[3] += x;
        YS[3] += y;
    }
    /* symmetric completions; the P = 1 row of x P q^T is sum x q */
    for (j = 0; j < 3; j++)
        for (k = 0; k < j; k++) {
            PP[j][k] = PP[k][j];
            XP[j][k] = XP[k][j];
            YP[j][k] = YP[k][j];
            RQ[j][k] = RQ[k][j];
        }
    PP[3][3] = (vvs_real)n;
    for (k = 0; k < 3; k++) {
        PP[3][k] = PP[k][3];
        XP[3][k] = XS[k];
        YP[3][k] = YS[k];
    }
    memset(N, 0, sizeof N);
    for (j = 0; j < 4; j++) {
        for (k = 0; k < 4; k++)
            N[j * 11 + k] = N[(j + 4) * 11 + (k + 4)] = PP[j][k];
        for (k = 0; k < 3; k++) {
            N[j * 11 + 8 + k] = -XP[j][k];
            N[(j + 4) * 11 + 8 + k] = -YP[j][k];
        }
        p[j] = XS[j];
        p[4 + j] = YS[j];
    }
    for (j = 0; j < 3; j++) {
        for (k = 0; k < 3; k++)
            N[(8 + j) * 11 + 8 + k] = RQ[j][k];
        p[8 + j] = -RS[j];
    }
    if ((e = solve_normal(11, N, p)) != VVS_OK)
        return e;
    p[11] = VVS_R(1.0);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 4; k++)
            Pn[j][k] = p[j * 4 + k];
    /* P = Ti^-1 Pn To, To = [s I, -s m; 0 1] */
    {
        vvs_real t[3][4], nrm = VVS_R(0.0), so = To[3];
        for (k = 0; k < 4; k++) {
            t[0][k] = Pn[0][k] / Ti[2] + Ti[0] * Pn[2][k];
            t[1][k] = Pn[1][k] / Ti[2] + Ti[1] * Pn[2][k];
            t[2][k] = Pn[2][k];
        }
        for (j = 0; j < 3; j++) {
            for (k = 0; k < 3; k++)
                P[j][k] = t[j][k] * so;
            P[j][3] = t[j][3] - so * (t[j][0] * To[0] + t[j][1] * To[1] + t[j][2] * To[2]);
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

/* Moves the camera back along its axis until every point is in front. */
static void push_in_front(vvs_pose *pose, const vvs_point *pts, int32_t n)
{
    vvs_real zmin = VVS__REAL_MAX, zmax = -VVS__REAL_MAX;
    int32_t i;
    for (i = 0; i < n; i++) {
        vvs_vec3 Xc;
        vvs_pose_apply(pose, &pts[i].obj, &Xc);
        zmin = vvs__min(zmin, Xc.z);
        zmax = vvs__max(zmax, Xc.z);
    }
    if (zmin <= VVS_R(0.1) * zmax)
        pose->t.z += VVS_R(0.1) * vvs__fabs(zmax) - zmin + VVS__TINY;
}

vvs_err vvs_pose_init(const vvs_camera *cam, const vvs_point *pts, int32_t n, vvs_pose *pose,
                      vvs_pose *alt, int32_t *planar)
{
    vvs_mat3 Q;
    vvs_vec3 c;
    vvs_pose out, out2;
    int32_t pl, approx;
    vvs_err e;
    if (!pose)
        return VVS_ERR_INVALID;
    if ((e = vvs_camera_check(cam)) != VVS_OK || (e = vvs__check_points(pts, n)) != VVS_OK)
        return e;
    if ((e = vvs__object_frame(pts, n, &Q, &c, &pl)) != VVS_OK)
        return e;
    /* 4 or 5 points off a plane are too few for the DLT: start from their
     * best-fit plane, as for a planar target (both candidates), and let
     * VVS take the points off it */
    approx = !pl && n < 6;
    if (approx)
        pl = 1;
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
        if ((e = vvs__dlt(pts, n, cam, P)) != VVS_OK)
            return e;
        if ((e = pose_from_dlt(P, &out)) != VVS_OK)
            return e;
        out2 = out;
    }
    if (approx) {
        /* the points off the fitted plane may land behind the camera */
        push_in_front(&out, pts, n);
        push_in_front(&out2, pts, n);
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
