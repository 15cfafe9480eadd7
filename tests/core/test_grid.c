/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/grid.c: choosers against hand-computed decisions,
 * Algorithm 1 (D visits, trip home), BFS, fusion laws, payload validation,
 * chunk loss / duplication / reordering, shared-memory equivalence and the
 * PatrolGRAPH* table written by tools/baselines/pg_opt. */
#include "vt.h"

#include "vigil/err.h"
#include "vigil/grid.h"
#include "vigil/rng.h"

#include "m1-6-6.p.h"

/* States are large (kB): keep them out of the target's stack. */
static struct vigil_grid ga, gb, gc, gd, ge;
static struct vigil_grid team[6], shadow[6];
static struct vigil_grid_ws ws;

static void init_grid(struct vigil_grid *g, uint16_t w, uint16_t h, const uint8_t *blocked,
                      uint16_t start, uint16_t d, int alg, int id, uint64_t seed,
                      const uint16_t *p)
{
    struct vigil_grid_config c = {w, h, blocked, start, d, (uint8_t)alg, (uint8_t)id, seed, p};
    assert_int_equal(vigil_grid_init(g, &c, &ws), 0);
}

/* Raise u(cell) (and extra counter k) to v by decoding a one-cell chunk. */
static void inject(struct vigil_grid *g, uint16_t cell, uint16_t v, int k, uint16_t xv)
{
    uint8_t b[VIGIL_GRID_PAYLOAD_MAX];
    int nx = g->alg == VIGIL_GRID_PG ? 4 : (g->alg == VIGIL_GRID_LRTA || g->alg == VIGIL_GRID_EC);
    vigil_le32_put(b, VIGIL_BUILD_ID); /* the layout of grid.md, by hand */
    b[4] = g->alg;
    b[5] = (uint8_t)g->w;
    b[6] = (uint8_t)g->h;
    b[7] = 0;
    b[8] = (uint8_t)(cell & 0xFF);
    b[9] = (uint8_t)(cell >> 8);
    b[10] = 1;
    b[11] = (uint8_t)(v & 0xFF);
    b[12] = (uint8_t)(v >> 8);
    for (int i = 0; i < nx; i++) {
        uint16_t val = (i == k) ? xv : 0;
        b[13 + 2 * i] = (uint8_t)(val & 0xFF);
        b[14 + 2 * i] = (uint8_t)(val >> 8);
    }
    assert_true(vigil_grid_chunk_decode(g, b, (size_t)(13 + 2 * nx)) >= 0);
}

static uint16_t step(struct vigil_grid *g)
{
    uint16_t n = 0xBEEF;
    assert_int_equal(vigil_grid_next(g, &ws, &n), 0);
    return n;
}

/* ---- choosers ------------------------------------------------------------ */

static void node_count_picks_least_visited(void **state)
{
    (void)state;
    /* 3x3, start at the centre (4); u(N=1) = 2, u(E=5) = 1, u(S=7) = 1, u(W=3) = 3:
     * Node Count must go E or S, both seen over seeds, never N or W. */
    int seen5 = 0, seen7 = 0;
    for (uint64_t s = 1; s <= 40; s++) {
        init_grid(&ga, 3, 3, NULL, 4, 5, VIGIL_GRID_NC, 0, s, NULL);
        inject(&ga, 1, 2, -1, 0);
        inject(&ga, 5, 1, -1, 0);
        inject(&ga, 7, 1, -1, 0);
        inject(&ga, 3, 3, -1, 0);
        uint16_t n = step(&ga);
        assert_true(n == 5 || n == 7);
        assert_int_equal(vigil_grid_visits(&ga, n), 2); /* raised before moving */
        seen5 += n == 5;
        seen7 += n == 7;
    }
    assert_true(seen5 > 5 && seen7 > 5);
}

static void node_count_respects_blocked_and_degree_one(void **state)
{
    (void)state;
    /* 3x3 with E (5) blocked: u N = 2, S = 2, W = 1 -> W. */
    static const uint8_t b[9] = {0, 0, 0, 0, 0, 1, 0, 0, 0};
    init_grid(&ga, 3, 3, b, 4, 5, VIGIL_GRID_NC, 0, 7, NULL);
    inject(&ga, 1, 2, -1, 0);
    inject(&ga, 7, 2, -1, 0);
    inject(&ga, 3, 1, -1, 0);
    assert_int_equal(step(&ga), 3);
    /* From the corner 0 of a 3x1 corridor (degree 1) the only move is 1, then 2,
     * then D = 1 is met and the UAV flies home 2 -> 1 -> 0. */
    init_grid(&gb, 3, 1, NULL, 0, 1, VIGIL_GRID_NC, 0, 9, NULL);
    assert_int_equal(step(&gb), 1);
    assert_int_equal(step(&gb), 2);
    assert_int_equal(vigil_grid_phase(&gb), VIGIL_GRID_SEARCH);
    assert_int_equal(step(&gb), 1);
    assert_int_equal(vigil_grid_phase(&gb), VIGIL_GRID_HOME);
    assert_int_equal(step(&gb), 0);
    uint16_t n = 99;
    assert_int_equal(vigil_grid_next(&gb, &ws, &n), 1);
    assert_int_equal(n, 0);
    assert_int_equal(vigil_grid_phase(&gb), VIGIL_GRID_DONE);
    assert_int_equal(vigil_grid_moves(&gb), 2);
    assert_int_equal(vigil_grid_home_moves(&gb), 2);
    assert_int_equal(vigil_grid_next(&gb, &ws, &n), 1); /* stays done */
}

