/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/baselines/poly_baseline.c - reference coverage planner for polygon layouts,
 * written apart from the core (firmware/plan/poly.c), in double precision, for
 * make bench-poly.
 *
 * It follows Fields2Cover's default pipeline (Mier et al., "Fields2Cover:
 * an open-source coverage path planning library for unmanned agricultural
 * vehicles", IEEE RA-L 2023; github.com/Fields2Cover/Fields2Cover):
 *   - the field is shrunk and the obstacles grown by the clearance (the
 *     constant headland), here exactly: a point is flyable when it lies in
 *     the area, outside every obstacle, and at least d from every edge;
 *   - brute-force swath generation: every whole degree 0..179 is tried and
 *     the angle with the fewest swaths kept (F2C's NSwath objective; ties:
 *     the shorter total swath length, then the smaller angle);
 *   - boustrophedon decomposition: swaths are grouped into cells at the
 *     split and merge events of the sweep (a swath continues a cell when it
 *     and the previous line's swath overlap only each other);
 *   - boustrophedon (snake) order: cells in the order of the sweep, each
 *     entered at the end of its first swath nearer to the vehicle, swaths
 *     flown back and forth;
 *   - transitions: a straight line where it is flyable, else the shortest
 *     route over the offset corners (visibility graph, Dijkstra); then back
 *     to the start, so the path is closed like the core's.
 * Lanes lie 2c(1 - overlap) apart or closer, evenly spread over the area's
 * height at that angle, as in the core. No coverage repair: F2C has none.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "poly_baseline.h"

#define PB_MAXV (PC_MAX_V * (PC_MAX_OBST + 1))
#define PB_MAXL 4096
#define PB_MAXN 256
#define PB_MAXP 8192

struct pb {
    double vx[PB_MAXV], vy[PB_MAXV], rx[PB_MAXV], ry[PB_MAXV];
    int first[PC_MAX_OBST + 2], np;
    double d, s, ca, sa;
    /* swaths of one angle */
    double l0[PB_MAXL], l1[PB_MAXL], ly[PB_MAXL];
    int nxt[PB_MAXL], prv[PB_MAXL], nl;
    int head[PB_MAXL], nc;
    double nx[PB_MAXN + 2], ny[PB_MAXN + 2];
    int nn;
    double px[PB_MAXP], py[PB_MAXP];
    int n;
    int over; /* swaths, nodes or points that did not fit: the plan fails */
};
static struct pb B;

static double ptseg(double px, double py, double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double t = e2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(ax + t * ex - px, ay + t * ey - py);
}

static double orient(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

static double segseg(double ax, double ay, double bx, double by, double cx, double cy,
                     double dx, double dy)
{
    double o1 = orient(ax, ay, bx, by, cx, cy), o2 = orient(ax, ay, bx, by, dx, dy);
    double o3 = orient(cx, cy, dx, dy, ax, ay), o4 = orient(cx, cy, dx, dy, bx, by);
    if (o1 * o2 < 0 && o3 * o4 < 0) {
        return 0;
    }
    double m = ptseg(ax, ay, cx, cy, dx, dy);
    m = fmin(m, ptseg(bx, by, cx, cy, dx, dy));
    m = fmin(m, ptseg(cx, cy, ax, ay, bx, by));
    return fmin(m, ptseg(dx, dy, ax, ay, bx, by));
}

static int inpoly(int p, double x, double y)
{
    int in = 0;
    for (int i = B.first[p], j = B.first[p + 1] - 1; i < B.first[p + 1]; j = i++) {
        if ((B.vy[j] <= y) != (B.vy[i] <= y) &&
            B.vx[j] + (y - B.vy[j]) * (B.vx[i] - B.vx[j]) / (B.vy[i] - B.vy[j]) > x) {
            in = !in;
        }
    }
    return in;
}

/* flyable segment (r: least distance to every edge) */
static int clear(double ax, double ay, double bx, double by, double r)
{
    for (int p = 0; p < B.np; p++) {
        for (int i = B.first[p], j = B.first[p + 1] - 1; i < B.first[p + 1]; j = i++) {
            if (segseg(ax, ay, bx, by, B.vx[j], B.vy[j], B.vx[i], B.vy[i]) < r) {
                return 0;
            }
        }
    }
    double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
    if (!inpoly(0, mx, my)) {
        return 0;
    }
    for (int p = 1; p < B.np; p++) {
        if (inpoly(p, mx, my)) {
            return 0;
        }
    }
    return 1;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
static int cmp2(const void *a, const void *b)
{
    return cmpd(a, b);
}

/* x with lo <= a x + b <= hi, as [x0, x1]; 0 when empty */
static int lin(double a, double b, double lo, double hi, double *x0, double *x1)
{
    if (a == 0) {
        *x0 = -INFINITY;
        *x1 = INFINITY;
        return b >= lo && b <= hi;
    }
    double p = (lo - b) / a, q = (hi - b) / a;
    *x0 = fmin(p, q);
    *x1 = fmax(p, q);
    return 1;
}

/* swaths of line y = Y (rotated frame) appended */
static void line(double Y)
{
    static double ia[PB_MAXV], blk[4 * PB_MAXV][2];
    int na = 0, nb = 0;
    for (int p = 0; p < B.np; p++) {
        double ix[PB_MAXV];
        int n = 0;
        for (int i = B.first[p], j = B.first[p + 1] - 1; i < B.first[p + 1]; j = i++) {
            if ((B.ry[j] <= Y) != (B.ry[i] <= Y)) {
                ix[n++] = B.rx[j] + (Y - B.ry[j]) * (B.rx[i] - B.rx[j]) / (B.ry[i] - B.ry[j]);
            }
        }
        qsort(ix, (size_t)n, sizeof ix[0], cmpd);
        for (int k = 0; k + 1 < n; k += 2) {
            if (p == 0) {
                ia[na++] = ix[k];
                ia[na++] = ix[k + 1];
            } else {
                blk[nb][0] = ix[k];
                blk[nb++][1] = ix[k + 1];
            }
        }
        /* the points of the line within d of each edge: two discs and a
         * band, each an interval of x */
        for (int i = B.first[p], j = B.first[p + 1] - 1; i < B.first[p + 1]; j = i++) {
            double ax = B.rx[j], ay = B.ry[j], bx = B.rx[i], by = B.ry[i];
            double lo = INFINITY, hi = -INFINITY, d = B.d;
            double ex = bx - ax, ey = by - ay, el = hypot(ex, ey);
            double cx[2] = {ax, bx}, cy[2] = {ay, by};
            for (int e = 0; e < 2; e++) {
                double h2 = d * d - (Y - cy[e]) * (Y - cy[e]);
                if (h2 > 0) {
                    lo = fmin(lo, cx[e] - sqrt(h2));
                    hi = fmax(hi, cx[e] + sqrt(h2));
                }
            }
            /* -d el <= ey x - ey ax - (Y - ay) ex <= d el and
             * 0 <= ex x - ex ax + (Y - ay) ey <= el^2 */
            double u0, u1, w0, w1;
            if (lin(ey, -ey * ax - (Y - ay) * ex, -d * el, d * el, &u0, &u1) &&
                lin(ex, -ex * ax + (Y - ay) * ey, 0, el * el, &w0, &w1) &&
                fmax(u0, w0) < fmin(u1, w1)) {
                lo = fmin(lo, fmax(u0, w0));
                hi = fmax(hi, fmin(u1, w1));
            }
            if (lo < hi) {
                blk[nb][0] = lo;
                blk[nb++][1] = hi;
            }
        }
    }
    qsort(blk, (size_t)nb, sizeof blk[0], cmp2);
    for (int k = 0; k + 1 < na; k += 2) {
        double cur = ia[k], end = ia[k + 1];
        for (int i = 0; i <= nb && cur < end; i++) {
            double b0 = i < nb ? blk[i][0] : end, b1 = i < nb ? blk[i][1] : end;
            if (b1 <= cur) {
                continue;
            }
            b0 = fmin(b0, end);
            if (b0 - cur > 1e-6 && B.nl >= PB_MAXL) {
                B.over++;
            } else if (b0 - cur > 1e-6) {
                B.l0[B.nl] = cur;
                B.l1[B.nl] = b0;
                B.ly[B.nl] = Y;
                B.nxt[B.nl] = B.prv[B.nl] = -1;
                B.nl++;
            }
            cur = fmax(cur, b1);
        }
    }
}

static void sweep(double ang)
{
    B.ca = cos(ang);
    B.sa = sin(ang);
    for (int i = 0; i < B.first[B.np]; i++) {
        B.rx[i] = B.vx[i] * B.ca + B.vy[i] * B.sa;
        B.ry[i] = -B.vx[i] * B.sa + B.vy[i] * B.ca;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int i = B.first[0]; i < B.first[1]; i++) {
        lo = fmin(lo, B.ry[i]);
        hi = fmax(hi, B.ry[i]);
    }
    int n = (int)ceil((hi - lo) / B.s);
    n = n < 1 ? 1 : n;
    B.nl = 0;
    B.nc = 0;
    int p0 = 0, p1 = 0;
    for (int k = 0; k < n; k++) {
        int c0 = B.nl;
        line(lo + (k + 0.5) * (hi - lo) / n);
        for (int b = c0; b < B.nl; b++) {
            int cnt = 0, at = -1;
            for (int a = p0; a < p1; a++) {
                if (B.l0[a] < B.l1[b] && B.l0[b] < B.l1[a]) {
                    cnt++;
                    at = a;
                }
            }
            if (cnt == 1 && B.nxt[at] < 0) {
                int cb = 0;
                for (int b2 = c0; b2 < B.nl; b2++) {
                    cb += B.l0[at] < B.l1[b2] && B.l0[b2] < B.l1[at];
                }
                if (cb == 1) {
                    B.nxt[at] = b;
                    B.prv[b] = at;
                    continue;
                }
            }
            B.head[B.nc++] = b;
        }
        p0 = c0;
        p1 = B.nl;
    }
}

static void unrot(double x, double y, double *ox, double *oy)
{
    *ox = x * B.ca - y * B.sa;
    *oy = x * B.sa + y * B.ca;
}

static void add(double x, double y)
{
    if (B.n > 0 && B.px[B.n - 1] == x && B.py[B.n - 1] == y) {
        return;
    }
    if (B.n < PB_MAXP) {
        B.px[B.n] = x;
        B.py[B.n++] = y;
    } else {
        B.over++;
    }
}

/* go from the last point to (x, y); 0 when no route exists */
static int go(double x, double y)
{
    double ax = B.px[B.n - 1], ay = B.py[B.n - 1], r = B.d * 0.999;
    if (clear(ax, ay, x, y, r)) {
        add(x, y);
        return 1;
    }
    int N = B.nn, s = N, t = N + 1;
    B.nx[s] = ax;
    B.ny[s] = ay;
    B.nx[t] = x;
    B.ny[t] = y;
    static double dist[PB_MAXN + 2];
    static int pv[PB_MAXN + 2], done[PB_MAXN + 2];
    for (int i = 0; i < N + 2; i++) {
        dist[i] = INFINITY;
        pv[i] = -1;
        done[i] = 0;
    }
    dist[s] = 0;
    for (;;) {
        int u = -1;
        for (int i = 0; i < N + 2; i++) {
            if (!done[i] && (u < 0 || dist[i] < dist[u])) {
                u = i;
            }
        }
        if (u < 0 || !isfinite(dist[u]) || u == t) {
            break;
        }
        done[u] = 1;
        for (int w = 0; w < N + 2; w++) {
            double dw = dist[u] + hypot(B.nx[w] - B.nx[u], B.ny[w] - B.ny[u]);
            if (!done[w] && dw < dist[w] && clear(B.nx[u], B.ny[u], B.nx[w], B.ny[w], r)) {
                dist[w] = dw;
                pv[w] = u;
            }
        }
    }
    if (!isfinite(dist[t])) {
        return 0;
    }
    int st[PB_MAXN + 2], k = 0;
    for (int i = pv[t]; i != s && i >= 0; i = pv[i]) {
        st[k++] = i;
    }
    while (k > 0) {
        k--;
        add(B.nx[st[k]], B.ny[st[k]]);
    }
    add(x, y);
    return 1;
}

int poly_baseline(const struct poly_case *c, struct pb_result *res)
{
    memset(res, 0, sizeof *res);
    B.over = 0;
    double ox = c->area[0].x, oy = c->area[0].y;
    B.np = 0;
    B.first[0] = 0;
    int at = 0;
    for (int p = 0; p <= c->n_obst; p++) {
        int n = p == 0 ? c->n_area : c->obst_n[p - 1];
        const struct vigil_pt *v = p == 0 ? c->area : c->obst + at;
        if (p > 0) {
            at += n;
        }
        for (int i = 0; i < n; i++) {
            B.vx[B.first[p] + i] = (double)v[i].x - ox;
            B.vy[B.first[p] + i] = (double)v[i].y - oy;
        }
        B.first[p + 1] = B.first[p] + n;
        B.np++;
    }
    double ext = 0;
    for (int i = 0; i < c->n_area; i++) {
        ext = fmax(ext, fmax(fabs(B.vx[i]), fabs(B.vy[i])));
    }
    double cc = (double)c->z * tan((double)c->theta);
    B.d = c->clearance + 8e-5 * ext;
    B.s = 2.0 * cc * (1.0 - c->overlap);
    /* offset corners: each vertex pushed 1.5 x 8e-5 ext beyond d along the
     * outward bisector (both orientations handled by trying both sides) */
    B.nn = 0;
    for (int p = 0; p < B.np; p++) {
        int lo = B.first[p], n = B.first[p + 1] - lo;
        for (int i = 0; i < n; i++) {
            int a = lo + (i + n - 1) % n, v = lo + i, b = lo + (i + 1) % n;
            double e1x = B.vx[v] - B.vx[a], e1y = B.vy[v] - B.vy[a];
            double e2x = B.vx[b] - B.vx[v], e2y = B.vy[b] - B.vy[v];
            double l1 = hypot(e1x, e1y), l2 = hypot(e2x, e2y);
            double n1x = e1y / l1, n1y = -e1x / l1, n2x = e2y / l2, n2y = -e2x / l2;
            double k = 1 + n1x * n2x + n1y * n2y;
            k = k < 0.125 ? 0.125 : k;
            double dd = B.d + 4e-5 * ext;
            for (int sg = -1; sg <= 1; sg += 2) {
                double x = B.vx[v] + sg * dd * (n1x + n2x) / k, y = B.vy[v] + sg * dd * (n1y + n2y) / k;
                if (clear(x, y, x, y, B.d * 0.999)) {
                    if (B.nn < PB_MAXN) {
                        B.nx[B.nn] = x;
                        B.ny[B.nn++] = y;
                    } else {
                        B.over++;
                    }
                }
            }
        }
    }
    /* brute force over whole degrees: the fewest swaths */
    int best = -1, bestn = 0;
    double bestlen = 0;
    for (int deg = 0; deg < 180; deg++) {
        sweep(deg * M_PI / 180.0);
        double len = 0;
        for (int i = 0; i < B.nl; i++) {
            len += B.l1[i] - B.l0[i];
        }
        if (B.nl > 0 && (best < 0 || B.nl < bestn || (B.nl == bestn && len < bestlen - 1e-9))) {
            best = deg;
            bestn = B.nl;
            bestlen = len;
        }
    }
    if (best < 0) {
        return -1;
    }
    sweep(best * M_PI / 180.0);
    B.n = 0;
    for (int ci = 0; ci < B.nc; ci++) {
        int i = B.head[ci];
        double x0, y0, x1, y1;
        unrot(B.l0[i], B.ly[i], &x0, &y0);
        unrot(B.l1[i], B.ly[i], &x1, &y1);
        int side = 0; /* 0: enter at l0 */
        if (B.n > 0) {
            double px = B.px[B.n - 1], py = B.py[B.n - 1];
            side = hypot(x1 - px, y1 - py) < hypot(x0 - px, y0 - py);
        }
        for (; i >= 0; i = B.nxt[i]) {
            unrot(side ? B.l1[i] : B.l0[i], B.ly[i], &x0, &y0);
            unrot(side ? B.l0[i] : B.l1[i], B.ly[i], &x1, &y1);
            if (B.n == 0) {
                add(x0, y0);
            } else if (!go(x0, y0)) {
                return -2; /* flyable space split */
            }
            add(x1, y1);
            side = !side;
        }
    }
    if (!go(B.px[0], B.py[0])) {
        return -2;
    }
    if (B.n < 3) {
        add(B.px[0], B.py[0]);
    }
    if (B.over > 0) {
        return -3; /* a swath, node or point did not fit (PB_MAXL, PB_MAXN, PB_MAXP) */
    }
    double L = 0;
    int turns = 0;
    for (int i = 0; i + 1 < B.n; i++) {
        L += hypot(B.px[i + 1] - B.px[i], B.py[i + 1] - B.py[i]);
        int a = i == 0 ? B.n - 2 : i - 1;
        double ex = B.px[i] - B.px[a], ey = B.py[i] - B.py[a];
        double fx = B.px[i + 1] - B.px[i], fy = B.py[i + 1] - B.py[i];
        double cr = ex * fy - ey * fx, dt = ex * fx + ey * fy;
        turns += dt <= 0 || fabs(cr) > 0.01 * dt;
    }
    res->length = L;
    res->turns = turns;
    res->cells = B.nc;
    res->swaths = B.nl;
    res->angle = best * M_PI / 180.0;
    res->c = cc;
    res->points = B.n;
    res->pts_x = B.px;
    res->pts_y = B.py;
    return 0;
}
