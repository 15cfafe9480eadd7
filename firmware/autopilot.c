/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The companion's side of the MAVLink conversation (vigil/autopilot.h).
 * Message and command numbers are those of common.xml (mavlink/mavlink,
 * message_definitions/v1.0); PX4's custom main mode OFFBOARD (6, in bits
 * 16..23 of custom_mode) and ArduPilot Copter's GUIDED (4) are those of
 * the two autopilots' sources. docs/design/autopilot.md.
 */
#include "vigil/autopilot.h"
#include "vigil/fmath.h"

#include <math.h>
#include <string.h>

#define CMD_DO_SET_MODE 176u
#define CMD_SET_MESSAGE_INTERVAL 511u
#define FENCE_RETURN 5000u
#define FENCE_INCL 5001u
#define FENCE_EXCL 5002u
#define FENCE_CIRCLE_INCL 5003u
#define FENCE_CIRCLE_EXCL 5004u
#define MISSION_TYPE_FENCE 1u
#define ACK_ACCEPTED 0u
#define ACK_ERROR 1u
#define ACK_UNSUPPORTED 3u
#define ACK_NO_SPACE 4u
#define CMD_STREAMS 4u   /* ap->cmd 0..3: the stream requests */
#define CMD_MODE 4u
#define CMD_IDLE 5u

/* The fixed STATUSTEXTs (ap->pend_text bit i), severities of MAV_SEVERITY. */
enum { T_TIMEOUT, T_ORDER, T_COUNT, T_TWO, T_MISMATCH, T_FEW, T_NOAREA, T_ITEM,
       T_LIMIT, T_OK, T_EMPTY, T_STREAM, T_MODE, T_LOST, T_N };
/* NUL-separated in T_* order; those before T_STREAM follow "fence: " */
static const char texts[] =
    "timeout\0item out of order\0count over limit\0two inclusion polygons\0"
    "vertex counts disagree\0polygon under 3 vertices\0no inclusion polygon\0"
    "item refused\0over the vertex limits\0area read\0empty\0"
    "stream request failed\0mode request failed\0autopilot heartbeat lost";
/* 2 critical, 3 error, 4 warning, 5 notice, 6 info */
static const uint8_t text_sev[T_N] = {4, 5, 3, 3, 3, 3, 3, 3, 3, 6, 4, 4, 4, 2};

static const uint16_t stream_id[CMD_STREAMS] = {
    VIGIL_MAV_ID_LOCAL_POSITION_NED, VIGIL_MAV_ID_GLOBAL_POSITION_INT,
    VIGIL_MAV_ID_HOME_POSITION, VIGIL_MAV_ID_EXTENDED_SYS_STATE};
static const float stream_us[CMD_STREAMS] = {
    (float)VIGIL_AP_LOCAL_US, (float)VIGIL_AP_GLOBAL_US, (float)VIGIL_AP_HOME_US,
    (float)VIGIL_AP_EXT_US};

/* One frame of the table's message idx, from its typed struct. */
static int send_msg(struct vigil_ap *ap, unsigned idx, const void *msg, uint8_t *buf, size_t cap)
{
    return vigil_mav_send(&ap->tx, &vigil_mav_msgs[idx], msg, buf, cap);
}

/* All three finite: x - x is 0 for a finite x, NaN for an infinity or
 * NaN, and NaN survives the sum. */
static int finite3(float a, float b, float c)
{
    return (a - a) + (b - b) + (c - c) == 0.0f;
}

/* now - t >= d, across the wrap of the millisecond clock */
static int after(uint32_t now, uint32_t t, uint32_t d)
{
    return (uint32_t)(now - t) >= d;
}

int vigil_ap_init(struct vigil_ap *ap, const struct vigil_ap_cfg *cfg,
                  struct vigil_ap_fence *fence, struct vigil_ap_fence *stage)
{
    if (ap == NULL || cfg == NULL || fence == NULL || stage == NULL || fence == stage) {
        return VIGIL_ERR_INVAL;
    }
    memset(ap, 0, sizeof *ap);
    vigil_mav_rx_init(&ap->rx, cfg->sign);
    ap->tx.sign = cfg->sign;
    ap->tx.sys = cfg->sys;
    ap->tx.comp = VIGIL_AP_COMP;
    ap->fence = fence;
    ap->stage = stage;
    ap->request_mode = cfg->request_mode != 0u;
    ap->cmd = CMD_IDLE;
    return 0;
}

