/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/patrol.h - distributed patrolling of a path by robots of different
 * speeds: one-to-one segment division (seed 000, Acevedo et al. 2013,
 * Algorithms 1 and 2) and a finite-time variant.
 *
 * ---------------------------------------------------------------------------
 * Reconstruction of the paper (the extracted text garbles the formulas)
 * ---------------------------------------------------------------------------
 * Path P of length L, arc length s in [0, L]. Robot i has max speed v_i, a
 * direction d_i in {-1, +1} and a segment P_i = [a_i, b_i].
 *
 * Target partition, eq. (13):   L_i = L v_i / sum_j v_j
 * Segment sweep time, eq. (14): T   = L_i / v_i = L / sum_j v_j
 * Max idleness on the path, eq. (15): h_max = 2 L / sum_j v_j  (each point of
 *   P_i is visited at least once every two sweeps of P_i)
 * Info spread bound, eq. (18): T_share = T + (N - 1) T = N T = N L / sum v
 *
 * Algorithm 2 (divide), for robot i meeting robot j, written for the robot
 * on the left of the pair (the one moving towards increasing s in the
 * paper):
 *     a_i' = a_i
 *     b_i' = a_i + v_i / (v_i + v_j) * (b_j - a_i)
 * and for the robot on the right:
 *     b_i' = b_i
 *     a_i' = b_i - v_i / (v_i + v_j) * (b_i - a_j)
 * i.e. the union [A, B] = [a_left, b_right] (any gap between the two
 * segments included) is split at
 *     m = A + (B - A) v_left / (v_left + v_right)
 * so that both robots need the same time (m - A) / v_left = (B - m) / v_right
 * to sweep their part.
 *
 * Algorithm 1 (patrol), every control tick:
 *     v_i = v_i^max
 *     on contact with j: exchange ([a, b], v^max, info); fuse info;
 *         P_i = divide(...); then both go to the common endpoint and turn,
 *         so that neighbours part and meet again
 *     if s_i reaches 0:  a_i = 0, d_i = +1
 *     if s_i reaches L:  b_i = L, d_i = -1
 *     move; keep moving past b_i (or a_i) until a contact or a path end
 *
 * ---------------------------------------------------------------------------
 * Choices the text leaves open, settled here (each one is tested)
 * ---------------------------------------------------------------------------
 * Who is left. Decided from path coordinates both sides share, never from
 * the direction of travel alone (two robots moving the same way would both
 * take the left part): the robot whose segment midpoint (a + b) / 2 is
 * smaller is on the left; equal midpoints fall back to the position s, then
 * to the smaller id. Both sides evaluate the same expression on the same
 * pair of segments, so they compute the same m.
 *
 * Initial segment. A robot starts with the empty segment [s0, s0] at its
 * start position, not with [0, L]: starting everyone with the whole path
 * makes every union [0, L], so robots pile up into convoys and stretches of
 * the path between the convoys are never visited again. A lone robot grows
 * its segment only at the path ends (a = 0 or b = L), as in Algorithm 1;
 * everything else is claimed through unions at contacts.
 *
 * Gap. The union [A, B] includes whatever lies between the two segments, so
 * the segment of a robot that failed silently between two others is
 * absorbed the first time they meet (they both keep moving past their
 * segment ends until they do).
 *
 * After a division. A robot outside its new segment heads into it. A robot
 * inside it and moving towards the common endpoint m keeps going, turns at
 * m and so parts from its neighbour. A robot inside its new segment and
 * moving away from m keeps its direction: it is never turned back. That is
 * what breaks the livelock in which a fast robot catching a slow end robot
 * from behind drags it back every time, so the slow one never reaches the
 * path end again and the stretch next to the end is never visited.
 *
 * Same-direction contact (a fast robot catches up with a slower one): the
 * rule above applies unchanged. The robot ahead keeps going; the one behind
 * either continues to m and turns there, or, if it is already past m, turns
 * at once.
 *
 * Folded lanes. A back-and-forth coverage path passes close to itself: two
 * robots can be within radio range while far apart along the path. A
 * contact divides only when the two positions along the path are within
 * contact_span (config) of each other; otherwise it only fuses information.
 *
 * Announced leave. A robot that leaves says so (flag in its beacon); the
 * neighbour it is in contact with takes the union of both segments and,
 * in the fast mode, drops it from its coordination variables.
 *
 * ---------------------------------------------------------------------------
 * Fast mode (VIGIL_DIV_FAST): finite-time convergence
 * ---------------------------------------------------------------------------
 * In the spirit of the coordination variables of Kingston, Beard and
 * Holt (2008), extended to heterogeneous speeds: each robot keeps the sum of
 * max speeds V_l and the count n_l of the robots on its left, and V_r, n_r on
 * its right. A robot at s = 0 knows V_l = 0 exactly (likewise V_r = 0 at
 * s = L); at a contact the left robot i learns V_r = v_j + V_r(j) and the
 * right robot j learns V_l = v_i + V_l(i). Each robot then computes its
 * final segment directly:
 *     a_i = L V_l / (V_l + v_i + V_r),   b_i = L (V_l + v_i) / (V_l + v_i + V_r)
 * Exact values enter at the path ends and travel one neighbour per meeting,
 * so after a disturbance the partition is exact within a bounded number of
 * sweeps (tests check <= 2 N L / sum v). A neighbour that does not know its
 * far side yet (it has just joined) is taken to sit between us and the
 * chain we knew, so a join updates both of its neighbours at once. Until
 * both sides are known a robot uses the one-to-one division; the two modes
 * share all motion rules.
 *
 * The module is pure: it holds one robot's state and is driven with the
 * robot's position along the path and the neighbours' views (from beacons).
 */
