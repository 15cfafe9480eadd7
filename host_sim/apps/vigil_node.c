/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/vigil_node.c - `vigil-node SCENARIO --uavs LIST [--lcm URL]`:
 * the firmware agents of a shard of UAVs (one, a range, a list) in one
 * process, stepped by the world (vigil-sim --distributed) through the
 * lockstep protocol of lockstep.h: one HELLO, then per window of ticks one
 * VIGIL_RX batch, one clock and one DONE for the whole shard; inside a
 * window it flies its UAVs itself with the world's code (sim_fly), as no
 * frame reaches them there (docs/design/distributed.md "Windows"). It
 * builds each agent exactly as the in-process world does (sim_agent.h), so
 * the distributed run computes the same thing; its seed comes from the
 * world's clock. With --target SEL the UAVs of its shard that SEL names run
 * as emulated flight images (qemu_bridge.h), driven tick by tick inside the
 * window as the world drives them in-process: their verdicts and responder
 * record go in the DONE as a host agent's; an emulator lost is named in the
 * DONE and its UAV fails silently (node_target.h). It exits 0 when the
 * world says quit, 1 with a message when the world goes silent for
 * NODE_WORLD_GONE_S or never shows up.
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scenario.h"
#include "sim_agent.h"
#include "vigil/err.h"
#include "vigil/version.h"
#include "respond.h"
#include "tamper.h"
#include "control_lcm.h"
#include "shards.h"     /* sim_shard_parse */
#include "lockstep.h" /* sim_up_url, sim_file_hash, WORLD_NODE_WAIT_MS */
#include "node_target.h"

#define RXB_MAX 4               /* frame batches waiting for their tick */
/* No clock this long after one: the world is gone. Well above the world's
 * WORLD_NODE_WAIT_MS (lockstep.h): while the world waits out a lost node, the
 * others hear no clock, and must not take that for the world's death. */
#define NODE_WORLD_GONE_S 10
_Static_assert(NODE_WORLD_GONE_S * 1000 >= 2 * WORLD_NODE_WAIT_MS,
               "nodes must outwait the world's wait for a lost node");
#define NODE_HELLO_MS 100      /* hello period until the world steps us */
#define NODE_DROPPED 5         /* clocks of its run without it: start again */

/* One UAV of the shard. */
struct nuav {
    int slot, id;
    struct vigil_agent ag;
    struct vigil_wire_key key;
    int started;
    uint32_t boot;
    float last_vmax;     /* vmax without a patrol view (grid search) */
    /* from the clock being waited on */
    float x, y, z, det_x, det_y, speed;
    int16_t det_id;
    int8_t leave;
    int32_t cboot;
    float pos[3];        /* inside a window: where it flies */
    uint8_t reported[SIM_MAX_INTRUDERS]; /* this boot has seen intruder k (world_detect) */
    int rx0, nrx;        /* its frames of the batch: order[rx0 .. rx0 + nrx - 1] */
    uint8_t last[256];   /* a host agent's last clean accepted frame, [0] = length: the
                            tampering medium's replays (tamper.h); a bridge keeps its own */
    struct qb *qb;       /* --target: its emulated flight image, or NULL */
    int lost;            /* its emulator is lost (until the world boots it again) */
    int sdet;            /* the tick's detection (step_in to step_out) */
    float sdet_x, sdet_y;
};

struct node {
    struct sim_scenario *sc;
    struct vigil_path path;
    int nu;
    struct nuav *u;
    int32_t *ids;        /* nu: the UAV ids it hosts, ascending */
    int16_t *local;      /* 65536: id -> index in u, -1 */
    struct ctl_uav *cu;  /* nu: each UAV's tick rules */
    uint8_t *step;       /* nu: stepped by the clock taken */
    struct ctl_uav_clock *cc; /* nu: what a clock says of each */
    int *map;            /* nu: a block's entries -> index in u */
    int stepped;         /* the world has stepped this node at least once */
    lcm_t *lcm;          /* world -> nodes */
    lcm_t *up;           /* nodes -> world */
    int64_t cfg_hash;
    struct ctl_node ctl; /* which clocks and frames it takes (control.h) */
    struct ctl_key ckey; /* --control-key */
    struct ctl_counts refused;
    int32_t rej[32];     /* frames its agents refused since the last DONE, by -code */
    struct ctl_buf buf, scratch;
    int other_hash;      /* heard clocks of a world with another scenario file */
    int dropped;         /* clocks of its run in a row without its block */
    unsigned pub_failed; /* publications the network refused (a link down) */
    int have_clk, any_clk, quit, err;
    int32_t tick;        /* the clock being waited on: its first tick */
    int32_t nstep;       /* and the ticks it grants */
    int64_t sim_us, seed;
    int32_t want_rx;     /* frames of its batch for that tick */
    vigil_rx_t rxb[RXB_MAX]; /* batches waiting (decoded, owned) */
    int nrxb;
    int *order;          /* frames of the batch in use, grouped by UAV */
    int cap_order;
    int verdicts;        /* the tampering medium: every delivery's verdict in the DONE */
    int nev;             /* responders: the scenario's intruders, in its order */
    int in_id[SIM_MAX_INTRUDERS];
    vigil_done_t done;   /* the answer being built */
    int cap_frame, cap_bytes;
    int cap_entry;       /* entries the DONE's per-entry arrays hold */
    /* frames between its own UAVs inside a window (sim_radio_gate_only) */
    int local_rx;
    float (*epos)[3];    /* per entry: where the UAV was when it sent */
    int *ef0, *eb0;      /* per entry: its first frame and byte in the DONE */
    int *ord;            /* nu: a tick's entries in slot order (radio order) */
    int *ix;             /* nu: a tick's entry p is UAV ix[p] */
    int *ent;            /* per tick t and position p: entry t * per + p of the DONE, -1 none */
    int cap_ent;
    struct node_target tgt; /* --target */
    uint64_t qcode[32];  /* the emulated UAVs' refusals of a tick, by -code */
    int32_t *lost_id, *lost_tick; /* nu: emulators lost in the window (the DONE's) */
    /* the scenario's intruders as the world lists them (world.c), for the
     * detections inside a window: id, where, the tick it appears */
    int n_in;
    int in_idv[SIM_MAX_INTRUDERS];
    float in_x[SIM_MAX_INTRUDERS], in_y[SIM_MAX_INTRUDERS];
    int64_t in_te[SIM_MAX_INTRUDERS];
};

