/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/bench_sim.c - `bench-sim`: the cost of the in-process swarm at
 * 10 Hz for N = 10 .. 65534 UAVs at a fixed density (one UAV per 1.5 m of a
 * back-and-forth path whose lanes are 2 c apart, Rcomm 2 m, beacons every
 * 500 ms), every N over the same steady-state window: WARM simulated
 * seconds of start-up are run and not measured, then REPS windows of WIN
 * simulated seconds each are measured, each twice in a row: once plain for
 * the wall time, once with the cycle counters for the time split.
 *
 * Columns (median over the windows, spread = slowest .. fastest window):
 *   x real      simulated seconds per wall second
 *   x CPU       simulated seconds per second of this process's CPU time
 *               (the machine may be shared: wall time then counts others)
 *   ns/UAV-tick wall time per UAV and tick
 *   core %      inside the firmware core: vigil_agent_rx, _step, _tx, _detect
 *   LCM %       memq publish + handle of the frame batches
 *   radio %     spatial index, range gating, fault draws, delivery queues
 *   metrics %   idleness, node visits, interferences, errors (measure())
 *   other %     the rest of a tick: events, delivery loop, vehicles, reading
 *               the agents' views
 *   KiB/UAV     heap in use (malloc) after the warm-up, per UAV
 *   fr/UAV-tick frames sent per UAV and tick; dl: deliveries
 *   LCM ns/fr   LCM time per frame in the harness; raw ns/fr: bare memq
 *               publish + handle of the same number of frames, with the same
 *               frames per message, in the same run, right after the window
 *
 * Time split: cycle counter reads around each core call and each phase
 * (host_sim/prof.h); the cost of a read is measured first and taken off
 * (one read per interval off the interval, two per interval off the total).
 *
 * Targets (exit 1 on a miss): core share >= 60 % at N = 1000; N = 65534 at
 * 1x real time or faster (median window, in process CPU time, so that other
 * jobs on a shared machine do not decide it; wall time is printed too).
 *
 * Radio models (radio.h), second table: the same swarm at N = 1000 with 16
 * buildings (1 m x 60 m walls between lanes, taller than any flight) under
 * each model: disk, disk + occlusion, path loss (tx -36 dBm: a beacon's
 * 50 % range is Rcomm = 2 m), path loss + occlusion, + Gilbert-Elliott,
 * + airtime (250 kbit/s, ALOHA), + carrier sense. All of them live at
 * once and take turns of TURN ticks through the same windows (disk,
 * occlusion, ..., disk, ...), so that a change in the machine's load
 * reaches every model alike rather than whichever ran at the time; each
 * window's CPU time is set against the disk's in the same window.
 * Columns: wall ns per UAV-tick (median window; in process CPU time too),
 * the radio's own ns per UAV-tick (cycle counters), deliveries per
 * UAV-tick, CPU time and radio time against the disk (median of the
 * windows' ratios), and the pairs whose distance the index checked and
 * the segment-building tests per UAV-tick. Target (exit 1 on a miss):
 * path loss + occlusion within 2x the disk's process CPU time per
 * UAV-tick (median window ratio). Instruction counts, which load does not
 * move, for docs/measurements.md: valgrind --tool=callgrind
 * --toggle-collect=world_tick bench-sim --only 1000 --no-raw --quick
 * --no-check --plain --model K, less the run with --model 0.
 *
 *   bench-sim [--quick] [--only N] [--no-raw] [--no-check] [--plain] [--no-models] [--model K]
 *
 * --plain: no cycle counter reads anywhere (the split columns are then 0
 * and the core target is not checked): for a cross-check under perf.
 */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <lcm/lcm.h>

#include "prof.h"
#include "scenario.h"
#include "world.h"
#include "vigil_batch_t.h"
#include "vigil/version.h"

#define SPACING 1.5 /* m of path per UAV: two neighbours in range at the start */
#define MAX_REPS 5
#define MIN_CLEAN 10 /* clean ticks the split needs; fewer: all ticks, marked * */

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double thread_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static size_t heap_in_use(void)
{
    struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
}

/* Seconds per prof_now() unit and the cost of one read, in units. */
static double prof_unit, prof_read;

static void prof_calibrate(void)
{
    double w0 = wall();
    uint64_t p0 = prof_now();
    while (wall() - w0 < 0.05)
        ;
    uint64_t p1 = prof_now();
    prof_unit = (wall() - w0) / (double)(p1 - p0);
    static volatile uint64_t sink;
    prof_read = 1e300; /* the cheapest of 20 rounds: others builds share the CPU */
    for (int r = 0; r < 20; r++) {
        uint64_t a = prof_now();
        for (int i = 0; i < 100000; i++)
            sink = prof_now();
        double c = (double)(prof_now() - a) / 1e5 + (double)(sink & 0u);
        if (c < prof_read)
            prof_read = c;
    }
}

static long raw_count;
static void on_raw(const lcm_recv_buf_t *rb, const char *c, const vigil_batch_t *m, void *u)
{
    (void)rb;
    (void)c;
    (void)u;
    raw_count += m->n;
}

/* Bare memq: `frames` frames of 60 bytes, `per` to a vigil_batch_t message,
 * published then handled as the harness does each tick. Returns s / frame. */
static double raw_memq(long frames, int per, int per_tick)
{
    lcm_t *l = lcm_create("memq://");
    vigil_batch_t_subscription_t *s = vigil_batch_t_subscribe(l, "VIGIL_TXB", on_raw, NULL);
    vigil_batch_t_subscription_set_queue_capacity(s, 0);
    static vigil_batch_t m;
    memset(&m, 0, sizeof m);
    for (int k = 0; k < 32; k++)
        m.len[k] = 60;
    if (per < 1)
        per = 1;
    if (per > 32)
        per = 32;
    if (per_tick < 1)
        per_tick = 1;
    raw_count = 0;
    long sent = 0, msgs = 0;
    double t0 = wall();
    while (sent < frames) {
        /* one tick: per_tick frames in messages of `per` */
        long tick_end = sent + per_tick;
        long pub = 0;
        while (sent < tick_end && sent < frames) {
            m.n = (int16_t)(tick_end - sent < per ? tick_end - sent : per);
            vigil_batch_t_publish(l, "VIGIL_TXB", &m);
            sent += m.n;
            pub++;
        }
        for (long k = 0; k < pub; k++)
            lcm_handle(l);
        msgs += pub;
    }
    double dt = wall() - t0;
    (void)msgs;
    lcm_destroy(l);
    return raw_count > 0 ? dt / (double)raw_count : 0.0;
}

static void make_scenario(struct sim_scenario *sc, int n, double duration)
{
    char err[256];
    const char *base = "[world]\nname = bench\n[area]\nrect = 0 0 10 10\n[uav]\nid = 1\nvmax = 1\n";
    if (sim_scenario_parse(sc, "bench", base, strlen(base), err, sizeof err) != 0) {
        fprintf(stderr, "bench-sim: %s\n", err);
        exit(1);
    }
    float c = 5.0f * tanf(0.39269908f), lane = 2.0f * c;
    double L = SPACING * n;
    int k = (int)ceil(sqrt(L / lane));
    if (k < 2)
        k = 2;
    if (2 * k > SIM_MAX_POINTS)
        k = SIM_MAX_POINTS / 2;
    float len = (float)(L / k);
    sc->n_pts = 0;
    for (int i = 0; i < k; i++) {
        float x = (float)i * lane, y0 = (i % 2) ? len : 0.0f, y1 = (i % 2) ? 0.0f : len;
        sc->pts[sc->n_pts][0] = x;
        sc->pts[sc->n_pts++][1] = y0;
        sc->pts[sc->n_pts][0] = x;
        sc->pts[sc->n_pts++][1] = y1;
    }
    sc->path_src = SIM_PATH_INLINE;
    sc->area = (struct sim_rect){ -c, -c, (float)(k - 1) * lane + c, len + c };
    sc->idle_cell = 4.0f;
    sc->sample = 10.0;
    sc->duration = duration;
    sc->n_uav = n;
    float Lp = (float)k * len + (float)(k - 1) * lane;
    struct vigil_rng r;
    vigil_rng_seed(&r, 7u, 1u);
    for (int i = 0; i < n; i++) {
        struct sim_uav *u = &sc->uav[i];
        memset(u, 0, sizeof *u);
        u->id = i + 1;
        u->vmax = 0.25f + 0.25f * vigil_rng_unit(&r);
        u->s = Lp * ((float)i + 0.5f) / (float)n;
        u->z = 5.0f;
    }
}

struct win {
    double wall;                  /* s */
    struct world_prof p;          /* counter deltas, clean ticks */
    struct world_prof all;        /* counter deltas, every tick */
    uint64_t frames, delivered, msgs;
    int dirty;                    /* ticks left out of the split (preempted) */
};

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ---- radio models: cost per UAV-tick of each at N = 1000 ---- */

struct model_case {
    const char *name;
    int model, occl, burst, csma;
    double bitrate;
};

/* One turn of `ticks` ticks of world w, its wall and process CPU time
 * (and radio counter units) added to *tw, *tc (*tr). */
static int model_turn(struct world *w, int32_t ticks, int prof, double *tw, double *tc, double *tr)
{
    world_set_prof(w, prof);
    uint64_t r0 = world_prof(w)->radio, t0 = world_prof(w)->n_tick;
    double a = wall(), c = cpu();
    for (int32_t k = 0; k < ticks; k++)
        if (world_tick(w) != 0) {
            fprintf(stderr, "bench-sim: %s\n", world_error(w));
            return 1;
        }
    *tc += cpu() - c;
    *tw += wall() - a;
    if (tr)
        *tr += (double)(world_prof(w)->radio - r0) - (double)(world_prof(w)->n_tick - t0) * prof_read;
    return 0;
}

#define NMC 7
#define TURN 10 /* ticks a model runs before the next one takes its turn */

static int models_bench(int quick, int check, int plain, int only_model)
{
    static const struct model_case mc[NMC] = {
        { "disk", 0, 0, 0, 0, 0 },
        { "disk + occlusion", 0, 1, 0, 0, 0 },
        { "path loss", 1, 0, 0, 0, 0 },
        { "path loss + occlusion", 1, 1, 0, 0, 0 },
        { "  + Gilbert-Elliott", 1, 1, 1, 0, 0 },
        { "  + airtime (ALOHA)", 1, 1, 1, 0, 250000.0 },
        { "  + carrier sense", 1, 1, 1, 1, 250000.0 },
    };
    const int n = 1000, reps = 3;
    const double warm = quick ? 5.0 : 10.0, win = quick ? 3.0 : 10.0;
    static struct sim_scenario sc[NMC];
    static struct world w[NMC];
    int act[NMC], na = 0;
    for (int m = 0; m < NMC; m++) {
        if (only_model >= 0 && m != only_model && m != 0)
            continue;
        make_scenario(&sc[m], n, warm + reps * win + 1.0);
        float c = 5.0f * tanf(0.39269908f), lane = 2.0f * c;
        float len = sc[m].area.y1 - c;
        sc[m].n_obst = 0;
        for (int k = 0; k < SIM_MAX_OBST && (float)(k + 1) * lane < sc[m].area.x1 - c; k++) {
            float x = ((float)k + 0.5f) * lane;
            sc[m].obst[sc[m].n_obst] = (struct sim_rect){ x - 0.5f, 0.1f * len, x + 0.5f, 0.9f * len };
            sc[m].obst_h[sc[m].n_obst++] = INFINITY;
        }
        sc[m].radio.model = mc[m].model;
        sc[m].radio.occlusion = mc[m].occl;
        sc[m].radio.tx_dbm = -36.0f;
        sc[m].radio.burst = mc[m].burst;
        sc[m].radio.p_gb = 0.01f;
        sc[m].radio.p_bg = 0.1f;
        sc[m].radio.loss_good = 0.0f;
        sc[m].radio.loss_bad = 1.0f;
        sc[m].radio.bitrate = mc[m].bitrate;
        sc[m].radio.csma = mc[m].csma;
        struct world_opts o = { .coop = 1, .suffix = "", .prof = 0 };
        if (world_init(&w[m], &sc[m], &o) != 0) {
            fprintf(stderr, "bench-sim: %s\n", world_error(&w[m]));
            return 1;
        }
        act[na++] = m;
    }
    int32_t wt = (int32_t)llround(warm * 1000.0 / sc[0].tick_ms);
    int32_t wn = (int32_t)llround(win * 1000.0 / sc[0].tick_ms);
    printf("\nradio models at N = %d (16 buildings between lanes; path loss: tx -36 dBm, a beacon's "
           "50 %% range = Rcomm 2 m);\nthe models take turns of %d ticks over the same windows "
           "(x disk: median over the %d windows of each window's CPU-time ratio):\n"
           "%-24s %12s %12s %10s %8s %8s %8s %9s %8s\n", n, TURN, reps, "model",
           "ns/UAV-tick", "CPU ns/UT", "radio ns/UT", "dl/UT", "x disk", "radio x", "pairs/UT",
           "walls/UT");
    /* Every model runs the same simulated windows, in turns of TURN ticks
     * (disk, model 1, ..., disk, ...): a change of the machine's load
     * then reaches all of them alike, instead of whichever model happened
     * to run at that time; the ratio to the disk is taken per window. */
    double sink = 0;
    for (int32_t k0 = 0; k0 < wt; k0 += TURN)
        for (int a = 0; a < na; a++)
            if (model_turn(&w[act[a]], wt - k0 < TURN ? wt - k0 : TURN, 0, &sink, &sink, NULL))
                return 1;
    double ws[NMC][MAX_REPS] = { { 0 } }, cs[NMC][MAX_REPS] = { { 0 } }, rs[NMC][MAX_REPS] = { { 0 } };
    uint64_t d0[NMC];
    for (int a = 0; a < na; a++)
        d0[act[a]] = world_radio(&w[act[a]])->st.delivered;
    for (int r = 0; r < reps; r++) {
        /* a window without the cycle counters for the times, then one
         * with them for the radio's share */
        for (int pass = 0; pass < 2; pass++)
            for (int32_t k0 = 0; k0 < wn; k0 += TURN)
                for (int a = 0; a < na; a++) {
                    int m = act[a];
                    int32_t t = wn - k0 < TURN ? wn - k0 : TURN;
                    if (pass == 0 ? model_turn(&w[m], t, 0, &ws[m][r], &cs[m][r], NULL)
                                  : model_turn(&w[m], t, !plain, &sink, &sink, &rs[m][r]))
                        return 1;
                }
    }
    double plocc = -1, unit = 1e9 / ((double)wn * n);
    for (int a = 0; a < na; a++) {
        int m = act[a];
        double wv[MAX_REPS], cv[MAX_REPS], rv[MAX_REPS], xv[MAX_REPS], xr[MAX_REPS];
        for (int r = 0; r < reps; r++) {
            wv[r] = ws[m][r] * unit;
            cv[r] = cs[m][r] * unit;
            rv[r] = rs[m][r] * prof_unit * unit;
            xv[r] = cs[0][r] > 0 ? cs[m][r] / cs[0][r] : 0.0;
            xr[r] = rs[0][r] > 0 ? rs[m][r] / rs[0][r] : 0.0;
        }
        qsort(wv, (size_t)reps, sizeof *wv, cmp_d);
        qsort(cv, (size_t)reps, sizeof *cv, cmp_d);
        qsort(rv, (size_t)reps, sizeof *rv, cmp_d);
        qsort(xv, (size_t)reps, sizeof *xv, cmp_d);
        qsort(xr, (size_t)reps, sizeof *xr, cmp_d);
        double dl = (double)(world_radio(&w[m])->st.delivered - d0[m]) / (2.0 * reps * wn * n);
        double ut = (double)world_ticks(&w[m]) * n;
        if (mc[m].model == 1 && mc[m].occl && !mc[m].burst && mc[m].bitrate == 0.0)
            plocc = xv[reps / 2];
        printf("%-24s %12.0f %12.0f %10.0f %8.3f %8.2f %8.2f %9.1f %8.2f\n", mc[m].name,
               wv[reps / 2], cv[reps / 2], plain ? 0.0 : rv[reps / 2], dl, xv[reps / 2],
               plain ? 0.0 : xr[reps / 2], (double)world_radio(&w[m])->st.pairs / ut,
               (double)world_radio(&w[m])->st.occl_tests / ut);
        fflush(stdout);
    }
    for (int a = 0; a < na; a++)
        world_free(&w[act[a]]);
    int fail = 0;
    if (check && plocc >= 0) {
        printf("target: path loss + occlusion within 2x the disk's cost per UAV-tick at N = %d "
               "(process CPU time, median window): %.2fx %s\n", n, plocc, plocc <= 2.0 ? "ok" : "MISSED");
        fail = plocc > 2.0;
    }
    return fail;
}

/* The usage on f, then exit: --help to stdout (0), a wrong command line
 * to stderr after the message naming what is wrong (2). */
static void usage(FILE *f, int status)
{
    fprintf(f, "usage: bench-sim [--quick] [--only N] [--no-raw] [--no-check] [--plain] "
               "[--no-models] [--model K]\n"
               "       bench-sim --help | --version\n"
               "  --only N   only the swarm of N UAVs (10, 100, 1000, 10000 or 65534)\n"
               "  --model K  only the radio model table, the disk and model K (0 .. %d)\n", NMC - 1);
    exit(status);
}

/* An integer in [lo, hi], or a usage error naming the option. */
static int int_arg(const char *opt, const char *s, long lo, long hi)
{
    char *e;
    long v = strtol(s, &e, 10);
    if (*s == '\0' || *e != '\0' || v < lo || v > hi) {
        fprintf(stderr, "bench-sim: %s '%s': expected an integer in %ld .. %ld\n", opt, s, lo, hi);
        usage(stderr, 2);
    }
    return (int)v;
}

int main(int argc, char **argv)
{
    int quick = 0, only = 0, noraw = 0, check = 1, plain = 0, nomodels = 0, only_model = -1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            usage(stdout, 0);
        else if (!strcmp(argv[i], "--version")) {
            printf("bench-sim %s\n", VIGIL_VERSION_STRING);
            return 0;
        } else if (!strcmp(argv[i], "--quick"))
            quick = 1;
        else if (!strcmp(argv[i], "--only") && i + 1 < argc)
            only = int_arg("--only", argv[++i], 1, 65534);
        else if (!strcmp(argv[i], "--no-raw"))
            noraw = 1;
        else if (!strcmp(argv[i], "--no-check"))
            check = 0;
        else if (!strcmp(argv[i], "--plain"))
            plain = 1; /* no cycle counters at all (to profile with perf) */
        else if (!strcmp(argv[i], "--no-models"))
            nomodels = 1;
        else if (!strcmp(argv[i], "--model") && i + 1 < argc)
            only_model = int_arg("--model", argv[++i], 0, NMC - 1); /* the disk and model K only, no main table */
        else {
            if (!strcmp(argv[i], "--only") || !strcmp(argv[i], "--model"))
                fprintf(stderr, "bench-sim: option '%s' needs a value\n", argv[i]);
            else
                fprintf(stderr, "bench-sim: unknown option '%s'\n", argv[i]);
            usage(stderr, 2);
        }
    }
    static const int ns[] = { 10, 100, 1000, 10000, 65534 };
    const int nns = (int)(sizeof ns / sizeof ns[0]);
    const double warm = quick ? 10.0 : 20.0, win = quick ? 3.0 : 10.0;
    const int reps = 3;
    prof_calibrate();
    printf("bench-sim: in-process swarm at 10 Hz over memq, fixed density (1 UAV per 1.5 m of "
           "path, Rcomm 2 m), beacons every 500 ms;\nevery N: %.0f s simulated warm-up, then "
           "%d x 2 windows of %.0f s simulated (median, spread = slowest..fastest window).\n"
           "cycle counter: %.2f ns per unit, %.1f ns per read (taken off)\n\n",
           warm, reps, win, prof_unit * 1e9, prof_read * prof_unit * 1e9);
    printf("%6s %7s %7s %19s %16s %6s %7s %9s %7s %8s %6s %6s %9s %9s %6s\n", "N", "x real", "x CPU",
           "ns/UAV-tick", "core%", "LCM%", "radio%", "metrics%", "other%", "KiB/UAV",
           "fr/UT", "dl/UT", "LCM ns/fr", "raw ns/fr", "clean%");
    int fail = 0;
    double core1000 = -1, x65534 = -1, x65534w = -1;
    for (int t = 0; t < nns; t++) {
        int n = ns[t];
        if ((only && n != only) || only_model >= 0) /* --model K: the model table only */
            continue;
        static struct sim_scenario sc;
        make_scenario(&sc, n, warm + 2 * reps * win + 1.0);
        static struct world w;
        struct world_opts o = { .coop = 1, .suffix = "", .prof = !plain };
        size_t heap0 = heap_in_use();
        if (world_init(&w, &sc, &o) != 0) {
            fprintf(stderr, "bench-sim: %s\n", world_error(&w));
            return 1;
        }
        int32_t wt = (int32_t)llround(warm * 1000.0 / sc.tick_ms);
        int32_t wn = (int32_t)llround(win * 1000.0 / sc.tick_ms);
        while (world_ticks(&w) < wt)
            if (world_tick(&w) != 0) {
                fprintf(stderr, "bench-sim: %s\n", world_error(&w));
                return 1;
            }
        double kib = (double)(heap_in_use() - heap0) / 1024.0 / n;
        struct win wv[MAX_REPS];
        double wall_off[MAX_REPS], cpu_off[MAX_REPS];
        for (int r = 0; r < reps; r++) {
            /* a window without the counters for the wall time, then one
             * with them for the split */
            world_set_prof(&w, 0);
            double tw = wall(), tc = cpu();
            for (int32_t k = 0; k < wn; k++)
                if (world_tick(&w) != 0) {
                    fprintf(stderr, "bench-sim: %s\n", world_error(&w));
                    return 1;
                }
            wall_off[r] = wall() - tw;
            cpu_off[r] = cpu() - tc;
            world_set_prof(&w, !plain);
            struct world_traffic tr0 = world_traffic(&w);
            uint64_t f0 = tr0.frames_out, d0 = world_radio(&w)->st.delivered, m0 = tr0.lcm_pub;
            memset(&wv[r].p, 0, sizeof wv[r].p);
            wv[r].dirty = 0;
            struct world_prof a0 = *world_prof(&w);
            double t0 = wall();
            for (int32_t k = 0; k < wn; k++) {
                /* a tick counts only if this thread ran all of it: its CPU
                 * time matches its cycle count (no other job got the CPU) */
                struct world_prof q = *world_prof(&w);
                double c0 = thread_cpu();
                if (world_tick(&w) != 0) {
                    fprintf(stderr, "bench-sim: %s\n", world_error(&w));
                    return 1;
                }
                double dc = thread_cpu() - c0, dw = (double)(world_prof(&w)->tick - q.tick) * prof_unit;
                if (dw - dc > 0.02 * dw + 5e-6) {
                    wv[r].dirty++;
                    continue;
                }
                wv[r].p.core += world_prof(&w)->core - q.core;
                wv[r].p.n_core += world_prof(&w)->n_core - q.n_core;
                wv[r].p.lcm += world_prof(&w)->lcm - q.lcm;
                wv[r].p.n_lcm += world_prof(&w)->n_lcm - q.n_lcm;
                wv[r].p.radio += world_prof(&w)->radio - q.radio;
                wv[r].p.metrics += world_prof(&w)->metrics - q.metrics;
                wv[r].p.tick += world_prof(&w)->tick - q.tick;
                wv[r].p.n_tick += world_prof(&w)->n_tick - q.n_tick;
            }
            wv[r].wall = wall() - t0;
            wv[r].all.core = world_prof(&w)->core - a0.core;
            wv[r].all.n_core = world_prof(&w)->n_core - a0.n_core;
            wv[r].all.lcm = world_prof(&w)->lcm - a0.lcm;
            wv[r].all.n_lcm = world_prof(&w)->n_lcm - a0.n_lcm;
            wv[r].all.radio = world_prof(&w)->radio - a0.radio;
            wv[r].all.metrics = world_prof(&w)->metrics - a0.metrics;
            wv[r].all.tick = world_prof(&w)->tick - a0.tick;
            wv[r].all.n_tick = world_prof(&w)->n_tick - a0.n_tick;
            wv[r].frames = world_traffic(&w).frames_out - f0;
            wv[r].delivered = world_radio(&w)->st.delivered - d0;
            wv[r].msgs = world_traffic(&w).lcm_pub - m0;
        }
        /* wall figures from the plain windows; the split from the clean
         * ticks of the counted windows (core share's range over windows) */
        double nsut[MAX_REPS], xr[MAX_REPS], xc[MAX_REPS];
        double sh[5] = { 0 }, total = 0, cmin = 1, cmax = 0;
        uint64_t frames = 0, deliv = 0, msgs = 0, clean = 0, lcm_n = 0;
        int dirty = 0;
        /* too few clean ticks (a heavily shared machine): every tick, the
         * preempted time then spread over the phases in proportion (in
         * expectation), so the split is noisier but not biased; marked * */
        uint64_t nclean = 0;
        for (int r = 0; r < reps; r++)
            nclean += wv[r].p.n_tick;
        int use_all = nclean < MIN_CLEAN;
        for (int r = 0; r < reps; r++) {
            const struct world_prof *p = use_all ? &wv[r].all : &wv[r].p;
            double nt = (double)p->n_tick;
            double reads = 2.0 * (double)(p->n_core + p->n_lcm) + 4.0 * nt;
            nsut[r] = wall_off[r] * 1e9 / ((double)wn * n);
            xr[r] = win / wall_off[r];
            xc[r] = win / cpu_off[r];
            double t = (double)p->tick - reads * prof_read;
            double c = (double)p->core - (double)p->n_core * prof_read;
            sh[0] += c;
            sh[1] += (double)p->lcm - (double)p->n_lcm * prof_read;
            sh[2] += (double)p->radio - nt * prof_read;
            sh[3] += (double)p->metrics - nt * prof_read;
            total += t;
            if (t > 0) {
                cmin = c / t < cmin ? c / t : cmin;
                cmax = c / t > cmax ? c / t : cmax;
            }
            clean += wv[r].p.n_tick;
            dirty += wv[r].dirty;
            frames += wv[r].frames;
            deliv += wv[r].delivered;
            msgs += wv[r].msgs;
        }
        (void)lcm_n;
        if (total <= 0)
            total = 1;
        sh[4] = total - sh[0] - sh[1] - sh[2] - sh[3];
        double lcm_s = use_all ? sh[1] * prof_unit
                               : sh[1] * prof_unit * (double)(clean + dirty) / (double)(clean ? clean : 1);
        double sn[MAX_REPS], sx[MAX_REPS];
        memcpy(sn, nsut, sizeof sn);
        memcpy(sx, xr, sizeof sx);
        qsort(sn, (size_t)reps, sizeof *sn, cmp_d);
        qsort(sx, (size_t)reps, sizeof *sx, cmp_d);
        qsort(xc, (size_t)reps, sizeof *xc, cmp_d);
        double raw = 0;
        if (!noraw && frames > 0) {
            long per_tick = (long)(frames / ((uint64_t)reps * (uint64_t)wn));
            int per = msgs ? (int)((frames + msgs - 1) / msgs) : 1;
            /* best of 3: the first run also pays LCM's and malloc's warm-up */
            for (int k = 0; k < 3; k++) {
                double x = raw_memq((long)(frames / (uint64_t)reps), per, (int)per_tick);
                if (k == 0 || x < raw)
                    raw = x;
            }
        }
        char spread[40];
        snprintf(spread, sizeof spread, "%.0f (%.0f..%.0f)", sn[reps / 2], sn[reps - 1], sn[0]);
        double ut = (double)reps * wn * n;
        char cs[24];
        snprintf(cs, sizeof cs, "%.1f (%.0f..%.0f)", 100 * sh[0] / total, 100 * cmin, 100 * cmax);
        char cl[16];
        snprintf(cl, sizeof cl, "%.0f%s",
                 clean + (uint64_t)dirty ? 100.0 * (double)clean / (double)(clean + (uint64_t)dirty)
                                         : 0.0, use_all ? "*" : "");
        printf("%6d %7.2f %7.2f %19s %16s %6.1f %7.1f %9.1f %7.1f %8.1f %6.3f %6.3f %9.0f %9.0f %6s\n",
               n, sx[reps / 2], xc[reps / 2], spread, cs, 100 * sh[1] / total,
               100 * sh[2] / total, 100 * sh[3] / total, 100 * sh[4] / total, kib,
               frames / ut, deliv / ut, frames ? lcm_s * 1e9 / (double)frames : 0.0, raw * 1e9,
               cl);
        fflush(stdout);
        if (n == 1000 && !plain)
            core1000 = sh[0] / total;
        if (n == 65534) {
            x65534 = xc[reps / 2];
            x65534w = sx[reps / 2];
        }
        world_free(&w);
    }
    printf("\nsizeof(struct vigil_agent) = %zu bytes; fr/UT, dl/UT: frames sent and deliveries "
           "per UAV-tick;\nclean%%: counted ticks this thread ran whole, the split's sample (*: "
           "fewer than %d, so every tick).\n", sizeof(struct vigil_agent), MIN_CLEAN);
    if (check) {
        if (core1000 >= 0) {
            printf("target: core share at N = 1000 >= 60 %%: %.1f %% %s\n", 100 * core1000,
                   core1000 >= 0.6 ? "ok" : "MISSED");
            fail |= core1000 < 0.6;
        }
        if (x65534 >= 0) {
            printf("target: N = 65534 at >= 1x real time (process CPU time; wall clock "
                   "%.2fx): %.2fx %s\n", x65534w, x65534, x65534 >= 1.0 ? "ok" : "MISSED");
            fail |= x65534 < 1.0;
        }
    }
    if (!nomodels && (!only || only == 1000))
        fail |= models_bench(quick, check, plain, only_model);
    return fail ? 1 : 0;
}