#ifndef VIGIL_PATROL_H
#define VIGIL_PATROL_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/wire.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Division modes. */
#define VIGIL_DIV_PAPER 0u /* one-to-one division, Algorithm 2 (default) */
#define VIGIL_DIV_FAST 1u  /* coordination variables, finite time */

#ifndef VIGIL_DIV_DEFAULT
#define VIGIL_DIV_DEFAULT VIGIL_DIV_PAPER
#endif

/* Flags of a robot's view (same bits as the beacon flags on the wire). */
#define VIGIL_PATROL_LEAVING 1u     /* announced leave */
#define VIGIL_PATROL_KNOWN_LEFT 2u  /* V_l, n_l are exact-derived, not guessed */
#define VIGIL_PATROL_KNOWN_RIGHT 4u /* V_r, n_r likewise */

struct vigil_patrol_cfg {
    float length;       /* L, metres, > 0 */
    float vmax;         /* this robot's max speed, m/s, > 0 */
    float contact_span; /* max |s_i - s_j| (m) for a contact to divide; > 0 */
    float end_tol;      /* how close to 0 / L counts as "at the end", m, >= 0 */
    uint16_t id;        /* 1..65534, unique in the team */
    uint8_t mode;       /* VIGIL_DIV_PAPER or VIGIL_DIV_FAST */
};

/* One robot's view, as it sends it and as a neighbour receives it. */
struct vigil_patrol_view {
    float s;      /* position along the path, m, [0, L] */
    float a, b;   /* segment, m, 0 <= a <= b <= L */
    float vmax;   /* m/s */
    float vl, vr; /* fast mode: sum of max speeds left / right, m/s */
    uint16_t nl, nr; /* fast mode: robots left / right */
    uint16_t id;
    int8_t dir;   /* +1 towards L, -1 towards 0 */
    uint8_t flags; /* VIGIL_PATROL_* */
};

/* Fields s .. nr of a view have the layout of the same fields of struct
 * vigil_beacon, so they move between the two as one block. */
#define VIGIL_PATROL_VIEW_SPAN \
    (offsetof(struct vigil_patrol_view, nr) + sizeof(uint16_t) - \
     offsetof(struct vigil_patrol_view, s))
VIGIL_STATIC_ASSERT(offsetof(struct vigil_beacon, nr) - offsetof(struct vigil_beacon, s) ==
                            offsetof(struct vigil_patrol_view, nr) -
                                offsetof(struct vigil_patrol_view, s) &&
                        offsetof(struct vigil_beacon, vr) - offsetof(struct vigil_beacon, s) ==
                            offsetof(struct vigil_patrol_view, vr) -
                                offsetof(struct vigil_patrol_view, s),
                    "beacon and patrol view layouts differ");

/* State of one robot (internal; read through the accessors). */
struct vigil_patrol {
    struct vigil_patrol_cfg cfg;
    struct vigil_patrol_view me; /* own s, segment, coordination variables */
    float turn_at;   /* common endpoint to turn at, or < 0 when none */
    int8_t turn_dir; /* direction to take at turn_at */
    uint16_t left_id, right_id; /* last neighbour heard on each side, 0 none */
};

/* Start a robot at s0 (clamped to [0, L]) moving in dir0 (+1 or -1).
 * Returns 0 or VIGIL_ERR_INVAL / VIGIL_ERR_RANGE / VIGIL_ERR_NONFINITE /
 * VIGIL_ERR_ID for a bad config; *p is untouched on error. */
VIGIL_CHECK int vigil_patrol_init(struct vigil_patrol *p,
                                  const struct vigil_patrol_cfg *cfg, float s0,
                                  int8_t dir0);

/* Feed the robot's current position along the path (m). Applies the path
 * end rules and the turn at a common endpoint; returns the direction to fly
 * (+1 or -1). Non-finite s is ignored (direction unchanged). */
int8_t vigil_patrol_advance(struct vigil_patrol *p, float s);

/* A neighbour's view arrived (from its beacon). Validates it with the
 * beacon's checks (wire.h, tolerance 1 mm + 10 ppm of our L; in-tolerance
 * values are clamped), then divides if it is a path contact. Returns 1 if the segment was divided,
 * 0 for an information-only contact (folded lane, other path length),
 * or VIGIL_ERR_* (state untouched) for an invalid view or the own id. */
VIGIL_CHECK int vigil_patrol_contact(struct vigil_patrol *p,
                                     const struct vigil_patrol_view *peer);

/* Own view, for the next beacon. */
void vigil_patrol_view(const struct vigil_patrol *p, struct vigil_patrol_view *out);

/* Change max speed (speed-change event); returns 0 or VIGIL_ERR_RANGE. */
VIGIL_CHECK int vigil_patrol_set_speed(struct vigil_patrol *p, float vmax);

/* Mark this robot as leaving (the flag goes out in its beacons). */
void vigil_patrol_leave(struct vigil_patrol *p);

/* Algorithm 2 alone: the one-to-one division of `self` with `peer` (both
 * views on the same path). Writes the new segment of `self` to *a, *b and
 * returns 1 if self is the left robot of the pair, 0 if right. Pure;
 * exposed so tests can check that both sides agree bit for bit. */
int vigil_patrol_divide(const struct vigil_patrol_view *self,
                        const struct vigil_patrol_view *peer, float *a,
                        float *b);

#ifdef __cplusplus
}
#endif

#endif
