/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/vigil_sim.c - `vigil-sim SCENARIO`: run a scenario, print the
 * summary, write out/<world name>/ (see output.h).
 *
 *   vigil-sim SCENARIO [--out DIR] [--lcm URL] [--distributed] [--no-baseline]
 *             [--no-log] [--no-gif] [--no-replay] [--duration S] [--seed N] [--quiet] [--print-dir]
 *
 * Default: everything in this process over memq://, lockstep, bit-for-bit
 * deterministic. --distributed: the agents run in vigil-node processes and
 * this process is the world and radio; use it with --lcm udpm://... inside
 * a network namespace (host_sim/scripts/netns.sh). --shards K: it starts K
 * vigil-nodes itself, each with a contiguous range of the scenario's UAVs
 * (default: one per online CPU but the world's, at least 1, at most one per
 * UAV); --shards 0: none, the
 * nodes are started by hand (vigil-node --uavs LIST, any split). A clock
 * grants a window of ticks when no frame can reach a UAV within it
 * (docs/design/distributed.md); --no-windows: one tick a clock. The
 * non-cooperative baseline, and the twin run without responders, always
 * run in this process.
 *
 * Every number on the command line is parsed strictly (no trailing text, no
 * silent 0). The outputs are written into a fresh directory next to
 * DIR/<name> (DIR/.<name>.tmp-XXXXXX) that replaces DIR/<name> in one step
 * (publish()) only when the run and every output succeeded: a failed or
 * killed run leaves the previous outputs as they were, and the next run of
 * the same name removes what it left. DIR/<name> is named after the scenario's
 * [world] name (not its file), DIR is out unless --out; --print-dir prints
 * it and runs nothing. The program writes data, not figures: it ends by
 * printing the one command that draws them (tools/plot/plot_sim.sh).
 */
#define _GNU_SOURCE /* renameat2, RENAME_EXCHANGE */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "output.h"
#include "qemu_bridge.h"
#include "replay/replay.h"
#include "scenario.h"
#include "shards.h"
#include "world.h"
#include "vigil/version.h"
#include "vigil_clock_t.h"

/* The usage on f; exit with status: --help prints it to stdout (0), a wrong
 * command line to stderr after the message that names what is wrong (2). */
static void usage(FILE *f, int status)
{
    fprintf(f,
            "usage: vigil-sim SCENARIO [--out DIR] [--lcm URL]\n"
            "                 [--distributed [--shards K (0: start no node)] [--control-key FILE]\n"
            "                  [--no-windows (one tick a clock)]]\n"
            "                 [--no-baseline] [--no-log] [--no-gif] [--no-replay] [--duration S]\n"
            "                 [--seed N] [--quiet] [--print-dir (print the output directory, run nothing)]\n"
            "                 [--set section.key=value]... (uav.ID.key=value for one [uav])\n"
            "                 [--target all|ID,ID,... [--target-image ELF] [--qemu PATH]\n"
            "                  [--target-icount SHIFT (6; 0: off)] [--target-fault kill|stop|flip|flipin|restart:ID@S]...]\n"
            "       vigil-sim --help | --version\n");
    exit(status);
}

/* An argument that none of the options took: name it, then the usage. */
static void bad_arg(const char *a, const char *file)
{
    static const char *const with_value[] = {
        "--out", "--lcm", "--duration", "--seed", "--set", "--target", "--control-key", "--shards",
        "--target-image", "--qemu", "--target-icount", "--target-fault" };
    for (size_t k = 0; k < sizeof with_value / sizeof with_value[0]; k++)
        if (!strcmp(a, with_value[k])) {
            fprintf(stderr, "vigil-sim: option '%s' needs a value\n", a);
            usage(stderr, 2);
        }
    if (a[0] == '-')
        fprintf(stderr, "vigil-sim: unknown option '%s'\n", a);
    else
        fprintf(stderr, "vigil-sim: '%s': one scenario only (already given: %s)\n", a, file);
    usage(stderr, 2);
}

