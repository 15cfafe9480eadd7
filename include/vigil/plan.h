/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/plan.h - coverage path planning (Acevedo et al. 2013, section 5,
 * Algorithm 3, extended) over an area polygon minus obstacle polygons,
 * and perimeter paths (section 6).
 *
 * One entry point, vigil_plan(), for three methods (cfg.method):
 *   paper   Algorithm 3 as published, for reproducing the paper;
 *   merged  the improved rectangle method (fewer, larger cells);
 *   sweep   the polygon planner (boustrophedon cells of one direction,
 *           coverage repair).
 * paper and merged plan rectangles: the area and every obstacle must be an
 * axis-aligned rectangle (4 vertices); sweep takes any simple polygons,
 * convex or not, either orientation, obstacles that overlap each other,
 * touch or cross the area's edge. vigil_plan_rects() turns an area
 * rectangle and rectangular obstacles into that input.
 *
 * Every UAV of a team runs the same planner on the same input and gets the
 * same closed path (last vertex = first vertex), patrolled through
 * vigil/path.h. Metres, radians, seconds. No allocation: the caller owns
 * the input, the workspace and the output path. Deterministic: equal inputs
 * give bit-identical paths on one build.
 *
 * Frame: paper and merged return the path in the caller's frame (an area
 * far from the origin is refused, VIGIL_ERR_RANGE: shift UTM coordinates
 * first); sweep returns it in a local frame whose origin is the area's
 * first vertex. stats.origin_x/y is that origin (0, 0 for paper and
 * merged): a point (x, y) of the path is (origin_x + x, origin_y + y).
 *
 * Guarantees (area mode): no path segment passes through an obstacle or
 * closer than cfg.clearance to one or to the area's edge. paper and
 * merged cover every free point within c (with clearance, all but the band
 * stats.a_uncov counts). sweep: every sample of the repair grid (spacing
 * h = c / 4) in the flyable set F is within c of the path but those counted
 * in stats.a_uncov, so every point of F at least h from its boundary is
 * within c + h / sqrt(2) of it; no segment retraces the one before it (no
 * heading change within 3 degrees of 180, closing vertex included).
 *
 * Methods (the paper's formulas, the improved method, the polygon sweep,
 * the router, overlap, clearance, the free-space rule and tolerances):
 * docs/design/plan.md.
 */
#ifndef VIGIL_PLAN_H
#define VIGIL_PLAN_H

#include <stdbool.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/path.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Axis-aligned rectangle [x0, x1] x [y0, y1], metres, x0 < x1, y0 < y1. */
struct vigil_rect {
    float x0, y0, x1, y1;
};

enum vigil_plan_method {
    VIGIL_PLAN_PAPER = 0,  /* Algorithm 3 as published (reproduction)       */
    VIGIL_PLAN_MERGED = 1, /* fewer, larger rectangle cells, splicing joins */
    VIGIL_PLAN_SWEEP = 2   /* the polygon planner                           */
};

enum vigil_plan_mode {
    VIGIL_PLAN_AREA = 0,      /* cover the area outside the obstacles (s.5) */
    VIGIL_PLAN_PERIMETER = 1  /* patrol the boundary of the area (section 6;
                                 paper and merged)                          */
};

/* Planner input. Caller-owned; read only during vigil_plan(). */
struct vigil_plan_cfg {
    const struct vigil_pt *area;  /* n_area vertices, metres, caller frame */
    uint16_t n_area;              /* 3 .. VIGIL_POLY_MAX_VERTS (paper and
                                     merged: 4, an axis-aligned rectangle) */
    const struct vigil_pt *obst;  /* all obstacles' vertices, one after the
                                     other (obstacle i has obst_n[i])       */
    const uint16_t *obst_n;       /* n_obst counts, each 3 .. MAX_VERTS
                                     (paper and merged: 4)                  */
    uint16_t n_obst;              /* <= VIGIL_POLY_MAX_OBST (sweep),
                                     VIGIL_PLAN_MAX_OBST (paper, merged);
                                     obst may be NULL when 0               */
    float z;                      /* flight altitude, metres                */
    float theta;                  /* half field of view, rad, (0, pi/2)     */
    float a_max;                  /* highest useful altitude, metres        */
    uint8_t method;               /* enum vigil_plan_method                 */
    uint8_t mode;                 /* enum vigil_plan_mode                   */
    float overlap;                /* lateral image overlap, [0, 0.9]: lanes
                                     at most 2c(1 - overlap) apart         */
    float clearance;              /* vehicle radius plus margin, metres,
                                     >= 0: no point of the path closer to
                                     an obstacle or the area's edge; 0:
                                     paths may run along walls             */
    float speed;                  /* v of the time cost T = L / v + k turns,
                                     m/s; sweep: > 0 (it ranks plans by T);
                                     paper, merged: stats.time only, 0 for
                                     none                                  */
    float turn_s;                 /* k of the time cost, s per turn, >= 0   */
    uint8_t no_repair;            /* sweep: 0 coverage repair; 1 none, the
                                     samples it would repair count in
                                     stats.a_uncov                         */
};

