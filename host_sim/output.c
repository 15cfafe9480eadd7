/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/output.c - summary, results and CSV files; see output.h. */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "outfile.h"
#include "vigil/err.h"

/* world.rej_code[] is indexed by the negated vigil_err of a rejection. */
#define REJ(w, e) ((w)->rej_code[-(e)])

/* Every file written here is opened by open_in() and closed by close_in():
 * a file that cannot be created, or whose writes failed (a full disk shows
 * at the flush), is named on stderr and the run fails (rc = -1). */
static FILE *open_in(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (!f)
        fprintf(stderr, "vigil-sim: cannot create %s: %s\n", p, strerror(errno));
    return f;
}

static void close_in(FILE *f, const char *dir, const char *name, int *rc)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    if (sim_close_file(f, p) != 0) /* names p on stderr */
        *rc = -1;
}

static const char *kind_name(int k)
{
    switch (k) {
    case 0: return "start";
    case SIM_EV_JOIN: return "join";
    case SIM_EV_FAIL: return "silent failure";
    case SIM_EV_LEAVE: return "announced leave";
    case SIM_EV_SPEED: return "speed change";
    case SIM_EV_TAKEOVER: return "leave, its autopilot in control";
    case SIM_EV_AP_REBOOT: return "autopilot reboot";
    default: return "?";
    }
}

static int count_live(const struct world *w)
{
    int n = 0;
    for (int i = 0; i < w->n; i++)
        n += w->u[i].joined && !w->u[i].failed && !w->u[i].left;
    return n;
}

/* Grid search: l_i in edges per UAV (Tables I and II of seed 001), with
 * and without the trip home; cover time; all home. */
static void grid_summary(const struct world *c, FILE *f, FILE *r)
{
    const struct sim_grid *g = &c->sc->grid;
    fprintf(f, "\nGrid search: %d x %d cells of %.2f m, %d free, algorithm %s, D = %d, start "
               "(%d, %d)\n", g->w, g->h, (double)g->cell, c->area.nfree, g->algorithm, g->d,
            g->start_x, g->start_y);
    double lmax = 0, lsum = 0, lsq = 0, tmax = 0, tsum = 0, tsq = 0, done = 0;
    int n = 0, all_done = 1;
    for (int i = 0; i < c->n; i++) {
        const struct wuav *u = &c->u[i];
        if (!u->joined)
            continue;
        double l = u->moves, lt = (double)u->moves + u->home_moves;
        fprintf(f, "  UAV %d: l_i = %u edges searching, %u home (total %u); ", c->sc->uav[i].id,
                u->moves, u->home_moves, u->moves + u->home_moves);
        if (u->t_done >= 0)
            fprintf(f, "done at %.1f s\n", u->t_done);
        else
            fprintf(f, "%s\n", u->failed ? "failed" : "NOT done");
        if (u->failed)
            continue;
        all_done &= u->t_done >= 0;
        if (u->t_done > done)
            done = u->t_done;
        n++;
        lmax = l > lmax ? l : lmax;
        lsum += l;
        lsq += l * l;
        tmax = lt > tmax ? lt : tmax;
        tsum += lt;
        tsq += lt * lt;
    }
    double lstd = n ? sqrt(fmax(0.0, lsq / n - (lsum / n) * (lsum / n))) : 0;
    double tstd = n ? sqrt(fmax(0.0, tsq / n - (tsum / n) * (tsum / n))) : 0;
    fprintf(f, "  l_i without the trip home: max %.0f, sum %.0f, std %.2f\n", lmax, lsum, lstd);
    fprintf(f, "  l_i with the trip home:    max %.0f, sum %.0f, std %.2f\n", tmax, tsum, tstd);
    if (c->t_cover >= 0)
        fprintf(f, "  cover time (every free cell reached %d times): %.1f s\n", g->d, c->t_cover);
    else
        fprintf(f, "  cover time: NOT covered %d times\n", g->d);
    fprintf(f, "  all UAVs home and done: %s", all_done ? "yes" : "NO");
    if (all_done)
        fprintf(f, ", at %.1f s", done);
    fprintf(f, "\n");
    fprintf(r, "grid_lmax = %.0f\ngrid_lsum = %.0f\ngrid_lstd = %.4f\ngrid_tmax = %.0f\n"
               "grid_tsum = %.0f\ngrid_tstd = %.4f\n", lmax, lsum, lstd, tmax, tsum, tstd);
    if (c->t_cover >= 0) /* not covered, not all done: the keys are left out */
        fprintf(r, "grid_cover = %.1f\n", c->t_cover);
    if (all_done)
        fprintf(r, "grid_done = %.1f\n", done);
    fprintf(r, "grid_free = %d\ngrid_all_done = %d\n", c->area.nfree, all_done);
}

/* patrolling_sim's metric set over the path nodes (metrics.h), one line
 * group in the summary and keys prefixed `pre` in results.txt. */
