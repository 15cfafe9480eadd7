/* Tests for firmware/agent.c: configuration checks, the radio protocol
 * between two agents, rejection of bad frames without state change, keys,
 * detection and information spread. */
#include "vt.h"
#include "vigil/agent.h"
#include "vigil/err.h"

static struct vigil_path line_path(float L)
{
    struct vigil_path p;
    struct vigil_pt pts[2] = {{0.0f, 0.0f}, {L, 0.0f}};
    assert_int_equal(vigil_path_init(&p, pts, 2), 0);
    return p;
}

static struct vigil_agent_cfg base_cfg(uint16_t id, const struct vigil_path *path)
{
    struct vigil_agent_cfg c;
    memset(&c, 0, sizeof c);
    c.id = id;
    c.mission = VIGIL_MISSION_PATROL;
    c.division = VIGIL_DIV_PAPER;
    c.vmax = 0.5f;
    c.z = 5.0f;
    c.rcomm = 2.0f;
    c.path = path;
    c.s0 = -1.0f;
    c.dir0 = 1;
    c.beacon_ms = 1000u;
    c.info_ms = 500u;
    c.contact_ms = 3000u;
    c.seed = 1u;
    return c;
}

static void config_is_validated_and_state_untouched(void **state)
{
    (void)state;
    struct vigil_path path = line_path(100.0f);
    struct vigil_agent ag, before;
    memset(&ag, 0xA5, sizeof ag);
    before = ag;
    struct vigil_agent_cfg c = base_cfg(0, &path);
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_ID);
    c = base_cfg(0xFFFF, &path);
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_ID);
    c = base_cfg(1, &path); c.vmax = NAN;
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_NONFINITE);
    c = base_cfg(1, &path); c.vmax = 0.0f;
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_RANGE);
    c = base_cfg(1, &path); c.rcomm = -1.0f;
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_RANGE);
    c = base_cfg(1, &path); c.beacon_ms = 0u;
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_RANGE);
    c = base_cfg(1, &path); c.division = 7u;
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_RANGE);
    c = base_cfg(1, &path); c.s0 = 101.0f;
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_RANGE);
    c = base_cfg(1, NULL);
    assert_int_equal(vigil_agent_init(&ag, &c), VIGIL_ERR_INVAL);
    assert_memory_equal(&ag, &before, sizeof ag);
    c = base_cfg(1, &path);
    assert_int_equal(vigil_agent_init(&ag, &c), 0);
    /* a live patrol agent given a grid whose free cells are split in two:
     * refused, and nothing but the BFS scratch changes */
    uint8_t wall[9] = {0, 1, 0, 0, 1, 0, 0, 1, 0};
    struct vigil_agent_grid at;
    memset(&at, 0, sizeof at);
    at.grid.w = 3;
    at.grid.h = 3;
    at.grid.blocked = wall;
    at.grid.d = 1;
    at.cell = 1.0f;
    struct vigil_agent_cfg g = base_cfg(1, NULL);
    g.mission = VIGIL_MISSION_GRID;
    g.grid = &at;
    static struct vigil_agent keep;
    keep = ag;
    assert_int_equal(vigil_agent_init(&ag, &g), VIGIL_ERR_INFEASIBLE);
    assert_memory_equal(&ag, &keep, offsetof(struct vigil_agent, ws));
    /* ids beyond the grid's team size are refused too */
    wall[1] = wall[4] = wall[7] = 0;
    g.id = VIGIL_GRID_MAX_UAVS + 1;
    assert_int_equal(vigil_agent_init(&ag, &g), VIGIL_ERR_ID);
    g.id = 1;
    assert_int_equal(vigil_agent_init(&ag, &g), 0);
}

/* Two agents 1 m apart on a 100 m line, facing each other. */
struct pair {
    struct vigil_path path;
    struct vigil_agent a, b;
    struct vigil_pose pa, pb;
};

static void pair_setup(struct pair *w, const struct vigil_wire_key *ka,
                       const struct vigil_wire_key *kb)
{
    w->path = line_path(100.0f);
    struct vigil_agent_cfg ca = base_cfg(1, &w->path), cb = base_cfg(2, &w->path);
    ca.key = ka;
    cb.key = kb;
    cb.dir0 = -1;
    cb.vmax = 0.25f;
    assert_int_equal(vigil_agent_init(&w->a, &ca), 0);
    assert_int_equal(vigil_agent_init(&w->b, &cb), 0);
    w->pa = (struct vigil_pose){40.0f, 0.0f, 5.0f};
    w->pb = (struct vigil_pose){41.0f, 0.0f, 5.0f};
    struct vigil_cmd cmd;
    assert_int_equal(vigil_agent_step(&w->a, 0, &w->pa, &cmd), 0);
    assert_int_equal(vigil_agent_step(&w->b, 0, &w->pb, &cmd), 0);
}

