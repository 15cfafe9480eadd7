/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/poly_rect.c - rectangles planned by the polygon planner (see
 * vigil/poly_rect.h).
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "vigil/poly_rect.h"

static int fail(struct vigil_poly_ws *ws, int rc, const char *why)
{
    ws->why = why;
    return rc;
}

/* The rectangle as a counter-clockwise polygon at p[0..3]: 0, or the code
 * (nothing is written then). */
static int to_poly(const struct vigil_rect *r, struct vigil_pt *p)
{
    if (!isfinite(r->x0) || !isfinite(r->y0) || !isfinite(r->x1) || !isfinite(r->y1)) {
        return VIGIL_ERR_NONFINITE;
    }
    if (!(r->x1 > r->x0) || !(r->y1 > r->y0)) {
        return VIGIL_ERR_RANGE;
    }
    p[0].x = r->x0;
    p[0].y = r->y0;
    p[1].x = r->x1;
    p[1].y = r->y0;
    p[2].x = r->x1;
    p[2].y = r->y1;
    p[3].x = r->x0;
    p[3].y = r->y1;
    return 0;
}

int vigil_poly_plan_rects(const struct vigil_plan_cfg *rc, float speed, float turn_s,
                          struct vigil_poly_rects *buf, struct vigil_poly_ws *ws,
                          struct vigil_path *out, struct vigil_poly_stats *stats)
{
    if (ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (rc == NULL || buf == NULL || out == NULL || (rc->n_obst > 0u && rc->obst == NULL)) {
        return fail(ws, VIGIL_ERR_INVAL, "NULL cfg, buf, out, or obst with n_obst > 0");
    }
    if (rc->method > (uint8_t)VIGIL_PLAN_MERGED || rc->mode > (uint8_t)VIGIL_PLAN_PERIMETER) {
        return fail(ws, VIGIL_ERR_INVAL, "unknown method or mode");
    }
    if (rc->method != (uint8_t)VIGIL_PLAN_MERGED || rc->mode != (uint8_t)VIGIL_PLAN_AREA) {
        return fail(ws, VIGIL_ERR_RANGE,
                    "the paper's method and the perimeter mode are vigil_plan()'s");
    }
    if (rc->n_obst > VIGIL_POLY_MAX_OBST) {
        return fail(ws, VIGIL_ERR_LIMIT, "more obstacles than VIGIL_POLY_MAX_OBST");
    }
    int e = to_poly(&rc->area, buf->area);
    if (e != 0) {
        return fail(ws, e, e == VIGIL_ERR_NONFINITE ? "area: non-finite rectangle corner"
                                                    : "area: x0 >= x1 or y0 >= y1");
    }
    for (uint16_t i = 0; i < rc->n_obst; i++) {
        e = to_poly(&rc->obst[i], &buf->obst[4u * i]);
        if (e != 0) {
            return fail(ws, e, e == VIGIL_ERR_NONFINITE ? "obstacle: non-finite rectangle corner"
                                                        : "obstacle: x0 >= x1 or y0 >= y1");
        }
        buf->obst_n[i] = 4u;
    }
    struct vigil_poly_cfg *cfg = &buf->cfg;
    cfg->area = buf->area;
    cfg->n_area = 4u;
    cfg->obst = rc->n_obst > 0u ? buf->obst : NULL;
    cfg->obst_n = buf->obst_n;
    cfg->n_obst = rc->n_obst;
    cfg->z = rc->z;
    cfg->theta = rc->theta;
    cfg->a_max = rc->a_max;
    cfg->overlap = rc->overlap;
    cfg->clearance = rc->clearance;
    cfg->speed = speed;
    cfg->turn_s = turn_s;
    cfg->no_repair = 0u;
    return vigil_poly_plan(cfg, ws, out, stats);
}
