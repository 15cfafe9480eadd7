/* SPDX-License-Identifier: BSD-3-Clause */
/* PatrolGRAPH* p_ij optimiser; see pgopt.h. */
#include "pgopt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int nb(uint16_t w, uint16_t h, const uint8_t *b, int c, int k)
{
    int x = c % w, y = c / w;
    int nx = x + (k == 1) - (k == 3), ny = y + (k == 2) - (k == 0);
    if (nx < 0 || ny < 0 || nx >= w || ny >= h || b[ny * w + nx] || b[c]) {
        return -1;
    }
    return ny * w + nx;
}

int pgopt_check(uint16_t w, uint16_t h, const uint8_t *b, char *msg, size_t cap)
{
    int N = w * h, free_cells = 0, first = -1;
    for (int c = 0; c < N; c++) {
        if (!b[c]) {
            free_cells++;
            first = first < 0 ? c : first;
        }
    }
    if (free_cells == 0) {
        snprintf(msg, cap, "every cell of the %ux%u map is blocked: nothing to search", w, h);
        return -1;
    }
    if (free_cells == 1) {
        snprintf(msg, cap, "the %ux%u map has a single free cell (%d,%d): no edge to move along",
                 w, h, first % w, first / w);
        return -1;
    }
    /* label components by BFS; comp[c] = 0 unvisited */
    int *comp = calloc((size_t)N, sizeof(int)), *q = calloc((size_t)N, sizeof(int));
    if (comp == NULL || q == NULL) {
        free(comp), free(q);
        snprintf(msg, cap, "out of memory");
        return -1;
    }
    int ncomp = 0, stray = -1;
    for (int s = 0; s < N; s++) {
        if (b[s] || comp[s] != 0) {
            continue;
        }
        ncomp++;
        stray = ncomp == 2 ? s : stray;
        int head = 0, tail = 0;
        comp[s] = ncomp;
        q[tail++] = s;
        while (head < tail) {
            int c = q[head++];
            for (int k = 0; k < 4; k++) {
                int n = nb(w, h, b, c, k);
                if (n >= 0 && comp[n] == 0) {
                    comp[n] = ncomp;
                    q[tail++] = n;
                }
            }
        }
    }
    free(comp), free(q);
    if (ncomp > 1) {
        snprintf(msg, cap,
                 "free cells are not connected: %d components; cell (%d,%d) cannot be reached"
                 " from cell (%d,%d)",
                 ncomp, stray % w, stray / w, first % w, first / w);
        return -1;
    }
    if (cap > 0) {
        msg[0] = '\0';
    }
    return 0;
}

/* Project v[0..n) onto {v >= lo, sum v = 1} (sort-free for n <= 4). */
static void project_row(double *v, int n, double lo)
{
    double s = 1.0 - n * lo;
    if (s < 0) {
        s = 0;
    }
    double u[4];
    for (int i = 0; i < n; i++) {
        u[i] = v[i] - lo;
    }
    /* simplex projection of u onto {u >= 0, sum = s} */
    double srt[4];
    memcpy(srt, u, sizeof(double) * (size_t)n);
    for (int i = 1; i < n; i++) {
        for (int j = i; j > 0 && srt[j] > srt[j - 1]; j--) {
            double t = srt[j];
            srt[j] = srt[j - 1];
            srt[j - 1] = t;
        }
    }
    double cum = 0, theta = 0;
    for (int i = 0; i < n; i++) {
        cum += srt[i];
        double t = (cum - s) / (i + 1);
        if (srt[i] - t > 0) {
            theta = t;
        }
    }
    for (int i = 0; i < n; i++) {
        double x = u[i] - theta;
        v[i] = (x > 0 ? x : 0) + lo;
    }
}

static double objective(uint16_t w, uint16_t h, const uint8_t *b, const double *p,
                        double *col)
{
    int N = w * h;
    for (int c = 0; c < N; c++) {
        col[c] = 0;
    }
    for (int c = 0; c < N; c++) {
        for (int k = 0; k < 4; k++) {
            int n = nb(w, h, b, c, k);
            if (n >= 0) {
                col[n] += p[4 * c + k];
            }
        }
    }
    double f = 0;
    for (int c = 0; c < N; c++) {
        if (!b[c]) {
            f += (col[c] - 1) * (col[c] - 1);
        }
    }
    return f;
}

