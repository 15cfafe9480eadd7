/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/metrics.c - idleness, segment and partition errors; see metrics.h. */
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int area_point_free(const struct sim_scenario *sc, float x, float y)
{
    /* scenario.h: the rect and rect obstacles, and the polygons if any */
    return sim_poly_point_free(sc, x, y);
}

/* Zeroed grid of gw x gh cells of side `cell` from the area's corner. */
static int area_alloc(struct area_idle *m, const struct sim_scenario *sc, float cell,
                      int gw, int gh)
{
    memset(m, 0, sizeof *m);
    m->cell = cell;
    m->x0 = sc->area.x0;
    m->y0 = sc->area.y0;
    m->gw = gw;
    m->gh = gh;
    size_t n = (size_t)gw * (size_t)gh;
    m->free = calloc(n, 1);
    m->last = calloc(n, sizeof *m->last);
    m->visits = calloc(n, sizeof *m->visits);
    m->acc = calloc(n, sizeof *m->acc);
    m->gap = 1.5 * sc->tick_ms / 1000.0;
    return (m->free && m->last && m->visits && m->acc) ? 0 : -1;
}

void area_idle_rule(struct area_idle *m, int first_visit, double from)
{
    m->first_visit = first_visit != 0;
    m->from = first_visit ? 0.0 : from;
}

int area_idle_init(struct area_idle *m, const struct sim_scenario *sc)
{
    float cell = sc->idle_cell;
    if (area_alloc(m, sc, cell, (int)ceilf((sc->area.x1 - sc->area.x0) / cell),
                   (int)ceilf((sc->area.y1 - sc->area.y0) / cell)) != 0)
        return -1;
    for (int j = 0; j < m->gh; j++)
        for (int i = 0; i < m->gw; i++) {
            float x = m->x0 + ((float)i + 0.5f) * m->cell;
            float y = m->y0 + ((float)j + 0.5f) * m->cell;
            if (area_point_free(sc, x, y)) {
                m->free[(size_t)j * (size_t)m->gw + (size_t)i] = 1;
                m->nfree++;
            }
        }
    return m->nfree > 0 ? 0 : -1;
}

int area_idle_init_grid(struct area_idle *m, const struct sim_scenario *sc)
{
    const struct sim_grid *g = &sc->grid;
    if (area_alloc(m, sc, g->cell, g->w, g->h) != 0)
        return -1;
    for (int j = 0; j < g->h; j++)
        for (int i = 0; i < g->w; i++)
            if (g->rows[j][i] == '.') {
                m->free[(size_t)j * (size_t)m->gw + (size_t)i] = 1;
                m->nfree++;
            }
    return m->nfree > 0 ? 0 : -1;
}

void area_idle_free(struct area_idle *m)
{
    free(m->free);
    free(m->last);
    free(m->visits);
    free(m->acc);
    memset(m, 0, sizeof *m);
}

/* Cell k covered at t (not yet at t): a visit when it was uncovered for
 * more than gap s; the interval it closes when the cell's counting is open
 * (metrics.h, struct cell_acc). */
static void cell_visit(struct area_idle *m, size_t k, double t)
{
    struct cell_acc *a = &m->acc[k];
    double h = t - m->last[k]; /* before the first cover: since the start */
    int first = a->visits == 0;
    if (!first && h <= m->gap)
        return; /* the same visit, still covered */
    a->visits++;
    if (first && m->first_visit) {
        a->open = 1; /* the first visit opens the first interval */
        return;
    }
    if (first && m->from <= 0.0)
        a->open = 1; /* the start, a visit of every cell, opened it */
    if (first && h <= m->gap)
        return; /* covered since the start: the start's own visit */
    if (a->open) {
        a->intervals++;
        a->isum += h;
        a->isq += h * h;
        if (h > a->imax)
            a->imax = h;
    } else if (t >= m->from) {
        a->open = 1;
    }
}

