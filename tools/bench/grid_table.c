/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/grid_table.c - the multi-UAV cover-time table on Moving AI
 * maps (make grid-table, method in docs/grid-benchmark.md).
 *
 *   grid_table table [-s SEEDS] [-j JOBS] [-b SECONDS] [-n ROWS] [-M LIST]
 *                    [-D LIST] [-a LIST] MAPS_DIR OUT_DIR
 *       every *.map of MAPS_DIR x M (default 1,2,4,8,16) x D (1,2) x every
 *       chooser (VIGIL_GRID_ALG_COUNT of them) x seeds 1..SEEDS (20), rows
 *       appended to OUT_DIR/grid-table.csv in that order by JOBS worker
 *       processes (2); rows already in the file are not run again, a
 *       half-written last line is dropped and redone. No row is started
 *       after SECONDS (540) or after ROWS rows; what is left is printed and
 *       the next call continues. Then the summary of every row in the file:
 *       OUT_DIR/grid-table-summary.csv and .md.
 *   grid_table row MAP_FILE M D CHOOSER SEED
 *       one row on stdout (with the header), its starts and both bounds on
 *       stderr: the same numbers the table holds for that row.
 *   grid_table choosers
 *       the chooser names, one per line.
 * Exit status: 0 done (complete or a slice), 1 a run failed, 2 bad usage,
 * input or output.
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gtab.h"
#include "gtab_table.h"
#include "vigil/grid.h"

#define MAX_JOBS 16