static void on_rx(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    (void)chan;
    struct node *n = user;
    vigil_rx_t m;
    int t = ctl_dec_rx(rb, &n->ckey, &m, &n->scratch);
    if (t <= 0) {
        ctl_count(&n->refused, t < 0 ? CTL_MALFORMED : CTL_TAG);
        return;
    }
    int kind = -1;
    if (m.nonce != n->ctl.nonce)
        kind = CTL_SLOT;
    else {
        int rc = ctl_node_frame(&n->ctl, m.run_id, m.tick);
        if (rc < 0)
            kind = -1 - rc;
    }
    int nb = 0;
    for (int k = 0; kind < 0 && k < m.n; k++) {
        /* a replay request is empty; other kinds only under the medium */
        if (m.len[k] < 0 || m.len[k] > 255 || m.dst[k] < 1 || m.dst[k] > 65534 ||
            n->local[m.dst[k]] < 0 || m.kind[k] < TAMPER_NONE || m.kind[k] > TAMPER_REPLAY ||
            (m.kind[k] != TAMPER_NONE && !n->verdicts) ||
            (m.kind[k] == TAMPER_REPLAY && m.len[k] != 0))
            kind = CTL_MALFORMED;
        else
            nb += m.len[k];
    }
    if (kind < 0 && nb != m.nbytes)
        kind = CTL_MALFORMED;
    for (int k = 0; kind < 0 && k < n->nrxb; k++)
        if (n->rxb[k].tick == m.tick)
            kind = CTL_DUPLICATE;
    if (kind < 0 && n->nrxb == RXB_MAX)
        kind = CTL_FULL;
    if (kind >= 0) {
        ctl_count(&n->refused, kind);
        vigil_rx_t_decode_cleanup(&m);
        return;
    }
    n->rxb[n->nrxb++] = m; /* owned: freed once its tick is stepped or passed */
}

static void on_clock(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    (void)chan;
    struct node *n = user;
    static vigil_clock_t m;
    int t = ctl_dec_clock(rb, &n->ckey, &m, &n->scratch);
    if (t <= 0) {
        ctl_count(&n->refused, t < 0 ? CTL_MALFORMED : CTL_TAG);
        return;
    }
    /* its block: the one with its nonce; what it says of each of its UAVs */
    int blk = -1, bad = -1;
    for (int k = 0; k < m.nshard && blk < 0; k++)
        if (m.nonce[k] == n->ctl.nonce)
            blk = k;
    for (int i = 0; i < n->nu; i++)
        n->cc[i] = (struct ctl_uav_clock){ 0 };
    if (blk >= 0) {
        int first = m.first[blk], count = m.count[blk];
        if (first < 0 || count < 0 || count > n->nu || first > m.nuav - count)
            bad = CTL_MALFORMED;
        else {
            int rc = ctl_node_block(n->ids, n->nu, m.id + first, count, n->map);
            if (rc < 0)
                bad = -1 - rc;
            for (int k = 0; rc == 0 && k < count; k++)
                n->cc[n->map[k]] = (struct ctl_uav_clock){ 1, m.active[first + k] != 0,
                                                           m.boot[first + k] };
        }
    }
    int a = bad >= 0 ? -1 - bad
                     : ctl_node_clock(&n->ctl, m.run_id, m.cfg_hash, m.tick, m.nstep, m.quit,
                                      blk >= 0, n->cc, n->step);
    /* once stepped, clocks of its own run without its block mean the
     * world dropped this node (a cut link, a stall: its UAVs declared
     * lost); it starts again as a new node, which the world admits as a
     * rejoin. UAVs the scenario failed stay in the block, inactive. */
    if (n->stepped && bad < 0 && !m.quit && m.run_id == n->ctl.run && blk < 0)
        n->dropped++;
    else if (blk >= 0)
        n->dropped = 0;
    if (a < 0) {
        ctl_count(&n->refused, -1 - a);
        if (-1 - a == CTL_HASH)
            n->other_hash = 1;
    } else {
        n->any_clk = 1; /* a clock of its world: the world is alive */
        if (a == CTL_EXIT)
            n->quit = 1;
        if (a == CTL_STEP) {
            int first = m.first[blk];
            for (int k = 0; k < m.count[blk]; k++) {
                struct nuav *u = &n->u[n->map[k]];
                int e = first + k;
                u->x = m.x[e];
                u->y = m.y[e];
                u->z = m.z[e];
                u->det_id = m.det_id[e];
                u->det_x = m.det_x[e];
                u->det_y = m.det_y[e];
                u->speed = m.speed[e];
                u->leave = m.leave[e];
                u->cboot = m.boot[e];
            }
            n->tick = m.tick;
            n->nstep = m.nstep;
            n->sim_us = m.sim_us;
            n->seed = m.seed;
            n->want_rx = m.nrx[blk];
            n->have_clk = 1;
        }
    }
    vigil_clock_t_decode_cleanup(&m);
}

