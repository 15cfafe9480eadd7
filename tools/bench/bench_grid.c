/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_grid.c - `make bench-grid [MAPS=<dir>]`: reproduces Nattero et al.'s
 * Tables I and II without LCM, runs every chooser on the Moving AI maps of
 * <dir>, and repeats Node Count and the frontier chooser under a limited
 * radio range. Prints tables; timing-free, deterministic for given seeds.
 *
 * Usage: bench_grid [-s seeds_tables] [-S seeds_maps] [-R] [maps_dir]
 * (-R: only the radio table of the 64 x 64 maps, for a 64 x 64 build;
 * 5 seeds unless -S is given)
 *
 * Every UAV of a run starts on the same cell: the first free cell in
 * row-major order (top row first, then left to right), printed per layout
 * and per map. Every *.map file of maps_dir is read, in name order (other
 * entries are listed once as ignored, with their count); a file
 * that cannot be read or parsed, or a map without a search on it (every cell
 * blocked, a single free cell, free cells not all connected) is refused with
 * one line naming the file and the reason, and the other maps still run.
 * Exit status: 0 every target met; bit 0 (1) a target missed or a run
 * failed; bit 1 (2) a map file was refused or the directory held none.
 */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grid_layouts.h"
#include "gridsim.h"
#include "mapload.h"
#include "pgopt.h"
#include "vigil/err.h"
#include "vigil/grid.h"

#define PG_FLOOR 0.02
#define PG_ITERS 20000
#define NALG VIGIL_GRID_ALG_COUNT

static const char *alg_name[NALG] = {"NC", "LRTA*", "EC", "PG*", "RW", "FRONT", "PART"};

struct map {
    char name[64];
    uint16_t w, h, start;
    uint8_t blocked[VIGIL_GRID_MAX_CELLS];
    uint16_t p[4 * VIGIL_GRID_MAX_CELLS];
    struct pgopt_report prep;
    int free_cells;
};

struct stats {
    double max_l, sum_l, sigma, cover, end, home;
    double max_l_sd; /* standard deviation of max l_i over seeds */
    int runs, completed;
    int failed; /* runs the simulator refused (reported as they happen) */
    double log_lb_ratio; /* sum of log(max_l / LB) */
};

/* Targets missed or runs failed; main exits with bit 0 set if any. */
static int misses;

/* -R: the main run has named every refused or ignored file already */
static int quiet_load;

/* Parse and check one map; on failure, the reason is in why (no output). */
static int load_text(struct map *m, const char *name, const char *text, size_t len,
                     char *why, size_t cap)
{
    char msg[160];
    int rc = mapload_parse(text, len, VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H, &m->w, &m->h,
                           m->blocked, msg, sizeof msg);
    if (rc != 0) {
        snprintf(why, cap, "%s%s", msg,
                 rc == VIGIL_ERR_LIMIT ? " (raise the grid limits: see docs/integration.md,"
                                         " 'Limits')" : "");
        return -1;
    }
    if (pgopt_check(m->w, m->h, m->blocked, msg, sizeof msg) != 0) {
        snprintf(why, cap, "%s", msg);
        return -1;
    }
    snprintf(m->name, sizeof m->name, "%s", name);
    m->free_cells = 0;
    m->start = VIGIL_GRID_NONE;
    for (int c = 0; c < m->w * m->h; c++) {
        if (!m->blocked[c]) {
            m->free_cells++;
            if (m->start == VIGIL_GRID_NONE) {
                m->start = (uint16_t)c; /* first free cell in row-major order */
            }
        }
    }
    if (pgopt_solve(m->w, m->h, m->blocked, PG_FLOOR, PG_ITERS, m->p, &m->prep) != 0) {
        snprintf(why, cap, "PatrolGRAPH* optimiser out of memory");
        return -1;
    }
    return 0;
}

