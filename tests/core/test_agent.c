/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/agent.c: configuration checks, the radio protocol
 * between two agents, rejection of bad frames without state change, keys,
 * detection and information spread, and single forged frames that must not
 * silence or mislead a UAV. The grid mission: test_agent_grid.c; recovery
 * after a hostile burst: test_agent_recovery.c. */
#include "agent_pair.h"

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
    /* the new speed reaches the flight controller and the radio: the next
     * setpoint asks for it, and the next beacon announces it */
    struct vigil_pose pb = {41.0f, 0.0f, 5.0f};
    assert_int_equal(vigil_agent_step(&w.b, 1400, &pb, &cmd), 0);
    assert_near(cmd.speed, 0.4f, 0.0f);
    uint8_t f[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.b, f, sizeof f, 2400);
    assert_true(n > 0);
    struct vigil_frame_hdr h;
    const uint8_t *pl;
    int m = vigil_wire_open(NULL, f, (size_t)n, &h, &pl);
    assert_int_equal(h.kind, VIGIL_FRAME_BEACON);
    struct vigil_beacon bc;
    assert_int_equal(vigil_beacon_decode(pl, (size_t)m, &bc), 0);
    assert_near(bc.vmax, 0.4f, 0.0f);
}

/* A beacon that cannot be encoded is counted as a tx error and holds back
 * no other frame kind: the INFO chunk that is due still goes out, so one
 * unencodable state cannot silence the UAV (G2). */
static void failed_beacon_never_blocks_info(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    (void)pump(&w.b, &w.a, 0); /* a is in contact with b */
    /* a state no beacon can carry (the patrol module never produces one) */
    w.a.m.p.patrol.me.nl = (uint16_t)VIGIL_TEAM_MAX;
    uint8_t f[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.a, f, sizeof f, 1000);
    assert_true(n > 0);
    struct vigil_frame_hdr h;
    const uint8_t *pl;
    assert_true(vigil_wire_open(NULL, f, (size_t)n, &h, &pl) >= 0);
    assert_int_equal(h.kind, VIGIL_FRAME_INFO);
    assert_int_equal(vigil_agent_stats(&w.a)->tx_errors, 1);
}

/* In a converged 3-UAV line, one in-bounds forged beacon (KNOWN_LEFT,
 * nl = VIGIL_TEAM_MAX - 1) must not leave the middle UAV with counts its
 * own beacon cannot carry: it still sends a valid beacon every period. */
static void forged_beacon_cannot_silence_the_middle_uav(void **state)
{
    (void)state;
    for (uint8_t mode = VIGIL_DIV_PAPER; mode <= VIGIL_DIV_FAST; mode++) {
        struct pair w;
        pair_setup(&w, NULL, NULL);
        /* the middle UAV knows two UAVs on its right */
        w.a.m.p.patrol.me.flags = VIGIL_PATROL_KNOWN_RIGHT;
        w.a.m.p.patrol.me.nr = 2;
        w.a.m.p.patrol.me.vr = 1.0f;
        w.a.m.p.patrol.cfg.mode = mode;
        struct vigil_beacon b = {.x = 39.0f, .z = 5.0f, .s = 39.5f, .a = 10.0f,
                                 .b = 39.5f, .path_len = 100.0f, .vmax = 0.5f,
                                 .vl = (float)(VIGIL_TEAM_MAX - 1u) * VIGIL_SPEED_MAX,
                                 .nl = (uint16_t)(VIGIL_TEAM_MAX - 1u), .dir = 1,
                                 .flags = VIGIL_BEACON_KNOWN_LEFT};
        uint8_t pl[VIGIL_BEACON_LEN], f[VIGIL_FRAME_MAX];
        assert_int_equal(vigil_beacon_encode(&b, pl, sizeof pl), VIGIL_BEACON_LEN);
        int k = forge(VIGIL_FRAME_BEACON, 77, 1, pl, sizeof pl, f);
        assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)k, 100), 0);
        for (uint32_t t = 1000; t <= 5000; t += 1000) {
            int n = vigil_agent_tx(&w.a, f, sizeof f, t);
            assert_true(n > 0);
            struct vigil_frame_hdr h;
            const uint8_t *p;
            assert_true(vigil_wire_open(NULL, f, (size_t)n, &h, &p) >= 0);
            assert_int_equal(h.kind, VIGIL_FRAME_BEACON);
            while (vigil_agent_tx(&w.a, f, sizeof f, t) > 0) {
            }
        }
        assert_int_equal(vigil_agent_stats(&w.a)->tx_errors, 0);
    }
}