/* The frame being built belongs to UAV k of the DONE. */
struct emit_ctx {
    struct node *n;
    int k;
};

static int emit(void *user, const uint8_t *frame, int len)
{
    struct emit_ctx *e = user;
    struct node *n = e->n;
    vigil_done_t *d = &n->done;
    if (d->ntx[e->k] >= CTL_MAX_TX) {
        fprintf(stderr, "vigil-node: UAV %d: more than %d frames in one tick (CTL_MAX_TX)\n",
                d->id[e->k], CTL_MAX_TX);
        n->err = 1;
        return -1;
    }
    if (d->nframe == n->cap_frame) {
        n->cap_frame = n->cap_frame ? 2 * n->cap_frame : 64;
        d->flen = realloc(d->flen, (size_t)n->cap_frame * sizeof *d->flen);
    }
    while (d->nbytes + len > n->cap_bytes) {
        n->cap_bytes = n->cap_bytes ? 2 * n->cap_bytes : 4096;
        d->data = realloc(d->data, (size_t)n->cap_bytes);
    }
    if (!d->flen || !d->data)
        abort();
    memcpy(d->data + d->nbytes, frame, (size_t)len);
    d->nbytes += len;
    d->flen[d->nframe++] = (int16_t)len;
    d->ntx[e->k]++;
    return 0;
}

/* The batch of tick t, or NULL; batches of earlier ticks are dropped. */
static vigil_rx_t *batch_of(struct node *n, int32_t t)
{
    vigil_rx_t *got = NULL;
    int keep = 0;
    for (int k = 0; k < n->nrxb; k++) {
        if (n->rxb[k].tick < t) {
            vigil_rx_t_decode_cleanup(&n->rxb[k]);
            continue;
        }
        n->rxb[keep++] = n->rxb[k];
    }
    n->nrxb = keep;
    for (int k = 0; k < n->nrxb; k++)
        if (n->rxb[k].tick == t)
            got = &n->rxb[k];
    return got;
}

/* Group the batch's frames by UAV, radio order kept within each. */
static void group_frames(struct node *n, const vigil_rx_t *b)
{
    for (int i = 0; i < n->nu; i++)
        n->u[i].nrx = 0;
    if (!b)
        return;
    if (b->n > n->cap_order) {
        n->cap_order = b->n;
        n->order = realloc(n->order, (size_t)b->n * sizeof *n->order);
        if (!n->order)
            abort();
    }
    for (int k = 0; k < b->n; k++)
        n->u[n->local[b->dst[k]]].nrx++;
    int o = 0;
    for (int i = 0; i < n->nu; i++) {
        n->u[i].rx0 = o;
        o += n->u[i].nrx;
        n->u[i].nrx = 0;
    }
    for (int k = 0; k < b->n; k++) {
        struct nuav *u = &n->u[n->local[b->dst[k]]];
        n->order[u->rx0 + u->nrx++] = k;
    }
}

/* The DONE's per-entry arrays for at least need entries. */
static void done_reserve(struct node *n, int need)
{
    if (need <= n->cap_entry)
        return;
    int c = n->cap_entry ? n->cap_entry : 16;
    while (c < need)
        c *= 2;
    vigil_done_t *d = &n->done;
    size_t z = (size_t)c;
#define RE(p) (p = realloc(p, z * sizeof *(p)), p ? 0 : (abort(), 0))
    RE(d->id), RE(d->boot), RE(d->ntx), RE(d->cx), RE(d->cy), RE(d->cz), RE(d->speed);
    RE(d->s), RE(d->a), RE(d->b), RE(d->vmax), RE(d->known), RE(d->rx_ok);
    RE(d->rx_rejected), RE(d->moves), RE(d->home_moves), RE(d->claims), RE(d->resolved);
    RE(d->yielded), RE(d->mode), RE(d->dir), RE(d->rphase), RE(d->rev);
    RE(n->epos), RE(n->ef0), RE(n->eb0);
#undef RE
    d->life = realloc(d->life, z * SIM_MAX_INTRUDERS * sizeof *d->life);
    if (!d->life)
        abort();
    n->cap_entry = c;
}

/* A frame for UAV u at tick now (kind: the tampering medium's): its
 * agent's verdict counted as the world counts its deliveries, and returned
 * (0 or a negative VIGIL_ERR_*); an emulated UAV's comes with its tick's
 * reply (step_out; 0 returned, n->err = -1 when the bridge fails), and its
 * bridge fills a replay request. */
static int deliver(struct node *n, struct nuav *u, const uint8_t *p, int len, int kind,
                   uint32_t now)
{
    if (u->qb) {
        if (qb_rx(u->qb, p, len, 0, kind) != 0) {
            fprintf(stderr, "vigil-node: UAV %d: %s\n", u->id, qb_error(u->qb));
            n->err = -1;
        }
        return 0;
    }
    int rc = vigil_agent_rx(&u->ag, p, (size_t)len, now);
    if (rc < 0 && -rc < 32)
        n->rej[-rc]++; /* as the world counts its deliveries */
    return rc;
}

/* Inside a window, tick t (> 0) of it: the frames the shard's own UAVs
 * sent at tick t - 1 - delay that reach UAV i (at position p of per a
 * tick), in the radio's order: senders by slot, each one's frames as
 * sent. No other frame can reach it (world_window.c). */
