/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_step.c - the agents' step in this process (world.h, step
 * 4: agents and emulated UAVs) and the vehicles' flight (step 6).
 */
#include <math.h>
#include <string.h>

#include "world.h"
#include "qemu_bridge.h"
#include "sim_agent.h"
#include "vigil_event_t.h"

_Static_assert(QB_KIND_CLEAN == TAMPER_NONE && QB_KIND_REPLAY == TAMPER_REPLAY,
               "the bridge's kinds are the tampering medium's");

/* An emulated UAV's verdict on a frame of the tampering medium, counted as
 * in-process (world_radio.c); a replay comes here only once the bridge has
 * filled it. */
static void medium_verdict(void *user, int kind, int rc)
{
    struct world *w = user;
    if (kind == TAMPER_REPLAY)
        tamper_replayed(&w->tamper);
    tamper_result(&w->tamper, -1, kind, NULL, 0, rc);
}

int world_step_local(struct world *w)
{
    uint32_t now = (uint32_t)(world_tick_us(w, w->tick) / 1000u); /* ms, wraps at 2^32 ms like a flight clock */
    vigil_batch_t *b = &w->batch;
    b->sim_us = world_tick_us(w, w->tick);
    b->tick = w->tick;
    b->n = 0;
    /* emulated UAVs: every tick request goes out first, so that the
     * emulators run in parallel; the replies are taken in slot order */
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
        if (u->qb && world_is_live(u) &&
            qb_send_tick(u->qb, w->tick, now, &pose, u->det_id, u->det_x, u->det_y) != 0)
            world_target_lost(w, i);
    }
    struct qb_counts qc = { &w->rx_ok, &w->rx_rej, &w->rx_corrupt_ok, w->rej_code,
                            tamper_on(&w->tamper) ? medium_verdict : NULL, w, NULL, NULL };
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        struct vigil_pose pose = { u->pos[0], u->pos[1], u->pos[2] };
        /* [autopilot]: the link runs while the UAV flies, in the patrol or
         * out of it; the agent steps on the position it reports */
        int linked = w->ap && u->joined && !u->failed;
        int ev = linked ? world_ap_link(w, i, &pose) : 0;
        if (ev & WORLD_AP_LEAVE) { /* the others absorb its segment */
            u->leaving = 1;
            (void)sim_agent_cmds(u->ag, 1, 0.0f);
            world_log_event(w, VIGIL_EVENT_T_LEAVE, w->sc->uav[i].id, 0, 0, 0);
            world_add_dist(w, SIM_EV_TAKEOVER, w->sc->uav[i].id);
        }
        if ((ev & WORLD_AP_REJOIN) && world_rejoin_here(w, i) != 0)
            return -1;
        if (!world_is_live(u)) {
            if (linked)
                world_ap_send(w, i, NULL);
            continue;
        }
        uint64_t p0 = w->o.prof ? prof_now() : 0, lcm0 = w->prof.lcm;
        struct world_emit e = { w, i };
        struct sim_view v = { .s = u->s, .a = u->a, .b = u->b, .dir = u->dir,
                              .vmax = u->vmax };
        const char *what = "";
        int rc = u->qb ? qb_finish_tick(u->qb, world_emit_local, &e, &v, &qc, &what)
                       : sim_agent_step(u->ag, now, &pose, u->det_id, u->det_x, u->det_y,
                                        world_emit_local, &e, &v, &what);
        u->det_id = 0;
        if (rc == QB_LOST && u->qb) {
            world_target_lost(w, i);
            continue;
        }
        if (rc != 0)
            return w->err ? -1 : world_fail(w, what, rc);
        if (w->o.prof) { /* step and tx, less the publishes made in between */
            w->prof.core += prof_now() - p0 - (w->prof.lcm - lcm0);
            w->prof.n_core++;
        }
        world_take_view(u, &v);
        if (linked)
            world_ap_send(w, i, &v.cmd);
    }
    return world_lcm_flush(w);
}

void world_fly(struct world *w)
{
    float dt = (float)w->sc->tick_ms / 1000.0f;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (w->ap && u->joined && !u->failed) /* the autopilot model flies it */
            world_ap_fly(w, i, dt);
        if (!world_is_live(u))
            continue;
        if (u->cmd.mode != VIGIL_CMD_FLY) {
            if (u->leaving) /* it has left the mission: it lands */
                u->left = 1;
            if (u->cmd.mode == VIGIL_CMD_DONE && u->t_done < 0)
                u->t_done = world_tick_s(w, w->tick + 1);
            continue;
        }
        if (w->ap)
            continue;
        sim_fly(u->pos, &u->cmd, u->vmax, dt);
    }
    if (w->ap)
        world_ap_measure(w);
}
