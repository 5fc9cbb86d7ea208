/* camfile.c - OpenCV FileStorage YAML camera files: read and write.
 *
 * Reading is two passes.  The first splits the document into top-level
 * entries (a key at column 0 and every indented or bracket-continued line
 * after it), which lets unknown entries of any shape be skipped.  The second
 * runs a small flow/block YAML lexer over the entries vvs knows.  This is
 * the YAML subset FileStorage writes, not all of YAML: anchors, block
 * scalars and multi-line quoted strings are not needed for camera files.
 */
#include "vvs/host/camfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/atomic_file.h"
#include "vvs/host/numparse.h"
#include "vvs/host/textfile.h"

#define MAT_CAP 16 /* largest matrix read: 14 distortion terms, 9 params */

/* --- lexer over one entry's value ------------------------------------- */

typedef enum ytype {
    Y_END, Y_KEY, Y_SCALAR, Y_TAG, Y_LBRACK, Y_RBRACK, Y_LBRACE, Y_RBRACE, Y_COMMA, Y_BAD
} ytype;

typedef struct ytok {
    ytype type;
    const char *s; /* text (inside the quotes for a quoted scalar) */
    size_t len;
    int32_t line;
} ytok;

typedef struct ylex {
    const char *p, *end;
    int32_t line;
    int flow; /* depth of [ and { */
} ylex;

