/* file.c - image files (PGM; JPEG with turbojpeg) as a frame source.
 * See vvs/capture_file.h. */
#include "vvs/capture_file.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#ifdef VVS_WITH_TURBOJPEG
#include <turbojpeg.h>
#endif

enum { ST_CLOSED = 0, ST_OPEN = 1, ST_STREAMING = 2 };

#define MAX_SIDE 16384
#define DEFAULT_BUFFERS 2u
#define ID_INDEX_MASK 0xffu
#define ID_GEN(g) (((g) & 0xffffffu) << 8)
#define CHUNK 4096 /* bytes read at a time when converting 16-bit samples */

typedef struct vvs_file_internal state;

/* ---- PGM ------------------------------------------------------------ */

/* Next number of a PGM: skips whitespace and # comments; consumes the one
 * character after the digits, which must be whitespace (or the end of the
 * file when at_end_ok: the last sample of a plain PGM). */
static vvs_err next_uint(FILE *f, uint32_t *v, uint32_t max, int at_end_ok)
{
    int ch = getc(f);
    uint32_t n = 0, digits = 0;
    for (;;) {
        if (ch == '#') {
            while (ch != '\n' && ch != '\r' && ch != EOF)
                ch = getc(f);
        } else if (ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' ||
                   ch == '\f') {
            ch = getc(f);
        } else {
            break;
        }
    }
    while (ch >= '0' && ch <= '9') {
        n = n * 10u + (uint32_t)(ch - '0');
        if (n > max)
            return VVS_ERR_PARSE;
        digits++;
        ch = getc(f);
    }
    if (digits == 0 || !(ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' ||
                         ch == '\f' || (ch == EOF && at_end_ok)))
        return VVS_ERR_PARSE;
    *v = n;
    return VVS_OK;
}

static uint8_t scale(uint32_t v, uint32_t maxval)
{
    if (maxval != 255)
        v = (v * 255u + maxval / 2u) / maxval;
    return (uint8_t)v;
}

/* PGM after its two magic bytes. */
static vvs_err read_pgm(FILE *f, int plain, const vvs_image_mut *out, int32_t *width,
                        int32_t *height)
{
    uint32_t w, h, maxval, x, y;
    vvs_err err;
    if ((err = next_uint(f, &w, MAX_SIDE, 0)) != VVS_OK ||
        (err = next_uint(f, &h, MAX_SIDE, 0)) != VVS_OK ||
        (err = next_uint(f, &maxval, 65535, 0)) != VVS_OK)
        return err;
    if (w == 0 || h == 0 || maxval == 0)
        return VVS_ERR_PARSE;
    *width = (int32_t)w;
    *height = (int32_t)h;
    if (!out || !out->data)
        return VVS_OK;
    if (out->width != (int32_t)w || out->height != (int32_t)h || out->stride < (int32_t)w)
        return VVS_ERR_CAPACITY;
    for (y = 0; y < h; y++) {
        uint8_t *row = out->data + (size_t)y * (size_t)out->stride;
        if (plain) {
            for (x = 0; x < w; x++) {
                uint32_t v;
                if (next_uint(f, &v, maxval, x == w - 1 && y == h - 1) != VVS_OK)
                    return VVS_ERR_PARSE;
                row[x] = scale(v, maxval);
            }
        } else if (maxval < 256) {
            if (fread(row, 1, w, f) != w)
                return VVS_ERR_PARSE; /* truncated */
            if (maxval != 255)
                for (x = 0; x < w; x++) {
                    if (row[x] > maxval)
                        return VVS_ERR_PARSE;
                    row[x] = scale(row[x], maxval);
                }
        } else {
            /* 16-bit big-endian samples, converted a chunk at a time */
            uint8_t chunk[CHUNK];
            for (x = 0; x < w;) {
                uint32_t n = w - x < CHUNK / 2 ? w - x : CHUNK / 2, i;
                if (fread(chunk, 2, n, f) != n)
                    return VVS_ERR_PARSE;
                for (i = 0; i < n; i++) {
                    uint32_t v = (uint32_t)chunk[2 * i] << 8 | chunk[2 * i + 1];
                    if (v > maxval)
                        return VVS_ERR_PARSE;
                    row[x + i] = scale(v, maxval);
                }
                x += n;
            }
        }
    }
    return VVS_OK;
}