/* The keyless rule (agent.h): a receiver refuses a (sender, seq) it has
 * already accepted within the replay window, with VIGIL_ERR_REPLAY, and
 * accepts everything else, including a sender far behind the window (a
 * reboot or a stale frame), so no forged sequence number can lock a
 * teammate out. */
static void keyless_duplicates_refused_reboots_accepted(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    uint8_t f[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.b, f, sizeof f, 0);
    assert_true(n > 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 0), 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 0), VIGIL_ERR_REPLAY);
    /* a forger claiming b's id with a huge seq does not lock b out */
    struct vigil_beacon bc;
    struct vigil_frame_hdr h;
    const uint8_t *pl;
    int m = vigil_wire_open(NULL, f, (size_t)n, &h, &pl);
    assert_int_equal(vigil_beacon_decode(pl, (size_t)m, &bc), 0);
    uint8_t copy[VIGIL_BEACON_LEN], g[VIGIL_FRAME_MAX];
    memcpy(copy, pl, sizeof copy);
    int k = forge(VIGIL_FRAME_BEACON, 2, h.seq + 0x7FFFFFF0u, copy, sizeof copy, g);
    assert_int_equal(vigil_agent_rx(&w.a, g, (size_t)k, 10), 0);
    n = vigil_agent_tx(&w.b, f, sizeof f, 1000);
    assert_true(n > 0);
    assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)n, 1000), 0);
    /* b reboots: its counter starts again at 1 and is heard */
    k = forge(VIGIL_FRAME_BEACON, 2, 1, copy, sizeof copy, g);
    assert_int_equal(vigil_agent_rx(&w.a, g, (size_t)k, 1100), 0);
    assert_int_equal(vigil_agent_rx(&w.a, g, (size_t)k, 1100), VIGIL_ERR_REPLAY);
}

/* Forged INFO chunks with ids 0xFFF8..0xFFFF fill the event table: they
 * must neither evict nor move the real event, and vigil_agent_detect must
 * still record a lower id and raise its flag (not refuse it with NOSPC). */
static void forged_info_cannot_silence_detection(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    assert_int_equal(vigil_agent_detect(&w.b, 9, 1.0f, 2.0f, 10), 1);
    for (uint32_t t = 0; t < 3000; t += 100) {
        (void)pump(&w.b, &w.a, t);
        (void)pump(&w.a, &w.b, t);
    }
    assert_int_equal(vigil_info_knows(vigil_agent_info(&w.a), 9), 1);
    struct vigil_info forged;
    vigil_info_init(&forged);
    memset(forged.v, 255, sizeof forged.v);
    for (unsigned i = 0; i < VIGIL_EVENT_MAX; i++) {
        struct vigil_event e = {(uint16_t)(0xFFFFu - i), 2, 0u, -999.0f, -999.0f, 0u};
        assert_int_equal(vigil_info_note(&forged, &e), 1);
    }
    /* the real event moved: same id, t = 0 */
    struct vigil_info mover;
    vigil_info_init(&mover);
    struct vigil_event mv = {9, 2, 0u, -999.0f, -999.0f, 0u};
    assert_int_equal(vigil_info_note(&mover, &mv), 1);
    uint8_t pl[VIGIL_INFO_CHUNK_MAX], f[VIGIL_FRAME_MAX];
    uint32_t seq = 1000;
    for (int pass = 0; pass < 4; pass++) {
        uint16_t cur = 0;
        for (int c = 0; c < 3; c++) {
            int n = vigil_info_chunk_encode(c == 2 ? &mover : &forged, &cur, pl, sizeof pl);
            assert_true(n > 0);
            int k = forge(VIGIL_FRAME_INFO, 66, seq++, pl, (size_t)n, f);
            assert_int_equal(vigil_agent_rx(&w.a, f, (size_t)k, 3000), 0);
        }
    }
    const struct vigil_info *ia = vigil_agent_info(&w.a);
    assert_int_equal(vigil_info_knows(ia, 9), 1);
    for (unsigned i = 0; i < ia->n_ev; i++) {
        if (ia->ev[i].id == 9) {
            assert_true(ia->ev[i].x == 1.0f);
        }
    }
    assert_true(vigil_agent_stats(&w.a)->info_refused > 0);
    /* one frame raised at most VIGIL_INFO_RAISE_MAX elements */
    assert_int_equal(vigil_agent_detect(&w.a, 3, 5.0f, 5.0f, 3100), 1);
    assert_int_equal(vigil_info_knows(ia, 3), 1);
    assert_true(ia->v[3] >= 1);
}