static void lrta_hand_computed(void **state)
{
    (void)state;
    /* 1x3 corridor, start 0, D = 2 (hand-computed, no ties arise):
     * 0->1 u*(0)=1; 1->2 u*(1)=1; 2->1 u*(2)=2; 1->0 u*(1)=2; 0->1 u*(0)=3;
     * 1->2 u*(1)=3. Then u = (2, 3, 2): done after 6 moves. */
    static const uint16_t path[6] = {1, 2, 1, 0, 1, 2};
    init_grid(&ga, 3, 1, NULL, 0, 2, VIGIL_GRID_LRTA, 0, 3, NULL);
    for (int i = 0; i < 6; i++) {
        assert_int_equal(step(&ga), path[i]);
    }
    assert_int_equal(vigil_grid_counter(&ga, 0, 0), 3);
    assert_int_equal(vigil_grid_counter(&ga, 1, 0), 3);
    assert_int_equal(vigil_grid_counter(&ga, 2, 0), 2);
    assert_int_equal(vigil_grid_under(&ga), 0);
    assert_int_equal(vigil_grid_moves(&ga), 6);
    step(&ga);
    assert_int_equal(vigil_grid_phase(&ga), VIGIL_GRID_HOME);
}

static int dir_of(const struct vigil_grid *g, uint16_t from, uint16_t to)
{
    for (int k = 0; k < 4; k++) {
        if (vigil_grid_neighbor(g, from, k) == to) {
            return k;
        }
    }
    return -1;
}

static void edge_counting_circular_order(void **state)
{
    (void)state;
    /* Plus-shaped 3x3 (corners blocked): every departure from the centre takes
     * the next open edge in N, E, S, W order after the previous one. */
    static const uint8_t b[9] = {1, 0, 1, 0, 0, 0, 1, 0, 1};
    for (uint64_t s = 1; s <= 4; s++) {
        init_grid(&ga, 3, 3, b, 4, 20, VIGIL_GRID_EC, 0, s, NULL);
        int prev = -1, departures = 0;
        for (int i = 0; i < 60; i++) {
            uint16_t from = vigil_grid_cell(&ga);
            uint16_t n = step(&ga);
            if (from == 4) {
                int d = dir_of(&ga, 4, n);
                if (prev >= 0) {
                    assert_int_equal(d, (prev + 1) % 4);
                }
                prev = d;
                departures++;
                assert_int_equal(vigil_grid_counter(&ga, 4, 0), departures);
            } else {
                assert_int_equal(n, 4); /* leaves have one edge */
            }
        }
        assert_true(departures == 30);
    }
    /* The per-vertex order is a function of the team seed alone: two UAVs with
     * different ids and the same seed leave the centre the same way. */
    init_grid(&ga, 3, 3, b, 4, 2, VIGIL_GRID_EC, 0, 77, NULL);
    init_grid(&gb, 3, 3, b, 4, 2, VIGIL_GRID_EC, 3, 77, NULL);
    assert_int_equal(step(&ga), step(&gb));
}

static void patrolgraph_follows_p(void **state)
{
    (void)state;
    /* Plus-shaped 3x3; at the centre p = N 1/2, E 1/4, S 1/4, W 0; leaves 1.
     * First departure, by hand: dp = k/u - p = (-1/2, -1/4, -1/4, 0) -> N.
     * Afterwards the shares of departures tend to p and W is never taken
     * (some dp is always negative while k(W) = 0). */
    static const uint8_t b[9] = {1, 0, 1, 0, 0, 0, 1, 0, 1};
    static uint16_t p[36];
    memset(p, 0, sizeof p);
    p[4 * 4 + 0] = 16384;
    p[4 * 4 + 1] = 8192;
    p[4 * 4 + 2] = 8192;
    p[4 * 1 + 2] = 32768; /* cell 1: S */
    p[4 * 3 + 1] = 32768; /* cell 3: E */
    p[4 * 5 + 3] = 32768; /* cell 5: W */
    p[4 * 7 + 0] = 32768; /* cell 7: N */
    init_grid(&ga, 3, 3, b, 4, 200, VIGIL_GRID_PG, 0, 5, p);
    assert_int_equal(step(&ga), 1);
    for (int i = 0; i < 400; i++) {
        step(&ga);
    }
    uint32_t kn = vigil_grid_counter(&ga, 4, 0), ke = vigil_grid_counter(&ga, 4, 1);
    uint32_t ks = vigil_grid_counter(&ga, 4, 2), kw = vigil_grid_counter(&ga, 4, 3);
    uint32_t tot = kn + ke + ks + kw;
    assert_int_equal(kw, 0);
    assert_near((double)kn / tot, 0.5, 0.02);
    assert_near((double)ke / tot, 0.25, 0.02);
    assert_near((double)ks / tot, 0.25, 0.02);
    /* Bad tables are rejected: a closed direction with p > 0, a wrong sum. */
    struct vigil_grid_config c = {3, 3, b, 4, 1, VIGIL_GRID_PG, 0, 1, p};
    p[4 * 4 + 3] = 1;
    assert_int_equal(vigil_grid_init(&gb, &c, &ws), VIGIL_OK); /* sum 32769: within 4 */
    p[4 * 4 + 3] = 100;
    assert_int_equal(vigil_grid_init(&gb, &c, &ws), VIGIL_ERR_RANGE);
    p[4 * 4 + 3] = 0;
    p[4 * 0 + 1] = 5; /* blocked corner */
    assert_int_equal(vigil_grid_init(&gb, &c, &ws), VIGIL_ERR_RANGE);
    p[4 * 0 + 1] = 0;
}

