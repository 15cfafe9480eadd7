/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for host_sim/control.c and siphash.c: the distributed mode's
 * control-channel rules, without a network. */
#include <stdlib.h>
#include <unistd.h>
#include "vt.h"
#include "control.h"
#include "siphash.h"

/* SipHash-2-4 with key 00..0f on the messages 00 01 .. (n - 1), n = 0..15:
 * the test vectors its authors publish with the reference code. */
static void siphash_reference_vectors(void **state)
{
    (void)state;
    static const uint64_t want[16] = {
        0x726fdb47dd0e0e31ull, 0x74f839c593dc67fdull, 0x0d6c8009d9a94f5aull,
        0x85676696d7fb7e2dull, 0xcf2794e0277187b7ull, 0x18765564cd99a68dull,
        0xcbc9466e58fee3ceull, 0xab0200f58b01d137ull, 0x93f5f5799a932462ull,
        0x9e0082df0ba9e4b0ull, 0x7a5dbbc594ddb9f3ull, 0xf4b32f46226bada7ull,
        0x751e8fbc860ee5fbull, 0x14ea5627c0843d90ull, 0xf723ca908e7af2eeull,
        0xa129ca6149be45e5ull,
    };
    uint8_t key[16], msg[16];
    for (int i = 0; i < 16; i++)
        key[i] = msg[i] = (uint8_t)i;
    for (int n = 0; n < 16; n++)
        assert_true(sim_siphash24(key, msg, (size_t)n) == want[n]);
    /* one bit of the key or the message changes the tag */
    key[15] ^= 1;
    assert_true(sim_siphash24(key, msg, 15) != want[15]);
}

static const int64_t HASH = 0x1234, NONCE = 77, RUN = 999;

/* A node follows only the world that admitted its nonce, and quits only on
 * that world's word. */
static void node_joins_only_its_world(void **state)
{
    (void)state;
    struct ctl_node n;
    ctl_node_init(&n, HASH, NONCE);
    /* a stranger's quit, with any hash: refused, nothing changes */
    assert_int_equal(ctl_node_clock(&n, 5, 0xbad, 0, 1, 0, 0, 1), -1 - CTL_QUIT);
    assert_int_equal(ctl_node_clock(&n, 5, HASH, 0, 1, 0, 0, 1), -1 - CTL_QUIT);
    /* a clock with another file's hash: refused (no exit) */
    assert_int_equal(ctl_node_clock(&n, RUN, 0xbad, 0, 1, 0, NONCE, 0), -1 - CTL_HASH);
    /* a world that has not admitted this node */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, 12, 0), -1 - CTL_UNADMITTED);
    assert_true(n.run == 0);
    /* its world */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, NONCE, 0), CTL_STEP);
    assert_true(n.run == RUN);
    ctl_node_stepped(&n, 0, 0);
    /* another run now: refused, even a quit */
    assert_int_equal(ctl_node_clock(&n, RUN + 1, HASH, 1, 1, 0, NONCE, 0), -1 - CTL_RUN);
    assert_int_equal(ctl_node_clock(&n, RUN + 1, HASH, 1, 1, 0, NONCE, 1), -1 - CTL_QUIT);
    /* the run's id with another file's hash: not its world's quit */
    assert_int_equal(ctl_node_clock(&n, RUN, 0xbad, 1, 1, 0, NONCE, 1), -1 - CTL_QUIT);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 1, 1, 0, NONCE, 1), CTL_EXIT);
}

/* Ticks strictly increase; a live slot does not skip ahead without a
 * reboot; a replaced node (another nonce admitted) is not stepped. */
static void node_ticks_in_order(void **state)
{
    (void)state;
    struct ctl_node n;
    ctl_node_init(&n, HASH, NONCE);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, NONCE, 0), CTL_STEP);
    ctl_node_stepped(&n, 0, 0);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 1, 1, 0, NONCE, 0), CTL_STEP);
    /* the clock taken, again, before its step (its frames still coming) */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 1, 1, 0, NONCE, 0), -1 - CTL_DUPLICATE);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, NONCE, 0), -1 - CTL_STALE);
    ctl_node_stepped(&n, 1, 0);
    /* repeated and replayed clocks */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 1, 1, 0, NONCE, 0), -1 - CTL_STALE);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, NONCE, 0), -1 - CTL_STALE);
    /* 64 ticks ahead with the same boot */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 65, 1, 0, NONCE, 0), -1 - CTL_SEQUENCE);
    assert_int_equal(n.last_tick, 1);
    /* an idle clock (slot down) moves the run's tick, not the node's */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 2, 0, 0, NONCE, 0), CTL_IDLE);
    assert_int_equal(n.run_tick, 2);
    assert_int_equal(n.last_tick, 1);
    /* rebooted by the world later: the tick may jump */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 40, 1, 1, NONCE, 0), CTL_STEP);
    ctl_node_stepped(&n, 40, 1);
    /* another node was admitted to the slot: this one is not stepped */
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 41, 1, 1, NONCE + 1, 0),
                     -1 - CTL_UNADMITTED);
}

