/* SPDX-License-Identifier: BSD-3-Clause */
/* The radio's two identities (radio.h, struct radio_stats) for every
 * radio model: per frame, sent = heard + unheard; per (frame, receiver in
 * range) pair, the pairs are the sum of their outcomes. Each model runs a
 * moving swarm, the identities are checked after every tick, each bucket
 * the model can produce is non-zero, and the terms are checked against
 * what the test sees itself: the distinct frames handed out (heard), the
 * copies handed out (intact + corrupt + duplicates), the copies whose
 * bytes differ from the frame sent,
 * and for the disk the receivers within rcomm counted by brute force. */
#include <math.h>
#include <stdlib.h>
#include "vt.h"
#include "radio.h"

enum { N = 24, T = 400, DRAIN = 16, MAXF = 8 };

struct seen {
    uint64_t frames_heard; /* distinct (tick, sender, frame) among the deliveries */
    uint64_t copies;       /* deliveries handed out */
    uint64_t flipped;      /* deliveries whose bytes differ from what was sent */
    uint64_t brute_pairs;  /* disk: live receivers within rcomm of each frame sent */
};

static void identities(const struct radio_stats *s)
{
    assert_true(s->sent == s->heard + s->unheard);
    assert_true(s->rx_pairs == s->rx_intact + s->rx_corrupt + s->occluded + s->floor +
                                   s->pl_drop + s->burst_lost + s->lost + s->collided +
                                   s->halfduplex + s->unsent + s->refused);
}

static void fill(uint8_t *f, size_t len, int32_t t, int i, int k)
{
    for (size_t b = 0; b < len; b++)
        f[b] = (uint8_t)(t * 7 + i * 13 + k * 29 + (int)b);
}

/* `frames` frames per sender and tick of `len` bytes, from every live
 * sender with probability `p`; UAVs in a box of `side` m, random walks;
 * UAV 0 dead half the time. */
static void run(const struct radio_cfg *c, uint64_t seed, float side, int frames, size_t len,
                float p, struct radio_stats *out, struct seen *sn)
{
    struct radio r;
    assert_int_equal(radio_init(&r, c, seed), 0);
    float pos[N][3];
    uint8_t live[N];
    struct vigil_rng g;
    vigil_rng_seed(&g, seed, 5);
    for (int i = 0; i < N; i++) {
        pos[i][0] = side * vigil_rng_unit(&g);
        pos[i][1] = side * vigil_rng_unit(&g);
        pos[i][2] = 5.0f + vigil_rng_unit(&g);
        live[i] = 1;
    }
    memset(sn, 0, sizeof *sn);
    /* which (tick, sender, frame) has been heard: frames of a tick are
     * told apart by their index in the tick's store */
    static uint8_t heard[T][N * MAXF];
    memset(heard, 0, sizeof heard);
    uint8_t f[RADIO_FRAME_MAX];
    for (int32_t t = 0; t < T + DRAIN; t++) {
        if (t < T) {
            for (int i = 0; i < N; i++) {
                pos[i][0] += 0.3f * (vigil_rng_unit(&g) - 0.5f);
                pos[i][1] += 0.3f * (vigil_rng_unit(&g) - 0.5f);
            }
            live[0] = (uint8_t)((t / 50) % 2);
            assert_int_equal(radio_index(&r, (const float(*)[3])pos, live, N), 0);
            for (int i = 0; i < N; i++)
                for (int k = 0; k < frames; k++) {
                    if (!(vigil_rng_unit(&g) < p))
                        continue;
                    fill(f, len, t, i, k);
                    assert_true(radio_send(&r, t, i, f, len) >= 0);
                    if (c->model == RADIO_MODEL_DISK && live[i])
                        for (int j = 0; j < N; j++) {
                            float dx = pos[j][0] - pos[i][0], dy = pos[j][1] - pos[i][1],
                                  dz = pos[j][2] - pos[i][2];
                            if (j != i && live[j] && dx * dx + dy * dy + dz * dz <=
                                                         c->rcomm * c->rcomm)
                                sn->brute_pairs++;
                        }
                }
        }
        assert_int_equal(radio_flush(&r, t), 0);
        identities(&r.st);
        const struct radio_delivery *d;
        size_t n = radio_due(&r, t, &d);
        for (size_t q = 0; q < n; q++) {
            size_t l;
            int src;
            const uint8_t *pl = radio_payload(&r, &d[q], &l, &src);
            const struct radio_frame *fr = &r.b[d[q].ring].f[d[q].frame];
            assert_true(fr->tick >= 0 && fr->tick < T && d[q].frame < N * MAXF);
            sn->copies++;
            assert_true(l == fr->len && src == fr->src);
            sn->flipped += memcmp(pl, fr->data, l) != 0;
            uint8_t *h = &heard[fr->tick][d[q].frame];
            sn->frames_heard += !*h;
            *h = 1;
        }
        radio_done(&r, t);
    }
    *out = r.st;
    radio_free(&r);
}

