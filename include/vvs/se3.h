/* vvs/se3.h - rotations and rigid transforms (poses).
 *
 * Theory: a pose cMo maps object to camera, Xc = R Xo + t.  The rotation
 * vector r = theta*u (axis u, angle theta in radians) gives R by Rodrigues'
 * formula R = cos(theta) I + (1 - cos(theta)) u u^T + sin(theta) [u]x
 * (paper eq. 27).  A twist V = [v w] (camera frame, metres and radians per
 * unit time) integrates over unit time to exp(V) = (exp([w]x), J(w) v), with
 * J the left Jacobian of SO(3).
 */
#ifndef VVS_SE3_H
#define VVS_SE3_H

#include "vvs/types.h"
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Rotation matrix of a rotation vector (radians). */
void vvs_rotvec_to_mat(const vvs_vec3 *r, vvs_mat3 *R);

/* Rotation vector (radians, angle in [0, pi]) of a rotation matrix.
 * Returns VVS_ERR_NONFINITE on NaN/Inf, VVS_ERR_INVALID if R is not a
 * rotation to within 1e-3 (orthonormality and det = +1). */
vvs_err vvs_mat_to_rotvec(const vvs_mat3 *R, vvs_vec3 *r);

/* Pose from / to its minimal form v = [tx ty tz rx ry rz] (metres, radians). */
void vvs_pose_from_vec(const vvs_real v[6], vvs_pose *pose);
vvs_err vvs_pose_to_vec(const vvs_pose *pose, vvs_real v[6]);

/* Xc = R Xo + t */
void vvs_pose_apply(const vvs_pose *pose, const vvs_vec3 *Xo, vvs_vec3 *Xc);

/* out = a * b (apply b first).  out may alias a or b. */
void vvs_pose_compose(const vvs_pose *a, const vvs_pose *b, vvs_pose *out);

/* out = pose^-1.  out may alias pose. */
void vvs_pose_inverse(const vvs_pose *pose, vvs_pose *out);

/* Exponential map of a twist V = [vx vy vz wx wy wz] over unit time. */
void vvs_pose_exp(const vvs_real V[6], vvs_pose *out);

/* The VVS update of eq. 7: the virtual camera moves by V,
 * cMo <- exp(V)^-1 * cMo.  Re-orthonormalises R. */
void vvs_pose_move_camera(vvs_pose *cMo, const vvs_real V[6]);

/* Angle of R_a^T R_b in radians and |t_a - t_b| in metres. */
void vvs_pose_distance(const vvs_pose *a, const vvs_pose *b, vvs_real *angle_rad, vvs_real *dist_m);

#ifdef __cplusplus
}
#endif

#endif /* VVS_SE3_H */
