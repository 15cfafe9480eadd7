/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for host_sim/radio.c: range gating in 3-D, next-tick delivery,
 * delay, the next tick with a delivery due, loss and corruption
 * accounting, spatial index against brute force, no cap on receivers,
 * any finite extent; the radio models (radio.h): occlusion, path-loss
 * PER, Gilbert-Elliott statistics, airtime collisions and carrier sense,
 * the per-UAV shadowing (the bounded search against brute force, its
 * statistics), determinism with every model on. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>
#include "vt.h"
#include "radio.h"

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

/* radio_next_due: the first tick with a delivery already scheduled, as
 * the distributed mode's windows ask (world_window.c). */
static void next_due(void **state)
{
    (void)state;
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1, .delay = 3 };
    assert_int_equal(radio_init(&r, &c, 1), 0);
    float pos[2][3] = { { 0, 0, 5 }, { 1, 0, 5 } };
    uint8_t live[2] = { 1, 1 };
    radio_index(&r, (const float(*)[3])pos, live, 2);
    assert_int_equal(radio_next_due(&r, 11, 100), -1);
    uint8_t f[2] = { 7, 8 };
    assert_int_equal(radio_send(&r, 10, 0, f, 2), 1); /* due at 10 + 1 + 3 */
    assert_int_equal(radio_next_due(&r, 11, 100), 14);
    assert_int_equal(radio_next_due(&r, 11, 13), -1);
    assert_int_equal(radio_next_due(&r, 14, 14), 14);
    const struct radio_delivery *d;
    assert_int_equal(radio_due(&r, 14, &d), 1);
    radio_done(&r, 14);
    assert_int_equal(radio_next_due(&r, 11, 100), -1);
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

/* 5000 UAVs at one point: every frame reaches the 4999 others. A fixed
 * receiver array (say int nb[4096]) would deliver 4096 with lost = 0 and
 * let the other 903 vanish uncounted. */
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
 * hang nor overflow, and range gating stays exact. A grid width of
 * 1e30 / cell overflows int: the index would memset a negative size (ASan
 * stops there) or a doubling capacity wrap to 0 and loop forever (the
 * alarm ends that). */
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

/* ---- radio models ---- */

/* Deliveries of one tick as (src, dst) pairs; returns their number. */
static size_t take(struct radio *r, int32_t tick, int *src, int *dst, size_t cap)
{
    const struct radio_delivery *d;
    size_t n = radio_due(r, tick, &d);
    for (size_t i = 0; i < n && i < cap; i++) {
        size_t len;
        radio_payload(r, &d[i], &len, &src[i]);
        dst[i] = d[i].dst;
    }
    radio_done(r, tick);
    return n;
}

/* A building from x 4..6, y -5..5: a line of sight from (0,0) to (10,0)
 * at 5 m crosses it (two walls) and is dropped; (0,0) to (0,8) runs
 * beside it and is delivered; over a 3 m high building at 5 m it is
 * delivered; climbing from 2 m to 8 m the segment is at 4.4 m at x = 4,
 * below a 5 m roof: dropped. */
