/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/plan.h - coverage path planning over a rectangle with rectangular
 * obstacles (Acevedo et al. 2013, section 5, Algorithm 3, and an improved
 * method), and perimeter paths (section 6).
 *
 * Every UAV of a team runs the same planner on the same input and gets the
 * same closed path (last vertex = first vertex), patrolled through
 * vigil/path.h. Coordinates are metres in a local mission frame (an area
 * far from the origin is refused, VIGIL_ERR_RANGE: shift UTM coordinates
 * first), angles radians. No allocation: the caller owns the input, the
 * workspace and the output path. Deterministic: equal inputs give
 * bit-identical paths on one build.
 *
 * Method (the paper's formulas, the improved method, overlap, clearance,
 * the free-space rule and tolerances): docs/design/plan.md.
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
    VIGIL_PLAN_MERGED = 1  /* fewer, larger cells, splicing joins (default) */
};

enum vigil_plan_mode {
    VIGIL_PLAN_AREA = 0,      /* cover the area outside the obstacles (s.5) */
    VIGIL_PLAN_PERIMETER = 1  /* patrol the boundary of the area (section 6) */
};

/* Planner input. Caller-owned; read only during vigil_plan(). */
struct vigil_plan_cfg {
    struct vigil_rect area;         /* the area to cover (circumscribing
                                       rectangle, Fig. 5)                   */
    const struct vigil_rect *obst;  /* n_obst obstacles; may overlap each
                                       other and cross the area boundary    */
    uint16_t n_obst;                /* <= VIGIL_PLAN_MAX_OBST               */
    float z;                        /* flight altitude, metres              */
    float theta;                    /* half field of view, rad, (0, pi/2)   */
    float a_max;                    /* highest useful altitude, metres      */
    uint8_t method;                 /* enum vigil_plan_method               */
    uint8_t mode;                   /* enum vigil_plan_mode                 */
    float overlap;                  /* lateral image overlap, [0, 0.9]: lanes
                                       at most 2c(1 - overlap) apart; 0:
                                       lanes up to 2c apart                 */
    float clearance;                /* vehicle radius plus margin, metres,
                                       >= 0: no point of the path closer to
                                       an obstacle or the area's edge; 0:
                                       paths may run along walls            */
};

/* What the planner reports about its result. */
struct vigil_plan_stats {
    uint16_t cells;  /* rectangles clear of obstacles in the chosen decomposition
                        (narrow ones a neighbour's lanes cover included) */
    uint16_t turns;  /* vertices where the heading changes (closed path)    */
    uint16_t points; /* vertices of the returned path, closing one included */
    float c;         /* coverage radius c(z), metres                        */
    float a_free;    /* area A clear of obstacles, m^2 (perimeter: 0)        */
    float length;    /* L, metres                                           */
    float l_opt;     /* A / (2c) (perimeter: L)                             */
    float q;         /* L_opt / L                                           */
    float a_uncovered; /* open area, m^2, that clearance takes out of the
                          coverage guarantee (0 when clearance = 0)         */
};

/* ---- workspace (internal; do not touch fields) -------------------------- */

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

struct vigil_plan_ws {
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

/* ---- planning ------------------------------------------------------------ */

/* Plan the closed coverage (or perimeter) path for cfg into *out.
 * ws is scratch owned by the caller (its contents are meaningless between
 * calls except for vigil_plan_cells() and vigil_plan_why()); stats may be
 * NULL. On success returns 0 and *out holds a closed path; on failure *out
 * and *stats are untouched and returns:
 *   VIGIL_ERR_INVAL       NULL pointer, empty area, unknown method or mode
 *   VIGIL_ERR_NONFINITE   NaN or infinity in any number
 *   VIGIL_ERR_RANGE       theta outside (0, pi/2), a_max < 0, an obstacle
 *                         with x1 <= x0 or y1 <= y0, overlap outside
 *                         [0, 0.9], clearance < 0, an area side, c(z) or
 *                         clearance over VIGIL_PLAN_MAX_KM, an area too far
 *                         from the origin for float32 (max |coordinate|
 *                         > 2^23 tol, tol = VIGIL_PLAN_TOL_PPM ppm
 *                         of the area's larger side)
 *   VIGIL_ERR_LIMIT       more than VIGIL_PLAN_MAX_OBST obstacles (or corner
 *                         contacts), more than VIGIL_PLAN_MAX_CELLS cells,
 *                         or a path longer than VIGIL_PATH_MAX_PTS vertices
 *   VIGIL_ERR_INFEASIBLE  c(z) = 0 (z < 0, z = 0 or z > a_max; both modes), obstacles
 *                         cover the whole area, the free space is not
 *                         connected (with clearance: a passage narrower
 *                         than 2 x clearance cuts part of it off), the area
 *                         is narrower than 2 x clearance, or (perimeter) an
 *                         obstacle blocks the boundary
 * vigil_plan_why(ws) names the exact cause (and the limit's macro). */
VIGIL_CHECK int vigil_plan(const struct vigil_plan_cfg *cfg,
                           struct vigil_plan_ws *ws, struct vigil_path *out,
                           struct vigil_plan_stats *stats);

/* Short static text naming why the last vigil_plan() on ws failed, e.g.
 * "more obstacles than VIGIL_PLAN_MAX_OBST"; "ok" after a success. Never
 * NULL. */
const char *vigil_plan_why(const struct vigil_plan_ws *ws);

/* Cells of the decomposition behind the last successful plan on ws (for
 * plots): returns their number and points *cells at ws-owned storage valid
 * until the next vigil_plan() on ws. */
uint16_t vigil_plan_cells(const struct vigil_plan_ws *ws,
                          const struct vigil_rect **cells);

/* ---- helpers shared with the harness and tests ------------------------- */

/* Coverage radius c(z) of eq. (3), metres; 0 outside 0 <= z <= a_max, for
 * non-finite input or when z tan(theta) overflows. */
float vigil_plan_radius(float z, float theta, float a_max);

/* L_opt = a_free / (2c) of eq. (16), metres; 0 when c <= 0. */
float vigil_plan_lopt(float a_free, float c);

/* Q = L_opt / L of eq. (17); 0 when L <= 0. */
float vigil_plan_quality(float a_free, float c, float length);

/* True when the segment a-b lies in the free space the last vigil_plan()
 * on ws used (area mode, past input validation; see "Free space and
 * tolerances" in docs/design/plan.md;
 * with clearance, the shrunk free space):
 * the planner's own test, which every segment of its path passes. Touching
 * a wall or running along it is free; a == b tests a point. */
bool vigil_plan_seg_free(const struct vigil_plan_ws *ws, struct vigil_pt a,
                         struct vigil_pt b);

/* True when the segment a-b stays inside cfg's area (up to tol) and out of
 * the interior of every obstacle of cfg shrunk by margin metres: the plain
 * geometric check on the caller's own rectangles, for harnesses and tests
 * (the planner's paths pass it with margin = gap). */
bool vigil_plan_seg_clear(const struct vigil_plan_cfg *cfg, struct vigil_pt a,
                          struct vigil_pt b, float margin);

#ifdef __cplusplus
}
#endif

#endif