/* The terms against what the test saw. */
static void agree(const struct radio_stats *s, const struct seen *sn)
{
    identities(s);
    assert_true(s->heard == sn->frames_heard);
    assert_true(s->delivered == sn->copies);
    assert_true(s->rx_intact + s->rx_corrupt + s->duplicated == sn->copies);
    assert_true(s->corrupted == sn->flipped);
    assert_true(s->refused == 0 && s->dup_refused == 0);
    assert_true(s->heard > 0 && s->unheard > 0 && s->rx_intact > 0);
}

static struct radio_cfg pathloss_cfg(void)
{
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1,
                           .model = RADIO_MODEL_PATHLOSS };
    radio_pl_defaults(&c);
    c.tx_dbm = -36.0f; /* a 64-byte frame's 50 % range is 2 m */
    return c;
}

static const struct radio_building blds[4] = {
    { 0, 3, 3, 5, 9, INFINITY }, { 0, 8, 0, 9, 4, 6.0f },
    { 0, 1, 8, 4, 9, 4.0f }, { 0, 10, 10, 11, 14, INFINITY },
};

/* The disk with every independent fault: loss, duplicates, reordering,
 * corruption, delay. */
static void disk_faults(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .loss = 0.1f, .dup = 0.1f,
                           .reorder = 0.1f, .reorder_max = 3, .corrupt = 0.1f, .delay = 2 };
    struct radio_stats s;
    struct seen sn;
    run(&c, 1, 12.0f, 1, 40, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.rx_pairs == sn.brute_pairs);
    assert_true(s.lost > 0 && s.rx_corrupt > 0 && s.duplicated > 0 && s.reordered > 0);
    assert_true(s.occluded == 0 && s.floor == 0 && s.pl_drop == 0 && s.collided == 0);
}

/* The plain disk (the send loop's fast path), and a radio that is off. */
static void disk_plain_and_off(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1 };
    struct radio_stats s;
    struct seen sn;
    run(&c, 2, 12.0f, 2, 30, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.rx_pairs == sn.brute_pairs && s.rx_pairs == s.rx_intact);
    c.enabled = 0;
    run(&c, 2, 12.0f, 1, 30, 0.5f, &s, &sn);
    identities(&s);
    assert_true(s.sent > 0 && s.unheard == s.sent && s.rx_pairs == 0 && sn.copies == 0);
}

static void disk_occlusion(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 3.0f, .enabled = 1, .reorder_max = 1, .occlusion = 1,
                           .bld = blds, .n_bld = 4 };
    struct radio_stats s;
    struct seen sn;
    run(&c, 3, 12.0f, 1, 30, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.rx_pairs == sn.brute_pairs);
    assert_true(s.occluded > 0 && s.rx_pairs == s.rx_intact + s.occluded);
}

/* Path loss with the per-UAV shadowing and walls: pairs put below the
 * floor by walls, and PER draws. */
