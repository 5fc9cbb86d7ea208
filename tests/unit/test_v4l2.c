/* test_v4l2.c - the V4L2 port against an emulated capture driver.
 *
 * The port's code runs unchanged; only its system-call table points at the
 * emulator below.  The emulator behaves like a vb2-based driver: it lists
 * formats and substitutes unsupported ones in S_FMT, clamps sizes and buffer
 * counts, pads bytesperline, owns the queue for the first file handle that
 * allocates buffers (a second opener gets EBUSY), produces frames on an
 * emulated clock that only poll() advances, flags or truncates frames on a
 * script, and can be unplugged mid-stream (ENODEV from every ioctl, POLLERR
 * from poll).  Its buffer memory is a memfd per buffer, so the port's mmap
 * and munmap are the real system calls on real memory; the emulator checks
 * that every mapping is gone before buffers are freed or the fd is closed.
 * With emu_mplane() it is a multi-planar-only driver (rkisp1, bcm2835-isp):
 * every call takes the _MPLANE buffer type, formats are v4l2_pix_format_mplane,
 * buffers carry v4l2_plane arrays, NV12M / YUV420M keep each plane in its own
 * memfd with its own mmap cookie, and plane 0 may start with a header
 * (data_offset, counted in bytesused as V4L2 says).
 *
 * Opt-in: VVS_TEST_VIDEO_DEVICE=/dev/videoN captures from a real device.
 */
#define _GNU_SOURCE /* memfd_create */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <setjmp.h>
#include <sys/mman.h>
#include <unistd.h>
#include <linux/videodev2.h>
#include <cmocka.h>

#include "vvs/capture_v4l2.h"
#ifdef VVS_WITH_TURBOJPEG
#include <turbojpeg.h>
#endif

/* ===================================================================== */
/* The emulated driver                                                    */
/* ===================================================================== */

#define EMU_MAX_BUF 16
#define EMU_MAX_FDS 4
#define EMU_FD_BASE 100
#define EMU_OFFSET_STEP 0x100000u /* mmap cookie spacing of buffers */
#define EMU_PLANE_STEP 0x10000u   /* ... and of the planes of one buffer */
#define EMU_MAX_PLANES 3
#define EMU_MAX_SCRIPT 16
#define EMU_MAX_INJECT 8
#define EMU_MAX_MAPS 64
#define EMU_PAD 0xEEu /* bytes outside the image */
#define INJ_MMAP 0ul
#define INJ_MUNMAP 1ul
#define INJ_CLOSE 2ul

enum {
    EV_OK = 0, EV_ERROR, EV_SHORT, EV_STALL, EV_UNPLUG, EV_BADJPEG, EV_JPEGSIZE,
    /* multi-planar */
    EV_SHORT_CHROMA, /* plane 1 half filled, plane 0 complete */
    EV_OVERRUN,      /* plane 0 bytesused beyond its length */
    EV_BADOFFSET,    /* plane 0 data_offset beyond its bytesused */
    EV_NOOFFSET      /* plane 0 bytesused leaves out data_offset */
};
enum { B_IDLE = 0, B_QUEUED, B_DONE };

typedef struct emu_event {
    uint32_t frame; /* produced-frame number it applies to */
    int kind;
    uint32_t ms;    /* EV_STALL: extra delay before this frame */
} emu_event;

typedef struct emu_inject {
    unsigned long req; /* ioctl request, or INJ_MMAP / INJ_MUNMAP / INJ_CLOSE */
    int nth;           /* fail the nth such call (1-based) */
    int err;           /* errno to return */
    int seen;
} emu_inject;

typedef struct emu_buf {
    int memfd;
    uint8_t *mem;   /* the emulator's own mapping (not counted) */
    uint32_t len;
    int state;
    uint32_t order; /* completion / queue order */
    uint32_t flags, bytesused, sequence;
    uint32_t data_offset; /* plane 0, multi-planar */
    uint64_t ts_ns;
    /* multi-planar: planes 1.. (chroma of NV12M / YUV420M); plane 0 is above */
    int pfd[EMU_MAX_PLANES];
    uint8_t *pmem[EMU_MAX_PLANES];
    uint32_t plen[EMU_MAX_PLANES], pused[EMU_MAX_PLANES];
} emu_buf;

typedef struct emu_dev {
    /* ---- description, set by each test ---- */
    uint32_t caps;            /* capabilities */
    uint32_t device_caps;     /* reported with V4L2_CAP_DEVICE_CAPS when nonzero */
    int not_v4l2;             /* QUERYCAP gives ENOTTY */
    int qemu_user;            /* every ioctl gives ENOSYS, as under qemu-user */
    int mplane;               /* multi-planar-only driver (emu_mplane()) */
    uint32_t data_offset;     /* mplane: header bytes in front of plane 0's image */
    int planes_delta;         /* mplane: G_FMT num_planes off by this much */
    int querybuf_planes_delta; /* mplane: QUERYBUF plane count off by this much */
    uint32_t short_plane_len; /* mplane: QUERYBUF plane 0 length this much short */
    uint32_t formats[8];
    int nformats;
    uint32_t subst_from, subst_to; /* S_FMT(from) yields to */
    uint32_t sizes[4][2];
    int nsizes;
    uint32_t bpl_align;        /* bytesperline alignment, bytes */
    int bad_bpl, bad_sizeimage;
    int y_only_sizeimage;      /* sizeimage of the Y plane alone (NV12 taken for NV12M) */
    uint32_t field;            /* reported field (0 = NONE) */
    uint32_t min_bufs, max_bufs;
    int zero_bufs;             /* REQBUFS grants 0 */
    uint32_t short_length;     /* QUERYBUF length reported this much short */
    int no_parm, fixed_rate;
    uint32_t fps;              /* current frame rate */
    int exclusive;             /* a second open() gets EBUSY */
    int eintr_all;             /* every call fails once with EINTR first */
    uint32_t poll_eintr;       /* this many polls fail with EINTR */
    int pollerr_spurious;
    int poll_err;              /* poll fails with this errno */
    int poll_nval;             /* poll reports POLLNVAL */
    int poll_eintr_full;       /* an interrupted poll used up all its time */
    int open_err;              /* open() fails with this errno */      /* poll says POLLERR while DQBUF says EAGAIN */
    int dq_wrong_index;        /* DQBUF returns a buffer that is not queued */
    emu_event script[EMU_MAX_SCRIPT];
    int nscript;
    emu_inject inject[EMU_MAX_INJECT];
    int ninject;

    /* ---- state ---- */
    int fd_open[EMU_MAX_FDS];
    int opens, closes;
    int owner;                 /* fd owning the queue, -1 none */
    struct v4l2_pix_format cur;
    emu_buf buf[EMU_MAX_BUF];
    uint32_t nbuf;
    int streaming, unplugged;
    uint32_t produced, seq, order;
    uint64_t now_ns, next_ns, period_ns;
    struct { void *addr; size_t len; int fd; uint32_t buf, plane; } maps[EMU_MAX_MAPS];
    int live_maps;
    int chroma_maps;           /* mappings of planes other than 0 ever made */
    /* ---- what the tests look at ---- */
    int violations;            /* contract breaches by the port */
    int eintr_count, toggle;
    int poll_calls;
    int poll_timeouts[16];
    int streamons, streamoffs, qbufs, dqbufs, reqbufs0;
} emu_dev;

static emu_dev emu;

static void emu_reset(void)
{
    memset(&emu, 0, sizeof emu);
    emu.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
    emu.formats[0] = V4L2_PIX_FMT_GREY;
    emu.nformats = 1;
    emu.sizes[0][0] = 640;
    emu.sizes[0][1] = 480;
    emu.sizes[1][0] = 320;
    emu.sizes[1][1] = 240;
    emu.nsizes = 2;
    emu.bpl_align = 1;
    emu.min_bufs = 2;
    emu.max_bufs = 6;
    emu.fps = 30;
    emu.owner = -1;
    emu.cur.pixelformat = V4L2_PIX_FMT_GREY;
    emu.cur.width = 640;
    emu.cur.height = 480;
}

static uint32_t emu_bpp(uint32_t fourcc)
{
    return fourcc == V4L2_PIX_FMT_YUYV ? 2u : 1u;
}

static uint32_t align_up(uint32_t v, uint32_t a)
{
    return a > 1 ? (v + a - 1) / a * a : v;
}

/* Plane 0's sizeimage: the whole frame, or the Y plane of NV12M / YUV420M. */
static uint32_t emu_sizeimage(const struct v4l2_pix_format *p)
{
    uint32_t y = p->bytesperline * p->height;
    switch (p->pixelformat) {
    case V4L2_PIX_FMT_NV12: return y + p->bytesperline * ((p->height + 1) / 2);
    case V4L2_PIX_FMT_YUV420: return y + 2 * ((p->bytesperline + 1) / 2) * ((p->height + 1) / 2);
    case V4L2_PIX_FMT_MJPEG: return p->width * p->height + 4096;
    default: return y; /* GREY, YUYV, NV12M, YUV420M */
    }
}

static uint32_t emu_type(void)
{
    return emu.mplane ? V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE : V4L2_BUF_TYPE_VIDEO_CAPTURE;
}

/* Memory planes of a format (multi-planar driver). */
static uint32_t emu_nplanes(uint32_t fourcc)
{
    switch (fourcc) {
    case V4L2_PIX_FMT_NV12M: return 2;
    case V4L2_PIX_FMT_YUV420M: return 3;
    default: return 1;
    }
}

/* bytesperline and sizeimage of plane k >= 1 (chroma). */
static void emu_chroma(const struct v4l2_pix_format *p, uint32_t *bpl, uint32_t *size)
{
    *bpl = p->pixelformat == V4L2_PIX_FMT_NV12M ? p->bytesperline : (p->bytesperline + 1) / 2;
    *size = *bpl * ((p->height + 1) / 2);
}

