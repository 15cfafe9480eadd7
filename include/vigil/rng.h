/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/rng.h - explicit, seeded pseudo-random generator for the core.
 *
 * The core never draws randomness from anywhere else, so a run is a pure
 * function of its inputs and seeds. The generator is PCG32 (O'Neill 2014,
 * XSH-RR output over a 64-bit LCG): small, fast on Cortex-M, and good enough
 * for tie-breaking and random walks. State is 16 bytes, owned by the caller.
 */
#ifndef VIGIL_RNG_H
#define VIGIL_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

struct vigil_rng {
    uint64_t state; /* internal; do not touch */
    uint64_t inc;   /* internal; odd stream selector */
};

/* Seed a generator; different (seed, stream) pairs give independent streams. */
void vigil_rng_seed(struct vigil_rng *r, uint64_t seed, uint64_t stream);

/* Next 32 uniformly distributed bits. */
uint32_t vigil_rng_next(struct vigil_rng *r);

/* Uniform integer in [0, n) without modulo bias; n = 0 returns 0. */
uint32_t vigil_rng_below(struct vigil_rng *r, uint32_t n);

/* Uniform float in [0, 1). */
float vigil_rng_unit(struct vigil_rng *r);

#ifdef __cplusplus
}
#endif

#endif
