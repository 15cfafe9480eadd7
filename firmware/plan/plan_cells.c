/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner, part 3 of 5: decompositions into cells, lane
 * layout and each cell's closed loop.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

/* ---- decompositions ------------------------------------------------------------ */

static bool cell_ok(const struct vigil_rect_ws *ws, const struct vigil_rect *r)
{
    return rect_w(r) > ws->gap && rect_h(r) > ws->gap;
}

/* Algorithm 3, "partition" applied to every cell an obstacle meets. */
static int decompose_paper(struct vigil_rect_ws *ws)
{
    ws->n_cell = 1u;
    ws->cell[0] = ws->area;
    for (uint32_t j = 0; j < ws->n_ob; j++) {
        const struct vigil_rect *o = &ws->ob[j];
        uint32_t k = 0;
        while (k < ws->n_cell) { /* bounded: n_cell <= NCELL, k only grows */
            struct vigil_rect m = ws->cell[k];
            float ix0 = mx(m.x0, o->x0), ix1 = mn(m.x1, o->x1);
            float iy0 = mx(m.y0, o->y0), iy1 = mn(m.y1, o->y1);
            if (!(ix1 > ix0) || !(iy1 > iy0)) {
                k++;
                continue;
            }
            struct vigil_rect piece[4];
            uint32_t np = 0;
            piece[np] = rect(m.x0, m.y0, ix0, m.y1); /* left */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            piece[np] = rect(ix0, m.y0, ix1, iy0);   /* bottom */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            piece[np] = rect(ix1, m.y0, m.x1, m.y1); /* right */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            piece[np] = rect(ix0, iy1, ix1, m.y1);   /* top */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            if (ws->n_cell - 1u + np > NCELL) {
                return vigil_pl_fail(ws, VIGIL_ERR_LIMIT, "more cells than VIGIL_PLAN_MAX_CELLS");
            }
            memmove(&ws->cell[k + np], &ws->cell[k + 1u],
                    (ws->n_cell - k - 1u) * sizeof ws->cell[0]);
            for (uint32_t i = 0; i < np; i++) {
                ws->cell[k + i] = piece[i];
            }
            ws->n_cell = (uint16_t)(ws->n_cell - 1u + np);
            k += np;
        }
    }
    return VIGIL_OK;
}

static void transpose(struct vigil_rect *r)
{
    float a = r->x0, b = r->x1;
    r->x0 = r->y0;
    r->x1 = r->y1;
    r->y0 = a;
    r->y1 = b;
}

static void transpose_all(struct vigil_rect_ws *ws)
{
    transpose(&ws->area);
    for (uint32_t i = 0; i < ws->n_ob; i++) {
        transpose(&ws->ob[i]);
    }
}



static int add_slab_cell(struct vigil_rect_ws *ws, float xa, float xb, float lo,
                         float hi)
{
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        struct vigil_rect *m = &ws->cell[k];
        if (m->x1 == xa && m->y0 == lo && m->y1 == hi) {
            m->x1 = xb;
            return VIGIL_OK;
        }
    }
    if (ws->n_cell >= NCELL) {
        return vigil_pl_fail(ws, VIGIL_ERR_LIMIT, "more cells than VIGIL_PLAN_MAX_CELLS");
    }
    ws->cell[ws->n_cell++] = rect(xa, lo, xb, hi);
    return VIGIL_OK;
}

/* Sweep along x: free intervals of each slab, extended across slabs while
 * they keep the same y extent (maximal slabs, a boustrophedon-like cut). */
