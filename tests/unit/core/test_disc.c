/* test_disc.c - the disc feature (vvs/disc.h): its image against an
 * independent reference (the polygon of densely sampled boundary points,
 * moments by Green's theorem), exact under perspective and bounded under
 * distortion; its interaction matrix against finite differences for every
 * model; pose and calibration from discs on synthetic data (the centroid
 * bias of the point model gone); the detector's centroids and moments on
 * rendered discs; and rendered circle grids (discs r = s / 3, tilts to 60
 * deg) calibrated as points, as discs and, in the same views, a chessboard
 * of the same size.  Bad input, outputs untouched. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "testutil.h"
#include "vvs/disc.h"
#include "vvs/render.h"
#include "vvs/detect.h"

#if VVS_REAL_IS_FLOAT
#define EXACT_C_PX 2e-3     /* perspective centroid against the polygon, pixels */
#define EXACT_MU_REL 2e-3   /* moments, relative to the largest */
#define FD_REL 1e-3         /* H against central differences (float pixels' rounding over the step) */
#define FD_H_POSE 2e-3      /* the differences' steps: pose, metres and radians */
#define FD_H_PARAM 1e-1     /* intrinsics (pixels of change), divided by the column's size */
#define SYN_POSE 2e-3       /* noise-free disc pose: metres and radians */
#define SYN_K_REL 1e-3      /* noise-free disc calibration: px py u0 v0 relative */
#else
#define EXACT_C_PX 1e-4
#define EXACT_MU_REL 1e-5
#define FD_REL 1e-6
#define FD_H_POSE 1e-5
#define FD_H_PARAM 1e-4
#define SYN_POSE 1e-8
#define SYN_K_REL 1e-8
#endif
/* The distortion approximation against the distorted polygon
 * (test_distortion_bound: discs 10-40 px, tilts 0-60 deg, centre to
 * corners), centroid in pixels and moments relative, per lens; measured
 * (double, float within 1e-4 px) brown 9.5e-4 px / 9.3e-4, fisheye
 * 7.9e-4 px / 1.3e-3, rational 9.2e-4 px / 9.3e-4, radial 0.36 px /
 * 6.5e-4, weng 0.36 px / 6.4e-4, the ~170-degree fisheye to 75 deg off
 * axis 0.125 px / 0.058: BROWN, FISHEYE and RATIONAL are second order,
 * RADIAL and WENG first order (their error is half the centroid offset the
 * disc model removes). */
#define DIST_C_BROWN 2e-3
#define DIST_MU_BROWN 2e-3
#define DIST_C_FISHEYE 2e-3
#define DIST_MU_FISHEYE 3e-3
#define DIST_C_RATIONAL 2e-3
#define DIST_MU_RATIONAL 2e-3
#define DIST_C_RADIAL 0.5
#define DIST_MU_RADIAL 2e-3
#define DIST_C_WENG 0.5
#define DIST_MU_WENG 2e-3
#define DIST_C_WIDE 0.2
#define DIST_MU_WIDE 0.08
#define NSWEEP 6 /* lenses of test_distortion_bound */
#define WIDE_FMAX 0.8 /* the wide fisheye's sweep: this fraction of the way to the corners */
#define DET_C_RMS_PX 0.02    /* detector centroids against the exact ellipse, rendered, no noise */
#define DET_MU_REL 0.05      /* detector moments against exact + blur^2, relative */
#define E2E_VS_CB 1.5         /* rendered: the discs' errors within this factor of the chessboard's */
#define E2E_K_FLOOR_PX 0.3     /* or these floors: px py u0 v0, pixels */
#define E2E_MODEL_FLOOR_PX 0.1 /* the model over the central 80 %, pixels */
#define E2E_MM_FLOOR 0.3       /* poses, millimetres */
#ifndef E2E_NOISE
#define E2E_NOISE 2.0 /* grey levels */
#endif
#define E2E_SEEDS 4
#define E2E_SEEDS_SHORT 2 /* VVS_TEST_SHORT=1 (sanitizers, qemu): the first two draws, same bounds */
#define E2E_SEEDS_FISHEYE 2 /* the fisheye lens's draws (not under VVS_TEST_SHORT=1) */
#define BIAS_MIN_PX 0.05    /* the test discs' centroid offset is real: at least this */
#define TEST_PI 3.14159265358979323846
#define NB 4096             /* boundary samples of the reference polygon */

/* ---- the reference: moments of the polygon of boundary samples --------- */

typedef struct ref {
    double cx, cy, mu[3];
} ref;

/* Area centroid and central second moments of the closed polygon u, v
 * (Green's theorem; coordinates shifted by the first vertex). */
static void polygon_moments(const double *u, const double *v, int32_t n, ref *r)
{
    double A = 0, sx = 0, sy = 0, ixx = 0, ixy = 0, iyy = 0, ou = u[0], ov = v[0], cx, cy;
    int32_t k;
    for (k = 0; k < n; k++) {
        double x0 = u[k] - ou, y0 = v[k] - ov, x1 = u[(k + 1) % n] - ou, y1 = v[(k + 1) % n] - ov;
        double c = x0 * y1 - x1 * y0;
        A += c / 2;
        sx += (x0 + x1) * c / 6;
        sy += (y0 + y1) * c / 6;
        ixx += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12;
        iyy += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12;
        ixy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c / 24;
    }
    cx = sx / A;
    cy = sy / A;
    r->cx = cx + ou;
    r->cy = cy + ov;
    r->mu[0] = ixx / A - cx * cx;
    r->mu[1] = ixy / A - cx * cy;
    r->mu[2] = iyy / A - cy * cy;
}

/* The image of disc d's boundary, NB samples through the full camera model
 * (vvs_camera_observe: pose, division, distortion), as a polygon. */
static void disc_reference(const vvs_camera *cam, const vvs_pose *P, const vvs_disc *d, ref *r)
{
    static double u[NB], v[NB];
    int32_t k;
    for (k = 0; k < NB; k++) {
        double th = 2 * TEST_PI * k / NB;
        vvs_vec3 X;
        vvs_vec2 pix;
        X.x = (vvs_real)((double)d->obj.x + (double)d->radius * cos(th));
        X.y = (vvs_real)((double)d->obj.y + (double)d->radius * sin(th));
        X.z = d->obj.z;
        assert_int_equal(vvs_camera_observe(cam, P, &X, &pix), VVS_OK);
        u[k] = (double)pix.x;
        v[k] = (double)pix.y;
    }
    polygon_moments(u, v, NB, r);
}

static vvs_disc disc_at(double x, double y, double r)
{
    vvs_disc d;
    memset(&d, 0, sizeof d);
    d.obj.x = (vvs_real)x;
    d.obj.y = (vvs_real)y;
    d.radius = (vvs_real)r;
    return d;
}

/* A pose looking at (x, y, 0) from distance dist, tilted. */
static vvs_pose look(double x, double y, double dist, double tilt, double az, double roll)
{
    vvs_pose P;
    vvs_vec3 c;
    c.x = (vvs_real)x;
    c.y = (vvs_real)y;
    c.z = VVS_R(0.0);
    vvs_synth_look_at(&c, (vvs_real)dist, (vvs_real)tilt, (vvs_real)az, (vvs_real)roll, &P);
    return P;
}