static int is_ws(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

static int is_flow_ind(char c)
{
    return c == ',' || c == '[' || c == ']' || c == '{' || c == '}';
}

static void lex_next(ylex *x, ytok *t)
{
    const char *p = x->p;
    for (;;) {
        while (p < x->end && is_ws(*p))
            p++;
        if (p < x->end && *p == '\n') {
            x->line++;
            p++;
            continue;
        }
        if (p < x->end && *p == '#') { /* always after whitespace or punctuation here */
            while (p < x->end && *p != '\n')
                p++;
            continue;
        }
        break;
    }
    t->line = x->line;
    t->s = p;
    t->len = 0;
    if (p >= x->end) {
        t->type = Y_END;
        x->p = p;
        return;
    }
    if (is_flow_ind(*p)) {
        char c = *p++;
        t->len = 1;
        t->type = c == ',' ? Y_COMMA : c == '[' ? Y_LBRACK : c == ']' ? Y_RBRACK
                : c == '{' ? Y_LBRACE : Y_RBRACE;
        if (c == '[' || c == '{')
            x->flow++;
        else if ((c == ']' || c == '}') && x->flow > 0)
            x->flow--;
        x->p = p;
        return;
    }
    if (*p == '"' || *p == '\'') {
        char q = *p++;
        const char *s = p;
        while (p < x->end && *p != '\n') {
            if (q == '"' && *p == '\\' && p + 1 < x->end && p[1] != '\n') {
                p += 2;
                continue;
            }
            if (*p == q) {
                if (q == '\'' && p + 1 < x->end && p[1] == '\'') { /* '' escape */
                    p += 2;
                    continue;
                }
                break;
            }
            p++;
        }
        if (p >= x->end || *p != q) {
            t->type = Y_BAD;
            t->s = "unterminated quoted string";
            t->len = strlen(t->s);
            x->p = p;
            return;
        }
        t->s = s;
        t->len = (size_t)(p - s);
        p++;
        t->type = Y_SCALAR;
        if (p < x->end && *p == ':' && (p + 1 >= x->end || is_ws(p[1]) || p[1] == '\n')) {
            t->type = Y_KEY;
            p++;
        }
        x->p = p;
        return;
    }
    if (*p == '!') {
        while (p < x->end && !is_ws(*p) && *p != '\n' && !(x->flow && is_flow_ind(*p)))
            p++;
        t->type = Y_TAG;
        t->len = (size_t)(p - t->s);
        x->p = p;
        return;
    }
    while (p < x->end && !is_ws(*p) && *p != '\n' && !(x->flow && is_flow_ind(*p))) {
        if (*p == ':' && (p + 1 >= x->end || is_ws(p[1]) || p[1] == '\n' ||
                          (x->flow && is_flow_ind(p[1]))))
            break;
        p++;
    }
    t->len = (size_t)(p - t->s);
    t->type = Y_SCALAR;
    if (p < x->end && *p == ':') {
        t->type = Y_KEY;
        p++;
    }
    x->p = p;
}

static int tok_eq(const ytok *t, const char *w)
{
    size_t n = strlen(w);
    return t->len == n && memcmp(t->s, w, n) == 0;
}

/* Printable excerpt of a token for messages. */
static int tlen(const ytok *t)
{
    return (int)(t->len > 40 ? 40 : t->len);
}

static const char *tdesc(ytype ty)
{
    switch (ty) {
    case Y_END: return "end of entry";
    case Y_KEY: return "key";
    case Y_SCALAR: return "value";
    case Y_TAG: return "tag";
    case Y_LBRACK: return "'['";
    case Y_RBRACK: return "']'";
    case Y_LBRACE: return "'{'";
    case Y_RBRACE: return "'}'";
    case Y_COMMA: return "','";
    default: return "malformed text";
    }
}

static vvs_err unexpected(const ytok *t, const char *key, const char *want, vvs_diag *d)
{
    if (t->type == Y_BAD)
        vvs_diag_set(d, t->line, "%s: %.*s", key, tlen(t), t->s);
    else if (t->type == Y_END)
        vvs_diag_set(d, t->line, "%s: expected %s, found the end of the entry", key, want);
    else
        vvs_diag_set(d, t->line, "%s: expected %s, found %s '%.*s'", key, want, tdesc(t->type),
                     tlen(t), t->s);
    return VVS_ERR_PARSE;
}

static vvs_err bad_number(const ytok *t, const char *key, vvs_num_status st, vvs_diag *d)
{
    vvs_diag_set(d, t->line, "%s: %s '%.*s'", key,
                 st == VVS_NUM_NONFINITE ? "non-finite number" : "malformed number", tlen(t), t->s);
    return st == VVS_NUM_NONFINITE ? VVS_ERR_NONFINITE : VVS_ERR_PARSE;
}

/* --- entry values ----------------------------------------------------- */

/* One scalar, nothing else. */
static vvs_err parse_scalar(ylex *x, const char *key, ytok *out, vvs_diag *d)
{
    ytok t;
    lex_next(x, out);
    if (out->type != Y_SCALAR)
        return unexpected(out, key, "a value", d);
    lex_next(x, &t);
    if (t.type != Y_END)
        return unexpected(&t, key, "the end of the entry", d);
    return VVS_OK;
}

typedef struct matrix {
    double v[MAT_CAP];
    int32_t n;    /* values in data */
    long rows, cols;
    int32_t line; /* line of the key */
} matrix;

/* A FileStorage matrix: [!!opencv-matrix] then rows, cols, [dt], data in
 * any order as a block or a flow mapping.  dt missing means d (ROS). */
static vvs_err parse_matrix(ylex *x, const char *key, matrix *m, vvs_diag *d)
{
    ytok t;
    int flow = 0, have_rows = 0, have_cols = 0, have_dt = 0, have_data = 0;
    vvs_err rc;
    lex_next(x, &t);
    if (t.type == Y_TAG) {
        if (!tok_eq(&t, "!!opencv-matrix")) {
            vvs_diag_set(d, t.line, "%s: unsupported tag '%.*s' (expected !!opencv-matrix)", key,
                         tlen(&t), t.s);
            return VVS_ERR_UNSUPPORTED;
        }
        lex_next(x, &t);
    }
    if (t.type == Y_LBRACE) {
        flow = 1;
        lex_next(x, &t);
    }
    for (;;) {
        ytok k;
        if (flow && t.type == Y_RBRACE) {
            lex_next(x, &t);
            break;
        }
        if (!flow && t.type == Y_END)
            break;
        if (t.type != Y_KEY)
            return unexpected(&t, key, "rows, cols, dt or data", d);
        k = t;
        lex_next(x, &t);
        if (tok_eq(&k, "rows") || tok_eq(&k, "cols")) {
            long v = 0;
            int is_rows = tok_eq(&k, "rows");
            vvs_num_status st;
            if ((is_rows && have_rows) || (!is_rows && have_cols)) {
                vvs_diag_set(d, k.line, "%s: '%.*s' given twice", key, tlen(&k), k.s);
                return VVS_ERR_PARSE;
            }
            if (t.type != Y_SCALAR)
                return unexpected(&t, key, "an integer", d);
            st = vvs_num_parse_int(t.s, t.len, 0, 1000000, &v);
            if (st != VVS_NUM_OK) {
                vvs_diag_set(d, t.line, "%s: %.*s must be an integer in [0, 1000000], got '%.*s'",
                             key, tlen(&k), k.s, tlen(&t), t.s);
                return VVS_ERR_PARSE;
            }
            if (is_rows) {
                m->rows = v;
                have_rows = 1;
            } else {
                m->cols = v;
                have_cols = 1;
            }
            lex_next(x, &t);
        } else if (tok_eq(&k, "dt")) {
            if (have_dt) {
                vvs_diag_set(d, k.line, "%s: 'dt' given twice", key);
                return VVS_ERR_PARSE;
            }
            if (t.type != Y_SCALAR)
                return unexpected(&t, key, "a dt value (d or f)", d);
            if (!tok_eq(&t, "d") && !tok_eq(&t, "f")) {
                vvs_diag_set(d, t.line, "%s: unsupported dt '%.*s' (camera matrices are d or f, "
                             "one channel)", key, tlen(&t), t.s);
                return VVS_ERR_UNSUPPORTED;
            }
            have_dt = 1;
            lex_next(x, &t);
        } else if (tok_eq(&k, "data")) {
            int32_t count = 0;
            if (have_data) {
                vvs_diag_set(d, k.line, "%s: 'data' given twice", key);
                return VVS_ERR_PARSE;
            }
            if (t.type != Y_LBRACK)
                return unexpected(&t, key, "'[' starting the data", d);
            lex_next(x, &t);
            while (t.type != Y_RBRACK) {
                double v = 0.0;
                vvs_num_status st;
                if (t.type != Y_SCALAR)
                    return unexpected(&t, key, "a number or ']'", d);
                st = vvs_num_parse_double(t.s, t.len, &v);
                if (st != VVS_NUM_OK)
                    return bad_number(&t, key, st, d);
                if (count < MAT_CAP)
                    m->v[count] = v;
                if (count < INT32_MAX)
                    count++;
                lex_next(x, &t);
                if (t.type == Y_COMMA)
                    lex_next(x, &t);
                else if (t.type != Y_RBRACK)
                    return unexpected(&t, key, "',' or ']'", d);
            }
            m->n = count;
            have_data = 1;
            lex_next(x, &t);
        } else {
            vvs_diag_set(d, k.line, "%s: unexpected key '%.*s' in a matrix (rows, cols, dt, data)",
                         key, tlen(&k), k.s);
            return VVS_ERR_PARSE;
        }
        if (flow) {
            if (t.type == Y_COMMA)
                lex_next(x, &t);
            else if (t.type != Y_RBRACE)
                return unexpected(&t, key, "',' or '}'", d);
        }
    }
    if (t.type != Y_END)
        return unexpected(&t, key, "the end of the entry", d);
    rc = VVS_OK;
    if (!have_rows || !have_cols || !have_data) {
        vvs_diag_set(d, m->line, "%s: a matrix needs rows, cols and data", key);
        rc = VVS_ERR_PARSE;
    } else if ((long)m->n != m->rows * m->cols) {
        vvs_diag_set(d, m->line, "%s: %ld x %ld matrix but %d data values", key, m->rows, m->cols,
                     (int)m->n);
        rc = VVS_ERR_PARSE;
    } else if (m->n > MAT_CAP) {
        vvs_diag_set(d, m->line, "%s: %ld x %ld is too large for a camera parameter", key, m->rows,
                     m->cols);
        rc = VVS_ERR_UNSUPPORTED;
    }
    return rc;
}

/* --- top-level split -------------------------------------------------- */

enum known_key {
    K_WIDTH, K_HEIGHT, K_CAMERA, K_DIST, K_AVG, K_MODEL, K_PARAMS, K_DISTMODEL, K_COUNT
};

static const char *const known_names[K_COUNT] = {
    "image_width", "image_height", "camera_matrix", "distortion_coefficients",
    "avg_reprojection_error", "vvs_model", "vvs_params", "distortion_model"
};

typedef struct entry {
    const char *val, *end; /* value text: after "key:" to the end of the entry */
    int32_t line;          /* line of the key; 0: absent */
} entry;

/* Flow depth change of one line, skipping quoted strings and comments.
 * Returns 0 or an error message for an unterminated quote. */
static const char *scan_flow(const char *p, const char *end, int *depth)
{
    char prev = ' ';
    while (p < end) {
        char c = *p;
        if (c == '#' && (prev == ' ' || prev == '\t'))
            break;
        if ((c == '"' || c == '\'') && (prev == ' ' || prev == '\t' || prev == '[' || prev == '{' ||
                                        prev == ',' || prev == ':')) {
            const char *q = p + 1;
            while (q < end) {
                if (c == '"' && *q == '\\' && q + 1 < end) {
                    q += 2;
                    continue;
                }
                if (*q == c) {
                    if (c == '\'' && q + 1 < end && q[1] == '\'') {
                        q += 2;
                        continue;
                    }
                    break;
                }
                q++;
            }
            if (q >= end)
                return "unterminated quoted string (strings must fit on one line)";
            p = q + 1;
            prev = c;
            continue;
        }
        if (c == '[' || c == '{')
            (*depth)++;
        else if ((c == ']' || c == '}') && *depth > 0)
            (*depth)--;
        prev = c;
        p++;
    }
    return NULL;
}

static int blank_or_comment(const char *p, const char *end)
{
    while (p < end && is_ws(*p))
        p++;
    return p >= end || *p == '#';
}

typedef struct doc {
    entry e[K_COUNT];
    int32_t last_line;
} doc;

static vvs_err split_doc(const char *text, size_t len, doc *dc, vvs_diag *d)
{
    const char *p = text, *end = text + len;
    int32_t line = 0;
    int depth = 0, in_entry = 0, seen_content = 0, seen_doc_start = 0, done = 0;
    int32_t open_line = 0; /* line where the pending '[' or '{' opened */
    entry *cur = NULL;
    while (p < end) {
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        const char *le = eol ? eol : end, *q;
        const char *msg = NULL;
        if (line == INT32_MAX) {
            vvs_diag_set(d, line, "too many lines");
            return VVS_ERR_CAPACITY;
        }
        line++;
        for (q = p; q < le; q++) {
            unsigned char c = (unsigned char)*q;
            if ((c < ' ' && c != '\t' && c != '\r') || c == 0x7f) {
                vvs_diag_set(d, line, "control character 0x%02x (not a text file?)", c);
                return VVS_ERR_PARSE;
            }
        }
        if (blank_or_comment(p, le)) {
            goto next;
        }
        if (done) {
            vvs_diag_set(d, line, "content after the end of the document ('...')");
            return VVS_ERR_PARSE;
        }
        if (depth == 0 && p[0] != ' ' && p[0] != '\t') {
            /* Column 0: a directive, a document marker or a new key. */
            if (cur)
                cur->end = p;
            cur = NULL;
            in_entry = 0;
            if (p[0] == '%') {
                if (seen_content || seen_doc_start) {
                    vvs_diag_set(d, line, "directive after the start of the document");
                    return VVS_ERR_PARSE;
                }
                if (le - p < 5 || memcmp(p, "%YAML", 5) != 0) {
                    vvs_diag_set(d, line, "unsupported directive (only %%YAML)");
                    return VVS_ERR_UNSUPPORTED;
                }
                goto next;
            }
            if (le - p >= 3 && memcmp(p, "---", 3) == 0 && blank_or_comment(p + 3, le)) {
                if (seen_content || seen_doc_start) {
                    vvs_diag_set(d, line, "a second YAML document (only one is read)");
                    return VVS_ERR_UNSUPPORTED;
                }
                seen_doc_start = 1;
                goto next;
            }
            if (le - p >= 3 && memcmp(p, "...", 3) == 0 && blank_or_comment(p + 3, le)) {
                done = 1;
                goto next;
            }
            if (p[0] == '-' && (le - p == 1 || is_ws(p[1]))) {
                vvs_diag_set(d, line, "a camera file is a mapping of keys, not a list");
                return VVS_ERR_PARSE;
            }
            {
                /* key: value -- the key ends at ':' followed by space or EOL */
                const char *c = p;
                int k;
                size_t klen;
                int quoted = p[0] == '"' || p[0] == '\'';
                const char *ks = p + (quoted ? 1 : 0);
                if (quoted) {
                    c = memchr(ks, p[0], (size_t)(le - ks));
                    if (!c || c + 1 >= le || c[1] != ':') {
                        vvs_diag_set(d, line, "expected 'key: value'");
                        return VVS_ERR_PARSE;
                    }
                    klen = (size_t)(c - ks);
                    c++;
                } else {
                    while (c < le && !(*c == ':' && (c + 1 == le || is_ws(c[1]))))
                        c++;
                    if (c >= le) {
                        vvs_diag_set(d, line, "expected 'key: value'");
                        return VVS_ERR_PARSE;
                    }
                    klen = (size_t)(c - ks);
                }
                seen_content = 1;
                in_entry = 1;
                for (k = 0; k < K_COUNT; k++) {
                    if (strlen(known_names[k]) == klen && memcmp(known_names[k], ks, klen) == 0)
                        break;
                }
                if (k < K_COUNT) {
                    if (dc->e[k].line) {
                        vvs_diag_set(d, line, "duplicate key '%s' (first at line %d)",
                                     known_names[k], (int)dc->e[k].line);
                        return VVS_ERR_PARSE;
                    }
                    cur = &dc->e[k];
                    cur->line = line;
                    cur->val = c + 1;
                    cur->end = end;
                }
                msg = scan_flow(c + 1, le, &depth);
            }
        } else {
            if (!in_entry) {
                vvs_diag_set(d, line, "indented line outside any key");
                return VVS_ERR_PARSE;
            }
            for (q = p; q < le && (*q == ' ' || *q == '\t'); q++) {
                if (*q == '\t' && depth == 0) {
                    vvs_diag_set(d, line, "tab in indentation (YAML allows spaces only)");
                    return VVS_ERR_PARSE;
                }
            }
            msg = scan_flow(p, le, &depth);
        }
        if (msg) {
            vvs_diag_set(d, line, "%s", msg);
            return VVS_ERR_PARSE;
        }
        if (depth == 0)
            open_line = 0;
        else if (open_line == 0)
            open_line = line;
    next:
        p = eol ? eol + 1 : end;
    }
    if (depth > 0) {
        vvs_diag_set(d, open_line, "'[' or '{' never closed");
        return VVS_ERR_PARSE;
    }
    dc->last_line = line > 0 ? line : 1;
    return VVS_OK;
}

/* --- assembling the camera -------------------------------------------- */

static void lex_entry(ylex *x, const entry *e)
{
    x->p = e->val;
    x->end = e->end;
    x->line = e->line;
    x->flow = 0;
}

static int close_enough(double a, double b)
{
    return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b)) + 1e-15;
}