static void node_summary(const struct world *w, const char *who, const char *pre, FILE *f,
                         FILE *r)
{
    struct node_stats st;
    double *ws = malloc((size_t)w->nodes.n * sizeof *ws);
    if (!ws)
        return;
    node_idle_stats(&w->nodes, &st, ws);
    free(ws);
    /* statistics of no interval do not exist: said in words, and their
     * keys left out of results.txt (docs/outputs.md) */
    if (st.intervals)
        fprintf(f, "  %-16s global over %llu intervals: min %.1f s, avg %.1f s, std %.1f s, "
                   "max %.1f s\n", who, (unsigned long long)st.intervals, st.gmin, st.gavg,
                st.gstd, st.gmax);
    else
        fprintf(f, "  %-16s global: no interval (no node was visited twice)\n", who);
    if (st.worst_node >= 0)
        fprintf(f, "  %-16s per node: worst avg %.1f s (node %d), avg %.1f s, median %.1f s, "
                   "std %.1f s; avg std %.1f s; %d of %d nodes without an interval\n", "",
                st.worst_avg, st.worst_node, st.avg_avg, st.median_avg, st.std_avg, st.avg_std,
                st.nodes_no_interval, st.nodes);
    else
        fprintf(f, "  %-16s per node: no interval (%d of %d nodes without one)\n", "",
                st.nodes_no_interval, st.nodes);
    fprintf(f, "  %-16s visits %llu, complete patrol cycles %u, interferences %llu\n", "",
            (unsigned long long)st.visits, st.cycles, (unsigned long long)w->itf.count);
    fprintf(r, "%snode_count = %d\n%snode_no_interval = %d\n%snode_intervals = %llu\n",
            pre, st.nodes, pre, st.nodes_no_interval, pre, (unsigned long long)st.intervals);
    if (st.intervals)
        fprintf(r, "%snode_gmin = %.3f\n%snode_gavg = %.3f\n%snode_gstd = %.3f\n"
                   "%snode_gmax = %.3f\n", pre, st.gmin, pre, st.gavg, pre, st.gstd, pre,
                st.gmax);
    if (st.worst_node >= 0)
        fprintf(r, "%snode_worst_avg = %.3f\n%snode_worst = %d\n%snode_avg_avg = %.3f\n"
                   "%snode_median_avg = %.3f\n%snode_std_avg = %.3f\n%snode_avg_std = %.3f\n",
                pre, st.worst_avg, pre, st.worst_node, pre, st.avg_avg, pre, st.median_avg,
                pre, st.std_avg, pre, st.avg_std);
    fprintf(r, "%snode_visits = %llu\n%snode_cycles = %u\n%sinterferences = %llu\n",
            pre, (unsigned long long)st.visits, pre, st.cycles, pre,
            (unsigned long long)w->itf.count);
}

/* The area idleness per cell over the window (metrics.h struct
 * area_window): summary lines and keys prefixed `pre` in results.txt. */
static void cell_summary(const struct area_window *a, const char *who,
                         const char *pre, FILE *f, FILE *r)
{
    /* no cell with a sample, no interval: said in words, keys left out */
    int sampled = a->cells_no_sample < a->cells;
    if (sampled)
        fprintf(f, "  %-16s idleness: average %.1f s (std over cells %.1f s), worst %.1f s "
                   "(std over cells %.1f s); %d of %d cells without a sample\n", who,
                a->idle_avg, a->idle_avg_std, a->idle_max, a->idle_max_std,
                a->cells_no_sample, a->cells);
    else
        fprintf(f, "  %-16s idleness: no sample (%d cells)\n", who, a->cells);
    if (a->intervals)
        fprintf(f, "  %-16s between visits: %llu intervals, average %.1f s, std %.1f s, max "
                   "%.1f s (std over cells of their average %.1f s); %d cells without an "
                   "interval\n", "", (unsigned long long)a->intervals, a->iv_avg, a->iv_std,
                a->iv_max, a->iv_cell_std, a->cells_no_interval);
    else
        fprintf(f, "  %-16s between visits: no interval (%d cells without one)\n", "",
                a->cells_no_interval);
    if (sampled)
        fprintf(r, "%sidle_avg = %.3f\n%sidle_avg_std = %.3f\n%sidle_max = %.3f\n"
                   "%sidle_max_std = %.3f\n", pre, a->idle_avg, pre, a->idle_avg_std, pre,
                a->idle_max, pre, a->idle_max_std);
    fprintf(r, "%sidle_cells = %d\n%sidle_no_sample = %d\n%siv_count = %llu\n", pre, a->cells,
            pre, a->cells_no_sample, pre, (unsigned long long)a->intervals);
    if (a->intervals)
        fprintf(r, "%siv_avg = %.3f\n%siv_std = %.3f\n%siv_max = %.3f\n%siv_cell_std = %.3f\n",
                pre, a->iv_avg, pre, a->iv_std, pre, a->iv_max, pre, a->iv_cell_std);
    fprintf(r, "%siv_no_interval = %d\n", pre, a->cells_no_interval);
}

