/* atomic_file.h - write a file so that it appears whole or not at all.
 *
 * The data go to a temporary file next to the target (same directory, so the
 * final rename(2) is atomic on POSIX file systems); commit flushes, syncs and
 * renames it over the target; abort removes it.  A failed run therefore never
 * leaves a partial or empty output file, and never clobbers an existing one.
 */
#ifndef VVS_ATOMIC_FILE_H
#define VVS_ATOMIC_FILE_H

#include <stdio.h>
#include "diag.h"
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ATOMIC_PATH_MAX 4096

typedef struct atomic_file {
    FILE *f;                        /* write here between open and commit */
    char path[ATOMIC_PATH_MAX];     /* target */
    char tmp[ATOMIC_PATH_MAX + 32]; /* temporary next to it */
} atomic_file;

/* Create the temporary file for path.  VVS_ERR_IO (d says why) on failure. */
vvs_err atomic_open(atomic_file *af, const char *path, diag *d);

/* Flush, sync and rename over the target.  On failure the temporary file is
 * removed and the target is left as it was. */
vvs_err atomic_commit(atomic_file *af, diag *d);

/* Discard: close and remove the temporary file (safe after a failed open). */
void atomic_abort(atomic_file *af);

#ifdef __cplusplus
}
#endif

#endif /* VVS_ATOMIC_FILE_H */