static void occlusion_cases(void **state)
{
    (void)state;
    struct radio_building bl[2] = { { 0, 4, -5, 6, 5, INFINITY }, { 0, 4, 20, 6, 30, 3.0f } };
    struct radio_cfg c = { .rcomm = 12.0f, .enabled = 1, .reorder_max = 1, .occlusion = 1,
                           .bld = bl, .n_bld = 2 };
    struct radio r;
    assert_int_equal(radio_init(&r, &c, 1), 0);
    float pos[5][3] = { { 0, 0, 5 }, { 10, 0, 5 }, { 0, 8, 5 }, { 0, 25, 5 }, { 10, 25, 5 } };
    uint8_t live[5] = { 1, 1, 0, 0, 0 };
    uint8_t f[8] = { 0 };
    int src[8], dst[8];
    assert_int_equal(radio_walls(&r, pos[0], pos[1]), 2);
    assert_int_equal(radio_walls(&r, pos[0], pos[2]), 0);
    assert_int_equal(radio_walls(&r, pos[3], pos[4]), 0); /* over the 3 m roof */
    radio_index(&r, (const float(*)[3])pos, live, 5);
    radio_send(&r, 0, 0, f, sizeof f);
    assert_int_equal(take(&r, 1, src, dst, 8), 0);
    assert_int_equal(r.st.occluded, 1);
    live[1] = 0;
    live[2] = 1;
    radio_index(&r, (const float(*)[3])pos, live, 5);
    radio_send(&r, 1, 0, f, sizeof f);
    assert_int_equal(take(&r, 2, src, dst, 8), 1);
    assert_int_equal(dst[0], 2);
    live[0] = live[2] = 0;
    live[3] = live[4] = 1;
    radio_index(&r, (const float(*)[3])pos, live, 5);
    radio_send(&r, 2, 3, f, sizeof f);
    assert_int_equal(take(&r, 3, src, dst, 8), 1);
    radio_free(&r);
    /* the same buildings with a 5 m roof: a climbing segment under it */
    bl[0].h = 5.0f;
    assert_int_equal(radio_init(&r, &c, 1), 0);
    float a[3] = { 0, 0, 2 }, b[3] = { 10, 0, 8 }, hi[3] = { 10, 0, 5.5f }, up[3] = { 0, 0, 5.5f };
    assert_int_equal(radio_walls(&r, a, b), 2); /* enters by a wall, leaves by the roof */
    assert_int_equal(radio_walls(&r, up, hi), 0);
    /* grazing a wall (y = 5, the building's edge) is not crossing it */
    float g0[3] = { 0, 5, 2 }, g1[3] = { 10, 5, 2 };
    assert_int_equal(radio_walls(&r, g0, g1), 0);
    radio_free(&r);
}

/* PER from the formula of radio.h stage 3, by hand for P_tx = -36 dBm,
 * L0 40 dB, n 2.5, N0 -90 dBm, a 64-byte frame:
 *   d = 1.5 m: P_rx = -80.402 dBm, gamma = 9.1153, BER = 9.785e-6, PER = 0.004998
 *   d = 2.0 m: P_rx = -83.526 dBm, gamma = 4.4404, BER = 1.4409e-3, PER = 0.52206
 *   d = 2.5 m: P_rx = -85.949 dBm, gamma = 2.5419, BER = 1.2076e-2, PER = 0.99801
 * and the delivered fraction of 20000 frames at each distance (no
 * shadowing) within 4 binomial standard deviations of 1 - PER. */
static void pathloss_per(void **state)
{
    (void)state;
    static const double dist[3] = { 1.5, 2.0, 2.5 }, want[3] = { 0.004998, 0.52206, 0.99801 };
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1,
                           .model = RADIO_MODEL_PATHLOSS };
    radio_pl_defaults(&c);
    c.tx_dbm = -36.0f;
    c.sigma_db = 0.0f;
    for (int k = 0; k < 3; k++) {
        double per = radio_pl_per(&c, radio_pl_rx(&c, dist[k], 0), 64);
        assert_true(fabs(per - want[k]) < 1e-3 * (want[k] > 0.01 ? 1.0 : 0.1));
        struct radio r;
        assert_int_equal(radio_init(&r, &c, 7 + (uint64_t)k), 0);
        float pos[2][3] = { { 0, 0, 5 }, { (float)dist[k], 0, 5 } };
        uint8_t live[2] = { 1, 1 };
        uint8_t f[64] = { 0 };
        int src[4], dst[4];
        size_t got = 0;
        enum { F = 20000 };
        for (int32_t t = 0; t < F; t++) {
            radio_index(&r, (const float(*)[3])pos, live, 2);
            radio_send(&r, t, 0, f, sizeof f);
            got += take(&r, t + 1, src, dst, 4);
        }
        double p = 1.0 - want[k], sd = sqrt(p * (1.0 - p) / F);
        assert_true(fabs((double)got / F - p) <= 4.0 * sd + 1e-3);
        assert_int_equal(r.st.pl_drop + got, F);
        radio_free(&r);
    }
    /* the medium draws with tables: within 1e-4 of the formula everywhere */
    {
        struct radio r;
        assert_int_equal(radio_init(&r, &c, 1), 0);
        for (double p = -95.0; p < -60.0; p += 0.0137)
            for (size_t len = 16; len <= 255; len += 239)
                assert_true(fabs(radio_pl_per_drawn(&r, p, len) - radio_pl_per(&c, p, len)) < 1e-4);
        radio_free(&r);
    }
    /* walls: two of 12 dB each cost 24 dB */
    assert_true(fabs(radio_pl_rx(&c, 2.0, 2) - (radio_pl_rx(&c, 2.0, 0) - 24.0)) < 1e-9);
    /* the 50 % range of a 64-byte frame is where PER = 1/2, between 1.5 and 2.5 m */
    int lim;
    double r50 = radio_pl_range50(&c, 64, &lim);
    assert_true(fabs(radio_pl_per(&c, radio_pl_rx(&c, r50, 0), 64) - 0.5) < 1e-3);
    assert_true(r50 > 1.5 && r50 < 2.5 && lim == 0);
}

