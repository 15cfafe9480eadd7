/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/world.c - clock, events, vehicles, radio and metrics; see world.h. */
#include "world.h"

#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "close_checked.h"
#include "qemu_bridge.h"
#include "sim_agent.h"
#include "vigil/err.h"
#include "vigil/info.h"
#include "vigil_batch_t.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_event_t.h"
#include "vigil_frame_t.h"
#include "vigil_hello_t.h"
#include "vigil_pose_t.h"

#define REMOTE_TIMEOUT_MS 10000 /* --lcm in-process: own messages must come back */

static int is_live(const struct wuav *u);
static void add_dist(struct world *w, int kind, int uav);
static void target_lost(struct world *w, int i);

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
    else
        w->log_write_err++; /* reported by world_close_outputs() */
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

/* VIGIL_TX (distributed: frames beyond those inline in done_t). */
static void on_tx(const lcm_recv_buf_t *rb, const char *chan, const vigil_frame_t *m,
                  void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    w->memq_handled++;
    if (m->tick != w->tick || m->src < 1 || m->src > 65534 || m->len < 0 ||
        m->len > RADIO_FRAME_MAX || m->dst < 0 || m->dst >= 64)
        return;
    int slot = w->slot_of[m->src];
    if (slot < 0 || !w->o.remote)
        return;
    stage_tx_at(w, slot, m->dst, m->data, m->len);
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
    }
}

static void take_view(struct wuav *u, const struct sim_view *v)
{
    u->cmd = v->cmd;
    u->s = v->s;
    u->a = v->a;
    u->b = v->b;
    u->dir = v->dir;
    u->vmax = v->vmax;
    u->known = v->known;
    u->moves = v->moves;
    u->home_moves = v->home_moves;
    u->rx_ok = v->rx_ok;
    u->rx_rej = v->rx_rej;
    u->has_view = 1;
}

static void on_done(const lcm_recv_buf_t *rb, const char *chan, const vigil_done_t *m,
                    void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    /* not for this tick, from no UAV of ours, from an earlier boot, a
     * second one, or malformed: refused and counted (a late DONE of a node
     * declared lost lands here too) */
    if (m->tick != w->tick || m->id < 1 || m->id > 65534 || w->slot_of[m->id] < 0) {
        w->node_refused++;
        return;
    }
    int slot = w->slot_of[m->id];
    struct wuav *u = &w->u[slot];
    if (u->got_done || m->boot != (int32_t)u->boot || m->nin < 0 || m->nin > 4) {
        w->node_refused++;
        return;
    }
    for (int k = 0; k < m->nin; k++)
        if (m->inlen[k] < 0 || m->inlen[k] > RADIO_FRAME_MAX) {
            w->node_refused++;
            return;
        }
    u->got_done = 1;
    u->want_tx = m->ntx;
    for (int k = 0; k < m->nin; k++)
        stage_tx_at(w, slot, k, m->in[k], m->inlen[k]);
    struct sim_view v = {
        .cmd = { m->cx, m->cy, m->cz, m->speed, (uint8_t)m->mode },
        .s = m->s, .a = m->a, .b = m->b, .vmax = m->vmax, .dir = m->dir, .known = m->known,
        .moves = (uint32_t)m->moves, .home_moves = (uint32_t)m->home_moves,
        .rx_ok = (uint32_t)m->rx_ok, .rx_rej = (uint32_t)m->rx_rejected,
    };
    take_view(u, &v);
}

static void on_hello(const lcm_recv_buf_t *rb, const char *chan, const vigil_hello_t *m,
                     void *user)
{
    (void)rb;
    (void)chan;
    struct world *w = user;
    if (m->id < 1 || m->id > 65534 || w->slot_of[m->id] < 0)
        return;
    struct wuav *u = &w->u[w->slot_of[m->id]];
    if (m->cfg_hash != w->cfg_hash) {
        w->bad_hello = m->id; /* a node that loaded another scenario file */
        return;
    }
    u->has_hello = 1;
    /* a node process started for a UAV that is down: it rejoins */
    if (u->joined && (u->failed || u->left))
        u->rejoin = 1;
}

/* The frames a UAV sent this tick, one frame_t each, into the log: the same
 * bytes in both modes, in slot order. */
static void log_tx(struct world *w)
{
    if (!w->log)
        return;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        for (int k = 0; k < u->nstx; k++) {
            vigil_frame_t *f = &w->logf;
            memset(f, 0, sizeof *f);
            f->sim_us = tick_us(w, w->tick);
            f->tick = w->tick;
            f->src = w->sc->uav[i].id;
            f->len = u->stx[k][0];
            memcpy(f->data, &u->stx[k][1], (size_t)f->len);
            uint8_t buf[320];
            int n = vigil_frame_t_encode(buf, 0, sizeof buf, f);
            if (n > 0)
                log_msg(w, "VIGIL_TX", f->sim_us, buf, n);
        }
    }
}

/* ---- init ---------------------------------------------------------------- */

