/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/poly.h - coverage path planning over a polygonal area with polygonal
 * obstacles (seed 000, Acevedo et al. 2013, section 5, extended from
 * rectangles to polygons).
 *
 * Input: the area is a simple polygon (convex or not); obstacles are simple
 * polygons that may overlap each other, touch, or cross the area's edge (an
 * axis-aligned rectangle is a 4-vertex polygon). Either orientation.
 *
 * Output: a closed path (struct vigil_path, last vertex = first) that the
 * patrol flies, and struct vigil_poly_stats.
 *
 * Local frame. The path is planned and returned in a local frame whose
 * origin is the area's first vertex: a point (x, y) of the path is
 * (origin_x + x, origin_y + y) in the caller's frame (stats.origin_x/y,
 * which equal cfg.area[0]). Coordinates of UTM size (5e6 m, where a float's
 * spacing is 0.5 m) so keep millimetre resolution inside the plan; the
 * caller adds the origin in whatever precision it has. The area may be at
 * most VIGIL_POLY_MAX_EXTENT m across.
 *
 * Method (reconstructed; formulas as implemented):
 *   c(z) = z tan(theta) for 0 < z <= a_max (eq. 3), the footprint radius.
 *   Lanes sit s = 2 c (1 - overlap) apart (overlap in [0, 0.9], the
 *   lateral image overlap), so every point between two lanes is within
 *   s / 2 <= c of one of them.
 *   F, the flyable set: points inside the area and outside every obstacle
 *   whose distance to every edge (of the area and of each obstacle) is at
 *   least d = clearance + m (m = 8 tol, tol = 1e-5 x the area's extent,
 *   at least 1e-5 m). No point of the path leaves F shrunk by m / 2, so no
 *   path point is closer than clearance to an obstacle or the area's edge.
 *   For each candidate sweep direction phi:
 *     1. lanes: lines along phi at spacing <= s across the area, each
 *        clipped exactly to F (on a line, F is the area's inside intervals
 *        minus the obstacles' inside intervals minus, for each edge, the
 *        capsule of radius d around it: a convex set, so one interval).
 *        Across the area's height H at phi: n = ceil(H / s) lines H / n
 *        apart, the outer ones H / 2n from the extremes (as the merged
 *        rectangle planner spaces them), when H / 2n >= d + m; else the
 *        outer ones at max(s / 2, d + m) and the rest evenly between.
 *     1b. inset lane ends (the merged planner's, generalised): a lane piece
 *        on line Y covers the band of F from Y - hd to Y + hu beside it
 *        (half the gaps to the next lines; at the outer lines, the gap to
 *        the extreme), so its end may stop i short of F's edge as long as
 *        the band's part past the new end E lies within c' = 0.999 c of E.
 *        Where exactly one edge comes within 2c + d of the end (F there is
 *        one half-plane) or two edges meeting at a corner convex for F (a
 *        wedge), that part is a convex polygon (band x half-planes) and its
 *        farthest point from E a vertex V, so
 *          i = min over V of  sqrt(c'^2 - (V.y - Y)^2) - (V.x - xe) sg
 *        (xe the end, sg = +1 at the high end, -1 at the low end), at most
 *        c' and 0.45 of the piece's length; i = 0 anywhere else (F wraps
 *        around a corner there, or more edges are near). At a wall
 *        perpendicular to the lanes i = sqrt(c'^2 - hb^2): the merged
 *        planner's d for lanes 2 hb apart;
 *     2. boustrophedon cells (after Choset): a lane piece continues the
 *        cell of the piece on the previous lane when each is the other's
 *        only overlapping piece; otherwise a new cell starts (split/merge
 *        events);
 *     3. tour: from a start cell, repeatedly enter the nearest unvisited
 *        cell at the nearest of its four corner lane ends and fly it back
 *        and forth; join lane ends and cells with a straight segment when
 *        it lies in F, else with the shortest route through the corner
 *        nodes (the bulging corners of F, offset d + m off the polygon's
 *        corner along the bisector; visibility graph, A* with the
 *        straight distance to the goal as the estimate, edges from the
 *        query's start checked only when their node is taken);
 *        finally return to the start. Where the tour turns back onto
 *        the line it came along (heading change within 3 degrees of
 *        180), a side step of c / 4 (else c / 8, c / 16, c / 32; on
 *        either side: the first that lies in F) normal to the incoming
 *        edge is inserted: two turns of about 90 degrees (see the path
 *        contract below).
 *   Candidates: every distinct edge direction of the polygons plus
 *   VIGIL_POLY_FIXED_ANGLES evenly spaced directions, each toured from its
 *   first cell, and the VIGIL_POLY_REFINE best of them from
 *   VIGIL_POLY_STARTS start cells. Tours are ranked by the time cost
 *     T = L / v + k x turns                                 (multirotor)
 *   (v = cfg.speed m/s, k = cfg.turn_s s per turn: a multirotor slows
 *   down and stops at each turn; a turn is a path vertex where the heading
 *   changes by more than 0.01 rad, the closing vertex included). The
 *   VIGIL_POLY_REPAIRS best, one per direction, are repaired (step 4) in
 *   the order of their T before repair, and the least T after repair is
 *   kept (a candidate whose path still folds, where no side step fitted,
 *   loses to every one that does not); ties keep the earlier candidate.
 *   Repair only lengthens a tour and adds turns, so L / v + k x (the
 *   tour's turns before repair) bounds its repaired T from below: a
 *   candidate is dropped as soon as that bound (L growing with each spur
 *   or bend) reaches the best repaired T without a fold.
 *   4. coverage repair: on a grid of spacing h = c / 4 (sweep frame, grown
 *      if the area would need more than VIGIL_POLY_SAMPLES samples), every
 *      sample g in F farther than c from the path gets a spur (straight
 *      or routed) from the nearest point q of the path (about 2 |qg| and
 *      four turns) or from an end v of that edge (2 |vg| and three turns:
 *      v already is one), whichever adds less time, unless a lane-end
 *      bend (below) adds less still. The spur's tip is a
 *      segment along the row from g to ge, the last of the run of
 *      uncovered open samples that follows g on g's row (halved twice
 *      while it does not lie in F or would fold), so one spur covers a
 *      whole wedge; when g is alone, or no such tip fits, a short
 *      crossing g1 g2 at g, perpendicular to its last leg (centred on g
 *      with |g1 g2| = c / 2, or from or to g with c / 4; then c / 4 and
 *      c / 8: the first that lies in F). So the spur is a thin triangle
 *      and never an out-and-back. Spurs only add to the path, so
 *      what was covered stays covered. A sample no route reaches lies
 *      in a part of F cut off from the rest that no lane line crosses and
 *      the path does not see all of: that candidate is dropped, and when
 *      every one is, the plan is refused (INFEASIBLE, as below). Samples
 *      where no tip fits count as uncovered.
 *      Lane-end bend (the slivers beside lane ends at an oblique edge:
 *      lanes s apart and flown back and forth leave every second lane gap
 *      without a connector, and a sliver where s > c (1 + sin alpha),
 *      alpha the edge's angle to the lanes): for an end v of g's nearest
 *      edge, or the path vertex nearest to g, a -> v -> b around it, one
 *      of v's edges (from -> v, from = a
 *      or b) is extended past v to p = v + lambda u, u = (v - from) /
 *      |v - from|, and the path rejoins the other edge (v -> to) at
 *      w = v + e o, o = (to - v) / |to - v|:
 *        a -> p -> w -> b  (from = a)   or   a -> w -> p -> b  (from = b);
 *      lambda = (g - v) . u + j h with j the last of 0 ..
 *      VIGIL_POLY_BEND_STEPS for which g + j h u is in F and farther than
 *      c from the path (the sliver's run along u; j lowered by 2 while
 *      from -> p is not in F), g at most c from the line of u; e = c,
 *      2 c, c / 2 (the first below |to - v| with p -> w in F and no fold).
 *      It adds dT = (lambda + |p w| - e) / v + k (turn(from, p, w) +
 *      turn(p, w, to) - turn(from, v, to)); a connector that arrives at a
 *      lane end runs along the edge, so from -> p stays straight and the
 *      bend usually costs one turn (a spur four). A corner bend keeps v
 *      and takes u = (g - v) / |g - v| instead: a -> v -> p -> w -> b (or
 *      a -> w -> p -> v -> b), dT = (lambda + |p w| - e) / v + k
 *      (turn(from, v, p) + turn(v, p, w) + turn(p, w, to) - turn(from, v,
 *      to)), usually two turns. The cheapest of the twelve (three
 *      vertices, two sides, straight or corner) is taken when it adds less
 *      than the spur and no fewer turns than it removes; when g's
 *      uncovered run along the row (g .. ge, the spur's tip) is longer
 *      than c, only a bend whose new legs come within c of ge as well. The piece v -> w leaves the path,
 *      so the rows within c of it are scanned again (at most 15 rows back:
 *      a bend that would need more is not taken); at most VIGIL_POLY_BENDS
 *      bends per tour (stats.bends), then spurs only. So every sample the
 *      repair passed is within c of the final path.
 *   Path contract: no segment retraces the one before it (no heading
 *   change within 3 degrees of 180, closing vertex included; a fold no
 *   side step fits is left, and tests/core/test_poly.c fails on it). A UAV
 *   that tracks its arc length by projection and aims past each vertex
 *   it reaches (agent.c) stalls at such a fold, where "past the vertex"
 *   lies behind.
 *   Q = L_opt / L with L_opt = A_free / (2 c) (eqs. 16-17), A_free the area
 *   of the area minus the obstacles (scanline integration between vertex
 *   levels, 4 points per level pair: exact when obstacle edges do not
 *   cross inside the area).
 *
 * Coverage guarantee, with clearance: every sample point of F (grid h)
 * is within c of the path, but for those where no spur tip fits (counted
 * in stats.a_uncov); so every point
 * of F at least h from F's boundary is within c + h / sqrt(2) of it.
 * What clearance forbids: open points (inside the area, outside the
 * obstacles) farther than c from F can never be seen; stats.a_uncov is
 * the open area farther than c from the path, measured on the same grid
 * (samples x h^2), which includes them, and passages narrower than 2 d.
 * Where open space narrows below 2 d it is not flown; the far side is
 * reached around it when F connects it, otherwise the plan is refused
 * (INFEASIBLE, "open space split by a passage narrower than 2 clearance"),
 * also when the far side is too small for a lane (found by the repair).
 *
 * Determinism: fixed iteration order, no randomness: equal inputs give
 * bit-identical paths on one build.
 */
#ifndef VIGIL_POLY_H
#define VIGIL_POLY_H

#include <stdbool.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/path.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Start cells tried (the first, middle and last cell of the sweep) on the
 * VIGIL_POLY_REFINE directions whose first-cell tour came out best; every
 * other direction is toured from the first cell only. */
#define VIGIL_POLY_STARTS 3
#define VIGIL_POLY_REFINE 5
/* Tours (best before repair, one per direction) repaired and compared. */
#define VIGIL_POLY_REPAIRS 10
/* Lane-end bends per repaired tour, at most (stats.bends; past it the
 * repair adds spurs only), and the steps of h a bend's extension follows
 * an uncovered run. */
#define VIGIL_POLY_BENDS 64
#define VIGIL_POLY_BEND_STEPS 8
/* Samples of the coverage repair grid, at most. */
#define VIGIL_POLY_SAMPLES 20000
/* Largest extent of the area (metres, in the local frame). */
#define VIGIL_POLY_MAX_EXTENT 1.0e6f
/* Largest cells of one sweep. */
#define VIGIL_POLY_MAX_CELLS_ 128

/* Planner input. Caller-owned; read only during vigil_poly_plan(). */
struct vigil_poly_cfg {
    const struct vigil_pt *area;  /* n_area vertices, metres, caller frame */
    uint16_t n_area;              /* 3 .. VIGIL_POLY_MAX_VERTS              */
    const struct vigil_pt *obst;  /* all obstacles' vertices, one after the
                                     other (obstacle i has obst_n[i])       */
    const uint16_t *obst_n;       /* n_obst counts, each 3 .. MAX_VERTS     */
    uint16_t n_obst;              /* <= VIGIL_POLY_MAX_OBST (obst may be
                                     NULL when 0)                           */
    float z;                      /* flight altitude, metres                */
    float theta;                  /* half field of view, rad, (0, pi/2)     */
    float a_max;                  /* highest useful altitude, metres        */
    float overlap;                /* lateral image overlap, [0, 0.9]        */
    float clearance;              /* vehicle radius + margin, metres, >= 0  */
    float speed;                  /* v of the time cost, m/s, > 0           */
    float turn_s;                 /* k of the time cost, s per turn, >= 0   */
    uint8_t no_repair;            /* 0: coverage repair (step 4); 1: none,
                                     the samples it would repair count in
                                     stats.a_uncov (comparisons at the
                                     sweep's own coverage)                 */
};

struct vigil_poly_stats {
    uint16_t cells;      /* boustrophedon cells of the chosen sweep        */
    uint16_t turns;      /* vertices where the heading changes (closed)    */
    uint16_t points;     /* vertices of the path, closing one included     */
    uint16_t spurs;      /* coverage-repair spurs added                    */
    uint16_t bends;      /* coverage-repair lane-end bends added           */
    uint16_t rescans;    /* repair grid rows scanned again after bends     */
    uint16_t angles;     /* sweep directions tried                         */
    uint16_t angles_dropped; /* distinct directions past the limit         */
    float c;             /* coverage radius c(z), metres                   */
    float spacing;       /* largest lane spacing used, metres              */
    float angle;         /* chosen sweep direction, rad, [0, pi)           */
    float a_free;        /* area minus obstacles, m^2                      */
    float a_uncov;       /* open area farther than c from the path, m^2    */
    float sample;        /* spacing h of the repair grid, metres           */
    float length;        /* L, metres                                      */
    float l_opt;         /* A_free / (2c)                                  */
    float q;             /* L_opt / L                                      */
    float time;          /* L / v + k x turns, seconds                     */
    float origin_x, origin_y; /* the local frame's origin (cfg.area[0])    */
};

/* ---- workspace (internal; do not touch fields) -------------------------- */

struct vigil_poly_lane {
    float x0, x1;        /* along the lane, rotated frame                  */
    uint16_t lane;       /* lane line index                                */
    uint16_t next, prev; /* piece of the same cell on the next / previous  */
};

struct vigil_poly_ws {
    /* input copies, local frame, each polygon counter-clockwise;
       polygon 0 is the area */
    struct vigil_pt v[VIGIL_POLY_MAX_TOTAL];
    struct vigil_pt r[VIGIL_POLY_MAX_TOTAL];     /* rotated copy            */
    uint16_t first[VIGIL_POLY_MAX_OBST + 2];     /* polygon p: v[first[p]
                                                    .. first[p + 1] - 1]    */
    float bb[VIGIL_POLY_MAX_OBST + 1][4];        /* bounding boxes + d     */
    uint16_t n_poly;
    float tol, d, dpred, c, s, a_free, ext, spd, tk; /* spd, tk: cfg speed, turn_s */
    uint8_t no_repair;                           /* cfg.no_repair          */
    /* per-lane scratch */
    float ix[VIGIL_POLY_MAX_VERTS + 1], ix2[VIGIL_POLY_MAX_VERTS + 1];
    float ys[VIGIL_POLY_MAX_TOTAL];
    float blk[2 * VIGIL_POLY_MAX_TOTAL][2];
    /* one sweep */
    struct vigil_poly_lane ln[VIGIL_POLY_MAX_LANES];
    float ln_y[VIGIL_POLY_MAX_LANES];            /* lane line k at y'    */
    uint16_t n_ln;
    uint16_t cell_first[VIGIL_POLY_MAX_CELLS_];
    uint16_t cell_last[VIGIL_POLY_MAX_CELLS_];
    uint8_t cell_done[VIGIL_POLY_MAX_CELLS_];
    uint16_t n_cell;
    float ca, sa;                                /* sweep direction        */
    /* tours: current and best */
    struct vigil_pt t[VIGIL_POLY_MAX_PTS];
    uint16_t n_t;
    struct vigil_pt best[VIGIL_POLY_MAX_PTS];
    uint16_t n_best, best_cells;
    float best_time, best_angle;
    /* routing graph; the last two nodes are the query's ends */
    struct vigil_pt node[VIGIL_POLY_MAX_NODES + 2];
    float dist[VIGIL_POLY_MAX_NODES + 2];
    float hq[VIGIL_POLY_MAX_NODES + 2];          /* straight distance to
                                                    the query's end (A*)  */
    uint16_t prv[VIGIL_POLY_MAX_NODES + 2];
    uint8_t seen[VIGIL_POLY_MAX_NODES + 2];
    uint8_t vis[VIGIL_POLY_MAX_NODES][(VIGIL_POLY_MAX_NODES + 7) / 8];
    uint16_t n_node;
    float ang[VIGIL_POLY_MAX_ANGLES];
    float ang_t[VIGIL_POLY_MAX_ANGLES];          /* time cost per direction */
    float cand_t[VIGIL_POLY_REPAIRS];            /* candidates to repair   */
    uint16_t cand_a[VIGIL_POLY_REPAIRS], cand_s[VIGIL_POLY_REPAIRS], n_cand;
    uint16_t row[VIGIL_POLY_MAX_PTS];            /* repair: a row's segments */
    uint32_t ring[16];                           /* repair: uncovered samples
                                                    of the last 16 rows    */
    const char *why;
    char msg[64];                                /* why, when composed      */
};

/* ---- planning ------------------------------------------------------------ */

/* Plan the closed coverage path for cfg into *out (local frame, see
 * above). ws is caller-owned scratch (meaningless between calls except for
 * vigil_poly_why()); stats may be NULL. On success returns 0; on failure
 * *out and *stats are untouched and returns:
 *   VIGIL_ERR_INVAL       NULL pointer (cfg, ws, out, area, or obst/obst_n
 *                         with n_obst > 0)
 *   VIGIL_ERR_NONFINITE   NaN or infinity in any number
 *   VIGIL_ERR_RANGE       theta outside (0, pi/2), a_max < 0, overlap
 *                         outside [0, 0.9], clearance < 0, speed <= 0,
 *                         turn_s < 0, an area wider than
 *                         VIGIL_POLY_MAX_EXTENT
 *   VIGIL_ERR_POLY_FEW    a polygon with fewer than 3 vertices
 *   VIGIL_ERR_POLY_DUP    two vertices of one polygon closer than tol
 *   VIGIL_ERR_POLY_SELF   two edges of one polygon cross or touch
 *   VIGIL_ERR_POLY_AREA   a polygon's area below tol x its extent
 *   VIGIL_ERR_LIMIT       a limit of config.h (VIGIL_POLY_*) exceeded: too
 *                         many vertices, obstacles, nodes, lanes, cells or
 *                         path vertices
 *   VIGIL_ERR_INFEASIBLE  c(z) = 0, no point of the area is flyable at
 *                         this clearance, or the flyable set is split
 * vigil_poly_why(ws) names the exact cause, the polygon ("area: ..." or
 * "obstacle i: ...", i counted from 0 as in cfg.obst_n) and the limit. */
VIGIL_CHECK int vigil_poly_plan(const struct vigil_poly_cfg *cfg,
                                struct vigil_poly_ws *ws,
                                struct vigil_path *out,
                                struct vigil_poly_stats *stats);

/* Static text naming why the last vigil_poly_plan() on ws failed ("ok"
 * after a success). Never NULL. */
const char *vigil_poly_why(const struct vigil_poly_ws *ws);

/* Check one polygon (n vertices at p) alone: 0 or the code
 * vigil_poly_plan() would give for it; *why (may be NULL) gets the text. */
VIGIL_CHECK int vigil_poly_check(const struct vigil_pt *p, uint16_t n,
                                 const char **why);

#ifdef __cplusplus
}
#endif

#endif
