/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/output_psim.c - patrolling_sim's monitor files; see output_psim.h.
 * Columns, names, separators and number formats are those of the monitor
 * of patrolling_sim (github.com/davidbsp/patrolling_sim, src/monitor.cpp);
 * docs/outputs.md says where the definitions differ. */
#include "output_psim.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "outfile.h"
#include "world.h"

void psim_rel(const struct world *w, char *out, size_t cap)
{
    unsigned long long seed = (unsigned long long)w->sc->seed;
    snprintf(out, cap, "results/%s_%d/vigil%s/vigil-sim/%08llu_%06llu", w->sc->name, w->n,
             w->o.coop ? "" : "_noncoop", (seed / 1000000ull) % 100000000ull,
             seed % 1000000ull);
}

/* mkdir -p of the folders of path's prefix up to its last '/'. */
static int mkdirs_of(char *path)
{
    for (char *p = path + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        int r = mkdir(path, 0777);
        int e = errno;
        *p = '/';
        if (r != 0 && e != EEXIST)
            return -1;
    }
    return 0;
}

static FILE *open_as(struct world *w, const char *suffix, const char *mode)
{
    char p[700];
    snprintf(p, sizeof p, "%s%s", w->psim.stem, suffix);
    FILE *f = fopen(p, mode);
    if (!f)
        snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s: %s", p, strerror(errno));
    return f;
}

int psim_open(struct world *w)
{
    struct psim_out *p = &w->psim;
    char rel[400];
    psim_rel(w, rel, sizeof rel);
    snprintf(p->stem, sizeof p->stem, "%s/%s", w->o.outdir, rel);
    if (mkdirs_of(p->stem) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "cannot create the folders of %s: %s", p->stem,
                 strerror(errno));
        return -1;
    }
    p->on = 1;
    if (!(p->idl = open_as(w, "_idleness.csv", "w")) ||
        !(p->tres = open_as(w, "_timeresults.csv", "w")) ||
        !(p->rep = open_as(w, "_results.txt", "w")))
        return -1;
    fprintf(p->idl, "Time;Robot;Node;Idleness;Interferences\n");
    fprintf(p->tres, "Time;Idleness min;Idleness avg;Idleness stddev;Idleness max;"
                     "Interferences\n");
    char ex[700];
    snprintf(ex, sizeof ex, "%s/experiments.txt", w->o.outdir);
    FILE *f = fopen(ex, "a");
    if (!f) {
        snprintf(w->errmsg, sizeof w->errmsg, "cannot create %s: %s", ex, strerror(errno));
        return -1;
    }
    fprintf(f, "%s\n", rel);
    if (sim_close_file(f, ex) != 0) {
        snprintf(w->errmsg, sizeof w->errmsg, "writing %s failed", ex);
        return -1;
    }
    return 0;
}

void psim_interval(struct world *w, int i, int k, double h, double t)
{
    if (w->psim.idl)
        fprintf(w->psim.idl, "%.1f;%d;%d;%.1f;%d\n", t, i, k, h, (int)w->itf.count);
}

/* patrolling_sim's number_of_visits of node k: -1 before the first visit,
 * then the intervals. */
static long psim_visits(const struct node_idle *m, int k)
{
    return (long)m->visits[k] - 1;
}

/* One block of _results.txt (patrolling_sim's write_results). */
static void report_block(struct world *w, double t)
{
    const struct node_idle *m = &w->nodes;
    FILE *f = w->psim.rep;
    double *ws = malloc((size_t)m->n * sizeof *ws);
    if (!ws)
        return;
    struct node_stats st;
    node_idle_stats(m, &st, ws);
    free(ws);
    fprintf(f, "\nComplete Patrol Cycles:\t%u\n\n", (unsigned)st.cycles);
    fprintf(f, "Vertex\tAvg Idl\tStdDev Idl\t#Visits\n");
    long tot = 0;
    for (int k = 0; k < m->n; k++) {
        long v = psim_visits(m, k);
        double n = v > 0 ? (double)v : 0.0, avg = n > 0 ? m->sum[k] / n : 0.0;
        double var = n > 0 ? m->sq[k] / n - avg * avg : 0.0;
        fprintf(f, "%u\t%.1f\t%.1f\t%ld\n", (unsigned)k, avg, var > 0 ? sqrt(var) : 0.0, v);
        tot += v;
    }
    fprintf(f, "\nNode idleness\n");
    fprintf(f, "   worst_avg_idleness (graph) = %.1f\n", st.worst_avg);
    fprintf(f, "   avg_idleness (graph) = %.1f\n", st.avg_avg);
    fprintf(f, "   median_idleness (graph) = %.1f\n", st.median_avg);
    fprintf(f, "   stddev_idleness (graph) = %.1f\n", st.std_avg);
    fprintf(f, "\nGlobal idleness\n");
    fprintf(f, "   min = %.1f\n", st.gmin);
    fprintf(f, "   avg = %.1f\n", st.gavg);
    fprintf(f, "   stddev = %.1f\n", st.gstd);
    fprintf(f, "   max = %.1f\n", st.gmax);
    unsigned itf = (unsigned)w->itf.count;
    fprintf(f, "\nInterferences\t%u\nInterference rate\t%.2f\nVisits\t%ld\n"
               "Avg visits per node\t%.1f\nTime Elapsed\t%.1f\nReal Time Elapsed\t%.1f\n"
               "Comm delay: %.2f\n",
            itf, t > 0 ? (double)itf / t * 60.0 : 0.0, tot, (double)tot / m->n, t, 0.0,
            (double)w->sc->radio.delay * w->sc->tick_ms / 1000.0);
    for (int k = 0; k < 160; k++)
        fputc('-', f);
    fprintf(f, "\n\n\n");
}