int world_init(struct world *w, const struct sim_scenario *sc,
               const struct world_opts *o)
{
    memset(w, 0, sizeof *w);
#if defined(M_TRIM_THRESHOLD) && !defined(SIM_NO_MALLOPT) /* -DSIM_NO_MALLOPT: to measure without */
    /* glibc: lcm_handle frees each decoded message; with the default trim
     * threshold that free gave memory back (brk, TLB flush) and the next
     * message faulted it in again, every tick. Keep 64 MiB of free heap. */
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, 1 << 20);
#endif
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
        w->slot_of[sc->uav[i].id] = (int32_t)i;
        w->u[i].vmax = sc->uav[i].vmax;
        w->u[i].ag = w->agents ? &w->agents[i] : NULL;
        w->u[i].gcell = -1;
        w->u[i].t_done = -1.0;
        for (int e = 0; e < SIM_MAX_INTRUDERS; e++)
            w->u[i].t_know[e] = -1.0;
    }
    if (o->target && (o->remote || sc->mission == 2 || sc->radio.tamper > 0.0f ||
                      sc->radio.forge > 0.0f || sc->radio.replay > 0.0f)) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: --target: emulated UAVs run in-process "
                 "patrol missions without [radio] tamper / forge / replay", sc->file);
        return -1;
    }
    for (int i = 0; o->target && o->coop && i < w->n; i++)
        if (qb_selected(o->target, sc->uav[i].id) &&
            !(w->u[i].qb = qb_new(o->target, sc->uav[i].id, o->outdir)))
            return -1;
    for (int k = 0; o->target && k < o->target->n_ids; k++)
        if (o->target->ids[k] > 65534 || w->slot_of[o->target->ids[k]] < 0) {
            snprintf(w->errmsg, sizeof w->errmsg, "--target: %s has no UAV %d", sc->file,
                     o->target->ids[k]);
            return -1;
        }
    struct radio_cfg rc = {
        .rcomm = sc->radio.rcomm, .loss = sc->radio.loss, .dup = sc->radio.dup,
        .reorder = sc->radio.reorder, .corrupt = sc->radio.corrupt,
        .reorder_max = sc->radio.reorder_max, .delay = sc->radio.delay,
        .enabled = o->coop,
    };
    /* -- radio models (radio.h): the scenario's [radio] model keys and its
     * buildings -- */
    struct radio_building bld[SIM_MAX_OBST];
    for (int k = 0; k < sc->n_obst; k++)
        bld[k] = (struct radio_building){ 0, sc->obst[k].x0, sc->obst[k].y0, sc->obst[k].x1,
                                          sc->obst[k].y1, sc->obst_h[k] };
    const struct sim_radio *sr = &sc->radio;
    rc.model = sr->model;
    rc.occlusion = sr->occlusion;
    rc.bld = bld;
    rc.n_bld = sr->occlusion ? sc->n_obst : 0;
    rc.tx_dbm = sr->tx_dbm;
    rc.l0_db = sr->l0_db;
    rc.exponent = sr->exponent;
    rc.sigma_db = sr->sigma_db;
    rc.noise_dbm = sr->noise_dbm;
    rc.sens_dbm = sr->sens_dbm;
    rc.max_range = sr->max_range;
    rc.wall_db = sr->wall_db;
    rc.tau_s = sr->tau_s;
    rc.burst = sr->burst;
    rc.p_gb = sr->p_gb;
    rc.p_bg = sr->p_bg;
    rc.loss_good = sr->loss_good;
    rc.loss_bad = sr->loss_bad;
    rc.bitrate = sr->bitrate;
    rc.csma = sr->csma;
    rc.tick_us = sc->tick_ms * 1000;
    if (radio_init(&w->radio, &rc, sc->seed) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [radio]: the radio model refused its "
                 "parameters, or no memory", sc->file);
        return -1;
    }
    /* -- end radio models -- */
    w->ids = calloc((size_t)w->n, sizeof *w->ids);
    if (!w->ids)
        return -1;
    for (int i = 0; i < w->n; i++)
        w->ids[i] = sc->uav[i].id;
    struct tamper_cfg tc = {
        .tamper = o->coop ? sc->radio.tamper : 0.0f, .forge = o->coop ? sc->radio.forge : 0.0f,
        .replay = o->coop ? sc->radio.replay : 0.0f, .L = w->L,
        .x0 = sc->area.x0, .y0 = sc->area.y0, .x1 = sc->area.x1, .y1 = sc->area.y1,
        .ids = w->ids, .n = w->n,
    };
    if (tamper_init(&w->tamper, &tc, sc->seed ^ 0x5441u) != 0)
        return -1;
    if (o->remote && tamper_on(&w->tamper)) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [radio] tamper / forge / replay: only "
                 "in-process runs (the world must see each frame's verdict)", sc->file);
        return -1;
    }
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
    if (node_idle_init(&w->nodes, w->L, w->n_nodes) != 0 || interf_init(&w->itf, w->n) != 0)
        return -1;
    for (int i = 0; i < sc->n_ev; i++)
        if (sc->ev[i].kind == SIM_EV_INTRUDER) {
            if (w->n_in == SIM_MAX_INTRUDERS) {
                snprintf(w->errmsg, sizeof w->errmsg, "%s:%d: [event] kind: more than %d "
                         "intruder events", sc->file, sc->ev[i].line, SIM_MAX_INTRUDERS);
                return -1;
            }
            struct intruder *in = &w->in[w->n_in++];
            in->id = sc->ev[i].intruder;
            in->x = sc->ev[i].x;
            in->y = sc->ev[i].y;
            in->t_appear = sc->ev[i].at;
            in->t_detect = -1;
            in->t_all = -1;
        }
    add_dist(w, 0, 0); /* the start */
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
        vigil_frame_t_subscription_t *s = vigil_frame_t_subscribe(w->lcm_up, "VIGIL_TX", on_tx, w);
        vigil_frame_t_subscription_set_queue_capacity(s, 0);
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
    w->sv = calloc((size_t)w->n, sizeof *w->sv);
    if (!w->sv)
        return -1;
    if (o->outdir) {
        char p[512];
        snprintf(p, sizeof p, "%s/tracks%s.csv", o->outdir, o->suffix);
        w->f_tracks = fopen(p, "w");
        if (w->f_tracks) {
            snprintf(p, sizeof p, "%s/idleness%s.csv", o->outdir, o->suffix);
            w->f_idle = fopen(p, "w");
        }
        if (!w->f_tracks || !w->f_idle) { /* p: the file that failed */
            snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s: %s", p, strerror(errno));
            return -1;
        }
        fprintf(w->f_tracks, "t;id;alive;x;y;z;s;a;b;dir;known\n");
        fprintf(w->f_idle, "Time;Robot;Node;Idleness;Interferences\n");
        if (o->write_log) {
            snprintf(p, sizeof p, "%s/vigil%s.lcmlog", o->outdir, o->suffix);
            w->log = lcm_eventlog_create(p, "w");
            if (!w->log) {
                snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s: %s", p, strerror(errno));
                return -1;
            }
        }
    }
    /* ---- responding (respond.c) ---- */
    if (respond_init(w) != 0)
        return -1;
    return 0;
}

