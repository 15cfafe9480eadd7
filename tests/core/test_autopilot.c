/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for vigil/autopilot.h against a scripted autopilot written here:
 * it writes its frames with the mavlink encoders, reads the module's output
 * with the mavlink parser and answers as PX4 or ArduPilot would (command
 * acks, the fence over the mission protocol), with the faults each test
 * asks for (a lost ack, a dropped item, an item out of order, a count over
 * the limit, malformed fences, a lost heartbeat, a stale position).
 */
#include "vt.h"
#include "vigil/autopilot.h"

#define HOME_LAT 473977420
#define HOME_LON 85455940
#define PX4_OFFBOARD (6u << 16)
#define PX4_POSCTL (3u << 16)
#define MAX_ITEMS 64

struct item { uint16_t cmd; float p1; float x, y; }; /* x east, y north, m */

struct sim {
    struct vigil_ap ap;
    struct vigil_ap_fence fence, stage;
    struct vigil_mav_tx tx;   /* the autopilot's sender */
    struct vigil_mav_rx mrx;  /* reads the module's frames */
    uint32_t now;
    /* the autopilot */
    uint8_t kind, hb_on, pos_on, base_mode;
    uint32_t custom;
    float home[3], lp[3];
    int ack_drop;             /* COMMAND_ACKs to drop */
    int mode_on_ack;          /* DO_SET_MODE accepted switches the mode */
    struct item items[MAX_ITEMS];
    int n_items, count_override, drop_seq, drop_all, ooo_at;
    /* what the module sent */
    int n_hb, n_sp, n_cmd, n_mode, n_req, n_text, n_ack, n_interval[4];
    uint8_t hb_comp, hb_type, last_ack;
    uint32_t first_mode_ms, first_sp_ms;
    float mode_p2;
    char last_text[51];
    struct vigil_mav_set_position_target_local_ned sp;
    unsigned ev;
};

static struct sim S;

static void feed(struct sim *s, const struct vigil_mav_msg *m, const void *msg)
{
    uint8_t buf[VIGIL_MAV_FRAME_MAX];
    int n = vigil_mav_send(&s->tx, m, msg, buf, sizeof buf);
    assert_true(n > 0);
    assert_true(vigil_ap_rx(&s->ap, buf, (size_t)n, s->now) >= 0);
}
#define FEED(s, N, msg) feed(s, &vigil_mav_msgs[VIGIL_MAV_MSG_##N], msg)

static void send_hb(struct sim *s)
{
    struct vigil_mav_heartbeat hb = {2, s->kind, s->base_mode, s->custom, 4, 3};
    FEED(s, HEARTBEAT, &hb);
}

static void e7(float x, float y, int32_t *lat, int32_t *lon)
{
    const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
    double phi = HOME_LAT * 1e-7 * 3.14159265358979323846 / 180.0, sp = sin(phi);
    double w = sqrt(1.0 - e2 * sp * sp), n = a / w, m = a * (1.0 - e2) / (w * w * w);
    double k = 180.0 / 3.14159265358979323846 * 1e7;
    *lat = HOME_LAT + (int32_t)lround(y / m * k);
    *lon = HOME_LON + (int32_t)lround(x / (n * cos(phi)) * k);
}

static void send_item(struct sim *s, uint16_t seq)
{
    struct vigil_mav_mission_item_int it;
    memset(&it, 0, sizeof it);
    it.target_system = 1;
    it.target_component = VIGIL_AP_COMP;
    it.seq = seq;
    it.frame = 5; /* MAV_FRAME_GLOBAL_INT */
    it.command = s->items[seq].cmd;
    it.param1 = s->items[seq].p1;
    e7(s->items[seq].x, s->items[seq].y, &it.x, &it.y);
    it.mission_type = 1;
    FEED(s, MISSION_ITEM_INT, &it);
}

