/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world.c - a run's set-up, its tick in the order of world.h, the
 * run loop and the checked close of its files; the steps are in the other
 * world_*.c files (world_int.h).
 */
#include "world.h"

#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "outfile.h"
#include "qemu_bridge.h"
#include "respond.h"

/* The area idleness window ([metrics] warmup). auto: the first patrol
 * sweep, 2 L / sum v of the starting team (eq. 15), or a tenth of the
 * run if longer: every cell starts idle since t = 0. 0 or -1 (errmsg). */
static int world_set_warmup(struct world *w, double dur)
{
    const struct sim_scenario *sc = w->sc;
    if (sc->warmup_rule == SIM_WARMUP_FIRST_VISIT) {
        w->warmup = -1.0;
        area_idle_rule(&w->area, 1, 0.0);
        return 0;
    }
    if (sc->warmup_rule == SIM_WARMUP_SECONDS) {
        w->warmup = sc->warmup;
    } else {
        double sumv = 0;
        for (int i = 0; i < w->n; i++)
            if (sc->uav[i].join <= 0.0)
                sumv += sc->uav[i].vmax;
        double t = sumv > 0 ? 2.0 * w->L / sumv : 0;
        double tenth = 0.1 * (double)w->nticks * sc->tick_ms / 1000.0;
        w->warmup = t > tenth ? t : tenth;
    }
    if (sc->warmup_rule == SIM_WARMUP_SECONDS && !(w->warmup < dur)) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [metrics] warmup = %g s: not before the "
                 "end of the run (%g s)", sc->file, w->warmup, dur);
        return -1;
    }
    area_idle_rule(&w->area, 0, w->warmup);
    return 0;
}

