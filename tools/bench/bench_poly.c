/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_poly.c - benchmark of the polygon planner (make bench-poly).
 *
 *   bench_poly one CASE         plan CASE once (or "random": every seeded
 *                               layout); run under callgrind
 *                               --toggle-collect=vigil_pl_poly_plan; prints
 *                               "CASE planned"
 *   bench_poly table HOST TGT [gate|report]
 *                               two tables. First, at equal coverage: per
 *                               case the core's Q, time cost, cells, turns,
 *                               spurs, uncovered shares, instructions on host
 *                               and M4 (files HOST, TGT: "case count" lines),
 *                               beside the baseline (tools/baselines/
 *                               poly_baseline.c) with its coverage completion:
 *                               Q, time cost, turns, detours, what they added
 *                               to T, uncovered shares. Then both unrepaired:
 *                               the core with cfg.no_repair beside the
 *                               baseline as planned. Exit 1 when a named case
 *                               needs over 50 M instructions on the M4, when
 *                               the core falls below its floor (q_floor
 *                               below: Q and T per named case and on the
 *                               random mean, as measured when the floor was
 *                               last raised), and, with "gate" (the
 *                               default), when against the completed
 *                               baseline the core's mean T on the random
 *                               layouts is above it, its T is at or below it
 *                               on fewer than 95 % of them, or more than 3 %
 *                               above it on any layout or named case (or it
 *                               refuses one the baseline plans). "report"
 *                               prints those misses without failing on them
 *   bench_poly check [N]        make check-baseline: the completion on the
 *                               named cases and random layouts 0 .. N-1
 *                               (default 8) leaves nothing uncovered beyond
 *                               its bound and keeps clear of every obstacle
 *   bench_poly plot CASE DIR    DIR/CASE.gp and data files: the polygons, the
 *                               core's path and the completed baseline's
 *                               (gnuplot)
 *   bench_poly.elf (target)     plans every case on the Cortex-M4, prints
 *                               "case instructions" (FPGAIO counter; QEMU
 *                               with -icount shift=0,sleep=off)
 *
 * Time cost T = L / v + k x turns with v = 5 m/s and k = 3 s per turn (the
 * parameters of struct vigil_plan_cfg). Both Q use the core's
 * L_opt = A_free / (2c), so comparing them compares path lengths.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/plan.h"
#include "poly_cases.h"

#define N_RANDOM 100u

static struct vigil_plan_ws ws;
static struct vigil_path path;
static struct poly_case pc;

#define N_CASES (PC_NAMED + 1)
static const char *case_name(int k)
{
    static const char *const n[N_CASES] = {"cityblock", "lfield", "star", "urban6poly",
                                           "random"};
    return n[k];
}

/* plan case k (random: all layouts); returns layouts planned */
static unsigned run(int k, struct vigil_plan_stats *st)
{
    unsigned planned = 0;
    uint32_t n = k < PC_NAMED ? 1u : N_RANDOM;
    for (uint32_t i = 0; i < n; i++) {
        if (k < PC_NAMED) {
            pc_named(k, &pc);
        } else {
            pc_random(i, &pc);
        }
        struct vigil_plan_cfg cfg = pc_cfg(&pc);
        if (poly_plan(&cfg, &ws, &path, st) == 0) {
            planned++;
        }
    }
    return planned;
}

#ifdef BENCH_POLY_TARGET

#include "m4_ticks.h"

int main(void)
{
    double k_ipt = m4_instr_per_tick();
    printf("# instructions per counter tick: %.2f\n", k_ipt);
    for (int k = 0; k < N_CASES; k++) {
        struct vigil_plan_stats st;
        uint32_t t0 = FPGAIO_COUNTER;
        unsigned planned = run(k, &st);
        uint32_t t1 = FPGAIO_COUNTER;
        printf("%s %.0f\n", case_name(k), (double)(t1 - t0) * k_ipt / (planned ? planned : 1u));
    }
    return 0;
}

#else

#include <errno.h> /* plot() */
#include "close_checked.h"
#include "poly_baseline.h"
#include "poly_cover.h"

