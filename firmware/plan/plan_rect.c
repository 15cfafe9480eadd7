/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner, the rectangle methods (paper, merged): the input as
 * rectangles, the loop over candidate plans and the perimeter mode
 * (docs/design/plan.md holds the reconstruction of Algorithm 3 and eqs. 3,
 * 16, 17; firmware/plan/plan_int.h lists the parts).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

/* ---- input as rectangles -------------------------------------------------------- */

/* The axis-aligned rectangle polygon p[0..n) is, into *r: any orientation,
 * from any corner; an edge may have zero length, so that a degenerate or
 * non-finite rectangle reaches vigil_pl_prepare(), which names it. False
 * when p is no such rectangle. */
static bool rect_of(const struct vigil_pt *p, uint16_t n, struct vigil_rect *r)
{
    if (n != 4u) {
        return false;
    }
    *r = rect(p[0].x, p[0].y, p[2].x, p[2].y);
    for (uint16_t i = 0; i < 4u; i++) {
        if (!isfinite(p[i].x) || !isfinite(p[i].y)) {
            return true;
        }
    }
    bool h0 = p[0].y == p[1].y && p[1].x == p[2].x && p[2].y == p[3].y && p[3].x == p[0].x;
    bool v0 = p[0].x == p[1].x && p[1].y == p[2].y && p[2].x == p[3].x && p[3].y == p[0].y;
    if (!h0 && !v0) {
        return false;
    }
    *r = rect(mn(p[0].x, p[2].x), mn(p[0].y, p[2].y), mx(p[0].x, p[2].x), mx(p[0].y, p[2].y));
    return true;
}

/* cfg as rectangles into *rc (obstacles in ws->in_ob). */
static int rects_of(const struct vigil_plan_cfg *cfg, struct vigil_rect_ws *ws,
                    struct vigil_pl_rcfg *rc)
{
    if (cfg->area == NULL || (cfg->n_obst > 0u && (cfg->obst == NULL || cfg->obst_n == NULL))) {
        return vigil_pl_fail(ws, VIGIL_ERR_INVAL, "NULL area or obstacle array");
    }
    if (cfg->n_obst > VIGIL_PLAN_MAX_OBST) {
        return vigil_pl_fail(ws, VIGIL_ERR_LIMIT, "more obstacles than VIGIL_PLAN_MAX_OBST");
    }
    if (!rect_of(cfg->area, cfg->n_area, &rc->area)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE,
                             "area: not an axis-aligned rectangle (paper and merged plan "
                             "rectangles; sweep plans polygons)");
    }
    uint32_t at = 0;
    for (uint16_t i = 0; i < cfg->n_obst; i++) {
        if (!rect_of(&cfg->obst[at], cfg->obst_n[i], &ws->in_ob[i])) {
            return vigil_pl_fail(ws, VIGIL_ERR_RANGE,
                                 "obstacle: not an axis-aligned rectangle (paper and merged "
                                 "plan rectangles; sweep plans polygons)");
        }
        at += cfg->obst_n[i];
    }
    rc->obst = ws->in_ob;
    rc->n_obst = cfg->n_obst;
    rc->z = cfg->z;
    rc->theta = cfg->theta;
    rc->a_max = cfg->a_max;
    rc->method = cfg->method;
    rc->mode = cfg->mode;
    rc->overlap = cfg->overlap;
    rc->clearance = cfg->clearance;
    return VIGIL_OK;
}


/* ---- planning ------------------------------------------------------------------ */

/* The shortest closed tour so far goes straight to the caller's path: once
 * one candidate has succeeded the plan as a whole succeeds, so *out is still
 * untouched whenever vigil_plan() fails. v has room for the closing vertex. */
static int keep_best(struct vigil_rect_ws *ws, struct vigil_pt *v, uint32_t n,
                     float len, struct vigil_path *out)
{
    v[n] = v[0];
    int rc = vigil_path_init(out, v, (uint16_t)(n + 1u));
    if (rc != VIGIL_OK) {
        return vigil_pl_fail(ws, rc, "path could not be stored");
    }
    ws->best_len = len;
    ws->n_best = (uint16_t)(n + 1u);
    ws->best_turns = (uint16_t)vigil_pl_count_turns(v, n);
    ws->n_best_cell = ws->n_cell;
    memcpy(ws->best_cell, ws->cell, ws->n_cell * sizeof ws->cell[0]);
    return VIGIL_OK;
}

