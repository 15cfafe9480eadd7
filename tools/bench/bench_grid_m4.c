/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_grid_m4.c - instructions per decision (vigil_grid_next
 * in the search phase) of every grid chooser on the emulated Cortex-M4
 * (QEMU mps2-an386 with -icount), measured the way bench-plan measures the
 * planner: the FPGAIO counter around each call, calibrated into
 * instructions (m4_ticks.h). Run by `make bench-grid`, once built with the
 * default limits (32 x 32 maps), once with VIGIL_GRID_MAX_W/_H = 64 and
 * once more at 64 x 64 in the compact layout (VIGIL_GRID_COMPACT: NC,
 * LRTA*, RW and PART; size printed as 64x64c).
 *
 * Maps, VIGIL_GRID_MAX_W x VIGIL_GRID_MAX_H, generated here (no files on
 * the target): open; random, 10 % of the cells blocked (cells cut off from
 * the start blocked too); rooms, 3 x 3 rooms behind walls on every fourth
 * row and column with one door per wall segment. A team of 4 UAVs, D = 1,
 * every INTENT heard at once, all start on cell 0.
 *
 * Output: one line per (map, chooser): "grid-cost SIZE MAP ALG decisions
 * mean worst"; then the partition chooser's targets (64 x 64: mean <=
 * 170 000, worst <= 840 000; 32 x 32: worst <= 170 000), "MISSED" if one is
 * missed, and the last line "grid-cost: done, N missed".
 */
#include <stdio.h>
#include <string.h>

#include "m4_ticks.h"
#include "vigil/grid.h"

#define W VIGIL_GRID_MAX_W
#define H VIGIL_GRID_MAX_H
#define TEAM 4
#define MAX_DECISIONS 400000L

static struct vigil_grid g[TEAM];
static struct vigil_grid_ws ws;
static uint8_t blocked[W * H];
static uint16_t dist[W * H], queue[W * H];

static const char *const alg_name[VIGIL_GRID_ALG_COUNT] = {"NC",  "LRTA*", "EC",  "PG*",
                                                             "RW",  "FRONT", "PART"};

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* Block every free cell not 4-connected to cell 0 (kept free). */
static void keep_component(void)
{
    int head = 0, tail = 0;
    for (int c = 0; c < W * H; c++) {
        dist[c] = 0xFFFFu;
    }
    blocked[0] = 0;
    dist[0] = 0;
    queue[tail++] = 0;
    while (head < tail) {
        int c = queue[head++], x = c % W, y = c / W;
        int nb[4] = {y > 0 ? c - W : -1, x + 1 < W ? c + 1 : -1, y + 1 < H ? c + W : -1,
                     x > 0 ? c - 1 : -1};
        for (int k = 0; k < 4; k++) {
            if (nb[k] >= 0 && !blocked[nb[k]] && dist[nb[k]] == 0xFFFFu) {
                dist[nb[k]] = 0;
                queue[tail++] = (uint16_t)nb[k];
            }
        }
    }
    for (int c = 0; c < W * H; c++) {
        blocked[c] = (uint8_t)(blocked[c] || dist[c] == 0xFFFFu);
    }
}

static void make_map(int kind)
{
    uint32_t s = 12345u;
    memset(blocked, 0, sizeof blocked);
    if (kind == 1) {
        for (int c = 1; c < W * H; c++) {
            blocked[c] = lcg(&s) % 10u == 0u;
        }
    } else if (kind == 2) {
        for (int y = 0; y < H; y++) {
            for (int x = 0; x < W; x++) {
                blocked[y * W + x] = (uint8_t)(x % 4 == 3 || y % 4 == 3);
            }
        }
        /* one door in each wall segment between two rooms */
        for (int y = 0; y < H; y += 4) {
            for (int x = 0; x < W; x += 4) {
                if (x + 3 < W) {
                    blocked[(y + (int)(lcg(&s) % 3u)) * W + x + 3] = 0;
                }
                if (y + 3 < H) {
                    blocked[(y + 3) * W + x + (int)(lcg(&s) % 3u)] = 0;
                }
            }
        }
    }
    keep_component();
}

