/* linalg.c - small dense linear algebra (Cholesky, Jacobi eigen, 3x3). */
#include <string.h>
#include "linalg.h"
#include "vmath.h"

vvs_err vvs__chol(int32_t n, vvs_real *a, int32_t lda)
{
    int32_t i, j, k;
    for (j = 0; j < n; j++) {
        vvs_real ajj = a[j * lda + j], d = ajj;
        if (!(ajj > VVS_R(0.0)) || !vvs__finite(ajj))
            return VVS_ERR_SINGULAR;
        for (k = 0; k < j; k++)
            d -= a[j * lda + k] * a[j * lda + k];
        /* a pivot lost to cancellation against its own diagonal means the
         * column is (numerically) a combination of the previous ones; the
         * test is relative per column, so it is blind to column scaling */
        if (!(d > ajj * VVS_EPS * VVS_R(16.0)))
            return VVS_ERR_SINGULAR;
        d = vvs__sqrt(d);
        a[j * lda + j] = d;
        for (i = j + 1; i < n; i++) {
            vvs_real s = a[i * lda + j];
            for (k = 0; k < j; k++)
                s -= a[i * lda + k] * a[j * lda + k];
            a[i * lda + j] = s / d;
        }
    }
    return VVS_OK;
}

void vvs__chol_solve(int32_t n, const vvs_real *l, int32_t lda, vvs_real *b)
{
    int32_t i, k;
    for (i = 0; i < n; i++) {
        vvs_real s = b[i];
        for (k = 0; k < i; k++)
            s -= l[i * lda + k] * b[k];
        b[i] = s / l[i * lda + i];
    }
    for (i = n - 1; i >= 0; i--) {
        vvs_real s = b[i];
        for (k = i + 1; k < n; k++)
            s -= l[k * lda + i] * b[k];
        b[i] = s / l[i * lda + i];
    }
}

void vvs__chol_inverse(int32_t n, const vvs_real *l, int32_t lda, vvs_real *inv, int32_t ldi)
{
    int32_t i, j;
    vvs_real col[VVS__LA_MAX];
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            col[i] = i == j ? VVS_R(1.0) : VVS_R(0.0);
        vvs__chol_solve(n, l, lda, col);
        for (i = 0; i < n; i++)
            inv[i * ldi + j] = col[i];
    }
}

vvs_err vvs__sym_eig(int32_t n, vvs_real *a, int32_t lda, vvs_real *w, vvs_real *v, int32_t ldv)
{
    int32_t i, j, p, q, sweep;
    if (n < 1 || n > VVS__LA_MAX)
        return VVS_ERR_INVALID;
    if (v)
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                v[i * ldv + j] = i == j ? VVS_R(1.0) : VVS_R(0.0);
    for (sweep = 0; sweep < 60; sweep++) {
        vvs_real off = VVS_R(0.0), diag = VVS_R(0.0);
        for (p = 0; p < n; p++) {
            diag += vvs__sq(a[p * lda + p]);
            for (q = p + 1; q < n; q++)
                off += vvs__sq(a[p * lda + q]);
        }
        if (!vvs__finite(off) || !vvs__finite(diag))
            return VVS_ERR_NONFINITE;
        if (off <= diag * VVS_EPS * VVS_EPS || off == VVS_R(0.0))
            break;
        for (p = 0; p < n; p++)
            for (q = p + 1; q < n; q++) {
                vvs_real apq = a[p * lda + q], app, aqq, theta, t, c, s;
                int32_t k;
                if (apq == VVS_R(0.0))
                    continue;
                app = a[p * lda + p];
                aqq = a[q * lda + q];
                theta = (aqq - app) / (VVS_R(2.0) * apq);
                t = VVS_R(1.0) / (vvs__fabs(theta) + vvs__sqrt(theta * theta + VVS_R(1.0)));
                if (theta < VVS_R(0.0))
                    t = -t;
                c = VVS_R(1.0) / vvs__sqrt(t * t + VVS_R(1.0));
                s = t * c;
                for (k = 0; k < n; k++) { /* columns p, q */
                    vvs_real akp = a[k * lda + p], akq = a[k * lda + q];
                    a[k * lda + p] = c * akp - s * akq;
                    a[k * lda + q] = s * akp + c * akq;
                }
                for (k = 0; k < n; k++) { /* rows p, q */
                    vvs_real apk = a[p * lda + k], aqk = a[q * lda + k];
                    a[p * lda + k] = c * apk - s * aqk;
                    a[q * lda + k] = s * apk + c * aqk;
                }
                if (v)
                    for (k = 0; k < n; k++) {
                        vvs_real vkp = v[k * ldv + p], vkq = v[k * ldv + q];
                        v[k * ldv + p] = c * vkp - s * vkq;
                        v[k * ldv + q] = s * vkp + c * vkq;
                    }
            }
    }
    for (i = 0; i < n; i++)
        w[i] = a[i * lda + i];
    /* sort descending (selection sort: n is tiny) */
    for (i = 0; i < n; i++) {
        int32_t m = i;
        for (j = i + 1; j < n; j++)
            if (w[j] > w[m])
                m = j;
        if (m != i) {
            vvs_real t = w[i];
            w[i] = w[m];
            w[m] = t;
            if (v)
                for (j = 0; j < n; j++) {
                    t = v[j * ldv + i];
                    v[j * ldv + i] = v[j * ldv + m];
                    v[j * ldv + m] = t;
                }
        }
    }
    return VVS_OK;
}

