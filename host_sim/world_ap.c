/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_ap.c - in-process UAVs behind an autopilot ([autopilot],
 * autopilot_model.h): per UAV, the model's bytes go to the core's
 * autopilot module (vigil/autopilot.h) and the module's bytes back, every
 * tick, through the core's mavlink codec. The fence is downloaded before
 * take-off and the patrol path planned from it; the agent flies on the
 * position the link reports; when the autopilot takes control away (a
 * pilot's takeover, a reboot) the agent leaves the patrol, and it boots
 * again where it is when control comes back (world_step.c acts on what
 * world_ap_link says). docs/design/autopilot.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "world.h"
#include "autopilot_model.h"
#include "sim_agent.h"
#include "vigil/autopilot.h"

#define AP_PRE_MS 60000   /* the link runs this long before take-off */
#define AP_REC_MAX 8      /* outages recorded per UAV for the report */
#define AP_LINK_MAX 8192  /* bytes one side sends in a tick, at most */

/* One time the autopilot took control away. */
struct ap_rec {
    double t_leave, t_join;  /* s; t_join < 0: not back by the end */
    float a, b;              /* its segment when it left */
    double best;             /* largest share of it the others' segments covered */
    double t_full;           /* s: first time they covered all of it; < 0 never */
    char by[64];             /* who covered it then */
};

struct wap {
    struct apm m;
    struct vigil_ap ap;
    struct vigil_ap_fence fence, stage;
    int out;                 /* the agent left: its autopilot has control */
    int area;                /* a fence was read */
    uint32_t no_pose, stale; /* steps on the true pose (none yet) / on a stale one */
    uint32_t step_err;       /* setpoints the module refused otherwise */
    struct ap_rec rec[AP_REC_MAX];
    int n_rec;
};

static int64_t now64(const struct world *w, int64_t tick)
{
    return tick * w->sc->tick_ms;
}

/* The model's bytes of this moment to the companion; its events. */
static unsigned link_in(struct wap *a, int64_t t)
{
    static uint8_t buf[AP_LINK_MAX];
    size_t n = apm_out(&a->m, t, buf, sizeof buf);
    if (n > 0 && vigil_ap_rx(&a->ap, buf, n, (uint32_t)t) < 0)
        a->step_err++; /* arguments refused: not expected */
    unsigned ev = vigil_ap_tick(&a->ap, (uint32_t)t);
    if (ev & VIGIL_AP_EV_AREA)
        a->area = 1;
    return ev;
}

/* The companion's frames of this moment to the model. */
static void link_out(struct wap *a, int64_t t)
{
    uint8_t f[VIGIL_MAV_FRAME_MAX];
    for (int guard = 0; guard < 64; guard++) {
        int n = vigil_ap_tx(&a->ap, f, sizeof f, (uint32_t)t);
        if (n <= 0)
            break;
        apm_in(&a->m, f, (size_t)n, t);
    }
}

/* The planner's call of the harness fed with the fence (the scenario's
 * other planning keys kept). 0 or -1 (errmsg). */
static int plan_from_fence(struct world *w, const struct vigil_ap_fence *f)
{
    struct sim_scenario *c = malloc(sizeof *c);
    if (!c)
        return -1;
    memcpy(c, w->sc, sizeof *c);
    c->n_apoly = f->n_area;
    for (int k = 0; k < f->n_area; k++) {
        c->apoly[k][0] = f->area[k].x;
        c->apoly[k][1] = f->area[k].y;
    }
    c->n_obst = 0;
    c->n_opoly = f->n_obst;
    c->n_opoly_pts = f->n_pts;
    for (int k = 0; k < f->n_obst; k++)
        c->opoly_n[k] = f->obst_n[k];
    for (int k = 0; k < f->n_pts; k++) {
        c->opoly[k][0] = f->obst[k].x;
        c->opoly[k][1] = f->obst[k].y;
    }
    char why[200];
    int rc = sim_scenario_path(c, &w->path, &w->q, why, sizeof why);
    free(c);
    if (rc != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [autopilot]: no patrol path from the "
                 "fence: %s", w->sc->file, why);
        return -1;
    }
    w->L = vigil_path_length(&w->path);
    return 0;
}