static void respond(struct sim *s, const struct vigil_mav_frame *f)
{
    switch (f->msgid) {
    case VIGIL_MAV_ID_HEARTBEAT: {
        struct vigil_mav_heartbeat hb;
        assert_int_equal(vigil_mav_heartbeat_decode(f, &hb), 0);
        s->n_hb++;
        s->hb_comp = f->comp;
        s->hb_type = hb.type;
        break;
    }
    case VIGIL_MAV_ID_COMMAND_LONG: {
        struct vigil_mav_command_long cl;
        assert_int_equal(vigil_mav_command_long_decode(f, &cl), 0);
        assert_int_equal(cl.target_system, s->tx.sys);
        s->n_cmd++;
        if (cl.command == 511) {
            for (int i = 0; i < 4; i++) {
                static const float ids[4] = {32, 33, 242, 245};
                s->n_interval[i] += cl.param1 == ids[i];
            }
        } else if (cl.command == 176) {
            if (s->n_mode++ == 0) {
                s->first_mode_ms = s->now;
            }
            s->mode_p2 = cl.param2;
        }
        if (s->ack_drop > 0) {
            s->ack_drop--;
            break;
        }
        struct vigil_mav_command_ack a = {cl.command, 0, 0, 0, f->sys, f->comp};
        if (cl.command == 176 && s->mode_on_ack) {
            s->custom = (uint32_t)cl.param2 << (s->kind == VIGIL_AP_PX4 ? 16 : 0);
        }
        FEED(s, COMMAND_ACK, &a);
        break;
    }
    case VIGIL_MAV_ID_MISSION_REQUEST_LIST: {
        struct vigil_mav_mission_request_list rl;
        assert_int_equal(vigil_mav_mission_request_list_decode(f, &rl), 0);
        assert_int_equal(rl.mission_type, 1);
        s->n_req++;
        if (s->drop_all) {
            break;
        }
        struct vigil_mav_mission_count mc = {f->sys, f->comp,
            (uint16_t)(s->count_override ? s->count_override : s->n_items), 1, 0};
        FEED(s, MISSION_COUNT, &mc);
        break;
    }
    case VIGIL_MAV_ID_MISSION_REQUEST_INT: {
        struct vigil_mav_mission_request_int ri;
        assert_int_equal(vigil_mav_mission_request_int_decode(f, &ri), 0);
        assert_int_equal(ri.mission_type, 1);
        s->n_req++;
        if (s->drop_all || ri.seq == s->drop_seq) {
            s->drop_seq = -1;
            break;
        }
        if (ri.seq == s->ooo_at && ri.seq + 1 < s->n_items) {
            s->ooo_at = -1;
            send_item(s, (uint16_t)(ri.seq + 1));
            break;
        }
        assert_true(ri.seq < s->n_items);
        send_item(s, ri.seq);
        break;
    }
    case VIGIL_MAV_ID_MISSION_ACK: {
        struct vigil_mav_mission_ack ma;
        assert_int_equal(vigil_mav_mission_ack_decode(f, &ma), 0);
        s->n_ack++;
        s->last_ack = ma.type;
        break;
    }
    case VIGIL_MAV_ID_STATUSTEXT: {
        struct vigil_mav_statustext st;
        assert_int_equal(vigil_mav_statustext_decode(f, &st), 0);
        s->n_text++;
        memcpy(s->last_text, st.text, 50);
        s->last_text[50] = '\0';
        break;
    }
    case VIGIL_MAV_ID_SET_POSITION_TARGET_LOCAL_NED:
        assert_int_equal(vigil_mav_set_position_target_local_ned_decode(f, &s->sp), 0);
        if (s->n_sp++ == 0) {
            s->first_sp_ms = s->now;
        }
        break;
    default:
        fail_msg("unexpected message %u from the module", (unsigned)f->msgid);
    }
}

/* Drains the module's output, answering each frame. */
static void drain(struct sim *s)
{
    uint8_t buf[VIGIL_MAV_FRAME_MAX];
    for (int k = 0; k < 64; k++) {
        int n = vigil_ap_tx(&s->ap, buf, sizeof buf, s->now);
        assert_true(n >= 0);
        if (n == 0) {
            return;
        }
        size_t off = 0, used;
        struct vigil_mav_frame f;
        int rc, frames = 0;
        while ((rc = vigil_mav_parse(&s->mrx, buf + off, (size_t)n - off, &used, &f)) != 0 ||
               off + used < (size_t)n) {
            off += used;
            assert_int_equal(rc, VIGIL_MAV_FRAME);
            assert_int_equal(f.sys, s->tx.sys);
            assert_int_equal(f.comp, VIGIL_AP_COMP);
            frames++;
            respond(s, &f);
        }
        assert_int_equal(frames, 1);
    }
    fail_msg("the module does not stop sending");
}

/* Runs ms milliseconds in 10 ms steps: the autopilot's periodic frames,
 * the tick, the module's output answered; cmd (if any) set every 100 ms. */