/* The current format as a multi-planar driver reports it. */
static void emu_to_mp(const struct v4l2_pix_format *p, struct v4l2_pix_format_mplane *m)
{
    uint32_t k, np = emu_nplanes(p->pixelformat), cbpl, csize;
    memset(m, 0, sizeof *m);
    m->width = p->width;
    m->height = p->height;
    m->pixelformat = p->pixelformat;
    m->field = p->field;
    m->num_planes = (uint8_t)((int)np + emu.planes_delta);
    m->plane_fmt[0].bytesperline = p->bytesperline;
    m->plane_fmt[0].sizeimage = p->sizeimage;
    emu_chroma(p, &cbpl, &csize);
    for (k = 1; k < np; k++) {
        m->plane_fmt[k].bytesperline = cbpl;
        m->plane_fmt[k].sizeimage = csize;
    }
}

/* The luma the emulator writes for pixel (x, y) of frame seq. */
static uint8_t pattern(uint32_t x, uint32_t y, uint32_t seq)
{
    return (uint8_t)((x + 2 * y + 3 * seq) & 0xffu);
}

static int emu_fd_ok(int fd)
{
    return fd >= EMU_FD_BASE && fd < EMU_FD_BASE + EMU_MAX_FDS && emu.fd_open[fd - EMU_FD_BASE];
}

static int emu_injected(unsigned long req)
{
    int i;
    for (i = 0; i < emu.ninject; i++) {
        emu_inject *in = &emu.inject[i];
        if (in->req == req && ++in->seen == in->nth)
            return -in->err;
    }
    return 0;
}

static void emu_inject_add(unsigned long req, int nth, int err)
{
    emu_inject *in = &emu.inject[emu.ninject++];
    in->req = req;
    in->nth = nth;
    in->err = err;
    in->seen = 0;
}

static int emu_eintr(void)
{
    if (!emu.eintr_all)
        return 0;
    emu.toggle = !emu.toggle;
    if (emu.toggle) {
        emu.eintr_count++;
        return 1;
    }
    return 0;
}

static const emu_event *emu_event_for(uint32_t frame)
{
    int i;
    for (i = 0; i < emu.nscript; i++)
        if (emu.script[i].frame == frame)
            return &emu.script[i];
    return NULL;
}

static void emu_script(uint32_t frame, int kind, uint32_t ms)
{
    emu_event *e = &emu.script[emu.nscript++];
    e->frame = frame;
    e->kind = kind;
    e->ms = ms;
}

static void emu_fill(emu_buf *b, uint32_t seq)
{
    const struct v4l2_pix_format *p = &emu.cur;
    uint32_t x, y, k, ps = emu_bpp(p->pixelformat);
    uint8_t *base = b->mem + emu.data_offset; /* plane 0's image */
    memset(b->mem, (int)EMU_PAD, b->len);
    b->data_offset = emu.data_offset;
    for (k = 1; k < emu_nplanes(p->pixelformat); k++) {
        memset(b->pmem[k], 128, b->plen[k]); /* chroma */
        b->pused[k] = b->plen[k];
    }
    if (p->pixelformat == V4L2_PIX_FMT_MJPEG) {
#ifdef VVS_WITH_TURBOJPEG
        static uint8_t grey[640 * 480];
        unsigned char *out = base;
        unsigned long size = b->len - emu.data_offset;
        tjhandle tj = tjInitCompress();
        const emu_event *ev = emu_event_for(emu.produced);
        uint32_t w = ev && ev->kind == EV_JPEGSIZE ? p->width / 2 : p->width;
        for (y = 0; y < p->height; y++)
            for (x = 0; x < w; x++)
                grey[y * w + x] = pattern(x, y, seq);
        assert_int_equal(tjCompress2(tj, grey, (int)w, 0, (int)p->height, TJPF_GRAY, &out,
                                     &size, TJSAMP_GRAY, 100, TJFLAG_NOREALLOC), 0);
        tjDestroy(tj);
        b->bytesused = emu.data_offset + (uint32_t)size;
#else
        fail_msg("MJPEG frames need turbojpeg");
#endif
        return;
    }
    for (y = 0; y < p->height; y++)
        for (x = 0; x < p->width; x++) {
            base[y * p->bytesperline + x * ps] = pattern(x, y, seq);
            if (ps == 2)
                base[y * p->bytesperline + x * ps + 1] = 128; /* chroma */
        }
    b->bytesused = emu.data_offset + emu_sizeimage(p);
}

/* When the next frame (number emu.produced) is due: a stall delays it. */
static uint64_t emu_due(void)
{
    const emu_event *ev = emu_event_for(emu.produced);
    return emu.next_ns + (ev && ev->kind == EV_STALL ? (uint64_t)ev->ms * 1000000u : 0);
}

/* Complete queued buffers for every frame due by now (oldest queued first). */
static void emu_advance(void)
{
    while (emu.streaming && !emu.unplugged && emu.now_ns >= emu_due()) {
        const emu_event *ev = emu_event_for(emu.produced);
        uint64_t t = emu_due();
        emu_buf *b = NULL;
        uint32_t i;
        if (ev && ev->kind == EV_UNPLUG) {
            emu.unplugged = 1;
            return;
        }
        for (i = 0; i < emu.nbuf; i++)
            if (emu.buf[i].state == B_QUEUED && (!b || emu.buf[i].order < b->order))
                b = &emu.buf[i];
        if (b) {
            emu_fill(b, emu.seq);
            b->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
            if (ev && ev->kind == EV_ERROR)
                b->flags |= V4L2_BUF_FLAG_ERROR;
            if (ev && ev->kind == EV_SHORT)
                b->bytesused = b->data_offset + (b->bytesused - b->data_offset) / 2;
            if (ev && ev->kind == EV_SHORT_CHROMA)
                b->pused[1] /= 2;
            if (ev && ev->kind == EV_OVERRUN)
                b->bytesused = b->len + 1;
            if (ev && ev->kind == EV_BADOFFSET)
                b->data_offset = b->bytesused + 16;
            if (ev && ev->kind == EV_NOOFFSET)
                b->bytesused -= b->data_offset;
            if (ev && ev->kind == EV_BADJPEG)
                memset(b->mem, 0x55, 64);
            b->sequence = emu.seq;
            b->ts_ns = t;
            b->state = B_DONE;
            b->order = emu.order++;
        }
        /* with no buffer queued the frame is lost, as in a real driver */
        emu.seq++;
        emu.produced++;
        emu.next_ns = t + emu.period_ns;
    }
}

static void emu_free_buffers(void)
{
    uint32_t i, k;
    for (i = 0; i < emu.nbuf; i++) {
        munmap(emu.buf[i].mem, emu.buf[i].len);
        close(emu.buf[i].memfd);
        for (k = 1; k < EMU_MAX_PLANES; k++)
            if (emu.buf[i].pmem[k]) {
                munmap(emu.buf[i].pmem[k], emu.buf[i].plen[k]);
                close(emu.buf[i].pfd[k]);
            }
    }
    memset(emu.buf, 0, sizeof emu.buf);
    emu.nbuf = 0;
}