/* What the planner reports about its result. */
struct vigil_plan_stats {
    uint16_t cells;      /* cells of the chosen decomposition               */
    uint16_t turns;      /* vertices where the heading changes (closed)     */
    uint16_t points;     /* vertices of the path, closing one included      */
    uint16_t spurs;      /* sweep: coverage-repair spurs added              */
    uint16_t bends;      /* sweep: coverage-repair lane-end bends added     */
    uint16_t rescans;    /* sweep: repair grid rows scanned again           */
    uint16_t angles;     /* sweep: sweep directions tried                   */
    uint16_t angles_dropped; /* sweep: distinct directions past the limit   */
    float c;             /* coverage radius c(z), metres                    */
    float spacing;       /* sweep: largest lane spacing used, metres        */
    float angle;         /* sweep: chosen sweep direction, rad, [0, pi)     */
    float a_free;        /* area A clear of obstacles, m^2 (perimeter: 0)   */
    float a_uncov;       /* open area, m^2, left out of the coverage
                            guarantee (clearance band; sweep: samples
                            farther than c)                                */
    float sample;        /* sweep: spacing h of the repair grid, metres     */
    float length;        /* L, metres                                       */
    float l_opt;         /* A / (2c) (perimeter: L)                         */
    float q;             /* L_opt / L                                       */
    float time;          /* L / v + k x turns, seconds (0 when speed = 0)   */
    float origin_x, origin_y; /* the path's frame origin (see the top)      */
};

/* ---- rectangles as input ------------------------------------------------ */

/* Rectangles the constructor below stores, at most. */
#define VIGIL_PLAN_RECTS_MAX                                                  \
    (VIGIL_PLAN_MAX_OBST > VIGIL_POLY_MAX_OBST ? VIGIL_PLAN_MAX_OBST : VIGIL_POLY_MAX_OBST)

/* Caller-owned storage for rectangles as polygons (keep it alive while
 * the cfg that points at it is planned). */
struct vigil_plan_rects {
    struct vigil_pt area[4];
    struct vigil_pt obst[4u * VIGIL_PLAN_RECTS_MAX];
    uint16_t obst_n[VIGIL_PLAN_RECTS_MAX];
};

/* Point cfg's area and obstacles at rectangle polygons in buf: each
 * rectangle [x0, x1] x [y0, y1] becomes (x0, y0), (x1, y0), (x1, y1),
 * (x0, y1), its numbers copied as they are (vigil_plan() validates them:
 * paper and merged as rectangles, sweep as polygons). The other fields of
 * cfg are left alone. Returns 0; VIGIL_ERR_INVAL for a NULL cfg, buf or
 * area, or obst NULL with n_obst > 0, VIGIL_ERR_RANGE for an inverted
 * rectangle (x0 > x1 or y0 > y1: the area or one of the first
 * VIGIL_PLAN_RECTS_MAX obstacles), cfg untouched; VIGIL_ERR_LIMIT when
 * n_obst > VIGIL_PLAN_RECTS_MAX (cfg says n_obst obstacles all the same,
 * so that vigil_plan() refuses it and names the limit). */
VIGIL_CHECK int vigil_plan_rects(struct vigil_plan_cfg *cfg, struct vigil_plan_rects *buf,
                                 const struct vigil_rect *area, const struct vigil_rect *obst,
                                 uint16_t n_obst);

/* ---- workspace (internal; do not touch fields) -------------------------- */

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
 * 1 adds the per-cell sweep of the best direction to the candidates; 0
 * (the default: with it the city block case costs 51.9 M instructions on
 * the M4, over the 50 M budget) leaves that code out of the image. */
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

/* The router's state over a planner's corner nodes (firmware/plan/
 * plan_route.c): arrays of n + 2 entries (the query's ends last) and the
 * visibility bit matrix, n rows of stride bytes, all in the workspace. */
struct vigil_route {
    struct vigil_pt *node;
    float *dist, *hq;
    uint16_t *prv;
    uint8_t *seen;
    const uint8_t *vis;
    struct vigil_pt a, b;      /* segment the search asks about */
    uint16_t n, stride, it, u, w;
    uint8_t state, ok, found;
};