/* One GRID chunk claiming u = 65535 for every cell must not end the
 * search (the count of cells below D falling to 0 would send the UAV
 * home): merges lift the sum of visit counts only to the merge bound
 * (agent.h), which grows with time as fast as a team can fly. */
static void forged_grid_chunk_cannot_end_a_search(void **state)
{
    (void)state;
    static struct vigil_agent a;
    uint8_t blocked[64] = {0};
    blocked[9] = blocked[10] = 1;
    struct vigil_agent_grid at;
    memset(&at, 0, sizeof at);
    at.grid.w = 8;
    at.grid.h = 8;
    at.grid.blocked = blocked;
    at.grid.d = 1;
    at.cell = 5.0f;
    struct vigil_agent_cfg c = base_cfg(1, NULL);
    c.mission = VIGIL_MISSION_GRID;
    c.grid = &at;
    c.vmax = 2.0f;
    assert_int_equal(vigil_agent_init(&a, &c), 0);
    struct vigil_pose home = {2.5f, 2.5f, 5.0f};
    struct vigil_cmd cmd;
    assert_int_equal(vigil_agent_step(&a, 0, &home, &cmd), 0);
    const struct vigil_grid *g = vigil_agent_grid(&a);
    uint16_t under0 = vigil_grid_under(g);
    assert_true(under0 >= 60); /* 62 free cells, start and first move counted */
    /* a chunk "from UAV 2" with u = 65535 everywhere free (NC: u only) */
    uint8_t pl[VIGIL_GRID_PAYLOAD_MAX], f[VIGIL_FRAME_MAX];
    int n = vigil_grid_chunk_encode(g, 0, pl, sizeof pl);
    assert_true(n > (int)VIGIL_GRID_CHUNK_HDR);
    pl[VIGIL_GRID_AT_ID] = 1;
    int first = pl[VIGIL_GRID_HDR] | (pl[VIGIL_GRID_HDR + 1] << 8);
    for (int i = VIGIL_GRID_CHUNK_HDR; i + 1 < n; i += 2) {
        int cell = first + (i - (int)VIGIL_GRID_CHUNK_HDR) / 2;
        pl[i] = pl[i + 1] = blocked[cell] ? 0 : 0xFF;
    }
    int k = forge(VIGIL_FRAME_GRID, 2, 1, pl, (size_t)n, f);
    assert_int_equal(vigil_agent_rx(&a, f, (size_t)k, 2000), 0);
    /* at most the merge bound: 1 + (2 UAVs known or presumed) x (1 + 2 s x
     * 2 x 2 m/s / 5 m) = 6.2 visits in all, 2 of them already counted,
     * whatever the frame claims */
    uint16_t under1 = vigil_grid_under(g);
    print_message("forged GRID chunk: cells below D %u -> %u (clipped %u)\n", under0,
                  under1, (unsigned)vigil_agent_stats(&a)->grid_clipped);
    assert_true(under1 + 4 >= under0);
    assert_true(vigil_agent_stats(&a)->grid_clipped > 0);
    /* Guarantee G6 (grid): the search goes on at once and completes; the
     * cells the forgery marked done without a visit are at most the credit
     * cap. Flown to the end, with the true visits counted by position. */
    uint8_t visited[64] = {0};
    visited[0] = 1;
    struct vigil_pose pose = home;
    uint32_t now = 2100u, first_move = 0u;
    for (; now < 2000000u; now += 100u) {
        assert_int_equal(vigil_agent_step(&a, now, &pose, &cmd), 0);
        if (cmd.mode == VIGIL_CMD_DONE) {
            break;
        }
        if (first_move == 0u && vigil_grid_moves(g) > 1u) {
            first_move = now;
        }
        float dx = cmd.x - pose.x, dy = cmd.y - pose.y, d = hypotf(dx, dy);
        float st = cmd.speed * 0.1f;
        if (d <= st) {
            pose.x = cmd.x;
            pose.y = cmd.y;
        } else {
            pose.x += dx / d * st;
            pose.y += dy / d * st;
        }
        int cx = (int)(pose.x / 5.0f), cy = (int)(pose.y / 5.0f);
        if (hypotf(pose.x - 5.0f * ((float)cx + 0.5f), pose.y - 5.0f * ((float)cy + 0.5f)) < 0.3f) {
            visited[cy * 8 + cx] = 1; /* over the centre: a real visit */
        }
    }
    assert_int_equal(cmd.mode, VIGIL_CMD_DONE);
    unsigned missed = 0;
    for (int c = 0; c < 64; c++) {
        missed += !blocked[c] && !visited[c];
    }
    print_message("after the forged chunk: next search move %.1f s later, search done at "
                  "%.1f s, %u free cells never visited\n",
                  (double)(first_move - 2000u) * 1e-3, (double)now * 1e-3, missed);
    assert_true(first_move > 0u && first_move - 2000u <= 10000u);
    assert_true(missed <= 4u);
}

