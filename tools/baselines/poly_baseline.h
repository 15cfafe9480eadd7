/* SPDX-License-Identifier: BSD-3-Clause */
/* tools/baselines/poly_baseline.h - the reference planner of make bench-poly
 * (tools/baselines/poly_baseline.c). */
#ifndef POLY_BASELINE_H
#define POLY_BASELINE_H

#include "poly_cases.h"
#include "poly_cover.h"

struct pb_result {
    double length, angle, c; /* metres, rad, metres                     */
    int turns, cells, swaths, points;
    const double *pts_x, *pts_y; /* the path, local frame (area[0] origin);
                                    valid until the next call            */
};

/* Plan case c; 0, -1 (nothing flyable), -2 (flyable space split) or -3 (a
 * fixed array of tools/baselines/poly_baseline.c full: swaths, route nodes or path
 * points; no truncated plan is returned). */
int poly_baseline(const struct poly_case *c, struct pb_result *res);

/* What the coverage completion added. */
struct pb_fill {
    int detours;         /* out-and-back detours inserted                  */
    double added_length; /* metres                                         */
    int added_turns;
    long band;           /* uncovered cells with no flyable point within
                            0.99 c: the clearance band, left               */
    long cut;            /* cells whose flyable point no route reaches     */
};

/* Complete the coverage of the plan poly_baseline(c, res) just returned
 * (docs/design/plan.md, "Baseline and scenarios"): every open cell of the
 * c / 4 grid (tools/bench/poly_cover.h) farther than c from the path that
 * has a flyable point near enough gets a detour to it. res is updated; 0,
 * or -3 when the cells or the path points do not fit. */
int poly_baseline_complete(const struct poly_case *c, struct pb_result *res, struct pb_fill *f);

/* Open cells of the c / 4 grid farther than cc from a path (local frame, n
 * points) although a flyable point lies near enough to cover them (the
 * completion's bound, the same test for any path); the others, the
 * clearance band, counted in *band; *open: the open cells. -1 when the
 * cells do not fit. */
long poly_baseline_beyond(const struct poly_case *c, double cc, const double *px,
                          const double *py, int n, long *band, long *open);

#endif
