/* vvs/types.h - the real type, small fixed-size vectors and matrices, poses.
 *
 * Theory / conventions (stated once for the whole library):
 * - vvs_real is float when built with VVS_USE_FLOAT, double otherwise.
 *   Write literals as VVS_R(1.5) so float builds stay -Wdouble-promotion clean.
 * - Matrices are row-major: m[row][col].
 * - A pose is camera-from-object, cMo: Xc = R * Xo + t, t in metres.
 *   Its minimal form is [tx ty tz rx ry rz] with r = theta*u, the rotation
 *   vector (OpenCV's rvec, ViSP's vpThetaUVector), in radians.
 * - A camera velocity (twist) is [vx vy vz wx wy wz] in the camera frame, as
 *   in visual servoing; a VVS step moves the virtual camera by it:
 *   cMo <- exp(V)^-1 * cMo.
 * - Pixels: u is the column, v the row, continuous, the centre of the
 *   top-left pixel at (0, 0) (OpenCV and ViSP convention).
 */
#ifndef VVS_TYPES_H
#define VVS_TYPES_H

#include <stddef.h>
#include <stdint.h>
#include "vvs/config.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef VVS_USE_FLOAT
typedef float vvs_real;
#define VVS_R(x) (x##f)
#define VVS_REAL_IS_FLOAT 1
#define VVS_EPS 1.1920929e-07f /* machine epsilon of vvs_real */
#else
typedef double vvs_real;
#define VVS_R(x) (x)
#define VVS_REAL_IS_FLOAT 0
#define VVS_EPS 2.2204460492503131e-16 /* machine epsilon of vvs_real */
#endif

/* Precision check at link time.  Every translation unit that includes this
 * header references the symbol of its precision, vvs_abi_double_v1 or
 * vvs_abi_float_v1, and the library defines only the one it was built with
 * (src/abi.c): a program compiled with -DVVS_USE_FLOAT linked with a double
 * libvvs (or the reverse) fails to link ("undefined reference to
 * vvs_abi_float_v1") instead of passing reals of the wrong size.  The
 * reference is an address in a non-allocated, retained ELF section
 * (.vvs_abi): no code, no flash, no RAM, kept by --gc-sections and -s.  It
 * needs a GNU-compatible compiler, an ELF target and binutils >= 2.36 (the
 * "R" section flag); elsewhere, or with -DVVS_NO_ABI_CHECK, there is no
 * check.  _v1 is bumped when a public struct changes layout. */
#ifdef VVS_USE_FLOAT
#define VVS_ABI_SYMBOL "vvs_abi_float_v1"
#else
#define VVS_ABI_SYMBOL "vvs_abi_double_v1"
#endif
#if defined(__GNUC__) && defined(__ELF__) && !defined(VVS_NO_ABI_CHECK) && !defined(VVS__ABI_DEFINE)
__asm__(".pushsection .vvs_abi,\"R\",%progbits\n\t.dc.a " VVS_ABI_SYMBOL "\n\t.popsection");
#endif

typedef struct vvs_vec2 {
    vvs_real x, y;
} vvs_vec2;

typedef struct vvs_vec3 {
    vvs_real x, y, z;
} vvs_vec3;

typedef struct vvs_mat3 {
    vvs_real m[3][3];
} vvs_mat3;

/* Rigid transform cMo: Xc = R Xo + t.  R is orthonormal, t in metres. */
typedef struct vvs_pose {
    vvs_mat3 R;
    vvs_vec3 t;
} vvs_pose;

/* One 2-D/3-D correspondence. */
typedef struct vvs_point {
    vvs_vec3 obj; /* metres, target (object) frame */
    vvs_vec2 img; /* pixels, observed */
} vvs_point;

#ifdef __cplusplus
}
#endif

#endif /* VVS_TYPES_H */
