/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_poly.c - benchmark of the polygon planner (make bench-poly).
 *
 *   bench_poly one CASE         plan CASE once (or "random": every seeded
 *                               layout); run under callgrind
 *                               --toggle-collect=vigil_poly_plan; prints
 *                               "CASE planned"
 *   bench_poly table HOST TGT [gate|report]
 *                               the table: per case the core's Q, time cost,
 *                               cells, turns, spurs, instructions on host and
 *                               M4 (files HOST, TGT: "case count" lines), and
 *                               the baseline's (tools/baselines/poly_baseline.c) Q,
 *                               time cost, cells, turns beside it; then the
 *                               same comparison with the core unrepaired
 *                               (cfg.no_repair). Exit 1 when a named case
 *                               needs over 50 M instructions on the M4, when
 *                               the core falls below its floor (q_floor
 *                               below: Q and T per named case and on the
 *                               random mean, as measured when the floor was
 *                               last raised), and, with "gate" (the
 *                               default), when the core's Q is below the
 *                               baseline's or its time cost above it on any
 *                               case or layout, in either table. "report"
 *                               prints those misses without failing on them
 *   bench_poly plot CASE DIR    DIR/CASE.gp and data files: the polygons, the
 *                               core's path and the baseline's (gnuplot)
 *   bench_poly.elf (target)     plans every case on the Cortex-M4, prints
 *                               "case instructions" (FPGAIO counter; QEMU
 *                               with -icount shift=0,sleep=off)
 *
 * Time cost T = L / v + k x turns with v = 5 m/s and k = 3 s per turn (the
 * parameters of struct vigil_poly_cfg). Both Q use the core's
 * L_opt = A_free / (2c), so comparing them compares path lengths.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/poly.h"
#include "poly_cases.h"

#define N_RANDOM 100u