static void pathloss_walls(void **state)
{
    (void)state;
    struct radio_cfg c = pathloss_cfg();
    c.occlusion = 1;
    c.bld = blds;
    c.n_bld = 4;
    struct radio_stats s;
    struct seen sn;
    run(&c, 4, 12.0f, 1, 64, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.floor > 0 && s.pl_drop > 0 && s.walled > s.floor);
}

/* Shadowing drawn per frame (tau = 0) with walls, and no shadowing. */
static void pathloss_per_frame(void **state)
{
    (void)state;
    struct radio_cfg c = pathloss_cfg();
    c.tau_s = 0.0f;
    c.occlusion = 1;
    c.bld = blds;
    c.n_bld = 4;
    struct radio_stats s;
    struct seen sn;
    run(&c, 5, 12.0f, 1, 64, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.floor > 0 && s.pl_drop > 0);
    c.sigma_db = 0.0f;
    c.occlusion = 0;
    run(&c, 6, 12.0f, 1, 64, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.pl_drop > 0 && s.floor == 0);
}

static void burst(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 2.0f, .enabled = 1, .reorder_max = 1, .burst = 1,
                           .p_gb = 0.05f, .p_bg = 0.2f, .loss_good = 0.01f, .loss_bad = 0.9f };
    struct radio_stats s;
    struct seen sn;
    run(&c, 7, 12.0f, 1, 30, 0.5f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.rx_pairs == sn.brute_pairs);
    assert_true(s.burst_lost > 0 && s.rx_pairs == s.rx_intact + s.burst_lost);
}

/* Airtime without carrier sense: overlaps, half-duplex, and frames that
 * do not fit in the tick (25 kbit/s: 312 bytes a tick, two 200-byte
 * frames do not fit). */
static void airtime_aloha(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 3.0f, .enabled = 1, .reorder_max = 1, .bitrate = 25000.0 };
    struct radio_stats s;
    struct seen sn;
    run(&c, 8, 12.0f, 2, 200, 0.3f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.rx_pairs == sn.brute_pairs);
    assert_true(s.collided > 0 && s.halfduplex > 0 && s.unsent > 0 && s.air_drop > 0);
}

/* Carrier sense: frames deferred past the tick are not sent. */
static void airtime_csma(void **state)
{
    (void)state;
    struct radio_cfg c = { .rcomm = 3.0f, .enabled = 1, .reorder_max = 1, .bitrate = 25000.0,
                           .csma = 1 };
    struct radio_stats s;
    struct seen sn;
    run(&c, 9, 10.0f, 2, 60, 0.8f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.rx_pairs == sn.brute_pairs);
    assert_true(s.csma_defer > 0 && s.csma_skip > 0 && s.unsent > 0 && s.collided > 0);
}

/* Every model and fault at once. */
static void all_models(void **state)
{
    (void)state;
    struct radio_cfg c = pathloss_cfg();
    c.occlusion = 1;
    c.bld = blds;
    c.n_bld = 4;
    c.burst = 1;
    c.p_gb = 0.05f;
    c.p_bg = 0.2f;
    c.loss_bad = 0.9f;
    c.bitrate = 25000.0;
    c.csma = 1;
    c.loss = 0.05f;
    c.dup = 0.05f;
    c.reorder = 0.05f;
    c.reorder_max = 2;
    c.corrupt = 0.05f;
    c.delay = 1;
    struct radio_stats s;
    struct seen sn;
    run(&c, 10, 10.0f, 1, 100, 0.6f, &s, &sn);
    agree(&s, &sn);
    assert_true(s.floor > 0 && s.pl_drop > 0 && s.burst_lost > 0 && s.lost > 0 &&
                s.collided > 0 && s.unsent > 0 && s.rx_corrupt > 0 && s.duplicated > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(disk_faults),     cmocka_unit_test(disk_plain_and_off),
        cmocka_unit_test(disk_occlusion),  cmocka_unit_test(pathloss_walls),
        cmocka_unit_test(pathloss_per_frame), cmocka_unit_test(burst),
        cmocka_unit_test(airtime_aloha),   cmocka_unit_test(airtime_csma),
        cmocka_unit_test(all_models),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