static double lookup(const char *file, const char *c)
{
    FILE *f = fopen(file, "r");
    char line[256], name[64];
    double v, out = -1.0;
    if (f == NULL) {
        return -1.0;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        if (line[0] != '#' && sscanf(line, "%63s %lf", name, &v) == 2 && strcmp(name, c) == 0) {
            out = v;
        }
    }
    fclose(f);
    return out;
}

struct agg {
    unsigned n;
    double q, t, cells, turns, spurs, uncov, beyond; /* the core, repaired      */
    double cq, ct, cturns, cdet, addt, cuncov, cbeyond; /* the baseline completed */
    double bq, bt, bcells, bturns, buncov;           /* the baseline as planned */
    double nq, nt, nturns, nuncov; /* the core without coverage repair */
};

/* The targets at equal coverage: the core's T against the completed
 * baseline's, per random layout and per named case. */
struct eqgate {
    unsigned layouts, at_or_below, over3, refused;
    double worst; /* the largest core T / completed baseline T - 1 */
    char worst_name[32];
};

/* Path points in double, for the coverage measure */
static double cx[VIGIL_PATH_MAX_PTS], cy[VIGIL_PATH_MAX_PTS];
static void path_double(void)
{
    for (uint16_t i = 0; i < path.n; i++) {
        cx[i] = path.pt[i].x;
        cy[i] = path.pt[i].y;
    }
}

static double path_uncovered(const struct poly_case *c, float cc)
{
    path_double();
    return pcov_uncovered(c, cc, cx, cy, path.n);
}

/* Share of the open area uncovered beyond the bound (poly_baseline_beyond),
 * *unc the share uncovered at all; -1 when the cells do not fit. */
static double beyond_share(const struct poly_case *c, double cc, const double *px,
                           const double *py, int n, double *unc)
{
    long band = 0, open = 0, b = poly_baseline_beyond(c, cc, px, py, n, &band, &open);
    if (b < 0 || open == 0) {
        *unc = 0;
        return b < 0 ? -1 : 0;
    }
    *unc = (double)(b + band) / (double)open;
    return (double)b / (double)open;
}

/* The unrepaired comparison's misses, printed after its table */
static char eq_log[16384];
static size_t eq_len;
static void eq_note(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = eq_len < sizeof eq_log ? vsnprintf(eq_log + eq_len, sizeof eq_log - eq_len, fmt, ap)
                                   : 0;
    va_end(ap);
    eq_len += k > 0 ? (size_t)k : 0u;
}

/* One case or layout: the core (repaired) against the completed baseline
 * counts in *g; the core with cfg.no_repair against the baseline as
 * planned in *miss_eq. 0 when both planned. */
