/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/poly_cover.c - the coverage measure of make bench-poly: the
 * open area rasterised at c / 4 (cell centres), each cell farther than c
 * from a path counted as uncovered. bench_poly.c measures the core's path
 * and the baseline's with it, and the baseline's coverage completion
 * (tools/baselines/poly_baseline.c) finds the cells it completes with it.
 */
#include <math.h>
#include <stddef.h>
#include "poly_cover.h"

double pcov_dseg(double x, double y, double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double t = e2 > 0 ? ((x - ax) * ex + (y - ay) * ey) / e2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(ax + t * ex - x, ay + t * ey - y);
}

int pcov_inside(const struct vigil_pt *v, int n, double x, double y)
{
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        if ((v[j].y <= y) != (v[i].y <= y) &&
            v[j].x + (y - v[j].y) * ((double)v[i].x - v[j].x) / ((double)v[i].y - v[j].y) > x) {
            in = !in;
        }
    }
    return in;
}

long pcov_far(const struct poly_case *c, double cc, const double *px, const double *py,
              int n, double *gx, double *gy, long max, long *open)
{
    double ox = c->area[0].x, oy = c->area[0].y, lx = 1e30, hx = -1e30, ly = 1e30, hy = -1e30;
    for (int i = 0; i < c->n_area; i++) {
        lx = fmin(lx, c->area[i].x);
        hx = fmax(hx, c->area[i].x);
        ly = fmin(ly, c->area[i].y);
        hy = fmax(hy, c->area[i].y);
    }
    double h = cc / 4;
    long nopen = 0, far = 0;
    int hit = 0; /* the segment that covered the last cell: tried first */
    for (double y = ly + h / 2; y < hy; y += h) {
        for (double x = lx + h / 2; x < hx; x += h) {
            int f = pcov_inside(c->area, c->n_area, x, y);
            for (int k = 0, at = 0; f && k < c->n_obst; at += c->obst_n[k++]) {
                f = !pcov_inside(c->obst + at, c->obst_n[k], x, y);
            }
            if (!f) {
                continue;
            }
            nopen++;
            double qx = x - ox, qy = y - oy;
            if (hit + 1 < n && pcov_dseg(qx, qy, px[hit], py[hit], px[hit + 1], py[hit + 1]) <= cc) {
                continue;
            }
            int ok = 0;
            for (int i = 0; i + 1 < n && !ok; i++) {
                if (pcov_dseg(qx, qy, px[i], py[i], px[i + 1], py[i + 1]) <= cc) {
                    ok = 1;
                    hit = i;
                }
            }
            if (!ok) {
                if (far < max) {
                    gx[far] = qx;
                    gy[far] = qy;
                }
                far++;
            }
        }
    }
    *open = nopen;
    return far;
}

double pcov_uncovered(const struct poly_case *c, double cc, const double *px,
                      const double *py, int n)
{
    long open = 0, far = pcov_far(c, cc, px, py, n, NULL, NULL, 0, &open);
    return open ? (double)far / (double)open : 0;
}
