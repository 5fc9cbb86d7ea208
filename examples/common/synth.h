/* synth.h - deterministic synthetic calibration data (host side).
 *
 * Used by the demo, the tests and the benchmarks so every consumer solves the
 * same problems.  Random numbers come from a seeded splitmix64 generator, so a
 * seed gives the same data on every machine.
 */
#ifndef VVS_SYNTH_H
#define VVS_SYNTH_H

#include "vvs.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct synth_rng {
    uint64_t s;
} synth_rng;

void synth_seed(synth_rng *r, uint64_t seed);
double synth_uniform(synth_rng *r);            /* [0, 1) */
double synth_gauss(synth_rng *r);              /* N(0, 1) */

/* Planar chessboard of rows x cols inner corners, square metres apart, on
 * Z = 0, origin at the first corner, x along columns.  Returns the count. */
int32_t synth_board(int32_t rows, int32_t cols, double square, vvs_vec3 *out, int32_t cap);

/* The paper's rig: three orthogonal planes (X=0, Y=0, Z=0 faces of a cube
 * corner), 8x8 points per plane minus the shared edges, spacing in metres;
 * returns min(cap, count) points (192 for the full rig). */
int32_t synth_rig(double spacing, vvs_vec3 *out, int32_t cap);

/* A camera pose looking at centre (object frame) from distance metres, with
 * the optical axis tilted by tilt_deg about a direction at azimuth az_deg
 * and rolled by roll_deg about the axis. */
void synth_look_at(const vvs_vec3 *centre, double distance, double tilt_deg, double az_deg,
                   double roll_deg, vvs_pose *cMo);

/* Project obj[n] through cam and cMo, add N(0, noise_px^2) to each pixel
 * coordinate, write pts[n].  Returns VVS_OK, or an error if a point falls
 * behind the camera or cannot be distorted. */
vvs_err synth_observe(const vvs_camera *cam, const vvs_pose *cMo, const vvs_vec3 *obj, int32_t n,
                      double noise_px, synth_rng *rng, vvs_point *pts);

/* Count of points of pts[n] inside [0, width) x [0, height). */
int32_t synth_count_inside(const vvs_point *pts, int32_t n, int32_t width, int32_t height);

#ifdef __cplusplus
}
#endif

#endif /* VVS_SYNTH_H */