static int compare(const struct poly_case *c, struct agg *a, struct eqgate *g,
                   unsigned *miss_eq, int named)
{
    struct vigil_plan_cfg cfg = pc_cfg(c);
    struct vigil_plan_stats st;
    struct pb_result br;
    struct pb_fill fl;
    int rc = poly_plan(&cfg, &ws, &path, &st);
    int brc = poly_baseline(c, &br);
    if (rc != 0 || brc != 0) {
        if (rc != 0 && brc == 0) {
            g->refused++;
            printf("  MISS %s: core rc %d (%s), baseline planned\n", c->name, rc,
                   vigil_plan_why(&ws));
        } else if (named) {
            printf("  %s: core rc %d (%s), baseline rc %d: not compared\n", c->name, rc,
                   rc ? vigil_plan_why(&ws) : "ok", brc);
        }
        return -1;
    }
    double bq = st.l_opt / br.length, bt = br.length / PC_SPEED + PC_TURN_S * br.turns;
    int bturns = br.turns;
    double buncov = pcov_uncovered(c, st.c, br.pts_x, br.pts_y, br.points);
    double cunc = 0, cbey = -1;
    if (poly_baseline_complete(c, &br, &fl) == 0) {
        cbey = beyond_share(c, st.c, br.pts_x, br.pts_y, br.points, &cunc);
    }
    if (cbey < 0) {
        g->refused++;
        printf("  MISS %s: the baseline's completion does not fit its arrays\n", c->name);
        return -1;
    }
    double ct = br.length / PC_SPEED + PC_TURN_S * br.turns, ex = st.time / ct - 1.0;
    double unc = 0;
    path_double();
    double bey = beyond_share(c, st.c, cx, cy, path.n, &unc);
    if (!named) {
        g->layouts++;
        g->at_or_below += st.time <= ct + 1e-3;
    }
    if (st.time > ct + 1e-3) {
        printf("  ABOVE %s: core T %.1f s, completed baseline T %.1f s (%+.2f %%)%s\n",
               c->name, st.time, ct, 100.0 * ex, ex > 0.03 ? ", over 3 %" : "");
    }
    g->over3 += ex > 0.03;
    if (ex > g->worst) {
        g->worst = ex;
        snprintf(g->worst_name, sizeof g->worst_name, "%s", c->name);
    }
    a->n++;
    a->q += st.q;
    a->t += st.time;
    a->cells += st.cells;
    a->turns += st.turns;
    a->spurs += st.spurs;
    a->uncov += unc;
    a->beyond += bey;
    a->cq += st.l_opt / br.length;
    a->ct += ct;
    a->cturns += br.turns;
    a->cdet += fl.detours;
    a->addt += ct - bt;
    a->cuncov += cunc;
    a->cbeyond += cbey;
    a->bq += bq;
    a->bt += bt;
    a->bcells += br.cells;
    a->bturns += bturns;
    a->buncov += buncov;
    cfg.no_repair = 1u;
    struct vigil_plan_stats sn;
    rc = poly_plan(&cfg, &ws, &path, &sn);
    if (rc != 0) {
        (*miss_eq)++;
        eq_note("  (no repair) %s: core without repair rc %d (%s)\n", c->name, rc,
               vigil_plan_why(&ws));
    } else {
        if (sn.q + 1e-6 < bq || sn.time > bt + 1e-3) {
            (*miss_eq)++;
            eq_note("  (no repair) %s: core without repair Q %.4f T %.1f s, baseline "
                   "Q %.4f T %.1f s\n", c->name, sn.q, sn.time, bq, bt);
        }
        a->nq += sn.q;
        a->nt += sn.time;
        a->nturns += sn.turns;
        a->nuncov += path_uncovered(c, sn.c);
    }
    return 0;
}

/* The floor: the core's Q and T (repaired, as planned) per named case and
 * on the random mean, measured with make bench-poly (four decimals, 0.1 s).
 * A change that plans worse fails; one that trades Q for T records both
 * anew and says why in its commit. */
static const struct {
    const char *name;
    double q, t;
} floor_[N_CASES] = {
    {"cityblock", 0.7195, 929.6}, {"lfield", 0.8664, 1115.1}, {"star", 0.6829, 669.8},
    {"urban6poly", 0.6037, 293.2}, {"random", 0.7236, 564.2},
};

