/* SPDX-License-Identifier: BSD-3-Clause */
/* tools/baselines/poly_baseline.h - the reference planner of make bench-poly
 * (tools/baselines/poly_baseline.c). */
#ifndef POLY_BASELINE_H
#define POLY_BASELINE_H

#include "poly_cases.h"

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

#endif
