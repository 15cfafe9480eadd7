/* host_sim/world.c - clock, events, vehicles, radio and metrics; see world.h. */
#include "world.h"

#include <math.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sim_agent.h"
#include "vigil/err.h"
#include "vigil_batch_t.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_event_t.h"
#include "vigil_frame_t.h"
#include "vigil_pose_t.h"

#define REMOTE_TIMEOUT_MS 10000

static int wfail(struct world *w, const char *msg, int code)
{
    if (!w->err) {
        w->err = -1;
        if (code)
            snprintf(w->errmsg, sizeof w->errmsg, "tick %d: %s: %s", (int)w->tick,
                     msg, vigil_strerror(code));
        else
            snprintf(w->errmsg, sizeof w->errmsg, "tick %d: %s", (int)w->tick, msg);
    }
    return -1;
}

static int64_t tick_us(const struct world *w, int32_t k)
{
    return (int64_t)k * w->sc->tick_ms * 1000;
}

static double tick_s(const struct world *w, int32_t k)
{
    return (double)k * w->sc->tick_ms / 1000.0;
}

static void log_msg(struct world *w, const char *chan, int64_t us, const void *buf,
                    int len)
{
    if (!w->log)
        return;
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = us;
    ev.channellen = (int32_t)strlen(chan);
    ev.channel = (char *)chan;
    ev.datalen = len;
    ev.data = (void *)buf;
    if (lcm_eventlog_write_event(w->log, &ev) == 0)
        w->log_events++;
}

static void log_event(struct world *w, int kind, int uav, int eid, float x, float y)
{
    vigil_event_t m = { .sim_us = tick_us(w, w->tick), .tick = w->tick,
                        .kind = (int8_t)kind, .uav = uav, .event_id = eid,
                        .x = x, .y = y };
    uint8_t buf[256];
    int n = vigil_event_t_encode(buf, 0, sizeof buf, &m);
    if (n > 0)
        log_msg(w, "VIGIL_EVENT", m.sim_us, buf, n);
}

/* ---- LCM: frames sent (memq in-process, or from nodes) ------------------- */

static void stage_tx(struct world *w, int slot, const uint8_t *data, int len)
{
    struct wuav *u = &w->u[slot];
    if (u->nstx >= u->capstx) {
        u->capstx = u->capstx ? 2 * u->capstx : 8;
        u->stx = realloc(u->stx, (size_t)u->capstx * sizeof *u->stx);
        if (!u->stx)
            abort();
    }
    u->stx[u->nstx][0] = (uint8_t)len;
    memcpy(&u->stx[u->nstx][1], data, (size_t)len);
    u->nstx++;
}

static void on_tx(const lcm_recv_buf_t *rb, const char *chan, const vigil_frame_t *m,
                  void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    w->memq_handled++;
    if (m->tick != w->tick || m->src < 1 || m->src > 65534 || m->len < 0 ||
        m->len > RADIO_FRAME_MAX)
        return;
    int slot = w->slot_of[m->src];
    if (slot < 0)
        return;
    stage_tx(w, slot, m->data, m->len);
    log_msg(w, "VIGIL_TX", m->sim_us, rb->data, (int)rb->data_size);
}

static void on_batch(const lcm_recv_buf_t *rb, const char *chan, const vigil_batch_t *m,
                     void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    w->memq_handled++;
    if (m->tick != w->tick || m->n < 0 || m->n > 32)
        return;
    for (int k = 0; k < m->n; k++) {
        if (m->src[k] < 1 || m->src[k] > 65534 || m->len[k] < 0 ||
            m->len[k] > RADIO_FRAME_MAX || w->slot_of[m->src[k]] < 0)
            continue;
        stage_tx(w, w->slot_of[m->src[k]], m->data[k], m->len[k]);
        if (w->log) { /* the log keeps one frame_t per frame, like a node run */
            static vigil_frame_t f;
            f.sim_us = m->sim_us;
            f.tick = m->tick;
            f.src = m->src[k];
            f.dst = 0;
            f.len = m->len[k];
            memset(f.data, 0, sizeof f.data);
            memcpy(f.data, m->data[k], (size_t)m->len[k]);
            uint8_t buf[320];
            int n = vigil_frame_t_encode(buf, 0, sizeof buf, &f);
            if (n > 0)
                log_msg(w, "VIGIL_TX", f.sim_us, buf, n);
        }
    }
}

