/* synth.c - deterministic synthetic calibration data. */
#include <math.h>
#include <string.h>
#include "synth.h"

void synth_seed(synth_rng *r, uint64_t seed) { r->s = seed; }

static uint64_t next(synth_rng *r)
{
    /* splitmix64 */
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double synth_uniform(synth_rng *r) { return (double)(next(r) >> 11) * (1.0 / 9007199254740992.0); }

double synth_gauss(synth_rng *r)
{
    /* Box-Muller; one of the pair is dropped to keep the state simple */
    double u1 = synth_uniform(r), u2 = synth_uniform(r);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

int32_t synth_board(int32_t rows, int32_t cols, double square, vvs_vec3 *out, int32_t cap)
{
    int32_t r, c, n = 0;
    for (r = 0; r < rows; r++)
        for (c = 0; c < cols; c++) {
            if (n >= cap)
                return n;
            out[n].x = (vvs_real)(c * square);
            out[n].y = (vvs_real)(r * square);
            out[n].z = VVS_R(0.0);
            n++;
        }
    return n;
}

int32_t synth_rig(double spacing, vvs_vec3 *out, int32_t cap)
{
    /* three faces of a cube corner: X = 0, Y = 0 and Z = 0 planes, 8 x 8
     * points each, starting one spacing away from the shared edges */
    int32_t f, i, j, n = 0;
    for (f = 0; f < 3; f++)
        for (i = 1; i <= 8; i++)
            for (j = 1; j <= 8; j++) {
                double a = i * spacing, b = j * spacing;
                if (n >= cap)
                    return n;
                out[n].x = (vvs_real)(f == 0 ? 0.0 : a);
                out[n].y = (vvs_real)(f == 0 ? a : (f == 1 ? 0.0 : b));
                out[n].z = (vvs_real)(f == 0 ? b : (f == 1 ? b : 0.0));
                n++;
            }
    return n;
}

void synth_look_at(const vvs_vec3 *centre, double distance, double tilt_deg, double az_deg,
                   double roll_deg, vvs_pose *cMo)
{
    /* camera position: above the target's Z = 0 plane (looking along -Z of
     * the object), tilted by tilt about the horizontal axis at azimuth az */
    double d2r = 3.141592653589793 / 180.0;
    double t = tilt_deg * d2r, a = az_deg * d2r, rl = roll_deg * d2r;
    double dir[3], eye[3], z[3], x[3], y[3], up[3] = {0, 1, 0}, n;
    int k;
    dir[0] = sin(t) * cos(a);
    dir[1] = sin(t) * sin(a);
    dir[2] = -cos(t);
    for (k = 0; k < 3; k++)
        eye[k] = (k == 0 ? (double)centre->x : k == 1 ? (double)centre->y : (double)centre->z) + distance * dir[k];
    /* camera z axis points from the eye to the centre */
    for (k = 0; k < 3; k++)
        z[k] = -dir[k];
    /* x = up x z, normalised; y = z x x */
    x[0] = up[1] * z[2] - up[2] * z[1];
    x[1] = up[2] * z[0] - up[0] * z[2];
    x[2] = up[0] * z[1] - up[1] * z[0];
    n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (n < 1e-9) {
        x[0] = 1;
        x[1] = x[2] = 0;
        n = 1;
    }
    for (k = 0; k < 3; k++)
        x[k] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    {
        /* roll about the optical axis */
        double c = cos(rl), s = sin(rl), xr[3], yr[3];
        for (k = 0; k < 3; k++) {
            xr[k] = c * x[k] + s * y[k];
            yr[k] = -s * x[k] + c * y[k];
        }
        for (k = 0; k < 3; k++) {
            cMo->R.m[0][k] = (vvs_real)xr[k];
            cMo->R.m[1][k] = (vvs_real)yr[k];
            cMo->R.m[2][k] = (vvs_real)z[k];
        }
    }
    /* t = -R eye */
    cMo->t.x = (vvs_real)-((double)cMo->R.m[0][0] * eye[0] + (double)cMo->R.m[0][1] * eye[1] + (double)cMo->R.m[0][2] * eye[2]);
    cMo->t.y = (vvs_real)-((double)cMo->R.m[1][0] * eye[0] + (double)cMo->R.m[1][1] * eye[1] + (double)cMo->R.m[1][2] * eye[2]);
    cMo->t.z = (vvs_real)-((double)cMo->R.m[2][0] * eye[0] + (double)cMo->R.m[2][1] * eye[1] + (double)cMo->R.m[2][2] * eye[2]);
}

vvs_err synth_observe(const vvs_camera *cam, const vvs_pose *cMo, const vvs_vec3 *obj, int32_t n,
                      double noise_px, synth_rng *rng, vvs_point *pts)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        vvs_vec3 Xc;
        vvs_vec2 xn, pix;
        vvs_err e;
        vvs_pose_apply(cMo, &obj[i], &Xc);
        if (!(Xc.z > VVS_R(0.0)))
            return VVS_ERR_BEHIND_CAMERA;
        xn.x = Xc.x / Xc.z;
        xn.y = Xc.y / Xc.z;
        e = vvs_camera_distort(cam, &xn, &pix);
        if (e != VVS_OK)
            return e;
        pts[i].obj = obj[i];
        pts[i].img.x = (vvs_real)((double)pix.x + noise_px * synth_gauss(rng));
        pts[i].img.y = (vvs_real)((double)pix.y + noise_px * synth_gauss(rng));
    }
    return VVS_OK;
}

int32_t synth_count_inside(const vvs_point *pts, int32_t n, int32_t width, int32_t height)
{
    int32_t i, k = 0;
    for (i = 0; i < n; i++)
        if (pts[i].img.x >= VVS_R(0.0) && pts[i].img.y >= VVS_R(0.0) &&
            pts[i].img.x < (vvs_real)width && pts[i].img.y < (vvs_real)height)
            k++;
    return k;
}