static int table(const char *host, const char *tgt, int gate)
{
    unsigned miss_eq = 0;
    struct eqgate g;
    memset(&g, 0, sizeof g);
    g.worst = -1e9;
    struct agg all[N_CASES];
    printf("at equal coverage: the core (repaired) beside the baseline with its coverage "
           "completion\n");
    printf("%-10s | %6s %8s %5s %5s %5s %7s %7s %7s %7s | %6s %8s %5s %5s %7s %6s %7s %7s | "
           "%6s\n", "case", "Q", "T (s)", "cells", "turns", "spurs", "uncov%", "beyond%",
           "host Mi", "M4 Mi", "base Q", "base T", "turns", "detrs", "+T (s)", "+T%", "uncov%",
           "beyond%", "dT%");
    for (int k = 0; k < N_CASES; k++) {
        struct agg a;
        memset(&a, 0, sizeof a);
        unsigned layouts = k < PC_NAMED ? 1u : N_RANDOM;
        for (uint32_t i = 0; i < layouts; i++) {
            if (k < PC_NAMED) {
                pc_named(k, &pc);
            } else {
                pc_random(i, &pc);
            }
            char nm[32];
            if (k == PC_NAMED) {
                snprintf(nm, sizeof nm, "random%u", i);
                pc.name = nm;
            }
            (void)compare(&pc, &a, &g, &miss_eq, k < PC_NAMED);
        }
        double n = a.n ? a.n : 1;
        double hi = lookup(host, case_name(k)), ti = lookup(tgt, case_name(k));
        printf("%-10s | %6.3f %8.1f %5.1f %5.1f %5.1f %7.2f %7.2f %7.2f %7.2f | %6.3f %8.1f "
               "%5.1f %5.1f %7.1f %6.1f %7.2f %7.2f | %+6.2f\n", case_name(k), a.q / n, a.t / n,
               a.cells / n, a.turns / n, a.spurs / n, 100.0 * a.uncov / n, 100.0 * a.beyond / n,
               hi / 1e6, ti / 1e6, a.cq / n, a.ct / n, a.cturns / n, a.cdet / n, a.addt / n,
               a.bt > 0 ? 100.0 * a.addt / a.bt : 0.0, 100.0 * a.cuncov / n,
               100.0 * a.cbeyond / n, a.ct > 0 ? 100.0 * (a.t / a.ct - 1.0) : 0.0);
        if (k == PC_NAMED) {
            printf("(random: means over the %u of %u layouts both planned)\n", a.n, layouts);
        }
        all[k] = a;
    }
    unsigned below = 0;
    for (int k = 0; k < N_CASES; k++) {
        double n = all[k].n ? all[k].n : 1, q = all[k].q / n, t = all[k].t / n;
        if (all[k].n == 0 || q + 5e-5 < floor_[k].q || t > floor_[k].t + 0.05) {
            printf("BELOW FLOOR: %s Q %.4f T %.1f s (floor Q %.4f T %.1f s)\n", case_name(k), q,
                   t, floor_[k].q, floor_[k].t);
            below++;
        }
    }
    printf("\nboth without coverage repair: the core with cfg.no_repair beside the "
           "baseline as planned\n%-10s | %6s %8s %5s %7s | %6s %8s %5s %7s\n", "case", "Q",
           "T (s)", "turns", "uncov%", "base Q", "base T", "turns", "uncov%");
    for (int k = 0; k < N_CASES; k++) {
        const struct agg *a = &all[k];
        double n = a->n ? a->n : 1;
        printf("%-10s | %6.3f %8.1f %5.1f %7.2f | %6.3f %8.1f %5.1f %7.2f\n", case_name(k),
               a->nq / n, a->nt / n, a->nturns / n, 100.0 * a->nuncov / n, a->bq / n, a->bt / n,
               a->bturns / n, 100.0 * a->buncov / n);
    }
    fputs(eq_log, stdout);
    unsigned m4 = 0;
    for (int k = 0; k < PC_NAMED; k++) { /* the M4 budget: 50 M per plan */
        double ti = lookup(tgt, case_name(k));
        if (!(ti > 0 && ti <= 50e6)) {
            printf("MISS: %s on the M4 %.1f M instructions (budget 50 M)\n", case_name(k),
                   ti / 1e6);
            m4++;
        }
    }
    const struct agg *r = &all[PC_NAMED];
    double rn = r->n ? r->n : 1, share = g.layouts ? (double)g.at_or_below / g.layouts : 0;
    int mean_ok = r->n > 0 && r->t <= r->ct + 1e-3 * rn, share_ok = share >= 0.95;
    int eq_ok = mean_ok && share_ok && g.over3 == 0 && g.refused == 0;
    const char *rep = !gate ? " (reported, not failing: report mode)" : "";
    printf("bench-poly: M4 budget (every named case <= 50 M instructions): %s\n",
           m4 ? "MISSED" : "met");
    printf("bench-poly: floor (Q and T per named case and random mean no worse than "
           "recorded): %s\n", below ? "MISSED" : "met");
    printf("bench-poly: at equal coverage, mean T on the random layouts: core %.1f s, "
           "completed baseline %.1f s (%+.2f %%; target: at or below): %s%s\n", r->t / rn,
           r->ct / rn, r->ct > 0 ? 100.0 * (r->t / r->ct - 1.0) : 0.0,
           mean_ok ? "met" : "NOT MET", mean_ok ? "" : rep);
    printf("bench-poly: at equal coverage, core T at or below the completed baseline's on "
           "%u of %u random layouts (%.1f %%; target >= 95 %%): %s%s\n", g.at_or_below,
           g.layouts, 100.0 * share, share_ok ? "met" : "NOT MET", share_ok ? "" : rep);
    printf("bench-poly: at equal coverage, worst core T against the completed baseline's "
           "%+.2f %% (%s), %u layout(s) or case(s) over 3 %%, %u the core refused (target: "
           "none over 3 %%, none refused): %s%s\n", 100.0 * g.worst, g.worst_name, g.over3,
           g.refused, g.over3 || g.refused ? "NOT MET" : "met",
           g.over3 || g.refused ? rep : "");
    printf("bench-poly: neither repaired (the core with cfg.no_repair against the baseline "
           "as planned, Q >= and T <= on every case and layout): %u miss(es) (printed for "
           "comparison, not a target)\n", miss_eq);
    return (m4 || below || (gate && !eq_ok)) ? 1 : 0;
}

