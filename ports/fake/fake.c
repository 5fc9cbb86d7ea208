/* fake.c - synthetic frames on a virtual clock, faults on a script.
 * See vvs/capture_fake.h. */
#include "vvs/capture_fake.h"

#include <string.h>

enum { ST_CLOSED = 0, ST_OPEN = 1, ST_STREAMING = 2 };

#define DEFAULT_W 640
#define DEFAULT_H 480
#define MAX_SIDE 16384
#define DEFAULT_BUFFERS 2u
#define ID_INDEX_MASK 0xffu
#define ID_GEN(g) (((g) & 0xffffffu) << 8)
#define MS 1000000u /* ns */

typedef struct vvs_fake_internal state;

uint8_t vvs_fake_pattern(uint32_t x, uint32_t y, uint32_t sequence)
{
    return (((x - sequence) >> 5) ^ (y >> 5)) & 1u ? 215 : 40;
}

static uint64_t period_ns(const state *st)
{
    return (uint64_t)st->rate_den * 1000000000u / st->rate_num;
}

static vvs_err fake_open(void *ctx, const char *source, const vvs_capture_format *want_in,
                         vvs_capture_format *got)
{
    vvs_fake *c = (vvs_fake *)ctx;
    const vvs_fake_config *cfg;
    state *st;
    vvs_capture_format want;
    uint32_t i;
    int32_t w, h, ps, pf;
    (void)source;
    if (!c || c->internal.state != ST_CLOSED)
        return VVS_ERR_INVALID;
    cfg = &c->config;
    st = &c->internal;
    memset(&want, 0, sizeof want);
    if (want_in)
        want = *want_in;
    if (want.width < 0 || want.height < 0 || (want.rate_num > 0) != (want.rate_den > 0) ||
        cfg->width < 0 || cfg->height < 0 || cfg->row_pad < 0 || cfg->row_pad > MAX_SIDE ||
        !cfg->mem || (cfg->nfaults > 0 && !cfg->faults))
        return VVS_ERR_INVALID;
    for (i = 0; i < cfg->nfaults; i++)
        if (cfg->faults[i].kind < VVS_FAKE_TIMEOUT || cfg->faults[i].kind > VVS_FAKE_UNPLUG)
            return VVS_ERR_INVALID;
    if (cfg->nfaults > VVS_FAKE_MAX_FAULTS || want.buffers > VVS_FAKE_MAX_BUFFERS)
        return VVS_ERR_CAPACITY;
    if (cfg->open_err)
        return cfg->open_err;
    switch (want.pixfmt) {
    case VVS_PIXFMT_ANY: case VVS_PIXFMT_GREY: pf = VVS_PIXFMT_GREY; ps = 1; break;
    case VVS_PIXFMT_YUYV: pf = VVS_PIXFMT_YUYV; ps = 2; break;
    default: return VVS_ERR_UNSUPPORTED;
    }
    if (pf != VVS_PIXFMT_GREY && cfg->render)
        return VVS_ERR_UNSUPPORTED; /* the renderer writes grey */
    /* the fake "device" has one size when configured, else takes the request */
    w = cfg->width ? cfg->width : want.width ? want.width : DEFAULT_W;
    h = cfg->height ? cfg->height : want.height ? want.height : DEFAULT_H;
    if (w > MAX_SIDE || h > MAX_SIDE)
        return VVS_ERR_UNSUPPORTED;
    memset(st, 0, sizeof *st);
    st->pixfmt = pf;
    st->width = w;
    st->height = h;
    st->pixel_stride = ps;
    st->stride = w * ps + cfg->row_pad;
    st->nbuf = want.buffers ? want.buffers : DEFAULT_BUFFERS;
    st->rate_num = want.rate_num ? want.rate_num : 30;
    st->rate_den = want.rate_num ? want.rate_den : 1;
    if (cfg->mem_len < (size_t)st->stride * (size_t)h * st->nbuf) {
        memset(st, 0, sizeof *st);
        return VVS_ERR_CAPACITY;
    }
    st->state = ST_OPEN;
    if (got) {
        got->pixfmt = pf;
        got->width = w;
        got->height = h;
        got->rate_num = st->rate_num;
        got->rate_den = st->rate_den;
        got->buffers = st->nbuf;
        got->stride = st->stride;
        got->pixel_stride = ps;
        got->frame_bytes = (uint32_t)st->stride * (uint32_t)h;
    }
    return VVS_OK;
}