static struct vigil_poly_ws ws;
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
static unsigned run(int k, struct vigil_poly_stats *st)
{
    unsigned planned = 0;
    uint32_t n = k < PC_NAMED ? 1u : N_RANDOM;
    for (uint32_t i = 0; i < n; i++) {
        if (k < PC_NAMED) {
            pc_named(k, &pc);
        } else {
            pc_random(i, &pc);
        }
        struct vigil_poly_cfg cfg = pc_cfg(&pc);
        if (vigil_poly_plan(&cfg, &ws, &path, st) == 0) {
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
        struct vigil_poly_stats st;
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

static double dseg(double px, double py, double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double t = e2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(ax + t * ex - px, ay + t * ey - py);
}

static int din(const struct vigil_pt *v, int n, double x, double y)
{
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        if ((v[j].y <= y) != (v[i].y <= y) &&
            v[j].x + (y - v[j].y) * ((double)v[i].x - v[j].x) / ((double)v[i].y - v[j].y) > x) {
            in = !in;
        }
    }
    return in;
}

/* Share of the open area (inside the area, outside every obstacle) farther
 * than c from a path (local frame, n points), on a grid of c / 4: the same
 * measure for the core's and the baseline's path. */
static double uncovered(const struct poly_case *c, double cc, const double *px,
                        const double *py, int n)
{
    double ox = c->area[0].x, oy = c->area[0].y, lx = 1e30, hx = -1e30, ly = 1e30, hy = -1e30;
    for (int i = 0; i < c->n_area; i++) {
        lx = fmin(lx, c->area[i].x);
        hx = fmax(hx, c->area[i].x);
        ly = fmin(ly, c->area[i].y);
        hy = fmax(hy, c->area[i].y);
    }
    double h = cc / 4;
    long open = 0, unc = 0;
    int hit = 0;
    for (double y = ly + h / 2; y < hy; y += h) {
        for (double x = lx + h / 2; x < hx; x += h) {
            int f = din(c->area, c->n_area, x, y);
            for (int k = 0, at = 0; f && k < c->n_obst; at += c->obst_n[k++]) {
                f = !din(c->obst + at, c->obst_n[k], x, y);
            }
            if (!f) {
                continue;
            }
            open++;
            double qx = x - ox, qy = y - oy;
            if (hit + 1 < n && dseg(qx, qy, px[hit], py[hit], px[hit + 1], py[hit + 1]) <= cc) {
                continue;
            }
            int ok = 0;
            for (int i = 0; i + 1 < n && !ok; i++) {
                if (dseg(qx, qy, px[i], py[i], px[i + 1], py[i + 1]) <= cc) {
                    ok = 1;
                    hit = i;
                }
            }
            unc += !ok;
        }
    }
    return open ? (double)unc / open : 0;
}

struct agg {
    unsigned n;
    double q, t, cells, turns, spurs, uncov, bq, bt, bcells, bturns, buncov;
    double nq, nt, nturns, nuncov; /* the core without coverage repair */
};

/* Path points in double, for uncovered() */
static double cx[VIGIL_PATH_MAX_PTS], cy[VIGIL_PATH_MAX_PTS];
static double path_uncovered(const struct poly_case *c, float cc)
{
    for (uint16_t i = 0; i < path.n; i++) {
        cx[i] = path.pt[i].x;
        cy[i] = path.pt[i].y;
    }
    return uncovered(c, cc, cx, cy, path.n);
}

/* The main comparison (core as planned, repaired, against the
 * baseline, which is not) counts in *miss; the one with neither repaired
 * (the core with cfg.no_repair) in *miss_eq. */
static int compare(const struct poly_case *c, struct agg *a, unsigned *miss,
                   unsigned *miss_eq, int verbose)
{
    struct vigil_poly_cfg cfg = pc_cfg(c);
    struct vigil_poly_stats st;
    struct pb_result br;
    int rc = vigil_poly_plan(&cfg, &ws, &path, &st);
    int brc = poly_baseline(c, &br);
    if (rc != 0 || brc != 0) {
        if (rc != 0 && brc == 0) {
            (*miss)++;
            printf("  MISS %s: core rc %d (%s), baseline planned\n", c->name, rc,
                   vigil_poly_why(&ws));
        } else if (verbose) {
            printf("  %s: core rc %d (%s), baseline rc %d: not compared\n", c->name, rc,
                   rc ? vigil_poly_why(&ws) : "ok", brc);
        }
        return -1;
    }
    double bq = st.l_opt / br.length, bt = br.length / PC_SPEED + PC_TURN_S * br.turns;
    if (st.q + 1e-6 < bq || st.time > bt + 1e-3) {
        (*miss)++;
        printf("  MISS %s: core Q %.4f T %.1f s, baseline Q %.4f T %.1f s\n", c->name, st.q,
               st.time, bq, bt);
    }
    a->n++;
    a->q += st.q;
    a->t += st.time;
    a->cells += st.cells;
    a->turns += st.turns;
    a->spurs += st.spurs;
    a->uncov += path_uncovered(c, st.c);
    a->buncov += uncovered(c, st.c, br.pts_x, br.pts_y, br.points);
    cfg.no_repair = 1u;
    struct vigil_poly_stats sn;
    rc = vigil_poly_plan(&cfg, &ws, &path, &sn);
    if (rc != 0) {
        (*miss_eq)++;
        printf("  MISS (no repair) %s: core without repair rc %d (%s)\n", c->name, rc,
               vigil_poly_why(&ws));
    } else {
        if (sn.q + 1e-6 < bq || sn.time > bt + 1e-3) {
            (*miss_eq)++;
            printf("  MISS (no repair) %s: core without repair Q %.4f T %.1f s, baseline "
                   "Q %.4f T %.1f s\n", c->name, sn.q, sn.time, bq, bt);
        }
        a->nq += sn.q;
        a->nt += sn.time;
        a->nturns += sn.turns;
        a->nuncov += path_uncovered(c, sn.c);
    }
    a->bq += bq;
    a->bt += bt;
    a->bcells += br.cells;
    a->bturns += br.turns;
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
    unsigned miss = 0, miss_eq = 0;
    struct agg all[N_CASES];
    printf("%-10s | %6s %8s %5s %5s %5s %7s %7s %7s | %6s %8s %5s %5s %7s\n", "case", "Q",
           "T (s)", "cells", "turns", "spurs", "uncov%", "host Mi", "M4 Mi", "base Q", "base T",
           "cells", "turns", "uncov%");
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
            (void)compare(&pc, &a, &miss, &miss_eq, k < PC_NAMED);
        }
        double n = a.n ? a.n : 1;
        double hi = lookup(host, case_name(k)), ti = lookup(tgt, case_name(k));
        printf("%-10s | %6.3f %8.1f %5.1f %5.1f %5.1f %7.2f %7.2f %7.2f | %6.3f %8.1f %5.1f %5.1f "
               "%7.2f\n", case_name(k), a.q / n, a.t / n, a.cells / n, a.turns / n, a.spurs / n,
               100.0 * a.uncov / n, hi / 1e6, ti / 1e6, a.bq / n, a.bt / n, a.bcells / n,
               a.bturns / n, 100.0 * a.buncov / n);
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
           "baseline\n%-10s | %6s %8s %5s %7s | %6s %8s %5s %7s\n", "case", "Q", "T (s)",
           "turns", "uncov%", "base Q", "base T", "turns", "uncov%");
    for (int k = 0; k < N_CASES; k++) {
        const struct agg *a = &all[k];
        double n = a->n ? a->n : 1;
        printf("%-10s | %6.3f %8.1f %5.1f %7.2f | %6.3f %8.1f %5.1f %7.2f\n", case_name(k),
               a->nq / n, a->nt / n, a->nturns / n, 100.0 * a->nuncov / n, a->bq / n, a->bt / n,
               a->bturns / n, 100.0 * a->buncov / n);
    }
    unsigned m4 = 0;
    for (int k = 0; k < PC_NAMED; k++) { /* the M4 budget: 50 M per plan */
        double ti = lookup(tgt, case_name(k));
        if (!(ti > 0 && ti <= 50e6)) {
            printf("MISS: %s on the M4 %.1f M instructions (budget 50 M)\n", case_name(k),
                   ti / 1e6);
            m4++;
        }
    }
    printf("bench-poly: M4 budget (every named case <= 50 M instructions): %s\n",
           m4 ? "MISSED" : "met");
    printf("bench-poly: floor (Q and T per named case and random mean no worse than "
           "recorded): %s\n", below ? "MISSED" : "met");
    printf("bench-poly: against the baseline, the core repaired and the baseline not (core "
           "Q >= baseline Q and T <= baseline T on every case and layout): %s, %u "
           "miss(es)%s\n", miss ? "NOT MET" : "met", miss,
           miss && !gate ? " (reported, not failing: report mode)" : "");
    printf("bench-poly: against the baseline, neither repaired (the core with "
           "cfg.no_repair): %s, %u miss(es)%s\n", miss_eq ? "NOT MET" : "met", miss_eq,
           miss_eq && !gate ? " (reported, not failing: report mode)" : "");
    return (m4 || below || (gate && (miss || miss_eq))) ? 1 : 0;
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

/* the polygons and both paths, in the local frame */
static int plot(int k, const char *dir)
{
    pc_named(k < PC_NAMED ? k : 0, &pc);
    struct vigil_poly_cfg cfg = pc_cfg(&pc);
    struct vigil_poly_stats st;
    struct pb_result br;
    int rc = vigil_poly_plan(&cfg, &ws, &path, &st);
    if (rc != 0 || poly_baseline(&pc, &br) != 0) {
        fprintf(stderr, "bench_poly plot: %s does not plan (%s)\n", pc.name, vigil_poly_why(&ws));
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
    fprintf(f, "set title \"baseline (Fields2Cover-style):\\nQ %.3f, T %.0f s, %d turns\" font ',6'\n",
            st.l_opt / br.length, bt, br.turns);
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
        struct vigil_poly_stats st;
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
    if (argc == 4 && strcmp(argv[1], "plot") == 0) {
        int k = find_case(argv[2]);
        return k < 0 ? 2 : plot(k, argv[3]);
    }
    fprintf(stderr, "usage: bench_poly one CASE | cases | table HOST TARGET [gate|report] | plot "
                    "CASE DIR\n");
    return 2;
}

#endif