static void on_done(const lcm_recv_buf_t *rb, const char *chan, const vigil_done_t *m,
                    void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    if (m->tick != w->tick || m->id < 1 || m->id > 65534 || w->slot_of[m->id] < 0)
        return;
    struct wuav *u = &w->u[w->slot_of[m->id]];
    u->got_done = 1;
    u->want_tx = m->ntx;
    u->cmd = (struct vigil_cmd){ m->cx, m->cy, m->cz, m->speed, (uint8_t)m->mode };
    u->s = m->s;
    u->a = m->a;
    u->b = m->b;
    u->vmax = m->vmax;
    u->dir = m->dir;
    u->known = m->known;
    u->rx_ok = (uint32_t)m->rx_ok;
    u->rx_rej = (uint32_t)m->rx_rejected;
    u->moves = (uint32_t)m->moves;
    u->home_moves = (uint32_t)m->home_moves;
    u->has_view = 1;
}

/* ---- init ---------------------------------------------------------------- */

int world_init(struct world *w, const struct sim_scenario *sc,
               const struct world_opts *o)
{
    memset(w, 0, sizeof *w);
    w->sc = sc;
    w->o = *o;
    char err[256];
    if (sim_build_path(sc, &w->path, &w->q, err, sizeof err) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s", err);
        return -1;
    }
    w->grid = sc->mission == 2;
    w->t_cover = -1.0;
    w->L = w->grid ? 0.0f : vigil_path_length(&w->path);
    w->c = sim_radius(sc, sc->z);
    w->n = sc->n_uav;
    if (o->remote && w->n > SIM_MAX_NODES) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: a distributed run takes at most %d UAVs",
                 sc->file, SIM_MAX_NODES);
        return -1;
    }
    w->u = calloc((size_t)w->n, sizeof *w->u);
    w->agents = o->remote ? NULL : calloc((size_t)w->n, sizeof *w->agents);
    if (!o->remote && !w->agents)
        return -1;
    w->pos = calloc((size_t)w->n, sizeof *w->pos);
    w->live = calloc((size_t)w->n, 1);
    w->slot_of = malloc(65536 * sizeof *w->slot_of);
    if (!w->u || !w->pos || !w->live || !w->slot_of)
        return -1;
    for (int i = 0; i < 65536; i++)
        w->slot_of[i] = -1;
    for (int i = 0; i < w->n; i++) {
        w->slot_of[sc->uav[i].id] = (int16_t)i;
        w->u[i].vmax = sc->uav[i].vmax;
        w->u[i].ag = w->agents ? &w->agents[i] : NULL;
        w->u[i].gcell = -1;
        w->u[i].t_done = -1.0;
        for (int e = 0; e < SIM_MAX_INTRUDERS; e++)
            w->u[i].t_know[e] = -1.0;
    }
    struct radio_cfg rc = {
        .rcomm = sc->radio.rcomm, .loss = sc->radio.loss, .dup = sc->radio.dup,
        .reorder = sc->radio.reorder, .corrupt = sc->radio.corrupt,
        .reorder_max = sc->radio.reorder_max, .delay = sc->radio.delay,
        .enabled = o->coop,
    };
    if (radio_init(&w->radio, &rc, sc->seed) != 0)
        return -1;
    double dur = o->duration > 0 ? o->duration : sc->duration;
    double ticks = dur * 1000.0 / sc->tick_ms;
    if (!(ticks >= 1.0) || ticks > 2147483647.0) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "%s: [world] duration: %.0f s at tick %d ms is %.3g ticks (1 .. 2^31 - 1)",
                 sc->file, dur, (int)sc->tick_ms, ticks);
        return -1;
    }
    w->nticks = (int32_t)llround(ticks);
    w->sample_ticks = (int)llround(sc->sample * 1000.0 / sc->tick_ms);
    if (w->sample_ticks < 1)
        w->sample_ticks = 1;
    if ((w->grid ? area_idle_init_grid(&w->area, sc) : area_idle_init(&w->area, sc)) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [area]: no free cell", sc->file);
        return -1;
    }
    if (path_idle_init(&w->pidle, w->grid ? 1.0f : w->L, 0.25f) != 0)
        return -1;
    if (w->grid) {
        w->gvisits = calloc((size_t)(sc->grid.w * sc->grid.h), sizeof *w->gvisits);
        if (!w->gvisits)
            return -1;
    }
    w->n_nodes = (int)ceilf(w->L / (w->c > 0.1f ? w->c : 0.1f)) + 1;
    w->node_last = calloc((size_t)w->n_nodes, sizeof *w->node_last);
    for (int i = 0; i < sc->n_ev; i++)
        if (sc->ev[i].kind == SIM_EV_INTRUDER && w->n_in < SIM_MAX_INTRUDERS) {
            struct intruder *in = &w->in[w->n_in++];
            in->id = sc->ev[i].intruder;
            in->x = sc->ev[i].x;
            in->y = sc->ev[i].y;
            in->t_appear = sc->ev[i].at;
            in->t_detect = -1;
            in->t_all = -1;
        }
    w->dist[w->n_dist++] = (struct disturbance){ 0.0, 0, 0, -1.0 };
    const char *url = o->lcm_url ? o->lcm_url : "memq://";
    w->memq = strncmp(url, "memq://", 7) == 0;
    w->lcm = lcm_create(url);
    if (!w->lcm) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "lcm_create(%s) failed (udpm needs a multicast route: run it in "
                 "a network namespace, see host_sim/netns.sh)", url);
        return -1;
    }
    vigil_frame_t_subscription_t *s = vigil_frame_t_subscribe(w->lcm, "VIGIL_TX", on_tx, w);
    vigil_frame_t_subscription_set_queue_capacity(s, 0);
    w->sub_tx = s;
    vigil_batch_t_subscription_t *sb = vigil_batch_t_subscribe(w->lcm, "VIGIL_TXB", on_batch, w);
    vigil_batch_t_subscription_set_queue_capacity(sb, 0);
    w->sub_txb = sb;
    if (o->remote) {
        vigil_done_t_subscription_t *d = vigil_done_t_subscribe(w->lcm, "VIGIL_DONE", on_done, w);
        vigil_done_t_subscription_set_queue_capacity(d, 0);
        w->sub_done = d;
    }
    if (o->outdir) {
        char p[512];
        snprintf(p, sizeof p, "%s/tracks%s.csv", o->outdir, o->suffix);
        w->f_tracks = fopen(p, "w");
        snprintf(p, sizeof p, "%s/idleness%s.csv", o->outdir, o->suffix);
        w->f_idle = fopen(p, "w");
        if (!w->f_tracks || !w->f_idle) {
            snprintf(w->errmsg, sizeof w->errmsg, "cannot write in %s", o->outdir);
            return -1;
        }
        fprintf(w->f_tracks, "t;id;alive;x;y;z;s;a;b;dir;known\n");
        fprintf(w->f_idle, "Time;Robot;Node;Idleness;Interferences\n");
        if (o->write_log) {
            snprintf(p, sizeof p, "%s/vigil%s.lcmlog", o->outdir, o->suffix);
            w->log = lcm_eventlog_create(p, "w");
            if (!w->log) {
                snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s", p);
                return -1;
            }
        }
    }
    return 0;
}

