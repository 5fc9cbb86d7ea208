/* numparse.c - strict number tokens. */
#include "vvs/host/numparse.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NUM_TOK_MAX 128 /* longer numeric tokens are refused, not cut */

static int ieq(const char *a, size_t alen, const char *b)
{
    size_t i;
    if (alen != strlen(b))
        return 0;
    for (i = 0; i < alen; i++)
        if (tolower((unsigned char)a[i]) != b[i])
            return 0;
    return 1;
}

static int is_nonfinite_word(const char *t, size_t len)
{
    if (len > 0 && (t[0] == '+' || t[0] == '-')) {
        t++;
        len--;
    }
    if (len > 0 && t[0] == '.') { /* YAML: .inf .nan */
        t++;
        len--;
    }
    if (len >= 3 && ieq(t, 3, "nan"))
        return 1; /* nan, nan(...) */
    return ieq(t, len, "inf") || ieq(t, len, "infinity");
}

vvs_num_status vvs_num_parse_double(const char *tok, size_t len, double *out)
{
    char buf[NUM_TOK_MAX];
    char *end;
    size_t i;
    double v;
    if (len == 0)
        return VVS_NUM_MALFORMED;
    if (is_nonfinite_word(tok, len))
        return VVS_NUM_NONFINITE;
    if (len >= sizeof buf)
        return VVS_NUM_MALFORMED;
    for (i = 0; i < len; i++) {
        char c = tok[i];
        if (!((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E'))
            return VVS_NUM_MALFORMED;
    }
    memcpy(buf, tok, len);
    buf[len] = '\0';
    errno = 0;
    v = strtod(buf, &end);
    if (end != buf + len)
        return VVS_NUM_MALFORMED;
    if (!isfinite(v))
        return VVS_NUM_NONFINITE;
    *out = v;
    return VVS_NUM_OK;
}

vvs_num_status vvs_num_to_real(double v, vvs_real *out)
{
    if (!isfinite(v))
        return VVS_NUM_NONFINITE;
#if VVS_REAL_IS_FLOAT
    if (fabs(v) > (double)FLT_MAX)
        return VVS_NUM_NONFINITE;
#endif
    *out = (vvs_real)v;
    return VVS_NUM_OK;
}

vvs_num_status vvs_num_parse_real(const char *tok, size_t len, vvs_real *out)
{
    double v = 0.0;
    vvs_num_status st = vvs_num_parse_double(tok, len, &v);
    if (st != VVS_NUM_OK)
        return st;
    return vvs_num_to_real(v, out);
}

vvs_num_status vvs_num_parse_int(const char *tok, size_t len, long lo, long hi, long *out)
{
    size_t i = 0;
    long v = 0;
    int neg = 0;
    if (len > 0 && (tok[0] == '+' || tok[0] == '-')) {
        neg = tok[0] == '-';
        i = 1;
    }
    if (i == len)
        return VVS_NUM_MALFORMED;
    for (; i < len; i++) {
        int dgt;
        if (tok[i] < '0' || tok[i] > '9')
            return VVS_NUM_MALFORMED;
        dgt = tok[i] - '0';
        if (v > (LONG_MAX - dgt) / 10) /* would overflow: certainly out of range */
            return VVS_NUM_RANGE;
        v = v * 10 + dgt;
    }
    if (neg)
        v = -v;
    if (v < lo || v > hi)
        return VVS_NUM_RANGE;
    *out = v;
    return VVS_NUM_OK;
}
