/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Coverage planner, part 2 of 5: input preparation (validation,
 * snapping, clipping, the free area).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"
#include "plan_int.h"

/* ---- input ------------------------------------------------------------------- */

/* The sensing radius c = z tan(theta) of eq. 3: the input checks and the
 * planner's lane spacing both start from it. */
float vigil_plan_radius(float z, float theta, float a_max)
{
    if (!isfinite(z) || !isfinite(theta) || !isfinite(a_max)) {
        return 0.0f;
    }
    if (z < 0.0f || z > a_max || !(theta > 0.0f) || !(theta < HALF_PI)) {
        return 0.0f;
    }
    float c = z * vigil_tanf(theta);
    return isfinite(c) ? c : 0.0f;
}

float vigil_plan_lopt(float a_free, float c)
{
    return c > 0.0f ? a_free / (2.0f * c) : 0.0f;
}

float vigil_plan_quality(float a_free, float c, float length)
{
    return length > 0.0f ? vigil_plan_lopt(a_free, c) / length : 0.0f;
}

static bool rect_finite(const struct vigil_rect *r)
{
    return isfinite(r->x0) && isfinite(r->y0) && isfinite(r->x1) &&
           isfinite(r->y1);
}

int vigil_pl_fail(struct vigil_rect_ws *ws, int rc, const char *why)
{
    ws->why = why;
    return rc;
}

/* Largest side and radius accepted (VIGIL_PLAN_MAX_KM), metres. */
#define MAX_M ((float)VIGIL_PLAN_MAX_KM * 1000.0f)
/* float32 spacing near x is at most |x| * 2^-23 */
#define FLT_SPACING 1.1920929e-7f

static int validate(const struct vigil_pl_rcfg *cfg, struct vigil_rect_ws *ws)
{
    const struct vigil_rect *a = &cfg->area;
    if (cfg->method > (uint8_t)VIGIL_PLAN_MERGED) {
        return vigil_pl_fail(ws, VIGIL_ERR_INVAL, "unknown method");
    }
    if (cfg->mode > (uint8_t)VIGIL_PLAN_PERIMETER) {
        return vigil_pl_fail(ws, VIGIL_ERR_INVAL, "unknown mode");
    }
    if (!rect_finite(a) || !isfinite(cfg->z) || !isfinite(cfg->theta) ||
        !isfinite(cfg->a_max) || !isfinite(cfg->overlap) || !isfinite(cfg->clearance)) {
        return vigil_pl_fail(ws, VIGIL_ERR_NONFINITE,
                             "non-finite area, z, theta, a_max, overlap or clearance");
    }
    if (!(a->x1 > a->x0) || !(a->y1 > a->y0)) {
        return vigil_pl_fail(ws, VIGIL_ERR_INVAL, "empty area (need x0 < x1, y0 < y1)");
    }
    /* sides up to MAX_M: their products and squares stay finite */
    if (!(rect_w(a) <= MAX_M) || !(rect_h(a) <= MAX_M)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE, "area wider or taller than VIGIL_PLAN_MAX_KM");
    }
    /* float32 spacing at the area's coordinates must not exceed tol, or
     * lanes and walls move by more than the tolerance (UTM-sized
     * coordinates: subtract a local origin first) */
    float m = mx(mx(fabsf(a->x0), fabsf(a->x1)), mx(fabsf(a->y0), fabsf(a->y1)));
    if (m * FLT_SPACING > vigil_pl_tol(a)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE,
                             "area too far from the origin for float32 at its size "
                             "(spacing over tol): use a local frame");
    }
    if (cfg->n_obst > VIGIL_PLAN_MAX_OBST) {
        return vigil_pl_fail(ws, VIGIL_ERR_LIMIT, "more obstacles than VIGIL_PLAN_MAX_OBST");
    }
    if (cfg->n_obst > 0u && cfg->obst == NULL) {
        return vigil_pl_fail(ws, VIGIL_ERR_INVAL, "obstacle list is NULL");
    }
    for (uint32_t i = 0; i < cfg->n_obst; i++) {
        if (!rect_finite(&cfg->obst[i])) {
            return vigil_pl_fail(ws, VIGIL_ERR_NONFINITE, "non-finite obstacle");
        }
        if (!(cfg->obst[i].x1 > cfg->obst[i].x0) ||
            !(cfg->obst[i].y1 > cfg->obst[i].y0)) {
            return vigil_pl_fail(ws, VIGIL_ERR_RANGE, "obstacle with x1 <= x0 or y1 <= y0");
        }
    }
    if (!(cfg->theta > 0.0f) || !(cfg->theta < HALF_PI)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE, "theta outside (0, pi/2)");
    }
    if (cfg->a_max < 0.0f) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE, "a_max < 0");
    }
    if (!(cfg->overlap >= 0.0f) || !(cfg->overlap <= 0.9f)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE, "overlap outside [0, 0.9]");
    }
    if (!(cfg->clearance >= 0.0f) || !(cfg->clearance <= MAX_M)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE,
                             "clearance < 0 or larger than VIGIL_PLAN_MAX_KM");
    }
    if (cfg->z >= 0.0f && cfg->z <= cfg->a_max && !(cfg->z * vigil_tanf(cfg->theta) <= MAX_M)) {
        return vigil_pl_fail(ws, VIGIL_ERR_RANGE,
                             "coverage radius c(z) larger than VIGIL_PLAN_MAX_KM");
    }
    if (!(vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max) > 0.0f)) {
        return vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE,
                    "coverage radius c(z) = 0 (z <= 0 or z > a_max)");
    }
    return VIGIL_OK;
}

