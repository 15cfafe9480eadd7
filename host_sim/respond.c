/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/respond.c - responders in the harness: the record of each
 * event's life cycle, the responders' leave and rejoin as disturbances,
 * and the report next to the baseline and the no-responder twin (see
 * respond.h).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "respond.h"
#include "outfile.h"
#include "vigil/agent.h"
#include "vigil/info.h"

int respond_wanted(const struct sim_scenario *sc)
{
    for (int i = 0; i < sc->n_uav; i++)
        if (sc->uav[i].respond)
            return 1;
    return 0;
}

void respond_strip(const struct sim_scenario *sc, struct sim_scenario *out)
{
    memcpy(out, sc, sizeof *out);
    for (int i = 0; i < out->n_uav; i++)
        out->uav[i].respond = 0;
}

int respond_init(struct respond *R, const struct respond_cfg *cfg, char *err, size_t cap)
{
    memset(R, 0, sizeof *R);
    R->t_first_leave = R->t_last_rejoin = -1.0;
    for (int k = 0; k < SIM_MAX_INTRUDERS; k++) {
        struct resp_event *e = &R->ev[k];
        e->t_resp_know = e->t_claim = e->t_arrive = e->t_resolve = e->t_rejoin = -1.0;
    }
    const struct sim_scenario *sc = cfg->sc;
    R->sc = sc;
    R->n = cfg->n;
    R->n_in = cfg->n_in < SIM_MAX_INTRUDERS ? cfg->n_in : SIM_MAX_INTRUDERS;
    for (int k = 0; k < R->n_in; k++)
        R->in_id[k] = cfg->in_id[k];
    R->outdir = cfg->outdir;
    R->suffix = cfg->suffix;
    R->on = respond_wanted(sc);
    if (!R->on)
        return 0;
    R->u = calloc((size_t)R->n, sizeof *R->u);
    R->seen = calloc((size_t)R->n * SIM_MAX_INTRUDERS, sizeof *R->seen);
    R->view = calloc((size_t)R->n, sizeof *R->view);
    R->dq = calloc((size_t)R->n, sizeof *R->dq);
    if (!R->u || !R->seen || !R->view || !R->dq) {
        snprintf(err, cap, "out of memory (responders)");
        return -1;
    }
    for (int i = 0; i < R->n; i++) {
        R->u[i].ev = -1;
        for (int k = 0; k < SIM_MAX_INTRUDERS; k++)
            for (int p = 0; p < 3; p++)
                R->seen[i * SIM_MAX_INTRUDERS + k].t[p] = -1.0;
    }
    if (R->outdir) {
        char p[700];
        snprintf(p, sizeof p, "%s/respond_track%s.csv", R->outdir, R->suffix);
        R->f_track = fopen(p, "w");
        if (!R->f_track) {
            snprintf(err, cap, "cannot create %s: %s", p, strerror(errno));
            return -1;
        }
        fprintf(R->f_track, "t;uav;x;y;phase;intruder\n");
        snprintf(p, sizeof p, "%s/respond_events%s.csv", R->outdir, R->suffix);
        FILE *fe = fopen(p, "w");
        if (!fe) {
            snprintf(err, cap, "cannot create %s: %s", p, strerror(errno));
            return -1;
        }
        fprintf(fe, "intruder;x;y;t_appear\n");
        for (int k = 0; k < sc->n_ev; k++)
            if (sc->ev[k].kind == SIM_EV_INTRUDER)
                fprintf(fe, "%d;%.3f;%.3f;%.1f\n", sc->ev[k].intruder,
                        (double)sc->ev[k].x, (double)sc->ev[k].y, sc->ev[k].at);
        if (sim_close_file(fe, p) != 0) { /* named on stderr */
            snprintf(err, cap, "writing %s failed", p);
            return -1;
        }
    }
    return 0;
}

int respond_close_outputs(struct respond *R)
{
    if (!R->f_track)
        return 0;
    char p[700];
    snprintf(p, sizeof p, "%s/respond_track%s.csv", R->outdir ? R->outdir : ".",
             R->suffix ? R->suffix : "");
    int rc = sim_close_file(R->f_track, p);
    R->f_track = NULL;
    return rc;
}

void respond_free(struct respond *R)
{
    if (R->f_track)
        fclose(R->f_track);
    free(R->u);
    free(R->seen);
    free(R->view);
    free(R->dq);
    memset(R, 0, sizeof *R);
}

int respond_away(const struct respond *R, int i)
{
    return R->on && R->u[i].away;
}

static int intruder_index(const struct respond *R, int id)
{
    for (int k = 0; k < R->n_in; k++)
        if (R->in_id[k] == id)
            return k;
    return -1;
}

