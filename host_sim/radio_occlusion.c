/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/radio_occlusion.c - occlusion by buildings (radio.h, stage 2):
 * the segment-prism test, the walls a link crosses, and the buildings'
 * uniform grid that keeps the tests to the cells a segment touches.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "radio_int.h"

/* Walls of building b the 3-D segment a-q crosses below its roof: 0 if the
 * segment has no piece of positive length inside the prism, else the
 * surfaces crossed (1 or 2; 1 if it lies wholly inside). Rectangles:
 * Liang-Barsky clipping of the segment's parameter t in [0, 1] by the x and
 * y slabs, then by z < h. A polygon footprint would give its [t0, t1]
 * from its edges the same way. */
static int seg_prism(const struct radio_building *b, const float *a, const float *q)
{
    double t0 = 0.0, t1 = 1.0;
    double o[3] = { a[0], a[1], a[2] }, d[3] = { (double)q[0] - a[0], (double)q[1] - a[1],
                                                 (double)q[2] - a[2] };
    double lo[2] = { b->x0, b->y0 }, hi[2] = { b->x1, b->y1 };
    for (int k = 0; k < 2; k++) {
        double pp[2] = { -d[k], d[k] }, qq[2] = { o[k] - lo[k], hi[k] - o[k] };
        for (int s = 0; s < 2; s++) {
            if (pp[s] == 0.0) {
                if (qq[s] <= 0.0) /* outside, or in the wall's plane */
                    return 0;
                continue;
            }
            double t = qq[s] / pp[s];
            if (pp[s] < 0.0) {
                if (t > t0) t0 = t;
            } else if (t < t1) {
                t1 = t;
            }
        }
    }
    if (isfinite(b->h)) {
        if (d[2] == 0.0) {
            if (!(o[2] < (double)b->h))
                return 0;
        } else {
            double tz = ((double)b->h - o[2]) / d[2];
            if (d[2] > 0.0) {
                if (tz < t1) t1 = tz;
            } else if (tz > t0) {
                t0 = tz;
            }
        }
    }
    if (!(t1 - t0 > 1e-6))
        return 0; /* grazing a wall or a roof edge is not crossing it */
    int w = (t0 > 1e-9) + (t1 < 1.0 - 1e-9);
    return w ? w : 1;
}

int radio_walls(struct radio *r, const float *a, const float *b)
{
    if (r->n_bld == 0)
        return 0;
    float x0 = a[0] < b[0] ? a[0] : b[0], x1 = a[0] < b[0] ? b[0] : a[0];
    float y0 = a[1] < b[1] ? a[1] : b[1], y1 = a[1] < b[1] ? b[1] : a[1];
    float fx0 = (x0 - r->bx0) * r->binv, fx1 = (x1 - r->bx0) * r->binv;
    float fy0 = (y0 - r->by0) * r->binv, fy1 = (y1 - r->by0) * r->binv;
    if (fx1 < 0.0f || fy1 < 0.0f || fx0 >= (float)r->bgw || fy0 >= (float)r->bgh)
        return 0;
    /* non-negative after the test above, or clamped to 0 below: (int) is floor */
    int cx0 = fx0 > 0.0f ? (int)fx0 : 0, cx1 = (int)fx1;
    int cy0 = fy0 > 0.0f ? (int)fy0 : 0, cy1 = (int)fy1;
    if (cx0 < 0) cx0 = 0;
    if (cy0 < 0) cy0 = 0;
    if (cx1 >= r->bgw) cx1 = r->bgw - 1;
    if (cy1 >= r->bgh) cy1 = r->bgh - 1;
    if (++r->bstamp_now == 0) { /* wrapped: clear the stamps */
        memset(r->bstamp, 0, (size_t)r->n_bld * sizeof *r->bstamp);
        r->bstamp_now = 1;
    }
    int walls = 0;
    for (int y = cy0; y <= cy1; y++)
        for (int x = cx0; x <= cx1; x++) {
            int c = y * r->bgw + x;
            for (int t = r->bcell_start[c]; t < r->bcell_start[c + 1]; t++) {
                int k = r->bcell_items[t];
                if (r->bstamp[k] == r->bstamp_now)
                    continue;
                r->bstamp[k] = r->bstamp_now;
                r->st.occl_tests++;
                const struct radio_building *q = &r->bld[k];
                /* bounding boxes that do not overlap (touching is grazing):
                 * no piece of the segment inside, as seg_prism would find */
                if (q->x1 <= x0 || q->x0 >= x1 || q->y1 <= y0 || q->y0 >= y1)
                    continue;
                walls += seg_prism(q, a, b);
            }
        }
    return walls;
}

