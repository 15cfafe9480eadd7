/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_lcm.c - the world's LCM transport: the instances and
 * subscriptions, the in-process frames (VIGIL_TXB over memq:// or a
 * network provider), and the world's side of the lockstep protocol with
 * vigil-node processes (lockstep.h): clocks and deliveries out, hellos,
 * DONEs and frames in, lost nodes.
 */
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "world.h"
#include "control_lcm.h"
#include "vigil_batch_t.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_event_t.h"
#include "vigil_frame_t.h"
#include "vigil_hello_t.h"
#include "vigil_netframe_t.h"

#define REMOTE_TIMEOUT_MS 10000 /* --lcm in-process: own messages must come back */

/* Frame k of what UAV slot sent this tick, staged for the radio (step 5);
 * the store grows as needed. */
static void stage_tx_at(struct world *w, int slot, int k, const uint8_t *data, int len)
{
    struct wuav *u = &w->u[slot];
    if (k >= u->capstx) {
        int cap = u->capstx ? 2 * u->capstx : 8;
        while (cap <= k)
            cap *= 2;
        u->stx = realloc(u->stx, (size_t)cap * sizeof *u->stx);
        if (!u->stx)
            abort();
        memset(u->stx + u->capstx, 0, (size_t)(cap - u->capstx) * sizeof *u->stx);
        u->capstx = cap;
    }
    u->stx[k][0] = (uint8_t)len;
    memcpy(&u->stx[k][1], data, (size_t)len);
    if (k >= u->nstx)
        u->nstx = k + 1;
    u->gotstx++;
}

static void stage_tx(struct world *w, int slot, const uint8_t *data, int len)
{
    stage_tx_at(w, slot, w->u[slot].nstx, data, len);
}

/* A refused message: counted against the UAV it names, or the run's. */
static void refuse(struct world *w, int slot, int kind)
{
    ctl_count(slot >= 0 ? &w->u[slot].ref : &w->refused, kind);
}

static int slot_of_id(const struct world *w, int32_t id)
{
    return id >= 1 && id <= 65534 ? w->slot_of[id] : -1;
}

/* VIGIL_TX (distributed: frames beyond those inline in done_t). */
static void on_tx(const lcm_recv_buf_t *rb, const char *chan, const vigil_netframe_t *nm,
                  void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    const vigil_frame_t *m = &nm->frame;
    w->memq_handled++;
    int slot = slot_of_id(w, m->src);
    if (slot < 0 || !w->o.remote) {
        refuse(w, -1, CTL_SLOT);
        return;
    }
    struct wuav *u = &w->u[slot];
    if (!CTL_TAG_OK(&w->ckey, ctl_tag_netframe, nm)) {
        refuse(w, slot, CTL_TAG);
        return;
    }
    if (nm->run_id != w->run_id) {
        refuse(w, slot, CTL_RUN);
        return;
    }
    if (m->tick != w->tick) {
        refuse(w, slot, m->tick < w->tick ? CTL_STALE : CTL_WINDOW);
        return;
    }
    /* the 5th frame of the tick and later (the first 4 ride in the DONE),
     * each index once, no more than the DONE says when it is in */
    if (m->len < 0 || m->len > RADIO_FRAME_MAX || m->dst < 4 || m->dst >= CTL_MAX_TX ||
        (u->got_done && m->dst >= u->want_tx)) {
        refuse(w, slot, CTL_MALFORMED);
        return;
    }
    if (u->staged & (1ull << m->dst)) {
        refuse(w, slot, CTL_DUPLICATE);
        return;
    }
    u->staged |= 1ull << m->dst;
    stage_tx_at(w, slot, m->dst, m->data, m->len);
}

/* VIGIL_TXB (in-process: up to 32 frames of the tick a message). */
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
    }
}

