/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_index.c - the radio's uniform-grid spatial index (radio.h):
 * the cells of the senders' positions, the disk's neighbour scan and the
 * distance queries.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "radio_int.h"

/* Cell column and row of a position (see radio_index for the two modes). */
static void cell_xy(const struct radio *r, const float *p, int *cx, int *cy)
{
    if (!r->wide) {
        *cx = (int)((p[0] - r->cx0) * r->inv);
        *cy = (int)((p[1] - r->cy0) * r->inv);
    } else {
        double fx = ((double)p[0] - r->dx0) * r->dinv;
        double fy = ((double)p[1] - r->dy0) * r->dinv;
        *cx = fx < (double)r->gw ? (int)fx : r->gw;
        *cy = fy < (double)r->gh ? (int)fy : r->gh;
    }
    if (*cx >= r->gw) *cx = r->gw - 1;
    if (*cy >= r->gh) *cy = r->gh - 1;
}

int radio_index(struct radio *r, const float (*pos)[3], const uint8_t *live, int n)
{
    r->n = 0; /* no valid index until this call succeeds */
    r->pc_valid = 0; /* new positions */
    if (n < 0 || n > RADIO_MAX_SLOTS)
        return RADIO_ERR_ARG;
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int any = 0;
    for (int i = 0; i < n; i++) {
        if (!live[i])
            continue;
        if (!isfinite(pos[i][0]) || !isfinite(pos[i][1]) || !isfinite(pos[i][2]))
            return RADIO_ERR_NONFINITE;
        if (!any || pos[i][0] < x0) x0 = pos[i][0];
        if (!any || pos[i][0] > x1) x1 = pos[i][0];
        if (!any || pos[i][1] < y0) y0 = pos[i][1];
        if (!any || pos[i][1] > y1) y1 = pos[i][1];
        any = 1;
    }
    double most = 4.0 * n + 16.0; /* at most ~4 cells per UAV */
    float cell = r->range / (float)r->ring_n;
    /* Sparse swarms get bigger cells (float, as the cell lookup below). */
    for (int k = 0; k < 64; k++) {
        double gw = floor((double)(x1 - x0) / cell) + 1.0;
        double gh = floor((double)(y1 - y0) / cell) + 1.0;
        if (gw * gh <= most)
            break;
        cell *= 2.0f;
    }
    r->inv = 1.0f / cell;
    r->cx0 = x0;
    r->cy0 = y0;
    double fw = (double)((x1 - x0) * r->inv) + 1.0, fh = (double)((y1 - y0) * r->inv) + 1.0;
    r->wide = !(isfinite(fw) && isfinite(fh) && fw * fh <= most);
    if (!r->wide) {
        r->gw = (int)((x1 - x0) * r->inv) + 1;
        r->gh = (int)((y1 - y0) * r->inv) + 1;
    } else {
        /* An extent the float cells cannot span (1e30 m, or float overflow
         * of x1 - x0): square cells in double, side extent / side count. */
        int side = (int)floor(sqrt(most));
        double ex = (double)x1 - (double)x0, ey = (double)y1 - (double)y0;
        double dcell = (ex > ey ? ex : ey) / side;
        if (dcell < (double)r->range / r->ring_n)
            dcell = (double)r->range / r->ring_n;
        r->dx0 = x0;
        r->dy0 = y0;
        r->dinv = 1.0 / dcell;
        r->gw = (int)(ex * r->dinv) + 1;
        r->gh = (int)(ey * r->dinv) + 1;
        if (r->gw > side + 1) r->gw = side + 1;
        if (r->gh > side + 1) r->gh = side + 1;
    }
    size_t ncell = (size_t)r->gw * (size_t)r->gh;
    size_t ncap = r->n_cap;
    if (GROW(r->cell_start, r->cells_cap, ncell + 1) != 0 ||
        GROW(r->cell_items, ncap, (size_t)n + 1) != 0)
        return RADIO_ERR_NOMEM;
    ncap = r->n_cap;
    if (GROW(r->cell_of, ncap, (size_t)n + 1) != 0 ||
        GROW(r->nb, r->nb_cap, (size_t)n + 1) != 0)
        return RADIO_ERR_NOMEM;
    r->n_cap = ncap;
    if (radio_node_shadow(r) && (GROW(r->nd, r->nd_cap, (size_t)n + 1) != 0 ||
                           GROW(r->cellB, r->cellB_cap, ncell + 1) != 0))
        return RADIO_ERR_NOMEM;
    r->nd_valid = 0; /* new cells: the per-cell maxima are recomputed */
    memset(r->cell_start, 0, (ncell + 1) * sizeof(int));
    for (int i = 0; i < n; i++) {
        if (!live[i]) {
            r->cell_of[i] = -1;
            continue;
        }
        int cx, cy;
        cell_xy(r, pos[i], &cx, &cy);
        int c = cy * r->gw + cx;
        r->cell_of[i] = c;
        r->cell_start[c + 1]++;
    }
    for (size_t c = 0; c < ncell; c++)
        r->cell_start[c + 1] += r->cell_start[c];
    /* stable fill: cell_start[c] is used as a cursor, then restored */
    for (int i = 0; i < n; i++)
        if (r->cell_of[i] >= 0)
            r->cell_items[r->cell_start[r->cell_of[i]]++] = i;
    for (size_t c = ncell; c > 0; c--)
        r->cell_start[c] = r->cell_start[c - 1];
    r->cell_start[0] = 0;
    r->pos = pos;
    r->live = live;
    r->n = n;
    return 0;
}

