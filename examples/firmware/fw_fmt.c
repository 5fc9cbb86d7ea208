/* fw_fmt.c - number formatting for the firmware example (not correctly
 * rounded in the last digit: it is for reading, the checks compare
 * numbers). */
#include "fw_fmt.h"
#include "fw.h"

void fw_line_start(fw_line *l)
{
    l->len = 0;
    l->buf[0] = '\0';
}

static void put(fw_line *l, char c)
{
    if (l->len + 1 < FW_LINE_CAP) {
        l->buf[l->len++] = c;
        l->buf[l->len] = '\0';
    }
}

void fw_s(fw_line *l, const char *s)
{
    while (*s)
        put(l, *s++);
}

static void put_uint(fw_line *l, unsigned long v, int min_digits)
{
    char d[24];
    int n = 0;
    do {
        d[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v && n < 24);
    while (n < min_digits && n < 24)
        d[n++] = '0';
    while (n)
        put(l, d[--n]);
}

void fw_i(fw_line *l, long v)
{
    if (v < 0) {
        put(l, '-');
        put_uint(l, 0ul - (unsigned long)v, 1);
    } else {
        put_uint(l, (unsigned long)v, 1);
    }
}

static int special(fw_line *l, double x)
{
    if (x != x) {
        fw_s(l, "nan");
        return 1;
    }
    if (x > 1.7976931348623157e308 || x < -1.7976931348623157e308) {
        fw_s(l, x > 0.0 ? "inf" : "-inf");
        return 1;
    }
    return 0;
}

void fw_e(fw_line *l, double x, int sig)
{
    int ex = 0, i;
    double scale;
    if (special(l, x))
        return;
    if (sig < 1)
        sig = 1;
    if (sig > 17)
        sig = 17;
    if (x < 0.0) {
        put(l, '-');
        x = -x;
    }
    if (x != 0.0) {
        while (x >= 10.0) {
            x /= 10.0;
            ex++;
        }
        while (x < 1.0) {
            x *= 10.0;
            ex--;
        }
    }
    /* round to sig digits */
    scale = 0.5;
    for (i = 1; i < sig; i++)
        scale /= 10.0;
    x += scale;
    if (x >= 10.0) {
        x /= 10.0;
        ex++;
    }
    for (i = 0; i < sig; i++) {
        int d = (int)x;
        if (d > 9)
            d = 9;
        put(l, (char)('0' + d));
        if (i == 0 && sig > 1)
            put(l, '.');
        x = (x - (double)d) * 10.0;
    }
    put(l, 'e');
    if (ex < 0) {
        put(l, '-');
        ex = -ex;
    } else {
        put(l, '+');
    }
    put_uint(l, (unsigned long)ex, 2);
}

void fw_f(fw_line *l, double x, int dec)
{
    double scale = 1.0;
    unsigned long ip, fp;
    int i;
    if (special(l, x))
        return;
    if (x < 0.0) {
        put(l, '-');
        x = -x;
    }
    for (i = 0; i < dec; i++)
        scale *= 10.0;
    if (x * scale >= 4e9) { /* beyond 32-bit unsigned long */
        fw_e(l, x, 10);
        return;
    }
    x = x * scale + 0.5;
    ip = (unsigned long)(x / scale);
    fp = (unsigned long)(x - (double)ip * scale);
    put_uint(l, ip, 1);
    if (dec > 0) {
        put(l, '.');
        put_uint(l, fp, dec);
    }
}

void fw_line_end(fw_line *l)
{
    put(l, '\n');
    fw_puts(l->buf);
    fw_line_start(l);
}