/* The plot scripts: tools/plot/ from the working directory when it is the
 * source tree, else the source tree the program was built from. */
#ifndef VIGIL_SRC_DIR
#define VIGIL_SRC_DIR "."
#endif
static const char *plot_script(void)
{
    static const char rel[] = "tools/plot/plot_sim.sh";
    static const char built[] = VIGIL_SRC_DIR "/tools/plot/plot_sim.sh";
    if (access(rel, X_OK) == 0 || access(built, X_OK) != 0)
        return rel;
    return built;
}

/* Whether a program named name is on PATH. */
static int on_path(const char *name)
{
    const char *path = getenv("PATH");
    char b[1024];
    while (path && *path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n + strlen(name) + 2 < sizeof b) {
            snprintf(b, sizeof b, "%.*s/%s", (int)n, path, name);
            if (access(b, X_OK) == 0)
                return 1;
        }
        path += n + (path[n] == ':');
    }
    return 0;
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

static int rm_entry(const char *p, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(p);
}

/* Remove a directory tree (no symbolic link is followed). */
static int rm_tree(const char *p)
{
    return nftw(p, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* Whether entry (a name in the output folder) is one of name's temporary
 * directories: ".<name>.tmp-XXXXXX" (kind 't') or ".<name>.old-XXXXXX"
 * (kind 'o'); 0 if not. */
static int temp_kind(const char *entry, const char *name)
{
    size_t n = strlen(name);
    if (entry[0] != '.' || strncmp(entry + 1, name, n) != 0)
        return 0;
    const char *t = entry + 1 + n;
    if (strlen(t) != 11) /* ".tmp-" + the 6 characters of mkdtemp */
        return 0;
    if (!strncmp(t, ".tmp-", 5))
        return 't';
    if (!strncmp(t, ".old-", 5))
        return 'o';
    return 0;
}

/* Remove the temporary directories that runs of the same output name left
 * when they were killed. A live run holds an flock on its .tmp- directory
 * (lock_dir), so only those that no process holds are removed. An .old-
 * directory is the previous run moved aside by the fallback of publish():
 * when dir is missing it is put back, else removed. */
static void clean_stale(const char *parent, const char *dir, const char *name)
{
    DIR *d = opendir(parent);
    if (!d)
        return;
    struct dirent *e;
    char p[1200];
    struct stat st;
    while ((e = readdir(d)) != NULL) {
        int kind = temp_kind(e->d_name, name);
        if (!kind)
            continue;
        snprintf(p, sizeof p, "%s/%s", parent, e->d_name);
        if (kind == 't') {
            int fd = open(p, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (fd < 0)
                continue;
            int unheld = flock(fd, LOCK_EX | LOCK_NB) == 0;
            if (unheld)
                rm_tree(p);
            close(fd);
        } else if (lstat(dir, &st) != 0 && errno == ENOENT && rename(p, dir) == 0) {
            fprintf(stderr, "vigil-sim: %s: put back the previous run, left aside by a "
                    "run that was killed while publishing\n", dir);
        } else {
            rm_tree(p);
        }
    }
    closedir(d);
}

/* Hold an flock on the directory p for the life of the process, so that
 * clean_stale() of another run leaves it alone; -1 when it cannot. */
static int lock_dir(const char *p)
{
    int fd = open(p, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0)
        return -1;
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

/* Put the finished tmp directory in the place of dir in one step, so that
 * at every instant dir is either the previous run or this one:
 * renameat2(RENAME_EXCHANGE) swaps the two directories, then tmp (now the
 * previous run) is removed. When there is no previous run, a plain
 * rename(). Where the file system refuses the exchange (EINVAL, or ENOSYS
 * from a kernel without renameat2), the fallback is two renames: dir to
 * .<name>.old-XXXXXX, tmp to dir; a kill between the two leaves dir absent,
 * and the next run of the same name puts the .old- directory back
 * (clean_stale) before anything else. */
static int publish(const char *tmp, const char *dir, const char *parent, const char *name)
{
    if (renameat2(AT_FDCWD, tmp, AT_FDCWD, dir, RENAME_EXCHANGE) == 0) {
        rm_tree(tmp);
        return 0;
    }
    if (errno == ENOENT) /* no previous run */
        return rename(tmp, dir);
    if (errno != EINVAL && errno != ENOSYS)
        return -1;
    char old[600];
    snprintf(old, sizeof old, "%s/.%s.old-XXXXXX", parent, name);
    struct stat st;
    if (lstat(dir, &st) != 0)
        return errno == ENOENT ? rename(tmp, dir) : -1;
    /* rename() replaces the empty directory mkdtemp() made */
    if (!mkdtemp(old) || rename(dir, old) != 0)
        return -1;
    if (rename(tmp, dir) != 0) {
        int e = errno;
        rename(old, dir);
        errno = e;
        return -1;
    }
    rm_tree(old);
    return 0;
}

/* --target: the image and the emulator exist, so that a missing one is an
 * error here rather than every emulated UAV lost at t = 0. 0 or -1 with
 * the message printed. */
static int check_target(const struct qb_opts *t)
{
    FILE *f = fopen(t->image, "rb");
    unsigned char m[4] = { 0 };
    size_t got = f ? fread(m, 1, sizeof m, f) : 0;
    int e = errno;
    if (f)
        fclose(f);
    if (!f || got != sizeof m || memcmp(m, "\177ELF", 4) != 0) {
        fprintf(stderr, "vigil-sim: --target: the flight image %s %s%s%s; build it with "
                "`make sim-target` (or `make build/arm/uav.elf`), or name another with "
                "--target-image ELF\n", t->image, f ? "is not an ELF file" : "cannot be read",
                f ? "" : ": ", f ? "" : strerror(e));
        return -1;
    }
    if (strchr(t->qemu, '/') ? access(t->qemu, X_OK) != 0 : !on_path(t->qemu)) {
        fprintf(stderr, "vigil-sim: --target: the emulator %s is not %s "
                "(tools/scripts/bootstrap.sh target installs qemu-system-arm; --qemu PATH "
                "names another)\n", t->qemu, strchr(t->qemu, '/') ? "executable" : "on PATH");
        return -1;
    }
    return 0;
}

/* Strict numbers: the whole argument, nothing else. */
static int arg_u64(const char *s, uint64_t *out)
{
    char *end;
    if (!*s || *s == '-' || *s == '+' || *s == ' ')
        return -1;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 0);
    if (errno || *end != '\0' || end == s)
        return -1;
    *out = (uint64_t)x;
    return 0;
}

static int arg_num(const char *s, double lo, double hi, double *out)
{
    char *end;
    if (!*s || *s == ' ')
        return -1;
    errno = 0;
    double x = strtod(s, &end);
    if (errno || *end != '\0' || end == s || !isfinite(x) || x < lo || x > hi)
        return -1;
    *out = x;
    return 0;
}

/* --control-key FILE (distributed runs) */
static const char *control_key;
/* --no-windows: every clock of a --distributed run grants one tick */
static int no_windows;
/* --shards K: vigil-nodes to start (-1: the default) */
static int n_shards = -1;
/* --distributed --target: the options each vigil-node this process starts
 * takes, so that it runs the emulators of its own selected UAVs; run()
 * adds --target-out and the end */
static const char *node_args[2 * QB_MAX_FAULTS + 16];
static int n_node_args;

static int run(const struct sim_scenario *sc, const char *dir, const char *url,
               int distributed, int baseline, int log, int quiet, double duration,
               const struct qb_opts *target, double *wall_s);

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    const char *file = NULL, *out = "out", *url = NULL;
    int distributed = 0, baseline = 1, log = 1, quiet = 0, has_seed = 0;
    int no_gif = 0, print_dir = 0, no_replay = 0;
    double duration = 0;
    uint64_t seed = 0;
    static struct qb_opts tgt = { .qemu = "qemu-system-arm", .image = "build/arm/uav.elf",
                                  .icount = 6 };
    const char *tgt_spec = NULL, *faults[QB_MAX_FAULTS + 1];
    int n_faults = 0, icount_set = 0;
    /* --set section.key=value overrides (scenario.h), --seed last */
    enum { MAX_SETS = 64 };
    const char *sets[MAX_SETS + 1];
    char seed_set[48];
    int n_sets = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            usage(stdout, 0);
        else if (!strcmp(argv[i], "--version")) {
            printf("vigil-sim %s\n", VIGIL_VERSION_STRING);
            return 0;
        } else if (!strcmp(argv[i], "--out") && i + 1 < argc)
            out = argv[++i];
        else if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!strcmp(argv[i], "--distributed"))
            distributed = 1;
        else if (!strcmp(argv[i], "--control-key") && i + 1 < argc)
            control_key = argv[++i];
        else if (!strcmp(argv[i], "--no-windows"))
            no_windows = 1;
        else if (!strcmp(argv[i], "--shards") && i + 1 < argc) {
            double k;
            if (arg_num(argv[++i], 0, 65534, &k) != 0 || k != (int)k) {
                fprintf(stderr, "vigil-sim: --shards '%s': expected a number of vigil-node "
                        "processes, 0 .. 65534\n", argv[i]);
                usage(stderr, 2);
            }
            n_shards = (int)k;
        }
        else if (!strcmp(argv[i], "--no-baseline"))
            baseline = 0;
        else if (!strcmp(argv[i], "--no-log"))
            log = 0;
        else if (!strcmp(argv[i], "--quiet"))
            quiet = 1;
        else if (!strcmp(argv[i], "--no-gif")) /* the same as [output] gif = 0 */
            no_gif = 1;
        else if (!strcmp(argv[i], "--print-dir"))
            print_dir = 1;
        else if (!strcmp(argv[i], "--no-replay")) /* the same as [output] replay = 0 */
            no_replay = 1;
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc) {
            if (arg_num(argv[++i], 0.1, 1e7, &duration) != 0) {
                fprintf(stderr, "vigil-sim: --duration '%s': not a number of seconds in "
                        "[0.1, 1e7]\n", argv[i]);
                usage(stderr, 2);
            }
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            if (arg_u64(argv[++i], &seed) != 0) {
                fprintf(stderr, "vigil-sim: --seed '%s': not an unsigned 64-bit integer\n",
                        argv[i]);
                usage(stderr, 2);
            }
            has_seed = 1;
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) {
            if (n_sets == MAX_SETS) {
                fprintf(stderr, "vigil-sim: more than %d --set options\n", MAX_SETS);
                usage(stderr, 2);
            }
            sets[n_sets++] = argv[++i];
        } else if (!strcmp(argv[i], "--target") && i + 1 < argc)
            tgt_spec = argv[++i];
        else if (!strcmp(argv[i], "--target-image") && i + 1 < argc)
            tgt.image = argv[++i];
        else if (!strcmp(argv[i], "--qemu") && i + 1 < argc)
            tgt.qemu = argv[++i];
        else if (!strcmp(argv[i], "--target-icount") && i + 1 < argc) {
            double ic;
            if (arg_num(argv[++i], 0, 10, &ic) != 0 || ic != (int)ic) {
                fprintf(stderr, "vigil-sim: --target-icount '%s': expected 0 (off) .. 10\n",
                        argv[i]);
                usage(stderr, 2);
            }
            tgt.icount = (int)ic;
            icount_set = 1;
        } else if (!strcmp(argv[i], "--target-fault") && i + 1 < argc) {
            if (n_faults == QB_MAX_FAULTS) {
                fprintf(stderr, "vigil-sim: more than %d --target-fault options\n",
                        QB_MAX_FAULTS);
                usage(stderr, 2);
            }
            faults[n_faults++] = argv[++i];
        } else if (argv[i][0] == '-' || file)
            bad_arg(argv[i], file);
        else
            file = argv[i];
    }
    if (!file) {
        fprintf(stderr, "vigil-sim: no scenario file given\n");
        usage(stderr, 2);
    }
    static struct sim_scenario sc;
    char err[SIM_ERR_LEN];
    /* Overrides go through the parser; --seed too, so that a generated
     * [team] is drawn from the seed of the run. Not with --distributed:
     * each vigil-node draws its [team] from the file's seed, so the world
     * does the same and --seed goes to the world's options only. */
    if (n_sets && distributed) {
        fprintf(stderr, "vigil-sim: --set is not available with --distributed (each "
                "vigil-node reads the scenario file itself)\n");
        usage(stderr, 2);
    }
    if (no_windows && !distributed) {
        fprintf(stderr, "vigil-sim: --no-windows is about the clocks of a --distributed "
                "run; this run has none\n");
        return 2;
    }
    if (control_key && !distributed) {
        fprintf(stderr, "vigil-sim: --control-key keys the control channel of a "
                "--distributed run; this run has none\n");
        return 2;
    }
    if (n_shards >= 0 && !distributed) {
        fprintf(stderr, "vigil-sim: --shards splits the UAVs of a --distributed run among "
                "vigil-node processes; this run has none\n");
        return 2;
    }
    if (has_seed && !distributed) {
        snprintf(seed_set, sizeof seed_set, "world.seed=%llu", (unsigned long long)seed);
        sets[n_sets++] = seed_set;
    }
    if (sim_scenario_load_set(&sc, file, sets, n_sets, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-sim: %s\n", err);
        return 1;
    }
    if (has_seed)
        sc.seed = seed;
    if (no_gif) /* as [output] gif = 0: swarm.txt says gif = 0, plot_sim.sh draws none */
        sc.gif = 0;
    if (no_replay || sc.format == SIM_FORMAT_PSIM) /* the page is drawn from Vigil's files */
        sc.replay = 0;
    if (print_dir) { /* for make sim and scripts: the directory, nothing run */
        printf("%s/%s\n", out, sc.name);
        return fflush(stdout) == 0 && !ferror(stdout) ? 0 : 1;
    }
    if (tgt_spec && qb_parse_target(&tgt, tgt_spec, err, sizeof err) != 0) {
        fprintf(stderr, "vigil-sim: %s\n", err);
        return 1;
    }
    for (int k = 0; k < n_faults; k++)
        if (qb_parse_fault(&tgt, faults[k], (int)sc.tick_ms, err, sizeof err) != 0) {
            fprintf(stderr, "vigil-sim: %s\n", err);
            return 1;
        }
    if (!tgt_spec && (n_faults || icount_set)) {
        fprintf(stderr, "vigil-sim: --target-fault and --target-icount need --target\n");
        return 1;
    }
    static char icount_arg[16];
    if (tgt_spec && distributed) {
        snprintf(icount_arg, sizeof icount_arg, "%d", tgt.icount);
        const char *a[] = { "--target", tgt_spec, "--target-image", tgt.image, "--qemu",
                            tgt.qemu, "--target-icount", icount_arg };
        for (size_t j = 0; j < sizeof a / sizeof a[0]; j++)
            node_args[n_node_args++] = a[j];
        for (int j = 0; j < n_faults; j++) {
            node_args[n_node_args++] = "--target-fault";
            node_args[n_node_args++] = faults[j];
        }
    }
    /* responders cannot run on the target at all: the world says so first */
    int responders = 0;
    for (int i = 0; i < sc.n_uav; i++)
        responders += sc.uav[i].respond;
    if (tgt_spec && !responders && check_target(&tgt) != 0)
        return 1;
    /* --duration against the scenario's warm-up, as the parser checks the file's */
    if (duration > 0 && sc.warmup_rule == SIM_WARMUP_SECONDS && !(sc.warmup < duration)) {
        fprintf(stderr, "vigil-sim: --duration %g: not after [metrics] warmup (%g s) of %s: "
                "the run would end before its measurement window starts\n", duration,
                sc.warmup, file);
        return 1;
    }
    /* what this run (its duration, with or without the log) would write */
    static struct vigil_path path;
    float q;
    char why[160];
    if (sim_scenario_path(&sc, &path, &q, why, sizeof why) != 0) {
        fprintf(stderr, "vigil-sim: %s: %s\n", file, why);
        return 1;
    }
    struct sim_estimate est;
    sim_scenario_estimate(&sc, &path, duration, log, &est);
    double files = est.tracks + est.idle + est.log;
    if (est.ram > SIM_MAX_SAMPLE_BYTES || files > SIM_MAX_OUTPUT_BYTES) {
        fprintf(stderr,
                "vigil-sim: %s: the run would hold about %.3g GB of samples (limit %g GB, "
                "SIM_MAX_SAMPLE_BYTES) and write about %.3g GB (tracks.csv %.3g, "
                "idleness.csv %.3g, event log %.3g; limit %g GB, SIM_MAX_OUTPUT_BYTES): "
                "raise [world] sample, shorten the run or pass --no-log\n",
                file, est.ram / 1e9, SIM_MAX_SAMPLE_BYTES / 1e9, files / 1e9,
                est.tracks / 1e9, est.idle / 1e9, est.log / 1e9, SIM_MAX_OUTPUT_BYTES / 1e9);
        return 1;
    }
    if (est.radio > SIM_MAX_RADIO_BYTES) {
        fprintf(stderr, "vigil-sim: %s: %d UAVs: the radio's deliveries at the start positions "
                "would take about %.3g GB of memory (limit %g GB, SIM_MAX_RADIO_BYTES): spread "
                "the UAVs out or fly fewer\n", file, sc.n_uav, est.radio / 1e9,
                SIM_MAX_RADIO_BYTES / 1e9);
        return 1;
    }
    char dir[512], tmp[600];
    snprintf(dir, sizeof dir, "%s/%s", out, sc.name);
    snprintf(tmp, sizeof tmp, "%s/.%s.tmp-XXXXXX", out, sc.name);
    if (mkdirs(out) != 0 || !mkdtemp(tmp)) {
        fprintf(stderr, "vigil-sim: cannot create a directory in %s: %s\n", out,
                strerror(errno));
        return 1;
    }
    /* mkdtemp() makes it 0700; the outputs take the umask as mkdir would */
    mode_t mask = umask(0);
    umask(mask);
    if (lock_dir(tmp) < 0 || chmod(tmp, 0777 & ~mask) != 0) {
        fprintf(stderr, "vigil-sim: cannot lock or set the mode of %s: %s\n", tmp,
                strerror(errno));
        rm_tree(tmp);
        return 1;
    }
    clean_stale(out, dir, sc.name);
    double wall_s = 0;
    int rc = run(&sc, tmp, url, distributed, baseline, log, quiet, duration,
                 tgt_spec ? &tgt : NULL, &wall_s);
    if (rc == 0 && publish(tmp, dir, out, sc.name) != 0) {
        fprintf(stderr, "vigil-sim: cannot move %s to %s: %s\n", tmp, dir, strerror(errno));
        rc = 1;
    }
    if (rc != 0) {
        rm_tree(tmp);
        fprintf(stderr, "vigil-sim: the run failed; %s is left as it was\n", dir);
        return 1;
    }
    if (!quiet) {
        printf("\nOutputs in %s/ (wall clock: %.1f s, see wallclock.txt)\n", dir, wall_s);
        /* figures are drawn by the plot script, never claimed here */
        if (on_path("gnuplot"))
            printf("Figures: not drawn by vigil-sim; to draw them: %s %s\n", plot_script(), dir);
        else
            printf("Figures: not drawn: gnuplot is not on PATH (tools/scripts/bootstrap.sh sim "
                   "installs it); with it: %s %s\n", plot_script(), dir);
        if (sc.replay)
            printf("Replay in a browser: %s/replay.html\n", dir);
    }
    errno = 0;
    if (fflush(stdout) != 0 || ferror(stdout)) { /* e.g. > /dev/full */
        fprintf(stderr, "vigil-sim: writing standard output failed: %s\n",
                errno ? strerror(errno) : "write error");
        return 1;
    }
    return 0;
}