static void run(struct sim *s, uint32_t ms, const struct vigil_cmd *cmd)
{
    for (uint32_t t = 0; t < ms; t += 10) {
        s->now += 10;
        if (s->hb_on && s->now % 1000 == 0) {
            send_hb(s);
        }
        if (s->now % 1000 == 500) {
            struct vigil_mav_home_position h;
            memset(&h, 0, sizeof h);
            h.latitude = HOME_LAT;
            h.longitude = HOME_LON;
            h.x = s->home[0];
            h.y = s->home[1];
            h.z = s->home[2];
            FEED(s, HOME_POSITION, &h);
        }
        if (s->pos_on && s->now % 50 == 0) {
            struct vigil_mav_local_position_ned lp = {s->now, s->lp[0], s->lp[1], s->lp[2], 0, 0, 0};
            FEED(s, LOCAL_POSITION_NED, &lp);
        }
        s->ev |= vigil_ap_tick(&s->ap, s->now);
        if (cmd != NULL && s->now % 100 == 0) {
            int rc = vigil_ap_setpoint(&s->ap, cmd, s->now);
            assert_true(rc == 0 || rc == VIGIL_ERR_STALE || rc == VIGIL_ERR_STATE);
        }
        drain(s);
    }
}

static void sim_init(struct sim *s, uint8_t kind, uint8_t sys, uint8_t request_mode)
{
    memset(s, 0, sizeof *s);
    struct vigil_ap_cfg cfg = {NULL, sys, request_mode};
    assert_int_equal(vigil_ap_init(&s->ap, &cfg, &s->fence, &s->stage), 0);
    s->tx.sys = sys;
    s->tx.comp = 1;
    vigil_mav_rx_init(&s->mrx, NULL);
    s->kind = kind;
    s->hb_on = 1;
    s->pos_on = 1;
    s->base_mode = 1 | 128; /* custom mode enabled, armed */
    s->custom = kind == VIGIL_AP_PX4 ? PX4_POSCTL : 5u;
    s->drop_seq = -1;
    s->ooo_at = -1;
    s->mode_on_ack = 1;
}

/* the square area 200 m, a triangle building, a 10 m circle */
static void square_fence(struct sim *s)
{
    static const struct item it[] = {
        {5001, 4, -100, -100}, {5001, 4, 100, -100}, {5001, 4, 100, 100}, {5001, 4, -100, 100},
        {5002, 3, 0, 0}, {5002, 3, 20, 0}, {5002, 3, 10, 20},
        {5004, 10, -50, 50}, {5000, 0, 0, 0}};
    memcpy(s->items, it, sizeof it);
    s->n_items = (int)(sizeof it / sizeof it[0]);
}

static void discovery_px4(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    /* a ground station's heartbeat first: not an autopilot */
    struct vigil_mav_heartbeat gcs = {6, 8, 0, 0, 4, 3};
    FEED(s, HEARTBEAT, &gcs);
    /* nor another companion naming PX4 */
    struct vigil_mav_heartbeat cc = {18, 12, 0, 0, 4, 3};
    FEED(s, HEARTBEAT, &cc);
    run(s, 500, NULL);
    assert_int_equal(s->ap.kind, VIGIL_AP_NONE);
    assert_int_equal(s->n_cmd, 0);
    run(s, 2600, NULL);
    assert_int_equal(s->ap.kind, VIGIL_AP_PX4);
    assert_int_equal(s->ap.ap_sys, 1);
    assert_int_equal(s->ap.ap_comp, 1);
    assert_true(s->ev & VIGIL_AP_EV_FOUND);
    /* own heartbeat at 1 Hz as an onboard controller, component 191 */
    assert_int_equal(s->hb_comp, VIGIL_AP_COMP);
    assert_int_equal(s->hb_type, 18);
    assert_int_equal(s->n_hb, 4); /* at 10, 1010, 2010, 3010 ms */
    for (int i = 0; i < 4; i++) {
        assert_int_equal(s->n_interval[i], 1);
    }
    assert_int_equal(s->ap.cmd, 5);
}

static void discovery_ardupilot(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_ARDUPILOT, 7, 0);
    run(s, 1100, NULL);
    assert_int_equal(s->ap.kind, VIGIL_AP_ARDUPILOT);
    assert_int_equal(s->ap.ap_sys, 7);
    assert_true(s->n_cmd >= 1); /* targeted at system 7 (respond checks) */
}

