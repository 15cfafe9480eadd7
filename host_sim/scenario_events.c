/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario_events.c - the [event] blocks of a scenario: each one
 * complete, then every UAV's timeline of joins, failures and departures. */
#include "scenario_int.h"

#include <math.h>

int scn_check_events(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    for (int i = 0; i < sc->n_ev; i++) {
        struct sim_event *e = &sc->ev[i];
        c->line = e->line;
        c->sec = SEC_EVENT;
        if (e->kind == 0) {
            c->key = "kind";
            return scn_fail(c, "missing");
        }
        if (e->at >= sc->duration) {
            c->key = "at";
            return scn_fail(c, "%g s is not before the end of the run (%g s)", e->at,
                            sc->duration);
        }
        if (e->kind == SIM_EV_INTRUDER) {
            if (e->intruder == 0) {
                c->key = "id";
                return scn_fail(c, "missing intruder id");
            }
            const struct sim_rect *a = &sc->area;
            if (!(e->x >= a->x0 && e->x <= a->x1 && e->y >= a->y0 && e->y <= a->y1)) {
                c->key = "pos"; /* no UAV could ever see it */
                return scn_fail(c, "(%g, %g) is outside the area [%g, %g] x [%g, %g]",
                                (double)e->x, (double)e->y, (double)a->x0, (double)a->x1,
                                (double)a->y0, (double)a->y1);
            }
        } else {
            c->key = "uav";
            if (e->uav == 0)
                return scn_fail(c, "missing");
            if (sim_scenario_slot(sc, e->uav) < 0)
                return scn_fail(c, "no UAV with id %d", e->uav);
        }
        if (e->kind == SIM_EV_SPEED && e->speed <= 0.0f) {
            c->key = "speed";
            return scn_fail(c, "missing");
        }
        if (e->kind == SIM_EV_TAKEOVER || e->kind == SIM_EV_AP_REBOOT) {
            c->key = "kind";
            if (sc->ap.kind == SIM_AP_NONE)
                return scn_fail(c, "%s needs an [autopilot] section",
                                e->kind == SIM_EV_TAKEOVER ? "takeover" : "autopilot_reboot");
            c->key = "for";
            if (!(e->dur > 0.0))
                return scn_fail(c, "missing");
        } else if (e->dur > 0.0) {
            c->key = "for";
            return scn_fail(c, "only for takeover and autopilot_reboot");
        }
    }
    return 0;
}

/* The timeline replays every UAV's events in the order the world applies
 * them (tick, then file order; the [uav] join key first in its tick). */
enum { TL_ABSENT, TL_LIVE, TL_FAILED, TL_LEFT };

static int32_t ev_tick(const struct sim_scenario *sc, double at)
{
    return (int32_t)llround(at * 1000.0 / sc->tick_ms);
}

int scn_check_timeline(struct pctx *c)
{
    struct sim_scenario *sc = c->sc;
    int ord[SIM_MAX_EVENTS], n = 0;
    for (int i = 0; i < sc->n_ev; i++) {
        if (sc->ev[i].kind == SIM_EV_INTRUDER)
            continue;
        int32_t t = ev_tick(sc, sc->ev[i].at);
        int k = n++;
        while (k > 0 && ev_tick(sc, sc->ev[ord[k - 1]].at) > t) {
            ord[k] = ord[k - 1];
            k--;
        }
        ord[k] = i;
    }
    for (int i = 0; i < sc->n_uav; i++) {
        struct sim_uav *u = &sc->uav[i];
        u->absent0 = u->join > 0.0;
        if (u->absent0)
            continue;
        for (int k = 0; k < n; k++)
            if (sc->ev[ord[k]].uav == u->id) {
                u->absent0 = sc->ev[ord[k]].kind == SIM_EV_JOIN;
                break;
            }
    }
    for (int i = 0; i < sc->n_uav; i++) { /* [uav] join: the UAV's first */
        const struct sim_uav *u = &sc->uav[i];
        for (int k = 0; k < n && u->join > 0.0; k++) {
            const struct sim_event *e = &sc->ev[ord[k]];
            if (e->uav == u->id && e->kind == SIM_EV_JOIN &&
                ev_tick(sc, e->at) < ev_tick(sc, u->join)) {
                c->line = e->line;
                c->sec = SEC_EVENT;
                c->key = "kind";
                return scn_fail(c, "join of UAV %d at %g s: before its first join (join = %g "
                                "at line %d)", u->id, e->at, u->join, u->line);
            }
        }
    }
    static const char *const kname[] = { "", "join", "fail", "leave", "speed", "",
                                         "takeover", "autopilot_reboot" };
    for (int k = 0; k < n; k++) {
        const struct sim_event *e = &sc->ev[ord[k]];
        const struct sim_uav *u = &sc->uav[sim_scenario_slot(sc, e->uav)];
        /* the UAV's state just before e: replay its earlier events */
        int st = u->absent0 ? TL_ABSENT : TL_LIVE, prev = u->line;
        int uj = u->join > 0.0 ? 1 : 0; /* [uav] join still pending */
        for (int j = 0; j <= k; j++) {
            const struct sim_event *p = &sc->ev[ord[j]];
            if (uj && ev_tick(sc, u->join) <= ev_tick(sc, p->at)) {
                uj = 0;
                st = TL_LIVE;
                prev = u->line;
            }
            if (j == k)
                break;
            if (p->uav != u->id)
                continue;
            if (p->kind == SIM_EV_SPEED || p->kind == SIM_EV_TAKEOVER ||
                p->kind == SIM_EV_AP_REBOOT) /* the world brings it back */
                continue;
            st = p->kind == SIM_EV_JOIN ? TL_LIVE : p->kind == SIM_EV_FAIL ? TL_FAILED
                                                                            : TL_LEFT;
            prev = p->line;
        }
        c->line = e->line;
        c->sec = SEC_EVENT;
        c->key = "kind";
        if (e->kind == SIM_EV_JOIN && st == TL_LIVE)
            return scn_fail(c, "join of UAV %d at %g s: it is already flying (since line %d)",
                            e->uav, e->at, prev);
        if (e->kind != SIM_EV_JOIN && st != TL_LIVE)
            return scn_fail(c, "%s of UAV %d at %g s: it is not flying (%s, line %d)",
                            kname[e->kind], e->uav, e->at,
                            st == TL_ABSENT ? "it has not joined yet"
                            : st == TL_FAILED ? "it failed" : "it left",
                            prev);
    }
    return 0;
}