static vvs_err fake_start(void *ctx)
{
    vvs_fake *c = (vvs_fake *)ctx;
    if (!c || c->internal.state != ST_OPEN)
        return VVS_ERR_INVALID;
    if (c->internal.gone)
        return VVS_ERR_NODEV;
    if (c->config.start_err)
        return c->config.start_err;
    c->internal.state = ST_STREAMING;
    return VVS_OK;
}

/* Draw frame `seq` into buffer slot i. */
static vvs_err draw(vvs_fake *c, uint32_t i, uint32_t seq, uint64_t t_ns)
{
    state *st = &c->internal;
    uint8_t *base = c->config.mem + (size_t)i * (size_t)st->stride * (size_t)st->height;
    uint32_t x, y;
    if (c->config.render) {
        vvs_image_mut out;
        out.data = base;
        out.width = st->width;
        out.height = st->height;
        out.stride = st->stride;
        return c->config.render(c->config.render_user, seq, t_ns, &out);
    }
    for (y = 0; y < (uint32_t)st->height; y++) {
        uint8_t *row = base + (size_t)y * (size_t)st->stride;
        for (x = 0; x < (uint32_t)st->width; x++) {
            row[x * (uint32_t)st->pixel_stride] = vvs_fake_pattern(x, y, seq);
            if (st->pixel_stride == 2)
                row[x * 2 + 1] = 128; /* chroma */
        }
    }
    return VVS_OK;
}

/* A fault of `kind` scripted for frame n that has fired fewer than `times`
 * times: count it and say so. */
static int fire(vvs_fake *c, uint32_t n, int32_t kind, uint32_t *arg)
{
    uint32_t i;
    for (i = 0; i < c->config.nfaults; i++) {
        const vvs_fake_fault *f = &c->config.faults[i];
        uint32_t times = (kind == VVS_FAKE_TIMEOUT || kind == VVS_FAKE_IO) && f->arg ? f->arg : 1;
        if (f->frame == n && f->kind == kind && c->internal.fired[i] < times) {
            c->internal.fired[i]++;
            if (arg)
                *arg = f->arg;
            return 1;
        }
    }
    return 0;
}

/* Consume waiting time: VVS_OK when the stall is over, else the error. */
static vvs_err wait_stall(state *st, int32_t timeout_ms)
{
    uint64_t w;
    if (st->stall_left_ns == 0)
        return VVS_OK;
    w = timeout_ms < 0 ? st->stall_left_ns : timeout_ms == 0 ? MS : (uint64_t)timeout_ms * MS;
    if (w >= st->stall_left_ns) {
        st->now_ns += st->stall_left_ns;
        st->stall_ns += st->stall_left_ns;
        st->stall_left_ns = 0;
        return VVS_OK;
    }
    st->now_ns += w;
    st->stall_ns += w;
    st->stall_left_ns -= w;
    return timeout_ms == 0 ? VVS_ERR_AGAIN : VVS_ERR_TIMEOUT;
}

