/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The planner gives the same bits on every target: each case of
 * plan_bits.h planned here (the host's sanitised build, or the Cortex-M4
 * under QEMU) hashes to what the host's release build computed at build
 * time (plan_bits_expect.h, written by tests/support/plan_bits_gen.c).
 * A flight image that plans its own path from the fence thus flies the
 * path the harness planned. Any function that rounds differently on the
 * two targets (a C library's sine or tangent) shows as a differing case.
 */
#include "vt.h"
#include "plan_bits.h"
#include "plan_bits_expect.h"

static struct vigil_plan_ws ws;
static struct vigil_path path;

static void every_case_hashes_as_on_the_host(void **state)
{
    (void)state;
    unsigned bad_in = 0, bad_out = 0, refused = 0;
    for (uint32_t k = 0; k < PB_N_CASES; k++) {
        char name[32];
        struct pb_hash h;
        refused += pb_case(k, &ws, &path, name, &h) != 0 ? 1u : 0u;
        if (h.in != pb_expect[k].in) {
            print_message("%s: input differs from the host's\n", name);
            bad_in++;
        } else if (h.out != pb_expect[k].out) {
            print_message("%s: path or statistics differ from the host's\n", name);
            bad_out++;
        }
    }
    print_message("%u cases (%u refused): %u inputs and %u outputs differ from the host's\n",
                  (unsigned)PB_N_CASES, refused, bad_in, bad_out);
    assert_int_equal(bad_in, 0);
    assert_int_equal(bad_out, 0);
    /* the cases are plans, not refusals (which would hash alike) */
    assert_true(refused * 4u < (unsigned)PB_N_CASES);
}

/* The hash sees one bit of one vertex. */
static void the_hash_sees_a_bit(void **state)
{
    (void)state;
    char name[32];
    struct pb_hash h;
    struct vigil_plan_stats st;
    memset(&st, 0, sizeof st);
    assert_int_equal(pb_case(3, &ws, &path, name, &h), 0); /* urban6/paper */
    uint64_t a = pb_out_hash(0, &path, &st);
    uint32_t u;
    memcpy(&u, &path.pt[1].x, sizeof u);
    u ^= 1u;
    memcpy(&path.pt[1].x, &u, sizeof u);
    assert_true(pb_out_hash(0, &path, &st) != a);
    assert_true(h.out == pb_expect[3].out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_case_hashes_as_on_the_host),
        cmocka_unit_test(the_hash_sees_a_bit),
    };
    return cmocka_run_group_tests_name("plan_bits", tests, NULL, NULL);
}
