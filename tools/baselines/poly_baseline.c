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
 *
 * poly_baseline_complete() adds a coverage completion of its own, for
 * comparing at equal coverage (docs/design/plan.md, "Baseline and
 * scenarios"): the open cells of the benchmark's c / 4 grid
 * (tools/bench/poly_cover.c) farther than c from the path each get a
 * flyable target, the nearest point on a c / 8 lattice around the cell at
 * least d from every edge (none within 0.99 c: the cell lies in the
 * clearance band and is left); the farthest cell still uncovered gets an
 * out-and-back detour to its target from the path point where that costs
 * least time, until every cell is covered or left.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "poly_baseline.h"
#include "poly_cover.h"

#define PB_MAXV (PC_MAX_V * (PC_MAX_OBST + 1))
#define PB_MAXL 4096
#define PB_MAXN 256
#define PB_MAXP 8192

struct pb {
    double vx[PB_MAXV], vy[PB_MAXV], rx[PB_MAXV], ry[PB_MAXV];
    int first[PC_MAX_OBST + 2], np;
    double d, s, c, ca, sa; /* margin, lane spacing, sensor radius, sweep angle */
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

/* The shortest flyable route from a to b: straight when flyable, else over
 * the offset corners (Dijkstra); the corners passed, in order, to st[0 ..
 * *k - 1]. 0 when no route exists. */
static int route(double ax, double ay, double x, double y, int *st, int *k)
{
    double r = B.d * 0.999;
    *k = 0;
    if (clear(ax, ay, x, y, r)) {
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
    int n = 0;
    for (int i = pv[t]; i != s && i >= 0; i = pv[i]) {
        st[n++] = i;
    }
    for (int i = 0; i < n / 2; i++) { /* from a to b */
        int tmp = st[i];
        st[i] = st[n - 1 - i];
        st[n - 1 - i] = tmp;
    }
    *k = n;
    return 1;
}

/* go from the last point to (x, y); 0 when no route exists */
static int go(double x, double y)
{
    static int st[PB_MAXN + 2];
    int k;
    if (!route(B.px[B.n - 1], B.py[B.n - 1], x, y, st, &k)) {
        return 0;
    }
    for (int i = 0; i < k; i++) {
        add(B.nx[st[i]], B.ny[st[i]]);
    }
    add(x, y);
    return 1;
}

/* The geometry of case c in the local frame (area[0] origin), the flyable
 * margin d, the lane spacing s and the offset corners the routes use. */
static void load(const struct poly_case *c)
{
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
    B.c = cc;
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
}

/* 1 when the heading e -> f is a turn: it reverses or changes by more than
 * 0.01 rad */
static int turn(double ex, double ey, double fx, double fy)
{
    double cr = ex * fy - ey * fx, dt = ex * fx + ey * fy;
    return dt <= 0 || fabs(cr) > 0.01 * dt;
}

/* Length, turns and points of the closed path B.px, B.py into res. */
static void measure(struct pb_result *res)
{
    double L = 0;
    int turns = 0;
    for (int i = 0; i + 1 < B.n; i++) {
        L += hypot(B.px[i + 1] - B.px[i], B.py[i + 1] - B.py[i]);
        int a = i == 0 ? B.n - 2 : i - 1;
        turns += turn(B.px[i] - B.px[a], B.py[i] - B.py[a], B.px[i + 1] - B.px[i],
                      B.py[i + 1] - B.py[i]);
    }
    res->length = L;
    res->turns = turns;
    res->points = B.n;
    res->pts_x = B.px;
    res->pts_y = B.py;
}

int poly_baseline(const struct poly_case *c, struct pb_result *res)
{
    memset(res, 0, sizeof *res);
    B.over = 0;
    load(c);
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
    res->cells = B.nc;
    res->swaths = B.nl;
    res->angle = best * M_PI / 180.0;
    res->c = B.c;
    measure(res);
    return 0;
}

/* ---- coverage completion ------------------------------------------------ */

#define PB_MAXG 65536 /* uncovered cells the completion takes */

static struct {
    double gx[PB_MAXG], gy[PB_MAXG], tx[PB_MAXG], ty[PB_MAXG], dist[PB_MAXG];
    int state[PB_MAXG]; /* 0 open, 1 covered, 2 band, 3 cut off */
} F;

/* The flyable point nearest to (gx, gy) on the lattice of spacing c / 8
 * around it, at most sqrt(63) / 8 c (0.992 c) away; 0 when none is. */
static int target(double gx, double gy, double *tx, double *ty)
{
    static int off[289][2], noff;
    if (noff == 0) { /* the lattice offsets, nearest first */
        for (int r2 = 0; r2 <= 63; r2++) {
            for (int i = -8; i <= 8; i++) {
                for (int j = -8; j <= 8; j++) {
                    if (i * i + j * j == r2) {
                        off[noff][0] = i;
                        off[noff++][1] = j;
                    }
                }
            }
        }
    }
    double e = B.c / 8;
    for (int k = 0; k < noff; k++) {
        double x = gx + e * off[k][0], y = gy + e * off[k][1];
        if (clear(x, y, x, y, B.d)) {
            *tx = x;
            *ty = y;
            return 1;
        }
    }
    return 0;
}

/* Out and back to (tx, ty) from the point of the path where that adds the
 * least time (2 |qt| / v + k x the turns it adds) among the vertices and the
 * nearest point of each edge that see (tx, ty) in a straight flyable line;
 * when none does, from the nearest point of the path, routed as every
 * transition is. *first, *end: the path's indices from the vertex before
 * the detour to the one after it. 1, 0 when no route reaches (tx, ty), -1
 * when the points do not fit (PB_MAXP). */
static int detour(double tx, double ty, int *first, int *end)
{
    int bi = 0;
    double bd = INFINITY, qx = B.px[0], qy = B.py[0];
    double bc = INFINITY, r = B.d * 0.999, v = PC_SPEED, k_s = PC_TURN_S;
    int ci = -1;
    double cqx = 0, cqy = 0;
    for (int i = 0; i + 1 < B.n; i++) {
        double ax = B.px[i], ay = B.py[i], ex = B.px[i + 1] - ax, ey = B.py[i + 1] - ay;
        double e2 = ex * ex + ey * ey;
        double t = e2 > 0 ? ((tx - ax) * ex + (ty - ay) * ey) / e2 : 0;
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        double x = ax + t * ex, y = ay + t * ey, dd = hypot(tx - x, ty - y);
        if (dd < bd) {
            bd = dd;
            bi = i;
            qx = x;
            qy = y;
        }
        if (t > 0 && t < 1) { /* the edge's nearest point: two turns and the tip */
            double cost = 2 * dd / v + k_s * (turn(ex, ey, tx - x, ty - y) + 1 +
                                              turn(x - tx, y - ty, ex, ey));
            if (cost < bc && clear(x, y, tx, ty, r)) {
                bc = cost;
                ci = i;
                cqx = x;
                cqy = y;
            }
        }
        if (i > 0) { /* vertex i: the turns it gains, the tip */
            double wx = B.px[i - 1], wy = B.py[i - 1];
            double px0 = ax - wx, py0 = ay - wy, dv = hypot(tx - ax, ty - ay);
            int add = turn(px0, py0, tx - ax, ty - ay) + 1 + turn(ax - tx, ay - ty, ex, ey) -
                      turn(px0, py0, ex, ey);
            double cost = 2 * dv / v + k_s * add;
            if (cost < bc && clear(ax, ay, tx, ty, r)) {
                bc = cost;
                ci = i;
                cqx = ax;
                cqy = ay;
            }
        }
    }
    if (ci >= 0) {
        bi = ci;
        qx = cqx;
        qy = cqy;
    }
    static int st[PB_MAXN + 2];
    static double sx[2 * PB_MAXN + 8], sy[2 * PB_MAXN + 8];
    int k, m = 0;
    if (!route(qx, qy, tx, ty, st, &k)) {
        return 0;
    }
    /* q, the corners, t, the corners back, q; without repeating the
     * vertices on either side */
    if (qx != B.px[bi] || qy != B.py[bi]) {
        sx[m] = qx;
        sy[m++] = qy;
    }
    for (int i = 0; i < k; i++) {
        sx[m] = B.nx[st[i]];
        sy[m++] = B.ny[st[i]];
    }
    sx[m] = tx;
    sy[m++] = ty;
    for (int i = k - 1; i >= 0; i--) {
        sx[m] = B.nx[st[i]];
        sy[m++] = B.ny[st[i]];
    }
    if (qx != B.px[bi + 1] || qy != B.py[bi + 1]) {
        sx[m] = qx;
        sy[m++] = qy;
    }
    if (B.n + m > PB_MAXP) {
        return -1;
    }
    memmove(B.px + bi + 1 + m, B.px + bi + 1, (size_t)(B.n - bi - 1) * sizeof B.px[0]);
    memmove(B.py + bi + 1 + m, B.py + bi + 1, (size_t)(B.n - bi - 1) * sizeof B.py[0]);
    memcpy(B.px + bi + 1, sx, (size_t)m * sizeof sx[0]);
    memcpy(B.py + bi + 1, sy, (size_t)m * sizeof sy[0]);
    B.n += m;
    *first = bi;
    *end = bi + m + 1;
    return 1;
}

static double pathdist(double x, double y, int from, int to)
{
    double m = INFINITY;
    for (int i = from; i < to && i + 1 < B.n; i++) {
        m = fmin(m, pcov_dseg(x, y, B.px[i], B.py[i], B.px[i + 1], B.py[i + 1]));
    }
    return m;
}

int poly_baseline_complete(const struct poly_case *c, struct pb_result *res, struct pb_fill *f)
{
    memset(f, 0, sizeof *f);
    load(c);
    long open = 0;
    long nf = pcov_far(c, B.c, B.px, B.py, B.n, F.gx, F.gy, PB_MAXG, &open);
    if (nf > PB_MAXG) {
        return -3;
    }
    double L0 = res->length;
    int turns0 = res->turns;
    for (long i = 0; i < nf; i++) {
        F.state[i] = target(F.gx[i], F.gy[i], &F.tx[i], &F.ty[i]) ? 0 : 2;
        F.dist[i] = pathdist(F.gx[i], F.gy[i], 0, B.n);
        f->band += F.state[i] == 2;
    }
    for (long it = 0; it < nf; it++) { /* each pass settles one cell at least */
        long g = -1;
        for (long i = 0; i < nf; i++) {
            if (F.state[i] == 0 && (g < 0 || F.dist[i] > F.dist[g])) {
                g = i;
            }
        }
        if (g < 0) {
            break;
        }
        int a, b, rc = detour(F.tx[g], F.ty[g], &a, &b);
        if (rc < 0) {
            return -3;
        }
        if (rc == 0) {
            F.state[g] = 3;
            f->cut++;
            continue;
        }
        f->detours++;
        for (long i = 0; i < nf; i++) {
            if (F.state[i] == 0) {
                F.dist[i] = fmin(F.dist[i], pathdist(F.gx[i], F.gy[i], a, b));
                F.state[i] = F.dist[i] <= B.c ? 1 : 0;
            }
        }
    }
    measure(res);
    f->added_length = res->length - L0;
    f->added_turns = res->turns - turns0;
    return 0;
}

long poly_baseline_beyond(const struct poly_case *c, double cc, const double *px,
                          const double *py, int n, long *band, long *open)
{
    load(c);
    long nf = pcov_far(c, cc, px, py, n, F.gx, F.gy, PB_MAXG, open), beyond = 0;
    if (nf > PB_MAXG) {
        return -1;
    }
    *band = 0;
    for (long i = 0; i < nf; i++) {
        double tx, ty;
        if (target(F.gx[i], F.gy[i], &tx, &ty)) {
            beyond++;
        } else {
            (*band)++;
        }
    }
    return beyond;
}