/* Corner nodes of the routing graph: 4 per obstacle plus 2 endpoints. */
#define VIGIL_PLAN_NODES_ (4 * VIGIL_PLAN_MAX_OBST + 2)
/* Obstacles plus the plugs that close corner-to-corner contacts. */
#define VIGIL_PLAN_OB_ (2 * VIGIL_PLAN_MAX_OBST)

struct vigil_rect_ws {
    struct vigil_rect in_ob[VIGIL_PLAN_MAX_OBST];   /* the input's rectangles */
    struct vigil_rect area;
    struct vigil_rect ob[VIGIL_PLAN_OB_];          /* snapped, clipped; the */
    uint16_t n_ob, n_real;                         /* plugs come after n_real */
    float tol, gap, c, a_free;                     /* c: lane radius c(1 - overlap) */
    float clr, a_unc;                              /* clearance, area it takes */
    /* current decomposition; dir 0 = lanes along y, 1 = lanes along x */
    struct vigil_rect cell[VIGIL_PLAN_MAX_CELLS];
    uint8_t cell_dir[VIGIL_PLAN_MAX_CELLS];
    uint8_t cell_done[VIGIL_PLAN_MAX_CELLS];
    uint8_t cell_abs[VIGIL_PLAN_MAX_CELLS];        /* covered by a neighbour */
    float cell_lo[VIGIL_PLAN_MAX_CELLS];           /* extent its lanes cover */
    float cell_hi[VIGIL_PLAN_MAX_CELLS];           /* across them            */
    float cell_gap[VIGIL_PLAN_MAX_CELLS];          /* to the joined cells   */
    uint16_t n_cell;
    struct vigil_rect best_cell[VIGIL_PLAN_MAX_CELLS]; /* of the result     */
    uint16_t n_best_cell;
    /* slab sweep scratch */
    float sx[2 * VIGIL_PLAN_OB_ + 2];
    float ylo[VIGIL_PLAN_OB_], yhi[VIGIL_PLAN_OB_];
    /* two tour buffers (old, new); edge i = t[i] -> t[(i + 1) % n] */
    struct vigil_pt t[2][VIGIL_PATH_MAX_PTS];
    uint8_t tl[2][VIGIL_PATH_MAX_PTS];             /* edge i is a lane      */
    uint16_t n_t[2];
    uint8_t cur;
    uint8_t inset;                                 /* lane ends off the edges */
    /* one cell's loop */
    struct vigil_pt lv[VIGIL_PATH_MAX_PTS];
    uint8_t ll[VIGIL_PATH_MAX_PTS];
    uint16_t n_lv;
    /* best closed tour so far (kept in the caller's path) */
    uint16_t n_best, best_turns;
    float best_len;
    /* routing graph over obstacle corners; the last two nodes are p, q */
    struct vigil_pt node[VIGIL_PLAN_NODES_];
    float dist[VIGIL_PLAN_NODES_];
    float hq[VIGIL_PLAN_NODES_];
    uint16_t prv[VIGIL_PLAN_NODES_];
    uint8_t seen[VIGIL_PLAN_NODES_];
    uint8_t vis[VIGIL_PLAN_NODES_][(VIGIL_PLAN_NODES_ + 7) / 8];
    uint16_t n_node;
    struct vigil_route rt;
    struct vigil_pt route[VIGIL_PLAN_NODES_];      /* inner corners p -> q  */
    uint16_t n_route;
    const char *why;                               /* last failure reason   */
};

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
    uint16_t n_lines;                            /* lane lines of the sweep */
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

/* One workspace for every method (the one vigil_plan() last used). */
struct vigil_plan_ws {
    union {
        struct vigil_rect_ws r; /* paper, merged */
        struct vigil_poly_ws p; /* sweep         */
    } u;
    const char *why;
    uint8_t method;
};

/* ---- planning ------------------------------------------------------------ */

