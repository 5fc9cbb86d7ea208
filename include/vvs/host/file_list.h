/* vvs/host/file_list.h - the files a glob pattern matches, in name order
 * (host layer: allocates).
 *
 * One list serves every image-file input: the `files:` frame source
 * (vvs/capture_source.h) and the tool's --images GLOB.  The caller owns the
 * struct; a zeroed one is empty; vvs_file_list_free releases it.
 */
#ifndef VVS_HOST_FILE_LIST_H
#define VVS_HOST_FILE_LIST_H

#include <stdint.h>
#include "vvs/error.h"
#include "vvs/host/diag.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vvs_file_list {
    char **paths;  /* n malloc'd names, in name order (strcmp) */
    int32_t n;
    int32_t cap;   /* ---- internal: entries allocated ---- */
} vvs_file_list;

/* Append the files matching pattern (glob(3), sorted by name) to l.
 * VVS_ERR_NOT_FOUND when nothing matches ("no file matches 'P'" in d),
 * VVS_ERR_IO when the pattern cannot be expanded, VVS_ERR_CAPACITY out of
 * memory; l is unchanged on error. */
vvs_err vvs_file_list_glob(vvs_file_list *l, const char *pattern, vvs_diag *d);

/* Append one name (copied). */
vvs_err vvs_file_list_add(vvs_file_list *l, const char *path);

/* Release the names; l becomes empty. */
vvs_err vvs_file_list_free(vvs_file_list *l);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_FILE_LIST_H */
