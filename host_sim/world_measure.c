/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_measure.c - what a run measures as it goes (world.h, step
 * 6): footprints and area idleness, grid arrivals, path and node idleness
 * (idleness*.csv), intruder knowledge, the sampled time series, stuck
 * UAVs, tracks*.csv; and after the run the convergence times.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "world.h"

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
        if (h >= 0 && w->psim.on)
            psim_interval(w, i, nd, h, t);
    }
}

/* Per tick: footprints, grid arrivals, path visits, intruder knowledge. */
static void measure_visits(struct world *w, double t)
{
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!world_is_live(u) || !u->has_view)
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
    if (w->psim.on && !w->grid)
        psim_tick(w, t);
    for (int k = 0; k < w->n_in; k++) {
        struct intruder *in = &w->in[k];
        if (in->t_detect < 0 || in->t_all >= 0)
            continue;
        int all = 1, nl = 0;
        for (int i = 0; i < w->n; i++)
            if (world_is_live(&w->u[i])) {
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
    area_idle_sample(&w->area, t, &sm.hmax, &sm.hmean, &sm.hstd);
    sm.phmax = path_idle_max(&w->pidle, t);
    int n = 0;
    for (int i = 0; i < w->n; i++) {
        struct wuav *u = &w->u[i];
        if (!world_is_live(u) || !u->has_view || u->leaving || respond_away(&w->resp, i))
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
    if (w->grid || !world_is_live(u) || !u->has_view || u->leaving)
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
                w->sc->uav[i].id, world_is_live(u), u->pos[0], u->pos[1], u->pos[2],
                u->s, u->a, u->b, u->dir, u->known);
    if (w->log)
        world_log_pose(w, i);
}

void world_measure(struct world *w)
{
    double t = world_tick_s(w, w->tick + 1);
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

void world_finish(struct world *w)
{
    psim_finish(w);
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

void world_idle_window(const struct world *w, struct area_window *out)
{
    area_idle_window(&w->area, out);
}

double world_warmup(const struct world *w)
{
    return w->warmup;
}