static void rx_local(struct node *n, int i, int p, int t, int per, uint32_t now)
{
    int s = t - 1 - (n->sc->radio.delay > 0 ? n->sc->radio.delay : 0);
    if (!n->local_rx || s < 0 || n->ent[s * per + p] < 0)
        return;
    const vigil_done_t *d = &n->done;
    int kr = n->ent[s * per + p];
    for (int q = 0; q < per && !n->err; q++) {
        int e = n->ent[s * per + n->ord[q]];
        if (n->ord[q] == p || e < 0 ||
            !sim_in_range(n->epos[kr], n->epos[e], n->sc->radio.rcomm))
            continue;
        for (int f = n->ef0[e], off = n->eb0[e]; f < n->ef0[e] + d->ntx[e] && !n->err; f++) {
            deliver(n, &n->u[i], d->data + off, d->flen[f], TAMPER_NONE, now);
            off += d->flen[f];
        }
    }
}

/* Inside a window, at tick: the detection world_detect makes of UAV u
 * (world_events.c, the same float operations): the first intruder that
 * has appeared, that this boot of it has not seen, within c(z). Returns
 * its index, or -1. */
static int detect_local(const struct node *n, struct nuav *u, int32_t tick)
{
    float c = sim_radius(n->sc, u->pos[2]);
    for (int k = 0; k < n->n_in; k++) {
        if (n->in_te[k] > tick || u->reported[k])
            continue;
        float dx = u->pos[0] - n->in_x[k], dy = u->pos[1] - n->in_y[k];
        if (dx * dx + dy * dy > c * c)
            continue;
        u->reported[k] = 1;
        return k;
    }
    return -1;
}

/* UAV u's emulator is lost at tick t of the window: named in the DONE, no
 * entry of it from t on; the world fails it silently, as in-process. */
static void emu_lost(struct node *n, struct nuav *u, int t)
{
    vigil_done_t *d = &n->done;
    u->lost = 1;
    d->lost_id[d->nlost] = u->id;
    d->lost_tick[d->nlost++] = n->tick + t;
    fprintf(stderr, "vigil-node: t = %.1f s: emulated UAV %d: %s: UAV %d lost (silent "
            "failure)\n", (double)(n->tick + t) * n->sc->tick_ms / 1000.0, u->id,
            qb_error(u->qb), u->id);
}

/* The first half of UAV i's step at tick now (tick t of the window, at
 * position p of per a tick): a boot at a new boot count, the world's
 * commands and frames at the window's first tick (first), else its
 * shard's (rx_local); where it is, its detection; an emulated UAV's tick
 * request goes out here, so that the emulators of a tick run in parallel.
 * 0, 1 (its emulator is lost) or -1 (n->err). */
static int step_in(struct node *n, int i, uint32_t now, const vigil_rx_t *b, const int *off,
                   int first, int p, int t, int per)
{
    struct nuav *u = &n->u[i];
    vigil_done_t *d = &n->done;
    if (first && (!u->started || (uint32_t)u->cboot != u->boot)) {
        /* the world is the one source of configuration: its seed */
        n->sc->seed = (uint64_t)n->seed;
        u->boot = (uint32_t)u->cboot;
        u->last_vmax = n->sc->uav[u->slot].vmax;
        u->lost = 0;
        int rc = u->qb ? qb_boot(u->qb, n->sc, u->slot, &n->path, u->boot)
                       : sim_agent_boot(&u->ag, n->sc, u->slot, &n->path, &u->key, u->boot);
        u->started = 1;
        memset(u->reported, 0, sizeof u->reported); /* as the world's join */
        if (rc == QB_LOST && u->qb)
            return 1;
        if (rc != 0) {
            fprintf(stderr, "vigil-node: UAV %d: init: %s%s%s\n", u->id,
                    u->qb ? qb_error(u->qb) : "", u->qb ? ": " : "", vigil_strerror(rc));
            return n->err = -1;
        }
    }
    /* the world's commands and detection come with the window's first tick */
    float speed = first ? u->speed : 0.0f;
    if (u->qb)
        qb_cmds(u->qb, first ? u->leave : 0, speed);
    else if (sim_agent_cmds(&u->ag, first ? u->leave : 0, speed) != 0) {
        fprintf(stderr, "vigil-node: UAV %d: speed %g refused\n", u->id, (double)speed);
        return n->err = -1;
    }
    for (int j = 0; first && b && j < u->nrx && !n->err; j++) {
        int f = n->order[u->rx0 + j];
        const uint8_t *fr = b->data + off[f];
        int len = b->len[f];
        if (b->kind[f] == TAMPER_REPLAY && !u->qb) { /* the medium replays what it accepted */
            if (!u->last[0])
                continue; /* nothing yet: no replay (verdict 1) */
            fr = &u->last[1];
            len = u->last[0];
        }
        int rrc = deliver(n, u, fr, len, b->kind[f], now);
        if (n->verdicts && !u->qb) { /* an image's come with its reply (step_out) */
            d->verd[f] = (int8_t)rrc;
            if (rrc == 0 && b->kind[f] == TAMPER_NONE) {
                u->last[0] = (uint8_t)len;
                memcpy(&u->last[1], fr, len);
            }
        }
    }
    if (!first)
        rx_local(n, i, p, t, per, now);
    if (n->err)
        return -1;
    if (first) /* where the world has it */
        u->pos[0] = u->x, u->pos[1] = u->y, u->pos[2] = u->z;
    /* the world's detection of the window's first tick, ours after it */
    u->sdet = first ? u->det_id : 0;
    float det_x = u->det_x, det_y = u->det_y;
    for (int e = 0; first && u->sdet > 0 && e < n->n_in; e++)
        if (n->in_idv[e] == u->sdet && !u->reported[e]) {
            u->reported[e] = 1;
            break;
        }
    int e = first ? -1 : detect_local(n, u, n->tick + t);
    if (e >= 0) {
        u->sdet = n->in_idv[e];
        det_x = n->in_x[e];
        det_y = n->in_y[e];
    }
    u->sdet_x = det_x;
    u->sdet_y = det_y;
    struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
    if (u->qb && qb_send_tick(u->qb, n->tick + t, now, &pose, u->sdet, det_x, det_y) != 0)
        return 1;
    return 0;
}