static double mu_scale(const double *mu) { return tu_worst(fabs(mu[0]), fabs(mu[2])); }

/* ---- the model -------------------------------------------------------- */

/* Perspective: the closed form is the polygon's limit; the offset from
 * the projected centre is there and grows with the tilt. */
static void test_perspective_exact(void **state)
{
    vvs_camera cam;
    int32_t it, k;
    double worst_c = 0, worst_mu = 0, max_bias = 0;
    (void)state;
    tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
    for (it = 0; it <= 6; it++)
        for (k = 0; k < 5; k++) {
            vvs_pose P = look(0.0, 0.0, 0.3 + 0.05 * k, 10.0 * it, 37.0 * k + 11.0 * it, 50.0 * k);
            vvs_disc d = disc_at(-0.06 + 0.03 * k, 0.04 - 0.02 * k, 0.006 + 0.002 * k);
            vvs_ellipse el;
            vvs_vec2 pc;
            ref r;
            int32_t j;
            assert_int_equal(vvs_disc_project(&cam, &P, &d, &el, NULL), VVS_OK);
            disc_reference(&cam, &P, &d, &r);
            worst_c = tu_worst(worst_c, hypot((double)el.c.x - r.cx, (double)el.c.y - r.cy));
            for (j = 0; j < 3; j++)
                worst_mu = tu_worst(worst_mu, fabs((double)el.mu[j] - r.mu[j]) / mu_scale(r.mu));
            assert_int_equal(vvs_camera_observe(&cam, &P, &d.obj, &pc), VVS_OK);
            max_bias = tu_worst(max_bias, hypot((double)pc.x - r.cx, (double)pc.y - r.cy));
        }
    print_message("perspective: centroid within %.2e px, moments within %.2e (relative) of the "
                  "%d-gon; largest centroid offset from the projected centre %.3f px\n",
                  worst_c, worst_mu, NB, max_bias);
    assert_true(worst_c <= EXACT_C_PX);
    assert_true(worst_mu <= EXACT_MU_REL);
    assert_true(max_bias >= BIAS_MIN_PX);
}

/* A pose putting the disc's centre at dist along the unit ray u (obj = 0),
 * its normal tilted by tilt (deg) off the line of sight about the axis at
 * azimuth az (deg) around the ray: the target frame's columns a, b, n. */
static vvs_pose disc_pose(const double u[3], double dist, double tilt, double az)
{
    double e1[3], e2[3], w[3], n[3], b[3], t = tilt * TEST_PI / 180, c = az * TEST_PI / 180, s;
    vvs_pose P;
    int32_t i;
    e1[0] = -u[2]; /* u x (0, 1, 0) */
    e1[1] = 0;
    e1[2] = u[0];
    s = hypot(e1[0], e1[2]);
    e1[0] /= s;
    e1[2] /= s;
    e2[0] = u[1] * e1[2];
    e2[1] = u[2] * e1[0] - u[0] * e1[2];
    e2[2] = -u[1] * e1[0];
    for (i = 0; i < 3; i++)
        w[i] = cos(c) * e1[i] + sin(c) * e2[i];
    for (i = 0; i < 3; i++) /* u rotated by t about w: u cos t + (w x u) sin t */
        n[i] = u[i] * cos(t) + (w[(i + 1) % 3] * u[(i + 2) % 3] - w[(i + 2) % 3] * u[(i + 1) % 3]) * sin(t);
    for (i = 0; i < 3; i++)
        b[i] = n[(i + 1) % 3] * w[(i + 2) % 3] - n[(i + 2) % 3] * w[(i + 1) % 3];
    for (i = 0; i < 3; i++) {
        P.R.m[i][0] = (vvs_real)w[i];
        P.R.m[i][1] = (vvs_real)b[i];
        P.R.m[i][2] = (vvs_real)n[i];
    }
    P.t.x = (vvs_real)(dist * u[0]);
    P.t.y = (vvs_real)(dist * u[1]);
    P.t.z = (vvs_real)(dist * u[2]);
    return P;
}

/* The equivalent diameter of an image of moments mu: 4 det(mu)^(1/4),
 * pixels (a circle of radius a has mu20 = mu02 = a^2 / 4). */
static double mu_diameter(const double *mu) { return 4.0 * pow(mu[0] * mu[2] - mu[1] * mu[1], 0.25); }

/* The distortion sweep's worst errors of one lens. */
typedef struct sweep {
    double c, mu, bias; /* pixels, relative, pixels */
    double cd[4], bd[4]; /* c and bias per image diameter 10, 20, 30, 40 px */
    double dmin, dmax;  /* image diameters covered, pixels */
} sweep;

/* The model against the polygon of the distorted boundary over cam's
 * frame: disc centres from the principal point to fraction fmax of the way
 * to two opposite corners (inset by 20 px), image diameters 10-40 px (the
 * radius scaled so the polygon's equivalent diameter is the target), tilts
 * 0-60 deg off the line of sight about the radial and the tangential axis.
 * bias: the centroid's offset from the image of the disc's centre, what
 * the disc model removes. */
static sweep distortion_sweep(const vvs_camera *cam, double fmax)
{
    static const double diam[4] = {10, 20, 30, 40}, tilt[3] = {0, 30, 60}, az[2] = {0, 90};
    sweep w = {0, 0, 0, {0, 0, 0, 0}, {0, 0, 0, 0}, 1e9, 0};
    int32_t k, q, s, it, ia, j;
    for (k = 0; k <= 8; k++)
        for (q = 0; q < 4; q += 3) /* two opposite corners */
            for (s = 0; s < 4; s++)
                for (it = 0; it < 3; it++)
                    for (ia = 0; ia < 2; ia++) {
                        double f = fmax * k / 8.0, dist = 0.4, u[3], nrm, r;
                        double cu = q & 1 ? cam->width - 20.0 : 20.0, cv = q & 2 ? cam->height - 20.0 : 20.0;
                        vvs_vec2 pix, xn, pc;
                        vvs_pose P;
                        vvs_disc d;
                        vvs_ellipse el;
                        ref rf;
                        pix.x = (vvs_real)((double)cam->p[VVS_P_U0] + f * (cu - (double)cam->p[VVS_P_U0]));
                        pix.y = (vvs_real)((double)cam->p[VVS_P_V0] + f * (cv - (double)cam->p[VVS_P_V0]));
                        assert_int_equal(vvs_camera_undistort(cam, &pix, &xn), VVS_OK);
                        nrm = sqrt((double)xn.x * (double)xn.x + (double)xn.y * (double)xn.y + 1.0);
                        u[0] = (double)xn.x / nrm;
                        u[1] = (double)xn.y / nrm;
                        u[2] = 1.0 / nrm;
                        P = disc_pose(u, dist, tilt[it], az[ia] + 45.0 * q);
                        r = diam[s] / 2 * dist / (double)cam->p[VVS_P_PX];
                        d = disc_at(0.0, 0.0, r);
                        disc_reference(cam, &P, &d, &rf);
                        d.radius = (vvs_real)(r * diam[s] / mu_diameter(rf.mu));
                        disc_reference(cam, &P, &d, &rf);
                        d.img.x = (vvs_real)rf.cx; /* the observed centroid (RADIAL, WENG) */
                        d.img.y = (vvs_real)rf.cy;
                        assert_int_equal(vvs_disc_project(cam, &P, &d, &el, NULL), VVS_OK);
                        w.cd[s] = tu_worst(w.cd[s], hypot((double)el.c.x - rf.cx, (double)el.c.y - rf.cy));
                        w.c = tu_worst(w.c, w.cd[s]);
                        for (j = 0; j < 3; j++)
                            w.mu = tu_worst(w.mu, fabs((double)el.mu[j] - rf.mu[j]) / mu_scale(rf.mu));
                        assert_int_equal(vvs_camera_observe(cam, &P, &d.obj, &pc), VVS_OK);
                        w.bd[s] = tu_worst(w.bd[s], hypot((double)pc.x - rf.cx, (double)pc.y - rf.cy));
                        w.bias = tu_worst(w.bias, w.bd[s]);
                        w.dmin = fmin(w.dmin, mu_diameter(rf.mu));
                        w.dmax = tu_worst(w.dmax, mu_diameter(rf.mu));
                    }
    return w;
}