static void on_done(const lcm_recv_buf_t *rb, const char *chan, const vigil_done_t *m,
                    void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    int slot = slot_of_id(w, m->id);
    if (slot < 0) {
        refuse(w, -1, CTL_SLOT);
        return;
    }
    struct wuav *u = &w->u[slot];
    /* the key, the run, the tick, the node that holds the slot for this
     * boot, once, well-formed, plausible: anything else is refused and
     * counted (a late DONE of a node declared lost lands here too) */
    int kind = -1;
    if (!CTL_TAG_OK(&w->ckey, ctl_tag_done, m))
        kind = CTL_TAG;
    else if (m->run_id != w->run_id)
        kind = CTL_RUN;
    else if (m->tick != w->tick)
        kind = m->tick < w->tick ? CTL_STALE : CTL_SEQUENCE;
    else if (!world_is_live(u) || m->nonce != u->nonce || m->boot != (int32_t)u->boot)
        kind = CTL_BOOT;
    else if (u->got_done)
        kind = CTL_DUPLICATE;
    else if (m->nin < 0 || m->nin > 4 || m->ntx < m->nin || m->ntx > CTL_MAX_TX)
        kind = CTL_MALFORMED;
    for (int k = 0; kind < 0 && k < m->nin; k++)
        if (m->inlen[k] < 0 || m->inlen[k] > RADIO_FRAME_MAX)
            kind = CTL_MALFORMED;
    if (kind < 0) {
        float vcap = u->vmax_cap > u->vmax ? u->vmax_cap : u->vmax;
        if (ctl_world_done_state(&w->bounds, vcap, m->cx, m->cy, m->cz, m->speed, m->mode, m->s,
                                 m->a, m->b, m->vmax, m->dir) != 0)
            kind = CTL_IMPLAUSIBLE;
    }
    if (kind >= 0) {
        refuse(w, slot, kind);
        return;
    }
    u->got_done = 1;
    u->want_tx = m->ntx;
    if (m->nonce != u->node_ref_nonce) { /* another node process: keep the last one's */
        for (int k = 0; k < CTL_N; k++)
            u->node_ref_base[k] += (uint64_t)u->node_ref[k];
        memset(u->node_ref, 0, sizeof u->node_ref);
        u->node_ref_nonce = m->nonce;
    }
    for (int k = 0; k < CTL_N; k++)
        if (m->refused[k] > u->node_ref[k])
            u->node_ref[k] = m->refused[k];
    for (int k = 0; k < m->nin; k++)
        stage_tx_at(w, slot, k, m->in[k], m->inlen[k]);
    struct sim_view v = {
        .cmd = { m->cx, m->cy, m->cz, m->speed, (uint8_t)m->mode },
        .s = m->s, .a = m->a, .b = m->b, .vmax = m->vmax, .dir = m->dir, .known = m->known,
        .moves = (uint32_t)m->moves, .home_moves = (uint32_t)m->home_moves,
        .rx_ok = (uint32_t)m->rx_ok, .rx_rej = (uint32_t)m->rx_rejected,
    };
    world_take_view(u, &v);
}

static void on_hello(const lcm_recv_buf_t *rb, const char *chan, const vigil_hello_t *m,
                     void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    int slot = slot_of_id(w, m->id);
    if (slot < 0) {
        refuse(w, -1, CTL_SLOT);
        return;
    }
    struct wuav *u = &w->u[slot];
    if (!CTL_TAG_OK(&w->ckey, ctl_tag_hello, m)) {
        refuse(w, slot, CTL_TAG);
        return;
    }
    struct ctl_slot cs = { .live = world_is_live(u), .lost = u->lost, .started = w->started,
                           .nonce = u->nonce };
    int a = ctl_world_hello(&cs, w->run_id, w->cfg_hash, m->run_id, m->cfg_hash, m->nonce);
    if (a < 0) {
        refuse(w, slot, -1 - a);
        if (-1 - a == CTL_HASH && !w->started)
            w->bad_hello = m->id; /* named if that slot never starts */
        return;
    }
    if (a == CTL_ADMIT) {
        u->nonce = m->nonce;
        u->has_hello = 1;
        if (w->started) /* its node was lost; a new one rejoins */
            u->rejoin = 1;
    }
}

/* Where a DONE's setpoint may be: the area and every start, a metre
 * around; the highest altitude any UAV is given; the path's length; the
 * highest speed the scenario gives each UAV. */
static void done_bounds(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    struct ctl_bounds *b = &w->bounds;
    b->x0 = sc->area.x0;
    b->y0 = sc->area.y0;
    b->x1 = sc->area.x1;
    b->y1 = sc->area.y1;
    b->z_max = sc->a_max > sc->z ? sc->a_max : sc->z;
    for (int i = 0; i < w->n; i++) {
        float p[3];
        sim_start_pose(sc, i, &w->path, p);
        b->x0 = p[0] < b->x0 ? p[0] : b->x0;
        b->y0 = p[1] < b->y0 ? p[1] : b->y0;
        b->x1 = p[0] > b->x1 ? p[0] : b->x1;
        b->y1 = p[1] > b->y1 ? p[1] : b->y1;
        b->z_max = p[2] > b->z_max ? p[2] : b->z_max;
        b->z_max = sc->uav[i].z > b->z_max ? sc->uav[i].z : b->z_max;
        w->u[i].vmax_cap = sc->uav[i].vmax;
    }
    for (int e = 0; e < sc->n_ev; e++) {
        const struct sim_event *ev = &sc->ev[e];
        int slot = ev->kind == SIM_EV_SPEED ? slot_of_id(w, ev->uav) : -1;
        if (slot >= 0 && ev->speed > w->u[slot].vmax_cap)
            w->u[slot].vmax_cap = ev->speed;
    }
    b->x0 -= 1.0f;
    b->y0 -= 1.0f;
    b->x1 += 1.0f;
    b->y1 += 1.0f;
    b->z_max += 1.0f;
    b->path_len = w->grid ? 0.0f : vigil_path_length(&w->path);
    b->n_modes = VIGIL_CMD_DONE + 1;
}