void world_free(struct world *w)
{
    if (w->f_tracks)
        fclose(w->f_tracks);
    if (w->f_idle)
        fclose(w->f_idle);
    if (w->log)
        lcm_eventlog_destroy(w->log);
    if (w->lcm) {
        if (w->sub_tx)
            vigil_frame_t_unsubscribe(w->lcm, w->sub_tx);
        if (w->sub_txb)
            vigil_batch_t_unsubscribe(w->lcm, w->sub_txb);
        if (w->sub_done)
            vigil_done_t_unsubscribe(w->lcm, w->sub_done);
        lcm_destroy(w->lcm);
    }
    for (int i = 0; w->u && i < w->n; i++)
        free(w->u[i].stx);
    free(w->u);
    free(w->agents);
    free(w->pos);
    free(w->live);
    free(w->slot_of);
    free(w->node_last);
    free(w->gvisits);
    free(w->smp);
    radio_free(&w->radio);
    area_idle_free(&w->area);
    path_idle_free(&w->pidle);
    memset(w, 0, sizeof *w);
}

/* ---- agent operations: direct (in-process) ------------------------------- */

static int is_live(const struct wuav *u)
{
    return u->joined && !u->failed && !u->left;
}

static int uav_join(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    if (u->joined)
        return 0;
    sim_start_pose(w->sc, i, &w->path, u->pos);
    if (!w->o.remote) {
        struct vigil_agent_cfg cfg;
        sim_agent_cfg(w->sc, i, &w->path, &u->key, &cfg);
        int rc = vigil_agent_init(u->ag, &cfg);
        if (rc != 0)
            return wfail(w, "vigil_agent_init", rc);
    }
    u->joined = 1;
    u->prev_s = -1.0f;
    return 0;
}