/* Distortion: the model (BROWN, FISHEYE and RATIONAL second order, RADIAL
 * and WENG first order: vvs/disc.h) against the polygon of the distorted
 * boundary, the test's lenses (tu_camera) and the ~170-degree fisheye of
 * the demo scene out to 0.8 of the way to its corners (75 deg off the
 * axis). */
static void test_distortion_bound(void **state)
{
    static const double c_bound[NSWEEP] = {DIST_C_BROWN, DIST_C_FISHEYE, DIST_C_RATIONAL,
                                           DIST_C_RADIAL, DIST_C_WENG, DIST_C_WIDE};
    static const double mu_bound[NSWEEP] = {DIST_MU_BROWN, DIST_MU_FISHEYE, DIST_MU_RATIONAL,
                                            DIST_MU_RADIAL, DIST_MU_WENG, DIST_MU_WIDE};
    static const vvs_model m[NSWEEP - 1] = {VVS_MODEL_BROWN, VVS_MODEL_FISHEYE, VVS_MODEL_RATIONAL,
                                            VVS_MODEL_RADIAL, VVS_MODEL_WENG};
    static const char *name[NSWEEP] = {"brown", "fisheye", "rational", "radial", "weng", "fisheye ~170 deg"};
    int32_t l;
    (void)state;
    for (l = 0; l < NSWEEP; l++) {
        vvs_camera cam;
        sweep w;
        if (l < NSWEEP - 1) {
            tu_camera(m[l], &cam);
        } else {
            vvs_scene_opts o;
            memset(&o, 0, sizeof o);
            o.model = VVS_MODEL_FISHEYE;
            o.width = 640;
            o.height = 480;
            vvs_scene_truth_camera(&o, &cam);
        }
        w = distortion_sweep(&cam, l < NSWEEP - 1 ? 1.0 : WIDE_FMAX);
        print_message("%s lens, discs of %.1f-%.1f px, tilts 0-60 deg, centre to corners: centroid within "
                      "%.2e px of the distorted polygon's, moments within %.2e (relative); centroid "
                      "offset from the projected centre up to %.3f px; centroid at 10 / 20 / 30 / 40 px: "
                      "%.2e / %.2e / %.2e / %.2e px (offsets %.3f / %.3f / %.3f / %.3f px)\n",
                      name[l], w.dmin, w.dmax, w.c, w.mu, w.bias, w.cd[0], w.cd[1], w.cd[2], w.cd[3], w.bd[0],
                      w.bd[1], w.bd[2], w.bd[3]);
        assert_true(w.c <= c_bound[l]);
        assert_true(w.mu <= mu_bound[l]);
    }
}

/* Relative difference of an analytic entry and its central difference:
 * |an - fd| / (|fd| + scale), scale the column's size (plus, for the pose,
 * 0.05 px per unit: a floor for the columns near zero, where a difference
 * of float pixels is all rounding). */
static double rel_diff(double an, double fd, double scale) { return fabs(an - fd) / (fabs(fd) + scale); }

/* The test's lenses: the six models and a Brown lens with strong
 * tangential and k3 terms (the tangential part of the second-order terms
 * is 1 % of the radial one on the default lens). */
#define NLENS 7
static void lens(int32_t l, vvs_camera *cam)
{
    static const vvs_model models[NLENS] = {VVS_MODEL_PERSPECTIVE, VVS_MODEL_RADIAL, VVS_MODEL_WENG,
                                            VVS_MODEL_BROWN,       VVS_MODEL_BROWN,  VVS_MODEL_FISHEYE,
                                            VVS_MODEL_RATIONAL};
    tu_camera(models[l], cam);
    if (l == 4) {
        cam->p[VVS_P_P1] = VVS_R(0.02);
        cam->p[VVS_P_P2] = VVS_R(-0.015);
        cam->p[VVS_P_K3] = VVS_R(0.05);
    }
}

/* Worst relative differences of disc d's H at P under cam: pose columns
 * into *wp, intrinsic columns into *wi. */
static void jacobian_fd_one(const vvs_camera *cam, const vvs_pose *P, const vvs_disc *d, double *wp, double *wi)
{
    vvs_ellipse el;
    vvs_real H[2][6 + VVS_CAM_MAX_PARAMS];
    int32_t np = vvs_model_nparams(cam->model), j;
    assert_int_equal(vvs_disc_project(cam, P, d, &el, H), VVS_OK);
    for (j = 0; j < 6; j++) {
        vvs_real V[6] = {0, 0, 0, 0, 0, 0};
        vvs_pose Pp = *P, Pm = *P;
        vvs_ellipse ep, em;
        double h = FD_H_POSE, scale = fabs((double)H[0][j]) + fabs((double)H[1][j]) + 0.05 * (double)cam->p[VVS_P_PX];
        V[j] = (vvs_real)h;
        vvs_pose_move_camera(&Pp, V);
        V[j] = (vvs_real)-h;
        vvs_pose_move_camera(&Pm, V);
        assert_int_equal(vvs_disc_project(cam, &Pp, d, &ep, NULL), VVS_OK);
        assert_int_equal(vvs_disc_project(cam, &Pm, d, &em, NULL), VVS_OK);
        *wp = tu_worst(*wp, rel_diff((double)H[0][j], ((double)ep.c.x - (double)em.c.x) / (2 * h), scale));
        *wp = tu_worst(*wp, rel_diff((double)H[1][j], ((double)ep.c.y - (double)em.c.y) / (2 * h), scale));
    }
    for (j = 0; j < np; j++) {
        vvs_camera cp = *cam, cmn = *cam;
        vvs_ellipse ep, em;
        double col = fabs((double)H[0][6 + j]) + fabs((double)H[1][6 + j]);
        double scale = col > 1e-2 ? col : 1e-2;
        double h = FD_H_PARAM / scale;
        cp.p[j] = (vvs_real)((double)cam->p[j] + h);
        cmn.p[j] = (vvs_real)((double)cam->p[j] - h);
        h = ((double)cp.p[j] - (double)cmn.p[j]) / 2;
        assert_int_equal(vvs_disc_project(&cp, P, d, &ep, NULL), VVS_OK);
        assert_int_equal(vvs_disc_project(&cmn, P, d, &em, NULL), VVS_OK);
        *wi = tu_worst(*wi, rel_diff((double)H[0][6 + j], ((double)ep.c.x - (double)em.c.x) / (2 * h), scale));
        *wi = tu_worst(*wi, rel_diff((double)H[1][6 + j], ((double)ep.c.y - (double)em.c.y) / (2 * h), scale));
    }
    for (j = 6 + np; j < 6 + VVS_CAM_MAX_PARAMS; j++)
        assert_true(H[0][j] == VVS_R(0.0) && H[1][j] == VVS_R(0.0));
}