/* -- checked output files (world.h) */
int sim_close_file(FILE *f, const char *path)
{
    return close_checked(f, "vigil-sim", path) ? -1 : 0;
}

int world_close_outputs(struct world *w)
{
    int rc = 0;
    char p[700];
    const char *dir = w->o.outdir ? w->o.outdir : ".", *sfx = w->o.suffix ? w->o.suffix : "";
    if (respond_close_outputs(w) != 0) /* responding (respond.c) */
        rc = -1;
    snprintf(p, sizeof p, "%s/tracks%s.csv", dir, sfx);
    if (sim_close_file(w->f_tracks, p) != 0)
        rc = -1;
    w->f_tracks = NULL;
    snprintf(p, sizeof p, "%s/idleness%s.csv", dir, sfx);
    if (sim_close_file(w->f_idle, p) != 0)
        rc = -1;
    w->f_idle = NULL;
    if (w->log) {
        /* lcm_eventlog_destroy() closes without a result: flush its FILE
         * (eventlog.h makes it public) and look at the error flag first */
        snprintf(p, sizeof p, "%s/vigil%s.lcmlog", dir, sfx);
        errno = 0;
        int bad = fflush(w->log->f) != 0 || ferror(w->log->f);
        int e = errno;
        lcm_eventlog_destroy(w->log);
        w->log = NULL;
        if (bad || w->log_write_err) {
            fprintf(stderr, "vigil-sim: writing %s failed: %s (%llu events not written)\n", p,
                    e ? strerror(e) : "write error", (unsigned long long)w->log_write_err);
            rc = -1;
        }
    }
    /* emulated UAVs (qemu_bridge.h): their statistics go to target.txt */
    FILE *tf = NULL;
    int tf_bad = 0;
    snprintf(p, sizeof p, "%s/target.txt", dir);
    for (int i = 0; w->u && i < w->n; i++)
        if (w->u[i].qb) {
            if (!tf && !tf_bad && w->o.outdir) {
                tf = fopen(p, "w");
                if (!tf) {
                    fprintf(stderr, "vigil-sim: cannot create %s: %s\n", p, strerror(errno));
                    tf_bad = 1;
                    rc = -1;
                }
            }
            qb_close(w->u[i].qb, tf, w->sc->tick_ms);
            w->u[i].qb = NULL;
        }
    if (sim_close_file(tf, p) != 0)
        rc = -1;
    return rc;
}
/* -- end checked output files */