static void summary(const struct world *c, const struct world *nc, FILE *f,
                    FILE *r)
{
    const struct sim_scenario *sc = c->sc;
    double dur = (double)c->nticks * sc->tick_ms / 1000.0;
    /* %g keeps a run under a second (or of a fraction of one) its length */
    fprintf(f, "Vigil swarm run: %s (%s), seed %llu, %.10g s of simulated time, "
               "tick %d ms\n", sc->name, sc->file, (unsigned long long)sc->seed, dur,
            sc->tick_ms);
    if (c->grid)
        fprintf(f, "  grid search; c(z) = %.3f m; Rcomm = %.2f m; %d UAVs\n", (double)c->c,
                (double)sc->radio.rcomm, c->n);
    else
        fprintf(f, "  path: L = %.1f m, c(z) = %.3f m, Q = %.3f; Rcomm = %.2f m; %d UAVs\n",
                (double)c->L, (double)c->c, (double)c->q, (double)sc->radio.rcomm, c->n);
    if (c->grid)
        grid_summary(c, f, r);
    fprintf(r, "L = %.3f\nc = %.4f\nn_uav = %d\n", (double)c->L, (double)c->c, c->n);
    double w0 = world_warmup(c);
    if (w0 >= 0) /* first_visit: no single start, the key is left out */
        fprintf(r, "warmup = %.1f\n", w0);
    fprintf(r, "converge_eps = %.6f\n", (double)sc->converge_eps);
    struct area_window cw, nw;
    world_idle_window(c, &cw);
    double pk = cw.peak, avg = cw.avg_max, mavg = cw.avg_mean;
    if (w0 >= 0)
        fprintf(f, "\nArea idleness h(r,t) over the free cells, t >= %.0f s:\n", w0);
    else
        fprintf(f, "\nArea idleness h(r,t) over the free cells, each from its first visit:\n");
    /* a window without a sample (the run ends before it opens, or no cell
     * was reached) has no idleness: said in words, its keys left out */
    if (cw.samples) {
        fprintf(f, "  cooperative:      max %.1f s, time-average of max %.1f s, of mean %.1f s\n",
                pk, avg, mavg);
        fprintf(r, "coop_hmax_peak = %.3f\ncoop_hmax_avg = %.3f\ncoop_hmean_avg = %.3f\n",
                pk, avg, mavg);
    } else {
        fprintf(f, "  cooperative:      no sample in the window (the run is %.10g s)\n", dur);
    }
    if (nc) {
        world_idle_window(nc, &nw);
        double npk = nw.peak, navg = nw.avg_max, nmavg = nw.avg_mean;
        if (nw.samples) {
            fprintf(f, "  non-cooperative:  max %.1f s, time-average of max %.1f s, of mean "
                       "%.1f s\n", npk, navg, nmavg);
            fprintf(r, "nc_hmax_peak = %.3f\nnc_hmax_avg = %.3f\nnc_hmean_avg = %.3f\n",
                    npk, navg, nmavg);
        } else {
            fprintf(f, "  non-cooperative:  no sample in the window\n");
        }
        if (cw.samples && nw.samples && npk > 0 && navg > 0 && nmavg > 0)
            fprintf(f, "  ratio cooperative / non-cooperative: max %.2f, average max %.2f, "
                       "average mean %.2f (%s)\n", pk / npk, avg / navg, mavg / nmavg,
                    pk < npk ? "cooperative is better" : "cooperative is NOT better");
        else
            fprintf(f, "  ratio cooperative / non-cooperative: none (no idleness to compare)\n");
        /* a ratio over 0 or over no sample does not exist: left out */
        if (cw.samples && nw.samples && npk > 0)
            fprintf(r, "ratio_hmax_peak = %.4f\n", pk / npk);
        if (cw.samples && nw.samples && navg > 0)
            fprintf(r, "ratio_hmax_avg = %.4f\n", avg / navg);
    }
    fprintf(f, "  per cell (average and worst of its h(r,t); intervals between its visits):\n");
    cell_summary(&cw, "cooperative:", "coop_", f, r);
    if (nc)
        cell_summary(&nw, "non-cooperative:", "nc_", f, r);
    if (c->n_smp > 0 && !c->grid) {
        const struct sample *last = &c->smp[c->n_smp - 1];
        if (last->sumv > 0)
            fprintf(f, "\nPath idleness, end of run: max %.1f s; eq. (15) 2L/sum v = %.1f s, "
                       "eq. (9) L/sum v = %.1f s (%d live UAVs, sum v = %.2f m/s)\n",
                    last->phmax, 2.0 * c->L / last->sumv, c->L / last->sumv, last->nlive,
                    last->sumv);
        else /* eq. (15) and (9) need a moving team */
            fprintf(f, "\nPath idleness, end of run: max %.1f s; eq. (15) and (9): no bound, "
                       "no live UAV moves (%d live UAVs)\n", last->phmax, last->nlive);
        fprintf(f, "Segment error at the end: %.4f, partition error %.4f\n", last->seg,
                last->part);
        fprintf(r, "path_hmax_end = %.3f\nseg_err_end = %.6f\npart_err_end = %.6f\n"
                   "n_live_end = %d\n",
                last->phmax, last->seg, last->part, last->nlive);
    }
    /* Steady path idleness, two ways (the end-of-run value above
     * is one instant: some UAV between L_i / v_i and 2 L_i / v_i):
     *   path_hmax_conv: the largest max path idleness of the samples while
     *     the team is converged, from the convergence after each
     *     disturbance (start, join, failure, ...) to the next one; -1 if it
     *     never converged;
     *   path_hmax_late: the same over the second half of the run (after
     *     the warm-up), converged or not.
     * And the eq. (15) bound 2 L / sum v of the live team at the end. */
    if (c->n_smp > 0 && !c->grid) {
        double ph = -1.0, late = -1.0, half = 0.5 * dur > w0 ? 0.5 * dur : w0;
        for (int d = 0; d < c->n_dist; d++) {
            if (c->dist[d].conv < 0)
                continue;
            double t0 = c->dist[d].t + c->dist[d].conv;
            double t1 = d + 1 < c->n_dist ? c->dist[d + 1].t : 1e300;
            for (int k = 0; k < c->n_smp; k++)
                if (c->smp[k].t >= t0 && c->smp[k].t < t1 && c->smp[k].phmax > ph)
                    ph = c->smp[k].phmax;
        }
        for (int k = 0; k < c->n_smp; k++)
            if (c->smp[k].t >= half && c->smp[k].phmax > late)
                late = c->smp[k].phmax;
        const struct sample *last = &c->smp[c->n_smp - 1];
        /* a value that does not exist (never converged, no sample in the
         * second half, no live UAV) is left out */
        if (ph >= 0)
            fprintf(r, "path_hmax_conv = %.3f\n", ph);
        if (late >= 0)
            fprintf(r, "path_hmax_late = %.3f\n", late);
        if (last->sumv > 0)
            fprintf(r, "path_eq15_end = %.3f\n", 2.0 * c->L / last->sumv);
    }
    if (!c->grid && c->nodes.n > 1) {
        fprintf(f, "\nNode idleness (patrolling_sim metric set: %d nodes every %.2f m of the "
                   "path, whole run;\n  interferences: UAVs closer than %.1f m, at most one "
                   "per UAV per %.0f s):\n", c->nodes.n, (double)c->nodes.step,
                (double)INTERF_DIST_M, INTERF_WINDOW_S);
        node_summary(c, "cooperative:", "", f, r);
        if (nc)
            node_summary(nc, "non-cooperative:", "nc_", f, r);
    }
    if (!c->grid)
        fprintf(f, "\nConvergence (segment and partition error < %.3f / N, N live UAVs: "
                   "%.3f of the expected segment L / N; held >= %.0f s):\n",
                (double)sc->converge_eps, (double)sc->converge_eps,
                (double)sc->converge_hold);
    for (int d = 0; d < c->n_dist && !c->grid; d++) {
        const struct disturbance *ds = &c->dist[d];
        char who[64] = "";
        if (ds->uav)
            snprintf(who, sizeof who, " of UAV %d%s", ds->uav, ds->lost ? " (node lost)" : "");
        if (ds->n_more)
            snprintf(who + strlen(who), sizeof who - strlen(who), " + %d more", ds->n_more);
        if (ds->conv >= 0)
            fprintf(f, "  t = %6.0f s  %s%s: converged after %.0f s\n", ds->t,
                    kind_name(ds->kind), who, ds->conv);
        else
            fprintf(f, "  t = %6.0f s  %s%s: NOT converged\n", ds->t, kind_name(ds->kind),
                    who);
        fprintf(r, "conv_%d_kind = %d\nconv_%d_t = %.1f\n", d, ds->kind, d, ds->t);
        if (ds->conv >= 0) /* not converged: no time, the key is left out */
            fprintf(r, "conv_%d = %.1f\n", d, ds->conv);
    }
    fprintf(r, "n_conv = %d\n", c->n_dist);
    world_report(c, f, r);
    int stalls = 0;
    for (int i = 0; i < c->n && !c->grid; i++)
        if (c->u[i].stall_max >= 60.0) {
            stalls++;
            fprintf(f, "  WARNING: UAV %d stood still on the path (s = %.2f m) for %.0f s from "
                       "t = %.0f s\n", c->sc->uav[i].id, (double)c->u[i].stall_pos,
                    c->u[i].stall_max, c->u[i].stall_at);
        }
    fprintf(r, "stalls = %d\n", stalls);
    fprintf(f, "\nInformation (intruders):\n");
    for (int k = 0; k < c->n_in; k++) {
        const struct intruder *in = &c->in[k];
        if (in->t_detect < 0) {
            fprintf(f, "  intruder %d at (%.1f, %.1f) from %.0f s: never detected\n", in->id,
                    (double)in->x, (double)in->y, in->t_appear);
        } else if (in->t_all < 0) {
            fprintf(f, "  intruder %d at (%.1f, %.1f) from %.0f s: detected at %.1f s by UAV "
                       "%d; NOT known by every live UAV\n",
                    in->id, (double)in->x, (double)in->y, in->t_appear, in->t_detect, in->by);
        } else {
            fprintf(f, "  intruder %d at (%.1f, %.1f) from %.0f s: detected at %.1f s by UAV "
                       "%d; all %d live UAVs knew at %.1f s: latency %.1f s "
                       "(eq. 18 bound N L / sum v = %.1f s)\n",
                    in->id, (double)in->x, (double)in->y, in->t_appear, in->t_detect, in->by,
                    in->n_live_at_all, in->t_all, in->t_all - in->t_detect, in->bound);
        }
        if (in->t_detect >= 0)
            fprintf(r, "intruder_%d_detect = %.1f\n", in->id, in->t_detect);
        if (in->t_all >= 0)
            fprintf(r, "intruder_%d_all = %.1f\n", in->id, in->t_all);
        fprintf(r, "intruder_%d_bound = %.1f\n", in->id, in->bound);
        if (nc) {
            const struct intruder *ni = &nc->in[k];
            int known = 0, live = 0;
            for (int i = 0; i < nc->n; i++)
                if (nc->u[i].joined && !nc->u[i].failed) {
                    live++;
                    known += nc->u[i].t_know[k] >= 0;
                }
            if (ni->t_detect >= 0)
                fprintf(f, "    non-cooperative: first detected at %.1f s; %d of %d live UAVs "
                           "ever knew it\n", ni->t_detect, known, live);
            else
                fprintf(f, "    non-cooperative: never detected; %d of %d live UAVs ever "
                           "knew it\n", known, live);
        }
    }
    const struct radio_stats *rs = &c->radio.st;
    radio_identities(rs, f, r);
    if (rs->refused || rs->dup_refused)
        fprintf(f, "Radio: %llu deliveries REFUSED (no memory to queue them)\n",
                (unsigned long long)(rs->refused + rs->dup_refused));
    /* the radio models (radio.h): only when one is on, so a disk run's
     * summary and results carry no model lines */
    if (radio_models_on(&c->radio)) {
        char desc[600];
        radio_describe(&c->radio, desc, sizeof desc);
        fprintf(f, "Radio model: %s\n", desc);
        fprintf(f, "Radio models: %llu pairs through walls (path loss); carrier sense %llu "
                   "frames deferred, %llu skipped; %llu frames dropped (tick full)\n",
                (unsigned long long)rs->walled, (unsigned long long)rs->csma_defer,
                (unsigned long long)rs->csma_skip, (unsigned long long)rs->air_drop);
        fprintf(r, "radio_model = %s\nradio_occlusion = %d\nradio_burst = %d\n"
                   "radio_bitrate = %.0f\nradio_csma = %d\n",
                c->radio.cfg.model ? "pathloss" : "disk", c->radio.cfg.occlusion,
                c->radio.cfg.burst, c->radio.cfg.bitrate, c->radio.cfg.csma);
        if (c->radio.cfg.model) {
            int l;
            fprintf(r, "radio_range50_32 = %.3f\nradio_range50_255 = %.3f\n",
                    radio_pl_range50(&c->radio.cfg, 32, &l), radio_pl_range50(&c->radio.cfg, 255, &l));
        }
        fprintf(r, "pairs_walled = %llu\ncsma_deferred = %llu\ncsma_skipped = %llu\n"
                   "frames_air_dropped = %llu\n",
                (unsigned long long)rs->walled, (unsigned long long)rs->csma_defer,
                (unsigned long long)rs->csma_skip, (unsigned long long)rs->air_drop);
    }
    if (c->o.remote)
        fprintf(f, "Agents (vigil-node stats): %llu frames accepted, %llu rejected; %llu "
                   "deliveries were corrupted\n",
                (unsigned long long)c->rx_ok, (unsigned long long)c->rx_rej,
                (unsigned long long)c->rx_corrupt);
    else
        fprintf(f, "Agents: %llu frames accepted, %llu rejected (%llu CRC, %llu replay, "
                   "%llu other); corrupted frames accepted: %llu of %llu\n",
                (unsigned long long)c->rx_ok, (unsigned long long)c->rx_rej,
                (unsigned long long)REJ(c, VIGIL_ERR_CRC),
                (unsigned long long)REJ(c, VIGIL_ERR_REPLAY),
                (unsigned long long)(c->rx_rej - REJ(c, VIGIL_ERR_CRC) -
                                     REJ(c, VIGIL_ERR_REPLAY)),
                (unsigned long long)c->rx_corrupt_ok, (unsigned long long)c->rx_corrupt);
    fprintf(r, "rx_ok = %llu\nrx_rejected = %llu\nrx_corrupt = %llu\nrx_corrupt_ok = %llu\n"
               "n_live = %d\nrx_rej_crc = %llu\nrx_rej_replay = %llu\nrx_rej_auth = %llu\n",
            (unsigned long long)c->rx_ok,
            (unsigned long long)c->rx_rej, (unsigned long long)c->rx_corrupt,
            (unsigned long long)c->rx_corrupt_ok, count_live(c),
            (unsigned long long)REJ(c, VIGIL_ERR_CRC), (unsigned long long)REJ(c, VIGIL_ERR_REPLAY),
            (unsigned long long)REJ(c, VIGIL_ERR_AUTH));
    world_respond_report(c, nc, f, r);
}

