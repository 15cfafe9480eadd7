/* Tests for host_sim/radio.c: range gating in 3-D, next-tick delivery,
 * delay, loss and corruption accounting, spatial index against brute force. */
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
    }
    radio_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gating_and_timing),
        cmocka_unit_test(faults_counted),
        cmocka_unit_test(index_matches_brute_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
