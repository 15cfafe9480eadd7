/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/siphash.c - SipHash-2-4 (siphash.h). The state is four 64-bit
 * words initialised from the key and the constants "somepseudorandomlygeneratedbytes";
 * each 8-byte little-endian word m of the message is absorbed as
 * v3 ^= m, two rounds, v0 ^= m; the last word holds the remaining bytes and
 * the length mod 256 in its top byte; finalisation is v2 ^= 0xff and four
 * rounds, and the tag is v0 ^ v1 ^ v2 ^ v3.
 */
#include "siphash.h"

static uint64_t rotl(uint64_t x, unsigned b)
{
    return (x << b) | (x >> (64u - b));
}

static uint64_t le64(const uint8_t *p)
{
    uint64_t v = 0;
    for (unsigned i = 0; i < 8u; i++)
        v |= (uint64_t)p[i] << (8u * i);
    return v;
}

struct sip {
    uint64_t v0, v1, v2, v3;
};

static void rounds(struct sip *s, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        s->v0 += s->v1;
        s->v1 = rotl(s->v1, 13) ^ s->v0;
        s->v0 = rotl(s->v0, 32);
        s->v2 += s->v3;
        s->v3 = rotl(s->v3, 16) ^ s->v2;
        s->v0 += s->v3;
        s->v3 = rotl(s->v3, 21) ^ s->v0;
        s->v2 += s->v1;
        s->v1 = rotl(s->v1, 17) ^ s->v2;
        s->v2 = rotl(s->v2, 32);
    }
}

static void absorb(struct sip *s, uint64_t m)
{
    s->v3 ^= m;
    rounds(s, 2);
    s->v0 ^= m;
}

uint64_t sim_siphash24(const uint8_t key[16], const uint8_t *msg, size_t len)
{
    uint64_t k0 = le64(key), k1 = le64(key + 8);
    struct sip s = { k0 ^ 0x736f6d6570736575ull, k1 ^ 0x646f72616e646f6dull,
                     k0 ^ 0x6c7967656e657261ull, k1 ^ 0x7465646279746573ull };
    size_t whole = len - len % 8u;
    for (size_t i = 0; i < whole; i += 8u)
        absorb(&s, le64(msg + i));
    uint64_t last = (uint64_t)(len & 0xffu) << 56;
    for (size_t i = whole; i < len; i++)
        last |= (uint64_t)msg[i] << (8u * (i - whole));
    absorb(&s, last);
    s.v2 ^= 0xffu;
    rounds(&s, 4);
    return s.v0 ^ s.v1 ^ s.v2 ^ s.v3;
}