/* The centroid's interaction matrix against central differences, exact
 * for every lens: the pose by moving the camera along each twist axis, the
 * intrinsics one by one; near (0.12 m, discs of 35-60 px radius) and far
 * (1.2 m, 5-9 px) discs, frontal and tilted to 55 deg, from the centre of
 * the image to about 0.45 of its diagonal. */
static void test_jacobian_fd(void **state)
{
    static const double dist[2] = {0.12, 1.2}, tilt[2] = {0.0, 55.0};
    int32_t l, a, b, k;
    (void)state;
    for (l = 0; l < NLENS; l++) {
        vvs_camera cam;
        double wp = 0, wi = 0;
        lens(l, &cam);
        for (a = 0; a < 2; a++)
            for (b = 0; b < 2; b++)
                for (k = 0; k < 4; k++) {
                    double D = dist[a], f = 0.1 * k;
                    vvs_pose P = look(0.0, 0.0, D, tilt[b], 40.0 * k + 15.0, 30.0 * k);
                    vvs_disc d = disc_at(f * D * (k % 2 ? -0.9 : 0.8), f * D * (k / 2 ? 0.7 : -0.6),
                                         D * (a == 0 ? 0.06 + 0.012 * k : 0.008 + 0.002 * k));
                    d.img.x = (vvs_real)(300.0 + 9.0 * k); /* the radial models' distortion point */
                    d.img.y = (vvs_real)(200.0 - 7.0 * k);
                    jacobian_fd_one(&cam, &P, &d, &wp, &wi);
                }
        print_message("interaction matrix, %s lens %d, against central differences: pose columns "
                      "within %.2e, intrinsic columns within %.2e (relative)\n",
                      vvs_model_name(cam.model), (int)l, wp, wi);
        assert_true(wp <= FD_REL);
        assert_true(wi <= FD_REL);
    }
}

/* A vanishing disc is a point: its centroid and rows are the point's. */
static void test_small_disc_is_point(void **state)
{
    vvs_camera cam;
    vvs_pose P = look(0.02, 0.01, 0.4, 45.0, 30.0, 10.0);
    vvs_disc d = disc_at(0.03, -0.02, 1e-7);
    vvs_ellipse el;
    vvs_vec3 Xc;
    vvs_vec2 pix;
    vvs_real H[2][6 + VVS_CAM_MAX_PARAMS], Hp[2][6 + VVS_CAM_MAX_PARAMS];
    int32_t j;
    (void)state;
    tu_camera(VVS_MODEL_BROWN, &cam);
    assert_int_equal(vvs_disc_project(&cam, &P, &d, &el, H), VVS_OK);
    vvs_pose_apply(&P, &d.obj, &Xc);
    assert_int_equal(vvs_camera_point_jacobian(&cam, &Xc, &d.img, &pix, Hp), VVS_OK);
    assert_true(hypot((double)(el.c.x - pix.x), (double)(el.c.y - pix.y)) <= 1e-4);
    for (j = 0; j < 6 + VVS_CAM_MAX_PARAMS; j++) {
        assert_true(fabs((double)(H[0][j] - Hp[0][j])) <= 1e-3 * (1 + fabs((double)Hp[0][j])));
        assert_true(fabs((double)(H[1][j] - Hp[1][j])) <= 1e-3 * (1 + fabs((double)Hp[1][j])));
    }
}

/* ---- solvers on synthetic discs --------------------------------------- */

#define IMG_W 640
#define IMG_H 480
#define ROWS 6
#define COLS 9
#define NPT (ROWS * COLS)
#define NV 10
#define SPACING 0.025
static const double g_tilt[NV] = {0, 10, 20, 30, 40, 50, 60, 60, 45, 35};

static vvs_target circle_grid(void)
{
    vvs_target t;
    memset(&t, 0, sizeof t);
    t.type = VVS_TARGET_CIRCLES;
    t.rows = ROWS;
    t.cols = COLS;
    t.spacing = (vvs_real)SPACING;
    t.radius = (vvs_real)(SPACING / 3);
    return t;
}

/* View v of the sweep: the grid's centre moved about the frame, tilts to
 * 60 deg. */
static vvs_pose sweep_pose(int32_t v)
{
    vvs_pose P = look(SPACING * (COLS - 1) / 2, SPACING * (ROWS - 1) / 2, 0.40 + 0.03 * (v % 4),
                      g_tilt[v], 37.0 * v, 20.0 * v);
    P.t.x += (vvs_real)(0.05 * ((v % 3) - 1));
    P.t.y += (vvs_real)(0.04 * (((v / 3) % 3) - 1));
    return P;
}

/* The discs of the grid seen by cam at P, observed at their modelled
 * centroids plus noise, and the same centroids as points; 1 when every
 * centroid is inside the frame. */
static int synth_view(const vvs_camera *cam, const vvs_pose *P, double noise, vvs_rng *rng,
                      vvs_disc *discs, vvs_point *pts)
{
    vvs_target t = circle_grid();
    int32_t k, inside = 1;
    for (k = 0; k < NPT; k++) {
        vvs_ellipse el;
        vvs_disc *d = &discs[k];
        memset(d, 0, sizeof *d);
        assert_int_equal(vvs_target_point(&t, k, &d->obj), VVS_OK);
        d->radius = t.radius;
        assert_int_equal(vvs_camera_observe(cam, P, &d->obj, &d->img), VVS_OK);
        assert_int_equal(vvs_disc_project(cam, P, d, &el, NULL), VVS_OK);
        d->img.x = el.c.x + (vvs_real)noise * vvs_rng_gauss(rng);
        d->img.y = el.c.y + (vvs_real)noise * vvs_rng_gauss(rng);
        memcpy(d->mu, el.mu, sizeof el.mu);
        pts[k].obj = d->obj;
        pts[k].img = d->img;
        if (!(d->img.x > VVS_R(5.0) && d->img.x < (vvs_real)(IMG_W - 6) && d->img.y > VVS_R(5.0) &&
              d->img.y < (vvs_real)(IMG_H - 6)))
            inside = 0;
    }
    return inside;
}

/* translation (metres) and rotation (radians) between two poses */
static void pose_diff(const vvs_pose *a, const vvs_pose *b, double *dt, double *dr)
{
    vvs_real va[6], vb[6];
    assert_int_equal(vvs_pose_to_vec(a, va), VVS_OK);
    assert_int_equal(vvs_pose_to_vec(b, vb), VVS_OK);
    *dt = sqrt(pow((double)(va[0] - vb[0]), 2) + pow((double)(va[1] - vb[1]), 2) +
               pow((double)(va[2] - vb[2]), 2));
    *dr = tu_rot_angle(&a->R, &b->R);
}