void world_free(struct world *w)
{
    /* after a successful run they are closed already; on an error path a
     * failed close is still named, the run has failed anyway */
    (void)world_close_outputs(w);
    respond_free(w); /* responding (respond.c) */
    if (w->lcm_up) {
        if (w->sub_tx)
            vigil_frame_t_unsubscribe(w->lcm_up, w->sub_tx);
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
    free(w->sv);
    for (int i = 0; w->u && i < w->n; i++)
        free(w->u[i].stx);
    free(w->u);
    free(w->agents);
    free(w->pos);
    free(w->live);
    free(w->slot_of);
    node_idle_free(&w->nodes);
    interf_free(&w->itf);
    free(w->gvisits);
    free(w->smp);
    free(w->dist);
    radio_free(&w->radio);
    tamper_free(&w->tamper);
    free(w->ids);
    area_idle_free(&w->area);
    path_idle_free(&w->pidle);
    memset(w, 0, sizeof *w);
}

/* ---- agent operations: direct (in-process) ------------------------------- */

static int is_live(const struct wuav *u)
{
    return u->joined && !u->failed && !u->left;
}

static void add_dist(struct world *w, int kind, int uav)
{
    double t = tick_s(w, w->tick);
    struct disturbance *last = w->n_dist ? &w->dist[w->n_dist - 1] : NULL;
    if (last && last->t == t) { /* the same tick: one disturbance */
        last->n_more++;
        return;
    }
    if (w->n_dist >= w->cap_dist) {
        w->cap_dist = w->cap_dist ? 2 * w->cap_dist : 64;
        w->dist = realloc(w->dist, (size_t)w->cap_dist * sizeof *w->dist);
        if (!w->dist)
            abort();
    }
    w->dist[w->n_dist++] = (struct disturbance){ t, kind, uav, 0, 0, -1.0 };
}

/* responding (respond.c) */
void world_disturb(struct world *w, int kind, int uav)
{
    add_dist(w, kind, uav);
}

/* Join, or rejoin after a failure or a departure: a reboot with lost
 * state and the boot count + 1. */
static int uav_join(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    int rejoin = u->joined;
    if (rejoin) {
        u->rx_ok_base += u->rx_ok; /* the agent's counters restart at 0 */
        u->rx_rej_base += u->rx_rej;
        u->rx_ok = u->rx_rej = 0;
        u->boot++;
        u->failed = u->left = u->leaving = u->lost = 0;
        u->rejoin = 0;
        u->has_view = 0;
        u->known = 0;
        memset(u->reported, 0, sizeof u->reported);
        u->cmd = (struct vigil_cmd){ 0 };
        u->gcell = -1;
        u->stall_from = 0;
        u->det_id = 0;
        u->set_speed = 0;
        u->do_leave = 0;
        u->vmax = w->sc->uav[i].vmax;
    }
    sim_start_pose(w->sc, i, &w->path, u->pos);
    if (u->qb) {
        u->joined = 1;
        u->prev_s = -1.0f;
        int rc = qb_boot(u->qb, w->sc, i, &w->path, u->boot);
        if (rc == QB_LOST)
            target_lost(w, i);
        else if (rc != 0)
            return wfail(w, qb_error(u->qb)[0] ? qb_error(u->qb) : "qb_boot", rc);
        return 0;
    }
    if (!w->o.remote) {
        int rc = sim_agent_boot(u->ag, w->sc, i, &w->path, &u->key, u->boot);
        if (rc != 0)
            return wfail(w, "vigil_agent_init", rc);
    }
    u->joined = 1;
    u->prev_s = -1.0f;
    return 0;
}

/* ---- steps of a tick ----------------------------------------------------- */

static int ev_fail(struct world *w, const struct sim_event *ev, const char *why)
{
    char msg[400];
    snprintf(msg, sizeof msg, "%s:%d: [event] at %g s: UAV %d %s", w->sc->file, ev->line,
             ev->at, ev->uav, why);
    return wfail(w, msg, 0);
}

static int apply_events(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    if (w->tick == 0)
        for (int i = 0; i < w->n; i++)
            if (!sc->uav[i].absent0 && uav_join(w, i) != 0)
                return -1;
    for (int i = 0; i < w->n; i++) {
        if (w->u[i].rejoin || /* distributed: a node started again; or an emulator */
            (w->u[i].qb && w->u[i].lost && qb_restart_due(w->u[i].qb, w->tick))) {
            if (uav_join(w, i) != 0)
                return -1;
            log_event(w, VIGIL_EVENT_T_JOIN, sc->uav[i].id, 0, 0, 0);
            add_dist(w, SIM_EV_JOIN, sc->uav[i].id);
            continue;
        }
        /* the [uav] join time: only for a UAV not yet joined (no llround
         * per UAV per tick otherwise) */
        if (!(sc->uav[i].join > 0.0) || w->u[i].joined)
            continue;
        if ((int32_t)llround(sc->uav[i].join * 1000.0 / sc->tick_ms) == w->tick) {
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
        /* The parser refused impossible timelines; what is left is a UAV
         * lost in a distributed run (counted and reported) or a defect. */
        if (u && ev->kind != SIM_EV_JOIN && !is_live(u)) {
            if (u->lost) {
                w->ev_not_applied++;
                continue;
            }
            return ev_fail(w, ev, "is not flying");
        }
        switch (ev->kind) {
        case SIM_EV_JOIN: /* a UAV still landing after its leave reboots too */
            if (is_live(u) && !u->leaving)
                return ev_fail(w, ev, "is already flying");
            if (uav_join(w, slot) != 0)
                return -1;
            log_event(w, VIGIL_EVENT_T_JOIN, ev->uav, 0, 0, 0);
            add_dist(w, SIM_EV_JOIN, ev->uav);
            break;
        case SIM_EV_FAIL:
            u->failed = 1;
            log_event(w, VIGIL_EVENT_T_FAIL, ev->uav, 0, 0, 0);
            add_dist(w, SIM_EV_FAIL, ev->uav);
            break;
        case SIM_EV_LEAVE:
            if (u->leaving)
                return ev_fail(w, ev, "has already announced its leave");
            u->leaving = 1;
            if (w->o.remote)
                u->do_leave = 1;
            else if (u->qb)
                qb_cmds(u->qb, 1, 0.0f);
            else
                (void)sim_agent_cmds(u->ag, 1, 0.0f);
            log_event(w, VIGIL_EVENT_T_LEAVE, ev->uav, 0, 0, 0);
            add_dist(w, SIM_EV_LEAVE, ev->uav);
            break;
        case SIM_EV_SPEED:
            if (w->o.remote) {
                u->set_speed = ev->speed;
            } else if (u->qb) {
                qb_cmds(u->qb, 0, ev->speed);
            } else {
                int rc = sim_agent_cmds(u->ag, 0, ev->speed);
                if (rc != 0)
                    return wfail(w, "vigil_agent_set_speed", rc);
            }
            u->vmax = ev->speed;
            log_event(w, VIGIL_EVENT_T_SPEED, ev->uav, 0, ev->speed, 0);
            add_dist(w, SIM_EV_SPEED, ev->uav);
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

/* The tampering medium's verdicts, and what it injects after a delivery
 * (counted with the radio's rejections too: the agent saw them). */
static void inject(struct world *w, int dst, const uint8_t *p, size_t len, int kind,
                   int rc, uint32_t now)
{
    tamper_result(&w->tamper, dst, kind, p, len, rc);
    const uint8_t *x;
    size_t n = tamper_inject(&w->tamper, dst, &x, &kind);
    if (!n)
        return;
    rc = vigil_agent_rx(w->u[dst].ag, x, n, now);
    if (rc == 0) {
        w->rx_ok++;
    } else {
        w->rx_rej++;
        if (-rc > 0 && -rc < 32)
            w->rej_code[-rc]++;
    }
    tamper_result(&w->tamper, dst, kind, x, n, rc);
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
        if (u->qb) { /* verdicts come with the tick's reply */
            if (qb_rx(u->qb, p, (int)len, d[i].nflip != 0) != 0)
                return wfail(w, qb_error(u->qb), 0);
            if (d[i].nflip)
                w->rx_corrupt++;
            continue;
        }
        int kind = TAMPER_NONE;
        if (w->tamper.cfg.tamper > 0.0f)
            p = tamper_rewrite(&w->tamper, p, len, &len, &kind);
        uint64_t p0 = w->o.prof ? prof_now() : 0;
        int rc = vigil_agent_rx(u->ag, p, len, now);
        if (w->o.prof) {
            w->prof.core += prof_now() - p0;
            w->prof.n_core++;
        }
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
        if (tamper_on(&w->tamper))
            inject(w, d[i].dst, p, len, kind, rc, now);
    }
    radio_done(&w->radio, w->tick);
    return 0;
}

static int detect(struct world *w)
{
    if (w->n_in == 0) /* no intruder in the scenario: skip the footprints */
        return 0;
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
            u->det_id = (int16_t)in->id; /* handed to the agent with its step */
            u->det_x = in->x;
            u->det_y = in->y;
            break; /* one detection per UAV per tick */
        }
    }
    return 0;
}

static int flush_batch(struct world *w)
{
    vigil_batch_t *b = &w->batch;
    if (b->n == 0)
        return 0;
    uint64_t p0 = w->o.prof ? prof_now() : 0;
    if (vigil_batch_t_publish(w->lcm, "VIGIL_TXB", b) != 0)
        return wfail(w, "publish VIGIL_TXB", 0);
    if (w->o.prof) {
        w->prof.lcm += prof_now() - p0;
        w->prof.n_lcm++;
    }
    w->memq_pub++;
    b->n = 0;
    return 0;
}

struct emit_local { struct world *w; int slot; };

static int emit_local(void *user, const uint8_t *frame, int len)
{
    struct emit_local *e = user;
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

static int step_local(struct world *w)
{
    uint32_t now = (uint32_t)(tick_us(w, w->tick) / 1000u); /* ms, wraps at 2^32 ms like a flight clock */
    vigil_batch_t *b = &w->batch;
    b->sim_us = tick_us(w, w->tick);
    b->tick = w->tick;
    b->n = 0;
    /* emulated UAVs: every tick request goes out first, so that the
     * emulators run in parallel; the replies are taken in slot order */
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
        if (u->qb && is_live(u) &&
            qb_send_tick(u->qb, w->tick, now, &pose, u->det_id, u->det_x, u->det_y) != 0)
            target_lost(w, i);
    }
    struct qb_counts qc = { &w->rx_ok, &w->rx_rej, &w->rx_corrupt_ok, w->rej_code };
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u))
            continue;
        struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
        uint64_t p0 = w->o.prof ? prof_now() : 0, lcm0 = w->prof.lcm;
        struct emit_local e = { w, i };
        struct sim_view v = { .s = u->s, .a = u->a, .b = u->b, .dir = u->dir,
                              .vmax = u->vmax };
        const char *what = "";
        int rc = u->qb ? qb_finish_tick(u->qb, emit_local, &e, &v, &qc, &what)
                       : sim_agent_step(u->ag, now, &pose, u->det_id, u->det_x, u->det_y,
                                        emit_local, &e, &v, &what);
        u->det_id = 0;
        if (rc == QB_LOST && u->qb) {
            target_lost(w, i);
            continue;
        }
        if (rc != 0)
            return w->err ? -1 : wfail(w, what, rc);
        if (w->o.prof) { /* step and tx, less the publishes made in between */
            w->prof.core += prof_now() - p0 - (w->prof.lcm - lcm0);
            w->prof.n_core++;
        }
        take_view(u, &v);
    }
    if (flush_batch(w) != 0)
        return -1;
    /* memq delivers one message per handle, in publish order; handling
     * exactly what was published avoids a select() per call */
    if (w->memq) {
        uint64_t p0 = w->o.prof ? prof_now() : 0;
        for (uint64_t k = w->memq_handled; k < w->memq_pub; k++)
            if (lcm_handle(w->lcm) != 0)
                return wfail(w, "lcm_handle", 0);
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
            return wfail(w, "own LCM messages did not come back (lost or no loopback)", 0);
    }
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
        if (w->bad_hello) {
            char msg[400];
            snprintf(msg, sizeof msg, "vigil-node %d loaded another scenario file than %s "
                     "(its hash differs)", w->bad_hello, w->sc->file);
            return wfail(w, msg, 0);
        }
        if (missing < 0)
            return 0;
        if (ms_since(&t0) > WORLD_HELLO_WAIT_MS) {
            char msg[160];
            snprintf(msg, sizeof msg, "vigil-node %d did not start (no hello in %d ms)",
                     w->sc->uav[missing].id, WORLD_HELLO_WAIT_MS);
            return wfail(w, msg, 0);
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
    u->t_lost = tick_s(w, w->tick);
    u->nstx = u->gotstx = 0;
    w->n_lost++;
    log_event(w, VIGIL_EVENT_T_FAIL, w->sc->uav[i].id, 0, 0, 0);
    add_dist(w, SIM_EV_FAIL, w->sc->uav[i].id);
    w->dist[w->n_dist - 1].lost = 1;
    fprintf(stderr, "vigil-sim: t = %.1f s: vigil-node %d did not answer in %d ms: "
            "UAV %d lost (silent failure)\n", u->t_lost, w->sc->uav[i].id,
            WORLD_NODE_WAIT_MS, w->sc->uav[i].id);
}

