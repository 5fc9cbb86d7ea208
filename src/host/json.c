/* json.c - streaming JSON output. */
#include "vvs/host/json.h"

#include <math.h>
#include <string.h>

void vvs_json_init(vvs_json_writer *w, FILE *f, int pretty)
{
    memset(w, 0, sizeof *w);
    w->f = f;
    w->pretty = pretty;
}

static void newline(vvs_json_writer *w)
{
    int i;
    if (!w->pretty)
        return;
    if (w->depth > 0 && w->flat[w->depth - 1]) {
        fputc(' ', w->f);
        return;
    }
    fputc('\n', w->f);
    for (i = 0; i < w->depth; i++)
        fputs("  ", w->f);
}

/* Separator and checks before any value. */
static int before_value(vvs_json_writer *w)
{
    if (w->err || w->done) {
        w->err = 1;
        return 0;
    }
    if (w->depth > 0 && w->kind[w->depth - 1] == '{') {
        if (!w->key_pending) {
            w->err = 1; /* a value in an object needs its key first */
            return 0;
        }
        w->key_pending = 0;
        return 1;
    }
    if (w->depth > 0) {
        if (w->count[w->depth - 1]++ > 0)
            fputc(',', w->f);
        newline(w);
    }
    return 1;
}

static void after_value(vvs_json_writer *w)
{
    if (w->depth == 0)
        w->done = 1;
}

/* Length of the valid UTF-8 sequence at p (1-4), 0 if invalid. */
static int utf8_len(const unsigned char *p)
{
    int n, i;
    if (p[0] < 0x80)
        return 1;
    if (p[0] >= 0xC2 && p[0] <= 0xDF)
        n = 2;
    else if (p[0] >= 0xE0 && p[0] <= 0xEF)
        n = 3;
    else if (p[0] >= 0xF0 && p[0] <= 0xF4)
        n = 4;
    else
        return 0;
    for (i = 1; i < n; i++)
        if ((p[i] & 0xC0) != 0x80)
            return 0; /* also stops at the terminator */
    /* overlong 3/4-byte forms, surrogates, beyond U+10FFFF */
    if ((p[0] == 0xE0 && p[1] < 0xA0) || (p[0] == 0xED && p[1] >= 0xA0) ||
        (p[0] == 0xF0 && p[1] < 0x90) || (p[0] == 0xF4 && p[1] >= 0x90))
        return 0;
    return n;
}

static void put_string(vvs_json_writer *w, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    fputc('"', w->f);
    for (; *p; p++) {
        if (*p >= 0x80) {
            /* JSON text is UTF-8: pass valid sequences, replace bad bytes */
            int n = utf8_len(p);
            if (n == 0) {
                fputs("\\ufffd", w->f);
            } else {
                fwrite(p, 1, (size_t)n, w->f);
                p += n - 1;
            }
            continue;
        }
        switch (*p) {
        case '"': fputs("\\\"", w->f); break;
        case '\\': fputs("\\\\", w->f); break;
        case '\n': fputs("\\n", w->f); break;
        case '\r': fputs("\\r", w->f); break;
        case '\t': fputs("\\t", w->f); break;
        case '\b': fputs("\\b", w->f); break;
        case '\f': fputs("\\f", w->f); break;
        default:
            if (*p < 0x20 || *p == 0x7f)
                fprintf(w->f, "\\u%04x", (unsigned)*p);
            else
                fputc(*p, w->f);
        }
    }
    fputc('"', w->f);
}

static void open_level(vvs_json_writer *w, char kind, char flat)
{
    if (!before_value(w))
        return;
    if (w->depth >= VVS_JSON_MAX_DEPTH) {
        w->err = 1;
        return;
    }
    fputc(kind, w->f);
    w->kind[w->depth] = kind;
    w->flat[w->depth] = flat;
    w->count[w->depth] = 0;
    w->depth++;
}

static void close_level(vvs_json_writer *w, char kind)
{
    int had;
    if (w->err || w->depth == 0 || w->kind[w->depth - 1] != kind || w->key_pending) {
        w->err = 1;
        return;
    }
    had = w->count[w->depth - 1] > 0;
    w->depth--;
    if (had && w->flat[w->depth])
        fputc(' ', w->f);
    else if (had)
        newline(w);
    fputc(kind == '{' ? '}' : ']', w->f);
    after_value(w);
}

void vvs_json_obj_begin(vvs_json_writer *w)
{
    open_level(w, '{', 0);
}

void vvs_json_obj_end(vvs_json_writer *w)
{
    close_level(w, '{');
}

void vvs_json_arr_begin(vvs_json_writer *w)
{
    open_level(w, '[', 0);
}

void vvs_json_arr_begin_flat(vvs_json_writer *w)
{
    open_level(w, '[', 1);
}

void vvs_json_arr_end(vvs_json_writer *w)
{
    close_level(w, '[');
}

void vvs_json_key(vvs_json_writer *w, const char *key)
{
    if (w->err || w->depth == 0 || w->kind[w->depth - 1] != '{' || w->key_pending || !key) {
        w->err = 1;
        return;
    }
    if (w->count[w->depth - 1]++ > 0)
        fputc(',', w->f);
    newline(w);
    put_string(w, key);
    fputs(w->pretty ? ": " : ":", w->f);
    w->key_pending = 1;
}

void vvs_json_str(vvs_json_writer *w, const char *s)
{
    if (!s) {
        vvs_json_null(w);
        return;
    }
    if (!before_value(w))
        return;
    put_string(w, s);
    after_value(w);
}

void vvs_json_num(vvs_json_writer *w, double v)
{
    if (!before_value(w))
        return;
    if (isfinite(v))
        fprintf(w->f, "%.17g", v);
    else
        fputs("null", w->f);
    after_value(w);
}

void vvs_json_int(vvs_json_writer *w, long v)
{
    if (!before_value(w))
        return;
    fprintf(w->f, "%ld", v);
    after_value(w);
}

void vvs_json_bool(vvs_json_writer *w, int v)
{
    if (!before_value(w))
        return;
    fputs(v ? "true" : "false", w->f);
    after_value(w);
}

void vvs_json_null(vvs_json_writer *w)
{
    if (!before_value(w))
        return;
    fputs("null", w->f);
    after_value(w);
}

vvs_err vvs_json_end(vvs_json_writer *w)
{
    if (w->err || !w->done || w->depth != 0)
        return VVS_ERR_INVALID;
    fputc('\n', w->f);
    if (fflush(w->f) != 0 || ferror(w->f))
        return VVS_ERR_IO;
    return VVS_OK;
}
