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

/* A node of one UAV: what the clock says of it (in: its nonce has a block
 * listing it). */
struct one {
    struct ctl_node n;
    struct ctl_uav u[1];
    uint8_t step[1];
};

static void one_init(struct one *o)
{
    ctl_node_init(&o->n, HASH, NONCE, o->u, 1);
}

static int clk1(struct one *o, int64_t run, int64_t hash, int32_t tick, int active, int32_t boot,
                int admitted, int quit)
{
    struct ctl_uav_clock c = { admitted, active, boot };
    return ctl_node_clock(&o->n, run, hash, tick, 1, quit, admitted, &c, o->step);
}

/* A node follows only the world that admitted its nonce, and quits only on
 * that world's word. */
static void node_joins_only_its_world(void **state)
{
    (void)state;
    struct one o;
    one_init(&o);
    /* a stranger's quit, with any hash: refused, nothing changes */
    assert_int_equal(clk1(&o, 5, 0xbad, 0, 1, 0, 0, 1), -1 - CTL_QUIT);
    assert_int_equal(clk1(&o, 5, HASH, 0, 1, 0, 0, 1), -1 - CTL_QUIT);
    /* a clock with another file's hash: refused (no exit) */
    assert_int_equal(clk1(&o, RUN, 0xbad, 0, 1, 0, 1, 0), -1 - CTL_HASH);
    /* a world that has not admitted this node */
    assert_int_equal(clk1(&o, RUN, HASH, 0, 1, 0, 0, 0), -1 - CTL_UNADMITTED);
    assert_true(o.n.run == 0);
    /* its world */
    assert_int_equal(clk1(&o, RUN, HASH, 0, 1, 0, 1, 0), CTL_STEP);
    assert_true(o.n.run == RUN && o.step[0] == 1);
    ctl_node_stepped(&o.n, 0, 0, 0);
    /* another run now: refused, even a quit */
    assert_int_equal(clk1(&o, RUN + 1, HASH, 1, 1, 0, 1, 0), -1 - CTL_RUN);
    assert_int_equal(clk1(&o, RUN + 1, HASH, 1, 1, 0, 1, 1), -1 - CTL_QUIT);
    /* the run's id with another file's hash: not its world's quit */
    assert_int_equal(clk1(&o, RUN, 0xbad, 1, 1, 0, 1, 1), -1 - CTL_QUIT);
    assert_int_equal(clk1(&o, RUN, HASH, 1, 1, 0, 0, 1), CTL_EXIT);
}

/* Ticks strictly increase; a live UAV does not skip ahead without a
 * reboot; a replaced node (no block for its nonce) is not stepped. */
static void node_ticks_in_order(void **state)
{
    (void)state;
    struct one o;
    one_init(&o);
    assert_int_equal(clk1(&o, RUN, HASH, 0, 1, 0, 1, 0), CTL_STEP);
    ctl_node_stepped(&o.n, 0, 0, 0);
    assert_int_equal(clk1(&o, RUN, HASH, 1, 1, 0, 1, 0), CTL_STEP);
    /* the clock taken, again, before its step (its frames still coming) */
    assert_int_equal(clk1(&o, RUN, HASH, 1, 1, 0, 1, 0), -1 - CTL_DUPLICATE);
    assert_int_equal(clk1(&o, RUN, HASH, 0, 1, 0, 1, 0), -1 - CTL_STALE);
    ctl_node_stepped(&o.n, 0, 1, 0);
    /* repeated and replayed clocks */
    assert_int_equal(clk1(&o, RUN, HASH, 1, 1, 0, 1, 0), -1 - CTL_STALE);
    assert_int_equal(clk1(&o, RUN, HASH, 0, 1, 0, 1, 0), -1 - CTL_STALE);
    /* 64 ticks ahead with the same boot */
    assert_int_equal(clk1(&o, RUN, HASH, 65, 1, 0, 1, 0), -1 - CTL_SEQUENCE);
    assert_int_equal(o.u[0].last_tick, 1);
    assert_int_equal(o.n.run_tick, 1);
    /* an idle clock (UAV down) moves the run's tick, not the UAV's */
    assert_int_equal(clk1(&o, RUN, HASH, 2, 0, 0, 1, 0), CTL_IDLE);
    assert_int_equal(o.n.run_tick, 2);
    assert_int_equal(o.u[0].last_tick, 1);
    /* rebooted by the world later: the tick may jump */
    assert_int_equal(clk1(&o, RUN, HASH, 40, 1, 1, 1, 0), CTL_STEP);
    ctl_node_stepped(&o.n, 0, 40, 1);
    /* another node was admitted for its UAV: no block for this one */
    assert_int_equal(clk1(&o, RUN, HASH, 41, 1, 1, 0, 0), -1 - CTL_UNADMITTED);
}