static int decompose_slabs(struct vigil_rect_ws *ws)
{
    ws->n_cell = 0u;
    uint32_t ns = vigil_pl_slab_edges(ws);
    for (uint32_t s = 0; s + 1u < ns; s++) {
        float xa = ws->sx[s], xb = ws->sx[s + 1u];
        uint32_t nb = vigil_pl_slab_blocked(ws, xa, xb);
        float y = ws->area.y0;
        for (uint32_t i = 0; i <= nb; i++) {
            float hi = i < nb ? ws->ylo[i] : ws->area.y1;
            if (hi > y) {
                int rc = add_slab_cell(ws, xa, xb, y, hi);
                if (rc != VIGIL_OK) {
                    return rc;
                }
            }
            if (i < nb) {
                y = mx(y, ws->yhi[i]);
            }
        }
    }
    return VIGIL_OK;
}

static void remove_cell(struct vigil_rect_ws *ws, uint32_t k)
{
    memmove(&ws->cell[k], &ws->cell[k + 1u], (ws->n_cell - k - 1u) * sizeof ws->cell[0]);
    ws->n_cell--;
}

static void drop_thin_cells(struct vigil_rect_ws *ws)
{
    uint32_t k = 0;
    while (k < ws->n_cell) {
        if (cell_ok(ws, &ws->cell[k])) {
            k++;
        } else {
            remove_cell(ws, k);
        }
    }
}

/* Merge any two cells whose union is a rectangle, until none is left. */
static void merge_cells(struct vigil_rect_ws *ws)
{
    bool changed = true;
    for (uint32_t pass = 0; changed && pass < NCELL; pass++) {
        changed = false;
        for (uint32_t i = 0; i < ws->n_cell; i++) {
            uint32_t j = i + 1u;
            while (j < ws->n_cell) {
                struct vigil_rect *a = &ws->cell[i];
                const struct vigil_rect *b = &ws->cell[j];
                if (a->y0 == b->y0 && a->y1 == b->y1 &&
                    (a->x1 == b->x0 || b->x1 == a->x0)) {
                    a->x0 = mn(a->x0, b->x0);
                    a->x1 = mx(a->x1, b->x1);
                } else if (a->x0 == b->x0 && a->x1 == b->x1 &&
                           (a->y1 == b->y0 || b->y1 == a->y0)) {
                    a->y0 = mn(a->y0, b->y0);
                    a->y1 = mx(a->y1, b->y1);
                } else {
                    j++;
                    continue;
                }
                remove_cell(ws, j);
                changed = true;
            }
        }
    }
}

static int decompose(struct vigil_rect_ws *ws, unsigned dec)
{
    int rc;
    if (dec == DEC_PAPER) {
        rc = decompose_paper(ws);
    } else if (dec == DEC_SLAB_X) {
        rc = decompose_slabs(ws);
    } else {
        transpose_all(ws);
        rc = decompose_slabs(ws);
        transpose_all(ws);
        for (uint32_t k = 0; k < ws->n_cell; k++) {
            transpose(&ws->cell[k]);
        }
    }
    if (rc != VIGIL_OK) {
        return rc;
    }
    drop_thin_cells(ws);
    if (ws->n_cell == 0u) {
        return vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE, "obstacles cover the whole area");
    }
    return VIGIL_OK;
}

/* ---- one cell: closed back-and-forth loop ------------------------------------- */

/* Lanes across a width w: at most 2c apart, at most c from either side. */
static uint32_t lanes_for(float w, float c)
{
    float f = ceilf(w / (2.0f * c));
    if (!(f >= 1.0f)) {
        return 1u;
    }
    if (f > (float)NPTS) {
        return NPTS;
    }
    return (uint32_t)f;
}

/* How far lane ends stay off the cell's end edges (inset cells only): the
 * largest d with (s/2)^2 + d^2 <= c^2 for lanes s apart, so every point of
 * the cell, corners included, stays within c of a lane or its end; capped
 * so that lanes keep a positive length in short cells. */
static float lane_inset(bool inset, uint32_t n, float w, float h, float c)
{
    if (!inset) {
        return 0.0f;
    }
    float half = 0.5f * w / (float)n;
    float d2 = c * c - half * half;
    float d = d2 > 0.0f ? sqrtf(d2) : 0.0f;
    return mn(d, 0.45f * h);
}