/* vigil-node next to this program. */
static int node_program(char *out, size_t cap)
{
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return -1;
    self[n] = 0;
    char *slash = strrchr(self, '/');
    if (!slash)
        return -1;
    *slash = 0;
    int r = snprintf(out, cap, "%s/vigil-node", self);
    return r > 0 && (size_t)r < cap && access(out, X_OK) == 0 ? 0 : -1;
}

/* The runs of a scenario with every output in dir. Returns 0 or 1. */
static int run(const struct sim_scenario *sc, const char *dir, const char *url,
               int distributed, int baseline, int log, int quiet, double duration,
               const struct qb_opts *target, double *wall_s)
{
    static struct world coop, nc;
    struct world_opts o = { .coop = 1, .lcm_url = url, .remote = distributed,
                            .control_key = control_key, .no_windows = no_windows,
                            .outdir = dir, .suffix = "", .write_log = log,
                            .progress = !quiet, .duration = duration,
                            .target = target };
    double t0 = wall();
    if (world_init(&coop, sc, &o) != 0) {
        fprintf(stderr, "vigil-sim: %s\n", world_error(&coop));
        return 1;
    }
    if (!quiet && radio_models_on(world_radio(&coop))) {
        char desc[600];
        radio_describe(world_radio(&coop), desc, sizeof desc);
        printf("radio: %s\n", desc);
    }
    /* --shards: the nodes this process starts (the world waits for their
     * hellos before tick 0) */
    int k = distributed ? (n_shards >= 0 ? n_shards : sim_shards_default(sc)) : 0;
    if (k > sc->n_uav) {
        fprintf(stderr, "vigil-sim: --shards %d: more shards than the %d UAVs of %s\n", k,
                sc->n_uav, sc->file);
        return 1;
    }
    pid_t *pids = k > 0 ? calloc((size_t)k, sizeof *pids) : NULL;
    char node[4200];
    if (k > 0 && (!pids || node_program(node, sizeof node) != 0)) {
        fprintf(stderr, "vigil-sim: --distributed: no vigil-node next to this program to "
                "start (or --shards 0 and start them by hand)\n");
        return 1;
    }
    if (n_node_args) { /* the emulators' logs and statistics go with the outputs */
        node_args[n_node_args] = "--target-out";
        node_args[n_node_args + 1] = dir;
        node_args[n_node_args + 2] = NULL;
    }
    coop.o.nodes = k;
    if (k > 0 && sim_shards_start(node, sc, url, control_key, n_node_args ? node_args : NULL,
                                  k, pids) != 0)
        return 1;
    if (k > 0 && !quiet)
        printf("distributed: %d vigil-node shard(s) of about %d UAVs\n", k, sc->n_uav / k);
    int rc = world_run(&coop);
    if (distributed)
        world_stop_nodes(&coop);
    if (rc != 0) {
        sim_shards_stop(pids, k);
        free(pids);
        fprintf(stderr, "vigil-sim: %s\n", world_error(&coop));
        return 1;
    }
    int nodes_bad = k > 0 ? sim_shards_wait(pids, k, 5.0) : 0;
    free(pids);
    if (nodes_bad) {
        fprintf(stderr, "vigil-sim: %d of the %d vigil-node process(es) failed\n", nodes_bad, k);
        return 1;
    }
    world_finish(&coop);
    double t1 = wall();
    int with_nc = baseline && sc->baseline;
    if (with_nc) {
        struct world_opts on = o;
        on.coop = 0;
        on.lcm_url = NULL;
        on.remote = 0;
        on.suffix = "_noncoop";
        on.write_log = 0;
        on.target = NULL;
        if (world_init(&nc, sc, &on) != 0 || world_run(&nc) != 0) {
            fprintf(stderr, "vigil-sim: baseline: %s\n", world_error(&nc));
            return 1;
        }
        world_finish(&nc);
    }
    /* responders (respond.h): the same run without them, for the report */
    static struct world twin;
    static struct sim_scenario sc_twin;
    int with_twin = respond_wanted(sc);
    if (with_twin) {
        respond_strip(sc, &sc_twin);
        struct world_opts ot = o;
        if (distributed) { /* for the report only: the same numbers in-process */
            ot.remote = 0;
            ot.lcm_url = NULL;
        }
        ot.target = NULL; /* host agents: the image's numbers (test_respond_target.sh) */
        ot.outdir = NULL;
        ot.suffix = "_norespond";
        ot.write_log = 0;
        ot.progress = 0;
        if (world_init(&twin, &sc_twin, &ot) != 0 || world_run(&twin) != 0) {
            fprintf(stderr, "vigil-sim: run without responders: %s\n", world_error(&twin));
            return 1;
        }
        world_finish(&twin);
        world_set_twin(&coop, &twin);
    }
    /* [autopilot] with dynamics: the same run flown ideally, for the report */
    static struct world ideal;
    static struct sim_scenario sc_ideal;
    int with_ideal = sc->ap.kind == SIM_AP_PX4 || sc->ap.kind == SIM_AP_ARDUPILOT;
    if (with_ideal) {
        sc_ideal = *sc;
        sc_ideal.ap.kind = SIM_AP_IDEAL;
        struct world_opts oi = o;
        oi.outdir = NULL;
        oi.suffix = "_ideal";
        oi.write_log = 0;
        oi.progress = 0;
        if (world_init(&ideal, &sc_ideal, &oi) != 0 || world_run(&ideal) != 0) {
            fprintf(stderr, "vigil-sim: the run with kind = ideal: %s\n", world_error(&ideal));
            return 1;
        }
        world_finish(&ideal);
        world_set_ap_twin(&coop, &ideal);
    }
    double t2 = wall();
    if (sim_write_outputs(&coop, with_nc ? &nc : NULL, dir, quiet ? NULL : stdout) != 0) {
        fprintf(stderr, "vigil-sim: cannot write the outputs in %s\n", dir);
        return 1;
    }
    char p[700];
    snprintf(p, sizeof p, "%s/wallclock.txt", dir);
    FILE *f = fopen(p, "w");
    if (!f) {
        fprintf(stderr, "vigil-sim: cannot create %s: %s\n", p, strerror(errno));
        return 1;
    }
    {
        double simt = world_duration(&coop);
        struct world_traffic tr = world_traffic(&coop);
        fprintf(f, "cooperative run: %.2f s wall, %.0fx real time\n", t1 - t0,
                simt / (t1 - t0 > 1e-9 ? t1 - t0 : 1e-9));
        if (with_nc)
            fprintf(f, "baseline run: %.2f s wall\n", t2 - t1);
        fprintf(f, "LCM messages: %llu published, %llu handled; log events %llu\n",
                (unsigned long long)tr.lcm_pub, (unsigned long long)tr.lcm_handled,
                (unsigned long long)tr.log_events);
    }
    /* checked closes (outfile.h): every failed file is named on stderr */
    int bad = sim_close_file(f, p) != 0;
    bad |= world_close_outputs(&coop) != 0;
    if (with_nc)
        bad |= world_close_outputs(&nc) != 0;
    if (with_twin)
        bad |= world_close_outputs(&twin) != 0;
    if (with_ideal)
        bad |= world_close_outputs(&ideal) != 0;
    /* replay.html from the files just closed (replay/replay.h) */
    if (!bad && sc->replay && replay_write(dir, NULL, "vigil-sim", NULL) != 0)
        bad = 1;
    *wall_s = t2 - t0;
    world_free(&coop);
    if (with_nc)
        world_free(&nc);
    if (with_twin)
        world_free(&twin);
    if (with_ideal)
        world_free(&ideal);
    return bad ? 1 : 0;
}