static void stream_requests_lost_ack_retried(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    s->ack_drop = 1;
    run(s, 4000, NULL);
    assert_int_equal(s->n_interval[0], 2); /* the first ack was lost */
    assert_int_equal(s->n_interval[1], 1);
    assert_int_equal(s->n_interval[2], 1);
    assert_int_equal(s->n_interval[3], 1);
    assert_int_equal(s->ap.count.cmd_retries, 1);
    assert_int_equal(s->ap.count.cmd_failed, 0);
    /* no ack at all: five sends each, then given up, counted and told */
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    s->ack_drop = 1000;
    run(s, 30000, NULL);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(s->n_interval[i], 1 + VIGIL_AP_RETRIES);
    }
    assert_int_equal(s->ap.count.cmd_failed, 4);
    assert_int_equal(s->ap.count.cmd_retries, 4 * VIGIL_AP_RETRIES);
    assert_string_equal(s->last_text, "stream request failed");
}

static void fence_with_dropped_item(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    square_fence(s);
    s->drop_seq = 2;
    run(s, 5000, NULL);
    assert_true(s->ev & VIGIL_AP_EV_AREA);
    assert_int_equal(s->ap.fstate, VIGIL_AP_F_DONE);
    assert_int_equal(s->ap.count.fence_retries, 1);
    assert_int_equal(s->ap.count.fence_ok, 1);
    assert_int_equal(s->last_ack, 0);
    assert_int_equal(s->fence.n_area, 4);
    for (int i = 0; i < 4; i++) {
        assert_near(s->fence.area[i].x, s->items[i].x, 0.05);
        assert_near(s->fence.area[i].y, s->items[i].y, 0.05);
    }
    assert_int_equal(s->fence.n_obst, 2);
    assert_int_equal(s->fence.obst_n[0], 3);
    assert_int_equal(s->fence.obst_n[1], VIGIL_AP_CIRCLE_N);
    assert_near(s->fence.obst[2].x, 10, 0.05);
    assert_near(s->fence.obst[2].y, 20, 0.05);
    /* the planner's input points at the storage */
    struct vigil_plan_cfg pc;
    memset(&pc, 0, sizeof pc);
    vigil_ap_fence_cfg(&s->fence, &pc);
    assert_ptr_equal(pc.area, s->fence.area);
    assert_int_equal(pc.n_area, 4);
    assert_int_equal(pc.n_obst, 2);
    assert_int_equal(vigil_plan_check_poly(pc.area, pc.n_area, NULL), 0);
    assert_int_equal(vigil_plan_check_poly(pc.obst + 3, pc.obst_n[1], NULL), 0);
}

static void circle_becomes_containing_polygon(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    square_fence(s);
    run(s, 5000, NULL);
    assert_int_equal(s->fence.obst_n[1], VIGIL_AP_CIRCLE_N);
    const struct vigil_pt *p = &s->fence.obst[3];
    double cx = -50, cy = 50, r = 10;
    for (unsigned i = 0; i < VIGIL_AP_CIRCLE_N; i++) {
        const struct vigil_pt *a = &p[i], *b = &p[(i + 1) % VIGIL_AP_CIRCLE_N];
        double ex = b->x - a->x, ey = b->y - a->y, len = sqrt(ex * ex + ey * ey);
        /* distance of the centre from the edge's line, the centre inside */
        double d = ((cx - a->x) * ey - (cy - a->y) * ex) / len;
        assert_true(fabs(d) >= r - 0.05); /* the lat/lon rounding of the centre */
        assert_true(fabs(d) <= r * 1.01 + 0.05);
        double cross = ex * (cy - a->y) - ey * (cx - a->x);
        assert_true(cross > 0); /* counter-clockwise, centre on the left */
    }
}

static void fence_items_out_of_order(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    square_fence(s);
    s->ooo_at = 1;
    run(s, 5000, NULL);
    assert_int_equal(s->ap.count.fence_order, 1);
    assert_int_equal(s->ap.count.fence_ok, 1);
    assert_int_equal(s->fence.n_area, 4);
    assert_near(s->fence.area[1].x, 100, 0.05);
    assert_near(s->fence.area[2].y, 100, 0.05);
}

static void load_then_refuse(struct sim *s, const char *text, uint8_t ack)
{
    struct vigil_ap_fence before = s->fence;
    uint32_t errors = s->ap.count.fence_errors;
    assert_int_equal(vigil_ap_fence_reload(&s->ap, s->now), 0);
    run(s, 1000 * (VIGIL_AP_RETRIES + 2), NULL);
    assert_int_equal(s->ap.count.fence_errors, errors + 1);
    assert_int_equal(s->ap.fstate, VIGIL_AP_F_FAILED);
    assert_string_equal(s->last_text, text);
    assert_int_equal(s->last_ack, ack);
    assert_memory_equal(&before, &s->fence, sizeof before);
    assert_false(s->ev & VIGIL_AP_EV_AREA);
}

