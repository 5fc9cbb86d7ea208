/* abi.c - the precision symbol that vvs/types.h makes every program
 * reference: a program built for the other precision does not link. */
#define VVS__ABI_DEFINE /* this file defines the symbol, it need not refer to it */
#include "vvs/types.h"

#ifdef VVS_USE_FLOAT
extern const uint8_t vvs_abi_float_v1;
const uint8_t vvs_abi_float_v1 = 1;
#else
extern const uint8_t vvs_abi_double_v1;
const uint8_t vvs_abi_double_v1 = 1;
#endif
