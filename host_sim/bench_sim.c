/*
 * host_sim/bench_sim.c - `bench-sim`: swarm throughput in-process at 10 Hz
 * for N = 10, 100, 1000, 10000 UAVs at a fixed density (one UAV per 1.5 m of
 * a back-and-forth path whose lanes are 2 c apart, Rcomm 2 m), against the
 * raw LCM memq publish + handle rate for the same number of messages.
 *
 * Columns: simulated seconds per wall second; frames sent (each is one
 * memq message) and delivered per wall second; raw memq rate for the same
 * message count; ratio of the harness's message rate to the raw rate;
 * radio gating cost per UAV and tick (flat in N means linear per tick).
 *
 *   bench-sim [--quick] [--only N] [--no-raw]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <lcm/lcm.h>

#include "scenario.h"
#include "world.h"
#include "vigil_frame_t.h"

#define SPACING 1.5 /* m of path per UAV: two neighbours in range at the start */

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static long raw_count;
static void on_raw(const lcm_recv_buf_t *rb, const char *c, const vigil_frame_t *m, void *u)
{
    (void)rb;
    (void)c;
    (void)u;
    raw_count += m->len > 0;
}

/* Raw memq: publish `n` frame messages (55-byte payload, like a beacon) and
 * handle each, in batches like the harness does per tick. Returns msgs/s. */
static double raw_memq(long n, int batch)
{
    lcm_t *l = lcm_create("memq://");
    vigil_frame_t_subscription_t *s = vigil_frame_t_subscribe(l, "VIGIL_TX", on_raw, NULL);
    vigil_frame_t_subscription_set_queue_capacity(s, 0);
    vigil_frame_t m;
    memset(&m, 0, sizeof m);
    m.len = 60;
    raw_count = 0;
    double t0 = wall();
    for (long k = 0; k < n;) {
        for (int b = 0; b < batch && k < n; b++, k++) {
            m.tick = (int32_t)k;
            vigil_frame_t_publish(l, "VIGIL_TX", &m);
        }
        while (raw_count < k)
            lcm_handle(l);
    }
    double dt = wall() - t0;
    lcm_destroy(l);
    return raw_count / dt;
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

int main(int argc, char **argv)
{
    int quick = 0, only = 0, noraw = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick"))
            quick = 1;
        else if (!strcmp(argv[i], "--only") && i + 1 < argc)
            only = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--no-raw"))
            noraw = 1;
    }
    static const int ns[] = { 10, 100, 1000, 10000 };
    static const double durs[] = { 1200, 600, 120, 20 };
    printf("bench-sim: in-process swarm at 10 Hz over memq, fixed density (1 UAV per 1.5 m "
           "of path, Rcomm 2 m), beacons every 500 ms\n\n");
    printf("%6s %7s %9s %10s %12s %11s %10s %12s %6s %9s %8s\n", "N", "sim s", "sim s/s",
           "frames/s", "delivered/s", "frames", "memq msgs", "raw memq/s", "ratio",
           "gate ns", "wall s");
    for (int t = 0; t < 4; t++) {
        int n = ns[t];
        if (only && n != only)
            continue;
        double dur = quick ? durs[t] / 10 : durs[t];
        static struct sim_scenario sc;
        make_scenario(&sc, n, dur);
        static struct world w;
        struct world_opts o = { .coop = 1, .suffix = "", .time_gate = 1 };
        if (world_init(&w, &sc, &o) != 0) {
            fprintf(stderr, "bench-sim: %s\n", w.errmsg);
            return 1;
        }
        double t0 = wall();
        if (world_run(&w) != 0) {
            fprintf(stderr, "bench-sim: %s\n", w.errmsg);
            return 1;
        }
        double dt = wall() - t0;
        long frames = (long)w.frames_out;
        int batch = (int)(frames / (w.nticks > 0 ? w.nticks : 1)) + 1;
        /* the same number of frames, one memq message each */
        double raw = noraw ? 1.0 : raw_memq(frames > 1000 ? frames : 1000, batch);
        double rate = (double)frames / dt;
        printf("%6d %7.0f %9.1f %10.0f %12.0f %11ld %10ld %12.0f %6.2f %9.1f %8.2f\n", n,
               dur, dur / dt, rate, (double)w.radio.st.delivered / dt, frames,
               (long)w.memq_pub, raw, rate / raw, w.gate_s * 1e9 / ((double)w.nticks * n), dt);
        fflush(stdout);
        world_free(&w);
    }
    printf("\nsim s/s: simulated seconds per wall second (targets: N = 1000 >= 100, "
           "N = 10000 >= 5).\nframes/s: frames the agents sent, through memq (32 per "
           "message) and the radio.\nraw memq/s: bare memq publish+handle of the same number of "
           "frames, one message each;\nratio: frames/s over raw memq/s.\ngate ns: radio gating (index + range checks + fault "
           "draws) per UAV per tick; flat in N = linear per tick.\n");
    return 0;
}
