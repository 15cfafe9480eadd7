/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/plan_geom.c - the geometry kernel of the coverage planner: segments,
 * points and polygons (declared in plan_int.h).
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "vigil/poly.h"
#include "plan_int.h"

/* ---- small geometry ------------------------------------------------------ */

float vigil_geom_dist(struct vigil_pt a, struct vigil_pt b)
{
    return sqrtf(sq(a.x - b.x) + sq(a.y - b.y));
}

/* The point of segment a-b nearest to p. */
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
    struct vigil_pt q = vigil_geom_closest(p, a, b);
    return sq(q.x - p.x) + sq(q.y - p.y);
}

/* Bounding box {min x, min y, max x, max y} of p[0..n), n >= 1. */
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

float vigil_geom_orient(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/* Squared distance between segments a-b and c-d (0 when they cross). */
float vigil_geom_seg_d2(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c,
                        struct vigil_pt d)
{
    float o1 = vigil_geom_orient(a, b, c), o2 = vigil_geom_orient(a, b, d);
    float o3 = vigil_geom_orient(c, d, a), o4 = vigil_geom_orient(c, d, b);
    if (((o1 > 0.0f && o2 < 0.0f) || (o1 < 0.0f && o2 > 0.0f)) &&
        ((o3 > 0.0f && o4 < 0.0f) || (o3 < 0.0f && o4 > 0.0f))) {
        return 0.0f;
    }
    float m = vigil_geom_pt_seg_d2(a, c, d), t = vigil_geom_pt_seg_d2(b, c, d);
    m = t < m ? t : m;
    t = vigil_geom_pt_seg_d2(c, a, b);
    m = t < m ? t : m;
    t = vigil_geom_pt_seg_d2(d, a, b);
    return t < m ? t : m;
}

/* Crossing-number test: is p inside polygon k (its vertices v[lo..hi))? */
bool vigil_geom_inside(const struct vigil_pt *v, uint16_t lo, uint16_t hi,
                       struct vigil_pt p)
{
    bool in = false;
    uint16_t j = (uint16_t)(hi - 1u);
    for (uint16_t i = lo; i < hi; j = i++) {
        struct vigil_pt a = v[j], b = v[i];
        if ((a.y <= p.y) != (b.y <= p.y)) {
            float x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (x > p.x) {
                in = !in;
            }
        }
    }
    return in;
}
