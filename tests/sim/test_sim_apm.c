/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for host_sim/autopilot_model.c, driven through MAVLink frames as a
 * companion would: the degE7 fence against the core's geodesy, the fence
 * served over the mission protocol, stream intervals, PX4's OFFBOARD entry
 * rule and offboard loss, ArduPilot's GUIDED and GUID_TIMEOUT, a pilot's
 * takeover, a reboot, the vehicle's bounded acceleration, and the seeded
 * noise. */
#include <math.h>
#include "vt.h"
#include "autopilot_model.h"
#include "vigil/geo.h"

static struct sim_scenario sc;

static void scenario(int kind)
{
    memset(&sc, 0, sizeof sc);
    sc.seed = 7;
    sc.area = (struct sim_rect){ 0, 0, 40, 40 };
    sc.obst[0] = (struct sim_rect){ 5, 5, 12, 14 };
    sc.n_obst = 1;
    sc.n_uav = 2;
    sc.uav[0].id = 1;
    sc.uav[1].id = 2;
    sc.ap.kind = kind;
    sc.ap.accel = 3.0f;
    sc.ap.pos_gain = 0.95f;
    sc.ap.vel_gain = 1.8f;
    sc.ap.drag = 0.3f;
    sc.ap.gps_tau = 100.0f;
    sc.ap.gust_tau = 3.0f;
    sc.ap.of_detect = 0.5f;
    sc.ap.of_loss_t = 1.0f;
    sc.ap.guid_timeout = 3.0f;
    sc.ap.home_lat = 473977420;
    sc.ap.home_lon = 85455940;
}

/* The companion's end: frames to the model, frames from it counted. */
struct peer {
    struct vigil_mav_tx tx;
    struct vigil_mav_rx rx;
    int n[256];                       /* frames seen, by message id (< 256) */
    struct vigil_mav_heartbeat hb;    /* the last heartbeat */
    struct vigil_mav_mission_item_int item;
    struct vigil_mav_mission_count count;
    struct vigil_mav_command_ack ack;
    struct vigil_mav_local_position_ned lp;
};

static void peer_init(struct peer *p)
{
    memset(p, 0, sizeof *p);
    p->tx.sys = 1;
    p->tx.comp = 191;
    vigil_mav_rx_init(&p->rx, NULL);
}

static void take(struct peer *p, struct apm *m, int64_t t)
{
    static uint8_t buf[8192];
    size_t n = apm_out(m, t, buf, sizeof buf), off = 0;
    for (int k = 0; k < 4096; k++) {
        size_t used = 0;
        struct vigil_mav_frame f;
        int rc = vigil_mav_parse(&p->rx, off < n ? buf + off : NULL, n - off, &used, &f);
        off += used;
        if (rc == 0)
            break;
        assert_int_equal(rc, VIGIL_MAV_FRAME);
        if (f.msgid < 256)
            p->n[f.msgid]++;
        if (f.msgid == VIGIL_MAV_ID_HEARTBEAT)
            assert_int_equal(vigil_mav_heartbeat_decode(&f, &p->hb), 0);
        if (f.msgid == VIGIL_MAV_ID_MISSION_ITEM_INT)
            assert_int_equal(vigil_mav_mission_item_int_decode(&f, &p->item), 0);
        if (f.msgid == VIGIL_MAV_ID_MISSION_COUNT)
            assert_int_equal(vigil_mav_mission_count_decode(&f, &p->count), 0);
        if (f.msgid == VIGIL_MAV_ID_COMMAND_ACK)
            assert_int_equal(vigil_mav_command_ack_decode(&f, &p->ack), 0);
        if (f.msgid == VIGIL_MAV_ID_LOCAL_POSITION_NED)
            assert_int_equal(vigil_mav_local_position_ned_decode(&f, &p->lp), 0);
    }
}

static void give(struct peer *p, struct apm *m, const struct vigil_mav_msg *msg, const void *v,
                 int64_t t)
{
    uint8_t f[VIGIL_MAV_FRAME_MAX];
    int n = vigil_mav_send(&p->tx, msg, v, f, sizeof f);
    assert_true(n > 0);
    apm_in(m, f, (size_t)n, t);
}

#define MSG(N) (&vigil_mav_msgs[VIGIL_MAV_MSG_##N])

static void setpoint(struct peer *p, struct apm *m, float north, float east, int64_t t)
{
    struct vigil_mav_set_position_target_local_ned s;
    memset(&s, 0, sizeof s);
    s.target_system = APM_SYS;
    s.coordinate_frame = 1;
    s.type_mask = 0x09C0;
    s.x = north;
    s.y = east;
    s.z = -5.0f;
    give(p, m, MSG(SET_POSITION_TARGET_LOCAL_NED), &s, t);
}

