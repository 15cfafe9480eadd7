/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/agent.c on a grid search mission: a team of three
 * covers a grid with a hole and returns home, over a clean radio, a lossy
 * one and none, with every choice of the next cell. */
#include "vt.h"
#include "vigil/agent.h"
#include "vigil/err.h"

/* Grid mission: three agents on a 6 x 6 grid with two blocked cells, all
 * frames to all (optionally dropping some), flying 1 m cells at 1 m/s. */
struct grid_run {
    uint32_t done_ms;      /* all three DONE, at home */
    unsigned sent, lost;   /* frames sent to a teammate / of those, dropped */
    unsigned moves;        /* search moves of the team (sum over copies) */
    unsigned dup_visits;   /* cell entries beyond the first, from the poses */
};

/* Three agents search a 6x6 grid with a 2-cell hole (1 m cells, 1 m/s)
 * over a radio that drops drop_percent % of the frames to each teammate.
 * The GRID chunk period (beacon_ms, 3 s) is longer than a cell's flight
 * (1 s), so a lost INTENT leaves teammates deciding on stale counters for
 * up to three decisions. Returns 1 when all three are home and DONE, with
 * every free cell really flown over (from the poses, not the counters). */
static int grid_team(uint8_t alg, unsigned drop_percent, struct grid_run *out)
{
    static struct vigil_agent ag[3];
    uint8_t blocked[36] = {0};
    blocked[14] = blocked[21] = 1;
    struct vigil_agent_grid at;
    memset(&at, 0, sizeof at);
    memset(out, 0, sizeof *out);
    at.grid.w = 6;
    at.grid.h = 6;
    at.grid.blocked = blocked;
    at.grid.start = 0;
    at.grid.d = 1;
    at.grid.alg = alg;
    at.grid.seed = 5;
    at.cell = 1.0f;
    struct vigil_pose pose[3];
    int last_cell[3];
    unsigned entries[36] = {0};
    for (int i = 0; i < 3; i++) {
        struct vigil_agent_cfg c;
        memset(&c, 0, sizeof c);
        c.id = (uint16_t)(i + 1);
        c.mission = VIGIL_MISSION_GRID;
        c.vmax = 1.0f;
        c.z = 5.0f;
        c.rcomm = 100.0f;
        c.grid = &at;
        c.s0 = -1.0f;
        c.beacon_ms = 3000u;
        c.info_ms = 1000u;
        c.contact_ms = 9000u;
        int rc = vigil_agent_init(&ag[i], &c);
        if (rc != 0) {
            return rc;
        }
        pose[i] = (struct vigil_pose){0.5f, 0.5f, 5.0f};
        last_cell[i] = 0;
    }
    entries[0] = 1; /* the start, where all three stand */
    struct vigil_rng r;
    vigil_rng_seed(&r, 99u, drop_percent);
    for (uint32_t now = 0; now < 600000u; now += 100u) {
        int finished = 0;
        for (int i = 0; i < 3; i++) {
            struct vigil_cmd cmd;
            assert_int_equal(vigil_agent_step(&ag[i], now, &pose[i], &cmd), 0);
            finished += cmd.mode == VIGIL_CMD_DONE;
            float dx = cmd.x - pose[i].x, dy = cmd.y - pose[i].y, d = hypotf(dx, dy);
            float step = cmd.speed * 0.1f;
            if (d <= step) {
                pose[i].x = cmd.x;
                pose[i].y = cmd.y;
            } else {
                pose[i].x += dx / d * step;
                pose[i].y += dy / d * step;
            }
            int cx = (int)floorf(pose[i].x), cy = (int)floorf(pose[i].y);
            assert_true(cx >= 0 && cx < 6 && cy >= 0 && cy < 6);
            int cell = cy * 6 + cx;
            assert_false(blocked[cell]); /* never over the hole */
            if (cell != last_cell[i]) {
                out->dup_visits += entries[cell] > 0;
                entries[cell]++;
                last_cell[i] = cell;
            }
            uint8_t buf[VIGIL_FRAME_MAX];
            int n;
            while ((n = vigil_agent_tx(&ag[i], buf, sizeof buf, now)) > 0) {
                for (int j = 0; j < 3; j++) {
                    if (j == i) {
                        continue;
                    }
                    out->sent++;
                    if (vigil_rng_below(&r, 100u) >= drop_percent) {
                        assert_int_equal(vigil_agent_rx(&ag[j], buf, (size_t)n, now), 0);
                    } else {
                        out->lost++;
                    }
                }
            }
            assert_int_equal(n, 0);
        }
        if (finished == 3) {
            out->done_ms = now;
            for (int i = 0; i < 3; i++) {
                const struct vigil_grid *g = vigil_agent_grid(&ag[i]);
                assert_non_null(g);
                assert_int_equal(vigil_grid_cell(g), 0); /* home */
                assert_near(pose[i].x, 0.5f, 1e-4f);
                assert_near(pose[i].y, 0.5f, 1e-4f);
                out->moves += (unsigned)vigil_grid_moves(g);
            }
            /* every free cell was really flown over by someone */
            for (uint16_t c = 0; c < 36; c++) {
                if (!blocked[c]) {
                    assert_true(entries[c] >= 1);
                }
            }
            return 1;
        }
    }
    return 0;
}