static void write_timeseries(const struct world *c, const struct world *nc, FILE *f)
{
    fprintf(f, "t;coop_hmax;coop_hmean;nc_hmax;nc_hmean;path_hmax;seg_err;part_err;"
               "n_live;sum_v;coop_hstd;nc_hstd\n");
    for (int s = 0; s < c->n_smp; s++) {
        const struct sample *a = &c->smp[s];
        const struct sample *b = nc && s < nc->n_smp ? &nc->smp[s] : NULL;
        fprintf(f, "%.1f;%.1f;%.2f;", a->t, a->hmax, a->hmean);
        if (b)
            fprintf(f, "%.1f;%.2f;", b->hmax, b->hmean);
        else
            fprintf(f, ";;");
        fprintf(f, "%.1f;%.5f;%.5f;%d;%.3f;%.2f;", a->phmax, a->seg, a->part, a->nlive, a->sumv,
                a->hstd);
        if (b)
            fprintf(f, "%.2f\n", b->hstd);
        else
            fprintf(f, "\n");
    }
}

/* cells*.csv: one row per free cell of the idleness grid, over the
 * summary's window (metrics.h struct cell_acc). */
static void write_cells(const struct world *w, FILE *f)
{
    const struct area_idle *a = &w->area;
    fprintf(f, "x;y;visits;intervals;interval_avg;interval_std;interval_max;samples;idle_avg;"
               "idle_max\n");
    for (int j = 0; j < a->gh; j++)
        for (int i = 0; i < a->gw; i++) {
            size_t k = (size_t)j * (size_t)a->gw + (size_t)i;
            if (!a->free[k])
                continue;
            const struct cell_acc *c = &a->acc[k];
            double n = c->intervals, avg = n > 0 ? c->isum / n : 0.0;
            double v = n > 0 ? c->isq / n - avg * avg : 0.0;
            fprintf(f, "%.3f;%.3f;%u;%u;%.2f;%.2f;%.1f;%u;%.2f;%.1f\n",
                    (double)(a->x0 + ((float)i + 0.5f) * a->cell),
                    (double)(a->y0 + ((float)j + 0.5f) * a->cell), (unsigned)c->visits,
                    (unsigned)c->intervals, avg, v > 0 ? sqrt(v) : 0.0, c->imax,
                    (unsigned)c->samples, c->samples ? c->hsum / c->samples : 0.0, c->hmax);
        }
}

