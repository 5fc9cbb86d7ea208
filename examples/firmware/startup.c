/* startup.c - vector table and reset handler for Cortex-M (ARMv6-M and
 * ARMv7-M), no vendor code.
 *
 * Reset: enable the FPU (when the build uses one) before any floating-point
 * instruction, copy .data from its load address in flash, zero .bss, run
 * main and hand its status to fw_exit.  Faults print their name and exit
 * with a failure status so a test run never hangs on one.  The symbols
 * fw_* come from mps2.ld.
 */
#include <stdint.h>
#include "fw.h"

extern uint32_t fw_data_start[], fw_data_end[], fw_data_load[];
extern uint32_t fw_bss_start[], fw_bss_end[], fw_stack_top[];

int main(void);
void fw_reset(void) __attribute__((noreturn));
void fw_nmi(void);
void fw_hardfault(void);
void fw_memfault(void);
void fw_busfault(void);
void fw_usagefault(void);
void fw_unexpected(void);

typedef void (*fw_handler)(void);

/* The first 16 entries: initial stack pointer and the system exceptions.
 * No interrupt is enabled, so no device vectors follow. */
typedef struct fw_vector_table {
    uint32_t *initial_sp;
    fw_handler vec[15];
} fw_vector_table;

__attribute__((section(".vectors"), used)) static const fw_vector_table fw_vectors = {
    fw_stack_top,
    {
        fw_reset,      /*  1 reset */
        fw_nmi,        /*  2 NMI */
        fw_hardfault,  /*  3 HardFault */
        fw_memfault,   /*  4 MemManage (ARMv7-M) */
        fw_busfault,   /*  5 BusFault (ARMv7-M) */
        fw_usagefault, /*  6 UsageFault (ARMv7-M) */
        0, 0, 0, 0,    /*  7-10 reserved */
        fw_unexpected, /* 11 SVCall */
        fw_unexpected, /* 12 DebugMonitor */
        0,             /* 13 reserved */
        fw_unexpected, /* 14 PendSV */
        fw_unexpected, /* 15 SysTick */
    },
};

#define FW_CPACR (*(volatile uint32_t *)0xE000ED88u)

void fw_reset(void)
{
    uint32_t *src, *dst;
#if defined(__ARM_FP)
    /* CP10 and CP11 (the FPU): full access; takes effect after the barriers */
    FW_CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    for (src = fw_data_load, dst = fw_data_start; dst < fw_data_end;)
        *dst++ = *src++;
    for (dst = fw_bss_start; dst < fw_bss_end;)
        *dst++ = 0u;
    fw_exit((int32_t)main());
}

static void fault(const char *name)
{
    fw_puts("fault: ");
    fw_puts(name);
    fw_puts("\n");
    fw_exit(100);
}

void fw_nmi(void) { fault("NMI"); }
void fw_hardfault(void) { fault("HardFault"); }
void fw_memfault(void) { fault("MemManage"); }
void fw_busfault(void) { fault("BusFault"); }
void fw_usagefault(void) { fault("UsageFault"); }
void fw_unexpected(void) { fault("unexpected exception"); }