static void refused_fences_leave_the_area(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    square_fence(s);
    run(s, 3000, NULL);
    assert_int_equal(s->ap.count.fence_ok, 1);
    s->ev = 0;
    s->count_override = VIGIL_AP_ITEMS_MAX + 1;
    load_then_refuse(s, "fence: count over limit", 4);
    s->count_override = 0;
    s->items[2].p1 = 5; /* vertex counts disagree */
    load_then_refuse(s, "fence: vertex counts disagree", 1);
    square_fence(s);
    for (int i = 4; i < 7; i++) {
        s->items[i].p1 = 2; /* a polygon of two vertices */
    }
    s->items[6].cmd = 5000;
    load_then_refuse(s, "fence: polygon under 3 vertices", 1);
    square_fence(s);
    for (int i = 4; i < 7; i++) {
        s->items[i].cmd = 5001; /* a second inclusion polygon */
    }
    load_then_refuse(s, "fence: two inclusion polygons", 1);
    square_fence(s);
    s->n_items = 3; /* the area cut short */
    load_then_refuse(s, "fence: vertex counts disagree", 1);
    square_fence(s);
    s->items[0].cmd = 5003; /* inclusion circle: not supported */
    load_then_refuse(s, "fence: item refused", 3);
    square_fence(s);
    s->drop_all = 1;
    load_then_refuse(s, "fence: timeout", 1);
    assert_int_equal(s->ap.count.fence_ok, 1);
    assert_int_equal(s->ap.count.fence_errors, 7);
    /* a good fence is taken again afterwards */
    s->drop_all = 0;
    s->items[0].x = -120;
    assert_int_equal(vigil_ap_fence_reload(&s->ap, s->now), 0);
    run(s, 3000, NULL);
    assert_int_equal(s->ap.count.fence_ok, 2);
    assert_near(s->fence.area[0].x, -120, 0.05);
}

static void ned_mapping_of_a_setpoint(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    s->home[0] = 10; s->home[1] = -5; s->home[2] = -2;  /* local NED */
    s->lp[0] = 20; s->lp[1] = 0; s->lp[2] = -12;
    run(s, 1000, NULL);
    struct vigil_pose p;
    assert_int_equal(vigil_ap_pose(&s->ap, s->now, &p), VIGIL_ERR_STATE); /* no home yet */
    run(s, 1000, NULL);
    assert_int_equal(vigil_ap_pose(&s->ap, s->now, &p), 0);
    assert_near(p.x, 5, 1e-5);   /* east of home  = ned.y - home.y */
    assert_near(p.y, 10, 1e-5);  /* north of home = ned.x - home.x */
    assert_near(p.z, 10, 1e-5);  /* above home    = home.z - ned.z */
    struct vigil_cmd c = {8, 14, 10, 5, VIGIL_CMD_FLY}; /* 3 east, 4 north, 5 m/s */
    run(s, 300, &c);
    assert_int_equal(s->sp.coordinate_frame, 1);
    assert_int_equal(s->sp.type_mask, 0x09C0);
    assert_near(s->sp.x, 24, 1e-5);
    assert_near(s->sp.y, 3, 1e-5);
    assert_near(s->sp.z, -12, 1e-5);
    assert_near(s->sp.vx, 4, 1e-5);
    assert_near(s->sp.vy, 3, 1e-5);
    assert_near(s->sp.vz, 0, 1e-5);
    assert_near(s->sp.yaw, atan2(3.0, 4.0), 1e-5);  /* clockwise from north */
    /* climbing due west: yaw -pi/2, vz up is negative */
    struct vigil_cmd w = {0, 10, 13, 5, VIGIL_CMD_FLY};
    run(s, 200, &w);
    assert_near(s->sp.vy, -5 * 5 / sqrt(34.0), 1e-4);
    assert_near(s->sp.vz, -5 * 3 / sqrt(34.0), 1e-4);
    assert_near(s->sp.yaw, -3.14159265 / 2, 1e-5);
    /* hold: zero velocity, the yaw kept */
    struct vigil_cmd h = {5, 10, 10, 5, VIGIL_CMD_HOLD};
    run(s, 200, &h);
    assert_near(s->sp.vx, 0, 0);
    assert_near(s->sp.vy, 0, 0);
    assert_near(s->sp.yaw, -3.14159265 / 2, 1e-5);
    /* 10 Hz */
    int n = s->n_sp;
    run(s, 1000, &h);
    assert_int_equal(s->n_sp - n, 10);
    /* bad input changes nothing */
    struct vigil_mav_set_position_target_local_ned last = s->sp;
    struct vigil_cmd bad = {NAN, 0, 0, 1, VIGIL_CMD_FLY};
    assert_int_equal(vigil_ap_setpoint(&s->ap, &bad, s->now), VIGIL_ERR_NONFINITE);
    bad.x = 0;
    bad.z = INFINITY;
    assert_int_equal(vigil_ap_setpoint(&s->ap, &bad, s->now), VIGIL_ERR_NONFINITE);
    bad.z = 0;
    bad.y = -INFINITY;
    assert_int_equal(vigil_ap_setpoint(&s->ap, &bad, s->now), VIGIL_ERR_NONFINITE);
    bad.y = 0;
    bad.speed = INFINITY;
    assert_int_equal(vigil_ap_setpoint(&s->ap, &bad, s->now), VIGIL_ERR_NONFINITE);
    bad.speed = 1;
    /* a position with an infinite coordinate is not taken */
    struct vigil_pose before, after;
    assert_int_equal(vigil_ap_pose(&s->ap, s->now, &before), 0);
    struct vigil_mav_local_position_ned lp = {s->now, 1, INFINITY, 2, 0, 0, 0};
    FEED(s, LOCAL_POSITION_NED, &lp);
    assert_int_equal(vigil_ap_pose(&s->ap, s->now, &after), 0);
    assert_memory_equal(&before, &after, sizeof before);
    bad.mode = 9;
    assert_int_equal(vigil_ap_setpoint(&s->ap, &bad, s->now), VIGIL_ERR_INVAL);
    run(s, 100, NULL);
    assert_near(s->sp.x, last.x, 0);
    assert_near(s->sp.vx, last.vx, 0);
}