static long lower_bound(const struct map *m, int nuav, int d)
{
    static uint16_t dist[VIGIL_GRID_MAX_CELLS], q[VIGIL_GRID_MAX_CELLS];
    static long cnt[VIGIL_GRID_MAX_CELLS + 1];
    int n = m->w * m->h, head = 0, tail = 0, maxd = 0;
    if (m->start >= n) { /* load_text refuses maps without a free cell */
        return 0;
    }
    for (int c = 0; c < n; c++) {
        dist[c] = 0xFFFF;
    }
    dist[m->start] = 0;
    q[tail++] = m->start;
    while (head < tail) {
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
    memset(cnt, 0, sizeof cnt);
    for (int c = 0; c < n; c++) {
        if (dist[c] != 0xFFFF) {
            cnt[dist[c]]++;
        }
    }
    long lb = ((long)m->free_cells * d - 1 + nuav - 1) / nuav;
    long atleast = 0;
    for (int r = maxd; r >= 1; r--) {
        atleast += cnt[r];
        long v = r - 1 + (d * atleast + nuav - 1) / nuav;
        lb = v > lb ? v : lb;
    }
    return lb;
}

static struct stats run(const struct map *m, int alg, int nuav, int d, int seeds,
                        double rcomm, int chunks, long lb)
{
    struct stats s;
    memset(&s, 0, sizeof s);
    for (int k = 0; k < seeds; k++) {
        struct gridsim_cfg c = {m->w, m->h, m->blocked, m->start, nuav, (uint16_t)d,
                                alg, (uint64_t)(1000 + k), m->p, rcomm, chunks, 0,
                                0, 0, 0, 0, 0, 0};
        struct gridsim_result r;
        int rc = gridsim_run(&c, &r);
        if (rc != 0) {
            fflush(stdout);
            /* gridsim returns vigil_grid_init's and _next's codes, and -1 / -2
             * of its own, which share their values with INVAL / RANGE */
            fprintf(stderr, "bench-grid: run failed: %s, %s, M = %d, D = %d, seed %d: gridsim"
                    " error %d (%s)\n", m->name, alg_name[alg], nuav, d, 1000 + k, rc,
                    rc == -1   ? "bad configuration or out of memory"
                    : rc == -2 ? "a field out of range, or a teammate's payload refused"
                               : vigil_strerror(rc));
            s.failed++;
            misses++;
            continue;
        }
        s.max_l += r.max_l;
        s.max_l_sd += (double)r.max_l * r.max_l;
        s.sum_l += r.sum_l;
        s.sigma += r.sigma;
        s.cover += r.cover_tick;
        s.end += r.end_tick;
        for (int i = 0; i < nuav; i++) {
            s.home += r.home[i];
        }
        s.completed += r.completed;
        if (lb > 0) {
            s.log_lb_ratio += log((double)r.max_l / lb);
        }
        s.runs++;
    }
    s.runs += s.failed; /* shown as not ok */
    seeds = seeds - s.failed > 0 ? seeds - s.failed : 1;
    s.max_l /= seeds;
    s.max_l_sd = sqrt(fmax(0.0, s.max_l_sd / seeds - s.max_l * s.max_l));
    s.sum_l /= seeds;
    s.sigma /= seeds;
    s.cover /= seeds;
    s.end /= seeds;
    s.home /= seeds * nuav;
    return s;
}

/* Loss models of the radio table: the harness's independent loss and
 * its Gilbert-Elliott example (docs/scenario.md: loss = 0.1; burst =
 * 0.01 0.2 0 0.8). */
struct loss_model {
    const char *name;
    int kind;
    double p, gb, bg, lg, lb;
};
static const struct loss_model losses[3] = {
    {"none", 0, 0, 0, 0, 0, 0},
    {"bern0.1", 1, 0.1, 0, 0, 0, 0},
    {"GE", 2, 0, 0.01, 0.2, 0.0, 0.8},
};

struct rstats {
    double max_l, frames_per, bytes_per;
    int runs, completed;
};

static struct rstats run_radio(const struct map *m, int alg, int nuav, int seeds, double rcomm,
                               const struct loss_model *lm)
{
    struct rstats s;
    memset(&s, 0, sizeof s);
    for (int k = 0; k < seeds; k++) {
        struct gridsim_cfg c = {m->w, m->h, m->blocked, m->start, nuav, 1, alg,
                                (uint64_t)(1000 + k), m->p, rcomm, 1, 0,
                                lm->kind, lm->p, lm->gb, lm->bg, lm->lg, lm->lb};
        struct gridsim_result r;
        s.runs++;
        if (gridsim_run(&c, &r) != 0) {
            misses++;
            continue;
        }
        s.completed += r.completed;
        s.max_l += (double)r.max_l / seeds;
        s.frames_per += (double)r.frames / (r.decisions ? r.decisions : 1) / seeds;
        s.bytes_per += (double)r.bytes / (r.decisions ? r.decisions : 1) / seeds;
    }
    return s;
}

/* The radio table on the 64 x 64 maps (a build with 64 x 64 limits, -R):
 * max l_i against range (4, 8, 16 cells, all-to-all) and loss for Node
 * Count and the partition chooser, 8 UAVs, D = 1, one INTENT per decision
 * and one GRID chunk per UAV per tick. Targets: PART below NC at every
 * range and loss; PART at range 8 within 1.5 x its all-to-all result under
 * the same loss. */
static void radio64_section(struct map *maps, int n, int seeds)
{
    static const double rc[4] = {0, 16, 8, 4};
    const int nuav = 8;
    int any = 0;
    printf("\n== Radio range on 64x64 maps: %d UAVs, D = 1, %d seeds; INTENT to teammates in\n"
           "   range at once, one GRID chunk per UAV per tick; loss per delivery: none,\n"
           "   Bernoulli 0.1, Gilbert-Elliott (p_gb 0.01, p_bg 0.2, loss 0 / 0.8); frames and\n"
           "   bytes sent per decision per UAV (keyless envelope, 14 bytes a frame)\n",
           nuav, seeds);
    printf("%-18s %-8s %6s %10s %10s %8s %8s %10s %5s\n", "map", "loss", "Rcomm", "NC max l",
           "PART max l", "PART/NC", "/all", "frames,B", "ok");
    for (int i = 0; i < n; i++) {
        if (maps[i].w != 64 || maps[i].h != 64) {
            continue;
        }
        any++;
        for (int l = 0; l < 3; l++) {
            double all = 0;
            for (int r = 0; r < 4; r++) {
                struct rstats sn = run_radio(&maps[i], VIGIL_GRID_NC, nuav, seeds, rc[r], &losses[l]);
                struct rstats sp = run_radio(&maps[i], VIGIL_GRID_PART, nuav, seeds, rc[r],
                                             &losses[l]);
                all = r == 0 ? sp.max_l : all;
                char rs[16];
                snprintf(rs, sizeof rs, rc[r] > 0 ? "%.0f" : "inf", rc[r]);
                int beat = sp.max_l < sn.max_l, near = rc[r] != 8 || sp.max_l <= 1.5 * all;
                int ok = sp.completed == sp.runs && sn.completed == sn.runs;
                printf("%-18s %-8s %6s %10.1f %10.1f %8.3f %8.3f %4.2f,%5.1f %2d/%-2d%s%s%s\n",
                       l == 0 && r == 0 ? maps[i].name : "", r == 0 ? losses[l].name : "", rs,
                       sn.max_l, sp.max_l, sp.max_l / sn.max_l, sp.max_l / all, sp.frames_per,
                       sp.bytes_per, sp.completed, sp.runs, beat ? "" : "  MISSED (PART < NC)",
                       near ? "" : "  MISSED (range 8 <= 1.5 x all-to-all)",
                       ok ? "" : "  MISSED (must always complete)");
                misses += !beat + !near + !ok;
            }
        }
    }
    if (any == 0) {
        printf("   (no 64x64 map among these)\n");
    }
}

static void uniform_p(const struct map *m, uint16_t *p)
{
    for (int c = 0; c < m->w * m->h; c++) {
        int x = c % m->w, y = c / m->w, open[4], deg = 0;
        open[0] = y > 0 && !m->blocked[c - m->w];
        open[1] = x + 1 < m->w && !m->blocked[c + 1];
        open[2] = y + 1 < m->h && !m->blocked[c + m->w];
        open[3] = x > 0 && !m->blocked[c - 1];
        for (int k = 0; k < 4; k++) {
            open[k] = open[k] && !m->blocked[c];
            deg += open[k];
        }
        int first = 1;
        for (int k = 0; k < 4; k++) {
            p[4 * c + k] = 0;
            if (open[k]) {
                p[4 * c + k] = (uint16_t)(32768 / deg + (first ? 32768 % deg : 0));
                first = 0;
            }
        }
    }
}

static const struct map *layout(const char *name)
{
    static struct map maps[16];
    static int n;
    for (int i = 0; i < n; i++) {
        if (strcmp(maps[i].name, name) == 0) {
            return &maps[i];
        }
    }
    const struct grid_layout *l = grid_layout_find(name);
    char why[256] = "no such layout";
    if (n == 16) {
        snprintf(why, sizeof why, "more than 16 layouts");
    }
    if (l == NULL || n == 16 ||
        load_text(&maps[n], name, l->text, strlen(l->text), why, sizeof why) != 0) {
        fprintf(stderr, "bench-grid: layout %s: %s\n", name, why);
        exit(1);
    }
    return &maps[n++];
}

static void pct(double ours, double paper)
{
    if (paper > 0) {
        printf(" %+5.0f%%", 100.0 * (ours - paper) / paper);
    } else {
        printf("       ");
    }
}

static void table1(int seeds)
{
    static const int dv[4] = {10, 5, 2, 1};
    static const double paper[4][4] = {
        {178, 160, 250, 178}, {98, 79, 134, 108}, {51, 35, 75, 57}, {17, 17, 34, 47}};
    const struct map *m = layout("m0-4-4");
    struct stats st[4][NALG];
    printf("\n== Table I: one UAV, 4x4 grid without holes, start (0,0), %d seeds\n", seeds);
    printf("   max l_i (search moves, trip home excluded): ours / paper (difference)\n");
    printf("%4s", "D");
    for (int a = 0; a < NALG; a++) {
        printf(" %22s", alg_name[a]);
    }
    printf("\n");
    for (int i = 0; i < 4; i++) {
        printf("%4d", dv[i]);
        for (int a = 0; a < NALG; a++) {
            st[i][a] = run(m, a, 1, dv[i], seeds, 0, 0, 0);
            if (a < 4) {
                printf("  %6.1f / %4.0f", st[i][a].max_l, paper[i][a]);
                pct(st[i][a].max_l, paper[i][a]);
            } else {
                printf("  %6.1f %14s", st[i][a].max_l, "");
            }
        }
        printf("\n");
    }
    printf("   Differences over 20%%, and what in the paper's setup could explain them:\n");
    for (int a = 0; a < 4; a++) {
        int any = 0;
        for (int i = 0; i < 4; i++) {
            double d = (st[i][a].max_l - paper[i][a]) / paper[i][a];
            if (fabs(d) > 0.2) {
                if (!any) {
                    printf("   - %s:", alg_name[a]);
                }
                printf("%s D = %d: %+.0f%%", any ? ";" : "", dv[i], 100 * d);
                if (a == VIGIL_GRID_LRTA) {
                    printf(" (paper %.0f, optimum F D - 1 = %d)", paper[i][a], 16 * dv[i] - 1);
                } else if (a == VIGIL_GRID_NC) {
                    double se = st[i][a].max_l_sd / sqrt(5.0);
                    double gap = fabs(st[i][a].max_l - paper[i][a]);
                    printf(" (gap %.1f vs a 5-trial standard error of %.1f: %s)", gap, se,
                           gap <= 2.5 * se ? "within sampling noise" : "more than noise");
                }
                any = 1;
            }
        }
        if (!any) {
            continue;
        }
        printf(".\n");
        if (a == VIGIL_GRID_NC) {
            printf("     The paper averages 5 trials. The start cell and the tie rule are not\n"
                   "     given (we start in a corner, ties uniform); a row where ours is longer\n"
                   "     and one where it is shorter do not point to one systematic cause such\n"
                   "     as counting the trip home.\n");
        } else if (a == VIGIL_GRID_LRTA) {
            printf("     The paper's values sit at or near the optimum. Algorithm 3 as printed\n"
                   "     (oneof = uniform ties) wanders once every u* is set; breaking ties by\n"
                   "     fewest visits u instead gives +9%%, +13%%, +10%%, +17%% here (D = 10, 5, 2,\n"
                   "     1) but puts multi-UAV LRTA* 13-36%% below Table II, where the literal\n"
                   "     rule matches; so the paper's code likely differs between its single-\n"
                   "     and multi-robot runs, or in a detail not given. We keep the literal rule.\n");
        } else if (a == VIGIL_GRID_EC) {
            printf("     Edge Counting depends on the per-vertex edge order, which the paper\n"
                   "     does not give: from the corner, D = 1 takes 81 moves with N,E,S,W order\n"
                   "     and 47 rotated by one; we average over seeded orders.\n");
        } else {
            printf("     PatrolGRAPH* depends on the p_ij the paper computed; ours are exact\n"
                   "     least squares with floor %.2f.\n", PG_FLOOR);
        }
    }
}

struct prow {
    const char *label, *layout;
    int nuav, d;
    double paper[4][3]; /* NC, LRTA*, EC, PG*: max l_i, sum l_i, sigma; -1 unknown */
};

/* check15: Node Count must land within 15 % of the paper's max l_i. */
static void set_table(const char *title, const struct prow *rows, int nrows, int seeds,
                      int check15)
{
    printf("\n== %s (%d seeds)\n", title, seeds);
    printf("%-10s %-6s %8s %8s %7s   %8s %8s %6s %6s\n", "row", "alg", "max l_i",
           "paper", "diff", "sum l_i", "paper", "sigma", "sigmaP");
    for (int r = 0; r < nrows; r++) {
        const struct map *m = layout(rows[r].layout);
        for (int a = 0; a < NALG; a++) {
            struct stats s = run(m, a, rows[r].nuav, rows[r].d, seeds, 0, 0, 0);
            printf("%-10s %-6s %8.1f", a == 0 ? rows[r].label : "", alg_name[a], s.max_l);
            if (a < 4 && rows[r].paper[a][0] > 0) {
                printf(" %8.0f", rows[r].paper[a][0]);
                pct(s.max_l, rows[r].paper[a][0]);
                if (check15 && a == VIGIL_GRID_NC &&
                    fabs(s.max_l - rows[r].paper[a][0]) > 0.15 * rows[r].paper[a][0]) {
                    printf(" MISSED (NC within 15 %% of the paper)");
                    misses++;
                }
                printf("   %8.1f %8.0f %6.2f %6.3g\n", s.sum_l, rows[r].paper[a][1], s.sigma,
                       rows[r].paper[a][2]);
            } else {
                printf(" %8s %7s   %8.1f %8s %6.2f %6s\n", a < 4 ? "?" : "", "", s.sum_l,
                       a < 4 ? "?" : "", s.sigma, "");
            }
        }
    }
}

static void table2(int seeds)
{
    static const struct prow set1[] = {
        {"4x4", "m1-4-4", 3, 1, {{7, 19, .394}, {7, 24, .558}, {18, 52, .605}, {25, 74, .662}}},
        {"6x6", "m1-6-6", 3, 1, {{20, 60, .673}, {19, 56, .773}, {69, 203, 1.15}, {65, 192, .908}}},
        {"8x8", "m1-8-8", 3, 1, {{37, 109, .785}, {43, 125, .558}, {142, 442, 1.32}, {150, 447, 1.17}}},
    };
    static const struct prow set2[] = {
        {"M1", "m1-6-6", 3, 1, {{20, 58, .605}, {23, 68, .762}, {59, 175, 1.04}, {61, 182, .836}}},
        {"M2", "m2-6-6", 3, 1, {{16, 45, .625}, {20, 60, .490}, {56, 167, .860}, {66, 193, 1.19}}},
        {"M3", "m3-6-6", 3, 1, {{19, 55, .394}, {16, 46, .840}, {46, 133, .958}, {69, 204, 1.39}}},
    };
    static const struct prow set3[] = {
        {"2 UAVs", "m1-6-6", 2, 1, {{27, 54, .341}, {26, 50, .624}, {75, 148, .974}, {88, 174, .832}}},
        {"4 UAVs", "m1-6-6", 4, 1, {{14, 54, .615}, {19, 72, .387}, {44, 171, .800}, {51, 201, .852}}},
        {"6 UAVs", "m1-6-6", 6, 1, {{11, 60, .770}, {15, 85, .725}, {42, 244, 1.06}, {41, 241, .539}}},
    };
    static const struct prow set4[] = {
        {"D=10", "m1-6-6", 3, 10, {{-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}}},
        {"D=5", "m1-6-6", 3, 5, {{-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}}},
        {"D=2", "m1-6-6", 3, 2, {{-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}}},
        {"D=1", "m1-6-6", 3, 1, {{20, 58, .605}, {23, 68, .762}, {59, 175, 1.04}, {61, 182, .836}}},
    };
    printf("\nTable II: every UAV starts on the first free cell in row-major order, listed\n"
           "above per layout ((0,0), except (1,0) on m1-4-4); layouts are ours (Fig. 1 was\n"
           "lost): m1-4-4 two corners blocked, m1-6-6 / m1-8-8 a central 2x2 hole,\n"
           "m2-6-6 four holes one cell from the border, m3-6-6 the same plus a blocked\n"
           "corner (two degree-1 cells). Paper sigma printed as given, not judged.\n");
    set_table("Table II Set 1: M1 grid, 3 UAVs, D = 1", set1, 3, seeds, 1);
    set_table("Table II Set 2: 6x6, 3 UAVs, D = 1", set2, 3, seeds, 0);
    set_table("Table II Set 3: 6x6 M1, D = 1", set3, 3, seeds, 1);
    set_table("Table II Set 4: 6x6 M1, 3 UAVs (paper rows garbled; D = 1 row is"
              " Set 2's M1, same configuration)", set4, 4, seeds, 0);
    printf("\nNode Count within 15 %% of the paper's max l_i on Sets 1 and 3: %s\n",
           misses == 0 ? "met" : "MISSED");
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Whole file into buf (cap bytes); the length, or -1 with the reason. */
static long read_file(const char *path, char *buf, size_t cap, char *why, size_t wcap)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(why, wcap, "cannot open: %s", strerror(errno));
        return -1;
    }
    errno = 0;
    size_t len = fread(buf, 1, cap, f);
    int err = ferror(f) ? (errno ? errno : EIO) : 0, more = len == cap && fgetc(f) != EOF;
    fclose(f);
    if (err) {
        snprintf(why, wcap, "read error: %s", strerror(err));
        return -1;
    }
    if (more) {
        snprintf(why, wcap, "larger than %zu bytes, more than any %ux%u map", cap,
                 VIGIL_GRID_MAX_W, VIGIL_GRID_MAX_H);
        return -1;
    }
    if (len == 0) {
        snprintf(why, wcap, "empty file, not a Moving AI map");
        return -1;
    }
    return (long)len;
}