/* Gilbert-Elliott on one link, one frame a tick, 1e5 frames: long-run
 * loss and mean burst length within 5 % of the chain's stationary values.
 * p_gb = 0.05, p_bg = 0.25, loss 0 / 1: pi_B = 1/6, loss 1/6, mean burst
 * 1 / p_bg = 4 frames. Then loss 0.1 / 0.8: loss 5/6 0.1 + 1/6 0.8 = 0.2167. */
static void gilbert_elliott(void **state)
{
    (void)state;
    static const float lg[2] = { 0.0f, 0.1f }, lb[2] = { 1.0f, 0.8f };
    for (int k = 0; k < 2; k++) {
        struct radio_cfg c = { .rcomm = 5.0f, .enabled = 1, .reorder_max = 1, .burst = 1,
                               .p_gb = 0.05f, .p_bg = 0.25f, .loss_good = lg[k],
                               .loss_bad = lb[k] };
        struct radio r;
        assert_int_equal(radio_init(&r, &c, 11), 0);
        float pos[2][3] = { { 0, 0, 5 }, { 1, 0, 5 } };
        uint8_t live[2] = { 1, 1 };
        uint8_t f[16] = { 0 };
        int src[4], dst[4];
        enum { F = 100000 };
        long lost = 0, bursts = 0, run = 0;
        for (int32_t t = 0; t < F; t++) {
            radio_index(&r, (const float(*)[3])pos, live, 2);
            radio_send(&r, t, 0, f, sizeof f);
            size_t n = take(&r, t + 1, src, dst, 4);
            if (n == 0) {
                lost++;
                run++;
            } else if (run > 0) {
                bursts++;
                run = 0;
            }
        }
        if (run > 0)
            bursts++;
        double pib = 0.05 / 0.30;
        double want = (1.0 - pib) * lg[k] + pib * lb[k];
        assert_true(fabs((double)lost / F - want) <= 0.05 * want);
        assert_int_equal((long)r.st.burst_lost, lost);
        if (k == 0)
            assert_true(fabs((double)lost / (double)bursts - 1.0 / 0.25) <= 0.05 * 4.0);
        radio_free(&r);
    }
}

/* Airtime: 60 ms frames (255 B at 34 kbit/s) in a 100 ms tick always
 * overlap, so two senders' frames collide at the receiver between them
 * (both lost); the same two frames in different ticks, or two frames of
 * one sender (back to back), do not. */
