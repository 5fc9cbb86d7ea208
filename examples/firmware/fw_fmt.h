/* fw_fmt.h - a line of text built without printf (newlib's printf family
 * would bring in its buffering and, through it, malloc). */
#ifndef VVS_FW_FMT_H
#define VVS_FW_FMT_H

#include <stddef.h>
#include <stdint.h>

#define FW_LINE_CAP 160

typedef struct fw_line {
    char buf[FW_LINE_CAP];
    size_t len;
} fw_line;

void fw_line_start(fw_line *l);
void fw_s(fw_line *l, const char *s);
void fw_i(fw_line *l, long v);
/* x in scientific notation with sig significant digits (1..17) */
void fw_e(fw_line *l, double x, int sig);
/* x in fixed notation with dec decimals (scientific beyond 4e9 units of
 * the last decimal) */
void fw_f(fw_line *l, double x, int dec);
/* Writes the line and a newline through fw_puts. */
void fw_line_end(fw_line *l);

#endif