/* Segment a b against segment c d: 1 when they cross or touch. */
static int seg_meet(double ax, double ay, double bx, double by, double cx0, double cy0,
                    double dx, double dy)
{
    double o1 = (bx - ax) * (cy0 - ay) - (by - ay) * (cx0 - ax);
    double o2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax);
    double o3 = (dx - cx0) * (ay - cy0) - (dy - cy0) * (ax - cx0);
    double o4 = (dx - cx0) * (by - cy0) - (dy - cy0) * (bx - cx0);
    return o1 * o2 < 0 && o3 * o4 < 0;
}

/* Whether the path (local frame) keeps out of every obstacle and inside the
 * area, at least the clearance (less 1 mm) from every edge: no segment
 * crosses an edge, every segment's ends and midpoint are open, and no edge
 * end is closer to a segment, nor a segment end to an edge, than the
 * clearance. Names the first offence. */
static int path_clear(const struct poly_case *c, const double *px, const double *py, int n)
{
    double ox = c->area[0].x, oy = c->area[0].y, d = c->clearance - 1e-3;
    for (int i = 0; i + 1 < n; i++) {
        for (int s3 = 0; s3 < 3; s3++) {
            double x = px[i] + 0.5 * s3 * (px[i + 1] - px[i]) + ox;
            double y = py[i] + 0.5 * s3 * (py[i + 1] - py[i]) + oy;
            int open = pcov_inside(c->area, c->n_area, x, y);
            for (int k = 0, at = 0; open && k < c->n_obst; at += c->obst_n[k++]) {
                open = !pcov_inside(c->obst + at, c->obst_n[k], x, y);
            }
            if (!open) {
                printf("check-baseline: %s: segment %d leaves the open area at (%.2f, %.2f)\n",
                       c->name, i, x - ox, y - oy);
                return 0;
            }
        }
        for (int p = 0, at = 0; p <= c->n_obst; p++) {
            const struct vigil_pt *v = p == 0 ? c->area : c->obst + at;
            int m = p == 0 ? c->n_area : c->obst_n[p - 1];
            at += p == 0 ? 0 : m;
            for (int e = 0, f = m - 1; e < m; f = e++) {
                double ax = v[f].x - ox, ay = v[f].y - oy, bx = v[e].x - ox, by = v[e].y - oy;
                double md = fmin(fmin(pcov_dseg(ax, ay, px[i], py[i], px[i + 1], py[i + 1]),
                                      pcov_dseg(bx, by, px[i], py[i], px[i + 1], py[i + 1])),
                                 fmin(pcov_dseg(px[i], py[i], ax, ay, bx, by),
                                      pcov_dseg(px[i + 1], py[i + 1], ax, ay, bx, by)));
                if (seg_meet(px[i], py[i], px[i + 1], py[i + 1], ax, ay, bx, by) || md < d) {
                    printf("check-baseline: %s: segment %d comes %.3f m from an edge of "
                           "polygon %d (clearance %.2f m)\n", c->name, i,
                           seg_meet(px[i], py[i], px[i + 1], py[i + 1], ax, ay, bx, by) ? 0.0
                                                                                      : md,
                           p, c->clearance);
                    return 0;
                }
            }
        }
    }
    return 1;
}

/* make check-baseline: the baseline's coverage completion on the named
 * cases and the first n random layouts leaves no open cell uncovered beyond
 * its bound, adds to the path without taking any cell's coverage away, and
 * its path stays clear of every obstacle and edge. */