/* Edges that face each other across less than gap along one axis are made
 * to meet: an obstacle's low edge moves down to the lowest facing edge
 * (another obstacle's high edge, or the area's low edge) within gap below
 * where it started, and its high edge up to the highest facing edge
 * within gap above, repeated until nothing moves (a moved edge may face a
 * new one). So obstacles only grow, each edge by at most gap, and gaps
 * narrower than gap close exactly instead of leaving slivers that only a
 * tolerance could tell open or shut. "Facing" is along this axis only: an
 * edge may grow towards one that is beside it, not across from it, by at
 * most gap (which the coverage bound in vigil/plan.h allows for). The
 * distance is measured from where the edge started, not from where it has
 * moved to, so an edge cannot grow along a chain of close edges, gap per
 * link (tests/core/test_plan.c, snapping_grows_at_most_gap). ws->sx keeps
 * the starting edges. */
static void snap_axis(struct vigil_rect_ws *ws, uint32_t n, unsigned axis)
{
    float g = ws->gap;
    float alo = axis ? ws->area.y0 : ws->area.x0, ahi = axis ? ws->area.y1 : ws->area.x1;
    for (uint32_t i = 0; i < n; i++) {
        ws->ylo[i] = axis ? ws->ob[i].y0 : ws->ob[i].x0;
        ws->yhi[i] = axis ? ws->ob[i].y1 : ws->ob[i].x1;
        ws->sx[2u * i] = ws->ylo[i];
        ws->sx[2u * i + 1u] = ws->yhi[i];
    }
    bool moved = true;
    for (uint32_t pass = 0; moved && pass < 2u * n + 2u; pass++) {
        moved = false;
        for (uint32_t i = 0; i < n; i++) { /* new edges of i, into ob */
            float lo = ws->ylo[i], hi = ws->yhi[i];
            float lo0 = ws->sx[2u * i], hi0 = ws->sx[2u * i + 1u];
            float nlo = (lo0 - alo <= g && alo < lo) ? alo : lo;
            float nhi = (ahi - hi0 <= g && ahi > hi) ? ahi : hi;
            for (uint32_t j = 0; j < n; j++) {
                if (j != i && ws->yhi[j] < nlo && lo0 - ws->yhi[j] <= g) {
                    nlo = ws->yhi[j];
                }
                if (j != i && ws->ylo[j] > nhi && ws->ylo[j] - hi0 <= g) {
                    nhi = ws->ylo[j];
                }
            }
            moved = moved || nlo != lo || nhi != hi;
            if (axis) {
                ws->ob[i].y0 = nlo;
                ws->ob[i].y1 = nhi;
            } else {
                ws->ob[i].x0 = nlo;
                ws->ob[i].x1 = nhi;
            }
        }
        for (uint32_t i = 0; i < n; i++) {
            ws->ylo[i] = axis ? ws->ob[i].y0 : ws->ob[i].x0;
            ws->yhi[i] = axis ? ws->ob[i].y1 : ws->ob[i].x1;
        }
    }
}

