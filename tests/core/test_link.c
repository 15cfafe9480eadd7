/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/link.c: COBS + length + CRC-32 framing. */
#include "vt.h"
#include "vigil/err.h"
#include "vigil/link.h"
#include "vigil/rng.h"

#define BIG 1200u
static uint8_t wire[VIGIL_LINK_WIRE_MAX(BIG) + 16u];
static uint8_t work[VIGIL_LINK_WIRE_MAX(BIG) + 16u];
static uint8_t rxbuf[VIGIL_LINK_WIRE_MAX(BIG)];

/* Feed w[0..n) to rx; count valid frames (last one copied to got), errors. */
static int feed(struct vigil_link_rx *rx, const uint8_t *w, size_t n, uint8_t *got,
                size_t *got_len, int *errors)
{
    int frames = 0;
    for (size_t i = 0; i < n; i++) {
        const uint8_t *p = NULL;
        int r = vigil_link_rx_byte(rx, w[i], &p);
        if (r > 0) {
            frames++;
            if (got) {
                memcpy(got, p, (size_t)r);
                *got_len = (size_t)r;
            }
        } else if (r < 0) {
            (*errors)++;
        }
    }
    return frames;
}

static void fill(uint8_t *p, size_t n, uint64_t seed, int zeros)
{
    struct vigil_rng r;
    vigil_rng_seed(&r, seed, 3u);
    for (size_t i = 0; i < n; i++) {
        p[i] = (uint8_t)vigil_rng_next(&r);
        if (zeros && vigil_rng_below(&r, 4u) == 0u) {
            p[i] = 0u;
        }
    }
}

static void round_trip(void **state)
{
    (void)state;
    static const size_t sizes[] = {1, 2, 5, 253, 254, 255, 256, 508, 509, 1000, BIG};
    static uint8_t p[BIG], got[BIG];
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        for (int kind = 0; kind < 4; kind++) {
            size_t n = sizes[s];
            if (kind == 0) {
                memset(p, 0, n); /* all delimiters */
            } else if (kind == 1) {
                memset(p, 0xAB, n); /* no zero at all: 0xFF blocks */
            } else {
                fill(p, n, (uint64_t)(s * 4u + (size_t)kind), kind == 2);
            }
            int w = vigil_link_encode(p, n, wire, sizeof wire);
            assert_true(w > 0);
            assert_true((size_t)w <= VIGIL_LINK_WIRE_MAX(n));
            assert_int_equal(wire[0], 0);
            assert_int_equal(wire[w - 1], 0);
            for (int i = 1; i < w - 1; i++) {
                assert_int_not_equal(wire[i], 0); /* 0 only delimits */
            }
            struct vigil_link_rx rx;
            assert_int_equal(vigil_link_rx_init(&rx, rxbuf, sizeof rxbuf), 0);
            size_t gl = 0;
            int errors = 0;
            assert_int_equal(feed(&rx, wire, (size_t)w, got, &gl, &errors), 1);
            assert_int_equal(errors, 0);
            assert_int_equal(gl, n);
            assert_memory_equal(got, p, n);
        }
    }
}

static void limits(void **state)
{
    (void)state;
    uint8_t p[8] = {1, 2, 3, 0, 5, 6, 7, 8};
    assert_int_equal(vigil_link_encode(NULL, 1, wire, sizeof wire), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_link_encode(p, 8, NULL, 100), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_link_encode(p, VIGIL_LINK_MTU + 1u, wire, sizeof wire),
                     VIGIL_ERR_TOOBIG);
    int w = vigil_link_encode(p, 8, wire, sizeof wire);
    assert_true(w > 0);
    for (int cap = 0; cap < w; cap++) {
        assert_int_equal(vigil_link_encode(p, 8, work, (size_t)cap), VIGIL_ERR_NOSPC);
    }
    assert_int_equal(vigil_link_encode(p, 8, work, (size_t)w), w);
    /* a receiver buffer too small for a frame refuses it, then recovers */
    uint8_t small[20];
    struct vigil_link_rx rx;
    assert_int_equal(vigil_link_rx_init(&rx, small, 7), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_link_rx_init(&rx, small, sizeof small), 0);
    uint8_t big[40];
    memset(big, 7, sizeof big);
    int wb = vigil_link_encode(big, sizeof big, work, sizeof work);
    assert_true(wb > 0);
    int errors = 0;
    assert_int_equal(feed(&rx, work, (size_t)wb, NULL, NULL, &errors), 0);
    assert_int_equal(errors, 1);
    errors = 0;
    assert_int_equal(feed(&rx, wire, (size_t)w, NULL, NULL, &errors), 1);
    assert_int_equal(errors, 0);
    /* an empty payload is framed but never delivered */
    int we = vigil_link_encode(NULL, 0, work, sizeof work);
    assert_true(we > 0);
    assert_int_equal(feed(&rx, work, (size_t)we, NULL, NULL, &errors), 0);
    assert_int_equal(errors, 0);
}

/* Every single-bit flip anywhere in the encoded frame, delimiters
 * included, is refused: no valid frame with a wrong payload comes out,
 * and the receiver still takes the next frame. */