static void airtime_collisions(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 3.0f, .enabled = 1, .reorder_max = 1,
                           .bitrate = 255.0 * 8.0 / 0.060, .tick_us = 100000 };
    struct radio r;
    assert_int_equal(radio_init(&r, &c, 5), 0);
    /* 0 and 2 are 4 m apart (they do not hear each other); 1 between them */
    float pos[3][3] = { { 0, 0, 5 }, { 2, 0, 5 }, { 4, 0, 5 } };
    uint8_t live[3] = { 1, 1, 1 };
    uint8_t f[255] = { 0 };
    int src[8], dst[8];
    for (int32_t t = 0; t < 100; t += 2) {
        radio_index(&r, (const float(*)[3])pos, live, 3);
        radio_send(&r, t, 0, f, sizeof f);
        radio_send(&r, t, 2, f, sizeof f);
        assert_int_equal(radio_flush(&r, t), 0);
        assert_int_equal(take(&r, t + 1, src, dst, 8), 0);
    }
    assert_int_equal(r.st.collided, 100);
    /* disjoint: one in each tick */
    for (int32_t t = 100; t < 200; t += 2) {
        radio_index(&r, (const float(*)[3])pos, live, 3);
        radio_send(&r, t, 0, f, sizeof f);
        assert_int_equal(radio_flush(&r, t), 0);
        radio_send(&r, t + 1, 2, f, sizeof f);
        assert_int_equal(radio_flush(&r, t + 1), 0);
        assert_int_equal(take(&r, t + 1, src, dst, 8), 1);
        assert_int_equal(take(&r, t + 2, src, dst, 8), 1);
    }
    assert_int_equal(r.st.collided, 100);
    radio_free(&r);
    /* one sender, two 20 ms frames back to back: both received */
    c.bitrate = 255.0 * 8.0 / 0.020;
    assert_int_equal(radio_init(&r, &c, 5), 0);
    for (int32_t t = 0; t < 50; t++) {
        radio_index(&r, (const float(*)[3])pos, live, 3);
        radio_send(&r, t, 0, f, sizeof f);
        radio_send(&r, t, 0, f, sizeof f);
        radio_flush(&r, t);
        assert_int_equal(take(&r, t + 1, src, dst, 8), 2);
    }
    assert_int_equal(r.st.collided + r.st.halfduplex, 0);
    /* a receiver that sends while a frame arrives loses it (half-duplex) */
    c.bitrate = 255.0 * 8.0 / 0.060;
    radio_free(&r);
    assert_int_equal(radio_init(&r, &c, 5), 0);
    radio_index(&r, (const float(*)[3])pos, live, 3);
    radio_send(&r, 0, 0, f, sizeof f);
    radio_send(&r, 0, 1, f, sizeof f);
    radio_flush(&r, 0);
    /* 0 and 1 send at once: each loses the other's frame; 2 hears only 1 */
    assert_int_equal(take(&r, 1, src, dst, 8), 1);
    assert_int_equal(dst[0], 2);
    assert_int_equal(src[0], 1);
    assert_int_equal(r.st.halfduplex, 2);
    assert_int_equal(r.st.collided, 0);
    radio_free(&r);
}

/* Carrier sense: senders that hear each other never collide (the later
 * one defers or skips); without it, 30 ms frames from both collide often. */
static void carrier_sense(void **state)
{
    (void)state;
    for (int cs = 0; cs < 2; cs++) {
        struct radio_cfg c = { .rcomm = 3.0f, .enabled = 1, .reorder_max = 1,
                               .bitrate = 255.0 * 8.0 / 0.030, .csma = cs };
        struct radio r;
        assert_int_equal(radio_init(&r, &c, 9), 0);
        float pos[3][3] = { { 0, 0, 5 }, { 1, 0, 5 }, { 2, 0, 5 } };
        uint8_t live[3] = { 1, 1, 1 };
        uint8_t f[255] = { 0 };
        int src[8], dst[8];
        size_t got = 0;
        for (int32_t t = 0; t < 400; t++) {
            radio_index(&r, (const float(*)[3])pos, live, 3);
            radio_send(&r, t, 0, f, sizeof f);
            radio_send(&r, t, 2, f, sizeof f);
            radio_flush(&r, t);
            got += take(&r, t + 1, src, dst, 8);
        }
        if (cs) {
            assert_int_equal(r.st.collided, 0);
            assert_true(r.st.csma_defer > 0);
            assert_int_equal(got + 2 * r.st.csma_skip + r.st.halfduplex, 400 * 4);
        } else {
            assert_true(r.st.collided > 100);
        }
        radio_free(&r);
    }
}

/* Per-UAV shadowing (radio.h stage 3): the bounded neighbour search (the
 * sender's reach, the cells' maxima, the product test) finds exactly the
 * receivers the formula puts above the floor, by brute force over every
 * pair with the formula written out:
 *   P_rx = P_tx - L0 - 10 n log10(max(d, 1)) + sigma clamp((u_i + u_j) / sqrt 2, +-4)
 *   heard by stage 3's range test iff P_rx >= max(sensitivity, N0) and d <= R_c
 * with the terms u of the medium's own draws, a wide sigma (8 dB, R_c at
 * max_range 50 m) so that the bounds decide, dead slots, moving UAVs and
 * ticks over several correlation times. Pairs within 1e-6 dB of the floor
 * may go either way (rounding). The search must also check fewer pairs
 * than there are. */