/* A plug over every point where two obstacles touch corner to corner, so
 * that no path (not even one with a vertex right there) slips through. */
static int plug_contacts(struct vigil_rect_ws *ws)
{
    float h = 1.5f * ws->tol;
    for (uint32_t i = 0; i < ws->n_real; i++) {
        for (unsigned k = 0; k < 4u; k++) {
            bool right = (k & 1u) != 0u, top = (k & 2u) != 0u;
            const struct vigil_rect *a = &ws->ob[i];
            struct vigil_pt p = pt(right ? a->x1 : a->x0, top ? a->y1 : a->y0);
            bool contact = false;
            for (uint32_t j = 0; j < ws->n_real && !contact; j++) {
                const struct vigil_rect *b = &ws->ob[j];
                contact = j != i && (right ? b->x0 : b->x1) == p.x &&
                          (top ? b->y0 : b->y1) == p.y;
            }
            for (uint32_t j = ws->n_real; contact && j < ws->n_ob; j++) {
                contact = !(ws->ob[j].x0 == p.x - h && ws->ob[j].y0 == p.y - h);
            }
            if (!contact) {
                continue;
            }
            if (ws->n_ob >= VIGIL_PLAN_OB_) {
                return vigil_pl_fail(ws, VIGIL_ERR_LIMIT,
                            "more corner contacts than VIGIL_PLAN_MAX_OBST");
            }
            ws->ob[ws->n_ob++] = rect(p.x - h, p.y - h, p.x + h, p.y + h);
        }
    }
    return VIGIL_OK;
}

/* A side [lo, hi] of an obstacle no thicker than 2 tol would leave no
 * interior for the free-space test to see (the wall would be dropped and
 * flown through), so it is thickened to 4 tol, centred on it. (A side that
 * is thin only because the obstacle is clipped at the area's edge lies
 * within 2 tol of that edge, where a path may pass anyway; it is dropped
 * after clipping.) */
static void thicken(float *lo, float *hi, float tol)
{
    if (*hi - *lo <= 2.0f * tol) {
        float m = 0.5f * (*lo + *hi);
        *lo = m - 2.0f * tol;
        *hi = m + 2.0f * tol;
    }
}

/* The caller's obstacles, each grown by `grow` on every side (clearance),
 * thickened, clipped to ws->area (those without interior there dropped),
 * snapped, clipped slivers dropped, and the corner contacts plugged. */
static int prepare_obstacles(const struct vigil_pl_rcfg *cfg, struct vigil_rect_ws *ws,
                             float grow)
{
    const struct vigil_rect *a = &ws->area;
    uint32_t n = 0;
    for (uint32_t i = 0; i < cfg->n_obst; i++) {
        const struct vigil_rect *o = &cfg->obst[i];
        struct vigil_rect r = rect(o->x0 - grow, o->y0 - grow, o->x1 + grow, o->y1 + grow);
        thicken(&r.x0, &r.x1, ws->tol);
        thicken(&r.y0, &r.y1, ws->tol);
        r = rect(mx(r.x0, a->x0), mx(r.y0, a->y0), mn(r.x1, a->x1), mn(r.y1, a->y1));
        if (!(r.x1 > r.x0) || !(r.y1 > r.y0)) {
            continue; /* outside the area, or only touching it */
        }
        ws->ob[n++] = r;
    }
    snap_axis(ws, n, 0u);
    snap_axis(ws, n, 1u);
    ws->n_ob = 0u;
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_rect r;
        if (vigil_pl_clip_one(a, &ws->ob[i], ws->tol, &r)) {
            ws->ob[ws->n_ob++] = r;
        }
    }
    ws->n_real = ws->n_ob;
    return plug_contacts(ws);
}

