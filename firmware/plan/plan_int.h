/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/plan_int.h - internal interface between the parts of the
 * coverage planner (not installed; callers use vigil/plan.h).
 *
 * The planner (vigil/plan.h) is one logical module in five files, one per
 * job:
 *   plan_free.c   the free-space predicate: a segment against the obstacles,
 *                 the seams where two of them meet, and corner contacts;
 *   plan_input.c  input preparation: validation, snapping, clipping, the
 *                 free area;
 *   plan_cells.c  decompositions, lane layout and each cell's loop;
 *   plan_tour.c   tours, routing around obstacles, joins and finishing;
 *   plan.c        the API and the loop over candidate plans.
 * Everything here has external linkage only so that the parts can call each
 * other; the names start with vigil_pl_ and are not part of the API.
 */
#ifndef VIGIL_PLAN_INT_H
#define VIGIL_PLAN_INT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include "vigil/plan.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HALF_PI 1.57079633f
#define NPTS VIGIL_PATH_MAX_PTS
#define NCELL VIGIL_PLAN_MAX_CELLS
/* the tour buffer keeps one slot free for the closing vertex of the path */
#define TOUR_CAP (NPTS - 1u)

enum { DEC_PAPER, DEC_SLAB_X, DEC_SLAB_Y };

/* ---- small geometry (inline in every part) ------------------------------ */

/* fmaxf/fminf are library calls on the Cortex-M4; inputs here are finite */
static inline float mx(float a, float b)
{
    return a > b ? a : b;
}

static inline float mn(float a, float b)
{
    return a < b ? a : b;
}

static inline struct vigil_pt pt(float x, float y)
{
    struct vigil_pt p;
    p.x = x;
    p.y = y;
    return p;
}

static inline float dist(struct vigil_pt a, struct vigil_pt b)
{
    float dx = b.x - a.x, dy = b.y - a.y;
    return sqrtf(dx * dx + dy * dy);
}

static inline bool same_pt(struct vigil_pt a, struct vigil_pt b)
{
    return a.x == b.x && a.y == b.y;
}

static inline float rect_w(const struct vigil_rect *r)
{
    return r->x1 - r->x0;
}

static inline float rect_h(const struct vigil_rect *r)
{
    return r->y1 - r->y0;
}

static inline struct vigil_rect rect(float x0, float y0, float x1, float y1)
{
    struct vigil_rect r;
    r.x0 = x0;
    r.y0 = y0;
    r.x1 = x1;
    r.y1 = y1;
    return r;
}


/* Closest point to q on segment a-b, as the parameter t in [0, 1]. */
static inline float seg_param(struct vigil_pt a, struct vigil_pt b, struct vigil_pt q)
{
    float ex = b.x - a.x, ey = b.y - a.y;
    float e2 = ex * ex + ey * ey;
    if (!(e2 > 0.0f)) {
        return 0.0f;
    }
    float t = ((q.x - a.x) * ex + (q.y - a.y) * ey) / e2;
    return mn(mx(t, 0.0f), 1.0f);
}

static inline struct vigil_pt lerp(struct vigil_pt a, struct vigil_pt b, float t)
{
    return pt(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
}

static inline float pt_seg_dist(struct vigil_pt q, struct vigil_pt a, struct vigil_pt b)
{
    return dist(q, lerp(a, b, seg_param(a, b, q)));
}

static inline float cross3(struct vigil_pt o, struct vigil_pt a, struct vigil_pt b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}


/* ---- plan_free.c: the free-space predicate ------------------------------ */

/* Does segment a-b meet the interior of r shrunk by tol? */
bool vigil_pl_seg_hits(const struct vigil_rect *r, float tol, struct vigil_pt a,
                       struct vigil_pt b);
/* Is p inside the area grown by tol? */
bool vigil_pl_in_area(const struct vigil_rect *r, float tol, struct vigil_pt p);
/* o clipped to the area into *r; false when thinner than 2 tol there. */
bool vigil_pl_clip_one(const struct vigil_rect *area, const struct vigil_rect *o,
                       float tol, struct vigil_rect *r);
/* The free-space rule of vigil/plan.h ("Free space and tolerances") on n
 * prepared obstacles ob[] of the area: a-b stays in the area, out of every
 * obstacle's interior shrunk by tol, off every seam and through no corner
 * contact. */
bool vigil_pl_free_seg(const struct vigil_rect *area, const struct vigil_rect *ob,
                       uint32_t n, float tol, struct vigil_pt a, struct vigil_pt b);
/* The same on the obstacles ws holds. */
bool vigil_pl_ws_free(const struct vigil_plan_ws *ws, struct vigil_pt a,
                      struct vigil_pt b);
/* tol = VIGIL_PLAN_TOL_PPM * 1e-6 * max(width, height) of the area. */
float vigil_pl_tol(const struct vigil_rect *area);

/* ---- plan_input.c: input preparation ------------------------------------ */

/* Record why in ws and return rc. */
int vigil_pl_fail(struct vigil_plan_ws *ws, int rc, const char *why);
/* Validate cfg, then fill ws's area, tol, gap, c, prepared obstacles and
 * free area. Changes nothing the caller owns. */
int vigil_pl_prepare(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws);
/* Sorted, distinct x coordinates of the area and obstacles into ws->sx. */
uint32_t vigil_pl_slab_edges(struct vigil_plan_ws *ws);
/* Obstacle y-intervals over [xa, xb] into ws->ylo/yhi, sorted by lower end. */
uint32_t vigil_pl_slab_blocked(struct vigil_plan_ws *ws, float xa, float xb);

/* ---- plan_cells.c: decomposition, lanes, cell loops --------------------- */

/* Cells of decomposition dec into ws->cell (merged, with lane directions
 * and covered neighbours when improved); the tour part reads them. */
int vigil_pl_cells(struct vigil_plan_ws *ws, unsigned dec, bool improved);
/* The closed loop of cell k into ws->lv / ws->ll. */
int vigil_pl_cell_loop(struct vigil_plan_ws *ws, uint32_t k);

/* ---- plan_tour.c: tours, routing, joins --------------------------------- */

/* The routing graph's nodes and visibility over the prepared obstacles. */
void vigil_pl_build_nodes(struct vigil_plan_ws *ws);
/* Join every cell's loop into one closed tour and finish it; *v, *n and
 * *len describe it (in ws, valid until the next call). */
int vigil_pl_tour(struct vigil_plan_ws *ws, bool improved, struct vigil_pt **v,
                  uint32_t *n, float *len);
/* Vertices of the closed tour v[0..n) where the heading changes. */
uint32_t vigil_pl_count_turns(const struct vigil_pt *v, uint32_t n);

#ifdef __cplusplus
}
#endif

#endif
