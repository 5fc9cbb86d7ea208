/* vvs/rng.h - the seeded random number generator of the synthetic data.
 *
 * Theory.  splitmix64 (Steele, Lea, Flood 2014): the state advances by the
 * golden-ratio increment and each draw is a mix of it, so a seed gives the
 * same sequence on every machine.  Uniform reals are the top 53 (double) /
 * 24 (float) bits of a draw times 2^-53 / 2^-24, in [0, 1); Gaussian ones
 * are Box-Muller on two uniforms (the second of the pair is dropped, so the
 * state stays one word).
 */
#ifndef VVS_RNG_H
#define VVS_RNG_H

#include <stdint.h>
#include "vvs/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vvs_rng {
    uint64_t s; /* state; set by vvs_rng_seed */
} vvs_rng;

void vvs_rng_seed(vvs_rng *r, uint64_t seed);
uint64_t vvs_rng_next(vvs_rng *r);    /* next 64 random bits */
vvs_real vvs_rng_uniform(vvs_rng *r); /* [0, 1) */
vvs_real vvs_rng_gauss(vvs_rng *r);   /* N(0, 1) */

#ifdef __cplusplus
}
#endif

#endif /* VVS_RNG_H */