/* An emulated UAV whose emulator died or went silent: its UAV fails
 * silently now, as a lost node does. */
static void target_lost(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    if (u->lost)
        return;
    u->failed = 1;
    u->lost = 1;
    u->t_lost = tick_s(w, w->tick);
    w->n_lost++;
    log_event(w, VIGIL_EVENT_T_FAIL, w->sc->uav[i].id, 0, 0, 0);
    add_dist(w, SIM_EV_FAIL, w->sc->uav[i].id);
    w->dist[w->n_dist - 1].lost = 1;
    fprintf(stderr, "vigil-sim: t = %.1f s: emulated UAV %d: %s: UAV %d lost (silent "
            "failure)\n", u->t_lost, w->sc->uav[i].id, qb_error(u->qb), w->sc->uav[i].id);
}

static int step_remote(struct world *w)
{
    if (w->tick == 0 && wait_hello(w) != 0)
        return -1;
    vigil_clock_t *m = &w->clk;
    memset(m, 0, sizeof *m);
    m->sim_us = tick_us(w, w->tick);
    m->tick = w->tick;
    m->n = w->n;
    m->seed = (int64_t)w->sc->seed;
    m->cfg_hash = w->cfg_hash;
    int want = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        u->got_done = 0;
        u->want_tx = -1;
        u->nstx = u->gotstx = 0;
        m->boot[i] = (int32_t)u->boot;
        if (!is_live(u))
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
    if (vigil_clock_t_publish(w->lcm, "VIGIL_CLOCK", m) != 0)
        return wfail(w, "publish VIGIL_CLOCK", 0);
    int fd = lcm_get_fileno(w->lcm_up);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        int ready = 0;
        for (int i = 0; i < w->n; i++)
            if (is_live(&w->u[i]) && w->u[i].got_done && w->u[i].gotstx >= w->u[i].want_tx)
                ready++;
        if (ready == want)
            break;
        int64_t left = WORLD_NODE_WAIT_MS - ms_since(&t0);
        if (left <= 0) {
            for (int i = 0; i < w->n; i++) {
                struct wuav *u = &w->u[i];
                if (is_live(u) && !(u->got_done && u->gotstx >= u->want_tx))
                    node_lost(w, i);
            }
            break;
        }
        struct pollfd pfd = { fd, POLLIN, 0 };
        if (poll(&pfd, 1, (int)left) > 0)
            lcm_handle(w->lcm_up);
    }
    for (int i = 0; i < w->n; i++)
        if (is_live(&w->u[i]))
            w->frames_out += (uint64_t)w->u[i].nstx;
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