static void write_info(const struct world *w, const char *mode, FILE *f)
{
    for (int k = 0; k < w->n_in; k++)
        for (int i = 0; i < w->n; i++) {
            /* never detected / never known: the field stays empty */
            fprintf(f, "%s;%d;%d;", mode, w->in[k].id, w->sc->uav[i].id);
            if (w->in[k].t_detect >= 0)
                fprintf(f, "%.1f", w->in[k].t_detect);
            fputc(';', f);
            if (w->u[i].t_know[k] >= 0)
                fprintf(f, "%.1f", w->u[i].t_know[k]);
            fputc('\n', f);
        }
}

/* The events of the run as events.csv and the log hold them, by kind
 * (world.h: n_events is indexed by VIGIL_EVENT_T_*, 1..6). */
static void events_summary(const struct world *c, FILE *f, FILE *r)
{
    static const char *const what[7] = { "", "join(s)", "silent failure(s)",
                                         "announced leave(s)", "speed change(s)",
                                         "intruder(s) appearing", "detection(s)" };
    uint64_t n = 0;
    for (int k = 1; k <= 6; k++)
        n += c->n_events[k];
    fprintf(f, "\nEvents: %llu (events.csv)", (unsigned long long)n);
    for (int k = 1, first = 1; k <= 6; k++)
        if (c->n_events[k]) {
            fprintf(f, "%s %llu %s", first ? ":" : ",", (unsigned long long)c->n_events[k],
                    what[k]);
            first = 0;
        }
    fprintf(f, "\n");
    fprintf(r, "events = %llu\n", (unsigned long long)n);
}