static void mode_changes_leave_and_rejoin(void **state)
{
    (void)state;
    struct sim *s = &S;
    for (int k = 0; k < 2; k++) {
        uint8_t kind = k == 0 ? VIGIL_AP_PX4 : VIGIL_AP_ARDUPILOT;
        uint32_t ctl = k == 0 ? PX4_OFFBOARD : 4u, other = k == 0 ? PX4_POSCTL : 5u;
        sim_init(s, kind, 1, 0);
        run(s, 1500, NULL);
        assert_false(s->ev & (VIGIL_AP_EV_JOIN | VIGIL_AP_EV_LEAVE));
        s->custom = ctl; /* the operator switches */
        s->ev = 0;
        run(s, 1000, NULL);
        assert_int_equal(s->ev & (VIGIL_AP_EV_JOIN | VIGIL_AP_EV_LEAVE), VIGIL_AP_EV_JOIN);
        s->custom = other; /* a pilot takes over */
        s->ev = 0;
        run(s, 1000, NULL);
        assert_int_equal(s->ev & (VIGIL_AP_EV_JOIN | VIGIL_AP_EV_LEAVE), VIGIL_AP_EV_LEAVE);
        s->custom = ctl;
        s->ev = 0;
        run(s, 1000, NULL);
        assert_int_equal(s->ev & (VIGIL_AP_EV_JOIN | VIGIL_AP_EV_LEAVE), VIGIL_AP_EV_JOIN);
        /* the custom mode without MAV_MODE_FLAG_CUSTOM_MODE_ENABLED is none */
        s->base_mode = 128;
        s->ev = 0;
        run(s, 1000, NULL);
        assert_int_equal(s->ev & (VIGIL_AP_EV_JOIN | VIGIL_AP_EV_LEAVE), VIGIL_AP_EV_LEAVE);
        assert_int_equal(s->ap.count.joins, 2);
        assert_int_equal(s->ap.count.leaves, 2);
        assert_int_equal(s->n_mode, 0); /* the operator's mode, never ours */
    }
}