/* Every *.map of dir, in name order. Returns the maps loaded (>= 0) and
 * *refused, or -1 if dir cannot be read. */
static int load_dir(const char *dir, struct map **out, int *refused)
{
    DIR *d = opendir(dir);
    *refused = 0;
    if (d == NULL) {
        fprintf(stderr, "bench-grid: cannot open maps directory %s: %s\n", dir,
                strerror(errno));
        return -1;
    }
    char **names = NULL;
    size_t n = 0, cap = 0, ignored = 0;
    char ignored_list[200] = "";
    int truncated = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t l = strlen(e->d_name);
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        if (l <= 4 || strcmp(e->d_name + l - 4, ".map") != 0) {
            size_t used = strlen(ignored_list);
            if (truncated) {
                /* names while they fit; the count is always complete */
            } else if (used + l + 8 < sizeof ignored_list) {
                snprintf(ignored_list + used, sizeof ignored_list - used, "%s%s",
                         ignored ? ", " : "", e->d_name);
            } else {
                snprintf(ignored_list + used, sizeof ignored_list - used, ", ...");
                truncated = 1;
            }
            ignored++;
            continue;
        }
        {
            if (n == cap) {
                cap = cap ? 2 * cap : 64;
                char **nn = realloc(names, cap * sizeof *names);
                if (nn == NULL) {
                    fprintf(stderr, "bench-grid: out of memory listing %s\n", dir);
                    exit(1);
                }
                names = nn;
            }
            names[n++] = strdup(e->d_name);
        }
    }
    closedir(d);
    if (ignored > 0 && !quiet_load) {
        fflush(stdout);
        fprintf(stderr, "bench-grid: ignored %zu entr%s of %s without the .map suffix: %s\n",
                ignored, ignored == 1 ? "y" : "ies", dir, ignored_list);
    }
    qsort(names, n, sizeof names[0], cmp_str);
    struct map *maps = calloc(n ? n : 1, sizeof *maps);
    static char text[1 << 17]; /* a 255 x 255 map with CRLF is 66 KB */
    if (maps == NULL) {
        fprintf(stderr, "bench-grid: out of memory for %zu maps\n", n);
        exit(1);
    }
    int k = 0;
    for (size_t i = 0; i < n; i++) {
        char path[4096], why[320];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        long len = read_file(path, text, sizeof text, why, sizeof why);
        names[i][strlen(names[i]) - 4] = '\0';
        if (len > 0 && load_text(&maps[k], names[i], text, (size_t)len, why, sizeof why) == 0) {
            k++;
        } else {
            if (!quiet_load) {
                fflush(stdout);
                fprintf(stderr, "bench-grid: skipped %s: %s\n", path, why);
            }
            (*refused)++;
        }
        free(names[i]);
    }
    free(names);
    printf("\n== Maps from %s: %d of %zu .map file(s) loaded, %d refused%s\n", dir, k, n,
           *refused, *refused ? " (reasons above)" : "");
    *out = maps;
    return k;
}