static void read_view(struct wuav *u)
{
    const struct vigil_patrol_view *v = vigil_agent_view(u->ag);
    if (v) {
        u->s = v->s;
        u->a = v->a;
        u->b = v->b;
        u->dir = v->dir;
        u->vmax = v->vmax;
    }
    const struct vigil_grid *g = vigil_agent_grid(u->ag);
    if (g) {
        u->moves = vigil_grid_moves(g);
        u->home_moves = vigil_grid_home_moves(g);
    }
    u->known = sim_known_mask(u->ag);
    u->has_view = 1;
}

/* ---- steps of a tick ----------------------------------------------------- */

static void add_dist(struct world *w, int kind, int uav)
{
    if (w->n_dist < SIM_MAX_EVENTS + 1)
        w->dist[w->n_dist++] = (struct disturbance){ tick_s(w, w->tick), kind, uav, -1.0 };
}

static int apply_events(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    if (w->tick == 0)
        for (int i = 0; i < w->n; i++)
            if (sc->uav[i].join <= 0.0 && uav_join(w, i) != 0)
                return -1;
    for (int i = 0; i < w->n; i++) {
        int32_t jt = (int32_t)llround(sc->uav[i].join * 1000.0 / sc->tick_ms);
        if (sc->uav[i].join > 0.0 && jt == w->tick && !w->u[i].joined) {
            if (uav_join(w, i) != 0)
                return -1;
            log_event(w, VIGIL_EVENT_T_JOIN, sc->uav[i].id, 0, 0, 0);
            add_dist(w, SIM_EV_JOIN, sc->uav[i].id);
        }
    }
    for (int e = 0; e < sc->n_ev; e++) {
        const struct sim_event *ev = &sc->ev[e];
        if (w->ev_done[e] || (int32_t)llround(ev->at * 1000.0 / sc->tick_ms) > w->tick)
            continue;
        w->ev_done[e] = 1;
        int slot = ev->kind == SIM_EV_INTRUDER ? -1 : w->slot_of[ev->uav];
        struct wuav *u = slot >= 0 ? &w->u[slot] : NULL;
        switch (ev->kind) {
        case SIM_EV_FAIL:
            if (u && is_live(u)) {
                u->failed = 1;
                log_event(w, VIGIL_EVENT_T_FAIL, ev->uav, 0, 0, 0);
                add_dist(w, SIM_EV_FAIL, ev->uav);
            }
            break;
        case SIM_EV_LEAVE:
            if (u && is_live(u) && !u->leaving) {
                u->leaving = 1;
                if (w->o.remote)
                    u->do_leave = 1;
                else
                    vigil_agent_leave(u->ag);
                log_event(w, VIGIL_EVENT_T_LEAVE, ev->uav, 0, 0, 0);
                add_dist(w, SIM_EV_LEAVE, ev->uav);
            }
            break;
        case SIM_EV_SPEED:
            if (u && is_live(u)) {
                if (w->o.remote) {
                    u->set_speed = ev->speed;
                } else {
                    int rc = vigil_agent_set_speed(u->ag, ev->speed);
                    if (rc != 0)
                        return wfail(w, "vigil_agent_set_speed", rc);
                }
                u->vmax = ev->speed;
                log_event(w, VIGIL_EVENT_T_SPEED, ev->uav, 0, ev->speed, 0);
                add_dist(w, SIM_EV_SPEED, ev->uav);
            }
            break;
        case SIM_EV_INTRUDER:
            for (int k = 0; k < w->n_in; k++)
                if (w->in[k].id == ev->intruder && !w->in[k].active) {
                    w->in[k].active = 1;
                    log_event(w, VIGIL_EVENT_T_INTRUDER, 0, ev->intruder, ev->x, ev->y);
                }
            break;
        default:
            break;
        }
    }
    return 0;
}

static int deliver(struct world *w)
{
    const struct radio_delivery *d;
    size_t nd = radio_due(&w->radio, w->tick, &d);
    uint32_t now = (uint32_t)(tick_us(w, w->tick) / 1000u); /* ms, wraps at 2^32 ms like a flight clock */
    for (size_t i = 0; i < nd; i++) {
        struct wuav *u = &w->u[d[i].dst];
        size_t len;
        int src;
        const uint8_t *p = radio_payload(&w->radio, &d[i], &len, &src);
        if (!is_live(u)) {
            w->rx_dead++;
            continue;
        }
        if (w->o.remote) {
            vigil_frame_t m;
            memset(&m, 0, sizeof m);
            m.sim_us = tick_us(w, w->tick);
            m.tick = w->tick;
            m.src = w->sc->uav[src].id;
            m.dst = w->sc->uav[d[i].dst].id;
            m.len = (int32_t)len;
            memcpy(m.data, p, len);
            char chan[32];
            snprintf(chan, sizeof chan, "VIGIL_RX_%d", (int)m.dst);
            if (vigil_frame_t_publish(w->lcm, chan, &m) != 0)
                return wfail(w, "publish VIGIL_RX", 0);
            u->nrx++;
            if (d[i].nflip)
                w->rx_corrupt++; /* whether it was accepted only the node knows */
            continue;
        }
        int rc = vigil_agent_rx(u->ag, p, len, now);
        if (rc == 0) {
            w->rx_ok++;
            if (d[i].nflip)
                w->rx_corrupt_ok++;
        } else {
            w->rx_rej++;
            if (-rc > 0 && -rc < 32)
                w->rej_code[-rc]++;
        }
        if (d[i].nflip)
            w->rx_corrupt++;
    }
    radio_done(&w->radio, w->tick);
    return 0;
}

