/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/bench_plan.c - benchmark of the coverage planner (make bench-plan).
 *
 * One source, three uses:
 *   bench_plan one CASE METHOD        plan one named case (or "random": all
 *                                     seeded layouts) once; run under
 *                                     callgrind --toggle-collect=vigil_plan
 *                                     to count host instructions
 *   bench_plan dump                   one line per case, method and random
 *                                     layout (cells, turns, L, Q, clearance
 *                                     to obstacles and to the area's edge),
 *                                     for comparing two builds
 *   bench_plan table HOST TARGET      print the table: cells, turns, L, L_opt,
 *                                     Q and both instruction counts (read
 *                                     from the files HOST and TARGET, lines
 *                                     "case method count"); exit 1 if Q of
 *                                     the merged method is below the paper's
 *                                     on any case or any random layout
 *   bench_plan.elf (target build)     plans every case on the Cortex-M4 and
 *                                     prints "case method count", counting
 *                                     with the MPS2 FPGAIO counter; QEMU must
 *                                     run with -icount shift=0,sleep=off so
 *                                     the counter follows instructions
 *
 * METHOD is paper or merged. The cases are those of tests/support/plan_cases.h,
 * then two variants of the urban block with the sensing and safety
 * parameters (urban6-ov: 30 % lateral overlap; urban6-clr: 0.5 m
 * clearance), then "random".
 *
 * Time cost of a multirotor, which stops to turn: T = L / v + k * turns,
 * k = v / a. With a trapezoidal speed profile a stop at a corner
 * (decelerate from v to 0 at a, accelerate back) takes 2v/a and covers
 * v^2/a, which at cruise speed would take v/a: so each turn adds v/a.
 * v = 0.5 m/s is the fastest quadrotor of the paper's urban scenario
 * (section 8, host_sim/scenarios/urban6.ini); a = 0.5 m/s^2 is an assumed
 * gentle acceleration for a small camera multirotor, so k = 1 s. Both are
 * parameters (BENCH_V, BENCH_A below).
 *
 * Targets (exit 1 when missed): merged Q >= paper Q on every case and
 * layout, and merged Q >= its floor (q_floor below) on every named case and
 * on the mean of the random layouts.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/plan.h"
#include "plan_cases.h"
#include "merged_record.h"

#define N_RANDOM 200u
#define BENCH_V 0.5 /* m/s, cruise speed */
#define BENCH_A 0.5 /* m/s^2, acceleration and braking */
#define BENCH_K (BENCH_V / BENCH_A) /* s added per turn */

/* The urban block with the sensing and safety parameters (no target). */
struct variant {
    const char *name;
    float overlap, clearance;
};
static const struct variant variants[] = {
    {"urban6-ov", 0.3f, 0.0f},
    {"urban6-clr", 0.0f, 0.5f},
};
#define N_VARIANTS (sizeof variants / sizeof variants[0])
/* index of "random" among the rows */
#define K_RANDOM (PLAN_N_CASES + N_VARIANTS)

#ifndef BENCH_PLAN_TARGET
/* the floor of merged Q, measured with make bench-plan (four decimals): a
 * change that plans worse on a named case or the random mean fails */
static const struct {
    const char *name;
    double q;
} q_floor[] = {
    {"empty", 0.8511},  {"urban6", 0.5629}, {"holes160", 0.7696}, {"touch", 0.7603},
    {"cross", 0.7866},  {"overlap", 0.6992}, {"narrow", 0.6597},  {"random", 0.6311},
};
#endif

static struct vigil_plan_ws ws;
static struct vigil_path path;
static struct vigil_rect robst[VIGIL_PLAN_MAX_OBST];

static const char *const method_name[2] = {"paper", "merged"};

struct row {
    unsigned planned;
    double cells, turns, len, lopt, q, unc;
    double clr_obst, clr_edge; /* least clearance, m (random: least over all) */
};

#ifndef BENCH_PLAN_TARGET /* host only (the target prints counts) */
/* Distance from point (px, py) to the closed rectangle r (0 inside). */
static double pt_rect(double px, double py, const struct vigil_rect *r)
{
    double dx = px < r->x0 ? r->x0 - px : (px > r->x1 ? px - r->x1 : 0.0);
    double dy = py < r->y0 ? r->y0 - py : (py > r->y1 ? py - r->y1 : 0.0);
    return sqrt(dx * dx + dy * dy);
}

static double pt_seg(double px, double py, struct vigil_pt a, struct vigil_pt b)
{
    double ex = (double)b.x - a.x, ey = (double)b.y - a.y, e2 = ex * ex + ey * ey;
    double t = e2 > 0.0 ? ((px - a.x) * ex + (py - a.y) * ey) / e2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    double dx = a.x + t * ex - px, dy = a.y + t * ey - py;
    return sqrt(dx * dx + dy * dy);
}

/* Least distance from the path to any obstacle of cfg (as the caller gave
 * them) and to the area's edge, metres. */
static void clearance(const struct plan_rcfg *cfg, const struct vigil_path *p,
                      double *obst, double *edge)
{
    double bo = INFINITY, be = INFINITY;
    for (uint16_t i = 0; i < p->n; i++) {
        double x = p->pt[i].x, y = p->pt[i].y, e = x - cfg->area.x0;
        e = fmin(e, cfg->area.x1 - x);
        e = fmin(e, y - cfg->area.y0);
        e = fmin(e, cfg->area.y1 - y);
        be = fmin(be, e); /* least over a segment is at one of its ends */
    }
    for (uint16_t i = 0; i + 1u < p->n; i++) {
        struct vigil_pt a = p->pt[i], b = p->pt[i + 1u];
        for (uint16_t k = 0; k < cfg->n_obst; k++) {
            const struct vigil_rect *r = &cfg->obst[k];
            double d = plan_seg_box(a.x, a.y, b.x, b.y, r, 0.0, 0)
                           ? 0.0
                           : fmin(pt_rect(a.x, a.y, r), pt_rect(b.x, b.y, r));
            d = fmin(d, pt_seg(r->x0, r->y0, a, b));
            d = fmin(d, pt_seg(r->x1, r->y0, a, b));
            d = fmin(d, pt_seg(r->x0, r->y1, a, b));
            d = fmin(d, pt_seg(r->x1, r->y1, a, b));
            bo = fmin(bo, d);
        }
    }
    *obst = bo;
    *edge = be < 0.0 ? 0.0 : be;
}
#endif

/* Plan row k (named case, variant, or k == K_RANDOM: every random layout)
 * with method m. */
static struct plan_rcfg named_cfg(size_t k, uint8_t m)
{
    struct plan_rcfg cfg;
    if (k < PLAN_N_CASES) {
        return plan_case_cfg(&plan_cases[k], m);
    }
    cfg = plan_case_cfg(&plan_cases[0], m);
    for (size_t i = 0; i < PLAN_N_CASES; i++) {
        if (strcmp(plan_cases[i].name, "urban6") == 0) {
            cfg = plan_case_cfg(&plan_cases[i], m);
        }
    }
    cfg.overlap = variants[k - PLAN_N_CASES].overlap;
    cfg.clearance = variants[k - PLAN_N_CASES].clearance;
    return cfg;
}

static int run_case(size_t k, uint8_t m, struct row *r)
{
    memset(r, 0, sizeof *r);
    if (k < K_RANDOM) {
        struct plan_rcfg cfg = named_cfg(k, m);
        struct vigil_plan_stats st;
        int rc = plan_rect(&cfg, &ws, &path, &st);
        if (rc != VIGIL_OK) {
            return rc;
        }
        r->planned = 1;
        r->cells = st.cells;
        r->turns = st.turns;
        r->len = st.length;
        r->lopt = st.l_opt;
        r->q = st.q;
        r->unc = st.a_uncov;
#ifndef BENCH_PLAN_TARGET /* soft double on the M4: keep it out of the counts */
        clearance(&cfg, &path, &r->clr_obst, &r->clr_edge);
#endif
        return VIGIL_OK;
    }
    r->clr_obst = r->clr_edge = INFINITY;
    for (uint32_t i = 0; i < N_RANDOM; i++) {
        struct plan_rcfg cfg;
        struct vigil_plan_stats st;
        plan_random_layout(i, &cfg, robst);
        cfg.method = m;
        if (plan_rect(&cfg, &ws, &path, &st) != VIGIL_OK) {
            continue; /* disconnected layouts: the tests check those */
        }
        r->planned++;
        r->cells += st.cells;
        r->turns += st.turns;
        r->len += st.length;
        r->lopt += st.l_opt;
        r->q += st.q;
#ifndef BENCH_PLAN_TARGET
        double co, ce;
        clearance(&cfg, &path, &co, &ce);
        r->clr_obst = fmin(r->clr_obst, co);
        r->clr_edge = fmin(r->clr_edge, ce);
#endif
    }
    if (r->planned > 0u) {
        r->cells /= r->planned;
        r->turns /= r->planned;
        r->len /= r->planned;
        r->lopt /= r->planned;
        r->q /= r->planned;
    }
    return VIGIL_OK;
}

static const char *case_name(size_t k)
{
    return k < PLAN_N_CASES ? plan_cases[k].name
                            : (k < K_RANDOM ? variants[k - PLAN_N_CASES].name : "random");
}

#ifdef BENCH_PLAN_TARGET

#include "m4_ticks.h"

int main(void)
{
    double k_ipt = m4_instr_per_tick();
    printf("# instructions per counter tick: %.2f\n", k_ipt);
    for (size_t k = 0; k <= K_RANDOM; k++) {
        for (uint8_t m = 0; m < 2u; m++) {
            struct row r;
            uint32_t t0 = FPGAIO_COUNTER;
            int rc = run_case(k, m, &r);
            uint32_t t1 = FPGAIO_COUNTER;
            double per = (double)(t1 - t0) * k_ipt / (r.planned ? r.planned : 1u);
            printf("%s %s %.0f\n", case_name(k), method_name[m], rc == 0 ? per : -1.0);
        }
    }
    return 0;
}

#else

static int method_of(const char *s)
{
    for (int m = 0; m < 2; m++) {
        if (strcmp(s, method_name[m]) == 0) {
            return m;
        }
    }
    return -1;
}

static size_t case_of(const char *s)
{
    for (size_t k = 0; k <= K_RANDOM; k++) {
        if (strcmp(s, case_name(k)) == 0) {
            return k;
        }
    }
    return (size_t)-1;
}

/* Count for (case, method) from a "case method count" file, -1 if absent. */
static double lookup(const char *file, const char *c, const char *m)
{
    FILE *f = fopen(file, "r");
    if (f == NULL) {
        return -1.0;
    }
    char line[256], fc[64], fm[64];
    double v, found = -1.0;
    while (fgets(line, sizeof line, f) != NULL) {
        if (line[0] != '#' && sscanf(line, "%63s %63s %lf", fc, fm, &v) == 3 &&
            strcmp(fc, c) == 0 && strcmp(fm, m) == 0) {
            found = v;
        }
    }
    fclose(f);
    return found;
}

static void count_str(char *buf, size_t n, double v)
{
    if (v < 0.0) {
        snprintf(buf, n, "-");
    } else {
        snprintf(buf, n, "%.0f", v);
    }
}

static double floor_q(const char *name)
{
    for (size_t i = 0; i < sizeof q_floor / sizeof q_floor[0]; i++) {
        if (strcmp(q_floor[i].name, name) == 0) {
            return q_floor[i].q;
        }
    }
    return -1.0;
}

/* The rectangle cases planned by method sweep (vigil_plan_rects, how an
 * image with only the polygon planner flies them) beside MERGED:
 * reported, not a target of the rectangle planner. One planner for both
 * kinds of input would need Q >= MERGED's on every case and layout; this
 * says how far the polygon planner is from that. */
static struct vigil_plan_ws pws;

/* MERGED's recorded result for row k (k >= K_RANDOM: random layout
 * k - K_RANDOM), or NULL when the record has no such row. */
static const struct merged_rec *merged_rec_of(size_t k)
{
    const size_t n = sizeof merged_record / sizeof merged_record[0];
    for (size_t i = 0; i < n; i++) {
        const struct merged_rec *r = &merged_record[i];
        if (k < K_RANDOM ? strcmp(r->name, case_name(k)) == 0
                         : strcmp(r->name, "random") == 0 && r->layout == k - K_RANDOM) {
            return r;
        }
    }
    return NULL;
}

static void poly_rects_table(void)
{
    printf("\nrectangle cases through the polygon planner (vigil_plan_rects, method sweep: the "
           "polygon-only image's planner), beside merged as recorded in "
           "tools/bench/merged_record.h (Q poly = merged's L_opt / poly's L = Q merged x "
           "L merged / L poly, so both Q compare lengths; T with v and k above)\n"
           "%-10s %8s %8s %8s %8s %6s %6s\n",
           "case", "Q merged", "Q poly", "T merged", "T poly", "turns", "spurs");
    unsigned n_worse = 0;
    for (size_t k = 0; k < K_RANDOM; k++) {
        struct plan_rcfg cfg = named_cfg(k, VIGIL_PLAN_MERGED);
        struct vigil_plan_stats ps;
        const struct merged_rec *m = merged_rec_of(k);
        int rp = plan_rect_sweep(&cfg, (float)BENCH_V, (float)BENCH_K, &pws, &path,
                                       &ps);
        if (m == NULL || m->rc != VIGIL_OK || rp != VIGIL_OK) {
            printf("%-10s merged %s, poly %d (%s)\n", case_name(k),
                   m == NULL ? "not recorded" : (m->rc ? "refused" : "planned"), rp,
                   vigil_plan_why(&pws));
            n_worse++;
            continue;
        }
        double q = m->q * m->len / ps.length;
        printf("%-10s %8.4f %8.4f %8.1f %8.1f %6u %6u\n", case_name(k), m->q, q, m->t, ps.time,
               ps.turns, ps.spurs);
        n_worse += q + 5e-5 < m->q;
    }
    unsigned both = 0, worse = 0, worse2 = 0;
    double qm = 0.0, qp = 0.0;
    for (uint32_t i = 0; i < N_RANDOM; i++) {
        struct plan_rcfg cfg;
        struct vigil_plan_stats ps;
        const struct merged_rec *m = merged_rec_of(K_RANDOM + i);
        plan_random_layout(i, &cfg, robst);
        cfg.method = VIGIL_PLAN_MERGED;
        int rp = plan_rect_sweep(&cfg, (float)BENCH_V, (float)BENCH_K, &pws, &path,
                                       &ps);
        if (m == NULL || m->rc != VIGIL_OK || rp != VIGIL_OK) {
            worse += m == NULL || (m->rc == VIGIL_OK); /* merged plans it, poly does not */
            worse2 += m == NULL || (m->rc == VIGIL_OK);
            continue;
        }
        both++;
        double q = m->q * m->len / ps.length;
        qm += m->q;
        qp += q;
        worse += q + 5e-5 < m->q;
        worse2 += q < 0.98 * m->q;
    }
    printf("random: %u layouts planned by both, mean Q merged %.4f, poly %.4f; poly below "
           "merged (or not planning what merged plans) on %u of %u, more than 2 %% below on %u\n",
           both, both ? qm / both : 0.0, both ? qp / both : 0.0, worse, N_RANDOM, worse2);
    printf("one planner for both kinds of input (Q >= merged on every named case and "
           "layout): %s, %u named case(s) and %u layout(s) below (reported, not gated)\n",
           n_worse + worse ? "NOT MET" : "met", n_worse, worse);
}

static int table(const char *host, const char *target)
{
    int bad = 0;
    printf("%-10s %-6s %6s %6s %8s %8s %7s %7s %7s %8s %8s %8s %10s %10s\n", "case", "method",
           "cells", "turns", "L [m]", "L_opt[m]", "Q", "Q_min", "T [s]", "unc[m2]", "clr_o[m]",
           "clr_e[m]", "instr host", "instr M4");
    for (size_t k = 0; k <= K_RANDOM; k++) {
        double q[2] = {0.0, 0.0};
        for (uint8_t m = 0; m < 2u; m++) {
            struct row r;
            int rc = run_case(k, m, &r);
            if (rc != VIGIL_OK) {
                printf("%-10s %-6s failed: %s (%s)\n", case_name(k), method_name[m],
                       vigil_strerror(rc), vigil_plan_why(&ws));
                bad = 1;
                continue;
            }
            char hb[32], tb[32], cb[32], qb[16];
            count_str(hb, sizeof hb, lookup(host, case_name(k), method_name[m]));
            count_str(tb, sizeof tb, lookup(target, case_name(k), method_name[m]));
            int prec = k != K_RANDOM ? 0 : 1;
            if (isinf(r.clr_obst)) {
                snprintf(cb, sizeof cb, "-");
            } else {
                snprintf(cb, sizeof cb, "%.3f", r.clr_obst);
            }
            double qb4 = m == 1u ? floor_q(case_name(k)) : -1.0;
            if (qb4 < 0.0) {
                snprintf(qb, sizeof qb, "-");
            } else {
                snprintf(qb, sizeof qb, "%.4f", qb4);
            }
            double tcost = r.len / BENCH_V + BENCH_K * r.turns;
            printf("%-10s %-6s %6.*f %6.*f %8.1f %8.1f %7.4f %7s %7.0f %8.1f %8s %8.3f %10s %10s\n",
                   case_name(k), method_name[m], prec, r.cells, prec, r.turns, r.len, r.lopt,
                   r.q, qb, tcost, r.unc, cb, r.clr_edge, hb, tb);
            q[m] = r.q;
            /* the stored values have four decimals */
            if (qb4 >= 0.0 && r.q < qb4 - 5e-5) {
                printf("  ** %s: Q merged %.4f below its floor %.4f\n", case_name(k), r.q,
                       qb4);
                bad = 1;
            }
        }
        if (k != K_RANDOM && !(q[1] >= q[0])) {
            printf("  ** %s: Q merged %.4f < Q paper %.4f\n", case_name(k), q[1], q[0]);
            bad = 1;
        }
    }
    printf("\nT = L / v + k turns: multirotor time cost, v = %.1f m/s, k = v / a = %.1f s "
           "(a = %.1f m/s^2; see tools/bench/bench_plan.c)\n"
           "unc: free area clearance takes out of the coverage guarantee (stats a_uncov)\n",
           BENCH_V, BENCH_K, BENCH_A);
    /* the random layouts one by one, not only on average */
    unsigned worse = 0, better = 0, planned = 0;
    double gain_min = 1e9, gain_sum = 0.0;
    for (uint32_t i = 0; i < N_RANDOM; i++) {
        struct plan_rcfg cfg;
        struct vigil_plan_stats st[2];
        int rc[2];
        plan_random_layout(i, &cfg, robst);
        for (uint8_t m = 0; m < 2u; m++) {
            cfg.method = m;
            rc[m] = plan_rect(&cfg, &ws, &path, &st[m]);
        }
        if (rc[0] != VIGIL_OK || rc[1] != VIGIL_OK) {
            continue;
        }
        planned++;
        double g = (double)st[1].q / (double)st[0].q - 1.0;
        gain_min = g < gain_min ? g : gain_min;
        gain_sum += g;
        worse += st[1].q < st[0].q;
        better += st[1].q > st[0].q * 1.001f;
    }
    printf("\nrandom layouts: %u of %u planned (the others are disconnected); Q merged vs "
           "paper: better on %u, worse on %u, mean gain %+.1f %%, least %+.1f %%\n",
           planned, N_RANDOM, better, worse, planned ? 100.0 * gain_sum / planned : 0.0,
           planned ? 100.0 * gain_min : 0.0);
    if (worse > 0u) {
        bad = 1;
    }
    printf("%s\n", bad ? "bench-plan: FAILED (a Q target missed, see ** above)"
                       : "bench-plan: Q merged >= Q paper on every case and layout, and >= "
                         "the Q floor on every named case and the random mean");
    poly_rects_table();
    return bad;
}

int main(int argc, char **argv)
{
    if (argc == 4 && strcmp(argv[1], "one") == 0) {
        size_t k = case_of(argv[2]);
        int m = method_of(argv[3]);
        if (k == (size_t)-1 || m < 0) {
            fprintf(stderr, "bench_plan: unknown case or method\n");
            return 2;
        }
        struct row r;
        int rc = run_case(k, (uint8_t)m, &r);
        printf("%s %s planned %u\n", argv[2], argv[3], r.planned);
        return rc == VIGIL_OK ? 0 : 1;
    }
    if (argc == 4 && strcmp(argv[1], "table") == 0) {
        return table(argv[2], argv[3]);
    }
    if (argc == 2 && strcmp(argv[1], "dump") == 0) {
        /* one line per case, method and random layout: for comparing builds */
        for (size_t k = 0; k < PLAN_N_CASES + N_RANDOM; k++) {
            for (uint8_t m = 0; m < 2u; m++) {
                struct plan_rcfg cfg;
                struct vigil_plan_stats st;
                if (k < PLAN_N_CASES) {
                    cfg = plan_case_cfg(&plan_cases[k], m);
                } else {
                    plan_random_layout((uint32_t)(k - PLAN_N_CASES), &cfg, robst);
                    cfg.method = m;
                }
                int rc = plan_rect(&cfg, &ws, &path, &st);
                double co = 0.0, ce = 0.0;
                if (rc == VIGIL_OK) {
                    clearance(&cfg, &path, &co, &ce);
                }
                printf("%s.%u %s %d %u %u %.3f %.5f %.3f %.3f\n",
                       k < PLAN_N_CASES ? plan_cases[k].name : "r",
                       (unsigned)(k < PLAN_N_CASES ? 0u : k - PLAN_N_CASES), method_name[m],
                       rc, rc ? 0u : st.cells, rc ? 0u : st.turns, rc ? 0.0 : st.length,
                       rc ? 0.0 : st.q, co, ce);
            }
        }
        return 0;
    }
    if (argc == 3 && strcmp(argv[1], "record") == 0) {
        /* MERGED's result on every named case and random layout, as the C
         * table of tools/bench/merged_record.h (argv[2]: the commit) */
        printf("/* SPDX-License-Identifier: BSD-3-Clause */\n"
               "/*\n * tools/bench/merged_record.h - the merged rectangle planner's results,\n"
               " * recorded with `bench_plan record COMMIT` from the planner of commit %s:\n"
               " * Q, T = L / v + k turns (v = %.1f m/s, k = %.1f s),\n"
               " * L (m) and turns per named case and per seeded random layout\n"
               " * (tests/support/plan_cases.h; rc != 0: not planned). bench-plan holds\n"
               " * the one planner to this record.\n */\n"
               "#ifndef VIGIL_BENCH_MERGED_RECORD_H\n#define VIGIL_BENCH_MERGED_RECORD_H\n\n"
               "struct merged_rec {\n    const char *name; /* case, or \"random\" */\n"
               "    unsigned layout;  /* random layout index (0 for a named case) */\n"
               "    int rc;\n    double q, t, len;\n    unsigned turns;\n};\n\n"
               "static const struct merged_rec merged_record[] = {\n",
               argv[2], BENCH_V, BENCH_K);
        for (size_t k = 0; k < K_RANDOM + N_RANDOM; k++) {
            struct plan_rcfg cfg;
            struct vigil_plan_stats st;
            if (k < K_RANDOM) {
                cfg = named_cfg(k, VIGIL_PLAN_MERGED);
            } else {
                plan_random_layout((uint32_t)(k - K_RANDOM), &cfg, robst);
                cfg.method = VIGIL_PLAN_MERGED;
            }
            int rc = plan_rect(&cfg, &ws, &path, &st);
            if (rc != VIGIL_OK) {
                memset(&st, 0, sizeof st);
            }
            printf("    {\"%s\", %u, %d, %.9g, %.9g, %.9g, %u},\n",
                   k < K_RANDOM ? case_name(k) : "random",
                   (unsigned)(k < K_RANDOM ? 0u : k - K_RANDOM), rc, (double)st.q,
                   st.length / BENCH_V + BENCH_K * st.turns, (double)st.length,
                   (unsigned)st.turns);
        }
        printf("};\n\n#endif\n");
        return 0;
    }
    if (argc == 2 && strcmp(argv[1], "cases") == 0) {
        for (size_t k = 0; k <= K_RANDOM; k++) {
            printf("%s\n", case_name(k));
        }
        return 0;
    }
    fprintf(stderr, "usage: bench_plan one CASE paper|merged\n"
                    "       bench_plan table HOST_COUNTS TARGET_COUNTS\n"
                    "       bench_plan dump\n"
                    "       bench_plan cases\n");
    return 2;
}

#endif