void area_idle_cover(struct area_idle *m, float x, float y, float c, double t)
{
    int i0 = (int)floorf((x - c - m->x0) / m->cell), i1 = (int)floorf((x + c - m->x0) / m->cell);
    int j0 = (int)floorf((y - c - m->y0) / m->cell), j1 = (int)floorf((y + c - m->y0) / m->cell);
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 >= m->gw) i1 = m->gw - 1;
    if (j1 >= m->gh) j1 = m->gh - 1;
    float cc = c * c;
    for (int j = j0; j <= j1; j++)
        for (int i = i0; i <= i1; i++) {
            float dx = m->x0 + ((float)i + 0.5f) * m->cell - x;
            float dy = m->y0 + ((float)j + 0.5f) * m->cell - y;
            if (dx * dx + dy * dy <= cc) {
                size_t k = (size_t)j * (size_t)m->gw + (size_t)i;
                if (m->last[k] < t) {
                    m->visits[k]++;
                    cell_visit(m, k, t);
                }
                m->last[k] = t;
            }
        }
}

void area_idle_stat(const struct area_idle *m, double t, double *max, double *mean)
{
    double mx = 0, sum = 0;
    size_t n = (size_t)m->gw * (size_t)m->gh;
    for (size_t k = 0; k < n; k++) {
        if (!m->free[k])
            continue;
        double h = t - m->last[k];
        if (h > mx)
            mx = h;
        sum += h;
    }
    *max = mx;
    *mean = sum / m->nfree;
}

/* population standard deviation from count, sum and sum of squares */
static double pop_std(double n, double sum, double sq)
{
    if (n <= 0.0)
        return 0.0;
    double v = sq / n - (sum / n) * (sum / n);
    return v > 0.0 ? sqrt(v) : 0.0;
}

void area_idle_sample(struct area_idle *m, double t, double *max, double *mean,
                      double *std)
{
    double mx = 0, sum = 0, sq = 0, wmx = 0, wsum = 0;
    uint32_t wn = 0;
    size_t n = (size_t)m->gw * (size_t)m->gh;
    for (size_t k = 0; k < n; k++) {
        if (!m->free[k])
            continue;
        double h = t - m->last[k];
        if (h > mx)
            mx = h;
        sum += h;
        sq += h * h;
        struct cell_acc *a = &m->acc[k];
        if (m->first_visit ? a->visits > 0 : t >= m->from) {
            a->samples++;
            a->hsum += h;
            if (h > a->hmax)
                a->hmax = h;
            if (h > wmx)
                wmx = h;
            wsum += h;
            wn++;
        }
    }
    *max = mx;
    *mean = sum / m->nfree;
    *std = pop_std((double)m->nfree, sum, sq);
    if (wn) {
        m->win_n++;
        if (wmx > m->win_pk)
            m->win_pk = wmx;
        m->win_smax += wmx;
        m->win_smean += wsum / wn;
    }
}

void area_idle_window(const struct area_idle *m, struct area_window *o)
{
    memset(o, 0, sizeof *o);
    o->samples = m->win_n;
    o->peak = m->win_pk;
    o->avg_max = m->win_n ? m->win_smax / m->win_n : 0.0;
    o->avg_mean = m->win_n ? m->win_smean / m->win_n : 0.0;
    o->cells = m->nfree;
    double s1 = 0, s2 = 0, x1 = 0, x2 = 0, c1 = 0, c2 = 0, gi = 0, gq = 0;
    int ns = 0, nc = 0;
    size_t n = (size_t)m->gw * (size_t)m->gh;
    for (size_t k = 0; k < n; k++) {
        if (!m->free[k])
            continue;
        const struct cell_acc *a = &m->acc[k];
        if (a->samples) {
            double ca = a->hsum / a->samples;
            s1 += ca;
            s2 += ca * ca;
            x1 += a->hmax;
            x2 += a->hmax * a->hmax;
            if (a->hmax > o->idle_max)
                o->idle_max = a->hmax;
            ns++;
        } else {
            o->cells_no_sample++;
        }
        if (a->intervals) {
            double ci = a->isum / a->intervals;
            c1 += ci;
            c2 += ci * ci;
            gi += a->isum;
            gq += a->isq;
            o->intervals += a->intervals;
            if (a->imax > o->iv_max)
                o->iv_max = a->imax;
            nc++;
        } else {
            o->cells_no_interval++;
        }
    }
    if (ns) {
        o->idle_avg = s1 / ns;
        o->idle_avg_std = pop_std(ns, s1, s2);
        o->idle_max_std = pop_std(ns, x1, x2);
    }
    if (o->intervals) {
        o->iv_avg = gi / (double)o->intervals;
        o->iv_std = pop_std((double)o->intervals, gi, gq);
        o->iv_cell_std = pop_std(nc, c1, c2);
    }
}