/* ---- the fence ------------------------------------------------------------- */

static void fence_fail(struct vigil_ap *ap, unsigned text, uint8_t ack)
{
    ap->count.fence_errors++;
    ap->pend_text |= (uint16_t)(1u << text);
    ap->ack_due = 1;
    ap->ack_type = ack;
    ap->fstate = VIGIL_AP_F_FAILED;
    ap->mis_due = 0;
}

static void fence_start(struct vigil_ap *ap)
{
    ap->fstate = VIGIL_AP_F_LIST;
    ap->mis_tries = 0;
    ap->mis_due = 1;
}

/* One item into the stage: 0, or the T_* of its refusal (+1). */
static unsigned fence_item(struct vigil_ap *ap, const struct vigil_mav_mission_item_int *it)
{
    struct vigil_ap_fence *s = ap->stage;
    float x, y;
    if (it->command == FENCE_RETURN) {
        return 0;
    }
    if (it->command != FENCE_INCL && it->command != FENCE_EXCL &&
        it->command != FENCE_CIRCLE_EXCL) {
        return T_ITEM + 1u;
    }
    if (vigil_geo_local(&ap->geo, it->x, it->y, &x, &y) != 0 || !isfinite(it->param1)) {
        return T_ITEM + 1u;
    }
    unsigned total = (unsigned)s->n_area + s->n_pts;
    if (it->command == FENCE_CIRCLE_EXCL) {
        /* the regular octagon whose apothem is the radius (times a margin
         * over float rounding) contains the circle */
        if (ap->open_cmd != 0u) {
            return T_MISMATCH + 1u;
        }
        if (!(it->param1 > 0.0f) || it->param1 > VIGIL_GEO_RANGE_M) {
            return T_ITEM + 1u;
        }
        if (s->n_obst >= VIGIL_POLY_MAX_OBST || total + VIGIL_AP_CIRCLE_N > VIGIL_POLY_MAX_TOTAL) {
            return T_LIMIT + 1u;
        }
        /* (u, v): the vertex's offset, turned by 45 degrees each step */
        float u = it->param1 * 1.0824f, v = 0.0f; /* 1 / cos(pi / 8) = 1.08239 */
        for (unsigned k = 0; k < VIGIL_AP_CIRCLE_N; k++) {
            s->obst[s->n_pts + k].x = x + u;
            s->obst[s->n_pts + k].y = y + v;
            const float t = 0.70710678f * (u - v);
            v = 0.70710678f * (u + v);
            u = t;
        }
        s->obst_n[s->n_obst++] = VIGIL_AP_CIRCLE_N;
        s->n_pts = (uint16_t)(s->n_pts + VIGIL_AP_CIRCLE_N);
        return 0;
    }
    /* a polygon vertex: param1 is the polygon's vertex count */
    float pn = it->param1;
    if (ap->open_cmd == 0u) {
        if (pn < 3.0f) {
            return T_FEW + 1u;
        }
        if (pn > (float)VIGIL_POLY_MAX_VERTS || pn != (float)(uint16_t)pn) {
            return (pn > (float)VIGIL_POLY_MAX_VERTS ? T_LIMIT : T_ITEM) + 1u;
        }
        unsigned n = (unsigned)pn;
        if (it->command == FENCE_INCL && s->n_area > 0u) {
            return T_TWO + 1u;
        }
        if ((it->command == FENCE_EXCL && s->n_obst >= VIGIL_POLY_MAX_OBST) ||
            total + n > VIGIL_POLY_MAX_TOTAL) {
            return T_LIMIT + 1u;
        }
        ap->open_cmd = it->command;
        ap->open_n = (uint16_t)n;
        ap->open_got = 0;
    } else if (it->command != ap->open_cmd || pn != (float)ap->open_n) {
        return T_MISMATCH + 1u;
    }
    struct vigil_pt *p = ap->open_cmd == FENCE_INCL ? &s->area[ap->open_got]
                                                    : &s->obst[s->n_pts + ap->open_got];
    p->x = x;
    p->y = y;
    if (++ap->open_got == ap->open_n) {
        if (ap->open_cmd == FENCE_INCL) {
            s->n_area = ap->open_n;
        } else {
            s->obst_n[s->n_obst++] = ap->open_n;
            s->n_pts = (uint16_t)(s->n_pts + ap->open_n);
        }
        ap->open_cmd = 0;
    }
    return 0;
}

