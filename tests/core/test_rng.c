/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/rng.c: determinism, range and rough uniformity. */
#include "vt.h"
#include "vigil/rng.h"

static void same_seed_same_stream(void **state)
{
    (void)state;
    struct vigil_rng a, b, c;
    vigil_rng_seed(&a, 42u, 7u);
    vigil_rng_seed(&b, 42u, 7u);
    vigil_rng_seed(&c, 43u, 7u);
    int differ = 0;
    for (int i = 0; i < 1000; i++) {
        uint32_t x = vigil_rng_next(&a);
        assert_int_equal(x, vigil_rng_next(&b));
        differ += (x != vigil_rng_next(&c));
    }
    assert_true(differ > 990);
}

static void known_answer(void **state)
{
    (void)state;
    /* Reference PCG32 demo: seed 42, stream 54 starts 0xa15c02b7 0x7b47f409. */
    struct vigil_rng r;
    vigil_rng_seed(&r, 42u, 54u);
    assert_int_equal(vigil_rng_next(&r), 0xa15c02b7u);
    assert_int_equal(vigil_rng_next(&r), 0x7b47f409u);
}

static void below_is_in_range_and_spread(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 1u, 1u);
    unsigned hist[7] = {0};
    for (int i = 0; i < 70000; i++) {
        uint32_t x = vigil_rng_below(&r, 7u);
        assert_true(x < 7u);
        hist[x]++;
    }
    for (int k = 0; k < 7; k++) {
        assert_in_range(hist[k], 9500u, 10500u);
    }
    assert_int_equal(vigil_rng_below(&r, 0u), 0u);
    for (int i = 0; i < 1000; i++) {
        float u = vigil_rng_unit(&r);
        assert_true(u >= 0.0f && u < 1.0f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(same_seed_same_stream),
        cmocka_unit_test(known_answer),
        cmocka_unit_test(below_is_in_range_and_spread),
    };
    return cmocka_run_group_tests_name("rng", tests, NULL, NULL);
}