#ifdef VVS_WITH_TURBOJPEG
/* JPEG: the whole file into file_buf, then decompressed to grey. */
static vvs_err read_jpeg(FILE *f, uint8_t *buf, size_t buf_len, const vvs_image_mut *out,
                         int32_t *width, int32_t *height)
{
    size_t n;
    int w = 0, h = 0, sub = 0, cs = 0, ok;
    tjhandle tj;
    if (!buf || buf_len < 2)
        return VVS_ERR_UNSUPPORTED;
    buf[0] = 0xFF;
    buf[1] = 0xD8;
    n = 2 + fread(buf + 2, 1, buf_len - 2, f);
    if (n == buf_len && getc(f) != EOF)
        return VVS_ERR_CAPACITY; /* the file is larger than file_buf */
    if (ferror(f))
        return VVS_ERR_IO;
    tj = tjInitDecompress();
    if (!tj)
        return VVS_ERR_CAPACITY;
    ok = tjDecompressHeader3(tj, buf, (unsigned long)n, &w, &h, &sub, &cs) == 0 && w > 0 &&
         h > 0 && w <= MAX_SIDE && h <= MAX_SIDE;
    if (ok) {
        *width = w;
        *height = h;
        if (out && out->data) {
            if (out->width != w || out->height != h || out->stride < w) {
                tjDestroy(tj);
                return VVS_ERR_CAPACITY;
            }
            ok = tjDecompress2(tj, buf, (unsigned long)n, out->data, w, out->stride, h, TJPF_GRAY,
                               0) == 0;
        }
    }
    tjDestroy(tj);
    return ok ? VVS_OK : VVS_ERR_PARSE;
}
#endif

vvs_err vvs_file_read_grey(const char *path, uint8_t *file_buf, size_t file_buf_len,
                           const vvs_image_mut *out, int32_t *width, int32_t *height)
{
    FILE *f;
    int m0, m1;
    vvs_err err;
    int32_t w = 0, h = 0;
    if (!path || !width || !height)
        return VVS_ERR_INVALID;
    errno = 0;
    f = fopen(path, "rb");
    if (!f)
        return errno == ENOENT || errno == ENOTDIR ? VVS_ERR_NOT_FOUND : VVS_ERR_IO;
    m0 = getc(f);
    m1 = getc(f);
    if (m0 == 'P' && (m1 == '5' || m1 == '2')) {
        err = read_pgm(f, m1 == '2', out, &w, &h);
    } else if (m0 == 0xFF && m1 == 0xD8) {
#ifdef VVS_WITH_TURBOJPEG
        err = read_jpeg(f, file_buf, file_buf_len, out, &w, &h);
#else
        (void)file_buf;
        (void)file_buf_len;
        err = VVS_ERR_UNSUPPORTED;
#endif
    } else {
        err = ferror(f) ? VVS_ERR_IO : m1 == EOF ? VVS_ERR_PARSE : VVS_ERR_UNSUPPORTED;
    }
    if (err == VVS_ERR_PARSE && ferror(f))
        err = VVS_ERR_IO;
    fclose(f);
    if (err == VVS_OK) {
        *width = w;
        *height = h;
    }
    return err;
}

/* ---- names ---------------------------------------------------------- */

/* Position of the one integer conversion of a pattern: start of the '%'
 * and one past its 'd'/'u'; both 0 when there is none.  -1 when malformed
 * (two conversions, another conversion, a dangling '%'). */
static int find_conversion(const char *p, size_t *start, size_t *end, uint32_t *width, int *zero)
{
    size_t i;
    int found = 0;
    *start = *end = 0;
    *width = 0;
    *zero = 0;
    for (i = 0; p[i]; i++) {
        size_t j = i + 1;
        uint32_t w = 0;
        int z = 0;
        if (p[i] != '%')
            continue;
        if (p[j] == '%') {
            i = j;
            continue;
        }
        if (p[j] == '0') {
            z = 1;
            j++;
        }
        while (p[j] >= '0' && p[j] <= '9') {
            w = w * 10u + (uint32_t)(p[j] - '0');
            if (w > 32)
                return -1;
            j++;
        }
        if ((p[j] != 'd' && p[j] != 'u') || found)
            return -1;
        found = 1;
        *start = i;
        *end = j + 1;
        *width = w;
        *zero = z;
        i = j;
    }
    return found;
}

/* Copy src[a, b) to out at *n, turning "%%" into "%" when unescape.
 * 0 when out is full. */
static int put_literal(char *out, size_t cap, size_t *n, const char *src, size_t a, size_t b,
                       int unescape)
{
    size_t i;
    for (i = a; i < b; i++) {
        if (unescape && src[i] == '%' && i + 1 < b && src[i + 1] == '%')
            i++;
        if (*n + 1 >= cap)
            return 0;
        out[(*n)++] = src[i];
    }
    out[*n] = '\0';
    return 1;
}