/* With an even number (>= 4) of inset lanes the way home runs along the
 * low ends of all of them and covers a band c deep beyond its line, so the
 * inner lanes (1 .. n-2) can stop short of it by this much; then the way
 * home is needed for coverage and counts as a lane. h is the inset length. */
static float home_short(bool home, uint32_t n, float h, float d, float c)
{
    if (!home || n < 4u || (n & 1u) != 0u) {
        return 0.0f;
    }
    return mn(c + d, 0.5f * h);
}

static float loop_len(unsigned inset, uint32_t n, float w, float h, float c)
{
    float d = lane_inset(inset != 0u, n, w, h, c);
    h -= 2.0f * d;
    if (n <= 1u) {
        return 2.0f * h;
    }
    float span = (float)(n - 1u) * (w / (float)n);
    if ((n & 1u) == 0u) {
        return (float)n * h + 2.0f * span - (float)(n - 2u) * home_short(inset > 1u, n, h, d, c);
    }
    return (float)n * h + span + sqrtf(h * h + span * span);
}

/* Lane count for the cell across w (odd counts may take one lane more when
 * that closes the loop more cheaply; with a way home (inset 2) up to two
 * more lanes of any parity, whose closer spacing lets them end farther off
 * the edges); *len gets the loop length. */
static uint32_t plan_lanes(unsigned inset, float w, float h, float c, float *len)
{
    uint32_t n = lanes_for(w, c);
    float l = loop_len(inset, n, w, h, c);
    if (inset > 1u) { /* closer lanes end farther off the edges */
        uint32_t n0 = n;
        for (uint32_t k = n0 + 1u; k <= n0 + 2u && k < NPTS; k++) {
            float l2 = loop_len(inset, k, w, h, c);
            if (l2 < l) {
                n = k;
                l = l2;
            }
        }
    } else if (n > 1u && (n & 1u) != 0u && n < NPTS) {
        float l2 = loop_len(inset, n + 1u, w, h, c);
        if (l2 < l) {
            n++;
            l = l2;
        }
    }
    *len = l;
    return n;
}

static void cell_frame(const struct vigil_rect *r, unsigned dir, float *u0,
                       float *u1, float *v0, float *v1)
{
    if (dir == 0u) {
        *u0 = r->x0;
        *u1 = r->x1;
        *v0 = r->y0;
        *v1 = r->y1;
    } else {
        *u0 = r->y0;
        *u1 = r->y1;
        *v0 = r->x0;
        *v1 = r->x1;
    }
}

static float cell_cost(const struct vigil_rect_ws *ws, const struct vigil_rect *r,
                       unsigned dir)
{
    float u0, u1, v0, v1, len;
    cell_frame(r, dir, &u0, &u1, &v0, &v1);
    (void)plan_lanes(ws->inset, u1 - u0, v1 - v0, ws->c, &len);
    return len;
}

