/* testutil.h - shared helpers for the unit tests. */
#ifndef VVS_TESTUTIL_H
#define VVS_TESTUTIL_H

#include "vvs.h"
#include "vvs/synth.h"

/* A realistic camera of each model (640x480, px ~ 600). */
void tu_camera(vvs_model model, vvs_camera *cam);

/* A 9x6 board (25 mm) seen from a look-at pose; returns point count. */
int32_t tu_board_view(const vvs_camera *cam, double distance, double tilt, double az, double roll,
                      double noise, vvs_rng *rng, vvs_point *pts, vvs_pose *truth);

/* Fills a canary pattern before and after a buffer region and checks it. */
#define TU_CANARY 0xA5u
void tu_canary_fill(unsigned char *buf, size_t len);
int tu_canary_ok(const unsigned char *buf, size_t len);

/* Relative difference |a - b| / max(|b|, floor). */
double tu_rel(double a, double b, double floor);

/* The worse of two errors: the larger, and NaN if either is NaN (fmax
 * would drop a NaN error and pass). Out of line on purpose: gcc 12 for
 * aarch64 crashes vectorising fmax reductions over widened floats. */
double tu_worst(double a, double b);
/* The angle of the rotation A B^T, radians, in double (atan2 of its axis
 * part and its trace part): exact for small angles, where the acos of a
 * float trace rounds to 0. */
double tu_rot_angle(const vvs_mat3 *A, const vvs_mat3 *B);

#endif
