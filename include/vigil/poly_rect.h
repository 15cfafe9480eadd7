/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/poly_rect.h - rectangles as a convenience input of the polygon
 * planner: a struct vigil_plan_cfg (the rectangle planner's input, area
 * and obstacles axis-aligned) planned by vigil_poly_plan().
 *
 * This is how an image that carries only the polygon planner flies a
 * rectangle mission: make size links it in the polygon-capable image, so
 * that image takes both kinds of input within the planner's flash budget.
 * The plan is the polygon planner's (one sweep direction per plan,
 * boustrophedon cells, coverage repair; vigil/poly.h), not the rectangle
 * planner's MERGED method: make bench-plan prints both on the rectangle
 * cases. The paper's Algorithm 3 (VIGIL_PLAN_PAPER) and the perimeter
 * mode stay with vigil_plan().
 *
 * Each rectangle [x0, x1] x [y0, y1] becomes the polygon (x0, y0), (x1, y0),
 * (x1, y1), (x0, y1); the path comes back in the polygon planner's local
 * frame, whose origin is the area's (x0, y0) (stats.origin_x/y).
 *
 * Method: docs/design/plan.md.
 */
#ifndef VIGIL_POLY_RECT_H
#define VIGIL_POLY_RECT_H

#include "vigil/plan.h"
#include "vigil/poly.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Caller-owned storage for the rectangles as polygons and the polygon
 * planner's input built from them (scratch, like ws: off the stack, which
 * the planner below needs nearly all of). */
struct vigil_poly_rects {
    struct vigil_pt area[4];
    struct vigil_pt obst[4u * VIGIL_POLY_MAX_OBST];
    uint16_t obst_n[VIGIL_POLY_MAX_OBST];
    struct vigil_poly_cfg cfg;
};

/* Plan rc (mode VIGIL_PLAN_AREA, method VIGIL_PLAN_MERGED) with the polygon
 * planner, ranking plans by T = L / speed + turn_s x turns. On failure
 * *out and *stats are untouched and returns what vigil_poly_plan() returns
 * for the polygons, or:
 *   VIGIL_ERR_INVAL      NULL pointer; unknown method or mode; obst NULL
 *                        with n_obst > 0
 *   VIGIL_ERR_RANGE      method PAPER or mode PERIMETER (vigil_plan's);
 *                        a rectangle with x0 >= x1 or y0 >= y1
 *   VIGIL_ERR_NONFINITE  NaN or infinity in a rectangle
 *   VIGIL_ERR_LIMIT      n_obst > VIGIL_POLY_MAX_OBST
 * vigil_poly_why(ws) names the cause (ws may not be NULL for it). */
VIGIL_CHECK int vigil_poly_plan_rects(const struct vigil_plan_cfg *rc, float speed,
                                      float turn_s, struct vigil_poly_rects *buf,
                                      struct vigil_poly_ws *ws, struct vigil_path *out,
                                      struct vigil_poly_stats *stats);

#ifdef __cplusplus
}
#endif

#endif
