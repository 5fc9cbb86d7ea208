/* host.c - fw.h on a hosted C library, to run the firmware example and the
 * benchmark on the build machine. */
#include <stdio.h>
#include <stdlib.h>
#include "fw.h"

void fw_puts(const char *s) { fputs(s, stdout); }

void fw_exit(int32_t status)
{
    fflush(stdout);
    exit(status == 0 ? 0 : (status > 0 && status < 100 ? (int)status : 99));
}

void fw_stack_paint(void) {}

size_t fw_stack_used(void) { return 0; }

const char *fw_target_name(void) { return "host"; }
