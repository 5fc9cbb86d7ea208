/* rng.c - the seeded splitmix64 generator (see vvs/rng.h). */
#include "vvs/rng.h"

#include "vmath.h"

#ifdef VVS_USE_FLOAT
#define UNIFORM_SHIFT 40                      /* keep 24 bits */
#define UNIFORM_SCALE 5.9604644775390625e-8f  /* 2^-24 */
#else
#define UNIFORM_SHIFT 11                      /* keep 53 bits */
#define UNIFORM_SCALE (1.0 / 9007199254740992.0) /* 2^-53 */
#endif

void vvs_rng_seed(vvs_rng *r, uint64_t seed) { r->s = seed; }

uint64_t vvs_rng_next(vvs_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

vvs_real vvs_rng_uniform(vvs_rng *r)
{
    return (vvs_real)(vvs_rng_next(r) >> UNIFORM_SHIFT) * UNIFORM_SCALE;
}

vvs_real vvs_rng_gauss(vvs_rng *r)
{
    /* Box-Muller; one of the pair is dropped to keep the state one word */
    vvs_real u1 = vvs_rng_uniform(r), u2 = vvs_rng_uniform(r);
    if (u1 < VVS__TINY)
        u1 = VVS__TINY;
    return vvs__sqrt(VVS_R(-2.0) * vvs__log(u1)) * vvs__cos(VVS_R(6.283185307179586) * u2);
}