static vvs_err fake_acquire(void *ctx, int32_t timeout_ms, vvs_frame *frame)
{
    vvs_fake *c = (vvs_fake *)ctx;
    state *st;
    uint32_t slot, arg = 0;
    vvs_err err;
    if (!c || !frame || c->internal.state != ST_STREAMING)
        return VVS_ERR_INVALID;
    st = &c->internal;
    if (st->gone)
        return VVS_ERR_NODEV;
    for (slot = 0; slot < st->nbuf && st->held[slot]; slot++)
        ;
    if (slot == st->nbuf)
        return VVS_ERR_BUSY;
    for (;;) {
        uint32_t n = st->next;
        uint64_t due;
        if (fire(c, n, VVS_FAKE_UNPLUG, NULL)) {
            st->gone = 1;
            return VVS_ERR_NODEV;
        }
        if (fire(c, n, VVS_FAKE_IO, NULL))
            return VVS_ERR_IO;
        if (fire(c, n, VVS_FAKE_TIMEOUT, NULL)) {
            st->now_ns += timeout_ms > 0 ? (uint64_t)timeout_ms * MS : 0;
            return timeout_ms == 0 ? VVS_ERR_AGAIN : VVS_ERR_TIMEOUT;
        }
        if (fire(c, n, VVS_FAKE_STALL, &arg))
            st->stall_left_ns = (uint64_t)arg * MS;
        if ((err = wait_stall(st, timeout_ms)) != VVS_OK)
            return err;
        due = (uint64_t)n * period_ns(st) + st->stall_ns;
        if (st->now_ns < due)
            st->now_ns = due;
        st->next++;
        if (fire(c, n, VVS_FAKE_DROP, NULL))
            continue; /* lost upstream: a gap in the sequence */
        if (fire(c, n, VVS_FAKE_CORRUPT, NULL)) {
            st->dropped++;
            continue;
        }
        if ((err = draw(c, slot, n, st->now_ns)) != VVS_OK)
            return err;
        frame->image.data = c->config.mem + (size_t)slot * (size_t)st->stride * (size_t)st->height;
        frame->image.width = st->width;
        frame->image.height = st->height;
        frame->image.stride = st->stride;
        frame->image.pixel_stride = st->pixel_stride;
        if (fire(c, n, VVS_FAKE_SHORT_STRIDE, NULL))
            frame->image.stride = st->width * st->pixel_stride - 1;
        frame->timestamp_ns = st->now_ns;
        frame->sequence = n;
        frame->dropped = st->dropped;
        frame->bytes_used = (uint32_t)st->stride * (uint32_t)st->height;
        frame->id = ID_GEN(st->generation) | slot;
        st->dropped = 0;
        st->held[slot] = 1;
        return VVS_OK;
    }
}

static vvs_err fake_release(void *ctx, const vvs_frame *frame)
{
    vvs_fake *c = (vvs_fake *)ctx;
    state *st;
    uint32_t i;
    if (!c || !frame || c->internal.state != ST_STREAMING)
        return VVS_ERR_INVALID;
    st = &c->internal;
    i = frame->id & ID_INDEX_MASK;
    if ((frame->id & ~ID_INDEX_MASK) != ID_GEN(st->generation) || i >= st->nbuf || !st->held[i])
        return VVS_ERR_INVALID;
    st->held[i] = 0;
    return st->gone ? VVS_ERR_NODEV : VVS_OK;
}

static vvs_err fake_stop(void *ctx)
{
    vvs_fake *c = (vvs_fake *)ctx;
    if (!c || c->internal.state == ST_CLOSED)
        return VVS_ERR_INVALID;
    if (c->internal.state == ST_STREAMING) {
        memset(c->internal.held, 0, sizeof c->internal.held);
        c->internal.generation++;
        c->internal.state = ST_OPEN;
    }
    return VVS_OK;
}

static vvs_err fake_close(void *ctx)
{
    vvs_fake *c = (vvs_fake *)ctx;
    if (!c)
        return VVS_ERR_INVALID;
    memset(&c->internal, 0, sizeof c->internal);
    return VVS_OK;
}

const vvs_capture_ops vvs_fake_ops = {
    "fake", fake_open, fake_start, fake_acquire, fake_release, fake_stop, fake_close,
};

vvs_capture vvs_fake_capture(vvs_fake *ctx)
{
    vvs_capture cap;
    cap.ops = &vvs_fake_ops;
    cap.ctx = ctx;
    return cap;
}