static const char *const cv_dist_names[14] = {
    "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4", "tau_x", "tau_y"
};

static vvs_err read_int_key(const doc *dc, int k, long *out, vvs_diag *d)
{
    ylex x;
    ytok t;
    vvs_err rc;
    lex_entry(&x, &dc->e[k]);
    rc = parse_scalar(&x, known_names[k], &t, d);
    if (rc != VVS_OK)
        return rc;
    if (vvs_num_parse_int(t.s, t.len, 1, VVS_CAMFILE_MAX_SIDE, out) != VVS_NUM_OK) {
        vvs_diag_set(d, t.line, "%s: expected an integer in [1, %d], got '%.*s'", known_names[k],
                     VVS_CAMFILE_MAX_SIDE, tlen(&t), t.s);
        return VVS_ERR_PARSE;
    }
    return VVS_OK;
}

static vvs_err read_matrix_key(const doc *dc, int k, matrix *m, vvs_diag *d)
{
    ylex x;
    memset(m, 0, sizeof *m);
    m->line = dc->e[k].line;
    lex_entry(&x, &dc->e[k]);
    return parse_matrix(&x, known_names[k], m, d);
}

static int is_vector(const matrix *m)
{
    return m->rows == 1 || m->cols == 1;
}

vvs_err vvs_camfile_parse(const char *text, size_t len, vvs_camera *cam, double *avg_err,
                          vvs_diag *d)
{
    doc dc;
    vvs_camera c;
    matrix K, D, P;
    long w = 0, h = 0;
    double avg = -1.0, p[VVS_CAM_MAX_PARAMS];
    int have_model = 0, np, i;
    vvs_model model = VVS_MODEL_BROWN;
    vvs_err rc;

    vvs_diag_clear(d);
    memset(&dc, 0, sizeof dc);
    memset(p, 0, sizeof p);
    rc = split_doc(text, len, &dc, d);
    if (rc != VVS_OK)
        return rc;

    if (dc.e[K_WIDTH].line && (rc = read_int_key(&dc, K_WIDTH, &w, d)) != VVS_OK)
        return rc;
    if (dc.e[K_HEIGHT].line && (rc = read_int_key(&dc, K_HEIGHT, &h, d)) != VVS_OK)
        return rc;
    if ((w == 0) != (h == 0)) {
        vvs_diag_set(d, dc.e[w ? K_WIDTH : K_HEIGHT].line,
                     "image_width and image_height go together");
        return VVS_ERR_PARSE;
    }
    if (dc.e[K_AVG].line) {
        ylex x;
        ytok t;
        vvs_num_status st;
        lex_entry(&x, &dc.e[K_AVG]);
        rc = parse_scalar(&x, known_names[K_AVG], &t, d);
        if (rc != VVS_OK)
            return rc;
        st = vvs_num_parse_double(t.s, t.len, &avg);
        if (st != VVS_NUM_OK)
            return bad_number(&t, known_names[K_AVG], st, d);
    }
    if (dc.e[K_DISTMODEL].line) {
        /* ROS camera_info: only plumb_bob is OpenCV's k1 k2 p1 p2 k3. */
        ylex x;
        ytok t;
        lex_entry(&x, &dc.e[K_DISTMODEL]);
        rc = parse_scalar(&x, known_names[K_DISTMODEL], &t, d);
        if (rc != VVS_OK)
            return rc;
        if (!tok_eq(&t, "plumb_bob")) {
            vvs_diag_set(d, t.line, "distortion_model '%.*s' is not supported (only plumb_bob)",
                         tlen(&t), t.s);
            return VVS_ERR_UNSUPPORTED;
        }
    }
    if (dc.e[K_MODEL].line) {
        ylex x;
        ytok t;
        int m;
        lex_entry(&x, &dc.e[K_MODEL]);
        rc = parse_scalar(&x, known_names[K_MODEL], &t, d);
        if (rc != VVS_OK)
            return rc;
        for (m = 0; m < VVS_MODEL_COUNT; m++)
            if (tok_eq(&t, vvs_model_name((vvs_model)m)))
                break;
        if (m == VVS_MODEL_COUNT) {
            vvs_diag_set(d, t.line,
                         "vvs_model: unknown model '%.*s' (perspective, radial, weng, brown)",
                         tlen(&t), t.s);
            return VVS_ERR_UNSUPPORTED;
        }
        model = (vvs_model)m;
        have_model = 1;
    }

    if (!dc.e[K_CAMERA].line) {
        vvs_diag_set(d, dc.last_line, "no camera_matrix");
        return VVS_ERR_PARSE;
    }
    rc = read_matrix_key(&dc, K_CAMERA, &K, d);
    if (rc != VVS_OK)
        return rc;
    if (K.rows != 3 || K.cols != 3) {
        vvs_diag_set(d, K.line, "camera_matrix: must be 3 x 3, got %ld x %ld", K.rows, K.cols);
        return VVS_ERR_PARSE;
    }
    if (K.v[1] != 0.0) {
        vvs_diag_set(d, K.line, "camera_matrix: skew %.17g is not supported (vvs models have none)",
                     K.v[1]);
        return VVS_ERR_UNSUPPORTED;
    }
    if (K.v[3] != 0.0 || K.v[6] != 0.0 || K.v[7] != 0.0 || K.v[8] != 1.0) {
        vvs_diag_set(d, K.line, "camera_matrix: expected [fx 0 cx; 0 fy cy; 0 0 1]");
        return VVS_ERR_PARSE;
    }
    if (!(K.v[0] > 0.0) || !(K.v[4] > 0.0)) {
        vvs_diag_set(d, K.line, "camera_matrix: fx and fy must be positive");
        return VVS_ERR_PARSE;
    }
    p[VVS_P_PX] = K.v[0];
    p[VVS_P_PY] = K.v[4];
    p[VVS_P_U0] = K.v[2];
    p[VVS_P_V0] = K.v[5];

    memset(&D, 0, sizeof D);
    if (dc.e[K_DIST].line) {
        rc = read_matrix_key(&dc, K_DIST, &D, d);
        if (rc != VVS_OK)
            return rc;
        if (!is_vector(&D) || (D.n != 4 && D.n != 5 && D.n != 8 && D.n != 12 && D.n != 14)) {
            vvs_diag_set(d, D.line,
                         "distortion_coefficients: expected a vector of 4, 5, 8, 12 or 14 "
                         "entries, got %ld x %ld",
                         D.rows, D.cols);
            return VVS_ERR_PARSE;
        }
        for (i = 5; i < D.n; i++) {
            if (D.v[i] != 0.0) {
                vvs_diag_set(d, D.line, "distortion_coefficients: %s = %.17g is not supported "
                             "(vvs's brown model has k1 k2 p1 p2 k3 only; OpenCV's rational, "
                             "thin-prism and tilted terms must be zero)", cv_dist_names[i], D.v[i]);
                return VVS_ERR_UNSUPPORTED;
            }
        }
    } else if (!have_model) {
        model = VVS_MODEL_PERSPECTIVE;
    }

    if (dc.e[K_PARAMS].line && !have_model) {
        vvs_diag_set(d, dc.e[K_PARAMS].line, "vvs_params without vvs_model");
        return VVS_ERR_PARSE;
    }
    np = vvs_model_nparams(model);
    if (have_model) {
        if (!dc.e[K_PARAMS].line) {
            vvs_diag_set(d, dc.e[K_MODEL].line, "vvs_model without vvs_params");
            return VVS_ERR_PARSE;
        }
        rc = read_matrix_key(&dc, K_PARAMS, &P, d);
        if (rc != VVS_OK)
            return rc;
        if (!is_vector(&P) || P.n != np) {
            vvs_diag_set(d, P.line, "vvs_params: model %s has %d parameters, got %ld x %ld",
                         vvs_model_name(model), np, P.rows, P.cols);
            return VVS_ERR_PARSE;
        }
        for (i = 0; i < 4; i++) {
            if (!close_enough(P.v[i], p[i])) {
                vvs_diag_set(d, P.line,
                             "vvs_params: %s = %.17g disagrees with camera_matrix (%.17g)",
                             vvs_param_name(model, i), P.v[i], p[i]);
                return VVS_ERR_PARSE;
            }
        }
        for (i = 0; i < 5 && i < D.n; i++) {
            double want = model == VVS_MODEL_BROWN ? P.v[4 + i] : 0.0;
            if (model != VVS_MODEL_BROWN && D.v[i] != 0.0) {
                vvs_diag_set(d, D.line,
                             "distortion_coefficients: %s = %.17g, but vvs_model %s keeps "
                             "its distortion in vvs_params (OpenCV's fields must be zero)",
                             cv_dist_names[i], D.v[i], vvs_model_name(model));
                return VVS_ERR_PARSE;
            }
            if (!close_enough(D.v[i], want)) {
                vvs_diag_set(d, D.line,
                             "distortion_coefficients: %s = %.17g disagrees with vvs_model "
                             "%s / vvs_params (%.17g)",
                             cv_dist_names[i], D.v[i], vvs_model_name(model), want);
                return VVS_ERR_PARSE;
            }
        }
        if (model == VVS_MODEL_BROWN && D.n == 4 && P.v[VVS_P_K3] != 0.0) {
            vvs_diag_set(d, D.line,
                         "distortion_coefficients: 4 entries but vvs_params has k3 = %.17g",
                         P.v[VVS_P_K3]);
            return VVS_ERR_PARSE;
        }
        for (i = 0; i < np; i++)
            p[i] = P.v[i];
    } else if (model == VVS_MODEL_BROWN) {
        for (i = 0; i < 5 && i < D.n; i++)
            p[4 + i] = D.v[i];
    }

    memset(&c, 0, sizeof c);
    c.model = model;
    c.width = (int32_t)w;
    c.height = (int32_t)h;
    for (i = 0; i < np; i++) {
        if (vvs_num_to_real(p[i], &c.p[i]) != VVS_NUM_OK) {
            vvs_diag_set(d, dc.e[have_model ? K_PARAMS : K_CAMERA].line,
                         "%s = %.17g does not fit this build's real type", vvs_param_name(model, i),
                         p[i]);
            return VVS_ERR_NONFINITE;
        }
    }
    rc = vvs_camera_check(&c);
    if (rc != VVS_OK) {
        vvs_diag_set(d, dc.e[K_CAMERA].line, "camera refused: %s", vvs_strerror(rc));
        return rc;
    }
    *cam = c;
    if (avg_err)
        *avg_err = avg;
    return VVS_OK;
}

