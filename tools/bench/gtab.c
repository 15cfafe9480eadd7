/* SPDX-License-Identifier: BSD-3-Clause */
/* One row of the grid cover-time table; see gtab.h. */
#include "gtab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "mapload.h"
#include "pgopt.h"
#include "vigil/grid.h"

#define PG_FLOOR 0.02
#define PG_ITERS 20000

static const char *const alg_names[] = {"NC", "LRTA", "EC", "PG", "RW", "FRONT", "PART"};
#define NAMED ((int)(sizeof alg_names / sizeof alg_names[0]))

const char *gtab_alg_name(int alg)
{
    static char buf[16];
    if (alg >= 0 && alg < NAMED) {
        return alg_names[alg];
    }
    snprintf(buf, sizeof buf, "ALG%d", alg);
    return buf;
}

int gtab_alg_index(const char *name)
{
    char tmp[32];
    size_t n = strlen(name);
    if (n == 0 || n >= sizeof tmp) {
        return -1;
    }
    memcpy(tmp, name, n + 1);
    if (tmp[n - 1] == '*') {
        tmp[n - 1] = '\0';
    }
    for (int a = 0; a < VIGIL_GRID_ALG_COUNT; a++) {
        char nm[16];
        snprintf(nm, sizeof nm, "%s", gtab_alg_name(a));
        if (strcasecmp(tmp, nm) == 0) {
            return a;
        }
    }
    char *end;
    long v = strtol(tmp, &end, 10);
    return (*end == '\0' && v >= 0 && v < VIGIL_GRID_ALG_COUNT) ? (int)v : -1;
}

int gtab_map_parse(struct gtab_map *m, const char *name, const char *text, long len,
                   char *why, int whycap)
{
    char msg[160];
    uint16_t w, h;
    uint8_t *blocked = malloc(VIGIL_GRID_MAX_CELLS);
    memset(m, 0, sizeof *m);
    if (blocked == NULL) {
        snprintf(why, (size_t)whycap, "out of memory");
        return -1;
    }
    int rc = mapload_parse(text, (size_t)len, VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, &w, &h,
                           blocked, msg, sizeof msg);
    if (rc == 0 && pgopt_check(w, h, blocked, msg, sizeof msg) != 0) {
        rc = -1;
    }
    if (rc != 0) {
        snprintf(why, (size_t)whycap, "%s", msg);
        free(blocked);
        return -1;
    }
    snprintf(m->name, sizeof m->name, "%s", name);
    m->w = w;
    m->h = h;
    m->blocked = blocked;
    m->free = malloc(sizeof(uint16_t) * (size_t)w * h);
    if (m->free == NULL) {
        snprintf(why, (size_t)whycap, "out of memory");
        gtab_map_free(m);
        return -1;
    }
    for (int c = 0; c < w * h; c++) {
        if (!blocked[c]) {
            m->free[m->nfree++] = (uint16_t)c;
        }
    }
    return 0;
}

void gtab_map_free(struct gtab_map *m)
{
    free(m->blocked);
    free(m->free);
    free(m->p);
    memset(m, 0, sizeof *m);
}

int gtab_map_pg(struct gtab_map *m)
{
    if (m->p != NULL) {
        return 0;
    }
    uint16_t *p = calloc(4u * m->w * m->h, sizeof *p);
    if (p == NULL || pgopt_solve(m->w, m->h, m->blocked, PG_FLOOR, PG_ITERS, p, NULL) != 0) {
        free(p);
        return -1;
    }
    m->p = p;
    return 0;
}

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, n), n >= 1: outputs below 2^64 mod n are drawn again. */
static uint64_t below(uint64_t *s, uint64_t n)
{
    uint64_t floor = (0 - n) % n, x;
    do {
        x = splitmix64(s);
    } while (x < floor);
    return x % n;
}

void gtab_starts(const struct gtab_map *m, uint64_t seed, int nuav, uint16_t *start)
{
    uint16_t *f = malloc(sizeof *f * (size_t)m->nfree);
    uint64_t s = seed;
    if (f == NULL) {
        abort();
    }
    memcpy(f, m->free, sizeof *f * (size_t)m->nfree);
    for (int i = 0; i < nuav && i < m->nfree; i++) {
        uint64_t j = (uint64_t)i + below(&s, (uint64_t)(m->nfree - i));
        uint16_t t = f[i];
        f[i] = f[j];
        f[j] = t;
        start[i] = f[i];
    }
    free(f);
}