static vvs_disc g_discs[NV][NPT];
static vvs_point g_pts[NV][NPT];
static vvs_pose g_truth[NV];
static vvs_real g_cwork[VVS_CALIB_WORK_LEN(NV)];

static void make_synth(const vvs_camera *cam, double noise, uint64_t seed)
{
    vvs_rng rng;
    int32_t v;
    vvs_rng_seed(&rng, seed);
    for (v = 0; v < NV; v++) {
        g_truth[v] = sweep_pose(v);
        if (!synth_view(cam, &g_truth[v], noise, &rng, g_discs[v], g_pts[v]))
            fail_msg("view %d: grid not in the frame (test setup)", (int)v);
    }
}

/* Pose from discs: the truth, where the centroids as points are biased. */
static void test_synth_pose(void **state)
{
    vvs_camera cam;
    int32_t v;
    double worst_d = 0, worst_p = 0;
    (void)state;
    tu_camera(VVS_MODEL_BROWN, &cam);
    make_synth(&cam, 0.0, 1);
    for (v = 0; v < NV; v++) {
        vvs_real V[6] = {VVS_R(0.004), VVS_R(-0.003), VVS_R(0.01), VVS_R(0.02), VVS_R(-0.015), VVS_R(0.01)};
        vvs_pose Pd = g_truth[v], Pp;
        vvs_report rep;
        double dt, dr;
        vvs_pose_move_camera(&Pd, V);
        Pp = Pd;
        assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[v], NPT, NULL, &Pd, &rep), VVS_OK);
        assert_int_equal(rep.err.n, NPT);
        pose_diff(&Pd, &g_truth[v], &dt, &dr);
        worst_d = tu_worst(worst_d, tu_worst(dt, dr));
        assert_int_equal(vvs_pose_solve(&cam, g_pts[v], NPT, NULL, &Pp, NULL), VVS_OK);
        pose_diff(&Pp, &g_truth[v], &dt, &dr);
        worst_p = tu_worst(worst_p, tu_worst(dt * 1000, dr * 180 / TEST_PI));
    }
    print_message("pose, noise-free discs r = s/3, tilts to 60 deg: discs within %.2e (m, rad); "
                  "centroids as points off by up to %.3f (mm or deg)\n", worst_d, worst_p);
    assert_true(worst_d <= SYN_POSE);
}

/* The camera's error over the central 80 % of the frame: the largest
 * distance between a pixel and its image through est of the ray truth
 * gives it. */
static double model_err(const vvs_camera *truth, const vvs_camera *est)
{
    int32_t i, j;
    double worst = 0;
    for (i = 0; i <= 16; i++)
        for (j = 0; j <= 12; j++) {
            vvs_vec2 pix, xn, back;
            pix.x = (vvs_real)(IMG_W * (0.1 + 0.8 * i / 16.0));
            pix.y = (vvs_real)(IMG_H * (0.1 + 0.8 * j / 12.0));
            assert_int_equal(vvs_camera_undistort(truth, &pix, &xn), VVS_OK);
            assert_int_equal(vvs_camera_distort(est, &xn, &back), VVS_OK);
            worst = tu_worst(worst, hypot((double)(back.x - pix.x), (double)(back.y - pix.y)));
        }
    return worst;
}

/* Start from the centroids as points (vvs_calibrate), then the discs. */
static void calib_both(vvs_model model, vvs_camera *pt, vvs_camera *dc, vvs_pose *ppt, vvs_pose *pdc,
                       vvs_report *rdc)
{
    vvs_view views[NV];
    vvs_disc_view dviews[NV];
    int32_t v;
    for (v = 0; v < NV; v++) {
        views[v].pts = g_pts[v];
        views[v].n = NPT;
    }
    memset(pt, 0, sizeof *pt);
    pt->model = model;
    pt->width = IMG_W;
    pt->height = IMG_H;
    assert_int_equal(vvs_calibrate(pt, views, NV, NULL, g_cwork, VVS_CALIB_WORK_LEN(NV), ppt, NULL, NULL),
                     VVS_OK);
    for (v = 0; v < NV; v++) {
        views[v].pts = NULL;
        views[v].n = 0;
        dviews[v].discs = g_discs[v];
        dviews[v].n = NPT;
        pdc[v] = ppt[v];
    }
    *dc = *pt;
    assert_int_equal(vvs_calib_solve_discs(dc, views, dviews, NV, NULL, g_cwork, VVS_CALIB_WORK_LEN(NV),
                                           pdc, rdc, NULL),
                     VVS_OK);
}

static void test_synth_calib(void **state)
{
    static const vvs_model models[2] = {VVS_MODEL_PERSPECTIVE, VVS_MODEL_BROWN};
    int32_t m, v, j;
    (void)state;
    for (m = 0; m < 2; m++) {
        vvs_camera cam, pt, dc;
        vvs_pose ppt[NV], pdc[NV];
        vvs_report rep;
        double kd = 0, kp = 0, td = 0, tp = 0;
        tu_camera(models[m], &cam);
        make_synth(&cam, 0.0, 2);
        calib_both(cam.model, &pt, &dc, ppt, pdc, &rep);
        for (j = 0; j < 4; j++) {
            kd = tu_worst(kd, fabs((double)(dc.p[j] - cam.p[j])) / (double)cam.p[VVS_P_PX]);
            kp = tu_worst(kp, fabs((double)(pt.p[j] - cam.p[j])) / (double)cam.p[VVS_P_PX]);
        }
        for (v = 0; v < NV; v++) {
            double dt, dr;
            pose_diff(&pdc[v], &g_truth[v], &dt, &dr);
            td = tu_worst(td, dt);
            pose_diff(&ppt[v], &g_truth[v], &dt, &dr);
            tp = tu_worst(tp, dt);
        }
        print_message("calibration (%s), noise-free discs r = s/3, tilts to 60 deg: discs px py u0 v0 "
                      "within %.2e (relative to px), poses %.2e m, model %.2e px; centroids as "
                      "points: %.2e, %.2e m, model %.3f px\n",
                      vvs_model_name(cam.model), kd, td, model_err(&cam, &dc), kp, tp,
                      model_err(&cam, &pt));
        assert_true(kd <= SYN_K_REL);
        assert_true(td <= SYN_POSE);
        assert_true(kp > 10 * kd); /* the bias the points carry */
    }
}

/* Points and discs in the same views: the first row and one more as exact
 * points (the projected centres of markers), the rest discs. */