static void fence_finish(struct vigil_ap *ap)
{
    if (ap->open_cmd != 0u) {
        fence_fail(ap, T_MISMATCH, ACK_ERROR);
    } else if (ap->stage->n_area == 0u) {
        fence_fail(ap, T_NOAREA, ACK_ERROR);
    } else {
        *ap->fence = *ap->stage;
        ap->count.fence_ok++;
        ap->events |= VIGIL_AP_EV_AREA;
        ap->pend_text |= 1u << T_OK;
        ap->ack_due = 1;
        ap->ack_type = ACK_ACCEPTED;
        ap->fstate = VIGIL_AP_F_DONE;
        ap->mis_due = 0;
    }
}

static void on_count(struct vigil_ap *ap, const struct vigil_mav_mission_count *mc)
{
    if (ap->fstate != VIGIL_AP_F_LIST || mc->mission_type != MISSION_TYPE_FENCE) {
        return;
    }
    if (mc->count > VIGIL_AP_ITEMS_MAX) {
        fence_fail(ap, T_COUNT, ACK_NO_SPACE);
    } else if (mc->count == 0u) {
        ap->pend_text |= 1u << T_EMPTY;
        ap->ack_due = 1;
        ap->ack_type = ACK_ACCEPTED;
        ap->fstate = VIGIL_AP_F_DONE;
        ap->mis_due = 0;
    } else {
        ap->stage->n_area = 0;
        ap->stage->n_obst = 0;
        ap->stage->n_pts = 0;
        ap->open_cmd = 0;
        ap->fcount = mc->count;
        ap->fidx = 0;
        ap->fstate = VIGIL_AP_F_ITEM;
        ap->mis_tries = 0;
        ap->mis_due = 1;
    }
}

static void on_item(struct vigil_ap *ap, const struct vigil_mav_mission_item_int *it)
{
    if (ap->fstate != VIGIL_AP_F_ITEM || it->mission_type != MISSION_TYPE_FENCE) {
        return;
    }
    if (it->seq != ap->fidx) {
        ap->count.fence_order++;
        ap->pend_text |= 1u << T_ORDER;
        ap->mis_due = 1; /* ask for the one expected again at once */
        return;
    }
    unsigned bad = fence_item(ap, it);
    if (bad != 0u) {
        fence_fail(ap, bad - 1u, bad - 1u == T_LIMIT ? ACK_NO_SPACE
                                 : bad - 1u == T_ITEM ? ACK_UNSUPPORTED : ACK_ERROR);
        return;
    }
    if (++ap->fidx == ap->fcount) {
        fence_finish(ap);
    } else {
        ap->mis_tries = 0;
        ap->mis_due = 1;
    }
}

int vigil_ap_fence_reload(struct vigil_ap *ap, uint32_t now_ms)
{
    (void)now_ms;
    if (ap == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!ap->has_home) {
        return VIGIL_ERR_STATE;
    }
    fence_start(ap);
    return 0;
}

/* ---- receiving --------------------------------------------------------------- */

static void on_heartbeat(struct vigil_ap *ap, const struct vigil_mav_frame *f,
                         const struct vigil_mav_heartbeat *h, uint32_t now)
{
    const struct vigil_mav_heartbeat hb = *h;
    if (ap->kind == VIGIL_AP_NONE) {
        /* an autopilot, not a ground station (6) or another companion
         * (18) that names the autopilot it serves */
        if ((hb.autopilot != VIGIL_AP_PX4 && hb.autopilot != VIGIL_AP_ARDUPILOT) ||
            hb.type == 6u || hb.type == 18u) {
            return;
        }
        ap->kind = hb.autopilot;
        ap->ap_sys = f->sys;
        ap->ap_comp = f->comp;
    } else if (f->sys != ap->ap_sys || f->comp != ap->ap_comp) {
        return;
    }
    ap->t_hb_rx = now;
    /* MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (1) and the mode itself */
    ap->custom_mode = (hb.base_mode & 1u) ? hb.custom_mode : 0xFFFFFFFFu;
    if (!ap->hb_ok) {
        ap->hb_ok = 1;
        ap->events |= VIGIL_AP_EV_FOUND;
        /* (again) after a loss: an autopilot that rebooted forgot the intervals */
        ap->cmd = 0;
        ap->cmd_tries = 0;
        ap->cmd_due = 0;
    }
}