static void maps_section(struct map *maps, int n, int seeds)
{
    static const int teams[4] = {1, 3, 6, 10}, dv[2] = {1, 3};
    printf("\n== Maps: every chooser, UAVs start together at the first free cell in\n"
           "   row-major order; %d seeds; moves exclude the trip home; LB = max(ceil((F D - 1)/M),\n"
           "   max_r r - 1 + ceil(D N_r / M)); 'cover' = ticks until every cell truly had D\n"
           "   visits; 'ok' = runs where every UAV finished at home\n", seeds);
    for (int i = 0; i < n; i++) {
        printf("   %-18s %2ux%-2u F = %4d  start (%d,%d)  PG* p: LS rms %.2e, stationary max"
               " |N pi - 1| %.3f\n",
               maps[i].name, maps[i].w, maps[i].h, maps[i].free_cells,
               maps[i].start % maps[i].w, maps[i].start / maps[i].w, maps[i].prep.ls_rms,
               maps[i].prep.stat_maxdev);
    }
    printf("%-18s %3s %2s %5s %-6s %8s %9s %8s %7s %5s\n", "map", "M", "D", "LB", "alg",
           "max l_i", "sum l_i", "cover", "max/LB", "ok");
    double logsum = 0;
    int logn = 0, fails = 0;
    double worst = 0;
    for (int i = 0; i < n; i++) {
        for (int t = 0; t < 4; t++) {
            for (int di = 0; di < 2; di++) {
                long lb = lower_bound(&maps[i], teams[t], dv[di]);
                struct stats st[NALG];
                for (int a = 0; a < NALG; a++) {
                    st[a] = run(&maps[i], a, teams[t], dv[di], seeds, 0, 0, lb);
                    printf("%-18s %3d %2d %5ld %-6s %8.1f %9.1f %8.1f %7.2f %2d/%-2d\n",
                           a == 0 ? maps[i].name : "", teams[t], dv[di], lb, alg_name[a],
                           st[a].max_l, st[a].sum_l, st[a].cover, st[a].max_l / lb,
                           st[a].completed, st[a].runs);
                }
                if (maps[i].w == 32 && maps[i].h == 32 && teams[t] >= 3 && dv[di] == 1) {
                    double ratio = st[VIGIL_GRID_FRONTIER].max_l / st[VIGIL_GRID_NC].max_l;
                    worst = ratio > worst ? ratio : worst;
                    fails += ratio > 0.5;
                    logsum += st[VIGIL_GRID_FRONTIER].log_lb_ratio;
                    logn += st[VIGIL_GRID_FRONTIER].runs;
                    printf("%-18s   -> FRONT / NC max l_i = %.3f (target <= 0.5)\n", "", ratio);
                }
            }
        }
    }
    if (logn == 0) {
        printf("\nTargets on 32x32 maps: not checked (no 32x32 map among these)\n");
    }
    if (logn > 0) {
        double gm = exp(logsum / logn);
        printf("\nTargets on 32x32 maps, M >= 3, D = 1 (%d runs): worst FRONT/NC = %.3f"
               " (target <= 0.5: %s), geometric mean FRONT max l_i / LB = %.3f"
               " (target <= 1.4: %s)\n",
               logn, worst, fails == 0 ? "met" : "MISSED", gm, gm <= 1.4 ? "met" : "MISSED");
        misses += (fails != 0) + (gm > 1.4);
    }
}

