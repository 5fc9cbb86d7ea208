/* testutil.c - shared helpers for the unit tests. */
#include <math.h>
#include <string.h>
#include "testutil.h"

void tu_camera(vvs_model model, vvs_camera *cam)
{
    vvs_camera_init(cam, model, 640, 480, VVS_R(600.0), VVS_R(604.0), VVS_R(322.0), VVS_R(238.0));
    switch (model) {
    case VVS_MODEL_RADIAL:
        cam->p[VVS_P_KD] = VVS_R(-4e-7);
        break;
    case VVS_MODEL_WENG:
        cam->p[VVS_P_KD] = VVS_R(-4e-7);
        cam->p[VVS_P_G1] = VVS_R(2e-5);
        cam->p[VVS_P_G2] = VVS_R(-1e-5);
        cam->p[VVS_P_G3] = VVS_R(1.5e-5);
        cam->p[VVS_P_G4] = VVS_R(-2e-5);
        break;
    case VVS_MODEL_BROWN:
        cam->p[VVS_P_K1] = VVS_R(-0.21);
        cam->p[VVS_P_K2] = VVS_R(0.08);
        cam->p[VVS_P_P1] = VVS_R(0.0012);
        cam->p[VVS_P_P2] = VVS_R(-0.0007);
        cam->p[VVS_P_K3] = VVS_R(-0.01);
        break;
    case VVS_MODEL_FISHEYE:
        cam->p[VVS_P_FK1] = VVS_R(0.045);
        cam->p[VVS_P_FK2] = VVS_R(-0.012);
        cam->p[VVS_P_FK3] = VVS_R(0.004);
        cam->p[VVS_P_FK4] = VVS_R(-0.0008);
        break;
    case VVS_MODEL_RATIONAL: /* about brown's barrel, numerator and denominator both at work */
        cam->p[VVS_P_K1] = VVS_R(0.35);
        cam->p[VVS_P_K2] = VVS_R(-0.04);
        cam->p[VVS_P_P1] = VVS_R(0.0012);
        cam->p[VVS_P_P2] = VVS_R(-0.0007);
        cam->p[VVS_P_K3] = VVS_R(0.012);
        cam->p[VVS_P_K4] = VVS_R(0.56);
        cam->p[VVS_P_K5] = VVS_R(0.03);
        cam->p[VVS_P_K6] = VVS_R(-0.008);
        break;
    default:
        break;
    }
}

int32_t tu_board_view(const vvs_camera *cam, double distance, double tilt, double az, double roll,
                      double noise, vvs_rng *rng, vvs_point *pts, vvs_pose *truth)
{
    vvs_vec3 obj[54];
    vvs_vec3 c;
    int32_t n = vvs_synth_board(6, 9, VVS_R(0.025), obj, 54);
    c.x = VVS_R(0.1);
    c.y = VVS_R(0.0625);
    c.z = VVS_R(0.0);
    vvs_synth_look_at(&c, (vvs_real)distance, (vvs_real)tilt, (vvs_real)az, (vvs_real)roll, truth);
    if (vvs_synth_observe(cam, truth, obj, n, (vvs_real)noise, rng, pts) != VVS_OK)
        return 0;
    return n;
}

void tu_canary_fill(unsigned char *buf, size_t len) { memset(buf, TU_CANARY, len); }

int tu_canary_ok(const unsigned char *buf, size_t len)
{
    size_t i;
    for (i = 0; i < len; i++)
        if (buf[i] != TU_CANARY)
            return 0;
    return 1;
}

double tu_rel(double a, double b, double floor)
{
    double d = fabs(b) > floor ? fabs(b) : floor;
    return fabs(a - b) / d;
}

double tu_worst(double a, double b)
{
    if (a != a || b != b)
        return a != a ? a : b;
    return a > b ? a : b;
}

double tu_rot_angle(const vvs_mat3 *A, const vvs_mat3 *B)
{
    double r[3][3], sx, sy, sz;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            r[i][j] = 0;
            for (k = 0; k < 3; k++)
                r[i][j] += (double)A->m[i][k] * (double)B->m[j][k];
        }
    sx = r[2][1] - r[1][2];
    sy = r[0][2] - r[2][0];
    sz = r[1][0] - r[0][1];
    return atan2(0.5 * sqrt(sx * sx + sy * sy + sz * sz), 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0));
}
