/* synth.c - synthetic objects, camera poses and observations (see vvs/synth.h). */
#include "vvs/synth.h"

#include "vmath.h"

#define DEG (VVS_R(3.141592653589793) / VVS_R(180.0)) /* radians per degree */

int32_t vvs_synth_board(int32_t rows, int32_t cols, vvs_real square, vvs_vec3 *out, int32_t cap)
{
    int32_t r, c, n = 0;
    for (r = 0; r < rows; r++)
        for (c = 0; c < cols; c++) {
            if (n >= cap)
                return n;
            out[n].x = (vvs_real)c * square;
            out[n].y = (vvs_real)r * square;
            out[n].z = VVS_R(0.0);
            n++;
        }
    return n;
}

int32_t vvs_synth_rig(vvs_real spacing, vvs_vec3 *out, int32_t cap)
{
    /* three faces of a cube corner: X = 0, Y = 0 and Z = 0 planes, 8 x 8
     * points each, starting one spacing away from the shared edges */
    int32_t f, i, j, n = 0;
    for (f = 0; f < 3; f++)
        for (i = 1; i <= 8; i++)
            for (j = 1; j <= 8; j++) {
                vvs_real a = (vvs_real)i * spacing, b = (vvs_real)j * spacing;
                if (n >= cap)
                    return n;
                out[n].x = f == 0 ? VVS_R(0.0) : a;
                out[n].y = f == 0 ? a : (f == 1 ? VVS_R(0.0) : b);
                out[n].z = f == 2 ? VVS_R(0.0) : b;
                n++;
            }
    return n;
}

/* out = a x b */
static void cross(const vvs_real a[3], const vvs_real b[3], vvs_real out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* Rows of R: the camera axes x, y (rolled by rl radians about z) and z. */
static void set_axes(const vvs_real x[3], const vvs_real y[3], const vvs_real z[3], vvs_real rl,
                     vvs_mat3 *R)
{
    vvs_real c = vvs__cos(rl), s = vvs__sin(rl);
    int k;
    for (k = 0; k < 3; k++) {
        R->m[0][k] = c * x[k] + s * y[k];
        R->m[1][k] = -s * x[k] + c * y[k];
        R->m[2][k] = z[k];
    }
}

void vvs_synth_look_at(const vvs_vec3 *centre, vvs_real distance, vvs_real tilt_deg,
                       vvs_real az_deg, vvs_real roll_deg, vvs_pose *cMo)
{
    /* camera position: above the target's Z = 0 plane (looking along -Z of
     * the object), tilted by tilt about the horizontal axis at azimuth az */
    vvs_real t = tilt_deg * DEG, a = az_deg * DEG;
    vvs_real eye[3], z[3], x[3], y[3], up[3] = {VVS_R(0.0), VVS_R(1.0), VVS_R(0.0)}, n;
    vvs_real c[3];
    int k;
    c[0] = centre->x;
    c[1] = centre->y;
    c[2] = centre->z;
    /* camera z axis points from the eye to the centre */
    z[0] = -(vvs__sin(t) * vvs__cos(a));
    z[1] = -(vvs__sin(t) * vvs__sin(a));
    z[2] = vvs__cos(t);
    for (k = 0; k < 3; k++)
        eye[k] = c[k] + distance * -z[k];
    /* x = up x z, normalised; y = z x x */
    cross(up, z, x);
    n = vvs__sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (n < VVS_R(1e-9)) {
        x[0] = VVS_R(1.0);
        x[1] = x[2] = VVS_R(0.0);
        n = VVS_R(1.0);
    }
    for (k = 0; k < 3; k++)
        x[k] /= n;
    cross(z, x, y);
    set_axes(x, y, z, roll_deg * DEG, &cMo->R);
    /* t = -R eye */
    cMo->t.x = -(cMo->R.m[0][0] * eye[0] + cMo->R.m[0][1] * eye[1] + cMo->R.m[0][2] * eye[2]);
    cMo->t.y = -(cMo->R.m[1][0] * eye[0] + cMo->R.m[1][1] * eye[1] + cMo->R.m[1][2] * eye[2]);
    cMo->t.z = -(cMo->R.m[2][0] * eye[0] + cMo->R.m[2][1] * eye[1] + cMo->R.m[2][2] * eye[2]);
}

vvs_err vvs_synth_observe(const vvs_camera *cam, const vvs_pose *cMo, const vvs_vec3 *obj,
                          int32_t n, vvs_real noise_px, vvs_rng *rng, vvs_point *pts)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        vvs_vec2 pix;
        vvs_err e = vvs_camera_observe(cam, cMo, &obj[i], &pix);
        if (e != VVS_OK)
            return e;
        pts[i].obj = obj[i];
        pts[i].img.x = pix.x + noise_px * vvs_rng_gauss(rng);
        pts[i].img.y = pix.y + noise_px * vvs_rng_gauss(rng);
    }
    return VVS_OK;
}

int32_t vvs_synth_count_inside(const vvs_point *pts, int32_t n, int32_t width, int32_t height)
{
    int32_t i, k = 0;
    for (i = 0; i < n; i++)
        if (pts[i].img.x >= VVS_R(0.0) && pts[i].img.y >= VVS_R(0.0) &&
            pts[i].img.x < (vvs_real)width && pts[i].img.y < (vvs_real)height)
            k++;
    return k;
}
