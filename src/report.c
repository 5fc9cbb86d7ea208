/* report.c - what a solve reports besides its parameters: error statistics
 * and the pose's standard deviations from the twist covariance. */
#include <string.h>
#include "solver.h"
#include "vmath.h"

/* d[t, r] / d[v, w] of the update cMo <- exp(V)^-1 cMo at V = 0. */
static void twist_to_vec_jacobian(const vvs_pose *pose, vvs_real M[6][6])
{
    vvs_real pv[6], th2, c;
    int32_t i, j;
    memset(M, 0, 36 * sizeof(vvs_real));
    if (vvs_pose_to_vec(pose, pv) != VVS_OK)
        return;
    /* dt/dv = -I, dt/dw = [t]x */
    for (i = 0; i < 3; i++)
        M[i][i] = VVS_R(-1.0);
    M[0][4] = -pv[2];
    M[0][5] = pv[1];
    M[1][3] = pv[2];
    M[1][5] = -pv[0];
    M[2][3] = -pv[1];
    M[2][4] = pv[0];
    /* dr/dw = -Jl^-1(r) = -(I - [r]x / 2 + c [r]x^2) */
    th2 = pv[3] * pv[3] + pv[4] * pv[4] + pv[5] * pv[5];
    if (th2 < VVS_R(1e-6)) {
        c = VVS_R(1.0) / VVS_R(12.0);
    } else {
        vvs_real th = vvs__sqrt(th2);
        c = VVS_R(1.0) / th2 - (VVS_R(1.0) + vvs__cos(th)) / (VVS_R(2.0) * th * vvs__sin(th));
    }
    /* [r]x^2 = r r^T - th2 I */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[3 + i][3 + j] = -((i == j ? VVS_R(1.0) - c * th2 : VVS_R(0.0)) + c * pv[3 + i] * pv[3 + j]);
    M[3][4] -= VVS_R(0.5) * pv[5]; /* + [r]x / 2 */
    M[3][5] += VVS_R(0.5) * pv[4];
    M[4][3] += VVS_R(0.5) * pv[5];
    M[4][5] -= VVS_R(0.5) * pv[3];
    M[5][3] -= VVS_R(0.5) * pv[4];
    M[5][4] += VVS_R(0.5) * pv[3];
}

void vvs__pose_stddev(const vvs_pose *pose, const vvs_real cov[36], vvs_real sd[6])
{
    vvs_real M[6][6];
    int32_t i, j, k;
    twist_to_vec_jacobian(pose, M);
    for (i = 0; i < 6; i++) {
        vvs_real s = VVS_R(0.0);
        for (j = 0; j < 6; j++)
            for (k = 0; k < 6; k++)
                s += M[i][j] * cov[j * 6 + k] * M[i][k];
        sd[i] = vvs__sqrt(vvs__max(s, VVS_R(0.0)));
    }
}

void vvs__fill_stats(vvs_err_stats *st, int32_t n, const vvs__sums *s)
{
    vvs_real mean = s->sum_e / (vvs_real)n, ms = s->ssr / (vvs_real)n;
    st->n = n;
    st->mean_px = mean;
    st->rms_px = vvs__sqrt(ms);
    st->std_px = vvs__sqrt(vvs__max(ms - mean * mean, VVS_R(0.0)));
    st->max_px = s->max_e;
}
