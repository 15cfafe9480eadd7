/*
 * host_sim/vigil_sim.c - `vigil-sim SCENARIO`: run a scenario, print the
 * summary, write out/<scenario>/ (see output.h).
 *
 *   vigil-sim SCENARIO [--out DIR] [--lcm URL] [--distributed] [--no-baseline]
 *             [--no-log] [--duration S] [--seed N] [--quiet]
 *
 * Default: everything in this process over memq://, lockstep, bit-for-bit
 * deterministic. --distributed: the agents run in vigil-node processes
 * (one per UAV, started by host_sim/netns.sh) and this process is the
 * world and radio; use it with --lcm udpm://... inside a network namespace.
 * The non-cooperative baseline always runs in this process.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "output.h"
#include "qemu_bridge.h"
#include "scenario.h"
#include "world.h"
#include "vigil_clock_t.h"

static void usage(void)
{
    fprintf(stderr,
            "usage: vigil-sim SCENARIO [--out DIR] [--lcm URL] [--distributed]\n"
            "                 [--no-baseline] [--no-log] [--duration S] [--seed N] [--quiet]\n"
            "                 [--target all|ID,ID,... [--target-image ELF] [--qemu PATH]\n"
            "                  [--target-icount SHIFT (6; 0: off)] [--target-fault kill|stop|flip|flipin|restart:ID@S]...]\n");
    exit(2);
}

static int mkdirs(const char *p)
{
    char b[512];
    snprintf(b, sizeof b, "%s", p);
    for (char *s = b + 1; *s; s++)
        if (*s == '/') {
            *s = '\0';
            if (mkdir(b, 0777) != 0 && errno != EEXIST)
                return -1;
            *s = '/';
        }
    return (mkdir(b, 0777) == 0 || errno == EEXIST) ? 0 : -1;
}

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    const char *file = NULL, *out = "out", *url = NULL;
    int distributed = 0, baseline = 1, log = 1, quiet = 0;
    double duration = 0;
    long long seed = -1;
    static struct qb_opts tgt = { .qemu = "qemu-system-arm", .image = "build/arm/uav.elf",
                                  .icount = 6 };
    const char *tgt_spec = NULL, *faults[QB_MAX_FAULTS + 1];
    int n_faults = 0, icount_set = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--out") && i + 1 < argc)
            out = argv[++i];
        else if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!strcmp(argv[i], "--distributed"))
            distributed = 1;
        else if (!strcmp(argv[i], "--no-baseline"))
            baseline = 0;
        else if (!strcmp(argv[i], "--no-log"))
            log = 0;
        else if (!strcmp(argv[i], "--quiet"))
            quiet = 1;
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc)
            duration = atof(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc)
            seed = atoll(argv[++i]);
        else if (!strcmp(argv[i], "--target") && i + 1 < argc)
            tgt_spec = argv[++i];
        else if (!strcmp(argv[i], "--target-image") && i + 1 < argc)
            tgt.image = argv[++i];
        else if (!strcmp(argv[i], "--qemu") && i + 1 < argc)
            tgt.qemu = argv[++i];
        else if (!strcmp(argv[i], "--target-icount") && i + 1 < argc)
            tgt.icount = atoi(argv[++i]), icount_set = 1;
        else if (!strcmp(argv[i], "--target-fault") && i + 1 < argc && n_faults <= QB_MAX_FAULTS)
            faults[n_faults++] = argv[++i];
        else if (argv[i][0] == '-' || file)
            usage();
        else
            file = argv[i];
    }
    if (!file)
        usage();
    static struct sim_scenario sc;
    char err[SIM_ERR_LEN];
    if (sim_scenario_load(&sc, file, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-sim: %s\n", err);
        return 1;
    }
    if (seed >= 0)
        sc.seed = (uint64_t)seed;
    if (tgt_spec && qb_parse_target(&tgt, tgt_spec, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-sim: %s\n", err);
        return 1;
    }
    for (int k = 0; k < n_faults; k++)
        if (qb_parse_fault(&tgt, faults[k], (int)sc.tick_ms, err, sizeof err) != 0) {
            fprintf(stderr, "vigil-sim: %s\n", err);
            return 1;
        }
    if (tgt.icount < 0 || tgt.icount > 10) {
        fprintf(stderr, "vigil-sim: --target-icount %d: expected 0 (off) .. 10\n", tgt.icount);
        return 1;
    }
    if (!tgt_spec && (n_faults || icount_set)) {
        fprintf(stderr, "vigil-sim: --target-fault and --target-icount need --target\n");
        return 1;
    }
    char dir[512];
    snprintf(dir, sizeof dir, "%s/%s", out, sc.name);
    if (mkdirs(dir) != 0) {
        fprintf(stderr, "vigil-sim: cannot create %s: %s\n", dir, strerror(errno));
        return 1;
    }
    static struct world coop, nc;
    struct world_opts o = { .coop = 1, .lcm_url = url, .remote = distributed,
                            .outdir = dir, .suffix = "", .write_log = log,
                            .progress = !quiet, .duration = duration,
                            .target = tgt_spec ? &tgt : NULL };
    double t0 = wall();
    if (world_init(&coop, &sc, &o) != 0) {
        fprintf(stderr, "vigil-sim: %s\n", coop.errmsg);
        return 1;
    }
    int rc = world_run(&coop);
    if (distributed) {
        vigil_clock_t q;
        memset(&q, 0, sizeof q);
        q.tick = coop.tick;
        q.quit = 1;
        for (int k = 0; k < 3; k++)
            vigil_clock_t_publish(coop.lcm, "VIGIL_CLOCK", &q);
    }
    if (rc != 0) {
        fprintf(stderr, "vigil-sim: %s\n", coop.errmsg);
        return 1;
    }
    world_finish(&coop);
    double t1 = wall();
    int with_nc = baseline && sc.baseline;
    if (with_nc) {
        struct world_opts on = o;
        on.coop = 0;
        on.lcm_url = NULL;
        on.remote = 0;
        on.suffix = "_noncoop";
        on.write_log = 0;
        on.target = NULL;
        if (world_init(&nc, &sc, &on) != 0 || world_run(&nc) != 0) {
            fprintf(stderr, "vigil-sim: baseline: %s\n", nc.errmsg);
            return 1;
        }
        world_finish(&nc);
    }
    double t2 = wall();
    if (sim_write_outputs(&coop, with_nc ? &nc : NULL, dir, quiet ? NULL : stdout) != 0) {
        fprintf(stderr, "vigil-sim: cannot write the outputs in %s\n", dir);
        return 1;
    }
    char p[600];
    snprintf(p, sizeof p, "%s/wallclock.txt", dir);
    FILE *f = fopen(p, "w");
    if (f) {
        double simt = (double)coop.nticks * sc.tick_ms / 1000.0;
        fprintf(f, "cooperative run: %.2f s wall, %.0fx real time\n", t1 - t0,
                simt / (t1 - t0 > 1e-9 ? t1 - t0 : 1e-9));
        if (with_nc)
            fprintf(f, "baseline run: %.2f s wall\n", t2 - t1);
        fprintf(f, "LCM messages: %llu published, %llu handled; log events %llu\n",
                (unsigned long long)coop.memq_pub, (unsigned long long)coop.memq_handled,
                (unsigned long long)coop.log_events);
        fclose(f);
    }
    if (!quiet)
        printf("\nOutputs in %s/ (wall clock: %.1f s, see wallclock.txt)\n", dir, t2 - t0);
    world_free(&coop);
    if (with_nc)
        world_free(&nc);
    return 0;
}
