/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/shards.c - the shards of a distributed run and their vigil-node
 * processes (shards.h). */
#include "shards.h"
#include "lockstep.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

int sim_shards_default(const struct sim_scenario *sc)
{
    long c = sysconf(_SC_NPROCESSORS_ONLN);
    int k = c > 1 ? (int)c - 1 : 1; /* the world keeps one CPU */
    return k < sc->n_uav ? k : sc->n_uav;
}

int sim_shard_list(const struct sim_scenario *sc, int k, int j, char *out, size_t cap)
{
    long n = sc->n_uav, a = j * n / k, b = (j + 1) * n / k; /* slots a .. b - 1 */
    size_t o = 0;
    out[0] = 0;
    for (long i = a; i < b;) {
        long e = i;
        while (e + 1 < b && sc->uav[e + 1].id == sc->uav[e].id + 1)
            e++;
        int r = e > i ? snprintf(out + o, cap - o, "%s%d-%d", o ? "," : "", sc->uav[i].id,
                                 sc->uav[e].id)
                      : snprintf(out + o, cap - o, "%s%d", o ? "," : "", sc->uav[i].id);
        if (r < 0 || (size_t)r >= cap - o)
            return -1;
        o += (size_t)r;
        i = e + 1;
    }
    return a < b ? 0 : -1;
}

/* The inverse of sim_shard_list (shards.h). */
int sim_shard_parse(const char *s, uint8_t *sel)
{
    int n = 0;
    while (*s) {
        char *e;
        long a = strtol(s, &e, 10), b = a;
        if (e == s || a < 1 || a > 65534)
            return -1;
        s = e;
        if (*s == '-') {
            const char *q = s + 1;
            b = strtol(q, &e, 10);
            if (e == q || b < a || b > 65534)
                return -1;
            s = e;
        }
        for (long i = a; i <= b; i++)
            n += !sel[i], sel[i] = 1;
        if (*s == ',' && s[1])
            s++;
        else if (*s)
            return -1;
    }
    return n;
}

int sim_shards_start(const char *node, const struct sim_scenario *sc, const char *url,
                     const char *key, const char *const *extra, int k, pid_t *pids)
{
    int nx = 0;
    while (extra && extra[nx])
        nx++;
    static char list[1 << 16];
    for (int j = 0; j < k; j++) {
        if (sim_shard_list(sc, k, j, list, sizeof list) != 0) {
            fprintf(stderr, "vigil-sim: shard %d of %d: its UAV list does not fit\n", j + 1, k);
            sim_shards_stop(pids, j);
            return -1;
        }
        pid_t p = fork();
        if (p < 0) {
            fprintf(stderr, "vigil-sim: fork: %s\n", strerror(errno));
            sim_shards_stop(pids, j);
            return -1;
        }
        if (p == 0) {
            const char **argv = calloc((size_t)nx + 12, sizeof *argv);
            static char first[24]; /* its wait for the first clock, s */
            snprintf(first, sizeof first, "%lld",
                     (long long)(sim_hello_wait_ms(k) / 1000 + NODE_FIRST_CLOCK_S));
            if (!argv)
                _exit(127);
            int a = 0;
            argv[a++] = node;
            argv[a++] = sc->file;
            argv[a++] = "--uavs";
            argv[a++] = list;
            argv[a++] = "--lcm";
            argv[a++] = url;
            argv[a++] = "--first-clock";
            argv[a++] = first;
            if (key) {
                argv[a++] = "--control-key";
                argv[a++] = key;
            }
            for (int x = 0; x < nx; x++)
                argv[a++] = extra[x];
            argv[a] = NULL;
            execv(node, (char *const *)argv);
            fprintf(stderr, "vigil-sim: cannot start %s: %s\n", node, strerror(errno));
            _exit(127);
        }
        pids[j] = p;
    }
    return 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int sim_shards_wait(pid_t *pids, int k, double wait_s)
{
    int bad = 0, left = k;
    double t0 = now_s();
    size_t nk = (size_t)(k > 0 ? k : 1);
    int *done = calloc(nk, sizeof *done), *termed = calloc(nk, sizeof *termed);
    if (!done || !termed)
        abort();
    while (left > 0) {
        for (int j = 0; j < k; j++) {
            int st;
            if (done[j] || waitpid(pids[j], &st, WNOHANG) != pids[j])
                continue;
            done[j] = 1;
            left--;
            if (WIFEXITED(st) ? WEXITSTATUS(st) != 0
                              : !(termed[j] && WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM))
                bad++;
        }
        if (left > 0 && now_s() - t0 > wait_s)
            for (int j = 0; j < k; j++)
                if (!done[j] && !termed[j]) {
                    kill(pids[j], SIGTERM);
                    termed[j] = 1;
                }
        if (left > 0)
            usleep(10000);
    }
    free(done);
    free(termed);
    return bad;
}

void sim_shards_stop(pid_t *pids, int k)
{
    for (int j = 0; j < k; j++)
        kill(pids[j], SIGTERM);
    for (int j = 0; j < k; j++)
        waitpid(pids[j], NULL, 0);
}
