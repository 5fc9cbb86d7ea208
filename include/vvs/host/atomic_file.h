/* vvs/host/atomic_file.h - write an output file so that it appears whole or not at all.
 *
 * What happens depends on what stat(2) finds at the path when it is opened:
 *  - a regular file or nothing: the data go to a temporary file in the same
 *    directory (so the final rename(2) is atomic on POSIX file systems);
 *    commit flushes, syncs and renames it over the target, keeping an old
 *    file's permission bits (a new file gets 0666 less the umask); abort
 *    removes it.  A failed run never leaves a partial or empty file and
 *    never clobbers an existing one.
 *  - a symbolic link to a regular file, or a dangling one: the chain is
 *    followed (at most VVS_ATOMIC_MAX_LINKS hops) and its final target is
 *    replaced or created as above, so the link stays a link.  (/dev/stdout
 *    redirected to a file thus replaces that file; "-" writes into it.)
 *  - a character or block device or a FIFO, directly or through links
 *    (/dev/tty, /dev/stdout on a pipe): opened for writing by the path as
 *    given and written through, never renamed over or removed (opening a
 *    FIFO waits for a reader, as `cat > fifo` does); whatever was written
 *    before an abort has been delivered.
 *  - "-": standard output, written through; commit flushes it and leaves it
 *    open.  (A file named "-" is "./-".)
 *  - a directory or a socket: an error at open, nothing is created.
 *
 * Memory: the vvs_atomic_file is caller-owned (fixed-size paths); open
 * opens a FILE that commit or abort closes (one of them must be called
 * after a successful open).  Errors: a vvs_err, the vvs_diag (may be NULL)
 * filled on failure.
 */
#ifndef VVS_HOST_ATOMIC_FILE_H
#define VVS_HOST_ATOMIC_FILE_H

#include <stdio.h>
#include "vvs/host/diag.h"
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VVS_ATOMIC_PATH_MAX 4096
#define VVS_ATOMIC_MAX_LINKS 40 /* symbolic links followed, as Linux's MAXSYMLINKS */

typedef enum vvs_atomic_kind {
    VVS_ATOMIC_REPLACE, /* temporary file renamed over the target */
    VVS_ATOMIC_THROUGH, /* device or FIFO, written in place */
    VVS_ATOMIC_STDOUT   /* "-" */
} vvs_atomic_kind;

typedef struct vvs_atomic_file {
    FILE *f;                        /* write here between open and commit */
    vvs_atomic_kind kind;
    char path[VVS_ATOMIC_PATH_MAX];     /* as given (for messages) */
    char target[VVS_ATOMIC_PATH_MAX];   /* where the data go: path with links followed */
    char tmp[VVS_ATOMIC_PATH_MAX + 32]; /* temporary next to target; "" if none */
} vvs_atomic_file;

/* Get ready to write path (see above).  VVS_ERR_INVALID for an empty or too
 * long path, VVS_ERR_IO (d says why) when it cannot be written. */
vvs_err vvs_atomic_open(vvs_atomic_file *af, const char *path, vvs_diag *d);

/* Flush, sync and (for VVS_ATOMIC_REPLACE) rename over the target.  On failure a
 * temporary file is removed and a replaced target is left as it was. */
vvs_err vvs_atomic_commit(vvs_atomic_file *af, vvs_diag *d);

/* Discard: close, and remove a temporary file (safe after a failed open). */
void vvs_atomic_abort(vvs_atomic_file *af);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_ATOMIC_FILE_H */
