/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/autopilot_model.c - the autopilot's side of the link and the
 * vehicle (autopilot_model.h). Message, command and enum numbers are those
 * of common.xml (mavlink/mavlink, message_definitions/v1.0); PX4's custom
 * main modes (POSCTL 3, OFFBOARD 6, in bits 16..23 of custom_mode) and
 * ArduPilot Copter's mode numbers (GUIDED 4, LOITER 5) are those of the
 * two autopilots' sources. docs/design/autopilot.md.
 */
#include "autopilot_model.h"

#include <math.h>
#include <string.h>

#include "vigil/geo.h"

#define CMD_DO_SET_MODE 176u
#define CMD_SET_MESSAGE_INTERVAL 511u
#define FENCE_INCL 5001u
#define FENCE_EXCL 5002u
#define MISSION_TYPE_FENCE 1u
#define PX4_POSCTL 3u
#define PX4_OFFBOARD 6u
#define AP_GUIDED 4u
#define AP_LOITER 5u
#define RESULT_ACCEPTED 0u
#define RESULT_TEMP_REJECTED 1u
#define RESULT_UNSUPPORTED 3u

enum { Q_ACK, Q_COUNT, Q_ITEM, Q_MIS_ACK };

static const uint32_t stream_id[APM_STREAMS] = {
    VIGIL_MAV_ID_LOCAL_POSITION_NED, VIGIL_MAV_ID_GLOBAL_POSITION_INT,
    VIGIL_MAV_ID_HOME_POSITION, VIGIL_MAV_ID_EXTENDED_SYS_STATE};

/* ---- random draws (splitmix64; Box-Muller) ------------------------------- */

static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) /* (0, 1] */
{
    return ((double)(next_u64(s) >> 11) + 1.0) / 9007199254740992.0;
}

