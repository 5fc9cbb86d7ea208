/* targetspec.c - "chessboard:9x6:0.025" and friends (see targetspec.h). */
#include "vvs/host/targetspec.h"

#include <stdio.h>
#include <string.h>

#include "vvs/host/numparse.h"

#define MAX_FIELDS 4

static const char *const type_names[] = {"chessboard", "circles", "acircles"};

const char *vvs_targetspec_type_name(vvs_target_type type)
{
    if ((int)type >= 0 && (size_t)type < sizeof type_names / sizeof type_names[0])
        return type_names[type];
    return "?";
}

/* A length: a number with an optional unit m, cm or mm; metres out. */
static int parse_length(const char *p, size_t len, vvs_real *out)
{
    double v, scale = 1.0;
    if (len > 2 && strncmp(p + len - 2, "mm", 2) == 0) {
        scale = 1e-3;
        len -= 2;
    } else if (len > 2 && strncmp(p + len - 2, "cm", 2) == 0) {
        scale = 1e-2;
        len -= 2;
    } else if (len > 1 && p[len - 1] == 'm') {
        len -= 1;
    }
    if (vvs_num_parse_double(p, len, &v) != VVS_NUM_OK)
        return -1;
    v *= scale;
    return vvs_num_to_real(v, out) == VVS_NUM_OK ? 0 : -1;
}

vvs_err vvs_targetspec_parse(const char *spec, vvs_target *t, vvs_diag *d)
{
    const char *f[MAX_FIELDS];
    size_t flen[MAX_FIELDS];
    int nf = 0, k;
    const char *p = spec, *x;
    long cols, rows;
    vvs_target r;
    vvs_err e;

    vvs_diag_clear(d);
    if (!spec || !t) {
        vvs_diag_set(d, 0, "no target given");
        return VVS_ERR_INVALID;
    }
    for (;;) {
        const char *c = strchr(p, ':');
        if (nf == MAX_FIELDS) {
            vvs_diag_set(d, 0, "target '%s': too many ':' fields", spec);
            return VVS_ERR_PARSE;
        }
        f[nf] = p;
        flen[nf] = c ? (size_t)(c - p) : strlen(p);
        nf++;
        if (!c)
            break;
        p = c + 1;
    }
    memset(&r, 0, sizeof r);
    for (k = 0; k < 3; k++)
        if (strlen(type_names[k]) == flen[0] && strncmp(f[0], type_names[k], flen[0]) == 0)
            break;
    if (k == 3) {
        vvs_diag_set(d, 0, "target '%s': unknown type '%.*s' (chessboard:COLSxROWS:SQUARE, "
                       "circles:COLSxROWS:SPACING[:RADIUS], acircles:COLSxROWS:SPACING[:RADIUS])",
                  spec, (int)flen[0], f[0]);
        return VVS_ERR_PARSE;
    }
    r.type = (vvs_target_type)k;
    if (nf < 3 || (r.type == VVS_TARGET_CHESSBOARD && nf != 3)) {
        vvs_diag_set(d, 0, "target '%s': expected %s", spec,
                     r.type == VVS_TARGET_CHESSBOARD
                         ? "chessboard:COLSxROWS:SQUARE (e.g. chessboard:9x6:0.025)"
                         : "TYPE:COLSxROWS:SPACING[:RADIUS] (e.g. circles:4x11:0.02)");
        return VVS_ERR_PARSE;
    }
    x = memchr(f[1], 'x', flen[1]);
    if (!x ||
        vvs_num_parse_int(f[1], (size_t)(x - f[1]), VVS_TARGET_MIN_DIM, VVS_TARGET_MAX_DIM,
                          &cols) != VVS_NUM_OK ||
        vvs_num_parse_int(x + 1, flen[1] - (size_t)(x - f[1]) - 1, VVS_TARGET_MIN_DIM,
                          VVS_TARGET_MAX_DIM, &rows) != VVS_NUM_OK) {
        vvs_diag_set(d, 0, "target '%s': size '%.*s' is not COLSxROWS with both in [%d, %d]", spec,
                     (int)flen[1], f[1], VVS_TARGET_MIN_DIM, VVS_TARGET_MAX_DIM);
        return VVS_ERR_PARSE;
    }
    r.cols = (int32_t)cols;
    r.rows = (int32_t)rows;
    if (parse_length(f[2], flen[2], &r.spacing) != 0 || !(r.spacing > VVS_R(0.0))) {
        vvs_diag_set(
            d, 0, "target '%s': %s '%.*s' is not a positive length (metres, or with mm/cm/m)", spec,
            r.type == VVS_TARGET_CHESSBOARD ? "square" : "spacing", (int)flen[2], f[2]);
        return VVS_ERR_PARSE;
    }
    if (nf == 4 && (parse_length(f[3], flen[3], &r.radius) != 0 || !(r.radius > VVS_R(0.0)))) {
        vvs_diag_set(d, 0, "target '%s': radius '%.*s' is not a positive length", spec,
                     (int)flen[3], f[3]);
        return VVS_ERR_PARSE;
    }
    if (r.spacing >= VVS_R(2.0) || r.radius >= VVS_R(2.0)) {
        vvs_diag_set(d, 0, "target '%s': a length of %g m is implausible: lengths are metres "
                       "(0.025) or carry a unit (25mm)",
                 spec, (double)(r.spacing >= VVS_R(2.0) ? r.spacing : r.radius));
        return VVS_ERR_INVALID;
    }
    e = vvs_target_check(&r);
    if (e == VVS_ERR_CAPACITY) {
        vvs_diag_set(d, 0, "target '%s': %ld points, more than this build's VVS_MAX_POINTS (%d)",
                     spec, cols * rows, (int)VVS_MAX_POINTS);
        return e;
    }
    if (e != VVS_OK) {
        vvs_diag_set(d, 0,
                     "target '%s': the discs overlap (radius must be below %s of the spacing)",
                     spec, r.type == VVS_TARGET_CIRCLES ? "1/2" : "1/sqrt(2)");
        return VVS_ERR_INVALID;
    }
    *t = r;
    return VVS_OK;
}

/* The shortest %g form of v that reads back as the same vvs_real. */
static void shortest(vvs_real v, char *out, size_t cap)
{
    int prec;
    for (prec = 6; prec <= 17; prec++) {
        vvs_real back;
        snprintf(out, cap, "%.*g", prec, (double)v);
        if (vvs_num_parse_real(out, strlen(out), &back) == VVS_NUM_OK && back == v)
            return;
    }
}

vvs_err vvs_targetspec_format(const vvs_target *t, char *buf, size_t cap)
{
    char s[32], r[32];
    int n;
    if (!buf || cap == 0 || vvs_target_check(t) != VVS_OK)
        return VVS_ERR_INVALID;
    shortest(t->spacing, s, sizeof s);
    shortest(t->radius, r, sizeof r);
    if (t->type == VVS_TARGET_CHESSBOARD || t->radius == VVS_R(0.0))
        n = snprintf(buf, cap, "%s:%dx%d:%s", vvs_targetspec_type_name(t->type), (int)t->cols,
                     (int)t->rows, s);
    else
        n = snprintf(buf, cap, "%s:%dx%d:%s:%s", vvs_targetspec_type_name(t->type), (int)t->cols,
                     (int)t->rows, s, r);
    if (n < 0 || (size_t)n >= cap) {
        buf[0] = '\0';
        return VVS_ERR_CAPACITY;
    }
    return VVS_OK;
}
