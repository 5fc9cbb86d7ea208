/* fw.h - the little the example needs from its platform: text output, exit
 * with a status, and the stack high-water mark.  semihost.c implements it
 * on Cortex-M (ARM semihosting), host.c on a hosted C library. */
#ifndef VVS_FW_H
#define VVS_FW_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes a NUL-terminated string. */
void fw_puts(const char *s);

/* Ends the program with a status (0: success). */
void fw_exit(int32_t status) __attribute__((noreturn));

/* Fills the unused part of the stack with a pattern (call early in main). */
void fw_stack_paint(void);

/* Bytes of stack ever used since the start, 0 if the platform cannot tell. */
size_t fw_stack_used(void);

/* A name for the target ("cortex-m4 fpv4-sp-d16", ...). */
const char *fw_target_name(void);

#ifdef __cplusplus
}
#endif

#endif /* VVS_FW_H */