/* Plan the closed coverage (or perimeter) path for cfg into *out (frame:
 * see the top). ws is scratch owned by the caller (its contents are
 * meaningless between calls except for vigil_plan_cells(),
 * vigil_plan_seg_free() and vigil_plan_why()); stats may be NULL. On
 * success returns 0 and *out holds a closed path; on failure *out and
 * *stats are untouched and returns:
 *   VIGIL_ERR_INVAL       NULL pointer (cfg, ws, out, area, or obst/obst_n
 *                         with n_obst > 0), unknown method or mode, an
 *                         empty area (paper, merged)
 *   VIGIL_ERR_NONFINITE   NaN or infinity in any number
 *   VIGIL_ERR_RANGE       theta outside (0, pi/2), a_max < 0, overlap
 *                         outside [0, 0.9], clearance < 0; paper, merged:
 *                         a polygon that is not an axis-aligned rectangle,
 *                         an obstacle of zero width or height, an area
 *                         side, c(z) or clearance over VIGIL_PLAN_MAX_KM,
 *                         an area too far from the origin for float32 (max
 *                         |coordinate| > 2^23 tol, tol = VIGIL_PLAN_TOL_PPM
 *                         ppm of the area's larger side); sweep: speed <= 0,
 *                         turn_s < 0, mode perimeter, an area wider than
 *                         VIGIL_POLY_MAX_EXTENT
 *   VIGIL_ERR_POLY_FEW    (sweep) a polygon with fewer than 3 vertices
 *   VIGIL_ERR_POLY_DUP    (sweep) two vertices of one polygon closer than tol
 *   VIGIL_ERR_POLY_SELF   (sweep) two edges of one polygon cross or touch
 *   VIGIL_ERR_POLY_AREA   (sweep) a polygon's area below tol x its extent
 *   VIGIL_ERR_LIMIT       a limit of config.h exceeded: obstacles (or corner
 *                         contacts), cells, vertices, nodes, lanes or path
 *                         vertices (VIGIL_PATH_MAX_PTS)
 *   VIGIL_ERR_INFEASIBLE  c(z) = 0 (z < 0, z = 0 or z > a_max), obstacles
 *                         cover the whole area, the free space is not
 *                         connected (with clearance: a passage narrower
 *                         than 2 x clearance cuts part of it off), the area
 *                         is narrower than 2 x clearance, or (perimeter) an
 *                         obstacle blocks the boundary
 * vigil_plan_why(ws) names the exact cause, the polygon ("area: ..." or
 * "obstacle i: ...", i counted from 0 as in cfg.obst_n) and the limit's
 * macro. Workspace: sizeof(struct vigil_plan_ws), make size reports it. */
VIGIL_CHECK int vigil_plan(const struct vigil_plan_cfg *cfg,
                           struct vigil_plan_ws *ws, struct vigil_path *out,
                           struct vigil_plan_stats *stats);

/* Short static text naming why the last vigil_plan() on ws failed, e.g.
 * "more obstacles than VIGIL_PLAN_MAX_OBST"; "ok" after a success. Never
 * NULL. */
const char *vigil_plan_why(const struct vigil_plan_ws *ws);

/* Cells of the rectangle decomposition behind the last successful paper or
 * merged plan on ws (for plots): returns their number (0 after sweep) and
 * points *cells at ws-owned storage valid until the next vigil_plan(). */
uint16_t vigil_plan_cells(const struct vigil_plan_ws *ws,
                          const struct vigil_rect **cells);

/* Check one polygon (n vertices at p) alone: 0 or the code vigil_plan()
 * would give for it with method sweep; *why (may be NULL) gets the text. */
VIGIL_CHECK int vigil_plan_check_poly(const struct vigil_pt *p, uint16_t n,
                                      const char **why);

/* ---- helpers shared with the harness and tests ------------------------- */

/* Coverage radius c(z) of eq. (3), metres; 0 outside 0 <= z <= a_max, for
 * non-finite input or when z tan(theta) overflows. */
float vigil_plan_radius(float z, float theta, float a_max);

/* L_opt = a_free / (2c) of eq. (16), metres; 0 when c <= 0. */
float vigil_plan_lopt(float a_free, float c);

/* Q = L_opt / L of eq. (17); 0 when L <= 0. */
float vigil_plan_quality(float a_free, float c, float length);

/* True when the segment a-b lies in the free space the last paper or
 * merged vigil_plan() on ws used (area mode, past input validation; see
 * "Free space and tolerances" in docs/design/plan.md; with clearance, the
 * shrunk free space): the planner's own test, which every segment of its
 * path passes. Touching a wall or running along it is free; a == b tests
 * a point. False after sweep. */
bool vigil_plan_seg_free(const struct vigil_plan_ws *ws, struct vigil_pt a,
                         struct vigil_pt b);

/* True when the segment a-b stays inside the area rectangle (up to tol)
 * and out of the interior of every obstacle rectangle shrunk by margin
 * metres: the plain geometric check on the caller's own rectangles, for
 * harnesses and tests (paper and merged paths pass it with margin = gap). */
bool vigil_plan_seg_clear(const struct vigil_rect *area, const struct vigil_rect *obst,
                          uint16_t n_obst, struct vigil_pt a, struct vigil_pt b,
                          float margin);

#ifdef __cplusplus
}
#endif

#endif