/* swarm.gif: swarm.txt and intruders.csv for tools/plot/plot_swarm.sh, and
 * one summary line saying how the animation is sampled (output.h). */
static int write_anim(const struct world *c, const char *dir, FILE *f)
{
    const struct sim_scenario *sc = c->sc;
    double dur = (double)c->nticks * sc->tick_ms / 1000.0;
    double smp = (double)c->sample_ticks * sc->tick_ms / 1000.0;
    /* smallest k with dur / (k smp) <= SIM_GIF_MAX_FRAMES */
    double k = ceil(dur / (smp * SIM_GIF_MAX_FRAMES) - 1e-9);
    if (k < 1)
        k = 1;
    double every = k * smp;
    long frames = (long)floor(dur / every + 1e-9);
    if (sc->gif)
        fprintf(f, "\nAnimation (for tools/plot/plot_swarm.sh): %ld frames, one every %.1f s "
                   "of simulated time (%.0f x the %.1f s sample period; at most %d frames, "
                   "SIM_GIF_MAX_FRAMES)\n",
                frames, every, k, smp, SIM_GIF_MAX_FRAMES);
    else
        fprintf(f, "\nAnimation: off ([output] gif = 0 or --no-gif)\n");
    FILE *a = open_in(dir, "swarm.txt"), *in = open_in(dir, "intruders.csv");
    int rc = (a && in) ? 0 : -1;
    if (rc == 0) {
        fprintf(a, "gif = %d\nframes = %ld\nframe_every = %.3f\nmax_frames = %d\n"
                   "duration = %.3f\nsample = %.3f\nrcomm = %.4f\nc = %.4f\nz = %.3f\n"
                   "n_uav = %d\ngrid = %d\narea = %.3f %.3f %.3f %.3f\n",
                sc->gif, frames, every, SIM_GIF_MAX_FRAMES, dur, smp, (double)sc->radio.rcomm,
                (double)c->c, (double)sc->z, c->n, c->grid, (double)sc->area.x0,
                (double)sc->area.y0, (double)sc->area.x1, (double)sc->area.y1);
        if (c->grid)
            fprintf(a, "grid_w = %d\ngrid_h = %d\ngrid_cell = %.4f\ngrid_d = %d\n",
                    sc->grid.w, sc->grid.h, (double)sc->grid.cell, sc->grid.d);
        fprintf(in, "id;x;y;t_appear;t_detect;by;t_all\n");
        for (int i = 0; i < c->n_in; i++) {
            /* never detected / never known by all: the fields stay empty */
            const struct intruder *q = &c->in[i];
            fprintf(in, "%d;%.3f;%.3f;%.1f;", q->id, (double)q->x, (double)q->y, q->t_appear);
            if (q->t_detect >= 0)
                fprintf(in, "%.1f;%d;", q->t_detect, q->by);
            else
                fputs(";;", in);
            if (q->t_all >= 0)
                fprintf(in, "%.1f", q->t_all);
            fputc('\n', in);
        }
    }
    close_in(a, dir, "swarm.txt", &rc);
    close_in(in, dir, "intruders.csv", &rc);
    return rc;
}