static void emu_pick_size(uint32_t w, uint32_t h, uint32_t *ow, uint32_t *oh)
{
    int i, best = 0;
    uint64_t bd = UINT64_MAX;
    for (i = 0; i < emu.nsizes; i++) {
        int64_t dw = (int64_t)emu.sizes[i][0] - w, dh = (int64_t)emu.sizes[i][1] - h;
        uint64_t d = (uint64_t)(dw < 0 ? -dw : dw) + (uint64_t)(dh < 0 ? -dh : dh);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    *ow = emu.sizes[best][0];
    *oh = emu.sizes[best][1];
}

static int emu_listed(uint32_t fourcc)
{
    int i;
    for (i = 0; i < emu.nformats; i++)
        if (emu.formats[i] == fourcc)
            return 1;
    return 0;
}

static int emu_s_fmt(int fd, struct v4l2_format *f)
{
    struct v4l2_pix_format p;
    uint32_t w = emu.mplane ? f->fmt.pix_mp.width : f->fmt.pix.width;
    uint32_t h = emu.mplane ? f->fmt.pix_mp.height : f->fmt.pix.height;
    if (f->type != emu_type())
        return -EINVAL;
    if (emu.streaming || (emu.owner >= 0 && emu.owner != fd) || (emu.nbuf > 0))
        return -EBUSY; /* vb2_is_busy */
    memset(&p, 0, sizeof p);
    p.pixelformat = emu.mplane ? f->fmt.pix_mp.pixelformat : f->fmt.pix.pixelformat;
    if (emu.subst_from && p.pixelformat == emu.subst_from)
        p.pixelformat = emu.subst_to;
    else if (!emu_listed(p.pixelformat))
        p.pixelformat = emu.formats[0]; /* drivers substitute, never refuse */
    emu_pick_size(w, h, &p.width, &p.height);
    p.field = emu.field ? emu.field : V4L2_FIELD_NONE;
    p.bytesperline = p.pixelformat == V4L2_PIX_FMT_MJPEG
                         ? 0 : align_up(p.width * emu_bpp(p.pixelformat), emu.bpl_align);
    p.sizeimage = emu_sizeimage(&p);
    if (emu.bad_bpl)
        p.bytesperline = p.width * emu_bpp(p.pixelformat) - 1;
    if (emu.bad_sizeimage)
        p.sizeimage -= 1;
    if (emu.y_only_sizeimage)
        p.sizeimage = p.bytesperline * p.height;
    emu.cur = p;
    if (emu.mplane)
        emu_to_mp(&p, &f->fmt.pix_mp);
    else
        f->fmt.pix = p;
    return 0;
}

static int emu_reqbufs(int fd, struct v4l2_requestbuffers *rb)
{
    uint32_t i, n;
    if (rb->type != emu_type() || rb->memory != V4L2_MEMORY_MMAP)
        return -EINVAL;
    if (emu.owner >= 0 && emu.owner != fd)
        return -EBUSY;
    if (emu.live_maps > 0)
        return -EBUSY; /* vb2: buffers still mapped */
    if (rb->count == 0) {
        emu.reqbufs0++;
        emu.streaming = 0;
        emu_free_buffers();
        emu.owner = -1;
        return 0;
    }
    if (emu.streaming)
        return -EBUSY;
    emu_free_buffers();
    n = rb->count;
    if (n < emu.min_bufs)
        n = emu.min_bufs;
    if (n > emu.max_bufs)
        n = emu.max_bufs;
    if (emu.zero_bufs)
        n = 0;
    for (i = 0; i < n; i++) {
        emu_buf *b = &emu.buf[i];
        uint32_t k, cbpl, csize;
        b->len = align_up(emu.cur.sizeimage + emu.data_offset, 4096);
        b->memfd = memfd_create("emu-v4l2", MFD_CLOEXEC);
        assert_true(b->memfd >= 0);
        assert_int_equal(ftruncate(b->memfd, (off_t)b->len), 0);
        b->mem = mmap(NULL, b->len, PROT_READ | PROT_WRITE, MAP_SHARED, b->memfd, 0);
        assert_true(b->mem != MAP_FAILED);
        b->state = B_IDLE;
        emu_chroma(&emu.cur, &cbpl, &csize);
        for (k = 1; emu.mplane && k < emu_nplanes(emu.cur.pixelformat); k++) {
            b->plen[k] = align_up(csize, 4096);
            b->pfd[k] = memfd_create("emu-v4l2-plane", MFD_CLOEXEC);
            assert_true(b->pfd[k] >= 0);
            assert_int_equal(ftruncate(b->pfd[k], (off_t)b->plen[k]), 0);
            b->pmem[k] = mmap(NULL, b->plen[k], PROT_READ | PROT_WRITE, MAP_SHARED, b->pfd[k], 0);
            assert_true(b->pmem[k] != MAP_FAILED);
        }
    }
    emu.nbuf = n;
    emu.owner = n > 0 ? fd : -1;
    rb->count = n;
    return 0;
}

static void to_timeval(uint64_t ns, struct v4l2_buffer *b)
{
    b->timestamp.tv_sec = (time_t)(ns / 1000000000u);
    b->timestamp.tv_usec = (suseconds_t)(ns % 1000000000u / 1000u);
}

static int emu_ioctl(void *user, int fd, unsigned long req, void *arg)
{
    int r;
    (void)user;
    if (!emu_fd_ok(fd)) {
        emu.violations++;
        return -EBADF;
    }
    if (emu_eintr())
        return -EINTR;
    if ((r = emu_injected(req)) != 0)
        return r;
    if (emu.qemu_user)
        return -ENOSYS; /* qemu-user: no translation for V4L2 ioctls */
    if (emu.unplugged)
        return -ENODEV; /* video device unregistered */
    if (req == VIDIOC_QUERYCAP) {
        struct v4l2_capability *c = arg;
        if (emu.not_v4l2)
            return -ENOTTY;
        memset(c, 0, sizeof *c);
        strcpy((char *)c->driver, "emu");
        strcpy((char *)c->card, "emulated camera");
        c->capabilities = emu.caps;
        if (emu.device_caps) {
            c->capabilities |= V4L2_CAP_DEVICE_CAPS;
            c->device_caps = emu.device_caps;
        }
        return 0;
    }
    if (emu.not_v4l2)
        return -ENOTTY;
    if (req == VIDIOC_ENUM_FMT) {
        struct v4l2_fmtdesc *d = arg;
        if (d->type != emu_type() || d->index >= (uint32_t)emu.nformats)
            return -EINVAL;
        d->pixelformat = emu.formats[d->index];
        d->flags = d->pixelformat == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0;
        return 0;
    }
    if (req == VIDIOC_G_FMT) {
        struct v4l2_format *f = arg;
        if (f->type != emu_type())
            return -EINVAL;
        if (emu.mplane)
            emu_to_mp(&emu.cur, &f->fmt.pix_mp);
        else
            f->fmt.pix = emu.cur;
        return 0;
    }
    if (req == VIDIOC_S_FMT)
        return emu_s_fmt(fd, arg);
    if (req == VIDIOC_G_PARM || req == VIDIOC_S_PARM) {
        struct v4l2_streamparm *p = arg;
        if (emu.no_parm)
            return -ENOTTY;
        if (p->type != emu_type())
            return -EINVAL;
        if (req == VIDIOC_S_PARM && !emu.fixed_rate) {
            const struct v4l2_fract *t = &p->parm.capture.timeperframe;
            uint32_t fps = t->numerator ? t->denominator / t->numerator : 30;
            emu.fps = fps >= 23 ? 30 : 15; /* the rates the sensor has */
        }
        memset(&p->parm, 0, sizeof p->parm);
        p->parm.capture.capability = emu.fixed_rate ? 0 : V4L2_CAP_TIMEPERFRAME;
        p->parm.capture.timeperframe.numerator = 1;
        p->parm.capture.timeperframe.denominator = emu.fps;
        return 0;
    }
    if (req == VIDIOC_REQBUFS)
        return emu_reqbufs(fd, arg);
    if (req == VIDIOC_QUERYBUF || req == VIDIOC_QBUF || req == VIDIOC_DQBUF) {
        struct v4l2_buffer *b = arg;
        uint32_t np = emu_nplanes(emu.cur.pixelformat);
        emu_buf *eb;
        if (b->type != emu_type() || b->memory != V4L2_MEMORY_MMAP)
            return -EINVAL;
        if (emu.mplane && !b->m.planes)
            return -EFAULT;
        if (emu.mplane && (b->length < np || b->length > VIDEO_MAX_PLANES))
            return -EINVAL; /* vb2: the plane array must hold every plane */
        if (emu.owner != fd)
            return -EBUSY;
        if (req == VIDIOC_DQBUF) {
            uint32_t i;
            eb = NULL;
            if (!emu.streaming)
                return -EINVAL;
            emu_advance();
            for (i = 0; i < emu.nbuf; i++)
                if (emu.buf[i].state == B_DONE && (!eb || emu.buf[i].order < eb->order))
                    eb = &emu.buf[i];
            if (!eb)
                return -EAGAIN;
            emu.dqbufs++;
            eb->state = B_IDLE;
            b->index = (uint32_t)(eb - emu.buf);
            if (emu.dq_wrong_index)
                b->index = emu.dq_wrong_index > 1 ? 99 : (b->index + 1) % emu.nbuf;
            b->flags = eb->flags;
            b->sequence = eb->sequence;
            b->field = V4L2_FIELD_NONE;
            to_timeval(eb->ts_ns, b);
            if (emu.mplane) {
                uint32_t k;
                struct v4l2_plane *pl = b->m.planes;
                b->bytesused = 0;
                b->length = np;
                memset(pl, 0, np * sizeof pl[0]);
                pl[0].bytesused = eb->bytesused;
                pl[0].length = eb->len;
                pl[0].data_offset = eb->data_offset;
                pl[0].m.mem_offset = b->index * EMU_OFFSET_STEP;
                for (k = 1; k < np; k++) {
                    pl[k].bytesused = eb->pused[k];
                    pl[k].length = eb->plen[k];
                    pl[k].m.mem_offset = b->index * EMU_OFFSET_STEP + k * EMU_PLANE_STEP;
                }
            } else {
                b->bytesused = eb->bytesused;
                b->length = eb->len;
            }
            return 0;
        }
        if (b->index >= emu.nbuf)
            return -EINVAL;
        eb = &emu.buf[b->index];
        if (req == VIDIOC_QUERYBUF) {
            b->flags = eb->state == B_QUEUED ? V4L2_BUF_FLAG_QUEUED : 0;
            if (emu.mplane) {
                uint32_t k;
                struct v4l2_plane *pl = b->m.planes;
                memset(pl, 0, np * sizeof pl[0]);
                for (k = 0; k < np; k++) {
                    pl[k].length = k == 0 ? eb->len - emu.short_plane_len : eb->plen[k];
                    pl[k].m.mem_offset = b->index * EMU_OFFSET_STEP + k * EMU_PLANE_STEP;
                }
                b->length = (uint32_t)((int)np + emu.querybuf_planes_delta);
                return 0;
            }
            b->length = eb->len - emu.short_length;
            b->m.offset = b->index * EMU_OFFSET_STEP;
            return 0;
        }
        if (eb->state != B_IDLE)
            return -EINVAL; /* queued twice */
        emu.qbufs++;
        eb->state = B_QUEUED;
        eb->order = emu.order++;
        return 0;
    }
    if (req == VIDIOC_STREAMON || req == VIDIOC_STREAMOFF) {
        uint32_t i;
        if (*(int *)arg != (int)emu_type())
            return -EINVAL;
        if (emu.owner != fd)
            return -EBUSY;
        if (req == VIDIOC_STREAMON) {
            if (emu.nbuf == 0)
                return -EINVAL;
            if (!emu.streaming) {
                emu.streamons++;
                emu.streaming = 1;
                emu.period_ns = 1000000000u / emu.fps;
                emu.next_ns = emu.now_ns + emu.period_ns;
            }
            return 0;
        }
        emu.streamoffs++;
        emu.streaming = 0;
        for (i = 0; i < emu.nbuf; i++)
            emu.buf[i].state = B_IDLE;
        return 0;
    }
    return -ENOTTY;
}

static int emu_open(void *user, const char *path, int flags)
{
    int i, any = 0;
    (void)user;
    if (emu_eintr())
        return -EINTR;
    if (strcmp(path, "/dev/video0") != 0)
        return -ENOENT;
    if (emu.open_err)
        return -emu.open_err;
    if (!(flags & O_NONBLOCK) || (flags & O_ACCMODE) != O_RDWR)
        emu.violations++; /* the port promises non-blocking read/write */
    if (emu.unplugged)
        return -ENODEV;
    for (i = 0; i < EMU_MAX_FDS; i++)
        any |= emu.fd_open[i];
    if (any && emu.exclusive)
        return -EBUSY;
    for (i = 0; i < EMU_MAX_FDS; i++)
        if (!emu.fd_open[i]) {
            emu.fd_open[i] = 1;
            emu.opens++;
            return EMU_FD_BASE + i;
        }
    return -EMFILE;
}

static int emu_close(void *user, int fd)
{
    int i, r;
    (void)user;
    if (!emu_fd_ok(fd)) {
        emu.violations++;
        return -EBADF;
    }
    for (i = 0; i < EMU_MAX_MAPS; i++)
        if (emu.maps[i].addr && emu.maps[i].fd == fd)
            emu.violations++; /* closed with its buffers still mapped */
    emu.fd_open[fd - EMU_FD_BASE] = 0;
    emu.closes++;
    r = emu_injected(INJ_CLOSE); /* like Linux: reported, but the fd is gone */
    if (emu.owner == fd) { /* the kernel frees the queue of the last user */
        emu.streaming = 0;
        if (emu.live_maps == 0)
            emu_free_buffers();
        emu.owner = -1;
    }
    return r;
}

static int emu_mmap(void *user, size_t length, int prot, int flags, int fd, int64_t offset,
                    void **addr)
{
    uint32_t idx, k;
    void *p;
    int i, r;
    (void)user;
    if (!emu_fd_ok(fd))
        return -EBADF;
    if ((r = emu_injected(INJ_MMAP)) != 0)
        return r;
    if (emu.unplugged)
        return -ENODEV;
    if (offset < 0 || (uint64_t)offset % EMU_PLANE_STEP != 0 || !(flags & MAP_SHARED))
        return -EINVAL;
    idx = (uint32_t)((uint64_t)offset / EMU_OFFSET_STEP);
    k = (uint32_t)((uint64_t)offset % EMU_OFFSET_STEP / EMU_PLANE_STEP); /* plane */
    if (idx >= emu.nbuf || emu.owner != fd ||
        k >= (emu.mplane ? emu_nplanes(emu.cur.pixelformat) : 1))
        return -EINVAL;
    if (length > (k == 0 ? emu.buf[idx].len : emu.buf[idx].plen[k]))
        return -EINVAL;
    /* the real call */
    p = mmap(NULL, length, prot, flags, k == 0 ? emu.buf[idx].memfd : emu.buf[idx].pfd[k], 0);
    if (p == MAP_FAILED)
        return -errno;
    if (k > 0)
        emu.chroma_maps++;
    for (i = 0; i < EMU_MAX_MAPS; i++)
        if (!emu.maps[i].addr) {
            emu.maps[i].addr = p;
            emu.maps[i].len = length;
            emu.maps[i].fd = fd;
            emu.maps[i].buf = idx;
            emu.maps[i].plane = k;
            emu.live_maps++;
            *addr = p;
            return 0;
        }
    munmap(p, length);
    return -ENOMEM;
}

static int emu_munmap(void *user, void *addr, size_t length)
{
    int i;
    (void)user;
    for (i = 0; i < EMU_MAX_MAPS; i++)
        if (emu.maps[i].addr == addr) {
            if (emu.maps[i].len != length)
                emu.violations++;
            emu.maps[i].addr = NULL;
            emu.live_maps--;
            if (munmap(addr, length) != 0) /* the real call */
                return -errno;
            return emu_injected(INJ_MUNMAP); /* reported, though done */
        }
    emu.violations++; /* unmapping something it never mapped */
    return -EINVAL;
}

static int emu_has_done(void)
{
    uint32_t i;
    for (i = 0; i < emu.nbuf; i++)
        if (emu.buf[i].state == B_DONE)
            return 1;
    return 0;
}

static int emu_poll(void *user, int fd, short events, short *revents, int timeout_ms)
{
    (void)user;
    if (!emu_fd_ok(fd))
        return -EBADF;
    if (emu.poll_calls < 16)
        emu.poll_timeouts[emu.poll_calls] = timeout_ms;
    emu.poll_calls++;
    if (emu.poll_err)
        return -emu.poll_err;
    if (emu.poll_eintr > 0) {
        emu.poll_eintr--;
        emu.eintr_count++;
        if (timeout_ms > 0) /* half the wait went by, or all of it */
            emu.now_ns += (uint64_t)timeout_ms * 1000000u / (emu.poll_eintr_full ? 1 : 2);
        return -EINTR;
    }
    if (emu_eintr())
        return -EINTR;
    *revents = 0;
    if (emu.poll_nval) {
        *revents = POLLNVAL;
        return 1;
    }
    if (emu.unplugged || !emu.streaming || emu.pollerr_spurious) {
        *revents = (short)(POLLERR | (emu.unplugged ? POLLHUP | POLLPRI : 0));
        return 1;
    }
    emu_advance();
    if (!emu_has_done()) {
        uint64_t wake = emu_due();
        if (timeout_ms < 0) {
            emu.now_ns = wake;
        } else if (emu.now_ns + (uint64_t)timeout_ms * 1000000u < wake) {
            emu.now_ns += (uint64_t)timeout_ms * 1000000u;
            return 0;
        } else {
            emu.now_ns = wake;
        }
        emu_advance();
    }
    if (emu.unplugged) {
        *revents = POLLERR | POLLHUP | POLLPRI;
        return 1;
    }
    if (emu_has_done()) {
        *revents = (short)(events & (POLLIN | POLLRDNORM));
        return 1;
    }
    return 0;
}

static uint64_t emu_now(void *user)
{
    (void)user;
    return emu.now_ns;
}

static const vvs_v4l2_sys emu_sys = {
    emu_open, emu_close, emu_ioctl, emu_mmap, emu_munmap, emu_poll, emu_now,
};

/* ===================================================================== */
/* Helpers                                                                */
/* ===================================================================== */

static vvs_v4l2 cam, cam2;
static vvs_capture cap, cap2;
#ifdef VVS_WITH_TURBOJPEG
static uint8_t decode_mem[640 * 480];
#endif

static int setup(void **st)
{
    (void)st;
    emu_reset();
    memset(&cam, 0, sizeof cam);
    memset(&cam2, 0, sizeof cam2);
    cam.config.sys = &emu_sys;
    cam2.config.sys = &emu_sys;
    cap = vvs_v4l2_capture(&cam);
    cap2 = vvs_v4l2_capture(&cam2);
    return 0;
}

/* After every test: the port left nothing behind. */
static int teardown(void **st)
{
    (void)st;
    vvs_capture_close(&cap);
    vvs_capture_close(&cap2);
    assert_int_equal(emu.violations, 0);
    assert_int_equal(emu.live_maps, 0);
    assert_int_equal(emu.opens, emu.closes);
    emu_free_buffers();
    return 0;
}

/* Between the parts of one test: check and reset. */
static void again(void)
{
    teardown(NULL);
    setup(NULL);
}

static vvs_capture_format fmt(int32_t pf, int32_t w, int32_t h)
{
    vvs_capture_format f;
    memset(&f, 0, sizeof f);
    f.pixfmt = pf;
    f.width = w;
    f.height = h;
    return f;
}

/* Every pixel of the view is the emulator's pattern for frame seq. */
static void check_pixels(const vvs_frame *fr, uint32_t seq)
{
    int32_t x, y, ps = fr->image.pixel_stride ? fr->image.pixel_stride : 1;
    assert_int_equal(vvs_image_check(&fr->image, SIZE_MAX), VVS_OK);
    for (y = 0; y < fr->image.height; y++)
        for (x = 0; x < fr->image.width; x++) {
            uint8_t v = fr->image.data[(size_t)y * (size_t)fr->image.stride + (size_t)(x * ps)];
            if (v != pattern((uint32_t)x, (uint32_t)y, seq))
                fail_msg("pixel (%d,%d) of frame %u is %u, want %u", (int)x, (int)y,
                         (unsigned)seq, v, pattern((uint32_t)x, (uint32_t)y, seq));
        }
}

#ifdef VVS_WITH_TURBOJPEG
/* Decoded JPEG: mean absolute difference from the pattern of frame seq
 * below 2 grey levels (the next frame's pattern is 3 levels away). */
static void check_pixels_near(const vvs_frame *fr, uint32_t seq)
{
    int32_t x, y;
    uint64_t sum = 0;
    assert_int_equal(vvs_image_check(&fr->image, SIZE_MAX), VVS_OK);
    for (y = 0; y < fr->image.height; y++)
        for (x = 0; x < fr->image.width; x++) {
            int v = fr->image.data[(size_t)y * (size_t)fr->image.stride + (size_t)x];
            int d = v - pattern((uint32_t)x, (uint32_t)y, seq);
            d = d < 0 ? -d : d;
            sum += (uint64_t)(d > 128 ? 256 - d : d); /* wrap-around edges */
        }
    assert_true(sum < 2u * (uint64_t)fr->image.width * (uint64_t)fr->image.height);
}
#endif

static uint32_t emu_queued(void)
{
    uint32_t i, n = 0;
    for (i = 0; i < emu.nbuf; i++)
        n += emu.buf[i].state == B_QUEUED || emu.buf[i].state == B_DONE;
    return n;
}

static void open_start(int32_t pf, vvs_capture_format *got)
{
    vvs_capture_format want = fmt(pf, 0, 0);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, got), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
}

