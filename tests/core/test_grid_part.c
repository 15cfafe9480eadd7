/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/grid_part.c, the partition chooser (VIGIL_GRID_PART):
 * the tie rule for a neighbour two UAVs are equally near, a dead end taken
 * before a less visited cell when D >= 2, a team that starts on one cell
 * and splits, a teammate's claimed target left alone, and whole teams
 * covering open and walled grids D times, within a stated factor of the
 * lower bound on an open grid. */
#include "vt.h"

#include <string.h>

#include "vigil/err.h"
#include "vigil/grid.h"

/* States are large (kB): keep them out of the target's stack. */
static struct vigil_grid ga, gb, gc;
static struct vigil_grid team[8];
static struct vigil_grid_ws ws;

static void init_grid(struct vigil_grid *g, uint16_t w, uint16_t h, const uint8_t *blocked,
                      uint16_t start, uint16_t d, int id, uint64_t seed)
{
    struct vigil_grid_config c = {w, h, blocked, start, d, VIGIL_GRID_PART, (uint8_t)id,
                                  seed, NULL};
    assert_int_equal(vigil_grid_init(g, &c, &ws), 0);
}

static uint16_t step(struct vigil_grid *g)
{
    uint16_t n = 0xBEEF;
    assert_int_equal(vigil_grid_next(g, &ws, &n), 0);
    return n;
}

/* from hears to's latest INTENT */
static void tell(const struct vigil_grid *from, struct vigil_grid *to)
{
    uint8_t buf[VIGIL_GRID_INTENT_LEN];
    int n = vigil_grid_intent_encode(from, buf, sizeof buf);
    assert_int_equal(n, VIGIL_GRID_INTENT_LEN);
    assert_int_equal(vigil_grid_intent_decode(to, buf, (size_t)n), 0);
}

/* Raise cell c of g's copy to at least v visits through a GRID chunk (no
 * teammate is heard of: a chunk carries counters only). */
static void visit_to(struct vigil_grid *g, uint16_t c, uint16_t v)
{
    uint8_t buf[VIGIL_GRID_PAYLOAD_MAX];
    memcpy(&gc, g, sizeof gc);
    gc.u[c] = gc.u[c] > v ? gc.u[c] : v;
    for (uint16_t i = 0; i < vigil_grid_chunk_count(&gc); i++) {
        int n = vigil_grid_chunk_encode(&gc, i, buf, sizeof buf);
        assert_true(n > 0);
        assert_true(vigil_grid_chunk_decode(g, buf, (size_t)n) >= 0);
    }
    assert_true(vigil_grid_visits(g, c) >= v);
}

static void visit(struct vigil_grid *g, uint16_t c) { visit_to(g, c, 1); }

static void tie_goes_to_the_lower_id(void **state)
{
    (void)state;
    /* 6x1 corridor: UAV 0 at 1, UAV 1 at 3; cells 1 and 3 visited. Cell 2
     * is a dead end (both its neighbours visited) that the local key would
     * take first, but UAV 0 is as near to it as UAV 1 and the tie goes to
     * the lower id: UAV 1 steps to 4. A UAV 1 that never heard of UAV 0
     * takes 2, and so does UAV 0 itself, for whom 2 is a dead end it owns. */
    init_grid(&ga, 6, 1, NULL, 1, 1, 0, 5);
    init_grid(&gb, 6, 1, NULL, 3, 1, 1, 5);
    visit(&gb, 1);
    tell(&ga, &gb);
    assert_int_equal(vigil_grid_team(&gb), 2);
    assert_int_equal(step(&gb), 4);

    init_grid(&gb, 6, 1, NULL, 3, 1, 1, 5);
    visit(&gb, 1);
    assert_int_equal(step(&gb), 2);

    init_grid(&gb, 6, 1, NULL, 3, 1, 1, 5);
    visit(&ga, 0);
    tell(&gb, &ga);
    assert_int_equal(step(&ga), 2);
    assert_int_equal(vigil_grid_target(&ga), VIGIL_GRID_NONE); /* a local step */
}

static void dead_end_before_fewer_visits(void **state)
{
    (void)state;
    /* 5x1 corridor, D = 3, one UAV on cell 2 with cells 0 and 2 done:
     * cell 1 (2 visits) is a dead end, cell 3 (none) leads on to cell 4.
     * The dead end goes first, though it has the more visits: leaving it
     * would cost a trip back. */
    init_grid(&ga, 5, 1, NULL, 2, 3, 0, 9);
    visit_to(&ga, 0, 3);
    visit_to(&ga, 1, 2);
    visit_to(&ga, 2, 3);
    assert_int_equal(step(&ga), 1);
    assert_int_equal(vigil_grid_visits(&ga, 1), 3);
    /* with cell 0 still open, cell 1 is no dead end: the key then
     * compares the distance from the start (equal) and the visits */
    init_grid(&ga, 5, 1, NULL, 2, 3, 0, 9);
    visit_to(&ga, 1, 2);
    visit_to(&ga, 2, 3);
    assert_int_equal(step(&ga), 3);
}

static void team_on_one_cell_splits(void **state)
{
    (void)state;
    /* 9x1 corridor, both UAVs start at 4. Whichever way UAV 0 goes, UAV 1,
     * having heard it, goes the other way; every later move of each stays
     * on its own side until the corridor is covered. */
    for (uint64_t seed = 1; seed <= 8; seed++) {
        init_grid(&ga, 9, 1, NULL, 4, 1, 0, seed);
        init_grid(&gb, 9, 1, NULL, 4, 1, 1, seed);
        uint16_t a = step(&ga);
        tell(&ga, &gb);
        uint16_t b = step(&gb);
        tell(&gb, &ga);
        assert_true((a == 3 && b == 5) || (a == 5 && b == 3));
        for (int t = 0; t < 3; t++) {
            uint16_t a2 = step(&ga);
            tell(&ga, &gb);
            uint16_t b2 = step(&gb);
            tell(&gb, &ga);
            assert_true(a < 4 ? a2 < a : a2 > a);
            assert_true(b < 4 ? b2 < b : b2 > b);
            a = a2;
            b = b2;
        }
        assert_int_equal(vigil_grid_under(&ga), 0);
        assert_int_equal(vigil_grid_under(&gb), 0);
        assert_int_equal(vigil_grid_moves(&ga), 4);
        assert_int_equal(vigil_grid_moves(&gb), 4);
    }
}