static void lost_heartbeat_leaves_after_3s(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    s->custom = PX4_OFFBOARD;
    run(s, 1000, NULL); /* last heartbeat at 1000 ms */
    assert_true(s->ev & VIGIL_AP_EV_JOIN);
    s->hb_on = 0;
    s->ev = 0;
    run(s, 2990, NULL); /* 3990 ms */
    assert_false(s->ev & VIGIL_AP_EV_LEAVE);
    run(s, 20, NULL);
    assert_true(s->ev & VIGIL_AP_EV_LEAVE);
    assert_int_equal(s->ap.count.hb_lost, 1);
    assert_string_equal(s->last_text, "autopilot heartbeat lost");
    /* back: found, rejoined, streams asked for again */
    s->hb_on = 1;
    s->ev = 0;
    run(s, 2000, NULL);
    assert_true(s->ev & VIGIL_AP_EV_FOUND);
    assert_true(s->ev & VIGIL_AP_EV_JOIN);
    assert_int_equal(s->n_interval[0], 2);
}

static void stale_position_holds(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    struct vigil_cmd c = {10, 0, 5, 2, VIGIL_CMD_FLY};
    run(s, 2000, &c);
    struct vigil_mav_set_position_target_local_ned last = s->sp;
    s->pos_on = 0; /* last position at 2000 ms */
    run(s, 500, NULL);
    assert_int_equal(vigil_ap_setpoint(&s->ap, &c, s->now), 0); /* 500 ms: fresh */
    run(s, 10, NULL);
    struct vigil_cmd d = {-10, 0, 5, 2, VIGIL_CMD_FLY};
    assert_int_equal(vigil_ap_setpoint(&s->ap, &d, s->now), VIGIL_ERR_STALE);
    struct vigil_pose p;
    assert_int_equal(vigil_ap_pose(&s->ap, s->now, &p), VIGIL_ERR_STALE);
    int n = s->n_sp;
    run(s, 1000, &d);
    assert_int_equal(s->ap.count.held, 11);
    assert_int_equal(s->n_sp - n, 10); /* the stream goes on, held */
    assert_near(s->sp.x, last.x, 0);
    assert_near(s->sp.y, last.y, 0);
    assert_near(s->sp.vy, last.vy, 0);
}

static void offboard_only_when_configured(void **state)
{
    (void)state;
    struct sim *s = &S;
    struct vigil_cmd c = {0, 0, 5, 1, VIGIL_CMD_HOLD};
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    run(s, 6000, &c);
    assert_int_equal(s->n_mode, 0);
    assert_false(s->ev & VIGIL_AP_EV_JOIN);
    for (int k = 0; k < 2; k++) {
        sim_init(s, k == 0 ? VIGIL_AP_PX4 : VIGIL_AP_ARDUPILOT, 1, 1);
        run(s, 1000, NULL);
        assert_int_equal(s->n_mode, 0); /* no stream yet */
        run(s, 5000, &c);
        assert_int_equal(s->n_mode, 1);
        assert_true(s->first_mode_ms > s->first_sp_ms + 1000);
        assert_true(s->first_mode_ms <= s->first_sp_ms + 1200);
        assert_near(s->mode_p2, k == 0 ? 6 : 4, 0);
        assert_true(s->ev & VIGIL_AP_EV_JOIN);
        /* a takeover afterwards: not asked for again (the operator owns it) */
        s->custom = k == 0 ? PX4_POSCTL : 5u;
        run(s, 3000, &c);
        assert_int_equal(s->n_mode, 1);
        assert_true(s->ev & VIGIL_AP_EV_LEAVE);
    }
}

static void text_chunked(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    static uint8_t buf[4 * VIGIL_MAV_FRAME_MAX];
    char text[121];
    for (int i = 0; i < 120; i++) {
        text[i] = (char)('a' + i % 26);
    }
    text[120] = '\0';
    int n = vigil_ap_text(&s->ap, 6, text, buf, sizeof buf);
    assert_true(n > 0);
    char got[160] = {0};
    size_t off = 0, used;
    struct vigil_mav_frame f;
    int rc, chunks = 0;
    uint16_t id = 0;
    while ((rc = vigil_mav_parse(&s->mrx, buf + off, (size_t)n - off, &used, &f)) != 0 ||
           off + used < (size_t)n) {
        off += used;
        struct vigil_mav_statustext st;
        assert_int_equal(rc, VIGIL_MAV_FRAME);
        assert_int_equal(vigil_mav_statustext_decode(&f, &st), 0);
        assert_int_equal(st.severity, 6);
        assert_int_equal(st.chunk_seq, chunks);
        if (chunks == 0) {
            id = st.id;
        }
        assert_int_equal(st.id, id);
        memcpy(got + 50 * chunks, st.text, 50);
        chunks++;
    }
    assert_int_equal(chunks, 3);
    assert_true(id != 0);
    assert_string_equal(got, text);
    n = vigil_ap_text(&s->ap, 4, "Q 0.91 L 1234 m", buf, sizeof buf);
    assert_true(n > 0 && n < 40);
    assert_int_equal(vigil_ap_text(&s->ap, 4, text, buf, 100), VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_ap_text(&s->ap, 8, "x", buf, sizeof buf), VIGIL_ERR_RANGE);
}