/* The buildings' uniform grid: cells of the stage-1 range (a segment then
 * touches at most 2 x 2 cells), at most 64 x 64 of them (bigger cells). */
static int build_bgrid(struct radio *r)
{
    int n = r->n_bld;
    float x0 = r->bld[0].x0, y0 = r->bld[0].y0, x1 = r->bld[0].x1, y1 = r->bld[0].y1;
    for (int k = 1; k < n; k++) {
        x0 = fminf(x0, r->bld[k].x0);
        y0 = fminf(y0, r->bld[k].y0);
        x1 = fmaxf(x1, r->bld[k].x1);
        y1 = fmaxf(y1, r->bld[k].y1);
    }
    double cell = r->range > 0.0f ? (double)r->range : 1.0;
    while (((double)x1 - x0) / cell > 63.0 || ((double)y1 - y0) / cell > 63.0)
        cell *= 2.0;
    r->bx0 = x0;
    r->by0 = y0;
    r->binv = (float)(1.0 / cell);
    r->bgw = (int)(((double)x1 - x0) / cell) + 1;
    r->bgh = (int)(((double)y1 - y0) / cell) + 1;
    size_t nc = (size_t)r->bgw * (size_t)r->bgh;
    r->bcell_start = calloc(nc + 1, sizeof *r->bcell_start);
    r->bstamp = calloc((size_t)n, sizeof *r->bstamp);
    if (!r->bcell_start || !r->bstamp)
        return RADIO_ERR_NOMEM;
    size_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            for (size_t c = 0; c < nc; c++)
                r->bcell_start[c + 1] += r->bcell_start[c];
            r->bcell_items = malloc((total ? total : 1) * sizeof *r->bcell_items);
            if (!r->bcell_items)
                return RADIO_ERR_NOMEM;
        }
        for (int k = 0; k < n; k++) {
            int ax = (int)floorf((r->bld[k].x0 - x0) * r->binv),
                bx = (int)floorf((r->bld[k].x1 - x0) * r->binv);
            int ay = (int)floorf((r->bld[k].y0 - y0) * r->binv),
                by = (int)floorf((r->bld[k].y1 - y0) * r->binv);
            if (bx >= r->bgw) bx = r->bgw - 1;
            if (by >= r->bgh) by = r->bgh - 1;
            for (int y = ay; y <= by; y++)
                for (int x = ax; x <= bx; x++) {
                    size_t c = (size_t)y * (size_t)r->bgw + (size_t)x;
                    if (pass == 0) {
                        r->bcell_start[c + 1]++;
                        total++;
                    } else {
                        r->bcell_items[r->bcell_start[c]++] = k;
                    }
                }
        }
    }
    for (size_t c = nc; c > 0; c--)
        r->bcell_start[c] = r->bcell_start[c - 1];
    r->bcell_start[0] = 0;
    return 0;
}

int radio_occl_setup(struct radio *r)
{
    const struct radio_cfg *c = &r->cfg;
    if (!c->bld || c->n_bld < 0)
        return RADIO_ERR_ARG;
    r->bld = malloc((size_t)c->n_bld * sizeof *r->bld);
    if (!r->bld)
        return RADIO_ERR_NOMEM;
    memcpy(r->bld, c->bld, (size_t)c->n_bld * sizeof *r->bld);
    r->n_bld = c->n_bld;
    for (int k = 0; k < r->n_bld; k++)
        if (r->bld[k].kind != 0 || !(r->bld[k].x1 > r->bld[k].x0) ||
            !(r->bld[k].y1 > r->bld[k].y0) || !(r->bld[k].h > 0.0f))
            return RADIO_ERR_ARG;
    if (build_bgrid(r) != 0)
        return RADIO_ERR_NOMEM;
    return 0;
}
