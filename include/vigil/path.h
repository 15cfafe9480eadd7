/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/path.h - a polyline in the plane with its arc-length maps.
 *
 * The patrol mission runs on a path parametrised by arc length s in [0, L]
 * (Acevedo et al. 2013, eq. 4). A coverage path from the planner is closed
 * (its last vertex equals its first), but patrolling treats it as the
 * interval [0, L] whose two ends are where robots turn back (Algorithm 1).
 *
 * Storage is the struct itself (VIGIL_PATH_MAX_PTS vertices); the caller owns
 * it. Coordinates are metres in the mission frame.
 */
#ifndef VIGIL_PATH_H
#define VIGIL_PATH_H

#include <stdint.h>
#include "vigil/config.h"

#ifdef __cplusplus
extern "C" {
#endif

struct vigil_pt {
    float x; /* metres */
    float y; /* metres */
};

struct vigil_path {
    /* internal; read through the functions below */
    uint16_t n;                         /* vertices in use, >= 2 */
    float length;                       /* L, metres */
    struct vigil_pt pt[VIGIL_PATH_MAX_PTS];
    float cum[VIGIL_PATH_MAX_PTS];      /* cum[i] = arc length at pt[i] */
};

/* Build a path from n vertices (copied). Zero-length edges are dropped.
 * Returns 0, VIGIL_ERR_INVAL (NULL, n < 2, total length 0), VIGIL_ERR_LIMIT
 * (n > VIGIL_PATH_MAX_PTS) or VIGIL_ERR_NONFINITE. On error *p is untouched. */
VIGIL_CHECK int vigil_path_init(struct vigil_path *p, const struct vigil_pt *pts,
                                uint16_t n);

/* Append one vertex (used by the planner while it builds a path). Returns 0,
 * VIGIL_ERR_LIMIT when full, VIGIL_ERR_NONFINITE; a repeat of the last vertex
 * is accepted and ignored. */
VIGIL_CHECK int vigil_path_push(struct vigil_path *p, struct vigil_pt q);

/* Empty path (n = 0, length 0), ready for vigil_path_push. */
void vigil_path_clear(struct vigil_path *p);

/* Total length L in metres. */
float vigil_path_length(const struct vigil_path *p);

/* Point at arc length s; s is clamped to [0, L]. O(log n). */
struct vigil_pt vigil_path_at(const struct vigil_path *p, float s);

/* Arc length of the point of the path nearest to q. O(n). Where several
 * points are equally near, the smallest s wins. */
float vigil_path_locate(const struct vigil_path *p, struct vigil_pt q);

/* Like vigil_path_locate, but searches only s in [lo, hi] (clamped to
 * [0, L]); used to track a UAV along the path without jumping to a
 * neighbouring lane of a back-and-forth sweep. Ties: smallest s. */
float vigil_path_locate_near(const struct vigil_path *p, struct vigil_pt q,
                             float lo, float hi);

/* Arc length of the first vertex strictly beyond s (by more than 1 mm, or
 * 1e-6 L on long paths)
 * towards increasing s (dir > 0) or decreasing s (dir < 0); L or 0 past the
 * last one. A setpoint never placed beyond it keeps a UAV on the path
 * through corners instead of cutting them. O(log n). */
float vigil_path_vertex_after(const struct vigil_path *p, float s, int8_t dir);

/* Like vigil_path_locate_near, but among equally near points (an
 * out-and-back spur, where both legs lie on the same line) the one nearest
 * to arc length `pref` wins; with pref = the position predicted from the
 * last one, a UAV is tracked through the tip of a spur instead of being
 * pulled back to the outgoing leg. O(log n + edges in [lo, hi]). */
float vigil_path_track(const struct vigil_path *p, struct vigil_pt q, float lo,
                       float hi, float pref);

#ifdef __cplusplus
}
#endif

#endif