static void disturb(struct respond *R, int kind, int uav)
{
    R->dq[R->n_dq++] = (struct resp_dist){ kind, uav };
}

void respond_read(const struct vigil_agent *ag, const int *in_id, int n_in,
                  struct resp_agent *out)
{
    memset(out, 0, sizeof *out);
    const struct vigil_info *info = vigil_agent_info(ag);
    for (int k = 0; k < SIM_MAX_INTRUDERS; k++) {
        const struct vigil_event *e = k < n_in ? vigil_info_find(info, (uint16_t)in_id[k]) : NULL;
        out->life[k] = e ? (int32_t)e->life : -1;
    }
    uint16_t ev = 0;
    out->phase = vigil_agent_responding(ag, &ev);
    out->ev = ev;
    const struct vigil_agent_stats *st = vigil_agent_stats(ag);
    out->claims = st->claims;
    out->resolved = st->resolved;
    out->yielded = st->yielded;
}

void respond_tick(struct respond *R, double t, int sample)
{
    if (!R->on)
        return;
    for (int i = 0; i < R->n; i++) {
        const struct resp_view *v = &R->view[i];
        struct resp_uav *ru = &R->u[i];
        if (!v->st) {
            ru->away = 0;
            continue;
        }
        int id = R->sc->uav[i].id, resp = R->sc->uav[i].respond;
        const struct resp_agent *st = v->st;
        for (int k = 0; k < R->n_in; k++) {
            if (st->life[k] < 0)
                continue;
            uint32_t life = (uint32_t)st->life[k];
            unsigned ph = VIGIL_EV_PHASE(life);
            struct resp_seen *s = &R->seen[i * SIM_MAX_INTRUDERS + k];
            for (unsigned p = 0; p <= ph && p < 3; p++)
                if (s->t[p] < 0)
                    s->t[p] = t;
            struct resp_event *ev = &R->ev[k];
            if (resp && ev->t_resp_know < 0) {
                ev->t_resp_know = t;
                ev->know_by = id;
            }
            if (ph >= VIGIL_EV_CLAIMED && ev->t_claim < 0) {
                ev->t_claim = t;
                ev->claim_by = VIGIL_EV_HOLDER(life);
            }
            if (ph == VIGIL_EV_RESOLVED && ev->t_resolve < 0) {
                ev->t_resolve = t;
                ev->resolve_by = VIGIL_EV_HOLDER(life);
            }
        }
        if (!resp)
            continue;
        uint16_t evid = st->ev;
        int ph = st->phase;
        if (st->claims < ru->claims || st->resolved < ru->resolved || st->yielded < ru->yielded) {
            /* rebooted: a fresh agent counts from 0 */
            ru->claims = ru->resolved = ru->yielded = 0;
            ru->phase = VIGIL_RESP_IDLE;
        }
        int k = ph != VIGIL_RESP_IDLE ? intruder_index(R, evid) : -1;
        if (ph != VIGIL_RESP_IDLE && ru->phase == VIGIL_RESP_IDLE) {
            disturb(R, SIM_EV_LEAVE, id);
            if (R->t_first_leave < 0)
                R->t_first_leave = t;
        }
        if (k >= 0 && st->claims > ru->claims)
            R->ev[k].n_claims += (int)(st->claims - ru->claims);
        if (k >= 0 && ph == VIGIL_RESP_DWELL && R->ev[k].t_arrive < 0) {
            R->ev[k].t_arrive = t;
            R->ev[k].arrive_by = id;
        }
        if (ru->ev >= 0 && st->resolved > ru->resolved) {
            R->ev[ru->ev].n_resolutions += (int)(st->resolved - ru->resolved);
            R->ev[ru->ev].t_rejoin = t;
        }
        if (ru->ev >= 0 && st->yielded > ru->yielded)
            R->ev[ru->ev].n_yields += (int)(st->yielded - ru->yielded);
        if (ph == VIGIL_RESP_IDLE && ru->phase != VIGIL_RESP_IDLE) {
            disturb(R, SIM_EV_JOIN, id);
            R->t_last_rejoin = t;
        }
        if (R->f_track && ph != VIGIL_RESP_IDLE && sample)
            fprintf(R->f_track, "%.1f;%d;%.3f;%.3f;%d;%d\n", t, id, (double)v->x,
                    (double)v->y, ph, k >= 0 ? R->in_id[k] : 0);
        ru->away = (uint8_t)(ph != VIGIL_RESP_IDLE);
        ru->phase = ph;
        if (k >= 0)
            ru->ev = k;
        ru->claims = st->claims;
        ru->resolved = st->resolved;
        ru->yielded = st->yielded;
    }
}

