/*
 * tools/bench_plan.c - benchmark of the coverage planner (make bench-plan).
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
 * METHOD is paper or merged. The cases are those of tests/plan_cases.h.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/plan.h"
#include "plan_cases.h"

#define N_RANDOM 200u

static struct vigil_plan_ws ws;
static struct vigil_path path;
static struct vigil_rect robst[VIGIL_PLAN_MAX_OBST];

static const char *const method_name[2] = {"paper", "merged"};

struct row {
    unsigned planned;
    double cells, turns, len, lopt, q;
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

/* Does segment a-b meet the closed rectangle r? (clipping, in double) */
static int seg_meets(struct vigil_pt a, struct vigil_pt b, const struct vigil_rect *r)
{
    double p[2] = {a.x, a.y}, d[2] = {(double)b.x - a.x, (double)b.y - a.y};
    double lo[2] = {r->x0, r->y0}, hi[2] = {r->x1, r->y1}, t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 2; k++) {
        if (d[k] == 0.0) {
            if (p[k] < lo[k] || p[k] > hi[k]) {
                return 0;
            }
            continue;
        }
        double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
        if (ta > tb) {
            double sw = ta;
            ta = tb;
            tb = sw;
        }
        t0 = ta > t0 ? ta : t0;
        t1 = tb < t1 ? tb : t1;
    }
    return t0 <= t1;
}

/* Least distance from the path to any obstacle of cfg (as the caller gave
 * them) and to the area's edge, metres. */
static void clearance(const struct vigil_plan_cfg *cfg, const struct vigil_path *p,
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
            double d = seg_meets(a, b, r) ? 0.0 : fmin(pt_rect(a.x, a.y, r), pt_rect(b.x, b.y, r));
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

/* Plan case k (k == PLAN_N_CASES: every random layout) with method m. */
static int run_case(size_t k, uint8_t m, struct row *r)
{
    memset(r, 0, sizeof *r);
    if (k < PLAN_N_CASES) {
        struct vigil_plan_cfg cfg = plan_case_cfg(&plan_cases[k], m);
        struct vigil_plan_stats st;
        int rc = vigil_plan(&cfg, &ws, &path, &st);
        if (rc != VIGIL_OK) {
            return rc;
        }
        r->planned = 1;
        r->cells = st.cells;
        r->turns = st.turns;
        r->len = st.length;
        r->lopt = st.l_opt;
        r->q = st.q;
#ifndef BENCH_PLAN_TARGET /* soft double on the M4: keep it out of the counts */
        clearance(&cfg, &path, &r->clr_obst, &r->clr_edge);
#endif
        return VIGIL_OK;
    }
    r->clr_obst = r->clr_edge = INFINITY;
    for (uint32_t i = 0; i < N_RANDOM; i++) {
        struct vigil_plan_cfg cfg;
        struct vigil_plan_stats st;
        plan_random_layout(i, &cfg, robst);
        cfg.method = m;
        if (vigil_plan(&cfg, &ws, &path, &st) != VIGIL_OK) {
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
    return k < PLAN_N_CASES ? plan_cases[k].name : "random";
}

#ifdef BENCH_PLAN_TARGET

/* MPS2 FPGAIO free-running counter (25 MHz of virtual time). */
#define FPGAIO_COUNTER (*(volatile uint32_t *)0x40028018u)

/* ticks of a loop of known length, to turn ticks into instructions */
static double instr_per_tick(void)
{
    uint32_t n = 4000000u;
    uint32_t t0 = FPGAIO_COUNTER;
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    uint32_t t1 = FPGAIO_COUNTER;
    return 8000000.0 / (double)(t1 - t0);
}

int main(void)
{
    double k_ipt = instr_per_tick();
    printf("# instructions per counter tick: %.2f\n", k_ipt);
    for (size_t k = 0; k <= PLAN_N_CASES; k++) {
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
    for (size_t k = 0; k <= PLAN_N_CASES; k++) {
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

static int table(const char *host, const char *target)
{
    int bad = 0;
    printf("%-9s %-7s %7s %7s %10s %10s %7s %8s %8s %14s %14s\n", "case", "method", "cells",
           "turns", "L [m]", "L_opt [m]", "Q", "clr_o[m]", "clr_e[m]", "instr host",
           "instr target");
    for (size_t k = 0; k <= PLAN_N_CASES; k++) {
        double q[2] = {0.0, 0.0};
        for (uint8_t m = 0; m < 2u; m++) {
            struct row r;
            int rc = run_case(k, m, &r);
            if (rc != VIGIL_OK) {
                printf("%-9s %-7s failed: %s (%s)\n", case_name(k), method_name[m],
                       vigil_strerror(rc), vigil_plan_why(&ws));
                bad = 1;
                continue;
            }
            char hb[32], tb[32];
            count_str(hb, sizeof hb, lookup(host, case_name(k), method_name[m]));
            count_str(tb, sizeof tb, lookup(target, case_name(k), method_name[m]));
            int prec = k < PLAN_N_CASES ? 0 : 1;
            char cb[32];
            if (isinf(r.clr_obst)) {
                snprintf(cb, sizeof cb, "-");
            } else {
                snprintf(cb, sizeof cb, "%.3f", r.clr_obst);
            }
            printf("%-9s %-7s %7.*f %7.*f %10.1f %10.1f %7.4f %8s %8.3f %14s %14s\n",
                   case_name(k), method_name[m], prec, r.cells, prec, r.turns, r.len, r.lopt,
                   r.q, cb, r.clr_edge, hb, tb);
            q[m] = r.q;
        }
        if (k < PLAN_N_CASES && !(q[1] >= q[0])) {
            printf("  ** %s: Q merged %.4f < Q paper %.4f\n", case_name(k), q[1], q[0]);
            bad = 1;
        }
    }
    /* the random layouts one by one, not only on average */
    unsigned worse = 0, better = 0, planned = 0;
    double gain_min = 1e9, gain_sum = 0.0;
    for (uint32_t i = 0; i < N_RANDOM; i++) {
        struct vigil_plan_cfg cfg;
        struct vigil_plan_stats st[2];
        int rc[2];
        plan_random_layout(i, &cfg, robst);
        for (uint8_t m = 0; m < 2u; m++) {
            cfg.method = m;
            rc[m] = vigil_plan(&cfg, &ws, &path, &st[m]);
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
    printf("%s\n", bad ? "bench-plan: FAILED (Q merged < Q paper somewhere)"
                       : "bench-plan: Q merged >= Q paper on every case");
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
                struct vigil_plan_cfg cfg;
                struct vigil_plan_stats st;
                if (k < PLAN_N_CASES) {
                    cfg = plan_case_cfg(&plan_cases[k], m);
                } else {
                    plan_random_layout((uint32_t)(k - PLAN_N_CASES), &cfg, robst);
                    cfg.method = m;
                }
                int rc = vigil_plan(&cfg, &ws, &path, &st);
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
    if (argc == 2 && strcmp(argv[1], "cases") == 0) {
        for (size_t k = 0; k <= PLAN_N_CASES; k++) {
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
