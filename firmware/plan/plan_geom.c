/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/plan_geom.c - the geometry kernel of the coverage planners
 * (declared in plan_int.h): points and segments, boxes, polygons, and a
 * lane line clipped against polygon edges. Every geometric primitive either
 * planner uses is defined here once; tools/scripts/check-plan-geom.sh
 * checks that no other planner object defines one.
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "plan_int.h"

/* ---- points and segments -------------------------------------------------- */

float vigil_geom_dist2(struct vigil_pt a, struct vigil_pt b)
{
    return sq(a.x - b.x) + sq(a.y - b.y);
}

float vigil_geom_dist(struct vigil_pt a, struct vigil_pt b)
{
    return sqrtf(vigil_geom_dist2(a, b));
}

float vigil_geom_orient(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

struct vigil_pt vigil_geom_closest(struct vigil_pt p, struct vigil_pt a, struct vigil_pt b)
{
    float ex = b.x - a.x, ey = b.y - a.y, e2 = ex * ex + ey * ey;
    float t = e2 > 0.0f ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / e2 : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    struct vigil_pt q = {a.x + t * ex, a.y + t * ey};
    return q;
}

float vigil_geom_pt_seg_d2(struct vigil_pt p, struct vigil_pt a, struct vigil_pt b)
{
    return vigil_geom_dist2(vigil_geom_closest(p, a, b), p);
}

bool vigil_geom_cross(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c, struct vigil_pt d,
                      float *t)
{
    float o1 = vigil_geom_orient(a, b, c), o2 = vigil_geom_orient(a, b, d);
    float o3 = vigil_geom_orient(c, d, a), o4 = vigil_geom_orient(c, d, b);
    if (((o1 > 0.0f && o2 < 0.0f) || (o1 < 0.0f && o2 > 0.0f)) &&
        ((o3 > 0.0f && o4 < 0.0f) || (o3 < 0.0f && o4 > 0.0f))) {
        if (t != NULL) {
            *t = o3 / (o3 - o4);
        }
        return true;
    }
    return false;
}

float vigil_geom_seg_d2(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c,
                        struct vigil_pt d)
{
    if (vigil_geom_cross(a, b, c, d, NULL)) {
        return 0.0f;
    }
    float m = vigil_geom_pt_seg_d2(a, c, d), t = vigil_geom_pt_seg_d2(b, c, d);
    m = t < m ? t : m;
    t = vigil_geom_pt_seg_d2(c, a, b);
    m = t < m ? t : m;
    t = vigil_geom_pt_seg_d2(d, a, b);
    return t < m ? t : m;
}

float vigil_geom_seg_near(struct vigil_pt a0, struct vigil_pt a1, struct vigil_pt b0,
                          struct vigil_pt b1, struct vigil_pt *p, struct vigil_pt *q)
{
    float t;
    if (vigil_geom_cross(a0, a1, b0, b1, &t)) {
        *p = pt(a0.x + t * (a1.x - a0.x), a0.y + t * (a1.y - a0.y));
        *q = *p;
        return 0.0f;
    }
    /* each end against the other segment, in this order (ties: the first) */
    struct vigil_pt cp[4], cq[4];
    cp[0] = a0;
    cq[0] = vigil_geom_closest(a0, b0, b1);
    cp[1] = a1;
    cq[1] = vigil_geom_closest(a1, b0, b1);
    cq[2] = b0;
    cp[2] = vigil_geom_closest(b0, a0, a1);
    cq[3] = b1;
    cp[3] = vigil_geom_closest(b1, a0, a1);
    float best = INFINITY;
    for (unsigned k = 0; k < 4u; k++) {
        float d = vigil_geom_dist(cp[k], cq[k]);
        if (d < best) {
            best = d;
            *p = cp[k];
            *q = cq[k];
        }
    }
    return best;
}

float vigil_geom_nearest(const struct vigil_pt *t, const uint16_t *idx, uint16_t n,
                         struct vigil_pt g, float stop, float best, uint16_t *hit)
{
    for (uint16_t k = 0; k < n && best > stop; k++) {
        uint16_t i = idx != NULL ? idx[k] : k;
        float d2 = vigil_geom_pt_seg_d2(g, t[i], t[i + 1u]);
        if (d2 < best) {
            best = d2;
            *hit = i;
        }
    }
    return best;
}

/* ---- boxes ---------------------------------------------------------------- */

/* The bounding box of segment a-b. */
static struct vigil_rect seg_box(struct vigil_pt a, struct vigil_pt b)
{
    return rect(mn(a.x, b.x), mn(a.y, b.y), mx(a.x, b.x), mx(a.y, b.y));
}

float vigil_geom_box_gap2(const struct vigil_rect *a, const struct vigil_rect *b)
{
    float dx = mx(0.0f, mx(a->x0 - b->x1, b->x0 - a->x1));
    float dy = mx(0.0f, mx(a->y0 - b->y1, b->y0 - a->y1));
    return dx * dx + dy * dy;
}

float vigil_geom_seg_gap2(struct vigil_pt a0, struct vigil_pt a1, struct vigil_pt b0,
                          struct vigil_pt b1)
{
    struct vigil_rect a = seg_box(a0, a1), b = seg_box(b0, b1);
    return vigil_geom_box_gap2(&b, &a);
}

bool vigil_geom_in_box(const struct vigil_rect *r, float tol, struct vigil_pt p)
{
    return p.x >= r->x0 - tol && p.x <= r->x1 + tol && p.y >= r->y0 - tol &&
           p.y <= r->y1 + tol;
}

bool vigil_geom_seg_box(const struct vigil_rect *r, float tol, struct vigil_pt a,
                        struct vigil_pt b)
{
    float lo[2], hi[2], p[2], d[2];
    lo[0] = r->x0 + tol;
    lo[1] = r->y0 + tol;
    hi[0] = r->x1 - tol;
    hi[1] = r->y1 - tol;
    if (!(lo[0] < hi[0]) || !(lo[1] < hi[1]) || mx(a.x, b.x) <= lo[0] ||
        mn(a.x, b.x) >= hi[0] || mx(a.y, b.y) <= lo[1] || mn(a.y, b.y) >= hi[1]) {
        return false;
    }
    p[0] = a.x;
    p[1] = a.y;
    d[0] = b.x - a.x;
    d[1] = b.y - a.y;
    float t0 = 0.0f, t1 = 1.0f;
    for (unsigned k = 0; k < 2u; k++) { /* Liang-Barsky, one slab per axis */
        if (d[k] == 0.0f) {
            if (p[k] <= lo[k] || p[k] >= hi[k]) {
                return false;
            }
        } else {
            float ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
            if (ta > tb) {
                float sw = ta;
                ta = tb;
                tb = sw;
            }
            t0 = mx(t0, ta);
            t1 = mn(t1, tb);
        }
    }
    if (d[0] == 0.0f && d[1] == 0.0f) {
        return true;
    }
    return t0 < t1;
}

/* ---- polygons --------------------------------------------------------------- */

void vigil_geom_bbox(const struct vigil_pt *p, uint16_t n, float *b)
{
    b[0] = b[2] = p[0].x;
    b[1] = b[3] = p[0].y;
    for (uint16_t i = 1; i < n; i++) {
        b[0] = p[i].x < b[0] ? p[i].x : b[0];
        b[1] = p[i].y < b[1] ? p[i].y : b[1];
        b[2] = p[i].x > b[2] ? p[i].x : b[2];
        b[3] = p[i].y > b[3] ? p[i].y : b[3];
    }
}

float vigil_geom_area2(const struct vigil_pt *q, uint16_t n, struct vigil_pt o, float *per)
{
    float a2 = 0.0f, l = 0.0f;
    for (uint16_t i = 0; i < n; i++) {
        struct vigil_pt a = q[i], b = q[(i + 1u) % n];
        a.x -= o.x;
        a.y -= o.y;
        b.x -= o.x;
        b.y -= o.y;
        a2 += a.x * b.y - b.x * a.y;
        l += vigil_geom_dist(a, b);
    }
    if (per != NULL) {
        *per = l;
    }
    return a2;
}

/* x where edge a-b meets the line y = Y; the caller checks that it does. */
static float line_x(struct vigil_pt a, struct vigil_pt b, float Y)
{
    return a.x + (Y - a.y) * (b.x - a.x) / (b.y - a.y);
}

bool vigil_geom_inside(const struct vigil_pt *v, uint16_t lo, uint16_t hi, struct vigil_pt p)
{
    bool in = false;
    uint16_t j = (uint16_t)(hi - 1u);
    for (uint16_t i = lo; i < hi; j = i++) {
        struct vigil_pt a = v[j], b = v[i];
        if ((a.y <= p.y) != (b.y <= p.y) && line_x(a, b, p.y) > p.x) {
            in = !in;
        }
    }
    return in;
}

/* ---- a lane line against polygon edges ------------------------------------- */

void vigil_geom_sort(float *x, uint16_t n)
{
    for (uint16_t i = 1; i < n; i++) { /* insertion sort: n is small */
        float t = x[i];
        uint16_t j = i;
        for (; j > 0 && x[j - 1u] > t; j--) {
            x[j] = x[j - 1u];
        }
        x[j] = t;
    }
}

uint16_t vigil_geom_crossings(const struct vigil_pt *v, uint16_t lo, uint16_t hi, float Y,
                              float *ix)
{
    uint16_t n = 0;
    uint16_t j = (uint16_t)(hi - 1u);
    for (uint16_t i = lo; i < hi; j = i++) {
        struct vigil_pt a = v[j], b = v[i];
        if ((a.y <= Y) != (b.y <= Y)) {
            ix[n++] = line_x(a, b, Y);
        }
    }
    vigil_geom_sort(ix, n);
    return n;
}

bool vigil_geom_capsule(struct vigil_pt a, struct vigil_pt b, float Y, float d, float *lo,
                        float *hi)
{
    float l = INFINITY, h = -INFINITY, d2 = d * d;
    for (int e = 0; e < 2; e++) {
        struct vigil_pt c = e == 0 ? a : b;
        float dy = Y - c.y;
        if (dy * dy < d2) {
            float w = sqrtf(d2 - dy * dy);
            l = c.x - w < l ? c.x - w : l;
            h = c.x + w > h ? c.x + w : h;
        }
    }
    float ex = b.x - a.x, ey = b.y - a.y, le = sqrtf(ex * ex + ey * ey), ay = Y - a.y;
    float bl, bh; /* the band |cross| <= d le, then 0 <= t <= 1 */
    if (ey == 0.0f) {
        if (fabsf(ay) > d) {
            goto done;
        }
        bl = a.x < b.x ? a.x : b.x;
        bh = a.x < b.x ? b.x : a.x;
    } else {
        float u = a.x + (ex * ay - d * le) / ey, w = a.x + (ex * ay + d * le) / ey;
        bl = u < w ? u : w;
        bh = u < w ? w : u;
        if (ex == 0.0f) {
            float t = ay * ey / (le * le);
            if (t < 0.0f || t > 1.0f) {
                goto done;
            }
        } else {
            float u2 = a.x + (-ay * ey) / ex, w2 = a.x + (le * le - ay * ey) / ex;
            float tl = u2 < w2 ? u2 : w2, th = u2 < w2 ? w2 : u2;
            bl = tl > bl ? tl : bl;
            bh = th < bh ? th : bh;
        }
    }
    if (bl < bh) {
        l = bl < l ? bl : l;
        h = bh > h ? bh : h;
    }
done:
    *lo = l;
    *hi = h;
    return l < h;
}