static int px4_main_mode(const struct peer *p)
{
    return (int)((p->hb.custom_mode >> 16) & 0xFF);
}

/* Fence vertices in degE7 come back within the rounding of degE7 (1.1 cm
 * of latitude) through the core's float conversion. */
static void degE7_round_trip(void **state)
{
    (void)state;
    static const int32_t homes[][2] = { { 473977420, 85455940 }, { -337000000, 1512000000 },
                                        { 780000000, 150000000 }, { 0, 1799990000 } };
    for (unsigned h = 0; h < 4; h++) {
        struct vigil_geo_home g;
        assert_int_equal(vigil_geo_home(&g, homes[h][0], homes[h][1]), 0);
        double worst = 0;
        for (int i = -10; i <= 10; i++)
            for (int j = -10; j <= 10; j++) {
                double x = i * 950.0 + 0.37, y = j * 950.0 - 0.21;
                int32_t lat, lon;
                apm_geodetic(homes[h][0], homes[h][1], x, y, &lat, &lon);
                float lx, ly;
                assert_int_equal(vigil_geo_local(&g, lat, lon, &lx, &ly), 0);
                double e = hypot(lx - x, ly - y);
                worst = e > worst ? e : worst;
            }
        print_message("home %u: worst %.4f m over 441 points within 13.4 km\n", h, worst);
        assert_true(worst < 0.02);
    }
}

static void fence_served(void **state)
{
    (void)state;
    scenario(SIM_AP_PX4);
    static struct apm m;
    float pos[3] = { 1, 1, 5 };
    apm_init(&m, &sc, 0, pos);
    struct peer p;
    peer_init(&p);
    struct vigil_mav_mission_request_list rl = { APM_SYS, APM_COMP, 1 };
    give(&p, &m, MSG(MISSION_REQUEST_LIST), &rl, 0);
    take(&p, &m, 0);
    assert_int_equal(p.n[VIGIL_MAV_ID_MISSION_COUNT], 1);
    assert_int_equal(p.count.count, 8); /* the area and one obstacle, 4 vertices each */
    assert_int_equal(p.count.mission_type, 1);
    struct vigil_geo_home g;
    assert_int_equal(vigil_geo_home(&g, sc.ap.home_lat, sc.ap.home_lon), 0);
    static const float want[8][2] = { { 0, 0 }, { 40, 0 }, { 40, 40 }, { 0, 40 },
                                      { 5, 5 }, { 12, 5 }, { 12, 14 }, { 5, 14 } };
    for (uint16_t k = 0; k < 8; k++) {
        struct vigil_mav_mission_request_int ri = { APM_SYS, APM_COMP, k, 1 };
        give(&p, &m, MSG(MISSION_REQUEST_INT), &ri, 10 + k);
        take(&p, &m, 10 + k);
        assert_int_equal(p.item.seq, k);
        assert_int_equal(p.item.command, k < 4 ? 5001 : 5002);
        assert_true(p.item.param1 == 4.0f);
        float x, y;
        assert_int_equal(vigil_geo_local(&g, p.item.x, p.item.y, &x, &y), 0);
        assert_true(fabsf(x - want[k][0]) < 0.02f && fabsf(y - want[k][1]) < 0.02f);
    }
    assert_int_equal(m.count.items, 8);
}

static void stream_intervals(void **state)
{
    (void)state;
    scenario(SIM_AP_IDEAL);
    static struct apm m;
    float pos[3] = { 3, 4, 5 };
    apm_init(&m, &sc, 0, pos);
    struct peer p;
    peer_init(&p);
    take(&p, &m, 0);
    assert_int_equal(p.n[VIGIL_MAV_ID_HEARTBEAT], 1);
    assert_int_equal(p.n[VIGIL_MAV_ID_LOCAL_POSITION_NED], 0); /* not asked for */
    struct vigil_mav_command_long cl;
    memset(&cl, 0, sizeof cl);
    cl.target_system = APM_SYS;
    cl.command = 511;
    cl.param1 = 32;
    cl.param2 = 50000; /* 20 Hz */
    give(&p, &m, MSG(COMMAND_LONG), &cl, 0);
    cl.command = 512; /* not one the model knows */
    give(&p, &m, MSG(COMMAND_LONG), &cl, 0);
    for (int64_t t = 100; t <= 1000; t += 100)
        take(&p, &m, t);
    assert_int_equal(p.ack.command, 512);
    assert_int_equal(p.ack.result, 3); /* MAV_RESULT_UNSUPPORTED */
    assert_int_equal(p.n[VIGIL_MAV_ID_COMMAND_ACK], 2);
    assert_int_equal(p.n[VIGIL_MAV_ID_LOCAL_POSITION_NED], 21); /* t = 0 .. 1000 */
    assert_int_equal(p.n[VIGIL_MAV_ID_HEARTBEAT], 2);
    /* ideal: the true position, in NED */
    assert_true(p.lp.x == 4.0f && p.lp.y == 3.0f && p.lp.z == -5.0f);
}

