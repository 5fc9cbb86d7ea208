/* file.c - image files as a frame source, decoded by the host layer
 * (vvs/host/imgfile.h).  See vvs/capture_file.h. */
#include "vvs/capture_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vvs/host/imgfile.h"
#include "vvs/host/textfile.h"

enum { ST_CLOSED = 0, ST_OPEN = 1, ST_STREAMING = 2 };

#define DEFAULT_BUFFERS 2u
#define ID_INDEX_MASK 0xffu
#define ID_GEN(g) (((g) & 0xffffffu) << 8)

typedef struct vvs_file_internal state;

/* ---- one file ---------------------------------------------------- */

/* The whole of f: a JPEG into file_buf (see vvs_file_config), anything
 * else into memory the host layer allocates (*owned, freed by the caller). */
static vvs_err read_all(FILE *f, uint8_t *file_buf, size_t buf_len, const uint8_t **bytes,
                        size_t *n, char **owned)
{
    uint8_t head[3];
    size_t got = fread(head, 1, sizeof head, f);
    if (ferror(f))
        return VVS_ERR_IO;
    if (vvs_imgfile_sniff(head, got) == VVS_IMGFILE_JPEG) {
        if (!vvs_imgfile_format_readable(VVS_IMGFILE_JPEG) || !file_buf || buf_len < got)
            return VVS_ERR_UNSUPPORTED;
        memcpy(file_buf, head, got);
        *n = got + fread(file_buf + got, 1, buf_len - got, f);
        if (*n == buf_len && getc(f) != EOF)
            return VVS_ERR_CAPACITY; /* the file is larger than file_buf */
        *bytes = file_buf;
        return ferror(f) ? VVS_ERR_IO : VVS_OK;
    }
    if (fseek(f, 0, SEEK_SET) != 0 || vvs_textfile_read_stream(f, owned, n, NULL) != VVS_OK)
        return ferror(f) ? VVS_ERR_IO : VVS_ERR_PARSE;
    *bytes = (const uint8_t *)*owned;
    return VVS_OK;
}

/* Decode with the host layer's decoder: the size first (a file it refuses
 * is malformed for this port), then, when out has memory, the pixels. */
static vvs_err decode(const uint8_t *b, size_t n, const vvs_image_mut *out, int32_t *width,
                      int32_t *height)
{
    vvs_err err = vvs_imgfile_decode_into(b, n, NULL, width, height, NULL);
    if (err != VVS_OK)
        return err == VVS_ERR_UNSUPPORTED ? err : VVS_ERR_PARSE;
    if (!out || !out->data)
        return VVS_OK;
    if (out->width != *width || out->height != *height || out->stride < *width)
        return VVS_ERR_CAPACITY;
    err = vvs_imgfile_decode_into(b, n, out, width, height, NULL);
    return err == VVS_OK || err == VVS_ERR_UNSUPPORTED ? err : VVS_ERR_PARSE;
}

vvs_err vvs_file_read_grey(const char *path, uint8_t *file_buf, size_t file_buf_len,
                           const vvs_image_mut *out, int32_t *width, int32_t *height)
{
    FILE *f;
    const uint8_t *bytes = NULL;
    char *owned = NULL;
    size_t n = 0;
    vvs_err err;
    int32_t w = 0, h = 0;
    if (!path || !width || !height)
        return VVS_ERR_INVALID;
    errno = 0;
    f = fopen(path, "rb");
    if (!f)
        return errno == ENOENT || errno == ENOTDIR ? VVS_ERR_NOT_FOUND : VVS_ERR_IO;
    err = read_all(f, file_buf, file_buf_len, &bytes, &n, &owned);
    fclose(f);
    if (err == VVS_OK)
        err = decode(bytes, n, out, &w, &h);
    free(owned);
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
