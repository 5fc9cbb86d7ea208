/* vvs.h - umbrella header of the vvs core. */
#ifndef VVS_H
#define VVS_H

#include "vvs/config.h"
#include "vvs/types.h"
#include "vvs/error.h"
#include "vvs/se3.h"
#include "vvs/camera.h"
#include "vvs/solve.h"
#include "vvs/pose.h"
#include "vvs/calib.h"
#include "vvs/image.h"
#include "vvs/target.h"
#include "vvs/render.h"
#include "vvs/detect.h"
#include "vvs/track.h"
#include "vvs/rng.h"
#include "vvs/synth.h"

#define VVS_VERSION_MAJOR 0
#define VVS_VERSION_MINOR 1
#define VVS_VERSION_PATCH 0

#endif /* VVS_H */