/* PX4: OFFBOARD only after more than 1 s of a stream above 2 Hz; a gap
 * loses it and COM_OF_LOSS_T later the failsafe holds. */
static void px4_offboard_rules(void **state)
{
    (void)state;
    scenario(SIM_AP_PX4);
    static struct apm m;
    float pos[3] = { 0, 0, 5 };
    apm_init(&m, &sc, 0, pos);
    struct peer p;
    peer_init(&p);
    /* 1.67 Hz: never enough */
    for (int64_t t = 0; t < 5000; t += 600) {
        setpoint(&p, &m, 0, 0, t);
        take(&p, &m, t);
        assert_false(apm_auto(&m));
    }
    /* 10 Hz from t = 6000: not at 7000 (exactly 1 s), at 7100 */
    int64_t t;
    for (t = 6000; t <= 7000; t += 100) {
        take(&p, &m, t);
        assert_false(apm_auto(&m));
        setpoint(&p, &m, 0, 0, t);
    }
    take(&p, &m, t);
    assert_true(apm_auto(&m));
    assert_int_equal(m.count.entries, 1);
    /* a heartbeat goes out within any second of calls */
    for (t = 7200; t <= 8100; t += 100) {
        setpoint(&p, &m, 0, 0, t);
        take(&p, &m, t);
    }
    assert_int_equal(px4_main_mode(&p), 6);
    /* the stream stops after 8100: lost 0.5 s later, failsafe 1 s after that */
    take(&p, &m, 8600);
    assert_int_equal(m.count.lost, 0);
    take(&p, &m, 8700);
    assert_int_equal(m.count.lost, 1);
    take(&p, &m, 9500);
    assert_true(apm_auto(&m));
    take(&p, &m, 9600);
    assert_false(apm_auto(&m));
    assert_int_equal(m.count.failsafes, 1);
    take(&p, &m, 10600);
    take(&p, &m, 11600);
    assert_int_equal(px4_main_mode(&p), 3); /* POSCTL */
}

static void px4_takeover_and_mode_command(void **state)
{
    (void)state;
    scenario(SIM_AP_PX4);
    static struct apm m;
    float pos[3] = { 0, 0, 5 };
    apm_init(&m, &sc, 0, pos);
    struct peer p;
    peer_init(&p);
    int64_t t;
    for (t = 0; t <= 2000; t += 100) {
        setpoint(&p, &m, 0, 0, t);
        take(&p, &m, t);
    }
    assert_true(apm_auto(&m));
    apm_takeover(&m, t, 3000);
    for (; t < 5100; t += 100) {
        setpoint(&p, &m, 0, 0, t);
        take(&p, &m, t);
        assert_false(apm_auto(&m));
        /* the pilot holds it: DO_SET_MODE OFFBOARD is refused meanwhile */
        struct vigil_mav_command_long cl;
        memset(&cl, 0, sizeof cl);
        cl.target_system = APM_SYS;
        cl.command = 176;
        cl.param1 = 1;
        cl.param2 = 6;
        give(&p, &m, MSG(COMMAND_LONG), &cl, t);
    }
    take(&p, &m, t);
    assert_int_equal(p.ack.command, 176);
    assert_int_equal(p.ack.result, 1); /* MAV_RESULT_TEMPORARILY_REJECTED */
    assert_true(apm_auto(&m)); /* given back at 5100 */
    assert_int_equal(m.count.entries, 2);
}

static void ardupilot_guided(void **state)
{
    (void)state;
    scenario(SIM_AP_ARDUPILOT);
    static struct apm m;
    float pos[3] = { 0, 0, 5 }, out[3];
    apm_init(&m, &sc, 0, pos);
    struct peer p;
    peer_init(&p);
    take(&p, &m, 0);
    assert_true(apm_auto(&m)); /* GUIDED at once */
    assert_int_equal(p.hb.autopilot, 3);
    assert_int_equal(p.hb.custom_mode, 4);
    setpoint(&p, &m, 0, 10, 0); /* 10 m east */
    apm_fly(&m, 0.1, 2.0f, out);
    /* bounded acceleration: at most 3 m/s^2 from rest, integrated in 10
     * steps of 0.01 s (v += a h, then p += v h: 55 a h^2) */
    assert_true(out[0] > 0.0f && out[0] <= 55.0f * 3.0f * 1e-4f + 1e-6f);
    for (int64_t t = 100; t <= 2900; t += 100) {
        take(&p, &m, t);
        apm_fly(&m, 0.1, 2.0f, out);
    }
    assert_int_equal(m.count.timeouts, 0);
    take(&p, &m, 3100);
    assert_int_equal(m.count.timeouts, 1); /* GUID_TIMEOUT: stop where it is */
    float at = out[0];
    for (int k = 0; k < 100; k++)
        apm_fly(&m, 0.1, 2.0f, out);
    assert_true(fabsf(out[0] - at) < 1.5f); /* brakes and holds, short of 10 m */
    assert_true(apm_auto(&m));
}