static int check(unsigned n)
{
    unsigned bad = 0, checked = 0;
    for (unsigned k = 0; k < PC_NAMED + n; k++) {
        char nm[32];
        if (k < PC_NAMED) {
            pc_named((int)k, &pc);
        } else {
            pc_random(k - PC_NAMED, &pc);
            snprintf(nm, sizeof nm, "random%u", k - PC_NAMED);
            pc.name = nm;
        }
        struct pb_result br;
        struct pb_fill fl;
        if (poly_baseline(&pc, &br) != 0) {
            printf("check-baseline: %s: the baseline does not plan it, skipped\n", pc.name);
            continue;
        }
        long open = 0, band = 0;
        long far0 = pcov_far(&pc, br.c, br.pts_x, br.pts_y, br.points, NULL, NULL, 0, &open);
        double l0 = br.length;
        int rc = poly_baseline_complete(&pc, &br, &fl);
        long far1 = pcov_far(&pc, br.c, br.pts_x, br.pts_y, br.points, NULL, NULL, 0, &open);
        long beyond = poly_baseline_beyond(&pc, br.c, br.pts_x, br.pts_y, br.points, &band,
                                           &open);
        int closed = br.points > 2 && br.pts_x[0] == br.pts_x[br.points - 1] &&
                     br.pts_y[0] == br.pts_y[br.points - 1];
        int ok = rc == 0 && beyond == 0 && fl.cut == 0 && far1 == band && far1 <= far0 &&
                 br.length >= l0 && closed && path_clear(&pc, br.pts_x, br.pts_y, br.points);
        printf("check-baseline: %s: %d detour(s), +%.1f m, +%d turns; uncovered cells %ld -> "
               "%ld of %ld (the clearance band), %ld beyond the bound: %s\n", pc.name,
               fl.detours, br.length - l0, fl.added_turns, far0, far1, open, beyond,
               ok ? "ok" : "FAILED");
        bad += !ok;
        checked++;
    }
    printf("check-baseline: %u of %u layouts %s\n", checked - bad, checked,
           bad ? "passed: FAILED" : "completed to the bound, clear of the obstacles");
    return bad || checked < PC_NAMED ? 1 : 0;
}

static int find_case(const char *s)
{
    for (int k = 0; k < N_CASES; k++) {
        if (strcmp(s, case_name(k)) == 0) {
            return k;
        }
    }
    return -1;
}

static void write_poly(FILE *f, const struct vigil_pt *v, uint16_t n, double ox, double oy)
{
    for (uint16_t i = 0; i <= n; i++) {
        fprintf(f, "%.3f %.3f\n", v[i % n].x - ox, v[i % n].y - oy);
    }
    fprintf(f, "\n");
}

/* plot()'s files: opened or named, closed checked (a full disk shows at
 * the flush); 0, or 1 after naming fn on stderr */
static FILE *plot_open(const char *fn)
{
    FILE *f = fopen(fn, "w");
    if (f == NULL)
        fprintf(stderr, "bench_poly plot: cannot create %s: %s\n", fn, strerror(errno));
    return f;
}

static int plot_close(FILE *f, const char *fn)
{
    return close_checked(f, "bench_poly plot", fn);
}

/* the polygons, the core's path and the completed baseline's, in the local
 * frame */
