/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/plan.h - coverage path planning over a rectangle with rectangular
 * obstacles (seed 000, Acevedo et al. 2013, section 5, Algorithm 3).
 *
 * Every UAV of a team runs the same planner on the same input and gets the
 * same closed path (last vertex = first vertex); patrolling then happens on
 * that path (vigil/path.h). All coordinates are metres in the mission frame,
 * angles radians. The mission frame must be local: float32 has 24 bits, so
 * an area is refused (VIGIL_ERR_RANGE) when its coordinates are so far from
 * the origin that float spacing there exceeds tol (below), i.e. when
 * max |coordinate| > 2^23 tol, about 84 times the area's larger side (UTM
 * coordinates must be shifted to an origin near the area first, by the
 * caller, who also shifts the path back).
 *
 * The implementation is one module in five files (firmware/plan/plan_int.h):
 * the free-space predicate (plan_free.c), input preparation (plan_input.c),
 * decomposition, lanes and cell loops (plan_cells.c), tours, routing and
 * joins (plan_tour.c), and the API with the loop over candidate plans
 * (plan.c).
 *
 * Reconstruction of the paper (the extracted text lost its formulas):
 *
 *   eq. (3)   c(z) = z tan(theta)   if 0 <= z <= a_max,
 *             c(z) = 0              otherwise;
 *             theta is the half field-of-view angle, so the footprint is a
 *             disc of radius c(z) (eq. 2: C_i = { r : |r - r_i| <= c(z_i) }).
 *   eq. (16)  L_opt = A / (2 c(z)), A the obstacle-free area (m^2): a
 *             footprint of width 2c sweeps 2c m^2 per metre flown.
 *   eq. (17)  Q = L_opt / L for a coverage path of length L (Q <= ~1).
 *
 *   Algorithm 3 (as implemented by VIGIL_PLAN_PAPER):
 *     map[] = { area };
 *     for each obstacle o:                      ("partition", Fig. 6)
 *       for each cell m in map[] meeting the interior of o:
 *         replace m by the non-empty parts of
 *           left   [m.x0, o.x0] x [m.y0, m.y1]   (full height of m)
 *           right  [o.x1, m.x1] x [m.y0, m.y1]   (full height of m)
 *           bottom [o.x0, o.x1] x [m.y0, o.y0]   (clipped to m in x)
 *           top    [o.x0, o.x1] x [o.y1, m.y1]
 *     for each cell k: path[k] = coverage(map[k], c)  ("back and forth",
 *       Fig. 7, closed: see below);
 *     for k = K-1 down to 1: path[k] = join(path[k], path[k+1]);
 *     return path[1].
 *   The paper applies "partition" to the one cell holding an obstacle; here
 *   it is applied to every cell the obstacle meets, which makes obstacles
 *   that span cells, overlap each other or cross the boundary work.
 *
 *   coverage(cell, c): n = max(1, ceil(w / 2c)) lanes parallel to the
 *     cell's y axis at x0 + (k + 1/2) w / n (so lanes are at most 2c apart
 *     and at most c from the side edges), each running the full height, so
 *     every point of the cell is within c of a lane. Lanes are joined
 *     back and forth; the "slight modification" that closes the loop is the
 *     return to the first lane: along the bottom edge when n is even, along
 *     the diagonal when n is odd (or one more lane, if that is shorter);
 *     n = 1 is one lane flown up and back.
 *   join(P, R): the two closed paths are cut at their nearest points p, q
 *     and R is inserted into P through the connector p-q, flown out and
 *     back. A connector that would cross an obstacle is replaced by the
 *     shortest route through the corners of the obstacles (visibility
 *     graph), or by the nearest pair with a free straight connector if that
 *     is shorter. A UAV below roof height never cuts through a building.
 *
 *   VIGIL_PLAN_MERGED (the improved method) keeps completeness but spends
 *   less on everything else. Its lanes end off the cell's end edges: with n
 *   lanes s = w / n apart (s <= 2c) each lane stops
 *     d = sqrt(c^2 - (s/2)^2)   (at most 0.45 h, h the cell's length)
 *   short of both end edges, the largest inset for which every point of the
 *   cell, its corners included, stays within c of a lane or a lane's end
 *   ((s/2)^2 + d^2 <= c^2). So each cell still covers its own closed
 *   rectangle on its lanes alone (turns are free to be spliced away), L
 *   is 2 n d shorter per cell, and the UAV keeps d off the walls at the
 *   lane ends (s/2 at the sides). With an even n >= 4 it also tries a
 *   "way home" variant: the closing run along the low ends of the lanes
 *   covers a band c deep beyond its line, so the inner lanes 1 .. n-2 stop
 *   min(c + d, h'/2) earlier still (h' = h - 2d; a point between two
 *   lanes above the band is then within d of their ends' level, and
 *   (s/2)^2 + d^2 <= c^2 again); that run then counts as a lane and is
 *   never spliced away. That variant also weighs up to two lanes more than
 *   ceil(w / 2c) (closer lanes end farther off the edges; the shortest
 *   loop wins). Inset lanes without a way home, and plain lanes to the
 *   edges, stay candidates too (the join costs of the three differ), so
 *   the choice below still only ever shortens the path. It builds fewer,
 *   larger cells (a sweep
 *   of the free space into maximal slabs along x and along y, then merges
 *   any two cells whose union is a rectangle), chooses the lane direction of
 *   each cell, joins cells in nearest-first order by splicing two tours
 *   (remove one non-lane edge of each, add two free edges) when that is
 *   cheaper than a connector, then shortcuts non-lane vertices whose
 *   neighbours see each other. A narrow cell beside a cell whose lanes run
 *   along it and span its length is covered by those lanes instead of its
 *   own loop (the neighbour's lanes are spread over both) when that is
 *   shorter. It plans several decompositions (x slabs, y slabs, the paper's
 *   cells), each with way-home, inset and plain lanes (in that order, so a
 *   tie goes to the more inset path), and the plain paper plan, and
 *   returns the shortest, so Q(MERGED) >= Q(PAPER) on every input by
 *   construction.
 *
 *   Clearance (make bench-plan reports, per case, the least distance from
 *   the path to any obstacle and to the area's edge): VIGIL_PLAN_PAPER
 *   flies along walls and the boundary by design (clearance 0). MERGED
 *   paths keep about min(d, s/2) off walls where their lanes end, but 0
 *   where lanes are exactly 2c apart (d = 0, e.g. holes160 with c = 5 m and
 *   30 m cells) or where the plain-lane candidate was shorter; joins
 *   (connectors, splices, shortcuts) may pass an obstacle's corner as
 *   closely as the free-space rule allows (narrow: 6 mm), routed ones at
 *   4 tol (the routing nodes sit 4 tol off the corners). With
 *   cfg.clearance = 0 clearance is a by-product, not a guarantee: the
 *   free-space rule below is.
 *
 *   Sensing and safety parameters (both 0 by default, which is the
 *   behaviour above bit for bit):
 *   - overlap in [0, 0.9], the lateral image overlap: every lane layout
 *     above is computed with the radius c' = c(1 - overlap) instead of c,
 *     so lanes are at most 2c' = 2c(1 - overlap) apart and every covered
 *     point is within c' of the path. stats.l_opt = A / (2c') (eq. 16 with
 *     that spacing), so Q stays comparable across overlaps.
 *   - clearance >= 0, vehicle radius plus margin: the plan is made in the
 *     free space shrunk by k = clearance + tol, i.e. the area shrunk by k
 *     and every obstacle grown by k on every side (square corners, so a
 *     little more than clearance off a corner). The free-space rule lets a
 *     path come within tol of that geometry, so no point of the path is
 *     closer than clearance to an obstacle or the area's edge. A passage
 *     narrower than 2k closes: if the free space beyond it is reached
 *     another way it is planned that way, otherwise the plan is refused
 *     (VIGIL_ERR_INFEASIBLE, "... not connected with this clearance ...").
 *     Coverage guarantee with clearance: every point whose distance (along
 *     x and along y, the larger of the two) from every obstacle and from
 *     the area's edge exceeds k + 3 gap is within c' + gap + tol of the
 *     path. What clearance takes out of that guarantee is the band of free
 *     space within k of an obstacle or the edge (square corners);
 *     stats.a_uncovered is its area (the free area with clearance 0 minus
 *     the shrunk one), an upper bound of what is left uncovered: the part
 *     of the band within c' of the path is covered too. stats.a_free and
 *     Q are those of the shrunk free space.
 *
 *   Perimeter mode (seed 000, section 6): the path is the boundary of the
 *   area, counter-clockwise from (x0, y0); Q is reported as 1.
 *
 * Free space and tolerances. With s = max(width, height) of the area,
 * tol = VIGIL_PLAN_TOL_PPM * 1e-6 * s and gap = VIGIL_PLAN_GAP_PPM * 1e-6 * s.
 * Before planning, an obstacle side no thicker than 2 tol is thickened to
 * 4 tol (centred; it would have no interior the rule below could see, and
 * was dropped and flown through before), obstacles are clipped to the
 * area (those left without interior there dropped), obstacle edges that
 * face another obstacle's edge or the area's edge across less than gap
 * are made to meet (a low edge moves down to the lowest such facing edge
 * within gap below where it started, a high edge up to the highest,
 * repeated until nothing moves: obstacles only grow, each edge by at most
 * gap), slivers left by clipping at the area's edge (within 2 tol of it)
 * are dropped, and every corner-to-corner contact gets a plug 3 tol wide. So gaps narrower than gap
 * are closed, and the planner never has to tell a hairline gap from a
 * closed one. On that geometry a path may run along a wall or along the
 * area's edge, but never through an obstacle's interior (shrunk by tol),
 * never along a seam where two obstacles meet or a wall is flush with the
 * area's edge, never through a corner contact. vigil_plan_seg_free() is
 * exactly this test. Free strips thinner than gap are not cells, so
 * completeness reads: every free point farther than 3 gap from every
 * obstacle is within c + gap + tol of the path. Where free space is
 * narrower than 2c a single lane runs down its middle, so it is covered
 * too.
 *
 * Determinism: the result depends only on the input (no randomness, fixed
 * iteration order), so equal inputs give bit-identical paths on one build.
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
                                       at most 2c(1 - overlap) apart; 0 as
                                       before                               */
    float clearance;                /* vehicle radius plus margin, metres,
                                       >= 0: no point of the path closer to
                                       an obstacle or the area's edge; 0 as
                                       before                               */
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
    uint16_t prev[VIGIL_PLAN_NODES_];
    uint8_t seen[VIGIL_PLAN_NODES_];
    uint8_t visp[VIGIL_PLAN_NODES_], visq[VIGIL_PLAN_NODES_];
    uint8_t vis[VIGIL_PLAN_NODES_][(VIGIL_PLAN_NODES_ + 7) / 8];
    uint16_t n_node;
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
 *                         from the origin for float32 (see the top)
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
 * on ws used (area mode, past input validation; see "Free space" above;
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