/* Make the emulator a multi-planar-only driver listing one format. */
static void emu_mplane(uint32_t fourcc)
{
    emu.mplane = 1;
    emu.caps = V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
    emu.formats[0] = fourcc;
    emu.nformats = 1;
    emu.cur.pixelformat = fourcc;
}

/* Which of the emulator's buffer mappings holds p: *plane, and p's offset
 * from the start of that mapping (-1 when none does). */
static int64_t emu_map_offset(const void *p, uint32_t *plane)
{
    int i;
    const uint8_t *q = (const uint8_t *)p;
    for (i = 0; i < EMU_MAX_MAPS; i++) {
        const uint8_t *a = (const uint8_t *)emu.maps[i].addr;
        if (a && q >= a && q < a + emu.maps[i].len) {
            *plane = emu.maps[i].plane;
            return (int64_t)(q - a);
        }
    }
    return -1;
}

/* ===================================================================== */
/* Tests                                                                  */
/* ===================================================================== */

static void test_grey_session(void **st)
{
    vvs_capture_format got;
    vvs_frame fr;
    uint32_t i;
    (void)st;
    open_start(VVS_PIXFMT_ANY, &got);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_GREY);
    assert_int_equal(got.width, 640);
    assert_int_equal(got.height, 480);
    assert_int_equal(got.stride, 640);
    assert_int_equal(got.pixel_stride, 1);
    assert_int_equal(got.buffers, VVS_V4L2_DEFAULT_BUFFERS);
    assert_int_equal(got.rate_num, 30);
    assert_int_equal(got.rate_den, 1);
    assert_int_equal(got.frame_bytes, 640 * 480);
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS);
    for (i = 0; i < 5; i++) {
        assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
        assert_int_equal(fr.sequence, i);
        assert_int_equal(fr.dropped, 0);
        assert_int_equal(fr.bytes_used, 640 * 480);
        /* the driver's capture time, through a struct timeval (microseconds) */
        assert_true(fr.timestamp_ns == (uint64_t)(i + 1) * (1000000000u / 30) / 1000u * 1000u);
        check_pixels(&fr, i);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(emu.streaming, 0);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(emu.reqbufs0, 1);
    assert_int_equal(emu.nbuf, 0);
}