/* The stage lent by the planner's workspace (vigil_ap_init): the fence is
 * planned from the storage with that workspace once read; a download over
 * memory the planner used meanwhile, started over, still gives the whole
 * new fence and nothing of the old one. */
static union {
    struct vigil_plan_ws ws;
    struct vigil_ap_fence stage;
} lent;

static void plan_fence(const struct vigil_ap_fence *f)
{
    static struct vigil_path path;
    struct vigil_plan_cfg pc;
    struct vigil_plan_stats st;
    memset(&pc, 0, sizeof pc);
    vigil_ap_fence_cfg(f, &pc);
    pc.method = VIGIL_PLAN_SWEEP;
    pc.z = 30.0f;
    pc.theta = 0.6f;
    pc.a_max = 100.0f;
    pc.overlap = 0.2f;
    pc.clearance = 2.0f;
    pc.speed = 5.0f;
    pc.turn_s = 1.0f;
    int rc = vigil_plan(&pc, &lent.ws, &path, &st);
    if (rc != 0) {
        fail_msg("plan: %d (%s)", rc, vigil_plan_why(&lent.ws));
    }
    assert_true(st.points > 4);
}

static void stage_lent_by_the_planner_workspace(void **state)
{
    (void)state;
    struct sim *s = &S;
    sim_init(s, VIGIL_AP_PX4, 1, 0);
    struct vigil_ap_cfg cfg = {NULL, 1, 0};
    assert_int_equal(vigil_ap_init(&s->ap, &cfg, &s->fence, &lent.stage), 0);
    square_fence(s);
    run(s, 3000, NULL);
    assert_true(s->ev & VIGIL_AP_EV_AREA);
    assert_false(vigil_ap_fence_busy(&s->ap));
    plan_fence(&s->fence);
    /* a new fence; the download stalls at item 5 while the planner runs
     * over the stage, then starts over */
    s->items[0].x = -120;
    s->items[5].x = 30;
    s->drop_seq = 5;
    s->ev = 0;
    assert_int_equal(vigil_ap_fence_reload(&s->ap, s->now), 0);
    run(s, 200, NULL);
    assert_true(vigil_ap_fence_busy(&s->ap));
    plan_fence(&s->fence);
    assert_int_equal(vigil_ap_fence_reload(&s->ap, s->now), 0);
    run(s, 3000, NULL);
    assert_true(s->ev & VIGIL_AP_EV_AREA);
    assert_false(vigil_ap_fence_busy(&s->ap));
    assert_int_equal(s->ap.count.fence_ok, 2);
    assert_int_equal(s->ap.count.fence_errors, 0);
    assert_int_equal(s->fence.n_area, 4);
    assert_int_equal(s->fence.n_obst, 2);
    assert_int_equal(s->fence.n_pts, 3 + VIGIL_AP_CIRCLE_N);
    assert_near(s->fence.area[0].x, -120, 0.05);
    assert_near(s->fence.area[3].y, 100, 0.05);
    assert_near(s->fence.obst[1].x, 30, 0.05);
    assert_near(s->fence.obst[2].y, 20, 0.05);
    plan_fence(&s->fence);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(discovery_px4),
        cmocka_unit_test(discovery_ardupilot),
        cmocka_unit_test(stream_requests_lost_ack_retried),
        cmocka_unit_test(fence_with_dropped_item),
        cmocka_unit_test(circle_becomes_containing_polygon),
        cmocka_unit_test(fence_items_out_of_order),
        cmocka_unit_test(refused_fences_leave_the_area),
        cmocka_unit_test(ned_mapping_of_a_setpoint),
        cmocka_unit_test(mode_changes_leave_and_rejoin),
        cmocka_unit_test(lost_heartbeat_leaves_after_3s),
        cmocka_unit_test(stale_position_holds),
        cmocka_unit_test(offboard_only_when_configured),
        cmocka_unit_test(text_chunked),
        cmocka_unit_test(stage_lent_by_the_planner_workspace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
