/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner, part 1 of 5: the free-space predicate (see
 * vigil/plan.h, "Free space and tolerances", and firmware/plan/plan_int.h).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

/* Obstacle o as the planner sees it: clipped to the area, and ignored
 * (false) when thinner than 2 tol, so it has no interior to avoid. */
bool vigil_pl_clip_one(const struct vigil_rect *area, const struct vigil_rect *o,
                     float tol, struct vigil_rect *r)
{
    r->x0 = mx(o->x0, area->x0);
    r->y0 = mx(o->y0, area->y0);
    r->x1 = mn(o->x1, area->x1);
    r->y1 = mn(o->y1, area->y1);
    return r->x1 - r->x0 > 2.0f * tol && r->y1 - r->y0 > 2.0f * tol;
}

/* Extent of side `up` (+1 above/right of the line, -1 below/left) of an
 * axis-parallel line that obstacle i (or, for i == n, the outside of the
 * area) blocks next to the line; false if it blocks nothing there. */
static bool side_cover(const struct vigil_rect *area, const struct vigil_rect *ob,
                       uint32_t n, uint32_t i, bool horiz, int up, float line,
                       float tol, float *lo, float *hi)
{
    if (i == n) {
        float edge = up > 0 ? (horiz ? area->y1 : area->x1) : (horiz ? area->y0 : area->x0);
        return up > 0 ? line >= edge - tol : line <= edge + tol;
    }
    struct vigil_rect cr;
    const struct vigil_rect *o = &cr;
    if (!vigil_pl_clip_one(area, &ob[i], tol, &cr)) {
        return false;
    }
    float o0 = horiz ? o->y0 : o->x0, o1 = horiz ? o->y1 : o->x1;
    bool covers = up > 0 ? (o0 <= line + tol && o1 > line + tol)
                         : (o1 >= line - tol && o0 < line - tol);
    *lo = mx(*lo, horiz ? o->x0 : o->y0);
    *hi = mn(*hi, horiz ? o->x1 : o->y1);
    return covers && *hi - *lo > tol;
}

/* Is the stretch [lo, hi] of the axis-parallel line `line` (y = line when
 * horiz, else x = line) blocked on both sides over more than tol: a seam
 * where two obstacles meet, or a wall flush with the area's edge? */
static bool seam_at(const struct vigil_rect *area, const struct vigil_rect *ob,
                    uint32_t n, float tol, bool horiz, float line, float lo, float hi)
{
    for (uint32_t i = 0; i <= n; i++) {
        float ulo = lo, uhi = hi;
        if (!side_cover(area, ob, n, i, horiz, 1, line, tol, &ulo, &uhi)) {
            continue;
        }
        for (uint32_t j = 0; j <= n; j++) {
            float dlo = ulo, dhi = uhi;
            if (side_cover(area, ob, n, j, horiz, -1, line, tol, &dlo, &dhi)) {
                return true;
            }
        }
    }
    return false;
}

/* Does the part of a-b within tol of the line run along a seam? */
static bool seam_near(const struct vigil_rect *area, const struct vigil_rect *ob,
                      uint32_t n, float tol, bool horiz, float line,
                      struct vigil_pt a, struct vigil_pt b)
{
    float c0 = horiz ? a.y : a.x, c1 = horiz ? b.y : b.x;
    float e0 = horiz ? a.x : a.y, e1 = horiz ? b.x : b.y;
    float t0 = 0.0f, t1 = 1.0f;
    if (c1 != c0) {
        float ta = (line - tol - c0) / (c1 - c0), tb = (line + tol - c0) / (c1 - c0);
        t0 = mx(0.0f, mn(ta, tb));
        t1 = mn(1.0f, mx(ta, tb));
    } else if (fabsf(c0 - line) > tol) {
        return false;
    }
    float lo = e0 + t0 * (e1 - e0), hi = e0 + t1 * (e1 - e0);
    if (lo > hi) {
        float sw = lo;
        lo = hi;
        hi = sw;
    }
    return t0 < t1 && hi - lo > tol && seam_at(area, ob, n, tol, horiz, line, lo, hi);
}

/* A segment that runs along a seam (two obstacles meeting, or a wall flush
 * with the area's edge) is not free, although it may stay within tol of
 * each single obstacle: it would pass through the inside of their union.
 * Candidate lines are the obstacles' faces and the area's edges. */