int path_idle_init(struct path_idle *m, float length, float bin)
{
    m->bin = bin;
    m->nb = (int)ceilf(length / bin);
    if (m->nb < 1)
        m->nb = 1;
    m->last = calloc((size_t)m->nb, sizeof *m->last);
    return m->last ? 0 : -1;
}

void path_idle_free(struct path_idle *m)
{
    free(m->last);
    m->last = NULL;
}

void path_idle_visit(struct path_idle *m, float s0, float s1, double t)
{
    if (s1 < s0) {
        float x = s0;
        s0 = s1;
        s1 = x;
    }
    int b0 = (int)(s0 / m->bin), b1 = (int)(s1 / m->bin);
    if (b0 < 0) b0 = 0;
    if (b1 >= m->nb) b1 = m->nb - 1;
    for (int b = b0; b <= b1; b++)
        m->last[b] = t;
}

double path_idle_max(const struct path_idle *m, double t)
{
    double mx = 0;
    for (int b = 0; b < m->nb; b++)
        if (t - m->last[b] > mx)
            mx = t - m->last[b];
    return mx;
}

static int cmp_a(const void *x, const void *y)
{
    const struct seg_view *a = x, *b = y;
    if (a->a != b->a)
        return a->a < b->a ? -1 : 1;
    return (a->b > b->b) - (a->b < b->b);
}

double segment_error(struct seg_view *v, int n, float length, double *part)
{
    double sumv = 0;
    for (int i = 0; i < n; i++)
        sumv += v[i].vmax;
    double e = 0;
    for (int i = 0; i < n; i++) {
        double want = (double)length * v[i].vmax / sumv;
        double d = fabs((double)(v[i].b - v[i].a) - want) / length;
        if (d > e)
            e = d;
    }
    qsort(v, (size_t)n, sizeof *v, cmp_a);
    double p = fabs((double)v[0].a);
    for (int i = 0; i + 1 < n; i++)
        p += fabs((double)v[i + 1].a - (double)v[i].b);
    p += fabs((double)length - (double)v[n - 1].b);
    *part = p / length;
    return e;
}

/* ---- convergence --------------------------------------------------------- */

double converge_threshold(float eps, int n)
{
    return (double)eps / (n > 1 ? n : 1);
}

double converge_after(const struct sample *smp, int n_smp, double t0, double t1,
                      float eps, float hold)
{
    double cand = -1.0, tend = -1.0;
    for (int s = 0; s < n_smp; s++) {
        const struct sample *sm = &smp[s];
        if (sm->t < t0 || sm->t >= t1)
            continue;
        tend = sm->t;
        double thr = converge_threshold(eps, sm->nlive);
        int ok = sm->seg < thr && sm->part < thr;
        if (ok && cand < 0)
            cand = sm->t;
        else if (!ok)
            cand = -1.0;
    }
    return (cand >= 0 && tend - cand >= (double)hold) ? cand - t0 : -1.0;
}

/* ---- node idleness ---- */

int node_idle_init(struct node_idle *m, float length, int n)
{
    memset(m, 0, sizeof *m);
    if (n < 1)
        return -1;
    m->n = n;
    m->step = n > 1 ? length / (float)(n - 1) : 0.0f;
    m->last = malloc((size_t)n * sizeof *m->last);
    m->visits = calloc((size_t)n, sizeof *m->visits);
    m->sum = calloc((size_t)n, sizeof *m->sum);
    m->sq = calloc((size_t)n, sizeof *m->sq);
    if (!m->last || !m->visits || !m->sum || !m->sq)
        return -1;
    for (int k = 0; k < n; k++)
        m->last[k] = -1.0;
    return 0;
}

void node_idle_free(struct node_idle *m)
{
    free(m->last);
    free(m->visits);
    free(m->sum);
    free(m->sq);
    memset(m, 0, sizeof *m);
}

/* s in node units, snapped onto a node within 1e-4 of a step (float
 * rounding must not make a UAV standing on a node miss it). */
static double node_units(const struct node_idle *m, float s)
{
    double x = (double)s / (double)m->step, r = floor(x + 0.5);
    return fabs(x - r) < 1e-4 ? r : x;
}

