/* vvs/host.h - the host layer: every header of include/vvs/host/.
 *
 * The host layer reads and writes the files the tool and integrators use
 * (.pts correspondences, camera files, image files, target specs, JSON),
 * on top of the core (vvs.h).  Unlike the core it uses stdio and may
 * allocate: each header says which function allocates and which frees.
 * Errors: functions return a vvs_err (vvs/error.h) and fill a vvs_diag
 * (line and message) when they are given one; outputs are untouched or
 * empty on failure.  Link libvvs_host.a in front of libvvs.a.
 */
#ifndef VVS_HOST_H
#define VVS_HOST_H

#include "vvs/host/diag.h"
#include "vvs/host/numparse.h"
#include "vvs/host/textfile.h"
#include "vvs/host/atomic_file.h"
#include "vvs/host/pts.h"
#include "vvs/host/camfile.h"
#include "vvs/host/imgfile.h"
#include "vvs/host/targetspec.h"
#include "vvs/host/json.h"
#include "vvs/host/clock.h"
#include "vvs/host/file_list.h"
#include "vvs/host/image_views.h"

#endif /* VVS_HOST_H */
