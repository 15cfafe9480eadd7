/* host_sim/metrics.c - idleness, segment and partition errors; see metrics.h. */
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int area_point_free(const struct sim_scenario *sc, float x, float y)
{
    if (x < sc->area.x0 || x > sc->area.x1 || y < sc->area.y0 || y > sc->area.y1)
        return 0;
    for (int i = 0; i < sc->n_obst; i++) {
        const struct sim_rect *o = &sc->obst[i];
        if (x > o->x0 && x < o->x1 && y > o->y0 && y < o->y1)
            return 0;
    }
    return 1;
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
    return (m->free && m->last && m->visits) ? 0 : -1;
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
    memset(m, 0, sizeof *m);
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
                if (m->last[k] < t)
                    m->visits[k]++;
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

double segment_error(const struct seg_view *v, int n, float length, double *part)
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
    static struct seg_view s[SIM_MAX_UAV];
    int m = n < SIM_MAX_UAV ? n : SIM_MAX_UAV;
    memcpy(s, v, (size_t)m * sizeof *s);
    qsort(s, (size_t)m, sizeof *s, cmp_a);
    double p = fabs((double)s[0].a);
    for (int i = 0; i + 1 < m; i++)
        p += fabs((double)s[i + 1].a - (double)s[i].b);
    p += fabs((double)length - (double)s[m - 1].b);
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
