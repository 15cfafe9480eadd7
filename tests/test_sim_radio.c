/* Tests for host_sim/radio.c: range gating in 3-D, next-tick delivery,
 * delay, loss and corruption accounting, spatial index against brute force,
 * no cap on receivers, any finite extent. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>
#include "vt.h"
#include "../host_sim/radio.h"

static void gating_and_timing(void **state)
{
    (void)state;
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1 };
    assert_int_equal(radio_init(&r, &c, 1), 0);
    float pos[4][3] = { { 0, 0, 5 }, { 1.9f, 0, 5 }, { 0, 0, 7.5f }, { 1, 1, 5 } };
    uint8_t live[4] = { 1, 1, 1, 0 };
    radio_index(&r, (const float(*)[3])pos, live, 4);
    uint8_t f[3] = { 1, 2, 3 };
    assert_int_equal(radio_send(&r, 10, 0, f, 3), 1); /* 1 in range; 2 is 2.5 m up; 3 dead */
    const struct radio_delivery *d;
    assert_int_equal(radio_due(&r, 10, &d), 0);
    assert_int_equal(radio_due(&r, 11, &d), 1);
    assert_int_equal(d[0].dst, 1);
    size_t len;
    int src;
    const uint8_t *p = radio_payload(&r, &d[0], &len, &src);
    assert_int_equal(len, 3);
    assert_int_equal(src, 0);
    assert_memory_equal(p, f, 3);
    radio_done(&r, 11);
    radio_free(&r);
}

static void faults_counted(void **state)
{
    (void)state;
    struct radio r;
    struct radio_cfg c = { .rcomm = 5.0f, .enabled = 1, .loss = 0.3f, .corrupt = 0.5f,
                           .delay = 2, .reorder = 0.2f, .reorder_max = 3, .dup = 0.1f };
    assert_int_equal(radio_init(&r, &c, 42), 0);
    float pos[2][3] = { { 0, 0, 0 }, { 1, 0, 0 } };
    uint8_t live[2] = { 1, 1 };
    uint8_t f[40];
    memset(f, 0xA5, sizeof f);
    size_t got = 0, flipped = 0;
    for (int32_t t = 0; t < 2000; t++) {
        radio_index(&r, (const float(*)[3])pos, live, 2);
        radio_send(&r, t, 0, f, sizeof f);
        const struct radio_delivery *d;
        size_t n = radio_due(&r, t, &d);
        for (size_t i = 0; i < n; i++) {
            size_t len;
            int src;
            const uint8_t *p = radio_payload(&r, &d[i], &len, &src);
            got++;
            if (memcmp(p, f, len) != 0)
                flipped++;
            assert_int_equal(d[i].nflip != 0, memcmp(p, f, len) != 0);
        }
        radio_done(&r, t);
    }
    assert_true(r.st.lost > 500 && r.st.lost < 700);
    assert_true(got > 1000);
    assert_true(flipped <= r.st.corrupted && flipped + 10 >= r.st.corrupted); /* a few still in flight */
    assert_true(r.st.duplicated > 100);
    radio_free(&r);
}

static void index_matches_brute_force(void **state)
{
    (void)state;
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1 };
    assert_int_equal(radio_init(&r, &c, 3), 0);
    enum { N = 400 };
    static float pos[N][3];
    static uint8_t live[N];
    struct vigil_rng g;
    vigil_rng_seed(&g, 5, 5);
    for (int i = 0; i < N; i++) {
        pos[i][0] = 40.0f * vigil_rng_unit(&g);
        pos[i][1] = 40.0f * vigil_rng_unit(&g);
        pos[i][2] = 5.0f + vigil_rng_unit(&g);
        live[i] = vigil_rng_below(&g, 10) != 0;
    }
    radio_index(&r, (const float(*)[3])pos, live, N);
    int nb[N];
    for (int i = 0; i < N; i++) {
        if (!live[i])
            continue;
        int k = radio_neighbours(&r, i, nb, N), want = 0;
        for (int j = 0; j < N; j++) {
            float dx = pos[j][0] - pos[i][0], dy = pos[j][1] - pos[i][1], dz = pos[j][2] - pos[i][2];
            want += j != i && live[j] && dx * dx + dy * dy + dz * dz <= 4.0f;
        }
        assert_int_equal(k, want);
        /* any-within queries, smaller and larger than a cell */
        static const float ds[] = { 0.3f, 1.0f, 2.0f, 5.5f };
        for (int q = 0; q < 4; q++) {
            int near = 0;
            for (int j = 0; j < N && !near; j++) {
                float dx = pos[j][0] - pos[i][0], dy = pos[j][1] - pos[i][1],
                      dz = pos[j][2] - pos[i][2];
                near = j != i && live[j] && dx * dx + dy * dy + dz * dz <= ds[q] * ds[q];
            }
            assert_int_equal(radio_any_within(&r, i, ds[q]), near);
        }
    }
    uint64_t pairs = r.st.pairs;
    assert_int_equal(radio_neighbours(&r, 0, nb, N) >= 0, 1);
    assert_true(r.st.pairs == pairs); /* queries change no counter */
    radio_free(&r);
}