static void stationary(uint16_t w, uint16_t h, const uint8_t *b, const double *p,
                       struct pgopt_report *rep)
{
    int N = w * h, F = 0;
    double *pi = calloc((size_t)N, sizeof(double));
    double *nx = calloc((size_t)N, sizeof(double));
    if (pi == NULL || nx == NULL) {
        free(pi);
        free(nx);
        return;
    }
    for (int c = 0; c < N; c++) {
        F += !b[c];
    }
    for (int c = 0; c < N; c++) {
        pi[c] = b[c] ? 0 : 1.0 / F;
    }
    /* lazy chain (I + P) / 2: same stationary law, aperiodic on bipartite grids */
    for (int it = 0; it < 200000; it++) {
        for (int c = 0; c < N; c++) {
            nx[c] = 0.5 * pi[c];
        }
        for (int c = 0; c < N; c++) {
            for (int k = 0; k < 4; k++) {
                int n = nb(w, h, b, c, k);
                if (n >= 0) {
                    nx[n] += 0.5 * pi[c] * p[4 * c + k];
                }
            }
        }
        double diff = 0;
        for (int c = 0; c < N; c++) {
            diff += fabs(nx[c] - pi[c]);
            pi[c] = nx[c];
        }
        if (diff < 1e-13) {
            break;
        }
    }
    double md = 0, l2 = 0;
    for (int c = 0; c < N; c++) {
        if (!b[c]) {
            double d = fabs(F * pi[c] - 1);
            md = d > md ? d : md;
            l2 += (pi[c] - 1.0 / F) * (pi[c] - 1.0 / F);
        }
    }
    rep->stat_maxdev = md;
    rep->stat_l2 = sqrt(l2 * F);
    free(pi);
    free(nx);
}

static void to_fixed(uint16_t w, uint16_t h, const uint8_t *b, const double *p,
                     uint16_t *out)
{
    for (int c = 0; c < w * h; c++) {
        long sum = 0;
        int big = -1;
        for (int k = 0; k < 4; k++) {
            out[4 * c + k] = 0;
            if (nb(w, h, b, c, k) >= 0) {
                long v = lround(p[4 * c + k] * 32768.0);
                if (v < 1) {
                    v = 1;
                }
                out[4 * c + k] = (uint16_t)v;
                sum += v;
                if (big < 0 || out[4 * c + k] > out[4 * c + big]) {
                    big = k;
                }
            }
        }
        if (big >= 0) {
            out[4 * c + big] = (uint16_t)(out[4 * c + big] + (32768 - sum));
        }
    }
}

void pgopt_evaluate(uint16_t w, uint16_t h, const uint8_t *b, const uint16_t *pf,
                    struct pgopt_report *rep)
{
    int N = w * h;
    double *p = calloc((size_t)N * 4, sizeof(double));
    double *col = calloc((size_t)N, sizeof(double));
    memset(rep, 0, sizeof *rep);
    if (p && col) {
        for (int i = 0; i < 4 * N; i++) {
            p[i] = pf[i] / 32768.0;
        }
        rep->ls_rms = sqrt(objective(w, h, b, p, col) / N);
        stationary(w, h, b, p, rep);
    }
    free(p);
    free(col);
}

int pgopt_solve(uint16_t w, uint16_t h, const uint8_t *b, double floor_p,
                int max_iters, uint16_t *out, struct pgopt_report *rep)
{
    int N = w * h, F = 0;
    char why[160];
    if (pgopt_check(w, h, b, why, sizeof why) != 0) {
        return -1;
    }
    double *p = calloc((size_t)N * 4, sizeof(double));
    double *y = calloc((size_t)N * 4, sizeof(double));
    double *prev = calloc((size_t)N * 4, sizeof(double));
    double *col = calloc((size_t)N, sizeof(double));
    if (!p || !y || !prev || !col) {
        free(p), free(y), free(prev), free(col);
        return -1;
    }
    for (int c = 0; c < N; c++) {
        int deg = 0;
        for (int k = 0; k < 4; k++) {
            deg += nb(w, h, b, c, k) >= 0;
        }
        F += !b[c];
        for (int k = 0; k < 4; k++) {
            p[4 * c + k] = nb(w, h, b, c, k) >= 0 ? 1.0 / deg : 0;
        }
    }
    memcpy(y, p, sizeof(double) * 4 * (size_t)N);
    const double step = 1.0 / 8.0; /* 1 / Lipschitz constant (2 * max in-degree) */
    double tk = 1;
    int it;
    for (it = 0; it < max_iters; it++) {
        double f = objective(w, h, b, y, col);
        if (f < 1e-20) {
            break;
        }
        memcpy(prev, p, sizeof(double) * 4 * (size_t)N);
        for (int c = 0; c < N; c++) {
            double v[4];
            int idx[4], n = 0;
            for (int k = 0; k < 4; k++) {
                int m = nb(w, h, b, c, k);
                if (m >= 0) {
                    v[n] = y[4 * c + k] - step * 2 * (col[m] - 1);
                    idx[n++] = k;
                }
            }
            if (n == 0) {
                continue;
            }
            project_row(v, n, floor_p * n < 1 ? floor_p : 0);
            for (int i = 0; i < n; i++) {
                p[4 * c + idx[i]] = v[i];
            }
        }
        double tn = (1 + sqrt(1 + 4 * tk * tk)) / 2;
        for (int i = 0; i < 4 * N; i++) {
            y[i] = p[i] + (tk - 1) / tn * (p[i] - prev[i]);
        }
        tk = tn;
    }
    to_fixed(w, h, b, p, out);
    if (rep != NULL) {
        pgopt_evaluate(w, h, b, out, rep);
        rep->iters = it;
    }
    (void)F;
    free(p), free(y), free(prev), free(col);
    return 0;
}
