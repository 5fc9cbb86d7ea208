/* test_file.c - the image-file capture port, on PGM (and JPEG) files the
 * test writes under $VVS_BUILDDIR/test_file/. */
#define _POSIX_C_SOURCE 200809L /* mkdir */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <setjmp.h>
#include <sys/stat.h>
#include <cmocka.h>

#include "vvs/capture_file.h"
#ifdef VVS_WITH_TURBOJPEG
#include <turbojpeg.h>
#endif

#define W 32
#define H 24

static char dir[512];
static uint8_t mem[2 * W * H + 16];
static vvs_file_cam cam;
static vvs_capture cap;

static uint8_t value(uint32_t x, uint32_t y, uint32_t i)
{
    return (uint8_t)(x * 7u + y * 3u + i * 11u);
}

static const char *path_of(const char *name)
{
    static char buf[32][600]; /* a few live at once */
    static int k;
    k = (k + 1) & 31;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

/* An 8-bit P5 of w x h with value(x, y, i). */
static void write_p5(const char *name, uint32_t w, uint32_t h, uint32_t i)
{
    FILE *f = fopen(path_of(name), "wb");
    uint32_t x, y;
    assert_non_null(f);
    fprintf(f, "P5\n# written by test_file\n%u %u\n255\n", (unsigned)w, (unsigned)h);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            fputc(value(x, y, i), f);
    fclose(f);
}

static void write_text(const char *name, const char *text)
{
    FILE *f = fopen(path_of(name), "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void write_p5_numbered(uint32_t i)
{
    char name[64];
    snprintf(name, sizeof name, "seq_%03u.pgm", (unsigned)i);
    write_p5(name, W, H, i);
}

static int group_setup(void **st)
{
    const char *b = getenv("VVS_BUILDDIR");
    uint32_t i;
    (void)st;
    snprintf(dir, sizeof dir, "%s/test_file", b && *b ? b : "build");
    mkdir(b && *b ? b : "build", 0777);
    mkdir(dir, 0777);
    for (i = 0; i < 5; i++)
        write_p5_numbered(i);
    return 0;
}

static int setup(void **st)
{
    (void)st;
    memset(&cam, 0, sizeof cam);
    cam.config.mem = mem;
    cam.config.mem_len = sizeof mem - 16;
    memset(mem + sizeof mem - 16, 0xA5, 16);
    cap = vvs_file_cam_capture(&cam);
    return 0;
}

static int teardown(void **st)
{
    size_t i;
    (void)st;
    assert_int_equal(vvs_capture_close(&cap), VVS_OK);
    for (i = sizeof mem - 16; i < sizeof mem; i++)
        assert_int_equal(mem[i], 0xA5); /* canary */
    return 0;
}

static void check_frame(const vvs_frame *fr, uint32_t i)
{
    int32_t x, y;
    assert_int_equal(vvs_image_check(&fr->image, SIZE_MAX), VVS_OK);
    assert_int_equal(fr->image.width, W);
    assert_int_equal(fr->image.height, H);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            assert_int_equal(fr->image.data[y * fr->image.stride + x],
                             value((uint32_t)x, (uint32_t)y, i));
}

static void open_start(const char *pattern, vvs_capture_format *got)
{
    assert_int_equal(vvs_capture_open(&cap, pattern, NULL, got), VVS_OK);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
}

static void test_pattern_sequence(void **st)
{
    vvs_capture_format got;
    vvs_frame fr;
    uint32_t i;
    (void)st;
    open_start(path_of("seq_%03d.pgm"), &got);
    assert_string_equal(cap.ops->name, "file");
    assert_int_equal(got.pixfmt, VVS_PIXFMT_GREY);
    assert_int_equal(got.width, W);
    assert_int_equal(got.height, H);
    assert_int_equal(got.stride, W);
    assert_int_equal(got.buffers, 2);
    assert_int_equal(got.rate_num, 30);
    for (i = 0; i < 5; i++) {
        assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
        assert_int_equal(fr.sequence, i);
        assert_int_equal(fr.dropped, 0);
        assert_true(fr.timestamp_ns == (uint64_t)i * 1000000000u / 30u);
        check_frame(&fr, i);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NOT_FOUND); /* the end */
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NOT_FOUND);
    vvs_capture_close(&cap);
    /* starting at another number, a %u conversion */
    cam.config.first = 3;
    open_start(path_of("seq_%03u.pgm"), NULL);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    check_frame(&fr, 3);
}

static void test_loop_and_rate(void **st)
{
    vvs_capture_format want, got;
    vvs_frame fr;
    uint32_t i;
    (void)st;
    memset(&want, 0, sizeof want);
    want.rate_num = 10;
    want.rate_den = 1;
    want.buffers = 1;
    cam.config.loop = 1;
    cam.config.first = 2;
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), &want, &got), VVS_OK);
    assert_int_equal(got.buffers, 1);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    for (i = 0; i < 7; i++) {
        assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
        assert_int_equal(fr.sequence, i);
        assert_true(fr.timestamp_ns == (uint64_t)i * 100000000u);
        check_frame(&fr, 2 + i % 3); /* files 2, 3, 4, 2, 3, 4, 2 */
        assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_BUSY); /* one buffer */
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
}