static void patrolgraph_uniform_is_randomised_edge_counting(void **state)
{
    (void)state;
    /* p = NULL (uniform): the least used edge is taken, ties at random, so at
     * every cell the edge counts differ by at most one. */
    init_grid(&ga, 4, 4, NULL, 0, 12, VIGIL_GRID_PG, 0, 11, NULL);
    for (int i = 0; i < 300; i++) {
        step(&ga);
        for (uint16_t c = 0; c < 16; c++) {
            int lo = 1 << 30, hi = -1;
            for (int k = 0; k < 4; k++) {
                if (vigil_grid_neighbor(&ga, c, k) != VIGIL_GRID_NONE) {
                    int v = vigil_grid_counter(&ga, c, k);
                    lo = v < lo ? v : lo;
                    hi = v > hi ? v : hi;
                }
            }
            assert_true(hi - lo <= 1);
        }
    }
}

static void pg_opt_table_loads_and_is_used(void **state)
{
    (void)state;
    /* tools/baselines/pg_opt's table for m1-6-6 (6x6, central 2x2 hole), exact solution:
     * the firmware accepts it, and after many visits each cell's departure
     * shares track p_ij. */
    static const uint8_t b[36] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0,
                                  0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    init_grid(&ga, 6, 6, b, 0, 60, VIGIL_GRID_PG, 0, 3, grid_p_m1_6x6);
    int rc = 0;
    uint16_t n;
    for (int i = 0; i < 20000 && rc == 0; i++) {
        rc = vigil_grid_next(&ga, &ws, &n);
        if (vigil_grid_phase(&ga) != VIGIL_GRID_SEARCH) {
            break;
        }
    }
    assert_true(rc >= 0);
    assert_int_equal(vigil_grid_under(&ga), 0);
    for (uint16_t c = 0; c < 36; c++) {
        if (b[c]) {
            continue;
        }
        uint32_t tot = 0;
        for (int k = 0; k < 4; k++) {
            tot += vigil_grid_counter(&ga, c, k);
        }
        for (int k = 0; k < 4; k++) {
            double want = grid_p_m1_6x6[4 * c + k] / 32768.0;
            assert_near((double)vigil_grid_counter(&ga, c, k) / tot, want, 0.06);
        }
    }
}

static void random_walk_stays_on_free_cells(void **state)
{
    (void)state;
    static const uint8_t b[9] = {0, 1, 0, 0, 0, 0, 0, 1, 0};
    init_grid(&ga, 3, 3, b, 4, 50, VIGIL_GRID_RW, 0, 13, NULL);
    int hist[9] = {0};
    for (int i = 0; i < 600; i++) {
        uint16_t from = vigil_grid_cell(&ga);
        uint16_t n = step(&ga);
        assert_true(n < 9 && b[n] == 0);
        assert_true(dir_of(&ga, from, n) >= 0);
        if (from == 4) {
            hist[n]++;
        }
    }
    /* from the centre only E and W are open: about half each */
    assert_true(hist[3] > 0 && hist[5] > 0);
    assert_near((double)hist[3] / (hist[3] + hist[5]), 0.5, 0.12);
}

static void frontier_hand_computed(void **state)
{
    (void)state;
    /* 4x2:  . . . .     start 1. Neighbours: W=0 and S=5 are dead ends (no
     *       @ . @ .     under-visited neighbour of their own), E=2 is not:
     * the first move is W or S. After W, no neighbour of 0 is under-visited:
     * escape. Scores 10 d - h (no teammates): 2 -> 20 - 1, 5 -> 20 - 1,
     * 3 -> 30 - 2, 7 -> 40 - 3; the tie goes to the first in BFS order from 0
     * (E, then S before W): 2. So the UAV claims 2 and steps to 1; there the
     * dead end 5 beats 2. */
    static const uint8_t b[8] = {0, 0, 0, 0, 1, 0, 1, 0};
    int seen_w = 0, seen_s = 0;
    for (uint64_t s = 1; s <= 30; s++) {
        init_grid(&ga, 4, 2, b, 1, 1, VIGIL_GRID_FRONTIER, 0, s, NULL);
        uint16_t n = step(&ga);
        assert_true(n == 0 || n == 5);
        if (n == 0) {
            seen_w++;
            assert_int_equal(step(&ga), 1);
            assert_int_equal(vigil_grid_target(&ga), 2);
            assert_int_equal(step(&ga), 5);
            assert_int_equal(vigil_grid_target(&ga), VIGIL_GRID_NONE);
        } else {
            seen_s++;
        }
    }
    assert_true(seen_w > 3 && seen_s > 3);
}

static void frontier_respects_claims(void **state)
{
    (void)state;
    /* 5x1 corridor, both UAVs at 2, cells 1 and 3 already visited. UAV 0
     * escapes: 0 and 4 tie, BFS order from 2 puts 3 before 1, so it claims 4
     * and steps to 3. UAV 1, having heard that INTENT, claims 0 instead; a
     * copy that did not hear it would also take 4. */
    uint8_t buf[VIGIL_GRID_PAYLOAD_MAX];
    init_grid(&ga, 5, 1, NULL, 2, 1, VIGIL_GRID_FRONTIER, 0, 1, NULL);
    init_grid(&gb, 5, 1, NULL, 2, 1, VIGIL_GRID_FRONTIER, 1, 1, NULL);
    init_grid(&gc, 5, 1, NULL, 2, 1, VIGIL_GRID_FRONTIER, 1, 1, NULL);
    inject(&ga, 1, 1, -1, 0);
    inject(&ga, 3, 1, -1, 0);
    inject(&gb, 1, 1, -1, 0);
    inject(&gb, 3, 1, -1, 0);
    inject(&gc, 1, 1, -1, 0);
    inject(&gc, 3, 1, -1, 0);
    assert_int_equal(step(&ga), 3);
    assert_int_equal(vigil_grid_target(&ga), 4);
    int n = vigil_grid_intent_encode(&ga, buf, sizeof buf);
    assert_int_equal(n, VIGIL_GRID_INTENT_LEN);
    assert_int_equal(vigil_grid_intent_decode(&gb, buf, (size_t)n), 0);
    assert_int_equal(step(&gb), 1);
    assert_int_equal(vigil_grid_target(&gb), 0);
    assert_int_equal(step(&gc), 3);
    assert_int_equal(vigil_grid_target(&gc), 4);
}

