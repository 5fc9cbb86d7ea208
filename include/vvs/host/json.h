/* json.h - a tiny streaming JSON writer (host side).
 *
 * Calls mirror the document: json_obj_begin, json_key + a value, ...,
 * json_obj_end.  Commas, escaping and indentation are handled here; misuse
 * (a value where a key is due, unbalanced ends, nesting deeper than
 * JSON_MAX_DEPTH) is recorded and reported by json_end, never printed as
 * invalid JSON silently.  Numbers print with %.17g (a double round-trips);
 * NaN and infinities, which JSON cannot hold, print as null.
 */
#ifndef VVS_JSON_H
#define VVS_JSON_H

#include <stdint.h>
#include <stdio.h>
#include "vvs/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define JSON_MAX_DEPTH 32

typedef struct json_writer {
    FILE *f;
    int pretty;                        /* nonzero: newlines and 2-space indent */
    int depth;
    int err;                           /* nonzero after misuse */
    int32_t count[JSON_MAX_DEPTH];     /* members written at each level */
    char kind[JSON_MAX_DEPTH];         /* '{' or '[' */
    char flat[JSON_MAX_DEPTH];         /* nonzero: members on one line */
    int key_pending;                   /* a key was written, its value is due */
    int done;                          /* the top-level value is complete */
} json_writer;

void json_init(json_writer *w, FILE *f, int pretty);
void json_obj_begin(json_writer *w);
void json_obj_end(json_writer *w);
void json_arr_begin(json_writer *w);
void json_arr_begin_flat(json_writer *w); /* an array kept on one line when pretty */
void json_arr_end(json_writer *w);
void json_key(json_writer *w, const char *key); /* inside an object, before each value */
void json_str(json_writer *w, const char *s);   /* NULL writes null */
void json_num(json_writer *w, double v);
void json_int(json_writer *w, long v);
void json_bool(json_writer *w, int v);
void json_null(json_writer *w);

/* Finish: a newline after the document.  VVS_ERR_INVALID after misuse or an
 * incomplete document, VVS_ERR_IO after a write error, VVS_OK otherwise. */
vvs_err json_end(json_writer *w);

#ifdef __cplusplus
}
#endif

#endif /* VVS_JSON_H */
