/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for the grid state layouts (VIGIL_GRID_COMPACT, grid.h): the
 * budget of the compact layout, the choosers it refuses, visit counts
 * saturating at VIGIL_GRID_U_MAX, GRID payloads that read the same in both
 * layouts, and teams covering a map of the largest size the build holds
 * (make test and make test-target also build this suite with 64 x 64
 * limits in the compact layout). */
#include "vt.h"

#include <string.h>

#include "vigil/err.h"
#include "vigil/grid.h"

#define W VIGIL_GRID_MAX_W
#define H VIGIL_GRID_MAX_H
#define TEAM 4

/* States are large: keep them out of the target's stack. */
static struct vigil_grid team[TEAM], spare;
static struct vigil_grid_ws ws;
static uint8_t blocked[W * H];
static uint16_t visits[W * H];

static void init_alg(struct vigil_grid *g, const uint8_t *b, uint16_t d, int alg, int id)
{
    struct vigil_grid_config c = {W, H, b, 0, d, (uint8_t)alg, (uint8_t)id, 77, NULL};
    assert_int_equal(vigil_grid_init(g, &c, &ws), 0);
}

static void compact_budget(void **state)
{
    (void)state;
    size_t sum = sizeof(struct vigil_grid) + sizeof(struct vigil_grid_ws);
    print_message("%dx%d %s layout: state %lu B + workspace %lu B = %lu B\n", W, H,
                  VIGIL_GRID_COMPACT ? "compact" : "full", (unsigned long)sizeof(struct vigil_grid),
                  (unsigned long)sizeof(struct vigil_grid_ws), (unsigned long)sum);
    if (VIGIL_GRID_COMPACT) {
        /* 3.125 B a cell of state, 2.5 of workspace, under 300 B fixed */
        assert_true(sum <= (size_t)W * H * 45u / 8u + 300u);
        if (W * H <= 4096) {
            assert_true(sum <= 24576u);
        }
    } else {
        assert_true(sum >= (size_t)W * H * 16u);
    }
}

/* What the compact layout cannot hold is refused, leaving g untouched;
 * the full layout accepts it. */
static void compact_refuses_what_it_cannot_hold(void **state)
{
    (void)state;
    static const int algs[3] = {VIGIL_GRID_EC, VIGIL_GRID_PG, VIGIL_GRID_FRONTIER};
    for (int i = 0; i < 4; i++) {
        int alg = i < 3 ? algs[i] : VIGIL_GRID_NC;
        uint16_t d = i < 3 ? 1u : (uint16_t)(VIGIL_GRID_COMPACT ? 256u : 1000u);
        struct vigil_grid_config c = {W, H, NULL, 0, d, (uint8_t)alg, 0, 1, NULL};
        memset(&spare, 0xA5, sizeof spare);
        int rc = vigil_grid_init(&spare, &c, &ws);
        if (VIGIL_GRID_COMPACT) {
            assert_int_equal(rc, VIGIL_ERR_LIMIT);
            assert_string_equal(vigil_strerror(rc), "compile-time limit exceeded");
            for (size_t k = 0; k < sizeof spare; k++) {
                assert_int_equal(((const uint8_t *)&spare)[k], 0xA5);
            }
        } else {
            assert_int_equal(rc, 0);
        }
    }
    /* the largest D the layout holds is accepted */
    struct vigil_grid_config c = {W, H, NULL, 0, VIGIL_GRID_COMPACT ? 255u : 1000u,
                                  VIGIL_GRID_PART, 0, 1, NULL};
    assert_int_equal(vigil_grid_init(&spare, &c, &ws), 0);
}

/* A GRID chunk written as the full layout writes it (u as u16): counts
 * above VIGIL_GRID_U_MAX saturate, the under-visited count stays right,
 * and our own chunk carries the same bytes back. */