int world_init(struct world *w, const struct sim_scenario *sc,
               const struct world_opts *o)
{
    memset(w, 0, sizeof *w);
#if defined(M_TRIM_THRESHOLD) && !defined(SIM_NO_MALLOPT) /* -DSIM_NO_MALLOPT: to measure without */
    /* glibc: lcm_handle frees each decoded message; with the default trim
     * threshold that free gave memory back (brk, TLB flush) and the next
     * message faulted it in again, every tick. Keep 64 MiB of free heap. */
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, 1 << 20);
#endif
    w->sc = sc;
    w->o = *o;
    char err[256];
    if (sim_build_path(sc, &w->path, &w->q, err, sizeof err) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s", err);
        return -1;
    }
    w->grid = sc->mission == 2;
    w->t_cover = -1.0;
    w->L = w->grid ? 0.0f : vigil_path_length(&w->path);
    w->c = sim_radius(sc, sc->z);
    w->n = sc->n_uav;
    w->u = calloc((size_t)w->n, sizeof *w->u);
    w->agents = o->remote ? NULL : calloc((size_t)w->n, sizeof *w->agents);
    if (!o->remote && !w->agents)
        return -1;
    w->pos = calloc((size_t)w->n, sizeof *w->pos);
    w->live = calloc((size_t)w->n, 1);
    w->slot_of = malloc(65536 * sizeof *w->slot_of);
    if (!w->u || !w->pos || !w->live || !w->slot_of)
        return -1;
    for (int i = 0; i < 65536; i++)
        w->slot_of[i] = -1;
    for (int i = 0; i < w->n; i++) {
        w->slot_of[sc->uav[i].id] = (int32_t)i;
        w->u[i].vmax = sc->uav[i].vmax;
        w->u[i].ag = w->agents ? &w->agents[i] : NULL;
        w->u[i].gcell = -1;
        w->u[i].shard = -1;
        w->u[i].t_done = -1.0;
        for (int e = 0; e < SIM_MAX_INTRUDERS; e++)
            w->u[i].t_know[e] = -1.0;
    }
    if (sc->ap.kind != SIM_AP_NONE && world_ap_open(w) != 0)
        return -1;
    /* --distributed: the vigil-nodes own the emulators of their UAVs */
    for (int i = 0; o->target && o->coop && !o->remote && i < w->n; i++)
        if (qb_selected(o->target, sc->uav[i].id) &&
            !(w->u[i].qb = qb_new(o->target, sc->uav[i].id, o->outdir)))
            return -1;
    for (int k = 0; o->target && k < o->target->n_ids; k++)
        if (o->target->ids[k] > 65534 || w->slot_of[o->target->ids[k]] < 0) {
            snprintf(w->errmsg, sizeof w->errmsg, "--target: %s has no UAV %d", sc->file,
                     o->target->ids[k]);
            return -1;
        }
    if (world_radio_open(w) != 0)
        return -1;
    double dur = o->duration > 0 ? o->duration : sc->duration;
    double ticks = dur * 1000.0 / sc->tick_ms;
    if (!(ticks >= 1.0) || ticks > 2147483647.0) {
        snprintf(w->errmsg, sizeof w->errmsg,
                 "%s: [world] duration: %.0f s at tick %d ms is %.3g ticks (1 .. 2^31 - 1)",
                 sc->file, dur, (int)sc->tick_ms, ticks);
        return -1;
    }
    w->nticks = (int32_t)llround(ticks);
    w->sample_ticks = (int)llround(sc->sample * 1000.0 / sc->tick_ms);
    if (w->sample_ticks < 1)
        w->sample_ticks = 1;
    if ((w->grid ? area_idle_init_grid(&w->area, sc) : area_idle_init(&w->area, sc)) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "%s: [area]: no free cell", sc->file);
        return -1;
    }
    if (world_set_warmup(w, dur) != 0)
        return -1;
    if (path_idle_init(&w->pidle, w->grid ? 1.0f : w->L, 0.25f) != 0)
        return -1;
    if (w->grid) {
        w->gvisits = calloc((size_t)(sc->grid.w * sc->grid.h), sizeof *w->gvisits);
        if (!w->gvisits)
            return -1;
    }
    w->n_nodes = (int)ceilf(w->L / (w->c > 0.1f ? w->c : 0.1f)) + 1;
    if (node_idle_init(&w->nodes, w->L, w->n_nodes) != 0 || interf_init(&w->itf, w->n) != 0)
        return -1;
    for (int i = 0; i < sc->n_ev; i++)
        if (sc->ev[i].kind == SIM_EV_INTRUDER) {
            if (w->n_in == SIM_MAX_INTRUDERS) {
                snprintf(w->errmsg, sizeof w->errmsg, "%s:%d: [event] kind: more than %d "
                         "intruder events", sc->file, sc->ev[i].line, SIM_MAX_INTRUDERS);
                return -1;
            }
            struct intruder *in = &w->in[w->n_in++];
            in->id = sc->ev[i].intruder;
            in->x = sc->ev[i].x;
            in->y = sc->ev[i].y;
            in->t_appear = sc->ev[i].at;
            in->t_detect = -1;
            in->t_all = -1;
        }
    world_add_dist(w, 0, 0); /* the start */
    if (world_lcm_open(w) != 0)
        return -1;
    w->sv = calloc((size_t)w->n, sizeof *w->sv);
    if (!w->sv)
        return -1;
    if (o->outdir && world_psim_files(w) && psim_open(w) != 0)
        return -1;
    if (o->outdir) {
        char p[512];
        if (world_vigil_files(w)) {
            snprintf(p, sizeof p, "%s/tracks%s.csv", o->outdir, o->suffix);
            w->f_tracks = fopen(p, "w");
            if (w->f_tracks) {
                snprintf(p, sizeof p, "%s/idleness%s.csv", o->outdir, o->suffix);
                w->f_idle = fopen(p, "w");
            }
            if (w->f_idle) {
                snprintf(p, sizeof p, "%s/events%s.csv", o->outdir, o->suffix);
                w->f_events = fopen(p, "w");
            }
            if (!w->f_tracks || !w->f_idle || !w->f_events) { /* p: the file that failed */
                snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s: %s", p,
                         strerror(errno));
                return -1;
            }
            fprintf(w->f_tracks, "t;id;alive;x;y;z;s;a;b;dir;known\n");
            fprintf(w->f_idle, "Time;Robot;Node;Idleness;Interferences\n");
            fprintf(w->f_events, "t;kind;uav;intruder;x;y;speed\n");
        }
        if (o->write_log) {
            snprintf(p, sizeof p, "%s/vigil%s.lcmlog", o->outdir, o->suffix);
            w->log = lcm_eventlog_create(p, "w");
            if (!w->log) {
                snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s: %s", p, strerror(errno));
                return -1;
            }
        }
    }
    return world_respond_open(w);
}

int world_close_outputs(struct world *w)
{
    int rc = 0;
    char p[700];
    const char *dir = w->o.outdir ? w->o.outdir : ".", *sfx = w->o.suffix ? w->o.suffix : "";
    if (respond_close_outputs(&w->resp) != 0)
        rc = -1;
    snprintf(p, sizeof p, "%s/tracks%s.csv", dir, sfx);
    if (sim_close_file(w->f_tracks, p) != 0)
        rc = -1;
    w->f_tracks = NULL;
    snprintf(p, sizeof p, "%s/idleness%s.csv", dir, sfx);
    if (sim_close_file(w->f_idle, p) != 0)
        rc = -1;
    w->f_idle = NULL;
    if (psim_close(&w->psim) != 0)
        rc = -1;
    snprintf(p, sizeof p, "%s/events%s.csv", dir, sfx);
    if (sim_close_file(w->f_events, p) != 0)
        rc = -1;
    w->f_events = NULL;
    if (w->log) {
        /* lcm_eventlog_destroy() closes without a result: flush its FILE
         * (eventlog.h makes it public) and look at the error flag first */
        snprintf(p, sizeof p, "%s/vigil%s.lcmlog", dir, sfx);
        errno = 0;
        int bad = fflush(w->log->f) != 0 || ferror(w->log->f);
        int e = errno;
        lcm_eventlog_destroy(w->log);
        w->log = NULL;
        if (bad || w->log_write_err) {
            fprintf(stderr, "vigil-sim: writing %s failed: %s (%llu events not written)\n", p,
                    e ? strerror(e) : "write error", (unsigned long long)w->log_write_err);
            rc = -1;
        }
    }
    /* emulated UAVs (qemu_bridge.h): their statistics go to target.txt */
    FILE *tf = NULL;
    int tf_bad = 0;
    snprintf(p, sizeof p, "%s/target.txt", dir);
    for (int i = 0; w->u && i < w->n; i++)
        if (w->u[i].qb) {
            if (!tf && !tf_bad && w->o.outdir) {
                tf = fopen(p, "w");
                if (!tf) {
                    fprintf(stderr, "vigil-sim: cannot create %s: %s\n", p, strerror(errno));
                    tf_bad = 1;
                    rc = -1;
                }
            }
            qb_close(w->u[i].qb, tf, w->sc->tick_ms);
            w->u[i].qb = NULL;
        }
    if (sim_close_file(tf, p) != 0)
        rc = -1;
    return rc;
}