static void test_pgm_variants(void **st)
{
    static const char *const names[] = {"v_plain", "v_16", "v_10bit", "v_scaled", "v_noeol"};
    const char *paths[5];
    vvs_frame fr;
    FILE *f;
    uint32_t k, x, y;
    (void)st;
    /* plain P2 with comments everywhere */
    f = fopen(path_of("v_plain"), "wb");
    assert_non_null(f);
    fprintf(f, "P2 # plain\n%d # w\n%d\n# max\n255\n", W, H);
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++)
            fprintf(f, "%u ", (unsigned)value(x, y, 0));
        fputc('\n', f);
    }
    fclose(f);
    /* 16-bit P5, maxval 65535: the high byte */
    f = fopen(path_of("v_16"), "wb");
    assert_non_null(f);
    fprintf(f, "P5 %d %d 65535\n", W, H);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            fputc(value(x, y, 0), f);
            fputc(0x80, f);
        }
    fclose(f);
    /* 10-bit P5 (maxval 1023), scaled */
    f = fopen(path_of("v_10bit"), "wb");
    assert_non_null(f);
    fprintf(f, "P5\n%d %d\n1023\n", W, H);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            uint32_t v = ((uint32_t)value(x, y, 0) * 1023u + 127u) / 255u;
            fputc((int)(v >> 8), f);
            fputc((int)(v & 0xffu), f);
        }
    fclose(f);
    /* 8-bit P5 with maxval 127, scaled */
    f = fopen(path_of("v_scaled"), "wb");
    assert_non_null(f);
    fprintf(f, "P5\n%d %d\n127\n", W, H);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            fputc((value(x, y, 0) * 127 + 127) / 255, f);
    fclose(f);
    /* P2 whose last sample ends the file */
    f = fopen(path_of("v_noeol"), "wb");
    assert_non_null(f);
    fprintf(f, "P2\n%d %d\n255\n", W, H);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            fprintf(f, y == H - 1 && x == W - 1 ? "%u" : "%u\n", (unsigned)value(x, y, 0));
    fclose(f);

    for (k = 0; k < 5; k++)
        paths[k] = path_of(names[k]);
    for (k = 0; k < 5; k++) {
        int32_t w, h;
        vvs_image_mut out = {mem, W, H, W};
        char msg[64];
        snprintf(msg, sizeof msg, "%s", names[k]);
        assert_int_equal(vvs_file_read_grey(path_of(names[k]), NULL, 0, &out, &w, &h), VVS_OK);
        assert_int_equal(w, W);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                int d = (int)mem[y * W + x] - (int)value(x, y, 0);
                if (d < -1 || d > 1) /* scaling rounds */
                    fail_msg("%s: pixel (%u,%u) off by %d", msg, (unsigned)x, (unsigned)y, d);
            }
    }
    /* the same files as an explicit list */
    cam.config.paths = paths;
    cam.config.npaths = 5;
    open_start(NULL, NULL);
    for (k = 0; k < 5; k++) {
        assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
        assert_int_equal(fr.sequence, k);
        assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    }
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NOT_FOUND);
}

/* Missing, malformed, truncated and odd-sized files in a list are skipped. */
static void test_bad_files_skipped(void **st)
{
    const char *paths[8];
    vvs_frame fr;
    char trunc[64];
    (void)st;
    write_p5("b_small.pgm", W / 2, H, 0);
    write_text("b_text.pgm", "hello\n");
    snprintf(trunc, sizeof trunc, "P5\n%d %d\n255\nabc", W, H);
    write_text("b_trunc.pgm", trunc);
    write_text("b_bigval.pgm", "P2\n1 1\n10\n11\n");
    paths[0] = path_of("seq_000.pgm");
    paths[1] = path_of("b_missing.pgm");
    paths[2] = path_of("b_small.pgm");
    paths[3] = path_of("b_text.pgm");
    paths[4] = path_of("b_trunc.pgm");
    paths[5] = path_of("seq_001.pgm");
    paths[6] = path_of("b_bigval.pgm");
    paths[7] = path_of("seq_002.pgm");
    cam.config.paths = paths;
    cam.config.npaths = 8;
    open_start(NULL, NULL);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    check_frame(&fr, 0);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    assert_int_equal(fr.sequence, 5);
    assert_int_equal(fr.dropped, 4);
    check_frame(&fr, 1);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    assert_int_equal(fr.dropped, 1);
    check_frame(&fr, 2);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NOT_FOUND);
    vvs_capture_close(&cap);
    /* looping over files none of which decodes: a parse error, not a spin */
    paths[0] = path_of("b_trunc.pgm");
    cam.config.npaths = 1;
    cam.config.loop = 1;
    open_start(NULL, NULL);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_PARSE);
}