/* The next command: the next stream, then the mode request when asked
 * for (once: after it succeeded or failed it is not sent again). */
static void cmd_next(struct vigil_ap *ap)
{
    if (ap->cmd == CMD_MODE) {
        ap->mode_done = 1;
    }
    ap->cmd++;
    if (ap->cmd >= CMD_MODE && (ap->cmd > CMD_MODE || !ap->request_mode || ap->mode_done)) {
        ap->cmd = CMD_IDLE;
    }
    ap->cmd_tries = 0;
    ap->cmd_due = 0;
}

static void on_ack(struct vigil_ap *ap, const struct vigil_mav_command_ack *a)
{
    if (ap->cmd >= CMD_IDLE || ap->cmd_tries == 0u ||
        a->command != (ap->cmd == CMD_MODE ? CMD_DO_SET_MODE : CMD_SET_MESSAGE_INTERVAL)) {
        return;
    }
    if (a->result != 0u) {
        ap->count.cmd_refused++; /* sent again at the timeout */
        return;
    }
    cmd_next(ap);
}

static void on_frame(struct vigil_ap *ap, const struct vigil_mav_frame *f, uint32_t now)
{
    union {
        struct vigil_mav_heartbeat hb;
        struct vigil_mav_local_position_ned lp;
        struct vigil_mav_home_position home;
        struct vigil_mav_command_ack ack;
        struct vigil_mav_mission_count mc;
        struct vigil_mav_mission_item_int it;
    } m;
    /* a message of the table whose struct fits (those read below do) */
    if (f->msg == NULL || f->msg->size > sizeof m || vigil_mav_decode(f, f->msg, &m) != 0) {
        return;
    }
    if (f->msgid == VIGIL_MAV_ID_HEARTBEAT) {
        on_heartbeat(ap, f, &m.hb, now);
        return;
    }
    if (ap->kind == VIGIL_AP_NONE || f->sys != ap->ap_sys || f->comp != ap->ap_comp) {
        return;
    }
    switch (f->msgid) {
    case VIGIL_MAV_ID_LOCAL_POSITION_NED:
        if (ap->has_home && finite3(m.lp.x, m.lp.y, m.lp.z)) {
            ap->pos[0] = m.lp.y - ap->home[1];
            ap->pos[1] = m.lp.x - ap->home[0];
            ap->pos[2] = ap->home[2] - m.lp.z;
            ap->t_pos = now;
            ap->has_pos = 1;
        }
        break;
    case VIGIL_MAV_ID_HOME_POSITION:
        /* the first home stands: the fence and the setpoints are about it */
        if (!ap->has_home && finite3(m.home.x, m.home.y, m.home.z) &&
            vigil_geo_home(&ap->geo, m.home.latitude, m.home.longitude) == 0) {
            ap->home[0] = m.home.x;
            ap->home[1] = m.home.y;
            ap->home[2] = m.home.z;
            ap->has_home = 1;
        }
        break;
    case VIGIL_MAV_ID_COMMAND_ACK:
        on_ack(ap, &m.ack);
        break;
    case VIGIL_MAV_ID_MISSION_COUNT:
        on_count(ap, &m.mc);
        break;
    case VIGIL_MAV_ID_MISSION_ITEM_INT:
        on_item(ap, &m.it);
        break;
    default:
        break;
    }
}

int vigil_ap_rx(struct vigil_ap *ap, const uint8_t *in, size_t n, uint32_t now_ms)
{
    if (ap == NULL || (n > 0u && in == NULL)) {
        return VIGIL_ERR_INVAL;
    }
    int frames = 0;
    size_t off = 0;
    /* every event drops at least one byte of those held or given */
    for (size_t k = 0; k <= n + VIGIL_MAV_FRAME_MAX; k++) {
        size_t used = 0;
        struct vigil_mav_frame f;
        int rc = vigil_mav_parse(&ap->rx, off < n ? in + off : NULL, n - off, &used, &f);
        off += used;
        if (rc == VIGIL_MAV_FRAME) {
            on_frame(ap, &f, now_ms);
            frames++;
        } else if (rc < 0) {
            ap->count.rx_refused++;
        } else if (rc == 0) {
            break;
        }
    }
    return frames;
}

/* ---- the tick ------------------------------------------------------------------ */