/* ---- Algorithm 1, D, home, BFS ------------------------------------------- */

static void d_visits_then_home(void **state)
{
    (void)state;
    for (int alg = 0; alg < VIGIL_GRID_ALG_COUNT; alg++) {
        for (uint16_t d = 1; d <= 3; d++) {
            static const uint8_t b[16] = {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
            init_grid(&ga, 4, 4, b, 0, d, alg, 0, 100u + d, NULL);
            uint32_t sum_before_home = 0;
            int home_dist = -1, rc = 0;
            uint32_t home_steps = 0;
            uint16_t n;
            /* A search move is made only while some cell has u < D, the
             * search never stops while one has, and the trip home is
             * exactly the BFS distance from where the search ended. */
            for (int i = 0; i < 20000; i++) {
                uint16_t under = vigil_grid_under(&ga);
                int phase = vigil_grid_phase(&ga);
                uint16_t from = vigil_grid_cell(&ga);
                rc = vigil_grid_next(&ga, &ws, &n);
                assert_true(rc >= 0);
                if (phase == VIGIL_GRID_SEARCH && under > 0) {
                    /* Algorithm 1 keeps searching while min u < D */
                    assert_int_equal(rc, 0);
                    assert_int_equal(vigil_grid_phase(&ga), VIGIL_GRID_SEARCH);
                }
                if (vigil_grid_phase(&ga) == VIGIL_GRID_SEARCH) {
                    assert_true(under > 0); /* and only then */
                }
                if (phase == VIGIL_GRID_SEARCH && vigil_grid_phase(&ga) != VIGIL_GRID_SEARCH) {
                    /* the loop ends exactly when min u >= D */
                    assert_int_equal(under, 0);
                    home_dist = vigil_grid_distance(&ga, &ws, from, 0);
                    assert_true(home_dist >= 0);
                }
                if (rc == 1) {
                    break;
                }
                home_steps += vigil_grid_phase(&ga) == VIGIL_GRID_HOME;
            }
            assert_int_equal(rc, 1);
            assert_int_equal(vigil_grid_phase(&ga), VIGIL_GRID_DONE);
            assert_true(home_dist >= 0);
            assert_int_equal(home_steps, (uint32_t)home_dist);
            assert_int_equal(vigil_grid_home_moves(&ga), (uint32_t)home_dist);
            for (uint16_t c = 0; c < 16; c++) {
                if (!b[c]) {
                    assert_true(vigil_grid_visits(&ga, c) >= d);
                    sum_before_home += vigil_grid_visits(&ga, c);
                }
            }
            /* every search move raised one u by one; the start counts once */
            assert_int_equal(sum_before_home, vigil_grid_moves(&ga) + 1u);
            assert_int_equal(vigil_grid_cell(&ga), 0);
        }
    }
}

static void home_trip_is_shortest(void **state)
{
    (void)state;
    /* After the search, the trip home takes exactly BFS-distance moves. */
    static const uint8_t b[25] = {0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0,
                                  0, 1, 1, 1, 1, 0, 0, 0, 0, 0};
    for (uint64_t s = 1; s <= 10; s++) {
        init_grid(&ga, 5, 5, b, 0, 1, VIGIL_GRID_NC, 0, s, NULL);
        uint16_t n;
        while (vigil_grid_under(&ga) > 0) {
            step(&ga);
        }
        int dist = vigil_grid_distance(&ga, &ws, vigil_grid_cell(&ga), 0);
        assert_true(dist >= 0);
        int rc;
        while ((rc = vigil_grid_next(&ga, &ws, &n)) == 0) {
        }
        assert_int_equal(rc, 1);
        assert_int_equal((int)vigil_grid_home_moves(&ga), dist);
    }
}

static void bfs_over_a_maze(void **state)
{
    (void)state;
    /* 9x9 serpentine maze: walls leave one gap at alternate ends. */
    static const char *rows[9] = {
        ".........", "@@@@@@@@.", ".........", ".@@@@@@@@", ".........",
        "@@@@@@@@.", ".........", ".@@@@@@@@", "........."};
    static uint8_t b[81];
    for (int y = 0; y < 9; y++) {
        for (int x = 0; x < 9; x++) {
            b[y * 9 + x] = rows[y][x] == '@';
        }
    }
    init_grid(&ga, 9, 9, b, 0, 1, VIGIL_GRID_NC, 0, 1, NULL);
    /* By hand: five rows of 8 moves and four gaps of 2: 48 to the far corner;
     * (0, 2) is 8 + 2 + 8 = 18 away although it is 2 rows below the start. */
    assert_int_equal(vigil_grid_distance(&ga, &ws, 0, 80), 48);
    assert_int_equal(vigil_grid_distance(&ga, &ws, 80, 0), 48);
    assert_int_equal(vigil_grid_distance(&ga, &ws, 0, 0), 0);
    assert_int_equal(vigil_grid_distance(&ga, &ws, 0, 18), 18);
    assert_int_equal(vigil_grid_distance(&ga, &ws, 0, 9), VIGIL_ERR_RANGE); /* blocked */
    /* A disconnected map is refused at init, leaving the state untouched. */
    static uint8_t cut[81];
    memcpy(cut, b, sizeof cut);
    cut[1 * 9 + 8] = 1; /* close the first gap */
    struct vigil_grid_config c = {9, 9, cut, 0, 1, VIGIL_GRID_NC, 0, 1, NULL};
    memcpy(&gb, &ga, sizeof gb);
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_INFEASIBLE);
    assert_memory_equal(&ga, &gb, sizeof ga);
}

