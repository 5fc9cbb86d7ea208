/* init_intrinsics.c - closed-form intrinsics: Zhang's method from planar
 * homographies and the RQ decomposition of a DLT matrix (non-planar rig). */
#include <string.h>
#include "init.h"
#include "linalg.h"
#include "vmath.h"

void vvs__zhang_begin(vvs__zhang_acc *z, vvs_real cu, vvs_real cv, vvs_real scale)
{
    memset(z, 0, sizeof *z);
    z->cu = cu;
    z->cv = cv;
    z->s = scale;
}

/* v_ij of Zhang's paper, restricted to (B11, B22, B13, B23, B33). */
static void vij(vvs_real H[3][3], int32_t i, int32_t j, vvs_real v[5], vvs_real *b12)
{
    vvs_real hi1 = H[0][i], hi2 = H[1][i], hi3 = H[2][i];
    vvs_real hj1 = H[0][j], hj2 = H[1][j], hj3 = H[2][j];
    v[0] = hi1 * hj1;
    v[1] = hi2 * hj2;
    v[2] = hi3 * hj1 + hi1 * hj3;
    v[3] = hi3 * hj2 + hi2 * hj3;
    v[4] = hi3 * hj3;
    *b12 = hi1 * hj2 + hi2 * hj1;
}

void vvs__zhang_add(vvs__zhang_acc *z, vvs_real Hp[3][3])
{
    vvs_real H[3][3], r[2][5], v11[5], v22[5], b;
    int32_t j, k, q;
    /* normalised pixels: H' = N H, N = [1/s 0 -cu/s; 0 1/s -cv/s; 0 0 1] */
    for (k = 0; k < 3; k++) {
        H[0][k] = (Hp[0][k] - z->cu * Hp[2][k]) / z->s;
        H[1][k] = (Hp[1][k] - z->cv * Hp[2][k]) / z->s;
        H[2][k] = Hp[2][k];
    }
    {   /* scale H' so views weigh alike: by its first two columns, the
         * only ones the constraints use (the third grows with the target's
         * distance in its own units, and its weight underflowed them in
         * float for a 1e15 m target) */
        vvs_real n = VVS_R(0.0);
        for (j = 0; j < 3; j++)
            for (k = 0; k < 2; k++)
                n += H[j][k] * H[j][k];
        n = vvs__sqrt(n);
        if (!(n > VVS_R(0.0)))
            return;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                H[j][k] /= n;
    }
    vij(H, 0, 1, r[0], &b);
    vij(H, 0, 0, v11, &b);
    vij(H, 1, 1, v22, &b);
    for (k = 0; k < 5; k++)
        r[1][k] = v11[k] - v22[k];
    for (q = 0; q < 2; q++) {
        const vvs_real f[3] = {r[q][0], r[q][1], r[q][4]};
        for (j = 0; j < 5; j++)
            for (k = j; k < 5; k++)
                z->full[j * 5 + k] += r[q][j] * r[q][k];
        for (j = 0; j < 3; j++)
            for (k = j; k < 3; k++)
                z->fixed[j * 3 + k] += f[j] * f[k];
    }
    z->views++;
}

static vvs_err from_b(const vvs_real b5[5], vvs_real s, vvs_real cu, vvs_real cv, vvs_real K[4])
{
    vvs_real B11 = b5[0], B22 = b5[1], B13 = b5[2], B23 = b5[3], B33 = b5[4];
    vvs_real v0, lam, a, bb, u0;
    if (B11 < VVS_R(0.0)) { /* b is known up to sign */
        B11 = -B11;
        B22 = -B22;
        B13 = -B13;
        B23 = -B23;
        B33 = -B33;
    }
    if (!(B11 > VVS_R(0.0)) || !(B22 > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    v0 = -B23 / B22;
    u0 = -B13 / B11;
    lam = B33 - B13 * B13 / B11 + v0 * B23;
    if (!(lam > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    a = vvs__sqrt(lam / B11);
    bb = vvs__sqrt(lam / B22);
    K[0] = a * s;
    K[1] = bb * s;
    K[2] = u0 * s + cu;
    K[3] = v0 * s + cv;
    return vvs__finite(K[0] + K[1] + K[2] + K[3]) ? VVS_OK : VVS_ERR_DEGENERATE;
}

vvs_err vvs__zhang_solve(vvs__zhang_acc *z, vvs_real K[4])
{
    vvs_real a[25], b[5], f[3];
    vvs_err e;
    if (z->views < 1)
        return VVS_ERR_TOO_FEW_POINTS;
    if (z->views >= 2) {
        memcpy(a, z->full, sizeof a);
        e = vvs__null_vector(5, a, b);
        if (e == VVS_OK && from_b(b, z->s, z->cu, z->cv, K) == VVS_OK) {
            /* a principal point far outside the image is not a camera */
            if (vvs__fabs(K[2] - z->cu) < VVS_R(2.0) * z->s && vvs__fabs(K[3] - z->cv) < VVS_R(2.0) * z->s)
                return VVS_OK;
        }
    }
    memcpy(a, z->fixed, 9 * sizeof a[0]);
    if ((e = vvs__null_vector(3, a, f)) != VVS_OK)
        return e;
    b[0] = f[0];
    b[1] = f[1];
    b[2] = VVS_R(0.0);
    b[3] = VVS_R(0.0);
    b[4] = f[2];
    return from_b(b, z->s, z->cu, z->cv, K);
}

vvs_err vvs__dlt_intrinsics(vvs_real P[3][4], vvs_real K[4])
{
    vvs_mat3 M;
    vvs_real n3, u0, v0, py, px, skew, m1[3], m2[3], r2[3];
    int32_t j, k;
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            M.m[j][k] = P[j][k];
    if (vvs__mat3_det(&M) < VVS_R(0.0))
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                M.m[j][k] = -M.m[j][k];
    n3 = vvs__sqrt(M.m[2][0] * M.m[2][0] + M.m[2][1] * M.m[2][1] + M.m[2][2] * M.m[2][2]);
    if (!(n3 > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            M.m[j][k] /= n3;
    /* rows m1 = px r1 + u0 r3, m2 = py r2 + v0 r3, m3 = r3 (zero skew) */
    u0 = M.m[0][0] * M.m[2][0] + M.m[0][1] * M.m[2][1] + M.m[0][2] * M.m[2][2];
    v0 = M.m[1][0] * M.m[2][0] + M.m[1][1] * M.m[2][1] + M.m[1][2] * M.m[2][2];
    for (k = 0; k < 3; k++) {
        m1[k] = M.m[0][k] - u0 * M.m[2][k];
        m2[k] = M.m[1][k] - v0 * M.m[2][k];
    }
    py = vvs__sqrt(m2[0] * m2[0] + m2[1] * m2[1] + m2[2] * m2[2]);
    if (!(py > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    for (k = 0; k < 3; k++)
        r2[k] = m2[k] / py;
    skew = m1[0] * r2[0] + m1[1] * r2[1] + m1[2] * r2[2];
    for (k = 0; k < 3; k++)
        m1[k] -= skew * r2[k];
    px = vvs__sqrt(m1[0] * m1[0] + m1[1] * m1[1] + m1[2] * m1[2]);
    if (!(px > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    K[0] = px;
    K[1] = py;
    K[2] = u0;
    K[3] = v0;
    return VVS_OK;
}