/* Largest sampled max area idleness with t0 <= t <= t1; -1 if none. */
static double idle_peak(const struct resp_run *w, double t0, double t1)
{
    double pk = -1.0;
    for (int s = 0; s < w->n_smp; s++)
        if (w->smp[s].t >= t0 && w->smp[s].t <= t1 && w->smp[s].hmax > pk)
            pk = w->smp[s].hmax;
    return pk;
}

/* "respond_ID_NAME = T" in results.txt when the time T exists (T >= 0);
 * a time that does not exist (never detected, claimed, ...) is left out. */
static void kv_time(FILE *r, int id, const char *name, double t)
{
    if (t >= 0)
        fprintf(r, "respond_%d_%s = %.1f\n", id, name, t);
}

static void tfmt(char *b, size_t n, double t)
{
    if (t < 0)
        snprintf(b, n, "-");
    else
        snprintf(b, n, "%.1f", t);
}

void respond_report(const struct resp_run *c, const struct resp_run *nc,
                    const struct resp_run *twin, FILE *f, FILE *r)
{
    const struct respond *R = c->R;
    if (!R->on || c->n_in == 0)
        return;
    fprintf(f, "\nResponding to events (responders:");
    for (int i = 0; i < c->n; i++)
        if (c->sc->uav[i].respond)
            fprintf(f, " UAV %d", c->sc->uav[i].id);
    fprintf(f, "; dwell %.0f s, claim lease %.0f s):\n", c->sc->dwell,
            c->sc->lease > 0 ? c->sc->lease : VIGIL_CLAIM_LEASE_MS / 1000.0);
    fprintf(f, "  %-3s %8s %8s %9s %12s %12s %12s %8s | %-33s\n", "ev", "appear", "detect",
            "resp.knew", "claim (UAV)", "arrive (UAV)", "resolve (UAV)", "total",
            "non-cooperative: detect, resolve, total");
    int open = 0, not_once = 0;
    for (int k = 0; k < c->n_in; k++) {
        const struct resp_intruder *in = &c->in[k];
        const struct resp_event *e = &R->ev[k];
        char a[5][32], cl[40], ar[40], rs[40];
        tfmt(a[0], sizeof a[0], in->t_appear);
        tfmt(a[1], sizeof a[1], in->t_detect);
        tfmt(a[2], sizeof a[2], e->t_resp_know);
        tfmt(a[3], sizeof a[3], e->t_resolve >= 0 ? e->t_resolve - in->t_appear : -1);
        snprintf(cl, sizeof cl, e->t_claim >= 0 ? "%.1f (%d)" : "-", e->t_claim, e->claim_by);
        snprintf(ar, sizeof ar, e->t_arrive >= 0 ? "%.1f (%d)" : "-", e->t_arrive, e->arrive_by);
        snprintf(rs, sizeof rs, e->t_resolve >= 0 ? "%.1f (%d)" : "-", e->t_resolve,
                 e->resolve_by);
        char nb[128] = "(no baseline)";
        if (nc) {
            const struct resp_event *ne = &nc->R->ev[k];
            char d[32], s[32], tt[32];
            tfmt(d, sizeof d, nc->in[k].t_detect);
            tfmt(s, sizeof s, ne->t_resolve);
            tfmt(tt, sizeof tt, ne->t_resolve >= 0 ? ne->t_resolve - nc->in[k].t_appear : -1);
            snprintf(nb, sizeof nb, "%s, %s, %s", d, s, tt);
            kv_time(r, in->id, "nc_detect", nc->in[k].t_detect);
            kv_time(r, in->id, "nc_resolve", ne->t_resolve);
            kv_time(r, in->id, "nc_total",
                    ne->t_resolve >= 0 ? ne->t_resolve - nc->in[k].t_appear : -1.0);
        }
        fprintf(f, "  %-3d %8s %8s %9s %12s %12s %12s %8s | %s\n", in->id, a[0], a[1], a[2], cl,
                ar, rs, a[3], nb);
        open += e->t_resolve < 0;
        not_once += e->n_resolutions != 1;
        kv_time(r, in->id, "appear", in->t_appear);
        kv_time(r, in->id, "detect", in->t_detect);
        kv_time(r, in->id, "resp_know", e->t_resp_know);
        kv_time(r, in->id, "claim", e->t_claim);
        if (e->t_claim >= 0)
            fprintf(r, "respond_%d_claim_by = %d\n", in->id, e->claim_by);
        kv_time(r, in->id, "arrive", e->t_arrive);
        kv_time(r, in->id, "resolve", e->t_resolve);
        if (e->t_resolve >= 0)
            fprintf(r, "respond_%d_resolve_by = %d\n", in->id, e->resolve_by);
        fprintf(r, "respond_%d_resolutions = %d\nrespond_%d_claims = %d\n"
                   "respond_%d_yields = %d\n", in->id, e->n_resolutions, in->id, e->n_claims,
                in->id, e->n_yields);
        kv_time(r, in->id, "total", e->t_resolve >= 0 ? e->t_resolve - in->t_appear : -1.0);
    }
    for (int k = 0; k < c->n_in; k++) {
        const struct resp_intruder *in = &c->in[k];
        const struct resp_event *e = &R->ev[k];
        if (in->t_detect >= 0 && e->t_resp_know >= 0)
            fprintf(f, "  event %d: first detection to the first responder knowing it %.1f s "
                       "(eq. 18 bound N L / sum v = %.1f s); %d resolution(s), %d claim(s), "
                       "%d abandoned\n", in->id, e->t_resp_know - in->t_detect, in->bound,
                    e->n_resolutions, e->n_claims, e->n_yields);
        kv_time(r, in->id, "know_delay",
                in->t_detect >= 0 && e->t_resp_know >= 0 ? e->t_resp_know - in->t_detect : -1.0);
        fprintf(r, "respond_%d_bound = %.1f\n", in->id, in->bound);
    }
    fprintf(f, "  every event resolved exactly once: %s; open at the end: %d\n",
            not_once ? "NO" : "yes", open);
    fprintf(r, "respond_open = %d\nrespond_not_once = %d\n", open, not_once);
    if (R->t_first_leave >= 0) {
        double t1 = R->t_last_rejoin >= 0 ? R->t_last_rejoin : c->t_end;
        double pk = idle_peak(c, R->t_first_leave, t1);
        double tw = twin ? idle_peak(twin, R->t_first_leave, t1) : -1.0;
        fprintf(f, "  patrol cost: max area idleness from the first leave (%.1f s) to the last "
                   "rejoin (%.1f s): %.0f s\n", R->t_first_leave, t1, pk);
        if (twin && tw > 0)
            fprintf(f, "    against %.0f s in the same run (scenario, seed) without responders: "
                       "ratio %.2f\n", tw, pk / tw);
        else if (twin) /* a ratio over 0 does not exist */
            fprintf(f, "    against %.0f s in the same run (scenario, seed) without responders: "
                       "no ratio\n", tw);
        fprintf(r, "respond_window_from = %.1f\nrespond_window_to = %.1f\n"
                   "respond_idle_max = %.1f\n", R->t_first_leave, t1, pk);
        if (twin) /* no twin run: no value, the key is left out */
            fprintf(r, "respond_idle_max_twin = %.1f\n", tw);
        /* convergence after the last rejoin: its disturbance (a join) */
        for (int d = 0; d < c->n_dist; d++) {
            const struct disturbance *ds = &c->dist[d];
            if (ds->kind != SIM_EV_JOIN || ds->t != R->t_last_rejoin)
                continue;
            if (ds->conv >= 0)
                fprintf(f, "  after UAV %d rejoined at %.1f s the patrol converged again %.0f s "
                           "later\n", ds->uav, ds->t, ds->conv);
            else
                fprintf(f, "  after UAV %d rejoined at %.1f s the patrol did NOT converge before "
                           "the next disturbance or the end\n", ds->uav, ds->t);
            fprintf(r, "respond_rejoin_t = %.1f\n", ds->t);
            if (ds->conv >= 0)
                fprintf(r, "respond_rejoin_conv = %.1f\n", ds->conv);
        }
    }
}

static void timeline(const struct resp_run *w, const char *mode, FILE *f)
{
    const struct respond *R = w->R;
    if (!R->on)
        return;
    for (int k = 0; k < w->n_in; k++)
        for (int i = 0; i < w->n; i++) {
            const struct resp_seen *s = &R->seen[i * SIM_MAX_INTRUDERS + k];
            fprintf(f, "%s;%d;%d;%d", mode, w->in[k].id, w->sc->uav[i].id,
                    w->sc->uav[i].respond);
            for (int j = 0; j < 3; j++) { /* never: an empty field */
                fputc(';', f);
                if (s->t[j] >= 0)
                    fprintf(f, "%.1f", s->t[j]);
            }
            fputc('\n', f);
        }
}

void respond_write_timeline(const struct resp_run *c, const struct resp_run *nc, FILE *f)
{
    fprintf(f, "mode;intruder;uav;responder;t_seen;t_claimed;t_resolved\n");
    timeline(c, "coop", f);
    if (nc)
        timeline(nc, "noncoop", f);
}