/* The path of file `number` (position `index` in the sequence): 0 when it
 * does not fit, or past the one file a pattern without a number names. */
static int expand(const char *pat, uint32_t number, char *out, size_t cap, uint32_t index)
{
    size_t s, e, n = 0, len = strlen(pat);
    uint32_t width, k;
    int zero, found = find_conversion(pat, &s, &e, &width, &zero);
    char digits[12];
    uint32_t nd = 0;
    if (found < 0)
        return 0;
    if (!found) /* one file */
        return index == 0 && put_literal(out, cap, &n, pat, 0, len, 1);
    do {
        digits[nd++] = (char)('0' + number % 10u);
        number /= 10u;
    } while (number);
    if (!put_literal(out, cap, &n, pat, 0, s, 1))
        return 0;
    for (k = nd; k < width; k++) {
        if (n + 1 >= cap)
            return 0;
        out[n++] = zero ? '0' : ' ';
    }
    while (nd) {
        if (n + 1 >= cap)
            return 0;
        out[n++] = digits[--nd];
    }
    out[n] = '\0';
    return put_literal(out, cap, &n, pat, e, len, 1);
}

/* The path of the file at position index: 0 when past the end (list) or
 * it does not fit (pattern). */
static int path_at(const vvs_file_cam *c, uint32_t index, char *out, size_t cap)
{
    const state *st = &c->internal;
    if (c->config.paths) {
        size_t n = 0;
        if (index >= c->config.npaths || !c->config.paths[index])
            return 0;
        return put_literal(out, cap, &n, c->config.paths[index], 0,
                           strlen(c->config.paths[index]), 0);
    }
    return expand(st->pattern, c->config.first + index, out, cap, index);
}

/* ---- ops ------------------------------------------------------------ */

static vvs_err file_open(void *ctx, const char *source, const vvs_capture_format *want_in,
                         vvs_capture_format *got)
{
    vvs_file_cam *c = (vvs_file_cam *)ctx;
    state *st;
    vvs_capture_format want;
    char path[VVS_FILE_MAX_PATH];
    size_t s, e;
    uint32_t wd;
    int z;
    int32_t w = 0, h = 0;
    vvs_err err;

    if (!c || c->internal.state != ST_CLOSED)
        return VVS_ERR_INVALID;
    st = &c->internal;
    memset(&want, 0, sizeof want);
    if (want_in)
        want = *want_in;
    if (want.width < 0 || want.height < 0 || (want.rate_num > 0) != (want.rate_den > 0) ||
        !c->config.mem || (c->config.paths && c->config.npaths == 0) ||
        (!c->config.paths && !source))
        return VVS_ERR_INVALID;
    if (want.pixfmt != VVS_PIXFMT_ANY && want.pixfmt != VVS_PIXFMT_GREY)
        return VVS_ERR_UNSUPPORTED;
    if (want.buffers > VVS_FILE_MAX_BUFFERS)
        return VVS_ERR_CAPACITY;
    memset(st, 0, sizeof *st);
    if (!c->config.paths) {
        if (strlen(source) >= sizeof st->pattern)
            return VVS_ERR_CAPACITY;
        if (find_conversion(source, &s, &e, &wd, &z) < 0)
            return VVS_ERR_INVALID;
        strcpy(st->pattern, source);
    }
    if (!path_at(c, 0, path, sizeof path)) {
        memset(st, 0, sizeof *st);
        return VVS_ERR_CAPACITY;
    }
    err = vvs_file_read_grey(path, c->config.file_buf, c->config.file_buf_len, NULL, &w, &h);
    if (err) {
        memset(st, 0, sizeof *st);
        return err;
    }
    if ((want.width && want.width != w) || (want.height && want.height != h)) {
        memset(st, 0, sizeof *st);
        return VVS_ERR_UNSUPPORTED; /* files have the size they have */
    }
    st->width = w;
    st->height = h;
    st->nbuf = want.buffers ? want.buffers : DEFAULT_BUFFERS;
    if (c->config.mem_len < (size_t)w * (size_t)h * st->nbuf) {
        memset(st, 0, sizeof *st);
        return VVS_ERR_CAPACITY;
    }
    st->rate_num = want.rate_num ? want.rate_num : 30;
    st->rate_den = want.rate_num ? want.rate_den : 1;
    st->state = ST_OPEN;
    if (got) {
        got->pixfmt = VVS_PIXFMT_GREY;
        got->width = w;
        got->height = h;
        got->rate_num = st->rate_num;
        got->rate_den = st->rate_den;
        got->buffers = st->nbuf;
        got->stride = w;
        got->pixel_stride = 1;
        got->frame_bytes = (uint32_t)w * (uint32_t)h;
    }
    return VVS_OK;
}