int world_lcm_open(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    const struct world_opts *o = &w->o;
    const char *url = o->lcm_url ? o->lcm_url : "memq://";
    w->memq = strncmp(url, "memq://", 7) == 0;
    if (o->remote && w->memq) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "a distributed run needs a network provider (--lcm udpm://...)");
        return -1;
    }
    w->lcm = lcm_create(url);
    char up[512];
    if (w->lcm && o->remote) {
        if (sim_up_url(url, up, sizeof up) != 0) {
            snprintf(w->errmsg, sizeof w->errmsg, "--lcm %s: cannot derive the nodes' URL "
                     "(expected udpm://ADDR:PORT...)", url);
            return -1;
        }
        w->lcm_up = lcm_create(up);
    }
    if (!w->lcm || (o->remote && !w->lcm_up)) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "lcm_create(%s) failed (udpm needs a multicast route: run it in "
                 "a network namespace, see host_sim/scripts/netns.sh)", w->lcm ? up : url);
        return -1;
    }
    if (o->remote) {
        w->cfg_hash = sim_file_hash(sc->file);
        if (ctl_random_id(&w->run_id) != 0) {
            snprintf(w->errmsg, sizeof w->errmsg, "no random source for the run id "
                     "(/dev/urandom)");
            return -1;
        }
        if (o->control_key &&
            ctl_key_load(o->control_key, &w->ckey, w->errmsg, sizeof w->errmsg) != 0)
            return -1;
        done_bounds(w);
        vigil_netframe_t_subscription_t *s =
            vigil_netframe_t_subscribe(w->lcm_up, "VIGIL_TX", on_tx, w);
        vigil_netframe_t_subscription_set_queue_capacity(s, 0);
        w->sub_tx = s;
        vigil_done_t_subscription_t *d = vigil_done_t_subscribe(w->lcm_up, "VIGIL_DONE", on_done, w);
        vigil_done_t_subscription_set_queue_capacity(d, 0);
        w->sub_done = d;
        vigil_hello_t_subscription_t *h = vigil_hello_t_subscribe(w->lcm_up, "VIGIL_HELLO", on_hello, w);
        vigil_hello_t_subscription_set_queue_capacity(h, 0);
        w->sub_hello = h;
    } else {
        vigil_batch_t_subscription_t *sb = vigil_batch_t_subscribe(w->lcm, "VIGIL_TXB", on_batch, w);
        vigil_batch_t_subscription_set_queue_capacity(sb, 0);
        w->sub_txb = sb;
    }
    return 0;
}

void world_lcm_close(struct world *w)
{
    if (w->lcm_up) {
        if (w->sub_tx)
            vigil_netframe_t_unsubscribe(w->lcm_up, w->sub_tx);
        if (w->sub_done)
            vigil_done_t_unsubscribe(w->lcm_up, w->sub_done);
        if (w->sub_hello)
            vigil_hello_t_unsubscribe(w->lcm_up, w->sub_hello);
        lcm_destroy(w->lcm_up);
    }
    if (w->lcm) {
        if (w->sub_txb)
            vigil_batch_t_unsubscribe(w->lcm, w->sub_txb);
        lcm_destroy(w->lcm);
    }
}

/* The tick's batch of in-process frames onto VIGIL_TXB. */
static int flush_batch(struct world *w)
{
    vigil_batch_t *b = &w->batch;
    if (b->n == 0)
        return 0;
    uint64_t p0 = w->o.prof ? prof_now() : 0;
    if (vigil_batch_t_publish(w->lcm, "VIGIL_TXB", b) != 0)
        return world_fail(w, "publish VIGIL_TXB", 0);
    if (w->o.prof) {
        w->prof.lcm += prof_now() - p0;
        w->prof.n_lcm++;
    }
    w->memq_pub++;
    b->n = 0;
    return 0;
}