static void node_shadow_search_exact(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1,
                           .model = RADIO_MODEL_PATHLOSS };
    radio_pl_defaults(&c);
    c.tx_dbm = -36.0f;
    c.sigma_db = 8.0f;
    c.tau_s = 1.0f;
    struct radio r;
    assert_int_equal(radio_init(&r, &c, 5), 0);
    double rc = radio_pl_candidate_range(&c);
    assert_true(fabs(rc - 50.0) < 1e-9); /* 10^((-76 + 90 + 32) / 25) = 69 m, capped */
    enum { N = 300 };
    static float pos[N][3];
    uint8_t live[N];
    struct vigil_rng g;
    vigil_rng_seed(&g, 11, 1);
    for (int i = 0; i < N; i++) {
        pos[i][0] = 150.0f * vigil_rng_unit(&g);
        pos[i][1] = 150.0f * vigil_rng_unit(&g);
        pos[i][2] = 3.0f + 4.0f * vigil_rng_unit(&g);
        live[i] = (uint8_t)(i % 7 != 3);
    }
    const double fl = -90.0, a = -36.0 - 40.0;
    uint64_t brute = 0, heard = 0;
    uint8_t f[16] = { 0 };
    int src[1], dst[1];
    for (int32_t t = 0; t < 45; t += 3) {
        for (int i = 0; i < N; i++)
            pos[i][0] += 0.5f * (vigil_rng_unit(&g) - 0.5f);
        assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, N), 0);
        for (int i = 0; i < N; i++) {
            if (!live[i])
                continue;
            int k = radio_send(&r, t, i, f, sizeof f);
            int want = 0, near = 0;
            for (int j = 0; j < N; j++) {
                if (j == i || !live[j])
                    continue;
                brute++;
                double dx = (double)pos[j][0] - pos[i][0], dy = (double)pos[j][1] - pos[i][1],
                       dz = (double)pos[j][2] - pos[i][2];
                double d = sqrt(dx * dx + dy * dy + dz * dz);
                if (d > rc)
                    continue;
                double z = (r.nd[i].u + r.nd[j].u) / sqrt(2.0);
                z = z > 4.0 ? 4.0 : z < -4.0 ? -4.0 : z;
                double p = a - 10.0 * 2.5 * log10(d > 1.0 ? d : 1.0) + 8.0 * z;
                if (fabs(p - fl) < 1e-6)
                    near++;
                else if (p >= fl)
                    want++;
            }
            assert_true(k >= want && k <= want + near);
            heard += (uint64_t)k;
        }
        take(&r, t + 1, src, dst, 0);
    }
    assert_true(heard > 1000);
    assert_true(r.st.pairs < brute / 2);
    radio_free(&r);

    /* the same on a long line far from the origin (3000 UAVs 2 m apart
     * from x = 1e5 m, where a float's step is 8 mm; 1500 cells in a row).
     * With R_c = 11.6 m (sigma 3.16 dB) every receiver is within 6
     * places, so the brute force looks there only. */
    radio_pl_defaults(&c);
    c.tx_dbm = -36.0f;
    assert_int_equal(radio_init(&r, &c, 6), 0);
    enum { L = 3000 };
    static float line[L][3];
    static uint8_t lv[L];
    for (int i = 0; i < L; i++) {
        line[i][0] = 1e5f + 2.0f * (float)i;
        line[i][1] = 0.3f * vigil_rng_unit(&g);
        line[i][2] = 5.0f;
        lv[i] = 1;
    }
    rc = radio_pl_candidate_range(&c);
    for (int32_t t = 0; t < 30; t += 10) {
        assert_int_equal(radio_index(&r, (const float(*)[3])line, lv, L), 0);
        for (int i = 0; i < L; i++) {
            int k = radio_send(&r, t, i, f, sizeof f);
            int want = 0, near = 0;
            for (int j = i - 6 < 0 ? 0 : i - 6; j < L && j <= i + 6; j++) {
                if (j == i)
                    continue;
                double dx = (double)line[j][0] - line[i][0], dy = (double)line[j][1] - line[i][1];
                double d = sqrt(dx * dx + dy * dy);
                if (d > rc)
                    continue;
                double z = (r.nd[i].u + r.nd[j].u) / sqrt(2.0);
                z = z > 4.0 ? 4.0 : z < -4.0 ? -4.0 : z;
                double p = a - 25.0 * log10(d > 1.0 ? d : 1.0) + (double)c.sigma_db * z;
                if (fabs(p - fl) < 1e-6)
                    near++;
                else if (p >= fl)
                    want++;
            }
            assert_true(k >= want && k <= want + near);
        }
        take(&r, t + 1, src, dst, 0);
    }
    radio_free(&r);
}