vvs_err vvs__null_vector(int32_t n, vvs_real *a, vvs_real *out)
{
    vvs_real w[12], V[144];
    int32_t i, j;
    if (n < 2 || n > 12)
        return VVS_ERR_INVALID;
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++)
            a[i * n + j] = a[j * n + i];
    if (vvs__sym_eig(n, a, n, w, V, n) != VVS_OK)
        return VVS_ERR_NONFINITE;
    /* a second (near) null direction: the data do not fix the solution */
    if (!(w[n - 2] > w[0] * VVS_EPS * VVS_R(64.0)))
        return VVS_ERR_DEGENERATE;
    for (i = 0; i < n; i++)
        out[i] = V[i * n + (n - 1)];
    return VVS_OK;
}


vvs_real vvs__scaled_cond_inv(int32_t n, const vvs_real *a, const vvs_real *ainv)
{
    /* As = D^-1/2 A D^-1/2, As^-1 = D^1/2 A^-1 D^1/2, D = diag(A) */
    vvs_real na = VVS_R(0.0), ni = VVS_R(0.0);
    int32_t i, j;
    for (j = 0; j < n; j++) {
        vvs_real ca = VVS_R(0.0), ci = VVS_R(0.0);
        for (i = 0; i < n; i++) {
            /* not sqrt(a_ii a_jj): the product under- or overflows in float
             * when the columns' scales differ by ~1e20 (a 1e15 m scene) */
            vvs_real dij = vvs__sqrt(a[i * n + i]) * vvs__sqrt(a[j * n + j]);
            ca += vvs__fabs(a[i * n + j]) / dij;
            ci += vvs__fabs(ainv[i * n + j]) * dij;
        }
        na = vvs__max(na, ca);
        ni = vvs__max(ni, ci);
    }
    return vvs__finite(na * ni) ? na * ni : VVS__REAL_MAX;
}

void vvs__mat3_mul(const vvs_mat3 *a, const vvs_mat3 *b, vvs_mat3 *out)
{
    vvs_mat3 r;
    int32_t i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r.m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] + a->m[i][2] * b->m[2][j];
    *out = r;
}

void vvs__mat3_transpose(const vvs_mat3 *a, vvs_mat3 *out)
{
    vvs_mat3 r;
    int32_t i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r.m[i][j] = a->m[j][i];
    *out = r;
}

vvs_real vvs__mat3_det(const vvs_mat3 *a)
{
    const vvs_real(*m)[3] = a->m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

vvs_err vvs__mat3_nearest_rotation(const vvs_mat3 *m, vvs_mat3 *r)
{
    /* polar factor via the eigen-decomposition of M^T M = V S^2 V^T:
     * R = M V S^-1 V^T.  Reflections are refused (det <= 0). */
    vvs_real a[9], w[3], v[9];
    vvs_mat3 out;
    int32_t i, j;
    vvs_real det = vvs__mat3_det(m);
    if (!vvs__finite(det))
        return VVS_ERR_NONFINITE;
    if (!(det > VVS_R(0.0)))
        return VVS_ERR_DEGENERATE;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            a[i * 3 + j] = m->m[0][i] * m->m[0][j] + m->m[1][i] * m->m[1][j] + m->m[2][i] * m->m[2][j];
    if (vvs__sym_eig(3, a, 3, w, v, 3) != VVS_OK || !(w[2] > w[0] * VVS_EPS))
        return VVS_ERR_DEGENERATE;
    {
        /* P = V S^-1 V^T */
        vvs_real p[9];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                vvs_real s = VVS_R(0.0);
                int32_t k;
                for (k = 0; k < 3; k++)
                    s += v[i * 3 + k] * v[j * 3 + k] / vvs__sqrt(w[k]);
                p[i * 3 + j] = s;
            }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                out.m[i][j] = m->m[i][0] * p[0 * 3 + j] + m->m[i][1] * p[1 * 3 + j] + m->m[i][2] * p[2 * 3 + j];
    }
    {
        /* M^T M squares M's condition, so for an ill-conditioned M (a
         * homography of a nearly degenerate image) the factor above is
         * only roughly orthonormal: Newton's polar iteration
         * X <- (X + X^-T) / 2 polishes it (quadratic from there) */
        int32_t it;
        vvs_real dev = VVS_R(0.0);
        for (it = 0; it < 8; it++) {
            vvs_real d = vvs__mat3_det(&out), step = VVS_R(0.0);
            vvs_mat3 nx;
            if (!(d > VVS_R(0.0)))
                return VVS_ERR_DEGENERATE;
            for (j = 0; j < 3; j++) {
                /* column j of X^-T: cross product of the other two columns */
                int32_t a1 = (j + 1) % 3, a2 = (j + 2) % 3;
                for (i = 0; i < 3; i++) {
                    int32_t b1 = (i + 1) % 3, b2 = (i + 2) % 3;
                    vvs_real c = out.m[b1][a1] * out.m[b2][a2] - out.m[b2][a1] * out.m[b1][a2];
                    nx.m[i][j] = VVS_R(0.5) * (out.m[i][j] + c / d);
                    step = vvs__max(step, vvs__fabs(nx.m[i][j] - out.m[i][j]));
                }
            }
            out = nx;
            if (step <= VVS_R(4.0) * VVS_EPS)
                break;
        }
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                vvs_real s = out.m[0][i] * out.m[0][j] + out.m[1][i] * out.m[1][j] + out.m[2][i] * out.m[2][j];
                dev = vvs__max(dev, vvs__fabs(s - (i == j ? VVS_R(1.0) : VVS_R(0.0))));
            }
        if (!(dev <= VVS_R(64.0) * VVS_EPS))
            return VVS_ERR_DEGENERATE;
    }
    *r = out;
    return VVS_OK;
}
