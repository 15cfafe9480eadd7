/* SPDX-License-Identifier: BSD-3-Clause */
/* PCG32 (XSH-RR), after M. E. O'Neill, "PCG: A Family of Simple Fast
 * Space-Efficient Statistically Good Algorithms for Random Number
 * Generation", 2014. Constants are the reference LCG multiplier. */
#include <stddef.h>
#include "vigil/port.h"
#include "vigil/rng.h"

#define PCG_MULT 6364136223846793005ULL

void vigil_rng_seed(struct vigil_rng *r, uint64_t seed, uint64_t stream)
{
    VIGIL_ASSERT(r != NULL);
    r->state = 0u;
    r->inc = (stream << 1u) | 1u;
    (void)vigil_rng_next(r);
    r->state += seed;
    (void)vigil_rng_next(r);
}

uint32_t vigil_rng_next(struct vigil_rng *r)
{
    VIGIL_ASSERT(r != NULL);
    uint64_t old = r->state;
    r->state = old * PCG_MULT + r->inc;
    uint32_t xorshifted = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = (uint32_t)(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

uint32_t vigil_rng_below(struct vigil_rng *r, uint32_t n)
{
    VIGIL_ASSERT(r != NULL);
    if (n == 0u) {
        return 0u;
    }
    /* Lemire-style rejection: discard the low 2^32 mod n outcomes. */
    uint32_t threshold = (uint32_t)(0u - n) % n;
    for (int guard = 0; guard < 64; guard++) {
        uint32_t x = vigil_rng_next(r);
        if (x >= threshold) {
            return x % n;
        }
    }
    /* 64 rejections in a row has probability < 2^-64; stay bounded. */
    return vigil_rng_next(r) % n;
}

float vigil_rng_unit(struct vigil_rng *r)
{
    VIGIL_ASSERT(r != NULL);
    return (float)(vigil_rng_next(r) >> 8u) * (1.0f / 16777216.0f);
}