static int radio_gate(struct world *w)
{
    for (int i = 0; i < w->n; i++) {
        w->pos[i][0] = w->u[i].pos[0];
        w->pos[i][1] = w->u[i].pos[1];
        w->pos[i][2] = w->u[i].pos[2];
        w->live[i] = (uint8_t)is_live(&w->u[i]);
    }
    if (radio_index(&w->radio, (const float(*)[3])w->pos, w->live, w->n) != 0)
        return wfail(w, "radio index: a position is not finite, or out of memory", 0);
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        for (int k = 0; k < u->nstx; k++)
            if (radio_send(&w->radio, w->tick, i, &u->stx[k][1], u->stx[k][0]) < 0)
                return wfail(w, "radio: out of memory for deliveries", 0);
        u->nstx = 0;
    }
    /* -- radio models: airtime places the tick's frames, then delivers -- */
    if (radio_flush(&w->radio, w->tick) != 0)
        return wfail(w, "radio: out of memory for deliveries", 0);
    return 0;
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

/* patrolling_sim-style visits of the nodes every c metres, as u moved
 * from s0 to s1 during the tick (idleness.csv), and the interference
 * count. Queries the radio's index without touching its counters. */
static void write_idleness(struct world *w, int i, float s0, float s1, double t)
{
    struct wuav *u = &w->u[i];
    if (interf_open(&w->itf, i, t))
        interf_update(&w->itf, i, radio_any_within(&w->radio, i, INTERF_DIST_M), t);
    int nd, dir, nv = u->prev_s >= 0 ? node_idle_span(&w->nodes, s0, s1, &nd, &dir) : 0;
    for (int v = 0; v < nv; v++, nd += dir) {
        double h = node_idle_visit(&w->nodes, nd, t);
        if (h >= 0 && w->f_idle)
            fprintf(w->f_idle, "%.1f;%d;%d;%.1f;%llu\n", t, w->sc->uav[i].id, nd, h,
                    (unsigned long long)w->itf.count);
    }
}