vvs_err vvs_camfile_read(const char *path, vvs_camera *cam, double *avg_err, vvs_diag *d)
{
    char *text = NULL;
    size_t len = 0;
    vvs_err rc = vvs_textfile_read(path, &text, &len, d);
    if (rc != VVS_OK)
        return rc;
    rc = vvs_camfile_parse(text, len, cam, avg_err, d);
    free(text);
    return rc;
}

/* --- writing ---------------------------------------------------------- */

static void write_matrix(FILE *f, const char *key, int rows, int cols, const double *v)
{
    int i, n = rows * cols;
    fprintf(f, "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [", key, rows,
            cols);
    for (i = 0; i < n; i++) {
        /* Four values per line keeps lines short, as FileStorage does. */
        if (i > 0)
            fputs(i % 4 == 0 ? ",\n       " : ", ", f);
        else
            fputc(' ', f);
        fprintf(f, "%.17g", v[i]);
    }
    fputs(" ]\n", f);
}

vvs_err vvs_camfile_write(FILE *f, const vvs_camera *cam, double avg_err)
{
    double K[9], D[5], P[VVS_CAM_MAX_PARAMS];
    int i, np;
    if (vvs_camera_check(cam) != VVS_OK || cam->width < 0 || cam->height < 0 ||
        cam->width > VVS_CAMFILE_MAX_SIDE || cam->height > VVS_CAMFILE_MAX_SIDE ||
        (cam->width == 0) != (cam->height == 0))
        return VVS_ERR_INVALID;
    np = vvs_model_nparams(cam->model);
    for (i = 0; i < np; i++)
        P[i] = (double)cam->p[i];
    memset(K, 0, sizeof K);
    K[0] = P[VVS_P_PX];
    K[2] = P[VVS_P_U0];
    K[4] = P[VVS_P_PY];
    K[5] = P[VVS_P_V0];
    K[8] = 1.0;
    memset(D, 0, sizeof D);
    if (cam->model == VVS_MODEL_BROWN)
        for (i = 0; i < 5; i++)
            D[i] = P[4 + i];

    fputs("%YAML:1.0\n---\n", f);
    fputs("# vvs camera file (OpenCV FileStorage YAML; cv2.FileStorage reads it).\n", f);
    if (cam->width > 0)
        fprintf(f, "image_width: %d\nimage_height: %d\n", (int)cam->width, (int)cam->height);
    write_matrix(f, "camera_matrix", 3, 3, K);
    switch (cam->model) {
    case VVS_MODEL_BROWN:
        fputs("# k1 k2 p1 p2 k3: the model is OpenCV's own.\n", f);
        break;
    case VVS_MODEL_PERSPECTIVE:
        fputs("# k1 k2 p1 p2 k3: zero, the model has no distortion.\n", f);
        break;
    default:
        fprintf(f, "# k1 k2 p1 p2 k3: zero.  Model %s (observed -> ideal pixels) has no exact\n"
                   "# OpenCV equivalent; vvs_model and vvs_params hold the calibration.\n",
                vvs_model_name(cam->model));
        break;
    }
    write_matrix(f, "distortion_coefficients", 1, 5, D);
    if (isfinite(avg_err) && avg_err >= 0.0) {
        fputs("# RMS reprojection error, pixels\n", f);
        fprintf(f, "avg_reprojection_error: %.17g\n", avg_err);
    }
    fprintf(f, "vvs_model: %s\n# vvs_params:", vvs_model_name(cam->model));
    for (i = 0; i < np; i++)
        fprintf(f, " %s", vvs_param_name(cam->model, i));
    fputc('\n', f);
    write_matrix(f, "vvs_params", 1, np, P);
    return ferror(f) ? VVS_ERR_IO : VVS_OK;
}

vvs_err vvs_camfile_write_file(const char *path, const vvs_camera *cam, double avg_err, vvs_diag *d)
{
    vvs_atomic_file af;
    vvs_err rc;
    vvs_diag_clear(d);
    if (vvs_camera_check(cam) != VVS_OK) {
        vvs_diag_set(d, 0, "%s: refusing to write an invalid camera", path);
        return VVS_ERR_INVALID;
    }
    rc = vvs_atomic_open(&af, path, d);
    if (rc != VVS_OK)
        return rc;
    rc = vvs_camfile_write(af.f, cam, avg_err);
    if (rc != VVS_OK) {
        vvs_diag_set(d, 0, "%s: %s", path,
                     rc == VVS_ERR_INVALID ? "invalid camera" : "write failed");
        vvs_atomic_abort(&af);
        return rc;
    }
    return vvs_atomic_commit(&af, d);
}