/* Each readable format gives a correct luma view of the driver's memory. */
static void test_formats(void **st)
{
    static const struct { uint32_t fourcc; int32_t pf, ps; } cases[] = {
        {V4L2_PIX_FMT_GREY, VVS_PIXFMT_GREY, 1},
        {V4L2_PIX_FMT_YUYV, VVS_PIXFMT_YUYV, 2},
        {V4L2_PIX_FMT_NV12, VVS_PIXFMT_NV12, 1},
        {V4L2_PIX_FMT_YUV420, VVS_PIXFMT_YUV420, 1},
    };
    size_t k;
    (void)st;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        vvs_capture_format want = fmt(cases[k].pf, 300, 200), got;
        vvs_frame fr;
        setup(NULL);
        emu.formats[0] = cases[k].fourcc;
        emu.sizes[0][0] = 300;
        emu.sizes[0][1] = 200;
        emu.bpl_align = 64; /* padded rows */
        assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
        assert_int_equal(got.pixfmt, cases[k].pf);
        assert_int_equal(got.pixel_stride, cases[k].ps);
        assert_int_equal(got.stride, (int32_t)align_up(300u * (uint32_t)cases[k].ps, 64));
        assert_int_equal(vvs_capture_start(&cap), VVS_OK);
        assert_int_equal(vvs_capture_acquire(&cap, -1, &fr), VVS_OK);
        assert_int_equal(fr.image.width, 300);
        assert_int_equal(fr.image.height, 200);
        assert_int_equal(fr.image.pixel_stride, cases[k].ps);
        check_pixels(&fr, 0);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
        teardown(NULL);
    }
}

/* With no preference the port takes GREY, then NV12, YUV420, YUYV. */
static void test_preference_order(void **st)
{
    vvs_capture_format got;
    (void)st;
    emu.formats[0] = V4L2_PIX_FMT_YUYV;
    emu.formats[1] = V4L2_PIX_FMT_RGB24;
    emu.formats[2] = V4L2_PIX_FMT_NV12;
    emu.nformats = 3;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_NV12);
    assert_int_equal(emu.cur.pixelformat, V4L2_PIX_FMT_NV12);
}

/* The driver substitutes another format in S_FMT: the read-back decides. */
static void test_substituted_format(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_GREY, 640, 480), got;
    vvs_frame fr;
    (void)st;
    emu.formats[1] = V4L2_PIX_FMT_YUYV;
    emu.nformats = 2;
    emu.subst_from = V4L2_PIX_FMT_GREY;
    emu.subst_to = V4L2_PIX_FMT_YUYV;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_YUYV);
    assert_int_equal(got.pixel_stride, 2);
    assert_int_equal(got.stride, 1280);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_OK);
    check_pixels(&fr, 0);
}

/* A substitute the port cannot read moves negotiation to the next format. */
static void test_unreadable_substitute(void **st)
{
    vvs_capture_format got;
    (void)st;
    emu.formats[0] = V4L2_PIX_FMT_GREY;
    emu.formats[1] = V4L2_PIX_FMT_YUYV;
    emu.nformats = 2;
    emu.subst_from = V4L2_PIX_FMT_GREY;
    emu.subst_to = V4L2_PIX_FMT_RGB24;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_YUYV);
    /* asked for GREY only: nothing else is tried */
    again();
    emu.formats[0] = V4L2_PIX_FMT_GREY;
    emu.subst_from = V4L2_PIX_FMT_GREY;
    emu.subst_to = V4L2_PIX_FMT_RGB24;
    got = fmt(VVS_PIXFMT_GREY, 0, 0);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &got, &got), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
}

static void test_no_usable_format(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_NV12, 0, 0);
    (void)st;
    emu.formats[0] = V4L2_PIX_FMT_RGB24;
    emu.formats[1] = V4L2_PIX_FMT_MJPEG;
    emu.nformats = 2;
    /* MJPEG is skipped without decode memory */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
    /* a listed-but-not-asked format is not taken */
    emu.formats[0] = V4L2_PIX_FMT_GREY;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, NULL), VVS_ERR_UNSUPPORTED);
    /* MJPEG asked without a decoder or memory */
    want.pixfmt = VVS_PIXFMT_MJPEG;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, NULL), VVS_ERR_UNSUPPORTED);
    /* an interlaced-alternate stream cannot be one frame */
    emu.formats[0] = V4L2_PIX_FMT_GREY;
    emu.nformats = 1;
    emu.field = V4L2_FIELD_ALTERNATE;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
}

static void test_size_clamped(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 1000, 700), got;
    (void)st;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.width, 640);
    assert_int_equal(got.height, 480);
    vvs_capture_close(&cap);
    want = fmt(VVS_PIXFMT_ANY, 300, 250);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.width, 320);
    assert_int_equal(got.height, 240);
}

/* bytesperline or sizeimage too small for the size: the driver is wrong. */
static void test_bad_geometry(void **st)
{
    (void)st;
    emu.bad_bpl = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    assert_int_equal(emu.opens, emu.closes);
    emu.bad_bpl = 0;
    emu.bad_sizeimage = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    emu.bad_sizeimage = 0;
    emu.sizes[0][0] = emu.sizes[0][1] = 0; /* a zero size */
    emu.nsizes = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    emu.sizes[0][0] = 640;
    emu.sizes[0][1] = 480;
    emu.short_length = 4096; /* QUERYBUF: buffer shorter than sizeimage */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    assert_int_equal(emu.opens, emu.closes);
    assert_int_equal(emu.nbuf, 0);
}

static void test_buffer_counts(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 0, 0), got;
    (void)st;
    want.buffers = 8; /* driver clamps to 6 */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.buffers, 6);
    vvs_capture_close(&cap);
    want.buffers = 1; /* driver raises to its minimum of 2 */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.buffers, 2);
    vvs_capture_close(&cap);
    /* more than the table holds: refused before touching the device */
    want.buffers = VVS_V4L2_MAX_BUFFERS + 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_CAPACITY);
    assert_int_equal(emu.opens, 2);
    /* the driver insists on more than the table holds */
    want.buffers = 0;
    emu.min_bufs = emu.max_bufs = VVS_V4L2_MAX_BUFFERS + 2;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_CAPACITY);
    assert_int_equal(emu.nbuf, 0);
    assert_int_equal(emu.opens, emu.closes);
    /* no memory for any buffer */
    emu.min_bufs = 2;
    emu.max_bufs = 4;
    emu.zero_bufs = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_CAPACITY);
    assert_int_equal(emu.opens, emu.closes);
}

static void test_mmap_failure(void **st)
{
    (void)st;
    emu_inject_add(INJ_MMAP, 2, ENOMEM); /* second mmap fails */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_CAPACITY);
    assert_int_equal(emu.live_maps, 0); /* the first was unmapped */
    assert_int_equal(emu.reqbufs0, 1);  /* and the buffers freed */
    assert_int_equal(emu.opens, emu.closes);
}

static void test_capabilities(void **st)
{
    (void)st;
    emu.caps = V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    emu.caps = V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_READWRITE; /* no streaming I/O */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    emu.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE; /* no streaming I/O */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    /* device_caps is what counts when reported (node of a multi-node driver) */
    emu.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_META_CAPTURE;
    emu.device_caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    emu.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_OK);
    vvs_capture_close(&cap);
    emu.not_v4l2 = 1; /* QUERYCAP: ENOTTY */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
}