/* Slots in range of i, in index order: the first `cap` go to out, the
 * count of all of them is returned; *pairs gets the distance checks. */
int radio_scan(const struct radio *r, int i, int *out, int cap, uint64_t *pairs)
{
    int c = r->cell_of[i], cx = c % r->gw, cy = c / r->gw, k = 0;
    float rr = r->range * r->range;
    const float *p = r->pos[i];
    uint64_t np = 0;
    int R = r->ring_n;
    for (int y = cy - R; y <= cy + R; y++) {
        if (y < 0 || y >= r->gh)
            continue;
        for (int x = cx - R; x <= cx + R; x++) {
            if (x < 0 || x >= r->gw)
                continue;
            int cc = y * r->gw + x;
            for (int t = r->cell_start[cc]; t < r->cell_start[cc + 1]; t++) {
                int j = r->cell_items[t];
                if (j == i)
                    continue;
                np++;
                float dx = r->pos[j][0] - p[0], dy = r->pos[j][1] - p[1],
                      dz = r->pos[j][2] - p[2];
                if (dx * dx + dy * dy + dz * dz <= rr) {
                    if (k < cap)
                        out[k] = j;
                    k++;
                }
            }
        }
    }
    *pairs = np;
    return k;
}

int radio_neighbours(const struct radio *r, int i, int *out, int cap)
{
    if (i < 0 || i >= r->n || r->cell_of[i] < 0)
        return 0;
    uint64_t np;
    int k = radio_scan(r, i, out, cap, &np);
    return k > cap ? RADIO_ERR_NOSPC : k;
}

int radio_any_within(const struct radio *r, int i, float d)
{
    if (i < 0 || i >= r->n || r->cell_of[i] < 0 || !(d >= 0.0f))
        return 0;
    double span = r->wide ? (double)d * r->dinv : (double)d * (double)r->inv;
    int ring = span < 1.0 ? 1 : (span > (double)(r->gw + r->gh) ? r->gw + r->gh
                                                                 : (int)ceil(span));
    int c = r->cell_of[i], cx = c % r->gw, cy = c / r->gw;
    float dd = d * d;
    const float *p = r->pos[i];
    for (int y = cy - ring; y <= cy + ring; y++) {
        if (y < 0 || y >= r->gh)
            continue;
        for (int x = cx - ring; x <= cx + ring; x++) {
            if (x < 0 || x >= r->gw)
                continue;
            int cc = y * r->gw + x;
            for (int t = r->cell_start[cc]; t < r->cell_start[cc + 1]; t++) {
                int j = r->cell_items[t];
                if (j == i)
                    continue;
                float dx = r->pos[j][0] - p[0], dy = r->pos[j][1] - p[1],
                      dz = r->pos[j][2] - p[2];
                if (dx * dx + dy * dy + dz * dz <= dd)
                    return 1;
            }
        }
    }
    return 0;
}