static int in_control(const struct vigil_ap *ap)
{
    if (!ap->hb_ok) {
        return 0;
    }
    if (ap->kind == VIGIL_AP_PX4) {
        return ((ap->custom_mode >> 16) & 0xFFu) == 6u && ap->custom_mode != 0xFFFFFFFFu;
    }
    return ap->custom_mode == 4u;
}

unsigned vigil_ap_tick(struct vigil_ap *ap, uint32_t now)
{
    if (ap == NULL) {
        return 0;
    }
    if (ap->hb_ok && after(now, ap->t_hb_rx, VIGIL_AP_HB_LOST_MS)) {
        ap->hb_ok = 0;
        ap->count.hb_lost++;
        ap->pend_text |= 1u << T_LOST;
    }
    int c = in_control(ap);
    if (c && !ap->control) {
        ap->events |= VIGIL_AP_EV_JOIN;
        ap->count.joins++;
        if (ap->cmd == CMD_MODE) {
            ap->mode_done = 1; /* the operator switched already */
            ap->cmd = CMD_IDLE;
        }
    } else if (!c && ap->control) {
        ap->events |= VIGIL_AP_EV_LEAVE;
        ap->count.leaves++;
    }
    ap->control = (uint8_t)c;
    /* the command in flight */
    int ready = ap->hb_ok && ap->cmd < CMD_IDLE;
    if (ready && ap->cmd == CMD_MODE) {
        ready = !c && ap->has_sp && ap->started && !after(now, ap->t_sp, VIGIL_AP_STALE_MS) &&
                after(now, ap->t_run, VIGIL_AP_MODE_AFTER_MS + 1u);
    }
    if (ready && !ap->cmd_due) {
        if (ap->cmd_tries == 0u) {
            ap->cmd_due = 1;
        } else if (after(now, ap->t_cmd, VIGIL_AP_CMD_MS)) {
            if (ap->cmd_tries > VIGIL_AP_RETRIES) {
                ap->count.cmd_failed++;
                ap->pend_text |= (uint16_t)(1u << (ap->cmd == CMD_MODE ? T_MODE : T_STREAM));
                cmd_next(ap);
            } else {
                ap->cmd_due = 1;
            }
        }
    }
    /* the fence download */
    if (ap->fstate == VIGIL_AP_F_WAIT && ap->has_home && ap->hb_ok) {
        fence_start(ap);
    } else if ((ap->fstate == VIGIL_AP_F_LIST || ap->fstate == VIGIL_AP_F_ITEM) &&
               !ap->mis_due && ap->mis_tries > 0u && after(now, ap->t_mis, VIGIL_AP_MIS_MS)) {
        if (ap->mis_tries > VIGIL_AP_RETRIES) {
            fence_fail(ap, T_TIMEOUT, ACK_ERROR);
        } else {
            ap->mis_due = 1;
        }
    }
    unsigned ev = ap->events;
    ap->events = 0;
    return ev;
}

/* ---- sending ------------------------------------------------------------------- */

/* One STATUSTEXT of the n0 bytes at s0 then the n bytes at s (n0 + n <= 50). */
static int send_text(struct vigil_ap *ap, uint8_t sev, const char *s0, size_t n0, const char *s,
                     size_t n, uint16_t id, uint8_t chunk, uint8_t *buf, size_t cap)
{
    struct vigil_mav_statustext st;
    memset(&st, 0, sizeof st);
    st.severity = sev;
    memcpy(st.text, s0, n0);
    memcpy(st.text + n0, s, n);
    st.id = id;
    st.chunk_seq = chunk;
    int rc = send_msg(ap, VIGIL_MAV_MSG_STATUSTEXT, &st, buf, cap);
    if (rc > 0) {
        ap->count.texts++;
    }
    return rc;
}