/* Deliver every frame x has to y; returns frames delivered. */
static int pump(struct vigil_agent *x, struct vigil_agent *y, uint32_t now)
{
    uint8_t buf[VIGIL_FRAME_MAX];
    int n, count = 0;
    while ((n = vigil_agent_tx(x, buf, sizeof buf, now)) > 0) {
        assert_int_equal(vigil_agent_rx(y, buf, (size_t)n, now), 0);
        count++;
        assert_true(count < 10);
    }
    assert_true(n == 0);
    return count;
}

static void two_agents_divide_their_union_by_speed(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    assert_int_equal(pump(&w.a, &w.b, 0), 1); /* a beacon, no contact yet */
    assert_true(pump(&w.b, &w.a, 0) >= 1);
    (void)pump(&w.a, &w.b, 0);
    const struct vigil_patrol_view *va = vigil_agent_view(&w.a);
    const struct vigil_patrol_view *vb = vigil_agent_view(&w.b);
    /* the union is [40, 41]; a is twice as fast: m = 40 + 1 * 2/3 */
    assert_true(va->b == vb->a);
    assert_near(va->b, 40.0f + 2.0f / 3.0f, 1e-4f);
    assert_int_equal(vigil_agent_stats(&w.a)->divisions, 1);
    /* nothing more to say until the next period */
    uint8_t buf[VIGIL_FRAME_MAX];
    assert_int_equal(vigil_agent_tx(&w.a, buf, sizeof buf, 100), 0);
    /* in contact: an info chunk follows after info_ms */
    assert_true(vigil_agent_tx(&w.a, buf, sizeof buf, 600) > 0);
}

