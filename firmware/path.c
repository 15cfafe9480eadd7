/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Polyline with arc-length parametrisation (see vigil/path.h).
 */
#include <math.h>
#include <stddef.h>
#include "vigil/path.h"
#include "vigil/err.h"

/* |b - a| from IEEE operations alone (sqrtf is exact, hypotf is not and
 * rounds differently in two C libraries), so that a path's lengths have
 * the same bits on the host and the M4; scaled when the squares overflow. */
static float seg_len(struct vigil_pt a, struct vigil_pt b)
{
    float dx = b.x - a.x, dy = b.y - a.y, d = sqrtf(dx * dx + dy * dy);
    if (isinf(d) && isfinite(dx) && isfinite(dy)) {
        float m = fabsf(dx) > fabsf(dy) ? fabsf(dx) : fabsf(dy);
        dx /= m;
        dy /= m;
        d = m * sqrtf(dx * dx + dy * dy);
    }
    return d;
}

void vigil_path_clear(struct vigil_path *p)
{
    VIGIL_ASSERT(p != NULL);
    p->n = 0u;
    p->length = 0.0f;
}

int vigil_path_push(struct vigil_path *p, struct vigil_pt q)
{
    if (p == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (!isfinite(q.x) || !isfinite(q.y)) {
        return VIGIL_ERR_NONFINITE;
    }
    if (p->n == 0u) {
        p->pt[0] = q;
        p->cum[0] = 0.0f;
        p->n = 1u;
        p->length = 0.0f;
        return VIGIL_OK;
    }
    float d = seg_len(p->pt[p->n - 1u], q);
    if (d <= 0.0f) {
        return VIGIL_OK;
    }
    if (p->n >= VIGIL_PATH_MAX_PTS) {
        return VIGIL_ERR_LIMIT;
    }
    p->pt[p->n] = q;
    p->cum[p->n] = p->cum[p->n - 1u] + d;
    p->length = p->cum[p->n];
    p->n++;
    return VIGIL_OK;
}

int vigil_path_init(struct vigil_path *p, const struct vigil_pt *pts, uint16_t n)
{
    if (p == NULL || pts == NULL || n < 2u) {
        return VIGIL_ERR_INVAL;
    }
    if (n > VIGIL_PATH_MAX_PTS) {
        return VIGIL_ERR_LIMIT;
    }
    float total = 0.0f;
    for (uint16_t i = 0; i < n; i++) {
        if (!isfinite(pts[i].x) || !isfinite(pts[i].y)) {
            return VIGIL_ERR_NONFINITE;
        }
        if (i > 0u) {
            total += seg_len(pts[i - 1u], pts[i]);
        }
    }
    if (!(total > 0.0f) || !isfinite(total)) {
        return VIGIL_ERR_INVAL;
    }
    vigil_path_clear(p);
    for (uint16_t i = 0; i < n; i++) {
        int rc = vigil_path_push(p, pts[i]);
        VIGIL_ASSERT(rc == VIGIL_OK); /* cannot fail: checked above */
        (void)rc;
    }
    return VIGIL_OK;
}

float vigil_path_length(const struct vigil_path *p)
{
    VIGIL_ASSERT(p != NULL);
    return p->length;
}

struct vigil_pt vigil_path_at(const struct vigil_path *p, float s)
{
    VIGIL_ASSERT(p != NULL);
    struct vigil_pt r = {0.0f, 0.0f};
    if (p->n == 0u) {
        return r;
    }
    if (p->n == 1u || !(s > 0.0f)) {
        return p->pt[0];
    }
    if (s >= p->length) {
        return p->pt[p->n - 1u];
    }
    /* binary search for the edge [lo, lo + 1] holding s */
    uint16_t lo = 0u, hi = (uint16_t)(p->n - 1u);
    while ((uint16_t)(hi - lo) > 1u) {
        uint16_t mid = (uint16_t)(lo + (hi - lo) / 2u);
        if (p->cum[mid] <= s) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    float e = p->cum[hi] - p->cum[lo];
    float t = e > 0.0f ? (s - p->cum[lo]) / e : 0.0f;
    r.x = p->pt[lo].x + t * (p->pt[hi].x - p->pt[lo].x);
    r.y = p->pt[lo].y + t * (p->pt[hi].y - p->pt[lo].y);
    return r;
}

/* First edge i (pt[i] -> pt[i + 1]) whose end is at or after arc length s. */
static uint16_t edge_at(const struct vigil_path *p, float s)
{
    uint16_t lo = 0u, hi = (uint16_t)(p->n - 2u); /* edges 0 .. n - 2 */
    while (lo < hi) {
        uint16_t mid = (uint16_t)(lo + (hi - lo) / 2u);
        if (p->cum[mid + 1u] < s) {
            lo = (uint16_t)(mid + 1u);
        } else {
            hi = mid;
        }
    }
    return lo;
}

float vigil_path_track(const struct vigil_path *p, struct vigil_pt q, float lo,
                       float hi, float pref)
{
    VIGIL_ASSERT(p != NULL);
    if (p->n < 2u) {
        return 0.0f;
    }
    lo = fmaxf(lo, 0.0f);
    hi = fminf(hi, p->length);
    if (!(lo <= hi)) {
        return fminf(fmaxf(pref, 0.0f), p->length);
    }
    float best_s = lo, best_d2 = INFINITY;
    for (uint16_t i = edge_at(p, lo); i + 1u < p->n && p->cum[i] <= hi; i++) {
        float s0 = p->cum[i], s1 = p->cum[i + 1u];
        struct vigil_pt a = p->pt[i], b = p->pt[i + 1u];
        float ex = b.x - a.x, ey = b.y - a.y;
        float e2 = ex * ex + ey * ey;
        float t = e2 > 0.0f ? ((q.x - a.x) * ex + (q.y - a.y) * ey) / e2 : 0.0f;
        float sc = s0 + t * (s1 - s0);
        sc = fminf(fmaxf(sc, fmaxf(s0, lo)), fminf(s1, hi));
        t = (s1 > s0) ? (sc - s0) / (s1 - s0) : 0.0f;
        float dx = a.x + t * ex - q.x, dy = a.y + t * ey - q.y;
        float d2 = dx * dx + dy * dy;
        /* equally near points (an out-and-back spur, a lane crossing): the
         * one nearest the preferred arc length wins */
        int first = !(best_d2 < INFINITY);
        float tie = first ? 0.0f : 1e-6f * (1.0f + best_d2);
        if (first || d2 < best_d2 - tie ||
            (d2 <= best_d2 + tie && fabsf(sc - pref) < fabsf(best_s - pref))) {
            best_d2 = first ? d2 : fminf(d2, best_d2);
            best_s = sc;
        }
    }
    return best_s;
}

float vigil_path_vertex_after(const struct vigil_path *p, float s, int8_t dir)
{
    VIGIL_ASSERT(p != NULL);
    if (p->n < 2u) {
        return 0.0f;
    }
    /* at a vertex, the next one counts: 1 mm, or more where the float
     * spacing of arc lengths is coarser (long paths) */
    const float eps = fmaxf(1e-3f, 1e-6f * p->length);
    if (dir > 0) {
        uint16_t i = edge_at(p, s + eps);
        return fminf(p->cum[i + 1u], p->length);
    }
    uint16_t i = edge_at(p, s - eps);
    return (s - eps > p->cum[i]) ? p->cum[i] : (i > 0u ? p->cum[i - 1u] : 0.0f);
}

float vigil_path_locate_near(const struct vigil_path *p, struct vigil_pt q,
                             float lo, float hi)
{
    VIGIL_ASSERT(p != NULL);
    return vigil_path_track(p, q, lo, hi, lo);
}

float vigil_path_locate(const struct vigil_path *p, struct vigil_pt q)
{
    VIGIL_ASSERT(p != NULL);
    return vigil_path_locate_near(p, q, 0.0f, p->length);
}