/* The same search without loss, with 30 % loss, and with no radio at all.
 * The loss must bite (with a GRID period shorter than a cell's flight the
 * full state would reach every teammate twice per cell and a lossy run
 * would match the clean one): the lossy run loses frames and differs from
 * the clean one (done time or moves), and still completes, home, with
 * every cell flown; and the team must still beat three UAVs that hear
 * nothing (fusion survives loss), which fails if GRID or INTENT payloads
 * are not merged. */
static void grid_mission_covers_and_returns_home(void **state)
{
    (void)state;
    int differs = 0;
    for (uint8_t alg = VIGIL_GRID_NC; alg < VIGIL_GRID_ALG_COUNT; alg++) {
        struct grid_run clean, lossy, deaf;
        if (VIGIL_GRID_COMPACT && (alg == VIGIL_GRID_EC || alg == VIGIL_GRID_PG ||
                                   alg == VIGIL_GRID_FRONTIER)) {
            /* the compact layout cannot hold their counters (grid.h) */
            assert_int_equal(grid_team(alg, 0, &clean), VIGIL_ERR_LIMIT);
            continue;
        }
        assert_int_equal(grid_team(alg, 0, &clean), 1);
        assert_int_equal(grid_team(alg, 30, &lossy), 1);
        /* a deaf random walk may outlast the 600 s budget; it proves nothing */
        if (alg != VIGIL_GRID_RW) {
            assert_int_equal(grid_team(alg, 100, &deaf), 1);
        } else {
            memset(&deaf, 0, sizeof deaf);
        }
        print_message("grid alg %u: done %.1f s / moves %u / repeat visits %u clean; %.1f s /"
                      " %u / %u with 30%% loss (%u of %u frames lost); %.1f s / %u / %u deaf\n",
                      alg, (double)clean.done_ms * 1e-3, clean.moves, clean.dup_visits,
                      (double)lossy.done_ms * 1e-3, lossy.moves, lossy.dup_visits, lossy.lost,
                      lossy.sent, (double)deaf.done_ms * 1e-3, deaf.moves, deaf.dup_visits);
        assert_int_equal(clean.lost, 0);
        assert_true(lossy.lost * 100u >= lossy.sent * 25u && lossy.lost * 100u <= lossy.sent * 35u);
        differs += lossy.done_ms != clean.done_ms || lossy.moves != clean.moves;
        if (alg != VIGIL_GRID_RW) {
            /* sharing counters pays even at 30 % loss (RW ignores them) */
            assert_int_equal(deaf.lost, deaf.sent);
            assert_true(lossy.moves < deaf.moves);
            assert_true(clean.moves < deaf.moves);
        }
    }
    /* the loss bites: for NC, PART and the three the compact layout refuses */
    assert_true(differs >= (VIGIL_GRID_COMPACT ? 2 : 4));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(grid_mission_covers_and_returns_home),
    };
    return cmocka_run_group_tests_name("agent_grid", tests, NULL, NULL);
}