#define NMIX (COLS + 1)
static void test_mixed(void **state)
{
    vvs_camera cam, est;
    vvs_view views[NV];
    vvs_disc_view dviews[NV];
    vvs_pose poses[NV];
    vvs_report rep;
    int32_t v, k, j;
    double kd = 0;
    (void)state;
    tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
    make_synth(&cam, 0.0, 3);
    for (v = 0; v < NV; v++) {
        vvs_real V[6] = {VVS_R(0.003), VVS_R(0.002), VVS_R(-0.01), VVS_R(-0.01), VVS_R(0.02), VVS_R(0.005)};
        for (k = 0; k < NMIX; k++)
            assert_int_equal(vvs_camera_observe(&cam, &g_truth[v], &g_pts[v][k].obj, &g_pts[v][k].img), VVS_OK);
        views[v].pts = g_pts[v];
        views[v].n = NMIX;
        dviews[v].discs = g_discs[v] + NMIX;
        dviews[v].n = NPT - NMIX;
        poses[v] = g_truth[v];
        vvs_pose_move_camera(&poses[v], V);
    }
    est = cam;
    est.p[VVS_P_PX] *= VVS_R(1.02);
    est.p[VVS_P_PY] *= VVS_R(0.99);
    est.p[VVS_P_U0] += VVS_R(4.0);
    est.p[VVS_P_V0] -= VVS_R(3.0);
    assert_int_equal(vvs_calib_solve_discs(&est, views, dviews, NV, NULL, g_cwork, VVS_CALIB_WORK_LEN(NV),
                                           poses, &rep, NULL),
                     VVS_OK);
    assert_int_equal(rep.err.n, NV * NPT);
    for (j = 0; j < 4; j++)
        kd = tu_worst(kd, fabs((double)(est.p[j] - cam.p[j])) / (double)cam.p[VVS_P_PX]);
    assert_true(kd <= SYN_K_REL);
    /* and one view's pose from both kinds */
    poses[0] = g_truth[0];
    {
        vvs_real V[6] = {VVS_R(0.003), VVS_R(0.002), VVS_R(-0.01), VVS_R(-0.01), VVS_R(0.02), VVS_R(0.005)};
        double dt, dr;
        vvs_pose_move_camera(&poses[0], V);
        assert_int_equal(vvs_pose_solve_discs(&cam, g_pts[0], NMIX, g_discs[0] + NMIX, NPT - NMIX, NULL,
                                              &poses[0], &rep),
                         VVS_OK);
        pose_diff(&poses[0], &g_truth[0], &dt, &dr);
        assert_true(dt <= SYN_POSE && dr <= SYN_POSE);
    }
}

/* ---- bad input, outputs untouched ------------------------------------- */

static void test_bad_input(void **state)
{
    vvs_camera cam;
    vvs_pose P = look(0.0, 0.0, 0.4, 30.0, 0.0, 0.0), P0;
    vvs_disc d = disc_at(0.01, 0.0, 0.005), bad;
    vvs_ellipse el, el0;
    vvs_real H[2][6 + VVS_CAM_MAX_PARAMS], H0[2][6 + VVS_CAM_MAX_PARAMS];
    vvs_solve_opts o;
    vvs_report rep;
    vvs_view view;
    vvs_disc_view dview;
    vvs_camera c0;
    (void)state;
    tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
    memset(&el, 0x5a, sizeof el);
    memset(H, 0x5a, sizeof H);
    el0 = el;
    memcpy(H0, H, sizeof H);
    assert_int_equal(vvs_disc_project(NULL, &P, &d, &el, H), VVS_ERR_INVALID);
    assert_int_equal(vvs_disc_project(&cam, NULL, &d, &el, H), VVS_ERR_INVALID);
    assert_int_equal(vvs_disc_project(&cam, &P, NULL, &el, H), VVS_ERR_INVALID);
    assert_int_equal(vvs_disc_project(&cam, &P, &d, NULL, H), VVS_ERR_INVALID);
    bad = d;
    bad.radius = VVS_R(0.0);
    assert_int_equal(vvs_disc_project(&cam, &P, &bad, &el, H), VVS_ERR_INVALID);
    bad.radius = VVS_R(-0.01);
    assert_int_equal(vvs_disc_project(&cam, &P, &bad, &el, H), VVS_ERR_INVALID);
    bad = d;
    bad.obj.x = (vvs_real)NAN;
    assert_int_equal(vvs_disc_project(&cam, &P, &bad, &el, H), VVS_ERR_NONFINITE);
    bad = d;
    bad.radius = (vvs_real)INFINITY;
    assert_int_equal(vvs_disc_project(&cam, &P, &bad, &el, H), VVS_ERR_NONFINITE);
    /* a disc reaching through the camera plane: its centre in front */
    bad = d;
    bad.radius = VVS_R(2.0);
    assert_int_equal(vvs_disc_project(&cam, &P, &bad, &el, H), VVS_ERR_BEHIND_CAMERA);
    assert_memory_equal(&el, &el0, sizeof el);
    assert_memory_equal(H, H0, sizeof H);
    /* the solvers */
    make_synth(&cam, 0.0, 4);
    P0 = g_truth[5]; /* tilted: a large disc reaches the camera plane */
    P = P0;
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], 3, NULL, &P, &rep), VVS_ERR_TOO_FEW_POINTS);
    assert_int_equal(vvs_pose_solve_discs(&cam, g_pts[5], 2, g_discs[5], 3, NULL, &P, &rep), VVS_ERR_TOO_FEW_POINTS);
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, NULL, 10, NULL, &P, &rep), VVS_ERR_INVALID);
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], -1, NULL, &P, &rep), VVS_ERR_INVALID);
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], NPT, NULL, NULL, &rep), VVS_ERR_INVALID);
    memset(&o, 0, sizeof o);
    o.robust = VVS_ROBUST_HUBER;
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], NPT, &o, &P, &rep), VVS_ERR_INVALID);
    g_discs[5][5].img.y = (vvs_real)NAN;
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], NPT, NULL, &P, &rep), VVS_ERR_NONFINITE);
    g_discs[5][5].img.y = VVS_R(100.0);
    g_discs[5][6].radius = VVS_R(0.0);
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], NPT, NULL, &P, &rep), VVS_ERR_INVALID);
    g_discs[5][6].radius = VVS_R(2.0); /* through the camera plane */
    assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[5], NPT, NULL, &P, &rep), VVS_ERR_BEHIND_CAMERA);
    assert_memory_equal(&P, &P0, sizeof P);
    /* calibration */
    make_synth(&cam, 0.0, 4);
    view.pts = NULL;
    view.n = 0;
    dview.discs = g_discs[0];
    dview.n = NPT;
    c0 = cam;
    assert_int_equal(vvs_calib_solve_discs(&cam, &view, NULL, 1, NULL, g_cwork, VVS_CALIB_WORK_LEN(1), &P, &rep, NULL),
                     VVS_ERR_INVALID);
    assert_int_equal(vvs_calib_solve_discs(&cam, NULL, &dview, 1, NULL, g_cwork, VVS_CALIB_WORK_LEN(1), &P, &rep, NULL),
                     VVS_ERR_INVALID);
    assert_int_equal(vvs_calib_solve_discs(&cam, &view, &dview, 0, NULL, g_cwork, VVS_CALIB_WORK_LEN(1), &P, &rep, NULL),
                     VVS_ERR_TOO_FEW_POINTS);
    assert_int_equal(vvs_calib_solve_discs(&cam, &view, &dview, 1, NULL, g_cwork, 10, &P, &rep, NULL),
                     VVS_ERR_CAPACITY);
    view.n = -1;
    assert_int_equal(vvs_calib_solve_discs(&cam, &view, &dview, 1, NULL, g_cwork, VVS_CALIB_WORK_LEN(1), &P, &rep, NULL),
                     VVS_ERR_INVALID);
    assert_memory_equal(&cam, &c0, sizeof cam);
    assert_memory_equal(&P, &P0, sizeof P);
}

/* ---- rendered circle grids -------------------------------------------- */