void world_free(struct world *w)
{
    /* after a successful run they are closed already; on an error path a
     * failed close is still named, the run has failed anyway */
    (void)world_close_outputs(w);
    respond_free(&w->resp);
    world_ap_close(w);
    world_lcm_close(w);
    free(w->sv);
    for (int i = 0; w->u && i < w->n; i++)
        free(w->u[i].stx);
    free(w->u);
    free(w->agents);
    free(w->pos);
    free(w->live);
    free(w->slot_of);
    node_idle_free(&w->nodes);
    interf_free(&w->itf);
    free(w->gvisits);
    free(w->smp);
    free(w->dist);
    radio_free(&w->radio);
    tamper_free(&w->tamper);
    free(w->ids);
    free(w->tev);
    area_idle_free(&w->area);
    path_idle_free(&w->pidle);
    memset(w, 0, sizeof *w);
}

int world_tick(struct world *w)
{
    uint64_t p0 = w->o.prof ? prof_now() : 0;
    if (world_apply_events(w) != 0 || world_deliver(w) != 0 || world_detect(w) != 0)
        return -1;
    if ((w->o.remote ? world_step_remote(w) : world_step_local(w)) != 0)
        return -1;
    world_respond_tick(w);
    world_log_tx(w);
    uint64_t p1 = w->o.prof ? prof_now() : 0;
    if (world_radio_gate(w) != 0)
        return -1;
    if (w->o.prof)
        w->prof.radio += prof_now() - p1;
    world_fly(w);
    uint64_t p2 = w->o.prof ? prof_now() : 0;
    world_measure(w);
    w->tick++;
    if (w->o.prof) {
        uint64_t p3 = prof_now();
        w->prof.metrics += p3 - p2;
        w->prof.tick += p3 - p0;
        w->prof.n_tick++;
    }
    return 0;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int world_run(struct world *w)
{
    double t0 = wall_now(), last = t0;
    /* A terminal gets one line redrawn every 0.25 s; a pipe or a file gets
     * a line every WORLD_PROGRESS_S s (tests follow a run's simulated time
     * through it). Time-based: one clock read per tick (vDSO, tens of ns),
     * so a slow dense run reports as often as a fast one. */
    int tty = isatty(2), shown = 0;
    double every = tty ? 0.25 : WORLD_PROGRESS_S;
    while (w->tick < w->nticks) {
        if (world_tick(w) != 0)
            return -1;
        if (w->o.progress) {
            double now = wall_now();
            if (now - last > every) {
                last = now;
                shown = tty;
                double sim = world_tick_s(w, w->tick), total = world_tick_s(w, w->nticks);
                double x = sim / (now - t0);
                fprintf(stderr, "%s%s%s: t = %.0f / %.0f s, %.3gx real time, ETA %.0f s%s",
                        tty ? "\r  " : "vigil-sim: ", w->sc->name, w->o.suffix, sim, total, x,
                        (total - sim) / x, tty ? "   " : "\n");
            }
        }
    }
    if (shown)
        fprintf(stderr, "\r%78s\r", "");
    return 0;
}

const char *world_error(const struct world *w)
{
    return w->errmsg;
}

int32_t world_ticks(const struct world *w)
{
    return w->tick;
}

int32_t world_length(const struct world *w)
{
    return w->nticks;
}

double world_duration(const struct world *w)
{
    return (double)w->nticks * w->sc->tick_ms / 1000.0;
}

const struct radio *world_radio(const struct world *w)
{
    return &w->radio;
}

const struct world_prof *world_prof(const struct world *w)
{
    return &w->prof;
}

void world_set_prof(struct world *w, int on)
{
    w->o.prof = on;
}

struct world_traffic world_traffic(const struct world *w)
{
    struct world_traffic t = { w->frames_out, w->memq_pub, w->memq_handled, w->log_events };
    return t;
}

void world_set_twin(struct world *w, const struct world *twin)
{
    w->twin = twin;
}