static void init_rejects_bad_configs(void **state)
{
    (void)state;
    static const uint8_t b[4] = {0, 1, 0, 0};
    struct vigil_grid_config ok = {2, 2, b, 0, 1, VIGIL_GRID_NC, 0, 1, NULL};
    struct vigil_grid_config c;
    memset(&ga, 0x5A, sizeof ga);
    memcpy(&gb, &ga, sizeof gb);
    assert_int_equal(vigil_grid_init(NULL, &ok, &ws), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_grid_init(&ga, NULL, &ws), VIGIL_ERR_INVAL);
    c = ok; c.w = 0;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_LIMIT);
    c = ok; c.w = VIGIL_GRID_MAX_W + 1;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_LIMIT);
    c = ok; c.start = 1;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_RANGE);
    c = ok; c.start = 4;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_RANGE);
    c = ok; c.d = 0;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_RANGE);
    c = ok; c.d = VIGIL_GRID_MAX_D + 1;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_RANGE);
    c = ok; c.alg = VIGIL_GRID_ALG_COUNT;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_RANGE);
    c = ok; c.id = VIGIL_GRID_MAX_UAVS;
    assert_int_equal(vigil_grid_init(&ga, &c, &ws), VIGIL_ERR_RANGE);
    assert_memory_equal(&ga, &gb, sizeof ga);
    /* A one-cell grid is covered at once: done without moving. */
    struct vigil_grid_config one = {1, 1, NULL, 0, 1, VIGIL_GRID_FRONTIER, 0, 1, NULL};
    uint16_t n = 7;
    assert_int_equal(vigil_grid_init(&ga, &one, &ws), 0);
    assert_int_equal(vigil_grid_next(&ga, &ws, &n), 1);
    assert_int_equal(n, 0);
}

/* ---- fusion ---------------------------------------------------------------- */

/* The replicated knowledge of a copy: counters plus the teammate table with
 * the copy's own entry filled in. */
struct knowledge {
    uint16_t u[64];
    uint16_t x[64][4];
    uint32_t step[VIGIL_GRID_MAX_UAVS];
    uint16_t cell[VIGIL_GRID_MAX_UAVS], target[VIGIL_GRID_MAX_UAVS];
    uint8_t phase[VIGIL_GRID_MAX_UAVS];
    uint16_t under;
};

static void know(const struct vigil_grid *g, struct knowledge *k)
{
    memset(k, 0, sizeof *k);
    memcpy(k->u, g->u, sizeof(g->u[0]) * g->ncells);
    memcpy(k->x, g->x, sizeof(g->x[0]) * g->ncells);
    for (int j = 0; j < VIGIL_GRID_MAX_UAVS; j++) {
        k->step[j] = g->peer_step[j];
        k->cell[j] = g->peer_cell[j];
        k->target[j] = g->peer_target[j];
        k->phase[j] = g->peer_phase[j];
    }
    k->step[g->id] = g->moves + g->home_moves + 1u;
    k->cell[g->id] = g->cur;
    k->target[g->id] = g->target;
    k->phase[g->id] = g->phase;
    k->under = g->nunder;
}

static void assert_same_knowledge(const struct vigil_grid *a, const struct vigil_grid *b)
{
    static struct knowledge ka, kb;
    know(a, &ka);
    know(b, &kb);
    assert_memory_equal(&ka, &kb, sizeof ka);
}

/* A random copy on a 6x5 grid with one blocked cell: random own walk, random
 * counters and random teammate news, all through the public decoders. */
static void random_copy(struct vigil_grid *g, int alg, struct vigil_rng *r, int id)
{
    static const uint8_t b[30] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0,
                                  0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    init_grid(g, 6, 5, b, 0, 4, alg, id, 9, NULL);
    int walk = (int)vigil_rng_below(r, 12);
    for (int i = 0; i < walk; i++) {
        step(g);
    }
    int nx = alg == VIGIL_GRID_PG ? 4 : (alg == VIGIL_GRID_LRTA || alg == VIGIL_GRID_EC);
    for (int i = 0; i < 8; i++) {
        uint16_t c = (uint16_t)vigil_rng_below(r, 30);
        if (c == 8) {
            continue;
        }
        int k = (int)vigil_rng_below(r, 4);
        if (nx == 4 && vigil_grid_neighbor(g, c, k) == VIGIL_GRID_NONE) {
            k = -1;
        }
        inject(g, c, (uint16_t)vigil_rng_below(r, 9), nx == 4 ? k : (nx ? 0 : -1),
               (uint16_t)vigil_rng_below(r, 9));
    }
    /* teammate news: replay a random short walk of another id as intents */
    static struct vigil_grid other;
    init_grid(&other, 6, 5, b, 0, 4, alg, 4 + (int)vigil_rng_below(r, 3), 9, NULL);
    int ow = (int)vigil_rng_below(r, 6);
    for (int i = 0; i < ow; i++) {
        step(&other);
    }
    uint8_t buf[32];
    int n = vigil_grid_intent_encode(&other, buf, sizeof buf);
    assert_int_equal(vigil_grid_intent_decode(g, buf, (size_t)n), 0);
}