/* Map class from a Moving AI file name: the part before the first '-'
 * (empty, random, room, maze, warehouse; anything else is a game map);
 * mazes with 1-cell corridors (maze-W-H-1) are reported, not gated. */
static const char *map_class(const char *name, int *gated)
{
    static const char *known[][2] = {{"empty", "open"}, {"random", "random"}, {"room", "rooms"},
                                     {"maze", "maze"}, {"warehouse", "warehouse"}};
    *gated = 1;
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
        size_t l = strlen(known[i][0]);
        if (strncmp(name, known[i][0], l) == 0 && name[l] == '-') {
            const char *last = strrchr(name, '-');
            if (i == 3 && last != NULL && strcmp(last, "-1") == 0) {
                *gated = 0;
                return "maze-1";
            }
            return known[i][1];
        }
    }
    return "game";
}

#define PART_CLASSES 8

/* The partition chooser's targets: per map class, the geometric mean of
 * max l_i / LB over M = 3, 4, 6, 8 (D = 1: <= 1.25; D = 2, 3: <= 1.3),
 * and on every map, M >= 3, D = 1: max l_i <= 0.40 x Node Count's. */
static void part_section(struct map *maps, int n, int seeds)
{
    static const int teams[4] = {3, 4, 6, 8};
    static const double limit[3] = {1.25, 1.3, 1.3};
    const char *cls[PART_CLASSES];
    double logsum[PART_CLASSES][3];
    int logn[PART_CLASSES][3], gate[PART_CLASSES], ncls = 0, nc_miss = 0, nc_unreach = 0;
    double nc_worst = 0;
    memset(logsum, 0, sizeof logsum);
    memset(logn, 0, sizeof logn);
    printf("\n== PART (partition chooser) against LB and Node Count: M = 3, 4, 6, 8;"
           " D = 1, 2, 3;\n   %d seeds; UAVs start together as above\n", seeds);
    printf("%-18s %-9s %3s %2s %5s %8s %7s %8s %7s\n", "map", "class", "M", "D", "LB",
           "PART", "/LB", "NC", "PART/NC");
    for (int i = 0; i < n; i++) {
        int gated;
        const char *c = map_class(maps[i].name, &gated);
        int k = 0;
        while (k < ncls && strcmp(cls[k], c) != 0) {
            k++;
        }
        if (k == ncls && ncls < PART_CLASSES) {
            cls[ncls] = c;
            gate[ncls++] = gated;
        }
        if (k >= PART_CLASSES) {
            k = PART_CLASSES - 1;
        }
        for (int t = 0; t < 4; t++) {
            for (int d = 1; d <= 3; d++) {
                long lb = lower_bound(&maps[i], teams[t], d);
                struct stats sp = run(&maps[i], VIGIL_GRID_PART, teams[t], d, seeds, 0, 0, lb);
                logsum[k][d - 1] += sp.log_lb_ratio;
                logn[k][d - 1] += sp.runs;
                printf("%-18s %-9s %3d %2d %5ld %8.1f %7.3f", t == 0 && d == 1 ? maps[i].name : "",
                       t == 0 && d == 1 ? c : "", teams[t], d, lb, sp.max_l, sp.max_l / lb);
                if (d == 1) {
                    struct stats sn = run(&maps[i], VIGIL_GRID_NC, teams[t], 1, seeds, 0, 0, lb);
                    /* where 0.40 x NC is below LB no chooser can meet it:
                     * printed as unreachable, not counted */
                    double r = sp.max_l / sn.max_l;
                    int reach = 0.40 * sn.max_l >= (double)lb;
                    int bad = gated && reach && r > 0.40;
                    nc_worst = gated && reach && r > nc_worst ? r : nc_worst;
                    nc_miss += bad;
                    nc_unreach += gated && !reach;
                    printf(" %8.1f %7.3f%s", sn.max_l, r,
                           bad ? "  MISSED (<= 0.40)"
                               : (reach ? "" : "  (0.40 x NC < LB: unreachable)"));
                }
                int ok = sp.completed == sp.runs;
                printf("%s\n", ok ? "" : "  MISSED (must always complete)");
                misses += !ok;
            }
        }
    }
    printf("\nPART targets, geometric mean of max l_i / LB over M = 3, 4, 6, 8 per map class:\n");
    for (int k = 0; k < ncls; k++) {
        printf("   %-9s", cls[k]);
        for (int d = 0; d < 3; d++) {
            double gm = logn[k][d] ? exp(logsum[k][d] / logn[k][d]) : 0.0;
            int bad = gate[k] && gm > limit[d];
            misses += bad;
            printf("  D = %d: %.3f (<= %.2f: %s)", d + 1, gm, limit[d],
                   gate[k] ? (bad ? "MISSED" : "met") : "reported, not gated");
        }
        printf("\n");
    }
    misses += nc_miss != 0;
    printf("PART / NC max l_i, M >= 3, D = 1, worst over the gated maps where 0.40 x NC >= LB:"
           " %.3f (<= 0.40: %s); %d case(s) unreachable\n",
           nc_worst, nc_miss ? "MISSED" : "met", nc_unreach);
}

