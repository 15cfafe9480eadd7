/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_window.c - how many ticks one clock of the distributed
 * mode may grant (a window, docs/design/distributed.md "Windows"): the
 * bound that no frame from another shard (or, unless the radio is a pure
 * range gate, from any UAV) and no scheduled event can reach a UAV after
 * the window's first tick. Detections inside a window are the node's
 * (vigil_node.c detect_local, the same test as world_detect).
 */
#include <math.h>
#include <stdlib.h>

#include "world.h"
#include "qemu_bridge.h"
#include "sim_agent.h"

/* Relative slack on the speeds (the DONE plausibility check's, control.c)
 * and metres on the ranges: float rounding of the flight and the radio's
 * range test stay inside them. */
#define WIN_V_SLACK 1e-3
#define WIN_D_SLACK 1e-3

/* The entries (UAV-ticks) one DONE is sure to hold within CTL_MSG_MAX:
 * every entry at CTL_MAX_TX frames of 255 bytes and every intruder's life
 * word (vigil-node --sizes prints the same). */
static int done_entries_max(void)
{
    vigil_done_t d = { 0 };
    int d0 = vigil_done_t_encoded_size(&d);
    d.n = 1;
    int du = vigil_done_t_encoded_size(&d) - d0;
    d.n = 0;
    d.nframe = 1;
    int df = vigil_done_t_encoded_size(&d) - d0;
    int worst = du + CTL_MAX_TX * (df + 255) + SIM_MAX_INTRUDERS * 4;
    return (CTL_MSG_MAX - d0) / worst;
}

/* The highest speed UAV slot i can fly in the window, m/s. */
static double vcap(const struct world *w, int i)
{
    const struct wuav *u = &w->u[i];
    double v = u->vmax_cap > u->vmax ? u->vmax_cap : u->vmax;
    return v * (1.0 + WIN_V_SLACK) + 1e-6;
}

static int32_t min32(int32_t a, int64_t b)
{
    return b < a ? (int32_t)(b < 1 ? 1 : b) : a;
}

int32_t world_window_len(const struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    int32_t t = w->tick, k = CTL_WIN_MAX;
    if (w->o.no_windows)
        return 1;
    k = min32(k, (int64_t)w->nticks - t);
    /* the DONE of the largest shard holds k entries per UAV */
    int m = 1;
    for (int s = 0; s < w->n_sh; s++)
        m = w->sh[s].n_slot > m ? w->sh[s].n_slot : m;
    k = min32(k, done_entries_max() / m);
    /* scheduled events and joins apply at a window's first tick */
    for (int e = 0; e < sc->n_ev && k > 1; e++) {
        int64_t te = llround(sc->ev[e].at * 1000.0 / sc->tick_ms);
        if (!w->ev_done[e] && te > t)
            k = min32(k, te - t);
    }
    /* --distributed --target: an emulator's restart (--target-fault) too */
    if (w->o.target && k > 1)
        k = min32(k, (int64_t)qb_fault_next(w->o.target, QB_FAULT_RESTART, t) - t);
    for (int i = 0; i < w->n && k > 1; i++) {
        const struct wuav *u = &w->u[i];
        if (world_is_live(u) && u->leaving)
            return 1; /* it lands (leaves the team) at a tick of its own choosing */
        if (sc->uav[i].join > 0.0 && !u->joined) {
            int64_t tj = llround(sc->uav[i].join * 1000.0 / sc->tick_ms);
            if (tj > t)
                k = min32(k, tj - t);
        }
    }
    /* frames already in the air */
    int32_t due = k > 1 ? radio_next_due(&w->radio, t + 1, t + k - 1) : -1;
    if (due > 0)
        k = min32(k, due - t);
    /* frames sent in the window: a frame sent at t + a reaches j from i
     * only if |p_i - p_j| <= range then, and arrives at t + a + 1 + delay;
     * they close in at most (v_i + v_j) dt a tick */
    double dt = sc->tick_ms / 1000.0, range = w->radio.range + WIN_D_SLACK;
    int delay = sc->radio.delay > 0 ? sc->radio.delay : 0;
    /* a pure range gate: the frames between two UAVs of one shard are its
     * node's to deliver (sim_radio_gate_only), they do not bound it */
    int local = sim_radio_gate_only(sc);
    for (int i = 0; i < w->n && k > 1; i++) {
        const struct wuav *ui = &w->u[i];
        if (!world_is_live(ui))
            continue;
        double vi = vcap(w, i);
        for (int j = i + 1; j < w->n && k > 1; j++) {
            const struct wuav *uj = &w->u[j];
            if (!world_is_live(uj) || (local && ui->shard >= 0 && ui->shard == uj->shard))
                continue;
            double dx = (double)ui->pos[0] - uj->pos[0], dy = (double)ui->pos[1] - uj->pos[1],
                   dz = (double)ui->pos[2] - uj->pos[2];
            double d = sqrt(dx * dx + dy * dy + dz * dz), c = (vi + vcap(w, j)) * dt;
            double a = d <= range ? 0.0 : ceil((d - range) / c);
            if (a < (double)CTL_WIN_MAX)
                k = min32(k, (int64_t)a + 1 + delay + w->win_extra);
        }
    }
    return k;
}
