/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/poly.h - coverage path planning over a simple polygon area (convex
 * or not) with simple polygon obstacles that may overlap each other, touch
 * or cross the area's edge (Acevedo et al. 2013, section 5, extended from
 * rectangles to polygons). Either orientation.
 *
 * Output: a closed path (struct vigil_path, last vertex = first) in a
 * local frame whose origin is the area's first vertex: a point (x, y) of
 * the path is (origin_x + x, origin_y + y) in the caller's frame
 * (stats.origin_x/y, equal to cfg.area[0]). The area may be at most
 * VIGIL_POLY_MAX_EXTENT m across. Metres, radians, seconds. No allocation:
 * the caller owns the input, the workspace and the output. Deterministic:
 * equal inputs give bit-identical paths on one build.
 *
 * Path contract: no segment retraces the one before it (no heading change
 * within 3 degrees of 180, closing vertex included).
 * Coverage: every sample of the repair grid (spacing h = c / 4) in the
 * flyable set F is within c of the path but those counted in
 * stats.a_uncov, so every point of F at least h from its boundary is within
 * c + h / sqrt(2) of it; no path point is closer than cfg.clearance to an
 * obstacle or the area's edge.
 *
 * Method (lanes, inset lane ends, cells, the way home of a one-cell sweep,
 * tours, candidates ranked by time cost, coverage repair with spurs and
 * bends): docs/design/plan.md.
 */
#ifndef VIGIL_POLY_H
#define VIGIL_POLY_H

#include <stdbool.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/path.h"
#include "vigil/plan.h"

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
/* Per-cell sweep directions and closed cell loops (docs/design/plan.md):
 * 1 adds the per-cell sweep of every direction to the candidates; 0 (the
 * default) leaves that code out of the image, whose flash and M4
 * instruction budgets it does not fit yet. */
#ifndef VIGIL_POLY_PER_CELL
#define VIGIL_POLY_PER_CELL 0
#endif
#if VIGIL_POLY_PER_CELL != 0 && VIGIL_POLY_PER_CELL != 1
#error "VIGIL_POLY_PER_CELL must be 0 or 1"
#endif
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
    uint8_t no_repair;            /* 0: coverage repair; 1: none,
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
    float cell_x[VIGIL_POLY_MAX_CELLS_][2];      /* per-cell sweep: a cell's
                                                    extent along the lanes */
    uint8_t cell_loop[VIGIL_POLY_MAX_CELLS_];    /* flown as a closed loop  */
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
    struct vigil_route rt;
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
 * the top). ws is caller-owned scratch (meaningless between calls except for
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