static int plot(int k, const char *dir)
{
    pc_named(k < PC_NAMED ? k : 0, &pc);
    struct vigil_plan_cfg cfg = pc_cfg(&pc);
    struct vigil_plan_stats st;
    struct pb_result br;
    struct pb_fill fl;
    int rc = poly_plan(&cfg, &ws, &path, &st);
    if (rc != 0 || poly_baseline(&pc, &br) != 0) {
        fprintf(stderr, "bench_poly plot: %s does not plan (%s)\n", pc.name, vigil_plan_why(&ws));
        return 1;
    }
    double bt0 = br.length / PC_SPEED + PC_TURN_S * br.turns;
    if (poly_baseline_complete(&pc, &br, &fl) != 0) {
        fprintf(stderr, "bench_poly plot: %s: the baseline's completion does not fit\n", pc.name);
        return 1;
    }
    char fn[512];
    double ox = pc.area[0].x, oy = pc.area[0].y;
    snprintf(fn, sizeof fn, "%s/%s_polys.dat", dir, pc.name);
    FILE *f = plot_open(fn);
    if (f == NULL)
        return 1;
    write_poly(f, pc.area, pc.n_area, ox, oy);
    uint16_t at = 0;
    for (uint16_t i = 0; i < pc.n_obst; i++) {
        write_poly(f, pc.obst + at, pc.obst_n[i], ox, oy);
        at = (uint16_t)(at + pc.obst_n[i]);
    }
    if (plot_close(f, fn) != 0)
        return 1;
    snprintf(fn, sizeof fn, "%s/%s_path.dat", dir, pc.name);
    if ((f = plot_open(fn)) == NULL)
        return 1;
    for (uint16_t i = 0; i < path.n; i++) {
        fprintf(f, "%.3f %.3f\n", path.pt[i].x, path.pt[i].y);
    }
    if (plot_close(f, fn) != 0)
        return 1;
    snprintf(fn, sizeof fn, "%s/%s_base.dat", dir, pc.name);
    if ((f = plot_open(fn)) == NULL)
        return 1;
    for (int i = 0; i < br.points; i++) {
        fprintf(f, "%.3f %.3f\n", br.pts_x[i], br.pts_y[i]);
    }
    if (plot_close(f, fn) != 0)
        return 1;
    snprintf(fn, sizeof fn, "%s/%s.gp", dir, pc.name);
    if ((f = plot_open(fn)) == NULL)
        return 1;
    double bt = br.length / PC_SPEED + PC_TURN_S * br.turns;
    /* one column wide, the two plans side by side (tools/plot/terminal.gp,
     * drawn by tools/plot/draw_gp.sh in each format) */
    fprintf(f, "fmt = exists('fmt') ? fmt : 'png'\nhere = exists('here') ? here : 'tools/plot'\n"
               "load here.'/terminal.gp'\nload here.'/palette.gp'\n");
    fprintf(f, "eval figure('%s', 1.9)\n", pc.name);
    fprintf(f, "set multiplot layout 1,2\nset size ratio -1\nunset key\nset tics font ',6'\n");
    fprintf(f, "set title \"poly (core): Q %.3f, T %.0f s,\\n%u turns, c %.2f m, clearance %.1f m\" "
               "font ',6'\n", st.q, st.time, st.turns, st.c, pc.clearance);
    fprintf(f, "plot '%s_polys.dat' w l lw 1.5 lc rgb 'black', '%s_path.dat' w l lw 0.7 lc rgb '#0072B2'\n",
            pc.name, pc.name);
    fprintf(f, "set title \"baseline, completed:\\nQ %.3f, T %.0f s (%d detours, +%.0f s), %d turns\" font ',6'\n",
            st.l_opt / br.length, bt, fl.detours, bt - bt0, br.turns);
    fprintf(f, "plot '%s_polys.dat' w l lw 1.5 lc rgb 'black', '%s_base.dat' w l lw 0.7 lc rgb '#D55E00'\n",
            pc.name, pc.name);
    fprintf(f, "unset multiplot\n");
    return plot_close(f, fn);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "one") == 0) {
        int k = find_case(argv[2]);
        if (k < 0) {
            fprintf(stderr, "bench_poly: unknown case %s\n", argv[2]);
            return 2;
        }
        struct vigil_plan_stats st;
        printf("%s %u\n", argv[2], run(k, &st));
        return 0;
    }
    if (argc == 2 && strcmp(argv[1], "cases") == 0) {
        for (int k = 0; k < N_CASES; k++) {
            printf("%s\n", case_name(k));
        }
        return 0;
    }
    if ((argc == 4 || argc == 5) && strcmp(argv[1], "table") == 0) {
        int gate = argc == 4 || strcmp(argv[4], "gate") == 0;
        if (argc == 5 && !gate && strcmp(argv[4], "report") != 0) {
            fprintf(stderr, "bench_poly table: mode %s is neither gate nor report\n", argv[4]);
            return 2;
        }
        return table(argv[2], argv[3], gate);
    }
    if ((argc == 2 || argc == 3) && strcmp(argv[1], "check") == 0) {
        return check(argc == 3 ? (unsigned)strtoul(argv[2], NULL, 10) : 8u);
    }
    if (argc == 4 && strcmp(argv[1], "plot") == 0) {
        int k = find_case(argv[2]);
        return k < 0 ? 2 : plot(k, argv[3]);
    }
    fprintf(stderr, "usage: bench_poly one CASE | cases | table HOST TARGET [gate|report] | check "
                    "[N] | plot CASE DIR\n");
    return 2;
}

#endif
