/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/sha256.h - SHA-256 (FIPS 180-4), incremental, allocation-free.
 *
 * Used by the MAVLink 2 signature (vigil/mavlink.h). The context is the
 * caller's; the message schedule is kept as a 16-word ring so the stack
 * cost of one block is small.
 */
#ifndef VIGIL_SHA256_H
#define VIGIL_SHA256_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VIGIL_SHA256_LEN 32u

struct vigil_sha256 {
    uint32_t h[8];      /* chaining value                      */
    uint64_t bytes;     /* message length so far, in bytes     */
    uint8_t block[64];  /* the block being filled              */
    uint8_t fill;       /* bytes held in block (0 .. 63)       */
};

void vigil_sha256_init(struct vigil_sha256 *s);
void vigil_sha256_update(struct vigil_sha256 *s, const uint8_t *data, size_t n);
/* Writes the 32-byte digest; the context must be initialised again before
 * it is reused. */
void vigil_sha256_final(struct vigil_sha256 *s, uint8_t out[VIGIL_SHA256_LEN]);

#ifdef __cplusplus
}
#endif

#endif
