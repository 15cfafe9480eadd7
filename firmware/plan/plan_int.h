/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/plan_int.h - internal interface between the parts of the
 * coverage planner (not installed; callers use vigil/plan.h).
 *
 * The planner (vigil/plan.h: the rectangle methods paper and merged, the
 * polygon method sweep) is one module, one file per job:
 *   plan.c         the API: the entry point and its dispatch by method, the
 *                  rectangle constructor, the formulas of the paper;
 *   plan_geom.c    the geometry kernel: points, segments, boxes, polygons and
 *                  a lane line against polygon edges; every geometric
 *                  primitive of both planners is defined here once
 *                  (make check-plan-geom);
 *   plan_route.c   the router: the shortest route among the obstacles
 *                  through a planner's corner nodes, for every connector,
 *                  way home and repair of both planners;
 *   plan_free.c    the rectangle free-space predicate: a segment against the
 *                  obstacles, the seams where two of them meet, and corner
 *                  contacts;
 *   plan_input.c   rectangle input preparation: validation, snapping,
 *                  clipping, the free area;
 *   plan_cells.c   rectangle decompositions, lane layout and each cell's loop;
 *   plan_tour.c    rectangle tours, routing around obstacles, joins and
 *                  finishing;
 *   plan_rect.c    the rectangle methods: input as rectangles, the loop over
 *                  candidate plans, the perimeter mode;
 *   poly_input.c   polygon input: validation, preparation, the open-space
 *                  predicate, the routing graph;
 *   poly_sweep.c   the lanes and cells of one sweep direction, the way home,
 *                  the per-cell sweep direction;
 *   poly_tour.c    routing, joins, tours and their time cost;
 *   poly.c         the sweep method: the loop over candidates, the free
 *                  area, coverage repair (spurs and lane-end bends).
 * Everything here has external linkage only so that the parts can call each
 * other; the names start with vigil_pl_ (the planners' parts) or vigil_geom_
 * (the kernel) and are not part of the API.
 */
#ifndef VIGIL_PLAN_INT_H
#define VIGIL_PLAN_INT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
/* sine, cosine, tangent, arc tangent: the core's own (vigil/fmath.h), which
 * round alike on every target, so the M4 plans the host's path bit for bit */
#include "vigil/fmath.h"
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

/* ---- small helpers (inline in every part; geometry is plan_geom.c's) ---- */

/* fmaxf/fminf are library calls on the Cortex-M4; inputs here are finite */
static inline float mx(float a, float b)
{
    return a > b ? a : b;
}

static inline float mn(float a, float b)
{
    return a < b ? a : b;
}

static inline float sq(float a)
{
    return a * a;
}

static inline struct vigil_pt pt(float x, float y)
{
    struct vigil_pt p;
    p.x = x;
    p.y = y;
    return p;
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


/* ---- the methods behind vigil_plan() ------------------------------------- */

/* Which methods this build carries (VIGIL_PLAN_WITH_RECT, VIGIL_PLAN_WITH_SWEEP
 * in config.h); a method left out is refused with VIGIL_ERR_RANGE. */
/* paper and merged on cfg (method and mode checked by the caller). */
int vigil_pl_rect_plan(const struct vigil_plan_cfg *cfg, struct vigil_rect_ws *ws,
                       struct vigil_path *out, struct vigil_plan_stats *stats);
/* sweep on cfg (area mode). */
int vigil_pl_poly_plan(const struct vigil_plan_cfg *cfg, struct vigil_poly_ws *ws,
                       struct vigil_path *out, struct vigil_plan_stats *stats);

/* The rectangle methods' view of the input: the rectangles cfg's polygons
 * are (plan_rect.c), with the parameters they use. */
struct vigil_pl_rcfg {
    struct vigil_rect area;
    const struct vigil_rect *obst;
    uint16_t n_obst;
    float z, theta, a_max;
    uint8_t method, mode;
    float overlap, clearance;
};

/* ---- plan_free.c: the free-space predicate ------------------------------ */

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
bool vigil_pl_ws_free(const struct vigil_rect_ws *ws, struct vigil_pt a,
                      struct vigil_pt b);
/* tol = VIGIL_PLAN_TOL_PPM * 1e-6 * max(width, height) of the area. */
float vigil_pl_tol(const struct vigil_rect *area);

/* ---- plan_input.c: input preparation ------------------------------------ */

/* Record why in ws and return rc. */
int vigil_pl_fail(struct vigil_rect_ws *ws, int rc, const char *why);
/* Validate cfg, then fill ws's area, tol, gap, c, prepared obstacles and
 * free area. Changes nothing the caller owns. */
int vigil_pl_prepare(const struct vigil_pl_rcfg *cfg, struct vigil_rect_ws *ws);
/* Sorted, distinct x coordinates of the area and obstacles into ws->sx. */
uint32_t vigil_pl_slab_edges(struct vigil_rect_ws *ws);
/* Obstacle y-intervals over [xa, xb] into ws->ylo/yhi, sorted by lower end. */
uint32_t vigil_pl_slab_blocked(struct vigil_rect_ws *ws, float xa, float xb);

/* ---- plan_cells.c: decomposition, lanes, cell loops --------------------- */

/* Cells of decomposition dec into ws->cell (merged, with lane directions
 * and covered neighbours when improved); the tour part reads them. */
int vigil_pl_cells(struct vigil_rect_ws *ws, unsigned dec, bool improved);
/* The closed loop of cell k into ws->lv / ws->ll. */
int vigil_pl_cell_loop(struct vigil_rect_ws *ws, uint32_t k);

/* ---- plan_tour.c: tours, routing, joins --------------------------------- */

/* The routing graph's nodes and visibility over the prepared obstacles. */
void vigil_pl_build_nodes(struct vigil_rect_ws *ws);
/* Join every cell's loop into one closed tour and finish it; *v, *n and
 * *len describe it (in ws, valid until the next call). */
int vigil_pl_tour(struct vigil_rect_ws *ws, bool improved, struct vigil_pt **v,
                  uint32_t *n, float *len);
/* Vertices of the closed tour v[0..n) where the heading changes. */
uint32_t vigil_pl_count_turns(const struct vigil_pt *v, uint32_t n);

/* ---- plan_geom.c: the geometry kernel ----------------------------------- */

/* Points and segments. */
float vigil_geom_dist(struct vigil_pt a, struct vigil_pt b);
float vigil_geom_dist2(struct vigil_pt a, struct vigil_pt b); /* squared */
/* Twice the signed area of triangle a, b, c (> 0: counter-clockwise). */
float vigil_geom_orient(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c);
/* The point of segment a-b nearest to p (a when a == b). */
struct vigil_pt vigil_geom_closest(struct vigil_pt p, struct vigil_pt a, struct vigil_pt b);
/* Squared distance from p to segment a-b. */
float vigil_geom_pt_seg_d2(struct vigil_pt p, struct vigil_pt a, struct vigil_pt b);
/* Do segments a-b and c-d cross properly (each one's ends strictly on
 * either side of the other's line)? Then *t (if not NULL) is where, as the
 * parameter along a-b. Touching, collinear and degenerate segments do not
 * cross. */
bool vigil_geom_cross(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c, struct vigil_pt d,
                      float *t);
/* Squared distance between segments a-b and c-d (0 when they cross). */
float vigil_geom_seg_d2(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c,
                        struct vigil_pt d);
/* Distance between segments a0-a1 and b0-b1, with the nearest points *p on
 * the first and *q on the second. */
float vigil_geom_seg_near(struct vigil_pt a0, struct vigil_pt a1, struct vigil_pt b0,
                          struct vigil_pt b1, struct vigil_pt *p, struct vigil_pt *q);
/* Nearest edge to g of the polyline t: over the edges t[i]-t[i + 1] for i
 * in idx[0..n) (idx NULL: i = 0 .. n - 1), from best on and stopping once
 * it is <= stop; the least squared distance, *hit its edge (untouched when
 * none is below best). */
float vigil_geom_nearest(const struct vigil_pt *t, const uint16_t *idx, uint16_t n,
                         struct vigil_pt g, float stop, float best, uint16_t *hit);

/* Axis-parallel boxes. */
/* Squared distance between boxes a and b (0 when they meet). */
float vigil_geom_box_gap2(const struct vigil_rect *a, const struct vigil_rect *b);
/* The same between the bounding boxes of two segments: a lower bound of
 * their distance squared that costs no square root. */
float vigil_geom_seg_gap2(struct vigil_pt a0, struct vigil_pt a1, struct vigil_pt b0,
                          struct vigil_pt b1);
/* Is p inside r grown by tol? */
bool vigil_geom_in_box(const struct vigil_rect *r, float tol, struct vigil_pt p);
/* Does segment a-b meet the interior of r shrunk by tol (a set of positive
 * length, so grazing a corner does not count)? a == b tests a point. */
bool vigil_geom_seg_box(const struct vigil_rect *r, float tol, struct vigil_pt a,
                        struct vigil_pt b);

/* Polygons, as vertices v[lo..hi) (closed implicitly). */
/* Bounding box {min x, min y, max x, max y} of p[0..n), n >= 1. */
void vigil_geom_bbox(const struct vigil_pt *p, uint16_t n, float *b);
/* Twice the signed area of polygon q[0..n) in the frame with origin o
 * (> 0: counter-clockwise); its perimeter into *per unless per is NULL. */
float vigil_geom_area2(const struct vigil_pt *q, uint16_t n, struct vigil_pt o, float *per);
/* Crossing-number test: is p inside the polygon v[lo..hi)? A point on an
 * edge may fall either way; callers keep a clearance from edges. */
bool vigil_geom_inside(const struct vigil_pt *v, uint16_t lo, uint16_t hi, struct vigil_pt p);

/* A lane line y = Y against polygon edges. */
/* x[0..n) sorted ascending (insertion sort; n is small). */
void vigil_geom_sort(float *x, uint16_t n);
/* Where the line crosses the edges of v[lo..hi), sorted into ix (room for
 * hi - lo); their count. */
uint16_t vigil_geom_crossings(const struct vigil_pt *v, uint16_t lo, uint16_t hi, float Y,
                              float *ix);
/* The interval [*lo, *hi] where the line meets the capsule of radius d
 * around a-b (a convex set: the hull of its disc and band parts); false
 * when it misses. */
bool vigil_geom_capsule(struct vigil_pt a, struct vigil_pt b, float Y, float d, float *lo,
                        float *hi);

#define NONE 0xFFFFu

/* ---- plan_route.c: the router ------------------------------------------- */

/* Point r's arrays at a workspace's: n corner nodes, visibility rows of
 * stride bytes. */
#define VIGIL_PL_ROUTE_INIT(r, ws, nn)                                          \
    do {                                                                       \
        (r)->node = (ws)->node;                                                \
        (r)->dist = (ws)->dist;                                                \
        (r)->hq = (ws)->hq;                                                    \
        (r)->prv = (ws)->prv;                                                  \
        (r)->seen = (ws)->seen;                                                \
        (r)->vis = &(ws)->vis[0][0];                                           \
        (r)->stride = (uint16_t)sizeof (ws)->vis[0];                           \
        (r)->n = (uint16_t)(nn);                                               \
    } while (0)
/* Asks of one search, at most: every selection relaxes every node. */
#define VIGIL_PL_ROUTE_ASKS(n) (2u * ((uint32_t)(n) + 2u) * ((uint32_t)(n) + 3u))
/* Start the search p -> q (p, q in r->node[n], r->node[n + 1]). */
void vigil_pl_route_begin(struct vigil_route *r, struct vigil_pt p, struct vigil_pt q);
/* Advance it: true when it needs to know whether r->a - r->b is open (set
 * r->ok, then call again); false when done. */
bool vigil_pl_route_step(struct vigil_route *r);
/* The result: the number of inner nodes of the shortest route, left in
 * r->prv as a chain from q (index n + 1) back to p (index n), its length
 * in r->dist[n + 1]; -1 when q cannot be reached. */
int vigil_pl_route_inner(const struct vigil_route *r);

/* ---- the polygon planner's parts ---------------------------------------- */

#define TURN_TAN 0.01f /* a turn: heading change over 0.01 rad */
#define ACROSS 0x8000u /* lane piece flag: laid across the sweep direction */

/* poly_input.c: is the closed segment a-b in F shrunk by m/2 (at least r
 * from every edge, inside the area, outside every obstacle)? a == b tests
 * a point. vigil_pl_open: r = dpred. */
bool vigil_pl_open_r(const struct vigil_poly_ws *ws, struct vigil_pt a, struct vigil_pt b,
                     float r);
bool vigil_pl_open(const struct vigil_poly_ws *ws, struct vigil_pt a, struct vigil_pt b);
/* Validate cfg, then fill ws: polygons in the local frame, tolerances, c,
 * spacing, the routing graph. 0 or a code (ws->why says why). */
int vigil_pl_poly_prepare(const struct vigil_plan_cfg *cfg, struct vigil_poly_ws *ws);

/* poly_sweep.c */
/* Open pieces of lane line Y (rotated frame) appended to ws->ln; with
 * d <= 0 nothing is appended and the open length returned in *len. */
int vigil_pl_lane_pieces(struct vigil_poly_ws *ws, float Y, uint16_t lane, float d, bool emit,
                         float *len);
/* The polygons into ws->r in the frame turned by ang; back with unrot. */
void vigil_pl_rotate(struct vigil_poly_ws *ws, float ang);
struct vigil_pt vigil_pl_unrot(const struct vigil_poly_ws *ws, float x, float y);
/* Lanes and boustrophedon cells of sweep direction ang. */
int vigil_pl_sweep(struct vigil_poly_ws *ws, float ang, bool per_cell);
/* Each cell of the last per-cell sweep at ang laid anew across it. */
void vigil_pl_relay(struct vigil_poly_ws *ws, float ang);

/* poly_tour.c */
int vigil_pl_room(struct vigil_poly_ws *ws, uint32_t add);
/* Room for add vertices at t[at], at <= n_t: t[at..n_t) moves up by add
 * and n_t grows by add. 0, or VIGIL_ERR_LIMIT (nothing moves). */
int vigil_pl_make_room(struct vigil_poly_ws *ws, uint16_t at, uint32_t add);
int vigil_pl_push(struct vigil_poly_ws *ws, struct vigil_pt p);
/* Shortest route p -> q through the corner nodes (the router over
 * vigil_pl_open): inner node count, or -1. */
int vigil_pl_poly_route(struct vigil_poly_ws *ws, struct vigil_pt p, struct vigil_pt q);
int vigil_pl_join(struct vigil_poly_ws *ws, struct vigil_pt q);
int vigil_pl_unfold(struct vigil_poly_ws *ws);
/* One candidate tour of the current sweep from start cell s0. */
int vigil_pl_sweep_tour(struct vigil_poly_ws *ws, uint16_t s0);
uint16_t vigil_pl_turn_at(struct vigil_pt a, struct vigil_pt v, struct vigil_pt b);
/* T = L / v + k x turns of the closed tour t[0..n); *len, *turns. */
float vigil_pl_measure(const struct vigil_poly_ws *ws, const struct vigil_pt *t, uint16_t n,
                       float *len, uint16_t *turns);

#ifdef __cplusplus
}
#endif

#endif
