/* vvs/host/json.h - a tiny streaming JSON writer (host side).
 *
 * Calls mirror the document: vvs_json_obj_begin, vvs_json_key + a value, ...,
 * vvs_json_obj_end.  Commas, escaping and indentation are handled here; misuse
 * (a value where a key is due, unbalanced ends, nesting deeper than
 * VVS_JSON_MAX_DEPTH) is recorded and reported by vvs_json_end, never printed as
 * invalid JSON silently.  Numbers print with %.17g (a double round-trips);
 * NaN and infinities, which JSON cannot hold, print as null.
 *
 * Memory: none allocated; the writer is a caller-owned struct over the
 * caller's FILE (not closed here).
 * Errors: the value calls return nothing and record misuse; vvs_json_end
 * returns the vvs_err of the whole document.
 */
#ifndef VVS_HOST_JSON_H
#define VVS_HOST_JSON_H

#include <stdint.h>
#include <stdio.h>
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VVS_JSON_MAX_DEPTH 32

typedef struct vvs_json_writer {
    FILE *f;
    int pretty;                        /* nonzero: newlines and 2-space indent */
    int depth;
    int err;                           /* nonzero after misuse */
    int32_t count[VVS_JSON_MAX_DEPTH];     /* members written at each level */
    char kind[VVS_JSON_MAX_DEPTH];         /* '{' or '[' */
    char flat[VVS_JSON_MAX_DEPTH];         /* nonzero: members on one line */
    int key_pending;                   /* a key was written, its value is due */
    int done;                          /* the top-level value is complete */
} vvs_json_writer;

void vvs_json_init(vvs_json_writer *w, FILE *f, int pretty);
void vvs_json_obj_begin(vvs_json_writer *w);
void vvs_json_obj_end(vvs_json_writer *w);
void vvs_json_arr_begin(vvs_json_writer *w);
void vvs_json_arr_begin_flat(vvs_json_writer *w); /* an array kept on one line when pretty */
void vvs_json_arr_end(vvs_json_writer *w);
void vvs_json_key(vvs_json_writer *w, const char *key); /* inside an object, before each value */
void vvs_json_str(vvs_json_writer *w, const char *s);   /* NULL writes null */
void vvs_json_num(vvs_json_writer *w, double v);
void vvs_json_int(vvs_json_writer *w, long v);
void vvs_json_bool(vvs_json_writer *w, int v);
void vvs_json_null(vvs_json_writer *w);

/* Finish: a newline after the document.  VVS_ERR_INVALID after misuse or an
 * incomplete document, VVS_ERR_IO after a write error, VVS_OK otherwise. */
vvs_err vvs_json_end(vvs_json_writer *w);

#ifdef __cplusplus
}
#endif

#endif /* VVS_HOST_JSON_H */