int world_emit_local(void *user, const uint8_t *frame, int len)
{
    struct world_emit *e = user;
    vigil_batch_t *b = &e->w->batch;
    if (b->n == 32 && flush_batch(e->w) != 0)
        return -1;
    memcpy(b->data[b->n], frame, (size_t)len);
    /* unused bytes zero: the log and the wire carry no stale data */
    memset(b->data[b->n] + len, 0, sizeof b->data[b->n] - (size_t)len);
    b->src[b->n] = e->w->sc->uav[e->slot].id;
    b->len[b->n] = (int16_t)len;
    b->n++;
    e->w->frames_out++;
    return 0;
}

static int64_t ms_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (int64_t)(t1.tv_sec - t0->tv_sec) * 1000 + (t1.tv_nsec - t0->tv_nsec) / 1000000;
}

/* Every node must be listening before the first clock. */
static int wait_hello(struct world *w)
{
    int fd = lcm_get_fileno(w->lcm_up);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        int missing = -1;
        for (int i = 0; i < w->n && missing < 0; i++)
            if (!w->u[i].has_hello)
                missing = i;
        if (missing < 0)
            return 0;
        if (ms_since(&t0) > WORLD_HELLO_WAIT_MS) {
            char msg[400];
            if (w->bad_hello)
                snprintf(msg, sizeof msg, "vigil-node %d did not start: the only hello for it "
                         "in %d ms came from a node that loaded another scenario file than %s "
                         "(its hash differs)", w->sc->uav[missing].id, WORLD_HELLO_WAIT_MS,
                         w->sc->file);
            else
                snprintf(msg, sizeof msg, "vigil-node %d did not start (no hello in %d ms)",
                         w->sc->uav[missing].id, WORLD_HELLO_WAIT_MS);
            return world_fail(w, msg, 0);
        }
        struct pollfd pfd = { fd, POLLIN, 0 };
        if (poll(&pfd, 1, 100) > 0)
            lcm_handle(w->lcm_up);
    }
}

/* A node that did not answer in time: its UAV fails silently now. */
static void node_lost(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    u->failed = 1;
    u->lost = 1;
    u->t_lost = world_tick_s(w, w->tick);
    u->nstx = u->gotstx = 0;
    w->n_lost++;
    world_log_event(w, VIGIL_EVENT_T_FAIL, w->sc->uav[i].id, 0, 0, 0);
    world_add_dist(w, SIM_EV_FAIL, w->sc->uav[i].id);
    w->dist[w->n_dist - 1].lost = 1;
    fprintf(stderr, "vigil-sim: t = %.1f s: vigil-node %d did not answer in %d ms: "
            "UAV %d lost (silent failure)\n", u->t_lost, w->sc->uav[i].id,
            WORLD_NODE_WAIT_MS, w->sc->uav[i].id);
}


int world_step_remote(struct world *w)
{
    if (w->tick == 0 && wait_hello(w) != 0)
        return -1;
    vigil_clock_t *m = &w->clk;
    memset(m, 0, sizeof *m);
    m->sim_us = world_tick_us(w, w->tick);
    m->tick = w->tick;
    m->n = w->n;
    m->seed = (int64_t)w->sc->seed;
    m->cfg_hash = w->cfg_hash;
    m->run_id = w->run_id;
    int want = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        u->got_done = 0;
        u->staged = 0;
        u->want_tx = -1;
        u->nstx = u->gotstx = 0;
        m->boot[i] = (int32_t)u->boot;
        m->nonce[i] = u->nonce;
        if (!world_is_live(u))
            continue;
        m->active[i] = 1;
        m->nrx[i] = u->nrx;
        m->x[i] = u->pos[0];
        m->y[i] = u->pos[1];
        m->z[i] = u->pos[2];
        m->det_id[i] = u->det_id;
        m->det_x[i] = u->det_x;
        m->det_y[i] = u->det_y;
        m->speed[i] = u->set_speed;
        m->leave[i] = u->do_leave;
        u->nrx = 0;
        u->det_id = 0;
        u->set_speed = 0;
        u->do_leave = 0;
        want++;
    }
    if (w->ckey.on)
        m->tag = ctl_tag_clock(&w->ckey, m);
    if (vigil_clock_t_publish(w->lcm, "VIGIL_CLOCK", m) != 0)
        return world_fail(w, "publish VIGIL_CLOCK", 0);
    w->started = 1;
    int fd = lcm_get_fileno(w->lcm_up);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        int ready = 0;
        for (int i = 0; i < w->n; i++)
            if (world_is_live(&w->u[i]) && w->u[i].got_done && w->u[i].gotstx >= w->u[i].want_tx)
                ready++;
        if (ready == want)
            break;
        int64_t left = WORLD_NODE_WAIT_MS - ms_since(&t0);
        if (left <= 0) {
            for (int i = 0; i < w->n; i++) {
                struct wuav *u = &w->u[i];
                if (world_is_live(u) && !(u->got_done && u->gotstx >= u->want_tx))
                    node_lost(w, i);
            }
            break;
        }
        struct pollfd pfd = { fd, POLLIN, 0 };
        if (poll(&pfd, 1, (int)left) > 0)
            lcm_handle(w->lcm_up);
    }
    for (int i = 0; i < w->n; i++)
        if (world_is_live(&w->u[i]))
            w->frames_out += (uint64_t)w->u[i].nstx;
    return 0;
}