static int detect(struct world *w)
{
    uint32_t now = (uint32_t)(tick_us(w, w->tick) / 1000u); /* ms, wraps at 2^32 ms like a flight clock */
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u))
            continue;
        float c = sim_radius(w->sc, u->pos[2]);
        for (int k = 0; k < w->n_in; k++) {
            struct intruder *in = &w->in[k];
            if (!in->active || u->reported[k])
                continue;
            float dx = u->pos[0] - in->x, dy = u->pos[1] - in->y;
            if (dx * dx + dy * dy > c * c)
                continue;
            u->reported[k] = 1;
            if (in->t_detect < 0) {
                in->t_detect = tick_s(w, w->tick);
                in->by = w->sc->uav[i].id;
                double sumv = 0;
                int nl = 0;
                for (int j = 0; j < w->n; j++)
                    if (is_live(&w->u[j])) {
                        sumv += w->u[j].vmax;
                        nl++;
                    }
                in->bound = nl * w->L / sumv;
            }
            log_event(w, VIGIL_EVENT_T_DETECT, w->sc->uav[i].id, in->id, in->x, in->y);
            if (w->o.remote) {
                u->det_id = (int16_t)in->id;
                u->det_x = in->x;
                u->det_y = in->y;
            } else {
                int rc = vigil_agent_detect(u->ag, (uint16_t)in->id, in->x, in->y, now);
                if (rc < 0)
                    return wfail(w, "vigil_agent_detect", rc);
            }
            break; /* one detection per UAV per tick */
        }
    }
    return 0;
}

static int flush_batch(struct world *w, vigil_batch_t *b)
{
    if (b->n == 0)
        return 0;
    if (vigil_batch_t_publish(w->lcm, "VIGIL_TXB", b) != 0)
        return wfail(w, "publish VIGIL_TXB", 0);
    w->memq_pub++;
    b->n = 0;
    return 0;
}

static int step_local(struct world *w)
{
    uint32_t now = (uint32_t)(tick_us(w, w->tick) / 1000u); /* ms, wraps at 2^32 ms like a flight clock */
    static vigil_batch_t b;
    b.sim_us = tick_us(w, w->tick);
    b.tick = w->tick;
    b.n = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u))
            continue;
        struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
        int rc = vigil_agent_step(u->ag, now, &pose, &u->cmd);
        if (rc != 0)
            return wfail(w, "vigil_agent_step", rc);
        for (int guard = 0; guard < 64; guard++) {
            if (b.n == 32 && flush_batch(w, &b) != 0)
                return -1;
            int n = vigil_agent_tx(u->ag, b.data[b.n], sizeof b.data[b.n], now);
            if (n < 0)
                return wfail(w, "vigil_agent_tx", n);
            if (n == 0)
                break;
            /* unused bytes zero: the log and the wire carry no stale data */
            memset(b.data[b.n] + n, 0, sizeof b.data[b.n] - (size_t)n);
            b.src[b.n] = w->sc->uav[i].id;
            b.len[b.n] = (int16_t)n;
            b.n++;
            w->frames_out++;
        }
        read_view(u);
    }
    if (flush_batch(w, &b) != 0)
        return -1;
    /* memq delivers one message per handle, in publish order; handling
     * exactly what was published avoids a select() per call */
    if (w->memq) {
        for (uint64_t k = w->memq_handled; k < w->memq_pub; k++)
            if (lcm_handle(w->lcm) != 0)
                return wfail(w, "lcm_handle", 0);
        return 0;
    }
    /* another provider (--lcm udpm://...): our own messages come back
     * through the network stack; wait for them, but not forever */
    while (w->memq_handled < w->memq_pub) {
        int rc = lcm_handle_timeout(w->lcm, REMOTE_TIMEOUT_MS);
        if (rc <= 0)
            return wfail(w, "own LCM messages did not come back (lost or no loopback)", 0);
    }
    return 0;
}