/* The second half: UAV i steps (or its emulator answers) as entry k of
 * the DONE, and flies. 0, 1 (its emulator is lost: no entry) or -1. */
static int step_out(struct node *n, int i, int k, uint32_t now, int first)
{
    struct nuav *u = &n->u[i];
    vigil_done_t *d = &n->done;
    d->id[k] = u->id;
    d->boot[k] = (int32_t)u->boot;
    d->ntx[k] = 0;
    memcpy(n->epos[k], u->pos, sizeof u->pos);
    n->ef0[k] = d->nframe;
    n->eb0[k] = d->nbytes;
    float speed = first ? u->speed : 0.0f;
    struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
    struct sim_view v = { .vmax = speed > 0.0f ? speed : u->last_vmax };
    const char *what = "";
    struct emit_ctx ec = { n, k };
    int rc;
    if (u->qb) {
        uint64_t ok = 0, rej = 0, cok = 0;
        int vd = first && d->nverd > 0; /* its verdicts on the batch, at their places */
        struct qb_counts qc = { &ok, &rej, &cok, n->qcode, NULL, NULL, vd ? d->verd : NULL,
                                vd ? n->order + u->rx0 : NULL };
        rc = qb_finish_tick(u->qb, emit, &ec, &v, &qc, &what);
        if (rc == QB_LOST) { /* frames of a reply it then found malformed: not sent */
            d->nframe = n->ef0[k];
            d->nbytes = n->eb0[k];
            return 1;
        }
        for (int c = 1; c < 32; c++) {
            n->rej[c] += (int32_t)n->qcode[c];
            n->qcode[c] = 0;
        }
    } else {
        rc = sim_agent_step(&u->ag, now, &pose, u->sdet, u->sdet_x, u->sdet_y, emit, &ec, &v,
                            &what);
    }
    if (rc != 0) {
        fprintf(stderr, "vigil-node: UAV %d: %s: %s\n", u->id, what, vigil_strerror(rc));
        return n->err = -1;
    }
    u->last_vmax = v.vmax;
    /* where the world flies it for the next tick of the window */
    sim_fly(u->pos, &v.cmd, v.vmax, (float)n->sc->tick_ms / 1000.0f);
    d->cx[k] = v.cmd.x;
    d->cy[k] = v.cmd.y;
    d->cz[k] = v.cmd.z;
    d->speed[k] = v.cmd.speed;
    d->mode[k] = (int8_t)v.cmd.mode;
    d->s[k] = v.s;
    d->a[k] = v.a;
    d->b[k] = v.b;
    d->vmax[k] = v.vmax;
    d->dir[k] = v.dir;
    d->known[k] = v.known;
    d->rx_ok[k] = (int32_t)v.rx_ok;
    d->rx_rejected[k] = (int32_t)v.rx_rej;
    d->moves[k] = (int32_t)v.moves;
    d->home_moves[k] = (int32_t)v.home_moves;
    struct resp_agent ra = { .phase = 0 };
    if (u->qb) /* the record as its tick reply gave it */
        qb_respond(u->qb, &ra);
    else
        respond_read(&u->ag, n->in_id, n->nev, &ra);
    d->rphase[k] = (int8_t)ra.phase;
    d->rev[k] = (int16_t)ra.ev;
    d->claims[k] = (int32_t)ra.claims;
    d->resolved[k] = (int32_t)ra.resolved;
    d->yielded[k] = (int32_t)ra.yielded;
    for (int e = 0; e < n->nev; e++)
        d->life[k * n->nev + e] = ra.life[e];
    return 0;
}

/* Step once the clock and its batch are in: every tick of the window, each
 * tick's UAVs in order. Returns 1 if stepped. */
