/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_log.c - the run's LCM event log (vigil*.lcmlog): scenario
 * events, frames sent and poses, with simulated timestamps, the same bytes
 * in both modes.
 */
#include <stdio.h>
#include <string.h>

#include "world.h"
#include "vigil_event_t.h"
#include "vigil_frame_t.h"
#include "vigil_pose_t.h"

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

/* events.csv names of VIGIL_EVENT_T_* 1..6 */
static const char *const ev_name[7] = { "?", "join", "fail", "leave", "speed", "intruder",
                                        "detect" };

void world_log_event(struct world *w, int kind, int uav, int eid, float x, float y)
{
    if (kind >= 1 && kind <= 6) {
        w->n_events[kind]++;
        if (w->f_events) {
            int sp = kind == VIGIL_EVENT_T_SPEED;
            fprintf(w->f_events, "%.1f;%s;%d;%d;%.3f;%.3f;%.3f\n", world_tick_s(w, w->tick),
                    ev_name[kind], uav, eid, sp ? 0.0 : (double)x, sp ? 0.0 : (double)y,
                    sp ? (double)x : 0.0);
        }
    }
    vigil_event_t m = { .sim_us = world_tick_us(w, w->tick), .tick = w->tick,
                        .kind = (int8_t)kind, .uav = uav, .event_id = eid,
                        .x = x, .y = y };
    uint8_t buf[256];
    int n = vigil_event_t_encode(buf, 0, sizeof buf, &m);
    if (n > 0)
        log_msg(w, "VIGIL_EVENT", m.sim_us, buf, n);
}

/* The frames a UAV sent this tick, one frame_t each, into the log: the same
 * bytes in both modes, in slot order. */
void world_log_tx(struct world *w)
{
    if (!w->log)
        return;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        for (int k = 0; k < u->nstx; k++) {
            vigil_frame_t *f = &w->logf;
            memset(f, 0, sizeof *f);
            f->sim_us = world_tick_us(w, w->tick);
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

void world_log_pose(struct world *w, int i)
{
    struct wuav *u = &w->u[i];
    vigil_pose_t p = { .sim_us = world_tick_us(w, w->tick + 1), .tick = w->tick + 1,
                       .id = w->sc->uav[i].id, .alive = (int8_t)world_is_live(u),
                       .x = u->pos[0], .y = u->pos[1], .z = u->pos[2],
                       .s = u->s, .a = u->a, .b = u->b, .vmax = u->vmax,
                       .dir = u->dir, .known = u->known };
    uint8_t buf[128];
    int len = vigil_pose_t_encode(buf, 0, sizeof buf, &p);
    if (len > 0)
        log_msg(w, "VIGIL_POSE", p.sim_us, buf, len);
}