static int step_remote(struct world *w)
{
    vigil_clock_t m;
    memset(&m, 0, sizeof m);
    m.sim_us = tick_us(w, w->tick);
    m.tick = w->tick;
    m.n = w->n;
    int want = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        u->got_done = 0;
        u->want_tx = -1;
        if (!is_live(u))
            continue;
        m.active[i] = 1;
        m.nrx[i] = u->nrx;
        m.x[i] = u->pos[0];
        m.y[i] = u->pos[1];
        m.z[i] = u->pos[2];
        m.det_id[i] = u->det_id;
        m.det_x[i] = u->det_x;
        m.det_y[i] = u->det_y;
        m.speed[i] = u->set_speed;
        m.leave[i] = u->do_leave;
        u->nrx = 0;
        u->det_id = 0;
        u->set_speed = 0;
        u->do_leave = 0;
        want++;
    }
    if (vigil_clock_t_publish(w->lcm, "VIGIL_CLOCK", &m) != 0)
        return wfail(w, "publish VIGIL_CLOCK", 0);
    int fd = lcm_get_fileno(w->lcm);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        int ready = 0;
        for (int i = 0; i < w->n; i++)
            if (is_live(&w->u[i]) && w->u[i].got_done && w->u[i].nstx >= w->u[i].want_tx)
                ready++;
        if (ready == want)
            break;
        struct pollfd pfd = { fd, POLLIN, 0 };
        int pr = poll(&pfd, 1, 200);
        if (pr > 0)
            lcm_handle(w->lcm);
        struct timespec t1;
        clock_gettime(CLOCK_MONOTONIC, &t1);
        if ((t1.tv_sec - t0.tv_sec) * 1000 + (t1.tv_nsec - t0.tv_nsec) / 1000000 >
            REMOTE_TIMEOUT_MS) {
            char msg[128];
            for (int i = 0; i < w->n; i++)
                if (is_live(&w->u[i]) && !w->u[i].got_done) {
                    snprintf(msg, sizeof msg, "vigil-node %d did not answer",
                             w->sc->uav[i].id);
                    return wfail(w, msg, 0);
                }
            return wfail(w, "frames from a node went missing", 0);
        }
    }
    return 0;
}

static void fly(struct world *w)
{
    float dt = (float)w->sc->tick_ms / 1000.0f;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u))
            continue;
        if (u->cmd.mode != VIGIL_CMD_FLY) {
            if (u->leaving) /* it has left the mission: it lands */
                u->left = 1;
            if (u->cmd.mode == VIGIL_CMD_DONE && u->t_done < 0)
                u->t_done = tick_s(w, w->tick + 1);
            continue;
        }
        float v = u->cmd.speed < u->vmax ? u->cmd.speed : u->vmax;
        if (!(v > 0.0f))
            continue;
        float dx = u->cmd.x - u->pos[0], dy = u->cmd.y - u->pos[1],
              dz = u->cmd.z - u->pos[2];
        float d = sqrtf(dx * dx + dy * dy + dz * dz), step = v * dt;
        if (d <= step) {
            u->pos[0] = u->cmd.x;
            u->pos[1] = u->cmd.y;
            u->pos[2] = u->cmd.z;
        } else {
            u->pos[0] += dx / d * step;
            u->pos[1] += dy / d * step;
            u->pos[2] += dz / d * step;
        }
    }
}

static void radio_gate(struct world *w)
{
    for (int i = 0; i < w->n; i++) {
        w->pos[i][0] = w->u[i].pos[0];
        w->pos[i][1] = w->u[i].pos[1];
        w->pos[i][2] = w->u[i].pos[2];
        w->live[i] = (uint8_t)is_live(&w->u[i]);
    }
    radio_index(&w->radio, (const float(*)[3])w->pos, w->live, w->n);
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        for (int k = 0; k < u->nstx; k++)
            radio_send(&w->radio, w->tick, i, &u->stx[k][1], u->stx[k][0]);
        u->nstx = 0;
    }
}