/* The per-UAV terms' statistics (radio.h stage 3), over 4000 UAVs:
 * u ~ N(0, 1) (mean within 4 standard errors, variance within 10 %), so
 * S = sigma (u_i + u_j) / sqrt 2 is N(0, sigma^2) on disjoint links; two
 * links that share a UAV have correlation 1/2 (within 0.1); one tick
 * apart the terms are nearly the same (correlation > 0.99), ten
 * correlation times apart unrelated (|correlation| < 0.1). */
static double corr(const double *x, const double *y, int n)
{
    double mx = 0, my = 0, sxy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= n;
    my /= n;
    for (int i = 0; i < n; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / sqrt(sxx * syy);
}

static void node_shadow_statistics(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1,
                           .model = RADIO_MODEL_PATHLOSS };
    radio_pl_defaults(&c); /* sigma 3.16 dB, tau 10 s, ticks of 100 ms */
    c.tx_dbm = -36.0f;
    struct radio r;
    assert_int_equal(radio_init(&r, &c, 9), 0);
    enum { N = 4000 };
    static float pos[N][3];
    static uint8_t live[N];
    static double u[3][N];
    for (int i = 0; i < N; i++) {
        pos[i][0] = 100.0f * (float)(i % 64);
        pos[i][1] = 100.0f * (float)(i / 64);
        pos[i][2] = 5.0f;
        live[i] = 1;
    }
    assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, N), 0);
    static const int32_t at[3] = { 5, 6, 1005 };
    uint8_t f[16] = { 0 };
    int src[1], dst[1];
    for (int k = 0; k < 3; k++) {
        assert_int_equal(radio_send(&r, at[k], 0, f, sizeof f), 0); /* nobody within 11.6 m */
        for (int i = 0; i < N; i++)
            u[k][i] = r.nd[i].u;
        take(&r, at[k] + 1, src, dst, 0);
    }
    double m = 0, v = 0;
    for (int i = 0; i < N; i++)
        m += u[0][i];
    m /= N;
    for (int i = 0; i < N; i++)
        v += (u[0][i] - m) * (u[0][i] - m);
    v /= N - 1;
    assert_true(fabs(m) < 4.0 / sqrt((double)N));
    assert_true(fabs(v - 1.0) < 0.1);
    /* links (3k, 3k+1) and (3k, 3k+2) share UAV 3k; (3k+1, 3k+2) is a third */
    enum { T = N / 3 };
    static double sab[T], sac[T];
    double vs = 0;
    for (int k = 0; k < T; k++) {
        sab[k] = (u[0][3 * k] + u[0][3 * k + 1]) / sqrt(2.0);
        sac[k] = (u[0][3 * k] + u[0][3 * k + 2]) / sqrt(2.0);
        vs += sab[k] * sab[k];
    }
    assert_true(fabs(vs / T - 1.0) < 0.15);
    assert_true(fabs(corr(sab, sac, T) - 0.5) < 0.1);
    assert_true(corr(u[0], u[1], N) > 0.99);
    assert_true(fabs(corr(u[0], u[2], N)) < 0.1);
    radio_free(&r);
}

/* Every model on (path loss with shadowing, occlusion, bursts, airtime,
 * carrier sense, the old faults): two media with the same seed deliver
 * the same frames to the same receivers, a third with another seed does
 * not. */