static double gauss(uint64_t *s)
{
    double u = uniform01(s), v = uniform01(s);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* A first-order Gauss-Markov step of x: steady deviation sd, time tau. */
static double markov(uint64_t *s, double x, double sd, double tau, double dt)
{
    if (!(sd > 0.0))
        return 0.0;
    double a = exp(-dt / tau);
    return a * x + sd * sqrt(1.0 - a * a) * gauss(s);
}

/* ---- geodesy (double, WGS-84) ----------------------------------------------- */

#define WGS_A 6378137.0
#define WGS_F (1.0 / 298.257223563)
#define DEG (3.14159265358979323846 / 180.0)

static void enu_of(double lat0, double lon0, double lat, double lon, double *e, double *n)
{
    double e2 = WGS_F * (2.0 - WGS_F);
    double s0 = sin(lat0), c0 = cos(lat0), s = sin(lat), c = cos(lat);
    double n0 = WGS_A / sqrt(1.0 - e2 * s0 * s0), nn = WGS_A / sqrt(1.0 - e2 * s * s);
    double dx = nn * c * cos(lon) - n0 * c0 * cos(lon0);
    double dy = nn * c * sin(lon) - n0 * c0 * sin(lon0);
    double dz = nn * (1.0 - e2) * s - n0 * (1.0 - e2) * s0;
    *e = -sin(lon0) * dx + cos(lon0) * dy;
    *n = -s0 * (cos(lon0) * dx + sin(lon0) * dy) + c0 * dz;
}

void apm_geodetic(int32_t lat0_e7, int32_t lon0_e7, double x, double y, int32_t *lat_e7,
                  int32_t *lon_e7)
{
    double lat0 = lat0_e7 * 1e-7 * DEG, lon0 = lon0_e7 * 1e-7 * DEG;
    double lat = lat0 + y / WGS_A, lon = lon0 + x / (WGS_A * cos(lat0));
    /* Newton's method on the local radii: converges to well under a
     * millimetre in a few steps within the fence's range */
    for (int k = 0; k < 8; k++) {
        double e, n;
        enu_of(lat0, lon0, lat, lon, &e, &n);
        lat += (y - n) / WGS_A;
        lon += (x - e) / (WGS_A * cos(lat));
    }
    double la = lat / DEG * 1e7, lo = lon / DEG * 1e7;
    if (lo > 1800000000.0)
        lo -= 3600000000.0;
    if (lo < -1800000000.0)
        lo += 3600000000.0;
    *lat_e7 = (int32_t)llround(la);
    *lon_e7 = (int32_t)llround(lo);
}

/* ---- set-up ------------------------------------------------------------------ */

static void add_poly(struct apm *m, uint16_t cmd, const float (*v)[2], int n)
{
    for (int k = 0; k < n && m->n_items < APM_ITEMS_MAX; k++) {
        struct apm_item *it = &m->item[m->n_items++];
        apm_geodetic(m->home_lat, m->home_lon, v[k][0], v[k][1], &it->lat, &it->lon);
        it->cmd = cmd;
        it->n = (uint16_t)n;
    }
}

static void rect_poly(const struct sim_rect *r, float v[4][2])
{
    v[0][0] = r->x0; v[0][1] = r->y0;
    v[1][0] = r->x1; v[1][1] = r->y0;
    v[2][0] = r->x1; v[2][1] = r->y1;
    v[3][0] = r->x0; v[3][1] = r->y1;
}

void apm_init(struct apm *m, const struct sim_scenario *sc, int slot, const float pos[3])
{
    memset(m, 0, sizeof *m);
    m->p = &sc->ap;
    m->kind = sc->ap.kind;
    vigil_mav_rx_init(&m->rx, NULL);
    m->tx.sys = APM_SYS;
    m->tx.comp = APM_COMP;
    m->home_lat = sc->ap.home_lat;
    m->home_lon = sc->ap.home_lon;
    m->pilot_until = -1;
    m->silent_until = -1;
    m->t_lost = -1;
    m->t_hb = INT64_MIN;
    m->rng = sc->seed ^ (0xA076BEEF5A1E0000ull + (uint64_t)sc->uav[slot].id * 0x9E3779B97F4A7C15ull);
    (void)next_u64(&m->rng);
    float v[4][2];
    if (sc->n_apoly > 0) {
        add_poly(m, FENCE_INCL, (const float (*)[2])sc->apoly, sc->n_apoly);
    } else {
        rect_poly(&sc->area, v);
        add_poly(m, FENCE_INCL, (const float (*)[2])v, 4);
    }
    for (int i = 0; i < sc->n_obst; i++) {
        rect_poly(&sc->obst[i], v);
        add_poly(m, FENCE_EXCL, (const float (*)[2])v, 4);
    }
    for (int i = 0, at = 0; i < sc->n_opoly; at += sc->opoly_n[i++])
        add_poly(m, FENCE_EXCL, (const float (*)[2])(sc->opoly + at), sc->opoly_n[i]);
    apm_place(m, pos);
    m->mode = APM_HOLD;
}

void apm_place(struct apm *m, const float pos[3])
{
    for (int k = 0; k < 3; k++) {
        m->pos[k] = m->hold[k] = pos[k];
        m->vel[k] = 0.0;
    }
}

static void to_hold(struct apm *m)
{
    m->mode = APM_HOLD;
    memcpy(m->hold, m->pos, sizeof m->hold);
}

void apm_takeover(struct apm *m, int64_t now, int64_t dur)
{
    m->pilot_holds = 1;
    m->pilot_until = now + dur;
    if (m->mode == APM_AUTO)
        to_hold(m);
}

void apm_reboot(struct apm *m, int64_t now, int64_t dur)
{
    m->silent_until = now + dur;
    m->count.reboots++;
    to_hold(m);
    for (int k = 0; k < APM_STREAMS; k++)
        m->interval[k] = 0;
    m->nq = 0;
    m->has_sp = 0;
    m->t_lost = -1;
    vigil_mav_rx_init(&m->rx, NULL);
}

int apm_fence_scenario(const struct sim_scenario *sc, struct sim_scenario *out)
{
    static struct apm m; /* its items only */
    float pos[3] = { 0, 0, 0 };
    struct vigil_geo_home g;
    apm_init(&m, sc, 0, pos);
    if (out != sc)
        memcpy(out, sc, sizeof *out);
    if (vigil_geo_home(&g, m.home_lat, m.home_lon) != 0)
        return -1;
    out->n_apoly = 0;
    out->n_obst = 0;
    out->n_opoly = 0;
    out->n_opoly_pts = 0;
    for (int k = 0; k < m.n_items; k++) {
        float x, y;
        if (vigil_geo_local(&g, m.item[k].lat, m.item[k].lon, &x, &y) != 0)
            return -1;
        if (m.item[k].cmd == FENCE_INCL) {
            out->apoly[out->n_apoly][0] = x;
            out->apoly[out->n_apoly][1] = y;
            out->n_apoly++;
        } else {
            out->opoly[out->n_opoly_pts][0] = x;
            out->opoly[out->n_opoly_pts][1] = y;
            out->n_opoly_pts++;
            if (k == 0 || m.item[k - 1].cmd != FENCE_EXCL || out->opoly_n[out->n_opoly - 1] ==
                                                                  m.item[k - 1].n)
                out->opoly_n[out->n_opoly++] = 0;
            out->opoly_n[out->n_opoly - 1]++;
        }
    }
    return 0;
}

/* ---- the mode rules ---------------------------------------------------------- */

/* PX4: a stream above 2 Hz (no gap over of_detect) for more than 1 s. */
static int px4_stream_ok(const struct apm *m, int64_t now)
{
    int64_t gap = (int64_t)llround(m->p->of_detect * 1000.0);
    return m->has_sp && now - m->t_sp <= gap && now - m->t_run > 1000;
}

static int may_enter(const struct apm *m, int64_t now)
{
    return m->kind != SIM_AP_PX4 || px4_stream_ok(m, now);
}

static void rules(struct apm *m, int64_t now)
{
    if (m->pilot_holds && now >= m->pilot_until) {
        m->pilot_holds = 0;
        m->pilot_until = -1;
    }
    if (m->mode == APM_AUTO && m->kind == SIM_AP_PX4) {
        int64_t gap = (int64_t)llround(m->p->of_detect * 1000.0);
        if (m->t_lost < 0 && now - m->t_sp > gap) {
            m->t_lost = m->t_sp + gap;
            m->count.lost++;
        }
        if (m->t_lost >= 0 && now - m->t_sp <= gap)
            m->t_lost = -1; /* the stream came back before the failsafe */
        if (m->t_lost >= 0 && now - m->t_lost >= (int64_t)llround(m->p->of_loss_t * 1000.0)) {
            m->count.failsafes++;
            m->t_lost = -1;
            to_hold(m); /* COM_OBL_RC_ACT's default: Position mode */
        }
    }
    if (m->mode == APM_AUTO && m->kind == SIM_AP_ARDUPILOT && m->has_sp && !m->sp_stopped &&
        now - m->t_sp > (int64_t)llround(m->p->guid_timeout * 1000.0)) {
        m->sp_stopped = 1; /* GUID_TIMEOUT: zero velocity where it is */
        m->count.timeouts++;
        memcpy(m->hold, m->pos, sizeof m->hold);
    }
    /* the pilot engages OFFBOARD / GUIDED whenever it is allowed */
    if (m->mode != APM_AUTO && !m->pilot_holds && may_enter(m, now) &&
        (m->kind != SIM_AP_PX4 || m->has_sp)) {
        m->mode = APM_AUTO;
        m->t_lost = -1;
        m->count.entries++;
    }
}

/* ---- sending ------------------------------------------------------------------ */

struct obuf { uint8_t *p; size_t cap, n; struct apm *m; };

static void put(struct obuf *o, const struct vigil_mav_msg *msg, const void *v)
{
    uint8_t f[VIGIL_MAV_FRAME_MAX];
    int n = vigil_mav_send(&o->m->tx, msg, v, f, sizeof f);
    if (n > 0 && o->n + (size_t)n <= o->cap) {
        memcpy(o->p + o->n, f, (size_t)n);
        o->n += (size_t)n;
        o->m->count.frames_out++;
        o->m->count.bytes_out += (uint32_t)n;
    }
}

#define MSG(N) (&vigil_mav_msgs[VIGIL_MAV_MSG_##N])

static uint32_t custom_mode(const struct apm *m)
{
    if (m->kind == SIM_AP_ARDUPILOT)
        return m->mode == APM_AUTO ? AP_GUIDED : AP_LOITER;
    return (uint32_t)(m->mode == APM_AUTO ? PX4_OFFBOARD : PX4_POSCTL) << 16;
}

static void send_stream(struct apm *m, struct obuf *o, int k, int64_t now)
{
    uint32_t boot = (uint32_t)(now & 0xFFFFFFFF);
    double e = m->pos[0], n = m->pos[1];
    if (m->kind != SIM_AP_IDEAL) { /* what the GPS and the estimator report */
        e += m->bias[0] + m->p->gps_sigma * gauss(&m->rng);
        n += m->bias[1] + m->p->gps_sigma * gauss(&m->rng);
    }
    switch (k) {
    case 0: {
        struct vigil_mav_local_position_ned lp = {
            boot, (float)n, (float)e, (float)-m->pos[2],
            (float)m->vel[1], (float)m->vel[0], (float)-m->vel[2]};
        put(o, MSG(LOCAL_POSITION_NED), &lp);
        break;
    }
    case 1: {
        struct vigil_mav_global_position_int gp;
        memset(&gp, 0, sizeof gp);
        gp.time_boot_ms = boot;
        apm_geodetic(m->home_lat, m->home_lon, e, n, &gp.lat, &gp.lon);
        gp.alt = gp.relative_alt = (int32_t)llround(m->pos[2] * 1000.0);
        gp.vx = (int16_t)lround(m->vel[1] * 100.0);
        gp.vy = (int16_t)lround(m->vel[0] * 100.0);
        gp.vz = (int16_t)lround(-m->vel[2] * 100.0);
        gp.hdg = 65535u; /* unknown */
        put(o, MSG(GLOBAL_POSITION_INT), &gp);
        break;
    }
    case 2: {
        struct vigil_mav_home_position h;
        memset(&h, 0, sizeof h);
        h.latitude = m->home_lat;
        h.longitude = m->home_lon;
        h.q[0] = 1.0f;
        put(o, MSG(HOME_POSITION), &h);
        break;
    }
    default: {
        struct vigil_mav_extended_sys_state x = {0, 2}; /* MAV_LANDED_STATE_IN_AIR */
        put(o, MSG(EXTENDED_SYS_STATE), &x);
        break;
    }
    }
}

static void send_queued(struct apm *m, struct obuf *o)
{
    for (int i = 0; i < m->nq; i++) {
        if (m->q[i].what == Q_ACK) {
            struct vigil_mav_command_ack a;
            memset(&a, 0, sizeof a);
            a.command = m->q[i].arg;
            a.result = m->q[i].result;
            a.target_system = m->peer_sys;
            a.target_component = m->peer_comp;
            put(o, MSG(COMMAND_ACK), &a);
        } else if (m->q[i].what == Q_COUNT) {
            struct vigil_mav_mission_count c = {m->peer_sys, m->peer_comp,
                                                (uint16_t)m->n_items, MISSION_TYPE_FENCE, 0};
            put(o, MSG(MISSION_COUNT), &c);
        } else if (m->q[i].what == Q_ITEM) {
            const struct apm_item *it = &m->item[m->q[i].arg];
            struct vigil_mav_mission_item_int mi;
            memset(&mi, 0, sizeof mi);
            mi.target_system = m->peer_sys;
            mi.target_component = m->peer_comp;
            mi.seq = m->q[i].arg;
            mi.frame = 0; /* MAV_FRAME_GLOBAL */
            mi.command = it->cmd;
            mi.param1 = (float)it->n;
            mi.x = it->lat;
            mi.y = it->lon;
            mi.mission_type = MISSION_TYPE_FENCE;
            put(o, MSG(MISSION_ITEM_INT), &mi);
            m->count.items++;
        } else {
            struct vigil_mav_mission_ack a = {m->peer_sys, m->peer_comp, m->q[i].result,
                                              MISSION_TYPE_FENCE, 0};
            put(o, MSG(MISSION_ACK), &a);
        }
    }
    m->nq = 0;
}

size_t apm_out(struct apm *m, int64_t now, uint8_t *out, size_t cap)
{
    struct obuf o = {out, cap, 0, m};
    if (m->silent_until >= 0) {
        if (now < m->silent_until)
            return 0;
        m->silent_until = -1;
        m->t_hb = INT64_MIN;
    }
    rules(m, now);
    if (m->t_hb == INT64_MIN || now - m->t_hb >= 1000) {
        /* MAV_TYPE_QUADROTOR (2); base_mode: custom mode enabled (1), armed (128) */
        struct vigil_mav_heartbeat hb = {2, m->kind == SIM_AP_ARDUPILOT ? 3 : 12, 129,
                                         custom_mode(m), 4, 3};
        put(&o, MSG(HEARTBEAT), &hb);
        m->t_hb = now;
    }
    send_queued(m, &o);
    for (int k = 0; k < APM_STREAMS; k++) {
        if (m->interval[k] <= 0)
            continue;
        /* one frame per period due; a period shorter than the call's
         * spacing sends several, as the rate asks */
        for (int guard = 0; guard < 16 && m->next[k] <= now; guard++) {
            send_stream(m, &o, k, now);
            m->next[k] += m->interval[k];
        }
        if (m->next[k] <= now)
            m->next[k] = now + m->interval[k];
    }
    return o.n;
}

/* ---- receiving ----------------------------------------------------------------- */

static void queue(struct apm *m, uint8_t what, uint16_t arg, uint8_t result)
{
    if (m->nq < APM_QUEUE) {
        m->q[m->nq].what = what;
        m->q[m->nq].arg = arg;
        m->q[m->nq].result = result;
        m->nq++;
    }
}

static void on_command(struct apm *m, const struct vigil_mav_command_long *c, int64_t now)
{
    uint8_t res = RESULT_UNSUPPORTED;
    if (c->command == CMD_SET_MESSAGE_INTERVAL) {
        for (int k = 0; k < APM_STREAMS; k++)
            if ((uint32_t)c->param1 == stream_id[k]) {
                /* -1: off; 0: the default rate (1 Hz here); else microseconds */
                int64_t ms = c->param2 < 0.0f ? 0
                             : c->param2 == 0.0f ? 1000 : (int64_t)llround(c->param2 / 1000.0);
                m->interval[k] = ms > 0 ? ms : (c->param2 < 0.0f ? 0 : 1);
                m->next[k] = now;
                res = RESULT_ACCEPTED;
            }
    } else if (c->command == CMD_DO_SET_MODE) {
        uint32_t want = m->kind == SIM_AP_ARDUPILOT ? AP_GUIDED : PX4_OFFBOARD;
        if (((int)c->param1 & 1) && (uint32_t)c->param2 == want) {
            if (!m->pilot_holds && may_enter(m, now)) {
                if (m->mode != APM_AUTO)
                    m->count.entries++;
                m->mode = APM_AUTO;
                m->t_lost = -1;
                res = RESULT_ACCEPTED;
            } else {
                m->count.refused++;
                res = RESULT_TEMP_REJECTED;
            }
        }
    }
    queue(m, Q_ACK, c->command, res);
}

static void on_setpoint(struct apm *m, const struct vigil_mav_set_position_target_local_ned *s,
                        int64_t now)
{
    if (s->coordinate_frame != 1u) /* MAV_FRAME_LOCAL_NED only */
        return;
    float v[7] = {s->x, s->y, s->z, s->vx, s->vy, s->vz, s->yaw};
    for (int k = 0; k < 7; k++)
        if (!isfinite(v[k]))
            return;
    int64_t gap = (int64_t)llround(m->p->of_detect * 1000.0);
    if (!m->has_sp || now - m->t_sp > gap)
        m->t_run = now; /* a new run of the stream */
    memcpy(m->sp, v, sizeof v);
    m->has_sp = 1;
    m->sp_stopped = 0;
    m->t_sp = now;
    m->count.setpoints++;
}

static void on_frame(struct apm *m, const struct vigil_mav_frame *f, int64_t now)
{
    union {
        struct vigil_mav_command_long cl;
        struct vigil_mav_set_position_target_local_ned sp;
        struct vigil_mav_mission_request_list rl;
        struct vigil_mav_mission_request_int ri;
        struct vigil_mav_mission_ack ma;
    } u;
    if (f->msgid == VIGIL_MAV_ID_HEARTBEAT)
        return;
    m->peer_sys = f->sys;
    m->peer_comp = f->comp;
    switch (f->msgid) {
    case VIGIL_MAV_ID_COMMAND_LONG:
        if (vigil_mav_command_long_decode(f, &u.cl) == 0 && u.cl.target_system == APM_SYS)
            on_command(m, &u.cl, now);
        break;
    case VIGIL_MAV_ID_SET_POSITION_TARGET_LOCAL_NED:
        if (vigil_mav_set_position_target_local_ned_decode(f, &u.sp) == 0 &&
            u.sp.target_system == APM_SYS)
            on_setpoint(m, &u.sp, now);
        break;
    case VIGIL_MAV_ID_MISSION_REQUEST_LIST:
        if (vigil_mav_mission_request_list_decode(f, &u.rl) == 0 &&
            u.rl.mission_type == MISSION_TYPE_FENCE)
            queue(m, Q_COUNT, 0, 0);
        break;
    case VIGIL_MAV_ID_MISSION_REQUEST_INT:
        if (vigil_mav_mission_request_int_decode(f, &u.ri) == 0 &&
            u.ri.mission_type == MISSION_TYPE_FENCE) {
            if (u.ri.seq < m->n_items)
                queue(m, Q_ITEM, u.ri.seq, 0);
            else
                queue(m, Q_MIS_ACK, 0, 5); /* MAV_MISSION_INVALID_SEQUENCE... */
        }
        break;
    case VIGIL_MAV_ID_MISSION_ACK:
        if (vigil_mav_mission_ack_decode(f, &u.ma) == 0 &&
            u.ma.mission_type == MISSION_TYPE_FENCE && u.ma.type == 0)
            m->count.fences++;
        break;
    default:
        break;
    }
}

void apm_in(struct apm *m, const uint8_t *in, size_t n, int64_t now)
{
    if (m->silent_until >= 0 && now < m->silent_until)
        return; /* rebooting: the bytes are lost */
    m->count.bytes_in += (uint32_t)n;
    size_t off = 0;
    for (size_t k = 0; k <= n + VIGIL_MAV_FRAME_MAX; k++) {
        size_t used = 0;
        struct vigil_mav_frame f;
        int rc = vigil_mav_parse(&m->rx, off < n ? in + off : NULL, n - off, &used, &f);
        off += used;
        if (rc == VIGIL_MAV_FRAME)
            on_frame(m, &f, now);
        else if (rc < 0)
            m->count.rx_refused++;
        else if (rc == 0)
            break;
    }
}

/* ---- the vehicle ---------------------------------------------------------------- */

/* The target: the companion's setpoint in AUTO (position, velocity feed
 * forward), else the hold point at rest. Mission frame. */
static void target(const struct apm *m, double p[3], double v[3])
{
    if (m->mode == APM_AUTO && m->has_sp && !m->sp_stopped) {
        p[0] = m->sp[1];
        p[1] = m->sp[0];
        p[2] = -m->sp[2];
        v[0] = m->sp[4];
        v[1] = m->sp[3];
        v[2] = -m->sp[5];
    } else {
        memcpy(p, m->hold, 3 * sizeof *p);
        v[0] = v[1] = v[2] = 0.0;
    }
}

/* ideal: straight at the setpoint's speed (at most vmax), as the harness's
 * own kinematics fly */
static void fly_ideal(struct apm *m, double dt, float vmax)
{
    double p[3], v[3];
    if (m->mode != APM_AUTO || !m->has_sp)
        return;
    target(m, p, v);
    float sp = (float)sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    float s = sp < vmax ? sp : vmax;
    float pos[3] = {(float)m->pos[0], (float)m->pos[1], (float)m->pos[2]};
    float dx = (float)p[0] - pos[0], dy = (float)p[1] - pos[1], dz = (float)p[2] - pos[2];
    float d = sqrtf(dx * dx + dy * dy + dz * dz), step = s * (float)dt;
    /* the companion sends no velocity within 1 mm of the target
     * (vigil_ap_setpoint): arrive there, as the kinematics would */
    if (!(s > 0.0f) && !(d <= 1e-3f))
        return;
    if (d <= step || !(s > 0.0f)) {
        pos[0] = (float)p[0];
        pos[1] = (float)p[1];
        pos[2] = (float)p[2];
    } else {
        pos[0] += dx / d * step;
        pos[1] += dy / d * step;
        pos[2] += dz / d * step;
    }
    for (int k = 0; k < 3; k++)
        m->pos[k] = pos[k];
}

void apm_fly(struct apm *m, double dt, float vmax, float pos[3])
{
    m->vmax = vmax;
    if (m->kind == SIM_AP_IDEAL) {
        fly_ideal(m, dt, vmax);
    } else {
        const struct sim_autopilot *a = m->p;
        int steps = 10;
        double h = dt / steps;
        for (int s = 0; s < steps; s++) {
            double p[3], v[3], vd[3], acc[3];
            target(m, p, v);
            m->gust[0] = markov(&m->rng, m->gust[0], a->gust, a->gust_tau, h);
            m->gust[1] = markov(&m->rng, m->gust[1], a->gust, a->gust_tau, h);
            double wind[3] = {a->wind[0] + m->gust[0], a->wind[1] + m->gust[1], 0.0};
            for (int k = 0; k < 3; k++)
                vd[k] = v[k] + a->pos_gain * (p[k] - m->pos[k]);
            double sd = sqrt(vd[0] * vd[0] + vd[1] * vd[1] + vd[2] * vd[2]);
            if (sd > vmax)
                for (int k = 0; k < 3; k++)
                    vd[k] *= vmax / sd;
            for (int k = 0; k < 3; k++)
                acc[k] = a->vel_gain * (vd[k] - m->vel[k]);
            double sa = sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]);
            if (sa > a->accel)
                for (int k = 0; k < 3; k++)
                    acc[k] *= a->accel / sa;
            for (int k = 0; k < 3; k++) {
                m->vel[k] += (acc[k] + a->drag * (wind[k] - m->vel[k])) * h;
                m->pos[k] += m->vel[k] * h;
            }
        }
        m->bias[0] = markov(&m->rng, m->bias[0], a->gps_bias, a->gps_tau, dt);
        m->bias[1] = markov(&m->rng, m->bias[1], a->gps_bias, a->gps_tau, dt);
    }
    for (int k = 0; k < 3; k++)
        pos[k] = (float)m->pos[k];
}