static void every_bit_flip_rejected(void **state)
{
    (void)state;
    static const size_t sizes[] = {1, 3, 16, 60, 254, 300};
    static uint8_t p[300], q[8] = {9, 8, 7, 6, 5, 4, 3, 2}, got[300];
    int wq = vigil_link_encode(q, sizeof q, work, sizeof work);
    assert_true(wq > 0);
    static uint8_t next[64];
    memcpy(next, work, (size_t)wq);
    unsigned long flips = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        size_t n = sizes[s];
        fill(p, n, 100u + s, 1);
        int w = vigil_link_encode(p, n, wire, sizeof wire);
        assert_true(w > 0);
        for (int byte = 0; byte < w; byte++) {
            for (int bit = 0; bit < 8; bit++) {
                memcpy(work, wire, (size_t)w);
                work[byte] ^= (uint8_t)(1u << bit);
                struct vigil_link_rx rx;
                assert_int_equal(vigil_link_rx_init(&rx, rxbuf, sizeof rxbuf), 0);
                size_t gl = 0;
                int errors = 0;
                int frames = feed(&rx, work, (size_t)w, got, &gl, &errors);
                /* a flip of a delimiter may leave the frame intact but
                 * unterminated (the next delimiter ends it), or merge it */
                if (frames != 0) {
                    assert_int_equal(gl, n);
                    assert_memory_equal(got, p, n);
                    assert_true(byte == 0 || byte == w - 1);
                }
                /* whatever happened, the next frame comes through intact */
                frames = feed(&rx, next, (size_t)wq, got, &gl, &errors);
                if (byte == w - 1 && frames == 0) {
                    fail_msg("flip of the end delimiter lost the next frame too");
                }
                assert_true(frames >= 1);
                assert_int_equal(gl, sizeof q);
                assert_memory_equal(got, q, sizeof q);
                flips++;
            }
        }
    }
    assert_true(flips > 5000u);
}

static void every_body_bit_flip_is_an_error(void **state)
{
    (void)state;
    /* flips inside the body (not the delimiters) are all reported as
     * errors: none is taken silently for a valid frame */
    static uint8_t p[100];
    fill(p, sizeof p, 7u, 1);
    int w = vigil_link_encode(p, sizeof p, wire, sizeof wire);
    assert_true(w > 0);
    for (int byte = 1; byte < w - 1; byte++) {
        for (int bit = 0; bit < 8; bit++) {
            memcpy(work, wire, (size_t)w);
            work[byte] ^= (uint8_t)(1u << bit);
            struct vigil_link_rx rx;
            assert_int_equal(vigil_link_rx_init(&rx, rxbuf, sizeof rxbuf), 0);
            int errors = 0;
            assert_int_equal(feed(&rx, work, (size_t)w, NULL, NULL, &errors), 0);
            assert_true(errors >= 1);
        }
    }
}

static void resync_after_garbage(void **state)
{
    (void)state;
    static uint8_t p[50], got[50], junk[700];
    fill(p, sizeof p, 11u, 1);
    int w = vigil_link_encode(p, sizeof p, wire, sizeof wire);
    assert_true(w > 0);
    struct vigil_rng r;
    vigil_rng_seed(&r, 5u, 9u);
    for (int trial = 0; trial < 200; trial++) {
        size_t nj = vigil_rng_below(&r, (uint32_t)sizeof junk);
        for (size_t i = 0; i < nj; i++) {
            junk[i] = (uint8_t)vigil_rng_next(&r);
        }
        struct vigil_link_rx rx;
        assert_int_equal(vigil_link_rx_init(&rx, rxbuf, sizeof rxbuf), 0);
        int errors = 0;
        size_t gl = 0;
        /* garbage, then a frame cut in half, then two whole frames */
        int bogus = feed(&rx, junk, nj, NULL, NULL, &errors);
        assert_int_equal(bogus, 0); /* random bytes never pass the CRC here */
        bogus = feed(&rx, wire + w / 2, (size_t)(w - w / 2), NULL, NULL, &errors);
        assert_int_equal(bogus, 0);
        assert_int_equal(feed(&rx, wire, (size_t)w, got, &gl, &errors), 1);
        assert_memory_equal(got, p, sizeof p);
        assert_int_equal(feed(&rx, wire, (size_t)w, got, &gl, &errors), 1);
        assert_int_equal(gl, sizeof p);
        assert_memory_equal(got, p, sizeof p);
    }
    /* garbage longer than the buffer: refused as too big, then in step */
    struct vigil_link_rx rx;
    assert_int_equal(vigil_link_rx_init(&rx, rxbuf, 64), 0);
    memset(junk, 0x55, sizeof junk);
    const uint8_t *pp;
    for (size_t i = 0; i < sizeof junk; i++) {
        assert_int_equal(vigil_link_rx_byte(&rx, junk[i], &pp), 0);
    }
    assert_int_equal(vigil_link_rx_byte(&rx, 0, &pp), VIGIL_ERR_TOOBIG);
    int errors = 0;
    size_t gl = 0;
    assert_int_equal(feed(&rx, wire, (size_t)w, got, &gl, &errors), 1);
    assert_int_equal(errors, 0);
}

static void crc_known_answer(void **state)
{
    (void)state;
    /* CRC-32/ISO-HDLC check value of "123456789" */
    const uint8_t s[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    assert_int_equal(vigil_link_crc32(0u, s, 9), 0xCBF43926u);
    assert_int_equal(vigil_link_crc32(vigil_link_crc32(0u, s, 4), s + 4, 5), 0xCBF43926u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crc_known_answer),
        cmocka_unit_test(round_trip),
        cmocka_unit_test(limits),
        cmocka_unit_test(every_bit_flip_rejected),
        cmocka_unit_test(every_body_bit_flip_is_an_error),
        cmocka_unit_test(resync_after_garbage),
    };
    return cmocka_run_group_tests_name("link", tests, NULL, NULL);
}