static void chunks_read_alike_in_both_layouts(void **state)
{
    (void)state;
    init_alg(&team[0], NULL, 3, VIGIL_GRID_NC, 0);
    uint16_t before = vigil_grid_under(&team[0]);
    uint8_t buf[VIGIL_GRID_PAYLOAD_MAX];
    int n = vigil_grid_chunk_encode(&team[0], 0, buf, sizeof buf);
    assert_true(n > (int)VIGIL_GRID_CHUNK_HDR + 4);
    /* records: u16 per cell (Node Count carries no extra counter) */
    assert_int_equal(n, (int)VIGIL_GRID_CHUNK_HDR + 2 * buf[VIGIL_GRID_HDR + 2]);
    buf[VIGIL_GRID_CHUNK_HDR + 2] = 300 & 0xFF; /* cell 1: 300 visits */
    buf[VIGIL_GRID_CHUNK_HDR + 3] = 300 >> 8;
    buf[VIGIL_GRID_CHUNK_HDR + 4] = 2;          /* cell 2: 2 visits */
    assert_int_equal(vigil_grid_chunk_decode(&team[0], buf, (size_t)n), 2);
    uint16_t want = 300u > VIGIL_GRID_U_MAX ? VIGIL_GRID_U_MAX : 300u;
    assert_int_equal(vigil_grid_visits(&team[0], 1), want);
    assert_int_equal(vigil_grid_visits(&team[0], 2), 2);
    assert_int_equal(vigil_grid_under(&team[0]), before - 1u);
    /* the same chunk again raises nothing */
    assert_int_equal(vigil_grid_chunk_decode(&team[0], buf, (size_t)n), 0);
    uint8_t out[VIGIL_GRID_PAYLOAD_MAX];
    assert_int_equal(vigil_grid_chunk_encode(&team[0], 0, out, sizeof out), n);
    assert_int_equal(out[VIGIL_GRID_CHUNK_HDR + 2] | (out[VIGIL_GRID_CHUNK_HDR + 3] << 8), want);
    assert_int_equal(out[VIGIL_GRID_CHUNK_HDR + 4], 2);
    /* LRTA*'s u* travels as u16 in both layouts, unsaturated */
    init_alg(&team[1], NULL, 1, VIGIL_GRID_LRTA, 1);
    n = vigil_grid_chunk_encode(&team[1], 0, buf, sizeof buf);
    assert_int_equal(n, (int)VIGIL_GRID_CHUNK_HDR + 4 * buf[VIGIL_GRID_HDR + 2]);
    buf[VIGIL_GRID_CHUNK_HDR + 6] = 0x34; /* cell 1: u* = 0x1234 */
    buf[VIGIL_GRID_CHUNK_HDR + 7] = 0x12;
    assert_int_equal(vigil_grid_chunk_decode(&team[1], buf, (size_t)n), 1);
    assert_int_equal(vigil_grid_counter(&team[1], 1, 0), 0x1234);
}

/* Rooms of 7 x 7 behind walls on every eighth row and column, one door a
 * wall segment, and 5 % of the room cells blocked; cells cut off from
 * cell 0 blocked too. */
static void make_map(uint32_t seed)
{
    static uint8_t seen[W * H];
    uint16_t *queue = visits; /* scratch */
    for (int y = 0; y < H; y++) {
        for (int x = 0; x < W; x++) {
            seed = seed * 1664525u + 1013904223u;
            blocked[y * W + x] = (uint8_t)(x % 8 == 7 || y % 8 == 7 || (seed >> 24) < 13u);
        }
    }
    for (int y = 0; y < H; y += 8) {
        for (int x = 0; x < W; x += 8) {
            seed = seed * 1664525u + 1013904223u;
            if (x + 7 < W) {
                blocked[(y + (int)((seed >> 16) % 7u)) * W + x + 7] = 0;
            }
            if (y + 7 < H) {
                blocked[(y + 7) * W + x + (int)((seed >> 8) % 7u)] = 0;
            }
        }
    }
    blocked[0] = 0;
    memset(seen, 0, sizeof seen);
    int head = 0, tail = 0;
    seen[0] = 1;
    queue[tail++] = 0;
    while (head < tail) {
        int c = queue[head++], x = c % W;
        int nb[4] = {c - W, x + 1 < W ? c + 1 : -1, c + W < W * H ? c + W : -1, x > 0 ? c - 1 : -1};
        for (int k = 0; k < 4; k++) {
            if (nb[k] >= 0 && !blocked[nb[k]] && !seen[nb[k]]) {
                seen[nb[k]] = 1;
                queue[tail++] = (uint16_t)nb[k];
            }
        }
    }
    for (int c = 0; c < W * H; c++) {
        blocked[c] = (uint8_t)!seen[c];
    }
}