static void test_open_errors(void **st)
{
    static char longpat[VVS_FILE_MAX_PATH + 8];
    vvs_capture_format want;
    int32_t w, h;
    (void)st;
    memset(&want, 0, sizeof want);
    assert_int_equal(vvs_capture_open(&cap, path_of("none_%d.pgm"), NULL, NULL),
                     VVS_ERR_NOT_FOUND);
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%d_%d.pgm"), NULL, NULL),
                     VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%s.pgm"), NULL, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%"), NULL, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_open(&cap, NULL, NULL, NULL), VVS_ERR_INVALID);
    memset(longpat, 'a', sizeof longpat - 1);
    assert_int_equal(vvs_capture_open(&cap, longpat, NULL, NULL), VVS_ERR_CAPACITY);
    want.width = W + 1;
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), &want, NULL),
                     VVS_ERR_UNSUPPORTED);
    want.width = W;
    want.pixfmt = VVS_PIXFMT_YUYV;
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), &want, NULL),
                     VVS_ERR_UNSUPPORTED);
    want.pixfmt = VVS_PIXFMT_GREY;
    want.buffers = VVS_FILE_MAX_BUFFERS + 1;
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), &want, NULL),
                     VVS_ERR_CAPACITY);
    want.buffers = 3; /* 3 frames do not fit in mem */
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), &want, NULL),
                     VVS_ERR_CAPACITY);
    want.buffers = 0;
    want.rate_num = 5; /* without a denominator */
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), &want, NULL),
                     VVS_ERR_INVALID);
    cam.config.mem = NULL;
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), NULL, NULL),
                     VVS_ERR_INVALID);
    cam.config.mem = mem;
    write_text("e_text.pgm", "not an image\n");
    write_text("e_empty.pgm", "");
    write_text("e_header.pgm", "P5\n12 x\n255\n");
    write_text("e_zero.pgm", "P5\n0 4\n255\n");
    write_text("e_huge.pgm", "P5\n99999 4\n255\n");
    assert_int_equal(vvs_capture_open(&cap, path_of("e_text.pgm"), NULL, NULL),
                     VVS_ERR_UNSUPPORTED);
    assert_int_equal(vvs_capture_open(&cap, path_of("e_empty.pgm"), NULL, NULL), VVS_ERR_PARSE);
    assert_int_equal(vvs_capture_open(&cap, path_of("e_header.pgm"), NULL, NULL), VVS_ERR_PARSE);
    assert_int_equal(vvs_capture_open(&cap, path_of("e_zero.pgm"), NULL, NULL), VVS_ERR_PARSE);
    assert_int_equal(vvs_capture_open(&cap, path_of("e_huge.pgm"), NULL, NULL), VVS_ERR_PARSE);
    /* samples: above maxval (8 and 16 bits), truncated 16-bit, P2 junk */
    {
        static const struct { const char *text; size_t len; } bad[] = {
            {"P5\n2 1\n100\n\xC8\x00", 13},
            {"P5\n2 1\n1000\n\xFF\xFF\x00\x00", 16},
            {"P5\n2 1\n1000\n\x00", 13},
            {"P2\n2 1\n255\n1 x\n", 15},
        };
        uint8_t px[2];
        vvs_image_mut out = {px, 2, 1, 2};
        size_t k;
        for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            FILE *f = fopen(path_of("e_samples.pgm"), "wb");
            assert_non_null(f);
            assert_int_equal(fwrite(bad[k].text, 1, bad[k].len, f), bad[k].len);
            fclose(f);
            assert_int_equal(vvs_file_read_grey(path_of("e_samples.pgm"), NULL, 0, &out, &w, &h),
                             VVS_ERR_PARSE);
        }
        out.width = 3; /* the caller's image of another size */
        assert_int_equal(vvs_file_read_grey(path_of("seq_000.pgm"), NULL, 0, &out, &w, &h),
                         VVS_ERR_CAPACITY);
    }
    /* a directory opens but cannot be read */
    assert_int_equal(vvs_file_read_grey(dir, NULL, 0, NULL, &w, &h), VVS_ERR_IO);
    assert_int_equal(vvs_file_read_grey(NULL, NULL, 0, NULL, &w, &h), VVS_ERR_INVALID);
    assert_int_equal(cam.internal.state, 0);
    assert_int_equal(vvs_file_cam_ops.open(NULL, "x", NULL, NULL), VVS_ERR_INVALID);
}