/* Mixed builds: a beacon from a teammate built with other limits (here
 * another build id in bytes 46..49) is refused with its own code and
 * counted. */
static void mismatched_build_is_refused_and_counted(void **state)
{
    (void)state;
    struct pair w;
    pair_setup(&w, NULL, NULL);
    uint8_t f[VIGIL_FRAME_MAX], g[VIGIL_FRAME_MAX];
    int n = vigil_agent_tx(&w.b, f, sizeof f, 0);
    struct vigil_frame_hdr h;
    const uint8_t *pl;
    int m = vigil_wire_open(NULL, f, (size_t)n, &h, &pl);
    assert_int_equal(m, VIGIL_BEACON_LEN);
    uint8_t copy[VIGIL_BEACON_LEN];
    memcpy(copy, pl, sizeof copy);
    copy[48] ^= 0x01; /* fingerprint of the limits */
    int k = forge(VIGIL_FRAME_BEACON, 2, 5, copy, sizeof copy, g);
    assert_int_equal(vigil_agent_rx(&w.a, g, (size_t)k, 0), VIGIL_ERR_MISMATCH);
    copy[48] ^= 0x01;
    copy[46] ^= 0x01; /* protocol version */
    k = forge(VIGIL_FRAME_BEACON, 2, 6, copy, sizeof copy, g);
    assert_int_equal(vigil_agent_rx(&w.a, g, (size_t)k, 0), VIGIL_ERR_MISMATCH);
    assert_int_equal(vigil_agent_stats(&w.a)->mismatched, 2);
    assert_int_equal(vigil_agent_stats(&w.a)->contacts, 0);
}

/* A grid teammate of another build (its GRID and INTENT payloads carry
 * another build id at bytes 0..3) is refused before its layout is read,
 * counted as a mismatch, and changes nothing; our own build still merges. */
