/*
 * tools/bench_plan.c - benchmark of the coverage planner (make bench-plan).
 *
 * One source, three uses:
 *   bench_plan one CASE METHOD        plan one named case (or "random": all
 *                                     seeded layouts) once; run under
 *                                     callgrind --toggle-collect=vigil_plan
 *                                     to count host instructions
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
};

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
        return VIGIL_OK;
    }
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
    printf("%-9s %-7s %7s %7s %10s %10s %7s %14s %14s\n", "case", "method", "cells",
           "turns", "L [m]", "L_opt [m]", "Q", "instr host", "instr target");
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
            printf("%-9s %-7s %7.*f %7.*f %10.1f %10.1f %7.4f %14s %14s\n", case_name(k),
                   method_name[m], prec, r.cells, prec, r.turns, r.len, r.lopt, r.q, hb, tb);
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
    if (argc == 2 && strcmp(argv[1], "cases") == 0) {
        for (size_t k = 0; k <= PLAN_N_CASES; k++) {
            printf("%s\n", case_name(k));
        }
        return 0;
    }
    fprintf(stderr, "usage: bench_plan one CASE paper|merged\n"
                    "       bench_plan table HOST_COUNTS TARGET_COUNTS\n"
                    "       bench_plan cases\n");
    return 2;
}

#endif
