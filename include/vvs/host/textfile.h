/* vvs/host/textfile.h - read a whole text file into memory (host side).
 *
 * The parsers work on a buffer, not a FILE, so tests and fuzz targets feed
 * them strings directly and a line of any length is handled.
 *
 * Memory: the buffer is malloc'd here and the caller frees it with free().
 * Errors: a vvs_err, the vvs_diag (may be NULL) filled on failure.
 */
#ifndef VVS_HOST_TEXTFILE_H
#define VVS_HOST_TEXTFILE_H

#include <stddef.h>
#include <stdio.h>
#include "vvs/host/diag.h"
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest file read (bytes): far above any correspondence or camera file,
 * low enough that a wrong path (a disk image...) fails fast. */
#define VVS_TEXTFILE_MAX_BYTES ((size_t)1 << 30)

/* Read path ("-" reads stdin) into a malloc'd, NUL-terminated buffer that the
 * caller frees; *len excludes the terminator.  VVS_ERR_IO or
 * VVS_ERR_CAPACITY with d filled on failure (*text is then NULL). */
vvs_err vvs_textfile_read(const char *path, char **text, size_t *len, vvs_diag *d);

/* The same from f's position to its end (f stays open).  Binary-safe: the
 * image readers use it for whole files too. */
vvs_err vvs_textfile_read_stream(FILE *f, char **text, size_t *len, vvs_diag *d);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_TEXTFILE_H */
