/*
 * Coverage path planner (see vigil/plan.h for the reconstruction of
 * Algorithm 3 and eqs. 3, 16, 17).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/plan.h"
#include "vigil/err.h"

#define HALF_PI 1.57079633f
#define NPTS VIGIL_PATH_MAX_PTS
#define NCELL VIGIL_PLAN_MAX_CELLS
/* the tour buffer keeps one slot free for the closing vertex of the path */
#define TOUR_CAP (NPTS - 1u)
/* shortcut passes over the finished tour */
#define SHORTCUT_PASSES 8u

enum { DEC_PAPER, DEC_SLAB_X, DEC_SLAB_Y };

/* ---- small geometry ------------------------------------------------------- */

/* fmaxf/fminf are library calls on the Cortex-M4; inputs here are finite */
static float mx(float a, float b)
{
    return a > b ? a : b;
}

static float mn(float a, float b)
{
    return a < b ? a : b;
}

static struct vigil_pt pt(float x, float y)
{
    struct vigil_pt p;
    p.x = x;
    p.y = y;
    return p;
}

static float dist(struct vigil_pt a, struct vigil_pt b)
{
    float dx = b.x - a.x, dy = b.y - a.y;
    return sqrtf(dx * dx + dy * dy);
}

static bool same_pt(struct vigil_pt a, struct vigil_pt b)
{
    return a.x == b.x && a.y == b.y;
}

static float rect_w(const struct vigil_rect *r)
{
    return r->x1 - r->x0;
}

static float rect_h(const struct vigil_rect *r)
{
    return r->y1 - r->y0;
}

static struct vigil_rect rect(float x0, float y0, float x1, float y1)
{
    struct vigil_rect r;
    r.x0 = x0;
    r.y0 = y0;
    r.x1 = x1;
    r.y1 = y1;
    return r;
}

/* Does segment a-b meet the interior of r shrunk by tol (a set of positive
 * length, so grazing a corner does not count)? a == b tests a point. */