static uint64_t all_models_run(uint64_t seed)
{
    struct radio_building bl[3] = { { 0, 3, 3, 5, 9, INFINITY }, { 0, 8, 0, 9, 4, 6.0f },
                                    { 0, 1, 8, 4, 9, 4.0f } };
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 2, .loss = 0.05f,
                           .dup = 0.02f, .reorder = 0.05f, .corrupt = 0.02f,
                           .model = RADIO_MODEL_PATHLOSS, .occlusion = 1, .bld = bl, .n_bld = 3,
                           .burst = 1, .p_gb = 0.02f, .p_bg = 0.2f, .loss_bad = 0.9f,
                           .bitrate = 250000.0, .csma = 1 };
    radio_pl_defaults(&c);
    c.tx_dbm = -36.0f;
    struct radio r;
    assert_int_equal(radio_init(&r, &c, seed), 0);
    enum { N = 30 };
    float pos[N][3];
    uint8_t live[N];
    struct vigil_rng g;
    vigil_rng_seed(&g, 99, 1);
    for (int i = 0; i < N; i++) {
        pos[i][0] = 10.0f * vigil_rng_unit(&g);
        pos[i][1] = 10.0f * vigil_rng_unit(&g);
        pos[i][2] = 5.0f;
        live[i] = 1;
    }
    uint64_t h = 1469598103934665603ull;
    uint8_t f[64];
    for (int32_t t = 0; t < 300; t++) {
        for (int i = 0; i < N; i++)
            pos[i][0] += 0.05f * (vigil_rng_unit(&g) - 0.5f);
        radio_index(&r, (const float(*)[3])pos, live, N);
        for (int i = 0; i < N; i++)
            if ((t + i) % 5 == 0) {
                memset(f, i, sizeof f);
                radio_send(&r, t, i, f, (size_t)(20 + i));
            }
        radio_flush(&r, t);
        const struct radio_delivery *d;
        size_t n = radio_due(&r, t, &d);
        for (size_t k = 0; k < n; k++) {
            size_t len;
            int src;
            const uint8_t *p = radio_payload(&r, &d[k], &len, &src);
            h = (h ^ (uint64_t)(src * 65536 + d[k].dst)) * 1099511628211ull;
            for (size_t b = 0; b < len; b++)
                h = (h ^ p[b]) * 1099511628211ull;
        }
        radio_done(&r, t);
    }
    assert_true(r.st.delivered > 100 && r.st.pl_drop > 0 && r.st.burst_lost > 0);
    radio_free(&r);
    return h;
}

static void deterministic_all_models(void **state)
{
    (void)state;
    uint64_t a = all_models_run(3), b = all_models_run(3), c = all_models_run(4);
    assert_true(a == b);
    assert_true(a != c);
}

/* Bad model parameters are refused at init. */
static void bad_models_refused(void **state)
{
    (void)state;
    struct radio r;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .model = 7 };
    assert_int_equal(radio_init(&r, &c, 1), RADIO_ERR_ARG);
    radio_free(&r);
    c.model = RADIO_MODEL_DISK;
    c.bitrate = 1000.0; /* 255 B take 2 s: longer than the tick */
    assert_int_equal(radio_init(&r, &c, 1), RADIO_ERR_ARG);
    radio_free(&r);
    c.bitrate = 0.0;
    c.burst = 1;
    c.p_gb = 1.5f;
    assert_int_equal(radio_init(&r, &c, 1), RADIO_ERR_ARG);
    radio_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gating_and_timing),
        cmocka_unit_test(next_due),
        cmocka_unit_test(faults_counted),
        cmocka_unit_test(index_matches_brute_force),
        cmocka_unit_test(no_cap_on_receivers),
        cmocka_unit_test(huge_extent),
        cmocka_unit_test(bad_index_refused),
        cmocka_unit_test(occlusion_cases),
        cmocka_unit_test(pathloss_per),
        cmocka_unit_test(gilbert_elliott),
        cmocka_unit_test(airtime_collisions),
        cmocka_unit_test(carrier_sense),
        cmocka_unit_test(node_shadow_search_exact),
        cmocka_unit_test(node_shadow_statistics),
        cmocka_unit_test(deterministic_all_models),
        cmocka_unit_test(bad_models_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
