/* semihost.c - fw.h on Cortex-M through ARM semihosting (bkpt 0xab):
 * SYS_WRITE0 for text, SYS_EXIT_EXTENDED for the exit status (QEMU's
 * -semihosting-config enable=on,target=native; a debugger's semihosting
 * works the same).  Without a semihosting host, bkpt faults: this is a
 * test harness, not production I/O. */
#include <stdint.h>
#include "fw.h"

#define SYS_WRITE0 0x04
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

#ifndef FW_TARGET
#define FW_TARGET "cortex-m"
#endif

extern uint32_t fw_stack_limit[], fw_stack_top[];

#define STACK_PATTERN 0x5AC3A55Cu

static int32_t semihost(int32_t op, const void *arg)
{
    register int32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void fw_puts(const char *s) { (void)semihost(SYS_WRITE0, s); }

void fw_exit(int32_t status)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)status;
    (void)semihost(SYS_EXIT_EXTENDED, block);
    for (;;)
        __asm volatile("wfi");
}

static uint32_t *current_sp(void)
{
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

void fw_stack_paint(void)
{
    /* from the bottom of the stack to 64 bytes below the current frame */
    volatile uint32_t *p = fw_stack_limit, *end = current_sp() - 16;
    while (p < end)
        *p++ = STACK_PATTERN;
}

size_t fw_stack_used(void)
{
    /* the whole region, every time, with no early exit: the cost of the
     * measurement does not depend on the result (bench.c counts
     * instructions) */
    const volatile uint32_t *p = fw_stack_top;
    const volatile uint32_t *low = fw_stack_top;
    while (p > fw_stack_limit) {
        p--;
        low = *p != STACK_PATTERN ? p : low;
    }
    return (size_t)((const volatile char *)fw_stack_top - (const volatile char *)low);
}

const char *fw_target_name(void) { return FW_TARGET; }