static void test_open_errors(void **st)
{
    static const vvs_v4l2_sys incomplete = {emu_open, emu_close, emu_ioctl, emu_mmap, emu_munmap,
                                            emu_poll, NULL};
    vvs_capture_format bad;
    (void)st;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video7", NULL, NULL), VVS_ERR_NOT_FOUND);
    emu.open_err = EACCES;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    emu.open_err = ENXIO; /* node without a device behind it */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_NOT_FOUND);
    emu.open_err = 0;
    emu_inject_add(VIDIOC_G_FMT, 1, EIO);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    emu_inject_add(VIDIOC_ENUM_FMT, 1, EIO);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    emu_inject_add(VIDIOC_REQBUFS, 1, EINVAL); /* no mmap streaming */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    emu_inject_add(VIDIOC_QUERYBUF, 2, EIO);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    assert_int_equal(emu.live_maps, 0);
    emu_inject_add(VIDIOC_G_FMT, 2, ENODEV); /* unplugged while negotiating */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_NODEV);
    assert_int_equal(emu.opens, emu.closes);
    /* arguments */
    bad = fmt(VVS_PIXFMT_ANY, -1, 0);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &bad, NULL), VVS_ERR_INVALID);
    bad = fmt(99, 0, 0);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &bad, NULL), VVS_ERR_INVALID);
    bad = fmt(VVS_PIXFMT_ANY, 0, 0);
    bad.rate_num = 30; /* without a denominator */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &bad, NULL), VVS_ERR_INVALID);
    cam.config.sys = &incomplete;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_INVALID);
    cam.config.sys = &emu_sys;
    assert_int_equal(vvs_v4l2_ops.open(NULL, "/dev/video0", NULL, NULL), VVS_ERR_INVALID);
    assert_int_equal(emu.opens, emu.closes);
}

/* A second user: exclusive nodes refuse the open, vb2 nodes refuse S_FMT
 * and REQBUFS to anyone but the queue's owner. */
static void test_second_opener_busy(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    assert_int_equal(vvs_capture_open(&cap2, "/dev/video0", NULL, NULL), VVS_ERR_BUSY);
    assert_int_equal(emu.opens, 2);
    assert_int_equal(emu.closes, 1); /* the loser closed its fd */
    emu.exclusive = 1;
    assert_int_equal(vvs_capture_open(&cap2, "/dev/video0", NULL, NULL), VVS_ERR_BUSY);
    /* the first user is undisturbed */
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_OK);
    check_pixels(&fr, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    /* and once it has closed, the second one gets the device */
    vvs_capture_close(&cap);
    assert_int_equal(vvs_capture_open(&cap2, "/dev/video0", NULL, NULL), VVS_OK);
}

/* Every call interrupted once by a signal: the session still works. */
static void test_eintr_everywhere(void **st)
{
    vvs_capture_format got;
    vvs_frame fr;
    uint32_t i;
    (void)st;
    emu.eintr_all = 1;
    open_start(VVS_PIXFMT_ANY, &got);
    for (i = 0; i < 3; i++) {
        assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
        assert_int_equal(fr.sequence, i);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_true(emu.eintr_count > 20);
}

/* poll interrupted: the wait goes on with the time that is left. */
static void test_poll_eintr_remaining(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(0, EV_STALL, 1000); /* first frame a second late */
    emu.poll_eintr = 1;
    assert_int_equal(vvs_capture_acquire(&cap, 200, &fr), VVS_ERR_TIMEOUT);
    assert_int_equal(emu.poll_calls, 2);
    assert_int_equal(emu.poll_timeouts[0], 200);
    assert_int_equal(emu.poll_timeouts[1], 100); /* half had passed */
    assert_true(emu.now_ns == 200000000u);
    /* the frame still comes */
    assert_int_equal(vvs_capture_acquire(&cap, -1, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 0);
}

static void test_again_and_timeout(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_AGAIN); /* not due yet */
    assert_int_equal(emu.poll_calls, 0);                                /* no wait at all */
    assert_int_equal(vvs_capture_acquire(&cap, 10, &fr), VVS_ERR_TIMEOUT);
    assert_true(emu.now_ns == 10000000u);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    /* a stall longer than the timeout */
    emu_script(1, EV_STALL, 500);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_TIMEOUT);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_AGAIN);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 1);
    check_pixels(&fr, 1);
}

/* Error-flagged and short buffers never reach the caller; they go back. */
static void test_flagged_and_short_dropped(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(1, EV_ERROR, 0);
    emu_script(2, EV_SHORT, 0);
    emu_script(4, EV_SHORT, 0);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 3);
    assert_int_equal(fr.dropped, 2);
    check_pixels(&fr, 3);
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS - 1); /* only ours is out */
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 5);
    assert_int_equal(fr.dropped, 1);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS);
}

/* Unplugged mid-stream: NODEV from then on, clean teardown. */
static void test_unplug_mid_stream(void **st)
{
    vvs_frame fr, held;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(2, EV_UNPLUG, 0);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &held), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NODEV);
    check_pixels(&held, 0); /* still mapped, still readable */
    assert_int_equal(vvs_capture_release(&cap, &held), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(emu.live_maps, 0);
    assert_int_equal(emu.opens, emu.closes);
    /* and the node is gone */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_NOT_FOUND);
}

/* Unplugged while the caller releases, or while the port waits in poll. */
static void test_unplug_at_release_and_poll(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    emu_inject_add(VIDIOC_QBUF, 1, ENODEV); /* the next QBUF */
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* during a wait: poll reports POLLERR|POLLHUP, DQBUF says ENODEV */
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(0, EV_UNPLUG, 0);
    assert_int_equal(vvs_capture_acquire(&cap, -1, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
}

static void test_stream_errors(void **st)
{
    vvs_frame fr;
    (void)st;
    /* the queue fails (vb2 q->error): DQBUF gives EIO */
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(VIDIOC_DQBUF, 1, EIO);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
    vvs_capture_close(&cap);
    /* POLLERR that DQBUF does not explain */
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu.pollerr_spurious = 1;
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
    vvs_capture_close(&cap);
    /* a driver returning a buffer that was never queued */
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu.dq_wrong_index = 2;
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
    vvs_capture_close(&cap);
    /* poll itself fails */
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu.poll_err = ENOMEM;
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
}

/* poll misbehaving: an invalid fd, a signal storm, a wait eaten by EINTR. */
static void test_poll_faults(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu.poll_nval = 1;
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
    emu.poll_nval = 0;
    emu.poll_eintr = 1000;
    assert_int_equal(vvs_capture_acquire(&cap, -1, &fr), VVS_ERR_IO);
    emu.poll_eintr = 1;
    emu.poll_eintr_full = 1;
    emu.poll_calls = 0;
    assert_int_equal(vvs_capture_acquire(&cap, 20, &fr), VVS_ERR_TIMEOUT);
    assert_int_equal(emu.poll_calls, 1); /* no second wait with no time left */
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
}

/* A dropped frame that cannot be re-queued (device gone meanwhile). */
static void test_drop_requeue_fails(void **st)
{
    vvs_frame fr;
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(0, EV_ERROR, 0);
    emu_inject_add(VIDIOC_QBUF, 1, ENODEV);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_ERR_NODEV);
}

/* Failures while tearing down: reported, and the fd is closed regardless. */
static void test_teardown_errors(void **st)
{
    (void)st;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(VIDIOC_STREAMOFF, 1, EIO);
    assert_int_equal(vvs_capture_stop(&cap), VVS_ERR_IO);
    assert_int_equal(cam.internal.state, 1); /* open, whatever the driver did */
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(VIDIOC_STREAMOFF, 1, ENODEV); /* gone by the time of stop */
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(INJ_MUNMAP, 2, EINVAL);
    assert_int_equal(vvs_capture_close(&cap), VVS_ERR_IO);
    assert_int_equal(emu.opens, emu.closes);
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(VIDIOC_REQBUFS, 1, EBUSY); /* freeing the buffers */
    assert_int_equal(vvs_capture_close(&cap), VVS_ERR_BUSY);
    assert_int_equal(emu.opens, emu.closes);
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(INJ_CLOSE, 1, EIO);
    assert_int_equal(vvs_capture_close(&cap), VVS_ERR_IO);
    assert_int_equal(cam.internal.state, 0);
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(INJ_CLOSE, 1, EINTR); /* not an error on Linux, never retried */
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(emu.opens, emu.closes);
}

static void test_streamon_failure(void **st)
{
    vvs_frame fr;
    (void)st;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_OK);
    emu_inject_add(VIDIOC_STREAMON, 1, EIO);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_IO);
    assert_int_equal(emu_queued(), 0); /* queued buffers taken back */
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_INVALID);
    emu_inject_add(VIDIOC_QBUF, 3, EINVAL); /* QBUF fails part way */
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_IO);
    assert_int_equal(emu_queued(), 0);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    check_pixels(&fr, 0);
}

static void test_all_buffers_held(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 0, 0);
    vvs_frame fr[3];
    (void)st;
    want.buffers = 3;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, NULL), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr[0]), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr[1]), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr[2]), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr[2]), VVS_ERR_BUSY);
    check_pixels(&fr[0], 0);
    check_pixels(&fr[1], 1);
    assert_int_equal(vvs_capture_release(&cap, &fr[1]), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr[1]), VVS_OK);
    assert_true(fr[1].sequence > 2);
    check_pixels(&fr[0], 0); /* an older held frame is untouched */
}

static void test_state_errors(void **st)
{
    vvs_frame fr, old;
    (void)st;
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK); /* closing closed: no-op */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_OK);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK); /* not streaming: no-op */
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_release(&cap, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_ERR_INVALID); /* twice */
    memset(&fr, 0, sizeof fr);
    fr.id = 200;
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_ERR_INVALID); /* never acquired */
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &old), VVS_OK);
    /* stop takes every buffer back; the held frame goes stale */
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &old), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &old), VVS_ERR_INVALID);
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(emu.streamons, 2);
    /* dispatch refuses an incomplete capture */
    cap2.ops = NULL;
    assert_int_equal(vvs_capture_start(&cap2), VVS_ERR_INVALID);
    cap2 = vvs_v4l2_capture(&cam2);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
}