struct cost {
    long decisions;
    double mean, worst;
    int ok;
};

static struct cost measure(int alg, double k_ipt)
{
    struct cost r = {0, 0.0, 0.0, 1};
    for (int i = 0; i < TEAM; i++) {
        struct vigil_grid_config c = {W, H, blocked, 0, 1, (uint8_t)alg, (uint8_t)i, 1000, NULL};
        if (vigil_grid_init(&g[i], &c, &ws) != 0) {
            r.ok = 0;
            return r;
        }
    }
    double sum = 0.0;
    uint32_t worst = 0u;
    int active = TEAM;
    while (active > 0 && r.decisions < MAX_DECISIONS) {
        active = 0;
        for (int i = 0; i < TEAM; i++) {
            int searching = vigil_grid_phase(&g[i]) == VIGIL_GRID_SEARCH &&
                            vigil_grid_under(&g[i]) > 0u;
            uint16_t n;
            uint32_t t0 = FPGAIO_COUNTER;
            int rc = vigil_grid_next(&g[i], &ws, &n);
            uint32_t t1 = FPGAIO_COUNTER;
            if (rc < 0) {
                r.ok = 0;
                return r;
            }
            active += rc == 0;
            if (searching) {
                uint32_t dt = t1 - t0;
                sum += dt;
                worst = dt > worst ? dt : worst;
                r.decisions++;
            }
            uint8_t buf[VIGIL_GRID_INTENT_LEN];
            int m = vigil_grid_intent_encode(&g[i], buf, sizeof buf);
            for (int j = 0; j < TEAM; j++) {
                if (j != i && (m < 0 || vigil_grid_intent_decode(&g[j], buf, (size_t)m) != 0)) {
                    r.ok = 0;
                    return r;
                }
            }
        }
    }
    r.ok = r.ok && active == 0;
    r.mean = r.decisions ? sum * k_ipt / (double)r.decisions : 0.0;
    r.worst = worst * k_ipt;
    return r;
}

int main(void)
{
    static const char *const map_name[3] = {"open", "random", "rooms"};
    double k_ipt = m4_instr_per_tick();
    int missed = 0;
    printf("# instructions per counter tick: %.2f\n", k_ipt);
    printf("# grid-cost size map chooser decisions mean worst (instructions per decision)\n");
    for (int k = 0; k < 3; k++) {
        make_map(k);
        for (int a = 0; a < VIGIL_GRID_ALG_COUNT; a++) {
            if (VIGIL_GRID_COMPACT && (a == VIGIL_GRID_EC || a == VIGIL_GRID_PG ||
                                       a == VIGIL_GRID_FRONTIER)) {
                continue; /* refused by the compact layout */
            }
            struct cost c = measure(a, k_ipt);
            printf("grid-cost %dx%d%s %-6s %-5s %7ld %9.0f %9.0f%s\n", W, H,
                   VIGIL_GRID_COMPACT ? "c" : "", map_name[k], alg_name[a], c.decisions, c.mean,
                   c.worst, c.ok ? "" : "  FAILED");
            missed += !c.ok;
            if (a == VIGIL_GRID_PART && c.ok) {
                double mean_max = W >= 64 ? 170000.0 : 0.0, worst_max = W >= 64 ? 840000.0 : 170000.0;
                int bad = (mean_max > 0.0 && c.mean > mean_max) || c.worst > worst_max;
                if (bad && mean_max > 0.0) {
                    printf("grid-cost %dx%d %s PART: MISSED (mean <= %.0f, worst <= %.0f)\n", W, H,
                           map_name[k], mean_max, worst_max);
                } else if (bad) {
                    printf("grid-cost %dx%d %s PART: MISSED (worst <= %.0f)\n", W, H,
                           map_name[k], worst_max);
                }
                missed += bad;
            }
        }
    }
    printf("grid-cost: done, %d missed\n", missed);
    return 0;
}
