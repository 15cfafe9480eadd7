/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_radio.c - the radio medium between the agents (world.h,
 * steps 2 and 5): its configuration from the scenario, the deliveries of a
 * tick to the agents (through the tampering medium, or to the nodes and
 * emulators), and the tick's frames gated on the send-time positions.
 */
#include <stdio.h>
#include <string.h>

#include "world.h"
#include "qemu_bridge.h"

int world_radio_open(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    const struct world_opts *o = &w->o;
    struct radio_cfg rc = {
        .rcomm = sc->radio.rcomm, .loss = sc->radio.loss, .dup = sc->radio.dup,
        .reorder = sc->radio.reorder, .corrupt = sc->radio.corrupt,
        .reorder_max = sc->radio.reorder_max, .delay = sc->radio.delay,
        .enabled = o->coop,
    };
    /* the radio models (radio.h): the scenario's [radio] model keys and
     * its buildings */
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
    w->ids = calloc((size_t)w->n, sizeof *w->ids);
    if (!w->ids)
        return -1;
    for (int i = 0; i < w->n; i++)
        w->ids[i] = sc->uav[i].id;
    /* the intruders a forger hears of once they appear */
    w->tev = calloc((size_t)(sc->n_ev > 0 ? sc->n_ev : 1), sizeof *w->tev);
    if (!w->tev)
        return -1;
    int n_tev = 0;
    for (int k = 0; k < sc->n_ev; k++) {
        const struct sim_event *e = &sc->ev[k];
        if (e->kind != SIM_EV_INTRUDER)
            continue;
        w->tev[n_tev].id = (uint16_t)e->intruder;
        w->tev[n_tev].t_ms = (uint64_t)(e->at * 1000.0 + 0.5);
        w->tev[n_tev].x = e->x;
        w->tev[n_tev].y = e->y;
        n_tev++;
    }
    struct tamper_cfg tc = {
        .tamper = o->coop ? sc->radio.tamper : 0.0f, .forge = o->coop ? sc->radio.forge : 0.0f,
        .replay = o->coop ? sc->radio.replay : 0.0f, .L = w->L,
        .x0 = sc->area.x0, .y0 = sc->area.y0, .x1 = sc->area.x1, .y1 = sc->area.y1,
        .forge_max = (uint64_t)sc->radio.forge_max,
        .forge_from_ms = (uint64_t)((double)sc->radio.forge_from * 1000.0 + 0.5),
        .ids = w->ids, .n = w->n, .ev = w->tev, .n_ev = n_tev,
    };
    return tamper_init(&w->tamper, &tc, sc->seed ^ 0x5441u) != 0 ? -1 : 0;
}

/* The tampering medium's verdicts, and what it injects after a delivery
 * (counted with the radio's rejections too: the agent saw them). */
