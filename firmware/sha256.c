/* SPDX-License-Identifier: BSD-3-Clause */
/* SHA-256 as FIPS 180-4 section 6.2 defines it. */
#include "vigil/sha256.h"

static const uint32_t sha_k[64] = {
    0x428a2f98u, 0x71374491u, 0xb5c0fbcfu, 0xe9b5dba5u, 0x3956c25bu, 0x59f111f1u,
    0x923f82a4u, 0xab1c5ed5u, 0xd807aa98u, 0x12835b01u, 0x243185beu, 0x550c7dc3u,
    0x72be5d74u, 0x80deb1feu, 0x9bdc06a7u, 0xc19bf174u, 0xe49b69c1u, 0xefbe4786u,
    0x0fc19dc6u, 0x240ca1ccu, 0x2de92c6fu, 0x4a7484aau, 0x5cb0a9dcu, 0x76f988dau,
    0x983e5152u, 0xa831c66du, 0xb00327c8u, 0xbf597fc7u, 0xc6e00bf3u, 0xd5a79147u,
    0x06ca6351u, 0x14292967u, 0x27b70a85u, 0x2e1b2138u, 0x4d2c6dfcu, 0x53380d13u,
    0x650a7354u, 0x766a0abbu, 0x81c2c92eu, 0x92722c85u, 0xa2bfe8a1u, 0xa81a664bu,
    0xc24b8b70u, 0xc76c51a3u, 0xd192e819u, 0xd6990624u, 0xf40e3585u, 0x106aa070u,
    0x19a4c116u, 0x1e376c08u, 0x2748774cu, 0x34b0bcb5u, 0x391c0cb3u, 0x4ed8aa4au,
    0x5b9cca4fu, 0x682e6ff3u, 0x748f82eeu, 0x78a5636fu, 0x84c87814u, 0x8cc70208u,
    0x90befffau, 0xa4506cebu, 0xbef9a3f7u, 0xc67178f2u};

static uint32_t rotr(uint32_t x, unsigned n)
{
    return (x >> n) | (x << (32u - n));
}

static void sha_block(uint32_t h[8], const uint8_t *p)
{
    uint32_t w[16];
    for (unsigned i = 0; i < 16u; i++) {
        w[i] = ((uint32_t)p[4u * i] << 24) | ((uint32_t)p[4u * i + 1u] << 16) |
               ((uint32_t)p[4u * i + 2u] << 8) | (uint32_t)p[4u * i + 3u];
    }
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3];
    uint32_t e = h[4], f = h[5], g = h[6], k = h[7];
    for (unsigned t = 0; t < 64u; t++) {
        uint32_t wt;
        if (t < 16u) {
            wt = w[t];
        } else {
            /* W[t] = s1(W[t-2]) + W[t-7] + s0(W[t-15]) + W[t-16], in a ring */
            uint32_t w15 = w[(t + 1u) & 15u], w2 = w[(t + 14u) & 15u];
            uint32_t s0 = rotr(w15, 7) ^ rotr(w15, 18) ^ (w15 >> 3);
            uint32_t s1 = rotr(w2, 17) ^ rotr(w2, 19) ^ (w2 >> 10);
            wt = w[t & 15u] + s0 + w[(t + 9u) & 15u] + s1;
            w[t & 15u] = wt;
        }
        uint32_t t1 = k + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) +
                      ((e & f) ^ (~e & g)) + sha_k[t] + wt;
        uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) +
                      ((a & b) ^ (a & c) ^ (b & c));
        k = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    h[0] += a;
    h[1] += b;
    h[2] += c;
    h[3] += d;
    h[4] += e;
    h[5] += f;
    h[6] += g;
    h[7] += k;
}

void vigil_sha256_init(struct vigil_sha256 *s)
{
    static const uint32_t iv[8] = {0x6a09e667u, 0xbb67ae85u, 0x3c6ef372u, 0xa54ff53au,
                                   0x510e527fu, 0x9b05688cu, 0x1f83d9abu, 0x5be0cd19u};
    for (unsigned i = 0; i < 8u; i++) {
        s->h[i] = iv[i];
    }
    s->bytes = 0;
    s->fill = 0;
}

void vigil_sha256_update(struct vigil_sha256 *s, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        s->block[s->fill++] = data[i];
        if (s->fill == 64u) {
            sha_block(s->h, s->block);
            s->fill = 0;
        }
    }
    s->bytes += n;
}

void vigil_sha256_final(struct vigil_sha256 *s, uint8_t out[VIGIL_SHA256_LEN])
{
    const uint64_t bits = s->bytes * 8u;
    /* 0x80, zeros up to 56 mod 64 (at most 64 bytes), then the length as
     * a 64-bit big-endian */
    uint8_t b[8] = {0x80u};
    for (unsigned k = 0; k < 64u && (k == 0u || s->fill != 56u); k++) {
        vigil_sha256_update(s, b, 1);
        b[0] = 0;
    }
    for (unsigned i = 0; i < 8u; i++) {
        b[i] = (uint8_t)(bits >> (56u - 8u * i));
    }
    vigil_sha256_update(s, b, 8);
    for (unsigned i = 0; i < VIGIL_SHA256_LEN; i++) {
        out[i] = (uint8_t)(s->h[i / 4u] >> (24u - 8u * (i % 4u)));
    }
}