/* Sorted, distinct x coordinates of the area and the obstacles. */
uint32_t vigil_pl_slab_edges(struct vigil_rect_ws *ws)
{
    uint32_t n = 0;
    ws->sx[n++] = ws->area.x0;
    ws->sx[n++] = ws->area.x1;
    for (uint32_t i = 0; i < ws->n_ob; i++) {
        ws->sx[n++] = ws->ob[i].x0;
        ws->sx[n++] = ws->ob[i].x1;
    }
    for (uint32_t i = 1; i < n; i++) {
        float v = ws->sx[i];
        uint32_t j = i;
        while (j > 0u && ws->sx[j - 1u] > v) {
            ws->sx[j] = ws->sx[j - 1u];
            j--;
        }
        ws->sx[j] = v;
    }
    uint32_t m = 1;
    for (uint32_t i = 1; i < n; i++) {
        if (ws->sx[i] != ws->sx[m - 1u]) {
            ws->sx[m++] = ws->sx[i];
        }
    }
    return m;
}

/* Obstacle y-intervals over the slab [xa, xb], sorted by lower end. */
uint32_t vigil_pl_slab_blocked(struct vigil_rect_ws *ws, float xa, float xb)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < ws->n_ob; i++) {
        const struct vigil_rect *o = &ws->ob[i];
        if (o->x0 <= xa && o->x1 >= xb) {
            uint32_t j = n++;
            while (j > 0u && ws->ylo[j - 1u] > o->y0) {
                ws->ylo[j] = ws->ylo[j - 1u];
                ws->yhi[j] = ws->yhi[j - 1u];
                j--;
            }
            ws->ylo[j] = o->y0;
            ws->yhi[j] = o->y1;
        }
    }
    return n;
}

/* Free area by a sweep over x slabs (exact union of the obstacles). */
static float free_area(struct vigil_rect_ws *ws)
{
    uint32_t ns = vigil_pl_slab_edges(ws);
    float total = 0.0f;
    for (uint32_t s = 0; s + 1u < ns; s++) {
        float xa = ws->sx[s], xb = ws->sx[s + 1u];
        uint32_t nb = vigil_pl_slab_blocked(ws, xa, xb);
        float y = ws->area.y0, blocked = 0.0f;
        for (uint32_t i = 0; i < nb; i++) {
            float lo = mx(ws->ylo[i], y);
            if (ws->yhi[i] > lo) {
                blocked += ws->yhi[i] - lo;
                y = ws->yhi[i];
            }
        }
        total += (xb - xa) * (rect_h(&ws->area) - blocked);
    }
    return total;
}

int vigil_pl_prepare(const struct vigil_pl_rcfg *cfg, struct vigil_rect_ws *ws)
{
    int rc = validate(cfg, ws);
    if (rc != VIGIL_OK) {
        return rc;
    }
    ws->area = cfg->area;
    ws->tol = vigil_pl_tol(&cfg->area);
    ws->gap = (float)VIGIL_PLAN_GAP_PPM * 1e-6f *
              mx(rect_w(&cfg->area), rect_h(&cfg->area));
    /* lanes at most 2c(1 - overlap) apart: plan with that radius */
    ws->c = vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max) * (1.0f - cfg->overlap);
    ws->clr = cfg->clearance;
    ws->a_unc = 0.0f;
    rc = prepare_obstacles(cfg, ws, 0.0f);
    if (rc != VIGIL_OK || !(ws->clr > 0.0f)) {
        ws->a_free = free_area(ws);
        return rc;
    }
    /* Clearance: plan in the free space shrunk by it, i.e. the area shrunk
     * and every obstacle grown by k = clearance + tol on every side
     * (square corners: a little more than clearance there). The free-space
     * rule lets a path come within tol of that geometry, so no point of it
     * is closer than clearance to an obstacle or the area's edge. */
    float a0 = free_area(ws), k = ws->clr + ws->tol;
    if (!(rect_w(&cfg->area) > 2.0f * k) || !(rect_h(&cfg->area) > 2.0f * k)) {
        return vigil_pl_fail(ws, VIGIL_ERR_INFEASIBLE, "the area is narrower than 2 x clearance");
    }
    ws->area = rect(cfg->area.x0 + k, cfg->area.y0 + k, cfg->area.x1 - k, cfg->area.y1 - k);
    rc = prepare_obstacles(cfg, ws, k);
    ws->a_free = free_area(ws);
    ws->a_unc = mx(0.0f, a0 - ws->a_free);
    return rc;
}
