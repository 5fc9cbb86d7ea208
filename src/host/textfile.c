/* textfile.c - slurp a file. */
#include "vvs/host/textfile.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

vvs_err vvs_textfile_read_stream(FILE *f, char **text, size_t *len, vvs_diag *d)
{
    char *buf = NULL;
    size_t cap = 0, n = 0;
    vvs_err rc = VVS_OK;

    *text = NULL;
    *len = 0;
    for (;;) {
        size_t got;
        if (n + 1 >= cap) {
            size_t ncap = cap ? cap * 2 : 65536;
            char *nb;
            if (cap >= VVS_TEXTFILE_MAX_BYTES + 2)
                break; /* n > VVS_TEXTFILE_MAX_BYTES: refused below */
            if (ncap > VVS_TEXTFILE_MAX_BYTES + 2)
                ncap = VVS_TEXTFILE_MAX_BYTES + 2;
            nb = realloc(buf, ncap);
            if (!nb) {
                vvs_diag_set(d, 0, "out of memory reading the file");
                rc = VVS_ERR_CAPACITY;
                break;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                vvs_diag_set(d, 0, "read error: %s", strerror(errno));
                rc = VVS_ERR_IO;
            }
            break;
        }
    }
    if (rc == VVS_OK && n > VVS_TEXTFILE_MAX_BYTES) {
        vvs_diag_set(d, 0, "file larger than %zu bytes", VVS_TEXTFILE_MAX_BYTES);
        rc = VVS_ERR_CAPACITY;
    }
    if (rc != VVS_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return VVS_OK;
}

vvs_err vvs_textfile_read(const char *path, char **text, size_t *len, vvs_diag *d)
{
    FILE *f;
    int is_stdin = strcmp(path, "-") == 0;
    vvs_err rc;

    *text = NULL;
    *len = 0;
    f = is_stdin ? stdin : fopen(path, "rb");
    if (!f) {
        vvs_diag_set(d, 0, "cannot open: %s", strerror(errno));
        return VVS_ERR_IO;
    }
    rc = vvs_textfile_read_stream(f, text, len, d);
    if (!is_stdin)
        fclose(f);
    return rc;
}