static void fusion_laws_random_pairs(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 2024, 1);
    for (int t = 0; t < 1000; t++) {
        int alg = t % VIGIL_GRID_ALG_COUNT;
        random_copy(&ga, alg, &r, 0);
        random_copy(&gb, alg, &r, 1);
        random_copy(&gc, alg, &r, 2);
        /* commutative: a v b == b v a */
        memcpy(&gd, &ga, sizeof gd);
        assert_int_equal(vigil_grid_join(&gd, &gb), 0);
        memcpy(&ge, &gb, sizeof ge);
        assert_int_equal(vigil_grid_join(&ge, &ga), 0);
        assert_same_knowledge(&gd, &ge);
        /* idempotent: (a v b) v b == a v b, a v a == a */
        memcpy(&ge, &gd, sizeof ge);
        assert_int_equal(vigil_grid_join(&ge, &gb), 0);
        assert_memory_equal(&ge, &gd, sizeof ge);
        memcpy(&ge, &ga, sizeof ge);
        assert_int_equal(vigil_grid_join(&ge, &ga), 0);
        assert_memory_equal(&ge, &ga, sizeof ge);
        /* associative: (a v b) v c == a v (b v c) */
        assert_int_equal(vigil_grid_join(&gd, &gc), 0);
        memcpy(&ge, &gb, sizeof ge);
        assert_int_equal(vigil_grid_join(&ge, &gc), 0);
        static struct vigil_grid gf;
        memcpy(&gf, &ga, sizeof gf);
        assert_int_equal(vigil_grid_join(&gf, &ge), 0);
        /* compare as copies held by the same UAV */
        assert_memory_equal(gd.u, gf.u, sizeof gd.u);
        assert_memory_equal(gd.x, gf.x, sizeof gd.x);
        assert_memory_equal(gd.peer_step, gf.peer_step, sizeof gd.peer_step);
        assert_memory_equal(gd.peer_cell, gf.peer_cell, sizeof gd.peer_cell);
        assert_memory_equal(gd.peer_target, gf.peer_target, sizeof gd.peer_target);
        assert_int_equal(gd.nunder, gf.nunder);
        /* monotone: the join dominates both inputs */
        for (int c = 0; c < 30; c++) {
            assert_true(gd.u[c] >= ga.u[c] && gd.u[c] >= gb.u[c]);
        }
    }
    /* Mismatched shapes or algorithms are refused, dst untouched. */
    init_grid(&ga, 6, 5, NULL, 0, 4, VIGIL_GRID_NC, 0, 9, NULL);
    init_grid(&gb, 6, 5, NULL, 0, 4, VIGIL_GRID_EC, 1, 9, NULL);
    memcpy(&gc, &ga, sizeof gc);
    assert_int_equal(vigil_grid_join(&ga, &gb), VIGIL_ERR_INVAL);
    assert_memory_equal(&ga, &gc, sizeof ga);
}

static void chunks_survive_loss_duplication_reordering(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 99, 3);
    for (int alg = 0; alg < VIGIL_GRID_ALG_COUNT; alg++) {
        /* PG* records are 10 bytes: a 16x16 grid needs several chunks */
        init_grid(&ga, 16, 16, NULL, 0, 3, alg, 0, 5, NULL);
        init_grid(&gb, 16, 16, NULL, 0, 3, alg, 1, 5, NULL);
        uint16_t nch = vigil_grid_chunk_count(&ga);
        assert_true(nch >= 1);
        static uint8_t bufs[64][VIGIL_GRID_PAYLOAD_MAX];
        int lens[64];
        assert_true(nch <= 64);
        for (int round = 0; round < 200; round++) {
            if (round < 60) {
                for (int i = 0; i < 5; i++) {
                    step(&ga);
                }
            }
            /* one pass of the round-robin, through a faulty channel */
            int n = 0;
            for (int i = 0; i < nch; i++) {
                uint16_t idx = vigil_grid_sync_next(&ga);
                lens[n] = vigil_grid_chunk_encode(&ga, idx, bufs[n], VIGIL_GRID_PAYLOAD_MAX);
                assert_true(lens[n] > 0 && lens[n] <= VIGIL_GRID_PAYLOAD_MAX);
                n++;
            }
            for (int i = n - 1; i > 0; i--) { /* shuffle */
                int j = (int)vigil_rng_below(&r, (uint32_t)i + 1u);
                uint8_t tmp[VIGIL_GRID_PAYLOAD_MAX];
                int tl = lens[i];
                memcpy(tmp, bufs[i], VIGIL_GRID_PAYLOAD_MAX);
                memcpy(bufs[i], bufs[j], VIGIL_GRID_PAYLOAD_MAX);
                memcpy(bufs[j], tmp, VIGIL_GRID_PAYLOAD_MAX);
                lens[i] = lens[j];
                lens[j] = tl;
            }
            for (int i = 0; i < n; i++) {
                uint32_t fate = vigil_rng_below(&r, 10);
                int times = fate < 4 ? 0 : (fate < 7 ? 1 : 2); /* 40% lost, 30% twice */
                for (int k = 0; k < times; k++) {
                    assert_true(vigil_grid_chunk_decode(&gb, bufs[i], (size_t)lens[i]) >= 0);
                }
            }
            /* never ahead of the source: no corruption */
            for (uint16_t c = 0; c < 256; c++) {
                assert_true(gb.u[c] <= ga.u[c]);
                for (int k = 0; k < 4; k++) {
                    assert_true(gb.x[c][k] <= ga.x[c][k]);
                }
            }
            if (round >= 60 && vigil_grid_same_counters(&ga, &gb)) {
                break;
            }
        }
        assert_true(vigil_grid_same_counters(&ga, &gb));
        assert_int_equal(vigil_grid_under(&ga), vigil_grid_under(&gb));
    }
}