/* Frames are kept only for the next CTL_RX_WINDOW ticks of its run. */
static void node_frame_window(void **state)
{
    (void)state;
    struct ctl_node n;
    ctl_node_init(&n, HASH, NONCE);
    assert_int_equal(ctl_node_frame(&n, RUN, 1), -1 - CTL_UNADMITTED);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, NONCE, 0), CTL_STEP);
    ctl_node_stepped(&n, 0, 0);
    assert_int_equal(ctl_node_frame(&n, RUN, 1), 0);
    assert_int_equal(ctl_node_frame(&n, RUN, CTL_RX_WINDOW), 0);
    assert_int_equal(ctl_node_frame(&n, RUN, CTL_RX_WINDOW + 1), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&n, RUN, INT32_MAX), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&n, RUN, 0), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&n, RUN + 1, 1), -1 - CTL_RUN);
}

/* The world admits the first node of each slot before the start; later
 * only a UAV whose node was lost comes back; a failed one stays down. */
static void world_hello_rules(void **state)
{
    (void)state;
    struct ctl_slot s = { 0 };
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, NONCE), CTL_ADMIT);
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, 0xbad, NONCE), -1 - CTL_HASH);
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, RUN + 1, HASH, NONCE), -1 - CTL_RUN);
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, 0), -1 - CTL_MALFORMED);
    s.nonce = NONCE;
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, NONCE), CTL_REPEAT);
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, NONCE + 1), -1 - CTL_SLOT);
    s.started = 1;
    s.live = 1;
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, NONCE + 1), -1 - CTL_HELLO_LIVE);
    s.live = 0; /* failed by the scenario */
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, NONCE + 1), -1 - CTL_HELLO_DOWN);
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, RUN, HASH, NONCE + 1), -1 - CTL_HELLO_DOWN);
    s.lost = 1; /* its node stopped answering */
    assert_int_equal(ctl_world_hello(&s, RUN, HASH, 0, HASH, NONCE + 1), CTL_ADMIT);
}

/* A DONE's state must be one a UAV of the run can have. */
static void world_done_plausible(void **state)
{
    (void)state;
    const struct ctl_bounds b = { -1, -1, 41, 41, 11, 100, 4 };
    const float inf = INFINITY, nan = NAN;
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, 5, 0.5f, 1, 10, 0, 50, 0.5f, 1), 0);
    /* (1995, 2002): far outside the area */
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 1995, 2002, 5, 0.5f, 1, 10, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
    assert_int_equal(ctl_world_done_state(&b, 0.5f, nan, 20, 5, 0.5f, 1, 10, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, inf, 0.5f, 1, 10, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
    /* faster than the UAV can fly */
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, 5, 5.0f, 1, 10, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, 5, -0.1f, 1, 10, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
    /* no such mode, direction or place on the path */
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, 5, 0.5f, 9, 10, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, 5, 0.5f, 1, 10, 0, 50, 0.5f, 3),
                     -1 - CTL_IMPLAUSIBLE);
    assert_int_equal(ctl_world_done_state(&b, 0.5f, 20, 20, 5, 0.5f, 1, 1e6f, 0, 50, 0.5f, 1),
                     -1 - CTL_IMPLAUSIBLE);
}

/* The key file: 32 hex digits, nothing else. */
static void key_file(void **state)
{
    (void)state;
    char path[] = "/tmp/vigil-key-XXXXXX", err[200];
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    struct ctl_key k = { 0 };
    const char *good = " 000102030405060708090a0B0c0d0e0f\n";
    assert_true(write(fd, good, strlen(good)) == (ssize_t)strlen(good));
    close(fd);
    assert_int_equal(ctl_key_load(path, &k, err, sizeof err), 0);
    assert_true(k.on && k.k[0] == 0 && k.k[11] == 0x0b && k.k[15] == 0x0f);
    static const char *const bad[] = { "0011", "000102030405060708090a0b0c0d0e0f00",
                                       "000102030405060708090a0b0c0d0e0g", "" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        fputs(bad[i], f);
        fclose(f);
        struct ctl_key k2 = { 0 };
        assert_int_equal(ctl_key_load(path, &k2, err, sizeof err), -1);
        assert_false(k2.on);
        assert_non_null(strstr(err, "32 hexadecimal digits"));
    }
    unlink(path);
    assert_int_equal(ctl_key_load(path, &k, err, sizeof err), -1);
    int64_t a, b2;
    assert_int_equal(ctl_random_id(&a), 0);
    assert_int_equal(ctl_random_id(&b2), 0);
    assert_true(a > 0 && b2 > 0 && a != b2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(siphash_reference_vectors),
        cmocka_unit_test(node_joins_only_its_world),
        cmocka_unit_test(node_ticks_in_order),
        cmocka_unit_test(node_frame_window),
        cmocka_unit_test(world_hello_rules),
        cmocka_unit_test(world_done_plausible),
        cmocka_unit_test(key_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