static void test_frame_rate(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 0, 0), got;
    (void)st;
    want.rate_num = 15;
    want.rate_den = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.rate_num, 15);
    assert_int_equal(got.rate_den, 1);
    vvs_capture_close(&cap);
    want.rate_num = 30000; /* NTSC 29.97 -> the sensor's 30 */
    want.rate_den = 1001;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.rate_num, 30);
    vvs_capture_close(&cap);
    emu.fixed_rate = 1; /* no V4L2_CAP_TIMEPERFRAME: reported, not set */
    want.rate_num = 15;
    want.rate_den = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.rate_num, 30);
    vvs_capture_close(&cap);
    emu.no_parm = 1; /* the driver has no G_PARM: rate unknown */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.rate_num, 0);
    assert_int_equal(got.rate_den, 0);
    vvs_capture_close(&cap);
    emu.no_parm = 0;
    emu.fixed_rate = 0;
    emu_inject_add(VIDIOC_S_PARM, 1, EBUSY);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_BUSY);
    emu_inject_add(VIDIOC_G_PARM, 1, EIO);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_IO);
    emu_inject_add(VIDIOC_G_PARM, 2, EIO); /* the read-back after S_PARM */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_IO);
    assert_int_equal(emu.opens, emu.closes);
}

static void test_mjpeg(void **st)
{
#ifdef VVS_WITH_TURBOJPEG
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 320, 240), got;
    vvs_frame fr, fr2;
    (void)st;
    emu.formats[0] = V4L2_PIX_FMT_MJPEG;
    cam.config.decode_buf = decode_mem;
    cam.config.decode_len = sizeof decode_mem;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_MJPEG);
    assert_int_equal(got.stride, 320);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    emu_script(1, EV_BADJPEG, 0);
    emu_script(2, EV_JPEGSIZE, 0); /* a JPEG of another size */
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_ptr_equal(fr.image.data, decode_mem);
    check_pixels_near(&fr, 0); /* JPEG is lossy */
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS); /* device buffer back at once */
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr2), VVS_ERR_BUSY);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 3); /* the corrupt and the odd one were dropped */
    assert_int_equal(fr.dropped, 2);
    check_pixels_near(&fr, 3);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    vvs_capture_close(&cap);
    /* decode memory too small for the negotiated size */
    cam.config.decode_len = 320 * 240 - 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_CAPACITY);
    assert_int_equal(emu.opens, emu.closes);
#else
    (void)st;
    skip();
#endif
}

/* ---- multi-planar (emu_mplane) ---------------------------------------- */

/* A multi-planar-only node: the _MPLANE type everywhere, the preference
 * order over the plane layouts, single-planar when a node offers both. */
static void test_mplane_negotiation(void **st)
{
    vvs_capture_format want, got;
    vvs_frame fr;
    (void)st;
    emu_mplane(V4L2_PIX_FMT_YUYV);
    emu.formats[1] = V4L2_PIX_FMT_RGB24;
    emu.formats[2] = V4L2_PIX_FMT_NV12M;
    emu.nformats = 3;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, &got), VVS_OK);
    assert_int_equal(cam.internal.buf_type, V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE);
    assert_int_equal(emu.cur.pixelformat, V4L2_PIX_FMT_NV12M); /* NV12 before YUYV */
    assert_int_equal(cam.internal.num_planes, 2);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_NV12);
    assert_int_equal(got.width, 640);
    assert_int_equal(got.height, 480);
    assert_int_equal(got.stride, 640);
    assert_int_equal(got.pixel_stride, 1);
    assert_int_equal(got.frame_bytes, 640 * 480); /* plane 0: the Y plane */
    assert_int_equal(got.buffers, VVS_V4L2_DEFAULT_BUFFERS);
    assert_int_equal(got.rate_num, 30); /* G_PARM with the _MPLANE type */
    assert_int_equal(got.rate_den, 1);
    /* one mapping per buffer, plane 0's; the chroma planes are never mapped */
    assert_int_equal(emu.live_maps, VVS_V4L2_DEFAULT_BUFFERS);
    assert_int_equal(emu.chroma_maps, 0);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    check_pixels(&fr, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* the contiguous NV12 goes before NV12M */
    emu.formats[3] = V4L2_PIX_FMT_NV12;
    emu.nformats = 4;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, &got), VVS_OK);
    assert_int_equal(emu.cur.pixelformat, V4L2_PIX_FMT_NV12);
    assert_int_equal(cam.internal.num_planes, 1);
    assert_int_equal(got.frame_bytes, 640 * 480 * 3 / 2);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* asked for YUV420, only YUV420M listed: three planes, one mapped each */
    emu.formats[0] = V4L2_PIX_FMT_YUV420M;
    emu.nformats = 1;
    want = fmt(VVS_PIXFMT_YUV420, 320, 240);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(emu.cur.pixelformat, V4L2_PIX_FMT_YUV420M);
    assert_int_equal(cam.internal.num_planes, 3);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_YUV420);
    assert_int_equal(got.width, 320);
    assert_int_equal(got.frame_bytes, 320 * 240);
    assert_int_equal(emu.live_maps, VVS_V4L2_DEFAULT_BUFFERS);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    want.pixfmt = VVS_PIXFMT_GREY; /* not listed */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.chroma_maps, 0);
    /* a node offering both: single-planar (this emulator refuses _MPLANE) */
    again();
    emu.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
    open_start(VVS_PIXFMT_ANY, &got);
    assert_int_equal(cam.internal.buf_type, V4L2_BUF_TYPE_VIDEO_CAPTURE);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    check_pixels(&fr, 0);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* device_caps decide: the driver captures single-planar, this node does not */
    again();
    emu_mplane(V4L2_PIX_FMT_GREY);
    emu.caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
    emu.device_caps = V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, &got), VVS_OK);
    assert_int_equal(cam.internal.buf_type, V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_GREY);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* a single-planar node never takes the multi-plane fourccs */
    again();
    emu.formats[0] = V4L2_PIX_FMT_NV12M;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
}

/* Every readable format, one plane or several, with and without a header
 * in front of the image: the luma view is plane 0's memory at data_offset,
 * with the driver's bytesperline and the negotiated size. */
static void test_mplane_formats(void **st)
{
    static const struct { uint32_t fourcc; int32_t pf, ps; uint32_t planes; } cases[] = {
        {V4L2_PIX_FMT_GREY, VVS_PIXFMT_GREY, 1, 1},
        {V4L2_PIX_FMT_YUYV, VVS_PIXFMT_YUYV, 2, 1},
        {V4L2_PIX_FMT_NV12, VVS_PIXFMT_NV12, 1, 1},
        {V4L2_PIX_FMT_YUV420, VVS_PIXFMT_YUV420, 1, 1},
        {V4L2_PIX_FMT_NV12M, VVS_PIXFMT_NV12, 1, 2},
        {V4L2_PIX_FMT_YUV420M, VVS_PIXFMT_YUV420, 1, 3},
    };
    static const uint32_t offsets[] = {0, 256};
    size_t k, o;
    (void)st;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++)
        for (o = 0; o < sizeof offsets / sizeof offsets[0]; o++) {
            vvs_capture_format want = fmt(cases[k].pf, 300, 200), got;
            vvs_frame fr;
            uint32_t i, plane = 99;
            setup(NULL);
            emu_mplane(cases[k].fourcc);
            emu.sizes[0][0] = 300;
            emu.sizes[0][1] = 200;
            emu.bpl_align = 64; /* padded rows */
            emu.data_offset = offsets[o];
            assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
            assert_int_equal(emu.cur.pixelformat, cases[k].fourcc);
            assert_int_equal(cam.internal.num_planes, cases[k].planes);
            assert_int_equal(got.pixfmt, cases[k].pf);
            assert_int_equal(got.pixel_stride, cases[k].ps);
            assert_int_equal(got.stride, (int32_t)align_up(300u * (uint32_t)cases[k].ps, 64));
            assert_int_equal(got.frame_bytes, emu.cur.sizeimage);
            assert_int_equal(vvs_capture_start(&cap), VVS_OK);
            for (i = 0; i < 2; i++) {
                assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
                assert_int_equal(fr.sequence, i);
                assert_int_equal(fr.image.width, 300);
                assert_int_equal(fr.image.height, 200);
                assert_int_equal(fr.image.stride, got.stride);
                assert_int_equal(fr.image.pixel_stride, cases[k].ps);
                assert_int_equal(fr.bytes_used, emu.cur.sizeimage); /* without the header */
                assert_true(emu_map_offset(fr.image.data, &plane) == (int64_t)offsets[o]);
                assert_int_equal(plane, 0);
                check_pixels(&fr, i);
                assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
            }
            assert_int_equal(emu.live_maps, (int)emu.nbuf);
            assert_int_equal(emu.chroma_maps, 0);
            teardown(NULL);
        }
}

/* Frames the port must not deliver, re-queued and counted: flagged, plane 0
 * short, plane 0 overrunning its memory, data_offset beyond bytesused, and
 * bytesused that leaves data_offset out.  A short chroma plane does not
 * touch the Y view: that frame is delivered. */
static void test_mplane_dropped(void **st)
{
    vvs_frame fr;
    (void)st;
    emu_mplane(V4L2_PIX_FMT_NV12M);
    emu.data_offset = 128;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(1, EV_ERROR, 0);
    emu_script(2, EV_SHORT, 0);
    emu_script(3, EV_SHORT_CHROMA, 0);
    emu_script(4, EV_OVERRUN, 0);
    emu_script(5, EV_BADOFFSET, 0);
    emu_script(6, EV_NOOFFSET, 0);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 0);
    assert_int_equal(fr.dropped, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 3);
    assert_int_equal(fr.dropped, 2);
    check_pixels(&fr, 3);
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS - 1); /* only ours is out */
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 7);
    assert_int_equal(fr.dropped, 3);
    check_pixels(&fr, 7);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(emu_queued(), VVS_V4L2_DEFAULT_BUFFERS);
    /* a dropped frame that cannot go back: the device left meanwhile */
    emu_script(8, EV_ERROR, 0);
    emu_inject_add(VIDIOC_QBUF, 1, ENODEV);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
}