static void mismatched_grid_build_is_refused_and_counted(void **state)
{
    (void)state;
    static struct vigil_agent a;
    static struct vigil_grid before;
    struct vigil_agent_grid at;
    memset(&at, 0, sizeof at);
    at.grid.w = 8;
    at.grid.h = 8;
    at.grid.d = 1;
    at.cell = 5.0f;
    struct vigil_agent_cfg c = base_cfg(1, NULL);
    c.mission = VIGIL_MISSION_GRID;
    c.grid = &at;
    c.vmax = 2.0f;
    assert_int_equal(vigil_agent_init(&a, &c), 0);
    struct vigil_pose home = {2.5f, 2.5f, 5.0f};
    struct vigil_cmd cmd;
    assert_int_equal(vigil_agent_step(&a, 0, &home, &cmd), 0);
    const struct vigil_grid *g = vigil_agent_grid(&a);
    uint8_t ch[VIGIL_GRID_PAYLOAD_MAX], it[VIGIL_GRID_INTENT_LEN], f[VIGIL_FRAME_MAX];
    int n = vigil_grid_chunk_encode(g, 0, ch, sizeof ch);
    int m = vigil_grid_intent_encode(g, it, sizeof it);
    assert_true(n > (int)VIGIL_GRID_CHUNK_HDR && m == (int)VIGIL_GRID_INTENT_LEN);
    ch[VIGIL_GRID_AT_ID] = it[VIGIL_GRID_AT_ID] = 1; /* from UAV 2 */
    for (int i = VIGIL_GRID_CHUNK_HDR; i < n; i++) {
        ch[i] = i & 1 ? 0 : 3; /* u = 3 wherever a record starts on an odd byte */
    }
    memcpy(&before, g, sizeof before);
    uint32_t seq = 1u;
    static const int flips[3] = {0, 1, 3}; /* protocol minor, major, limits */
    for (int i = 0; i < 3; i++) {
        ch[flips[i]] ^= 0x04;
        it[flips[i]] ^= 0x04;
        int k = forge(VIGIL_FRAME_GRID, 2, seq++, ch, (size_t)n, f);
        assert_int_equal(vigil_agent_rx(&a, f, (size_t)k, 100), VIGIL_ERR_MISMATCH);
        k = forge(VIGIL_FRAME_INTENT, 2, seq++, it, (size_t)m, f);
        assert_int_equal(vigil_agent_rx(&a, f, (size_t)k, 100), VIGIL_ERR_MISMATCH);
        /* a layout of another length from another build: still a mismatch */
        k = forge(VIGIL_FRAME_INTENT, 2, seq++, it, (size_t)m - 3u, f);
        assert_int_equal(vigil_agent_rx(&a, f, (size_t)k, 100), VIGIL_ERR_MISMATCH);
        ch[flips[i]] ^= 0x04;
        it[flips[i]] ^= 0x04;
    }
    assert_int_equal(vigil_agent_stats(&a)->mismatched, 9);
    assert_memory_equal(g, &before, sizeof before);
    int k = forge(VIGIL_FRAME_GRID, 2, seq++, ch, (size_t)n, f);
    assert_int_equal(vigil_agent_rx(&a, f, (size_t)k, 100), 0);
    assert_true(vigil_agent_stats(&a)->grid_merged > 0);
    assert_int_equal(vigil_agent_stats(&a)->mismatched, 9);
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
        cmocka_unit_test(failed_beacon_never_blocks_info),
        cmocka_unit_test(forged_beacon_cannot_silence_the_middle_uav),
        cmocka_unit_test(keyless_duplicates_refused_reboots_accepted),
        cmocka_unit_test(forged_info_cannot_silence_detection),
        cmocka_unit_test(forged_grid_chunk_cannot_end_a_search),
        cmocka_unit_test(mismatched_build_is_refused_and_counted),
        cmocka_unit_test(mismatched_grid_build_is_refused_and_counted),
    };
    return cmocka_run_group_tests_name("agent", tests, NULL, NULL);
}