int world_ap_open(struct world *w)
{
    const struct sim_scenario *sc = w->sc;
    if (w->o.remote || w->o.target) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [autopilot]: the autopilot model serves "
                 "in-process agents (no --distributed, no --target)", sc->file);
        return -1;
    }
    w->ap = calloc((size_t)w->n, sizeof *w->ap);
    if (!w->ap)
        return -1;
    for (int i = 0; i < w->n; i++) {
        struct wap *a = &w->ap[i];
        float pos[3];
        sim_start_pose(sc, i, &w->path, pos);
        apm_init(&a->m, sc, i, pos);
        struct vigil_ap_cfg cfg = {NULL, APM_SYS, 0};
        if (vigil_ap_init(&a->ap, &cfg, &a->fence, &a->stage) != 0)
            return -1;
        /* before take-off: discovery, streams, the fence */
        for (int64_t t = -AP_PRE_MS; t < 0; t += sc->tick_ms) {
            (void)link_in(a, t);
            link_out(a, t);
        }
        if (!a->area) {
            snprintf(w->errmsg, sizeof w->errmsg, "%s: [autopilot]: UAV %d: the fence was not "
                     "read before take-off (%u fence error(s))", sc->file, sc->uav[i].id,
                     (unsigned)a->ap.count.fence_errors);
            return -1;
        }
        if (i > 0 && memcmp(&a->fence, &w->ap[0].fence, sizeof a->fence) != 0) {
            snprintf(w->errmsg, sizeof w->errmsg, "%s: [autopilot]: UAV %d read another fence "
                     "than UAV %d", sc->file, sc->uav[i].id, sc->uav[0].id);
            return -1;
        }
    }
    return plan_from_fence(w, &w->ap[0].fence);
}

void world_ap_close(struct world *w)
{
    free(w->ap);
    w->ap = NULL;
}

int world_ap_out(const struct world *w, int i)
{
    return w->ap && w->ap[i].out;
}

void world_ap_place(struct world *w, int i)
{
    if (w->ap)
        apm_place(&w->ap[i].m, w->u[i].pos);
}

void world_ap_takeover(struct world *w, int i, double dur_s, int reboot)
{
    int64_t t = now64(w, w->tick), d = (int64_t)llround(dur_s * 1000.0);
    if (reboot)
        apm_reboot(&w->ap[i].m, t, d);
    else
        apm_takeover(&w->ap[i].m, t, d);
}

int world_ap_link(struct world *w, int i, struct vigil_pose *pose)
{
    struct wap *a = &w->ap[i];
    struct wuav *u = &w->u[i];
    int64_t t = now64(w, w->tick);
    unsigned ev = link_in(a, t);
    double ts = world_tick_s(w, w->tick);
    int what = 0;
    if ((ev & VIGIL_AP_EV_LEAVE) && world_is_live(u) && !u->leaving) {
        /* the autopilot took control away: leave so the others take over */
        a->out = 1;
        what |= WORLD_AP_LEAVE;
        if (a->n_rec < AP_REC_MAX) {
            struct ap_rec *r = &a->rec[a->n_rec++];
            *r = (struct ap_rec){ ts, -1.0, u->a < u->b ? u->a : u->b,
                                  u->a < u->b ? u->b : u->a, 0.0, -1.0, "" };
        }
    }
    if ((ev & VIGIL_AP_EV_JOIN) && a->out) {
        a->out = 0;
        if (a->n_rec > 0 && a->rec[a->n_rec - 1].t_join < 0)
            a->rec[a->n_rec - 1].t_join = ts;
        what |= WORLD_AP_REJOIN;
    }
    int rc = vigil_ap_pose(&a->ap, (uint32_t)t, pose);
    if (rc == VIGIL_ERR_STALE) {
        a->stale++;
    } else if (rc != 0) {
        a->no_pose++;
        pose->x = u->pos[0];
        pose->y = u->pos[1];
        pose->z = u->pos[2];
    }
    return what;
}

void world_ap_send(struct world *w, int i, const struct vigil_cmd *cmd)
{
    struct wap *a = &w->ap[i];
    int64_t t = now64(w, w->tick);
    if (cmd) {
        int rc = vigil_ap_setpoint(&a->ap, cmd, (uint32_t)t);
        if (rc != 0 && rc != VIGIL_ERR_STALE)
            a->step_err++;
    }
    link_out(a, t);
}

void world_ap_fly(struct world *w, int i, float dt)
{
    apm_fly(&w->ap[i].m, dt, w->u[i].vmax, w->u[i].pos);
}

struct iv { float a, b; int id; };

static int iv_cmp(const void *x, const void *y)
{
    const struct iv *p = x, *q = y;
    return (p->a > q->a) - (p->a < q->a);
}

