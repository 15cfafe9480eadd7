/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/siphash.h - SipHash-2-4 (Aumasson and Bernstein, "SipHash: a fast
 * short-input PRF", 2012): the 64-bit tag of the distributed mode's control
 * messages under a shared 128-bit key (lockstep.h).
 */
#ifndef HOST_SIM_SIPHASH_H
#define HOST_SIM_SIPHASH_H
#include <stddef.h>
#include <stdint.h>

/* The tag of msg[0..len) under the 16-byte key (k0 = key bytes 0..7 and
 * k1 = bytes 8..15, each little-endian, as the reference defines). */
uint64_t sim_siphash24(const uint8_t key[16], const uint8_t *msg, size_t len);

#endif