static vvs_err file_start(void *ctx)
{
    vvs_file_cam *c = (vvs_file_cam *)ctx;
    if (!c || c->internal.state != ST_OPEN)
        return VVS_ERR_INVALID;
    c->internal.state = ST_STREAMING;
    return VVS_OK;
}

static vvs_err file_acquire(void *ctx, int32_t timeout_ms, vvs_frame *frame)
{
    vvs_file_cam *c = (vvs_file_cam *)ctx;
    state *st;
    uint32_t slot;
    (void)timeout_ms; /* files never make anyone wait */
    if (!c || !frame || c->internal.state != ST_STREAMING)
        return VVS_ERR_INVALID;
    st = &c->internal;
    if (st->ended)
        return VVS_ERR_NOT_FOUND;
    for (slot = 0; slot < st->nbuf && st->held[slot]; slot++)
        ;
    if (slot == st->nbuf)
        return VVS_ERR_BUSY;
    for (;;) {
        char path[VVS_FILE_MAX_PATH];
        vvs_image_mut out;
        int32_t w = 0, h = 0;
        vvs_err err = VVS_ERR_NOT_FOUND;
        int have = path_at(c, st->index, path, sizeof path);
        if (have) {
            out.data = c->config.mem + (size_t)slot * (size_t)st->width * (size_t)st->height;
            out.width = st->width;
            out.height = st->height;
            out.stride = st->width;
            err = vvs_file_read_grey(path, c->config.file_buf, c->config.file_buf_len, &out, &w,
                                     &h);
        }
        /* past the last file: the end of the list, or of the numbers */
        if (!have || (err == VVS_ERR_NOT_FOUND && !c->config.paths)) {
            if (!c->config.loop || st->index == 0) {
                st->ended = 1;
                return VVS_ERR_NOT_FOUND;
            }
            if (!st->good_in_pass)
                return VVS_ERR_PARSE; /* a whole pass without a usable file */
            st->index = 0;
            st->good_in_pass = 0;
            continue;
        }
        if (err == VVS_ERR_IO)
            return err; /* unreadable: the caller decides */
        st->index++;
        st->sequence++;
        if (err != VVS_OK) { /* missing, malformed, another size or format: skipped */
            st->dropped++;
            continue;
        }
        st->good_in_pass = 1;
        frame->image.data = out.data;
        frame->image.width = st->width;
        frame->image.height = st->height;
        frame->image.stride = st->width;
        frame->image.pixel_stride = 1;
        frame->sequence = st->sequence - 1;
        frame->timestamp_ns =
            (uint64_t)frame->sequence * st->rate_den * 1000000000u / st->rate_num;
        frame->dropped = st->dropped;
        frame->bytes_used = (uint32_t)st->width * (uint32_t)st->height;
        frame->id = ID_GEN(st->generation) | slot;
        st->dropped = 0;
        st->held[slot] = 1;
        return VVS_OK;
    }
}

static vvs_err file_release(void *ctx, const vvs_frame *frame)
{
    vvs_file_cam *c = (vvs_file_cam *)ctx;
    state *st;
    uint32_t i;
    if (!c || !frame || c->internal.state != ST_STREAMING)
        return VVS_ERR_INVALID;
    st = &c->internal;
    i = frame->id & ID_INDEX_MASK;
    if ((frame->id & ~ID_INDEX_MASK) != ID_GEN(st->generation) || i >= st->nbuf || !st->held[i])
        return VVS_ERR_INVALID;
    st->held[i] = 0;
    return VVS_OK;
}

static vvs_err file_stop(void *ctx)
{
    vvs_file_cam *c = (vvs_file_cam *)ctx;
    if (!c || c->internal.state == ST_CLOSED)
        return VVS_ERR_INVALID;
    if (c->internal.state == ST_STREAMING) {
        memset(c->internal.held, 0, sizeof c->internal.held);
        c->internal.generation++;
        c->internal.state = ST_OPEN;
    }
    return VVS_OK;
}

static vvs_err file_close(void *ctx)
{
    vvs_file_cam *c = (vvs_file_cam *)ctx;
    if (!c)
        return VVS_ERR_INVALID;
    memset(&c->internal, 0, sizeof c->internal);
    return VVS_OK;
}

const vvs_capture_ops vvs_file_cam_ops = {
    "file", file_open, file_start, file_acquire, file_release, file_stop, file_close,
};

vvs_capture vvs_file_cam_capture(vvs_file_cam *ctx)
{
    vvs_capture cap;
    cap.ops = &vvs_file_cam_ops;
    cap.ctx = ctx;
    return cap;
}