/* A shard of three UAVs: each steps on its own ticks and boots, and a
 * clock that breaks the rules for one of them is refused whole. */
static void node_shard_rules(void **state)
{
    (void)state;
    struct ctl_node n;
    struct ctl_uav u[3];
    uint8_t step[3];
    ctl_node_init(&n, HASH, NONCE, u, 3);
    /* UAV 3 has not joined: two stepped at tick 0 */
    struct ctl_uav_clock c[3] = { { 1, 1, 0 }, { 1, 1, 0 }, { 1, 0, 0 } };
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 0, 1, 0, 1, c, step), CTL_STEP);
    assert_true(step[0] && step[1] && !step[2]);
    ctl_node_stepped(&n, 0, 0, 0);
    ctl_node_stepped(&n, 1, 0, 0);
    /* UAV 3 joins at tick 1 with the others */
    c[2].active = 1;
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 1, 1, 0, 1, c, step), CTL_STEP);
    assert_true(step[0] && step[1] && step[2]);
    for (int i = 0; i < 3; i++)
        ctl_node_stepped(&n, i, 1, 0);
    /* UAV 2 is down for a while (not active), the others go on */
    c[1].active = 0;
    for (int t = 2; t < 10; t++) {
        assert_int_equal(ctl_node_clock(&n, RUN, HASH, t, 1, 0, 1, c, step), CTL_STEP);
        assert_false(step[1]);
        ctl_node_stepped(&n, 0, t, 0);
        ctl_node_stepped(&n, 2, t, 0);
    }
    /* back with its old boot count: a skip ahead, the whole clock refused */
    c[1].active = 1;
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 10, 1, 0, 1, c, step), -1 - CTL_SEQUENCE);
    assert_int_equal(n.run_tick, 9);
    assert_int_equal(u[0].pending, -1);
    assert_int_equal(u[2].pending, -1);
    /* rebooted by the world: taken */
    c[1].boot = 1;
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 10, 1, 0, 1, c, step), CTL_STEP);
    assert_true(step[0] && step[1] && step[2]);
    assert_int_equal(u[1].pending, 10);
    /* a UAV not in the node's block is not its own this time */
    c[0].in = 0;
    for (int i = 0; i < 3; i++)
        ctl_node_stepped(&n, i, 10, i == 1);
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 11, 1, 0, 1, c, step), CTL_STEP);
    assert_true(!step[0] && step[1] && step[2]);
    /* while that step waits for its frames, a clock with every UAV idle is
     * taken but leaves the step to come as it was */
    struct ctl_uav_clock idle[3] = { { 1, 0, 0 }, { 1, 0, 1 }, { 1, 0, 0 } };
    assert_int_equal(ctl_node_clock(&n, RUN, HASH, 11, 1, 0, 1, idle, step), CTL_IDLE);
    assert_true(!step[0] && step[1] && step[2]);
    assert_int_equal(u[1].pending, 11);
}

