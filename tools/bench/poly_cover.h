/* SPDX-License-Identifier: BSD-3-Clause */
/* tools/bench/poly_cover.h - the coverage measure of make bench-poly, the
 * same for the core's path and the baseline's (tools/bench/poly_cover.c). */
#ifndef POLY_COVER_H
#define POLY_COVER_H

#include "poly_cases.h"

/* Cells of the grid of spacing h = cc / 4 over the area's bounding box
 * whose centre lies in the open area (inside the area, outside every
 * obstacle) and farther than cc from the path (px, py: n points in the
 * local frame, origin area[0]). The first max of them go to gx, gy (local
 * frame; either may be NULL with max 0). Returns how many there are; *open
 * is the number of open cells. */
long pcov_far(const struct poly_case *c, double cc, const double *px, const double *py,
              int n, double *gx, double *gy, long max, long *open);

/* Share of the open area farther than cc from the path: pcov_far / open. */
double pcov_uncovered(const struct poly_case *c, double cc, const double *px,
                      const double *py, int n);

/* Distance from (x, y) to the segment a b. */
double pcov_dseg(double x, double y, double ax, double ay, double bx, double by);

/* Whether (x, y) lies inside the polygon v[0 .. n-1] (even-odd rule). */
int pcov_inside(const struct vigil_pt *v, int n, double x, double y);

#endif
