/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/patrol.h - distributed patrolling of a path by robots of different
 * speeds: the one-to-one segment division of Acevedo et al. 2013
 * (Algorithms 1 and 2) and a finite-time variant (VIGIL_DIV_FAST).
 *
 * One robot's state, driven with its position along the path (arc length
 * s, metres, [0, L]) and its neighbours' views from their beacons. Pure:
 * no clock, no radio, no storage outside struct vigil_patrol. Speeds in
 * m/s, directions +1 (towards L) or -1 (towards 0).
 *
 * Method, the paper's formulas reconstructed and the choices it leaves
 * open: docs/design/patrol.md.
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