int world_lcm_flush(struct world *w)
{
    if (flush_batch(w) != 0)
        return -1;
    /* memq delivers one message per handle, in publish order; handling
     * exactly what was published avoids a select() per call */
    if (w->memq) {
        uint64_t p0 = w->o.prof ? prof_now() : 0;
        for (uint64_t k = w->memq_handled; k < w->memq_pub; k++)
            if (lcm_handle(w->lcm) != 0)
                return world_fail(w, "lcm_handle", 0);
        if (w->o.prof) {
            w->prof.lcm += prof_now() - p0;
            w->prof.n_lcm++;
        }
        return 0;
    }
    /* another provider (--lcm udpm://...): our own messages come back
     * through the network stack; wait for them, but not forever */
    while (w->memq_handled < w->memq_pub) {
        int rc = lcm_handle_timeout(w->lcm, REMOTE_TIMEOUT_MS);
        if (rc <= 0)
            return world_fail(w, "own LCM messages did not come back (lost or no loopback)", 0);
    }
    return 0;
}

int world_lcm_send_rx(struct world *w, int src, int dst, const uint8_t *p, size_t len)
{
    static vigil_netframe_t nm;
    vigil_frame_t *m = &nm.frame;
    memset(&nm, 0, sizeof nm);
    nm.run_id = w->run_id;
    m->sim_us = world_tick_us(w, w->tick);
    m->tick = w->tick;
    m->src = w->sc->uav[src].id;
    m->dst = w->sc->uav[dst].id;
    m->len = (int32_t)len;
    memcpy(m->data, p, len);
    if (w->ckey.on)
        nm.tag = ctl_tag_netframe(&w->ckey, &nm);
    char chan[32];
    snprintf(chan, sizeof chan, "VIGIL_RX_%d", (int)m->dst);
    if (vigil_netframe_t_publish(w->lcm, chan, &nm) != 0)
        return world_fail(w, "publish VIGIL_RX", 0);
    return 0;
}

void world_stop_nodes(struct world *w)
{
    vigil_clock_t *q = &w->clk;
    memset(q, 0, sizeof *q);
    q->tick = w->tick;
    q->quit = 1;
    q->run_id = w->run_id;
    q->cfg_hash = w->cfg_hash;
    if (w->ckey.on)
        q->tag = ctl_tag_clock(&w->ckey, q);
    for (int k = 0; k < 3; k++)
        vigil_clock_t_publish(w->lcm, "VIGIL_CLOCK", q);
}

/* control.txt: what the control channel refused, by kind, for the run and
 * for each UAV (the world's refusals of messages naming it, and its node's
 * own). A file about the run itself: the modes do not compare it. */
uint64_t world_control_refused(const struct world *w)
{
    uint64_t total = ctl_total(&w->refused);
    for (int i = 0; i < w->n; i++)
        total += ctl_total(&w->u[i].ref);
    return total;
}

int world_control_report(const struct world *w, FILE *f)
{
    fprintf(f, "# control channel of the distributed run (host_sim/control.h)\n"
               "key = %s\nrefused_total = %llu\nrefused_unnamed = ", w->ckey.on ? "on" : "off",
            (unsigned long long)world_control_refused(w));
    ctl_print(f, &w->refused);
    fprintf(f, "\n");
    for (int i = 0; i < w->n; i++) {
        const struct wuav *u = &w->u[i];
        struct ctl_counts nc;
        for (int k = 0; k < CTL_N; k++)
            nc.n[k] = u->node_ref_base[k] + (uint64_t)u->node_ref[k];
        fprintf(f, "uav_%d_world_refused = ", w->sc->uav[i].id);
        ctl_print(f, &u->ref);
        fprintf(f, "\nuav_%d_node_refused = ", w->sc->uav[i].id);
        ctl_print(f, &nc);
        fprintf(f, "\n");
    }
    return ferror(f) ? -1 : 0;
}