static void claimed_target_is_left_alone(void **state)
{
    (void)state;
    /* 7x3 ring (row 1 blocked but for its ends, cells 7 and 13):
     *     0  1  2  3  4  5  6
     *     7  @  @  @  @  @ 13
     *    14 15 16 17 18 19 20
     * Both UAVs at 0, cells 1..7 visited: no under-visited neighbour. UAV 0,
     * alone in its copy, owns everything and claims 14 (10 d - h = 18, the
     * least), stepping to 7. UAV 1 hears it: 14 is claimed and nearer to
     * UAV 0, and of the rest only 13 is nearer to UAV 1 (7 edges against
     * 8), so it claims 13 and steps to 1. A UAV 1 that did not hear
     * follows UAV 0. */
    static const uint8_t b[21] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 0,
                                  0, 0, 0, 0, 0, 0, 0};
    init_grid(&ga, 7, 3, b, 0, 1, 0, 3);
    init_grid(&gb, 7, 3, b, 0, 1, 1, 3);
    for (uint16_t c = 1; c <= 7; c++) {
        visit(&ga, c);
        visit(&gb, c);
    }
    memcpy(&gc, &gb, sizeof gc);
    assert_int_equal(step(&ga), 7);
    assert_int_equal(vigil_grid_target(&ga), 14);
    tell(&ga, &gb);
    assert_int_equal(step(&gb), 1);
    assert_int_equal(vigil_grid_target(&gb), 13);
    struct vigil_grid *deaf = &ga; /* reuse: ga's part is done */
    memcpy(deaf, &gc, sizeof *deaf);
    assert_int_equal(step(deaf), 7);
    assert_int_equal(vigil_grid_target(deaf), 14);
}

/* A team with every INTENT heard at once covers the grid D times and
 * comes home; on the open 16 x 16 grid with 4 UAVs, D = 1, the longest
 * search is within 1.25 x LB = ceil((F - 1) / M) (the bench-grid figure
 * for this case is 1.11). */
static long cover(uint16_t w, uint16_t h, const uint8_t *b, int m, uint16_t d, uint64_t seed)
{
    uint16_t start = 0;
    while (b != NULL && b[start]) {
        start++;
    }
    for (int i = 0; i < m; i++) {
        init_grid(&team[i], w, h, b, start, d, i, seed);
    }
    int active = m;
    long maxl = 0;
    for (int t = 0; t < 100000 && active > 0; t++) {
        active = 0;
        for (int i = 0; i < m; i++) {
            uint16_t n;
            int rc = vigil_grid_next(&team[i], &ws, &n);
            assert_true(rc == 0 || rc == 1);
            active += rc == 0;
            for (int j = 0; j < m; j++) {
                if (j != i) {
                    tell(&team[i], &team[j]);
                }
            }
        }
    }
    assert_int_equal(active, 0);
    for (int i = 0; i < m; i++) {
        assert_int_equal(vigil_grid_phase(&team[i]), VIGIL_GRID_DONE);
        assert_int_equal(vigil_grid_cell(&team[i]), start);
        assert_int_equal(vigil_grid_under(&team[i]), 0);
        for (uint16_t c = 0; c < w * h; c++) {
            if (b == NULL || !b[c]) {
                assert_true(vigil_grid_visits(&team[i], c) >= d);
            }
        }
        maxl = (long)vigil_grid_moves(&team[i]) > maxl ? (long)vigil_grid_moves(&team[i]) : maxl;
    }
    return maxl;
}

static void teams_cover_and_come_home(void **state)
{
    (void)state;
    /* 12 x 12 rooms: walls on rows and columns 4 and 8, a door in each
     * wall segment */
    static uint8_t rooms[144];
    memset(rooms, 0, sizeof rooms);
    for (int i = 0; i < 12; i++) {
        rooms[4 * 12 + i] = rooms[8 * 12 + i] = 1;
        rooms[i * 12 + 4] = rooms[i * 12 + 8] = 1;
    }
    for (int k = 0; k < 3; k++) {
        rooms[4 * 12 + 4 * k + 1] = rooms[8 * 12 + 4 * k + 2] = 0;
        rooms[(4 * k + 1) * 12 + 4] = rooms[(4 * k + 2) * 12 + 8] = 0;
    }
    for (int m = 1; m <= 8; m += 3) {
        for (uint16_t d = 1; d <= 3; d++) {
            (void)cover(12, 12, rooms, m, d, 7u + (uint64_t)m);
            (void)cover(9, 7, NULL, m, d, 11u);
        }
    }
    long lb = (16 * 16 - 1 + 3) / 4;
    long maxl = cover(16, 16, NULL, 4, 1, 1000);
    print_message("PART, open 16 x 16, M = 4, D = 1: max l_i %ld, LB %ld\n", maxl, lb);
    assert_true(maxl * 100 <= lb * 125);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tie_goes_to_the_lower_id),
        cmocka_unit_test(dead_end_before_fewer_visits),
        cmocka_unit_test(team_on_one_cell_splits),
        cmocka_unit_test(claimed_target_is_left_alone),
        cmocka_unit_test(teams_cover_and_come_home),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