int vigil_ap_text(struct vigil_ap *ap, uint8_t severity, const char *text, uint8_t *buf,
                  size_t cap)
{
    if (ap == NULL || text == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (severity > 7u) {
        return VIGIL_ERR_RANGE;
    }
    size_t len = 0;
    while (len <= 255u * 50u && text[len] != '\0') {
        len++;
    }
    size_t chunks = len <= 50u ? 1u : len / 50u + 1u;
    if (chunks > 255u) {
        return VIGIL_ERR_RANGE;
    }
    if (cap < (chunks - 1u) * 79u + VIGIL_MAV_FRAME_MAX) {
        return VIGIL_ERR_NOSPC;
    }
    uint16_t id = 0;
    if (chunks > 1u) {
        id = (uint16_t)(ap->count.texts + 1u);
        id = id != 0u ? id : 1u;
    }
    size_t o = 0;
    for (size_t c = 0; c < chunks; c++) {
        size_t n = len - c * 50u < 50u ? len - c * 50u : 50u;
        int rc = send_text(ap, severity, text, 0, text + c * 50u, n, id, (uint8_t)c, buf + o,
                           cap - o);
        if (rc < 0) {
            return rc;
        }
        o += (size_t)rc;
    }
    return (int)o;
}

int vigil_ap_tx(struct vigil_ap *ap, uint8_t *buf, size_t cap, uint32_t now)
{
    if (ap == NULL || buf == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (cap < VIGIL_MAV_FRAME_MAX) {
        return VIGIL_ERR_NOSPC;
    }
    union {
        struct vigil_mav_heartbeat hb;
        struct vigil_mav_mission_ack ma;
        struct vigil_mav_command_long cl;
        struct vigil_mav_mission_request_list rl;
        struct vigil_mav_mission_request_int ri;
        struct vigil_mav_set_position_target_local_ned sp;
    } m;
    memset(&m, 0, sizeof m);
    unsigned idx;
    if (!ap->started || after(now, ap->t_hb_tx, VIGIL_AP_HB_MS)) {
        /* MAV_TYPE_ONBOARD_CONTROLLER (18), MAV_AUTOPILOT_INVALID (8),
         * MAV_STATE_ACTIVE (4), MAVLink 2 (3) */
        m.hb.type = 18;
        m.hb.autopilot = 8;
        m.hb.system_status = 4;
        m.hb.mavlink_version = 3;
        idx = VIGIL_MAV_MSG_HEARTBEAT;
    } else if (ap->pend_text != 0u) {
        unsigned i = 0;
        while (i + 1u < T_N && !(ap->pend_text & (1u << i))) {
            i++;
        }
        const char *t = texts;
        for (unsigned k = 0; k < i; k++) {
            t += strlen(t) + 1u;
        }
        int rc = send_text(ap, text_sev[i], "fence: ", i < T_STREAM ? 7u : 0u, t, strlen(t), 0,
                           0, buf, cap);
        if (rc > 0) {
            ap->pend_text &= (uint16_t)~(1u << i);
        }
        return rc;
    } else if (ap->kind == VIGIL_AP_NONE) {
        return 0;
    } else if (ap->ack_due) {
        m.ma.target_system = ap->ap_sys;
        m.ma.target_component = ap->ap_comp;
        m.ma.type = ap->ack_type;
        m.ma.mission_type = MISSION_TYPE_FENCE;
        idx = VIGIL_MAV_MSG_MISSION_ACK;
    } else if (!ap->hb_ok) {
        return 0;
    } else if (ap->cmd_due && ap->cmd < CMD_IDLE) {
        m.cl.target_system = ap->ap_sys;
        m.cl.target_component = ap->ap_comp;
        m.cl.confirmation = ap->cmd_tries;
        if (ap->cmd == CMD_MODE) {
            m.cl.command = CMD_DO_SET_MODE;
            m.cl.param1 = 1.0f; /* MAV_MODE_FLAG_CUSTOM_MODE_ENABLED */
            m.cl.param2 = ap->kind == VIGIL_AP_PX4 ? 6.0f : 4.0f;
        } else {
            m.cl.command = CMD_SET_MESSAGE_INTERVAL;
            m.cl.param1 = (float)stream_id[ap->cmd];
            m.cl.param2 = stream_us[ap->cmd];
        }
        idx = VIGIL_MAV_MSG_COMMAND_LONG;
    } else if (ap->mis_due && ap->fstate == VIGIL_AP_F_LIST) {
        m.rl.target_system = ap->ap_sys;
        m.rl.target_component = ap->ap_comp;
        m.rl.mission_type = MISSION_TYPE_FENCE;
        idx = VIGIL_MAV_MSG_MISSION_REQUEST_LIST;
    } else if (ap->mis_due && ap->fstate == VIGIL_AP_F_ITEM) {
        m.ri.target_system = ap->ap_sys;
        m.ri.target_component = ap->ap_comp;
        m.ri.seq = ap->fidx;
        m.ri.mission_type = MISSION_TYPE_FENCE;
        idx = VIGIL_MAV_MSG_MISSION_REQUEST_INT;
    } else if (ap->has_sp && (!ap->setpoints_ || after(now, ap->t_sp, VIGIL_AP_SP_MS))) {
        m.sp.time_boot_ms = now;
        m.sp.target_system = ap->ap_sys;
        m.sp.target_component = ap->ap_comp;
        m.sp.coordinate_frame = 1; /* MAV_FRAME_LOCAL_NED */
        m.sp.type_mask = VIGIL_AP_TYPE_MASK;
        m.sp.x = ap->sp[0];
        m.sp.y = ap->sp[1];
        m.sp.z = ap->sp[2];
        m.sp.vx = ap->sp[3];
        m.sp.vy = ap->sp[4];
        m.sp.vz = ap->sp[5];
        m.sp.yaw = ap->sp[6];
        idx = VIGIL_MAV_MSG_SET_POSITION_TARGET_LOCAL_NED;
    } else {
        return 0;
    }
    int rc = send_msg(ap, idx, &m, buf, cap);
    if (rc <= 0) {
        return rc;
    }
    switch (idx) {
    case VIGIL_MAV_MSG_HEARTBEAT:
        ap->started = 1;
        ap->t_hb_tx = now;
        break;
    case VIGIL_MAV_MSG_MISSION_ACK:
        ap->ack_due = 0;
        break;
    case VIGIL_MAV_MSG_COMMAND_LONG:
        ap->count.cmd_retries += ap->cmd_tries > 0u;
        ap->cmd_tries++;
        ap->cmd_due = 0;
        ap->t_cmd = now;
        break;
    case VIGIL_MAV_MSG_SET_POSITION_TARGET_LOCAL_NED:
        if (!ap->setpoints_ || after(now, ap->t_sp, VIGIL_AP_STALE_MS)) {
            ap->t_run = now; /* a new run of the stream */
        }
        ap->setpoints_ = 1;
        ap->t_sp = now;
        ap->count.setpoints++;
        break;
    default: /* a mission request */
        ap->count.fence_retries += ap->mis_tries > 0u;
        ap->mis_tries++;
        ap->mis_due = 0;
        ap->t_mis = now;
        break;
    }
    return rc;
}

/* ---- pose and setpoint ---------------------------------------------------------- */

int vigil_ap_pose(const struct vigil_ap *ap, uint32_t now_ms, struct vigil_pose *pose)
{
    if (ap == NULL || pose == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!ap->has_home || !ap->has_pos) {
        return VIGIL_ERR_STATE;
    }
    pose->x = ap->pos[0];
    pose->y = ap->pos[1];
    pose->z = ap->pos[2];
    return after(now_ms, ap->t_pos, VIGIL_AP_STALE_MS + 1u) ? VIGIL_ERR_STALE : 0;
}

int vigil_ap_setpoint(struct vigil_ap *ap, const struct vigil_cmd *cmd, uint32_t now_ms)
{
    if (ap == NULL || cmd == NULL || cmd->mode < VIGIL_CMD_FLY || cmd->mode > VIGIL_CMD_DONE) {
        return VIGIL_ERR_INVAL;
    }
    if (!finite3(cmd->x, cmd->y, cmd->z) || !isfinite(cmd->speed)) {
        return VIGIL_ERR_NONFINITE;
    }
    if (!ap->has_home || !ap->has_pos) {
        return VIGIL_ERR_STATE;
    }
    if (after(now_ms, ap->t_pos, VIGIL_AP_STALE_MS + 1u)) {
        ap->count.held++;
        return VIGIL_ERR_STALE;
    }
    float dx = cmd->x - ap->pos[0], dy = cmd->y - ap->pos[1], dz = cmd->z - ap->pos[2];
    float d = sqrtf(dx * dx + dy * dy + dz * dz);
    float k = cmd->mode == VIGIL_CMD_FLY && d > 1e-3f && cmd->speed > 0.0f ? cmd->speed / d : 0.0f;
    ap->sp[0] = ap->home[0] + cmd->y;
    ap->sp[1] = ap->home[1] + cmd->x;
    ap->sp[2] = ap->home[2] - cmd->z;
    ap->sp[3] = dy * k; /* north */
    ap->sp[4] = dx * k; /* east */
    ap->sp[5] = -dz * k;
    if (k * (dx * dx + dy * dy) > 1e-6f) {
        ap->sp[6] = vigil_atan2f(ap->sp[4], ap->sp[3]);
    }
    ap->has_sp = 1;
    return 0;
}
