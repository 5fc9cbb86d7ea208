/* diag.c - filling a diagnostic. */
#include "vvs/host/diag.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void vvs_diag_clear(vvs_diag *d)
{
    if (d) {
        d->line = 0;
        d->msg[0] = '\0';
    }
}

void vvs_diag_set(vvs_diag *d, int32_t line, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (!d)
        return;
    d->line = line;
    va_start(ap, fmt);
    n = vsnprintf(d->msg, sizeof d->msg, fmt, ap);
    va_end(ap);
    if (n < 0) {
        d->msg[0] = '\0';
    } else if ((size_t)n >= sizeof d->msg) {
        /* Mark the cut rather than truncate silently. */
        memcpy(d->msg + sizeof d->msg - 4, "...", 4);
    }
}