int node_idle_span(const struct node_idle *m, float s0, float s1, int *first, int *dir)
{
    if (m->n < 2 || !(m->step > 0.0f) || s0 == s1)
        return 0;
    /* most ticks reach no node: no integer within 1e-4 of [s0, s1] / step */
    double a = (double)(s0 < s1 ? s0 : s1) / (double)m->step - 1e-4,
           b = (double)(s0 < s1 ? s1 : s0) / (double)m->step + 1e-4;
    if (a >= 0.0 && b < 2147483647.0 && (long)a == (long)b)
        return 0;
    double x0 = node_units(m, s0), x1 = node_units(m, s1), top = (double)(m->n - 1);
    double lo, hi;
    if (x1 > x0) { /* nodes k with x0 < k <= x1 */
        lo = floor(x0) + 1.0;
        hi = floor(x1);
        *dir = 1;
    } else {       /* nodes k with x1 <= k < x0 */
        lo = ceil(x1);
        hi = ceil(x0) - 1.0;
        *dir = -1;
    }
    if (lo < 0.0) lo = 0.0;
    if (hi > top) hi = top;
    if (hi < lo)
        return 0;
    *first = (int)(*dir > 0 ? lo : hi);
    return (int)(hi - lo) + 1;
}

double node_idle_visit(struct node_idle *m, int k, double t)
{
    m->visits[k]++;
    m->visits_all++;
    double prev = m->last[k];
    m->last[k] = t;
    if (prev < 0.0)
        return -1.0;
    double h = t - prev;
    m->sum[k] += h;
    m->sq[k] += h * h;
    if (m->intervals == 0 || h < m->gmin)
        m->gmin = h;
    if (m->intervals == 0 || h > m->gmax)
        m->gmax = h;
    m->gsum += h;
    m->gsq += h * h;
    m->intervals++;
    return h;
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

void node_idle_stats(const struct node_idle *m, struct node_stats *st, double *ws)
{
    memset(st, 0, sizeof *st);
    st->visits = m->visits_all;
    st->intervals = m->intervals;
    st->nodes = m->n;
    st->worst_node = -1;
    double ni = (double)m->intervals;
    if (m->intervals) {
        st->gmin = m->gmin;
        st->gmax = m->gmax;
        st->gavg = m->gsum / ni;
        st->gstd = pop_std(ni, m->gsum, m->gsq);
    }
    int k = 0;
    double sa = 0, sqa = 0, ss = 0;
    uint32_t cycles = UINT32_MAX;
    for (int i = 0; i < m->n; i++) {
        uint32_t iv = m->visits[i] ? m->visits[i] - 1u : 0u;
        if (iv < cycles)
            cycles = iv;
        if (iv == 0) {
            st->nodes_no_interval++;
            continue;
        }
        double avg = m->sum[i] / iv, sd = pop_std((double)iv, m->sum[i], m->sq[i]);
        if (st->worst_node < 0 || avg > st->worst_avg) {
            st->worst_avg = avg;
            st->worst_node = i;
        }
        ws[k++] = avg;
        sa += avg;
        sqa += avg * avg;
        ss += sd;
    }
    st->cycles = m->n ? cycles : 0;
    if (k) {
        st->avg_avg = sa / k;
        st->std_avg = pop_std((double)k, sa, sqa);
        st->avg_std = ss / k;
        qsort(ws, (size_t)k, sizeof *ws, cmp_double);
        st->median_avg = k % 2 ? ws[k / 2] : 0.5 * (ws[k / 2 - 1] + ws[k / 2]);
    }
}

/* ---- interferences ---- */

int interf_init(struct interf *m, int n)
{
    memset(m, 0, sizeof *m);
    m->n = n;
    m->next = calloc(n > 0 ? (size_t)n : 1u, sizeof *m->next);
    return m->next ? 0 : -1;
}

void interf_free(struct interf *m)
{
    free(m->next);
    memset(m, 0, sizeof *m);
}

int interf_open(const struct interf *m, int i, double t)
{
    return t >= m->next[i];
}

int interf_update(struct interf *m, int i, int near, double t)
{
    if (!near || t < m->next[i])
        return 0;
    m->next[i] = t + INTERF_WINDOW_S;
    m->count++;
    return 1;
}