static bool seg_hits(const struct vigil_rect *r, float tol, struct vigil_pt a,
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
    for (unsigned k = 0; k < 2u; k++) {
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

static bool in_area(const struct vigil_rect *r, float tol, struct vigil_pt p)
{
    return p.x >= r->x0 - tol && p.x <= r->x1 + tol && p.y >= r->y0 - tol &&
           p.y <= r->y1 + tol;
}

/* Obstacle o as the planner sees it: clipped to the area, and ignored
 * (false) when thinner than 2 tol, so it has no interior to avoid. */
static bool clip_one(const struct vigil_rect *area, const struct vigil_rect *o,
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
    if (!clip_one(area, &ob[i], tol, &cr)) {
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
            if (i < n && !clip_one(area, &ob[i], tol, &r)) {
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

static float pt_seg_dist(struct vigil_pt q, struct vigil_pt a, struct vigil_pt b);

/* A segment through a point where two obstacles touch corner to corner
 * would squeeze through a gap of zero width. */
static bool squeezes(const struct vigil_rect *area, const struct vigil_rect *ob,
                     uint32_t n, float tol, struct vigil_pt a, struct vigil_pt b)
{
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_rect oi, oj;
        if (!clip_one(area, &ob[i], tol, &oi)) {
            continue;
        }
        for (unsigned k = 0; k < 4u; k++) {
            bool right = (k & 1u) != 0u, top = (k & 2u) != 0u;
            struct vigil_pt p = pt(right ? oi.x1 : oi.x0, top ? oi.y1 : oi.y0);
            if (p.x < mn(a.x, b.x) - tol || p.x > mx(a.x, b.x) + tol ||
                p.y < mn(a.y, b.y) - tol || p.y > mx(a.y, b.y) + tol) {
                continue;
            }
            if (pt_seg_dist(p, a, b) > tol || dist(p, a) <= tol || dist(p, b) <= tol) {
                continue;
            }
            for (uint32_t j = 0; j < n; j++) {
                if (j == i || !clip_one(area, &ob[j], tol, &oj)) {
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

static bool free_seg(const struct vigil_rect *area, const struct vigil_rect *ob,
                     uint32_t n, float tol, struct vigil_pt a, struct vigil_pt b)
{
    if (!in_area(area, tol, a) || !in_area(area, tol, b)) {
        return false;
    }
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_rect r;
        if (clip_one(area, &ob[i], tol, &r) && seg_hits(&r, tol, a, b)) {
            return false;
        }
    }
    return !on_seam(area, ob, n, tol, a, b) && !squeezes(area, ob, n, tol, a, b);
}

/* The clipped obstacles: an obstacle crossing the boundary ends flush with
 * it, and a wall flush with the edge is a seam, so the boundary line beside
 * it is blocked as the caller's unclipped obstacle would block it. */
static bool ws_free(const struct vigil_plan_ws *ws, struct vigil_pt a,
                    struct vigil_pt b)
{
    return free_seg(&ws->area, ws->ob, ws->n_ob, ws->tol, a, b);
}

static float tol_of(const struct vigil_rect *area)
{
    return (float)VIGIL_PLAN_TOL_PPM * 1e-6f *
           mx(area->x1 - area->x0, area->y1 - area->y0);
}

/* Closest point to q on segment a-b, as the parameter t in [0, 1]. */
static float seg_param(struct vigil_pt a, struct vigil_pt b, struct vigil_pt q)
{
    float ex = b.x - a.x, ey = b.y - a.y;
    float e2 = ex * ex + ey * ey;
    if (!(e2 > 0.0f)) {
        return 0.0f;
    }
    float t = ((q.x - a.x) * ex + (q.y - a.y) * ey) / e2;
    return mn(mx(t, 0.0f), 1.0f);
}

static struct vigil_pt lerp(struct vigil_pt a, struct vigil_pt b, float t)
{
    return pt(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
}

static float pt_seg_dist(struct vigil_pt q, struct vigil_pt a, struct vigil_pt b)
{
    return dist(q, lerp(a, b, seg_param(a, b, q)));
}

static float cross3(struct vigil_pt o, struct vigil_pt a, struct vigil_pt b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/* Squared distance between the bounding boxes of two segments: a lower
 * bound of their distance that costs no square root. */
static float box_gap2(struct vigil_pt a0, struct vigil_pt a1, struct vigil_pt b0,
                      struct vigil_pt b1)
{
    float dx = mx(0.0f, mx(mn(b0.x, b1.x) - mx(a0.x, a1.x),
                                 mn(a0.x, a1.x) - mx(b0.x, b1.x)));
    float dy = mx(0.0f, mx(mn(b0.y, b1.y) - mx(a0.y, a1.y),
                                 mn(a0.y, a1.y) - mx(b0.y, b1.y)));
    return dx * dx + dy * dy;
}

/* Nearest points p on a0-a1 and q on b0-b1; returns |p - q|. */
static float seg_seg(struct vigil_pt a0, struct vigil_pt a1, struct vigil_pt b0,
                     struct vigil_pt b1, struct vigil_pt *p, struct vigil_pt *q)
{
    float d1 = cross3(a0, a1, b0), d2 = cross3(a0, a1, b1);
    float d3 = cross3(b0, b1, a0), d4 = cross3(b0, b1, a1);
    if (((d1 > 0.0f && d2 < 0.0f) || (d1 < 0.0f && d2 > 0.0f)) &&
        ((d3 > 0.0f && d4 < 0.0f) || (d3 < 0.0f && d4 > 0.0f))) {
        float t = d3 / (d3 - d4);
        *p = lerp(a0, a1, t);
        *q = *p;
        return 0.0f;
    }
    struct vigil_pt cp[4], cq[4];
    cp[0] = a0;
    cq[0] = lerp(b0, b1, seg_param(b0, b1, a0));
    cp[1] = a1;
    cq[1] = lerp(b0, b1, seg_param(b0, b1, a1));
    cq[2] = b0;
    cp[2] = lerp(a0, a1, seg_param(a0, a1, b0));
    cq[3] = b1;
    cp[3] = lerp(a0, a1, seg_param(a0, a1, b1));
    float best = INFINITY;
    for (unsigned k = 0; k < 4u; k++) {
        float d = dist(cp[k], cq[k]);
        if (d < best) {
            best = d;
            *p = cp[k];
            *q = cq[k];
        }
    }
    return best;
}

/* ---- public helpers ---------------------------------------------------------- */

float vigil_plan_radius(float z, float theta, float a_max)
{
    if (!isfinite(z) || !isfinite(theta) || !isfinite(a_max)) {
        return 0.0f;
    }
    if (z < 0.0f || z > a_max || !(theta > 0.0f) || !(theta < HALF_PI)) {
        return 0.0f;
    }
    return z * tanf(theta);
}

float vigil_plan_lopt(float a_free, float c)
{
    return c > 0.0f ? a_free / (2.0f * c) : 0.0f;
}

float vigil_plan_quality(float a_free, float c, float length)
{
    return length > 0.0f ? vigil_plan_lopt(a_free, c) / length : 0.0f;
}

bool vigil_plan_seg_free(const struct vigil_plan_ws *ws, struct vigil_pt a,
                         struct vigil_pt b)
{
    return ws != NULL && ws_free(ws, a, b);
}

bool vigil_plan_seg_clear(const struct vigil_plan_cfg *cfg, struct vigil_pt a,
                          struct vigil_pt b, float margin)
{
    if (cfg == NULL || (cfg->obst == NULL && cfg->n_obst > 0u) || !(margin >= 0.0f)) {
        return false;
    }
    float tol = tol_of(&cfg->area);
    if (!in_area(&cfg->area, tol, a) || !in_area(&cfg->area, tol, b)) {
        return false;
    }
    for (uint32_t i = 0; i < cfg->n_obst; i++) {
        if (seg_hits(&cfg->obst[i], margin, a, b)) {
            return false;
        }
    }
    return true;
}

const char *vigil_plan_why(const struct vigil_plan_ws *ws)
{
    if (ws == NULL || ws->why == NULL) {
        return "no plan";
    }
    return ws->why;
}

uint16_t vigil_plan_cells(const struct vigil_plan_ws *ws,
                          const struct vigil_rect **cells)
{
    *cells = ws->best_cell;
    return ws->n_best_cell;
}

/* ---- input ------------------------------------------------------------------- */

static bool rect_finite(const struct vigil_rect *r)
{
    return isfinite(r->x0) && isfinite(r->y0) && isfinite(r->x1) &&
           isfinite(r->y1);
}

static int fail(struct vigil_plan_ws *ws, int rc, const char *why)
{
    ws->why = why;
    return rc;
}

static int validate(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws)
{
    if (cfg->method > (uint8_t)VIGIL_PLAN_MERGED) {
        return fail(ws, VIGIL_ERR_INVAL, "unknown method");
    }
    if (cfg->mode > (uint8_t)VIGIL_PLAN_PERIMETER) {
        return fail(ws, VIGIL_ERR_INVAL, "unknown mode");
    }
    if (!rect_finite(&cfg->area) || !isfinite(cfg->z) || !isfinite(cfg->theta) ||
        !isfinite(cfg->a_max)) {
        return fail(ws, VIGIL_ERR_NONFINITE, "non-finite area, z, theta or a_max");
    }
    if (!(cfg->area.x1 > cfg->area.x0) || !(cfg->area.y1 > cfg->area.y0)) {
        return fail(ws, VIGIL_ERR_INVAL, "empty area (need x0 < x1, y0 < y1)");
    }
    if (cfg->n_obst > VIGIL_PLAN_MAX_OBST) {
        return fail(ws, VIGIL_ERR_LIMIT, "more obstacles than VIGIL_PLAN_MAX_OBST");
    }
    if (cfg->n_obst > 0u && cfg->obst == NULL) {
        return fail(ws, VIGIL_ERR_INVAL, "obstacle list is NULL");
    }
    for (uint32_t i = 0; i < cfg->n_obst; i++) {
        if (!rect_finite(&cfg->obst[i])) {
            return fail(ws, VIGIL_ERR_NONFINITE, "non-finite obstacle");
        }
        if (!(cfg->obst[i].x1 > cfg->obst[i].x0) ||
            !(cfg->obst[i].y1 > cfg->obst[i].y0)) {
            return fail(ws, VIGIL_ERR_RANGE, "obstacle with x1 <= x0 or y1 <= y0");
        }
    }
    if (!(cfg->theta > 0.0f) || !(cfg->theta < HALF_PI)) {
        return fail(ws, VIGIL_ERR_RANGE, "theta outside (0, pi/2)");
    }
    if (cfg->a_max < 0.0f) {
        return fail(ws, VIGIL_ERR_RANGE, "a_max < 0");
    }
    if (!(vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max) > 0.0f)) {
        return fail(ws, VIGIL_ERR_INFEASIBLE,
                    "coverage radius c(z) = 0 (z <= 0 or z > a_max)");
    }
    return VIGIL_OK;
}

/* Obstacles clipped to the area; slivers thinner than 2 tol carry no
 * interior the free-space test could see, so they are dropped too. */
/* Edges that face each other across less than gap along one axis are made
 * to meet: an obstacle's low edge moves down to the lowest facing edge
 * (another obstacle's high edge, or the area's low edge) within gap below
 * it, and its high edge up to the highest facing edge within gap above,
 * repeated until nothing moves (a moved edge may face a new one). So
 * obstacles only grow, and gaps narrower than gap close exactly instead of
 * leaving slivers that only a tolerance could tell open or shut. */
static void snap_axis(struct vigil_plan_ws *ws, uint32_t n, unsigned axis)
{
    float g = ws->gap;
    float alo = axis ? ws->area.y0 : ws->area.x0, ahi = axis ? ws->area.y1 : ws->area.x1;
    for (uint32_t i = 0; i < n; i++) {
        ws->ylo[i] = axis ? ws->ob[i].y0 : ws->ob[i].x0;
        ws->yhi[i] = axis ? ws->ob[i].y1 : ws->ob[i].x1;
    }
    bool moved = true;
    for (uint32_t pass = 0; moved && pass < 2u * n + 2u; pass++) {
        moved = false;
        for (uint32_t i = 0; i < n; i++) { /* new edges of i, into ob */
            float lo = ws->ylo[i], hi = ws->yhi[i];
            float nlo = (lo - alo <= g && alo < lo) ? alo : lo;
            float nhi = (ahi - hi <= g && ahi > hi) ? ahi : hi;
            for (uint32_t j = 0; j < n; j++) {
                if (j != i && ws->yhi[j] < nlo && lo - ws->yhi[j] <= g) {
                    nlo = ws->yhi[j];
                }
                if (j != i && ws->ylo[j] > nhi && ws->ylo[j] - hi <= g) {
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
static int plug_contacts(struct vigil_plan_ws *ws)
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
                return fail(ws, VIGIL_ERR_LIMIT,
                            "more corner contacts than VIGIL_PLAN_MAX_OBST");
            }
            ws->ob[ws->n_ob++] = rect(p.x - h, p.y - h, p.x + h, p.y + h);
        }
    }
    return VIGIL_OK;
}

static int clip_obstacles(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws)
{
    uint32_t n = cfg->n_obst;
    if (n > 0u) {
        memcpy(ws->ob, cfg->obst, n * sizeof ws->ob[0]);
    }
    snap_axis(ws, n, 0u);
    snap_axis(ws, n, 1u);
    ws->n_ob = 0u;
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_rect r;
        if (clip_one(&ws->area, &ws->ob[i], ws->tol, &r)) {
            ws->ob[ws->n_ob++] = r;
        }
    }
    ws->n_real = ws->n_ob;
    return plug_contacts(ws);
}

/* ---- decompositions ------------------------------------------------------------ */

static bool cell_ok(const struct vigil_plan_ws *ws, const struct vigil_rect *r)
{
    return rect_w(r) > ws->gap && rect_h(r) > ws->gap;
}

/* Algorithm 3, "partition" applied to every cell an obstacle meets. */
static int decompose_paper(struct vigil_plan_ws *ws)
{
    ws->n_cell = 1u;
    ws->cell[0] = ws->area;
    for (uint32_t j = 0; j < ws->n_ob; j++) {
        const struct vigil_rect *o = &ws->ob[j];
        uint32_t k = 0;
        while (k < ws->n_cell) { /* bounded: n_cell <= NCELL, k only grows */
            struct vigil_rect m = ws->cell[k];
            float ix0 = mx(m.x0, o->x0), ix1 = mn(m.x1, o->x1);
            float iy0 = mx(m.y0, o->y0), iy1 = mn(m.y1, o->y1);
            if (!(ix1 > ix0) || !(iy1 > iy0)) {
                k++;
                continue;
            }
            struct vigil_rect piece[4];
            uint32_t np = 0;
            piece[np] = rect(m.x0, m.y0, ix0, m.y1); /* left */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            piece[np] = rect(ix0, m.y0, ix1, iy0);   /* bottom */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            piece[np] = rect(ix1, m.y0, m.x1, m.y1); /* right */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            piece[np] = rect(ix0, iy1, ix1, m.y1);   /* top */
            np += cell_ok(ws, &piece[np]) ? 1u : 0u;
            if (ws->n_cell - 1u + np > NCELL) {
                return fail(ws, VIGIL_ERR_LIMIT, "more cells than VIGIL_PLAN_MAX_CELLS");
            }
            memmove(&ws->cell[k + np], &ws->cell[k + 1u],
                    (ws->n_cell - k - 1u) * sizeof ws->cell[0]);
            for (uint32_t i = 0; i < np; i++) {
                ws->cell[k + i] = piece[i];
            }
            ws->n_cell = (uint16_t)(ws->n_cell - 1u + np);
            k += np;
        }
    }
    return VIGIL_OK;
}

static void transpose(struct vigil_rect *r)
{
    float a = r->x0, b = r->x1;
    r->x0 = r->y0;
    r->x1 = r->y1;
    r->y0 = a;
    r->y1 = b;
}

static void transpose_all(struct vigil_plan_ws *ws)
{
    transpose(&ws->area);
    for (uint32_t i = 0; i < ws->n_ob; i++) {
        transpose(&ws->ob[i]);
    }
}

/* Sorted, distinct x coordinates of the area and the obstacles. */
static uint32_t slab_edges(struct vigil_plan_ws *ws)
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
static uint32_t slab_blocked(struct vigil_plan_ws *ws, float xa, float xb)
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
static float free_area(struct vigil_plan_ws *ws)
{
    uint32_t ns = slab_edges(ws);
    float total = 0.0f;
    for (uint32_t s = 0; s + 1u < ns; s++) {
        float xa = ws->sx[s], xb = ws->sx[s + 1u];
        uint32_t nb = slab_blocked(ws, xa, xb);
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

static int add_slab_cell(struct vigil_plan_ws *ws, float xa, float xb, float lo,
                         float hi)
{
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        struct vigil_rect *m = &ws->cell[k];
        if (m->x1 == xa && m->y0 == lo && m->y1 == hi) {
            m->x1 = xb;
            return VIGIL_OK;
        }
    }
    if (ws->n_cell >= NCELL) {
        return fail(ws, VIGIL_ERR_LIMIT, "more cells than VIGIL_PLAN_MAX_CELLS");
    }
    ws->cell[ws->n_cell++] = rect(xa, lo, xb, hi);
    return VIGIL_OK;
}

/* Sweep along x: free intervals of each slab, extended across slabs while
 * they keep the same y extent (maximal slabs, a boustrophedon-like cut). */
static int decompose_slabs(struct vigil_plan_ws *ws)
{
    ws->n_cell = 0u;
    uint32_t ns = slab_edges(ws);
    for (uint32_t s = 0; s + 1u < ns; s++) {
        float xa = ws->sx[s], xb = ws->sx[s + 1u];
        uint32_t nb = slab_blocked(ws, xa, xb);
        float y = ws->area.y0;
        for (uint32_t i = 0; i <= nb; i++) {
            float hi = i < nb ? ws->ylo[i] : ws->area.y1;
            if (hi > y) {
                int rc = add_slab_cell(ws, xa, xb, y, hi);
                if (rc != VIGIL_OK) {
                    return rc;
                }
            }
            if (i < nb) {
                y = mx(y, ws->yhi[i]);
            }
        }
    }
    return VIGIL_OK;
}

static void remove_cell(struct vigil_plan_ws *ws, uint32_t k)
{
    memmove(&ws->cell[k], &ws->cell[k + 1u], (ws->n_cell - k - 1u) * sizeof ws->cell[0]);
    ws->n_cell--;
}

static void drop_thin_cells(struct vigil_plan_ws *ws)
{
    uint32_t k = 0;
    while (k < ws->n_cell) {
        if (cell_ok(ws, &ws->cell[k])) {
            k++;
        } else {
            remove_cell(ws, k);
        }
    }
}

/* Merge any two cells whose union is a rectangle, until none is left. */
static void merge_cells(struct vigil_plan_ws *ws)
{
    bool changed = true;
    for (uint32_t pass = 0; changed && pass < NCELL; pass++) {
        changed = false;
        for (uint32_t i = 0; i < ws->n_cell; i++) {
            uint32_t j = i + 1u;
            while (j < ws->n_cell) {
                struct vigil_rect *a = &ws->cell[i];
                const struct vigil_rect *b = &ws->cell[j];
                if (a->y0 == b->y0 && a->y1 == b->y1 &&
                    (a->x1 == b->x0 || b->x1 == a->x0)) {
                    a->x0 = mn(a->x0, b->x0);
                    a->x1 = mx(a->x1, b->x1);
                } else if (a->x0 == b->x0 && a->x1 == b->x1 &&
                           (a->y1 == b->y0 || b->y1 == a->y0)) {
                    a->y0 = mn(a->y0, b->y0);
                    a->y1 = mx(a->y1, b->y1);
                } else {
                    j++;
                    continue;
                }
                remove_cell(ws, j);
                changed = true;
            }
        }
    }
}

static int decompose(struct vigil_plan_ws *ws, unsigned dec)
{
    int rc;
    if (dec == DEC_PAPER) {
        rc = decompose_paper(ws);
    } else if (dec == DEC_SLAB_X) {
        rc = decompose_slabs(ws);
    } else {
        transpose_all(ws);
        rc = decompose_slabs(ws);
        transpose_all(ws);
        for (uint32_t k = 0; k < ws->n_cell; k++) {
            transpose(&ws->cell[k]);
        }
    }
    if (rc != VIGIL_OK) {
        return rc;
    }
    drop_thin_cells(ws);
    if (ws->n_cell == 0u) {
        return fail(ws, VIGIL_ERR_INFEASIBLE, "obstacles cover the whole area");
    }
    return VIGIL_OK;
}

/* ---- one cell: closed back-and-forth loop ------------------------------------- */

/* Lanes across a width w: at most 2c apart, at most c from either side. */
static uint32_t lanes_for(float w, float c)
{
    float f = ceilf(w / (2.0f * c));
    if (!(f >= 1.0f)) {
        return 1u;
    }
    if (f > (float)NPTS) {
        return NPTS;
    }
    return (uint32_t)f;
}

/* How far lane ends stay off the cell's end edges (inset cells only): the
 * largest d with (s/2)^2 + d^2 <= c^2 for lanes s apart, so every point of
 * the cell, corners included, stays within c of a lane or its end; capped
 * so that lanes keep a positive length in short cells. */
static float lane_inset(bool inset, uint32_t n, float w, float h, float c)
{
    if (!inset) {
        return 0.0f;
    }
    float half = 0.5f * w / (float)n;
    float d2 = c * c - half * half;
    float d = d2 > 0.0f ? sqrtf(d2) : 0.0f;
    return mn(d, 0.45f * h);
}

/* With an even number (>= 4) of inset lanes the way home runs along the
 * low ends of all of them and covers a band c deep beyond its line, so the
 * inner lanes (1 .. n-2) can stop short of it by this much; then the way
 * home is needed for coverage and counts as a lane. h is the inset length. */
static float home_short(bool home, uint32_t n, float h, float d, float c)
{
    if (!home || n < 4u || (n & 1u) != 0u) {
        return 0.0f;
    }
    return mn(c + d, 0.5f * h);
}

static float loop_len(unsigned inset, uint32_t n, float w, float h, float c)
{
    float d = lane_inset(inset != 0u, n, w, h, c);
    h -= 2.0f * d;
    if (n <= 1u) {
        return 2.0f * h;
    }
    float span = (float)(n - 1u) * (w / (float)n);
    if ((n & 1u) == 0u) {
        return (float)n * h + 2.0f * span - (float)(n - 2u) * home_short(inset > 1u, n, h, d, c);
    }
    return (float)n * h + span + sqrtf(h * h + span * span);
}

/* Lane count for the cell across w (odd counts may take one lane more when
 * that closes the loop more cheaply; with a way home (inset 2) up to two
 * more lanes of any parity, whose closer spacing lets them end farther off
 * the edges); *len gets the loop length. */
static uint32_t plan_lanes(unsigned inset, float w, float h, float c, float *len)
{
    uint32_t n = lanes_for(w, c);
    float l = loop_len(inset, n, w, h, c);
    if (inset > 1u) { /* closer lanes end farther off the edges */
        uint32_t n0 = n;
        for (uint32_t k = n0 + 1u; k <= n0 + 2u && k < NPTS; k++) {
            float l2 = loop_len(inset, k, w, h, c);
            if (l2 < l) {
                n = k;
                l = l2;
            }
        }
    } else if (n > 1u && (n & 1u) != 0u && n < NPTS) {
        float l2 = loop_len(inset, n + 1u, w, h, c);
        if (l2 < l) {
            n++;
            l = l2;
        }
    }
    *len = l;
    return n;
}

static void cell_frame(const struct vigil_rect *r, unsigned dir, float *u0,
                       float *u1, float *v0, float *v1)
{
    if (dir == 0u) {
        *u0 = r->x0;
        *u1 = r->x1;
        *v0 = r->y0;
        *v1 = r->y1;
    } else {
        *u0 = r->y0;
        *u1 = r->y1;
        *v0 = r->x0;
        *v1 = r->x1;
    }
}

static float cell_cost(const struct vigil_plan_ws *ws, const struct vigil_rect *r,
                       unsigned dir)
{
    float u0, u1, v0, v1, len;
    cell_frame(r, dir, &u0, &u1, &v0, &v1);
    (void)plan_lanes(ws->inset, u1 - u0, v1 - v0, ws->c, &len);
    return len;
}

/* The loop of cell k into ws->lv / ws->ll (edge i = lv[i] -> lv[i + 1]). */
static int cell_loop(struct vigil_plan_ws *ws, uint32_t k)
{
    const struct vigil_rect *r = &ws->cell[k];
    unsigned dir = ws->cell_dir[k];
    float u0, u1, v0, v1, len;
    cell_frame(r, dir, &u0, &u1, &v0, &v1);
    /* the lanes may also cover narrow neighbours (absorb_slivers) */
    u0 = ws->cell_lo[k];
    u1 = ws->cell_hi[k];
    uint32_t n = plan_lanes(ws->inset, u1 - u0, v1 - v0, ws->c, &len);
    if (2u * n > TOUR_CAP) {
        return fail(ws, VIGIL_ERR_LIMIT, "path needs more than VIGIL_PATH_MAX_PTS vertices");
    }
    float s = (u1 - u0) / (float)n;
    float d = lane_inset(ws->inset != 0u, n, u1 - u0, v1 - v0, ws->c);
    v0 += d;
    v1 -= d;
    float x = home_short(ws->inset > 1u, n, v1 - v0, d, ws->c);
    uint32_t m = 0;
    for (uint32_t i = 0; i < n; i++) {
        float u = (i + 1u == n) ? u1 - 0.5f * s : u0 + ((float)i + 0.5f) * s;
        float lo = (i == 0u || i + 1u == n) ? v0 : v0 + x;
        float va = (i & 1u) ? v1 : lo, vb = (i & 1u) ? lo : v1;
        struct vigil_pt a = dir == 0u ? pt(u, va) : pt(va, u);
        struct vigil_pt b = dir == 0u ? pt(u, vb) : pt(vb, u);
        ws->lv[m] = a;
        ws->ll[m++] = 1u;  /* the lane itself */
        ws->lv[m] = b;
        ws->ll[m++] = 0u;  /* turn to the next lane, or the way home */
    }
    if (x > 0.0f) {
        ws->ll[m - 1u] = 1u; /* the way home covers the inner lanes' ends */
    }
    ws->n_lv = (uint16_t)m;
    return VIGIL_OK;
}

static void reset_extents(struct vigil_plan_ws *ws)
{
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        float u0, u1, v0, v1;
        cell_frame(&ws->cell[k], ws->cell_dir[k], &u0, &u1, &v0, &v1);
        ws->cell_lo[k] = u0;
        ws->cell_hi[k] = u1;
        ws->cell_abs[k] = 0u;
    }
}

/* Let the lanes of cell k also cover a narrow neighbour j that lies beside
 * them (across the lanes) and within their length, when k's lanes spread
 * over both are shorter than the two loops. The lanes stay inside k. */
static void absorb_slivers(struct vigil_plan_ws *ws)
{
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        if (ws->cell_abs[k] == 1u) {
            continue;
        }
        unsigned dir = ws->cell_dir[k];
        float u0, u1, v0, v1, cost;
        cell_frame(&ws->cell[k], dir, &u0, &u1, &v0, &v1);
        (void)plan_lanes(ws->inset, ws->cell_hi[k] - ws->cell_lo[k], v1 - v0, ws->c,
                         &cost);
        for (uint32_t j = 0; j < ws->n_cell; j++) {
            float ju0, ju1, jv0, jv1;
            if (j == k || ws->cell_abs[j] != 0u) {
                continue;
            }
            cell_frame(&ws->cell[j], dir, &ju0, &ju1, &jv0, &jv1);
            if (jv0 < v0 || jv1 > v1) {
                continue;
            }
            float lo = ws->cell_lo[k], hi = ws->cell_hi[k];
            if (ju1 == lo) {
                lo = ju0;
            } else if (ju0 == hi) {
                hi = ju1;
            } else {
                continue;
            }
            float len;
            uint32_t n = plan_lanes(ws->inset, hi - lo, v1 - v0, ws->c, &len);
            float half = 0.5f * (hi - lo) / (float)n;
            if (lo + half < u0 || hi - half > u1 ||
                !(len < cost + cell_cost(ws, &ws->cell[j], ws->cell_dir[j]))) {
                continue;
            }
            ws->cell_lo[k] = lo;
            ws->cell_hi[k] = hi;
            ws->cell_abs[j] = 1u; /* covered by k */
            ws->cell_abs[k] = 2u; /* covers others: cannot be absorbed */
            cost = len;
        }
    }
}

/* ---- tours ------------------------------------------------------------------- */

struct tour {
    struct vigil_pt *v;
    uint8_t *l;
    uint32_t n;
    bool over;
};

static struct tour tour_of(struct vigil_plan_ws *ws, unsigned which)
{
    struct tour t;
    t.v = ws->t[which];
    t.l = ws->tl[which];
    t.n = ws->n_t[which];
    t.over = false;
    return t;
}

/* Append vertex p whose outgoing edge has lane flag f; a repeat of the last
 * vertex replaces the flag (the zero-length edge disappears). */
static void tour_push(struct tour *t, struct vigil_pt p, uint8_t f)
{
    if (t->n > 0u && same_pt(t->v[t->n - 1u], p)) {
        t->l[t->n - 1u] = f;
        return;
    }
    if (t->n >= TOUR_CAP) {
        t->over = true;
        return;
    }
    t->v[t->n] = p;
    t->l[t->n] = f;
    t->n++;
}

static void tour_close(struct tour *t)
{
    while (t->n > 1u && same_pt(t->v[t->n - 1u], t->v[0])) {
        t->n--;
    }
}

static float tour_len(const struct vigil_pt *v, uint32_t n)
{
    float l = 0.0f;
    for (uint32_t i = 0; i < n; i++) {
        l += dist(v[i], v[(i + 1u) % n]);
    }
    return l;
}

static int tour_commit(struct vigil_plan_ws *ws, struct tour *t)
{
    if (t->over) {
        return fail(ws, VIGIL_ERR_LIMIT, "path needs more than VIGIL_PATH_MAX_PTS vertices");
    }
    tour_close(t);
    ws->cur ^= 1u;
    ws->n_t[ws->cur] = (uint16_t)t->n;
    return VIGIL_OK;
}

/* ---- routing around obstacles -------------------------------------------------- */

static void build_nodes(struct vigil_plan_ws *ws)
{
    float d = 4.0f * ws->tol;
    ws->n_node = 0u;
    for (uint32_t i = 0; i < ws->n_real; i++) {
        for (unsigned k = 0; k < 4u; k++) {
            const struct vigil_rect *o = &ws->ob[i];
            struct vigil_pt p = pt((k & 1u) ? o->x1 + d : o->x0 - d,
                                   (k & 2u) ? o->y1 + d : o->y0 - d);
            bool ok = in_area(&ws->area, 0.0f, p);
            for (uint32_t j = 0; ok && j < ws->n_ob; j++) {
                ok = !seg_hits(&ws->ob[j], -0.5f * d, p, p);
            }
            if (ok) {
                ws->node[ws->n_node++] = p;
            }
        }
    }
    memset(ws->vis, 0, sizeof ws->vis);
    for (uint32_t i = 0; i < ws->n_node; i++) {
        for (uint32_t j = i + 1u; j < ws->n_node; j++) {
            if (ws_free(ws, ws->node[i], ws->node[j])) {
                ws->vis[i][j >> 3] |= (uint8_t)(1u << (j & 7u));
                ws->vis[j][i >> 3] |= (uint8_t)(1u << (i & 7u));
            }
        }
    }
}

static bool node_sees(const struct vigil_plan_ws *ws, uint32_t u, uint32_t v)
{
    uint32_t np = ws->n_node, nq = ws->n_node + 1u;
    if (u == np || v == np) {
        uint32_t o = u == np ? v : u;
        return o < ws->n_node && ws->visp[o] != 0u;
    }
    if (u == nq || v == nq) {
        uint32_t o = u == nq ? v : u;
        return o < ws->n_node && ws->visq[o] != 0u;
    }
    return ((uint32_t)ws->vis[u][v >> 3] >> (v & 7u)) & 1u;
}

/* Shortest route p -> q through obstacle corners (Dijkstra on the
 * visibility graph); fills ws->route with the inner corners. Returns the
 * route's length, INFINITY if there is none. */
static float route(struct vigil_plan_ws *ws, struct vigil_pt p, struct vigil_pt q)
{
    uint32_t nn = ws->n_node, np = nn, nq = nn + 1u, nv = nn + 2u;
    for (uint32_t i = 0; i < nn; i++) {
        ws->visp[i] = ws_free(ws, p, ws->node[i]) ? 1u : 0u;
        ws->visq[i] = ws_free(ws, ws->node[i], q) ? 1u : 0u;
    }
    ws->node[np] = p;
    ws->node[nq] = q;
    for (uint32_t i = 0; i < nv; i++) {
        ws->dist[i] = INFINITY;
        ws->seen[i] = 0u;
        ws->prev[i] = (uint16_t)nv;
    }
    ws->dist[np] = 0.0f;
    for (uint32_t it = 0; it < nv; it++) {
        uint32_t u = nv;
        float best = INFINITY;
        for (uint32_t i = 0; i < nv; i++) {
            if (!ws->seen[i] && ws->dist[i] < best) {
                best = ws->dist[i];
                u = i;
            }
        }
        if (u == nv || u == nq) {
            break;
        }
        ws->seen[u] = 1u;
        for (uint32_t v = 0; v < nv; v++) {
            if (ws->seen[v] || !node_sees(ws, u, v)) {
                continue;
            }
            float d = ws->dist[u] + dist(ws->node[u], ws->node[v]);
            if (d < ws->dist[v]) {
                ws->dist[v] = d;
                ws->prev[v] = (uint16_t)u;
            }
        }
    }
    ws->n_route = 0u;
    if (!(ws->dist[nq] < INFINITY)) {
        return INFINITY;
    }
    uint32_t n = 0;
    for (uint32_t v = ws->prev[nq]; v != np && v < nn && n < nn; v = ws->prev[v]) {
        ws->route[n++] = ws->node[v];
    }
    for (uint32_t i = 0; i < n / 2u; i++) {
        struct vigil_pt sw = ws->route[i];
        ws->route[i] = ws->route[n - 1u - i];
        ws->route[n - 1u - i] = sw;
    }
    ws->n_route = (uint16_t)n;
    return ws->dist[nq];
}

/* ---- join ------------------------------------------------------------------- */

struct link {
    uint32_t i, j;        /* edge of the tour, edge of the loop          */
    struct vigil_pt p, q; /* connector ends (doubled join)               */
    bool routed;          /* connector follows ws->route                 */
    bool splice;          /* splice instead of a connector               */
    bool reverse;         /* splice: walk the loop backwards             */
    float cost;           /* added length                                */
};

/* Cheapest connector between the tour and ws->lv, flown out and back. */
static int best_connector(struct vigil_plan_ws *ws, const struct tour *a,
                          struct link *lk)
{
    const struct vigil_pt *lv = ws->lv;
    uint32_t nb = ws->n_lv;
    struct vigil_pt blo = lv[0], bhi = lv[0];
    for (uint32_t j = 1; j < nb; j++) {
        blo = pt(mn(blo.x, lv[j].x), mn(blo.y, lv[j].y));
        bhi = pt(mx(bhi.x, lv[j].x), mx(bhi.y, lv[j].y));
    }
    float best = INFINITY;
    for (uint32_t i = 0; i < a->n; i++) {
        struct vigil_pt a0 = a->v[i], a1 = a->v[(i + 1u) % a->n];
        if (box_gap2(a0, a1, blo, bhi) >= best * best) {
            continue;
        }
        for (uint32_t j = 0; j < nb; j++) {
            struct vigil_pt p, q;
            if (box_gap2(a0, a1, lv[j], lv[(j + 1u) % nb]) >= best * best) {
                continue;
            }
            float d = seg_seg(a0, a1, lv[j], lv[(j + 1u) % nb], &p, &q);
            if (d < best) {
                best = d;
                lk->i = i;
                lk->j = j;
                lk->p = p;
                lk->q = q;
            }
        }
    }
    lk->splice = false;
    lk->routed = false;
    lk->cost = 2.0f * best;
    if (ws_free(ws, lk->p, lk->q)) {
        return VIGIL_OK;
    }
    float r = route(ws, lk->p, lk->q);
    lk->routed = r < INFINITY;
    lk->cost = 2.0f * r;
    /* a farther pair may see each other directly and be cheaper */
    for (uint32_t i = 0; i < a->n; i++) {
        struct vigil_pt a0 = a->v[i], a1 = a->v[(i + 1u) % a->n];
        for (uint32_t j = 0; j < nb; j++) {
            struct vigil_pt p, q;
            if (4.0f * box_gap2(a0, a1, lv[j], lv[(j + 1u) % nb]) >= lk->cost * lk->cost) {
                continue;
            }
            float d = seg_seg(a0, a1, lv[j], lv[(j + 1u) % nb], &p, &q);
            if (2.0f * d < lk->cost && ws_free(ws, p, q)) {
                lk->cost = 2.0f * d;
                lk->i = i;
                lk->j = j;
                lk->p = p;
                lk->q = q;
                lk->routed = false;
            }
        }
    }
    if (!(lk->cost < INFINITY)) {
        return fail(ws, VIGIL_ERR_INFEASIBLE, "the open space between the obstacles is not connected");
    }
    return VIGIL_OK;
}

/* Cheaper than lk: remove one non-lane edge of the tour and one of the
 * loop and close the two cycles with two free edges. */
static void best_splice(const struct vigil_plan_ws *ws, const struct tour *a,
                        struct link *lk)
{
    const struct vigil_pt *lv = ws->lv;
    uint32_t nb = ws->n_lv;
    struct vigil_pt blo = lv[0], bhi = lv[0];
    float bmax = 0.0f;
    for (uint32_t j = 0; j < nb; j++) {
        blo = pt(mn(blo.x, lv[j].x), mn(blo.y, lv[j].y));
        bhi = pt(mx(bhi.x, lv[j].x), mx(bhi.y, lv[j].y));
        bmax = mx(bmax, dist(lv[j], lv[(j + 1u) % nb]));
    }
    for (uint32_t i = 0; i < a->n; i++) {
        if (a->l[i]) {
            continue;
        }
        struct vigil_pt a0 = a->v[i], a1 = a->v[(i + 1u) % a->n];
        float da = dist(a0, a1);
        float reach = lk->cost + da + bmax;
        if (reach <= 0.0f || 4.0f * box_gap2(a0, a1, blo, bhi) >= reach * reach) {
            continue; /* no edge of the loop is near enough to pay off */
        }
        for (uint32_t j = 0; j < nb; j++) {
            if (ws->ll[j]) {
                continue;
            }
            struct vigil_pt b0 = lv[j], b1 = lv[(j + 1u) % nb];
            float g2 = box_gap2(a0, a1, b0, b1);
            float bound = lk->cost + da + dist(b0, b1);
            if (bound <= 0.0f || 4.0f * g2 >= bound * bound) {
                continue; /* both new edges span at least the box gap */
            }
            float base = da + dist(b0, b1);
            float c1 = dist(a0, b1) + dist(b0, a1) - base;
            float c2 = dist(a0, b0) + dist(b1, a1) - base;
            if (c1 < lk->cost && ws_free(ws, a0, b1) && ws_free(ws, b0, a1)) {
                lk->cost = c1;
                lk->i = i;
                lk->j = j;
                lk->splice = true;
                lk->reverse = false;
            }
            if (c2 < lk->cost && ws_free(ws, a0, b0) && ws_free(ws, b1, a1)) {
                lk->cost = c2;
                lk->i = i;
                lk->j = j;
                lk->splice = true;
                lk->reverse = true;
            }
        }
    }
}

static int apply_link(struct vigil_plan_ws *ws, const struct link *lk)
{
    struct tour a = tour_of(ws, ws->cur);
    struct tour t = tour_of(ws, ws->cur ^ 1u);
    const struct vigil_pt *lv = ws->lv;
    const uint8_t *ll = ws->ll;
    uint32_t nb = ws->n_lv;
    t.n = 0u;
    for (uint32_t k = 0; k <= lk->i; k++) {
        tour_push(&t, a.v[k], a.l[k]);
    }
    if (lk->splice && !lk->reverse) {
        t.l[t.n - 1u] = 0u;
        for (uint32_t m = 1; m <= nb; m++) {
            uint32_t k = (lk->j + m) % nb;
            tour_push(&t, lv[k], m == nb ? 0u : ll[k]);
        }
    } else if (lk->splice) {
        t.l[t.n - 1u] = 0u;
        for (uint32_t m = 0; m < nb; m++) {
            uint32_t k = (lk->j + nb - m) % nb;
            tour_push(&t, lv[k], m + 1u == nb ? 0u : ll[(k + nb - 1u) % nb]);
        }
    } else {
        uint32_t nr = lk->routed ? ws->n_route : 0u;
        tour_push(&t, lk->p, 0u);
        for (uint32_t k = 0; k < nr; k++) {
            tour_push(&t, ws->route[k], 0u);
        }
        tour_push(&t, lk->q, ll[lk->j]);
        for (uint32_t m = 1; m <= nb; m++) {
            uint32_t k = (lk->j + m) % nb;
            tour_push(&t, lv[k], ll[k]);
        }
        tour_push(&t, lk->q, 0u);
        for (uint32_t k = nr; k > 0u; k--) {
            tour_push(&t, ws->route[k - 1u], 0u);
        }
        tour_push(&t, lk->p, a.l[lk->i]);
    }
    for (uint32_t k = lk->i + 1u; k < a.n; k++) {
        tour_push(&t, a.v[k], a.l[k]);
    }
    return tour_commit(ws, &t);
}

/* Join ws->lv into the current tour. */
static int join(struct vigil_plan_ws *ws, bool improved)
{
    struct tour a = tour_of(ws, ws->cur);
    struct link lk;
    int rc = best_connector(ws, &a, &lk);
    if (improved) {
        struct link sp = lk;
        best_splice(ws, &a, &sp);
        if (sp.splice) {
            lk = sp;
        }
    }
    if (rc != VIGIL_OK && !lk.splice) {
        return rc;
    }
    return apply_link(ws, &lk);
}

static int start_tour(struct vigil_plan_ws *ws)
{
    struct tour t = tour_of(ws, ws->cur ^ 1u);
    t.n = 0u;
    for (uint32_t k = 0; k < ws->n_lv; k++) {
        tour_push(&t, ws->lv[k], ws->ll[k]);
    }
    return tour_commit(ws, &t);
}

static float rect_gap(const struct vigil_rect *a, const struct vigil_rect *b)
{
    float dx = mx(0.0f, mx(a->x0 - b->x1, b->x0 - a->x1));
    float dy = mx(0.0f, mx(a->y0 - b->y1, b->y0 - a->y1));
    return sqrtf(dx * dx + dy * dy);
}

/* Join every cell's loop into one tour: in the paper's order (Algorithm 3,
 * last cell first) or nearest cell first. */
static int build_tour(struct vigil_plan_ws *ws, bool improved)
{
    uint32_t nc = ws->n_cell, todo = 0;
    uint32_t first = improved ? 0u : nc - 1u;
    for (uint32_t k = 0; k < nc; k++) {
        ws->cell_done[k] = ws->cell_abs[k] == 1u ? 1u : 0u;
        ws->cell_gap[k] = INFINITY;
        todo += ws->cell_done[k] ? 0u : 1u;
    }
    while (first + 1u < nc && ws->cell_done[first]) {
        first++; /* the first cell with a loop of its own */
    }
    int rc = cell_loop(ws, first);
    if (rc == VIGIL_OK) {
        rc = start_tour(ws);
    }
    ws->cell_done[first] = 1u;
    uint32_t last = first;
    for (uint32_t step = 1; rc == VIGIL_OK && step < todo; step++) {
        uint32_t next;
        if (improved) {
            next = nc;
            float best = INFINITY;
            for (uint32_t k = 0; k < nc; k++) {
                if (ws->cell_done[k]) {
                    continue;
                }
                ws->cell_gap[k] = mn(ws->cell_gap[k],
                                        rect_gap(&ws->cell[k], &ws->cell[last]));
                if (ws->cell_gap[k] < best || next == nc) {
                    best = ws->cell_gap[k];
                    next = k;
                }
            }
        } else {
            next = nc - 1u - step;
        }
        ws->cell_done[next] = 1u;
        last = next;
        rc = cell_loop(ws, next);
        if (rc == VIGIL_OK) {
            rc = join(ws, improved);
        }
    }
    return rc;
}

/* ---- finishing ---------------------------------------------------------------- */

static void tour_remove(struct tour *t, uint32_t i)
{
    memmove(&t->v[i], &t->v[i + 1u], (t->n - i - 1u) * sizeof t->v[0]);
    memmove(&t->l[i], &t->l[i + 1u], (t->n - i - 1u) * sizeof t->l[0]);
    t->n--;
}

/* Drop vertices that change nothing: repeats, and straight-through points
 * between edges of the same kind. Geometry and coverage are unchanged. */
static void tour_tidy(struct tour *t)
{
    uint32_t i = 0, guard = 0;
    while (i < t->n && t->n > 2u && guard++ < 4u * NPTS) {
        uint32_t ip = (i + t->n - 1u) % t->n, in = (i + 1u) % t->n;
        struct vigil_pt a = t->v[ip], b = t->v[i], c = t->v[in];
        if (same_pt(a, b)) {
            t->l[ip] = t->l[i];
            tour_remove(t, i);
            continue;
        }
        float cr = cross3(a, b, c);
        float dt = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
        if (t->l[ip] == t->l[i] && dt > 0.0f &&
            fabsf(cr) <= 1e-6f * dist(a, b) * dist(b, c)) {
            tour_remove(t, i);
            continue;
        }
        i++;
    }
}

/* Cut corners made of two non-lane edges when the shortcut is free. */
static void tour_shortcut(const struct vigil_plan_ws *ws, struct tour *t)
{
    for (uint32_t pass = 0; pass < SHORTCUT_PASSES; pass++) {
        bool changed = false;
        uint32_t i = 0;
        while (i < t->n && t->n > 3u) {
            uint32_t ip = (i + t->n - 1u) % t->n, in = (i + 1u) % t->n;
            if (!t->l[ip] && !t->l[i] && ws_free(ws, t->v[ip], t->v[in])) {
                tour_remove(t, i);
                changed = true;
                continue;
            }
            i++;
        }
        tour_tidy(t);
        if (!changed) {
            break;
        }
    }
}

static uint32_t count_turns(const struct vigil_pt *v, uint32_t n)
{
    uint32_t turns = 0;
    for (uint32_t i = 0; i < n; i++) {
        struct vigil_pt a = v[(i + n - 1u) % n], b = v[i], c = v[(i + 1u) % n];
        float cr = cross3(a, b, c);
        float dt = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
        if (!(dt > 0.0f) || fabsf(cr) > 1e-6f * dist(a, b) * dist(b, c)) {
            turns++;
        }
    }
    return turns;
}

/* The shortest closed tour so far goes straight to the caller's path: once
 * one candidate has succeeded the plan as a whole succeeds, so *out is still
 * untouched whenever vigil_plan() fails. v has room for the closing vertex. */
static int keep_best(struct vigil_plan_ws *ws, struct vigil_pt *v, uint32_t n,
                     float len, struct vigil_path *out)
{
    v[n] = v[0];
    int rc = vigil_path_init(out, v, (uint16_t)(n + 1u));
    if (rc != VIGIL_OK) {
        return fail(ws, rc, "path could not be stored");
    }
    ws->best_len = len;
    ws->n_best = (uint16_t)(n + 1u);
    ws->best_turns = (uint16_t)count_turns(v, n);
    ws->n_best_cell = ws->n_cell;
    memcpy(ws->best_cell, ws->cell, ws->n_cell * sizeof ws->cell[0]);
    return VIGIL_OK;
}

/* Plan one candidate and keep it if it is the shortest so far. */
static int candidate(struct vigil_plan_ws *ws, unsigned dec, bool improved,
                     unsigned inset, struct vigil_path *out)
{
    ws->inset = (uint8_t)inset;
    int rc = decompose(ws, dec);
    if (rc != VIGIL_OK) {
        return rc;
    }
    if (improved) {
        merge_cells(ws);
    }
    for (uint32_t k = 0; k < ws->n_cell; k++) {
        ws->cell_dir[k] = 0u;
        if (improved && cell_cost(ws, &ws->cell[k], 1u) < cell_cost(ws, &ws->cell[k], 0u)) {
            ws->cell_dir[k] = 1u;
        }
    }
    reset_extents(ws);
    if (improved) {
        absorb_slivers(ws);
    }
    rc = build_tour(ws, improved);
    if (rc != VIGIL_OK) {
        return rc;
    }
    struct tour t = tour_of(ws, ws->cur);
    if (improved) {
        tour_shortcut(ws, &t);
    }
    tour_tidy(&t);
    float len = tour_len(t.v, t.n);
    if (len < ws->best_len) {
        return keep_best(ws, t.v, t.n, len, out);
    }
    return VIGIL_OK;
}

static int plan_perimeter(struct vigil_plan_ws *ws, struct vigil_path *out)
{
    const struct vigil_rect *r = &ws->area;
    struct vigil_pt *v = ws->lv;
    v[0] = pt(r->x0, r->y0);
    v[1] = pt(r->x1, r->y0);
    v[2] = pt(r->x1, r->y1);
    v[3] = pt(r->x0, r->y1);
    for (uint32_t i = 0; i < 4u; i++) {
        if (!ws_free(ws, v[i], v[(i + 1u) % 4u])) {
            return fail(ws, VIGIL_ERR_INFEASIBLE, "an obstacle blocks the perimeter");
        }
    }
    ws->n_cell = 1u;
    ws->cell[0] = *r;
    return keep_best(ws, v, 4u, tour_len(v, 4u), out);
}

int vigil_plan(const struct vigil_plan_cfg *cfg, struct vigil_plan_ws *ws,
               struct vigil_path *out, struct vigil_plan_stats *stats)
{
    if (ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    ws->n_best_cell = 0u;
    if (cfg == NULL || out == NULL) {
        return fail(ws, VIGIL_ERR_INVAL, "NULL argument");
    }
    int rc = validate(cfg, ws);
    if (rc != VIGIL_OK) {
        return rc;
    }
    ws->area = cfg->area;
    ws->tol = tol_of(&cfg->area);
    ws->gap = (float)VIGIL_PLAN_GAP_PPM * 1e-6f *
              mx(rect_w(&cfg->area), rect_h(&cfg->area));
    ws->c = vigil_plan_radius(cfg->z, cfg->theta, cfg->a_max);
    rc = clip_obstacles(cfg, ws);
    if (rc != VIGIL_OK) {
        return rc;
    }
    ws->a_free = free_area(ws);
    ws->best_len = INFINITY;
    ws->n_best = 0u;
    ws->cur = 0u;
    if (cfg->mode == (uint8_t)VIGIL_PLAN_PERIMETER) {
        rc = plan_perimeter(ws, out);
    } else if (!(ws->a_free > ws->gap * ws->gap)) {
        rc = fail(ws, VIGIL_ERR_INFEASIBLE, "obstacles cover the whole area");
    } else {
        build_nodes(ws);
        rc = candidate(ws, DEC_PAPER, false, 0u, out);
        if (cfg->method == (uint8_t)VIGIL_PLAN_MERGED) {
            /* most inset first: on a tie the path stays off the walls */
            static const uint8_t decs[3] = {DEC_SLAB_X, DEC_SLAB_Y, DEC_PAPER};
            for (uint32_t k = 0; k < 9u; k++) {
                int r2 = candidate(ws, decs[k % 3u], true, 2u - k / 3u, out);
                rc = (rc == VIGIL_OK || r2 == VIGIL_OK) ? VIGIL_OK : rc;
            }
        }
    }
    if (rc != VIGIL_OK) {
        ws->n_best_cell = 0u;
        return rc;
    }
    ws->why = "ok";
    if (stats != NULL) {
        stats->cells = ws->n_best_cell;
        stats->turns = ws->best_turns;
        stats->points = out->n;
        stats->c = ws->c;
        stats->length = out->length;
        if (cfg->mode == (uint8_t)VIGIL_PLAN_PERIMETER) {
            stats->a_free = 0.0f;
            stats->l_opt = out->length;
            stats->q = 1.0f;
        } else {
            stats->a_free = ws->a_free;
            stats->l_opt = vigil_plan_lopt(ws->a_free, ws->c);
            stats->q = vigil_plan_quality(ws->a_free, ws->c, out->length);
        }
    }
    return VIGIL_OK;
}