static void inject(struct world *w, int dst, const uint8_t *p, size_t len, int kind,
                   int rc, uint32_t now)
{
    tamper_result(&w->tamper, dst, kind, p, len, rc);
    const uint8_t *x;
    size_t n = tamper_inject(&w->tamper, dst, world_tick_us(w, w->tick) / 1000u, &x, &kind);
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

/* A delivery to a node's UAV or an emulated one (kind: the medium's). */
static int remote_rx(struct world *w, int src, int dst, const uint8_t *p, size_t len, int kind,
                     int flipped)
{
    if (w->o.remote)
        return world_lcm_send_rx(w, src, dst, p, len, kind, flipped);
    if (qb_rx(w->u[dst].qb, p, (int)len, flipped, kind) != 0)
        return world_fail(w, qb_error(w->u[dst].qb), 0);
    return 0;
}

int world_deliver(struct world *w)
{
    const struct radio_delivery *d;
    size_t nd = radio_due(&w->radio, w->tick, &d);
    uint32_t now = (uint32_t)(world_tick_us(w, w->tick) / 1000u); /* ms, wraps at 2^32 ms like a flight clock */
    for (size_t i = 0; i < nd; i++) {
        struct wuav *u = &w->u[d[i].dst];
        size_t len;
        int src;
        const uint8_t *p = radio_payload(&w->radio, &d[i], &len, &src);
        if (!world_is_live(u)) {
            w->rx_dead++;
            continue;
        }
        int kind = TAMPER_NONE;
        if (w->o.remote || u->qb) {
            /* the medium's draws as below; the node or the bridge delivers,
             * fills the replays from its UAV's last clean accepted frame,
             * and its verdicts come back after the tick's deliveries */
            if (w->tamper.cfg.tamper > 0.0f)
                p = tamper_rewrite(&w->tamper, p, len, &len, &kind);
            if (remote_rx(w, src, d[i].dst, p, len, kind, d[i].nflip != 0) != 0)
                return -1;
            if (d[i].nflip)
                w->rx_corrupt++;
            const uint8_t *x = NULL;
            size_t n = tamper_on(&w->tamper)
                           ? tamper_inject_req(&w->tamper, d[i].dst,
                                               world_tick_us(w, w->tick) / 1000u, &x, &kind)
                           : 0;
            if ((n || kind == TAMPER_REPLAY) &&
                remote_rx(w, src, d[i].dst, x, n, kind, 0) != 0)
                return -1;
            continue;
        }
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

int world_radio_gate(struct world *w)
{
    for (int i = 0; i < w->n; i++) {
        w->pos[i][0] = w->u[i].pos[0];
        w->pos[i][1] = w->u[i].pos[1];
        w->pos[i][2] = w->u[i].pos[2];
        w->live[i] = (uint8_t)world_is_live(&w->u[i]);
    }
    if (radio_index(&w->radio, (const float(*)[3])w->pos, w->live, w->n) != 0)
        return world_fail(w, "radio index: a position is not finite, or out of memory", 0);
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        for (int k = 0; k < u->nstx; k++)
            if (radio_send(&w->radio, w->tick, i, &u->stx[k][1], u->stx[k][0]) < 0)
                return world_fail(w, "radio: out of memory for deliveries", 0);
        u->nstx = 0;
    }
    /* airtime (radio.h, stage 5) places the tick's frames, then delivers */
    if (radio_flush(&w->radio, w->tick) != 0)
        return world_fail(w, "radio: out of memory for deliveries", 0);
    return 0;
}


void radio_identities(const struct radio_stats *s, FILE *f, FILE *r)
{
#define U(x) ((unsigned long long)(x))
    fprintf(f, "\nRadio frames: %llu sent = %llu heard by at least one receiver + %llu heard "
               "by none\n", U(s->sent), U(s->heard), U(s->unheard));
    fprintf(f, "Radio pairs (frame, receiver in range): %llu = %llu delivered + %llu corrupted "
               "+ %llu occluded + %llu below the floor + %llu dropped by the loss draw (%llu "
               "PER, %llu burst, %llu independent) + %llu collided (%llu overlap, %llu "
               "half-duplex) + %llu not sent + %llu refused; apart: %llu duplicates, %llu "
               "reordered copies\n",
            U(s->rx_pairs), U(s->rx_intact), U(s->rx_corrupt), U(s->occluded), U(s->floor),
            U(s->pl_drop + s->burst_lost + s->lost), U(s->pl_drop), U(s->burst_lost),
            U(s->lost), U(s->collided + s->halfduplex), U(s->collided), U(s->halfduplex),
            U(s->unsent), U(s->refused), U(s->duplicated), U(s->reordered));
    fprintf(r, "frames_sent = %llu\nframes_heard = %llu\nframes_unheard = %llu\n"
               "pairs = %llu\npairs_delivered = %llu\npairs_corrupted = %llu\n"
               "pairs_occluded = %llu\npairs_below_floor = %llu\npairs_per_dropped = %llu\n"
               "pairs_burst_lost = %llu\npairs_lost = %llu\npairs_collided = %llu\n"
               "pairs_halfduplex = %llu\npairs_unsent = %llu\npairs_refused = %llu\n"
               "copies_duplicated = %llu\ncopies_dup_refused = %llu\ncopies_reordered = %llu\n"
               "frames_delivered = %llu\nframes_corrupted = %llu\n",
            U(s->sent), U(s->heard), U(s->unheard), U(s->rx_pairs), U(s->rx_intact),
            U(s->rx_corrupt), U(s->occluded), U(s->floor), U(s->pl_drop), U(s->burst_lost),
            U(s->lost), U(s->collided), U(s->halfduplex), U(s->unsent), U(s->refused),
            U(s->duplicated), U(s->dup_refused), U(s->reordered), U(s->delivered),
            U(s->corrupted));
#undef U
}