static void bad_frames_are_rejected_and_change_nothing(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    uint8_t good[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.b, good, sizeof good, 0);
    assert_true(n > 0);
    struct vigil_agent before = w.a;
    uint8_t bad[VIGIL_FRAME_MAX];
    for (int bit = 0; bit < n * 8; bit++) {
        memcpy(bad, good, (size_t)n);
        bad[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        assert_true(vigil_agent_rx(&w.a, bad, (size_t)n, 0) < 0);
    }
    assert_int_equal(vigil_agent_rx(&w.a, good, (size_t)n - 1, 0), VIGIL_ERR_TRUNC);
    /* everything but the rejection counters is as it was */
    struct vigil_agent after = w.a;
    assert_int_equal(after.stats.rx_rejected, (uint32_t)(n * 8 + 1));
    after.stats = before.stats;
    assert_memory_equal(&after, &before, sizeof after);
    /* our own frame, looped back by the radio, is not a neighbour */
    uint8_t own[VIGIL_FRAME_MAX];
    int m = vigil_agent_tx(&w.a, own, sizeof own, 0);
    assert_true(m > 0);
    assert_int_equal(vigil_agent_rx(&w.a, own, (size_t)m, 0), VIGIL_ERR_ID);
    /* and the good frame is still accepted */
    assert_int_equal(vigil_agent_rx(&w.a, good, (size_t)n, 0), 0);
}

static void grid_payloads_only_from_their_own_uav(void **state)
{
    (void)state;
    static struct vigil_agent a, b;
    struct vigil_agent_grid at;
    memset(&at, 0, sizeof at);
    at.grid.w = 4;
    at.grid.h = 4;
    at.grid.d = 1;
    at.cell = 1.0f;
    struct vigil_agent_cfg c = base_cfg(1, NULL);
    c.mission = VIGIL_MISSION_GRID;
    c.grid = &at;
    assert_int_equal(vigil_agent_init(&a, &c), 0);
    c.id = 2;
    assert_int_equal(vigil_agent_init(&b, &c), 0);
    struct vigil_pose home = {0.5f, 0.5f, 5.0f};
    struct vigil_cmd cmd;
    assert_int_equal(vigil_agent_step(&a, 0, &home, &cmd), 0);
    assert_int_equal(vigil_agent_step(&b, 0, &home, &cmd), 0);
    uint8_t f[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&a, f, sizeof f, 0); /* a's INTENT, payload byte 4 = 0 */
    assert_true(n > 0);
    assert_int_equal(vigil_agent_rx(&b, f, (size_t)n, 0), 0);
    /* the same payload re-sealed by UAV 3 claims to speak for UAV 1 */
    struct vigil_frame_hdr h;
    const uint8_t *pl;
    int m = vigil_wire_open(NULL, f, (size_t)n, &h, &pl);
    assert_true(m > 4);
    uint8_t copy[VIGIL_FRAME_MAX], forged[VIGIL_FRAME_MAX];
    memcpy(copy, pl, (size_t)m);
    int k = vigil_wire_seal(NULL, h.kind, 3, 99, copy, (size_t)m, forged, sizeof forged);
    assert_true(k > 0);
    struct vigil_agent before = b;
    assert_int_equal(vigil_agent_rx(&b, forged, (size_t)k, 0), VIGIL_ERR_ID);
    before.stats = b.stats;
    assert_memory_equal(&b, &before, sizeof b);
}

static void well_formed_frames_with_bad_payloads_change_nothing(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    uint8_t f[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.b, f, sizeof f, 0);
    struct vigil_frame_hdr h;
    const uint8_t *pl;
    int m = vigil_wire_open(NULL, f, (size_t)n, &h, &pl);
    assert_int_equal(m, VIGIL_BEACON_LEN);
    struct vigil_beacon good;
    assert_int_equal(vigil_beacon_decode(pl, (size_t)m, &good), 0);
    struct vigil_beacon bad[6];
    for (int k = 0; k < 6; k++) {
        bad[k] = good;
    }
    bad[0].b = good.path_len * 2.0f; /* segment beyond the path */
    bad[1].vmax = 1000.0f;           /* faster than any UAV */
    bad[2].vr = 1e30f;               /* sum of speeds beyond its count */
    bad[3].dir = 0;
    bad[4].flags = 0x40u;
    bad[5].s = -5.0f;
    const int want[6] = {VIGIL_ERR_RANGE, VIGIL_ERR_RANGE, VIGIL_ERR_RANGE,
                         VIGIL_ERR_RANGE, VIGIL_ERR_RANGE, VIGIL_ERR_RANGE};
    struct vigil_agent before = w.a;
    for (int k = 0; k < 6; k++) {
        /* encode refuses these, so build the payload by patching bytes */
        uint8_t p2[VIGIL_BEACON_LEN], frame[VIGIL_FRAME_MAX];
        memcpy(p2, pl, sizeof p2);
        const float fl[10] = {bad[k].x, bad[k].y, bad[k].z, bad[k].s, bad[k].a,
                              bad[k].b, bad[k].path_len, bad[k].vmax, bad[k].vl, bad[k].vr};
        for (int i = 0; i < 10; i++) {
            uint32_t u;
            memcpy(&u, &fl[i], 4);
            for (int j = 0; j < 4; j++) {
                p2[4 * i + j] = (uint8_t)(u >> (8 * j));
            }
        }
        p2[44] = (uint8_t)bad[k].dir;
        p2[45] = bad[k].flags;
        int len = vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, 2, 100u + (uint32_t)k, p2,
                                  sizeof p2, frame, sizeof frame);
        assert_true(len > 0);
        assert_int_equal(vigil_agent_rx(&w.a, frame, (size_t)len, 0), want[k]);
    }
    /* an INFO chunk that lies about its length, CRC intact */
    uint8_t chunk[8] = {0, 200, 1, 2, 3, 4, 5, 0};
    uint8_t frame[VIGIL_FRAME_MAX];
    int len = vigil_wire_seal(NULL, VIGIL_FRAME_INFO, 2, 200u, chunk, sizeof chunk, frame,
                              sizeof frame);
    assert_true(len > 0);
    assert_true(vigil_agent_rx(&w.a, frame, (size_t)len, 0) < 0);
    struct vigil_agent after = w.a;
    assert_int_equal(after.stats.rx_rejected, 7);
    after.stats = before.stats;
    assert_memory_equal(&after, &before, sizeof after);
}

static void keyed_team_rejects_strangers_and_replays(void **state)
{
    (void)state;
    struct vigil_wire_key k1, k2;
    for (int i = 0; i < 16; i++) {
        k1.k[i] = (uint8_t)i;
        k2.k[i] = (uint8_t)(i + 1);
    }
    struct pair w;
    pair_setup(&w, &k1, &k1);
    uint8_t f[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.b, f, sizeof f, 0);
    assert_true(n > 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 0), 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 0), VIGIL_ERR_REPLAY);
    /* a stranger with another key, and one without a key */
    struct pair s;
    pair_setup(&s, &k2, &k2);
    n = vigil_agent_tx(&s.b, f, sizeof f, 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 0), VIGIL_ERR_AUTH);
    pair_setup(&s, NULL, NULL);
    n = vigil_agent_tx(&s.b, f, sizeof f, 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 0), VIGIL_ERR_AUTH);
}