static int usage(void)
{
    fprintf(stderr,
            "usage: grid_table table [-s SEEDS] [-j JOBS] [-b SECONDS] [-n ROWS] [-M LIST]"
            " [-D LIST] [-a LIST] MAPS_DIR OUT_DIR\n"
            "       grid_table row MAP_FILE M D CHOOSER SEED\n"
            "       grid_table choosers\n");
    return 2;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* One row: the CSV line (no newline) into line, or a negative code. */
static int do_row(struct gtab_map *m, const struct gtab_task *t, char *line, size_t cap,
                  struct gtab_result *r)
{
    if (t->alg == VIGIL_GRID_PG && gtab_map_pg(m) != 0) {
        return -100;
    }
    int rc = gtab_run(m, t->m, t->d, t->alg, (uint64_t)t->seed, r);
    if (rc != 0) {
        return rc;
    }
    snprintf(line, cap, "%s,%ux%u,%d,%d,%d,%s,%d,%ld,%ld,%ld,%ld,%ld,%d", m->name, m->w, m->h,
             m->nfree, t->m, t->d, gtab_alg_name(t->alg), t->seed, r->max_l, r->sum_l, r->lb,
             r->frames, r->decisions, r->covered);
    return 0;
}

/* Worker: task indices (int) in on fd_in, "index line\n" out on fd_out. */
static void worker(struct gtab_map *maps, const struct gtab_task *tasks, int fd_in,
                   int fd_out)
{
    int idx;
    char line[GTAB_LINE_MAX], out[GTAB_LINE_MAX + 32];
    while (read(fd_in, &idx, sizeof idx) == (ssize_t)sizeof idx) {
        struct gtab_result r;
        const struct gtab_task *t = &tasks[idx];
        int rc = do_row(&maps[t->map], t, line, sizeof line, &r);
        int n = rc == 0 ? snprintf(out, sizeof out, "%d %s\n", idx, line)
                        : snprintf(out, sizeof out, "%d !%d\n", idx, rc);
        if (write(fd_out, out, (size_t)n) != n) {
            _exit(1);
        }
    }
    _exit(0);
}

struct slot {
    pid_t pid;
    int to, from;  /* task pipe (write end), result pipe (read end) */
    int busy;
    char buf[2 * GTAB_LINE_MAX + 64];
    size_t len;
};

struct opts {
    int seeds, jobs, max_rows;
    double budget;
    char mlist[64], dlist[64], alist[128];
};

static int run_table(const struct opts *o, const char *dir, const char *outdir)
{
    struct gtab_map *maps = NULL;
    int nmaps = gtab_load_dir(dir, &maps);
    if (nmaps <= 0) {
        return 2;
    }
    struct gtab_task *tasks = NULL;
    int ntasks = gtab_tasks(maps, nmaps, o->mlist, o->dlist, o->alist, o->seeds, &tasks);
    if (ntasks < 0) {
        return 2;
    }
    if (mkdir(outdir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "grid-table: cannot create %s: %s\n", outdir, strerror(errno));
        return 2;
    }
    char csv[4096];
    snprintf(csv, sizeof csv, "%s/grid-table.csv", outdir);
    int fd = -1;
    unsigned char *done = NULL;
    int ndone = gtab_csv_open(csv, maps, tasks, ntasks, &fd, &done);
    if (ndone < 0) {
        return 2;
    }
    int *pend = malloc(sizeof *pend * (size_t)(ntasks ? ntasks : 1)), npend = 0;
    char **res = calloc((size_t)(ntasks ? ntasks : 1), sizeof *res);
    if (pend == NULL || res == NULL) {
        fprintf(stderr, "grid-table: out of memory\n");
        return 2;
    }
    for (int i = 0; i < ntasks; i++) {
        if (!done[i]) {
            pend[npend++] = i;
        }
    }
    fprintf(stderr, "grid-table: %d maps, %d rows, %d already in %s, %d to run\n", nmaps,
            ntasks, ntasks - npend, csv, npend);
    int jobs = o->jobs < npend ? o->jobs : npend, failed = 0;
    struct slot sl[MAX_JOBS];
    signal(SIGPIPE, SIG_IGN);
    for (int k = 0; k < jobs; k++) {
        int a[2], b[2];
        if (pipe(a) != 0 || pipe(b) != 0) {
            fprintf(stderr, "grid-table: pipe: %s\n", strerror(errno));
            return 2;
        }
        fflush(NULL);
        pid_t pid = fork();
        if (pid < 0) {
            fprintf(stderr, "grid-table: fork: %s\n", strerror(errno));
            return 2;
        }
        if (pid == 0) {
            signal(SIGPIPE, SIG_DFL);
            for (int j = 0; j < k; j++) {
                close(sl[j].to);
                close(sl[j].from);
            }
            close(a[1]);
            close(b[0]);
            close(fd);
            worker(maps, tasks, a[0], b[1]);
        }
        close(a[0]);
        close(b[1]);
        sl[k] = (struct slot){.pid = pid, .to = a[1], .from = b[0]};
    }
    /* pend[0 .. assigned) handed out; pend[0 .. written) in the file */
    int assigned = 0, written = 0, live = jobs, limit = npend;
    if (o->max_rows > 0 && o->max_rows < limit) {
        limit = o->max_rows;
    }
    double t0 = now(), last = t0;
    while (live > 0) {
        for (int k = 0; k < jobs; k++) {
            if (sl[k].to < 0 || sl[k].busy) {
                continue;
            }
            if (!failed && assigned < limit && now() - t0 < o->budget) {
                int idx = pend[assigned++];
                if (write(sl[k].to, &idx, sizeof idx) != (ssize_t)sizeof idx) {
                    fprintf(stderr, "grid-table: worker %d gone\n", k);
                    return 2;
                }
                sl[k].busy = 1;
            } else {
                close(sl[k].to);
                sl[k].to = -1;
            }
        }
        struct pollfd pf[MAX_JOBS];
        int np = 0, map_k[MAX_JOBS];
        for (int k = 0; k < jobs; k++) {
            if (sl[k].from >= 0) {
                pf[np] = (struct pollfd){.fd = sl[k].from, .events = POLLIN};
                map_k[np++] = k;
            }
        }
        if (poll(pf, (nfds_t)np, 1000) < 0 && errno != EINTR) {
            fprintf(stderr, "grid-table: poll: %s\n", strerror(errno));
            return 2;
        }
        for (int i = 0; i < np; i++) {
            struct slot *s = &sl[map_k[i]];
            if (!(pf[i].revents & (POLLIN | POLLHUP | POLLERR))) {
                continue;
            }
            ssize_t n = read(s->from, s->buf + s->len, sizeof s->buf - 1 - s->len);
            if (n <= 0) {
                close(s->from);
                s->from = -1;
                live--;
                if (s->busy) {
                    fprintf(stderr, "grid-table: a worker stopped during a row\n");
                    failed = 1;
                }
                continue;
            }
            s->len += (size_t)n;
            char *nl;
            while ((nl = memchr(s->buf, '\n', s->len)) != NULL) {
                *nl = '\0';
                int idx = atoi(s->buf);
                char *sp = strchr(s->buf, ' ');
                if (sp == NULL || idx < 0 || idx >= ntasks) {
                    fprintf(stderr, "grid-table: bad worker reply\n");
                    return 2;
                }
                const struct gtab_task *t = &tasks[idx];
                if (sp[1] == '!') {
                    fprintf(stderr, "grid-table: run failed: %s, M = %d, D = %d, %s, seed %d:"
                            " error %s\n", maps[t->map].name, t->m, t->d,
                            gtab_alg_name(t->alg), t->seed, sp + 2);
                    failed = 1;
                } else {
                    res[idx] = strdup(sp + 1);
                }
                s->busy = 0;
                size_t used = (size_t)(nl + 1 - s->buf);
                memmove(s->buf, nl + 1, s->len - used);
                s->len -= used;
            }
        }
        /* the file holds a prefix of the pending rows, in task order */
        while (written < assigned && res[pend[written]] != NULL) {
            char *l = res[pend[written]];
            size_t len = strlen(l);
            l[len] = '\n'; /* strdup left room: the NUL becomes the newline */
            if (write(fd, l, len + 1) != (ssize_t)(len + 1)) {
                fprintf(stderr, "grid-table: write %s: %s\n", csv, strerror(errno));
                return 2;
            }
            free(l);
            res[pend[written]] = NULL;
            written++;
        }
        double t = now();
        if (t - last >= 10.0 || (live == 0 && npend > 0)) {
            last = t;
            const struct gtab_task *c = &tasks[pend[written < npend ? written : npend - 1]];
            fprintf(stderr, "grid-table: %d of %d rows in the file (+%d in %.0f s), at %s M = %d"
                    " D = %d\n", ntasks - npend + written, ntasks, written, t - t0,
                    maps[c->map].name, c->m, c->d);
        }
    }
    for (int k = 0; k < jobs; k++) {
        waitpid(sl[k].pid, NULL, 0);
    }
    if (close(fd) != 0) {
        fprintf(stderr, "grid-table: close %s: %s\n", csv, strerror(errno));
        return 2;
    }
    int left = npend - written;
    if (gtab_summary(outdir, maps, tasks, ntasks) != 0) {
        return 2;
    }
    if (failed) {
        return 1;
    }
    if (left > 0) {
        printf("grid-table: %d of %d rows left (time or row limit of this call); run the same"
               " command again to continue\n", left, ntasks);
    } else {
        printf("grid-table: complete, %d rows in %s; summary in %s/grid-table-summary.md\n",
               ntasks, csv, outdir);
    }
    return 0;
}

static int run_row(char **argv)
{
    struct gtab_map m;
    if (gtab_load_file(argv[0], &m) != 0) {
        return 2;
    }
    struct gtab_task t = {0, atoi(argv[1]), atoi(argv[2]), gtab_alg_index(argv[3]),
                          atoi(argv[4])};
    if (t.alg < 0 || t.m < 1 || t.m > GTAB_MAX_UAVS || t.m > m.nfree || t.d < 1 ||
        t.d > VIGIL_GRID_MAX_D || t.seed < 0) {
        fprintf(stderr, "grid-table: row %s %s %s %s %s: out of range (M 1..%d, D 1..%d,"
                " chooser one of grid_table choosers, seed >= 0)\n", argv[0], argv[1],
                argv[2], argv[3], argv[4], GTAB_MAX_UAVS, VIGIL_GRID_MAX_D);
        return 2;
    }
    char line[GTAB_LINE_MAX];
    struct gtab_result r;
    int rc = do_row(&m, &t, line, sizeof line, &r);
    if (rc != 0) {
        fprintf(stderr, "grid-table: run failed: error %d\n", rc);
        return 1;
    }
    uint16_t shared[GTAB_MAX_UAVS];
    for (int i = 0; i < t.m; i++) {
        shared[i] = m.free[0];
    }
    fprintf(stderr, "starts (x,y):");
    for (int i = 0; i < t.m; i++) {
        fprintf(stderr, " (%u,%u)", r.start[i] % m.w, r.start[i] / m.w);
    }
    fprintf(stderr, "\nLB for these starts %ld; LB with every UAV on (%u,%u), bench-grid's"
            " shared start, %ld; %ld ticks\n", r.lb, m.free[0] % m.w, m.free[0] / m.w,
            gtab_lb(&m, shared, t.m, t.d), r.ticks);
    printf("%s\n%s\n", GTAB_HEADER, line);
    gtab_map_free(&m);
    return 0;
}

static int parse_int(const char *s, int lo, int hi, int *v)
{
    char *end;
    long x = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || x < lo || x > hi) {
        fprintf(stderr, "grid-table: %s: a number in [%d, %d] expected\n", s, lo, hi);
        return -1;
    }
    *v = (int)x;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "choosers") == 0) {
        for (int a = 0; a < VIGIL_GRID_ALG_COUNT; a++) {
            printf("%s\n", gtab_alg_name(a));
        }
        return 0;
    }
    if (argc == 7 && strcmp(argv[1], "row") == 0) {
        return run_row(argv + 2);
    }
    if (argc < 2 || strcmp(argv[1], "table") != 0) {
        return usage();
    }
    struct opts o = {.seeds = 20, .jobs = 2, .budget = 540, .mlist = "1,2,4,8,16",
                     .dlist = "1,2", .alist = ""};
    int i = 2;
    for (; i + 1 < argc && argv[i][0] == '-' && argv[i][1] != '\0' && argv[i][2] == '\0'; i += 2) {
        int v = 0;
        const char *a = argv[i + 1];
        switch (argv[i][1]) {
        case 's': if (parse_int(a, 1, 100000, &o.seeds)) return 2; break;
        case 'j': if (parse_int(a, 1, MAX_JOBS, &o.jobs)) return 2; break;
        case 'n': if (parse_int(a, 0, 100000000, &o.max_rows)) return 2; break;
        case 'b': if (parse_int(a, 1, 100000000, &v)) return 2; o.budget = v; break;
        case 'M': snprintf(o.mlist, sizeof o.mlist, "%s", a); break;
        case 'D': snprintf(o.dlist, sizeof o.dlist, "%s", a); break;
        case 'a': snprintf(o.alist, sizeof o.alist, "%s", a); break;
        default: return usage();
        }
    }
    if (argc - i != 2) {
        return usage();
    }
    return run_table(&o, argv[i], argv[i + 1]);
}