static void radio_section(struct map *maps, int n, int seeds)
{
    static const double rc[4] = {0, 8, 4, 2};
    static const int teams[2] = {3, 10};
    static const int algs[2] = {VIGIL_GRID_NC, VIGIL_GRID_FRONTIER};
    printf("\n== Radio range: INTENT to teammates within Rcomm cells at once, one GRID\n"
           "   chunk per UAV per tick; D = 1; %d seeds; 'end' = ticks until the last UAV\n"
           "   is home\n", seeds);
    int any = 0;
    for (int i = 0; i < n; i++) {
        any += maps[i].w == 32 && maps[i].h == 32;
    }
    if (any == 0) {
        printf("   (run on 32x32 maps only; there is none among these)\n");
        return;
    }
    printf("%-18s %3s %-6s %6s %8s %9s %8s %8s %5s\n", "map", "M", "alg", "Rcomm", "max l_i",
           "sum l_i", "cover", "end", "ok");
    for (int i = 0; i < n; i++) {
        if (maps[i].w != 32 || maps[i].h != 32) {
            continue;
        }
        for (int t = 0; t < 2; t++) {
            for (int a = 0; a < 2; a++) {
                for (int r = 0; r < 4; r++) {
                    struct stats s = run(&maps[i], algs[a], teams[t], 1, seeds, rc[r], 1, 0);
                    char rs[16];
                    if (rc[r] > 0) {
                        snprintf(rs, sizeof rs, "%.0f", rc[r]);
                    } else {
                        snprintf(rs, sizeof rs, "inf");
                    }
                    printf("%-18s %3d %-6s %6s %8.1f %9.1f %8.1f %8.1f %2d/%-2d%s\n",
                           (t == 0 && a == 0 && r == 0) ? maps[i].name : "", teams[t],
                           alg_name[algs[a]], rs, s.max_l, s.sum_l, s.cover, s.end,
                           s.completed, s.runs,
                           s.completed == s.runs ? "" : "  MISSED (must always complete)");
                    misses += s.completed != s.runs;
                }
            }
        }
    }
}