static uint8_t g_img[IMG_W * IMG_H];
static vvs_real g_rwork[VVS_RENDER_WORK_LEN(IMG_W)];
static vvs_real g_dwork[VVS_DETECT_WORK_LEN(IMG_W, ROWS, COLS)];

static vvs_image frame(void)
{
    vvs_image im;
    im.data = g_img;
    im.width = IMG_W;
    im.height = IMG_H;
    im.stride = IMG_W;
    im.pixel_stride = 1;
    return im;
}

static void render(const vvs_target *t, const vvs_camera *cam, const vvs_pose *P, double noise,
                   double blur, uint64_t seed)
{
    vvs_render_opts o;
    vvs_image_mut out;
    memset(&o, 0, sizeof o);
    o.noise_sigma = (vvs_real)noise;
    o.blur_sigma = (vvs_real)blur;
    o.offset = VVS_R(30.0);
    o.gain = VVS_R(180.0);
    o.seed = seed;
    out.data = g_img;
    out.width = IMG_W;
    out.height = IMG_H;
    out.stride = IMG_W;
    assert_int_equal(vvs_render_target(t, cam, P, &o, g_rwork, VVS_RENDER_WORK_LEN(IMG_W), &out, NULL, 0),
                     VVS_OK);
}

/* A symmetric grid's detection in the truth's order: the detector picks one
 * of the two orderings of a half-turn symmetric grid by the image position
 * rule (vvs/detect.h), the truth is the target's; reversed when the first
 * disc is nearer to the last one's truth. */
static void align(const vvs_camera *cam, const vvs_pose *P, vvs_disc *det, int32_t n)
{
    vvs_vec2 p0;
    int32_t k;
    assert_int_equal(vvs_camera_observe(cam, P, &det[0].obj, &p0), VVS_OK);
    if (hypot((double)(det[n - 1].img.x - p0.x), (double)(det[n - 1].img.y - p0.y)) >
        hypot((double)(det[0].img.x - p0.x), (double)(det[0].img.y - p0.y)))
        return;
    for (k = 0; k < n / 2; k++) {
        vvs_disc a = det[k], b = det[n - 1 - k];
        det[k].img = b.img;
        memcpy(det[k].mu, b.mu, sizeof b.mu);
        det[n - 1 - k].img = a.img;
        memcpy(det[n - 1 - k].mu, a.mu, sizeof a.mu);
    }
}

/* The detector's discs against the exact images (perspective camera): the
 * centroids unbiased, the moments the disc's plus the blur's variance. */
static void test_detector_moments(void **state)
{
    static const double blur[2] = {0.0, 0.7};
    vvs_camera cam;
    vvs_target t = circle_grid();
    int32_t b, v, k;
    (void)state;
    tu_camera(VVS_MODEL_PERSPECTIVE, &cam);
    for (b = 0; b < 2; b++) {
        double s2c = 0, s2b = 0, worst_mu = 0, mean_mu[3] = {0, 0, 0};
        int32_t n = 0;
        for (v = 0; v < NV; v++) {
            vvs_pose P = sweep_pose(v);
            vvs_image im = frame();
            vvs_disc det[NPT];
            vvs_point cpts[NPT];
            render(&t, &cam, &P, 0.0, blur[b], (uint64_t)v);
            assert_int_equal(vvs_detect_discs(&im, sizeof g_img, &t, NULL, g_dwork, sizeof g_dwork / sizeof g_dwork[0],
                                              det, NPT, NULL),
                             VVS_OK);
            assert_int_equal(vvs_detect_circles(&im, sizeof g_img, &t, NULL, g_dwork, sizeof g_dwork / sizeof g_dwork[0],
                                                cpts, NPT, NULL),
                             VVS_OK);
            align(&cam, &P, det, NPT);
            for (k = 0; k < NPT; k++) {
                vvs_ellipse el;
                vvs_vec2 pc;
                double ex = 0, d;
                int32_t j;
                assert_true((det[k].img.x == cpts[k].img.x && det[k].img.y == cpts[k].img.y) ||
                            (det[k].img.x == cpts[NPT - 1 - k].img.x &&
                             det[k].img.y == cpts[NPT - 1 - k].img.y));
                assert_true(det[k].radius == t.radius);
                assert_int_equal(vvs_disc_project(&cam, &P, &det[k], &el, NULL), VVS_OK);
                assert_int_equal(vvs_camera_observe(&cam, &P, &det[k].obj, &pc), VVS_OK);
                d = hypot((double)(det[k].img.x - el.c.x), (double)(det[k].img.y - el.c.y));
                s2c += d * d;
                d = hypot((double)(det[k].img.x - pc.x), (double)(det[k].img.y - pc.y));
                s2b += d * d;
                for (j = 0; j < 3; j++) {
                    ex = (double)el.mu[j] + (j == 1 ? 0.0 : blur[b] * blur[b]);
                    mean_mu[j] += (double)det[k].mu[j] - ex;
                    worst_mu = tu_worst(worst_mu, fabs((double)det[k].mu[j] - ex) /
                                                  tu_worst((double)el.mu[0], (double)el.mu[2]));
                }
                n++;
            }
        }
        print_message("detector, blur %.1f px, no noise, r = s/3, tilts to 60 deg: centroid RMS %.4f px "
                      "against the exact ellipse (%.4f px against the projected centres); moments minus "
                      "(exact + blur^2): mean %.4f %.4f %.4f px^2, worst %.4f relative\n",
                      blur[b], sqrt(s2c / n), sqrt(s2b / n), mean_mu[0] / n, mean_mu[1] / n,
                      mean_mu[2] / n, worst_mu);
        assert_true(sqrt(s2c / n) <= DET_C_RMS_PX);
        assert_true(worst_mu <= DET_MU_REL);
    }
}

/* Errors of a calibration against the truth: the largest of px py u0 v0
 * (pixels), the model over the central 80 % (pixels), the worst pose
 * (degrees, millimetres). */
typedef struct calib_err {
    double k_px, model_px, rot_deg, trans_mm;
} calib_err;

static calib_err calib_error(const vvs_camera *truth, const vvs_camera *est, const vvs_pose *poses)
{
    calib_err ce;
    int32_t j, v;
    memset(&ce, 0, sizeof ce);
    for (j = 0; j < 4; j++)
        ce.k_px = tu_worst(ce.k_px, fabs((double)(est->p[j] - truth->p[j])));
    ce.model_px = model_err(truth, est);
    for (v = 0; v < NV; v++) {
        double dt, dr;
        pose_diff(&poses[v], &g_truth[v], &dt, &dr);
        ce.rot_deg = tu_worst(ce.rot_deg, dr * 180 / TEST_PI);
        ce.trans_mm = tu_worst(ce.trans_mm, dt * 1000);
    }
    return ce;
}

static void print_err(const char *name, const calib_err *e)
{
    print_message("  %-28s px/py/u0/v0 within %.3f px, model %.3f px, poses %.4f deg %.3f mm\n", name,
                  e->k_px, e->model_px, e->rot_deg, e->trans_mm);
}

/* One noise draw (seed) of the check: the chessboard's, the
 * centroids' and the discs' errors; the worst pose translation under the
 * true camera of each. */