/* Vigil's data files (all but summary.txt and results.txt) and the
 * summary's animation line to f. 0 or -1. */
static int write_data(const struct world *c, const struct world *nc, const char *dir, FILE *f)
{
    FILE *ts = open_in(dir, "timeseries.csv"), *inf = open_in(dir, "info.csv");
    FILE *pa = open_in(dir, "path.csv"), *ob = open_in(dir, "obstacles.csv");
    FILE *hm = open_in(dir, "heatmap.csv"), *ce = open_in(dir, "cells.csv");
    FILE *cn = nc ? open_in(dir, "cells_noncoop.csv") : NULL;
    FILE *rt = c->resp.on ? open_in(dir, "respond.csv") : NULL; /* responders */
    int rc = (ts && inf && pa && ob && hm && ce && (cn || !nc) && (rt || !c->resp.on)) ? 0 : -1;
    if (rc == 0) {
        write_cells(c, ce);
        if (nc)
            write_cells(nc, cn);
        if (write_anim(c, dir, f) != 0)
            rc = -1;
        write_timeseries(c, nc, ts);
        fprintf(inf, "mode;intruder;uav;t_detect;t_know\n");
        write_info(c, "coop", inf);
        if (nc)
            write_info(nc, "noncoop", inf);
        fprintf(pa, "s;x;y\n");
        if (c->grid) /* the grid's cell centres stand in for the path */
            for (int k = 0; k < c->sc->grid.w * c->sc->grid.h; k++)
                if (c->sc->grid.rows[k / c->sc->grid.w][k % c->sc->grid.w] == '.')
                    fprintf(pa, "0;%.3f;%.3f\n\n",
                            (double)(c->sc->area.x0 + ((float)(k % c->sc->grid.w) + 0.5f) * c->sc->grid.cell),
                            (double)(c->sc->area.y0 + ((float)(k / c->sc->grid.w) + 0.5f) * c->sc->grid.cell));
        for (int i = 0; i < c->path.n; i++)
            fprintf(pa, "%.3f;%.3f;%.3f\n", (double)c->path.cum[i], (double)c->path.pt[i].x,
                    (double)c->path.pt[i].y);
        fprintf(ob, "x0;y0;x1;y1\n");
        fprintf(ob, "%.3f;%.3f;%.3f;%.3f\n", (double)c->sc->area.x0, (double)c->sc->area.y0,
                (double)c->sc->area.x1, (double)c->sc->area.y1);
        for (int k = 0; c->grid && k < c->sc->grid.w * c->sc->grid.h; k++)
            if (c->sc->grid.rows[k / c->sc->grid.w][k % c->sc->grid.w] != '.') {
                float x0 = c->sc->area.x0 + (float)(k % c->sc->grid.w) * c->sc->grid.cell;
                float y0 = c->sc->area.y0 + (float)(k / c->sc->grid.w) * c->sc->grid.cell;
                fprintf(ob, "%.3f;%.3f;%.3f;%.3f\n", (double)x0, (double)y0,
                        (double)(x0 + c->sc->grid.cell), (double)(y0 + c->sc->grid.cell));
            }
        for (int i = 0; i < c->sc->n_obst; i++)
            fprintf(ob, "%.3f;%.3f;%.3f;%.3f\n", (double)c->sc->obst[i].x0,
                    (double)c->sc->obst[i].y0, (double)c->sc->obst[i].x1,
                    (double)c->sc->obst[i].y1);
        /* polygon areas (poly): polygons.csv, one block per polygon (area
         * first), blocks two blank lines apart; "# polygon k" heads each */
        if (sim_scenario_is_poly(c->sc)) {
            FILE *pf = open_in(dir, "polygons.csv");
            if (!pf) {
                rc = -1;
            } else {
                const struct sim_scenario *sc = c->sc;
                fprintf(pf, "# polygon 0 (area)\n");
                if (sc->n_apoly > 0)
                    for (int i = 0; i <= sc->n_apoly; i++)
                        fprintf(pf, "%.3f;%.3f\n", (double)sc->apoly[i % sc->n_apoly][0],
                                (double)sc->apoly[i % sc->n_apoly][1]);
                else
                    fprintf(pf, "%.3f;%.3f\n%.3f;%.3f\n%.3f;%.3f\n%.3f;%.3f\n%.3f;%.3f\n",
                            (double)sc->area.x0, (double)sc->area.y0, (double)sc->area.x1,
                            (double)sc->area.y0, (double)sc->area.x1, (double)sc->area.y1,
                            (double)sc->area.x0, (double)sc->area.y1, (double)sc->area.x0,
                            (double)sc->area.y0);
                for (int k = 0, at = 0; k < sc->n_opoly; at += sc->opoly_n[k++]) {
                    fprintf(pf, "\n\n# polygon %d\n", k + 1);
                    for (int i = 0; i <= sc->opoly_n[k]; i++)
                        fprintf(pf, "%.3f;%.3f\n", (double)sc->opoly[at + i % sc->opoly_n[k]][0],
                                (double)sc->opoly[at + i % sc->opoly_n[k]][1]);
                }
                close_in(pf, dir, "polygons.csv", &rc);
            }
        }
        const struct area_idle *a = &c->area;
        for (int j = 0; j < a->gh; j++) {
            for (int i = 0; i < a->gw; i++) {
                size_t k = (size_t)j * (size_t)a->gw + (size_t)i;
                fprintf(hm, "%.3f %.3f %d\n", (double)(a->x0 + ((float)i + 0.5f) * a->cell),
                        (double)(a->y0 + ((float)j + 0.5f) * a->cell),
                        a->free[k] ? (int)(c->grid ? c->gvisits[k] : a->visits[k]) : -1);
            }
            fprintf(hm, "\n");
        }
    }
    close_in(ts, dir, "timeseries.csv", &rc);
    close_in(inf, dir, "info.csv", &rc);
    close_in(pa, dir, "path.csv", &rc);
    close_in(ob, dir, "obstacles.csv", &rc);
    close_in(hm, dir, "heatmap.csv", &rc);
    close_in(ce, dir, "cells.csv", &rc);
    if (nc)
        close_in(cn, dir, "cells_noncoop.csv", &rc);
    if (rt) {
        if (rc == 0)
            world_respond_timeline(c, nc, rt);
        close_in(rt, dir, "respond.csv", &rc);
    }
    return rc;
}