static bool on_seam(const struct vigil_rect *area, const struct vigil_rect *ob,
                    uint32_t n, float tol, struct vigil_pt a, struct vigil_pt b)
{
    for (unsigned axis = 0; axis < 2u; axis++) {
        bool horiz = axis == 0u;
        for (uint32_t i = 0; i <= n; i++) {
            struct vigil_rect r = *area;
            if (i < n && !vigil_pl_clip_one(area, &ob[i], tol, &r)) {
                continue;
            }
            float l0 = horiz ? r.y0 : r.x0, l1 = horiz ? r.y1 : r.x1;
            if (seam_near(area, ob, n, tol, horiz, l0, a, b) ||
                seam_near(area, ob, n, tol, horiz, l1, a, b)) {
                return true;
            }
        }
    }
    return false;
}

/* A segment through a point where two obstacles touch corner to corner
 * would squeeze through a gap of zero width. */
static bool squeezes(const struct vigil_rect *area, const struct vigil_rect *ob,
                     uint32_t n, float tol, struct vigil_pt a, struct vigil_pt b)
{
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_rect oi, oj;
        if (!vigil_pl_clip_one(area, &ob[i], tol, &oi)) {
            continue;
        }
        for (unsigned k = 0; k < 4u; k++) {
            bool right = (k & 1u) != 0u, top = (k & 2u) != 0u;
            struct vigil_pt p = pt(right ? oi.x1 : oi.x0, top ? oi.y1 : oi.y0);
            if (p.x < mn(a.x, b.x) - tol || p.x > mx(a.x, b.x) + tol ||
                p.y < mn(a.y, b.y) - tol || p.y > mx(a.y, b.y) + tol) {
                continue;
            }
            if (sqrtf(vigil_geom_pt_seg_d2(p, a, b)) > tol || vigil_geom_dist(p, a) <= tol ||
                vigil_geom_dist(p, b) <= tol) {
                continue;
            }
            for (uint32_t j = 0; j < n; j++) {
                if (j == i || !vigil_pl_clip_one(area, &ob[j], tol, &oj)) {
                    continue;
                }
                float qx = right ? oj.x0 : oj.x1, qy = top ? oj.y0 : oj.y1;
                if (fabsf(qx - p.x) <= tol && fabsf(qy - p.y) <= tol) {
                    return true;
                }
            }
        }
    }
    return false;
}

bool vigil_pl_free_seg(const struct vigil_rect *area, const struct vigil_rect *ob,
                     uint32_t n, float tol, struct vigil_pt a, struct vigil_pt b)
{
    if (!vigil_geom_in_box(area, tol, a) || !vigil_geom_in_box(area, tol, b)) {
        return false;
    }
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_rect r;
        if (vigil_pl_clip_one(area, &ob[i], tol, &r) && vigil_geom_seg_box(&r, tol, a, b)) {
            return false;
        }
    }
    return !on_seam(area, ob, n, tol, a, b) && !squeezes(area, ob, n, tol, a, b);
}

/* The clipped obstacles: an obstacle crossing the boundary ends flush with
 * it, and a wall flush with the edge is a seam, so the boundary line beside
 * it is blocked as the caller's unclipped obstacle would block it. */
bool vigil_pl_ws_free(const struct vigil_rect_ws *ws, struct vigil_pt a,
                    struct vigil_pt b)
{
    return vigil_pl_free_seg(&ws->area, ws->ob, ws->n_ob, ws->tol, a, b);
}

float vigil_pl_tol(const struct vigil_rect *area)
{
    return (float)VIGIL_PLAN_TOL_PPM * 1e-6f *
           mx(area->x1 - area->x0, area->y1 - area->y0);
}

bool vigil_plan_seg_clear(const struct vigil_rect *area, const struct vigil_rect *obst,
                          uint16_t n_obst, struct vigil_pt a, struct vigil_pt b, float margin)
{
    if (area == NULL || (obst == NULL && n_obst > 0u) || !(margin >= 0.0f)) {
        return false;
    }
    float tol = vigil_pl_tol(area);
    if (!vigil_geom_in_box(area, tol, a) || !vigil_geom_in_box(area, tol, b)) {
        return false;
    }
    for (uint32_t i = 0; i < n_obst; i++) {
        if (vigil_geom_seg_box(&obst[i], margin, a, b)) {
            return false;
        }
    }
    return true;
}