int main(int argc, char **argv)
{
    int seeds_tab = 50, seeds_maps = 20, radio64 = 0, seeds_given = 0;
    const char *dir = NULL;
    for (int i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "-s") == 0 || strcmp(argv[i], "-S") == 0) && i + 1 < argc) {
            char *end;
            long v = strtol(argv[i + 1], &end, 10);
            if (*end != '\0' || v < 1 || v > 100000) {
                fprintf(stderr, "bench-grid: %s %s: seeds must be a number in [1, 100000]\n",
                        argv[i], argv[i + 1]);
                return 2;
            }
            *(argv[i][1] == 's' ? &seeds_tab : &seeds_maps) = (int)v;
            seeds_given |= argv[i][1] == 'S';
            i++;
        } else if (strcmp(argv[i], "-R") == 0) {
            radio64 = 1;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "usage: bench_grid [-s seeds_tables] [-S seeds_maps] [-R] [maps_dir]\n");
            return 2;
        } else if (argv[i][0] != '\0') {
            if (dir != NULL) {
                fprintf(stderr, "bench-grid: one maps directory only (%s, %s)\n", dir, argv[i]);
                return 2;
            }
            dir = argv[i];
        }
    }
    if (radio64) {
        struct map *maps = NULL;
        quiet_load = 1;
        int refused = 0, n = dir != NULL ? load_dir(dir, &maps, &refused) : 0;
        if (n > 0) {
            radio64_section(maps, n, seeds_given ? seeds_maps : 5);
        }
        free(maps);
        if (misses != 0) {
            printf("\nbench-grid: %d radio target(s) MISSED or run(s) failed\n", misses);
        }
        return (misses != 0 ? 1 : 0) | (n <= 0 ? 2 : 0);
    }
    printf("bench-grid: Nattero et al., Tables I and II, maps, radio range\n");
    printf("PG* uses p_ij from tools/baselines/pgopt (least squares, floor %.2f):\n", PG_FLOOR);
    static const char *lay[] = {"m0-4-4", "m1-4-4", "m0-6-6", "m1-6-6", "m2-6-6", "m3-6-6",
                                "m1-8-8"};
    for (int i = 0; i < 7; i++) {
        const struct map *m = layout(lay[i]);
        struct pgopt_report u;
        uint16_t *pu = calloc(4u * m->w * m->h, sizeof(uint16_t));
        uniform_p(m, pu);
        pgopt_evaluate(m->w, m->h, m->blocked, pu, &u);
        free(pu);
        printf("   %-7s F = %2d  start (%d,%d)  optimised: LS rms %.2e, stationary max"
               " |N pi - 1| = %.3f; uniform p: %.2e, %.3f\n",
               m->name, m->free_cells, m->start % m->w, m->start / m->w, m->prep.ls_rms, m->prep.stat_maxdev, u.ls_rms,
               u.stat_maxdev);
    }
    table1(seeds_tab);
    table2(seeds_tab);
    if (dir == NULL) {
        printf("\n== Maps and radio range: skipped (no maps directory; run make bench-grid"
               " MAPS=<dir>)\n");
        return misses != 0;
    }
    struct map *maps = NULL;
    int refused = 0;
    int n = load_dir(dir, &maps, &refused);
    if (n > 0) {
        maps_section(maps, n, seeds_maps);
        part_section(maps, n, seeds_maps);
        radio_section(maps, n, seeds_maps);
    }
    free(maps);
    int rc = misses != 0 ? 1 : 0;
    if (misses != 0) {
        printf("\nbench-grid: %d target(s) MISSED or run(s) failed\n", misses);
    }
    if (n <= 0) {
        printf("\nbench-grid: no map loaded from %s\n", dir);
        rc |= 2;
    }
    if (refused > 0) {
        printf("\nbench-grid: %d map file(s) of %s refused (reasons above)\n", refused, dir);
        rc |= 2;
    }
    return rc;
}
