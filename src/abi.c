/* abi.c - the precision symbol that vvs/types.h makes every program
 * reference: a program built for the other precision does not link.
 *
 * On ELF with a GNU-compatible compiler the symbol is absolute (.set): it
 * names no storage, so the check costs no flash and no RAM.  Elsewhere it
 * is a byte of constant data. */
#define VVS__ABI_DEFINE /* this file defines the symbol, it need not refer to it */
#include "vvs/types.h"

#if defined(__GNUC__) && defined(__ELF__)
__asm__(".globl " VVS_ABI_SYMBOL "\n\t.set " VVS_ABI_SYMBOL ", 1");
#elif defined(VVS_USE_FLOAT)
extern const uint8_t vvs_abi_float_v1;
const uint8_t vvs_abi_float_v1 = 1;
#else
extern const uint8_t vvs_abi_double_v1;
const uint8_t vvs_abi_double_v1 = 1;
#endif