/* Per tick: footprints, grid arrivals, path visits, intruder knowledge. */
static void measure_visits(struct world *w, double t)
{
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u) || !u->has_view)
            continue;
        /* c(z) of the scenario's altitude is w->c: no tanf per UAV and tick */
        float cz = u->pos[2] == w->sc->z ? w->c : sim_radius(w->sc, u->pos[2]);
        area_idle_cover(&w->area, u->pos[0], u->pos[1], cz, t);
        if (w->grid)
            grid_arrival(w, u, t);
        float s0 = u->prev_s < 0 ? u->s : u->prev_s;
        path_idle_visit(&w->pidle, s0, u->s, t);
        write_idleness(w, i, s0, u->s, t);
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
}

/* One sample of the time series: idleness, segment and partition error. */
static void measure_sample(struct world *w, double t)
{
    struct sample sm;
    memset(&sm, 0, sizeof sm);
    sm.t = t;
    area_idle_stat(&w->area, t, &sm.hmax, &sm.hmean);
    sm.phmax = path_idle_max(&w->pidle, t);
    int n = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!is_live(u) || !u->has_view || u->leaving || u->away) /* away: respond.c */
            continue;
        w->sv[n++] = (struct seg_view){ u->a, u->b, u->vmax };
        sm.sumv += u->vmax;
    }
    sm.nlive = n;
    if (w->grid)
        sm.seg = sm.part = 0.0; /* no path to divide */
    else
        sm.seg = n ? segment_error(w->sv, n, w->L, &sm.part) : 1.0;
    if (!n && !w->grid)
        sm.part = 1.0;
    if (w->n_smp >= w->cap_smp) {
        w->cap_smp = w->cap_smp ? 2 * w->cap_smp : 1024;
        w->smp = realloc(w->smp, (size_t)w->cap_smp * sizeof *w->smp);
        if (!w->smp)
            abort();
    }
    w->smp[w->n_smp++] = sm;
}

/* A live patrolling UAV whose s does not change is stuck: a finding to
 * report, not a state the algorithms allow. */
static void check_stall(struct world *w, struct wuav *u, double t)
{
    if (w->grid || !is_live(u) || !u->has_view || u->leaving)
        return;
    if (u->s != u->stall_s || u->stall_from <= 0) {
        u->stall_s = u->s;
        u->stall_from = t;
    } else if (t - u->stall_from > u->stall_max) {
        u->stall_max = t - u->stall_from;
        u->stall_at = u->stall_from;
        u->stall_pos = u->s;
    }
}

