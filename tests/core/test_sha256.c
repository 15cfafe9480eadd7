/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/sha256.c: the example vectors of FIPS 180-2 appendix
 * B ("abc", the 448-bit message, one million 'a'), the empty message, and
 * incremental updates cut at every offset. */
#include <string.h>
#include "vt.h"
#include "vigil/sha256.h"

static void digest_of(const uint8_t *p, size_t n, uint8_t out[32])
{
    struct vigil_sha256 s;
    vigil_sha256_init(&s);
    vigil_sha256_update(&s, p, n);
    vigil_sha256_final(&s, out);
}

static void abc(void **state)
{
    (void)state;
    static const uint8_t want[32] = {
        0xba, 0x78, 0x16, 0xbf, 0x8f, 0x01, 0xcf, 0xea, 0x41, 0x41, 0x40, 0xde,
        0x5d, 0xae, 0x22, 0x23, 0xb0, 0x03, 0x61, 0xa3, 0x96, 0x17, 0x7a, 0x9c,
        0xb4, 0x10, 0xff, 0x61, 0xf2, 0x00, 0x15, 0xad};
    uint8_t got[32];
    digest_of((const uint8_t *)"abc", 3, got);
    assert_memory_equal(got, want, 32);
}

static void two_blocks_448_bits(void **state)
{
    (void)state;
    static const char msg[] = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    static const uint8_t want[32] = {
        0x24, 0x8d, 0x6a, 0x61, 0xd2, 0x06, 0x38, 0xb8, 0xe5, 0xc0, 0x26, 0x93,
        0x0c, 0x3e, 0x60, 0x39, 0xa3, 0x3c, 0xe4, 0x59, 0x64, 0xff, 0x21, 0x67,
        0xf6, 0xec, 0xed, 0xd4, 0x19, 0xdb, 0x06, 0xc1};
    uint8_t got[32];
    assert_int_equal(strlen(msg), 56);
    digest_of((const uint8_t *)msg, 56, got);
    assert_memory_equal(got, want, 32);
}

static void empty_message(void **state)
{
    (void)state;
    static const uint8_t want[32] = {
        0xe3, 0xb0, 0xc4, 0x42, 0x98, 0xfc, 0x1c, 0x14, 0x9a, 0xfb, 0xf4, 0xc8,
        0x99, 0x6f, 0xb9, 0x24, 0x27, 0xae, 0x41, 0xe4, 0x64, 0x9b, 0x93, 0x4c,
        0xa4, 0x95, 0x99, 0x1b, 0x78, 0x52, 0xb8, 0x55};
    uint8_t got[32];
    digest_of(NULL, 0, got);
    assert_memory_equal(got, want, 32);
}

static void million_a(void **state)
{
    (void)state;
    static const uint8_t want[32] = {
        0xcd, 0xc7, 0x6e, 0x5c, 0x99, 0x14, 0xfb, 0x92, 0x81, 0xa1, 0xc7, 0xe2,
        0x84, 0xd7, 0x3e, 0x67, 0xf1, 0x80, 0x9a, 0x48, 0xa4, 0x97, 0x20, 0x0e,
        0x04, 0x6d, 0x39, 0xcc, 0xc7, 0x11, 0x2c, 0xd0};
    uint8_t chunk[1000];
    memset(chunk, 'a', sizeof chunk);
    struct vigil_sha256 s;
    vigil_sha256_init(&s);
    for (int i = 0; i < 1000; i++) {
        vigil_sha256_update(&s, chunk, sizeof chunk);
    }
    uint8_t got[32];
    vigil_sha256_final(&s, got);
    assert_memory_equal(got, want, 32);
}

/* The same 130-byte message, cut in two at every offset, hashes the same,
 * and lengths 55, 56, 63, 64 (the padding's edge cases) differ from each
 * other. */
static void split_updates_agree(void **state)
{
    (void)state;
    uint8_t msg[130], whole[32], part[32];
    for (unsigned i = 0; i < sizeof msg; i++) {
        msg[i] = (uint8_t)(i * 37u + 11u);
    }
    digest_of(msg, sizeof msg, whole);
    for (size_t cut = 0; cut <= sizeof msg; cut++) {
        struct vigil_sha256 s;
        vigil_sha256_init(&s);
        vigil_sha256_update(&s, msg, cut);
        vigil_sha256_update(&s, msg + cut, sizeof msg - cut);
        vigil_sha256_final(&s, part);
        assert_memory_equal(part, whole, 32);
    }
    static const size_t lens[4] = {55, 56, 63, 64};
    uint8_t d[4][32];
    for (int i = 0; i < 4; i++) {
        digest_of(msg, lens[i], d[i]);
    }
    for (int i = 0; i < 4; i++) {
        for (int j = i + 1; j < 4; j++) {
            assert_memory_not_equal(d[i], d[j], 32);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(abc),
        cmocka_unit_test(two_blocks_448_bits),
        cmocka_unit_test(empty_message),
        cmocka_unit_test(million_a),
        cmocka_unit_test(split_updates_agree),
    };
    return cmocka_run_group_tests_name("sha256", tests, NULL, NULL);
}
