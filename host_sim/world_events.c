/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_events.c - what happens to the team (world.h, steps 1
 * and 3): scenario events, joins and reboots, emulated UAVs lost, the
 * disturbances they make, and intruder detections.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "world.h"
#include "qemu_bridge.h"
#include "sim_agent.h"
#include "vigil_event_t.h"

void world_add_dist(struct world *w, int kind, int uav)
{
    double t = world_tick_s(w, w->tick);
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


/* Join, or rejoin after a failure or a departure: a reboot with lost
 * state and the boot count + 1. */
static int uav_join_at(struct world *w, int i, int here)
{
    struct wuav *u = &w->u[i];
    int rejoin = u->joined;
    if (rejoin) {
        u->rx_ok_base += u->rx_ok; /* the agent's counters restart at 0 */
        u->rx_rej_base += u->rx_rej;
        u->rx_ok = u->rx_rej = 0;
        u->boot++;
        u->failed = u->left = u->leaving = u->lost = u->emu_lost = 0;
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
    if (!here) {
        sim_start_pose(w->sc, i, &w->path, u->pos);
        world_ap_place(w, i);
    }
    if (u->qb) {
        u->joined = 1;
        u->prev_s = -1.0f;
        int rc = qb_boot(u->qb, w->sc, i, &w->path, u->boot);
        if (rc == QB_LOST)
            world_target_lost(w, i);
        else if (rc != 0)
            return world_fail(w, qb_error(u->qb)[0] ? qb_error(u->qb) : "qb_boot", rc);
        return 0;
    }
    if (!w->o.remote) {
        int rc = here ? sim_agent_boot_here(u->ag, w->sc, i, &w->path, &u->key, u->boot)
                      : sim_agent_boot(u->ag, w->sc, i, &w->path, &u->key, u->boot);
        if (rc != 0)
            return world_fail(w, "vigil_agent_init", rc);
    }
    u->joined = 1;
    u->prev_s = -1.0f;
    return 0;
}

static int uav_join(struct world *w, int i)
{
    return uav_join_at(w, i, 0);
}

int world_rejoin_here(struct world *w, int i)
{
    if (uav_join_at(w, i, 1) != 0)
        return -1;
    world_log_event(w, VIGIL_EVENT_T_JOIN, w->sc->uav[i].id, 0, 0, 0);
    world_add_dist(w, SIM_EV_JOIN, w->sc->uav[i].id);
    return 0;
}

static int ev_fail(struct world *w, const struct sim_event *ev, const char *why)
{
    char msg[400];
    snprintf(msg, sizeof msg, "%s:%d: [event] at %g s: UAV %d %s", w->sc->file, ev->line,
             ev->at, ev->uav, why);
    return world_fail(w, msg, 0);
}

int world_apply_events(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    if (w->tick == 0)
        for (int i = 0; i < w->n; i++)
            if (!sc->uav[i].absent0 && uav_join(w, i) != 0)
                return -1;
    for (int i = 0; i < w->n; i++) {
        /* distributed: a node started again (at a window's first tick);
         * or an emulator */
        if ((w->u[i].rejoin && !world_in_window(w)) ||
            (w->u[i].qb && w->u[i].lost && qb_restart_due(w->u[i].qb, w->tick)) ||
            (w->u[i].emu_lost && w->o.target &&
             qb_fault_due(w->o.target, sc->uav[i].id, w->tick, QB_FAULT_RESTART))) {
            if (uav_join(w, i) != 0)
                return -1;
            world_log_event(w, VIGIL_EVENT_T_JOIN, sc->uav[i].id, 0, 0, 0);
            world_add_dist(w, SIM_EV_JOIN, sc->uav[i].id);
            continue;
        }
        /* the [uav] join time: only for a UAV not yet joined (no llround
         * per UAV per tick otherwise) */
        if (!(sc->uav[i].join > 0.0) || w->u[i].joined)
            continue;
        if ((int32_t)llround(sc->uav[i].join * 1000.0 / sc->tick_ms) == w->tick) {
            if (uav_join(w, i) != 0)
                return -1;
            world_log_event(w, VIGIL_EVENT_T_JOIN, sc->uav[i].id, 0, 0, 0);
            world_add_dist(w, SIM_EV_JOIN, sc->uav[i].id);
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
        if (ev->kind == SIM_EV_TAKEOVER || ev->kind == SIM_EV_AP_REBOOT) {
            /* the autopilot's: it flies on, out of the patrol or not */
            if (!u->joined || u->failed)
                return ev_fail(w, ev, "is not flying");
            world_ap_takeover(w, slot, ev->dur, ev->kind == SIM_EV_AP_REBOOT);
            continue;
        }
        if (u && ev->kind != SIM_EV_JOIN && !world_is_live(u)) {
            if (u->lost) {
                /* void: a node or emulator started again is a new boot
                 * of that UAV, as a join after a failure */
                w->ev_not_applied++;
                continue;
            }
            if (ev->kind == SIM_EV_FAIL && world_ap_out(w, slot)) {
                /* out of the patrol, its autopilot in control: it fails there */
                u->failed = 1;
                world_log_event(w, VIGIL_EVENT_T_FAIL, ev->uav, 0, 0, 0);
                world_add_dist(w, SIM_EV_FAIL, ev->uav);
                continue;
            }
            return ev_fail(w, ev, world_ap_out(w, slot) ? "is out of the patrol, its autopilot "
                           "in control (only a fail applies then)" : "is not flying");
        }
        switch (ev->kind) {
        case SIM_EV_JOIN: /* a UAV still landing after its leave reboots too */
            if (world_is_live(u) && !u->leaving)
                return ev_fail(w, ev, "is already flying");
            if (uav_join(w, slot) != 0)
                return -1;
            world_log_event(w, VIGIL_EVENT_T_JOIN, ev->uav, 0, 0, 0);
            world_add_dist(w, SIM_EV_JOIN, ev->uav);
            break;
        case SIM_EV_FAIL:
            u->failed = 1;
            world_log_event(w, VIGIL_EVENT_T_FAIL, ev->uav, 0, 0, 0);
            world_add_dist(w, SIM_EV_FAIL, ev->uav);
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
            world_log_event(w, VIGIL_EVENT_T_LEAVE, ev->uav, 0, 0, 0);
            world_add_dist(w, SIM_EV_LEAVE, ev->uav);
            break;
        case SIM_EV_SPEED:
            if (w->o.remote) {
                u->set_speed = ev->speed;
            } else if (u->qb) {
                qb_cmds(u->qb, 0, ev->speed);
            } else {
                int rc = sim_agent_cmds(u->ag, 0, ev->speed);
                if (rc != 0)
                    return world_fail(w, "vigil_agent_set_speed", rc);
            }
            u->vmax = ev->speed;
            world_log_event(w, VIGIL_EVENT_T_SPEED, ev->uav, 0, ev->speed, 0);
            world_add_dist(w, SIM_EV_SPEED, ev->uav);
            break;
        case SIM_EV_INTRUDER:
            for (int k = 0; k < w->n_in; k++)
                if (w->in[k].id == ev->intruder && !w->in[k].active) {
                    w->in[k].active = 1;
                    world_log_event(w, VIGIL_EVENT_T_INTRUDER, 0, ev->intruder, ev->x, ev->y);
                }
            break;
        default:
            break;
        }
    }
    return 0;
}

int world_detect(struct world *w)
{
    if (w->n_in == 0) /* no intruder in the scenario: skip the footprints */
        return 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!world_is_live(u))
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
                in->t_detect = world_tick_s(w, w->tick);
                in->by = w->sc->uav[i].id;
                double sumv = 0;
                int nl = 0;
                for (int j = 0; j < w->n; j++)
                    if (world_is_live(&w->u[j])) {
                        sumv += w->u[j].vmax;
                        nl++;
                    }
                in->bound = nl * w->L / sumv;
            }
            world_log_event(w, VIGIL_EVENT_T_DETECT, w->sc->uav[i].id, in->id, in->x, in->y);
            u->det_id = (int16_t)in->id; /* handed to the agent with its step */
            u->det_x = in->x;
            u->det_y = in->y;
            break; /* one detection per UAV per tick */
        }
    }
    return 0;
}

/* An emulated UAV whose emulator died or went silent: its UAV fails
 * silently now, as a lost node does. */
void world_mark_lost(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    u->failed = 1;
    u->lost = 1;
    u->t_lost = world_tick_s(w, w->tick);
    w->n_lost++;
    world_log_event(w, VIGIL_EVENT_T_FAIL, w->sc->uav[i].id, 0, 0, 0);
    world_add_dist(w, SIM_EV_FAIL, w->sc->uav[i].id);
    w->dist[w->n_dist - 1].lost = 1;
}

void world_target_lost(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    if (u->lost)
        return;
    world_mark_lost(w, i);
    fprintf(stderr, "vigil-sim: t = %.1f s: emulated UAV %d: %s: UAV %d lost (silent "
            "failure)\n", u->t_lost, w->sc->uav[i].id, qb_error(u->qb), w->sc->uav[i].id);
}