/* A UAV near a cell centre has reached that cell. */
static void grid_arrival(struct world *w, struct wuav *u, double t)
{
    const struct sim_grid *g = &w->sc->grid;
    float fx = (u->pos[0] - w->sc->area.x0) / g->cell, fy = (u->pos[1] - w->sc->area.y0) / g->cell;
    int cx = (int)floorf(fx), cy = (int)floorf(fy);
    if (cx < 0 || cy < 0 || cx >= g->w || cy >= g->h)
        return;
    /* the agent counts a cell reached within 5% of a cell of its centre */
    float dx = fx - ((float)cx + 0.5f), dy = fy - ((float)cy + 0.5f);
    if (dx * dx + dy * dy > 0.05f * 0.05f)
        return;
    int c = cy * g->w + cx;
    if (c == u->gcell)
        return;
    u->gcell = c;
    w->gvisits[c]++;
    if (w->t_cover >= 0)
        return;
    for (int k = 0; k < g->w * g->h; k++)
        if (g->rows[k / g->w][k % g->w] == '.' && w->gvisits[k] < (unsigned)g->d)
            return;
    w->t_cover = t;
}

static void measure(struct world *w)
{
    double t = tick_s(w, w->tick + 1);
    static int nb[SIM_MAX_UAV];
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u) || !u->has_view)
            continue;
        area_idle_cover(&w->area, u->pos[0], u->pos[1], sim_radius(w->sc, u->pos[2]), t);
        if (w->grid)
            grid_arrival(w, u, t);
        float s0 = u->prev_s < 0 ? u->s : u->prev_s;
        path_idle_visit(&w->pidle, s0, u->s, t);
        /* patrolling_sim-style visits of the nodes every c metres */
        float lo = s0 < u->s ? s0 : u->s, hi = s0 < u->s ? u->s : s0;
        /* a grid mission has no path (L = 0, one node): no 0 / 0 cast to int */
        float step = w->n_nodes > 1 ? w->L / (float)(w->n_nodes - 1) : 0.0f;
        int n0 = step > 0.0f ? (int)floorf(lo / step) + 1 : 0;
        int n1 = step > 0.0f ? (int)floorf(hi / step) : -1;
        if (u->prev_s >= 0 && w->f_idle && hi > lo)
            for (int nd = n0; nd <= n1 && nd < w->n_nodes; nd++) {
                int k = radio_neighbours(&w->radio, i, nb, SIM_MAX_UAV);
                fprintf(w->f_idle, "%.1f;%d;%d;%.1f;%d\n", t, w->sc->uav[i].id, nd,
                        t - w->node_last[nd], k);
                w->node_last[nd] = t;
            }
        u->prev_s = u->s;
        for (int k = 0; k < w->n_in; k++)
            if (u->t_know[k] < 0 && (u->known & (1 << w->in[k].id)))
                u->t_know[k] = t;
    }
    for (int k = 0; k < w->n_in; k++) {
        struct intruder *in = &w->in[k];
        if (in->t_detect < 0 || in->t_all >= 0)
            continue;
        int all = 1, nl = 0;
        for (int i = 0; i < w->n; i++)
            if (is_live(&w->u[i])) {
                nl++;
                if (w->u[i].t_know[k] < 0)
                    all = 0;
            }
        if (all && nl > 0) {
            in->t_all = t;
            in->n_live_at_all = nl;
        }
    }
    if ((w->tick + 1) % w->sample_ticks != 0)
        return;
    struct sample sm;
    memset(&sm, 0, sizeof sm);
    sm.t = t;
    area_idle_stat(&w->area, t, &sm.hmax, &sm.hmean);
    sm.phmax = path_idle_max(&w->pidle, t);
    static struct seg_view sv[SIM_MAX_UAV];
    int n = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u) || !u->has_view || u->leaving)
            continue;
        sv[n++] = (struct seg_view){ u->a, u->b, u->vmax };
        sm.sumv += u->vmax;
    }
    sm.nlive = n;
    if (w->grid)
        sm.seg = sm.part = 0.0; /* no path to divide */
    else
        sm.seg = n ? segment_error(sv, n, w->L, &sm.part) : 1.0;
    if (!n && !w->grid)
        sm.part = 1.0;
    if (w->n_smp >= w->cap_smp) {
        w->cap_smp = w->cap_smp ? 2 * w->cap_smp : 1024;
        w->smp = realloc(w->smp, (size_t)w->cap_smp * sizeof *w->smp);
        if (!w->smp)
            abort();
    }
    w->smp[w->n_smp++] = sm;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!u->joined)
            continue;
        /* a live patrolling UAV whose s does not change is stuck: that is a
         * finding to report, not a state the algorithms allow */
        if (!w->grid && is_live(u) && u->has_view && !u->leaving) {
            if (u->s != u->stall_s || u->stall_from <= 0) {
                u->stall_s = u->s;
                u->stall_from = t;
            } else if (t - u->stall_from > u->stall_max) {
                u->stall_max = t - u->stall_from;
                u->stall_at = u->stall_from;
                u->stall_pos = u->s;
            }
        }
        if (w->f_tracks)
            fprintf(w->f_tracks, "%.1f;%d;%d;%.3f;%.3f;%.3f;%.3f;%.3f;%.3f;%d;%d\n", t,
                    w->sc->uav[i].id, is_live(u), u->pos[0], u->pos[1], u->pos[2],
                    u->s, u->a, u->b, u->dir, u->known);
        if (w->log) {
            vigil_pose_t p = { .sim_us = tick_us(w, w->tick + 1), .tick = w->tick + 1,
                               .id = w->sc->uav[i].id, .alive = (int8_t)is_live(u),
                               .x = u->pos[0], .y = u->pos[1], .z = u->pos[2],
                               .s = u->s, .a = u->a, .b = u->b, .vmax = u->vmax,
                               .dir = u->dir, .known = u->known };
            uint8_t buf[128];
            int len = vigil_pose_t_encode(buf, 0, sizeof buf, &p);
            if (len > 0)
                log_msg(w, "VIGIL_POSE", p.sim_us, buf, len);
        }
    }
}