static void test_names(void **st)
{
    vvs_frame fr;
    (void)st;
    write_p5("pct%_7.pgm", W, H, 7);
    write_p5("sp  7.pgm", W, H, 7);
    write_p5("single.pgm", W, H, 9);
    cam.config.first = 7;
    open_start(path_of("pct%%_%d.pgm"), NULL); /* %% is a literal % */
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    check_frame(&fr, 7);
    vvs_capture_close(&cap);
    open_start(path_of("sp%3d.pgm"), NULL); /* space padded */
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    check_frame(&fr, 7);
    vvs_capture_close(&cap);
    open_start(path_of("single.pgm"), NULL); /* one file, no number */
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    check_frame(&fr, 9);
    assert_int_equal(vvs_capture_release(&cap, &fr), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_ERR_NOT_FOUND);
}

static void test_states(void **st)
{
    vvs_frame a, b, c;
    (void)st;
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &a), VVS_ERR_INVALID);
    open_start(path_of("seq_%03d.pgm"), NULL);
    assert_int_equal(vvs_capture_open(&cap, path_of("seq_%03d.pgm"), NULL, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_start(&cap), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &a), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &b), VVS_OK);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &c), VVS_ERR_BUSY);
    check_frame(&a, 0);
    check_frame(&b, 1);
    assert_int_equal(vvs_capture_release(&cap, &a), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &a), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_acquire(&cap, 0, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_release(&cap, NULL), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_stop(&cap), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &b), VVS_ERR_INVALID);
    assert_int_equal(vvs_capture_start(&cap), VVS_OK);
    assert_int_equal(vvs_capture_release(&cap, &b), VVS_ERR_INVALID); /* stale */
    assert_int_equal(vvs_capture_acquire(&cap, 0, &c), VVS_OK);
    check_frame(&c, 2); /* the sequence goes on after a restart */
}

static void test_jpeg(void **st)
{
#ifdef VVS_WITH_TURBOJPEG
    static uint8_t grey[W * H], jpeg_file[W * H + 4096];
    unsigned char *out = jpeg_file;
    unsigned long size = sizeof jpeg_file;
    tjhandle tj = tjInitCompress();
    uint32_t x, y;
    vvs_frame fr;
    FILE *f;
    uint64_t sum = 0;
    (void)st;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            grey[y * W + x] = (uint8_t)(4 * x + 2 * y);
    assert_int_equal(tjCompress2(tj, grey, W, 0, H, TJPF_GRAY, &out, &size, TJSAMP_GRAY, 95,
                                 TJFLAG_NOREALLOC), 0);
    tjDestroy(tj);
    f = fopen(path_of("j_0.jpg"), "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(jpeg_file, 1, size, f), size);
    fclose(f);
    /* no file buffer: JPEG is not read */
    assert_int_equal(vvs_capture_open(&cap, path_of("j_%d.jpg"), NULL, NULL), VVS_ERR_UNSUPPORTED);
    cam.config.file_buf = jpeg_file;
    cam.config.file_buf_len = size - 1;
    assert_int_equal(vvs_capture_open(&cap, path_of("j_%d.jpg"), NULL, NULL), VVS_ERR_CAPACITY);
    cam.config.file_buf_len = sizeof jpeg_file;
    open_start(path_of("j_%d.jpg"), NULL);
    assert_int_equal(vvs_capture_acquire(&cap, 0, &fr), VVS_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            int d = (int)fr.image.data[y * W + x] - (int)(4 * x + 2 * y);
            sum += (uint64_t)(d < 0 ? -d : d);
        }
    assert_true(sum < 2u * W * H); /* lossy, but close */
#else
    uint8_t jpeg_head[3] = {0xFF, 0xD8, 0xFF};
    FILE *f = fopen(path_of("j_0.jpg"), "wb");
    (void)st;
    assert_non_null(f);
    fwrite(jpeg_head, 1, 3, f);
    fclose(f);
    assert_int_equal(vvs_capture_open(&cap, path_of("j_%d.jpg"), NULL, NULL), VVS_ERR_UNSUPPORTED);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
        T(test_pattern_sequence),
        T(test_loop_and_rate),
        T(test_pgm_variants),
        T(test_bad_files_skipped),
        T(test_open_errors),
        T(test_names),
        T(test_states),
        T(test_jpeg),
#undef T
    };
    return cmocka_run_group_tests_name("file", tests, group_setup, NULL);
}