static void reboot_silent(void **state)
{
    (void)state;
    scenario(SIM_AP_IDEAL);
    static struct apm m;
    float pos[3] = { 0, 0, 5 };
    apm_init(&m, &sc, 0, pos);
    struct peer p;
    peer_init(&p);
    struct vigil_mav_command_long cl;
    memset(&cl, 0, sizeof cl);
    cl.target_system = APM_SYS;
    cl.command = 511;
    cl.param1 = 242;
    cl.param2 = 1000000;
    give(&p, &m, MSG(COMMAND_LONG), &cl, 0);
    take(&p, &m, 0);
    apm_reboot(&m, 500, 4000);
    for (int64_t t = 500; t < 4500; t += 100)
        take(&p, &m, t);
    assert_int_equal(p.n[VIGIL_MAV_ID_HEARTBEAT], 1);
    assert_int_equal(p.n[VIGIL_MAV_ID_HOME_POSITION], 1);
    take(&p, &m, 4500);
    take(&p, &m, 6000);
    assert_int_equal(p.n[VIGIL_MAV_ID_HEARTBEAT], 3);
    assert_int_equal(p.n[VIGIL_MAV_ID_HOME_POSITION], 1); /* the interval was forgotten */
}

/* The same seed draws the same noise; another UAV other noise. */
static void noise_seeded(void **state)
{
    (void)state;
    scenario(SIM_AP_PX4);
    sc.ap.gps_sigma = 0.1f;
    sc.ap.gps_bias = 0.2f;
    sc.ap.gust = 0.3f;
    sc.ap.wind[0] = 0.5f;
    static struct apm a, b, c;
    float pos[3] = { 0, 0, 5 }, pa[3], pb[3], pc[3];
    apm_init(&a, &sc, 0, pos);
    apm_init(&b, &sc, 0, pos);
    apm_init(&c, &sc, 1, pos);
    static uint8_t ba[8192], bb[8192], bc[8192];
    struct vigil_mav_command_long cl;
    memset(&cl, 0, sizeof cl);
    cl.target_system = APM_SYS;
    cl.command = 511;
    cl.param1 = 32;
    cl.param2 = 100000;
    struct peer p;
    peer_init(&p);
    give(&p, &a, MSG(COMMAND_LONG), &cl, 0);
    peer_init(&p);
    give(&p, &b, MSG(COMMAND_LONG), &cl, 0);
    peer_init(&p);
    give(&p, &c, MSG(COMMAND_LONG), &cl, 0);
    int differ = 0;
    for (int64_t t = 0; t < 10000; t += 100) {
        size_t na = apm_out(&a, t, ba, sizeof ba), nb = apm_out(&b, t, bb, sizeof bb);
        size_t nc = apm_out(&c, t, bc, sizeof bc);
        assert_int_equal(na, nb);
        assert_memory_equal(ba, bb, na);
        differ |= nc != na || memcmp(ba, bc, na) != 0;
        apm_fly(&a, 0.1, 1.0f, pa);
        apm_fly(&b, 0.1, 1.0f, pb);
        apm_fly(&c, 0.1, 1.0f, pc);
        assert_memory_equal(pa, pb, sizeof pa);
    }
    assert_true(differ);
    /* without gusts, a 0.5 m/s wind holds it downwind by the steady offset
     * drag w / (vel_gain pos_gain) = 0.3 x 0.5 / (1.8 x 0.95) = 0.0877 m */
    sc.ap.gust = 0.0f;
    static struct apm d;
    float pd[3];
    apm_init(&d, &sc, 0, pos);
    for (int k = 0; k < 300; k++)
        apm_fly(&d, 0.1, 1.0f, pd);
    print_message("held 30 s in the wind: x = %.4f m\n", (double)pd[0]);
    assert_true(fabsf(pd[0] - 0.0877f) < 0.002f && fabsf(pd[1]) < 1e-6f);
    assert_true(pa[0] != pc[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(degE7_round_trip),
        cmocka_unit_test(fence_served),
        cmocka_unit_test(stream_intervals),
        cmocka_unit_test(px4_offboard_rules),
        cmocka_unit_test(px4_takeover_and_mode_command),
        cmocka_unit_test(ardupilot_guided),
        cmocka_unit_test(reboot_silent),
        cmocka_unit_test(noise_seeded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