/* Unplugged mid-stream on a multi-planar node. */
static void test_mplane_unplug(void **st)
{
    vvs_frame fr, held;
    (void)st;
    emu_mplane(V4L2_PIX_FMT_NV12M);
    emu.data_offset = 64;
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(2, EV_UNPLUG, 0);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &held), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NODEV);
    check_pixels(&held, 0); /* still mapped, still readable */
    assert_int_equal(vvs_capture_release(&cap, &held), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    assert_int_equal(emu.live_maps, 0);
    assert_int_equal(emu.opens, emu.closes);
    /* unplugged while the port waits in poll */
    again();
    emu_mplane(V4L2_PIX_FMT_GREY);
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_script(0, EV_UNPLUG, 0);
    assert_int_equal(vvs_capture_acquire(&cap, -1, &fr), VVS_ERR_NODEV);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
}

/* A multi-planar driver whose numbers do not add up: refused at open with
 * VVS_ERR_IO, everything undone. */
static void test_mplane_bad_geometry(void **st)
{
    static const struct {
        uint32_t fourcc;
        int bad_bpl, bad_sizeimage, y_only, planes_delta, querybuf_delta;
        uint32_t short_len;
    } cases[] = {
        {V4L2_PIX_FMT_GREY, 1, 0, 0, 0, 0, 0},    /* bytesperline < width */
        {V4L2_PIX_FMT_GREY, 0, 1, 0, 0, 0, 0},    /* sizeimage 1 byte short */
        {V4L2_PIX_FMT_NV12M, 0, 1, 0, 0, 0, 0},   /* Y plane's sizeimage short */
        {V4L2_PIX_FMT_NV12, 0, 0, 1, 0, 0, 0},    /* contiguous NV12 sized as its Y */
        {V4L2_PIX_FMT_YUV420, 0, 0, 1, 0, 0, 0},  /* the same for I420 */
        {V4L2_PIX_FMT_GREY, 0, 0, 0, 1, 0, 0},    /* GREY in two planes */
        {V4L2_PIX_FMT_GREY, 0, 0, 0, -1, 0, 0},   /* no plane at all */
        {V4L2_PIX_FMT_NV12M, 0, 0, 0, -1, 0, 0},  /* NV12M in one plane */
        {V4L2_PIX_FMT_NV12M, 0, 0, 0, 7, 0, 0},   /* more than VIDEO_MAX_PLANES */
        {V4L2_PIX_FMT_NV12M, 0, 0, 0, 0, -1, 0},  /* QUERYBUF: buffers of 1 plane */
        {V4L2_PIX_FMT_GREY, 0, 0, 0, 0, 0, 4096}, /* QUERYBUF: plane 0 < sizeimage */
    };
    size_t k;
    (void)st;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        setup(NULL);
        emu_mplane(cases[k].fourcc);
        emu.bad_bpl = cases[k].bad_bpl;
        emu.bad_sizeimage = cases[k].bad_sizeimage;
        emu.y_only_sizeimage = cases[k].y_only;
        emu.planes_delta = cases[k].planes_delta;
        emu.querybuf_planes_delta = cases[k].querybuf_delta;
        emu.short_plane_len = cases[k].short_len;
        if (vvs_capture_open(&cap, "/dev/video0", NULL, NULL) != VVS_ERR_IO)
            fail_msg("case %u: a broken format was accepted", (unsigned)k);
        assert_int_equal(cam.internal.state, 0);
        assert_int_equal(emu.nbuf, 0);
        assert_int_equal(emu.opens, emu.closes);
        teardown(NULL);
    }
}

static void test_mplane_mjpeg(void **st)
{
#ifdef VVS_WITH_TURBOJPEG
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 320, 240), got;
    vvs_frame fr;
    (void)st;
    emu_mplane(V4L2_PIX_FMT_MJPEG);
    emu.data_offset = 512;
    cam.config.decode_buf = decode_mem;
    cam.config.decode_len = sizeof decode_mem;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.pixfmt, VVS_PIXFMT_MJPEG);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    emu_script(1, EV_BADJPEG, 0); /* corrupts the header area, not the JPEG */
    emu_script(2, EV_BADOFFSET, 0);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_ptr_equal(fr.image.data, decode_mem);
    check_pixels_near(&fr, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 1); /* the JPEG after the header is intact */
    check_pixels_near(&fr, 1);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 1000, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 3);
    assert_int_equal(fr.dropped, 1);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
#else
    (void)st;
    skip();
#endif
}

/* qemu-user answers V4L2 ioctls with ENOSYS where a kernel says ENOTTY:
 * not a capture device either way. */
static void test_enosys(void **st)
{
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 0, 0), got;
    vvs_frame fr;
    (void)st;
    emu.qemu_user = 1;
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
    emu.qemu_user = 0;
    emu_inject_add(VIDIOC_QUERYCAP, 1, ENOSYS);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    again();
    emu_inject_add(VIDIOC_QUERYCAP, 1, ENOTTY);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    again();
    emu_inject_add(VIDIOC_QUERYCAP, 1, EIO); /* a failing device is still I/O */
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_IO);
    /* later ioctls that do not exist: like ENOTTY (no mmap streaming, no formats) */
    again();
    emu_inject_add(VIDIOC_REQBUFS, 1, ENOSYS);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    again();
    emu_inject_add(VIDIOC_ENUM_FMT, 1, ENOSYS);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(emu.opens, emu.closes);
    /* no G_PARM / S_PARM behind ENOSYS: as with ENOTTY */
    again();
    want.rate_num = 15;
    want.rate_den = 1;
    emu_inject_add(VIDIOC_G_PARM, 1, ENOSYS);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.rate_num, 0);
    assert_int_equal(got.rate_den, 0);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    again();
    emu_inject_add(VIDIOC_S_PARM, 1, ENOSYS);
    assert_int_equal(vvs_capture_open(&cap, "/dev/video0", &want, &got), VVS_OK);
    assert_int_equal(got.rate_num, 30); /* what the device runs */
    assert_int_equal(got.rate_den, 1);
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    /* mid-stream ENOSYS is a broken queue, not "unsupported" */
    again();
    open_start(VVS_PIXFMT_ANY, NULL);
    emu_inject_add(VIDIOC_DQBUF, 1, ENOSYS);
    assert_int_equal(vvs_capture_acquire(&cap, 100, &fr), VVS_ERR_IO);
}

/* The real system-call table, on nodes that exist on every machine. */
static void test_real_syscalls(void **st)
{
    static vvs_v4l2 real;
    vvs_capture rc = vvs_v4l2_capture(&real);
    (void)st;
    memset(&real, 0, sizeof real);
    assert_int_equal(vvs_capture_open(&rc, "/dev/vvs-no-such-video", NULL, NULL),
                     VVS_ERR_NOT_FOUND);
    assert_int_equal(vvs_capture_open(&rc, "/dev/null", NULL, NULL), VVS_ERR_UNSUPPORTED);
    assert_int_equal(real.internal.state, 0);
    assert_true(vvs_v4l2_sys_real.now_ns(NULL) > 0);
}

/* Opt-in: VVS_TEST_VIDEO_DEVICE=/dev/videoN captures 10 frames. */
static void test_real_device(void **st)
{
    static vvs_v4l2 real;
    const char *dev = getenv("VVS_TEST_VIDEO_DEVICE");
    vvs_capture rc = vvs_v4l2_capture(&real);
    vvs_capture_format want = fmt(VVS_PIXFMT_ANY, 640, 480), got;
    vvs_frame fr;
    uint32_t last = 0;
    int i;
    vvs_err err;
    (void)st;
    if (!dev || !*dev)
        skip();
    memset(&real, 0, sizeof real);
#ifdef VVS_WITH_TURBOJPEG
    real.config.decode_buf = decode_mem;
    real.config.decode_len = sizeof decode_mem;
#endif
    err = vvs_capture_open(&rc, dev, &want, &got);
    if (err)
        fail_msg("open %s: %s", dev, vvs_strerror(err));
    print_message("%s: %s %dx%d stride %d, %u buffers, %u/%u fps\n", dev,
                  vvs_pixfmt_name(got.pixfmt), (int)got.width, (int)got.height, (int)got.stride,
                  (unsigned)got.buffers, (unsigned)got.rate_num, (unsigned)got.rate_den);
    assert_int_equal(vvs_capture_start(&rc), VVS_OK);
    for (i = 0; i < 10; i++) {
        err = vvs_capture_acquire(&rc, 2000, &fr);
        if (err)
            fail_msg("acquire: %s", vvs_strerror(err));
        assert_int_equal(vvs_image_check(&fr.image, SIZE_MAX), VVS_OK);
        if (i > 0)
            assert_true(fr.sequence > last);
        last = fr.sequence;
        assert_int_equal(vvs_capture_release(&rc, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_stop(&rc), VVS_OK);
    assert_int_equal(vvs_capture_close(&rc), VVS_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
        T(test_grey_session),
        T(test_formats),
        T(test_preference_order),
        T(test_substituted_format),
        T(test_unreadable_substitute),
        T(test_no_usable_format),
        T(test_size_clamped),
        T(test_bad_geometry),
        T(test_buffer_counts),
        T(test_mmap_failure),
        T(test_capabilities),
        T(test_open_errors),
        T(test_second_opener_busy),
        T(test_eintr_everywhere),
        T(test_poll_eintr_remaining),
        T(test_again_and_timeout),
        T(test_flagged_and_short_dropped),
        T(test_unplug_mid_stream),
        T(test_unplug_at_release_and_poll),
        T(test_stream_errors),
        T(test_poll_faults),
        T(test_drop_requeue_fails),
        T(test_teardown_errors),
        T(test_streamon_failure),
        T(test_all_buffers_held),
        T(test_state_errors),
        T(test_frame_rate),
        T(test_mjpeg),
        T(test_mplane_negotiation),
        T(test_mplane_formats),
        T(test_mplane_dropped),
        T(test_mplane_unplug),
        T(test_mplane_bad_geometry),
        T(test_mplane_mjpeg),
        T(test_enosys),
        T(test_real_syscalls),
        T(test_real_device),
#undef T
    };
    return cmocka_run_group_tests_name("v4l2", tests, NULL, NULL);
}