/* The loop of cell k into ws->lv / ws->ll (edge i = lv[i] -> lv[i + 1]). */
int vigil_pl_cell_loop(struct vigil_rect_ws *ws, uint32_t k)
{
    const struct vigil_rect *r = &ws->cell[k];
    unsigned dir = ws->cell_dir[k];
    float u0, u1, v0, v1, len;
    cell_frame(r, dir, &u0, &u1, &v0, &v1);
    /* the lanes may also cover narrow neighbours (absorb_slivers) */
    u0 = ws->cell_lo[k];
    u1 = ws->cell_hi[k];
    uint32_t n = plan_lanes(ws->inset, u1 - u0, v1 - v0, ws->c, &len);
    if (2u * n > TOUR_CAP) {
        return vigil_pl_fail(ws, VIGIL_ERR_LIMIT, "path needs more than VIGIL_PATH_MAX_PTS vertices");
    }
    float s = (u1 - u0) / (float)n;
    float d = lane_inset(ws->inset != 0u, n, u1 - u0, v1 - v0, ws->c);
    v0 += d;
    v1 -= d;
    float x = home_short(ws->inset > 1u, n, v1 - v0, d, ws->c);
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++) {
        float u = (i + 1u == n) ? u1 - 0.5f * s : u0 + ((float)i + 0.5f) * s;
        float lo = (i == 0u || i + 1u == n) ? v0 : v0 + x;
        float va = (i & 1u) ? v1 : lo, vb = (i & 1u) ? lo : v1;
        struct vigil_pt a = dir == 0u ? pt(u, va) : pt(va, u);
        struct vigil_pt b = dir == 0u ? pt(u, vb) : pt(vb, u);
        ws->lv[m] = a;
        ws->ll[m++] = 1u;  /* the lane itself */
        ws->lv[m] = b;
        ws->ll[m++] = 0u;  /* turn to the next lane, or the way home */
    }
    if (x > 0.0f) {
        ws->ll[m - 1u] = 1u; /* the way home covers the inner lanes' ends */
    }
    ws->n_lv = (uint16_t)m;
    return VIGIL_OK;
}

static void reset_extents(struct vigil_rect_ws *ws)
{
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        float u0, u1, v0, v1;
        cell_frame(&ws->cell[k], ws->cell_dir[k], &u0, &u1, &v0, &v1);
        ws->cell_lo[k] = u0;
        ws->cell_hi[k] = u1;
        ws->cell_abs[k] = 0u;
    }
}

/* Let the lanes of cell k also cover a narrow neighbour j that lies beside
 * them (across the lanes) and within their length, when k's lanes spread
 * over both are shorter than the two loops. The lanes stay inside k. */
static void absorb_slivers(struct vigil_rect_ws *ws)
{
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        if (ws->cell_abs[k] == 1u) {
            continue;
        }
        unsigned dir = ws->cell_dir[k];
        float u0, u1, v0, v1, cost;
        cell_frame(&ws->cell[k], dir, &u0, &u1, &v0, &v1);
        (void)plan_lanes(ws->inset, ws->cell_hi[k] - ws->cell_lo[k], v1 - v0, ws->c,
                         &cost);
        for (uint32_t j = 0; j < ws->n_cell; j++) {
            float ju0, ju1, jv0, jv1;
            if (j == k || ws->cell_abs[j] != 0u) {
                continue;
            }
            cell_frame(&ws->cell[j], dir, &ju0, &ju1, &jv0, &jv1);
            if (jv0 < v0 || jv1 > v1) {
                continue;
            }
            float lo = ws->cell_lo[k], hi = ws->cell_hi[k];
            if (ju1 == lo) {
                lo = ju0;
            } else if (ju0 == hi) {
                hi = ju1;
            } else {
                continue;
            }
            float len;
            uint32_t n = plan_lanes(ws->inset, hi - lo, v1 - v0, ws->c, &len);
            float half = 0.5f * (hi - lo) / (float)n;
            if (lo + half < u0 || hi - half > u1 ||
                !(len < cost + cell_cost(ws, &ws->cell[j], ws->cell_dir[j]))) {
                continue;
            }
            ws->cell_lo[k] = lo;
            ws->cell_hi[k] = hi;
            ws->cell_abs[j] = 1u; /* covered by k */
            ws->cell_abs[k] = 2u; /* covers others: cannot be absorbed */
            cost = len;
        }
    }
}

int vigil_pl_cells(struct vigil_rect_ws *ws, unsigned dec, bool improved)
{
    int rc = decompose(ws, dec);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (improved) {
        merge_cells(ws);
    }
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        ws->cell_dir[k] = 0u;
        if (improved && cell_cost(ws, &ws->cell[k], 1u) < cell_cost(ws, &ws->cell[k], 0u)) {
            ws->cell_dir[k] = 1u;
        }
    }
    reset_extents(ws);
    if (improved) {
        absorb_slivers(ws);
    }
    return VIGIL_OK;
}