static int try_step(struct node *n)
{
    vigil_rx_t *b = batch_of(n, n->tick); /* and the older ones dropped */
    if (n->want_rx == 0)
        b = NULL; /* none was sent: one stamped for this tick is not the world's */
    else if (!b || b->n != n->want_rx)
        return 0;
    int *off = NULL;
    if (b) {
        off = malloc((size_t)(b->n + 1) * sizeof *off);
        if (!off)
            abort();
        off[0] = 0;
        for (int k = 0; k < b->n; k++)
            off[k + 1] = off[k] + b->len[k];
    }
    group_frames(n, b);
    vigil_done_t *d = &n->done;
    d->n = d->nframe = d->nbytes = 0;
    d->nverd = n->verdicts && b ? b->n : 0;
    if (d->nverd > 0) {
        d->verd = realloc(d->verd, (size_t)d->nverd);
        if (!d->verd)
            abort();
        memset(d->verd, 1, (size_t)d->nverd); /* 1: not delivered */
    }
    int per = 0;
    for (int i = 0; i < n->nu; i++)
        if (n->step[i]) { /* a tick's entries in slot order (insertion) */
            int q = per++;
            for (; q > 0 && n->u[n->ix[n->ord[q - 1]]].slot > n->u[i].slot; q--)
                n->ord[q] = n->ord[q - 1];
            n->ord[q] = per - 1;
            n->ix[per - 1] = i;
        }
    done_reserve(n, per * n->nstep);
    if (per * n->nstep > n->cap_ent) {
        n->cap_ent = per * n->nstep;
        n->ent = realloc(n->ent, (size_t)n->cap_ent * sizeof *n->ent);
        if (!n->ent)
            abort();
    }
    d->nlost = 0;
    int64_t tick_us = (int64_t)n->sc->tick_ms * 1000;
    for (int t = 0; t < n->nstep && !n->err; t++) {
        uint32_t now = (uint32_t)((n->sim_us + t * tick_us) / 1000);
        int *ent = n->ent + t * per;
        for (int p = 0; p < per && !n->err; p++) { /* every request of the tick first */
            struct nuav *u = &n->u[n->ix[p]];
            int rc = t > 0 && u->lost ? 1 : step_in(n, n->ix[p], now, b, off, t == 0, p, t, per);
            ent[p] = rc == 0 ? 0 : -1;
            if (rc == 1 && !u->lost)
                emu_lost(n, u, t);
        }
        for (int p = 0; p < per && !n->err; p++) {
            if (ent[p] < 0)
                continue;
            struct nuav *u = &n->u[n->ix[p]];
            int rc = step_out(n, n->ix[p], d->n, now, t == 0);
            ent[p] = rc == 0 ? d->n++ : -1;
            if (rc == 1)
                emu_lost(n, u, t);
        }
    }
    for (int i = 0; i < n->nu && !n->err; i++)
        if (n->step[i])
            ctl_node_stepped(&n->ctl, i, n->tick + n->nstep - 1, n->u[i].cboot);
    free(off);
    if (n->err)
        return 1;
    d->tick = n->tick;
    d->nstep = n->nstep;
    d->nev = n->nev;
    d->nlife = d->n * n->nev;
    d->run_id = n->ctl.run;
    d->nonce = n->ctl.nonce;
    for (int k = 0; k < CTL_N; k++)
        d->refused[k] = (int64_t)n->refused.n[k];
    memcpy(d->rej, n->rej, sizeof d->rej);
    memset(n->rej, 0, sizeof n->rej);
    int prc = ctl_pub_done(n->up, "VIGIL_DONE", &n->ckey, d, &n->buf);
    if (prc == -2) { /* the network (a link down): the world will find us silent */
        if (n->pub_failed++ == 0)
            fprintf(stderr, "vigil-node: publish VIGIL_DONE failed (the network is down?); "
                    "going on\n");
    } else if (prc != 0) {
        fprintf(stderr, "vigil-node: publish VIGIL_DONE failed (%d entries, %d frames: over "
                "CTL_MSG_MAX = %d bytes?)\n", d->n, d->nframe, CTL_MSG_MAX);
        n->err = 1;
    }
    n->stepped = 1;
    return 1;
}

/* The emulators stopped (with report: their statistics to target.txt). */
static int close_bridges(struct node *n, int report)
{
    int rc = 0;
    for (int i = 0; i < n->nu; i++)
        if (n->u[i].qb)
            rc |= node_target_close(&n->tgt, &n->u[i].qb, 1, (int)n->sc->tick_ms, report);
    return rc;
}

/* The world has gone quiet: say so and exit 1 (async-signal-safe: write
 * and _exit only; the message is built before any signal can come). */
static char gone_msg[160];
static size_t gone_len;