static void decoders_validate_and_never_change_state_on_failure(void **state)
{
    (void)state;
    static const uint8_t b[16] = {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    init_grid(&ga, 4, 4, b, 0, 2, VIGIL_GRID_PG, 0, 1, NULL);
    for (int i = 0; i < 7; i++) {
        step(&ga);
    }
    init_grid(&gb, 4, 4, b, 0, 2, VIGIL_GRID_PG, 1, 1, NULL);
    uint8_t good[VIGIL_GRID_PAYLOAD_MAX], bad[VIGIL_GRID_PAYLOAD_MAX + 4];
    int n = vigil_grid_chunk_encode(&ga, 0, good, sizeof good);
    assert_int_equal(n, 11 + 16 * 10);
    assert_int_equal(vigil_grid_chunk_encode(&ga, 1, good, sizeof good), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_grid_chunk_encode(&ga, 0, good, 20), VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_le32_get(good), VIGIL_BUILD_ID);
    memcpy(&gc, &gb, sizeof gc);
#define EXPECT_CHUNK(mutate, len, code)                                   \
    do {                                                                  \
        memcpy(bad, good, (size_t)n);                                     \
        mutate;                                                           \
        assert_int_equal(vigil_grid_chunk_decode(&gb, bad, (len)), code); \
        assert_memory_equal(&gb, &gc, sizeof gb);                         \
    } while (0)
    /* another build: refused whatever follows, even at another length */
    EXPECT_CHUNK(bad[0] ^= 1, (size_t)n, VIGIL_ERR_MISMATCH);
    EXPECT_CHUNK(bad[2] ^= 0x80, (size_t)n, VIGIL_ERR_MISMATCH); /* limits hash */
    EXPECT_CHUNK(bad[1] ^= 1, 5, VIGIL_ERR_MISMATCH);            /* protocol major */
    EXPECT_CHUNK(bad[3] = (uint8_t)(bad[3] + 1), (size_t)n + 4, VIGIL_ERR_MISMATCH);
    EXPECT_CHUNK(bad[4] = VIGIL_GRID_NC, (size_t)n, VIGIL_ERR_KIND);
    EXPECT_CHUNK(bad[5] = 5, (size_t)n, VIGIL_ERR_KIND);
    EXPECT_CHUNK(bad[7] = VIGIL_GRID_MAX_UAVS, (size_t)n, VIGIL_ERR_ID);
    EXPECT_CHUNK((void)0, (size_t)n - 1, VIGIL_ERR_LENGTH);
    EXPECT_CHUNK((void)0, 3, VIGIL_ERR_LENGTH);
    EXPECT_CHUNK((void)0, 10, VIGIL_ERR_LENGTH);
    EXPECT_CHUNK(bad[10] = 15, (size_t)n, VIGIL_ERR_LENGTH);
    EXPECT_CHUNK(bad[8] = 1, (size_t)n, VIGIL_ERR_RANGE);             /* cells 1..16 */
    EXPECT_CHUNK(bad[11 + 5 * 10] = 1, (size_t)n, VIGIL_ERR_RANGE);   /* blocked cell 5 */
    EXPECT_CHUNK(bad[11 + 0 * 10 + 2] = 1, (size_t)n, VIGIL_ERR_RANGE); /* cell 0, N closed */
    assert_true(vigil_grid_chunk_decode(&gb, good, (size_t)n) > 0);
    assert_true(vigil_grid_same_counters(&ga, &gb));
    assert_int_equal(vigil_grid_chunk_decode(&gb, good, (size_t)n), 0); /* idempotent */

    /* INTENT */
    uint8_t it[VIGIL_GRID_INTENT_LEN], bi[VIGIL_GRID_INTENT_LEN + 1];
    assert_int_equal(vigil_grid_intent_encode(&ga, it, 5), VIGIL_ERR_NOSPC);
    int m = vigil_grid_intent_encode(&ga, it, sizeof it);
    assert_int_equal(m, VIGIL_GRID_INTENT_LEN);
    init_grid(&gb, 4, 4, b, 0, 2, VIGIL_GRID_PG, 1, 1, NULL);
    memcpy(&gc, &gb, sizeof gc);
#define EXPECT_INTENT(mutate, len, code)                                   \
    do {                                                                   \
        memcpy(bi, it, sizeof it);                                         \
        mutate;                                                            \
        assert_int_equal(vigil_grid_intent_decode(&gb, bi, (len)), code);  \
        assert_memory_equal(&gb, &gc, sizeof gb);                          \
    } while (0)
    EXPECT_INTENT((void)0, sizeof it - 1, VIGIL_ERR_LENGTH);
    EXPECT_INTENT((void)0, sizeof it + 1, VIGIL_ERR_LENGTH);
    EXPECT_INTENT(bi[0] ^= 1, sizeof it, VIGIL_ERR_MISMATCH);
    EXPECT_INTENT(bi[1] ^= 1, sizeof it - 3, VIGIL_ERR_MISMATCH); /* old length too */
    EXPECT_INTENT(bi[3] ^= 0x10, sizeof it, VIGIL_ERR_MISMATCH);
    EXPECT_INTENT(bi[6] = 3, sizeof it, VIGIL_ERR_KIND);
    EXPECT_INTENT(bi[7] = 200, sizeof it, VIGIL_ERR_ID);
    EXPECT_INTENT(bi[8] = 3, sizeof it, VIGIL_ERR_RANGE);              /* phase */
    EXPECT_INTENT((bi[15] = 5, bi[16] = 0), sizeof it, VIGIL_ERR_RANGE); /* to blocked */
    EXPECT_INTENT((bi[13] = 99, bi[14] = 0), sizeof it, VIGIL_ERR_RANGE); /* from outside */
    EXPECT_INTENT(bi[19] = 7, sizeof it, VIGIL_ERR_RANGE);             /* dir */
    EXPECT_INTENT((bi[19] = 255), sizeof it, VIGIL_ERR_RANGE);         /* to != from */
    EXPECT_INTENT((bi[22] = 5, bi[23] = 0), sizeof it, VIGIL_ERR_RANGE); /* target blocked */
    assert_int_equal(vigil_grid_intent_decode(&gb, it, sizeof it), 0);
    assert_int_equal(vigil_grid_visits(&gb, vigil_grid_cell(&ga)),
                     vigil_grid_visits(&ga, vigil_grid_cell(&ga)));

    /* Random mutations: each either decodes or leaves the copy untouched. */
    struct vigil_rng r;
    vigil_rng_seed(&r, 5, 5);
    for (int t = 0; t < 3000; t++) {
        memcpy(&gc, &gb, sizeof gc);
        int chunk = t & 1;
        size_t len = chunk ? (size_t)n : sizeof it;
        memcpy(bad, chunk ? good : it, len);
        int flips = 1 + (int)vigil_rng_below(&r, 3);
        for (int f = 0; f < flips; f++) {
            bad[vigil_rng_below(&r, (uint32_t)len)] = (uint8_t)vigil_rng_next(&r);
        }
        if (vigil_rng_below(&r, 4) == 0) {
            len = vigil_rng_below(&r, (uint32_t)len + 2u);
        }
        int rc = chunk ? vigil_grid_chunk_decode(&gb, bad, len)
                       : vigil_grid_intent_decode(&gb, bad, len);
        if (rc < 0) {
            assert_memory_equal(&gb, &gc, sizeof gb);
        }
    }
}

/* ---- distributed == shared memory ------------------------------------------ */

static void immediate_delivery_matches_shared_memory(void **state)
{
    (void)state;
    /* Reference: the paper's global memory, emulated by copying one set of
     * counters into each UAV before it decides and back after. Distributed:
     * every UAV has its own copy and hears every INTENT at once. Same seeds,
     * same decisions, same counters. */
    static const uint8_t b[36] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0,
                                  0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    static uint16_t gu[36], gx[36][4];
    static const int algs[5] = {VIGIL_GRID_NC, VIGIL_GRID_LRTA, VIGIL_GRID_EC, VIGIL_GRID_PG,
                                VIGIL_GRID_RW};
    for (int ai = 0; ai < 5; ai++) {
        for (uint64_t seed = 1; seed <= 6; seed++) {
            const int M = 3;
            for (int i = 0; i < M; i++) {
                init_grid(&team[i], 6, 6, b, 0, 2, algs[ai], i, seed,
                          algs[ai] == VIGIL_GRID_PG ? grid_p_m1_6x6 : NULL);
                memcpy(&shadow[i], &team[i], sizeof team[i]);
            }
            memcpy(gu, team[0].u, sizeof gu);
            memcpy(gx, team[0].x, sizeof gx);
            int active = M;
            for (int t = 0; t < 2000 && active > 0; t++) {
                active = 0;
                for (int i = 0; i < M; i++) {
                    /* shared memory */
                    memcpy(shadow[i].u, gu, sizeof gu);
                    memcpy(shadow[i].x, gx, sizeof gx);
                    uint16_t under = 0;
                    for (int c = 0; c < 36; c++) {
                        under = (uint16_t)(under + (!b[c] && gu[c] < 2));
                    }
                    shadow[i].nunder = under;
                    uint16_t ns, nd;
                    int rs = vigil_grid_next(&shadow[i], &ws, &ns);
                    memcpy(gu, shadow[i].u, sizeof gu);
                    memcpy(gx, shadow[i].x, sizeof gx);
                    /* distributed */
                    int rd = vigil_grid_next(&team[i], &ws, &nd);
                    assert_int_equal(rs, rd);
                    assert_int_equal(ns, nd);
                    if (rd == 0) {
                        active++;
                    }
                    uint8_t buf[32];
                    int n = vigil_grid_intent_encode(&team[i], buf, sizeof buf);
                    for (int j = 0; j < M; j++) {
                        if (j != i) {
                            assert_int_equal(vigil_grid_intent_decode(&team[j], buf, (size_t)n), 0);
                        }
                    }
                }
            }
            assert_int_equal(active, 0);
            for (int i = 0; i < M; i++) {
                assert_memory_equal(team[i].u, gu, sizeof gu);
                assert_memory_equal(team[i].x, gx, sizeof gx);
                assert_int_equal(vigil_grid_phase(&team[i]), VIGIL_GRID_DONE);
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(node_count_picks_least_visited),
        cmocka_unit_test(node_count_respects_blocked_and_degree_one),
        cmocka_unit_test(lrta_hand_computed),
        cmocka_unit_test(edge_counting_circular_order),
        cmocka_unit_test(patrolgraph_follows_p),
        cmocka_unit_test(patrolgraph_uniform_is_randomised_edge_counting),
        cmocka_unit_test(pg_opt_table_loads_and_is_used),
        cmocka_unit_test(random_walk_stays_on_free_cells),
        cmocka_unit_test(frontier_hand_computed),
        cmocka_unit_test(frontier_respects_claims),
        cmocka_unit_test(d_visits_then_home),
        cmocka_unit_test(home_trip_is_shortest),
        cmocka_unit_test(bfs_over_a_maze),
        cmocka_unit_test(init_rejects_bad_configs),
        cmocka_unit_test(fusion_laws_random_pairs),
        cmocka_unit_test(chunks_survive_loss_duplication_reordering),
        cmocka_unit_test(decoders_validate_and_never_change_state_on_failure),
        cmocka_unit_test(immediate_delivery_matches_shared_memory),
    };
    return cmocka_run_group_tests_name("grid", tests, NULL, NULL);
}