/* While a UAV is out: how much of its segment the others' cover. */
void world_ap_measure(struct world *w)
{
    static struct iv *v;
    static int cap;
    for (int i = 0; i < w->n; i++) {
        struct wap *a = &w->ap[i];
        if (!a->out || a->n_rec == 0)
            continue;
        struct ap_rec *r = &a->rec[a->n_rec - 1];
        if (r->t_full >= 0 || !(r->b > r->a))
            continue;
        if (cap < w->n) {
            cap = w->n;
            v = realloc(v, (size_t)cap * sizeof *v);
            if (!v)
                abort();
        }
        int n = 0;
        for (int j = 0; j < w->n; j++) {
            const struct wuav *o = &w->u[j];
            if (j == i || !world_is_live(o) || !o->has_view || o->leaving)
                continue;
            float lo = o->a < o->b ? o->a : o->b, hi = o->a < o->b ? o->b : o->a;
            if (hi > r->a && lo < r->b)
                v[n++] = (struct iv){ lo > r->a ? lo : r->a, hi < r->b ? hi : r->b,
                                      w->sc->uav[j].id };
        }
        qsort(v, (size_t)n, sizeof *v, iv_cmp);
        double covered = 0, end = r->a;
        for (int k = 0; k < n; k++) {
            if (v[k].b > end) {
                covered += v[k].b - (v[k].a > end ? v[k].a : end);
                end = v[k].b;
            }
        }
        double share = covered / (r->b - r->a);
        if (share > r->best)
            r->best = share;
        if (share >= 0.999) {
            r->t_full = world_tick_s(w, w->tick);
            size_t o = 0;
            for (int k = 0; k < n && o + 8 < sizeof r->by; k++)
                o += (size_t)snprintf(r->by + o, sizeof r->by - o, "%s%d", k ? ", " : "",
                                      v[k].id);
        }
    }
}

/* Free cells visited at least once, of all free cells. */
static double coverage(const struct world *w)
{
    const struct area_idle *m = &w->area;
    long seen = 0, all = 0;
    for (long k = 0; k < (long)m->gw * m->gh; k++)
        if (m->free[k]) {
            all++;
            seen += m->visits[k] > 0;
        }
    return all ? (double)seen / (double)all : 0.0;
}

static void conv_list(const struct world *w, FILE *f)
{
    for (int d = 0; d < w->n_dist; d++) {
        if (w->dist[d].conv >= 0)
            fprintf(f, "%s%.0f", d ? ", " : "", w->dist[d].conv);
        else
            fprintf(f, "%sNOT", d ? ", " : "");
    }
}