static void on_gone(int sig)
{
    (void)sig;
    if (write(2, gone_msg, gone_len) < 0)
        _exit(1);
    _exit(1);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* The usage on f; --help prints it to stdout and exits 0, a wrong command
 * line to stderr (after a message naming what is wrong) and exits 2. */
static void usage(FILE *f, int status)
{
    fprintf(f, "usage: vigil-node SCENARIO --uavs LIST --lcm URL (or LCM_DEFAULT_URL) "
               "[--control-key FILE] [--first-clock S]\n"
               "                  [--target all|ID,ID,... [--target-image ELF] [--qemu PATH]\n"
               "                   [--target-icount SHIFT] [--target-fault SPEC]... [--target-out DIR]]\n"
               "       LIST: UAV ids and ranges, e.g. 1-500 or 1,3,7-9 (--id N: one UAV)\n"
               "       --first-clock S: exit when no world clock came in S s (30; vigil-sim "
               "passes more for many nodes)\n"
               "       --target: those of its UAVs run as emulated flight images (vigil-sim "
               "--distributed --target passes it)\n"
               "       vigil-node --sizes (the control messages' sizes and the largest shard)\n"
               "       vigil-node --help | --version\n");
    exit(status);
}

int main(int argc, char **argv)
{
    const char *file = NULL, *url = NULL, *keyfile = NULL, *uavs = NULL;
    int first_clock_s = NODE_FIRST_CLOCK_S;
    static struct node n;
    node_target_init(&n.tgt);
    for (int i = 1; i < argc; i++) {
        int ta = node_target_arg(&n.tgt, argc, argv, &i);
        if (ta < 0)
            usage(stderr, 2);
        if (ta > 0)
            continue;
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            usage(stdout, 0);
        else if (!strcmp(argv[i], "--version")) {
            printf("vigil-node %s\n", VIGIL_VERSION_STRING);
            return 0;
        } else if (!strcmp(argv[i], "--sizes")) {
            return ctl_print_sizes(stdout) == 0 ? 0 : 1;
        } else if ((!strcmp(argv[i], "--id") || !strcmp(argv[i], "--uavs")) && i + 1 < argc) {
            if (uavs) {
                fprintf(stderr, "vigil-node: one --uavs (or --id) only\n");
                usage(stderr, 2);
            }
            uavs = argv[++i];
        } else if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!strcmp(argv[i], "--control-key") && i + 1 < argc)
            keyfile = argv[++i];
        else if (!strcmp(argv[i], "--first-clock") && i + 1 < argc) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*argv[i] == 0 || *end != 0 || v < 1 || v > 3600) {
                fprintf(stderr, "vigil-node: --first-clock %s: seconds, 1 to 3600\n", argv[i]);
                usage(stderr, 2);
            }
            first_clock_s = (int)v;
        } else if (!file && argv[i][0] != '-')
            file = argv[i];
        else {
            if (!strcmp(argv[i], "--id") || !strcmp(argv[i], "--uavs") ||
                !strcmp(argv[i], "--lcm") || !strcmp(argv[i], "--control-key") ||
                !strcmp(argv[i], "--first-clock"))
                fprintf(stderr, "vigil-node: option '%s' needs a value\n", argv[i]);
            else if (argv[i][0] == '-')
                fprintf(stderr, "vigil-node: unknown option '%s'\n", argv[i]);
            else
                fprintf(stderr, "vigil-node: '%s': one scenario only\n", argv[i]);
            usage(stderr, 2);
        }
    }
    static uint8_t sel[65536];
    int nsel = uavs ? sim_shard_parse(uavs, sel) : 0;
    if (uavs && nsel <= 0) {
        fprintf(stderr, "vigil-node: --uavs '%s': expected UAV ids in 1 .. 65534 and "
                "ranges A-B (A <= B), separated by commas\n", uavs);
        usage(stderr, 2);
    }
    /* --lcm, or LCM_DEFAULT_URL: a udpm URL (the nodes' replies go to port + 1) */
    if (!url)
        url = getenv("LCM_DEFAULT_URL");
    if (!file || !uavs || !url) {
        fprintf(stderr, "vigil-node: %s\n", !file ? "no scenario file given"
                : !uavs ? "--uavs LIST (or --id N) is required"
                : "no --lcm URL and no LCM_DEFAULT_URL");
        usage(stderr, 2);
    }
    static struct sim_scenario sc;
    char err[SIM_ERR_LEN];
    if (sim_scenario_load(&sc, file, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node: %s\n", err);
        return 1;
    }
    if (node_target_setup(&n.tgt, &sc, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node %s: %s\n", uavs, err);
        return 1;
    }
    n.sc = &sc;
    n.nu = nsel;
    n.u = calloc((size_t)nsel, sizeof *n.u);
    n.ids = calloc((size_t)nsel, sizeof *n.ids);
    n.local = malloc(65536 * sizeof *n.local);
    n.cu = calloc((size_t)nsel, sizeof *n.cu);
    n.step = calloc((size_t)nsel, 1);
    n.cc = calloc((size_t)nsel, sizeof *n.cc);
    n.map = calloc((size_t)nsel, sizeof *n.map);
    done_reserve(&n, nsel);
    n.ord = calloc((size_t)nsel, sizeof *n.ord);
    n.lost_id = n.done.lost_id = calloc((size_t)nsel, sizeof *n.lost_id);
    n.lost_tick = n.done.lost_tick = calloc((size_t)nsel, sizeof *n.lost_tick);
    n.ix = calloc((size_t)nsel, sizeof *n.ix);
    n.local_rx = sim_radio_gate_only(&sc);
    n.verdicts = sc.radio.tamper > 0.0f || sc.radio.forge > 0.0f || sc.radio.replay > 0.0f;
    for (int e = 0; e < sc.n_ev && n.n_in < SIM_MAX_INTRUDERS; e++) {
        const struct sim_event *ev = &sc.ev[e];
        if (ev->kind != SIM_EV_INTRUDER)
            continue;
        n.in_idv[n.n_in] = ev->intruder;
        n.in_x[n.n_in] = ev->x;
        n.in_y[n.n_in] = ev->y;
        n.in_te[n.n_in] = INT64_MAX;
        /* an event activates every intruder of its id not yet active */
        for (int f = 0; f < sc.n_ev; f++)
            if (sc.ev[f].kind == SIM_EV_INTRUDER && sc.ev[f].intruder == ev->intruder) {
                int64_t te = llround(sc.ev[f].at * 1000.0 / sc.tick_ms);
                n.in_te[n.n_in] = te < n.in_te[n.n_in] ? te : n.in_te[n.n_in];
            }
        n.n_in++;
    }
    if (!n.u || !n.ids || !n.local || !n.cu || !n.step || !n.cc || !n.map || !n.ord || !n.ix ||
        !n.lost_id || !n.lost_tick) {
        fprintf(stderr, "vigil-node: out of memory for %d UAVs\n", nsel);
        return 1;
    }
    for (int i = 0; i < 65536; i++)
        n.local[i] = -1;
    int k = 0;
    for (int id = 1; id <= 65534; id++) {
        if (!sel[id])
            continue;
        int slot = sim_scenario_slot(&sc, id);
        if (slot < 0) {
            fprintf(stderr, "vigil-node: %s: no [uav] with id %d (--uavs %s)\n", file, id, uavs);
            return 1;
        }
        n.ids[k] = id;
        n.local[id] = (int16_t)k;
        n.u[k] = (struct nuav){ .slot = slot, .id = id, .last_vmax = sc.uav[slot].vmax };
        if (n.tgt.spec && qb_selected(&n.tgt.o, id) &&
            !(n.u[k].qb = qb_new(&n.tgt.o, id, n.tgt.out))) {
            fprintf(stderr, "vigil-node: UAV %d: cannot make the emulator's directory "
                    "(TMPDIR)\n", id);
            return 1;
        }
        k++;
    }
    if (respond_wanted(&sc))
        for (int e = 0; e < sc.n_ev && n.nev < SIM_MAX_INTRUDERS; e++)
            if (sc.ev[e].kind == SIM_EV_INTRUDER)
                n.in_id[n.nev++] = sc.ev[e].intruder;
    float q;
    if (sim_build_path(&sc, &n.path, &q, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node: %s\n", err);
        return 1;
    }
    n.cfg_hash = sim_file_hash(file);
    int64_t nonce;
    if (ctl_random_id(&nonce) != 0) {
        fprintf(stderr, "vigil-node %s: no random source for its nonce (/dev/urandom)\n", uavs);
        return 1;
    }
    ctl_node_init(&n.ctl, n.cfg_hash, nonce, n.cu, n.nu);
    if (keyfile && ctl_key_load(keyfile, &n.ckey, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-node %s: %s\n", uavs, err);
        return 2;
    }
    char upurl[512];
    if (sim_up_url(url, upurl, sizeof upurl) != 0) {
        fprintf(stderr, "vigil-node %s: --lcm %s: expected udpm://ADDR:PORT...\n", uavs, url);
        return 2;
    }
    n.lcm = lcm_create(url);
    n.up = lcm_create(upurl);
    if (!n.lcm || !n.up) {
        fprintf(stderr, "vigil-node %s: lcm_create(%s) failed\n", uavs, n.lcm ? upurl : url);
        return 1;
    }
    char chan[40];
    ctl_rx_channel(nonce, chan, sizeof chan);
    lcm_subscription_set_queue_capacity(lcm_subscribe(n.lcm, chan, on_rx, &n), 0);
    lcm_subscription_set_queue_capacity(lcm_subscribe(n.lcm, "VIGIL_CLOCK", on_clock, &n), 0);
    int fd = lcm_get_fileno(n.lcm);
    double start = now_s(), last = start, hello = 0, armed = 0;
    vigil_hello_t h = { .n = n.nu, .cfg_hash = n.cfg_hash, .nonce = nonce, .id = n.ids };
    snprintf(gone_msg, sizeof gone_msg, "vigil-node %.40s: no clock from the world for %d s: "
             "the world has stopped; exiting\n", uavs, NODE_WORLD_GONE_S);
    gone_len = strlen(gone_msg);
    signal(SIGALRM, on_gone);
    while (!n.quit && !n.err && n.dropped < NODE_DROPPED) {
        double t = now_s();
        if (n.stepped) {
            /* lockstep: block in LCM (no poll per tick); a watchdog re-armed
             * once a second while messages come ends us when they stop */
            if (t - armed >= 1.0) {
                alarm(NODE_WORLD_GONE_S + 1); /* >= NODE_WORLD_GONE_S of silence */
                armed = t;
            }
            if (lcm_handle(n.lcm) != 0) {
                fprintf(stderr, "vigil-node %s: lcm_handle failed\n", uavs);
                n.err = 1;
            }
        } else {
            if (t - hello >= NODE_HELLO_MS / 1000.0) {
                int prc = ctl_pub_hello(n.up, "VIGIL_HELLO", &n.ckey, &h, &n.buf);
                if (prc == -2) {
                    if (n.pub_failed++ == 0)
                        fprintf(stderr, "vigil-node %s: publish VIGIL_HELLO failed (the "
                                "network is down?); trying again\n", uavs);
                } else if (prc != 0) {
                    fprintf(stderr, "vigil-node %s: publish VIGIL_HELLO failed\n", uavs);
                    n.err = 1;
                }
                hello = t;
            }
            struct pollfd p = { fd, POLLIN, 0 };
            if (poll(&p, 1, NODE_HELLO_MS) > 0) {
                lcm_handle(n.lcm);
                if (n.any_clk)
                    last = now_s();
            } else if (n.any_clk && t - last > NODE_WORLD_GONE_S) {
                on_gone(0);
            } else if (!n.any_clk && t - start > first_clock_s) {
                if (n.other_hash)
                    fprintf(stderr, "vigil-node %s: in %d s only a world that loaded another "
                            "scenario file than %s was heard (its hash differs); exiting\n",
                            uavs, first_clock_s, file);
                else
                    fprintf(stderr, "vigil-node %s: no world clock in %d s (is vigil-sim "
                            "--distributed running on %s?); exiting\n", uavs,
                            first_clock_s, url);
                n.err = 1;
            }
        }
        if (n.have_clk && !n.err && try_step(&n))
            n.have_clk = 0;
    }
    alarm(0);
    if (n.dropped >= NODE_DROPPED && !n.quit && !n.err) {
        /* its UAVs were declared lost: a new node (fresh agents, a new
         * nonce) says HELLO and the world admits it as a rejoin */
        fprintf(stderr, "vigil-node %s: the world's clocks no longer name this node (its "
                "UAVs declared lost); starting again to rejoin\n", uavs);
        lcm_destroy(n.up);
        lcm_destroy(n.lcm);
        close_bridges(&n, 0);
        fflush(NULL);
        execv("/proc/self/exe", argv);
        fprintf(stderr, "vigil-node %s: cannot start again: %s\n", uavs, strerror(errno));
        return 1;
    }
    if (ctl_total(&n.refused) > 0) {
        fprintf(stderr, "vigil-node %s: refused ", uavs);
        ctl_print(stderr, &n.refused);
        fprintf(stderr, "\n");
    }
    lcm_destroy(n.up);
    lcm_destroy(n.lcm);
    if (close_bridges(&n, 1) != 0)
        n.err = 1;
    return n.err ? 1 : 0;
}