int world_tick(struct world *w)
{
    if (apply_events(w) != 0 || deliver(w) != 0 || detect(w) != 0)
        return -1;
    if ((w->o.remote ? step_remote(w) : step_local(w)) != 0)
        return -1;
    if (w->o.time_gate) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        radio_gate(w);
        clock_gettime(CLOCK_MONOTONIC, &b);
        w->gate_s += (double)(b.tv_sec - a.tv_sec) + (double)(b.tv_nsec - a.tv_nsec) * 1e-9;
    } else {
        radio_gate(w);
    }
    fly(w);
    measure(w);
    w->tick++;
    return 0;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int world_run(struct world *w)
{
    double t0 = wall_now(), last = t0;
    int tty = w->o.progress && isatty(2), shown = 0;
    while (w->tick < w->nticks) {
        if (world_tick(w) != 0)
            return -1;
        if (tty && (w->tick & 255) == 0) {
            double now = wall_now();
            if (now - last > 0.25) {
                last = now;
                shown = 1;
                double sim = tick_s(w, w->tick), total = tick_s(w, w->nticks);
                double x = sim / (now - t0);
                fprintf(stderr, "\r  %s%s: t = %.0f / %.0f s, %.0fx real time, ETA %.0f s   ",
                        w->sc->name, w->o.suffix, sim, total, x, (total - sim) / x);
            }
        }
    }
    if (shown)
        fprintf(stderr, "\r%78s\r", "");
    return 0;
}

void world_finish(struct world *w)
{
    if (w->o.remote) { /* acceptance counts come from the nodes' agent stats */
        w->rx_ok = w->rx_rej = 0;
        for (int i = 0; i < w->n; i++) {
            w->rx_ok += w->u[i].rx_ok;
            w->rx_rej += w->u[i].rx_rej;
        }
    }
    double eps = w->sc->converge_eps, hold = w->sc->converge_hold;
    for (int d = 0; d < w->n_dist; d++) {
        double t0 = w->dist[d].t;
        double t1 = d + 1 < w->n_dist ? w->dist[d + 1].t : 1e300;
        double cand = -1.0;
        double tend = -1.0;
        for (int s = 0; s < w->n_smp; s++) {
            const struct sample *sm = &w->smp[s];
            if (sm->t < t0 || sm->t >= t1)
                continue;
            tend = sm->t;
            int ok = sm->seg < eps && sm->part < eps;
            if (ok && cand < 0)
                cand = sm->t;
            else if (!ok)
                cand = -1.0;
        }
        /* converged: below eps from cand to the next disturbance, held >= hold */
        w->dist[d].conv = (cand >= 0 && tend - cand >= hold) ? cand - t0 : -1.0;
    }
}

void world_idle_window(const struct world *w, double from, double *peak, double *avg,
                       double *mean_avg)
{
    double pk = 0, sum = 0, msum = 0;
    int n = 0;
    for (int s = 0; s < w->n_smp; s++) {
        if (w->smp[s].t < from)
            continue;
        if (w->smp[s].hmax > pk)
            pk = w->smp[s].hmax;
        sum += w->smp[s].hmax;
        msum += w->smp[s].hmean;
        n++;
    }
    *peak = pk;
    *avg = n ? sum / n : 0;
    *mean_avg = n ? msum / n : 0;
}