/* [output] format = patrolling_sim / both: where the files are. */
static void psim_summary(const struct world *c, const struct world *nc, FILE *f)
{
    char rel[400];
    psim_rel(c, rel, sizeof rel);
    fprintf(f, "\npatrolling_sim's files: %s_{idleness.csv,timeresults.csv,results.txt,"
               "info.csv}", rel);
    if (nc) {
        psim_rel(nc, rel, sizeof rel);
        fprintf(f, "; baseline %s_*", rel);
    }
    fprintf(f, "; experiments.txt lists them\n");
}

int sim_write_outputs(const struct world *c, const struct world *nc, const char *dir,
                      FILE *to)
{
    FILE *f = open_in(dir, "summary.txt"), *r = open_in(dir, "results.txt");
    int rc = (f && r) ? 0 : -1;
    if (rc == 0) {
        summary(c, nc, f, r);
        events_summary(c, f, r);
        if (world_vigil_files(c) && write_data(c, nc, dir, f) != 0)
            rc = -1;
        if (world_psim_files(c))
            psim_summary(c, nc, f);
    }
    close_in(f, dir, "summary.txt", &rc);
    close_in(r, dir, "results.txt", &rc);
    if (c->o.remote) { /* about the run itself: the modes do not compare it */
        FILE *cf = open_in(dir, "control.txt");
        if (!cf || world_control_report(c, cf) != 0)
            rc = -1;
        if (cf)
            close_in(cf, dir, "control.txt", &rc);
    }
    if (rc == 0 && to) { /* the summary, copied: a failed read or write fails too */
        char p[512];
        snprintf(p, sizeof p, "%s/summary.txt", dir);
        FILE *s = fopen(p, "r");
        if (!s) {
            fprintf(stderr, "vigil-sim: cannot read %s back: %s\n", p, strerror(errno));
            return -1;
        }
        char buf[512];
        while (fgets(buf, sizeof buf, s))
            fputs(buf, to);
        int bad = ferror(s);
        fclose(s);
        if (bad) {
            fprintf(stderr, "vigil-sim: reading %s back failed\n", p);
            rc = -1;
        }
        errno = 0;
        if (fflush(to) != 0 || ferror(to)) {
            fprintf(stderr, "vigil-sim: writing the summary to standard output failed: %s\n",
                    errno ? strerror(errno) : "write error");
            rc = -1;
        }
    }
    return rc;
}