long gtab_lb(const struct gtab_map *m, const uint16_t *start, int nuav, int d)
{
    int n = m->w * m->h, head = 0, tail = 0, maxd = 0, distinct = 0;
    uint16_t *dist = malloc(sizeof *dist * (size_t)n), *q = malloc(sizeof *q * (size_t)n);
    long *cnt = calloc((size_t)n + 1, sizeof *cnt);
    if (dist == NULL || q == NULL || cnt == NULL) {
        abort();
    }
    for (int c = 0; c < n; c++) {
        dist[c] = 0xFFFF;
    }
    for (int i = 0; i < nuav; i++) {
        if (dist[start[i]] != 0) {
            dist[start[i]] = 0;
            q[tail++] = start[i];
            distinct++;
        }
    }
    while (head < tail) { /* multi-source BFS: distance to the nearest start */
        int c = q[head++], x = c % m->w, y = c / m->w;
        int nb[4] = {y > 0 ? c - m->w : -1, x + 1 < m->w ? c + 1 : -1,
                     y + 1 < m->h ? c + m->w : -1, x > 0 ? c - 1 : -1};
        for (int k = 0; k < 4; k++) {
            if (nb[k] >= 0 && !m->blocked[nb[k]] && dist[nb[k]] == 0xFFFF) {
                dist[nb[k]] = (uint16_t)(dist[c] + 1);
                maxd = dist[nb[k]] > maxd ? dist[nb[k]] : maxd;
                q[tail++] = (uint16_t)nb[k];
            }
        }
    }
    for (int c = 0; c < n; c++) {
        if (dist[c] != 0xFFFF) {
            cnt[dist[c]]++;
        }
    }
    long need = (long)m->nfree * d - distinct;
    long lb = need > 0 ? (need + nuav - 1) / nuav : 0;
    long atleast = 0;
    for (int r = maxd; r >= 1; r--) {
        atleast += cnt[r];
        long v = r - 1 + ((long)d * atleast + nuav - 1) / nuav;
        lb = v > lb ? v : lb;
    }
    free(dist);
    free(q);
    free(cnt);
    return lb;
}

int gtab_run(const struct gtab_map *m, int nuav, int d, int alg, uint64_t seed,
             struct gtab_result *r)
{
    if (nuav < 1 || nuav > GTAB_MAX_UAVS || nuav > VIGIL_GRID_MAX_UAVS || nuav > m->nfree ||
        d < 1 || d > VIGIL_GRID_MAX_D) {
        return -1;
    }
    memset(r, 0, sizeof *r);
    gtab_starts(m, seed, nuav, r->start);
    r->lb = gtab_lb(m, r->start, nuav, d);
    int ncells = m->w * m->h, rc = 0;
    struct vigil_grid *g = calloc((size_t)nuav, sizeof *g);
    struct vigil_grid_ws *ws = malloc(sizeof *ws);
    long *truth = calloc((size_t)ncells, sizeof *truth);
    if (g == NULL || ws == NULL || truth == NULL) {
        rc = -100;
        goto out;
    }
    for (int i = 0; i < nuav; i++) {
        struct vigil_grid_config gc = {.w = m->w, .h = m->h, .blocked = m->blocked,
                                       .start = r->start[i], .d = (uint16_t)d,
                                       .alg = (uint8_t)alg, .id = (uint8_t)i, .seed = seed,
                                       .p = alg == VIGIL_GRID_PG ? m->p : NULL};
        rc = vigil_grid_init(&g[i], &gc, ws);
        if (rc != 0) {
            goto out;
        }
        truth[r->start[i]] = 1;
    }
    long under = 0;
    for (int k = 0; k < m->nfree; k++) {
        under += truth[m->free[k]] < d;
    }
    uint8_t buf[VIGIL_GRID_PAYLOAD_MAX];
    /* t = 0: each UAV announces its start (u = 1 there, its position) */
    for (int i = 0; i < nuav; i++) {
        int n = vigil_grid_intent_encode(&g[i], buf, sizeof buf);
        if (n < 0) {
            rc = n;
            goto out;
        }
        r->frames++;
        for (int j = 0; j < nuav; j++) {
            if (j != i && vigil_grid_intent_decode(&g[j], buf, (size_t)n) != 0) {
                rc = -101;
                goto out;
            }
        }
    }
    int searching = nuav, done[GTAB_MAX_UAVS] = {0};
    long maxt = 200000L + 400L * ncells * d;
    for (long t = 1; t <= maxt && searching > 0; t++) {
        r->ticks = t;
        for (int i = 0; i < nuav && searching > 0; i++) {
            if (done[i]) {
                continue;
            }
            int was = vigil_grid_phase(&g[i]) == VIGIL_GRID_SEARCH;
            r->decisions += was && vigil_grid_under(&g[i]) > 0;
            uint16_t cell;
            int s = vigil_grid_next(&g[i], ws, &cell);
            if (s < 0) {
                rc = s;
                goto out;
            }
            if (s == 1) {
                done[i] = 1;
            } else {
                under -= truth[cell] + 1 == d;
                truth[cell]++;
            }
            searching -= was && vigil_grid_phase(&g[i]) != VIGIL_GRID_SEARCH;
            int n = vigil_grid_intent_encode(&g[i], buf, sizeof buf);
            if (n < 0) {
                rc = n;
                goto out;
            }
            r->frames++;
            for (int j = 0; j < nuav; j++) {
                if (j != i && vigil_grid_intent_decode(&g[j], buf, (size_t)n) != 0) {
                    rc = -101;
                    goto out;
                }
            }
        }
    }
    r->covered = searching == 0 && under == 0;
    for (int i = 0; i < nuav; i++) {
        long l = (long)vigil_grid_moves(&g[i]);
        r->sum_l += l;
        r->max_l = l > r->max_l ? l : r->max_l;
    }
out:
    free(g);
    free(ws);
    free(truth);
    return rc;
}