void world_ap_report(const struct world *w, FILE *f, FILE *r)
{
    static const char *const kind[] = { "", "ideal", "px4", "ardupilot" };
    const struct sim_scenario *sc = w->sc;
    struct apm_counts m = { 0 };
    struct vigil_ap_counts c = { 0 };
    uint32_t no_pose = 0, stale = 0, step_err = 0;
    for (int i = 0; i < w->n; i++) {
        const struct apm_counts *x = &w->ap[i].m.count;
        const struct vigil_ap_counts *y = &w->ap[i].ap.count;
        m.entries += x->entries; m.refused += x->refused; m.lost += x->lost;
        m.failsafes += x->failsafes; m.timeouts += x->timeouts; m.setpoints += x->setpoints;
        m.items += x->items; m.fences += x->fences; m.bytes_out += x->bytes_out;
        m.bytes_in += x->bytes_in; m.rx_refused += x->rx_refused; m.reboots += x->reboots;
        c.leaves += y->leaves; c.joins += y->joins; c.held += y->held;
        c.hb_lost += y->hb_lost; c.fence_ok += y->fence_ok; c.rx_refused += y->rx_refused;
        c.cmd_retries += y->cmd_retries;
        no_pose += w->ap[i].no_pose;
        stale += w->ap[i].stale;
        step_err += w->ap[i].step_err;
    }
    fprintf(f, "\nAutopilot model: %s, MAVLink 2 in-process; the fence (%d items) read by "
               "%u of %d UAVs before take-off, the path planned from it\n",
            kind[sc->ap.kind], w->ap[0].m.n_items, (unsigned)c.fence_ok, w->n);
    fprintf(f, "  link: %u B to the companions, %u B back; %u refused frames; %u setpoints "
               "taken; %u command retries\n", (unsigned)m.bytes_out, (unsigned)m.bytes_in,
            (unsigned)(m.rx_refused + c.rx_refused), (unsigned)m.setpoints,
            (unsigned)c.cmd_retries);
    fprintf(f, "  modes: %u OFFBOARD/GUIDED entries (%u refused), %u offboard losses, %u "
               "failsafes, %u guided timeouts, %u autopilot reboots, %u heartbeat losses\n",
            (unsigned)m.entries, (unsigned)m.refused, (unsigned)m.lost, (unsigned)m.failsafes,
            (unsigned)m.timeouts, (unsigned)m.reboots, (unsigned)c.hb_lost);
    fprintf(f, "  companions: %u leaves, %u joins; %u steps on a stale position, %u before "
               "the first; %u setpoints held\n", (unsigned)c.leaves, (unsigned)c.joins,
            (unsigned)stale, (unsigned)no_pose, (unsigned)c.held);
    fprintf(r, "ap_kind = %d\nap_fence_items = %d\nap_fence_ok = %u\nap_entries = %u\n"
               "ap_offboard_lost = %u\nap_failsafes = %u\nap_leaves = %u\nap_joins = %u\n"
               "ap_held = %u\nap_stale_steps = %u\nap_rx_refused = %u\nap_setpoints = %u\n",
            sc->ap.kind, w->ap[0].m.n_items, (unsigned)c.fence_ok, (unsigned)m.entries,
            (unsigned)m.lost, (unsigned)m.failsafes, (unsigned)c.leaves, (unsigned)c.joins,
            (unsigned)c.held, (unsigned)stale, (unsigned)(m.rx_refused + c.rx_refused),
            (unsigned)m.setpoints);
    for (int i = 0; i < w->n; i++)
        for (int k = 0; k < w->ap[i].n_rec; k++) {
            const struct ap_rec *x = &w->ap[i].rec[k];
            int id = sc->uav[i].id;
            fprintf(f, "  UAV %d: its autopilot took control at t = %.1f s (segment %.1f .. "
                       "%.1f m); ", id, x->t_leave, (double)x->a, (double)x->b);
            if (x->t_join >= 0)
                fprintf(f, "rejoined at t = %.1f s; ", x->t_join);
            else
                fprintf(f, "not back by the end; ");
            if (x->t_full >= 0)
                fprintf(f, "UAVs %s covered its segment from t = %.1f s\n", x->by, x->t_full);
            else
                fprintf(f, "the others covered at most %.0f %% of its segment\n",
                        100.0 * x->best);
            fprintf(r, "ap_out_%d_%d_t = %.1f\n", id, k, x->t_leave);
            if (x->t_join >= 0)
                fprintf(r, "ap_out_%d_%d_back = %.1f\n", id, k, x->t_join);
            fprintf(r, "ap_out_%d_%d_covered = %.4f\n", id, k, x->best);
            if (x->t_full >= 0)
                fprintf(r, "ap_out_%d_%d_full = %.1f\n", id, k, x->t_full);
        }
    double cov = coverage(w);
    fprintf(r, "ap_coverage = %.6f\n", cov);
    const struct world *t = w->ap_twin;
    if (!t)
        return;
    struct area_window a, b;
    world_idle_window(w, &a);
    world_idle_window(t, &b);
    double tcov = coverage(t);
    fprintf(f, "Against the ideal run (the same scenario with kind = ideal):\n");
    fprintf(f, "  coverage: %.2f %% of the free cells seen (ideal %.2f %%)\n", 100.0 * cov,
            100.0 * tcov);
    if (a.samples && b.samples)
        fprintf(f, "  area idleness: max %.1f s (ideal %.1f s), time-average of max %.1f s "
                   "(ideal %.1f s), of mean %.1f s (ideal %.1f s)\n", a.peak, b.peak,
                a.avg_max, b.avg_max, a.avg_mean, b.avg_mean);
    fprintf(f, "  convergence after each disturbance, s: ");
    conv_list(w, f);
    fprintf(f, " (ideal: ");
    conv_list(t, f);
    fprintf(f, ")\n");
    fprintf(r, "ideal_coverage = %.6f\n", tcov);
    if (b.samples)
        fprintf(r, "ideal_hmax_peak = %.3f\nideal_hmax_avg = %.3f\nideal_hmean_avg = %.3f\n",
                b.peak, b.avg_max, b.avg_mean);
    if (t->n_dist > 0 && t->dist[0].conv >= 0)
        fprintf(r, "ideal_conv_0 = %.1f\n", t->dist[0].conv);
}

void world_set_ap_twin(struct world *w, const struct world *twin)
{
    w->ap_twin = twin;
}