/* Plan one candidate and keep it if it is the shortest so far. */
static int candidate(struct vigil_rect_ws *ws, unsigned dec, bool improved,
                     unsigned inset, struct vigil_path *out)
{
    ws->inset = (uint8_t)inset;
    int rc = vigil_pl_cells(ws, dec, improved);
    if (rc != VIGIL_OK) {
        return rc;
    }
    struct vigil_pt *v;
    uint32_t n;
    float len;
    rc = vigil_pl_tour(ws, improved, &v, &n, &len);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (len < ws->best_len) {
        return keep_best(ws, v, n, len, out);
    }
    return VIGIL_OK;
}

static int plan_perimeter(struct vigil_rect_ws *ws, struct vigil_path *out)
{
    const struct vigil_rect *r = &ws->area;
    struct vigil_pt *v = ws->lv;
    v[0] = pt(r->x0, r->y0);
    v[1] = pt(r->x1, r->y0);
    v[2] = pt(r->x1, r->y1);
    v[3] = pt(r->x0, r->y1);
    for (uint32_t i = 0; i < 4u; i++) {
        if (!vigil_pl_ws_free(ws, v[i], v[(i + 1u) % 4u])) {
            return vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE, "an obstacle blocks the perimeter");
        }
    }
    float len = 0.0f;
    for (uint32_t i = 0; i < 4u; i++) {
        len += vigil_geom_dist(v[i], v[(i + 1u) % 4u]);
    }
    ws->n_cell = 1u;
    ws->cell[0] = *r;
    return keep_best(ws, v, 4u, len, out);
}

int vigil_pl_rect_plan(const struct vigil_plan_cfg *pc, struct vigil_rect_ws *ws,
                       struct vigil_path *out, struct vigil_plan_stats *stats)
{
    ws->n_best_cell = 0u;
    struct vigil_pl_rcfg rcfg;
    const struct vigil_pl_rcfg *cfg = &rcfg;
    int rc = rects_of(pc, ws, &rcfg);
    if (rc != VIGIL_OK) {
        return rc;
    }
    rc = vigil_pl_prepare(cfg, ws);
    if (rc != VIGIL_OK) {
        return rc;
    }
    ws->best_len = INFINITY;
    ws->n_best = 0u;
    ws->cur = 0u;
    if (cfg->mode == (uint8_t)VIGIL_PLAN_PERIMETER) {
        rc = plan_perimeter(ws, out);
    } else if (!(ws->a_free / ws->gap > ws->gap)) { /* a_free > gap^2, no overflow */
        rc = vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE, "obstacles cover the whole area");
    } else {
        vigil_pl_build_nodes(ws);
        rc = candidate(ws, DEC_PAPER, false, 0u, out);
        if (cfg->method == (uint8_t)VIGIL_PLAN_MERGED) {
            /* most inset first: on a tie the path stays off the walls */
            static const uint8_t decs[3] = {DEC_SLAB_X, DEC_SLAB_Y, DEC_PAPER};
            for (uint32_t k = 0; k < 9u; k++) {
                int r2 = candidate(ws, decs[k % 3u], true, 2u - k / 3u, out);
                rc = (rc == VIGIL_OK || r2 == VIGIL_OK) ? VIGIL_OK : rc;
            }
        }
    }
    if (rc != VIGIL_OK) {
        ws->n_best_cell = 0u;
        return rc;
    }
    ws->why = "ok";
    if (stats != NULL) {
        memset(stats, 0, sizeof *stats);
        stats->cells = ws->n_best_cell;
        stats->turns = ws->best_turns;
        stats->points = out->n;
        stats->c = vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max);
        stats->a_uncov = ws->a_unc;
        stats->length = out->length;
        if (cfg->mode == (uint8_t)VIGIL_PLAN_PERIMETER) {
            stats->a_free = 0.0f;
            stats->a_uncov = 0.0f;
            stats->l_opt = out->length;
            stats->q = 1.0f;
        } else {
            stats->a_free = ws->a_free;
            stats->l_opt = vigil_plan_lopt(ws->a_free, ws->c);
            stats->q = vigil_plan_quality(ws->a_free, ws->c, out->length);
        }
        if (pc->speed > 0.0f && isfinite(pc->speed) && isfinite(pc->turn_s)) {
            stats->time = out->length / pc->speed + pc->turn_s * (float)ws->best_turns;
        }
    }
    return VIGIL_OK;
}