/* 5000 UAVs at one point: every frame reaches the 4999 others. Fails on
 * the code before the fix, where radio_send kept its receivers in a
 * function-level int nb[4096]: 4096 deliveries, lost = 0, the other 903
 * vanished uncounted. */
static void no_cap_on_receivers(void **state)
{
    (void)state;
    enum { N = 5000 };
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1 };
    assert_int_equal(radio_init(&r, &c, 9), 0);
    static float pos[N][3];
    static uint8_t live[N];
    for (int i = 0; i < N; i++) {
        pos[i][0] = pos[i][1] = 3.0f;
        pos[i][2] = 5.0f;
        live[i] = 1;
    }
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, N), 0);
    uint8_t f[8] = { 0 };
    assert_int_equal(radio_send(&r, 0, 17, f, sizeof f), N - 1);
    assert_int_equal(radio_send(&r, 0, 4321, f, sizeof f), N - 1);
    const struct radio_delivery *d;
    assert_int_equal(radio_due(&r, 1, &d), 2 * (N - 1));
    assert_int_equal(r.st.delivered + r.st.lost + r.st.refused, 2 * (N - 1));
    /* every other slot exactly once per frame */
    static uint8_t seen[N];
    for (size_t k = 0; k < N - 1; k++)
        seen[d[k].dst]++;
    for (int i = 0; i < N; i++)
        assert_int_equal(seen[i], i == 17 ? 0 : 1);
    radio_done(&r, 1);
    /* the query is bounded by its caller's cap, and says so */
    static int nb[N];
    assert_int_equal(radio_neighbours(&r, 5, nb, N), N - 1);
    assert_int_equal(radio_neighbours(&r, 5, nb, 100), RADIO_ERR_NOSPC);
    radio_free(&r);
}

static void on_alarm(int sig)
{
    (void)sig;
    static const char m[] = "radio_index hung\n";
    ssize_t n = write(2, m, sizeof m - 1);
    (void)n;
    _exit(1);
}

/* A UAV at x = 1e30 m and others near the origin: the index must neither
 * hang nor overflow, and range gating stays exact. Fails on the code before
 * the fix: the grid width (1e30 / cell) overflowed int, so the index
 * memset a negative size (ASan stops there) or grow() looped forever once
 * its doubling capacity wrapped to 0 (the alarm ends that). */
static void huge_extent(void **state)
{
    (void)state;
    signal(SIGALRM, on_alarm);
    alarm(20);
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1 };
    assert_int_equal(radio_init(&r, &c, 2), 0);
    float pos[5][3] = { { 1e30f, 0, 5 }, { 0, 0, 5 }, { 1, 0, 5 }, { 1e30f, 1, 5 },
                        { -1e30f, -1e30f, 5 } };
    uint8_t live[5] = { 1, 1, 1, 1, 1 };
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, 5), 0);
    assert_true((size_t)r.gw * (size_t)r.gh <= 4 * 5 + 16 + 2 * 7 + 1);
    uint8_t f[4] = { 1, 2, 3, 4 };
    assert_int_equal(radio_send(&r, 0, 1, f, 4), 1); /* slot 2 only */
    assert_int_equal(radio_send(&r, 0, 0, f, 4), 1); /* slot 3 only */
    assert_int_equal(radio_send(&r, 0, 4, f, 4), 0);
    /* the float range overflows: x1 - x0 = inf in float */
    float pos2[3][3] = { { 3e38f, 0, 5 }, { -3e38f, 0, 5 }, { -3e38f, 1.5f, 5 } };
    assert_int_equal(radio_index(&r, (const float(*)[3])pos2, live, 3), 0);
    assert_int_equal(radio_send(&r, 1, 1, f, 4), 1);
    assert_int_equal(radio_send(&r, 1, 0, f, 4), 0);
    alarm(0);
    radio_free(&r);
}

/* Non-finite positions and slot counts beyond the 16-bit slot field are
 * refused, and nothing is sent from a refused index. */
static void bad_index_refused(void **state)
{
    (void)state;
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1 };
    assert_int_equal(radio_init(&r, &c, 2), 0);
    float pos[2][3] = { { 0, 0, 5 }, { NAN, 0, 5 } };
    uint8_t live[2] = { 1, 1 };
    uint8_t f[4] = { 0 };
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, 2), RADIO_ERR_NONFINITE);
    assert_int_equal(radio_send(&r, 0, 0, f, 4), RADIO_ERR_ARG);
    live[1] = 0; /* a dead slot's position is not read */
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, 2), 0);
    assert_int_equal(radio_send(&r, 0, 0, f, 4), 0);
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, RADIO_MAX_SLOTS + 1),
                     RADIO_ERR_ARG);
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, -1), RADIO_ERR_ARG);
    radio_free(&r);
    struct radio_cfg bad = { .rcomm = INFINITY, .enabled = 1 };
    assert_int_equal(radio_init(&r, &bad, 1), RADIO_ERR_ARG);
    radio_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gating_and_timing),
        cmocka_unit_test(faults_counted),
        cmocka_unit_test(index_matches_brute_force),
        cmocka_unit_test(no_cap_on_receivers),
        cmocka_unit_test(huge_extent),
        cmocka_unit_test(bad_index_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