/* A team on the map, every INTENT heard at once: each move goes to a free
 * neighbour, every free cell is truly visited D times, every UAV ends at
 * the start; returns the largest l_i. */
static long cover(int alg, uint16_t d)
{
    for (int i = 0; i < TEAM; i++) {
        init_alg(&team[i], blocked, d, alg, i);
    }
    memset(visits, 0, sizeof visits);
    visits[0] = 1;
    long decisions = 0;
    int active = TEAM;
    while (active > 0) {
        active = 0;
        for (int i = 0; i < TEAM; i++) {
            uint16_t from = vigil_grid_cell(&team[i]), n = 0xBEEF;
            int searching = vigil_grid_phase(&team[i]) == VIGIL_GRID_SEARCH &&
                            vigil_grid_under(&team[i]) > 0u;
            int rc = vigil_grid_next(&team[i], &ws, &n);
            assert_true(rc == 0 || rc == 1);
            if (rc == 0) {
                int adjacent = 0;
                for (int k = 0; k < 4; k++) {
                    adjacent |= vigil_grid_neighbor(&team[i], from, k) == n;
                }
                assert_true(adjacent);
                visits[n] = (uint16_t)(visits[n] + (searching ? 1u : 0u));
                active++;
            }
            uint8_t buf[VIGIL_GRID_INTENT_LEN];
            int m = vigil_grid_intent_encode(&team[i], buf, sizeof buf);
            for (int j = 0; j < TEAM; j++) {
                if (j != i) {
                    assert_int_equal(vigil_grid_intent_decode(&team[j], buf, (size_t)m), 0);
                }
            }
        }
        decisions++;
        assert_true(decisions < 1000L * W * H * d);
    }
    long maxl = 0, nfree = 0;
    for (int c = 0; c < W * H; c++) {
        if (!blocked[c]) {
            nfree++;
            assert_true(visits[c] >= d);
        }
    }
    for (int i = 0; i < TEAM; i++) {
        assert_int_equal(vigil_grid_phase(&team[i]), VIGIL_GRID_DONE);
        assert_int_equal(vigil_grid_cell(&team[i]), 0);
        long l = (long)vigil_grid_moves(&team[i]);
        maxl = l > maxl ? l : maxl;
    }
    /* the team's moves cover the free cells D times over (less the start) */
    assert_true(maxl * TEAM >= (nfree * d - 1));
    return maxl;
}

static void teams_cover_the_largest_map(void **state)
{
    (void)state;
    static const int algs[4] = {VIGIL_GRID_PART, VIGIL_GRID_NC, VIGIL_GRID_LRTA, VIGIL_GRID_RW};
    static const char *const names[4] = {"PART", "NC", "LRTA*", "RW"};
    make_map(2024u);
    for (int a = 0; a < 4; a++) {
        for (uint16_t d = 1; d <= (algs[a] == VIGIL_GRID_RW ? 1 : 2); d++) {
            long maxl = cover(algs[a], d);
            print_message("%dx%d rooms, %s, M = %d, D = %u: max l_i %ld\n", W, H, names[a], TEAM,
                          d, maxl);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(compact_budget),
        cmocka_unit_test(compact_refuses_what_it_cannot_hold),
        cmocka_unit_test(chunks_read_alike_in_both_layouts),
        cmocka_unit_test(teams_cover_the_largest_map),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