static void rendered_once(vvs_model model, uint64_t seed, calib_err e[3], double pose_mm[3], double *rms)
{
    static vvs_point cb[NV][NPT];
    vvs_camera cam, ccb, pt, dc;
    vvs_target tc = circle_grid(), tb;
    vvs_view views[NV];
    vvs_pose pcb[NV], ppt[NV], pdc[NV];
    vvs_report rep;
    int32_t v, k;
    memset(&tb, 0, sizeof tb);
    tb.type = VVS_TARGET_CHESSBOARD;
    tb.rows = ROWS;
    tb.cols = COLS;
    tb.spacing = (vvs_real)SPACING;
    tu_camera(model, &cam);
    for (v = 0; v < NV; v++) {
        vvs_image im = frame();
        g_truth[v] = sweep_pose(v);
        render(&tb, &cam, &g_truth[v], E2E_NOISE, 0.7, seed * 1000 + 100 + (uint64_t)v);
        assert_int_equal(vvs_detect_chessboard(&im, sizeof g_img, &tb, NULL, g_dwork,
                                               sizeof g_dwork / sizeof g_dwork[0], cb[v], NPT, NULL),
                         VVS_OK);
        render(&tc, &cam, &g_truth[v], E2E_NOISE, 0.7, seed * 1000 + 200 + (uint64_t)v);
        assert_int_equal(vvs_detect_discs(&im, sizeof g_img, &tc, NULL, g_dwork,
                                          sizeof g_dwork / sizeof g_dwork[0], g_discs[v], NPT, NULL),
                         VVS_OK);
        align(&cam, &g_truth[v], g_discs[v], NPT);
        for (k = 0; k < NPT; k++) {
            g_pts[v][k].obj = g_discs[v][k].obj;
            g_pts[v][k].img = g_discs[v][k].img;
        }
        views[v].pts = cb[v];
        views[v].n = NPT;
    }
    memset(&ccb, 0, sizeof ccb);
    ccb.model = model;
    ccb.width = IMG_W;
    ccb.height = IMG_H;
    assert_int_equal(vvs_calibrate(&ccb, views, NV, NULL, g_cwork, VVS_CALIB_WORK_LEN(NV), pcb, NULL, NULL),
                     VVS_OK);
    calib_both(model, &pt, &dc, ppt, pdc, &rep);
    *rms = (double)rep.err.rms_px;
    e[0] = calib_error(&cam, &ccb, pcb);
    e[1] = calib_error(&cam, &pt, ppt);
    e[2] = calib_error(&cam, &dc, pdc);
    pose_mm[0] = pose_mm[1] = pose_mm[2] = 0;
    for (v = 0; v < NV; v++) {
        vvs_pose a, b, c;
        double dt, dr;
        assert_int_equal(vvs_pose_estimate(&cam, cb[v], NPT, NULL, &a, NULL, NULL), VVS_OK);
        assert_int_equal(vvs_pose_estimate(&cam, g_pts[v], NPT, NULL, &b, NULL, NULL), VVS_OK);
        c = b;
        assert_int_equal(vvs_pose_solve_discs(&cam, NULL, 0, g_discs[v], NPT, NULL, &c, NULL), VVS_OK);
        pose_diff(&a, &g_truth[v], &dt, &dr);
        pose_mm[0] = tu_worst(pose_mm[0], dt * 1000);
        pose_diff(&b, &g_truth[v], &dt, &dr);
        pose_mm[1] = tu_worst(pose_mm[1], dt * 1000);
        pose_diff(&c, &g_truth[v], &dt, &dr);
        pose_mm[2] = tu_worst(pose_mm[2], dt * 1000);
    }
}

/* The check on one lens (the test's Brown or fisheye lens): the
 * same ten views (tilts 0-60 deg, noise 2 grey levels, blur 0.7 px) of a
 * 9x6 circle grid (25 mm, r = s/3) and of a 9x6 chessboard (25 mm
 * squares), each detected and calibrated: the circle grid as points (its
 * centroids), as discs, and the chessboard; the errors averaged over
 * `seeds` noise draws (one draw is one sample of each calibration's
 * scatter). */
static void rendered_lens(vvs_model model, int32_t seeds)
{
    static const char *const names[3] = {"chessboard", "circle grid as points", "circle grid as discs"};
    calib_err mean[3];
    double pose_mm[3] = {0, 0, 0}, rms = 0;
    int32_t sd, i;
    memset(mean, 0, sizeof mean);
    for (sd = 0; sd < seeds; sd++) {
        calib_err e[3];
        double pm[3], r;
        rendered_once(model, (uint64_t)sd, e, pm, &r);
        rms += r / seeds;
        for (i = 0; i < 3; i++) {
            mean[i].k_px += e[i].k_px / seeds;
            mean[i].model_px += e[i].model_px / seeds;
            mean[i].rot_deg += e[i].rot_deg / seeds;
            mean[i].trans_mm += e[i].trans_mm / seeds;
            pose_mm[i] += pm[i] / seeds;
        }
    }
    print_message("rendered, 10 views, tilts 0-60 deg, %s lens, noise %.0f, blur 0.7, 9x6 at 25 mm, "
                  "mean over %d noise draws (reprojection RMS of the discs %.4f px):\n",
                  vvs_model_name(model), E2E_NOISE, (int)seeds, rms);
    for (i = 0; i < 3; i++)
        print_err(names[i], &mean[i]);
    print_message("  pose under the true camera, worst translation: chessboard %.3f mm, centroids "
                  "as points %.3f mm, discs %.3f mm\n", pose_mm[0], pose_mm[1], pose_mm[2]);
    assert_true(mean[2].k_px <= tu_worst(E2E_VS_CB * mean[0].k_px, E2E_K_FLOOR_PX));
    assert_true(mean[2].model_px <= tu_worst(E2E_VS_CB * mean[0].model_px, E2E_MODEL_FLOOR_PX));
    assert_true(mean[2].trans_mm <= tu_worst(E2E_VS_CB * mean[0].trans_mm, E2E_MM_FLOOR));
    assert_true(pose_mm[2] <= tu_worst(E2E_VS_CB * pose_mm[0], E2E_MM_FLOOR));
    assert_true(mean[2].k_px < mean[1].k_px); /* the bias gone */
}

/* The Brown lens over E2E_SEEDS draws, the fisheye lens over
 * E2E_SEEDS_FISHEYE (VVS_TEST_SHORT=1, sanitizers and qemu: the first
 * E2E_SEEDS_SHORT draws of the Brown lens, no fisheye: the host stages run
 * it in double and float). */
static void test_rendered_calibration(void **state)
{
    const char *sh = getenv("VVS_TEST_SHORT");
    const int shrt = sh && sh[0] == '1';
    (void)state;
    rendered_lens(VVS_MODEL_BROWN, shrt ? E2E_SEEDS_SHORT : E2E_SEEDS);
    if (!shrt)
        rendered_lens(VVS_MODEL_FISHEYE, E2E_SEEDS_FISHEYE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perspective_exact),   cmocka_unit_test(test_distortion_bound),
        cmocka_unit_test(test_jacobian_fd),         cmocka_unit_test(test_small_disc_is_point),
        cmocka_unit_test(test_synth_pose),          cmocka_unit_test(test_synth_calib),
        cmocka_unit_test(test_mixed),               cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_detector_moments),    cmocka_unit_test(test_rendered_calibration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