/* tracks.csv row and VIGIL_POSE log record of a UAV at sample time t. */
static void write_track(struct world *w, int i, double t)
{
    struct wuav *u = &w->u[i];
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

static void measure(struct world *w)
{
    double t = tick_s(w, w->tick + 1);
    measure_visits(w, t);
    if ((w->tick + 1) % w->sample_ticks != 0)
        return;
    measure_sample(w, t);
    for (int i = 0; i < w->n; i++) {
        if (!w->u[i].joined)
            continue;
        check_stall(w, &w->u[i], t);
        write_track(w, i, t);
    }
}

int world_tick(struct world *w)
{
    uint64_t p0 = w->o.prof ? prof_now() : 0;
    if (apply_events(w) != 0 || deliver(w) != 0 || detect(w) != 0)
        return -1;
    if ((w->o.remote ? step_remote(w) : step_local(w)) != 0)
        return -1;
    respond_tick(w); /* responding (respond.c) */
    log_tx(w);
    uint64_t p1 = w->o.prof ? prof_now() : 0;
    if (radio_gate(w) != 0)
        return -1;
    if (w->o.prof)
        w->prof.radio += prof_now() - p1;
    fly(w);
    uint64_t p2 = w->o.prof ? prof_now() : 0;
    measure(w);
    w->tick++;
    if (w->o.prof) {
        uint64_t p3 = prof_now();
        w->prof.metrics += p3 - p2;
        w->prof.tick += p3 - p0;
        w->prof.n_tick++;
    }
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
    /* A terminal gets one line redrawn every 0.25 s; a pipe or a file gets
     * a line every WORLD_PROGRESS_S s (tests follow a run's simulated time
     * through it). Time-based: one clock read per tick (vDSO, tens of ns),
     * so a slow dense run reports as often as a fast one. */
    int tty = isatty(2), shown = 0;
    double every = tty ? 0.25 : WORLD_PROGRESS_S;
    while (w->tick < w->nticks) {
        if (world_tick(w) != 0)
            return -1;
        if (w->o.progress) {
            double now = wall_now();
            if (now - last > every) {
                last = now;
                shown = tty;
                double sim = tick_s(w, w->tick), total = tick_s(w, w->nticks);
                double x = sim / (now - t0);
                fprintf(stderr, "%s%s%s: t = %.0f / %.0f s, %.3gx real time, ETA %.0f s%s",
                        tty ? "\r  " : "vigil-sim: ", w->sc->name, w->o.suffix, sim, total, x,
                        (total - sim) / x, tty ? "   " : "\n");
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
            w->rx_ok += w->u[i].rx_ok + w->u[i].rx_ok_base;
            w->rx_rej += w->u[i].rx_rej + w->u[i].rx_rej_base;
        }
    }
    for (int d = 0; d < w->n_dist; d++) {
        double t1 = d + 1 < w->n_dist ? w->dist[d + 1].t : 1e300;
        w->dist[d].conv = converge_after(w->smp, w->n_smp, w->dist[d].t, t1,
                                         w->sc->converge_eps, w->sc->converge_hold);
    }
}

double world_seg_threshold(const struct world *w, int n)
{
    return converge_threshold(w->sc->converge_eps, n);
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

int sim_up_url(const char *url, char *out, size_t cap)
{
    const char *h = strstr(url, "://");
    if (!h || strncmp(url, "udpm", 4) != 0)
        return -1;
    h += 3;
    const char *q = strchr(h, '?'), *c = strchr(h, ':');
    size_t hl = q ? (size_t)(q - h) : strlen(h);
    long port = 7667;
    const char *hend = h + hl;
    if (c && c < hend) {
        char *e;
        port = strtol(c + 1, &e, 10);
        if (e != hend || port < 1 || port > 65534)
            return -1;
        hend = c;
    }
    int n = snprintf(out, cap, "%.*s%.*s:%ld%s", (int)(h - url), url, (int)(hend - h), h,
                     port + 1, q ? q : "");
    return n > 0 && (size_t)n < cap ? 0 : -1;
}

int64_t sim_file_hash(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    uint64_t hsh = 0xcbf29ce484222325ull;
    int ch;
    while ((ch = getc(f)) != EOF)
        hsh = (hsh ^ (uint64_t)(unsigned char)ch) * 0x100000001b3ull;
    fclose(f);
    return (int64_t)hsh;
}

void world_report(const struct world *w, FILE *f, FILE *r)
{
    if (w->o.remote || w->n_lost > 0) {
        if (w->o.remote)
            fprintf(f, "\nDistributed run: %d vigil-node(s) lost (silent after %d ms), "
                       "%llu scenario event(s) aimed at a lost UAV\n",
                    w->n_lost, WORLD_NODE_WAIT_MS, (unsigned long long)w->ev_not_applied);
        else
            fprintf(f, "\nEmulated UAVs: %d emulator(s) lost (exited, or silent after %d "
                       "ms), %llu scenario event(s) aimed at a lost UAV\n",
                    w->n_lost, QB_WAIT_MS, (unsigned long long)w->ev_not_applied);
        for (int d = 0; d < w->n_dist; d++) {
            const struct disturbance *ds = &w->dist[d];
            if (!ds->lost)
                continue;
            if (ds->conv >= 0)
                fprintf(f, "  UAV %d lost at t = %.1f s: the team converged %.0f s after\n",
                        ds->uav, ds->t, ds->conv);
            else
                fprintf(f, "  UAV %d lost at t = %.1f s: the team did NOT converge after\n",
                        ds->uav, ds->t);
            fprintf(r, "lost_%d_t = %.1f\nlost_%d_conv = %.1f\n", ds->uav, ds->t, ds->uav,
                    ds->conv);
        }
        for (int i = 0; i < w->n; i++)
            if (w->u[i].boot > 0)
                fprintf(f, "  UAV %d booted %u time(s) more (rejoined)\n", w->sc->uav[i].id,
                        (unsigned)w->u[i].boot);
        if (w->node_refused)
            fprintf(f, "  %llu message(s) from nodes refused (another tick or boot, a "
                       "duplicate, or malformed)\n", (unsigned long long)w->node_refused);
        fprintf(r, "n_lost = %d\nevents_not_applied = %llu\nnode_refused = %llu\n",
                w->n_lost, (unsigned long long)w->ev_not_applied,
                (unsigned long long)w->node_refused);
    }
    if (tamper_on(&w->tamper)) {
        const struct tamper_stats *t = &w->tamper.st;
        uint64_t made = t->made[1] + t->made[2] + t->made[3];
        uint64_t acc = t->accepted[1] + t->accepted[2] + t->accepted[3];
        fprintf(f, "\nTampering (valid CRC, %s team): %llu rewritten, %llu forged, %llu "
                   "replayed; accepted %llu (%llu rewritten, %llu forged, %llu replayed), "
                   "rejected %llu (%llu tag, %llu replay, %llu other)\n",
                w->sc->radio.use_key ? "keyed" : "keyless",
                (unsigned long long)t->made[1], (unsigned long long)t->made[2],
                (unsigned long long)t->made[3], (unsigned long long)acc,
                (unsigned long long)t->accepted[1], (unsigned long long)t->accepted[2],
                (unsigned long long)t->accepted[3], (unsigned long long)(made - acc),
                (unsigned long long)t->rej_auth, (unsigned long long)t->rej_replay,
                (unsigned long long)t->rej_other);
        fprintf(r, "tamper_made = %llu\ntamper_rewritten = %llu\ntamper_forged = %llu\n"
                   "tamper_replayed = %llu\ntamper_accepted = %llu\n"
                   "tamper_accepted_rewritten = %llu\ntamper_accepted_forged = %llu\n"
                   "tamper_accepted_replayed = %llu\ntamper_rej_auth = %llu\n"
                   "tamper_rej_replay = %llu\ntamper_rej_other = %llu\n",
                (unsigned long long)made, (unsigned long long)t->made[1],
                (unsigned long long)t->made[2], (unsigned long long)t->made[3],
                (unsigned long long)acc, (unsigned long long)t->accepted[1],
                (unsigned long long)t->accepted[2], (unsigned long long)t->accepted[3],
                (unsigned long long)t->rej_auth, (unsigned long long)t->rej_replay,
                (unsigned long long)t->rej_other);
    }
    int reboots = 0;
    for (int i = 0; i < w->n; i++)
        reboots += (int)w->u[i].boot;
    fprintf(r, "reboots = %d\n", reboots);
}
