/* mps2.ld - memory map of the MPS2 AN386 (Cortex-M4) and AN500 (Cortex-M7)
 * FPGA images as QEMU models them: ZBT SSRAM1 at 0x00000000 holds code and
 * constants ("flash"; 4 MiB in QEMU, 1 MiB used here), ZBT SSRAM2/3 at
 * 0x20000000 the data and the stack (4 MiB in QEMU, 256 KiB used here, like
 * a mid-size microcontroller).  .data is loaded in flash and copied to RAM by
 * the reset handler; .bss is zeroed there.  No heap: nothing is placed
 * between .bss and the stack, and there is no _sbrk.
 */
ENTRY(fw_reset)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 1M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
}

/* bytes reserved for the main stack (checked against RAM by the linker) */
FW_STACK_SIZE = DEFINED(FW_STACK_SIZE) ? FW_STACK_SIZE : 16K;

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    /* exception unwinding tables (only referenced by libgcc helpers) */
    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .data : ALIGN(8)
    {
        fw_data_start = .;
        *(.data .data.*)
        . = ALIGN(8);
        fw_data_end = .;
    } > RAM AT > FLASH
    fw_data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(8)
    {
        fw_bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(8);
        fw_bss_end = .;
    } > RAM

    /* the main stack: the rest of RAM down to here is never used */
    .stack (NOLOAD) : ALIGN(8)
    {
        fw_stack_limit = .;
        . += FW_STACK_SIZE;
        . = ALIGN(8);
        fw_stack_top = .;
    } > RAM
}