void psim_tick(struct world *w, double t)
{
    struct psim_out *p = &w->psim;
    const struct node_idle *m = &w->nodes;
    if (m->visits_all != p->seen) {
        p->seen = m->visits_all;
        uint32_t c = UINT32_MAX;
        for (int k = 0; k < m->n; k++) {
            uint32_t iv = m->visits[k] ? m->visits[k] - 1u : 0u;
            if (iv < c)
                c = iv;
        }
        if (m->n > 1 && c > p->cycles) {
            p->cycles = c;
            report_block(w, t);
        }
    }
    if (t - p->last_report > PSIM_REPORT_S) {
        p->last_report = t;
        double n = (double)m->intervals, avg = n > 0 ? m->gsum / n : 0.0;
        double var = n > 0 ? m->gsq / n - avg * avg : 0.0;
        fprintf(p->tres, "%.1f;%.1f;%.1f;%.1f;%.1f;%d\n", t, n > 0 ? m->gmin : 0.0, avg,
                var > 0 ? sqrt(var) : 0.0, n > 0 ? m->gmax : 0.0, (int)w->itf.count);
    }
}

void psim_finish(struct world *w)
{
    struct psim_out *p = &w->psim;
    if (!p->on || p->info)
        return;
    if (!(p->info = open_as(w, "_info.csv", "w"))) {
        fprintf(stderr, "vigil-sim: %s\n", w->errmsg);
        p->bad = 1;
        return;
    }
    const struct node_idle *m = &w->nodes;
    double t = world_tick_s(w, w->tick);
    long tot = 0;
    for (int k = 0; k < m->n; k++)
        tot += psim_visits(m, k);
    double n = (double)m->intervals, avg = n > 0 ? m->gsum / n : 0.0;
    double var = n > 0 ? m->gsq / n - avg * avg : 0.0;
    char rel[400];
    psim_rel(w, rel, sizeof rel);
    const char *stamp = strrchr(rel, '/') + 1;
    uint32_t c = UINT32_MAX;
    for (int k = 0; k < m->n; k++) {
        uint32_t iv = m->visits[k] ? m->visits[k] - 1u : 0u;
        c = iv < c ? iv : c;
    }
    /* map;teamsize;initial_positions;goal_reached_wait;comm_delay;nav_mod;
     * algorithm;algparams;hostname;date;duration;real_duration;
     * interferences;termination;min;avg;stddev;max;interference rate;
     * visits;visits per node;complete patrol cycles */
    fprintf(p->info, "%s;%d;%s;%.1f;%.2f;%s;%s;%s;%s;%s;%.1f;%.1f;%d;%s;%.1f;%.1f;%.1f;%.1f;"
                     "%.2f;%ld;%.1f;%d\n",
            w->sc->name, w->n, "default", 0.0,
            (double)w->sc->radio.delay * w->sc->tick_ms / 1000.0, "vigil-sim",
            w->o.coop ? "vigil" : "vigil_noncoop", "", "vigil-sim", stamp, t, 0.0,
            (int)w->itf.count, "TIMEOUT", n > 0 ? m->gmin : 0.0, avg, var > 0 ? sqrt(var) : 0.0,
            n > 0 ? m->gmax : 0.0, t > 0 ? (double)w->itf.count / t * 60.0 : 0.0, tot,
            m->n ? (double)tot / m->n : 0.0, m->n > 1 ? (int)c : 0);
}

int psim_close(struct psim_out *p)
{
    static const char *const sfx[4] = { "_idleness.csv", "_timeresults.csv", "_results.txt",
                                        "_info.csv" };
    FILE **f[4] = { &p->idl, &p->tres, &p->rep, &p->info };
    int rc = p->bad ? -1 : 0;
    p->bad = 0;
    for (int k = 0; k < 4; k++) {
        char path[700];
        snprintf(path, sizeof path, "%s%s", p->stem, sfx[k]);
        if (sim_close_file(*f[k], path) != 0)
            rc = -1;
        *f[k] = NULL;
    }
    return rc;
}