/* A block's entries must be the node's own UAVs, each once. */
static void node_block_entries(void **state)
{
    (void)state;
    const int32_t mine[3] = { 4, 5, 9 };
    int map[4];
    const int32_t ok[3] = { 9, 4, 5 };
    assert_int_equal(ctl_node_block(mine, 3, ok, 3, map), 0);
    assert_true(map[0] == 2 && map[1] == 0 && map[2] == 1);
    const int32_t part[1] = { 5 };
    assert_int_equal(ctl_node_block(mine, 3, part, 1, map), 0);
    assert_int_equal(map[0], 1);
    const int32_t other[2] = { 4, 6 }; /* UAV 6 is another shard's */
    assert_int_equal(ctl_node_block(mine, 3, other, 2, map), -1 - CTL_SLOT);
    const int32_t twice[2] = { 4, 4 };
    assert_int_equal(ctl_node_block(mine, 3, twice, 2, map), -1 - CTL_MALFORMED);
}

/* Frames are kept only for the next CTL_RX_WINDOW ticks of its run. */
static void node_frame_window(void **state)
{
    (void)state;
    struct one o;
    one_init(&o);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 1), -1 - CTL_UNADMITTED);
    assert_int_equal(clk1(&o, RUN, HASH, 0, 1, 0, 1, 0), CTL_STEP);
    ctl_node_stepped(&o.n, 0, 0, 0);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 1), 0);
    assert_int_equal(ctl_node_frame(&o.n, RUN, CTL_RX_WINDOW), 0);
    assert_int_equal(ctl_node_frame(&o.n, RUN, CTL_RX_WINDOW + 1), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&o.n, RUN, INT32_MAX), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 0), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&o.n, RUN + 1, 1), -1 - CTL_RUN);
}

/* A window: one clock grants ticks t .. t + K - 1; the next clock must
 * start right after it, frames are kept for the CTL_RX_WINDOW ticks after
 * its last tick, and a window of 0 or over CTL_WIN_MAX ticks is refused. */
static void node_window_rules(void **state)
{
    (void)state;
    struct one o;
    one_init(&o);
    struct ctl_uav_clock c = { 1, 1, 0 };
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, 0, 0, 0, 1, &c, o.step), -1 - CTL_MALFORMED);
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, 0, CTL_WIN_MAX + 1, 0, 1, &c, o.step),
                     -1 - CTL_MALFORMED);
    assert_true(o.n.run == 0);
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, 0, 8, 0, 1, &c, o.step), CTL_STEP);
    assert_int_equal(o.n.run_last, 7);
    ctl_node_stepped(&o.n, 0, 7, 0);
    /* frames for the window's ticks are late; the next window's are kept */
    assert_int_equal(ctl_node_frame(&o.n, RUN, 3), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 7), -1 - CTL_WINDOW);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 8), 0);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 7 + CTL_RX_WINDOW), 0);
    assert_int_equal(ctl_node_frame(&o.n, RUN, 8 + CTL_RX_WINDOW), -1 - CTL_WINDOW);
    /* a clock inside the window stepped, or one that skips past its end */
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, 5, 1, 0, 1, &c, o.step), -1 - CTL_STALE);
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, 9, 4, 0, 1, &c, o.step), -1 - CTL_SEQUENCE);
    /* the next window, right after */
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, 8, 3, 0, 1, &c, o.step), CTL_STEP);
    assert_int_equal(o.n.run_last, 10);
    /* a window that would run past the largest tick */
    ctl_node_stepped(&o.n, 0, 10, 0);
    c.boot = 1;
    assert_int_equal(ctl_node_clock(&o.n, RUN, HASH, INT32_MAX - 1, 3, 0, 1, &c, o.step),
                     -1 - CTL_MALFORMED);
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
        cmocka_unit_test(node_shard_rules),
        cmocka_unit_test(node_block_entries),
        cmocka_unit_test(node_frame_window),
        cmocka_unit_test(node_window_rules),
        cmocka_unit_test(world_hello_rules),
        cmocka_unit_test(world_done_plausible),
        cmocka_unit_test(key_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
