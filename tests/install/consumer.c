/* consumer.c - an integrator's program built against an installed vvs
 * (tests/install/test_install.sh builds it with pkg-config and with
 * find_package): the core solves a pose on made-up points, the host
 * library writes them to a .pts file and reads them back.  Public API
 * only.  Prints "reals: float|double"; exit status 0 when all is well.
 *   consumer FILE.pts
 */
#include <math.h>
#include <stdio.h>
#include "vvs.h"
#include "vvs/host/pts.h" /* the host library: pts_* below */

#define NPTS 8

static vvs_point pts[NPTS];
static vvs_point written[NPTS], read_back[NPTS];
static vvs_pts_set set, back;

/* Points of a 2 x 4 non-planar target seen from t = (0.01, -0.02, 0.5) m. */
static int make_points(const vvs_camera *cam)
{
    int32_t i;
    for (i = 0; i < NPTS; i++) {
        vvs_vec3 Xc;
        pts[i].obj.x = VVS_R(0.05) * (vvs_real)(i % 4) - VVS_R(0.075);
        pts[i].obj.y = VVS_R(0.08) * (vvs_real)(i / 4) - VVS_R(0.04);
        pts[i].obj.z = VVS_R(0.02) * (vvs_real)(i % 3);
        Xc.x = pts[i].obj.x + VVS_R(0.01);
        Xc.y = pts[i].obj.y - VVS_R(0.02);
        Xc.z = pts[i].obj.z + VVS_R(0.5);
        if (vvs_camera_project(cam, &Xc, NULL, &pts[i].img) != VVS_OK)
            return 1;
    }
    return 0;
}

static int solve_pose(const vvs_camera *cam)
{
    vvs_pose pose = {{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, {0, 0, VVS_R(0.45)}};
    vvs_report rep;
    vvs_err e = vvs_pose_solve(cam, pts, NPTS, NULL, &pose, &rep);
    if (e != VVS_OK) {
        printf("vvs_pose_solve: %s\n", vvs_strerror(e));
        return 1;
    }
    return fabs((double)pose.t.x - 0.01) + fabs((double)pose.t.y + 0.02) +
                   fabs((double)pose.t.z - 0.5) > 1e-4;
}

static int pts_round_trip(const char *path)
{
    vvs_diag d;
    int32_t i;
    vvs_pts_init(&set, written, NPTS);
    vvs_pts_init(&back, read_back, NPTS);
    set.width = 640;
    set.height = 480;
    if (vvs_pts_add_view(&set, "v0", NULL, pts, NPTS, &d) != VVS_OK || vvs_pts_write_file(path, &set, &d) != VVS_OK ||
        vvs_pts_read(&back, path, &d) != VVS_OK) {
        printf("%s: %s\n", path, d.msg);
        return 1;
    }
    if (back.nviews != 1 || back.npts != NPTS || back.width != 640)
        return 1;
    for (i = 0; i < NPTS; i++) /* %.17g: every real comes back exactly */
        if (read_back[i].img.x != pts[i].img.x || read_back[i].obj.z != pts[i].obj.z)
            return 1;
    return 0;
}

int main(int argc, char **argv)
{
    vvs_camera cam;
    if (argc != 2 || vvs_camera_init(&cam, VVS_MODEL_PERSPECTIVE, 640, 480, 800, 800, 320, 240) != VVS_OK)
        return 2;
    if (make_points(&cam) || solve_pose(&cam)) {
        printf("core: pose FAILED\n");
        return 1;
    }
    if (pts_round_trip(argv[1])) {
        printf("host: .pts round trip FAILED\n");
        return 1;
    }
    printf("core: pose solved; host: .pts written and read back; reals: %s\n",
           VVS_REAL_IS_FLOAT ? "float" : "double");
    return 0;
}