static void detection_spreads_to_the_neighbour(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    assert_int_equal(vigil_agent_detect(&w.a, 7, 12.0f, 3.0f, 50), 1);
    assert_int_equal(vigil_agent_detect(&w.a, 7, 12.0f, 3.0f, 60), 0);
    assert_int_equal(vigil_agent_info(&w.a)->v[7], 1);
    assert_int_equal(vigil_info_knows(vigil_agent_info(&w.b), 7), 0);
    for (uint32_t t = 0; t < 5000; t += 100) {
        (void)pump(&w.a, &w.b, t);
        (void)pump(&w.b, &w.a, t);
    }
    assert_int_equal(vigil_info_knows(vigil_agent_info(&w.b), 7), 1);
    assert_int_equal(vigil_agent_info(&w.b)->v[7], 1);
    assert_int_equal(vigil_agent_info(&w.b)->ev[0].by, 1);
}

static void setpoint_follows_the_path_and_leave_holds(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    struct vigil_cmd cmd;
    struct vigil_pose p = {40.0f, 0.3f, 5.0f};
    assert_int_equal(vigil_agent_step(&w.a, 100, &p, &cmd), 0);
    assert_int_equal(cmd.mode, VIGIL_CMD_FLY);
    assert_true(cmd.x > 40.0f && fabsf(cmd.y) < 1e-6f);
    assert_near(cmd.z, 5.0f, 0.0f);
    assert_near(cmd.speed, 0.5f, 0.0f);
    p.x = NAN;
    struct vigil_cmd keep = cmd;
    assert_int_equal(vigil_agent_step(&w.a, 200, &p, &cmd), VIGIL_ERR_NONFINITE);
    assert_memory_equal(&cmd, &keep, sizeof cmd);
    vigil_agent_leave(&w.a);
    p.x = 40.0f;
    assert_int_equal(vigil_agent_step(&w.a, 300, &p, &cmd), 0);
    assert_int_equal(cmd.mode, VIGIL_CMD_HOLD);
    /* the neighbour in contact takes the leaving robot's segment whole */
    (void)pump(&w.a, &w.b, 1300);
    const struct vigil_patrol_view *vb = vigil_agent_view(&w.b);
    assert_near(vb->a, 40.0f, 1e-4f);
    assert_int_equal(vigil_agent_set_speed(&w.b, 0.0f), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_agent_set_speed(&w.b, 0.4f), 0);
    assert_near(vigil_agent_view(&w.b)->vmax, 0.4f, 0.0f);
}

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
        assert_int_equal(vigil_agent_init(&ag[i], &c), 0);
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
 * Before this version the 30 % run used a 0.5 s GRID period, so the full
 * state reached every teammate twice per cell flown and the lossy runs were
 * identical to the clean ones for all six choosers (same done time, same
 * frames): the loss never bit. Now it must: the lossy run loses frames and
 * differs from the clean one (done time or moves), and still completes,
 * home, with every cell flown; and the team must still beat three UAVs that
 * hear nothing (fusion survives loss), which fails if GRID or INTENT
 * payloads are not merged. */
static void grid_mission_covers_and_returns_home(void **state)
{
    (void)state;
    int differs = 0;
    for (uint8_t alg = VIGIL_GRID_NC; alg < VIGIL_GRID_ALG_COUNT; alg++) {
        struct grid_run clean, lossy, deaf;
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
    assert_true(differs >= 4); /* the loss bites */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(config_is_validated_and_state_untouched),
        cmocka_unit_test(two_agents_divide_their_union_by_speed),
        cmocka_unit_test(bad_frames_are_rejected_and_change_nothing),
        cmocka_unit_test(well_formed_frames_with_bad_payloads_change_nothing),
        cmocka_unit_test(keyed_team_rejects_strangers_and_replays),
        cmocka_unit_test(grid_payloads_only_from_their_own_uav),
        cmocka_unit_test(detection_spreads_to_the_neighbour),
        cmocka_unit_test(setpoint_follows_the_path_and_leave_holds),
        cmocka_unit_test(grid_mission_covers_and_returns_home),
    };
    return cmocka_run_group_tests_name("agent", tests, NULL, NULL);
}
