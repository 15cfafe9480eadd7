/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner: the API (vigil/plan.h). vigil_plan() checks what every
 * method shares and hands cfg to the method's part: plan_rect.c (paper,
 * merged) or poly.c (sweep); the rectangle constructor (docs/design/plan.md;
 * plan_int.h lists the parts).
 */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

static void corners(const struct vigil_rect *r, struct vigil_pt *p)
{
    p[0] = pt(r->x0, r->y0);
    p[1] = pt(r->x1, r->y0);
    p[2] = pt(r->x1, r->y1);
    p[3] = pt(r->x0, r->y1);
}

int vigil_plan_rects(struct vigil_plan_cfg *cfg, struct vigil_plan_rects *buf,
                     const struct vigil_rect *area, const struct vigil_rect *obst,
                     uint16_t n_obst)
{
    if (cfg == NULL || buf == NULL || area == NULL || (n_obst > 0u && obst == NULL)) {
        return VIGIL_ERR_INVAL;
    }
    /* an inverted rectangle would be a valid polygon turned the other way:
     * refused here, where it is still one (a non-finite one passes:
     * vigil_plan names it) */
    uint16_t n = n_obst < VIGIL_PLAN_RECTS_MAX ? n_obst : (uint16_t)VIGIL_PLAN_RECTS_MAX;
    for (uint16_t i = 0; i <= n; i++) {
        const struct vigil_rect *r = i < n ? &obst[i] : area;
        bool fin = isfinite(r->x0) && isfinite(r->x1) && isfinite(r->y0) && isfinite(r->y1);
        if (fin && (r->x0 > r->x1 || r->y0 > r->y1)) {
            return VIGIL_ERR_RANGE;
        }
    }
    corners(area, buf->area);
    for (uint16_t i = 0; i < n; i++) {
        corners(&obst[i], &buf->obst[4u * i]);
        buf->obst_n[i] = 4u;
    }
    cfg->area = buf->area;
    cfg->n_area = 4u;
    cfg->obst = n_obst > 0u ? buf->obst : NULL;
    cfg->obst_n = buf->obst_n;
    cfg->n_obst = n_obst;
    return n_obst > VIGIL_PLAN_RECTS_MAX ? VIGIL_ERR_LIMIT : VIGIL_OK;
}

static int refuse(struct vigil_plan_ws *ws, int rc, const char *why)
{
    ws->why = why;
    return rc;
}

int vigil_plan(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws,
               struct vigil_path *out, struct vigil_plan_stats *stats)
{
    if (ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    ws->method = (uint8_t)VIGIL_PLAN_PAPER;
    ws->u.r.n_best_cell = 0u;
    if (cfg == NULL || out == NULL) {
        return refuse(ws, VIGIL_ERR_INVAL, "NULL argument");
    }
    if (cfg->method > (uint8_t)VIGIL_PLAN_SWEEP || cfg->mode > (uint8_t)VIGIL_PLAN_PERIMETER) {
        return refuse(ws, VIGIL_ERR_INVAL, "unknown method or mode");
    }
    int rc;
    if (cfg->method == (uint8_t)VIGIL_PLAN_SWEEP) {
#if VIGIL_PLAN_WITH_SWEEP
        if (cfg->mode != (uint8_t)VIGIL_PLAN_AREA) {
            return refuse(ws, VIGIL_ERR_RANGE, "the perimeter mode is method paper's or merged's");
        }
        ws->method = (uint8_t)VIGIL_PLAN_SWEEP;
        rc = vigil_pl_poly_plan(cfg, &ws->u.p, out, stats);
        ws->why = ws->u.p.why;
#else
        return refuse(ws, VIGIL_ERR_RANGE, "method sweep is not in this build (VIGIL_PLAN_WITH_SWEEP)");
#endif
    } else {
#if VIGIL_PLAN_WITH_RECT
        ws->method = cfg->method;
        rc = vigil_pl_rect_plan(cfg, &ws->u.r, out, stats);
        ws->why = ws->u.r.why;
#else
        return refuse(ws, VIGIL_ERR_RANGE,
                      "methods paper and merged are not in this build (VIGIL_PLAN_WITH_RECT)");
#endif
    }
    return rc;
}

const char *vigil_plan_why(const struct vigil_plan_ws *ws)
{
    if (ws == NULL || ws->why == NULL) {
        return "no plan";
    }
    return ws->why;
}

uint16_t vigil_plan_cells(const struct vigil_plan_ws *ws, const struct vigil_rect **cells)
{
    *cells = ws->u.r.best_cell;
    return ws->method == (uint8_t)VIGIL_PLAN_SWEEP ? 0u : ws->u.r.n_best_cell;
}

bool vigil_plan_seg_free(const struct vigil_plan_ws *ws, struct vigil_pt a, struct vigil_pt b)
{
#if VIGIL_PLAN_WITH_RECT
    return ws != NULL && ws->method != (uint8_t)VIGIL_PLAN_SWEEP && vigil_pl_ws_free(&ws->u.r, a, b);
#else
    (void)ws;
    (void)a;
    (void)b;
    return false;
#endif
}
